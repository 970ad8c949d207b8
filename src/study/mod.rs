//! Studies: job files, their deterministic expansion into samples, the per-sample model
//! and the parallel runner.

pub mod design;
pub mod distribution;
pub mod model;
pub mod runner;
pub mod spec;
