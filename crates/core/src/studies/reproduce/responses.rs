//! Figs. 6, 7, 9, 10, 12, 13, 15: the centre deflection from 1 mm of
//! r_(1,1), at the presets' fractions of the computed uncontrolled Ma_c
//! (the paper's 3.08 and 3.09 are 0.997 and 1.0 of its Ma_c = 3.09), with
//! the amplitude ratio of the record and, as an independent check, the
//! leading eigenvalue's real part at the same Mach number.

use super::{basis_text, opt, with_basis, Outputs, Plan};
use crate::analysis::response::ResponseSpec;
use crate::analysis::series::{response_series, MachChoice, ResponseRun};
use crate::error::Result;
use crate::input::config::Config;
use crate::input::presets::{self, Figure, Series};
use crate::studies::chart::response_panels;
use crate::studies::tables::response_csv;
use crate::system::aeroelastic::AeroelasticSystem;
use std::fmt::Write;

/// Record length (s) and samples of the response figures: about 37 cycles
/// of the ~150 Hz flutter mode, 10 samples a cycle.
pub const RECORD: (f64, usize) = (0.25, 2501);

/// One curve's summary.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ResponseRow {
    /// The figure, e.g. `fig9`.
    pub figure: String,
    /// The series (gain set) label.
    pub gains: String,
    /// The Mach number run.
    pub mach: f64,
    /// `mach` over the computed uncontrolled Ma_c.
    pub fraction_of_critical: f64,
    /// max |w| over the last fifth of the record over max |w| over the
    /// first fifth (below 1: decaying).
    pub amplitude_ratio: f64,
    /// The largest Re(lambda) (1/s) of the system at `mach` (negative: decaying).
    pub max_real_part: f64,
    /// max |V0| (V), with a patch.
    pub peak_voltage: Option<f64>,
}

/// One response figure: its curves and their summaries.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ResponseFigure {
    /// The preset's name, e.g. `fig9`.
    pub name: String,
    /// Its title.
    pub title: String,
    /// The curves (the figure's CSV columns).
    pub runs: Vec<ResponseRun>,
    /// Each curve's summary.
    pub rows: Vec<ResponseRow>,
}

/// The response figures.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ResponseFigures {
    /// The computed uncontrolled Ma_c the Mach numbers are fractions of.
    pub uncontrolled_mach: f64,
    /// (record length in s, samples).
    pub record: (f64, usize),
    /// Figs. 6, 7, 9, 10, 12, 13, 15.
    pub figures: Vec<ResponseFigure>,
}

/// max |w| over the samples `range` of a record.
fn peak(w: &[f64], range: std::ops::Range<usize>) -> f64 {
    w[range].iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

pub(super) fn run(
    out: &mut Outputs,
    md: &mut String,
    systems: &[(Series, AeroelasticSystem, Config)],
    uncontrolled: f64,
    plan: &Plan,
) -> Result<ResponseFigures> {
    let _ = write!(
        md,
        "## Time responses (Figs. 6, 7, 9, 10, 12, 13, 15)\n\nCentre deflection w(a/2, b/2, t) from rest with \
         r_(1,1)(0) = 1 mm, {} s sampled {} times, basis {}. The paper's Mach numbers 3.08 and 3.09 are 0.997 and 1.0 of \
         its Ma_c = 3.09; here the same fractions of the computed uncontrolled Ma_c = {uncontrolled:.4}. Amplitude \
         ratio: max |w| over the last fifth of the record over max |w| over the first fifth (below 1: decaying). \
         Independent check: the leading eigenvalue's Re(lambda) at that Mach number (negative: decaying).\n\n\
         | figure | gains | Mach | fraction of Ma_c | amplitude ratio | max Re(lambda) [1/s] | peak voltage [V] |\n\
         |---|---|---|---|---|---|---|\n",
        RECORD.0,
        RECORD.1,
        basis_text(plan.patch.0)
    );
    let mut figures = Vec::new();
    for name in ["fig6", "fig7", "fig9", "fig10", "fig12", "fig13", "fig15"] {
        let p = presets::preset(name)?;
        let Figure::Response { relative_to_critical, series, .. } = &p.figure else { continue };
        let chosen: Vec<(String, AeroelasticSystem)> = series
            .iter()
            .map(|s| match systems.iter().find(|(u, _, _)| u.label == s.label) {
                Some((_, sys, _)) => Ok((s.label.clone(), sys.clone())),
                None => Ok((
                    s.label.clone(),
                    plan.model(&with_basis(&s.apply(&plan.base(&p.config)?)?, plan.patch.0))?.system()?,
                )),
            })
            .collect::<Result<_>>()?;
        // The fractions of the uncontrolled Ma_c, rounded to 4 decimals.
        let machs: Vec<MachChoice> =
            relative_to_critical.iter().map(|r| MachChoice::Absolute((r * uncontrolled * 1e4).round() / 1e4)).collect();
        let spec = ResponseSpec::new(0.0, RECORD.0, RECORD.1);
        let refs: Vec<(String, &AeroelasticSystem)> = chosen.iter().map(|(l, s)| (l.clone(), s)).collect();
        let runs = response_series(&refs, &machs, &spec)?;
        let n = RECORD.1;
        let mut rows = Vec::new();
        for r in &runs {
            let mach = r.response.mach.unwrap_or(f64::NAN);
            let sys = chosen.iter().find(|(l, _)| *l == r.label).map(|c| &c.1);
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
            rows.push(ResponseRow {
                figure: name.into(),
                gains: r.label.clone(),
                mach,
                fraction_of_critical: mach / uncontrolled,
                amplitude_ratio: ratio,
                max_real_part: growth.unwrap_or(f64::NAN),
                peak_voltage: r.response.peak_voltage,
            });
        }
        out.text(&format!("{name}.csv"), response_csv(&runs));
        out.figure(&format!("{name}.svg"), response_panels(p.title, &runs));
        figures.push(ResponseFigure { name: name.into(), title: p.title.into(), runs, rows });
    }
    md.push_str(
        "\nFiles: `fig6.csv` ... `fig15.csv` (one column per curve: w in m, the control voltage in V), \
         `fig6.svg` ... `fig15.svg`.\n",
    );
    Ok(ResponseFigures { uncontrolled_mach: uncontrolled, record: RECORD, figures })
}
