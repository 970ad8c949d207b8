//! Sensitivity-based updating on the nominal modes (modal truncation): the candidate changes'
//! parameters $u$ fitted to the paired test frequencies and shapes, bounded and regularised.
//!
//! In the basis of the $n$ nominal mass-normalised FE modes the updated model is
//! $$ \tilde K(u) = \Lambda + \sum_i g_{K,i}(u_i)B_{K,i},\qquad \tilde M(u) = I + \sum_i g_{M,i}(u_i)B_{M,i} $$
//! ([`super::changes`]), whose eigenpairs $\tilde K z_j = \tilde\lambda_j\tilde M z_j$ give the updated
//! modes $\Phi z_j$. Their derivatives are those of the modal solution (Fox & Kapoor 1968; exact
//! in the reduced space):
//! $$ \partial\tilde\lambda_j = z_j^T(\partial\tilde K - \tilde\lambda_j\partial\tilde M)z_j,\quad
//!    \partial z_j = \sum_{s\ne j} z_s\frac{z_s^T(\partial\tilde K-\tilde\lambda_j\partial\tilde M)z_j}{\tilde\lambda_j-\tilde\lambda_s}
//!    {}- \tfrac12(z_j^T\partial\tilde Mz_j)\,z_j. $$
//! The residuals are, per pair, $(\tilde f_j - f_t)/\sigma_f$ with $\sigma_f$ the test frequency's
//! standard deviation with a floor ([`super::changes::updating_sd_hz`]), and $(1-\mathrm{MAC})/\sigma_{MAC}$;
//! a prior row $u_i/\sigma_{u,i}$ per parameter keeps them near "no change" (regularisation).
//! Levenberg–Marquardt with the bounds enforced by projection; 95 % intervals from the
//! Gauss–Newton covariance, inflated by the reduced χ² when above 1.

use super::changes::{Basis, Candidate, Law};
use super::correlation::{Pair, mac};
use super::synthesis::ModalModel;
use crate::fem::eigen::dense_symmetric_definite_eigen;
use faer::Mat;
use faer::prelude::Solve;

/// Floor of the relative test frequency standard deviation: the identification bias seen
/// on an unchanged deck (0.2 %, the `r17` test).
pub const FREQUENCY_FLOOR: f64 = 2e-3;
/// Standard deviation of a MAC residual.
pub const MAC_SD: f64 = 0.05;

/// A candidate's modal perturbation matrices.
#[derive(Debug, Clone)]
pub struct Perturbation {
    /// $B_K$.
    pub stiffness: Option<Mat<f64>>,
    /// $B_M$.
    pub mass: Option<Mat<f64>>,
    /// Law of the parameter.
    pub law: Law,
    /// Bounds of $u$.
    pub bounds: [f64; 2],
    /// Prior standard deviation of $u$.
    pub prior_sd: f64,
}

/// The modal matrices of a candidate, given the projections of its region (if any), the
/// nominal shapes on all grid DOFs and WTMASS.
pub fn perturbation(
    candidate: &Candidate,
    region_projection: Option<(&Mat<f64>, &Mat<f64>)>,
    shapes: faer::MatRef<'_, f64>,
    wtmass: f64,
) -> Perturbation {
    perturbation_in(candidate, region_projection, shapes.ncols(), &|i, r| shapes[(i, r)], wtmass)
}

