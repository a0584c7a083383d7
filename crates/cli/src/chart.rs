//! `aeroplate chart`: the thermal-flutter regime chart of the
//! large-deflection (von Karman) reduced model (the core's
//! [`aeroplate::Model::regime_chart`]): over a grid of one in-plane load
//! (`--vary KEY=SPEC`, the key one of [`LOAD_KEYS`]) and Mach numbers
//! (`--mach SPEC`), each point integrated in time and its settled motion
//! classified as flat, buckled, periodic or chaotic. Written as CSV (one
//! row per point: the key's last segment, `mach`, `regime`, `amplitude`,
//! `mean`, `levels`, `error`), JSON (the whole [`RegimeChart`]), a table
//! (a grid of one-letter codes, values down and Mach across) and a map of
//! the regimes.

use crate::load::{self, CliError};
use crate::output;
use crate::plot::{Curve, Panel, Stroke};
use crate::postbuckling::{axis_label, column};
use crate::CaseArgs;
use aeroplate::analysis::nonlinear::chart::{Regime, RegimeChart, RegimePoint, CHART_PERIODS};
use aeroplate::studies::tables::csv_table;
use aeroplate::system::cost::Request;
use aeroplate::{Error, Model};
use std::fmt::Write;
use std::path::PathBuf;

/// Options of `aeroplate chart`.
#[derive(clap::Args, Debug)]
pub struct ChartArgs {
    #[command(flatten)]
    pub(crate) case: CaseArgs,
    /// The in-plane load varied and its values: KEY=START:STOP:STEP
    /// (inclusive) or KEY=v1,v2,..., KEY one of load.delta_t, load.nx,
    /// load.ny, load.nxy (given once).
    #[arg(long, value_name = "KEY=VALUES", allow_hyphen_values = true)]
    vary: Vec<String>,
    /// Mach numbers: one value, a list v1,v2,... or START:STOP:STEP (inclusive).
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    mach: Option<String>,
    /// Draw the map of the regimes (the load's values up, Mach across, a
    /// colour per regime) into FILE.svg or FILE.png.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

impl ChartArgs {
    /// The files this run writes: `--output` and `--plot`.
    pub fn outputs(&self) -> (Option<&std::path::Path>, Option<&std::path::Path>) {
        (self.case.output.as_deref(), self.plot.as_deref())
    }

    /// The `--vary` options as given (the context of the run's errors).
    pub fn vary(&self) -> &[String] {
        &self.vary
    }
}

/// The Mach numbers of `--mach`, each one piston theory takes.
fn machs(spec: Option<&str>) -> Result<Vec<f64>, CliError> {
    let Some(spec) = spec else {
        return Err(CliError::from(Error::invalid(
            "--mach",
            "(missing)",
            "give the Mach numbers, --mach SPEC (SPEC: one value, v1,v2,... or START:STOP:STEP)",
        )));
    };
    let machs = crate::lco::numbers("--mach", spec)?;
    for &m in &machs {
        aeroplate::model::piston::check_mach("--mach", m)?;
    }
    Ok(machs)
}

/// The core's refusals as the CLI's flags: the key and the grid's size
/// (`vary`) as `--vary`, a Mach number (`mach`) as `--mach`.
fn renamed(e: Error) -> CliError {
    match e {
        Error::InvalidParameter { ref key, .. } if key == "mach" => crate::lco::renamed(e, "mach", "--mach"),
        e => crate::lco::renamed(e, "vary", "--vary"),
    }
}

/// Run `aeroplate chart`.
pub fn run(args: &ChartArgs) -> Result<(), CliError> {
    let case = &args.case;
    let (key, values) = crate::postbuckling::axis_of(&args.vary, "the chart")?;
    let machs = machs(args.mach.as_deref())?;
    let model = load::model(case.config.as_deref(), case.preset.as_deref(), &case.set)?;
    ui_verbose(case, &model, &key, values.len(), machs.len());
    // One assembly of the linear system (the reduced model and its load
    // stiffness are built from it); the runs' count is bounded by the core.
    model.check_cost(&Request::System)?;
    let chart = model.regime_chart(&key, &values, &machs).map_err(renamed)?;
    output::emit(case, &chart, args.plot.as_deref(), "regimes", panel, csv_text, |c: &_| table_text(c, machs.len()))
}

fn ui_verbose(case: &CaseArgs, model: &Model, key: &str, values: usize, machs: usize) {
    crate::ui::verbose(|| {
        format!(
            "{}; {values} values of {key} x {machs} Mach numbers, each a run of {CHART_PERIODS} periods; \
             the reduced model on {} modes",
            case.describe(model),
            model.config().nonlinear.modes.unwrap_or(aeroplate::system::nonlinear::DEFAULT_NONLINEAR_MODES),
        )
    });
}

/// A regime in words, as the JSON writes it (empty for a failed point).
pub fn regime_name(r: Option<Regime>) -> &'static str {
    match r {
        Some(Regime::Flat) => "flat",
        Some(Regime::Buckled) => "buckled",
        Some(Regime::Periodic) => "periodic",
        Some(Regime::Chaotic) => "chaotic",
        None => "",
    }
}

/// The CSV: a row per point, values slowest.
pub fn csv_text(c: &RegimeChart) -> String {
    let header = [column(&c.key), "mach", "regime", "amplitude", "mean", "levels", "error"].map(String::from);
    let rows = c.points.iter().map(|p| {
        vec![
            p.value.to_string(),
            p.mach.to_string(),
            regime_name(p.regime).to_string(),
            p.amplitude.to_string(),
            p.mean.to_string(),
            p.levels.to_string(),
            p.error.clone().unwrap_or_default(),
        ]
    });
    csv_table(header, rows)
}

