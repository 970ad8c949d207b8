//! CQUAD8 and CTRIA6: eight- and six-node shells as macro elements of flat facets.
//!
//! **Facets.** The corners and mid-side nodes split the element into flat sub-elements that
//! use the CQUAD4 and CTRIA3 kernels ([`super::quad4`], [`super::tria3`]) with the element's
//! section: CQUAD8 = four corner triangles $(G_1 G_5 G_8)$, $(G_5 G_2 G_6)$, $(G_6 G_3 G_7)$,
//! $(G_7 G_4 G_8)$ and the inner quadrilateral $(G_5 G_6 G_7 G_8)$; CTRIA6 = four triangles
//! $(G_1 G_4 G_6)$, $(G_4 G_2 G_5)$, $(G_6 G_5 G_3)$, $(G_4 G_5 G_6)$. A curved element is thus
//! faceted at its mid-side nodes (each facet has its own normal); the displacement field is
//! piecewise linear, not quadratic, so on a coarse mesh the element is stiffer than NASTRAN's
//! isoparametric CQUAD8/CTRIA6 (it converges like CQUAD4/CTRIA3 on the mesh of facets).
//!
//! **Missing mid-side nodes** (NASTRAN's default allows any to be blank): the edge is straight
//! and its mid-side point moves with the mean of the two corners,
//! $u_m = \tfrac12(u_a + u_b)$ (all six components, [`super::drop_missing_midside`]); lumped
//! masses are row-summed again after the transformation.
//!
//! **Material axis.** THETA is measured from the element's $G_1 G_2$ side in the plane of the
//! corners (normal $d_{13} \times d_{24}$, or $G_{12} \times G_{13}$ for the triangle); every
//! facet uses that one direction, projected onto its own plane.
//!
//! DOFs: 6 per node in basic, card order (corners, then the mid-side nodes present).

use super::shell_section::MaterialAxis;
use super::{ElementMatrices, GeometryError, MassFormulation, drop_missing_midside, quad4, tria3};
use crate::fem::dense::Mat;
use crate::fem::element::shell::{Drilling, ShellSection};
use crate::numeric::vec3::{Vec3, cross, scale, sub, unit};

/// Facets of a CQUAD8 over its virtual nodes 0–3 corners, 4–7 mid-sides.
const QUAD_FACETS: [&[usize]; 5] = [&[0, 4, 7], &[4, 1, 5], &[5, 2, 6], &[6, 3, 7], &[4, 5, 6, 7]];
/// Facets of a CTRIA6 over its virtual nodes 0–2 corners, 3–5 mid-sides.
const TRIA_FACETS: [&[usize]; 4] = [&[0, 3, 5], &[3, 1, 4], &[5, 4, 2], &[3, 4, 5]];

