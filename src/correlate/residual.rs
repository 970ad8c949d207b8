//! Static correction (residual attachment) vectors of the structural candidates.
//!
//! A point mass on thin skin deforms the shell locally, and a local stiffness change (one
//! strut, one bay of skin) changes the mode shapes in ways no set of global modes
//! represents; the modal-basis fit ([`super::updating`]) of such a candidate then asks for
//! too large a change, or prefers a broad region. Per candidate the basis is augmented with
//! the static response to its loads $F$ minus its modal part (residual flexibility),
//! $$ \psi = (K-\sigma M)^{-1}F - \Phi(\Lambda-\sigma I)^{-1}\Phi^TF, $$
//! with a small negative shift $\sigma$ for a free–free structure (inertia relief), made
//! $M$-orthogonal to $\Phi$. The loads of a concentrated mass are unit forces on its grid's
//! three translations; those of a stiffness change $\Delta K = K_R$ (a region, a strut, the
//! springs) are $K_R\phi_r$ for the paired modes $r$, whose responses are the first-order
//! shape changes outside the modal span (nearly dependent loads are dropped before the
//! solves: a strut's $K_R\phi_r$ are its axial and torsional end loads). One factorisation of $K-\sigma M$
//! serves every candidate. For a set of candidates the union of their vectors is reduced
//! (Rayleigh–Ritz) to pseudo-modes: $M$-orthonormal, $K$-diagonal, and orthogonal to the
//! nominal modes in both ($\Phi^TK\psi = \Lambda\Phi^TM\psi = 0$), so the augmented basis keeps
//! the diagonal form $[\Lambda, \mu]$, $[I, I]$, and the perturbed $K$, $M$ are projected on it
//! ([`Residual::stiffness_in`] for a region's $K_R$ on the pseudo-modes).

use super::changes::{Basis, Candidate};
use super::fe_modes::{FeModel, MeasuredDof};
use super::regions::Region;
use crate::fem::Model;
use crate::fem::assembly::element_matrices_cd;
use crate::fem::eigen::{ShiftedSystem, Storage, SymmetricPencil, dense_symmetric_definite_eigen};
use crate::fem::model::ElementKind;
use faer::{Mat, MatRef, Par};
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::Mutex;

/// Shift of the static solve: $-(2\pi\cdot 1\,\mathrm{Hz})^2$.
const SHIFT_RAD2_S2: f64 = -(std::f64::consts::TAU * std::f64::consts::TAU);
/// Directions of a set whose $M$-norm² is below this share of the largest are dropped
/// (nearly dependent vectors of neighbouring grids).
const DEPENDENT: f64 = 1e-9;
/// Loads of one candidate whose norm² is below this share of the largest, after the loads
/// before them are taken out, are dropped (a strut's $K_R\phi_r$ span two directions).
const DEPENDENT_LOAD: f64 = 1e-10;

/// One candidate's residual vectors (reduced DOFs) and their $K\psi$, $M\psi$.
struct Vectors {
    global: Mat<f64>,
    kpsi: Mat<f64>,
    mpsi: Mat<f64>,
    psi: Mat<f64>,
}

/// $K_R$ times a candidate's vectors, on the region's DOFs, and $\Phi^TK_R\psi$.
struct Product {
    dofs: Vec<usize>,
    rows: Mat<f64>,
    modal: Mat<f64>,
}

/// The residual vectors of the structural candidates.
pub struct Residual<'a> {
    fe: &'a FeModel,
    per_candidate: Vec<Option<Vectors>>,
    /// The stiffness region of each candidate (`None` for the others).
    regions: Vec<Option<Region>>,
    /// $K_{R_i}\psi_b$ by (stiffness candidate i, candidate b).
    products: Mutex<HashMap<(usize, usize), std::sync::Arc<Product>>>,
}

