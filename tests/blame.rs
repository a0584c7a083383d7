//! Every error names the input at fault, and every result its physics:
//! inputs that would make an assembly fail numerically (a sliver patch, a
//! mesh graded past rounding, a patch thicker than the plate is wide) are
//! refused first naming their key; `[[patch]]` and `[[layer]]` errors name
//! the entry (`patch.N.key`, `layer.N.key`, N from 1); every material is
//! checked; composite keys can be overridden; echoed values are escaped;
//! static divergence is reported as such, and coalescing modes are two
//! distinct modes.

use aeroplate::input::mesh::MAX_SIDE_TO_SPAN;
use aeroplate::input::overrides::Override;
use aeroplate::studies::study::{Axis, Compute, Study};
use aeroplate::{Config, Error, FlutterStatus};

const PATCH: &str = "thickness = 0.001\nc11 = 139e9\nc12 = 77.8e9\nc66 = 30.6e9\ndensity = 7500.0\ne31 = 6.98\n";

fn key(e: &Error) -> &str {
    e.key().unwrap_or_else(|| panic!("no key in {e:?}"))
}

fn refused(c: &Config) -> Error {
    let e = c.validate().expect_err("expected a refusal");
    assert!(e.is_input_error(), "{e}");
    e
}

/// A case with one [patch] at x, y.
fn one_patch(x: [f64; 2], y: [f64; 2]) -> Config {
    let text = format!("[patch]\nx = [{}, {}]\ny = [{}, {}]\n{PATCH}", x[0], x[1], y[0], y[1]);
    Config::from_toml_str(&text).unwrap()
}

#[test]
fn a_sliver_patch_is_refused_naming_its_side() {
    let e = refused(&one_patch([0.2, 0.2 + 1e-9], [0.1, 0.3]));
    assert_eq!(key(&e), "patch.x", "{e}");
    let e = refused(&one_patch([0.2, 0.4], [0.1, 0.1 + 1e-7]));
    assert_eq!(key(&e), "patch.y", "{e}");
    // Two entries whose edges nearly meet: the second is named, as an entry.
    let text = format!(
        "[[patch]]\nx = [0.1, 0.2]\ny = [0.1, 0.3]\n{PATCH}[[patch]]\nx = [0.2000000001, 0.3]\ny = [0.1, 0.3]\nface = \
         \"bottom\"\n{PATCH}"
    );
    let e = refused(&Config::from_toml_str(&text).unwrap());
    assert_eq!(key(&e), "patch.2.x", "{e}");
    // A narrow but resolvable patch (its finest graded span above the bound) runs.
    let fine = one_patch([0.2, 0.21], [0.1, 0.3]).validate().unwrap();
    assert!(0.6 / (0.01 * 0.25f64.powi(2)) <= MAX_SIDE_TO_SPAN);
    assert!(fine.system().is_ok());
}

#[test]
fn a_mesh_graded_past_rounding_names_discretization_levels() {
    // 12 spans of 0.05 m graded by 0.25 per level: 4 levels give a/3072, 5 give a/12288.
    let at = |levels: &str| Config::default().with_value("discretization.levels", levels).unwrap();
    for levels in 5..=12 {
        let e = refused(&at(&levels.to_string()));
        assert_eq!(key(&e), "discretization.levels", "{e}");
    }
    // The grading alone (default levels) is named when it is what was given.
    let e = refused(&Config::default().with_value("discretization.grading", "0.01").unwrap());
    assert_eq!(key(&e), "discretization.grading", "{e}");
    // The last accepted level gives the fundamental frequency of the converged
    // sequence (levels 3 and 4 within 1e-5 of each other, rounding not visible).
    let f1 = |levels: &str| at(levels).validate().unwrap().system().unwrap().natural_modes()[0].omega;
    let (f3, f4) = (f1("3"), f1("4"));
    assert!((f4 / f3 - 1.0).abs() < 1e-5, "{f3} {f4}");
    // A basis grows no finer than that: 18 spans at 4 levels would be a/4608.
    let grown = |levels: &str| {
        let m = at(levels).validate().unwrap();
        m.discretization().grown(m.structure()).is_some()
    };
    assert!(grown("3") && !grown("4"));
}

#[test]
fn a_patch_thicker_than_the_plate_is_wide_is_refused() {
    let e = refused(&Config::default().with_value("patch.thickness", "100").unwrap());
    assert_eq!(key(&e), "patch.thickness", "{e}");
    assert!(Config::default().with_value("patch.thickness", "0.01").unwrap().validate().is_ok());
}

#[test]
fn numerical_failures_of_an_assembly_are_not_blamed_on_a_key() {
    // A validated model whose mass matrix M + Mp is indefinite is the
    // input's fault (the acceleration gain), named as the case gives it.
    let text = format!("[[patch]]\nx = [0.2, 0.4]\ny = [0.1, 0.3]\n{PATCH}ka = -1e5\n");
    let e = Config::from_toml_str(&text).unwrap().validate().unwrap().system().unwrap_err();
    assert_eq!(key(&e), "patch.1.ka", "{e}");
    let e = Config::default().with_value("control.ka", "-1e5").unwrap().validate().unwrap().system().unwrap_err();
    assert_eq!(key(&e), "control.ka", "{e}");
    // A numerical failure stays a numerical failure, with no key.
    let e = Error::NotPositiveDefinite { matrix: "K - sigma M".into(), pivot: Some(3), value: None };
    assert!(!e.is_input_error() && e.is_numerical() && e.key().is_none());
}

