//! Driver: Sturm counts, shifts, Lanczos runs and the final Rayleigh–Ritz ([`solve_modes`]).
//!
//! 1. Sturm counts (inertia of $K - \sigma M$, see the `factor` module) at the upper bound
//!    $\sigma_b = (2\pi f_2)^2$ and at the lower bound $\sigma_a = (2\pi f_1)^2$, or, without
//!    V1, at a negative $\sigma_0 = -c\,\sigma_b$ below the rigid-body modes. The number of
//!    eigenvalues in $[\sigma_a, \sigma_b)$ is $N = \nu(\sigma_b) - \nu(\sigma_a)$.
//! 2. With V2 (and $N$ not above `max_modes_per_shift`): one Lanczos shift in the interval,
//!    $\sigma = \max(\sigma_a,0) + p\,(\sigma_b - \max(\sigma_a,0))$ ($p$ = `shift_position`;
//!    $p = 0$ reuses the factor at $\sigma_a$), run until $N$ eigenvalues of the interval have
//!    converged. If a run ends with fewer (a multiple eigenvalue of multiplicity above the block
//!    size, for instance), a new run starts from a fresh random block, the found modes deflated.
//! 3. Otherwise (ND only, or too many modes): bottom-up sweep (NASTRAN-style shifts). At the
//!    current lower edge $a$, a run converges the lowest $k$ eigenvalues above $a$; the segment
//!    end $b$ is put between the highest found eigenvalue and the next Ritz value, and the Sturm
//!    count $\nu(b) - \nu(a)$ must equal the number found in $[a, b)$ (else rerun with the
//!    factor at $b$ and the found modes deflated); then $a \leftarrow b$.
//! 4. Final Rayleigh–Ritz of $(K, M)$ on the span $X$ of all locked vectors:
//!    $X^\top K X\, z = \lambda\, X^\top M X\, z$ (dense), $\Phi = X Z$, so that
//!    $\Phi^\top M \Phi = I$ to rounding; modes sorted ascending and cut to the request.
//!
//! 5. Recovery: when the Lanczos solve ends short of its Sturm count, or every shift is
//!    singular (a motion with neither stiffness nor mass), a model of at most
//!    `dense_max_dof` DOFs is solved densely (`dense` module: every finite eigenpair,
//!    massless DOFs condensed, mechanisms reported), and the dense count in the band is
//!    checked against the Sturm count where one was taken. The diagnostics say which method
//!    gave the modes and why.
//!
//! Residual per mode: $\rho_i = \|K\phi_i - \lambda_i M\phi_i\|_2 / \|K\phi_i\|_2$ for elastic
//! modes; for rigid-body modes ($f_i <$ `rigid_body_max_hz`, where $K\phi \approx 0$) the
//! denominator is $\lambda_\mathrm{band}\|M\phi_i\|_2$ with $\lambda_\mathrm{band}$ the largest
//! of $|\sigma_0|$ and the returned $|\lambda_i|$.
//! Frequencies $f = \sqrt{\max(\lambda, 0)}/2\pi$: round-off negative rigid-body eigenvalues
//! give 0 Hz (the eigenvalue itself is reported unchanged).

use crate::fem::eigen::dense::dense_modes;
use crate::fem::eigen::factor::ShiftedFactoriser;
use crate::fem::eigen::lanczos::{self, Context, Deflation, RunStats, Target};
use crate::fem::eigen::pencil::SymmetricPencil;
use crate::fem::eigen::rng::SplitMix64;
use crate::fem::eigen::{EigenParams, Error, ModeRequest};
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatRef, Side};

/// Smallest default Lanczos basis (vectors), so that reruns for a few missing modes still
/// have room to converge.
const MIN_BASIS: usize = 40;

/// Mass-normalised modes, ascending.
#[derive(Clone, Debug)]
pub struct Modes {
    /// $\lambda_i = \omega_i^2$ (rad²/s²), ascending.
    pub eigenvalues_rad2_s2: Vec<f64>,
    /// $f_i = \sqrt{\max(\lambda_i, 0)} / 2\pi$ (Hz).
    pub frequencies_hz: Vec<f64>,
    /// Mode shapes $\Phi$ ($n_\mathrm{dof} \times n_\mathrm{modes}$), $\Phi^\top M \Phi = I$.
    pub shapes: Mat<f64>,
    /// Relative residual $\rho_i$ of each mode (see the module docs).
    pub relative_residuals: Vec<f64>,
    /// How the solve went.
    pub diagnostics: Diagnostics,
}

/// Why the solver stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Termination {
    /// Every Sturm count matched the modes found.
    Converged,
    /// A Sturm count still disagreed after `max_sturm_reruns` extra runs (or the restart
    /// limit); the modes found are returned.
    SturmMismatch {
        /// Eigenvalues the Sturm counts say are in the checked interval.
        expected: usize,
        /// Modes found there.
        found: usize,
    },
}

/// Which method gave the modes.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Method {
    /// Shift-invert block Lanczos with Sturm checks.
    Lanczos,
    /// A second Lanczos solve (twice the block size, three times the reruns, another start
    /// block) after the first fell short (`because`).
    LanczosRetry {
        /// What the first solve reported.
        because: String,
    },
    /// Dense solve of every finite eigenpair, after the Lanczos solve fell short (`because`).
    Dense {
        /// What the Lanczos solve reported.
        because: String,
    },
}

