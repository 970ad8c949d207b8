//! Isotropic linear-elastic material (NASTRAN MAT1), resolved (E, G, ν completed by the
//! reader per the QRG blank-field table).
//!
//! Constitutive matrices (engineering shear strains):
//! - 3-D: Voigt order [εx, εy, εz, γxy, γyz, γzx],
//!   $D = \frac{E}{(1+\nu)(1-2\nu)}\begin{bmatrix}1-\nu&\nu&\nu\\\nu&1-\nu&\nu\\\nu&\nu&1-\nu\end{bmatrix} \oplus G I_3$
//! - plane stress: [εx, εy, γxy], $D = \frac{E}{1-\nu^2}\begin{bmatrix}1&\nu&0\\\nu&1&0\\0&0&\frac{1-\nu}{2}\end{bmatrix}$,
//!   written with G for the shear term so that independent E, G (ν from both) stay consistent.

use crate::fem::dense::Mat;

/// Resolved isotropic material, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Young's modulus, Pa.
    pub youngs_pa: f64,
    /// Shear modulus, Pa.
    pub shear_pa: f64,
    /// Poisson's ratio.
    pub poisson_nd: f64,
    /// Mass density, kg/m³ (before WTMASS).
    pub density_kg_m3: f64,
}

impl Material {
    /// 6×6 isotropic elasticity matrix, Voigt order [εx, εy, εz, γxy, γyz, γzx].
    pub fn solid_d(&self) -> Mat {
        let (e, nu, g) = (self.youngs_pa, self.poisson_nd, self.shear_pa);
        let f = e / ((1.0 + nu) * (1.0 - 2.0 * nu));
        let mut d = Mat::zeros(6, 6);
        for i in 0..3 {
            for j in 0..3 {
                d[(i, j)] = if i == j { f * (1.0 - nu) } else { f * nu };
            }
            d[(3 + i, 3 + i)] = g;
        }
        d
    }

    /// 3×3 plane-stress matrix times `thickness` (i.e. per unit area), [εx, εy, γxy].
    pub fn plane_stress_d(&self, factor: f64) -> Mat {
        let (e, nu, g) = (self.youngs_pa, self.poisson_nd, self.shear_pa);
        let f = factor * e / (1.0 - nu * nu);
        Mat::from_rows(&[&[f, f * nu, 0.0], &[f * nu, f, 0.0], &[0.0, 0.0, factor * g]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plane_stress_is_the_condensed_solid_law() {
        // σz = 0 in the 3-D law reproduces the plane-stress matrix.
        let m = Material { youngs_pa: 70e9, shear_pa: 70e9 / 2.6, poisson_nd: 0.3, density_kg_m3: 0.0 };
        let d = m.solid_d();
        let ps = m.plane_stress_d(1.0);
        for (i, j) in [(0, 0), (0, 1), (1, 1)] {
            let condensed = d[(i, j)] - d[(i, 2)] * d[(2, j)] / d[(2, 2)];
            assert!((condensed - ps[(i, j)]).abs() < 1e-6 * ps[(0, 0)]);
        }
        assert!((ps[(2, 2)] - d[(3, 3)]).abs() < 1e-6);
    }
}
