#!/usr/bin/env python3
"""Independent generator of a broadband, force-driven campaign: a stiffening oscillator
recorded in volts, for scoring `nrev diagnose` on the kind of recording issue 15 names
(Silverbox-like: multisine and filtered noise with content up to a third of the sampling
rate, force in and displacement out).

Shares no code and no constants with nrev's `src/ident`: scipy's `solve_ivp` (DOP853,
tight tolerances) on the analytic force, its own oscillator

    m x'' + c x' + k x + k3 x^3 = F(t),

its own excitation (odd random-phase multisines of many periods, and "filtered noise":
a few hundred tones at random frequencies under a smooth low-pass), its own amplifier
gains (both channels written in volts) and noise.

Usage: broadband_oscillator.py OUT_DIR --seed N [--gain-force G] [--gain-displacement G]
Writes OUT_DIR/campaign.toml ([drive] input = "force", nominal pure inertia of 1 "kg",
which in volts is far off), the CSV recordings and OUT_DIR/truth.json: the true
parameters in the units of the files (volts; the names nrev's library reports) and, per
held-out recording, the NRMSE the true model itself reaches on the noisy record (the best
achievable: the true model simulated from the recorded, noisy force, scored as nrev
scores, after the first 5 % of the record), and a frequency-domain reference computed
from the recorded files alone: at the excited lines of the steady periods of each fitting
multisine, F_k = (k - w_k^2 m + i w_k c) X_k + k3 (x^3)_k by linear least squares (exact
derivatives, no filter; the lines where the response stands 30x above the noise floor of
the unexcited lines), one estimate per period, reported as mean and standard error.
"""

import argparse
import json
import math
import os

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline

SAMPLE_HZ = 1250.0
MASS_KG = 0.85
DAMPING_NS_PER_M = 9.5
STIFFNESS_N_PER_M = 4.1e4  # linear mode near 35 Hz
CUBIC_N_PER_M3 = 5.5e9  # 30 % of the linear force at 1.5 mm
VOLTS_PER_NEWTON = 1.0 / 25.0
VOLTS_PER_METRE = 1.0 / 4e-4
FORCE_NOISE = 0.004  # of the force RMS
DISPLACEMENT_NOISE = 0.003  # of the displacement RMS
PERIOD_SAMPLES = 2048
PERIODS = 5
BAND_EDGE = SAMPLE_HZ / 3.0


def multisine(rng, level_n):
    """Odd random-phase multisine up to a third of the sampling rate: lines and phases."""
    df = SAMPLE_HZ / PERIOD_SAMPLES
    lines = np.arange(1, int(BAND_EDGE / df), 2) * df
    lines = lines[lines >= 1.0]
    amplitude = np.full(lines.size, 1.0)
    return lines, amplitude, rng.uniform(0, 2 * math.pi, lines.size), level_n


def filtered_noise(rng, level_n):
    """Tones at random frequencies under a smooth (4th-order Butterworth-like) low-pass."""
    lines = rng.uniform(1.0, BAND_EDGE * 1.2, 400)
    amplitude = rng.rayleigh(1.0, lines.size) / np.sqrt(1.0 + (lines / BAND_EDGE) ** 8)
    return lines, amplitude, rng.uniform(0, 2 * math.pi, lines.size), level_n


def force_of(excitation):
    lines, amplitude, phase, level = excitation
    w = 2 * math.pi * lines
    scale = level / math.sqrt(0.5 * float(np.sum(amplitude**2)))

    def force(t):
        t = np.atleast_1d(t)
        return scale * (amplitude[None, :] * np.cos(w[None, :] * t[:, None] + phase[None, :])).sum(axis=1)

    return force


def respond(force, t):
    def rhs(time, y):
        x, v = y
        f = force(time)[0]
        return [v, (f - DAMPING_NS_PER_M * v - STIFFNESS_N_PER_M * x - CUBIC_N_PER_M3 * x**3) / MASS_KG]

    sol = solve_ivp(rhs, (t[0], t[-1]), [0.0, 0.0], method="DOP853", t_eval=t, rtol=1e-10, atol=1e-14,
                    max_step=0.25 / SAMPLE_HZ)
    if not sol.success:
        raise SystemExit(f"solve_ivp failed: {sol.message}")
    return sol.y[0]


def simulate(force, t, mass, c, k, k3):
    """Response of the oscillator (any consistent units) to force(t) from rest."""

    def rhs(time, y):
        x, v = y
        return [v, (force(time) - c * v - k * x - k3 * x**3) / mass]

    sol = solve_ivp(rhs, (t[0], t[-1]), [0.0, 0.0], method="DOP853", t_eval=t, rtol=1e-10, atol=1e-14,
                    max_step=0.25 / SAMPLE_HZ)
    if not sol.success:
        raise SystemExit(f"solve_ivp failed: {sol.message}")
    return sol.y[0]


def scored_nrmse(measured, predicted):
    """NRMSE as nrev scores a force-driven test: after the first 5 %, over the spread."""
    start = int(math.ceil(0.05 * measured.size))
    m, p = measured[start:], predicted[start:]
    return float(np.sqrt(np.mean((m - p) ** 2)) / np.std(m))


