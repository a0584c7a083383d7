//! The paper's cases, built in by name (MODEL.md section 8): each preset is
//! a [`Config`] plus what the table or figure does with it (which keys it
//! varies, which Mach numbers it samples), so a front end can run it
//! directly or print it as a TOML file a user saves and edits.
//!
//! | name | paper | kind |
//! |---|---|---|
//! | default | Section 4.3 plate, no gains | the built-in case |
//! | table1 | Table 1 | natural frequencies, U/X/O and pure epoxy |
//! | fig3 | Fig. 3 | study: (omega - omega_M)/omega_M vs g, X and O (Section 4.2 plate, no patch) |
//! | fig4 | Fig. 4 | study: Ma_c vs g, X and O (Section 4.2 plate, no patch) |
//! | fig5, fig8, fig11, fig14 | Figs. 5, 8, 11, 14 | Mach sweeps, one series per gain set |
//! | crossply | beyond the paper | a 3 mm carbon/epoxy skin [0/90]6s on the sine basis (D16 = D26 = 0) |
//! | angleply | beyond the paper | the same skin as [45/-45]6s (D16, D26 != 0) on the spline basis |
//! | fig6, fig7, fig9, fig10, fig12, fig13, fig15 | the time-response figures | fixed Mach numbers (3.08 below, 3.09 at the paper's flutter point) and, since the computed flutter point differs from the paper's, the same fractions of the computed Ma_c |
//! | yawed | (beyond the paper) | study: Ma_c vs flow angle 0 to 90 degrees, Section 4.2 plate with the flow at 30 degrees (MODEL.md section 12) |
//! | thermal | (beyond the paper) | study: Ma_c vs the temperature rise of the `crossply` skin on held edges, 0 to 24 K (it buckles at 25.86 K; MODEL.md section 11) |

use crate::error::{Error, Result};
use crate::input::config::{
    Config, ControlConfig, LayerConfig, LoadConfig, MaterialConfig, MaterialKind, ModesConfig, PatchConfig, PlateConfig,
};
use crate::input::discretization::Kind;
use crate::input::overrides::{apply, parse_value, Override};

/// One curve or column of a figure: a label and the keys it sets on the preset's config.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text, e.g. `Kd = 1.5e5`.
    pub label: String,
    /// Dotted keys and values (as on the command line) applied to the preset's config.
    pub set: Vec<(String, String)>,
}

impl Series {
    fn new(label: &str, set: &[(&str, &str)]) -> Series {
        Series { label: label.into(), set: set.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect() }
    }

    /// The preset's config with this series' keys set.
    pub fn apply(&self, base: &Config) -> Result<Config> {
        let overrides: Vec<Override> = self.set.iter().map(|(k, v)| Override::new(k, parse_value(v))).collect();
        apply(base, &overrides)
    }
}

/// What a preset's table or figure computes.
#[derive(Debug, Clone, PartialEq)]
pub enum Figure {
    /// Natural frequencies per series (Table 1): the (p, q) modes listed.
    Frequencies {
        /// One column group per series (pattern).
        series: Vec<Series>,
        /// The (p, q) modes the table lists.
        modes: Vec<(usize, usize)>,
    },
    /// A parameter study: `--vary` specs (`KEY=...`), first axis on the abscissa.
    Study {
        /// The axes, as `--vary` takes them.
        vary: Vec<String>,
        /// Critical Mach (`true`) or frequencies (`false`).
        critical_mach: bool,
        /// The limit cycle at `nonlinear.mach` instead (`study --compute lco`).
        limit_cycles: bool,
    },
    /// Eigenvalues over a Mach range, one set of curves per series.
    Sweep {
        /// (start, stop, step) of the Mach numbers.
        mach: (f64, f64, f64),
        /// One per gain set.
        series: Vec<Series>,
    },
    /// Time responses at fixed Mach numbers, one curve per series (the
    /// hook for the time-response analysis).
    Response {
        /// The paper's Mach numbers.
        mach: Vec<f64>,
        /// The same Mach numbers as fractions of the computed Ma_c
        /// (e.g. 0.99 and 1.0), since the computed flutter point differs from the paper's.
        relative_to_critical: Vec<f64>,
        /// One per controller.
        series: Vec<Series>,
    },
}

