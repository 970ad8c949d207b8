//! The quarter-helicopter model: gearbox and airframe quarters joined by a strut, with an
//! inerter (and its friction) in parallel with the strut.
//!
//! Two rigid masses $M_g = m_g/4$ and $M_a = m_a/4$, strut stiffness $k$, inertance $b$,
//! Coulomb friction $f_f$ between the terminals, a quarter of the hub force on the gearbox
//! (Eq. 6):
//!
//! $$ \begin{bmatrix} M_g + b & -b \\ -b & M_a + b\end{bmatrix}
//!    \begin{Bmatrix}\ddot x_g \\ \ddot x_a\end{Bmatrix} +
//!    \begin{bmatrix} k & -k \\ -k & k\end{bmatrix}
//!    \begin{Bmatrix} x_g \\ x_a\end{Bmatrix} =
//!    \begin{Bmatrix}1\\0\end{Bmatrix}\frac{f_g}{4}\sin\omega t +
//!    \begin{Bmatrix}-1\\1\end{Bmatrix} f_f\,\mathrm{sign}(\dot x_g - \dot x_a). $$
//!
//! **Reduction used by every solver.** With the strut elongation $z = x_g - x_a$ and the
//! centre of mass $x_c$, the system splits exactly into
//!
//! $$ (M_g+M_a)\,\ddot x_c = F\sin\omega t, \qquad
//!    (\mu + b)\,\ddot z + k z + f_f\,\mathrm{sign}(\dot z) = \frac{M_a}{M_g+M_a}F\sin\omega t, $$
//!
//! with $F = f_g/4$ and the reduced mass $\mu = M_g M_a/(M_g+M_a)$ (214.3 kg for Table 1),
//! and the airframe acceleration is recovered as
//! $\ddot x_a = F\sin\omega t/(M_g+M_a) - \tfrac{M_g}{M_g+M_a}\,\ddot z$.
//! While the inerter sticks, $\ddot z = 0$ and the two masses move as one.
//!
//! **Linear response** (no friction, optional viscous damper $c$ between the terminals,
//! used by the equivalent-damping solver): with phasors for $\sin\omega t$,
//! $\hat z = \frac{M_a}{M_g+M_a}F / (k - (\mu+b)\omega^2 + i\omega c)$ and
//! $\hat a_a = F/(M_g+M_a) + \tfrac{M_g}{M_g+M_a}\omega^2\hat z$. For $c = 0$ this is
//! exactly Eq. (7):
//!
//! $$ x_a = \frac{k - b\omega^2}{\frac{m_a+m_g}{4}\omega^2\left(\left(\mu + b\right)\omega^2 - k\right)}\frac{f_g}{4}, $$
//!
//! which vanishes at the tuning $b = k/\omega^2$. The coupled (non-zero) pole is
//! $\omega_p = \sqrt{k/(\mu+b)}$: 19.67 Hz for Table 1 with $b = 6.33\times10^3$ kg, and
//! 108.7 Hz for the bare strut ($b=0$).
//!
//! **Strut elongation** (Eq. 8): $\Delta x = \hat z = -\frac{M_a}{M_g+M_a}\frac{F}{(\mu+b)\omega^2 - k}$.
//! The paper prints Eq. (8) without the factor $M_a/(M_g+M_a)$ (6/7 for Table 1); the
//! factor is needed for its own tuned value $-b f_g/(k m_g)$, which the exact form gives.
//! The elongation ratio to the bare strut at the same frequency is
//! $|\Delta x_i/\Delta x_0| = |k - \mu\omega^2| / |k - (\mu+b)\omega^2|$, which at the
//! tuning frequency reduces exactly to Eq. (9), $|4b(1/m_g + 1/m_a) - 1| = 28.55$.
//!
//! Assumptions (paper §3.1): rigid masses, four identical struts parallel to the force,
//! no structural damping, friction the only non-linearity.
//!
//! Source: Tamer et al., roller-screw inerter paper (shared/seed), Eq. (6)–(9), Table 1.

use super::error::{Error, Result, non_negative, positive};
use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Relative distance to a pole below which the excitation counts as "at the pole".
const POLE_TOLERANCE: f64 = 1e-9;