def frequency_domain_reference(records):
    """(m, c, k, k3) from the steady periods of multisine records [(f, x, lines_hz)]."""
    estimates = []
    for f, x, lines in records:
        bins = np.rint(lines * PERIOD_SAMPLES / SAMPLE_HZ).astype(int)
        w = 2 * math.pi * bins * SAMPLE_HZ / PERIOD_SAMPLES
        for period in range(1, PERIODS):
            span = slice(period * PERIOD_SAMPLES, (period + 1) * PERIOD_SAMPLES)
            spectrum = np.fft.rfft(x[span])
            # Lines where the response stands clear of the noise (the even, unexcited lines
            # give its floor): elsewhere the regressor noise would bias the estimate.
            floor = np.median(np.abs(spectrum[2::2]))
            keep = np.abs(spectrum[bins]) > 30.0 * floor
            F = np.fft.rfft(f[span])[bins][keep]
            X = spectrum[bins][keep]
            X3 = np.fft.rfft(x[span] ** 3)[bins][keep]
            w_kept = w[keep]
            # columns: m, c, k, k3
            A = np.stack([-(w_kept**2) * X, 1j * w_kept * X, X, X3], axis=1)
            A_real = np.concatenate([A.real, A.imag])
            b_real = np.concatenate([F.real, F.imag])
            scale = np.linalg.norm(A_real, axis=0)
            beta, *_ = np.linalg.lstsq(A_real / scale, b_real, rcond=None)
            estimates.append(beta / scale)
    e = np.array(estimates)
    return e.mean(axis=0), e.std(axis=0, ddof=1) / math.sqrt(len(e))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out")
    parser.add_argument("--seed", type=int, required=True)
    parser.add_argument("--gain-force", type=float, default=VOLTS_PER_NEWTON)
    parser.add_argument("--gain-displacement", type=float, default=VOLTS_PER_METRE)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    gf, gx = args.gain_force, args.gain_displacement
    os.makedirs(args.out, exist_ok=True)
    # (kind, force RMS N, role): three levels, the stiffening shows at the top one.
    plan = [
        ("multisine", 8.0, "fit"),
        ("multisine", 25.0, "fit"),
        ("multisine", 45.0, "fit"),
        ("noise", 15.0, "fit"),
        ("noise", 40.0, "validation"),
        ("multisine", 35.0, "validation"),
    ]
    toml = [
        'name = "oscillator"\n[nominal]\nmodel = "inertia"\n[drive]\ninput = "force"\n'
        '[columns]\nforce = "force_v"\ndisplacement = "displacement_v"\n'
        '[[config]]\nname = "box"\ninertance_kg = 1.0\n'
    ]
    best = {}
    multisines = []
    n = PERIOD_SAMPLES * PERIODS
    t = np.arange(n) / SAMPLE_HZ
    for k, (kind, level, role) in enumerate(plan):
        excitation = (multisine if kind == "multisine" else filtered_noise)(rng, level)
        lines_hz = excitation[0]
        force = force_of(excitation)
        f = force(t)
        x = respond(force, t)
        noise_x = DISPLACEMENT_NOISE * np.std(x) * rng.standard_normal(n)
        noise_f = FORCE_NOISE * np.std(f) * rng.standard_normal(n)
        file = f"{kind}_{k}_{level:g}n.csv"
        with open(os.path.join(args.out, file), "w") as out:
            out.write("time_s,force_v,displacement_v\n")
            for row in zip(t, gf * (f + noise_f), gx * (x + noise_x)):
                out.write(f"{row[0]:.7f},{row[1]:.7e},{row[2]:.7e}\n")
        toml.append(f'[[recording]]\nfile = "{file}"\nconfig = "box"\nrole = "{role}"\n')
        # What the files hold (rounded as written), in volts.
        data = np.loadtxt(os.path.join(args.out, file), delimiter=",", skiprows=1)
        f_v, x_v = data[:, 1], data[:, 2]
        if role == "validation":
            # The true model (in volts: force gain over displacement gain) from the recorded force.
            true_x = simulate(CubicSpline(t, f_v), t, MASS_KG * gf / gx, DAMPING_NS_PER_M * gf / gx,
                              STIFFNESS_N_PER_M * gf / gx, CUBIC_N_PER_M3 * gf / gx**3)
            best[file] = scored_nrmse(x_v, true_x)
        elif kind == "multisine":
            multisines.append((f_v, x_v, lines_hz))
    with open(os.path.join(args.out, "campaign.toml"), "w") as out:
        out.write("".join(toml))
    # Parameters in the files' units: force in volts, displacement in volts.
    reference, reference_se = frequency_domain_reference(multisines)
    per = {"mass": gf / gx, "c": gf / gx, "k": gf / gx, "k3": gf / gx**3}
    truth = {
        "inertance_kg": MASS_KG * per["mass"],
        "params": {
            "viscous_damping": {"c_ns_per_m": DAMPING_NS_PER_M * per["c"]},
            "parasitic_stiffness": {"k_n_per_m": STIFFNESS_N_PER_M * per["k"]},
            "cubic_stiffness": {"k3_n_per_m3": CUBIC_N_PER_M3 * per["k3"]},
        },
        "best_nrmse_validation": best,
        "reference": dict(zip(["inertance_kg", "c_ns_per_m", "k_n_per_m", "k3_n_per_m3"], reference.tolist())),
        "reference_standard_error": dict(
            zip(["inertance_kg", "c_ns_per_m", "k_n_per_m", "k3_n_per_m3"], reference_se.tolist())
        ),
    }
    with open(os.path.join(args.out, "truth.json"), "w") as out:
        json.dump(truth, out, indent=1)


if __name__ == "__main__":
    main()
