//! Equivalent viscous damping for Coulomb friction (describing function), iterated to
//! convergence as in the paper's detailed-model analysis (§3.2).
//!
//! A friction force $f_f\,\mathrm{sign}(\dot z)$ dissipates $4 f_f Z$ per cycle of a
//! harmonic motion of amplitude $Z$; a viscous damper dissipates $\pi c\,\omega Z^2$.
//! Equal dissipation gives
//!
//! $$ c_\text{eq} = \frac{4 f_f}{\pi v_\text{rel}}, \qquad v_\text{rel} = \omega Z. $$
//!
//! Starting from $c = 0$ the linear response ([`QuarterCase::linear_phasors`]) and
//! $c_\text{eq}$ are updated in turn until $v_\text{rel}$ changes by less than the
//! tolerance, with Aitken's $\Delta^2$ extrapolation every two steps. For the quarter model the fixed point has the closed form
//! $Z = \sqrt{F_z^2 - (4f_f/\pi)^2}/|k - (\mu+b)\omega^2|$, which the tests check; the
//! iteration contracts with rate $(4 f_f/\pi F_z)^2$. When $F_z \le 4 f_f/\pi$ there is no
//! sliding solution: $Z \to 0$, $c \to \infty$, the inerter is **locked** and the two
//! masses move as one (the rigid-body response).
//!
//! The approximation ignores sticking and the higher harmonics of the friction force; the
//! exact solver ([`super::exact`]) shows what that costs.
//!
//! Source: Tamer et al., roller-screw inerter paper (shared/seed), §3.2 and its ref. \[48\].
//!
//! The quarter model is the one-inerter case of the airframe's solver
//! ([`crate::airframe::friction::equivalent_damping`]): same describing function, same fixed
//! point (test `airframe::friction::tests::quarter_model_is_the_one_inerter_case`: they agree
//! to 1e-8). This one is kept because the algorithms differ: here the paper's own scalar
//! iteration with Aitken's acceleration to a relative change of 1e-10, allocation-free, once
//! per Monte Carlo sample; there a semismooth Newton method on n coupled inerters (default
//! tolerance 1e-6, dense n × n work). Routing the quarter model through the general solver
//! would move every quarter result in its last digits, which the quarter tests, the stored
//! studies and the exact solver's starting guess ([`super::exact`]) depend on.

use crate::physics::error::{Error, Result};
use crate::physics::quarter::{LinearPhasors, QuarterCase};
use num_complex::Complex64;
use std::f64::consts::PI;

/// Knobs of the fixed-point iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct QuarterEquivalentParams {
    /// Relative change of $v_\text{rel}$ between iterations that counts as converged.
    pub tolerance: f64,
    /// Iterations allowed.
    pub max_iterations: usize,
    /// Relative velocity, as a fraction of the frictionless one, below which the inerter
    /// counts as locked.
    pub lock_fraction: f64,
}

impl Default for QuarterEquivalentParams {
    fn default() -> Self {
        Self { tolerance: 1e-10, max_iterations: 10_000, lock_fraction: 1e-12 }
    }
}

/// Converged equivalent-damping response.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuarterEquivalentSolution {
    /// Equivalent damping (N·s/m); `None` when locked (infinite).
    pub damping_ns_per_m: Option<f64>,
    /// Linear response with that damping (or the rigid-body response when locked).
    pub phasors: LinearPhasors,
    /// Whether friction locks the inerter.
    pub locked: bool,
    /// Iterations spent.
    pub iterations: usize,
    /// Last relative change of $v_\text{rel}$.
    pub residual: f64,
}

