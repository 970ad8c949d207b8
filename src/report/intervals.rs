//! Confidence intervals for probabilities estimated from samples.
//!
//! An exceedance probability $P\[Y > y_0\]$ estimated as $\hat p = k/n$ from $n$
//! independent samples is reported with
//!
//! - the **Wilson score** interval (the default: good coverage for small $k$),
//!   $\frac{\hat p + z^2/2n \pm z\sqrt{\hat p(1-\hat p)/n + z^2/4n^2}}{1 + z^2/n}$, $z = 1.96$;
//! - the **Clopper–Pearson** interval, exact and conservative:
//!   $[B^{-1}(\alpha/2; k, n-k+1),\ B^{-1}(1-\alpha/2; k+1, n-k)]$.
//!
//! Latin-hypercube and Sobol samples are not independent; for them these binomial
//! intervals are conservative (stratification lowers the variance).

use statrs::distribution::{Beta, ContinuousCDF};

/// $z$ of a two-sided 95% interval.
pub const Z95: f64 = 1.959_963_984_540_054;

/// Wilson score interval of $k$ successes in $n$ trials.
pub fn wilson(successes: u64, trials: u64, z: f64) -> (f64, f64) {
    if trials == 0 {
        return (0.0, 1.0);
    }
    let n = trials as f64;
    let p = successes as f64 / n;
    let z2 = z * z;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / (1.0 + z2 / n);
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// Clopper–Pearson interval of $k$ successes in $n$ trials at `confidence` (e.g. 0.95).
pub fn clopper_pearson(successes: u64, trials: u64, confidence: f64) -> (f64, f64) {
    if trials == 0 {
        return (0.0, 1.0);
    }
    let alpha = 1.0 - confidence;
    let (k, n) = (successes as f64, trials as f64);
    let lo =
        if successes == 0 { 0.0 } else { Beta::new(k, n - k + 1.0).map(|b| b.inverse_cdf(alpha / 2.0)).unwrap_or(0.0) };
    let hi = if successes == trials {
        1.0
    } else {
        Beta::new(k + 1.0, n - k).map(|b| b.inverse_cdf(1.0 - alpha / 2.0)).unwrap_or(1.0)
    };
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference values from R: `prop.test(k, n, correct = FALSE)$conf.int` (Wilson) and
    /// `binom.test(k, n)$conf.int` (Clopper–Pearson).
    #[test]
    fn known_intervals() {
        let (lo, hi) = wilson(10, 100, Z95);
        assert!((lo - 0.05522914).abs() < 1e-7 && (hi - 0.17436566).abs() < 1e-7, "{lo} {hi}");
        let (lo, hi) = clopper_pearson(10, 100, 0.95);
        assert!((lo - 0.04900469).abs() < 1e-6 && (hi - 0.17622260).abs() < 1e-6, "{lo} {hi}");
        let (lo, hi) = clopper_pearson(0, 20, 0.95);
        assert_eq!(lo, 0.0);
        assert!((hi - 0.1684335).abs() < 1e-6, "{hi}");
        let (lo, hi) = wilson(0, 20, Z95);
        assert_eq!(lo, 0.0);
        assert!((hi - 0.1611252).abs() < 1e-6, "{hi}");
    }

    #[test]
    fn intervals_contain_the_estimate_and_shrink_with_n() {
        for (k, n) in [(1, 10), (50, 100), (99, 100), (500, 1000)] {
            let p = k as f64 / n as f64;
            for (lo, hi) in [wilson(k, n, Z95), clopper_pearson(k, n, 0.95)] {
                assert!(lo <= p && p <= hi);
            }
        }
        let narrow = wilson(500, 1000, Z95);
        let wide = wilson(50, 100, Z95);
        assert!(narrow.1 - narrow.0 < wide.1 - wide.0);
    }
}
