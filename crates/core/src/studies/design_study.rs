//! The design study of the paper's plate (`aeroplate design-study`,
//! Python `aeroplate.design_study`, docs/control.md): the best single patch
//! position for displacement feedback alone (a point sensor at the patch
//! centre) and for velocity feedback alone (the patch's own strain), each
//! against the paper's design (Kd = 3e5 V/m, the centred patch) at the
//! paper's peak voltage, with Ma_c over the patch's x-position at the
//! paper's gain.
//!
//! The voltage budget is the paper design's own: the peak voltage of the
//! disturbance (1 mm of the first mode at rest, at 0.9 times the paper
//! design's Ma_c, over 0.05 s) with Kd = 3e5 at the centre. Each design may
//! move the patch's centre (x in [0.15, 0.45] m, y in [0.1, 0.3] m; its
//! size kept) and its one gain (Kd in [0, 6e5] V/m; Kv in [0, 1e5]) and must
//! keep the closed loop without flow stable and every peak voltage within
//! the budget ([`crate::studies::design`]).

use crate::error::Result;
use crate::input::config::{Config, DesignConfig, SensorConfig};
use crate::studies::chart::{Curve, Mark, Panel};
use crate::studies::design::{design, peak_voltage, DesignReport, DEFAULT_VOLTAGE_DURATION};
use serde::{Deserialize, Serialize};
use std::fmt::Write;

/// The paper's displacement gain (V/m).
const PAPER_KD: f64 = 3e5;

/// Decades above the default `control.lqg.control_weight` an LQG row
/// within the voltage budget may go.
const DECADES: usize = 12;

/// Halvings of the last decade of the control weight's search for the
/// voltage budget: the weight to 2^-8 of a decade (0.9 %).
const BUDGET_BISECTIONS: usize = 8;

/// One design of the study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyDesign {
    /// What is designed, e.g. `"Kd alone, point sensor at the patch centre"`.
    pub name: String,
    /// The optimiser's report.
    pub report: DesignReport,
    /// Ma_c of the design minus the paper design's.
    pub gained: Option<f64>,
    /// The constraints that bind at the design: active bounds (`key = upper`),
    /// `voltage`, `growth_rate`.
    pub binding: Vec<String>,
}

/// One point of the position scan.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ScanPoint {
    /// The patch centre's x (m).
    pub x: f64,
    /// Ma_c there (none when the search finds no flutter point).
    pub critical_mach: Option<f64>,
}

/// One LQG controller of the study (`control.kind = "lqg"`): designed
/// by its weights, not optimised, and checked on the study's basis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LqgDesignRow {
    /// What is designed, in words.
    pub name: String,
    /// `control.lqg.modes`: the structural modes of the design model.
    pub modes: usize,
    /// `control.lqg.sensor_noise`.
    pub sensor_noise: f64,
    /// `control.lqg.control_weight`.
    pub control_weight: f64,
    /// The patch centre's x (m).
    pub x: f64,
    /// The design Mach number (the design model's open-loop Ma_c).
    pub design_mach: Option<f64>,
    /// Ma_c with the compensator joined to the study's basis (none when
    /// unstable from the range's start or stable to its end).
    pub critical_mach: Option<f64>,
    /// The search's status (`flutter`, `below_range`, ...).
    pub status: String,
    /// Ma_c minus the paper design's.
    pub gained: Option<f64>,
    /// The peak voltage for the study's disturbance (V); none when the
    /// closed loop is unstable at the disturbance's Mach number.
    pub peak_voltage: Option<f64>,
    /// Whether the closed loop without flow is stable on the study's basis.
    pub spillover_stable: Option<bool>,
    /// Its largest growth rate without flow (1/s).
    pub spillover_growth_rate: Option<f64>,
    /// The lowest unstable closed-loop frequency without flow (Hz).
    pub spillover_frequency_hz: Option<f64>,
}

/// The design study's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignStudy {
    /// The basis every run is on, in words.
    pub basis: String,
    /// Ma_c of the paper's design (Kd = 3e5, the centred patch).
    pub paper_mach: f64,
    /// The paper design's peak voltage for the disturbance: the budget (V).
    pub paper_voltage: f64,
    /// The disturbance's Mach number (0.9 times `paper_mach`).
    pub voltage_mach: f64,
    /// The designs, in the order above.
    pub designs: Vec<StudyDesign>,
    /// LQG controllers on the centred patch's point sensor: the default
    /// design, the best patch position of the scan's, and the reduced
    /// design with a fast estimator that spills over.
    pub lqg: Vec<LqgDesignRow>,
    /// Ma_c over the patch centre's x at Kd = 3e5 (point sensor at the centre).
    pub scan: Vec<ScanPoint>,
    /// What the study leaves out.
    pub notes: Vec<String>,
}

