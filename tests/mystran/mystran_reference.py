#!/usr/bin/env python3
"""Run MYSTRAN on the validation decks and write decks/mystran_reference.json.

usage: python3 mystran/mystran_reference.py [DECK_NAME ...]

Without names it runs every deck listed in DECKS (the default airframe alone takes about
15 minutes and 18.6 GB of memory). With names it re-runs only those and
keeps the other entries of an existing mystran_reference.json. Each entry:

  {"deck": "decks/NAME.bdf", "frequencies_hz": [...], "analytic_hz": [...] | {...} | null,
   "mystran_commit": "...", "command": "mystran/run_mystran.sh decks/NAME.bdf",
   "wall_time_s": ..., "max_rss_mb": ..., "mystran_total_mass_kg": ... (airframes only)}

MYSTRAN is found as in mystran/run_mystran.sh (env MYSTRAN); its commit is read from
MYSTRAN_COMMIT (default: the commit documented in mystran/MYSTRAN.md).
"""
import json
import os
import re
import subprocess
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
DECKS = [
    "rod_fixed_free",
    "cantilever_cbar",
    "free_free_cbar",
    "ss_plate_cquad4",
    "ss_plate_ctria3",
    "solid_cantilever_chexa",
    "mixed_constrained",
    "example_airframe_small",
    "example_airframe_8k",
    "example_airframe",
]
# decks whose total mass MYSTRAN is asked for (PARAM GRDPNT; slow on big models)
WITH_MASS = {"example_airframe_small", "mixed_constrained"}
MYSTRAN_COMMIT = os.environ.get("MYSTRAN_COMMIT", "77d970d543961f549b168a9e2431fd30572331eb")
OUT = os.path.join(ROOT, "decks", "mystran_reference.json")


def run(name):
    deck = f"decks/{name}.bdf"
    cmd = ["mystran/run_mystran.sh", deck]
    if name in WITH_MASS:
        cmd.append("--mass")
    timed = ["/usr/bin/time", "-v"] + cmd
    p = subprocess.run(timed, cwd=ROOT, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{deck}: MYSTRAN run failed:\n{p.stderr}")
    freqs = [float(x) for x in p.stdout.split()]
    wall = float(re.search(r"mystran wall time: ([\d.]+) s", p.stderr).group(1))
    rss_kb = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stderr).group(1))
    entry = {
        "deck": deck,
        "frequencies_hz": freqs,
        "mystran_commit": MYSTRAN_COMMIT,
        "command": " ".join(cmd),
        "wall_time_s": wall,
        "max_rss_mb": round(rss_kb / 1024.0, 1),
    }
    m = re.search(r"mystran total mass: ([-+\d.Ee]+) kg", p.stderr)
    if m:
        entry["mystran_total_mass_kg"] = float(m.group(1))
    return entry


def main():
    names = sys.argv[1:] or DECKS
    with open(os.path.join(ROOT, "decks", "analytic.json")) as f:
        analytic = json.load(f)
    existing = {}
    if sys.argv[1:] and os.path.exists(OUT):
        with open(OUT) as f:
            existing = {e["deck"]: e for e in json.load(f)}
    for name in names:
        entry = run(name)
        entry["analytic_hz"] = analytic.get(name)
        existing[entry["deck"]] = entry
        print(f"{name}: {len(entry['frequencies_hz'])} modes, {entry['wall_time_s']:.1f} s, "
              f"{entry['max_rss_mb']:.0f} MB", file=sys.stderr)
    order = {f"decks/{n}.bdf": i for i, n in enumerate(DECKS)}
    entries = sorted(existing.values(), key=lambda e: (order.get(e["deck"], len(order)), e["deck"]))
    with open(OUT, "w") as f:
        json.dump(entries, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
