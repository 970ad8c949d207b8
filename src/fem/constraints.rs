//! Constraints: SPC/PS removal, RBE2 and RBE3 elimination → the map from every grid DOF
//! to the independent ("n-set") DOFs, $u_g = T\,u_n$.
//!
//! **SPC / GRID PS**: the DOF is zero and removed.
//!
//! **RBE2** (rigid link, exact): for dependent grid m of independent grid n, in basic,
//! $u_m = u_n + \theta_n \times (x_m - x_n)$, $\theta_m = \theta_n$, i.e.
//! $\begin{bmatrix}u_m\\\theta_m\end{bmatrix} = \begin{bmatrix}I & -\[r\]_\times\\ 0 & I\end{bmatrix}\begin{bmatrix}u_n\\\theta_n\end{bmatrix}$,
//! $r = x_m - x_n$; in the CD frames $G_{cd} = B_m^T G B_n$, $B = \mathrm{diag}(T, T)$. The
//! components CM of m are replaced by rows of $G_{cd}$ (eliminated exactly, not penalised).
//!
//! **RBE3** (interpolation, MSC QRG): the reference grid's motion is the weighted
//! least-squares rigid fit of the weighted grids. For each independent grid i and each of
//! its components c (in its CD frame), the rigid motion of the reference predicts
//! $s_{ic}^T q$ with $q = [u_{ref}; \theta_{ref}]$ in basic and $s_{ic}^T$ the row c of
//! $B_i^T \begin{bmatrix}I&-\[r_i\]_\times\\0&I\end{bmatrix}$, $r_i = x_i - x_{ref}$. Minimising
//! $\sum w_{ic}(s_{ic}^T q - u_{ic})^2$ gives $q = A^{+} \sum w_{ic} s_{ic} u_{ic}$,
//! $A = \sum w_{ic} s_{ic} s_{ic}^T$, with $w_{ic} = \text{WT}$ for translations and
//! $\text{WT}\,L_c^2$ for rotations, $L_c$ = mean distance of the independent grids from the
//! reference (MSC's scaling that makes the weights dimensionally consistent). The REFC
//! components of $B_{ref}^T q$ become dependent. The element transmits no stiffness: a load
//! on the reference is distributed to the grids in proportion to the weights (forces and
//! moments balanced). $A^+$ is a pseudo-inverse (in length-scaled variables); if a
//! requested REFC component lies along a null direction of $A$ (collinear grids, too few
//! components) the RBE3 is an error, as in NASTRAN.
//!
//! **MPC / general RBAR equations** ([`crate::fem::model::Equation`]): the dependent DOF is
//! replaced by its combination, $u_d = \sum_j c_j u_j$, exactly like an RBE2 row.
//!
//! Chains (a dependent DOF of one element being an independent DOF of another) are
//! substituted recursively; a DOF dependent twice, SPC'd and dependent, or a cycle, is an error.

use crate::fem::dense::Mat;
use crate::fem::error::{Error, Result};
use crate::fem::model::{Model, RigidElement};
use crate::numeric::vec3::{Mat3, Vec3, norm, skew, sub};

/// Map from global DOFs (grid × 6 + component, CD frame) to reduced DOFs: each global DOF
/// is a linear combination (possibly empty = constrained) of reduced DOFs.
#[derive(Debug, Clone, PartialEq)]
pub struct DofMap {
    offsets: Vec<u32>,
    terms: Vec<(u32, f64)>,
    /// Reduced index → global DOF.
    reduced_to_global: Vec<usize>,
}

impl DofMap {
    /// `(reduced index, coefficient)` terms of global DOF `g`.
    #[inline]
    pub fn terms(&self, g: usize) -> &[(u32, f64)] {
        &self.terms[self.offsets[g] as usize..self.offsets[g + 1] as usize]
    }

    /// Number of reduced DOFs.
    pub fn n_reduced(&self) -> usize {
        self.reduced_to_global.len()
    }

