//! `aeroplate`: the command-line front of the aeroplate solver. It parses
//! arguments, reads configs and presents results; every computation and
//! every input check is the core library's.
//!
//! Exit status: 0 success (also when stdout's reader closes the pipe), 2
//! bad input (arguments, config, values, an output path that is not a
//! regular file), 1 a failed analysis or a failed read or write; each
//! failure prints one message on stderr. Everything else on stderr
//! (progress bars, `--verbose` lines) goes through [`ui`]; results go to
//! stdout or `--output` only.
mod chart;
mod design;
mod lco;
mod load;
mod manual;
mod output;
mod plot;
mod postbuckling;
mod report;
mod reproduce;
mod response;
mod study;
mod sweep;
mod ui;

use aeroplate::studies::study::{Axis, Compute, Study};
use aeroplate::system::cost::Request;
use clap::{CommandFactory, FromArgMatches, Parser, Subcommand, ValueEnum};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Supersonic panel flutter of FG-GPL plates with a piezoelectric patch.
#[derive(Parser, Debug)]
#[command(name = "aeroplate", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Only results and errors: no progress bar, no other line on stderr.
    ///
    /// Results (stdout, --output) are the same as without it.
    #[arg(short, long, global = true, conflicts_with = "verbose")]
    quiet: bool,
    /// Also say on stderr what was computed and how long it took.
    ///
    /// The case, the basis, the convergence levels, a study's points and
    /// threads, each part of reproduce, and the time taken. Results (stdout,
    /// --output) are the same as without it.
    #[arg(short, long, global = true)]
    verbose: bool,
    /// When to color the help and argument errors (auto: on a terminal, unless NO_COLOR is set).
    ///
    /// auto colors a terminal unless NO_COLOR is set to a non-empty value;
    /// always and never override NO_COLOR. Results are never colored.
    #[arg(long, global = true, value_name = "WHEN", value_enum, default_value_t = clap::ColorChoice::Auto)]
    color: clap::ColorChoice,
    /// Largest estimated memory of one request, all threads together, e.g.
    /// 8GiB, 512MiB, 2e9 (suffixes B, KB, MB, GB, TB, KiB, MiB, GiB, TiB)
    /// [default: 4GiB]. A case estimated above it is refused before any work.
    #[arg(long, global = true, value_name = "BYTES")]
    max_memory: Option<String>,
    /// Largest estimated work of one request (each study point), in
    /// operations, e.g. 5e12 [default: 1e12, about a minute]. A case
    /// estimated above it is refused before any work.
    #[arg(long, global = true, value_name = "OPERATIONS")]
    max_work: Option<String>,
}

/// `--threads` as given, or the value of `RAYON_NUM_THREADS` read in its
/// place (checked by [`threads_of`], which knows which of the two it is).
#[derive(Clone, Debug)]
struct Threads {
    text: String,
    from_env: bool,
}

fn threads_text(s: &str) -> Result<Threads, std::convert::Infallible> {
    Ok(Threads { text: s.to_string(), from_env: false })
}

