//! CTETRA (10), CPENTA (15), CHEXA (20): quadratic isoparametric solids on the shared solid
//! kernel ([`super::solid`]), full integration.
//!
//! Shape functions (natural coordinates; corners first, then the mid-side nodes in NASTRAN's
//! order):
//! - CTETRA: $L_1 = 1-\xi-\eta-\zeta$, $L_{2,3,4} = \xi, \eta, \zeta$; corners $L_i(2L_i - 1)$,
//!   edges $4L_iL_j$ (G5–G10 on 1-2, 2-3, 3-1, 1-4, 2-4, 3-4).
//! - CPENTA: triangle $L_i$ × $\zeta\in[-1,1]$; corners $\tfrac12 L_i(2L_i-1)(1\pm\zeta) - \tfrac12 L_i(1-\zeta^2)$,
//!   triangle edges $2L_iL_j(1\pm\zeta)$, vertical edges $L_i(1-\zeta^2)$ (G7–G9 bottom 1-2, 2-3,
//!   3-1; G10–G12 vertical 1-4, 2-5, 3-6; G13–G15 top 4-5, 5-6, 6-4).
//! - CHEXA: serendipity, corners $\tfrac18\prod_k(1+\xi_k\xi_k^a)\,(\sum_k\xi_k\xi_k^a - 2)$, edges
//!   $\tfrac14(1-\xi_j^2)\prod_{k\ne j}(1+\xi_k\xi_k^a)$ (G9–G12 bottom, G13–G16 vertical, G17–G20 top).
//!
//! Integration: CHEXA 3×3×3 Gauss; CTETRA and the CPENTA triangle by Gauss–Legendre 4-point
//! rules on the collapsed cube ($\eta = v(1-u)$, $\zeta = w(1-u)(1-v)$), exact for the degree-4
//! consistent mass. **Lumped mass**: the row sums of a quadratic element's consistent mass are
//! negative at the corners, so the diagonal is scaled to the element mass instead (HRZ,
//! Hinton–Rock–Zienkiewicz 1976).
//!
//! **Missing mid-side nodes** (NASTRAN allows any to be blank): the edge is straight and its
//! mid-point moves with the mean of its corners ([`super::drop_missing_midside`]).

use super::solid::solid;
use super::{ElementMatrices, GeometryError, MassFormulation, drop_missing_midside};
use crate::fem::material::Material;
use crate::numeric::vec3::Vec3;

/// The three quadratic solid shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QuadraticSolid {
    /// CTETRA, 4 corners + 6 edges.
    Tetra10,
    /// CPENTA, 6 corners + 9 edges.
    Penta15,
    /// CHEXA, 8 corners + 12 edges.
    Hexa20,
}

const TETRA_EDGES: [(usize, usize); 6] = [(0, 1), (1, 2), (2, 0), (0, 3), (1, 3), (2, 3)];
const PENTA_EDGES: [(usize, usize); 9] = [(0, 1), (1, 2), (2, 0), (0, 3), (1, 4), (2, 5), (3, 4), (4, 5), (5, 3)];
const HEXA_EDGES: [(usize, usize); 12] =
    [(0, 1), (1, 2), (2, 3), (3, 0), (0, 4), (1, 5), (2, 6), (3, 7), (4, 5), (5, 6), (6, 7), (7, 4)];
const HEXA_CORNERS: [[f64; 3]; 8] = [
    [-1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0],
    [1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0],
    [1.0, 1.0, 1.0],
    [-1.0, 1.0, 1.0],
];

impl QuadraticSolid {
    /// Corner count.
    pub fn n_corners(self) -> usize {
        match self {
            QuadraticSolid::Tetra10 => 4,
            QuadraticSolid::Penta15 => 6,
            QuadraticSolid::Hexa20 => 8,
        }
    }

