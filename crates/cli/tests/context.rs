//! Every error after validation names the case it concerns: the file and
//! the `--set` / `--vary` that made it. Echoed values cannot drive the
//! terminal; `reproduce` checks all its targets before writing any; static
//! divergence is reported under its own status.

use assert_cmd::Command;
use std::path::Path;
use std::process::Output;

fn bin() -> Command {
    Command::cargo_bin("aeroplate").unwrap()
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const PATCH: &str = "thickness = 0.001\nc11 = 139e9\nc12 = 77.8e9\nc66 = 30.6e9\ndensity = 7500.0\ne31 = 6.98\n";

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn errors_after_validation_carry_the_file_and_the_overrides() {
    let dir = tempfile::tempdir().unwrap();
    let entries = write(dir.path(), "entries.toml", &format!("[[patch]]\nx = [0.2, 0.4]\ny = [0.1, 0.3]\n{PATCH}"));
    // M + Mp indefinite: found on assembly, blamed on the entry's own gain.
    let o = run(&["frequencies", &entries, "--set", "patch.1.ka=-1e5"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains(&format!("{entries} (--set patch.1.ka=-1e5): ")) && e.contains("`patch.1.ka`"), "{e}");
    assert!(!e.contains("control.ka"), "{e}");
    // Buckling without a load, a study's unknown axis, a past-buckling refusal.
    let plain = write(dir.path(), "plain.toml", "[plate]\nlength = 0.6\nwidth = 0.4\n");
    let e = stderr(&run(&["buckling", &plain]));
    assert!(e.starts_with(&format!("aeroplate: {plain}: ")) && e.contains("`load`"), "{e}");
    let e = stderr(&run(&["study", &plain, "--vary", "plate.nothing=1,2"]));
    assert!(e.contains(&format!("{plain} (--vary plate.nothing=1,2): ")), "{e}");
    let e = stderr(&run(&["frequencies", &plain, "--set", "load.nx=-1e9"]));
    assert!(e.contains(&format!("{plain} (--set load.nx=-1e9): ")) && e.contains("`load`"), "{e}");
    // A study point that fails names the file too.
    let o = run(&["study", &plain, "--vary", "plate.length=0.6,-1", "--compute", "frequencies"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains(&format!("{plain} (--vary plate.length=0.6,-1): ")), "{e}");
    // The built-in case says so.
    let e = stderr(&run(&["frequencies", "--set", "patch.thickness=100"]));
    assert!(e.contains("the built-in case (--set patch.thickness=100): invalid `patch.thickness`"), "{e}");
}

#[test]
fn control_characters_are_escaped_in_messages() {
    let dir = tempfile::tempdir().unwrap();
    let edges = write(dir.path(), "edges.toml", "[plate]\nedges = \"S\\u0000SS\"\n");
    for o in [
        run(&["frequencies", &edges]),
        run(&["frequencies", "--set", "gpl.pattern=\u{1b}[2J\u{1b}[31mX"]),
        run(&["frequencies", "--set", "plate.\u{1b}]0;title\u{7}=1"]),
    ] {
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{e}");
        let body = e.trim_end_matches('\n');
        assert!(!body.chars().any(char::is_control), "{e:?}");
    }
}

#[test]
fn reproduce_checks_every_target_before_writing_any() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    // The last figure written is a symbolic link.
    std::os::unix::fs::symlink(dir.path().join("elsewhere"), out.join("fig15.svg")).unwrap();
    let o = run(&["reproduce", "--quick", "--output-dir", out.to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("fig15.svg") && e.contains("symbolic link"), "{e}");
    let left: Vec<_> = std::fs::read_dir(&out).unwrap().map(|f| f.unwrap().file_name()).collect();
    assert_eq!(left, ["fig15.svg"], "nothing else may be written");
    assert!(!dir.path().join("elsewhere").exists());
}

#[test]
fn static_divergence_is_reported_as_divergence() {
    let dir = tempfile::tempdir().unwrap();
    let case = write(
        dir.path(),
        "fsfs.toml",
        "[plate]\nedges = \"FSFS\"\n[discretization]\nkind = \"spline\"\nspans = 6\n[modes]\nretained = 12\n",
    );
    let o = run(&["flutter", &case, "--no-convergence", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["status"], "divergence", "{v}");
    assert!(v["critical_mach"].as_f64().is_some_and(|m| m > 1.5 && m < 10.0), "{v}");
    assert!(v["coalescing_modes"].is_null(), "{v}");
    let table = String::from_utf8(run(&["flutter", &case, "--no-convergence"]).stdout).unwrap();
    assert!(table.contains("static divergence at Mach") && !table.contains("\nflutter frequency"), "{table}");
}
