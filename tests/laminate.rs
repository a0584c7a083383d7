//! General laminates (MODEL.md section 10): the A, B, D resultants of
//! classical laminate theory against stacks worked out by hand, the Navier
//! closed form of a specially orthotropic SSSS plate on both bases, the
//! bending-twist integrals against quadrature, and the unsymmetric
//! cross-ply panel of Dixon & Mei (1993) with the in-plane displacements.

use aeroplate::discretization::sine::integrals::bending_twist;
use aeroplate::discretization::spline::SplineBasis;
use aeroplate::discretization::{Discretization, Matrices, Refinement};
use aeroplate::model::laminate::Laminate;
use aeroplate::model::ply::{Orthotropic, PlyMaterial};
use aeroplate::model::structure::Structure;
use aeroplate::{Config, Rect, SineBasis};
use aeroplate_suite::integrate2;
use std::f64::consts::PI;
use std::sync::Arc;

/// A graphite-epoxy ply (Dixon & Mei 1993): E1 = 207, E2 = 5.17,
/// G12 = G13 = G23 = 2.59 GPa, nu12 = 0.25, rho = 1600.
fn dixon_mei_ply() -> Orthotropic {
    Orthotropic {
        e1: 207e9,
        e2: 5.17e9,
        g12: 2.59e9,
        nu12: 0.25,
        g13: 2.59e9,
        g23: 2.59e9,
        density: 1600.0,
        alpha1: -0.3e-6,
        alpha2: 28e-6,
    }
}

/// Q11, Q12, Q22, Q66 of `o` by hand.
fn q(o: &Orthotropic) -> (f64, f64, f64, f64) {
    let nu21 = o.nu12 * o.e2 / o.e1;
    let den = 1.0 - o.nu12 * nu21;
    (o.e1 / den, o.nu12 * o.e2 / den, o.e2 / den, o.g12)
}

fn stack(angles: &[f64], t: f64) -> Laminate {
    let m = PlyMaterial::Orthotropic(dixon_mei_ply());
    let plies: Vec<_> = angles.iter().map(|&a| (m, t, f64::to_radians(a))).collect();
    Laminate::stack(&plies)
}

fn rel(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / scale
}

#[test]
fn isotropic_single_layer_by_hand() {
    let m = aeroplate::model::material::Isotropic { youngs_modulus: 70e9, density: 2700.0, poisson_ratio: 0.3 };
    let h = 0.004;
    let lam = Laminate::stack(&[(PlyMaterial::Isotropic(m, 23e-6), h, f64::to_radians(33.0))]);
    let d = 70e9 * h.powi(3) / (12.0 * 0.91);
    let a = 70e9 * h / 0.91;
    assert!(rel(lam.d[(0, 0)], d, d) < 1e-13 && rel(lam.d[(0, 1)], 0.3 * d, d) < 1e-13);
    assert!(rel(lam.d[(2, 2)], 0.35 * d, d) < 1e-13 && lam.d[(0, 2)].abs() < 1e-13 * d);
    assert!(rel(lam.a[(0, 0)], a, a) < 1e-13 && lam.b.abs().max() < 1e-13 * a * h);
    assert!(rel(lam.i0, 2700.0 * h, 2700.0 * h) < 1e-14 && lam.i1.abs() < 1e-15);
    assert!(rel(lam.i2, 2700.0 * h.powi(3) / 12.0, 2700.0 * h.powi(3) / 12.0) < 1e-13);
    // Transverse shear sum G t with G = E / (2 (1 + nu)) on both faces.
    let g = 70e9 / 2.6 * h;
    assert!(rel(lam.shear[(0, 0)], g, g) < 1e-13 && rel(lam.shear[(1, 1)], g, g) < 1e-13);
    // Free thermal expansion: N_T = E alpha dT h / (1 - nu) in x and y, none in shear.
    let nt = lam.thermal_resultants(10.0);
    let expect = 70e9 * 23e-6 * 10.0 * h / 0.7;
    assert!(rel(nt[0], expect, expect) < 1e-12 && rel(nt[1], expect, expect) < 1e-12 && nt[2].abs() < 1e-9 * expect);
}

