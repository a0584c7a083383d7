//! Output files cannot be turned against the user: a target that is a
//! symbolic link, a directory or a FIFO is refused (exit 2) before any
//! work; an existing file keeps its permissions; a study's partial output
//! is a random-named temporary file (a planted `FILE.partial` symlink is
//! not followed) removed on SIGTERM; a write failure is an I/O error
//! naming the file (exit 1). Every file is one the test makes in a tempdir.
#![allow(clippy::unwrap_used)]

use std::os::unix::fs::PermissionsExt;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const SMALL: [&str; 6] = ["--set", "modes.x=6", "--set", "modes.y=2", "--set", "modes.retained=12"];

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_aeroplate"))
}

fn frequencies_to(path: &Path) -> Output {
    bin().arg("frequencies").args(SMALL).args(["--format", "json", "--output"]).arg(path).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn a_symlink_target_is_refused_and_its_file_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let victim = dir.path().join("victim.txt");
    std::fs::write(&victim, "keep me").unwrap();
    let link = dir.path().join("out.json");
    std::os::unix::fs::symlink(&victim, &link).unwrap();
    let o = frequencies_to(&link);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--output") && stderr(&o).contains("symbolic link"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep me");
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
}

#[test]
fn a_directory_target_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let sub = dir.path().join("out.json");
    std::fs::create_dir(&sub).unwrap();
    let o = frequencies_to(&sub);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("a directory"), "{}", stderr(&o));
}

#[test]
fn a_fifo_target_is_refused_without_blocking() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("out.json");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let o = frequencies_to(&fifo);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("a FIFO"), "{}", stderr(&o));
    // Also for a plot.
    let plot = dir.path().join("p.svg");
    assert!(Command::new("mkfifo").arg(&plot).status().unwrap().success());
    let o = bin()
        .args(["sweep", "--mach", "2:2.5:0.5"])
        .args(SMALL)
        .arg("--plot")
        .arg(&plot)
        .stdout(Stdio::null())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--plot") && stderr(&o).contains("a FIFO"), "{}", stderr(&o));
}

#[test]
fn an_existing_file_keeps_its_permissions_and_a_new_one_is_0644() {
    let dir = tempfile::tempdir().unwrap();
    let private = dir.path().join("private.json");
    std::fs::write(&private, "old").unwrap();
    std::fs::set_permissions(&private, std::fs::Permissions::from_mode(0o600)).unwrap();
    let o = frequencies_to(&private);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::metadata(&private).unwrap().permissions().mode() & 0o777, 0o600);
    assert!(std::fs::read_to_string(&private).unwrap().starts_with('{'));
    let fresh = dir.path().join("fresh.json");
    assert!(frequencies_to(&fresh).status.success());
    assert_eq!(std::fs::metadata(&fresh).unwrap().permissions().mode() & 0o777, 0o644);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2, "no temporary file left");
}

#[test]
fn a_failed_write_is_an_io_error_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("no/such/folder/out.json");
    let o = frequencies_to(&target);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains(&target.display().to_string()), "{}", stderr(&o));
    assert!(!stderr(&o).contains("invalid"), "{}", stderr(&o));
}

#[test]
fn a_planted_partial_symlink_is_not_followed() {
    let dir = tempfile::tempdir().unwrap();
    let victim = dir.path().join("victim.txt");
    std::fs::write(&victim, "keep me").unwrap();
    let target = dir.path().join("s.csv");
    std::os::unix::fs::symlink(&victim, dir.path().join("s.csv.partial")).unwrap();
    let o = bin()
        .arg("study")
        .args(SMALL)
        .args(["--vary", "control.kd=0,1e5", "--format", "csv", "--no-convergence", "--output"])
        .arg(&target)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep me");
    assert_eq!(std::fs::read_to_string(&target).unwrap().lines().count(), 3);
}

/// The temporary files beside `target` (hidden, named after it).
fn partials(dir: &Path) -> Vec<std::path::PathBuf> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.file_name().unwrap().to_string_lossy().ends_with(".partial"))
        .collect()
}

#[test]
fn sigterm_removes_the_partial_file_of_a_study() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("study.csv");
    let mut child = bin()
        .args(["study", "--set", "modes.x=6", "--set", "modes.y=2", "--set", "modes.retained=12"])
        .args(["--vary", "gpl.weight_fraction=0.0001:0.2:0.0001", "--threads", "1", "--format", "csv"])
        .arg("--output")
        .arg(&target)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        let rows = partials(dir.path()).first().map(|p| std::fs::read_to_string(p).unwrap().lines().count());
        if rows.unwrap_or(0) >= 2 {
            break;
        }
        assert!(start.elapsed() < Duration::from_secs(60), "no rows after a minute");
        assert!(child.try_wait().unwrap().is_none(), "the study ended early");
        std::thread::sleep(Duration::from_millis(20));
    }
    let name = partials(dir.path())[0].file_name().unwrap().to_string_lossy().into_owned();
    assert!(name.starts_with(".study.csv.") && name != ".study.csv.partial", "a random name: {name}");
    assert!(Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap().success());
    let status = child.wait().unwrap();
    assert!(!status.success());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0, "{:?}", partials(dir.path()));
}

#[test]
fn a_config_file_is_read_with_a_size_cap() {
    let dir = tempfile::tempdir().unwrap();
    let big = dir.path().join("big.toml");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(10 * 1024 * 1024 + 1).unwrap();
    let o = bin().arg("frequencies").arg(&big).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("larger than 10 MiB"), "{}", stderr(&o));
}
