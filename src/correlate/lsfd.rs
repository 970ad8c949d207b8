//! Least-squares frequency-domain (LSFD) estimation of mode shapes, with the poles refined
//! by variable projection, and their uncertainty.
//!
//! Every measured accelerance $A_{oj}(\omega)$ (output $o$, reference $j$) is modelled as
//!
//! $$ A_{oj}(\omega) = \sum_r (i\omega)^2\left[\frac{R_{ojr}}{i\omega-\lambda_r}
//!    + \frac{\bar R_{ojr}}{i\omega-\bar\lambda_r}\right] + L_{oj} + U_{oj}\,(i\omega)^2, $$
//!
//! residues $R_{ojr}$, a lower residual $L$ (modes below the band, rigid-body mass line)
//! and an upper residual $U$ (modes above it: residual flexibility). For given poles the
//! model is linear in $(\Re R, \Im R, L, U)$ with one design matrix for all FRFs, solved by
//! one QR; the poles $\lambda_r = -\zeta_r\omega_r + i\omega_r\sqrt{1-\zeta_r^2}$ are refined
//! by bounded Levenberg–Marquardt on the projected residual (variable projection, Golub &
//! Pereyra 1973) over $(\ln f_r, \ln\zeta_r)$, within 1% of the pLSCF frequency and a factor
//! 3 of its damping. Each FRF is divided by its RMS so that all
//! count alike.
//!
//! **Shapes.** With the participation factors $l_r$ of pLSCF, $R_{\cdot jr} = \psi_r l_{jr}$, so
//! $\psi_{or} = \sum_j \bar l_{jr}R_{ojr} / \sum_j |l_{jr}|^2$ over the references measured at
//! $o$; the real shape is $\Re(e^{i\theta}\psi_r)$ with $\theta$ maximising its norm.
//!
//! **Uncertainty.** $\sigma^2 = \mathrm{RSS}/(N-p)$, inflated by $(1+\rho)/(1-\rho)$ for the
//! lag-1 autocorrelation $\rho$ of the residuals along frequency; the pole covariance is
//! $\sigma^2(J^TJ)^{-1}$ at the optimum, the residues' $\sigma^2(A^TA)^{-1}$; 95% intervals
//! are ±1.96σ (mapped through the logarithm for $f$ and $\zeta$).

use super::stabilisation::Selected;
use crate::numeric::levenberg_marquardt::{Space, minimize};
use faer::Mat;
use faer::linalg::solvers::SolveLstsq;
use num_complex::Complex64;

/// The FRFs of one identification: common lines, each FRF with its row (measured DOF)
/// and reference.
#[derive(Debug, Clone, PartialEq)]
pub struct FrfSet {
    /// Lines (Hz).
    pub frequencies_hz: Vec<f64>,
    /// (row, reference, accelerance on the lines).
    pub frfs: Vec<(usize, usize, Vec<Complex64>)>,
    /// Number of rows (measured DOFs).
    pub n_rows: usize,
    /// Number of references.
    pub n_references: usize,
}

/// An identified mode.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TestMode {
    /// Natural frequency (Hz).
    pub frequency_hz: f64,
    /// Damping ratio.
    pub damping_ratio: f64,
    /// 95% intervals: `frequency_hz`, `damping_ratio`.
    pub ci95: std::collections::BTreeMap<String, [f64; 2]>,
    /// Real shape over the rows (unit norm, largest component positive); NaN where unmeasured.
    pub shape: Vec<f64>,
    /// Standard deviation of each shape component (same normalisation).
    pub shape_std: Vec<f64>,
    /// Mean phase scatter of the complex shape from its real form (rad): near 0 for normal modes.
    pub complexity_rad: f64,
    /// Number of stable orders in the stabilisation diagram.
    pub n_stable_orders: usize,
}

/// The identification result.
#[derive(Debug, Clone)]
pub struct Identified {
    /// Modes, ascending.
    pub modes: Vec<TestMode>,
    /// Model FRFs on the set's lines, in the order of `FrfSet::frfs`.
    pub synthesised: Vec<Vec<Complex64>>,
    /// NRMSE of the modal model over all FRFs.
    pub nrmse: f64,
    /// LM iterations of the pole refinement.
    pub iterations: usize,
}

