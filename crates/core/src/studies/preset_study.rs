//! A study preset's own axes (the paper's Figs. 3 and 4, `yawed`,
//! `thermal`, ...): what `aeroplate study --preset NAME` without `--vary`
//! and Python's `aeroplate.study_preset(NAME)` run.

use crate::error::{Error, Result};
use crate::input::presets::{self, Figure, Preset};
use crate::studies::study::{Axis, Compute};

/// The axes and what each point computes of the study preset `p` (Ma_c,
/// or the natural frequencies for a frequency study); `None` when `p` is
/// not a study preset.
pub fn preset_axes(p: &Preset) -> Result<Option<(Vec<Axis>, Compute)>> {
    let Figure::Study { vary, critical_mach, limit_cycles } = &p.figure else { return Ok(None) };
    let axes = vary.iter().map(|v| Axis::parse(v)).collect::<Result<Vec<_>>>()?;
    let compute = match (*limit_cycles, *critical_mach) {
        (true, _) => Compute::Lco,
        (false, true) => Compute::CriticalMach,
        (false, false) => Compute::Frequencies,
    };
    Ok(Some((axes, compute)))
}

/// The names of the study presets, in the presets' order.
pub fn study_presets() -> Vec<&'static str> {
    presets::all().into_iter().filter(|p| matches!(p.figure, Figure::Study { .. })).map(|p| p.name).collect()
}

/// [`preset_axes`] of the preset `name`, an error naming `preset` when it
/// is not a study preset.
pub fn study_preset(name: &str) -> Result<(Preset, Vec<Axis>, Compute)> {
    let p = presets::preset(name)?;
    match preset_axes(&p)? {
        Some((axes, compute)) => Ok((p, axes, compute)),
        None => Err(Error::invalid(
            "preset",
            name,
            format!("is not a study preset; the study presets are {}", study_presets().join(", ")),
        )),
    }
}
