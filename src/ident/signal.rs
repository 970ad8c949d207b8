//! Kinematics of a recording: velocity and acceleration of the driven terminal from its
//! noisy displacement, and its frequency and amplitude, all estimated from the signal.
//!
//! - **Frequency**: the peak of the Hann-windowed periodogram of the detrended
//!   displacement (zero-padded FFT, rustfft), refined by a parabola through the three
//!   bins around it.
//! - **Periodic records**: displacement fitted by least squares with a linear trend and
//!   harmonics 1–5 of that frequency. When the fit explains more than 99.99% of the
//!   variance, velocity and acceleration are the fit's exact derivatives: noise on the
//!   displacement (0.2 µm in the paper's rig) would otherwise be amplified by $1/\Delta t^2$.
//!   The amplitude is that of the first harmonic.
//! - **Records that repeat** (a multisine of many periods: the displacement over the
//!   last three quarters matches itself one period later to within 0.1 % of its variance,
//!   at least twice as well as one sample either way):
//!   the whole periods at the end of the record are averaged, and velocity and
//!   acceleration are the exact derivatives $i\omega X_m$, $-\omega^2 X_m$ at the lines
//!   whose power stands 25× above the period-to-period scatter (the excited lines and the
//!   distortion they cause; the other lines are noise and are dropped). No filter bias
//!   at any frequency up to Nyquist. The samples before those periods (the transient of
//!   the start) are marked unsettled and not scored.
//! - **Other records** (random, swept, non-repeating): a cubic Savitzky–Golay filter,
//!   window about 1/8 of the period at the band edge of the *velocity* (the frequency
//!   below which 99.9% of the velocity variance lies: a drive's acceleration phases live
//!   well above the displacement's band; on the EMPS recordings the displacement's edge
//!   gave a window 13× too wide and an inertia 40% too high), at least 7 samples. At the edges, the
//!   cubic fitted to the first (last) full window is differentiated at each edge sample.
//!   The amplitude is half the 1–99% percentile range.

use crate::numeric::golden;
use crate::numeric::{least_squares, rank};
use rustfft::{FftPlanner, num_complex::Complex};
use std::f64::consts::TAU;

/// Harmonics in the periodic fit.
const N_HARMONICS: usize = 5;
/// Fraction of variance above which a record counts as periodic.
const PERIODIC_R2: f64 = 0.9999;

/// How the derivatives were obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Exact derivatives of a harmonic fit.
    Harmonic,
    /// Savitzky–Golay filtering.
    SavitzkyGolay,
    /// Exact derivatives at the lines of a repeating record.
    Periodic,
}

/// Kinematics of one record.
#[derive(Debug, Clone, PartialEq)]
pub struct Kinematics {
    /// Smoothed displacement (m): the harmonic fit or the filter's value.
    pub displacement_m: Vec<f64>,
    /// Velocity (m/s).
    pub velocity_mps: Vec<f64>,
    /// Acceleration (m/s²).
    pub accel_mps2: Vec<f64>,
    /// Dominant frequency (Hz).
    pub frequency_hz: f64,
    /// Amplitude (m).
    pub amplitude_m: f64,
    /// Method used.
    pub method: Method,
    /// First sample the kinematics describe (later than 0 where a repeating record's
    /// start is a transient the periodic reconstruction does not follow).
    pub settled_from: usize,
}

/// Median time step (s).
pub fn median_step(time_s: &[f64]) -> f64 {
    let mut steps: Vec<f64> = time_s.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    steps[steps.len() / 2]
}

/// Hann-windowed, zero-padded periodogram of the mean-removed `x`: power per bin and
/// the bin width (Hz).
pub fn periodogram(x: &[f64], dt: f64) -> (Vec<f64>, f64) {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    let size = (2 * n).next_power_of_two();
    let mut buffer: Vec<Complex<f64>> = (0..size)
        .map(|i| {
            if i < n {
                let w = 0.5 - 0.5 * (TAU * i as f64 / (n - 1) as f64).cos();
                Complex::new((x[i] - mean) * w, 0.0)
            } else {
                Complex::new(0.0, 0.0)
            }
        })
        .collect();
    FftPlanner::new().plan_fft_forward(size).process(&mut buffer);
    (buffer[..size / 2].iter().map(|c| c.norm_sqr()).collect(), 1.0 / (size as f64 * dt))
}