fn pole(f_hz: f64, zeta: f64) -> Complex64 {
    let w = std::f64::consts::TAU * f_hz;
    Complex64::new(-zeta * w, w * (1.0 - zeta * zeta).max(0.0).sqrt())
}

/// Design matrix (2 N_f × (2 n + 2), real and imaginary parts stacked) for poles `poles`.
fn design(lines: &[f64], poles: &[Complex64]) -> Mat<f64> {
    let nf = lines.len();
    let k = 2 * poles.len() + 2;
    let mut a = Mat::<f64>::zeros(2 * nf, k);
    for (i, f) in lines.iter().enumerate() {
        let iw = Complex64::new(0.0, std::f64::consts::TAU * f);
        let iw2 = iw * iw;
        for (r, l) in poles.iter().enumerate() {
            let p = iw2 / (iw - l);
            let q = iw2 / (iw - l.conj());
            let re_basis = p + q;
            let im_basis = Complex64::new(0.0, 1.0) * (p - q);
            a[(i, 2 * r)] = re_basis.re;
            a[(nf + i, 2 * r)] = re_basis.im;
            a[(i, 2 * r + 1)] = im_basis.re;
            a[(nf + i, 2 * r + 1)] = im_basis.im;
        }
        a[(i, k - 2)] = 1.0;
        a[(i, k - 1)] = iw2.re;
        a[(nf + i, k - 1)] = iw2.im;
    }
    a
}

/// Data matrix (2 N_f × n_frf), each FRF divided by its RMS; and those RMS values.
fn data(set: &FrfSet) -> (Mat<f64>, Vec<f64>) {
    let nf = set.frequencies_hz.len();
    let mut y = Mat::<f64>::zeros(2 * nf, set.frfs.len());
    let mut scales = Vec::with_capacity(set.frfs.len());
    for (c, (_, _, v)) in set.frfs.iter().enumerate() {
        let rms = (v.iter().map(|x| x.norm_sqr()).sum::<f64>() / nf as f64).sqrt().max(f64::MIN_POSITIVE);
        for (i, x) in v.iter().enumerate() {
            y[(i, c)] = x.re / rms;
            y[(nf + i, c)] = x.im / rms;
        }
        scales.push(rms);
    }
    (y, scales)
}

/// Least-squares coefficients (k × n_frf) of `y` on `a`.
fn coefficients(a: &Mat<f64>, y: &Mat<f64>) -> Mat<f64> {
    a.qr().solve_lstsq(y)
}

