#!/usr/bin/env python3
"""Write the analytic validation decks in ../decks (NASTRAN small-field, SI units).

Every deck is a complete SOL 103 input (executive, case control with METHOD,
bulk data) that both nrev and MYSTRAN read unchanged. The comment header of each
deck states the model, the analytic natural frequencies and the formulas used.

usage: python3 mystran/make_decks.py [OUT_DIR]      (default: decks/ next to mystran/)

Pure standard-library Python; deterministic (same output every run).
The analytic values are also written to OUT_DIR/analytic.json for
mystran/mystran_reference.py.
"""
import json
import math
import os
import sys

# Aluminium (same material as the example airframe)
E_PA = 71.0e9
NU = 0.33
RHO = 2800.0


def fmt_real(x: float) -> str:
    """Shortest NASTRAN real (always with a decimal point) that fits 8 columns."""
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
    raise ValueError(f"cannot format {x} in 8 columns")


def field(v) -> str:
    if v is None:
        return ""
    if isinstance(v, float):
        return fmt_real(v)
    return str(v)


def card(name: str, *fields) -> str:
    """Small-field card; more than 8 data fields continue on lines whose field 1 is blank."""
    fs = [field(f) for f in fields]
    for f in fs:
        if len(f) > 8:
            raise ValueError(f"field {f!r} of {name} longer than 8 columns")
    lines = []
    first = f"{name:<8s}" + "".join(f"{f:<8s}" for f in fs[:8])
    lines.append(first.rstrip())
    rest = fs[8:]
    while rest:
        chunk, rest = rest[:8], rest[8:]
        lines.append(("        " + "".join(f"{f:<8s}" for f in chunk)).rstrip())
    return "\n".join(lines)


def deck(title: str, header: list, bulk: list, spc: int = None) -> str:
    out = ["$ " + title]
    out += ["$ " + h if h else "$" for h in header]
    out += ["$", "SOL 103", "CEND", f"TITLE = {title}", "METHOD = 1"]
    if spc is not None:
        out.append(f"SPC = {spc}")
    out.append("BEGIN BULK")
    out += bulk
    out.append("ENDDATA")
    return "\n".join(out) + "\n"


def bisect(f, a, b, tol=1e-14):
    fa = f(a)
    for _ in range(200):
        m = 0.5 * (a + b)
        fm = f(m)
        if (fm < 0) == (fa < 0):
            a, fa = m, fm
        else:
            b = m
        if b - a < tol * max(1.0, abs(m)):
            break
    return 0.5 * (a + b)


def beta_l_cantilever(n: int) -> float:
    """Roots of 1 + cos(x) cosh(x) = 0."""
    g = lambda x: math.cos(x) + 1.0 / math.cosh(x)  # same roots, well scaled
    x0 = (2 * n - 1) * math.pi / 2
    return bisect(g, x0 - 0.5, x0 + 0.5) if n > 1 else bisect(g, 1.5, 2.2)


def beta_l_free_free(n: int) -> float:
    """Elastic roots of 1 - cos(x) cosh(x) = 0."""
    g = lambda x: math.cos(x) - 1.0 / math.cosh(x)
    x0 = (2 * n + 1) * math.pi / 2
    return bisect(g, x0 - 0.4, x0 + 0.4)


def beam_hz(beta_l: float, length_m: float, ei: float, rho_a: float) -> float:
    return beta_l**2 / (2 * math.pi * length_m**2) * math.sqrt(ei / rho_a)


def line_of_grids(n_el, length_m, ps=None):
    return [card("GRID", i + 1, None, length_m * i / n_el, 0.0, 0.0, None, ps) for i in range(n_el + 1)]


# ----------------------------------------------------------------------------- rod
def rod_fixed_free():
    n_el, length_m, area_m2 = 20, 1.0, 1.0e-4
    c = math.sqrt(E_PA / RHO)
    f = [(2 * k - 1) * c / (4 * length_m) for k in (1, 2, 3)]
    header = [
        "Axial rod, fixed (grid 1) - free (grid 21): 20 CROD, L = 1.0 m, A = 1.0e-4 m2,",
        "aluminium E = 71 GPa, nu = 0.33, rho = 2800 kg/m3. Only the axial DOF is free",
        "(GRID PS = 23456). Analytic f_n = (2n-1)/(4L) sqrt(E/rho):",
        "  " + ", ".join(f"{x:.2f}" for x in f) + " Hz  (EIGRL ND = 3; f_4 = "
        + f"{7 * c / (4 * length_m):.1f} Hz)",
    ]
    bulk = line_of_grids(n_el, length_m, ps=23456)
    bulk += [card("CROD", i + 1, 1, i + 1, i + 2) for i in range(n_el)]
    bulk += [
        card("PROD", 1, 1, area_m2, 1.6e-9),
        card("MAT1", 1, E_PA, None, NU, RHO),
        card("SPC1", 1, 123456, 1),
        card("EIGRL", 1, None, None, 3),
    ]
    return "rod_fixed_free", deck("axial rod fixed-free, 20 CROD", header, bulk, spc=1), f


