//! The report of `nrev diagnose`: where the nominal's residual lives (cycle phase,
//! restoring-force loops, the (x, v) plane, spectra, trends with frequency and amplitude),
//! the candidates tried, the effects named, the fit before and after, overlays for the
//! worst recordings, and the improved device model as `device.toml`.

use super::cell::cell;
use super::document::{Block, Document};
use super::plot::{Figure, Series, Style};
use crate::ident::campaign::{Campaign, Drive, Role};
use crate::ident::diagnose::{Details, Diagnosis};
use crate::ident::motion::Motion;
use crate::ident::signal::periodogram;
use std::f64::consts::TAU;
use std::fmt::Write;
use std::path::Path;

/// Recordings shown in the per-recording figures.
const N_WORST: usize = 3;

/// At most this many points per scatter series.
const MAX_POINTS: usize = 4000;

fn stride(n: usize) -> usize {
    (n / MAX_POINTS).max(1)
}

/// Indices into `details.motions` of the recordings with the worst nominal NRMSE.
fn worst(diagnosis: &Diagnosis, details: &Details) -> Vec<usize> {
    diagnosis
        .location
        .recordings
        .iter()
        .take(N_WORST)
        .filter_map(|r| details.motions.iter().position(|m| m.file == r.file))
        .collect()
}

fn residual(m: &Motion, model: &[f64]) -> Vec<f64> {
    m.output.iter().zip(model).map(|(f, p)| f - p).collect()
}

/// Axis label of the output models are scored on.
fn output_label(m: &Motion) -> &'static str {
    match m.drive {
        Drive::Displacement => "Force (N)",
        Drive::Force => "Displacement response (m)",
    }
}

/// Cycle phase (degrees, 0 at the upward zero crossing of displacement about its mean).
fn phase_deg(m: &Motion, j: usize) -> f64 {
    let mean = m.displacement_m.iter().sum::<f64>() / m.len() as f64;
    let deg = (m.displacement_m[j] - mean).atan2(m.velocity_mps[j] / m.omega_rad_s).to_degrees();
    if deg < 0.0 { deg + 360.0 } else { deg }
}

fn residual_vs_phase(d: &Diagnosis, details: &Details) -> Figure {
    let series = worst(d, details)
        .into_iter()
        .map(|i| {
            let m = &details.motions[i];
            let r = residual(m, &details.nominal_output[i]);
            let points = m
                .scored
                .iter()
                .step_by(stride(m.scored.len()))
                .map(|&j| (phase_deg(m, j), r[j] / m.output_spread))
                .collect();
            Series::new(m.file.clone(), points, Style::Points)
        })
        .collect();
    Figure {
        title: "Residual of the calibrated nominal vs cycle phase (worst recordings)".into(),
        x_label: "Cycle phase (deg; 90 = peak displacement, 0/180 = peak speed)".into(),
        y_label: "Residual / RMS output".into(),
        series,
        vertical_lines: vec![(90.0, "x max".into()), (270.0, "x min".into())],
        horizontal_lines: vec![(0.0, String::new())],
        ..Default::default()
    }
}

fn force_loop(details: &Details, i: usize, velocity: bool) -> Figure {
    let m = &details.motions[i];
    let axis: Vec<f64> = if velocity {
        m.velocity_mps.iter().map(|v| v * 1e3).collect()
    } else {
        m.displacement_m.iter().map(|x| x * 1e3).collect()
    };
    let pick =
        |y: &[f64]| m.scored.iter().step_by(stride(m.scored.len())).map(|&j| (axis[j], y[j])).collect::<Vec<_>>();
    Figure {
        title: format!("{}: force–{} loop", m.file, if velocity { "velocity" } else { "displacement" }),
        x_label: if velocity { "Velocity (mm/s)".into() } else { "Displacement (mm)".into() },
        y_label: output_label(m).into(),
        series: vec![
            Series::new("recorded", pick(&m.output), Style::Points),
            Series::new("calibrated nominal", pick(&details.nominal_output[i]), Style::Points),
            Series::new("augmented", pick(&details.augmented_output[i]), Style::Points),
        ],
        ..Default::default()
    }
}