/// A named case of the paper.
#[derive(Debug, Clone, PartialEq)]
pub struct Preset {
    /// The name (`fig4`).
    pub name: &'static str,
    /// What it reproduces, in one line.
    pub title: &'static str,
    /// The case every series starts from.
    pub config: Config,
    /// What is computed from it.
    pub figure: Figure,
}

/// Every preset name, in the paper's order.
pub const NAMES: [&str; 21] = [
    "default",
    "table1",
    "fig3",
    "fig4",
    "fig5",
    "fig6",
    "fig7",
    "fig8",
    "fig9",
    "fig10",
    "fig11",
    "fig12",
    "fig13",
    "fig14",
    "fig15",
    "section42",
    "yawed",
    "crossply",
    "angleply",
    "thermal",
    "lco_control",
];

/// The built-in case with its patch under control, the limit cycle asked at Ma = 8.7.
fn lco_control() -> Config {
    let mut c = controlled();
    c.nonlinear.mach = Some(8.7);
    c
}

/// Section 4.2's plate: the default plate without patch or control.
fn section42() -> Config {
    Config { patch: None, control: None, ..Config::default() }
}

/// The Section 4.2 plate with the flow yawed 30 degrees from x (MODEL.md section 12).
fn yawed() -> Config {
    let mut c = section42();
    c.flow.angle = 30.0;
    c
}

/// Table 1's plate: Song et al.'s square plate (MODEL.md section 8), no patch.
fn table1() -> Config {
    let mut c = section42();
    c.plate =
        PlateConfig { length: 0.45, width: 0.45, thickness: Some(0.045), layers: Some(10), ..PlateConfig::default() };
    c.gpl.weight_fraction = 0.01;
    // No patch: the sine modes are exact, one per (p, q); 6 x 6 holds the table's modes.
    c.modes = ModesConfig { x: Some(6), y: Some(6), retained: None, target: None };
    c
}

/// A composite skin on the Section 4.2 plate (0.6 x 0.4 m, no patch): 24
/// plies of 0.125 mm (h = 3 mm) of T300/5208 carbon/epoxy (Tsai and Hahn's
/// data: E1 = 181, E2 = 10.3, G12 = G13 = 7.17, G23 = 3.5 GPa, nu12 = 0.28,
/// rho = 1600 kg/m^3, alpha1 = 0.02e-6, alpha2 = 22.5e-6 /K) at `angles`,
/// mirrored (a symmetric stack, B = 0).
fn skin(angles: &[f64]) -> Config {
    let mut c = section42();
    c.plate.thickness = None;
    c.plate.layers = None;
    let cfrp = MaterialConfig {
        kind: MaterialKind::Orthotropic,
        youngs_modulus: None,
        poisson_ratio: None,
        density: Some(1600.0),
        thermal_expansion: None,
        e1: Some(181e9),
        e2: Some(10.3e9),
        g12: Some(7.17e9),
        nu12: Some(0.28),
        g13: Some(7.17e9),
        g23: Some(3.5e9),
        alpha1: Some(0.02e-6),
        alpha2: Some(22.5e-6),
        volume_fraction: None,
    };
    c.materials.insert("cfrp".into(), cfrp);
    let half: Vec<f64> = angles.iter().copied().cycle().take(12).collect();
    c.layer = half
        .iter()
        .chain(half.iter().rev())
        .map(|&angle| LayerConfig { thickness: 0.125e-3, angle, material: "cfrp".into() })
        .collect();
    c
}

/// The `crossply` skin heated by 20 K on held edges (MODEL.md section 11):
/// N = -N_T, an equal biaxial compression of 9050 N/m for this balanced
/// stack (Nxy = 0); it buckles at 25.86 K in mode (1,1), so the study's
/// range 0 to 24 K stays below buckling.
fn heated() -> Config {
    let mut c = skin(&[0.0, 90.0]);
    c.load = Some(LoadConfig { delta_t: 20.0, ..LoadConfig::default() });
    c
}

