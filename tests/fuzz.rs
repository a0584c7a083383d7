//! A fuzzer in the suite: valid cases mutated (TOML text and key=value
//! overrides) through parse -> validate -> assemble -> one cheap analysis.
//! Properties: no panic; every input error names a key (a TOML syntax
//! error, which has none, is the only `Parse`); any other failure is a
//! solver error; no NaN or infinity in a returned result. A few thousand
//! cases run in the normal suite; `cargo test --test fuzz -- --ignored`
//! runs a million.

use aeroplate::{Config, Error};
use proptest::prelude::*;
use proptest::test_runner::{Config as Runner, TestRunner};

/// Every key of a case, and some that are not.
const KEYS: &[&str] = &[
    "plate.length",
    "plate.width",
    "plate.thickness",
    "plate.layers",
    "matrix.youngs_modulus",
    "matrix.density",
    "matrix.poisson_ratio",
    "gpl.youngs_modulus",
    "gpl.density",
    "gpl.poisson_ratio",
    "gpl.length",
    "gpl.width",
    "gpl.thickness",
    "gpl.weight_fraction",
    "gpl.pattern",
    "patch.x",
    "patch.y",
    "patch.thickness",
    "patch.c11",
    "patch.c12",
    "patch.c66",
    "patch.density",
    "patch.e31",
    "control.kd",
    "control.ka",
    "control.sensor",
    "flow.air_density",
    "flow.speed_of_sound",
    "flow.aerodynamic_damping",
    "flow.angle",
    "load.nx",
    "load.ny",
    "load.nxy",
    "modes.x",
    "modes.y",
    "modes.retained",
    "modes.target",
    "analysis.mach_min",
    "analysis.mach_max",
    "analysis.mach_step",
    "analysis.tolerance",
    "analysis.theory",
    "analysis.shear_correction",
    "plate.colour",
    "nosuch.key",
    "plate",
    "a.b.c",
];

/// Values of every type and size, hostile ones first.
const VALUES: &[&str] = &[
    "0",
    "-1",
    "1",
    "2",
    "3",
    "0.5",
    "1.5",
    "1e308",
    "-1e308",
    "1e-308",
    "5e-324",
    "nan",
    "inf",
    "-inf",
    "9223372036854775807",
    "-9223372036854775808",
    "1e3",
    "1e-3",
    "0.3",
    "\"X\"",
    "\"O\"",
    "\"A\"",
    "\"mindlin\"",
    "\"kirchhoff\"",
    "true",
    "false",
    "[0.1, 0.2]",
    "[0.1]",
    "[0.1, 0.2, 0.3]",
    "[0.2, 0.4, \"junk\"]",
    "[]",
    "{ relative_error = 0.01 }",
    "{ relative_error = -1 }",
    "\"junk\"",
    "junk",
    "1731",
    "[[1, 2], [3, 4]]",
];

/// The small base every case starts from: a quick basis, patch and control.
fn base() -> Config {
    let mut c = Config::default();
    (c.modes.x, c.modes.y, c.modes.retained) = (Some(3), Some(2), Some(6));
    c
}

/// Whether an input error names a key (a syntax error may not).
fn named(e: &Error, syntax_allowed: bool) -> bool {
    match e {
        Error::InvalidParameter { key, .. } | Error::UnknownKey { key, .. } => !key.is_empty(),
        Error::Parse(msg) => {
            // A type or key error of a TOML text must name its key: only syntax is left unnamed.
            let typed = ["invalid type", "invalid value", "invalid length", "unknown field", "unknown variant"];
            syntax_allowed && !typed.iter().any(|t| msg.contains(t))
        }
        _ => false,
    }
}

fn finite(v: f64) -> bool {
    v.is_finite()
}

