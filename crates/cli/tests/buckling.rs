//! `aeroplate buckling` and the prestress / yawed-flow keys end to end: the
//! numbers printed against the core computing the same case, the JSON
//! keys, the table, and the errors that name `load` and `flow.angle`.
#![allow(clippy::unwrap_used)]

use aeroplate::Config;
use assert_cmd::Command;
use serde_json::Value;

/// The built-in plate at 6 x 2 sine modes, all kept, under Nx = -2000 N/m.
const CASE: [&str; 8] =
    ["--set", "modes.x=6", "--set", "modes.y=2", "--set", "modes.retained=12", "--set", "load.nx=-2000"];

fn aeroplate() -> Command {
    Command::cargo_bin("aeroplate").expect("the aeroplate binary")
}

fn args(cmd: &str, extra: &[&str]) -> Vec<String> {
    std::iter::once(cmd).chain(CASE).chain(extra.iter().copied()).map(String::from).collect()
}

fn run_ok(a: &[String]) -> String {
    let out = aeroplate().args(a).output().unwrap();
    assert!(out.status.success(), "{a:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

fn run_err(a: &[String]) -> (i32, String) {
    let out = aeroplate().args(a).output().unwrap();
    assert!(!out.status.success(), "{a:?} succeeded");
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.trim_end().lines().count(), 1, "one message: {err}");
    (out.status.code().unwrap(), err)
}

fn core_case() -> Config {
    let mut c = Config::default();
    (c.modes.x, c.modes.y, c.modes.retained) = (Some(6), Some(2), Some(12));
    c.with_value("load.nx", "-2000").unwrap()
}

#[test]
fn buckling_json_and_table_match_the_core() {
    let b = core_case().validate().unwrap().buckling().unwrap();
    for flag in [&["--json"][..], &["--format", "json"][..]] {
        let v: Value = serde_json::from_str(&run_ok(&args("buckling", flag))).unwrap();
        assert_eq!(v["load_factor"].as_f64().unwrap(), b.load_factor);
        assert_eq!(v["mode"], serde_json::json!([b.mode.0, b.mode.1]));
        assert_eq!(v["critical"]["nx"].as_f64().unwrap(), b.critical.nx);
        assert_eq!(v["critical"]["ny"].as_f64().unwrap(), 0.0);
        assert_eq!(v["modes"], serde_json::json!([6, 2]));
        assert!(v["residual"].as_f64().unwrap() < 1e-8);
    }
    let t = run_ok(&args("buckling", &[]));
    assert!(t.contains(&format!("load factor s          {:.6}", b.load_factor)), "{t}");
    assert!(t.contains(&format!("buckling mode          ({},{})", b.mode.0, b.mode.1)), "{t}");
    let csv = run_ok(&args("buckling", &["--format", "csv"]));
    assert!(csv.starts_with("load_factor,p,q,critical_nx"), "{csv}");
}

#[test]
fn buckling_without_a_compressive_load_names_load() {
    for extra in [&["--set", "load.nx=0"][..], &["--set", "load.nx=500"][..]] {
        let (code, err) = run_err(&args("buckling", extra));
        assert_eq!(code, 2, "{err}");
        assert!(err.contains("`load`"), "{err}");
    }
}

#[test]
fn a_buckled_plate_is_refused_by_every_modal_analysis() {
    let b = core_case().validate().unwrap().buckling().unwrap();
    let past = format!("load.nx={}", -2000.0 * b.load_factor * 1.5);
    for cmd in ["frequencies", "flutter", "sweep"] {
        let (code, err) = run_err(&args(cmd, &["--set", &past]));
        assert_eq!(code, 2, "{cmd}: {err}");
        assert!(err.contains("`load`") && err.contains("buckles at load factor s = 0.66"), "{cmd}: {err}");
        assert!(!err.contains("Mach"), "{cmd}: {err}");
    }
}

#[test]
fn invalid_load_and_angle_values_name_their_key() {
    for (set, key) in [
        ("flow.angle=nan", "flow.angle"),
        ("flow.angle=400", "flow.angle"),
        ("flow.angle=-361", "flow.angle"),
        ("load.nx=inf", "load.nx"),
        ("load.nxy=1e15", "load.nxy"),
    ] {
        let (code, err) = run_err(&args("flutter", &["--no-convergence", "--set", set]));
        assert_eq!(code, 2, "{set}: {err}");
        assert!(err.contains(&format!("`{key}`")), "{set}: {err}");
    }
}

#[test]
fn the_flutter_report_names_a_yawed_flow() {
    let plain = run_ok(&args("flutter", &["--no-convergence", "--format", "json"]));
    assert!(!plain.contains("flow_angle"), "{plain}");
    let v: Value = serde_json::from_str(&run_ok(&args(
        "flutter",
        &["--no-convergence", "--format", "json", "--set", "flow.angle=20"],
    )))
    .unwrap();
    assert_eq!(v["flow_angle"].as_f64(), Some(20.0), "{v}");
    let t = run_ok(&args("flutter", &["--no-convergence", "--set", "flow.angle=20"]));
    assert!(t.contains("flow angle             20 deg from x"), "{t}");
}
