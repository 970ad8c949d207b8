#!/usr/bin/env python3
"""Shell frequency benchmarks for one or more nrev binaries side by side (issue 18).

usage: python3 tests/shells/benchmarks.py DECK_DIR LABEL=NREV [LABEL=NREV ...] [--only PREFIX]

Writes the decks of make_shell_decks.py into DECK_DIR (if missing), runs `nrev fem modes` on
each, and prints per deck and binary the elastic frequencies (above 0.1 Hz) and their error:
- plate_*: clamped square plate against Leissa's Kirchhoff values (Leissa, A. W. (1969),
  Vibration of Plates, NASA SP-160, Table 4.23: lambda = omega a^2 sqrt(rho t / D) =
  35.985, 73.394, 73.394, 108.22, 131.58, 132.20; t/a = 0.01 makes shear deformation < 0.5 %).
- strip_*, cyl_*, fuse_*: the coarse meshes (r1, r2) against the r4 mesh of the same binary
  and of the last binary given (a refined-mesh reference, as the issue asks).
Standard library only; shares no code with nrev.
"""
import argparse
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import make_shell_decks  # noqa: E402

LEISSA = [35.985, 73.394, 73.394, 108.22, 131.58, 132.20]


def leissa_hz():
    e, nu, rho, t, a = make_shell_decks.E_PA, make_shell_decks.NU, make_shell_decks.RHO, 0.01, 1.0
    d = e * t**3 / (12 * (1 - nu * nu))
    return [lam / (2 * math.pi * a * a) * math.sqrt(d / (rho * t)) for lam in LEISSA]


def elastic(nrev, path, n):
    out = subprocess.run([nrev, "fem", "modes", path, "--json", "--no-cache"], capture_output=True, text=True)
    if out.returncode != 0:
        print(f"{os.path.basename(path)}: {nrev} failed: {out.stderr.strip().splitlines()[-1]}")
        return None
    return [f for f in json.loads(out.stdout)["frequencies_hz"] if f > 0.1][:n]


def line(name, label, ours, ref):
    if ours is None or ref is None:
        print(f"{name:18s} {label:7s} (no result)")
        return None
    d = [100 * (x - y) / y for x, y in zip(ours, ref)]
    worst = max(abs(x) for x in d)
    print(f"{name:18s} {label:7s} max|err| {worst:6.2f} %  " + " ".join(f"{x:+.2f}" for x in d))
    return worst


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("binaries", nargs="+")
    ap.add_argument("--only", default="")
    a = ap.parse_args()
    bins = [b.split("=", 1) for b in a.binaries]
    decks = make_shell_decks.all_decks()
    os.makedirs(a.dir, exist_ok=True)
    for name, text in decks.items():
        path = os.path.join(a.dir, name + ".bdf")
        if not os.path.exists(path):
            with open(path, "w") as f:
                f.write(text())
    path = lambda name: os.path.join(a.dir, name + ".bdf")
    names = [n for n in decks if n.startswith(a.only)]
    exact = leissa_hz()
    for name in (n for n in names if n.startswith("plate_")):
        for label, nrev in bins:
            line(name, label, elastic(nrev, path(name), 6), exact)
    families = sorted({n.rsplit("_r", 1)[0] for n in names if not n.startswith("plate_")})
    for fam in families:
        refs = {label: elastic(nrev, path(f"{fam}_r4"), 20) for label, nrev in bins}
        last = bins[-1][0]
        for r in (1, 2):
            for label, nrev in bins:
                ours = elastic(nrev, path(f"{fam}_r{r}"), 20)
                line(f"{fam}_r{r}", label, ours, refs[last])
        for label, _ in bins[:-1]:
            line(f"{fam}_r4", label, refs[label], refs[last])
        if refs[last]:
            print(f"{fam}_r4 reference ({last}): " + " ".join(f"{f:.3f}" for f in refs[last]))


if __name__ == "__main__":
    main()
