#!/usr/bin/env python3
"""Independent generator of bench campaigns for scoring `nrev diagnose` blind.

Shares no code and no constants with nrev's `src/ident`: its own integrator (scipy's
scipy's `solve_ivp`, LSODA or BDF, adaptive and stiff-aware, on the analytic actuator motion),
a smooth friction law (tanh-regularised Coulomb, Stribeck term in the same
regularisation) where nrev uses set-valued steps, its own path physics (a Hertzian
Hunt-Crossley contact for backlash, a joint damper of fixed physical value in series
compliance, a rig base whose coupled frequency moves with the inertance), an actuator
with a little third-harmonic distortion, and its own layout and noise.

Layout (paper section 2): a no-disc configuration tested for friction below 1 Hz at
0.2 and 0.5 mm, 2- and 4-disc configurations (1030 and 1860 kg, the paper's estimates)
at 0.1 and 0.15 mm from 2 to 20 Hz; 2.5 kHz sampling; force noise 0.4 % of the force
RMS plus 2.5 N, displacement noise 0.15 um. True inertances are up to 5 % off the
campaign.toml values and the true friction is drawn from 300-600 N against a nominal
450 N, so a diagnosis must calibrate before it names physics.

Usage: bench_campaign.py OUT_DIR --seed N --effect NAME|none
Writes OUT_DIR/campaign.toml, the CSV recordings and OUT_DIR/truth.json
({"effect", "params", "friction_n", "inertance_kg"}); parameter names are the ones
nrev's library reports, so the score can compare them.
"""

import argparse
import json
import math
import os

import numpy as np
from scipy.integrate import solve_ivp

SAMPLE_HZ = 2500.0
CONFIGS = [("no-disc", 120.0), ("2-disc", 1030.0), ("4-disc", 1860.0)]
NOMINAL_FRICTION_N = 450.0
# Friction regularisation: tanh(v / v_eps) with v_eps this fraction of the peak speed.
REGULARISATION = 0.002
THIRD_HARMONIC = 0.01  # actuator distortion, relative amplitude
FORCE_NOISE_RELATIVE = 0.004
FORCE_NOISE_N = 2.5
DISPLACEMENT_NOISE_M = 0.15e-6
RTOL = 1e-7

EFFECTS = [
    "viscous_damping",
    "stribeck_friction",
    "load_dependent_friction",
    "hysteretic_damping",
    "parasitic_stiffness",
    "cubic_stiffness",
    "sensor_delay",
    "force_offset",
    "series_compliance",
    "backlash",
    "rig_resonance",
]


def plan():
    """(config index, amplitude m, frequency Hz) of every recording."""
    out = [(0, a * 1e-3, f) for a in (0.2, 0.5) for f in (0.25, 0.6)]
    for config in (1, 2):
        for a in (0.1, 0.15):
            for f in (2.0, 6.0, 11.0, 16.0, 20.0):
                out.append((config, a * 1e-3, f))
    return out


def draw(effect, rng, friction_n):
    u = rng.uniform
    if effect == "viscous_damping":
        return {"c_ns_per_m": u(3e3, 1e4)}
    if effect == "stribeck_friction":
        return {"static_n": friction_n * u(1.3, 1.7), "stribeck_velocity_mps": u(4e-4, 1.2e-3)}
    if effect == "load_dependent_friction":
        return {"mu": u(0.06, 0.14)}
    if effect == "hysteretic_damping":
        return {"h_n_per_m": u(3e5, 1e6)}
    if effect == "parasitic_stiffness":
        return {"k_n_per_m": u(2.5e5, 9e5)}
    if effect == "cubic_stiffness":
        return {"k3_n_per_m3": u(6e11, 1.6e12)}
    if effect == "sensor_delay":
        return {"delay_s": u(4e-4, 1.4e-3)}
    if effect == "force_offset":
        return {"offset_n": u(25.0, 70.0) * rng.choice([-1.0, 1.0])}
    if effect == "series_compliance":
        # Spring of the drive train; the joint damper is a fixed physical value
        # (damping ratio 3-8 % with the 2-disc inertance), not a ratio per configuration.
        k = 1860.0 * (2 * math.pi * u(45.0, 85.0)) ** 2
        return {"k_series_n_per_m": k, "_joint_damping_ns_per_m": 2 * u(0.03, 0.08) * math.sqrt(k * 1030.0)}
    if effect == "backlash":
        # Hertzian contact k_h d^1.5 with Hunt-Crossley damping: linearised at 2 kN with
        # the 2-disc inertance, a mode at 350-650 Hz with damping ratio 0.2-0.4.
        f_ref = 2000.0
        k_lin = 1030.0 * (2 * math.pi * u(350.0, 650.0)) ** 2
        depth = 1.5 * f_ref / k_lin
        k_hertz = f_ref / depth**1.5
        zeta = u(0.2, 0.4)
        alpha = 2 * zeta * math.sqrt(k_lin * 1030.0) / (1.5 * f_ref)
        return {"gap_m": u(2.5e-6, 7e-6), "_hertz_n_per_m1_5": k_hertz, "_hunt_crossley_s_per_m": alpha}
    if effect == "rig_resonance":
        # Base on rubber mounts: the coupled mode (base + 2-disc inertance) at 28-45 Hz.
        m = u(300.0, 900.0)
        k = (m + 1030.0) * (2 * math.pi * u(28.0, 45.0)) ** 2
        return {"base_mass_kg": m, "base_stiffness_n_per_m": k, "base_damping_ratio": u(0.03, 0.08)}
    raise SystemExit(f"unknown effect {effect}")


