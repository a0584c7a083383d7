//! The aeroelastic time response (MODEL.md section 7) against independent
//! figures: a classical RK4 integration of the second-order equations in the
//! sine basis (no modal projection, no scaling, no matrix exponential), the
//! growth rate read off the response's peaks against the leading
//! eigenvalue's real part, energy conservation in vacuo, the static
//! deflection from a direct solve, and the impulse as the limit of short
//! pulses.

use aeroplate::{AeroelasticSystem, Config, Error, InitialState, Load, LoadShape, ResponseSpec};
use faer::prelude::*;
use faer::{Col, Mat};
use std::f64::consts::PI;

/// The paper's Section 4.3 plate with 4 x 2 sine modes, all kept (8
/// coordinates: small enough for a fine-step RK4 in well under a second).
fn plate(kd: f64, ka: f64) -> AeroelasticSystem {
    let mut cfg = Config::default();
    cfg.modes.x = Some(4);
    cfg.modes.y = Some(2);
    cfg.modes.retained = None;
    let c = cfg.control.as_mut().expect("the built-in case has a [control] table");
    c.kd = kd;
    c.ka = ka;
    cfg.validate().expect("valid case").system().expect("assembled")
}

/// Second-order equations (M + Mp) r_tt + mu Ad r_t + (K + Kp + zeta Ax) r = F q(t)
/// written as r_tt = -Kt r - Ct r_t + Ft q(t), in the sine basis.
struct SecondOrder {
    kt: Mat<f64>,
    ct: Mat<f64>,
    ft: Col<f64>,
}

impl SecondOrder {
    fn new(sys: &AeroelasticSystem, mach: f64) -> Self {
        let (m, c, k) = sys.matrices(mach).unwrap();
        let lu = m.partial_piv_lu();
        let f = Col::from_fn(sys.assembled().dof(), |i| sys.assembled().f[i]);
        SecondOrder { kt: lu.solve(&k), ct: lu.solve(&c), ft: lu.solve(&f) }
    }

    fn acceleration(&self, r: &Col<f64>, v: &Col<f64>, q: f64) -> Col<f64> {
        &self.ft * q - &self.kt * r - &self.ct * v
    }
}

/// Classical RK4 with step `h` over `steps` steps, recording (r, r_tt) every
/// `every` steps. `q(t, t_mid)` gives the load at a stage time (a
/// piecewise-constant load is evaluated at the step's midpoint so that a
/// switch on a step boundary is taken exactly).
fn rk4(
    eq: &SecondOrder,
    r0: Col<f64>,
    v0: Col<f64>,
    h: f64,
    steps: usize,
    every: usize,
    q: impl Fn(f64, f64) -> f64,
) -> Vec<(Col<f64>, Col<f64>)> {
    let (mut r, mut v) = (r0, v0);
    let mut out = vec![(r.clone(), eq.acceleration(&r, &v, q(0.0, 0.5 * h)))];
    for n in 0..steps {
        let t = n as f64 * h;
        let tm = t + 0.5 * h;
        let a1 = eq.acceleration(&r, &v, q(t, tm));
        let (r2, v2) = (&r + &v * (0.5 * h), &v + &a1 * (0.5 * h));
        let a2 = eq.acceleration(&r2, &v2, q(tm, tm));
        let (r3, v3) = (&r + &v2 * (0.5 * h), &v + &a2 * (0.5 * h));
        let a3 = eq.acceleration(&r3, &v3, q(tm, tm));
        let (r4, v4) = (&r + &v3 * h, &v + &a3 * h);
        let a4 = eq.acceleration(&r4, &v4, q(t + h, tm));
        r = &r + (&v + &v2 * 2.0 + &v3 * 2.0 + &v4) * (h / 6.0);
        v = &v + (&a1 + &a2 * 2.0 + &a3 * 2.0 + &a4) * (h / 6.0);
        if (n + 1) % every == 0 {
            // r_tt at the sample, with the load after any switch there (right-continuous).
            let a = eq.acceleration(&r, &v, q(t + h, t + 1.5 * h));
            out.push((r.clone(), a));
        }
    }
    out
}

fn dot(a: &[f64], b: &Col<f64>) -> f64 {
    a.iter().enumerate().map(|(i, x)| x * b[i]).sum()
}

/// Largest |a_k - b_k| relative to the largest |b_k|.
fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

