//! Input distributions, sampled by inverse transform of a point $u \in (0,1)$ so that
//! every design (Monte Carlo, Latin hypercube, Sobol) shares one mapping.
//!
//! | name | parameters | $x(u)$ |
//! |---|---|---|
//! | uniform | low $a$, high $b$ | $a + (b-a)u$ |
//! | normal | mean $m$, std $s$ | $m + s\,\Phi^{-1}(u)$ |
//! | truncated normal | $m, s$ on $\[a,b\]$ | $m + s\,\Phi^{-1}(\Phi(\alpha) + u(\Phi(\beta)-\Phi(\alpha)))$ |
//! | lognormal | $\mu, \sigma$ of $\ln x$ | $\exp(\mu + \sigma\Phi^{-1}(u))$ |
//! | triangular | low, mode, high | inverse of the piecewise-quadratic CDF |
//!
//! $\Phi$ and $\Phi^{-1}$ come from statrs.

use statrs::distribution::{ContinuousCDF, Normal};

/// A univariate input distribution.
#[derive(Debug, Clone, PartialEq)]
pub enum Distribution {
    /// Uniform on `[low, high]`.
    Uniform {
        /// Lower bound.
        low: f64,
        /// Upper bound.
        high: f64,
    },
    /// Normal.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation.
        std: f64,
    },
    /// Normal restricted to `[low, high]`.
    TruncatedNormal {
        /// Mean of the parent normal.
        mean: f64,
        /// Standard deviation of the parent normal.
        std: f64,
        /// Lower bound.
        low: f64,
        /// Upper bound.
        high: f64,
    },
    /// $\ln x \sim N(\mu, \sigma)$.
    LogNormal {
        /// Mean of $\ln x$.
        mu: f64,
        /// Standard deviation of $\ln x$.
        sigma: f64,
    },
    /// Triangular.
    Triangular {
        /// Lower bound.
        low: f64,
        /// Mode.
        mode: f64,
        /// Upper bound.
        high: f64,
    },
}

impl std::fmt::Display for Distribution {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Uniform { low, high } => write!(f, "uniform({low}, {high})"),
            Self::Normal { mean, std } => write!(f, "normal(mean {mean}, std {std})"),
            Self::TruncatedNormal { mean, std, low, high } => {
                write!(f, "normal(mean {mean}, std {std}) on [{low}, {high}]")
            }
            Self::LogNormal { mu, sigma } => write!(f, "lognormal(mu {mu}, sigma {sigma})"),
            Self::Triangular { low, mode, high } => write!(f, "triangular({low}, {mode}, {high})"),
        }
    }
}

fn finite(values: &[(&str, f64)]) -> Result<(), String> {
    match values.iter().find(|(_, v)| !v.is_finite()) {
        Some((k, v)) => Err(format!("`{k}` must be finite, got {v}")),
        None => Ok(()),
    }
}

impl Distribution {
    /// Uniform on `[low, high]`, `low < high`.
    pub fn uniform(low: f64, high: f64) -> Result<Self, String> {
        finite(&[("low", low), ("high", high)])?;
        if low >= high {
            return Err(format!("uniform needs low < high, got {low} >= {high}"));
        }
        Ok(Self::Uniform { low, high })
    }

    /// Normal with `std > 0`.
    pub fn normal(mean: f64, std: f64) -> Result<Self, String> {
        finite(&[("mean", mean), ("std", std)])?;
        if std <= 0.0 {
            return Err(format!("std must be > 0, got {std}"));
        }
        Ok(Self::Normal { mean, std })
    }

    /// Truncated normal with `std > 0`, `low < high`.
    pub fn truncated_normal(mean: f64, std: f64, low: f64, high: f64) -> Result<Self, String> {
        Self::normal(mean, std)?;
        Self::uniform(low, high)?;
        let (a, b) = (Self::phi((low - mean) / std), Self::phi((high - mean) / std));
        if b - a < 1e-12 {
            return Err(format!("truncation [{low}, {high}] holds no probability of normal({mean}, {std})"));
        }
        Ok(Self::TruncatedNormal { mean, std, low, high })
    }