/// Identify mode shapes and refine the poles of `selected` on `set`.
///
/// # Errors
/// A message when there are fewer data than unknowns or the fit fails.
pub fn identify(set: &FrfSet, selected: &[Selected]) -> Result<Identified, String> {
    let nf = set.frequencies_hz.len();
    let n = selected.len();
    if n == 0 {
        return Err("no stable pole in the band: no mode to identify".into());
    }
    let k = 2 * n + 2;
    if 2 * nf <= k + 2 {
        return Err(format!("{nf} lines are too few for {n} modes"));
    }
    let (y, scales) = data(set);
    let lines = &set.frequencies_hz;
    let start: Vec<f64> = selected.iter().flat_map(|s| [s.pole.frequency_hz.ln(), s.pole.damping_ratio.ln()]).collect();
    let residuals = |p: &[f64], out: &mut Vec<f64>| {
        let poles: Vec<Complex64> = (0..n).map(|r| pole(p[2 * r].exp(), p[2 * r + 1].exp())).collect();
        let a = design(lines, &poles);
        let c = coefficients(&a, &y);
        let e = &y - &a * &c;
        out.clear();
        for col in 0..e.ncols() {
            out.extend(e.col(col).iter().copied());
        }
    };
    let mut lower = Vec::with_capacity(2 * n);
    let mut upper = Vec::with_capacity(2 * n);
    // The refinement polishes the pLSCF poles: within 1% in frequency and a factor 3 in
    // damping (a pole let loose drifts into a broad one that absorbs the residual terms).
    for s in selected {
        let (f, z) = (s.pole.frequency_hz.ln(), s.pole.damping_ratio.clamp(1e-4, 0.3).ln());
        lower.extend([f - 0.01, (z - 3f64.ln()).max(1e-4f64.ln())]);
        upper.extend([f + 0.01, (z + 3f64.ln()).min(0.3f64.ln())]);
    }
    let space = Space { lower, upper, scale: (0..2 * n).map(|i| if i % 2 == 0 { 1e-3 } else { 0.05 }).collect() };
    let fit = minimize(&residuals, &start, &space, 40).ok_or("the LSFD residuals are not finite at the pLSCF poles")?;
    let p = &fit.params;
    let poles: Vec<Complex64> = (0..n).map(|r| pole(p[2 * r].exp(), p[2 * r + 1].exp())).collect();
    let a = design(lines, &poles);
    let c = coefficients(&a, &y);
    let e = &y - &a * &c;
    let n_data = (2 * nf * set.frfs.len()) as f64;
    let n_params = (k * set.frfs.len() + 2 * n) as f64;
    let rss: f64 = e.col_iter().flat_map(|c| c.iter().map(|v| v * v).collect::<Vec<_>>()).sum();
    // Lag-1 autocorrelation along frequency (real and imaginary parts separately).
    let mut lagged = 0.0;
    for col in e.col_iter() {
        for half in 0..2 {
            for i in 1..nf {
                lagged += col[half * nf + i] * col[half * nf + i - 1];
            }
        }
    }
    let rho = if rss > 0.0 { (lagged / rss).clamp(0.0, 0.95) } else { 0.0 };
    let sigma2 = rss / (n_data - n_params).max(1.0) * (1.0 + rho) / (1.0 - rho);
    // Residue covariance factor (AᵀA)⁻¹ (same for every FRF).
    let ata = a.transpose() * &a;
    let ata_inv = {
        use faer::linalg::solvers::Solve;
        ata.partial_piv_lu().solve(Mat::<f64>::identity(k, k))
    };
    let total: f64 = y.col_iter().flat_map(|c| c.iter().map(|v| v * v).collect::<Vec<_>>()).sum();
    let nrmse = (rss / total.max(f64::MIN_POSITIVE)).sqrt();
    let synthesised: Vec<Vec<Complex64>> = (0..set.frfs.len())
        .map(|col| {
            let m = &a * c.col(col);
            (0..nf).map(|i| Complex64::new(m[i], m[nf + i]) * scales[col]).collect()
        })
        .collect();
    let mut modes = Vec::with_capacity(n);
    for (r, s) in selected.iter().enumerate() {
        let (f, z) = (p[2 * r].exp(), p[2 * r + 1].exp());
        let var = |i: usize| fit.inverse_normal.as_ref().map_or(f64::NAN, |inv| inv[i][i] * sigma2);
        let (sf, sz) = (var(2 * r).max(0.0).sqrt(), var(2 * r + 1).max(0.0).sqrt());
        let mut ci95 = std::collections::BTreeMap::new();
        ci95.insert("frequency_hz".to_string(), [f * (-1.96 * sf).exp(), f * (1.96 * sf).exp()]);
        ci95.insert("damping_ratio".to_string(), [z * (-1.96 * sz).exp(), z * (1.96 * sz).exp()]);
        // ψ_o = Σ_j conj(l_j) R_oj / Σ_j |l_j|² over the references measured at o.
        let l = &s.pole.participation;
        let mut num = vec![Complex64::new(0.0, 0.0); set.n_rows];
        let mut den = vec![0.0; set.n_rows];
        let mut var_num = vec![0.0; set.n_rows];
        let var_re = ata_inv[(2 * r, 2 * r)] * sigma2;
        let var_im = ata_inv[(2 * r + 1, 2 * r + 1)] * sigma2;
        for (col, (row, reference, _)) in set.frfs.iter().enumerate() {
            let residue = Complex64::new(c[(2 * r, col)], c[(2 * r + 1, col)]) * scales[col];
            let lj = l.get(*reference).copied().unwrap_or(Complex64::new(1.0, 0.0));
            num[*row] += lj.conj() * residue;
            den[*row] += lj.norm_sqr();
            var_num[*row] += lj.norm_sqr() * (var_re + var_im) * scales[col] * scales[col];
        }
        let psi: Vec<Complex64> = (0..set.n_rows)
            .map(|o| if den[o] > 0.0 { num[o] / den[o] } else { Complex64::new(f64::NAN, 0.0) })
            .collect();
        let psi_var: Vec<f64> =
            (0..set.n_rows).map(|o| if den[o] > 0.0 { var_num[o] / (den[o] * den[o]) } else { f64::NAN }).collect();
        let measured: Vec<usize> = (0..set.n_rows).filter(|&o| den[o] > 0.0).collect();
        let sum_sq: Complex64 = measured.iter().map(|&o| psi[o] * psi[o]).sum();
        let theta = -0.5 * sum_sq.arg();
        let rot = Complex64::from_polar(1.0, theta);
        let mut shape: Vec<f64> = psi.iter().map(|v| (v * rot).re).collect();
        let norm = measured.iter().map(|&o| shape[o] * shape[o]).sum::<f64>().sqrt().max(f64::MIN_POSITIVE);
        let biggest = measured.iter().copied().max_by(|&a, &b| shape[a].abs().total_cmp(&shape[b].abs()));
        let sign = biggest.map_or(1.0, |b| shape[b].signum());
        shape.iter_mut().for_each(|v| *v *= sign / norm);
        let shape_std: Vec<f64> = psi_var.iter().map(|v| (0.5 * v).max(0.0).sqrt() / norm).collect();
        let complexity_rad = {
            let w: f64 = measured.iter().map(|&o| psi[o].norm()).sum::<f64>().max(f64::MIN_POSITIVE);
            measured
                .iter()
                .map(|&o| {
                    let v = psi[o] * rot;
                    let d = v.arg();
                    let d = if d > std::f64::consts::FRAC_PI_2 {
                        d - std::f64::consts::PI
                    } else if d < -std::f64::consts::FRAC_PI_2 {
                        d + std::f64::consts::PI
                    } else {
                        d
                    };
                    psi[o].norm() * d.abs()
                })
                .sum::<f64>()
                / w
        };
        modes.push(TestMode {
            frequency_hz: f,
            damping_ratio: z,
            ci95,
            shape,
            shape_std,
            complexity_rad,
            n_stable_orders: s.n_stable_orders,
        });
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| modes[a].frequency_hz.total_cmp(&modes[b].frequency_hz));
    let modes = order.into_iter().map(|i| modes[i].clone()).collect();
    Ok(Identified { modes, synthesised, nrmse, iterations: fit.iterations })
}

