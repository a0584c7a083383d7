//! Presenting results: aligned tables for people, JSON and CSV for programs
//! (the shapes other tools read are fixed here).

use crate::Format;
use aeroplate::studies::convergence::FlutterConvergence;
use aeroplate::studies::convergence::FlutterReport;
use aeroplate::studies::frequency_convergence::FrequencyConvergence;
use aeroplate::studies::tables::{csv_records, num, Num};
use aeroplate::{AeroelasticSystem, Buckling, FlutterResult, Model};
use serde::Serialize;
use serde_json::json;
use std::fmt::Write;

/// A row of `frequencies --format csv`: one natural mode.
#[derive(Serialize)]
struct ModeRow {
    index: usize,
    p: usize,
    q: usize,
    omega: Num,
    frequency_hz: Num,
    omega_bar: Num,
}

/// The row of `flutter --format csv`: the critical point, its coalescing
/// pair and, with a convergence report, the extrapolation.
#[derive(Serialize)]
struct FlutterRow {
    status: &'static str,
    critical_mach: Option<Num>,
    flutter_frequency_hz: Option<Num>,
    critical_lambda: Option<Num>,
    mode_a_p: Option<usize>,
    mode_a_q: Option<usize>,
    mode_b_p: Option<usize>,
    mode_b_q: Option<usize>,
    modes_x: usize,
    modes_y: usize,
    eigen_solves: usize,
    extrapolated_mach: Option<Num>,
    estimated_error: Option<Num>,
    order: Option<Num>,
    aligned: Option<bool>,
    retained_effect: Option<Num>,
}

/// The row of `buckling --format csv`.
#[derive(Serialize)]
struct BucklingRow {
    load_factor: Num,
    p: usize,
    q: usize,
    critical_nx: Num,
    critical_ny: Num,
    critical_nxy: Num,
    modes_x: usize,
    modes_y: usize,
    residual: Num,
}

/// The structure's natural modes, ascending.
pub fn frequencies(sys: &AeroelasticSystem, conv: &FrequencyConvergence, format: Format) -> String {
    let modes = sys.natural_modes();
    match format {
        Format::Json => format!("{:#}\n", json!({ "modes": to_json(&modes), "convergence": to_json(conv) })),
        Format::Csv => csv_records(modes.iter().enumerate().map(|(i, m)| ModeRow {
            index: i + 1,
            p: m.p,
            q: m.q,
            omega: Num(m.omega),
            frequency_hz: Num(m.frequency_hz),
            omega_bar: Num(m.omega_bar),
        })),
        Format::Table => {
            let (mx, my) = sys.model().discretization().size();
            let what = basis_words(sys.model().discretization().name());
            let mut s = format!("natural frequencies ({mx} x {my} {what}, no flow)\n");
            let _ = writeln!(
                s,
                "{:>4} {:>3} {:>3} {:>14} {:>14} {:>10} {:>10}",
                "#", "p", "q", "omega [rad/s]", "f [Hz]", "omega_bar", "rel. error"
            );
            for (i, m) in modes.iter().enumerate().take(20) {
                let err = conv.relative_error(i, m.omega).map_or_else(|| "-".to_string(), |e| format!("{e:.1e}"));
                let _ = writeln!(
                    s,
                    "{:>4} {:>3} {:>3} {:>14.3} {:>14.3} {:>10.5} {:>10}",
                    i + 1,
                    m.p,
                    m.q,
                    m.omega,
                    m.frequency_hz,
                    m.omega_bar,
                    err
                );
            }
            let sizes: Vec<String> = conv.levels.iter().map(|(x, y)| format!("{x}x{y}")).collect();
            let _ = writeln!(
                s,
                "rel. error: estimated from the levels {} (the mode's omega extrapolated over them)",
                sizes.join(", ")
            );
            if modes.len() > 20 {
                let _ = writeln!(s, "... {} more (use --format json for all)", modes.len() - 20);
            }
            s
        }
    }
}

