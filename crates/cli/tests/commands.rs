//! The CLI end to end: every command and format, the numbers it prints
//! checked against the core library computing the same case directly, the
//! `--vary` grammar, exit statuses, atomic `--output`, plots read back, and
//! `reproduce` writing every file it announces.
#![allow(clippy::unwrap_used)]

use aeroplate::Config;
use assert_cmd::Command;
use serde_json::Value;
use std::collections::HashSet;
use std::ffi::OsStr;

/// 6 x 2 sine modes, all kept: each run well under a second.
const SMALL: [&str; 6] = ["--set", "modes.x=6", "--set", "modes.y=2", "--set", "modes.retained=12"];

fn aeroplate() -> Command {
    Command::cargo_bin("aeroplate").expect("the aeroplate binary")
}

fn run_ok<S: AsRef<OsStr> + std::fmt::Debug>(args: &[S]) -> String {
    let out = aeroplate().args(args).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

/// Exit status and stderr of a run that must fail.
fn run_err<S: AsRef<OsStr> + std::fmt::Debug>(args: &[S]) -> (i32, String) {
    let out = aeroplate().args(args).output().unwrap();
    assert!(!out.status.success(), "{args:?} succeeded");
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.trim_end().lines().count(), 1, "one message: {err}");
    (out.status.code().unwrap(), err)
}

/// `cmd`, the small basis, then `extra`.
fn with(cmd: &str, extra: &[&str]) -> Vec<String> {
    std::iter::once(cmd).chain(SMALL).chain(extra.iter().copied()).map(String::from).collect()
}

fn small_system() -> aeroplate::AeroelasticSystem {
    let mut c = Config::default();
    (c.modes.x, c.modes.y, c.modes.retained) = (Some(6), Some(2), Some(12));
    c.validate().unwrap().system().unwrap()
}

/// Split one CSV line (RFC 4180 quoting: "a, b" is one field, "" a quote).
fn fields(line: &str) -> Vec<String> {
    let (mut out, mut cur, mut quoted, mut chars) = (Vec::new(), String::new(), false, line.chars().peekable());
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => out.push(std::mem::take(&mut cur)),
            _ => cur.push(c),
        }
    }
    assert!(!quoted, "unterminated quote in {line}");
    out.push(cur);
    out
}

fn csv(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let head = fields(lines.next().unwrap());
    (head, lines.map(fields).collect())
}

/// Equal to rounding: the binary and the test may sum in different orders.
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
}

#[test]
fn frequencies_in_every_format_match_the_core() {
    let modes = small_system().natural_modes();
    let (head, rows) = csv(&run_ok(&with("frequencies", &["--format", "csv"])));
    assert_eq!(head, ["index", "p", "q", "omega", "frequency_hz", "omega_bar"]);
    assert_eq!(rows.len(), modes.len());
    for (r, m) in rows.iter().zip(&modes) {
        assert_eq!((r[1].parse::<usize>().unwrap(), r[2].parse::<usize>().unwrap()), (m.p, m.q));
        assert!(close(r[3].parse::<f64>().unwrap(), m.omega));
    }
    let j: Value = serde_json::from_str(&run_ok(&with("frequencies", &["--format", "json"]))).unwrap();
    assert!(close(j["modes"][0]["omega"].as_f64().unwrap(), modes[0].omega));
    let t = run_ok(&with("frequencies", &[]));
    assert!(t.contains("omega_bar") && t.contains(&format!("{:.3}", modes[0].frequency_hz)), "{t}");
}

#[test]
fn flutter_csv_and_json_agree_with_the_core() {
    let r = small_system().critical_mach().unwrap();
    let (head, rows) = csv(&run_ok(&with("flutter", &["--format", "csv"])));
    let col = |name: &str| head.iter().position(|h| h == name).unwrap();
    assert_eq!(rows[0][col("status")], "flutter");
    assert!(close(rows[0][col("critical_mach")].parse::<f64>().unwrap(), r.critical_mach.unwrap()));
    let j: Value = serde_json::from_str(&run_ok(&with("flutter", &["--format", "json"]))).unwrap();
    assert!(close(j["critical_mach"].as_f64().unwrap(), r.critical_mach.unwrap()));
    assert_eq!(j["status"], "flutter");
}

