//! Bilinear four-node quadrilateral: shape functions on the square $[-1, 1]^2$, the planar
//! Jacobian and the Cartesian derivatives shared by the CQUAD4 membrane and plate kernels.
//!
//! $N_i = \tfrac14(1 + \xi_i\xi)(1 + \eta_i\eta)$, corners $(\xi_i, \eta_i)$ counter-clockwise from
//! $(-1, -1)$; $J = \begin{bmatrix}x_{,\xi} & y_{,\xi}\\ x_{,\eta} & y_{,\eta}\end{bmatrix}$.

pub(crate) const GAUSS: [f64; 2] = [-0.577_350_269_189_625_8, 0.577_350_269_189_625_8];
const XI: [f64; 4] = [-1.0, 1.0, 1.0, -1.0];
const ETA: [f64; 4] = [-1.0, -1.0, 1.0, 1.0];

/// Bilinear shape functions and their natural derivatives at (ξ, η).
pub(crate) fn shape(xi: f64, eta: f64) -> ([f64; 4], [f64; 4], [f64; 4]) {
    let mut n = [0.0; 4];
    let mut dxi = [0.0; 4];
    let mut deta = [0.0; 4];
    for i in 0..4 {
        n[i] = 0.25 * (1.0 + XI[i] * xi) * (1.0 + ETA[i] * eta);
        dxi[i] = 0.25 * XI[i] * (1.0 + ETA[i] * eta);
        deta[i] = 0.25 * ETA[i] * (1.0 + XI[i] * xi);
    }
    (n, dxi, deta)
}

/// Jacobian [[x,ξ y,ξ],[x,η y,η]] of the planar map.
pub(crate) fn jacobian(xy: &[[f64; 2]; 4], dxi: &[f64; 4], deta: &[f64; 4]) -> [[f64; 2]; 2] {
    let mut j = [[0.0; 2]; 2];
    for i in 0..4 {
        j[0][0] += dxi[i] * xy[i][0];
        j[0][1] += dxi[i] * xy[i][1];
        j[1][0] += deta[i] * xy[i][0];
        j[1][1] += deta[i] * xy[i][1];
    }
    j
}

pub(crate) fn det2(j: &[[f64; 2]; 2]) -> f64 {
    j[0][0] * j[1][1] - j[0][1] * j[1][0]
}

/// Inverse of a 2×2 matrix with known determinant.
pub(crate) fn inv2(j: &[[f64; 2]; 2], det: f64) -> [[f64; 2]; 2] {
    [[j[1][1] / det, -j[0][1] / det], [-j[1][0] / det, j[0][0] / det]]
}

/// Cartesian derivatives (∂/∂x, ∂/∂y) from natural ones.
pub(crate) fn cart(jinv: &[[f64; 2]; 2], a_xi: f64, a_eta: f64) -> (f64, f64) {
    (jinv[0][0] * a_xi + jinv[0][1] * a_eta, jinv[1][0] * a_xi + jinv[1][1] * a_eta)
}

/// Mid-edge bubbles P5…P8 (edges 1–2, 2–3, 3–4, 4–1; 1 at the edge midpoint) and their
/// natural derivatives at (ξ, η).
pub(crate) fn bubbles(xi: f64, eta: f64) -> ([f64; 4], [f64; 4], [f64; 4]) {
    let (a, b) = (1.0 - xi * xi, 1.0 - eta * eta);
    let p = [0.5 * a * (1.0 - eta), 0.5 * (1.0 + xi) * b, 0.5 * a * (1.0 + eta), 0.5 * (1.0 - xi) * b];
    let pxi = [-xi * (1.0 - eta), 0.5 * b, -xi * (1.0 + eta), -0.5 * b];
    let peta = [-0.5 * a, -eta * (1.0 + xi), 0.5 * a, -eta * (1.0 - xi)];
    (p, pxi, peta)
}
