//! Studies: job files, their deterministic expansion into samples, the models evaluated
//! per sample (one file each, one registry) and the parallel runner.
//!
//! Dependencies inside: `job` → `models`, `design` → `job`, `runner` → `models`; the
//! models know nothing of job files beyond their own section.

pub mod design;
pub mod distribution;
pub mod job;
pub mod models;
pub mod runner;
