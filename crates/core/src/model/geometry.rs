//! The plate's geometry: axis-aligned rectangles (the plate, a patch's
//! footprint) that the integrals are taken over.

/// An axis-aligned rectangle [x1, x2] x [y1, y2] (m).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Rect {
    /// Lower and upper x bounds.
    pub x: [f64; 2],
    /// Lower and upper y bounds.
    pub y: [f64; 2],
}

impl Rect {
    /// The whole plate [0, a] x [0, b].
    pub fn plate(a: f64, b: f64) -> Self {
        Rect { x: [0.0, a], y: [0.0, b] }
    }
    /// Centre of the rectangle.
    pub fn centre(&self) -> [f64; 2] {
        [(self.x[0] + self.x[1]) / 2.0, (self.y[0] + self.y[1]) / 2.0]
    }
}
