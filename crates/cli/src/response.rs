//! `aeroplate response`: the aeroelastic time response at a fixed Mach
//! number (the paper's Figs. 6, 7, 9, 10, 12, 13, 15), computed by the
//! core's exact propagator ([`aeroplate::analysis::response`]; the runs of a
//! series, the Mach choice, the CSV text and the plot from the core), written as CSV (one
//! row per sample: time, a column per probe, the pressure, the voltage),
//! JSON (`{"time": [...], "probes": [{"x", "y", "w"}], "voltage": [...],
//! "peak_voltage": ...}`), a summary table, and a plot.
//!
//! With a response preset (`--preset fig9`) every series (gain set) of the
//! figure is run at each of its Mach numbers: the paper's (3.08, 3.09) or,
//! with `--relative`, the same fractions of the computed flutter point of
//! the preset's first (uncontrolled) series. The JSON of several curves is
//! `{"series": [{"label", "mach", "time", "probes", "voltage", "peak_voltage"}, ...]}`.

use crate::load::{self, CliError};
use crate::output;
use crate::plot;
use crate::ui;
use crate::{CaseArgs, Format};
use aeroplate::analysis::excitation::ShapeName;
use aeroplate::analysis::nonlinear::response::NonlinearResponse;
use aeroplate::analysis::series::{response_series, MachChoice, ResponseRun};
use aeroplate::input::overrides::Override;
use aeroplate::input::presets;
use aeroplate::studies::chart::response_panels;
use aeroplate::studies::preset_response::preset_runs;
use aeroplate::studies::tables::response_csv;
use aeroplate::{Config, Error, InitialOptions, InitialState, Load, LoadOptions, Response, ResponseSpec};
use clap::ValueEnum;
use serde_json::{json, Value};
use std::fmt::Write;
use std::path::PathBuf;

/// Options of `aeroplate response`.
#[derive(clap::Args, Debug)]
pub struct ResponseArgs {
    #[command(flatten)]
    pub(crate) case: CaseArgs,
    /// Mach number of the flow.
    #[arg(allow_negative_numbers = true, long, conflicts_with = "mach_ratio", help_heading = "Flow")]
    mach: Option<f64>,
    /// Mach number as a fraction of the computed critical Mach number Ma_c
    /// (e.g. 0.99 just below the flutter point, 1 at it).
    #[arg(allow_negative_numbers = true, long, value_name = "RATIO", help_heading = "Flow")]
    mach_ratio: Option<f64>,
    /// With a response preset: use its Mach numbers as fractions of the
    /// computed Ma_c of its uncontrolled series instead of the paper's values.
    #[arg(long, conflicts_with_all = ["mach", "mach_ratio"], help_heading = "Flow")]
    relative: bool,
    /// No flow at all (zeta = mu = 0): the structure with its controller in vacuo.
    #[arg(long, conflicts_with_all = ["mach", "mach_ratio", "relative"], help_heading = "Flow")]
    in_vacuo: bool,
    /// Length of the record (s).
    #[arg(allow_negative_numbers = true, long, default_value_t = 0.2, help_heading = "Sampling")]
    duration: f64,
    /// Number of samples, t = 0 to the duration inclusive (the output
    /// sampling; every sample is exact whatever it is).
    #[arg(long, default_value_t = 2001, help_heading = "Sampling")]
    samples: usize,
    /// Probe point X,Y (m) where w is reported (repeatable) [default: the plate's centre].
    #[arg(long, value_name = "X,Y", help_heading = "Sampling")]
    probe: Vec<String>,
    /// Also output the generalised coordinates r(t) and r_t(t) (JSON only).
    #[arg(long, help_heading = "Sampling")]
    coordinates: bool,
    /// Initial state: sine mode P,Q displaced by --amplitude, from rest [default: 1,1].
    #[arg(long, value_name = "P,Q", conflicts_with_all = ["initial_static", "initial_impulse"], help_heading = "Initial state")]
    initial_mode: Option<String>,
    /// Initial modal displacement of --initial-mode (m) [default: 0.001].
    #[arg(allow_negative_numbers = true, long, help_heading = "Initial state")]
    amplitude: Option<f64>,
    /// Initial state: the static deflection under this uniform pressure (Pa), released at t = 0.
    #[arg(
        allow_negative_numbers = true,
        long,
        value_name = "PA",
        conflicts_with = "initial_impulse",
        help_heading = "Initial state"
    )]
    initial_static: Option<f64>,
    /// Initial state: at rest, struck by a uniform-pressure impulse (Pa s).
    #[arg(allow_negative_numbers = true, long, value_name = "PA_S", help_heading = "Initial state")]
    initial_impulse: Option<f64>,
    /// A uniform-pressure load q(t).
    #[arg(long, value_enum, help_heading = "Load")]
    load: Option<LoadArg>,
    /// Load amplitude (Pa).
    #[arg(allow_negative_numbers = true, long, value_name = "PA", requires = "load", help_heading = "Load")]
    pressure: Option<f64>,
    /// Time the load switches on (s).
    #[arg(allow_negative_numbers = true, long, value_name = "S", default_value_t = 0.0, help_heading = "Load")]
    load_start: f64,
    /// Length of a pulse load (s).
    #[arg(allow_negative_numbers = true, long, value_name = "S", requires = "load", help_heading = "Load")]
    load_duration: Option<f64>,
    /// Frequency of a harmonic load (Hz).
    #[arg(allow_negative_numbers = true, long, value_name = "HZ", requires = "load", help_heading = "Load")]
    frequency: Option<f64>,
    /// Phase of a harmonic load (rad): q = P sin(2 pi f (t - start) + phase) [default: 0].
    #[arg(allow_negative_numbers = true, long, value_name = "RAD", requires = "load", help_heading = "Load")]
    phase: Option<f64>,
    /// Draw w(t) at the first probe and V0(t) into FILE.svg or FILE.png.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// The large-deflection (von Karman) reduced model's response instead
    /// (adaptive Dormand-Prince 5(4); [nonlinear] modes): one case at one
    /// Mach number (--mach or --mach-ratio), from the initial state, w / h
    /// at one probe [default: 0.75 a, 0.5 b]; no load, no --coordinates.
    #[arg(long)]
    nonlinear: bool,
}

