//! Figs. 5, 8, 11, 14: the eigenvalue branches over Mach of each gain set
//! of the Section 4.3 plate with its patch, and each set's flutter point on
//! two bases, extrapolated in the basis size, and (in the full plan) on the
//! spline basis graded to the patch edges, beside the paper's Ma_c.

use super::paper;
use super::responses::{self, ResponseFigures};
use super::{basis_text, opt, with_basis, Outputs, Plan};
use crate::analysis::flutter::FlutterResult;
use crate::analysis::sweep::TrackedSweep;
use crate::error::{Error, Result};
use crate::input::config::Config;
use crate::input::discretization::Kind;
use crate::input::presets::{self, Figure, Series};
use crate::studies::chart::sweep_panels;
use crate::studies::convergence::{critical_mach_converged, Extrapolation};
use crate::studies::study::parse_range;
use crate::studies::tables::{sweep_header, sweep_rows};
use crate::system::aeroelastic::AeroelasticSystem;
use rayon::prelude::*;
use std::fmt::Write;

/// Branches written to each figure's CSV (the lowest; the plots show two).
const CSV_BRANCHES: usize = 8;

/// One gain set of the eigenvalue figures, computed once for every figure it appears in.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EigenCase {
    /// The series label, e.g. `Kd = 1.5e5`.
    pub label: String,
    /// The displacement and acceleration gains (Kd, Ka) of the series.
    pub gains: (f64, f64),
    /// The flutter point on the plan's basis (searched up to Mach 30).
    pub flutter: FlutterResult,
    /// The flutter point on the larger basis (the convergence column).
    pub larger: FlutterResult,
    /// Extrapolation in the basis size from coarser levels of the larger basis.
    pub extrapolated: Option<Extrapolation>,
    /// The spline basis' flutter point and its own extrapolation (the
    /// converged column; `None` when the plan does not compute it).
    pub spline: Option<(FlutterResult, Option<Extrapolation>)>,
    /// The tracked branches over the figures' Mach range, with `flutter` as
    /// its marker.
    pub sweep: TrackedSweep,
}

/// One row of an eigenvalue figure's table.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EigenRow {
    /// The series label (an [`EigenCase`]'s).
    pub label: String,
    /// The paper's Ma_c as printed (`(not stated)`, `-` when the paper has no such case).
    pub paper_mach: String,
}

/// One of Figs. 5, 8, 11, 14.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EigenFigure {
    /// The preset's name, e.g. `fig8`.
    pub name: String,
    /// Its title.
    pub title: String,
    /// Its gain sets, in the figure's order.
    pub rows: Vec<EigenRow>,
}

/// `c` on the spline basis (spans, grading levels), 40 retained modes (the spline default).
fn on_spline(c: &Config, (spans, levels): (usize, usize)) -> Config {
    let mut c = c.clone();
    c.discretization.kind = Kind::Spline;
    (c.modes.x, c.modes.y) = (None, None);
    (c.discretization.spans, c.discretization.levels) = (Some(spans), Some(levels));
    c.modes.retained = None;
    c
}

/// (Kd, Ka) a series sets (0 for a gain it leaves alone).
fn gains_of(s: &Series) -> (f64, f64) {
    let get = |k: &str| s.set.iter().find(|(key, _)| key == k).and_then(|(_, v)| v.parse().ok()).unwrap_or(0.0);
    (get("control.kd"), get("control.ka"))
}

type Computed = (Vec<EigenCase>, Vec<EigenFigure>, ResponseFigures);

