//! Shift-invert block Lanczos with full M-reorthogonalisation, thick (Krylov–Schur) restart
//! and locking, for one shift $\sigma$.
//!
//! Operator $\mathrm{OP} = (K - \sigma M)^{-1} M$, self-adjoint in the $M$ inner product
//! $\langle x, y \rangle_M = x^\top M y$. An eigenpair $K x = \lambda M x$ is an eigenpair
//! $\mathrm{OP}\,x = \theta x$ with $\theta = 1 / (\lambda - \sigma)$, so the eigenvalues near
//! $\sigma$ become the dominant ones (Ericsson & Ruhe 1980; Grimes, Lewis & Simon 1994).
//!
//! Block recurrence, block size $b$, basis $V = [Q_1 \dots Q_j]$ with $V^\top M V = I$:
//! $W = \mathrm{OP}\, Q_j$; classical Gram–Schmidt against $V$ and the locked vectors, twice
//! (full reorthogonalisation, DGKS); then an $M$-orthonormal basis of the block by SVQB
//! (Stathopoulos & Wu 2002): $G = W^\top M W = U S U^\top$, $Q_{j+1} = W U S^{-1/2}$,
//! $R_j = S^{1/2} U^\top$. Rank-deficient directions (invariant subspace found, e.g. the
//! rigid-body modes) are replaced by random vectors; when even those have no $M$-norm left
//! (few DOFs with mass), they become zero columns with zero coupling. The projected matrix
//! $T = V^\top M\, \mathrm{OP}\, V$ is kept explicitly (upper triangle, from the Gram–Schmidt
//! coefficients), so that $\mathrm{OP}\,V = V T + Q_{j+1} R_j E_j^\top$ holds also after
//! restarts.
//!
//! Rayleigh–Ritz after every step: $T = S \Theta S^\top$, Ritz vectors $Y = V S$, residual
//! $\|\mathrm{OP}\,y_i - \theta_i y_i\|_M = \|R_j E_j^\top s_i\|_2$; converged when
//! $\le \mathrm{tol}\,|\theta_i|$. Wanted Ritz values are those with
//! $\lambda_i = \sigma + 1/\theta_i$ in the target interval, by decreasing $|\theta_i|$.
//!
//! Restart (basis full): converged wanted Ritz vectors are locked (moved to the deflation set;
//! every later vector is orthogonalised against them), the best remaining Ritz vectors are
//! kept with $T = \mathrm{diag}(\Theta)$, and the next block is $Q_{j+1}$. At the end of a run
//! the new locked vectors are purified, $x \leftarrow (\lambda - \sigma)\,\mathrm{OP}\,x$,
//! which removes components in $\ker M$ (massless DOFs) that the $M$ inner product cannot see.
//!
//! Singular $M$: every vector after the first application of OP lies in
//! $\mathrm{range}(\mathrm{OP})$, on which $\|\cdot\|_M$ is a norm when $K \succeq 0$ and
//! $\ker K \cap \ker M = \{0\}$; $\ker M$ components of random vectors are invisible to OP.

use crate::fem::eigen::Error;
use crate::fem::eigen::factor::ShiftedFactoriser;
use crate::fem::eigen::pencil::SymCsc;
use crate::fem::eigen::rng::SplitMix64;
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par, Side};

/// Locked eigenvectors (all shifts so far) and their eigenvalues.
pub(crate) struct Deflation {
    pub x: Mat<f64>,
    pub lambda: Vec<f64>,
}

impl Deflation {
    pub(crate) fn new(n: usize) -> Self {
        Self { x: Mat::zeros(n, 0), lambda: Vec::new() }
    }

    pub(crate) fn len(&self) -> usize {
        self.lambda.len()
    }

    fn push(&mut self, x: MatRef<'_, f64>, lambda: &[f64]) {
        let (n, old, k) = (self.x.nrows(), self.len(), lambda.len());
        self.x.resize_with(n, old + k, |i, j| x[(i, j - old)]);
        self.lambda.extend_from_slice(lambda);
    }

