//! The regimes of a heated or compressed panel in flow (MODEL.md section
//! 14): over a grid of one `[load]` key and Mach numbers, the reduced von
//! Karman model is integrated in time from a small disturbance and its
//! settled motion classified as the flat plate, a static buckled shape, a
//! periodic motion (a limit cycle about the flat or the buckled plate,
//! period k counted by the distinct levels of its maxima) or a motion that
//! repeats no level (chaotic): the classical thermal-flutter chart.
//!
//! The load enters the stiffness linearly on the unloaded plate's modes
//! ([`NonlinearSystem::load_stiffness`]), so the plate past buckling is
//! integrated as well. Each run lasts [`CHART_PERIODS`] periods of the
//! unloaded fundamental; the last quarter is classified. A motion still
//! settling there (near a boundary between regimes) may be counted as
//! chaotic: the chart says what the run did, not what an infinite one would.

use crate::error::{Error, Result};
use crate::model::Model;
use crate::system::nonlinear::NonlinearSystem;
use rayon::prelude::*;
use serde::Serialize;

/// Periods of the unloaded fundamental each run of a chart lasts.
pub const CHART_PERIODS: f64 = 400.0;

/// The largest number of points of one chart (each a run of
/// [`CHART_PERIODS`] periods).
pub const MAX_CHART_POINTS: usize = 10_000;

/// Output samples per fundamental period.
const SAMPLES_PER_PERIOD: f64 = 40.0;

/// The settled motion of one run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Regime {
    /// Decayed to the flat plate (max |w| below 1e-3 h).
    Flat,
    /// At rest in a buckled shape (w varies by less than 1e-4 h).
    Buckled,
    /// A periodic motion: its maxima take at most 8 levels.
    Periodic,
    /// A motion whose maxima repeat no small set of levels.
    Chaotic,
}

/// One point of the chart.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RegimePoint {
    /// The load's value.
    pub value: f64,
    /// Mach number.
    pub mach: f64,
    /// The settled motion (none when the run failed).
    pub regime: Option<Regime>,
    /// max |w| / h at the probe over the classified window.
    pub amplitude: f64,
    /// The mean of w / h at the probe over the window (nonzero about a buckled shape).
    pub mean: f64,
    /// The number of distinct levels of the maxima (a periodic motion's period in cycles).
    pub levels: usize,
    /// Why the run failed, when it did.
    pub error: Option<String>,
}

/// The chart over (value, Mach).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RegimeChart {
    /// The varied key.
    pub key: String,
    /// Modes of the reduced model.
    pub modes: usize,
    /// The points, values slowest.
    pub points: Vec<RegimePoint>,
}

impl Model {
    /// The regimes over `values` of the `[load]` key `key` and `machs`
    /// (module docs), the points in parallel; a failed point keeps its
    /// error and the others their results.
    pub fn regime_chart(&self, key: &str, values: &[f64], machs: &[f64]) -> Result<RegimeChart> {
        if !crate::analysis::nonlinear::postbuckling::LOAD_KEYS.contains(&key) {
            return Err(Error::invalid(
                "vary",
                key,
                format!(
                    "the chart varies one in-plane load: one of {}",
                    crate::analysis::nonlinear::postbuckling::LOAD_KEYS.join(", ")
                ),
            ));
        }
        if values.len().saturating_mul(machs.len()) > MAX_CHART_POINTS {
            return Err(Error::invalid(
                "vary",
                format!("{} x {} points", values.len(), machs.len()),
                format!("a chart takes at most {MAX_CHART_POINTS} points (each a run of {CHART_PERIODS} periods)"),
            ));
        }
        for &m in machs {
            crate::model::piston::check_mach("mach", m)?;
        }
        for &v in values {
            crate::input::checks::finite(key, v)?;
        }
        let (base, kg) = NonlinearSystem::load_stiffness(self, key)?;
        let probe = self.probe_or_default(None)?;
        let grid: Vec<(f64, f64)> = values.iter().flat_map(|&v| machs.iter().map(move |&m| (v, m))).collect();
        let points = grid
            .par_iter()
            .map(|&(v, m)| {
                let mut sys = base.clone();
                sys.stiffen(&(&kg * v));
                match classify(&sys, m, probe) {
                    Ok((regime, amplitude, mean, levels)) => {
                        RegimePoint { value: v, mach: m, regime: Some(regime), amplitude, mean, levels, error: None }
                    }
                    Err(e) => RegimePoint {
                        value: v,
                        mach: m,
                        regime: None,
                        amplitude: 0.0,
                        mean: 0.0,
                        levels: 0,
                        error: Some(e.to_string()),
                    },
                }
            })
            .collect();
        Ok(RegimeChart { key: key.to_string(), modes: base.modes(), points })
    }
}