/// [`perturbation`] in a basis of `n` vectors whose value at global DOF `i` of vector `r` is
/// `shape(i, r)`; a region's projections are those of the first vectors, zero beyond them.
pub fn perturbation_in(
    candidate: &Candidate,
    region_projection: Option<(&Mat<f64>, &Mat<f64>)>,
    n: usize,
    shape: &dyn Fn(usize, usize) -> f64,
    wtmass: f64,
) -> Perturbation {
    let outer = |values: &dyn Fn(usize) -> Vec<f64>| {
        let rows: Vec<Vec<f64>> = (0..n).map(values).collect();
        let k = rows.first().map_or(0, Vec::len);
        Mat::<f64>::from_fn(n, n, |i, j| (0..k).map(|c| rows[i][c] * rows[j][c]).sum())
    };
    let pad =
        |b: &Mat<f64>| Mat::<f64>::from_fn(n, n, |i, j| if i < b.nrows() && j < b.ncols() { b[(i, j)] } else { 0.0 });
    let (stiffness, mass) = match &candidate.basis {
        Basis::RegionStiffness(_) => (region_projection.map(|p| pad(p.0)), None),
        Basis::RegionMass(_) => (None, region_projection.map(|p| pad(p.1))),
        // u counts the candidate's reference mass or stiffness (its `params` report
        // u × reference): the perturbation is that of one reference.
        Basis::PointMass { grid } => {
            let g = *grid;
            let unit = faer::Scale(wtmass * candidate.reference);
            (None, Some(unit * outer(&|r| (0..3).map(|c| shape(6 * g + c, r)).collect())))
        }
        Basis::PointSprings(dofs) => {
            let unit = faer::Scale(candidate.reference);
            (Some(unit * outer(&|r| dofs.iter().map(|d| d.value(|i| shape(i, r))).collect())), None)
        }
    };
    Perturbation { stiffness, mass, law: candidate.law, bounds: candidate.bounds, prior_sd: candidate.prior_sd }
}

/// A perturbation of a smaller basis padded with zeros to `n` vectors.
pub fn padded(p: &Perturbation, n: usize) -> Perturbation {
    let pad =
        |b: &Mat<f64>| Mat::<f64>::from_fn(n, n, |i, j| if i < b.nrows() && j < b.ncols() { b[(i, j)] } else { 0.0 });
    Perturbation { stiffness: p.stiffness.as_ref().map(pad), mass: p.mass.as_ref().map(pad), ..p.clone() }
}

/// The data the parameters are fitted to.
pub struct Problem<'a> {
    /// Nominal eigenvalues (rad²/s²) of the basis modes.
    pub eigenvalues: &'a [f64],
    /// Basis shapes at the identification rows (`[mode][dof]`).
    pub at_rows: &'a [Vec<f64>],
    /// Pairs fitted.
    pub pairs: &'a [Pair],
    /// Test frequencies (Hz).
    pub test_hz: &'a [f64],
    /// Their standard deviations (floored).
    pub test_sd_hz: &'a [f64],
    /// Test shapes at the rows.
    pub test_shapes: &'a [Vec<f64>],
}

/// The updated modes in the basis.
#[derive(Debug, Clone)]
pub struct Reduced {
    /// $\tilde\lambda_j$ ascending.
    pub eigenvalues: Vec<f64>,
    /// $z_j$ (columns, $\tilde M$-normalised).
    pub vectors: Mat<f64>,
    /// For each pair, the updated mode that continues its FE mode.
    pub tracked: Vec<usize>,
}

/// One evaluation: residuals, Jacobian (rows × parameters), the updated modes.
struct Evaluation {
    residuals: Vec<f64>,
    jacobian: Vec<Vec<f64>>,
    reduced: Reduced,
    n_data: usize,
}

/// The reduced matrices at `u` and their derivatives' factors.
fn matrices(n: usize, eigenvalues: &[f64], parts: &[&Perturbation], u: &[f64]) -> (Mat<f64>, Mat<f64>, Vec<f64>) {
    let mut k = Mat::<f64>::from_fn(n, n, |i, j| if i == j { eigenvalues[i] } else { 0.0 });
    let mut m = Mat::<f64>::from_fn(n, n, |i, j| if i == j { 1.0 } else { 0.0 });
    let mut slopes = Vec::with_capacity(parts.len());
    for (p, &ui) in parts.iter().zip(u) {
        let (g, dg) = p.law.factor(ui);
        if let Some(b) = &p.stiffness {
            k += faer::Scale(g) * b;
        }
        if let Some(b) = &p.mass {
            m += faer::Scale(g) * b;
        }
        slopes.push(dg);
    }
    (k, m, slopes)
}

