//! `aeroplate reproduce --output-dir DIR`: every table and figure of the
//! paper (Table 1, Figs. 3 to 15), each as a CSV and an SVG plot, and
//! `report.md` setting the computed numbers beside the paper's
//! (`data/*.csv`, compiled in), with the basis used and a convergence
//! column: the same result with a larger basis; the patch figures also
//! carry a converged column, the spline basis graded to the patch edges
//! with its own error estimate.
//!
//! Bases ([`Plan::full`]): with the patch, 24 x 8 sine modes reduced to
//! their lowest 24 structural modes (`modes.retained`), checked against
//! 48 x 16 reduced to 40 (the built-in default, whose convergence levels
//! keep the patch edges' phase); without it (Table 1,
//! Figs. 3 and 4) the sine modes are the structural modes, 6 x 6 and 10 x 3,
//! checked against 10 x 10 and 20 x 6. The time responses (Figs. 6, 7, 9,
//! 10, 12, 13, 15) are taken at the presets' fractions of the computed
//! uncontrolled Ma_c, since the paper's 3.08 and 3.09 are fractions of its own.

use crate::load::CliError;
use crate::output::write_file;
use crate::plot::{self, Curve, Panel};
use crate::response::{self, MachChoice};
use crate::study as rows;
use crate::sweep::{self, SweepData};
use aeroplate::input::discretization::Kind;
use aeroplate::input::presets::{self, Figure, Series};
use aeroplate::studies::study::{Axis, Compute, Study, StudyPoint};
use aeroplate::{Config, FlutterResult, FlutterStatus};
use rayon::prelude::*;
use std::fmt::Write;
use std::path::Path;

const PAPER_TABLE1: &str = include_str!("../../../data/table1.csv");
const PAPER_FLUTTER: &str = include_str!("../../../data/paper_flutter.csv");

/// (x, y, retained) of a basis.
type Basis = (usize, usize, Option<usize>);

/// The bases (used, larger) of each kind of case and the coarsest Mach step of the sweeps.
pub struct Plan {
    /// Table 1 (no patch).
    pub table1: (Basis, Basis),
    /// Figs. 3 and 4 (no patch).
    pub plain: (Basis, Basis),
    /// Figs. 5, 8, 11, 14 (with the patch).
    pub patch: (Basis, Basis),
    /// Figs. 5, 8, 11, 14 again on the spline basis graded to the patch
    /// edges (spans, grading levels): the converged column (`None`: not
    /// computed, as in the quick plan).
    pub spline: Option<(usize, usize)>,
    /// Mach step of the sweeps.
    pub step: f64,
    /// Whether this is the quick plan (said in the report).
    pub quick: bool,
    /// `--set` overrides applied to every case before its series and basis.
    pub sets: Vec<String>,
}

impl Plan {
    /// The bases of the module docs.
    pub fn full() -> Plan {
        Plan {
            table1: ((6, 6, None), (10, 10, None)),
            plain: ((10, 3, None), (20, 6, None)),
            patch: ((24, 8, Some(24)), (48, 16, Some(40))),
            spline: Some((48, 2)),
            step: 0.05,
            quick: false,
            sets: Vec::new(),
        }
    }
    /// Small bases and a coarse sweep, for smoke tests: the numbers are
    /// not converged (the report says so).
    pub fn quick() -> Plan {
        Plan {
            table1: ((6, 6, None), (8, 8, None)),
            plain: ((6, 2, None), (8, 3, None)),
            patch: ((8, 4, Some(12)), (10, 4, Some(16))),
            spline: None,
            step: 0.25,
            quick: true,
            sets: Vec::new(),
        }
    }

    /// A preset's config on the paper's method (the sine basis, unless the
    /// overrides say otherwise), with the overrides applied.
    fn base(&self, c: &Config) -> Result<Config, CliError> {
        let mut c = c.clone();
        if c.discretization.kind == Kind::Auto {
            c.discretization.kind = Kind::Sine;
        }
        crate::load::apply(c, &self.sets)
    }
}