# ----------------------------------------------------------------------------- beams
BEAM_L = 2.0
BEAM_B = 0.04  # width along basic y
BEAM_H = 0.06  # height along basic z
BEAM_A = BEAM_B * BEAM_H
BEAM_I1 = BEAM_H * BEAM_B**3 / 12  # plane 1 (x-y, v = basic y): bending in y
BEAM_I2 = BEAM_B * BEAM_H**3 / 12  # plane 2 (x-z): bending in z
BEAM_J = 0.196 * BEAM_H * BEAM_B**3  # St-Venant torsion, rectangle h/b = 1.5


def beam_bulk(n_el, spc):
    bulk = line_of_grids(n_el, BEAM_L)
    bulk += [card("CBAR", i + 1, 1, i + 1, i + 2, 0.0, 1.0, 0.0) for i in range(n_el)]
    bulk += [
        card("PBAR", 1, 1, BEAM_A, BEAM_I1, BEAM_I2, BEAM_J),
        card("MAT1", 1, E_PA, None, NU, RHO),
    ]
    if spc:
        bulk.append(card("SPC1", 1, 123456, 1))
    return bulk


def beam_header(kind, modes):
    return [
        f"{kind} beam, 20 CBAR along basic x, L = 2.0 m, rectangular 0.04 (y) x 0.06 (z) m:",
        f"A = {BEAM_A:.4e} m2, I1 (bending in y) = {BEAM_I1:.4e} m4, I2 (bending in z) = {BEAM_I2:.4e} m4,",
        f"J = {BEAM_J:.4e} m4; aluminium E = 71 GPa, nu = 0.33, rho = 2800 kg/m3; v = basic y.",
        "Euler-Bernoulli (PBAR K1, K2 blank: no shear flexibility), f = (bL)^2/(2 pi L^2) sqrt(EI/(rho A)):",
    ] + [f"  {m}" for m in modes]


def cantilever():
    bl = [beta_l_cantilever(n) for n in (1, 2, 3, 4)]
    rho_a = RHO * BEAM_A
    fy = [beam_hz(b, BEAM_L, E_PA * BEAM_I1, rho_a) for b in bl]
    fz = [beam_hz(b, BEAM_L, E_PA * BEAM_I2, rho_a) for b in bl]
    f = sorted([x for x in fy + fz if x < 250.0])
    modes = [
        "bL = " + ", ".join(f"{b:.4f}" for b in bl[:3]),
        "bending in y: " + ", ".join(f"{x:.3f}" for x in fy[:3]) + " Hz",
        "bending in z: " + ", ".join(f"{x:.3f}" for x in fz[:3]) + " Hz",
        f"EIGRL V2 = 250 Hz: the six modes above; next: y4 = {fy[3]:.1f} Hz, torsion 1 = "
        f"{math.sqrt(E_PA / (2 * (1 + NU)) * BEAM_J / (RHO * BEAM_A * (BEAM_B**2 + BEAM_H**2) / 12)) / (4 * BEAM_L):.0f} Hz,"
        f" axial 1 = {math.sqrt(E_PA / RHO) / (4 * BEAM_L):.0f} Hz.",
        "Clamped at grid 1 (SPC1 123456).",
    ]
    bulk = beam_bulk(20, True) + [card("EIGRL", 1, None, 250.0)]
    header = beam_header("Cantilever", modes)
    return "cantilever_cbar", deck("cantilever beam, 20 CBAR", header, bulk, spc=1), f


