//! Solver knobs of the shift-invert block Lanczos ([`EigenParams`]).

use crate::fem::eigen::Error;

/// Tuning parameters of [`crate::fem::eigen::solve_modes`], in the style of faer's `PartialEigenParams`.
///
/// Build with `EigenParams::default()` and the checked `with_*` setters.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct EigenParams {
    /// Lanczos block size $b$ (vectors per step). Multiple eigenvalues of multiplicity
    /// up to $b$ are found in one run; larger multiplicities are caught by the Sturm check.
    pub block_size: usize,
    /// Convergence tolerance on the Ritz residual of the shift-inverted operator,
    /// $\|(K-\sigma M)^{-1} M y - \theta y\|_M \le \mathrm{tol}\,|\theta|$.
    pub tolerance: f64,
    /// Maximum number of Lanczos vectors held at once (per shift). `None`: chosen from the
    /// number of wanted modes ($2N + 4b$, at least $8b$ and 40).
    pub max_basis_vectors: Option<usize>,
    /// Thick restarts allowed per Lanczos run.
    pub max_restarts: usize,
    /// Extra Lanczos runs (fresh start block, found modes deflated) when the Sturm count says
    /// modes are missing.
    pub max_sturm_reruns: usize,
    /// Most modes extracted around one shift; more modes use several shifts.
    pub max_modes_per_shift: usize,
    /// Where the Lanczos shift sits in the wanted interval $[\lambda_a, \lambda_b)$:
    /// $\sigma = \lambda_a + p(\lambda_b - \lambda_a)$ with $\lambda_a$ clamped at 0.
    /// `0.0` reuses the lower Sturm shift (one factorisation fewer).
    pub shift_position: f64,
    /// Lower (negative) shift $\sigma_0 = -c\,\lambda_b$ below the rigid-body modes when V2
    /// is given and V1 is not ($c$ = this value).
    pub lower_shift_fraction: f64,
    /// Lower shift without V1 and V2 (ND only): $\sigma_0 = -c_\mathrm{ND}\,\mu$ with $\mu$ the
    /// median of $K_{ii}/M_{ii}$ over DOFs with mass (a high-frequency scale; $c_\mathrm{ND}$ =
    /// this value), so that the shift sits just below the lowest modes (inverse-iteration-like
    /// separation $\lambda_{j}/\lambda_{ND+1}$).
    pub nd_shift_fraction: f64,
    /// Relative nudge of a shift that hits a zero pivot (tried up to 4 times).
    pub shift_nudge: f64,
    /// Worker threads for factorisation, solves and products; 0 = all available.
    pub n_threads: usize,
    /// Seed of the start-vector generator.
    pub seed: u64,
    /// Modes below this frequency (Hz) are counted as rigid-body modes in the diagnostics.
    pub rigid_body_max_hz: f64,
    /// Largest model (DOFs) solved densely when the Lanczos solve falls short of its Sturm
    /// count or every shift is singular; 0 never solves densely.
    pub dense_max_dof: usize,
    /// Whether the kernels of each Lanczos step (block orthogonalisation, M products) use
    /// the [`Self::n_threads`] threads too, or one thread (default: one, measured faster on
    /// 2 shared cores, README, Performance); the factorisations and block solves use
    /// `n_threads` either way.
    pub parallel_step_kernels: bool,
}

impl Default for EigenParams {
    fn default() -> Self {
        Self {
            block_size: 12,
            tolerance: 1e-10,
            max_basis_vectors: None,
            max_restarts: 60,
            max_sturm_reruns: 4,
            max_modes_per_shift: 200,
            shift_position: 0.0,
            lower_shift_fraction: 0.05,
            nd_shift_fraction: 1e-8,
            shift_nudge: 1e-6,
            n_threads: 0,
            seed: 0x005E_ED0F_E16E,
            rigid_body_max_hz: 1e-2,
            dense_max_dof: 3000,
            parallel_step_kernels: false,
        }
    }
}

fn invalid(name: &'static str, reason: String) -> Error {
    Error::InvalidParameter { name, reason }
}

impl EigenParams {
    /// Sets [`Self::block_size`] (1..=64).
    pub fn with_block_size(mut self, block_size: usize) -> Result<Self, Error> {
        if !(1..=64).contains(&block_size) {
            return Err(invalid("block_size", format!("{block_size} not in 1..=64")));
        }
        self.block_size = block_size;
        Ok(self)
    }