#[test]
fn cross_ply_symmetric_by_hand() {
    // [0/90]s, plies of t: z = [-2t,-t] 0, [-t,0] 90, [0,t] 90, [t,2t] 0.
    let t = 0.5e-3;
    let lam = stack(&[0.0, 90.0, 90.0, 0.0], t);
    let (q11, q12, q22, q66) = q(&dixon_mei_ply());
    let a11 = 2.0 * t * (q11 + q22);
    let d11 = (14.0 * q11 + 2.0 * q22) * t.powi(3) / 3.0;
    let d22 = (14.0 * q22 + 2.0 * q11) * t.powi(3) / 3.0;
    let (d12, d66) = (16.0 * q12 * t.powi(3) / 3.0, 16.0 * q66 * t.powi(3) / 3.0);
    assert!(rel(lam.a[(0, 0)], a11, a11) < 1e-12 && rel(lam.a[(1, 1)], a11, a11) < 1e-12);
    assert!(rel(lam.a[(0, 1)], 4.0 * t * q12, a11) < 1e-12);
    assert!(rel(lam.d[(0, 0)], d11, d11) < 1e-12 && rel(lam.d[(1, 1)], d22, d11) < 1e-12);
    assert!(rel(lam.d[(0, 1)], d12, d11) < 1e-12 && rel(lam.d[(2, 2)], d66, d11) < 1e-12);
    assert!(lam.d[(0, 2)].abs() < 1e-12 * d11 && lam.d[(1, 2)].abs() < 1e-12 * d11);
    assert!(lam.b.abs().max() < 1e-12 * a11 * t && !lam.is_coupled());
    // A55 = sum (G13 c^2 + G23 s^2) t, A44 = sum (G13 s^2 + G23 c^2) t.
    assert!(rel(lam.shear[(0, 0)], 4.0 * t * 2.59e9, 2.59e9 * t) < 1e-12 && lam.shear[(0, 1)].abs() < 1e-3);
    // N_Tx = 2 t dT [(Q11 a1 + Q12 a2) + (Q12 a1 + Q22 a2)] (the 90 ply swaps 1 and 2).
    let (a1, a2) = (-0.3e-6, 28e-6);
    let nx = 2.0 * t * 1.0 * ((q11 * a1 + q12 * a2) + (q12 * a1 + q22 * a2));
    let nt = lam.thermal_resultants(1.0);
    assert!(rel(nt[0], nx, nx.abs()) < 1e-12 && rel(nt[1], nx, nx.abs()) < 1e-12 && nt[2].abs() < 1e-9 * nx.abs());
    let mt = lam.thermal_moments(1.0);
    assert!(mt.iter().all(|m| m.abs() < 1e-9 * nx.abs() * t), "a symmetric stack has no thermal moment: {mt:?}");
}

