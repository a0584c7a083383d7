//! The CLI's conventions: shell completions and manual pages generated
//! from the parser name every command; `--quiet` and `--verbose` change
//! stderr only; progress bars only on a terminal (checked on a real
//! pseudo-terminal as well as on a pipe); `NO_COLOR` and `--color`; the
//! exit statuses and the environment variables in `--help`, and the
//! environment variables read as they were before clap read them.
#![allow(clippy::unwrap_used)]

use assert_cmd::Command;
use std::collections::BTreeSet;

/// 6 x 2 sine modes, all 12 kept: each run well under a second.
const SMALL: [&str; 6] = ["--set", "modes.x=6", "--set", "modes.y=2", "--set", "modes.retained=12"];

/// The commands, nested ones as `preset list`.
const COMMANDS: [&str; 17] = [
    "frequencies",
    "flutter",
    "design",
    "design-study",
    "buckling",
    "sweep",
    "study",
    "response",
    "lco",
    "postbuckling",
    "chart",
    "preset",
    "preset list",
    "preset show",
    "reproduce",
    "completions",
    "man",
];

const SHELLS: [&str; 5] = ["bash", "zsh", "fish", "elvish", "powershell"];

fn aeroplate() -> Command {
    let mut c = Command::cargo_bin("aeroplate").expect("the aeroplate binary");
    // The runs see no color or thread settings of whoever runs the tests.
    for v in ["NO_COLOR", "CLICOLOR", "CLICOLOR_FORCE", "RAYON_NUM_THREADS", "AEROPLATE_STUDY_REUSE"] {
        c.env_remove(v);
    }
    c
}

/// (status, stdout, stderr) of a run.
fn run(cmd: &mut Command) -> (i32, String, String) {
    let o = cmd.output().unwrap();
    (o.status.code().unwrap(), String::from_utf8(o.stdout).unwrap(), String::from_utf8(o.stderr).unwrap())
}

fn ok(args: &[&str]) -> (String, String) {
    let (code, out, err) = run(aeroplate().args(args));
    assert_eq!(code, 0, "{args:?}: {err}");
    (out, err)
}

/// A three-point study on one thread (rows in index order).
fn study(extra: &[&str]) -> Vec<String> {
    let mut a: Vec<String> = ["study", "--vary", "control.kd=0,1e5,2e5", "--threads", "1", "--format", "csv"]
        .iter()
        .chain(&SMALL)
        .map(|s| s.to_string())
        .collect();
    a.extend(extra.iter().map(|s| s.to_string()));
    a
}

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

/// The command names `--help` lists (the top level's, then `preset`'s).
fn listed_commands() -> BTreeSet<String> {
    fn names(help: &str) -> Vec<String> {
        let list = help.split("Commands:\n").nth(1).unwrap().split("\n\n").next().unwrap();
        list.lines().filter_map(|l| l.split_whitespace().next()).filter(|n| *n != "help").map(String::from).collect()
    }
    let mut all: BTreeSet<String> = names(&ok(&["--help"]).0).into_iter().collect();
    all.extend(names(&ok(&["preset", "--help"]).0).into_iter().map(|n| format!("preset {n}")));
    all
}

#[test]
fn the_command_list_is_the_one_these_tests_check() {
    assert_eq!(listed_commands(), COMMANDS.iter().map(|s| s.to_string()).collect());
}

#[test]
fn completions_for_every_shell_name_every_command_and_option() {
    for shell in SHELLS {
        let (script, err) = ok(&["completions", shell]);
        assert!(err.is_empty(), "{shell}: {err}");
        assert!(script.len() > 1000, "{shell}: {} bytes", script.len());
        for c in COMMANDS {
            let last = c.rsplit(' ').next().unwrap();
            assert!(script.contains(last), "{shell} completions do not name {c}");
        }
        for opt in ["no-convergence", "vary", "output-dir", "quiet", "verbose", "color"] {
            assert!(script.contains(opt), "{shell} completions do not name --{opt}");
        }
    }
    // The bash script parses as bash.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("aeroplate.bash");
    std::fs::write(&file, ok(&["completions", "bash"]).0).unwrap();
    let check = std::process::Command::new("bash").arg("-n").arg(&file).output().unwrap();
    assert!(check.status.success(), "{}", String::from_utf8_lossy(&check.stderr));
    let (code, _, err) = run(aeroplate().args(["completions", "tcsh"]));
    assert_eq!(code, 2, "{err}");
}

