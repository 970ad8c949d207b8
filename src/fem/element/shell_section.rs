//! The section every shell kernel takes: membrane, membrane–bending coupling, bending and
//! transverse-shear stiffness per unit area, mass per area, the material axis.
//!
//! $$\begin{bmatrix}N\\M\end{bmatrix} = \begin{bmatrix}A&B\\B&D\end{bmatrix}
//!   \begin{bmatrix}\varepsilon^0\\\kappa\end{bmatrix},\qquad Q = H\gamma$$
//!
//! with $\varepsilon^0 = [u_{,x}, v_{,y}, u_{,y} + v_{,x}]$, $\kappa = [\beta_{x,x}, \beta_{y,y},
//! \beta_{x,y} + \beta_{y,x}]$ ($u = u^0 + z\beta_x$, $\beta_x = \theta_y$, $\beta_y = -\theta_x$),
//! $\gamma = [\gamma_{xz}, \gamma_{yz}]$. Units: A, H in N/m, B in N, D in N·m.
//!
//! Two sources:
//! - PSHELL ([`IsotropicShell`]): $A = T D_{ps}(\text{MID1})$,
//!   $D = \frac{12I}{T^3}\frac{T^3}{12} D_{ps}(\text{MID2})$, $H = \frac{T_S}{T} T G(\text{MID3}) I_2$.
//!   A blank MID3 is, as in NASTRAN, "no transverse shear flexibility" ($H$ absent): the
//!   plates are then Kirchhoff plates (CQUAD4's DKMQ becomes the DKQ, CTRIA3 is the DKT
//!   either way). MID4 is not modelled.
//!   Mass $\rho(\text{MID1})\,T + \text{NSM}$ ($\rho$ of MID2 if MID1 is blank).
//! - PCOMP ([`super::laminate`]): A, B, D, H of the laminate in its material axes, which the
//!   kernel turns into its own frame ([`ShellSection::in_element_frame`]).
//!
//! Translational mass only (NASTRAN shells carry no rotary inertia).

use super::laminate::{Sym2, Sym3, congruent3, rotate_shear, strain_rotation};
use crate::fem::dense::Mat;
use crate::fem::material::Material;
use crate::numeric::vec3::{Vec3, cross, dot, scale, sub, unit};

/// Direction of the material x axis of a shell (element THETA/MCID).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MaterialAxis {
    /// THETA: degrees from the G1→G2 side, positive about the element normal.
    FromFirstSide(f64),
    /// MCID: this direction (basic) projected onto the element plane.
    Projected(Vec3),
}

/// Resolved shell section (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShellSection {
    /// Thickness T, m (total laminate thickness for PCOMP).
    pub thickness_m: f64,
    /// A, N/m (`None`: no membrane stiffness).
    pub membrane: Option<Sym3>,
    /// B, N (`None`: uncoupled).
    pub coupling: Option<Sym3>,
    /// D, N·m (`None`: no bending stiffness).
    pub bending: Option<Sym3>,
    /// H, N/m (`None`: no transverse shear term).
    pub shear: Option<Sym2>,
    /// Mass per unit area, kg/m² (before WTMASS).
    pub mass_per_area_kg_m2: f64,
    /// Shear modulus of the drilling penalty, Pa.
    pub drilling_shear_pa: f64,
    /// Reference-plane offset from the grids along the element normal (ZOFFS), m.
    pub z_offset_m: f64,
    /// Material axis; `None` when the section is isotropic in the plane (PSHELL with MAT1).
    pub material_axis: Option<MaterialAxis>,
}

/// A PSHELL with isotropic materials, as the fields give it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IsotropicShell {
    /// Membrane thickness T, m.
    pub thickness_m: f64,
    /// MID1: membrane material.
    pub membrane: Option<Material>,
    /// MID2: bending material.
    pub bending: Option<Material>,
    /// 12I/T³ (default 1).
    pub bending_ratio_nd: f64,
    /// MID3: transverse shear material.
    pub shear: Option<Material>,
    /// TS/T (default 5/6).
    pub shear_ratio_nd: f64,
    /// Non-structural mass, kg/m².
    pub nsm_kg_per_m2: f64,
    /// ZOFFS, m.
    pub z_offset_m: f64,
}

