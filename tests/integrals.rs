//! Every closed-form modal integral (MODEL.md sections 2-4) against tensor
//! Gauss-Legendre quadrature of the same integrand, over the whole plate and
//! over an off-centre rectangle, for several mode pairs.

use aeroplate::discretization::sine::integrals::{
    bending, convection, convection_along, convection_y, curvature_sum, geometric, gram, load,
};
use aeroplate::discretization::sine::kirchhoff::{patch_coupling, patch_mass, patch_stiffness};
use aeroplate::model::patch::Patch;
use aeroplate::{Rect, SineBasis};
use aeroplate_suite::integrate2;
use std::f64::consts::PI;

const A: f64 = 0.6;
const B: f64 = 0.4;

fn basis() -> SineBasis {
    SineBasis { a: A, b: B, mx: 5, my: 4 }
}

fn rects() -> [Rect; 3] {
    [Rect::plate(A, B), Rect { x: [0.07, 0.31], y: [0.23, 0.39] }, Rect { x: [0.2, 0.4], y: [0.1, 0.3] }]
}

/// W, W_x, W_y, W_xx, W_yy, W_xy of mode (i, j) at (x, y).
fn w(i: usize, j: usize, x: f64, y: f64) -> [f64; 6] {
    let (al, be) = (i as f64 * PI / A, j as f64 * PI / B);
    let (sx, cx, sy, cy) = ((al * x).sin(), (al * x).cos(), (be * y).sin(), (be * y).cos());
    [sx * sy, al * cx * sy, be * sx * cy, -al * al * sx * sy, -be * be * sx * sy, al * be * cx * cy]
}

fn close(closed: f64, quad: f64, scale: f64, what: &str) {
    assert!((closed - quad).abs() <= 1e-10 * scale, "{what}: closed form {closed:e} vs quadrature {quad:e}");
}

/// Mode pairs covering equal, adjacent, odd/even-apart and far indices.
fn pairs(b: &SineBasis) -> Vec<(usize, usize)> {
    let n = b.len();
    vec![(0, 0), (0, 1), (1, 0), (0, 5), (3, 7), (6, 13), (19, 2), (n - 1, n - 1), (11, 11), (4, 16)]
}

#[test]
fn gram_and_damping_matrix() {
    let b = basis();
    for r in rects() {
        let g = gram(&b, &r);
        for (p, q) in pairs(&b) {
            let ((i, j), (k, l)) = (b.label(p), b.label(q));
            let quad = integrate2(r.x, r.y, |x, y| w(i, j, x, y)[0] * w(k, l, x, y)[0]);
            close(g[(p, q)], quad, A * B, &format!("gram {p},{q} over {r:?}"));
        }
    }
}

#[test]
fn bending_stiffness() {
    let b = basis();
    let (d11, d12, d22, d66) = (3.1, 0.7, 2.3, 1.1);
    for r in rects() {
        let k = bending(&b, &r, d11, d12, d22, d66);
        for (p, q) in pairs(&b) {
            let ((i, j), (kk, l)) = (b.label(p), b.label(q));
            let quad = integrate2(r.x, r.y, |x, y| {
                let (u, v) = (w(i, j, x, y), w(kk, l, x, y));
                d11 * u[3] * v[3] + d12 * (u[3] * v[4] + u[4] * v[3]) + d22 * u[4] * v[4] + 4.0 * d66 * u[5] * v[5]
            });
            let scale = d11 * (5.0 * PI / B).powi(4) * A * B;
            close(k[(p, q)], quad, scale, &format!("bending {p},{q} over {r:?}"));
        }
    }
}

#[test]
fn aerodynamic_stiffness() {
    let b = basis();
    for r in rects() {
        let ax = convection(&b, &r);
        for (p, q) in pairs(&b) {
            let ((i, j), (k, l)) = (b.label(p), b.label(q));
            let quad = integrate2(r.x, r.y, |x, y| w(i, j, x, y)[0] * w(k, l, x, y)[1]);
            close(ax[(p, q)], quad, 5.0 * PI / A * A * B, &format!("Ax {p},{q} over {r:?}"));
        }
    }
}

#[test]
fn yawed_flow_stiffness() {
    // Ay_pq = int W_p dW_q/dy dA (MODEL.md section 12), and cos L Ax + sin L Ay.
    let b = basis();
    let (c, s) = (0.6f64, 0.8f64);
    for r in rects() {
        let (ay, along) = (convection_y(&b, &r), convection_along(&b, &r, (c, s)));
        for (p, q) in pairs(&b) {
            let ((i, j), (k, l)) = (b.label(p), b.label(q));
            let quad = integrate2(r.x, r.y, |x, y| w(i, j, x, y)[0] * w(k, l, x, y)[2]);
            close(ay[(p, q)], quad, 4.0 * PI / B * A * B, &format!("Ay {p},{q} over {r:?}"));
            let quad = integrate2(r.x, r.y, |x, y| w(i, j, x, y)[0] * (c * w(k, l, x, y)[1] + s * w(k, l, x, y)[2]));
            close(along[(p, q)], quad, 5.0 * PI / A * A * B, &format!("yawed Ax {p},{q} over {r:?}"));
        }
    }
}

