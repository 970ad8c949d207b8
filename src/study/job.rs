//! Job files: the TOML description of a study, parsed as written ("raw") and checked
//! into a [`StudySpec`] with every error located by file, line and key. Each model reads
//! its own section (`[quarter]`, `[airframe]`; [`super::models`]).
//!
//! ```toml
//! [study]
//! name = "paper_fig13"        # identifies the study in the database
//! model = "quarter"           # the model evaluated per sample
//! solver = "exact"            # exact | equivalent
//! design = "factorial"        # factorial | monte_carlo | latin_hypercube | sobol | saltelli
//! seed = 13                   # all randomness derives from it
//! samples = 1000              # per grid cell, for the sampling designs
//! outputs = ["ratio_h1"]      # optional: outputs to keep (default: all)
//!
//! [quarter]                   # optional: nominal helicopter (default: Table 1)
//! strut_stiffness_n_per_m = 100e6
//!
//! [parameters]                # one entry per varied or fixed model input
//! friction_n = 500.0                                          # fixed
//! forcing_n = { grid = [2000, 5000, 10000] }                  # crossed (factorial)
//! excitation_hz = { linspace = [19.0, 21.0, 41] }             # crossed, evenly spaced
//! rotor_speed_deviation_pct = { distribution = "normal", mean = 0.0, std = 1.0 }
//!
//! [report]                    # read by `nrev report`; does not change results
//! thresholds = { ratio_h1 = [0.5, 1.0] }
//! group_by = ["forcing_n"]
//! ```
//!
//! Distributions: `uniform {low, high}`, `normal {mean, std}`,
//! `truncated_normal {mean, std, low, high}`, `lognormal {mu, sigma}` (of $\ln x$),
//! `triangular {low, mode, high}`. Unknown keys anywhere are errors.
//!
//! The study's identity in a database is [`StudySpec::spec_hash`], the SHA-256 of a
//! canonical JSON form of everything that affects results: the `[study]` table, each
//! model's section (`null` where the quarter or airframe section is absent; a later
//! model's absent section is left out, so registering a model changes no existing hash),
//! the `[parameters]`, and what a model depends on outside the job (the airframe deck).

use super::distribution::Distribution;
use super::models::{self, JobText, ModelInfo, ModelSpec, SectionError};
use crate::physics::response::Solver;
use serde::de::{self, MapAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::fmt;
use std::path::Path;
use toml::Spanned;

/// A job file problem, located in the file.
#[derive(Debug, thiserror::Error)]
#[error("{file}:{line}: {key}: {message}")]
pub struct SpecError {
    /// The job file.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// Dotted key path (`parameters.friction_n`).
    pub key: String,
    /// What is wrong.
    pub message: String,
}

/// Sampling design of a study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Design {
    /// Every combination of the grid values; no distributions.
    Factorial,
    /// Independent pseudo-random samples (ChaCha8, seeded per sample).
    MonteCarlo,
    /// Latin hypercube: one sample in each of `samples` equal-probability strata per input.
    LatinHypercube,
    /// Owen-scrambled Sobol sequence (sobol_burley).
    Sobol,
    /// Saltelli's scheme for Sobol sensitivity indices: `samples` base points, each
    /// evaluated as $A$, $B$ and $A_B^{(i)}$ for every random input $i$ ($d + 2$ samples).
    Saltelli,
}

impl Design {
    /// Name as written in job files.
    pub fn name(self) -> &'static str {
        match self {
            Design::Factorial => "factorial",
            Design::MonteCarlo => "monte_carlo",
            Design::LatinHypercube => "latin_hypercube",
            Design::Sobol => "sobol",
            Design::Saltelli => "saltelli",
        }
    }
}

