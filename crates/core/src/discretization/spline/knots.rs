//! Breakpoints and open knot vectors along one axis: the plate's ends, every
//! patch edge, spans graded geometrically toward each patch edge, and the
//! reduced continuity at patch edges (the stiffness jumps there).

use super::bspline::BSplineBasis;

/// How fine the spline space is. Along an axis of length L the breakpoints
/// are the ends, the patch edges and, in each piece between them,
/// `round(spans * piece / L)` (at least 1) equal spans; the span of width
/// h next to each patch edge is then graded by the breakpoints
/// e -+ h grading^k, k = 1..=levels (a geometric mesh toward the edge).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SplineSpec {
    /// Polynomial degree p (>= 3 for Kirchhoff, >= 2 for Mindlin).
    pub degree: usize,
    /// Number of roughly uniform base spans over the axis' full length.
    pub spans: usize,
    /// Levels of geometric refinement on each side of a patch edge.
    pub levels: usize,
    /// Grading factor sigma in (0, 1): the ratio of successive graded spans.
    pub grading: f64,
}

impl Default for SplineSpec {
    /// Degree 4, 12 base spans, 2 levels graded by 0.25 (docs/spline.md:
    /// the measured choice for the built-in case).
    fn default() -> Self {
        SplineSpec { degree: 4, spans: 12, levels: 2, grading: 0.25 }
    }
}

/// Largest ratio of a plate side to the finest span of the spline mesh
/// along it ([`crate::input::mesh`] refuses a finer mesh, and a basis grows
/// no finer). Measured on the built-in case (degree 4; docs/reliability.md):
/// a finest span of 1/3072 of the side gives the fundamental frequency
/// within 1e-7 of the converged value, 1/12288 is 7e-5 off, 1/49152 0.3 %
/// off, and at 1/196608 the stiffness matrix is no longer positive definite.
pub const MAX_SIDE_TO_SPAN: f64 = 4096.0;

/// The smallest gap between consecutive `breaks`.
pub fn finest_span(breaks: &[f64]) -> f64 {
    breaks.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min)
}

/// Whether the mesh of `spec` on [0, length] with patch edges `edges`
/// resolves in a double: its finest span is at least length / [`MAX_SIDE_TO_SPAN`].
pub fn resolves(length: f64, edges: &[f64], spec: &SplineSpec) -> bool {
    length / finest_span(&breakpoints(length, edges, spec)) <= MAX_SIDE_TO_SPAN
}

/// The ends of the pieces of [0, length]: 0, the interior `edges` (patch
/// edges strictly inside, within 1e-12 length), length; sorted, distinct.
fn piece_ends(length: f64, edges: &[f64]) -> Vec<f64> {
    let tol = 1e-12 * length;
    let mut special: Vec<f64> = vec![0.0, length];
    special.extend(edges.iter().copied().filter(|&e| e > tol && e < length - tol));
    special.sort_by(f64::total_cmp);
    special.dedup_by(|a, b| (*a - *b).abs() <= tol);
    special
}

/// Sorted distinct breakpoints on [0, length]: the ends, the interior
/// `edges` (patch edges strictly inside), the base spans and the graded
/// spans of [`SplineSpec`].
pub fn breakpoints(length: f64, edges: &[f64], spec: &SplineSpec) -> Vec<f64> {
    let tol = 1e-12 * length;
    let special = piece_ends(length, edges);
    let mut out = Vec::new();
    // Width of the uniform spans of each piece, for the grading.
    let mut widths = Vec::new();
    for w in special.windows(2) {
        let piece = w[1] - w[0];
        let n = ((spec.spans as f64 * piece / length).round() as usize).max(1);
        let h = piece / n as f64;
        widths.push(h);
        for i in 0..n {
            out.push(w[0] + i as f64 * h);
        }
    }
    out.push(length);
    for (k, &e) in special.iter().enumerate().skip(1).take(special.len().saturating_sub(2)) {
        let (hl, hr) = (widths[k - 1], widths[k]);
        let mut f = 1.0;
        for _ in 0..spec.levels {
            f *= spec.grading;
            out.push(e - hl * f);
            out.push(e + hr * f);
        }
    }
    out.sort_by(f64::total_cmp);
    out.dedup_by(|a, b| (*a - *b).abs() <= tol);
    out
}

