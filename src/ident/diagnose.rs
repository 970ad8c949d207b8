//! `nrev diagnose`: when recordings and the nominal model differ, locate the mismatch,
//! name the physics left out, fit it, and show the fit improve.
//!
//! 1. **Split** the recordings: roles from campaign.toml (`role = "fit"|"validation"`);
//!    without any, every third recording of each configuration (ordered by frequency,
//!    then amplitude) is held out.
//! 2. **Calibrate** the nominal model on the fitting recordings: inertance per
//!    configuration and, for `inerter_coulomb`, one Coulomb level
//!    ([`super::selection::fit`] with no effects), so that a miscalibrated nominal value is
//!    never mistaken for missing physics.
//! 3. **Locate** its residual on every recording ([`super::location`]).
//! 4. **Select** effects from [`super::effects::LIBRARY`] by forward steps: at each step
//!    every admissible effect is fitted on top of the current model (all parameters
//!    re-fitted) and the one with the lowest BIC among those that beat the current model
//!    ([`super::selection::compare`]) is added; after each addition every earlier effect
//!    is tried for removal. A candidate tried again at a later step starts from its
//!    previous fit; a simulated path effect that made the model worse when last tried
//!    (ΔBIC ≥ 0) is not tried again. Effects whose fits are within 2 of the chosen one's BIC are
//!    reported as indistinguishable on these recordings. Up to `max_effects` effects; none
//!    when nothing beats the calibrated nominal beyond the noise.

use super::campaign::{Campaign, Drive, NominalModel, Role};
use super::device::{Params, predict};
use super::effects::{Effect, LIBRARY, Part, Scales};
use super::error::{Error, Result};
use super::location::{Location, locate_residuals};
use super::motion::Motion;
use super::selection::{Data, Evidence, Fitted, admissible, compare, fit, fit_against};
use super::signal::{Kinematics, Method, kinematics};
use super::units::{Dim, Units};
use serde::Serialize;
use std::collections::BTreeMap;

/// Knobs of a diagnosis.
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub struct Options {
    /// Most effects added to the nominal model.
    pub max_effects: usize,
}

impl Default for Options {
    fn default() -> Self {
        Self { max_effects: 3 }
    }
}

/// A configuration's calibrated inertance. Field names are JSON keys.
#[derive(Debug, Clone, Serialize)]
pub struct ConfigInertance {
    /// Configuration name, as campaign.toml gives it.
    pub name: String,
    /// Fitted inertance (kg).
    pub inertance_kg: f64,
    /// Its 95% interval.
    pub inertance_ci95: [f64; 2],
    /// Value in campaign.toml (kg).
    pub nominal_inertance_kg: f64,
}

/// The shared parameters of a fitted model.
#[derive(Debug, Clone, Serialize)]
pub struct ModelSummary {
    /// Nominal model name.
    pub model: &'static str,
    /// Inertance per configuration.
    pub configs: Vec<ConfigInertance>,
    /// Coulomb level (N; null for a pure-inertia nominal).
    pub friction_n: Option<f64>,
    /// Its 95% interval.
    pub friction_ci95: Option<[f64; 2]>,
    /// NRMSE on the fitting recordings.
    pub nrmse: f64,
    /// NRMSE on the held-out recordings.
    pub nrmse_validation: f64,
}

/// Why an effect was named.
#[derive(Debug, Clone, Serialize)]
pub struct EffectEvidence {
    /// Selection step at which it was added (1-based).
    pub step: usize,
    /// ΔBIC of adding it (negative favours it).
    pub delta_bic: f64,
    /// Held-out weighted RSS with it over without it.
    pub validation_rss_ratio: f64,
    /// Paired held-out improvement in standard errors (below −3 counts).
    pub validation_z: f64,
    /// NRMSE on the fitting recordings before and after adding it.
    pub nrmse_before: f64,
    /// NRMSE on the fitting recordings after adding it.
    pub nrmse_after: f64,
    /// Other effects that fitted as well (ΔBIC within 2): indistinguishable here.
    pub indistinguishable_from: Vec<&'static str>,
}

