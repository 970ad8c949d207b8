//! Generator of bench campaigns with hidden effects, in the paper's layout (§2):
//! no-disc friction tests below 1 Hz at 0.1–0.5 mm, 2- and 4-disc tests from 1 to 20 Hz at
//! 0.1–0.2 mm, 2 kHz sampling, force noise 0.5% of its RMS plus 3 N, displacement noise
//! 0.2 µm. True inertances are off the campaign.toml values by up to ±6% and the true
//! friction is drawn from 350–650 N, so a diagnosis must calibrate before naming physics.
//!
//! The physics is written here independently of nrev's `ident` code: static effects in
//! closed form on the analytic motion (the sensor delay evaluates the whole law at t − τ),
//! dynamic ones (series compliance, backlash in a 400 Hz, ζ = 0.5 contact, rig resonance)
//! by the set-valued Coulomb step with 64 sub-steps per sample on the analytic motion (nrev uses 4–64 on the
//! measured one).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;
use std::fmt::Write;
use std::path::Path;

/// A hidden effect and its true parameters (names as in nrev's library).
#[derive(Debug, Clone)]
pub struct Hidden {
    pub name: &'static str,
    pub params: Vec<(&'static str, f64)>,
}

/// What a campaign was generated with.
#[derive(Debug, Clone)]
pub struct Truth {
    pub friction_n: f64,
    pub inertance_kg: [f64; 3],
    pub hidden: Vec<Hidden>,
}

const CONFIGS: [(&str, f64); 3] = [("no-disc", 150.0), ("2-disc", 1030.0), ("4-disc", 1860.0)];
const SAMPLE_HZ: f64 = 2000.0;
const SUBSTEPS: usize = 64;
const SERIES_JOINT_DAMPING: f64 = 0.02;

fn uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
}

fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let u = |r: &mut ChaCha8Rng| ((r.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
    (-2.0 * u(rng).ln()).sqrt() * (TAU * u(rng)).cos()
}

/// Draw the parameters of effect `name`.
pub fn draw(name: &'static str, rng: &mut ChaCha8Rng, friction_n: f64) -> Hidden {
    let params = match name {
        "viscous_damping" => vec![("c_ns_per_m", uniform(rng, 4e3, 1.2e4))],
        "stribeck_friction" => {
            vec![("static_n", friction_n * uniform(rng, 1.4, 1.8)), ("stribeck_velocity_mps", uniform(rng, 3e-4, 1e-3))]
        }
        "load_dependent_friction" => vec![("mu", uniform(rng, 0.05, 0.15))],
        "hysteretic_damping" => vec![("h_n_per_m", uniform(rng, 4e5, 1.2e6))],
        "parasitic_stiffness" => vec![("k_n_per_m", uniform(rng, 3e5, 1e6))],
        "series_compliance" => vec![("k_series_n_per_m", 1860.0 * (TAU * uniform(rng, 50.0, 90.0)).powi(2))],
        "backlash" => vec![("gap_m", uniform(rng, 2e-6, 6e-6))],
        "rig_resonance" => {
            let m = uniform(rng, 500.0, 1500.0);
            vec![
                ("base_mass_kg", m),
                ("base_stiffness_n_per_m", m * (TAU * uniform(rng, 40.0, 70.0)).powi(2)),
                ("base_damping_ratio", uniform(rng, 0.03, 0.1)),
            ]
        }
        "sensor_delay" => vec![("delay_s", uniform(rng, 3e-4, 1.5e-3))],
        "force_offset" => {
            vec![("offset_n", uniform(rng, 30.0, 80.0) * if rng.next_u64().is_multiple_of(2) { 1.0 } else { -1.0 })]
        }
        "cubic_stiffness" => vec![("k3_n_per_m3", uniform(rng, 5e11, 1.5e12))],
        other => panic!("no generator for {other}"),
    };
    Hidden { name, params }
}

fn param(truth: &Truth, effect: &str, name: &str) -> Option<f64> {
    truth.hidden.iter().find(|h| h.name == effect).and_then(|h| h.params.iter().find(|p| p.0 == name)).map(|p| p.1)
}

/// The device law in its own stroke (q, v, a) at excitation ω.
fn law(truth: &Truth, b: f64, q: f64, v: f64, a: f64, omega: f64) -> (f64, f64) {
    let mut friction = truth.friction_n;
    if let (Some(fs), Some(vs)) =
        (param(truth, "stribeck_friction", "static_n"), param(truth, "stribeck_friction", "stribeck_velocity_mps"))
    {
        friction += (fs - truth.friction_n) * (-(v / vs).powi(2)).exp();
    }
    if let Some(mu) = param(truth, "load_dependent_friction", "mu") {
        friction += mu * (b * a).abs();
    }
    let mut smooth = 0.0;
    smooth += param(truth, "viscous_damping", "c_ns_per_m").unwrap_or(0.0) * v;
    smooth += param(truth, "hysteretic_damping", "h_n_per_m").unwrap_or(0.0) / omega * v;
    smooth += param(truth, "parasitic_stiffness", "k_n_per_m").unwrap_or(0.0) * q;
    smooth += param(truth, "cubic_stiffness", "k3_n_per_m3").unwrap_or(0.0) * q.powi(3);
    (friction.max(0.0), smooth)
}

fn step(mass: f64, u: f64, force: f64, friction: f64, reference: f64, h: f64) -> f64 {
    let free = u + h * force / mass - reference;
    let hold = h * friction / mass;
    if free.abs() <= hold { reference } else { reference + free - hold * free.signum() }
}

/// Force transmitted at the sample times for the motion x = X sin(ωt + φ).
fn transmitted(truth: &Truth, b: f64, amplitude: f64, omega: f64, n: usize) -> Vec<f64> {
    let phase = 0.3;
    let motion = |t: f64| {
        let s = (omega * t + phase).sin();
        let c = (omega * t + phase).cos();
        (amplitude * s, amplitude * omega * c, -amplitude * omega * omega * s)
    };
    let rigid = |t: f64| {
        let (x, v, a) = motion(t);
        let (friction, smooth) = law(truth, b, x, v, a, omega);
        b * a + friction * v.signum() + smooth
    };
    let dt = 1.0 / SAMPLE_HZ;
    let h = dt / SUBSTEPS as f64;
    let mut out = vec![0.0; n];
    out[0] = rigid(0.0);
    if let Some(k) = param(truth, "series_compliance", "k_series_n_per_m") {
        let c = 2.0 * SERIES_JOINT_DAMPING * (k * b).sqrt();
        let (x0, v0, _) = motion(0.0);
        let (mut q, mut u, mut a) = (x0 - out[0] / k, v0, 0.0);
        for (i, f) in out.iter_mut().enumerate().skip(1) {
            for s in 1..=SUBSTEPS {
                let (x, v, _) = motion(((i - 1) * SUBSTEPS + s) as f64 * h);
                let spring = k * (x - q) + c * (v - u);
                let (friction, smooth) = law(truth, b, q, u, a, omega);
                let un = step(b, u, spring - smooth, friction, 0.0, h);
                a = (un - u) / h;
                u = un;
                q += h * u;
                *f = spring;
            }
        }
    } else if let Some(gap) = param(truth, "backlash", "gap_m") {
        // Dead band in a stiff, well-damped contact: mode at 400 Hz, damping ratio 0.5.
        let half = 0.5 * gap;
        let omega_c = TAU * 400.0;
        let (k, c) = (b * omega_c * omega_c, b * omega_c);
        let side = if out[0] < 0.0 { -1.0 } else { 1.0 };
        let (x0, v0, _) = motion(0.0);
        let (mut q, mut u, mut a) = (x0 - side * (half + out[0].abs() / k), v0, 0.0);
        for (i, f) in out.iter_mut().enumerate().skip(1) {
            for s in 1..=SUBSTEPS {
                let (x, v, _) = motion(((i - 1) * SUBSTEPS + s) as f64 * h);
                let delta = x - q;
                let mut contact = 0.0;
                if delta.abs() > half {
                    contact = k * (delta - half * delta.signum()) + c * (v - u);
                    if contact * delta.signum() <= 0.0 {
                        contact = 0.0;
                    }
                }
                let (friction, smooth) = law(truth, b, q, u, a, omega);
                let un = step(b, u, contact - smooth, friction, 0.0, h);
                a = (un - u) / h;
                u = un;
                q += h * u;
                *f = contact;
            }
        }
    } else if let Some(m) = param(truth, "rig_resonance", "base_mass_kg") {
        let k = param(truth, "rig_resonance", "base_stiffness_n_per_m").unwrap();
        let c = 2.0 * param(truth, "rig_resonance", "base_damping_ratio").unwrap() * (k * m).sqrt();
        let (mut y, mut u, mut relative_accel) = (out[0] / k, 0.0, 0.0);
        for (i, f) in out.iter_mut().enumerate().skip(1) {
            for s in 1..=SUBSTEPS {
                let (x, v, a) = motion(((i - 1) * SUBSTEPS + s) as f64 * h);
                let (friction, smooth) = law(truth, b, x - y, v - u, relative_accel, omega);
                let un = step(m + b, u, b * a + smooth - c * u - k * y, friction, v, h);
                let base_accel = (un - u) / h;
                relative_accel = a - base_accel;
                u = un;
                y += h * u;
                *f = m * base_accel + c * u + k * y;
            }
        }
    } else {
        let delay = param(truth, "sensor_delay", "delay_s").unwrap_or(0.0);
        for (i, f) in out.iter_mut().enumerate() {
            *f = rigid(i as f64 * dt - delay);
        }
    }
    let offset = param(truth, "force_offset", "offset_n").unwrap_or(0.0);
    out.iter_mut().for_each(|f| *f += offset);
    out
}

/// The recording plan: (config index, amplitude m, frequency Hz). `full` is the paper's
/// layout (≈50 recordings); otherwise a reduced one (≈20) for the blind suite.
fn plan(full: bool) -> Vec<(usize, f64, f64)> {
    let mut plan = Vec::new();
    let (friction_amplitudes, friction_freqs): (&[f64], &[f64]) =
        if full { (&[0.1, 0.2, 0.3, 0.4, 0.5], &[0.2, 0.5, 0.8]) } else { (&[0.1, 0.3, 0.5], &[0.3, 0.8]) };
    for &a in friction_amplitudes {
        for &f in friction_freqs {
            plan.push((0, a * 1e-3, f));
        }
    }
    let (disc_amplitudes, disc_freqs): (&[f64], &[f64]) = if full {
        (&[0.1, 0.2], &[1.0, 2.0, 4.0, 6.0, 8.0, 11.0, 14.0, 17.0, 20.0])
    } else {
        (&[0.1, 0.2], &[1.0, 5.0, 10.0, 20.0])
    };
    for config in [1, 2] {
        for &a in disc_amplitudes {
            for &f in disc_freqs {
                plan.push((config, a * 1e-3, f));
            }
        }
    }
    plan
}

/// Write a campaign with `hidden` effects (names) into `dir`; returns its truth.
pub fn write(dir: &Path, seed: u64, hidden: &[&'static str], full: bool) -> Truth {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let friction_n = uniform(&mut rng, 350.0, 650.0);
    let mut inertance_kg = [0.0; 3];
    for (k, (_, nominal)) in CONFIGS.iter().enumerate() {
        inertance_kg[k] = nominal * uniform(&mut rng, 0.94, 1.06);
    }
    let hidden: Vec<Hidden> = hidden.iter().map(|name| draw(name, &mut rng, friction_n)).collect();
    let truth = Truth { friction_n, inertance_kg, hidden };
    let mut toml = String::from("name = \"synthetic\"\n[nominal]\nmodel = \"inerter_coulomb\"\nfriction_n = 500.0\n");
    for (name, nominal) in CONFIGS {
        let _ = write!(toml, "[[config]]\nname = \"{name}\"\ninertance_kg = {nominal}\n");
    }
    for (config, amplitude, frequency) in plan(full) {
        let duration = (1.0f64).max(2.0 / frequency);
        let n = (duration * SAMPLE_HZ) as usize;
        let omega = TAU * frequency;
        let force = transmitted(&truth, truth.inertance_kg[config], amplitude, omega, n);
        let rms = (force.iter().map(|f| f * f).sum::<f64>() / n as f64).sqrt();
        let file = format!("{}_x{:.0}um_f{frequency}hz.csv", CONFIGS[config].0, amplitude * 1e6);
        let mut text = String::from("time_s,displacement_m,force_n\n");
        for (i, f) in force.iter().enumerate() {
            let t = i as f64 / SAMPLE_HZ;
            let x = amplitude * (omega * t + 0.3).sin() + 0.2e-6 * gaussian(&mut rng);
            let noisy = f + (0.005 * rms + 3.0) * gaussian(&mut rng);
            let _ = writeln!(text, "{t:.6},{x:.9e},{noisy:.4}");
        }
        std::fs::write(dir.join(&file), text).unwrap();
        let _ = write!(toml, "[[recording]]\nfile = \"{file}\"\nconfig = \"{}\"\n", CONFIGS[config].0);
    }
    std::fs::write(dir.join("campaign.toml"), toml).unwrap();
    truth
}
