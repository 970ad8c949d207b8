//! `stribeck_friction`: static friction above the Coulomb level, decaying with speed
//! (boundary lubrication at low speed).
//!
//! $$ \Phi = (f_s - f_f)\,e^{-(\dot q/v_s)^2} $$ with `static_n` = $f_s$ (N), the friction
//! at rest, and `stribeck_velocity_mps` = $v_s$ (m/s); $f_f$ is the Coulomb level of the
//! law. Its residual lives near velocity reversal.

use super::{Effect, Param, Part, Scales, State, log_spaced};
use crate::ident::units::Dim;

/// The `stribeck_friction` law effect: static friction above the Coulomb level, decaying with speed.
pub struct StribeckFriction;

const PARAMS: &[Param] = &[
    Param { name: "static_n", lower: 0.0, upper: 1e7, log: false, dim: Dim::FORCE },
    Param { name: "stribeck_velocity_mps", lower: 1e-12, upper: 1e6, log: true, dim: Dim::VELOCITY },
];

impl Effect for StribeckFriction {
    fn name(&self) -> &'static str {
        "stribeck_friction"
    }
    fn meaning(&self) -> &'static str {
        "static friction above the Coulomb level, decaying with speed"
    }
    fn part(&self) -> Part {
        Part::Law
    }
    fn params(&self) -> &'static [Param] {
        PARAMS
    }
    fn starts(&self, s: &Scales) -> Vec<Vec<f64>> {
        let level = s.friction_n.max(0.05 * s.force_n);
        log_spaced(0.01 * s.velocity_mps, 1.0 * s.velocity_mps, 7)
            .into_iter()
            .flat_map(|v| [vec![1.3 * level, v], vec![2.0 * level, v]])
            .collect()
    }
    fn scale(&self, s: &Scales) -> Vec<f64> {
        vec![s.friction_n.max(0.1 * s.force_n), 0.1 * s.velocity_mps]
    }
    fn friction_n(&self, p: &[f64], state: &State, coulomb_n: f64, _inertance_kg: f64) -> f64 {
        (p[0] - coulomb_n) * (-(state.velocity_mps / p[1]).powi(2)).exp()
    }
}
