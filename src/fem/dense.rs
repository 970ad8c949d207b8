//! Small dense linear algebra for element-level work (row-major, a few dozen rows at most).
//!
//! Element matrices are tiny (at most 24 × 24, plus a few internal modes), so they are
//! built with plain loops over a row-major `Vec<f64>` instead of faer's dense types: no
//! allocation per operation beyond the result, and the kernels read like the textbook
//! formulas (`K += w·Bᵀ D B`, `Tᵀ K T`, static condensation).

use std::ops::{Index, IndexMut};

/// A dense row-major matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct Mat {
    rows: usize,
    cols: usize,
    data: Vec<f64>,
}

impl Mat {
    /// All-zero matrix of the given shape.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Self { rows, cols, data: vec![0.0; rows * cols] }
    }

    /// Identity of size `n`.
    pub fn identity(n: usize) -> Self {
        let mut m = Self::zeros(n, n);
        for i in 0..n {
            m[(i, i)] = 1.0;
        }
        m
    }

    /// Matrix from row slices.
    ///
    /// # Panics
    /// If the rows have unequal lengths (a programming error).
    #[track_caller]
    pub fn from_rows(rows: &[&[f64]]) -> Self {
        let cols = rows.first().map_or(0, |r| r.len());
        let mut m = Self::zeros(rows.len(), cols);
        for (i, r) in rows.iter().enumerate() {
            assert_eq!(r.len(), cols, "ragged rows");
            m.data[i * cols..(i + 1) * cols].copy_from_slice(r);
        }
        m
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Row-major entries.
    pub fn data(&self) -> &[f64] {
        &self.data
    }

    /// Row-major entries, mutable.
    pub fn data_mut(&mut self) -> &mut [f64] {
        &mut self.data
    }

    /// `self += w · Bᵀ D B` (self is n×n, B is r×n, D is r×r).
    #[track_caller]
    pub fn add_btdb(&mut self, b: &Mat, d: &Mat, w: f64) {
        assert!(b.cols == self.rows && self.rows == self.cols && d.rows == b.rows && d.cols == b.rows);
        let (r, n) = (b.rows, b.cols);
        // DB first (r×n), then Bᵀ(DB).
        let mut db = vec![0.0; r * n];
        for i in 0..r {
            for k in 0..r {
                let dik = d[(i, k)];
                if dik == 0.0 {
                    continue;
                }
                let brow = &b.data[k * n..(k + 1) * n];
                let out = &mut db[i * n..(i + 1) * n];
                for (o, bv) in out.iter_mut().zip(brow) {
                    *o += dik * bv;
                }
            }
        }
        for k in 0..r {
            let dbrow = &db[k * n..(k + 1) * n];
            for i in 0..n {
                let bki = w * b.data[k * n + i];
                if bki == 0.0 {
                    continue;
                }
                let out = &mut self.data[i * n..(i + 1) * n];
                for (o, v) in out.iter_mut().zip(dbrow) {
                    *o += bki * v;
                }
            }
        }
    }

    /// `self += w · aᵀ b` for row vectors `a`, `b` (outer product).
    #[track_caller]
    pub fn add_outer(&mut self, a: &[f64], b: &[f64], w: f64) {
        assert!(a.len() == self.rows && b.len() == self.cols);
        for (i, ai) in a.iter().enumerate() {
            if *ai == 0.0 {
                continue;
            }
            let out = &mut self.data[i * self.cols..(i + 1) * self.cols];
            for (o, bj) in out.iter_mut().zip(b) {
                *o += w * ai * bj;
            }
        }
    }

    /// Product `self · other`.
    #[track_caller]
    pub fn matmul(&self, other: &Mat) -> Mat {
        assert_eq!(self.cols, other.rows);
        let mut out = Mat::zeros(self.rows, other.cols);
        for i in 0..self.rows {
            for k in 0..self.cols {
                let a = self.data[i * self.cols + k];
                if a == 0.0 {
                    continue;
                }
                let orow = &other.data[k * other.cols..(k + 1) * other.cols];
                let out_row = &mut out.data[i * other.cols..(i + 1) * other.cols];
                for (o, b) in out_row.iter_mut().zip(orow) {
                    *o += a * b;
                }
            }
        }
        out
    }

    /// A new matrix, the transpose of this one.
    pub fn transpose(&self) -> Mat {
        let mut out = Mat::zeros(self.cols, self.rows);
        for i in 0..self.rows {
            for j in 0..self.cols {
                out[(j, i)] = self[(i, j)];
            }
        }
        out
    }

    /// Matrix–vector product.
    #[track_caller]
    pub fn mul_vec(&self, x: &[f64]) -> Vec<f64> {
        assert_eq!(x.len(), self.cols);
        (0..self.rows)
            .map(|i| self.data[i * self.cols..(i + 1) * self.cols].iter().zip(x).map(|(a, b)| a * b).sum())
            .collect()
    }

    /// Static condensation of the trailing `n_internal` rows/columns of a symmetric
    /// positive semi-definite matrix: `K_cc − K_ci K_ii⁻¹ K_ic`, by sequential elimination;
    /// a zero pivot (an internal mode without stiffness, e.g. a zero modulus) is skipped.
    pub fn condense_trailing(&self, n_internal: usize) -> Mat {
        let n = self.rows;
        let nc = n - n_internal;
        let mut work = self.clone();
        for r in nc..n {
            work.release(r);
        }
        let mut out = Mat::zeros(nc, nc);
        for i in 0..nc {
            out.data[i * nc..(i + 1) * nc].copy_from_slice(&work.data[i * n..i * n + nc]);
        }
        out.symmetrized()
    }

    /// Releases DOF `r` by static condensation (Gaussian elimination of row/column `r`),
    /// leaving row and column `r` zero; a zero pivot just zeroes them.
    pub fn release(&mut self, r: usize) {
        let n = self.rows;
        let p = self[(r, r)];
        let scale = (0..n).map(|i| self[(i, i)].abs()).fold(0.0, f64::max);
        if p.abs() > 1e-14 * scale {
            for i in 0..n {
                if i == r {
                    continue;
                }
                let f = self[(i, r)] / p;
                if f == 0.0 {
                    continue;
                }
                for j in 0..n {
                    if j != r {
                        self.data[i * n + j] -= f * self.data[r * n + j];
                    }
                }
            }
        }
        for i in 0..n {
            self[(i, r)] = 0.0;
            self[(r, i)] = 0.0;
        }
    }

    /// Largest $|a_{ij} - a_{ji}|$ relative to the largest $|a_{ij}|$ (0 for a zero matrix).
    pub fn asymmetry(&self) -> f64 {
        let scale = self.data.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        if !(scale > 0.0) {
            return 0.0;
        }
        let mut worst = 0.0_f64;
        for i in 0..self.rows {
            for j in i + 1..self.cols.min(self.rows) {
                worst = worst.max((self[(i, j)] - self[(j, i)]).abs());
            }
        }
        worst / scale
    }

    /// `(A + Aᵀ)/2`, removing round-off asymmetry.
    pub fn symmetrized(mut self) -> Mat {
        for i in 0..self.rows {
            for j in i + 1..self.cols {
                let s = 0.5 * (self[(i, j)] + self[(j, i)]);
                self[(i, j)] = s;
                self[(j, i)] = s;
            }
        }
        self
    }

    /// Solves `self · X = B` by Gaussian elimination with partial pivoting (small dense
    /// systems); `None` if a pivot is zero relative to the matrix scale.
    pub fn solve(&self, b: &Mat) -> Option<Mat> {
        let n = self.rows;
        assert_eq!(n, self.cols);
        assert_eq!(b.rows, n);
        let m = b.cols;
        let mut a = self.clone();
        let mut x = b.clone();
        let scale = a.data.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
        if scale == 0.0 {
            return None;
        }
        for c in 0..n {
            let piv = (c..n).max_by(|&i, &j| a[(i, c)].abs().total_cmp(&a[(j, c)].abs()))?;
            if a[(piv, c)].abs() <= 1e-13 * scale {
                return None;
            }
            if piv != c {
                for j in 0..n {
                    a.data.swap(c * n + j, piv * n + j);
                }
                for j in 0..m {
                    x.data.swap(c * m + j, piv * m + j);
                }
            }
            let p = a[(c, c)];
            for i in c + 1..n {
                let f = a[(i, c)] / p;
                if f == 0.0 {
                    continue;
                }
                for j in c..n {
                    a.data[i * n + j] -= f * a.data[c * n + j];
                }
                for j in 0..m {
                    x.data[i * m + j] -= f * x.data[c * m + j];
                }
            }
        }
        for c in (0..n).rev() {
            let p = a[(c, c)];
            for j in 0..m {
                let mut s = x[(c, j)];
                for k in c + 1..n {
                    s -= a[(c, k)] * x[(k, j)];
                }
                x[(c, j)] = s / p;
            }
        }
        Some(x)
    }

    /// Eigen-decomposition of a symmetric matrix by cyclic Jacobi rotations.
    /// Returns (eigenvalues ascending, eigenvectors as columns).
    pub fn sym_eigen(&self) -> (Vec<f64>, Mat) {
        let n = self.rows;
        let mut a = self.clone().symmetrized();
        let mut v = Mat::identity(n);
        for _sweep in 0..100 {
            let off: f64 = (0..n)
                .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
                .map(|(i, j)| a[(i, j)].powi(2))
                .sum();
            let diag: f64 = (0..n).map(|i| a[(i, i)].powi(2)).sum();
            if off <= 1e-30 * diag.max(f64::MIN_POSITIVE) {
                break;
            }
            for p in 0..n {
                for q in p + 1..n {
                    let apq = a[(p, q)];
                    if apq == 0.0 {
                        continue;
                    }
                    let theta = (a[(q, q)] - a[(p, p)]) / (2.0 * apq);
                    let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                    let t = if theta == 0.0 { 1.0 } else { t };
                    let c = 1.0 / (t * t + 1.0).sqrt();
                    let s = t * c;
                    for k in 0..n {
                        let akp = a[(k, p)];
                        let akq = a[(k, q)];
                        a[(k, p)] = c * akp - s * akq;
                        a[(k, q)] = s * akp + c * akq;
                    }
                    for k in 0..n {
                        let apk = a[(p, k)];
                        let aqk = a[(q, k)];
                        a[(p, k)] = c * apk - s * aqk;
                        a[(q, k)] = s * apk + c * aqk;
                    }
                    for k in 0..n {
                        let vkp = v[(k, p)];
                        let vkq = v[(k, q)];
                        v[(k, p)] = c * vkp - s * vkq;
                        v[(k, q)] = s * vkp + c * vkq;
                    }
                }
            }
        }
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&i, &j| a[(i, i)].total_cmp(&a[(j, j)]));
        let values = order.iter().map(|&i| a[(i, i)]).collect();
        let mut vecs = Mat::zeros(n, n);
        for (new, &old) in order.iter().enumerate() {
            for k in 0..n {
                vecs[(k, new)] = v[(k, old)];
            }
        }
        (values, vecs)
    }

    /// Row sums placed on the diagonal (row-sum mass lumping).
    pub fn row_sum_lumped(&self) -> Mat {
        let mut out = Mat::zeros(self.rows, self.cols);
        for i in 0..self.rows {
            out[(i, i)] = self.data[i * self.cols..(i + 1) * self.cols].iter().sum();
        }
        out
    }
}