/// Counters and checks of one [`solve_modes`] call.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct Diagnostics {
    /// Numeric $LDL^\top$ factorisations (Sturm counts and Lanczos shifts).
    pub n_factorisations: usize,
    /// Lanczos runs (one per shift, plus reruns after a Sturm mismatch).
    pub n_lanczos_runs: usize,
    /// Block Lanczos steps (each applies OP to one block).
    pub n_lanczos_steps: usize,
    /// Vectors to which $(K - \sigma M)^{-1} M$ was applied.
    pub n_operator_applications: usize,
    /// Thick restarts.
    pub n_restarts: usize,
    /// Lanczos shifts used (rad²/s²).
    pub shifts_rad2_s2: Vec<f64>,
    /// Sturm count $\nu(\sigma_b)$: eigenvalues below the (slightly nudged) upper bound; `None`
    /// without V2. After a dense recovery: the count at the band edge, or without V2 just
    /// above the highest mode returned (`None` when a mechanism makes that shift singular).
    pub sturm_count_below_max: Option<usize>,
    /// Sturm count at the lower bound ($\sigma_a$, or $\sigma_0 < 0$ without V1); nonzero
    /// without V1 means $K$ has negative eigenvalues below $\sigma_0$.
    pub sturm_count_below_min: usize,
    /// Lower Sturm shift (rad²/s²).
    pub lower_shift_rad2_s2: f64,
    /// Modes below `rigid_body_max_hz`.
    pub n_rigid_body_modes: usize,
    /// Largest $\rho_i$.
    pub max_relative_residual: f64,
    /// $\max_{ij} |(\Phi^\top M \Phi - I)_{ij}|$.
    pub max_orthonormality_error: f64,
    /// Stored entries of the factor $L$.
    pub factor_nnz: usize,
    /// Wall time of the symbolic analysis (ordering, elimination tree, supernodes), s.
    pub symbolic_time_s: f64,
    /// Wall time of all numeric factorisations, s.
    pub numeric_factorisation_time_s: f64,
    /// Wall time of the whole call, s.
    pub total_time_s: f64,
    /// Why the solve stopped: every requested mode converged, or what fell short.
    pub termination: Termination,
    /// Method that gave the modes.
    pub method: Method,
    /// Massless directions condensed out (infinite eigenvalues; dense method only).
    pub n_massless_condensed: usize,
    /// Mechanisms (motions with neither stiffness nor mass, left out of the modes): the
    /// analysis DOFs each moves, ascending (dense method only).
    pub mechanisms: Vec<Vec<usize>>,
}

/// Extracts the modes of $K x = \lambda M x$ selected by `request` (EIGRL V1/V2/ND).
///
/// # Example
/// ```
/// use nrev::fem::eigen::{EigenParams, ModeRequest, Storage, SymmetricPencil, solve_modes};
/// use faer::sparse::{SparseColMat, Triplet};
/// // Fixed-fixed chain of 50 unit masses and unit springs (lower triangles).
/// let n = 50;
/// let mut k = Vec::new();
/// let mut m = Vec::new();
/// for i in 0..n {
///     k.push(Triplet::new(i, i, 2.0));
///     if i + 1 < n { k.push(Triplet::new(i + 1, i, -1.0)); }
///     m.push(Triplet::new(i, i, 1.0));
/// }
/// let k = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &k)?;
/// let m = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &m)?;
/// let pencil = SymmetricPencil::new(k.as_ref(), m.as_ref(), Storage::Lower)?;
/// let modes = solve_modes(&pencil, &ModeRequest::lowest(3), &EigenParams::default())?;
/// let exact = 2.0 - 2.0 * (std::f64::consts::PI / (n as f64 + 1.0)).cos();
/// assert!((modes.eigenvalues_rad2_s2[0] - exact).abs() < 1e-10);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn solve_modes(pencil: &SymmetricPencil, request: &ModeRequest, params: &EigenParams) -> Result<Modes, Error> {
    let start = std::time::Instant::now();
    params.validate()?;
    let req = request.resolve()?;
    let short = |m: &Modes| match m.diagnostics.termination {
        Termination::Converged => None,
        Termination::SturmMismatch { expected, found } => {
            Some(format!("Lanczos found {found} of {expected} modes (Sturm check)"))
        }
    };
    let lanczos = lanczos_modes(pencil, request, params, start);
    let first_short = lanczos.as_ref().ok().and_then(short);
    if let Some(because) = &first_short {
        // Block restart: a larger block finds clusters a smaller one misses. Kept only if it
        // meets its Sturm count.
        let retry = EigenParams {
            block_size: (2 * params.block_size).min(64),
            max_sturm_reruns: 3 * params.max_sturm_reruns.max(1),
            max_restarts: 2 * params.max_restarts.max(1),
            seed: params.seed ^ 0x9E37_79B9_7F4A_7C15,
            ..params.clone()
        };
        if let Ok(mut m) = lanczos_modes(pencil, request, &retry, start)
            && m.diagnostics.termination == Termination::Converged
        {
            m.diagnostics.method = Method::LanczosRetry { because: because.clone() };
            return Ok(m);
        }
    }
    if pencil.n_dof() > params.dense_max_dof {
        return lanczos;
    }
    let because = match (&lanczos, first_short) {
        (Ok(_), Some(because)) => because,
        (Ok(_), None) => return lanczos,
        (Err(e @ (Error::SingularShift { .. } | Error::Internal(_))), _) => e.to_string(),
        (Err(_), _) => return lanczos,
    };
    let sturm_below_max = lanczos.as_ref().ok().and_then(|m| m.diagnostics.sturm_count_below_max);
    let dense = dense_modes(pencil, params.par())?;
    let lo = req.lambda_min.unwrap_or(f64::NEG_INFINITY);
    let hi = req.lambda_max.unwrap_or(f64::INFINITY);
    let in_band: Vec<usize> =
        (0..dense.lambda.len()).filter(|&i| dense.lambda[i] >= lo && dense.lambda[i] < hi).collect();
    let n_target = req.n_max.map_or(in_band.len(), |nd| nd.min(in_band.len()));
    let defl = Deflation {
        x: Mat::from_fn(pencil.n_dof(), in_band.len(), |r, c| dense.shapes[(r, in_band[c])]),
        lambda: in_band.iter().map(|&i| dense.lambda[i]).collect(),
    };
    let band_scale = req.lambda_max.map_or(1.0, |l| params.lower_shift_fraction * l);
    let (lambda, shapes, residuals, ortho) = final_rayleigh_ritz(pencil, &defl, band_scale, lo, hi, n_target, params)?;
    // Independent check: a Sturm count (inertia of K - σM, the `factor` module) just above
    // the highest mode returned (the band edge when Lanczos took one) against the dense
    // eigenvalues below it. A mechanism makes every shift singular: no count then.
    let top = lambda.last().copied();
    let sigma = match (sturm_below_max, req.lambda_max) {
        (Some(_), Some(edge)) => Some(edge),
        // In a gap: not between the copies of a multiple eigenvalue (an ND cut may split one).
        _ => top.map(|t| {
            let gap = 1e-6 * t.abs().max(1.0);
            let next = dense.lambda.iter().copied().find(|&l| l > t + gap);
            next.map_or(t + t.abs().max(1.0), |next| 0.5 * (t + next))
        }),
    };
    let sturm = match sigma {
        Some(sigma) => {
            let mut fact = ShiftedFactoriser::new(pencil, params.par())?;
            fact.factorise(sigma, params.shift_nudge, sigma.abs().max(1.0))
                .ok()
                .map(|i| (i.n_negative, dense.lambda.iter().filter(|&&l| l < i.sigma).count()))
        }
        None => None,
    };
    let termination = match sturm {
        Some((expected, found)) if expected != found => Termination::SturmMismatch { expected, found },
        _ => Termination::Converged,
    };
    let frequencies_hz: Vec<f64> = lambda.iter().map(|&l| l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)).collect();
    let diagnostics = Diagnostics {
        n_factorisations: usize::from(sigma.is_some()),
        n_lanczos_runs: 0,
        n_lanczos_steps: 0,
        n_operator_applications: 0,
        n_restarts: 0,
        shifts_rad2_s2: Vec::new(),
        sturm_count_below_max: sturm.map(|(expected, _)| expected),
        sturm_count_below_min: 0,
        lower_shift_rad2_s2: lo,
        n_rigid_body_modes: frequencies_hz.iter().filter(|&&f| f < params.rigid_body_max_hz).count(),
        max_relative_residual: residuals.iter().copied().fold(0.0, f64::max),
        max_orthonormality_error: ortho,
        factor_nnz: 0,
        symbolic_time_s: 0.0,
        numeric_factorisation_time_s: 0.0,
        total_time_s: start.elapsed().as_secs_f64(),
        termination,
        method: Method::Dense { because },
        n_massless_condensed: dense.n_massless,
        mechanisms: dense.mechanisms,
    };
    Ok(Modes { eigenvalues_rad2_s2: lambda, frequencies_hz, shapes, relative_residuals: residuals, diagnostics })
}

