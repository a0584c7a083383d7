//! The tensor-product spline space of a plate: one B-spline basis along x
//! and one along y (shared by all fields), and per field the range of 1-D
//! functions kept after the edge conditions ([`super::edges`]).
//!
//! Coordinate ordering: fields in blocks, `[w]` for Kirchhoff and
//! `[w | phi_x | phi_y]` for Mindlin (as discretization/sine/mindlin.rs), then
//! `[u | v]`, the in-plane displacements of the reference (mid-)plane, when
//! the laminate couples stretching and bending (B != 0, MODEL.md section 10). Inside a
//! block, x-major: the function X_i(x) Y_j(y) (i, j the kept indices,
//! counted from 0 within the block's ranges) is coordinate
//! offset + i * ny + j, ny the block's number of kept y functions, as the
//! sine basis' (i - 1) my + (j - 1).

use super::bspline::BSplineBasis;
use super::edges::Edges;
use super::knots::{axis_basis, SplineSpec};
use crate::error::{Error, Result};
use crate::model::geometry::Rect;
use crate::model::theory::{InPlane, Theory};
use std::ops::Range;

/// Which field a coordinate belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Field {
    /// Transverse displacement w.
    W,
    /// Rotation phi_x (u = z phi_x), Mindlin only.
    PhiX,
    /// Rotation phi_y (v = z phi_y), Mindlin only.
    PhiY,
    /// In-plane displacement u0 of the mid-plane along x (B != 0 only).
    U,
    /// In-plane displacement v0 of the mid-plane along y (B != 0 only).
    V,
}

/// One field's block of coordinates: the kept 1-D functions along x and y
/// (indices into the axis bases) and the block's first coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldSpace {
    /// The field.
    pub field: Field,
    /// Kept functions of the x basis.
    pub x: Range<usize>,
    /// Kept functions of the y basis.
    pub y: Range<usize>,
    /// Index of the block's first coordinate.
    pub offset: usize,
}

impl FieldSpace {
    /// Number of coordinates in the block.
    pub fn len(&self) -> usize {
        self.x.len() * self.y.len()
    }
    /// True for an empty block.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Coordinate of the product X_i Y_j (axis-basis indices i, j, kept).
    pub fn index(&self, i: usize, j: usize) -> usize {
        self.offset + (i - self.x.start) * self.y.len() + (j - self.y.start)
    }
}

/// The discretization: axis bases, fields, edge conditions and plate size.
#[derive(Debug, Clone, PartialEq)]
pub struct SplineSpace {
    /// Plate theory (Kirchhoff: w; Mindlin: w, phi_x, phi_y).
    pub theory: Theory,
    /// Plate length a (x) and width b (y) (m).
    pub size: [f64; 2],
    /// The spline basis along x.
    pub bx: BSplineBasis,
    /// The spline basis along y.
    pub by: BSplineBasis,
    /// The field blocks, in coordinate order.
    pub fields: Vec<FieldSpace>,
    /// The edge conditions.
    pub edges: Edges,
    /// The refinement it was built from.
    pub spec: SplineSpec,
    /// The in-plane condition of held edges when the space has u, v.
    pub inplane: Option<InPlane>,
}

impl SplineSpace {
    /// The space of an a x b plate with patches on `patches`: every patch
    /// edge is a breakpoint of continuity C1 (Kirchhoff, knot multiplicity
    /// p - 1) or C0 (Mindlin, multiplicity p). With `inplane` (a
    /// laminate with B != 0) the space also has the in-plane fields u, v,
    /// held on S and C edges as `inplane` says ([`Edges::dropped_inplane`]).
    pub fn new(
        a: f64,
        b: f64,
        patches: &[Rect],
        theory: Theory,
        edges: Edges,
        spec: SplineSpec,
        inplane: Option<InPlane>,
    ) -> Result<Self> {
        let min_degree = if theory == Theory::Kirchhoff { 3 } else { 2 };
        if spec.degree < min_degree {
            return Err(Error::invalid("spline.degree", spec.degree, format!("must be at least {min_degree}")));
        }
        if spec.spans == 0 {
            return Err(Error::invalid("spline.spans", spec.spans, "must be at least 1"));
        }
        if !(spec.grading > 0.0 && spec.grading < 1.0) {
            return Err(Error::invalid("spline.grading", spec.grading, "must lie in (0, 1)"));
        }
        let mult = if theory == Theory::Kirchhoff { spec.degree - 1 } else { spec.degree };
        let ex: Vec<f64> = patches.iter().flat_map(|r| r.x).collect();
        let ey: Vec<f64> = patches.iter().flat_map(|r| r.y).collect();
        let bx = axis_basis(a, &ex, &spec, mult);
        let by = axis_basis(b, &ey, &spec, mult);
        let mut list: Vec<Field> =
            if theory == Theory::Kirchhoff { vec![Field::W] } else { vec![Field::W, Field::PhiX, Field::PhiY] };
        if inplane.is_some() {
            list.extend([Field::U, Field::V]);
        }
        let mut fields = Vec::new();
        let mut offset = 0;
        for field in list {
            let ([x0, x1], [y0, y1]) = match inplane.filter(|_| matches!(field, Field::U | Field::V)) {
                Some(c) => (edges.dropped_inplane(c, field, true), edges.dropped_inplane(c, field, false)),
                None => (edges.dropped(theory, field, true), edges.dropped(theory, field, false)),
            };
            if x0 + x1 >= bx.len() || y0 + y1 >= by.len() {
                return Err(Error::invalid("spline.spans", spec.spans, "too few functions for the edge conditions"));
            }
            let fs = FieldSpace { field, x: x0..bx.len() - x1, y: y0..by.len() - y1, offset };
            offset += fs.len();
            fields.push(fs);
        }
        Ok(SplineSpace { theory, size: [a, b], bx, by, fields, edges, spec, inplane })
    }

    /// Number of coordinates.
    pub fn dof(&self) -> usize {
        self.fields.iter().map(FieldSpace::len).sum()
    }

    /// The block of `field`, if the theory has it.
    pub fn field(&self, field: Field) -> Option<&FieldSpace> {
        self.fields.iter().find(|f| f.field == field)
    }

    /// Field and axis-basis indices (i, j) of coordinate `c`.
    pub fn coordinate(&self, c: usize) -> (Field, usize, usize) {
        let f = self.fields.iter().find(|f| c >= f.offset && c < f.offset + f.len()).expect("coordinate in range");
        let r = c - f.offset;
        (f.field, f.x.start + r / f.y.len(), f.y.start + r % f.y.len())
    }

    /// Whether each coordinate is a w amplitude (false on rotations and on u, v).
    pub fn is_w(&self) -> Vec<bool> {
        (0..self.dof()).map(|c| c < self.fields[0].len()).collect()
    }

    /// w(x, y) per coordinate: X_i(x) Y_j(y) on the w block, zero on the
    /// rotations (the sensor row W(x0, y0)^T of MODEL.md section 5).
    pub fn w_row(&self, x: f64, y: f64) -> Vec<f64> {
        let (vx, vy) = (self.bx.all(x, 0), self.by.all(y, 0));
        let mut out = vec![0.0; self.dof()];
        let w = &self.fields[0];
        for i in w.x.clone() {
            for j in w.y.clone() {
                out[w.index(i, j)] = vx[i] * vy[j];
            }
        }
        out
    }

    /// w(x, y) of the coordinate vector `r`.
    pub fn w_at(&self, r: &[f64], x: f64, y: f64) -> f64 {
        self.w_row(x, y).iter().zip(r).map(|(a, b)| a * b).sum()
    }
}