/// The exact propagator against RK4 at a fine step, with control (Kd and Ka:
/// the non-symmetric active mass), two probes, the voltage, and each load.
/// RK4's global error scales as (omega_max h)^4: at h = 2e-6 s and
/// omega_max ~ 5.6e3 rad/s that is ~1e-8 of the response, far below 1e-6.
#[test]
fn agrees_with_rk4_to_1e6() {
    let (kd, ka) = (1.0e5, 0.2);
    let sys = plate(kd, ka);
    let mach = 5.0;
    let (duration, samples, h) = (0.04, 401, 2e-6);
    let (steps, every) = (20_000, 50);
    assert!((steps as f64 * h - duration).abs() < 1e-15 && steps / every == samples - 1);
    let probes = vec![[0.3, 0.2], [0.15, 0.1]];
    let eq = SecondOrder::new(&sys, mach);
    let nb = sys.assembled().dof();
    let i11 = sys.assembled().w_coordinate(1, 1).unwrap();
    let r0 = Col::from_fn(nb, |i| if i == i11 { 1e-3 } else { 0.0 });
    let loads = [
        None,
        Some(Load { shape: LoadShape::Step, pressure: 300.0, start: 0.01 }),
        // Switches between output samples (0.0123 and 0.0201) but on RK4 step boundaries.
        Some(Load { shape: LoadShape::Pulse { duration: 0.0078 }, pressure: -500.0, start: 0.0123 }),
        Some(Load { shape: LoadShape::Harmonic { frequency_hz: 137.0, phase: 0.4 }, pressure: 200.0, start: 0.0 }),
    ];
    let w0 = sys.assembled().sensors[0].clone();
    for load in loads {
        let mut spec = ResponseSpec::new(mach, duration, samples);
        spec.probes = probes.clone();
        spec.load = load;
        let resp = sys.response(&spec).expect("response");
        let q = |t: f64, tm: f64| match load {
            None => 0.0,
            Some(l) => match l.shape {
                LoadShape::Harmonic { .. } => l.pressure_at(t),
                _ => l.pressure_at(tm),
            },
        };
        let reference = rk4(&eq, r0.clone(), Col::zeros(nb), h, steps, every, q);
        for (p, pr) in probes.iter().zip(&resp.probes) {
            let row = sys.w_row(p[0], p[1]);
            let w_ref: Vec<f64> = reference.iter().map(|(r, _)| dot(&row, r)).collect();
            let d = rel_diff(&pr.w, &w_ref);
            println!("load {:?}, probe {p:?}: w relative difference {d:.2e}", load.map(|l| l.shape));
            assert!(d < 1e-6, "load {load:?}, probe {p:?}: relative difference {d:e}");
        }
        let v_ref: Vec<f64> = reference.iter().map(|(r, a)| kd * dot(&w0, r) - ka * dot(&w0, a)).collect();
        let v = resp.voltage.as_ref().expect("a patch gives a voltage");
        let d = rel_diff(v, &v_ref);
        println!("load {:?}: voltage relative difference {d:.2e}", load.map(|l| l.shape));
        assert!(d < 1e-6, "load {load:?}: voltage relative difference {d:e}");
        let peak = v_ref.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert!((resp.peak_voltage.expect("peak") - peak).abs() < 1e-6 * peak);
        // The recorded pressure is the load history.
        for (k, &t) in resp.time.iter().enumerate() {
            let want = load.map_or(0.0, |l| l.pressure_at(t));
            assert!((resp.pressure[k] - want).abs() < 1e-9 * 500.0, "pressure at t = {t}");
        }
    }
}