#[test]
fn angle_ply_by_hand() {
    // Qbar16(45) = Qbar26(45) = (Q11 - Q22) / 4, Qbar11(45) = (Q11 + 2 Q12 + 4 Q66 + Q22) / 4.
    let t = 0.5e-3;
    let (q11, q12, q22, q66) = q(&dixon_mei_ply());
    let q16 = (q11 - q22) / 4.0;
    // Antisymmetric [45/-45]: B16 = B26 = -Qbar16(45) t^2, D16 = D26 = 0, A16 = 0.
    let anti = stack(&[45.0, -45.0], t);
    let a11 = 2.0 * t * (q11 + 2.0 * q12 + 4.0 * q66 + q22) / 4.0;
    assert!(rel(anti.a[(0, 0)], a11, a11) < 1e-12 && anti.a[(0, 2)].abs() < 1e-12 * a11);
    assert!(rel(anti.b[(0, 2)], -q16 * t * t, q16 * t * t) < 1e-12);
    assert!(rel(anti.b[(1, 2)], -q16 * t * t, q16 * t * t) < 1e-12);
    assert!(anti.b[(0, 0)].abs() < 1e-12 * q16 * t * t && anti.is_coupled());
    assert!(anti.d[(0, 2)].abs() < 1e-12 * anti.d[(0, 0)]);
    // Symmetric [45/-45]s: D16 = D26 = 4 Qbar16(45) t^3 = (Q11 - Q22) t^3, B = 0.
    let sym = stack(&[45.0, -45.0, -45.0, 45.0], t);
    let d16 = (q11 - q22) * t.powi(3);
    assert!(rel(sym.d[(0, 2)], d16, d16) < 1e-12 && rel(sym.d[(1, 2)], d16, d16) < 1e-12);
    assert!(!sym.is_coupled() && sym.bending_twist_measure() > 0.1);
}

#[test]
fn isotropic_shorthand_keeps_its_mindlin_shear_bit_for_bit() {
    // G13 = G23 = Q66 for isotropic layers: the new shear resultant is A66 exactly.
    let m = Config::default().validate().unwrap();
    let lam = m.laminate();
    assert_eq!(lam.shear[(0, 0)].to_bits(), lam.a[(2, 2)].to_bits());
    assert_eq!(lam.shear[(1, 1)].to_bits(), lam.a[(2, 2)].to_bits());
    assert_eq!(lam.shear[(0, 1)], 0.0);
}

/// W_xx, W_yy, W_xy of sine mode (i, j) on an a x b plate.
fn curv(i: usize, j: usize, a: f64, b: f64, x: f64, y: f64) -> [f64; 3] {
    let (al, be) = (i as f64 * PI / a, j as f64 * PI / b);
    let (sx, cx, sy, cy) = ((al * x).sin(), (al * x).cos(), (be * y).sin(), (be * y).cos());
    [-al * al * sx * sy, -be * be * sx * sy, al * be * cx * cy]
}

#[test]
fn bending_twist_integrals_against_quadrature() {
    let (a, b) = (0.6, 0.4);
    let basis = SineBasis { a, b, mx: 5, my: 4 };
    let (d16, d26) = (0.37, -0.81);
    for r in [Rect::plate(a, b), Rect { x: [0.07, 0.31], y: [0.23, 0.39] }] {
        let k = bending_twist(&basis, &r, d16, d26);
        let n = basis.len();
        for (p, q) in [(0, 0), (0, 1), (1, 0), (0, 5), (3, 7), (6, 13), (19, 2), (n - 1, n - 1), (4, 16)] {
            let ((i, j), (kk, l)) = (basis.label(p), basis.label(q));
            let quad = integrate2(r.x, r.y, |x, y| {
                let (u, v) = (curv(i, j, a, b, x, y), curv(kk, l, a, b, x, y));
                2.0 * d16 * (u[0] * v[2] + u[2] * v[0]) + 2.0 * d26 * (u[1] * v[2] + u[2] * v[1])
            });
            let scale = (PI / 0.4).powi(4) * 25.0 * a * b;
            assert!((k[(p, q)] - quad).abs() < 1e-10 * scale, "{p},{q} over {r:?}: {} vs {quad}", k[(p, q)]);
        }
    }
}

/// A case file of an orthotropic stack on an a x b plate, no patch.
fn stack_case(angles: &[f64], h: f64, a: f64, b: f64, extra: &str) -> Config {
    let t = h / angles.len() as f64;
    let mut text = format!(
        "[plate]\nlength = {a}\nwidth = {b}\n{extra}\n[materials.gr]\nkind = \"orthotropic\"\ne1 = 207e9\ne2 = 5.17e9\n\
         g12 = 2.59e9\nnu12 = 0.25\ng13 = 2.59e9\ng23 = 2.59e9\ndensity = 1600.0\n"
    );
    for ang in angles {
        text.push_str(&format!("[[layer]]\nthickness = {t}\nangle = {ang}\nmaterial = \"gr\"\n"));
    }
    Config::from_toml_str(&text).unwrap()
}

