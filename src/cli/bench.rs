//! `nrev bench calibrate CAMPAIGN`: calibrate inertance and friction from bench
//! recordings, with figures under `reports/<campaign>/`.

use super::Failure;
use crate::ident::{calibrate, campaign, location};
use crate::report::bench_figures;
use crate::report::cell::cell;
use crate::report::document::{Block, Document};
use clap::{Args, Subcommand};
use std::path::{Path, PathBuf};

/// `nrev bench ...`
#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// Fit inertance and friction per recording and per configuration.
    Calibrate(CalibrateArgs),
}

/// Arguments of `nrev bench calibrate`.
#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// Campaign folder (campaign.toml and CSV recordings).
    campaign: PathBuf,
    /// Print the calibration as JSON.
    #[arg(long)]
    json: bool,
    /// Output folder for figures and the calibration report [default: reports/<campaign>].
    #[arg(long)]
    out: Option<PathBuf>,
}

/// Run `nrev bench ...`.
pub fn run(command: &BenchCommand) -> Result<(), Failure> {
    let BenchCommand::Calibrate(args) = command;
    let campaign = campaign::load(&args.campaign).map_err(Failure::input)?;
    for r in &campaign.recordings {
        for w in &r.warnings {
            eprintln!("warning: {w}");
        }
    }
    let calibration = calibrate::calibrate(&campaign).map_err(Failure::input)?;
    let location = location::locate(&campaign, &calibration);
    let out = args.out.clone().unwrap_or_else(|| Path::new("reports").join(&campaign.name));
    write_report(&campaign, &calibration, &location, &out).map_err(Failure::runtime)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&output(&calibration, &location)).map_err(Failure::runtime)?);
    } else {
        print!("{}", super::table::render(&config_rows(&calibration)));
        println!();
        print!("{}", super::table::render(&recording_rows(&calibration)));
        println!("figures and calibration.md in {}", out.display());
    }
    Ok(())
}

/// The JSON document: the calibration's `configs` and `recordings`, plus `location`.
fn output(c: &calibrate::Calibration, l: &location::Location) -> serde_json::Value {
    let mut value = serde_json::to_value(c).expect("calibration serialises");
    value["location"] = serde_json::to_value(l).expect("location serialises");
    value
}

fn interval(ci: [f64; 2]) -> String {
    format!("[{}, {}]", cell(ci[0]), cell(ci[1]))
}

fn config_rows(c: &calibrate::Calibration) -> Vec<Vec<String>> {
    let mut rows = vec![
        ["config", "recordings", "nominal b (kg)", "b (kg)", "b 95%", "f_f (N)", "f_f 95%", "NRMSE"]
            .map(String::from)
            .to_vec(),
    ];
    for k in &c.configs {
        rows.push(vec![
            k.name.clone(),
            k.n_recordings.to_string(),
            cell(k.nominal_inertance_kg),
            cell(k.inertance_kg),
            interval(k.inertance_ci95),
            cell(k.friction_n),
            interval(k.friction_ci95),
            cell(k.nrmse),
        ]);
    }
    rows
}

fn recording_rows(c: &calibrate::Calibration) -> Vec<Vec<String>> {
    let mut rows = vec![
        ["file", "config", "f (Hz)", "amplitude (mm)", "f_f (N)", "b (kg)", "NRMSE nominal", "kinematics"]
            .map(String::from)
            .to_vec(),
    ];
    for r in &c.recordings {
        rows.push(vec![
            r.file.clone(),
            r.config.clone(),
            cell(r.frequency_hz),
            cell(r.amplitude_m * 1e3),
            cell(r.friction_n),
            cell(r.inertance_kg),
            cell(r.nrmse),
            r.kinematics.to_string(),
        ]);
    }
    rows
}

