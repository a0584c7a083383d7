//! [`Shape`]: the sizes of a discretization's matrices that bound the
//! memory and work of its analyses (read by [`crate::system::cost`]).

/// The sizes of one discretization's assembled matrices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shape {
    /// Generalised coordinates N.
    pub dof: usize,
    /// Nonzeros of one assembled N x N matrix (N^2 when dense).
    pub nonzeros: f64,
    /// Half-bandwidth of the coordinates in a banded ordering (N when
    /// dense): a sparse factor of such a matrix has at most
    /// N (bandwidth + 1) nonzeros per triangle and costs at most
    /// N bandwidth^2 operations.
    pub bandwidth: f64,
    /// Whether the matrices are sparse (factored, not diagonalised: the
    /// structural modes come from shift-invert Lanczos).
    pub sparse: bool,
}

impl Shape {
    /// The shape of dense N x N matrices.
    pub fn dense(dof: usize) -> Shape {
        let n = dof as f64;
        Shape { dof, nonzeros: n * n, bandwidth: n, sparse: false }
    }

    /// Nonzeros of a sparse factor's triangle (the banded bound, at most N^2 / 2 + N).
    pub fn factor_nonzeros(&self) -> f64 {
        let n = self.dof as f64;
        (n * (self.bandwidth.min(n) + 1.0)).min(0.5 * n * (n + 1.0))
    }

    /// Operations of one sparse Cholesky factorization (the banded bound).
    pub fn factor_work(&self) -> f64 {
        let n = self.dof as f64;
        let b = self.bandwidth.min(n);
        n * b * b + n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn banded_bounds_of_a_tridiagonal_and_a_dense_matrix() {
        // A tridiagonal matrix (half-bandwidth 1): its Cholesky factor has
        // 2N - 1 nonzeros in its triangle, at most N (1 + 1).
        let t = Shape { dof: 100, nonzeros: 298.0, bandwidth: 1.0, sparse: true };
        assert_eq!(t.factor_nonzeros(), 200.0);
        assert_eq!(t.factor_work(), 200.0);
        // Dense: the triangle, N (N + 1) / 2.
        let d = Shape::dense(10);
        assert_eq!(d.factor_nonzeros(), 55.0);
        assert_eq!(d.nonzeros, 100.0);
    }
}