/// An identified effect. Field names are JSON keys.
#[derive(Debug, Clone, Serialize)]
pub struct IdentifiedEffect {
    /// Library name.
    pub name: &'static str,
    /// Physical meaning.
    pub meaning: &'static str,
    /// Parameters (SI, names from the library).
    pub params: BTreeMap<&'static str, f64>,
    /// 95% intervals.
    pub ci95: BTreeMap<&'static str, [f64; 2]>,
    /// Why the effect was added: ΔBIC, held-out checks and NRMSE before and after.
    pub evidence: EffectEvidence,
}

/// One candidate tried at one step.
#[derive(Debug, Clone, Serialize)]
pub struct CandidateScore {
    /// Step (1-based).
    pub step: usize,
    /// Effects of the model tried.
    pub effects: Vec<&'static str>,
    /// NRMSE on the fitting recordings.
    pub nrmse: f64,
    /// NRMSE on the held-out recordings.
    pub nrmse_validation: f64,
    /// ΔBIC against the step's current model.
    pub delta_bic: f64,
    /// Whether it beat the current model.
    pub better: bool,
    /// Time spent fitting it (s).
    pub seconds: f64,
}

/// Fit quality, nominal and augmented. Field names are JSON keys.
#[derive(Debug, Clone, Serialize)]
pub struct FitSummary {
    /// Calibrated nominal, fitting recordings.
    pub nrmse_nominal: f64,
    /// Augmented, fitting recordings.
    pub nrmse_augmented: f64,
    /// Calibrated nominal, held-out recordings.
    pub nrmse_nominal_validation: f64,
    /// Augmented, held-out recordings.
    pub nrmse_augmented_validation: f64,
    /// Per recording: file, role, NRMSE nominal, NRMSE augmented.
    pub recordings: Vec<RecordingFit>,
}

/// Per-recording fit. Field names are JSON keys.
#[derive(Debug, Clone, Serialize)]
pub struct RecordingFit {
    /// Recording file name, as campaign.toml lists it.
    pub file: String,
    /// `fit` or `validation`.
    pub role: &'static str,
    /// NRMSE of the calibrated nominal.
    pub nrmse_nominal: f64,
    /// NRMSE of the augmented model.
    pub nrmse_augmented: f64,
}

/// The diagnosis. Field names are the JSON keys of `nrev diagnose --json`.
#[derive(Debug, Clone, Serialize)]
pub struct Diagnosis {
    /// Campaign name.
    pub campaign: String,
    /// The calibrated nominal model.
    pub nominal: ModelSummary,
    /// Where the nominal's residual lives.
    pub location: Location,
    /// Nominal values of campaign.toml far from the calibrated ones (a finding, never a
    /// bound on the fit).
    pub findings: Vec<String>,
    /// Effects named, in order of selection (empty: no missing physics found).
    pub effects: Vec<IdentifiedEffect>,
    /// Fit quality.
    pub fit: FitSummary,
    /// The augmented model's shared parameters.
    pub augmented: ModelSummary,
    /// Every candidate model tried.
    pub candidates: Vec<CandidateScore>,
}

/// What the figures and the device file need besides the diagnosis.
pub struct Details {
    /// Every recording, fitting ones first.
    pub motions: Vec<Motion>,
    /// Roles, same order.
    pub roles: Vec<Role>,
    /// Predicted output (force, or displacement of a force-driven test) of the nominal,
    /// same order.
    pub nominal_output: Vec<Vec<f64>>,
    /// Predicted output of the augmented model, same order.
    pub augmented_output: Vec<Vec<f64>>,
    /// Configuration names.
    pub configs: Vec<String>,
}

fn roles(campaign: &Campaign, frequency_hz: &[f64], amplitude_m: &[f64]) -> Vec<Role> {
    if campaign.recordings.iter().any(|r| r.role.is_some()) {
        return campaign.recordings.iter().map(|r| r.role.unwrap_or(Role::Fit)).collect();
    }
    let mut roles = vec![Role::Fit; campaign.recordings.len()];
    for config in &campaign.configs {
        let mut members: Vec<usize> =
            (0..campaign.recordings.len()).filter(|&i| campaign.recordings[i].config == config.name).collect();
        members.sort_by(|&a, &b| {
            frequency_hz[a].total_cmp(&frequency_hz[b]).then(amplitude_m[a].total_cmp(&amplitude_m[b]))
        });
        for (k, &i) in members.iter().enumerate() {
            if k % 3 == 1 {
                roles[i] = Role::Validation;
            }
        }
    }
    roles
}

