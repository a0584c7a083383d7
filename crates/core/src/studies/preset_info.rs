//! What a preset computes, as data: [`PresetInfo`], the description
//! Python's `aeroplate.preset_info(NAME)` returns (a dict by pythonize, its
//! keys the fields below).

use crate::error::Result;
use crate::input::overrides::parse_value;
use crate::input::presets::{self, Figure, Series};
use crate::studies::study::Axis;
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};

/// A preset's name, title and what it computes ([`FigureInfo`], its
/// fields beside these two, `kind` naming which).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PresetInfo {
    /// The name, e.g. `fig4`.
    pub name: &'static str,
    /// What it reproduces, in one line.
    pub title: &'static str,
    /// What is computed from it.
    #[serde(flatten)]
    pub figure: FigureInfo,
}

/// What a preset's table or figure computes ([`Figure`] with each
/// series' keys as typed values and a study's axes as a grid); serialized
/// with `kind` = `frequencies`, `study`, `sweep` or `response`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum FigureInfo {
    /// Natural frequencies per series (Table 1).
    Frequencies {
        /// One per pattern.
        series: Vec<SeriesInfo>,
        /// The (p, q) modes the table lists.
        modes: Vec<(usize, usize)>,
    },
    /// A parameter study.
    Study {
        /// The axes as `--vary` specs (`KEY=START:STOP:STEP` or `KEY=v1,v2,...`).
        vary: Vec<String>,
        /// The same axes as `{key: values}`, in the order of `vary`.
        grid: Pairs,
        /// Critical Mach (`true`) or frequencies (`false`).
        critical_mach: bool,
        /// The limit cycle at `nonlinear.mach` instead (`compute = "lco"`).
        limit_cycles: bool,
    },
    /// Eigenvalues over a Mach range.
    Sweep {
        /// One per gain set.
        series: Vec<SeriesInfo>,
        /// (start, stop, step) of the Mach numbers.
        mach: (f64, f64, f64),
    },
    /// Time responses at fixed Mach numbers.
    Response {
        /// One per controller.
        series: Vec<SeriesInfo>,
        /// The paper's Mach numbers.
        mach: Vec<f64>,
        /// The same as fractions of the computed Ma_c.
        relative_to_critical: Vec<f64>,
    },
}

/// One curve or column of a figure: its label and the keys it sets, as
/// `{key: value}` (values typed as a case file reads them).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeriesInfo {
    /// Legend text, e.g. `Kd = 1.5e5`.
    pub label: String,
    /// The keys and values it sets on the preset's case.
    pub set: Pairs,
}

/// Keys with values, serialized as a map in this order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Pairs(pub Vec<(String, toml::Value)>);

impl Serialize for Pairs {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

fn series(list: &[Series]) -> Vec<SeriesInfo> {
    list.iter()
        .map(|s| SeriesInfo {
            label: s.label.clone(),
            set: Pairs(s.set.iter().map(|(k, v)| (k.clone(), parse_value(v))).collect()),
        })
        .collect()
}

/// What the preset `name` computes (an unknown name: the error of
/// [`presets::preset`], listing the names).
pub fn preset_info(name: &str) -> Result<PresetInfo> {
    let p = presets::preset(name)?;
    let figure = match p.figure {
        Figure::Frequencies { series: s, modes } => FigureInfo::Frequencies { series: series(&s), modes },
        Figure::Study { vary, critical_mach, limit_cycles } => {
            let grid = vary
                .iter()
                .map(|spec| Axis::parse(spec).map(|a| (a.key, toml::Value::Array(a.values))))
                .collect::<Result<Vec<_>>>()?;
            FigureInfo::Study { vary, grid: Pairs(grid), critical_mach, limit_cycles }
        }
        Figure::Sweep { mach, series: s } => FigureInfo::Sweep { series: series(&s), mach },
        Figure::Response { mach, relative_to_critical, series: s } => {
            FigureInfo::Response { series: series(&s), mach, relative_to_critical }
        }
    };
    Ok(PresetInfo { name: p.name, title: p.title, figure })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_is_described_with_its_kind_and_typed_values() {
        for name in presets::NAMES {
            let v = serde_json::to_value(preset_info(name).unwrap()).unwrap();
            assert_eq!(v["name"], name);
            let kind = v["kind"].as_str().unwrap();
            assert!(["frequencies", "study", "sweep", "response"].contains(&kind), "{name}: {kind}");
        }
        let fig4 = serde_json::to_value(preset_info("fig4").unwrap()).unwrap();
        let grid = fig4["grid"].as_object().unwrap();
        assert_eq!(grid.len(), fig4["vary"].as_array().unwrap().len());
        let fig8 = serde_json::to_value(preset_info("fig8").unwrap()).unwrap();
        // A gain set's value is a number, as a case file reads it.
        assert!(fig8["series"][0]["set"].as_object().unwrap().values().all(|v| v.is_number()), "{fig8}");
    }
}