/// Options every analysis takes.
#[derive(clap::Args, Debug)]
struct CaseArgs {
    /// Case file (TOML). Without it, the built-in case: the paper's
    /// Section 4.3 plate (X-GPL, g = 0.6 %, centred PZT-4 patch, sea-level air).
    config: Option<PathBuf>,
    /// Run one of the paper's cases instead of a file (see `aeroplate preset list`).
    #[arg(long, value_name = "NAME")]
    preset: Option<String>,
    /// Override one key, e.g. --set gpl.pattern=O (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
    /// Write the output to FILE (atomically) instead of stdout.
    #[arg(long, value_name = "FILE")]
    output: Option<PathBuf>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Natural frequencies of the structure (plate + patch, no flow).
    Frequencies(CaseArgs),
    /// Critical flutter Mach number, flutter frequency and coalescing modes,
    /// with a convergence report over coarser bases (extrapolated value,
    /// fitted order, estimated error).
    Flutter {
        #[command(flatten)]
        case: CaseArgs,
        /// Skip the convergence report (one search on the basis as given).
        #[arg(long)]
        no_convergence: bool,
        /// Also give dMa_c/dp for every design parameter of the control
        /// (gains, patch edges, sensor position) at the critical point
        /// (JSON key `sensitivities`).
        #[arg(long)]
        sensitivities: bool,
    },
    /// Linear buckling under the in-plane [load]: the load factor s at which
    /// the plate buckles, its mode and the critical resultants.
    Buckling {
        #[command(flatten)]
        case: CaseArgs,
        /// Shorthand for --format json.
        #[arg(long)]
        json: bool,
    },
    /// Complex eigenvalues over a Mach range, tracked branch by branch.
    Sweep {
        #[command(flatten)]
        case: CaseArgs,
        /// Mach numbers START:STOP:STEP [default: the preset's range, else analysis.mach_min:analysis.mach_max:0.01].
        #[arg(long, value_name = "START:STOP:STEP")]
        mach: Option<String>,
        /// Branches shown in the table and the plot (lowest first).
        #[arg(long, default_value_t = 4)]
        branches: usize,
        /// Draw Re(lambda) and Im(lambda)/2pi against Mach into FILE.svg or FILE.png.
        #[arg(long, value_name = "FILE")]
        plot: Option<PathBuf>,
    },
    /// A parameter study over config keys (the product of the --vary lists),
    /// rows written as the points finish.
    Study {
        #[command(flatten)]
        case: CaseArgs,
        /// KEY=START:STOP:STEP or KEY=v1,v2,... (repeatable; the first varies slowest)
        /// [default: the axes of a study preset given by --preset, e.g. fig4, thermal].
        #[arg(long, value_name = "KEY=VALUES")]
        vary: Vec<String>,
        /// What each point computes [default: critical-mach, or what a study preset computes].
        #[arg(long, value_name = "WHAT", value_parser = compute_parser())]
        compute: Option<Compute>,
        /// Worker threads, 1 to 1024 [default: one per core; without --threads,
        /// RAYON_NUM_THREADS when set, where 0 means one per core].
        #[arg(long, env = "RAYON_NUM_THREADS", hide_env_values = true, value_parser = threads_text)]
        threads: Option<Threads>,
        /// Plot the first varied key against Ma_c (f1 with --compute frequencies,
        /// the limit-cycle amplitude with --compute lco) into FILE.svg or FILE.png.
        #[arg(long, value_name = "FILE")]
        plot: Option<PathBuf>,
        /// Skip each point's convergence report (one search per point on the
        /// basis as given, about 3 times faster).
        #[arg(long)]
        no_convergence: bool,
        /// 0 builds every point from scratch instead of reusing one assembly
        /// across the points: for timing what reuse saves, the rows are the
        /// same to the bit. Any other value reuses [default: reuse].
        #[arg(long, value_name = "0|1", env = "AEROPLATE_STUDY_REUSE", hide_env_values = true)]
        reuse: Option<String>,
    },
    /// Aeroelastic time response at a fixed Mach number (exact propagator):
    /// w at probe points and the control voltage; with --nonlinear, the
    /// large-deflection (von Karman) model's response.
    Response(response::ResponseArgs),
    /// Limit-cycle oscillations of the large-deflection (von Karman) model
    /// against Mach: the Hopf point, each cycle's amplitude, frequency,
    /// Floquet stability and patch voltages.
    Lco(lco::LcoArgs),
    /// Static post-buckling of the large-deflection (von Karman) model in
    /// vacuo against one in-plane load: the buckling value, the centre
    /// deflection of the flat and buckled equilibria and their stability.
    Postbuckling(postbuckling::PostbucklingArgs),
    /// Control design: the gains and patch placement (the `[design]` free
    /// parameters, or --free KEY=LOWER:UPPER) that maximise Ma_c, the
    /// closed loop without flow kept stable; the optimum checked converged.
    Design(design::DesignArgs),
    /// The design study of the paper's plate: the best patch position for
    /// Kd alone and for Kv alone (strain sensor) within the paper design's
    /// peak voltage, Ma_c over the patch position; a table, the JSON report
    /// and a figure written into a folder.
    DesignStudy {
        /// Folder for design_study.md, design_study.json, design_study.svg (created if absent).
        #[arg(long, value_name = "DIR")]
        output_dir: PathBuf,
        /// The 8 x 4 sine basis (seconds; the default basis takes minutes).
        #[arg(long)]
        quick: bool,
    },
    /// The thermal-flutter chart of the large-deflection (von Karman) model:
    /// over one in-plane load and Mach numbers, each point's settled motion
    /// (flat, buckled, periodic or chaotic) from a run in time.
    Chart(chart::ChartArgs),
    /// The paper's cases built in: list them, or print one as TOML.
    Preset {
        #[command(subcommand)]
        action: PresetAction,
    },
    /// Run every table and figure case of the paper; write each one's CSV,
    /// plot and a report.md beside the paper's numbers.
    Reproduce {
        /// Folder for the files (created if absent).
        #[arg(long, value_name = "DIR")]
        output_dir: PathBuf,
        /// Worker threads for the studies, 1 to 1024 [default: one per core;
        /// without --threads, RAYON_NUM_THREADS when set, where 0 means one per core].
        #[arg(long, env = "RAYON_NUM_THREADS", hide_env_values = true, value_parser = threads_text)]
        threads: Option<Threads>,
        /// Small bases and a coarse Mach step (a smoke test; not converged).
        #[arg(long)]
        quick: bool,
        /// Override one key in every case, e.g. --set flow.air_density=0.4 (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// A shell completion script on stdout, e.g.
    /// `aeroplate completions bash > ~/.local/share/bash-completion/completions/aeroplate`.
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
    /// The manual page aeroplate(1) as roff on stdout (`aeroplate man | man -l -`),
    /// or one page per command written into a folder.
    Man {
        /// Write aeroplate.1, aeroplate-flutter.1, ... (every command, nested
        /// ones as aeroplate-preset-list.1) into DIR (created if absent) instead.
        #[arg(long, value_name = "DIR")]
        output_dir: Option<PathBuf>,
    },
}

#[derive(Subcommand, Debug)]
enum PresetAction {
    /// Names and titles of the presets.
    List,
    /// One preset as a TOML file you can save and edit.
    Show {
        /// The preset's name, e.g. fig4.
        name: String,
        /// Override one key before printing, e.g. --set modes.x=20 (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
}

/// How results are written.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Aligned text for people.
    Table,
    /// JSON for programs (JSON Lines for `study`).
    Json,
    /// Comma-separated values with a header row.
    Csv,
}

/// `--compute`: the core's names of [`Compute`] (its `FromStr`), shown as
/// `critical-mach`, `frequencies`, `both` and `lco`, each with what it computes;
/// the core's other spellings (`critical_mach`, `flutter`) are accepted too.
fn compute_parser() -> impl clap::builder::TypedValueParser<Value = Compute> {
    use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
    let help = |c: Compute| match c {
        Compute::CriticalMach => "The critical flutter Mach number",
        Compute::Frequencies => "The lowest natural frequencies",
        Compute::Both => "The critical flutter Mach number and the natural frequencies",
        Compute::Lco => {
            "The limit cycle of the von Karman model at nonlinear.mach (default 1.1 x each point's onset): \
             its amplitude, stability and peak voltages"
        }
    };
    let values = Compute::ALL.map(|c| {
        // The kebab-case spelling where the core reads one (the CLI's convention).
        let kebab = c.as_str().replace('_', "-");
        let shown = c.aliases().iter().copied().find(|a| *a == kebab).unwrap_or(c.as_str());
        let names = std::iter::once(c.as_str()).chain(c.aliases().iter().copied());
        PossibleValue::new(shown).help(help(c)).aliases(names.filter(|a| *a != shown).collect::<Vec<_>>())
    });
    PossibleValuesParser::new(values).try_map(|s| s.parse::<Compute>())
}

/// Exit status 2: bad input; 1: a failed analysis.
fn fail(e: &load::CliError) -> ExitCode {
    ui::error(e);
    ExitCode::from(if e.is_input() { 2 } else { 1 })
}

impl CaseArgs {
    /// The case and basis in words, for `--verbose`.
    fn describe(&self, model: &aeroplate::Model) -> String {
        let case = match (&self.config, &self.preset) {
            (Some(p), _) => p.display().to_string(),
            (None, Some(name)) => format!("preset {name}"),
            (None, None) => "the built-in case".into(),
        };
        let sets =
            if self.set.is_empty() { String::new() } else { format!(" with --set {}", self.set.join(" --set ")) };
        format!("case: {case}{sets}; basis: {}", report::basis(model))
    }
}

fn mach_list(spec: Option<&str>, model: &aeroplate::Model) -> Result<Vec<f64>, load::CliError> {
    let s = model.search();
    let spec = spec.map(str::to_string).unwrap_or_else(|| format!("{}:{}:0.01", s.mach_min, s.mach_max));
    Ok(aeroplate::studies::study::parse_range("--mach", &spec)?)
}

/// The files a command will write, checked (regular file or absent)
/// before any work.
fn check_outputs(command: &Command) -> Result<(), load::CliError> {
    let (output, plot) = match command {
        Command::Frequencies(c) | Command::Flutter { case: c, .. } | Command::Buckling { case: c, .. } => {
            (c.output.as_deref(), None)
        }
        Command::Sweep { case, plot, .. } | Command::Study { case, plot, .. } => {
            (case.output.as_deref(), plot.as_deref())
        }
        Command::Response(args) => args.outputs(),
        Command::Lco(args) => args.outputs(),
        Command::Postbuckling(args) => args.outputs(),
        Command::Design(args) => args.outputs(),
        Command::DesignStudy { .. } => (None, None),
        Command::Chart(args) => args.outputs(),
        Command::Preset { .. } | Command::Reproduce { .. } | Command::Completions { .. } | Command::Man { .. } => {
            (None, None)
        }
    };
    if let Some(p) = output {
        output::check_target(p, "--output")?;
    }
    if let Some(p) = plot {
        plot::check_path(p)?;
    }
    Ok(())
}

/// The worker threads of a study: `--threads`, else `RAYON_NUM_THREADS`
/// when set, either one refused above [`aeroplate::studies::study::MAX_THREADS`]
/// (`--threads 0` by the core, `RAYON_NUM_THREADS=0` meaning one per core).
fn threads_of(threads: Option<&Threads>) -> Result<Option<usize>, load::CliError> {
    let Some(Threads { text, from_env }) = threads else { return Ok(None) };
    let max = aeroplate::studies::study::MAX_THREADS;
    if !from_env {
        return match text.trim().parse::<usize>() {
            Ok(n) => Ok(Some(n)),
            Err(_) => Err(load::CliError::from(aeroplate::Error::invalid(
                "--threads",
                text,
                format!("must be a whole number from 1 to {max}"),
            ))),
        };
    }
    match text.trim().parse::<usize>() {
        Ok(0) => Ok(None),
        Ok(n) if n <= max => Ok(Some(n)),
        _ => Err(load::CliError::from(aeroplate::Error::invalid(
            "RAYON_NUM_THREADS",
            text,
            format!("must be a whole number from 0 (one thread per core) to {max}, the limit of --threads"),
        ))),
    }
}

/// The limits of `--max-memory` and `--max-work` (the core's defaults for those not given).
fn limits_of(cli: &Cli) -> Result<aeroplate::model::limits::Limits, load::CliError> {
    use aeroplate::model::limits::{parse_bytes, parse_work, Limits};
    let d = Limits::default();
    let memory = cli.max_memory.as_deref().map(|t| parse_bytes("--max-memory", t)).transpose()?;
    let work = cli.max_work.as_deref().map(|t| parse_work("--max-work", t)).transpose()?;
    Ok(Limits::new(memory.unwrap_or(d.max_memory), work.unwrap_or(d.max_work), ("--max-memory", "--max-work"))?)
}

fn run(cli: &Cli) -> Result<(), load::CliError> {
    load::set_limits(limits_of(cli)?);
    check_outputs(&cli.command)?;
    match &cli.command {
        Command::Frequencies(c) => {
            let model = load::model(c.config.as_deref(), c.preset.as_deref(), &c.set)?;
            let (sys, conv) = aeroplate::studies::frequency_convergence::frequencies_to_target(&model)?;
            ui::verbose(|| c.describe(sys.model()));
            output::write_all(c.output.as_deref(), &report::frequencies(&sys, &conv, c.format))
        }
        Command::Flutter { case: c, no_convergence, sensitivities } => {
            let model = load::model(c.config.as_deref(), c.preset.as_deref(), &c.set)?;
            ui::verbose(|| c.describe(&model));
            model.check_cost(&Request::Flutter { convergence: !no_convergence })?;
            if *no_convergence {
                let mut r = model.system()?.critical_mach()?;
                if *sensitivities {
                    r = r.with_sensitivities(&model)?;
                }
                return output::write_all(c.output.as_deref(), &report::flutter(&model, &r, None, c.format));
            }
            // The report's levels include the requested basis: no separate assembly of it.
            let (r, conv) = if *sensitivities {
                aeroplate::studies::convergence::critical_mach_to_target_with_sensitivities(&model)?
            } else {
                aeroplate::studies::convergence::critical_mach_to_target(&model)?
            };
            ui::verbose(|| {
                let levels: Vec<String> = conv.sequence.iter().map(|((x, y), _)| format!("{x} x {y}")).collect();
                let (x, y) = r.modes;
                format!(
                    "convergence report over the bases {}; the result's: {x} x {y}, {} eigen-solves",
                    levels.join(", "),
                    r.eigen_solves
                )
            });
            output::write_all(c.output.as_deref(), &report::flutter(&model, &r, Some(&conv), c.format))
        }
        Command::Buckling { case: c, json } => {
            let model = load::model(c.config.as_deref(), c.preset.as_deref(), &c.set)?;
            ui::verbose(|| c.describe(&model));
            let b = model.buckling()?;
            let format = if *json { Format::Json } else { c.format };
            output::write_all(c.output.as_deref(), &report::buckling(&model, &b, format))
        }
        Command::Sweep { case, mach, branches, plot } => {
            if let Some(p) = plot {
                plot::check_path(p)?;
            }
            let model = load::model(case.config.as_deref(), case.preset.as_deref(), &case.set)?;
            let preset_range =
                case.preset.as_deref().map(aeroplate::input::presets::preset).transpose()?.and_then(|p| {
                    match p.figure {
                        aeroplate::input::presets::Figure::Sweep { mach, .. } => {
                            Some(format!("{}:{}:{}", mach.0, mach.1, mach.2))
                        }
                        _ => None,
                    }
                });
            let machs = mach_list(mach.as_deref().or(preset_range.as_deref()), &model)?;
            for &m in &machs {
                aeroplate::model::piston::check_mach("--mach", m)?;
            }
            // The Mach list and the cost are checked before the structural solve.
            ui::verbose(|| format!("{}; {} Mach numbers", case.describe(&model), machs.len()));
            model.check_cost(&Request::Sweep { points: machs.len() })?;
            let sys = model.system()?;
            let d = sweep::compute(&sys, &machs)?;
            if let Some(p) = plot {
                let title = case.preset.as_deref().unwrap_or("eigenvalues");
                plot::render(p, &sweep::panels(title, &[(String::new(), &d)], *branches))?;
            }
            output::write_all(case.output.as_deref(), &sweep::render(&d, case.format, *branches))
        }
        Command::Study { case, vary, compute, threads, plot, no_convergence, reuse } => {
            if let Some(p) = plot {
                plot::check_path(p)?;
            }
            let base = load::config(case.config.as_deref(), case.preset.as_deref(), &case.set)?;
            // Without --vary, a study preset's own axes (and what it computes).
            let preset = case.preset.as_deref().map(aeroplate::input::presets::preset).transpose()?;
            let own = preset.as_ref().map(aeroplate::studies::preset_study::preset_axes).transpose()?.flatten();
            let (axes, preset_compute) = match (vary.is_empty(), own) {
                (true, Some(own)) => own,
                (true, None) => {
                    return Err(load::CliError::from(aeroplate::Error::invalid(
                        "--vary",
                        "(none)",
                        "give at least one --vary KEY=VALUES, or --preset a study preset (fig3, fig4, yawed, \
                         thermal: see `aeroplate preset list`)",
                    )))
                }
                (false, _) => {
                    (vary.iter().map(|v| Axis::parse(v)).collect::<aeroplate::Result<Vec<_>>>()?, Compute::CriticalMach)
                }
            };
            let compute = compute.unwrap_or(preset_compute);
            // --reuse 0 (AEROPLATE_STUDY_REUSE=0, for measurements) builds
            // every point from scratch; the rows are the same to the bit.
            let reuse = reuse.as_deref() != Some("0");
            let model = load::limited(base.validate()?);
            ui::verbose(|| case.describe(&model));
            let study = Study::new(&model, axes, compute, threads_of(threads.as_ref())?)?
                .with_convergence(!no_convergence)
                .with_reuse(reuse);
            // Each running point holds its own working set: the threads fit the memory limit.
            if let (_, Some(note)) = study.thread_plan()? {
                ui::note(&note);
            }
            ui::verbose(|| {
                let axes: Vec<String> = study.axes.iter().map(|a| format!("{} ({})", a.key, a.values.len())).collect();
                let threads = study.threads.map_or("one per core".to_string(), |n| n.to_string());
                let what = match (study.compute.flutter(), study.compute.frequencies(), study.convergence) {
                    _ if study.compute == Compute::Lco => "the limit cycle at nonlinear.mach (default 1.1 x its onset)",
                    (true, false, true) => "Ma_c with a convergence report",
                    (true, false, false) => "Ma_c",
                    (true, true, true) => "Ma_c with a convergence report, and the natural frequencies",
                    (true, true, false) => "Ma_c and the natural frequencies",
                    _ => "the natural frequencies",
                };
                format!(
                    "study: {} points over {}; each computes {what}; assembly reuse {}; threads: {threads}",
                    study.len(),
                    axes.join(" x "),
                    if reuse { "on" } else { "off" },
                )
            });
            let out = output::Stream::open(case.output.as_deref())?;
            let points = study::run(&study, case.format, out)?;
            if let Some(p) = plot {
                let title = case.preset.as_deref().unwrap_or("parameter study");
                plot::render(p, &[study::panel(&study, &points, title)])?;
            }
            study::failures(&points)
        }
        Command::Preset { action } => match action {
            PresetAction::List => {
                let mut s = String::new();
                for p in aeroplate::input::presets::all() {
                    s.push_str(&format!("{:<10} {}\n", p.name, p.title));
                }
                output::write_all(None, &s)
            }
            PresetAction::Show { name, set } => {
                let mut p = aeroplate::input::presets::preset(name)?;
                p.config = load::apply(p.config, set)?;
                output::write_all(None, &p.to_toml()?)
            }
        },
        Command::Response(args) => response::run(args),
        Command::Lco(args) => lco::run(args),
        Command::Postbuckling(args) => postbuckling::run(args),
        Command::Design(args) => design::run(args),
        Command::DesignStudy { output_dir, quick } => design::run_study(Path::new(output_dir), *quick),
        Command::Chart(args) => chart::run(args),
        Command::Reproduce { output_dir, threads, quick, set } => {
            let mut plan = if *quick { reproduce::Plan::quick() } else { reproduce::Plan::full() };
            plan.sets = set.clone();
            plan.limits = limits_of(cli)?;
            reproduce::run(Path::new(output_dir), threads_of(threads.as_ref())?, &plan)
        }
        Command::Completions { shell } => output::write_all(None, &manual::completions(command(), *shell)),
        Command::Man { output_dir } => manual::run(command(), output_dir.as_deref()),
    }
}

/// The argument parser: the derived one, with the exit statuses after
/// every command's help and the environment after the top level's.
fn command() -> clap::Command {
    manual::with_after_help(Cli::command())
}

/// Parse the arguments as clap would (help, version and usage errors exit
/// here, status 0 or 2), in the color `--color` asks for, and mark a
/// `--threads` that clap took from `RAYON_NUM_THREADS`.
fn parse() -> Cli {
    let args: Vec<std::ffi::OsString> = std::env::args_os().collect();
    let matches = command().color(ui::color_choice(&args)).get_matches_from(&args);
    let mut cli = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit());
    let from_env = matches!(matches.subcommand(), Some(("study" | "reproduce", m))
        if m.value_source("threads") == Some(clap::parser::ValueSource::EnvVariable));
    if let Command::Study { threads: Some(t), .. } | Command::Reproduce { threads: Some(t), .. } = &mut cli.command {
        t.from_env = from_env;
    }
    cli
}

