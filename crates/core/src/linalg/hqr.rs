//! Eigenvalues only of a small real matrix: Householder reduction to upper
//! Hessenberg form (nalgebra) and the Francis double-shift QR iteration on
//! it without accumulating the orthogonal factor (EISPACK's `hqr`, Martin,
//! Peters and Wilkinson 1970, as in Numerical Recipes section 11.6:
//! exceptional shifts after 10 and 20 iterations on one eigenvalue).
//!
//! This is what the flutter search needs per Mach number: the spectrum, no
//! vectors. nalgebra's bounded Schur decomposition accumulates the Schur
//! vectors (about a third of its work), and its vector-free path has no
//! iteration bound; this routine has both properties the search needs: no
//! vectors and a bound ([`MAX_ITERATIONS`] per eigenvalue, then `None`, and
//! the caller falls back to faer).

/// Iterations allowed on one eigenvalue before giving up.
pub const MAX_ITERATIONS: usize = 60;

/// Eigenvalues (re, im) of the real square matrix `a` given by `get(i, j)`
/// (0-based, n x n); complex pairs come as (re, +im), (re, -im). `None` when
/// the iteration does not converge within [`MAX_ITERATIONS`] per eigenvalue.
pub fn eigenvalues(n: usize, get: impl Fn(usize, usize) -> f64) -> Option<Vec<(f64, f64)>> {
    if n == 0 {
        return Some(Vec::new());
    }
    let m = nalgebra::DMatrix::from_fn(n, n, get);
    let h = nalgebra::linalg::Hessenberg::new(m).unpack_h();
    // 1-based copy, as the algorithm is written.
    let mut a = vec![vec![0.0f64; n + 1]; n + 1];
    for i in 0..n {
        for j in i.saturating_sub(1)..n {
            a[i + 1][j + 1] = h[(i, j)];
        }
    }
    let mut wr = vec![0.0f64; n + 1];
    let mut wi = vec![0.0f64; n + 1];
    hqr(&mut a, n, &mut wr, &mut wi)?;
    Some((1..=n).map(|i| (wr[i], wi[i])).collect())
}

fn sign(a: f64, b: f64) -> f64 {
    if b >= 0.0 {
        a.abs()
    } else {
        -a.abs()
    }
}