fn with_basis(c: &Config, b: Basis) -> Config {
    let mut c = c.clone();
    (c.modes.x, c.modes.y, c.modes.retained) = (Some(b.0), Some(b.1), b.2);
    c
}

fn basis_text(b: Basis) -> String {
    match b.2 {
        Some(k) => format!("{} x {} -> {k}", b.0, b.1),
        None => format!("{} x {}", b.0, b.1),
    }
}

fn rows_of(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .skip(1)
        .map(|l| l.split(',').map(|s| s.trim().to_string()).collect())
        .collect()
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map(|v| format!("{v:.digits$}")).unwrap_or_else(|| "-".into())
}

/// The files written, in order, announced on stdout.
struct Written {
    dir: std::path::PathBuf,
    files: Vec<String>,
}

impl Written {
    fn put(&mut self, name: &str, text: &str) -> Result<(), CliError> {
        write_file(&self.dir.join(name), text.as_bytes(), "--output-dir")?;
        self.files.push(name.into());
        Ok(())
    }
    fn plot(&mut self, name: &str, panels: &[Panel]) -> Result<(), CliError> {
        plot::render(&self.dir.join(name), panels)?;
        self.files.push(name.into());
        Ok(())
    }
}

/// Run every case into `dir`.
pub fn run(dir: &Path, threads: Option<usize>, plan: &Plan) -> Result<(), CliError> {
    // The overrides are checked on every preset before the folder is created.
    for p in presets::all() {
        plan.base(&p.config)?.validate().map(crate::load::limited)?;
    }
    std::fs::create_dir_all(dir).map_err(|e| {
        CliError::from(aeroplate::Error::invalid("--output-dir", dir.display(), format!("cannot create: {e}")))
    })?;
    let mut w = Written { dir: dir.to_path_buf(), files: Vec::new() };
    let mut md = String::from(
        "# The paper's tables and figures, reproduced\n\n\
         Written by `aeroplate reproduce`. Model: Kirchhoff plate, first-order piston theory, the \
         equations of MODEL.md. The paper does not state the air density, the speed of sound, the \
         number of modes or the GPL pattern of Section 4.3; this run uses the built-in values \
         (sea-level air 1.225 kg/m^3, 340 m/s; X-GPL), so absolute Mach numbers differ from the \
         paper's while the trends can be compared. Each result gives the basis it used and the same \
         result with a larger basis (the convergence column).\n\n",
    );
    if !plan.sets.is_empty() {
        let _ = writeln!(md, "Overrides applied to every case: `--set {}`.\n", plan.sets.join("` `--set "));
    }
    if plan.quick {
        md.push_str(
            "**Quick run (`--quick`): small bases and a coarse Mach step; the numbers are not converged.**\n\n",
        );
    }
    table1(&mut w, &mut md, plan)?;
    fig3_fig4(&mut w, &mut md, threads, plan)?;
    eigen_figures(&mut w, &mut md, threads, plan)?;
    w.put("report.md", &md)?;
    let mut out = String::new();
    for f in &w.files {
        let _ = writeln!(out, "wrote {}", dir.join(f).display());
    }
    crate::output::write_all(None, &out)
}

