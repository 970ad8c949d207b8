//! Identification from bench recordings (paper §2): campaigns of displacement-driven
//! tests with a load cell, their kinematics, the calibration of inertance and friction
//! against the model of Eq. (5), where its residual lives, and the diagnosis of the
//! physics it leaves out (`nrev diagnose`: a library of candidate effects fitted and
//! chosen on held-out recordings).

pub mod calibrate;
pub mod campaign;
pub mod device;
pub mod diagnose;
pub mod effects;
pub mod error;
pub mod location;
pub mod motion;
pub mod selection;
pub mod signal;
pub mod units;