/// Dominant frequency (Hz): the periodogram peak, refined by a parabola through the
/// log power of the three bins around it.
fn peak_frequency(power: &[f64], bin_hz: f64) -> f64 {
    let k = (2..power.len() - 1).max_by(|&a, &b| power[a].total_cmp(&power[b])).unwrap_or(1);
    let (l, c, r) = (power[k - 1].max(1e-300).ln(), power[k].max(1e-300).ln(), power[k + 1].max(1e-300).ln());
    let shift = if l - 2.0 * c + r != 0.0 { 0.5 * (l - r) / (l - 2.0 * c + r) } else { 0.0 };
    (k as f64 + shift.clamp(-0.5, 0.5)) * bin_hz
}

/// Frequency (Hz) below which `fraction` of the variance of a spectrum lies.
fn band_edge(power: &[f64], bin_hz: f64, fraction: f64) -> f64 {
    let total: f64 = power[1..].iter().sum();
    let mut sum = 0.0;
    for (k, p) in power.iter().enumerate().skip(1) {
        sum += p;
        if sum >= fraction * total {
            return k as f64 * bin_hz;
        }
    }
    power.len() as f64 * bin_hz
}

/// Dominant frequency (Hz) of `x` sampled every `dt`.
pub fn dominant_frequency(x: &[f64], dt: f64) -> f64 {
    let (power, bin) = periodogram(x, dt);
    peak_frequency(&power, bin)
}

/// Velocity, acceleration, frequency and amplitude of a displacement record.
pub fn kinematics(time_s: &[f64], x: &[f64]) -> Kinematics {
    let dt = median_step(time_s);
    let (power, bin) = periodogram(x, dt);
    // The periodogram peak is good to a fraction of a bin; the harmonic fit needs better
    // (a phase drift over the record ruins the derivatives): refine on the fit itself.
    let frequency_hz = refine_frequency(time_s, x, peak_frequency(&power, bin), bin);
    if let Some(k) = harmonic(time_s, x, frequency_hz, N_HARMONICS) {
        return k;
    }
    // The window follows the fastest content that matters, not the dominant tone: a
    // cubic over 1/8 of the period of the band edge keeps its acceleration within ~1%.
    let velocity_power: Vec<f64> = power.iter().enumerate().map(|(k, p)| p * (k as f64 * bin).powi(2)).collect();
    let fastest = band_edge(&velocity_power, bin, 0.999).max(frequency_hz);
    let half = ((1.0 / (fastest * dt) / 16.0).round() as usize).max(3);
    let sorted = rank::sorted(x);
    let amplitude_m = 0.5 * (rank::percentile(&sorted, 0.99) - rank::percentile(&sorted, 0.01));
    if let Some(k) = repeating(x, dt, frequency_hz, amplitude_m) {
        return k;
    }
    let (displacement_m, velocity_mps, accel_mps2) = savitzky_golay(x, dt, half);
    Kinematics {
        displacement_m,
        velocity_mps,
        accel_mps2,
        frequency_hz,
        amplitude_m,
        method: Method::SavitzkyGolay,
        settled_from: 0,
    }
}

/// Most periods a repeating record is searched for.
const MAX_PERIODS: usize = 64;
/// Mismatch of a record with itself one period later, relative to its variance, below
/// which it repeats.
const REPEAT_MISMATCH: f64 = 1e-3;
/// Power over period-to-period scatter above which a line is kept.
const LINE_SNR: f64 = 25.0;

