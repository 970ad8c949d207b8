//! `parasitic_stiffness`: a spring in parallel with the device (seals, flexures, cables).
//!
//! $$ G = k\,q $$ with `k_n_per_m` = $k$ (N/m). On a sinusoid it acts as an inertance
//! $-k/\omega^2$: it lowers the apparent inertance most at low frequency.

use super::{Effect, Param, Part, Scales, State};
use crate::ident::units::Dim;

/// The `parasitic_stiffness` law effect: a linear spring in parallel with the device.
pub struct ParasiticStiffness;

const PARAMS: &[Param] = &[Param { name: "k_n_per_m", lower: -1e12, upper: 1e12, log: false, dim: Dim::STIFFNESS }];

impl Effect for ParasiticStiffness {
    fn name(&self) -> &'static str {
        "parasitic_stiffness"
    }
    fn meaning(&self) -> &'static str {
        "a spring in parallel, force k·x"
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
        p[0] * state.displacement_m
    }
}
