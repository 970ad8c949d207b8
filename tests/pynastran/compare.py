"""Compares the JSON of nrev's reader (tests/nastran_dump.rs) with check.py's pyNastran
JSON of the same deck, to 1e-9. Usage: compare.py OURS.json THEIRS.json DECK"""
import json, math, sys
ours, theirs = (json.load(open(p)) for p in sys.argv[1:3])
diffs = []
def cmp(a, b, path):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                diffs.append(f"{path}/{k}: only in {'ours' if k in a else 'pyNastran'}")
            else:
                cmp(a[k], b[k], f"{path}/{k}")
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            diffs.append(f"{path}: length {len(a)} != {len(b)}")
        for i, (x, y) in enumerate(zip(a, b)):
            cmp(x, y, f"{path}[{i}]")
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        if not math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-9):
            diffs.append(f"{path}: {a} != {b}")
    elif a != b:
        diffs.append(f"{path}: {a!r} != {b!r}")
cmp(ours, theirs, "")
n = sum(len(v) if isinstance(v, dict) else 1 for v in ours.values())
if diffs:
    print(f"{sys.argv[3]}: {len(diffs)} differences")
    for d in diffs[:20]:
        print("  ", d)
    sys.exit(1)
print(f"{sys.argv[3].rsplit('/', 1)[-1]}: identical ({n} entries)")
