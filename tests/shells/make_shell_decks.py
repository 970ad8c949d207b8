#!/usr/bin/env python3
"""Coarse curved-shell decks with frames (issue 18, shell accuracy), at refinement levels.

Writes complete SOL 103 decks (NASTRAN small-field, SI) that nrev and MYSTRAN both read:

- strip_<kind>_r<R>: cantilever strip L = 1 m, b = 0.125 m, t = 5 mm, 8R x R CQUAD4 (kind
  `plate`), clamped at x = 0; its first out-of-plane and in-plane bending modes have
  Euler-Bernoulli references (b/L small, D b for the plate modes). `framed`: the same strip
  with a CBAR along its free long edge in the plate plane (in-plane bending of the bar meets
  the shell's drilling rotation).
- cyl_<frames>_r<R>: free-free cylinder R = 1 m, L = 4 m, t = 2 mm, 24R around x 8R along,
  with or without CBAR ring frames in the skin plane every 0.5 m (two elements per bay at R = 1).
- plate_<elem>_n<N>: clamped square plate a = 1 m, t = 10 mm, N x N CQUAD4 (`q4`), CQUADR
  (`qr`) or 2 N^2 CTRIA3 (`t3`); Leissa's frequencies are the reference (benchmarks.py).
- fuse_r<R>: helicopter-like fuselage: the same skin (R = 1 m, L = 6 m, 24R skin nodes per
  ring, 12 bays of 2R elements), CBAR frames every bay in the skin plane, a floor of CQUAD4
  at z = -0.5 m sharing the skin nodes at 120 and 240 degrees, free-free. Where a frame
  crosses the floor edge its in-plane force enters the floor membrane at one node: the deck
  has no mesh-converged limit (README, shell benchmarks).
- fusebeam_r<R>: the same with a CBAR floor beam across the floor at every frame station,
  which removes that point junction.

R = 1, 2, 4, 8 refine every element R times in both directions; frames stay at the coarse
stations, split into R bars per coarse bar. Shares no code with nrev (standard library only).

usage: python3 tests/shells/make_shell_decks.py OUT_DIR [NAME ...]
"""
import math
import os
import sys

E_PA, NU, RHO = 71.0e9, 0.33, 2800.0


def fmt_real(x):
    if x == 0.0:
        return "0."
    for p in range(8, 0, -1):
        s = f"{x:.{p}g}"
        if "e" in s:
            mant, exp = s.split("e")
            if "." not in mant:
                mant += "."
            e = int(exp)
            s = f"{mant}{'+' if e >= 0 else '-'}{abs(e)}"
        elif "." not in s:
            s += "."
        if s.startswith("0."):
            s = s[1:]
        elif s.startswith("-0."):
            s = "-" + s[2:]
        if len(s) <= 8:
            return s
    raise ValueError(x)


def card(name, *fields):
    fs = ["" if f is None else fmt_real(f) if isinstance(f, float) else str(f) for f in fields]
    lines = [(f"{name:<8s}" + "".join(f"{f:<8s}" for f in fs[:8])).rstrip()]
    rest = fs[8:]
    while rest:
        chunk, rest = rest[:8], rest[8:]
        lines.append(("        " + "".join(f"{f:<8s}" for f in chunk)).rstrip())
    return "\n".join(lines)


def deck(title, bulk, spc=None):
    out = [f"$ {title}", "SOL 103", "CEND", f"TITLE = {title}", "METHOD = 1"]
    if spc:
        out.append("SPC = 1")
    out.append("BEGIN BULK")
    out += bulk
    out.append("ENDDATA")
    return "\n".join(out) + "\n"


class Mesh:
    def __init__(self):
        self.grids = {}  # id -> (x, y, z)
        self.cards = []

    def grid(self, gid, x, y, z):
        self.grids[gid] = tuple(0.0 if abs(c) < 1e-12 else c for c in (x, y, z))

    def bulk(self):
        # MYSTRAN (issue 150 at the pinned commit) needs GRID cards in ascending id order.
        g = [card("GRID", i, None, *map(float, self.grids[i])) for i in sorted(self.grids)]
        return g + self.cards


