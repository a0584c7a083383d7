//! Independent groups of coordinates from a coupling pattern: the
//! connected components of the graph whose edges are the entries above a
//! relative tolerance (union-find).

use faer::Mat;

/// Relative size below which a modal coupling entry counts as zero.
pub const COUPLING_TOLERANCE: f64 = 1e-12;

fn root(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// Largest |entry| of a matrix.
pub(crate) fn max_abs(m: &Mat<f64>) -> f64 {
    let mut s = 0.0f64;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            s = s.max(m[(i, j)].abs());
        }
    }
    s
}

/// Connected components of the graph on 0..n whose edges are the pairs
/// `coupled(i, j)`, each ascending, ordered by lowest member (union-find).
pub(crate) fn partition(n: usize, coupled: impl Fn(usize, usize) -> bool) -> Vec<Vec<usize>> {
    let mut parent: Vec<usize> = (0..n).collect();
    for j in 0..n {
        for i in 0..n {
            if i != j && coupled(i, j) {
                let (ri, rj) = (root(&mut parent, i), root(&mut parent, j));
                if ri != rj {
                    parent[ri.max(rj)] = ri.min(rj);
                }
            }
        }
    }
    let mut members: Vec<Vec<usize>> = Vec::new();
    let mut slot = vec![usize::MAX; n];
    for i in 0..n {
        let r = root(&mut parent, i);
        if slot[r] == usize::MAX {
            slot[r] = members.len();
            members.push(Vec::new());
        }
        members[slot[r]].push(i);
    }
    members
}
