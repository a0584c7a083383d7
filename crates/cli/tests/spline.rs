//! The spline basis through the CLI: `[discretization] kind = "spline"`
//! and `plate.edges` for a clamped (CCCC), a free (CFFF) and a mixed-edge
//! (CSFS) plate, every command (frequencies, flutter, sweep, study,
//! response with the patch voltage), and the sine basis refusing non-SSSS
//! edges by name.
#![allow(clippy::unwrap_used)]

use assert_cmd::Command;
use serde_json::Value;

fn aeroplate() -> Command {
    Command::cargo_bin("aeroplate").expect("the aeroplate binary")
}

/// A small spline basis on the built-in case with edges `edges`.
fn spline(edges: &str) -> Vec<String> {
    [
        "--set",
        "discretization.kind=spline",
        "--set",
        "discretization.spans=6",
        "--set",
        "modes.retained=12",
        "--set",
        "analysis.mach_max=40",
        "--set",
        &format!("plate.edges={edges}"),
        "--format",
        "json",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

fn json(cmd: &[&str], edges: &str) -> Value {
    let out = aeroplate().args(cmd).args(spline(edges)).output().unwrap();
    assert!(out.status.success(), "{cmd:?} {edges}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

fn first_frequency(edges: &str) -> f64 {
    let v = json(&["frequencies"], edges);
    let m = &v["modes"][0];
    assert_eq!((m["p"].as_u64(), m["q"].as_u64()), (Some(1), Some(1)), "{edges}: {m}");
    m["frequency_hz"].as_f64().unwrap()
}

#[test]
fn frequencies_order_with_the_edge_conditions() {
    let (c, s, f) = (first_frequency("CCCC"), first_frequency("SSSS"), first_frequency("CFFF"));
    assert!(c > s && s > f && f > 0.0, "CCCC {c} SSSS {s} CFFF {f}");
    let mixed = first_frequency("CSFS");
    assert!(mixed > 0.0 && mixed < c, "CSFS {mixed}");
}

#[test]
fn flutter_with_a_convergence_report_on_each_edge_set() {
    for edges in ["CCCC", "CFFF", "CSFS"] {
        let v = json(&["flutter"], edges);
        let conv = &v["convergence"];
        let seq = conv["sequence"].as_array().unwrap();
        assert_eq!(v["status"], "flutter", "{edges}");
        {
            let mc = v["critical_mach"].as_f64().unwrap();
            assert!(mc > 1.0, "{edges}: {v}");
            assert!(seq.len() >= 3, "{edges}: {conv}");
            // The size shown is the (x, y) w-function counts of each level.
            let last = &seq[seq.len() - 1]["modes"];
            assert!(last[0].as_u64().unwrap() >= 6, "{edges}: {last}");
        }
    }
}

#[test]
fn sweep_study_and_response_run_on_splines() {
    let v = json(&["sweep", "--mach", "2:3:0.5"], "CCCC");
    assert!(!v["branches"].as_array().unwrap().is_empty(), "{v}");
    let out = aeroplate()
        .args(["study", "--vary", "control.kd=0,1.5e5", "--threads", "1"])
        .args(spline("CFFF"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let rows: Vec<Value> =
        serde_json::Deserializer::from_slice(&out.stdout).into_iter::<Value>().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 2);
    for edges in ["CCCC", "CSFS"] {
        let v = json(
            &["response", "--mach", "3", "--duration", "0.002", "--samples", "5", "--set", "control.kd=1.5e5"],
            edges,
        );
        let volts = v["voltage"].as_array().unwrap();
        assert_eq!(volts.len(), 5, "{edges}");
        assert!(volts.iter().all(|x| x.as_f64().unwrap().is_finite()), "{edges}");
    }
}

#[test]
fn the_sine_basis_refuses_other_edges_by_name() {
    let out = aeroplate()
        .args(["frequencies", "--set", "plate.edges=CCCC", "--set", "discretization.kind=sine"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("plate.edges") && err.contains("spline"), "{err}");
    let out = aeroplate()
        .args(["frequencies", "--set", "discretization.kind=spline", "--set", "discretization.grading=2"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8(out.stderr).unwrap().contains("discretization.grading"));
    let out = aeroplate()
        .args(["frequencies", "--set", "discretization.kind=spline", "--set", "plate.edges=SFFF"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8(out.stderr).unwrap().contains("rigid-body"));
    let out = aeroplate().args(["frequencies", "--set", "plate.edges=CCX"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8(out.stderr).unwrap().contains("plate.edges"));
}
