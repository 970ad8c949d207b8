#!/usr/bin/env python3
"""Peer benchmark: event-driven stick-slip quarter-helicopter model with scipy.

Quarter model (SI units, Table 1 of the reference): gearbox mass Mg = m_g/4,
airframe mass Ma = m_a/4, a strut spring k and an inerter of inertance b in
parallel between them, Coulomb friction f_f in the inerter, and a force
F sin(w t) on the gearbox (F = f_g/4).  Equations of motion (Eq. 6):

    (Mg+b) xg'' - b xa'' + k (xg - xa) = F sin(wt) - f_f sign(xg' - xa')
    -b xg'' + (Ma+b) xa'' - k (xg - xa) =          + f_f sign(xg' - xa')

Integrated as a true stick-slip system (no regularisation) with modes
slip+ / slip- / stick, switched by terminal events of solve_ivp.

Prints one JSON object; see --help for the options.
"""

import argparse
import json
import math
import time

import numpy as np
import scipy
from scipy.integrate import solve_ivp

# Table 1 of the reference.
M_G = 1000.0  # gearbox mass, kg
M_A = 6000.0  # airframe mass, kg
K_STRUT = 100e6  # strut stiffness, N/m

STICK = 2  # slip modes are +1 / -1 (0: frictionless)
RTOL = 1e-9
ATOL = 1e-14
GRID_POINTS = 2000
MAX_EVENTS = 10_000_000


class Quarter:
    def __init__(self, forcing_n, friction_n, excitation_hz, inertance=None):
        self.mg = M_G / 4.0
        self.ma = M_A / 4.0
        self.k = K_STRUT
        self.w = 2.0 * math.pi * excitation_hz
        self.b = self.k / self.w ** 2 if inertance is None else inertance
        self.f = forcing_n / 4.0  # force amplitude on the quarter model
        self.ff = friction_n
        self.mt = self.mg + self.ma
        self.ratio = self.ma / self.mt
        # Inverse of the mass matrix [[Mg+b, -b], [-b, Ma+b]].
        m11, m12, m22 = self.mg + self.b, -self.b, self.ma + self.b
        det = m11 * m22 - m12 * m12
        self.i11, self.i12, self.i22 = m22 / det, -m12 / det, m11 / det

    # --- accelerations -------------------------------------------------
    def slip_acc(self, t, xg, xa, s):
        """(xg'', xa'') in slip with s = sign of relative velocity (0: no friction)."""
        kd = self.k * (xg - xa)
        fr = s * self.ff
        r1 = self.f * math.sin(self.w * t) - kd - fr
        r2 = kd + fr
        return self.i11 * r1 + self.i12 * r2, self.i12 * r1 + self.i22 * r2

    def needed_friction(self, t, xg, xa):
        """Friction force that keeps the inerter terminals locked."""
        return self.ratio * self.f * math.sin(self.w * t) - self.k * (xg - xa)

    def acc_a(self, t, y, mode):
        if mode == STICK:
            return self.f * math.sin(self.w * t) / self.mt
        return self.slip_acc(t, y[0], y[2], mode)[1]

    # --- right-hand sides and events for solve_ivp ----------------------
    def rhs(self, mode):
        if mode == STICK:
            f, w, mt = self.f, self.w, self.mt

            def fun(t, y):
                a = f * math.sin(w * t) / mt
                return [y[1], a, y[3], a]

        else:
            acc = self.slip_acc

            def fun(t, y):
                ag, aa = acc(t, y[0], y[2], mode)
                return [y[1], ag, y[3], aa]

        return fun

    def events(self, mode):
        if mode == STICK:
            nf, ff = self.needed_friction, self.ff

            def upper(t, y):
                return nf(t, y[0], y[2]) - ff

            def lower(t, y):
                return nf(t, y[0], y[2]) + ff

            upper.terminal, upper.direction = True, 1
            lower.terminal, lower.direction = True, -1
            return [upper, lower]
        if mode == 0 or self.ff == 0.0:
            return None
        s = float(mode)

        def rel_vel(t, y):
            return s * (y[1] - y[3])

        rel_vel.terminal, rel_vel.direction = True, -1
        return [rel_vel]

    # --- mode decisions at a switching instant ---------------------------
    def after_slip(self, t, y):
        """Relative velocity reached zero: stick, or slip in the new direction."""
        g = self.needed_friction(t, y[0], y[2])
        if abs(g) <= self.ff:
            return STICK
        return 1 if g > 0 else -1

    def after_stick(self, t, y):
        g = self.needed_friction(t, y[0], y[2])
        return 1 if g > 0 else -1


