//! Exact sensitivities dMa_c/dp of the critical Mach number
//! (`aeroplate::analysis::sensitivity`: the implicit function theorem at
//! the whole-space critical point) against an independent figure: central
//! differences, Richardson-extrapolated, of whole-space flutter runs of the
//! case with the parameter moved (a new validation and assembly each, the
//! spline mesh regraded to the moved patch). Measured agreement on the
//! built-in case: 3e-8 to 4.4e-7 on gains, 1.1e-7 and 2.5e-7 on the sensor
//! coordinates, 7e-8 to 2.4e-7 on the patch edges; 3e-10 to 3.5e-8 on the
//! two-patch sine case. The bar is 1e-4.
#![allow(clippy::unwrap_used)]

use aeroplate::analysis::sensitivity::flutter_sensitivities;
use aeroplate::{Config, Error};

fn mach(c: &Config) -> f64 {
    c.validate().unwrap().system().unwrap().critical_mach().unwrap().critical_mach.unwrap()
}

/// `c` with `key` moved by `h`: a scalar key, or element `i` of a pair written `key[i]`.
fn moved(c: &Config, key: &str, h: f64) -> Config {
    let json = serde_json::to_value(c).unwrap();
    let path = key.split('[').next().unwrap();
    let mut node = &json;
    for part in path.split('.') {
        node = match part.parse::<usize>() {
            Ok(n) => &node[n - 1],
            Err(_) => &node[part],
        };
    }
    if let Some(i) = key.strip_suffix(']').and_then(|k| k.split_once('[')).map(|(_, i)| i.parse::<usize>().unwrap()) {
        // A sensor that defaults to the patch centre is written at the centre.
        let centre = || {
            let table = path.strip_suffix(".sensor").unwrap();
            let side = |a: &str| {
                let t = table.split('.').fold(&json, |j, p| p.parse::<usize>().map_or(&j[p], |n| &j[n - 1]));
                (t[a][0].as_f64().unwrap() + t[a][1].as_f64().unwrap()) / 2.0
            };
            vec![side("x"), side("y")]
        };
        let mut pair: Vec<f64> = match node.as_array() {
            Some(a) => a.iter().map(|v| v.as_f64().unwrap()).collect(),
            None => centre(),
        };
        pair[i] += h;
        c.with_value(path, &format!("[{}, {}]", pair[0], pair[1])).unwrap()
    } else {
        c.with_value(key, &format!("{}", node.as_f64().unwrap_or(0.0) + h)).unwrap()
    }
}

/// Every sensitivity of `c` against the Richardson extrapolation of central
/// differences at steps h and 2h, h = `step(key)`, for the parameters
/// `differenced` (every parameter when empty); returns the worst relative
/// difference.
fn check(c: &Config, step: impl Fn(&str) -> f64, keys: &[&str], differenced: &[&str]) -> f64 {
    let model = c.validate().unwrap();
    let r = model.system().unwrap().critical_mach().unwrap();
    let s = flutter_sensitivities(&model, &r).unwrap();
    assert!(s.notes.is_empty(), "{:?}", s.notes);
    assert!(s.residual < 1e-8, "null-vector residual {:e}", s.residual);
    let mut got: Vec<&str> = s.values.keys().map(String::as_str).collect();
    got.sort_unstable();
    let mut want = keys.to_vec();
    want.sort_unstable();
    assert_eq!(got, want);
    let mut worst: f64 = 0.0;
    for (key, v) in &s.values {
        let v = v.expect("every parameter of these cases is smooth");
        if !differenced.is_empty() && !differenced.contains(&key.as_str()) {
            continue;
        }
        let h = step(key);
        let d = |h: f64| (mach(&moved(c, key, h)) - mach(&moved(c, key, -h))) / (2.0 * h);
        let fd = (4.0 * d(h) - d(2.0 * h)) / 3.0;
        let rel = (v - fd).abs() / fd.abs();
        assert!(rel < 1e-4, "{key}: exact {v:e}, differences {fd:e} (relative {rel:e})");
        eprintln!("{key}: relative difference {rel:.1e}");
        worst = worst.max(rel);
    }
    worst
}

