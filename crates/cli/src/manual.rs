//! `aeroplate completions SHELL` and `aeroplate man`: the shell completion
//! scripts (clap_complete) and the manual pages (clap_mangen, roff, section
//! 1), both generated from the argument parser itself so that they name
//! every command and option the binary accepts.
//!
//! `aeroplate man` prints the top-level page, aeroplate(1), which lists the
//! commands; `aeroplate man --output-dir DIR` writes one page per command
//! instead: `aeroplate.1`, `aeroplate-flutter.1`, ..., and the nested
//! `aeroplate-preset-list.1`, each written atomically, and prints
//! `wrote PATH` for each, as `reproduce` does. Each page ends with the
//! EXIT STATUS section, and aeroplate(1) with ENVIRONMENT, the lists that
//! `--help` shows after the options ([`with_after_help`]).

use crate::load::CliError;
use crate::output;
use clap_mangen::roff::{roman, Roff};
use std::path::Path;

/// The exit statuses and what each means (the contract of `main`).
pub const EXIT_STATUS: [(&str, &str); 3] = [
    ("0", "success (also when the reader of stdout closes the pipe)"),
    ("1", "a failed analysis, or a failed read or write"),
    ("2", "bad input: arguments, case file, values, an output path that is not a regular file"),
];

/// After the exit statuses.
const EXIT_NOTE: &str = "A failure prints one message on stderr.";

/// The environment variables the CLI reads and what each does.
pub const ENVIRONMENT: [(&str, &str); 3] = [
    ("NO_COLOR", "any non-empty value: no color in the help and argument errors (--color overrides it)"),
    ("RAYON_NUM_THREADS", "the threads of study and reproduce without --threads (0: one per core)"),
    ("AEROPLATE_STUDY_REUSE", "0: a study builds every point from scratch (for timing; the rows are the same)"),
];

/// `cmd` with the exit statuses after the help of it and of every
/// subcommand, and the environment after its own, headed in the style of
/// clap's own headings.
pub fn with_after_help(cmd: clap::Command) -> clap::Command {
    fn list(cmd: &clap::Command, title: &str, rows: &[(&str, &str)], note: Option<&str>) -> String {
        let (h, l) = (cmd.get_styles().get_header(), cmd.get_styles().get_literal());
        let width = rows.iter().map(|r| r.0.len()).max().unwrap_or(0);
        let mut s = format!("{h}{title}:{h:#}\n");
        for (name, what) in rows {
            s.push_str(&format!("  {l}{name:<width$}{l:#}  {what}\n"));
        }
        if let Some(n) = note {
            s.push_str(n);
        }
        s.trim_end().to_string()
    }
    fn exit(cmd: clap::Command) -> clap::Command {
        let text = list(&cmd, "Exit status", &EXIT_STATUS, Some(EXIT_NOTE));
        cmd.after_help(text).mut_subcommands(exit)
    }
    let cmd = exit(cmd);
    let text = format!(
        "{}\n\n{}",
        list(&cmd, "Exit status", &EXIT_STATUS, Some(EXIT_NOTE)),
        list(&cmd, "Environment", &ENVIRONMENT, None)
    );
    cmd.after_help(text)
}

/// The roff of a section listing `rows` (tagged paragraphs), with `note`
/// after them.
fn section(roff: &mut Roff, title: &str, rows: &[(&str, &str)], note: Option<&str>) {
    roff.control("SH", [title]);
    for (name, what) in rows {
        roff.control("TP", []).text([roman(*name)]).text([roman(*what)]);
    }
    if let Some(n) = note {
        roff.control("PP", []).text([roman(n)]);
    }
}

/// The completion script of `shell` for `cmd`.
pub fn completions(mut cmd: clap::Command, shell: clap_complete::Shell) -> String {
    let mut buf = Vec::new();
    clap_complete::generate(shell, &mut cmd, "aeroplate", &mut buf);
    String::from_utf8_lossy(&buf).into_owned()
}

/// Every manual page of `cmd` as (file name, roff text): the command's
/// own first, then its subcommands' (depth first), the help subcommand
/// left out.
pub fn pages(cmd: clap::Command) -> Result<Vec<(String, String)>, CliError> {
    fn collect(cmd: clap::Command, top: bool, out: &mut Vec<(String, String)>) -> std::io::Result<()> {
        // The lists after the help become sections of their own.
        let man = clap_mangen::Man::new(cmd.clone().after_help(None::<&str>));
        let mut page = Vec::new();
        man.render(&mut page)?;
        let mut page = String::from_utf8_lossy(&page).into_owned();
        let mut extra = Roff::new();
        section(&mut extra, "EXIT STATUS", &EXIT_STATUS, Some(EXIT_NOTE));
        if top {
            section(&mut extra, "ENVIRONMENT", &ENVIRONMENT, None);
        }
        // Rendered alone, the sections repeat the page's preamble: cut it.
        let preamble = Roff::new().render();
        let extra = extra.render();
        let extra = extra.strip_prefix(&preamble).unwrap_or(&extra);
        match page.find("\n.SH VERSION") {
            Some(at) => page.insert_str(at + 1, extra),
            None => page.push_str(extra),
        }
        out.push((man.get_filename(), page));
        for sub in cmd.get_subcommands().filter(|s| !s.is_hide_set()) {
            collect(sub.clone(), false, out)?;
        }
        Ok(())
    }
    let mut cmd = cmd.disable_help_subcommand(true);
    cmd.build();
    let mut out = Vec::new();
    collect(cmd, true, &mut out).map_err(|e| CliError::io(Path::new("-"), e))?;
    Ok(out)
}

/// `aeroplate man [--output-dir DIR]`.
pub fn run(cmd: clap::Command, dir: Option<&Path>) -> Result<(), CliError> {
    let pages = pages(cmd)?;
    let Some(dir) = dir else {
        return output::write_all(None, pages.first().map_or("", |p| p.1.as_str()));
    };
    std::fs::create_dir_all(dir).map_err(|e| {
        CliError::from(aeroplate::Error::invalid("--output-dir", dir.display(), format!("cannot create: {e}")))
    })?;
    // Every target is checked (a regular file or absent) before any is written.
    for (name, _) in &pages {
        output::check_target(&dir.join(name), "--output-dir")?;
    }
    let mut wrote = String::new();
    for (name, text) in &pages {
        let path = dir.join(name);
        output::write_file(&path, text.as_bytes(), "--output-dir")?;
        wrote.push_str(&format!("wrote {}\n", path.display()));
    }
    output::write_all(None, &wrote)
}