fn write_report(
    campaign: &campaign::Campaign,
    c: &calibrate::Calibration,
    l: &location::Location,
    out: &Path,
) -> anyhow::Result<()> {
    std::fs::create_dir_all(out).map_err(|e| anyhow::anyhow!("creating {}: {e}", out.display()))?;
    let mut doc = Document { title: format!("nrev bench calibration: {}", campaign.name), blocks: Vec::new() };
    doc.push(Block::Paragraph(format!(
        "Model f = b·a + f_f·sign(v) fitted by least squares on the samples away from velocity reversals (|v| > 1% of its peak); nominal model {} with f_f = {} N. NRMSE = RMS residual / RMS force.",
        campaign.model.name(), campaign.friction_n
    )));
    let table = |rows: Vec<Vec<String>>| Block::Table(rows[0].clone(), rows[1..].to_vec());
    doc.push(Block::Heading(1, "Configurations".into()));
    doc.push(table(config_rows(c)));
    doc.push(Block::Heading(1, "Recordings".into()));
    doc.push(table(recording_rows(c)));
    doc.push(Block::Heading(1, "Where the residual lives".into()));
    doc.push(Block::Paragraph(
        "Residual of each configuration's fitted model, worst recording first: its NRMSE, the share of residual energy near velocity reversal (|v| < 0.2 v_max) and near peak acceleration (|a| > 0.8 a_max) against the share of samples there (equal for a white residual), and its harmonics of the excitation relative to the force amplitude.".into(),
    ));
    let mut rows = vec![
        [
            "file",
            "NRMSE fitted",
            "reversal energy / samples",
            "peak accel energy / samples",
            "harmonics 1–5 (% of force)",
        ]
        .map(String::from)
        .to_vec(),
    ];
    for r in &l.recordings {
        rows.push(vec![
            r.file.clone(),
            cell(r.nrmse_fitted),
            format!("{:.2} / {:.2}", r.reversal_share[0], r.reversal_share[1]),
            format!("{:.2} / {:.2}", r.peak_accel_share[0], r.peak_accel_share[1]),
            r.harmonics_rel.iter().map(|h| format!("{:.2}", 100.0 * h)).collect::<Vec<_>>().join(", "),
        ]);
    }
    doc.push(table(rows));
    if !l.trends.is_empty() {
        let mut rows = vec![["config", "ρ(NRMSE, frequency)", "ρ(NRMSE, amplitude)"].map(String::from).to_vec()];
        rows.extend(l.trends.iter().map(|t| vec![t.config.clone(), cell(t.rho_frequency), cell(t.rho_amplitude)]));
        doc.push(table(rows));
    }
    let warnings: Vec<String> = c.recordings.iter().flat_map(|r| r.warnings.clone()).collect();
    if !warnings.is_empty() {
        doc.push(Block::Heading(1, "Warnings".into()));
        doc.push(Block::List(warnings));
    }
    doc.push(Block::Heading(1, "Figures".into()));
    let mut figures = vec![
        (
            "fig9_friction".to_string(),
            "Friction vs frequency per amplitude".to_string(),
            bench_figures::friction_vs_frequency(c),
        ),
        (
            "fig10_force".to_string(),
            "Force amplitude vs frequency, measured and model".to_string(),
            bench_figures::force_vs_frequency(c, campaign),
        ),
    ];
    if let Some(worst) = l.recordings.first().and_then(|w| campaign.recordings.iter().position(|r| r.file == w.file)) {
        figures.push((
            "residual_vs_velocity".into(),
            "Residual vs velocity, worst recording".into(),
            bench_figures::residual_vs_velocity(c, campaign, worst),
        ));
    }
    for (i, r) in campaign.recordings.iter().enumerate() {
        let stem = Path::new(&r.file)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| format!("recording{i}"));
        figures.push((
            format!("loop_{stem}_fx"),
            format!("{}: force vs displacement", r.file),
            bench_figures::force_loop(c, campaign, i, false),
        ));
        figures.push((
            format!("loop_{stem}_fv"),
            format!("{}: force vs velocity", r.file),
            bench_figures::force_loop(c, campaign, i, true),
        ));
    }
    for (stem, caption, figure) in figures {
        figure.save(&out.join(&stem))?;
        doc.push(Block::Figure { stem, caption });
    }
    std::fs::write(out.join("calibration.md"), doc.markdown())?;
    std::fs::write(out.join("calibration.html"), doc.html(out)?)?;
    std::fs::write(out.join("calibration.json"), serde_json::to_string_pretty(&output(c, l))?)?;
    Ok(())
}