impl ResponseArgs {
    /// The files this run writes: `--output` and `--plot`.
    pub fn outputs(&self) -> (Option<&std::path::Path>, Option<&std::path::Path>) {
        (self.case.output.as_deref(), self.plot.as_deref())
    }
}

/// Shapes of the load history.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoadArg {
    /// q = P from --load-start on.
    Step,
    /// q = P for --load-duration from --load-start.
    Pulse,
    /// q = P sin(2 pi f (t - start) + phase) from --load-start on.
    Harmonic,
}

fn pair(key: &str, s: &str, what: &str) -> Result<(String, String), CliError> {
    s.split_once(',')
        .map(|(a, b)| (a.trim().to_string(), b.trim().to_string()))
        .ok_or_else(|| CliError::from(Error::invalid(key, s, format!("expected {what}"))))
}

fn probes(args: &ResponseArgs) -> Result<Vec<[f64; 2]>, CliError> {
    args.probe
        .iter()
        .map(|s| {
            let (x, y) = pair("--probe", s, "X,Y in metres, e.g. 0.15,0.1")?;
            match (x.parse::<f64>(), y.parse::<f64>()) {
                (Ok(x), Ok(y)) => Ok([x, y]),
                _ => Err(CliError::from(Error::invalid("--probe", s, "expected X,Y in metres, e.g. 0.15,0.1"))),
            }
        })
        .collect()
}

fn initial(args: &ResponseArgs) -> Result<InitialState, CliError> {
    let mode = match &args.initial_mode {
        None => None,
        Some(s) => {
            let bad =
                || CliError::from(Error::invalid("--initial-mode", s, "expected P,Q half-wave numbers, e.g. 1,1"));
            let (p, q) = pair("--initial-mode", s, "P,Q half-wave numbers, e.g. 1,1")?;
            Some((p.parse::<usize>().map_err(|_| bad())?, q.parse::<usize>().map_err(|_| bad())?))
        }
    };
    let options = InitialOptions {
        mode,
        amplitude: args.amplitude,
        static_pressure: args.initial_static,
        impulse: args.initial_impulse,
        ..InitialOptions::default()
    };
    options.state().map_err(as_flags)
}

/// The core names the flat options (`initial.KEY`, `load.KEY`, as Python
/// writes them); the CLI's user typed flags: name those.
fn as_flags(e: Error) -> CliError {
    let flag = |key: &str| match key {
        "initial.mode" => "--initial-mode",
        "initial.amplitude" => "--amplitude",
        "initial.static_pressure" => "--initial-static",
        "initial.impulse" => "--initial-impulse",
        "load.pressure" => "--pressure",
        "load.start" => "--load-start",
        "load.duration" => "--load-duration",
        "load.frequency_hz" => "--frequency",
        "load.phase" => "--phase",
        _ => "",
    };
    CliError::from(match e {
        Error::InvalidParameter { key, value, reason } if !flag(&key).is_empty() => {
            Error::InvalidParameter { key: flag(&key).to_string(), value, reason }
        }
        e => e,
    })
}

