//! The library of candidate effects that `nrev diagnose` adds to a nominal device model,
//! one file per effect. Names and parameter names are a stable interface: scripts check
//! them.
//!
//! An effect acts in one of three places of the measured chain
//! (driven terminal → drive path → device → load cell):
//!
//! - **law** ([`Part::Law`]): an extra term of the device's constitutive law
//!   $F = b\ddot q + \Phi(q,\dot q,\ddot q)\,\mathrm{sign}\,\dot q + G(q,\dot q)$ in its own
//!   stroke $q$: a friction level added to $\Phi$ (Coulomb, Stribeck, load-dependent,
//!   asymmetric) or a smooth force added to $G$ (viscous, hysteretic, stiffness);
//! - **path** ([`Part::Path`]): dynamics between the driven terminal and the device
//!   (series compliance, backlash, rig resonance), simulated in time, so $q \ne x$;
//!   at most one per model;
//! - **sensor** ([`Part::Sensor`]): what the force channel does to the force (delay,
//!   offset).
//!
//! Adding an effect: a file with a unit struct implementing [`Effect`], and one line in
//! [`LIBRARY`].

mod asymmetric_friction;
mod backlash;
mod coulomb_friction;
mod cubic_stiffness;
mod force_offset;
mod hysteretic_damping;
mod load_dependent_friction;
mod parasitic_stiffness;
mod rig_resonance;
mod sensor_delay;
mod series_compliance;
mod stribeck_friction;
mod viscous_damping;

use super::motion::Motion;
use super::units::Dim;

/// Where an effect acts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// A term of the device law.
    Law,
    /// Dynamics between the driven terminal and the device.
    Path,
    /// The force channel.
    Sensor,
}

/// One physical parameter of an effect.
#[derive(Debug, Clone, Copy)]
pub struct Param {
    /// Name (a JSON key; SI unit in the name).
    pub name: &'static str,
    /// Lower bound, in the campaign's internal units ([`crate::ident::units`]): relative
    /// to the data, so wide enough never to clip a physical answer.
    pub lower: f64,
    /// Upper bound, in internal units.
    pub upper: f64,
    /// Fitted as its logarithm (a positive quantity whose scale is unknown, such as a
    /// stiffness or a delay).
    pub log: bool,
    /// Its dimension, for the way back to SI.
    pub dim: Dim,
}

/// Magnitudes of a campaign, from which effects choose starting points and scales (in
/// its internal units, as everything the effects see; the names keep the SI unit the
/// quantity has on the way out).
#[derive(Debug, Clone, Copy)]
pub struct Scales {
    /// RMS measured force (N).
    pub force_n: f64,
    /// RMS velocity (m/s).
    pub velocity_mps: f64,
    /// RMS displacement (m).
    pub displacement_m: f64,
    /// RMS acceleration (m/s²).
    pub accel_mps2: f64,
    /// Calibrated Coulomb friction (N).
    pub friction_n: f64,
    /// Smallest and largest calibrated inertance (kg).
    pub inertance_kg: [f64; 2],
    /// Highest excitation frequency (Hz).
    pub max_excitation_hz: f64,
    /// Sampling frequency (Hz).
    pub sample_hz: f64,
    /// The calibrated nominal's residual off the excitation harmonics, where it has one:
    /// its strongest frequency (Hz) in the worst such recording, and that recording's
    /// inertance (kg). A path mode rung by every friction reversal shows there, so path
    /// effects start from it.
    pub residual_mode: Option<(f64, f64)>,
}

/// The state of the device's own stroke, where law terms are evaluated.
#[derive(Debug, Clone, Copy)]
pub struct State {
    /// Stroke q (m).
    pub displacement_m: f64,
    /// Stroke velocity (m/s).
    pub velocity_mps: f64,
    /// Stroke acceleration (m/s²).
    pub accel_mps2: f64,
    /// Excitation circular frequency of the recording (rad/s).
    pub omega_rad_s: f64,
}

/// The law of one configuration with its effects' parameters.
pub struct Law<'a> {
    /// Inertance b (kg).
    pub inertance_kg: f64,
    /// Coulomb level f_f (N).
    pub coulomb_n: f64,
    /// Law effects and their parameters.
    pub terms: Vec<(&'a dyn Effect, &'a [f64])>,
}

impl Law<'_> {
    /// Total friction level at `state` (N, ≥ 0).
    pub fn friction_n(&self, state: &State) -> f64 {
        let extra: f64 =
            self.terms.iter().map(|(e, p)| e.friction_n(p, state, self.coulomb_n, self.inertance_kg)).sum();
        (self.coulomb_n + extra).max(0.0)
    }

    /// Smooth (non-friction, non-inertial) force at `state` (N).
    pub fn smooth_n(&self, state: &State) -> f64 {
        self.terms.iter().map(|(e, p)| e.smooth_force_n(p, state)).sum()
    }

    /// Device force at `state` (N).
    pub fn force_n(&self, state: &State) -> f64 {
        let v = state.velocity_mps;
        let direction = if v > 0.0 {
            1.0
        } else if v < 0.0 {
            -1.0
        } else {
            0.0
        };
        self.inertance_kg * state.accel_mps2 + self.friction_n(state) * direction + self.smooth_n(state)
    }
}

