//! The model a study evaluates per sample: which inputs it accepts, what it outputs, and
//! the evaluation of one sample.
//!
//! Quarter-model inputs (all optional; defaults in brackets):
//!
//! | input | meaning |
//! |---|---|
//! | `forcing_n` | hub force amplitude $f_g$ (N) [20000] |
//! | `friction_n` | inerter Coulomb friction $f_f$ (N) [500] |
//! | `rotor_speed_deviation_pct` | excitation $= N\Omega_\text{nominal}(1 + D/100)$ [0] |
//! | `excitation_hz` | excitation frequency (Hz), instead of the deviation |
//! | `inertance_detuning_pct` | $b = b_\text{tuned}(1 + \delta/100)$ [0] |
//! | `inertance_kg` | inertance (kg), instead of the detuning |
//! | `strut_stiffness_n_per_m`, `gearbox_mass_kg`, `airframe_mass_kg` | the helicopter as built |
//!
//! The inerter is tuned to the **nominal** helicopter of the job's `[quarter]` section
//! (Table 1 by default), $b_\text{tuned} = k_\text{nom}/(2\pi N\Omega_\text{nom})^2$:
//! sampling `strut_stiffness_n_per_m` or the masses therefore detunes the device, as a
//! stiffness that differs from the design value would in service.
//!
//! Airframe-model inputs (`model = "airframe"`, [`crate::airframe`]; defaults in brackets):
//! `forcing_n` [20000], `friction_n` per inerter [500], `rotor_speed_deviation_pct` [0],
//! `inertance_detuning_pct` [0]. The deck is reduced once per run (cached by deck hash), so
//! a sample costs one coupled receptance and the friction iteration.

use super::spec::ModelKind;
use crate::airframe::response::{AirframeResponse, DetailedModel, FrictionSolver};
use crate::physics::quarter::{QuarterCase, QuarterModel, QuarterOperatingPoint};
use crate::physics::response::{OUTPUT_NAMES, Solver, evaluate};
use std::sync::Arc;

const AIRFRAME_INPUTS: [&str; 4] = ["forcing_n", "friction_n", "rotor_speed_deviation_pct", "inertance_detuning_pct"];

/// Outputs of the airframe model (keys of [`AirframeResponse`] and per-strut extremes).
pub const AIRFRAME_OUTPUT_NAMES: [&str; 13] = [
    "seat_accel_baseline_mps2",
    "seat_accel_linear_mps2",
    "seat_accel_nonlinear_mps2",
    "ratio_linear",
    "ratio_nonlinear",
    "strut_elongation_ratio",
    "strut_elongation_ratio_linear",
    "stroke_max_m",
    "inerter_force_max_n",
    "locked_inerters",
    "iterations",
    "residual",
    "excitation_hz",
];

fn airframe_outputs(r: &AirframeResponse) -> [f64; 13] {
    let max = |f: &dyn Fn(&crate::airframe::response::StrutResult) -> f64| r.struts.iter().map(f).fold(0.0, f64::max);
    [
        r.seat_accel_baseline_mps2,
        r.seat_accel_linear_mps2,
        r.seat_accel_nonlinear_mps2,
        r.ratio_linear,
        r.ratio_nonlinear,
        r.strut_elongation_ratio,
        r.strut_elongation_ratio_linear,
        max(&|s| s.stroke_nonlinear_m),
        max(&|s| s.inerter_force_nonlinear_n),
        r.locked_inerters as f64,
        r.iterations as f64,
        r.residual,
        r.excitation_hz,
    ]
}

const QUARTER_INPUTS: [&str; 9] = [
    "forcing_n",
    "friction_n",
    "rotor_speed_deviation_pct",
    "excitation_hz",
    "inertance_detuning_pct",
    "inertance_kg",
    "strut_stiffness_n_per_m",
    "gearbox_mass_kg",
    "airframe_mass_kg",
];

/// Pairs of inputs that set the same quantity two ways.
const EXCLUSIVE: [(&str, &str); 2] =
    [("rotor_speed_deviation_pct", "excitation_hz"), ("inertance_detuning_pct", "inertance_kg")];

/// Is `name` an input of `model`?
pub fn check_input_name(model: ModelKind, name: &str) -> Result<(), String> {
    let known: &[&str] = match model {
        ModelKind::Quarter => &QUARTER_INPUTS,
        ModelKind::Airframe => &AIRFRAME_INPUTS,
    };
    if known.contains(&name) {
        Ok(())
    } else {
        Err(format!("unknown input `{name}` for model {}; known: {}", model.name(), known.join(", ")))
    }
}

/// Do the inputs of a study fit together?
pub fn check_input_set<'a>(model: ModelKind, names: impl Iterator<Item = &'a String> + Clone) -> Result<(), String> {
    match model {
        ModelKind::Quarter => {
            for (a, b) in EXCLUSIVE {
                if names.clone().any(|n| n == a) && names.clone().any(|n| n == b) {
                    return Err(format!("`{a}` and `{b}` set the same quantity: give one"));
                }
            }
            Ok(())
        }
        ModelKind::Airframe => Ok(()),
    }
}

/// Output names of `model`.
pub fn output_names(model: ModelKind) -> &'static [&'static str] {
    match model {
        ModelKind::Quarter => &OUTPUT_NAMES,
        ModelKind::Airframe => &AIRFRAME_OUTPUT_NAMES,
    }
}

/// What evaluates a sample.
#[derive(Debug, Clone)]
enum Evaluator {
    Quarter { nominal: QuarterModel, solver: Solver },
    Airframe { model: Arc<DetailedModel>, solver: FrictionSolver },
}