#[test]
fn specially_orthotropic_navier_frequencies() {
    // SSSS, D16 = D26 = 0: omega_mn^2 = pi^4 / I0 [D11 (m/a)^4 + 2 (D12 + 2 D66) (m/a)^2 (n/b)^2 + D22 (n/b)^4].
    let (a, b, h) = (0.5, 0.3, 2e-3);
    let sine = stack_case(&[0.0, 90.0, 90.0, 0.0], h, a, b, "[modes]\nx = 6\ny = 6\n").validate().unwrap();
    let lam = sine.laminate().clone();
    let d = lam.d;
    let navier = |m: f64, n: f64| {
        let (x, y) = (m / a, n / b);
        (PI.powi(4) / lam.i0
            * (d[(0, 0)] * x.powi(4) + 2.0 * (d[(0, 1)] + 2.0 * d[(2, 2)]) * x * x * y * y + d[(1, 1)] * y.powi(4)))
        .sqrt()
    };
    let modes = sine.system().unwrap().natural_modes();
    for m in &modes[..10] {
        let w = navier(m.p as f64, m.q as f64);
        assert!((m.omega / w - 1.0).abs() < 1e-8, "sine ({},{}): {} vs {w}", m.p, m.q, m.omega);
    }
    // The spline basis (degree 3, 12 spans): the lowest six modes within 1e-5.
    let spline = stack_case(&[0.0, 90.0, 90.0, 0.0], h, a, b, "[discretization]\nkind = \"spline\"\nspans = 12\n")
        .validate()
        .unwrap();
    let modes = spline.system().unwrap().natural_modes();
    for m in &modes[..6] {
        let w = navier(m.p as f64, m.q as f64);
        assert!((m.omega / w - 1.0).abs() < 1e-5, "spline ({},{}): {} vs {w}", m.p, m.q, m.omega);
    }
}

#[test]
fn bending_twist_sine_converges_to_the_spline() {
    // [45/-45]s (D16, D26 != 0): the sine basis couples its modes and
    // converges slowly, from above (Rayleigh-Ritz); the spline basis
    // satisfies the natural moment condition M_n = 0 of the S edges
    // (which no single sine term does with D16 != 0) and converges fast.
    // The second method: the sine fundamental approaches the spline's,
    // its error falling with the basis.
    let (a, b, h) = (0.5, 0.5, 2e-3);
    let ang = [45.0, -45.0, -45.0, 45.0];
    let sine = |n: usize| stack_case(&ang, h, a, b, &format!("[modes]\nx = {n}\ny = {n}\n")).validate().unwrap();
    let spline = |spans: usize| {
        stack_case(&ang, h, a, b, &format!("[discretization]\nkind = \"spline\"\nspans = {spans}\n"))
            .validate()
            .unwrap()
    };
    assert!(sine(4).notes().iter().any(|n| n.contains("bending-twist")), "{:?}", sine(4).notes());
    assert!(spline(8).notes().is_empty());
    let w = |m: aeroplate::Model| m.system().unwrap().natural_modes()[0].omega;
    let (p12, p16) = (w(spline(12)), w(spline(16)));
    let s: Vec<f64> = [6, 10, 14].iter().map(|&n| w(sine(n))).collect();
    println!("[45/-45]s fundamental: sine 6, 10, 14: {s:?}; spline 12, 16 spans: {p12:.4}, {p16:.4} rad/s");
    // Measured: 12 and 16 spans differ by 5.5e-4 (the twisting moment's
    // corner singularity of an SS plate with D16 != 0 slows the spline too).
    assert!((p12 / p16 - 1.0).abs() < 1e-3, "the spline is converged to 0.1 %");
    let e: Vec<f64> = s.iter().map(|v| v / p16 - 1.0).collect();
    assert!(e[0] > e[1] && e[1] > e[2] && e[2] > 0.0, "sine errors {e:?}");
    // Measured: 3.9 %, 2.7 %, 2.0 % at 6, 10, 14 half-waves.
    assert!(e[2] < 0.025, "sine 14 x 14 within 2.5 % of the spline: {e:?}");
}

