//! The laminate of a case, checked: either the explicit stack of
//! `[[layer]]` plies made of `[materials.NAME]`, or the `[gpl]` shorthand
//! (`plate.layers` equal Halpin-Tsai layers over `plate.thickness` by
//! `gpl.pattern`, MODEL.md section 1). Every rule fails with the key, the
//! value and the reason.

use crate::error::{Error, Result};
use crate::input::config::{Config, MaterialConfig, MaterialKind, Theory, DEFAULT_LAYERS, DEFAULT_THICKNESS};
use crate::input::validate::{finite, poisson, positive};
use crate::model::laminate::Laminate;
use crate::model::material::{halpin_tsai, Gpl, Isotropic, DEFAULT_EXPANSION};
use crate::model::ply::{Orthotropic, PlyMaterial};

/// Most plies of a stack (as `plate.layers`).
pub const MAX_PLIES: usize = 1000;

/// `v` (at `key`) if finite with |v| <= 1e-2 /K: a thermal expansion.
fn expansion(key: &str, v: f64) -> Result<f64> {
    finite(key, v)?;
    if v.abs() <= 1e-2 {
        Ok(v)
    } else {
        Err(Error::invalid(key, v, "is out of the physical range this model accepts: |value| <= 1e-2 (1/K)"))
    }
}

/// `v` (at `key`) if positive and within [lo, hi].
fn within(key: &str, v: f64, lo: f64, hi: f64) -> Result<f64> {
    positive(key, v)?;
    if v < lo || v > hi {
        return Err(Error::invalid(
            key,
            v,
            format!("is out of the physical range this model accepts: |value| in [{lo:e}, {hi:e}]"),
        ));
    }
    Ok(v)
}

fn modulus(key: &str, v: f64) -> Result<f64> {
    within(key, v, 1e3, 1e13)
}

fn density(key: &str, v: f64) -> Result<f64> {
    within(key, v, 1e-3, 1e5)
}

impl Config {
    /// `[matrix]` and `[gpl]` checked: the polymer, its expansion and the platelets.
    fn gpl_constituents(&self) -> Result<(Isotropic, f64, Gpl)> {
        let m = &self.matrix;
        let matrix = Isotropic {
            youngs_modulus: positive("matrix.youngs_modulus", m.youngs_modulus)?,
            density: positive("matrix.density", m.density)?,
            poisson_ratio: poisson("matrix.poisson_ratio", m.poisson_ratio)?,
        };
        let alpha_m = expansion("matrix.thermal_expansion", m.thermal_expansion.unwrap_or(DEFAULT_EXPANSION.0))?;
        let g = &self.gpl;
        let gpl = Gpl {
            material: Isotropic {
                youngs_modulus: positive("gpl.youngs_modulus", g.youngs_modulus)?,
                density: positive("gpl.density", g.density)?,
                poisson_ratio: poisson("gpl.poisson_ratio", g.poisson_ratio)?,
            },
            length: positive("gpl.length", g.length)?,
            width: positive("gpl.width", g.width)?,
            thickness: positive("gpl.thickness", g.thickness)?,
            thermal_expansion: expansion("gpl.thermal_expansion", g.thermal_expansion.unwrap_or(DEFAULT_EXPANSION.1))?,
        };
        Ok((matrix, alpha_m, gpl))
    }

