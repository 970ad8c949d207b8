//! CTETRA (4 nodes): linear (constant-strain) tetrahedron.
//!
//! $N = (1-\xi-\eta-\zeta, \xi, \eta, \zeta)$, one-point stiffness (exact: B is constant),
//! 4-point degree-2 rule for the consistent mass ($\rho V/20\,(1+\delta_{ab})$); lumped
//! $\rho V/4$ per corner. Stiff in bending: meshes need refinement (or CHEXA) for bending
//! modes; exact for uniform strain. See [`super::solid`].

use super::solid::solid;
use super::{ElementMatrices, GeometryError, MassFormulation};
use crate::fem::material::Material;
use crate::numeric::vec3::Vec3;

fn shape(p: Vec3) -> (Vec<f64>, Vec<[f64; 3]>) {
    (
        vec![1.0 - p[0] - p[1] - p[2], p[0], p[1], p[2]],
        vec![[-1.0, -1.0, -1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    )
}

/// Stiffness and mass of a 4-node CTETRA (basic frame, 3 DOFs per node).
pub fn tetra4(x: &[Vec3; 4], material: &Material, mass: MassFormulation) -> Result<ElementMatrices, GeometryError> {
    let (a, b) = (0.585_410_196_624_968_5, 0.138_196_601_125_010_5);
    let mass_rule =
        [([b, b, b], 1.0 / 24.0), ([a, b, b], 1.0 / 24.0), ([b, a, b], 1.0 / 24.0), ([b, b, a], 1.0 / 24.0)];
    solid(x, shape, &[([0.25; 3], 1.0 / 6.0)], &mass_rule, false, material, mass)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::element::solid::tests::*;

    #[test]
    fn patch_and_mass() {
        let x = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.2, 0.1, 3.0]];
        let el = tetra4(&x, &steel(), MassFormulation::Consistent).unwrap();
        super::super::solid::tests::patch(&el, &x, 1.0);
        let v = 1.0;
        assert!((el.mass[(0, 0)] - 7800.0 * v / 10.0).abs() < 1e-9);
        assert!((el.mass[(0, 3)] - 7800.0 * v / 20.0).abs() < 1e-9);
        let flat = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [1.0, 2.0, 0.0]];
        assert!(tetra4(&flat, &steel(), MassFormulation::Lumped).is_err());
    }
}
