//! CPENTA (6 nodes): linear wedge, triangle G1–G3 and opposite triangle G4–G6.
//!
//! $N_a = L_a\,\tfrac12(1-\zeta)$, $N_{a+3} = L_a\,\tfrac12(1+\zeta)$ with area coordinates
//! $L = (1-\xi-\eta, \xi, \eta)$; 3-point (degree-2) triangle rule × 2-point Gauss in ζ for
//! stiffness and mass (see [`super::solid`]). No incompatible modes: like the linear
//! tetrahedron the wedge is stiff in bending; it is exact for uniform strain.

use super::solid::solid;
use super::{ElementMatrices, GeometryError, MassFormulation};
use crate::fem::material::Material;
use crate::numeric::vec3::Vec3;

fn shape(p: Vec3) -> (Vec<f64>, Vec<[f64; 3]>) {
    let l = [1.0 - p[0] - p[1], p[0], p[1]];
    let dl = [[-1.0, -1.0], [1.0, 0.0], [0.0, 1.0]];
    let (lo, hi) = (0.5 * (1.0 - p[2]), 0.5 * (1.0 + p[2]));
    let mut n = Vec::with_capacity(6);
    let mut dn = Vec::with_capacity(6);
    for (f, s) in [(lo, -0.5), (hi, 0.5)] {
        for a in 0..3 {
            n.push(l[a] * f);
            dn.push([dl[a][0] * f, dl[a][1] * f, l[a] * s]);
        }
    }
    (n, dn)
}

/// Stiffness and mass of a 6-node CPENTA (basic frame, 3 DOFs per node).
pub fn penta6(x: &[Vec3; 6], material: &Material, mass: MassFormulation) -> Result<ElementMatrices, GeometryError> {
    let g = 1.0 / 3f64.sqrt();
    let mut rule = Vec::with_capacity(6);
    for z in [-g, g] {
        for (a, b) in [(1.0 / 6.0, 1.0 / 6.0), (2.0 / 3.0, 1.0 / 6.0), (1.0 / 6.0, 2.0 / 3.0)] {
            rule.push(([a, b, z], 1.0 / 6.0));
        }
    }
    solid(x, shape, &rule, &rule, false, material, mass)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::element::solid::tests::*;

    #[test]
    fn patch() {
        let x = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.1, 0.0, 1.0], [1.1, 0.0, 1.0], [0.1, 2.0, 1.0]];
        for m in [MassFormulation::Lumped, MassFormulation::Consistent] {
            super::super::solid::tests::patch(&penta6(&x, &steel(), m).unwrap(), &x, 1.0);
        }
    }
}
