//! `[discretization] kind = "auto"`: the basis a case needs, converged.
//! A case with a patch goes to the spline basis, grown until its reported
//! relative error in Ma_c is at most 1e-5 (`AUTO_TARGET`); a plain SSSS
//! plate stays on the sine basis, whose modes are exact there.
//!
//! Reference for the built-in case: Ma_c = 7.907000 +- 0.000001, the limit
//! of the whole-space spline values on scaled meshes of 12 ... 96 spans
//! (7.9076480, 7.9072532, 7.9071417, 7.9070938, 7.9070682, 7.9070527,
//! 7.9070349; triples from 24 spans up fit orders 1.41-1.45 and limits
//! 7.906999-7.907001; docs/spline.md, "Convergence of the critical Mach
//! number"), inside both sine extrapolations (7.9124 +- 0.0152 on 48 x 16,
//! 7.9102 +- 0.0078 on 72 x 24).
#![allow(clippy::unwrap_used)]

use aeroplate::input::discretization::{Kind, AUTO_TARGET};
use aeroplate::studies::convergence::critical_mach_to_target;
use aeroplate::{Config, FlutterStatus};

const CONVERGED: f64 = 7.907000;
const CONVERGED_ERROR: f64 = 1e-6;

fn auto() -> Config {
    let mut c = Config::default();
    c.discretization.kind = Kind::Auto;
    c
}

#[test]
fn a_patch_case_runs_on_the_spline_basis_to_a_relative_error_of_1e5() {
    let model = auto().validate().unwrap();
    assert_eq!(model.discretization().name(), "spline");
    assert_eq!(model.config().discretization.kind, Kind::Auto, "the case as given: a changed copy chooses again");
    assert_eq!(model.target().map(|t| t.relative_error), Some(AUTO_TARGET));
    let (r, conv) = critical_mach_to_target(&model).unwrap();
    assert_eq!(r.status, FlutterStatus::Flutter);
    let e = conv.extrapolation.unwrap();
    assert!(e.error <= AUTO_TARGET * e.limit, "reported {} +- {}", e.limit, e.error);
    assert!(conv.aligned, "grown to scaled meshes");
    assert!(e.order.is_some());
    // The bar covers the converged value, and the value is not far inside
    // it by luck: the requested level itself is within 2e-5 of it.
    assert!((e.limit - CONVERGED).abs() <= e.error + CONVERGED_ERROR, "{} +- {} vs {CONVERGED}", e.limit, e.error);
    let v = r.critical_mach.unwrap();
    assert!((v - CONVERGED).abs() < 2e-5 * CONVERGED, "{v}");
    assert!(r.modal_mach.is_some(), "refined in the whole space");
}

#[test]
fn a_plain_plate_stays_on_the_sine_basis_and_other_cases_go_to_the_spline() {
    let mut c = auto();
    c.patch = None;
    c.control = None;
    let m = c.validate().unwrap();
    assert_eq!(m.discretization().name(), "sine");
    assert!(m.target().is_none(), "no target is implied without a patch");
    // Clamped edges: the sine basis cannot carry them.
    c.plate.edges = "CCCC".into();
    let m = c.validate().unwrap();
    assert_eq!(m.discretization().name(), "spline");
    assert!(m.target().is_none());
    // Bending-twist coupling (D16, D26 != 0, [45/-45]s): the sine basis
    // cannot meet the free-moment condition of its S edges, so auto takes
    // the spline; a cross-ply (D16 = D26 = 0) stays on the sine basis.
    let stack = |angles: &[f64]| skin(0.6, 0.4, angles, 0.0).validate().unwrap();
    let angle = stack(&[45.0, -45.0, -45.0, 45.0]);
    assert!(angle.laminate().bending_twist_measure() > 0.1);
    assert_eq!(angle.discretization().name(), "spline");
    assert_eq!(stack(&[0.0, 90.0, 90.0, 0.0]).discretization().name(), "sine");
    // A spline key says which basis is meant.
    let mut c = auto();
    c.patch = None;
    c.control = None;
    c.discretization.spans = Some(8);
    assert_eq!(c.validate().unwrap().discretization().name(), "spline");
    // The user's own target wins.
    let mut c = auto();
    c.modes.target = Some(aeroplate::input::config::ConvergenceTarget { relative_error: 1e-3 });
    assert_eq!(c.validate().unwrap().target().unwrap().relative_error, 1e-3);
    // The default is auto: the built-in case (a patch) is on the spline basis.
    assert_eq!(Config::default().validate().unwrap().discretization().name(), "spline");
    // The sine basis' size asks for the sine basis, patch or not.
    let mut c = auto();
    (c.modes.x, c.modes.y) = (Some(12), Some(4));
    let m = c.validate().unwrap();
    assert_eq!(m.discretization().name(), "sine");
    assert!(m.target().is_none(), "no spline target on the sine basis");
    // ... unless a spline key says otherwise: then the sine size is an error naming it.
    c.discretization.spans = Some(8);
    let err = c.validate().unwrap_err();
    assert_eq!(err.key(), Some("modes.x"), "{err}");
    // On clamped edges, modes.x under auto asks for the sine basis, which refuses them by name.
    let mut c = auto();
    c.discretization.spans = None;
    c.modes.x = Some(12);
    c.plate.edges = "CCCC".into();
    let err = c.validate().unwrap_err();
    assert_eq!(err.parts().map(|p| (p.0, p.1)), Some(("plate.edges", "\"CCCC\"")), "{err}");
}

