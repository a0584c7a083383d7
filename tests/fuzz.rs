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
        Err(e) if named(&e, false) || e.is_numerical() => {}
        Err(e) => return Err(format!("buckling: {e:?}")),
    }
    let sys = match model.system() {
        Ok(s) => s,
        Err(e) if named(&e, false) || e.is_numerical() => return Ok(()),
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
        Err(e) if named(&e, false) || e.is_numerical() => {}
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

// ---- Structural cases: whole case files built from generated parts
// (plies of materials, patches with their gains and sensors, edges,
// spline keys, loads, theory), each part sensible most of the time and
// hostile now and then.

/// Numbers a generated field takes: sensible ones (each field scales
/// them) and hostile ones.
const HOSTILE: &[&str] = &["0", "-1", "1e308", "-1e308", "5e-324", "nan", "inf", "-inf", "1e-300", "1e12"];

/// A deterministic reader of generated genes.
struct Genes<'a> {
    genes: &'a [u32],
    at: usize,
}

impl Genes<'_> {
    fn next(&mut self) -> u32 {
        let g = self.genes[self.at % self.genes.len()].rotate_left((self.at / self.genes.len()) as u32 * 7);
        self.at += 1;
        g
    }
    /// Whether this draw is hostile (one in `one_in`).
    fn hostile(&mut self, one_in: u32) -> bool {
        self.next().is_multiple_of(one_in)
    }
    fn pick<'b>(&mut self, options: &[&'b str]) -> &'b str {
        options[self.next() as usize % options.len()]
    }
    fn below(&mut self, n: u32) -> u32 {
        self.next() % n.max(1)
    }
    /// A number near `typical` (0.25 to 4 times it), or a hostile one.
    fn number(&mut self, typical: f64) -> String {
        if self.hostile(60) {
            return self.pick(HOSTILE).to_string();
        }
        let f = 0.25 * 16f64.powf(self.below(1000) as f64 / 999.0);
        format!("{:e}", typical * f)
    }
    /// A fraction in [lo, hi].
    fn within(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.below(10_001) as f64 / 10_000.0
    }
}

