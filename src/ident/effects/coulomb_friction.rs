//! `coulomb_friction`: a constant friction level against the stroke velocity, for a
//! nominal model without it (e.g. pure inertia, F = m·a).
//!
//! $$ \Phi = f_f $$ with `friction_n` = $f_f$ (N). Paper §2: ≈ 500 N on the bench.

use super::{Effect, Param, Part, Scales, State};
use crate::ident::units::Dim;

/// The `coulomb_friction` law effect: a constant friction level against the stroke velocity.
pub struct CoulombFriction;

const PARAMS: &[Param] = &[Param { name: "friction_n", lower: 0.0, upper: 1e7, log: false, dim: Dim::FORCE }];

impl Effect for CoulombFriction {
    fn name(&self) -> &'static str {
        "coulomb_friction"
    }
    fn meaning(&self) -> &'static str {
        "a constant friction level against the stroke velocity"
    }
    fn part(&self) -> Part {
        Part::Law
    }
    fn params(&self) -> &'static [Param] {
        PARAMS
    }
    fn starts(&self, s: &Scales) -> Vec<Vec<f64>> {
        vec![vec![0.05 * s.force_n], vec![0.3 * s.force_n]]
    }
    fn scale(&self, s: &Scales) -> Vec<f64> {
        vec![0.1 * s.force_n]
    }
    fn friction_n(&self, p: &[f64], _state: &State, _coulomb_n: f64, _inertance_kg: f64) -> f64 {
        p[0]
    }
}