#[test]
fn every_patch_preset_reports_a_relative_error_of_1e5_by_default_or_its_spillover() {
    // Each gain set of the presets with a patch (Figs. 5-15), on the
    // default basis (auto: the spline, grown to AUTO_TARGET). The
    // displacement-feedback sets flutter with a reported relative error
    // <= 1e-5 (measured 6.2e-6 to 6.3e-6); the acceleration-feedback sets
    // (Ka = 0.3, 0.5) spill over in vacuo on the converged space (mode
    // (7,3) near 1890 Hz, docs/patches.md), which the result says.
    use aeroplate::input::presets::{all, Figure};
    let mut seen = Vec::new();
    for p in all().into_iter().filter(|p| p.config.patch.is_some()) {
        let series = match &p.figure {
            Figure::Sweep { series, .. } | Figure::Response { series, .. } | Figure::Frequencies { series, .. } => {
                series.clone()
            }
            Figure::Study { .. } => Vec::new(),
        };
        for s in series {
            if seen.contains(&s.set) {
                continue;
            }
            seen.push(s.set.clone());
            let model = s.apply(&p.config).unwrap().validate().unwrap();
            assert_eq!(model.discretization().name(), "spline", "{}: {}", p.name, s.label);
            assert_eq!(model.target().map(|t| t.relative_error), Some(AUTO_TARGET));
            let (r, conv) = critical_mach_to_target(&model).unwrap();
            let ka = s.set.iter().find(|(k, _)| k == "control.ka").map_or(0.0, |(_, v)| v.parse().unwrap());
            if ka == 0.0 {
                assert_eq!(r.status, FlutterStatus::Flutter, "{}: {}", p.name, s.label);
                let e = conv.extrapolation.unwrap();
                assert!(e.error <= AUTO_TARGET * e.limit, "{}: {}: {} +- {}", p.name, s.label, e.limit, e.error);
            } else {
                let sp = r.spillover.expect("a spillover check with gains");
                assert!(!sp.stable, "{}: {}: {sp:?}", p.name, s.label);
            }
        }
    }
    assert_eq!(seen.len(), 6, "{seen:?}");
}

#[test]
fn a_study_of_the_default_case_gives_its_frequencies_on_the_grown_spline() {
    // `--compute both` with convergence: the frequencies come from the
    // discretization the flutter result was grown to (48 spans here), the
    // same as that space's own natural modes.
    use aeroplate::studies::study::{Axis, Compute, Study, StudyPoint};
    let axes = vec![Axis::parse("control.kd=0").unwrap()];
    let study = Study::new(&Config::default().validate().unwrap(), axes, Compute::Both, Some(1))
        .unwrap()
        .with_convergence(true);
    let seen = std::sync::Mutex::new(Vec::<StudyPoint>::new());
    study.run(|p| seen.lock().unwrap().push(p)).unwrap();
    let point = seen.into_inner().unwrap().pop().unwrap();
    let result = point.outcome.as_ref().expect("the point runs");
    assert_eq!(result.flutter.as_ref().unwrap().modes, (62, 62));
    let mut grown = Config::default();
    grown.discretization.kind = Kind::Spline;
    grown.discretization.spans = Some(48);
    let expected = grown.validate().unwrap().system().unwrap().natural_modes();
    let got = result.frequencies.as_ref().unwrap();
    assert_eq!(got.len(), expected.len());
    for (g, e) in got.iter().zip(&expected) {
        assert_eq!(g.omega, e.omega);
    }
}