fn scales(motions: &[Motion], inertance_kg: &[f64], friction_n: f64) -> Scales {
    let rms = |pick: fn(&Motion) -> &Vec<f64>| {
        let (sum, n) = motions
            .iter()
            .fold((0.0, 0usize), |(s, n), m| (s + pick(m).iter().map(|v| v * v).sum::<f64>(), n + m.len()));
        (sum / n.max(1) as f64).sqrt().max(f64::MIN_POSITIVE)
    };
    let force_spread = |m: &Motion| match m.drive {
        Drive::Displacement => m.output_spread,
        Drive::Force => {
            let mean = m.force_n.iter().sum::<f64>() / m.len().max(1) as f64;
            (m.force_n.iter().map(|f| (f - mean).powi(2)).sum::<f64>() / m.len().max(1) as f64).sqrt()
        }
    };
    let spread = motions.iter().map(force_spread).sum::<f64>() / motions.len().max(1) as f64;
    let (lo, hi) = inertance_kg.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    Scales {
        force_n: spread,
        velocity_mps: rms(|m| &m.velocity_mps),
        displacement_m: rms(|m| &m.displacement_m),
        accel_mps2: rms(|m| &m.accel_mps2),
        friction_n,
        inertance_kg: [lo.max(f64::MIN_POSITIVE), hi.max(f64::MIN_POSITIVE)],
        max_excitation_hz: motions
            .iter()
            .map(|m| m.omega_rad_s / std::f64::consts::TAU)
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE),
        sample_hz: 1.0 / motions.iter().map(|m| m.dt_s).fold(f64::INFINITY, f64::min),
        residual_mode: None,
    }
}

/// The strongest frequency of `model`'s residual off the excitation harmonics in the worst
/// recording whose residual lives mostly there, with that recording's inertance.
fn residual_mode(data: &Data, model: &Fitted, configs: &[String]) -> Option<(f64, f64)> {
    let location = locate_residuals(&data.fit, configs, &predictions(model, &data.fit));
    let worst = location.recordings.iter().find(|r| r.harmonic_power_share < 0.5 && r.residual_peak_hz.is_finite())?;
    let config = configs.iter().position(|c| *c == worst.config)?;
    Some((worst.residual_peak_hz, model.params.inertance_kg[config]))
}

/// Calibrated values further than this factor from campaign.toml's are reported.
const NOMINAL_FAR_OFF: f64 = 2.0;

/// Nominal values of `campaign` (SI) far from the calibrated ones of `nominal`.
fn findings(campaign: &Campaign, units: &Units, nominal: &Fitted, coulomb: bool) -> Vec<String> {
    let mut lines = Vec::new();
    let far = |calibrated: f64, stated: f64| {
        let ratio = calibrated / stated;
        (!(1.0 / NOMINAL_FAR_OFF..=NOMINAL_FAR_OFF).contains(&ratio)).then_some(ratio)
    };
    for (c, config) in campaign.configs.iter().enumerate() {
        let calibrated = nominal.params.inertance_kg[c] * units.si(Dim::MASS);
        if let Some(ratio) = far(calibrated, config.inertance_kg) {
            lines.push(format!(
                "config {}: calibrated inertance {calibrated:.4e} kg is {ratio:.3e} × the nominal {:.4e} kg of campaign.toml (other units, or a wrong design value)",
                config.name, config.inertance_kg
            ));
        }
    }
    let friction = nominal.params.coulomb_n * units.force_n;
    if let Some(ratio) = far(friction, campaign.friction_n).filter(|_| coulomb && campaign.friction_n > 0.0) {
        lines.push(format!(
            "calibrated friction {friction:.4e} N is {ratio:.3e} × the nominal {:.4e} N of campaign.toml",
            campaign.friction_n
        ));
    }
    lines
}