#[test]
fn sweep_rows_are_the_spectrum_and_branches_are_labelled() {
    let sys = small_system();
    let (head, rows) = csv(&run_ok(&with("sweep", &["--mach", "2:4:0.5", "--format", "csv"])));
    assert_eq!(head, ["mach", "branch", "p", "q", "real", "imag", "frequency_hz"]);
    assert_eq!(rows.len(), 5 * sys.dof());
    for r in &rows {
        let mach: f64 = r[0].parse().unwrap();
        let (re, im): (f64, f64) = (r[4].parse().unwrap(), r[5].parse().unwrap());
        let all = sys.eigenvalues(mach).unwrap();
        let near = |z: &aeroplate::c64| (z.re - re).abs() + (z.im - im).abs() <= 1e-9 * z.norm();
        assert!(all.iter().any(near), "({re}, {im}) at Mach {mach} is not an eigenvalue");
        assert!((r[6].parse::<f64>().unwrap() - im / (2.0 * std::f64::consts::PI)).abs() <= 1e-9 * im.abs());
    }
    // Branch 0 starts as the fundamental (1,1).
    assert_eq!((rows[0][1].as_str(), rows[0][2].as_str(), rows[0][3].as_str()), ("0", "1", "1"));
    let j: Value = serde_json::from_str(&run_ok(&with("sweep", &["--mach", "2:4:0.5", "--format", "json"]))).unwrap();
    assert_eq!(j["mach"].as_array().unwrap().len(), 5);
    assert_eq!(j["branches"].as_array().unwrap().len(), sys.dof());
    assert_eq!(j["branches"][0]["real"].as_array().unwrap().len(), 5);
    let t = run_ok(&with("sweep", &["--mach", "2:4:0.5"]));
    assert!(t.contains("(1,1)") && t.contains("Mach"), "{t}");
}

#[test]
fn sweep_plot_svg_parses_and_png_has_its_size() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("s.svg");
    let png = dir.path().join("s.png");
    let svg_s = svg.to_str().unwrap();
    let png_s = png.to_str().unwrap();
    run_ok(&with("sweep", &["--mach", "1.5:10:0.25", "--format", "csv", "--plot", svg_s]));
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let texts: String = doc.descendants().filter_map(|n| n.text()).collect::<Vec<_>>().join("|");
    for needle in ["Mach number Ma [-]", "Re(lambda) [1/s]", "Im(lambda)/2pi [Hz]", "mode (1,1)", "flutter Ma_c"] {
        assert!(texts.contains(needle), "{needle} missing from the SVG text");
    }
    run_ok(&with("sweep", &["--mach", "1.5:10:0.25", "--plot", png_s]));
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    assert_eq!((w, h), (1000, 900));
    // A wrong extension is refused before computing.
    let (code, err) = run_err(&with("sweep", &["--plot", "fig.pdf"]));
    assert_eq!(code, 2);
    assert!(err.contains("--plot") && err.contains("fig.pdf"), "{err}");
}

