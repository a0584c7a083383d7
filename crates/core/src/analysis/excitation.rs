//! The response's initial state and load as a user writes them: flat sets
//! of options (Python's `initial=` and `load=` dicts, the CLI's
//! `--initial-*` and `--load*` flags), read by serde and turned into the
//! core's [`InitialState`] and [`Load`] here, once, for every front-end.
//!
//! An option that does not belong to the chosen kind (an `amplitude` with a
//! `static_pressure`, a `duration` on a step load) is an error naming it as
//! `initial.KEY` or `load.KEY`; so is a missing one. The values themselves
//! are checked with the rest of the spec ([`crate::ResponseSpec::check`]).

use crate::analysis::response::{InitialState, Load, LoadShape, DEFAULT_AMPLITUDE};
use crate::error::{num, Error, Result};
use serde::Deserialize;

/// The initial state in its flat form: one of `mode` (+ `amplitude`),
/// `static_pressure`, `impulse`, or `displacement` / `velocity`; none: 1 mm
/// of r_(1,1) from rest ([`InitialState::default`]).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialOptions {
    /// Sine mode (p, q) displaced from rest ([`InitialState::Mode`]).
    pub mode: Option<(usize, usize)>,
    /// Its displacement r_(p,q)(0) (m); default [`DEFAULT_AMPLITUDE`].
    pub amplitude: Option<f64>,
    /// The static deflection under this uniform pressure (Pa), released at t = 0.
    pub static_pressure: Option<f64>,
    /// At rest, struck by a uniform-pressure impulse (Pa s).
    pub impulse: Option<f64>,
    /// r(0) in the discretization's coordinates (m).
    pub displacement: Option<Vec<f64>>,
    /// r_t(0) in the discretization's coordinates (m/s).
    pub velocity: Option<Vec<f64>>,
}

impl InitialOptions {
    /// The state these options describe. Options of two kinds are refused,
    /// naming the second kind's key.
    pub fn state(&self) -> Result<InitialState> {
        let kinds = [
            ("initial.mode", self.mode.is_some() || self.amplitude.is_some()),
            ("initial.static_pressure", self.static_pressure.is_some()),
            ("initial.impulse", self.impulse.is_some()),
            ("initial.displacement", self.displacement.is_some() || self.velocity.is_some()),
        ];
        let given: Vec<&str> = kinds.iter().filter(|k| k.1).map(|k| k.0).collect();
        if let [first, second, ..] = given[..] {
            let key = if second == "initial.mode" && self.mode.is_none() { "initial.amplitude" } else { second };
            return Err(Error::invalid(
                key,
                "(given)",
                format!("conflicts with {first}: give one initial state (a mode, a static pressure, an impulse or coordinates)"),
            ));
        }
        Ok(match (self.static_pressure, self.impulse) {
            (Some(pressure), _) => InitialState::StaticPressure { pressure },
            (None, Some(impulse)) => InitialState::Impulse { impulse },
            _ if given.first() == Some(&"initial.displacement") => InitialState::Coordinates {
                displacement: self.displacement.clone().unwrap_or_default(),
                velocity: self.velocity.clone().unwrap_or_default(),
            },
            _ => {
                let (p, q) = self.mode.unwrap_or((1, 1));
                InitialState::Mode { p, q, amplitude: self.amplitude.unwrap_or(DEFAULT_AMPLITUDE) }
            }
        })
    }
}

/// The load's time history by name.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ShapeName {
    /// q = P from `start` on.
    #[default]
    Step,
    /// q = P for `duration` from `start`.
    Pulse,
    /// q = P sin(2 pi f (t - start) + phase) from `start` on.
    Harmonic,
}

impl ShapeName {
    fn as_str(self) -> &'static str {
        match self {
            ShapeName::Step => "step",
            ShapeName::Pulse => "pulse",
            ShapeName::Harmonic => "harmonic",
        }
    }
}

/// A uniform-pressure load in its flat form: `shape` (default step),
/// `pressure` (Pa, required), `start` (s, default 0), and the shape's own
/// `duration` (s, pulse) or `frequency_hz` and `phase` (Hz, rad; harmonic).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadOptions {
    /// The time history.
    #[serde(default)]
    pub shape: ShapeName,
    /// Amplitude P (Pa).
    pub pressure: Option<f64>,
    /// Time it switches on (s); default 0.
    pub start: Option<f64>,
    /// Pulse length (s).
    pub duration: Option<f64>,
    /// Harmonic frequency f (Hz).
    pub frequency_hz: Option<f64>,
    /// Harmonic phase (rad); default 0.
    pub phase: Option<f64>,
}

