//! Input checks: one test per rule. Each bad value must come back as an
//! `InvalidParameter` (or `Parse`) error naming the key.

use aeroplate::{Config, Error};

fn key_of(c: &Config) -> String {
    match c.validate() {
        Err(Error::InvalidParameter { key, reason, .. }) => {
            assert!(!reason.is_empty());
            key
        }
        Err(e) => panic!("expected InvalidParameter, got {e}"),
        Ok(_) => panic!("expected an error"),
    }
}

fn rejects(key: &str, value: &str) {
    let c = Config::default().with_value(key, value).unwrap_or_else(|e| panic!("{key}={value} did not parse: {e}"));
    assert_eq!(key_of(&c), key, "{key} = {value}");
}

#[test]
fn the_default_case_is_valid() {
    assert!(Config::default().validate().is_ok());
}

#[test]
fn plate_sizes_positive_and_finite() {
    for k in ["plate.length", "plate.width", "plate.thickness"] {
        rejects(k, "0.0");
        rejects(k, "-1.0");
        rejects(k, "nan");
        rejects(k, "inf");
    }
    rejects("plate.thickness", "0.5");
    rejects("plate.layers", "0");
    rejects("plate.layers", "5000");
}

#[test]
fn moduli_and_densities_positive() {
    for k in [
        "matrix.youngs_modulus",
        "matrix.density",
        "gpl.youngs_modulus",
        "gpl.density",
        "gpl.length",
        "gpl.width",
        "gpl.thickness",
    ] {
        rejects(k, "0.0");
        rejects(k, "-3.0");
    }
}

#[test]
fn poisson_ratios_in_range() {
    for k in ["matrix.poisson_ratio", "gpl.poisson_ratio"] {
        rejects(k, "0.5");
        rejects(k, "-1.0");
        rejects(k, "0.7");
    }
}

#[test]
fn weight_fraction_in_unit_interval() {
    rejects("gpl.weight_fraction", "-0.001");
    rejects("gpl.weight_fraction", "1.0");
    assert!(Config::default().with_value("gpl.weight_fraction", "0.0").unwrap().validate().is_ok());
}

#[test]
fn asymmetric_pattern_refused_clearly() {
    // On the sine basis; the default (auto) takes the spline basis for it.
    let c = Config::default().with_value("gpl.pattern", "A").unwrap();
    assert_eq!(c.validate().unwrap().discretization().name(), "spline");
    let c = c.with_value("discretization.kind", "\"sine\"").unwrap();
    match c.validate() {
        Err(Error::InvalidParameter { key, value, .. }) => {
            assert_eq!((key.as_str(), value.as_str()), ("gpl.pattern", "\"A\""))
        }
        other => panic!("{other:?}"),
    }
    // The spline basis carries u, v and accepts it.
    let spline = c.with_value("discretization.kind", "\"spline\"").unwrap();
    assert!(spline.validate().is_ok());
    assert!(matches!(Config::default().with_value("gpl.pattern", "Z"), Err(Error::InvalidParameter { .. })));
}

#[test]
fn patch_inside_plate_and_ordered() {
    rejects("patch.x", "[0.4, 0.2]");
    rejects("patch.x", "[-0.1, 0.2]");
    rejects("patch.x", "[0.2, 0.7]");
    rejects("patch.y", "[0.1, 0.5]");
    rejects("patch.thickness", "0.0");
    rejects("patch.c11", "-1.0");
    rejects("patch.c12", "200e9");
    rejects("patch.c66", "0.0");
    rejects("patch.density", "0.0");
    rejects("patch.e31", "nan");
}

#[test]
fn sensor_inside_plate_and_gains_need_a_patch() {
    rejects("control.sensor", "[0.7, 0.2]");
    rejects("control.sensor", "[0.3, -0.01]");
    rejects("control.kd", "inf");
    rejects("control.ka", "nan");
    let mut c = Config::default().with_value("control.kd", "1e5").unwrap();
    c.patch = None;
    assert_eq!(key_of(&c), "control.kd");
}

#[test]
fn flow_positive() {
    rejects("flow.air_density", "0.0");
    rejects("flow.speed_of_sound", "-340.0");
}

#[test]
fn flow_angle_finite_and_within_a_turn() {
    for v in ["nan", "inf", "361.0", "-400.0"] {
        rejects("flow.angle", v);
    }
    for v in ["360.0", "-360.0", "45.0", "-30.0"] {
        assert!(Config::default().with_value("flow.angle", v).unwrap().validate().is_ok(), "{v}");
    }
}

