//! Where the residual of a calibrated model lives: which recordings and configurations,
//! which part of the cycle, which frequencies, and how it trends. The first step of
//! telling missing physics from noise.
//!
//! For each recording, with $r = f - \hat f$ the residual of the model on the scored
//! samples ([`super::motion`]):
//!
//! - **cycle regions**: the share of $\sum r^2$ in samples near velocity reversal
//!   ($|v| < 0.2\,v_\max$), near peak displacement ($|x - \bar x| > 0.8\,x_\max$) and
//!   near peak acceleration ($|a| > 0.8\,a_\max$), against the share of samples in each
//!   region (a white residual has equal shares);
//! - **harmonics**: amplitudes of the residual's harmonics 1–5 of the excitation
//!   frequency, relative to the output amplitude (the force, or the displacement of a force-driven test; least-squares fit of each harmonic);
//! - **spectrum**: the share of the residual's periodogram power within one bin of the
//!   harmonics 1–20 of the excitation, and the strongest frequency outside them (a
//!   resonance band shows there);
//! - **trends**, per configuration: Spearman correlation of the recordings' residual
//!   NRMSE with their frequency and amplitude.

use super::calibrate::{Calibration, fitted_force};
use super::campaign::Campaign;
use super::motion::Motion;
use crate::numeric::least_squares;
use serde::Serialize;
use std::f64::consts::TAU;

/// Harmonics of the excitation examined in the residual.
const N_HARMONICS: usize = 5;

/// Harmonics counted in the spectral share.
const N_SPECTRAL_HARMONICS: usize = 20;

/// Where one recording's residual lives. Field names are JSON keys.
#[derive(Debug, Clone, Serialize)]
pub struct RecordingLocation {
    /// File.
    pub file: String,
    /// Configuration.
    pub config: String,
    /// Excitation frequency (Hz).
    pub frequency_hz: f64,
    /// Displacement amplitude (m).
    pub amplitude_m: f64,
    /// Residual NRMSE of the model.
    pub nrmse_fitted: f64,
    /// Share of the residual energy near velocity reversal, and share of samples there.
    pub reversal_share: [f64; 2],
    /// Share of the residual energy near peak displacement, and share of samples there.
    pub peak_displacement_share: [f64; 2],
    /// Share of the residual energy near peak acceleration, and share of samples there.
    pub peak_accel_share: [f64; 2],
    /// Residual amplitude at harmonics 1–5 of the excitation, / output amplitude.
    pub harmonics_rel: Vec<f64>,
    /// Share of the residual power at harmonics 1–20 of the excitation.
    pub harmonic_power_share: f64,
    /// Strongest residual frequency outside the harmonics (Hz).
    pub residual_peak_hz: f64,
}

/// Trend of the residual across a configuration's recordings.
#[derive(Debug, Clone, Serialize)]
pub struct ConfigTrend {
    /// Configuration.
    pub config: String,
    /// Recordings.
    pub n_recordings: usize,
    /// Mean residual NRMSE.
    pub nrmse_mean: f64,
    /// Spearman ρ of residual NRMSE with frequency (null below three recordings).
    pub rho_frequency: f64,
    /// Spearman ρ of residual NRMSE with amplitude (null below three recordings).
    pub rho_amplitude: f64,
}

/// The location of the residual over a campaign.
#[derive(Debug, Clone, Serialize)]
pub struct Location {
    /// Per recording, worst first.
    pub recordings: Vec<RecordingLocation>,
    /// Per configuration.
    pub trends: Vec<ConfigTrend>,
    /// The findings in words.
    pub summary: Vec<String>,
}

fn region_share(motion: &Motion, residual: &[f64], inside: impl Fn(usize) -> bool) -> [f64; 2] {
    let energy: f64 = motion.scored.iter().map(|&j| residual[j] * residual[j]).sum::<f64>().max(f64::MIN_POSITIVE);
    let (mut e, mut n) = (0.0, 0usize);
    for &j in &motion.scored {
        if inside(j) {
            e += residual[j] * residual[j];
            n += 1;
        }
    }
    [e / energy, n as f64 / motion.scored.len().max(1) as f64]
}

