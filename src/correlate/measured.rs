//! Measured datasets as accelerance FRFs (m/s² per N) between the sensors and the
//! excitation points of the contract, from UFF dataset 58 files or CSV time histories.
//!
//! - **UFF**: function type 4 records are FRFs, type 6 their coherence; other functions are
//!   skipped with a warning. The numerator must be acceleration (specific data type 12),
//!   velocity (11) or displacement (8), multiplied by $(i\omega)^k$ into accelerance; the
//!   denominator a force (13 or 9). A units label that names a unit other than the
//!   contract's is an error (mismatched units), as is a record whose response or reference
//!   is not in the sensor map, a duplicated pair, or records of one file on different lines.
//! - **CSV**: a time column and one column per channel (sensor or excitation name), uniform
//!   sampling; H1 and coherence by [`super::welch`].
//!
//! Every sensor and excitation must be measured by some dataset (a missing channel is an
//! error).

use super::contract::{DatasetSpec, Role, TestSpec, accel_units, force_units, unit_factor};
use super::error::{Error, Result};
use super::uff58::{self, Record58};
use super::welch::{Welch, h1};
use num_complex::Complex64;

/// One measured FRF.
#[derive(Debug, Clone, PartialEq)]
pub struct Frf {
    /// Sensor index in the contract.
    pub sensor: usize,
    /// Excitation index in the contract.
    pub excitation: usize,
    /// Accelerance on the dataset's lines (m/s² per N), along the contract's directions.
    pub accelerance: Vec<Complex64>,
    /// Coherence on the same lines, if known.
    pub coherence: Option<Vec<f64>>,
}

/// One dataset, loaded.
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    /// File name as listed.
    pub file: String,
    /// Role.
    pub role: Role,
    /// RMS force level (N), if given.
    pub level_n: Option<f64>,
    /// Frequency lines (Hz).
    pub frequencies_hz: Vec<f64>,
    /// FRFs.
    pub frfs: Vec<Frf>,
    /// Welch averages (CSV datasets).
    pub n_averages: Option<usize>,
    /// Non-fatal findings.
    pub warnings: Vec<String>,
}

fn is_csv(path: &std::path::Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv"))
}

/// Load every dataset of the contract.
///
/// # Errors
/// [`Error::Data`] naming file, dataset and field; a channel that no dataset measures.
pub fn load(spec: &TestSpec) -> Result<Vec<Dataset>> {
    let mut out = Vec::with_capacity(spec.datasets.len());
    for d in &spec.datasets {
        let dataset = if is_csv(&d.path) { load_csv(spec, d)? } else { load_uff(spec, d)? };
        out.push(dataset);
    }
    for (k, s) in spec.sensors.iter().enumerate() {
        if !out.iter().any(|d| d.frfs.iter().any(|f| f.sensor == k)) {
            return Err(Error::Contract {
                path: spec.toml_path.clone(),
                line: 0,
                message: format!("sensor `{}` (grid {}): no dataset measures it (missing channel)", s.name, s.grid),
            });
        }
    }
    for (k, e) in spec.excitations.iter().enumerate() {
        if !out.iter().any(|d| d.frfs.iter().any(|f| f.excitation == k)) {
            return Err(Error::Contract {
                path: spec.toml_path.clone(),
                line: 0,
                message: format!("excitation `{}` (grid {}): no dataset measures it (missing channel)", e.name, e.grid),
            });
        }
    }
    Ok(out)
}

fn band_of(spec: &TestSpec) -> [f64; 2] {
    spec.band_hz.unwrap_or([0.0, f64::INFINITY])
}

/// The contract point a UFF node/direction names, with the sign of the record's direction.
fn point_of(points: &[super::contract::Point], node: i64, direction: i32) -> Option<(usize, f64)> {
    let axis = direction.unsigned_abs() as u8;
    points
        .iter()
        .position(|p| p.node == node && (p.axis == axis || (p.axis == 0 && axis <= 3)))
        .map(|k| (k, if direction < 0 { -1.0 } else { 1.0 }))
}