/// One set-valued Coulomb step of a mass `mass_kg` with velocity `velocity_mps` under the
/// smooth force `force_n`, friction `friction_n` opposing its velocity relative to
/// `reference_mps`, over `h_s`: the new velocity. Sticks (returns the reference) when
/// friction can hold the free motion within the step.
pub fn friction_step(
    mass_kg: f64,
    velocity_mps: f64,
    force_n: f64,
    friction_n: f64,
    reference_mps: f64,
    h_s: f64,
) -> f64 {
    let free = velocity_mps + h_s * force_n / mass_kg - reference_mps;
    let hold = h_s * friction_n / mass_kg;
    if free.abs() <= hold { reference_mps } else { reference_mps + free - hold * free.signum() }
}

/// A candidate effect.
pub trait Effect: Sync {
    /// Stable name.
    fn name(&self) -> &'static str;
    /// One-line physical meaning.
    fn meaning(&self) -> &'static str;
    /// Where it acts.
    fn part(&self) -> Part;
    /// Its parameters.
    fn params(&self) -> &'static [Param];
    /// Starting points for the fit (each of `params().len()` values).
    fn starts(&self, scales: &Scales) -> Vec<Vec<f64>>;
    /// Typical magnitude of each parameter, for scaling the fit.
    fn scale(&self, scales: &Scales) -> Vec<f64>;
    /// Law effects: friction level added to the Coulomb level (N), acting against the
    /// stroke velocity. `coulomb_n` is the law's Coulomb level, `inertance_kg` its b.
    fn friction_n(&self, _p: &[f64], _state: &State, _coulomb_n: f64, _inertance_kg: f64) -> f64 {
        0.0
    }
    /// Law effects: smooth force added to the law (N).
    fn smooth_force_n(&self, _p: &[f64], _state: &State) -> f64 {
        0.0
    }
    /// Path effects: the force transmitted to the load cell at each sample of `motion`,
    /// for the device `law`.
    fn transmit(&self, _p: &[f64], _motion: &Motion, _law: &Law, _force_n: &mut [f64]) {}
    /// Sensor effects: turn the transmitted force into the recorded one, in place.
    fn sense(&self, _p: &[f64], _motion: &Motion, _force_n: &mut [f64]) {}
    /// Sensor effects: how long the force channel lags the displacement channel (s).
    fn delay_s(&self, _p: &[f64]) -> f64 {
        0.0
    }
    /// Sensor effects other than a delay: turn a recorded force back into the one applied
    /// (the inverse of [`Effect::sense`]), in place, for force-driven tests.
    fn unsense(&self, _p: &[f64], _force_n: &mut [f64]) {}
}

/// Every candidate, in the order reports list them.
pub static LIBRARY: &[&dyn Effect] = &[
    &coulomb_friction::CoulombFriction,
    &viscous_damping::ViscousDamping,
    &stribeck_friction::StribeckFriction,
    &load_dependent_friction::LoadDependentFriction,
    &hysteretic_damping::HystereticDamping,
    &parasitic_stiffness::ParasiticStiffness,
    &series_compliance::SeriesCompliance,
    &backlash::Backlash,
    &rig_resonance::RigResonance,
    &sensor_delay::SensorDelay,
    &force_offset::ForceOffset,
    &asymmetric_friction::AsymmetricFriction,
    &cubic_stiffness::CubicStiffness,
];

/// The effect called `name`.
pub fn by_name(name: &str) -> Option<&'static dyn Effect> {
    LIBRARY.iter().copied().find(|e| e.name() == name)
}

/// A log-spaced set of `n` starting values from `low` to `high`.
fn log_spaced(low: f64, high: f64, n: usize) -> Vec<f64> {
    (0..n).map(|k| low * (high / low).powf(k as f64 / (n - 1).max(1) as f64)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_starts_lie_within_bounds() {
        let mut names: Vec<&str> = LIBRARY.iter().map(|e| e.name()).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), LIBRARY.len());
        for required in [
            "coulomb_friction",
            "viscous_damping",
            "stribeck_friction",
            "load_dependent_friction",
            "hysteretic_damping",
            "parasitic_stiffness",
            "series_compliance",
            "backlash",
            "rig_resonance",
            "sensor_delay",
            "force_offset",
        ] {
            assert!(by_name(required).is_some(), "{required}");
        }
        // The paper's layout in internal units (force 1 kN, length 0.1 mm, time 0.5 ms).
        let scales = Scales {
            force_n: 1.0,
            velocity_mps: 0.05,
            displacement_m: 1.0,
            accel_mps2: 2.5e-3,
            friction_n: 0.5,
            inertance_kg: [60.0, 465.0],
            max_excitation_hz: 0.01,
            sample_hz: 1.0,
            residual_mode: Some((0.0225, 257.0)),
        };
        for e in LIBRARY {
            assert!(!e.params().is_empty());
            for start in e.starts(&scales) {
                assert_eq!(start.len(), e.params().len(), "{}", e.name());
                for (v, p) in start.iter().zip(e.params()) {
                    assert!(*v >= p.lower && *v <= p.upper, "{} {} start {v}", e.name(), p.name);
                }
            }
            assert!(e.scale(&scales).iter().all(|s| *s > 0.0), "{}", e.name());
        }
    }
}
