//! Several patches, their faces, sensors and feedback (MODEL.md section 13).
//!
//! Independent figures: the additivity of the patch integrals (two patches
//! that tile a rectangle are one patch of the union), the sign of the first
//! moment Z2 on the bottom face, the matrix-determinant identity of the
//! collocated law (Kp = Kd K2 K2^T, Cp = Kv K2 K2^T are symmetric positive
//! semi-definite), Lyapunov's argument that positive semi-definite damping
//! cannot destabilise a conservative structure, and the voltage law itself
//! evaluated from the probe displacement at the sensor.

use aeroplate::{Config, Error, ResponseSpec};

/// The built-in plate (X-GPL, 0.6 x 0.4 x 0.006 m) on a small sine basis with
/// the patch section of the built-in case at each rectangle.
fn case(patches: &str, extra: &str) -> Config {
    // The sine basis' size, unless the case is on the spline basis (which refuses it).
    let size = if extra.contains("kind = \"spline\"") { "" } else { "x = 8\ny = 4\n" };
    let text = format!("[modes]\n{size}{extra}\n{patches}");
    Config::from_toml_str(&text).unwrap()
}

fn entry(x: [f64; 2], y: [f64; 2], more: &str) -> String {
    format!("[[patch]]\nx = [{}, {}]\ny = [{}, {}]\n{more}\n", x[0], x[1], y[0], y[1])
}

fn frequencies(c: &Config) -> Vec<f64> {
    c.validate().unwrap().system().unwrap().natural_modes().iter().map(|m| m.omega).collect()
}

#[test]
fn two_patches_that_tile_a_rectangle_are_one_patch_of_the_union() {
    // The sine basis' patch integrals are additive over rectangles: to rounding.
    let two = case(&(entry([0.2, 0.3], [0.1, 0.3], "") + &entry([0.3, 0.4], [0.1, 0.3], "")), "");
    let one = case("[patch]\nx = [0.2, 0.4]\ny = [0.1, 0.3]\n", "");
    let (a, b) = (frequencies(&two), frequencies(&one));
    for (x, y) in a.iter().zip(&b) {
        assert!((x / y - 1.0).abs() < 1e-12, "{x} vs {y}");
    }
    let ma = |c: &Config| c.validate().unwrap().system().unwrap().critical_mach().unwrap().critical_mach.unwrap();
    let (m2, m1) = (ma(&two), ma(&one));
    assert!((m2 - m1).abs() < 1e-6, "Ma_c {m2} vs {m1}");
    // The spline basis puts a breakpoint at the shared edge x = 0.3 (its
    // space differs from the one patch's), so the two agree to its
    // discretization error only: measured 3e-6 at degree 4, 12 spans.
    let spline = "[discretization]\nkind = \"spline\"\n";
    let (a, b) = (
        frequencies(&case(&(entry([0.2, 0.3], [0.1, 0.3], "") + &entry([0.3, 0.4], [0.1, 0.3], "")), spline)),
        frequencies(&case("[patch]\nx = [0.2, 0.4]\ny = [0.1, 0.3]\n", spline)),
    );
    for (x, y) in a.iter().zip(&b).take(6) {
        assert!((x / y - 1.0).abs() < 2e-5, "spline {x} vs {y}");
    }
}

#[test]
fn a_bottom_patch_is_the_top_patch_with_the_coupling_negated() {
    let top = case("[patch]\nx = [0.2, 0.4]\ny = [0.1, 0.3]\n", "");
    let bottom = case("[patch]\nx = [0.2, 0.4]\ny = [0.1, 0.3]\nface = \"bottom\"\n", "");
    let (st, sb) = (top.validate().unwrap().system().unwrap(), bottom.validate().unwrap().system().unwrap());
    let (mt, mb) = (st.assembled(), sb.assembled());
    assert_eq!(mt.k2[0].iter().map(|v| -v).collect::<Vec<_>>(), mb.k2[0]);
    assert_eq!(frequencies(&top), frequencies(&bottom));
    // Kd on the top patch equals -Kd on the bottom one: the same Kp, the same flutter point.
    let ma = |c: Config, kd: &str| {
        let c = c.with_value("control.kd", kd).unwrap();
        c.validate().unwrap().system().unwrap().critical_mach().unwrap().critical_mach.unwrap()
    };
    assert_eq!(ma(top, "1.5e5"), ma(bottom, "-1.5e5"));
}

