//! The roller-screw inerter: inertance from rotating inertia and screw pitch.
//!
//! A screw converts the relative axial motion $\Delta x$ of its terminals into rotation
//! $\theta = \Delta x / P$, where the **pitch** $P$ is the axial travel per radian
//! (the paper's "axial displacement resulting from a 2π rad rotation", divided by 2π;
//! Eq. 2). The rotating inertia $I = I_\text{discs} + I_\text{screw}$ then produces the
//! inerter force $\Delta f = b\,\Delta\ddot x$ (Eq. 1) with inertance
//!
//! $$ b = \frac{I}{P^2}. \qquad (2) $$
//!
//! Catalogues quote the **lead** $L$, axial travel per revolution: $P = L / 2\pi$.
//! Using $L$ in place of $P$ underestimates $b$ by $(2\pi)^2 \approx 39.5$; the only way
//! into this module from a lead is [`pitch_from_lead_m`].
//!
//! Tuning a strut of stiffness $k$ to cancel the transmitted force at $\omega$:
//!
//! $$ b = \frac{k}{\omega^2} \;\Rightarrow\; I = \frac{P^2}{\omega^2}\,k. \qquad (3) $$
//!
//! With Table 1 ($k = 100\times10^6$ N/m, 20 Hz) $b = 6.33\times10^3$ kg.
//!
//! A tuning disc is an annulus of outer radius $r_o$, inner radius $r_i$, thickness $t$
//! and density $\rho$ (steel 7850 kg/m³ by default):
//! $I = \tfrac12 \rho \pi t (r_o^4 - r_i^4)$.
//!
//! Source: Tamer et al., roller-screw inerter paper (shared/seed), Eq. (1)–(3).

use super::error::{Result, non_negative, positive};
use std::f64::consts::PI;

/// Density of steel (kg/m³), the default disc material.
pub const STEEL_DENSITY_KG_PER_M3: f64 = 7850.0;

/// Pitch (axial travel per radian) from a catalogue lead (axial travel per revolution).
pub fn pitch_from_lead_m(lead_m_per_rev: f64) -> Result<f64> {
    Ok(positive("lead_m_per_rev", lead_m_per_rev)? / (2.0 * PI))
}

/// Inertance $b = I/P^2$ (kg) of a rotating inertia on a screw of the given pitch (Eq. 2).
pub fn inertance_kg(rotating_inertia_kg_m2: f64, pitch_m_per_rad: f64) -> Result<f64> {
    let inertia = non_negative("rotating_inertia_kg_m2", rotating_inertia_kg_m2)?;
    let pitch = positive("pitch_m_per_rad", pitch_m_per_rad)?;
    Ok(inertia / (pitch * pitch))
}

/// Tuning inertance $b = k/\omega^2$ (kg) that cancels the strut force at `excitation_hz` (Eq. 3).
pub fn tuned_inertance_kg(stiffness_n_per_m: f64, excitation_hz: f64) -> Result<f64> {
    let k = positive("stiffness_n_per_m", stiffness_n_per_m)?;
    let omega = 2.0 * PI * positive("excitation_hz", excitation_hz)?;
    Ok(k / (omega * omega))
}

/// Rotating inertia $I = P^2 b$ (kg·m²) needed for an inertance `inertance_kg` (Eq. 3).
pub fn required_inertia_kg_m2(inertance_kg: f64, pitch_m_per_rad: f64) -> Result<f64> {
    let b = non_negative("inertance_kg", inertance_kg)?;
    let pitch = positive("pitch_m_per_rad", pitch_m_per_rad)?;
    Ok(b * pitch * pitch)
}

/// An annular tuning disc.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disc {
    /// Outer radius (m).
    pub outer_radius_m: f64,
    /// Inner radius (m), 0 for a full disc.
    pub inner_radius_m: f64,
    /// Axial thickness (m).
    pub thickness_m: f64,
    /// Material density (kg/m³).
    pub density_kg_per_m3: f64,
}