#[cfg(test)]
mod tests {
    use super::super::plscf::{
        estimate,
        tests::{noisy_three_modes, three_modes},
    };
    use super::super::stabilisation::{Criteria, classify, select};
    use super::*;

    /// Three modes in 2% noise: LSFD brings the frequencies within their 95% intervals (in
    /// 3 of 3 here), the damping within 5%, and the shapes MAC > 0.999 to the true ones.
    #[test]
    fn refines_poles_and_shapes_with_intervals_that_cover_the_truth() {
        let modes = three_modes();
        let (lines, frf) = noisy_three_modes(0.02, 99);
        let d = estimate(&frf, 30).unwrap();
        let c = Criteria::default();
        let picked = select(&d, &classify(&d, &c), &c);
        let mut set = FrfSet { frequencies_hz: lines.clone(), frfs: Vec::new(), n_rows: 6, n_references: 2 };
        for o in 0..6 {
            for j in 0..2 {
                set.frfs.push((o, j, frf.h.iter().map(|line| line[o][j]).collect()));
            }
        }
        let id = identify(&set, &picked).unwrap();
        assert_eq!(id.modes.len(), 3);
        for ((f, z, phi), m) in modes.iter().zip(&id.modes) {
            let ci = m.ci95["frequency_hz"];
            assert!(ci[0] <= *f && *f <= ci[1], "{f} not in {ci:?} (estimate {})", m.frequency_hz);
            assert!((m.damping_ratio - z).abs() < 0.05 * z, "ζ {} vs {z}", m.damping_ratio);
            let dot: f64 = phi.iter().zip(&m.shape).map(|(a, b)| a * b).sum();
            let mac = dot * dot / phi.iter().map(|a| a * a).sum::<f64>();
            assert!(mac > 0.999, "MAC {mac}");
            assert!(m.shape_std.iter().all(|s| *s > 0.0 && *s < 0.05));
        }
        assert!(id.nrmse < 0.05, "{}", id.nrmse);
    }
}
