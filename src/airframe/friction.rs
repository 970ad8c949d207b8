//! Coulomb friction of the strut inerters in the detailed helicopter model: equivalent
//! viscous damping (the paper's method) and multi-harmonic balance (HB) with an
//! exactly integrated alternating frequency–time (AFT) scheme.
//!
//! # Model
//! The linear structure (modes, strut springs, the inerters' inertance, rotor impedance) is
//! reduced by the caller to receptances at $n$ *friction coordinates* $\delta_i$ (strut
//! relative elongations, m) and $m$ outputs $y_j$ (seat responses), see [`LinearBlock`]:
//!
//! $$ \hat\delta = d(\omega)\,\hat F + G(\omega)\,\hat p, \qquad
//!    \hat y = e(\omega)\,\hat F + E(\omega)\,\hat p, $$
//!
//! with $\hat F$ (N) the real amplitude of the hub force $F(t)=\mathrm{Re}(\hat F e^{i\omega t})$,
//! $\hat p$ the generalised forces acting on the $\delta_i$, $G = G^\top$ ($n\times n$, m/N).
//! Phasors follow $x(t)=\mathrm{Re}\sum_k X_k e^{ik\omega t}$. Inerter $i$ carries Coulomb
//! friction: the force on $\delta_i$ is $p_i(t) = -f_i\,\mathrm{sign}(\dot\delta_i)$, $f_i \ge 0$ (N),
//! set-valued ($|p_i|\le f_i$) while $\dot\delta_i = 0$.
//!
//! # Equivalent viscous damping ([`equivalent_damping`])
//! Equal dissipation per cycle gives $c_i = 4 f_i/(\pi v_i)$, $v_i=\omega|\Delta_i|$. The
//! iteration runs on the *mobilities* $g_i = 1/c_i \in [0,\infty)$ so that a locked inerter
//! ($c_i\to\infty$) is the finite point $g_i = 0$. With the damper forces $\hat p$:
//!
//! $$ \bigl(i\omega G_{AA} + \mathrm{diag}(g)\bigr)\,\hat p_A = -i\omega\, d_A \hat F, \qquad
//!    \Delta_i = \frac{i g_i \hat p_i}{\omega}, $$
//!
//! ($A$ = inerters with $f_i>0$), equivalent to $\Delta = (I+i\omega G C)^{-1} d\hat F$ for finite
//! $C$. The fixed point $v_i = g_i|\hat p_i|$, $g_i = \pi v_i/(4 f_i)$ is the complementarity
//! problem
//!
//! $$ g_i \ge 0,\quad \phi_i = 1 - \frac{|\hat p_i(g)|}{4 f_i/\pi} \ge 0,\quad g_i\,\phi_i = 0 , $$
//!
//! i.e. a sliding inerter transmits exactly the describing-function force $4f_i/\pi$, a locked
//! one ($g_i = 0$, $v_i=0$) needs less than that to be held. Starting from the frictionless
//! response ($c=0$) it is solved by a semismooth Newton method on
//! $\min(g_i/\bar g_i, \phi_i) = 0$ ($\bar g_i$: the first iterate) with an Armijo line search,
//! falling back to the paper's plain step $g_i \leftarrow \pi v_i/(4f_i)$ when the line search
//! fails. It stops when every $v_i$ changes by less than the relative tolerance (default
//! $10^{-6}$) and $\max_i|\min(\cdot)|$ is below it too. Assumes the mobility $i\omega G_{AA}$ has a
//! positive semidefinite Hermitian part (passive structure), so the solution is unique.
//!
//! # Harmonic balance ([`harmonic_balance`])
//! Assumption: the friction law is odd and the forcing a single harmonic, so the steady
//! response is half-wave symmetric, $x(t+T/2) = -x(t)$, and only odd harmonics
//! $k = 1,3,\dots,2H-1$ appear (no sub- or even harmonics, no symmetry breaking). Unknowns are
//! $X_{i,k}$, equations
//!
//! $$ R_k = X_k - d(\omega)\hat F\,[k=1] + G(k\omega)\,\Phi_k(X) = 0, \qquad
//!    \Phi_{i,k} = \frac{2}{\pi}\int_0^{\pi} f_i\, s_{\varepsilon_i}\bigl(v_i(\theta)\bigr)
//!    e^{-ik\theta}\,d\theta , $$
//!
//! $v_i(\theta) = \mathrm{Re}\sum_k ik\omega X_{i,k}e^{ik\theta}$, $\theta = \omega t$, where
//! $\Phi_k$ are the harmonics of $f_i\,\mathrm{sign}(\dot\delta_i)$ (the force on $\delta$ is $-\Phi$).
//! Outputs: $Y_k = e\hat F[k=1] - E(k\omega)\Phi_k$.
//!
//! **Regularisation and AFT.** The sign is replaced by the saturation
//! $s_\varepsilon(v)=\mathrm{clamp}(v/\varepsilon,-1,1)$ (a stiff viscous "stick" band
//! $|v|<\varepsilon$ of damping $f/\varepsilon$). Instead of sampling and an FFT, the period is
//! split at the exact crossings of $v_i = \pm\varepsilon_i$ (bracketed on a grid of
//! [`HarmonicParams::n_time_samples`] points, refined by safeguarded Newton on the trigonometric
//! polynomial) and $\Phi$ is integrated in closed form on every piece (constant $\pm f$, or
//! $f v/\varepsilon$, a trigonometric polynomial). There is no aliasing, and because
//! $s_\varepsilon$ is continuous the moving-boundary terms cancel, so the analytic Jacobian is
//! just the band integrals. A continuation divides $\varepsilon_i$ by
//! [`HarmonicParams::continuation_factor`] from `regularisation_start` to `regularisation_final`
//! times the velocity scale $V_i$ (the equivalent-damping velocity amplitude, or the
//! frictionless one for an inerter that it locks), with Newton + backtracking line search at
//! each stage, warm-started from the previous one and initially from the equivalent-damping
//! solution. Error of the regularisation: the first-harmonic describing function of
//! $s_\varepsilon$ is $\frac{4}{\pi}(1 - \rho^2/6 + O(\rho^4))$, $\rho = \varepsilon/V$, so the
//! default $\rho = 10^{-4}$ costs about $2\cdot10^{-9}$ relative in sliding; in stick phases the
//! stuck velocity is $O(\varepsilon)$. A fully locked inerter becomes a damper $f/\varepsilon$:
//! its $\delta$ is $O(\varepsilon/\omega)$, finite, and the stick fraction is 1.
//!
//! With $H = 1$ and $\varepsilon\to0$ the equations are exactly the equivalent-damping ones
//! (same describing function). As $H$ grows the HB response converges to the exact
//! set-valued steady state (Den Hartog 1931 for one degree of freedom).
//!
//! Caveats: crossings closer than one grid step to each other can be missed (error of
//! the order of that sub-interval); stiction *inside* the truncated series shows as small
//! Gibbs oscillations of $v$ about zero, so the stick fraction (share of the period with
//! $|v_i| \le$ [`HarmonicParams::stick_velocity_ratio`]$\,V_i$) is an indicator.
//!
//! Sources: Tamer et al., roller-screw inerter paper (shared/seed), §3.2 (equivalent
//! damping); J. P. Den Hartog, "Forced vibrations with combined Coulomb and viscous
//! friction", Trans. ASME APM-53-9 (1931) 107–115; Cameron & Griffin, J. Appl. Mech. 56 (1989)
//! (AFT).

#![allow(clippy::needless_range_loop)] // dense kernels index several arrays in step

use num_complex::Complex64;
use std::f64::consts::PI;
use std::fmt;

/// The linear part seen at the friction and output coordinates at one frequency.
#[derive(Debug, Clone)]
pub struct LinearBlock {
    /// δ response to the forcing per newton of F̂ (n), m/N.
    pub nl_from_force: Vec<Complex64>,
    /// δ response to unit generalised forces on the δ coordinates (n × n, complex symmetric), m/N.
    pub nl_from_nl: faer::Mat<Complex64>,
    /// Output response per newton of F̂ (m).
    pub out_from_force: Vec<Complex64>,
    /// Output response to unit generalised forces on δ (m × n).
    pub out_from_nl: faer::Mat<Complex64>,
}

/// A linear structure that can give its block at any frequency.
pub trait LinearSystem {
    /// Number n of friction coordinates δ.
    fn n_friction(&self) -> usize;
    /// Number m of output coordinates.
    fn n_outputs(&self) -> usize;
    /// Receptances at angular frequency `omega_rad_s`.
    fn block(&self, omega_rad_s: f64) -> LinearBlock;
}

/// Errors of the friction solvers (bad input or a singular linear system).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// A vector or matrix has the wrong size.
    DimensionMismatch {
        /// Which argument.
        what: &'static str,
        /// Expected size.
        expected: usize,
        /// Size found.
        found: usize,
    },
    /// A scalar argument or parameter is out of range or not finite.
    InvalidInput {
        /// Which argument, and the requirement.
        what: &'static str,
    },
    /// A linear solve met a singular (or non-finite) matrix.
    Singular {
        /// Which solve.
        what: &'static str,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::DimensionMismatch { what, expected, found } => {
                write!(f, "{what}: expected size {expected}, found {found}")
            }
            Error::InvalidInput { what } => write!(f, "invalid input: {what}"),
            Error::Singular { what } => write!(f, "singular linear system in {what}"),
        }
    }
}

impl std::error::Error for Error {}

/// Why an iteration stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Termination {
    /// Tolerance met (for HB: at the final regularisation).
    Converged,
    /// Iteration budget exhausted; the result is the last iterate.
    MaxIterations,
    /// Line search or continuation could not make progress; the result is the last good iterate.
    Stalled,
}

/// Knobs of the equivalent-damping iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct EquivalentParams {
    /// Relative change of every velocity amplitude $v_i$ (and complementarity residual) that
    /// counts as converged.
    pub tolerance: f64,
    /// Iterations allowed.
    pub max_iterations: usize,
}

impl Default for EquivalentParams {
    fn default() -> Self {
        Self { tolerance: 1e-6, max_iterations: 200 }
    }
}

