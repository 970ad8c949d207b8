//! Membrane with a true drilling rotation (CQUADR, CTRIAR): Allman's edge interpolation
//! with the Hughes–Brezzi skew-symmetric penalty.
//!
//! On each edge $k$ ($i \to j$, length $L_k$, outward normal $n_k$) the in-plane displacement
//! gets a quadratic term driven by the corner rotations $\theta_z$:
//! $$u = \sum_i N_i u_i + \sum_k P_k\, \tfrac{L_k}{8}(\theta_{zj} - \theta_{zi})\, n_k,$$
//! $P_k$ the mid-edge bubble (quadrilateral: $\tfrac12(1-\xi^2)(1\mp\eta)$, …; triangle:
//! $4L_iL_j$). The rotation field $\bar\theta = \sum_i N_i\theta_{zi}$ is tied to the continuum
//! rotation $\omega = \tfrac12(v_{,x} - u_{,y})$ by
//! $$\Pi = \tfrac12\int \varepsilon^T A\,\varepsilon\,dA + \tfrac12\,\gamma\int(\omega - \bar\theta)^2 dA,
//!   \qquad \gamma = G\,T,$$
//! both integrated exactly for the triangle (3-point rule) and 2×2 for the quadrilateral,
//! which leaves no spurious zero-energy mode. Rigid rotations ($\theta_z = \omega$ everywhere)
//! cost nothing; in-plane bending of a rectangle is exact for ν = 0 (the edges bend
//! quadratically), and a frame along an edge meets a rotation with physical stiffness
//! instead of the K6ROT penalty.
//!
//! Sources: Allman, D. J. (1984), Computers & Structures 19, 1–8; Hughes, T. J. R. &
//! Brezzi, F. (1989), CMAME 72, 105–121; Ibrahimbegovic, Taylor & Wilson (1990), IJNME 30,
//! 445–457, Eqs. (10)–(14).

use crate::fem::dense::Mat;

/// Shape data of a membrane at one integration point: corner functions and their Cartesian
/// derivatives, and the edge bubbles' Cartesian derivatives.
pub(crate) struct Point<const N: usize> {
    /// Corner shape functions.
    pub n: [f64; N],
    /// ∂N_i/∂x, ∂N_i/∂y.
    pub dn: [(f64, f64); N],
    /// ∂P_k/∂x, ∂P_k/∂y of the edge bubbles (edge k from corner k to k + 1).
    pub dp: [(f64, f64); N],
}

/// Membrane strain rows (εx, εy, γxy, 3 × `n_cols`) and the rotation mismatch row ω − θ̄
/// at `p`, for an N-corner element with local counter-clockwise corners `xy`, over the
/// element's 6 DOFs per corner (u, v, θz in columns 6i, 6i + 1, 6i + 5; `n_cols` ≥ 6N
/// leaves room for further columns).
pub(crate) fn rows<const N: usize>(xy: &[[f64; 2]; N], p: &Point<N>, n_cols: usize) -> (Mat, Vec<f64>) {
    let mut b = Mat::zeros(3, n_cols);
    let mut r = vec![0.0; n_cols];
    for i in 0..N {
        let (nx, ny) = p.dn[i];
        b[(0, 6 * i)] = nx;
        b[(1, 6 * i + 1)] = ny;
        b[(2, 6 * i)] = ny;
        b[(2, 6 * i + 1)] = nx;
        r[6 * i] = -0.5 * ny;
        r[6 * i + 1] = 0.5 * nx;
        r[6 * i + 5] = -p.n[i];
    }
    for (e, &(px, py)) in p.dp.iter().enumerate() {
        // Edge e: corners e → e+1; the bubble adds (L/8)(θj − θi) n with n = (dy, −dx)/L,
        // i.e. u_e = cx P (θj − θi), v_e = cy P (θj − θi).
        let (i, j) = (e, (e + 1) % N);
        let (cx, cy) = ((xy[j][1] - xy[i][1]) / 8.0, -(xy[j][0] - xy[i][0]) / 8.0);
        for (node, sign) in [(j, 1.0), (i, -1.0)] {
            let c = 6 * node + 5;
            b[(0, c)] += sign * cx * px;
            b[(1, c)] += sign * cy * py;
            b[(2, c)] += sign * (cx * py + cy * px);
            r[c] += sign * 0.5 * (cy * px - cx * py);
        }
    }
    (b, r)
}