fn table1(w: &mut Written, md: &mut String, plan: &Plan) -> Result<(), CliError> {
    let p = presets::preset("table1")?;
    let Figure::Frequencies { series, modes } = &p.figure else { return Ok(()) };
    let paper = rows_of(PAPER_TABLE1);
    let lookup = |pattern: &str, source: &str, m: (usize, usize)| {
        paper
            .iter()
            .find(|r| r[0] == pattern && r[1] == source && r[2] == m.0.to_string() && r[3] == m.1.to_string())
            .map(|r| r[4].clone())
            .unwrap_or_else(|| "-".into())
    };
    let mut csv =
        String::from("pattern,p,q,omega_bar,omega_bar_larger_basis,omega_bar_mindlin,paper,song_fsdt,ansys\n");
    let _ = write!(
        md,
        "## Table 1: dimensionless frequencies omega h sqrt(rho_M/E_M)\n\nSquare plate a = b = 0.45 m, \
         h = 0.045 m, g = 1 %, no patch. Basis {} (larger: {}).\n\n\
         Computed by Kirchhoff theory (the paper's) and by Mindlin theory (FSDT, shear factor 5/6, \
         rotary inertia; docs/theory-mindlin.md).\n\n\
         | pattern | (p,q) | Kirchhoff | larger basis | Mindlin | paper | Song et al. (FSDT) | ANSYS |\n|---|---|---|---|---|---|---|---|\n",
        basis_text(plan.table1.0),
        basis_text(plan.table1.1)
    );
    let mut curves = Vec::new();
    for (si, s) in series.iter().enumerate() {
        let base = s.apply(&plan.base(&p.config)?)?;
        let small = with_basis(&base, plan.table1.0).validate().map(crate::load::limited)?.system()?.natural_modes();
        let large = with_basis(&base, plan.table1.1).validate().map(crate::load::limited)?.system()?.natural_modes();
        let mindlin = with_basis(&base, plan.table1.0)
            .with_value("analysis.theory", "mindlin")?
            .validate()
            .map(crate::load::limited)?
            .system()?
            .natural_modes();
        let find =
            |ms: &[aeroplate::NaturalMode], m: (usize, usize)| ms.iter().find(|n| (n.p, n.q) == m).map(|n| n.omega_bar);
        let mut pts = Vec::new();
        for (k, &m) in modes.iter().enumerate() {
            let (a, b, fsdt) = (find(&small, m), find(&large, m), find(&mindlin, m));
            let cells =
                [lookup(&s.label, "paper", m), lookup(&s.label, "Song et al. (FSDT)", m), lookup(&s.label, "ANSYS", m)];
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{},{}",
                s.label,
                m.0,
                m.1,
                opt(a, 6),
                opt(b, 6),
                opt(fsdt, 6),
                cells.join(",")
            );
            let _ = writeln!(
                md,
                "| {} | ({},{}) | {} | {} | {} | {} | {} | {} |",
                s.label,
                m.0,
                m.1,
                opt(a, 4),
                opt(b, 4),
                opt(fsdt, 4),
                cells[0],
                cells[1],
                cells[2]
            );
            if let Some(a) = a {
                pts.push(((k + 1) as f64, a));
            }
        }
        curves.push(Curve { label: format!("{} computed", s.label), points: pts, color: si, dots: true });
        let paper_pts: Vec<(f64, f64)> = modes
            .iter()
            .enumerate()
            .filter_map(|(k, &m)| lookup(&s.label, "paper", m).parse().ok().map(|v| ((k + 1) as f64, v)))
            .collect();
        curves.push(Curve { label: format!("{} paper", s.label), points: paper_pts, color: si + 3, dots: true });
    }
    md.push_str(
        "\nKirchhoff theory neglects shear and rotary inertia: it is above the FSDT values, most for the \
         higher modes of this thick plate (h/a = 0.1). Mindlin theory reproduces Song et al.'s epoxy row to \
         four digits; their X and O rows are not reproduced with the stated parameters (X +1.5 to +2.1 %, \
         O -3.8 to -4.4 %): see docs/theory-mindlin.md.\n\n",
    );
    w.put("table1.csv", &csv)?;
    let panel = Panel {
        title: "Table 1: dimensionless frequencies".into(),
        x_label: "mode number (1,1) (2,1) (2,2) (3,1) (3,2) [-]".into(),
        y_label: "omega_bar = omega h sqrt(rho_M/E_M) [-]".into(),
        curves,
        marks: Vec::new(),
        zero_line: false,
    };
    w.plot("table1.svg", &[panel])?;
    let _ = writeln!(md, "Files: `table1.csv`, `table1.svg`.\n");
    Ok(())
}

