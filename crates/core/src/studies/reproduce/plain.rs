//! Figs. 3 and 4: the GPL weight fraction g for the X and O patterns on
//! the Section 4.2 plate without a patch: the relative change of the
//! fundamental frequency against the pure-epoxy plate (Fig. 3) and the
//! critical Mach number (Fig. 4), each on two bases.

use super::{basis_text, opt, with_basis, Outputs, Plan};
use crate::analysis::flutter::FlutterStatus;
use crate::error::{Error, Result};
use crate::input::config::Config;
use crate::input::presets::{self, Figure};
use crate::studies::chart::{plotted, Curve, Panel};
use crate::studies::study::{Axis, Compute, Study, StudyPoint};
use crate::studies::tables::{csv_records, Num};
use std::fmt::Write;

/// One point (g, pattern) of Figs. 3 and 4.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PlainRow {
    /// GPL weight fraction g.
    pub weight_fraction: f64,
    /// GPL pattern (`X`, `O`).
    pub pattern: String,
    /// Dimensionless fundamental frequency omega_bar_1.
    pub omega_bar1: Option<f64>,
    /// (omega_1 - omega_M)/omega_M x 100 %, omega_M of the pure-epoxy plate (g = 0) of the same pattern.
    pub relative_change_percent: Option<f64>,
    /// The same on the larger basis.
    pub relative_change_percent_larger_basis: Option<f64>,
    /// The flutter search's outcome.
    pub status: FlutterStatus,
    /// Ma_c as found (`None` unless `status` is flutter).
    pub critical_mach: Option<f64>,
    /// Ma_c as plotted: Ma_c <= mach_min shown as mach_min, as in the paper.
    pub critical_mach_plotted: Option<f64>,
    /// The plotted Ma_c on the larger basis.
    pub critical_mach_larger_basis: Option<f64>,
}

/// A row of `fig3.csv` (6 decimals for omega_bar_1, 4 for the changes, `-` for none).
#[derive(serde::Serialize)]
struct Fig3Csv {
    weight_fraction: Num,
    pattern: String,
    omega_bar1: String,
    relative_change_percent: String,
    relative_change_percent_larger_basis: String,
}

/// A row of `fig4.csv` (6 decimals, `-` for none).
#[derive(serde::Serialize)]
struct Fig4Csv {
    weight_fraction: Num,
    pattern: String,
    status: &'static str,
    critical_mach: String,
    critical_mach_plotted: String,
    critical_mach_larger_basis: String,
}

/// A value's text in a table (strings unquoted).
fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

fn run_study(cfg: &Config, vary: &[String], threads: Option<usize>, plan: &Plan) -> Result<Vec<StudyPoint>> {
    let axes = vary.iter().map(|v| Axis::parse(v)).collect::<Result<Vec<_>>>()?;
    let study = Study::new(&plan.model(cfg)?, axes, Compute::Both, threads)?;
    let points = std::sync::Mutex::new(Vec::new());
    study.run(|p| {
        if let Ok(mut v) = points.lock() {
            v.push(p);
        }
    })?;
    let mut points = points.into_inner().map_err(|_| Error::Internal("a worker thread panicked".into()))?;
    points.sort_by_key(|p| p.index);
    Ok(points)
}

pub(super) fn run(out: &mut Outputs, md: &mut String, threads: Option<usize>, plan: &Plan) -> Result<Vec<PlainRow>> {
    let p = presets::preset("fig4")?;
    let Figure::Study { vary, .. } = &p.figure else { return Ok(Vec::new()) };
    let base = plan.base(&p.config)?;
    let small = run_study(&with_basis(&base, plan.plain.0), vary, threads, plan)?;
    let large = run_study(&with_basis(&base, plan.plain.1), vary, threads, plan)?;
    let omega = |pt: &StudyPoint| pt.outcome.as_ref().ok()?.frequencies.as_ref()?.first().map(|m| m.omega);
    let ma = |pt: &StudyPoint| plotted(pt, true);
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
    let mut rows = Vec::new();
    let (mut csv3, mut csv4) = (Vec::new(), Vec::new());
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
        let pat = value_text(&a.values[1]);
        let change =
            |pts: &[StudyPoint], pt: &StudyPoint| Some(100.0 * (omega(pt)? / reference(pts, &pt.values[1])? - 1.0));
        let (ch_a, ch_b) = (change(&small, a), change(&large, b));
        let ma_raw = a.outcome.as_ref().ok().and_then(|r| r.flutter.as_ref()).and_then(|f| f.critical_mach);
        let omega_bar =
            a.outcome.as_ref().ok().and_then(|r| r.frequencies.as_ref()).and_then(|m| m.first()).map(|m| m.omega_bar);
        csv3.push(Fig3Csv {
            weight_fraction: Num(g),
            pattern: pat.clone(),
            omega_bar1: opt(omega_bar, 6),
            relative_change_percent: opt(ch_a, 4),
            relative_change_percent_larger_basis: opt(ch_b, 4),
        });
        csv4.push(Fig4Csv {
            weight_fraction: Num(g),
            pattern: pat.clone(),
            status: status(a).as_str(),
            critical_mach: opt(ma_raw, 6),
            critical_mach_plotted: opt(ma(a), 6),
            critical_mach_larger_basis: opt(ma(b), 6),
        });
        let _ = writeln!(
            md,
            "| {g} | {pat} | {} | {} | {} | {} |",
            opt(ch_a, 2),
            opt(ch_b, 2),
            opt(ma(a), 3),
            opt(ma(b), 3)
        );
        rows.push(PlainRow {
            weight_fraction: g,
            pattern: pat.clone(),
            omega_bar1: omega_bar,
            relative_change_percent: ch_a,
            relative_change_percent_larger_basis: ch_b,
            status: status(a),
            critical_mach: ma_raw,
            critical_mach_plotted: ma(a),
            critical_mach_larger_basis: ma(b),
        });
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
    out.text("fig3.csv", csv_records(csv3));
    out.text("fig4.csv", csv_records(csv4));
    let panel = |title: &str, y: &str, curves: Vec<Curve>| Panel {
        title: title.into(),
        x_label: "GPL weight fraction g [-]".into(),
        y_label: y.into(),
        curves,
        marks: Vec::new(),
        zero_line: false,
    };
    out.figure("fig3.svg", vec![panel("Fig. 3: relative frequency change", "(omega - omega_M)/omega_M [%]", c3)]);
    out.figure("fig4.svg", vec![panel("Fig. 4: critical Mach number", "critical Mach number Ma_c [-]", c4)]);
    md.push_str("\nFiles: `fig3.csv`, `fig3.svg`, `fig4.csv`, `fig4.svg`.\n\n");
    Ok(rows)
}
