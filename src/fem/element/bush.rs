//! CBUSH: generalized spring with six uncoupled stiffnesses in its element system.
//!
//! In the element system (rows of $\lambda$ = element axes in basic, $u_{el} = \lambda u_{basic}$)
//! the spring acts between the two ends at the spring point $x_s$:
//! $K_{el} = \begin{bmatrix}D & -D\\ -D & D\end{bmatrix}$, $D = \mathrm{diag}(K_1, \dots, K_6)$
//! on (T1, T2, T3, R1, R2, R3) of each end; grounded (one grid), $K_{el} = D$. The ends
//! reach the spring point through rigid links, $u_s = u_g + \theta_g \times (x_s - x_g)$
//! ([`super::apply_offsets`]), so a bush between separated grids is free of rigid-body
//! energy. No mass (PBUSH M is not read).

use super::{ElementMatrices, GeometryError, apply_offsets, transform_triads};
use crate::fem::dense::Mat;
use crate::numeric::vec3::{Mat3, Vec3, sub};

/// Stiffness of a CBUSH with grids at `x` (one or two, basic), element axes `axes` (rows),
/// stiffnesses `k` (element system) and spring point `spring_point` (basic).
pub fn bush(x: &[Vec3], axes: &Mat3, k: &[f64; 6], spring_point: Vec3) -> Result<ElementMatrices, GeometryError> {
    if k.iter().any(|v| !v.is_finite()) {
        return Err(GeometryError::InvalidProperty("non-finite PBUSH stiffness"));
    }
    let n = 6 * x.len();
    let mut km = Mat::zeros(n, n);
    for c in 0..6 {
        km[(c, c)] = k[c];
        if x.len() == 2 {
            km[(6 + c, 6 + c)] = k[c];
            km[(c, 6 + c)] = -k[c];
            km[(6 + c, c)] = -k[c];
        }
    }
    transform_triads(&mut km, &vec![*axes; 2 * x.len()]);
    if x.len() == 2 {
        apply_offsets(&mut km, &[sub(spring_point, x[0]), sub(spring_point, x[1])]);
    }
    Ok(ElementMatrices { dofs_per_node: 6, stiffness: km.symmetrized(), mass: Mat::zeros(n, n) })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::element::test_util::*;

    #[test]
    fn rigid_modes_and_axial_stiffness() {
        // Element x along basic (1,1,0)/√2, spring at mid-span.
        let (xa, xb) = ([0.0; 3], [1.0, 1.0, 0.0]);
        let c = std::f64::consts::FRAC_1_SQRT_2;
        let axes = [[c, c, 0.0], [-c, c, 0.0], [0.0, 0.0, 1.0]];
        let k = [1e6, 2e6, 3e6, 4e3, 5e3, 6e3];
        let el = bush(&[xa, xb], &axes, &k, [0.5, 0.5, 0.0]).unwrap();
        assert_rigid_free(&el.stiffness, &[xa, xb], 6);
        // Stretching along the element x axis: energy ½ K1 δ².
        let d = 1e-3;
        let mut u = vec![0.0; 12];
        u[6] = d * c;
        u[7] = d * c;
        assert!((energy(&el.stiffness, &u) - 0.5 * k[0] * d * d).abs() < 1e-9 * k[0] * d * d);
        // Grounded: K3 on basic z.
        let g = bush(&[xa], &axes, &k, xa).unwrap();
        assert!((g.stiffness[(2, 2)] - k[2]).abs() < 1e-9);
        assert!((g.stiffness[(0, 0)] - 0.5 * (k[0] + k[1])).abs() < 1e-6);
    }
}
