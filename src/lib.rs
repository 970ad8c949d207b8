//! # nrev
//!
//! Robustness studies of strut-mounted roller-screw inerters for helicopter N/rev
//! vibration: does the inerter keep cabin vibration down across friction (wear,
//! lubrication), rotor speed deviation and forcing level?
//!
//! - [`physics`]: the inerter device, the quarter-helicopter model (paper Eq. 6–9) and the
//!   friction solvers (exact stick–slip, equivalent damping).
//! - [`ident`]: bench campaigns, kinematics from noisy displacement, calibration, and the
//!   diagnosis of missing physics.
//! - [`nastran`]: the NASTRAN bulk-data reader and writer.
//! - [`fem`]: finite elements, assembly, constraints and the sparse modal solver.
//! - [`example_airframe`]: the example medium-helicopter airframe, built as a NASTRAN deck.
//! - [`study`]: job files, designs, the parallel runner.
//! - [`store`]: the SQLite results database.
//! - [`report`]: polars frames and exports.
//! - [`cli`]: the `nrev` command line.
//!
//! Reference: Tamer, Masarati, Zilletti, Bottasso, *Experimental and numerical
//! investigation of a novel strut-mounted roller-screw inerter for helicopter vibration
//! attenuation* (`shared/seed/inerter-paper.txt`). All quantities are SI.
#![deny(missing_docs)]

pub mod airframe;
pub mod cli;
pub mod correlate;
pub mod example_airframe;
pub mod fem;
pub mod ident;
pub mod nastran;
pub mod numeric;
pub mod physics;
pub mod report;
pub mod store;
pub mod study;