fn locate_one(motion: &Motion, config: &str, model: &[f64]) -> RecordingLocation {
    let residual: Vec<f64> = motion.output.iter().zip(model).map(|(f, m)| f - m).collect();
    let peak = |values: &[f64]| values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let (v_max, a_max) = (peak(&motion.velocity_mps), peak(&motion.accel_mps2));
    let x_mean = motion.displacement_m.iter().sum::<f64>() / motion.len() as f64;
    let x_max = motion.displacement_m.iter().fold(0.0f64, |m, x| m.max((x - x_mean).abs()));
    let used = &motion.scored;
    let output: Vec<f64> = used.iter().map(|&j| motion.output[j]).collect();
    let output_amplitude = super::calibrate::robust_amplitude(&output).max(f64::MIN_POSITIVE);
    let t: Vec<f64> = used.iter().map(|&j| motion.time_s[j]).collect();
    let r: Vec<f64> = used.iter().map(|&j| residual[j]).collect();
    let frequency_hz = motion.omega_rad_s / TAU;
    let harmonics_rel = (1..=N_HARMONICS)
        .map(|h| {
            let w = motion.omega_rad_s * h as f64;
            let columns = vec![
                t.iter().map(|t| (w * t).cos()).collect(),
                t.iter().map(|t| (w * t).sin()).collect(),
                vec![1.0; t.len()],
            ];
            least_squares::solve(&columns, &r).map_or(f64::NAN, |(b, _)| b[0].hypot(b[1]) / output_amplitude)
        })
        .collect();
    // Spectrum of the residual over the whole record, unscored samples zeroed.
    let mut masked = vec![0.0; motion.len()];
    for &j in used {
        masked[j] = residual[j];
    }
    let (power, bin) = super::signal::periodogram(&masked, motion.dt_s);
    let near_harmonic = |k: usize| {
        let f = k as f64 * bin;
        (1..=N_SPECTRAL_HARMONICS).any(|h| (f - h as f64 * frequency_hz).abs() <= 1.5 * bin)
    };
    let total: f64 = power[1..].iter().sum::<f64>().max(f64::MIN_POSITIVE);
    let harmonic_power_share = (1..power.len()).filter(|&k| near_harmonic(k)).map(|k| power[k]).sum::<f64>() / total;
    let lowest = ((0.5 * frequency_hz / bin).ceil() as usize).max(1);
    let residual_peak_hz = (lowest..power.len())
        .filter(|&k| !near_harmonic(k))
        .max_by(|&a, &b| power[a].total_cmp(&power[b]))
        .map_or(f64::NAN, |k| k as f64 * bin);
    let sorted_x = crate::numeric::rank::sorted(&motion.displacement_m);
    let amplitude_m =
        0.5 * (crate::numeric::rank::percentile(&sorted_x, 0.99) - crate::numeric::rank::percentile(&sorted_x, 0.01));
    RecordingLocation {
        file: motion.file.clone(),
        config: config.to_string(),
        frequency_hz,
        amplitude_m,
        nrmse_fitted: (r.iter().map(|x| x * x).sum::<f64>() / r.len().max(1) as f64).sqrt() / motion.output_spread,
        reversal_share: region_share(motion, &residual, |j| motion.velocity_mps[j].abs() < 0.2 * v_max),
        peak_displacement_share: region_share(motion, &residual, |j| {
            (motion.displacement_m[j] - x_mean).abs() > 0.8 * x_max
        }),
        peak_accel_share: region_share(motion, &residual, |j| motion.accel_mps2[j].abs() > 0.8 * a_max),
        harmonics_rel,
        harmonic_power_share,
        residual_peak_hz,
    }
}