def simulate(model, cycles, grid_points=GRID_POINTS, method="RK45"):
    """Integrate from rest; return (grid times, airframe accel on grid, events)."""
    period = 2.0 * math.pi / model.w
    t_end = cycles * period
    t_last = (cycles - 1) * period
    max_step = period / 50.0

    frictionless = model.ff == 0.0
    y = np.zeros(4)
    t = 0.0
    # From rest F sin(0) = 0 needs no friction: start in stick.
    mode = 0 if frictionless else STICK
    events = 0
    segments = []  # (t0, t1, dense solution, mode) overlapping the last cycle

    while t < t_end:
        if events > MAX_EVENTS:
            raise RuntimeError("too many stick/slip events")
        dense = True
        stop = t_end
        if t < t_last:
            # Restart at the start of the last cycle so that only its
            # segments keep a dense output.
            stop = t_last
            dense = False
        sol = solve_ivp(
            model.rhs(mode),
            (t, stop),
            y,
            method=method,
            rtol=RTOL,
            atol=ATOL,
            max_step=max_step,
            events=model.events(mode),
            dense_output=dense,
        )
        if sol.status < 0:
            raise RuntimeError(sol.message)
        t_new = float(sol.t[-1])
        y = sol.y[:, -1].copy()
        if dense:
            segments.append((t, t_new, sol.sol, mode))
        t = t_new
        if sol.status == 1:  # a terminal event fired
            events += 1
            if mode == STICK:
                mode = model.after_stick(t, y)
            else:
                mode = model.after_slip(t, y)
            # The relative velocity is zero at every switch: remove the
            # integration residue at the momentum-conserving common velocity.
            y[1] = y[3] = (model.mg * y[1] + model.ma * y[3]) / model.mt

    grid = t_last + period * np.arange(grid_points) / grid_points
    acc = np.empty(grid_points)
    j = 0
    for idx, tg in enumerate(grid):
        while j < len(segments) - 1 and tg > segments[j][1]:
            j += 1
        _, _, dsol, m = segments[j]
        acc[idx] = model.acc_a(tg, dsol(tg), m)
    return grid, acc, events


def harmonic(model, grid, acc):
    """First-harmonic amplitude |2/T int a e^{-iwt} dt| and peak |a| (periodic rule)."""
    h1 = abs(2.0 * np.mean(acc * np.exp(-1j * model.w * grid)))
    return float(h1), float(np.max(np.abs(acc)))


def run_point(args):
    model = Quarter(args.forcing_n, args.friction_n, args.excitation_hz, args.inertance)
    grid, acc, events = simulate(model, args.cycles, args.grid_points, args.method)
    h1, peak = harmonic(model, grid, acc)
    return h1, peak, events


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--forcing-n", type=float, default=10000.0,
                   help="full-helicopter forcing amplitude f_g in N (quarter gets f_g/4)")
    p.add_argument("--friction-n", type=float, default=500.0,
                   help="Coulomb friction in the inerter, N")
    p.add_argument("--excitation-hz", type=float, default=20.0)
    p.add_argument("--inertance", type=float, default=None,
                   help="inerter inertance b in kg (default tuned k/w^2)")
    p.add_argument("--cycles", type=int, default=300)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--grid-points", type=int, default=GRID_POINTS)
    p.add_argument("--method", default="RK45", choices=["RK45", "DOP853"])
    args = p.parse_args()

    best = math.inf
    result = None
    for _ in range(max(1, args.repeat)):
        t0 = time.perf_counter()
        result = run_point(args)
        best = min(best, time.perf_counter() - t0)
    h1, peak, events = result
    print(json.dumps({
        "accel_h1_mps2": h1,
        "accel_peak_mps2": peak,
        "seconds_per_point": best,
        "cycles": args.cycles,
        "events": events,
        "scipy_version": scipy.__version__,
    }))


if __name__ == "__main__":
    main()