fn summarise_model(campaign: &Campaign, units: &Units, f: &Fitted, coulomb: bool) -> ModelSummary {
    let (mass, force) = (units.si(Dim::MASS), units.force_n);
    ModelSummary {
        model: campaign.model.name(),
        configs: campaign
            .configs
            .iter()
            .enumerate()
            .map(|(c, config)| ConfigInertance {
                name: config.name.clone(),
                inertance_kg: f.params.inertance_kg[c] * mass,
                inertance_ci95: [f.lower_95.inertance_kg[c] * mass, f.upper_95.inertance_kg[c] * mass],
                nominal_inertance_kg: config.inertance_kg,
            })
            .collect(),
        friction_n: coulomb.then_some(f.params.coulomb_n * force),
        friction_ci95: coulomb.then_some([f.lower_95.coulomb_n * force, f.upper_95.coulomb_n * force]),
        nrmse: f.nrmse_fit(),
        nrmse_validation: f.nrmse_validation(),
    }
}

/// The winner of a step: the lowest BIC among the candidates that beat the current model,
/// unless a simpler one (fewer parameters; or, within 2 of its BIC, earlier in the
/// library) fits as well: the winner must beat it too to stay.
fn parsimonious(tried: &[(Fitted, Evidence)]) -> Option<&(Fitted, Evidence)> {
    let accepted: Vec<&(Fitted, Evidence)> = tried.iter().filter(|(_, e)| e.better).collect();
    let mut best = *accepted.iter().min_by(|a, b| a.1.delta_bic.total_cmp(&b.1.delta_bic))?;
    let library_index = |f: &Fitted| {
        f.effects.last().and_then(|e| LIBRARY.iter().position(|l| l.name() == e.name())).unwrap_or(usize::MAX)
    };
    let mut simpler: Vec<&(Fitted, Evidence)> = accepted.clone();
    simpler.sort_by_key(|(f, _)| (f.n_params, library_index(f)));
    for s in simpler {
        let fewer = s.0.n_params < best.0.n_params;
        let tie = (s.1.delta_bic - best.1.delta_bic).abs() < 2.0 && library_index(&s.0) < library_index(&best.0);
        if (fewer || tie) && !compare(&best.0, &s.0).better {
            best = s;
        }
    }
    Some(best)
}

fn evidence_of(
    step: usize,
    e: &Evidence,
    nrmse_before: f64,
    nrmse_after: f64,
    indistinguishable_from: Vec<&'static str>,
) -> EffectEvidence {
    EffectEvidence {
        step,
        delta_bic: e.delta_bic,
        validation_rss_ratio: e.validation_rss_ratio,
        validation_z: e.validation_z,
        nrmse_before,
        nrmse_after,
        indistinguishable_from,
    }
}

fn predictions(f: &Fitted, motions: &[Motion]) -> Vec<Vec<f64>> {
    motions
        .iter()
        .map(|m| {
            let mut out = Vec::new();
            predict(&f.effects, &f.params, m, &mut out);
            out
        })
        .collect()
}

fn nrmse_of(motion: &Motion, predicted: &[f64]) -> f64 {
    let sum: f64 =
        motion.scored.iter().map(|&i| ((motion.output[i] - predicted[i]) / motion.output_spread).powi(2)).sum();
    (sum / motion.scored.len().max(1) as f64).sqrt()
}

