//! Name the physics the model left out and show the fit improve: forward selection of
//! candidate changes ([`super::changes::LIBRARY`]) fitted by [`super::updating`], with
//! parsimony and held-out validation as in `nrev diagnose`.
//!
//! Nothing is tried when the location step finds every pair within 3σ and MAC ≥ 0.9. Then,
//! up to [`MAX_CHANGES`] times, every remaining candidate is fitted together with the changes
//! already accepted; in order of fitted χ² (frequencies and MACs) the best few are offered,
//! and the first that passes both gates is accepted:
//! - **parsimony**: it lowers χ² by at least [`MIN_CHI2_DROP`] (a 3σ likelihood-ratio step for
//!   one parameter);
//! - **held out**: it lowers the FRF NRMSE of the validation datasets (synthesised from the
//!   updated modes) by more than their noise level ν
//!   ([`super::synthesis::noise_nrmse`]).
//!
//! Selection stops at the first round where no candidate passes. Damping and amplitude
//! dependence are assessed on the test data ([`super::changes::Change::assess`]) and listed
//! when significant.

use super::changes::Basis;
use super::changes::edit::Update;
use super::changes::{Candidate, Context, LIBRARY, Named};
use super::contract::Role;
use super::correlation::Pair;
use super::fe_modes::MeasuredDof;
use super::measured::Dataset;
use super::residual::Residual;
use super::synthesis::frf_nrmse;
use super::updating::{
    Fitted, Perturbation, Problem, as_modal_model, fit, padded, perturbation_in, updated_modal_arrays,
};
use std::collections::BTreeMap;

/// Most changes accepted.
pub const MAX_CHANGES: usize = 3;
/// Smallest χ² drop of an accepted change.
pub const MIN_CHI2_DROP: f64 = 9.0;
/// Candidates offered to the held-out gate per round, best χ² first.
const N_OFFERED: usize = 4;

/// One change of the JSON.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ChangeOut {
    /// Change name (a [`super::changes::Change::name`]).
    pub name: String,
    /// Where.
    #[serde(rename = "where")]
    pub place: String,
    /// Parameters (SI units in the names).
    pub params: BTreeMap<String, f64>,
    /// Their 95 % intervals.
    pub ci95: BTreeMap<String, [f64; 2]>,
    /// Why it was accepted.
    pub evidence: String,
}

/// One step of the selection: a candidate set and its scores.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Step {
    /// Changes of the set (`name at where`).
    pub changes: Vec<String>,
    /// χ² of the frequency and MAC residuals.
    pub chi2: f64,
    /// RMS frequency error of the pairs (%), on the reduced model.
    pub frequency_rms_error_pct: f64,
    /// Mean MAC of the pairs.
    pub mean_mac: f64,
    /// FRF NRMSE on the fitting datasets.
    pub frf_nrmse_fit: f64,
    /// FRF NRMSE on the held-out datasets.
    pub frf_nrmse_validation: f64,
    /// Whether the set was accepted.
    pub accepted: bool,
    /// Why (not).
    pub reason: String,
}

/// The outcome of the selection.
pub struct Selection {
    /// Accepted candidates and their parameters $u$.
    pub chosen: Vec<(Candidate, f64)>,
    /// The JSON changes (structural ones, then the significant assessments).
    pub changes: Vec<ChangeOut>,
    /// Every step tried.
    pub steps: Vec<Step>,
    /// Assessed non-structural changes, significant or not.
    pub assessed: Vec<Named>,
    /// The final fit (none if nothing was accepted).
    pub fitted: Option<Fitted>,
    /// Number of candidates.
    pub n_candidates: usize,
}

/// Basis data for the FRF synthesis of updated models.
pub struct SynthesisBasis<'a> {
    /// Basis shapes at the sensors.
    pub at_sensors: &'a [Vec<f64>],
    /// Basis shapes at the excitations.
    pub at_excitations: &'a [Vec<f64>],
    /// Basis modes' damping.
    pub damping: &'a [f64],
    /// Datasets.
    pub datasets: &'a [Dataset],
}

/// The static correction of the candidates at grids ([`super::residual`]) and what the
/// augmented basis is evaluated at.
pub struct Augmenter<'a> {
    /// Residual vectors per candidate.
    pub residual: &'a Residual<'a>,
    /// Nominal shapes on all grid DOFs.
    pub shapes: faer::MatRef<'a, f64>,
    /// Identification rows.
    pub rows: &'a [MeasuredDof],
    /// Sensors.
    pub sensors: &'a [MeasuredDof],
    /// Excitations.
    pub excitations: &'a [MeasuredDof],
    /// WTMASS.
    pub wtmass: f64,
}