/// The spline basis of a model with the laminate's B dropped: a plain
/// bending plate with the same A and D (no u, v fields).
#[derive(Debug, PartialEq)]
struct DropB(SplineBasis, Structure);

impl DropB {
    fn of(model: &aeroplate::Model) -> Arc<dyn Discretization> {
        let mut s = model.structure().clone();
        s.laminate.b *= 0.0;
        let spec = model.config().discretization.spec();
        Arc::new(DropB(SplineBasis::new(&s, aeroplate::discretization::spline::Edges::SSSS, spec).unwrap(), s))
    }
}

impl Discretization for DropB {
    fn name(&self) -> &'static str {
        "spline"
    }
    fn size(&self) -> (usize, usize) {
        self.0.size()
    }
    fn dof(&self, _: &Structure) -> usize {
        self.0.dof(&self.1)
    }
    fn w_values(&self, x: f64, y: f64) -> Vec<f64> {
        self.0.w_values(x, y)
    }
    fn assemble(&self, _: &Structure) -> aeroplate::Result<Matrices> {
        self.0.assemble(&self.1)
    }
    fn refinement(&self, s: &Structure) -> Refinement {
        self.0.refinement(s)
    }
    fn grown(&self, _: &Structure) -> Option<Arc<dyn Discretization>> {
        None
    }
}

/// lambda_cr = zeta_cr a^3 / D110, D110 = E1 h^3 / (12 (1 - nu12 nu21)),
/// without aerodynamic damping, of a model.
fn dixon_mei_lambda(model: &aeroplate::Model) -> f64 {
    let h: f64 = 3.05e-3;
    let d110 = 207e9 * h.powi(3) / (12.0 * (1.0 - 0.25 * 0.25 * 5.17 / 207.0));
    let r = model.system().unwrap().critical_mach().unwrap();
    r.critical_lambda.unwrap() * model.d11() / d110
}

fn dixon_mei(inplane: &str) -> aeroplate::Model {
    let extra = format!(
        "inplane = \"{inplane}\"\n[flow]\nair_density = 12.25\naerodynamic_damping = false\n[analysis]\nmach_max = 40.0\n\
         mach_step = 0.05\n[modes]\nretained = 24\n[discretization]\nkind = \"spline\"\nspans = 14\n"
    );
    stack_case(&[0.0, 90.0, 0.0, 90.0, 0.0, 90.0], 3.05e-3, 0.305, 0.305, &extra).validate().unwrap()
}

#[test]
fn dixon_mei_unsymmetric_cross_ply() {
    // Dixon & Mei (1993): the unsymmetric [0/90]3 graphite-epoxy panel,
    // a = b = 0.305 m, h = 3.05 mm, SSSS: lambda_cr about 165 (normalised
    // by D110). The stack has B11 = -B22 != 0, so the spline basis carries
    // u, v; the sine basis refuses it.
    let immovable = dixon_mei("immovable");
    assert!(immovable.laminate().is_coupled());
    let movable = dixon_mei("movable");
    let (li, lm) = (dixon_mei_lambda(&immovable), dixon_mei_lambda(&movable));
    let dropped = immovable.with_discretization(DropB::of(&immovable), Some(24));
    let l0 = dixon_mei_lambda(&dropped);
    println!("Dixon & Mei [0/90]3: lambda_cr immovable {li:.2}, movable {lm:.2}, B dropped {l0:.2}");
    // The published value with u = v = 0 on the edges.
    assert!((li / 165.0 - 1.0).abs() < 0.03, "immovable {li}");
    // Coupling softens the panel: dropping B overestimates lambda_cr.
    assert!(l0 > li * 1.05 && l0 > lm, "B dropped {l0} vs {li}, {lm}");
}