impl LoadOptions {
    /// The load these options describe; a missing `pressure` or shape
    /// option, or an option of another shape, is refused naming `load.KEY`.
    pub fn load(&self) -> Result<Load> {
        let shape = self.shape;
        let needed = |key: &str, v: Option<f64>, what: &str| {
            v.ok_or_else(|| Error::invalid(key, "(missing)", format!("a {} load needs its {what}", shape.as_str())))
        };
        let misplaced = |key: &str, v: Option<f64>, owner: ShapeName| match v {
            Some(v) if shape != owner => {
                Err(Error::invalid(key, num(v), format!("applies only to a {} load", owner.as_str())))
            }
            _ => Ok(()),
        };
        misplaced("load.duration", self.duration, ShapeName::Pulse)?;
        misplaced("load.frequency_hz", self.frequency_hz, ShapeName::Harmonic)?;
        misplaced("load.phase", self.phase, ShapeName::Harmonic)?;
        let pressure = needed("load.pressure", self.pressure, "amplitude `pressure` (Pa)")?;
        let shape = match shape {
            ShapeName::Step => LoadShape::Step,
            ShapeName::Pulse => LoadShape::Pulse { duration: needed("load.duration", self.duration, "length (s)")? },
            ShapeName::Harmonic => LoadShape::Harmonic {
                frequency_hz: needed("load.frequency_hz", self.frequency_hz, "frequency (Hz)")?,
                phase: self.phase.unwrap_or(0.0),
            },
        };
        Ok(Load { shape, pressure, start: self.start.unwrap_or(0.0) })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key_of(e: Error) -> String {
        match e {
            Error::InvalidParameter { key, .. } => key,
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn each_initial_kind_and_the_default() {
        assert_eq!(InitialOptions::default().state().unwrap(), InitialState::default());
        let mode = InitialOptions { mode: Some((2, 3)), amplitude: Some(2e-3), ..Default::default() };
        assert_eq!(mode.state().unwrap(), InitialState::Mode { p: 2, q: 3, amplitude: 2e-3 });
        let amp = InitialOptions { amplitude: Some(5e-4), ..Default::default() };
        assert_eq!(amp.state().unwrap(), InitialState::Mode { p: 1, q: 1, amplitude: 5e-4 });
        let st = InitialOptions { static_pressure: Some(100.0), ..Default::default() };
        assert_eq!(st.state().unwrap(), InitialState::StaticPressure { pressure: 100.0 });
        let im = InitialOptions { impulse: Some(0.5), ..Default::default() };
        assert_eq!(im.state().unwrap(), InitialState::Impulse { impulse: 0.5 });
        let vel = InitialOptions { velocity: Some(vec![1.0]), ..Default::default() };
        assert_eq!(vel.state().unwrap(), InitialState::Coordinates { displacement: vec![], velocity: vec![1.0] });
    }

    #[test]
    fn two_initial_kinds_are_refused_naming_the_second() {
        let both = InitialOptions { static_pressure: Some(1.0), impulse: Some(1.0), ..Default::default() };
        assert_eq!(key_of(both.state().unwrap_err()), "initial.impulse");
        let amp = InitialOptions { amplitude: Some(1e-3), impulse: Some(1.0), ..Default::default() };
        assert_eq!(key_of(amp.state().unwrap_err()), "initial.impulse");
        let amp = InitialOptions { amplitude: Some(1e-3), displacement: Some(vec![]), ..Default::default() };
        assert_eq!(key_of(amp.state().unwrap_err()), "initial.displacement");
    }

    #[test]
    fn load_shapes_their_options_and_misplaced_ones() {
        let step = LoadOptions { pressure: Some(10.0), ..Default::default() };
        assert_eq!(step.load().unwrap(), Load { shape: LoadShape::Step, pressure: 10.0, start: 0.0 });
        let pulse = LoadOptions { shape: ShapeName::Pulse, duration: Some(0.1), start: Some(0.2), ..step.clone() };
        assert_eq!(
            pulse.load().unwrap(),
            Load { shape: LoadShape::Pulse { duration: 0.1 }, pressure: 10.0, start: 0.2 }
        );
        let harm = LoadOptions { shape: ShapeName::Harmonic, frequency_hz: Some(50.0), ..step.clone() };
        let want = LoadShape::Harmonic { frequency_hz: 50.0, phase: 0.0 };
        assert_eq!(harm.load().unwrap().shape, want);
        assert_eq!(key_of(LoadOptions::default().load().unwrap_err()), "load.pressure");
        let no_len = LoadOptions { shape: ShapeName::Pulse, ..step.clone() };
        assert_eq!(key_of(no_len.load().unwrap_err()), "load.duration");
        let no_f = LoadOptions { shape: ShapeName::Harmonic, ..step.clone() };
        assert_eq!(key_of(no_f.load().unwrap_err()), "load.frequency_hz");
        let stray = LoadOptions { duration: Some(0.1), ..step.clone() };
        assert_eq!(key_of(stray.load().unwrap_err()), "load.duration");
        let stray = LoadOptions { phase: Some(1.0), ..pulse };
        assert_eq!(key_of(stray.load().unwrap_err()), "load.phase");
    }
}
