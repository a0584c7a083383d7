//! `aeroplate postbuckling`: the static equilibria of the large-deflection
//! (von Karman) reduced model in vacuo as one in-plane load grows (the
//! core's [`aeroplate::Model::postbuckling`]: the flat plate, the buckled
//! branch from the reduced model's buckling value and its mirror image,
//! each with its stability). The load and its values are one `--vary
//! KEY=SPEC` in the study axis grammar ([`Axis::parse`]), the key one of
//! [`LOAD_KEYS`]. Written as CSV (one row per equilibrium at a requested
//! value: the key's last segment, `centre_deflection`, `stable`,
//! `branch`), JSON (the whole [`PostbucklingReport`]), a table, and a plot
//! of the centre deflection against the load.

use crate::load::{self, CliError};
use crate::output;
use crate::plot::{self, Curve, Panel, Stroke};
use crate::CaseArgs;
use aeroplate::analysis::nonlinear::postbuckling::{PostbucklingPoint, PostbucklingReport, LOAD_KEYS};
use aeroplate::studies::axis::Axis;
use aeroplate::studies::chart::Mark;
use aeroplate::studies::tables::csv_table;
use aeroplate::system::cost::Request;
use aeroplate::{Error, Model};
use std::fmt::Write;
use std::path::PathBuf;

/// Options of `aeroplate postbuckling`.
#[derive(clap::Args, Debug)]
pub struct PostbucklingArgs {
    #[command(flatten)]
    pub(crate) case: CaseArgs,
    /// The in-plane load varied and its values: KEY=START:STOP:STEP
    /// (inclusive) or KEY=v1,v2,..., KEY one of load.delta_t, load.nx,
    /// load.ny, load.nxy (given once).
    #[arg(long, value_name = "KEY=VALUES", allow_hyphen_values = true)]
    vary: Vec<String>,
    /// Draw the centre deflection against the load (the buckled branch and
    /// its mirror, the flat plate: stable solid, unstable dashed; the
    /// requested equilibria as dots) into FILE.svg or FILE.png.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

impl PostbucklingArgs {
    /// The files this run writes: `--output` and `--plot`.
    pub fn outputs(&self) -> (Option<&std::path::Path>, Option<&std::path::Path>) {
        (self.case.output.as_deref(), self.plot.as_deref())
    }

    /// The `--vary` options as given (the context of the run's errors).
    pub fn vary(&self) -> &[String] {
        &self.vary
    }
}

/// The key and the values of the one `--vary`: the axis grammar of a
/// study, every value a number.
pub fn axis(vary: &[String]) -> Result<(String, Vec<f64>), CliError> {
    axis_of(vary, "post-buckling")
}

/// [`axis`] for the command doing `what` (named when `--vary` is repeated).
pub fn axis_of(vary: &[String], what: &str) -> Result<(String, Vec<f64>), CliError> {
    let spec = match vary {
        [one] => one,
        [] => {
            return Err(CliError::from(Error::invalid(
                "--vary",
                "(missing)",
                format!(
                    "give the load and its values, --vary KEY=START:STOP:STEP or KEY=v1,v2,... with KEY one of {}",
                    LOAD_KEYS.join(", ")
                ),
            )))
        }
        [_, more @ ..] => {
            return Err(CliError::from(Error::invalid(
                "--vary",
                more.join(" "),
                format!("{what} varies one load: give --vary once"),
            )))
        }
    };
    let axis = Axis::parse(spec)?;
    let values = axis
        .values
        .iter()
        .map(|v| match v {
            toml::Value::Float(f) => Ok(*f),
            toml::Value::Integer(i) => Ok(*i as f64),
            other => Err(Error::invalid(&axis.key, other, "a load value must be a number")),
        })
        .collect::<aeroplate::Result<Vec<f64>>>()?;
    Ok((axis.key, values))
}

/// The core's refusal of the key (`vary`) as the CLI's `--vary`.
fn renamed(e: Error) -> CliError {
    crate::lco::renamed(e, "vary", "--vary")
}

/// Run `aeroplate postbuckling`.
pub fn run(args: &PostbucklingArgs) -> Result<(), CliError> {
    let case = &args.case;
    let (key, values) = axis(&args.vary)?;
    let model = load::model(case.config.as_deref(), case.preset.as_deref(), &case.set)?;
    ui_verbose(case, &model, &key, values.len());
    model.check_cost(&Request::Buckling)?;
    // The core refuses a key it does not vary (naming `vary`) before any assembly.
    let report = model.postbuckling(&key, &values).map_err(renamed)?;
    output::emit(case, &report, args.plot.as_deref(), "post-buckling", panel, csv_text, table_text)
}

fn ui_verbose(case: &CaseArgs, model: &Model, key: &str, n: usize) {
    crate::ui::verbose(|| {
        format!(
            "{}; {n} values of {key}; the reduced model on {} modes, in vacuo",
            case.describe(model),
            model.config().nonlinear.modes.unwrap_or(aeroplate::system::nonlinear::DEFAULT_NONLINEAR_MODES),
        )
    });
}

/// The last segment of a dotted key (`load.delta_t` -> `delta_t`): the CSV's first column.
pub fn column(key: &str) -> &str {
    key.rsplit('.').next().unwrap_or(key)
}

/// The CSV of the requested equilibria: a row per point.
pub fn csv_text(r: &PostbucklingReport) -> String {
    let header = [column(&r.key), "centre_deflection", "stable", "branch"].map(String::from).to_vec();
    let rows = r.points.iter().map(|p| {
        vec![p.value.to_string(), p.centre_deflection.to_string(), p.stable.to_string(), p.branch.to_string()]
    });
    csv_table(header, rows)
}

/// A branch number in words.
fn branch_name(p: &PostbucklingPoint) -> &'static str {
    match p.branch {
        0 => "0 flat",
        1 => "1 buckled",
        2 => "2 mirror",
        _ => "?",
    }
}