#[test]
fn strain_sensing_gives_symmetric_semidefinite_active_matrices() {
    let c = case(
        &(entry([0.1, 0.25], [0.05, 0.2], "sensor = \"patch\"\nkd = 2e-3\nkv = 1e-5")
            + &entry([0.35, 0.5], [0.2, 0.35], "sensor = \"patch\"\nkd = 1e-3\nkv = 3e-5")),
        "",
    );
    let sys = c.validate().unwrap().system().unwrap();
    let m = sys.assembled();
    let cp = m.cp.as_ref().expect("velocity gains give Cp").to_dense();
    let n = cp.nrows();
    for a in [&m.kp.to_dense(), &cp] {
        let scale = (0..n).map(|i| a[(i, i)].abs()).fold(0.0, f64::max);
        assert!(scale > 0.0);
        for i in 0..n {
            for j in 0..n {
                assert!((a[(i, j)] - a[(j, i)]).abs() <= 1e-14 * scale, "not symmetric at {i} {j}");
            }
        }
        // Kp = sum_k g_k K2_k K2_k^T: x^T Kp x = sum g_k (K2_k . x)^2 >= 0 for any x.
        let ev = a.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
        assert!(ev.iter().all(|&e| e >= -1e-12 * scale), "min eigenvalue {:?}", ev.first());
    }
}

#[test]
fn collocated_velocity_feedback_never_destabilises_the_structure() {
    // Lyapunov: E = 1/2 (r_t^T M r_t + r^T (K + Kp) r) has dE/dt = -r_t^T Cp r_t <= 0
    // when Kp, Cp are symmetric PSD; the closed loop in vacuo cannot grow.
    for kv in [1e-9, 1e-7, 1e-5, 1e-3, 1e-1] {
        let more = format!("sensor = \"patch\"\nkv = {kv:e}");
        let c = case(&(entry([0.2, 0.4], [0.1, 0.3], &more) + &entry([0.05, 0.15], [0.05, 0.15], &more)), "");
        let sys = c.validate().unwrap().system().unwrap();
        let s = sys.spillover().unwrap().expect("an active gain reports spillover");
        // (Modes that neither patch strains keep Re = 0: max Re is 0 to rounding.)
        assert!(s.stable, "Kv = {kv:e}: growth {}", s.max_growth_rate);
    }
}

#[test]
fn point_sensor_velocity_feedback_spills_over() {
    // The centred point sensor is not the patch's dual: Cp = Kv K2 W0^T, and
    // for the (1,1) mode K2 < 0 < W0, so Kv > 0 takes damping away from it.
    let c = case("[patch]\nx = [0.2, 0.4]\ny = [0.1, 0.3]\n[control]\nkv = 10.0\n", "");
    let sys = c.validate().unwrap().system().unwrap();
    let s = sys.spillover().unwrap().unwrap();
    assert!(!s.stable);
    // The first unstable mode is (1,1), near its open-loop frequency; the
    // fastest-growing is a higher one (max_growth_rate is its).
    assert_eq!(s.unstable_mode, Some((1, 1)));
    let f11 = sys.natural_modes()[0].frequency_hz;
    assert!((s.unstable_frequency_hz.unwrap() / f11 - 1.0).abs() < 0.02, "{s:?} vs {f11} Hz");
    // Kv < 0 damps (1,1) and instead destabilises a mode whose K2 W0 > 0:
    // the first structural mode that does, as measured.
    let c = case("[patch]\nx = [0.2, 0.4]\ny = [0.1, 0.3]\n[control]\nkv = -10.0\n", "");
    let sys = c.validate().unwrap().system().unwrap();
    let s = sys.spillover().unwrap().unwrap();
    assert!(!s.stable);
    let (p, q) = s.unstable_mode.unwrap();
    assert_ne!((p, q), (1, 1));
    // The mode named is one whose product K2_i W0_i is positive (the
    // negative-damping sign with Kv < 0).
    let m = sys.assembled();
    let i = m.w_coordinate(p, q).unwrap();
    assert!(m.k2[0][i] * m.sensors[0][i] > 0.0, "({p}, {q})");
}

