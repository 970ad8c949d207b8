//! `force_offset`: a constant bias on the force channel (load-cell zero drift, gravity
//! on a vertical rig).
//!
//! $$ F_\text{recorded} = F + F_0 $$ with `offset_n` = $F_0$ (N).

use super::super::motion::Motion;
use super::{Effect, Param, Part, Scales};
use crate::ident::units::Dim;

/// The `force_offset` sensor effect: a constant bias on the recorded force.
pub struct ForceOffset;

const PARAMS: &[Param] = &[Param { name: "offset_n", lower: -1e8, upper: 1e8, log: false, dim: Dim::FORCE }];

impl Effect for ForceOffset {
    fn name(&self) -> &'static str {
        "force_offset"
    }
    fn meaning(&self) -> &'static str {
        "a constant bias on the force channel"
    }
    fn part(&self) -> Part {
        Part::Sensor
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
    fn sense(&self, p: &[f64], _motion: &Motion, force_n: &mut [f64]) {
        for f in force_n {
            *f += p[0];
        }
    }
    fn unsense(&self, p: &[f64], force_n: &mut [f64]) {
        for f in force_n {
            *f -= p[0];
        }
    }
}
