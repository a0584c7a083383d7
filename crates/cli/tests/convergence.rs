//! The convergence report of `aeroplate flutter`: its JSON fields agree with
//! the core's `critical_mach_converged` on the same case.

use aeroplate::studies::convergence::critical_mach_converged;
use assert_cmd::Command;
use serde_json::Value;

#[test]
fn flutter_json_carries_the_convergence_report() {
    let args = ["flutter", "--set", "gpl.pattern=O", "--set", "modes.x=20", "--set", "modes.y=8", "--format", "json"];
    let out = Command::cargo_bin("aeroplate").unwrap().args(args).assert().success().get_output().stdout.clone();
    let j: Value = serde_json::from_slice(&out).unwrap();
    let c = &j["convergence"];
    let cfg = aeroplate::Config::default()
        .with_value("gpl.pattern", "O")
        .unwrap()
        .with_value("modes.x", "20")
        .unwrap()
        .with_value("modes.y", "8")
        .unwrap();
    let (r, conv) = critical_mach_converged(&cfg.validate().unwrap()).unwrap();
    assert_eq!(j["critical_mach"].as_f64().unwrap(), r.critical_mach.unwrap());
    let e = conv.extrapolation.unwrap();
    assert_eq!(c["extrapolated"].as_f64().unwrap(), e.limit);
    assert_eq!(c["estimated_error"].as_f64().unwrap(), e.error);
    let seq = c["sequence"].as_array().unwrap();
    assert_eq!(seq.len(), conv.sequence.len());
    assert_eq!(seq.last().unwrap()["modes"], serde_json::json!([20, 8]));
    assert_eq!(c["previous"]["modes"], serde_json::json!([15, 6]));
    // Without the report: one search, "convergence": null.
    let mut a: Vec<&str> = args.to_vec();
    a.push("--no-convergence");
    let out = Command::cargo_bin("aeroplate").unwrap().args(&a).assert().success().get_output().stdout.clone();
    let j2: Value = serde_json::from_slice(&out).unwrap();
    assert!(j2["convergence"].is_null());
    assert_eq!(j2["critical_mach"], j["critical_mach"]);
}

#[test]
fn flutter_json_reports_alignment_and_the_whole_space_refinement() {
    // The built-in case on the sine basis: aligned levels, 40 retained modes refined in all 768.
    let out = Command::cargo_bin("aeroplate")
        .unwrap()
        .args(["flutter", "--set", "discretization.kind=sine", "--format", "json"])
        .assert()
        .success();
    let j: Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    let c = &j["convergence"];
    let mut sine = aeroplate::Config::default();
    sine.discretization.kind = aeroplate::input::discretization::Kind::Sine;
    let (_, conv) = critical_mach_converged(&sine.validate().unwrap()).unwrap();
    assert_eq!(c["aligned"], Value::Bool(true));
    assert_eq!(c["periods"], serde_json::json!([6, 4]));
    // The 40 modes' reduction is refined in the whole basis: no retained
    // check, and the reduction's own value is reported beside the result.
    assert_eq!(conv.retained_check, None);
    assert_eq!(c["retained_check"], Value::Null);
    assert_eq!(c["retained_effect"], Value::Null);
    assert!(j["modal_mach"].as_f64().is_some());
    assert_eq!(c["extrapolated"].as_f64(), conv.extrapolation.map(|e| e.limit));
    // The extrapolated value's estimated error meets the 0.5 % convergence target.
    assert!(c["estimated_error"].as_f64().unwrap() < 0.005 * c["extrapolated"].as_f64().unwrap());
}

#[test]
fn study_rows_carry_the_convergence_columns() {
    let args = ["study", "--set", "modes.x=12", "--set", "modes.y=4", "--vary", "gpl.pattern=X,O", "--format", "csv"];
    let out = Command::cargo_bin("aeroplate").unwrap().args(args).assert().success().get_output().stdout.clone();
    let text = String::from_utf8(out).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column {name}"));
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        let cfg = aeroplate::Config::default()
            .with_value("modes.x", "12")
            .unwrap()
            .with_value("modes.y", "4")
            .unwrap()
            .with_value("gpl.pattern", f[col("gpl.pattern")])
            .unwrap();
        let (r, conv) = critical_mach_converged(&cfg.validate().unwrap()).unwrap();
        let e = conv.extrapolation.unwrap();
        assert_eq!(f[col("critical_mach")].parse::<f64>().unwrap(), r.critical_mach.unwrap());
        assert_eq!(f[col("extrapolated_mach")].parse::<f64>().unwrap(), e.limit);
        assert_eq!(f[col("estimated_error")].parse::<f64>().unwrap(), e.error);
        assert_eq!(f[col("previous_mach")].parse::<f64>().unwrap(), conv.previous().unwrap().1);
        assert_eq!((f[col("modes_x")], f[col("modes_y")]), ("12", "4"));
    }
    // --no-convergence: the plain columns only.
    let mut a = args.to_vec();
    a.push("--no-convergence");
    let out = Command::cargo_bin("aeroplate").unwrap().args(&a).assert().success().get_output().stdout.clone();
    let head = String::from_utf8(out).unwrap().lines().next().unwrap().to_string();
    assert_eq!(head, "index,gpl.pattern,status,critical_mach,flutter_frequency_hz,error");
}
