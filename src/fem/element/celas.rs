//! CELAS1 / CELAS2: scalar spring between two grid components, or to ground.
//!
//! Energy $\tfrac12 k (u_1 - u_2)^2$ with $u_1$ = component C1 of G1 and $u_2$ = component C2
//! of G2, each in its grid's **displacement (CD) frame** (not basic): the matrix
//! $k\begin{bmatrix}1&-1\\-1&1\end{bmatrix}$ is assembled directly on those DOFs; a blank or
//! zero G2 grounds the spring ($k$ on $u_1$ only). Damping GE and stress coefficient S
//! are not used in modal analysis.

/// A resolved scalar spring on global DOF indices (grid index × 6 + component).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScalarSpring {
    /// Stiffness, N/m or N·m/rad.
    pub stiffness: f64,
    /// First DOF.
    pub dof_1: usize,
    /// Second DOF; `None` for a grounded spring.
    pub dof_2: Option<usize>,
}

impl ScalarSpring {
    /// The (row, column, value) entries of the spring on global DOFs.
    pub fn entries(&self) -> Vec<(usize, usize, f64)> {
        let k = self.stiffness;
        match self.dof_2 {
            None => vec![(self.dof_1, self.dof_1, k)],
            Some(d2) => vec![(self.dof_1, self.dof_1, k), (d2, d2, k), (self.dof_1, d2, -k), (d2, self.dof_1, -k)],
        }
    }
}
