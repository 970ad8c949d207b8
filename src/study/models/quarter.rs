//! `model = "quarter"`: the quarter-helicopter model (paper §3.1, [`crate::physics`]) with
//! the nominal helicopter of the job's `[quarter]` section (Table 1 by default) and the
//! friction solver of `[study] solver`.
//!
//! The inerter is tuned to the **nominal** helicopter,
//! $b_\text{tuned} = k_\text{nom}/(2\pi N\Omega_\text{nom})^2$: sampling
//! `strut_stiffness_n_per_m` or the masses therefore detunes the device, as a stiffness
//! that differs from the design value would in service. The excitation is
//! $N\Omega_\text{nom}(1 + D/100)$ for a rotor speed deviation $D$ (%), unless
//! `excitation_hz` is given; the inertance $b_\text{tuned}(1 + \delta/100)$ for a detuning
//! $\delta$ (%), unless `inertance_kg` is given.

use super::{
    DEFAULT_FORCING_N, DEFAULT_FRICTION_N, Evaluate, InputDef, InputDefault, Inputs, JobText, Legend, OutputDef,
    Outputs, Prepared, Section, SectionError, StudyModel,
};
use crate::physics::quarter::{QuarterCase, QuarterModel, QuarterOperatingPoint};
use crate::physics::response::{Solver, evaluate};
use serde::Deserialize;
use std::path::Path;
use std::sync::Arc;

/// The quarter model of a study: nominal helicopter and friction solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuarterStudy {
    /// Nominal helicopter (`[quarter]`, Table 1 by default).
    pub nominal: QuarterModel,
    /// Friction solver (`[study] solver`).
    pub solver: Solver,
}

/// Pairs of inputs that set the same quantity two ways.
const EXCLUSIVE: [(&str, &str); 2] =
    [("rotor_speed_deviation_pct", "excitation_hz"), ("inertance_detuning_pct", "inertance_kg")];

const fn input(
    name: &'static str,
    unit: &'static str,
    label: &'static str,
    default: InputDefault,
    legend: Legend,
) -> InputDef {
    InputDef { name, unit, label, default, legend }
}

const fn output(name: &'static str, unit: &'static str, label: &'static str, key_rank: Option<u8>) -> OutputDef {
    OutputDef { name, unit, label, key_rank }
}

