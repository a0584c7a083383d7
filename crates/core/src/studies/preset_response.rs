//! A response preset's runs (the paper's Figs. 6, 7, 9, 10, 12, 13, 15):
//! one case per series (gain set) and the figure's Mach numbers, the
//! paper's or the same fractions of the computed Ma_c of its first
//! (uncontrolled) series. What `aeroplate response --preset NAME
//! [--relative]` and Python's `aeroplate.response_preset` run through
//! [`crate::analysis::series::response_series`].

use crate::analysis::series::MachChoice;
use crate::error::Result;
use crate::input::config::Config;
use crate::input::overrides::{apply, Override};
use crate::input::presets::{Figure, Preset};

/// The cases and Mach choices of a response preset.
#[derive(Debug, Clone, PartialEq)]
pub struct PresetRuns {
    /// (series label, its case): the series' keys applied to the base case,
    /// then the user's overrides again (so that they win over the series').
    pub cases: Vec<(String, Config)>,
    /// The paper's Mach numbers.
    pub paper: Vec<MachChoice>,
    /// The same as fractions of the computed Ma_c of the first series.
    pub relative: Vec<MachChoice>,
}

/// The runs of the response preset `p` on `base` (its case with the user's
/// `overrides` applied); `None` when `p` is not a response preset.
pub fn preset_runs(p: &Preset, base: &Config, overrides: &[Override]) -> Result<Option<PresetRuns>> {
    let Figure::Response { mach, relative_to_critical, series } = &p.figure else { return Ok(None) };
    let cases =
        series.iter().map(|s| Ok((s.label.clone(), apply(&s.apply(base)?, overrides)?))).collect::<Result<_>>()?;
    Ok(Some(PresetRuns {
        cases,
        paper: mach.iter().map(|&m| MachChoice::Absolute(m)).collect(),
        relative: relative_to_critical.iter().map(|&r| MachChoice::Ratio(r)).collect(),
    }))
}
