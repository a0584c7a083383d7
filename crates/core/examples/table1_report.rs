//! Table 1 of the paper by both theories beside Song et al.'s and the
//! paper's printed rows (data/table1.csv), and the parameter scan of
//! docs/theory-mindlin.md (layers, GPL thickness and density, shear factor):
//! the FSDT values' relative difference from Song's X and O rows. Prints
//! only; tests/mindlin.rs checks the numbers that matter.
//!
//! `cargo run --release -p aeroplate --example table1_report`

use aeroplate::{Config, Pattern, Theory};

/// The Table 1 plate (MODEL.md section 8): square, a = b = 0.45 m,
/// h = 0.045 m, 10 layers, Song et al.'s materials, no patch, 4 x 4 sine modes.
fn table1(theory: Theory, pattern: Pattern, g: f64) -> Config {
    let mut c = Config::default();
    c.plate.length = 0.45;
    c.plate.width = 0.45;
    c.plate.thickness = Some(0.045);
    c.plate.layers = Some(10);
    c.gpl.weight_fraction = g;
    c.gpl.pattern = pattern;
    c.patch = None;
    c.control = None;
    c.modes.x = 4;
    c.modes.y = 4;
    c.modes.retained = None;
    c.analysis.theory = theory;
    c
}

/// omega_bar of the natural modes labelled (p, q), in the order asked.
fn omega_bar(c: &Config, pq: &[(usize, usize)]) -> Vec<f64> {
    let sys = c.validate().unwrap().system().unwrap();
    let modes = sys.natural_modes();
    pq.iter().map(|&(p, q)| modes.iter().find(|m| (m.p, m.q) == (p, q)).expect("mode present").omega_bar).collect()
}

const PQ: [(usize, usize); 5] = [(1, 1), (2, 1), (2, 2), (3, 1), (3, 2)];

/// Rows of data/table1.csv for one pattern and source, in the order of PQ.
fn table1_row(pattern: &str, source: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/table1.csv")).unwrap();
    let rows: Vec<(usize, usize, f64)> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("pattern"))
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|f| f[0] == pattern && f[1] == source)
        .map(|f| (f[2].parse().unwrap(), f[3].parse().unwrap(), f[4].parse().unwrap()))
        .collect();
    PQ.iter().map(|&(p, q)| rows.iter().find(|r| (r.0, r.1) == (p, q)).unwrap().2).collect()
}

fn main() {
    for (name, pat, g) in [("epoxy", Pattern::X, 0.0), ("X", Pattern::X, 0.01), ("O", Pattern::O, 0.01)] {
        let song = table1_row(name, "Song et al. (FSDT)");
        let paper = table1_row(name, "paper");
        let k = omega_bar(&table1(Theory::Kirchhoff, pat, g), &PQ);
        let m = omega_bar(&table1(Theory::Mindlin, pat, g), &PQ);
        println!(
            "{name:6} Song  {song:.4?}\n{name:6} paper {paper:.4?}\n{name:6} Kirch {k:.4?}\n{name:6} FSDT  {m:.4?}"
        );
        let e: Vec<String> = m.iter().zip(&song).map(|(a, b)| format!("{:+.2}%", 100.0 * (a / b - 1.0))).collect();
        println!("{name:6} FSDT/Song - 1 {e:?}");
    }
    let (sx, so) = (table1_row("X", "Song et al. (FSDT)"), table1_row("O", "Song et al. (FSDT)"));
    let err = |v: &[f64], r: &[f64]| -> Vec<String> {
        v.iter().zip(r).map(|(a, b)| format!("{:+.2}%", 100.0 * (a / b - 1.0))).collect()
    };
    let run = |f: &dyn Fn(&mut Config)| {
        let mut cx = table1(Theory::Mindlin, Pattern::X, 0.01);
        f(&mut cx);
        let mut co = cx.clone();
        co.gpl.pattern = Pattern::O;
        (err(&omega_bar(&cx, &PQ), &sx), err(&omega_bar(&co, &PQ), &so))
    };
    for nl in [2, 4, 5, 6, 8, 10, 20, 100] {
        println!("layers {nl}: {:?}", run(&|c| c.plate.layers = Some(nl)));
    }
    for t in [1.0e-9, 1.375e-9, 1.5e-9, 2.0e-9] {
        println!("t_GPL {t:e}: {:?}", run(&|c| c.gpl.thickness = t));
    }
    for rho in [1000.0, 1062.0, 1062.5, 1200.0] {
        println!("rho_GPL {rho}: {:?}", run(&|c| c.gpl.density = rho));
    }
    for k in [0.5, 5.0 / 6.0, 1.0] {
        println!("kappa {k}: {:?}", run(&|c| c.analysis.shear_correction = k));
    }
    println!(
        "layers 5, t_GPL 1.375 nm: {:?}",
        run(&|c| {
            c.plate.layers = Some(5);
            c.gpl.thickness = 1.375e-9;
        })
    );
}