    /// The checked laminate of an a x b plate (module docs).
    pub(crate) fn laminate(&self, a: f64, b: f64) -> Result<Laminate> {
        if self.layer.is_empty() {
            if !self.materials.is_empty() {
                let names: Vec<&str> = self.materials.keys().map(String::as_str).collect();
                return Err(Error::invalid(
                    "materials",
                    names.join(", "),
                    "[materials.NAME] tables are the ply materials of a [[layer]] stack, and the case has no \
                     [[layer]] (it would run the [gpl] shorthand plate instead): add the [[layer]] plies, or remove \
                     [materials]",
                ));
            }
            return self.shorthand(a, b);
        }
        // Every material is checked, whether a ply uses it or not.
        let mut checked = std::collections::BTreeMap::new();
        for (name, mc) in &self.materials {
            checked.insert(name.as_str(), self.material(name, mc)?);
        }
        let p = &self.plate;
        if let Some(h) = p.thickness {
            return Err(Error::invalid(
                "plate.thickness",
                h,
                "is given by the [[layer]] thicknesses: remove plate.thickness (or the [[layer]] stack)",
            ));
        }
        if let Some(n) = p.layers {
            return Err(Error::invalid(
                "plate.layers",
                n,
                "is given by the [[layer]] entries: remove plate.layers (or the [[layer]] stack)",
            ));
        }
        if self.layer.len() > MAX_PLIES {
            return Err(Error::invalid("layer", self.layer.len(), format!("at most {MAX_PLIES} plies")));
        }
        let mut plies = Vec::with_capacity(self.layer.len());
        for (k, l) in self.layer.iter().enumerate() {
            // Plies are numbered from 1, bottom to top, as in `layer.N.field` overrides.
            let at = |field: &str| format!("layer.{}.{field}", k + 1);
            let t = within(&at("thickness"), l.thickness, 1e-9, 1e2)?;
            let angle = finite(&at("angle"), l.angle)?;
            if angle.abs() > 360.0 {
                return Err(Error::invalid(&at("angle"), angle, "an angle in degrees lies in [-360, 360]"));
            }
            let Some(material) = checked.get(l.material.as_str()) else {
                let known: Vec<&str> = self.materials.keys().map(String::as_str).collect();
                return Err(Error::invalid(
                    &at("material"),
                    format!("\"{}\"", l.material),
                    if known.is_empty() {
                        "names no [materials.NAME] table (there are none)".to_string()
                    } else {
                        format!("names no [materials.NAME] table; the case has {}", known.join(", "))
                    },
                ));
            };
            plies.push((*material, t, angle.to_radians()));
        }
        let lam = Laminate::stack(&plies);
        let h = lam.thickness();
        if h >= a.min(b) {
            return Err(Error::invalid(
                "layer",
                h,
                "the total thickness of the plies must be smaller than the plate's length and width",
            ));
        }
        Ok(lam)
    }

    /// The `[gpl]` shorthand: today's equal layers, bit for bit.
    fn shorthand(&self, a: f64, b: f64) -> Result<Laminate> {
        let p = &self.plate;
        let h = positive("plate.thickness", p.thickness.unwrap_or(DEFAULT_THICKNESS))?;
        if h >= a.min(b) {
            return Err(Error::invalid("plate.thickness", h, "must be smaller than the plate's length and width"));
        }
        let layers = p.layers.unwrap_or(DEFAULT_LAYERS);
        if layers == 0 || layers > MAX_PLIES {
            return Err(Error::invalid("plate.layers", layers, "must be between 1 and 1000"));
        }
        let (matrix, alpha_m, gpl) = self.gpl_constituents()?;
        let wf = finite("gpl.weight_fraction", self.gpl.weight_fraction)?;
        if !(0.0..1.0).contains(&wf) {
            return Err(Error::invalid("gpl.weight_fraction", wf, "must satisfy 0 <= weight_fraction < 1"));
        }
        Ok(Laminate::graded(&matrix, alpha_m, &gpl, wf, self.gpl.pattern, layers, h))
    }

