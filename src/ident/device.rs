//! The device model of `nrev diagnose`: the nominal law of Eq. (5) plus candidate effects
//! ([`super::effects`]), evaluated on a recording's prescribed motion.
//!
//! $$ F = b_c\,\ddot q + \Big(f_f + \sum_e \Phi_e\Big)\mathrm{sign}\,\dot q + \sum_e G_e(q,\dot q) $$
//!
//! with $b_c$ the inertance of the recording's configuration $c$, $f_f$ the Coulomb level
//! (zero and not fitted for a pure-inertia nominal), $\Phi_e$ the friction levels and $G_e$
//! the smooth forces of the law effects. Without a path effect the stroke is the driven
//! terminal's motion, $q = x$; a path effect simulates $q$ and returns the transmitted
//! force; sensor effects then act on the force channel.
//!
//! Simulated strokes take the set-valued Coulomb step of Moreau's time stepping
//! ([`friction_step`]): no regularisation, sticking handled exactly at the step level.

use super::campaign::Drive;
use super::effects::{Effect, Law, Part, State, friction_step};
use super::motion::Motion;

/// Parameters of a device model: inertance per configuration, Coulomb level, and each
/// effect's parameters (in the order of the model's effects).
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// Inertance per configuration (kg).
    pub inertance_kg: Vec<f64>,
    /// Coulomb level (N).
    pub coulomb_n: f64,
    /// Parameters of each effect.
    pub effects: Vec<Vec<f64>>,
}

/// Predict the measured output of `motion` with `effects` and `params` into `out`: the
/// recorded force of a displacement-driven test, the displacement of a force-driven one.
pub fn predict(effects: &[&dyn Effect], params: &Params, motion: &Motion, out: &mut Vec<f64>) {
    match motion.drive {
        Drive::Displacement => predict_force(effects, params, motion, out),
        Drive::Force => respond(effects, params, motion, out),
    }
}

/// The law of `motion`'s configuration: inertance, Coulomb level and the law effects.
fn law_of<'a>(effects: &[&'a dyn Effect], params: &'a Params, motion: &Motion) -> Law<'a> {
    Law {
        inertance_kg: params.inertance_kg[motion.config],
        coulomb_n: params.coulomb_n,
        terms: effects
            .iter()
            .zip(&params.effects)
            .filter(|(e, _)| e.part() == Part::Law)
            .map(|(e, p)| (*e, p.as_slice()))
            .collect(),
    }
}

/// The recorded force of a displacement-driven `motion`.
fn predict_force(effects: &[&dyn Effect], params: &Params, motion: &Motion, out: &mut Vec<f64>) {
    let delay_s: f64 = effects.iter().zip(&params.effects).map(|(e, p)| e.delay_s(p)).sum();
    let delayed;
    let motion = if delay_s > 0.0 {
        delayed = motion.delayed(delay_s);
        &delayed
    } else {
        motion
    };
    out.clear();
    out.resize(motion.len(), 0.0);
    let law = law_of(effects, params, motion);
    match effects.iter().zip(&params.effects).find(|(e, _)| e.part() == Part::Path) {
        Some((path, p)) => path.transmit(p, motion, &law, out),
        None => {
            for (i, f) in out.iter_mut().enumerate() {
                *f = law.force_n(&State {
                    displacement_m: motion.displacement_m[i],
                    velocity_mps: motion.velocity_mps[i],
                    accel_mps2: motion.accel_mps2[i],
                    omega_rad_s: motion.omega_rad_s,
                });
            }
        }
    }
    for (e, p) in effects.iter().zip(&params.effects) {
        if e.part() == Part::Sensor {
            e.sense(p, motion, out);
        }
    }
}

/// Sub-steps per sample that resolve the law's own dynamics (its stiffness and damping
/// with the inertance, estimated by finite differences at a few recorded states).
fn law_substeps(law: &Law, motion: &Motion) -> usize {
    let spread = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(f64::MIN_POSITIVE);
    let (dq, du) = (1e-3 * spread(&motion.displacement_m), 1e-3 * spread(&motion.velocity_mps));
    let mut fastest = 0.0f64;
    for i in (0..motion.len()).step_by(motion.len() / 32 + 1) {
        let at = |q: f64, u: f64| {
            law.smooth_n(&State {
                displacement_m: q,
                velocity_mps: u,
                accel_mps2: 0.0,
                omega_rad_s: motion.omega_rad_s,
            })
        };
        let (q, u) = (motion.displacement_m[i], motion.velocity_mps[i]);
        let stiffness = (at(q + dq, u) - at(q - dq, u)) / (2.0 * dq);
        let damping = (at(q, u + du) - at(q, u - du)) / (2.0 * du);
        fastest = fastest.max((stiffness.abs() / law.inertance_kg).sqrt()).max(damping.abs() / law.inertance_kg);
    }
    motion.substeps(fastest).unwrap_or(64)
}

