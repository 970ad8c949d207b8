//! `asymmetric_friction`: friction that differs with the direction of motion (seal lip
//! orientation, a preloaded nut).
//!
//! $$ \Phi = d\,\mathrm{sign}\,\dot q $$ so the friction force is $f_f + d$ extending and
//! $f_f - d$ retracting, with `friction_asymmetry_n` = $d$ (N). On prescribed sinusoidal
//! motion it is indistinguishable from a force offset except while the device sticks.

use super::{Effect, Param, Part, Scales, State};
use crate::ident::units::Dim;

/// The `asymmetric_friction` law effect: a friction level that depends on the direction of motion.
pub struct AsymmetricFriction;

const PARAMS: &[Param] =
    &[Param { name: "friction_asymmetry_n", lower: -1e7, upper: 1e7, log: false, dim: Dim::FORCE }];

impl Effect for AsymmetricFriction {
    fn name(&self) -> &'static str {
        "asymmetric_friction"
    }
    fn meaning(&self) -> &'static str {
        "friction differing by direction of motion, f_f ± d"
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
        vec![0.05 * s.force_n]
    }
    fn friction_n(&self, p: &[f64], state: &State, _coulomb_n: f64, _inertance_kg: f64) -> f64 {
        p[0] * state.velocity_mps.signum()
    }
}