#[test]
fn cross_feedback_reads_another_patchs_sensor() {
    // Patch 1 driven by a point sensor at s through its own gain, or by
    // patch 2's sensor at s through the gain matrix: the same Kp.
    let s = "sensor = [0.45, 0.27]";
    let own =
        case(&(entry([0.1, 0.25], [0.05, 0.2], &format!("{s}\nkd = 1e5")) + &entry([0.35, 0.5], [0.2, 0.35], "")), "");
    let cross = case(
        &(entry([0.1, 0.25], [0.05, 0.2], "") + &entry([0.35, 0.5], [0.2, 0.35], s)),
        "[control]\nkd_matrix = [[0.0, 1e5], [0.0, 0.0]]\n",
    );
    let (a, b) = (own.validate().unwrap().system().unwrap(), cross.validate().unwrap().system().unwrap());
    let (ka, kb) = (a.assembled().kp.to_dense(), b.assembled().kp.to_dense());
    let n = ka.nrows();
    for i in 0..n {
        for j in 0..n {
            assert_eq!(ka[(i, j)], kb[(i, j)]);
        }
    }
    assert_eq!(a.critical_mach().unwrap().critical_mach, b.critical_mach().unwrap().critical_mach);
}

#[test]
fn each_patch_voltage_is_its_law_applied_to_the_response() {
    // V_k = Kd_k w(s_k) with displacement gains only: the probe at s_k gives it.
    let (s1, s2) = ([0.175, 0.125], [0.425, 0.275]);
    let c = case(&(entry([0.1, 0.25], [0.05, 0.2], "kd = 1e5") + &entry([0.35, 0.5], [0.2, 0.35], "kd = -4e4")), "");
    let sys = c.validate().unwrap().system().unwrap();
    let mut spec = ResponseSpec::new(2.5, 0.01, 51);
    spec.probes = vec![s1, s2];
    let r = sys.response(&spec).unwrap();
    assert!(r.voltage.is_none());
    let v = r.voltages.as_ref().unwrap();
    assert_eq!(v.len(), 2);
    for (k, gain) in [(0, 1e5), (1, -4e4)] {
        let w = &r.probes[k].w;
        let scale = v[k].iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert!(scale > 0.0);
        for (vt, wt) in v[k].iter().zip(w) {
            assert!((vt - gain * wt).abs() <= 1e-9 * scale, "patch {k}: {vt} vs {}", gain * wt);
        }
        assert_eq!(r.peak_voltages.as_ref().unwrap()[k], scale);
    }
}

fn invalid(c: Result<aeroplate::Model, Error>) -> (String, String) {
    match c {
        Err(Error::InvalidParameter { key, reason, .. }) => (key, reason),
        other => panic!("expected an invalid parameter, got {other:?}"),
    }
}

#[test]
fn patch_entries_are_checked_by_key() {
    let two = entry([0.1, 0.25], [0.05, 0.2], "") + &entry([0.2, 0.4], [0.1, 0.3], "");
    let (key, _) = invalid(case(&two, "").validate());
    assert_eq!(key, "patch.2.x");
    // On opposite faces they may overlap (a bimorph pair).
    let pair = entry([0.2, 0.4], [0.1, 0.3], "") + &entry([0.2, 0.4], [0.1, 0.3], "face = \"bottom\"");
    assert!(case(&pair, "").validate().is_ok());
    // The entries carry their gains; [control] only the cross matrices.
    let (key, _) = invalid(case(&pair, "[control]\nkd = 1.0\n").validate());
    assert_eq!(key, "control.kd");
    let (key, _) = invalid(case(&pair, "[control]\nka_matrix = [[0.0, 1.0]]\n").validate());
    assert_eq!(key, "control.ka_matrix");
    // Out-of-range values name the entry.
    let bad = entry([0.2, 0.4], [0.1, 0.3], "c11 = 1e20");
    assert_eq!(invalid(case(&bad, "").validate()).0, "patch.1.c11");
    // The one [patch] table gives a gain in one place only.
    let (key, _) = invalid(case("[patch]\nkd = 2.0\n[control]\nkd = 1.0\n", "").validate());
    assert_eq!(key, "patch.kd");
}

