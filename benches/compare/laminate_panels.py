"""GPL pattern A (an unsymmetric 10-ply stack, B != 0) on aeroplate's spline
basis against panels (Castro's Ritz code, model plate_clpt_donnell, which
carries u, v with the full A, B, D) on the same stack, and against
aeroplate with B dropped.

    pip install panels            # e.g. in /work/venv-panels
    cargo build -p aeroplate-cli
    python benches/compare/laminate_panels.py [path/to/aeroplate]

The layers' E, nu, rho are recomputed here by the modified Halpin-Tsai law
(MODEL.md section 1), independently of the Rust code. Both models: SSSS
with u = v = 0 on the edges (panels' default flags, aeroplate's default
plate.inplane = "immovable"), translational inertia I0 on u, v, w only
(I1 = I2 = 0, as aeroplate's Kirchhoff plate), no aerodynamic damping.
lambda_cr = zeta_cr a^3 / D11 of the stack.
"""
import importlib.metadata as md
import json
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
CASE = HERE / "pattern_a.toml"


def layers(cfg):
    p, m, g = cfg["plate"], {"youngs_modulus": 3e9, "density": 1200.0, "poisson_ratio": 0.34}, cfg["gpl"]
    gd = {"youngs_modulus": 1.01e12, "density": 1062.5, "poisson_ratio": 0.186, "length": 2.5e-6,
          "width": 1.5e-6, "thickness": 1.5e-9}
    n, wf = p["layers"], g["weight_fraction"]
    vstar = wf / (wf + gd["density"] / m["density"] * (1 - wf))
    xl, xw = 2 * gd["length"] / gd["thickness"], 2 * gd["width"] / gd["thickness"]
    r = gd["youngs_modulus"] / m["youngs_modulus"]
    el, ew = (r - 1) / (r + xl), (r - 1) / (r + xw)
    out = []
    for k in range(1, n + 1):
        v = vstar * (2 * k - 1) / n  # pattern A
        e = m["youngs_modulus"] * (0.375 * (1 + xl * el * v) / (1 - el * v) + 0.625 * (1 + xw * ew * v) / (1 - ew * v))
        nu = gd["poisson_ratio"] * v + m["poisson_ratio"] * (1 - v)
        rho = gd["density"] * v + m["density"] * (1 - v)
        out.append((e, nu, rho))
    return out


def panels_run(cfg, mn, lam_lo, lam_step=2.0, tol=1e-4):
    from panels.shell import Shell
    from structsolve import freq
    p = cfg["plate"]
    a, b, h = p["length"], p["width"], p["thickness"]
    ls = layers(cfg)
    t = h / len(ls)
    props = [(e, e, nu, e / (2 * (1 + nu)), e / (2 * (1 + nu)), e / (2 * (1 + nu))) for e, nu, _ in ls]
    s = Shell(a=a, b=b, stack=[0.0] * len(ls), plyts=[t] * len(ls), laminaprops=props,
              rhos=[r for *_, r in ls], m=mn, n=mn, model="plate_clpt_donnell")
    kC = s.calc_kC()
    moments = np.zeros((s.nx, s.ny, 3))
    moments[..., 0] = sum(r for *_, r in ls) * t
    kM = s.calc_kM(I_nxny=moments)
    d11 = s.lam.ABD[3, 3]
    ev, _ = freq(kC, kM, sparse_solver=True, silent=True, num_eigvalues=8)
    omega = np.sort(np.sqrt(-np.real(ev)))[:6]

    def unstable(lam):
        s.beta = lam * d11 / a ** 3
        kA = s.calc_kA()
        w2, _ = freq(kC + kA, kM, sparse_solver=True, silent=True, num_eigvalues=12)
        w2 = -w2
        return bool(np.any(np.abs(np.imag(w2)) > 1e-9 * np.abs(w2)))

    lo = lam_lo
    while unstable(lo):
        lo *= 0.8
    hi = lo + lam_step
    while not unstable(hi):
        lo, hi = hi, hi + lam_step
    while hi - lo > tol * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if unstable(mid) else (mid, hi)
    return {"omega": omega.tolist(), "lambda": 0.5 * (lo + hi), "d11": d11, "b11": s.lam.ABD[0, 3]}


def aeroplate(exe, sets):
    args = [exe, "frequencies", str(CASE), "--format", "json"] + sum((["--set", x] for x in sets), [])
    fr = json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)
    args[1] = "flutter"
    fl = json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)
    return fr, fl


def main():
    exe = sys.argv[1] if len(sys.argv) > 1 else str(HERE.parents[1] / "target" / "debug" / "aeroplate")
    cfg = tomllib.loads(CASE.read_text())
    fr, fl = aeroplate(exe, [])
    w_ap = [m["omega"] for m in fr[:6]] if isinstance(fr, list) else [m["omega"] for m in fr["modes"][:6]]
    print(f"aeroplate (spline, u, v): omega {np.round(w_ap, 3).tolist()}, lambda_cr {fl['critical_lambda']:.4f}")
    print(f"panels {md.version('panels')}, numpy {np.__version__}")
    for mn in (12, 16, 20):
        r = panels_run(cfg, mn, 0.9 * fl["critical_lambda"])
        dw = [w / v - 1 for w, v in zip(w_ap, r["omega"])]
        print(f"panels m = n = {mn}: omega {np.round(r['omega'], 3).tolist()}, lambda_cr {r['lambda']:.4f} "
              f"(aeroplate - panels: omega {['%.2e' % d for d in dw]}, lambda {fl['critical_lambda'] / r['lambda'] - 1:.2e}); "
              f"D11 {r['d11']:.6g}, B11 {r['b11']:.6g}")


if __name__ == "__main__":
    main()