fn run_study(cfg: &Config, vary: &[String], threads: Option<usize>) -> Result<(Study, Vec<StudyPoint>), CliError> {
    let axes = vary.iter().map(|v| Axis::parse(v)).collect::<aeroplate::Result<Vec<_>>>()?;
    let study = Study::new(&cfg.validate().map(crate::load::limited)?, axes, Compute::Both, threads)?;
    let points = std::sync::Mutex::new(Vec::new());
    study.run(|p| {
        if let Ok(mut v) = points.lock() {
            v.push(p);
        }
    })?;
    let mut points = points.into_inner().map_err(|_| aeroplate::Error::Solver("a worker thread panicked".into()))?;
    points.sort_by_key(|p| p.index);
    Ok((study, points))
}

fn fig3_fig4(w: &mut Written, md: &mut String, threads: Option<usize>, plan: &Plan) -> Result<(), CliError> {
    let p = presets::preset("fig4")?;
    let Figure::Study { vary, .. } = &p.figure else { return Ok(()) };
    let base = plan.base(&p.config)?;
    let (_, small) = run_study(&with_basis(&base, plan.plain.0), vary, threads)?;
    let (_, large) = run_study(&with_basis(&base, plan.plain.1), vary, threads)?;
    let omega = |pt: &StudyPoint| pt.outcome.as_ref().ok()?.frequencies.as_ref()?.first().map(|m| m.omega);
    let ma = |pt: &StudyPoint| rows::plotted(pt, true);
    let status = |pt: &StudyPoint| {
        pt.outcome
            .as_ref()
            .ok()
            .and_then(|r| r.flutter.as_ref())
            .map(|f| f.status)
            .unwrap_or(FlutterStatus::NoneInRange)
    };
    // omega_M: the pure-epoxy point (g = 0) of the same pattern.
    let reference = |pts: &[StudyPoint], pattern: &toml::Value| {
        pts.iter().find(|q| q.values[0].as_float() == Some(0.0) && &q.values[1] == pattern).and_then(omega)
    };
    let mut csv3 = String::from(
        "weight_fraction,pattern,omega_bar1,relative_change_percent,relative_change_percent_larger_basis\n",
    );
    let mut csv4 =
        String::from("weight_fraction,pattern,status,critical_mach,critical_mach_plotted,critical_mach_larger_basis\n");
    let _ = write!(
        md,
        "## Figs. 3 and 4: GPL weight fraction, X vs O (Section 4.2 plate, no patch)\n\n\
         Fig. 3 plots (omega - omega_M)/omega_M x 100 % of the fundamental frequency; Fig. 4 the \
         critical Mach number (Ma_c <= 1.5 shown as 1.5, as in the paper). Basis {} (larger: {}). \
         The paper gives these as figures only: compare the trends (both rise with g; X above O).\n\n\
         | g | pattern | change % | larger basis | Ma_c | larger basis |\n|---|---|---|---|---|---|\n",
        basis_text(plan.plain.0),
        basis_text(plan.plain.1)
    );
    let mut c3: Vec<Curve> = Vec::new();
    let mut c4: Vec<Curve> = Vec::new();
    for (a, b) in small.iter().zip(&large) {
        let g = a.values[0].as_float().unwrap_or(f64::NAN);
        let pat = rows::value_text(&a.values[1]);
        let change =
            |pts: &[StudyPoint], pt: &StudyPoint| Some(100.0 * (omega(pt)? / reference(pts, &pt.values[1])? - 1.0));
        let (ch_a, ch_b) = (change(&small, a), change(&large, b));
        let ma_raw = a.outcome.as_ref().ok().and_then(|r| r.flutter.as_ref()).and_then(|f| f.critical_mach);
        let omega_bar =
            a.outcome.as_ref().ok().and_then(|r| r.frequencies.as_ref()).and_then(|m| m.first()).map(|m| m.omega_bar);
        let _ = writeln!(csv3, "{g},{pat},{},{},{}", opt(omega_bar, 6), opt(ch_a, 4), opt(ch_b, 4));
        let _ =
            writeln!(csv4, "{g},{pat},{},{},{},{}", status(a).as_str(), opt(ma_raw, 6), opt(ma(a), 6), opt(ma(b), 6));
        let _ = writeln!(
            md,
            "| {g} | {pat} | {} | {} | {} | {} |",
            opt(ch_a, 2),
            opt(ch_b, 2),
            opt(ma(a), 3),
            opt(ma(b), 3)
        );
        for (curves, y) in [(&mut c3, ch_a), (&mut c4, ma(a))] {
            let label = format!("{pat}-GPL");
            let Some(y) = y else { continue };
            match curves.iter_mut().find(|c| c.label == label) {
                Some(c) => c.points.push((g, y)),
                None => {
                    let color = curves.len();
                    curves.push(Curve { label, points: vec![(g, y)], color, dots: true });
                }
            }
        }
    }
    w.put("fig3.csv", &csv3)?;
    w.put("fig4.csv", &csv4)?;
    let panel = |title: &str, y: &str, curves: Vec<Curve>| Panel {
        title: title.into(),
        x_label: "GPL weight fraction g [-]".into(),
        y_label: y.into(),
        curves,
        marks: Vec::new(),
        zero_line: false,
    };
    w.plot("fig3.svg", &[panel("Fig. 3: relative frequency change", "(omega - omega_M)/omega_M [%]", c3)])?;
    w.plot("fig4.svg", &[panel("Fig. 4: critical Mach number", "critical Mach number Ma_c [-]", c4)])?;
    md.push_str("\nFiles: `fig3.csv`, `fig3.svg`, `fig4.csv`, `fig4.svg`.\n\n");
    Ok(())
}

