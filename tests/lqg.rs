//! LQG control (`control.kind = "lqg"`, `aeroplate::system::lqg`) against
//! independent figures:
//! - the separation principle: the design model joined with its compensator
//!   at the design Mach number has the eigenvalues of A - B K and of
//!   A - L C (computed here from the design's parts);
//! - both Riccati equations' residuals, formed here;
//! - the joined whole-space operators: the critical point refined on them
//!   equals the search on every structural mode joined with the same
//!   compensator (an exact change of basis);
//! - the compensator's order, its design model and Mach number in the result;
//! - the inputs refused, each naming its key.
#![allow(clippy::unwrap_used)]

use aeroplate::linalg::eigen::real_eigen;
use aeroplate::system::lqg::design;
use aeroplate::{Config, Error};
use faer::prelude::*;
use faer::{c64, Mat};

/// The built-in case with an LQG controller on `modes` design modes, on the
/// sine basis of 8 x 4 terms (all 32 modes kept unless `retained`).
fn sine_case(modes: usize, retained: Option<usize>) -> Config {
    let mut c = Config::default()
        .with_value("discretization.kind", "\"sine\"")
        .unwrap()
        .with_value("modes.x", "8")
        .unwrap()
        .with_value("modes.y", "4")
        .unwrap()
        .with_value("control.kd", "0")
        .unwrap()
        .with_value("control.ka", "0")
        .unwrap()
        .with_value("control.kind", "\"lqg\"")
        .unwrap()
        .with_value("control.lqg.modes", &modes.to_string())
        .unwrap();
    c = c.with_value("modes.retained", &retained.unwrap_or(32).to_string()).unwrap();
    c
}

/// Each of `a` matched to its nearest in `b` (both the same length): the
/// largest distance relative to the largest modulus.
fn spectral_distance(mut a: Vec<c64>, mut b: Vec<c64>) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = a.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let mut worst = 0.0f64;
    while let Some(z) = a.pop() {
        let (k, d) = b.iter().enumerate().map(|(k, w)| (k, (z - w).norm())).min_by(|x, y| x.1.total_cmp(&y.1)).unwrap();
        worst = worst.max(d / scale);
        b.swap_remove(k);
    }
    worst
}

fn eig(a: &Mat<f64>) -> Vec<c64> {
    real_eigen(a.as_ref(), false).unwrap().0
}

#[test]
fn the_closed_design_model_has_the_regulator_and_estimator_eigenvalues() {
    let model = sine_case(4, None).validate().unwrap();
    let sys = model.system().unwrap();
    let lqg = *model.lqg().unwrap();
    let d = design(&sys, &lqg).unwrap();
    // The design model itself, joined with its compensator at the design Mach number.
    let small = sys.truncated(4).unwrap();
    let small = aeroplate::Model::clone(small.model()).with_compensator(std::sync::Arc::new(d.compensator.clone()));
    let small = small.system().unwrap().truncated(4).unwrap();
    let joined = small.closed_loop_matrix(d.compensator.design_mach);
    assert_eq!(joined.nrows(), 16);
    let mut parts = eig(&(&d.a - &d.b * &d.regulator.gain));
    parts.extend(eig(&(&d.a - &d.estimator_gain * &d.c)));
    let dist = spectral_distance(eig(&joined), parts);
    eprintln!("separation principle: {dist:e}");
    assert!(dist < 1e-8, "separation principle: {dist:e}");
}

#[test]
fn both_riccati_equations_hold() {
    let model = sine_case(4, None).validate().unwrap();
    let sys = model.system().unwrap();
    let d = design(&sys, model.lqg().unwrap()).unwrap();
    let rinv = Mat::from_fn(1, 1, |_, _| 1.0 / d.r[(0, 0)]);
    let x = &d.regulator.x;
    let res = d.a.transpose() * x + x * &d.a - x * &d.b * &rinv * d.b.transpose() * x + &d.q;
    let scale = (d.a.transpose() * x).norm_l2() + d.q.norm_l2();
    eprintln!("regulator residual {:e}", res.norm_l2() / scale);
    assert!(res.norm_l2() / scale < 1e-10, "regulator residual {:e}", res.norm_l2() / scale);
    let vinv = Mat::from_fn(1, 1, |_, _| 1.0 / d.v[(0, 0)]);
    let p = &d.estimator.x;
    let res = &d.a * p + p * d.a.transpose() - p * d.c.transpose() * &vinv * &d.c * p + &d.w;
    let scale = (&d.a * p).norm_l2() + d.w.norm_l2();
    eprintln!("estimator residual {:e}", res.norm_l2() / scale);
    assert!(res.norm_l2() / scale < 1e-10, "estimator residual {:e}", res.norm_l2() / scale);
    // The regulator and the estimator are stable.
    assert!(eig(&(&d.a - &d.b * &d.regulator.gain)).iter().all(|z| z.re < 0.0));
    assert!(eig(&(&d.a - &d.estimator_gain * &d.c)).iter().all(|z| z.re < 0.0));
}

