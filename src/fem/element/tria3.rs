//! CTRIA3: three-node flat shell = CST membrane + DKT plate + K6ROT drilling penalty;
//! CTRIAR: the same with Allman's drilling-rotation membrane ([`super::allman`]) instead of
//! the CST and the penalty.
//!
//! **Frame.** $x$ along $G_1G_2$, $n = (x_2 - x_1)\times(x_3 - x_1)/|\cdot|$, $y = n \times x$.
//! ZOFFS is a rigid link $z_0 n$ at every corner.
//!
//! **Membrane** (u, v): constant-strain triangle,
//! $B = \frac{1}{2A}\begin{bmatrix}y_{23}&0&y_{31}&0&y_{12}&0\\0&x_{32}&0&x_{13}&0&x_{21}\\x_{32}&y_{23}&x_{13}&y_{31}&x_{21}&y_{12}\end{bmatrix}$,
//! $K = A\,B^T (T D_{ps}) B$.
//!
//! **Plate** (w, θx, θy): discrete Kirchhoff triangle (Batoz, Bathe & Ho 1980): rotations
//! $\beta_x = \theta_y$, $\beta_y = -\theta_x$ interpolated quadratically with the Kirchhoff
//! constraint imposed at the corners and along the edges, $\beta = H(\xi,\eta)\,U$; curvatures
//! $\kappa = [\beta_{x,x}, \beta_{y,y}, \beta_{x,y} + \beta_{y,x}]$, 3-point (degree-2) quadrature.
//! The DKT is a thin-plate (Kirchhoff) element: it has no transverse shear flexibility, which
//! differs from CQUAD4 (Mindlin, DKMQ) by $O((T/L)^2)$.
//!
//! **Section** $[A, B; B, D]$ on the stacked membrane and curvature rows at the 3 points, so
//! the coupling B of laminates is integrated with them.
//!
//! **Coupling** (laminates, [`super::shell_section`]): $K_{mb} = \sum_g w_g B_m^T B\,B_b(\xi_g)$
//! between the CST strain and the DKT curvatures at the 3 points, added with its transpose.
//!
//! **Drilling** see [`super::shell`]; ω is the CST's constant in-plane rotation.
//!
//! **Mass** $\bar m A/12\,(1+\delta_{ij})$ on u, v, w (consistent) or $\bar m A/3$ per corner (lumped).

use super::allman;
use super::shell::{Drilling, ShellSection, add_drilling};
use super::{ElementMatrices, GeometryError, MassFormulation, apply_offsets, dcm, transform_triads};
use crate::fem::dense::Mat;
use crate::numeric::vec3::{Vec3, cross, dot, norm, scale, sub, unit};

/// DKT rotation interpolation rows (Hx, Hy) from the six quadratic values `n`
/// (shape functions or one of their derivatives).
fn dkt_h(n: &[f64; 6], p: &[[f64; 5]; 3]) -> ([f64; 9], [f64; 9]) {
    // p[k] = [a, b, c, d, e] for k = 4, 5, 6 → index 0, 1, 2 (sides 23, 31, 12).
    let (n1, n2, n3, n4, n5, n6) = (n[0], n[1], n[2], n[3], n[4], n[5]);
    let [a4, b4, c4, d4, e4] = p[0];
    let [a5, b5, c5, d5, e5] = p[1];
    let [a6, b6, c6, d6, e6] = p[2];
    let hx = [
        1.5 * (a6 * n6 - a5 * n5),
        b5 * n5 + b6 * n6,
        n1 - c5 * n5 - c6 * n6,
        1.5 * (a4 * n4 - a6 * n6),
        b6 * n6 + b4 * n4,
        n2 - c6 * n6 - c4 * n4,
        1.5 * (a5 * n5 - a4 * n4),
        b4 * n4 + b5 * n5,
        n3 - c4 * n4 - c5 * n5,
    ];
    let hy = [
        1.5 * (d6 * n6 - d5 * n5),
        -n1 + e5 * n5 + e6 * n6,
        -b5 * n5 - b6 * n6,
        1.5 * (d4 * n4 - d6 * n6),
        -n2 + e6 * n6 + e4 * n4,
        -b6 * n6 - b4 * n4,
        1.5 * (d5 * n5 - d4 * n4),
        -n3 + e4 * n4 + e5 * n5,
        -b4 * n4 - b5 * n5,
    ];
    (hx, hy)
}