/// The period (samples) with which `x` repeats over its last three quarters, the shortest
/// of a whole fraction (1/2 … 1/64) of its length whose one-period mismatch is under
/// 0.1 % of the variance and under half that a sample either way; None otherwise.
pub fn repeat_period(x: &[f64]) -> Option<usize> {
    let n = x.len();
    let from = n / 4;
    let mean = x[from..].iter().sum::<f64>() / (n - from).max(1) as f64;
    let variance: f64 = x[from..].iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - from).max(1) as f64;
    if !(variance > 0.0) {
        return None;
    }
    let mismatch = |length: usize| {
        (from..n - length).map(|i| (x[i + length] - x[i]).powi(2)).sum::<f64>() / (n - length - from) as f64
    };
    (2..=MAX_PERIODS).rev().map(|p| n / p).find(|&length| {
        if length < 16 || n - from < 2 * length + 2 {
            return false;
        }
        // An exact period: a sample either way matches at least twice as badly (a record
        // that only nearly repeats, such as a replayed trajectory, is not periodic: its
        // periodic extension would jump at the seam).
        let at = mismatch(length);
        at < REPEAT_MISMATCH * variance && 2.0 * at < mismatch(length - 1).min(mismatch(length + 1))
    })
}

/// Kinematics of a record that repeats with a period of a whole fraction of its length
/// (see the module docs), or None.
fn repeating(x: &[f64], dt: f64, frequency_hz: f64, amplitude_m: f64) -> Option<Kinematics> {
    let n = x.len();
    let from = n / 4;
    let period = repeat_period(x)?;
    let n_periods = (n - from) / period;
    let start = n - n_periods * period;
    let mut planner = FftPlanner::new();
    let fft = planner.plan_fft_forward(period);
    let spectra: Vec<Vec<Complex<f64>>> = (0..n_periods)
        .map(|k| {
            let mut buffer: Vec<Complex<f64>> =
                x[start + k * period..start + (k + 1) * period].iter().map(|&v| Complex::new(v, 0.0)).collect();
            fft.process(&mut buffer);
            buffer
        })
        .collect();
    let average: Vec<Complex<f64>> =
        (0..period).map(|m| spectra.iter().map(|s| s[m]).sum::<Complex<f64>>() / n_periods as f64).collect();
    // Scatter of the average per line, pooled (median) over the lines: white noise.
    let mut scatter: Vec<f64> = (0..period)
        .map(|m| {
            spectra.iter().map(|s| (s[m] - average[m]).norm_sqr()).sum::<f64>() / (n_periods * (n_periods - 1)) as f64
        })
        .collect();
    scatter.sort_by(f64::total_cmp);
    let floor = scatter[period / 2].max(f64::MIN_POSITIVE);
    let (mut xs, mut vs, mut accs) = (
        vec![Complex::new(0.0, 0.0); period],
        vec![Complex::new(0.0, 0.0); period],
        vec![Complex::new(0.0, 0.0); period],
    );
    for m in 0..period {
        let signed = if 2 * m > period { m as f64 - period as f64 } else { m as f64 };
        let w = TAU * signed / (period as f64 * dt);
        if m == 0 {
            xs[0] = average[0];
        } else if average[m].norm_sqr() > LINE_SNR * floor && 2 * m != period {
            xs[m] = average[m];
            vs[m] = average[m] * Complex::new(0.0, w);
            accs[m] = average[m] * (-w * w);
        }
    }
    let inverse = planner.plan_fft_inverse(period);
    for buffer in [&mut xs, &mut vs, &mut accs] {
        inverse.process(buffer);
    }
    let at = |values: &[Complex<f64>], i: usize| values[(i + n_periods * period - start) % period].re / period as f64;
    Some(Kinematics {
        displacement_m: (0..n).map(|i| at(&xs, i)).collect(),
        velocity_mps: (0..n).map(|i| at(&vs, i)).collect(),
        accel_mps2: (0..n).map(|i| at(&accs, i)).collect(),
        frequency_hz,
        amplitude_m,
        method: Method::Periodic,
        settled_from: start,
    })
}

