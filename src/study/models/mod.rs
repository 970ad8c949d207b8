//! The models a study can evaluate per sample, one file per model, all named in one
//! registry (`registry!` at the end of this file).
//!
//! A model says what a job may set and what it produces:
//!
//! - its **inputs** ([`InputDef`]): name (SI unit in the name), unit, axis label and
//!   default;
//! - its **outputs** ([`OutputDef`]): name, unit, axis label and whether (and where) the
//!   report shows it among the key outputs;
//! - its **section** of the job file (`[quarter]`, `[airframe]`), read into its
//!   [`StudyModel`] value;
//! - the **evaluation of one sample**: the model writes each output by name into
//!   [`Outputs`], and a declared output it leaves unset is an error of that sample.
//!
//! Adding a model: a file here with a type implementing [`StudyModel`], its `mod` line
//! and one line in the `registry!` invocation (see the README, "Adding a study model").

mod airframe;
mod quarter;

pub use airframe::AirframeStudy;
pub use quarter::QuarterStudy;

use crate::physics::response::Solver;
use std::path::Path;
use std::sync::Arc;

/// Default hub force amplitude $f_g$ of every model (N): the paper's operating point.
pub const DEFAULT_FORCING_N: f64 = crate::physics::quarter::DEFAULT_FORCING_N;
/// Default inerter Coulomb friction $f_f$ of every model (N): the paper's operating point.
pub const DEFAULT_FRICTION_N: f64 = crate::physics::quarter::DEFAULT_FRICTION_N;

/// How an input left out of a job is set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InputDefault {
    /// This value.
    Value(f64),
    /// From the model's section of the job or from other inputs, as the text says.
    Derived(&'static str),
}

/// One input a job's `[parameters]` may set.
#[derive(Debug, Clone, Copy)]
pub struct InputDef {
    /// Name in job files and in the database (SI unit in the name).
    pub name: &'static str,
    /// Unit (`""` for dimensionless).
    pub unit: &'static str,
    /// Axis label, without the unit.
    pub label: &'static str,
    /// Value when the job does not set it.
    pub default: InputDefault,
    /// How report legends write one of its values.
    pub legend: Legend,
}

/// How a report legend writes one value of an input.
#[derive(Debug, Clone, Copy)]
pub enum Legend {
    /// `symbol = value unit`, the value divided by `divisor` (`f_g = 2 kN` for 2 000 N).
    Symbol {
        /// The customary symbol (`f_g`).
        symbol: &'static str,
        /// The unit written after the scaled value (`kN`).
        unit: &'static str,
        /// What the stored value is divided by before it is written.
        divisor: f64,
    },
    /// `symbol = value unit` with the value in scientific notation (`k = 2.000e7 N/m`).
    Scientific {
        /// The customary symbol (`k`).
        symbol: &'static str,
        /// The unit (`N/m`).
        unit: &'static str,
    },
    /// `value unit` alone (`19.6 Hz`).
    Bare {
        /// The unit (`Hz`).
        unit: &'static str,
    },
    /// `name = value` (inputs without a customary symbol).
    Name,
}

impl Legend {
    /// `symbol = value unit` with the value as stored.
    pub const fn symbol(symbol: &'static str, unit: &'static str) -> Self {
        Self::Symbol { symbol, unit, divisor: 1.0 }
    }
}

/// One output a model produces per sample.
#[derive(Debug, Clone, Copy)]
pub struct OutputDef {
    /// Name in job files (`outputs = [...]`), in the database and in reports.
    pub name: &'static str,
    /// Unit (`""` for dimensionless).
    pub unit: &'static str,
    /// Axis label, without the unit.
    pub label: &'static str,
    /// `Some(rank)`: a key output, shown in the report's tables and figures in increasing
    /// rank (ranks are comparable across models).
    pub key_rank: Option<u8>,
}

/// `label (unit)`, or the label alone for a dimensionless quantity.
fn with_unit(label: &str, unit: &str) -> String {
    if unit.is_empty() { label.to_string() } else { format!("{label} ({unit})") }
}

impl InputDef {
    /// Axis label with the unit.
    pub fn axis_label(&self) -> String {
        with_unit(self.label, self.unit)
    }

    /// `value` as a report legend writes it (`f_f = 500 N`).
    pub fn legend_text(&self, value: f64) -> String {
        match self.legend {
            Legend::Symbol { symbol, unit, divisor } => format!("{symbol} = {} {unit}", value / divisor),
            Legend::Scientific { symbol, unit } => format!("{symbol} = {value:.3e} {unit}"),
            Legend::Bare { unit } => format!("{value} {unit}"),
            Legend::Name => format!("{} = {value}", self.name),
        }
    }
}

