//! H1 frequency response functions from time histories: Welch averaging with a Hann
//! window and overlapping segments, multiple inputs, and the multiple coherence.
//!
//! With $X_d(f)$ and $F_d(f)$ the windowed DFTs of segment $d$ of the responses and the
//! forces, the averaged cross and auto spectra are
//! $G_{xf} = \frac{1}{n_d}\sum_d X_d F_d^H$, $G_{ff} = \frac{1}{n_d}\sum_d F_d F_d^H$,
//! $G_{xx} = \frac{1}{n_d}\sum_d |X_d|^2$, and
//!
//! $$ H_1 = G_{xf}\,G_{ff}^{-1}, \qquad \gamma^2_j = \frac{(H_1 G_{ff} H_1^H)_{jj}}{G_{xx,j}} $$
//!
//! (the multiple coherence of output $j$, the ordinary coherence for one input). $H_1$ is
//! unbiased by noise on the outputs; its random error is
//! $\sigma_{|H|}/|H| \approx \sqrt{(1-\gamma^2)/(2 n_d \gamma^2)}$.
//! Source: Bendat & Piersol, *Random Data*, 4th ed., §9.2 (Eq. 9.65) and §11.2 (Eq. 11.23).

use num_complex::Complex64;
use rustfft::FftPlanner;

/// H1 estimates on a set of lines.
#[derive(Debug, Clone, PartialEq)]
pub struct H1 {
    /// Frequency lines (Hz).
    pub frequencies_hz: Vec<f64>,
    /// `frf[line][output][input]`, output units per input unit.
    pub frf: Vec<Vec<Vec<Complex64>>>,
    /// `coherence[line][output]`: multiple coherence of each output.
    pub coherence: Vec<Vec<f64>>,
    /// Number of averaged segments.
    pub n_averages: usize,
}

/// Welch settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Welch {
    /// Samples per segment.
    pub segment: usize,
    /// Overlap fraction in [0, 1).
    pub overlap: f64,
}

/// Solves `a x = b` for a small dense complex system by Gauss–Jordan with partial pivoting;
/// `None` when `a` is numerically singular.
pub fn solve_complex(mut a: Vec<Vec<Complex64>>, mut b: Vec<Complex64>) -> Option<Vec<Complex64>> {
    let n = b.len();
    let scale = (0..n).map(|i| a[i][i].norm()).fold(0.0, f64::max);
    for col in 0..n {
        let pivot = (col..n).max_by(|&r, &s| a[r][col].norm().total_cmp(&a[s][col].norm()))?;
        if !(a[pivot][col].norm() > 1e-12 * scale) {
            return None;
        }
        a.swap(col, pivot);
        b.swap(col, pivot);
        let d = a[col][col];
        for r in 0..n {
            if r != col {
                let factor = a[r][col] / d;
                if factor != Complex64::new(0.0, 0.0) {
                    for c in col..n {
                        let v = a[col][c];
                        a[r][c] -= factor * v;
                    }
                    let v = b[col];
                    b[r] -= factor * v;
                }
            }
        }
    }
    Some((0..n).map(|i| b[i] / a[i][i]).collect())
}

