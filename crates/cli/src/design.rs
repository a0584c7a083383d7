//! `aeroplate design`: the gains and patch placement that maximise the
//! critical Mach number within bounds, the closed loop without flow kept
//! stable (the core's [`aeroplate::studies::design::design`]). The free
//! parameters come from the case's `[design]` table and `--free
//! KEY=LOWER:UPPER` (which adds to or replaces its entries). Written as a
//! table (the optimum, each parameter with its bounds, gradient and active
//! bound, the stability constraint, the converged check), JSON (the whole
//! [`DesignReport`]) or CSV (one row per accepted iterate); `--write-case`
//! writes the optimum as a case file for `flutter`.

use crate::load::{self, CliError};
use crate::output;
use crate::CaseArgs;
use aeroplate::input::config::DesignConfig;
use aeroplate::studies::design::{design, DesignReport};
use aeroplate::studies::tables::csv_table;
use aeroplate::Error;
use std::fmt::Write;
use std::path::PathBuf;

/// Options of `aeroplate design`.
#[derive(clap::Args, Debug)]
pub struct DesignArgs {
    #[command(flatten)]
    pub(crate) case: CaseArgs,
    /// A free parameter and its bounds, KEY=LOWER:UPPER (repeatable): a
    /// gain (control.kd, control.kv, control.ka; patch.N.kd, ...), a patch
    /// edge (patch.x[0], patch.N.y[1], ...) or a patch position (patch.x,
    /// patch.N.y: its centre). Adds to the case's [design] free table.
    #[arg(long, value_name = "KEY=LOWER:UPPER", allow_hyphen_values = true)]
    free: Vec<String>,
    /// design.max_growth_rate: the largest growth rate (1/s) allowed to the
    /// closed loop without flow (default 0: stable).
    #[arg(long, value_name = "RATE", allow_hyphen_values = true)]
    max_growth_rate: Option<f64>,
    /// design.max_iterations (default 30).
    #[arg(long, value_name = "N")]
    max_iterations: Option<usize>,
    /// design.max_voltage: the largest peak voltage (V) of any patch for the
    /// disturbance (1 mm of the first mode at rest, at --voltage-mach).
    #[arg(long, value_name = "VOLTS", allow_hyphen_values = true)]
    max_voltage: Option<f64>,
    /// design.voltage_mach: the disturbance's Mach number (default 0.9
    /// times the case's Ma_c).
    #[arg(long, value_name = "MACH", allow_hyphen_values = true)]
    voltage_mach: Option<f64>,
    /// Write the optimum as a case file (TOML) to FILE.
    #[arg(long, value_name = "FILE")]
    write_case: Option<PathBuf>,
}

impl DesignArgs {
    /// The files this run writes besides `--write-case` (checked by `run`
    /// before any work): `--output`, and no plot.
    pub fn outputs(&self) -> (Option<&std::path::Path>, Option<&std::path::Path>) {
        (self.case.output.as_deref(), None)
    }
}

/// `KEY=LOWER:UPPER` as the key and its bounds.
fn free_spec(spec: &str) -> Result<(String, [f64; 2]), Error> {
    let bad = |why: &str| Error::invalid("--free", spec, why.to_string());
    let (key, bounds) = spec.split_once('=').ok_or_else(|| bad("give KEY=LOWER:UPPER"))?;
    let (lo, hi) = bounds.split_once(':').ok_or_else(|| bad("give the bounds as LOWER:UPPER"))?;
    let num = |s: &str| s.trim().parse::<f64>().map_err(|_| bad("the bounds must be numbers"));
    Ok((key.trim().to_string(), [num(lo)?, num(hi)?]))
}

/// Run `aeroplate design`.
pub fn run(args: &DesignArgs) -> Result<(), CliError> {
    let case = &args.case;
    if let Some(p) = &args.write_case {
        output::check_target(p, "--write-case")?;
    }
    let mut cfg = load::config(case.config.as_deref(), case.preset.as_deref(), &case.set)?;
    let mut spec = cfg.design.take().unwrap_or_else(|| DesignConfig::new(Default::default()));
    for f in &args.free {
        let (key, bounds) = free_spec(f)?;
        spec.free.insert(key, aeroplate::input::config::Bounds(bounds));
    }
    if let Some(r) = args.max_growth_rate {
        spec.max_growth_rate = r;
    }
    if let Some(n) = args.max_iterations {
        spec.max_iterations = n;
    }
    if let Some(v) = args.max_voltage {
        spec.max_voltage = Some(v);
    }
    if let Some(m) = args.voltage_mach {
        spec.voltage_mach = Some(m);
    }
    cfg.design = Some(spec);
    let file = case.config.as_deref().map(|p| p.display().to_string());
    let model = cfg.validate().map(load::limited).map_err(|e| CliError::in_file(file.clone(), e))?;
    let count = model.config().design.as_ref().map_or(0, |d| d.free.len());
    crate::ui::verbose(|| format!("{}; design over {count} parameters", case.describe(&model)));
    let report = design(&model).map_err(|e| CliError::in_file(file, e))?;
    if let Some(p) = &args.write_case {
        output::write_file(p, report.case.to_toml_string()?.as_bytes(), "--write-case")?;
    }
    let text = match case.format {
        crate::Format::Json => format!("{:#}\n", crate::report::to_json(&report)),
        crate::Format::Csv => csv_text(&report),
        crate::Format::Table => table_text(&report),
    };
    output::write_all(case.output.as_deref(), &text)
}