pub(super) fn run(out: &mut Outputs, md: &mut String, threads: Option<usize>, plan: &Plan) -> Result<Computed> {
    let figures = ["fig5", "fig8", "fig11", "fig14"].map(presets::preset);
    let figures = figures.into_iter().collect::<Result<Vec<_>>>()?;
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
    let pool = pool.build().map_err(|e| Error::ThreadPool(e.to_string()))?;
    // Critical points first (search up to Mach 30): the sweep range must hold the largest.
    let systems: Vec<(Series, AeroelasticSystem, Config)> = unique
        .iter()
        .map(|s| {
            let mut c = s.apply(&base)?;
            c.analysis.mach_max = 30.0;
            let sys = plan.model(&with_basis(&c, plan.patch.0))?.system()?;
            Ok((s.clone(), sys, c))
        })
        .collect::<Result<_>>()?;
    type Found = (FlutterResult, FlutterResult, Option<Extrapolation>, Option<(FlutterResult, Option<Extrapolation>)>);
    let found: Vec<Found> = pool.install(|| {
        systems
            .par_iter()
            .map(|(_, sys, c)| {
                let flutter = sys.critical_mach()?;
                let (larger, conv) = critical_mach_converged(&plan.model(&with_basis(c, plan.patch.1))?)?;
                let spline = match plan.spline {
                    Some(sp) => {
                        let (r, conv) = critical_mach_converged(&plan.model(&on_spline(c, sp))?)?;
                        Some((r, conv.extrapolation))
                    }
                    None => None,
                };
                Ok((flutter, larger, conv.extrapolation, spline))
            })
            .collect::<Result<Vec<_>>>()
    })?;
    let top = found.iter().filter_map(|c| c.0.critical_mach).fold(range.1, |a, m| a.max(1.15 * m));
    // The plan's step (coarser than the presets' 0.01, to keep the run short).
    let step = range.2.max(plan.step);
    let machs = parse_range("mach", &format!("{}:{}:{}", range.0, (top * 10.0).ceil() / 10.0, step))?;
    let sweeps =
        pool.install(|| systems.par_iter().map(|(_, sys, _)| sys.track_branches(&machs)).collect::<Result<Vec<_>>>())?;
    let cases: Vec<EigenCase> = found
        .into_iter()
        .zip(sweeps)
        .zip(&systems)
        .map(|(((flutter, larger, extrapolated, spline), sweep), (s, sys, _))| EigenCase {
            label: s.label.clone(),
            gains: gains_of(s),
            sweep: TrackedSweep {
                sweep,
                flutter: flutter.clone(),
                modes: sys.model().discretization().size(),
                retained: sys.dof(),
            },
            flutter,
            larger,
            extrapolated,
            spline,
        })
        .collect();
    let mut shown = Vec::new();
    for p in &figures {
        let Figure::Sweep { series, .. } = &p.figure else { continue };
        shown.push(figure(out, md, p.name, p.title, series, &cases, plan));
    }
    // The response figures are fractions of the uncontrolled gain set's Ma_c.
    let uncontrolled =
        cases.iter().find(|c| c.gains == (0.0, 0.0)).and_then(|c| c.flutter.critical_mach).ok_or_else(|| {
            Error::NoFlutter("the uncontrolled case (gains 0, 0), whose Ma_c scales the response figures".into())
        })?;
    let responses = responses::run(out, md, &systems, uncontrolled, plan)?;
    Ok((cases, shown, responses))
}

fn figure(
    out: &mut Outputs,
    md: &mut String,
    name: &str,
    title: &str,
    series: &[Series],
    cases: &[EigenCase],
    plan: &Plan,
) -> EigenFigure {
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
    let mut csv = sweep_header(true);
    let mut runs: Vec<(String, &TrackedSweep)> = Vec::new();
    let mut rows = Vec::new();
    for s in series {
        let Some(c) = cases.iter().find(|c| c.label == s.label) else { continue };
        let d = &c.sweep;
        csv.push_str(&sweep_rows(d, Some(&s.label), CSV_BRANCHES));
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
                match r.spillover.as_ref().map(|s| (s.unstable_mode, s.unstable_frequency_hz)) {
                    Some((Some((p, q)), Some(f))) => format!("spillover: ({p},{q}) unstable without flow, {f:.0} Hz"),
                    _ => "spillover: unstable without flow".into(),
                }
            }
            Some((_, Some(e))) => format!("{:.6} +- {:.6}", e.limit, e.error),
            Some((r, None)) => opt(r.critical_mach, 4),
            None => "-".into(),
        };
        let paper_mach = paper::flutter_mach(kd, ka);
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
            paper_mach
        );
        rows.push(EigenRow { label: s.label.clone(), paper_mach });
        runs.push((s.label.clone(), d));
    }
    out.text(&format!("{name}.csv"), csv);
    let fig = format!("Fig. {}", name.trim_start_matches("fig"));
    out.figure(&format!("{name}.svg"), sweep_panels(&fig, &runs, 2));
    let _ = writeln!(
        md,
        "\nFiles: `{name}.csv` (the lowest {CSV_BRANCHES} branches), `{name}.svg` (the lowest two branches).\n"
    );
    EigenFigure { name: name.into(), title: title.into(), rows }
}
