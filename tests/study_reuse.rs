//! Studies that share the structure among their points
//! (crates/core/src/studies/reuse.rs) against the same studies with every
//! point and level built from scratch (`Study::with_reuse(false)`): the
//! serialised rows (the JSON Lines of `aeroplate study`, every digit,
//! `eigen_solves` included where a row carries it) must be identical, and
//! the sharing must actually happen (fewer structures than points x levels).
//! (A spline basis' convergence report continues its finer levels from a
//! neighbouring point's critical points: tests/study_continuation.rs.)

use aeroplate::studies::reuse::{Analyses, StructureCache};
use aeroplate::studies::study::{Axis, Compute, PointOverrides, Study, StudyPoint, StudyRow};
use aeroplate::Config;
use std::sync::Mutex;

/// The built-in case (its patch and point sensor) on a small sine basis
/// (12 x 4, 16 retained modes, as the golden study), with `set` overrides.
fn case(set: &[(&str, &str)]) -> Config {
    let mut c = Config::default();
    for (k, v) in [("modes.x", "12"), ("modes.y", "4"), ("modes.retained", "16")].iter().chain(set) {
        c = c.with_value(k, v).unwrap();
    }
    c
}

fn study(base: &Config, axes: &[&str], compute: Compute, convergence: bool, threads: usize) -> Study {
    let axes = axes.iter().map(|a| Axis::parse(a).unwrap()).collect();
    Study::new(&base.validate().unwrap(), axes, compute, Some(threads)).unwrap().with_convergence(convergence)
}

/// Every row of `s` run in parallel, serialised, in index order.
fn rows(s: &Study) -> Vec<String> {
    let seen = Mutex::new(Vec::<StudyPoint>::new());
    s.run(|p| seen.lock().unwrap().push(p)).unwrap();
    let mut seen = seen.into_inner().unwrap();
    seen.sort_by_key(|p| p.index);
    assert_eq!(seen.len(), s.len());
    seen.iter().map(|p| serde_json::to_string(&StudyRow { study: s, point: p }).unwrap()).collect()
}

/// The rows with reuse (2 threads) equal the rows without (1 thread), and
/// each equals the point computed alone without reuse; returns the rows.
fn same_bits(base: &Config, axes: &[&str], compute: Compute, convergence: bool) -> Vec<String> {
    let reuse = study(base, axes, compute, convergence, 2);
    assert!(reuse.reuse, "reuse is the default");
    let plain = study(base, axes, compute, convergence, 1).with_reuse(false);
    let (a, b) = (rows(&reuse), rows(&plain));
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x, y);
    }
    // Every point computed (an error row would compare only messages).
    assert!(a.iter().all(|r| !r.contains("\"status\":\"error\"")), "{a:?}");
    let alone = serde_json::to_string(&StudyRow { study: &plain, point: &plain.point_without_reuse(1) }).unwrap();
    assert_eq!(alone, a[1]);
    a
}

/// Structures built when every point of `s` runs through one cache.
fn structures(s: &Study) -> usize {
    let cache = StructureCache::default();
    for i in 0..s.len() {
        assert!(s.point_in(i, &cache).outcome.is_ok(), "point {i}");
    }
    cache.len()
}

#[test]
fn a_displacement_gain_study_with_convergence_is_bit_identical_and_shares_its_levels() {
    let base = case(&[]);
    let rows = same_bits(&base, &["control.kd=0,1.5e5,3e5"], Compute::Both, true);
    assert!(rows.iter().all(|r| r.contains("\"status\":\"flutter\"") && r.contains("\"convergence\":{")), "{rows:?}");
    // One nonzero gain or three: the same structures (its levels and the
    // doubled retained count), not three times as many.
    let one = structures(&study(&base, &["control.kd=1.5e5"], Compute::Both, true, 1));
    let three = structures(&study(&base, &["control.kd=1e5,1.5e5,3e5"], Compute::Both, true, 1));
    assert_eq!(one, three);
    assert!(one >= 3, "{one} structures: the levels and the retained check");
    // On the spline basis, the finer levels' symbolic LU analyses too: one
    // per level for three nonzero gains as for one; a zero gain drops its
    // term from the pattern, and gets its own.
    let spline = Config::default().with_value("discretization.kind", "\"spline\"").unwrap();
    let spline = spline.with_value("discretization.spans", "8").unwrap();
    let analyses = |axis: &str| {
        let s = study(&spline, &[axis], Compute::CriticalMach, true, 1);
        let cache = StructureCache::default();
        for i in 0..s.len() {
            assert!(s.point_in(i, &cache).outcome.is_ok(), "point {i}");
        }
        cache.analyses()
    };
    let (one, three, with_zero) =
        (analyses("control.kd=1.5e5"), analyses("control.kd=1e5,1.5e5,3e5"), analyses("control.kd=0,1e5,3e5"));
    assert!(one >= 1 && three == one && with_zero == 2 * one, "{one}, {three}, {with_zero}");
}

#[test]
fn a_velocity_gain_study_is_bit_identical() {
    // Direct velocity feedback: an active damping Cp formed again per point.
    let rows = same_bits(&case(&[]), &["control.kv=0,20,40"], Compute::CriticalMach, true);
    assert!(rows[2].contains("spillover"), "{}", rows[2]);
}

#[test]
fn an_acceleration_gain_study_is_bit_identical() {
    // An active mass Mp: the closed-loop mass check per point.
    same_bits(&case(&[]), &["control.ka=0,0.1,0.2"], Compute::CriticalMach, false);
}