class Actuator:
    """x(t) = X [sin(wt + p) + e sin(3wt + p3)] and its exact derivatives."""

    def __init__(self, amplitude, omega, phase, phase3):
        self.X, self.w, self.p, self.p3 = amplitude, omega, phase, phase3

    def __call__(self, t):
        X, w, e = self.X, self.w, THIRD_HARMONIC
        s, c = np.sin(w * t + self.p), np.cos(w * t + self.p)
        s3, c3 = np.sin(3 * w * t + self.p3), np.cos(3 * w * t + self.p3)
        return (
            X * (s + e * s3),
            X * w * (c + 3 * e * c3),
            -X * w * w * (s + 9 * e * s3),
        )


class Device:
    """The device law on its own stroke q, rate v, acceleration a."""

    def __init__(self, effect, params, friction_n, inertance, omega, v_eps):
        self.effect, self.p, self.fc, self.b, self.w, self.v_eps = effect, params, friction_n, inertance, omega, v_eps

    def friction(self, v, a):
        level = self.fc
        if self.effect == "stribeck_friction":
            level += (self.p["static_n"] - self.fc) * np.exp(-((v / self.p["stribeck_velocity_mps"]) ** 2))
        if self.effect == "load_dependent_friction":
            level += self.p["mu"] * np.abs(self.b * a)
        return level * np.tanh(v / self.v_eps)

    def smooth(self, q, v):
        p = self.p
        if self.effect == "viscous_damping":
            return p["c_ns_per_m"] * v
        if self.effect == "hysteretic_damping":
            return p["h_n_per_m"] / self.w * v
        if self.effect == "parasitic_stiffness":
            return p["k_n_per_m"] * q
        if self.effect == "cubic_stiffness":
            return p["k3_n_per_m3"] * q**3
        return 0.0 * q

    def rigid(self, x, v, a):
        return self.b * a + self.friction(v, a) + self.smooth(x, v)


def integrate(rhs, y0, t):
    # LSODA (switching between Adams and BDF) is fast, but can return NaN on the stiffest
    # friction tests without reporting failure; BDF is then used.
    for method in ("LSODA", "BDF"):
        sol = solve_ivp(rhs, (t[0], t[-1]), y0, method=method, t_eval=t, rtol=RTOL, atol=1e-12, max_step=1e-3)
        if sol.success and np.all(np.isfinite(sol.y)):
            return sol.y
    raise SystemExit(f"solve_ivp failed: {sol.message}")