fn angle_ply() -> Config {
    let mut c = skin(&[45.0, -45.0]);
    c.discretization.kind = Kind::Spline;
    c.modes.retained = None;
    c
}

fn gains(kd: &str, ka: &str) -> Series {
    let label = match (kd, ka) {
        ("0", "0") => "Kd = Ka = 0".to_string(),
        (kd, "0") => format!("Kd = {kd}"),
        ("0", ka) => format!("Ka = {ka}"),
        (kd, ka) => format!("Kd = {kd}, Ka = {ka}"),
    };
    Series::new(&label, &[("control.kd", kd), ("control.ka", ka)])
}

fn controlled() -> Config {
    Config { patch: Some(PatchConfig::default().into()), control: Some(ControlConfig::default()), ..Config::default() }
}

/// Mach sweep of Figs. 5, 8, 11, 14: 1.5 to 10 in steps of 0.01 (the
/// paper's flutter points lie near 3 to 4.5; with the built-in air, the
/// computed ones near 8).
const SWEEP: (f64, f64, f64) = (1.5, 10.0, 0.01);

/// The paper's critical Mach number without control (Section 4.3).
pub const PAPER_CRITICAL_MACH: f64 = 3.09;

fn response(series: Vec<Series>, mach: &[f64]) -> Figure {
    // The paper's Mach numbers as fractions of its Ma_c = 3.09, to 5 digits (3.08 -> 0.99676).
    let rel = mach.iter().map(|m| (m / PAPER_CRITICAL_MACH * 1e5).round() / 1e5).collect();
    Figure::Response { mach: mach.to_vec(), relative_to_critical: rel, series }
}