#[test]
fn the_second_patch_s_gain_is_bit_identical() {
    // Two patches (the built-in section), the first with a point sensor at
    // its centre and a gain, the second reading its own strain.
    let base = Config::from_toml_str(
        "[modes]\nx = 12\ny = 4\nretained = 16\n\
         [[patch]]\nx = [0.1, 0.2]\ny = [0.1, 0.3]\nkd = 50000\n\
         [[patch]]\nx = [0.35, 0.45]\ny = [0.1, 0.3]\nsensor = \"patch\"\n",
    )
    .unwrap();
    same_bits(&base, &["patch.2.kd=0,1e4,2e4"], Compute::Both, true);
    let s = study(&base, &["patch.2.kd=1e4,2e4"], Compute::CriticalMach, true, 1);
    let one = structures(&study(&base, &["patch.2.kd=1e4"], Compute::CriticalMach, true, 1));
    assert_eq!(structures(&s), one);
}

#[test]
fn flow_and_search_axes_are_bit_identical() {
    let base = case(&[("control.kd", "150000")]);
    same_bits(&base, &["flow.air_density=0.3,0.4135,0.5"], Compute::CriticalMach, true);
    same_bits(&base, &["analysis.mach_step=0.25,0.5,1"], Compute::CriticalMach, true);
}

#[test]
fn a_mixed_structural_and_gain_study_is_bit_identical_in_either_axis_order() {
    let base = case(&[]);
    same_bits(&base, &["gpl.weight_fraction=0,0.005", "control.kd=0,1.5e5"], Compute::Both, true);
    // The gain slowest: the schedule runs the weight fraction slowest.
    same_bits(&base, &["control.kd=0,1.5e5", "gpl.weight_fraction=0,0.005"], Compute::Both, true);
    // Different weight fractions share nothing.
    let one = structures(&study(&base, &["gpl.weight_fraction=0.005"], Compute::CriticalMach, true, 1));
    let two = structures(&study(&base, &["gpl.weight_fraction=0,0.005"], Compute::CriticalMach, true, 1));
    assert_eq!(two, 2 * one);
}

#[test]
fn a_spline_basis_gain_study_is_bit_identical() {
    let mut base = Config::default();
    for (k, v) in [("discretization.kind", "\"spline\""), ("discretization.spans", "4"), ("modes.retained", "12")] {
        base = base.with_value(k, v).unwrap();
    }
    same_bits(&base, &["control.kd=0,1.5e5,3e5"], Compute::Both, false);
    same_bits(&base, &["control.kv=0,30"], Compute::CriticalMach, false);
    // With the convergence report on a spline basis a point's finer levels
    // continue from a finished neighbour's critical points, so its rows
    // equal single runs to the Newton tolerance, not to the bit
    // (tests/study_continuation.rs).
}

/// The points of `grid` as a list of overrides.
fn points_of(grid: &Study) -> Vec<PointOverrides> {
    (0..grid.len()).map(|i| grid.keys_at(i).into_iter().map(String::from).zip(grid.values_at(i)).collect()).collect()
}

/// A row without its `index`.
fn unindexed(row: &str) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_str(row).unwrap();
    v.as_object_mut().unwrap().remove("index");
    v
}

#[test]
fn a_list_of_points_gives_the_grid_s_rows_and_shares_its_structures() {
    let base = case(&[]);
    let model = base.validate().unwrap();
    let axes = ["gpl.weight_fraction=0,0.005", "control.kd=0,1.5e5"];
    let grid = study(&base, &axes, Compute::Both, true, 2);
    let grid_rows = rows(&grid);
    assert!(grid_rows.iter().all(|r| !r.contains("\"status\":\"error\"")), "{grid_rows:?}");
    // The same points as a list: the same rows, every digit.
    let list = Study::from_points(&model, points_of(&grid), Compute::Both, Some(2)).unwrap().with_convergence(true);
    assert_eq!(rows(&list), grid_rows);
    // In another order, gains first, each point's row is its grid row; the
    // schedule runs the points of one weight fraction together.
    let order = [3, 0, 2, 1];
    let shuffled: Vec<PointOverrides> = order.iter().map(|&i| points_of(&grid)[i].clone()).collect();
    let list = Study::from_points(&model, shuffled, Compute::Both, Some(2)).unwrap().with_convergence(true);
    for (row, &i) in rows(&list).iter().zip(&order) {
        assert_eq!(unindexed(row), unindexed(&grid_rows[i]));
    }
    let sched = list.schedule();
    assert_eq!((0..4).map(|p| sched.index_at(p)).collect::<Vec<_>>(), vec![0, 2, 1, 3]);
    assert_eq!((sched.size_of(0), sched.size_of(1)), (2, 2));
    // And the list builds no more structures than the grid does.
    assert_eq!(structures(&list), structures(&grid));
    assert_eq!(rows(&list.clone().with_reuse(false)), rows(&list));
}

#[test]
fn a_structural_axis_shares_the_levels_symbolic_analyses_across_its_groups() {
    // Two weight fractions: two structures, one pattern. The second
    // group's points take the first group's analyses, and the rows are the
    // ones computed without any reuse, to the bit.
    let spline = Config::default().with_value("discretization.kind", "\"spline\"").unwrap();
    let spline = spline.with_value("discretization.spans", "8").unwrap();
    same_bits(&spline, &["gpl.weight_fraction=0.004,0.006"], Compute::CriticalMach, true);
    let s = study(&spline, &["gpl.weight_fraction=0.004,0.006"], Compute::CriticalMach, true, 1);
    let shared = std::sync::Arc::new(Analyses::default());
    let mut kept = Vec::new();
    for i in 0..s.len() {
        let cache = StructureCache::sharing(shared.clone());
        assert!(s.point_in(i, &cache).outcome.is_ok(), "point {i}");
        kept.push(shared.len());
    }
    assert!(kept[0] >= 1 && kept[1] == kept[0], "{kept:?}");
}