    /// Number of global DOFs (6 per grid).
    pub fn n_global(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Global DOF of each reduced DOF.
    pub fn reduced_to_global(&self) -> &[usize] {
        &self.reduced_to_global
    }

    /// Builds the map from per-global-DOF expressions over global *free* DOFs.
    fn from_expressions(exprs: &[Expr], n_global: usize) -> Self {
        let mut reduced_index = vec![u32::MAX; n_global];
        let mut reduced_to_global = Vec::new();
        for (g, e) in exprs.iter().enumerate() {
            if matches!(e, Expr::Free) {
                reduced_index[g] = reduced_to_global.len() as u32;
                reduced_to_global.push(g);
            }
        }
        let mut offsets = Vec::with_capacity(n_global + 1);
        let mut terms = Vec::with_capacity(n_global);
        offsets.push(0);
        for (g, e) in exprs.iter().enumerate() {
            match e {
                Expr::Free => terms.push((reduced_index[g], 1.0)),
                Expr::Fixed => {}
                Expr::Combination(c) => terms.extend(c.iter().map(|&(j, v)| (reduced_index[j], v))),
            }
            offsets.push(terms.len() as u32);
        }
        DofMap { offsets, terms, reduced_to_global }
    }

    /// Removes further reduced DOFs (`remove[r]` true), renumbering the rest.
    pub fn without(&self, remove: &[bool]) -> DofMap {
        let mut new_index = vec![u32::MAX; self.n_reduced()];
        let mut reduced_to_global = Vec::new();
        for (r, &g) in self.reduced_to_global.iter().enumerate() {
            if !remove[r] {
                new_index[r] = reduced_to_global.len() as u32;
                reduced_to_global.push(g);
            }
        }
        let mut offsets = Vec::with_capacity(self.offsets.len());
        let mut terms = Vec::with_capacity(self.terms.len());
        offsets.push(0);
        for g in 0..self.n_global() {
            terms.extend(
                self.terms(g).iter().filter(|(r, _)| !remove[*r as usize]).map(|&(r, v)| (new_index[r as usize], v)),
            );
            offsets.push(terms.len() as u32);
        }
        DofMap { offsets, terms, reduced_to_global }
    }

    /// Expands a reduced vector to all global DOFs (zeros where constrained).
    pub fn expand(&self, reduced: &[f64]) -> Vec<f64> {
        (0..self.n_global()).map(|g| self.terms(g).iter().map(|&(r, c)| c * reduced[r as usize]).sum()).collect()
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Expr {
    Free,
    Fixed,
    /// Combination of other global DOFs (before substitution) or of free ones (after).
    Combination(Vec<(usize, f64)>),
}

/// Who made a DOF dependent (for error messages).
#[derive(Clone, Copy)]
struct Owner {
    card: &'static str,
    id: u32,
    loc: crate::nastran::Loc,
}

/// 6×6 block-diagonal CD transform of a grid: `B = diag(T, T)`.
pub(crate) fn block(t: &Mat3) -> Mat {
    let mut b = Mat::zeros(6, 6);
    for i in 0..3 {
        for j in 0..3 {
            b[(i, j)] = t[i][j];
            b[(3 + i, 3 + j)] = t[i][j];
        }
    }
    b
}

/// Rigid-link matrix `[[I, −[r]×], [0, I]]`.
pub(crate) fn rigid_link(r: Vec3) -> Mat {
    let mut g = Mat::identity(6);
    let s = skew(r);
    for i in 0..3 {
        for j in 0..3 {
            g[(i, 3 + j)] = -s[i][j];
        }
    }
    g
}

/// Builds the DOF map of a model: SPCs removed, RBE2/RBE3 dependents eliminated.
pub fn dof_map(model: &Model) -> Result<DofMap> {
    let n_global = 6 * model.n_grids();
    let mut exprs = vec![Expr::Free; n_global];
    let mut owner: Vec<Option<Owner>> = vec![None; n_global];
    for &g in &model.spc_dofs {
        exprs[g] = Expr::Fixed;
    }
    let err = |o: Owner, g: usize, problem: &str| Error::Constraint {
        card: o.card,
        id: o.id,
        at: model.describe(o.loc),
        grid: model.grid_ids[g / 6],
        component: (g % 6) as u8 + 1,
        problem: problem.into(),
    };
    let mut set_dependent = |g: usize, o: Owner, combo: Vec<(usize, f64)>, exprs: &mut Vec<Expr>| -> Result<()> {
        if let Some(prev) = owner[g] {
            return Err(err(o, g, &format!("is already dependent in {} {}", prev.card, prev.id)));
        }
        if matches!(exprs[g], Expr::Fixed) {
            return Err(err(o, g, "is both constrained by SPC/PS and dependent"));
        }
        owner[g] = Some(o);
        exprs[g] = Expr::Combination(combo);
        Ok(())
    };
    for rigid in &model.rigids {
        match rigid {
            RigidElement::Rbe2 { id, loc, independent, components, dependent } => {
                let o = Owner { card: "RBE2", id: *id, loc: *loc };
                let n = *independent;
                let bn = block(&model.displacement_frames[n]);
                for &m in dependent {
                    if m == n {
                        return Err(err(o, 6 * m, "is both the independent and a dependent grid"));
                    }
                    let r = sub(model.positions_m[m], model.positions_m[n]);
                    let g = block(&model.displacement_frames[m]).transpose().matmul(&rigid_link(r)).matmul(&bn);
                    for c in (0..6).filter(|c| components & (1 << c) != 0) {
                        let combo =
                            (0..6).filter(|&j| g[(c, j)].abs() > 1e-14).map(|j| (6 * n + j, g[(c, j)])).collect();
                        set_dependent(6 * m + c, o, combo, &mut exprs)?;
                    }
                }
            }
            RigidElement::Rbe3 { id, loc, reference, components, groups } => {
                let o = Owner { card: "RBE3", id: *id, loc: *loc };
                let rows = rbe3_rows(model, *id, *loc, *reference, *components, groups)?;
                for (c, combo) in rows {
                    set_dependent(6 * reference + c, o, combo, &mut exprs)?;
                }
            }
        }
    }
    for e in &model.equations {
        let o = Owner { card: e.card, id: e.id, loc: e.loc };
        if e.terms.iter().any(|t| t.0 == e.dependent) {
            return Err(err(o, e.dependent, "appears on both sides of its own equation"));
        }
        set_dependent(e.dependent, o, e.terms.clone(), &mut exprs)?;
    }
    // Substitute chains until every combination is over free DOFs.
    let mut state = vec![0u8; n_global]; // 0 = unvisited, 1 = in progress, 2 = done
    for g in 0..n_global {
        substitute(g, &mut exprs, &mut state, &owner, model)?;
    }
    Ok(DofMap::from_expressions(&exprs, n_global))
}

fn substitute(
    g: usize,
    exprs: &mut Vec<Expr>,
    state: &mut Vec<u8>,
    owner: &[Option<Owner>],
    model: &Model,
) -> Result<()> {
    if state[g] == 2 {
        return Ok(());
    }
    let Expr::Combination(combo) = exprs[g].clone() else {
        state[g] = 2;
        return Ok(());
    };
    if state[g] == 1 {
        let o = owner[g].ok_or_else(|| Error::Internal("dependent DOF without owner".into()))?;
        return Err(Error::Constraint {
            card: o.card,
            id: o.id,
            at: model.describe(o.loc),
            grid: model.grid_ids[g / 6],
            component: (g % 6) as u8 + 1,
            problem: "is part of a cycle of rigid elements".into(),
        });
    }
    state[g] = 1;
    let mut out: Vec<(usize, f64)> = Vec::with_capacity(combo.len());
    for (j, c) in combo {
        substitute(j, exprs, state, owner, model)?;
        match &exprs[j] {
            Expr::Free => out.push((j, c)),
            Expr::Fixed => {}
            Expr::Combination(inner) => out.extend(inner.iter().map(|&(k, v)| (k, c * v))),
        }
    }
    out.sort_unstable_by_key(|t| t.0);
    let mut merged: Vec<(usize, f64)> = Vec::with_capacity(out.len());
    for (k, v) in out {
        match merged.last_mut() {
            Some(last) if last.0 == k => last.1 += v,
            _ => merged.push((k, v)),
        }
    }
    exprs[g] = Expr::Combination(merged);
    state[g] = 2;
    Ok(())
}

/// (dependent component, combination of independent global DOFs) pairs.
type DependentRows = Vec<(usize, Vec<(usize, f64)>)>;

/// Dependent rows of an RBE3: for each REFC component c, the combination of independent
/// global DOFs (see the module docs).
fn rbe3_rows(
    model: &Model,
    id: u32,
    loc: crate::nastran::Loc,
    reference: usize,
    components: u8,
    groups: &[(f64, u8, Vec<usize>)],
) -> Result<DependentRows> {
    let xr = model.positions_m[reference];
    let all: Vec<usize> = groups.iter().flat_map(|g| g.2.iter().copied()).collect();
    let lc = {
        let mean = all.iter().map(|&i| norm(sub(model.positions_m[i], xr))).sum::<f64>() / all.len().max(1) as f64;
        if mean > 0.0 { mean } else { 1.0 }
    };
    // Length-scaled reference variables q̂ = D⁻¹ q, D = diag(1,1,1,1/Lc,1/Lc,1/Lc).
    let d = [1.0, 1.0, 1.0, 1.0 / lc, 1.0 / lc, 1.0 / lc];
    // rows: (global DOF, weight, ŝ row over q̂)
    let mut rows: Vec<(usize, f64, [f64; 6])> = Vec::new();
    for (wt, comps, grids) in groups {
        for &i in grids {
            if i == reference {
                return Err(Error::Constraint {
                    card: "RBE3",
                    id,
                    at: model.describe(loc),
                    grid: model.grid_ids[i],
                    component: 1,
                    problem: "is both the reference and a weighted grid".into(),
                });
            }
            let s = block(&model.displacement_frames[i]).transpose().matmul(&rigid_link(sub(model.positions_m[i], xr)));
            for c in (0..6).filter(|c| comps & (1 << c) != 0) {
                let w = if c < 3 { *wt } else { wt * lc * lc };
                let row = std::array::from_fn(|k| s[(c, k)] * d[k]);
                rows.push((6 * i + c, w, row));
            }
        }
    }
    let mut a = Mat::zeros(6, 6);
    for (_, w, r) in &rows {
        a.add_outer(r, r, *w);
    }
    // Pseudo-inverse of Â and its null space.
    let (values, vectors) = a.sym_eigen();
    let vmax = values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let tol = 1e-10 * vmax;
    let bref_t = block(&model.displacement_frames[reference]).transpose();
    let mut pinv = Mat::zeros(6, 6);
    let mut null = Vec::new();
    for k in 0..6 {
        let v: [f64; 6] = std::array::from_fn(|i| vectors[(i, k)]);
        if values[k] > tol && vmax > 0.0 {
            pinv.add_outer(&v, &v, 1.0 / values[k]);
        } else {
            null.push(v);
        }
    }
    // Dependent component c of the reference, in its CD frame: row c of B_refᵀ D Â⁺.
    let mut out = Vec::new();
    for c in (0..6).filter(|c| components & (1 << c) != 0) {
        let e: [f64; 6] = std::array::from_fn(|k| bref_t[(c, k)] * d[k]);
        let scale = if c < 3 { 1.0 } else { lc };
        if null.iter().any(|v| (e.iter().zip(v).map(|(a, b)| a * b).sum::<f64>() * scale).abs() > 1e-6) || vmax == 0.0 {
            return Err(Error::Rbe3Singular { id, at: model.describe(loc) });
        }
        let coeff_q = pinv.transpose().mul_vec(&e); // eᵀ Â⁺ as a column
        let combo = rows
            .iter()
            .map(|(g, w, r)| (*g, w * r.iter().zip(&coeff_q).map(|(a, b)| a * b).sum::<f64>()))
            .filter(|(_, v)| v.abs() > 1e-14)
            .collect();
        out.push((c, combo));
    }
    Ok(out)
}
