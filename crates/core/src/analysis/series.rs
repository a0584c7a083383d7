//! Response series: several cases (a figure's gain sets) run at several
//! Mach numbers, each given absolutely, as a fraction of a computed
//! critical Mach number Ma_c, or as no flow at all. `aeroplate response`,
//! Python's `Model.response` and the paper's response figures
//! (`studies::reproduce`) build their runs here.

use crate::analysis::response::{Response, ResponseSpec};
use crate::error::{Error, Result};
use crate::input::checks::positive;
use crate::system::aeroelastic::AeroelasticSystem;

/// How the Mach number of a run is given.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MachChoice {
    /// This Mach number.
    Absolute(f64),
    /// This fraction of the computed critical Mach number Ma_c of the
    /// series' first case ([`AeroelasticSystem::mach_at_ratio`]).
    Ratio(f64),
    /// No flow (zeta = mu = 0): the structure with its controller in vacuo.
    InVacuo,
}

impl MachChoice {
    /// Check `spec` as this choice will run it, before any structural
    /// solve: an absolute Mach number by piston theory's rule, a ratio as
    /// a positive finite number (key `mach_ratio`; its Mach number is known
    /// only once Ma_c is), and the sampling, probes and load of `spec`.
    pub fn check(&self, spec: &ResponseSpec) -> Result<()> {
        let mut s = spec.clone();
        match *self {
            MachChoice::Absolute(m) => s.mach = m,
            MachChoice::InVacuo => s.aerodynamics = false,
            MachChoice::Ratio(r) => {
                positive("mach_ratio", r)?;
                s.aerodynamics = false;
            }
        }
        s.check()
    }
}

/// One computed curve of a series.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ResponseRun {
    /// The case's (gain set's) label, empty for a single case.
    pub label: String,
    /// How the Mach number was chosen, e.g. `Ma = 3.08`,
    /// `Ma = 0.99 x Ma_c = 7.9312` or `in vacuo`.
    pub mach_label: String,
    /// The response.
    pub response: Response,
}

impl ResponseRun {
    /// The curve's name among several: the label and the Mach choice
    /// (only the Mach choice for an unlabelled case).
    pub fn name(&self) -> String {
        if self.label.is_empty() {
            self.mach_label.clone()
        } else {
            format!("{}, {}", self.label, self.mach_label)
        }
    }
}

/// Every case of `systems` at every Mach number of `machs` (the outer
/// loop), `spec` giving the rest: its `mach` is set per run, and the flow
/// is on unless `spec.aerodynamics` is false or the choice is
/// [`MachChoice::InVacuo`]. A ratio is taken of the first case's computed
/// Ma_c (for a response figure, its uncontrolled series), found once per
/// ratio.
pub fn response_series(
    systems: &[(String, &AeroelasticSystem)],
    machs: &[MachChoice],
    spec: &ResponseSpec,
) -> Result<Vec<ResponseRun>> {
    let mut runs = Vec::new();
    for choice in machs {
        let (mach, mach_label) = match *choice {
            MachChoice::Absolute(m) => (m, format!("Ma = {m}")),
            MachChoice::Ratio(r) => {
                let sys = &systems.first().ok_or_else(|| Error::invalid("mach_ratio", r, "no case to run"))?.1;
                let m = sys.mach_at_ratio(r)?;
                (m, format!("Ma = {r} x Ma_c = {m:.4}"))
            }
            MachChoice::InVacuo => (0.0, "in vacuo".to_string()),
        };
        for (label, sys) in systems {
            let mut s = spec.clone();
            s.mach = mach;
            s.aerodynamics = spec.aerodynamics && !matches!(choice, MachChoice::InVacuo);
            runs.push(ResponseRun {
                label: label.clone(),
                mach_label: mach_label.clone(),
                response: sys.response(&s)?,
            });
        }
    }
    Ok(runs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::config::Config;

    fn small() -> AeroelasticSystem {
        let c = Config::default()
            .with_value("discretization.kind", "sine")
            .and_then(|c| c.with_value("modes.x", "8"))
            .and_then(|c| c.with_value("modes.y", "4"))
            .and_then(|c| c.with_value("modes.retained", "16"))
            .unwrap();
        c.validate().unwrap().system().unwrap()
    }

    #[test]
    fn a_ratio_runs_at_that_fraction_of_the_computed_critical_mach() {
        let sys = small();
        let spec = ResponseSpec::new(0.0, 0.002, 5);
        let systems = [("a".to_string(), &sys), ("b".to_string(), &sys)];
        let runs = response_series(&systems, &[MachChoice::Ratio(0.9), MachChoice::InVacuo], &spec).unwrap();
        assert_eq!(runs.len(), 4);
        // Independent figure: the search's own Ma_c, and the same run given absolutely.
        let mc = sys.critical_mach().unwrap().critical_mach.unwrap();
        let mach = runs[0].response.mach.unwrap();
        assert_eq!(mach, 0.9 * mc);
        assert_eq!(runs[0].mach_label, format!("Ma = 0.9 x Ma_c = {mach:.4}"));
        let absolute = response_series(&systems[..1], &[MachChoice::Absolute(mach)], &spec).unwrap();
        assert_eq!(absolute[0].response, runs[0].response);
        assert_eq!((runs[1].name(), runs[2].name()), (format!("b, {}", runs[0].mach_label), "a, in vacuo".into()));
        assert_eq!(runs[2].response.mach, None);
    }

    #[test]
    fn a_bad_ratio_is_refused_before_any_solve() {
        let spec = ResponseSpec::new(0.0, 0.002, 5);
        for r in [-1.0, 0.0, f64::NAN, f64::INFINITY] {
            assert_eq!(MachChoice::Ratio(r).check(&spec).unwrap_err().key(), Some("mach_ratio"), "{r}");
        }
        assert!(MachChoice::Ratio(0.9).check(&spec).is_ok());
        assert!(MachChoice::Absolute(0.5).check(&spec).is_err());
        assert!(MachChoice::InVacuo.check(&spec).is_ok());
    }
}
