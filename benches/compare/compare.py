#!/usr/bin/env python3
"""Side-by-side comparison of aeroplate with numpy_ref and panels, measured in one run on one machine.

    cargo build --release -p aeroplate-cli                # target/release/aeroplate
    cargo build --release --example eig_compare          # target/release/examples/eig_compare
    pip install panels threadpoolctl                      # optional: part (b) and the BLAS report
    env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE python benches/compare/compare.py [--quick]

This script builds nothing. It reports:

(a) the critical Mach number of the paper plate at 8 x 4 sine modes (X and O
    patterns, patch, aerodynamic damping, tolerance 1e-6) by numpy_ref.py
    (dense Mach grid 0.01 + bisection) and by aeroplate: time per critical
    point, eigen-solves, the difference of the two answers and the ratios;
    aeroplate is timed in one process over many points (`aeroplate study`,
    1 thread, start-up subtracted) and in-process (examples/eig_compare.rs),
    and its search time is divided by one dense solve of the same model.
(b) the isotropic square plate without aerodynamic damping (Dowell's
    lambda_cr = 512.6) by panels (PyPI, Castro's Ritz code: its own beta
    sweep as in its test_aero, refined by bisection), numpy_ref and aeroplate.
(c) one dense eigenvalues-only solve of the same 2N x 2N state matrices
    (numpy_ref's, N = 32, 100, 400) by numpy.linalg.eigvals (LAPACK dgeev)
    and by faer (aeroplate::eigen::real_eigen, sequential).

Every time is the minimum over repetitions (the machine may be shared).
Output: a Markdown report on stdout (--markdown FILE to also write it) and,
with --json FILE, the raw numbers.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
sys.path.insert(0, str(HERE))
import numpy_ref as R  # noqa: E402

DEFAULT = HERE / "default.toml"
DOWELL = HERE / "dowell.toml"
TOL = 1e-6
DOWELL_LAMBDA = 512.6


# ----------------------------------------------------------------- helpers
def tmin(f, repeat):
    """(min seconds, last result) of `repeat` calls of f."""
    best, out = float("inf"), None
    for _ in range(max(1, repeat)):
        t0 = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t0)
    return best, out


def run(cmd, **kw):
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(map(str, cmd))} failed ({p.returncode}): {p.stderr.strip()[:500]}")
    return p.stdout


def fmt(x, spec=".3g"):
    if x is None:
        return "n/a"
    if isinstance(x, str):
        return x
    return format(x, spec)


def blas_info():
    info = {"OPENBLAS_CORETYPE": os.environ.get("OPENBLAS_CORETYPE"),
            "OPENBLAS_L2_SIZE": os.environ.get("OPENBLAS_L2_SIZE")}
    try:
        from threadpoolctl import threadpool_info
        info["threadpools"] = [{k: d.get(k) for k in ("internal_api", "version", "architecture",
                                                        "num_threads", "threading_layer")}
                               for d in threadpool_info()]
    except ImportError:
        info["threadpools"] = "threadpoolctl not installed"
    return info


class limit_threads:
    """threadpoolctl's limit when available, else a no-op (reported)."""

    def __init__(self, n):
        self.n, self.ctx = n, None

    def __enter__(self):
        try:
            from threadpoolctl import threadpool_limits
            self.ctx = threadpool_limits(limits=self.n, user_api="blas")
            self.ctx.__enter__()
        except ImportError:
            self.ctx = None
        return self

    def __exit__(self, *exc):
        if self.ctx is not None:
            self.ctx.__exit__(*exc)


def numpy_eig_time(A, repeat):
    """min seconds of numpy.linalg.eigvals(A) over `repeat` batches."""
    np.linalg.eigvals(A)
    n = A.shape[0]
    inner = max(1, int(2e-2 / max(1e-6, 1e-9 * n ** 3)))  # batches of ~20 ms
    best = float("inf")
    for _ in range(max(1, repeat)):
        t0 = time.perf_counter()
        for _ in range(inner):
            np.linalg.eigvals(A)
        best = min(best, (time.perf_counter() - t0) / inner)
    return best