/// Iterate the equivalent damping of `case` to convergence.
pub fn steady_state(case: &QuarterCase, params: &QuarterEquivalentParams) -> Result<QuarterEquivalentSolution> {
    let (b, omega, friction) = (case.point.inertance_kg, case.omega_rad_s(), case.point.friction_n);
    let mut damping = 0.0;
    let mut phasors = case.linear_phasors(b, damping);
    let free_velocity = omega * phasors.elongation_m.norm();
    let mut velocity = free_velocity;
    if friction == 0.0 {
        return Ok(QuarterEquivalentSolution {
            damping_ns_per_m: Some(0.0),
            phasors,
            locked: false,
            iterations: 0,
            residual: 0.0,
        });
    }
    // One step of the paper's iteration: v -> c_eq(v) -> v'.
    let step = |v: f64| omega * case.linear_phasors(b, 4.0 * friction / (PI * v)).elongation_m.norm();
    let mut residual = f64::INFINITY;
    let mut iterations = 0;
    while iterations + 2 <= params.max_iterations {
        // Aitken's Δ² on two plain steps: the plain iteration contracts with rate
        // (4 f_f / π F_z)², which tends to 1 near the locking threshold.
        let (v1, v2) = (step(velocity), step(step(velocity)).max(0.0));
        iterations += 2;
        let curvature = v2 - 2.0 * v1 + velocity;
        let accelerated = velocity - (v1 - velocity).powi(2) / curvature;
        let next = if curvature != 0.0 && accelerated.is_finite() && accelerated >= 0.0 { accelerated } else { v2 };
        residual = (next - velocity).abs() / next.max(f64::MIN_POSITIVE);
        velocity = next;
        if velocity <= params.lock_fraction * free_velocity {
            let rigid = LinearPhasors {
                elongation_m: Complex64::new(0.0, 0.0),
                airframe_accel_mps2: Complex64::new(case.locked_accel_mps2(), 0.0),
            };
            return Ok(QuarterEquivalentSolution {
                damping_ns_per_m: None,
                phasors: rigid,
                locked: true,
                iterations,
                residual,
            });
        }
        if residual < params.tolerance {
            damping = 4.0 * friction / (PI * velocity);
            phasors = case.linear_phasors(b, damping);
            return Ok(QuarterEquivalentSolution {
                damping_ns_per_m: Some(damping),
                phasors,
                locked: false,
                iterations,
                residual,
            });
        }
    }
    Err(Error::NotConverged { solver: "equivalent damping", iterations: params.max_iterations, residual })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::quarter::QuarterModel;

    fn case(forcing_n: f64, friction_n: f64, excitation_hz: f64) -> QuarterCase {
        QuarterCase::tuned(QuarterModel::default(), forcing_n, friction_n, excitation_hz).unwrap()
    }

    #[test]
    fn converges_to_the_closed_form_amplitude() {
        for &(fg, ff, hz) in &[(20e3, 500.0, 20.0), (5e3, 600.0, 20.0), (10e3, 400.0, 19.5), (15e3, 500.0, 21.0)] {
            let c = case(fg, ff, hz);
            let sol = steady_state(&c, &QuarterEquivalentParams::default()).unwrap();
            let fz = c.elongation_force_n();
            let detuning = (c.model.strut_stiffness_n_per_m
                - (c.reduced_mass_kg() + c.point.inertance_kg) * c.omega_rad_s().powi(2))
            .abs();
            let closed = (fz * fz - (4.0 * ff / PI).powi(2)).sqrt() / detuning;
            let z = sol.phasors.elongation_m.norm();
            assert!(!sol.locked);
            assert!((z - closed).abs() < 1e-9 * closed, "{fg} {ff}: {z} vs {closed}");
        }
    }

    /// Right at the locking threshold F_z = 4 f_f/π the plain iteration crawls; the
    /// accelerated one still converges (or locks) within its budget on both sides.
    #[test]
    fn converges_next_to_the_locking_threshold() {
        let threshold_fg = 4.0 * 500.0 / PI * 4.0 * 7.0 / 6.0;
        for factor in [1.0 - 1e-4, 1.0 + 1e-4, 1.0 + 1e-5] {
            let c = case(threshold_fg * factor, 500.0, 20.0);
            let sol = steady_state(&c, &QuarterEquivalentParams::default()).unwrap();
            assert_eq!(sol.locked, factor < 1.0, "{factor}");
            assert!(sol.iterations < 1000, "{factor}: {} iterations", sol.iterations);
        }
    }

    #[test]
    fn weak_forcing_locks_the_inerter() {
        // F_z = 2000/4 * 6/7 = 428.6 N < 4·500/π = 636.6 N.
        let c = case(2e3, 500.0, 20.0);
        let sol = steady_state(&c, &QuarterEquivalentParams::default()).unwrap();
        assert!(sol.locked);
        assert_eq!(sol.damping_ns_per_m, None);
        assert!((sol.phasors.airframe_accel_mps2.norm() - 500.0 / 1750.0).abs() < 1e-12);
    }

    #[test]
    fn frictionless_is_the_linear_response() {
        let c = case(10e3, 0.0, 20.5);
        let sol = steady_state(&c, &QuarterEquivalentParams::default()).unwrap();
        assert_eq!(sol.phasors, c.linear_phasors(c.point.inertance_kg, 0.0));
    }

    #[test]
    fn an_iteration_cap_is_reported() {
        let c = case(20e3, 500.0, 20.0);
        let params = QuarterEquivalentParams { max_iterations: 2, ..Default::default() };
        assert!(matches!(steady_state(&c, &params), Err(Error::NotConverged { iterations: 2, .. })));
    }
}
