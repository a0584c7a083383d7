//! Input checks of the patches and their feedback law (MODEL.md sections 3,
//! 5 and 13): one `[patch]` with its `[control]`, or `[[patch]]` entries
//! with their own sensors and gains and an optional cross-feedback matrix.
//! Errors name the key as an override writes it: `patch.x`, `control.kd`
//! for the one patch, `patch.2.x`, `patch.2.kd` for the second entry.

use crate::error::{num, Error, Result};
use crate::input::checks::{finite, interval, positive};
use crate::input::config::{Config, ControlConfig, ControlKind, LqgConfig, PatchConfig, Patches, SensorConfig};
use crate::model::control::{Control, Lqg, Sensor};
use crate::model::geometry::Rect;
use crate::model::patch::Patch;

/// Most patches a case may have: each brings its own strain and sensor
/// rows over every coordinate, its feedback couples it with every other
/// patch (P x P gain matrices, Kp and Cp of rank P) and the checks compare
/// every pair; 64 covers any array of actuators a panel carries.
pub const MAX_PATCHES: usize = 64;

/// The validated patches of `cfg` on an a x b plate of thickness `h`.
pub(crate) fn patches(cfg: &Config, a: f64, b: f64, h: f64) -> Result<Vec<Patch>> {
    let Some(ps) = &cfg.patch else { return Ok(Vec::new()) };
    let count = ps.list().len();
    if count > MAX_PATCHES {
        return Err(Error::invalid(
            "patch",
            format!("{count} entries"),
            format!(
                "more than {MAX_PATCHES} patches: each adds its own strain and sensor vectors over every \
                 coordinate and couples with every other patch's feedback; give at most {MAX_PATCHES}"
            ),
        ));
    }
    let mut out: Vec<Patch> = Vec::new();
    for (i, pc) in ps.list().iter().enumerate() {
        let key = ps.key(i);
        let k = |field: &str| format!("{key}.{field}");
        let x = interval(&k("x"), pc.x, 0.0, a, "x")?;
        let y = interval(&k("y"), pc.y, 0.0, b, "y")?;
        let c11 = positive(&k("c11"), pc.c11)?;
        let c12 = finite(&k("c12"), pc.c12)?;
        if c12.abs() >= c11 {
            return Err(Error::invalid(&k("c12"), c12, "|c12| must be below c11 for a positive-definite patch"));
        }
        let thickness = positive(&k("thickness"), pc.thickness)?;
        // The plate theories are thin-section theories: plate and patch
        // together are thinner than the plate is long or wide (as the plate alone).
        if h + thickness >= a.min(b) {
            return Err(Error::invalid(
                &k("thickness"),
                thickness,
                format!(
                    "the section of plate and patch ({} m + {} m) must be thinner than the plate's length and \
                     width ({} m x {} m)",
                    crate::error::approx(h),
                    num(thickness),
                    num(a),
                    num(b)
                ),
            ));
        }
        let p = Patch {
            rect: Rect { x, y },
            thickness,
            c11,
            c12,
            c66: positive(&k("c66"), pc.c66)?,
            density: positive(&k("density"), pc.density)?,
            e31: finite(&k("e31"), pc.e31)?,
            face: pc.face,
        };
        // Two patches on one face cannot share area (one would sit on the other).
        if let Some(j) = out.iter().position(|q| q.face == p.face && overlap(&q.rect, &p.rect)) {
            return Err(Error::invalid(
                &k("x"),
                format!("[{}, {}] x [{}, {}]", num(x[0]), num(x[1]), num(y[0]), num(y[1])),
                format!("overlaps {} on the same face; patches on one face must not overlap", ps.key(j)),
            ));
        }
        out.push(p);
    }
    Ok(out)
}

/// Whether two rectangles share area (touching edges do not).
fn overlap(r: &Rect, s: &Rect) -> bool {
    r.x[0] < s.x[1] && s.x[0] < r.x[1] && r.y[0] < s.y[1] && s.y[0] < r.y[1]
}