    /// Lognormal with `sigma > 0`.
    pub fn lognormal(mu: f64, sigma: f64) -> Result<Self, String> {
        finite(&[("mu", mu), ("sigma", sigma)])?;
        if sigma <= 0.0 {
            return Err(format!("sigma must be > 0, got {sigma}"));
        }
        Ok(Self::LogNormal { mu, sigma })
    }

    /// Triangular with `low <= mode <= high`, `low < high`.
    pub fn triangular(low: f64, mode: f64, high: f64) -> Result<Self, String> {
        finite(&[("low", low), ("mode", mode), ("high", high)])?;
        if !(low <= mode && mode <= high && low < high) {
            return Err(format!("triangular needs low <= mode <= high and low < high, got {low}, {mode}, {high}"));
        }
        Ok(Self::Triangular { low, mode, high })
    }

    fn standard() -> Normal {
        Normal::standard()
    }

    fn phi(x: f64) -> f64 {
        Self::standard().cdf(x)
    }

    fn phi_inv(u: f64) -> f64 {
        Self::standard().inverse_cdf(u)
    }

    /// The value at probability `u`, $0 < u < 1$.
    pub fn quantile(&self, u: f64) -> f64 {
        match *self {
            Self::Uniform { low, high } => low + (high - low) * u,
            Self::Normal { mean, std } => mean + std * Self::phi_inv(u),
            Self::TruncatedNormal { mean, std, low, high } => {
                let (a, b) = (Self::phi((low - mean) / std), Self::phi((high - mean) / std));
                (mean + std * Self::phi_inv(a + u * (b - a))).clamp(low, high)
            }
            Self::LogNormal { mu, sigma } => (mu + sigma * Self::phi_inv(u)).exp(),
            Self::Triangular { low, mode, high } => {
                let split = (mode - low) / (high - low);
                if u < split {
                    low + (u * (high - low) * (mode - low)).sqrt()
                } else {
                    high - ((1.0 - u) * (high - low) * (high - mode)).sqrt()
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_match_known_values() {
        let n = Distribution::normal(10.0, 2.0).unwrap();
        assert!((n.quantile(0.5) - 10.0).abs() < 1e-12);
        assert!((n.quantile(0.975) - (10.0 + 2.0 * 1.959963984540054)).abs() < 1e-9);
        let u = Distribution::uniform(400.0, 600.0).unwrap();
        assert_eq!(u.quantile(0.25), 450.0);
        let ln = Distribution::lognormal(0.0, 1.0).unwrap();
        assert!((ln.quantile(0.5) - 1.0).abs() < 1e-12);
        let t = Distribution::triangular(0.0, 1.0, 4.0).unwrap();
        // CDF at the mode is (mode-low)/(high-low) = 0.25.
        assert!((t.quantile(0.25) - 1.0).abs() < 1e-12);
        assert!((t.quantile(1.0) - 4.0).abs() < 1e-12);
        let tn = Distribution::truncated_normal(0.0, 1.0, -1.0, 1.0).unwrap();
        assert!(tn.quantile(0.5).abs() < 1e-12);
        assert!(tn.quantile(1e-9) >= -1.0 && tn.quantile(1.0 - 1e-9) <= 1.0);
    }

    #[test]
    fn bad_parameters_are_rejected() {
        assert!(Distribution::uniform(1.0, 1.0).is_err());
        assert!(Distribution::normal(0.0, 0.0).is_err());
        assert!(Distribution::lognormal(0.0, f64::NAN).is_err());
        assert!(Distribution::triangular(0.0, 5.0, 4.0).is_err());
        assert!(Distribution::truncated_normal(0.0, 1.0, 50.0, 60.0).is_err());
    }
}
