//! Modes of a model: EIGRL selection, the eigen solve, expansion to grid DOFs, and
//! modal effective masses (NASTRAN MEFFMASS).
//!
//! **Request.** If the case control `METHOD = n` names an EIGRL, its V1/V2/ND are used;
//! `METHOD` naming a missing EIGRL is an error; with no METHOD, every mode below the caller's
//! default `max_hz` ([`mode_request`]).
//!
//! **Shapes** are mass-normalised on the analysis set, $\Phi^T M_{aa} \Phi = I$, and expanded to
//! all grid DOFs (6 per grid, in each grid's CD frame) through the constraint map:
//! dependent (RBE2/RBE3) DOFs follow their equations, SPC'd and AUTOSPC'd DOFs are zero.
//!
//! **Effective mass.** With $D$ the six rigid-body vectors on the analysis DOFs about the
//! reference point $x_0$ (`PARAM,GRDPNT`'s grid, else the basic origin) (translations along basic x, y, z; rotations about basic axes
//! through $x_0$; see [`crate::fem::assembly::rigid_body_vectors`]), the participation factors are
//! $\Gamma = \Phi^T M D$ (n_modes × 6), the modal effective masses $m_{eff,ik} = \Gamma_{ik}^2$
//! (kg for k < 3, kg·m² about $x_0$ for k ≥ 3), and the fractions
//! $m_{eff,ik} / (D^T M D)_{kk}$. For a free–free model the fractions of a complete modal set
//! sum to 1 per direction; for a constrained model, $D^T M D$ counts the mass on the analysis
//! DOFs only (mass on SPC'd DOFs moves with the base), as NASTRAN's MEFFMASS does.

use faer::Mat;

use crate::fem::assembly::{System, assemble, rigid_body_vectors};
pub use crate::fem::eigen::{EigenParams, ModeRequest};
use crate::fem::error::{Error, Result};
use crate::fem::model::Model;
use crate::numeric::vec3::Vec3;

/// Modal effective masses (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct EffectiveMass {
    /// Reference point of the rotational directions, basic, m.
    pub reference_m: Vec3,
    /// Participation factors Γ per mode and direction (T1, T2, T3, R1, R2, R3).
    pub participation: Vec<[f64; 6]>,
    /// Γ² per mode and direction (kg, kg·m²).
    pub effective_mass: Vec<[f64; 6]>,
    /// Γ² / total per mode and direction.
    pub fraction: Vec<[f64; 6]>,
    /// Rigid-body mass diagonal (D^T M D)_kk on the analysis DOFs (kg, kg·m²).
    pub total: [f64; 6],
}

/// Result of [`modes`].
#[derive(Debug, Clone)]
pub struct ModalResult {
    /// Natural frequencies, Hz, ascending (rigid-body modes included, ≥ 0).
    pub frequencies_hz: Vec<f64>,
    /// Eigenvalues ω², rad²/s² (round-off rigid-body values may be slightly negative).
    pub eigenvalues_rad2_s2: Vec<f64>,
    /// Grid ids; row `6 i + c` of `shapes` is component c+1 of grid `grid_ids[i]`.
    pub grid_ids: Vec<u32>,
    /// Mass-normalised mode shapes on all grid DOFs (6 × n_grids rows, one column per mode),
    /// CD frames.
    pub shapes: Mat<f64>,
    /// Modal effective masses.
    pub effective_mass: EffectiveMass,
    /// Number of analysis DOFs (after SPC, rigid elements and AUTOSPC).
    pub n_dof: usize,
    /// DOFs removed by AUTOSPC (grid id, component 1–6).
    pub autospc: Vec<(u32, u8)>,
    /// Eigen solver diagnostics: check `termination` (a Sturm mismatch means modes may be
    /// missing from the band). `None` for modes read from a punch file or the cache.
    pub diagnostics: Option<crate::fem::eigen::Diagnostics>,
    /// What the user should know about how the modes were found ([`solver_notes`]); kept
    /// with a cache entry so that a cache hit reports them as the solve did.
    pub solver_notes: Vec<String>,
}

/// The mode request of a deck: METHOD → EIGRL, else every mode below `default_max_hz`.
pub fn mode_request(deck: &crate::nastran::Deck, default_max_hz: f64) -> Result<ModeRequest> {
    match deck.method() {
        Some(sid) => {
            let m = deck
                .methods
                .get(&sid)
                .ok_or_else(|| Error::ModeRequest(format!("METHOD = {sid} names no EIGRL or EIGR card")))?;
            Ok(crate::fem::cards::method::mode_request(m))
        }
        None => {
            if !(default_max_hz > 0.0 && default_max_hz.is_finite()) {
                return Err(Error::ModeRequest(format!("max frequency must be > 0, got {default_max_hz}")));
            }
            Ok(ModeRequest::below_hz(default_max_hz))
        }
    }
}

/// Assembles the model and extracts the requested modes (default eigen parameters,
/// effective masses about [`Model::reference_point_m`]).
pub fn modes(model: &Model, request: &ModeRequest) -> Result<ModalResult> {
    let system = assemble(model)?;
    modes_of(model, &system, request, &EigenParams::default(), model.reference_point_m)
}