#[test]
fn load_resultants_finite_and_physical() {
    for key in ["load.nx", "load.ny", "load.nxy"] {
        rejects(key, "nan");
        rejects(key, "-inf");
        rejects(key, "1e13");
        assert!(Config::default().with_value(key, "-1500.0").unwrap().validate().is_ok(), "{key}");
    }
    // An absent [load] is printed as absent; a given one round-trips.
    let c = Config::default();
    assert!(!c.to_toml_string().unwrap().contains("[load]"));
    let l = c.with_value("load.nx", "-1200.0").unwrap();
    let text = l.to_toml_string().unwrap();
    assert!(text.contains("[load]") && !text.contains("angle"), "{text}");
    assert_eq!(Config::from_toml_str(&text).unwrap(), l);
    assert!(matches!(c.with_value("load.nz", "1.0"), Err(Error::UnknownKey { .. })));
}

#[test]
fn bounded_mode_counts() {
    rejects("modes.x", "0");
    rejects("modes.y", "0");
    let c = Config::default().with_value("modes.x", "100").unwrap().with_value("modes.y", "100").unwrap();
    assert_eq!(key_of(&c), "modes.x");
    rejects("modes.retained", "1");
    rejects("modes.retained", "0");
    // The basis size: the whole basis; above it, an error (no silent clamp).
    let sine = Config::default().with_value("discretization.kind", "\"sine\"").unwrap();
    let m = sine.with_value("modes.retained", "768").unwrap().validate().unwrap();
    assert_eq!(m.retained(), None);
    for v in ["769", "100000"] {
        let e = sine.with_value("modes.retained", v).unwrap().validate().unwrap_err();
        assert_eq!(e.parts().map(|p| (p.0, p.1)), Some(("modes.retained", v)), "{e}");
    }
    // A huge count is refused by itself, without a saturated product.
    let e = Config::default().with_value("modes.x", "9223372036854775807").unwrap().validate().unwrap_err();
    // Named with the value as given, not a saturated product.
    assert_eq!(e.parts().map(|p| (p.0, p.1)), Some(("modes.x", "9223372036854775807")), "{e}");
}

#[test]
fn dense_memory_and_search_cost_are_bounded_before_any_assembly() {
    // 50 x 50 Mindlin modes: 7500 coordinates, about 12 GiB of dense matrices.
    let c = Config::default()
        .with_value("modes.x", "50")
        .unwrap()
        .with_value("modes.y", "50")
        .unwrap()
        .with_value("modes.retained", "7500")
        .unwrap()
        .with_value("analysis.theory", "mindlin")
        .unwrap();
    let e = c.validate().unwrap_err();
    assert_eq!(e.parts().map(|p| (p.0, p.1)), Some(("modes.x", "50")), "{e}");
    // A step of 1e-5 over Mach 1.5 to 10: 850,000 scan steps.
    let c = Config::default()
        .with_value("analysis.mach_step", "1e-5")
        .unwrap()
        .with_value("analysis.tolerance", "1e-7")
        .unwrap();
    let e = c.validate().unwrap_err();
    assert_eq!(e.parts().map(|p| (p.0, p.1)), Some(("analysis.mach_step", "0.00001")), "{e}");
}

#[test]
fn toml_type_errors_name_the_dotted_key() {
    for (text, key) in [
        ("[patch]\ny = 1731\n", "patch.y"),
        ("[gpl]\npattern = 5\n", "gpl.pattern"),
        ("[patch]\nx = [0.2, 0.4, \"junk\"]\n", "patch.x"),
        ("[patch]\nx = [0.2, 0.4, 0.5]\n", "patch.x"),
        ("[control]\nsensor = [0.1]\n", "control.sensor"),
        ("[modes]\nx = -3\n", "modes.x"),
        ("[modes]\ntarget = { relative_error = \"a\" }\n", "modes.target.relative_error"),
    ] {
        let e = Config::from_toml_str(text).unwrap_err();
        assert_eq!(e.key(), Some(key), "{text}: {e}");
        // The reason locates the value in the file.
        assert!(e.parts().is_some_and(|p| p.2.contains("(line 2, column")), "{e}");
    }
    // The same through a key=value override.
    let e = Config::default().with_value("patch.x", "[0.2, 0.4, 0.5]").unwrap_err();
    assert_eq!(e.parts().map(|p| (p.0, p.1)), Some(("patch.x", "[0.2, 0.4, 0.5]")), "{e}");
}