/// B-spline coefficients of x and x^2 (exact: the blossoms of the
/// polynomials at the knots t_(i+1) .. t_(i+p)).
fn polynomial_coefficients(knots: &[f64], p: usize, n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut lin = Vec::with_capacity(n);
    let mut quad = Vec::with_capacity(n);
    for i in 0..n {
        let t = &knots[i + 1..=i + p];
        lin.push(t.iter().sum::<f64>() / p as f64);
        let mut s = 0.0;
        for a in 0..p {
            for b in a + 1..p {
                s += t[a] * t[b];
            }
        }
        quad.push(s / (p * (p - 1) / 2) as f64);
    }
    (lin, quad)
}

#[test]
fn coupling_sign_by_the_energy_of_stretching_and_bending() {
    // The sign of B: with z up and u = u0 - z w_x (Kirchhoff), the strain
    // is eps0 + z k with the physical curvature k = -w_xx. The fields
    // u0 = e x, w = -c x^2 / 2 (k = c, uniform) on a free plate store
    // U = a b / 2 (A11 e^2 + 2 B11 e c + D11 c^2) exactly: r^T K r = 2 U.
    // Mindlin, u = u0 + z phi_x, with phi_x = c x (k = c) likewise.
    use aeroplate::discretization::spline::Field;
    use aeroplate::discretization::spline::{Edges, SplineSpec};
    for theory in ["kirchhoff", "mindlin"] {
        let text = format!(
            "[plate]\nlength = 0.5\nwidth = 0.4\n[materials.gr]\nkind = \"orthotropic\"\ne1 = 207e9\ne2 = 5.17e9\n\
             g12 = 2.59e9\nnu12 = 0.25\ng13 = 2.59e9\ng23 = 2.59e9\ndensity = 1600.0\n[[layer]]\nthickness = 0.001\n\
             material = \"gr\"\n[[layer]]\nthickness = 0.002\nangle = 90\nmaterial = \"gr\"\n\
             [discretization]\nkind = \"spline\"\n[analysis]\ntheory = \"{theory}\"\n"
        );
        let model = Config::from_toml_str(&text).unwrap().validate().unwrap();
        let s = model.structure().clone();
        let spec = SplineSpec { degree: 3, spans: 4, levels: 0, grading: 0.5 };
        let free: Edges = "FFFF".parse().unwrap();
        let basis = SplineBasis::new(&s, free, spec).unwrap();
        let mats = basis.assemble(&s).unwrap();
        let sp = &basis.space;
        let (bx, p) = (&sp.bx, spec.degree);
        let (lin, quad) = polynomial_coefficients(&bx.knots, p, bx.len());
        let (e, c) = (1e-4, 0.05);
        let mut r = vec![0.0; mats.dof()];
        for f in &sp.fields {
            for i in f.x.clone() {
                for j in f.y.clone() {
                    r[f.index(i, j)] = match f.field {
                        Field::U => e * lin[i],
                        Field::W => -c / 2.0 * quad[i],
                        Field::PhiX => c * lin[i],
                        _ => 0.0,
                    };
                }
            }
        }
        let mut kr = vec![0.0; r.len()];
        mats.k.apply(&r, &mut kr);
        let two_u: f64 = r.iter().zip(&kr).map(|(a, b)| a * b).sum();
        let lam = &s.laminate;
        let expect = 0.5 * 0.4 * (lam.a[(0, 0)] * e * e + 2.0 * lam.b[(0, 0)] * e * c + lam.d[(0, 0)] * c * c);
        let flipped = 0.5 * 0.4 * (lam.a[(0, 0)] * e * e - 2.0 * lam.b[(0, 0)] * e * c + lam.d[(0, 0)] * c * c);
        assert!(lam.b[(0, 0)].abs() * e * c > 0.1 * lam.d[(0, 0)] * c * c, "the test must see B");
        assert!((two_u / expect - 1.0).abs() < 1e-9, "{theory}: {two_u} vs {expect} (flipped sign: {flipped})");
    }
}