/// The pseudo-modes of a set of candidates.
pub struct Augmentation {
    /// Their eigenvalues $\mu$ (rad²/s²).
    pub eigenvalues: Vec<f64>,
    /// Their shapes on all grid DOFs (6 per grid, columns).
    pub shapes: Mat<f64>,
    /// The candidates whose vectors make them, with their first row in `combination`.
    parts: Vec<(usize, usize)>,
    /// Pseudo-modes as combinations of the candidates' vectors (rows: the vectors in `parts`
    /// order, columns: pseudo-modes).
    combination: Mat<f64>,
}

impl Augmentation {
    /// Values at measured DOFs, `[pseudo-mode][dof]`.
    pub fn at(&self, dofs: &[MeasuredDof]) -> Vec<Vec<f64>> {
        super::fe_modes::at_dofs(self.shapes.as_ref(), dofs)
    }
}

/// $K_R X$ on the global DOFs the region touches (ascending), for `x` on all global DOFs.
///
/// # Errors
/// A message when an element matrix cannot be formed.
pub fn region_times(model: &Model, region: &Region, x: MatRef<'_, f64>) -> Result<(Vec<usize>, Mat<f64>), String> {
    const CHUNK: usize = 256;
    let p = x.ncols();
    let elements: Vec<usize> = region
        .elements
        .iter()
        .copied()
        .filter(|&e| !matches!(model.elements[e].kind, ElementKind::Mass { .. }))
        .collect();
    type Part = Vec<(Vec<usize>, Mat<f64>)>;
    let parts: Vec<Result<Part, String>> = elements
        .par_chunks(CHUNK)
        .map(|chunk| {
            chunk
                .iter()
                .map(|&e| {
                    let el = &model.elements[e];
                    let em = element_matrices_cd(model, el).map_err(|err| err.to_string())?;
                    let d = em.dofs_per_node;
                    let dofs: Vec<usize> = el.grids.iter().flat_map(|&g| (0..d).map(move |k| 6 * g + k)).collect();
                    let m = dofs.len();
                    let xe = Mat::<f64>::from_fn(m, p, |i, j| x[(dofs[i], j)]);
                    let k = Mat::<f64>::from_fn(m, m, |i, j| em.stiffness[(i, j)]);
                    Ok((dofs, &k * &xe))
                })
                .collect()
        })
        .collect();
    let mut index: HashMap<usize, usize> = HashMap::new();
    let mut dofs: Vec<usize> = Vec::new();
    let mut contributions: Vec<(Vec<usize>, Mat<f64>)> = Vec::new();
    for part in parts {
        contributions.extend(part?);
    }
    if region.springs {
        for s in &model.springs {
            for (a, b, v) in s.entries() {
                contributions.push((vec![a], Mat::<f64>::from_fn(1, p, |_, j| v * x[(b, j)])));
            }
        }
    }
    for (d, _) in &contributions {
        for &g in d {
            index.entry(g).or_insert_with(|| {
                dofs.push(g);
                dofs.len() - 1
            });
        }
    }
    let mut order: Vec<usize> = (0..dofs.len()).collect();
    order.sort_by_key(|&i| dofs[i]);
    let mut rank = vec![0; dofs.len()];
    for (r, &i) in order.iter().enumerate() {
        rank[i] = r;
    }
    let mut rows = Mat::<f64>::zeros(dofs.len(), p);
    for (d, y) in &contributions {
        for (i, g) in d.iter().enumerate() {
            let r = rank[index[g]];
            for j in 0..p {
                rows[(r, j)] += y[(i, j)];
            }
        }
    }
    dofs.sort_unstable();
    Ok((dofs, rows))
}

/// The loads of a candidate on global DOFs (columns), `None` when it gets no vectors.
fn loads(fe: &FeModel, candidate: &Candidate, modes: &[usize]) -> Result<Option<Mat<f64>>, String> {
    let n_global = fe.system.dofs.n_global();
    match &candidate.basis {
        Basis::PointMass { grid } => {
            Ok(Some(Mat::<f64>::from_fn(n_global, 3, |i, c| if i == 6 * grid + c { 1.0 } else { 0.0 })))
        }
        Basis::RegionStiffness(region) if !modes.is_empty() => {
            let shapes = &fe.modes.shapes;
            let phi = Mat::<f64>::from_fn(n_global, modes.len(), |i, k| shapes[(i, modes[k])]);
            let (dofs, rows) = region_times(&fe.model, region, phi.as_ref())?;
            let mut f = Mat::<f64>::zeros(n_global, modes.len());
            for (r, &g) in dofs.iter().enumerate() {
                for k in 0..modes.len() {
                    f[(g, k)] = rows[(r, k)];
                }
            }
            Ok(Some(f))
        }
        _ => Ok(None),
    }
}