impl StudyModel for QuarterStudy {
    const NAME: &'static str = "quarter";
    const INPUTS: &'static [InputDef] = &[
        input(
            "forcing_n",
            "N",
            "Hub force f_g",
            InputDefault::Value(DEFAULT_FORCING_N),
            Legend::Symbol { symbol: "f_g", unit: "kN", divisor: 1e3 },
        ),
        input("friction_n", "N", "Friction f_f", InputDefault::Value(DEFAULT_FRICTION_N), Legend::symbol("f_f", "N")),
        input(
            "rotor_speed_deviation_pct",
            "%",
            "Rotor speed deviation",
            InputDefault::Value(0.0),
            Legend::symbol("ΔΩ", "%"),
        ),
        input(
            "excitation_hz",
            "Hz",
            "Excitation frequency",
            InputDefault::Derived("nominal N/rev at the rotor speed deviation"),
            Legend::Bare { unit: "Hz" },
        ),
        input("inertance_detuning_pct", "%", "Inertance detuning", InputDefault::Value(0.0), Legend::symbol("Δb", "%")),
        input(
            "inertance_kg",
            "kg",
            "Inertance b",
            InputDefault::Derived("tuned inertance at the detuning"),
            Legend::symbol("b", "kg"),
        ),
        input(
            "strut_stiffness_n_per_m",
            "N/m",
            "Strut stiffness k",
            InputDefault::Derived("[quarter] section"),
            Legend::Scientific { symbol: "k", unit: "N/m" },
        ),
        input("gearbox_mass_kg", "kg", "Gearbox mass m_g", InputDefault::Derived("[quarter] section"), Legend::Name),
        input("airframe_mass_kg", "kg", "Airframe mass m_a", InputDefault::Derived("[quarter] section"), Legend::Name),
    ];
    const OUTPUTS: &'static [OutputDef] = &[
        output("pole_hz", "Hz", "Coupled pole", None),
        output("baseline_accel_mps2", "m/s²", "Airframe accel. without inerter", None),
        output("linear_accel_mps2", "m/s²", "Frictionless inerter accel.", None),
        output("accel_h1_mps2", "m/s²", "Airframe accel. 1st harmonic", Some(7)),
        output("accel_peak_mps2", "m/s²", "Airframe peak accel.", None),
        output("linear_ratio", "", "Frictionless inerter accel. / baseline", Some(3)),
        output("ratio_h1", "", "Airframe accel. 1st harmonic / baseline", Some(1)),
        output("ratio_peak", "", "Airframe peak accel. / baseline", Some(2)),
        output("strut_elongation_ratio", "", "Strut elongation / bare strut", Some(6)),
        output("strut_elongation_ratio_linear", "", "Frictionless strut elongation / bare strut", None),
        output("stick_fraction", "", "Stuck fraction of the period", None),
        output("iterations", "", "Solver iterations", None),
        output("residual", "", "Solver residual", None),
        output("inertance_kg", "kg", "Inertance b", None),
        output("excitation_hz", "Hz", "Excitation frequency", None),
    ];

    fn read(job: &JobText<'_>) -> Result<Section<Self>, SectionError> {
        #[derive(Deserialize)]
        struct Job {
            #[serde(default)]
            quarter: Option<QuarterModel>,
        }
        let section = toml::from_str::<Job>(job.text)
            .map_err(|e| SectionError { span: e.span(), key: None, message: e.message().to_string() })?
            .quarter;
        let canonical = section.as_ref().map(|s| serde_json::to_string(s).expect("plain numbers serialise"));
        Ok(Section {
            model: QuarterStudy { nominal: section.unwrap_or_default(), solver: job.study_solver },
            canonical,
        })
    }

    fn check_input_set(names: &[&str]) -> Result<(), String> {
        for (a, b) in EXCLUSIVE {
            if names.contains(&a) && names.contains(&b) {
                return Err(format!("`{a}` and `{b}` set the same quantity: give one"));
            }
        }
        Ok(())
    }

    fn solver_name(&self) -> &'static str {
        self.solver.name()
    }

    fn blade_passage_hz(&self) -> f64 {
        self.nominal.blade_passage_hz
    }

    fn nominal_description(&self) -> Option<String> {
        Some(format!("{:?}", self.nominal))
    }

    fn prepare(&self, _job_dir: &Path) -> anyhow::Result<Prepared> {
        Ok(Prepared { evaluator: Arc::new(*self), note: None })
    }
}

