//! `model = "airframe"`: the detailed NASTRAN airframe model (paper §3.2,
//! [`crate::airframe`]) of the job's `[airframe]` section, with inerters on the struts.
//!
//! The deck is reduced once per run (Craig–Bampton, cached by deck hash), so a sample
//! costs one coupled receptance and the friction iteration. The deck's content is part of
//! the study's identity: an edited deck is a new study.

use super::{
    DEFAULT_FORCING_N, DEFAULT_FRICTION_N, Evaluate, InputDef, InputDefault, Inputs, JobText, Legend, OutputDef,
    Outputs, Prepared, Section, SectionError, StudyModel,
};
use crate::airframe::response::{AirframeOperatingPoint, DetailedModel, FrictionSolver, StrutResult};
use crate::airframe::spec::AirframeSpec;
use serde::Deserialize;
use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

/// The airframe model of a study: the `[airframe]` section.
#[derive(Debug, Clone, PartialEq)]
pub struct AirframeStudy {
    /// The `[airframe]` section (its deck is relative to the job file's folder).
    pub spec: AirframeSpec,
}

/// A reduced airframe, ready for samples.
#[derive(Debug)]
struct Reduced {
    model: DetailedModel,
    solver: FrictionSolver,
}

const fn input(name: &'static str, unit: &'static str, label: &'static str, default: f64, legend: Legend) -> InputDef {
    InputDef { name, unit, label, default: InputDefault::Value(default), legend }
}

const fn output(name: &'static str, unit: &'static str, label: &'static str, key_rank: Option<u8>) -> OutputDef {
    OutputDef { name, unit, label, key_rank }
}

impl StudyModel for AirframeStudy {
    const NAME: &'static str = "airframe";
    const INPUTS: &'static [InputDef] = &[
        input(
            "forcing_n",
            "N",
            "Hub force f_g",
            DEFAULT_FORCING_N,
            Legend::Symbol { symbol: "f_g", unit: "kN", divisor: 1e3 },
        ),
        input("friction_n", "N", "Friction f_f", DEFAULT_FRICTION_N, Legend::symbol("f_f", "N")),
        input("rotor_speed_deviation_pct", "%", "Rotor speed deviation", 0.0, Legend::symbol("ΔΩ", "%")),
        input("inertance_detuning_pct", "%", "Inertance detuning", 0.0, Legend::symbol("Δb", "%")),
    ];
    const OUTPUTS: &'static [OutputDef] = &[
        output("seat_accel_baseline_mps2", "m/s²", "Seat accel. without inerters", Some(9)),
        output("seat_accel_linear_mps2", "m/s²", "Seat accel., frictionless inerters", None),
        output("seat_accel_nonlinear_mps2", "m/s²", "Seat accel. with friction", Some(8)),
        output("ratio_linear", "", "Seat accel., frictionless inerters / baseline", Some(5)),
        output("ratio_nonlinear", "", "Seat accel. with friction / baseline", Some(4)),
        output("strut_elongation_ratio", "", "Strut elongation / bare strut", Some(6)),
        output("strut_elongation_ratio_linear", "", "Frictionless strut elongation / bare strut", None),
        output("stroke_max_m", "m", "Largest inerter stroke", None),
        output("inerter_force_max_n", "N", "Largest inerter force", None),
        output("locked_inerters", "", "Locked inerters", None),
        output("iterations", "", "Solver iterations", None),
        output("residual", "", "Solver residual", None),
        output("excitation_hz", "Hz", "Excitation frequency", None),
    ];

    fn read(job: &JobText<'_>) -> Result<Section<Self>, SectionError> {
        #[derive(Deserialize)]
        struct Job {
            #[serde(default)]
            airframe: Option<AirframeSpec>,
        }
        let section = toml::from_str::<Job>(job.text)
            .map_err(|e| SectionError { span: e.span(), key: None, message: e.message().to_string() })?
            .airframe;
        let canonical = section.as_ref().map(|s| serde_json::to_string(s).expect("plain data serialises"));
        Ok(Section { model: AirframeStudy { spec: section.unwrap_or_default() }, canonical })
    }

    fn external_identity(&self, job_dir: &Path) -> Result<Option<String>, SectionError> {
        let fail = |message: String| SectionError { span: None, key: Some("airframe.deck".into()), message };
        let deck = self.spec.deck_path(job_dir).map_err(|e| fail(e.to_string()))?;
        let includes = self.spec.include_paths(job_dir);
        let hash = crate::nastran::read_deck_with(&deck, &includes)
            .map_err(|e| fail(format!("{}: {e}", deck.display())))?
            .content_hash;
        Ok(Some(format!("deck {hash:016x}")))
    }

    fn solver_name(&self) -> &'static str {
        self.spec.solver.name()
    }

    fn blade_passage_hz(&self) -> f64 {
        self.spec.design().blade_passage_hz()
    }

    fn prepare(&self, job_dir: &Path) -> anyhow::Result<Prepared> {
        // Modes and reduction once per run, from the cache when the deck was seen before.
        let clock = Instant::now();
        let (model, cached) = self.spec.load(job_dir, true)?;
        let note = format!(
            "airframe {}: {} modes, {} coupled modes ({} in {:.1} s)",
            model.reduction.deck.display(),
            model.reduction.modes_used(),
            model.reduction.basis.n_modes(),
            if cached { "cached reduction loaded" } else { "reduced" },
            clock.elapsed().as_secs_f64()
        );
        Ok(Prepared { evaluator: Arc::new(Reduced { model, solver: self.spec.solver }), note: Some(note) })
    }
}

impl Evaluate for Reduced {
    fn evaluate(&self, get: &Inputs<'_>, out: &mut Outputs) -> Result<(), String> {
        let point = AirframeOperatingPoint {
            forcing_n: get.get_or_default("forcing_n"),
            friction_n: get.get_or_default("friction_n"),
            rotor_speed_deviation_pct: get.get_or_default("rotor_speed_deviation_pct"),
            inertance_detuning_pct: get.get_or_default("inertance_detuning_pct"),
        };
        let r = self.model.evaluate(&point, self.solver, false).map_err(|e| e.to_string())?;
        if !r.converged {
            return Err(format!("friction solver did not converge (residual {:.3e})", r.residual));
        }
        let max = |f: fn(&StrutResult) -> f64| r.struts.iter().map(f).fold(0.0, f64::max);
        out.set("seat_accel_baseline_mps2", r.seat_accel_baseline_mps2);
        out.set("seat_accel_linear_mps2", r.seat_accel_linear_mps2);
        out.set("seat_accel_nonlinear_mps2", r.seat_accel_nonlinear_mps2);
        out.set("ratio_linear", r.ratio_linear);
        out.set("ratio_nonlinear", r.ratio_nonlinear);
        out.set("strut_elongation_ratio", r.strut_elongation_ratio);
        out.set("strut_elongation_ratio_linear", r.strut_elongation_ratio_linear);
        out.set("stroke_max_m", max(|s| s.stroke_nonlinear_m));
        out.set("inerter_force_max_n", max(|s| s.inerter_force_nonlinear_n));
        out.set("locked_inerters", r.locked_inerters as f64);
        out.set("iterations", r.iterations as f64);
        out.set("residual", r.residual);
        out.set("excitation_hz", r.excitation_hz);
        Ok(())
    }
}