/// The name of a registered model, as `[study] model` gives it (read like an enum
/// variant, so a wrong name lists the registered ones).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(transparent)]
struct ModelName(&'static str);

impl<'de> Deserialize<'de> for ModelName {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct NameVisitor;
        impl<'de> Visitor<'de> for NameVisitor {
            type Value = ModelName;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a model name")
            }
            fn visit_enum<A: de::EnumAccess<'de>>(self, data: A) -> Result<ModelName, A::Error> {
                use de::VariantAccess;
                let (name, variant): (String, _) = data.variant()?;
                variant.unit_variant()?;
                match models::info(&name) {
                    Some(m) => Ok(ModelName(m.name)),
                    None => Err(de::Error::unknown_variant(&name, model_names())),
                }
            }
        }
        deserializer.deserialize_enum("ModelName", model_names(), NameVisitor)
    }
}

/// Names of the registered models.
fn model_names() -> &'static [&'static str] {
    static NAMES: std::sync::LazyLock<Vec<&'static str>> =
        std::sync::LazyLock::new(|| models::MODELS.iter().map(|m| m.name).collect());
    &NAMES
}

/// The top-level tables of a job: `study`, every model's section, `parameters`, `report`.
fn top_level_keys() -> &'static [&'static str] {
    static KEYS: std::sync::LazyLock<Vec<&'static str>> = std::sync::LazyLock::new(|| {
        let mut keys = vec!["study"];
        keys.extend(models::MODELS.iter().map(|m| m.name));
        keys.extend(["parameters", "report"]);
        keys
    });
    &KEYS
}

/// A model's name and its section's canonical JSON (`None`: absent).
type CanonicalSection = (&'static str, Option<String>);

/// Models whose absent section is written as `null` in the canonical form of the hash:
/// those registered before the registry existed. Never extend this list.
const NULL_WHEN_ABSENT: [&str; 2] = ["quarter", "airframe"];

/// The job as written, but for the models' sections (each model reads its own) and
/// unknown top-level keys (checked against [`top_level_keys`]).
#[derive(Debug, Deserialize)]
struct RawJob {
    study: RawStudy,
    #[serde(default)]
    parameters: BTreeMap<String, Spanned<RawParameter>>,
    #[serde(default)]
    report: Option<ReportSection>,
}

#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawStudy {
    name: Spanned<String>,
    #[serde(default)]
    description: Option<String>,
    model: ModelName,
    #[serde(default = "default_solver")]
    solver: Solver,
    design: Design,
    seed: u64,
    #[serde(default)]
    samples: Option<Spanned<u64>>,
    #[serde(default)]
    outputs: Option<Spanned<Vec<String>>>,
}

fn default_solver() -> Solver {
    Solver::Exact
}

/// The `[report]` section: thresholds and grouping used by `nrev report`.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ReportSection {
    /// Exceedance thresholds per output.
    #[serde(default)]
    pub thresholds: BTreeMap<String, Vec<f64>>,
    /// Inputs to group statistics by.
    #[serde(default)]
    pub group_by: Vec<String>,
}

/// A parameter entry as written: a bare number or a table.
#[derive(Debug, Serialize)]
#[serde(untagged)]
enum RawParameter {
    Number(f64),
    Table(RawParameterTable),
}

#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawParameterTable {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    value: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    grid: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    linspace: Option<(f64, f64, u64)>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    distribution: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    low: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    high: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    mean: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    std: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    mode: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    mu: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    sigma: Option<f64>,
}

