//! Table 1 of the paper by both theories beside Song et al.'s and the
//! paper's printed rows (data/table1.csv), and the parameter scan of
//! docs/theory-mindlin.md (layers, GPL thickness and density, shear factor):
//! the FSDT values' relative difference from Song's X and O rows. Prints
//! only; tests/mindlin.rs checks the numbers that matter.
//!
//! `cargo run --release -p aeroplate-suite --example table1_report`

use aeroplate::{Config, Pattern, Theory};
use aeroplate_suite::{omega_bar, table1, table1_row, PQ};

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
