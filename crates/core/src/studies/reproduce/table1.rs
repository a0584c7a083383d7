//! Table 1: the dimensionless frequencies omega h sqrt(rho_M/E_M) of the
//! square plate without a patch, by Kirchhoff theory (the paper's) on two
//! bases and by Mindlin theory, beside the paper's, Song et al.'s (FSDT)
//! and ANSYS values.

use super::paper::Table1;
use super::{basis_text, opt, with_basis, Outputs, Plan};
use crate::analysis::spectrum::NaturalMode;
use crate::error::Result;
use crate::input::presets::{self, Figure};
use crate::studies::chart::{Curve, Panel};
use crate::studies::tables::csv_records;
use std::fmt::Write;

/// One row of Table 1.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Table1Row {
    /// GPL pattern (`epoxy`, `X`, `O`).
    pub pattern: String,
    /// Half-wave numbers (p, q) of the mode.
    pub mode: (usize, usize),
    /// omega_bar by Kirchhoff theory on the plan's basis.
    pub kirchhoff: Option<f64>,
    /// The same on the larger basis (the convergence column).
    pub larger_basis: Option<f64>,
    /// omega_bar by Mindlin theory (FSDT, shear factor 5/6, rotary inertia) on the plan's basis.
    pub mindlin: Option<f64>,
    /// The paper's value.
    pub paper: Option<f64>,
    /// Song et al.'s FSDT value.
    pub song_fsdt: Option<f64>,
    /// The ANSYS value.
    pub ansys: Option<f64>,
}

/// A row of `table1.csv`: the computed values with 6 decimals and the
/// published ones as printed (`-` for none).
#[derive(serde::Serialize)]
struct Table1Csv {
    pattern: String,
    p: usize,
    q: usize,
    omega_bar: String,
    omega_bar_larger_basis: String,
    omega_bar_mindlin: String,
    paper: String,
    song_fsdt: String,
    ansys: String,
}

pub(super) fn run(out: &mut Outputs, md: &mut String, plan: &Plan) -> Result<Vec<Table1Row>> {
    let p = presets::preset("table1")?;
    let Figure::Frequencies { series, modes } = &p.figure else { return Ok(Vec::new()) };
    let paper = Table1::load();
    let mut table = Vec::new();
    let mut csv = Vec::new();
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
        let small = plan.model(&with_basis(&base, plan.table1.0))?.system()?.natural_modes();
        let large = plan.model(&with_basis(&base, plan.table1.1))?.system()?.natural_modes();
        let mindlin = plan
            .model(&with_basis(&base, plan.table1.0).with_value("analysis.theory", "mindlin")?)?
            .system()?
            .natural_modes();
        let find = |ms: &[NaturalMode], m: (usize, usize)| ms.iter().find(|n| (n.p, n.q) == m).map(|n| n.omega_bar);
        let mut pts = Vec::new();
        for (k, &m) in modes.iter().enumerate() {
            let (a, b, fsdt) = (find(&small, m), find(&large, m), find(&mindlin, m));
            let cells = [
                paper.cell(&s.label, "paper", m),
                paper.cell(&s.label, "Song et al. (FSDT)", m),
                paper.cell(&s.label, "ANSYS", m),
            ];
            csv.push(Table1Csv {
                pattern: s.label.clone(),
                p: m.0,
                q: m.1,
                omega_bar: opt(a, 6),
                omega_bar_larger_basis: opt(b, 6),
                omega_bar_mindlin: opt(fsdt, 6),
                paper: cells[0].clone(),
                song_fsdt: cells[1].clone(),
                ansys: cells[2].clone(),
            });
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
            table.push(Table1Row {
                pattern: s.label.clone(),
                mode: m,
                kirchhoff: a,
                larger_basis: b,
                mindlin: fsdt,
                paper: cells[0].parse().ok(),
                song_fsdt: cells[1].parse().ok(),
                ansys: cells[2].parse().ok(),
            });
            if let Some(a) = a {
                pts.push(((k + 1) as f64, a));
            }
        }
        curves.push(Curve { label: format!("{} computed", s.label), points: pts, color: si, dots: true });
        let paper_pts: Vec<(f64, f64)> = modes
            .iter()
            .enumerate()
            .filter_map(|(k, &m)| paper.cell(&s.label, "paper", m).parse().ok().map(|v| ((k + 1) as f64, v)))
            .collect();
        curves.push(Curve { label: format!("{} paper", s.label), points: paper_pts, color: si + 3, dots: true });
    }
    md.push_str(
        "\nKirchhoff theory neglects shear and rotary inertia: it is above the FSDT values, most for the \
         higher modes of this thick plate (h/a = 0.1). Mindlin theory reproduces Song et al.'s epoxy row to \
         four digits; their X and O rows are not reproduced with the stated parameters (X +1.5 to +2.1 %, \
         O -3.8 to -4.4 %): see docs/theory-mindlin.md.\n\n",
    );
    out.text("table1.csv", csv_records(csv));
    let panel = Panel {
        title: "Table 1: dimensionless frequencies".into(),
        x_label: "mode number (1,1) (2,1) (2,2) (3,1) (3,2) [-]".into(),
        y_label: "omega_bar = omega h sqrt(rho_M/E_M) [-]".into(),
        curves,
        marks: Vec::new(),
        zero_line: false,
    };
    out.figure("table1.svg", vec![panel]);
    let _ = writeln!(md, "Files: `table1.csv`, `table1.svg`.\n");
    Ok(table)
}
