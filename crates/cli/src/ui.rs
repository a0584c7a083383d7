//! Everything the CLI writes on stderr: the one message of a failure,
//! progress bars and the lines of `--verbose`, at the level `--quiet` /
//! `--verbose` chose; and the color choice (`--color`, `NO_COLOR`) of the
//! argument parser's help and usage errors, the only colored text the CLI
//! writes. Results go to stdout (or `--output`) and are never affected.
//!
//! Levels:
//! - quiet (`-q`): errors only; no progress bar, no other line.
//! - normal: a progress bar while a study runs, when stderr is a terminal
//!   (a redirected stderr gets no bar text, not even hidden redraws).
//! - verbose (`-v`): the progress bar as normal, and lines
//!   `aeroplate: ...` saying what was computed (the case, the basis, the
//!   convergence levels, a study's points and threads, each part of
//!   `reproduce`) and how long it took, whether or not stderr is a terminal.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::ffi::OsString;
use std::io::{IsTerminal, Write};
use std::sync::OnceLock;
use std::time::Instant;

/// How much the CLI says on stderr besides errors.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    /// Errors only.
    Quiet,
    /// Errors and progress bars (on a terminal).
    Normal,
    /// Errors, progress bars and what was computed, with timings.
    Verbose,
}

static LEVEL: OnceLock<Level> = OnceLock::new();

/// Set the level once, from `--quiet` and `--verbose` (clap refuses both).
pub fn init(quiet: bool, verbose: bool) {
    let level = if quiet {
        Level::Quiet
    } else if verbose {
        Level::Verbose
    } else {
        Level::Normal
    };
    let _ = LEVEL.set(level);
}

/// The level set by [`init`] (normal before it).
pub fn level() -> Level {
    LEVEL.get().copied().unwrap_or(Level::Normal)
}

/// Write one line on stderr; a stderr that cannot be written to (closed,
/// a closed pipe) is ignored rather than turned into a panic.
fn line(text: &str) {
    let mut err = std::io::stderr().lock();
    let _ = writeln!(err, "aeroplate: {text}");
}

/// The message of a failure, at every level.
pub fn error(message: &dyn std::fmt::Display) {
    line(&message.to_string());
}

/// An informational line (what the run changed to fit its limits),
/// shown unless `--quiet`.
pub fn note(text: &str) {
    if level() != Level::Quiet {
        line(text);
    }
}

/// A line of `--verbose` (built only when it is shown).
pub fn verbose(text: impl FnOnce() -> String) {
    if level() == Level::Verbose {
        line(&text());
    }
}

/// The seconds since `start`, as `--verbose` gives them.
pub fn seconds(start: Instant) -> String {
    format!("{:.2} s", start.elapsed().as_secs_f64())
}

/// A progress bar of `len` steps drawn on stderr with `template`
/// (indicatif's), or a hidden one, which draws nothing, under `--quiet` or
/// when stderr is not a terminal.
pub fn progress(len: u64, template: &str) -> ProgressBar {
    if level() == Level::Quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template(template) {
        bar.set_style(style);
    }
    bar
}

/// The `--color` of the raw arguments (`--color WHEN` or `--color=WHEN`,
/// before a `--`), read ahead of the parse so that the parser's own help
/// and errors follow it; `auto` when absent or not a choice (the parse then
/// reports it). `auto` colors a terminal unless `NO_COLOR` is set to a
/// non-empty value (<https://no-color.org>); `always` and `never` override
/// `NO_COLOR`, as a per-run flag should.
pub fn color_choice(args: &[OsString]) -> clap::ColorChoice {
    use clap::ValueEnum;
    let mut value = None;
    let mut it = args.iter().skip(1).map(|a| a.to_str().unwrap_or(""));
    while let Some(a) = it.next() {
        if a == "--" {
            break;
        } else if a == "--color" {
            value = it.next();
        } else if let Some(v) = a.strip_prefix("--color=") {
            value = Some(v);
        }
    }
    value.and_then(|v| clap::ColorChoice::from_str(v, false).ok()).unwrap_or(clap::ColorChoice::Auto)
}