/// One row per accepted iterate: `iteration, critical_mach, step` and each
/// free parameter's value under its key.
fn csv_text(r: &DesignReport) -> String {
    let mut header = vec!["iteration".to_string(), "critical_mach".to_string(), "step".to_string()];
    header.extend(r.free.iter().map(|f| f.key.clone()));
    let rows: Vec<Vec<String>> = r
        .iterations
        .iter()
        .enumerate()
        .map(|(i, it)| {
            let mut row = vec![i.to_string(), it.critical_mach.to_string(), it.step.to_string()];
            row.extend(it.values.iter().map(f64::to_string));
            row
        })
        .collect();
    csv_table(&header, &rows)
}

fn table_text(r: &DesignReport) -> String {
    let mut out = String::new();
    let m = |v: Option<f64>| v.map_or("none".to_string(), |v| format!("{v:.6}"));
    let _ = writeln!(
        out,
        "design: {} ({} accepted iterates, {} flutter runs)",
        r.status,
        r.iterations.len() - 1,
        r.evaluations
    );
    let _ = writeln!(out, "critical Mach number   {} (start {})", m(r.critical_mach), m(r.start_mach));
    for f in &r.free {
        let active = f.active.as_deref().map_or(String::new(), |a| format!("  (active: {a} bound)"));
        let _ = writeln!(
            out,
            "  {:<20} {:.6e}  in [{}, {}], start {}, dMa_c/dp {}{active}",
            f.key,
            f.value,
            f.lower,
            f.upper,
            f.start,
            f.gradient.map_or("not differentiable here".to_string(), |g| format!("{g:.3e}"))
        );
    }
    if let Some(v) = &r.voltage {
        let _ = writeln!(
            out,
            "peak voltage           {:.2} V, limit {} V (1 mm of the first mode at Mach {:.4}, {} s){}",
            v.value,
            v.limit,
            v.mach,
            v.duration,
            if v.active { " (active: it stopped the last steps)" } else { "" }
        );
    }
    let g = &r.growth_rate;
    let _ = writeln!(
        out,
        "closed loop in vacuo   max Re lambda {:.3e} 1/s, limit {}{}",
        g.value,
        g.limit,
        if g.active { " (active: it stopped the last steps)" } else { "" }
    );
    if let (Some(c), Some(ok)) = (&r.check, r.check_feasible) {
        let ext = r.check_extrapolated.map_or(String::new(), |e| format!(", extrapolated {e:.6}"));
        let volts = r.check_voltage.map_or(String::new(), |v| format!(", peak voltage {v:.2} V"));
        let _ = writeln!(
            out,
            "check (converged)      Ma_c {}{ext}{volts}; constraints {}",
            m(c.critical_mach),
            if ok { "met" } else { "NOT met" }
        );
    }
    for n in &r.notes {
        let _ = writeln!(out, "note                   {n}");
    }
    out
}

/// Run `aeroplate design-study`: the study's table, JSON report and figure
/// into `dir`, every target checked before any work.
pub fn run_study(dir: &std::path::Path, quick: bool) -> Result<(), CliError> {
    use aeroplate::studies::design_study::{design_study, DESIGN_STUDY_FILES};
    output::check_targets(dir, &DESIGN_STUDY_FILES, "--output-dir")?;
    std::fs::create_dir_all(dir)
        .map_err(|e| CliError::from(Error::invalid("--output-dir", dir.display(), format!("cannot create: {e}"))))?;
    let s = design_study(quick)?;
    output::check_targets(dir, &DESIGN_STUDY_FILES, "--output-dir")?;
    let [table, json, figure] = DESIGN_STUDY_FILES.map(|n| dir.join(n));
    output::write_file(&table, s.table().as_bytes(), "--output-dir")?;
    output::write_file(&json, format!("{:#}\n", crate::report::to_json(&s)).as_bytes(), "--output-dir")?;
    crate::plot::render(&figure, &[s.panel()])?;
    let said: String = [table, json, figure].iter().map(|p| format!("wrote {}\n", p.display())).collect();
    output::write_all(None, &said)
}