fn paper_mach(kd: f64, ka: f64) -> String {
    rows_of(PAPER_FLUTTER)
        .iter()
        .find(|r| r.len() > 3 && r[1].parse::<f64>().ok() == Some(kd) && r[2].parse::<f64>().ok() == Some(ka))
        .map(|r| if r[3].is_empty() { "(not stated)".to_string() } else { r[3].clone() })
        .unwrap_or_else(|| "-".into())
}

/// Branches written to each figure's CSV (the lowest; the plots show two).
const CSV_BRANCHES: usize = 8;

/// One gain set of the eigenvalue figures, computed once for every figure it appears in.
struct GainCase {
    series: Series,
    flutter: FlutterResult,
    larger: FlutterResult,
    /// Extrapolation in the basis size from coarser levels of the larger basis.
    extrapolated: Option<aeroplate::studies::convergence::Extrapolation>,
    /// The spline basis' result and its own report (the converged column).
    spline: Option<(FlutterResult, Option<aeroplate::studies::convergence::Extrapolation>)>,
    sweep: Option<SweepData>,
}

/// `c` on the spline basis of `plan` (40 retained modes, the spline default).
fn on_spline(c: &Config, (spans, levels): (usize, usize)) -> Config {
    let mut c = c.clone();
    c.discretization.kind = Kind::Spline;
    (c.modes.x, c.modes.y) = (None, None);
    (c.discretization.spans, c.discretization.levels) = (Some(spans), Some(levels));
    c.modes.retained = None;
    c
}