    /// Eigenvalues in $[lo, hi)$.
    pub(crate) fn count_in(&self, lo: f64, hi: f64) -> usize {
        self.lambda.iter().filter(|&&l| l >= lo && l < hi).count()
    }
}

/// What one Lanczos run should find.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Target {
    /// Interval $[lo, hi)$ in rad²/s² (`hi` may be infinite).
    pub lo: f64,
    pub hi: f64,
    /// Number of eigenvalues to converge in the interval (the largest $|\theta|$ first).
    pub n_wanted: usize,
}

/// Counters of one run.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct RunStats {
    pub n_steps: usize,
    pub n_operator_applications: usize,
    pub n_restarts: usize,
    pub n_locked: usize,
    /// Smallest unconverged in-interval Ritz value above the largest locked one.
    pub next_lambda: Option<f64>,
}

/// Shared context of the run.
pub(crate) struct Context<'a> {
    pub m: &'a SymCsc,
    pub par: Par,
    pub threads: usize,
    pub block_size: usize,
    pub max_basis: usize,
    pub tolerance: f64,
    pub max_restarts: usize,
}

/// $h = A^\top B$.
fn at_b(a: MatRef<'_, f64>, b: MatRef<'_, f64>, par: Par) -> Mat<f64> {
    let mut h = Mat::zeros(a.ncols(), b.ncols());
    matmul(h.as_mut(), Accum::Replace, a.transpose(), b, 1.0, par);
    h
}

/// $C \mathrel{-}= A H$.
fn sub_a_h(c: MatMut<'_, f64>, a: MatRef<'_, f64>, h: MatRef<'_, f64>, par: Par) {
    if a.ncols() > 0 {
        matmul(c, Accum::Add, a, h, -1.0, par);
    }
}

/// Fills `w` with random numbers in $[-1, 1)$ and returns it.
fn random_block(n: usize, b: usize, rng: &mut SplitMix64) -> Mat<f64> {
    let mut w = Mat::zeros(n, b);
    for j in 0..b {
        for i in 0..n {
            w[(i, j)] = rng.next_signed_unit();
        }
    }
    w
}

/// Result of [`orthonormalise`]: `w_in = V h + W_out r` (deflation components dropped).
struct Orth {
    h: Mat<f64>,
    r: Mat<f64>,
    /// Directions still missing after all passes (returned as zero columns).
    n_deficient: usize,
}

