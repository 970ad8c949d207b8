//! CBAR / CBEAM: two-node, 12-DOF straight beam of constant section.
//!
//! **Frame.** End points are the grids plus offsets, $x_A' = x_A + w_A$, $x_B' = x_B + w_B$;
//! the element axis is $x = (x_B' - x_A')/L$. With the orientation vector $v$ (from X1–X3
//! or G0, resolved to basic by the caller), $z = x \times v/|x \times v|$ and $y = z \times x$:
//! plane 1 is x–y (bending stiffness $EI_1$, shear $K_1 A G$), plane 2 is x–z ($EI_2$, $K_2AG$).
//! With a product of inertia $I_{12} \ne 0$ the section axes are first rotated about x to the
//! principal axes of $\begin{bmatrix}I_1&I_{12}\\I_{12}&I_2\end{bmatrix}$ (the shear factors
//! are kept with the rotated axes: an approximation when $K_1 \ne K_2$).
//!
//! **Stiffness** (Przemieniecki's Timoshenko beam): axial $EA/L$, torsion $GJ/L$, and in
//! each plane, with $\Phi = 12EI/(KAG L^2)$ ($\Phi = 0$, Euler–Bernoulli, when K is blank or 0,
//! as PBAR's default of zero shear flexibility):
//! $\frac{EI}{(1+\Phi)L^3}\begin{bmatrix}12&6L&-12&6L\\6L&(4+\Phi)L^2&-6L&(2-\Phi)L^2\\-12&-6L&12&-6L\\6L&(2-\Phi)L^2&-6L&(4+\Phi)L^2\end{bmatrix}$
//! for (v₁, θz₁, v₂, θz₂), and the same with the signs of the L-odd terms flipped for (w, θy).
//!
//! **Pin flags** (PA/PB, element frame) release DOFs by static condensation of the local
//! stiffness; the released DOF keeps no stiffness from this element.
//!
//! **Mass**, $\bar m = \rho A + \text{NSM}$ per length: lumped $\bar m L/2$ on each end's
//! translations (no rotary inertia, as NASTRAN's lumped bar mass); consistent = the cubic
//! Hermite (Euler–Bernoulli) mass $\frac{\bar m L}{420}[156, 22L, 54, -13L; \dots]$ in both planes,
//! $\frac{\bar m L}{6}\[2,1;1,2\]$ axially, and torsional inertia $\frac{\rho (I_1+I_2) L}{6}\[2,1;1,2\]$.
//! Shear deformation is not included in the consistent mass.
//!
//! **Offsets** are rigid links: $u_{end} = u_{grid} + \theta_{grid} \times w$, applied to both K and M.
//!
//! **CBEAM** uses the same element with the section at end A (constant section): tapered
//! PBEAM sections, warping and the neutral-axis/shear-centre offsets are not modelled.

use super::{ElementMatrices, GeometryError, MassFormulation, apply_offsets, dcm, transform_triads};
use crate::fem::dense::Mat;
use crate::fem::material::Material;
use crate::numeric::vec3::{Vec3, add, cross, norm, scale, sub, unit};

/// Beam section properties (element frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamSection {
    /// Area A, m².
    pub area_m2: f64,
    /// I1: bending inertia in plane 1 (about z), m⁴.
    pub i1_m4: f64,
    /// I2: bending inertia in plane 2 (about y), m⁴.
    pub i2_m4: f64,
    /// I12: product of inertia, m⁴.
    pub i12_m4: f64,
    /// Torsional constant J, m⁴.
    pub torsion_m4: f64,
    /// Non-structural mass per length, kg/m.
    pub nsm_kg_per_m: f64,
    /// Shear area factor for plane 1 (None or 0: no shear flexibility).
    pub k1_nd: Option<f64>,
    /// Shear area factor for plane 2.
    pub k2_nd: Option<f64>,
}

