//! The `[airframe]` table of a job file (and the defaults of `nrev airframe`): which deck,
//! how to reduce it, the rotor, damping and friction solver.
//!
//! ```toml
//! [airframe]
//! deck = "airframe/example_airframe.bdf"   # relative to the job file; default: the example
//! include = ["gvt/updated.bdf"]            # bulk-data files read after the deck (relative to
//!                                          # the job file), e.g. nrev correlate's updated model
//! cutoff_hz = 50.0                         # fixed-interface modes kept, per substructure
//! n_blades = 5
//! rotor_speed_rpm = 240.0                  # N/rev = 5 x 4 Hz = 20 Hz
//! solver = "equivalent"                    # or "harmonic_balance"
//! n_harmonics = 5
//! [airframe.rotor]
//! mass_kg = 200.0                          # or impedance_file = "hub.csv"
//! [airframe.damping]
//! airframe = 0.015
//! gearbox = 0.015
//! struts = 0.015
//! [airframe.layout]                        # default: <deck stem>.layout.toml, else the example's ids
//! strut_elements = [11, 12, 13, 14]
//! hub_grid = 1
//! seat_grids = [21, 22]
//! hub_force_direction = [0.0, 0.0, 1.0]
//! ```
//!
//! When no deck is given, `jobs/airframe/example_airframe.bdf` under the working folder is
//! used if present, else the example deck is generated (deterministically) into the cache
//! folder.

use super::craig_bampton::ReductionParams;
use super::error::{Error, Result};
use super::hub::{HubImpedance, RotorSpec};
use super::layout::LayoutSpec;
use super::modal_basis::ModalDamping;
use super::reduction::{BuildSpec, reduction};
use super::response::{DetailedModel, FrictionSolver, RotorDesign};
use crate::fem::MassChoice;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Where the shipped example deck lives in a checkout.
pub const EXAMPLE_DECK: &str = "jobs/airframe/example_airframe.bdf";

/// Mass formulation of the reduction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum MassSpec {
    /// As the deck says (lumped unless `PARAM,COUPMASS`).
    #[default]
    Deck,
    /// Lumped.
    Lumped,
    /// Consistent.
    Consistent,
}

/// The `[airframe]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AirframeSpec {
    /// NASTRAN deck (relative to the job file's folder).
    pub deck: Option<PathBuf>,
    /// Bulk-data files read after the deck, as if INCLUDEd at its end (relative to the job
    /// file's folder): the updated-model include of `nrev correlate`, whose cards replace
    /// the deck's cards of the same ids.
    pub include: Vec<PathBuf>,
    /// Struts, hub and seats.
    pub layout: Option<LayoutSpec>,
    /// Fixed-interface modes kept below this frequency, Hz.
    pub cutoff_hz: f64,
    /// Mass formulation.
    pub mass: MassSpec,
    /// Number of rotor blades.
    pub n_blades: u32,
    /// Nominal rotor speed, rpm.
    pub rotor_speed_rpm: f64,
    /// Rotor at the hub.
    pub rotor: RotorSpec,
    /// Modal damping per part.
    pub damping: ModalDamping,
    /// Friction solver of the non-linear configuration.
    pub solver: FrictionSolver,
    /// Odd harmonics of the harmonic balance.
    pub n_harmonics: usize,
    /// Reduction cache folder (relative to the working folder).
    pub cache_dir: PathBuf,
    /// Largest fixed-interface problem (DOFs) the eigen solver may solve densely when its
    /// Lanczos solve falls short of the Sturm count ([`crate::fem::eigen::EigenParams::dense_max_dof`]);
    /// `None`: the solver's default. Not a job-file key (`nrev airframe --dense-max-dof`).
    #[serde(skip)]
    pub dense_max_dof: Option<usize>,
}

impl Default for AirframeSpec {
    fn default() -> Self {
        let design = RotorDesign::default();
        Self {
            deck: None,
            include: Vec::new(),
            layout: None,
            cutoff_hz: ReductionParams::default().cutoff_hz,
            mass: MassSpec::Deck,
            n_blades: design.n_blades,
            rotor_speed_rpm: design.rotor_speed_rpm,
            rotor: RotorSpec::default(),
            damping: ModalDamping::default(),
            solver: FrictionSolver::Equivalent,
            n_harmonics: 5,
            cache_dir: PathBuf::from(".nrev-cache"),
            dense_max_dof: None,
        }
    }
}