    /// Sets [`Self::tolerance`] (in $(0, 10^{-2}]$).
    pub fn with_tolerance(mut self, tolerance: f64) -> Result<Self, Error> {
        if !(tolerance > 0.0 && tolerance <= 1e-2) {
            return Err(invalid("tolerance", format!("{tolerance} not in (0, 1e-2]")));
        }
        self.tolerance = tolerance;
        Ok(self)
    }

    /// Sets [`Self::max_basis_vectors`] (at least 3 blocks).
    pub fn with_max_basis_vectors(mut self, n: usize) -> Result<Self, Error> {
        if n < 3 * self.block_size {
            return Err(invalid("max_basis_vectors", format!("{n} < 3 * block_size")));
        }
        self.max_basis_vectors = Some(n);
        Ok(self)
    }

    /// Sets [`Self::max_modes_per_shift`] (at least 1).
    pub fn with_max_modes_per_shift(mut self, n: usize) -> Result<Self, Error> {
        if n == 0 {
            return Err(invalid("max_modes_per_shift", "0".into()));
        }
        self.max_modes_per_shift = n;
        Ok(self)
    }

    /// Sets [`Self::shift_position`] (in $[0, 1)$).
    pub fn with_shift_position(mut self, p: f64) -> Result<Self, Error> {
        if !(0.0..1.0).contains(&p) {
            return Err(invalid("shift_position", format!("{p} not in [0, 1)")));
        }
        self.shift_position = p;
        Ok(self)
    }

    /// Sets [`Self::n_threads`] (0 = all).
    pub fn with_n_threads(mut self, n_threads: usize) -> Self {
        self.n_threads = n_threads;
        self
    }

    /// Sets [`Self::dense_max_dof`] (at most 20 000: the dense solve holds several n × n
    /// matrices).
    pub fn with_dense_max_dof(mut self, n: usize) -> Result<Self, Error> {
        if n > 20_000 {
            return Err(invalid("dense_max_dof", format!("{n} > 20000")));
        }
        self.dense_max_dof = n;
        Ok(self)
    }

    /// Sets [`Self::parallel_step_kernels`].
    pub fn with_parallel_step_kernels(mut self, parallel: bool) -> Self {
        self.parallel_step_kernels = parallel;
        self
    }

    /// Sets [`Self::seed`].
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Checks fields set directly.
    pub(crate) fn validate(&self) -> Result<(), Error> {
        self.clone().with_block_size(self.block_size)?.with_tolerance(self.tolerance)?;
        if let Some(n) = self.max_basis_vectors {
            self.clone().with_max_basis_vectors(n)?;
        }
        self.clone().with_max_modes_per_shift(self.max_modes_per_shift)?;
        self.clone().with_shift_position(self.shift_position)?;
        self.clone().with_dense_max_dof(self.dense_max_dof)?;
        let positive = |name, v: f64| {
            if v.is_finite() && v > 0.0 { Ok(()) } else { Err(invalid(name, format!("{v} must be > 0"))) }
        };
        positive("lower_shift_fraction", self.lower_shift_fraction)?;
        positive("nd_shift_fraction", self.nd_shift_fraction)?;
        positive("shift_nudge", self.shift_nudge)?;
        if !(self.rigid_body_max_hz >= 0.0) {
            return Err(invalid("rigid_body_max_hz", format!("{}", self.rigid_body_max_hz)));
        }
        Ok(())
    }

    /// faer parallelism for this run.
    pub(crate) fn par(&self) -> faer::Par {
        if self.n_threads == 1 { faer::Par::Seq } else { faer::Par::rayon(self.n_threads) }
    }

    /// Threads for this crate's own kernels (sparse products).
    pub(crate) fn threads(&self) -> usize {
        match self.par() {
            faer::Par::Seq => 1,
            faer::Par::Rayon(n) => n.get(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn setters_check_ranges() {
        assert!(EigenParams::default().validate().is_ok());
        assert!(EigenParams::default().with_block_size(0).is_err());
        assert!(EigenParams::default().with_tolerance(0.5).is_err());
        assert!(EigenParams::default().with_shift_position(1.0).is_err());
        assert!(EigenParams::default().with_max_basis_vectors(5).is_err());
        let p = EigenParams::default().with_block_size(2).unwrap().with_max_basis_vectors(6).unwrap();
        assert_eq!(p.max_basis_vectors, Some(6));
    }
}