/// Beam geometry, all in the basic frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamGeometry {
    /// Grid A position, m.
    pub xa: Vec3,
    /// Grid B position, m.
    pub xb: Vec3,
    /// Offset vector at A, m.
    pub offset_a: Vec3,
    /// Offset vector at B, m.
    pub offset_b: Vec3,
    /// Orientation vector v (any length, not parallel to the axis).
    pub orientation: Vec3,
    /// Released components 1–6 at end A (element frame), `pin_a[c-1]`.
    pub pin_a: [bool; 6],
    /// Released components at end B.
    pub pin_b: [bool; 6],
}

/// Stiffness and mass of a CBAR/CBEAM.
pub fn beam(
    geom: &BeamGeometry,
    section: &BeamSection,
    material: &Material,
    mass: MassFormulation,
) -> Result<ElementMatrices, GeometryError> {
    let pa = add(geom.xa, geom.offset_a);
    let pb = add(geom.xb, geom.offset_b);
    let d = sub(pb, pa);
    let length = norm(d);
    if !(length > 0.0) {
        return Err(GeometryError::ZeroLength);
    }
    let ex = scale(d, 1.0 / length);
    let zc = cross(ex, geom.orientation);
    if !(norm(zc) > 1e-9 * norm(geom.orientation)) {
        return Err(GeometryError::Degenerate("orientation vector parallel to the beam axis"));
    }
    let ez = scale(zc, 1.0 / norm(zc));
    let ey = cross(ez, ex);
    if section.i12_m4 == 0.0 {
        return beam_principal(geom, section, material, mass, [ex, ey, ez], section.i1_m4, section.i2_m4, length);
    }
    // Principal axes of [[I1, I12], [I12, I2]] in (y, z); the one closer to y becomes y'.
    let t = Mat::from_rows(&[&[section.i1_m4, section.i12_m4], &[section.i12_m4, section.i2_m4]]);
    let (l, v) = t.sym_eigen();
    let (c1, c2) = if v[(0, 1)].abs() >= v[(0, 0)].abs() { (1, 0) } else { (0, 1) };
    let ey = unit(add(scale(ey, v[(0, c1)]), scale(ez, v[(1, c1)]))).unwrap_or(ey);
    let ez = cross(ex, ey);
    beam_principal(geom, section, material, mass, [ex, ey, ez], l[c1], l[c2], length)
}

