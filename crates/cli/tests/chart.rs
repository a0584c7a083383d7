//! `aeroplate chart` end to end, on a heated aluminium square (0.3 m, 2 mm,
//! 12 x 4 sine modes, a six-mode von Karman model; a 3 x 3 grid runs in
//! about a second): the CSV columns and the regimes the core measured at
//! four points (flat, a limit cycle about the flat plate, a buckled plate
//! at rest, chaos), the JSON chart, the table's grid, the map, and bad
//! input (exit 2, one message naming the flag, no panic).
#![allow(clippy::unwrap_used)]

mod support;

use serde_json::Value;
use support::{case_file, ok, p, refused_on_one_line as refused};

const CASE: &str = "[plate]\nlength = 0.3\nwidth = 0.3\n[analysis]\nmach_min = 1.5\nmach_max = 60\n\
[materials.al]\nkind = \"isotropic\"\nyoungs_modulus = 70e9\npoisson_ratio = 0.3\ndensity = 2700\n\
thermal_expansion = 23e-6\n[[layer]]\nthickness = 0.002\nmaterial = \"al\"\n[modes]\nx = 12\ny = 4\n\
[nonlinear]\nmodes = 6\n";

fn case() -> (tempfile::TempDir, std::path::PathBuf) {
    case_file("heat.toml", CASE)
}

const VARY: &str = "load.delta_t=0,4.89018,9.78036";
const MACH: &str = "2,5,8";

/// The CSV row at (value, mach), its fields split.
fn row<'a>(rows: &'a [Vec<&'a str>], value: f64, mach: f64) -> &'a [&'a str] {
    rows.iter()
        .find(|r| r[0].parse::<f64>().unwrap() == value && r[1].parse::<f64>().unwrap() == mach)
        .unwrap_or_else(|| panic!("no row at ({value}, {mach})"))
}

#[test]
fn csv_rows_of_the_measured_regimes() {
    let (_dir, file) = case();
    let csv = ok(&["chart", p(&file), "--vary", VARY, "--mach", MACH, "--format", "csv"]);
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap(), "delta_t,mach,regime,amplitude,mean,levels,error");
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 9, "{csv}");
    for r in &rows {
        assert_eq!(r.len(), 7, "{r:?}");
        assert_eq!(r[6], "", "{r:?}: no point fails");
    }
    assert_eq!(row(&rows, 0.0, 2.0)[2], "flat");
    let cycle = row(&rows, 0.0, 8.0);
    assert_eq!((cycle[2], cycle[5]), ("periodic", "1"));
    assert!((cycle[3].parse::<f64>().unwrap() - 0.371499).abs() < 1e-4, "{cycle:?}");
    let buckled = row(&rows, 4.89018, 2.0);
    assert_eq!(buckled[2], "buckled");
    assert!((buckled[4].parse::<f64>().unwrap() - 0.602041).abs() < 1e-4, "{buckled:?}");
    assert_eq!(row(&rows, 9.78036, 5.0)[2], "chaotic");
}

#[test]
fn the_json_chart_the_table_and_the_map() {
    let (dir, file) = case();
    let json: Value =
        serde_json::from_str(&ok(&["chart", p(&file), "--vary", VARY, "--mach", MACH, "--format", "json"])).unwrap();
    assert_eq!(json["key"], "load.delta_t");
    assert_eq!(json["modes"], 6);
    let points = json["points"].as_array().unwrap();
    assert_eq!(points.len(), 9);
    // Values slowest, Mach fastest.
    assert_eq!((points[2]["value"].as_f64(), points[2]["mach"].as_f64()), (Some(0.0), Some(8.0)));
    assert_eq!(points[2]["regime"], "periodic");
    assert_eq!(points[0]["error"], Value::Null);

    let svg = dir.path().join("map.svg");
    let table = ok(&["chart", p(&file), "--vary", VARY, "--mach", MACH, "--plot", p(&svg)]);
    let lines: Vec<&str> = table.lines().collect();
    assert!(lines[1].contains("delta_t \\ Ma"), "{table}");
    let codes = |l: &str| l.split_whitespace().skip(1).map(String::from).collect::<Vec<_>>();
    assert_eq!(codes(lines[2]), ["F", "F", "P"], "{table}");
    assert_eq!(codes(lines[3])[0], "B", "{table}");
    assert_eq!(codes(lines[4])[1], "C", "{table}");
    assert!(lines[5].starts_with("F flat, B buckled"), "{table}");
    let map = std::fs::read_to_string(&svg).unwrap();
    roxmltree::Document::parse(&map).unwrap();
    for label in ["flat", "buckled", "chaotic", "Mach number", "delta_t"] {
        assert!(map.contains(label), "{label} not in the map");
    }
}

#[test]
fn bad_input_is_refused_naming_the_flag() {
    let (_dir, file) = case();
    let f = p(&file);
    refused(&["chart", f, "--vary", "plate.length=1,2", "--mach", "2"], "`--vary`");
    refused(&["chart", f, "--vary", "load.delta_t=1"], "`--mach`");
    refused(&["chart", f, "--mach", "2"], "`--vary`");
    refused(&["chart", f, "--vary", "load.delta_t=1", "--vary", "load.nx=1", "--mach", "2"], "`--vary`");
    refused(&["chart", f, "--vary", "load.delta_t=1", "--mach", "0.5"], "`--mach`");
    refused(&["chart", f, "--vary", "load.delta_t=1", "--mach", "2,x"], "`--mach`");
    refused(&["chart", f, "--vary", "load.delta_t=0:200:1", "--mach", "2:60:0.5"], "`--vary`");
    refused(&["chart", f, "--vary", "load.delta_t=1", "--mach", "2", "--plot", "map.pdf"], "--plot");
}