/// Integrate from a small disturbance (mode 1 to 1% of h, mode 2 to 0.3%)
/// and classify the last quarter of the run.
pub fn classify(sys: &NonlinearSystem, mach: f64, probe: [f64; 2]) -> Result<(Regime, f64, f64, usize)> {
    let n = sys.modes();
    let model = sys.linear().model();
    let h = model.structure().thickness;
    let omega1 = sys.linear().modes().omega[0];
    let period = 2.0 * std::f64::consts::PI / omega1;
    let (a, b) = (model.length(), model.structure().width());
    let mut peak = vec![0.0f64; n.min(2)];
    for i in 1..6 {
        for j in 1..6 {
            let row = sys.w_modal_row(a * i as f64 / 6.0, b * j as f64 / 6.0);
            for (k, p) in peak.iter_mut().enumerate() {
                *p = p.max(row[k].abs());
            }
        }
    }
    let mut z0 = vec![0.0; 2 * n];
    z0[0] = 0.01 * h / peak[0].max(1e-300);
    if n > 1 {
        z0[1] = 0.003 * h / peak[1].max(1e-300);
    }
    let duration = CHART_PERIODS * period;
    let samples = (CHART_PERIODS * SAMPLES_PER_PERIOD) as usize;
    let r = sys.integrate_from(mach, &z0, duration, samples, probe)?;
    let from = 0.75 * duration;
    let window: Vec<f64> = r.time.iter().zip(&r.w_over_h).filter(|(t, _)| **t >= from).map(|(_, w)| *w).collect();
    let in_window = r.peaks.iter().filter(|p| p.0 >= from).map(|p| p.1.abs());
    let amplitude = window.iter().map(|w| w.abs()).chain(in_window).fold(0.0, f64::max);
    let mean = window.iter().sum::<f64>() / window.len().max(1) as f64;
    let (lo, hi) = window.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, u), &w| (l.min(w), u.max(w)));
    let spread = hi - lo;
    if amplitude < 1e-3 {
        return Ok((Regime::Flat, amplitude, mean, 0));
    }
    if spread < 1e-4 {
        return Ok((Regime::Buckled, amplitude, mean, 0));
    }
    // The maxima in the window: peaks above both neighbours.
    let peaks: Vec<(f64, f64)> = r.peaks.iter().copied().filter(|p| p.0 >= from).collect();
    let maxima: Vec<f64> = (0..peaks.len())
        .filter(|&i| {
            let left = i.checked_sub(1).map(|j| peaks[j].1);
            let right = peaks.get(i + 1).map(|p| p.1);
            left.is_none_or(|l| peaks[i].1 > l) && right.is_none_or(|r| peaks[i].1 > r)
        })
        .map(|i| peaks[i].1)
        .collect();
    let mut levels: Vec<f64> = Vec::new();
    for m in &maxima {
        if !levels.iter().any(|l| (l - m).abs() <= 1e-3 * spread) {
            levels.push(*m);
        }
    }
    let regime = if !maxima.is_empty() && levels.len() <= 8 { Regime::Periodic } else { Regime::Chaotic };
    Ok((regime, amplitude, mean, levels.len()))
}