/// The columns of `f` (reduced DOFs) that are not nearly combinations of the ones before
/// them (modified Gram–Schmidt on a copy; the kept columns are returned as they were).
fn independent(f: Mat<f64>) -> Mat<f64> {
    let (n, q) = (f.nrows(), f.ncols());
    let norm2 = |v: &[f64]| v.iter().map(|a| a * a).sum::<f64>();
    let cols: Vec<Vec<f64>> = (0..q).map(|c| (0..n).map(|i| f[(i, c)]).collect()).collect();
    let top = cols.iter().map(|c| norm2(c)).fold(0.0, f64::max);
    if !(top > 0.0) {
        return Mat::<f64>::zeros(n, 0);
    }
    let mut basis: Vec<Vec<f64>> = Vec::new();
    let mut kept = Vec::new();
    for (c, col) in cols.iter().enumerate() {
        let mut v = col.clone();
        for b in &basis {
            let d: f64 = v.iter().zip(b).map(|(a, b)| a * b).sum();
            v.iter_mut().zip(b).for_each(|(a, b)| *a -= d * b);
        }
        let r = norm2(&v);
        if r > DEPENDENT_LOAD * top {
            let s = r.sqrt();
            basis.push(v.iter().map(|a| a / s).collect());
            kept.push(c);
        }
    }
    Mat::<f64>::from_fn(n, kept.len(), |i, k| f[(i, kept[k])])
}

