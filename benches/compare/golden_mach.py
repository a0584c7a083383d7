#!/usr/bin/env python3
"""Check that the critical Mach numbers of the golden cases did not move.

    cargo build --release -p aeroplate-cli
    python3 benches/compare/golden_mach.py [--tolerance 1e-6]

Runs every case of tests/golden/cases.txt with target/release/aeroplate and
compares, field by field, every number stored under a key `critical_mach`,
`extrapolated` or `critical_lambda` (at any depth: flutter results, study
rows, convergence sequences) with tests/golden/NAME.json, relative to the
golden value. The golden test itself compares bit for bit and fails on any
change of the search (its last digits and its `eigen_solves` counts); this
script checks what must not change. Exit status 1 if any difference exceeds
the tolerance; the report lists the largest differences.
"""
from __future__ import annotations

import argparse
import json
import shlex
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent
KEYS = ("critical_mach", "extrapolated", "critical_lambda")


def documents(text):
    """The JSON documents of a CLI output: one document, or one per line."""
    try:
        return [json.loads(text)]
    except json.JSONDecodeError:
        return [json.loads(line) for line in text.splitlines() if line.strip()]


def numbers(doc, path=""):
    """(path, value) of every number under one of KEYS."""
    if isinstance(doc, dict):
        for k, v in doc.items():
            p = f"{path}.{k}"
            if k in KEYS and isinstance(v, (int, float)) and not isinstance(v, bool):
                yield p, float(v)
            else:
                yield from numbers(v, p)
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from numbers(v, f"{path}[{i}]")


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--tolerance", type=float, default=1e-6)
    ap.add_argument("--aeroplate", default=str(ROOT / "target/release/aeroplate"))
    args = ap.parse_args(argv)
    rows, worst = [], (0.0, "")
    per_key = {k: (0.0, "") for k in KEYS}
    for line in (ROOT / "tests/golden/cases.txt").read_text().splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        name, cmd = (s.strip() for s in line.split("|", 1))
        gold = dict(p for i, d in enumerate(documents((ROOT / f"tests/golden/{name}.json").read_text()))
                    for p in numbers(d, f"[{i}]"))
        if not gold:
            continue
        out = subprocess.run([args.aeroplate] + shlex.split(cmd), capture_output=True, text=True, cwd=ROOT)
        if out.returncode != 0:
            print(f"{name}: exit {out.returncode}: {out.stderr.strip()[:300]}")
            return 1
        new = dict(p for i, d in enumerate(documents(out.stdout)) for p in numbers(d, f"[{i}]"))
        if set(new) != set(gold):
            print(f"{name}: fields differ: missing {sorted(set(gold) - set(new))}, new {sorted(set(new) - set(gold))}")
            return 1
        case_worst = (0.0, "")
        for p, g in gold.items():
            d = abs(new[p] - g) / max(abs(g), 1e-300)
            case_worst = max(case_worst, (d, p))
            key = p.rsplit(".", 1)[-1]
            per_key[key] = max(per_key[key], (d, f"{name}{p}"))
        worst = max(worst, (case_worst[0], f"{name}{case_worst[1]}"))
        rows.append((name, len(gold), case_worst))
    for name, n, (d, p) in rows:
        print(f"{name:24s} {n:3d} values, max relative difference {d:.2e} ({p})")
    for k, (d, p) in per_key.items():
        print(f"max relative difference of {k}: {d:.2e} ({p})")
    print(f"max relative difference over all golden cases: {worst[0]:.2e} ({worst[1]}); tolerance {args.tolerance:g}")
    return 0 if worst[0] <= args.tolerance else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
