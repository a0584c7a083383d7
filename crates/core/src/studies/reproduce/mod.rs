//! The paper's tables and figures (Table 1, Figs. 3 to 15), reproduced:
//! every number computed, set beside the paper's (`data/*.csv`, compiled
//! in), with the basis used and a convergence column (the same result
//! with a larger basis); the patch figures also carry a converged column,
//! the spline basis graded to the patch edges with its own error estimate.
//! [`reproduce`] returns a [`Report`]: the numbers of each table and
//! figure, and the text of each CSV file and of `report.md` with the
//! panels of each plot ([`Output`]), which the front-ends write and draw
//! (`aeroplate reproduce`, Python's `aeroplate.reproduce`).
//!
//! Bases ([`Plan::full`]): with the patch, 24 x 8 sine modes reduced to
//! their lowest 24 structural modes (`modes.retained`), checked against
//! 48 x 16 reduced to 40 (the built-in default, whose convergence levels
//! keep the patch edges' phase); without it (Table 1,
//! Figs. 3 and 4) the sine modes are the structural modes, 6 x 6 and 10 x 3,
//! checked against 10 x 10 and 20 x 6. The time responses (Figs. 6, 7, 9,
//! 10, 12, 13, 15) are taken at the presets' fractions of the computed
//! uncontrolled Ma_c, since the paper's 3.08 and 3.09 are fractions of its own.

mod eigen;
mod paper;
mod plain;
mod responses;
mod table1;

pub use eigen::{EigenCase, EigenFigure, EigenRow};
pub use plain::PlainRow;
pub use responses::{ResponseFigure, ResponseFigures, ResponseRow};
pub use table1::Table1Row;

use crate::error::Result;
use crate::input::config::Config;
use crate::input::discretization::Kind;
use crate::input::overrides::{apply, Override};
use crate::input::presets;
use crate::model::limits::Limits;
use crate::model::Model;
use crate::studies::chart::Panel;
use std::fmt::Write;

/// (x, y, retained) of a sine basis.
pub type Basis = (usize, usize, Option<usize>);

/// The bases (used, larger) of each kind of case and the coarsest Mach step of the sweeps.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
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
    /// `KEY=VALUE` overrides applied to every case before its series and basis.
    pub sets: Vec<String>,
    /// The memory and work limits of every case's requests
    /// ([`Limits::default`] unless the caller raises or lowers them).
    #[serde(skip)]
    pub limits: Limits,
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
            limits: Limits::default(),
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
            limits: Limits::default(),
        }
    }

    /// Check the overrides on every preset (each validated with them), so
    /// that a bad `KEY=VALUE` is refused before any work.
    pub fn check(&self) -> Result<()> {
        for p in presets::all() {
            self.model(&self.base(&p.config)?)?;
        }
        Ok(())
    }

    /// `c` validated, with this plan's [`Plan::limits`]: every case's model.
    fn model(&self, c: &Config) -> Result<Model> {
        Ok(c.validate()?.with_limits(self.limits))
    }

    /// A preset's config on the paper's method (the sine basis, unless the
    /// overrides say otherwise), with the overrides applied.
    fn base(&self, c: &Config) -> Result<Config> {
        let mut c = c.clone();
        if c.discretization.kind == Kind::Auto {
            c.discretization.kind = Kind::Sine;
        }
        let overrides = self.sets.iter().map(|s| Override::parse(s)).collect::<Result<Vec<_>>>()?;
        apply(&c, &overrides)
    }
}

/// One file of the report, in the order the front-ends write them.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Output {
    /// A text file (a CSV table or `report.md`).
    Text {
        /// File name, e.g. `fig4.csv`.
        name: String,
        /// Its contents.
        text: String,
    },
    /// A plot (`.svg`): the panels to draw, stacked vertically.
    Figure {
        /// File name, e.g. `fig4.svg`.
        name: String,
        /// The panels, top first.
        panels: Vec<Panel>,
    },
}

impl Output {
    /// The file name.
    pub fn name(&self) -> &str {
        match self {
            Output::Text { name, .. } | Output::Figure { name, .. } => name,
        }
    }
}

/// Everything `reproduce` computed, and the files that present it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Report {
    /// The bases, sweep step and overrides used.
    pub plan: Plan,
    /// Table 1: the dimensionless frequencies beside the paper's.
    pub table1: Vec<Table1Row>,
    /// Figs. 3 and 4: frequency change and Ma_c over the GPL weight fraction.
    pub fig3_fig4: Vec<PlainRow>,
    /// Each gain set of the eigenvalue figures, computed once: its flutter
    /// point on both bases, the extrapolation, the spline's converged
    /// value and the tracked sweep.
    pub eigen_cases: Vec<EigenCase>,
    /// Figs. 5, 8, 11, 14: which gain sets each shows, with the paper's Ma_c.
    pub eigen_figures: Vec<EigenFigure>,
    /// Figs. 6, 7, 9, 10, 12, 13, 15: the time responses.
    pub responses: ResponseFigures,
    /// The files, in order: CSV tables, plots and last `report.md`.
    pub outputs: Vec<Output>,
}

