//! Golden outputs: the JSON that `aeroplate` prints for the cases in
//! tests/golden/cases.txt (the built-in case and presets, through
//! frequencies, flutter, sweep, study, response, lco, postbuckling and chart)
//! equals the stored file
//! to [`DIGITS`] significant digits (tests/golden/README.md): the same
//! keys, strings, booleans and integers, and every number within a relative
//! 10^-DIGITS of the stored one, or of the largest magnitude among the
//! numbers beside it (the same list or object), so that rounding noise next
//! to an O(1) value (Re lambda of an undamped mode) is not compared alone.
//! The last bits of a result may differ with the host's SIMD width; the
//! digits shown may not.
//!
//! `AEROPLATE_BLESS=1 cargo test -p aeroplate-cli --test golden` rewrites
//! every file from this build's output instead: a change that alters any
//! of them must say so in CHANGELOG.md.

use assert_cmd::Command;
use serde_json::Value;
use std::path::PathBuf;

/// Significant digits a golden number must keep.
const DIGITS: i32 = 9;

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/golden")
}

/// The JSON documents of an output: one, or one per line (a study's JSON Lines).
fn documents(text: &str) -> Result<Vec<Value>, String> {
    if let Ok(v) = serde_json::from_str::<Value>(text) {
        return Ok(vec![v]);
    }
    text.lines().filter(|l| !l.trim().is_empty()).map(|l| serde_json::from_str(l).map_err(|e| e.to_string())).collect()
}

/// The largest magnitude among the numbers directly in `v` (a list or an object).
fn scale(v: &Value) -> f64 {
    let items: Box<dyn Iterator<Item = &Value>> = match v {
        Value::Array(a) => Box::new(a.iter()),
        Value::Object(o) => Box::new(o.values()),
        _ => return 0.0,
    };
    items.filter_map(Value::as_f64).map(f64::abs).fold(0.0, f64::max)
}

/// Where `got` differs from `want` beyond [`DIGITS`] digits (the first
/// difference, with its path), `None` when they agree; `s` is the
/// largest magnitude beside them.
fn differ(path: &str, want: &Value, got: &Value, s: f64) -> Option<String> {
    match (want, got) {
        (Value::Number(a), Value::Number(b)) if a.is_f64() || b.is_f64() => {
            let (x, y) = (a.as_f64()?, b.as_f64()?);
            let tol = 10f64.powi(-DIGITS) * x.abs().max(y.abs()).max(s);
            ((x - y).abs() > tol).then(|| format!("{path}: {y} instead of {x}"))
        }
        (Value::Array(a), Value::Array(b)) => {
            if a.len() != b.len() {
                return Some(format!("{path}: {} items instead of {}", b.len(), a.len()));
            }
            let s = scale(want).max(scale(got));
            a.iter().zip(b).enumerate().find_map(|(i, (x, y))| differ(&format!("{path}[{i}]"), x, y, s))
        }
        (Value::Object(a), Value::Object(b)) => {
            if !a.keys().eq(b.keys()) {
                let keys = |o: &serde_json::Map<String, Value>| o.keys().cloned().collect::<Vec<_>>().join(",");
                return Some(format!("{path}: keys {} instead of {}", keys(b), keys(a)));
            }
            let s = scale(want).max(scale(got));
            a.iter().find_map(|(k, x)| differ(&format!("{path}.{k}"), x, &b[k], s))
        }
        _ => (want != got).then(|| format!("{path}: {got} instead of {want}")),
    }
}

/// The difference between a stored output and a new one, `None` when they agree.
fn compare(want: &str, got: &str) -> Option<String> {
    let (a, b) = match (documents(want), documents(got)) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(e), _) => return Some(format!("stored file is not JSON: {e}")),
        (_, Err(e)) => return Some(format!("output is not JSON: {e}")),
    };
    if a.len() != b.len() {
        return Some(format!("{} documents instead of {}", b.len(), a.len()));
    }
    a.iter().zip(&b).enumerate().find_map(|(i, (x, y))| differ(&format!("#{i}"), x, y, 0.0))
}

#[test]
fn every_golden_case_is_reproduced_to_its_digits() {
    let dir = golden_dir();
    let bless = std::env::var("AEROPLATE_BLESS").is_ok_and(|v| v == "1");
    let cases = std::fs::read_to_string(dir.join("cases.txt")).expect("tests/golden/cases.txt");
    let mut checked = 0;
    let mut failures = Vec::new();
    for line in cases.lines().filter(|l| !l.trim().is_empty() && !l.starts_with('#')) {
        let (name, args) = line.split_once('|').expect("NAME | ARGS");
        let (name, args) = (name.trim(), args.split_whitespace().collect::<Vec<_>>());
        let out = Command::cargo_bin("aeroplate").unwrap().args(&args).output().unwrap();
        assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        let file = dir.join(format!("{name}.json"));
        if bless {
            std::fs::write(&file, &out.stdout).expect(name);
        } else {
            let expected = std::fs::read_to_string(&file).expect(name);
            if let Some(d) = compare(&expected, &String::from_utf8_lossy(&out.stdout)) {
                failures.push(format!("{name}: {d}"));
            }
        }
        checked += 1;
    }
    assert!(checked >= 15, "only {checked} golden cases");
    assert!(failures.is_empty(), "outputs differ from tests/golden:\n{}", failures.join("\n"));
}

#[test]
fn the_comparison_keeps_its_digits_and_nothing_else() {
    let same = |a: &str, b: &str| compare(a, b).is_none();
    // Within 9 digits, and rounding noise beside a large value in a list.
    assert!(same(r#"{"x": 3.141592653589793}"#, r#"{"x": 3.1415926535897936}"#));
    assert!(same(r#"{"v": [1e-15, 700.0]}"#, r#"{"v": [-3e-14, 700.0]}"#));
    assert!(same("{\"a\":1}\n{\"a\":2.5}\n", "{\"a\":1}\n{\"a\":2.5000000001}\n"));
    // A change in the 8th digit, an integer, a key, a string or a length is not.
    assert!(!same(r#"{"x": 3.14159265}"#, r#"{"x": 3.14159268}"#));
    assert!(!same(r#"{"n": 12}"#, r#"{"n": 13}"#));
    assert!(!same(r#"{"x": 1.0}"#, r#"{"y": 1.0}"#));
    assert!(!same(r#"{"s": "flutter"}"#, r#"{"s": "divergence"}"#));
    assert!(!same(r#"{"v": [1.0, 2.0]}"#, r#"{"v": [1.0]}"#));
    assert!(!same(r#"{"v": 1e-15}"#, r#"{"v": 3e-14}"#));
    assert!(!same(r#"{"v": null}"#, r#"{"v": 1.0}"#));
}