MAT = card("MAT1", 1, E_PA, None, NU, RHO)


def strip(kind, r):
    length, width, t = 1.0, 0.125, 0.005
    nx, ny = 8 * r, r
    m = Mesh()
    gid = lambda i, j: 1 + i + (nx + 1) * j
    for j in range(ny + 1):
        for i in range(nx + 1):
            m.grid(gid(i, j), length * i / nx, width * j / ny, 0.0)
    e = 0
    for j in range(ny):
        for i in range(nx):
            e += 1
            m.cards.append(card("CQUAD4", e, 1, gid(i, j), gid(i + 1, j), gid(i + 1, j + 1), gid(i, j + 1)))
    m.cards += [card("PSHELL", 1, 1, t, 1, None, 1), MAT]
    if kind == "framed":
        # 20 x 20 mm bar along the edge y = b, in the plate plane, v = +z.
        a, i_ = 0.02 * 0.02, 0.02**4 / 12
        for i in range(nx):
            m.cards.append(card("CBAR", 1000 + i, 2, gid(i, ny), gid(i + 1, ny), 0.0, 0.0, 1.0))
        m.cards.append(card("PBAR", 2, 1, a, i_, i_, 0.141 * 0.02**4))
    m.cards += [card("SPC1", 1, 123456, gid(0, j)) for j in range(ny + 1)]
    m.cards.append(card("EIGRL", 1, None, None, 8))
    return deck(f"cantilever strip {kind} r{r}", m.bulk(), spc=True)


def plate(elem, n):
    a, t = 1.0, 0.01
    m = Mesh()
    gid = lambda i, j: 1 + i + (n + 1) * j
    for j in range(n + 1):
        for i in range(n + 1):
            m.grid(gid(i, j), a * i / n, a * j / n, 0.0)
    e = 0
    for j in range(n):
        for i in range(n):
            g = (gid(i, j), gid(i + 1, j), gid(i + 1, j + 1), gid(i, j + 1))
            if elem == "t3":
                m.cards += [card("CTRIA3", e + 1, 1, g[0], g[1], g[2]), card("CTRIA3", e + 2, 1, g[0], g[2], g[3])]
                e += 2
            else:
                e += 1
                m.cards.append(card("CQUADR" if elem == "qr" else "CQUAD4", e, 1, *g))
    m.cards += [card("PSHELL", 1, 1, t, 1, None, 1), MAT]
    edge = [gid(i, j) for j in range(n + 1) for i in range(n + 1) if i in (0, n) or j in (0, n)]
    m.cards += [card("SPC1", 1, 123456, g) for g in edge]
    m.cards.append(card("EIGRL", 1, None, None, 6))
    return deck(f"clamped square plate {elem} n{n}", m.bulk(), spc=True)


