//! `aeroplate reproduce --output-dir DIR`: every table and figure of the
//! paper (Table 1, Figs. 3 to 15), each as a CSV and an SVG plot, and
//! `report.md` setting the computed numbers beside the paper's. The core
//! ([`aeroplate::studies::reproduce`]) computes everything and renders the
//! CSV and Markdown text; this module writes the files and draws the plots
//! from the report's panels.

use crate::load::CliError;
use crate::output::write_file;
use crate::plot;
pub use aeroplate::studies::reproduce::Plan;
use aeroplate::studies::reproduce::{reproduce, Output};
use std::fmt::Write;
use std::path::Path;

/// Run every case and write its files into `dir`, announcing each on stdout.
pub fn run(dir: &Path, threads: Option<usize>, plan: &Plan) -> Result<(), CliError> {
    // Every target is checked before anything is computed or written.
    crate::output::check_targets(dir, crate::output::REPRODUCE_FILES, "--output-dir")?;
    // The overrides are checked on every preset before the folder is created.
    plan.check()?;
    std::fs::create_dir_all(dir).map_err(|e| {
        CliError::from(aeroplate::Error::invalid("--output-dir", dir.display(), format!("cannot create: {e}")))
    })?;
    let start = std::time::Instant::now();
    let report = reproduce(plan, threads)?;
    crate::ui::verbose(|| format!("reproduce: every table and figure computed ({})", crate::ui::seconds(start)));
    // The report's own file names, checked again before the first write.
    let names: Vec<&str> = report.outputs.iter().map(|o| o.name()).collect();
    crate::output::check_targets(dir, &names, "--output-dir")?;
    let mut out = String::new();
    for o in &report.outputs {
        let path = dir.join(o.name());
        match o {
            Output::Text { text, .. } => write_file(&path, text.as_bytes(), "--output-dir")?,
            Output::Figure { panels, .. } => plot::render(&path, panels)?,
        }
        let _ = writeln!(out, "wrote {}", path.display());
    }
    crate::output::write_all(None, &out)
}
