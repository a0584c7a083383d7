//! `aeroplate design` and `aeroplate design-study` from the command line:
//! the JSON report's keys, the `[design]` table of a case file against
//! `--free`, the optimum written as a case that `flutter` reproduces, the
//! refusals naming their key, and the study's three files.
#![allow(clippy::unwrap_used)]

mod support;
use support::{case_file, ok, refused};

const COARSE: [&str; 8] =
    ["--set", "modes.x=8", "--set", "modes.y=4", "--set", "modes.retained=32", "--set", "analysis.mach_max=20"];

fn args<'a>(head: &[&'a str], tail: &[&'a str]) -> Vec<&'a str> {
    head.iter().chain(&COARSE).chain(tail).copied().collect()
}

#[test]
fn the_report_and_the_written_case_agree_with_flutter() {
    let dir = tempfile::tempdir().unwrap();
    let best = dir.path().join("best.toml");
    let best = best.to_str().unwrap();
    let out = ok(&args(&["design", "--free", "control.kd=0:3e5", "--format", "json"], &["--write-case", best]));
    let r: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in ["status", "start_mach", "critical_mach", "free", "growth_rate", "iterations", "evaluations", "check"] {
        assert!(r.get(key).is_some(), "{key} missing");
    }
    assert_eq!(r["status"], "optimal");
    assert_eq!(r["free"][0]["value"], 3e5);
    // The written case, run by `flutter`, gives the design's Ma_c.
    let f: serde_json::Value =
        serde_json::from_str(&ok(&["flutter", best, "--no-convergence", "--format", "json"])).unwrap();
    assert_eq!(f["critical_mach"], r["critical_mach"]);
}

#[test]
fn a_design_table_in_the_case_file_is_the_same_as_free_flags() {
    // The built-in case written out, with a [design] table.
    let text =
        aeroplate::Config::default().to_toml_string().unwrap() + "\n[design]\nfree = { \"control.kd\" = [0, 3e5] }\n";
    let (_d, file) = case_file("case.toml", &text);
    let from_file = ok(&args(&["design", file.to_str().unwrap(), "--format", "json"], &[]));
    let from_flags = ok(&args(&["design", "--free", "control.kd=0:3e5", "--format", "json"], &[]));
    let (a, b): (serde_json::Value, serde_json::Value) =
        (serde_json::from_str(&from_file).unwrap(), serde_json::from_str(&from_flags).unwrap());
    assert_eq!(a["critical_mach"], b["critical_mach"]);
    assert_eq!(a["free"], b["free"]);
}

#[test]
fn bad_designs_are_refused_naming_the_key() {
    refused(&args(&["design", "--free", "control.kx=0:1"], &[]), "design.free.control.kx");
    refused(&args(&["design", "--free", "patch.x=0.05:0.3"], &[]), "design.free.patch.x");
    refused(&args(&["design", "--free", "control.kd=5:1"], &[]), "design.free.control.kd");
    refused(&args(&["design", "--free", "control.kd"], &[]), "--free");
    refused(&args(&["design"], &[]), "design");
}

#[test]
fn the_quick_design_study_writes_its_three_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = ok(&["design-study", "--quick", "--output-dir", dir.path().to_str().unwrap()]);
    assert_eq!(out.lines().count(), 3, "{out}");
    let table = std::fs::read_to_string(dir.path().join("design_study.md")).unwrap();
    assert!(table.contains("Kd alone") && table.contains("Kv alone") && table.contains("| voltage |"), "{table}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("design_study.json")).unwrap()).unwrap();
    assert_eq!(s["designs"].as_array().unwrap().len(), 2);
    assert!(std::fs::read_to_string(dir.path().join("design_study.svg")).unwrap().starts_with("<svg"));
}