fn stack(extra: &str, layers: &[(&str, &str)]) -> String {
    let mut text = format!(
        "[plate]\nlength = 0.6\nwidth = 0.4\n[materials.gr]\nkind = \"orthotropic\"\ne1 = 207e9\ne2 = 5.17e9\ng12 = 2.59e9\nnu12 = 0.25\ndensity = \
         1600.0\n{extra}"
    );
    for (angle, t) in layers {
        text.push_str(&format!("[[layer]]\nthickness = {t}\nangle = {angle}\nmaterial = \"gr\"\n"));
    }
    text
}

#[test]
fn plies_are_named_layer_n_from_one_in_every_error() {
    // A value out of range and a value of the wrong type in the second ply.
    let range = Config::from_toml_str(&stack("", &[("0", "0.001"), ("400", "0.001")])).unwrap();
    assert_eq!(key(&refused(&range)), "layer.2.angle");
    let typed = Config::from_toml_str(&stack("", &[("0", "0.001"), ("\"x\"", "0.001")])).unwrap_err();
    assert_eq!(key(&typed), "layer.2.angle", "{typed}");
    let thin = Config::from_toml_str(&stack("", &[("0", "0.001"), ("0", "1e-12")])).unwrap();
    assert_eq!(key(&refused(&thin)), "layer.2.thickness");
}

#[test]
fn every_material_is_checked_and_needs_a_stack() {
    let unused =
        "[materials.al]\nkind = \"isotropic\"\nyoungs_modulus = -70e9\npoisson_ratio = 0.3\ndensity = 2700.0\n";
    let c = Config::from_toml_str(&stack(unused, &[("0", "0.002"), ("90", "0.002")])).unwrap();
    assert_eq!(key(&refused(&c)), "materials.al.youngs_modulus");
    // [materials] without [[layer]] would silently run the [gpl] plate.
    let c = Config::from_toml_str(&stack("", &[])).unwrap();
    assert_eq!(key(&refused(&c)), "materials");
}

#[test]
fn material_and_ply_keys_are_overridden_as_file_lines() {
    let base = Config::from_toml_str(&stack("", &[("0", "0.002"), ("90", "0.002")])).unwrap();
    let d11 = |c: &Config| c.validate().unwrap().d11();
    // E1 and a ply angle, as if written in the file.
    let stiffer = base.with_value("materials.gr.e1", "300e9").unwrap();
    assert_eq!(stiffer.materials["gr"].e1, Some(300e9));
    assert!(d11(&stiffer) > d11(&base));
    let turned = base.with_value("layer.1.angle", "90").unwrap();
    assert_eq!(turned.layer[0].angle, 90.0);
    let by_file = Config::from_toml_str(&stack("", &[("90", "0.002"), ("90", "0.002")])).unwrap();
    assert_eq!(turned, by_file);
    // Unknown entries and names are unknown keys; bad values name the key.
    for k in ["layer.3.angle", "layer.0.angle", "materials.steel.e1"] {
        let e = base.with_value(k, "1").unwrap_err();
        assert!(matches!(e, Error::UnknownKey { .. }), "{k}: {e:?}");
        assert_eq!(key(&e), k);
    }
    let e = base.with_value("layer.1.angle", "\"x\"").unwrap_err();
    assert_eq!(key(&e), "layer.1.angle", "{e}");
    let e = base.with_value("materials.gr.e1", "-1").unwrap().validate().unwrap_err();
    assert_eq!(key(&e), "materials.gr.e1", "{e}");
    // Study axes take them too.
    let model = base.validate().unwrap();
    let axes = vec![Axis::parse("layer.2.angle=0,45").unwrap(), Axis::parse("materials.gr.e1=150e9,207e9").unwrap()];
    let study = Study::new(&model, axes, Compute::Frequencies, Some(1)).unwrap();
    assert_eq!(study.len(), 4);
    let e = Study::new(&model, vec![Axis::parse("layer.7.angle=0,45").unwrap()], Compute::Frequencies, Some(1));
    assert!(matches!(e, Err(Error::UnknownKey { .. })), "{e:?}");
    let o = Override::parse("materials.gr.nu12=0.3").unwrap();
    assert_eq!(aeroplate::input::overrides::apply(&base, &[o]).unwrap().materials["gr"].nu12, Some(0.3));
}