/// An undamped a x b SSSS skin of T300/5208 plies at `angles`, 2 mm thick in all.
fn skin(a: f64, b: f64, angles: &[f64], flow_angle: f64) -> Config {
    let mut t = format!(
        "[plate]\nlength = {a}\nwidth = {b}\n[flow]\naerodynamic_damping = false\nangle = {flow_angle}\n\
         [analysis]\nmach_max = 60.0\n[materials.cf]\nkind = \"orthotropic\"\ndensity = 1600.0\ne1 = 181e9\n\
         e2 = 10.3e9\ng12 = 7.17e9\nnu12 = 0.28\ng13 = 7.17e9\ng23 = 3.5e9\n"
    );
    let h = 0.002 / angles.len() as f64;
    for a in angles {
        t.push_str(&format!("[[layer]]\nthickness = {h}\nangle = {a}\nmaterial = \"cf\"\n"));
    }
    Config::from_toml_str(&t).unwrap()
}

/// An undamped aluminium plate a x b x `h`, the flow at `flow_angle`.
fn aluminium(a: f64, b: f64, h: f64, flow_angle: f64) -> Config {
    let t = format!(
        "[plate]\nlength = {a}\nwidth = {b}\n[flow]\naerodynamic_damping = false\nangle = {flow_angle}\n\
         [analysis]\nmach_max = 60.0\n[materials.al]\nkind = \"isotropic\"\nyoungs_modulus = 70e9\n\
         poisson_ratio = 0.3\ndensity = 2700.0\n[[layer]]\nthickness = {h}\nmaterial = \"al\"\n"
    );
    Config::from_toml_str(&t).unwrap()
}

#[test]
fn plain_plates_meet_a_converged_peer_code_inside_their_bar() {
    // lambda_cr = zeta a^3 / D11 of undamped plain plates by a peer code
    // (Bardell functions converged to 30 x 30, rotary inertia removed),
    // against the default report (auto: the sine basis 48 x 16, refined in
    // the whole basis; the spline for D16, D26 != 0): the peer's value lies
    // inside the reported Ma_c +- error, and within 1e-5 of the value.
    let q = [0.0, 90.0, 0.0, 90.0, 90.0, 0.0, 90.0, 0.0];
    let ap = [45.0, -45.0, 45.0, -45.0, -45.0, 45.0, -45.0, 45.0];
    let cases = [
        ("Al square", aluminium(0.3, 0.3, 0.002, 0.0), 512.650778),
        ("[0/90]2s", skin(0.3, 0.3, &q, 0.0), 365.175452),
        ("Al 2:1", aluminium(0.6, 0.3, 0.005, 0.0), 1106.648635),
        ("Al 2:1 yawed 30 deg", aluminium(0.6, 0.3, 0.005, 30.0), 1231.696066),
        ("[45/-45]2s", skin(0.3, 0.3, &ap, 0.0), 696.47918),
    ];
    for (name, c, peer) in cases {
        let m = c.validate().unwrap();
        let (r, conv) = critical_mach_to_target(&m).unwrap();
        let e = conv.extrapolation.unwrap();
        let lambda = |mach: f64| aeroplate::Piston::new(m.flow(), mach).zeta * m.length().powi(3) / m.d11();
        let (lo, hi) = (lambda(e.limit - e.error), lambda(e.limit + e.error));
        let value = r.critical_lambda.unwrap();
        println!("{name}: lambda {value:.6} in [{lo:.6}, {hi:.6}], peer {peer}");
        assert!(lo <= peer && peer <= hi, "{name}: peer {peer} outside [{lo}, {hi}]");
        assert!((value / peer - 1.0).abs() < 1e-5, "{name}: {value} vs {peer}");
    }
}