#[test]
fn study_rows_cover_the_product_and_match_the_core() {
    let text = run_ok(&with(
        "study",
        &[
            "--vary",
            "gpl.pattern=X,O",
            "--vary",
            "gpl.weight_fraction=0.002:0.006:0.002",
            "--compute",
            "both",
            "--format",
            "csv",
        ],
    ));
    let (head, rows) = csv(&text);
    assert_eq!(&head[..4], ["index", "gpl.pattern", "gpl.weight_fraction", "status"]);
    assert_eq!(rows.len(), 6);
    let idx: HashSet<usize> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
    assert_eq!(idx, (0..6).collect());
    let col = |name: &str| head.iter().position(|h| h == name).unwrap();
    for r in &rows {
        let mut c = Config::default();
        (c.modes.x, c.modes.y, c.modes.retained) = (Some(6), Some(2), Some(12));
        let c = c.with_value("gpl.pattern", &r[1]).unwrap().with_value("gpl.weight_fraction", &r[2]).unwrap();
        let sys = c.validate().unwrap().system().unwrap();
        let ma = sys.critical_mach().unwrap().critical_mach.unwrap();
        assert!(close(r[col("critical_mach")].parse::<f64>().unwrap(), ma));
        assert!(close(r[col("f1_hz")].parse::<f64>().unwrap(), sys.natural_modes()[0].frequency_hz));
        // Product order: the first axis varies slowest.
        let i: usize = r[0].parse().unwrap();
        assert_eq!(r[1], if i < 3 { "X" } else { "O" });
    }
    // JSON Lines: one object per point.
    let text = run_ok(&with("study", &["--vary", "control.kd=0,3e5", "--format", "json"]));
    let objs: Vec<Value> = text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(objs.len(), 2);
    assert!(objs.iter().all(|o| o["critical_mach"].as_f64().is_some()));
    let t = run_ok(&with("study", &["--vary", "control.kd=0,3e5"]));
    assert!(t.contains("critical_mach") && t.lines().count() == 3, "{t}");
}

#[test]
fn study_plot_has_a_curve_per_pattern_and_labelled_axes() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("fig4.svg");
    let args = [
        "--preset",
        "fig4",
        "--vary",
        "gpl.weight_fraction=0:0.004:0.002",
        "--vary",
        "gpl.pattern=X,O",
        "--format",
        "csv",
        "--plot",
        svg.to_str().unwrap(),
    ];
    let (head, rows) = csv(&run_ok(&with("study", &args)));
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let texts: Vec<&str> = doc.descendants().filter_map(|n| n.text()).map(str::trim).collect();
    for needle in ["GPL weight fraction g [-]", "critical Mach number Ma_c [-]", "gpl.pattern = X", "gpl.pattern = O"] {
        assert!(texts.contains(&needle), "{needle} missing from the SVG text");
    }
    // Pure epoxy flutters below Mach 1.5: its row says so, and the plot shows it at 1.5 (as the paper's Fig. 4).
    let col = |name: &str| head.iter().position(|h| h == name).unwrap();
    let epoxy = rows.iter().find(|r| r[1] == "0.0" && r[2] == "X").unwrap();
    assert_eq!(epoxy[col("status")], "below_range");
}

#[test]
fn a_failing_point_is_an_error_row_and_the_others_finish() {
    let out = aeroplate()
        .args(with("study", &["--vary", "gpl.weight_fraction=0.004,-0.01,0.006", "--format", "csv"]))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let (head, rows) = csv(&String::from_utf8(out.stdout).unwrap());
    let col = |name: &str| head.iter().position(|h| h == name).unwrap();
    assert_eq!(rows.len(), 3);
    let bad = rows.iter().find(|r| r[0] == "1").unwrap();
    assert_eq!(bad[col("status")], "error");
    assert!(bad[col("error")].contains("gpl.weight_fraction"));
    assert!(rows.iter().filter(|r| r[0] != "1").all(|r| r[col("status")] == "flutter"));
    assert!(String::from_utf8(out.stderr).unwrap().contains("1 of 3 points failed"));
}

