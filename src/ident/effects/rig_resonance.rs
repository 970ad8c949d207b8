//! `rig_resonance`: the measuring terminal's base moves on its mounts (a test-rig mode),
//! so the device stroke is $q = x - y$ with $y$ the base motion.
//!
//! $$ m_b\ddot y + c_b\dot y + k_b y = F,\qquad
//!    F = b(\ddot x - \ddot y) + \Phi\,\mathrm{sign}(\dot x - \dot y) + G(q, \dot q), $$
//!
//! with `base_mass_kg` = $m_b$, `base_stiffness_n_per_m` = $k_b$,
//! `base_damping_ratio` = $\zeta_b$, $c_b = 2\zeta_b\sqrt{k_b m_b}$; the load cell between
//! device and base records $F$. Eliminating $F$:
//! $(m_b + b)\ddot y = b\ddot x + \Phi\,\mathrm{sign}(\dot x - \dot y) + G - c_b\dot y - k_b y$,
//! stepped with the set-valued Coulomb step on the relative velocity: symplectic
//! sub-steps when the base mode $\sqrt{k_b/m_b}$ can be resolved ([`Motion::substeps`]),
//! otherwise 64 sub-steps with the mount force taken at the end of the step (implicit:
//! a base too light to resolve is a massless spring, as far as the samples can tell). With $m_b \to 0$ it
//! reduces to a series spring $k_b$: the base mass and its damping are what tell a rig
//! mode apart.

use super::super::motion::{Hermite, Motion};
use super::{Effect, Law, Param, Part, Scales, State, friction_step, log_spaced};
use crate::ident::units::Dim;
use std::f64::consts::TAU;

/// The `rig_resonance` path effect: the measuring terminal's base moving on its mounts.
pub struct RigResonance;

/// Base masses the fit starts from, as fractions of the largest inertance.
const START_MASS_FRACTIONS: [f64; 4] = [0.01, 0.3, 1.0, 3.0];

const PARAMS: &[Param] = &[
    Param { name: "base_mass_kg", lower: 1e-9, upper: 1e15, log: true, dim: Dim::MASS },
    Param { name: "base_stiffness_n_per_m", lower: 1e-9, upper: 1e15, log: true, dim: Dim::STIFFNESS },
    Param { name: "base_damping_ratio", lower: 1e-3, upper: 2.0, log: true, dim: Dim::NONE },
];

impl Effect for RigResonance {
    fn name(&self) -> &'static str {
        "rig_resonance"
    }
    fn meaning(&self) -> &'static str {
        "the measuring terminal's base moves on its mounts (a test-rig mode)"
    }
    fn part(&self) -> Part {
        Part::Path
    }
    fn params(&self) -> &'static [Param] {
        PARAMS
    }
    fn starts(&self, s: &Scales) -> Vec<Vec<f64>> {
        let mut starts = Vec::new();
        for mass in START_MASS_FRACTIONS {
            for multiple in log_spaced(1.5, 12.0, 5) {
                for zeta in [0.05, 0.3] {
                    let m = mass * s.inertance_kg[1];
                    starts.push(vec![m, m * (TAU * multiple * s.max_excitation_hz).powi(2), zeta]);
                }
            }
        }
        // The coupled mode (base and device inertance together) where the residual rings.
        if let Some((hz, inertance_kg)) = s.residual_mode {
            for mass in START_MASS_FRACTIONS {
                let m = mass * s.inertance_kg[1];
                starts.push(vec![m, (m + inertance_kg) * (TAU * hz).powi(2), 0.05]);
            }
        }
        starts
    }
    fn scale(&self, s: &Scales) -> Vec<f64> {
        vec![s.inertance_kg[1], s.inertance_kg[1] * (TAU * 3.0 * s.max_excitation_hz).powi(2), 0.05]
    }
    fn transmit(&self, p: &[f64], motion: &Motion, law: &Law, force_n: &mut [f64]) {
        let (m, k, zeta, b) = (p[0], p[1], p[2], law.inertance_kg);
        let c = 2.0 * zeta * (k * m).sqrt();
        let resolved = motion.substeps((k / m).sqrt());
        let n_sub = resolved.unwrap_or(64);
        let h = motion.dt_s / n_sub as f64;
        let weights = Hermite::substeps(n_sub);
        let state = |q: f64, dq: f64, a: f64| State {
            displacement_m: q,
            velocity_mps: dq,
            accel_mps2: a,
            omega_rad_s: motion.omega_rad_s,
        };
        // Start with the base statically deflected by the rigid device force.
        let f0 = law.force_n(&state(motion.displacement_m[0], motion.velocity_mps[0], motion.accel_mps2[0]));
        let (mut y, mut u) = (f0 / k, 0.0);
        let mut relative_accel = motion.accel_mps2[0];
        force_n[0] = f0;
        for i in 0..motion.len() - 1 {
            let mut force = 0.0;
            for s in 1..=n_sub {
                let theta = s as f64 / n_sub as f64;
                let (x, v) = motion.terminal_with(i, &weights[s - 1]);
                let a = motion.accel_at(i, theta);
                let st = state(x - y, v - u, relative_accel);
                let u_new = if resolved.is_some() {
                    friction_step(m + b, u, b * a + law.smooth_n(&st) - c * u - k * y, law.friction_n(&st), v, h)
                } else {
                    // (m + b)(u' − u)/h = b a + G − c u' − k(y + h u') + Φ sign(v − u').
                    let mass = m + b + c * h + k * h * h;
                    friction_step(
                        mass,
                        (m + b) * u / mass,
                        b * a + law.smooth_n(&st) - k * y,
                        law.friction_n(&st),
                        v,
                        h,
                    )
                };
                let base_accel = (u_new - u) / h;
                relative_accel = a - base_accel;
                u = u_new;
                y += h * u;
                // The load cell's force at the end of the sub-step: the base's inertia with
                // its acceleration there (from its equation of motion; the terminal's own
                // where the stroke sticks), not the step's (u' − u)/h, which is the
                // acceleration at the sub-step's start: a lag of one sub-step h on the
                // inertial force, which reads as a damping ≈ m_b ω² h.
                let end_accel = if resolved.is_none() {
                    base_accel
                } else if u == v {
                    a
                } else {
                    let end = state(x - y, v - u, relative_accel);
                    let direction = (v - u).signum();
                    (b * a + law.friction_n(&end) * direction + law.smooth_n(&end) - c * u - k * y) / (m + b)
                };
                force = m * end_accel + c * u + k * y;
            }
            force_n[i + 1] = force;
        }
    }
}
