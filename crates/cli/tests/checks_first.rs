//! Bad input is refused before any work, with exit status 2 and a message
//! naming what is wrong: sampling and Mach numbers before the structural
//! solve, `reproduce`'s overrides before its folder is made, an oversized
//! `RAYON_NUM_THREADS`, and the input classes a hostile user found.
#![allow(clippy::unwrap_used)]

use std::process::{Command, Output};
use std::time::{Duration, Instant};

/// A basis whose structural solve takes seconds: a refusal must come first.
const BIG: [&str; 4] = ["--set", "modes.x=50", "--set", "modes.y=50"];
const SMALL: [&str; 6] = ["--set", "modes.x=6", "--set", "modes.y=2", "--set", "modes.retained=12"];

fn run(args: &[&str]) -> (Output, Duration) {
    let start = Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_aeroplate")).args(args).output().unwrap();
    (o, start.elapsed())
}

fn refused(args: &[&str], needles: &[&str]) {
    let (o, took) = run(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` not in {err}");
    }
    assert!(took < Duration::from_secs(3), "{args:?} took {took:?}: checked after the work");
}

#[test]
fn sweep_and_response_check_before_the_structural_solve() {
    refused(&[&["sweep", "--mach", "0.5:0.9:0.1"][..], &BIG].concat(), &["--mach", "0.5", "Mach > 1"]);
    refused(&[&["sweep", "--mach", "2:3:0"][..], &BIG].concat(), &["--mach", "STEP"]);
    refused(&[&["response", "--mach", "0.5"][..], &BIG].concat(), &["mach", "0.5"]);
    refused(&[&["response", "--mach", "3", "--samples", "1"][..], &BIG].concat(), &["samples", "1"]);
    refused(&[&["response", "--mach", "3", "--duration", "-1"][..], &BIG].concat(), &["duration"]);
    refused(&[&["response", "--mach-ratio", "nan"][..], &BIG].concat(), &["--mach-ratio"]);
}

#[test]
fn reproduce_checks_its_overrides_before_creating_its_folder() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("new");
    let (o, _) = run(&["reproduce", "--quick", "--set", "plate.length=-1", "--output-dir", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("plate.length"));
    assert!(!out.exists(), "the folder was created before the check");
}

#[test]
fn rayon_num_threads_cannot_exceed_the_threads_cap() {
    let o = Command::new(env!("CARGO_BIN_EXE_aeroplate"))
        .args(["study", "--vary", "control.kd=0,1", "--compute", "frequencies"])
        .args(SMALL)
        .env("RAYON_NUM_THREADS", "1000000")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("RAYON_NUM_THREADS") && err.contains("1024"), "{err}");
}

#[test]
fn every_bad_input_class_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("case.toml");
    std::fs::write(&file, "[patch]\ny = 1731\n").unwrap();
    let f = file.to_str().unwrap();
    refused(&["frequencies", f], &["patch.y", "1731", "line 2"]);
    std::fs::write(&file, "[gpl]\npattern = 5\n").unwrap();
    refused(&["frequencies", f], &["gpl.pattern"]);
    std::fs::write(&file, "[patch]\nx = [0.2, 0.4, \"junk\"]\n").unwrap();
    refused(&["frequencies", f], &["patch.x"]);
    refused(&["frequencies", "/dev/zero"], &["larger than 10 MiB"]);
    refused(&["study", "--vary", "control.kd=0,1", "--vary", "control.kd=2"], &["control.kd", "only once"]);
    refused(&["frequencies", "--set", "plate.layers=10\n[patch]"], &["plate.layers", "one line"]);
    refused(&["frequencies", "--preset", "section42", "--set", "patch.thickness=0.001"], &["no [patch] table"]);
    refused(&[&["frequencies", "--set", "plate.length=1e308"][..], &SMALL].concat(), &["plate.length", "= 1e308:"]);
    refused(&[&["flutter", "--set", "patch.e31=-1e308"][..], &SMALL].concat(), &["patch.e31", "physical range"]);
    refused(&["frequencies", "--set", "modes.x=9223372036854775807"], &["modes.x", "must not exceed 2500"]);
    refused(&["frequencies", "--set", "modes.x=4", "--set", "modes.y=2"], &["modes.retained", "at most 8"]);
    refused(&["flutter", "--set", "analysis.mach_step=1e-5", "--set", "analysis.tolerance=1e-7"], &["eigen-solves"]);
}

#[test]
fn an_integer_key_is_varied_over_an_integral_range() {
    let (o, _) = run(&[
        &["study", "--vary", "modes.x=4:6:1", "--compute", "frequencies", "--format", "csv"][..],
        &["--set", "modes.y=2", "--set", "modes.retained=8", "--threads", "1"],
    ]
    .concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    let values: Vec<&str> = text.lines().skip(1).map(|l| l.split(',').nth(1).unwrap()).collect();
    assert_eq!(values, ["4", "5", "6"]);
}
