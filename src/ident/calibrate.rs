//! Calibration of a bench campaign against the inerter model of Eq. (5):
//!
//! $$ f = b\,\Delta\ddot x + f_f\,\mathrm{sign}(\Delta\dot x) $$
//!
//! (the load cell reads the force the device transmits; the sign convention of the
//! paper's Eq. (5) folds into the sign of $f$). For each recording the kinematics come
//! from [`super::signal`]; $b$ and $f_f$ are then fitted by linear least squares on all
//! samples (the "sign fit" of §2.2 is the $f_f$ column). Intervals:
//!
//! - per recording: OLS, $\hat\beta \pm 1.96\,\hat\sigma\sqrt{(X^TX)^{-1}_{jj}}$;
//! - per configuration: the pooled fit over its recordings, with the wider of the pooled
//!   OLS interval and the between-recording interval
//!   $\bar\beta \pm t_{0.975,m-1}\,s_\beta/\sqrt m$ over its $m$ recordings (OLS alone is
//!   optimistic when residuals are correlated in time).
//!
//! Samples within 1% of the peak speed of a velocity reversal are left out of fits and
//! NRMSE: the friction direction is undefined there, and one sample of the wrong sign
//! costs $2f_f$ of residual.
//!
//! NRMSE is the RMS of the force residual divided by the RMS of the force about its mean:
//! per recording for the **nominal** parameters of `campaign.toml`, per configuration
//! for the fitted ones.

use super::campaign::{Campaign, NominalModel, Recording};
use super::error::{Error, Result};
use super::signal::{Kinematics, kinematics};
use crate::numeric::least_squares;
use serde::Serialize;
use statrs::distribution::{ContinuousCDF, StudentsT};

const Z95: f64 = 1.959_963_984_540_054;

/// One recording's calibration. Field names are the JSON keys.
#[derive(Debug, Clone, Serialize)]
pub struct RecordingFit {
    /// File.
    pub file: String,
    /// Configuration.
    pub config: String,
    /// Dominant frequency (Hz).
    pub frequency_hz: f64,
    /// Displacement amplitude (m).
    pub amplitude_m: f64,
    /// Fitted friction (N).
    pub friction_n: f64,
    /// Its 95% interval.
    pub friction_ci95: [f64; 2],
    /// Fitted inertance (kg).
    pub inertance_kg: f64,
    /// Its 95% interval.
    pub inertance_ci95: [f64; 2],
    /// NRMSE of the nominal model.
    pub nrmse: f64,
    /// Derivative method (`harmonic` or `savitzky_golay`).
    pub kinematics: &'static str,
    /// Force amplitude, measured: half the 0.5–99.5% range (N).
    pub force_amplitude_n: f64,
    /// Warnings about the record.
    pub warnings: Vec<String>,
}

/// One configuration's calibration. Field names are the JSON keys.
#[derive(Debug, Clone, Serialize)]
pub struct ConfigFit {
    /// Name.
    pub name: String,
    /// Fitted inertance (kg).
    pub inertance_kg: f64,
    /// Its 95% interval.
    pub inertance_ci95: [f64; 2],
    /// Fitted friction (N).
    pub friction_n: f64,
    /// Its 95% interval.
    pub friction_ci95: [f64; 2],
    /// NRMSE of the fitted model over all its recordings.
    pub nrmse: f64,
    /// Nominal inertance from campaign.toml (kg).
    pub nominal_inertance_kg: f64,
    /// Recordings used.
    pub n_recordings: usize,
}

/// The calibration of a campaign.
#[derive(Debug, Clone, Serialize)]
pub struct Calibration {
    /// Per configuration.
    pub configs: Vec<ConfigFit>,
    /// Per recording.
    pub recordings: Vec<RecordingFit>,
    /// Kinematics per recording (same order), for plots.
    #[serde(skip)]
    pub kinematics: Vec<Kinematics>,
}

struct Fit {
    beta: [f64; 2],
    half_width: [f64; 2],
}

fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

fn inseparable(what: &str) -> Error {
    Error::Unsuitable(format!(
        "{what}: the motion does not separate inertia from friction (no acceleration or no reversal)"
    ))
}