/// With a modal reduction (`modes.retained`), the response is that of the
/// Galerkin-reduced equations, from q0 = Phi^T M r0,
/// Phi^T (M + Mp) Phi q_tt + mu Phi^T Ad Phi q_t + Phi^T (K + Kp + zeta Ax) Phi q = Phi^T F q(t):
/// checked against RK4 on those equations, assembled here from the
/// sine-basis matrices and the structural modes.
#[test]
fn reduced_model_agrees_with_rk4_of_the_galerkin_equations() {
    let mut cfg = Config::default();
    (cfg.modes.x, cfg.modes.y, cfg.modes.retained) = (Some(6), Some(3), Some(8));
    let c = cfg.control.as_mut().expect("control table");
    (c.kd, c.ka) = (5.0e4, 0.1);
    let sys = cfg.validate().expect("valid").system().expect("assembled");
    let mach = 4.0;
    let phi = &sys.modes().phi;
    let (m, cm, k) = sys.matrices(mach).unwrap();
    let (mr, cr, kr) = (phi.transpose() * &m * phi, phi.transpose() * &cm * phi, phi.transpose() * &k * phi);
    let nb = sys.assembled().dof();
    let f = Col::from_fn(nb, |i| sys.assembled().f[i]);
    let lu = mr.partial_piv_lu();
    let eq = SecondOrder { kt: lu.solve(&kr), ct: lu.solve(&cr), ft: lu.solve(phi.transpose() * &f) };
    let i21 = sys.assembled().w_coordinate(2, 1).unwrap();
    let r0 = Col::from_fn(nb, |i| if i == i21 { 5e-4 } else { 0.0 });
    let q0 = phi.transpose() * (sys.assembled().m.to_dense() * &r0);
    let load = Load { shape: LoadShape::Harmonic { frequency_hz: 90.0, phase: 1.0 }, pressure: 150.0, start: 0.004 };
    // The harmonic switches on at 0.004 s, a step boundary of RK4 (h = 2e-6 s).
    let reference =
        rk4(&eq, q0, Col::zeros(8), 2e-6, 15_000, 50, |t, tm| if tm < load.start { 0.0 } else { load.pressure_at(t) });
    let mut spec = ResponseSpec::new(mach, 0.03, 301);
    spec.initial = InitialState::Mode { p: 2, q: 1, amplitude: 5e-4 };
    spec.load = Some(load);
    spec.probes = vec![[0.2, 0.13]];
    let resp = sys.response(&spec).expect("response");
    let row = sys.w_row(0.2, 0.13);
    let row_q: Vec<f64> = (0..8).map(|j| (0..nb).map(|i| row[i] * phi[(i, j)]).sum()).collect();
    let w_ref: Vec<f64> = reference.iter().map(|(q, _)| dot(&row_q, q)).collect();
    let d = rel_diff(&resp.probes[0].w, &w_ref);
    println!("reduced model: w relative difference {d:.2e}");
    assert!(d < 1e-6, "relative difference {d:e}");
    // The reported coordinates are r = Phi q.
    let r = resp.coordinates.as_ref().expect("r");
    let (q_end, _) = reference.last().expect("end");
    for i in 0..nb {
        let want: f64 = (0..8).map(|j| phi[(i, j)] * q_end[j]).sum();
        assert!((r[i][300] - want).abs() < 1e-6 * 5e-4, "r_{i}");
    }
}

/// Growth rate by least squares on ln of the positive peaks of w (each
/// refined by a parabola through three samples) over [t_from, T].
fn peak_rate(t: &[f64], w: &[f64], t_from: f64) -> f64 {
    let mut pts = Vec::new();
    for k in 1..w.len() - 1 {
        if t[k] >= t_from && w[k] > 0.0 && w[k] > w[k - 1] && w[k] >= w[k + 1] {
            let (a, b, c) = (w[k - 1], w[k], w[k + 1]);
            let den = a - 2.0 * b + c;
            let s = 0.5 * (a - c) / den;
            let dt = t[k + 1] - t[k];
            pts.push((t[k] + s * dt, b - 0.25 * (a - c) * s));
        }
    }
    assert!(pts.len() > 20, "too few peaks ({})", pts.len());
    let n = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |(sx, sy), p| (sx + p.0, sy + p.1.ln()));
    let (mx, my) = (sx / n, sy / n);
    let (sxy, sxx) =
        pts.iter().fold((0.0, 0.0), |(a, b), p| (a + (p.0 - mx) * (p.1.ln() - my), b + (p.0 - mx).powi(2)));
    sxy / sxx
}