impl Report {
    /// The text of the file `name` (a CSV or `report.md`), if the report has it.
    pub fn text(&self, name: &str) -> Option<&str> {
        self.outputs.iter().find_map(|o| match o {
            Output::Text { name: n, text } if n == name => Some(text.as_str()),
            _ => None,
        })
    }
}

/// The files being gathered.
#[derive(Default)]
struct Outputs(Vec<Output>);

impl Outputs {
    fn text(&mut self, name: &str, text: String) {
        self.0.push(Output::Text { name: name.into(), text });
    }
    fn figure(&mut self, name: &str, panels: Vec<Panel>) {
        self.0.push(Output::Figure { name: name.into(), panels });
    }
}

/// `c` on the sine basis `b`.
fn with_basis(c: &Config, b: Basis) -> Config {
    let mut c = c.clone();
    (c.modes.x, c.modes.y, c.modes.retained) = (Some(b.0), Some(b.1), b.2);
    c
}

/// `x x y` or `x x y -> retained`.
fn basis_text(b: Basis) -> String {
    match b.2 {
        Some(k) => format!("{} x {} -> {k}", b.0, b.1),
        None => format!("{} x {}", b.0, b.1),
    }
}

/// `v` with `digits` decimals, `-` for none.
fn opt(v: Option<f64>, digits: usize) -> String {
    v.map(|v| format!("{v:.digits$}")).unwrap_or_else(|| "-".into())
}

/// Run every table and figure of `plan`, studies and sweeps on `threads`
/// worker threads (`None`: one per core).
pub fn reproduce(plan: &Plan, threads: Option<usize>) -> Result<Report> {
    plan.check()?;
    let mut out = Outputs::default();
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
    let table1 = table1::run(&mut out, &mut md, plan)?;
    let fig3_fig4 = plain::run(&mut out, &mut md, threads, plan)?;
    let (eigen_cases, eigen_figures, responses) = eigen::run(&mut out, &mut md, threads, plan)?;
    out.text("report.md", md);
    Ok(Report { plan: plan.clone(), table1, fig3_fig4, eigen_cases, eigen_figures, responses, outputs: out.0 })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_quick_report_holds_its_files_and_their_numbers() {
        let r = reproduce(&Plan::quick(), Some(1)).unwrap();
        let names: Vec<&str> = r.outputs.iter().map(Output::name).collect();
        assert_eq!(names.len(), 29);
        assert_eq!(names.last(), Some(&"report.md"));
        for fig in ["table1", "fig3", "fig4", "fig5", "fig6", "fig7", "fig8", "fig9", "fig10", "fig11", "fig12"] {
            assert!(r.text(&format!("{fig}.csv")).is_some(), "{fig}");
            assert!(names.contains(&format!("{fig}.svg").as_str()), "{fig}");
        }
        // Table 1: the CSV's numbers are the rows' (6 decimals), the paper's beside them.
        let csv = r.text("table1.csv").unwrap();
        let lines: Vec<&str> = csv.lines().skip(1).collect();
        assert_eq!(lines.len(), r.table1.len());
        for (line, row) in lines.iter().zip(&r.table1) {
            let cells: Vec<&str> = line.split(',').collect();
            assert_eq!(cells[0], row.pattern);
            assert_eq!(cells[3], format!("{:.6}", row.kirchhoff.unwrap()));
            assert_eq!(cells[6].parse::<f64>().ok(), row.paper);
        }
        // Each gain set's sweep is marked at its own flutter point.
        for c in &r.eigen_cases {
            assert_eq!(c.sweep.flutter, c.flutter);
            assert!(c.sweep.sweep.mach.last().unwrap() >= &c.flutter.critical_mach.unwrap());
        }
        // The response figures run at their fractions of the uncontrolled Ma_c.
        let uc = r.responses.uncontrolled_mach;
        let unc = r.eigen_cases.iter().find(|c| c.gains == (0.0, 0.0)).unwrap();
        assert_eq!(unc.flutter.critical_mach, Some(uc));
        for f in &r.responses.figures {
            for row in &f.rows {
                assert!((row.mach - row.fraction_of_critical * uc).abs() < 1e-12 * uc);
                assert!(row.amplitude_ratio.is_finite() && row.max_real_part.is_finite());
            }
        }
        let md = r.text("report.md").unwrap();
        assert!(md.contains("**Quick run (`--quick`)"));
        assert!(md.contains(&format!("Ma_c = {uc:.4}")));
    }

    #[test]
    fn a_bad_override_is_refused_naming_its_key() {
        let mut plan = Plan::quick();
        plan.sets = vec!["plate.thicknes=0.01".into()];
        let e = reproduce(&plan, Some(1)).unwrap_err();
        assert!(e.key().is_some_and(|k| k.contains("thicknes")), "{e}");
    }
}
