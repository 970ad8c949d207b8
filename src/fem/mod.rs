//! Finite-element model of a NASTRAN deck for modal analysis (nrev `src/fem/`).
//!
//! Pipeline, raw → resolved → assembled → solved:
//! 1. [`resolve()`]: `crate::nastran::Deck` (cards as written) → [`Model`]: grids indexed, positions
//!    and displacement (CD) frames in basic, every reference checked ([`Error`] names the
//!    card, its id and line).
//! 2. [`assemble`]: element matrices ([`element`], basic frame) → CD frames → constraint
//!    elimination ([`constraints`]: SPC/SPC1/GRID PS, RBE2 exact, RBE3 interpolation) →
//!    faer `SparseColMat<usize, f64>` K and M on the analysis DOFs, then AUTOSPC
//!    ([`assembly`]).
//! 3. [`modes()`]: the eigen crate's shift-invert Lanczos on (K, M), shapes expanded to all
//!    grid DOFs, modal effective masses ([`modes::EffectiveMass`], NASTRAN MEFFMASS).
//!
//! Units: SI inside (m, kg, s, N, Pa); the deck is taken as consistent SI and
//! `PARAM,WTMASS` scales all mass.
//!
//! Mass matrices: lumped by default, as NASTRAN (`PARAM,COUPMASS,-1`): users compare with
//! NASTRAN and MYSTRAN runs of the same deck, which are lumped unless COUPMASS is set, and
//! lumped mass converges from below for the low-order elements here while consistent mass
//! converges from above (the two bracket the exact frequencies; see the validation tests).
//! `PARAM,COUPMASS,1` in the deck or [`Params::with_mass`] selects consistent mass.
//!
//! Elements: CROD/CONROD, CBAR/CBEAM (Timoshenko when K1/K2 are given, offsets, pins,
//! I12), CQUAD4 (DKMQ + QM6 membrane), CQUADR (DKMQ + QM6 with Allman rotations), CTRIA3 (DKT + CST),
//! CTRIAR (DKT + Allman membrane), CHEXA8 (incompatible modes),
//! CPENTA6, CTETRA4, CONM2, CELAS1/CELAS2 (PELAS).
#![allow(non_snake_case)]

pub mod assembly;
pub mod cards;
pub mod constraints;
pub mod dense;
pub mod eigen;
pub mod element;
pub mod error;
pub mod material;
pub mod matrix_market;
pub mod modal_file;
pub mod model;
pub mod modes;
pub mod params;
pub mod resolve;

pub use assembly::{AssemblyTimings, System, assemble};
pub use cards::{CardCoverage, Coverage, Support, coverage};
pub use error::{Error, Result};
pub use model::Model;
pub use modes::{EffectiveMass, ModalResult, ModeRequest, mode_request, modes, modes_of};
pub use params::{MassChoice, Params};
pub use resolve::resolve;

#[cfg(test)]
mod analytic_checks;