/// The shift-invert block Lanczos solve (steps 1–4 of the module docs).
fn lanczos_modes(
    pencil: &SymmetricPencil,
    request: &ModeRequest,
    params: &EigenParams,
    start: std::time::Instant,
) -> Result<Modes, Error> {
    let req = request.resolve()?;
    let n = pencil.n_dof();
    let par = params.par();
    let mut fact = ShiftedFactoriser::new(pencil, par)?;
    let symbolic_time_s = start.elapsed().as_secs_f64();
    let mut rng = SplitMix64::new(params.seed);
    let two_pi = 2.0 * std::f64::consts::PI;
    let scale = req.lambda_max.unwrap_or_else(|| median_diagonal_ratio(pencil));
    let nudge = params.shift_nudge;
    let sigma0 = match req.lambda_max {
        Some(lb) => -params.lower_shift_fraction * lb,
        None => -params.nd_shift_fraction * scale,
    };
    // The smallest eigenvalue scale of the problem, for the gaps between segments. Not
    // `scale`: with ND alone that is the median K_ii/M_ii, which stiff drilling or penalty
    // DOFs put far above the modes wanted (measured: 4.7e10 rad²/s² on a 277 000-DOF
    // fuselage whose 26th mode is at 3.5e5), and a gap of 1e-3 of it spans thousands of modes.
    let gap_floor = sigma0.abs();

    // Sturm counts at the bounds.
    let upper = match req.lambda_max {
        Some(lb) => Some(fact.factorise(lb, nudge, scale)?),
        None => None,
    };
    let lower = fact.factorise(req.lambda_min.unwrap_or(sigma0), nudge, scale)?;
    let lo0 = if req.lambda_min.is_some() { lower.sigma } else { f64::NEG_INFINITY };
    let hi0 = upper.map_or(f64::INFINITY, |u| u.sigma);
    let n_in_interval = upper.map(|u| u.n_negative.saturating_sub(lower.n_negative));
    let n_target = match (req.n_max, n_in_interval) {
        (Some(nd), Some(e)) => nd.min(e),
        (None, Some(e)) => e,
        (Some(nd), None) => nd.min(n),
        (None, None) => unreachable!("ModeRequest::resolve requires V2 or ND"),
    };

    // The Lanczos steps' own kernels (block orthogonalisation, M products: a few dozen
    // columns, every step) run on one thread unless `parallel_step_kernels`; the
    // factorisations and the block solves use `par`. Measured on the example airframe on 2 shared cores (load 13-15):
    // eigen phase 57.5 s with every kernel parallel, 25.6 s with these sequential (README,
    // Performance): a fork-join per small kernel waits for a thread the machine has not
    // scheduled.
    let ctx = Context {
        m: &pencil.m,
        par: if params.parallel_step_kernels { par } else { faer::Par::Seq },
        threads: if params.parallel_step_kernels { params.threads() } else { 1 },
        block_size: params.block_size,
        max_basis: params.max_basis_vectors.unwrap_or(0),
        tolerance: params.tolerance,
        max_restarts: params.max_restarts,
    };
    let mut defl = Deflation::new(n);
    let mut totals = RunStats::default();
    let mut n_runs = 0;
    let mut shifts = Vec::new();
    let mut termination = Termination::Converged;
    // Current lower edge (Lanczos interval uses the nudged lower shift; rigid-body modes with
    // round-off negative eigenvalues lie above sigma_0).
    let (mut a, mut nu_a) = (lower.sigma, lower.n_negative);
    let mut run = |fact: &mut ShiftedFactoriser, defl: &mut Deflation, target: Target, rng: &mut SplitMix64| {
        let basis = if params.max_basis_vectors.is_some() {
            ctx.max_basis
        } else {
            (2 * target.n_wanted + 4 * params.block_size).max(8 * params.block_size).max(MIN_BASIS)
        };
        let ctx = Context { max_basis: basis, ..ctx };
        n_runs += 1;
        shifts.push(fact.shift().unwrap_or(f64::NAN));
        let s = lanczos::run(fact, &pencil.k, defl, target, &ctx, rng)?;
        totals.n_steps += s.n_steps;
        totals.n_operator_applications += s.n_operator_applications;
        totals.n_restarts += s.n_restarts;
        Ok::<RunStats, Error>(s)
    };

    // Only the modes below `a`, the last edge a Sturm count verified, count: a pair locked
    // far up the spectrum (possible on a restart; not the measured failure) would otherwise
    // end the search with modes missing in between.
    while defl.count_in(lo0, a) < n_target {
        let remaining = n_target - defl.count_in(lo0, a);
        let interval_mode = match upper {
            Some(u) => u.n_negative.saturating_sub(nu_a) == remaining && remaining <= params.max_modes_per_shift,
            None => false,
        };
        if interval_mode {
            let (b, nu_b) = (hi0, upper.map_or(0, |u| u.n_negative));
            if params.shift_position > 0.0 || fact.shift() != Some(a) {
                let base = a.max(0.0);
                fact.factorise(base + params.shift_position * (b - base), nudge, scale)?;
            }
            let expected = nu_b - nu_a;
            let mut attempts = 0;
            loop {
                let have = defl.count_in(a, b);
                if have >= expected {
                    break;
                }
                if attempts > params.max_sturm_reruns {
                    termination = Termination::SturmMismatch { expected, found: have };
                    break;
                }
                attempts += 1;
                let n_wanted = (expected - have).min(params.max_modes_per_shift);
                run(&mut fact, &mut defl, Target { lo: a, hi: b, n_wanted }, &mut rng)?;
            }
            break;
        }
        // Bottom-up segment from a.
        if fact.shift() != Some(a) {
            fact.factorise(a, nudge, scale)?;
        }
        let k = remaining.min(params.max_modes_per_shift);
        let found_before = defl.count_in(a, hi0);
        let s = run(&mut fact, &mut defl, Target { lo: a, hi: hi0, n_wanted: k }, &mut rng)?;
        let mut found: Vec<f64> = defl.lambda.iter().copied().filter(|&l| l >= a && l < hi0).collect();
        if found.len() == found_before {
            termination = Termination::SturmMismatch { expected: n_target, found: defl.count_in(lo0, hi0) };
            break;
        }
        found.sort_by(f64::total_cmp);
        // The segment holds the k lowest modes found above a. Pairs a restart may lock further
        // up stay in the deflation for a later segment but do not stretch this one.
        // The segment ends in a gap: a next value within round-off of the top is another
        // copy of a multiple eigenvalue (an ND cut can fall inside one), which must lie
        // inside the segment for the Sturm count and the reruns to find it.
        let same = |x: f64, y: f64| y - x <= 1e-6 * x.abs().max(gap_floor);
        let mut top_index = found.len().min(k) - 1;
        while top_index + 1 < found.len() && same(found[top_index], found[top_index + 1]) {
            top_index += 1;
        }
        let top = found[top_index];
        let gap_scale = top.abs().max(gap_floor);
        let next =
            found.get(top_index + 1).copied().into_iter().chain(s.next_lambda.filter(|&l| l > top)).reduce(f64::min);
        // A Ritz value above the converged ones only bounds the next eigenvalue from above
        // (interlacing), so halfway to it can lie past unfound modes; the edge stays within a
        // small margin of the top.
        let margin = 1e-3 * gap_scale;
        let mut b = match next {
            Some(next) if !same(top, next) => top + (0.5 * (next - top)).min(margin),
            _ => top + margin,
        };
        b = b.min(hi0);
        let nu_b = if b == hi0 {
            upper.map_or(0, |u| u.n_negative)
        } else {
            let inertia = fact.factorise(b, nudge, scale)?;
            b = inertia.sigma;
            inertia.n_negative
        };
        let expected = nu_b.saturating_sub(nu_a);
        let mut attempts = 0;
        loop {
            let have = defl.count_in(a, b);
            if have >= expected {
                break;
            }
            if attempts >= params.max_sturm_reruns {
                termination = Termination::SturmMismatch { expected, found: have };
                break;
            }
            attempts += 1;
            if fact.shift() != Some(b) {
                fact.factorise(b, nudge, scale)?;
            }
            let n_wanted = (expected - have).min(params.max_modes_per_shift);
            run(&mut fact, &mut defl, Target { lo: a, hi: b, n_wanted }, &mut rng)?;
        }
        if termination != Termination::Converged {
            break;
        }
        (a, nu_a) = (b, nu_b);
        if b >= hi0 {
            break;
        }
    }
    let factor_nnz = fact.factor_len();
    let n_factorisations = fact.n_factorisations;
    let numeric_factorisation_time_s = fact.numeric_time_s;
    drop(fact);

    let (lambda, shapes, residuals, ortho) =
        final_rayleigh_ritz(pencil, &defl, lower.sigma.abs(), lo0, hi0, n_target, params)?;
    let frequencies_hz: Vec<f64> = lambda.iter().map(|&l| l.max(0.0).sqrt() / two_pi).collect();
    if termination == Termination::Converged && lambda.len() < n_target {
        termination = Termination::SturmMismatch { expected: n_target, found: lambda.len() };
    }
    let diagnostics = Diagnostics {
        n_factorisations,
        n_lanczos_runs: n_runs,
        n_lanczos_steps: totals.n_steps,
        n_operator_applications: totals.n_operator_applications,
        n_restarts: totals.n_restarts,
        shifts_rad2_s2: shifts,
        sturm_count_below_max: upper.map(|u| u.n_negative),
        sturm_count_below_min: lower.n_negative,
        lower_shift_rad2_s2: lower.sigma,
        n_rigid_body_modes: frequencies_hz.iter().filter(|&&f| f < params.rigid_body_max_hz).count(),
        max_relative_residual: residuals.iter().copied().fold(0.0, f64::max),
        max_orthonormality_error: ortho,
        factor_nnz,
        symbolic_time_s,
        numeric_factorisation_time_s,
        total_time_s: start.elapsed().as_secs_f64(),
        termination,
        method: Method::Lanczos,
        n_massless_condensed: 0,
        mechanisms: Vec::new(),
    };
    Ok(Modes { eigenvalues_rad2_s2: lambda, frequencies_hz, shapes, relative_residuals: residuals, diagnostics })
}