/// `name = value` for a report legend, with the symbol and unit of the input of that name
/// in any registered model (the same input name means the same quantity in every model).
pub fn legend_text(name: &str, value: f64) -> String {
    match MODELS.iter().flat_map(|m| m.inputs).find(|d| d.name == name) {
        Some(def) => def.legend_text(value),
        None => format!("{name} = {value}"),
    }
}

impl OutputDef {
    /// Axis label with the unit.
    pub fn axis_label(&self) -> String {
        with_unit(self.label, self.unit)
    }
}

/// The inputs of one sample, by name (the names of the study's plan, in its order).
#[derive(Debug, Clone, Copy)]
pub struct Inputs<'a> {
    names: &'a [String],
    values: &'a [f64],
    defs: &'static [InputDef],
}

impl Inputs<'_> {
    /// The value of `name` if the job sets it.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.names.iter().position(|n| n == name).map(|i| self.values[i])
    }

    /// The value of `name`, or its declared [`InputDefault::Value`].
    ///
    /// # Panics
    /// If `name` is not an input of the model with a value default (a programmer error
    /// of the model file, caught by its unit tests).
    #[track_caller]
    pub fn get_or_default(&self, name: &str) -> f64 {
        self.get(name).unwrap_or_else(|| match self.defs.iter().find(|d| d.name == name).map(|d| d.default) {
            Some(InputDefault::Value(v)) => v,
            _ => panic!("input `{name}` has no value default"),
        })
    }
}

/// The outputs of one sample, written by name.
#[derive(Debug, Clone)]
pub struct Outputs {
    defs: &'static [OutputDef],
    values: Vec<Option<f64>>,
    /// A name written that the model does not declare (a bug of the model file).
    undeclared: Option<&'static str>,
}

impl Outputs {
    /// Room for the outputs `defs`, none written yet.
    pub fn new(defs: &'static [OutputDef]) -> Self {
        Self { defs, values: vec![None; defs.len()], undeclared: None }
    }

    /// Write output `name`.
    pub fn set(&mut self, name: &'static str, value: f64) {
        match self.defs.iter().position(|d| d.name == name) {
            Some(i) => self.values[i] = Some(value),
            None => self.undeclared = Some(name),
        }
    }

    /// The value written for `name`, if any.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.defs.iter().position(|d| d.name == name).and_then(|i| self.values[i])
    }

    /// Check that the model wrote every output it declares and nothing else.
    pub fn check_complete(&self, model: &str) -> Result<(), String> {
        if let Some(name) = self.undeclared {
            return Err(format!("internal error (please report): model {model} wrote the undeclared output `{name}`"));
        }
        match self.defs.iter().zip(&self.values).find(|(_, v)| v.is_none()) {
            Some((d, _)) => {
                Err(format!("internal error (please report): model {model} did not produce its output `{}`", d.name))
            }
            None => Ok(()),
        }
    }
}

/// The job text a model reads its section from.
#[derive(Debug, Clone, Copy)]
pub struct JobText<'a> {
    /// Name of the job file, for errors.
    pub file: &'a str,
    /// The whole job file.
    pub text: &'a str,
    /// The `[study] solver` key (the quarter model's friction solver).
    pub study_solver: Solver,
}

/// A model's section of a job file, read.
#[derive(Debug, Clone)]
pub struct Section<T> {
    /// The model as configured (its defaults where the section is absent).
    pub model: T,
    /// The section as read, in the canonical JSON form of the study's hash; `None` when
    /// the job has no such section.
    pub canonical: Option<String>,
}

/// Where and why a section could not be read (the job reader adds the file).
#[derive(Debug, Clone)]
pub struct SectionError {
    /// Byte span of the problem in the job text, if known.
    pub span: Option<std::ops::Range<usize>>,
    /// Dotted key of the problem, if known (else the reader finds it from the span).
    pub key: Option<String>,
    /// What is wrong.
    pub message: String,
}

/// A model ready to evaluate samples, with what the command line may tell its user.
pub struct Prepared {
    /// The evaluator.
    pub evaluator: Arc<dyn Evaluate>,
    /// One line on the preparation (for example the reduction of a deck), if any.
    pub note: Option<String>,
}

