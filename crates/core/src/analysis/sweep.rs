//! A Mach sweep with its flutter marker: the tracked branches
//! ([`crate::analysis::tracking`]) and the critical-Mach search over the
//! same range, on the same assembled matrices. The marker of a sweep's plot
//! (and the `critical_mach` of `aeroplate sweep --format json`, and
//! Python's `Sweep.flutter`) is this search's crossing of Re(lambda) = 0,
//! found to the search's tolerance rather than read off the samples.

use crate::analysis::flutter::{FlutterResult, FlutterStatus};
use crate::analysis::tracking::BranchSweep;
use crate::error::Result;
use crate::system::aeroelastic::AeroelasticSystem;

/// The tracked branches over a list of Mach numbers and the flutter search
/// over their range.
///
/// Serialized (`aeroplate sweep --format json`) as the sweep's `mach` and
/// `branches`, then `critical_mach`, `status`, `modes` (the basis size
/// (x, y)) and `retained` (the generalised coordinates).
#[derive(Debug, Clone, PartialEq)]
pub struct TrackedSweep {
    /// The tracked branches.
    pub sweep: BranchSweep,
    /// The critical point from [`AeroelasticSystem::critical_mach_with`]
    /// with the search range set to the sweep's (lowest to highest Mach
    /// number of the list).
    pub flutter: FlutterResult,
    /// The basis size (x, y) of the model.
    pub modes: (usize, usize),
    /// Generalised coordinates (retained structural modes).
    pub retained: usize,
}

impl serde::Serialize for TrackedSweep {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> std::result::Result<S::Ok, S::Error> {
        #[derive(serde::Serialize)]
        struct Doc<'a> {
            #[serde(flatten)]
            sweep: &'a BranchSweep,
            critical_mach: Option<f64>,
            status: FlutterStatus,
            modes: (usize, usize),
            retained: usize,
        }
        Doc {
            sweep: &self.sweep,
            critical_mach: self.flutter.critical_mach,
            status: self.flutter.status,
            modes: self.modes,
            retained: self.retained,
        }
        .serialize(ser)
    }
}

impl TrackedSweep {
    /// The flutter marker: (Ma_c, flutter frequency in Hz) of the search
    /// over the sweep's range, `None` when it found no crossing inside it.
    pub fn marker(&self) -> Option<(f64, f64)> {
        self.flutter.critical_mach.zip(self.flutter.flutter_frequency_hz)
    }
}

impl AeroelasticSystem {
    /// Track the branches over `machs` (see
    /// [`AeroelasticSystem::track_branches`]) and search the same range for
    /// the flutter point: `analysis.mach_min` and `mach_max` replaced by the
    /// list's lowest and highest Mach numbers (at least one search tolerance
    /// apart), the tolerance at least 1e-6, the model's other settings kept.
    pub fn sweep(&self, machs: &[f64]) -> Result<TrackedSweep> {
        let sweep = self.track_branches(machs)?;
        let mut search = self.model().search();
        let lo = machs.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = machs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        search.mach_min = lo;
        search.mach_max = hi.max(lo + search.tolerance);
        search.tolerance = search.tolerance.max(1e-6);
        let flutter = self.critical_mach_with(&search)?;
        Ok(TrackedSweep { sweep, flutter, modes: self.model().discretization().size(), retained: self.dof() })
    }
}

#[cfg(test)]
mod tests {
    use crate::input::config::Config;

    #[test]
    fn the_marker_is_the_search_over_the_sweeps_range_inside_the_sampled_bracket() {
        let c = Config::default()
            .with_value("discretization.kind", "sine")
            .and_then(|c| c.with_value("modes.x", "8"))
            .and_then(|c| c.with_value("modes.y", "4"))
            .and_then(|c| c.with_value("modes.retained", "16"))
            .unwrap();
        let sys = c.validate().unwrap().system().unwrap();
        let machs: Vec<f64> = (0..41).map(|k| 2.0 + 0.25 * k as f64).collect();
        let t = sys.sweep(&machs).unwrap();
        let (mc, f) = t.marker().unwrap();
        // The sampled sweep: the bracket where a branch turns unstable holds the marker.
        let (guess, _) = t.sweep.first_crossing().unwrap();
        let k = machs.iter().position(|&m| m >= guess).unwrap();
        assert!(machs[k - 1] <= mc && mc <= machs[k], "{mc} outside [{}, {}]", machs[k - 1], machs[k]);
        // The whole-range search finds the same crossing, to its tolerance.
        let whole = sys.critical_mach().unwrap();
        assert!((whole.critical_mach.unwrap() - mc).abs() < 2e-6);
        assert!((whole.flutter_frequency_hz.unwrap() - f).abs() < 1e-3 * f);
        assert_eq!((t.modes, t.retained), ((8, 4), 16));
    }
}
