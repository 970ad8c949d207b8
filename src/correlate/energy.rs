//! Region stiffness and mass matrices projected on the FE modes, and element strain
//! energies: the modal quantities that locate a mismatch and drive the updating.
//!
//! For region $R$ with stiffness $K_R = \sum_{e\in R}K_e$ and mass $M_R$ (element matrices in
//! the grids' displacement frames, on global DOFs, WTMASS applied) and the mass-normalised
//! modes $\Phi$ ($\Phi^TK\Phi = \Lambda$, $\Phi^TM\Phi = I$):
//!
//! $$ C_R = \Phi^TK_R\Phi,\qquad D_R = \Phi^TM_R\Phi. $$
//!
//! Their diagonals are the modal strain and kinetic energy fractions,
//! $\varepsilon_{Rr} = (C_R)_{rr}/\lambda_r$ and $\kappa_{Rr} = (D_R)_{rr}$, which are also the
//! relative eigenvalue sensitivities to a region scale: $\partial\lambda_r/\partial s = \phi_r^TK_R\phi_r$
//! for $K \to K + (s-1)K_R$, so $(\partial\lambda_r/\lambda_r)/\partial s = \varepsilon_{Rr}$, and
//! $-\kappa_{Rr}$ for mass. The off-diagonal terms give the eigenvector derivatives of the modal
//! method (Fox & Kapoor 1968): $\partial\phi_r = \sum_{s\ne r}\phi_s\,
//! \frac{\phi_s^T(\partial K-\lambda_r\partial M)\phi_r}{\lambda_r-\lambda_s} - \tfrac12(\phi_r^T\partial M\phi_r)\phi_r$.
//!
//! Element matrices are computed once, in parallel over chunks of elements; partial sums
//! are added in chunk order, so the result does not depend on the thread count.

use super::regions::Region;
use crate::fem::Model;
use crate::fem::assembly::element_matrices_cd;
use faer::Mat;
use rayon::prelude::*;

/// Projections of every region, and per-element strain energies of selected modes.
#[derive(Debug, Clone)]
pub struct Projections {
    /// $C_R$ per region (n_modes × n_modes).
    pub stiffness: Vec<Mat<f64>>,
    /// $D_R$ per region.
    pub mass: Vec<Mat<f64>>,
    /// Strain energy fraction of each element (index into `model.elements`) in each of the
    /// `tracked` modes: `element_strain[e][k]` (empty when no mode is tracked).
    pub element_strain: Vec<Vec<f64>>,
}

const CHUNK: usize = 1024;

