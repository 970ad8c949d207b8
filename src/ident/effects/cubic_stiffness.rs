//! `cubic_stiffness`: a hardening (or softening) spring in parallel, e.g. end-stop
//! elastomers.
//!
//! $$ G = k_3\,q^3 $$ with `k3_n_per_m3` = $k_3$ (N/m³), $q$ about the stroke's mid-point
//! as recorded. Its odd harmonics grow with amplitude squared.

use super::{Effect, Param, Part, Scales, State};
use crate::ident::units::Dim;

/// The `cubic_stiffness` law effect: a hardening or softening spring in parallel with the device.
pub struct CubicStiffness;

const PARAMS: &[Param] =
    &[Param { name: "k3_n_per_m3", lower: -1e25, upper: 1e25, log: false, dim: Dim::CUBIC_STIFFNESS }];

impl Effect for CubicStiffness {
    fn name(&self) -> &'static str {
        "cubic_stiffness"
    }
    fn meaning(&self) -> &'static str {
        "a cubic spring in parallel, force k3·x³"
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
        vec![0.1 * s.force_n / s.displacement_m.powi(3)]
    }
    fn smooth_force_n(&self, p: &[f64], state: &State) -> f64 {
        p[0] * state.displacement_m.powi(3)
    }
}
