//! Knobs of the FE model that are not (or not only) deck data.

use crate::fem::element::MassFormulation;
use crate::fem::error::{Error, Result};

/// Which mass matrices to build.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MassChoice {
    /// As the deck says: consistent with `PARAM,COUPMASS,>0`, else lumped (NASTRAN's default,
    /// so that nrev's frequencies match the NASTRAN runs users compare with).
    #[default]
    FromDeck,
    /// Always lumped.
    Lumped,
    /// Always consistent.
    Consistent,
}

/// Parameters of [`crate::fem::resolve()`] and [`crate::fem::assemble`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Params {
    /// Mass formulation (default: from the deck, lumped unless COUPMASS > 0).
    pub mass: MassChoice,
    /// Drilling penalty factor; `None` = `PARAM,K6ROT` of the deck, else 100 (MSC's default).
    pub k6rot: Option<f64>,
    /// AUTOSPC on/off; `None` = `PARAM,AUTOSPC` of the deck (default YES).
    pub autospc: Option<bool>,
    /// Singularity ratio threshold of AUTOSPC (NASTRAN's EPZERO), default 1e-8.
    pub autospc_ratio: f64,
}

impl Default for Params {
    fn default() -> Self {
        Self { mass: MassChoice::FromDeck, k6rot: None, autospc: None, autospc_ratio: 1e-8 }
    }
}

impl Params {
    /// Sets the mass formulation.
    pub fn with_mass(mut self, mass: MassChoice) -> Self {
        self.mass = mass;
        self
    }

    /// Sets K6ROT (≥ 0).
    pub fn with_k6rot(mut self, k6rot: f64) -> Result<Self> {
        if !(k6rot >= 0.0 && k6rot.is_finite()) {
            return Err(Error::Param { name: "k6rot", problem: format!("must be finite and >= 0, got {k6rot}") });
        }
        self.k6rot = Some(k6rot);
        Ok(self)
    }

    /// Forces AUTOSPC on or off.
    pub fn with_autospc(mut self, on: bool) -> Self {
        self.autospc = Some(on);
        self
    }

    /// Sets the AUTOSPC ratio (0 < ratio < 1).
    pub fn with_autospc_ratio(mut self, ratio: f64) -> Result<Self> {
        if !(ratio > 0.0 && ratio < 1.0) {
            return Err(Error::Param { name: "autospc_ratio", problem: format!("must be in (0, 1), got {ratio}") });
        }
        self.autospc_ratio = ratio;
        Ok(self)
    }

    /// The mass formulation for a deck with `PARAM,COUPMASS` = `coupmass`.
    pub(crate) fn mass_formulation(&self, coupmass: Option<i64>) -> MassFormulation {
        match self.mass {
            MassChoice::Lumped => MassFormulation::Lumped,
            MassChoice::Consistent => MassFormulation::Consistent,
            MassChoice::FromDeck => {
                if coupmass.is_some_and(|c| c > 0) {
                    MassFormulation::Consistent
                } else {
                    MassFormulation::Lumped
                }
            }
        }
    }
}