/// Validate, assemble and analyse `cfg`; every failure must be typed.
fn check(cfg: &Config) -> Result<(), String> {
    let model = match cfg.validate() {
        Ok(m) => m,
        Err(e) if named(&e, false) => return Ok(()),
        Err(e) => return Err(format!("validate: an error naming no key: {e:?}")),
    };
    // Keep each case cheap: a larger basis is only validated.
    let m = &cfg.modes;
    if m.mx() * m.my() > 12 || cfg.modes.target.is_some() {
        return Ok(());
    }
    match model.buckling() {
        Ok(b) if !(finite(b.load_factor) && b.load_factor > 0.0) => {
            return Err(format!("a buckling load factor that is not finite and positive: {b:?}"))
        }
        Ok(_) => {}
        Err(e) if named(&e, false) || matches!(e, Error::Solver(_)) => {}
        Err(e) => return Err(format!("buckling: {e:?}")),
    }
    let sys = match model.system() {
        Ok(s) => s,
        Err(e) if named(&e, false) || matches!(e, Error::Solver(_)) => return Ok(()),
        Err(e) => return Err(format!("system: {e:?}")),
    };
    for mode in sys.natural_modes() {
        if !(finite(mode.omega) && finite(mode.frequency_hz) && finite(mode.omega_bar)) {
            return Err(format!("a non-finite natural mode {mode:?}"));
        }
    }
    match sys.eigenvalues(model.search().mach_min) {
        Ok(ev) => {
            if let Some(l) = ev.iter().find(|l| !(l.re.is_finite() && l.im.is_finite())) {
                return Err(format!("a non-finite eigenvalue {l:?}"));
            }
        }
        Err(e) if named(&e, false) || matches!(e, Error::Solver(_)) => {}
        Err(e) => return Err(format!("eigenvalues: {e:?}")),
    }
    Ok(())
}

/// One case: overrides on the base, or the base's TOML text with lines replaced.
fn case(overrides: &[(usize, usize)], text_edits: &[(usize, usize)], as_text: bool) -> Result<(), String> {
    if as_text {
        let text = base().to_toml_string().map_err(|e| e.to_string())?;
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        for &(line, value) in text_edits {
            let i = line % lines.len().max(1);
            let l = lines[i].clone();
            lines[i] = match l.split_once(" = ") {
                Some((k, _)) => format!("{k} = {}", VALUES[value % VALUES.len()]),
                None => format!(
                    "{} = {}",
                    KEYS[value % KEYS.len()].rsplit('.').next().unwrap_or("x"),
                    VALUES[line % VALUES.len()]
                ),
            };
        }
        let text = lines.join("\n");
        return match Config::from_toml_str(&text) {
            Ok(cfg) => check(&cfg),
            Err(e) if named(&e, true) => Ok(()),
            Err(e) => Err(format!("from_toml_str: {e:?}")),
        };
    }
    let mut cfg = base();
    for &(k, v) in overrides {
        match cfg.with_value(KEYS[k % KEYS.len()], VALUES[v % VALUES.len()]) {
            Ok(c) => cfg = c,
            Err(e) if named(&e, false) => {}
            Err(e) => return Err(format!("with_value: an error naming no key: {e:?}")),
        }
    }
    check(&cfg)
}

fn run(cases: u32) {
    let mut runner = TestRunner::new(Runner { cases, failure_persistence: None, ..Runner::default() });
    let strategy = (
        proptest::collection::vec((0..KEYS.len(), 0..VALUES.len()), 1..4),
        proptest::collection::vec((0usize..64, 0..VALUES.len()), 1..3),
        any::<bool>(),
    );
    let result = runner.run(&strategy, |(overrides, edits, as_text)| {
        let outcome = std::panic::catch_unwind(|| case(&overrides, &edits, as_text))
            .map_err(|_| "a panic".to_string())
            .and_then(|r| r);
        prop_assert!(outcome.is_ok(), "{:?}", outcome);
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
}

#[test]
fn mutated_cases_never_panic_and_every_error_is_typed() {
    run(3000);
}

#[test]
#[ignore = "a million cases: run with --ignored"]
fn a_million_mutated_cases() {
    run(1_000_000);
}