/// A whole case file from `genes`: plate and edges, the stack (the
/// shorthand, or materials and plies), patches, spline keys, a load, the
/// theory and the basis.
fn structural_case(genes: &[u32]) -> String {
    let mut g = Genes { genes, at: 0 };
    let (a, b) = (0.2 + g.within(0.0, 0.8), 0.2 + g.within(0.0, 0.6));
    let mut t = String::from("[plate]\n");
    t += &format!("length = {}\nwidth = {}\n", if g.hostile(16) { g.number(0.6) } else { a.to_string() }, b);
    let edges: String =
        if g.below(2) == 0 { "SSSS".into() } else { (0..4).map(|_| g.pick(&["S", "S", "C", "F"])).collect() };
    let edges = if g.hostile(20) { g.pick(&["SSS", "SSSSS", "XXXX", "ssss", ""]).to_string() } else { edges };
    t += &format!("edges = \"{edges}\"\n");
    let explicit = g.below(2) == 0;
    if !explicit {
        t += &format!("thickness = {}\nlayers = {}\n", g.number(0.006), 1 + g.below(12));
        t += &format!(
            "[gpl]\npattern = \"{}\"\nweight_fraction = {}\n",
            if g.hostile(20) { "V" } else { g.pick(&["U", "X", "O", "A"]) },
            g.within(0.0, 0.012)
        );
    } else {
        let kinds = 1 + g.below(3);
        for m in 0..kinds {
            t += &format!("[materials.m{m}]\n");
            match g.below(3) {
                0 => {
                    t += "kind = \"isotropic\"\n";
                    t += &format!(
                        "youngs_modulus = {}\npoisson_ratio = {}\ndensity = {}\n",
                        g.number(70e9),
                        g.within(-0.1, 0.52),
                        g.number(2700.0)
                    );
                }
                1 => {
                    t += "kind = \"orthotropic\"\n";
                    t += &format!(
                        "e1 = {}\ne2 = {}\ng12 = {}\nnu12 = {}\ndensity = {}\ng13 = {}\ng23 = {}\n",
                        g.number(140e9),
                        g.number(10e9),
                        g.number(5e9),
                        g.within(0.0, 0.5),
                        g.number(1600.0),
                        g.number(5e9),
                        g.number(3e9)
                    );
                }
                _ => t += &format!("kind = \"gpl\"\nvolume_fraction = {}\n", g.within(-0.02, 1.02)),
            }
            if g.hostile(40) {
                t += &format!("{} = 1.0\n", g.pick(&["e1", "youngs_modulus", "volume_fraction", "colour"]));
            }
        }
        for _ in 0..1 + g.below(6) {
            t += &format!(
                "[[layer]]\nthickness = {}\nangle = {}\nmaterial = \"m{}\"\n",
                g.number(0.001),
                if g.hostile(30) { g.pick(&["1e308", "nan", "inf"]) } else { g.pick(&["0", "90", "45", "-45", "30"]) },
                if g.hostile(30) { kinds } else { g.below(kinds) }
            );
        }
    }
    let patches = g.below(4);
    for _ in 0..patches {
        let (x0, y0) = (g.within(0.0, 0.7 * a), g.within(0.0, 0.7 * b));
        let (x1, y1) = if g.hostile(20) {
            (x0 + g.within(-0.05, 0.5), y0 + g.within(-0.05, 0.5))
        } else {
            (x0 + g.within(0.02, 0.3) * a, y0 + g.within(0.02, 0.3) * b)
        };
        t += &format!("[[patch]]\nx = [{x0}, {x1}]\ny = [{y0}, {y1}]\n");
        let c11 = 1.39e11 * g.within(0.7, 1.4);
        let c12 = if g.hostile(20) { g.number(1.39e11) } else { format!("{:e}", 0.56 * c11) };
        t += &format!(
            "thickness = {}\nc11 = {c11:e}\nc12 = {c12}\nc66 = {}\ndensity = {}\ne31 = {}\n",
            g.number(0.0005),
            g.number(3.06e10),
            g.number(7500.0),
            if g.hostile(20) { g.pick(&["0", "1e5", "nan"]) } else { g.pick(&["-5.2", "5.2"]) }
        );
        if g.below(2) == 0 {
            t += &format!("face = \"{}\"\n", if g.hostile(20) { "side" } else { g.pick(&["top", "bottom"]) });
        }
        for gain in ["kd", "kv", "ka"] {
            if g.below(3) == 0 {
                t += &format!("{gain} = {}\n", g.number(1e3));
            }
        }
        if g.below(3) == 0 {
            let hostile = g.hostile(10);
            let sensor = if hostile {
                g.pick(&["[9.0, 9.0]", "\"point\"", "[0.1]"])
            } else {
                g.pick(&["\"patch\"", "[0.1, 0.1]"])
            };
            t += &format!("sensor = {sensor}\n");
        }
    }
    let theory = g.pick(&["kirchhoff", "kirchhoff", "mindlin"]);
    t += &format!("[analysis]\ntheory = \"{theory}\"\n");
    if g.hostile(8) {
        t += &format!("mach_step = {}\n", g.pick(&["0.01", "1e-4", "0", "-1", "5"]));
    }
    match g.below(3) {
        0 => {
            t += "[discretization]\n";
            let kind = if g.hostile(20) { "other" } else { g.pick(&["auto", "spline", "sine"]) };
            t += &format!("kind = \"{kind}\"\n");
            for key in ["degree", "spans", "levels"] {
                if g.below(2) == 0 {
                    let v = match key {
                        "degree" => g.below(13).to_string(),
                        "spans" => g.pick(&["2", "4", "8", "12", "24", "48", "100", "165", "400", "401", "0"]).into(),
                        _ => g.below(14).to_string(),
                    };
                    t += &format!("{key} = {v}\n");
                }
            }
            if g.below(3) == 0 {
                t += &format!("grading = {}\n", g.pick(&["0.25", "0.5", "0.9", "0", "1", "nan"]));
            }
        }
        1 => {
            t += &format!("[modes]\nx = {}\ny = {}\n", 1 + g.below(60), 1 + g.below(30));
            if g.below(2) == 0 {
                t += &format!("retained = {}\n", g.below(100));
            }
        }
        _ => {}
    }
    if g.below(3) == 0 {
        t += "[load]\n";
        for key in ["nx", "ny", "nxy"] {
            if g.below(2) == 0 {
                t += &format!("{key} = {}\n", if g.below(2) == 0 { "-" } else { "" }.to_string() + &g.number(1e3));
            }
        }
        if g.below(3) == 0 {
            t += &format!("delta_t = {}\n", g.within(-20.0, 20.0));
        }
    }
    t
}

