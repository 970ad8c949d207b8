//! Bench campaigns: a folder with `campaign.toml` and CSV recordings, read and checked.
//!
//! ```toml
//! name = "rollvis"                  # optional, default: the folder name
//! [nominal]
//! model = "inerter_coulomb"         # force = b·a + f_f·sign(v)   (or "inertia": force = m·a)
//! friction_n = 500.0
//! [columns]                         # optional remapping and scaling
//! time = "t"
//! displacement = "position_m"
//! force = "force_n"
//! force_scale = 1.0
//! displacement_scale = 1.0
//! [drive]                           # optional: which channel the test drives
//! input = "displacement"            # (default) the load cell reads the response;
//!                                   # "force": a shaker drives force, the displacement responds
//! [[config]]
//! name = "2-disc"
//! inertance_kg = 1030.0             # nominal design value
//! [[recording]]
//! file = "2disc_5hz.csv"
//! config = "2-disc"
//! role = "validation"               # optional: "fit" or "validation" (see `nrev diagnose`)
//! ```
//!
//! Each CSV has a header row with at least the time, displacement and force columns
//! (by default `time_s,displacement_m,force_n`); other columns are ignored. Time must
//! increase strictly; NaN or unparsable cells are errors naming file and row; gaps
//! (a step over 1.5× the median) and clipped channels (over 1% of samples at the extreme
//! value) are warnings. `[columns] exclude = "pulse_index"` names a column whose nonzero
//! rows are kept for the kinematics but left out of every fit and score (e.g. external
//! disturbances the force model does not include); files without that column exclude
//! nothing.

use super::error::{Error, Result};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The nominal model of a campaign.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NominalModel {
    /// force = b·a + f_f·sign(v).
    InerterCoulomb,
    /// force = m·a.
    Inertia,
}

impl NominalModel {
    /// Name as written in campaign.toml.
    pub fn name(self) -> &'static str {
        match self {
            NominalModel::InerterCoulomb => "inerter_coulomb",
            NominalModel::Inertia => "inertia",
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCampaign {
    name: Option<String>,
    nominal: RawNominal,
    #[serde(default)]
    columns: Columns,
    #[serde(default)]
    drive: RawDrive,
    #[serde(rename = "config", default)]
    configs: Vec<Config>,
    #[serde(rename = "recording", default)]
    recordings: Vec<RawRecording>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawNominal {
    model: NominalModel,
    #[serde(default)]
    friction_n: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDrive {
    #[serde(default)]
    input: Drive,
}

/// Which channel of a test is driven (the input); the other is the response.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Drive {
    /// The displacement is prescribed and the load cell reads the force (the paper's bench).
    #[default]
    Displacement,
    /// The force is applied (a shaker) and the displacement responds.
    Force,
}

/// Column names and scales of the CSV files.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Columns {
    /// Time column (s after scaling).
    pub time: String,
    /// Displacement column.
    pub displacement: String,
    /// Force column.
    pub force: String,
    /// Factor to seconds.
    pub time_scale: f64,
    /// Factor to metres.
    pub displacement_scale: f64,
    /// Factor to newtons.
    pub force_scale: f64,
    /// Optional column whose nonzero rows are excluded from fits and scores.
    pub exclude: Option<String>,
}

impl Default for Columns {
    fn default() -> Self {
        Self {
            time: "time_s".into(),
            displacement: "displacement_m".into(),
            force: "force_n".into(),
            time_scale: 1.0,
            displacement_scale: 1.0,
            force_scale: 1.0,
            exclude: None,
        }
    }
}

/// A device configuration (e.g. number of discs).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Name.
    pub name: String,
    /// Nominal (design) inertance (kg).
    pub inertance_kg: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRecording {
    file: String,
    config: String,
    #[serde(default)]
    role: Option<Role>,
}

/// What a recording is used for when models are compared.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// Used to fit parameters.
    Fit,
    /// Held out: used only to score fitted models.
    Validation,
}

/// One recording, loaded.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// File name as listed.
    pub file: String,
    /// Its configuration.
    pub config: String,
    /// Time (s).
    pub time_s: Vec<f64>,
    /// Displacement of the driven terminal (m).
    pub displacement_m: Vec<f64>,
    /// Measured force (N).
    pub force_n: Vec<f64>,
    /// Rows excluded from fits and scores (empty: none).
    pub excluded: Vec<bool>,
    /// Role given in campaign.toml, if any.
    pub role: Option<Role>,
    /// Non-fatal findings (gaps, clipping).
    pub warnings: Vec<String>,
}

