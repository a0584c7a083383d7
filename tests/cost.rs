//! The cost estimate against measured peak memory: each case runs in the
//! CLI binary under `/usr/bin/time` (its maximum resident set), and the
//! estimate is read from the refusal `--max-memory 1` gives. Ignored by
//! default (it needs the release binary and `/usr/bin/time`, and takes
//! about a minute): `cargo nextest run -p aeroplate-suite --test cost
//! --run-ignored only`. The closed-form counts of the estimate are the
//! core's unit tests (crates/core/src/system/cost.rs).

use std::path::PathBuf;
use std::process::Command;

/// `AEROPLATE_BIN`, else `$CARGO_TARGET_DIR/release/aeroplate`, else the
/// workspace's `target/release/aeroplate`.
fn cli_binary() -> PathBuf {
    if let Ok(p) = std::env::var("AEROPLATE_BIN") {
        return p.into();
    }
    let target = std::env::var("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|_| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target"));
    target.join("release/aeroplate")
}

/// Bytes of a shown amount such as `45.5 MiB`.
fn bytes_of(text: &str) -> f64 {
    let (v, unit) = text.split_once(' ').unwrap();
    let scale = match unit {
        "B" => 1.0,
        "KiB" => 1024.0,
        "MiB" => 1024.0 * 1024.0,
        "GiB" => 1024.0 * 1024.0 * 1024.0,
        u => panic!("unit {u}"),
    };
    v.parse::<f64>().unwrap() * scale
}

/// (estimated bytes, measured peak resident bytes) of `args`.
fn estimate_and_peak(bin: &PathBuf, args: &[&str]) -> (f64, f64) {
    let refused = Command::new(bin).args(args).args(["--max-memory", "1"]).output().unwrap();
    let msg = String::from_utf8_lossy(&refused.stderr);
    let at = msg.find("needs an estimated ").expect("a refusal with the estimate") + "needs an estimated ".len();
    let shown: String = msg[at..].split(" of memory").next().unwrap().to_string();
    let estimate = bytes_of(&shown);
    let run = Command::new("/usr/bin/time")
        .args(["-f", "%M"])
        .arg(bin)
        .args(args)
        .args(["--max-memory", "64GiB", "--max-work", "1e16"])
        .output()
        .unwrap();
    assert!(run.status.success(), "{args:?}: {}", String::from_utf8_lossy(&run.stderr));
    let stderr = String::from_utf8_lossy(&run.stderr);
    let kb: f64 = stderr.lines().last().unwrap().trim().parse().unwrap();
    (estimate, kb * 1024.0)
}

#[test]
#[ignore = "measures peak memory of the release CLI binary under /usr/bin/time"]
fn the_estimate_is_within_twice_the_measured_peak_memory() {
    let bin = cli_binary();
    assert!(bin.is_file(), "build the CLI first (cargo build --release -p aeroplate-cli): {}", bin.display());
    let cases: &[&[&str]] = &[
        &["frequencies"],
        &["frequencies", "--set", "discretization.spans=100"],
        &["frequencies", "--set", "discretization.degree=10", "--set", "discretization.spans=100"],
        &["frequencies", "--set", "discretization.kind=sine", "--set", "modes.x=50", "--set", "modes.y=50"],
    ];
    for args in cases {
        let (estimate, peak) = estimate_and_peak(&bin, args);
        let ratio = estimate / peak;
        eprintln!(
            "{args:?}: estimate {:.1} MiB, peak {:.1} MiB, ratio {ratio:.2}",
            estimate / 1048576.0,
            peak / 1048576.0
        );
        assert!((0.5..=2.0).contains(&ratio), "{args:?}: estimate {estimate}, measured peak {peak}");
    }
}