#[test]
fn the_joined_whole_space_point_is_the_search_on_every_mode() {
    // One compensator (designed on the full system's 4 lowest modes), joined
    // to the 12-mode reduction refined in the whole space and to all 32 modes.
    let all = sine_case(4, None).validate().unwrap();
    let sys = all.system().unwrap();
    let comp = sys.model().compensator().unwrap().clone();
    let full = sys.critical_mach().unwrap();
    assert!(full.modal_mach.is_none(), "every mode kept: nothing to refine");
    let reduced = sine_case(4, Some(12)).validate().unwrap().with_compensator(comp.clone());
    let r = reduced.system().unwrap().critical_mach().unwrap();
    let (m_full, m_ref) = (full.critical_mach.unwrap(), r.critical_mach.unwrap());
    eprintln!(
        "all modes {m_full}, 12 refined {m_ref} (from {:?}): {:e}",
        r.modal_mach,
        (m_full - m_ref).abs() / m_full
    );
    assert!(r.modal_mach.is_some(), "the 12-mode reduction is refined in the whole space: {r:?}");
    assert!((m_full - m_ref).abs() < 2e-6 * m_full, "all modes {m_full} vs refined {m_ref}");
    let c = full.controller.unwrap();
    assert_eq!((c.order, c.design_modes), (8, 4));
    assert_eq!(c.design_mach, comp.design_mach);
}

#[test]
fn bad_lqg_inputs_are_named() {
    let key = |c: Config| match c.validate().and_then(|m| m.system()) {
        Err(e) => e.key().unwrap_or_default().to_string(),
        Ok(_) => "accepted".to_string(),
    };
    let base = sine_case(4, None);
    assert_eq!(key(base.with_value("control.kd", "1e5").unwrap()), "control.kd");
    assert_eq!(key(base.with_value("control.lqg.modes", "0").unwrap()), "control.lqg.modes");
    assert_eq!(key(base.with_value("control.lqg.modes", "40").unwrap()), "control.lqg.modes");
    assert_eq!(key(base.with_value("control.lqg.mach", "0.8").unwrap()), "control.lqg.mach");
    assert_eq!(key(base.with_value("control.lqg.control_weight", "0").unwrap()), "control.lqg.control_weight");
    assert_eq!(key(base.with_value("control.lqg.sensor_noise", "-1").unwrap()), "control.lqg.sensor_noise");
    let stat = Config::default().with_value("control.lqg.modes", "4").unwrap();
    assert_eq!(key(stat), "control.lqg");
    // The analyses that do not take an LQG compensator say so, naming control.kind.
    let model = base.validate().unwrap();
    let sys = model.system().unwrap();
    assert_eq!(aeroplate::system::nonlinear::NonlinearSystem::new(&model).unwrap_err().key(), Some("control.kind"));
    let r = sys.critical_mach().unwrap().with_sensitivities(&model).unwrap();
    assert!(r.sensitivities.unwrap().is_empty() && r.sensitivity_notes[0].contains("lqg"));
    let mut design = base.clone();
    design.design = Some(aeroplate::input::config::DesignConfig::new(
        [("patch.x".to_string(), [0.15, 0.45])].into_iter().collect(),
    ));
    let e = aeroplate::studies::design::design(&design.validate().unwrap()).unwrap_err();
    assert_eq!(e.key(), Some("control.kind"));
    let e: Error = sine_case(4, None)
        .with_value("control.lqg.modes", "33")
        .unwrap()
        .validate()
        .and_then(|m| m.system())
        .unwrap_err();
    assert!(e.to_string().contains("modes"), "{e}");
}

