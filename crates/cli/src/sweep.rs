//! `aeroplate sweep`: the tracked complex eigenvalues over a Mach range
//! (the paper's Figs. 5, 8, 11, 14), as CSV rows
//! `mach,branch,p,q,real,imag,frequency_hz`, JSON, a table, and a plot.
//! The core computes the sweep and its flutter marker
//! ([`aeroplate::analysis::sweep`]), the CSV text and the plot's panels.

use crate::plot::Panel;
use crate::Format;
use aeroplate::analysis::sweep::TrackedSweep;
use aeroplate::studies::tables::{sweep_header, sweep_rows};
use aeroplate::AeroelasticSystem;
use std::fmt::Write;

/// Track the branches over `machs` and search the same range for flutter.
pub fn compute(sys: &AeroelasticSystem, machs: &[f64]) -> aeroplate::Result<TrackedSweep> {
    sys.sweep(machs)
}

/// The sweep in `format`; the table shows the lowest `shown` branches.
pub fn render(d: &TrackedSweep, format: Format, shown: usize) -> String {
    match format {
        Format::Csv => sweep_header(false) + &sweep_rows(d, None, usize::MAX),
        Format::Json => format!("{:#}\n", crate::report::to_json(d)),
        Format::Table => {
            let n = shown.min(d.sweep.branches.len());
            let mut s = format!(
                "eigenvalues lambda = Re + i Im [1/s] of the lowest {n} branches ({} x {} sine modes, {} retained)\n",
                d.modes.0, d.modes.1, d.retained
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

/// The two panels of the paper's eigenvalue figures (the core's
/// [`aeroplate::studies::chart::sweep_panels`]).
pub fn panels(title: &str, runs: &[(String, &TrackedSweep)], shown: usize) -> Vec<Panel> {
    aeroplate::studies::chart::sweep_panels(title, runs, shown)
}