/// Derivatives of the six quadratic shape functions with respect to ξ and η.
fn quad_derivs(xi: f64, eta: f64) -> ([f64; 6], [f64; 6]) {
    let l = 1.0 - xi - eta;
    let dxi = [1.0 - 4.0 * l, 4.0 * xi - 1.0, 0.0, 4.0 * eta, -4.0 * eta, 4.0 * (l - xi)];
    let deta = [1.0 - 4.0 * l, 0.0, 4.0 * eta - 1.0, 4.0 * xi, 4.0 * (l - eta), -4.0 * xi];
    (dxi, deta)
}

/// Quadrature points (ξ, η) = area coordinates (L2, L3), weight A/3 each: exact for the
/// quadratic integrands of the DKT and of Allman's membrane.
const POINTS: [(f64, f64); 3] = [(1.0 / 6.0, 1.0 / 6.0), (2.0 / 3.0, 1.0 / 6.0), (1.0 / 6.0, 2.0 / 3.0)];

/// DKT curvature rows (3×9, DOFs w, θx, θy per corner) at the [`POINTS`], for local corners `xy`.
fn dkt_curvatures(xy: &[[f64; 2]; 3]) -> [Mat; 3] {
    let [x1, y1] = xy[0];
    let [x2, y2] = xy[1];
    let [x3, y3] = xy[2];
    let sides = [(x2 - x3, y2 - y3), (x3 - x1, y3 - y1), (x1 - x2, y1 - y2)];
    let p = sides.map(|(x, y)| {
        let l2 = x * x + y * y;
        [-x / l2, 0.75 * x * y / l2, (0.25 * x * x - 0.5 * y * y) / l2, -y / l2, (0.25 * y * y - 0.5 * x * x) / l2]
    });
    let (x31, y31, x12, y12) = (x3 - x1, y3 - y1, x1 - x2, y1 - y2);
    let two_a = x31 * y12 - x12 * y31;
    POINTS.map(|(xi, eta)| {
        let (dxi, deta) = quad_derivs(xi, eta);
        let (hx_xi, hy_xi) = dkt_h(&dxi, &p);
        let (hx_eta, hy_eta) = dkt_h(&deta, &p);
        let mut b = Mat::zeros(3, 9);
        for c in 0..9 {
            b[(0, c)] = (y31 * hx_xi[c] + y12 * hx_eta[c]) / two_a;
            b[(1, c)] = (-x31 * hy_xi[c] - x12 * hy_eta[c]) / two_a;
            b[(2, c)] = (-x31 * hx_xi[c] - x12 * hx_eta[c] + y31 * hy_xi[c] + y12 * hy_eta[c]) / two_a;
        }
        b
    })
}

