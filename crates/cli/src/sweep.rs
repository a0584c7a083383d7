//! `aeroplate sweep`: the tracked complex eigenvalues over a Mach range
//! (the paper's Figs. 5, 8, 11, 14), as CSV rows
//! `mach,branch,p,q,real,imag,frequency_hz`, JSON, a table, and a plot.

use crate::output::csv_field;
use crate::plot::{Curve, Mark, Panel};
use crate::Format;
use aeroplate::analysis::tracking::BranchSweep;
use aeroplate::{AeroelasticSystem, FlutterResult};
use std::f64::consts::PI;
use std::fmt::Write;

/// A computed sweep: the tracked branches and the flutter search over the
/// same range (for the marked flutter point).
pub struct SweepData {
    /// The tracked branches.
    pub sweep: BranchSweep,
    /// The critical point from [`AeroelasticSystem::critical_mach`] with the
    /// search range set to the sweep's.
    pub flutter: FlutterResult,
    /// Sine modes (x, y) and retained structural modes.
    pub modes: (usize, usize, usize),
}

/// Track the branches over `machs` and search the same range for flutter.
pub fn compute(sys: &AeroelasticSystem, machs: &[f64]) -> aeroplate::Result<SweepData> {
    let sweep = sys.track_branches(machs)?;
    let mut search = sys.model().search();
    let lo = machs.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = machs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    search.mach_min = lo;
    search.mach_max = hi.max(lo + search.tolerance);
    search.tolerance = search.tolerance.max(1e-6);
    // Same assembled matrices; only the search range differs.
    let flutter = sys.critical_mach_with(&search)?;
    let (mx, my) = sys.model().discretization().size();
    Ok(SweepData { sweep, flutter, modes: (mx, my, sys.dof()) })
}

/// CSV header of a sweep, with an optional leading `series` column.
pub fn csv_header(series: bool) -> String {
    format!("{}mach,branch,p,q,real,imag,frequency_hz\n", if series { "series," } else { "" })
}

/// CSV rows, one per Mach number and branch (the lowest `branches`),
/// optionally prefixed by a series label.
pub fn csv_rows(d: &SweepData, series: Option<&str>, branches: usize) -> String {
    let mut s = String::new();
    let prefix = series.map(|l| format!("{},", csv_field(l))).unwrap_or_default();
    for (k, m) in d.sweep.mach.iter().enumerate() {
        for (i, b) in d.sweep.branches.iter().enumerate().take(branches) {
            let v = b.values[k];
            let _ = writeln!(s, "{prefix}{m},{i},{},{},{},{},{}", b.label.0, b.label.1, v.re, v.im, v.im / (2.0 * PI));
        }
    }
    s
}

/// The sweep in `format`; the table shows the lowest `shown` branches.
pub fn render(d: &SweepData, format: Format, shown: usize) -> String {
    match format {
        Format::Csv => csv_header(false) + &csv_rows(d, None, usize::MAX),
        Format::Json => {
            #[derive(serde::Serialize)]
            struct Doc<'a> {
                #[serde(flatten)]
                sweep: &'a aeroplate::analysis::tracking::BranchSweep,
                critical_mach: Option<f64>,
                status: aeroplate::FlutterStatus,
                modes: (usize, usize),
                retained: usize,
            }
            let doc = Doc {
                sweep: &d.sweep,
                critical_mach: d.flutter.critical_mach,
                status: d.flutter.status,
                modes: (d.modes.0, d.modes.1),
                retained: d.modes.2,
            };
            format!("{:#}\n", crate::report::to_json(&doc))
        }
        Format::Table => {
            let n = shown.min(d.sweep.branches.len());
            let mut s = format!(
                "eigenvalues lambda = Re + i Im [1/s] of the lowest {n} branches ({} x {} sine modes, {} retained)\n",
                d.modes.0, d.modes.1, d.modes.2
            );
            let _ = write!(s, "{:>8}", "Mach");
            for b in &d.sweep.branches[..n] {
                let _ = write!(s, " {:>25}", format!("({},{})", b.label.0, b.label.1));
            }
            s.push('\n');
            for (k, m) in d.sweep.mach.iter().enumerate() {
                let _ = write!(s, "{m:>8.4}");
                for b in &d.sweep.branches[..n] {
                    let v = b.values[k];
                    let _ = write!(s, " {:>12.4} {:>12.3}", v.re, v.im);
                }
                s.push('\n');
            }
            match d.flutter.critical_mach {
                Some(m) => {
                    let _ = writeln!(s, "critical Mach number {m:.6}");
                }
                None => {
                    let _ = writeln!(s, "no crossing inside the range (status {})", d.flutter.status.as_str());
                }
            }
            s
        }
    }
}

/// The two panels of the paper's eigenvalue figures: Re(lambda) and
/// Im(lambda)/2 pi against Mach, for the lowest `shown` branches of each
/// labelled sweep, with each flutter point marked.
pub fn panels(title: &str, runs: &[(String, &SweepData)], shown: usize) -> Vec<Panel> {
    let mut re = Panel {
        title: format!("{title}: real parts"),
        x_label: "Mach number Ma [-]".into(),
        y_label: "Re(lambda) [1/s]".into(),
        curves: Vec::new(),
        marks: Vec::new(),
        zero_line: true,
    };
    let mut im = Panel {
        title: format!("{title}: imaginary parts"),
        x_label: "Mach number Ma [-]".into(),
        y_label: "Im(lambda)/2pi [Hz]".into(),
        curves: Vec::new(),
        marks: Vec::new(),
        zero_line: false,
    };
    let single = runs.len() == 1;
    for (r, (label, d)) in runs.iter().enumerate() {
        for (i, b) in d.sweep.branches.iter().take(shown).enumerate() {
            let name = if single {
                format!("mode ({},{})", b.label.0, b.label.1)
            } else {
                format!("({},{}) {label}", b.label.0, b.label.1)
            };
            let color = if single { i } else { r };
            re.curves.push(Curve {
                label: name.clone(),
                points: d.sweep.mach.iter().zip(&b.values).map(|(m, v)| (*m, v.re)).collect(),
                color,
                dots: false,
            });
            im.curves.push(Curve {
                label: name,
                points: d.sweep.mach.iter().zip(&b.values).map(|(m, v)| (*m, v.im / (2.0 * PI))).collect(),
                color,
                dots: false,
            });
        }
        if let (Some(m), Some(f)) = (d.flutter.critical_mach, d.flutter.flutter_frequency_hz) {
            let tag = if single { String::new() } else { format!(" ({label})") };
            re.marks.push(Mark { label: format!("flutter Ma_c = {m:.3}{tag}"), at: (m, 0.0) });
            im.marks.push(Mark { label: format!("flutter {f:.1} Hz at Ma_c = {m:.3}{tag}"), at: (m, f) });
        }
    }
    vec![re, im]
}