/// Residual over the (x, v) plane: samples whose residual exceeds ±1 σ of the recording's
/// residual are drawn in their own colours, so systematic regions stand out.
fn residual_plane(details: &Details, i: usize) -> Figure {
    let m = &details.motions[i];
    let r = residual(m, &details.nominal_output[i]);
    let sigma = (m.scored.iter().map(|&j| r[j] * r[j]).sum::<f64>() / m.scored.len().max(1) as f64).sqrt();
    let (mut above, mut below, mut within) = (Vec::new(), Vec::new(), Vec::new());
    for &j in m.scored.iter().step_by(stride(m.scored.len())) {
        let point = (m.displacement_m[j] * 1e3, m.velocity_mps[j] * 1e3);
        if r[j] > sigma {
            above.push(point);
        } else if r[j] < -sigma {
            below.push(point);
        } else {
            within.push(point);
        }
    }
    Figure {
        title: format!("{}: residual of the nominal over the (x, v) plane", m.file),
        x_label: "Displacement (mm)".into(),
        y_label: "Velocity (mm/s)".into(),
        series: vec![
            Series::new("residual > +1σ", above, Style::Points),
            Series::new("residual < −1σ", below, Style::Points),
            Series::new("|residual| ≤ 1σ", within, Style::Points),
        ],
        ..Default::default()
    }
}

fn residual_spectra(d: &Diagnosis, details: &Details) -> Figure {
    let mut series = Vec::new();
    let mut lines = Vec::new();
    for i in worst(d, details) {
        let m = &details.motions[i];
        let r = residual(m, &details.nominal_output[i]);
        let mut masked = vec![0.0; m.len()];
        for &j in &m.scored {
            masked[j] = r[j];
        }
        let (power, bin) = periodogram(&masked, m.dt_s);
        let top = power.iter().cloned().fold(0.0, f64::max).max(f64::MIN_POSITIVE);
        let limit = (power.len() / 2).max(2);
        let step = (limit / 2000).max(1);
        let points = (1..limit).step_by(step).map(|k| (k as f64 * bin, (power[k] / top).max(1e-12))).collect();
        series.push(Series::new(m.file.clone(), points, Style::Line));
        if lines.is_empty() {
            let f = m.omega_rad_s / TAU;
            lines = (1..=3).map(|h| (h as f64 * f, format!("{h}× excitation"))).collect();
        }
    }
    Figure {
        title: "Residual spectra of the calibrated nominal (worst recordings)".into(),
        x_label: "Frequency (Hz)".into(),
        y_label: "Power / peak".into(),
        y_log: true,
        series,
        vertical_lines: lines,
        ..Default::default()
    }
}

fn trend(d: &Diagnosis, amplitude: bool) -> Figure {
    let series = d
        .location
        .trends
        .iter()
        .map(|t| {
            let points = d
                .location
                .recordings
                .iter()
                .filter(|r| r.config == t.config)
                .map(|r| (if amplitude { r.amplitude_m * 1e3 } else { r.frequency_hz }, r.nrmse_fitted))
                .collect();
            Series::new(t.config.clone(), points, Style::Points)
        })
        .collect();
    Figure {
        title: format!(
            "Residual NRMSE of the calibrated nominal vs {}",
            if amplitude { "amplitude" } else { "frequency" }
        ),
        x_label: if amplitude { "Displacement amplitude (mm)".into() } else { "Excitation frequency (Hz)".into() },
        y_label: "NRMSE".into(),
        series,
        ..Default::default()
    }
}

