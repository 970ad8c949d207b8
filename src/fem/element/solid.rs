//! Isoparametric solid kernel shared by CHEXA (8), CPENTA (6) and CTETRA (4).
//!
//! $u = \sum_a N_a(\xi) u_a$, $J_{ij} = \sum_a \partial N_a/\partial\xi_i\, x_{a,j}$,
//! $\nabla N = J^{-1}\nabla_\xi N$, strains $\varepsilon = B u$ in Voigt order
//! [εx, εy, εz, γxy, γyz, γzx], $K = \sum_g B^T D B\,|\det J|\,w_g$.
//! Optional incompatible modes (Wilson–Taylor) $P_k = 1 - \xi_k^2$ for each displacement
//! component, with derivatives from the centre Jacobian scaled by $\det J_0/\det J$ so that
//! $\int B_{inc}\,dV = 0$ (patch test), condensed statically: this removes the shear
//! locking of the trilinear hexahedron in bending.
//!
//! Either node orientation is accepted (det J of one sign at every integration point);
//! a change of sign inside the element is an error (inverted or badly distorted element).
//! Mass: $\int \rho N_a N_b\,dV$ (consistent, on each translation) or its row sums (lumped).

use super::{ElementMatrices, GeometryError, MassFormulation};
use crate::fem::dense::Mat;
use crate::fem::material::Material;
use crate::numeric::vec3::Vec3;

/// Shape functions and their natural derivatives at a point.
pub(crate) type ShapeFn = fn(Vec3) -> (Vec<f64>, Vec<[f64; 3]>);

/// An integration rule: natural points and weights.
pub(crate) type Rule = [(Vec3, f64)];

fn det3(j: &[[f64; 3]; 3]) -> f64 {
    j[0][0] * (j[1][1] * j[2][2] - j[1][2] * j[2][1]) - j[0][1] * (j[1][0] * j[2][2] - j[1][2] * j[2][0])
        + j[0][2] * (j[1][0] * j[2][1] - j[1][1] * j[2][0])
}

#[allow(clippy::needless_range_loop)]
fn inv3(j: &[[f64; 3]; 3], det: f64) -> [[f64; 3]; 3] {
    let mut inv = [[0.0; 3]; 3];
    for r in 0..3 {
        for c in 0..3 {
            let (r1, r2) = ((c + 1) % 3, (c + 2) % 3);
            let (c1, c2) = ((r + 1) % 3, (r + 2) % 3);
            inv[r][c] = (j[r1][c1] * j[r2][c2] - j[r1][c2] * j[r2][c1]) / det;
        }
    }
    inv
}

fn jacobian(x: &[Vec3], dn: &[[f64; 3]]) -> [[f64; 3]; 3] {
    let mut j = [[0.0; 3]; 3];
    for (xa, d) in x.iter().zip(dn) {
        for i in 0..3 {
            for k in 0..3 {
                j[i][k] += d[i] * xa[k];
            }
        }
    }
    j
}

/// Writes the strain columns of a scalar field with Cartesian gradient `g` acting on
/// displacement component `comp` into column `col` of `b`.
fn strain_columns(b: &mut Mat, col: usize, comp: usize, g: [f64; 3]) {
    match comp {
        0 => {
            b[(0, col)] = g[0];
            b[(3, col)] = g[1];
            b[(5, col)] = g[2];
        }
        1 => {
            b[(1, col)] = g[1];
            b[(3, col)] = g[0];
            b[(4, col)] = g[2];
        }
        _ => {
            b[(2, col)] = g[2];
            b[(4, col)] = g[1];
            b[(5, col)] = g[0];
        }
    }
}

