//! `viscous_damping`: a dashpot in parallel with the device (lubricant shear, seals).
//!
//! $$ G = c\,\dot q $$ with `c_ns_per_m` = $c$ (N·s/m). On a sinusoid its force is in
//! phase with velocity and its amplitude grows with frequency, unlike friction.

use super::{Effect, Param, Part, Scales, State};
use crate::ident::units::Dim;

/// The `viscous_damping` law effect: a dashpot in parallel with the device.
pub struct ViscousDamping;

const PARAMS: &[Param] = &[Param { name: "c_ns_per_m", lower: 0.0, upper: 1e12, log: false, dim: Dim::DAMPING }];

impl Effect for ViscousDamping {
    fn name(&self) -> &'static str {
        "viscous_damping"
    }
    fn meaning(&self) -> &'static str {
        "a dashpot in parallel, force c·v"
    }
    fn part(&self) -> Part {
        Part::Law
    }
    fn params(&self) -> &'static [Param] {
        PARAMS
    }
    fn starts(&self, _s: &Scales) -> Vec<Vec<f64>> {
        vec![vec![0.0]]
    }
    fn scale(&self, s: &Scales) -> Vec<f64> {
        vec![0.1 * s.force_n / s.velocity_mps]
    }
    fn smooth_force_n(&self, p: &[f64], state: &State) -> f64 {
        p[0] * state.velocity_mps
    }
}