/// A loaded campaign.
#[derive(Debug, Clone)]
pub struct Campaign {
    /// Name.
    pub name: String,
    /// Folder.
    pub dir: PathBuf,
    /// Nominal model.
    pub model: NominalModel,
    /// Which channel is driven.
    pub drive: Drive,
    /// Nominal friction (N).
    pub friction_n: f64,
    /// Configurations.
    pub configs: Vec<Config>,
    /// Recordings.
    pub recordings: Vec<Recording>,
}

/// Shortest recording accepted (samples).
const MIN_SAMPLES: usize = 64;

fn fail<T>(path: &Path, message: String) -> Result<T> {
    Err(Error::Campaign { path: path.to_path_buf(), message })
}

/// Read and check the campaign in `dir`.
pub fn load(dir: &Path) -> Result<Campaign> {
    let toml_path = dir.join("campaign.toml");
    let text = std::fs::read_to_string(&toml_path).map_err(|source| Error::Read { path: toml_path.clone(), source })?;
    let raw: RawCampaign = toml::from_str(&text).map_err(|e| {
        let line = e.span().map(|s| text[..s.start].lines().count().max(1)).unwrap_or(0);
        Error::Toml { path: toml_path.clone(), line, message: e.message().to_string() }
    })?;
    let friction_n = match (raw.nominal.model, raw.nominal.friction_n) {
        (NominalModel::InerterCoulomb, Some(f)) if f.is_finite() && f >= 0.0 => f,
        (NominalModel::InerterCoulomb, Some(f)) => {
            return fail(&toml_path, format!("nominal.friction_n = {f} must be finite and >= 0"));
        }
        (NominalModel::InerterCoulomb, None) => {
            return fail(&toml_path, "nominal.friction_n is needed by model inerter_coulomb".to_string());
        }
        (NominalModel::Inertia, _) => 0.0,
    };
    for c in &raw.configs {
        if !(c.inertance_kg.is_finite() && c.inertance_kg > 0.0) {
            return fail(
                &toml_path,
                format!("config {}: inertance_kg = {} must be finite and > 0", c.name, c.inertance_kg),
            );
        }
    }
    if raw.recordings.is_empty() {
        return fail(&toml_path, "no [[recording]] entries".to_string());
    }
    let mut recordings = Vec::new();
    for r in &raw.recordings {
        if !raw.configs.iter().any(|c| c.name == r.config) {
            return fail(
                &toml_path,
                format!("recording {} names config `{}`, which no [[config]] defines", r.file, r.config),
            );
        }
        let mut recording = read_recording(&dir.join(&r.file), &r.file, &r.config, &raw.columns)?;
        recording.role = r.role;
        recordings.push(recording);
    }
    let name = raw.name.unwrap_or_else(|| {
        dir.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "campaign".into())
    });
    Ok(Campaign {
        name,
        dir: dir.to_path_buf(),
        model: raw.nominal.model,
        drive: raw.drive.input,
        friction_n,
        configs: raw.configs,
        recordings,
    })
}

