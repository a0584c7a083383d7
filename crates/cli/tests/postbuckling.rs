//! `aeroplate postbuckling` end to end, on a heated aluminium square
//! (0.3 m, 2 mm, sliding edges, 12 x 12 sine modes, a one-mode von Karman
//! model: a run takes well under a second): the CSV columns, the buckling
//! temperature and the one-mode centre deflection against their closed
//! forms, the two mirror branches, the flat plate's stability on either
//! side of the buckling value, the JSON report, the table, the plot, and
//! bad input (exit 2, one message naming the flag or key, no panic).
#![allow(clippy::unwrap_used)]

mod support;

use serde_json::Value;
use support::{case_file, ok, p, refused_on_one_line as refused};

/// The heated square of tests/nonlinear.rs.
const CASE: &str = "[plate]\nlength = 0.3\nwidth = 0.3\ninplane = \"SSSS\"\n[materials.al]\nkind = \"isotropic\"\n\
youngs_modulus = 70e9\npoisson_ratio = 0.3\ndensity = 2700.0\nthermal_expansion = 23e-6\n\
[[layer]]\nthickness = 0.002\nmaterial = \"al\"\n[modes]\nx = 12\ny = 12\n[nonlinear]\nmodes = 1\n";

fn case() -> (tempfile::TempDir, std::path::PathBuf) {
    case_file("heat.toml", CASE)
}

/// pi^2 h^2 (1/a^2 + 1/b^2) / (12 (1 + nu) alpha).
fn critical() -> f64 {
    let (h, a, nu, alpha) = (0.002f64, 0.3f64, 0.3, 23e-6);
    std::f64::consts::PI.powi(2) * h * h * (2.0 / (a * a)) / (12.0 * (1.0 + nu) * alpha)
}

/// The one-mode centre deflection at dT = 2 dT_cr: sqrt((dT/dT_cr - 1) / 1.31625).
const AT_TWICE: f64 = 0.871627;

/// The values below, at and above the buckling temperature: 1 K and 2 dT_cr.
fn vary() -> String {
    format!("load.delta_t=1,{}", 2.0 * 2.445090)
}

/// (value, centre_deflection, stable, branch) of each CSV row.
fn rows(text: &str) -> (String, Vec<(f64, f64, bool, u64)>) {
    let mut lines = text.lines();
    let head = lines.next().unwrap().to_string();
    let rows = lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), 4, "{l}");
            (f[0].parse().unwrap(), f[1].parse().unwrap(), f[2].parse().unwrap(), f[3].parse().unwrap())
        })
        .collect();
    (head, rows)
}

#[test]
fn csv_rows_against_the_closed_forms() {
    let (_dir, file) = case();
    let (head, rows) = rows(&ok(&["postbuckling", p(&file), "--vary", &vary(), "--format", "csv"]));
    assert_eq!(head, "delta_t,centre_deflection,stable,branch");
    // Below: the flat plate alone, stable. Above: the flat plate unstable, and the two mirror branches.
    assert_eq!(rows.len(), 4, "{rows:?}");
    assert_eq!((rows[0].0, rows[0].1, rows[0].2, rows[0].3), (1.0, 0.0, true, 0));
    let above: Vec<_> = rows[1..].iter().collect();
    assert!(above.iter().all(|r| (r.0 - 2.0 * 2.445090).abs() < 1e-12));
    let flat = above.iter().find(|r| r.3 == 0).unwrap();
    assert_eq!((flat.1, flat.2), (0.0, false));
    let one = above.iter().find(|r| r.3 == 1).unwrap();
    let two = above.iter().find(|r| r.3 == 2).unwrap();
    assert!((one.1 - AT_TWICE).abs() < 1e-5, "{one:?}");
    assert_eq!(two.1, -one.1);
    assert!(one.2 && two.2, "the buckled branches are stable: {above:?}");
}

