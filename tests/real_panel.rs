//! A real panel, end to end: `examples/real_panel.toml`, a clamped
//! [45/-45/0/90]s carbon-fibre skin (0.3 x 0.2 m, h = 1 mm, spline basis)
//! heated by 20 K on held edges, in flow at 30 degrees, with a point-sensor
//! displacement feedback patch on the top face and a self-sensing velocity
//! feedback patch on the bottom face (MODEL.md sections 9 to 13). Each
//! analysis is checked against an independent figure:
//!
//! - the thermal resultants against the hand sum over the plies;
//! - buckling: the load factor s gives dT_cr = 20 s, which the structural
//!   modes bracket: K_e + (dT/dT_cr) Kg_cr is positive definite just below
//!   dT_cr and refused just above, and omega_1^2(dT) is concave in dT (the
//!   least eigenvalue of a pencil linear in dT), so
//!   omega_1^2(dT) / omega_1^2(0) >= 1 - dT/dT_cr, with the Rayleigh
//!   quotient of the unloaded mode as the upper bound;
//! - flutter: the search's Ma_c is the sweep's first crossing of
//!   Re lambda = 0 to the sweep's step;
//! - study: at the base values it is the single flutter run, bit for bit;
//! - response: it grows or decays as the least stable eigenvalue says, and
//!   each patch's voltage is its law applied to the computed state.
#![allow(clippy::unwrap_used)]

use aeroplate::studies::study::{Axis, Compute, Study};
use aeroplate::{AeroelasticSystem, Config, Error, ResponseSpec};

const CASE: &str = include_str!("../examples/real_panel.toml");

fn case() -> Config {
    Config::from_toml_str(CASE).unwrap()
}

fn at(c: &Config, key: &str, value: f64) -> Config {
    c.with_value(key, &format!("{value:e}")).unwrap()
}

fn system(c: &Config) -> AeroelasticSystem {
    c.validate().unwrap().system().unwrap()
}

#[test]
fn the_thermal_resultants_are_the_sum_over_the_plies() {
    // Each angle of 0, 90, 45, -45 twice: sum of c^2 = sum of s^2 = 2 per
    // half, sum of c s = 0, so N_Tx = N_Ty = 4 t dT (s1 + s2), N_Txy = 0,
    // with (s1, s2) = Q alpha in the principal axes.
    let (e1, e2, nu12, a1, a2, t, dt) = (150e9, 9e9, 0.3, -0.5e-6, 30e-6, 0.125e-3, 20.0);
    let nu21 = nu12 * e2 / e1;
    let d = 1.0 - nu12 * nu21;
    let (q11, q12, q22) = (e1 / d, nu12 * e2 / d, e2 / d);
    let (s1, s2) = (q11 * a1 + q12 * a2, q12 * a1 + q22 * a2);
    let hand = 4.0 * t * dt * (s1 + s2);
    let b = case().validate().unwrap().buckling().unwrap();
    let n = b.critical.scaled(1.0 / b.load_factor);
    assert!((n.nx / -hand - 1.0).abs() < 1e-12 && (n.ny / -hand - 1.0).abs() < 1e-12, "{n:?} vs {hand}");
    assert!(n.nxy.abs() < 1e-12 * hand, "{n:?}");
}