/// Solves the reduced model at `u` and tracks the pairs' modes.
///
/// # Errors
/// A message when the updated mass is not positive definite.
pub fn reduced(eigenvalues: &[f64], parts: &[&Perturbation], u: &[f64], pairs: &[Pair]) -> Result<Reduced, String> {
    let n = eigenvalues.len();
    let (k, m, _) = matrices(n, eigenvalues, parts, u);
    let (vals, z) =
        dense_symmetric_definite_eigen(k.as_ref(), m.as_ref(), faer::Par::Seq).map_err(|e| e.to_string())?;
    let mz = &m * &z;
    let mut used = vec![false; n];
    let mut tracked = Vec::with_capacity(pairs.len());
    for p in pairs {
        let j = (0..n)
            .filter(|&j| !used[j])
            .max_by(|&a, &b| mz[(p.fe, a)].abs().total_cmp(&mz[(p.fe, b)].abs()))
            .unwrap_or(0);
        used[j] = true;
        tracked.push(j);
    }
    Ok(Reduced { eigenvalues: vals, vectors: z, tracked })
}

fn evaluate(problem: &Problem, parts: &[&Perturbation], u: &[f64]) -> Result<Evaluation, String> {
    let n = problem.eigenvalues.len();
    let red = reduced(problem.eigenvalues, parts, u, problem.pairs)?;
    let (_, _, slopes) = matrices(n, problem.eigenvalues, parts, u);
    let z = &red.vectors;
    // Projections of each perturbation on the updated modes: zᵀ B z.
    let project = |b: &Option<Mat<f64>>| b.as_ref().map(|b| z.transpose() * b * z);
    let projected: Vec<(Option<Mat<f64>>, Option<Mat<f64>>)> =
        parts.iter().map(|p| (project(&p.stiffness), project(&p.mass))).collect();
    let n_dof = problem.at_rows.first().map_or(0, Vec::len);
    let shape_at_rows = |coeffs: &dyn Fn(usize) -> f64| -> Vec<f64> {
        let mut v = vec![0.0; n_dof];
        for r in 0..n {
            let c = coeffs(r);
            if c != 0.0 {
                v.iter_mut().zip(&problem.at_rows[r]).for_each(|(a, b)| *a += c * b);
            }
        }
        v
    };
    let np = parts.len();
    let mut residuals = Vec::new();
    let mut jacobian = Vec::new();
    for (k, p) in problem.pairs.iter().enumerate() {
        let j = red.tracked[k];
        let lj = red.eigenvalues[j];
        let sqrt_l = lj.max(0.0).sqrt().max(1e-6);
        let f = sqrt_l / std::f64::consts::TAU;
        let sd = problem.test_sd_hz[p.test];
        residuals.push((f - problem.test_hz[p.test]) / sd);
        // dλ_j/du_i and the reduced-space derivative of z_j.
        let mut dl = Vec::with_capacity(np);
        let mut dz: Vec<Vec<f64>> = Vec::with_capacity(np);
        for (i, (ck, cm)) in projected.iter().enumerate() {
            let a = |s: usize| {
                slopes[i] * (ck.as_ref().map_or(0.0, |c| c[(s, j)]) - lj * cm.as_ref().map_or(0.0, |c| c[(s, j)]))
            };
            dl.push(a(j));
            let mut coeff = vec![0.0; n];
            for s in 0..n {
                let gap = lj - red.eigenvalues[s];
                if s != j && gap.abs() > 1e-9 * lj.abs().max(1.0) {
                    coeff[s] = a(s) / gap;
                }
            }
            coeff[j] = -0.5 * slopes[i] * cm.as_ref().map_or(0.0, |c| c[(j, j)]);
            // Back to the basis: dz = Z coeff.
            dz.push((0..n).map(|r| (0..n).map(|s| z[(r, s)] * coeff[s]).sum()).collect());
        }
        jacobian.push(dl.iter().map(|d| d / (2.0 * std::f64::consts::TAU * sqrt_l) / sd).collect());
        // MAC residual and its derivative.
        let phi = shape_at_rows(&|r| z[(r, j)]);
        let t = &problem.test_shapes[p.test];
        let value = mac(t, &phi);
        residuals.push((1.0 - value) / MAC_SD);
        let (mut tf, mut tt, mut ff) = (0.0, 0.0, 0.0);
        for (a, b) in t.iter().zip(&phi) {
            if a.is_finite() {
                tf += a * b;
                tt += a * a;
                ff += b * b;
            }
        }
        let row: Vec<f64> = dz
            .iter()
            .map(|d| {
                let dphi = shape_at_rows(&|r| d[r]);
                let (mut tdf, mut fdf) = (0.0, 0.0);
                for ((a, b), c) in t.iter().zip(&phi).zip(&dphi) {
                    if a.is_finite() {
                        tdf += a * c;
                        fdf += b * c;
                    }
                }
                let dmac = if tt > 0.0 && ff > 0.0 { 2.0 * tf * tdf / (tt * ff) - 2.0 * value * fdf / ff } else { 0.0 };
                -dmac / MAC_SD
            })
            .collect();
        jacobian.push(row);
    }
    let n_data = residuals.len();
    for (i, p) in parts.iter().enumerate() {
        residuals.push(u[i] / p.prior_sd);
        jacobian.push((0..np).map(|k| if k == i { 1.0 / p.prior_sd } else { 0.0 }).collect());
    }
    Ok(Evaluation { residuals, jacobian, reduced: red, n_data })
}