/// Any serializable result as a JSON value (keys sorted, as printed).
pub fn to_json<T: serde::Serialize + ?Sized>(v: &T) -> serde_json::Value {
    serde_json::to_value(v).unwrap_or(serde_json::Value::Null)
}

/// The critical flutter point, with its convergence report when given.
pub fn flutter(model: &Model, r: &FlutterResult, conv: Option<&FlutterConvergence>, format: Format) -> String {
    let ext = conv.and_then(|c| c.extrapolation);
    match format {
        Format::Json => {
            let s = model.search();
            let doc = FlutterReport {
                result: r,
                mach_range: [s.mach_min, s.mach_max],
                convergence: conv.map(FlutterConvergence::report),
                notes: model.notes(),
            };
            format!("{:#}\n", to_json(&doc))
        }
        Format::Csv => {
            let mode = |i: usize| r.coalescing_modes.map(|m| m[i]);
            csv_records([FlutterRow {
                status: r.status.as_str(),
                critical_mach: num(r.critical_mach),
                flutter_frequency_hz: num(r.flutter_frequency_hz),
                critical_lambda: num(r.critical_lambda),
                mode_a_p: mode(0).map(|m| m.0),
                mode_a_q: mode(0).map(|m| m.1),
                mode_b_p: mode(1).map(|m| m.0),
                mode_b_q: mode(1).map(|m| m.1),
                modes_x: r.modes.0,
                modes_y: r.modes.1,
                eigen_solves: r.eigen_solves,
                extrapolated_mach: num(ext.map(|e| e.limit)),
                estimated_error: num(ext.map(|e| e.error)),
                order: num(ext.and_then(|e| e.order)),
                aligned: conv.map(|c| c.aligned),
                retained_effect: num(conv.and_then(|c| c.retained_effect())),
            }])
        }
        Format::Table => {
            let s = model.search();
            let mut out = format!(
                "flutter search, Mach {} to {} ({} x {} {}, {} eigen-solves)\n",
                s.mach_min,
                s.mach_max,
                r.modes.0,
                r.modes.1,
                basis_words(model.discretization().name()),
                r.eigen_solves
            );
            match r.critical_mach {
                Some(m) if r.status == aeroplate::FlutterStatus::Divergence => {
                    let _ = writeln!(out, "static divergence at Mach {m:.6} (status divergence): a real eigenvalue passes through zero, no flutter frequency and no coalescing pair");
                    if let Some(l) = r.critical_lambda {
                        let _ = writeln!(out, "lambda_cr = zeta a^3/D11  {l:.3}");
                    }
                }
                Some(m) => {
                    let _ = writeln!(out, "critical Mach number   {m:.6}");
                    if let Some(f) = r.flutter_frequency_hz {
                        let _ = writeln!(out, "flutter frequency      {f:.3} Hz");
                    }
                    if let Some(l) = r.critical_lambda {
                        let _ = writeln!(out, "lambda_cr = zeta a^3/D11  {l:.3}");
                    }
                    if let Some(p) = r.coalescing_modes {
                        let numbers = r.coalescing_mode_numbers.map_or(String::new(), |n| {
                            format!(
                                " (structural modes {} and {}: two modes whose half-wave labels coincide)",
                                n[0], n[1]
                            )
                        });
                        let _ = writeln!(
                            out,
                            "coalescing modes       ({},{}) and ({},{}){numbers}",
                            p[0].0, p[0].1, p[1].0, p[1].1
                        );
                    }
                    if let Some(l) = r.flow_angle {
                        let _ = writeln!(out, "flow angle             {l} deg from x");
                    }
                    for u in &r.unresolved_pairs {
                        let [a, b] = u.modes;
                        let _ = writeln!(
                            out,
                            "passed over            ({},{}) and ({},{}) at Mach {:.6}: split {:.3e} Hz in vacuo, within their estimated error {:.3e} Hz, and growing by less than it",
                            a.0, a.1, b.0, b.1, u.mach, u.split_hz, u.accuracy_hz
                        );
                    }
                    if let Some(c) = conv {
                        // Enough decimals to show the estimated error (4 at least).
                        let decimals = c
                            .extrapolation
                            .map_or(4, |e| ((-e.error.max(1e-12).log10()).ceil() as usize + 1).clamp(4, 9));
                        let seq: Vec<String> =
                            c.sequence.iter().map(|((x, y), v)| format!("{x}x{y}: {v:.decimals$}")).collect();
                        let _ = writeln!(out, "convergence            {}", seq.join(", "));
                        if let Some(e) = c.extrapolation {
                            let order =
                                e.order.map(|p| format!("fitted order {p:.2}")).unwrap_or("no order fitted".into());
                            let off = 100.0 * c.relative_error_of_value().unwrap_or(0.0);
                            let off =
                                if off == 0.0 || off >= 0.005 { format!("{off:.2}") } else { format!("{off:.1e}") };
                            let _ = writeln!(
                                out,
                                "extrapolated           {:.decimals$} +- {:.decimals$} (relative {:.1e}; {order}; this basis is {off} % off)",
                                e.limit,
                                e.error,
                                e.error / e.limit.abs()
                            );
                        }
                        if !c.aligned {
                            let why = match c.periods {
                                None if model.discretization().refinement(model.structure()).meshes => "the levels' base spans do not divide the pieces between the patch edges into equal spans, so their meshes are not scaled copies of one another and the sequence can scatter about its trend; spans a multiple of 4 times the smallest count that divides them give a smooth sequence".into(),
                                Some((px, py)) => format!(
                                    "the levels are not multiples of the patch edges' periods ({px} x {py} modes), so the sequence can oscillate about its trend; a basis of whole multiples of them is smoother"
                                ),
                                None => "the patch edges sit at no simple fraction of the plate, so the levels cannot keep their sine phase and the sequence can oscillate about its trend".into(),
                            };
                            let _ = writeln!(out, "note                   {why}");
                        }
                        if let Some(k) = c.retained_check {
                            let _ = writeln!(
                                out,
                                "retained modes         {} (with {}: {:.6}, {:.4} % change)",
                                k.retained,
                                k.doubled,
                                k.critical_mach,
                                100.0 * c.retained_effect().unwrap_or(0.0)
                            );
                        }
                        if let Some(f) = r.refinement_failure {
                            let _ = writeln!(
                                out,
                                "note                   the whole-space refinement was not taken ({}): Ma_c is the reduction's",
                                serde_json::to_value(f).ok().and_then(|v| v.as_str().map(str::to_string)).unwrap_or_default()
                            );
                        }
                        if let (Some(m0), None) = (r.modal_mach, c.retained_check) {
                            let searched = c.sequence.first().map_or(r.modes, |s| s.0);
                            let _ = writeln!(
                                out,
                                "retained modes         {} for the search on {}x{}; Ma_c refined in every coordinate of each level from {m0:.6}",
                                model.retained().unwrap_or(0),
                                searched.0,
                                searched.1
                            );
                        }
                    }
                }
                None => {
                    let _ = writeln!(
                        out,
                        "{}",
                        match r.status {
                            aeroplate::FlutterStatus::BelowRange =>
                                format!("unstable already at Mach {} (status below_range)", s.mach_min),
                            _ => format!("no flutter up to Mach {} (status none_in_range)", s.mach_max),
                        }
                    );
                }
            }
            if let Some(sens) = &r.sensitivities {
                let _ =
                    writeln!(out, "sensitivities          dMa_c/dp at the critical point (implicit function theorem)");
                for (key, v) in sens {
                    let v = v.map_or("not differentiable here".to_string(), |v| format!("{v:.6e}"));
                    let _ = writeln!(out, "  {key:<21} {v}");
                }
                for n in &r.sensitivity_notes {
                    let _ = writeln!(out, "  note: {n}");
                }
            }
            if let Some(c) = &r.controller {
                let _ = writeln!(
                    out,
                    "controller             LQG, {} states, designed on {} modes at Mach {:.6}",
                    c.order, c.design_modes, c.design_mach
                );
            }
            if let Some(sp) = &r.spillover {
                let _ = match (sp.stable, sp.unstable_mode) {
                    (true, _) => match sp.within_rounding {
                        Some(acc) => writeln!(
                            out,
                            "closed loop in vacuo   stable (max Re lambda {:.3e} 1/s, within the eigenvalues' accuracy {acc:.1e} 1/s: no spillover)",
                            sp.max_growth_rate
                        ),
                        None => writeln!(
                            out,
                            "closed loop in vacuo   stable (max Re lambda {:.3e} 1/s: no spillover)",
                            sp.max_growth_rate
                        ),
                    },
                    (false, Some((p, q))) => writeln!(
                        out,
                        "closed loop in vacuo   UNSTABLE without flow (spillover): first unstable mode ({p},{q}) at {:.3} Hz, max growth rate {:.4e} 1/s",
                        sp.unstable_frequency_hz.unwrap_or(f64::NAN),
                        sp.max_growth_rate
                    ),
                    (false, None) => writeln!(
                        out,
                        "closed loop in vacuo   UNSTABLE without flow (spillover), max growth rate {:.4e} 1/s",
                        sp.max_growth_rate
                    ),
                };
            }
            for n in model.notes() {
                let _ = writeln!(out, "note                   {n}");
            }
            out
        }
    }
}