/// The in-process limits of a structural case: small, so that a case the
/// estimate finds costly is refused (and the refusal checked) instead of run.
fn small_limits() -> aeroplate::model::limits::Limits {
    aeroplate::model::limits::Limits { max_memory: 256 << 20, max_work: 3e8 }
}

/// Parse, validate (with small limits) and analyse a structural case:
/// every failure typed, every number finite.
fn structural(genes: &[u32]) -> Result<(), String> {
    let text = structural_case(genes);
    let cfg = match Config::from_toml_str(&text) {
        Ok(c) => c,
        Err(e) if named(&e, true) => return Ok(()),
        Err(e) => return Err(format!("from_toml_str: {e:?}\n{text}")),
    };
    let model = match cfg.validate() {
        Ok(m) => m.with_limits(small_limits()),
        Err(e) if named(&e, false) => return Ok(()),
        Err(e) => return Err(format!("validate: an error naming no key: {e:?}\n{text}")),
    };
    let typed = |e: &Error| named(e, false) || e.is_numerical();
    if !model.structure().prestress.is_zero() {
        match model.buckling() {
            Ok(b) if !(finite(b.load_factor) && b.load_factor > 0.0) => return Err(format!("buckling {b:?}\n{text}")),
            Err(e) if !typed(&e) => return Err(format!("buckling: {e:?}\n{text}")),
            _ => {}
        }
    }
    let sys = match model.system() {
        Ok(s) => s,
        Err(e) if typed(&e) => return Ok(()),
        Err(e) => return Err(format!("system: {e:?}\n{text}")),
    };
    if let Some(m) = sys.natural_modes().iter().find(|m| !(finite(m.omega) && finite(m.frequency_hz))) {
        return Err(format!("a non-finite natural mode {m:?}\n{text}"));
    }
    match sys.eigenvalues(model.search().mach_min) {
        Ok(ev) if ev.iter().any(|l| !(l.re.is_finite() && l.im.is_finite())) => {
            Err(format!("a non-finite eigenvalue\n{text}"))
        }
        Err(e) if !typed(&e) => Err(format!("eigenvalues: {e:?}\n{text}")),
        _ => Ok(()),
    }
}

