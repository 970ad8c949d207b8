//! Errors of the eigen solver (input checks, singular shifts, internal failures).

/// Error returned by [`crate::fem::eigen::solve_modes`] and the pencil constructor.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A matrix is not square or K and M differ in size.
    #[error("matrix {name} is {nrows}x{ncols}; expected {expected}x{expected}")]
    Shape {
        /// `"K"` or `"M"`.
        name: &'static str,
        /// Rows found.
        nrows: usize,
        /// Columns found.
        ncols: usize,
        /// Expected order.
        expected: usize,
    },
    /// An entry lies in the triangle that the declared storage says is absent.
    #[error("matrix {name}: entry ({row}, {col}) lies outside the declared {storage:?} triangle")]
    WrongTriangle {
        /// `"K"` or `"M"`.
        name: &'static str,
        /// Row index.
        row: usize,
        /// Column index.
        col: usize,
        /// Declared storage.
        storage: crate::fem::eigen::Storage,
    },
    /// A matrix declared as full symmetric storage is not symmetric.
    #[error("matrix {name} is not symmetric: ({row}, {col}) = {value:e} but ({col}, {row}) = {mirror:e}")]
    NotSymmetric {
        /// `"K"` or `"M"`.
        name: &'static str,
        /// Row index.
        row: usize,
        /// Column index.
        col: usize,
        /// Value at (row, col).
        value: f64,
        /// Value at (col, row).
        mirror: f64,
    },
    /// NaN or infinite entry.
    #[error("matrix {name}: entry ({row}, {col}) is not finite ({value})")]
    NonFinite {
        /// `"K"` or `"M"`.
        name: &'static str,
        /// Row index.
        row: usize,
        /// Column index.
        col: usize,
        /// The offending entry (NaN or infinite).
        value: f64,
    },
    /// A diagonal entry of M is negative, so M is not positive semi-definite.
    #[error("mass matrix has a negative diagonal entry M[{dof}, {dof}] = {value:e}")]
    NegativeMass {
        /// DOF index.
        dof: usize,
        /// The negative diagonal entry.
        value: f64,
    },
    /// K − σM stayed exactly singular after nudging the shift: typically a DOF with neither
    /// stiffness nor mass (it should have been removed by AUTOSPC) or a mechanism.
    #[error(
        "K - sigma M is singular at DOF {dof} for shift sigma = {sigma_rad2_s2:e} rad^2/s^2 \
         and its nudged neighbours (DOF with neither stiffness nor mass?)"
    )]
    SingularShift {
        /// Original (unpermuted) DOF index of the zero pivot.
        dof: usize,
        /// Last shift tried.
        sigma_rad2_s2: f64,
    },
    /// The mode request is empty or inconsistent.
    #[error("invalid mode request: {reason}")]
    InvalidRequest {
        /// What is wrong.
        reason: String,
    },
    /// A solver parameter is out of range.
    #[error("invalid eigen parameter {name}: {reason}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// faer ran out of memory or an index overflowed.
    #[error("sparse factorisation: {0}")]
    Faer(#[from] faer::sparse::FaerError),
    /// A Lanczos basis does not fit in memory.
    #[error("cannot allocate a Lanczos basis of {n_vectors} vectors of {n_dof} DOF ({gib:.1} GiB)")]
    OutOfMemory {
        /// Basis vectors asked for.
        n_vectors: usize,
        /// Their length.
        n_dof: usize,
        /// Their size in GiB.
        gib: f64,
    },
    /// Something that should not happen; please report it as a bug.
    #[error("internal eigen solver error (please report): {0}")]
    Internal(String),
}
