//! Bounded non-linear least squares by Levenberg–Marquardt, for the device models of
//! `nrev diagnose` (a handful of parameters, up to a few 10⁵ residuals).
//!
//! $$ \min_{p}\ \|r(p)\|^2,\qquad (J^TJ + \lambda\,\mathrm{diag}\,J^TJ)\,\delta = -J^Tr, $$
//!
//! in scaled parameters $z = p/s$ (each $s_j$ a typical magnitude, so one finite-difference
//! step and one damping fit all). The Jacobian is by forward differences with step
//! $10^{-5}\max(|z_j|, 1)$ (the residuals of friction models are only piecewise smooth, so
//! smaller steps measure round-off), its columns evaluated in parallel. Steps are clipped
//! to the bounds; $\lambda$ falls ×3 on success and rises ×4 on failure. It stops when a
//! step lowers $\|r\|^2$ by less than $10^{-10}$ relative, or after `max_iterations`
//! ([`minimize_with`]: other limits, and giving up when a fit has not reached a given
//! value after some iterations).
//!
//! The covariance factor returned is $(J^TJ)^{-1}$ in the original units, at the optimum:
//! the caller scales it by its noise variance.

use super::least_squares::solve_normal;
use rayon::prelude::*;

/// Residual function: writes $r(p)$ into the buffer (same length every call).
pub type Residuals<'a> = dyn Fn(&[f64], &mut Vec<f64>) + Sync + 'a;

/// The result of a fit.
#[derive(Debug, Clone)]
pub struct Fit {
    /// Parameters at the optimum.
    pub params: Vec<f64>,
    /// Residual sum of squares there.
    pub rss: f64,
    /// Residuals there.
    pub residuals: Vec<f64>,
    /// $(J^TJ)^{-1}$ in parameter units (`None` when $J$ is rank-deficient).
    pub inverse_normal: Option<Vec<Vec<f64>>>,
    /// Iterations taken.
    pub iterations: usize,
}

/// Bounds and scales of the parameters.
#[derive(Debug, Clone)]
pub struct Space {
    /// Lower bounds.
    pub lower: Vec<f64>,
    /// Upper bounds.
    pub upper: Vec<f64>,
    /// Typical magnitudes (> 0).
    pub scale: Vec<f64>,
}