#[test]
fn gpl_pattern_a_on_the_spline_against_panels() {
    // benches/compare/pattern_a.toml: GPL pattern A, 10 plies (B11 = 6.68e4 N),
    // SSSS with u = v = 0 on the edges, no damping. panels 0.14.0
    // (plate_clpt_donnell, 16 x 16 Bardell terms, I1 = I2 = 0, bisection to
    // 1e-7; benches/compare/laminate_panels.py and RESULTS.md) gives these
    // six frequencies (rad/s) and lambda_cr.
    let panels = [
        520.34496707696,
        960.0874107502699,
        1503.9434677219813,
        1706.704207909088,
        1972.64441920293,
        2729.0751069344833,
    ];
    let panels_lambda = 590.3077545166016;
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../benches/compare/pattern_a.toml")).unwrap();
    let model = Config::from_toml_str(&text).unwrap().validate().unwrap();
    assert!(model.laminate().is_coupled());
    let sys = model.system().unwrap();
    let modes = sys.natural_modes();
    for (m, w) in modes.iter().zip(panels) {
        assert!((m.omega / w - 1.0).abs() < 2e-6, "({},{}): {} vs panels {w}", m.p, m.q, m.omega);
    }
    let lambda = sys.critical_mach().unwrap().critical_lambda.unwrap();
    assert!((lambda / panels_lambda - 1.0).abs() < 1e-4, "lambda_cr {lambda} vs panels {panels_lambda}");
    // Dropping B stiffens the panel: omega_1 and lambda_cr rise.
    let dropped = model.with_discretization(DropB::of(&model), Some(60));
    let sd = dropped.system().unwrap();
    let w0 = sd.natural_modes()[0].omega;
    let l0 = sd.critical_mach().unwrap().critical_lambda.unwrap();
    println!(
        "pattern A: omega_1 {:.3} (B dropped {w0:.3}, {:+.2} %), lambda_cr {lambda:.3} (B dropped {l0:.3})",
        modes[0].omega,
        100.0 * (modes[0].omega / w0 - 1.0)
    );
    assert!(w0 > modes[0].omega * 1.01 && l0 > lambda, "B dropped: {w0}, {l0}");
}