/// OLS of force on [acceleration, sign(velocity)] (None when the regressors are collinear).
fn fit(samples: &[(f64, f64, f64)]) -> Option<Fit> {
    let a: Vec<f64> = samples.iter().map(|s| s.0).collect();
    let s: Vec<f64> = samples.iter().map(|s| sign(s.1)).collect();
    let y: Vec<f64> = samples.iter().map(|s| s.2).collect();
    let (beta, inv) = least_squares::solve(&[a.clone(), s.clone()], &y)?;
    let rss: f64 = (0..y.len()).map(|i| (y[i] - beta[0] * a[i] - beta[1] * s[i]).powi(2)).sum();
    let sigma2 = rss / (y.len().saturating_sub(2).max(1)) as f64;
    Some(Fit {
        beta: [beta[0], beta[1]],
        half_width: [Z95 * (sigma2 * inv[0][0]).sqrt(), Z95 * (sigma2 * inv[1][1]).sqrt()],
    })
}

fn nrmse(force: &[f64], predicted: impl Iterator<Item = f64>) -> f64 {
    let mean = force.iter().sum::<f64>() / force.len() as f64;
    let spread = (force.iter().map(|f| (f - mean).powi(2)).sum::<f64>() / force.len() as f64).sqrt();
    let residual = (force.iter().zip(predicted).map(|(f, p)| (f - p).powi(2)).sum::<f64>() / force.len() as f64).sqrt();
    residual / spread
}

/// Half the 0.5–99.5% range of `values`.
pub fn robust_amplitude(values: &[f64]) -> f64 {
    let sorted = crate::numeric::rank::sorted(values);
    0.5 * (crate::numeric::rank::percentile(&sorted, 0.995) - crate::numeric::rank::percentile(&sorted, 0.005))
}

/// Fraction of the peak speed below which a sample counts as at a reversal.
const REVERSAL_FRACTION: f64 = 0.01;

/// Indices of the samples away from velocity reversals (|v| above 1% of its peak).
pub fn away_from_reversals(k: &Kinematics) -> Vec<usize> {
    let peak = k.velocity_mps.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    (0..k.velocity_mps.len()).filter(|&i| k.velocity_mps[i].abs() > REVERSAL_FRACTION * peak).collect()
}

/// (acceleration, velocity, force) of the samples away from velocity reversals.
fn samples(recording: &Recording, k: &Kinematics) -> Vec<(f64, f64, f64)> {
    away_from_reversals(k).into_iter().map(|i| (k.accel_mps2[i], k.velocity_mps[i], recording.force_n[i])).collect()
}

/// Calibrate every recording and configuration of `campaign`.
pub fn calibrate(campaign: &Campaign) -> Result<Calibration> {
    let mut recordings = Vec::new();
    let mut all_kinematics = Vec::new();
    for r in &campaign.recordings {
        let k = kinematics(&r.time_s, &r.displacement_m);
        let used = samples(r, &k);
        let f = fit(&used).ok_or_else(|| inseparable(&r.file))?;
        let config = campaign.configs.iter().find(|c| c.name == r.config).expect("configs are checked when loading");
        let nominal_friction = if campaign.model == NominalModel::InerterCoulomb { campaign.friction_n } else { 0.0 };
        let force: Vec<f64> = used.iter().map(|s| s.2).collect();
        let predicted = used.iter().map(|s| config.inertance_kg * s.0 + nominal_friction * sign(s.1));
        recordings.push(RecordingFit {
            file: r.file.clone(),
            config: r.config.clone(),
            frequency_hz: k.frequency_hz,
            amplitude_m: k.amplitude_m,
            friction_n: f.beta[1],
            friction_ci95: [f.beta[1] - f.half_width[1], f.beta[1] + f.half_width[1]],
            inertance_kg: f.beta[0],
            inertance_ci95: [f.beta[0] - f.half_width[0], f.beta[0] + f.half_width[0]],
            nrmse: nrmse(&force, predicted),
            kinematics: match k.method {
                super::signal::Method::Harmonic => "harmonic",
                super::signal::Method::SavitzkyGolay => "savitzky_golay",
                super::signal::Method::Periodic => "periodic",
            },
            force_amplitude_n: robust_amplitude(&r.force_n),
            warnings: r.warnings.clone(),
        });
        all_kinematics.push(k);
    }
    let mut configs = Vec::new();
    for config in &campaign.configs {
        let members: Vec<usize> =
            (0..campaign.recordings.len()).filter(|&i| campaign.recordings[i].config == config.name).collect();
        if members.is_empty() {
            continue;
        }
        let pooled: Vec<(f64, f64, f64)> =
            members.iter().flat_map(|&i| samples(&campaign.recordings[i], &all_kinematics[i])).collect();
        let f = fit(&pooled).ok_or_else(|| inseparable(&format!("config {}", config.name)))?;
        let between = |pick: fn(&RecordingFit) -> f64| -> f64 {
            let m = members.len();
            if m < 2 {
                return 0.0;
            }
            let values: Vec<f64> = members.iter().map(|&i| pick(&recordings[i])).collect();
            let mean = values.iter().sum::<f64>() / m as f64;
            let sd = (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (m - 1) as f64).sqrt();
            let t = StudentsT::new(0.0, 1.0, (m - 1) as f64).map(|d| d.inverse_cdf(0.975)).unwrap_or(Z95);
            t * sd / (m as f64).sqrt()
        };
        let hw_b = f.half_width[0].max(between(|r| r.inertance_kg));
        let hw_f = f.half_width[1].max(between(|r| r.friction_n));
        let force: Vec<f64> = pooled.iter().map(|s| s.2).collect();
        let predicted = pooled.iter().map(|s| f.beta[0] * s.0 + f.beta[1] * sign(s.1));
        configs.push(ConfigFit {
            name: config.name.clone(),
            inertance_kg: f.beta[0],
            inertance_ci95: [f.beta[0] - hw_b, f.beta[0] + hw_b],
            friction_n: f.beta[1],
            friction_ci95: [f.beta[1] - hw_f, f.beta[1] + hw_f],
            nrmse: nrmse(&force, predicted),
            nominal_inertance_kg: config.inertance_kg,
            n_recordings: members.len(),
        });
    }
    Ok(Calibration { configs, recordings, kinematics: all_kinematics })
}