/// The plate of the study: the built-in case, on the 8 x 4 sine basis when
/// `quick` (every coordinate kept), else on its default basis, the Mach
/// range to 20 (an off-centre patch flutters above the default range).
fn plate(quick: bool) -> Config {
    let mut c = Config::default();
    if quick {
        (c.modes.x, c.modes.y, c.modes.retained) = (Some(8), Some(4), None);
    }
    c.analysis.mach_max = 20.0;
    c
}

/// Run the study (module docs); `quick` on the 8 x 4 sine basis.
pub fn design_study(quick: bool) -> Result<DesignStudy> {
    let base = plate(quick);
    let basis = if quick { "the 8 x 4 sine basis".to_string() } else { "the default basis".to_string() };
    // The paper's design and its voltage budget.
    let mut paper = base.clone();
    if let Some(c) = paper.control.as_mut() {
        c.kd = PAPER_KD;
    }
    let model = paper.validate()?;
    let sys = model.system()?;
    let paper_mach = sys
        .critical_mach()?
        .critical_mach
        .ok_or_else(|| crate::error::Error::NoFlutter("the paper's design does not flutter below Mach 20".into()))?;
    let voltage_mach = 0.9 * paper_mach;
    let paper_voltage = peak_voltage(&sys, voltage_mach, DEFAULT_VOLTAGE_DURATION)?;
    let budget = |free: &[(&str, [f64; 2])]| {
        let mut d = DesignConfig::new(free.iter().map(|(k, b)| (k.to_string(), *b)).collect());
        (d.max_voltage, d.voltage_mach, d.voltage_duration) =
            (Some(paper_voltage), Some(voltage_mach), Some(DEFAULT_VOLTAGE_DURATION));
        d
    };
    let position = [("patch.x", [0.15, 0.45]), ("patch.y", [0.1, 0.3])];
    let mut designs = Vec::new();
    // Kd alone from the paper's design.
    let mut kd = paper.clone();
    kd.design = Some(budget(&[("control.kd", [0.0, 2.0 * PAPER_KD]), position[0], position[1]]));
    designs.push(("Kd alone, point sensor at the patch centre", kd));
    // Kv alone on the patch's own strain, from a small gain.
    let mut kv = base.clone();
    if let Some(c) = kv.control.as_mut() {
        (c.kd, c.kv, c.sensor) = (0.0, 1e3, Some(SensorConfig::Strain));
    }
    kv.design = Some(budget(&[("control.kv", [0.0, 1e5]), position[0], position[1]]));
    designs.push(("Kv alone, strain sensor (the patch's own)", kv));
    let mut out = Vec::new();
    for (name, cfg) in designs {
        let report = design(&cfg.validate()?)?;
        let mut binding: Vec<String> =
            report.free.iter().filter_map(|f| f.active.as_ref().map(|a| format!("{} = {a}", f.key))).collect();
        if report.voltage.is_some_and(|v| v.active) {
            binding.push("voltage".into());
        }
        if report.growth_rate.active {
            binding.push("growth_rate".into());
        }
        let gained = report.critical_mach.map(|m| m - paper_mach);
        out.push(StudyDesign { name: name.into(), report, gained, binding });
    }
    // Ma_c over the patch centre's x at the paper's gain.
    let scan: Vec<ScanPoint> = (0..13)
        .map(|i| {
            let x = 0.15 + 0.025 * i as f64;
            let c = moved(&paper, x);
            let critical_mach =
                c.validate().and_then(|m| m.system()?.critical_mach()).ok().and_then(|r| r.critical_mach);
            ScanPoint { x, critical_mach }
        })
        .collect();
    // LQG: the default design at every scan position, the best kept; and
    // the classic lesson, few design modes with a fast estimator.
    let lqg_at = |x: f64, modes: usize, sensor_noise: f64, control_weight: f64, name: &str| -> Result<LqgDesignRow> {
        let mut c = moved(&base, x);
        let ctl = c.control.get_or_insert_with(Default::default);
        (ctl.kd, ctl.ka, ctl.kind) = (0.0, 0.0, crate::input::config::ControlKind::Lqg);
        let l = ctl.lqg.get_or_insert_with(Default::default);
        (l.modes, l.sensor_noise, l.control_weight) = (modes, sensor_noise, control_weight);
        let sys = c.validate()?.system()?;
        let r = sys.critical_mach()?;
        let sp = r.spillover.as_ref();
        Ok(LqgDesignRow {
            name: name.to_string(),
            modes,
            sensor_noise,
            control_weight,
            x,
            design_mach: r.controller.map(|c| c.design_mach),
            critical_mach: r.critical_mach,
            status: r.status.as_str().to_string(),
            gained: r.critical_mach.map(|m| m - paper_mach),
            peak_voltage: r
                .critical_mach
                .filter(|&m| m > voltage_mach)
                .map(|_| peak_voltage(&sys, voltage_mach, DEFAULT_VOLTAGE_DURATION))
                .transpose()?,
            spillover_stable: sp.map(|s| s.stable),
            spillover_growth_rate: sp.map(|s| s.max_growth_rate),
            spillover_frequency_hz: sp.and_then(|s| s.unstable_frequency_hz),
        })
    };
    let dflt = crate::input::config::LqgConfig::default();
    let (modes, noise, weight) = (dflt.modes, dflt.sensor_noise, dflt.control_weight);
    let centred = lqg_at(0.3, modes, noise, weight, "LQG (defaults), centred patch")?;
    let mut best: Option<LqgDesignRow> = None;
    for p in &scan {
        // A position whose design fails (no open-loop flutter point of the
        // design model in range) is left out of the best.
        let Ok(row) = lqg_at(p.x, modes, noise, weight, "LQG (defaults), best patch position of the scan") else {
            continue;
        };
        if row.critical_mach.is_some_and(|m| best.as_ref().is_none_or(|b| b.critical_mach.is_none_or(|bm| m > bm))) {
            best = Some(row);
        }
    }
    // The control weight of the default design `start` raised until the
    // peak voltage is within the budget: decades up from the default, then
    // bisection on log10 r (BUDGET_BISECTIONS halvings of a decade). `None`
    // when no weight up to DECADES decades above the default keeps the loop
    // stable at the disturbance's Mach number within the budget.
    let within = |row: &LqgDesignRow| row.peak_voltage.is_some_and(|v| v <= paper_voltage);
    let within_budget = |start: &LqgDesignRow, name: &str| -> Result<Option<LqgDesignRow>> {
        let at = |log_r: f64| lqg_at(start.x, modes, noise, 10f64.powf(log_r), name);
        let (mut lo, mut hi) = (weight.log10(), weight.log10());
        if within(start) {
            return Ok(Some(LqgDesignRow { name: name.to_string(), ..start.clone() }));
        }
        let mut found = None;
        for _ in 0..DECADES {
            hi += 1.0;
            let r = at(hi)?;
            if within(&r) {
                found = Some(r);
                break;
            }
            lo = hi;
        }
        let Some(mut best) = found else { return Ok(None) };
        for _ in 0..BUDGET_BISECTIONS {
            let mid = 0.5 * (lo + hi);
            let r = at(mid)?;
            if within(&r) {
                (hi, best) = (mid, r);
            } else {
                lo = mid;
            }
        }
        Ok(Some(best))
    };
    let budget_centred = within_budget(&centred, "LQG, control_weight raised to the paper's voltage, centred patch")?;
    let budget_best = match &best {
        Some(b) => within_budget(b, "LQG, control_weight raised to the paper's voltage, best scan position")?,
        None => None,
    };
    let mut lqg = vec![centred];
    lqg.extend(best);
    lqg.extend(budget_centred);
    lqg.extend(budget_best);
    lqg.push(lqg_at(
        0.3,
        4,
        1e-9,
        weight,
        "LQG on 4 design modes, fast estimator (sensor_noise 1e-9), checked on the study's basis",
    )?);
    Ok(DesignStudy {
        basis,
        paper_mach,
        paper_voltage,
        voltage_mach,
        designs: out,
        lqg,
        scan,
        notes: vec![
            "the patch's size is kept (0.2 x 0.2 m); its centre and one gain are free".into(),
            "an LQG controller is designed by its weights, not optimised: its rows are the default weights at the \
             centred patch and at the best of the scan's positions, the same two with the control weight raised \
             until the peak voltage is within the paper's, and a 4-mode design with a fast estimator"
                .into(),
        ],
    })
}