/// A point's code in the table: F flat, B buckled, P periodic (Pk with k
/// levels of the maxima, k > 1), C chaotic, E failed.
pub fn code(p: &RegimePoint) -> String {
    match p.regime {
        Some(Regime::Flat) => "F".into(),
        Some(Regime::Buckled) => "B".into(),
        Some(Regime::Periodic) if p.levels > 1 => format!("P{}", p.levels),
        Some(Regime::Periodic) => "P".into(),
        Some(Regime::Chaotic) => "C".into(),
        None => "E".into(),
    }
}

/// The table: a grid of [`code`]s, a row per value and a column per Mach
/// number (`machs` of them), then the legend and the failed points' errors.
pub fn table_text(c: &RegimeChart, machs: usize) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "regimes of the von Karman model on {} modes against {} and Mach (each a run of {CHART_PERIODS} periods)",
        c.modes, c.key
    );
    let machs = machs.max(1);
    let head = column(&c.key);
    let _ = write!(s, "{:>14}", format!("{head} \\ Ma"));
    for p in c.points.iter().take(machs) {
        let _ = write!(s, " {:>8}", crate::lco::short(p.mach));
    }
    let _ = writeln!(s);
    for row in c.points.chunks(machs) {
        let _ = write!(s, "{:>14}", crate::lco::short(row[0].value));
        for p in row {
            let _ = write!(s, " {:>8}", code(p));
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "F flat, B buckled (at rest), P periodic (Pk: its maxima take k levels), C chaotic, E failed");
    for p in c.points.iter().filter(|p| p.regime.is_none()) {
        let _ = writeln!(
            s,
            "E at {} = {}, Ma {}: {}",
            head,
            crate::lco::short(p.value),
            crate::lco::short(p.mach),
            p.error.as_deref().unwrap_or("failed")
        );
    }
    s
}

/// The map: a dot per point at (Mach, value), a colour per regime (the
/// periodic motions of more than one level apart from the simple ones),
/// each regime present named in the legend.
pub fn panel(title: &str, c: &RegimeChart) -> (Panel, Vec<Stroke>) {
    type Class = (&'static str, usize, fn(&RegimePoint) -> bool);
    let classes: [Class; 6] = [
        ("flat", 2, |p| p.regime == Some(Regime::Flat)),
        ("buckled", 0, |p| p.regime == Some(Regime::Buckled)),
        ("periodic (one level)", 1, |p| p.regime == Some(Regime::Periodic) && p.levels <= 1),
        ("periodic (several levels)", 3, |p| p.regime == Some(Regime::Periodic) && p.levels > 1),
        ("chaotic", 7, |p| p.regime == Some(Regime::Chaotic)),
        ("failed", 6, |p| p.regime.is_none()),
    ];
    let mut curves = Vec::new();
    for (label, color, pick) in classes {
        let points: Vec<(f64, f64)> = c.points.iter().filter(|p| pick(p)).map(|p| (p.mach, p.value)).collect();
        if !points.is_empty() {
            curves.push(Curve { label: label.into(), points, color, dots: true });
        }
    }
    let strokes = vec![Stroke::Dots; curves.len()];
    let panel = Panel {
        title: format!("{title}: {} modes", c.modes),
        x_label: "Mach number Ma [-]".into(),
        y_label: axis_label(&c.key),
        curves,
        marks: Vec::new(),
        zero_line: false,
    };
    (panel, strokes)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn point(value: f64, mach: f64, regime: Option<Regime>, levels: usize) -> RegimePoint {
        RegimePoint {
            value,
            mach,
            regime,
            amplitude: 0.5,
            mean: 0.0,
            levels,
            error: regime.is_none().then(|| "went wrong, here".into()),
        }
    }

    fn chart() -> RegimeChart {
        RegimeChart {
            key: "load.delta_t".into(),
            modes: 6,
            points: vec![
                point(0.0, 2.0, Some(Regime::Flat), 0),
                point(0.0, 8.0, Some(Regime::Periodic), 1),
                point(5.0, 2.0, Some(Regime::Periodic), 2),
                point(5.0, 8.0, None, 0),
            ],
        }
    }

    #[test]
    fn the_csv_has_a_row_per_point() {
        let csv = csv_text(&chart());
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], "delta_t,mach,regime,amplitude,mean,levels,error");
        assert_eq!(lines[1], "0,2,flat,0.5,0,0,");
        assert_eq!(lines[4], "5,8,,0.5,0,0,\"went wrong, here\"");
    }

    #[test]
    fn the_table_is_a_grid_of_codes() {
        let t = table_text(&chart(), 2);
        assert!(t.lines().nth(2).unwrap().ends_with("F        P"), "{t}");
        assert!(t.lines().nth(3).unwrap().ends_with("P2        E"), "{t}");
        assert!(t.contains("E at delta_t = 5, Ma 8: went wrong, here"), "{t}");
    }

    #[test]
    fn the_map_names_each_regime_present() {
        let (panel, strokes) = panel("regimes", &chart());
        let labels: Vec<&str> = panel.curves.iter().map(|c| c.label.as_str()).collect();
        assert_eq!(labels, ["flat", "periodic (one level)", "periodic (several levels)", "failed"]);
        assert_eq!(strokes.len(), 4);
        assert_eq!(panel.curves[0].points, [(2.0, 0.0)]);
    }

    #[test]
    fn the_mach_numbers_are_required_and_checked() {
        assert!(machs(None).unwrap_err().to_string().contains("--mach"));
        assert!(machs(Some("0.5")).unwrap_err().to_string().contains("--mach"));
        assert_eq!(machs(Some("2:4:1")).unwrap(), [2.0, 3.0, 4.0]);
    }
}
