//! Where the residual of the calibrated model lives: which part of the cycle, which
//! frequencies, and how it trends across recordings. The first step of telling missing
//! physics from noise.
//!
//! For each recording, with $r = f - \hat f$ the residual of its configuration's fitted
//! model (samples away from reversals, as in [`super::calibrate`]):
//!
//! - **cycle regions**: the share of $\sum r^2$ in samples near velocity reversal
//!   ($|v| < 0.2\,v_\max$), near peak acceleration ($|a| > 0.8\,a_\max$) and elsewhere,
//!   against the share of samples in each region (a white residual has equal shares);
//! - **spectrum**: amplitudes of the residual's harmonics 1–5 of the excitation
//!   frequency, relative to the force amplitude (least-squares fit of each harmonic);
//! - **trends**, per configuration: Spearman correlation of the recordings' residual
//!   NRMSE with their frequency and amplitude.

use super::calibrate::{Calibration, away_from_reversals, fitted_force};
use super::campaign::Campaign;
use super::least_squares;
use serde::Serialize;
use std::f64::consts::TAU;

/// Harmonics of the excitation examined in the residual.
const N_HARMONICS: usize = 5;

/// Where one recording's residual lives. Field names are JSON keys.
#[derive(Debug, Clone, Serialize)]
pub struct RecordingLocation {
    /// File.
    pub file: String,
    /// Residual NRMSE of the fitted configuration model.
    pub nrmse_fitted: f64,
    /// Share of the residual energy near velocity reversal, and share of samples there.
    pub reversal_share: [f64; 2],
    /// Share of the residual energy near peak acceleration, and share of samples there.
    pub peak_accel_share: [f64; 2],
    /// Residual amplitude at harmonics 1–5 of the excitation, / force amplitude.
    pub harmonics_rel: Vec<f64>,
}

/// Trend of the residual across a configuration's recordings.
#[derive(Debug, Clone, Serialize)]
pub struct ConfigTrend {
    /// Configuration.
    pub config: String,
    /// Spearman ρ of residual NRMSE with frequency.
    pub rho_frequency: f64,
    /// Spearman ρ of residual NRMSE with amplitude.
    pub rho_amplitude: f64,
}

/// The location of the residual over a campaign.
#[derive(Debug, Clone, Serialize)]
pub struct Location {
    /// Per recording, worst first.
    pub recordings: Vec<RecordingLocation>,
    /// Per configuration with at least three recordings.
    pub trends: Vec<ConfigTrend>,
}

/// Locate the residual of `calibration` over `campaign`.
pub fn locate(campaign: &Campaign, calibration: &Calibration) -> Location {
    let mut recordings = Vec::new();
    for (i, r) in campaign.recordings.iter().enumerate() {
        let k = &calibration.kinematics[i];
        let model = fitted_force(calibration, campaign, i);
        let v_max = k.velocity_mps.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let a_max = k.accel_mps2.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        let used = away_from_reversals(k);
        let residual: Vec<f64> = used.iter().map(|&j| r.force_n[j] - model[j]).collect();
        let energy: f64 = residual.iter().map(|x| x * x).sum::<f64>().max(f64::MIN_POSITIVE);
        let share = |inside: &dyn Fn(usize) -> bool| {
            let (mut e, mut n) = (0.0, 0usize);
            for (q, &j) in used.iter().enumerate() {
                if inside(j) {
                    e += residual[q] * residual[q];
                    n += 1;
                }
            }
            [e / energy, n as f64 / used.len().max(1) as f64]
        };
        let reversal_share = share(&|j| k.velocity_mps[j].abs() < 0.2 * v_max);
        let peak_accel_share = share(&|j| k.accel_mps2[j].abs() > 0.8 * a_max);
        let force: Vec<f64> = used.iter().map(|&j| r.force_n[j]).collect();
        let force_amplitude = super::calibrate::robust_amplitude(&force).max(f64::MIN_POSITIVE);
        let t: Vec<f64> = used.iter().map(|&j| r.time_s[j]).collect();
        let harmonics_rel = (1..=N_HARMONICS)
            .map(|h| {
                let w = TAU * k.frequency_hz * h as f64;
                let columns = vec![t.iter().map(|t| (w * t).cos()).collect(), t.iter().map(|t| (w * t).sin()).collect(), vec![1.0; t.len()]];
                least_squares::solve(&columns, &residual).map_or(f64::NAN, |(b, _)| b[0].hypot(b[1]) / force_amplitude)
            })
            .collect();
        let mean = force.iter().sum::<f64>() / force.len().max(1) as f64;
        let spread = (force.iter().map(|f| (f - mean).powi(2)).sum::<f64>() / force.len().max(1) as f64).sqrt();
        recordings.push(RecordingLocation {
            file: r.file.clone(),
            nrmse_fitted: (energy / residual.len().max(1) as f64).sqrt() / spread.max(f64::MIN_POSITIVE),
            reversal_share,
            peak_accel_share,
            harmonics_rel,
        });
    }
    let mut trends = Vec::new();
    for c in &calibration.configs {
        let members: Vec<usize> = (0..campaign.recordings.len()).filter(|&i| campaign.recordings[i].config == c.name).collect();
        if members.len() < 3 {
            continue;
        }
        let nrmse: Vec<f64> = members.iter().map(|&i| recordings[i].nrmse_fitted).collect();
        let pick = |f: fn(&super::calibrate::RecordingFit) -> f64| members.iter().map(|&i| f(&calibration.recordings[i])).collect::<Vec<f64>>();
        trends.push(ConfigTrend {
            config: c.name.clone(),
            rho_frequency: super::rank::spearman(&nrmse, &pick(|r| r.frequency_hz)),
            rho_amplitude: super::rank::spearman(&nrmse, &pick(|r| r.amplitude_m)),
        });
    }
    recordings.sort_by(|a, b| b.nrmse_fitted.total_cmp(&a.nrmse_fitted));
    Location { recordings, trends }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ident::calibrate::calibrate;
    use crate::ident::campaign::{Config, NominalModel, Recording};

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
            friction_n: 500.0,
            configs: vec![Config { name: "a".into(), inertance_kg: 1000.0 }],
            recordings: vec![Recording { file: "r.csv".into(), config: "a".into(), time_s: t, displacement_m: x, force_n: f, warnings: vec![] }],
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