/// Below, at and above the computed flutter point, the response from the
/// default initial state (1 mm of r_(1,1), at rest) decays or grows at the
/// rate Re(lambda) of the leading eigenvalue, once the other modes have died
/// out. Over [1 s, 2 s] every other mode has decayed by e^-10 = 5e-5 or more
/// relative to the leading one (their Re(lambda) are at least 10 1/s lower,
/// checked), which moves ln of a peak by at most ~5e-5 over a 1 s baseline:
/// the measured rate is the leading one to ~1e-4 1/s, the bound used.
#[test]
fn growth_rate_is_the_leading_eigenvalue() {
    let sys = plate(0.0, 0.0);
    let flutter = sys.critical_mach().expect("search");
    let mc = flutter.critical_mach.expect("a flutter point");
    let mut rates = Vec::new();
    for ratio in [0.98, 1.0, 1.02] {
        let mach = if ratio == 1.0 { mc } else { sys.mach_at_ratio(ratio).expect("relative Mach") };
        assert!((mach - ratio * mc).abs() < 1e-12 * mc);
        let ev = sys.eigenvalues(mach).expect("eigenvalues");
        let mut re: Vec<f64> = ev.iter().map(|z| z.re).collect();
        re.sort_by(|a, b| b.total_cmp(a));
        let (eta, gap) = (re[0], re[0] - re.iter().find(|&&x| x < re[0] - 1e-6).copied().unwrap_or(f64::MIN));
        assert!(gap > 10.0, "the leading mode must dominate: gap {gap}");
        let mut spec = ResponseSpec::new(mach, 2.0, 40_001);
        spec.coordinates = false;
        let resp = sys.response(&spec).expect("response");
        let measured = peak_rate(&resp.time, &resp.probes[0].w, 1.0);
        println!("Ma/Ma_c = {ratio}: Re(lambda) = {eta:.8}, measured {measured:.8} 1/s, diff {:.2e}", measured - eta);
        assert!((measured - eta).abs() < 1e-4, "ratio {ratio}: measured {measured}, Re(lambda) {eta}");
        rates.push(measured);
    }
    // Decays below, neither decays nor grows (|rate| < 1e-4 1/s, against 11 and
    // 19 1/s either side) at, grows above.
    assert!(rates[0] < -1.0 && rates[1].abs() < 1e-4 && rates[2] > 1.0, "{rates:?}");
}

/// In vacuo and without control the system is conservative: the energy
/// 1/2 (r_t^T M r_t + r^T K r), computed in the sine basis from the output,
/// stays constant. Each of the 4000 steps is orthogonal to rounding in the
/// scaled coordinates, so the drift is a few thousand ulps at most.
#[test]
fn energy_is_conserved_in_vacuo() {
    let sys = plate(0.0, 0.0);
    let nb = sys.assembled().dof();
    let mut spec = ResponseSpec::new(0.0, 0.4, 4001);
    spec.aerodynamics = false;
    spec.initial = InitialState::Coordinates {
        displacement: (0..nb).map(|i| 1e-3 / (1.0 + i as f64)).collect(),
        velocity: (0..nb).map(|i| if i % 3 == 0 { 0.5 } else { -0.2 }).collect(),
    };
    let resp = sys.response(&spec).expect("response");
    assert_eq!(resp.mach, None);
    let (r, v) = (resp.coordinates.as_ref().expect("r"), resp.velocities.as_ref().expect("r_t"));
    let (m, k) = (&sys.assembled().m.to_dense(), &sys.assembled().k.to_dense());
    let energy = |s: usize| {
        let rc = Col::from_fn(nb, |i| r[i][s]);
        let vc = Col::from_fn(nb, |i| v[i][s]);
        0.5 * (vc.transpose() * (m * &vc) + rc.transpose() * (k * &rc))
    };
    let e0 = energy(0);
    let drift = (0..resp.time.len()).map(|s| (energy(s) - e0).abs() / e0).fold(0.0, f64::max);
    println!("energy drift {drift:.2e} over 4000 steps");
    assert!(drift < 4000.0 * 50.0 * f64::EPSILON, "energy drift {drift:e}");
    // ... and the motion is not trivially still.
    let w = &resp.probes[0].w;
    assert!(w.iter().any(|x| x.abs() > 1e-4) && w.iter().any(|x| *x < 0.0));
}

/// The static deflection under P released into a step load P is an
/// equilibrium: the plate stays where it is. Its deflection equals a direct
/// solve of (K + Kp + zeta Ax) r = F P in the sine basis.
#[test]
fn static_deflection_is_an_equilibrium() {
    let sys = plate(1.0e5, 0.0);
    let (mach, p) = (4.0, 250.0);
    let mut spec = ResponseSpec::new(mach, 0.05, 101);
    spec.initial = InitialState::StaticPressure { pressure: p };
    spec.load = Some(Load { shape: LoadShape::Step, pressure: p, start: 0.0 });
    let resp = sys.response(&spec).expect("response");
    let (_, _, k) = sys.matrices(mach).unwrap();
    let f = Col::from_fn(sys.assembled().dof(), |i| sys.assembled().f[i] * p);
    let r = k.partial_piv_lu().solve(&f);
    let [x, y] = [0.3, 0.2];
    let w_static = dot(&sys.w_row(x, y), &r);
    assert!(w_static > 0.0);
    for w in &resp.probes[0].w {
        assert!((w - w_static).abs() < 1e-9 * w_static, "w = {w}, static {w_static}");
    }
    // The voltage holds Kd w(x0, y0) of the static deflection.
    let v_static = 1.0e5 * dot(&sys.assembled().sensors[0], &r);
    let v = resp.voltage.expect("voltage");
    assert!(v.iter().all(|x| (x - v_static).abs() < 1e-8 * v_static.abs()));
}

