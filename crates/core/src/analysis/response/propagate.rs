//! The exact propagator of a time response (the method is in the module
//! documentation of [`crate::analysis::response`]): the load's exosystem
//! and its switching events, the augmented system z = [y; e], its matrix
//! exponential over each sample step, and the outputs at every sample.

use crate::analysis::response::{Load, LoadShape, ProbeResponse, Response, ResponseSpec, MAX_RESPONSE_VALUES};
use crate::error::{Error, Result};
use crate::linalg::expm::expm;
use crate::system::aeroelastic::AeroelasticSystem;
use faer::{Col, Mat};
use std::f64::consts::PI;

impl Load {
    /// Exosystem state while the load is on, from its switch-on time.
    pub(super) fn exo_on(&self) -> Vec<f64> {
        match self.shape {
            LoadShape::Harmonic { phase, .. } => vec![phase.sin(), phase.cos()],
            _ => vec![1.0],
        }
    }

    /// The switching events (time, exosystem state after it), in time order.
    pub(super) fn switches(&self) -> Vec<(f64, Vec<f64>)> {
        let mut s = vec![(self.start, self.exo_on())];
        if let LoadShape::Pulse { duration } = self.shape {
            s.push((self.start + duration, vec![0.0]));
        }
        s
    }
}

/// Which sample step (t_{k-1}, t_k] each switching event falls in, as
/// (k, time): an event within 1e-9 steps of a sample is taken at the sample;
/// events at t = 0 have k = 0 (applied before the first sample), events
/// after the record are dropped.
fn schedule(events: Vec<(f64, Vec<f64>)>, time: &[f64]) -> Vec<(usize, f64, Vec<f64>)> {
    let last = (time.len() - 1) as f64;
    let h = time[time.len() - 1] / last;
    events
        .into_iter()
        .filter_map(|(t, e)| {
            let x = t / h;
            let near = x.round();
            let (k, t) = if (x - near).abs() <= 1e-9 { (near, f64::NAN) } else { (x.ceil(), t) };
            (k <= last).then(|| (k as usize, if t.is_nan() { time[k as usize] } else { t }, e))
        })
        .collect()
}

