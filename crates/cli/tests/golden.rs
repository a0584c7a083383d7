//! Golden outputs: the JSON that `aeroplate` prints for the cases in
//! tests/golden/cases.txt (the built-in case and two presets, through
//! frequencies, flutter, sweep, study and response) equals the stored file
//! bit for bit. The files were written before the core was reorganised; a
//! change that alters any of them must say so in CHANGELOG.md.

use assert_cmd::Command;
use std::path::PathBuf;

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/golden")
}

#[test]
fn every_golden_case_is_reproduced_bit_for_bit() {
    let dir = golden_dir();
    let cases = std::fs::read_to_string(dir.join("cases.txt")).expect("tests/golden/cases.txt");
    let mut checked = 0;
    let mut failures = Vec::new();
    for line in cases.lines().filter(|l| !l.trim().is_empty() && !l.starts_with('#')) {
        let (name, args) = line.split_once('|').expect("NAME | ARGS");
        let (name, args) = (name.trim(), args.split_whitespace().collect::<Vec<_>>());
        let out = Command::cargo_bin("aeroplate").unwrap().args(&args).output().unwrap();
        assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        let expected = std::fs::read(dir.join(format!("{name}.json"))).expect(name);
        if out.stdout != expected {
            failures.push(name.to_string());
        }
        checked += 1;
    }
    assert!(checked >= 15, "only {checked} golden cases");
    assert!(failures.is_empty(), "outputs differ from tests/golden: {failures:?}");
}