def free_free():
    bl = [beta_l_free_free(n) for n in (1, 2, 3, 4)]
    rho_a = RHO * BEAM_A
    fy = [beam_hz(b, BEAM_L, E_PA * BEAM_I1, rho_a) for b in bl]
    fz = [beam_hz(b, BEAM_L, E_PA * BEAM_I2, rho_a) for b in bl]
    elastic = sorted([x for x in fy + fz if x < 450.0])
    f = [0.0] * 6 + elastic
    modes = [
        "bL = " + ", ".join(f"{b:.4f}" for b in bl[:3]),
        "six rigid-body modes (0 Hz), then",
        "bending in y: " + ", ".join(f"{x:.3f}" for x in fy[:3]) + " Hz",
        "bending in z: " + ", ".join(f"{x:.3f}" for x in fz[:3]) + " Hz",
        f"EIGRL V2 = 450 Hz: rigid modes + the six above; next: torsion 1 = "
        f"{math.sqrt(E_PA / (2 * (1 + NU)) * BEAM_J / (RHO * BEAM_A * (BEAM_B**2 + BEAM_H**2) / 12)) / (2 * BEAM_L):.0f} Hz,"
        f" y4 = {fy[3]:.0f} Hz, axial 1 = {math.sqrt(E_PA / RHO) / (2 * BEAM_L):.0f} Hz.",
        "No constraints. Note: a solver with lumped translational bar mass only (MYSTRAN) has no",
        "rotary inertia about the bar axis, so its rigid rotation about x has zero mass.",
    ]
    bulk = beam_bulk(20, False) + [card("EIGRL", 1, None, 450.0)]
    header = beam_header("Free-free", modes)
    return "free_free_cbar", deck("free-free beam, 20 CBAR", header, bulk), f


# ----------------------------------------------------------------------------- plate
PLATE_A = 1.0
PLATE_T = 0.01
PLATE_N = 20


def plate_freqs(limit_hz):
    d = E_PA * PLATE_T**3 / (12 * (1 - NU**2))
    s = math.sqrt(d / (RHO * PLATE_T))
    out = []
    for m in range(1, 8):
        for n in range(1, 8):
            f = math.pi / 2 * ((m / PLATE_A) ** 2 + (n / PLATE_A) ** 2) * s
            if f < limit_hz:
                out.append((f, m, n))
    return sorted(out)


def plate(tria: bool):
    n = PLATE_N
    h = PLATE_A / n
    gid = lambda i, j: j * (n + 1) + i + 1  # i along x, j along y
    bulk = []
    for j in range(n + 1):
        for i in range(n + 1):
            bulk.append(card("GRID", gid(i, j), None, i * h, j * h, 0.0, None, 126))
    eid = 1
    for j in range(n):
        for i in range(n):
            a, b, c, d = gid(i, j), gid(i + 1, j), gid(i + 1, j + 1), gid(i, j + 1)
            if not tria:
                bulk.append(card("CQUAD4", eid, 1, a, b, c, d))
                eid += 1
            elif (i + j) % 2 == 0:  # alternate the diagonal (symmetric "union jack" pattern)
                bulk.append(card("CTRIA3", eid, 1, a, b, c)); bulk.append(card("CTRIA3", eid + 1, 1, a, c, d)); eid += 2
            else:
                bulk.append(card("CTRIA3", eid, 1, a, b, d)); bulk.append(card("CTRIA3", eid + 1, 1, b, c, d)); eid += 2
    bulk += [card("PSHELL", 1, 1, PLATE_T, 1, None, 1), card("MAT1", 1, E_PA, None, NU, RHO)]
    # hard simple support: w = 0 and the rotation about the edge normal = 0 on each edge
    x_edges = sorted({gid(0, j) for j in range(1, n)} | {gid(n, j) for j in range(1, n)})
    y_edges = sorted({gid(i, 0) for i in range(1, n)} | {gid(i, n) for i in range(1, n)})
    corners = [gid(0, 0), gid(n, 0), gid(0, n), gid(n, n)]
    for comps, ids in ((34, x_edges), (35, y_edges), (345, corners)):
        for k in range(0, len(ids), 7):
            bulk.append(card("SPC1", 1, comps, *ids[k:k + 7]))
    bulk.append(card("EIGRL", 1, None, 250.0))
    fs = plate_freqs(250.0)
    elem = "CTRIA3 (two per cell, alternating diagonals)" if tria else "CQUAD4"
    header = [
        f"Simply supported square plate, {n} x {n} {elem}, a = b = 1.0 m, t = 0.01 m,",
        "aluminium E = 71 GPa, nu = 0.33, rho = 2800 kg/m3, in the basic x-y plane.",
        "In-plane and drilling DOFs removed (GRID PS = 126); hard simple support on the edges:",
        "w = 0 (DOF 3) plus the rotation about the edge normal (DOF 4 on x = 0, a; DOF 5 on y = 0, b).",
        "Kirchhoff: f_mn = (pi/2) ((m/a)^2 + (n/b)^2) sqrt(D/(rho t)), D = E t^3/(12 (1 - nu^2)):",
    ] + [f"  (m,n) = ({m},{k}): {f:.3f} Hz" for f, m, k in fs] + [
        "EIGRL V2 = 250 Hz (next pair (2,3),(3,2) at "
        f"{math.pi / 2 * 13 * math.sqrt(E_PA * PLATE_T**3 / (12 * (1 - NU**2)) / (RHO * PLATE_T)):.1f} Hz).",
        "Mindlin-plate elements converge to slightly lower values (t/a = 0.01: shear correction < 0.1%).",
    ]
    name = "ss_plate_ctria3" if tria else "ss_plate_cquad4"
    title = f"simply supported square plate, {n}x{n} {'CTRIA3 pairs' if tria else 'CQUAD4'}"
    return name, deck(title, header, bulk, spc=1), [f for f, _, _ in fs]


