//! The adaptive explicit Runge-Kutta pair of Dormand and Prince, 5(4)
//! (Hairer, Norsett and Wanner, Solving ODEs I, section II.5: the
//! coefficients of DOPRI5), with first-same-as-last stages and the
//! standard step-size control. Each accepted step is handed to an
//! observer with both ends and their derivatives, from which it can
//! interpolate (Hermite) or stop the run.

use crate::error::{Error, Result};

/// Tolerances and limits of one integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance of the local error.
    pub rtol: f64,
    /// Absolute tolerance of the local error.
    pub atol: f64,
    /// The largest step.
    pub h_max: f64,
    /// The largest number of steps before the run is refused.
    pub max_steps: usize,
}

/// What an integration cost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Evaluations of the right-hand side.
    pub evaluations: usize,
}

/// One accepted step from (t0, y0, f0) to (t1, y1, f1), f = y'.
#[derive(Debug)]
pub struct Step<'a> {
    /// Start time.
    pub t0: f64,
    /// State at t0.
    pub y0: &'a [f64],
    /// Its derivative.
    pub f0: &'a [f64],
    /// End time.
    pub t1: f64,
    /// State at t1.
    pub y1: &'a [f64],
    /// Its derivative.
    pub f1: &'a [f64],
}

const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
/// The fifth-order solution minus the embedded fourth-order one.
const E: [f64; 7] =
    [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];

/// Integrate y' = f(t, y) from (t0, y0) to t_end. `observe` sees each
/// accepted step and returns false to stop early. Returns the final time,
/// state and the cost; a step size driven below 1e-14 |t| or past
/// `max_steps` is an error, as is a non-finite state.
pub fn integrate(
    mut f: impl FnMut(f64, &[f64], &mut [f64]),
    t0: f64,
    y0: &[f64],
    t_end: f64,
    tol: Tolerances,
    mut observe: impl FnMut(&Step<'_>) -> bool,
) -> Result<(f64, Vec<f64>, Stats)> {
    let n = y0.len();
    let mut stats = Stats::default();
    let mut t = t0;
    let mut y = y0.to_vec();
    let mut k: Vec<Vec<f64>> = vec![vec![0.0; n]; 7];
    f(t, &y, &mut k[0]);
    stats.evaluations += 1;
    // Initial step (Hairer's rule of thumb, simplified).
    let scale = |y: &[f64], i: usize| tol.atol + tol.rtol * y[i].abs();
    let d0 = (0..n).map(|i| (y[i] / scale(&y, i)).powi(2)).sum::<f64>().sqrt() / (n as f64).sqrt();
    let d1 = (0..n).map(|i| (k[0][i] / scale(&y, i)).powi(2)).sum::<f64>().sqrt() / (n as f64).sqrt();
    let mut h = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
    h = h.min(tol.h_max).min(t_end - t0);
    let mut ys = vec![0.0; n];
    let mut y_new = vec![0.0; n];
    while t < t_end {
        if stats.accepted + stats.rejected >= tol.max_steps {
            return Err(Error::invalid(
                "duration",
                crate::error::num(t_end - t0),
                format!(
                    "the integration took more than {} steps by t = {t:.6e} (tolerance {:.1e}): shorten the run",
                    tol.max_steps, tol.rtol
                ),
            ));
        }
        if h < 1e-14 * t.abs().max(1e-300) {
            return Err(Error::NonFinite { what: format!("step size of the time integration at t = {t:.6e}") });
        }
        let last = t + h >= t_end;
        if last {
            h = t_end - t;
        }
        for s in 1..7 {
            for i in 0..n {
                ys[i] = y[i] + h * (0..s).map(|j| A[s][j] * k[j][i]).sum::<f64>();
            }
            let (before, after) = k.split_at_mut(s);
            let _ = before;
            f(t + C[s] * h, &ys, &mut after[0]);
            stats.evaluations += 1;
        }
        // ys holds the fifth-order solution (stage 7 is at it: FSAL).
        y_new.copy_from_slice(&ys);
        let mut err = 0.0;
        for i in 0..n {
            let e = h * (0..7).map(|j| E[j] * k[j][i]).sum::<f64>();
            let sc = tol.atol + tol.rtol * y[i].abs().max(y_new[i].abs());
            err += (e / sc).powi(2);
        }
        let err = (err / n as f64).sqrt();
        if !err.is_finite() {
            return Err(Error::NonFinite { what: format!("state of the time integration at t = {t:.6e}") });
        }
        if err <= 1.0 {
            let t1 = if last { t_end } else { t + h };
            let go = observe(&Step { t0: t, y0: &y, f0: &k[0], t1, y1: &y_new, f1: &k[6] });
            stats.accepted += 1;
            t = t1;
            y.copy_from_slice(&y_new);
            let f_last = k[6].clone();
            k[0].copy_from_slice(&f_last);
            if !go {
                break;
            }
            let fac = if err == 0.0 { 5.0 } else { (0.9 * err.powf(-0.2)).clamp(0.2, 5.0) };
            h = (h * fac).min(tol.h_max);
        } else {
            stats.rejected += 1;
            h *= (0.9 * err.powf(-0.2)).clamp(0.2, 1.0);
        }
    }
    Ok((t, y, stats))
}

/// The cubic Hermite interpolant of a step at time `t` (t0 <= t <= t1).
pub fn hermite(s: &Step<'_>, t: f64, out: &mut [f64]) {
    let h = s.t1 - s.t0;
    let th = (t - s.t0) / h;
    let (h00, h10, h01, h11) = (
        2.0 * th.powi(3) - 3.0 * th * th + 1.0,
        th.powi(3) - 2.0 * th * th + th,
        -2.0 * th.powi(3) + 3.0 * th * th,
        th.powi(3) - th * th,
    );
    for (i, o) in out.iter_mut().enumerate() {
        *o = h00 * s.y0[i] + h * h10 * s.f0[i] + h01 * s.y1[i] + h * h11 * s.f1[i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The harmonic oscillator y'' = -y over 10 periods: the error of the
    /// fifth-order pair falls with the tolerance, and the run stops where
    /// the observer says.
    #[test]
    fn oscillator_error_follows_the_tolerance() {
        let tp = 2.0 * std::f64::consts::PI;
        let mut last = f64::INFINITY;
        for &rtol in &[1e-6, 1e-9, 1e-12] {
            let tol = Tolerances { rtol, atol: rtol, h_max: 1.0, max_steps: 1_000_000 };
            let (t, y, _) = integrate(
                |_, y, d| {
                    d[0] = y[1];
                    d[1] = -y[0];
                },
                0.0,
                &[1.0, 0.0],
                10.0 * tp,
                tol,
                |_| true,
            )
            .unwrap();
            let err = ((y[0] - t.cos()).powi(2) + (y[1] + t.sin()).powi(2)).sqrt();
            assert!(err < 1e3 * rtol, "rtol {rtol}: error {err}");
            assert!(err < last);
            last = err;
        }
        let tol = Tolerances { rtol: 1e-8, atol: 1e-8, h_max: 1.0, max_steps: 100_000 };
        let mut steps = 0;
        let (t, _, stats) = integrate(
            |_, y, d| {
                d[0] = y[1];
                d[1] = -y[0];
            },
            0.0,
            &[1.0, 0.0],
            100.0,
            tol,
            |s| {
                steps += 1;
                s.t1 < 1.0
            },
        )
        .unwrap();
        assert!((1.0..2.0).contains(&t) && steps == stats.accepted);
    }
}
