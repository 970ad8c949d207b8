//! CHEXA (8 nodes): trilinear hexahedron with 9 Wilson–Taylor incompatible modes.
//!
//! Nodes G1–G4 on one face, G5–G8 on the opposite face (G5 opposite G1), natural
//! coordinates $(\mp1,\mp1,\mp1)$ in the usual order. Trilinear
//! $N_a = \tfrac18(1+\xi_a\xi)(1+\eta_a\eta)(1+\zeta_a\zeta)$; 2×2×2 Gauss for stiffness and
//! mass; the incompatible bubble modes $1-\xi^2, 1-\eta^2, 1-\zeta^2$ per component make
//! a rectangular element exact in pure bending, so a cantilever of a few hexas is not
//! shear-locked (see [`super::solid`] for the kernel). DOFs: T1–T3 per node (rotations of
//! grids joined only by solids are singular; AUTOSPC removes them).

use super::solid::{Rule, solid};
use super::{ElementMatrices, GeometryError, MassFormulation};
use crate::fem::material::Material;
use crate::numeric::vec3::Vec3;

const CORNERS: [[f64; 3]; 8] = [
    [-1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0],
    [1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0],
    [1.0, 1.0, 1.0],
    [-1.0, 1.0, 1.0],
];

fn shape(p: Vec3) -> (Vec<f64>, Vec<[f64; 3]>) {
    let mut n = Vec::with_capacity(8);
    let mut dn = Vec::with_capacity(8);
    for c in CORNERS {
        let f = [0, 1, 2].map(|i| 1.0 + c[i] * p[i]);
        n.push(0.125 * f[0] * f[1] * f[2]);
        dn.push([0.125 * c[0] * f[1] * f[2], 0.125 * c[1] * f[0] * f[2], 0.125 * c[2] * f[0] * f[1]]);
    }
    (n, dn)
}

fn gauss_2x2x2() -> Vec<(Vec3, f64)> {
    let g = 1.0 / 3f64.sqrt();
    CORNERS.iter().map(|c| ([c[0] * g, c[1] * g, c[2] * g], 1.0)).collect()
}

/// Stiffness and mass of an 8-node CHEXA (basic frame, 3 DOFs per node).
pub fn hexa8(x: &[Vec3; 8], material: &Material, mass: MassFormulation) -> Result<ElementMatrices, GeometryError> {
    let rule: Vec<(Vec3, f64)> = gauss_2x2x2();
    let rule: &Rule = &rule;
    solid(x, shape, rule, rule, true, material, mass)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::element::solid::tests::*;
    use crate::fem::element::test_util::energy;

    fn block(a: f64, b: f64, c: f64) -> [Vec3; 8] {
        CORNERS.map(|p| [(p[0] + 1.0) * a / 2.0, (p[1] + 1.0) * b / 2.0, (p[2] + 1.0) * c / 2.0])
    }

    #[test]
    fn patch_and_distortion() {
        let x = block(2.0, 1.0, 0.5);
        patch(&hexa8(&x, &steel(), MassFormulation::Consistent).unwrap(), &x, 1.0);
        // Skewed (parallelepiped) element: still exact for uniform strain.
        let mut xs = x;
        for p in xs.iter_mut() {
            p[0] += 0.3 * p[2] + 0.1 * p[1];
        }
        patch(&hexa8(&xs, &steel(), MassFormulation::Lumped).unwrap(), &xs, 1.0);
        // Reversed orientation is accepted, a folded element is not.
        let mut rev = x;
        rev.swap(1, 3);
        rev.swap(5, 7);
        assert!(hexa8(&rev, &steel(), MassFormulation::Lumped).is_ok());
        let mut folded = x;
        folded[6] = [-1.0, -1.0, -1.0];
        assert!(hexa8(&folded, &steel(), MassFormulation::Lumped).is_err());
    }

    #[test]
    fn pure_bending_is_exact() {
        // u = κ x z, w = −κ x²/2 (ν = 0 material): energy = ½ E κ² I L.
        let mut m = steel();
        m.poisson_nd = 0.0;
        m.shear_pa = m.youngs_pa / 2.0;
        let (l, b, h) = (2.0, 0.3, 0.2);
        let x = block(l, b, h);
        let el = hexa8(&x, &m, MassFormulation::Lumped).unwrap();
        let kappa = 1e-3;
        let u: Vec<f64> = x
            .iter()
            .flat_map(|p| {
                let z = p[2] - h / 2.0;
                [kappa * p[0] * z, 0.0, -0.5 * kappa * p[0] * p[0]]
            })
            .collect();
        let expect = 0.5 * m.youngs_pa * kappa * kappa * b * h.powi(3) / 12.0 * l;
        let got = energy(&el.stiffness, &u);
        assert!((got - expect).abs() < 1e-8 * expect, "{got} vs {expect}");
    }
}