fn load_of(args: &ResponseArgs) -> Result<Option<Load>, CliError> {
    let Some(kind) = args.load else { return Ok(None) };
    let shape = match kind {
        LoadArg::Step => ShapeName::Step,
        LoadArg::Pulse => ShapeName::Pulse,
        LoadArg::Harmonic => ShapeName::Harmonic,
    };
    let options = LoadOptions {
        shape,
        pressure: args.pressure,
        start: Some(args.load_start),
        duration: args.load_duration,
        frequency_hz: args.frequency,
        phase: args.phase,
    };
    options.load().map(Some).map_err(as_flags)
}

/// Run `aeroplate response`.
pub fn run(args: &ResponseArgs) -> Result<(), CliError> {
    if let Some(p) = &args.plot {
        plot::check_path(p)?;
    }
    if args.nonlinear {
        return run_nonlinear(args);
    }
    let case = &args.case;
    let base = load::config(case.config.as_deref(), case.preset.as_deref(), &case.set)?;
    let overrides = case.set.iter().map(|s| Override::parse(s)).collect::<aeroplate::Result<Vec<_>>>()?;
    let preset = case.preset.as_deref().map(presets::preset).transpose()?;
    let figure = preset.as_ref().map(|p| preset_runs(p, &base, &overrides)).transpose()?.flatten();
    // The cases (one per series) and the Mach numbers.
    let cases: Vec<(String, Config)> = match &figure {
        Some(f) => f.cases.clone(),
        None => vec![(String::new(), base)],
    };
    let machs: Vec<MachChoice> = match (args.mach, args.mach_ratio, args.in_vacuo, &figure) {
        (_, _, true, _) => vec![MachChoice::InVacuo],
        (Some(m), _, _, _) => vec![MachChoice::Absolute(m)],
        (_, Some(r), _, _) => vec![MachChoice::Ratio(r)],
        (None, None, false, Some(f)) => {
            if args.relative {
                f.relative.clone()
            } else {
                f.paper.clone()
            }
        }
        (None, None, false, None) => {
            return Err(CliError::from(Error::invalid(
                "--mach",
                "(missing)",
                "give --mach, --mach-ratio or --in-vacuo (or a response preset such as --preset fig7)",
            )))
        }
    };
    if args.relative && figure.is_none() {
        return Err(CliError::from(Error::invalid(
            "--relative",
            "true",
            "needs a response preset (fig6, fig7, fig9, fig10, fig12, fig13, fig15); use --mach-ratio otherwise",
        )));
    }
    let mut spec = ResponseSpec::new(0.0, args.duration, args.samples);
    spec.probes = probes(args)?;
    spec.initial = initial(args)?;
    spec.load = load_of(args)?;
    spec.coordinates = args.coordinates;
    // The sampling and each given Mach number are checked before any structural solve.
    for choice in &machs {
        choice.check(&spec).map_err(|e| match e {
            Error::InvalidParameter { key, value, reason } if key == "mach_ratio" => {
                CliError::from(Error::InvalidParameter { key: "--mach-ratio".into(), value, reason })
            }
            e => CliError::from(e),
        })?;
    }
    let file = case.config.as_ref().map(|p| p.display().to_string());
    let systems = cases
        .iter()
        .map(|(l, c)| {
            let model = c.validate().map(load::limited).map_err(|error| CliError::in_file(file.clone(), error))?;
            model.check_cost(&spec.request(&model))?;
            Ok((l.clone(), model.system()?))
        })
        .collect::<Result<Vec<_>, CliError>>()?;
    let refs: Vec<(String, &aeroplate::AeroelasticSystem)> = systems.iter().map(|(l, s)| (l.clone(), s)).collect();
    let runs = response_series(&refs, &machs, &spec)?;
    if let Some(p) = &args.plot {
        let title = case.preset.as_deref().map(|n| format!("{n}: time response")).unwrap_or("time response".into());
        plot::render(p, &response_panels(&title, &runs))?;
    }
    let text = match case.format {
        Format::Json => json_text(&runs),
        Format::Csv => response_csv(&runs),
        Format::Table => table_text(&runs),
    };
    output::write_all(case.output.as_deref(), &text)
}

fn response_json(r: &Response) -> Value {
    crate::report::to_json(r)
}