fn load_uff(spec: &TestSpec, d: &DatasetSpec) -> Result<Dataset> {
    let records = uff58::read(&d.path)?;
    let path = &d.path;
    let at = |r: &Record58| format!("dataset {} (line {})", r.index, r.line);
    let mut warnings = Vec::new();
    let mut frfs: Vec<Frf> = Vec::new();
    let mut coherences: Vec<(usize, usize, Vec<f64>, Vec<f64>)> = Vec::new();
    let mut lines: Option<(Vec<f64>, String)> = None;
    let band = band_of(spec);
    for r in &records {
        if !matches!(r.function_type, 4 | 6) {
            warnings.push(format!(
                "{}: {}: function type {} is not an FRF (4) or a coherence (6); skipped",
                d.file,
                at(r),
                r.function_type
            ));
            continue;
        }
        if !matches!(r.abscissa_axis.data_type, 0 | 18) {
            return Err(Error::data(
                path,
                at(r),
                "record 8 field 1 (abscissa specific data type)",
                format!("{}: the abscissa must be frequency (18)", r.abscissa_axis.data_type),
            ));
        }
        for (what, dir) in [("response", r.response_direction), ("reference", r.reference_direction)] {
            if !(1..=3).contains(&dir.unsigned_abs()) {
                return Err(Error::data(
                    path,
                    at(r),
                    format!("record 6 field {} ({what} direction)", if what == "response" { 7 } else { 10 }),
                    format!("{dir}: only translations ±1..±3 (X, Y, Z) are supported"),
                ));
            }
        }
        let (sensor, s_sign) = point_of(&spec.sensors, r.response_node, r.response_direction).ok_or_else(|| {
            Error::data(
                path,
                at(r),
                "record 6 fields 6-7 (response node, direction)",
                format!(
                    "node {} direction {:+} is not in the sensor map of {}",
                    r.response_node,
                    r.response_direction,
                    spec.toml_path.display()
                ),
            )
        })?;
        let (excitation, e_sign) =
            point_of(&spec.excitations, r.reference_node, r.reference_direction).ok_or_else(|| {
                Error::data(
                    path,
                    at(r),
                    "record 6 fields 9-10 (reference node, direction)",
                    format!(
                        "node {} direction {:+} is not an excitation of {}",
                        r.reference_node,
                        r.reference_direction,
                        spec.toml_path.display()
                    ),
                )
            })?;
        let keep: Vec<usize> =
            (0..r.abscissa.len()).filter(|&k| r.abscissa[k] >= band[0] && r.abscissa[k] <= band[1]).collect();
        if keep.len() < 8 {
            return Err(Error::data(
                path,
                at(r),
                "record 12 (abscissa)",
                format!("{} lines in the identification band {:?} Hz; at least 8 are needed", keep.len(), band),
            ));
        }
        let f: Vec<f64> = keep.iter().map(|&k| r.abscissa[k]).collect();
        match &lines {
            None => lines = Some((f.clone(), at(r))),
            Some((first, where_first)) => {
                let df = (first[first.len() - 1] - first[0]) / first.len() as f64;
                if first.len() != f.len() || first.iter().zip(&f).any(|(a, b)| (a - b).abs() > 1e-6 * df.max(1e-12)) {
                    return Err(Error::data(
                        path,
                        at(r),
                        "record 7 (abscissa)",
                        format!("its frequency lines differ from those of {where_first}"),
                    ));
                }
            }
        }
        if r.function_type == 6 {
            coherences.push((sensor, excitation, keep.iter().map(|&k| r.values[k].re).collect(), f));
            continue;
        }
        let k_power = match r.numerator.data_type {
            0 | 12 => 0,
            11 => 1,
            8 => 2,
            other => {
                return Err(Error::data(
                    path,
                    at(r),
                    "record 9 field 1 (ordinate specific data type)",
                    format!("{other}: the FRF numerator must be acceleration (12), velocity (11) or displacement (8)"),
                ));
            }
        };
        if !matches!(r.denominator.data_type, 0 | 9 | 13) {
            return Err(Error::data(
                path,
                at(r),
                "record 10 field 1 (denominator specific data type)",
                format!("{}: the FRF denominator must be a force (13 or 9)", r.denominator.data_type),
            ));
        }
        if k_power == 0
            && let Some((name, _)) = unit_factor(accel_units(), &r.numerator.units)
            && name != spec.units.accel_name
        {
            return Err(Error::data(
                path,
                at(r),
                "record 9 field 6 (units label)",
                format!(
                    "`{}` but {} declares units.acceleration = \"{}\" (mismatched units)",
                    r.numerator.units,
                    spec.toml_path.display(),
                    spec.units.accel_name
                ),
            ));
        }
        if let Some((name, _)) = unit_factor(force_units(), &r.denominator.units)
            && name != spec.units.force_name
        {
            return Err(Error::data(
                path,
                at(r),
                "record 10 field 6 (units label)",
                format!(
                    "`{}` but {} declares units.force = \"{}\" (mismatched units)",
                    r.denominator.units,
                    spec.toml_path.display(),
                    spec.units.force_name
                ),
            ));
        }
        if frfs.iter().any(|x| x.sensor == sensor && x.excitation == excitation) {
            return Err(Error::data(
                path,
                at(r),
                "record 6 (response, reference)",
                format!(
                    "a second FRF for sensor `{}` and excitation `{}`",
                    spec.sensors[sensor].name, spec.excitations[excitation].name
                ),
            ));
        }
        let numerator_si = if k_power == 0 { spec.units.accel_mps2 } else { spec.units.length_m };
        let scale = s_sign * e_sign * numerator_si / spec.units.force_n;
        let accelerance = keep
            .iter()
            .map(|&k| {
                let iw = Complex64::new(0.0, std::f64::consts::TAU * r.abscissa[k]);
                r.values[k] * scale * iw.powi(k_power)
            })
            .collect();
        frfs.push(Frf { sensor, excitation, accelerance, coherence: None });
    }
    for (sensor, excitation, c, _) in coherences {
        if let Some(f) = frfs.iter_mut().find(|f| f.sensor == sensor && f.excitation == excitation) {
            f.coherence = Some(c);
        }
    }
    let Some((frequencies_hz, _)) = lines.filter(|_| !frfs.is_empty()) else {
        return Err(Error::data(path, "file", "dataset 58", "no FRF (dataset 58, function type 4) in the file"));
    };
    Ok(Dataset {
        file: d.file.clone(),
        role: d.role,
        level_n: d.level_n,
        frequencies_hz,
        frfs,
        n_averages: None,
        warnings,
    })
}