# ----------------------------------------------------------------------------- solid
def solid_bar():
    """Solid cantilever bar, CHEXA 20 x 4 x 4, nu = 0 so that the axial modes are 1D-exact."""
    nx, ny, nz = 20, 4, 4
    length_m, side_m = 1.0, 0.1
    nu = 0.0
    gid = lambda i, j, k: k * (ny + 1) * (nx + 1) + j * (nx + 1) + i + 1
    bulk = []
    for k in range(nz + 1):
        for j in range(ny + 1):
            for i in range(nx + 1):
                bulk.append(card("GRID", gid(i, j, k), None, length_m * i / nx,
                                 side_m * j / ny - side_m / 2, side_m * k / nz - side_m / 2))
    eid = 1
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                g = [gid(i, j, k), gid(i + 1, j, k), gid(i + 1, j + 1, k), gid(i, j + 1, k),
                     gid(i, j, k + 1), gid(i + 1, j, k + 1), gid(i + 1, j + 1, k + 1), gid(i, j + 1, k + 1)]
                bulk.append(card("CHEXA", eid, 1, *g))
                eid += 1
    bulk += [card("PSOLID", 1, 1, None, 2), card("MAT1", 1, E_PA, None, nu, RHO)]
    root = [gid(0, j, k) for k in range(nz + 1) for j in range(ny + 1)]
    for q in range(0, len(root), 7):
        bulk.append(card("SPC1", 1, 123, *root[q:q + 7]))
    bulk.append(card("EIGRL", 1, None, 1300.0))
    c = math.sqrt(E_PA / RHO)
    axial = [c / (4 * length_m)]
    area, inertia = side_m**2, side_m**4 / 12
    eb = [beam_hz(beta_l_cantilever(n), length_m, E_PA * inertia, RHO * area) for n in (1, 2, 3)]
    g_pa = E_PA / 2
    j_t = 0.1406 * side_m**4
    torsion = math.sqrt(g_pa * j_t / (RHO * side_m**4 / 6)) / (4 * length_m)
    header = [
        f"Solid cantilever bar, {nx} x {ny} x {nz} CHEXA (8-node), L = 1.0 m along x, section 0.1 x 0.1 m",
        "centred on the x axis, aluminium E = 71 GPa, rho = 2800 kg/m3 and nu = 0 (so that plane",
        "sections stay plane in extension and the axial mode is that of a 1D rod).",
        "Clamped face x = 0 (SPC1 123 on its 25 grids); rotations have no stiffness (AUTOSPC).",
        "PSOLID IN = 2 (2x2x2 Gauss; MYSTRAN refuses a blank IN for HEXA8, where MSC would use its",
        "bubble functions); ISOP blank: MYSTRAN then averages the shear strains (selective reduction).",
        f"Exact: axial f_1 = sqrt(E/rho)/(4L) = {axial[0]:.2f} Hz.",
        "Approximate (beam theories, for orientation only):",
        "  bending, Euler-Bernoulli, each twice (y and z): "
        + ", ".join(f"{x:.1f}" for x in eb[:2]) + " Hz; Timoshenko (shear, rotary inertia) is",
        "  about 0.5% (mode 1) and 3% (mode 2) lower; 8-node hexahedra in bending are stiffer than both",
        "  unless they use incompatible modes or reduced shear integration.",
        f"  torsion (St-Venant, J = 0.1406 a^4, G = E/2): {torsion:.1f} Hz (restrained warping raises it).",
        "EIGRL V2 = 1300 Hz: 2 + 2 bending, 1 torsion, 1 axial, and the third bending pair if below.",
    ]
    analytic = {"exact": {"axial_1": axial[0]},
                "approximate": {"bending_euler_bernoulli": eb[:2], "torsion_st_venant": torsion}}
    return "solid_cantilever_chexa", deck("solid cantilever bar, 20x4x4 CHEXA", header, bulk, spc=1), analytic