/// The linear buckling point of the case's `[load]`.
pub fn buckling(model: &Model, b: &Buckling, format: Format) -> String {
    let n = &b.critical;
    match format {
        Format::Json => format!("{:#}\n", to_json(b)),
        Format::Csv => csv_records([BucklingRow {
            load_factor: Num(b.load_factor),
            p: b.mode.0,
            q: b.mode.1,
            critical_nx: Num(n.nx),
            critical_ny: Num(n.ny),
            critical_nxy: Num(n.nxy),
            modes_x: b.modes.0,
            modes_y: b.modes.1,
            residual: Num(b.residual),
        }]),
        Format::Table => {
            let l = &model.structure().prestress;
            let mut out = format!(
                "linear buckling under nx = {}, ny = {}, nxy = {} N/m ({} x {} {})\n",
                l.nx,
                l.ny,
                l.nxy,
                b.modes.0,
                b.modes.1,
                basis_words(model.discretization().name())
            );
            // Six decimals, or six significant digits below 1e-3 (never 0.000000).
            let s = b.load_factor;
            let shown = if s.abs() >= 1e-3 || s == 0.0 { format!("{s:.6}") } else { format!("{s:.6e}") };
            let _ = writeln!(out, "load factor s          {shown}");
            let _ =
                writeln!(out, "critical resultants    nx = {:.6e}, ny = {:.6e}, nxy = {:.6e} N/m", n.nx, n.ny, n.nxy);
            let _ = writeln!(out, "buckling mode          ({},{})", b.mode.0, b.mode.1);
            let _ = writeln!(out, "eigen-solver residual  {:.2e}", b.residual);
            if b.load_factor < 1.0 {
                let _ = writeln!(out, "note                   s < 1: the plate has buckled under the given load");
            }
            out
        }
    }
}

/// How a table names the (x, y) size of a discretization: "sine modes", or
/// the spline basis' "spline functions" (w functions along x and y).
pub fn basis_words(name: &str) -> &'static str {
    match name {
        "sine" => "sine modes",
        "spline" => "spline functions",
        _ => "basis functions",
    }
}

/// The basis of `model` in words, e.g. `24 x 8 sine modes, reduced to the
/// lowest 24 structural modes`.
pub fn basis(model: &Model) -> String {
    let (x, y) = model.discretization().size();
    let words = basis_words(model.discretization().name());
    match model.retained() {
        Some(n) => format!("{x} x {y} {words}, reduced to the lowest {n} structural modes"),
        None => format!("{x} x {y} {words}"),
    }
}