/// `c` with its one patch's centre moved to `x` (its size kept).
fn moved(c: &Config, x: f64) -> Config {
    let mut c = c.clone();
    if let Some(crate::input::config::Patches::One(p)) = c.patch.as_mut() {
        let half = 0.5 * (p.x[1] - p.x[0]);
        p.x = [x - half, x + half];
    }
    c
}

/// The file names of the study's outputs: the table, the report, the figure.
pub const DESIGN_STUDY_FILES: [&str; 3] = ["design_study.md", "design_study.json", "design_study.svg"];

impl DesignStudy {
    /// The study as a Markdown table: each design's gain, position, Ma_c,
    /// Ma_c gained over the paper's design, peak voltage and the
    /// constraints that bind.
    pub fn table(&self) -> String {
        let mut out = format!(
            "# Design study of the paper's plate ({})\n\n\
             The paper's design (Kd = 3e5 V/m, the centred patch): Ma_c {:.6}; its peak voltage for 1 mm of the \
             first mode at rest at Mach {:.4} (0.05 s), {:.1} V, is every design's budget.\n\n\
             | design | gain | patch centre (m) | Ma_c | gained | peak voltage (V) | binds | converged check |\n\
             |---|---|---|---|---|---|---|---|\n",
            self.basis, self.paper_mach, self.voltage_mach, self.paper_voltage
        );
        for d in &self.designs {
            let r = &d.report;
            let value = |k: &str| r.free.iter().find(|f| f.key == k).map_or(f64::NAN, |f| f.value);
            let gain = r
                .free
                .iter()
                .find(|f| f.key.starts_with("control."))
                .map_or(String::new(), |f| format!("{} = {:.4e}", f.key.trim_start_matches("control."), f.value));
            let m = |v: Option<f64>| v.map_or("none".to_string(), |v| format!("{v:.6}"));
            let _ = writeln!(
                out,
                "| {} | {gain} | ({:.4}, {:.4}) | {} | {} | {:.1} | {} | {} |",
                d.name,
                value("patch.x"),
                value("patch.y"),
                m(r.critical_mach),
                d.gained.map_or("none".into(), |g| format!("{g:+.4}")),
                r.voltage.map_or(f64::NAN, |v| v.value),
                if d.binding.is_empty() { "none (a kink of Ma_c)".to_string() } else { d.binding.join(", ") },
                r.check.as_ref().and_then(|c| c.critical_mach).map_or("none".into(), |m| format!("{m:.6}")),
            );
        }
        let _ = write!(
            out,
            "\n| LQG controller | design modes | control weight | patch centre x (m) | design Mach | Ma_c | gained | \
             peak voltage (V) | closed loop without flow |\n|---|---|---|---|---|---|---|---|---|\n"
        );
        for l in &self.lqg {
            let m = |v: Option<f64>| v.map_or("none".to_string(), |v| format!("{v:.6}"));
            let spill = match (l.spillover_stable, l.spillover_growth_rate, l.spillover_frequency_hz) {
                (Some(true), _, _) => "stable".to_string(),
                (Some(false), Some(g), Some(f)) => format!("UNSTABLE: {g:.3e} 1/s at {f:.1} Hz"),
                (Some(false), Some(g), None) => format!("UNSTABLE: {g:.3e} 1/s"),
                _ => "not checked".to_string(),
            };
            let _ = writeln!(
                out,
                "| {} | {} | {:.3e} | {:.4} | {} | {} ({}) | {} | {} | {spill} |",
                l.name,
                l.modes,
                l.control_weight,
                l.x,
                m(l.design_mach),
                m(l.critical_mach),
                l.status,
                l.gained.map_or("none".into(), |g| format!("{g:+.4}")),
                l.peak_voltage.map_or("none".into(), |v| format!("{v:.1}")),
            );
        }
        for n in &self.notes {
            let _ = writeln!(out, "\nNote: {n}.");
        }
        out
    }

    /// Ma_c over the patch centre's x at the paper's gain, with each
    /// design's position marked.
    pub fn panel(&self) -> Panel {
        let points = self.scan.iter().map(|p| (p.x, p.critical_mach.unwrap_or(f64::NAN))).collect();
        let marks = self
            .designs
            .iter()
            .filter_map(|d| {
                let x = d.report.free.iter().find(|f| f.key == "patch.x")?.value;
                Some(Mark { label: d.name.clone(), at: (x, d.report.critical_mach?) })
            })
            .chain([Mark { label: "the paper's design".into(), at: (0.3, self.paper_mach) }])
            .collect();
        Panel {
            title: format!("Ma_c over the patch position, Kd = 3e5 V/m ({})", self.basis),
            x_label: "patch centre x [m]".into(),
            y_label: "Ma_c [-]".into(),
            curves: vec![Curve { label: "Kd = 3e5, point sensor at the centre".into(), points, color: 0, dots: true }],
            marks,
            zero_line: false,
        }
    }
}