#[test]
fn the_closed_loop_response_matches_a_second_integrator() {
    // The exact propagator of the joined system against DOP853 on the
    // physical equations M r_tt + C r_t + K r + K2 V = 0, V = C_c x,
    // x_t = A_c x + B_c S^T r, built here from the matrices and the
    // compensator, from r_(1,1)(0) = 1 mm at rest, Mach 8 (below Ma_c).
    use aeroplate::linalg::ode::{integrate853, Tolerances};
    use aeroplate::{InitialState, ResponseSpec};
    let model = sine_case(8, None).validate().unwrap();
    let sys = model.system().unwrap();
    let comp = sys.model().compensator().unwrap().clone();
    let (mach, duration) = (8.0, 0.02);
    let mut spec = ResponseSpec::new(mach, duration, 3);
    spec.initial = InitialState::Mode { p: 1, q: 1, amplitude: 1e-3 };
    let resp = sys.response(&spec).unwrap();
    let (m, c, k) = sys.matrices(mach).unwrap();
    let mats = sys.assembled();
    let n = m.nrows();
    let nc = comp.order();
    let minv = m.partial_piv_lu().solve(Mat::<f64>::identity(m.nrows(), m.nrows()));
    let (k2, s) = (&mats.k2[0], &mats.sensors[0]);
    let rhs = |_t: f64, y: &[f64], dy: &mut [f64]| {
        let (r, rt, x) = (&y[..n], &y[n..2 * n], &y[2 * n..]);
        let v: f64 = (0..nc).map(|j| comp.c[(0, j)] * x[j]).sum();
        let reading: f64 = (0..n).map(|i| s[i] * r[i]).sum();
        let force: Vec<f64> =
            (0..n).map(|i| -(0..n).map(|j| c[(i, j)] * rt[j] + k[(i, j)] * r[j]).sum::<f64>() - k2[i] * v).collect();
        for i in 0..n {
            dy[i] = rt[i];
            dy[n + i] = (0..n).map(|j| minv[(i, j)] * force[j]).sum();
        }
        for i in 0..nc {
            dy[2 * n + i] = (0..nc).map(|j| comp.a[(i, j)] * x[j]).sum::<f64>() + comp.b[(i, 0)] * reading;
        }
    };
    let mut y0 = vec![0.0; 2 * n + nc];
    y0[mats.w_coordinate(1, 1).unwrap()] = 1e-3;
    let tol = Tolerances { rtol: 1e-11, atol: 1e-16, h_max: 1e-5, max_steps: 10_000_000 };
    let w_row = sys.w_row(0.3, 0.2);
    let peak = resp.probes[0].w.iter().fold(0.0f64, |a, w| a.max(w.abs()));
    let vpeak = resp.peak_voltage.unwrap();
    let mut worst = (0.0f64, 0.0f64);
    for (sample, &t) in resp.time.iter().enumerate().skip(1) {
        let (_, y, _) = integrate853(rhs, 0.0, &y0, t, tol, |_| true).unwrap();
        let w: f64 = (0..n).map(|i| w_row[i] * y[i]).sum();
        let v: f64 = (0..nc).map(|j| comp.c[(0, j)] * y[2 * n + j]).sum();
        worst.0 = worst.0.max((w - resp.probes[0].w[sample]).abs() / peak);
        worst.1 = worst.1.max((v - resp.voltage.as_ref().unwrap()[sample]).abs() / vpeak);
    }
    eprintln!("closed-loop response against DOP853: w {:e}, voltage {:e}", worst.0, worst.1);
    assert!(worst.0 < 1e-7 && worst.1 < 1e-7, "{worst:?}");
    assert!(vpeak > 0.0);
}

#[test]
fn a_closed_loop_sweep_tracks_its_structural_branches_through_the_flutter_point() {
    let model = sine_case(8, None).validate().unwrap();
    let sys = model.system().unwrap();
    let mc = sys.critical_mach().unwrap().critical_mach.unwrap();
    let machs: Vec<f64> = (0..=40).map(|k| 6.0 + 0.1 * k as f64).collect();
    let sweep = sys.track_branches(&machs).unwrap();
    assert_eq!(sweep.branches.len(), 32);
    // Every tracked value is an eigenvalue of the closed loop at its Mach number.
    for (k, &m) in machs.iter().enumerate() {
        let all = sys.eigenvalues(m).unwrap();
        assert_eq!(all.len(), 64 + 16);
        for b in &sweep.branches {
            let z = b.values[k];
            let d = all.iter().map(|w| (z - w).norm()).fold(f64::INFINITY, f64::min);
            assert!(d <= 1e-12 * z.norm().max(1.0), "branch {} at Ma {m}: {d:e}", b.start_mode);
        }
    }
    // One branch turns unstable between the samples around Ma_c and stays so.
    let k = machs.iter().position(|&m| m > mc).unwrap();
    let growth = |b: &aeroplate::analysis::tracking::Branch, i: usize| b.values[i].re;
    let unstable: Vec<_> = sweep.branches.iter().filter(|b| growth(b, k) > 0.0).collect();
    assert_eq!(unstable.len(), 1, "Ma_c {mc}");
    assert!(growth(unstable[0], k - 1) < 0.0 && growth(unstable[0], machs.len() - 1) > 0.0);
    eprintln!(
        "LQG sweep: branch {:?} crosses between Ma {} and {} (Ma_c {mc})",
        unstable[0].label,
        machs[k - 1],
        machs[k]
    );
}