#[allow(clippy::too_many_arguments)]
fn beam_principal(
    geom: &BeamGeometry,
    section: &BeamSection,
    material: &Material,
    mass: MassFormulation,
    axes: [Vec3; 3],
    i1: f64,
    i2: f64,
    length: f64,
) -> Result<ElementMatrices, GeometryError> {
    let (e, g, a, l) = (material.youngs_pa, material.shear_pa, section.area_m2, length);
    if a < 0.0 || i1 < 0.0 || i2 < 0.0 || section.torsion_m4 < 0.0 {
        return Err(GeometryError::InvalidProperty("negative area, inertia or torsion constant"));
    }
    let phi = |ei: f64, k: Option<f64>| match k {
        Some(k) if k > 0.0 && g > 0.0 && a > 0.0 => 12.0 * ei / (k * a * g * l * l),
        _ => 0.0,
    };
    let mut k = Mat::zeros(12, 12);
    let mut put = |dofs: [usize; 2], c: f64| {
        k[(dofs[0], dofs[0])] += c;
        k[(dofs[1], dofs[1])] += c;
        k[(dofs[0], dofs[1])] -= c;
        k[(dofs[1], dofs[0])] -= c;
    };
    put([0, 6], e * a / l);
    put([3, 9], g * section.torsion_m4 / l);
    // Bending: plane 1 (v, θz) = dofs 1,5,7,11 with sign +1; plane 2 (w, θy) = 2,4,8,10, sign −1.
    for (dofs, ei, kf, sg) in
        [([1, 5, 7, 11], e * i1, section.k1_nd, 1.0), ([2, 4, 8, 10], e * i2, section.k2_nd, -1.0)]
    {
        let p = phi(ei, kf);
        let c = ei / ((1.0 + p) * l * l * l);
        let kb = [
            [12.0, sg * 6.0 * l, -12.0, sg * 6.0 * l],
            [sg * 6.0 * l, (4.0 + p) * l * l, -sg * 6.0 * l, (2.0 - p) * l * l],
            [-12.0, -sg * 6.0 * l, 12.0, -sg * 6.0 * l],
            [sg * 6.0 * l, (2.0 - p) * l * l, -sg * 6.0 * l, (4.0 + p) * l * l],
        ];
        for i in 0..4 {
            for j in 0..4 {
                k[(dofs[i], dofs[j])] += c * kb[i][j];
            }
        }
    }
    for c in 0..6 {
        if geom.pin_a[c] {
            k.release(c);
        }
        if geom.pin_b[c] {
            k.release(6 + c);
        }
    }
    let mbar = material.density_kg_m3 * a + section.nsm_kg_per_m;
    let mut m = Mat::zeros(12, 12);
    match mass {
        MassFormulation::Lumped => {
            for i in [0, 1, 2, 6, 7, 8] {
                m[(i, i)] = mbar * l / 2.0;
            }
        }
        MassFormulation::Consistent => {
            let mut put2 = |dofs: [usize; 2], c: f64| {
                m[(dofs[0], dofs[0])] += 2.0 * c;
                m[(dofs[1], dofs[1])] += 2.0 * c;
                m[(dofs[0], dofs[1])] += c;
                m[(dofs[1], dofs[0])] += c;
            };
            put2([0, 6], mbar * l / 6.0);
            put2([3, 9], material.density_kg_m3 * (i1 + i2) * l / 6.0);
            let c = mbar * l / 420.0;
            for (dofs, sg) in [([1, 5, 7, 11], 1.0), ([2, 4, 8, 10], -1.0)] {
                let mb = [
                    [156.0, sg * 22.0 * l, 54.0, -sg * 13.0 * l],
                    [sg * 22.0 * l, 4.0 * l * l, sg * 13.0 * l, -3.0 * l * l],
                    [54.0, sg * 13.0 * l, 156.0, -sg * 22.0 * l],
                    [-sg * 13.0 * l, -3.0 * l * l, -sg * 22.0 * l, 4.0 * l * l],
                ];
                for i in 0..4 {
                    for j in 0..4 {
                        m[(dofs[i], dofs[j])] += c * mb[i][j];
                    }
                }
            }
        }
    }
    let lambda = dcm(axes[0], axes[1], axes[2]);
    let t = [lambda; 4];
    transform_triads(&mut k, &t);
    transform_triads(&mut m, &t);
    let offsets = [geom.offset_a, geom.offset_b];
    apply_offsets(&mut k, &offsets);
    apply_offsets(&mut m, &offsets);
    Ok(ElementMatrices { dofs_per_node: 6, stiffness: k.symmetrized(), mass: m.symmetrized() })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::element::test_util::*;

    fn steel() -> Material {
        Material { youngs_pa: 200e9, shear_pa: 80e9, poisson_nd: 0.25, density_kg_m3: 7850.0 }
    }

    fn section(k: Option<f64>) -> BeamSection {
        BeamSection {
            area_m2: 1e-3,
            i1_m4: 2e-7,
            i2_m4: 5e-7,
            i12_m4: 0.0,
            torsion_m4: 3e-7,
            nsm_kg_per_m: 0.0,
            k1_nd: k,
            k2_nd: k,
        }
    }

    fn geom(xa: Vec3, xb: Vec3, v: Vec3) -> BeamGeometry {
        BeamGeometry {
            xa,
            xb,
            offset_a: [0.0; 3],
            offset_b: [0.0; 3],
            orientation: v,
            pin_a: [false; 6],
            pin_b: [false; 6],
        }
    }

    /// Tip deflection of a one-element cantilever (A clamped) under tip load.
    fn tip(el: &ElementMatrices, f: [f64; 6]) -> Vec<f64> {
        let mut kb = Mat::zeros(6, 6);
        for i in 0..6 {
            for j in 0..6 {
                kb[(i, j)] = el.stiffness[(6 + i, 6 + j)];
            }
        }
        let rhs = Mat::from_rows(&[&f[..]]).transpose();
        let u = kb.solve(&rhs).unwrap();
        (0..6).map(|i| u[(i, 0)]).collect()
    }

    #[test]
    fn cantilever_tip_deflection_euler_and_timoshenko() {
        let (l, p) = (2.0, 1000.0);
        let (xa, xb) = ([0.0; 3], [0.0, 0.0, l]); // axis along basic z
        let v = [1.0, 0.0, 0.0]; // element y = basic x
        for k in [None, Some(0.8)] {
            let el = beam(&geom(xa, xb, v), &section(k), &steel(), MassFormulation::Consistent).unwrap();
            assert_rigid_free(&el.stiffness, &[xa, xb], 6);
            // Load along basic x = element y: plane 1, I1.
            let u = tip(&el, [p, 0.0, 0.0, 0.0, 0.0, 0.0]);
            let shear = k.map_or(0.0, |k| p * l / (k * 1e-3 * 80e9));
            let exact = p * l.powi(3) / (3.0 * 200e9 * 2e-7) + shear;
            assert!((u[0] - exact).abs() < 1e-9 * exact, "{} vs {exact}", u[0]);
            // Load along basic y = element -z... plane 2, I2.
            let u = tip(&el, [0.0, p, 0.0, 0.0, 0.0, 0.0]);
            let exact = p * l.powi(3) / (3.0 * 200e9 * 5e-7) + shear;
            assert!((u[1] - exact).abs() < 1e-9 * exact);
        }
    }

    #[test]
    fn offsets_pins_and_mass() {
        let (xa, xb) = ([0.0; 3], [1.0, 0.0, 0.0]);
        let mut g = geom(xa, xb, [0.0, 1.0, 0.0]);
        g.offset_a = [0.0, 0.0, 0.1];
        g.offset_b = [0.0, 0.0, 0.1];
        g.pin_b = [false, false, false, false, false, true];
        for mf in [MassFormulation::Lumped, MassFormulation::Consistent] {
            let el = beam(&g, &section(None), &steel(), mf).unwrap();
            assert_rigid_free(&el.stiffness, &[xa, xb], 6);
            let m = rigid_mass(&el.mass, &[xa, xb], 6, 1);
            assert!((m - 7850.0 * 1e-3).abs() < 1e-9);
        }
        let mut bad = geom(xa, xb, [2.0, 0.0, 0.0]);
        assert!(beam(&bad, &section(None), &steel(), MassFormulation::Lumped).is_err());
        bad.orientation = [0.0, 0.0, 1.0];
        bad.xb = xa;
        assert_eq!(
            beam(&bad, &section(None), &steel(), MassFormulation::Lumped).unwrap_err(),
            GeometryError::ZeroLength
        );
    }

    #[test]
    fn product_of_inertia_rotates_to_principal_axes() {
        // A section with I1=I2=I, I12=J: principal values I±J at 45°.
        let mut s = section(None);
        s.i1_m4 = 3e-7;
        s.i2_m4 = 3e-7;
        s.i12_m4 = 1e-7;
        let (xa, xb) = ([0.0; 3], [0.0, 0.0, 1.0]);
        let el = beam(&geom(xa, xb, [1.0, 0.0, 0.0]), &s, &steel(), MassFormulation::Lumped).unwrap();
        let c = std::f64::consts::FRAC_1_SQRT_2;
        let u = tip(&el, [c * 100.0, c * 100.0, 0.0, 0.0, 0.0, 0.0]);
        let along = c * (u[0] + u[1]);
        let i_dir = [4e-7, 2e-7];
        let ok = i_dir.iter().any(|i| (along - 100.0 / (3.0 * 200e9 * i)).abs() < 1e-6 * along);
        assert!(ok, "{along}");
    }
}