/// The displacement response of a force-driven `motion` to its recorded force (output
/// error: no derivative of the measured motion is fitted). The force the device feels is
/// the recorded one with the sensor effects undone (read τ later, offset removed),
/// interpolated between samples by Catmull–Rom cubics (a linear interpolation would
/// low-pass it by (ωΔt)²/12, 0.3 % at a tenth of the sampling rate). The stroke starts
/// from the first sample's smoothed state and takes Störmer–Verlet sub-steps
/// (kick–drift–kick, second order: a first-order symplectic step shifts the response by
/// a sub-step), each half kick the set-valued Coulomb step ([`friction_step`]).
fn respond(effects: &[&dyn Effect], params: &Params, motion: &Motion, out: &mut Vec<f64>) {
    let n = motion.len();
    out.clear();
    out.resize(n, 0.0);
    let law = law_of(effects, params, motion);
    let delay_samples: f64 = effects.iter().zip(&params.effects).map(|(e, p)| e.delay_s(p)).sum::<f64>() / motion.dt_s;
    let mut felt: Vec<f64> = (0..n).map(|i| catmull_rom(&motion.force_n, i as f64 + delay_samples)).collect();
    for (e, p) in effects.iter().zip(&params.effects) {
        if e.part() == Part::Sensor {
            e.unsense(p, &mut felt);
        }
    }
    let n_sub = law_substeps(&law, motion);
    let h = motion.dt_s / n_sub as f64;
    let (mut q, mut u, mut a) = (motion.displacement_m[0], motion.velocity_mps[0], motion.accel_mps2[0]);
    let b = law.inertance_kg;
    let kick = |q: f64, u: f64, a: f64, force: f64, h: f64| -> f64 {
        let st = State { displacement_m: q, velocity_mps: u, accel_mps2: a, omega_rad_s: motion.omega_rad_s };
        friction_step(b, u, force - law.smooth_n(&st), law.friction_n(&st), 0.0, h)
    };
    out[0] = q;
    let mut force = felt[0];
    for i in 0..n - 1 {
        for s in 1..=n_sub {
            let next = catmull_rom(&felt, i as f64 + s as f64 / n_sub as f64);
            let u_half = kick(q, u, a, force, 0.5 * h);
            q += h * u_half;
            // The second half kick sees the velocity it ends with (a predictor, then the
            // kick again): velocity-dependent forces stay second order.
            let predicted = kick(q, u_half, a, next, 0.5 * h);
            let st =
                State { displacement_m: q, velocity_mps: predicted, accel_mps2: a, omega_rad_s: motion.omega_rad_s };
            let u_new = friction_step(b, u_half, next - law.smooth_n(&st), law.friction_n(&st), 0.0, 0.5 * h);
            a = (u_new - u) / h;
            u = u_new;
            force = next;
        }
        out[i + 1] = q;
    }
}

/// `values` at fractional index `at` (clamped to the record), by Catmull–Rom cubics.
fn catmull_rom(values: &[f64], at: f64) -> f64 {
    let last = values.len() - 1;
    let at = at.clamp(0.0, last as f64);
    let k = (at.floor() as usize).min(last);
    let t = at - k as f64;
    let pick = |j: isize| values[(k as isize + j).clamp(0, last as isize) as usize];
    let (p0, p1, p2, p3) = (pick(-1), pick(0), pick(1), pick(2));
    p1 + 0.5 * t * (p2 - p0)
        + t * t * (p0 - 2.5 * p1 + 2.0 * p2 - 0.5 * p3)
        + t * t * t * (-0.5 * p0 + 1.5 * p1 - 1.5 * p2 + 0.5 * p3)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn friction_step_sticks_when_friction_can_hold_and_slips_otherwise() {
        // 1 kg, 1 ms: a 50 N push against 100 N of friction is held ...
        assert_eq!(friction_step(1.0, 0.0, 50.0, 100.0, 0.0, 1e-3), 0.0);
        // ... a 150 N push slips with the net 50 N.
        assert!((friction_step(1.0, 0.0, 150.0, 100.0, 0.0, 1e-3) - 0.05).abs() < 1e-15);
        // Moving at 1 m/s, friction decelerates at 100 m/s².
        assert!((friction_step(1.0, 1.0, 0.0, 100.0, 0.0, 1e-3) - 0.9).abs() < 1e-12);
        // Relative to a moving reference, the mass is dragged along.
        assert_eq!(friction_step(1.0, 0.0, 0.0, 1e4, 2.0, 1e-3), 2.0);
    }
}

#[cfg(test)]
mod path_tests {
    use super::*;
    use crate::ident::effects::by_name;
    use std::f64::consts::TAU;