/// A model ready to evaluate samples whose inputs come in `input_names` order.
#[derive(Debug, Clone)]
pub struct SampleModel {
    evaluator: Evaluator,
    input_names: Vec<String>,
    output_index: Vec<usize>,
}

impl SampleModel {
    /// Prepare the quarter model for inputs named `input_names`, keeping `outputs`.
    pub fn new(nominal: QuarterModel, solver: Solver, input_names: &[String], outputs: &[String]) -> Self {
        Self::with(Evaluator::Quarter { nominal, solver }, &OUTPUT_NAMES, input_names, outputs)
    }

    /// Prepare a reduced airframe model for inputs named `input_names`, keeping `outputs`.
    pub fn airframe(
        model: Arc<DetailedModel>,
        solver: FrictionSolver,
        input_names: &[String],
        outputs: &[String],
    ) -> Self {
        Self::with(Evaluator::Airframe { model, solver }, &AIRFRAME_OUTPUT_NAMES, input_names, outputs)
    }

    fn with(evaluator: Evaluator, names: &[&str], input_names: &[String], outputs: &[String]) -> Self {
        let output_index = outputs
            .iter()
            .map(|o| names.iter().position(|n| n == o).expect("outputs are checked when the job is read"))
            .collect();
        Self { evaluator, input_names: input_names.to_vec(), output_index }
    }

    /// Evaluate one sample: the kept outputs, or a message saying why it failed.
    pub fn evaluate(&self, inputs: &[f64]) -> Result<Vec<f64>, String> {
        let get = |name: &str| self.input_names.iter().position(|n| n == name).map(|i| inputs[i]);
        let (values, names): (Vec<f64>, &[&str]) = match &self.evaluator {
            Evaluator::Quarter { nominal, solver } => {
                (evaluate_quarter(nominal, *solver, &get)?.to_vec(), &OUTPUT_NAMES)
            }
            Evaluator::Airframe { model, solver } => {
                let point = crate::airframe::response::AirframeOperatingPoint {
                    forcing_n: get("forcing_n").unwrap_or(20e3),
                    friction_n: get("friction_n").unwrap_or(500.0),
                    rotor_speed_deviation_pct: get("rotor_speed_deviation_pct").unwrap_or(0.0),
                    inertance_detuning_pct: get("inertance_detuning_pct").unwrap_or(0.0),
                };
                let r = model.evaluate(&point, *solver, false).map_err(|e| e.to_string())?;
                if !r.converged {
                    return Err(format!("friction solver did not converge (residual {:.3e})", r.residual));
                }
                (airframe_outputs(&r).to_vec(), &AIRFRAME_OUTPUT_NAMES)
            }
        };
        let kept: Vec<f64> = self.output_index.iter().map(|&i| values[i]).collect();
        if let Some(i) = kept.iter().position(|v| !v.is_finite()) {
            return Err(format!("non-finite output {} = {}", names[self.output_index[i]], kept[i]));
        }
        Ok(kept)
    }
}

/// One quarter-model sample: every output of [`OUTPUT_NAMES`].
fn evaluate_quarter(
    nominal: &QuarterModel,
    solver: Solver,
    get: &dyn Fn(&str) -> Option<f64>,
) -> Result<[f64; 15], String> {
    let mut model = *nominal;
    let tuned = nominal.tuned_inertance_kg().map_err(|e| e.to_string())?;
    if let Some(k) = get("strut_stiffness_n_per_m") {
        model.strut_stiffness_n_per_m = k;
    }
    if let Some(m) = get("gearbox_mass_kg") {
        model.gearbox_mass_kg = m;
    }
    if let Some(m) = get("airframe_mass_kg") {
        model.airframe_mass_kg = m;
    }
    let excitation_hz = match get("excitation_hz") {
        Some(hz) => hz,
        None => nominal.excitation_hz_at_deviation(get("rotor_speed_deviation_pct").unwrap_or(0.0)),
    };
    let inertance_kg = match get("inertance_kg") {
        Some(b) => b,
        None => tuned * (1.0 + get("inertance_detuning_pct").unwrap_or(0.0) / 100.0),
    };
    let point = QuarterOperatingPoint {
        forcing_n: get("forcing_n").unwrap_or(20e3),
        friction_n: get("friction_n").unwrap_or(500.0),
        excitation_hz,
        inertance_kg,
    };
    let case = QuarterCase::new(model, point).map_err(|e| e.to_string())?;
    Ok(evaluate(&case, solver).map_err(|e| e.to_string())?.output_values())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(inputs: &[&str]) -> SampleModel {
        let names: Vec<String> = inputs.iter().map(|s| s.to_string()).collect();
        SampleModel::new(
            QuarterModel::default(),
            Solver::Exact,
            &names,
            &["ratio_h1".into(), "excitation_hz".into(), "inertance_kg".into()],
        )
    }

    #[test]
    fn deviation_and_detuning_map_to_frequency_and_inertance() {
        let out = model(&["rotor_speed_deviation_pct", "inertance_detuning_pct"]).evaluate(&[-1.0, 10.0]).unwrap();
        assert!((out[1] - 19.8).abs() < 1e-12);
        let tuned = QuarterModel::default().tuned_inertance_kg().unwrap();
        assert!((out[2] - 1.1 * tuned).abs() < 1e-9);
    }

    #[test]
    fn bad_samples_fail_with_a_message() {
        let err = model(&["friction_n"]).evaluate(&[-5.0]).unwrap_err();
        assert!(err.contains("friction_n"), "{err}");
        let pole = model(&["excitation_hz"]).evaluate(&[QuarterModel::default().blade_passage_hz]).unwrap();
        assert!(pole[0].is_finite());
    }
}