def tube(r, length, n_bays, frames, floor, floor_beams=False):
    """Skin of 24r nodes per ring, 2r elements per bay; frames every bay; with
    `floor_beams`, a CBAR floor beam across the floor at every frame station."""
    radius, t_skin = 1.0, 0.002
    n_around, n_along = 24 * r, 2 * n_bays * r
    m = Mesh()
    ring = lambda k: 1 + k * n_around  # first skin grid of ring k
    skin = lambda k, j: ring(k) + (j % n_around)
    for k in range(n_along + 1):
        x = length * k / n_along
        for j in range(n_around):
            phi = 2 * math.pi * j / n_around
            m.grid(skin(k, j), x, radius * math.sin(phi), radius * math.cos(phi))
    e = 0
    for k in range(n_along):
        for j in range(n_around):
            e += 1
            m.cards.append(card("CQUAD4", e, 1, skin(k, j), skin(k + 1, j), skin(k + 1, j + 1), skin(k, j + 1)))
    m.cards += [card("PSHELL", 1, 1, t_skin, 1, None, 1), MAT]
    if floor:
        # Floor plane z = -0.5 m between skin nodes at phi = 120 and 240 deg (j = 8r, 16r).
        n_floor = 6 * r
        fl0 = 1 + (n_along + 1) * n_around + 100
        fl = lambda k, i: fl0 + k * (n_floor + 1) + i
        ja, jb = 8 * r, 16 * r
        for k in range(n_along + 1):
            x = length * k / n_along
            ya = radius * math.sin(2 * math.pi * ja / n_around)
            yb = radius * math.sin(2 * math.pi * jb / n_around)
            for i in range(1, n_floor):
                m.grid(fl(k, i), x, ya + (yb - ya) * i / n_floor, -0.5 * radius)
        node = lambda k, i: skin(k, ja) if i == 0 else skin(k, jb) if i == n_floor else fl(k, i)
        for k in range(n_along):
            for i in range(n_floor):
                e += 1
                m.cards.append(card("CQUAD4", e, 2, node(k, i), node(k + 1, i), node(k + 1, i + 1), node(k, i + 1)))
        m.cards.append(card("PSHELL", 2, 1, 0.02, 1, None, 1))
        if floor_beams:
            # 30 mm wide x 80 mm deep beams across the floor, v = +z (plane 1 vertical).
            m.cards.append(card("PBAR", 4, 1, 0.03 * 0.08, 0.03 * 0.08**3 / 12, 0.08 * 0.03**3 / 12, 0.263 * 0.03**3 * 0.08))
            for k in range(0, n_along + 1, 2 * r):
                for i in range(n_floor):
                    m.cards.append(card("CBAR", 200000 + k * n_floor + i, 4, node(k, i), node(k, i + 1), 0.0, 0.0, 1.0))
    if frames:
        # Frames: 20 mm wide (axial) x 60 mm deep (radial) bars, v = outward radial at end A.
        a = 0.02 * 0.06
        i1 = 0.02 * 0.06**3 / 12  # plane 1 (v radial): bending in the ring plane
        i2 = 0.06 * 0.02**3 / 12
        j_t = 0.263 * 0.02**3 * 0.06
        m.cards.append(card("PBAR", 3, 1, a, i1, i2, j_t))
        b = 100000
        for k in range(0, n_along + 1, 2 * r):
            for j in range(n_around):
                b += 1
                phi = 2 * math.pi * (j + 0.5) / n_around
                m.cards.append(card("CBAR", b, 3, skin(k, j), skin(k, j + 1), 0.0, math.sin(phi), math.cos(phi)))
    m.cards.append(card("EIGRL", 1, None, None, 26))
    return m.bulk()


def cyl(frames, r):
    bulk = tube(r, 4.0, 8, frames, floor=False)
    return deck(f"free-free cylinder {'framed' if frames else 'bare'} r{r}", bulk)


def fuse(r):
    return deck(f"coarse fuselage with frames and floor r{r}", tube(r, 6.0, 12, True, True))


def fuse_beams(r):
    bulk = tube(r, 6.0, 12, True, True, floor_beams=True)
    return deck(f"coarse fuselage with frames, floor and floor beams r{r}", bulk)


def all_decks():
    out = {}
    for r in (1, 2, 4, 8):
        out[f"strip_plate_r{r}"] = lambda r=r: strip("plate", r)
        out[f"strip_framed_r{r}"] = lambda r=r: strip("framed", r)
        out[f"cyl_bare_r{r}"] = lambda r=r: cyl(False, r)
        out[f"cyl_framed_r{r}"] = lambda r=r: cyl(True, r)
        out[f"fuse_r{r}"] = lambda r=r: fuse(r)
        out[f"fusebeam_r{r}"] = lambda r=r: fuse_beams(r)
    for n in (4, 8, 16):
        for elem in ("q4", "qr", "t3"):
            out[f"plate_{elem}_n{n}"] = lambda elem=elem, n=n: plate(elem, n)
    return out


def main():
    out_dir = sys.argv[1]
    os.makedirs(out_dir, exist_ok=True)
    decks = all_decks()
    for name in sys.argv[2:] or decks:
        with open(os.path.join(out_dir, name + ".bdf"), "w") as f:
            f.write(decks[name]())


if __name__ == "__main__":
    main()