impl Disc {
    /// A steel disc.
    pub fn steel(outer_radius_m: f64, inner_radius_m: f64, thickness_m: f64) -> Self {
        Self { outer_radius_m, inner_radius_m, thickness_m, density_kg_per_m3: STEEL_DENSITY_KG_PER_M3 }
    }

    fn checked(&self) -> Result<Self> {
        let outer = positive("outer_radius_m", self.outer_radius_m)?;
        let inner = non_negative("inner_radius_m", self.inner_radius_m)?;
        if inner >= outer {
            return Err(super::Error::InvalidParameter {
                name: "inner_radius_m",
                value: inner,
                requirement: "must be smaller than outer_radius_m",
            });
        }
        positive("thickness_m", self.thickness_m)?;
        positive("density_kg_per_m3", self.density_kg_per_m3)?;
        Ok(*self)
    }

    /// Mass $\rho\pi t (r_o^2 - r_i^2)$ (kg).
    pub fn mass_kg(&self) -> Result<f64> {
        let d = self.checked()?;
        Ok(d.density_kg_per_m3 * PI * d.thickness_m * (d.outer_radius_m.powi(2) - d.inner_radius_m.powi(2)))
    }

    /// Polar moment of inertia $\tfrac12\rho\pi t (r_o^4 - r_i^4)$ (kg·m²).
    pub fn inertia_kg_m2(&self) -> Result<f64> {
        let d = self.checked()?;
        Ok(0.5 * d.density_kg_per_m3 * PI * d.thickness_m * (d.outer_radius_m.powi(4) - d.inner_radius_m.powi(4)))
    }

    /// Thickness (m) of a disc with these radii and density whose inertia is `inertia_kg_m2`.
    pub fn thickness_for_inertia_m(&self, inertia_kg_m2: f64) -> Result<f64> {
        let inertia = positive("inertia_kg_m2", inertia_kg_m2)?;
        let unit = Disc { thickness_m: 1.0, ..*self };
        Ok(inertia / unit.inertia_kg_m2()?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table1_tuning_inertance_is_6330_kg() {
        let b = tuned_inertance_kg(100e6, 20.0).unwrap();
        assert!((b - 6.33e3).abs() < 5.0, "b = {b}");
        assert!((b - 100e6 / (2.0 * PI * 20.0f64).powi(2)).abs() < 1e-9);
    }

    #[test]
    fn lead_is_2pi_times_pitch() {
        // A 5 mm lead: 1 kg·m² gives b = (2π/5e-3)² kg, not 1/(5e-3)².
        let pitch = pitch_from_lead_m(5e-3).unwrap();
        let b = inertance_kg(1.0, pitch).unwrap();
        assert!((b - (2.0 * PI / 5e-3).powi(2)).abs() / b < 1e-14);
        assert!((required_inertia_kg_m2(b, pitch).unwrap() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn disc_inertia_matches_half_m_r_squared() {
        let disc = Disc::steel(0.05, 0.0, 0.01);
        let m = disc.mass_kg().unwrap();
        let i = disc.inertia_kg_m2().unwrap();
        assert!((i - 0.5 * m * 0.05f64.powi(2)).abs() < 1e-15);
        let t = disc.thickness_for_inertia_m(2.0 * i).unwrap();
        assert!((t - 0.02).abs() < 1e-15);
        let ring = Disc::steel(0.05, 0.02, 0.01);
        let mr = ring.mass_kg().unwrap();
        assert!((ring.inertia_kg_m2().unwrap() - 0.5 * mr * (0.05f64.powi(2) + 0.02f64.powi(2))).abs() < 1e-15);
    }

    #[test]
    fn bad_geometry_is_an_error() {
        assert!(Disc::steel(0.02, 0.05, 0.01).inertia_kg_m2().is_err());
        assert!(Disc::steel(0.05, 0.0, -1.0).mass_kg().is_err());
        assert!(inertance_kg(1.0, 0.0).is_err());
        assert!(tuned_inertance_kg(f64::NAN, 20.0).is_err());
        assert!(pitch_from_lead_m(f64::INFINITY).is_err());
    }
}
