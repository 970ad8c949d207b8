//! Gauss–Legendre quadrature on $[-1, 1]$, nodes by Newton on $P_n$ (computed once).

use std::sync::OnceLock;

/// Number of nodes of the rule used for harmonic integrals.
pub const ORDER: usize = 16;

/// Nodes and weights of the `ORDER`-point Gauss–Legendre rule on $[-1, 1]$.
pub fn rule() -> &'static [(f64, f64); ORDER] {
    static RULE: OnceLock<[(f64, f64); ORDER]> = OnceLock::new();
    RULE.get_or_init(|| {
        let n = ORDER;
        let mut out = [(0.0, 0.0); ORDER];
        for (i, slot) in out.iter_mut().enumerate() {
            // Tricomi's initial guess, then Newton on the three-term recurrence.
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for j in 2..=n {
                    let p2 = ((2 * j - 1) as f64 * x * p1 - (j - 1) as f64 * p0) / j as f64;
                    (p0, p1) = (p1, p2);
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            *slot = (x, 2.0 / ((1.0 - x * x) * dp * dp));
        }
        out
    })
}

/// $\int_a^b g(t)\,dt$ with the rule on `n_sub` equal sub-intervals.
pub fn integrate<T>(a: f64, b: f64, n_sub: usize, mut g: impl FnMut(f64) -> T) -> T
where
    T: std::ops::Add<Output = T> + std::ops::Mul<f64, Output = T> + Default,
{
    let width = (b - a) / n_sub as f64;
    let mut total = T::default();
    for k in 0..n_sub {
        let mid = a + (k as f64 + 0.5) * width;
        for &(x, w) in rule() {
            total = total + g(mid + 0.5 * width * x) * (0.5 * width * w);
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_sum_to_two_and_polynomials_are_exact() {
        let sum: f64 = rule().iter().map(|&(_, w)| w).sum();
        assert!((sum - 2.0).abs() < 1e-14);
        // Exact for degree 2n-1 = 31.
        let i = integrate(0.0, 1.0, 1, |t: f64| t.powi(31));
        assert!((i - 1.0 / 32.0).abs() < 1e-15);
    }

    #[test]
    fn integrates_a_harmonic() {
        let i = integrate(0.0, 2.0, 4, |t: f64| (3.0 * t).sin());
        assert!((i - (1.0 - 6.0f64.cos()) / 3.0).abs() < 1e-14);
    }
}