/// The evaluation of one sample by a prepared model.
pub trait Evaluate: Send + Sync + std::fmt::Debug {
    /// Write every declared output of the sample `inputs` into `outputs`, or say why the
    /// sample failed.
    fn evaluate(&self, inputs: &Inputs<'_>, outputs: &mut Outputs) -> Result<(), String>;
}

/// One kind of study model, configured by its section of a job file.
pub trait StudyModel: Sized + Clone + PartialEq + std::fmt::Debug {
    /// `model = "…"` in `[study]`, and the name of its section.
    const NAME: &'static str;
    /// The inputs a job may set, in the order error messages list them.
    const INPUTS: &'static [InputDef];
    /// The outputs of one sample, in the order they are stored by default.
    const OUTPUTS: &'static [OutputDef];

    /// Read the model's section (and anything else of the job it needs).
    fn read(job: &JobText<'_>) -> Result<Section<Self>, SectionError>;

    /// Check a set of inputs given together (for inputs that set the same quantity).
    fn check_input_set(_names: &[&str]) -> Result<(), String> {
        Ok(())
    }

    /// What the results depend on beyond the job text (the content of a deck it names),
    /// as a short string folded into the study's hash; `None`: nothing.
    fn external_identity(&self, _job_dir: &Path) -> Result<Option<String>, SectionError> {
        Ok(None)
    }

    /// Name of the friction solver the samples use, as stored with the study.
    fn solver_name(&self) -> &'static str;

    /// Nominal N/rev of the model (Hz).
    fn blade_passage_hz(&self) -> f64;

    /// The nominal model, for the comparison of two studies; `None` if not meaningful.
    fn nominal_description(&self) -> Option<String> {
        None
    }

    /// Make the model ready to evaluate samples; paths of the job resolve against
    /// `job_dir`. This is where one-time work (a deck's reduction) happens.
    fn prepare(&self, job_dir: &Path) -> anyhow::Result<Prepared>;
}

/// What the job reader and the reports need of a model, without its type.
#[derive(Debug, Clone, Copy)]
pub struct ModelInfo {
    /// [`StudyModel::NAME`].
    pub name: &'static str,
    /// [`StudyModel::INPUTS`].
    pub inputs: &'static [InputDef],
    /// [`StudyModel::OUTPUTS`].
    pub outputs: &'static [OutputDef],
    check_input_set: fn(&[&str]) -> Result<(), String>,
}

impl ModelInfo {
    const fn of<M: StudyModel>() -> Self {
        Self { name: M::NAME, inputs: M::INPUTS, outputs: M::OUTPUTS, check_input_set: M::check_input_set }
    }

    /// Is `name` an input of this model?
    pub fn check_input_name(&self, name: &str) -> Result<(), String> {
        if self.inputs.iter().any(|d| d.name == name) {
            Ok(())
        } else {
            let known: Vec<&str> = self.inputs.iter().map(|d| d.name).collect();
            Err(format!("unknown input `{name}` for model {}; known: {}", self.name, known.join(", ")))
        }
    }

    /// Do these inputs fit together?
    pub fn check_input_set(&self, names: &[&str]) -> Result<(), String> {
        (self.check_input_set)(names)
    }

    /// The key outputs, in report order.
    pub fn key_outputs(&self) -> Vec<&'static str> {
        let mut key: Vec<&OutputDef> = self.outputs.iter().filter(|o| o.key_rank.is_some()).collect();
        key.sort_by_key(|o| o.key_rank);
        key.into_iter().map(|o| o.name).collect()
    }

    /// Axis label of input or output `name` (with its unit); the name itself, spaced, if
    /// the model has no such quantity.
    pub fn axis_label(&self, name: &str) -> String {
        if let Some(d) = self.inputs.iter().find(|d| d.name == name) {
            return d.axis_label();
        }
        match self.outputs.iter().find(|d| d.name == name) {
            Some(d) => d.axis_label(),
            None => name.replace('_', " "),
        }
    }

    /// The input `name`, if the model has it.
    pub fn input(&self, name: &str) -> Option<&'static InputDef> {
        self.inputs.iter().find(|d| d.name == name)
    }
}