#[test]
fn overrides_on_one_line_and_not_into_an_absent_patch() {
    let e = Config::default().with_value("plate.layers", "10\n[patch]\nthickness = 1").unwrap_err();
    assert_eq!(e.parts().map(|p| (p.0, p.1)), Some(("plate.layers", "10\\n[patch]\\nthickness = 1")), "{e}");
    let section42 = aeroplate::input::presets::preset("section42").unwrap().config;
    // The key does not exist in a case without a [patch] table.
    let e = section42.with_value("patch.thickness", "0.001").unwrap_err();
    assert!(matches!(&e, Error::UnknownKey { key, .. } if key == "patch.thickness"), "{e:?}");
    // A [control] table is created with zero gains (it adds nothing by itself).
    let plain = Config { control: None, ..Config::default() };
    assert_eq!(plain.with_value("control.kd", "1e5").unwrap().control.unwrap().kd, 1e5);
}

#[test]
fn values_out_of_the_physical_range_name_their_key_in_short_form() {
    for (key, v) in [
        ("plate.length", "1e308"),
        ("plate.thickness", "1e-308"),
        ("patch.e31", "-1e308"),
        ("matrix.youngs_modulus", "1e300"),
        ("flow.air_density", "1e300"),
        ("control.kd", "1e300"),
    ] {
        let e = Config::default().with_value(key, v).unwrap().validate().unwrap_err();
        assert_eq!(e.key(), Some(key), "{key} = {v}: {e}");
        let shown = e.to_string();
        assert!(shown.len() < 200, "{shown}");
        assert!(shown.contains(&format!("= {v}:")), "shortest form: {shown}");
    }
}

#[test]
fn messages_cap_the_quoted_value() {
    let long = "Q".repeat(5000);
    let e = Config::default().with_value("gpl.pattern", &long).unwrap_err();
    let shown = e.to_string();
    assert!(shown.len() < 1000 && shown.contains('…'), "{} characters", shown.len());
    let e = Error::invalid(&"k".repeat(300), "v", "r");
    assert!(e.to_string().chars().count() < 220);
}

#[test]
fn mach_range_supersonic_and_ordered() {
    rejects("analysis.mach_min", "1.0");
    rejects("analysis.mach_min", "0.8");
    rejects("analysis.mach_max", "1.2");
    rejects("analysis.mach_max", "1e6");
    rejects("analysis.mach_step", "0.0");
    rejects("analysis.tolerance", "0.0");
    rejects("analysis.tolerance", "0.3");
}

#[test]
fn unknown_keys_and_wrong_types_name_the_key() {
    // A misspelt field of the file is an unknown key, as one of an override.
    let e = Config::from_toml_str("[plate]\nlenght = 0.6\n").unwrap_err();
    assert!(matches!(&e, Error::UnknownKey { key, .. } if key == "plate.lenght"), "{e:?}");
    let e = Config::from_toml_str("[plate]\nlength = \"long\"\n").unwrap_err();
    assert!(matches!(&e, Error::InvalidParameter { key, .. } if key == "plate.length"), "{e:?}");
    match Config::default().with_value("plate.colour", "1") {
        Err(Error::UnknownKey { key, .. }) => assert_eq!(key, "plate.colour"),
        other => panic!("{other:?}"),
    }
    // An unknown table is an unknown key too; a wrong type is not.
    assert!(matches!(Config::default().with_value("plates.length", "1"), Err(Error::UnknownKey { .. })));
    assert!(matches!(Config::default().with_value("plate.length", "\"x\""), Err(Error::InvalidParameter { .. })));
    assert!(Config::default().with_value("nonsense", "1").is_err());
}

#[test]
fn a_file_round_trips() {
    let c = Config::default().with_value("gpl.pattern", "O").unwrap();
    let back = Config::from_toml_str(&c.to_toml_string().unwrap()).unwrap();
    assert_eq!(back, c);
    // A file without [patch] means no patch.
    let c = Config::from_toml_str("[modes]\nx = 4\ny = 2\n").unwrap();
    assert!(c.patch.is_none());
    assert!(c.modes.retained.is_none());
}

