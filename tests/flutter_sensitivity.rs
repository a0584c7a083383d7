//! Exact sensitivities dMa_c/dp of the critical Mach number
//! (`aeroplate::analysis::sensitivity`) against central differences of
//! whole-space flutter runs.
#![allow(clippy::unwrap_used)]

use aeroplate::analysis::sensitivity::flutter_sensitivities;
use aeroplate::Config;

fn mach(c: &Config) -> f64 {
    c.validate().unwrap().system().unwrap().critical_mach().unwrap().critical_mach.unwrap()
}

/// A set key of `c` moved by `h`: a scalar key, or element `i` of a pair written `key[i]`.
fn moved(c: &Config, key: &str, base: &serde_json::Value, h: f64) -> Config {
    if let Some((k, i)) = key.strip_suffix(']').and_then(|k| k.split_once('[')) {
        let i: usize = i.parse().unwrap();
        let mut pair: Vec<f64> = base.as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        pair[i] += h;
        c.with_value(k, &format!("[{}, {}]", pair[0], pair[1])).unwrap()
    } else {
        c.with_value(key, &format!("{}", base.as_f64().unwrap_or(0.0) + h)).unwrap()
    }
}

#[test]
fn explore() {
    let mut c = Config::default();
    c.analysis.tolerance = 1e-10;
    let c = c.with_value("control.kd", "3e5").unwrap().with_value("control.ka", "0.5").unwrap()
        .with_value("control.sensor", "[0.25, 0.15]").unwrap();
    let model = c.validate().unwrap();
    let r = model.system().unwrap().critical_mach().unwrap();
    let s = flutter_sensitivities(&model, &r).unwrap();
    println!("Ma_c {} residual {:e} rate {}", r.critical_mach.unwrap(), s.residual, s.crossing_rate);
    println!("{:?}", s.notes);
    let json = serde_json::to_value(&c).unwrap();
    for (key, v) in &s.values {
        let v = v.unwrap();
        let base = key.split('[').next().unwrap().split('.').fold(&json, |j, part| &j[part]);
        let h = match key.as_str() { "control.kd" => 2e4, "control.ka" => 0.05, "control.kv" => 5.0, _ => 2e-3 };
        let (p1, m1) = (mach(&moved(&c, key, base, h)), mach(&moved(&c, key, base, -h)));
        let (p2, m2) = (mach(&moved(&c, key, base, 2.0 * h)), mach(&moved(&c, key, base, -2.0 * h)));
        let d1 = (p1 - m1) / (2.0 * h);
        let d2 = (p2 - m2) / (4.0 * h);
        let fd = (4.0 * d1 - d2) / 3.0;
        println!("{key}: exact {v:.8e} fd {fd:.8e} (d1 {d1:.6e}) rel {:.2e}", (v - fd).abs() / fd.abs().max(1e-300));
    }
}