/// Default hub force amplitude $f_g$ (N): the paper's operating point, used by every
/// model and command that takes a hub force.
pub const DEFAULT_FORCING_N: f64 = 20e3;
/// Default inerter Coulomb friction $f_f$ (N): the paper's operating point.
pub const DEFAULT_FRICTION_N: f64 = 500.0;

/// The helicopter data of the quarter model (whole-aircraft masses, one strut).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct QuarterModel {
    /// Main rotor + gearbox mass $m_g$ (kg); the model carries a quarter of it.
    pub gearbox_mass_kg: f64,
    /// Airframe mass $m_a$ (kg); the model carries a quarter of it.
    pub airframe_mass_kg: f64,
    /// Stiffness $k$ of one strut (N/m).
    pub strut_stiffness_n_per_m: f64,
    /// Nominal blade-passage frequency $N\Omega$ (Hz), the tuning target.
    pub blade_passage_hz: f64,
}

impl Default for QuarterModel {
    /// Table 1 of the paper.
    fn default() -> Self {
        Self {
            gearbox_mass_kg: 1000.0,
            airframe_mass_kg: 6000.0,
            strut_stiffness_n_per_m: 100e6,
            blade_passage_hz: 20.0,
        }
    }
}

impl QuarterModel {
    /// Tuned inertance $k/(2\pi N\Omega)^2$ (kg), Eq. (3).
    pub fn tuned_inertance_kg(&self) -> Result<f64> {
        super::inerter::tuned_inertance_kg(self.strut_stiffness_n_per_m, self.blade_passage_hz)
    }

    /// Excitation (Hz) at a rotor speed deviation of `deviation_pct` percent from nominal.
    pub fn excitation_hz_at_deviation(&self, deviation_pct: f64) -> f64 {
        self.blade_passage_hz * (1.0 + deviation_pct / 100.0)
    }
}

/// One operating point: hub force, friction, frequency and the inertance fitted.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct QuarterOperatingPoint {
    /// Amplitude of the N/rev hub force $f_g$ (N); a quarter acts on the model.
    pub forcing_n: f64,
    /// Coulomb friction level $f_f$ of the inerter (N).
    pub friction_n: f64,
    /// Excitation frequency $\omega/2\pi$ (Hz).
    pub excitation_hz: f64,
    /// Inertance $b$ (kg).
    pub inertance_kg: f64,
}

/// A validated model at one operating point, with the derived quantities of the reduction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuarterCase {
    /// The helicopter data.
    pub model: QuarterModel,
    /// The operating point.
    pub point: QuarterOperatingPoint,
}

/// Phasors (for $\sin\omega t$ forcing) of a linear response.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearPhasors {
    /// Strut elongation $\hat z$ (m).
    pub elongation_m: Complex64,
    /// Airframe acceleration $\hat a_a$ (m/s²).
    pub airframe_accel_mps2: Complex64,
}

impl QuarterCase {
    /// Check every input and that the excitation is off both undamped poles.
    pub fn new(model: QuarterModel, point: QuarterOperatingPoint) -> Result<Self> {
        positive("gearbox_mass_kg", model.gearbox_mass_kg)?;
        positive("airframe_mass_kg", model.airframe_mass_kg)?;
        positive("strut_stiffness_n_per_m", model.strut_stiffness_n_per_m)?;
        positive("blade_passage_hz", model.blade_passage_hz)?;
        positive("forcing_n", point.forcing_n)?;
        non_negative("friction_n", point.friction_n)?;
        positive("excitation_hz", point.excitation_hz)?;
        non_negative("inertance_kg", point.inertance_kg)?;
        let case = Self { model, point };
        for (which, inertance) in [("baseline", 0.0), ("inerter", point.inertance_kg)] {
            let pole_hz = case.pole_hz(inertance);
            if (point.excitation_hz / pole_hz - 1.0).abs() < POLE_TOLERANCE {
                return Err(Error::AtPole { excitation_hz: point.excitation_hz, pole_hz, which });
            }
        }
        Ok(case)
    }

    /// `model` with the inerter tuned to its blade-passage frequency (Eq. 3).
    pub fn tuned(model: QuarterModel, forcing_n: f64, friction_n: f64, excitation_hz: f64) -> Result<Self> {
        let inertance_kg = model.tuned_inertance_kg()?;
        Self::new(model, QuarterOperatingPoint { forcing_n, friction_n, excitation_hz, inertance_kg })
    }

