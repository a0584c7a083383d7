//! What a time response is asked for: the Mach number (absolute, or a
//! ratio of the computed flutter point), the record's length and samples,
//! the probes, the uniform-pressure load and its time history, and the
//! checks of these that need no system.

use crate::analysis::flutter::FlutterStatus;
use crate::analysis::response::InitialState;
use crate::error::{Error, Result};
use crate::input::checks::{finite, positive};
use crate::model::Model;
use crate::system::aeroelastic::AeroelasticSystem;
use std::f64::consts::PI;

/// Upper bound on the number of values a response may hold
/// (samples x (time, pressure, voltage, probes, and 2 x coordinates when kept)):
/// 2e7 doubles, 160 MB.
pub const MAX_RESPONSE_VALUES: usize = 20_000_000;

/// The time history of a uniform-pressure load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LoadShape {
    /// q = P for t >= start.
    Step,
    /// q = P for start <= t < start + duration.
    Pulse {
        /// Pulse length (s).
        duration: f64,
    },
    /// q = P sin(2 pi f (t - start) + phase) for t >= start.
    Harmonic {
        /// f (Hz).
        frequency_hz: f64,
        /// Phase (rad).
        phase: f64,
    },
}

/// A uniform pressure q(t) on the plate, entering as F q(t).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Load {
    /// Its time history.
    pub shape: LoadShape,
    /// Amplitude P (Pa), positive along +w.
    pub pressure: f64,
    /// Time it switches on (s), >= 0.
    pub start: f64,
}

/// What to compute.
#[derive(Debug, Clone, PartialEq)]
pub struct ResponseSpec {
    /// Mach number (> 1; see [`AeroelasticSystem::mach_at_ratio`] for one
    /// relative to the computed flutter point).
    pub mach: f64,
    /// Length of the record T (s): samples at t_k = k T / (samples - 1).
    pub duration: f64,
    /// Number of samples (>= 2), including t = 0 and t = T.
    pub samples: usize,
    /// Probe points (x, y) (m); empty: the plate's centre.
    pub probes: Vec<[f64; 2]>,
    /// State at t = 0.
    pub initial: InitialState,
    /// Uniform-pressure load, if any.
    pub load: Option<Load>,
    /// Keep the flow (true) or solve in vacuo (false: zeta = mu = 0).
    pub aerodynamics: bool,
    /// Keep the generalised coordinates r(t), r_t(t) in the result.
    pub coordinates: bool,
}

impl ResponseSpec {
    /// The checks of [`AeroelasticSystem::response`] that need no
    /// system: a supersonic, finite Mach number (with aerodynamics), a
    /// positive duration, at least 2 samples and at most
    /// [`MAX_RESPONSE_VALUES`] values counting 3 outputs and the probes
    /// per sample (the coordinates, when kept, are counted by
    /// `response`), and the load. Callers run it before the structural
    /// solve, so a bad value is refused at once.
    pub fn check(&self) -> Result<()> {
        if self.aerodynamics {
            AeroelasticSystem::check_mach(self.mach)?;
        }
        positive("duration", self.duration)?;
        let ns = self.samples;
        if ns < 2 {
            return Err(Error::invalid("samples", ns, "at least 2 samples (t = 0 and t = duration) are needed"));
        }
        let per_sample = 3 + self.probes.len().max(1);
        if ns.saturating_mul(per_sample) > MAX_RESPONSE_VALUES {
            return Err(Error::invalid(
                "samples",
                ns,
                format!("{ns} samples x {per_sample} outputs exceed the limit of {MAX_RESPONSE_VALUES} values"),
            ));
        }
        if let Some(l) = &self.load {
            l.check()?;
        }
        Ok(())
    }

    /// What this response asks of `model`, for its cost estimate
    /// ([`Model::check_cost`]): the samples, the values per sample (time,
    /// pressure, one voltage per patch, the probes, and 2 N coordinates when
    /// kept) and the probes (one, the centre, when none are given).
    pub fn request(&self, model: &Model) -> crate::system::cost::Request {
        let probes = self.probes.len().max(1);
        let n = model.discretization().dof(model.structure());
        let voltages = model.structure().patches.len().max(1);
        let outputs = 2 + voltages + probes + if self.coordinates { 2 * n } else { 0 };
        crate::system::cost::Request::Response { samples: self.samples, outputs, probes, coordinates: self.coordinates }
    }

    /// The default response at `mach`: 1 mm of r_(1,1) from rest, no load,
    /// the plate's centre, with the flow, coordinates kept.
    pub fn new(mach: f64, duration: f64, samples: usize) -> Self {
        ResponseSpec {
            mach,
            duration,
            samples,
            probes: Vec::new(),
            initial: InitialState::default(),
            load: None,
            aerodynamics: true,
            coordinates: true,
        }
    }
}

impl Load {
    pub(super) fn check(&self) -> Result<()> {
        finite("load.pressure", self.pressure)?;
        if finite("load.start", self.start)? < 0.0 {
            return Err(Error::invalid("load.start", self.start, "must be >= 0 (the record starts at t = 0)"));
        }
        match self.shape {
            LoadShape::Step => {}
            LoadShape::Pulse { duration } => {
                positive("load.duration", duration)?;
            }
            LoadShape::Harmonic { frequency_hz, phase } => {
                positive("load.frequency_hz", frequency_hz)?;
                finite("load.phase", phase)?;
            }
        }
        Ok(())
    }

    /// q(t) (Pa), right-continuous at the switching times.
    pub fn pressure_at(&self, t: f64) -> f64 {
        match self.shape {
            LoadShape::Step if t >= self.start => self.pressure,
            LoadShape::Pulse { duration } if t >= self.start && t < self.start + duration => self.pressure,
            LoadShape::Harmonic { frequency_hz, phase } if t >= self.start => {
                self.pressure * (2.0 * PI * frequency_hz * (t - self.start) + phase).sin()
            }
            _ => 0.0,
        }
    }
}

impl AeroelasticSystem {
    /// The Mach number `ratio` x Ma_c, with Ma_c from
    /// [`AeroelasticSystem::critical_mach`]: e.g. 0.99 for "just below the
    /// computed flutter point". An error when the search finds no flutter
    /// point in [mach_min, mach_max] or the product is not supersonic.
    pub fn mach_at_ratio(&self, ratio: f64) -> Result<f64> {
        positive("mach_ratio", ratio)?;
        let r = self.critical_mach()?;
        let Some(mc) = r.critical_mach.filter(|_| r.status == FlutterStatus::Flutter) else {
            let s = self.model().search();
            return Err(Error::invalid(
                "mach_ratio",
                ratio,
                format!(
                    "needs a computed flutter point, and the search over Mach [{}, {}] found none (status {})",
                    s.mach_min,
                    s.mach_max,
                    r.status.as_str()
                ),
            ));
        };
        let mach = ratio * mc;
        if !(mach > 1.0 && mach <= crate::model::piston::MAX_MACH) {
            return Err(Error::invalid(
                "mach_ratio",
                ratio,
                format!(
                    "gives Mach {mach} = {ratio} x {mc}, outside piston theory's range (Mach > 1 and at most {})",
                    crate::model::piston::MAX_MACH
                ),
            ));
        }
        Ok(mach)
    }
}