impl AeroelasticSystem {
    /// The time response of [`ResponseSpec`] (MODEL.md section 7), exact at
    /// every sample (see the module documentation for the method).
    ///
    /// Errors: a non-supersonic or non-finite Mach number, a non-positive
    /// duration, fewer than 2 samples or more than [`MAX_RESPONSE_VALUES`]
    /// values, a probe outside the plate, a bad initial state or load, and a
    /// response that overflows (far above the flutter point).
    pub fn response(&self, spec: &ResponseSpec) -> Result<Response> {
        // ---- input checks
        spec.check()?;
        let duration = spec.duration;
        let ns = spec.samples;
        let (a, b) = (self.model().length(), self.model().width());
        let probes: Vec<[f64; 2]> = if spec.probes.is_empty() { vec![[a / 2.0, b / 2.0]] } else { spec.probes.clone() };
        for p in &probes {
            let shown = format!("({}, {})", p[0], p[1]);
            if !p[0].is_finite() || !p[1].is_finite() {
                return Err(Error::invalid("probe", shown, "must be finite numbers"));
            }
            if p[0] < 0.0 || p[0] > a || p[1] < 0.0 || p[1] > b {
                return Err(Error::invalid("probe", shown, format!("must lie on the plate [0, {a}] x [0, {b}]")));
            }
        }
        if let Some(l) = &spec.load {
            l.check()?;
        }
        let nb = self.assembled().dof();
        // time, pressure, one voltage per patch (at least one column), probes, coordinates.
        let voltages = self.model().structure().patches.len().max(1);
        let per_sample = 2 + voltages + probes.len() + if spec.coordinates { 2 * nb } else { 0 };
        if ns.saturating_mul(per_sample) > MAX_RESPONSE_VALUES {
            return Err(Error::invalid(
                "samples",
                ns,
                format!(
                    "{ns} samples x {per_sample} outputs exceed the limit of {MAX_RESPONSE_VALUES} values \
                     (use fewer samples, or drop the coordinates)"
                ),
            ));
        }
        self.model().check_cost(&spec.request(self.model()))?;

        // ---- the augmented system z = [y; e]
        let (zeta, mu) = if spec.aerodynamics {
            let p = self.piston(spec.mach);
            (p.zeta, p.mu)
        } else {
            (0.0, 0.0)
        };
        let n = self.dof();
        let w1 = self.time_scale();
        let gf = self.modal_load();
        let y0 = self.initial_state(&spec.initial, zeta, &gf)?;
        let ne = match spec.load.map(|l| l.shape) {
            None => 0,
            Some(LoadShape::Harmonic { .. }) => 2,
            Some(_) => 1,
        };
        // With an LQG compensator its states (starting at zero) follow the
        // plate's: z = [y; x; e].
        let comp = self.model().compensator();
        let m = 2 * n + comp.map_or(0, |c| c.order());
        let d = m + ne;
        let a_state = match comp {
            Some(c) => self.joined(c).state(zeta, mu),
            None => self.scaled_state(&(0..n).collect::<Vec<_>>(), zeta, mu),
        };
        let mut aug = Mat::<f64>::zeros(d, d);
        aug.submatrix_mut(0, 0, m, m).copy_from(&a_state);
        if let Some(l) = &spec.load {
            // q_tt += G Phi^T F P e_0, i.e. d(q_t)/dtau += (P / omega_1) gf e_0.
            for i in 0..n {
                aug[(n + i, m)] = l.pressure * gf[i] / w1;
            }
            if let LoadShape::Harmonic { frequency_hz, .. } = l.shape {
                let nu = 2.0 * PI * frequency_hz / w1;
                aug[(m, m + 1)] = nu;
                aug[(m + 1, m)] = -nu;
            }
        }
        let time: Vec<f64> = (0..ns).map(|k| duration * k as f64 / (ns - 1) as f64).collect();
        let h = duration / (ns - 1) as f64;
        let events = schedule(spec.load.map(|l| l.switches()).unwrap_or_default(), &time);
        let mut z = Col::<f64>::zeros(d);
        for i in 0..2 * n {
            z[i] = y0[i];
        }

        // ---- output rows
        let phi = &self.modes().phi;
        let w = &self.modes().omega;
        let row_of = |pt: [f64; 2]| -> Vec<f64> {
            let row = self.w_row(pt[0], pt[1]);
            let wr = Col::from_fn(nb, |i| row[i]);
            let wr = phi.transpose() * wr;
            (0..n).map(|i| wr[i] / w[i]).collect()
        };
        let probe_rows: Vec<Vec<f64>> = probes.iter().map(|&p| row_of(p)).collect();
        // One row per patch over z: V_k = sum_j [Kd_kj s_j^T Phi q + Kv_kj
        // s_j^T Phi q_t - Ka_kj s_j^T Phi q_tt], q_tt = omega_1 (aug z)[n..2n].
        let patches = self.model().structure().patches.len();
        let voltage_rows: Vec<Vec<f64>> = match (comp, self.model().control()) {
            // V = C_c x.
            (Some(comp), _) => (0..patches)
                .map(|k| (0..d).map(|j| if (2 * n..m).contains(&j) { comp.c[(k, j - 2 * n)] } else { 0.0 }).collect())
                .collect(),
            (None, None) => vec![vec![0.0; d]; patches],
            (None, Some(c)) => {
                let sensors: Vec<Col<f64>> =
                    self.assembled().sensors.iter().map(|sr| phi.transpose() * Col::from_fn(nb, |i| sr[i])).collect();
                (0..patches)
                    .map(|k| {
                        (0..d)
                            .map(|j| {
                                let mut v = 0.0;
                                for (jj, phi0) in sensors.iter().enumerate() {
                                    let (kd, kv, ka) = (c.kd[k][jj], c.kv[k][jj], c.ka[k][jj]);
                                    if kd == 0.0 && kv == 0.0 && ka == 0.0 {
                                        continue;
                                    }
                                    let disp = if j < n { kd * phi0[j] / w[j] } else { 0.0 };
                                    let vel = if (n..2 * n).contains(&j) { kv * phi0[j - n] } else { 0.0 };
                                    let acc: f64 = (0..n).map(|i| phi0[i] * aug[(n + i, j)]).sum::<f64>() * w1;
                                    v += disp + vel - ka * acc;
                                }
                                v
                            })
                            .collect()
                    })
                    .collect()
            }
        };
        let dot = |row: &[f64], z: &Col<f64>| -> f64 { row.iter().enumerate().map(|(i, r)| r * z[i]).sum() };
        let phi_over_w = Mat::from_fn(nb, n, |r, i| phi[(r, i)] / w[i]);

        // ---- propagate
        // exp(aug dt), with the exosystem's own block set to its closed form
        // (1 for a constant, a rotation by Omega_l dt for a harmonic): exact,
        // so the load itself does not drift by rounding over many steps.
        let nu = match spec.load.map(|l| l.shape) {
            Some(LoadShape::Harmonic { frequency_hz, .. }) => 2.0 * PI * frequency_hz,
            _ => 0.0,
        };
        let propagator = |dt: f64| -> Result<Mat<f64>> {
            let mut e = expm((&aug * (dt * w1)).as_ref())?;
            for i in m..d {
                for j in 0..d {
                    e[(i, j)] = 0.0;
                }
            }
            match ne {
                1 => e[(m, m)] = 1.0,
                2 => {
                    let (sn, cs) = (nu * dt).sin_cos();
                    e[(m, m)] = cs;
                    e[(m, m + 1)] = sn;
                    e[(m + 1, m)] = -sn;
                    e[(m + 1, m + 1)] = cs;
                }
                _ => {}
            }
            Ok(e)
        };
        let step = propagator(h)?;
        let mut out_w = vec![Vec::with_capacity(ns); probes.len()];
        let mut out_v = vec![Vec::with_capacity(ns); patches];
        let mut out_p = Vec::with_capacity(ns);
        let mut out_r = spec.coordinates.then(|| vec![Vec::with_capacity(ns); nb]);
        let mut out_rt = spec.coordinates.then(|| vec![Vec::with_capacity(ns); nb]);
        for (k, &t) in time.iter().enumerate() {
            // From t_{k-1} to t_k, split at the load's switching events.
            let mut t_cur = if k == 0 { 0.0 } else { time[k - 1] };
            let mut split = false;
            for (_, ts, e) in events.iter().filter(|ev| ev.0 == k) {
                if *ts > t_cur {
                    z = propagator(ts - t_cur)? * &z;
                    t_cur = *ts;
                    split = true;
                }
                for (i, v) in e.iter().enumerate() {
                    z[m + i] = *v;
                }
            }
            if k > 0 {
                if !split {
                    z = &step * &z;
                } else if t > t_cur {
                    z = propagator(t - t_cur)? * &z;
                }
                if z.iter().any(|v| !v.is_finite()) {
                    return Err(Error::Overflow { what: "the response".into(), quantity: "t [s]".into(), value: t });
                }
            }
            for (o, row) in out_w.iter_mut().zip(&probe_rows) {
                o.push(dot(row, &z));
            }
            for (o, row) in out_v.iter_mut().zip(&voltage_rows) {
                o.push(dot(row, &z));
            }
            out_p.push(spec.load.map_or(0.0, |l| l.pressure * z[m]));
            if let (Some(r), Some(rt)) = (out_r.as_mut(), out_rt.as_mut()) {
                for c in 0..nb {
                    r[c].push((0..n).map(|i| phi_over_w[(c, i)] * z[i]).sum());
                    rt[c].push((0..n).map(|i| phi[(c, i)] * z[n + i]).sum());
                }
            }
        }
        let peak_voltages: Vec<f64> = out_v.iter().map(|v| v.iter().fold(0.0f64, |m, x| m.max(x.abs()))).collect();
        let (voltage, peak_voltage) =
            if patches == 1 { (out_v.first().cloned(), peak_voltages.first().copied()) } else { (None, None) };
        Ok(Response {
            mach: spec.aerodynamics.then_some(spec.mach),
            time,
            probes: probes.iter().zip(out_w).map(|(p, w)| ProbeResponse { x: p[0], y: p[1], w }).collect(),
            pressure: out_p,
            voltage,
            peak_voltage,
            voltages: (patches > 1).then_some(out_v),
            peak_voltages: (patches > 1).then_some(peak_voltages),
            labels: self.assembled().labels.clone(),
            coordinates: out_r,
            velocities: out_rt,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn load_history() {
        let l = Load { shape: LoadShape::Pulse { duration: 0.1 }, pressure: 5.0, start: 0.2 };
        assert_eq!(l.pressure_at(0.19), 0.0);
        assert_eq!(l.pressure_at(0.2), 5.0);
        assert_eq!(l.pressure_at(0.31), 0.0);
        let time = |h: f64| (0..11).map(|k| 10.0 * h * k as f64 / 10.0).collect::<Vec<_>>();
        let ev = schedule(l.switches(), &time(0.1));
        assert_eq!(ev.iter().map(|e| (e.0, e.1)).collect::<Vec<_>>(), vec![(2, 0.2), (3, 0.3)]);
        let ev = schedule(l.switches(), &time(0.03));
        assert_eq!(ev.iter().map(|e| (e.0, e.1)).collect::<Vec<_>>(), vec![(7, 0.2), (10, 0.3)]);
    }
}