    /// Quarter gearbox mass $M_g = m_g/4$ (kg).
    pub fn gearbox_kg(&self) -> f64 {
        self.model.gearbox_mass_kg / 4.0
    }

    /// Quarter airframe mass $M_a = m_a/4$ (kg).
    pub fn airframe_kg(&self) -> f64 {
        self.model.airframe_mass_kg / 4.0
    }

    /// Reduced mass $\mu = M_g M_a/(M_g + M_a)$ (kg).
    pub fn reduced_mass_kg(&self) -> f64 {
        self.gearbox_kg() * self.airframe_kg() / (self.gearbox_kg() + self.airframe_kg())
    }

    /// Quarter hub force amplitude $F = f_g/4$ (N).
    pub fn quarter_force_n(&self) -> f64 {
        self.point.forcing_n / 4.0
    }

    /// Amplitude of the force driving the elongation, $\frac{M_a}{M_g+M_a}F$ (N).
    pub fn elongation_force_n(&self) -> f64 {
        self.quarter_force_n() * self.airframe_kg() / (self.gearbox_kg() + self.airframe_kg())
    }

    /// Excitation circular frequency $\omega$ (rad/s).
    pub fn omega_rad_s(&self) -> f64 {
        2.0 * PI * self.point.excitation_hz
    }

    /// Coupled undamped pole $\sqrt{k/(\mu+b)}/2\pi$ (Hz) for an inertance `inertance_kg`.
    pub fn pole_hz(&self, inertance_kg: f64) -> f64 {
        (self.model.strut_stiffness_n_per_m / (self.reduced_mass_kg() + inertance_kg)).sqrt() / (2.0 * PI)
    }

    /// Rigid-body airframe acceleration amplitude $F/(M_g+M_a)$ (m/s²): the response with
    /// the inerter locked by friction.
    pub fn locked_accel_mps2(&self) -> f64 {
        self.quarter_force_n() / (self.gearbox_kg() + self.airframe_kg())
    }

    /// Linear response with inertance `inertance_kg` and a viscous damper
    /// `damping_ns_per_m` between the terminals.
    pub fn linear_phasors(&self, inertance_kg: f64, damping_ns_per_m: f64) -> LinearPhasors {
        let omega = self.omega_rad_s();
        let dynamic_stiffness = Complex64::new(
            self.model.strut_stiffness_n_per_m - (self.reduced_mass_kg() + inertance_kg) * omega * omega,
            omega * damping_ns_per_m,
        );
        let elongation_m = self.elongation_force_n() / dynamic_stiffness;
        let total = self.gearbox_kg() + self.airframe_kg();
        let airframe_accel_mps2 =
            self.quarter_force_n() / total + self.gearbox_kg() / total * omega * omega * elongation_m;
        LinearPhasors { elongation_m, airframe_accel_mps2 }
    }

    /// Airframe acceleration amplitude (m/s²) without inerter: the baseline.
    pub fn baseline_accel_mps2(&self) -> f64 {
        self.linear_phasors(0.0, 0.0).airframe_accel_mps2.norm()
    }

