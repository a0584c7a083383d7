//! `aeroplate response` end to end: the CSV and JSON shapes other tools
//! read, a preset with several series, the plot, and bad input (exit 2 with
//! one message naming the field).

use assert_cmd::Command;
use serde_json::Value;

/// A small basis keeps each run well under a second.
const SMALL: [&str; 6] = ["--set", "modes.x=6", "--set", "modes.y=3", "--set", "modes.retained=12"];

fn aeroplate() -> Command {
    Command::cargo_bin("aeroplate").expect("the aeroplate binary")
}

fn stdout(args: &[&str]) -> String {
    let out = aeroplate().arg("response").args(SMALL).args(args).output().expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).expect("utf-8")
}

#[test]
fn csv_has_a_row_per_sample_and_a_column_per_probe() {
    let text = stdout(&[
        "--mach",
        "3.08",
        "--duration",
        "0.05",
        "--samples",
        "51",
        "--probe",
        "0.15,0.1",
        "--probe",
        "0.3,0.2",
        "--format",
        "csv",
        "--set",
        "modes.retained=18",
    ]);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "time,w_0.15_0.1,w_0.3_0.2,voltage");
    assert_eq!(lines.len(), 52);
    let first: Vec<f64> = lines[1].split(',').map(|v| v.parse().expect("number")).collect();
    assert_eq!(first[0], 0.0);
    // 1 mm of r_(1,1) at rest: w = 1 mm sin(pi x / a) sin(pi y / b) at t = 0
    // (exactly, with every structural mode kept: 6 x 3 = 18).
    let w11 = 1e-3 * (std::f64::consts::PI * 0.25).sin() * (std::f64::consts::PI * 0.25).sin();
    assert!((first[1] - w11).abs() < 1e-12 * w11, "{first:?}");
    assert!((first[2] - 1e-3).abs() < 1e-12 * 1e-3, "{first:?}");
    let last: Vec<f64> = lines[51].split(',').map(|v| v.parse().expect("number")).collect();
    assert!((last[0] - 0.05).abs() < 1e-15);
}

#[test]
fn json_shape_with_a_load_and_a_controller() {
    let text = stdout(&[
        "--mach",
        "3.5",
        "--duration",
        "0.02",
        "--samples",
        "21",
        "--set",
        "control.kd=1.5e5",
        "--load",
        "step",
        "--pressure",
        "100",
        "--format",
        "json",
    ]);
    let v: Value = serde_json::from_str(&text).expect("JSON");
    assert_eq!(v["time"].as_array().expect("time").len(), 21);
    let probes = v["probes"].as_array().expect("probes");
    assert_eq!(probes.len(), 1);
    assert_eq!((probes[0]["x"].as_f64(), probes[0]["y"].as_f64()), (Some(0.3), Some(0.2)));
    assert_eq!(probes[0]["w"].as_array().expect("w").len(), 21);
    let volt: Vec<f64> = v["voltage"].as_array().expect("voltage").iter().map(|x| x.as_f64().expect("V")).collect();
    let peak = v["peak_voltage"].as_f64().expect("peak");
    assert!(peak > 0.0 && volt.iter().all(|x| x.abs() <= peak));
    assert!(v["pressure"].as_array().expect("pressure").iter().all(|q| q.as_f64() == Some(100.0)));
}

#[test]
fn no_patch_no_voltage() {
    let dir = tempfile::tempdir().expect("tmp");
    let case = dir.path().join("bare.toml");
    std::fs::write(&case, "[plate]\nlength = 0.6\n[modes]\nx = 4\ny = 2\n").expect("write");
    let out = aeroplate()
        .args(["response", case.to_str().expect("path"), "--mach", "3", "--duration", "0.01", "--samples", "5"])
        .args(["--format", "json"])
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert!(v.get("voltage").is_none() && v.get("peak_voltage").is_none());
}

#[test]
fn preset_series_relative_to_the_computed_flutter_point_with_a_plot() {
    let dir = tempfile::tempdir().expect("tmp");
    let svg = dir.path().join("fig10.svg");
    let text = stdout(&[
        "--preset",
        "fig10",
        "--relative",
        "--duration",
        "0.05",
        "--samples",
        "101",
        "--format",
        "json",
        "--plot",
        svg.to_str().expect("path"),
    ]);
    let v: Value = serde_json::from_str(&text).expect("JSON");
    let series = v["series"].as_array().expect("series");
    assert_eq!(series.len(), 2);
    let m0 = series[0]["mach"].as_f64().expect("mach");
    assert_eq!(series[1]["mach"].as_f64(), Some(m0));
    assert!(series[0]["label"].as_str().expect("label").contains("Kd = Ka = 0"));
    let drawn = std::fs::read_to_string(&svg).expect("the plot");
    assert!(drawn.starts_with("<svg") && drawn.contains("w(0.3, 0.2)"));
}

#[test]
fn bad_input_exits_2_naming_the_field() {
    for (args, field) in [
        (vec!["--mach", "3", "--probe", "0.7,0.1"], "probe"),
        (vec!["--mach", "3", "--probe", "zero"], "--probe"),
        (vec!["--mach", "3", "--duration", "0"], "duration"),
        (vec!["--mach", "3", "--duration", "-1"], "duration"),
        (vec!["--mach", "3", "--load", "step", "--pressure", "10", "--load-start", "-0.1"], "load.start"),
        (vec!["--mach", "3", "--samples", "1000000000"], "samples"),
        (vec!["--mach", "0.8"], "mach"),
        (vec!["--mach", "3", "--load", "pulse", "--pressure", "10"], "--load-duration"),
        (vec!["--mach", "3", "--load", "step"], "--pressure"),
        (vec!["--mach", "3", "--load", "step", "--pressure", "10", "--phase", "1"], "--phase"),
        (vec!["--mach", "3", "--initial-static", "10", "--amplitude", "1e-3"], "--initial-static"),
        (vec!["--mach", "3", "--initial-mode", "9,9"], "initial.mode"),
        (vec!["--duration", "0.1"], "--mach"),
    ] {
        let out = aeroplate().arg("response").args(SMALL).args(&args).output().expect("runs");
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let msg = String::from_utf8_lossy(&out.stderr);
        assert!(msg.contains(&format!("`{field}`")) && msg.lines().count() == 1, "{args:?}: {msg}");
    }
}