#[test]
fn analyses_refuse_subsonic_or_non_finite_mach_numbers() {
    let sys = aeroplate_suite::paper_plate(4, 2, None).validate().unwrap().system().unwrap();
    for m in [0.9, 1.0, f64::NAN, f64::INFINITY, 2000.0] {
        assert!(matches!(sys.eigenvalues(m), Err(Error::InvalidParameter { ref key, .. }) if key == "mach"), "{m}");
        assert!(matches!(sys.matrices(m), Err(Error::InvalidParameter { .. })), "{m}");
        assert!(sys.spectrum(m, true).is_err() && sys.max_real_part(m).is_err());
    }
    assert!(sys.eigenvalues(1.5).is_ok());
}

/// One Mach rule: every analysis refuses the same Mach numbers with the same
/// reason, and accepts the top of the range.
#[test]
fn every_analysis_applies_the_same_mach_rule() {
    use aeroplate::ResponseSpec;
    let sys = aeroplate_suite::paper_plate(4, 2, None).validate().unwrap().system().unwrap();
    let reason_of = |r: Result<(), Error>| match r {
        Err(Error::InvalidParameter { key, reason, .. }) => Some((key, reason)),
        _ => None,
    };
    for m in [0.9, 1.0, f64::NAN, 1000.5, 2000.0] {
        let eig = reason_of(sys.eigenvalues(m).map(|_| ())).expect("eigenvalues");
        let track = reason_of(sys.track_branches(&[1.5, m]).map(|_| ())).expect("tracking");
        let resp = reason_of(sys.response(&ResponseSpec::new(m, 0.01, 3)).map(|_| ())).expect("response");
        assert_eq!(eig, track, "{m}");
        assert_eq!(eig, resp, "{m}");
        assert_eq!(eig.0, "mach");
        let range = Config::default().with_value("analysis.mach_max", &format!("{m}")).and_then(|c| c.validate());
        match range {
            Err(Error::InvalidParameter { key, reason, .. }) => {
                assert_eq!(key, "analysis.mach_max");
                // Below 1 the range check may fire first (mach_max > mach_min); above, the rule's reason.
                if m > 1.0 {
                    assert_eq!(reason, eig.1, "{m}");
                }
            }
            other => panic!("analysis.mach_max = {m}: {other:?}"),
        }
    }
    assert!(sys.track_branches(&[999.0, 1000.0]).is_ok());
    assert!(sys.response(&ResponseSpec::new(1000.0, 0.001, 3)).is_ok());
    assert!(sys.eigenvalues(1000.0).is_ok());
}

#[test]
fn studies_refuse_absurd_thread_counts_and_empty_axes() {
    use aeroplate::studies::study::{Axis, Compute, Study};
    let base = aeroplate_suite::paper_plate(4, 2, None);
    let axis = || vec![Axis::parse("control.kd=0,1e5").unwrap()];
    assert!(Study::new(&base.clone().validate().unwrap(), axis(), Compute::CriticalMach, Some(1_000_000)).is_err());
    assert!(Study::new(&base.clone().validate().unwrap(), axis(), Compute::CriticalMach, Some(0)).is_err());
    let empty = vec![Axis { key: "control.kd".into(), values: vec![] }];
    assert!(matches!(
        Study::new(&base.validate().unwrap(), empty, Compute::CriticalMach, None),
        Err(Error::InvalidParameter { .. })
    ));
}

/// A [[layer]] case: one orthotropic material "cf" and plies at `angles`,
/// with `extra` lines in [plate] and `material` overrides in [materials.cf].
fn layered(extra: &str, material: &str, angles: &[&str]) -> String {
    let mut t = format!(
        "[plate]\nlength = 0.5\nwidth = 0.4\n{extra}\n[materials.cf]\nkind = \"orthotropic\"\ne2 = 10e9\ng12 = 5e9\n\
         density = 1600.0\n{material}\n"
    );
    if !material.contains("e1 =") {
        t.push_str("e1 = 140e9\n");
    }
    if !material.contains("nu12 =") {
        t.push_str("nu12 = 0.3\n");
    }
    for a in angles {
        t.push_str(&format!("[[layer]]\nthickness = 0.001\nangle = {a}\nmaterial = \"cf\"\n"));
    }
    t
}

fn layered_key(text: &str) -> String {
    key_of(&Config::from_toml_str(text).unwrap_or_else(|e| panic!("{e}\n{text}")))
}

