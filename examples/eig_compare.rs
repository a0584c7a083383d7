//! Rust-side timings for the side-by-side comparison of
//! `benches/compare/compare.py`, printed as one JSON object.
//!
//! Build: `cargo build --release --example eig_compare`; the script then runs
//! `target/release/examples/eig_compare`.
//!
//! ```text
//! eig_compare eig [--repeat R] FILE...
//!     FILE: an n x n real matrix, raw little-endian f64, row-major (what
//!     numpy's `A.astype('<f8').tofile(FILE)` writes). Times faer's dense
//!     eigenvalues-only solve (aeroplate::linalg::eigen::faer_eigen, sequential) and
//!     aeroplate's own (aeroplate::linalg::eigen::real_eigen: crate::hqr up to
//!     n = 100, faer above), and writes faer's eigenvalues to FILE.eig
//!     (re, im pairs, f64 LE).
//! eig_compare search CONFIG.toml [--set KEY=VALUE]... [--repeat R] [--mach M] [--dump FILE]
//!     Times, in this one process: assembly (Model::system), the critical
//!     Mach search (AeroelasticSystem::critical_mach, as the CLI runs it),
//!     one dense solve of the full 2N x 2N state matrix at Mach M (default 3)
//!     by faer and by aeroplate's real_eigen,
//!     one block-by-block spectrum evaluation and one full spectrum with
//!     eigenvectors (what the search spends once to describe the flutter mode).
//!     --dump writes that state matrix (scaled, as aeroplate solves it) to
//!     FILE in the format of `eig`.
//! eig_compare dump CONFIG.toml FILE [--set KEY=VALUE]... [--mach M]
//!     Only write that state matrix (no search).
//! ```
//! Every time is the minimum (and median) over R batches of the mean time of
//! one call (a batch lasts about 20 ms), in seconds; numpy is timed the same
//! way by compare.py.

use aeroplate::linalg::eigen::{faer_eigen, real_eigen};
use aeroplate::system::blocks::Blocks;
use aeroplate::Config;
use faer::Mat;
use std::hint::black_box;
use std::process::ExitCode;
use std::time::Instant;

/// (min, median) over `repeat` batches of the mean time of one call of `f`;
/// a batch repeats `f` for about 20 ms (at least once), after one warm-up call.
fn time<T>(repeat: usize, mut f: impl FnMut() -> T) -> (f64, f64) {
    let t0 = Instant::now();
    black_box(f());
    let est = t0.elapsed().as_secs_f64().max(1e-7);
    let inner = ((0.02 / est).ceil() as usize).clamp(1, 100_000);
    let mut t: Vec<f64> = (0..repeat.max(1))
        .map(|_| {
            let t0 = Instant::now();
            for _ in 0..inner {
                black_box(f());
            }
            t0.elapsed().as_secs_f64() / inner as f64
        })
        .collect();
    t.sort_by(f64::total_cmp);
    (t[0], t[t.len() / 2])
}

fn write_matrix(path: &str, a: &Mat<f64>) -> Result<(), String> {
    let mut out = Vec::with_capacity(8 * a.nrows() * a.ncols());
    for i in 0..a.nrows() {
        for j in 0..a.ncols() {
            out.extend_from_slice(&a[(i, j)].to_le_bytes());
        }
    }
    std::fs::write(path, out).map_err(|e| format!("{path}: {e}"))
}

fn json_num(x: f64) -> String {
    if x.is_finite() {
        format!("{x:e}")
    } else {
        "null".into()
    }
}

fn eig_mode(args: &[String]) -> Result<String, String> {
    let mut repeat = 5usize;
    let mut files = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--repeat" => repeat = it.next().and_then(|v| v.parse().ok()).ok_or("--repeat needs a count")?,
            "--bench" => {}
            f => files.push(f.to_string()),
        }
    }
    let mut rows = Vec::new();
    for f in &files {
        let bytes = std::fs::read(f).map_err(|e| format!("{f}: {e}"))?;
        let len = bytes.len() / 8;
        let n = (len as f64).sqrt().round() as usize;
        if n * n != len || bytes.len() % 8 != 0 {
            return Err(format!("{f}: {} bytes is not a square f64 matrix", bytes.len()));
        }
        let vals: Vec<f64> = bytes
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
            .collect();
        let a = Mat::<f64>::from_fn(n, n, |i, j| vals[i * n + j]);
        let (ev, _) = faer_eigen(a.as_ref(), false).map_err(|e| e.to_string())?;
        let mut out = Vec::with_capacity(16 * ev.len());
        for z in &ev {
            out.extend_from_slice(&z.re.to_le_bytes());
            out.extend_from_slice(&z.im.to_le_bytes());
        }
        std::fs::write(format!("{f}.eig"), out).map_err(|e| format!("{f}.eig: {e}"))?;
        let (tmin, tmed) = time(repeat, || faer_eigen(a.as_ref(), false));
        let (amin, amed) = time(repeat, || real_eigen(a.as_ref(), false));
        rows.push(format!(
            concat!(
                "{{\"file\":{:?},\"n\":{},\"repeat\":{},\"seconds_min\":{},\"seconds_median\":{},",
                "\"aeroplate_seconds_min\":{},\"aeroplate_seconds_median\":{}}}"
            ),
            f,
            n,
            repeat,
            json_num(tmin),
            json_num(tmed),
            json_num(amin),
            json_num(amed)
        ));
    }
    Ok(format!("{{\"faer_eigvals\":[{}]}}", rows.join(",")))
}