/// The fitting and held-out recordings of `campaign`, driven through `drive`.
fn split(
    campaign: &Campaign,
    configs: &[String],
    kinematics: &[Kinematics],
    roles: &[Role],
    drive: Drive,
) -> Result<(Vec<Motion>, Vec<Motion>)> {
    let mut fit_motions = Vec::new();
    let mut validation_motions = Vec::new();
    for (i, r) in campaign.recordings.iter().enumerate() {
        let config = configs.iter().position(|c| *c == r.config).expect("configs are checked when loading");
        let motion = Motion::new(r, config, &kinematics[i], drive);
        if motion.scored.len() < 16 {
            return Err(Error::Unsuitable(format!(
                "{}: fewer than 16 usable samples (away from reversals, outside excluded rows)",
                r.file
            )));
        }
        match roles[i] {
            Role::Fit => fit_motions.push(motion),
            Role::Validation => validation_motions.push(motion),
        }
    }
    for (c, name) in configs.iter().enumerate() {
        let has_fit = fit_motions.iter().any(|m| m.config == c);
        let has_any = fit_motions.iter().chain(&validation_motions).any(|m| m.config == c);
        if has_any && !has_fit {
            return Err(Error::Unsuitable(format!(
                "config {name}: every recording is held out for validation; at least one must be used for fitting"
            )));
        }
    }
    Ok((fit_motions, validation_motions))
}

/// The recordings of `split` whose kinematics are exact (a harmonic or repeating record),
/// where those leave a fitting recording in every configuration and one held out; else
/// all. Equation errors on filtered derivatives of broadband motion carry the filter's
/// bias (a Savitzky–Golay window attenuates content near a third of the sampling rate),
/// which would be named as physics.
fn exact_only(
    split: (Vec<Motion>, Vec<Motion>),
    campaign: &Campaign,
    kinematics: &[Kinematics],
) -> (Vec<Motion>, Vec<Motion>) {
    let exact = |m: &Motion| {
        campaign.recordings.iter().zip(kinematics).any(|(r, k)| r.file == m.file && k.method != Method::SavitzkyGolay)
    };
    let (fit, validation) = split;
    let configs: Vec<usize> = fit.iter().map(|m| m.config).collect();
    let covered = configs.iter().all(|&c| fit.iter().any(|m| m.config == c && exact(m)));
    if covered && validation.iter().any(exact) {
        (fit.into_iter().filter(exact).collect(), validation.into_iter().filter(exact).collect())
    } else {
        (fit, validation)
    }
}

/// Refit `model` in the output-error sense on the force-driven `data` (its simulated
/// response scored against the recorded one), from its equation-error parameters.
fn output_error(data: &Data, model: &Fitted) -> Option<Fitted> {
    fit(data, &model.effects, &model.params)
}

