//! Solvers for the periodic response with Coulomb friction in the inerter.
//!
//! - [`stick_slip`]: exact piecewise propagation (no regularisation, no time step).
//! - [`exact`]: the periodic orbit by shooting on that propagation, and its harmonics.
//! - [`equivalent`]: equivalent viscous damping $c_\text{eq} = 4f_f/(\pi v_\text{rel})$,
//!   the paper's describing-function method, fast and approximate.
//! - [`crate::numeric::quadrature`]: the Gauss–Legendre rule used for harmonic integrals.
//! - [`crate::numeric::golden`]: golden-section search (peaks here, frequency refinement in
//!   `ident`).

pub mod equivalent;
pub mod exact;
#[cfg(test)]
mod reference;
pub mod stick_slip;