/// The basis of one candidate set: the nominal modes and the set's pseudo-modes.
struct SetBasis {
    eigenvalues: Vec<f64>,
    at_rows: Vec<Vec<f64>>,
    at_sensors: Vec<Vec<f64>>,
    at_excitations: Vec<Vec<f64>>,
    damping: Vec<f64>,
    perturbations: Vec<Perturbation>,
}

/// What every candidate set is fitted and scored on: the candidates and their perturbations,
/// the problem on the nominal basis, the synthesis basis, and the static correction vectors
/// (`None`: the nominal basis alone).
struct Sets<'a> {
    aug: Option<&'a Augmenter<'a>>,
    candidates: &'a [Candidate],
    perturbations: &'a [Perturbation],
    problem: &'a Problem<'a>,
    basis: &'a SynthesisBasis<'a>,
}

impl Sets<'_> {
    /// The augmented basis of `set`, `None` without an augmenter or when none of the set's
    /// candidates has residual vectors.
    fn basis_of(&self, set: &[usize]) -> Result<Option<SetBasis>, String> {
        let Some(aug) = self.aug else { return Ok(None) };
        let Some(a) = aug.residual.augment(set) else { return Ok(None) };
        let (candidates, perturbations, problem, basis) =
            (self.candidates, self.perturbations, self.problem, self.basis);
        let n0 = problem.eigenvalues.len();
        let n = n0 + a.eigenvalues.len();
        let extend = |nominal: &[Vec<f64>], dofs: &[MeasuredDof]| -> Vec<Vec<f64>> {
            nominal.iter().cloned().chain(a.at(dofs)).collect()
        };
        let shape = |i: usize, r: usize| if r < n0 { aug.shapes[(i, r)] } else { a.shapes[(i, r - n0)] };
        // The pseudo-modes lie above the band: the damping of the highest basis mode.
        let top = basis.damping.last().copied().unwrap_or(0.01);
        let perturbations = set
            .iter()
            .map(|&i| match (&candidates[i].basis, &perturbations[i].stiffness) {
                (Basis::PointMass { .. } | Basis::PointSprings(_), _) => {
                    Ok(perturbation_in(&candidates[i], None, n, &shape, aug.wtmass))
                }
                // A stiffness region acts on the pseudo-modes too (their deformation is its own).
                (Basis::RegionStiffness(_), Some(b)) => Ok(Perturbation {
                    stiffness: Some(aug.residual.stiffness_in(i, b, &a)?),
                    ..padded(&perturbations[i], n)
                }),
                _ => Ok(padded(&perturbations[i], n)),
            })
            .collect::<Result<Vec<_>, String>>()?;
        Ok(Some(SetBasis {
            eigenvalues: problem.eigenvalues.iter().copied().chain(a.eigenvalues.iter().copied()).collect(),
            at_rows: extend(problem.at_rows, aug.rows),
            at_sensors: extend(basis.at_sensors, aug.sensors),
            at_excitations: extend(basis.at_excitations, aug.excitations),
            damping: basis.damping.iter().copied().chain(std::iter::repeat_n(top, a.eigenvalues.len())).collect(),
            perturbations,
        }))
    }

    /// Fits the candidate set `set` from `start`, on the set's augmented basis when it has
    /// one; with `fix_last` the last candidate's parameter is held at 0 (its vectors stay in
    /// the basis: the baseline its evidence is measured against).
    fn fit(&self, set: &[usize], start: &[f64], fix_last: bool) -> Result<Fitted, String> {
        let hold = |mut parts: Vec<Perturbation>| {
            if fix_last && let Some(p) = parts.last_mut() {
                p.bounds = [0.0, 0.0];
            }
            parts
        };
        match self.basis_of(set)? {
            Some(b) => {
                let p = Problem { eigenvalues: &b.eigenvalues, at_rows: &b.at_rows, ..*self.problem };
                let owned = hold(b.perturbations.clone());
                let parts: Vec<&Perturbation> = owned.iter().collect();
                fit(&p, &parts, start)
            }
            None => {
                let owned = hold(set.iter().map(|&k| self.perturbations[k].clone()).collect());
                let parts: Vec<&Perturbation> = owned.iter().collect();
                fit(self.problem, &parts, start)
            }
        }
    }

    /// The scores of a fit of `set` ([`Sets::fit`]): RMS frequency error, mean MAC, FRF NRMSE
    /// fit and held out.
    fn score(&self, set: &[usize], f: &Fitted) -> Result<(f64, f64, f64, f64), String> {
        Ok(match self.basis_of(set)? {
            Some(b) => {
                let p = Problem { eigenvalues: &b.eigenvalues, at_rows: &b.at_rows, ..*self.problem };
                let s = SynthesisBasis {
                    at_sensors: &b.at_sensors,
                    at_excitations: &b.at_excitations,
                    damping: &b.damping,
                    datasets: self.basis.datasets,
                };
                scores(&p, f, &s)
            }
            None => scores(self.problem, f, self.basis),
        })
    }
}