#[test]
fn mindlin_twist_and_shear_coupling_sine_against_spline() {
    // Mindlin, four plies at 30 degrees with G23 = G13 / 2.59: D16, D26 and the shear
    // coupling A45 (A44 != A55) in the sine basis' closed forms
    // (twist_stiffness) against the spline basis (full D and shear
    // matrices by quadrature of its own): the sine fundamental falls
    // toward the spline's. a/h = 25 (thick enough for shear to matter).
    let (a, b, h) = (0.25, 0.25, 0.01);
    let ang = [30.0; 4];
    let mk = |extra: &str| {
        let text = stack_case(&ang, h, a, b, &format!("{extra}[analysis]\ntheory = \"mindlin\"\n"))
            .to_toml_string()
            .unwrap()
            .replace("g23 = 2590000000.0", "g23 = 1000000000.0");
        let m = Config::from_toml_str(&text).unwrap().validate().unwrap();
        let g = m.laminate().shear;
        assert!(g[(0, 1)].abs() > 0.1 * g[(0, 0)] && (g[(1, 1)] / g[(0, 0)] - 1.0).abs() > 0.1, "{g}");
        m
    };
    let w = |m: aeroplate::Model| m.system().unwrap().natural_modes()[0].omega;
    let sp = w(mk("[discretization]\nkind = \"spline\"\nspans = 14\n"));
    let ns = [6, 10, 16];
    let s: Vec<f64> = ns.iter().map(|&n| w(mk(&format!("[modes]\nx = {n}\ny = {n}\n")))).collect();
    println!("Mindlin [30]4, G23 != G13: sine 6, 10, 16: {s:?}; spline 14 spans {sp:.4}");
    // Both converge from above. Measured: the sine error against the
    // 14-span spline is 8.0, 5.1, 3.3 % at n = 6, 10, 16 (n e = 0.48, 0.51,
    // 0.53: about 1/n); the spline itself moves by -0.43 % and -0.19 % from
    // 8 to 14 to 20 spans (the corners of an SS plate with D16 != 0). A
    // limit of the sine series off the spline's by more than ~0.3 % would
    // make n e grow past the bound below.
    let e: Vec<f64> = s.iter().map(|v| v / sp - 1.0).collect();
    let ne: Vec<f64> = e.iter().zip(ns).map(|(e, n)| e * n as f64).collect();
    println!("n * error: {ne:?}");
    assert!(e[0] > e[1] && e[1] > e[2] && e[2] > 0.0, "sine errors {e:?}");
    assert!(ne[2] < 1.15 * ne[0], "the error falls as 1/n: {ne:?}");
}

#[test]
fn mindlin_twist_integrals_against_quadrature() {
    // twist_stiffness: the second variation of 1/2 int [2 D16 k1 k3 + 2 D26 k2 k3
    // + 2 S45 g_xz g_yz + (S44 - S55) g_yz^2] dA, closed form vs Gauss quadrature.
    use aeroplate::discretization::sine::mindlin::{coordinate, twist_stiffness, Field};
    let (a, b) = (0.6, 0.4);
    let basis = SineBasis { a, b, mx: 4, my: 3 };
    let (d16, d26, s45, s44, s55) = (0.37, -0.81, 1.3e3, 2.1e3, 1.7e3);
    // (k1, k2, k3, g_xz, g_yz) of coordinate c at (x, y).
    let strain = |c: usize, x: f64, y: f64| -> [f64; 5] {
        let (f, n) = coordinate(&basis, c);
        let (i, j) = basis.label(n);
        let (al, be) = (i as f64 * PI / a, j as f64 * PI / b);
        let (sx, cx, sy, cy) = ((al * x).sin(), (al * x).cos(), (be * y).sin(), (be * y).cos());
        match f {
            Field::W => [0.0, 0.0, 0.0, al * cx * sy, be * sx * cy],
            Field::PhiX => [-al * sx * sy, 0.0, be * cx * cy, cx * sy, 0.0],
            Field::PhiY => [0.0, -be * sx * sy, al * cx * cy, 0.0, sx * cy],
        }
    };
    for r in [Rect::plate(a, b), Rect { x: [0.07, 0.31], y: [0.23, 0.39] }] {
        let k = twist_stiffness(&basis, &r, [d16, d26, s45, s44], s55);
        let n = 3 * basis.len();
        for (p, q) in [(0, 0), (0, 13), (13, 0), (5, 17), (14, 26), (25, 30), (n - 1, 2), (3, n - 1), (20, 20)] {
            let quad = integrate2(r.x, r.y, |x, y| {
                let (u, v) = (strain(p, x, y), strain(q, x, y));
                d16 * (u[0] * v[2] + u[2] * v[0])
                    + d26 * (u[1] * v[2] + u[2] * v[1])
                    + s45 * (u[3] * v[4] + u[4] * v[3])
                    + (s44 - s55) * u[4] * v[4]
            });
            let scale = 1e3 * (PI / 0.4).powi(2) * a * b;
            assert!((k[(p, q)] - quad).abs() < 1e-10 * scale, "{p},{q} over {r:?}: {} vs {quad}", k[(p, q)]);
        }
    }
}