/// The two lines the roff crate puts before every page (a portable
/// apostrophe), then the page; every control line is a request or macro
/// of man(7).
fn check_roff(page: &str, title: &str) {
    let mut lines = page.lines();
    assert_eq!(lines.next(), Some(r".ie \n(.g .ds Aq \(aq"));
    assert_eq!(lines.next(), Some(".el .ds Aq '"));
    let th = lines.next().unwrap();
    assert!(th.starts_with(&format!(".TH {title} 1 ")), "{th}");
    const MACROS: [&str; 12] = ["TH", "SH", "SS", "TP", "PP", "IP", "RS", "RE", "B", "I", "br", "sp"];
    for l in page.lines().skip(2).filter(|l| l.starts_with('.')) {
        let name = l[1..].split_whitespace().next().unwrap_or("");
        assert!(MACROS.contains(&name), "{title}: unknown request {l:?}");
    }
    for section in ["NAME", "SYNOPSIS", "DESCRIPTION", "OPTIONS", "\"EXIT STATUS\""] {
        assert!(page.contains(&format!("\n.SH {section}\n")), "{title}: no {section} section");
    }
}

#[test]
fn the_man_page_is_roff_naming_every_command_and_exit_status() {
    let (page, _) = ok(&["man"]);
    check_roff(&page, "aeroplate");
    for c in COMMANDS.iter().filter(|c| !c.contains(' ')) {
        // roff escapes every hyphen of a name.
        let name = c.replace('-', "\\-");
        assert!(page.contains(&format!("aeroplate\\-{name}(1)")), "aeroplate(1) does not name {c}");
    }
    assert!(page.contains(".SH ENVIRONMENT\n"));
    for v in ["NO_COLOR", "RAYON_NUM_THREADS", "AEROPLATE_STUDY_REUSE"] {
        assert!(page.contains(v), "aeroplate(1) does not name {v}");
    }
    let status = page.split(".SH \"EXIT STATUS\"\n").nth(1).unwrap();
    assert!(status.starts_with(".TP\n0\nsuccess"), "{status}");
    assert!(status.contains(".TP\n1\na failed analysis") && status.contains(".TP\n2\nbad input"), "{status}");
}

#[test]
fn man_output_dir_writes_one_page_per_command() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("man1");
    let (said, _) = ok(&["man", "--output-dir", out.to_str().unwrap()]);
    let names: BTreeSet<String> =
        std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    let pages: Vec<String> = std::iter::once("aeroplate".to_string())
        .chain(COMMANDS.iter().map(|c| format!("aeroplate-{}", c.replace(' ', "-"))))
        .collect();
    assert_eq!(names, pages.iter().map(|p| format!("{p}.1")).collect());
    assert_eq!(said.lines().count(), pages.len(), "{said}");
    for p in &pages {
        let path = out.join(format!("{p}.1"));
        assert!(said.contains(&format!("wrote {}", path.display())), "{said}");
        check_roff(&std::fs::read_to_string(&path).unwrap(), p);
    }
    // The top page is the one `aeroplate man` prints; each command's page has its own options.
    assert_eq!(std::fs::read_to_string(out.join("aeroplate.1")).unwrap(), ok(&["man"]).0);
    let page = std::fs::read_to_string(out.join("aeroplate-study.1")).unwrap();
    assert!(page.contains(r"\-\-vary") && page.contains("RAYON_NUM_THREADS"), "{page}");
    // A page's path taken by a folder: refused before anything is written (bad input).
    let other = dir.path().join("other");
    std::fs::create_dir_all(other.join("aeroplate-man.1")).unwrap();
    let (code, _, err) = run(aeroplate().args(["man", "--output-dir", other.to_str().unwrap()]));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("aeroplate-man.1"), "{err}");
    assert_eq!(std::fs::read_dir(&other).unwrap().count(), 1, "pages were written before the check");
}

