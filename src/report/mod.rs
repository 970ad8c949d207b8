//! Reports on studies: polars frames, statistics with confidence intervals, sensitivity,
//! plots, and the documents (`report.md`, `report.html`) that gather them.

pub mod frame;
pub mod intervals;
pub mod sensitivity;
pub mod statistics;