/// H1 of `outputs` on `inputs` (each a channel of equally spaced samples, `dt_s` apart),
/// on the lines within `band_hz`.
///
/// # Errors
/// A message when the record is shorter than two segments per input, or the forces are
/// linearly dependent at a line (two shakers driven by the same signal).
pub fn h1(dt_s: f64, inputs: &[Vec<f64>], outputs: &[Vec<f64>], welch: Welch, band_hz: [f64; 2]) -> Result<H1, String> {
    let n = inputs.first().map_or(0, Vec::len);
    let seg = welch.segment;
    let step = ((seg as f64 * (1.0 - welch.overlap)).round() as usize).max(1);
    if n < seg {
        return Err(format!("{n} samples are fewer than one segment of {seg}"));
    }
    let n_averages = (n - seg) / step + 1;
    let m = inputs.len();
    if n_averages < 2 * m.max(1) {
        return Err(format!(
            "{n_averages} segments of {seg} samples: at least {} are needed for {m} input(s); use a shorter segment",
            2 * m.max(1)
        ));
    }
    let window: Vec<f64> =
        (0..seg).map(|k| 0.5 - 0.5 * (std::f64::consts::TAU * k as f64 / seg as f64).cos()).collect();
    let df = 1.0 / (seg as f64 * dt_s);
    let lines: Vec<usize> =
        (1..seg / 2).filter(|&k| k as f64 * df >= band_hz[0] && k as f64 * df <= band_hz[1]).collect();
    if lines.is_empty() {
        return Err(format!("no line of spacing {df:.4} Hz lies in the band {band_hz:?} Hz"));
    }
    let l = outputs.len();
    let fft = FftPlanner::<f64>::new().plan_fft_forward(seg);
    let spectrum = |x: &[f64], start: usize| -> Vec<Complex64> {
        let mean = x[start..start + seg].iter().sum::<f64>() / seg as f64;
        let mut buf: Vec<Complex64> =
            (0..seg).map(|k| Complex64::new((x[start + k] - mean) * window[k], 0.0)).collect();
        fft.process(&mut buf);
        lines.iter().map(|&k| buf[k]).collect()
    };
    let nl = lines.len();
    let zero = Complex64::new(0.0, 0.0);
    let mut gff = vec![vec![vec![zero; m]; m]; nl];
    let mut gxf = vec![vec![vec![zero; m]; l]; nl];
    let mut gxx = vec![vec![0.0; l]; nl];
    for d in 0..n_averages {
        let start = d * step;
        let f: Vec<Vec<Complex64>> = inputs.iter().map(|x| spectrum(x, start)).collect();
        let x: Vec<Vec<Complex64>> = outputs.iter().map(|x| spectrum(x, start)).collect();
        for k in 0..nl {
            for a in 0..m {
                for b in 0..m {
                    gff[k][a][b] += f[a][k] * f[b][k].conj();
                }
                for j in 0..l {
                    gxf[k][j][a] += x[j][k] * f[a][k].conj();
                }
            }
            for j in 0..l {
                gxx[k][j] += x[j][k].norm_sqr();
            }
        }
    }
    let mut frf = Vec::with_capacity(nl);
    let mut coherence = Vec::with_capacity(nl);
    for k in 0..nl {
        let mut rows = Vec::with_capacity(l);
        let mut gamma = Vec::with_capacity(l);
        for j in 0..l {
            // H_j G_ff = G_xf,j  <=>  G_ff^T H_j^T = G_xf,j^T.
            let a: Vec<Vec<Complex64>> = (0..m).map(|r| (0..m).map(|c| gff[k][c][r]).collect()).collect();
            let h = solve_complex(a, gxf[k][j].clone()).ok_or_else(|| {
                format!(
                    "the force channels are linearly dependent at {:.3} Hz (H1 needs uncorrelated inputs)",
                    lines[k] as f64 * df
                )
            })?;
            let mut explained = zero;
            for a in 0..m {
                for b in 0..m {
                    explained += h[a] * gff[k][a][b] * h[b].conj();
                }
            }
            gamma.push(if gxx[k][j] > 0.0 { (explained.re / gxx[k][j]).clamp(0.0, 1.0) } else { 0.0 });
            rows.push(h);
        }
        frf.push(rows);
        coherence.push(gamma);
    }
    Ok(H1 { frequencies_hz: lines.iter().map(|&k| k as f64 * df).collect(), frf, coherence, n_averages })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn uniform(rng: &mut rand_chacha::ChaCha8Rng) -> f64 {
        (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A single-DOF oscillator driven by white noise (exact discrete recursion of its
    /// impulse-invariant response) with output noise: H1 recovers the accelerance within
    /// the random error Bendat & Piersol give, and the coherence falls where the noise
    /// dominates (off resonance).
    #[test]
    fn recovers_an_oscillator_and_its_coherence() {
        let (fs, fn_hz, zeta, m_kg) = (256.0, 12.0, 0.02, 2.0);
        let dt = 1.0 / fs;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let n = 1 << 16;
        let force: Vec<f64> = (0..n).map(|_| uniform(&mut rng) - 0.5).collect();
        // Modal recursion: velocity-free state update of x'' + 2ζω x' + ω² x = f/m by
        // a fine RK4 (8 sub-steps), acceleration from the equation of motion.
        let w = std::f64::consts::TAU * fn_hz;
        let (mut x, mut v) = (0.0, 0.0);
        let mut accel = Vec::with_capacity(n);
        let sub = 8;
        let h = dt / sub as f64;
        for k in 0..n {
            let f0 = force[k] / m_kg;
            let f1 = force[(k + 1).min(n - 1)] / m_kg;
            accel.push(f0 - 2.0 * zeta * w * v - w * w * x);
            for s in 0..sub {
                let ft = |t: f64| f0 + (f1 - f0) * t;
                let (t0, t1) = (s as f64 / sub as f64, (s as f64 + 1.0) / sub as f64);
                let a = |x: f64, v: f64, f: f64| f - 2.0 * zeta * w * v - w * w * x;
                let tm = 0.5 * (t0 + t1);
                let (k1x, k1v) = (v, a(x, v, ft(t0)));
                let (k2x, k2v) = (v + 0.5 * h * k1v, a(x + 0.5 * h * k1x, v + 0.5 * h * k1v, ft(tm)));
                let (k3x, k3v) = (v + 0.5 * h * k2v, a(x + 0.5 * h * k2x, v + 0.5 * h * k2v, ft(tm)));
                let (k4x, k4v) = (v + h * k3v, a(x + h * k3x, v + h * k3v, ft(t1)));
                x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
                v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            }
        }
        let rms = (accel.iter().map(|a| a * a).sum::<f64>() / n as f64).sqrt();
        let noisy: Vec<f64> = accel.iter().map(|a| a + 0.05 * rms * (uniform(&mut rng) - 0.5) * 12f64.sqrt()).collect();
        let est = h1(dt, &[force], &[noisy], Welch { segment: 1024, overlap: 0.5 }, [2.0, 60.0]).unwrap();
        assert!(est.n_averages > 100);
        let mut worst: f64 = 0.0;
        for (k, f) in est.frequencies_hz.iter().enumerate() {
            let om = std::f64::consts::TAU * f;
            let exact = Complex64::new(-om * om, 0.0) / (m_kg * Complex64::new(w * w - om * om, 2.0 * zeta * w * om));
            let g = est.coherence[k][0];
            // Bias of the Hann window at the resonance (half-power bandwidth 0.48 Hz against
            // 0.25 Hz lines) is allowed for within 10% there.
            let random = ((1.0 - g) / (2.0 * est.n_averages as f64 * g)).sqrt();
            let tol = 5.0 * random + if (f - fn_hz).abs() < 1.0 { 0.1 } else { 0.01 };
            let err = (est.frf[k][0][0] - exact).norm() / exact.norm();
            assert!(err < tol, "{f} Hz: error {err}, tolerance {tol}, coherence {g}");
            worst = worst.max(err);
        }
        let at = |hz: f64| est.frequencies_hz.iter().position(|f| (f - hz).abs() < 0.2).unwrap();
        let (g_res, g_mid, g_far) =
            (est.coherence[at(fn_hz)][0], est.coherence[at(14.0)][0], est.coherence[at(55.0)][0]);
        // The coherence dips at the resonance, where 0.25 Hz lines do not resolve the 0.48 Hz
        // half-power band (resolution bias, Bendat & Piersol §9.1), and where noise dominates.
        assert!(g_res > 0.7 && g_mid > 0.99 && g_far < g_mid, "coherence {g_res} / {g_mid} / {g_far}");
        assert!(worst > 0.0);
    }

    #[test]
    fn dependent_forces_and_short_records_are_errors() {
        let x: Vec<f64> = (0..8192).map(|k| ((k * 7919) % 101) as f64 - 50.0).collect();
        let e = h1(
            1e-3,
            &[x.clone(), x.clone()],
            std::slice::from_ref(&x),
            Welch { segment: 512, overlap: 0.5 },
            [1.0, 100.0],
        );
        assert!(e.unwrap_err().contains("linearly dependent"));
        let e =
            h1(1e-3, &[x[..600].to_vec()], &[x[..600].to_vec()], Welch { segment: 512, overlap: 0.5 }, [1.0, 100.0]);
        assert!(e.unwrap_err().contains("segments"));
    }
}