impl<'a> Residual<'a> {
    /// The residual vectors of every candidate at a grid or with a stiffness region (`None`
    /// for the others); the stiffness loads are $K_R\phi_r$ for the FE modes `modes`.
    ///
    /// # Errors
    /// A message when $K - \sigma M$ cannot be factorised.
    pub fn new(fe: &'a FeModel, candidates: &[Candidate], modes: &[usize]) -> Result<Residual<'a>, String> {
        let regions: Vec<Option<Region>> = candidates
            .iter()
            .map(|c| match &c.basis {
                Basis::RegionStiffness(r) => Some(r.clone()),
                _ => None,
            })
            .collect();
        let wanted: Vec<Option<Mat<f64>>> =
            candidates.iter().map(|c| loads(fe, c, modes)).collect::<Result<_, String>>()?;
        let products = Mutex::new(HashMap::new());
        if wanted.iter().all(Option::is_none) {
            return Ok(Residual { fe, per_candidate: candidates.iter().map(|_| None).collect(), regions, products });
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
        let n_global = system.dofs.n_global();
        let per_candidate = wanted
            .iter()
            .map(|w| {
                let w = w.as_ref()?;
                // The loads on reduced DOFs (the transpose of the expansion).
                let mut f = Mat::<f64>::zeros(n_red, w.ncols());
                for g in 0..n_global {
                    for &(r, c) in system.dofs.terms(g) {
                        for col in 0..w.ncols() {
                            f[(r as usize, col)] += c * w[(g, col)];
                        }
                    }
                }
                let f = independent(f);
                let q = f.ncols();
                if q == 0 {
                    return None;
                }
                let mut psi = f.clone();
                shifted.solve_in_place(psi.as_mut());
                // Minus the modal part, then M-orthogonal to the modes (round-off of Φ).
                let modal = phi.transpose() * &f;
                let coeff = Mat::<f64>::from_fn(n_modes, q, |j, c| modal[(j, c)] / (lambda[j] - SHIFT_RAD2_S2));
                psi -= &phi * &coeff;
                let mpsi = pencil.mass_times(psi.as_ref(), 1);
                psi -= &phi * (phi.transpose() * &mpsi);
                let mpsi = pencil.mass_times(psi.as_ref(), 1);
                let kpsi = pencil.stiffness_times(psi.as_ref(), 1);
                let cols: Vec<Vec<f64>> =
                    (0..q).map(|c| system.dofs.expand(&(0..n_red).map(|i| psi[(i, c)]).collect::<Vec<_>>())).collect();
                let global = Mat::<f64>::from_fn(n_global, q, |i, c| cols[c][i]);
                Some(Vectors { global, kpsi, mpsi, psi })
            })
            .collect();
        Ok(Residual { fe, per_candidate, regions, products })
    }

    /// Number of vectors of candidate `i`.
    pub fn n_vectors(&self, i: usize) -> usize {
        self.per_candidate[i].as_ref().map_or(0, |v| v.psi.ncols())
    }

    /// $K_{R_i}\psi_b$ (memoised).
    fn product(&self, i: usize, b: usize) -> Result<std::sync::Arc<Product>, String> {
        if let Some(p) = self.products.lock().map_err(|e| e.to_string())?.get(&(i, b)) {
            return Ok(p.clone());
        }
        let fe = self.fe;
        let region = self.regions[i].as_ref().ok_or("not a stiffness candidate")?;
        let v = self.per_candidate[b].as_ref().ok_or("candidate without vectors")?;
        let (dofs, rows) = region_times(&fe.model, region, v.global.as_ref())?;
        let shapes = &fe.modes.shapes;
        let n0 = shapes.ncols();
        let modal = Mat::<f64>::from_fn(n0, rows.ncols(), |r, c| {
            dofs.iter().enumerate().map(|(k, &g)| shapes[(g, r)] * rows[(k, c)]).sum()
        });
        let p = std::sync::Arc::new(Product { dofs, rows, modal });
        self.products.lock().map_err(|e| e.to_string())?.insert((i, b), p.clone());
        Ok(p)
    }

    /// The stiffness perturbation $B_K$ of stiffness candidate `i` in the basis of the
    /// nominal modes and the pseudo-modes `a` (`None`: the nominal basis alone), given its
    /// projection on the nominal modes `nominal` ($\Phi^TK_R\Phi$).
    ///
    /// # Errors
    /// A message when an element matrix cannot be formed.
    pub fn stiffness_in(&self, i: usize, nominal: &Mat<f64>, a: &Augmentation) -> Result<Mat<f64>, String> {
        let n0 = nominal.nrows();
        let k = a.eigenvalues.len();
        let n = n0 + k;
        let mut out = Mat::<f64>::zeros(n, n);
        for r in 0..n0 {
            for c in 0..n0 {
                out[(r, c)] = nominal[(r, c)];
            }
        }
        let t = &a.combination;
        // Φᵀ K_R W and Wᵀ K_R W, W = Σ_b ψ_b T_b.
        let mut cross = Mat::<f64>::zeros(n0, k);
        let mut inner = Mat::<f64>::zeros(k, k);
        for &(b, rb) in &a.parts {
            let qb = self.n_vectors(b);
            let tb = t.subrows(rb, qb);
            let p = self.product(i, b)?;
            cross += &p.modal * tb;
            for &(c, rc) in &a.parts {
                let vc = self.per_candidate[c].as_ref().ok_or("candidate without vectors")?;
                let qc = vc.psi.ncols();
                let g = Mat::<f64>::from_fn(qc, qb, |x, y| {
                    p.dofs.iter().enumerate().map(|(kk, &d)| vc.global[(d, x)] * p.rows[(kk, y)]).sum()
                });
                inner += t.subrows(rc, qc).transpose() * &g * tb;
            }
        }
        for r in 0..n0 {
            for c in 0..k {
                out[(r, n0 + c)] = cross[(r, c)];
                out[(n0 + c, r)] = cross[(r, c)];
            }
        }
        for r in 0..k {
            for c in 0..k {
                out[(n0 + r, n0 + c)] = 0.5 * (inner[(r, c)] + inner[(c, r)]);
            }
        }
        Ok(out)
    }

    /// The pseudo-modes of the candidates `set` (indices), `None` when none of them has
    /// residual vectors.
    pub fn augment(&self, set: &[usize]) -> Option<Augmentation> {
        let with: Vec<usize> = set.iter().copied().filter(|&i| self.per_candidate[i].is_some()).collect();
        let parts: Vec<&Vectors> = with.iter().filter_map(|&i| self.per_candidate[i].as_ref()).collect();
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
        let mut first = 0;
        let offsets = with
            .iter()
            .map(|&i| {
                let at = first;
                first += self.n_vectors(i);
                (i, at)
            })
            .collect();
        Some(Augmentation { eigenvalues: mu, shapes, parts: offsets, combination: t })
    }
}

/// The `concentrated_mass` candidate at analysis grid `g` (deck id `id`), for the tests.
#[cfg(test)]
fn point_mass_candidate(id: u32, g: usize, reference: f64) -> crate::correlate::changes::Candidate {
    use crate::correlate::changes::{Basis, Candidate, LIBRARY, Law};
    Candidate {
        change: LIBRARY[2],
        place: format!("grid {id}"),
        ids: vec![id],
        mass_ids: Vec::new(),
        basis: Basis::PointMass { grid: g },
        law: Law::Linear,
        bounds: [0.0, 10.0],
        prior_sd: 1.0,
        reference,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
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
        let candidate = point_mass_candidate(id, g, 60.0 / wtmass);
        let fe = FeModel { model, system, modes, source: "solved" };
        let lambda = fe.modes.eigenvalues_rad2_s2.clone();
        let n0 = lambda.len();
        let modal = reduced(&lambda, &[&perturbation(&candidate, None, fe.modes.shapes.as_ref(), wtmass)], &[1.0], &[])
            .unwrap()
            .eigenvalues;
        let residual = Residual::new(&fe, std::slice::from_ref(&candidate), &[]).unwrap();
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

#[cfg(test)]
mod local_change_tests {
    use super::Residual;
    use crate::correlate::changes::{Basis, Candidate, LIBRARY, Law};
    use crate::correlate::energy::project;
    use crate::correlate::fe_modes::FeModel;
    use crate::correlate::regions::{Region, RegionKind};
    use crate::correlate::updating::{Perturbation, perturbation_in, reduced};
    use crate::fem::model::ElementKind;
    use crate::fem::{ModeRequest, Model, Params, assemble, modes_of, resolve};

    fn scale_element(kind: &mut ElementKind, s: f64) {
        match kind {
            // The moduli, not the area (which carries the rod's mass).
            ElementKind::Rod { material, .. } => {
                material.youngs_pa *= s;
                material.shear_pa *= s;
            }
            ElementKind::Quad4 { section } | ElementKind::Tria3 { section } => {
                for m in [&mut section.membrane, &mut section.coupling, &mut section.bending].into_iter().flatten() {
                    m.iter_mut().flatten().for_each(|v| *v *= s);
                }
                if let Some(h) = &mut section.shear {
                    h.iter_mut().flatten().for_each(|v| *v *= s);
                }
                section.drilling_shear_pa *= s;
            }
            _ => panic!("not scaled"),
        }
    }

    fn hz(l: f64) -> f64 {
        l.max(0.0).sqrt() / std::f64::consts::TAU
    }

    /// The blind test's 2 000-grid example deck (text, deck, model, system) and its modes to
    /// 75 Hz, the updating basis.
    fn example_deck_to_75_hz() -> (String, crate::nastran::Deck, Model, crate::fem::System, crate::fem::ModalResult) {
        let mut text = Vec::new();
        crate::example_airframe::write_example_airframe(2_000, &mut text).unwrap();
        let text = String::from_utf8(text).unwrap();
        let deck = crate::nastran::parse_deck_str(&text, "ex.bdf").unwrap();
        let model = resolve(&deck, &Params::default()).unwrap();
        let system = assemble(&model).unwrap();
        let modes =
            modes_of(&model, &system, &ModeRequest::below_hz(75.0), &Default::default(), model.reference_point_m)
                .unwrap();
        (text, deck, model, system, modes)
    }

    /// The blind test's two local stiffness changes on its 2 000-grid example deck (CROD 13
    /// at 0.3 of its stiffness; the first boom bay's skin at 0.25), modes to 75 Hz (the
    /// updating basis): the reduced model on the nominal modes alone, at the true scale,
    /// leaves most of the frequency change unexplained, and prefers a scale of the whole boom
    /// skin (PSHELL 2) to the true bay. Augmented by the candidates' static correction vectors
    /// ($K^{-1}K_R\phi_r$ of the band's modes) the reduced model at the true scale is within a
    /// small share of the nominal error of the exact modes (a Rayleigh–Ritz model: none
    /// below them), and the bay at its true scale beats every scale of the skin.
    #[test]
    fn static_correction_vectors_capture_local_stiffness_changes() {
        let (_, deck, model, system, modes) = example_deck_to_75_hz();
        let lambda = modes.eigenvalues_rad2_s2.clone();
        let strut = model.elements.iter().position(|e| e.card == "CROD" && e.id == 13).unwrap();
        let pid2: Vec<usize> = (0..model.elements.len())
            .filter(|&k| deck.elements.get(&model.elements[k].id).and_then(|e| e.pid()) == Some(2))
            .collect();
        let joint: Vec<usize> = pid2
            .iter()
            .copied()
            .filter(|&k| {
                model.elements[k].grids.iter().all(|&g| {
                    let x = model.positions_m[g][0];
                    (6.5 - 1e-6..=7.05 + 1e-6).contains(&x)
                })
            })
            .collect();
        let region = |name: &str, elements: Vec<usize>| Region {
            name: name.into(),
            kind: RegionKind::Group { name: name.into() },
            elements,
            springs: false,
        };
        let regions = vec![region("strut", vec![strut]), region("joint", joint.clone()), region("skin", pid2)];
        let p = project(&model, &regions, modes.shapes.as_ref(), &lambda, &[]).unwrap();
        let band: Vec<usize> = (0..lambda.len()).filter(|&j| hz(lambda[j]) > 3.0 && hz(lambda[j]) < 30.0).collect();
        let candidates: Vec<Candidate> = regions
            .iter()
            .map(|r| Candidate {
                change: LIBRARY[0],
                place: r.name.clone(),
                ids: Vec::new(),
                mass_ids: Vec::new(),
                basis: Basis::RegionStiffness(r.clone()),
                law: Law::Linear,
                bounds: [-1.0, 10.0],
                prior_sd: 1.0,
                reference: 1.0,
            })
            .collect();
        let exact = |elements: &[usize], s: f64| {
            let mut m: Model = model.clone();
            for &k in elements {
                scale_element(&mut m.elements[k].kind, s);
            }
            let sys = assemble(&m).unwrap();
            modes_of(&m, &sys, &ModeRequest::below_hz(40.0), &Default::default(), m.reference_point_m)
                .unwrap()
                .eigenvalues_rad2_s2
        };
        let part = |r: usize| Perturbation {
            stiffness: Some(p.stiffness[r].clone()),
            mass: None,
            law: Law::Linear,
            bounds: [-1.0, 10.0],
            prior_sd: 1.0,
        };
        let exact_strut = exact(&[strut], 0.3);
        let exact_joint = exact(&joint, 0.25);
        let fe = FeModel { model, system, modes, source: "solved" };
        let residual = Residual::new(&fe, &candidates, &band).unwrap();
        // The strut's loads are its axial and torsional end loads: two vectors, not one per mode.
        assert_eq!(residual.n_vectors(0), 2);
        let augmented = |r: usize, g: f64| {
            let a = residual.augment(&[r]).unwrap();
            let b = residual.stiffness_in(r, &p.stiffness[r], &a).unwrap();
            let eig: Vec<f64> = lambda.iter().chain(&a.eigenvalues).copied().collect();
            let part = Perturbation { stiffness: Some(b), ..part(r) };
            reduced(&eig, &[&part], &[g], &[]).unwrap().eigenvalues
        };
        let rms = |red: &[f64], ex: &[f64]| {
            let e: f64 = band.iter().map(|&j| ((hz(red[j]) - hz(ex[j])) / hz(ex[j])).powi(2)).sum();
            (e / band.len() as f64).sqrt()
        };
        for (name, r, ex, s) in [("strut", 0, &exact_strut, 0.3), ("joint", 1, &exact_joint, 0.25)] {
            let nominal = rms(&lambda, ex);
            let modal = rms(&reduced(&lambda, &[&part(r)], &[s - 1.0], &[]).unwrap().eigenvalues, ex);
            let aug = augmented(r, s - 1.0);
            let e_aug = rms(&aug, ex);
            eprintln!(
                "{name} x {s}: frequency RMS error nominal {nominal:.2e}, modal-only {modal:.2e}, augmented {e_aug:.2e}"
            );
            for &j in &band {
                assert!(
                    hz(aug[j]) >= hz(ex[j]) * (1.0 - 1e-6),
                    "{name} mode {j}: {} below the exact {}",
                    hz(aug[j]),
                    hz(ex[j])
                );
            }
            assert!(modal > 0.3 * nominal, "{name}: modal-only {modal:.2e} already fits (nominal {nominal:.2e})");
            assert!(e_aug < 0.03 * nominal, "{name}: augmented {e_aug:.2e}, nominal {nominal:.2e}");
        }
        // The bay at its true scale against the best scale of the skin, both augmented.
        let bay = rms(&augmented(1, -0.75), &exact_joint);
        let skin = [-0.1, -0.2, -0.26, -0.3, -0.4].map(|g| rms(&augmented(2, g), &exact_joint));
        eprintln!("joint: bay x 0.25 {bay:.2e}; skin x 0.9..0.6 {skin:?}");
        assert!(skin.iter().all(|&e| e > 3.0 * bay), "bay {bay:.2e}, skin {skin:?}");
    }

    /// The bench's missing mass: 60 kg at the top boom grid near x = 10 m of the 2 000-grid
    /// deck (grid 2591, on a longeron), basis modes to 75 Hz, the 15 modes of 3–30 Hz against
    /// the deck with the CONM2 solved in full. The reduced model of the grid's mass with its
    /// static correction vectors is the truth (half of the shift of modes 18–20 is the local
    /// deformation the modes alone miss); the boom longerons' mass (PBAR 15) × 1.9, which the
    /// bench named, is no stand-in for it solved in full either, and its modal-only reduced
    /// model is its full solve. So the reduced basis was not why the bench named the bars: the
    /// grid was never a candidate ([`super::super::changes`], `concentrated_mass` screening).
    #[test]
    fn boom_mass_reduced_against_full_solves() {
        let (text, deck, model, system, modes) = example_deck_to_75_hz();
        let lambda = modes.eigenvalues_rad2_s2.clone();
        let n0 = lambda.len();
        let g = (0..model.grid_ids.len())
            .filter(|&g| model.grid_ids[g] >= 1001 && (model.positions_m[g][0] - 10.0).abs() < 0.3)
            .max_by(|&a, &b| model.positions_m[a][2].total_cmp(&model.positions_m[b][2]))
            .unwrap();
        let id = model.grid_ids[g];
        let solve = |m: &Model| {
            let sys = assemble(m).unwrap();
            modes_of(m, &sys, &ModeRequest::below_hz(40.0), &Default::default(), m.reference_point_m)
                .unwrap()
                .eigenvalues_rad2_s2
        };
        let truth_text = text.replacen("ENDDATA", &format!("CONM2   90001   {id:<8}        60.\nENDDATA"), 1);
        let truth = solve(
            &resolve(&crate::nastran::parse_deck_str(&truth_text, "t.bdf").unwrap(), &Params::default()).unwrap(),
        );
        let pid15: Vec<usize> = (0..model.elements.len())
            .filter(|&k| deck.elements.get(&model.elements[k].id).and_then(|e| e.pid()) == Some(15))
            .collect();
        let mut heavy = model.clone();
        for &k in &pid15 {
            if let ElementKind::Beam { material, .. } = &mut heavy.elements[k].kind {
                material.density_kg_m3 *= 1.9;
            }
        }
        let bars = solve(&heavy);
        let wtmass = model.wtmass;
        let candidate = super::point_mass_candidate(id, g, 1.0 / wtmass);
        let region = Region {
            name: "PBAR 15".into(),
            kind: RegionKind::Group { name: "b".into() },
            elements: pid15.clone(),
            springs: false,
        };
        let p = project(&model, std::slice::from_ref(&region), modes.shapes.as_ref(), &lambda, &[]).unwrap();
        let fe = FeModel { model, system, modes, source: "solved" };
        let band: Vec<usize> = (0..n0).filter(|&j| hz(lambda[j]) > 3.0 && hz(lambda[j]) < 30.0).collect();
        let rms = |red: &[f64], ex: &[f64]| {
            let e: f64 = band.iter().map(|&j| ((hz(red[j]) - hz(ex[j])) / hz(ex[j])).powi(2)).sum();
            (e / band.len() as f64).sqrt()
        };
        let shapes = fe.modes.shapes.as_ref();
        let modal_part = perturbation_in(&candidate, None, n0, &|i, r| shapes[(i, r)], wtmass);
        let residual = Residual::new(&fe, std::slice::from_ref(&candidate), &[]).unwrap();
        let a = residual.augment(&[0]).unwrap();
        let shape = |i: usize, r: usize| if r < n0 { shapes[(i, r)] } else { a.shapes[(i, r - n0)] };
        let eig: Vec<f64> = lambda.iter().chain(&a.eigenvalues).copied().collect();
        let aug_part = perturbation_in(&candidate, None, eig.len(), &shape, wtmass);
        let bar_part = Perturbation {
            stiffness: None,
            mass: Some(p.mass[0].clone()),
            law: Law::Linear,
            bounds: [-1.0, 10.0],
            prior_sd: 1.0,
        };
        let cm_modal = |m: f64| reduced(&lambda, &[&modal_part], &[m], &[]).unwrap().eigenvalues;
        let cm_aug = |m: f64| reduced(&eig, &[&aug_part], &[m], &[]).unwrap().eigenvalues;
        let bar_modal = |s: f64| reduced(&lambda, &[&bar_part], &[s - 1.0], &[]).unwrap().eigenvalues;
        let nominal = rms(&lambda, &truth);
        let (modal60, aug60) = (rms(&cm_modal(60.0), &truth), rms(&cm_aug(60.0), &truth));
        let (bars_truth, bars_reduced) = (rms(&bars, &truth), rms(&bar_modal(1.9), &bars));
        eprintln!(
            "grid {id}, {} modes 3-30 Hz: nominal {nominal:.2e}; 60 kg modal-only {modal60:.2e}, augmented {aug60:.2e}; \
             PBAR 15 mass x 1.9 solved in full {bars_truth:.2e} from the truth, its reduced model {bars_reduced:.2e} from it",
            band.len()
        );
        // The point mass with its vectors is the truth (a Rayleigh–Ritz model of it).
        assert!(aug60 < 3e-6, "augmented {aug60:.2e}");
        assert!(modal60 > 0.1 * nominal, "modal-only {modal60:.2e} already fits (nominal {nominal:.2e})");
        // The bars' mass is no stand-in for it, and its reduced model is its full solve.
        assert!(bars_truth > 0.15 * nominal, "PBAR 15 x 1.9 {bars_truth:.2e}, nominal {nominal:.2e}");
        assert!(bars_reduced < 2e-5, "PBAR 15 x 1.9 reduced {bars_reduced:.2e}");
    }
}