/// Stiffness and mass of a CQUAD8 (4 corners) or CTRIA6 (3 corners): `corners` and
/// `midside` positions in basic (`None` = blank mid-side grid; edge k joins corners k, k+1).
pub fn quadratic_shell(
    corners: &[Vec3],
    midside: &[Option<Vec3>],
    section: &ShellSection,
    drilling: Drilling,
    mass: MassFormulation,
) -> Result<ElementMatrices, GeometryError> {
    let nc = corners.len();
    assert!((nc == 3 || nc == 4) && midside.len() == nc, "CTRIA6 or CQUAD8 node counts");
    let edge = |k: usize| (k, (k + 1) % nc);
    let x: Vec<Vec3> = corners
        .iter()
        .copied()
        .chain((0..nc).map(|k| {
            midside[k].unwrap_or_else(|| {
                let (a, b) = edge(k);
                scale([0, 1, 2].map(|i| corners[a][i] + corners[b][i]), 0.5)
            })
        }))
        .collect();
    let normal = if nc == 4 {
        cross(sub(corners[2], corners[0]), sub(corners[3], corners[1]))
    } else {
        cross(sub(corners[1], corners[0]), sub(corners[2], corners[0]))
    };
    let normal = unit(normal).ok_or(GeometryError::Degenerate("corners collinear or coincident"))?;
    let mut facet_section = *section;
    if let Some(axis) = section.material_axis {
        let d = super::shell_section::material_direction(axis, normal, sub(corners[1], corners[0]));
        facet_section.material_axis = Some(MaterialAxis::Projected(d));
    }

    let nv = x.len();
    let (mut k, mut m) = (Mat::zeros(6 * nv, 6 * nv), Mat::zeros(6 * nv, 6 * nv));
    let facets: &[&[usize]] = if nc == 4 { &QUAD_FACETS } else { &TRIA_FACETS };
    for nodes in facets {
        let el = match nodes.len() {
            4 => quad4::quad4(&[x[nodes[0]], x[nodes[1]], x[nodes[2]], x[nodes[3]]], &facet_section, drilling, mass)?,
            _ => tria3::tria3(&[x[nodes[0]], x[nodes[1]], x[nodes[2]]], &facet_section, drilling, mass)?,
        };
        for (a, &va) in nodes.iter().enumerate() {
            for (b, &vb) in nodes.iter().enumerate() {
                for (p, q) in (0..6).flat_map(|p| (0..6).map(move |q| (p, q))) {
                    k[(6 * va + p, 6 * vb + q)] += el.stiffness[(6 * a + p, 6 * b + q)];
                    m[(6 * va + p, 6 * vb + q)] += el.mass[(6 * a + p, 6 * b + q)];
                }
            }
        }
    }
    let edges: Vec<(usize, usize)> = (0..nc).map(edge).collect();
    let present: Vec<bool> = midside.iter().map(Option::is_some).collect();
    let lump_again = mass == MassFormulation::Lumped && present.iter().any(|p| !p);
    let mut el =
        drop_missing_midside(ElementMatrices { dofs_per_node: 6, stiffness: k, mass: m }, nc, &edges, &present);
    if lump_again {
        // Blank mid-side nodes share their lumped mass with their corners: row sums of the
        // translation blocks, component by component (the translation blocks are the same
        // with and without the facets' offsets and warping; a row sum over rotations too would
        // put the offsets' translation–rotation coupling on the diagonal, negative), then the
        // offset along the element normal.
        let n = el.mass.rows() / 6;
        let mut lumped = Mat::zeros(6 * n, 6 * n);
        for a in 0..n {
            for c in 0..3 {
                lumped[(6 * a + c, 6 * a + c)] = (0..n).map(|b| el.mass[(6 * a + c, 6 * b + c)]).sum();
            }
        }
        if section.z_offset_m != 0.0 {
            super::apply_offsets(&mut lumped, &vec![scale(normal, section.z_offset_m); n]);
            super::record_asymmetry(&lumped);
            lumped = lumped.symmetrized();
        }
        el.mass = lumped;
    }
    Ok(el)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::element::quad4::tests::alu_section;
    use crate::fem::element::test_util::*;

    fn mid(a: Vec3, b: Vec3) -> Option<Vec3> {
        Some(scale([0, 1, 2].map(|i| a[i] + b[i]), 0.5))
    }

    #[test]
    fn rigid_modes_and_mass_with_and_without_midside_nodes() {
        let c = [[0.0, 0.0, 0.0], [2.0, 0.1, 0.05], [2.1, 1.0, 0.0], [-0.1, 0.9, 0.02]];
        let s = alu_section(0.01);
        let full: Vec<Option<Vec3>> = (0..4).map(|k| mid(c[k], c[(k + 1) % 4])).collect();
        for midside in [full.clone(), vec![full[0], None, full[2], None], vec![None; 4]] {
            let el =
                quadratic_shell(&c, &midside, &s, Drilling::Penalty { k6rot: 100.0 }, MassFormulation::Lumped).unwrap();
            let x: Vec<Vec3> = c.iter().copied().chain(midside.iter().flatten().copied()).collect();
            assert_eq!(el.stiffness.rows(), 6 * x.len());
            assert_rigid_free(&el.stiffness, &x, 6);
            // Total mass ρ t A of the two triangles (c0 c1 c2), (c0 c2 c3).
            let area = 0.5 * crate::numeric::vec3::norm(cross(sub(c[1], c[0]), sub(c[2], c[0])))
                + 0.5 * crate::numeric::vec3::norm(cross(sub(c[2], c[0]), sub(c[3], c[0])));
            let m = rigid_mass(&el.mass, &x, 6, 0);
            assert!((m / (2700.0 * 0.01 * area) - 1.0).abs() < 0.02, "{m}");
        }
        let t = [[0.0, 0.0, 0.0], [1.0, 0.2, 0.0], [0.3, 0.9, 0.1]];
        let midside = [mid(t[0], t[1]), None, mid(t[2], t[0])];
        let el =
            quadratic_shell(&t, &midside, &s, Drilling::Penalty { k6rot: 100.0 }, MassFormulation::Consistent).unwrap();
        let x: Vec<Vec3> = t.iter().copied().chain(midside.iter().flatten().copied()).collect();
        assert_rigid_free(&el.stiffness, &x, 6);
    }

    /// A CQUAD8 with no mid-side node under constant curvature has the energy of the plate:
    /// the facets represent constant-curvature states exactly (DKT and DKMQ pass the patch test).
    #[test]
    fn constant_curvature_patch() {
        let c = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [2.0, 1.0, 0.0], [0.0, 1.0, 0.0]];
        let t = 0.01;
        let s = alu_section(t);
        let midside: Vec<Option<Vec3>> = (0..4).map(|k| mid(c[k], c[(k + 1) % 4])).collect();
        let el = quadratic_shell(&c, &midside, &s, Drilling::Penalty { k6rot: 0.0 }, MassFormulation::Lumped).unwrap();
        let kappa = 1e-3;
        let x: Vec<Vec3> = c.iter().copied().chain(midside.iter().flatten().copied()).collect();
        // w = κx²/2 (θy = −∂w/∂x = −κx).
        let u: Vec<f64> =
            x.iter().flat_map(|p| [0.0, 0.0, 0.5 * kappa * p[0] * p[0], 0.0, -kappa * p[0], 0.0]).collect();
        let d = 70e9 * t.powi(3) / (12.0 * (1.0 - 0.09));
        let expect = 0.5 * d * kappa * kappa * 2.0;
        let got = energy(&el.stiffness, &u);
        assert!((got / expect - 1.0).abs() < 1e-6, "{got} vs {expect}");
    }
}