fn summary(recordings: &[RecordingLocation], trends: &[ConfigTrend]) -> Vec<String> {
    let mut lines = Vec::new();
    let n = recordings.len();
    for (label, pick) in [
        ("near velocity reversal", (|r: &RecordingLocation| r.reversal_share) as fn(&RecordingLocation) -> [f64; 2]),
        ("near peak displacement", |r| r.peak_displacement_share),
        ("near peak acceleration", |r| r.peak_accel_share),
    ] {
        let concentrated = recordings.iter().filter(|r| pick(r)[0] > 1.5 * pick(r)[1]).count();
        if concentrated * 2 > n {
            let mean_ratio = recordings.iter().map(|r| pick(r)[0] / pick(r)[1].max(1e-9)).sum::<f64>() / n as f64;
            lines.push(format!("residual concentrated {label} in {concentrated} of {n} recordings ({mean_ratio:.1}× its share of samples)"));
        }
    }
    let harmonic = recordings.iter().filter(|r| r.harmonic_power_share > 0.5).count();
    if harmonic * 2 > n {
        let mut strongest = [0.0; N_HARMONICS];
        for r in recordings {
            for (s, h) in strongest.iter_mut().zip(&r.harmonics_rel) {
                *s += h / n as f64;
            }
        }
        let k = (0..N_HARMONICS).max_by(|&a, &b| strongest[a].total_cmp(&strongest[b])).unwrap_or(0);
        lines.push(format!(
            "residual periodic with the excitation in {harmonic} of {n} recordings; strongest at harmonic {} ({:.2}% of the output amplitude on average)",
            k + 1,
            100.0 * strongest[k]
        ));
    } else {
        let mut peaks: Vec<f64> = recordings
            .iter()
            .filter(|r| r.harmonic_power_share < 0.5)
            .map(|r| r.residual_peak_hz)
            .filter(|f| f.is_finite())
            .collect();
        peaks.sort_by(f64::total_cmp);
        if let Some(median) = peaks.get(peaks.len() / 2) {
            lines.push(format!("residual mostly off the excitation harmonics in {} of {n} recordings; its strongest frequency has median {median:.1} Hz", n - harmonic));
        }
    }
    for t in trends {
        for (what, rho) in [("frequency", t.rho_frequency), ("amplitude", t.rho_amplitude)] {
            if rho.abs() >= 0.7 {
                lines.push(format!(
                    "config {}: residual {} with {what} (Spearman ρ = {rho:.2})",
                    t.config,
                    if rho > 0.0 { "grows" } else { "falls" }
                ));
            }
        }
    }
    if let Some(worst) = recordings.first() {
        lines.push(format!(
            "worst recording {} ({}, {:.2} Hz): NRMSE {:.3}",
            worst.file, worst.config, worst.frequency_hz, worst.nrmse_fitted
        ));
    }
    lines
}

/// Locate the residual of `model` (predicted force per recording) over `motions`, whose
/// configurations are named by `configs`.
pub fn locate_residuals(motions: &[Motion], configs: &[String], model: &[Vec<f64>]) -> Location {
    let mut recordings: Vec<RecordingLocation> =
        motions.iter().zip(model).map(|(m, f)| locate_one(m, &configs[m.config], f)).collect();
    let mut trends = Vec::new();
    for name in configs {
        let members: Vec<&RecordingLocation> = recordings.iter().filter(|r| &r.config == name).collect();
        if members.is_empty() {
            continue;
        }
        let nrmse: Vec<f64> = members.iter().map(|r| r.nrmse_fitted).collect();
        let rho = |pick: fn(&RecordingLocation) -> f64| {
            if members.len() < 3 {
                f64::NAN
            } else {
                crate::numeric::rank::spearman(&nrmse, &members.iter().map(|r| pick(r)).collect::<Vec<_>>())
            }
        };
        trends.push(ConfigTrend {
            config: name.clone(),
            n_recordings: members.len(),
            nrmse_mean: nrmse.iter().sum::<f64>() / members.len() as f64,
            rho_frequency: rho(|r| r.frequency_hz),
            rho_amplitude: rho(|r| r.amplitude_m),
        });
    }
    recordings.sort_by(|a, b| b.nrmse_fitted.total_cmp(&a.nrmse_fitted));
    let summary = summary(&recordings, &trends);
    Location { recordings, trends, summary }
}