/// An impulse I is the limit of pulses P = I / tau as tau -> 0: after the
/// pulse, the pulse response at t + tau/2 differs from the impulse response
/// at t by O(tau^2) (the midpoint rule), so halving tau quarters the gap.
#[test]
fn impulse_is_the_limit_of_short_pulses() {
    let sys = plate(0.0, 0.0);
    let (mach, imp) = (4.0, 0.02);
    let mut gaps = Vec::new();
    for tau in [4e-5, 2e-5] {
        let duration = 0.02;
        let mut spec = ResponseSpec::new(mach, duration, 201);
        spec.initial = InitialState::Impulse { impulse: imp };
        let a = sys.response(&spec).expect("impulse");
        // The pulse record is shifted by tau/2: samples at tau/2 + k dt.
        let mut spec = ResponseSpec::new(mach, duration + 0.5 * tau, 2);
        spec.initial = InitialState::Mode { p: 1, q: 1, amplitude: 0.0 };
        spec.load = Some(Load { shape: LoadShape::Pulse { duration: tau }, pressure: imp / tau, start: 0.0 });
        let mut b = Vec::new();
        for k in 0..a.time.len() {
            let t = a.time[k] + 0.5 * tau;
            spec.duration = t.max(1e-12);
            let wk = if k == 0 { 0.0 } else { *sys.response(&spec).expect("pulse").probes[0].w.last().expect("w") };
            b.push(wk);
        }
        gaps.push(rel_diff(&b[1..], &a.probes[0].w[1..]));
    }
    println!("impulse vs pulse gaps {gaps:?}");
    let order = (gaps[0] / gaps[1]).log2();
    assert!((order - 2.0).abs() < 0.2, "convergence order {order}, gaps {gaps:?}");
    assert!(gaps[1] < 1e-3, "{gaps:?}");
}

/// A harmonic load well away from resonance settles into the steady state
/// whose amplitude is |H(i Omega)| P, with H(s) = w_row (s^2 M + s C + K)^-1 F
/// solved directly in the sine basis (complex arithmetic).
#[test]
fn harmonic_load_reaches_the_frequency_response() {
    let sys = plate(0.0, 0.0);
    let (mach, p, f_hz) = (4.0, 100.0, 60.0);
    let mut spec = ResponseSpec::new(mach, 1.5, 30_001);
    spec.initial = InitialState::Mode { p: 1, q: 1, amplitude: 0.0 };
    spec.load = Some(Load { shape: LoadShape::Harmonic { frequency_hz: f_hz, phase: 0.0 }, pressure: p, start: 0.0 });
    spec.coordinates = false;
    let resp = sys.response(&spec).expect("response");
    let (m, c, k) = sys.matrices(mach).unwrap();
    let om = 2.0 * PI * f_hz;
    let nb = sys.assembled().dof();
    // Real 2n x 2n form of (K - om^2 M + i om C) (x + i y) = F.
    let a = Mat::from_fn(2 * nb, 2 * nb, |i, j| {
        let (bi, bj) = (i % nb, j % nb);
        let re = k[(bi, bj)] - om * om * m[(bi, bj)];
        let im = om * c[(bi, bj)];
        match (i < nb, j < nb) {
            (true, true) | (false, false) => re,
            (true, false) => -im,
            (false, true) => im,
        }
    });
    let rhs = Col::from_fn(2 * nb, |i| if i < nb { sys.assembled().f[i] * p } else { 0.0 });
    let x = a.partial_piv_lu().solve(&rhs);
    let row = sys.w_row(0.3, 0.2);
    let (wr, wi) = ((0..nb).map(|i| row[i] * x[i]).sum::<f64>(), (0..nb).map(|i| row[i] * x[nb + i]).sum::<f64>());
    let amp = wr.hypot(wi);
    // The last 0.2 s: 12 periods of the load.
    let w = &resp.probes[0].w;
    let tail = &w[w.len() - 4001..];
    let max = tail.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    // Two allowances, both computed: the free transient left after 1.3 s
    // (it starts at the size of the forced motion; e^(Re lambda_max 1.3 s)
    // with a factor 10 for the ratio of modal amplitudes), and sampling a
    // sine's crest with step dt, which reads it low by up to 1 - cos(Omega dt / 2).
    let leading = sys.max_real_part(mach).expect("eigen");
    let transient = 10.0 * (leading * 1.3).exp();
    let dt = resp.time[1] - resp.time[0];
    let sampling = 1.0 - (0.5 * om * dt).cos();
    println!("steady amplitude {amp:e}, measured {max:e}, transient {transient:e}, sampling {sampling:e}");
    assert!((max - amp).abs() < (sampling + transient) * amp, "measured {max}, expected {amp}");
}