fn load_csv(spec: &TestSpec, d: &DatasetSpec) -> Result<Dataset> {
    let path = &d.path;
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io { path: path.clone(), source })?;
    let mut rows = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = rows.next().ok_or_else(|| Error::data(path, "file", "header", "empty file"))?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let time = names.iter().position(|n| *n == d.time_column).ok_or_else(|| {
        Error::data(
            path,
            "row 1",
            format!("column `{}`", d.time_column),
            format!("no time column (header: {})", names.join(", ")),
        )
    })?;
    let mut forces = Vec::new();
    let mut responses = Vec::new();
    for (c, name) in names.iter().enumerate() {
        if c == time {
            continue;
        }
        if let Some(k) = spec.excitations.iter().position(|e| e.name == *name) {
            forces.push((c, k));
        } else if let Some(k) = spec.sensors.iter().position(|s| s.name == *name) {
            responses.push((c, k));
        } else {
            return Err(Error::data(
                path,
                "row 1",
                format!("column `{name}`"),
                format!("not a sensor or excitation of {}", spec.toml_path.display()),
            ));
        }
    }
    if forces.is_empty() {
        return Err(Error::data(path, "row 1", "header", "no excitation (force) column: missing channel"));
    }
    if responses.is_empty() {
        return Err(Error::data(path, "row 1", "header", "no sensor (acceleration) column: missing channel"));
    }
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    for (number, line) in rows {
        let row = number + 1;
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != names.len() {
            return Err(Error::data(
                path,
                format!("row {row}"),
                "cells",
                format!("{} cells, the header has {}", cells.len(), names.len()),
            ));
        }
        for (c, cell) in cells.iter().enumerate() {
            let v: f64 = cell.trim().parse().map_err(|_| {
                Error::data(
                    path,
                    format!("row {row}"),
                    format!("column `{}`", names[c]),
                    format!("`{}` is not a number", cell.trim()),
                )
            })?;
            if !v.is_finite() {
                return Err(Error::data(
                    path,
                    format!("row {row}"),
                    format!("column `{}`", names[c]),
                    format!("{v} is not finite"),
                ));
            }
            columns[c].push(v);
        }
    }
    let t = &columns[time];
    if t.len() < 2 {
        return Err(Error::data(path, "file", "rows", "fewer than two samples"));
    }
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    for (k, w) in t.windows(2).enumerate() {
        if !(w[1] > w[0]) {
            return Err(Error::data(
                path,
                format!("row {}", k + 3),
                format!("column `{}`", d.time_column),
                format!("{} after {}: time does not increase", w[1], w[0]),
            ));
        }
        if ((w[1] - w[0]) - dt).abs() > 0.01 * dt {
            return Err(Error::data(
                path,
                format!("row {}", k + 3),
                format!("column `{}`", d.time_column),
                format!("step {:.6e} s against a mean of {dt:.6e} s: Welch needs uniform sampling", w[1] - w[0]),
            ));
        }
    }
    let inputs: Vec<Vec<f64>> =
        forces.iter().map(|(c, _)| columns[*c].iter().map(|v| v * spec.units.force_n).collect()).collect();
    let outputs: Vec<Vec<f64>> =
        responses.iter().map(|(c, _)| columns[*c].iter().map(|v| v * spec.units.accel_mps2).collect()).collect();
    let est = h1(dt, &inputs, &outputs, Welch { segment: d.segment, overlap: d.overlap }, band_of(spec))
        .map_err(|m| Error::data(path, "file", "time histories", m))?;
    let mut frfs = Vec::new();
    for (j, (_, sensor)) in responses.iter().enumerate() {
        for (a, (_, excitation)) in forces.iter().enumerate() {
            frfs.push(Frf {
                sensor: *sensor,
                excitation: *excitation,
                accelerance: est.frf.iter().map(|line| line[j][a]).collect(),
                coherence: Some(est.coherence.iter().map(|line| line[j]).collect()),
            });
        }
    }
    Ok(Dataset {
        file: d.file.clone(),
        role: d.role,
        level_n: d.level_n,
        frequencies_hz: est.frequencies_hz,
        frfs,
        n_averages: Some(est.n_averages),
        warnings: Vec::new(),
    })
}