// A hand-written visitor so that errors inside a table (an unknown key, a string for a
// number) keep serde's precise message instead of "did not match any variant".
impl<'de> Deserialize<'de> for RawParameter {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct ParameterVisitor;
        impl<'de> Visitor<'de> for ParameterVisitor {
            type Value = RawParameter;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number or a table such as { grid = [...] } or { distribution = \"normal\", ... }")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawParameter, E> {
                Ok(RawParameter::Number(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawParameter, E> {
                Ok(RawParameter::Number(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<RawParameter, E> {
                Ok(RawParameter::Number(v as f64))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<RawParameter, A::Error> {
                RawParameterTable::deserialize(de::value::MapAccessDeserializer::new(map)).map(RawParameter::Table)
            }
        }
        deserializer.deserialize_any(ParameterVisitor)
    }
}

/// How one model input is set.
#[derive(Debug, Clone, PartialEq)]
pub enum Parameter {
    /// The same value in every sample.
    Fixed(f64),
    /// Values crossed with every other grid (full factorial).
    Grid(Vec<f64>),
    /// Drawn from a distribution by the sampling design.
    Random(Distribution),
}

/// A checked job.
#[derive(Debug, Clone, PartialEq)]
pub struct StudySpec {
    /// Study name.
    pub name: String,
    /// Free text.
    pub description: Option<String>,
    /// Model evaluated per sample, as its section configures it.
    pub model: ModelSpec,
    /// Sampling design.
    pub design: Design,
    /// Study seed.
    pub seed: u64,
    /// Samples per grid cell for sampling designs (1 for factorial).
    pub samples_per_cell: u64,
    /// Folder of the job file (relative paths in the job resolve against it).
    pub job_dir: std::path::PathBuf,
    /// Inputs by name (sorted), each fixed, gridded or random.
    pub parameters: BTreeMap<String, Parameter>,
    /// Outputs kept, in order.
    pub outputs: Vec<String>,
    /// The `[report]` section.
    pub report: ReportSection,
    /// SHA-256 of the canonical form of everything that affects results.
    pub spec_hash: String,
    /// The job file as written.
    pub source_text: String,
}

impl StudySpec {
    /// Name of the friction solver the samples use, as stored.
    pub fn solver_name(&self) -> &'static str {
        self.model.solver_name()
    }

    /// Nominal N/rev of the model, Hz.
    pub fn blade_passage_hz(&self) -> f64 {
        self.model.blade_passage_hz()
    }

    /// Name, inputs and outputs of the model.
    pub fn model_info(&self) -> &'static ModelInfo {
        self.model.info()
    }
}

/// Read and check a job file.
pub fn load(path: &Path) -> Result<StudySpec, SpecError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| SpecError {
        file: file.clone(),
        line: 0,
        key: String::new(),
        message: format!("cannot read: {e}"),
    })?;
    let mut spec = parse(&file, &text)?;
    // What the results depend on outside the job (a deck): an edited deck is a new study.
    let extra = spec.model.external_identity(&spec.job_dir).map_err(|e| section_error(&file, &text, e))?;
    if let Some(extra) = extra {
        let combined = format!("{}|{extra}", spec.spec_hash);
        spec.spec_hash = sha256_hex(&combined);
    }
    Ok(spec)
}

/// A study name becomes a folder name (`reports/<study>`, `slurm/<study>`) and a
/// command-line word: it must be non-empty, without whitespace, control characters or
/// path separators, must not start with `-` and must not be `.` or `..`. Any other
/// character is allowed (the Slurm scripts quote it).
pub fn check_study_name(name: &str) -> Result<(), String> {
    let bad = name.chars().enumerate().find(|(_, c)| c.is_whitespace() || c.is_control() || matches!(c, '/' | '\\'));
    if let Some((i, c)) = bad {
        let what = match c {
            '/' | '\\' => "a path separator",
            c if c.is_whitespace() => "whitespace",
            _ => "a control character",
        };
        return Err(format!(
            "`{}` has {what} ({c:?}) at character {}; a study name becomes a folder name",
            name.escape_debug(),
            i + 1
        ));
    }
    if name.is_empty() || name == "." || name == ".." {
        return Err(format!("`{name}` is not a name; give a non-empty name such as `fig13_friction`"));
    }
    if name.starts_with('-') {
        return Err(format!("`{name}` starts with `-`, which commands would read as an option"));
    }
    Ok(())
}

fn sha256_hex(text: &str) -> String {
    Sha256::digest(text.as_bytes()).iter().map(|b| format!("{b:02x}")).collect()
}

/// A section problem located in the job file.
fn section_error(file: &str, text: &str, e: SectionError) -> SpecError {
    let line = e.span.as_ref().map(|s| line_of(text, s.start)).unwrap_or(0);
    let key = e.key.unwrap_or_else(|| key_at(text, e.span.clone()));
    SpecError { file: file.to_string(), line, key, message: e.message }
}

/// Top-level keys that are neither `study`, `parameters`, `report` nor a model's section.
fn check_top_level_keys(text: &str) -> Result<(), SectionError> {
    let table = toml::de::DeTable::parse(text).map_err(|e| SectionError {
        span: e.span(),
        key: None,
        message: e.message().to_string(),
    })?;
    let allowed = top_level_keys();
    let unknown =
        table.get_ref().keys().filter(|k| !allowed.contains(&k.get_ref().as_ref())).min_by_key(|k| k.span().start);
    match unknown {
        Some(key) => Err(SectionError {
            span: Some(key.span()),
            key: None,
            message: <de::value::Error as de::Error>::unknown_field(key.get_ref(), allowed).to_string(),
        }),
        None => Ok(()),
    }
}

/// The raw job and every model's section, or the first problem in the file: the reads
/// are separate passes, so of their errors the one earliest in the file is reported (as
/// one pass over the document would).
fn read_raw(file: &str, text: &str) -> Result<(RawJob, ModelSpec, Vec<CanonicalSection>), SpecError> {
    let raw = toml::from_str::<RawJob>(text).map_err(|e| SectionError {
        span: e.span(),
        key: None,
        message: e.message().to_string(),
    });
    let keys = check_top_level_keys(text);
    let solver = raw.as_ref().map(|r| r.study.solver).unwrap_or(Solver::Exact);
    let model = raw.as_ref().map(|r| r.study.model.0).unwrap_or_default();
    let sections = ModelSpec::read(model, &JobText { file, text, study_solver: solver });
    let mut errors: Vec<SectionError> = Vec::new();
    let (raw, sections) = match (raw, keys, sections) {
        (Ok(raw), Ok(()), Ok(sections)) => (raw, sections),
        (raw, keys, sections) => {
            errors.extend(raw.err());
            errors.extend(keys.err());
            errors.extend(sections.err());
            let first = errors
                .into_iter()
                .min_by_key(|e| e.span.as_ref().map_or(usize::MAX, |s| s.start))
                .expect("one of the reads failed");
            return Err(section_error(file, text, first));
        }
    };
    let (chosen, canonical) = sections;
    let chosen = chosen.ok_or_else(|| SpecError {
        file: file.to_string(),
        line: 0,
        key: "study.model".into(),
        message: format!("internal error (please report): model `{model}` read no section"),
    })?;
    Ok((raw, chosen, canonical))
}

/// The canonical JSON form of a job that its hash is taken of: the `[study]` table, the
/// models' sections, the `[parameters]` (not the `[report]`, which changes no result).
fn canonical_form(raw: &RawJob, sections: &[CanonicalSection]) -> Result<String, serde_json::Error> {
    let mut out = format!("{{\"study\":{}", serde_json::to_string(&raw.study)?);
    for (name, section) in sections {
        match section {
            Some(json) => out.push_str(&format!(",{}:{json}", serde_json::to_string(name)?)),
            None if NULL_WHEN_ABSENT.contains(name) => out.push_str(&format!(",{}:null", serde_json::to_string(name)?)),
            None => {}
        }
    }
    out.push_str(&format!(",\"parameters\":{}}}", serde_json::to_string(&raw.parameters)?));
    Ok(out)
}

/// Check job text; `file` names it in errors.
pub fn parse(file: &str, text: &str) -> Result<StudySpec, SpecError> {
    let at = |span: std::ops::Range<usize>, key: &str, message: String| SpecError {
        file: file.to_string(),
        line: line_of(text, span.start),
        key: key.to_string(),
        message,
    };
    let (raw, model, sections) = read_raw(file, text)?;
    let info = model.info();
    let name = raw.study.name.get_ref().trim().to_string();
    check_study_name(&name).map_err(|m| at(raw.study.name.span(), "study.name", m))?;
    let mut parameters = BTreeMap::new();
    for (key, spanned) in &raw.parameters {
        let path = format!("parameters.{key}");
        info.check_input_name(key).map_err(|m| at(spanned.span(), &path, m))?;
        let parameter = interpret(spanned.get_ref()).map_err(|m| at(spanned.span(), &path, m))?;
        parameters.insert(key.clone(), parameter);
    }
    let names: Vec<&str> = parameters.keys().map(String::as_str).collect();
    info.check_input_set(&names).map_err(|m| at(0..0, "parameters", m))?;
    let has_random = parameters.values().any(|p| matches!(p, Parameter::Random(_)));
    let samples_per_cell = match (raw.study.design, &raw.study.samples) {
        (Design::Factorial, Some(s)) => {
            return Err(at(
                s.span(),
                "study.samples",
                "factorial designs take every grid combination once; remove `samples`".into(),
            ));
        }
        (Design::Factorial, None) if has_random => {
            let (key, p) = raw
                .parameters
                .iter()
                .find(|(k, _)| matches!(parameters[*k], Parameter::Random(_)))
                .expect("has_random");
            return Err(at(
                p.span(),
                &format!("parameters.{key}"),
                "a distribution needs a sampling design (monte_carlo, latin_hypercube, sobol or saltelli)".into(),
            ));
        }
        (Design::Factorial, None) => 1,
        (design, None) => {
            return Err(at(
                raw.study.name.span(),
                "study.samples",
                format!("design {} needs `samples`", design.name()),
            ));
        }
        (_, Some(s)) if *s.get_ref() == 0 => return Err(at(s.span(), "study.samples", "must be at least 1".into())),
        (_, Some(_)) if !has_random => {
            return Err(at(0..0, "parameters", "a sampling design needs at least one distribution parameter".into()));
        }
        (_, Some(s)) => *s.get_ref(),
    };
    let all_outputs: Vec<&str> = info.outputs.iter().map(|o| o.name).collect();
    let outputs = match &raw.study.outputs {
        None => all_outputs.iter().map(|s| s.to_string()).collect(),
        Some(list) => {
            for name in list.get_ref() {
                if !all_outputs.contains(&name.as_str()) {
                    return Err(at(
                        list.span(),
                        "study.outputs",
                        format!("unknown output `{name}`; known: {}", all_outputs.join(", ")),
                    ));
                }
            }
            list.get_ref().clone()
        }
    };
    let report = raw.report.clone().unwrap_or_default();
    let canonical = canonical_form(&raw, &sections).map_err(|e| at(0..0, "", format!("internal: {e}")))?;
    let spec_hash = sha256_hex(&canonical);
    Ok(StudySpec {
        name,
        description: raw.study.description,
        model,
        design: raw.study.design,
        seed: raw.study.seed,
        samples_per_cell,
        job_dir: std::path::Path::new(file).parent().map(std::path::Path::to_path_buf).unwrap_or_default(),
        parameters,
        outputs,
        report,
        spec_hash,
        source_text: text.to_string(),
    })
}

fn interpret(raw: &RawParameter) -> Result<Parameter, String> {
    let table = match raw {
        RawParameter::Number(v) => return finite(*v, "value").map(Parameter::Fixed),
        RawParameter::Table(t) => t,
    };
    let forms = [table.value.is_some(), table.grid.is_some(), table.linspace.is_some(), table.distribution.is_some()];
    if forms.iter().filter(|&&f| f).count() != 1 {
        return Err("give exactly one of `value`, `grid`, `linspace` or `distribution`".into());
    }
    let dist_keys = [table.low, table.high, table.mean, table.std, table.mode, table.mu, table.sigma];
    if table.distribution.is_none() && dist_keys.iter().any(Option::is_some) {
        return Err("low/high/mean/std/mode/mu/sigma belong to a `distribution`".into());
    }
    if let Some(v) = table.value {
        return finite(v, "value").map(Parameter::Fixed);
    }
    if let Some(values) = &table.grid {
        if values.is_empty() {
            return Err("grid must not be empty".into());
        }
        for &v in values {
            finite(v, "grid value")?;
        }
        return Ok(Parameter::Grid(values.clone()));
    }
    if let Some((lo, hi, n)) = table.linspace {
        finite(lo, "linspace start")?;
        finite(hi, "linspace end")?;
        if !(2..=MAX_LINSPACE).contains(&n) {
            return Err(format!("linspace = [start, end, n] needs 2 <= n <= {MAX_LINSPACE}, got {n}"));
        }
        let values = (0..n).map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64).collect();
        return Ok(Parameter::Grid(values));
    }
    let name = table.distribution.as_deref().unwrap_or_default();
    let need = |v: Option<f64>, key: &str| v.ok_or_else(|| format!("distribution {name} needs `{key}`"));
    let unexpected = |allowed: &[&str]| -> Result<(), String> {
        let given = [
            ("low", table.low),
            ("high", table.high),
            ("mean", table.mean),
            ("std", table.std),
            ("mode", table.mode),
            ("mu", table.mu),
            ("sigma", table.sigma),
        ];
        match given.iter().find(|(k, v)| v.is_some() && !allowed.contains(k)) {
            Some((k, _)) => Err(format!("distribution {name} does not take `{k}` (it takes {})", allowed.join(", "))),
            None => Ok(()),
        }
    };
    let dist = match name {
        "uniform" => {
            unexpected(&["low", "high"])?;
            Distribution::uniform(need(table.low, "low")?, need(table.high, "high")?)
        }
        "normal" => {
            unexpected(&["mean", "std"])?;
            Distribution::normal(need(table.mean, "mean")?, need(table.std, "std")?)
        }
        "truncated_normal" => {
            unexpected(&["mean", "std", "low", "high"])?;
            Distribution::truncated_normal(
                need(table.mean, "mean")?,
                need(table.std, "std")?,
                need(table.low, "low")?,
                need(table.high, "high")?,
            )
        }
        "lognormal" => {
            unexpected(&["mu", "sigma"])?;
            Distribution::lognormal(need(table.mu, "mu")?, need(table.sigma, "sigma")?)
        }
        "triangular" => {
            unexpected(&["low", "mode", "high"])?;
            Distribution::triangular(need(table.low, "low")?, need(table.mode, "mode")?, need(table.high, "high")?)
        }
        other => {
            Err(format!("unknown distribution `{other}` (uniform, normal, truncated_normal, lognormal, triangular)"))
        }
    }?;
    Ok(Parameter::Random(dist))
}

/// Points a `linspace` may have.
const MAX_LINSPACE: u64 = 1_000_000;

fn finite(v: f64, what: &str) -> Result<f64, String> {
    if v.is_finite() { Ok(v) } else { Err(format!("{what} must be finite, got {v}")) }
}

/// 1-based line of a byte offset.
fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].bytes().filter(|&b| b == b'\n').count() + 1
}