/// Whether `spans` base spans divide every piece of [0, length] between
/// the ends and the interior `edges` into a whole number of equal spans of
/// width length / spans exactly (within 1e-9 of an integer): then the
/// breakpoints of `spans` and of any multiple of it are the same mesh
/// scaled about every patch edge (graded spans included), the condition
/// for a refinement sequence v(h) = L + C h^p without rounding noise.
pub fn divides_pieces(length: f64, edges: &[f64], spans: usize) -> bool {
    piece_ends(length, edges).windows(2).all(|w| {
        let n = spans as f64 * (w[1] - w[0]) / length;
        n.round() >= 1.0 && (n - n.round()).abs() <= 1e-9
    })
}

/// The open knot vector of degree p on `breaks`: p + 1 copies of each end,
/// `reduced_multiplicity` copies of each breakpoint within 1e-12 L of one of
/// `reduced` (continuity C^(p - multiplicity) there), one copy of every
/// other breakpoint (C^(p-1)).
pub fn knot_vector(breaks: &[f64], degree: usize, reduced: &[f64], reduced_multiplicity: usize) -> Vec<f64> {
    let length = breaks[breaks.len() - 1] - breaks[0];
    let tol = 1e-12 * length;
    let mut k = Vec::new();
    for (i, &b) in breaks.iter().enumerate() {
        let m = if i == 0 || i + 1 == breaks.len() {
            degree + 1
        } else if reduced.iter().any(|&r| (r - b).abs() <= tol) {
            reduced_multiplicity.clamp(1, degree)
        } else {
            1
        };
        k.extend(std::iter::repeat_n(b, m));
    }
    k
}

/// The B-spline basis along an axis [0, length] with patch edges `edges`:
/// [`breakpoints`] and [`knot_vector`] with multiplicity
/// `edge_multiplicity` at the patch edges (p - 1, C1, for Kirchhoff; p, C0,
/// for Mindlin).
pub fn axis_basis(length: f64, edges: &[f64], spec: &SplineSpec, edge_multiplicity: usize) -> BSplineBasis {
    let br = breakpoints(length, edges, spec);
    BSplineBasis::new(spec.degree, knot_vector(&br, spec.degree, edges, edge_multiplicity))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whole_spans_per_piece() {
        // Pieces a/3 and b/4, b/2, b/4 (the built-in patch): multiples of 3 and 4.
        assert!(divides_pieces(0.3, &[0.1, 0.2], 3) && divides_pieces(0.3, &[0.1, 0.2], 12));
        assert!(!divides_pieces(0.3, &[0.1, 0.2], 4));
        assert!(divides_pieces(0.3, &[0.075, 0.225], 4) && !divides_pieces(0.3, &[0.075, 0.225], 6));
        assert!(!divides_pieces(0.3, &[0.1, 0.2], 1));
        assert!(divides_pieces(1.0, &[], 1));
    }

    #[test]
    fn breakpoints_hold_the_patch_edges_and_the_grading() {
        let spec = SplineSpec { degree: 4, spans: 6, levels: 2, grading: 0.5 };
        let b = breakpoints(0.6, &[0.2, 0.4], &spec);
        // Pieces of 0.2 get 2 spans of 0.1; graded points 0.05, 0.025 away.
        let expect = [0.0, 0.1, 0.15, 0.175, 0.2, 0.225, 0.25, 0.3, 0.35, 0.375, 0.4, 0.425, 0.45, 0.5, 0.6];
        assert_eq!(b.len(), expect.len(), "{b:?}");
        for (x, e) in b.iter().zip(expect) {
            assert!((x - e).abs() < 1e-15, "{b:?}");
        }
        let k = knot_vector(&b, 4, &[0.2, 0.4], 3);
        assert_eq!(k.iter().filter(|&&x| (x - 0.2).abs() < 1e-15).count(), 3);
        assert_eq!(k.iter().filter(|&&x| x == 0.0).count(), 5);
        assert_eq!(k.iter().filter(|&&x| (x - 0.175).abs() < 1e-15).count(), 1);
    }
}