#[test]
fn the_json_report_and_the_table() {
    let (_dir, file) = case();
    let json: Value =
        serde_json::from_str(&ok(&["postbuckling", p(&file), "--vary", &vary(), "--format", "json"])).unwrap();
    assert_eq!(json["key"], "load.delta_t");
    assert_eq!(json["modes"], 1);
    let vc = json["critical"].as_f64().unwrap();
    assert!((vc - critical()).abs() < 1e-5, "{vc} vs {}", critical());
    assert!((vc - 2.445090).abs() < 1e-5);
    assert!(json["stop"].as_str().unwrap().contains("largest requested"), "{}", json["stop"]);
    let points = json["points"].as_array().unwrap();
    assert_eq!(points.len(), 4);
    let one = points.iter().find(|p| p["branch"] == 1).unwrap();
    assert!((one["centre_deflection"].as_f64().unwrap() - AT_TWICE).abs() < 1e-5);
    for key in ["value", "centre_deflection", "stable", "branch"] {
        assert!(one.get(key).is_some(), "{key} missing");
    }
    // The traced branch leaves the buckling point upward and is stable.
    let branch = json["branch"].as_array().unwrap();
    assert!(branch.len() > 5);
    assert!(branch.iter().all(|p| p["branch"] == 1 && p["stable"] == true));
    assert!(branch.iter().all(|p| p["value"].as_f64().unwrap() > vc - 1e-9));
    // The table heads with the key, the buckling value, the modes and the stop.
    let t = ok(&["postbuckling", p(&file), "--vary", &vary()]);
    let head = t.lines().next().unwrap();
    for needle in ["load.delta_t", "2.445090", "1 modes", "largest requested"] {
        assert!(head.contains(needle), "{needle} not in {head}");
    }
    assert_eq!(t.lines().count(), 2 + 4, "{t}");
    assert!(t.contains("0.871627") && t.contains("-0.871627"), "{t}");
}

#[test]
fn a_range_a_compression_and_more_modes() {
    let (_dir, file) = case();
    let (_, r) = rows(&ok(&["postbuckling", p(&file), "--vary", "load.delta_t=0:4:1", "--format", "csv"]));
    // 0, 1, 2 K flat and stable; 3, 4 K: flat unstable and two branches each.
    assert_eq!(r.len(), 3 + 2 * 3);
    assert!(r.iter().filter(|r| r.0 < 2.445090).all(|r| r.3 == 0 && r.2));
    assert!(r.iter().filter(|r| r.0 > 2.445090 && r.3 == 0).all(|r| !r.2));
    // A compression N_x: negative values, buckling at -4 pi^2 D / b^2.
    let args = ["postbuckling", p(&file), "--vary", "load.nx=-40000,-10000", "--set", "nonlinear.modes=4"];
    let (head, r) = rows(&ok(&[&args[..], &["--format", "csv"]].concat()));
    assert_eq!(head, "nx,centre_deflection,stable,branch");
    assert_eq!(r.len(), 3 + 1, "{r:?}");
    assert!(r.iter().any(|r| r.0 == -40000.0 && r.3 == 1 && r.1 > 0.5));
    assert!(r.iter().any(|r| r.0 == -10000.0 && r.3 == 0 && r.2));
}

#[test]
fn the_plot_draws_both_branches() {
    let (dir, file) = case();
    let svg = dir.path().join("pb.svg");
    ok(&["postbuckling", p(&file), "--vary", "load.delta_t=0:6:0.5", "--plot", p(&svg), "--format", "csv"]);
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let texts: String = doc.descendants().filter_map(|n| n.text()).collect::<Vec<_>>().join("|");
    for needle in [
        "temperature rise delta_t [K]",
        "centre deflection",
        "buckled plate (stable)",
        "flat plate (stable)",
        "flat plate (unstable)",
        "requested loads",
        "buckling delta_t",
    ] {
        assert!(texts.contains(needle), "{needle} missing from the SVG text");
    }
    let png = dir.path().join("pb.png");
    ok(&["postbuckling", p(&file), "--vary", "load.delta_t=4", "--plot", p(&png)]);
    assert_eq!(&std::fs::read(&png).unwrap()[1..4], b"PNG");
    refused(&["postbuckling", p(&file), "--vary", "load.delta_t=4", "--plot", "pb.pdf"], "--plot");
}

#[test]
fn bad_input_is_refused_naming_the_flag_or_key() {
    let (_dir, file) = case();
    let f = p(&file);
    refused(&["postbuckling", f, "--vary", "plate.length=1:2:1"], "`--vary`");
    let err = refused(&["postbuckling", f], "`--vary`");
    assert!(err.contains("load.delta_t"), "{err}");
    refused(&["postbuckling", f, "--vary", "load.nx=1", "--vary", "load.ny=1"], "`--vary`");
    refused(&["postbuckling", f, "--vary", "load.delta_t"], "`--vary`");
    refused(&["postbuckling", f, "--vary", "load.delta_t=4:1:1"], "`load.delta_t`");
    refused(&["postbuckling", f, "--vary", "load.delta_t=1,x"], "`load.delta_t`");
    refused(&["postbuckling", f, "--vary", "load.delta_t=1,inf"], "`load.delta_t`");
    refused(&["postbuckling", f, "--vary", "load.delta_t=4", "--set", "nonlinear.modes=0"], "nonlinear.modes");
    refused(&["postbuckling", f, "--vary", "load.delta_t=4", "--set", "plate.lenght=1"], "plate.lenght");
}