/// Best-effort dotted key of the table a parse error sits in (the nearest `[header]`
/// above it, plus the key on the error's line).
fn key_at(text: &str, span: Option<std::ops::Range<usize>>) -> String {
    let Some(span) = span else { return String::new() };
    let before = &text[..span.start.min(text.len())];
    let header = before
        .lines()
        .rev()
        .find_map(|l| l.trim().strip_prefix('[').and_then(|r| r.split(']').next()).map(str::trim))
        .unwrap_or("");
    let line_start = before.rfind('\n').map(|i| i + 1).unwrap_or(0);
    let line = text[line_start..].lines().next().unwrap_or("");
    let key = line.split('=').next().map(str::trim).filter(|k| !k.starts_with('[') && !k.is_empty());
    match (header, key) {
        ("", Some(k)) => k.to_string(),
        (h, Some(k)) => format!("{h}.{k}"),
        (h, None) => h.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::quarter::QuarterModel;
    use proptest::prelude::*;

    const JOB: &str = "[study]\nname = \"t\"\nmodel = \"quarter\"\ndesign = \"monte_carlo\"\nsamples = 10\nseed = 1\n\
                       [parameters]\nfriction_n = { distribution = \"normal\", mean = 500.0, std = 50.0 }\n\
                       forcing_n = { grid = [5000.0, 10000.0] }\n[report]\ngroup_by = [\"forcing_n\"]\n";

    #[test]
    fn reads_a_job_and_hashes_what_matters() {
        let spec = parse("job.toml", JOB).unwrap();
        assert_eq!(spec.samples_per_cell, 10);
        assert_eq!(spec.outputs.len(), models::info("quarter").unwrap().outputs.len());
        assert!(matches!(spec.parameters["forcing_n"], Parameter::Grid(ref v) if v.len() == 2));
        let cosmetic = parse("job.toml", &JOB.replace("group_by = [\"forcing_n\"]", "group_by = []")).unwrap();
        assert_eq!(spec.spec_hash, cosmetic.spec_hash);
        let changed = parse("job.toml", &JOB.replace("std = 50.0", "std = 51.0")).unwrap();
        assert_ne!(spec.spec_hash, changed.spec_hash);
    }

    #[test]
    fn a_partial_quarter_section_keeps_table1_for_the_rest() {
        let spec = parse("j", &format!("{JOB}[quarter]\nstrut_stiffness_n_per_m = 90e6\n")).unwrap();
        let ModelSpec::Quarter(quarter) = spec.model else { panic!("{:?}", spec.model) };
        assert_eq!(quarter.nominal.strut_stiffness_n_per_m, 90e6);
        assert_eq!(quarter.nominal.gearbox_mass_kg, QuarterModel::default().gearbox_mass_kg);
        assert!(parse("j", &format!("{JOB}[quarter]\nstrut_stiffnes = 90e6\n")).is_err(), "unknown keys stay errors");
    }

    #[test]
    fn conflicting_and_misplaced_settings_are_errors() {
        let both = JOB.replace("[report]", "excitation_hz = 20.0\nrotor_speed_deviation_pct = 1.0\n[report]");
        assert!(parse("j", &both).unwrap_err().message.contains("same quantity"));
        let factorial = JOB.replace("design = \"monte_carlo\"", "design = \"factorial\"").replace("samples = 10\n", "");
        assert!(parse("j", &factorial).unwrap_err().message.contains("sampling design"));
        let stray = JOB.replace("mean = 500.0", "mean = 500.0, high = 3.0");
        assert!(parse("j", &stray).unwrap_err().message.contains("does not take `high`"));
    }

    #[test]
    fn study_names_that_cannot_be_folder_names_are_refused() {
        for (bad, says) in [
            ("a/b", "path separator ('/') at character 2"),
            ("a\\\\b", "path separator"),
            ("..", "not a name"),
            ("-rf", "starts with `-`"),
            ("a\\tb", "whitespace"),
            ("a\\u0007", "control character ('\\u{7}') at character 2"),
        ] {
            let err = parse("j", &JOB.replace("name = \"t\"", &format!("name = \"{bad}\""))).unwrap_err();
            assert_eq!((err.key.as_str(), err.line), ("study.name", 2), "{bad}");
            assert!(err.message.contains(says), "{bad}: {}", err.message);
        }
        for fine in ["fig13", "x;touch${IFS}PWNED", "$(id)", "`id`", "it's\"q\"", "ünïcode"] {
            assert!(check_study_name(fine).is_ok(), "{fine}");
        }
    }

    /// The hash is a study's identity in existing databases (`nrev run` resumes a study only
    /// when it matches): these values were computed before the model registry (issue 16)
    /// and must never change.
    #[test]
    fn spec_hashes_of_the_shipped_jobs_are_pinned() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("jobs");
        let mut got = Vec::new();
        for (file, _) in PINNED_HASHES {
            got.push((file.to_string(), load(&root.join(file)).unwrap().spec_hash));
        }
        let variants = [
            ("JOB", JOB.to_string()),
            ("JOB+quarter", format!("{JOB}[quarter]\nstrut_stiffness_n_per_m = 90e6\n")),
            (
                "JOB+solver+outputs",
                JOB.replace("seed = 1\n", "seed = 1\nsolver = \"equivalent\"\noutputs = [\"ratio_h1\", \"pole_hz\"]\n"),
            ),
            ("JOB+airframe", format!("{JOB}[airframe]\ncutoff_hz = 40.0\n")),
        ];
        for (name, text) in variants {
            got.push((name.to_string(), parse("job.toml", &text).unwrap().spec_hash));
        }
        let pinned: Vec<(String, String)> =
            PINNED_HASHES.iter().chain(PINNED_VARIANTS).map(|(a, b)| (a.to_string(), b.to_string())).collect();
        assert_eq!(got, pinned);
    }

    /// A model registered later leaves its absent section out of the canonical form, so
    /// adding one changes no existing study's hash; the quarter and airframe slots stay.
    #[test]
    fn a_later_models_absent_section_is_left_out_of_the_hash() {
        let raw: RawJob = toml::from_str(JOB).unwrap();
        let today = [("quarter", None), ("airframe", None)];
        let later = [("quarter", None), ("airframe", None), ("later", None)];
        let form = canonical_form(&raw, &today).unwrap();
        assert_eq!(form, canonical_form(&raw, &later).unwrap());
        assert!(form.contains(",\"quarter\":null,\"airframe\":null,\"parameters\":"), "{form}");
        assert_eq!(sha256_hex(&form), parse("job.toml", JOB).unwrap().spec_hash);
        let present = [("quarter", None), ("airframe", None), ("later", Some("{\"x\":1}".to_string()))];
        assert!(canonical_form(&raw, &present).unwrap().contains(",\"later\":{\"x\":1},\"parameters\":"));
    }

    const PINNED_HASHES: &[(&str, &str)] = &[
        ("paper_fig13.toml", "52699ca39670d657035043f5289910c7babfc0b7b202f3fe314f6297be548dfa"),
        ("detuning.toml", "3a541efef5fe576bd59caa4e5e73a7e80fc207e4938144bf42c8079708589fe3"),
        ("robustness_mc.toml", "25a6cd1dafc7f3f9001a8bc2082eac0331da248e3949ca2aac9e9e2e9d464b37"),
        ("robustness_sobol.toml", "5f68391f4f498762a478d642fff486567cd695e0436bccfeeba724ba00d1fe52"),
        ("airframe_robustness.toml", "be82ebeab0f3d5c408e6874f50795ce49d37eb71ec53c54f9626ffff1d83df15"),
    ];
    const PINNED_VARIANTS: &[(&str, &str)] = &[
        ("JOB", "df972dc1906defdbb9791011ddde64a8d5ce78cb12855b4d52a2a115e820d04b"),
        ("JOB+quarter", "9d9ad315d628b1c7f9a01414bd9c406dbe1aeb2a78fce4909eea167441f62a12"),
        ("JOB+solver+outputs", "9cce591a8a4446d78b519ed084d0fb483f7dc6a58d364db7296f0525a5c6ba09"),
        ("JOB+airframe", "2e82c8f957fc9fd6a4f58e80ab536fd2f043c8541e2594a30ba51f3960e53512"),
    ];

    proptest! {
        /// Mangled job files never panic the reader; errors always carry a line.
        #[test]
        fn mangled_jobs_never_panic(cut in 0usize..400, insert in "[\\[\\]={}\",.a-z0-9 \n]{0,6}") {
            let at = cut.min(JOB.len());
            let mangled = format!("{}{}{}", &JOB[..at], insert, &JOB[at..]);
            if let Err(e) = parse("m.toml", &mangled) {
                prop_assert!(e.to_string().starts_with("m.toml:"));
            }
        }
    }
}