    /// Strut elongation amplitude (m) without inerter.
    pub fn baseline_elongation_m(&self) -> f64 {
        self.linear_phasors(0.0, 0.0).elongation_m.norm()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table1_case(excitation_hz: f64, inertance_kg: f64) -> QuarterCase {
        let point = QuarterOperatingPoint { forcing_n: 20e3, friction_n: 500.0, excitation_hz, inertance_kg };
        QuarterCase::new(QuarterModel::default(), point).unwrap()
    }

    #[test]
    fn table1_pole_is_19_67_hz() {
        let b = QuarterModel::default().tuned_inertance_kg().unwrap();
        let case = table1_case(20.0, b);
        assert!((case.pole_hz(b) - 19.67).abs() < 0.005, "pole {}", case.pole_hz(b));
        assert!((case.reduced_mass_kg() - 1500.0 / 7.0).abs() < 1e-12);
    }

    /// Eq. (7) as printed, and a direct solve of the 2×2 system of Eq. (6).
    #[test]
    fn linear_response_matches_eq7_and_the_2x2_solve() {
        let (mg, ma, k, fg) = (1000.0, 6000.0, 100e6, 20e3);
        for &(hz, b) in &[(15.0, 6332.0), (21.3, 3000.0), (40.0, 0.0), (19.0, 6332.0)] {
            let case = table1_case(hz, b);
            let w2 = case.omega_rad_s().powi(2);
            let mu = (mg / 4.0) / (1.0 + mg / ma);
            let eq7 = (k - b * w2) / ((ma + mg) / 4.0 * w2 * ((mu + b) * w2 - k)) * fg / 4.0;
            // (K - w² M) x = [F, 0]
            let a11 = k - w2 * (mg / 4.0 + b);
            let a12 = -k + w2 * b;
            let a22 = k - w2 * (ma / 4.0 + b);
            let det = a11 * a22 - a12 * a12;
            let xg = a22 * fg / 4.0 / det;
            let xa = -a12 * fg / 4.0 / det;
            let ph = case.linear_phasors(b, 0.0);
            let accel = -w2 * eq7;
            assert!((ph.airframe_accel_mps2.re - accel).abs() <= 1e-12 * accel.abs().max(1e-3), "{hz} {b}");
            assert!(ph.airframe_accel_mps2.im.abs() < 1e-12);
            assert!((-w2 * xa - accel).abs() <= 1e-9 * accel.abs().max(1e-3));
            assert!((ph.elongation_m.re - (xg - xa)).abs() <= 1e-12 * (xg - xa).abs());
        }
    }

    #[test]
    fn tuned_inerter_cancels_airframe_vibration() {
        let b = QuarterModel::default().tuned_inertance_kg().unwrap();
        let case = table1_case(20.0, b);
        let ratio = case.linear_phasors(b, 0.0).airframe_accel_mps2.norm() / case.baseline_accel_mps2();
        assert!(ratio < 1e-12, "ratio {ratio}");
    }

    /// At tuning the elongation is $-b f_g/(k m_g)$ (paper, after Eq. 8) and the ratio is Eq. (9).
    #[test]
    fn tuned_elongation_matches_eq8_and_eq9() {
        let model = QuarterModel::default();
        let b = model.tuned_inertance_kg().unwrap();
        let case = table1_case(20.0, b);
        let dz = case.linear_phasors(b, 0.0).elongation_m.re;
        let expected = -b * 20e3 / (100e6 * 1000.0);
        assert!((dz - expected).abs() < 1e-12 * expected.abs());
        let ratio = dz.abs() / case.baseline_elongation_m();
        let eq9 = (4.0 * b * (1.0 / 1000.0 + 1.0 / 6000.0) - 1.0).abs();
        assert!((ratio - eq9).abs() < 1e-9 * eq9, "{ratio} vs {eq9}");
        assert!((eq9 - 28.55).abs() < 0.01);
    }

    #[test]
    fn excitation_at_a_pole_is_reported() {
        let model = QuarterModel::default();
        let b = model.tuned_inertance_kg().unwrap();
        let pole = table1_case(20.0, b).pole_hz(b);
        let point = QuarterOperatingPoint { forcing_n: 1e4, friction_n: 500.0, excitation_hz: pole, inertance_kg: b };
        let err = QuarterCase::new(model, point).unwrap_err();
        assert!(matches!(err, Error::AtPole { which: "inerter", .. }), "{err}");
        assert!(err.to_string().contains("pole"));
    }

    #[test]
    fn nonsense_inputs_are_rejected() {
        let model = QuarterModel::default();
        let ok = QuarterOperatingPoint { forcing_n: 1e4, friction_n: 500.0, excitation_hz: 20.0, inertance_kg: 6000.0 };
        for bad in [
            QuarterOperatingPoint { forcing_n: 0.0, ..ok },
            QuarterOperatingPoint { friction_n: -1.0, ..ok },
            QuarterOperatingPoint { excitation_hz: f64::NAN, ..ok },
            QuarterOperatingPoint { inertance_kg: f64::INFINITY, ..ok },
        ] {
            assert!(QuarterCase::new(model, bad).is_err(), "{bad:?}");
        }
        let heavy = QuarterModel { gearbox_mass_kg: -1.0, ..model };
        assert!(QuarterCase::new(heavy, ok).is_err());
    }
}