fn scores(problem: &Problem, f: &Fitted, basis: &SynthesisBasis) -> (f64, f64, f64, f64) {
    let pairs: Vec<Pair> = problem
        .pairs
        .iter()
        .zip(&f.reduced.tracked)
        .map(|(p, &j)| {
            let fe_hz = f.reduced.eigenvalues[j].max(0.0).sqrt() / std::f64::consts::TAU;
            let z = &f.reduced.vectors;
            let n_dof = problem.at_rows.first().map_or(0, Vec::len);
            let phi: Vec<f64> =
                (0..n_dof).map(|d| (0..z.nrows()).map(|r| z[(r, j)] * problem.at_rows[r][d]).sum()).collect();
            let t = problem.test_hz[p.test];
            Pair {
                test: p.test,
                fe: j,
                mac: super::correlation::mac(&problem.test_shapes[p.test], &phi),
                frequency_error_pct: 100.0 * (fe_hz - t) / t,
            }
        })
        .collect();
    let (rms, mean_mac) = super::model_fit::pair_scores(&pairs);
    let arrays = updated_modal_arrays(&f.reduced, basis.at_sensors, basis.at_excitations, basis.damping);
    let model = as_modal_model(&arrays);
    (rms, mean_mac, frf_nrmse(&model, basis.datasets, Role::Fit), frf_nrmse(&model, basis.datasets, Role::Validation))
}

fn label(c: &Candidate) -> String {
    format!("{} at {}", c.change.name(), c.place)
}

fn change_out(c: &Candidate, u: f64, ci: [f64; 2], evidence: String) -> ChangeOut {
    let at = |v: f64| c.change.params(c, v);
    let (mid, lo, hi) = (at(u), at(ci[0]), at(ci[1]));
    ChangeOut {
        name: c.change.name().into(),
        place: c.place.clone(),
        params: mid.iter().map(|(k, v)| (k.to_string(), *v)).collect(),
        ci95: mid
            .iter()
            .zip(lo.iter().zip(&hi))
            .map(|((k, _), ((_, a), (_, b)))| (k.to_string(), [a.min(*b), a.max(*b)]))
            .collect(),
        evidence,
    }
}