/// Diagnose `campaign`. Identification runs in the campaign's internal units
/// ([`super::units`]); everything reported is in SI.
pub fn diagnose(campaign_si: &Campaign, options: Options) -> Result<(Diagnosis, Details)> {
    let units = Units::of(campaign_si);
    let campaign = &units.internal(campaign_si);
    let configs: Vec<String> = campaign.configs.iter().map(|c| c.name.clone()).collect();
    let kinematics: Vec<_> = campaign.recordings.iter().map(|r| kinematics(&r.time_s, &r.displacement_m)).collect();
    let frequency: Vec<f64> = kinematics.iter().map(|k| k.frequency_hz).collect();
    let amplitude: Vec<f64> = kinematics.iter().map(|k| k.amplitude_m).collect();
    let roles = roles(campaign, &frequency, &amplitude);
    let (fit_motions, validation_motions) = split(campaign, &configs, &kinematics, &roles, campaign.drive)?;
    let coulomb_nominal = campaign.model == NominalModel::InerterCoulomb;
    let nominal_inertance: Vec<f64> = campaign.configs.iter().map(|c| c.inertance_kg).collect();
    let scales_now = scales(&fit_motions, &nominal_inertance, campaign.friction_n);
    // A force-driven campaign is selected in the equation-error sense (the force its
    // kinematics need, as if displacement-driven: cheap, and with the periodic records'
    // exact derivatives unbiased), then every reported model is refitted in the
    // output-error sense on the simulated response, which is what is scored.
    let response = match campaign.drive {
        Drive::Displacement => None,
        Drive::Force => {
            let (fit, validation) = split(campaign, &configs, &kinematics, &roles, Drive::Force)?;
            Some(Data { scales: scales_now, fit, validation, n_configs: configs.len(), coulomb_nominal })
        }
    };
    let (fit_motions, validation_motions) = match campaign.drive {
        Drive::Displacement => (fit_motions, validation_motions),
        Drive::Force => {
            exact_only(split(campaign, &configs, &kinematics, &roles, Drive::Displacement)?, campaign, &kinematics)
        }
    };
    let mut data = Data {
        scales: scales_now,
        fit: fit_motions,
        validation: validation_motions,
        n_configs: configs.len(),
        coulomb_nominal,
    };
    let start = Params { inertance_kg: nominal_inertance, coulomb_n: campaign.friction_n, effects: vec![] };
    let nominal = fit(&data, &[], &start)
        .ok_or_else(|| Error::Numeric("the nominal model's fit failed on every start (no finite residual)".into()))?;
    data.scales = Scales {
        residual_mode: residual_mode(&data, &nominal, &configs),
        ..scales(&data.fit, &nominal.params.inertance_kg, nominal.params.coulomb_n)
    };

    let mut candidates = Vec::new();
    let mut current = nominal.clone();
    let mut added: Vec<(&'static str, EffectEvidence)> = Vec::new();
    // A candidate tried again at a later step starts from where its last fit ended
    // (one refinement instead of a screened grid: the path models are the costly ones);
    // a simulated path effect that made the model worse when last tried (ΔBIC ≥ 0) is not
    // tried again (static candidates cost little, and one masked at a step can matter
    // at the next).
    let mut last_fit: BTreeMap<&'static str, Vec<f64>> = BTreeMap::new();
    let mut hopeless: Vec<&'static str> = Vec::new();
    for step in 1..=options.max_effects {
        let mut tried: Vec<(Fitted, Evidence)> = Vec::new();
        let candidates_now: Vec<&'static dyn Effect> = LIBRARY
            .iter()
            .copied()
            .filter(|e| {
                admissible(*e, &current.effects, coulomb_nominal, campaign.drive) && !hopeless.contains(&e.name())
            })
            .collect();
        for effect in candidates_now {
            let effects: Vec<&'static dyn Effect> = current.effects.iter().copied().chain([effect]).collect();
            let mut start = current.params.clone();
            if let Some(previous) = last_fit.get(effect.name()) {
                start.effects.push(previous.clone());
            }
            let clock = std::time::Instant::now();
            if let Some(f) = fit_against(&data, &effects, &start, current.rss_fit) {
                if let Some(p) = f.params.effects.last() {
                    last_fit.insert(effect.name(), p.clone());
                }
                let evidence = compare(&f, &current);
                if evidence.delta_bic >= 0.0 && effect.part() == Part::Path {
                    hopeless.push(effect.name());
                }
                candidates.push(CandidateScore {
                    step,
                    effects: f.names(),
                    nrmse: f.nrmse_fit(),
                    nrmse_validation: f.nrmse_validation(),
                    delta_bic: evidence.delta_bic,
                    better: evidence.better,
                    seconds: clock.elapsed().as_secs_f64(),
                });
                tried.push((f, evidence));
            }
        }
        let Some(best) = parsimonious(&tried) else {
            break;
        };
        let aliases: Vec<&'static str> = tried
            .iter()
            .filter(|(f, e)| e.better && f.names() != best.0.names() && (e.delta_bic - best.1.delta_bic).abs() < 2.0)
            .filter_map(|(f, _)| f.effects.last().map(|e| e.name()))
            .collect();
        let name = best.0.effects.last().map_or("", |e| e.name());
        added.push((name, evidence_of(step, &best.1, current.nrmse_fit(), best.0.nrmse_fit(), aliases)));
        current = best.0.clone();
        // Backward check: an earlier effect the new one makes redundant goes.
        for k in (0..current.effects.len().saturating_sub(1)).rev() {
            let mut reduced_effects = current.effects.clone();
            reduced_effects.remove(k);
            let mut reduced_start = current.params.clone();
            reduced_start.effects.remove(k);
            if let Some(reduced) = fit(&data, &reduced_effects, &reduced_start)
                && !compare(&current, &reduced).better
            {
                let name = current.effects[k].name();
                added.retain(|a| a.0 != name);
                current = reduced;
            }
        }
    }

    let mut non_repeatable = Vec::new();
    let (nominal, current, data) = match response {
        None => (nominal, current, data),
        Some(mut response) => {
            response.scales = data.scales;
            // A response that does not repeat under a force that does (chaos or a
            // subharmonic of a stiffening oscillator) depends on more than its input: no
            // simulation follows it sample by sample, so it is left out, and said so.
            let repeatable = |m: &Motion| {
                let force = super::signal::repeat_period(&m.force_n);
                force.is_none() || super::signal::repeat_period(&m.output) == force
            };
            for m in response.fit.iter().chain(&response.validation).filter(|m| !repeatable(m)) {
                non_repeatable.push(format!(
                    "{}: the force repeats but the response does not (chaotic or subharmonic): left out of the output-error fit and scores",
                    m.file
                ));
            }
            response.fit.retain(|m| repeatable(m));
            response.validation.retain(|m| repeatable(m));
            if response.fit.is_empty() {
                return Err(Error::Unsuitable("no force-driven recording with a repeatable response to fit".into()));
            }
            let refit = |model: &Fitted| {
                output_error(&response, model).ok_or_else(|| {
                    Error::Numeric(format!("the output-error fit of {:?} failed (no finite response)", model.names()))
                })
            };
            (refit(&nominal)?, refit(&current)?, response)
        }
    };
    // Back to SI: motions, predicted forces and parameters.
    let internal: Vec<Motion> = data.fit.iter().chain(&data.validation).cloned().collect();
    let all: Vec<Motion> = internal.iter().map(|m| m.in_si(&units)).collect();
    let roles_ordered: Vec<Role> =
        data.fit.iter().map(|_| Role::Fit).chain(data.validation.iter().map(|_| Role::Validation)).collect();
    let in_si = |f: &Fitted| -> Vec<Vec<f64>> {
        predictions(f, &internal)
            .into_iter()
            .zip(&internal)
            .map(|(p, m)| p.into_iter().map(|v| v * m.output_unit(&units)).collect())
            .collect()
    };
    let nominal_output = in_si(&nominal);
    let augmented_output = in_si(&current);
    let location = locate_residuals(&all, &configs, &nominal_output);
    let effects = current
        .effects
        .iter()
        .enumerate()
        .map(|(k, e)| {
            let evidence = added
                .iter()
                .find(|a| a.0 == e.name())
                .map(|a| a.1.clone())
                .expect("every effect of the model was added by a step");
            let p = &current.params.effects[k];
            let (lo, hi) = (&current.lower_95.effects[k], &current.upper_95.effects[k]);
            let si = |d: &super::effects::Param| units.si(d.dim);
            IdentifiedEffect {
                name: e.name(),
                meaning: e.meaning(),
                params: e.params().iter().zip(p).map(|(d, v)| (d.name, v * si(d))).collect(),
                ci95: e.params().iter().enumerate().map(|(j, d)| (d.name, [lo[j] * si(d), hi[j] * si(d)])).collect(),
                evidence,
            }
        })
        .collect();
    let recordings = all
        .iter()
        .enumerate()
        .map(|(i, m)| RecordingFit {
            file: m.file.clone(),
            role: if roles_ordered[i] == Role::Fit { "fit" } else { "validation" },
            nrmse_nominal: nrmse_of(m, &nominal_output[i]),
            nrmse_augmented: nrmse_of(m, &augmented_output[i]),
        })
        .collect();
    let diagnosis = Diagnosis {
        campaign: campaign.name.clone(),
        nominal: summarise_model(campaign_si, &units, &nominal, coulomb_nominal),
        findings: findings(campaign_si, &units, &nominal, coulomb_nominal).into_iter().chain(non_repeatable).collect(),
        location,
        effects,
        fit: FitSummary {
            nrmse_nominal: nominal.nrmse_fit(),
            nrmse_augmented: current.nrmse_fit(),
            nrmse_nominal_validation: nominal.nrmse_validation(),
            nrmse_augmented_validation: current.nrmse_validation(),
            recordings,
        },
        augmented: summarise_model(campaign_si, &units, &current, coulomb_nominal),
        candidates,
    };
    Ok((diagnosis, Details { motions: all, roles: roles_ordered, nominal_output, augmented_output, configs }))
}