/// $M$-orthonormalises the block `w` (with `mw` = $M w$ on entry and exit) against the
/// deflation set, the basis `v`, and internally: two classical Gram–Schmidt passes, SVQB, and
/// one more pass + SVQB only if SVQB had to amplify a direction by more than $10^4$ or
/// rank-deficient directions were replaced by random vectors. $M w$ is recomputed after each
/// pass (a sparse product is cheaper than updating a stored $MV$, and needs no storage).
fn orthonormalise(
    w: &mut Mat<f64>,
    mw: &mut Mat<f64>,
    defl: &Deflation,
    v: MatRef<'_, f64>,
    ctx: &Context<'_>,
    rng: &mut SplitMix64,
) -> Result<Orth, Error> {
    let (n, b) = (w.nrows(), w.ncols());
    let par = ctx.par;
    let mut h = Mat::<f64>::zeros(v.ncols(), b);
    let mut c = Mat::<f64>::identity(b, b);
    let ref_norm2 = (0..b).map(|j| w.col(j).transpose() * mw.col(j)).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
    let mut n_deficient = 0;
    for pass in 0..5 {
        let n_gs = if pass == 0 { 2 } else { 1 };
        for gs in 0..n_gs {
            if gs > 0 {
                *mw = ctx.m_times(w.as_ref());
            }
            if defl.len() > 0 {
                let g = at_b(defl.x.as_ref(), mw.as_ref(), par);
                sub_a_h(w.as_mut(), defl.x.as_ref(), g.as_ref(), par);
            }
            if v.ncols() > 0 {
                let g = at_b(v, mw.as_ref(), par);
                sub_a_h(w.as_mut(), v, g.as_ref(), par);
                h += &g * &c;
            }
        }
        *mw = ctx.m_times(w.as_ref());
        // SVQB.
        let mut gram = at_b(w.as_ref(), mw.as_ref(), par);
        gram = faer::Scale(0.5) * (&gram + gram.transpose());
        let evd = gram
            .self_adjoint_eigen(Side::Lower)
            .map_err(|e| Error::Internal(format!("SVQB eigen decomposition failed: {e:?}")))?;
        let (u, s) = (evd.U(), evd.S().column_vector());
        let mut scale = Mat::<f64>::zeros(b, b);
        let mut r = Mat::<f64>::zeros(b, b);
        let mut deficient = Vec::new();
        // Threshold: directions whose M-norm is below 1e-10 of the input are noise.
        let floor = 1e-20 * ref_norm2;
        for i in 0..b {
            if s[i] > floor {
                let sq = s[i].sqrt();
                for k in 0..b {
                    scale[(k, i)] = u[(k, i)] / sq;
                    r[(i, k)] = sq * u[(k, i)];
                }
            } else {
                deficient.push(i);
            }
        }
        *w = &*w * &scale;
        *mw = &*mw * &scale;
        c = &r * &c;
        n_deficient = deficient.len();
        let s_min = (0..b).map(|i| s[i]).fold(f64::INFINITY, f64::min);
        if n_deficient == 0 && (pass >= 1 || s_min > 1e-8 * ref_norm2) {
            break;
        }
        if n_deficient > 0 && pass < 4 {
            let fresh = random_block(n, n_deficient, rng);
            let m_fresh = ctx.m_times(fresh.as_ref());
            for (k, &i) in deficient.iter().enumerate() {
                w.col_mut(i).copy_from(fresh.col(k));
                mw.col_mut(i).copy_from(m_fresh.col(k));
            }
        }
    }
    // Directions that stayed deficient (the M-span of the space is exhausted, e.g. when few
    // DOFs carry mass): zero columns with zero coupling rows; OP maps them to zero again.
    if n_deficient > 0 {
        let gram = at_b(w.as_ref(), mw.as_ref(), par);
        for i in 0..b {
            if !(gram[(i, i)] > 0.5) {
                w.col_mut(i).fill(0.0);
                mw.col_mut(i).fill(0.0);
                c.row_mut(i).fill(0.0);
            }
        }
    }
    Ok(Orth { h, r: c, n_deficient })
}

impl Context<'_> {
    fn m_times(&self, x: MatRef<'_, f64>) -> Mat<f64> {
        self.m.times(x, self.threads)
    }
}

/// Ritz pairs of the projected matrix.
struct Ritz {
    theta: Vec<f64>,
    lambda: Vec<f64>,
    s: Mat<f64>,
    residual: Vec<f64>,
}

fn rayleigh_ritz(t: MatRef<'_, f64>, r: MatRef<'_, f64>, sigma: f64) -> Result<Ritz, Error> {
    let m = t.nrows();
    let b = r.ncols();
    let evd = t
        .self_adjoint_eigen(Side::Upper)
        .map_err(|e| Error::Internal(format!("Rayleigh-Ritz eigen decomposition failed: {e:?}")))?;
    let s = evd.U().to_owned();
    let theta: Vec<f64> = evd.S().column_vector().iter().copied().collect();
    let lambda = theta.iter().map(|&th| if th != 0.0 { sigma + 1.0 / th } else { f64::INFINITY }).collect();
    let tail = s.as_ref().subrows(m - b, b);
    let rs = r * tail;
    let residual = (0..m).map(|i| rs.col(i).norm_l2()).collect();
    Ok(Ritz { theta, lambda, s, residual })
}