/// Runs the selection. `perturbations[i]` belongs to `candidates[i]`; `noise` is ν of the
/// held-out datasets; with `aug` the candidates at grids are fitted on the basis augmented by
/// their static correction vectors.
#[allow(clippy::too_many_arguments)]
pub fn select(
    ctx: &Context,
    candidates: &[Candidate],
    perturbations: &[Perturbation],
    problem: &Problem,
    basis: &SynthesisBasis,
    noise: f64,
    anything_off: bool,
    aug: Option<&Augmenter>,
) -> Result<Selection, String> {
    let assessed: Vec<Named> = LIBRARY.iter().filter_map(|c| c.assess(ctx)).collect();
    let mut changes: Vec<ChangeOut> = Vec::new();
    let mut steps = Vec::new();
    let nominal = fit(problem, &[], &[])?;
    let (rms, mm, ff, fv) = scores(problem, &nominal, basis);
    steps.push(Step {
        changes: Vec::new(),
        chi2: nominal.chi2,
        frequency_rms_error_pct: rms,
        mean_mac: mm,
        frf_nrmse_fit: ff,
        frf_nrmse_validation: fv,
        accepted: true,
        reason: "nominal model".into(),
    });
    let mut chosen: Vec<usize> = Vec::new();
    let mut current = nominal;
    let mut current_validation = fv;
    let has_validation = basis.datasets.iter().any(|d| d.role == Role::Validation);
    let mut last_fit: Option<Fitted> = None;
    let sets = Sets { aug, candidates, perturbations, problem, basis };
    if anything_off {
        for _ in 0..MAX_CHANGES {
            let mut tried: Vec<(usize, Fitted)> = Vec::new();
            for (i, _) in candidates.iter().enumerate() {
                if chosen.contains(&i) {
                    continue;
                }
                let set: Vec<usize> = chosen.iter().copied().chain(std::iter::once(i)).collect();
                let mut start = if chosen.is_empty() { Vec::new() } else { current.u.clone() };
                start.push(0.0);
                if let Ok(f) = sets.fit(&set, &start, false) {
                    tried.push((i, f));
                }
            }
            tried.sort_by(|a, b| a.1.chi2.total_cmp(&b.1.chi2));
            let mut accepted = None;
            for (i, f) in tried.into_iter().take(N_OFFERED) {
                let set: Vec<usize> = chosen.iter().copied().chain(std::iter::once(i)).collect();
                let (rms, mm, ff, fv) = sets.score(&set, &f)?;
                // The evidence of a candidate is what its parameter adds on the same basis: the
                // accepted changes refitted with its static correction vectors in the basis and
                // its parameter at 0 (its vectors alone can lower χ² through the accepted ones).
                let (base_chi2, base_validation) = if chosen.is_empty() {
                    (current.chi2, current_validation)
                } else {
                    let mut start = current.u.clone();
                    start.push(0.0);
                    let b = sets.fit(&set, &start, true)?;
                    let (_, _, _, bv) = sets.score(&set, &b)?;
                    (b.chi2.min(current.chi2), bv.min(current_validation))
                };
                let drop = base_chi2 - f.chi2;
                let margin = noise;
                let held_out_ok = !has_validation || base_validation - fv > margin;
                let ok = drop >= MIN_CHI2_DROP && held_out_ok;
                let reason = if drop < MIN_CHI2_DROP {
                    format!("χ² drops by {drop:.1} < {MIN_CHI2_DROP}: not worth a parameter")
                } else if !held_out_ok {
                    format!(
                        "held-out FRF NRMSE {base_validation:.4} → {fv:.4}: not better by more than the noise ({margin:.4})"
                    )
                } else if has_validation {
                    format!(
                        "χ² {base_chi2:.1} → {:.1}; held-out FRF NRMSE {base_validation:.4} → {fv:.4} (noise {margin:.4})",
                        f.chi2
                    )
                } else {
                    format!("χ² {base_chi2:.1} → {:.1} (no held-out dataset to confirm it)", f.chi2)
                };
                let mut names: Vec<String> = chosen.iter().map(|&k| label(&candidates[k])).collect();
                names.push(label(&candidates[i]));
                steps.push(Step {
                    changes: names,
                    chi2: f.chi2,
                    frequency_rms_error_pct: rms,
                    mean_mac: mm,
                    frf_nrmse_fit: ff,
                    frf_nrmse_validation: fv,
                    accepted: ok,
                    reason: reason.clone(),
                });
                if ok {
                    accepted = Some((i, f, fv, reason));
                    break;
                }
            }
            let Some((i, f, fv, _)) = accepted else { break };
            chosen.push(i);
            current_validation = fv;
            current = f.clone();
            last_fit = Some(f);
        }
    }
    if let Some(f) = &last_fit {
        for (k, &i) in chosen.iter().enumerate() {
            let reason = steps
                .iter()
                .filter(|s| s.accepted && s.changes.last().is_some_and(|l| *l == label(&candidates[i])))
                .map(|s| s.reason.clone())
                .next()
                .unwrap_or_default();
            changes.push(change_out(&candidates[i], f.u[k], f.ci95[k], reason));
        }
    }
    for a in assessed.iter().filter(|a| a.significant) {
        changes.push(ChangeOut {
            name: a.name.into(),
            place: a.place.clone(),
            params: a.params.clone(),
            ci95: a.ci95.clone(),
            evidence: a.evidence.clone(),
        });
    }
    let chosen = match &last_fit {
        Some(f) => chosen.iter().enumerate().map(|(k, &i)| (candidates[i].clone(), f.u[k])).collect(),
        None => Vec::new(),
    };
    Ok(Selection { chosen, changes, steps, assessed, fitted: last_fit, n_candidates: candidates.len() })
}

/// Writes the accepted changes into an [`Update`] of the deck; the changes a card cannot
/// express come back as warnings.
pub fn write_update(deck: &crate::nastran::Deck, chosen: &[(Candidate, f64)]) -> (Update, Vec<String>) {
    let mut update = Update::new(deck);
    let mut warnings = Vec::new();
    for (c, u) in chosen {
        if let Err(e) = c.change.apply(c, *u, &mut update) {
            warnings.push(format!("{}: not written to the include: {e}", label(c)));
        }
    }
    (update, warnings)
}