def transmitted(effect, params, device, motion, t):
    """Force the load cell records at times t."""
    b = device.b
    if effect == "series_compliance":
        k, c = params["k_series_n_per_m"], params["_joint_damping_ns_per_m"]

        def rhs(time, y):
            q, u = y
            x, v, _ = motion(time)
            spring = k * (x - q) + c * (v - u)
            # One effect per campaign: the friction here is the plain (regularised) Coulomb law.
            return [u, (spring - device.friction(u, 0.0) - device.smooth(q, u)) / b]

        x0, v0, a0 = motion(t[0])
        y = integrate(rhs, [x0 - device.rigid(x0, v0, a0) / k, v0], t)
        x, v, _ = motion(t)
        return k * (x - y[0]) + c * (v - y[1])
    if effect == "backlash":
        half, kh, alpha = 0.5 * params["gap_m"], params["_hertz_n_per_m1_5"], params["_hunt_crossley_s_per_m"]

        def contact(delta, rate):
            depth = np.maximum(np.abs(delta) - half, 0.0)
            force = kh * depth**1.5 * (1.0 + 1.5 * alpha * rate * np.sign(delta))
            return np.sign(delta) * np.maximum(force, 0.0)

        def rhs(time, y):
            q, u = y
            x, v, _ = motion(time)
            f = contact(x - q, v - u)
            return [u, (f - device.friction(u, 0.0) - device.smooth(q, u)) / b]

        x0, v0, a0 = motion(t[0])
        f0 = device.rigid(x0, v0, a0)
        depth0 = (abs(f0) / kh) ** (2.0 / 3.0)
        y = integrate(rhs, [x0 - math.copysign(half + depth0, f0), v0], t)
        x, v, _ = motion(t)
        return contact(x - y[0], v - y[1])
    if effect == "rig_resonance":
        m, kb = params["base_mass_kg"], params["base_stiffness_n_per_m"]
        cb = 2 * params["base_damping_ratio"] * math.sqrt(kb * m)

        def rhs(time, y):
            yb, ub = y
            x, v, a = motion(time)
            # (m + b) y'' = b x'' + friction(v - y') + G(x - y, v - y') - cb y' - kb y
            force = b * a + device.friction(v - ub, 0.0) + device.smooth(x - yb, v - ub)
            return [ub, (force - cb * ub - kb * yb) / (m + b)]

        x0, v0, a0 = motion(t[0])
        y = integrate(rhs, [device.rigid(x0, v0, a0) / kb, 0.0], t)
        yb, ub = y
        ab = np.array([rhs(ti, [p, q])[1] for ti, p, q in zip(t, yb, ub)])
        return m * ab + cb * ub + kb * yb
    delay = params.get("delay_s", 0.0) if effect == "sensor_delay" else 0.0
    x, v, a = motion(t - delay)
    force = device.rigid(x, v, a)
    if effect == "force_offset":
        force = force + params["offset_n"]
    return force


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out")
    parser.add_argument("--seed", type=int, required=True)
    parser.add_argument("--effect", default="none", choices=["none"] + EFFECTS)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    friction_n = rng.uniform(300.0, 600.0)
    inertance = [nominal * rng.uniform(0.95, 1.05) for _, nominal in CONFIGS]
    effect = None if args.effect == "none" else args.effect
    params = draw(effect, rng, friction_n) if effect else {}
    os.makedirs(args.out, exist_ok=True)
    toml = [f'name = "peer"\n[nominal]\nmodel = "inerter_coulomb"\nfriction_n = {NOMINAL_FRICTION_N}\n']
    for name, nominal in CONFIGS:
        toml.append(f'[[config]]\nname = "{name}"\ninertance_kg = {nominal}\n')
    for config, amplitude, frequency in plan():
        omega = 2 * math.pi * frequency
        duration = max(1.2, 2.0 / frequency)
        t = np.arange(int(duration * SAMPLE_HZ)) / SAMPLE_HZ
        motion = Actuator(amplitude, omega, rng.uniform(0, 2 * math.pi), rng.uniform(0, 2 * math.pi))
        v_eps = REGULARISATION * amplitude * omega
        device = Device(effect, params, friction_n, inertance[config], omega, v_eps)
        force = transmitted(effect, params, device, motion, t)
        rms = math.sqrt(float(np.mean(force**2)))
        noisy = force + (FORCE_NOISE_RELATIVE * rms + FORCE_NOISE_N) * rng.standard_normal(t.size)
        x = motion(t)[0] + DISPLACEMENT_NOISE_M * rng.standard_normal(t.size)
        file = f"{CONFIGS[config][0]}_{amplitude * 1e6:.0f}um_{frequency:g}hz.csv"
        with open(os.path.join(args.out, file), "w") as f:
            f.write("time_s,displacement_m,force_n\n")
            for row in zip(t, x, noisy):
                f.write(f"{row[0]:.6f},{row[1]:.9e},{row[2]:.4f}\n")
        toml.append(f'[[recording]]\nfile = "{file}"\nconfig = "{CONFIGS[config][0]}"\n')
    with open(os.path.join(args.out, "campaign.toml"), "w") as f:
        f.write("".join(toml))
    truth = {
        "effect": effect,
        "params": {k: v for k, v in params.items() if not k.startswith("_")},
        "hidden_constants": {k[1:]: v for k, v in params.items() if k.startswith("_")},
        "friction_n": friction_n,
        "inertance_kg": {name: b for (name, _), b in zip(CONFIGS, inertance)},
    }
    with open(os.path.join(args.out, "truth.json"), "w") as f:
        json.dump(truth, f, indent=1)


if __name__ == "__main__":
    main()
