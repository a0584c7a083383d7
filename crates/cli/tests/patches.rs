//! Several patches through the CLI: `[[patch]]` entries with their own
//! sensors and gains in every command (frequencies, flutter with the
//! spillover check, sweep, study over an entry's gain, response with one
//! voltage per patch), and entry keys in errors and `--set`.
#![allow(clippy::unwrap_used)]

use assert_cmd::Command;
use serde_json::Value;
use std::io::Write;

fn aeroplate() -> Command {
    Command::cargo_bin("aeroplate").expect("the aeroplate binary")
}

const TWO: &str = "[modes]\nx = 8\ny = 4\n\
    [[patch]]\nx = [0.1, 0.25]\ny = [0.1, 0.3]\nkd = 1e5\n\
    [[patch]]\nx = [0.35, 0.5]\ny = [0.1, 0.3]\nface = \"bottom\"\nsensor = \"patch\"\nkv = 1e-5\n";

fn case_file() -> tempfile::NamedTempFile {
    let mut f = tempfile::Builder::new().suffix(".toml").tempfile().unwrap();
    f.write_all(TWO.as_bytes()).unwrap();
    f
}

fn run(args: &[&str]) -> std::process::Output {
    aeroplate().args(args).output().unwrap()
}

#[test]
fn every_command_takes_patch_entries() {
    let f = case_file();
    let path = f.path().to_str().unwrap();
    for cmd in [
        vec!["frequencies", path, "--format", "json"],
        vec!["flutter", path, "--format", "json", "--set", "analysis.mach_max=40"],
        vec!["sweep", path, "--mach", "2:3:0.5", "--format", "json"],
        vec!["study", path, "--vary", "patch.1.kd=0,1e5", "--threads", "1", "--format", "json"],
    ] {
        let out = run(&cmd);
        assert!(out.status.success(), "{cmd:?}: {}", String::from_utf8_lossy(&out.stderr));
    }
    let out = run(&["flutter", path, "--format", "json", "--set", "analysis.mach_max=40"]);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["spillover"]["stable"], Value::Bool(true), "{v}");
    let table = run(&["flutter", path, "--set", "analysis.mach_max=40"]);
    assert!(String::from_utf8_lossy(&table.stdout).contains("closed loop in vacuo   stable"));
}

#[test]
fn the_response_has_one_voltage_per_patch() {
    let f = case_file();
    let path = f.path().to_str().unwrap();
    let common = ["response", path, "--mach", "2.5", "--duration", "0.002", "--samples", "5"];
    let out = run(&[&common[..], &["--format", "json"]].concat());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["voltages"].as_array().unwrap().len(), 2);
    assert_eq!(v["peak_voltages"].as_array().unwrap().len(), 2);
    assert!(v.get("voltage").is_none());
    let out = run(&[&common[..], &["--format", "csv"]].concat());
    let head = String::from_utf8_lossy(&out.stdout).lines().next().unwrap().to_string();
    assert!(head.ends_with("voltage_1,voltage_2"), "{head}");
}

#[test]
fn entry_keys_name_the_entry() {
    let f = case_file();
    let path = f.path().to_str().unwrap();
    let out = run(&["flutter", path, "--set", "patch.3.kd=1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("patch.3.kd"));
    let out = run(&["flutter", path, "--set", "patch.2.c11=-1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("patch.2.c11"));
    // The one [patch] of the built-in case: point-sensor velocity feedback
    // takes damping from the (1,1) mode, and the table says so.
    let out = run(&[
        "flutter",
        "--set",
        "control.kv=10",
        "--set",
        "modes.x=8",
        "--set",
        "modes.y=4",
        "--set",
        "modes.retained=32",
    ]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("first unstable mode (1,1)"));
}