fn search_mode(args: &[String]) -> Result<String, String> {
    let mut repeat = 20usize;
    let mut mach = 3.0f64;
    let mut path = None;
    let mut sets = Vec::new();
    let mut dump = None;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--repeat" => repeat = it.next().and_then(|v| v.parse().ok()).ok_or("--repeat needs a count")?,
            "--mach" => mach = it.next().and_then(|v| v.parse().ok()).ok_or("--mach needs a number")?,
            "--set" => sets.push(it.next().ok_or("--set needs KEY=VALUE")?.clone()),
            "--dump" => dump = Some(it.next().ok_or("--dump needs a FILE")?.clone()),
            "--bench" => {}
            p => path = Some(p.to_string()),
        }
    }
    let path = path.ok_or("search needs a CONFIG.toml")?;
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{path}: {e}"))?;
    let mut cfg = Config::from_toml_str(&text).map_err(|e| e.to_string())?;
    for s in &sets {
        let (k, v) = s.split_once('=').ok_or_else(|| format!("--set {s}: expected KEY=VALUE"))?;
        cfg = cfg.with_value(k.trim(), v.trim()).map_err(|e| e.to_string())?;
    }
    let model = cfg.validate().map_err(|e| e.to_string())?;
    let sys = model.system().map_err(|e| e.to_string())?;
    let res = sys.critical_mach().map_err(|e| e.to_string())?;
    let blocks = Blocks::find(&sys);
    let a = sys.state_matrix(mach);
    if let Some(path) = &dump {
        write_matrix(path, &a)?;
    }
    let t_asm = time(repeat, || model.system());
    let t_search = time(repeat, || sys.critical_mach());
    let t_dense = time(repeat, || faer_eigen(a.as_ref(), false));
    let t_dense_ap = time(repeat, || real_eigen(a.as_ref(), false));
    let t_blocks = time(repeat, || blocks.eigenvalues(&sys, mach));
    let t_vectors = time(repeat, || sys.spectrum(mach, true));
    let sizes: Vec<String> = blocks.members.iter().map(|m| (2 * m.len()).to_string()).collect();
    Ok(format!(
        concat!(
            "{{\"critical_mach\":{},\"critical_lambda\":{},\"eigen_solves\":{},\"status\":{:?},",
            "\"state_size\":{},\"block_state_sizes\":[{}],\"repeat\":{},",
            "\"assembly_seconds\":[{},{}],\"search_seconds\":[{},{}],",
            "\"dense_solve_seconds\":[{},{}],\"aeroplate_dense_solve_seconds\":[{},{}],",
            "\"block_spectrum_seconds\":[{},{}],",
            "\"spectrum_with_vectors_seconds\":[{},{}]}}"
        ),
        res.critical_mach.map_or("null".into(), json_num),
        res.critical_lambda.map_or("null".into(), json_num),
        res.eigen_solves,
        res.status.as_str(),
        a.nrows(),
        sizes.join(","),
        repeat,
        json_num(t_asm.0),
        json_num(t_asm.1),
        json_num(t_search.0),
        json_num(t_search.1),
        json_num(t_dense.0),
        json_num(t_dense.1),
        json_num(t_dense_ap.0),
        json_num(t_dense_ap.1),
        json_num(t_blocks.0),
        json_num(t_blocks.1),
        json_num(t_vectors.0),
        json_num(t_vectors.1),
    ))
}

fn dump_mode(args: &[String]) -> Result<String, String> {
    let mut mach = 3.0f64;
    let mut pos = Vec::new();
    let mut sets = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--mach" => mach = it.next().and_then(|v| v.parse().ok()).ok_or("--mach needs a number")?,
            "--set" => sets.push(it.next().ok_or("--set needs KEY=VALUE")?.clone()),
            "--bench" => {}
            p => pos.push(p.to_string()),
        }
    }
    let [path, file] = pos.as_slice() else {
        return Err("dump needs CONFIG.toml FILE".into());
    };
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let mut cfg = Config::from_toml_str(&text).map_err(|e| e.to_string())?;
    for s in &sets {
        let (k, v) = s.split_once('=').ok_or_else(|| format!("--set {s}: expected KEY=VALUE"))?;
        cfg = cfg.with_value(k.trim(), v.trim()).map_err(|e| e.to_string())?;
    }
    let sys = cfg.validate().map_err(|e| e.to_string())?.system().map_err(|e| e.to_string())?;
    let a = sys.state_matrix(mach);
    write_matrix(file, &a)?;
    Ok(format!("{{\"file\":{:?},\"n\":{}}}", file, a.nrows()))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let out = match args.first().map(String::as_str) {
        Some("eig") => eig_mode(&args[1..]),
        Some("search") => search_mode(&args[1..]),
        Some("dump") => dump_mode(&args[1..]),
        _ => Err("usage: eig_compare eig [--repeat R] FILE... | search CONFIG.toml [--set K=V]... [--repeat R] [--mach M] [--dump FILE] | dump CONFIG.toml FILE [--set K=V]... [--mach M]"
            .into()),
    };
    match out {
        Ok(s) => {
            println!("{s}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("eig_compare: {e}");
            ExitCode::FAILURE
        }
    }
}