#[test]
fn patch_entries_are_read_and_overridden_by_number() {
    let e = |text: &str| match Config::from_toml_str(text) {
        Err(Error::InvalidParameter { key, .. }) => key,
        other => panic!("{other:?}"),
    };
    assert_eq!(e("[[patch]]\nx = [0.1, 0.2]\n[[patch]]\nface = \"side\"\n"), "patch.2.face");
    assert_eq!(e("[[patch]]\nsensor = \"centre\"\n"), "patch.1.sensor");
    assert_eq!(e("[[patch]]\nsensor = [0.1]\n"), "patch.1.sensor");
    let c = case(&(entry([0.1, 0.25], [0.05, 0.2], "") + &entry([0.35, 0.5], [0.2, 0.35], "")), "");
    let set = c.with_value("patch.2.kd", "3e4").unwrap();
    match &set.patch {
        Some(aeroplate::input::config::Patches::Many(v)) => assert_eq!(v[1].kd, Some(3e4)),
        other => panic!("{other:?}"),
    }
    // An entry the case lacks, or a field of no entry: keys the case does not have.
    assert!(matches!(c.with_value("patch.3.kd", "1"), Err(Error::UnknownKey { .. })));
    assert!(matches!(c.with_value("patch.kd", "1"), Err(Error::UnknownKey { .. })));
    // Written back and read again, a case with entries is the same case.
    let again = Config::from_toml_str(&set.to_toml_string().unwrap()).unwrap();
    assert_eq!(again, set);
}

#[test]
fn several_patches_on_every_basis_and_theory() {
    // Two patches placed symmetrically about x = a/2, a point-sensor Kd on one
    // and a strain-sensor Kv on the other. (An asymmetric pair, [0.1, 0.25] x
    // [0.05, 0.2] and [0.35, 0.5] x [0.2, 0.35], brings the (1,2) and (3,1)
    // modes within 0.3 % of each other and flutters below Mach 1.05 on both
    // bases once converged: sine 72 x 24, spline 8 to 18 spans.)
    let two =
        entry([0.1, 0.25], [0.1, 0.3], "kd = 1e5") + &entry([0.35, 0.5], [0.1, 0.3], "sensor = \"patch\"\nkv = 1e-5");
    let text = format!("[analysis]\nmach_max = 30.0\n{two}");
    let sine = Config::from_toml_str(&text).unwrap().validate().unwrap();
    let (r, conv) = aeroplate::studies::convergence::critical_mach_converged(&sine).unwrap();
    assert!(r.spillover.as_ref().is_some_and(|s| s.stable));
    let e = conv.extrapolation.expect("an extrapolation");
    let spline = Config::from_toml_str(&format!("[discretization]\nkind = \"spline\"\n{text}")).unwrap();
    let (rs, cs) = aeroplate::studies::convergence::critical_mach_converged(&spline.validate().unwrap()).unwrap();
    let ms = rs.critical_mach.unwrap();
    // The spline value (12.4797 +- 0.0008 measured) lies inside the sine
    // extrapolation's own error bar (13.17 +- 1.33: its patch edges at a/6
    // and 5a/12 are poorly aligned with 48 x 16).
    assert!((ms - e.limit).abs() <= e.error, "spline {ms} vs sine {} +- {}", e.limit, e.error);
    assert!(cs.extrapolation.unwrap().error < 1e-3 * ms);
    // Mindlin on the sine basis runs the same law (rotation coordinates in K2).
    let mindlin = Config::from_toml_str(&format!(
        "[modes]\nx = 8\ny = 4\nretained = 32\n[analysis]\ntheory = \"mindlin\"\nmach_max = 30.0\n{two}"
    ))
    .unwrap();
    let rm = mindlin.validate().unwrap().system().unwrap().critical_mach().unwrap();
    assert!(rm.spillover.is_some() && rm.critical_mach.is_some(), "{rm:?}");
}