/// JSON of one run (the single-object shape) or several (`{"series": [...]}`).
pub(crate) fn json_text(runs: &[ResponseRun]) -> String {
    if let [one] = runs {
        return format!("{}\n", response_json(&one.response));
    }
    let series: Vec<Value> = runs
        .iter()
        .map(|r| {
            let mut v = response_json(&r.response);
            v["label"] = json!(r.name());
            v
        })
        .collect();
    format!("{}\n", json!({ "series": series }))
}

fn table_text(runs: &[ResponseRun]) -> String {
    let mut s = String::new();
    if let Some(r) = runs.first() {
        let t = &r.response.time;
        let _ = writeln!(
            s,
            "time response, {} samples over {} s (use --format csv or json for the samples)",
            t.len(),
            t.last().copied().unwrap_or(0.0)
        );
    }
    for r in runs {
        let resp = &r.response;
        let name = r.name();
        let _ = writeln!(s, "{name}");
        for p in &resp.probes {
            let peak = p.w.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            // Envelope over the first and last tenth of the record.
            let tenth = (p.w.len() / 10).max(1);
            let env = |w: &[f64]| w.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let (first, last) = (env(&p.w[..tenth]), env(&p.w[p.w.len() - tenth..]));
            let _ = writeln!(
                s,
                "  w({}, {}): peak |w| {:.4e} m, last/first tenth envelope {:.4}",
                p.x,
                p.y,
                peak,
                if first > 0.0 { last / first } else { f64::NAN }
            );
        }
        if let Some(v) = resp.peak_voltage {
            let _ = writeln!(s, "  peak control voltage |V0| {v:.4e} V");
        }
        for (k, v) in resp.peak_voltages.iter().flatten().enumerate() {
            let _ = writeln!(s, "  peak control voltage of patch {} |V| {v:.4e} V", k + 1);
        }
    }
    s
}

/// The options of a linear response that `--nonlinear` does not take: the
/// first one given, named by its flag.
fn linear_only(args: &ResponseArgs) -> Option<(&'static str, String, &'static str)> {
    if let Some(load) = args.load {
        let name = load.to_possible_value().map(|v| v.get_name().to_string()).unwrap_or_default();
        return Some(("--load", name, "the nonlinear response has no load"));
    }
    if args.load_start != 0.0 {
        return Some(("--load-start", args.load_start.to_string(), "the nonlinear response has no load"));
    }
    if args.in_vacuo {
        return Some(("--in-vacuo", "true".into(), "the nonlinear response runs in the flow (--mach or --mach-ratio)"));
    }
    if args.relative {
        return Some(("--relative", "true".into(), "the nonlinear response runs one case at one Mach number"));
    }
    if args.coordinates {
        return Some(("--coordinates", "true".into(), "the nonlinear response reports w / h and the voltages only"));
    }
    if args.probe.len() > 1 {
        return Some(("--probe", args.probe.join(" --probe "), "the nonlinear response takes one probe"));
    }
    None
}

/// `aeroplate response --nonlinear`: the reduced von Karman model's time
/// response ([`aeroplate::Model::nonlinear_response`]) at one Mach number
/// (`--mach`, or `--mach-ratio` of the linear Ma_c as the linear response
/// takes it), from the initial state of the same options; JSON is the
/// core's [`NonlinearResponse`], CSV `time,w_over_h` and a voltage column
/// per patch.
fn run_nonlinear(args: &ResponseArgs) -> Result<(), CliError> {
    if let Some((flag, value, why)) = linear_only(args) {
        return Err(CliError::from(Error::invalid(flag, value, format!("does not apply to --nonlinear: {why}"))));
    }
    let case = &args.case;
    if let Some(name) = &case.preset {
        if matches!(presets::preset(name)?.figure, presets::Figure::Response { .. }) {
            return Err(CliError::from(Error::invalid(
                "--preset",
                name,
                "is a response preset (several series and Mach numbers); --nonlinear runs one case at one Mach \
                 number: `aeroplate preset show NAME` gives a case file of one series",
            )));
        }
    }
    let model = load::model(case.config.as_deref(), case.preset.as_deref(), &case.set)?;
    let probe = crate::lco::probe_of(&model, args.probe.first().map(String::as_str))?;
    let init = initial(args)?;
    // The Mach number (an absolute one checked now), the sampling and the
    // cost before any structural solve.
    let mut spec = ResponseSpec::new(0.0, args.duration, args.samples);
    spec.coordinates = false;
    let ratio = match (args.mach, args.mach_ratio) {
        (Some(m), _) => {
            spec.mach = aeroplate::model::piston::check_mach("--mach", m)?;
            None
        }
        (None, Some(r)) => {
            MachChoice::Ratio(r).check(&spec).map_err(|e| crate::lco::renamed(e, "mach_ratio", "--mach-ratio"))?;
            spec.aerodynamics = false;
            Some(r)
        }
        (None, None) => {
            return Err(CliError::from(Error::invalid(
                "--mach",
                "(missing)",
                "give --mach or --mach-ratio with --nonlinear",
            )))
        }
    };
    spec.check()?;
    model.check_cost(&spec.request(&model))?;
    let (mach, label) = match ratio {
        Some(r) => {
            let m = model.system()?.mach_at_ratio(r)?;
            (m, format!("Ma = {r} x Ma_c = {m:.4}"))
        }
        None => (spec.mach, format!("Ma = {}", spec.mach)),
    };
    ui::verbose(|| format!("{}; the nonlinear response at {label}", case.describe(&model)));
    let r = model.nonlinear_response(mach, &init, args.duration, args.samples, probe)?;
    if let Some(p) = &args.plot {
        let title = format!("nonlinear response, {label}");
        plot::render(p, &nonlinear_panels(&title, &r))?;
    }
    let text = match case.format {
        Format::Json => format!("{}\n", crate::report::to_json(&r)),
        Format::Csv => nonlinear_csv(&r),
        Format::Table => nonlinear_table(&r, &label),
    };
    output::write_all(case.output.as_deref(), &text)
}

