#!/usr/bin/env python3
"""Compare nrev's elastic modes on the shell decks with MYSTRAN's (issue 18, shell accuracy).

usage: python3 tests/shells/compare.py DECK_DIR NAME [NAME ...] [--nrev PATH] [--mystran]
                                       [--ref NAME] [--n 20]

Runs `nrev fem modes DECK --json --no-cache` on each deck; with --mystran also
tests/mystran/run_mystran.sh (results cached in tests/shells/mystran_shells.json, keyed by
deck name and the deck's sha256, so a changed deck is re-run). Modes below 0.1 Hz are
rigid-body modes and skipped; the first --n elastic modes are compared in order. --ref NAME
compares every deck with deck NAME's MYSTRAN modes (e.g. a refined mesh) instead of its own.
"""
import argparse
import hashlib
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
CACHE = os.path.join(HERE, "mystran_shells.json")


def elastic(freqs, n):
    return [f for f in freqs if f > 0.1][:n]


def run_nrev(nrev, path, extra):
    out = subprocess.run([nrev, "fem", "modes", path, "--json", "--no-cache", *extra], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"nrev failed on {path}: {out.stderr[-2000:]}")
    return json.loads(out.stdout)["frequencies_hz"]


def run_mystran(path, cache):
    key = os.path.basename(path)[:-4]
    digest = hashlib.sha256(open(path, "rb").read()).hexdigest()
    hit = cache.get(key)
    if hit and hit["sha256"] == digest:
        return hit["frequencies_hz"]
    out = subprocess.run([os.path.join(HERE, "..", "mystran", "run_mystran.sh"), path], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"MYSTRAN failed on {path}: {out.stderr[-2000:]}")
    freqs = [float(x) for x in out.stdout.split()]
    cache[key] = {"sha256": digest, "frequencies_hz": freqs, "stderr": out.stderr.strip().splitlines()[-1]}
    with open(CACHE, "w") as f:
        json.dump(cache, f, indent=1, sort_keys=True)
    return freqs


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("names", nargs="+")
    ap.add_argument("--nrev", default="nrev")
    ap.add_argument("--mystran", action="store_true")
    ap.add_argument("--ref")
    ap.add_argument("--n", type=int, default=20)
    ap.add_argument("--nrev-arg", action="append", default=[])
    a = ap.parse_args()
    cache = json.load(open(CACHE)) if os.path.exists(CACHE) else {}
    ref = None
    if a.ref:
        ref = elastic(run_mystran(os.path.join(a.dir, a.ref + ".bdf"), cache), a.n)
    for name in a.names:
        path = os.path.join(a.dir, name + ".bdf")
        ours = elastic(run_nrev(a.nrev, path, a.nrev_arg), a.n)
        theirs = ref if ref else elastic(run_mystran(path, cache), a.n) if a.mystran else None
        print(f"{name}: nrev " + " ".join(f"{f:.3f}" for f in ours))
        if theirs:
            print(f"{'':{len(name)}}  ref  " + " ".join(f"{f:.3f}" for f in theirs))
            d = [100 * (x - y) / y for x, y in zip(ours, theirs)]
            print(f"{'':{len(name)}}  diff% " + " ".join(f"{x:+.2f}" for x in d)
                  + f"   max |d| {max(abs(x) for x in d):.2f} %")


if __name__ == "__main__":
    main()
