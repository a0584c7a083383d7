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

use aeroplate::{Config, Pattern, Theory};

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
    c.modes.x = Some(mx);
    c.modes.y = Some(my);
    c.modes.retained = None;
    c
}

/// The paper's Section 4.3 plate with `mx` x `my` sine modes, reduced to
/// `retained` structural modes when given.
pub fn paper_plate(mx: usize, my: usize, retained: Option<usize>) -> Config {
    let mut c = Config::default();
    c.modes.x = Some(mx);
    c.modes.y = Some(my);
    c.modes.retained = retained;
    c
}

/// The Table 1 plate (MODEL.md section 8): square, a = b = 0.45 m,
/// h = 0.045 m, 10 layers, Song et al.'s materials, no patch.
pub fn table1(theory: Theory, pattern: Pattern, g: f64) -> Config {
    let mut c = Config::default();
    c.plate.length = 0.45;
    c.plate.width = 0.45;
    c.plate.thickness = Some(0.045);
    c.plate.layers = Some(10);
    c.gpl.weight_fraction = g;
    c.gpl.pattern = pattern;
    c.patch = None;
    c.control = None;
    c.modes.x = Some(4);
    c.modes.y = Some(4);
    c.modes.retained = None;
    c.analysis.theory = theory;
    c
}

/// omega_bar of the natural modes labelled (p, q), in the order asked.
pub fn omega_bar(c: &Config, pq: &[(usize, usize)]) -> Vec<f64> {
    let sys = c.validate().unwrap().system().unwrap();
    let modes = sys.natural_modes();
    pq.iter().map(|&(p, q)| modes.iter().find(|m| (m.p, m.q) == (p, q)).expect("mode present").omega_bar).collect()
}

/// The (p, q) modes of Table 1, in its column order.
pub const PQ: [(usize, usize); 5] = [(1, 1), (2, 1), (2, 2), (3, 1), (3, 2)];

/// Rows of data/table1.csv for one pattern and source, in the order of PQ.
pub fn table1_row(pattern: &str, source: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../data/table1.csv")).unwrap();
    let rows: Vec<(usize, usize, f64)> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("pattern"))
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|f| f[0] == pattern && f[1] == source)
        .map(|f| (f[2].parse().unwrap(), f[3].parse().unwrap(), f[4].parse().unwrap()))
        .collect();
    PQ.iter().map(|&(p, q)| rows.iter().find(|r| (r.0, r.1) == (p, q)).unwrap().2).collect()
}
