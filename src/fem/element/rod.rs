//! CROD / CONROD: two-node rod with axial and torsional stiffness.
//!
//! Formulation: linear axial displacement and twist along the unit axis
//! $e = (x_B - x_A)/L$, giving
//! $K = \frac{EA}{L}\begin{bmatrix}ee^T & -ee^T\\ -ee^T & ee^T\end{bmatrix}$ on the translations and
//! $\frac{GJ}{L}$ the same on the rotations (J = torsional constant from PROD/CONROD).
//! DOFs: 6 per node (T1–T3, R1–R3) in basic; the rod has no bending stiffness, so a grid
//! joined only by rods has singular rotations (removed by AUTOSPC, as in NASTRAN).
//!
//! Mass, with $m = (\rho A + \text{NSM})L$, translational only (NASTRAN's rod has no
//! torsional inertia): lumped $m/2$ on each translation; consistent
//! $\frac{m}{6}\begin{bmatrix}2&1\\1&2\end{bmatrix} \otimes I_3$ (NASTRAN's coupled rod mass
//! couples the lateral translations as well).
//!
//! Assumptions: small strains, constant section, no offsets.

use super::{ElementMatrices, GeometryError, MassFormulation};
use crate::fem::dense::Mat;
use crate::fem::material::Material;
use crate::numeric::vec3::{Vec3, norm, sub, unit};

/// Section of a rod: area (m²), torsional constant (m⁴), non-structural mass (kg/m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RodSection {
    /// Cross-section area A, m².
    pub area_m2: f64,
    /// Torsional constant J, m⁴.
    pub torsion_m4: f64,
    /// Non-structural mass per length, kg/m.
    pub nsm_kg_per_m: f64,
}

/// Stiffness and mass of a rod between `xa` and `xb` (basic, m).
pub fn rod(
    xa: Vec3,
    xb: Vec3,
    section: &RodSection,
    material: &Material,
    mass: MassFormulation,
) -> Result<ElementMatrices, GeometryError> {
    if section.area_m2 < 0.0 || section.torsion_m4 < 0.0 {
        return Err(GeometryError::InvalidProperty("negative area or torsion constant"));
    }
    let d = sub(xb, xa);
    let length = norm(d);
    let e = unit(d).filter(|_| length > 0.0).ok_or(GeometryError::ZeroLength)?;
    let ka = material.youngs_pa * section.area_m2 / length;
    let kt = material.shear_pa * section.torsion_m4 / length;
    let mut k = Mat::zeros(12, 12);
    for i in 0..3 {
        for j in 0..3 {
            let eij = e[i] * e[j];
            for (off, kk) in [(0, ka), (3, kt)] {
                k[(off + i, off + j)] += kk * eij;
                k[(6 + off + i, 6 + off + j)] += kk * eij;
                k[(off + i, 6 + off + j)] -= kk * eij;
                k[(6 + off + i, off + j)] -= kk * eij;
            }
        }
    }
    let m_total = (material.density_kg_m3 * section.area_m2 + section.nsm_kg_per_m) * length;
    let mut m = Mat::zeros(12, 12);
    for i in 0..3 {
        match mass {
            MassFormulation::Lumped => {
                m[(i, i)] = m_total / 2.0;
                m[(6 + i, 6 + i)] = m_total / 2.0;
            }
            MassFormulation::Consistent => {
                m[(i, i)] = m_total / 3.0;
                m[(6 + i, 6 + i)] = m_total / 3.0;
                m[(i, 6 + i)] = m_total / 6.0;
                m[(6 + i, i)] = m_total / 6.0;
            }
        }
    }
    Ok(ElementMatrices { dofs_per_node: 6, stiffness: k, mass: m })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::element::test_util::*;

    #[test]
    fn axial_stiffness_and_rigid_modes() {
        let mat = Material { youngs_pa: 70e9, shear_pa: 26e9, poisson_nd: 0.33, density_kg_m3: 2700.0 };
        let sec = RodSection { area_m2: 1e-4, torsion_m4: 2e-9, nsm_kg_per_m: 0.1 };
        let (xa, xb) = ([0.0, 0.0, 0.0], [0.3, 0.4, 0.0]);
        let el = rod(xa, xb, &sec, &mat, MassFormulation::Consistent).unwrap();
        assert_rigid_free(&el.stiffness, &[xa, xb], 6);
        // Stretch by δ along the axis: energy = ½ EA/L δ².
        let mut u = vec![0.0; 12];
        u[6] = 0.6e-3;
        u[7] = 0.8e-3;
        let expect = 0.5 * 70e9 * 1e-4 / 0.5 * 1e-6;
        assert!((energy(&el.stiffness, &u) - expect).abs() < 1e-9 * expect);
        let m = (2700.0 * 1e-4 + 0.1) * 0.5;
        assert!((rigid_mass(&el.mass, &[xa, xb], 6, 0) - m).abs() < 1e-12);
        assert_eq!(rod(xa, xa, &sec, &mat, MassFormulation::Lumped).unwrap_err(), GeometryError::ZeroLength);
    }
}