fn overlay(details: &Details, i: usize) -> Figure {
    let m = &details.motions[i];
    // The last two cycles (or the last second of a non-periodic record).
    let span =
        (2.0 * TAU / m.omega_rad_s).min(m.time_s[m.len() - 1] - m.time_s[0]).min(1.0f64.max(TAU / m.omega_rad_s));
    let t_end = m.time_s[m.len() - 1];
    let pick = |y: &[f64]| {
        (0..m.len()).filter(|&j| m.time_s[j] >= t_end - span).map(|j| (m.time_s[j], y[j])).collect::<Vec<_>>()
    };
    Figure {
        title: format!("{}: recorded, calibrated nominal and augmented force", m.file),
        x_label: "Time (s)".into(),
        y_label: output_label(m).into(),
        series: vec![
            Series::new("recorded", pick(&m.output), Style::Points),
            Series::new("calibrated nominal", pick(&details.nominal_output[i]), Style::Dashed),
            Series::new("augmented", pick(&details.augmented_output[i]), Style::Line),
        ],
        ..Default::default()
    }
}

fn candidates_figure(d: &Diagnosis) -> Figure {
    let first: Vec<_> = d.candidates.iter().filter(|c| c.step == 1).collect();
    let metric = |c: &crate::ident::diagnose::CandidateScore| {
        if c.nrmse_validation.is_finite() { c.nrmse_validation } else { c.nrmse }
    };
    let held_out = first.first().is_some_and(|c| c.nrmse_validation.is_finite());
    let bars: Vec<(f64, f64)> = first.iter().enumerate().map(|(k, c)| (k as f64, metric(c))).collect();
    let nominal = if held_out { d.fit.nrmse_nominal_validation } else { d.fit.nrmse_nominal };
    Figure {
        title: format!(
            "Step 1: each candidate added to the calibrated nominal ({} NRMSE)",
            if held_out { "held-out" } else { "fitting" }
        ),
        x_label: "Candidate effect".into(),
        y_label: "NRMSE".into(),
        series: vec![Series::new("nominal + effect", bars, Style::Bars)],
        horizontal_lines: vec![(nominal, "calibrated nominal".into())],
        categories: first.iter().map(|c| c.effects.last().copied().unwrap_or("").to_string()).collect(),
        ..Default::default()
    }
}

/// The improved device model: the augmented model's parameters with intervals, and a
/// `[parameters]` block in the job-file format (normal distributions whose 95% intervals
/// are the identified ones) for the quarter and airframe studies.
pub fn device_toml(campaign: &Campaign, d: &Diagnosis) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# Device model identified by `nrev diagnose` on campaign \"{}\" (nrev {}, git {}).",
        campaign.name,
        env!("CARGO_PKG_VERSION"),
        crate::store::Provenance::this_build().revision_label()
    );
    let _ = writeln!(
        out,
        "# NRMSE on held-out recordings: nominal {} -> augmented {}.",
        cell(d.fit.nrmse_nominal_validation),
        cell(d.fit.nrmse_augmented_validation)
    );
    let _ = writeln!(out, "\n[device]\nnominal_model = \"{}\"", d.augmented.model);
    let names: Vec<String> = d.effects.iter().map(|e| format!("\"{}\"", e.name)).collect();
    let _ = writeln!(out, "effects = [{}]", names.join(", "));
    if let (Some(f), Some(ci)) = (d.augmented.friction_n, d.augmented.friction_ci95) {
        let _ = writeln!(out, "friction_n = {f}\nfriction_n_ci95 = [{}, {}]", ci[0], ci[1]);
    }
    for c in &d.augmented.configs {
        let _ = writeln!(
            out,
            "\n[device.config.\"{}\"]\ninertance_kg = {}\ninertance_kg_ci95 = [{}, {}]",
            c.name, c.inertance_kg, c.inertance_ci95[0], c.inertance_ci95[1]
        );
    }
    for e in &d.effects {
        let _ = writeln!(out, "\n[device.{}]", e.name);
        for (name, value) in &e.params {
            let ci = e.ci95[name];
            let _ = writeln!(out, "{name} = {value}\n{name}_ci95 = [{}, {}]", ci[0], ci[1]);
        }
    }
    let friction = d.augmented.friction_n.zip(d.augmented.friction_ci95).or_else(|| {
        d.effects.iter().find(|e| e.name == "coulomb_friction").map(|e| (e.params["friction_n"], e.ci95["friction_n"]))
    });
    let _ = writeln!(
        out,
        "\n# Paste into a job file: the bench friction as the study's friction uncertainty.\n[parameters]"
    );
    if let Some((f, ci)) = friction {
        let _ = writeln!(
            out,
            "friction_n = {{ distribution = \"normal\", mean = {f}, std = {} }}",
            ((ci[1] - ci[0]) / (2.0 * 1.959_963_984_540_054)).max(f64::MIN_POSITIVE)
        );
    }
    for e in d.effects.iter().filter(|e| e.name != "coulomb_friction") {
        let _ = writeln!(out, "# {} is not an input of the quarter model: see [device.{}] above.", e.name, e.name);
    }
    out
}