/// Names the models and generates, from one line per model, the [`ModelSpec`] enum,
/// its dispatch and [`MODELS`].
macro_rules! registry {
    ($($(#[$doc:meta])* $variant:ident($model:ty),)*) => {
        /// The model of a study as its job configures it.
        // One per job: the size of the largest variant costs nothing.
        #[allow(clippy::large_enum_variant)]
        #[derive(Debug, Clone, PartialEq)]
        pub enum ModelSpec {
            $($(#[$doc])* $variant($model),)*
        }

        /// Every model, in registry order.
        pub const MODELS: &[ModelInfo] = &[$(ModelInfo::of::<$model>(),)*];

        impl ModelSpec {
            /// Read the section of `model` from the job, and every model's section in its
            /// canonical form (registry order), for the hash.
            pub fn read(
                model: &str,
                job: &JobText<'_>,
            ) -> Result<(Option<ModelSpec>, Vec<(&'static str, Option<String>)>), SectionError> {
                let mut chosen = None;
                let mut canonical = Vec::new();
                $(
                    let section = <$model as StudyModel>::read(job)?;
                    if model == <$model as StudyModel>::NAME {
                        chosen = Some(ModelSpec::$variant(section.model));
                    }
                    canonical.push((<$model as StudyModel>::NAME, section.canonical));
                )*
                Ok((chosen, canonical))
            }

            /// Name, inputs and outputs of the model.
            pub fn info(&self) -> &'static ModelInfo {
                match self {
                    $(ModelSpec::$variant(_) => info(<$model as StudyModel>::NAME).expect("registered"),)*
                }
            }

            /// [`StudyModel::external_identity`].
            pub fn external_identity(&self, job_dir: &Path) -> Result<Option<String>, SectionError> {
                match self { $(ModelSpec::$variant(m) => m.external_identity(job_dir),)* }
            }

            /// [`StudyModel::solver_name`].
            pub fn solver_name(&self) -> &'static str {
                match self { $(ModelSpec::$variant(m) => m.solver_name(),)* }
            }

            /// [`StudyModel::blade_passage_hz`].
            pub fn blade_passage_hz(&self) -> f64 {
                match self { $(ModelSpec::$variant(m) => m.blade_passage_hz(),)* }
            }

            /// [`StudyModel::nominal_description`].
            pub fn nominal_description(&self) -> Option<String> {
                match self { $(ModelSpec::$variant(m) => m.nominal_description(),)* }
            }

            /// [`StudyModel::prepare`].
            pub fn prepare(&self, job_dir: &Path) -> anyhow::Result<Prepared> {
                match self { $(ModelSpec::$variant(m) => m.prepare(job_dir),)* }
            }
        }
    };
}

registry! {
    /// The quarter-helicopter model (paper §3.1), `[quarter]` section.
    Quarter(QuarterStudy),
    /// The detailed NASTRAN airframe model (paper §3.2), `[airframe]` section.
    Airframe(AirframeStudy),
}

/// The registered model called `name`.
pub fn info(name: &str) -> Option<&'static ModelInfo> {
    MODELS.iter().find(|m| m.name == name)
}

/// A model ready to evaluate samples whose inputs come in `input_names` order, keeping
/// the outputs `kept`.
#[derive(Debug, Clone)]
pub struct SampleModel {
    info: &'static ModelInfo,
    evaluator: Arc<dyn Evaluate>,
    input_names: Vec<String>,
    kept: Vec<&'static str>,
}

impl SampleModel {
    /// Bundle a prepared model of `spec` with a study's input order and kept outputs.
    ///
    /// # Panics
    /// If a kept output is not an output of the model (the job reader and `nrev run` check them).
    #[track_caller]
    pub fn new(spec: &ModelSpec, evaluator: Arc<dyn Evaluate>, input_names: &[String], kept: &[String]) -> Self {
        let info = spec.info();
        let kept = kept
            .iter()
            .map(|o| info.outputs.iter().find(|d| d.name == o).expect("outputs are checked when the job is read").name)
            .collect();
        Self { info, evaluator, input_names: input_names.to_vec(), kept }
    }

    /// Evaluate one sample: the kept outputs, or a message saying why it failed.
    pub fn evaluate(&self, inputs: &[f64]) -> Result<Vec<f64>, String> {
        let view = Inputs { names: &self.input_names, values: inputs, defs: self.info.inputs };
        let mut outputs = Outputs::new(self.info.outputs);
        self.evaluator.evaluate(&view, &mut outputs)?;
        outputs.check_complete(self.info.name)?;
        let kept: Vec<f64> = self.kept.iter().map(|&name| outputs.get(name).expect("checked complete")).collect();
        if let Some(i) = kept.iter().position(|v| !v.is_finite()) {
            return Err(format!("non-finite output {} = {}", self.kept[i], kept[i]));
        }
        Ok(kept)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The legends reports wrote before the inputs carried them, pinned.
    #[test]
    fn legends_are_written_as_before() {
        for (name, value, text) in [
            ("friction_n", 500.0, "f_f = 500 N"),
            ("forcing_n", 2000.0, "f_g = 2 kN"),
            ("rotor_speed_deviation_pct", -1.5, "ΔΩ = -1.5 %"),
            ("excitation_hz", 19.6, "19.6 Hz"),
            ("inertance_detuning_pct", 5.0, "Δb = 5 %"),
            ("inertance_kg", 6332.5, "b = 6332.5 kg"),
            ("strut_stiffness_n_per_m", 2.0e7, "k = 2.000e7 N/m"),
            ("gearbox_mass_kg", 1200.0, "gearbox_mass_kg = 1200"),
            ("not_an_input", 1.0, "not_an_input = 1"),
        ] {
            assert_eq!(legend_text(name, value), text);
        }
    }

    /// An input name shared by several models writes the same legend in each.
    #[test]
    fn shared_input_names_share_their_legend() {
        for a in MODELS {
            for b in MODELS {
                for da in a.inputs {
                    if let Some(db) = b.inputs.iter().find(|d| d.name == da.name) {
                        assert_eq!(da.legend_text(1234.5), db.legend_text(1234.5), "{}", da.name);
                        assert_eq!((da.unit, da.label), (db.unit, db.label), "{}", da.name);
                    }
                }
            }
        }
    }

    #[test]
    fn names_are_unique_and_defaults_defined_once() {
        for m in MODELS {
            let mut names: Vec<&str> = m.inputs.iter().map(|d| d.name).collect();
            names.sort();
            names.dedup();
            assert_eq!(names.len(), m.inputs.len(), "{}: duplicate input", m.name);
            let mut names: Vec<&str> = m.outputs.iter().map(|d| d.name).collect();
            names.sort();
            names.dedup();
            assert_eq!(names.len(), m.outputs.len(), "{}: duplicate output", m.name);
            assert!(m.outputs.iter().all(|o| !o.label.is_empty()), "{}: an output without label", m.name);
            // A model with a hub force or a friction input uses the one default.
            for (name, expected) in [("forcing_n", DEFAULT_FORCING_N), ("friction_n", DEFAULT_FRICTION_N)] {
                if let Some(d) = m.input(name) {
                    assert_eq!(d.default, InputDefault::Value(expected), "{}: {name}", m.name);
                }
            }
        }
        for (name, n_inputs) in [("quarter", 9), ("airframe", 4)] {
            let m = info(name).unwrap_or_else(|| panic!("{name} is registered"));
            assert_eq!(m.inputs.len(), n_inputs, "{name}");
            assert_eq!(m.input("forcing_n").map(|d| d.default), Some(InputDefault::Value(DEFAULT_FORCING_N)));
            assert_eq!(m.input("friction_n").map(|d| d.default), Some(InputDefault::Value(DEFAULT_FRICTION_N)));
        }
    }

    #[test]
    fn a_declared_output_left_unset_is_an_error() {
        static DEFS: [OutputDef; 2] = [
            OutputDef { name: "a", unit: "", label: "A", key_rank: None },
            OutputDef { name: "b", unit: "", label: "B", key_rank: None },
        ];
        let mut out = Outputs::new(&DEFS);
        out.set("a", 1.0);
        let err = out.check_complete("m").unwrap_err();
        assert!(err.contains("did not produce its output `b`"), "{err}");
        out.set("b", 2.0);
        assert!(out.check_complete("m").is_ok());
        out.set("c", 3.0);
        assert!(out.check_complete("m").unwrap_err().contains("undeclared output `c`"));
    }

    #[test]
    fn key_outputs_and_labels_come_from_the_definitions() {
        let quarter = info("quarter").unwrap();
        assert_eq!(
            quarter.key_outputs(),
            ["ratio_h1", "ratio_peak", "linear_ratio", "strut_elongation_ratio", "accel_h1_mps2"]
        );
        let airframe = info("airframe").unwrap();
        assert_eq!(
            airframe.key_outputs(),
            [
                "ratio_nonlinear",
                "ratio_linear",
                "strut_elongation_ratio",
                "seat_accel_nonlinear_mps2",
                "seat_accel_baseline_mps2"
            ]
        );
        assert_eq!(quarter.axis_label("friction_n"), "Friction f_f (N)");
        assert_eq!(quarter.axis_label("accel_h1_mps2"), "Airframe accel. 1st harmonic (m/s²)");
        assert_eq!(quarter.axis_label("ratio_h1"), "Airframe accel. 1st harmonic / baseline");
        assert_eq!(airframe.axis_label("excitation_hz"), "Excitation frequency (Hz)");
        assert_eq!(quarter.axis_label("no_such_thing"), "no such thing");
    }
}