/// Bad input is a clear error naming the field, from the core.
#[test]
fn refuses_bad_input() {
    let sys = plate(0.0, 0.0);
    let key = |spec: &ResponseSpec| -> String {
        match sys.response(spec) {
            Err(e @ Error::InvalidParameter { .. }) => e.key().expect("key").to_string(),
            other => panic!("expected an input error, got {other:?}"),
        }
    };
    let base = ResponseSpec::new(3.0, 0.1, 101);
    let with = |f: &dyn Fn(&mut ResponseSpec)| {
        let mut s = base.clone();
        f(&mut s);
        s
    };
    assert_eq!(key(&with(&|s| s.probes = vec![[0.7, 0.1]])), "probe");
    assert_eq!(key(&with(&|s| s.probes = vec![[0.1, -0.01]])), "probe");
    assert_eq!(key(&with(&|s| s.probes = vec![[f64::NAN, 0.1]])), "probe");
    assert_eq!(key(&with(&|s| s.duration = 0.0)), "duration");
    assert_eq!(key(&with(&|s| s.duration = -1.0)), "duration");
    assert_eq!(key(&with(&|s| s.duration = f64::INFINITY)), "duration");
    assert_eq!(key(&with(&|s| s.samples = 1)), "samples");
    assert_eq!(key(&with(&|s| s.samples = 100_000_000)), "samples");
    assert_eq!(key(&with(&|s| s.mach = 0.9)), "mach");
    assert_eq!(key(&with(&|s| s.mach = f64::NAN)), "mach");
    let step = |pressure: f64, start: f64| Some(Load { shape: LoadShape::Step, pressure, start });
    assert_eq!(key(&with(&|s| s.load = step(f64::NAN, 0.0))), "load.pressure");
    assert_eq!(key(&with(&|s| s.load = step(1.0, -0.1))), "load.start");
    let pulse = Some(Load { shape: LoadShape::Pulse { duration: 0.0 }, pressure: 1.0, start: 0.0 });
    assert_eq!(key(&with(&|s| s.load = pulse)), "load.duration");
    let harm = Some(Load { shape: LoadShape::Harmonic { frequency_hz: -5.0, phase: 0.0 }, pressure: 1.0, start: 0.0 });
    assert_eq!(key(&with(&|s| s.load = harm)), "load.frequency_hz");
    assert_eq!(key(&with(&|s| s.initial = InitialState::Mode { p: 9, q: 1, amplitude: 1e-3 })), "initial.mode");
    assert_eq!(key(&with(&|s| s.initial = InitialState::Mode { p: 0, q: 1, amplitude: 1e-3 })), "initial.mode");
    let short = InitialState::Coordinates { displacement: vec![0.0; 3], velocity: vec![0.0; 8] };
    assert_eq!(key(&with(&|s| s.initial = short.clone())), "initial.displacement");
    assert_eq!(key(&with(&|s| s.initial = InitialState::Impulse { impulse: f64::NAN })), "initial.impulse");
    // The error names the probe off the plate.
    let e = sys.response(&with(&|s| s.probes = vec![[0.7, 0.1]])).unwrap_err();
    assert_eq!(e.parts().map(|p| (p.0, p.1)), Some(("probe", "(0.7, 0.1)")), "{e}");
    // Far above the flutter point a long record overflows: an error, not NaN.
    let mut spec = ResponseSpec::new(20.0, 200.0, 11);
    spec.coordinates = false;
    match sys.response(&spec) {
        // The propagator exp(A t) of the record's step overflows first, or the state does.
        Err(Error::Overflow { what, value, .. }) => {
            assert!(what == "the matrix exponential" || (what == "the response" && value <= 200.0), "{what}");
            assert!(value > 0.0);
        }
        other => panic!("expected an overflow error, got {other:?}"),
    }
    assert_eq!(sys.mach_at_ratio(-1.0).unwrap_err().key(), Some("mach_ratio"));
}