/// A fit of some candidates.
#[derive(Debug, Clone)]
pub struct Fitted {
    /// Parameters $u$.
    pub u: Vec<f64>,
    /// Their 95 % intervals.
    pub ci95: Vec<[f64; 2]>,
    /// χ² of the data residuals (frequencies and MACs).
    pub chi2: f64,
    /// Number of data residuals.
    pub n_data: usize,
    /// The updated modes.
    pub reduced: Reduced,
    /// Levenberg–Marquardt iterations.
    pub iterations: usize,
}

fn cost(e: &Evaluation) -> f64 {
    e.residuals.iter().map(|r| r * r).sum()
}

/// Fits the parameters of `parts` from `start`.
///
/// # Errors
/// A message when the reduced model cannot be solved.
pub fn fit(problem: &Problem, parts: &[&Perturbation], start: &[f64]) -> Result<Fitted, String> {
    let np = parts.len();
    let clamp = |u: &mut [f64]| {
        for (v, p) in u.iter_mut().zip(parts) {
            *v = v.clamp(p.bounds[0], p.bounds[1]);
        }
    };
    let mut u = start.to_vec();
    clamp(&mut u);
    let mut e = evaluate(problem, parts, &u)?;
    if np == 0 {
        let chi2 = cost(&e);
        return Ok(Fitted { u, ci95: Vec::new(), chi2, n_data: e.n_data, reduced: e.reduced, iterations: 0 });
    }
    let mut mu = 1e-3;
    let mut iterations = 0;
    for _ in 0..60 {
        iterations += 1;
        let (h, g) = normal_equations(&e);
        let mut trial = None;
        for _ in 0..12 {
            let a = Mat::<f64>::from_fn(np, np, |i, j| h[i][j] + if i == j { mu * h[i][i].max(1e-12) } else { 0.0 });
            let b = Mat::<f64>::from_fn(np, 1, |i, _| -g[i]);
            let step = a.col_piv_qr().solve(&b);
            let mut v: Vec<f64> = (0..np).map(|i| u[i] + step[(i, 0)]).collect();
            clamp(&mut v);
            let ev = evaluate(problem, parts, &v)?;
            if cost(&ev) < cost(&e) {
                trial = Some((v, ev));
                mu = (mu / 3.0).max(1e-9);
                break;
            }
            mu *= 10.0;
        }
        let Some((v, ev)) = trial else { break };
        let (old, new) = (cost(&e), cost(&ev));
        let moved = v.iter().zip(&u).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        u = v;
        e = ev;
        if old - new <= 1e-10 * old.max(1.0) || moved < 1e-9 {
            break;
        }
    }
    let chi2: f64 = e.residuals[..e.n_data].iter().map(|r| r * r).sum();
    let (h, _) = normal_equations(&e);
    let inflate = (chi2 / (e.n_data.saturating_sub(np)).max(1) as f64).max(1.0);
    let hm = Mat::<f64>::from_fn(np, np, |i, j| h[i][j]);
    let eye = Mat::<f64>::identity(np, np);
    let cov = hm.col_piv_qr().solve(&eye);
    let ci95 = (0..np)
        .map(|i| {
            let sd = (cov[(i, i)].max(0.0) * inflate).sqrt();
            [(u[i] - 1.96 * sd).max(parts[i].bounds[0]), (u[i] + 1.96 * sd).min(parts[i].bounds[1])]
        })
        .collect();
    Ok(Fitted { u, ci95, chi2, n_data: e.n_data, reduced: e.reduced, iterations })
}