/// Projects every region on the columns of `shapes` (global DOFs), with eigenvalues
/// `eigenvalues` (rad²/s²); element strain fractions for the modes `tracked`.
///
/// # Errors
/// A message when an element matrix cannot be formed (the model assembled, so this is a bug).
pub fn project(
    model: &Model,
    regions: &[Region],
    shapes: faer::MatRef<'_, f64>,
    eigenvalues: &[f64],
    tracked: &[usize],
) -> Result<Projections, String> {
    let n = shapes.ncols();
    let n_el = model.elements.len();
    // Which regions each element belongs to.
    let mut member: Vec<Vec<usize>> = vec![Vec::new(); n_el];
    for (r, region) in regions.iter().enumerate() {
        for &e in &region.elements {
            member[e].push(r);
        }
    }
    type Partial = (Vec<(usize, Mat<f64>, Mat<f64>)>, Vec<Vec<f64>>);
    let partials: Vec<Result<Partial, String>> = (0..n_el.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut acc: Vec<Option<(Mat<f64>, Mat<f64>)>> = vec![None; regions.len()];
            let mut strain = Vec::new();
            for e in c * CHUNK..((c + 1) * CHUNK).min(n_el) {
                if member[e].is_empty() && tracked.is_empty() {
                    continue;
                }
                let el = &model.elements[e];
                let em = element_matrices_cd(model, el).map_err(|err| err.to_string())?;
                let d = em.dofs_per_node;
                let dofs: Vec<usize> = el.grids.iter().flat_map(|&g| (0..d).map(move |k| 6 * g + k)).collect();
                let m = dofs.len();
                let phi = Mat::<f64>::from_fn(m, n, |i, j| shapes[(dofs[i], j)]);
                let k = Mat::<f64>::from_fn(m, m, |i, j| em.stiffness[(i, j)]);
                let mm = Mat::<f64>::from_fn(m, m, |i, j| em.mass[(i, j)] * model.wtmass);
                let kphi = &k * &phi;
                strain.push(
                    tracked
                        .iter()
                        .map(|&t| {
                            let se: f64 = (0..m).map(|i| phi[(i, t)] * kphi[(i, t)]).sum();
                            if eigenvalues[t] > 0.0 { se / eigenvalues[t] } else { 0.0 }
                        })
                        .collect(),
                );
                if member[e].is_empty() {
                    continue;
                }
                let c_e = phi.transpose() * &kphi;
                let d_e = phi.transpose() * (&mm * &phi);
                for &r in &member[e] {
                    match &mut acc[r] {
                        Some((cr, dr)) => {
                            *cr += &c_e;
                            *dr += &d_e;
                        }
                        slot => *slot = Some((c_e.clone(), d_e.clone())),
                    }
                }
            }
            Ok((acc.into_iter().enumerate().filter_map(|(r, v)| v.map(|(a, b)| (r, a, b))).collect(), strain))
        })
        .collect();
    let mut stiffness = vec![Mat::<f64>::zeros(n, n); regions.len()];
    let mut mass = vec![Mat::<f64>::zeros(n, n); regions.len()];
    let mut element_strain = Vec::with_capacity(n_el);
    for p in partials {
        let (sums, strain) = p?;
        for (r, c, d) in sums {
            stiffness[r] += c;
            mass[r] += d;
        }
        element_strain.extend(strain);
    }
    for (r, region) in regions.iter().enumerate() {
        if region.springs {
            for s in &model.springs {
                for (a, b, v) in s.entries() {
                    for i in 0..n {
                        let pa = shapes[(a, i)] * v;
                        for j in 0..n {
                            stiffness[r][(i, j)] += pa * shapes[(b, j)];
                        }
                    }
                }
            }
        }
    }
    Ok(Projections { stiffness, mass, element_strain })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::{Params, assemble, modes_of, resolve};

    /// On a 2 000-grid example airframe the strain fractions of the regions sum to 1 and
    /// the kinetic fractions to 1 for every elastic mode (the regions partition the model),
    /// and $C_R$, $D_R$ summed over regions are $\Lambda$ and $I$.
    #[test]
    fn region_projections_partition_the_modal_energies() {
        let mut text = Vec::new();
        crate::example_airframe::write_example_airframe(1_000, &mut text).unwrap();
        let deck = crate::nastran::parse_deck_str(std::str::from_utf8(&text).unwrap(), "ex.bdf").unwrap();
        let model = resolve(&deck, &Params::default()).unwrap();
        let system = assemble(&model).unwrap();
        let request = crate::fem::ModeRequest::below_hz(25.0);
        let m = modes_of(&model, &system, &request, &Default::default(), model.reference_point_m).unwrap();
        let regions = super::super::regions::regions(&deck, &model, &[]);
        let p = project(&model, &regions, m.shapes.as_ref(), &m.eigenvalues_rad2_s2, &[6, 7]).unwrap();
        let n = m.frequencies_hz.len();
        for i in 0..n {
            for j in 0..n {
                let c: f64 = p.stiffness.iter().map(|c| c[(i, j)]).sum();
                let d: f64 = p.mass.iter().map(|d| d[(i, j)]).sum();
                let (lc, ld) = (if i == j { m.eigenvalues_rad2_s2[i] } else { 0.0 }, if i == j { 1.0 } else { 0.0 });
                let scale = m.eigenvalues_rad2_s2[n - 1];
                assert!((c - lc).abs() < 1e-6 * scale, "C[{i}][{j}] = {c} vs {lc}");
                assert!((d - ld).abs() < 1e-8, "D[{i}][{j}] = {d} vs {ld}");
            }
        }
        let total: f64 = p.element_strain.iter().map(|s| s[0]).sum::<f64>()
            + regions
                .iter()
                .zip(&p.stiffness)
                .filter(|(r, _)| r.springs)
                .map(|(_, c)| c[(6, 6)] / m.eigenvalues_rad2_s2[6])
                .sum::<f64>();
        assert!((total - 1.0).abs() < 1e-6, "{total}");
    }
}