# ----------------------------------------------------------------------------- mixed
def mixed():
    """CBAR + CQUAD4 + CONM2 + CELAS2 + RBE2 + SPC1: stiffened cantilever panel with a mass."""
    n = 10
    side_m = 0.5
    h = side_m / n
    gid = lambda i, j: j * (n + 1) + i + 1
    bulk = []
    for j in range(n + 1):
        for i in range(n + 1):
            bulk.append(card("GRID", gid(i, j), None, i * h, j * h, 0.0))
    eid = 1
    for j in range(n):
        for i in range(n):
            bulk.append(card("CQUAD4", eid, 1, gid(i, j), gid(i + 1, j), gid(i + 1, j + 1), gid(i, j + 1)))
            eid += 1
    # stiffener along the free edge x = 0.5 m (CBAR, v = basic z)
    for j in range(n):
        bulk.append(card("CBAR", 1001 + j, 2, gid(n, j), gid(n, j + 1), 0.0, 0.0, 1.0))
    # a 2 kg instrument (CONM2 with inertia) 0.05 m above the panel, tied to 4 grids by an RBE2
    mass_grid = 2001
    ground_grid = 2002
    bulk.append(card("GRID", mass_grid, None, 0.35, 0.25, 0.05))
    bulk.append(card("GRID", ground_grid, None, 0.5, 0.5, -0.1))
    bulk.append(card("CONM2", 3001, mass_grid, None, 2.0, None, None, None, None,
                     2.0e-3, None, 2.0e-3, None, None, 3.0e-3))
    bulk.append(card("RBE2", 4001, mass_grid, 123456, gid(6, 4), gid(8, 4), gid(8, 6), gid(6, 6)))
    # a grounded-by-grid support spring under the free corner (vertical, 2e4 N/m)
    bulk.append(card("CELAS2", 5001, 2.0e4, gid(n, n), 3, ground_grid, 3))
    bulk += [
        card("PSHELL", 1, 1, 0.003, 1, None, 1),
        card("PBAR", 2, 1, 2.0e-4, 1.0e-8, 4.0e-9, 5.0e-9),
        card("MAT1", 1, E_PA, None, NU, RHO),
    ]
    clamped = [gid(0, j) for j in range(n + 1)]
    for q in range(0, len(clamped), 7):
        bulk.append(card("SPC1", 1, 123456, *clamped[q:q + 7]))
    bulk.append(card("SPC1", 1, 123456, ground_grid))
    bulk.append(card("EIGRL", 1, None, 400.0))
    header = [
        "Mixed model: cantilever 0.5 x 0.5 m aluminium panel (10 x 10 CQUAD4, t = 3 mm) clamped",
        "along x = 0 (SPC1 123456), a CBAR stiffener along the free edge x = 0.5 m (A = 2e-4 m2),",
        "a 2 kg CONM2 (with inertia) at grid 2001, 0.05 m above the panel, tied to four panel grids",
        "by RBE2 4001 (123456), and a CELAS2 (2e4 N/m, z) from the free corner to grid 2002, which",
        "is fixed by SPC1. No analytic solution: compare solvers. EIGRL V2 = 400 Hz.",
    ]
    return "mixed_constrained", deck("mixed CBAR CQUAD4 CONM2 CELAS2 RBE2 SPC1", header, bulk, spc=1), None


def main():
    out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "decks")
    os.makedirs(out_dir, exist_ok=True)
    analytic = {}
    for make in (rod_fixed_free, cantilever, free_free, lambda: plate(False), lambda: plate(True), solid_bar, mixed):
        name, text, freqs = make()
        with open(os.path.join(out_dir, name + ".bdf"), "w") as f:
            f.write(text)
        analytic[name] = freqs
        print(f"wrote {name}.bdf", file=sys.stderr)
    with open(os.path.join(out_dir, "analytic.json"), "w") as f:
        json.dump(analytic, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