/// The table: the key, the buckling value, the modes and why the
/// continuation stopped; then a line per equilibrium.
pub fn table_text(r: &PostbucklingReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "post-buckling of the von Karman model on {} modes in vacuo against {}: critical {} = {:.6} \
         (where the flat plate buckles); branch traced over {} equilibria, stopped: {}",
        r.modes,
        r.key,
        column(&r.key),
        r.critical,
        r.branch.len(),
        r.stop
    );
    let _ = writeln!(s, "{:>14} {:>14} {:>8}  branch", column(&r.key), "w_centre/h", "stable");
    for p in &r.points {
        let _ = writeln!(
            s,
            "{:>14} {:>14.6} {:>8}  {}",
            crate::lco::short(p.value),
            p.centre_deflection,
            if p.stable { "yes" } else { "no" },
            branch_name(p)
        );
    }
    s
}

/// An axis title for a `[load]` key, with its unit.
pub fn axis_label(key: &str) -> String {
    match key {
        "load.delta_t" => "temperature rise delta_t [K]".into(),
        "load.nx" => "in-plane resultant N_x [N/m]".into(),
        "load.ny" => "in-plane resultant N_y [N/m]".into(),
        "load.nxy" => "in-plane shear resultant N_xy [N/m]".into(),
        other => other.into(),
    }
}

/// The centre deflection against the load: the flat plate (stable from
/// zero load up to the buckling value, unstable beyond it), the traced
/// branch and its mirror image (negated) in runs of one stability (solid
/// stable, dashed unstable), the requested equilibria as dots and the
/// buckling point marked; with each curve's stroke.
pub fn panel(title: &str, r: &PostbucklingReport) -> (Panel, Vec<Stroke>) {
    let mut curves = Vec::new();
    let mut strokes = Vec::new();
    let vc = r.critical;
    let xs = r.points.iter().chain(&r.branch).map(|p| p.value).chain([vc, 0.0]);
    let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    // The flat plate: stable on the side of the buckling value toward zero load.
    let (stable_end, unstable_end) = if vc >= 0.0 { (lo, hi) } else { (hi, lo) };
    let mut seen_flat = [false; 2];
    for (end, stable) in [(stable_end, true), (unstable_end, false)] {
        if end != vc {
            curves.push(Curve {
                label: plot::legend("flat plate", stable, &mut seen_flat),
                points: vec![(end.min(vc), 0.0), (end.max(vc), 0.0)],
                color: 6,
                dots: false,
            });
            strokes.push(if stable { Stroke::Solid } else { Stroke::Dashed });
        }
    }
    let top = r.branch.iter().map(|p| p.centre_deflection.abs()).fold(0.0, f64::max);
    let scale = (hi - lo, 2.0 * top);
    let mut seen = [false; 2];
    for sign in [1.0, -1.0] {
        let branch: Vec<((f64, f64), bool)> =
            r.branch.iter().map(|p| ((p.value, sign * p.centre_deflection), p.stable)).collect();
        for (c, s) in plot::stability_runs((vc, 0.0), &branch, scale, "buckled plate", 0, &mut seen) {
            curves.push(c);
            strokes.push(s);
        }
    }
    curves.push(Curve {
        label: "requested loads".into(),
        points: r.points.iter().map(|p| (p.value, p.centre_deflection)).collect(),
        color: 1,
        dots: true,
    });
    strokes.push(Stroke::Dots);
    let panel = Panel {
        title: format!("{title}: {} modes, in vacuo", r.modes),
        x_label: axis_label(&r.key),
        y_label: "centre deflection w(a/2, b/2) / h [-]".into(),
        curves,
        marks: vec![Mark { label: format!("buckling {} = {:.6}", column(&r.key), vc), at: (vc, 0.0) }],
        zero_line: false,
    };
    (panel, strokes)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn one_vary_of_numbers() {
        let v = |s: &[&str]| s.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(axis(&v(&["load.delta_t=1:3:1"])).unwrap(), ("load.delta_t".into(), vec![1.0, 2.0, 3.0]));
        assert_eq!(axis(&v(&["load.nx=-1e5,-2e5,3"])).unwrap(), ("load.nx".into(), vec![-1e5, -2e5, 3.0]));
        for bad in [&[][..], &["load.nx=1", "load.ny=1"], &["load.nx"], &["load.nx=a,b"], &["load.nx=3:1:1"]] {
            let e = axis(&v(bad)).unwrap_err().to_string();
            assert!(e.contains("--vary") || e.contains("`load.nx`"), "{bad:?}: {e}");
        }
    }

    #[test]
    fn the_column_is_the_last_segment() {
        assert_eq!(column("load.delta_t"), "delta_t");
        assert_eq!(column("nx"), "nx");
    }
}