    /// The edges (corner pairs) the mid-side nodes sit on, in card order.
    pub fn edges(self) -> &'static [(usize, usize)] {
        match self {
            QuadraticSolid::Tetra10 => &TETRA_EDGES,
            QuadraticSolid::Penta15 => &PENTA_EDGES,
            QuadraticSolid::Hexa20 => &HEXA_EDGES,
        }
    }
}

/// Tetrahedron: value and gradient of `L_i` products from barycentric coordinates.
fn tetra10(p: Vec3) -> (Vec<f64>, Vec<[f64; 3]>) {
    let l = [1.0 - p[0] - p[1] - p[2], p[0], p[1], p[2]];
    let dl = [[-1.0, -1.0, -1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut n: Vec<f64> = l.iter().map(|li| li * (2.0 * li - 1.0)).collect();
    let mut dn: Vec<[f64; 3]> = (0..4).map(|i| dl[i].map(|d| (4.0 * l[i] - 1.0) * d)).collect();
    for &(i, j) in &TETRA_EDGES {
        n.push(4.0 * l[i] * l[j]);
        dn.push([0, 1, 2].map(|k| 4.0 * (l[j] * dl[i][k] + l[i] * dl[j][k])));
    }
    (n, dn)
}

/// Wedge: triangle coordinates (ξ, η) × ζ.
fn penta15(p: Vec3) -> (Vec<f64>, Vec<[f64; 3]>) {
    let z = p[2];
    let l = [1.0 - p[0] - p[1], p[0], p[1]];
    let dl = [[-1.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    let (mut n, mut dn) = (Vec::with_capacity(15), Vec::with_capacity(15));
    for s in [-1.0, 1.0] {
        for i in 0..3 {
            let f = 0.5 * (2.0 * l[i] - 1.0) * (1.0 + s * z) - 0.5 * (1.0 - z * z);
            n.push(l[i] * f);
            let dfl = 1.0 + s * z; // ∂f/∂L_i
            let dfz = 0.5 * (2.0 * l[i] - 1.0) * s + z;
            dn.push([0, 1, 2].map(|k| dl[i][k] * (f + l[i] * dfl) + if k == 2 { l[i] * dfz } else { 0.0 }));
        }
    }
    let tri = |i: usize, j: usize, s: f64, n: &mut Vec<f64>, dn: &mut Vec<[f64; 3]>| {
        n.push(2.0 * l[i] * l[j] * (1.0 + s * z));
        dn.push([0, 1, 2].map(|k| {
            2.0 * (l[j] * dl[i][k] + l[i] * dl[j][k]) * (1.0 + s * z) + if k == 2 { 2.0 * l[i] * l[j] * s } else { 0.0 }
        }));
    };
    for (i, j) in [(0, 1), (1, 2), (2, 0)] {
        tri(i, j, -1.0, &mut n, &mut dn);
    }
    for i in 0..3 {
        n.push(l[i] * (1.0 - z * z));
        dn.push([0, 1, 2].map(|k| dl[i][k] * (1.0 - z * z) + if k == 2 { -2.0 * z * l[i] } else { 0.0 }));
    }
    for (i, j) in [(0, 1), (1, 2), (2, 0)] {
        tri(i, j, 1.0, &mut n, &mut dn);
    }
    (n, dn)
}

/// Serendipity hexahedron.
fn hexa20(p: Vec3) -> (Vec<f64>, Vec<[f64; 3]>) {
    let (mut n, mut dn) = (Vec::with_capacity(20), Vec::with_capacity(20));
    for a in HEXA_CORNERS {
        let f = [0, 1, 2].map(|k| 1.0 + p[k] * a[k]);
        let s = (0..3).map(|k| p[k] * a[k]).sum::<f64>() - 2.0;
        let prod = f[0] * f[1] * f[2];
        n.push(0.125 * prod * s);
        dn.push([0, 1, 2].map(|j| 0.125 * a[j] * (prod / f[j] * s + prod)));
    }
    for &(i, j) in &HEXA_EDGES {
        let a: [f64; 3] = [0, 1, 2].map(|k| 0.5 * (HEXA_CORNERS[i][k] + HEXA_CORNERS[j][k]));
        let f = [0, 1, 2].map(|k| if a[k] == 0.0 { 1.0 - p[k] * p[k] } else { 1.0 + p[k] * a[k] });
        let df = [0, 1, 2].map(|k| if a[k] == 0.0 { -2.0 * p[k] } else { a[k] });
        n.push(0.25 * f[0] * f[1] * f[2]);
        dn.push([0.25 * df[0] * f[1] * f[2], 0.25 * f[0] * df[1] * f[2], 0.25 * f[0] * f[1] * df[2]]);
    }
    (n, dn)
}

/// Gauss–Legendre points and weights on [−1, 1].
fn gauss(n: usize) -> Vec<(f64, f64)> {
    match n {
        3 => vec![(-0.774_596_669_241_483_4, 5.0 / 9.0), (0.0, 8.0 / 9.0), (0.774_596_669_241_483_4, 5.0 / 9.0)],
        _ => vec![
            (-0.861_136_311_594_052_6, 0.347_854_845_137_453_8),
            (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
            (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
            (0.861_136_311_594_052_6, 0.347_854_845_137_453_8),
        ],
    }
}

/// The integration rule of a shape (module docs).
fn rule(kind: QuadraticSolid) -> Vec<(Vec3, f64)> {
    let g3 = gauss(3);
    let unit4: Vec<(f64, f64)> = gauss(4).into_iter().map(|(x, w)| (0.5 * (1.0 + x), 0.5 * w)).collect();
    let mut out = Vec::new();
    match kind {
        QuadraticSolid::Hexa20 => {
            for &(a, wa) in &g3 {
                for &(b, wb) in &g3 {
                    for &(c, wc) in &g3 {
                        out.push(([a, b, c], wa * wb * wc));
                    }
                }
            }
        }
        QuadraticSolid::Tetra10 => {
            for &(u, wu) in &unit4 {
                for &(v, wv) in &unit4 {
                    for &(w, ww) in &unit4 {
                        let p = [u, v * (1.0 - u), w * (1.0 - u) * (1.0 - v)];
                        out.push((p, wu * wv * ww * (1.0 - u).powi(2) * (1.0 - v)));
                    }
                }
            }
        }
        QuadraticSolid::Penta15 => {
            for &(u, wu) in &unit4 {
                for &(v, wv) in &unit4 {
                    for &(z, wz) in &g3 {
                        out.push(([u, v * (1.0 - u), z], wu * wv * wz * (1.0 - u)));
                    }
                }
            }
        }
    }
    out
}

/// Stiffness and mass of a quadratic solid: `corners` and `midside` (`None` = blank, on
/// [`QuadraticSolid::edges`]) in basic; 3 DOFs per node, corners then the mid-side nodes given.
pub fn quadratic_solid(
    kind: QuadraticSolid,
    corners: &[Vec3],
    midside: &[Option<Vec3>],
    material: &Material,
    mass: MassFormulation,
) -> Result<ElementMatrices, GeometryError> {
    let edges = kind.edges();
    assert!(corners.len() == kind.n_corners() && midside.len() == edges.len(), "quadratic solid node counts");
    let x: Vec<Vec3> = corners
        .iter()
        .copied()
        .chain(
            edges
                .iter()
                .zip(midside)
                .map(|(&(a, b), m)| m.unwrap_or_else(|| [0, 1, 2].map(|k| 0.5 * (corners[a][k] + corners[b][k])))),
        )
        .collect();
    let shape: super::solid::ShapeFn = match kind {
        QuadraticSolid::Tetra10 => tetra10,
        QuadraticSolid::Penta15 => penta15,
        QuadraticSolid::Hexa20 => hexa20,
    };
    let r = rule(kind);
    let mut el = solid(&x, shape, &r, &r, false, material, MassFormulation::Consistent)?;
    let present: Vec<bool> = midside.iter().map(Option::is_some).collect();
    el = drop_missing_midside(el, corners.len(), edges, &present);
    if mass == MassFormulation::Lumped {
        el.mass = hrz_lumped(&el.mass, 3);
    }
    Ok(el)
}

/// HRZ lumping: the diagonal of each translation scaled to that translation's total mass.
fn hrz_lumped(m: &crate::fem::dense::Mat, dofs_per_node: usize) -> crate::fem::dense::Mat {
    let n = m.rows();
    let mut out = crate::fem::dense::Mat::zeros(n, n);
    for c in 0..dofs_per_node {
        let idx: Vec<usize> = (c..n).step_by(dofs_per_node).collect();
        let total: f64 = idx.iter().flat_map(|&i| idx.iter().map(move |&j| (i, j))).map(|(i, j)| m[(i, j)]).sum();
        let diag: f64 = idx.iter().map(|&i| m[(i, i)]).sum();
        if diag > 0.0 {
            idx.iter().for_each(|&i| out[(i, i)] = m[(i, i)] * total / diag);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::element::solid::tests::{patch, steel};

    fn mids(corners: &[Vec3], edges: &[(usize, usize)], keep: impl Fn(usize) -> bool) -> Vec<Option<Vec3>> {
        edges
            .iter()
            .enumerate()
            .map(|(k, &(a, b))| keep(k).then(|| [0, 1, 2].map(|i| 0.5 * (corners[a][i] + corners[b][i]))))
            .collect()
    }

    fn nodes(corners: &[Vec3], midside: &[Option<Vec3>]) -> Vec<Vec3> {
        corners.iter().copied().chain(midside.iter().flatten().copied()).collect()
    }

    /// Rigid-body modes, the uniform-strain patch test and the element mass, with every
    /// mid-side node and with some blank, on distorted shapes; the shape functions sum to one.
    #[test]
    fn patch_rigid_modes_and_mass() {
        let hexa = [
            [0.0, 0.0, 0.0],
            [1.1, 0.0, 0.1],
            [1.0, 1.0, 0.0],
            [0.0, 0.9, 0.0],
            [0.0, 0.1, 1.0],
            [1.0, 0.0, 1.1],
            [1.1, 1.0, 1.0],
            [0.1, 1.0, 0.9],
        ];
        let tetra = [[0.0, 0.0, 0.0], [1.0, 0.1, 0.0], [0.2, 1.2, 0.0], [0.1, 0.3, 0.9]];
        let penta =
            [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.1, 1.0, 0.0], [0.0, 0.1, 1.0], [1.0, 0.0, 1.1], [0.0, 1.0, 1.0]];
        for (kind, c) in [
            (QuadraticSolid::Hexa20, &hexa[..]),
            (QuadraticSolid::Tetra10, &tetra[..]),
            (QuadraticSolid::Penta15, &penta[..]),
        ] {
            // Volume from the linear element (same straight-edged geometry).
            let linear = match kind {
                QuadraticSolid::Hexa20 => super::super::hexa8::hexa8(&hexa, &steel(), MassFormulation::Lumped),
                QuadraticSolid::Tetra10 => super::super::tetra4::tetra4(&tetra, &steel(), MassFormulation::Lumped),
                QuadraticSolid::Penta15 => super::super::penta6::penta6(&penta, &steel(), MassFormulation::Lumped),
            }
            .unwrap();
            let volume = crate::fem::element::test_util::rigid_mass(&linear.mass, c, 3, 0) / 7800.0;
            for keep in [|_: usize| true, |k: usize| k % 3 != 1] {
                let m = mids(c, kind.edges(), keep);
                for mass in [MassFormulation::Consistent, MassFormulation::Lumped] {
                    let el = quadratic_solid(kind, c, &m, &steel(), mass).unwrap();
                    patch(&el, &nodes(c, &m), volume);
                    if mass == MassFormulation::Lumped {
                        assert!((0..el.mass.rows()).all(|i| el.mass[(i, i)] > 0.0), "{kind:?}: HRZ masses positive");
                    }
                }
            }
            let shapes: [super::super::solid::ShapeFn; 3] = [tetra10, penta15, hexa20];
            let shape = shapes[kind as usize];
            for p in [[0.1, 0.2, 0.3], [0.3, 0.1, -0.5]] {
                let (n, dn) = shape(p);
                assert!((n.iter().sum::<f64>() - 1.0).abs() < 1e-12);
                assert!((0..3).all(|k| dn.iter().map(|d| d[k]).sum::<f64>().abs() < 1e-12));
            }
        }
    }

    /// A cantilever of 10 CHEXA20 (one through the section), clamped at x = 0: the first
    /// bending frequency against Euler–Bernoulli, f = (1.8751²/2π) √(EI/(ρA L⁴)).
    #[test]
    fn hexa20_cantilever_against_beam_theory() {
        use crate::fem::{ModeRequest, Params, modes, resolve};
        let (l, h, n) = (2.0_f64, 0.1_f64, 10usize);
        let mut bulk = String::new();
        let mut id = 0;
        let mut grid = std::collections::HashMap::new();
        let mut g = |x: f64, y: f64, z: f64, bulk: &mut String| -> u32 {
            let key = ((x * 1e6) as i64, (y * 1e6) as i64, (z * 1e6) as i64);
            *grid.entry(key).or_insert_with(|| {
                id += 1;
                let fix = if x == 0.0 { "123" } else { "" };
                bulk.push_str(&format!("GRID,{id},,{x:?},{y:?},{z:?},,{fix}\n"));
                id
            })
        };
        for e in 0..n {
            let (x0, x1) = (e as f64 * l / n as f64, (e + 1) as f64 * l / n as f64);
            let c: Vec<[f64; 3]> = HEXA_CORNERS
                .iter()
                .map(|p| [if p[0] < 0.0 { x0 } else { x1 }, 0.5 * h * (1.0 + p[1]), 0.5 * h * (1.0 + p[2])])
                .collect();
            let mut ids: Vec<u32> = c.iter().map(|p| g(p[0], p[1], p[2], &mut bulk)).collect();
            for &(a, b) in &HEXA_EDGES {
                let m = [0, 1, 2].map(|k| 0.5 * (c[a][k] + c[b][k]));
                ids.push(g(m[0], m[1], m[2], &mut bulk));
            }
            let f: Vec<String> = ids.iter().map(u32::to_string).collect();
            bulk.push_str(&format!(
                "CHEXA,{},1,{}\n,{}\n,{}\n",
                e + 1,
                f[..6].join(","),
                f[6..14].join(","),
                f[14..].join(",")
            ));
        }
        bulk.push_str("PSOLID,1,1\nMAT1,1,2.+11,,0.,7800.\n");
        let text = format!("SOL 103\nCEND\nBEGIN BULK\n{bulk}ENDDATA\n");
        let deck = crate::nastran::parse_deck_str(&text, "beam.bdf").unwrap_or_else(|e| panic!("{e}"));
        let model = resolve(&deck, &Params::default()).unwrap_or_else(|e| panic!("{e}"));
        let f = modes(&model, &ModeRequest::below_hz(30.0)).unwrap_or_else(|e| panic!("{e}")).frequencies_hz;
        let beam = 1.8751_f64.powi(2) / (2.0 * std::f64::consts::PI)
            * (2e11 * h.powi(4) / 12.0 / (7800.0 * h * h * l.powi(4))).sqrt();
        println!("CHEXA20 cantilever {f:?}, Euler-Bernoulli {beam}");
        assert_eq!(f.len(), 2, "{f:?}");
        for fi in f {
            assert!((fi / beam - 1.0).abs() < 0.01, "{fi} vs {beam}");
        }
    }
}