# ----------------------------------------------------------------- aeroplate
class Aeroplate:
    def __init__(self, exe, example):
        self.exe, self.example = exe, example

    def flutter(self, config, sets):
        cmd = ([str(self.exe), "flutter", str(config)] + sum((["--set", s] for s in sets), [])
               + ["--no-convergence", "--format", "json"])
        t0 = time.perf_counter()
        out = json.loads(run(cmd))
        out["process_seconds"] = time.perf_counter() - t0
        return out

    def study_per_point(self, config, sets, vary_key, value, k, repeat):
        """Seconds per critical point in one `aeroplate study` process (1 thread):
        (T(k points) - T(1 point)) / (k - 1), each the min over `repeat` runs."""
        def once(n):
            cmd = ([str(self.exe), "study", str(config)] + sum((["--set", s] for s in sets), [])
                   + ["--vary", f"{vary_key}=" + ",".join([value] * n), "--threads", "1", "--no-convergence",
                      "--format", "json"])
            return lambda: run(cmd)
        t1, _ = tmin(once(1), repeat)
        tk, out = tmin(once(k), repeat)
        rows = [json.loads(line) for line in out.splitlines() if line.strip()]
        return {"points": k, "t_one": t1, "t_k": tk, "per_point": (tk - t1) / (k - 1),
                "critical_mach": rows[0].get("critical_mach") if rows else None}

    def inprocess(self, config, sets, repeat):
        """In-process timings; also aeroplate's own (scaled) state matrix at Ma = 3 as an array."""
        if self.example is None:
            return None
        with tempfile.TemporaryDirectory() as d:
            f = Path(d) / "state.bin"
            cmd = [str(self.example), "search", str(config)] + sum((["--set", s] for s in sets), []) + [
                "--repeat", str(repeat), "--dump", str(f)]
            out = json.loads(run(cmd))
            if f.exists():
                a = np.fromfile(f, dtype="<f8")
                n = int(round(np.sqrt(a.size)))
                out["state_matrix"] = a.reshape(n, n)
        return out

    def eig(self, files, repeat):
        if self.example is None:
            return None
        return json.loads(run([str(self.example), "eig", "--repeat", str(repeat)] + [str(f) for f in files]))