#[test]
fn a_study_preset_brings_its_own_axes() {
    // `--preset thermal` alone equals the same study with its axis written out.
    let base = [
        "--preset",
        "thermal",
        "--set",
        "modes.x=6",
        "--set",
        "modes.y=2",
        "--set",
        "modes.retained=12",
        "--no-convergence",
    ];
    let json = |extra: &[&str]| {
        let mut args = vec!["study"];
        args.extend(base);
        args.extend(extra);
        args.extend(["--format", "json", "--threads", "1"]);
        let mut rows: Vec<serde_json::Value> =
            run_ok(&args).lines().map(|l| serde_json::from_str(l).expect("a JSON row")).collect();
        rows.sort_by_key(|r| r["index"].as_u64());
        rows
    };
    let own = json(&[]);
    assert_eq!(own.len(), 13, "load.delta_t = 0:24:2");
    assert_eq!(own, json(&["--vary", "load.delta_t=0:24:2"]));
    assert!(own.iter().all(|r| r["status"] == "flutter"));
    // fig3 is a frequency study: without --compute its rows carry frequencies.
    let f = run_ok(&[
        "study",
        "--preset",
        "fig3",
        "--set",
        "modes.x=4",
        "--set",
        "modes.y=2",
        "--set",
        "modes.retained=8",
        "--format",
        "csv",
    ]);
    assert!(f.lines().next().unwrap().contains("f1_hz"), "{f}");
    // Neither --vary nor a study preset: refused, naming --vary.
    let (code, err) = run_err(&["study"]);
    assert_eq!(code, 2);
    assert!(err.contains("`--vary`") && err.contains("study preset"), "{err}");
}

#[test]
fn vary_grammar_errors_name_the_key_and_exit_2() {
    for (spec, needles) in [
        ("gpl.weight_fraction=0:0.01:0", vec!["gpl.weight_fraction", "zero"]),
        ("gpl.weight_fraction=0:0.01", vec!["gpl.weight_fraction", "START:STOP:STEP"]),
        ("gpl.weight_fraction=0.01:0:0.001", vec!["away"]),
        ("gpl.weight_fraction=a:1:0.1", vec!["START `a`"]),
        ("gpl.weight=0,0.01", vec!["gpl.weight", "unknown field"]),
        ("nosuch.key=1,2", vec!["nosuch"]),
        ("weight_fraction=1,2", vec!["table.field"]),
        ("gpl.pattern", vec!["--vary", "KEY="]),
    ] {
        let (code, err) = run_err(&with("study", &["--vary", spec]));
        assert_eq!(code, 2, "{spec}: {err}");
        for n in needles {
            assert!(err.contains(n), "{spec}: `{n}` not in {err}");
        }
    }
}

#[test]
fn set_preset_and_config_errors() {
    let (code, err) = run_err(&["flutter", "--set", "gpl.weight_fraction=-1"]);
    assert_eq!(code, 2);
    assert!(err.contains("gpl.weight_fraction") && err.contains("-1"), "{err}");
    let (code, err) = run_err(&["frequencies", "--preset", "fig99"]);
    assert_eq!(code, 2);
    assert!(err.contains("fig99") && err.contains("fig4"), "{err}");
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("case.toml");
    std::fs::write(&file, "[plate]\nlength = 0.6\n").unwrap();
    let (code, err) = run_err(&["frequencies", file.to_str().unwrap(), "--preset", "fig5"]);
    assert_eq!(code, 2);
    assert!(err.contains("not both"), "{err}");
}

#[test]
fn presets_list_show_and_run() {
    let list = run_ok(&["preset", "list"]);
    for name in aeroplate::input::presets::NAMES {
        assert!(list.lines().any(|l| l.starts_with(name)), "{name} not listed");
    }
    let shown = run_ok(&["preset", "show", "fig4"]);
    assert_eq!(Config::from_toml_str(&shown).unwrap(), aeroplate::input::presets::preset("fig4").unwrap().config);
    assert!(shown.contains("--vary gpl.weight_fraction="));
    // --preset runs the case: Table 1's plate, X-GPL at g = 1 %.
    let j: Value = serde_json::from_str(&run_ok(&["frequencies", "--preset", "table1", "--format", "json"])).unwrap();
    let direct = aeroplate::input::presets::preset("table1").unwrap().config.validate().unwrap().system().unwrap();
    assert!(close(j["modes"][0]["omega_bar"].as_f64().unwrap(), direct.natural_modes()[0].omega_bar));
}

