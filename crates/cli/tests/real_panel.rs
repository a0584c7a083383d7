//! Every command on `examples/real_panel.toml` (a clamped, heated
//! carbon-fibre skin with two patches in yawed flow; its physics is checked
//! in tests/real_panel.rs): each output against the core's result for the
//! same file, and against each other (the sweep's crossing is the flutter
//! point to its step, the study row at the base values is the flutter run).
#![allow(clippy::unwrap_used)]

use aeroplate::Config;
use assert_cmd::Command;
use serde_json::Value;

fn case_path() -> String {
    format!("{}/../../examples/real_panel.toml", env!("CARGO_MANIFEST_DIR"))
}

fn json(args: &[&str]) -> Value {
    let out = Command::cargo_bin("aeroplate").unwrap().args(args).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn every_command_runs_the_real_panel() {
    let path = case_path();
    let p = path.as_str();
    let model = Config::from_toml_str(&std::fs::read_to_string(p).unwrap()).unwrap().validate().unwrap();
    let sys = model.system().unwrap();

    let f = json(&["frequencies", p, "--format", "json"]);
    for (m, ours) in f["modes"].as_array().unwrap().iter().zip(sys.natural_modes()) {
        assert_eq!(m["omega"].as_f64().unwrap(), ours.omega);
    }

    let b = json(&["buckling", p, "--json"]);
    let ours = model.buckling().unwrap();
    assert_eq!(b["load_factor"].as_f64().unwrap(), ours.load_factor);
    assert_eq!(b["critical"]["nx"].as_f64().unwrap(), ours.critical.nx);

    let fl = json(&["flutter", p, "--format", "json"]);
    let mc = fl["critical_mach"].as_f64().unwrap();
    assert_eq!(fl["flow_angle"].as_f64(), Some(30.0));
    assert_eq!(fl["spillover"]["stable"], Value::Bool(true));
    // The report's search runs through the convergence levels; the plain
    // search on the same basis agrees to rounding of the bisection.
    let plain = sys.critical_mach().unwrap().critical_mach.unwrap();
    assert!((mc / plain - 1.0).abs() < 1e-12, "{mc} vs {plain}");

    // The sweep's first crossing of Re lambda = 0, interpolated, is Ma_c to the step.
    let step = 0.02;
    let s = json(&["sweep", p, "--mach", "1.5:2.5:0.02", "--format", "json"]);
    let mach: Vec<f64> = s["mach"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    let top: Vec<f64> = (0..mach.len())
        .map(|k| {
            s["branches"].as_array().unwrap().iter().map(|b| b["real"][k].as_f64().unwrap()).fold(f64::MIN, f64::max)
        })
        .collect();
    let k = top.iter().position(|&r| r > 0.0).unwrap();
    let crossing = mach[k - 1] + step * top[k - 1] / (top[k - 1] - top[k]);
    assert!((crossing - mc).abs() < step, "sweep {crossing} vs flutter {mc}");

    // The study at the base values is the flutter run, to the bit.
    let row = json(&["study", p, "--vary", "load.delta_t=20", "--format", "json", "--threads", "1"]);
    assert_eq!(row["critical_mach"].as_f64().unwrap(), mc);
    assert_eq!(row["flutter_frequency_hz"], fl["flutter_frequency_hz"]);

    // The response grows above Ma_c and decays below it, one voltage per patch.
    for (ratio, grows) in [(0.95, false), (1.05, true)] {
        let m = format!("{}", ratio * mc);
        let r = json(&["response", p, "--mach", &m, "--duration", "0.1", "--samples", "2001", "--format", "json"]);
        assert_eq!(r["voltages"].as_array().unwrap().len(), 2);
        let w: Vec<f64> = r["probes"][0]["w"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        let peak = |s: &[f64]| s.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        let n = w.len() / 5;
        assert_eq!(peak(&w[w.len() - n..]) > peak(&w[..n]), grows, "Ma/Ma_c = {ratio}");
    }
}
