//! Reports and exports built on polars data frames.

pub mod frame;
