//! Small dense least squares by the normal equations (Gauss–Jordan with partial
//! pivoting): enough for the handful of unknowns of a harmonic or friction fit.

/// Solve $\min\|X\beta - y\|$ for the columns `x` of the design matrix; returns $\beta$
/// and $(X^TX)^{-1}$, or `None` when the columns are (numerically) dependent.
pub fn solve(x: &[Vec<f64>], y: &[f64]) -> Option<(Vec<f64>, Vec<Vec<f64>>)> {
    let p = x.len();
    let normal: Vec<Vec<f64>> =
        (0..p).map(|i| (0..p).map(|j| x[i].iter().zip(&x[j]).map(|(u, v)| u * v).sum()).collect()).collect();
    let rhs: Vec<f64> = (0..p).map(|i| x[i].iter().zip(y).map(|(u, v)| u * v).sum()).collect();
    solve_normal(&normal, &rhs)
}

/// Solve the symmetric system $A\beta = b$ (the normal equations); returns $\beta$ and
/// $A^{-1}$, or `None` when $A$ is (numerically) singular.
pub fn solve_normal(normal: &[Vec<f64>], rhs: &[f64]) -> Option<(Vec<f64>, Vec<Vec<f64>>)> {
    let p = rhs.len();
    let mut a: Vec<Vec<f64>> = (0..p)
        .map(|i| {
            let mut row = normal[i].clone();
            row.extend((0..p).map(|j| if i == j { 1.0 } else { 0.0 }));
            row
        })
        .collect();
    let mut rhs = rhs.to_vec();
    let scale = (0..p).map(|i| a[i][i].abs()).fold(0.0, f64::max);
    for col in 0..p {
        let pivot = (col..p).max_by(|&r, &s| a[r][col].abs().total_cmp(&a[s][col].abs()))?;
        if !(a[pivot][col].abs() > 1e-13 * scale) {
            return None;
        }
        a.swap(col, pivot);
        rhs.swap(col, pivot);
        let d = a[col][col];
        for v in a[col].iter_mut() {
            *v /= d;
        }
        rhs[col] /= d;
        for r in 0..p {
            if r != col {
                let factor = a[r][col];
                if factor != 0.0 {
                    for c in 0..2 * p {
                        a[r][c] -= factor * a[col][c];
                    }
                    rhs[r] -= factor * rhs[col];
                }
            }
        }
    }
    let inverse = a.iter().map(|row| row[p..].to_vec()).collect();
    Some((rhs, inverse))
}

#[cfg(test)]
mod tests {
    #[test]
    fn recovers_a_line_exactly() {
        let t: Vec<f64> = (0..10).map(|i| i as f64).collect();
        let y: Vec<f64> = t.iter().map(|t| 3.0 - 2.0 * t).collect();
        let (beta, inv) = super::solve(&[vec![1.0; 10], t], &y).unwrap();
        assert!((beta[0] - 3.0).abs() < 1e-12 && (beta[1] + 2.0).abs() < 1e-12);
        // (XᵀX)⁻¹ of [1, t] for t = 0..9: Var factor of the slope is 1/Σ(t - t̄)² = 1/82.5.
        assert!((inv[1][1] - 1.0 / 82.5).abs() < 1e-12);
        assert!(super::solve(&[vec![1.0; 3], vec![2.0; 3]], &[1.0, 2.0, 3.0]).is_none());
    }
}
