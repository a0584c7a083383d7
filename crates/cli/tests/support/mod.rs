//! Helpers the CLI's large-deflection tests share (`lco`, `postbuckling`,
//! `chart`): a case file in a temporary directory, the binary, a run that
//! must succeed and one that must be refused.
#![allow(dead_code, clippy::unwrap_used)]

use assert_cmd::Command;
use std::path::{Path, PathBuf};

/// `text` written to `name` in a fresh temporary directory (kept alive by
/// the returned guard).
pub fn case_file(name: &str, text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    std::fs::write(&path, text).unwrap();
    (dir, path)
}

/// The `aeroplate` binary.
pub fn aeroplate() -> Command {
    Command::cargo_bin("aeroplate").expect("the aeroplate binary")
}

/// A run that succeeds: its stdout.
pub fn ok(args: &[&str]) -> String {
    let out = aeroplate().args(args).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

/// A refused run: exit status 2, nothing on stdout, no panic, stderr naming `needle`.
pub fn refused(args: &[&str], needle: &str) -> String {
    let out = aeroplate().args(args).output().unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(out.stdout.is_empty(), "{args:?}: wrote a result");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: `{needle}` not in {err}");
    err
}

/// [`refused`] with the message on one line.
pub fn refused_on_one_line(args: &[&str], needle: &str) -> String {
    let err = refused(args, needle);
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    err
}

/// A path as the argument it is.
pub fn p(path: &Path) -> &str {
    path.to_str().unwrap()
}