/// Element matrices of an isoparametric solid with nodes `x` (basic).
pub(crate) fn solid(
    x: &[Vec3],
    shape: ShapeFn,
    stiffness_rule: &Rule,
    mass_rule: &Rule,
    incompatible_modes: bool,
    material: &Material,
    mass: MassFormulation,
) -> Result<ElementMatrices, GeometryError> {
    let n = x.len();
    let d = material.solid_d();
    let n_inc = if incompatible_modes { 9 } else { 0 };
    let ndof = 3 * n;
    let mut k = Mat::zeros(ndof + n_inc, ndof + n_inc);
    let size: f64 =
        x.iter().skip(1).map(|p| crate::numeric::vec3::norm(crate::numeric::vec3::sub(*p, x[0]))).fold(0.0, f64::max);
    let tiny = 1e-12 * size.powi(3);
    let (_, dn0) = shape([0.0; 3]);
    let j0 = jacobian(x, &dn0);
    let det0 = det3(&j0);
    let mut sign = 0.0;
    let mut check = |det: f64| -> Result<(), GeometryError> {
        if !(det.abs() > tiny) {
            return Err(GeometryError::Degenerate("zero volume"));
        }
        if sign == 0.0 {
            sign = det.signum();
        } else if det.signum() != sign {
            return Err(GeometryError::NegativeJacobian(det * sign));
        }
        Ok(())
    };
    if incompatible_modes {
        check(det0)?;
    }
    let j0inv = if incompatible_modes { inv3(&j0, det0) } else { [[0.0; 3]; 3] };
    for (p, w) in stiffness_rule {
        let (_, dn) = shape(*p);
        let j = jacobian(x, &dn);
        let det = det3(&j);
        check(det)?;
        let jinv = inv3(&j, det);
        let mut b = Mat::zeros(6, ndof + n_inc);
        for (a, g_nat) in dn.iter().enumerate() {
            let g = [0, 1, 2].map(|r| (0..3).map(|c| jinv[r][c] * g_nat[c]).sum::<f64>());
            for comp in 0..3 {
                strain_columns(&mut b, 3 * a + comp, comp, g);
            }
        }
        if incompatible_modes {
            let s = det0 / det;
            for kk in 0..3 {
                let dp = -2.0 * p[kk] * s; // ∂P_k/∂ξ_k
                let g = [j0inv[0][kk] * dp, j0inv[1][kk] * dp, j0inv[2][kk] * dp];
                for comp in 0..3 {
                    strain_columns(&mut b, ndof + 3 * kk + comp, comp, g);
                }
            }
        }
        k.add_btdb(&b, &d, det.abs() * w);
    }
    let k = if incompatible_modes { k.condense_trailing(n_inc) } else { k.symmetrized() };
    let mut nn = Mat::zeros(n, n);
    for (p, w) in mass_rule {
        let (nv, dn) = shape(*p);
        let det = det3(&jacobian(x, &dn));
        check(det)?;
        nn.add_outer(&nv, &nv, material.density_kg_m3 * det.abs() * w);
    }
    if mass == MassFormulation::Lumped {
        nn = nn.row_sum_lumped();
    }
    let mut m = Mat::zeros(ndof, ndof);
    for a in 0..n {
        for b in 0..n {
            for c in 0..3 {
                m[(3 * a + c, 3 * b + c)] = nn[(a, b)];
            }
        }
    }
    Ok(ElementMatrices { dofs_per_node: 3, stiffness: k, mass: m })
}

#[cfg(test)]
pub(crate) mod tests {
    use crate::fem::element::ElementMatrices;
    use crate::fem::element::test_util::*;
    use crate::fem::material::Material;
    use crate::numeric::vec3::Vec3;

    pub fn steel() -> Material {
        Material { youngs_pa: 200e9, shear_pa: 200e9 / 2.6, poisson_nd: 0.3, density_kg_m3: 7800.0 }
    }

    /// Checks rigid-body modes and exactness for a uniform strain field u = E x.
    pub fn patch(el: &ElementMatrices, x: &[Vec3], volume: f64) {
        assert_rigid_free(&el.stiffness, x, 3);
        // εx = 1e-3 uniaxial with lateral contraction (σx only): energy = ½ E ε² V.
        let (e, nu) = (steel().youngs_pa, steel().poisson_nd);
        let eps = 1e-3;
        let u: Vec<f64> = x.iter().flat_map(|p| [eps * p[0], -nu * eps * p[1], -nu * eps * p[2]]).collect();
        let expect = 0.5 * e * eps * eps * volume;
        let got = energy(&el.stiffness, &u);
        assert!((got - expect).abs() < 1e-8 * expect, "{got} vs {expect}");
        for k in 0..3 {
            assert!((rigid_mass(&el.mass, x, 3, k) - 7800.0 * volume).abs() < 1e-9 * 7800.0 * volume);
        }
    }
}
