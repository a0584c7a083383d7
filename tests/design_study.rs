//! The design study of the paper's plate (`aeroplate::studies::design_study`)
//! on the quick basis: each design at least as good as where it started
//! (the paper's design for Kd), every design within the paper's voltage
//! budget and stable without flow, re-checked converged; the position
//! scan against independent single runs.
#![allow(clippy::unwrap_used)]

use aeroplate::studies::design_study::design_study;
use aeroplate::Config;

#[test]
fn the_quick_study_improves_on_the_paper_within_its_voltage() {
    let s = design_study(true).unwrap();
    assert_eq!(s.designs.len(), 2);
    assert!(s.paper_voltage > 0.0 && (s.voltage_mach - 0.9 * s.paper_mach).abs() < 1e-12);
    for d in &s.designs {
        let r = &d.report;
        assert_eq!(r.status, "optimal", "{}", d.name);
        let v = r.voltage.unwrap();
        assert!(v.value <= s.paper_voltage * (1.0 + 1e-12), "{}: {v:?}", d.name);
        assert_eq!(r.check_feasible, Some(true), "{}", d.name);
        assert!(r.critical_mach.unwrap() >= r.start_mach.unwrap(), "{}", d.name);
    }
    // Displacement feedback starts at the paper's design: it can only gain.
    assert!(s.designs[0].gained.unwrap() >= 0.0);
    // The scan is single runs of the paper's gain at each position.
    let p = &s.scan[6];
    let mut c = Config::default();
    (c.modes.x, c.modes.y, c.modes.retained) = (Some(8), Some(4), None);
    c.analysis.mach_max = 20.0;
    let c = c.with_value("control.kd", "3e5").unwrap();
    let alone = c.validate().unwrap().system().unwrap().critical_mach().unwrap().critical_mach;
    assert!((p.x - 0.3).abs() < 1e-12);
    // (x = 0.15 + 6 x 0.025 rounds to 0.3 + 4e-17: the same to 1e-12.)
    assert!((p.critical_mach.unwrap() - alone.unwrap()).abs() < 1e-12 * s.paper_mach);
    assert_eq!(alone, Some(s.paper_mach));
    // LQG: the centred default design is a single run of it; the best
    // position of the scan is at least as good; the 4-mode design with a
    // fast estimator spills over on the 32 modes it is checked on.
    assert_eq!(s.lqg.len(), 5);
    let lqg = c
        .with_value("control.kd", "0")
        .unwrap()
        .with_value("control.ka", "0")
        .unwrap()
        .with_value("control.kind", "\"lqg\"")
        .unwrap();
    let alone = lqg.validate().unwrap().system().unwrap().critical_mach().unwrap();
    // (The moved patch's edges, 0.3 -+ 0.1, round to 0.2 - 3e-17: the same to 1e-12.)
    let close = |a: Option<f64>, b: Option<f64>| (a.unwrap() - b.unwrap()).abs() < 1e-12 * a.unwrap();
    assert!(close(alone.critical_mach, s.lqg[0].critical_mach), "{:?} {:?}", alone.critical_mach, s.lqg[0]);
    assert!(close(alone.controller.map(|c| c.design_mach), s.lqg[0].design_mach));
    assert!(s.lqg[1].critical_mach.unwrap() >= s.lqg[0].critical_mach.unwrap());
    // Within the paper's voltage: a larger control weight, the same positions.
    for (k, row) in [(2, 0), (3, 1)] {
        assert!(s.lqg[k].peak_voltage.unwrap() <= s.paper_voltage, "{:?}", s.lqg[k]);
        assert!(s.lqg[k].control_weight > s.lqg[row].control_weight && s.lqg[k].x == s.lqg[row].x);
    }
    assert_eq!((s.lqg[4].modes, s.lqg[4].status.as_str()), (4, "below_range"));
    assert_eq!(s.lqg[4].spillover_stable, Some(false));
}