fn mindlin(c: Config) -> Config {
    let mut c = c;
    c.analysis.theory = aeroplate::Theory::Mindlin;
    c
}

fn max_abs(a: &faer::Mat<f64>) -> f64 {
    (0..a.nrows()).flat_map(|i| (0..a.ncols()).map(move |j| (i, j))).fold(0.0, |m, (i, j)| m.max(a[(i, j)].abs()))
}

fn same_matrix(a: &aeroplate::linalg::op::Op, b: &aeroplate::linalg::op::Op, what: &str) {
    let (a, b) = (&a.to_dense(), &b.to_dense());
    let scale = max_abs(a).max(max_abs(b));
    assert!(scale > 0.0, "{what} is zero");
    for i in 0..a.nrows() {
        for j in 0..a.ncols() {
            assert!(
                (a[(i, j)] - b[(i, j)]).abs() <= 1e-12 * scale,
                "{what} at {i} {j}: {} vs {}",
                a[(i, j)],
                b[(i, j)]
            );
        }
    }
}

#[test]
fn mindlin_two_patches_that_tile_a_rectangle_are_one_patch_of_the_union() {
    // Mindlin (sine, FSDT) has the patch integrals of the Kirchhoff plate on
    // the rotations, additive over rectangles: to rounding, as there.
    let (left, right) = (([0.2, 0.3], [0.1, 0.3]), ([0.3, 0.4], [0.1, 0.3]));
    let two = |more: &str| {
        mindlin(case(&(entry(left.0, left.1, more) + &entry(right.0, right.1, more)), "[analysis]\nmach_max = 30.0"))
    };
    let one = |more: &str| {
        mindlin(case(&format!("[patch]\nx = [0.2, 0.4]\ny = [0.1, 0.3]\n{more}\n"), "[analysis]\nmach_max = 30.0"))
    };
    let (st, so) = (two("").validate().unwrap().system().unwrap(), one("").validate().unwrap().system().unwrap());
    let (mt, mo) = (st.assembled(), so.assembled());
    same_matrix(&mt.m, &mo.m, "M");
    same_matrix(&mt.k, &mo.k, "K");
    let k2: Vec<f64> = mt.k2[0].iter().zip(&mt.k2[1]).map(|(l, r)| l + r).collect();
    let scale = mo.k2[0].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(k2.iter().zip(&mo.k2[0]).all(|(x, y)| (x - y).abs() <= 1e-12 * scale), "K2_l + K2_r vs K2");
    // The frequencies agree to rounding amplified by the eigen-solve (the
    // shear stiffness S ~ kappa G h is ~1e4 times the bending terms here):
    // measured 6e-11.
    let (a, b) = (frequencies(&two("")), frequencies(&one("")));
    for (x, y) in a.iter().zip(&b) {
        assert!((x / y - 1.0).abs() < 1e-9, "{x} vs {y}");
    }
    let ma = |c: &Config| c.validate().unwrap().system().unwrap().critical_mach().unwrap().critical_mach.unwrap();
    let (m2, m1) = (ma(&two("")), ma(&one("")));
    assert!((m2 - m1).abs() < 1e-6, "Ma_c {m2} vs {m1}");
    // Gains. A point sensor at the union's centre on both halves: Kp =
    // Kd (K2_l + K2_r) s^T = Kd K2 s^T, and likewise Mp.
    // (Mindlin with Ka keeps the bending modes only: 32 of the 96.)
    let sensor = "sensor = [0.3, 0.2]\nkd = 1e5\nka = 0.1";
    let bending =
        |c: Config| Config { modes: aeroplate::input::config::ModesConfig { retained: Some(32), ..c.modes }, ..c };
    let (t, o) = (bending(two(sensor)), bending(one(sensor)));
    let (st, so) = (t.validate().unwrap().system().unwrap(), o.validate().unwrap().system().unwrap());
    same_matrix(&st.assembled().kp, &so.assembled().kp, "Kp");
    same_matrix(&st.assembled().mp, &so.assembled().mp, "Mp");
    let (m2, m1) =
        (st.critical_mach().unwrap().critical_mach.unwrap(), so.critical_mach().unwrap().critical_mach.unwrap());
    assert!((m2 - m1).abs() < 1e-6, "with gains: Ma_c {m2} vs {m1}");
    // Strain sensors: the union's K2 K2^T = (K2_l + K2_r)(K2_l + K2_r)^T needs
    // the cross terms, which the cross-feedback matrices supply.
    let g = "sensor = \"patch\"\nkd = 2e-3\nkv = 1e-5";
    let cross = "[control]\nkd_matrix = [[0.0, 2e-3], [2e-3, 0.0]]\nkv_matrix = [[0.0, 1e-5], [1e-5, 0.0]]\n";
    let t = mindlin(case(&(entry(left.0, left.1, g) + &entry(right.0, right.1, g)), cross));
    let (st, so) = (t.validate().unwrap().system().unwrap(), one(g).validate().unwrap().system().unwrap());
    same_matrix(&st.assembled().kp, &so.assembled().kp, "strain Kp");
    same_matrix(st.assembled().cp.as_ref().unwrap(), so.assembled().cp.as_ref().unwrap(), "strain Cp");
    // On the spline basis the shared edge is a breakpoint of one space only:
    // to its discretization error, as for Kirchhoff.
    let spline = |c: Config| {
        let mut c = c;
        c.discretization.kind = aeroplate::input::discretization::Kind::Spline;
        (c.modes.x, c.modes.y) = (None, None);
        c.modes.retained = Some(12);
        c
    };
    let (a, b) = (frequencies(&spline(two(""))), frequencies(&spline(one(""))));
    let worst = a.iter().zip(&b).take(6).map(|(x, y)| (x / y - 1.0).abs()).fold(0.0, f64::max);
    println!("spline Mindlin tiling: {worst:e}"); // measured 1.9e-6 (degree 4, 12 spans)
    assert!(worst < 2e-5, "spline Mindlin {a:?} vs {b:?}");
}