#[test]
fn quiet_and_verbose_change_stderr_only() {
    let args = study(&[]);
    let (plain, plain_err) = ok(&strs(&args));
    assert_eq!(plain.lines().count(), 4, "{plain}");
    assert!(plain_err.is_empty(), "{plain_err}");
    let (quiet, quiet_err) = ok(&[&["-q"][..], &strs(&args)].concat());
    assert_eq!(quiet, plain);
    assert!(quiet_err.is_empty(), "{quiet_err}");
    let (verbose, said) = ok(&[&strs(&args)[..], &["--verbose"]].concat());
    assert_eq!(verbose, plain);
    let lines: Vec<&str> = said.lines().collect();
    assert!(lines.iter().all(|l| l.starts_with("aeroplate: ")), "{said}");
    assert!(lines[0].ends_with("basis: 6 x 2 sine modes"), "{said}");
    assert!(lines[1].starts_with("aeroplate: study: 3 points over control.kd (3);"), "{said}");
    assert!(lines[1].ends_with("threads: 1"), "{said}");
    assert!(lines.last().unwrap().starts_with("aeroplate: done in "), "{said}");

    // The flutter report: the same on stdout; -v names the levels the report computed.
    let flutter: Vec<&str> = [&["flutter", "--format", "csv"][..], &SMALL].concat();
    let (plain, _) = ok(&flutter);
    let (verbose, said) = ok(&[&flutter[..], &["-v"]].concat());
    assert_eq!(verbose, plain);
    let levels = said.lines().find(|l| l.contains("convergence report over the bases")).unwrap();
    assert!(levels.contains("the result's: 6 x 2,"), "{levels}");
    assert_eq!(ok(&[&flutter[..], &["-q"]].concat()), (plain, String::new()));
    let (_, said) = ok(&["frequencies", "-v", "--set", "modes.x=6", "--set", "modes.y=2", "--set", "modes.retained=8"]);
    assert!(said.contains("basis: 6 x 2 sine modes, reduced to the lowest 8 structural modes\n"), "{said}");

    // Errors are printed under --quiet too.
    let (code, _, err) = run(aeroplate().args(["-q", "frequencies", "--set", "plate.length=-1"]));
    assert_eq!(code, 2);
    assert!(err.starts_with("aeroplate: ") && err.contains("plate.length"), "{err}");
    let (code, _, err) = run(aeroplate().args(["-q", "-v", "preset", "list"]));
    assert_eq!(code, 2, "{err}");
}

#[test]
fn no_progress_bar_when_stderr_is_not_a_terminal() {
    // 11 points: a bar on a terminal redraws at least once per point.
    let args = study(&["--vary", "gpl.weight_fraction=0.001:0.011:0.001"]);
    let out = aeroplate().args(strs(&args)).output().unwrap();
    assert!(out.status.success());
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 34);
    assert!(out.stderr.is_empty(), "{:?}", String::from_utf8_lossy(&out.stderr));
}

/// Stdout and everything written on the terminal of a run whose stderr is
/// a pseudo-terminal (stdout a pipe).
#[cfg(unix)]
fn on_a_terminal(args: &[&str]) -> (String, String) {
    use rustix::pty::{grantpt, openpt, ptsname, unlockpt, OpenptFlags};
    use std::io::Read;
    let master = openpt(OpenptFlags::RDWR | OpenptFlags::NOCTTY).unwrap();
    grantpt(&master).unwrap();
    unlockpt(&master).unwrap();
    let name = ptsname(&master, Vec::new()).unwrap();
    let terminal = std::fs::OpenOptions::new().read(true).write(true).open(name.to_str().unwrap()).unwrap();
    let child = {
        let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_aeroplate"));
        c.args(args).env_remove("NO_COLOR").stdin(std::process::Stdio::null());
        c.stdout(std::process::Stdio::piped()).stderr(terminal);
        c.spawn().unwrap()
        // The parent's end of the terminal closes here: reading stops when the child's does.
    };
    let mut master = std::fs::File::from(master);
    let reader = std::thread::spawn(move || {
        let (mut all, mut buf) = (Vec::new(), [0u8; 4096]);
        // Linux ends a pseudo-terminal whose last user closed it with EIO, not EOF.
        while let Ok(n @ 1..) = master.read(&mut buf) {
            all.extend_from_slice(&buf[..n]);
        }
        all
    });
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    (String::from_utf8(out.stdout).unwrap(), String::from_utf8_lossy(&reader.join().unwrap()).into_owned())
}