/// `time,w_over_h`, then the voltage of each patch (`voltage`, or
/// `voltage_1`, ... with several, as the linear response's CSV).
pub(crate) fn nonlinear_csv(r: &NonlinearResponse) -> String {
    let mut header = vec!["time".to_string(), "w_over_h".to_string()];
    header.extend(crate::lco::patch_columns("voltage", r.voltage.len()));
    let rows = (0..r.time.len()).map(|i| {
        let mut row = vec![r.time[i].to_string(), r.w_over_h[i].to_string()];
        row.extend(r.voltage.iter().map(|v| v.get(i).map(f64::to_string).unwrap_or_default()));
        row
    });
    aeroplate::studies::tables::csv_table(header, rows)
}

fn nonlinear_table(r: &NonlinearResponse, label: &str) -> String {
    let mut s = String::new();
    let t_end = r.time.last().copied().unwrap_or(0.0);
    let _ = writeln!(
        s,
        "nonlinear time response (von Karman), {label}, {} samples over {t_end} s (use --format csv or json for the samples)",
        r.time.len()
    );
    let peak = r.w_over_h.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let (x, y) = (crate::lco::short(r.probe[0]), crate::lco::short(r.probe[1]));
    let _ = writeln!(s, "  w({x}, {y}) / h: peak |w|/h {peak:.6e}");
    let _ = writeln!(
        s,
        "  settled amplitude (peaks of the last tenth) {:.6e}; {} peaks",
        r.settled_amplitude(0.1),
        r.peaks.len()
    );
    for (k, v) in r.voltage.iter().enumerate() {
        let peak = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let _ = writeln!(s, "  peak voltage of patch {} |V| {peak:.4e} V", k + 1);
    }
    let _ = writeln!(
        s,
        "  {}: {} steps accepted, {} rejected, {} evaluations",
        r.method, r.steps[0], r.steps[1], r.steps[2]
    );
    s
}

/// w / h at the probe against time, and each patch's voltage.
fn nonlinear_panels(title: &str, r: &NonlinearResponse) -> Vec<plot::Panel> {
    use plot::{Curve, Panel};
    let probe = format!("w({}, {})", crate::lco::short(r.probe[0]), crate::lco::short(r.probe[1]));
    let mut out = vec![Panel {
        title: format!("{title}: {probe}"),
        x_label: "time t [s]".into(),
        y_label: format!("{probe} / h [-]"),
        curves: vec![Curve {
            label: format!("Ma = {}", r.mach),
            points: r.time.iter().copied().zip(r.w_over_h.iter().copied()).collect(),
            color: 0,
            dots: false,
        }],
        marks: Vec::new(),
        zero_line: true,
    }];
    if !r.voltage.is_empty() {
        out.push(Panel {
            title: format!("{title}: control voltage"),
            x_label: "time t [s]".into(),
            y_label: "V [V]".into(),
            curves: r
                .voltage
                .iter()
                .enumerate()
                .map(|(k, v)| Curve {
                    label: format!("patch {}", k + 1),
                    points: r.time.iter().copied().zip(v.iter().copied()).collect(),
                    color: k,
                    dots: false,
                })
                .collect(),
            marks: Vec::new(),
            zero_line: true,
        });
    }
    out
}