fn eigen_figures(w: &mut Written, md: &mut String, threads: Option<usize>, plan: &Plan) -> Result<(), CliError> {
    let figures = ["fig5", "fig8", "fig11", "fig14"].map(presets::preset);
    let figures = figures.into_iter().collect::<aeroplate::Result<Vec<_>>>()?;
    let mut unique: Vec<Series> = Vec::new();
    let mut range = (f64::INFINITY, 0.0f64, f64::INFINITY);
    for p in &figures {
        if let Figure::Sweep { mach, series } = &p.figure {
            range = (range.0.min(mach.0), range.1.max(mach.1), range.2.min(mach.2));
            for s in series {
                if !unique.iter().any(|u| u.label == s.label) {
                    unique.push(s.clone());
                }
            }
        }
    }
    let base = plan.base(&figures[0].config)?;
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        pool = pool.num_threads(n);
    }
    let pool = pool.build().map_err(|e| aeroplate::Error::Solver(format!("cannot start the worker threads: {e}")))?;
    // Critical points first (search up to Mach 30): the sweep range must hold the largest.
    let systems: Vec<(Series, aeroplate::AeroelasticSystem, Config)> = unique
        .iter()
        .map(|s| {
            let mut c = s.apply(&base)?;
            c.analysis.mach_max = 30.0;
            let sys = with_basis(&c, plan.patch.0).validate().map(crate::load::limited)?.system()?;
            Ok((s.clone(), sys, c))
        })
        .collect::<Result<_, CliError>>()?;
    let mut cases: Vec<GainCase> = pool.install(|| {
        systems
            .par_iter()
            .map(|(s, sys, c)| {
                let flutter = sys.critical_mach()?;
                let (larger, conv) = aeroplate::studies::convergence::critical_mach_converged(
                    &with_basis(c, plan.patch.1).validate().map(crate::load::limited)?,
                )?;
                let spline = match plan.spline {
                    Some(sp) => {
                        let (r, conv) = aeroplate::studies::convergence::critical_mach_converged(
                            &on_spline(c, sp).validate().map(crate::load::limited)?,
                        )?;
                        Some((r, conv.extrapolation))
                    }
                    None => None,
                };
                Ok(GainCase {
                    series: s.clone(),
                    flutter,
                    larger,
                    extrapolated: conv.extrapolation,
                    spline,
                    sweep: None,
                })
            })
            .collect::<aeroplate::Result<Vec<_>>>()
    })?;
    let top = cases.iter().filter_map(|c| c.flutter.critical_mach).fold(range.1, |a, m| a.max(1.15 * m));
    // The plan's step (coarser than the presets' 0.01, to keep the run short).
    let step = range.2.max(plan.step);
    let machs = aeroplate::studies::study::parse_range(
        "--mach",
        &format!("{}:{}:{}", range.0, (top * 10.0).ceil() / 10.0, step),
    )?;
    let sweeps: Vec<aeroplate::analysis::tracking::BranchSweep> = pool.install(|| {
        systems.par_iter().map(|(_, sys, _)| sys.track_branches(&machs)).collect::<aeroplate::Result<Vec<_>>>()
    })?;
    for ((case, sweep), (_, sys, _)) in cases.iter_mut().zip(sweeps).zip(&systems) {
        let (mx, my) = sys.model().discretization().size();
        case.sweep = Some(SweepData { sweep, flutter: case.flutter.clone(), modes: (mx, my, sys.dof()) });
    }
    for p in &figures {
        let Figure::Sweep { series, .. } = &p.figure else { continue };
        eigen_figure(w, md, p.name, p.title, series, &cases, plan)?;
    }
    response_figures(w, md, &systems, &cases, plan)
}

/// Record length and samples of the response figures: about 37 cycles of
/// the ~150 Hz flutter mode, 10 samples a cycle.
const RESPONSE: (f64, usize) = (0.25, 2501);

