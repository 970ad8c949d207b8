//! `load_dependent_friction`: friction that grows with the force the screw transmits
//! (thread and bearing friction scale with the contact load: the screw's efficiency).
//!
//! $$ \Phi = \mu\,|b\,\ddot q| $$ with `mu` = $\mu$ (dimensionless) and $b\ddot q$ the
//! inertial force the screw carries.

use super::{Effect, Param, Part, Scales, State};
use crate::ident::units::Dim;

/// The `load_dependent_friction` law effect: friction growing with the force the screw transmits.
pub struct LoadDependentFriction;

const PARAMS: &[Param] = &[Param { name: "mu", lower: 0.0, upper: 1.0, log: false, dim: Dim::NONE }];

impl Effect for LoadDependentFriction {
    fn name(&self) -> &'static str {
        "load_dependent_friction"
    }
    fn meaning(&self) -> &'static str {
        "friction growing with the transmitted inertial force, mu·|b·a|"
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
    fn scale(&self, _s: &Scales) -> Vec<f64> {
        vec![0.01]
    }
    fn friction_n(&self, p: &[f64], state: &State, _coulomb_n: f64, inertance_kg: f64) -> f64 {
        p[0] * (inertance_kg * state.accel_mps2).abs()
    }
}