/// Modes of an assembled system with explicit eigen parameters and MEFFMASS reference point.
pub fn modes_of(
    model: &Model,
    system: &System,
    request: &ModeRequest,
    params: &EigenParams,
    reference_m: Vec3,
) -> Result<ModalResult> {
    let pencil = crate::fem::eigen::SymmetricPencil::new(
        system.stiffness.as_ref(),
        system.mass.as_ref(),
        crate::fem::eigen::Storage::Assembled,
    )?;
    let found = crate::fem::eigen::solve_modes(&pencil, request, params)?;
    let n_modes = found.frequencies_hz.len();
    let n_global = system.dofs.n_global();
    let mut shapes = Mat::<f64>::zeros(n_global, n_modes);
    let mut column = vec![0.0; system.dofs.n_reduced()];
    for j in 0..n_modes {
        for (i, c) in column.iter_mut().enumerate() {
            *c = found.shapes[(i, j)];
        }
        for (i, v) in system.dofs.expand(&column).into_iter().enumerate() {
            shapes[(i, j)] = v;
        }
    }
    let effective_mass = effective_mass(model, system, &found.shapes, reference_m);
    Ok(ModalResult {
        frequencies_hz: found.frequencies_hz,
        eigenvalues_rad2_s2: found.eigenvalues_rad2_s2,
        grid_ids: model.grid_ids.clone(),
        shapes,
        effective_mass,
        n_dof: system.dofs.n_reduced(),
        autospc: system.autospc.clone(),
        solver_notes: solver_notes(&found.diagnostics, params.rigid_body_max_hz, system, model),
        diagnostics: Some(found.diagnostics),
    })
}

/// How the modes were found, where that is not the plain Lanczos solve: the retry or the
/// dense recovery and why, massless DOFs condensed, mechanisms (grid and component of the
/// DOFs each moves, the first eight).
pub fn solver_notes(
    d: &crate::fem::eigen::Diagnostics,
    rigid_body_max_hz: f64,
    system: &System,
    model: &Model,
) -> Vec<String> {
    use crate::fem::eigen::Method;
    let mut notes = Vec::new();
    match &d.method {
        Method::Lanczos => {}
        Method::LanczosRetry { because } => {
            notes.push(format!("modes from a second Lanczos solve with a larger block (the first: {because})"))
        }
        Method::Dense { because } => {
            notes.push(format!("modes from a dense solve of every eigenpair (the Lanczos solve: {because})"))
        }
    }
    if d.n_massless_condensed > 0 {
        notes.push(format!(
            "{} massless DOF direction(s) (infinite eigenvalues) condensed statically",
            d.n_massless_condensed
        ));
    }
    if d.n_rigid_body_modes > 6 {
        notes.push(format!(
            "{} zero-frequency modes (below {} Hz): more than the 6 rigid-body motions of a free body, so at \
             least {} are mechanisms (motions that carry mass but no stiffness)",
            d.n_rigid_body_modes,
            rigid_body_max_hz,
            d.n_rigid_body_modes - 6
        ));
    }
    let to_global = system.dofs.reduced_to_global();
    for (i, mechanism) in d.mechanisms.iter().enumerate() {
        let moved: Vec<String> = mechanism
            .iter()
            .take(8)
            .map(|&r| {
                let (g, c) = (to_global[r] / 6, to_global[r] % 6);
                if model.is_scalar_point.get(g).copied().unwrap_or(false) {
                    format!("scalar point {}", model.grid_ids[g])
                } else {
                    format!("grid {} C{}", model.grid_ids[g], c + 1)
                }
            })
            .collect();
        let more = if mechanism.len() > 8 { format!(" and {} more", mechanism.len() - 8) } else { String::new() };
        notes.push(format!(
            "mechanism {}: a motion with neither stiffness nor mass (left out of the modes), moving {}{more}",
            i + 1,
            moved.join(", ")
        ));
    }
    notes
}

/// Γ = Φᵀ M D and derived quantities; `shapes` on the analysis DOFs.
pub fn effective_mass(model: &Model, system: &System, shapes: &Mat<f64>, reference_m: Vec3) -> EffectiveMass {
    let d = rigid_body_vectors(model, &system.dofs, reference_m);
    let n = d.len();
    // MD (n × 6): M is stored with both triangles, so column j of M is row j.
    let mut md = vec![[0.0; 6]; n];
    let m = system.mass.as_ref();
    let (col_ptr, row_idx, val) = (m.col_ptr(), m.row_idx(), m.val());
    for j in 0..n {
        for p in col_ptr[j]..col_ptr[j + 1] {
            let i = row_idx[p];
            for k in 0..6 {
                md[i][k] += val[p] * d[j][k];
            }
        }
    }
    let mut total = [0.0; 6];
    for i in 0..n {
        for k in 0..6 {
            total[k] += d[i][k] * md[i][k];
        }
    }
    let n_modes = shapes.ncols();
    let mut participation = Vec::with_capacity(n_modes);
    for j in 0..n_modes {
        let mut g = [0.0; 6];
        for i in 0..n {
            let phi = shapes[(i, j)];
            for k in 0..6 {
                g[k] += phi * md[i][k];
            }
        }
        participation.push(g);
    }
    let effective_mass: Vec<[f64; 6]> = participation.iter().map(|g| g.map(|v| v * v)).collect();
    let fraction = effective_mass
        .iter()
        .map(|e| std::array::from_fn(|k| if total[k] > 0.0 { e[k] / total[k] } else { 0.0 }))
        .collect();
    EffectiveMass { reference_m, participation, effective_mass, fraction, total }
}

#[cfg(test)]
mod tests {
    /// Types handed to rayon or across threads by callers.
    #[test]
    fn send_sync() {
        fn check<T: Send + Sync>() {}
        check::<crate::fem::Model>();
        check::<crate::fem::System>();
        check::<super::ModalResult>();
    }
}
