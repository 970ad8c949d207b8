//! The FE modes of the deck (through the `fem` modes cache) and their values at the
//! measured DOFs.
//!
//! A measured DOF is a grid and a unit direction $n$ in basic; the FE shapes are stored in
//! each grid's displacement frame $T$ ($u_{basic} = T u_{cd}$), so the measured value of
//! mode $r$ is $n^T T\,\phi_r^{(0..3)} = (T^Tn)\cdot\phi_r^{(0..3)}$.

use super::error::{Error, Result};
use crate::fem::eigen::{ModeRequest, Termination};
use crate::fem::modal_file::{Source, cache_path, cached_modes};
use crate::fem::{ModalResult, Model, System, assemble, resolve};
use crate::nastran::Deck;
use std::path::Path;

/// A measured DOF resolved on the model: grid index and the coefficients of its three
/// translations (CD frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasuredDof {
    /// Grid index in the model.
    pub grid: usize,
    /// Coefficients of components 1–3 (CD frame).
    pub coefficients: [f64; 3],
}

impl MeasuredDof {
    /// The DOF along unit `direction` (basic) at grid `grid_id`.
    ///
    /// # Errors
    /// [`Error::Deck`] when the grid is not in the model.
    pub fn new(model: &Model, grid_id: u32, direction: [f64; 3]) -> Result<MeasuredDof> {
        let grid =
            model.grid_index(grid_id).ok_or_else(|| Error::Deck(format!("grid {grid_id} is not in the deck")))?;
        let t = &model.displacement_frames[grid];
        let coefficients = std::array::from_fn(|c| (0..3).map(|i| t[i][c] * direction[i]).sum());
        Ok(MeasuredDof { grid, coefficients })
    }

    /// The value of a global-DOF vector (6 per grid) at this DOF.
    pub fn value(&self, global: impl Fn(usize) -> f64) -> f64 {
        (0..3).map(|c| self.coefficients[c] * global(6 * self.grid + c)).sum()
    }
}

/// The deck resolved, assembled and its modes.
#[derive(Debug, Clone)]
pub struct FeModel {
    /// Resolved model.
    pub model: Model,
    /// Assembled system.
    pub system: System,
    /// Modes (shapes on all grid DOFs).
    pub modes: ModalResult,
    /// `solved` or `cache`.
    pub source: &'static str,
}

/// Resolve, assemble and solve every mode below `max_hz` (cached in `cache_dir` unless `None`).
///
/// # Errors
/// [`Error::Deck`] for a deck the FE model rejects; [`Error::Run`] for an incomplete mode set
/// (Sturm count mismatch), which is never used.
pub fn solve(deck: &Deck, max_hz: f64, cache_dir: Option<&Path>) -> Result<FeModel> {
    let model = resolve(deck, &crate::fem::Params::default()).map_err(|e| Error::Deck(e.to_string()))?;
    let system = assemble(&model).map_err(|e| Error::Deck(e.to_string()))?;
    let request = ModeRequest::below_hz(max_hz);
    let (modes, source) = match cache_dir {
        Some(dir) => {
            let file = cache_path(dir, deck.content_hash, &model, &request);
            let (m, source) = cached_modes(&model, &system, &request, &Default::default(), &file)
                .map_err(|e| Error::Run(e.to_string()))?;
            (m, if matches!(source, Source::Cache(_)) { "cache" } else { "solved" })
        }
        None => (
            crate::fem::modes_of(&model, &system, &request, &Default::default(), model.reference_point_m)
                .map_err(|e| Error::Run(e.to_string()))?,
            "solved",
        ),
    };
    if let Some(d) = &modes.diagnostics
        && let Termination::SturmMismatch { expected, found } = d.termination
    {
        return Err(Error::Run(format!(
            "FE modes below {max_hz} Hz: the Sturm count says {expected}, {found} were found; an incomplete mode set is not used"
        )));
    }
    Ok(FeModel { model, system, modes, source })
}

/// Shapes at the measured DOFs: `[mode][dof]`, for the columns of `shapes` (6 per grid rows).
pub fn at_dofs(shapes: faer::MatRef<'_, f64>, dofs: &[MeasuredDof]) -> Vec<Vec<f64>> {
    (0..shapes.ncols()).map(|j| dofs.iter().map(|d| d.value(|g| shapes[(g, j)])).collect()).collect()
}