#[test]
fn layer_stacks_checked_key_by_key() {
    assert!(Config::from_toml_str(&layered("", "", &["0", "90", "90", "0"])).unwrap().validate().is_ok());
    // The stack gives the thickness: plate.thickness or plate.layers with it is an error.
    assert_eq!(layered_key(&layered("thickness = 0.004", "", &["0", "90"])), "plate.thickness");
    assert_eq!(layered_key(&layered("layers = 2", "", &["0", "90"])), "plate.layers");
    // An unknown material, a bad angle, a bad thickness.
    let mut t = layered("", "", &["0"]);
    t.push_str("[[layer]]\nthickness = 0.001\nmaterial = \"steel\"\n");
    let e = Config::from_toml_str(&t).unwrap().validate().unwrap_err();
    assert_eq!(e.parts().map(|p| (p.0, p.1)), Some(("layer.2.material", "\"steel\"")), "{e}");
    assert_eq!(layered_key(&layered("", "", &["0", "nan"])), "layer.2.angle");
    assert_eq!(layered_key(&layered("", "", &["0", "1000"])), "layer.2.angle");
    let bad_t = layered("", "", &["0"]).replace("thickness = 0.001", "thickness = -0.001");
    assert_eq!(layered_key(&bad_t), "layer.1.thickness");
    // Positive definiteness: nu12^2 < E1/E2 (here E1/E2 = 0.5).
    let e = Config::from_toml_str(&layered("", "e1 = 5e9\nnu12 = 0.8", &["0"])).unwrap().validate().unwrap_err();
    assert_eq!(e.parts().map(|p| (p.0, p.1)), Some(("materials.cf.nu12", "0.8")), "{e}");
    // A key of another kind, a missing key.
    assert_eq!(layered_key(&layered("", "youngs_modulus = 1e9", &["0"])), "materials.cf.youngs_modulus");
    assert_eq!(layered_key(&layered("", "", &["0"]).replace("g12 = 5e9\n", "")), "materials.cf.g12");
    // Mindlin needs the transverse shear moduli.
    let mut m = layered("", "", &["0"]);
    m.push_str("[analysis]\ntheory = \"mindlin\"\n");
    assert_eq!(layered_key(&m), "materials.cf.g13");
    // Unsymmetric stacks: the sine basis refuses them naming the stack, the spline accepts them.
    let mut sine = layered("", "", &["0", "90"]);
    sine.push_str("[discretization]\nkind = \"sine\"\n");
    let e = Config::from_toml_str(&sine).unwrap().validate().unwrap_err();
    assert_eq!(e.parts().map(|p| (p.0, p.1)), Some(("layer", "2 plies")), "{e}");
    let mut sp = layered("", "", &["0", "90"]);
    sp.push_str("[discretization]\nkind = \"spline\"\nspans = 6\n");
    assert!(Config::from_toml_str(&sp).unwrap().validate().is_ok());
    // Movable in-plane edges that leave a rigid in-plane motion.
    let mut mv = layered("edges = \"SFSF\"\ninplane = \"movable\"", "", &["0", "90"]);
    mv.push_str("[discretization]\nkind = \"spline\"\nspans = 6\n");
    assert_eq!(layered_key(&mv), "plate.inplane");
    // An isotropic and a gpl material; the gpl one reads [matrix] and [gpl].
    let iso = "[plate]\nlength = 0.5\nwidth = 0.4\n[materials.al]\nkind = \"isotropic\"\nyoungs_modulus = 70e9\n\
               poisson_ratio = 0.3\ndensity = 2700.0\n[materials.g]\nkind = \"gpl\"\nvolume_fraction = 0.01\n\
               [[layer]]\nthickness = 0.001\nmaterial = \"al\"\n[[layer]]\nthickness = 0.002\nmaterial = \"g\"\n\
               [[layer]]\nthickness = 0.001\nmaterial = \"al\"\n";
    let m = Config::from_toml_str(iso).unwrap().validate().unwrap();
    assert!((m.thickness() - 0.004).abs() < 1e-15);
    assert_eq!(
        layered_key(&iso.replace("volume_fraction = 0.01", "volume_fraction = 1.5")),
        "materials.g.volume_fraction"
    );
    assert_eq!(layered_key(&format!("{iso}[matrix]\nthermal_expansion = 1.0\n")).as_str(), "matrix.thermal_expansion");
    // Printed and read back, a layered case is the same case.
    let c = Config::from_toml_str(iso).unwrap();
    assert_eq!(Config::from_toml_str(&c.to_toml_string().unwrap()).unwrap(), c);
}