#[cfg(unix)]
#[test]
fn a_progress_bar_on_a_terminal_unless_quiet() {
    let args = study(&["--vary", "gpl.weight_fraction=0.001:0.011:0.001"]);
    let (piped, _) = ok(&strs(&args));
    let (out, screen) = on_a_terminal(&strs(&args));
    assert_eq!(out, piped, "the bar changed the rows");
    // indicatif limits its redraws: at least one, with the count of all points.
    assert!(screen.contains("/33 points, "), "no bar on the terminal: {screen:?}");
    assert!(screen.ends_with("\r\x1b[2K"), "the bar was not cleared at the end: {screen:?}");
    let (out, screen) = on_a_terminal(&[&["--quiet"][..], &strs(&args)].concat());
    assert_eq!(out, piped);
    assert!(screen.is_empty(), "{screen:?}");
}

#[test]
fn exit_statuses_are_in_every_help() {
    let pages: Vec<Vec<&str>> =
        std::iter::once(vec![]).chain(COMMANDS.iter().map(|c| c.split(' ').collect())).collect();
    for page in pages {
        for flag in ["-h", "--help"] {
            let (help, _) = ok(&[&page[..], &[flag]].concat());
            let status = help.split("Exit status:\n").nth(1).unwrap_or_else(|| panic!("{page:?} {flag}: {help}"));
            let codes: Vec<&str> = status.lines().take(3).map(|l| l.split_whitespace().next().unwrap()).collect();
            assert_eq!(codes, ["0", "1", "2"], "{page:?}: {status}");
            assert!(status.contains("0  success") && status.contains("2  bad input"), "{status}");
        }
    }
    // The statuses the help gives are the ones the runs return.
    assert_eq!(run(aeroplate().args(["frequencies", "--set", "plate.length=-1"])).0, 2);
    assert_eq!(run(aeroplate().args(["frequencies", "/nonexistent/case.toml"])).0, 2);
    assert_eq!(run(aeroplate().args(["frequencies", "--bogus"])).0, 2);
}

#[test]
fn the_environment_is_in_the_help() {
    let (top, _) = ok(&["--help"]);
    let env = top.split("Environment:\n").nth(1).unwrap();
    for v in ["NO_COLOR", "RAYON_NUM_THREADS", "AEROPLATE_STUDY_REUSE"] {
        assert!(env.contains(v), "{env}");
    }
    let (help, _) = ok(&["study", "--help"]);
    assert!(help.contains("[env: RAYON_NUM_THREADS]") && help.contains("[env: AEROPLATE_STUDY_REUSE]"), "{help}");
    let (help, _) = ok(&["reproduce", "--help"]);
    assert!(help.contains("[env: RAYON_NUM_THREADS]"), "{help}");
    // The help is the same whatever the variables hold (no value shown).
    let with = run(aeroplate().args(["study", "--help"]).env("RAYON_NUM_THREADS", "7")).1;
    assert_eq!(with, ok(&["study", "--help"]).0);
}

/// The verbose line of a study with `env` set.
fn study_line(env: &[(&str, &str)], extra: &[&str]) -> (i32, String, String) {
    let args = study(&[&["-v"][..], extra].concat());
    let mut c = aeroplate();
    c.args(strs(&args));
    for (k, v) in env {
        c.env(k, v);
    }
    let (code, out, err) = run(&mut c);
    let line = err.lines().find(|l| l.starts_with("aeroplate: study:")).unwrap_or(&err).to_string();
    (code, out, line)
}

