//! The numeric toolbox every domain shares: 3-vectors and rotations, golden-section search,
//! quadrature, ranks and percentiles, linear least squares and Levenberg–Marquardt. Nothing
//! here knows about inerters, decks or recordings.

pub mod golden;
pub mod least_squares;
pub mod levenberg_marquardt;
pub mod quadrature;
pub mod rank;
pub mod vec3;