impl Index<(usize, usize)> for Mat {
    type Output = f64;
    #[inline]
    fn index(&self, (i, j): (usize, usize)) -> &f64 {
        &self.data[i * self.cols + j]
    }
}

impl IndexMut<(usize, usize)> for Mat {
    #[inline]
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut f64 {
        &mut self.data[i * self.cols + j]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solve_and_condense() {
        let a = Mat::from_rows(&[&[4.0, 1.0, 0.5], &[1.0, 3.0, 0.2], &[0.5, 0.2, 2.0]]);
        let b = Mat::from_rows(&[&[1.0], &[2.0], &[3.0]]);
        let x = a.solve(&b).unwrap();
        let r = a.matmul(&x);
        for i in 0..3 {
            assert!((r[(i, 0)] - b[(i, 0)]).abs() < 1e-12);
        }
        // Condensing the last DOF equals releasing it.
        let c = a.condense_trailing(1);
        let mut rel = a.clone();
        rel.release(2);
        for i in 0..2 {
            for j in 0..2 {
                assert!((c[(i, j)] - rel[(i, j)]).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn jacobi_eigen() {
        let a = Mat::from_rows(&[&[2.0, -1.0, 0.0], &[-1.0, 2.0, -1.0], &[0.0, -1.0, 2.0]]);
        let (l, v) = a.sym_eigen();
        let exact = [2.0 - 2f64.sqrt(), 2.0, 2.0 + 2f64.sqrt()];
        for k in 0..3 {
            assert!((l[k] - exact[k]).abs() < 1e-12);
            let col: Vec<f64> = (0..3).map(|i| v[(i, k)]).collect();
            let av = a.mul_vec(&col);
            for i in 0..3 {
                assert!((av[i] - l[k] * col[i]).abs() < 1e-12);
            }
        }
    }
}