/// Median of $K_{ii}/M_{ii}$ over DOFs with mass (1 if there are none).
fn median_diagonal_ratio(pencil: &SymmetricPencil) -> f64 {
    let (kd, md) = (pencil.k.diagonal(), pencil.m.diagonal());
    let mut r: Vec<f64> = kd.iter().zip(&md).filter(|(k, m)| **m > 0.0 && **k > 0.0).map(|(k, m)| k / m).collect();
    if r.is_empty() {
        return 1.0;
    }
    let mid = r.len() / 2;
    *r.select_nth_unstable_by(mid, f64::total_cmp).1
}

/// Dense symmetric-definite eigenproblem $A z = \lambda B z$ ($B \succ 0$): eigenvalues
/// ascending and $B$-orthonormal vectors ($Z^\top B Z = I$). Both matrices are symmetrised
/// first, so round-off asymmetry of assembled products does not matter.
///
/// Method: $B = L L^\top$, $C = L^{-1} A L^{-\top} = U \Lambda U^\top$, $Z = L^{-\top} U$.
pub fn dense_symmetric_definite_eigen(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    par: faer::Par,
) -> Result<(Vec<f64>, Mat<f64>), Error> {
    let a = faer::Scale(0.5) * (a + a.transpose());
    let b = faer::Scale(0.5) * (b + b.transpose());
    let llt = b
        .llt(Side::Lower)
        .map_err(|e| Error::Internal(format!("Gram (mass) matrix is not positive definite: {e:?}")))?;
    let l = llt.L();
    let mut c = a.clone();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, c.as_mut(), par);
    let mut ct = c.transpose().to_owned();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, ct.as_mut(), par);
    let c = faer::Scale(0.5) * (&ct + ct.transpose());
    let evd =
        c.self_adjoint_eigen(Side::Lower).map_err(|e| Error::Internal(format!("dense eigen solve failed: {e:?}")))?;
    let mut z = evd.U().to_owned();
    faer::linalg::triangular_solve::solve_upper_triangular_in_place(l.transpose(), z.as_mut(), par);
    Ok((evd.S().column_vector().iter().copied().collect(), z))
}