fn run_structural(cases: u32) {
    let mut runner = TestRunner::new(Runner { cases, failure_persistence: None, ..Runner::default() });
    let result = runner.run(&proptest::collection::vec(any::<u32>(), 48), |genes| {
        let outcome =
            std::panic::catch_unwind(|| structural(&genes)).map_err(|_| "a panic".to_string()).and_then(|r| r);
        prop_assert!(outcome.is_ok(), "{:?}", outcome);
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
}

#[test]
fn structural_cases_never_panic_and_every_error_is_typed() {
    run_structural(400);
}

/// The CLI binary the resource-limited run starts: `AEROPLATE_BIN`, else
/// `$CARGO_TARGET_DIR/release/aeroplate`, else `target/release/aeroplate`
/// of the workspace.
fn cli_binary() -> std::path::PathBuf {
    if let Ok(p) = std::env::var("AEROPLATE_BIN") {
        return p.into();
    }
    let target = std::env::var("CARGO_TARGET_DIR")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|_| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target"));
    target.join("release/aeroplate")
}

/// Genes of case `i` (splitmix64: every case reproducible from its index).
fn genes_of(i: u64) -> Vec<u32> {
    let mut s = i.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(0xD1B5_4A32_D192_ED03);
    (0..48)
        .map(|_| {
            s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = s;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            (z ^ (z >> 31)) as u32
        })
        .collect()
}

/// Run case `i` through the CLI under `ulimit -v` and a timeout: its exit
/// status (`Err` with the case for an abort, a signal or a timeout).
fn limited_case(bin: &std::path::Path, dir: &std::path::Path, i: u64) -> Result<(i32, String), String> {
    let genes = genes_of(i);
    let text = structural_case(&genes);
    let path = dir.join(format!("case{}.toml", i % 64));
    std::fs::write(&path, &text).map_err(|e| e.to_string())?;
    let command: &[&str] = match genes[0] % 6 {
        0 | 1 => &["frequencies"],
        2 => &["flutter", "--no-convergence"],
        3 => &["flutter"],
        4 => &["buckling"],
        _ => &["response", "--mach", "3.0", "--samples", "2001"],
    };
    // 1 GiB of estimate under a 3 GiB address-space limit; 5e10 operations
    // (a second or two) under a 60 s timeout.
    let script = "ulimit -v 3145728; exec timeout 60 \"$@\"";
    let out = std::process::Command::new("sh")
        .args(["-c", script, "sh"])
        .arg(bin)
        .args(command)
        .arg(&path)
        .args(["--max-memory", "1GiB", "--max-work", "5e10"])
        .stdout(std::process::Stdio::null())
        .output()
        .map_err(|e| e.to_string())?;
    let stderr = String::from_utf8_lossy(&out.stderr);
    match out.status.code() {
        Some(c @ 0..=2) => {
            // The key a refusal names (for the tally of what the run exercised).
            let key = stderr.split('`').nth(1).filter(|_| c == 2).unwrap_or("").to_string();
            Ok((c, key))
        }
        Some(124) => Err(format!("case {i} timed out ({command:?}):\n{text}")),
        c => Err(format!("case {i} ended by {c:?} ({command:?}): {stderr}\n{text}")),
    }
}

#[test]
#[ignore = "the CLI under ulimit -v and a timeout: AEROPLATE_FUZZ_CASES (default 100000) cases, built release binary"]
fn structural_cases_under_resource_limits() {
    let bin = cli_binary();
    assert!(bin.is_file(), "build the CLI first (cargo build --release -p aeroplate-cli): {}", bin.display());
    let cases: u64 = std::env::var("AEROPLATE_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(100_000);
    let first: u64 = std::env::var("AEROPLATE_FUZZ_FIRST").ok().and_then(|v| v.parse().ok()).unwrap_or(0);
    let jobs: u64 = std::env::var("AEROPLATE_FUZZ_JOBS").ok().and_then(|v| v.parse().ok()).unwrap_or(2);
    let next = std::sync::atomic::AtomicU64::new(first);
    let counts = std::sync::Mutex::new([0u64; 3]);
    let keys = std::sync::Mutex::new(std::collections::BTreeMap::<String, u64>::new());
    let failures = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for j in 0..jobs {
            let (bin, next, counts, failures, keys) = (&bin, &next, &counts, &failures, &keys);
            s.spawn(move || {
                let dir = std::env::temp_dir().join(format!("aeroplate-fuzz-{}-{j}", std::process::id()));
                std::fs::create_dir_all(&dir).unwrap();
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    if i >= first + cases {
                        break;
                    }
                    match limited_case(bin, &dir, i) {
                        Ok((c, key)) => {
                            counts.lock().unwrap()[c as usize] += 1;
                            if c == 2 {
                                *keys.lock().unwrap().entry(key).or_insert(0) += 1;
                            }
                        }
                        Err(e) => failures.lock().unwrap().push(e),
                    }
                }
                let _ = std::fs::remove_dir_all(&dir);
            });
        }
    });
    let counts = counts.into_inner().unwrap();
    let failures = failures.into_inner().unwrap();
    eprintln!(
        "{} cases from {first}: {} results (exit 0), {} failed analyses (1), {} refusals (2), {} aborts or timeouts",
        cases,
        counts[0],
        counts[1],
        counts[2],
        failures.len()
    );
    let mut keys: Vec<(String, u64)> = keys.into_inner().unwrap().into_iter().collect();
    keys.sort_by_key(|k| std::cmp::Reverse(k.1));
    eprintln!("refusals by key: {:?}", &keys[..keys.len().min(25)]);
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}