/// An `n` × `m` zero matrix, or [`Error::OutOfMemory`] instead of an allocation panic.
fn zeros_or_out_of_memory(n: usize, m: usize) -> Result<Mat<f64>, Error> {
    let mut v = Mat::<f64>::new();
    v.try_reserve(n, m).map_err(|_| Error::OutOfMemory {
        n_vectors: m,
        n_dof: n,
        gib: (n as f64) * (m as f64) * 8.0 / f64::from(1u32 << 30),
    })?;
    v.resize_with(n, m, |_, _| 0.0);
    Ok(v)
}

/// One Lanczos run at the factoriser's current shift. New locked vectors are appended to
/// `defl` (purified, with Rayleigh-quotient eigenvalues).
pub(crate) fn run(
    fact: &mut ShiftedFactoriser,
    k_mat: &SymCsc,
    defl: &mut Deflation,
    target: Target,
    ctx: &Context<'_>,
    rng: &mut SplitMix64,
) -> Result<RunStats, Error> {
    let sigma = fact.shift().ok_or_else(|| Error::Internal("Lanczos run without a factor".into()))?;
    let n = ctx.m.n;
    let mut stats = RunStats::default();
    let free = n.saturating_sub(defl.len());
    let b = ctx.block_size.min((free / 4).max(1));
    let m_max = (ctx.max_basis.min(free) / b * b).max(b);
    if free == 0 || target.n_wanted == 0 || m_max < 2 * b {
        return Ok(stats);
    }
    let first_locked = defl.len();
    let mut v = zeros_or_out_of_memory(n, m_max)?;
    let mut t = zeros_or_out_of_memory(m_max, m_max)?;

    // Start block.
    let mut w = random_block(n, b, rng);
    let mut mw = ctx.m_times(w.as_ref());
    orthonormalise(&mut w, &mut mw, defl, v.as_ref().subcols(0, 0), ctx, rng)?;
    v.as_mut().subcols_mut(0, b).copy_from(&w);
    // M times the last block of the basis (right-hand side of the next solve).
    let mut mq = mw;
    let mut m = b;
    let mut stagnant_cycles = 0;
    let mut locked_this_cycle = 0;
    let in_interval = |l: f64| l >= target.lo && l < target.hi;

    loop {
        // Expand the last block.
        let mut w = mq.clone();
        fact.solve_in_place(w.as_mut());
        stats.n_steps += 1;
        stats.n_operator_applications += b;
        let mut mw = ctx.m_times(w.as_ref());
        let orth = orthonormalise(&mut w, &mut mw, defl, v.as_ref().subcols(0, m), ctx, rng)?;
        t.as_mut().submatrix_mut(0, m - b, m, b).copy_from(&orth.h);
        let ritz = rayleigh_ritz(t.as_ref().submatrix(0, 0, m, m), orth.r.as_ref(), sigma)?;
        // The whole block is deficient: the Krylov space is invariant, residuals are exact.
        let exhausted = orth.n_deficient == b;

        // Wanted: in-interval by decreasing |theta|.
        let mut order: Vec<usize> = (0..m).collect();
        order.sort_by(|&i, &j| ritz.theta[j].abs().total_cmp(&ritz.theta[i].abs()));
        let converged = |i: usize| ritz.residual[i] <= ctx.tolerance * ritz.theta[i].abs();
        let n_need = target.n_wanted.saturating_sub(stats.n_locked);
        let wanted: Vec<usize> = order.iter().copied().filter(|&i| in_interval(ritz.lambda[i])).take(n_need).collect();
        let done = wanted.len() == n_need && wanted.iter().all(|&i| converged(i));
        let full = m + b > m_max;
        if done || exhausted || full {
            // Lock converged in-interval Ritz vectors (all of them when done).
            let lock: Vec<usize> = if done {
                wanted.clone()
            } else {
                order.iter().copied().filter(|&i| in_interval(ritz.lambda[i]) && converged(i)).collect()
            };
            if !lock.is_empty() {
                let s_lock = Mat::from_fn(m, lock.len(), |r, c| ritz.s[(r, lock[c])]);
                let y = v.as_ref().subcols(0, m) * &s_lock;
                let lambdas: Vec<f64> = lock.iter().map(|&i| ritz.lambda[i]).collect();
                defl.push(y.as_ref(), &lambdas);
                stats.n_locked += lock.len();
                locked_this_cycle += lock.len();
            }
            let max_locked = defl.lambda[first_locked..].iter().copied().fold(f64::NEG_INFINITY, f64::max);
            stats.next_lambda = order
                .iter()
                .map(|&i| ritz.lambda[i])
                .filter(|&l| in_interval(l) && l > max_locked && !lock.iter().any(|&i| ritz.lambda[i] == l))
                .reduce(f64::min);
            if done || exhausted {
                break;
            }
            // Restart.
            let any_unconverged_wanted = order.iter().any(|&i| in_interval(ritz.lambda[i]) && !converged(i));
            if locked_this_cycle == 0 && !any_unconverged_wanted {
                stagnant_cycles += 1;
            } else {
                stagnant_cycles = 0;
            }
            locked_this_cycle = 0;
            if stagnant_cycles >= 2 || stats.n_restarts >= ctx.max_restarts {
                break;
            }
            stats.n_restarts += 1;
            let n_need = target.n_wanted.saturating_sub(stats.n_locked);
            let keep_target = (n_need + n_need / 2 + b).max(m_max / 2).min(m_max - 2 * b);
            // Priority: unlocked in-interval first, then the rest, each by |theta|.
            let mut keep: Vec<usize> =
                order.iter().copied().filter(|i| !lock.contains(i) && in_interval(ritz.lambda[*i])).collect();
            keep.extend(order.iter().copied().filter(|i| !lock.contains(i) && !in_interval(ritz.lambda[*i])));
            keep.truncate(keep_target);
            let k = keep.len();
            let s_keep = Mat::from_fn(m, k, |r, c| ritz.s[(r, keep[c])]);
            let y = v.as_ref().subcols(0, m) * &s_keep;
            v.as_mut().subcols_mut(0, k).copy_from(&y);
            t.fill(0.0);
            for (c, &i) in keep.iter().enumerate() {
                t[(c, c)] = ritz.theta[i];
            }
            m = k;
        }
        v.as_mut().subcols_mut(m, b).copy_from(&w);
        mq = mw;
        m += b;
    }
    drop((v, t));
    purify(fact, k_mat, defl, first_locked, sigma, ctx, &mut stats)?;
    Ok(stats)
}

