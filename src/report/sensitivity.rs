//! Sensitivity of an output to the random inputs.
//!
//! **Sobol indices** from a Saltelli design (see [`crate::study::design`]): with $f_A$,
//! $f_B$, $f_{AB_i}$ the output at the $A$, $B$ and $A_B^{(i)}$ points of $N$ base points
//! and $V$ the variance of all $f_A, f_B$,
//!
//! $$ S_i = \frac{1}{N V}\sum_k f_B(f_{AB_i} - f_A), \qquad
//!    S_{T,i} = \frac{1}{2 N V}\sum_k (f_A - f_{AB_i})^2 $$
//!
//! (Saltelli et al. 2010, first order; Jansen 1999, total). 95% intervals come from a
//! bootstrap over the base points (1000 resamples, seeded, percentile method).
//!
//! **Spearman rank correlation** ([`crate::numeric::rank::spearman`]) for the other designs.

use crate::numeric::rank::percentile;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// An index with its 95% bootstrap interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Point estimate.
    pub value: f64,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

/// First-order and total indices of one input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SobolIndices {
    /// $S_i$.
    pub first_order: Estimate,
    /// $S_{T,i}$.
    pub total: Estimate,
}

/// Outputs of one Saltelli base point: $f_A$, $f_B$ and $f_{AB_i}$ for each input.
#[derive(Debug, Clone, PartialEq)]
pub struct SaltelliPoint {
    /// $f(A_k)$.
    pub a: f64,
    /// $f(B_k)$.
    pub b: f64,
    /// $f(A_B^{(i)})$, one per random input.
    pub mixed: Vec<f64>,
}

const BOOTSTRAP: usize = 1000;

fn point_indices(points: &[&SaltelliPoint], n_inputs: usize) -> Vec<(f64, f64)> {
    let n = points.len() as f64;
    let mean = points.iter().map(|p| p.a + p.b).sum::<f64>() / (2.0 * n);
    let variance = points.iter().map(|p| (p.a - mean).powi(2) + (p.b - mean).powi(2)).sum::<f64>() / (2.0 * n - 1.0);
    (0..n_inputs)
        .map(|i| {
            let first = points.iter().map(|p| p.b * (p.mixed[i] - p.a)).sum::<f64>() / (n * variance);
            let total = points.iter().map(|p| (p.a - p.mixed[i]).powi(2)).sum::<f64>() / (2.0 * n * variance);
            (first, total)
        })
        .collect()
}

/// Sobol indices of each input from Saltelli points (at least 2), with bootstrap intervals.
pub fn sobol_indices(points: &[SaltelliPoint], seed: u64) -> Vec<SobolIndices> {
    let n_inputs = points.first().map_or(0, |p| p.mixed.len());
    if points.len() < 2 {
        return Vec::new();
    }
    let all: Vec<&SaltelliPoint> = points.iter().collect();
    let estimate = point_indices(&all, n_inputs);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut draws: Vec<Vec<(f64, f64)>> = Vec::with_capacity(BOOTSTRAP);
    for _ in 0..BOOTSTRAP {
        let resample: Vec<&SaltelliPoint> =
            (0..points.len()).map(|_| &points[(rng.next_u64() % points.len() as u64) as usize]).collect();
        draws.push(point_indices(&resample, n_inputs));
    }
    let interval = |values: &mut Vec<f64>| {
        values.retain(|v| v.is_finite());
        values.sort_by(f64::total_cmp);
        if values.is_empty() {
            return (f64::NAN, f64::NAN);
        }
        (percentile(values, 0.025), percentile(values, 0.975))
    };
    (0..n_inputs)
        .map(|i| {
            let (mut firsts, mut totals): (Vec<f64>, Vec<f64>) = draws.iter().map(|d| d[i]).unzip();
            let (f_lo, f_hi) = interval(&mut firsts);
            let (t_lo, t_hi) = interval(&mut totals);
            SobolIndices {
                first_order: Estimate { value: estimate[i].0, lo: f_lo, hi: f_hi },
                total: Estimate { value: estimate[i].1, lo: t_lo, hi: t_hi },
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// $f = x_1 + 2x_2$, $x_i \sim U(0,1)$ independent: $V = 5/12$, $S_1 = S_{T1} = 1/5$,
    /// $S_2 = S_{T2} = 4/5$.
    #[test]
    fn additive_model_has_analytic_indices() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut u = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        let f = |x: [f64; 2]| x[0] + 2.0 * x[1];
        let points: Vec<SaltelliPoint> = (0..20_000)
            .map(|_| {
                let (a, b) = ([u(), u()], [u(), u()]);
                SaltelliPoint { a: f(a), b: f(b), mixed: vec![f([b[0], a[1]]), f([a[0], b[1]])] }
            })
            .collect();
        let idx = sobol_indices(&points, 1);
        for (i, expected) in [(0, 0.2), (1, 0.8)] {
            let s = idx[i];
            assert!((s.first_order.value - expected).abs() < 0.03, "S{i} {:?}", s.first_order);
            assert!((s.total.value - expected).abs() < 0.03, "ST{i} {:?}", s.total);
            assert!(s.first_order.lo <= s.first_order.value && s.first_order.value <= s.first_order.hi);
            assert!(s.total.lo <= expected && expected <= s.total.hi, "ST{i} interval {:?}", s.total);
        }
    }
}