#[test]
fn geometric_stiffness() {
    // Kg = int [Nx W_x W_x + Ny W_y W_y + Nxy (W_x W_y + W_y W_x)] dA (MODEL.md section 11).
    let b = basis();
    let (nx, ny, nxy) = (-3.1, 1.7, 0.9);
    for r in rects() {
        let kg = geometric(&b, &r, nx, ny, nxy);
        for (p, q) in pairs(&b) {
            let ((i, j), (k, l)) = (b.label(p), b.label(q));
            let quad = integrate2(r.x, r.y, |x, y| {
                let (u, v) = (w(i, j, x, y), w(k, l, x, y));
                nx * u[1] * v[1] + ny * u[2] * v[2] + nxy * (u[1] * v[2] + u[2] * v[1])
            });
            close(kg[(p, q)], quad, 3.1 * (5.0 * PI / B).powi(2) * A * B, &format!("Kg {p},{q} over {r:?}"));
        }
    }
}

#[test]
fn curvature_and_load_vectors() {
    let b = basis();
    for r in rects() {
        let c = curvature_sum(&b, &r);
        let f = load(&b, &r);
        for p in 0..b.len() {
            let (i, j) = b.label(p);
            let qc = integrate2(r.x, r.y, |x, y| {
                let u = w(i, j, x, y);
                u[3] + u[4]
            });
            let qf = integrate2(r.x, r.y, |x, y| w(i, j, x, y)[0]);
            close(c[p], qc, (5.0 * PI / B).powi(2) * A * B, &format!("curvature {p} over {r:?}"));
            close(f[p], qf, A * B, &format!("load {p} over {r:?}"));
        }
    }
}

#[test]
fn patch_matrices_are_the_second_variations() {
    // Patch mass, stiffness and K2 as MODEL.md section 3 writes them, by quadrature.
    let b = basis();
    let h = 0.006;
    let patch = Patch {
        rect: Rect { x: [0.13, 0.37], y: [0.05, 0.21] },
        thickness: 0.001,
        c11: 139e9,
        c12: 77.8e9,
        c66: 30.6e9,
        density: 7500.0,
        e31: 6.98,
        face: aeroplate::model::patch::Face::Top,
    };
    let z2 = ((h / 2.0 + 0.001f64).powi(2) - (h / 2.0f64).powi(2)) / 2.0;
    let z3 = ((h / 2.0 + 0.001f64).powi(3) - (h / 2.0f64).powi(3)) / 3.0;
    assert!((patch.z2(h) - z2).abs() < 1e-18 && (patch.z3(h) - z3).abs() < 1e-20);
    let (m, k, k2) = (patch_mass(&patch, &b), patch_stiffness(&patch, &b, h), patch_coupling(&patch, &b, h));
    let r = patch.rect;
    for (p, q) in pairs(&b) {
        let ((i, j), (kk, l)) = (b.label(p), b.label(q));
        let qm = 7500.0 * 0.001 * integrate2(r.x, r.y, |x, y| w(i, j, x, y)[0] * w(kk, l, x, y)[0]);
        let qk = z3
            * integrate2(r.x, r.y, |x, y| {
                let (u, v) = (w(i, j, x, y), w(kk, l, x, y));
                139e9 * (u[3] * v[3] + u[4] * v[4]) + 77.8e9 * (u[3] * v[4] + u[4] * v[3]) + 4.0 * 30.6e9 * u[5] * v[5]
            });
        close(m[(p, q)], qm, 7.5 * A * B, "patch mass");
        close(k[(p, q)], qk, z3 * 139e9 * (5.0 * PI / B).powi(4) * A * B, "patch stiffness");
    }
    for (p, k2p) in k2.iter().enumerate() {
        let (i, j) = b.label(p);
        let qc = 6.98 / 0.001
            * z2
            * integrate2(r.x, r.y, |x, y| {
                let u = w(i, j, x, y);
                u[3] + u[4]
            });
        close(*k2p, qc, 6.98 / 0.001 * z2 * (5.0 * PI / B).powi(2) * A * B, "K2");
    }
    // The sign convention of MODEL.md section 5: K2 of (1,1) is negative for e31 > 0.
    assert!(k2[0] < 0.0);
}

#[test]
fn whole_plate_orthogonality_is_exact() {
    // Over the whole plate the Gram matrix is (ab/4) I and Ax couples only
    // i + k odd: exact zeros, not rounding, so block structure stays visible.
    let b = basis();
    let g = gram(&b, &Rect::plate(A, B));
    let ax = convection(&b, &Rect::plate(A, B));
    for p in 0..b.len() {
        for q in 0..b.len() {
            let ((i, j), (k, l)) = (b.label(p), b.label(q));
            if p != q {
                assert_eq!(g[(p, q)], 0.0);
            } else {
                assert!((g[(p, q)] - A * B / 4.0).abs() < 1e-15);
            }
            if j != l || (i + k) % 2 == 0 {
                assert_eq!(ax[(p, q)], 0.0, "Ax ({i},{j}) ({k},{l})");
            } else {
                // Closed form: (b/2) * 2 i k / (a (k^2 - i^2)) * ... checked by quadrature above; sign antisymmetry here.
                assert!((ax[(p, q)] + ax[(q, p)]).abs() < 1e-14);
            }
        }
    }
}