#[test]
fn natural_frequencies_report_an_error_that_covers_the_converged_value() {
    use aeroplate::studies::frequency_convergence::frequencies_converged;
    // The built-in case on its default spline space: omega_1 against its
    // converged 597.5049 rad/s (tests/spline.rs); on the sine basis 48 x 16
    // (1/m convergence) against the same; and a clamped square (CCCC,
    // isotropic) against Leissa's Omega_1 = omega a^2 sqrt(rho h / D) = 35.9852.
    let covers = |c: Config, exact: f64, scale: f64, max_rel: f64| {
        let sys = c.validate().unwrap().system().unwrap();
        let conv = frequencies_converged(&sys).unwrap();
        let w = sys.natural_modes()[0].omega;
        let rel = conv.relative_error(0, w).expect("an estimate for the fundamental");
        println!("omega_1 {w} ({:.6} scaled), estimated relative error {rel:.2e}, exact {exact}", w / scale);
        assert!((w / scale / exact - 1.0).abs() <= rel, "{w} vs {exact} +- {rel}");
        assert!(rel < max_rel, "{rel}");
        assert_eq!(conv.levels.len(), conv.levels.iter().collect::<std::collections::BTreeSet<_>>().len());
    };
    covers(Config::default(), 597.5049, 1.0, 1e-4);
    covers(Config::default().with_value("discretization.kind", "sine").unwrap(), 597.5049, 1.0, 0.05);
    let mut cccc = aluminium(0.3, 0.3, 0.002, 0.0);
    cccc.plate.edges = "CCCC".into();
    let m = cccc.validate().unwrap();
    let d = 70e9 * 0.002f64.powi(3) / (12.0 * (1.0 - 0.09));
    let scale = (d / (2700.0 * 0.002)).sqrt() / (0.3 * 0.3);
    assert_eq!(m.discretization().name(), "spline");
    covers(cccc, 35.9852, scale, 1e-4);
}

#[test]
fn a_pair_the_spline_basis_does_not_resolve_is_passed_over_not_taken_as_flutter() {
    // The yawed 2:1 aluminium plate (peer lambda_cr 1231.696066): its modes
    // (6,4) and (8,3) are exactly degenerate ((p/2)^2 + q^2 = 25) and piston
    // theory does not couple them (p differs by 2, q by 1). On the spline
    // basis the discretization splits and couples them by its own error, and
    // the split pair coalesces with a growth rate below that error: at Mach
    // 24.24 on 24 spans and 2.91 on 48 spans, where the search used to stop.
    let peer = 1231.696066;
    let mut c = aluminium(0.6, 0.3, 0.005, 30.0);
    c.discretization.kind = Kind::Spline;
    for spans in [24, 48] {
        c.discretization.spans = Some(spans);
        let m = c.validate().unwrap();
        // One level, no report: the search passes over the pair itself.
        let r = m.system().unwrap().critical_mach().unwrap();
        let l = r.critical_lambda.unwrap();
        assert_eq!(r.status, FlutterStatus::Flutter);
        assert!((l / peer - 1.0).abs() < 1e-5, "{spans} spans: {l} vs {peer}");
        assert_eq!(r.coalescing_modes, Some([(1, 1), (2, 1)]));
        let u = r.unresolved_pairs.first().unwrap_or_else(|| panic!("{spans} spans: no pair passed over"));
        assert_eq!(u.modes, [(6, 4), (8, 3)], "{spans} spans");
        assert!(u.split_hz < u.accuracy_hz && u.mach < r.critical_mach.unwrap(), "{u:?}");
        // The split is the discretization's alone: it shrinks with the mesh.
        println!("{spans} spans: passed over {u:?}, lambda {l}");
        // The default report agrees, on every level.
        let (r, conv) = critical_mach_to_target(&m).unwrap();
        assert!((r.critical_lambda.unwrap() / peer - 1.0).abs() < 1e-5);
        let e = conv.extrapolation.unwrap();
        let lambda = |mach: f64| aeroplate::Piston::new(m.flow(), mach).zeta * m.length().powi(3) / m.d11();
        assert!(lambda(e.limit - e.error) <= peer && peer <= lambda(e.limit + e.error), "{e:?}");
    }
}