/// $x \leftarrow (\lambda - \sigma)\,\mathrm{OP}\,x$ for the locked vectors from `first` on,
/// then Rayleigh quotients $\lambda = x^\top K x / x^\top M x$ and $M$-normalisation.
fn purify(
    fact: &mut ShiftedFactoriser,
    k_mat: &SymCsc,
    defl: &mut Deflation,
    first: usize,
    sigma: f64,
    ctx: &Context<'_>,
    stats: &mut RunStats,
) -> Result<(), Error> {
    let k = defl.len() - first;
    if k == 0 {
        return Ok(());
    }
    let mut x = ctx.m_times(defl.x.as_ref().subcols(first, k));
    fact.solve_in_place(x.as_mut());
    stats.n_operator_applications += k;
    for j in 0..k {
        let s = defl.lambda[first + j] - sigma;
        x.col_mut(j).iter_mut().for_each(|e| *e *= s);
    }
    let mx = ctx.m_times(x.as_ref());
    let kx = k_mat.times(x.as_ref(), ctx.threads);
    for j in 0..k {
        let xmx = x.col(j).transpose() * mx.col(j);
        let xkx = x.col(j).transpose() * kx.col(j);
        if xmx > 0.0 {
            defl.lambda[first + j] = xkx / xmx;
            let inv = 1.0 / xmx.sqrt();
            x.col_mut(j).iter_mut().for_each(|e| *e *= inv);
        }
    }
    defl.x.as_mut().subcols_mut(first, k).copy_from(&x);
    Ok(())
}