#[test]
fn output_file_is_written_whole_and_bad_paths_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("f.json");
    let args = with("frequencies", &["--format", "json", "--output", file.to_str().unwrap()]);
    assert_eq!(run_ok(&args), "");
    let direct = run_ok(&with("frequencies", &["--format", "json"]));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), direct);
    // Only the file itself is left in the folder (no temporary).
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    // A file that cannot be written is an I/O failure (exit 1) naming it.
    let (code, err) = run_err(&with("frequencies", &["--output", "/nonexistent-dir/x.csv"]));
    assert_eq!(code, 1);
    assert!(err.contains("cannot write") && err.contains("/nonexistent-dir/x.csv"), "{err}");
}

#[test]
fn reproduce_writes_every_file_it_announces() {
    let dir = tempfile::tempdir().unwrap();
    let out = run_ok(&["reproduce", "--quick", "--output-dir", dir.path().to_str().unwrap()]);
    let files: Vec<&str> = out.lines().map(|l| l.strip_prefix("wrote ").unwrap()).collect();
    for name in [
        "table1.csv",
        "fig3.csv",
        "fig4.svg",
        "fig5.csv",
        "fig6.svg",
        "fig7.csv",
        "fig8.svg",
        "fig9.csv",
        "fig10.svg",
        "fig11.csv",
        "fig12.svg",
        "fig13.csv",
        "fig14.svg",
        "fig15.csv",
        "report.md",
    ] {
        assert!(files.iter().any(|f| f.ends_with(name)), "{name} not announced");
    }
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        assert!(!text.is_empty(), "{f} is empty");
        if f.ends_with(".svg") {
            roxmltree::Document::parse(&text).unwrap();
        }
        if f.ends_with(".csv") {
            let (head, rows) = csv(&text);
            assert!(!rows.is_empty() && rows.iter().all(|r| r.len() == head.len()), "{f}");
        }
    }
    let report = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    for needle in ["Table 1", "Fig. 4", "Fig. 14", "Time responses", "larger basis", "3.09", "0.1385", "Quick run"] {
        assert!(report.contains(needle), "report.md lacks {needle}");
    }
    // Table 1's pure-epoxy (1,1) Kirchhoff value (MODEL.md section 8: 0.0606).
    let (_, rows) = csv(&std::fs::read_to_string(dir.path().join("table1.csv")).unwrap());
    let epoxy = rows.iter().find(|r| r[0] == "epoxy" && r[1] == "1" && r[2] == "1").unwrap();
    assert!((epoxy[3].parse::<f64>().unwrap() - 0.0606).abs() < 5e-5, "{epoxy:?}");
    assert_eq!(epoxy[6], "0.0587");
    // Its Mindlin value against Song et al.'s FSDT 0.0584.
    assert!((epoxy[5].parse::<f64>().unwrap() - 0.0584).abs() < 5e-5, "{epoxy:?}");
    assert_eq!(epoxy[7], "0.0584");
}

#[test]
fn a_reader_closing_the_pipe_ends_the_run_quietly() {
    // `aeroplate study ... | head -1`: once the reader is gone, no error message, status 0.
    use std::io::{BufRead, BufReader};
    use std::process::Stdio;
    let exe = assert_cmd::cargo::cargo_bin("aeroplate");
    let mut child = std::process::Command::new(exe)
        .arg("study")
        .args(SMALL)
        .args(["--vary", "gpl.weight_fraction=0:0.01:0.000005", "--format", "csv", "--threads", "1"])
        .args(["--no-convergence"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap()).read_line(&mut first).unwrap();
    assert!(first.starts_with("index,"), "{first}");
    // The reader (and the pipe) is dropped here; the study has ~2000 rows (over 100 KB, more than a pipe holds) left to write.
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "{:?}", out.status);
    assert_eq!(String::from_utf8_lossy(&out.stderr), "");
}