fn normal_equations(e: &Evaluation) -> (Vec<Vec<f64>>, Vec<f64>) {
    let np = e.jacobian.first().map_or(0, Vec::len);
    let mut h = vec![vec![0.0; np]; np];
    let mut g = vec![0.0; np];
    for (row, r) in e.jacobian.iter().zip(&e.residuals) {
        for i in 0..np {
            g[i] += row[i] * r;
            for j in 0..np {
                h[i][j] += row[i] * row[j];
            }
        }
    }
    (h, g)
}

/// The updated modes as a modal model for FRF synthesis: eigenvalues, shapes at the sensors
/// and excitations (`[mode][dof]`) from the basis shapes there, and each mode's damping from
/// the basis mode it continues.
pub fn updated_modal_arrays(
    red: &Reduced,
    at_sensors: &[Vec<f64>],
    at_excitations: &[Vec<f64>],
    damping: &[f64],
) -> (Vec<f64>, Vec<Vec<f64>>, Vec<Vec<f64>>, Vec<f64>) {
    let z = &red.vectors;
    let n = red.eigenvalues.len();
    let map = |basis: &[Vec<f64>]| -> Vec<Vec<f64>> {
        let n_dof = basis.first().map_or(0, Vec::len);
        (0..n).map(|j| (0..n_dof).map(|d| (0..n).map(|r| z[(r, j)] * basis[r][d]).sum()).collect()).collect()
    };
    let zeta = (0..n)
        .map(|j| {
            let r = (0..n).max_by(|&a, &b| z[(a, j)].abs().total_cmp(&z[(b, j)].abs())).unwrap_or(0);
            damping[r]
        })
        .collect();
    (red.eigenvalues.clone(), map(at_sensors), map(at_excitations), zeta)
}