impl AirframeSpec {
    /// The deck to use: `deck` relative to `base`, else the example.
    pub fn deck_path(&self, base: &Path) -> Result<PathBuf> {
        if let Some(deck) = &self.deck {
            return Ok(base.join(deck));
        }
        let shipped = PathBuf::from(EXAMPLE_DECK);
        if shipped.exists() {
            return Ok(shipped);
        }
        let generated = self.cache_dir.join("example_airframe.bdf");
        if !generated.exists() {
            let fail = |e: std::io::Error| Error::Cache { path: generated.clone(), reason: e.to_string() };
            std::fs::create_dir_all(&self.cache_dir).map_err(fail)?;
            let partial = generated.with_extension("bdf.partial");
            let mut file = std::fs::File::create(&partial).map_err(fail)?;
            crate::example_airframe::write_example_airframe(crate::example_airframe::DEFAULT_N_NODES, &mut file)
                .map_err(fail)?;
            std::fs::rename(&partial, &generated).map_err(fail)?;
        }
        Ok(generated)
    }

    /// The include files, relative to `base`.
    pub fn include_paths(&self, base: &Path) -> Vec<PathBuf> {
        self.include.iter().map(|p| base.join(p)).collect()
    }

    /// What the reduction of `deck` depends on: layout (this table's, else the file beside
    /// the deck, else the example's ids), cut-off, mass formulation and the include files
    /// (as given: relative to the working folder; [`Self::load`] resolves them against the
    /// job file's folder).
    pub fn build_spec(&self, deck: &Path) -> Result<BuildSpec> {
        let layout = match &self.layout {
            Some(l) => l.clone(),
            None => LayoutSpec::beside(deck)?,
        };
        let mass = match self.mass {
            MassSpec::Deck => MassChoice::FromDeck,
            MassSpec::Lumped => MassChoice::Lumped,
            MassSpec::Consistent => MassChoice::Consistent,
        };
        let mut params = ReductionParams { cutoff_hz: self.cutoff_hz, ..ReductionParams::default() };
        if let Some(n) = self.dense_max_dof {
            params.eigen = params.eigen.with_dense_max_dof(n).map_err(|e| Error::Parameter {
                name: "dense_max_dof",
                value: n as f64,
                reason: e.to_string(),
            })?;
        }
        Ok(BuildSpec { layout, params, mass, includes: self.include.clone() })
    }

    /// Blade count and nominal rotor speed.
    pub fn design(&self) -> RotorDesign {
        RotorDesign { n_blades: self.n_blades, rotor_speed_rpm: self.rotor_speed_rpm }
    }

    /// Builds (or loads from the cache) the reduced model; `use_cache = false` neither reads
    /// nor writes the cache. Returns the model and whether the reduction came from the cache.
    pub fn load(&self, base: &Path, use_cache: bool) -> Result<(DetailedModel, bool)> {
        if self.n_harmonics == 0 || self.n_harmonics > 50 {
            return Err(Error::Parameter {
                name: "n_harmonics",
                value: self.n_harmonics as f64,
                reason: "must be in 1..=50".into(),
            });
        }
        let deck = self.deck_path(base)?;
        let build = BuildSpec { includes: self.include_paths(base), ..self.build_spec(&deck)? };
        let (reduced, cached) = reduction(&deck, &build, use_cache.then_some(self.cache_dir.as_path()))?;
        let hub = HubImpedance::resolve(&self.rotor, base)?;
        let mut model = DetailedModel::new(reduced, self.design(), hub, &self.damping)?;
        model.harmonic = model.harmonic.with_n_harmonics(self.n_harmonics).map_err(|e| Error::Parameter {
            name: "n_harmonics",
            value: self.n_harmonics as f64,
            reason: e.to_string(),
        })?;
        Ok((model, cached))
    }
}