#[test]
fn the_built_in_case_on_the_spline_basis_matches_central_differences() {
    // The paper's gains, a velocity gain, and a point sensor off the patch centre.
    let mut c = Config::default();
    c.analysis.tolerance = 1e-10;
    let c = [("control.kd", "3e5"), ("control.ka", "0.5"), ("control.kv", "20"), ("control.sensor", "[0.25, 0.15]")]
        .iter()
        .fold(c, |c, (k, v)| c.with_value(k, v).unwrap());
    let keys = [
        "control.kd",
        "control.kv",
        "control.ka",
        "control.sensor[0]",
        "control.sensor[1]",
        "patch.x[0]",
        "patch.x[1]",
        "patch.y[0]",
        "patch.y[1]",
    ];
    let step = |key: &str| match key {
        "control.kd" => 2e4,
        "control.kv" => 4.0,
        "control.ka" => 0.05,
        _ => 2e-3,
    };
    let worst = check(&c, step, &keys, &[]);
    eprintln!("worst relative difference {worst:e}");
    assert!(worst < 1e-4, "{worst:e}");
}

#[test]
fn two_patches_on_the_sine_basis_with_a_centred_and_a_strain_sensor() {
    // Patch 1 reads w at its centre (the sensor moves with the patch's
    // edges), patch 2 its own strain (its K2 moves with its edges).
    let text = "[modes]\nx = 16\ny = 8\n[analysis]\ntolerance = 1e-10\nmach_min = 10\nmach_max = 13\n\
                [[patch]]\nx = [0.1, 0.25]\ny = [0.1, 0.3]\nkd = 2e5\nkv = 5\n\
                [[patch]]\nx = [0.35, 0.5]\ny = [0.05, 0.2]\nsensor = \"patch\"\nkd = 1e7\nkv = 1000\n";
    let c = Config::from_toml_str(text).unwrap();
    let mut keys = Vec::new();
    for n in 1..=2 {
        for g in ["kd", "kv", "ka"] {
            keys.push(format!("patch.{n}.{g}"));
        }
        for e in ["x[0]", "x[1]", "y[0]", "y[1]"] {
            keys.push(format!("patch.{n}.{e}"));
        }
    }
    keys.extend(["patch.1.sensor[0]".to_string(), "patch.1.sensor[1]".to_string()]);
    let keys: Vec<&str> = keys.iter().map(String::as_str).collect();
    let step = |key: &str| match key {
        "patch.1.kd" => 2e4,
        "patch.1.kv" => 1.0,
        "patch.1.ka" => 1e-3,
        "patch.2.kd" => 1e6,
        "patch.2.kv" => 100.0,
        "patch.2.ka" => 1e-2,
        // Ma_c is strongly curved in patch 1's edges here (the central
        // difference at 5e-4 is 5e-3 off its limit): a short step.
        _ => 1e-4,
    };
    // Differenced: one parameter of each kind (every one is checked on the built-in case).
    let differenced = ["patch.1.kd", "patch.1.x[0]", "patch.1.y[1]", "patch.1.sensor[0]", "patch.2.kv", "patch.2.x[1]"];
    let worst = check(&c, step, &keys, &differenced);
    eprintln!("worst relative difference {worst:e}");
    assert!(worst < 1e-4, "{worst:e}");
}

#[test]
fn without_a_flutter_point_there_is_nothing_to_differentiate() {
    let mut c = Config::default();
    c.analysis.mach_max = 3.0;
    let model = c.validate().unwrap();
    let r = model.system().unwrap().critical_mach().unwrap();
    assert!(matches!(flutter_sensitivities(&model, &r), Err(Error::NoFlutter(_))));
    // A case without [control] has a flutter point and no design parameters.
    let c = Config { control: None, ..Default::default() };
    let model = c.validate().unwrap();
    let r = model.system().unwrap().critical_mach().unwrap();
    let s = flutter_sensitivities(&model, &r).unwrap();
    assert!(s.values.is_empty() && s.notes.len() == 1, "{s:?}");
}