/// A modal model view of [`updated_modal_arrays`].
pub fn as_modal_model<'a>(arrays: &'a (Vec<f64>, Vec<Vec<f64>>, Vec<Vec<f64>>, Vec<f64>)) -> ModalModel<'a> {
    ModalModel { eigenvalues: &arrays.0, damping: &arrays.3, at_sensors: &arrays.1, at_excitations: &arrays.2 }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A point mass and grounded springs count their candidate's reference: on one grid of
    /// mass m with translational springs k_c (exact basis), u references of mass give
    /// λ_c = k_c/(m + u·m_ref·WTMASS), and u references of stiffness along X give
    /// λ_x = (k_x + u·k_ref)/m.
    #[test]
    fn point_mass_and_springs_are_scaled_by_the_reference() {
        let (m, k): (f64, [f64; 3]) = (4.0, [100.0, 200.0, 300.0]);
        let shapes = Mat::<f64>::from_fn(6, 3, |i, j| if i == j { 1.0 / m.sqrt() } else { 0.0 });
        let eigenvalues: Vec<f64> = k.iter().map(|v| v / m).collect();
        let candidate = |basis: Basis, reference: f64| Candidate {
            change: super::super::changes::LIBRARY[2],
            place: String::new(),
            ids: vec![1],
            mass_ids: Vec::new(),
            basis,
            law: Law::Linear,
            bounds: [0.0, 10.0],
            prior_sd: 1.0,
            reference,
        };
        let wtmass = 0.5;
        let mass = perturbation(&candidate(Basis::PointMass { grid: 0 }, 2.0), None, shapes.as_ref(), wtmass);
        let r = reduced(&eigenvalues, &[&mass], &[1.5], &[]).unwrap();
        for (got, kc) in r.eigenvalues.iter().zip(k) {
            let exact = kc / (m + 1.5 * 2.0 * wtmass);
            assert!((got - exact).abs() < 1e-12 * exact, "{got} vs {exact}");
        }
        let dof = crate::correlate::fe_modes::MeasuredDof { grid: 0, coefficients: [1.0, 0.0, 0.0] };
        let springs = perturbation(&candidate(Basis::PointSprings(vec![dof]), 40.0), None, shapes.as_ref(), wtmass);
        let r = reduced(&eigenvalues, &[&springs], &[0.5], &[]).unwrap();
        let exact = (k[0] + 0.5 * 40.0) / m;
        assert!(r.eigenvalues.iter().any(|l| (l - exact).abs() < 1e-12 * exact), "{:?} vs {exact}", r.eigenvalues);
    }

    /// Two-DOF chain: a stiffness scale of one spring, fitted to the exact frequencies of the
    /// scaled chain (the basis spans the space: the reduced model is exact), and the
    /// analytic eigenvalue derivative against finite differences.
    #[test]
    fn recovers_a_spring_scale_of_a_two_dof_chain_and_derivatives_match_differences() {
        // K = [[k1+k2, -k2], [-k2, k2]], M = I; spring 2 is scaled.
        let (k1, k2) = (2.0e4, 1.0e4);
        let eig = |s: f64| {
            let k = Mat::<f64>::from_fn(2, 2, |i, j| [[k1 + s * k2, -s * k2], [-s * k2, s * k2]][i][j]);
            dense_symmetric_definite_eigen(k.as_ref(), Mat::<f64>::identity(2, 2).as_ref(), faer::Par::Seq).unwrap()
        };
        let (l0, phi) = eig(1.0);
        let k2m = Mat::<f64>::from_fn(2, 2, |i, j| [[k2, -k2], [-k2, k2]][i][j]);
        let b = phi.transpose() * &k2m * &phi;
        let part =
            Perturbation { stiffness: Some(b), mass: None, law: Law::LogScale, bounds: [-2.0, 2.0], prior_sd: 10.0 };
        let (lt, phit) = eig(0.7);
        let test_hz: Vec<f64> = lt.iter().map(|l| l.sqrt() / std::f64::consts::TAU).collect();
        let test_shapes: Vec<Vec<f64>> = (0..2).map(|j| vec![phit[(0, j)], phit[(1, j)]]).collect();
        let at_rows: Vec<Vec<f64>> = (0..2).map(|j| vec![phi[(0, j)], phi[(1, j)]]).collect();
        let pairs: Vec<Pair> = (0..2).map(|i| Pair { test: i, fe: i, mac: 1.0, frequency_error_pct: 0.0 }).collect();
        let sd: Vec<f64> = test_hz.iter().map(|f| f * 1e-3).collect();
        let problem = Problem {
            eigenvalues: &l0,
            at_rows: &at_rows,
            pairs: &pairs,
            test_hz: &test_hz,
            test_sd_hz: &sd,
            test_shapes: &test_shapes,
        };
        let fitted = fit(&problem, &[&part], &[0.0]).unwrap();
        assert!((fitted.u[0].exp() - 0.7).abs() < 1e-3, "{:?}", fitted.u);
        assert!(fitted.ci95[0][0] <= fitted.u[0] && fitted.u[0] <= fitted.ci95[0][1]);
        // Jacobian of the frequency residuals against central differences at u = -0.2.
        let e = evaluate(&problem, &[&part], &[-0.2]).unwrap();
        let h = 1e-6;
        let (ep, em) =
            (evaluate(&problem, &[&part], &[-0.2 + h]).unwrap(), evaluate(&problem, &[&part], &[-0.2 - h]).unwrap());
        for row in 0..4 {
            let fd = (ep.residuals[row] - em.residuals[row]) / (2.0 * h);
            assert!(
                (e.jacobian[row][0] - fd).abs() < 1e-4 * fd.abs().max(1.0),
                "row {row}: {} vs {fd}",
                e.jacobian[row][0]
            );
        }
    }
}