/// Frequency in `[f - bin, f + bin]` whose single-harmonic fit leaves the least residual
/// (golden-section search).
fn refine_frequency(time_s: &[f64], x: &[f64], f: f64, bin: f64) -> f64 {
    let residual = |freq: f64| harmonic_residual(time_s, x, freq, 1).unwrap_or(f64::INFINITY);
    golden::minimize(residual, (f - bin).max(0.5 * f), f + bin, 1e-10).0
}

/// Least-squares fit of a trend and `n` harmonics of `frequency_hz`: coefficients and
/// the fitted values.
fn harmonic_fit(time_s: &[f64], x: &[f64], frequency_hz: f64, n: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    let w = TAU * frequency_hz;
    let t0 = time_s[0];
    let mut columns = vec![vec![1.0; x.len()], time_s.iter().map(|t| t - t0).collect()];
    for h in 1..=n {
        let hw = h as f64 * w;
        columns.push(time_s.iter().map(|t| (hw * (t - t0)).cos()).collect());
        columns.push(time_s.iter().map(|t| (hw * (t - t0)).sin()).collect());
    }
    let (beta, _) = least_squares::solve(&columns, x)?;
    let fitted = (0..x.len()).map(|i| columns.iter().zip(&beta).map(|(c, b)| c[i] * b).sum()).collect();
    Some((beta, fitted))
}

fn harmonic_residual(time_s: &[f64], x: &[f64], frequency_hz: f64, n: usize) -> Option<f64> {
    let (_, fitted) = harmonic_fit(time_s, x, frequency_hz, n)?;
    Some(x.iter().zip(&fitted).map(|(v, f): (&f64, &f64)| (v - f).powi(2)).sum())
}

fn harmonic(time_s: &[f64], x: &[f64], frequency_hz: f64, n: usize) -> Option<Kinematics> {
    let (w, t0) = (TAU * frequency_hz, time_s[0]);
    let (beta, fitted): (Vec<f64>, Vec<f64>) = harmonic_fit(time_s, x, frequency_hz, n)?;
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let total: f64 = x.iter().map(|v| (v - mean).powi(2)).sum();
    let residual: f64 = x.iter().zip(&fitted).map(|(v, f)| (v - f).powi(2)).sum();
    if total <= 0.0 || 1.0 - residual / total < PERIODIC_R2 {
        return None;
    }
    let (mut velocity, mut accel) = (vec![beta[1]; x.len()], vec![0.0; x.len()]);
    for h in 1..=n {
        let (a, b, hw) = (beta[2 * h], beta[2 * h + 1], h as f64 * w);
        for (i, t) in time_s.iter().enumerate() {
            let (s, c) = (hw * (t - t0)).sin_cos();
            velocity[i] += hw * (-a * s + b * c);
            accel[i] -= hw * hw * (a * c + b * s);
        }
    }
    Some(Kinematics {
        displacement_m: fitted,
        velocity_mps: velocity,
        accel_mps2: accel,
        frequency_hz,
        amplitude_m: beta[2].hypot(beta[3]),
        method: Method::Harmonic,
        settled_from: 0,
    })
}