# ----------------------------------------------------------------- (a) paper plate
def part_a(ap, quick, report):
    reps = 1 if quick else 3
    k = 20 if quick else 60
    rows = []
    for pat in ("X", "O"):
        sets = [f"gpl.pattern={pat}", "modes.x=8", "modes.y=4", f"analysis.tolerance={TOL}"]
        cfg = R.load_config(str(DEFAULT), [f'gpl.pattern="{pat}"', "modes.x=8", "modes.y=4"])
        an = cfg["analysis"]
        search = lambda: R.critical_mach(s, float(an["mach_min"]), float(an["mach_max"]))  # noqa: E731
        with limit_threads(1):
            t_asm, s = tmin(lambda: R.assemble(cfg), reps)
            t_np, res = tmin(search, reps)
        t_np_default, _ = tmin(search, reps)
        A = R.state_matrix(s, 3.0)
        with limit_threads(1):
            t_eig1 = numpy_eig_time(A, 5 if quick else 15)
        t_eig = numpy_eig_time(A, 5 if quick else 15)
        cli = ap.flutter(DEFAULT, sets)
        st = ap.study_per_point(DEFAULT, sets, "gpl.pattern", pat, k, reps)
        # rounds interleave the Rust and the numpy timings, each the min over the rounds,
        # so that a burst of load from other users hits both alike
        ip, t_eig_same = None, None
        for _ in range(1 if quick else 3):
            cur = ap.inprocess(DEFAULT, sets, 5 if quick else 10)
            if cur is None:
                break
            if "state_matrix" in cur:
                with limit_threads(1):
                    t = numpy_eig_time(cur.pop("state_matrix"), 5 if quick else 10)
                t_eig_same = t if t_eig_same is None else min(t_eig_same, t)
            if ip is None:
                ip = cur
            else:
                for key, v in cur.items():
                    if key.endswith("_seconds"):
                        ip[key] = [min(ip[key][0], v[0]), min(ip[key][1], v[1])]
        row = {
            "pattern": pat, "numpy_mach": res["critical_mach"], "numpy_solves": res["n_solves"],
            "numpy_search_s": t_np, "numpy_search_default_s": t_np_default, "numpy_assembly_s": t_asm,
            "numpy_eig_s_1thread": t_eig1, "numpy_eig_s_default": t_eig, "numpy_eig_s_aeroplate_matrix": t_eig_same,
            "aeroplate_mach": cli["critical_mach"], "aeroplate_solves": cli["eigen_solves"],
            "aeroplate_process_s": cli["process_seconds"], "study": st, "inprocess": ip,
        }
        row["diff"] = abs(row["numpy_mach"] - row["aeroplate_mach"])
        rows.append(row)
    report["a"] = rows

    out = ["## (a) Critical Mach number, paper plate (8 x 4 sine modes, patch, damping), tolerance 1e-6\n",
           "| pattern | numpy_ref Ma_c | aeroplate Ma_c | difference | numpy_ref solves | aeroplate solves"
           " | numpy_ref s/point | aeroplate s/point (study, 1 thread) | aeroplate s/point (in-process search) |",
           "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        ip = r["inprocess"]
        out.append(f"| {r['pattern']} | {r['numpy_mach']:.7f} | {r['aeroplate_mach']:.7f} | {r['diff']:.1e} | "
                   f"{r['numpy_solves']} | {r['aeroplate_solves']} | {r['numpy_search_s']:.3f} | "
                   f"{r['study']['per_point'] * 1e3:.2f} ms | "
                   f"{fmt(ip and ip['search_seconds'][0] * 1e3, '.2f')} ms |")
    out += ["", "| pattern | speed-up vs numpy_ref (study per point) | speed-up (in-process search)"
            " | aeroplate search / one faer dense solve (64 x 64, same model) | search / one aeroplate dense solve"
            " (real_eigen: hqr, 64 x 64) | search / one numpy eigvals of aeroplate's"
            " state matrix (1 thread) | numpy eigvals of numpy_ref's 64 x 64, 1 thread / default threads | faer dense 64 x 64"
            " | aeroplate dense 64 x 64 | aeroplate by blocks (hqr)"
            " | solves x by blocks (share of the search) |",
            "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        ip = r["inprocess"]
        sp_study = r["numpy_search_s"] / r["study"]["per_point"] if r["study"]["per_point"] > 0 else None
        if ip:
            srch, dense, blk = ip["search_seconds"][0], ip["dense_solve_seconds"][0], ip["block_spectrum_seconds"][0]
            dense_ap = ip["aeroplate_dense_solve_seconds"][0]
            t_same = r["numpy_eig_s_aeroplate_matrix"] or r["numpy_eig_s_1thread"]
            r["ratios"] = {"speedup_study": sp_study, "speedup_inprocess": r["numpy_search_s"] / srch,
                           "search_over_faer_dense": srch / dense, "search_over_aeroplate_dense": srch / dense_ap,
                           "search_over_numpy_eig": srch / t_same}
            out.append(f"| {r['pattern']} | {sp_study:.0f}x | {r['numpy_search_s'] / srch:.0f}x | {srch / dense:.1f} | "
                       f"{srch / dense_ap:.1f} | "
                       f"{srch / t_same:.1f} ({t_same * 1e3:.3f} ms) | {r['numpy_eig_s_1thread'] * 1e3:.3f} / "
                       f"{r['numpy_eig_s_default'] * 1e3:.3f} ms | {dense * 1e3:.3f} ms | {dense_ap * 1e3:.3f} ms | "
                       f"{blk * 1e3:.3f} ms "
                       f"({'+'.join(map(str, ip['block_state_sizes']))}) | "
                       f"{ip['eigen_solves'] * blk * 1e3:.2f} ms ({ip['eigen_solves'] * blk / srch:.0%}) |")
        else:
            r["ratios"] = {"speedup_study": sp_study}
            out.append(f"| {r['pattern']} | {sp_study:.0f}x | n/a (no eig_compare) | n/a | n/a | n/a | "
                       f"{r['numpy_eig_s_1thread'] * 1e3:.3f} / {r['numpy_eig_s_default'] * 1e3:.3f} ms "
                       "| n/a | n/a | n/a | n/a |")
    out.append("")
    out.append("numpy_ref s/point: search only (grid + bisection, assembly excluded), BLAS limited to 1 thread "
               "(threadpoolctl) like aeroplate; with the BLAS default threads: "
               + ", ".join(f"{r['pattern']}: {r['numpy_search_default_s']:.3f} s" for r in rows) + ". ")
    vec = [r["inprocess"].get("spectrum_with_vectors_seconds") for r in rows if r["inprocess"]]
    if vec and vec[0]:
        out.append(f"One full 64 x 64 spectrum with eigenvectors (the search spends one to describe the flutter "
                   f"mode): {vec[0][0] * 1e3:.3f} ms. ")
    k = rows[0]["study"]["points"]
    out.append("numpy_ref assembly (quadrature, 1 thread), not counted: "
               + ", ".join(f"{r['pattern']}: {r['numpy_assembly_s'] * 1e3:.1f} ms" for r in rows) + ". "
               f"aeroplate study per point = (T({k} points) - T(1 point)) / {k - 1}, one process, `--threads 1`; "
               "it includes per-point config, assembly and the flutter-mode description (eigenvectors at the "
               "critical point); the in-process search is `AeroelasticSystem::critical_mach` on an assembled "
               "system (examples/eig_compare.rs). One `aeroplate flutter` process, start-up included: "
               + ", ".join(f"{r['pattern']}: {r['aeroplate_process_s'] * 1e3:.0f} ms" for r in rows) + ".")
    return "\n".join(out)


# ----------------------------------------------------------------- (b) Dowell / panels
def panels_critical(m, n, rotary_inertia, start=300.0, step=10.0, lam_tol=5e-5):
    """panels' own flutter procedure (its tests/tests_shell/test_aero.py): sweep beta, solve
    structsolve.freq(kC + kA, kM) at each, flutter = first beta with a complex omega; the
    sweep (lambda step 10 from 300, as that test) is then refined by bisection to lam_tol."""
    from panels.shell import Shell
    from structsolve import freq
    cfg = R.load_config(str(DOWELL))
    E, nu = cfg["matrix"]["youngs_modulus"], cfg["matrix"]["poisson_ratio"]
    rho, a, h = cfg["matrix"]["density"], cfg["plate"]["length"], cfg["plate"]["thickness"]
    D = E * h ** 3 / (12 * (1 - nu ** 2))
    G = E / (2 * (1 + nu))
    t0 = time.perf_counter()
    s = Shell(a=a, b=cfg["plate"]["width"], stack=[0.0], plyt=h, laminaprop=(E, E, nu, G, G, G), rho=rho,
              m=m, n=n, model="plate_clpt_donnell")
    kC = s.calc_kC()
    if rotary_inertia:
        kM = s.calc_kM()
    else:  # Dowell's (and MODEL.md's) plate: translational inertia only, I0 = rho h, I1 = I2 = 0
        moments = np.zeros((s.nx, s.ny, 3))
        moments[..., 0] = rho * h
        kM = s.calc_kM(I_nxny=moments)
    t_asm = time.perf_counter() - t0
    count = [0]

    def unstable(lam):
        s.beta = lam * D / a ** 3
        kA = s.calc_kA()
        eigvals, _ = freq(kC + kA, kM, sparse_solver=True, silent=True)
        count[0] += 1
        w2 = -eigvals
        return bool(np.any(np.abs(np.imag(w2)) > 1e-9 * np.abs(w2)))

    lo, lam = None, start
    while not unstable(lam):
        lo, lam = lam, lam + step
    hi = lam
    while hi - lo > lam_tol:
        mid = 0.5 * (lo + hi)
        if unstable(mid):
            hi = mid
        else:
            lo = mid
    return {"lambda": 0.5 * (lo + hi), "solves": count[0], "seconds": time.perf_counter() - t0,
            "assembly_s": t_asm, "dofs": kC.shape[0], "m": m, "n": n, "rotary_inertia": rotary_inertia}


def part_b(ap, quick, report):
    reps = 1 if quick else 3
    res = {}
    cfg = R.load_config(str(DOWELL))
    an = cfg["analysis"]
    with limit_threads(1):
        s = R.assemble(cfg)
        t_np, r_np = tmin(lambda: R.critical_mach(s, float(an["mach_min"]), float(an["mach_max"])), reps)
    res["numpy_ref"] = {"lambda": r_np["critical_lambda"], "mach": r_np["critical_mach"], "solves": r_np["n_solves"],
                        "seconds": t_np, "basis": "10 x 1 sine"}
    sets = [f"analysis.tolerance={TOL}"]
    cli = ap.flutter(DOWELL, sets)
    st = ap.study_per_point(DOWELL, sets, "gpl.pattern", "X", 20 if quick else 60, reps)
    ip = ap.inprocess(DOWELL, sets, 5 if quick else 15)
    if ip:
        ip.pop("state_matrix", None)
    res["aeroplate"] = {"lambda": cli["critical_lambda"], "mach": cli["critical_mach"], "solves": cli["eigen_solves"],
                        "seconds_study": st["per_point"], "seconds_inprocess": ip and ip["search_seconds"][0],
                        "basis": "10 x 1 sine"}
    panels_runs = [(10, 6, False)] if quick else [(10, 6, False), (10, 8, False), (10, 6, True)]
    try:
        import importlib.metadata as md
        res["panels_version"] = md.version("panels")
        res["panels"] = []
        for m, n, ri in panels_runs:
            best = None
            for _ in range(reps if (m, n) == (10, 6) else 1):
                with limit_threads(1):
                    r = panels_critical(m, n, ri)
                best = r if best is None or r["seconds"] < best["seconds"] else best
            res["panels"].append(best)
    except Exception as e:  # noqa: BLE001 - reported as is
        res["panels_error"] = f"{type(e).__name__}: {e}"
    report["b"] = res

    out = [f"## (b) Isotropic square plate, no aerodynamic damping: Dowell's lambda_cr = {DOWELL_LAMBDA}\n",
           "`benches/compare/dowell.toml`: a = b = 0.3 m, h = 6 mm, epoxy, no patch, no damping. "
           "lambda_cr = zeta_cr a^3 / D. (The converged value of the Kirchhoff model is 512.651: "
           "aeroplate at 20/40/80 x 1 modes gives 512.6496, 512.6507, 512.6508.)\n",
           "| code | basis | lambda_cr | error vs 512.6 | eigen-solves | s / critical point | vs aeroplate (in-process) |",
           "|---|---|---|---|---|---|---|"]
    ref_t = res["aeroplate"]["seconds_inprocess"] or res["aeroplate"]["seconds_study"]

    def line(name, basis, lam, solves, secs):
        out.append(f"| {name} | {basis} | {lam:.4f} | {lam - DOWELL_LAMBDA:+.4f} ({(lam - DOWELL_LAMBDA) / DOWELL_LAMBDA:+.1e}) | "
                   f"{solves} | {secs:.4g} | {secs / ref_t:.0f}x |")
    a_ = res["aeroplate"]
    out.append(f"| aeroplate (in-process search) | {a_['basis']} | {a_['lambda']:.4f} | "
               f"{a_['lambda'] - DOWELL_LAMBDA:+.4f} ({(a_['lambda'] - DOWELL_LAMBDA) / DOWELL_LAMBDA:+.1e}) | "
               f"{a_['solves']} | {fmt(a_['seconds_inprocess'], '.4g')} | 1x |")
    out.append(f"| aeroplate (study, 1 thread, per point) | {a_['basis']} | {a_['lambda']:.4f} | | {a_['solves']} | "
               f"{a_['seconds_study']:.4g} | {a_['seconds_study'] / ref_t:.1f}x |")
    n_ = res["numpy_ref"]
    line("numpy_ref (grid 0.01 + bisection, 1 BLAS thread)", n_["basis"], n_["lambda"], n_["solves"], n_["seconds"])
    if "panels" in res:
        for p in res["panels"]:
            basis = (f"{p['m']} x {p['n']} Bardell (u, v, w: {p['dofs']} dofs), "
                     + ("with rotary inertia (panels' default kM)" if p["rotary_inertia"] else "I2 = 0"))
            line(f"panels {res['panels_version']} (beta sweep + bisection, 1 BLAS thread)", basis, p["lambda"], p["solves"],
                 p["seconds"])
        out.append("\npanels' time includes its assembly (" + ", ".join(
            f"{p['m']}x{p['n']}: {p['assembly_s']:.2f} s" for p in res["panels"])
            + "); each solve is `structsolve.freq` (ARPACK shift-invert, 25 eigenvalues) of the "
            "complex-free undamped problem, flutter = the first complex omega, as in panels' own test_aero.")
    else:
        out.append(f"\npanels could not be run: `{res['panels_error']}`")
    return "\n".join(out)


# ----------------------------------------------------------------- (c) eigen solves
def part_c(ap, quick, report):
    """faer vs numpy on the same matrices: numpy_ref's state matrices (unscaled, 1/s^2 entries up to ~1e8 to
    1e11) and aeroplate's own (time scaled by omega_1, entries O(1)-O(100)), N = 32, 100, 400."""
    sizes = [(8, 4), (10, 10), (20, 20)]
    reps = 2 if quick else 3
    rows = []
    with tempfile.TemporaryDirectory() as d:
        cases = []  # (label, N, modes, file, matrix)
        for mx, my in sizes:
            cfg = R.load_config(str(DEFAULT), [f"modes.x={mx}", f"modes.y={my}"])
            with limit_threads(1):
                A = np.ascontiguousarray(R.state_matrix(R.assemble(cfg), 3.0))
            f = Path(d) / f"numpy_ref_{mx}x{my}.bin"
            A.astype("<f8").tofile(f)
            cases.append(("numpy_ref", mx * my, f"{mx}x{my}", f, A))
            if ap.example is not None:
                g = Path(d) / f"aeroplate_{mx}x{my}.bin"
                run([str(ap.example), "dump", str(DEFAULT), str(g), "--set", f"modes.x={mx}", "--set",
                     f"modes.y={my}", "--mach", "3.0"])
                n = 2 * mx * my
                cases.append(("aeroplate", mx * my, f"{mx}x{my}", g, np.fromfile(g, dtype="<f8").reshape(n, n)))
        cases.sort(key=lambda c: (c[1], c[0] != "numpy_ref"))
        files = [c[3] for c in cases]
        # interleaved rounds (faer, then numpy 1 thread, then numpy default), min over rounds
        rounds = 1 if quick else 3
        faer_t = [float("inf")] * len(cases)
        ap_t = [float("inf")] * len(cases)
        np1 = [float("inf")] * len(cases)
        npd = [float("inf")] * len(cases)
        rust = None
        for k in range(rounds):
            rust = ap.eig(files, reps)
            for i, c in enumerate(cases):
                if rust:
                    faer_t[i] = min(faer_t[i], rust["faer_eigvals"][i]["seconds_min"])
                    ap_t[i] = min(ap_t[i], rust["faer_eigvals"][i]["aeroplate_seconds_min"])
                with limit_threads(1):
                    np1[i] = min(np1[i], numpy_eig_time(c[4], reps))
                if k == 0 and not quick:  # default threads: one round (oversubscribed, slow when loaded)
                    npd[i] = numpy_eig_time(c[4], reps)
        for i, (label, N, modes, f, A) in enumerate(cases):
            row = {"N": N, "modes": modes, "matrix": label, "state": A.shape[0], "numpy_1thread_s": np1[i],
                   "numpy_default_s": npd[i] if np.isfinite(npd[i]) else None,
                   "max_abs_entry": float(np.abs(A).max())}
            if rust:
                row["faer_s"] = faer_t[i]
                row["aeroplate_s"] = ap_t[i]
                ef = np.fromfile(str(f) + ".eig", dtype="<f8").reshape(-1, 2)
                ef = ef[:, 0] + 1j * ef[:, 1]
                en = np.linalg.eigvals(A)
                # each faer eigenvalue against its nearest numpy one, relative to the spectral radius
                dist = np.abs(ef[:, None] - en[None, :]).min(axis=1)
                row["max_rel_diff"] = float(dist.max() / np.abs(en).max())
            rows.append(row)
    report["c"] = rows
    out = ["## (c) One dense eigenvalues-only solve of the same state matrices (paper plate, patch, Ma = 3)\n",
           "Each matrix is solved by both libraries: numpy_ref's state matrix (physical time, as numpy_ref "
           "solves it) and aeroplate's (time scaled by omega_1, as aeroplate solves it). numpy.linalg.eigvals "
           "is LAPACK dgeev (balances the matrix first); faer 0.24's `evd_real` (aeroplate::eigen::faer_eigen, "
           "no vectors, `Par::Seq`) has no balancing step. aeroplate's own eigenvalues-only solve "
           "(aeroplate::eigen::real_eigen) is crate::hqr (Hessenberg + vector-free Francis QR) up to a "
           "100 x 100 state matrix and faer above, so it equals faer's from N = 100 on.\n",
           "| N (modes) | matrix (max abs entry) | state | numpy eigvals, 1 thread | numpy eigvals, default threads "
           "| faer (sequential) | faer / numpy (1 thread) | faer / numpy (default) | aeroplate real_eigen "
           "| aeroplate / numpy (1 thread) "
           "| max abs(lambda_faer - lambda_numpy) / max abs(lambda) |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        fs = r.get("faer_s")
        out.append(f"| {r['N']} ({r['modes']}) | {r['matrix']} ({r['max_abs_entry']:.1e}) | {r['state']} x {r['state']} | "
                   f"{r['numpy_1thread_s'] * 1e3:.3f} ms | "
                   f"{fmt(r['numpy_default_s'] and r['numpy_default_s'] * 1e3, '.3f')} ms | "
                   f"{fmt(fs and fs * 1e3, '.3f')} ms | {fmt(fs and fs / r['numpy_1thread_s'], '.2f')} | "
                   f"{fmt(fs and r['numpy_default_s'] and fs / r['numpy_default_s'], '.2f')} | "
                   f"{fmt(r.get('aeroplate_s') and r['aeroplate_s'] * 1e3, '.3f')} ms | "
                   f"{fmt(r.get('aeroplate_s') and r['aeroplate_s'] / r['numpy_1thread_s'], '.2f')} | "
                   f"{fmt(r.get('max_rel_diff'), '.1e')} |")
    return "\n".join(out)


# ----------------------------------------------------------------- targets
def targets(report):
    """The targets, judged on this run's numbers."""
    out = ["## Targets, on this run\n", "| target | measured | met? |", "|---|---|---|"]

    def verdict(ok):
        return "yes" if ok else "**no**"
    a = report.get("a")
    if a and all("speedup_inprocess" in r["ratios"] for r in a):
        sp = {r["pattern"]: r["ratios"]["speedup_inprocess"] for r in a}
        st = {r["pattern"]: r["ratios"]["speedup_study"] for r in a}
        out.append("| one critical Mach of the 8 x 4 plate >= 100x faster than numpy_ref, same answer at 1e-6 | "
                   + ", ".join(f"{k}: {v:.0f}x in-process ({st[k]:.0f}x end-to-end study)" for k, v in sp.items())
                   + "; |Ma_numpy - Ma_aeroplate| = " + ", ".join(f"{r['diff']:.1e}" for r in a)
                   + f" | {verdict(min(sp.values()) >= 100)} |")
        for key, what in (("search_over_faer_dense", "one faer dense solve"),
                          ("search_over_aeroplate_dense", "one aeroplate dense solve (hqr)")):
            dd = {r["pattern"]: r["ratios"][key] for r in a}
            out.append(f"| search <= 15 dense solves' worth (search time / {what} of the same 64 x 64 model) | "
                       + ", ".join(f"{k}: {v:.1f}" for k, v in dd.items()) + f" | {verdict(max(dd.values()) <= 15)} |")
    c = report.get("c")
    if c and all("faer_s" in r for r in c):
        for label in ("numpy_ref", "aeroplate"):
            cc = [r for r in c if r["matrix"] == label]
            if not cc:
                continue
            rat = [r["faer_s"] / r["numpy_1thread_s"] for r in cc]
            out.append(f"| faer's dense eigvals within 1.5x of numpy's LAPACK (1 BLAS thread, faer sequential), "
                       f"N = 32, 100, 400, on {label}'s state matrices | "
                       + ", ".join(f"N={r['N']}: {x:.2f}" for r, x in zip(cc, rat)) + f" | {verdict(max(rat) <= 1.5)} |")
            if all(r.get("aeroplate_s") for r in cc):
                rat = [r["aeroplate_s"] / r["numpy_1thread_s"] for r in cc]
                out.append(f"| aeroplate's dense eigvals (real_eigen: hqr up to a 100 x 100 state matrix, faer above) within 1.5x of "
                           f"numpy's LAPACK, on {label}'s state matrices | "
                           + ", ".join(f"N={r['N']}: {x:.2f}" for r, x in zip(cc, rat))
                           + f" | {verdict(max(rat) <= 1.5)} |")
    b = report.get("b")
    if b:
        vals = [("aeroplate", b["aeroplate"]["lambda"]), ("numpy_ref", b["numpy_ref"]["lambda"])]
        vals += [(f"panels {p['m']}x{p['n']}{' +rot. inertia' if p['rotary_inertia'] else ''}", p["lambda"])
                 for p in b.get("panels", [])]
        ok = all(abs(v - DOWELL_LAMBDA) / DOWELL_LAMBDA < 2e-4 for n, v in vals if "rot." not in n)
        out.append("| panels, numpy_ref, aeroplate agree with lambda_cr = 512.6 (isotropic, no damping) | "
                   + ", ".join(f"{n}: {v:.3f}" for n, v in vals)
                   + ("" if "panels" in b else f"; panels: {b.get('panels_error')}") + f" | {verdict(ok and 'panels' in b)}"
                   + (" (within 2e-4; panels' default rotary inertia moves it by -1e-3)" if ok else "") + " |")
    return "\n".join(out)


# ----------------------------------------------------------------- main
def find_exe(explicit, rel):
    p = Path(explicit) if explicit else ROOT / rel
    return p if p.is_file() and os.access(p, os.X_OK) else None


def main(argv):
    ap_ = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap_.add_argument("--quick", action="store_true", help="fewer repetitions (under a minute)")
    ap_.add_argument("--aeroplate", help="path of the aeroplate binary (default target/release/aeroplate)")
    ap_.add_argument("--example", help="path of eig_compare (default target/release/examples/eig_compare)")
    ap_.add_argument("--json", help="also write the raw numbers to this file")
    ap_.add_argument("--markdown", help="also write the report to this file")
    ap_.add_argument("--only", default="abc", help="parts to run, e.g. 'ac'")
    args = ap_.parse_args(argv)

    exe = find_exe(args.aeroplate, "target/release/aeroplate")
    if exe is None:
        print("target/release/aeroplate not found: run `cargo build --release -p aeroplate-cli` first", file=sys.stderr)
        return 2
    example = find_exe(args.example, "target/release/examples/eig_compare")
    if example is None:
        print("warning: target/release/examples/eig_compare not found (`cargo build --release --example eig_compare`):"
              " in-process aeroplate timings and faer's eigen solve are skipped", file=sys.stderr)
    ap = Aeroplate(exe, example)

    t_start = time.perf_counter()
    report = {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "quick": args.quick}
    try:
        cpu = next((ln.split(":", 1)[1].strip() for ln in open("/proc/cpuinfo") if ln.startswith("model name")), "?")
    except OSError:
        cpu = platform.processor()
    load0 = os.getloadavg()
    import scipy
    report["machine"] = {"cpu": cpu, "cores": os.cpu_count(), "python": platform.python_version(),
                         "numpy": np.__version__, "scipy": scipy.__version__, "load_before": load0}
    report["blas"] = blas_info()
    try:
        report["aeroplate_version"] = run([str(exe), "--version"]).strip()
    except RuntimeError:
        report["aeroplate_version"] = "?"

    try:
        report["git"] = run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"]).strip()
    except (RuntimeError, OSError):
        report["git"] = "?"
    try:
        dirty = run(["git", "-C", str(ROOT), "status", "--porcelain", "--", "crates", "Cargo.toml", "Cargo.lock"])
        report["dirty_files"] = len([ln for ln in dirty.splitlines() if ln.strip()])
    except (RuntimeError, OSError):
        report["dirty_files"] = None
    report["binaries"] = {str(p.relative_to(ROOT)) if p.is_relative_to(ROOT) else str(p):
                          time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(p.stat().st_mtime))
                          for p in (exe, example) if p is not None}

    sections = []
    if "a" in args.only:
        sections.append(part_a(ap, args.quick, report))
    if "b" in args.only:
        sections.append(part_b(ap, args.quick, report))
    if "c" in args.only:
        sections.append(part_c(ap, args.quick, report))
    sections.append(targets(report))
    report["load_after"] = os.getloadavg()
    report["wall_seconds"] = time.perf_counter() - t_start

    b = report["blas"]
    pools = b["threadpools"] if isinstance(b["threadpools"], str) else "; ".join(
        f"{p['internal_api']} {p['version']} {p['architecture']} ({p['num_threads']} threads)" for p in b["threadpools"])
    head = [f"# aeroplate vs numpy_ref vs panels: {report['date']}{' (--quick)' if args.quick else ''}\n",
            f"- machine: {cpu}, {os.cpu_count()} cores, shared (load average {load0[0]:.2f} before, "
            f"{report['load_after'][0]:.2f} after); times are minima over repetitions",
            f"- python {report['machine']['python']}, numpy {np.__version__}, scipy {scipy.__version__}, "
            f"{report['aeroplate_version']} (checkout {report['git']}, {report['dirty_files']} uncommitted "
            "files under crates/ at the time of the run; binaries built "
            + ", ".join(f"{k} {v}" for k, v in report["binaries"].items()) + f"); BLAS: {pools}",
            f"- OPENBLAS_CORETYPE={b['OPENBLAS_CORETYPE']!r}, OPENBLAS_L2_SIZE={b['OPENBLAS_L2_SIZE']!r} in this run",
            f"- whole run: {report['wall_seconds']:.0f} s", ""]
    text = "\n".join(head) + "\n" + "\n\n".join(sections) + "\n"
    print(text)
    if args.markdown:
        Path(args.markdown).write_text(text)
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=2, default=str))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
