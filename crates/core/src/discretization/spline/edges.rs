//! Edge conditions (MODEL.md section 9) and which 1-D functions each one
//! removes from each field.
//!
//! Four letters for the edges x = 0, y = 0, x = a, y = b, in that order.
//! The open knot vector makes exactly one function nonzero at an end and
//! exactly two with a slope there, so an essential condition is imposed by
//! dropping functions:
//!
//! | edge | Kirchhoff (w) | Mindlin w | Mindlin normal rotation | Mindlin tangential rotation |
//! |---|---|---|---|---|
//! | S | w = 0: drop 1 | drop 1 | free | = 0: drop 1 ("hard" SS) |
//! | C | w = w_n = 0: drop 2 | drop 1 | = 0: drop 1 | = 0: drop 1 |
//! | F | nothing | nothing | nothing | nothing |
//!
//! The in-plane displacements u, v of a coupled laminate (B != 0) are held
//! on S and C edges by `plate.inplane`: `"immovable"` drops the end
//! function of both; `"movable"` only the tangential one (v on x = const,
//! u on y = const), leaving the normal displacement free. F holds nothing.
//!
//! On an edge x = const the normal rotation is phi_x and the tangential one
//! phi_y; on y = const the other way round. Hard SS is what the sine
//! basis' Mindlin family (sin/cos, crates/core/src/discretization/sine/mindlin.rs) satisfies,
//! so SSSS gives the same physics in both.

use super::space::Field;
use crate::error::{Error, Result};
use crate::model::theory::{InPlane, Theory};
use std::fmt;
use std::str::FromStr;

/// One edge's condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Edge {
    /// Simply supported: w = 0 (Mindlin: also the tangential rotation).
    S,
    /// Clamped: w = 0 and dw/dn = 0 (Mindlin: w and both rotations).
    C,
    /// Free: nothing imposed.
    F,
}

/// Conditions of the edges x = 0, y = 0, x = a, y = b, in that order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Edges(pub [Edge; 4]);

impl Edges {
    /// All four edges simply supported (the sine basis' case).
    pub const SSSS: Edges = Edges([Edge::S; 4]);

    /// The conditions at x = 0 and x = a.
    pub fn x_ends(&self) -> [Edge; 2] {
        [self.0[0], self.0[2]]
    }

    /// The conditions at y = 0 and y = b.
    pub fn y_ends(&self) -> [Edge; 2] {
        [self.0[1], self.0[3]]
    }

    /// How many 1-D functions of `field`'s basis along x (`along_x`) or y
    /// are dropped at each end of that axis (the module's table).
    pub fn dropped(&self, theory: Theory, field: Field, along_x: bool) -> [usize; 2] {
        let ends = if along_x { self.x_ends() } else { self.y_ends() };
        ends.map(|e| drop_count(theory, field, along_x, e))
    }
}

impl Edges {
    /// How many 1-D functions of the in-plane field `field` (U or V) are
    /// dropped at each end along x (`along_x`) or y, under the in-plane
    /// condition `c` (module docs).
    pub fn dropped_inplane(&self, c: InPlane, field: Field, along_x: bool) -> [usize; 2] {
        let holds = c.holds(self.0.map(|e| e == Edge::F));
        let ends = if along_x { [holds[0], holds[2]] } else { [holds[1], holds[3]] };
        // The normal displacement of an edge x = const is u; of y = const, v.
        let normal = (field == Field::U) == along_x;
        ends.map(|(n, t)| usize::from(if normal { n } else { t }))
    }
}

/// Functions dropped at one end, along an axis, for one field (module table).
fn drop_count(theory: Theory, field: Field, along_x: bool, e: Edge) -> usize {
    match (theory, field, e) {
        (_, _, Edge::F) => 0,
        (Theory::Kirchhoff, _, Edge::S) => 1,
        (Theory::Kirchhoff, _, Edge::C) => 2,
        (Theory::Mindlin, Field::W, _) => 1,
        (Theory::Mindlin, _, Edge::C) => 1,
        // S: the rotation about the edge normal (tangential) is held. Along
        // x (edges x = const) that is phi_y; along y it is phi_x.
        (Theory::Mindlin, Field::PhiX, Edge::S) => usize::from(!along_x),
        (Theory::Mindlin, Field::PhiY, Edge::S) => usize::from(along_x),
        // The in-plane fields use `Edges::dropped_inplane`; held like w here.
        (_, Field::U | Field::V, _) => 1,
    }
}

impl FromStr for Edges {
    type Err = Error;
    /// Parse four letters S, C, F (case-insensitive), e.g. "CCSS".
    fn from_str(s: &str) -> Result<Self> {
        let bad = || {
            Error::invalid(
                "edges",
                format!("\"{s}\""),
                "four letters S, C or F for the edges x = 0, y = 0, x = a, y = b",
            )
        };
        let letters: Vec<char> = s.trim().chars().collect();
        if letters.len() != 4 {
            return Err(bad());
        }
        let mut e = [Edge::S; 4];
        for (slot, c) in e.iter_mut().zip(letters) {
            *slot = match c.to_ascii_uppercase() {
                'S' => Edge::S,
                'C' => Edge::C,
                'F' => Edge::F,
                _ => return Err(bad()),
            };
        }
        Ok(Edges(e))
    }
}

impl fmt::Display for Edges {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for e in self.0 {
            write!(f, "{e:?}")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_and_refuse() {
        let e: Edges = "ccsf".parse().unwrap();
        assert_eq!(e.0, [Edge::C, Edge::C, Edge::S, Edge::F]);
        assert_eq!(e.to_string(), "CCSF");
        for bad in ["SSS", "SSSSS", "SSXS", ""] {
            let err = bad.parse::<Edges>().unwrap_err();
            assert_eq!(err.key(), Some("edges"));
            assert!(err.to_string().contains(&format!("\"{bad}\"")), "{err}");
        }
    }

    #[test]
    fn mindlin_hard_simple_support() {
        let e = Edges::SSSS;
        assert_eq!(e.dropped(Theory::Mindlin, Field::PhiX, true), [0, 0]);
        assert_eq!(e.dropped(Theory::Mindlin, Field::PhiX, false), [1, 1]);
        assert_eq!(e.dropped(Theory::Mindlin, Field::PhiY, true), [1, 1]);
        assert_eq!(e.dropped(Theory::Mindlin, Field::PhiY, false), [0, 0]);
        let c: Edges = "CFCF".parse().unwrap();
        assert_eq!(c.dropped(Theory::Kirchhoff, Field::W, true), [2, 2]);
        assert_eq!(c.dropped(Theory::Kirchhoff, Field::W, false), [0, 0]);
    }
}
