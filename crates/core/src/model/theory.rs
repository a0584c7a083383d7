//! The plate's kinematic assumptions: the plate theory of the structural
//! model and the in-plane condition of its held edges. The schema
//! (`[analysis] theory`, `plate.inplane`) reads them as they are here.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The plate theory of the structural model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Theory {
    /// Classical (Kirchhoff) plate, w only, no rotary inertia (MODEL.md section 2).
    #[default]
    Kirchhoff,
    /// First-order shear deformation (Mindlin) plate: w, phi_x, phi_y, shear
    /// correction factor and rotary inertia I2 (docs/theory-mindlin.md).
    Mindlin,
}

/// How one edge holds the in-plane displacements (`plate.inplane` letters).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hold {
    /// H, held (immovable): u = v = 0 on the edge.
    Held,
    /// S, sliding: the displacement normal to the edge is zero, the edge
    /// slides freely along itself (N_ns = 0 there).
    Sliding,
    /// F, free: nothing held (N_n = N_ns = 0).
    Free,
}

impl Hold {
    /// (normal held, tangential held).
    pub fn holds(self) -> (bool, bool) {
        match self {
            Hold::Held => (true, true),
            Hold::Sliding => (true, false),
            Hold::Free => (false, false),
        }
    }
    fn letter(self) -> char {
        match self {
            Hold::Held => 'H',
            Hold::Sliding => 'S',
            Hold::Free => 'F',
        }
    }
}

/// The in-plane condition of the edges (`plate.inplane`; docs/laminates.md,
/// docs/nonlinear.md): the in-plane displacements of an unsymmetric stack
/// on the spline basis, and the membrane of the large-deflection model.
/// Written as `"immovable"` (the default), `"movable"`, or four letters
/// H, S, F for the edges x = 0, y = 0, x = a, y = b (the order of
/// `plate.edges`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum InPlane {
    /// u = v = 0 on every S or C edge, free on F edges (on a simply
    /// supported plate the same as "HHHH").
    #[default]
    Immovable,
    /// The normal displacement is free, the tangential one held (u free and
    /// v = 0 on x = const; v free and u = 0 on y = const), on S and C edges.
    Movable,
    /// Each edge's own hold, whatever its bending condition.
    Edges([Hold; 4]),
}

impl InPlane {
    /// True for the default, [`InPlane::Immovable`] (not printed).
    pub fn is_default(&self) -> bool {
        *self == InPlane::Immovable
    }

    /// (normal held, tangential held) on each edge (x = 0, y = 0, x = a,
    /// y = b), given which edges are free in bending (`bending_free`): the
    /// named conditions hold only S and C edges.
    pub fn holds(&self, bending_free: [bool; 4]) -> [(bool, bool); 4] {
        std::array::from_fn(|e| match self {
            InPlane::Edges(h) => h[e].holds(),
            _ if bending_free[e] => (false, false),
            InPlane::Immovable => (true, true),
            InPlane::Movable => (false, true),
        })
    }
}

/// Whether the in-plane holds `holds` (per edge, (normal, tangential))
/// leave a rigid in-plane motion u = tx - c y, v = ty + c x of the
/// a x b plate free: the rank of the conditions they put on (tx, ty, c)
/// is below 3.
pub fn leaves_rigid_motion(holds: [(bool, bool); 4], a: f64, b: f64) -> bool {
    let mut rows: Vec<[f64; 3]> = Vec::new();
    for (e, &(n, t)) in holds.iter().enumerate() {
        let along_y = e % 2 == 0; // x = const edges run along y
        let at = match e {
            2 => a,
            3 => b,
            _ => 0.0,
        };
        if n {
            // The normal displacement varies along the edge with c.
            rows.push(if along_y { [1.0, 0.0, 0.0] } else { [0.0, 1.0, 0.0] });
            rows.push([0.0, 0.0, 1.0]);
        }
        if t {
            rows.push(if along_y { [0.0, 1.0, at] } else { [1.0, 0.0, -at] });
        }
    }
    let m = nalgebra::DMatrix::from_fn(rows.len().max(1), 3, |r, c| rows.get(r).map_or(0.0, |row| row[c]));
    m.rank(1e-9 * a.max(b).max(1.0)) < 3
}

impl std::fmt::Display for InPlane {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            InPlane::Immovable => f.write_str("immovable"),
            InPlane::Movable => f.write_str("movable"),
            InPlane::Edges(h) => h.iter().try_for_each(|e| write!(f, "{}", e.letter())),
        }
    }
}

impl std::str::FromStr for InPlane {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "immovable" => return Ok(InPlane::Immovable),
            "movable" => return Ok(InPlane::Movable),
            _ => {}
        }
        let letters: Vec<char> = s.chars().collect();
        let hold = |c: char| match c {
            'H' => Some(Hold::Held),
            'S' => Some(Hold::Sliding),
            'F' => Some(Hold::Free),
            _ => None,
        };
        match letters.iter().map(|&c| hold(c)).collect::<Option<Vec<Hold>>>() {
            Some(h) if h.len() == 4 => Ok(InPlane::Edges([h[0], h[1], h[2], h[3]])),
            _ => Err(format!(
                "expected \"immovable\", \"movable\" or four letters H (held), S (sliding), F (free) for the edges \
                 x = 0, y = 0, x = a, y = b, got \"{s}\""
            )),
        }
    }
}

impl Serialize for InPlane {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for InPlane {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

impl JsonSchema for InPlane {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "InPlane".into()
    }
    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "description": "The in-plane edge condition (docs/laminates.md, docs/nonlinear.md).",
            "type": "string",
            "oneOf": [
                { "const": "immovable", "description": "u = v = 0 on every S or C edge, free on F edges (the default; on a simply supported plate the same as \"HHHH\")." },
                { "const": "movable", "description": "The normal displacement free, the tangential one held, on S and C edges." },
                { "pattern": "^[HSF]{4}$", "description": "Four letters for the edges x = 0, y = 0, x = a, y = b: H held (u = v = 0), S sliding (normal displacement zero, free along the edge), F free." }
            ]
        })
    }
}
