//! Correlation of a NASTRAN airframe model with a ground vibration test (`nrev correlate`):
//! identify the test modes from measured FRFs, pair them with the FE modes, locate where
//! model and test disagree, name the physics the model left out from a library of
//! candidate changes, update the model and show the fit improve on held-out data.
//!
//! Pipeline:
//! 1. [`contract`]: `test.toml` (sensor map, excitations, datasets and their roles, units);
//!    [`measured`]: the data as accelerance FRFs, from UFF dataset 58 ([`uff58`]) or CSV time
//!    histories (H1 by [`welch`]).
//! 2. Test modes: poles by pLSCF ([`plscf`]) at every order of a stabilisation diagram
//!    ([`stabilisation`]), shapes and refined poles with intervals by LSFD ([`lsfd`]).
//! 3. FE modes at the measured DOFs ([`fe_modes`], the `fem` modes cache); MAC, pairing,
//!    COMAC and SEREP cross-orthogonality ([`correlation`]).
//! 4. Where the mismatch lives: region stiffness and mass projected on the modes
//!    ([`regions`], [`energy`]), energy fractions and one-region sensitivity fits ([`location`]).
//! 5. Name the physics left out from a library of candidate changes ([`changes`]), fit them by
//!    sensitivity-based updating on the modal basis ([`updating`]) with parsimony and held-out
//!    validation ([`model_update`]), write the updated model as a NASTRAN include, re-solve it
//!    and score both models alike ([`model_fit`]).

pub mod changes;
pub mod contract;
pub mod correlation;
pub mod energy;
pub mod error;
pub mod fe_modes;
pub mod identify;
pub mod location;
pub mod lsfd;
pub mod measured;
pub mod model_fit;
pub mod model_update;
pub mod plscf;
pub mod regions;
pub mod report;
pub mod residual;
pub mod run;
pub mod stabilisation;
pub mod synthesis;
pub mod uff58;
pub mod updating;
pub mod welch;

pub use error::{Error, Result};
pub use run::{Correlation, Details, Options, correlate};