/// Locate the residual of the bench calibration's fitted model over `campaign`.
pub fn locate(campaign: &Campaign, calibration: &Calibration) -> Location {
    let configs: Vec<String> = campaign.configs.iter().map(|c| c.name.clone()).collect();
    let motions: Vec<Motion> = campaign
        .recordings
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let config = configs.iter().position(|c| *c == r.config).unwrap_or(0);
            Motion::new(r, config, &calibration.kinematics[i], campaign.drive)
        })
        .collect();
    let model: Vec<Vec<f64>> = (0..campaign.recordings.len()).map(|i| fitted_force(calibration, campaign, i)).collect();
    locate_residuals(&motions, &configs, &model)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ident::calibrate::calibrate;
    use crate::ident::campaign::{Config, Drive, NominalModel, Recording};

    /// A 5 Hz, 0.1 mm test of an inerter (1000 kg, 500 N) with `viscous_ns_per_m` of
    /// hidden damping and a deterministic ±3 N dither as noise.
    fn campaign(viscous_ns_per_m: f64) -> Campaign {
        let w = TAU * 5.0;
        let n = 4000;
        let t: Vec<f64> = (0..n).map(|i| i as f64 / 2000.0).collect();
        let x: Vec<f64> = t.iter().map(|t| 1e-4 * (w * t + 0.3).sin()).collect();
        let f: Vec<f64> = t
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let v = 1e-4 * w * (w * t + 0.3).cos();
                let a = -1e-4 * w * w * (w * t + 0.3).sin();
                1000.0 * a + 500.0 * v.signum() + viscous_ns_per_m * v + 3.0 * ((i * 7919) % 13) as f64 / 6.0 - 3.0
            })
            .collect();
        Campaign {
            name: "t".into(),
            dir: ".".into(),
            model: NominalModel::InerterCoulomb,
            drive: Drive::Displacement,
            friction_n: 500.0,
            configs: vec![Config { name: "a".into(), inertance_kg: 1000.0 }],
            recordings: vec![Recording {
                file: "r.csv".into(),
                config: "a".into(),
                time_s: t,
                displacement_m: x,
                force_n: f,
                excluded: vec![],
                role: None,
                warnings: vec![],
            }],
        }
    }

    #[test]
    fn a_consistent_model_leaves_a_white_residual() {
        let c = campaign(0.0);
        let l = locate(&c, &calibrate(&c).unwrap());
        let r = &l.recordings[0];
        assert!(r.nrmse_fitted < 0.01, "{}", r.nrmse_fitted);
        assert!(r.harmonics_rel.iter().all(|h| *h < 0.002), "{:?}", r.harmonics_rel);
        assert!((r.reversal_share[0] - r.reversal_share[1]).abs() < 0.1, "{:?}", r.reversal_share);
    }

    #[test]
    fn hidden_viscous_damping_shows_in_the_odd_harmonics() {
        let clean = campaign(0.0);
        let damped = campaign(50_000.0); // c·v peaks at 157 N next to 500 N of friction
        let (lc, ld) = (locate(&clean, &calibrate(&clean).unwrap()), locate(&damped, &calibrate(&damped).unwrap()));
        let (rc, rd) = (&lc.recordings[0], &ld.recordings[0]);
        assert!(rd.nrmse_fitted > 5.0 * rc.nrmse_fitted, "{} vs {}", rd.nrmse_fitted, rc.nrmse_fitted);
        assert!(rd.harmonics_rel[0] + rd.harmonics_rel[2] > 0.01, "{:?}", rd.harmonics_rel);
    }
}
