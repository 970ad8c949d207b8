//! Accuracy of the reduced models against the direct full-FE frequency response.
//!
//! For each frequency of a grid, the seat and strut responses to the hub force,
//! $H_{c,\text{hub}}\,\hat d$, are computed four ways, undamped, with the rotor mass on the
//! hub, without and with tuned linear inerters on the struts:
//!
//! 1. direct solve of the full deck ([`super::direct`], the reference);
//! 2. Craig–Bampton ([`super::craig_bampton`]);
//! 3. modal truncation of the whole deck ([`super::truncation`]);
//! 4. modal truncation with residual flexibility.
//!
//! The error of a method at a frequency is
//! $\max_c |H^\text{method}_c - H^\text{direct}_c| / \max_c |H^\text{direct,baseline}_c|$ over
//! the seat coordinates (and separately over the strut coordinates): relative to the largest
//! baseline response, so that a near-zero component, or the near-cancelled response with
//! tuned inerters, does not blow the ratio up. Being undamped, the comparison exaggerates
//! errors next to a natural frequency, where a small frequency error is a large response
//! error; the grid should sit between modes.

use super::coordinates::{Coordinates, N_HUB};
use super::coupling::couple;
use super::craig_bampton::reduce;
use super::direct::direct_receptances;
use super::error::{Error, Result};
use super::layout::Layout;
use super::modal_basis::ModalBasis;
use super::reduction::BuildSpec;
use super::truncation::truncated_basis;
use crate::fem::eigen::{EigenParams, ModeRequest};
use crate::fem::{Params, modes_of};
use faer::Mat;
use num_complex::Complex64;
use serde::Serialize;
use std::path::Path;

/// Errors of one method.
#[derive(Debug, Clone, Serialize)]
pub struct MethodAccuracy {
    /// `craig_bampton`, `truncation` or `truncation_residual`.
    pub method: String,
    /// Modes the method uses (fixed-interface modes for Craig–Bampton, deck modes otherwise).
    pub modes_used: usize,
    /// Seat error per frequency, without inerters.
    pub seat_error_baseline: Vec<f64>,
    /// Seat error per frequency, with tuned linear inerters.
    pub seat_error_inerter: Vec<f64>,
    /// Strut elongation error per frequency, without / with inerters (max of both).
    pub strut_error: Vec<f64>,
    /// Largest seat error over the grid, both configurations.
    pub max_seat_error: f64,
    /// Largest strut error over the grid.
    pub max_strut_error: f64,
}

/// The comparison.
#[derive(Debug, Clone, Serialize)]
pub struct Validation {
    /// Analysis DOFs of the deck.
    pub n_dof: usize,
    /// Frequencies compared, Hz.
    pub frequencies_hz: Vec<f64>,
    /// Rotor mass on the hub, kg.
    pub rotor_mass_kg: f64,
    /// Inertance on each strut, kg.
    pub inertance_kg: Vec<f64>,
    /// Per method.
    pub methods: Vec<MethodAccuracy>,
}