impl EquivalentParams {
    /// Set the tolerance; it must be finite and positive.
    pub fn with_tolerance(mut self, tolerance: f64) -> Result<Self, Error> {
        if !(tolerance > 0.0 && tolerance.is_finite()) {
            return Err(Error::InvalidInput { what: "tolerance must be finite and > 0" });
        }
        self.tolerance = tolerance;
        Ok(self)
    }
    /// Set the iteration budget (at least 1).
    pub fn with_max_iterations(mut self, max_iterations: usize) -> Result<Self, Error> {
        if max_iterations == 0 {
            return Err(Error::InvalidInput { what: "max_iterations must be >= 1" });
        }
        self.max_iterations = max_iterations;
        Ok(self)
    }
}

/// Converged (or last) equivalent-damping response.
#[derive(Debug, Clone, PartialEq)]
pub struct EquivalentSolution {
    /// Elongation phasors $\Delta_i$ (m), n.
    pub elongation_m: Vec<Complex64>,
    /// Output phasors $Y_j$, m.
    pub output: Vec<Complex64>,
    /// First harmonic of $f_i\,\mathrm{sign}(\dot\delta_i)$ as the damper sees it,
    /// $i\omega c_i\Delta_i$ (N); the force on $\delta_i$ is its negative. For a locked inerter, the
    /// holding force ($|\cdot| \le 4f_i/\pi$).
    pub friction_force_n: Vec<Complex64>,
    /// Equivalent damping $c_i$ (N·s/m); `None` when locked (infinite), `Some(0.0)` when $f_i = 0$.
    pub damping_ns_per_m: Vec<Option<f64>>,
    /// Whether friction locks inerter i.
    pub locked: Vec<bool>,
    /// Iterations spent.
    pub iterations: usize,
    /// Final complementarity residual $\max_i|\min(g_i/\bar g_i, \phi_i)|$ (dimensionless).
    pub residual: f64,
    /// Last relative change of the velocity amplitudes.
    pub velocity_change: f64,
    /// Why the iteration stopped.
    pub termination: Termination,
}

/// Knobs of the harmonic-balance solver.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct HarmonicParams {
    /// Number H of odd harmonics 1, 3, …, 2H−1.
    pub n_harmonics: usize,
    /// Grid points per period used to bracket the level crossings; 0 = automatic
    /// ($\max(128, 32(2H-1))$).
    pub n_time_samples: usize,
    /// Newton tolerance on $\|R\|_\infty$ relative to the frictionless $\max_i|d_i\hat F|$.
    pub tolerance: f64,
    /// Newton iterations allowed per continuation stage.
    pub max_newton_per_stage: usize,
    /// First regularisation $\varepsilon_i / V_i$.
    pub regularisation_start: f64,
    /// Final regularisation $\varepsilon_i / V_i$.
    pub regularisation_final: f64,
    /// Factor in (0, 1) applied to $\varepsilon$ between stages.
    pub continuation_factor: f64,
    /// $|\dot\delta_i| \le$ this × $V_i$ counts as sticking (for the stick fraction).
    pub stick_velocity_ratio: f64,
    /// Parameters of the equivalent-damping start.
    pub equivalent: EquivalentParams,
}

impl Default for HarmonicParams {
    fn default() -> Self {
        Self {
            n_harmonics: 5,
            n_time_samples: 0,
            tolerance: 1e-10,
            max_newton_per_stage: 40,
            regularisation_start: 1.0,
            regularisation_final: 1e-4,
            continuation_factor: 0.1,
            stick_velocity_ratio: 0.01,
            equivalent: EquivalentParams::default(),
        }
    }
}

impl HarmonicParams {
    /// Set the number of harmonics (1..=500).
    pub fn with_n_harmonics(mut self, n_harmonics: usize) -> Result<Self, Error> {
        if n_harmonics == 0 || n_harmonics > 500 {
            return Err(Error::InvalidInput { what: "n_harmonics must be in 1..=500" });
        }
        self.n_harmonics = n_harmonics;
        Ok(self)
    }
    /// Set the final regularisation ratio (finite, > 0, ≤ `regularisation_start`).
    pub fn with_regularisation_final(mut self, ratio: f64) -> Result<Self, Error> {
        if !(ratio > 0.0 && ratio <= self.regularisation_start) {
            return Err(Error::InvalidInput { what: "regularisation_final must be in (0, regularisation_start]" });
        }
        self.regularisation_final = ratio;
        Ok(self)
    }
    /// Set the Newton tolerance (finite, > 0).
    pub fn with_tolerance(mut self, tolerance: f64) -> Result<Self, Error> {
        if !(tolerance > 0.0 && tolerance.is_finite()) {
            return Err(Error::InvalidInput { what: "tolerance must be finite and > 0" });
        }
        self.tolerance = tolerance;
        Ok(self)
    }

    fn validate(&self) -> Result<(), Error> {
        let ok = self.n_harmonics >= 1
            && self.n_harmonics <= 500
            && self.tolerance > 0.0
            && self.tolerance.is_finite()
            && self.max_newton_per_stage >= 1
            && self.regularisation_final > 0.0
            && self.regularisation_start.is_finite()
            && self.regularisation_final <= self.regularisation_start
            && self.continuation_factor > 0.0
            && self.continuation_factor < 1.0
            && self.stick_velocity_ratio >= 0.0
            && self.stick_velocity_ratio.is_finite();
        if ok { Ok(()) } else { Err(Error::InvalidInput { what: "harmonic-balance parameters out of range" }) }
    }
}

/// Harmonic-balance steady state. Harmonic index `h` is the order $k = 2h+1$.
#[derive(Debug, Clone, PartialEq)]
pub struct HarmonicSolution {
    /// Harmonic orders $k$ (1, 3, …).
    pub orders: Vec<usize>,
    /// $X_{i,k}$ (m): `elongation_m[h][i]`.
    pub elongation_m: Vec<Vec<Complex64>>,
    /// $Y_{j,k}$: `output[h][j]`.
    pub output: Vec<Vec<Complex64>>,
    /// Harmonics of $f_i\,\mathrm{sign}(\dot\delta_i)$ (N): `friction_force_n[h][i]`; the force on
    /// $\delta_i$ is the negative.
    pub friction_force_n: Vec<Vec<Complex64>>,
    /// Fraction of the period with $|\dot\delta_i| \le$ `stick_velocity_ratio`$\,V_i$ (or within
    /// the regularisation band), per inerter.
    pub stick_fraction: Vec<f64>,
    /// Regularisation $\varepsilon/V$ of the returned solution.
    pub regularisation: f64,
    /// Newton iterations over all continuation stages.
    pub newton_iterations: usize,
    /// Final $\|R\|_\infty$ relative to the frictionless $\max_i|d_i\hat F|$.
    pub residual: f64,
    /// Why the solver stopped.
    pub termination: Termination,
    /// The equivalent-damping solution used as the start.
    pub equivalent: EquivalentSolution,
}

// ---------------------------------------------------------------------------------------
// Small dense LU (row major, partial pivoting) for f64 and Complex64, allocation free.

trait Scalar:
    Copy
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Div<Output = Self>
{
    fn modulus(self) -> f64;
}
impl Scalar for f64 {
    fn modulus(self) -> f64 {
        self.abs()
    }
}
impl Scalar for Complex64 {
    fn modulus(self) -> f64 {
        self.norm()
    }
}

/// Factor the row-major `n×n` matrix `a` in place; `false` if a pivot is zero or not finite.
fn lu_factor<T: Scalar>(a: &mut [T], n: usize, piv: &mut [usize]) -> bool {
    for k in 0..n {
        let (mut p, mut best) = (k, a[k * n + k].modulus());
        for i in k + 1..n {
            let m = a[i * n + k].modulus();
            if m > best {
                (p, best) = (i, m);
            }
        }
        if !(best > 0.0 && best.is_finite()) {
            return false;
        }
        piv[k] = p;
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
        }
        let pivot = a[k * n + k];
        for i in k + 1..n {
            let l = a[i * n + k] / pivot;
            a[i * n + k] = l;
            for j in k + 1..n {
                a[i * n + j] = a[i * n + j] - l * a[k * n + j];
            }
        }
    }
    true
}

/// Solve with the factors of [`lu_factor`], overwriting `b`.
fn lu_solve<T: Scalar>(a: &[T], n: usize, piv: &[usize], b: &mut [T]) {
    for k in 0..n {
        b.swap(k, piv[k]);
    }
    for i in 0..n {
        for k in 0..i {
            b[i] = b[i] - a[i * n + k] * b[k];
        }
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for j in i + 1..n {
            s = s - a[i * n + j] * b[j];
        }
        b[i] = s / a[i * n + i];
    }
}

// ---------------------------------------------------------------------------------------
// Input checks.

fn check_block(block: &LinearBlock, n: usize, m: usize) -> Result<(), Error> {
    let dims = [
        ("nl_from_force length", n, block.nl_from_force.len()),
        ("nl_from_nl rows", n, block.nl_from_nl.nrows()),
        ("nl_from_nl columns", n, block.nl_from_nl.ncols()),
        ("out_from_force length", m, block.out_from_force.len()),
        ("out_from_nl rows", m, block.out_from_nl.nrows()),
        ("out_from_nl columns", n, block.out_from_nl.ncols()),
    ];
    for (what, expected, found) in dims {
        if expected != found {
            return Err(Error::DimensionMismatch { what, expected, found });
        }
    }
    let finite = block.nl_from_force.iter().chain(&block.out_from_force).all(|z| z.is_finite())
        && (0..n).all(|i| (0..n).all(|j| block.nl_from_nl[(i, j)].is_finite()))
        && (0..m).all(|i| (0..n).all(|j| block.out_from_nl[(i, j)].is_finite()));
    if !finite {
        return Err(Error::InvalidInput { what: "linear block has non-finite entries" });
    }
    Ok(())
}