/// Force predicted for recording `i` by its configuration's fitted parameters.
pub fn fitted_force(calibration: &Calibration, campaign: &Campaign, i: usize) -> Vec<f64> {
    let r = &campaign.recordings[i];
    let k = &calibration.kinematics[i];
    let c = calibration.configs.iter().find(|c| c.name == r.config).expect("every recording's config is fitted");
    (0..r.force_n.len()).map(|j| c.inertance_kg * k.accel_mps2[j] + c.friction_n * sign(k.velocity_mps[j])).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ident::campaign::{Config, Drive};
    use std::f64::consts::TAU;

    /// Multi-sine (non-periodic) motion goes through Savitzky–Golay and still recovers
    /// the inerter: b = 1500 kg, f_f = 400 N, noise-free.
    #[test]
    fn multi_sine_motion_is_calibrated() {
        let n = 8000;
        let t: Vec<f64> = (0..n).map(|i| i as f64 / 2000.0).collect();
        let tones = [(3.0, 1e-4), (3.0 * 2f64.sqrt(), 6e-5), (11.3, 2e-5)];
        let eval = |t: f64, d: u32| -> f64 {
            tones
                .iter()
                .map(|&(f, a)| {
                    let w = TAU * f;
                    match d {
                        0 => a * (w * t).sin(),
                        1 => a * w * (w * t).cos(),
                        _ => -a * w * w * (w * t).sin(),
                    }
                })
                .sum()
        };
        let x: Vec<f64> = t.iter().map(|&t| eval(t, 0)).collect();
        let force: Vec<f64> = t.iter().map(|&t| 1500.0 * eval(t, 2) + 400.0 * eval(t, 1).signum()).collect();
        let campaign = Campaign {
            name: "m".into(),
            dir: ".".into(),
            model: NominalModel::InerterCoulomb,
            drive: Drive::Displacement,
            friction_n: 400.0,
            configs: vec![Config { name: "a".into(), inertance_kg: 1500.0 }],
            recordings: vec![Recording {
                file: "m.csv".into(),
                config: "a".into(),
                time_s: t,
                displacement_m: x,
                force_n: force,
                excluded: vec![],
                role: None,
                warnings: vec![],
            }],
        };
        let c = calibrate(&campaign).unwrap();
        assert_eq!(c.recordings[0].kinematics, "savitzky_golay");
        let fit = &c.configs[0];
        assert!((fit.inertance_kg - 1500.0).abs() < 0.01 * 1500.0, "{}", fit.inertance_kg);
        assert!((fit.friction_n - 400.0).abs() < 4.0, "{}", fit.friction_n);
    }
}