/// The validated feedback law of `cfg` for its validated `patches`; `None`
/// without `[control]` and without any gain or sensor in an entry.
pub(crate) fn control(cfg: &Config, patches: &[Patch], a: f64, b: f64) -> Result<Option<Control>> {
    let cc = cfg.control.as_ref();
    let Some(ps) = &cfg.patch else {
        if let Some(c) = cc {
            let kd = finite("control.kd", c.kd)?;
            let ka = finite("control.ka", c.ka)?;
            let kv = finite("control.kv", c.kv)?;
            for (key, v) in [("control.kd", kd), ("control.kv", kv), ("control.ka", ka)] {
                if v != 0.0 {
                    return Err(Error::invalid(key, v, "a control gain needs a [patch] to act through"));
                }
            }
        }
        return Ok(None);
    };
    let list = ps.list();
    let np = list.len();
    let own = |pc: &PatchConfig| pc.kd.is_some() || pc.kv.is_some() || pc.ka.is_some() || pc.sensor.is_some();
    if cc.is_none() && !list.iter().any(own) {
        return Ok(None);
    }
    let dflt = ControlConfig::default();
    let c = cc.unwrap_or(&dflt);
    let mut kd = vec![vec![0.0; np]; np];
    let mut kv = vec![vec![0.0; np]; np];
    let mut ka = vec![vec![0.0; np]; np];
    let mut sensors = Vec::with_capacity(np);
    for (i, (pc, p)) in list.iter().zip(patches).enumerate() {
        let key = ps.key(i);
        // Each gain and the sensor with the key it was given under.
        let names = ["kd", "kv", "ka"];
        let mut gains: Vec<(f64, String)> =
            [pc.kd, pc.kv, pc.ka].iter().zip(names).map(|(g, n)| (g.unwrap_or(0.0), format!("{key}.{n}"))).collect();
        let mut sensor = (pc.sensor, format!("{key}.sensor"));
        if let Patches::One(_) = ps {
            // The paper's layout: the gains in [control]; the patch's own keys
            // are accepted too, but not both.
            let own = [pc.kd, pc.kv, pc.ka];
            for ((g, name), (o, v)) in gains.iter_mut().zip(names).zip(own.iter().zip([c.kd, c.kv, c.ka])) {
                match o {
                    Some(o) if v != 0.0 => {
                        return Err(Error::invalid(
                            &format!("patch.{name}"),
                            *o,
                            format!("is also given as control.{name} = {}; give the gain in one place", num(v)),
                        ))
                    }
                    None => *g = (v, format!("control.{name}")),
                    _ => {}
                }
            }
            match (pc.sensor, c.sensor) {
                (Some(_), Some(_)) => {
                    return Err(Error::invalid(
                        "patch.sensor",
                        "set",
                        "is also given as control.sensor; give the sensor in one place",
                    ))
                }
                (None, Some(s)) => sensor = (Some(s), "control.sensor".to_string()),
                _ => {}
            }
        }
        for (m, (g, gk)) in [&mut kd, &mut kv, &mut ka].into_iter().zip(&gains) {
            m[i][i] = finite(gk, *g)?;
        }
        sensors.push(match sensor.0 {
            Some(SensorConfig::Strain) => Sensor::Strain,
            Some(SensorConfig::Point(pt)) => Sensor::Point(point(&sensor.1, pt, a, b)?),
            None => Sensor::Point(p.rect.centre()),
        });
    }
    if let Patches::Many(_) = ps {
        for (name, v) in [("control.kd", c.kd), ("control.kv", c.kv), ("control.ka", c.ka)] {
            if v != 0.0 {
                return Err(Error::invalid(
                    name,
                    v,
                    "with [[patch]] entries each entry carries its own gains (patch.N.kd, ...); [control] holds \
                     only the cross-feedback matrices",
                ));
            }
        }
        if c.sensor.is_some() {
            return Err(Error::invalid(
                "control.sensor",
                "set",
                "with [[patch]] entries each entry carries its own sensor (patch.N.sensor)",
            ));
        }
    }
    for (name, given, m) in [
        ("control.kd_matrix", &c.kd_matrix, &mut kd),
        ("control.kv_matrix", &c.kv_matrix, &mut kv),
        ("control.ka_matrix", &c.ka_matrix, &mut ka),
    ] {
        let Some(g) = given else { continue };
        if g.len() != np || g.iter().any(|r| r.len() != np) {
            let shape = format!("{} rows of {:?} entries", g.len(), g.iter().map(Vec::len).collect::<Vec<_>>());
            return Err(Error::invalid(name, shape, format!("must be {np} x {np}, one row and column per patch")));
        }
        for (k, row) in g.iter().enumerate() {
            for (j, &v) in row.iter().enumerate() {
                m[k][j] += finite(name, v)?;
            }
        }
    }
    let lqg = lqg(c, &kd, &kv, &ka, np)?;
    Ok(Some(Control { sensors, kd, kv, ka, lqg }))
}