    /// A 10 Hz, 0.1 mm sinusoid sampled at 2 kHz.
    pub fn sinusoid() -> Motion {
        let (w, x0) = (TAU * 10.0, 1e-4);
        let t: Vec<f64> = (0..2000).map(|i| i as f64 / 2000.0).collect();
        Motion {
            file: "s".into(),
            config: 0,
            dt_s: 1.0 / 2000.0,
            displacement_m: t.iter().map(|t| x0 * (w * t).sin()).collect(),
            velocity_mps: t.iter().map(|t| x0 * w * (w * t).cos()).collect(),
            accel_mps2: t.iter().map(|t| -x0 * w * w * (w * t).sin()).collect(),
            omega_rad_s: w,
            force_n: vec![0.0; t.len()],
            drive: Drive::Displacement,
            output: vec![0.0; t.len()],
            // Away from the reversals, as Motion::new scores.
            scored: (100..2000).filter(|&i| ((w * i as f64 / 2000.0).cos()).abs() > 0.01).collect(),
            output_spread: 1.0,
            time_s: t,
        }
    }

    /// A force-driven linear oscillator (m = 0.85 kg, c = 9.5 N·s/m, k = 4.1·10⁴ N/m,
    /// mode at 35 Hz) under a 30 Hz force sampled at 1250 Hz, started on its steady state:
    /// the simulated response stays on the closed-form one to 2·10⁻⁴ of its amplitude
    /// (a first-order step would lead it by a sub-step, 1.9 % at 30 Hz).
    #[test]
    fn force_driven_response_follows_the_closed_form_oscillator() {
        let (mass, c, k, hz, dt) = (0.85, 9.5, 4.1e4, 30.0, 1.0 / 1250.0);
        let w = TAU * hz;
        let response = num_complex_response(mass, c, k, w);
        let t: Vec<f64> = (0..2500).map(|i| i as f64 * dt).collect();
        let x = |t: f64| response.0 * (w * t + response.1).cos();
        let v = |t: f64| -response.0 * w * (w * t + response.1).sin();
        let motion = Motion {
            file: "f".into(),
            config: 0,
            dt_s: dt,
            displacement_m: t.iter().map(|&t| x(t)).collect(),
            velocity_mps: t.iter().map(|&t| v(t)).collect(),
            accel_mps2: t.iter().map(|&t| -w * w * x(t)).collect(),
            omega_rad_s: w,
            force_n: t.iter().map(|&t| (w * t).cos()).collect(),
            drive: Drive::Force,
            output: t.iter().map(|&t| x(t)).collect(),
            scored: (0..t.len()).collect(),
            output_spread: 1.0,
            time_s: t.clone(),
        };
        let effects = [by_name("viscous_damping").unwrap(), by_name("parasitic_stiffness").unwrap()];
        let params = Params { inertance_kg: vec![mass], coulomb_n: 0.0, effects: vec![vec![c], vec![k]] };
        let mut out = Vec::new();
        predict(&effects, &params, &motion, &mut out);
        let worst = out.iter().zip(&motion.output).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(worst < 2e-4 * response.0, "{:.3e} of the amplitude", worst / response.0);
    }

    /// Amplitude and phase of x for a unit force cos ωt on m x'' + c x' + k x.
    fn num_complex_response(mass: f64, c: f64, k: f64, w: f64) -> (f64, f64) {
        let (re, im) = (k - mass * w * w, c * w);
        (1.0 / re.hypot(im), -im.atan2(re))
    }

    /// Stiff paths reproduce the rigid law. They are checked without friction: with it,
    /// each friction reversal rings the joint, the contact or the mount (whose mode
    /// carries the inertance too) for a few samples, as it should.
    #[test]
    fn path_effects_tend_to_the_rigid_law() {
        let m = sinusoid();
        for (name, p, coulomb_n) in [
            ("series_compliance", vec![1e12, 1e5], 0.0),
            // The 400 Hz, ζ = 0.5 contact of the 1000 kg inertance.
            ("backlash", vec![1e-9, 6.3e9, 2.5e6], 0.0),
            ("rig_resonance", vec![1.0, 1e12, 0.5], 0.0),
        ] {
            let base = Params { inertance_kg: vec![1000.0], coulomb_n, effects: vec![] };
            let mut rigid = Vec::new();
            predict(&[], &base, &m, &mut rigid);
            let e = by_name(name).unwrap();
            let mut out = Vec::new();
            predict(&[e], &Params { effects: vec![p], ..base.clone() }, &m, &mut out);
            let worst = m.scored.iter().map(|&i| (out[i] - rigid[i]).abs()).fold(0.0, f64::max);
            // Against the 395 N amplitude of the inertial force; the backlash contact, which
            // only pushes, drops to zero for about one sample where the force changes sign.
            assert!(worst < 0.035 * 395.0, "{name}: {worst} N off the rigid law");
        }
    }
}