fn read_recording(path: &Path, file: &str, config: &str, columns: &Columns) -> Result<Recording> {
    let bad = |row: usize, message: String| Error::Recording { path: path.to_path_buf(), row, message };
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read { path: path.to_path_buf(), source })?;
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or_else(|| bad(0, "empty file".into()))?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let find = |wanted: &str| {
        names.iter().position(|n| *n == wanted).ok_or_else(|| {
            bad(1, format!("no column `{wanted}` in the header ({}); remap it in [columns]", names.join(", ")))
        })
    };
    let (it, ix, iff) = (find(&columns.time)?, find(&columns.displacement)?, find(&columns.force)?);
    // The exclusion column is optional per file (an undisturbed run need not carry it).
    let iexclude = columns.exclude.as_deref().and_then(|name| names.iter().position(|n| *n == name));
    let (mut t, mut x, mut f, mut excluded) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (number, line) in lines {
        let row = number + 1;
        let cells: Vec<&str> = line.split(',').collect();
        let get = |k: usize, what: &str| -> Result<f64> {
            let cell = cells.get(k).map(|c| c.trim()).ok_or_else(|| bad(row, format!("missing `{what}` cell")))?;
            let v: f64 = cell.parse().map_err(|_| bad(row, format!("`{what}` = `{cell}` is not a number")))?;
            if v.is_finite() { Ok(v) } else { Err(bad(row, format!("`{what}` is {v}"))) }
        };
        let time = get(it, &columns.time)? * columns.time_scale;
        if let Some(&last) = t.last()
            && time <= last
        {
            return Err(bad(
                row,
                format!("time {time} s does not increase (previous {last} s): duplicated or unsorted rows"),
            ));
        }
        t.push(time);
        x.push(get(ix, &columns.displacement)? * columns.displacement_scale);
        f.push(get(iff, &columns.force)? * columns.force_scale);
        if let (Some(k), Some(name)) = (iexclude, &columns.exclude) {
            excluded.push(get(k, name)? != 0.0);
        }
    }
    if t.len() < MIN_SAMPLES {
        return Err(bad(0, format!("{} samples, at least {MIN_SAMPLES} are needed", t.len())));
    }
    let mut warnings = Vec::new();
    let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let mut sorted = steps.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2];
    if let Some(k) = steps.iter().position(|&d| d > 1.5 * median) {
        let gaps = steps.iter().filter(|&&d| d > 1.5 * median).count();
        warnings.push(format!("{file}: {gaps} gaps in time (first after row {}: {:.3e} s for a {:.3e} s step); derivatives assume a uniform step", k + 2, steps[k], median));
    }
    steps.clear();
    for (name, channel) in [("displacement", &x), ("force", &f)] {
        let (lo, hi) = channel.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        let at_extreme = channel.iter().filter(|&&v| v == lo || v == hi).count();
        if hi > lo && at_extreme * 100 > channel.len() {
            warnings.push(format!(
                "{file}: {name} channel looks clipped ({at_extreme} samples at its extremes {lo} / {hi})"
            ));
        }
    }
    Ok(Recording {
        file: file.into(),
        config: config.into(),
        time_s: t,
        displacement_m: x,
        force_n: f,
        excluded,
        role: None,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const TOML: &str = "[nominal]\nmodel = \"inerter_coulomb\"\nfriction_n = 500.0\n[[config]]\nname = \"a\"\ninertance_kg = 1000.0\n\
                        [[recording]]\nfile = \"r.csv\"\nconfig = \"a\"\n";

    fn csv() -> String {
        let mut text = String::from("time_s,displacement_m,force_n\n");
        for i in 0..100 {
            text.push_str(&format!(
                "{},{:.6e},{:.3}\n",
                i as f64 * 1e-3,
                (i as f64 * 0.2).sin() * 1e-4,
                (i as f64 * 0.2).cos() * 500.0
            ));
        }
        text
    }

    #[test]
    fn loads_a_well_formed_campaign_and_flags_clipping() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("campaign.toml"), TOML).unwrap();
        let clipped: String = csv()
            .lines()
            .enumerate()
            .map(|(i, l)| {
                if i > 0 && i % 3 == 0 {
                    let mut cells: Vec<String> = l.split(',').map(String::from).collect();
                    cells[2] = "600.0".into();
                    cells.join(",") + "\n"
                } else {
                    l.to_string() + "\n"
                }
            })
            .collect();
        std::fs::write(dir.path().join("r.csv"), clipped).unwrap();
        let campaign = load(dir.path()).unwrap();
        assert_eq!(campaign.recordings[0].time_s.len(), 100);
        assert!(
            campaign.recordings[0].warnings.iter().any(|w| w.contains("clipped")),
            "{:?}",
            campaign.recordings[0].warnings
        );
    }

    proptest! {
        /// A recording mangled anywhere (a byte range replaced by arbitrary text) never
        /// panics the reader: it loads or fails with a message naming the file.
        #[test]
        fn mangled_recordings_never_panic(start in 0usize..4000, len in 0usize..40, insert in "[-0-9.,eE\\na-zN]{0,12}") {
            let dir = tempfile::tempdir().unwrap();
            std::fs::write(dir.path().join("campaign.toml"), TOML).unwrap();
            let text = csv();
            let a = start.min(text.len());
            let b = (a + len).min(text.len());
            std::fs::write(dir.path().join("r.csv"), format!("{}{}{}", &text[..a], insert, &text[b..])).unwrap();
            if let Err(e) = load(dir.path()) {
                prop_assert!(e.to_string().contains("r.csv"), "{e}");
            }
        }
    }
}
