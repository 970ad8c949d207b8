//! Identification from bench recordings (paper §2): campaigns of displacement-driven
//! tests with a load cell, their kinematics, and the calibration of inertance and
//! friction against the model of Eq. (5).

pub mod calibrate;
pub mod campaign;
pub mod least_squares;
pub mod location;
pub mod rank;
pub mod signal;
pub mod device;
pub mod diagnose;
pub mod effects;
pub mod levenberg_marquardt;
pub mod motion;
pub mod selection;
