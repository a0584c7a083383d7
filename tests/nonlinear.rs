//! The large-deflection (von Karman) reduced model, its limit cycles and
//! its nonlinear time response (MODEL.md section 14) against independent
//! figures: the linear model, a second method, closed forms.

use aeroplate::analysis::nonlinear::lco::DEFAULT_PROBE;
use aeroplate::input::config::Config;
use aeroplate::system::nonlinear::NonlinearSystem;

/// An aluminium plate a x b x h on the sine basis, air damping on.
fn aluminium(a: f64, b: f64, h: f64, extra: &str) -> Config {
    let t = format!(
        "[plate]\nlength = {a}\nwidth = {b}\n[analysis]\nmach_min = 1.5\nmach_max = 60.0\n[materials.al]\nkind = \"isotropic\"\n\
         youngs_modulus = 70e9\npoisson_ratio = 0.3\ndensity = 2700.0\n[[layer]]\nthickness = {h}\nmaterial = \"al\"\n{extra}"
    );
    Config::from_toml_str(&t).unwrap()
}

#[test]
fn explore_builtin() {
    for modes in [4, 6, 8, 10, 12] {
        let mut c = Config::default();
        c.nonlinear.modes = Some(modes);
        let m = c.validate().unwrap();
        let t0 = std::time::Instant::now();
        let sys = NonlinearSystem::new(&m).unwrap();
        let tb = t0.elapsed();
        let hopf = sys.hopf(m.search().mach_min, m.search().mach_max).unwrap();
        let probe = [DEFAULT_PROBE[0] * m.length(), DEFAULT_PROBE[1] * m.structure().width()];
        let machs: Vec<f64> = (0..40).map(|k| hopf.mach * (1.0 + 0.005 * k as f64)).collect();
        let r = sys.lco(&machs, probe).unwrap();
        let p = r.points.iter().rfind(|p| p.mach < hopf.mach * 1.1 + 1e-9).unwrap();
        println!("builtin modes {modes}: build {tb:?}, hopf {:.6} amp@{:.4} {:.8} f {:.6} V {:?} in {:?} (branch {})", hopf.mach, p.mach, p.amplitude, p.frequency_hz.unwrap(), p.voltage_peak, t0.elapsed(), r.branch.len());
    }
}

#[test]
fn explore() {
    let probe = [DEFAULT_PROBE[0] * 0.3, DEFAULT_PROBE[1] * 0.3];
    for (modes, harm) in [(4, 9), (6, 9), (8, 5), (8, 9), (8, 13), (10, 9), (12, 9), (16, 9)] {
        let c = aluminium(0.3, 0.3, 0.002, &format!("[modes]\nx = 16\ny = 6\n[nonlinear]\nmodes = {modes}\nharmonics = {harm}\n"));
        let m = c.validate().unwrap();
        let t0 = std::time::Instant::now();
        let sys = NonlinearSystem::new(&m).unwrap();
        let hopf = sys.hopf(1.5, 60.0).unwrap();
        let r = sys.lco(&[hopf.mach * 1.1], probe).unwrap();
        let p = r.points.last().unwrap();
        println!("modes {modes} harm {harm}: hopf {:.6} amp {:.8} f {:.6} in {:?}", hopf.mach, p.amplitude, p.frequency_hz.unwrap(), t0.elapsed());
    }
    let c = aluminium(0.3, 0.3, 0.002, "[modes]\nx = 16\ny = 6\n");
    let m = c.validate().unwrap();
    let sys = NonlinearSystem::new(&m).unwrap();
    let hopf = sys.hopf(1.5, 60.0).unwrap();
    let mach = hopf.mach * 1.1;
    let r = sys.lco(&[mach], probe).unwrap();
    let t0 = std::time::Instant::now();
    let init = aeroplate::analysis::response::InitialState::Mode { p: 1, q: 1, amplitude: 1e-4 };
    let resp = sys.response(mach, &init, 1.0, 1000, probe).unwrap();
    println!("response {:?} steps {:?}; settled {:.8} vs hb {:.8}", t0.elapsed(), resp.steps, resp.settled_amplitude(0.05), r.points[0].amplitude);
}
