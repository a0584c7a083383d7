//! What a figure shows, as data: panels of labelled curves and marked
//! points, with axis titles (quantity and unit). The front-ends draw them
//! (the CLI with plotters, Python with matplotlib); the core decides what
//! is plotted. The builders here give the paper's eigenvalue figures (from
//! a [`TrackedSweep`]) and its response figures (from [`ResponseRun`]s).

use crate::analysis::flutter::FlutterStatus;
use crate::analysis::series::ResponseRun;
use crate::analysis::sweep::TrackedSweep;
use crate::studies::study::StudyPoint;
use std::f64::consts::PI;

/// One curve.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Curve {
    /// Legend text.
    pub label: String,
    /// (x, y) points, in order; a front-end skips non-finite points.
    pub points: Vec<(f64, f64)>,
    /// Index into the front-end's palette (curves of one colour belong together).
    pub color: usize,
    /// Draw a dot on every point as well as the line.
    pub dots: bool,
}

/// A marked point, e.g. the flutter point.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Mark {
    /// Legend text.
    pub label: String,
    /// Position.
    pub at: (f64, f64),
}

/// One panel: axes, curves and marks.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Panel {
    /// Caption above the panel.
    pub title: String,
    /// Abscissa: quantity [unit].
    pub x_label: String,
    /// Ordinate: quantity [unit].
    pub y_label: String,
    /// The curves.
    pub curves: Vec<Curve>,
    /// Marked points.
    pub marks: Vec<Mark>,
    /// Draw the line y = 0 (the stability boundary of Re(lambda)).
    pub zero_line: bool,
}

/// The two panels of the paper's eigenvalue figures: Re(lambda) and
/// Im(lambda)/2 pi against Mach, for the lowest `shown` branches of each
/// labelled sweep, with each sweep's flutter marker
/// ([`TrackedSweep::marker`]).
pub fn sweep_panels(title: &str, runs: &[(String, &TrackedSweep)], shown: usize) -> Vec<Panel> {
    let mut re = Panel {
        title: format!("{title}: real parts"),
        x_label: "Mach number Ma [-]".into(),
        y_label: "Re(lambda) [1/s]".into(),
        curves: Vec::new(),
        marks: Vec::new(),
        zero_line: true,
    };
    let mut im = Panel {
        title: format!("{title}: imaginary parts"),
        x_label: "Mach number Ma [-]".into(),
        y_label: "Im(lambda)/2pi [Hz]".into(),
        curves: Vec::new(),
        marks: Vec::new(),
        zero_line: false,
    };
    let single = runs.len() == 1;
    for (r, (label, d)) in runs.iter().enumerate() {
        for (i, b) in d.sweep.branches.iter().take(shown).enumerate() {
            let name = if single {
                format!("mode ({},{})", b.label.0, b.label.1)
            } else {
                format!("({},{}) {label}", b.label.0, b.label.1)
            };
            let color = if single { i } else { r };
            re.curves.push(Curve {
                label: name.clone(),
                points: d.sweep.mach.iter().zip(&b.values).map(|(m, v)| (*m, v.re)).collect(),
                color,
                dots: false,
            });
            im.curves.push(Curve {
                label: name,
                points: d.sweep.mach.iter().zip(&b.values).map(|(m, v)| (*m, v.im / (2.0 * PI))).collect(),
                color,
                dots: false,
            });
        }
        if let Some((m, f)) = d.marker() {
            let tag = if single { String::new() } else { format!(" ({label})") };
            re.marks.push(Mark { label: format!("flutter Ma_c = {m:.3}{tag}"), at: (m, 0.0) });
            im.marks.push(Mark { label: format!("flutter {f:.1} Hz at Ma_c = {m:.3}{tag}"), at: (m, f) });
        }
    }
    vec![re, im]
}

/// The response figure: w(t) (mm) at the first probe, and V0(t) when a run
/// has a patch voltage. With several runs each curve is named by
/// [`ResponseRun::name`], with one by its Mach choice.
pub fn response_panels(title: &str, runs: &[ResponseRun]) -> Vec<Panel> {
    let multi = runs.len() > 1;
    let name = |r: &ResponseRun| if multi { r.name() } else { r.mach_label.clone() };
    let mut out = Vec::new();
    let first = runs.first().and_then(|r| r.response.probes.first());
    let probe = first.map(|p| format!("w({}, {})", p.x, p.y)).unwrap_or_default();
    out.push(Panel {
        title: format!("{title}: {probe}"),
        x_label: "time t [s]".into(),
        y_label: format!("{probe} [mm]"),
        curves: runs
            .iter()
            .enumerate()
            .map(|(i, r)| Curve {
                label: name(r),
                points: match r.response.probes.first() {
                    Some(p) => r.response.time.iter().zip(&p.w).map(|(&t, &w)| (t, 1e3 * w)).collect(),
                    None => Vec::new(),
                },
                color: i,
                dots: false,
            })
            .collect(),
        marks: Vec::new(),
        zero_line: true,
    });
    if runs.iter().any(|r| r.response.voltage.is_some()) {
        out.push(Panel {
            title: format!("{title}: control voltage"),
            x_label: "time t [s]".into(),
            y_label: "V0 = Kd w - Ka w_tt [V]".into(),
            curves: runs
                .iter()
                .enumerate()
                .filter_map(|(i, r)| {
                    r.response.voltage.as_ref().map(|v| Curve {
                        label: name(r),
                        points: r.response.time.iter().copied().zip(v.iter().copied()).collect(),
                        color: i,
                        dots: false,
                    })
                })
                .collect(),
            marks: Vec::new(),
            zero_line: true,
        });
    }
    out
}

/// The y value a study's plot shows for a point: Ma_c (Ma_c <= mach_min
/// shown as mach_min, as the paper's Fig. 4; `None` with no crossing in
/// the range) when `critical_mach`, else the fundamental frequency (Hz).
pub fn plotted(p: &StudyPoint, critical_mach: bool) -> Option<f64> {
    let r = p.outcome.as_ref().ok()?;
    if critical_mach {
        let f = r.flutter.as_ref()?;
        match f.status {
            FlutterStatus::Flutter | FlutterStatus::Divergence => f.critical_mach,
            FlutterStatus::BelowRange => Some(r.mach_min),
            FlutterStatus::NoneInRange => None,
        }
    } else {
        r.frequencies.as_ref()?.first().map(|m| m.frequency_hz)
    }
}