/// Smoothed value, first and second derivatives by a cubic Savitzky–Golay filter of
/// half-width `half`.
pub fn savitzky_golay(x: &[f64], dt: f64, half: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = x.len();
    let half = half.min((n - 1) / 2).max(2);
    let width = 2 * half + 1;
    // Cubic fitted on window samples at offsets u = -half..=half (in steps).
    let fit = |start: usize| -> [f64; 4] {
        let offsets: Vec<f64> = (0..width).map(|k| k as f64 - half as f64).collect();
        let columns: Vec<Vec<f64>> = (0..4).map(|p| offsets.iter().map(|u| u.powi(p)).collect()).collect();
        let y = &x[start..start + width];
        let (beta, _) = least_squares::solve(&columns, y).expect("polynomial columns are independent");
        [beta[0], beta[1], beta[2], beta[3]]
    };
    let derivatives = |c: [f64; 4], u: f64| {
        (
            c[0] + u * (c[1] + u * (c[2] + u * c[3])),
            (c[1] + 2.0 * c[2] * u + 3.0 * c[3] * u * u) / dt,
            (2.0 * c[2] + 6.0 * c[3] * u) / (dt * dt),
        )
    };
    let (mut s, mut v, mut a) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for i in half..n - half {
        (s[i], v[i], a[i]) = derivatives(fit(i - half), 0.0);
    }
    let (first, last) = (fit(0), fit(n - width));
    for i in 0..half {
        (s[i], v[i], a[i]) = derivatives(first, i as f64 - half as f64);
        let j = n - half + i;
        (s[j], v[j], a[j]) = derivatives(last, (i + 1) as f64);
    }
    (s, v, a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harmonic_record_gives_exact_derivatives() {
        let dt = 1.0 / 2000.0;
        let t: Vec<f64> = (0..4000).map(|i| i as f64 * dt).collect();
        let (f, amp) = (7.3, 1e-4);
        let x: Vec<f64> = t.iter().map(|t| amp * (TAU * f * t + 0.4).sin() + 2e-5).collect();
        let k = kinematics(&t, &x);
        assert_eq!(k.method, Method::Harmonic);
        assert!((k.frequency_hz - f).abs() < 1e-3, "{}", k.frequency_hz);
        assert!((k.amplitude_m - amp).abs() < 1e-8);
        let w = TAU * f;
        for i in [0, 1234, 3999] {
            assert!((k.velocity_mps[i] - amp * w * (w * t[i] + 0.4).cos()).abs() < 1e-3 * amp * w);
            assert!((k.accel_mps2[i] + amp * w * w * (w * t[i] + 0.4).sin()).abs() < 1e-3 * amp * w * w);
        }
    }

    #[test]
    fn savitzky_golay_differentiates_a_cubic_exactly_including_edges() {
        let dt = 0.01;
        let x: Vec<f64> = (0..50)
            .map(|i| {
                let t = i as f64 * dt;
                1.0 + 2.0 * t - 3.0 * t * t + 0.5 * t * t * t
            })
            .collect();
        let (s, v, a) = savitzky_golay(&x, dt, 4);
        for i in [0, 3, 25, 46, 49] {
            let t = i as f64 * dt;
            assert!((s[i] - x[i]).abs() < 1e-12, "x[{i}]");
            assert!((v[i] - (2.0 - 6.0 * t + 1.5 * t * t)).abs() < 1e-9, "v[{i}]");
            assert!((a[i] - (-6.0 + 3.0 * t)).abs() < 1e-6, "a[{i}]");
        }
    }

    #[test]
    fn random_motion_falls_back_to_savitzky_golay() {
        let dt = 1.0 / 2000.0;
        let t: Vec<f64> = (0..4000).map(|i| i as f64 * dt).collect();
        // Two incommensurate tones: not periodic at the dominant frequency.
        let (f1, f2) = (3.0, 3.0 * 5f64.sqrt());
        let x: Vec<f64> = t.iter().map(|t| 1e-4 * ((TAU * f1 * t).sin() + 0.8 * (TAU * f2 * t).sin())).collect();
        let k = kinematics(&t, &x);
        assert_eq!(k.method, Method::SavitzkyGolay);
        let v_max = 1e-4 * TAU * (f1 + 0.8 * f2);
        // Interior to 0.5% of the peak velocity; the extrapolated edge samples to 5%.
        for (i, tolerance) in [(0, 0.05), (1000, 0.005), (2000, 0.005), (3999, 0.05)] {
            let v = 1e-4 * (TAU * f1 * (TAU * f1 * t[i]).cos() + 0.8 * TAU * f2 * (TAU * f2 * t[i]).cos());
            assert!((k.velocity_mps[i] - v).abs() < tolerance * v_max, "v[{i}] {} vs {v}", k.velocity_mps[i]);
        }
    }
}
