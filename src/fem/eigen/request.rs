//! Which modes to extract: the EIGRL V1/V2/ND triple.
//!
//! Frequencies in Hz map to eigenvalues $\lambda = \omega^2 = (2\pi f)^2$ (rad²/s²).
//! Semantics follow MSC EIGRL:
//! - ND only: the lowest ND modes (rigid-body modes included).
//! - V2 only (with or without V1): every mode with $f_1 \le f < f_2$ ($f_1 = -\infty$ when
//!   V1 is blank, so rigid-body modes with round-off eigenvalues slightly below 0 are kept).
//! - ND and V2: the lowest ND modes within $[f_1, f_2)$.
//! - V1 and ND: the lowest ND modes at or above $f_1$.

use crate::fem::eigen::Error;

/// Requested modes, EIGRL style (V1 = `f_min_hz`, V2 = `f_max_hz`, ND = `n_modes`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ModeRequest {
    /// Lower frequency bound V1 (Hz). `None`: no lower bound (rigid-body modes included).
    pub f_min_hz: Option<f64>,
    /// Upper frequency bound V2 (Hz), exclusive.
    pub f_max_hz: Option<f64>,
    /// Maximum number of modes ND (the lowest ones are kept).
    pub n_modes: Option<usize>,
}

impl ModeRequest {
    /// Every mode below `f_max_hz`.
    pub fn below_hz(f_max_hz: f64) -> Self {
        Self { f_max_hz: Some(f_max_hz), ..Self::default() }
    }

    /// The lowest `n_modes` modes.
    pub fn lowest(n_modes: usize) -> Self {
        Self { n_modes: Some(n_modes), ..Self::default() }
    }

    /// Checked eigenvalue bounds: `(lambda_min, lambda_max, n_max)` in rad²/s², with
    /// `lambda_min = None` for "no lower bound" and `lambda_max = None` for "no upper bound".
    pub(crate) fn resolve(&self) -> Result<ResolvedRequest, Error> {
        let bad = |reason: String| Err(Error::InvalidRequest { reason });
        let to_lambda = |f_hz: f64| (2.0 * std::f64::consts::PI * f_hz).powi(2);
        if let Some(f) = self.f_min_hz
            && (!f.is_finite() || f < 0.0)
        {
            return bad(format!("f_min_hz = {f} must be finite and >= 0"));
        }
        if let Some(f) = self.f_max_hz
            && (!f.is_finite() || f <= 0.0)
        {
            return bad(format!("f_max_hz = {f} must be finite and > 0"));
        }
        if let (Some(lo), Some(hi)) = (self.f_min_hz, self.f_max_hz)
            && lo >= hi
        {
            return bad(format!("f_min_hz = {lo} must be below f_max_hz = {hi}"));
        }
        if self.n_modes == Some(0) {
            return bad("n_modes = 0".into());
        }
        if self.f_max_hz.is_none() && self.n_modes.is_none() {
            return bad("give f_max_hz (V2) or n_modes (ND)".into());
        }
        Ok(ResolvedRequest {
            lambda_min: self.f_min_hz.filter(|&f| f > 0.0).map(to_lambda),
            lambda_max: self.f_max_hz.map(to_lambda),
            n_max: self.n_modes,
        })
    }
}

/// [`ModeRequest`] in eigenvalue units, checked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ResolvedRequest {
    /// Lower eigenvalue bound (inclusive); `None` = unbounded below.
    pub lambda_min: Option<f64>,
    /// Upper eigenvalue bound (exclusive); `None` = unbounded.
    pub lambda_max: Option<f64>,
    /// At most this many (lowest) modes.
    pub n_max: Option<usize>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolve_converts_and_checks() {
        let r = ModeRequest { f_min_hz: Some(1.0), f_max_hz: Some(2.0), n_modes: Some(3) }.resolve().unwrap();
        let two_pi = 2.0 * std::f64::consts::PI;
        assert!((r.lambda_min.unwrap() - two_pi * two_pi).abs() < 1e-12);
        assert!((r.lambda_max.unwrap() - 4.0 * two_pi * two_pi).abs() < 1e-12);
        assert_eq!(r.n_max, Some(3));
        // V1 = 0 means "no lower bound" (rigid-body modes included).
        let r = ModeRequest { f_min_hz: Some(0.0), ..ModeRequest::below_hz(5.0) }.resolve().unwrap();
        assert_eq!(r.lambda_min, None);
        for bad in [
            ModeRequest::default(),
            ModeRequest::lowest(0),
            ModeRequest::below_hz(-1.0),
            ModeRequest::below_hz(f64::NAN),
            ModeRequest { f_min_hz: Some(3.0), ..ModeRequest::below_hz(2.0) },
        ] {
            assert!(matches!(bad.resolve(), Err(Error::InvalidRequest { .. })), "{bad:?}");
        }
    }
}