#[test]
fn thin_mindlin_plates_with_two_patches_approach_kirchhoff() {
    // With phi = -grad w (which the sine rotation fields contain) Mindlin's
    // strain energy is Kirchhoff's and its kinetic energy Kirchhoff's plus
    // rotary inertia, so by the min-max principle every Mindlin frequency is
    // at most the Kirchhoff one; the gap (shear and rotary inertia) falls as
    // h^2. The plate and the patches are thinned together.
    let gap = |h: f64| {
        let hp = format!("thickness = {:e}\n", h / 6.0);
        let two = entry([0.1, 0.25], [0.1, 0.3], &format!("{hp}kd = 1e5"))
            + &entry([0.35, 0.5], [0.1, 0.3], &format!("{hp}face = \"bottom\"\nsensor = \"patch\"\nkv = 1e-5"));
        let k = case(&two, &format!("[plate]\nthickness = {h:e}\n[analysis]\nmach_max = 100.0"));
        let m = mindlin(k.clone());
        let (fk, fm) = (frequencies(&k), frequencies(&m));
        for (i, (x, y)) in fk.iter().zip(&fm).take(10).enumerate() {
            assert!(y <= &(x * (1.0 + 1e-12)), "h = {h}: Mindlin mode {i} {y} above Kirchhoff {x}");
        }
        let ma = |c: &Config| c.validate().unwrap().system().unwrap().critical_mach().unwrap().critical_mach.unwrap();
        (1.0 - fm[0] / fk[0], (ma(&m) / ma(&k) - 1.0).abs())
    };
    let (coarse, fine) = (gap(0.008), gap(0.004));
    println!("h = 8 mm: gaps {coarse:?}; h = 4 mm: {fine:?}");
    let (r_freq, r_mach) = (coarse.0 / fine.0, coarse.1 / fine.1);
    assert!(r_freq > 3.5 && r_freq < 4.5, "omega_1 gap ratio {r_freq} (h^2: 4)");
    assert!(r_mach > 3.0 && r_mach < 5.0, "Ma_c gap ratio {r_mach} (h^2: 4)");
}