/// The preset called `name` (see [`NAMES`]); an unknown name is an input
/// error that lists the names.
pub fn preset(name: &str) -> Result<Preset> {
    let (title, config, figure) = match name {
        "default" => (
            "the built-in case: Section 4.3 plate (X-GPL, g = 0.6 %, centred PZT-4 patch), no gains",
            Config::default(),
            Figure::Sweep { mach: SWEEP, series: vec![gains("0", "0")] },
        ),
        "lco_control" => (
            "past the flutter point: the built-in case's limit cycle at Ma = 8.7 (1.1 x its converged Ma_c 7.907) \
             against displacement feedback Kd up to the paper's 3e5 (von Karman model, 12 modes; docs/nonlinear.md); \
             study: LCO amplitude and peak voltage vs control.kd",
            lco_control(),
            Figure::Study { vary: vec!["control.kd=0:3e5:1.5e5".into()], critical_mach: false, limit_cycles: true },
        ),
        "section42" => (
            "Section 4.2 plate (a = 0.6, b = 0.4, h = 0.006 m, X-GPL, g = 0.6 %), no patch",
            section42(),
            Figure::Sweep { mach: SWEEP, series: vec![Series::new("no patch", &[])] },
        ),
        "yawed" => (
            "yawed flow: Section 4.2 plate (no patch) with the flow at 30 degrees from x; study: Ma_c vs flow.angle",
            yawed(),
            Figure::Study { vary: vec!["flow.angle=0:90:15".into()], critical_mach: true, limit_cycles: false },
        ),
        "crossply" => (
            "a 3 mm T300/5208 carbon/epoxy skin [0/90]6s on the Section 4.2 plate, sine basis (docs/laminates.md)",
            skin(&[0.0, 90.0]),
            Figure::Sweep { mach: SWEEP, series: vec![Series::new("[0/90]6s", &[])] },
        ),
        "angleply" => (
            "the same skin as [45/-45]6s (bending-twist coupling D16, D26), spline basis (docs/laminates.md)",
            angle_ply(),
            Figure::Sweep { mach: SWEEP, series: vec![Series::new("[45/-45]6s", &[])] },
        ),
        "thermal" => (
            "a heated panel: the crossply skin 20 K above its stress-free temperature on held edges \
             (buckles at 25.86 K); study: Ma_c vs load.delta_t (docs/loads.md)",
            heated(),
            Figure::Study { vary: vec!["load.delta_t=0:24:2".into()], critical_mach: true, limit_cycles: false },
        ),
        "table1" => (
            "Table 1: dimensionless frequencies of Song et al.'s square plate, epoxy, X and O (g = 1 %)",
            table1(),
            Figure::Frequencies {
                series: vec![
                    Series::new("epoxy", &[("gpl.weight_fraction", "0")]),
                    Series::new("X", &[("gpl.pattern", "X")]),
                    Series::new("O", &[("gpl.pattern", "O")]),
                ],
                modes: vec![(1, 1), (2, 1), (2, 2), (3, 1), (3, 2)],
            },
        ),
        "fig3" => (
            "Fig. 3: relative change of the fundamental frequency vs GPL weight fraction, X vs O (Section 4.2, no patch)",
            section42(),
            Figure::Study {
                vary: vec!["gpl.weight_fraction=0:0.01:0.001".into(), "gpl.pattern=X,O".into()],
                critical_mach: false,
                limit_cycles: false,
            },
        ),
        "fig4" => (
            "Fig. 4: critical Mach number vs GPL weight fraction, X vs O (Section 4.2, no patch; Ma_c <= 1.5 shown as 1.5)",
            section42(),
            Figure::Study {
                vary: vec!["gpl.weight_fraction=0:0.01:0.001".into(), "gpl.pattern=X,O".into()],
                critical_mach: true,
                limit_cycles: false,
            },
        ),
        "fig5" => (
            "Fig. 5: eigenvalues vs Mach number without control (paper: Ma_c = 3.09)",
            controlled(),
            Figure::Sweep { mach: SWEEP, series: vec![gains("0", "0")] },
        ),
        "fig8" => (
            "Fig. 8: eigenvalues vs Mach number, displacement feedback Kd = 0, 1.5e5, 3e5 (paper: 3.1 to 3.9)",
            controlled(),
            Figure::Sweep { mach: SWEEP, series: vec![gains("0", "0"), gains("1.5e5", "0"), gains("3e5", "0")] },
        ),
        "fig11" => (
            "Fig. 11: eigenvalues vs Mach number, acceleration feedback Ka = 0, 0.3, 0.5 (paper: 3.1 to 4.0)",
            controlled(),
            Figure::Sweep { mach: SWEEP, series: vec![gains("0", "0"), gains("0", "0.3"), gains("0", "0.5")] },
        ),
        "fig14" => (
            "Fig. 14: eigenvalues vs Mach number, combined feedback (paper: 4.0 single, 4.5 combined)",
            controlled(),
            Figure::Sweep { mach: SWEEP, series: vec![gains("0", "0.5"), gains("3e5", "0"), gains("3e5", "0.5")] },
        ),
        "fig6" => (
            "Fig. 6: responses below the flutter point, no control",
            controlled(),
            response(vec![gains("0", "0")], &[2.5, 2.8, 3.08]),
        ),
        "fig7" => ("Fig. 7: response at the flutter point, no control", controlled(), response(vec![gains("0", "0")], &[3.09])),
        "fig9" => (
            "Fig. 9: response below the flutter point (Ma = 3.08), without and with Kd = 3e5",
            controlled(),
            response(vec![gains("0", "0"), gains("3e5", "0")], &[3.08]),
        ),
        "fig10" => (
            "Fig. 10: response at the flutter point (Ma = 3.09), without and with Kd = 3e5",
            controlled(),
            response(vec![gains("0", "0"), gains("3e5", "0")], &[3.09]),
        ),
        "fig12" => (
            "Fig. 12: response below the flutter point (Ma = 3.08), without and with Ka = 0.5",
            controlled(),
            response(vec![gains("0", "0"), gains("0", "0.5")], &[3.08]),
        ),
        "fig13" => (
            "Fig. 13: response at the flutter point (Ma = 3.09), without and with Ka = 0.5",
            controlled(),
            response(vec![gains("0", "0"), gains("0", "0.5")], &[3.09]),
        ),
        "fig15" => (
            "Fig. 15: response at the flutter point (Ma = 3.09) under Kd, Ka and both",
            controlled(),
            response(vec![gains("0", "0"), gains("3e5", "0"), gains("0", "0.5"), gains("3e5", "0.5")], &[3.09]),
        ),
        _ => {
            return Err(Error::invalid("preset", name, format!("unknown preset; the presets are {}", NAMES.join(", "))))
        }
    };
    let name = NAMES.iter().copied().find(|n| *n == name).unwrap_or("default");
    Ok(Preset { name, title, config, figure })
}