/// max |w| over the samples `range` of a record.
fn peak(w: &[f64], range: std::ops::Range<usize>) -> f64 {
    w[range].iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// Figs. 6, 7, 9, 10, 12, 13, 15: the centre deflection from 1 mm of
/// r_(1,1), at the presets' fractions of the computed uncontrolled Ma_c
/// (the paper's 3.08 and 3.09 are 0.997 and 1.0 of its Ma_c = 3.09).
fn response_figures(
    w: &mut Written,
    md: &mut String,
    systems: &[(Series, aeroplate::AeroelasticSystem, Config)],
    cases: &[GainCase],
    plan: &Plan,
) -> Result<(), CliError> {
    let uncontrolled =
        cases
            .iter()
            .find(|c| gains_of(&c.series) == (0.0, 0.0))
            .and_then(|c| c.flutter.critical_mach)
            .ok_or_else(|| aeroplate::Error::Solver("no uncontrolled flutter point for the response figures".into()))?;
    let _ = write!(
        md,
        "## Time responses (Figs. 6, 7, 9, 10, 12, 13, 15)\n\nCentre deflection w(a/2, b/2, t) from rest with \
         r_(1,1)(0) = 1 mm, {} s sampled {} times, basis {}. The paper's Mach numbers 3.08 and 3.09 are 0.997 and 1.0 of \
         its Ma_c = 3.09; here the same fractions of the computed uncontrolled Ma_c = {uncontrolled:.4}. Amplitude \
         ratio: max |w| over the last fifth of the record over max |w| over the first fifth (below 1: decaying). \
         Independent check: the leading eigenvalue's Re(lambda) at that Mach number (negative: decaying).\n\n\
         | figure | gains | Mach | fraction of Ma_c | amplitude ratio | max Re(lambda) [1/s] | peak voltage [V] |\n\
         |---|---|---|---|---|---|---|\n",
        RESPONSE.0,
        RESPONSE.1,
        basis_text(plan.patch.0)
    );
    for name in ["fig6", "fig7", "fig9", "fig10", "fig12", "fig13", "fig15"] {
        let p = presets::preset(name)?;
        let Figure::Response { relative_to_critical, series, .. } = &p.figure else { continue };
        let chosen: Vec<(String, aeroplate::AeroelasticSystem)> = series
            .iter()
            .map(|s| match systems.iter().find(|(u, _, _)| u.label == s.label) {
                Some((_, sys, _)) => Ok((s.label.clone(), sys.clone())),
                None => Ok((
                    s.label.clone(),
                    with_basis(&s.apply(&plan.base(&p.config)?)?, plan.patch.0)
                        .validate()
                        .map(crate::load::limited)?
                        .system()?,
                )),
            })
            .collect::<Result<_, CliError>>()?;
        let machs: Vec<MachChoice> =
            relative_to_critical.iter().map(|r| MachChoice::Absolute((r * uncontrolled * 1e4).round() / 1e4)).collect();
        let spec = aeroplate::ResponseSpec::new(0.0, RESPONSE.0, RESPONSE.1);
        let runs = response::execute(&chosen, &machs, &spec)?;
        let n = RESPONSE.1;
        for r in &runs {
            let mach = r.response.mach.unwrap_or(f64::NAN);
            let sys = &chosen.iter().find(|(l, _)| *l == r.label).map(|c| &c.1);
            let growth = match sys {
                Some(sys) => Some(sys.max_real_part(mach)?),
                None => None,
            };
            let wv = &r.response.probes[0].w;
            let ratio = peak(wv, 4 * n / 5..n) / peak(wv, 0..n / 5);
            let _ = writeln!(
                md,
                "| {name} | {} | {mach:.4} | {:.4} | {ratio:.3} | {} | {} |",
                r.label,
                mach / uncontrolled,
                opt(growth, 3),
                opt(r.response.peak_voltage, 2)
            );
        }
        w.put(&format!("{name}.csv"), &response::csv_text(&runs))?;
        w.plot(&format!("{name}.svg"), &response::panels(p.title, &runs))?;
    }
    md.push_str(
        "\nFiles: `fig6.csv` ... `fig15.csv` (one column per curve: w in m, the control voltage in V), \
         `fig6.svg` ... `fig15.svg`.\n",
    );
    Ok(())
}

fn eigen_figure(
    w: &mut Written,
    md: &mut String,
    name: &str,
    title: &str,
    series: &[Series],
    cases: &[GainCase],
    plan: &Plan,
) -> Result<(), CliError> {
    let _ = write!(
        md,
        "## {title}\n\nBasis {} (larger: {}; extrapolated: from four levels of the larger basis at the same x:y ratio, \
         fitted order, see docs/convergence.md). Converged: {}.\n\n\
         | gains | computed Ma_c | larger basis | change | extrapolated | converged (spline) | \
         flutter frequency [Hz] | coalescing modes | paper Ma_c |\n|---|---|---|---|---|---|---|---|---|\n",
        basis_text(plan.patch.0),
        basis_text(plan.patch.1),
        match plan.spline {
            Some((spans, levels)) => format!(
                "the spline basis graded to the patch edges ({spans} base spans, {levels} grading levels, 40 retained \
                 modes) with its own report (docs/spline.md)"
            ),
            None => "not computed in the quick plan".into(),
        }
    );
    let mut csv = sweep::csv_header(true);
    let mut runs: Vec<(String, &SweepData)> = Vec::new();
    for s in series {
        let Some(c) = cases.iter().find(|c| c.series.label == s.label) else { continue };
        let Some(d) = c.sweep.as_ref() else { continue };
        csv.push_str(&sweep::csv_rows(d, Some(&s.label), CSV_BRANCHES));
        let (kd, ka) = gains_of(s);
        let (fl, large) = (&c.flutter, &c.larger);
        let change = match (fl.critical_mach, large.critical_mach) {
            (Some(a), Some(b)) => format!("{:+.2} %", 100.0 * (b - a) / a),
            _ => "-".into(),
        };
        let pair = fl.coalescing_modes.map(|m| format!("({},{}) + ({},{})", m[0].0, m[0].1, m[1].0, m[1].1));
        let ext = c.extrapolated.map(|e| format!("{:.3} +- {:.3}", e.limit, e.error)).unwrap_or_else(|| "-".into());
        let converged = match &c.spline {
            Some((r, _)) if r.spillover.as_ref().is_some_and(|s| !s.stable) => {
                let s = r.spillover.as_ref().expect("checked");
                match (s.unstable_mode, s.unstable_frequency_hz) {
                    (Some((p, q)), Some(f)) => format!("spillover: ({p},{q}) unstable without flow, {f:.0} Hz"),
                    _ => "spillover: unstable without flow".into(),
                }
            }
            Some((_, Some(e))) => format!("{:.6} +- {:.6}", e.limit, e.error),
            Some((r, None)) => opt(r.critical_mach, 4),
            None => "-".into(),
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            s.label,
            opt(fl.critical_mach, 3),
            opt(large.critical_mach, 3),
            change,
            ext,
            converged,
            opt(fl.flutter_frequency_hz, 1),
            pair.unwrap_or_else(|| "-".into()),
            paper_mach(kd, ka)
        );
        runs.push((s.label.clone(), d));
    }
    w.put(&format!("{name}.csv"), &csv)?;
    let fig = format!("Fig. {}", name.trim_start_matches("fig"));
    w.plot(&format!("{name}.svg"), &sweep::panels(&fig, &runs, 2))?;
    let _ = writeln!(
        md,
        "\nFiles: `{name}.csv` (the lowest {CSV_BRANCHES} branches), `{name}.svg` (the lowest two branches).\n"
    );
    Ok(())
}

fn gains_of(s: &Series) -> (f64, f64) {
    let get = |k: &str| s.set.iter().find(|(key, _)| key == k).and_then(|(_, v)| v.parse().ok()).unwrap_or(0.0);
    (get("control.kd"), get("control.ka"))
}