#[test]
fn control_characters_are_escaped_in_every_message() {
    let mut c = Config::default();
    c.plate.edges = "S\u{0}SS".into();
    let shown = refused(&c).to_string();
    assert!(!shown.chars().any(char::is_control), "{shown:?}");
    assert!(shown.contains("S\\0SS"), "{shown}");
    let e = Config::default().with_value("gpl.pattern", "\u{1b}[31mX").unwrap_err();
    let shown = e.to_string();
    assert!(!shown.contains('\u{1b}') && shown.contains("\\u{1b}[31mX"), "{shown:?}");
    let e = Config::default().with_value("plate.\u{1b}[2J", "1").unwrap_err();
    assert!(!e.to_string().contains('\u{1b}'), "{e}");
    // A parse message keeps its lines (the line and the caret under it).
    let e = Config::from_toml_str("[plate\nlength = 1").unwrap_err();
    assert!(e.to_string().contains('\n'), "{e}");
}

#[test]
fn numbers_in_messages_are_short() {
    let e = refused(&Config::default().with_value("load.nx", "-1e-300").unwrap());
    assert_eq!(key(&e), "load.nx");
    assert!(e.to_string().contains("= -1e-300:") && e.to_string().len() < 200, "{e}");
    assert_eq!(aeroplate::error::approx(0.049999999999999996), "0.05");
    assert_eq!(aeroplate::error::approx(9.999999994736442e-10), "1e-9");
    assert_eq!(aeroplate::error::approx(1.46484375e-4), "0.0001465");
}

/// A free-leading-edge plate (x = 0 and x = a free) on a small spline basis.
fn fsfs() -> Config {
    Config::from_toml_str(
        "[plate]\nedges = \"FSFS\"\n[discretization]\nkind = \"spline\"\nspans = 6\n[modes]\nretained = 12\n",
    )
    .unwrap()
}

#[test]
fn static_divergence_is_its_own_status() {
    let sys = fsfs().validate().unwrap().system().unwrap();
    let r = sys.critical_mach().unwrap();
    assert_eq!(r.status, FlutterStatus::Divergence);
    assert_eq!(r.status.as_str(), "divergence");
    assert_eq!(r.coalescing_modes, None);
    let m = r.critical_mach.unwrap();
    // Independently, from the spectra either side: stable below, and above
    // the eigenvalue that turned unstable is real.
    let growth = |mach: f64| sys.eigenvalues(mach).unwrap().into_iter().max_by(|a, b| a.re.total_cmp(&b.re)).unwrap();
    assert!(growth(m - 1e-3).re < 1e-6 * sys.time_scale(), "{:?}", growth(m - 1e-3));
    let above = growth(m + 1e-3);
    assert!(above.re > 0.0 && above.im == 0.0, "{above:?}");
    let json = serde_json::to_value(&r).unwrap();
    assert_eq!(json["status"], "divergence");
}

#[test]
fn coalescing_modes_are_two_distinct_modes() {
    // A cantilever (CFFF): the half-wave labels of two modes coincide.
    let sys = Config::default().with_value("plate.edges", "CFFF").unwrap().validate().unwrap().system().unwrap();
    let r = sys.critical_mach().unwrap();
    assert_eq!(r.status, FlutterStatus::Flutter);
    let [a, b] = r.coalescing_modes.unwrap();
    assert_eq!(a, b, "the case no longer has coinciding labels: {r:?}");
    let [i, j] = r.coalescing_mode_numbers.expect("coinciding labels come with the modes' numbers");
    assert!(i < j, "{i} {j}");
    let modes = sys.natural_modes();
    for n in [i, j] {
        assert_eq!((modes[n - 1].p, modes[n - 1].q), a);
    }
    // Distinct labels need no numbers (the built-in case: (1,1) and (2,1)).
    let r = Config::default().with_value("discretization.kind", "sine").unwrap();
    let r = r.validate().unwrap().system().unwrap().critical_mach().unwrap();
    let [a, b] = r.coalescing_modes.unwrap();
    assert!(a != b && r.coalescing_mode_numbers.is_none(), "{r:?}");
}

#[test]
fn a_spillover_verdict_near_rounding_is_judged_against_the_eigenvalues_accuracy() {
    // Velocity feedback of the patch's own strain (collocated, dual): Cp is
    // symmetric positive semi-definite, so the loop cannot be unstable
    // (MODEL.md section 13); a huge gain makes the state matrix large and
    // its computed growth rates rounding of that size.
    let c = Config::default().with_value("control.sensor", "patch").unwrap();
    let sys = c.with_value("control.kv", "1e9").unwrap().validate().unwrap().system().unwrap();
    let sp = sys.spillover().unwrap().unwrap();
    let acc = sp.within_rounding.expect("a growth rate above the fixed threshold, within rounding");
    assert!(sp.stable && sp.max_growth_rate > 0.0 && sp.max_growth_rate <= acc, "{sp:?}");
    // An instability far above rounding stays one: velocity feedback of a
    // point sensor away from the patch (growth about 14 1/s).
    let point = Config::default().with_value("control.sensor", "[0.1, 0.1]").unwrap();
    let point = point.with_value("control.kv", "100").unwrap().validate().unwrap().system().unwrap();
    let sp = point.spillover().unwrap().unwrap();
    assert!(!sp.stable && sp.within_rounding.is_none() && sp.max_growth_rate > 1.0, "{sp:?}");
}