fn main() -> ExitCode {
    faer::set_global_parallelism(faer::Par::Seq);
    let cli = parse();
    ui::init(cli.quiet, cli.verbose);
    let start = Instant::now();
    match run(&cli) {
        Ok(()) => {
            ui::verbose(|| format!("done in {}", ui::seconds(start)));
            ExitCode::SUCCESS
        }
        // The reader closed the pipe (`aeroplate study ... | head`): what it
        // wanted has been written; stop quietly, as Unix tools do.
        Err(e) if e.is_closed_stdout() => ExitCode::SUCCESS,
        Err(e) => fail(&e.with_origin(origin_of(&cli.command))),
    }
}

/// Where the case of `command` came from ([`load::origin`]), the context
/// every error of its run carries.
fn origin_of(command: &Command) -> Option<String> {
    let (case, vary): (&CaseArgs, &[String]) = match command {
        Command::Frequencies(c) | Command::Flutter { case: c, .. } | Command::Buckling { case: c, .. } => (c, &[]),
        Command::Sweep { case, .. } => (case, &[]),
        Command::Study { case, vary, .. } => (case, vary),
        Command::Response(args) => (&args.case, &[]),
        Command::Lco(args) => (&args.case, &[]),
        Command::Postbuckling(args) => (&args.case, args.vary()),
        Command::Design(args) => (&args.case, &[]),
        Command::DesignStudy { .. } => return None,
        Command::Chart(args) => (&args.case, args.vary()),
        Command::Reproduce { set, .. } if !set.is_empty() => {
            return Some(format!(
                "reproduce ({})",
                set.iter().map(|s| format!("--set {s}")).collect::<Vec<_>>().join(", ")
            ))
        }
        Command::Reproduce { .. } | Command::Preset { .. } | Command::Completions { .. } | Command::Man { .. } => {
            return None
        }
    };
    load::origin(case.config.as_deref(), case.preset.as_deref(), &case.set, vary)
}
