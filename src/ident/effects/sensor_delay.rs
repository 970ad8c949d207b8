//! `sensor_delay`: the force channel lags the displacement channel (filters, separate
//! acquisition cards).
//!
//! $$ F_\text{recorded}(t) = F(t - \tau) $$ with `delay_s` = $\tau$ (s): the model is
//! evaluated on the motion as it was $\tau$ earlier (interpolated between samples,
//! [`crate::ident::motion::Motion::delayed`]), so friction jumps land where the delayed
//! velocity reverses. On a sinusoid it turns part of the inertial force $b\ddot x$ into an
//! apparent damping $b\omega^2\tau$, growing with $\omega^2$, and it shifts the friction
//! jumps after the velocity reversals.

use super::{Effect, Param, Part, Scales, log_spaced};
use crate::ident::units::Dim;

/// The `sensor_delay` sensor effect: the force channel lagging the displacement channel.
pub struct SensorDelay;

const PARAMS: &[Param] = &[Param { name: "delay_s", lower: 1e-4, upper: 1e5, log: true, dim: Dim::TIME }];

impl Effect for SensorDelay {
    fn name(&self) -> &'static str {
        "sensor_delay"
    }
    fn meaning(&self) -> &'static str {
        "the force channel lags the displacement channel"
    }
    fn part(&self) -> Part {
        Part::Sensor
    }
    fn params(&self) -> &'static [Param] {
        PARAMS
    }
    fn starts(&self, s: &Scales) -> Vec<Vec<f64>> {
        log_spaced(0.1 / s.sample_hz, 10.0 / s.sample_hz, 7).into_iter().map(|d| vec![d]).collect()
    }
    fn scale(&self, s: &Scales) -> Vec<f64> {
        vec![1.0 / s.sample_hz]
    }
    fn delay_s(&self, p: &[f64]) -> f64 {
        p[0]
    }
}