fn sym3(m: &Mat) -> Sym3 {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

impl IsotropicShell {
    /// The section (module docs).
    pub fn section(&self) -> ShellSection {
        let t = self.thickness_m;
        let shear = self.shear.map(|m| {
            let h = self.shear_ratio_nd * t * m.shear_pa;
            [[h, 0.0], [0.0, h]]
        });
        let rho = self.membrane.or(self.bending).map_or(0.0, |m| m.density_kg_m3);
        ShellSection {
            thickness_m: t,
            membrane: self.membrane.map(|m| sym3(&m.plane_stress_d(t))),
            coupling: None,
            bending: self.bending.map(|m| sym3(&m.plane_stress_d(self.bending_ratio_nd * t.powi(3) / 12.0))),
            shear,
            mass_per_area_kg_m2: rho * t + self.nsm_kg_per_m2,
            drilling_shear_pa: self.membrane.or(self.bending).map_or(0.0, |m| m.shear_pa),
            z_offset_m: self.z_offset_m,
            material_axis: None,
        }
    }
}

impl ShellSection {
    /// The section with its matrices in the element frame `axes` (rows x, y, normal), the
    /// material axis located from the G1→G2 side `first_side` (basic). A section without a
    /// material axis is returned unchanged.
    pub(crate) fn in_element_frame(&self, axes: &[Vec3; 3], first_side: Vec3) -> ShellSection {
        let Some(axis) = self.material_axis else { return *self };
        let [ex, ey, n] = *axes;
        let m = material_direction(axis, n, first_side);
        let phi = dot(m, ey).atan2(dot(m, ex)).to_degrees();
        let t = strain_rotation(phi);
        ShellSection {
            membrane: self.membrane.map(|a| congruent3(&a, &t)),
            coupling: self.coupling.map(|b| congruent3(&b, &t)),
            bending: self.bending.map(|d| congruent3(&d, &t)),
            shear: self.shear.map(|h| rotate_shear(&h, phi)),
            material_axis: None,
            ..*self
        }
    }

    /// The 6×6 matrix [A, B; B, D] over (ε⁰, κ), absent parts zero.
    pub(crate) fn membrane_bending_d(&self) -> Mat {
        let mut c = Mat::zeros(6, 6);
        let blocks = [(0, 0, self.membrane), (0, 3, self.coupling), (3, 0, self.coupling), (3, 3, self.bending)];
        for (r0, c0, block) in blocks {
            if let Some(m) = block {
                for i in 0..3 {
                    for j in 0..3 {
                        c[(r0 + i, c0 + j)] = m[i][j];
                    }
                }
            }
        }
        c
    }

    /// The bending stiffness about the neutral surface, $D - B A^{-1} B$ (N·m; D when
    /// uncoupled): what a plate kernel's shear-to-bending ratio (DKMQ's φ) must see, so that
    /// a section offset from the grids bends as the same section at its mid-plane.
    pub(crate) fn neutral_bending(&self) -> Option<Sym3> {
        let d = self.bending?;
        let (Some(b), Some(a)) = (self.coupling, self.membrane) else { return Some(d) };
        let a = Mat::from_rows(&[&a[0], &a[1], &a[2]]);
        let b = Mat::from_rows(&[&b[0], &b[1], &b[2]]);
        let Some(a_inv_b) = a.solve(&b) else { return Some(d) };
        let bab = b.matmul(&a_inv_b);
        Some(std::array::from_fn(|i| std::array::from_fn(|j| d[i][j] - bab[(i, j)])))
    }

    /// H (N/m, 2×2), if there is a transverse shear term.
    pub(crate) fn shear_d(&self) -> Option<Mat> {
        self.shear.map(|h| Mat::from_rows(&[&h[0], &h[1]]))
    }

    /// Mass per unit area, kg/m² (before WTMASS).
    pub(crate) fn mass_per_area(&self) -> f64 {
        self.mass_per_area_kg_m2
    }

    /// Drilling penalty per node, N·m/rad, for an element of `area_m2` with `n_nodes` nodes.
    pub(crate) fn drilling_per_node(&self, k6rot: f64, area_m2: f64, n_nodes: usize) -> f64 {
        1e-6 * k6rot * self.drilling_shear_pa * self.thickness_m * area_m2 / n_nodes as f64
    }
}

/// The material x direction (unit, in the plane of normal `n`) of `axis`, THETA measured from
/// `first_side` (the G1→G2 side) projected onto that plane.
pub(crate) fn material_direction(axis: MaterialAxis, n: Vec3, first_side: Vec3) -> Vec3 {
    let in_plane = |v: Vec3| unit(sub(v, scale(n, dot(v, n))));
    // A G1→G2 side along the normal cannot happen for a valid element; any in-plane axis will do.
    let side = in_plane(first_side).or_else(|| in_plane([1.0, 0.0, 0.0])).unwrap_or([0.0, 1.0, 0.0]);
    match axis {
        MaterialAxis::FromFirstSide(theta) => {
            let (s, c) = theta.to_radians().sin_cos();
            let other = cross(n, side);
            [0, 1, 2].map(|k| c * side[k] + s * other[k])
        }
        MaterialAxis::Projected(v) => in_plane(v).unwrap_or(side),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::element::laminate::{Laminate, Lamination, Ply, PlyMaterial};
    use crate::fem::element::test_util;

    /// A laminate turned by THETA = 90° in an element whose x is G1→G2 swaps A11 and A22.
    #[test]
    fn material_axis_rotates_the_matrices() {
        let ply = Ply {
            material: PlyMaterial::orthotropic(140e9, 10e9, 0.3, 5e9, 5e9, 3e9, 1600.0),
            thickness_m: 1e-3,
            angle_deg: 0.0,
        };
        let lam = Laminate { plies: vec![ply], lamination: Lamination::AsListed, z0_m: None, nsm_kg_per_m2: 0.0 };
        let l = lam.section(MaterialAxis::FromFirstSide(0.0), 0.0).unwrap();
        let axes = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let s = lam.section(MaterialAxis::FromFirstSide(90.0), 0.0).unwrap().in_element_frame(&axes, axes[0]);
        let (a, a0) = (s.membrane.unwrap(), l.membrane.unwrap());
        assert!((a[0][0] / a0[1][1] - 1.0).abs() < 1e-12 && (a[1][1] / a0[0][0] - 1.0).abs() < 1e-12);
        let h = s.shear.unwrap();
        let h0 = l.shear.unwrap();
        assert!((h[0][0] / h0[1][1] - 1.0).abs() < 1e-12);
        // MCID along basic y is the same axis.
        let p = lam.section(MaterialAxis::Projected([0.0, 2.0, 0.3]), 0.0).unwrap().in_element_frame(&axes, axes[0]);
        assert!((p.membrane.unwrap()[0][0] / a[0][0] - 1.0).abs() < 1e-12);
    }

    /// An isotropic plate whose mid-plane is T/2 above the grids: PCOMP Z0 = 0 (B = A T/2,
    /// D = A T²/3) gives the stiffness of PSHELL with ZOFFS = T/2 (a rigid offset) on the
    /// states both represent exactly, for CQUAD4 (B through the incompatible modes too) and
    /// CTRIA3; a rigid offset moves the membrane with the corner rotations (bilinear), the
    /// coupling B with the plate's own curvature (DKMQ, DKT), which differ beyond them.
    #[test]
    fn coupling_equals_rigid_offset() {
        use crate::fem::element::{MassFormulation, quad4::quad4, shell::Drilling, tria3::tria3};
        const OFF: Drilling = Drilling::Penalty { k6rot: 0.0 };
        let t = 0.01;
        let mut offset = crate::fem::element::quad4::tests::alu_section(t);
        offset.z_offset_m = t / 2.0;
        let (e, g) = (70e9, 70e9 / 2.6);
        let ply = Ply { material: PlyMaterial::isotropic(e, g, 0.3, 2700.0), thickness_m: t, angle_deg: 0.0 };
        let lam = Laminate { plies: vec![ply], lamination: Lamination::AsListed, z0_m: Some(0.0), nsm_kg_per_m2: 0.0 };
        let coupled = lam.section(MaterialAxis::FromFirstSide(0.0), 0.0).unwrap();
        let kappa = 1e-3;
        // Membrane strain plus constant curvature w = κ(x² + xy)/2 (θx = ∂w/∂y, θy = −∂w/∂x).
        let state = |x: &[Vec3]| -> Vec<f64> {
            x.iter()
                .flat_map(|p| {
                    let (px, py) = (p[0], p[1]);
                    let w = 0.5 * kappa * (px * px + px * py);
                    [1e-4 * px, 2e-5 * py, w, 0.5 * kappa * px, -kappa * (px + 0.5 * py), 0.0]
                })
                .collect()
        };
        let x = [[0.0, 0.0, 0.0], [0.3, 0.02, 0.0], [0.28, 0.25, 0.0], [-0.02, 0.2, 0.0]];
        let (a, b) = (
            quad4(&x, &offset, OFF, MassFormulation::Lumped).unwrap(),
            quad4(&x, &coupled, OFF, MassFormulation::Lumped).unwrap(),
        );
        let u = state(&x);
        let (ea, eb) = (test_util::energy(&a.stiffness, &u), test_util::energy(&b.stiffness, &u));
        assert!((ea / eb - 1.0).abs() < 1e-9, "CQUAD4: {ea} vs {eb}");
        // CTRIA3: the CST membrane and the DKT curvatures interpolate differently, so only
        // states they both represent exactly agree: constant curvature w = κx²/2 (θy = −κx).
        let x = [x[0], x[1], x[2]];
        let (a, b) = (
            tria3(&x, &offset, OFF, MassFormulation::Lumped).unwrap(),
            tria3(&x, &coupled, OFF, MassFormulation::Lumped).unwrap(),
        );
        let u = state(&x);
        let (ea, eb) = (test_util::energy(&a.stiffness, &u), test_util::energy(&b.stiffness, &u));
        assert!((ea / eb - 1.0).abs() < 1e-9, "CTRIA3: {ea} vs {eb}");
    }
}
