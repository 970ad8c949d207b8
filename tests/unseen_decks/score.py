#!/usr/bin/env python3
"""Score `nrev fem modes` on real decks it was not developed on: the SOL 103/110/145/200 decks
of pyNastran's repository that come with the .f06 Nastran wrote for them (the eight decks of
`../shared/data/nastran-real/` excluded). Nothing of pyNastran is in this repository: pass a
checkout of it (the README names the commit used).

    python3 tests/unseen_decks/score.py --pynastran DIR --nrev target/release/nrev

Rule (as for `../shared/data/nastran-real/`): modes below 0.1 Hz skipped on both sides, the
first (at most 20) elastic modes compared in order; a mode within 2 % of Nastran's matches.
"""
import argparse, json, os, subprocess, sys, tempfile

CASES = [
    "pyNastran/bdf/cards/aero/examples/mloads/case1/ha144ds",
    "pyNastran/bdf/cards/aero/examples/mloads/case2/ha144ds",
    "models/bugs/msc_dscmcol/goland_final_test",
    "models/transfer_function/actuator_tf_modeling",
    "models/aero/2_mode_flutter/0012_flutter",
    "models/aero/bah_plane/bah_plane",
    "models/aero/bah_plane/bah_plane_qhh",
    "models/aero/monpnt3/BAH_Plane_cont_gust_LINE5000000_10FREQs",
    "docs/pyNastran_in_MATLAB_example/BAH_Plane",
]


def f06_frequencies(path):
    """The CYCLES column of the first REAL EIGENVALUES table."""
    lines = open(path, errors="replace").read().splitlines()
    for i, line in enumerate(lines):
        if "R E A L   E I G E N V A L U E S" in line:
            out = []
            for row in lines[i + 1:]:
                t = row.split()
                if len(t) >= 7 and t[0].isdigit() and t[1].isdigit():
                    out.append(float(t[4]))
                elif out and ("PAGE" in row or row.startswith("1")):
                    break
            return out
    raise SystemExit(f"{path}: no REAL EIGENVALUES table")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pynastran", required=True)
    ap.add_argument("--nrev", required=True)
    a = ap.parse_args()
    solved = within = 0
    with tempfile.TemporaryDirectory() as work:
        for case in CASES:
            stem = os.path.join(a.pynastran, case)
            deck = next(p for p in (stem + ".bdf", stem + ".dat") if os.path.exists(p))
            ref = [f for f in f06_frequencies(stem + ".f06") if f >= 0.1][:20]
            r = subprocess.run([a.nrev, "fem", "modes", deck, "--json", "--no-cache"],
                               capture_output=True, text=True, cwd=work)
            ours = [f for f in json.loads(r.stdout)["frequencies_hz"] if f >= 0.1] if r.returncode == 0 else []
            errors = [100 * (x - y) / y for x, y in zip(ours, ref)]
            worst = max((abs(e) for e in errors), default=float("nan"))
            solved += r.returncode == 0
            within += r.returncode == 0 and bool(errors) and worst <= 2.0
            why = r.stderr.strip().splitlines()[-1] if r.returncode else ""
            print(f"{case}: exit {r.returncode}, {len(errors)} modes compared, max error {worst:.4f} % {why}")
    print(f"{solved} of {len(CASES)} read and solved, {within} of {len(CASES)} within 2 %")


if __name__ == "__main__":
    sys.exit(main())