/// A sensor point, finite and on the plate.
fn point(key: &str, pt: [f64; 2], a: f64, b: f64) -> Result<[f64; 2]> {
    let shown = format!("[{}, {}]", num(pt[0]), num(pt[1]));
    if !pt[0].is_finite() || !pt[1].is_finite() {
        return Err(Error::invalid(key, shown, "must be finite numbers"));
    }
    if pt[0] < 0.0 || pt[0] > a || pt[1] < 0.0 || pt[1] > b {
        return Err(Error::invalid(key, shown, format!("must lie inside the plate [0, {a}] x [0, {b}]")));
    }
    Ok(pt)
}

/// The largest `control.lqg.modes`: the design's Riccati equations have
/// 4 modes^2 unknowns each.
pub const MAX_LQG_MODES: usize = 20;

/// The LQG settings of `c` (`control.kind = "lqg"`), checked: no static
/// gain beside them, a design of 1 to [`MAX_LQG_MODES`] modes, positive
/// weights, a design Mach number above 1; `None` for the static law
/// (which refuses a `[control.lqg]` table).
fn lqg(c: &ControlConfig, kd: &[Vec<f64>], kv: &[Vec<f64>], ka: &[Vec<f64>], np: usize) -> Result<Option<Lqg>> {
    if c.kind == ControlKind::Static {
        if c.lqg.is_some() {
            return Err(Error::invalid(
                "control.lqg",
                "set",
                "is given but control.kind is \"static\"; set control.kind = \"lqg\" to design an LQG controller",
            ));
        }
        return Ok(None);
    }
    for (name, g) in [("kd", kd), ("kv", kv), ("ka", ka)] {
        let given = (0..np).flat_map(|k| (0..np).map(move |j| (k, j))).find(|&(k, j)| g[k][j] != 0.0);
        if let Some((k, j)) = given {
            let key = match (np, k == j) {
                (1, _) => format!("control.{name}"),
                (_, true) => format!("patch.{}.{name}", k + 1),
                (_, false) => format!("control.{name}_matrix"),
            };
            return Err(Error::invalid(
                &key,
                g[k][j],
                "is a static gain, but control.kind = \"lqg\": the LQG compensator drives the patches; give no static gain",
            ));
        }
    }
    let dflt = LqgConfig::default();
    let l = c.lqg.as_ref().unwrap_or(&dflt);
    if l.modes == 0 || l.modes > MAX_LQG_MODES {
        return Err(Error::invalid(
            "control.lqg.modes",
            l.modes,
            format!("must be 1 to {MAX_LQG_MODES} structural modes of the design model"),
        ));
    }
    let mach = match l.mach {
        Some(m) if !(m.is_finite() && m > 1.0) => {
            return Err(Error::invalid("control.lqg.mach", m, "must be a Mach number above 1 (piston theory)"))
        }
        m => m,
    };
    Ok(Some(Lqg {
        modes: l.modes,
        mach,
        state_weight: positive("control.lqg.state_weight", l.state_weight)?,
        control_weight: positive("control.lqg.control_weight", l.control_weight)?,
        process_noise: positive("control.lqg.process_noise", l.process_noise)?,
        sensor_noise: positive("control.lqg.sensor_noise", l.sensor_noise)?,
    }))
}
