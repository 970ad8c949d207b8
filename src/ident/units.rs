//! Internal units of `nrev diagnose`: every campaign is identified in units of its own
//! data, so that the answer cannot depend on the units the recordings were written in.
//!
//! The unit of force is the RMS recorded force about its mean, the unit of length the RMS
//! displacement about its mean, the unit of time the median sample step, all pooled over
//! the campaign. A recording in millimetres instead of metres, or kilonewtons instead of
//! newtons, becomes the same numbers inside; every bound, start and tolerance of the
//! effects and of the fit then acts relative to the data, never to a value in
//! `campaign.toml` (a nominal far off is reported as a finding, not used as a wall).
//! Parameters carry their dimension ([`Dim`]) and are turned back into SI on the way out.

use super::campaign::Campaign;

/// A physical dimension: exponents of force, length and time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dim {
    /// Exponent of force (N).
    pub force: i8,
    /// Exponent of length (m).
    pub length: i8,
    /// Exponent of time (s).
    pub time: i8,
}

impl Dim {
    /// Dimensionless.
    pub const NONE: Dim = Dim { force: 0, length: 0, time: 0 };
    /// N.
    pub const FORCE: Dim = Dim { force: 1, length: 0, time: 0 };
    /// m.
    pub const LENGTH: Dim = Dim { force: 0, length: 1, time: 0 };
    /// s.
    pub const TIME: Dim = Dim { force: 0, length: 0, time: 1 };
    /// m/s.
    pub const VELOCITY: Dim = Dim { force: 0, length: 1, time: -1 };
    /// m/s².
    pub const ACCELERATION: Dim = Dim { force: 0, length: 1, time: -2 };
    /// N/m.
    pub const STIFFNESS: Dim = Dim { force: 1, length: -1, time: 0 };
    /// N/m³.
    pub const CUBIC_STIFFNESS: Dim = Dim { force: 1, length: -3, time: 0 };
    /// N·s/m.
    pub const DAMPING: Dim = Dim { force: 1, length: -1, time: 1 };
    /// kg = N·s²/m.
    pub const MASS: Dim = Dim { force: 1, length: -1, time: 2 };
}

/// The internal units of one campaign, in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Units {
    /// Unit of force (N).
    pub force_n: f64,
    /// Unit of length (m).
    pub length_m: f64,
    /// Unit of time (s).
    pub time_s: f64,
}

fn pooled_spread(channels: impl Iterator<Item = Vec<f64>>) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for c in channels {
        let mean = c.iter().sum::<f64>() / c.len().max(1) as f64;
        sum += c.iter().map(|v| (v - mean).powi(2)).sum::<f64>();
        n += c.len();
    }
    let spread = (sum / n.max(1) as f64).sqrt();
    if spread.is_finite() && spread > 0.0 { spread } else { 1.0 }
}

impl Units {
    /// The units of `campaign`'s data.
    pub fn of(campaign: &Campaign) -> Self {
        let steps: Vec<f64> = campaign.recordings.iter().map(|r| super::signal::median_step(&r.time_s)).collect();
        let mut sorted = steps.clone();
        sorted.sort_by(f64::total_cmp);
        let step = sorted.get(sorted.len() / 2).copied().filter(|s| s.is_finite() && *s > 0.0).unwrap_or(1.0);
        Self {
            force_n: pooled_spread(campaign.recordings.iter().map(|r| r.force_n.clone())),
            length_m: pooled_spread(campaign.recordings.iter().map(|r| r.displacement_m.clone())),
            time_s: step,
        }
    }

    /// The SI value of one internal unit of `dim`.
    pub fn si(&self, dim: Dim) -> f64 {
        self.force_n.powi(dim.force.into()) * self.length_m.powi(dim.length.into()) * self.time_s.powi(dim.time.into())
    }

    /// `campaign` in internal units.
    pub fn internal(&self, campaign: &Campaign) -> Campaign {
        let mut c = campaign.clone();
        c.friction_n /= self.force_n;
        for config in &mut c.configs {
            config.inertance_kg /= self.si(Dim::MASS);
        }
        for r in &mut c.recordings {
            r.time_s.iter_mut().for_each(|t| *t /= self.time_s);
            r.displacement_m.iter_mut().for_each(|x| *x /= self.length_m);
            r.force_n.iter_mut().for_each(|f| *f /= self.force_n);
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ident::campaign::{Config, Drive, NominalModel, Recording};

    #[test]
    fn internal_units_are_those_of_the_data_and_dimensions_convert_back() {
        let recording = Recording {
            file: "r.csv".into(),
            config: "a".into(),
            time_s: vec![10.0, 10.5, 11.0, 11.5],
            displacement_m: vec![1.0, 3.0, 1.0, 3.0],
            force_n: vec![0.0, 20.0, 0.0, 20.0],
            excluded: vec![],
            role: None,
            warnings: vec![],
        };
        let campaign = Campaign {
            name: "u".into(),
            dir: ".".into(),
            model: NominalModel::InerterCoulomb,
            drive: Drive::Displacement,
            friction_n: 5.0,
            configs: vec![Config { name: "a".into(), inertance_kg: 40.0 }],
            recordings: vec![recording],
        };
        let u = Units::of(&campaign);
        assert_eq!(u, Units { force_n: 10.0, length_m: 1.0, time_s: 0.5 });
        assert_eq!(u.si(Dim::MASS), 10.0 * 0.25);
        let c = u.internal(&campaign);
        assert_eq!(c.recordings[0].time_s, vec![20.0, 21.0, 22.0, 23.0]);
        assert_eq!(c.recordings[0].force_n, vec![0.0, 2.0, 0.0, 2.0]);
        assert_eq!((c.friction_n, c.configs[0].inertance_kg), (0.5, 16.0));
    }
}
