//! Studies by continuation (crates/core/src/studies/seeds.rs): a point's
//! finer levels start from its nearest finished neighbour's critical
//! points. Each row must equal the point run alone (a single run, its
//! levels continued from its own coarsest search) to 1e-7 relative in
//! Ma_c and in the extrapolated Ma_c, say which method gave it, and fall
//! back to its own search when its coarsest level finds another branch.

use aeroplate::studies::study::{Axis, Compute, Study, StudyPoint, StudyRow};
use aeroplate::Config;
use std::sync::Mutex;

/// `axis` over the built-in case (the spline levels of its default
/// convergence report), one thread, so that every point after the first
/// has a finished neighbour.
fn study(axis: &str) -> Study {
    let base = Config::default().validate().unwrap();
    Study::new(&base, vec![Axis::parse(axis).unwrap()], Compute::CriticalMach, Some(1)).unwrap().with_convergence(true)
}

/// The rows of `s` as JSON values, in index order.
fn rows(s: &Study) -> Vec<serde_json::Value> {
    let seen = Mutex::new(Vec::<StudyPoint>::new());
    s.run(|p| seen.lock().unwrap().push(p)).unwrap();
    let mut seen = seen.into_inner().unwrap();
    seen.sort_by_key(|p| p.index);
    seen.iter().map(|p| serde_json::to_value(StudyRow { study: s, point: p }).unwrap()).collect()
}

/// A flutter result's coalescing modes.
type Pair = Option<[(usize, usize); 2]>;

/// Point `i` of `s` computed alone, with no shared structure or
/// neighbour: its row and its coalescing modes.
fn alone(s: &Study, i: usize) -> (serde_json::Value, Pair) {
    let p = s.point_without_reuse(i);
    let pair = p.outcome.as_ref().ok().and_then(|r| r.flutter.as_ref()).and_then(|f| f.coalescing_modes);
    (serde_json::to_value(StudyRow { study: s, point: &p }).unwrap(), pair)
}

fn number(row: &serde_json::Value, path: &[&str]) -> f64 {
    let mut v = row;
    for k in path {
        v = &v[*k];
    }
    v.as_f64().unwrap_or_else(|| panic!("{path:?} in {row}"))
}

/// Each row against the point alone: Ma_c, the flutter frequency and the
/// extrapolated Ma_c to `tol` relative; the methods of the rows and the
/// points' coalescing modes.
fn against_single_runs(s: &Study, tol: f64) -> (Vec<String>, Vec<Pair>) {
    let study_rows = rows(s);
    let (mut methods, mut pairs) = (Vec::new(), Vec::new());
    for (i, row) in study_rows.iter().enumerate() {
        let (single, pair) = alone(s, i);
        pairs.push(pair);
        assert_eq!(single["method"], "search", "a single run continues from no neighbour");
        assert_eq!(row["status"], single["status"]);
        for path in [&["critical_mach"][..], &["flutter_frequency_hz"], &["convergence", "extrapolated"]] {
            let (a, b) = (number(row, path), number(&single, path));
            assert!(((a - b) / b).abs() <= tol, "point {i} {path:?}: {a} in the study, {b} alone");
        }
        methods.push(row["method"].as_str().unwrap().to_string());
    }
    (methods, pairs)
}

#[test]
fn a_gain_study_continues_from_its_neighbours_and_equals_single_runs() {
    let s = study("control.kd=0:45000:15000");
    let (methods, _) = against_single_runs(&s, 1e-7);
    // The first point has no finished neighbour; each later one continues
    // its finer levels from the one before.
    assert_eq!(methods, ["search", "continuation", "continuation", "continuation"]);
}

#[test]
fn a_gain_axis_into_spillover_falls_back_to_the_search() {
    // At Kd = 1e7 the closed loop is unstable without flow (below_range at
    // Ma_min): its coarsest level finds no flutter branch to continue, and
    // the next point, back on the flutter branch, continues from the
    // finished point nearest it that flutters.
    let s = study("control.kd=2e6,3e6,1e7");
    let r = rows(&s);
    let status: Vec<&str> = r.iter().map(|row| row["status"].as_str().unwrap()).collect();
    assert_eq!(status, ["flutter", "flutter", "below_range"]);
    let methods: Vec<&str> = r.iter().map(|row| row["method"].as_str().unwrap()).collect();
    assert_eq!(methods, ["search", "continuation", "search"]);
    assert_eq!(r[2], alone(&s, 2).0);
}

#[test]
fn a_structural_axis_whose_coalescing_pair_changes_falls_back_to_the_search() {
    // Yawing the flow reassembles the aerodynamic matrix (a structural
    // axis: each point its own structure) and, past 45 degrees, makes
    // another pair coalesce. 30 degrees continues from 0, 60 (another
    // pair) searches, 90 (the pair of 60) continues from 60.
    let s = study("flow.angle=0,30,60,90");
    let (methods, pairs) = against_single_runs(&s, 1e-7);
    assert_eq!(methods, ["search", "continuation", "search", "continuation"]);
    assert!(pairs[0] == pairs[1] && pairs[1] != pairs[2] && pairs[2] == pairs[3], "{pairs:?}");
}
