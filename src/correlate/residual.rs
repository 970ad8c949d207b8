//! Static correction (residual attachment) vectors for the candidates that act at grids.
//!
//! A point mass on thin skin deforms the shell locally; no set of global modes represents
//! that deformation, so the modal-basis fit ([`super::updating`]) of such a candidate asks for
//! too much mass, at the wrong grid. Per candidate the basis is augmented with the static
//! response to unit loads $F$ at its DOFs minus its modal part (residual flexibility),
//! $$ \psi = (K-\sigma M)^{-1}F - \Phi(\Lambda-\sigma I)^{-1}\Phi^TF, $$
//! with a small negative shift $\sigma$ for a free–free structure (inertia relief), made
//! $M$-orthogonal to $\Phi$. For a set of candidates the union of their vectors is reduced
//! (Rayleigh–Ritz) to pseudo-modes: $M$-orthonormal, $K$-diagonal, and orthogonal to the
//! nominal modes in both ($\Phi^TK\psi = \Lambda\Phi^TM\psi = 0$), so the augmented basis keeps
//! the diagonal form $[\Lambda, \mu]$, $[I, I]$ and the perturbed $K$, $M$ are projected on it.

use super::changes::{Basis, Candidate};
use super::fe_modes::{FeModel, MeasuredDof};
use crate::fem::eigen::{ShiftedSystem, Storage, SymmetricPencil, dense_symmetric_definite_eigen};
use faer::{Mat, Par};

/// Shift of the static solve: $-(2\pi\cdot 1\,\mathrm{Hz})^2$.
const SHIFT_RAD2_S2: f64 = -(std::f64::consts::TAU * std::f64::consts::TAU);
/// Directions of a set whose $M$-norm² is below this share of the largest are dropped
/// (nearly dependent vectors of neighbouring grids).
const DEPENDENT: f64 = 1e-9;

/// One candidate's residual vectors (reduced DOFs) and their $K\psi$, $M\psi$.
struct Vectors {
    global: Mat<f64>,
    kpsi: Mat<f64>,
    mpsi: Mat<f64>,
    psi: Mat<f64>,
}

/// The residual vectors of the candidates at grids, and the measured DOFs to evaluate the
/// augmented basis at.
pub struct Residual {
    per_candidate: Vec<Option<Vectors>>,
}

/// The pseudo-modes of a set of candidates.
pub struct Augmentation {
    /// Their eigenvalues $\mu$ (rad²/s²).
    pub eigenvalues: Vec<f64>,
    /// Their shapes on all grid DOFs (6 per grid, columns).
    pub shapes: Mat<f64>,
}

impl Augmentation {
    /// Values at measured DOFs, `[pseudo-mode][dof]`.
    pub fn at(&self, dofs: &[MeasuredDof]) -> Vec<Vec<f64>> {
        super::fe_modes::at_dofs(self.shapes.as_ref(), dofs)
    }
}

/// Whether a candidate gets residual vectors: the concentrated mass (its three translations).
fn loads(candidate: &Candidate) -> Option<Vec<usize>> {
    match &candidate.basis {
        Basis::PointMass { grid } => Some((0..3).map(|c| 6 * grid + c).collect()),
        _ => None,
    }
}

impl Residual {
    /// The residual vectors of every candidate at a grid (`None` for the others).
    ///
    /// # Errors
    /// A message when $K - \sigma M$ cannot be factorised.
    pub fn new(fe: &FeModel, candidates: &[Candidate]) -> Result<Residual, String> {
        let wanted: Vec<Option<Vec<usize>>> = candidates.iter().map(loads).collect();
        if wanted.iter().all(Option::is_none) {
            return Ok(Residual { per_candidate: candidates.iter().map(|_| None).collect() });
        }
        let system = &fe.system;
        let pencil = SymmetricPencil::new(system.stiffness.as_ref(), system.mass.as_ref(), Storage::Assembled)
            .map_err(|e| e.to_string())?;
        let mut shifted = ShiftedSystem::new(&pencil, Par::Seq).map_err(|e| e.to_string())?;
        shifted.factorise(SHIFT_RAD2_S2).map_err(|e| e.to_string())?;
        let n_red = system.dofs.n_reduced();
        let shapes = &fe.modes.shapes;
        let n_modes = shapes.ncols();
        let to_global = system.dofs.reduced_to_global();
        let phi = Mat::<f64>::from_fn(n_red, n_modes, |i, j| shapes[(to_global[i], j)]);
        let lambda = &fe.modes.eigenvalues_rad2_s2;
        let per_candidate = wanted
            .iter()
            .map(|w| {
                let w = w.as_ref()?;
                let mut f = Mat::<f64>::zeros(n_red, w.len());
                for (col, &dof) in w.iter().enumerate() {
                    for &(r, c) in system.dofs.terms(dof) {
                        f[(r as usize, col)] += c;
                    }
                }
                let mut psi = f.clone();
                shifted.solve_in_place(psi.as_mut());
                // Minus the modal part, then M-orthogonal to the modes (round-off of Φ).
                let modal = phi.transpose() * &f;
                let coeff = Mat::<f64>::from_fn(n_modes, w.len(), |j, c| modal[(j, c)] / (lambda[j] - SHIFT_RAD2_S2));
                psi -= &phi * &coeff;
                let mpsi = pencil.mass_times(psi.as_ref(), 1);
                psi -= &phi * (phi.transpose() * &mpsi);
                let mpsi = pencil.mass_times(psi.as_ref(), 1);
                let kpsi = pencil.stiffness_times(psi.as_ref(), 1);
                let cols: Vec<Vec<f64>> = (0..w.len())
                    .map(|c| system.dofs.expand(&(0..n_red).map(|i| psi[(i, c)]).collect::<Vec<_>>()))
                    .collect();
                let global = Mat::<f64>::from_fn(system.dofs.n_global(), w.len(), |i, c| cols[c][i]);
                Some(Vectors { global, kpsi, mpsi, psi })
            })
            .collect();
        Ok(Residual { per_candidate })
    }