/// Every preset, in [`NAMES`] order.
pub fn all() -> Vec<Preset> {
    NAMES.iter().filter_map(|n| preset(n).ok()).collect()
}

impl Preset {
    /// The preset as a TOML file: a comment header (title, what the figure
    /// varies) and the config, which [`Config::from_toml_str`] reads back.
    pub fn to_toml(&self) -> Result<String> {
        let mut head = format!("# aeroplate preset `{}`: {}\n", self.name, self.title);
        match &self.figure {
            Figure::Frequencies { series, .. } | Figure::Sweep { series, .. } | Figure::Response { series, .. } => {
                for s in series {
                    let sets: Vec<String> = s.set.iter().map(|(k, v)| format!("--set {k}={v}")).collect();
                    head.push_str(&format!("# series `{}`: {}\n", s.label, sets.join(" ")));
                }
            }
            Figure::Study { vary, .. } => {
                for v in vary {
                    head.push_str(&format!("# varies --vary {v}\n"));
                }
            }
        }
        match &self.figure {
            Figure::Sweep { mach, .. } => {
                head.push_str(&format!("# Mach sweep --mach {}:{}:{}\n", mach.0, mach.1, mach.2));
            }
            Figure::Response { mach, relative_to_critical, .. } => {
                head.push_str(&format!(
                    "# response at Mach {:?} (paper), i.e. {:?} x the computed Ma_c\n",
                    mach, relative_to_critical
                ));
            }
            _ => {}
        }
        Ok(format!("{head}\n{}", self.config.to_toml_string()?))
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_validates_and_round_trips_through_toml() {
        for p in all() {
            let text = p.to_toml().unwrap();
            let back = Config::from_toml_str(&text).unwrap();
            assert_eq!(back, p.config, "{}", p.name);
            p.config.validate().unwrap();
            if let Figure::Sweep { series, .. } | Figure::Response { series, .. } | Figure::Frequencies { series, .. } =
                &p.figure
            {
                for s in series {
                    s.apply(&p.config).unwrap().validate().unwrap();
                }
            }
        }
        assert_eq!(all().len(), NAMES.len());
    }

    #[test]
    fn paper_parameters() {
        let t = preset("table1").unwrap().config;
        assert_eq!((t.plate.length, t.plate.width, t.plate.thickness), (0.45, 0.45, Some(0.045)));
        assert_eq!(t.gpl.weight_fraction, 0.01);
        assert!(t.patch.is_none());
        let f = preset("fig14").unwrap();
        let Figure::Sweep { series, .. } = &f.figure else { panic!("fig14 is a sweep") };
        let last = series[2].apply(&f.config).unwrap().control.unwrap();
        assert_eq!((last.kd, last.ka), (3e5, 0.5));
        assert_eq!(f.config.gpl.weight_fraction, 0.006);
        let Figure::Response { mach, relative_to_critical, .. } = preset("fig9").unwrap().figure else {
            panic!("fig9 is a response")
        };
        assert_eq!((mach[0], relative_to_critical[0]), (3.08, 0.99676));
        let Figure::Response { relative_to_critical, .. } = preset("fig7").unwrap().figure else { panic!("fig7") };
        assert_eq!(relative_to_critical, vec![1.0]);
        let e = preset("fig99").unwrap_err();
        assert_eq!(e.parts().map(|p| (p.0, p.1)), Some(("preset", "fig99")), "{e}");
    }
}