fn interval(ci: [f64; 2]) -> String {
    format!("[{}, {}]", cell(ci[0]), cell(ci[1]))
}

/// Write the report, figures, JSON and device model into `out`.
pub fn write(campaign: &Campaign, d: &Diagnosis, details: &Details, out: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(out).map_err(|e| anyhow::anyhow!("creating {}: {e}", out.display()))?;
    let mut doc = Document { title: format!("nrev diagnose: {}", campaign.name), blocks: Vec::new() };
    let n_validation = details.roles.iter().filter(|r| **r == Role::Validation).count();
    doc.push(Block::Paragraph(format!(
        "{} recordings: {} for fitting, {} held out. Nominal model {}; NRMSE = RMS of (recorded − model)/RMS force over the scored samples (away from velocity reversals, after the first 5% of each record).",
        details.motions.len(),
        details.motions.len() - n_validation,
        n_validation,
        d.nominal.model
    )));
    let table = |rows: Vec<Vec<String>>| Block::Table(rows[0].clone(), rows[1..].to_vec());
    doc.push(Block::Heading(1, "1. Calibrated nominal".into()));
    let mut rows = vec![["configuration", "campaign.toml b (kg)", "fitted b (kg)", "95%"].map(String::from).to_vec()];
    rows.extend(
        d.nominal.configs.iter().map(|c| {
            vec![c.name.clone(), cell(c.nominal_inertance_kg), cell(c.inertance_kg), interval(c.inertance_ci95)]
        }),
    );
    doc.push(table(rows));
    if let (Some(f), Some(ci)) = (d.nominal.friction_n, d.nominal.friction_ci95) {
        doc.push(Block::Paragraph(format!("Coulomb friction {} N, 95% {}.", cell(f), interval(ci))));
    }
    doc.push(Block::Heading(1, "2. Where the residual lives".into()));
    doc.push(Block::List(d.location.summary.clone()));
    let mut rows = vec![
        [
            "file",
            "config",
            "f (Hz)",
            "NRMSE",
            "reversal E/n",
            "peak x E/n",
            "peak a E/n",
            "harmonic power",
            "off-harmonic peak (Hz)",
        ]
        .map(String::from)
        .to_vec(),
    ];
    for r in &d.location.recordings {
        rows.push(vec![
            r.file.clone(),
            r.config.clone(),
            cell(r.frequency_hz),
            cell(r.nrmse_fitted),
            format!("{:.2}/{:.2}", r.reversal_share[0], r.reversal_share[1]),
            format!("{:.2}/{:.2}", r.peak_displacement_share[0], r.peak_displacement_share[1]),
            format!("{:.2}/{:.2}", r.peak_accel_share[0], r.peak_accel_share[1]),
            format!("{:.0}%", 100.0 * r.harmonic_power_share),
            cell(r.residual_peak_hz),
        ]);
    }
    doc.push(table(rows));
    doc.push(Block::Heading(1, "3. Physics left out".into()));
    if d.effects.is_empty() {
        doc.push(Block::Paragraph("No missing physics: no candidate beats the calibrated nominal beyond the noise (ΔBIC < −10 and a held-out improvement beyond three standard errors).".into()));
    }
    let mut rows = vec![
        ["effect", "parameter", "value", "95%", "ΔBIC", "held-out RSS ratio", "indistinguishable from"]
            .map(String::from)
            .to_vec(),
    ];
    for e in &d.effects {
        for (k, (name, value)) in e.params.iter().enumerate() {
            rows.push(vec![
                if k == 0 { e.name.to_string() } else { String::new() },
                name.to_string(),
                cell(*value),
                interval(e.ci95[name]),
                if k == 0 { cell(e.evidence.delta_bic) } else { String::new() },
                if k == 0 { cell(e.evidence.validation_rss_ratio) } else { String::new() },
                if k == 0 { e.evidence.indistinguishable_from.join(", ") } else { String::new() },
            ]);
        }
    }
    if !d.effects.is_empty() {
        doc.push(table(rows));
    }
    let mut rows =
        vec![["step", "model", "NRMSE fit", "NRMSE held out", "ΔBIC", "beats current"].map(String::from).to_vec()];
    for c in &d.candidates {
        rows.push(vec![
            c.step.to_string(),
            c.effects.join(" + "),
            cell(c.nrmse),
            cell(c.nrmse_validation),
            cell(c.delta_bic),
            if c.better { "yes" } else { "no" }.into(),
        ]);
    }
    doc.push(Block::Heading(2, "Candidates tried".into()));
    doc.push(table(rows));
    doc.push(Block::Heading(1, "4. The fit, before and after".into()));
    let f = &d.fit;
    doc.push(Block::Table(
        ["", "fitting recordings", "held-out recordings"].map(String::from).to_vec(),
        vec![
            vec!["calibrated nominal".into(), cell(f.nrmse_nominal), cell(f.nrmse_nominal_validation)],
            vec!["augmented".into(), cell(f.nrmse_augmented), cell(f.nrmse_augmented_validation)],
        ],
    ));
    let mut rows = vec![["file", "role", "NRMSE nominal", "NRMSE augmented"].map(String::from).to_vec()];
    rows.extend(
        f.recordings
            .iter()
            .map(|r| vec![r.file.clone(), r.role.into(), cell(r.nrmse_nominal), cell(r.nrmse_augmented)]),
    );
    doc.push(table(rows));
    doc.push(Block::Paragraph("The improved device model is in device.toml: parameters with 95% intervals, and a [parameters] block for job files.".into()));
    doc.push(Block::Heading(1, "Figures".into()));
    let mut figures = vec![
        ("residual_phase".to_string(), "Residual vs cycle phase".to_string(), residual_vs_phase(d, details)),
        ("residual_spectra".into(), "Residual spectra".into(), residual_spectra(d, details)),
        ("residual_vs_frequency".into(), "Residual vs frequency".into(), trend(d, false)),
        ("residual_vs_amplitude".into(), "Residual vs amplitude".into(), trend(d, true)),
        ("candidates".into(), "Candidates at step 1".into(), candidates_figure(d)),
    ];
    for (rank, i) in worst(d, details).into_iter().enumerate() {
        let file = &details.motions[i].file;
        figures.push((format!("worst{}_overlay", rank + 1), format!("{file}: force overlay"), overlay(details, i)));
        figures.push((
            format!("worst{}_loop_fx", rank + 1),
            format!("{file}: force–displacement loop"),
            force_loop(details, i, false),
        ));
        figures.push((
            format!("worst{}_loop_fv", rank + 1),
            format!("{file}: force–velocity loop"),
            force_loop(details, i, true),
        ));
        figures.push((
            format!("worst{}_xv", rank + 1),
            format!("{file}: residual over the (x, v) plane"),
            residual_plane(details, i),
        ));
    }
    for (stem, caption, figure) in figures {
        figure.save(&out.join(&stem))?;
        doc.push(Block::Figure { stem, caption });
    }
    std::fs::write(out.join("diagnose.md"), doc.markdown())?;
    std::fs::write(out.join("diagnose.html"), doc.html(out)?)?;
    std::fs::write(out.join("diagnose.json"), serde_json::to_string_pretty(d)?)?;
    std::fs::write(out.join("device.toml"), device_toml(campaign, d))?;
    Ok(())
}