/// Dense Rayleigh–Ritz of $(K, M)$ on span(`defl.x`); keeps the lowest `n_target` in
/// $[lo, hi)$. Returns (eigenvalues, shapes, residuals, orthonormality error).
fn final_rayleigh_ritz(
    pencil: &SymmetricPencil,
    defl: &Deflation,
    sigma0_abs: f64,
    lo: f64,
    hi: f64,
    n_target: usize,
    params: &EigenParams,
) -> Result<(Vec<f64>, Mat<f64>, Vec<f64>, f64), Error> {
    let (n, k) = (pencil.n_dof(), defl.len());
    let par = params.par();
    let threads = params.threads();
    if k == 0 {
        return Ok((Vec::new(), Mat::zeros(n, 0), Vec::new(), 0.0));
    }
    let x = defl.x.as_ref();
    let kx = pencil.k.times(x, threads);
    let mx_owned = pencil.m.times(x, threads);
    let mx = mx_owned.as_ref();
    let mut a = Mat::zeros(k, k);
    let mut b = Mat::zeros(k, k);
    matmul(a.as_mut(), Accum::Replace, x.transpose(), kx.as_ref(), 1.0, par);
    matmul(b.as_mut(), Accum::Replace, x.transpose(), mx, 1.0, par);
    let (lambda_all, z) = dense_symmetric_definite_eigen(a.as_ref(), b.as_ref(), par)?;
    // Ascending already; select the interval and the lowest n_target.
    let keep: Vec<usize> = (0..k).filter(|&i| lambda_all[i] >= lo && lambda_all[i] < hi).take(n_target).collect();
    let zk = Mat::from_fn(k, keep.len(), |r, c| z[(r, keep[c])]);
    let shapes = x * &zk;
    let kphi = &kx * &zk;
    let mphi = mx * &zk;
    let lambda: Vec<f64> = keep.iter().map(|&i| lambda_all[i]).collect();
    let two_pi = 2.0 * std::f64::consts::PI;
    let lambda_rigid = (two_pi * params.rigid_body_max_hz).powi(2);
    let lambda_band = lambda.iter().fold(sigma0_abs, |acc, l| acc.max(l.abs()));
    let residuals = (0..keep.len())
        .map(|j| {
            let r = kphi.col(j) - faer::Scale(lambda[j]) * mphi.col(j);
            let denom =
                if lambda[j] < lambda_rigid { lambda_band * mphi.col(j).norm_l2() } else { kphi.col(j).norm_l2() };
            if denom > 0.0 { r.norm_l2() / denom } else { 0.0 }
        })
        .collect();
    let mut gram = Mat::zeros(keep.len(), keep.len());
    matmul(gram.as_mut(), Accum::Replace, shapes.transpose(), mphi.as_ref(), 1.0, par);
    let ortho = (0..keep.len())
        .flat_map(|i| (0..keep.len()).map(move |j| (i, j)))
        .map(|(i, j)| (gram[(i, j)] - if i == j { 1.0 } else { 0.0 }).abs())
        .fold(0.0, f64::max);
    Ok((lambda, shapes, residuals, ortho))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::eigen::Storage;
    use crate::fem::eigen::pencil::tests::sparse;
    use std::f64::consts::PI;

    type Triplets = Vec<(usize, usize, f64)>;

    fn pencil(n: usize, k: &Triplets, m: &Triplets) -> SymmetricPencil {
        SymmetricPencil::new(sparse(n, k).as_ref(), sparse(n, m).as_ref(), Storage::Lower).unwrap()
    }

    /// Chain of `n` masses `mass_kg`, springs `k_n_per_m` between neighbours and, if `fixed`,
    /// to the ground at both ends.
    fn chain(n: usize, k_n_per_m: f64, mass_kg: f64, fixed: bool) -> (Triplets, Triplets) {
        let mut k = Vec::new();
        let mut m = Vec::new();
        for i in 0..n {
            let mut d = 0.0;
            if i > 0 || fixed {
                d += k_n_per_m;
            }
            if i + 1 < n || fixed {
                d += k_n_per_m;
            }
            k.push((i, i, d));
            if i + 1 < n {
                k.push((i + 1, i, -k_n_per_m));
            }
            m.push((i, i, mass_kg));
        }
        (k, m)
    }

    fn check_modes(p: &SymmetricPencil, modes: &Modes, exact: &[f64], rel_tol: f64) {
        assert_eq!(modes.eigenvalues_rad2_s2.len(), exact.len(), "{:?}", modes.diagnostics);
        let scale = exact.iter().copied().fold(0.0, f64::max);
        for (got, want) in modes.eigenvalues_rad2_s2.iter().zip(exact) {
            assert!(
                (got - want).abs() <= rel_tol * want.abs().max(1e-6 * scale),
                "got {got}, want {want}: {:?} {:?}",
                modes.diagnostics,
                modes.eigenvalues_rad2_s2
            );
        }
        let d = &modes.diagnostics;
        assert_eq!(d.termination, Termination::Converged);
        assert_eq!(d.method, Method::Lanczos, "these tests check the Lanczos path");
        assert!(d.max_orthonormality_error < 1e-10, "{d:?}");
        assert!(d.max_relative_residual < 1e-8, "{d:?}");
        // Independent check of mass normalisation and ascending order.
        let mphi = p.m.times(modes.shapes.as_ref(), 1);
        let g = modes.shapes.transpose() * &mphi;
        assert!((&g - Mat::<f64>::identity(g.nrows(), g.ncols())).norm_max() < 1e-10);
        assert!(modes.eigenvalues_rad2_s2.windows(2).all(|w| w[0] <= w[1]));
        for (f, l) in modes.frequencies_hz.iter().zip(&modes.eigenvalues_rad2_s2) {
            assert!((f - l.max(0.0).sqrt() / (2.0 * PI)).abs() < 1e-12 * (1.0 + f));
        }
    }

    /// Dense eigenvalues of (K, M) for M positive definite, by Cholesky of M.
    fn dense_eigenvalues(n: usize, k: &Triplets, m: &Triplets) -> Vec<f64> {
        let full = |t: &Triplets| {
            let mut a = Mat::<f64>::zeros(n, n);
            for &(i, j, v) in t {
                a[(i, j)] += v;
                if i != j {
                    a[(j, i)] += v;
                }
            }
            a
        };
        let (ka, ma) = (full(k), full(m));
        let l = ma.llt(Side::Lower).unwrap().L().to_owned();
        let mut c = ka.clone();
        faer::linalg::triangular_solve::solve_lower_triangular_in_place(l.as_ref(), c.as_mut(), faer::Par::Seq);
        let mut ct = c.transpose().to_owned();
        faer::linalg::triangular_solve::solve_lower_triangular_in_place(l.as_ref(), ct.as_mut(), faer::Par::Seq);
        ct.self_adjoint_eigenvalues(Side::Lower).unwrap()
    }

    #[test]
    fn fixed_fixed_chain_matches_closed_form() {
        let (n, kk, mm) = (200, 1.0e6, 2.0);
        let (k, m) = chain(n, kk, mm, true);
        let p = pencil(n, &k, &m);
        let exact = |j: usize| 2.0 * kk / mm * (1.0 - (j as f64 * PI / (n as f64 + 1.0)).cos());
        let f_max_hz = exact(25).sqrt() / (2.0 * PI) * 1.0001;
        let expected: Vec<f64> = (1..=25).map(exact).collect();
        for position in [0.0, 0.4] {
            let params = EigenParams::default().with_shift_position(position).unwrap();
            let modes = solve_modes(&p, &ModeRequest::below_hz(f_max_hz), &params).unwrap();
            check_modes(&p, &modes, &expected, 1e-10);
            assert_eq!(modes.diagnostics.sturm_count_below_max, Some(25));
            assert_eq!(modes.diagnostics.n_rigid_body_modes, 0);
        }
    }

    /// ND alone on a model whose median K_ii/M_ii is far above the modes wanted (stiff, light
    /// DOFs, as drilling penalties make on a fine shell mesh): the segment must end just above
    /// the modes found. Before, its edge was put 1e-3 × the median ratio above them, the
    /// Sturm count there asked for every chain mode, and on a 277 000-DOF fuselage the rerun
    /// that followed asked for a 25 GB basis.
    #[test]
    fn nd_segment_ends_above_the_modes_found_not_at_the_median_stiffness() {
        let (n_chain, kk, mm) = (300, 1.0e4, 1.0);
        let (mut k, mut m) = chain(n_chain, kk, mm, true);
        let n = n_chain + 2 * n_chain;
        for i in n_chain..n {
            k.push((i, i, 1.0e6));
            m.push((i, i, 1.0e-3));
        }
        let p = pencil(n, &k, &m);
        let exact: Vec<f64> =
            (1..=10).map(|j| 2.0 * kk / mm * (1.0 - (j as f64 * PI / (n_chain as f64 + 1.0)).cos())).collect();
        let modes = solve_modes(&p, &ModeRequest::lowest(10), &EigenParams::default()).unwrap();
        check_modes(&p, &modes, &exact, 1e-9);
        assert_eq!(modes.diagnostics.n_lanczos_runs, 1, "{:?}", modes.diagnostics);
    }

    #[test]
    fn free_free_chain_has_one_rigid_body_mode() {
        let (n, kk, mm) = (120, 4.0e4, 0.5);
        let (k, m) = chain(n, kk, mm, false);
        let p = pencil(n, &k, &m);
        let exact: Vec<f64> = (0..12).map(|j| 2.0 * kk / mm * (1.0 - (j as f64 * PI / n as f64).cos())).collect();
        let modes = solve_modes(&p, &ModeRequest::lowest(12), &EigenParams::default()).unwrap();
        check_modes(&p, &modes, &exact, 1e-9);
        assert_eq!(modes.diagnostics.n_rigid_body_modes, 1);
        assert_eq!(modes.frequencies_hz[0], 0.0f64.max(modes.eigenvalues_rad2_s2[0]).sqrt() / (2.0 * PI));
        // The rigid-body mode is uniform: phi = 1/sqrt(total mass).
        let phi0 = modes.shapes.col(0);
        let expected = 1.0 / (n as f64 * mm).sqrt();
        assert!(phi0.iter().all(|v| (v.abs() - expected).abs() < 1e-8));
        assert!(modes.diagnostics.max_relative_residual < 1e-8);
    }

    /// 3D lattice of springs with random stiffnesses and a random consistent-like mass.
    fn random_lattice(nx: usize, seed: u64) -> (usize, Triplets, Triplets) {
        let mut rng = SplitMix64::new(seed);
        let id = |i: usize, j: usize, l: usize| i + nx * (j + nx * l);
        let n = nx * nx * nx;
        let mut k = Vec::new();
        let mut m = Vec::new();
        let mut kd = vec![0.0; n];
        let mut md = vec![0.0; n];
        for l in 0..nx {
            for j in 0..nx {
                for i in 0..nx {
                    let a = id(i, j, l);
                    kd[a] += 0.3; // ground springs keep K positive definite
                    for b in [
                        (i + 1 < nx).then(|| id(i + 1, j, l)),
                        (j + 1 < nx).then(|| id(i, j + 1, l)),
                        (l + 1 < nx).then(|| id(i, j, l + 1)),
                    ]
                    .into_iter()
                    .flatten()
                    {
                        let s = 1.0 + rng.next_signed_unit().abs() * 9.0;
                        k.push((b, a, -s));
                        kd[a] += s;
                        kd[b] += s;
                        let mu = 0.05 * (1.0 + rng.next_signed_unit());
                        m.push((b, a, mu));
                        md[a] += 2.0 * mu;
                        md[b] += 2.0 * mu;
                    }
                }
            }
        }
        for a in 0..n {
            k.push((a, a, kd[a]));
            m.push((a, a, md[a] + 0.5));
        }
        (n, k, m)
    }

    #[test]
    fn random_lattice_matches_dense_solver() {
        let (n, k, m) = random_lattice(7, 42);
        let p = pencil(n, &k, &m);
        let dense = dense_eigenvalues(n, &k, &m);
        let f_max_hz = (0.5 * (dense[39] + dense[40])).sqrt() / (2.0 * PI);
        for threads in [1, 2] {
            let params = EigenParams::default().with_n_threads(threads);
            let modes = solve_modes(&p, &ModeRequest::below_hz(f_max_hz), &params).unwrap();
            check_modes(&p, &modes, &dense[..40], 1e-9);
            assert_eq!(modes.diagnostics.sturm_count_below_max, Some(40));
        }
    }

    /// Square membrane grid (fixed edges): eigenvalues lambda_p + lambda_q, double for p != q.
    fn grid(nx: usize) -> (usize, Triplets, Triplets) {
        let n = nx * nx;
        let mut k = Vec::new();
        let mut m = Vec::new();
        for j in 0..nx {
            for i in 0..nx {
                let a = i + nx * j;
                k.push((a, a, 4.0));
                if i + 1 < nx {
                    k.push((a + 1, a, -1.0));
                }
                if j + 1 < nx {
                    k.push((a + nx, a, -1.0));
                }
                m.push((a, a, 1.0));
            }
        }
        (n, k, m)
    }

    #[test]
    fn sturm_check_recovers_missed_double_modes() {
        let nx = 30;
        let (n, k, m) = grid(nx);
        let p = pencil(n, &k, &m);
        let one = |q: usize| 2.0 - 2.0 * (q as f64 * PI / (nx as f64 + 1.0)).cos();
        let mut exact: Vec<f64> = (1..=nx).flat_map(|a| (1..=nx).map(move |b| one(a) + one(b))).collect();
        exact.sort_by(f64::total_cmp);
        // Cut between clearly separated eigenvalues.
        let cut = (12..40).find(|&i| exact[i + 1] - exact[i] > 1e-3).unwrap() + 1;
        let f_max_hz = (0.5 * (exact[cut - 1] + exact[cut])).sqrt() / (2.0 * PI);
        assert!(exact[..cut].windows(2).any(|w| (w[1] - w[0]).abs() < 1e-12), "test needs doubles");
        // Single-vector Lanczos sees one vector per eigenspace in exact arithmetic (second
        // copies only grow from rounding). Without restarts the first run stops short; the
        // Sturm count must force extra runs (found modes deflated) that find the copies.
        let mut params = EigenParams::default().with_block_size(1).unwrap();
        params.max_restarts = 0;
        params.max_basis_vectors = Some(40);
        params.max_sturm_reruns = 20;
        let modes = solve_modes(&p, &ModeRequest::below_hz(f_max_hz), &params).unwrap();
        check_modes(&p, &modes, &exact[..cut], 1e-9);
        assert!(modes.diagnostics.n_lanczos_runs > 1, "{:?}", modes.diagnostics);
        // Block Lanczos with b >= 2 finds them in one run.
        let params = EigenParams::default().with_block_size(4).unwrap();
        let modes = solve_modes(&p, &ModeRequest::below_hz(f_max_hz), &params).unwrap();
        check_modes(&p, &modes, &exact[..cut], 1e-9);
    }

    #[test]
    fn massless_dofs_match_static_condensation() {
        // Fixed-fixed chain where every odd DOF is massless: condensing them gives a chain of
        // the even DOFs with springs k/2 (two springs in series), ends k (or k/2 if odd).
        let (n, kk) = (81, 1.0e3);
        let (k, mut m) = chain(n, kk, 1.0, true);
        for e in &mut m {
            if e.0 % 2 == 1 {
                e.2 = 0.0;
            }
        }
        let p = pencil(n, &k, &m);
        assert_eq!(p.n_massless_dof(), 40);
        // Condensed: 41 masses at even DOFs 0, 2, ..., 80; springs k/2 between, k to ground.
        let nc = 41;
        let mut kc = Vec::new();
        let mut mc = Vec::new();
        for i in 0..nc {
            let d = (if i == 0 { kk } else { kk / 2.0 }) + (if i + 1 == nc { kk } else { kk / 2.0 });
            kc.push((i, i, d));
            if i + 1 < nc {
                kc.push((i + 1, i, -kk / 2.0));
            }
            mc.push((i, i, 1.0));
        }
        let exact = dense_eigenvalues(nc, &kc, &mc);
        for request in
            [ModeRequest::lowest(10), ModeRequest::below_hz((0.5 * (exact[9] + exact[10])).sqrt() / (2.0 * PI))]
        {
            for position in [0.0, 0.4] {
                let params = EigenParams::default().with_shift_position(position).unwrap();
                let modes = solve_modes(&p, &request, &params).unwrap();
                check_modes(&p, &modes, &exact[..10], 1e-9);
            }
        }
    }

    #[test]
    fn eigrl_v1_v2_nd_semantics() {
        let (n, kk, mm) = (150, 1.0, 1.0);
        let (k, m) = chain(n, kk, mm, true);
        let p = pencil(n, &k, &m);
        let lam = |j: usize| 2.0 * (1.0 - (j as f64 * PI / (n as f64 + 1.0)).cos());
        let hz = |l: f64| l.sqrt() / (2.0 * PI);
        let mid = |j: usize| hz(0.5 * (lam(j) + lam(j + 1)));
        let params = EigenParams::default();
        let solve = |r: ModeRequest| solve_modes(&p, &r, &params).unwrap().eigenvalues_rad2_s2;
        let close = |got: Vec<f64>, want: Vec<usize>| {
            assert_eq!(got.len(), want.len(), "{got:?}");
            for (g, j) in got.iter().zip(want) {
                assert!((g - lam(j)).abs() < 1e-9 * lam(j), "{g} vs {}", lam(j));
            }
        };
        // ND only: lowest ND.
        close(solve(ModeRequest::lowest(7)), (1..=7).collect());
        // V2 only: all below V2.
        close(solve(ModeRequest::below_hz(mid(9))), (1..=9).collect());
        // V1 and V2: all in [V1, V2).
        close(
            solve(ModeRequest { f_min_hz: Some(mid(4)), f_max_hz: Some(mid(12)), n_modes: None }),
            (5..=12).collect(),
        );
        // ND and V2 (more modes in the band than ND): lowest ND in the band.
        close(solve(ModeRequest { n_modes: Some(5), ..ModeRequest::below_hz(mid(12)) }), (1..=5).collect());
        // ND above the band count: the band.
        close(solve(ModeRequest { n_modes: Some(50), ..ModeRequest::below_hz(mid(6)) }), (1..=6).collect());
        // V1 and ND: lowest ND at or above V1.
        close(solve(ModeRequest { f_min_hz: Some(mid(10)), f_max_hz: None, n_modes: Some(4) }), (11..=14).collect());
        // Everything in V1..V2 over several shifts.
        let many = EigenParams::default().with_max_modes_per_shift(7).unwrap();
        let got = solve_modes(&p, &ModeRequest::below_hz(mid(30)), &many).unwrap();
        assert!(got.diagnostics.n_lanczos_runs >= 4, "{:?}", got.diagnostics);
        assert_eq!(got.diagnostics.termination, Termination::Converged);
        close(got.eigenvalues_rad2_s2, (1..=30).collect());
        // A band without modes.
        assert!(
            solve(ModeRequest { f_min_hz: Some(mid(3) * 0.999999), f_max_hz: Some(mid(3)), n_modes: None }).is_empty()
        );
    }

    /// Every mode of a small model (a Krylov space as large as the model): the dense recovery
    /// gives the closed form, and the Sturm count it is checked against matches.
    #[test]
    fn every_mode_of_a_small_model_is_recovered_densely() {
        let (n, kk, mm) = (12, 3.0e3, 1.5);
        let (k, m) = chain(n, kk, mm, true);
        let p = pencil(n, &k, &m);
        let exact: Vec<f64> =
            (1..=n).map(|j| 2.0 * kk / mm * (1.0 - (j as f64 * PI / (n as f64 + 1.0)).cos())).collect();
        let f_max_hz = (exact[n - 1] * 1.01).sqrt() / (2.0 * PI);
        for request in [ModeRequest::lowest(n), ModeRequest::below_hz(f_max_hz)] {
            let modes = solve_modes(&p, &request, &EigenParams::default()).unwrap();
            assert_eq!(modes.eigenvalues_rad2_s2.len(), n, "{:?}", modes.diagnostics);
            for (got, want) in modes.eigenvalues_rad2_s2.iter().zip(&exact) {
                assert!((got - want).abs() < 1e-10 * want, "{got} vs {want}");
            }
            assert_eq!(modes.diagnostics.termination, Termination::Converged);
            assert!(modes.diagnostics.max_relative_residual < 1e-10);
        }
        // Without the dense path the same request is reported incomplete, never silently short.
        let lanczos_only = EigenParams::default().with_dense_max_dof(0).unwrap();
        let modes = solve_modes(&p, &ModeRequest::below_hz(f_max_hz), &lanczos_only).unwrap();
        if modes.eigenvalues_rad2_s2.len() < n {
            assert_eq!(
                modes.diagnostics.termination,
                Termination::SturmMismatch { expected: n, found: modes.eigenvalues_rad2_s2.len() }
            );
        }
    }

    /// A DOF with neither stiffness nor mass makes every shift singular: the dense recovery
    /// reports it as a mechanism and returns the modes of the rest.
    #[test]
    fn mechanism_is_reported_and_left_out() {
        let (n, kk, mm) = (6, 1.0e2, 2.0);
        let (mut k, mut m) = chain(n, kk, mm, true);
        // DOF 6: coupled to nothing, no mass.
        k.push((n, n, 0.0));
        m.push((n, n, 0.0));
        let p = pencil(n + 1, &k, &m);
        let exact: Vec<f64> =
            (1..=n).map(|j| 2.0 * kk / mm * (1.0 - (j as f64 * PI / (n as f64 + 1.0)).cos())).collect();
        let modes = solve_modes(&p, &ModeRequest::lowest(n), &EigenParams::default()).unwrap();
        let d = &modes.diagnostics;
        assert!(matches!(d.method, Method::Dense { .. }), "{d:?}");
        assert_eq!(d.mechanisms, vec![vec![n]]);
        assert_eq!(modes.eigenvalues_rad2_s2.len(), n);
        for (got, want) in modes.eigenvalues_rad2_s2.iter().zip(&exact) {
            assert!((got - want).abs() < 1e-10 * want, "{got} vs {want}");
        }
        assert!(modes.shapes.row(n).iter().all(|v| *v == 0.0));
    }
}