/// Eigenvalues of the upper Hessenberg `a[1..=n][1..=n]` (destroyed) into
/// `wr`, `wi` (1-based).
#[allow(clippy::many_single_char_names, clippy::needless_range_loop)]
fn hqr(a: &mut [Vec<f64>], n: usize, wr: &mut [f64], wi: &mut [f64]) -> Option<()> {
    let mut anorm = 0.0;
    for i in 1..=n {
        for j in (i.max(2) - 1)..=n {
            anorm += a[i][j].abs();
        }
    }
    let mut nn = n as isize;
    let mut t = 0.0;
    // The Householder vector (p, q, r) carries over between the steps of one sweep.
    let (mut p, mut q, mut r): (f64, f64, f64);
    while nn >= 1 {
        let mut its = 0usize;
        loop {
            let nu = nn as usize;
            // Look for a single small subdiagonal element.
            let mut l = nu;
            while l >= 2 {
                let mut s = a[l - 1][l - 1].abs() + a[l][l].abs();
                if s == 0.0 {
                    s = anorm;
                }
                if a[l][l - 1].abs() + s == s {
                    a[l][l - 1] = 0.0;
                    break;
                }
                l -= 1;
            }
            let mut x = a[nu][nu];
            if l == nu {
                // One root found.
                wr[nu] = x + t;
                wi[nu] = 0.0;
                nn -= 1;
            } else {
                let mut y = a[nu - 1][nu - 1];
                let mut w = a[nu][nu - 1] * a[nu - 1][nu];
                if l == nu - 1 {
                    // Two roots found.
                    p = 0.5 * (y - x);
                    q = p * p + w;
                    let mut z = q.abs().sqrt();
                    x += t;
                    if q >= 0.0 {
                        z = p + sign(z, p);
                        wr[nu - 1] = x + z;
                        wr[nu] = x + z;
                        if z != 0.0 {
                            wr[nu] = x - w / z;
                        }
                        wi[nu - 1] = 0.0;
                        wi[nu] = 0.0;
                    } else {
                        wr[nu - 1] = x + p;
                        wr[nu] = x + p;
                        wi[nu - 1] = z;
                        wi[nu] = -z;
                    }
                    nn -= 2;
                } else {
                    // No roots yet: a double-shift QR step.
                    if its == MAX_ITERATIONS {
                        return None;
                    }
                    if its == 10 || its == 20 {
                        // Exceptional shift.
                        t += x;
                        for i in 1..=nu {
                            a[i][i] -= x;
                        }
                        let s = a[nu][nu - 1].abs() + a[nu - 1][nu - 2].abs();
                        x = 0.75 * s;
                        y = x;
                        w = -0.4375 * s * s;
                    }
                    its += 1;
                    // Form the shift and look for two consecutive small subdiagonal elements.
                    let mut m = nu - 2;
                    loop {
                        let z = a[m][m];
                        r = x - z;
                        let s0 = y - z;
                        p = (r * s0 - w) / a[m + 1][m] + a[m][m + 1];
                        q = a[m + 1][m + 1] - z - r - s0;
                        r = a[m + 2][m + 1];
                        let s = p.abs() + q.abs() + r.abs();
                        p /= s;
                        q /= s;
                        r /= s;
                        if m == l {
                            break;
                        }
                        let u = a[m][m - 1].abs() * (q.abs() + r.abs());
                        let v = p.abs() * (a[m - 1][m - 1].abs() + z.abs() + a[m + 1][m + 1].abs());
                        if u + v == v {
                            break;
                        }
                        m -= 1;
                    }
                    for i in (m + 2)..=nu {
                        a[i][i - 2] = 0.0;
                        if i != m + 2 {
                            a[i][i - 3] = 0.0;
                        }
                    }
                    // The double QR step on rows l..nn and columns m..nn.
                    let mut k = m;
                    while k < nu {
                        if k != m {
                            p = a[k][k - 1];
                            q = a[k + 1][k - 1];
                            r = 0.0;
                            if k != nu - 1 {
                                r = a[k + 2][k - 1];
                            }
                            x = p.abs() + q.abs() + r.abs();
                            if x != 0.0 {
                                p /= x;
                                q /= x;
                                r /= x;
                            }
                        }
                        let s = sign((p * p + q * q + r * r).sqrt(), p);
                        if s != 0.0 {
                            if k == m {
                                if l != m {
                                    a[k][k - 1] = -a[k][k - 1];
                                }
                            } else {
                                a[k][k - 1] = -s * x;
                            }
                            p += s;
                            x = p / s;
                            y = q / s;
                            let z = r / s;
                            q /= p;
                            r /= p;
                            // Rows k, k+1 (and k+2) as slices: the same arithmetic, in
                            // the same order, without a bounds check per entry.
                            let (upper, lower) = a.split_at_mut(k + 1);
                            let row0 = &mut upper[k][k..=nu];
                            let (next, rest) = lower.split_at_mut(1);
                            let row1 = &mut next[0][k..=nu];
                            if k != nu - 1 {
                                let row2 = &mut rest[0][k..=nu];
                                for ((a0, a1), a2) in row0.iter_mut().zip(row1.iter_mut()).zip(row2.iter_mut()) {
                                    p = *a0 + q * *a1;
                                    p += r * *a2;
                                    *a2 -= p * z;
                                    *a1 -= p * y;
                                    *a0 -= p * x;
                                }
                            } else {
                                for (a0, a1) in row0.iter_mut().zip(row1.iter_mut()) {
                                    p = *a0 + q * *a1;
                                    *a1 -= p * y;
                                    *a0 -= p * x;
                                }
                            }
                            let mmin = nu.min(k + 3);
                            for row in &mut a[l..=mmin] {
                                if k != nu - 1 {
                                    let c = &mut row[k..k + 3];
                                    p = x * c[0] + y * c[1];
                                    p += z * c[2];
                                    c[2] -= p * r;
                                    c[1] -= p * q;
                                    c[0] -= p;
                                } else {
                                    let c = &mut row[k..k + 2];
                                    p = x * c[0] + y * c[1];
                                    c[1] -= p * q;
                                    c[0] -= p;
                                }
                            }
                        }
                        k += 1;
                    }
                }
            }
            if nn < 1 || l as isize >= nn - 1 {
                break;
            }
        }
    }
    Some(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sorted(mut v: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
        v.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        v
    }

    #[test]
    fn known_spectra() {
        // Diagonal, a rotation block and a companion matrix of (x-1)(x-2)(x-3)(x^2+1).
        assert_eq!(
            sorted(eigenvalues(3, |i, j| if i == j { [3.0, -1.0, 2.0][i] } else { 0.0 }).unwrap()),
            vec![(-1.0, 0.0), (2.0, 0.0), (3.0, 0.0)]
        );
        let rot = eigenvalues(2, |i, j| [[0.5, -2.0], [2.0, 0.5]][i][j]).unwrap();
        assert_eq!(sorted(rot), vec![(0.5, -2.0), (0.5, 2.0)]);
        // x^5 - 6x^4 + 12x^3 - 12x^2 + 11x - 6 = (x-1)(x-2)(x-3)(x^2+1).
        let c = [6.0, -12.0, 12.0, -11.0, 6.0];
        let e = sorted(
            eigenvalues(5, |i, j| {
                if i == 0 {
                    c[j]
                } else if i == j + 1 {
                    1.0
                } else {
                    0.0
                }
            })
            .unwrap(),
        );
        let want = [(0.0, -1.0), (0.0, 1.0), (1.0, 0.0), (2.0, 0.0), (3.0, 0.0)];
        for (a, b) in e.iter().zip(want) {
            assert!((a.0 - b.0).abs() < 1e-10 && (a.1 - b.1).abs() < 1e-10, "{e:?}");
        }
    }

    #[test]
    fn random_matrices_agree_with_nalgebra() {
        // A linear congruential generator: reproducible, no dependency.
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for n in [3, 4, 7, 16, 33, 64] {
            let m = nalgebra::DMatrix::from_fn(n, n, |_, _| rnd());
            let ours = sorted(eigenvalues(n, |i, j| m[(i, j)]).unwrap());
            let theirs = sorted(m.complex_eigenvalues().iter().map(|z| (z.re, z.im)).collect());
            let scale = m.norm();
            for (a, b) in ours.iter().zip(&theirs) {
                assert!((a.0 - b.0).hypot(a.1 - b.1) < 1e-10 * scale, "n {n}: {a:?} vs {b:?}");
            }
        }
    }
}