#[test]
fn undamped_results_land_on_the_coalescence_itself() {
    // Without damping Newton lands on a neutral curve near the coalescence;
    // the fold condition then moves it to the coalescence, so the flutter
    // frequency is as exact as lambda. Independent figures: the whole
    // basis' eigenvalues (every one of the 768 sine functions retained, a
    // dense eigen-decomposition) just below Ma_c, where the pair is two
    // real frequencies about to meet; and the peer code's 511.372 Hz for
    // the clamped [0/90]2s skin (the spline default gave 511.298 before).
    let m = aluminium(0.3, 0.3, 0.002, 0.0).validate().unwrap();
    let r = m.system().unwrap().critical_mach().unwrap();
    let (mach, f) = (r.critical_mach.unwrap(), r.flutter_frequency_hz.unwrap());
    let all = m.with_discretization(m.discretization_arc(), Some(m.discretization().dof(m.structure())));
    let below = all.system().unwrap().eigenvalues(mach * (1.0 - 1e-8)).unwrap();
    let pair: Vec<f64> = below
        .iter()
        .filter(|z| z.im > 0.0 && (z.im / (2.0 * std::f64::consts::PI) - f).abs() < 1.0)
        .map(|z| z.im / (2.0 * std::f64::consts::PI))
        .collect();
    assert_eq!(pair.len(), 2, "{pair:?}");
    let mean = 0.5 * (pair[0] + pair[1]);
    println!("fold {mach} {f} Hz; whole basis below it: {pair:?}");
    assert!((mean / f - 1.0).abs() < 1e-7, "{mean} vs {f}");
    let q = [0.0, 90.0, 0.0, 90.0, 90.0, 0.0, 90.0, 0.0];
    let mut c = skin(0.3, 0.3, &q, 0.0);
    c.plate.edges = "CCCC".into();
    let (r, _) = critical_mach_to_target(&c.validate().unwrap()).unwrap();
    let f = r.flutter_frequency_hz.unwrap();
    assert!((f - 511.372).abs() < 1e-3, "{f} Hz vs the peer's 511.372");
}

#[test]
fn frequencies_on_clamped_edges_grow_to_1e6_under_auto() {
    use aeroplate::studies::frequency_convergence::{frequencies_to_target, FREQUENCY_TARGET, FREQUENCY_TARGET_MODES};
    // A clamped aluminium square on the auto basis (the spline): grown
    // until its lowest 8 frequencies each report 1e-6, and each report
    // covers the frequency of a far finer basis (48 spans, a second run).
    let mut c = aluminium(0.3, 0.3, 0.002, 0.0);
    c.plate.edges = "CCCC".into();
    let m = c.validate().unwrap();
    let (sys, conv) = frequencies_to_target(&m).unwrap();
    let modes = sys.natural_modes();
    let omega: Vec<f64> = modes.iter().map(|n| n.omega).collect();
    assert!(sys.dof() >= m.system().unwrap().dof());
    assert!(
        sys.model().discretization().size().0 > m.discretization().size().0,
        "grown: {:?}",
        sys.model().discretization().size()
    );
    assert!(conv.meets(&omega, FREQUENCY_TARGET_MODES, FREQUENCY_TARGET));
    let mut fine = c.clone();
    fine.discretization.kind = Kind::Spline;
    fine.discretization.spans = Some(48);
    let fine = fine.validate().unwrap().system().unwrap().natural_modes();
    // Matched by index: the labels of (3,1) and (1,3), 0.5 % apart, differ
    // between the two bases.
    for (i, (n, f)) in modes.iter().zip(&fine).take(FREQUENCY_TARGET_MODES).enumerate() {
        let (rel, off) = (conv.relative_error(i, n.omega).unwrap(), (n.omega / f.omega - 1.0).abs());
        println!(
            "mode {} ({},{}): {} rad/s, reported {rel:.1e}, off the finer basis by {off:.1e}",
            i + 1,
            n.p,
            n.q,
            n.omega
        );
        assert!(off <= rel && rel <= FREQUENCY_TARGET, "mode {}: {off} vs {rel}", i + 1);
    }
    // A patch case keeps its basis (module docs of frequency_convergence).
    let b = Config::default().validate().unwrap();
    let (sys, _) = frequencies_to_target(&b).unwrap();
    assert_eq!(sys.model().discretization().size(), b.discretization().size());
}