fn rss(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

fn jacobian(f: &Residuals, z: &[f64], space: &Space, base: &[f64]) -> Vec<Vec<f64>> {
    (0..z.len())
        .into_par_iter()
        .map(|j| {
            let mut step = 1e-5 * z[j].abs().max(1.0);
            // Step towards the interior when the parameter sits on its upper bound.
            if (z[j] + step) * space.scale[j] > space.upper[j] {
                step = -step;
            }
            let mut p: Vec<f64> = z.iter().zip(&space.scale).map(|(z, s)| z * s).collect();
            p[j] = (z[j] + step) * space.scale[j];
            let mut r = Vec::with_capacity(base.len());
            f(&p, &mut r);
            r.iter().zip(base).map(|(a, b)| (a - b) / step).collect()
        })
        .collect()
}

fn normal_equations(columns: &[Vec<f64>], r: &[f64]) -> (Vec<Vec<f64>>, Vec<f64>) {
    let n = columns.len();
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let a = (0..n).map(|i| (0..n).map(|j| dot(&columns[i], &columns[j])).collect()).collect();
    let g = (0..n).map(|i| dot(&columns[i], r)).collect();
    (a, g)
}

/// When [`minimize_with`] stops.
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub struct Stop {
    /// Most iterations.
    pub max_iterations: usize,
    /// Stop once a step lowers $\|r\|^2$ by less than this fraction of it.
    pub relative_decrease: f64,
    /// Give up after this many iterations if $\|r\|^2$ still exceeds the value (a fit
    /// that must beat another and has not reached it by then is in the wrong basin).
    pub give_up: Option<(usize, f64)>,
}

impl Stop {
    /// `max_iterations`, a relative decrease of 10⁻¹⁰, never giving up.
    pub fn after(max_iterations: usize) -> Self {
        Stop { max_iterations, relative_decrease: 1e-10, give_up: None }
    }

    /// The same, giving up after `iterations` unless $\|r\|^2$ is below `value` by then.
    pub fn with_give_up(self, iterations: usize, value: f64) -> Self {
        Stop { give_up: Some((iterations, value)), ..self }
    }
}

/// Minimise $\|r(p)\|^2$ from `start` within `space`; `None` if the residuals are not
/// finite at the start.
pub fn minimize(f: &Residuals, start: &[f64], space: &Space, max_iterations: usize) -> Option<Fit> {
    minimize_with(f, start, space, &Stop::after(max_iterations))
}

/// [`minimize`] with the stopping rule `stop`.
pub fn minimize_with(f: &Residuals, start: &[f64], space: &Space, stop: &Stop) -> Option<Fit> {
    let max_iterations = stop.max_iterations;
    let n = start.len();
    let clamp = |z: &mut [f64]| {
        for j in 0..n {
            z[j] = z[j].clamp(space.lower[j] / space.scale[j], space.upper[j] / space.scale[j]);
        }
    };
    let unscale = |z: &[f64]| -> Vec<f64> { z.iter().zip(&space.scale).map(|(z, s)| z * s).collect() };
    let mut z: Vec<f64> = start.iter().zip(&space.scale).map(|(p, s)| p / s).collect();
    clamp(&mut z);
    let mut r = Vec::new();
    f(&unscale(&z), &mut r);
    let mut current = rss(&r);
    if !current.is_finite() {
        return None;
    }
    let mut lambda = 1e-3;
    let mut iterations = 0;
    let mut columns = jacobian(f, &z, space, &r);
    while iterations < max_iterations {
        iterations += 1;
        let (a, g) = normal_equations(&columns, &r);
        let mut improved = false;
        for _ in 0..12 {
            let mut damped = a.clone();
            for j in 0..n {
                damped[j][j] += lambda * a[j][j].max(1e-300);
            }
            let Some((delta, _)) = solve_normal(&damped, &g.iter().map(|v| -v).collect::<Vec<_>>()) else {
                lambda *= 4.0;
                continue;
            };
            let mut trial: Vec<f64> = z.iter().zip(&delta).map(|(z, d)| z + d).collect();
            clamp(&mut trial);
            let mut rt = Vec::with_capacity(r.len());
            f(&unscale(&trial), &mut rt);
            let value = rss(&rt);
            if value.is_finite() && value < current {
                let relative = (current - value) / current.max(f64::MIN_POSITIVE);
                (z, r, current) = (trial, rt, value);
                lambda = (lambda / 3.0).max(1e-12);
                improved = relative > stop.relative_decrease;
                break;
            }
            lambda *= 4.0;
        }
        if !improved {
            break;
        }
        if stop.give_up.is_some_and(|(k, value)| iterations >= k && current > value) {
            break;
        }
        columns = jacobian(f, &z, space, &r);
    }
    let (a, _) = normal_equations(&columns, &r);
    let inverse_normal = solve_normal(&a, &vec![0.0; n]).map(|(_, inv)| {
        (0..n).map(|i| (0..n).map(|j| inv[i][j] * space.scale[i] * space.scale[j]).collect()).collect()
    });
    Some(Fit { params: unscale(&z), rss: current, residuals: r, inverse_normal, iterations })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y = A e^{-k t} on 50 points: recovers (A, k) and the covariance matches the linearised
    /// closed form at the optimum.
    #[test]
    fn fits_an_exponential_decay_and_respects_bounds() {
        let t: Vec<f64> = (0..50).map(|i| i as f64 * 0.1).collect();
        let y: Vec<f64> = t.iter().map(|t| 3.0 * (-0.7 * t).exp()).collect();
        let f = |p: &[f64], out: &mut Vec<f64>| {
            out.clear();
            out.extend(t.iter().zip(&y).map(|(t, y)| p[0] * (-p[1] * t).exp() - y));
        };
        let space = Space { lower: vec![0.0, 0.0], upper: vec![10.0, 5.0], scale: vec![1.0, 1.0] };
        let fit = minimize(&f, &[1.0, 0.1], &space, 100).unwrap();
        assert!((fit.params[0] - 3.0).abs() < 1e-6 && (fit.params[1] - 0.7).abs() < 1e-6, "{:?}", fit.params);
        let inv = fit.inverse_normal.unwrap();
        let (s00, s01, s11) = t.iter().fold((0.0, 0.0, 0.0), |(a, b, c), t| {
            let (d0, d1) = ((-0.7 * t).exp(), -3.0 * t * (-0.7 * t).exp());
            (a + d0 * d0, b + d0 * d1, c + d1 * d1)
        });
        let det = s00 * s11 - s01 * s01;
        assert!((inv[0][0] - s11 / det).abs() < 1e-3 * s11 / det, "{} vs {}", inv[0][0], s11 / det);
        // An upper bound below the optimum pins the parameter there.
        let tight = Space { upper: vec![2.0, 5.0], ..space };
        let fit = minimize(&f, &[1.0, 0.1], &tight, 100).unwrap();
        assert!((fit.params[0] - 2.0).abs() < 1e-12);
    }
}
