//! `hysteretic_damping`: rate-independent (structural) loss.
//!
//! $$ G = \frac{h}{\omega}\,\dot q $$ with `h_n_per_m` = $h$ (N/m) and $\omega$ the
//! recording's excitation frequency: the loss per cycle is $\pi h X^2$ whatever the
//! frequency, where viscous loss grows with $\omega$.

use super::{Effect, Param, Part, Scales, State};
use crate::ident::units::Dim;

/// The `hysteretic_damping` law effect: a rate-independent (structural) loss.
pub struct HystereticDamping;

const PARAMS: &[Param] = &[Param { name: "h_n_per_m", lower: 0.0, upper: 1e13, log: false, dim: Dim::STIFFNESS }];

impl Effect for HystereticDamping {
    fn name(&self) -> &'static str {
        "hysteretic_damping"
    }
    fn meaning(&self) -> &'static str {
        "rate-independent loss, force (h/ω)·v"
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
        vec![0.1 * s.force_n / s.displacement_m]
    }
    fn smooth_force_n(&self, p: &[f64], state: &State) -> f64 {
        p[0] / state.omega_rad_s * state.velocity_mps
    }
}