    /// The pseudo-modes of the candidates `set` (indices), `None` when none of them has
    /// residual vectors.
    pub fn augment(&self, set: &[usize]) -> Option<Augmentation> {
        let parts: Vec<&Vectors> = set.iter().filter_map(|&i| self.per_candidate[i].as_ref()).collect();
        if parts.is_empty() {
            return None;
        }
        let q: usize = parts.iter().map(|p| p.psi.ncols()).sum();
        let mut kpp = Mat::<f64>::zeros(q, q);
        let mut mpp = Mat::<f64>::zeros(q, q);
        let (mut ra, mut ca) = (0, 0);
        for a in &parts {
            for b in &parts {
                let kab = a.psi.transpose() * &b.kpsi;
                let mab = a.psi.transpose() * &b.mpsi;
                for i in 0..a.psi.ncols() {
                    for j in 0..b.psi.ncols() {
                        kpp[(ra + i, ca + j)] = kab[(i, j)];
                        mpp[(ra + i, ca + j)] = mab[(i, j)];
                    }
                }
                ca += b.psi.ncols();
            }
            ca = 0;
            ra += a.psi.ncols();
        }
        let sym = |a: &Mat<f64>| Mat::<f64>::from_fn(q, q, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
        let (kpp, mpp) = (sym(&kpp), sym(&mpp));
        let eye = Mat::<f64>::identity(q, q);
        // M-orthonormal directions of the span, then K-diagonal.
        let (d, v) = dense_symmetric_definite_eigen(mpp.as_ref(), eye.as_ref(), Par::Seq).ok()?;
        let top = d.iter().copied().fold(0.0, f64::max);
        let keep: Vec<usize> = (0..q).filter(|&i| d[i] > DEPENDENT * top).collect();
        if keep.is_empty() {
            return None;
        }
        let w = Mat::<f64>::from_fn(q, keep.len(), |i, k| v[(i, keep[k])] / d[keep[k]].sqrt());
        let kw = w.transpose() * &kpp * &w;
        let kw = Mat::<f64>::from_fn(keep.len(), keep.len(), |i, j| 0.5 * (kw[(i, j)] + kw[(j, i)]));
        let (mu, z) = dense_symmetric_definite_eigen(
            kw.as_ref(),
            Mat::<f64>::identity(keep.len(), keep.len()).as_ref(),
            Par::Seq,
        )
        .ok()?;
        let t = &w * &z;
        let n_global = parts[0].global.nrows();
        let mut shapes = Mat::<f64>::zeros(n_global, keep.len());
        let mut row = 0;
        for p in &parts {
            for c in 0..p.global.ncols() {
                for k in 0..keep.len() {
                    let s = t[(row + c, k)];
                    if s != 0.0 {
                        for i in 0..n_global {
                            shapes[(i, k)] += s * p.global[(i, c)];
                        }
                    }
                }
            }
            row += p.global.ncols();
        }
        Some(Augmentation { eigenvalues: mu, shapes })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::correlate::changes::{LIBRARY, Law};
    use crate::correlate::updating::{perturbation, perturbation_in, reduced};
    use crate::fem::{Params, assemble, modes_of, resolve};

    /// A 60 kg mass on the tail-boom skin of the 1 000-grid example airframe: the modes of the
    /// deck with the CONM2, solved in full, against the reduced models on the nominal modes
    /// to 25 Hz alone and augmented by the grid's static correction vectors. The augmented
    /// model is a Rayleigh–Ritz one (its frequencies bound the exact ones from above, none
    /// above the modal-only ones) and at least 4 times closer in RMS.
    #[test]
    fn static_correction_vectors_capture_a_point_mass_on_the_skin() {
        let mut text = Vec::new();
        crate::example_airframe::write_example_airframe(1_000, &mut text).unwrap();
        let text = String::from_utf8(text).unwrap();
        let nominal = crate::nastran::parse_deck_str(&text, "ex.bdf").unwrap();
        let model = resolve(&nominal, &Params::default()).unwrap();
        // The highest grid near x = 10 m (the boom skin).
        let g = (0..model.grid_ids.len())
            .filter(|&g| model.grid_ids[g] >= 1001 && (model.positions_m[g][0] - 10.0).abs() < 0.3)
            .max_by(|&a, &b| model.positions_m[a][2].total_cmp(&model.positions_m[b][2]))
            .unwrap();
        let id = model.grid_ids[g];
        let system = assemble(&model).unwrap();
        let request = crate::fem::ModeRequest::below_hz(25.0);
        let modes = modes_of(&model, &system, &request, &Default::default(), model.reference_point_m).unwrap();
        let truth_text = text.replacen("ENDDATA", &format!("CONM2   90001   {id:<8}        60.\nENDDATA"), 1);
        let truth = crate::nastran::parse_deck_str(&truth_text, "truth.bdf").unwrap();
        let tm = resolve(&truth, &Params::default()).unwrap();
        let ts = assemble(&tm).unwrap();
        let exact =
            modes_of(&tm, &ts, &crate::fem::ModeRequest::below_hz(40.0), &Default::default(), tm.reference_point_m)
                .unwrap()
                .eigenvalues_rad2_s2;
        let wtmass = model.wtmass;
        let candidate = Candidate {
            change: LIBRARY[2],
            place: format!("grid {id}"),
            ids: vec![id],
            mass_ids: Vec::new(),
            basis: Basis::PointMass { grid: g },
            law: Law::Linear,
            bounds: [0.0, 10.0],
            prior_sd: 1.0,
            reference: 60.0 / wtmass,
        };
        let fe = FeModel { model, system, modes, source: "solved" };
        let lambda = fe.modes.eigenvalues_rad2_s2.clone();
        let n0 = lambda.len();
        let modal = reduced(&lambda, &[&perturbation(&candidate, None, fe.modes.shapes.as_ref(), wtmass)], &[1.0], &[])
            .unwrap()
            .eigenvalues;
        let residual = Residual::new(&fe, std::slice::from_ref(&candidate)).unwrap();
        let a = residual.augment(&[0]).unwrap();
        assert_eq!(a.eigenvalues.len(), 3);
        let shape = |i: usize, r: usize| if r < n0 { fe.modes.shapes[(i, r)] } else { a.shapes[(i, r - n0)] };
        let eig: Vec<f64> = lambda.iter().chain(&a.eigenvalues).copied().collect();
        let part = perturbation_in(&candidate, None, eig.len(), &shape, wtmass);
        let augmented = reduced(&eig, &[&part], &[1.0], &[]).unwrap().eigenvalues;
        // The elastic modes of the band (above 1 Hz, below 25 Hz).
        let elastic: Vec<usize> =
            (0..n0).filter(|&j| exact[j] > (std::f64::consts::TAU).powi(2) && lambda[j] < lambda[n0 - 1]).collect();
        let hz = |l: f64| l.max(0.0).sqrt() / std::f64::consts::TAU;
        let (mut e_modal, mut e_aug) = (0.0, 0.0);
        for &j in &elastic {
            let (fx, fm, fa) = (hz(exact[j]), hz(modal[j]), hz(augmented[j]));
            assert!(fa >= fx * (1.0 - 1e-6), "mode {j}: augmented {fa} Hz below the exact {fx} Hz");
            assert!(fa <= fm * (1.0 + 1e-9), "mode {j}: augmented {fa} Hz above the modal-only {fm} Hz");
            e_modal += ((fm - fx) / fx).powi(2);
            e_aug += ((fa - fx) / fx).powi(2);
        }
        let n = elastic.len() as f64;
        let (e_modal, e_aug) = ((e_modal / n).sqrt(), (e_aug / n).sqrt());
        eprintln!(
            "{} elastic modes: frequency RMS error modal-only {e_modal:.2e}, augmented {e_aug:.2e}",
            elastic.len()
        );
        assert!(e_aug < 0.25 * e_modal, "modal-only {e_modal:.2e}, augmented {e_aug:.2e}");
    }
}