#[test]
fn buckling_and_the_lowest_frequency_bracket_the_critical_temperature() {
    let c = case();
    let b = c.validate().unwrap().buckling().unwrap();
    let dt_cr = 20.0 * b.load_factor;
    // The same plate at 1 K: the same dT_cr (N_T is linear in dT).
    let one = at(&c, "load.delta_t", 1.0).validate().unwrap().buckling().unwrap();
    assert!((one.load_factor / dt_cr - 1.0).abs() < 1e-9, "{} vs {dt_cr}", one.load_factor);
    // The cold plate's lowest mode, and the geometric stiffness at 20 K.
    let cold = system(&at(&c, "load.delta_t", 0.0));
    let w0 = cold.natural_modes()[0].omega;
    assert_eq!((cold.natural_modes()[0].p, cold.natural_modes()[0].q), b.mode);
    let hot = system(&c);
    let kg = hot.assembled().kg.as_ref().expect("a Kg with the load").to_dense();
    let phi = &cold.modes().phi;
    assert_eq!(phi.nrows(), kg.nrows());
    let v: Vec<f64> = (0..phi.nrows()).map(|i| phi[(i, 0)]).collect();
    let vkv: f64 = (0..v.len()).map(|i| v[i] * (0..v.len()).map(|j| kg[(i, j)] * v[j]).sum::<f64>()).sum();
    for t in [0.25, 0.5, 0.9, 0.999] {
        let w = system(&at(&c, "load.delta_t", t * dt_cr)).natural_modes()[0].omega;
        let ratio = (w / w0).powi(2);
        // Concavity below, the Rayleigh quotient of the cold mode (phi^T M phi = 1) above.
        let upper = 1.0 + t * dt_cr / 20.0 * vkv / (w0 * w0);
        println!("dT/dT_cr = {t}: omega^2 ratio {ratio:.8}, bounds [{:.8}, {upper:.8}]", 1.0 - t);
        assert!(ratio >= (1.0 - t) * (1.0 - 1e-9) && ratio <= upper * (1.0 + 1e-9), "t = {t}: {ratio}");
    }
    // Just above dT_cr the plate has buckled: refused, naming `load`.
    match at(&c, "load.delta_t", 1.001 * dt_cr).validate().unwrap().system() {
        Err(Error::InvalidParameter { key, .. }) => assert_eq!(key, "load"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_critical_mach_is_the_sweeps_first_crossing() {
    let sys = system(&case());
    let f = sys.critical_mach().unwrap();
    let mc = f.critical_mach.unwrap();
    assert!(f.spillover.as_ref().is_some_and(|s| s.stable), "{:?}", f.spillover);
    let step = 0.01;
    let machs: Vec<f64> = (0..=((mc + 0.2 - 1.5) / step) as usize).map(|k| 1.5 + k as f64 * step).collect();
    let sweep = sys.track_branches(&machs).unwrap();
    // Re lambda of the least stable branch at each Mach number; its first
    // sign change, interpolated linearly.
    let top: Vec<f64> = (0..machs.len())
        .map(|k| sweep.branches.iter().map(|b| b.values[k].re).fold(f64::NEG_INFINITY, f64::max))
        .collect();
    let k = top.iter().position(|&r| r > 0.0).expect("the sweep crosses");
    assert!(k > 0, "unstable at the first sample");
    let crossing = machs[k - 1] + step * top[k - 1] / (top[k - 1] - top[k]);
    println!("Ma_c {mc}, sweep crossing {crossing}");
    assert!((crossing - mc).abs() < step, "search {mc} vs sweep {crossing}");
    // The tracked branch that crosses is one of the coalescing pair.
    let (_, b) = sweep.first_crossing().unwrap();
    let pair = f.coalescing_modes.unwrap();
    assert!(pair.contains(&sweep.branches[b].label), "{pair:?}");
}

#[test]
fn the_study_at_the_base_values_is_the_flutter_run() {
    let model = case().validate().unwrap();
    let axes = vec![Axis::parse("load.delta_t=20").unwrap(), Axis::parse("flow.angle=30").unwrap()];
    let study = Study::new(&model, axes, Compute::Both, Some(1)).unwrap();
    let sys = model.system().unwrap();
    let point = study.point(0).outcome.unwrap();
    assert_eq!(point.flutter.unwrap(), sys.critical_mach().unwrap());
    assert_eq!(point.frequencies.unwrap(), sys.natural_modes());
    // Heating lowers Ma_c (compression softens the flutter pair); above
    // about 27 K it is below analysis.mach_min = 1.5.
    let axes = vec![Axis::parse("load.delta_t=0:25:5").unwrap()];
    let study = Study::new(&model, axes, Compute::CriticalMach, Some(1)).unwrap();
    let mach: Vec<f64> =
        (0..6).map(|i| study.point(i).outcome.unwrap().flutter.unwrap().critical_mach.unwrap()).collect();
    println!("Ma_c at 0, 5, ..., 25 K: {mach:?}");
    assert!(mach.windows(2).all(|w| w[1] < w[0]), "{mach:?}");
}

#[test]
fn the_response_follows_the_least_stable_eigenvalue() {
    let sys = system(&case());
    let m = sys.assembled();
    let (kd, kv) = (1e3, 1e-6);
    for ratio in [0.95, 1.05] {
        let mach = sys.mach_at_ratio(ratio).unwrap();
        let eta = sys.max_real_part(mach).unwrap();
        assert!(eta.signum() == (ratio - 1.0).signum(), "ratio {ratio}: max Re lambda {eta}");
        // Long enough for the least stable mode to change the amplitude by e^4.
        let duration = 4.0 / eta.abs();
        let mut spec = ResponseSpec::new(mach, duration, 4001);
        spec.probes = vec![[0.085, 0.1]];
        let r = sys.response(&spec).unwrap();
        let w = &r.probes[0].w;
        let fifth = w.len() / 5;
        let peak = |s: &[f64]| s.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        let growth = (peak(&w[w.len() - fifth..]) / peak(&w[..fifth])).ln();
        println!("Ma/Ma_c {ratio}: max Re lambda {eta}, ln(amplitude ratio) {growth} over {duration} s");
        assert!(growth.signum() == eta.signum(), "ratio {ratio}: growth {growth} vs Re lambda {eta}");
        // Each patch's voltage: V_1 = Kd w(sensor 1), the patch centre (the
        // probe); V_2 = Kv K2_2^T r_t (its own strain rate).
        let v = r.voltages.as_ref().unwrap();
        let (rt, scale) = (r.velocities.as_ref().unwrap(), peak(&v[1]));
        for (i, vt) in v[0].iter().enumerate() {
            assert!((vt - kd * w[i]).abs() <= 1e-9 * peak(&v[0]), "V1 at {i}");
        }
        for (i, vt) in v[1].iter().enumerate() {
            let law: f64 = kv * m.k2[1].iter().zip(rt).map(|(a, r)| a * r[i]).sum::<f64>();
            assert!((vt - law).abs() <= 1e-9 * scale, "V2 at {i}: {vt} vs {law}");
        }
    }
}