/// Stiffness and mass of a CTRIA3 with corners `x` (basic, card order).
pub fn tria3(
    x: &[Vec3; 3],
    section: &ShellSection,
    drilling: Drilling,
    mass: MassFormulation,
) -> Result<ElementMatrices, GeometryError> {
    if !(section.thickness_m > 0.0) {
        return Err(GeometryError::InvalidProperty("shell thickness must be positive"));
    }
    let e12 = sub(x[1], x[0]);
    let nvec = cross(e12, sub(x[2], x[0]));
    let size = norm(e12).max(norm(sub(x[2], x[0])));
    if !(norm(nvec) > 1e-10 * size * size) {
        return Err(GeometryError::Degenerate("collinear or coincident triangle corners"));
    }
    let n = scale(nvec, 1.0 / norm(nvec));
    let ex = unit(e12).ok_or(GeometryError::Degenerate("coincident corners"))?;
    let ey = cross(n, ex);
    let section = &section.in_element_frame(&[ex, ey, n], e12);
    let xy = [0, 1, 2].map(|i| {
        let r = sub(x[i], x[0]);
        [dot(r, ex), dot(r, ey)]
    });
    let area = 0.5 * norm(nvec);
    let (x21, x32, x13) = (xy[1][0] - xy[0][0], xy[2][0] - xy[1][0], xy[0][0] - xy[2][0]);
    let (y23, y31, y12) = (xy[1][1] - xy[2][1], xy[2][1] - xy[0][1], xy[0][1] - xy[1][1]);
    let two_a = 2.0 * area;
    let bx = [y23 / two_a, y31 / two_a, y12 / two_a]; // ∂N_i/∂x
    let by = [x32 / two_a, x13 / two_a, x21 / two_a]; // ∂N_i/∂y

    let c = section.membrane_bending_d();
    let curvatures = section.bending.map(|_| dkt_curvatures(&xy));
    let mut k = Mat::zeros(18, 18);
    for (p, &(xi, eta)) in POINTS.iter().enumerate() {
        // Rows εx, εy, γxy, κx, κy, κxy.
        let mut b = Mat::zeros(6, 18);
        if section.membrane.is_some() {
            if drilling == Drilling::Rotation {
                let l = [1.0 - xi - eta, xi, eta];
                // Edge bubbles P_e = 4 L_e L_{e+1}.
                let dp = [0, 1, 2].map(|e| {
                    let f = (e + 1) % 3;
                    (4.0 * (bx[e] * l[f] + l[e] * bx[f]), 4.0 * (by[e] * l[f] + l[e] * by[f]))
                });
                let point = allman::Point { n: l, dn: [0, 1, 2].map(|i| (bx[i], by[i])), dp };
                let (bm, r) = allman::rows(&xy, &point, 18);
                for row in 0..3 {
                    for col in 0..18 {
                        b[(row, col)] = bm[(row, col)];
                    }
                }
                k.add_outer(&r, &r, section.drilling_shear_pa * section.thickness_m * area / 3.0);
            } else {
                for i in 0..3 {
                    b[(0, 6 * i)] = bx[i];
                    b[(1, 6 * i + 1)] = by[i];
                    b[(2, 6 * i)] = by[i];
                    b[(2, 6 * i + 1)] = bx[i];
                }
            }
        }
        if let Some(curvatures) = &curvatures {
            for (row, col) in (0..3).flat_map(|r| (0..9).map(move |c| (r, c))) {
                b[(3 + row, 6 * (col / 3) + 2 + col % 3)] = curvatures[p][(row, col)];
            }
        }
        k.add_btdb(&b, &c, area / 3.0);
    }
    if let Drilling::Penalty { k6rot } = drilling {
        let mut omega = vec![0.0; 18];
        for i in 0..3 {
            omega[6 * i] = -0.5 * by[i];
            omega[6 * i + 1] = 0.5 * bx[i];
        }
        add_drilling(&mut k, &omega, section.drilling_per_node(k6rot, area, 3), 3);
    }

    let mtot = section.mass_per_area() * area;
    let mut m = Mat::zeros(18, 18);
    for a in 0..3 {
        for b in 0..3 {
            let mab = match mass {
                MassFormulation::Consistent => mtot / 12.0 * if a == b { 2.0 } else { 1.0 },
                MassFormulation::Lumped => {
                    if a == b {
                        mtot / 3.0
                    } else {
                        0.0
                    }
                }
            };
            for c in 0..3 {
                m[(6 * a + c, 6 * b + c)] = mab;
            }
        }
    }
    let lambda = dcm(ex, ey, n);
    let t = [lambda; 6];
    transform_triads(&mut k, &t);
    // The translational mass m_ab I₃ is the same in every frame: no transformation.
    let offsets = [scale(n, section.z_offset_m); 3];
    apply_offsets(&mut k, &offsets);
    apply_offsets(&mut m, &offsets);
    super::record_asymmetry(&k);
    super::record_asymmetry(&m);
    Ok(ElementMatrices { dofs_per_node: 6, stiffness: k.symmetrized(), mass: m.symmetrized() })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::element::quad4::tests::alu_section;
    use crate::fem::element::test_util::*;

    #[test]
    fn rigid_modes_free() {
        let x = [[0.1, 0.0, 0.2], [1.0, 0.3, 0.0], [0.2, 0.8, 0.5]];
        let mut s = alu_section(0.01);
        s.z_offset_m = 0.01;
        let el = tria3(&x, &s, Drilling::Penalty { k6rot: 100.0 }, MassFormulation::Consistent).unwrap();
        assert_rigid_free(&el.stiffness, &x, 6);
        let area = 0.5 * norm(cross(sub(x[1], x[0]), sub(x[2], x[0])));
        assert!((rigid_mass(&el.mass, &x, 6, 0) - 2700.0 * 0.01 * area).abs() < 1e-9);
    }

    #[test]
    fn drilling_rotation_triangle_is_rigid_free_and_passes_the_patch_test() {
        let x = [[0.1, 0.0, 0.2], [1.0, 0.3, 0.0], [0.2, 0.8, 0.5]];
        let s = alu_section(0.01);
        let el = tria3(&x, &s, Drilling::Rotation, MassFormulation::Lumped).unwrap();
        assert_rigid_free(&el.stiffness, &x, 6);
        // No spurious zero-energy mode: 18 DOFs − 6 rigid = 12 positive eigenvalues.
        let (ev, _) = el.stiffness.sym_eigen();
        let top = ev.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        assert_eq!(ev.iter().filter(|v| **v > 1e-10 * top).count(), 12, "{ev:?}");
        let flat = [[0.0, 0.0, 0.0], [1.3, 0.2, 0.0], [0.4, 0.9, 0.0]];
        let el = tria3(&flat, &s, Drilling::Rotation, MassFormulation::Lumped).unwrap();
        let area = 0.5 * norm(cross(sub(flat[1], flat[0]), sub(flat[2], flat[0])));
        let (got, density) = crate::fem::element::quad4::tests::constant_strain_energy(&flat, &el.stiffness, 6);
        assert!((got - density * area).abs() < 1e-9 * got, "{got} vs {}", density * area);
    }

    #[test]
    fn dkt_constant_curvature_patch() {
        // w = (κx x² + κy y² + κxy x y)/2 on a scalene triangle; θx = ∂w/∂y, θy = −∂w/∂x.
        let x = [[0.0, 0.0, 0.0], [1.3, 0.2, 0.0], [0.4, 0.9, 0.0]];
        let t = 0.01;
        let s = alu_section(t);
        let el = tria3(&x, &s, Drilling::Penalty { k6rot: 0.0 }, MassFormulation::Lumped).unwrap();
        let (kx, ky, kxy) = (1e-3, -2e-3, 0.5e-3);
        let u: Vec<f64> = x
            .iter()
            .flat_map(|p| {
                let (px, py) = (p[0], p[1]);
                let w = 0.5 * (kx * px * px + ky * py * py + kxy * px * py);
                let wx = kx * px + 0.5 * kxy * py;
                let wy = ky * py + 0.5 * kxy * px;
                [0.0, 0.0, w, wy, -wx, 0.0]
            })
            .collect();
        let area = 0.5 * norm(cross(sub(x[1], x[0]), sub(x[2], x[0])));
        let d = 70e9 * t.powi(3) / (12.0 * (1.0 - 0.09));
        // curvatures of β: (−κx, −κy, −κxy); energy ½ κᵀ D κ A.
        let expect = 0.5 * d * (kx * kx + ky * ky + 2.0 * 0.3 * kx * ky + 0.5 * (1.0 - 0.3) * kxy * kxy) * area;
        let got = energy(&el.stiffness, &u);
        assert!((got - expect).abs() < 1e-8 * expect, "{got} vs {expect}");
        // Degenerate triangle.
        let line = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
        assert!(tria3(&line, &s, Drilling::Penalty { k6rot: 0.0 }, MassFormulation::Lumped).is_err());
    }
}