fn check_scalars(omega_rad_s: f64, force_n: f64, friction_n: &[f64]) -> Result<(), Error> {
    if !(omega_rad_s > 0.0 && omega_rad_s.is_finite()) {
        return Err(Error::InvalidInput { what: "omega_rad_s must be finite and > 0" });
    }
    if !force_n.is_finite() {
        return Err(Error::InvalidInput { what: "force_n must be finite" });
    }
    if !friction_n.iter().all(|f| *f >= 0.0 && f.is_finite()) {
        return Err(Error::InvalidInput { what: "friction_n must be finite and >= 0" });
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Equivalent damping.

/// Equivalent-damping steady state of `system` at `omega_rad_s` under hub force amplitude
/// `force_n`, with friction levels `friction_n` (one per inerter, N).
///
/// Calls `system.block(omega_rad_s)` once. Errors on bad input or a singular mobility matrix;
/// non-convergence is reported in [`EquivalentSolution::termination`].
pub fn equivalent_damping<S: LinearSystem + ?Sized>(
    system: &S,
    omega_rad_s: f64,
    force_n: f64,
    friction_n: &[f64],
    params: &EquivalentParams,
) -> Result<EquivalentSolution, Error> {
    check_scalars(omega_rad_s, force_n, friction_n)?;
    let n = system.n_friction();
    if friction_n.len() != n {
        return Err(Error::DimensionMismatch { what: "friction_n length", expected: n, found: friction_n.len() });
    }
    let block = system.block(omega_rad_s);
    equivalent_damping_block(&block, system.n_outputs(), omega_rad_s, force_n, friction_n, params)
}

/// [`equivalent_damping`] on a block the caller already has (`n_outputs` = m).
pub fn equivalent_damping_block(
    block: &LinearBlock,
    n_outputs: usize,
    omega_rad_s: f64,
    force_n: f64,
    friction_n: &[f64],
    params: &EquivalentParams,
) -> Result<EquivalentSolution, Error> {
    let n = friction_n.len();
    check_block(block, n, n_outputs)?;
    check_scalars(omega_rad_s, force_n, friction_n)?;
    if !(params.tolerance > 0.0 && params.tolerance.is_finite()) || params.max_iterations == 0 {
        return Err(Error::InvalidInput { what: "equivalent-damping parameters out of range" });
    }
    let omega = omega_rad_s;
    let iw = Complex64::new(0.0, omega);
    let lin: Vec<Complex64> = block.nl_from_force.iter().map(|d| d * force_n).collect();
    let active: Vec<usize> = (0..n).filter(|&i| friction_n[i] > 0.0).collect();
    let na = active.len();
    let pstar: Vec<f64> = active.iter().map(|&i| 4.0 * friction_n[i] / PI).collect();
    // First iterate from the frictionless response (c = 0): g = π v / (4 f).
    let mut g: Vec<f64> = active.iter().zip(&pstar).map(|(&i, p)| omega * lin[i].norm() / p).collect();
    let g_max = g.iter().cloned().fold(0.0, f64::max);
    let gbar: Vec<f64> = g.iter().map(|&x| if x > 0.0 { x } else { g_max }).collect();

    let mut work = EqWork::new(block, &active, iw, &lin);
    let (mut iterations, mut residual, mut change) = (0, 0.0, 0.0);
    let mut termination = Termination::Converged;
    if na > 0 && g_max > 0.0 {
        let mut v_prev: Vec<f64> = active.iter().map(|&i| omega * lin[i].norm()).collect();
        // Below this share of its frictionless velocity an inerter counts as locked: the
        // Newton iterates then approach g = 0 geometrically and their relative change stays
        // large, so they are snapped to the lock instead of being followed.
        let v_locked: Vec<f64> = v_prev.iter().map(|v| LOCK_VELOCITY_FRACTION * v).collect();
        let mut v = vec![0.0; na];
        let (mut psi, mut dg, mut trial_g) = (vec![0.0; na], vec![0.0; na], vec![0.0; na]);
        let mut jac = vec![0.0; na * na];
        let mut piv = vec![0; na];
        loop {
            if !work.solve(&g, true) {
                return Err(Error::Singular { what: "equivalent damping (iωG + diag(g))" });
            }
            let merit = work.psi(&g, &gbar, &pstar, &mut psi);
            residual = psi.iter().fold(0.0, |a: f64, x| a.max(x.abs()));
            change = 0.0;
            let mut snapped = false;
            for a in 0..na {
                v[a] = g[a] * work.p[a].norm();
                if v[a] < v_locked[a] && g[a] > 0.0 {
                    g[a] = 0.0;
                    v[a] = 0.0;
                    snapped = true;
                }
                let scale = v[a].max(v_prev[a]);
                if scale > v_locked[a] {
                    change = f64::max(change, (v[a] - v_prev[a]).abs() / scale);
                }
            }
            if snapped && !work.solve(&g, true) {
                return Err(Error::Singular { what: "equivalent damping (iωG + diag(g))" });
            }
            v_prev.copy_from_slice(&v);
            if change < params.tolerance && residual < params.tolerance {
                break;
            }
            if iterations >= params.max_iterations {
                termination = Termination::MaxIterations;
                break;
            }
            iterations += 1;
            // Semismooth Newton step on min(g/ḡ, φ) = 0.
            for a in 0..na {
                let pa = work.p[a];
                let pn = pa.norm();
                if g[a] / gbar[a] <= psi_phi(pn, pstar[a]) || pn == 0.0 {
                    jac[a * na..(a + 1) * na].fill(0.0);
                    jac[a * na + a] = 1.0;
                    dg[a] = -g[a];
                } else {
                    for b in 0..na {
                        // dφ_a/dg_b = Re(conj(p_a) (A⁻¹)_ab p_b) / (|p_a| p*_a)
                        jac[a * na + b] = (pa.conj() * work.inv[a * na + b] * work.p[b]).re / (pn * pstar[a]);
                    }
                    dg[a] = -psi_phi(pn, pstar[a]);
                }
            }
            let newton_ok = lu_factor(&mut jac, na, &mut piv) && {
                lu_solve(&jac, na, &piv, &mut dg);
                dg.iter().all(|x| x.is_finite())
            };
            let mut accepted = false;
            if newton_ok {
                let mut alpha = 1.0;
                for _ in 0..30 {
                    for a in 0..na {
                        trial_g[a] = (g[a] + alpha * dg[a]).max(0.0);
                    }
                    if work.solve(&trial_g, false)
                        && work.psi(&trial_g, &gbar, &pstar, &mut psi) <= (1.0 - 1e-4 * alpha) * merit
                    {
                        accepted = true;
                        break;
                    }
                    alpha *= 0.5;
                }
            }
            if accepted {
                g.copy_from_slice(&trial_g);
            } else {
                // The paper's plain step g ← π v / (4 f), from the current forces.
                work.solve(&g, false);
                for a in 0..na {
                    g[a] *= work.p[a].norm() / pstar[a];
                }
            }
        }
    } else if na > 0 {
        // No forcing reaches the friction coordinates: every inerter stays at rest.
        g.fill(0.0);
        if !work.solve(&g, false) {
            return Err(Error::Singular { what: "equivalent damping (iωG + diag(g))" });
        }
    }
    // Assemble the response from the damper forces p.
    let p_full: Vec<Complex64> = {
        let mut p = vec![Complex64::new(0.0, 0.0); n];
        if na > 0 {
            for (a, &i) in active.iter().enumerate() {
                p[i] = work.p[a];
            }
        }
        p
    };
    let mut elongation_m = lin.clone();
    let mut damping = vec![Some(0.0); n];
    let mut locked = vec![false; n];
    for i in 0..n {
        for &j in &active {
            elongation_m[i] += block.nl_from_nl[(i, j)] * p_full[j];
        }
    }
    for (a, &i) in active.iter().enumerate() {
        // Δ = −g p /(iω) exactly (0 when locked).
        elongation_m[i] = Complex64::new(0.0, g[a] / omega) * p_full[i];
        locked[i] = g[a] == 0.0;
        damping[i] = if locked[i] { None } else { Some(1.0 / g[a]) };
    }
    let output = (0..n_outputs)
        .map(|j| {
            block.out_from_force[j] * force_n
                + active.iter().map(|&i| block.out_from_nl[(j, i)] * p_full[i]).sum::<Complex64>()
        })
        .collect();
    Ok(EquivalentSolution {
        elongation_m,
        output,
        friction_force_n: p_full.iter().map(|p| -p).collect(),
        damping_ns_per_m: damping,
        locked,
        iterations,
        residual,
        velocity_change: change,
        termination,
    })
}

/// Velocity, as a share of the frictionless one, below which an inerter counts as locked.
const LOCK_VELOCITY_FRACTION: f64 = 1e-12;

#[inline]
fn psi_phi(p_norm: f64, pstar: f64) -> f64 {
    1.0 - p_norm / pstar
}

/// Workspace of the equivalent-damping solves on the active set.
struct EqWork {
    na: usize,
    /// iω G_AA (row major).
    zg: Vec<Complex64>,
    /// Right-hand side −iω d_A F̂.
    rhs: Vec<Complex64>,
    lu: Vec<Complex64>,
    piv: Vec<usize>,
    /// Damper forces on δ_A.
    p: Vec<Complex64>,
    /// (iωG_AA + diag g)⁻¹, row major.
    inv: Vec<Complex64>,
    col: Vec<Complex64>,
}

impl EqWork {
    fn new(block: &LinearBlock, active: &[usize], iw: Complex64, lin: &[Complex64]) -> Self {
        let na = active.len();
        let mut zg = vec![Complex64::new(0.0, 0.0); na * na];
        for (a, &i) in active.iter().enumerate() {
            for (b, &j) in active.iter().enumerate() {
                zg[a * na + b] = iw * block.nl_from_nl[(i, j)];
            }
        }
        let rhs = active.iter().map(|&i| -iw * lin[i]).collect();
        let z = Complex64::new(0.0, 0.0);
        Self {
            na,
            zg,
            rhs,
            lu: vec![z; na * na],
            piv: vec![0; na],
            p: vec![z; na],
            inv: vec![z; na * na],
            col: vec![z; na],
        }
    }

    /// p = (iωG + diag g)⁻¹ rhs, and the inverse if asked. `false` when singular.
    fn solve(&mut self, g: &[f64], want_inverse: bool) -> bool {
        let na = self.na;
        self.lu.copy_from_slice(&self.zg);
        for a in 0..na {
            self.lu[a * na + a] += g[a];
        }
        if !lu_factor(&mut self.lu, na, &mut self.piv) {
            return false;
        }
        self.p.copy_from_slice(&self.rhs);
        lu_solve(&self.lu, na, &self.piv, &mut self.p);
        if want_inverse {
            for b in 0..na {
                self.col.fill(Complex64::new(0.0, 0.0));
                self.col[b] = Complex64::new(1.0, 0.0);
                lu_solve(&self.lu, na, &self.piv, &mut self.col);
                for a in 0..na {
                    self.inv[a * na + b] = self.col[a];
                }
            }
        }
        self.p.iter().all(|z| z.is_finite())
    }

    /// Complementarity residual min(g/ḡ, φ) into `psi`; returns Σψ².
    fn psi(&self, g: &[f64], gbar: &[f64], pstar: &[f64], psi: &mut [f64]) -> f64 {
        let mut merit = 0.0;
        for a in 0..self.na {
            psi[a] = (g[a] / gbar[a]).min(psi_phi(self.p[a].norm(), pstar[a]));
            merit += psi[a] * psi[a];
        }
        merit
    }
}

// ---------------------------------------------------------------------------------------
// Exact-integration AFT of f·clamp(v/ε, −1, 1) for one coordinate.

struct Aft {
    n_harm: usize,
    n_half: usize,
    /// e^{ikθ_j}, θ_j = jπ/n_half, j = 0..=n_half: `table[j * H + h]`.
    table: Vec<Complex64>,
    /// Velocity harmonics W_h = i k ω X_h.
    w: Vec<Complex64>,
    /// Band integrals E(m) = ∫_band e^{imθ} dθ, m = −2K + 2·idx, idx = 0..K+H.
    e: Vec<Complex64>,
    samples: Vec<f64>,
    bounds: Vec<f64>,
}

impl Aft {
    fn new(n_harm: usize, n_half: usize) -> Self {
        let mut table = Vec::with_capacity((n_half + 1) * n_harm);
        for j in 0..=n_half {
            let theta = j as f64 * PI / n_half as f64;
            for h in 0..n_harm {
                table.push(Complex64::from_polar(1.0, (2 * h + 1) as f64 * theta));
            }
        }
        let z = Complex64::new(0.0, 0.0);
        let k_max = 2 * n_harm - 1;
        Self {
            n_harm,
            n_half,
            table,
            w: vec![z; n_harm],
            e: vec![z; k_max + n_harm],
            samples: vec![0.0; n_half + 1],
            bounds: Vec::with_capacity(64),
        }
    }

    /// v(θ) and dv/dθ.
    fn velocity(&self, theta: f64) -> (f64, f64) {
        let z = Complex64::from_polar(1.0, theta);
        let z2 = z * z;
        let (mut zk, mut v, mut dv) = (z, 0.0, 0.0);
        for (h, w) in self.w.iter().enumerate() {
            let t = w * zk;
            v += t.re;
            dv -= (2 * h + 1) as f64 * t.im;
            zk *= z2;
        }
        (v, dv)
    }

    /// Root of v(θ) = level in [a, b] (v − level changes sign there): safeguarded Newton
    /// from the secant point, to 1e-13 rad.
    fn crossing(&self, a: f64, b: f64, level: f64) -> f64 {
        let (fa, fb) = (self.velocity(a).0 - level, self.velocity(b).0 - level);
        let (mut lo, mut hi) = if fa < 0.0 { (a, b) } else { (b, a) };
        let mut t = if fa != fb { (a - fa * (b - a) / (fb - fa)).clamp(a.min(b), a.max(b)) } else { 0.5 * (a + b) };
        for _ in 0..60 {
            let (v, dv) = self.velocity(t);
            let ft = v - level;
            if ft == 0.0 {
                return t;
            }
            if ft < 0.0 {
                lo = t;
            } else {
                hi = t;
            }
            let (mn, mx) = (lo.min(hi), lo.max(hi));
            let newton = t - ft / dv;
            let next = if dv != 0.0 && newton > mn && newton < mx { newton } else { 0.5 * (mn + mx) };
            let done = (next - t).abs() <= 1e-13 || mx - mn <= 1e-13;
            t = next;
            if done {
                break;
            }
        }
        t
    }

    /// Harmonics Φ_h of f·clamp(v/ε) for the coordinate with displacement harmonics `x`
    /// into `phi`; if `blocks` is given, the 2×2 real blocks ∂(Re,Im)Φ_h/∂(Re,Im)X_l at
    /// `blocks[h * H + l]`. Returns the fraction of the grid with |v| ≤ `stick_velocity` and
    /// whether v stayed inside the band over the whole period.
    #[allow(clippy::too_many_arguments)]
    fn harmonics(
        &mut self,
        x: &[Complex64],
        omega: f64,
        friction: f64,
        eps: f64,
        stick_velocity: f64,
        phi: &mut [Complex64],
        blocks: Option<&mut [[f64; 4]]>,
    ) -> (f64, bool) {
        let nh = self.n_harm;
        let k_max = 2 * nh - 1;
        for h in 0..nh {
            self.w[h] = Complex64::new(0.0, (2 * h + 1) as f64 * omega) * x[h];
        }
        let mut n_stick = 0;
        for j in 0..=self.n_half {
            let row = &self.table[j * nh..(j + 1) * nh];
            self.samples[j] = self.w.iter().zip(row).map(|(w, z)| (w * z).re).sum();
            if j < self.n_half && self.samples[j].abs() <= stick_velocity {
                n_stick += 1;
            }
        }
        let region = |v: f64| {
            if v > eps {
                1i8
            } else if v < -eps {
                -1
            } else {
                0
            }
        };
        let mut bounds = std::mem::take(&mut self.bounds);
        bounds.clear();
        bounds.push(0.0);
        let dt = PI / self.n_half as f64;
        for j in 0..self.n_half {
            let (r0, r1) = (region(self.samples[j]), region(self.samples[j + 1]));
            if r0 == r1 {
                continue;
            }
            let (mut start, end) = (j as f64 * dt, (j + 1) as f64 * dt);
            let levels: [(bool, f64); 2] =
                if r1 > r0 { [(r0 == -1, -eps), (r1 == 1, eps)] } else { [(r0 == 1, eps), (r1 == -1, -eps)] };
            for (cross, level) in levels {
                if cross {
                    start = self.crossing(start, end, level);
                    bounds.push(start);
                }
            }
        }
        bounds.push(PI);
        phi.fill(Complex64::new(0.0, 0.0));
        self.e.fill(Complex64::new(0.0, 0.0));
        let (mut any_band, mut any_slip) = (false, false);
        for piece in bounds.windows(2) {
            let half = 0.5 * (piece[1] - piece[0]);
            if half <= 0.0 {
                continue;
            }
            let mid = 0.5 * (piece[0] + piece[1]);
            let vm = self.velocity(mid).0;
            if vm.abs() > eps {
                any_slip = true;
                // ∫ ±f e^{−ikθ} = ±f e^{−ik·mid} 2 sin(k·half)/k, doubled for the half period.
                let s = (2.0 / PI) * friction * vm.signum();
                let (step, mut zk) = (Complex64::from_polar(1.0, -2.0 * mid), Complex64::from_polar(1.0, -mid));
                for (h, p) in phi.iter_mut().enumerate() {
                    let k = (2 * h + 1) as f64;
                    *p += zk * (s * 2.0 * (k * half).sin() / k);
                    zk *= step;
                }
            } else {
                any_band = true;
                // E(m) = e^{im·mid} 2 sin(m·half)/m, both factors by recurrence in m.
                let (step, step_w) = (Complex64::from_polar(1.0, 2.0 * mid), Complex64::from_polar(1.0, 2.0 * half));
                let mut zm = Complex64::from_polar(1.0, -2.0 * k_max as f64 * mid);
                let mut zw = Complex64::from_polar(1.0, -2.0 * k_max as f64 * half);
                for (idx, e) in self.e.iter_mut().enumerate() {
                    let m = -2.0 * k_max as f64 + 2.0 * idx as f64;
                    let len = if m == 0.0 { 2.0 * half } else { 2.0 * zw.im / m };
                    *e += zm * len;
                    zm *= step;
                    zw *= step_w;
                }
            }
        }
        self.bounds = bounds;
        let c0 = friction / (PI * eps);
        if any_band {
            for (h, p) in phi.iter_mut().enumerate() {
                let mut s = Complex64::new(0.0, 0.0);
                for l in 0..nh {
                    s += self.w[l] * self.e[l + k_max - h] + self.w[l].conj() * self.e[k_max - (l + h + 1)];
                }
                *p += s * c0;
            }
        }
        if let Some(blocks) = blocks {
            for h in 0..nh {
                for l in 0..nh {
                    let lw = (2 * l + 1) as f64 * omega;
                    let a = Complex64::new(0.0, c0 * lw) * self.e[l + k_max - h];
                    let b = Complex64::new(0.0, -c0 * lw) * self.e[k_max - (l + h + 1)];
                    blocks[h * nh + l] = [a.re + b.re, -a.im + b.im, a.im + b.im, a.re - b.re];
                }
            }
        }
        (n_stick as f64 / self.n_half as f64, !any_slip)
    }
}

// ---------------------------------------------------------------------------------------
// Harmonic balance.

/// Harmonic-balance steady state of `system` (see the module docs).
///
/// Calls `system.block(k·omega_rad_s)` once per harmonic k = 1, 3, …, 2H−1.
pub fn harmonic_balance<S: LinearSystem + ?Sized>(
    system: &S,
    omega_rad_s: f64,
    force_n: f64,
    friction_n: &[f64],
    params: &HarmonicParams,
) -> Result<HarmonicSolution, Error> {
    params.validate()?;
    check_scalars(omega_rad_s, force_n, friction_n)?;
    let n = system.n_friction();
    if friction_n.len() != n {
        return Err(Error::DimensionMismatch { what: "friction_n length", expected: n, found: friction_n.len() });
    }
    let blocks: Vec<LinearBlock> =
        (0..params.n_harmonics).map(|h| system.block((2 * h + 1) as f64 * omega_rad_s)).collect();
    harmonic_balance_blocks(&blocks, system.n_outputs(), omega_rad_s, force_n, friction_n, params)
}

/// [`harmonic_balance`] on cached blocks: `blocks[h]` is the block at $(2h+1)\omega$
/// (exactly `params.n_harmonics` of them), `n_outputs` = m.
pub fn harmonic_balance_blocks(
    blocks: &[LinearBlock],
    n_outputs: usize,
    omega_rad_s: f64,
    force_n: f64,
    friction_n: &[f64],
    params: &HarmonicParams,
) -> Result<HarmonicSolution, Error> {
    params.validate()?;
    check_scalars(omega_rad_s, force_n, friction_n)?;
    let (n, nh) = (friction_n.len(), params.n_harmonics);
    if blocks.len() != nh {
        return Err(Error::DimensionMismatch {
            what: "number of blocks (n_harmonics)",
            expected: nh,
            found: blocks.len(),
        });
    }
    for b in blocks {
        check_block(b, n, n_outputs)?;
    }
    let omega = omega_rad_s;
    let eq = equivalent_damping_block(&blocks[0], n_outputs, omega, force_n, friction_n, &params.equivalent)?;
    let mut prob = HbProblem::new(blocks, omega, force_n, friction_n, params);
    let x_scale = prob.d1.iter().fold(0.0, |a: f64, d| a.max(d.norm()));
    // Velocity scales V_i: equivalent-damping amplitude, else frictionless, else the largest.
    let mut vscale: Vec<f64> = (0..n)
        .map(|i| {
            omega
                * if eq.locked[i] || eq.elongation_m[i].norm() == 0.0 {
                    prob.d1[i].norm()
                } else {
                    eq.elongation_m[i].norm()
                }
        })
        .collect();
    let vmax = vscale.iter().cloned().fold(0.0, f64::max);
    vscale.iter_mut().filter(|v| **v == 0.0).for_each(|v| *v = vmax);

    let mut x = vec![0.0; 2 * n * nh];
    let (mut iterations, mut termination, mut reached) = (0, Termination::Converged, params.regularisation_final);
    if prob.active.is_empty() || x_scale == 0.0 || vmax == 0.0 {
        // Frictionless, unforced, or forcing not reaching δ: the linear response.
        for i in 0..n {
            (x[2 * i], x[2 * i + 1]) = (prob.d1[i].re, prob.d1[i].im);
        }
    } else {
        for i in 0..n {
            (x[2 * i], x[2 * i + 1]) = (eq.elongation_m[i].re, eq.elongation_m[i].im);
        }
        let mut ratio = params.regularisation_start;
        let mut good: Option<f64> = None;
        let mut failures = 0;
        let mut trial = x.clone();
        // Predictor: an inerter whose velocity stayed inside the band |v| < ε is in the viscous
        // (locked) regime where δ ∝ ε; rescale it with ε when that lowers the residual.
        let no_stick = vec![-1.0; n];
        loop {
            let eps: Vec<f64> = vscale.iter().map(|v| v * ratio).collect();
            trial.copy_from_slice(&x);
            if let Some(r2) = good {
                let in_band = prob.all_band.clone();
                let base = prob.evaluate(&x, &eps, &no_stick, false);
                for (h, i) in (0..nh).flat_map(|h| (0..n).map(move |i| (h, i))) {
                    if in_band[i] {
                        trial[2 * (h * n + i)] *= ratio / r2;
                        trial[2 * (h * n + i) + 1] *= ratio / r2;
                    }
                }
                if prob.evaluate(&trial, &eps, &no_stick, false).partial_cmp(&base) != Some(std::cmp::Ordering::Less) {
                    trial.copy_from_slice(&x);
                }
            }
            let (status, it) = prob.newton(&mut trial, &eps, x_scale, params);
            iterations += it;
            if status == Termination::Converged {
                x.copy_from_slice(&trial);
                good = Some(ratio);
                failures = 0;
                if ratio <= params.regularisation_final {
                    break;
                }
                ratio *= params.continuation_factor;
                if ratio < params.regularisation_final * (1.0 + 1e-9) {
                    ratio = params.regularisation_final;
                }
            } else {
                failures += 1;
                termination = status;
                match good {
                    Some(g) if failures <= 3 => ratio = (g * ratio).sqrt(),
                    _ => {
                        if good.is_none() {
                            x.copy_from_slice(&trial);
                        }
                        break;
                    }
                }
            }
        }
        reached = good.unwrap_or(ratio);
        if good == Some(params.regularisation_final) {
            termination = Termination::Converged;
        }
    }
    // Final evaluation: residual, friction harmonics, stick fractions, outputs.
    let eps: Vec<f64> = vscale.iter().map(|v| v * reached).collect();
    let stick_velocity: Vec<f64> =
        vscale.iter().zip(&eps).map(|(v, e)| (v * params.stick_velocity_ratio).max(*e)).collect();
    let unforced = x_scale == 0.0 || vmax == 0.0;
    let residual = if unforced {
        0.0
    } else {
        prob.evaluate(&x, &eps, &stick_velocity, false);
        prob.res_inf() / x_scale
    };
    let mut stick_fraction = prob.stick.clone();
    if unforced {
        stick_fraction.fill(1.0);
    }
    for (i, s) in stick_fraction.iter_mut().enumerate() {
        if friction_n[i] == 0.0 {
            *s = 0.0;
        }
    }
    let cx = |h: usize, i: usize| Complex64::new(x[2 * (h * n + i)], x[2 * (h * n + i) + 1]);
    let elongation_m: Vec<Vec<Complex64>> = (0..nh).map(|h| (0..n).map(|i| cx(h, i)).collect()).collect();
    let friction_force_n: Vec<Vec<Complex64>> = (0..nh).map(|h| prob.phi[h * n..(h + 1) * n].to_vec()).collect();
    let output = (0..nh)
        .map(|h| {
            (0..n_outputs)
                .map(|j| {
                    let forced = if h == 0 { blocks[0].out_from_force[j] * force_n } else { Complex64::new(0.0, 0.0) };
                    forced - (0..n).map(|i| blocks[h].out_from_nl[(j, i)] * friction_force_n[h][i]).sum::<Complex64>()
                })
                .collect()
        })
        .collect();
    Ok(HarmonicSolution {
        orders: (0..nh).map(|h| 2 * h + 1).collect(),
        elongation_m,
        output,
        friction_force_n,
        stick_fraction,
        regularisation: reached,
        newton_iterations: iterations,
        residual,
        termination,
        equivalent: eq,
    })
}

/// The HB residual and Jacobian in real form: unknown `2(h n + i) + {0: Re, 1: Im}`.
struct HbProblem<'a> {
    n: usize,
    nh: usize,
    omega: f64,
    friction: &'a [f64],
    /// G(kω) row major per harmonic: `g[h][m * n + i]`.
    g: Vec<Vec<Complex64>>,
    /// d(ω) F̂.
    d1: Vec<Complex64>,
    active: Vec<usize>,
    aft: Aft,
    xi: Vec<Complex64>,
    phi_i: Vec<Complex64>,
    /// Φ: `phi[h * n + i]`.
    phi: Vec<Complex64>,
    /// Per active inerter a: H×H blocks at `dblk[(a * H + h) * H + l]`.
    dblk: Vec<[f64; 4]>,
    stick: Vec<f64>,
    /// Whether inerter i's velocity stayed in the band |v| ≤ ε over the whole period.
    all_band: Vec<bool>,
    res: Vec<f64>,
    jac: Vec<f64>,
    lu: Vec<f64>,
    piv: Vec<usize>,
    dx: Vec<f64>,
    zero_stick: Vec<f64>,
}

impl<'a> HbProblem<'a> {
    fn new(blocks: &[LinearBlock], omega: f64, force_n: f64, friction: &'a [f64], params: &HarmonicParams) -> Self {
        let (n, nh) = (friction.len(), params.n_harmonics);
        let g = blocks.iter().map(|b| (0..n * n).map(|mi| b.nl_from_nl[(mi / n, mi % n)]).collect()).collect();
        let d1 = blocks[0].nl_from_force.iter().map(|d| d * force_n).collect();
        let active: Vec<usize> = (0..n).filter(|&i| friction[i] > 0.0).collect();
        let per_period = if params.n_time_samples > 0 { params.n_time_samples } else { (32 * (2 * nh - 1)).max(128) };
        let n_half = (per_period / 2).max(8);
        let z = Complex64::new(0.0, 0.0);
        let dim = 2 * n * nh;
        Self {
            n,
            nh,
            omega,
            friction,
            g,
            d1,
            dblk: vec![[0.0; 4]; active.len() * nh * nh],
            active,
            aft: Aft::new(nh, n_half),
            xi: vec![z; nh],
            phi_i: vec![z; nh],
            phi: vec![z; n * nh],
            stick: vec![0.0; n],
            all_band: vec![false; n],
            res: vec![0.0; dim],
            jac: vec![0.0; dim * dim],
            lu: vec![0.0; dim * dim],
            piv: vec![0; dim],
            dx: vec![0.0; dim],
            zero_stick: vec![-1.0; n],
        }
    }

    /// Residual (and Jacobian) at `x`; returns Σ R².
    fn evaluate(&mut self, x: &[f64], eps: &[f64], stick_velocity: &[f64], want_jac: bool) -> f64 {
        let (n, nh) = (self.n, self.nh);
        self.phi.fill(Complex64::new(0.0, 0.0));
        for (a, &i) in self.active.iter().enumerate() {
            for h in 0..nh {
                self.xi[h] = Complex64::new(x[2 * (h * n + i)], x[2 * (h * n + i) + 1]);
            }
            let blocks = if want_jac { Some(&mut self.dblk[a * nh * nh..(a + 1) * nh * nh]) } else { None };
            (self.stick[i], self.all_band[i]) = self.aft.harmonics(
                &self.xi,
                self.omega,
                self.friction[i],
                eps[i],
                stick_velocity[i],
                &mut self.phi_i,
                blocks,
            );
            for h in 0..nh {
                self.phi[h * n + i] = self.phi_i[h];
            }
        }
        let mut merit = 0.0;
        for h in 0..nh {
            for m in 0..n {
                let mut r = Complex64::new(x[2 * (h * n + m)], x[2 * (h * n + m) + 1]);
                if h == 0 {
                    r -= self.d1[m];
                }
                for &i in &self.active {
                    r += self.g[h][m * n + i] * self.phi[h * n + i];
                }
                (self.res[2 * (h * n + m)], self.res[2 * (h * n + m) + 1]) = (r.re, r.im);
                merit += r.norm_sqr();
            }
        }
        if want_jac {
            let dim = 2 * n * nh;
            self.jac.fill(0.0);
            for r in 0..dim {
                self.jac[r * dim + r] = 1.0;
            }
            for h in 0..nh {
                for m in 0..n {
                    let row = 2 * (h * n + m);
                    for (a, &i) in self.active.iter().enumerate() {
                        let gm = self.g[h][m * n + i];
                        for l in 0..nh {
                            let d = self.dblk[(a * nh + h) * nh + l];
                            let col = 2 * (l * n + i);
                            self.jac[row * dim + col] += gm.re * d[0] - gm.im * d[2];
                            self.jac[row * dim + col + 1] += gm.re * d[1] - gm.im * d[3];
                            self.jac[(row + 1) * dim + col] += gm.im * d[0] + gm.re * d[2];
                            self.jac[(row + 1) * dim + col + 1] += gm.im * d[1] + gm.re * d[3];
                        }
                    }
                }
            }
        }
        merit
    }

    fn res_inf(&self) -> f64 {
        self.res.iter().fold(0.0, |a: f64, r| a.max(r.abs()))
    }

    /// Newton with backtracking on Σ R² at fixed ε; returns (status, iterations).
    fn newton(&mut self, x: &mut [f64], eps: &[f64], x_scale: f64, params: &HarmonicParams) -> (Termination, usize) {
        let dim = x.len();
        let no_stick = std::mem::take(&mut self.zero_stick);
        let mut merit = self.evaluate(x, eps, &no_stick, true);
        let mut status = Termination::MaxIterations;
        let mut it = 0;
        let mut x0 = vec![0.0; dim];
        loop {
            if !merit.is_finite() {
                status = Termination::Stalled;
                break;
            }
            if self.res_inf() <= params.tolerance * x_scale {
                status = Termination::Converged;
                break;
            }
            if it >= params.max_newton_per_stage {
                break;
            }
            it += 1;
            self.lu.copy_from_slice(&self.jac);
            if !lu_factor(&mut self.lu, dim, &mut self.piv) {
                status = Termination::Stalled;
                break;
            }
            for (d, r) in self.dx.iter_mut().zip(&self.res) {
                *d = -r;
            }
            lu_solve(&self.lu, dim, &self.piv, &mut self.dx);
            x0.copy_from_slice(x);
            let mut alpha = 1.0;
            let mut accepted = false;
            for _ in 0..20 {
                for ((xv, x0v), d) in x.iter_mut().zip(&x0).zip(&self.dx) {
                    *xv = x0v + alpha * d;
                }
                let trial = self.evaluate(x, eps, &no_stick, true);
                if trial <= (1.0 - 1e-4 * alpha) * merit {
                    merit = trial;
                    accepted = true;
                    break;
                }
                alpha *= 0.5;
            }
            if !accepted {
                x.copy_from_slice(&x0);
                self.evaluate(x, eps, &no_stick, true);
                // At round-off level the Armijo test cannot pass: accept a near-tolerance point.
                let near = self.res_inf() <= 1e3 * params.tolerance * x_scale;
                status = if near { Termination::Converged } else { Termination::Stalled };
                break;
            }
        }
        self.zero_stick = no_stick;
        (status, it)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;
    use faer::linalg::solvers::Solve;

    type C = Complex64;

    /// Mass–spring chain: spring `stiffness[0]` from ground to mass 0, `stiffness[j]` between
    /// masses j−1 and j; damping C = β K; force on `force_dof`; δ_p = x_b − x_a for `pairs[p] = (a, b)`;
    /// outputs: every mass displacement.
    struct Chain {
        mass_kg: Vec<f64>,
        stiffness_n_per_m: Vec<f64>,
        beta_s: f64,
        force_dof: usize,
        pairs: Vec<(usize, usize)>,
    }

    impl Chain {
        fn k_matrix(&self) -> Vec<Vec<f64>> {
            let nd = self.mass_kg.len();
            let mut k = vec![vec![0.0; nd]; nd];
            k[0][0] += self.stiffness_n_per_m[0];
            for j in 1..nd {
                let s = self.stiffness_n_per_m[j];
                k[j - 1][j - 1] += s;
                k[j][j] += s;
                k[j - 1][j] -= s;
                k[j][j - 1] -= s;
            }
            k
        }
        /// B (nd × n): δ = Bᵀ x.
        fn b_matrix(&self) -> Vec<Vec<f64>> {
            let mut b = vec![vec![0.0; self.pairs.len()]; self.mass_kg.len()];
            for (p, &(a, c)) in self.pairs.iter().enumerate() {
                b[a][p] -= 1.0;
                b[c][p] += 1.0;
            }
            b
        }
    }

    impl LinearSystem for Chain {
        fn n_friction(&self) -> usize {
            self.pairs.len()
        }
        fn n_outputs(&self) -> usize {
            self.mass_kg.len()
        }
        fn block(&self, w: f64) -> LinearBlock {
            let (nd, n) = (self.mass_kg.len(), self.pairs.len());
            let (k, b) = (self.k_matrix(), self.b_matrix());
            let mass = |i: usize, j: usize| if i == j { self.mass_kg[i] } else { 0.0 };
            let dyn_stiff =
                Mat::<C>::from_fn(nd, nd, |i, j| C::new(k[i][j] - w * w * mass(i, j), w * self.beta_s * k[i][j]));
            let lu = dyn_stiff.partial_piv_lu();
            let mut rhs = Mat::<C>::from_fn(nd, n + 1, |i, j| {
                C::new(if j == 0 { if i == self.force_dof { 1.0 } else { 0.0 } } else { b[i][j - 1] }, 0.0)
            });
            lu.solve_in_place(rhs.as_mut());
            let bt = |p: usize, col: usize| (0..nd).map(|i| rhs[(i, col)] * b[i][p]).sum::<C>();
            LinearBlock {
                nl_from_force: (0..n).map(|p| bt(p, 0)).collect(),
                nl_from_nl: Mat::from_fn(n, n, |p, q| bt(p, q + 1)),
                out_from_force: (0..nd).map(|j| rhs[(j, 0)]).collect(),
                out_from_nl: Mat::from_fn(nd, n, |j, q| rhs[(j, q + 1)]),
            }
        }
    }

    /// m ẍ + c ẋ + k x = F + p, δ = x, output x.
    struct Sdof {
        mass_kg: f64,
        damping_ns_per_m: f64,
        stiffness_n_per_m: f64,
    }

    impl LinearSystem for Sdof {
        fn n_friction(&self) -> usize {
            1
        }
        fn n_outputs(&self) -> usize {
            1
        }
        fn block(&self, w: f64) -> LinearBlock {
            let g = 1.0 / C::new(self.stiffness_n_per_m - self.mass_kg * w * w, self.damping_ns_per_m * w);
            LinearBlock {
                nl_from_force: vec![g],
                nl_from_nl: Mat::from_fn(1, 1, |_, _| g),
                out_from_force: vec![g],
                out_from_nl: Mat::from_fn(1, 1, |_, _| g),
            }
        }
    }

    fn rel(a: C, b: C) -> f64 {
        (a - b).norm() / b.norm().max(f64::MIN_POSITIVE)
    }

    fn hb_params(n_harmonics: usize) -> HarmonicParams {
        HarmonicParams::default().with_n_harmonics(n_harmonics).unwrap()
    }

    // ------------------------------------------------------------------ 1-DOF

    #[test]
    fn equivalent_damping_matches_the_closed_form() {
        let sys = Sdof { mass_kg: 1.0, damping_ns_per_m: 0.0, stiffness_n_per_m: 1.0 };
        for &(w, f, fr) in &[(0.8, 1.0, 0.3), (1.5, 1.0, 0.5), (0.3, 2.0, 1.4), (1.2, 1.0, 0.75)] {
            let sol = equivalent_damping(&sys, w, f, &[fr], &EquivalentParams::default()).unwrap();
            let closed = (f * f - (4.0 * fr / PI).powi(2)).sqrt() / (1.0 - w * w).abs();
            let z = sol.elongation_m[0].norm();
            assert_eq!(sol.termination, Termination::Converged);
            assert!(!sol.locked[0]);
            assert!((z - closed).abs() < 1e-9 * closed, "{w} {fr}: {z} vs {closed}");
            assert!(rel(sol.output[0], sol.elongation_m[0]) < 1e-14);
            let c = sol.damping_ns_per_m[0].unwrap();
            assert!((c - 4.0 * fr / (PI * w * z)).abs() < 1e-8 * c);
        }
    }

    #[test]
    fn equivalent_damping_next_to_the_locking_threshold() {
        let sys = Sdof { mass_kg: 1.0, damping_ns_per_m: 0.0, stiffness_n_per_m: 1.0 };
        let threshold = PI / 4.0; // F̂ = 1: locks when 4f/π ≥ 1
        for factor in [1.0 - 1e-4, 1.0 - 1e-7, 1.0 + 1e-7, 1.0 + 1e-4] {
            let sol = equivalent_damping(&sys, 0.8, 1.0, &[threshold * factor], &EquivalentParams::default()).unwrap();
            assert_eq!(sol.termination, Termination::Converged, "{factor}");
            assert_eq!(sol.locked[0], factor > 1.0, "{factor}");
            assert!(sol.iterations < 60, "{factor}: {}", sol.iterations);
        }
        let params = EquivalentParams::default().with_max_iterations(1).unwrap();
        let sol = equivalent_damping(&sys, 0.8, 1.0, &[0.5], &params).unwrap();
        assert_eq!(sol.termination, Termination::MaxIterations);
    }

    /// Den Hartog (1931), c = 0: non-stop steady motion with two stops per cycle,
    /// half-period x(s) = e cos ω_n s + β e U sin ω_n s − X0 cos ωs − e U sin ωs − e, s ∈ [0, π/ω],
    /// X0 = (F/k) √(V² − (r U)²), V = 1/(1−β²), U = sin(π/β) / (β (1 + cos(π/β))), r = f/F, e = f/k.
    /// Returns (X0, |first harmonic|, min velocity over the open half period).
    fn den_hartog(m: f64, k: f64, f_hat: f64, fr: f64, w: f64) -> (f64, f64, f64) {
        let wn = (k / m).sqrt();
        let beta = w / wn;
        let a = PI / beta;
        let v = 1.0 / (1.0 - beta * beta);
        let u = a.sin() / (beta * (1.0 + a.cos()));
        let (q, e) = (f_hat / k, fr / k);
        let x0 = q * (v * v - (fr / f_hat * u).powi(2)).sqrt();
        let x = |s: f64| {
            e * (wn * s).cos() + beta * e * u * (wn * s).sin() - x0 * (w * s).cos() - e * u * (w * s).sin() - e
        };
        let xd = |s: f64| {
            -e * wn * (wn * s).sin() + beta * e * u * wn * (wn * s).cos() + x0 * w * (w * s).sin()
                - e * u * w * (w * s).cos()
        };
        let n = 20_000;
        let mut acc = C::new(0.0, 0.0);
        let mut vmin = f64::INFINITY;
        for j in 0..=n {
            let th = PI * j as f64 / n as f64;
            let wgt = if j == 0 || j == n {
                1.0
            } else if j % 2 == 1 {
                4.0
            } else {
                2.0
            };
            acc += C::from_polar(1.0, -th) * (wgt * x(th / w));
            if j > 0 && j < n {
                vmin = vmin.min(xd(th / w));
            }
        }
        let x1 = (2.0 / PI) * acc * (PI / n as f64 / 3.0);
        (x0, x1.norm(), vmin)
    }

    fn peak(harmonics: &[Vec<C>], i: usize) -> f64 {
        (0..4000)
            .map(|j| {
                let th = 2.0 * PI * j as f64 / 4000.0;
                harmonics
                    .iter()
                    .enumerate()
                    .map(|(h, x)| (x[i] * C::from_polar(1.0, (2 * h + 1) as f64 * th)).re)
                    .sum::<f64>()
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn harmonic_balance_converges_to_den_hartog() {
        let sys = Sdof { mass_kg: 1.0, damping_ns_per_m: 0.0, stiffness_n_per_m: 1.0 };
        for &(w, fr) in &[(0.8, 0.3), (1.5, 0.3)] {
            let (x0, x1, vmin) = den_hartog(1.0, 1.0, 1.0, fr, w);
            assert!(vmin > 0.0, "non-stop assumption violated");
            let eq = equivalent_damping(&sys, w, 1.0, &[fr], &EquivalentParams::default()).unwrap();
            println!(
                "β = {w}, r = {fr}: Den Hartog X0 = {x0:.6}, |X1| = {x1:.6}; equivalent damping {:.6}",
                eq.elongation_m[0].norm()
            );
            println!("   H   |X1| HB     err X1      peak HB     err peak   Newton  stick");
            let mut errs = vec![];
            for h in [1, 2, 3, 5, 8, 12, 20, 30] {
                let sol = harmonic_balance(&sys, w, 1.0, &[fr], &hb_params(h)).unwrap();
                assert_eq!(sol.termination, Termination::Converged, "H = {h}");
                let (a1, pk) = (sol.elongation_m[0][0].norm(), peak(&sol.elongation_m, 0));
                println!(
                    "{h:4} {a1:11.6} {:11.2e} {pk:11.6} {:11.2e} {:6} {:6.3}",
                    a1 / x1 - 1.0,
                    pk / x0 - 1.0,
                    sol.newton_iterations,
                    sol.stick_fraction[0]
                );
                errs.push(((a1 / x1 - 1.0).abs(), (pk / x0 - 1.0).abs()));
            }
            // Convergence: H = 30 much closer than H = 1 and within 1e-3 of the exact solution.
            let (first, last) = (errs[0], *errs.last().unwrap());
            assert!(last.0 < 1e-3 && last.1 < 2e-3, "{last:?}");
            assert!(last.0 < 0.05 * first.0 && last.1 < 0.1 * first.1, "{first:?} {last:?}");
        }
    }

    #[test]
    fn one_harmonic_equals_equivalent_damping() {
        for (sys, w, fr) in [
            (Sdof { mass_kg: 1.0, damping_ns_per_m: 0.0, stiffness_n_per_m: 1.0 }, 0.8, 0.3),
            (Sdof { mass_kg: 2.0, damping_ns_per_m: 0.1, stiffness_n_per_m: 3.0 }, 1.5, 0.5),
        ] {
            let sol = harmonic_balance(&sys, w, 1.0, &[fr], &hb_params(1)).unwrap();
            let eq = &sol.equivalent;
            let e1 = rel(sol.elongation_m[0][0], eq.elongation_m[0]);
            let e2 = rel(sol.output[0][0], eq.output[0]);
            let e3 = rel(sol.friction_force_n[0][0], eq.friction_force_n[0]);
            println!("H = 1 vs equivalent damping: δ {e1:.1e}, y {e2:.1e}, friction {e3:.1e}");
            assert!(e1 < 1e-8 && e2 < 1e-8 && e3 < 1e-8, "{e1} {e2} {e3}");
        }
        let sys = chain3();
        let f = [0.3, 0.2];
        let sol = harmonic_balance(&sys, 20.0, 10.0, &f, &hb_params(1)).unwrap();
        for i in 0..2 {
            let e = rel(sol.elongation_m[0][i], sol.equivalent.elongation_m[i]);
            assert!(e < 1e-8, "chain δ{i}: {e}");
        }
        for j in 0..3 {
            let e = rel(sol.output[0][j], sol.equivalent.output[j]);
            assert!(e < 1e-8, "chain y{j}: {e}");
        }
    }

    // ------------------------------------------------------------------ chain vs time integration

    fn chain3() -> Chain {
        Chain {
            mass_kg: vec![1.0, 1.0, 1.0],
            stiffness_n_per_m: vec![1000.0, 1000.0, 1000.0],
            beta_s: 0.002,
            force_dof: 2,
            pairs: vec![(0, 1), (1, 2)],
        }
    }

    /// Moreau–Jean time stepping (θ = ½ on the smooth part, implicit set-valued friction solved
    /// exactly per step by projected Gauss–Seidel on the box QP), run to steady state; first
    /// harmonics of δ and of the outputs over the last period, and the stick fractions.
    fn time_integrate(sys: &Chain, w: f64, f_hat: f64, friction: &[f64]) -> (Vec<C>, Vec<C>, Vec<f64>) {
        let (nd, n) = (sys.mass_kg.len(), sys.pairs.len());
        let (k, b) = (sys.k_matrix(), sys.b_matrix());
        let (steps, periods, theta) = (4000usize, 300usize, 0.5);
        let h = 2.0 * PI / w / steps as f64;
        let cm = |i: usize, j: usize| sys.beta_s * k[i][j];
        let mut s = vec![0.0; nd * nd];
        for i in 0..nd {
            for j in 0..nd {
                s[i * nd + j] =
                    h * theta * cm(i, j) + h * h * theta * theta * k[i][j] + if i == j { sys.mass_kg[i] } else { 0.0 };
            }
        }
        let mut piv = vec![0; nd];
        assert!(lu_factor(&mut s, nd, &mut piv));
        // W = S⁻¹ B, Wd = Bᵀ W.
        let mut wmat = vec![vec![0.0; nd]; n];
        for p in 0..n {
            let mut col: Vec<f64> = (0..nd).map(|i| b[i][p]).collect();
            lu_solve(&s, nd, &piv, &mut col);
            wmat[p] = col;
        }
        let wd: Vec<Vec<f64>> =
            (0..n).map(|p| (0..n).map(|q| (0..nd).map(|i| b[i][p] * wmat[q][i]).sum()).collect()).collect();
        let (mut x, mut v, mut lam) = (vec![0.0; nd], vec![0.0; nd], vec![0.0; n]);
        let mut rhs = vec![0.0; nd];
        let (mut d1, mut y1, mut stuck) = (vec![C::new(0.0, 0.0); n], vec![C::new(0.0, 0.0); nd], vec![0usize; n]);
        for step in 0..steps * periods {
            let t = step as f64 * h;
            for i in 0..nd {
                let (mut kx, mut cv, mut kv) = (0.0, 0.0, 0.0);
                for j in 0..nd {
                    kx += k[i][j] * x[j];
                    kv += k[i][j] * v[j];
                    cv += cm(i, j) * v[j];
                }
                let force = if i == sys.force_dof { f_hat * (w * (t + theta * h)).cos() } else { 0.0 };
                rhs[i] = sys.mass_kg[i] * v[i] - h * (1.0 - theta) * cv - h * kx - h * h * theta * (1.0 - theta) * kv
                    + h * force;
            }
            lu_solve(&s, nd, &piv, &mut rhs);
            let ufree: Vec<f64> = (0..n).map(|p| (0..nd).map(|i| b[i][p] * rhs[i]).sum()).collect();
            for _ in 0..200 {
                let mut change: f64 = 0.0;
                for p in 0..n {
                    let mut r = ufree[p];
                    for q in 0..n {
                        if q != p {
                            r += wd[p][q] * lam[q];
                        }
                    }
                    let new = (-r / wd[p][p]).clamp(-h * friction[p], h * friction[p]);
                    change = change.max((new - lam[p]).abs());
                    lam[p] = new;
                }
                if change <= 1e-16 * h {
                    break;
                }
            }
            let mut vnew = rhs.clone();
            for p in 0..n {
                for i in 0..nd {
                    vnew[i] += wmat[p][i] * lam[p];
                }
            }
            for i in 0..nd {
                x[i] += h * ((1.0 - theta) * v[i] + theta * vnew[i]);
            }
            v = vnew;
            if step >= steps * (periods - 1) {
                let tn = t + h;
                let e = C::from_polar(2.0 / steps as f64, -w * tn);
                for p in 0..n {
                    let (dp, up): (f64, f64) =
                        (0..nd).fold((0.0, 0.0), |a, i| (a.0 + b[i][p] * x[i], a.1 + b[i][p] * v[i]));
                    d1[p] += e * dp;
                    if up.abs() < 1e-9 {
                        stuck[p] += 1;
                    }
                }
                for j in 0..nd {
                    y1[j] += e * x[j];
                }
            }
        }
        (d1, y1, stuck.iter().map(|&c| c as f64 / steps as f64).collect())
    }

    #[test]
    fn two_friction_elements_against_time_integration() {
        let sys = chain3();
        let (w, f_hat) = (20.0, 10.0);
        for (label, friction, want_stick) in [("sliding", [0.2, 0.15], false), ("sticking", [1.2, 0.8], true)] {
            let (d_ti, y_ti, stick_ti) = time_integrate(&sys, w, f_hat, &friction);
            let sol = harmonic_balance(&sys, w, f_hat, &friction, &hb_params(10)).unwrap();
            assert_eq!(sol.termination, Termination::Converged, "{label}");
            println!(
                "{label}: f = {friction:?}, stick TI {stick_ti:?}, HB {:?}, Newton {}",
                sol.stick_fraction, sol.newton_iterations
            );
            let eq = &sol.equivalent;
            for p in 0..2 {
                let (a, b, e) = (sol.elongation_m[0][p].norm(), d_ti[p].norm(), eq.elongation_m[p].norm());
                println!(
                    "  |δ{p}|: HB {a:.5e}, TI {b:.5e} ({:+.2}%), equivalent {e:.5e} ({:+.2}%)",
                    100.0 * (a / b - 1.0),
                    100.0 * (e / b - 1.0)
                );
                assert!((a / b - 1.0).abs() < 0.03, "{label} δ{p}");
            }
            for j in 0..3 {
                let (a, b, e) = (sol.output[0][j].norm(), y_ti[j].norm(), eq.output[j].norm());
                println!(
                    "  |y{j}|: HB {a:.5e}, TI {b:.5e} ({:+.2}%), equivalent {e:.5e} ({:+.2}%)",
                    100.0 * (a / b - 1.0),
                    100.0 * (e / b - 1.0)
                );
                assert!((a / b - 1.0).abs() < 0.03, "{label} y{j}");
            }
            assert_eq!(stick_ti.iter().any(|s| *s > 0.05), want_stick, "{label}: time integration stick {stick_ti:?}");
            assert_eq!(
                sol.stick_fraction.iter().any(|s| *s > 0.05),
                want_stick,
                "{label}: HB stick {:?}",
                sol.stick_fraction
            );
        }
    }

    // ------------------------------------------------------------------ locking, degenerate input

    #[test]
    fn large_friction_locks() {
        let sys = chain3();
        let friction = [500.0, 500.0];
        let sol = harmonic_balance(&sys, 20.0, 10.0, &friction, &hb_params(5)).unwrap();
        let eq = &sol.equivalent;
        assert!(eq.locked.iter().all(|l| *l) && eq.damping_ns_per_m.iter().all(|c| c.is_none()));
        assert!(eq.elongation_m.iter().all(|d| *d == C::new(0.0, 0.0)));
        // Locked: all three masses move as one rigid body on the ground spring.
        let rigid = 10.0 / (C::new(1000.0, 1000.0 * 20.0 * 0.002) - 3.0 * 400.0);
        for j in 0..3 {
            assert!(rel(eq.output[j], rigid) < 1e-12, "{j}: {} vs {rigid}", eq.output[j]);
            assert!(rel(sol.output[0][j], eq.output[j]) < 1e-3, "{j}");
        }
        assert!(sol.elongation_m.iter().flatten().chain(sol.output.iter().flatten()).all(|z| z.is_finite()));
        assert!(sol.elongation_m[0].iter().all(|d| d.norm() < 1e-3 * rigid.norm()));
        assert!(sol.stick_fraction.iter().all(|s| *s == 1.0), "{:?}", sol.stick_fraction);
        assert_eq!(sol.termination, Termination::Converged);
        // One inerter locked, the other sliding.
        let sol = harmonic_balance(&sys, 20.0, 10.0, &[500.0, 0.2], &hb_params(5)).unwrap();
        assert!(sol.equivalent.locked[0] && !sol.equivalent.locked[1]);
        assert_eq!(sol.termination, Termination::Converged);
        assert!(sol.stick_fraction[0] == 1.0 && sol.stick_fraction[1] < 0.05, "{:?}", sol.stick_fraction);
    }

    #[test]
    fn zero_friction_is_the_linear_response() {
        let sys = chain3();
        let block = sys.block(20.0);
        let eq = equivalent_damping(&sys, 20.0, 10.0, &[0.0, 0.0], &EquivalentParams::default()).unwrap();
        let hb = harmonic_balance(&sys, 20.0, 10.0, &[0.0, 0.0], &hb_params(5)).unwrap();
        for i in 0..2 {
            assert_eq!(eq.elongation_m[i], block.nl_from_force[i] * 10.0);
            assert_eq!(hb.elongation_m[0][i], block.nl_from_force[i] * 10.0);
            assert!(hb.elongation_m[1..].iter().all(|x| x[i] == C::new(0.0, 0.0)));
        }
        for j in 0..3 {
            assert_eq!(eq.output[j], block.out_from_force[j] * 10.0);
            assert_eq!(hb.output[0][j], block.out_from_force[j] * 10.0);
        }
        assert_eq!(eq.damping_ns_per_m, vec![Some(0.0); 2]);
        // One frictionless inerter next to a sliding one.
        let hb = harmonic_balance(&sys, 20.0, 10.0, &[0.0, 0.2], &hb_params(5)).unwrap();
        assert_eq!(hb.termination, Termination::Converged);
        assert_eq!(hb.stick_fraction[0], 0.0);
    }

    #[test]
    fn zero_forcing_and_bad_input() {
        let sys = chain3();
        let eq = equivalent_damping(&sys, 20.0, 0.0, &[1.0, 0.0], &EquivalentParams::default()).unwrap();
        assert!(eq.elongation_m.iter().chain(&eq.output).all(|z| *z == C::new(0.0, 0.0)));
        assert_eq!(eq.locked, vec![true, false]);
        let hb = harmonic_balance(&sys, 20.0, 0.0, &[1.0, 0.0], &hb_params(3)).unwrap();
        assert!(hb.elongation_m.iter().chain(&hb.output).flatten().all(|z| *z == C::new(0.0, 0.0)));
        assert_eq!(hb.termination, Termination::Converged);
        let p = HarmonicParams::default();
        for (w, f, fr) in [
            (0.0, 1.0, vec![1.0, 1.0]),
            (f64::NAN, 1.0, vec![1.0, 1.0]),
            (20.0, f64::INFINITY, vec![1.0, 1.0]),
            (20.0, 1.0, vec![-1.0, 1.0]),
        ] {
            assert!(matches!(harmonic_balance(&sys, w, f, &fr, &p), Err(Error::InvalidInput { .. })));
            assert!(matches!(
                equivalent_damping(&sys, w, f, &fr, &EquivalentParams::default()),
                Err(Error::InvalidInput { .. })
            ));
        }
        assert!(matches!(harmonic_balance(&sys, 20.0, 1.0, &[1.0], &p), Err(Error::DimensionMismatch { .. })));
        assert!(HarmonicParams::default().with_n_harmonics(0).is_err());
        assert!(EquivalentParams::default().with_tolerance(-1.0).is_err());
    }

    #[test]
    fn any_number_of_friction_coordinates() {
        for n in 1..=5 {
            let sys = Chain {
                mass_kg: vec![1.0; n + 1],
                stiffness_n_per_m: vec![1000.0; n + 1],
                beta_s: 0.002,
                force_dof: n,
                pairs: (0..n).map(|p| (p, p + 1)).collect(),
            };
            let friction: Vec<f64> = (0..n).map(|p| 0.1 + 0.05 * p as f64).collect();
            let sol = harmonic_balance(&sys, 25.0, 10.0, &friction, &hb_params(5)).unwrap();
            assert_eq!(sol.termination, Termination::Converged, "n = {n}");
            assert_eq!(sol.equivalent.termination, Termination::Converged, "n = {n}");
            assert!(sol.elongation_m.iter().flatten().all(|z| z.is_finite()));
        }
    }

    // ------------------------------------------------------------------ Jacobian

    #[test]
    fn analytic_jacobian_matches_finite_differences() {
        let sys = chain3();
        let params = hb_params(4);
        let blocks: Vec<LinearBlock> = (0..4).map(|h| sys.block((2 * h + 1) as f64 * 20.0)).collect();
        let friction = [1.2, 0.8];
        let mut prob = HbProblem::new(&blocks, 20.0, 10.0, &friction, &params);
        let dim = 2 * 2 * 4;
        // A state with several crossings per period.
        let x: Vec<f64> = (0..dim).map(|j| 1e-3 * ((j as f64 * 1.7).sin() + if j < 4 { 5.0 } else { 0.0 })).collect();
        let eps = [0.3 * 20.0 * 5e-3, 0.2 * 20.0 * 5e-3];
        let none = [-1.0, -1.0];
        prob.evaluate(&x, &eps, &none, true);
        let jac = prob.jac.clone();
        let step = 1e-8;
        let mut worst: f64 = 0.0;
        for c in 0..dim {
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[c] += step;
            xm[c] -= step;
            prob.evaluate(&xp, &eps, &none, false);
            let rp = prob.res.clone();
            prob.evaluate(&xm, &eps, &none, false);
            for r in 0..dim {
                let fd = (rp[r] - prob.res[r]) / (2.0 * step);
                worst = worst.max((fd - jac[r * dim + c]).abs() / (1.0 + jac[r * dim + c].abs()));
            }
        }
        println!("worst Jacobian mismatch {worst:.2e}");
        assert!(worst < 1e-5, "{worst}");
    }

    // ------------------------------------------------------------------ timing

    fn chain6() -> Chain {
        Chain {
            mass_kg: vec![1.0; 6],
            stiffness_n_per_m: vec![1000.0; 6],
            beta_s: 0.002,
            force_dof: 5,
            pairs: (0..4).map(|p| (p, p + 1)).collect(),
        }
    }

    #[test]
    #[ignore]
    fn timing() {
        let sys = chain6();
        let w = 25.0;
        let blocks: Vec<LinearBlock> = (0..5).map(|h| sys.block((2 * h + 1) as f64 * w)).collect();
        for (label, friction) in
            [("sliding", [0.1, 0.1, 0.1, 0.1]), ("stick-slip", [3.0, 4.0, 5.0, 3.0]), ("locked", [50.0; 4])]
        {
            let reps = 2000;
            let t0 = std::time::Instant::now();
            let mut it = 0;
            for _ in 0..reps {
                it += equivalent_damping_block(&blocks[0], 6, w, 10.0, &friction, &EquivalentParams::default())
                    .unwrap()
                    .iterations;
            }
            let eq_us = t0.elapsed().as_secs_f64() * 1e6 / reps as f64;
            let reps = 200;
            let t0 = std::time::Instant::now();
            let mut last = None;
            for _ in 0..reps {
                last = Some(harmonic_balance_blocks(&blocks, 6, w, 10.0, &friction, &hb_params(5)).unwrap());
            }
            let hb_us = t0.elapsed().as_secs_f64() * 1e6 / reps as f64;
            let last = last.unwrap();
            println!("reached {:.1e} residual {:.1e}", last.regularisation, last.residual);
            println!(
                "{label:10}: equivalent {eq_us:7.2} µs ({} it), HB n=4 H=5 {hb_us:8.1} µs ({} Newton, {:?}, stick {:?})",
                it / 2000,
                last.newton_iterations,
                last.termination,
                last.stick_fraction
            );
        }
    }
}