impl Evaluate for QuarterStudy {
    fn evaluate(&self, get: &Inputs<'_>, out: &mut Outputs) -> Result<(), String> {
        let nominal = &self.nominal;
        let mut model = *nominal;
        let tuned = nominal.tuned_inertance_kg().map_err(|e| e.to_string())?;
        if let Some(k) = get.get("strut_stiffness_n_per_m") {
            model.strut_stiffness_n_per_m = k;
        }
        if let Some(m) = get.get("gearbox_mass_kg") {
            model.gearbox_mass_kg = m;
        }
        if let Some(m) = get.get("airframe_mass_kg") {
            model.airframe_mass_kg = m;
        }
        let excitation_hz = match get.get("excitation_hz") {
            Some(hz) => hz,
            None => nominal.excitation_hz_at_deviation(get.get_or_default("rotor_speed_deviation_pct")),
        };
        let inertance_kg = match get.get("inertance_kg") {
            Some(b) => b,
            None => tuned * (1.0 + get.get_or_default("inertance_detuning_pct") / 100.0),
        };
        let point = QuarterOperatingPoint {
            forcing_n: get.get_or_default("forcing_n"),
            friction_n: get.get_or_default("friction_n"),
            excitation_hz,
            inertance_kg,
        };
        let case = QuarterCase::new(model, point).map_err(|e| e.to_string())?;
        let r = evaluate(&case, self.solver).map_err(|e| e.to_string())?;
        out.set("pole_hz", r.pole_hz);
        out.set("baseline_accel_mps2", r.baseline_accel_mps2);
        out.set("linear_accel_mps2", r.linear_accel_mps2);
        out.set("accel_h1_mps2", r.accel_h1_mps2);
        out.set("accel_peak_mps2", r.accel_peak_mps2);
        out.set("linear_ratio", r.linear_ratio);
        out.set("ratio_h1", r.ratio_h1);
        out.set("ratio_peak", r.ratio_peak);
        out.set("strut_elongation_ratio", r.strut_elongation_ratio);
        out.set("strut_elongation_ratio_linear", r.strut_elongation_ratio_linear);
        out.set("stick_fraction", r.stick_fraction);
        out.set("iterations", r.iterations as f64);
        out.set("residual", r.residual);
        out.set("inertance_kg", r.inertance_kg);
        out.set("excitation_hz", r.excitation_hz);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::super::{ModelSpec, SampleModel};
    use super::*;

    fn model(inputs: &[&str], outputs: &[&str]) -> SampleModel {
        let names: Vec<String> = inputs.iter().map(|s| s.to_string()).collect();
        let outputs: Vec<String> = outputs.iter().map(|s| s.to_string()).collect();
        let study = QuarterStudy { nominal: QuarterModel::default(), solver: Solver::Exact };
        SampleModel::new(&ModelSpec::Quarter(study), Arc::new(study), &names, &outputs)
    }

    #[test]
    fn deviation_and_detuning_map_to_frequency_and_inertance() {
        let out = model(
            &["rotor_speed_deviation_pct", "inertance_detuning_pct"],
            &["ratio_h1", "excitation_hz", "inertance_kg"],
        )
        .evaluate(&[-1.0, 10.0])
        .unwrap();
        assert!((out[1] - 19.8).abs() < 1e-12);
        let tuned = QuarterModel::default().tuned_inertance_kg().unwrap();
        assert!((out[2] - 1.1 * tuned).abs() < 1e-9);
    }

    #[test]
    fn bad_samples_fail_with_a_message() {
        let kept = ["ratio_h1", "excitation_hz", "inertance_kg"];
        let err = model(&["friction_n"], &kept).evaluate(&[-5.0]).unwrap_err();
        assert!(err.contains("friction_n"), "{err}");
        let pole = model(&["excitation_hz"], &kept).evaluate(&[QuarterModel::default().blade_passage_hz]).unwrap();
        assert!(pole[0].is_finite());
    }

    /// Every output is the JSON key of the same value of [`crate::physics::response::QuarterResponse`]
    /// (the defaults are the paper's operating point).
    #[test]
    fn outputs_are_the_response_json_keys() {
        let all: Vec<&str> = QuarterStudy::OUTPUTS.iter().map(|o| o.name).collect();
        let values = model(&["forcing_n", "friction_n", "excitation_hz", "inertance_kg"], &all)
            .evaluate(&[8e3, 450.0, 20.3, 6000.0])
            .unwrap();
        let point =
            QuarterOperatingPoint { forcing_n: 8e3, friction_n: 450.0, excitation_hz: 20.3, inertance_kg: 6000.0 };
        let response = evaluate(&QuarterCase::new(QuarterModel::default(), point).unwrap(), Solver::Exact).unwrap();
        let json = serde_json::to_value(&response).unwrap();
        for (name, value) in all.iter().zip(values) {
            assert_eq!(json[name].as_f64(), Some(value), "{name}");
        }
    }
}