#[test]
fn rayon_num_threads_is_read_as_before() {
    let no_threads = |a: Vec<String>| a.into_iter().filter(|s| s != "--threads" && s != "1").collect::<Vec<_>>();
    let run_env = |v: &str| {
        let mut c = aeroplate();
        c.args(strs(&no_threads(study(&["-v"])))).env("RAYON_NUM_THREADS", v);
        run(&mut c)
    };
    let run_quiet = |v: &str| {
        let mut c = aeroplate();
        c.args(strs(&no_threads(study(&[])))).env("RAYON_NUM_THREADS", v);
        run(&mut c)
    };
    let (code, _, err) = run_env("2");
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("threads: 2\n"), "{err}");
    let (code, _, err) = run_env("0");
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("threads: one per core\n"), "{err}");
    for bad in ["abc", "-1", "1025", "2.5"] {
        let (code, _, err) = run_quiet(bad);
        assert_eq!(code, 2, "{bad}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains("RAYON_NUM_THREADS") && err.contains(bad) && err.contains("1024"), "{err}");
    }
    // --threads wins over the variable, a bad one included.
    let (code, _, line) = study_line(&[("RAYON_NUM_THREADS", "abc")], &[]);
    assert_eq!(code, 0, "{line}");
    assert!(line.ends_with("threads: 1"), "{line}");
    let (code, _, err) = run(aeroplate().args(["study", "--vary", "control.kd=0", "--threads", "x"]));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--threads") && err.contains("x"), "{err}");
}

#[test]
fn aeroplate_study_reuse_is_read_as_before() {
    let (_, reused, line) = study_line(&[], &[]);
    assert!(line.contains("assembly reuse on"), "{line}");
    let (code, fresh, line) = study_line(&[("AEROPLATE_STUDY_REUSE", "0")], &[]);
    assert_eq!(code, 0);
    assert!(line.contains("assembly reuse off"), "{line}");
    assert_eq!(fresh, reused, "reuse changed the rows");
    assert!(study_line(&[], &["--reuse", "0"]).2.contains("assembly reuse off"));
    assert!(study_line(&[("AEROPLATE_STUDY_REUSE", "1")], &[]).2.contains("assembly reuse on"));
    // Any value but 0 reuses, as before.
    assert!(study_line(&[("AEROPLATE_STUDY_REUSE", "yes")], &[]).2.contains("assembly reuse on"));
}

fn has_escapes(s: &str) -> bool {
    s.contains('\x1b')
}

#[test]
fn no_color_and_color_choose_the_help_colors() {
    let help = |env: &[(&str, &str)], extra: &[&str]| {
        let mut c = aeroplate();
        c.args([&["study", "--help"][..], extra].concat());
        for (k, v) in env {
            c.env(k, v);
        }
        run(&mut c).1
    };
    // The control: forced color does color the help (so the checks below can fail).
    assert!(has_escapes(&help(&[("CLICOLOR_FORCE", "1")], &[])));
    assert!(!has_escapes(&help(&[], &[])), "a pipe is not a terminal");
    assert!(!has_escapes(&help(&[("NO_COLOR", "1")], &[])));
    assert!(!has_escapes(&help(&[("NO_COLOR", "1"), ("CLICOLOR_FORCE", "1")], &[])));
    // An empty NO_COLOR is no request (no-color.org).
    assert!(has_escapes(&help(&[("NO_COLOR", ""), ("CLICOLOR_FORCE", "1")], &[])));
    // --color, a per-run choice, overrides both.
    assert!(has_escapes(&help(&[("NO_COLOR", "1")], &["--color", "always"])));
    assert!(has_escapes(&help(&[], &["--color=always"])));
    assert!(!has_escapes(&help(&[("CLICOLOR_FORCE", "1")], &["--color", "never"])));
    // The same for an argument error on stderr.
    let (code, _, err) = run(aeroplate().args(["study", "--bogus"]).env("NO_COLOR", "1").env("CLICOLOR_FORCE", "1"));
    assert_eq!(code, 2);
    assert!(err.contains("--bogus") && !has_escapes(&err), "{err:?}");
    let (_, _, err) = run(aeroplate().args(["study", "--bogus", "--color", "always"]));
    assert!(has_escapes(&err), "{err:?}");
    // Results are never colored.
    let (out, _) = ok(&[&strs(&study(&[]))[..], &["--color", "always"]].concat());
    assert!(!has_escapes(&out));
}
