//! DKMQ plate bending: discrete Kirchhoff–Mindlin quadrilateral (Katili 1993), the CQUAD4
//! plate part.
//!
//! Rotations $\beta_x = \theta_y$, $\beta_y = -\theta_x$ ($u = z\beta_x$, $v = z\beta_y$) are
//! bilinear plus an incomplete quadratic term on each edge $k$ (corners $i \to j$, length
//! $L_k$, direction $(C_k, S_k)$):
//! $$\beta_x = \sum_i N_i\beta_{xi} + \sum_k P_k C_k \Delta\beta_k,\qquad
//!   \beta_y = \sum_i N_i\beta_{yi} + \sum_k P_k S_k \Delta\beta_k,$$
//! $P_5 = \tfrac12(1-\xi^2)(1-\eta)$, $P_6 = \tfrac12(1+\xi)(1-\eta^2)$, $P_7 = \tfrac12(1-\xi^2)(1+\eta)$,
//! $P_8 = \tfrac12(1-\xi)(1-\eta^2)$. The edge shear $\gamma_{sk}$ is constant, tied to the
//! bending moment by equilibrium, $\gamma_s = (D_{ss}/H_{ss})\,\beta_{s,ss} = -\tfrac23\phi_k\Delta\beta_k$
//! with $\phi_k = 12D_{ss}/(H_{ss}L_k^2)$ ($D_{ss} = v^T D v$, $v = [C^2, S^2, 2CS]$;
//! $H_{ss} = [C, S]\,H\,[C, S]^T$: the section's bending and shear stiffness along the edge, so
//! laminates are covered), and the edge integral $\int_k (w_{,s} + \beta_s - \gamma_s)\,ds = 0$ gives
//! $$\Delta\beta_k = \frac{-3}{2L_k(1+\phi_k)}\Big[w_j - w_i + \tfrac{L_k}{2}(\beta_{si} + \beta_{sj})\Big].$$
//! Curvatures $[\beta_{x,x},\ \beta_{y,y},\ \beta_{x,y} + \beta_{y,x}]$ and the shear field
//! (the edge values interpolated as covariant strains, as in MITC4) are evaluated at the
//! caller's Gauss points. Thin limit or no transverse shear flexibility ($\phi \to 0$): the
//! DKQ element. No shear locking; constant curvature is exact on any convex quadrilateral.
//!
//! Source: Katili, I. (1993), Int. J. Numer. Meth. Engng 36, 1885–1908, Eqs. (22)–(40).

use super::bilinear::{bubbles, cart, shape};

/// Edges as (start, end) corners, in the order of the bubbles P5…P8.
const EDGES: [(usize, usize); 4] = [(0, 1), (1, 2), (2, 3), (3, 0)];

/// Plate rows over the 12 plate DOFs (w, θx, θy per corner).
pub(crate) type PlateRow = [f64; 12];

/// The edge data of one element: what the curvature and shear rows need at any point.
pub(crate) struct Dkmq {
    /// Δβ_k as rows over the plate DOFs.
    delta_beta: [PlateRow; 4],
    /// Edge shear γ_sk as rows over the plate DOFs.
    edge_shear: [PlateRow; 4],
    /// (C_k, S_k, L_k) of each edge.
    dir: [(f64, f64, f64); 4],
}

impl Dkmq {
    /// Edge data for local corners `xy`, bending matrix `d` (N·m) and transverse shear matrix
    /// `h` (N/m; `None`: no shear flexibility, φ = 0).
    pub(crate) fn new(xy: &[[f64; 2]; 4], d: &[[f64; 3]; 3], h: Option<&[[f64; 2]; 2]>) -> Dkmq {
        let mut delta_beta = [[0.0; 12]; 4];
        let mut edge_shear = [[0.0; 12]; 4];
        let mut dir = [(0.0, 0.0, 0.0); 4];
        for (k, &(i, j)) in EDGES.iter().enumerate() {
            let (dx, dy) = (xy[j][0] - xy[i][0], xy[j][1] - xy[i][1]);
            let l = dx.hypot(dy);
            let (c, s) = (dx / l, dy / l);
            dir[k] = (c, s, l);
            let v = [c * c, s * s, 2.0 * c * s];
            let d_ss: f64 = (0..3).map(|p| (0..3).map(|q| v[p] * d[p][q] * v[q]).sum::<f64>()).sum();
            let phi = h.map_or(0.0, |h| {
                let h_ss = c * c * h[0][0] + 2.0 * c * s * h[0][1] + s * s * h[1][1];
                12.0 * d_ss / (h_ss * l * l)
            });
            let f = -1.5 / (l * (1.0 + phi));
            let a = &mut delta_beta[k];
            // β_s = C β_x + S β_y = C θy − S θx.
            for n in [i, j] {
                a[3 * n + 1] += f * 0.5 * l * -s;
                a[3 * n + 2] += f * 0.5 * l * c;
            }
            a[3 * j] += f;
            a[3 * i] -= f;
            edge_shear[k] = a.map(|v| -2.0 / 3.0 * phi * v);
        }
        Dkmq { delta_beta, edge_shear, dir }
    }

    /// Curvature rows (κx, κy, κxy) and transverse shear rows (γxz, γyz) at (ξ, η), with the
    /// inverse Jacobian `jinv` there.
    pub(crate) fn rows(&self, xi: f64, eta: f64, jinv: &[[f64; 2]; 2]) -> ([PlateRow; 3], [PlateRow; 2]) {
        let (_, dxi, deta) = shape(xi, eta);
        let (_, pxi, peta) = bubbles(xi, eta);
        let mut b = [[0.0; 12]; 3];
        for n in 0..4 {
            let (nx, ny) = cart(jinv, dxi[n], deta[n]);
            // β_x = θy, β_y = −θx.
            b[0][3 * n + 2] += nx;
            b[1][3 * n + 1] -= ny;
            b[2][3 * n + 2] += ny;
            b[2][3 * n + 1] -= nx;
        }
        for e in 0..4 {
            let (px, py) = cart(jinv, pxi[e], peta[e]);
            let (c, s, _) = self.dir[e];
            for (col, v) in self.delta_beta[e].iter().enumerate() {
                b[0][col] += px * c * v;
                b[1][col] += py * s * v;
                b[2][col] += (py * c + px * s) * v;
            }
        }
        // Covariant edge strains: γ_ξ = ±γ_s L/2 on edges 5 (η = −1) and 7 (η = +1, run
        // backwards), γ_η on edges 6 (ξ = +1) and 8 (ξ = −1, backwards).
        let mut bs = [[0.0; 12]; 2];
        let g = |e: usize, sign: f64, col: usize| sign * self.edge_shear[e][col] * 0.5 * self.dir[e].2;
        for col in 0..12 {
            let gx = 0.5 * (1.0 - eta) * g(0, 1.0, col) + 0.5 * (1.0 + eta) * g(2, -1.0, col);
            let ge = 0.5 * (1.0 + xi) * g(1, 1.0, col) + 0.5 * (1.0 - xi) * g(3, -1.0, col);
            bs[0][col] = jinv[0][0] * gx + jinv[0][1] * ge;
            bs[1][col] = jinv[1][0] * gx + jinv[1][1] * ge;
        }
        (b, bs)
    }
}
