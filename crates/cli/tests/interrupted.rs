//! An interrupted study keeps every finished row: the process is killed
//! (SIGKILL, no chance to clean up) after its first rows, and what it wrote
//! must parse and hold those rows.
#![allow(clippy::unwrap_used)]

use std::io::{BufRead, BufReader, Read};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// 2000 points on one thread: minutes of work, killed within a second.
const LONG_STUDY: [&str; 12] = [
    "study",
    "--set",
    "modes.x=6",
    "--set",
    "modes.y=2",
    "--set",
    "modes.retained=12",
    "--vary",
    "gpl.weight_fraction=0.0001:0.2:0.0001",
    "--threads",
    "1",
    "--compute=critical-mach",
];

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_aeroplate"))
}

#[test]
fn killed_study_on_stdout_leaves_whole_csv_rows() {
    let mut child = bin().args(LONG_STUDY).args(["--format", "csv"]).stdout(Stdio::piped()).spawn().unwrap();
    let mut out = BufReader::new(child.stdout.take().unwrap());
    let mut lines = Vec::new();
    while lines.len() < 3 {
        let mut l = String::new();
        assert!(out.read_line(&mut l).unwrap() > 0, "the study ended early");
        lines.push(l);
    }
    child.kill().unwrap();
    let mut rest = String::new();
    out.read_to_string(&mut rest).unwrap();
    child.wait().unwrap();
    let text = lines.concat() + &rest;
    let mut rows = text.lines();
    let head: Vec<&str> = rows.next().unwrap().split(',').collect();
    assert_eq!(head[..3], ["index", "gpl.weight_fraction", "status"]);
    let rows: Vec<Vec<&str>> = rows.map(|l| l.split(',').collect()).collect();
    assert!(rows.len() >= 2 && rows.len() < 2000, "{} rows", rows.len());
    for r in &rows {
        assert_eq!(r.len(), head.len(), "a cut row: {r:?}");
        let i: usize = r[0].parse().unwrap();
        // One thread: rows come in index order, each with its own value.
        assert!((r[1].parse::<f64>().unwrap() - 0.0001 * (i + 1) as f64).abs() < 1e-12);
        assert!(["flutter", "below_range", "none_in_range"].contains(&r[2]), "{r:?}");
    }
}

#[test]
fn killed_study_to_a_file_leaves_the_partial_file_and_no_target() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("study.jsonl");
    // The partial file has a random name beside the target (`.study.jsonl.XXXXXX.partial`).
    let partial_file = || {
        std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().path())
            .find(|p| p.file_name().unwrap().to_string_lossy().ends_with(".partial"))
    };
    let mut child = bin()
        .args(LONG_STUDY)
        .args(["--format", "json", "--output", target.to_str().unwrap()])
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        let n = partial_file().and_then(|p| std::fs::read_to_string(p).ok()).map(|t| t.lines().count()).unwrap_or(0);
        if n >= 2 {
            break;
        }
        assert!(start.elapsed() < Duration::from_secs(60), "no rows after a minute");
        assert!(child.try_wait().unwrap().is_none(), "the study ended early");
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!target.exists(), "the target appears only when the study completes");
    // SIGKILL leaves no chance to clean up: the partial file stays.
    let text = std::fs::read_to_string(partial_file().unwrap()).unwrap();
    let objs: Vec<serde_json::Value> = text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert!(objs.len() >= 2);
    for o in &objs {
        assert!(o["index"].as_u64().is_some() && o["gpl.weight_fraction"].as_f64().is_some(), "{o}");
    }
}

#[test]
fn a_completed_study_renames_its_partial_file() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("s.csv");
    let status = bin()
        .args(["study", "--set", "modes.x=4", "--set", "modes.y=2", "--set", "modes.retained=8"])
        .args(["--vary", "control.kd=0,1e5", "--format", "csv", "--output", target.to_str().unwrap()])
        .status()
        .unwrap();
    assert!(status.success());
    assert_eq!(std::fs::read_to_string(&target).unwrap().lines().count(), 3);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1, "no .partial left");
}