    /// The checked material `[materials.NAME]`: each kind takes its own
    /// keys (a key of another kind is an error), and an orthotropic one
    /// must be positive definite (nu12^2 < E1 / E2).
    fn material(&self, name: &str, mc: &MaterialConfig) -> Result<PlyMaterial> {
        let key = |field: &str| format!("materials.{name}.{field}");
        let given = [
            ("youngs_modulus", mc.youngs_modulus),
            ("poisson_ratio", mc.poisson_ratio),
            ("density", mc.density),
            ("thermal_expansion", mc.thermal_expansion),
            ("e1", mc.e1),
            ("e2", mc.e2),
            ("g12", mc.g12),
            ("nu12", mc.nu12),
            ("g13", mc.g13),
            ("g23", mc.g23),
            ("alpha1", mc.alpha1),
            ("alpha2", mc.alpha2),
            ("volume_fraction", mc.volume_fraction),
        ];
        let (kind, takes): (&str, &[&str]) = match mc.kind {
            MaterialKind::Isotropic => {
                ("isotropic", &["youngs_modulus", "poisson_ratio", "density", "thermal_expansion"])
            }
            MaterialKind::Orthotropic => {
                ("orthotropic", &["e1", "e2", "g12", "nu12", "density", "g13", "g23", "alpha1", "alpha2"])
            }
            MaterialKind::Gpl => ("gpl", &["volume_fraction"]),
        };
        for (field, v) in given {
            if let Some(v) = v.filter(|_| !takes.contains(&field)) {
                return Err(Error::invalid(
                    &key(field),
                    v,
                    format!("is not a key of kind = \"{kind}\" (it takes {})", takes.join(", ")),
                ));
            }
        }
        let need = |field: &str, v: Option<f64>| {
            v.ok_or_else(|| Error::invalid(&key(field), "absent", format!("is required for kind = \"{kind}\"")))
        };
        Ok(match mc.kind {
            MaterialKind::Isotropic => {
                let m = Isotropic {
                    youngs_modulus: modulus(&key("youngs_modulus"), need("youngs_modulus", mc.youngs_modulus)?)?,
                    density: density(&key("density"), need("density", mc.density)?)?,
                    poisson_ratio: poisson(&key("poisson_ratio"), need("poisson_ratio", mc.poisson_ratio)?)?,
                };
                PlyMaterial::Isotropic(m, expansion(&key("thermal_expansion"), mc.thermal_expansion.unwrap_or(0.0))?)
            }
            MaterialKind::Orthotropic => {
                let e1 = modulus(&key("e1"), need("e1", mc.e1)?)?;
                let e2 = modulus(&key("e2"), need("e2", mc.e2)?)?;
                let g12 = modulus(&key("g12"), need("g12", mc.g12)?)?;
                let nu12 = finite(&key("nu12"), need("nu12", mc.nu12)?)?;
                if nu12 * nu12 >= e1 / e2 {
                    return Err(Error::invalid(
                        &key("nu12"),
                        nu12,
                        format!(
                            "a positive-definite orthotropic ply needs nu12^2 < E1/E2 = {:.6} (here nu12^2 = {:.6})",
                            e1 / e2,
                            nu12 * nu12
                        ),
                    ));
                }
                let mindlin = self.analysis.theory == Theory::Mindlin;
                let shear = |field: &str, v: Option<f64>| -> Result<f64> {
                    match v {
                        Some(v) => modulus(&key(field), v),
                        None if mindlin => Err(Error::invalid(
                            &key(field),
                            "absent",
                            "the transverse shear modulus is required with analysis.theory = \"mindlin\"",
                        )),
                        // Unused by Kirchhoff.
                        None => Ok(g12),
                    }
                };
                PlyMaterial::Orthotropic(Orthotropic {
                    e1,
                    e2,
                    g12,
                    nu12,
                    g13: shear("g13", mc.g13)?,
                    g23: shear("g23", mc.g23)?,
                    density: density(&key("density"), need("density", mc.density)?)?,
                    alpha1: expansion(&key("alpha1"), mc.alpha1.unwrap_or(0.0))?,
                    alpha2: expansion(&key("alpha2"), mc.alpha2.unwrap_or(0.0))?,
                })
            }
            MaterialKind::Gpl => {
                let v = finite(&key("volume_fraction"), need("volume_fraction", mc.volume_fraction)?)?;
                if !(0.0..1.0).contains(&v) {
                    return Err(Error::invalid(&key("volume_fraction"), v, "must satisfy 0 <= volume_fraction < 1"));
                }
                let (matrix, alpha_m, gpl) = self.gpl_constituents()?;
                PlyMaterial::Isotropic(halpin_tsai(&matrix, &gpl, v), gpl.expansion(alpha_m, v))
            }
        })
    }
}
