#!/usr/bin/env python3
"""nrev's elastic frequencies on the real decks of ../shared/data/nastran-real against Nastran's
(reference.json), for one or more nrev binaries side by side (issue 18, shell accuracy).

usage: python3 tests/shells/real_decks.py LABEL=NREV [LABEL=NREV ...] [--data DIR]

Comparison rule of the data folder's README: modes below 0.1 Hz skipped on both sides, the
elastic modes compared in order, at most 20, inside the case's compare_min_hz..compare_max_hz.
A deck whose own request fails in the eigen solver is also run with --max-hz 16 (as
tests/cli/decks.rs does for pyn_trncomp12_composite). Prints one line per case and binary:
modes compared, max |error| %, modes within 2 %. Standard library only.
"""
import argparse
import json
import os
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.normpath(os.path.join(HERE, "..", "..", "..", "shared", "data", "nastran-real"))


def modes(nrev, deck, extra):
    out = subprocess.run([nrev, "fem", "modes", deck, "--json", "--no-cache", *extra], capture_output=True, text=True)
    if out.returncode != 0:
        return None, out.stderr.strip().splitlines()[-1] if out.stderr.strip() else f"exit {out.returncode}"
    return json.loads(out.stdout)["frequencies_hz"], None


def compare(ours, theirs, lo, hi):
    keep = lambda f: f >= 0.1 and lo <= f <= hi
    a = [f for f in ours if keep(f)]
    b = [f for f in theirs if keep(f)]
    n = min(len(a), len(b), 20)
    errs = [100 * (a[i] - b[i]) / b[i] for i in range(n)]
    return errs


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binaries", nargs="+", help="LABEL=PATH")
    ap.add_argument("--data", default=DATA)
    a = ap.parse_args()
    bins = [b.split("=", 1) for b in a.binaries]
    cases = json.load(open(os.path.join(a.data, "reference.json")))
    for c in cases:
        deck = os.path.join(a.data, c["deck"])
        lo, hi = c.get("compare_min_hz", 0.0), c.get("compare_max_hz", float("inf"))
        for extra in ([], ["--max-hz", "16"]):
            if extra and c["case"] != "pyn_trncomp12_composite":
                continue
            for label, nrev in bins:
                f, err = modes(nrev, deck, extra)
                name = c["case"] + (" " + " ".join(extra) if extra else "")
                if f is None:
                    print(f"{name:45s} {label:8s} failed: {err}")
                    continue
                e = compare(f, c["frequencies_hz"], lo, hi)
                worst = max((abs(x) for x in e), default=0.0)
                within = sum(abs(x) <= 2.0 for x in e)
                print(f"{name:45s} {label:8s} n={len(e):2d} max|err|={worst:6.2f} %  within 2 %: {within:2d}  "
                      + " ".join(f"{x:+.1f}" for x in e))


if __name__ == "__main__":
    main()
