//! Test support shared by the validation tests: Gauss-Legendre quadrature
//! (the independent check of every closed-form integral) and small case
//! builders. Not part of the library.

/// Gauss-Legendre nodes and weights on [-1, 1] with `n` points (Newton on
/// the Legendre recurrence).
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    // P_n(x) and P_n'(x) by the three-term recurrence.
    let legendre = |x: f64| {
        let (mut p0, mut p1) = (1.0, x);
        for k in 2..=n {
            let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
            p0 = p1;
            p1 = p2;
        }
        (p1, n as f64 * (x * p1 - p0) / (x * x - 1.0))
    };
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        for _ in 0..100 {
            let (p, dp) = legendre(x);
            let dx = p / dp;
            x -= dx;
            if dx.abs() < 1e-15 {
                break;
            }
        }
        let (_, dp) = legendre(x);
        out.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    out
}

/// Composite Gauss rule on [lo, hi]: `panels` panels of `n` points each.
pub fn rule(lo: f64, hi: f64, panels: usize, n: usize) -> Vec<(f64, f64)> {
    let g = gauss_legendre(n);
    let h = (hi - lo) / panels as f64;
    let mut out = Vec::with_capacity(panels * n);
    for p in 0..panels {
        let a = lo + p as f64 * h;
        for &(x, w) in &g {
            out.push((a + 0.5 * h * (x + 1.0), 0.5 * h * w));
        }
    }
    out
}

/// int over `[x0,x1] x [y0,y1]` of f(x, y), by a tensor composite Gauss rule.
pub fn integrate2(x: [f64; 2], y: [f64; 2], f: impl Fn(f64, f64) -> f64) -> f64 {
    let rx = rule(x[0], x[1], 8, 12);
    let ry = rule(y[0], y[1], 8, 12);
    let mut s = 0.0;
    for &(xi, wi) in &rx {
        for &(yj, wj) in &ry {
            s += wi * wj * f(xi, yj);
        }
    }
    s
}

use aeroplate::Config;

/// An isotropic (pure-matrix) square plate without patch or control:
/// side `a`, thickness `h`, `mx` x `my` modes, the classical panel.
pub fn isotropic_plate(a: f64, h: f64, mx: usize, my: usize, damping: bool) -> Config {
    let mut c = Config::default();
    c.plate.length = a;
    c.plate.width = a;
    c.plate.thickness = Some(h);
    c.gpl.weight_fraction = 0.0;
    c.patch = None;
    c.control = None;
    c.flow.aerodynamic_damping = damping;
    c.modes.x = mx;
    c.modes.y = my;
    c.modes.retained = None;
    c
}

/// The paper's Section 4.3 plate with `mx` x `my` sine modes, reduced to
/// `retained` structural modes when given.
pub fn paper_plate(mx: usize, my: usize, retained: Option<usize>) -> Config {
    let mut c = Config::default();
    c.modes.x = mx;
    c.modes.y = my;
    c.modes.retained = retained;
    c
}