/// Compares the methods on `deck_path` at `frequencies_hz` (which should avoid the natural
/// frequencies: the comparison is undamped).
pub fn validate(
    deck_path: &Path,
    spec: &BuildSpec,
    rotor_mass_kg: f64,
    blade_passage_hz: f64,
    frequencies_hz: &[f64],
) -> Result<Validation> {
    let deck = crate::nastran::read_deck_with(deck_path, &spec.includes)
        .map_err(|e| Error::Layout { deck: deck_path.to_path_buf(), reason: e.to_string() })?;
    let model = crate::fem::resolve(&deck, &Params::default().with_mass(spec.mass))?;
    let layout = Layout::resolve(&model, &spec.layout, deck_path)?;
    let system = crate::fem::assemble(&model)?;
    let coordinates = Coordinates::of(&model, &layout);
    let omega_nominal = std::f64::consts::TAU * blade_passage_hz;
    let inertance_kg: Vec<f64> =
        layout.struts.iter().map(|s| s.axial_stiffness_n_per_m / omega_nominal.powi(2)).collect();
    let rotor: Vec<(usize, f64)> = (0..3).map(|k| (k, rotor_mass_kg)).collect();
    let with_inerters: Vec<(usize, f64)> = rotor
        .iter()
        .copied()
        .chain(inertance_kg.iter().enumerate().map(|(i, &b)| (coordinates.first_strut() + i, b)))
        .collect();
    let direct_baseline = direct_receptances(&system, &coordinates, frequencies_hz, &rotor)?;
    let direct_inerter = direct_receptances(&system, &coordinates, frequencies_hz, &with_inerters)?;

    let coupled = reduce(&model, &system, &layout, &coordinates, &spec.params, deck_path)?;
    let cb = ModalBasis::from_coupled(&coupled, coordinates.names.clone())?;
    let request = ModeRequest::below_hz(spec.params.cutoff_hz);
    let modes = modes_of(&model, &system, &request, &EigenParams::default(), model.reference_point_m)?;
    if let Some(crate::fem::eigen::Termination::SturmMismatch { expected, found }) =
        modes.diagnostics.as_ref().map(|d| d.termination)
    {
        let what = format!("modes of the whole deck below {} Hz", spec.params.cutoff_hz);
        return Err(Error::IncompleteModes { deck: deck_path.to_path_buf(), what, expected, found });
    }
    let bases = [
        (cb, coupled.n_modes.iter().sum()),
        (truncated_basis(&model, &system, &layout, &coordinates, &modes, false)?, modes.frequencies_hz.len()),
        (truncated_basis(&model, &system, &layout, &coordinates, &modes, true)?, modes.frequencies_hz.len()),
    ];
    let d = layout.hub_force_direction;
    let column = |h: &dyn Fn(usize, usize) -> Complex64, c: usize| (0..3).map(|k| h(c, k) * d[k]).sum::<Complex64>();
    // Errors are relative to the largest baseline response of the same coordinates, so that
    // the near-cancelled inerter response is judged against the vibration it removes.
    let largest = |reference: &Mat<f64>, range: std::ops::Range<usize>| {
        range.map(|c| column(&|i, k| Complex64::new(reference[(i, k)], 0.0), c).norm()).fold(0.0, f64::max)
    };
    let error = |method: &dyn Fn(usize, usize) -> Complex64,
                 reference: &Mat<f64>,
                 range: std::ops::Range<usize>,
                 scale: f64| {
        let r = |c: usize| column(&|i, k| Complex64::new(reference[(i, k)], 0.0), c);
        range.map(|c| (column(method, c) - r(c)).norm()).fold(0.0, f64::max) / scale
    };
    let seats = coordinates.first_seat()..coordinates.len();
    let struts = coordinates.first_strut()..coordinates.first_seat();
    let mut methods = Vec::new();
    for (basis, modes_used) in &bases {
        let zeta = vec![0.0; basis.n_modes()];
        let mut acc = MethodAccuracy {
            method: basis.method.clone(),
            modes_used: *modes_used,
            seat_error_baseline: Vec::new(),
            seat_error_inerter: Vec::new(),
            strut_error: Vec::new(),
            max_seat_error: 0.0,
            max_strut_error: 0.0,
        };
        for (f, &hz) in frequencies_hz.iter().enumerate() {
            let w = std::f64::consts::TAU * hz;
            let h = basis.receptance(w, &zeta);
            let mut z_hub = [Complex64::new(0.0, 0.0); N_HUB];
            z_hub[..3].fill(Complex64::new(-w * w * rotor_mass_kg, 0.0));
            let base = couple(&h, coordinates.first_strut(), &z_hub, &[]);
            let z_struts: Vec<Complex64> = inertance_kg.iter().map(|b| Complex64::new(-w * w * b, 0.0)).collect();
            let inert = couple(&h, coordinates.first_strut(), &z_hub, &z_struts);
            let (seat_scale, strut_scale) =
                (largest(&direct_baseline[f], seats.clone()), largest(&direct_baseline[f], struts.clone()));
            let eb = error(&|i, k| base[(i, k)], &direct_baseline[f], seats.clone(), seat_scale);
            let ei = error(&|i, k| inert[(i, k)], &direct_inerter[f], seats.clone(), seat_scale);
            let es = error(&|i, k| base[(i, k)], &direct_baseline[f], struts.clone(), strut_scale).max(error(
                &|i, k| inert[(i, k)],
                &direct_inerter[f],
                struts.clone(),
                strut_scale,
            ));
            acc.seat_error_baseline.push(eb);
            acc.seat_error_inerter.push(ei);
            acc.strut_error.push(es);
            acc.max_seat_error = acc.max_seat_error.max(eb).max(ei);
            acc.max_strut_error = acc.max_strut_error.max(es);
        }
        methods.push(acc);
    }
    Ok(Validation {
        n_dof: system.dofs.n_reduced(),
        frequencies_hz: frequencies_hz.to_vec(),
        rotor_mass_kg,
        inertance_kg,
        methods,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::airframe::craig_bampton::ReductionParams;
    use crate::airframe::layout::LayoutSpec;
    use crate::fem::MassChoice;

    #[test]
    fn craig_bampton_matches_the_direct_response_on_a_coarse_example() {
        let dir = std::env::temp_dir().join(format!("nrev-airframe-validation-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let deck = dir.join("coarse.bdf");
        let mut file = std::fs::File::create(&deck).unwrap();
        crate::example_airframe::write_example_airframe(1_000, &mut file).unwrap();
        let spec = BuildSpec {
            layout: LayoutSpec::default(),
            params: ReductionParams::default(),
            mass: MassChoice::FromDeck,
            includes: Vec::new(),
        };
        let v = validate(&deck, &spec, 200.0, 20.0, &[7.0, 12.0, 14.0, 18.5, 20.0]).unwrap();
        let max = |x: &[f64]| x.iter().fold(0.0_f64, |a, &b| a.max(b));
        let (cb, truncation, residual) = (&v.methods[0], &v.methods[1], &v.methods[2]);
        // Measured: 2.4 % (baseline, 18.5 Hz) and 0.8 % (inerters).
        assert!(cb.max_seat_error < 0.03, "{:?}", cb);
        // Struts are interface elements, so the tuned cancellation at 20 Hz is kept exactly.
        assert!(cb.seat_error_inerter[4] < 1e-6, "{:?}", cb.seat_error_inerter);
        // Residual flexibility improves plain truncation by an order of magnitude.
        assert!(
            max(&residual.seat_error_baseline) < 0.1 * max(&truncation.seat_error_baseline),
            "{residual:?} {truncation:?}"
        );
        assert!(max(&truncation.seat_error_inerter) > 0.2, "plain truncation misses the strut flexibility");
    }
}
