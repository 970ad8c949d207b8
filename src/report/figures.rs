//! The report's figures, built from a study's data (see [`super::plot`] for drawing).
//!
//! - **Forcing response** (the paper's Fig. 13/14): airframe response in % of the
//!   no-inerter baseline vs hub force, one curve per level of the other grid inputs
//!   (friction bands), the frictionless inerter dashed; when random inputs vary too,
//!   the mean with its 5–95% band.
//! - **Detuning**: response vs excitation frequency on a log scale, with the coupled pole.
//! - **ECDF** of an output per group.
//! - **Sensitivity**: Sobol first-order and total indices with bootstrap intervals, or
//!   Spearman rank correlations.
//! - **Convergence** of an exceedance probability with its Wilson band.

use super::exceedance::{Threshold, convergence};
use super::plot::{Figure, Series, Style};
use super::sensitivity::{SaltelliPoint, SobolIndices, sobol_indices};
use super::study_data::{Group, StudyData};
use crate::numeric::rank::{percentile, spearman};
use crate::study::design::{SaltelliRole, saltelli_role};
use crate::study::job::Design;
use std::collections::BTreeMap;

/// Median and 5–95% band of `y` per distinct `x` over `rows`: (x, median, p5, p95).
fn binned(x: &[f64], y: &[Option<f64>], rows: &[usize]) -> Vec<(f64, f64, f64, f64)> {
    let mut by_x: BTreeMap<u64, (f64, Vec<f64>)> = BTreeMap::new();
    for &i in rows {
        if let Some(v) = y[i] {
            by_x.entry(x[i].to_bits()).or_insert_with(|| (x[i], Vec::new())).1.push(v);
        }
    }
    let mut out: Vec<(f64, f64, f64, f64)> = by_x
        .into_values()
        .map(|(x, mut v)| {
            v.sort_by(f64::total_cmp);
            (x, percentile(&v, 0.5), percentile(&v, 0.05), percentile(&v, 0.95))
        })
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// Fig. 13/14: response vs hub force, if the hub force is a grid.
pub fn forcing_response(data: &StudyData) -> Option<Figure> {
    let grids = data.grid_inputs();
    if !grids.iter().any(|g| g == "forcing_n") || !data.has_output("ratio_h1") {
        return None;
    }
    let forcing_kn: Vec<f64> = data.input("forcing_n")?.iter().map(|f| f / 1e3).collect();
    let others: Vec<String> = grids.into_iter().filter(|g| g != "forcing_n").collect();
    let with_band = !data.random_inputs().is_empty();
    let percent = |column: Vec<Option<f64>>| column.into_iter().map(|v| v.map(|v| 100.0 * v)).collect::<Vec<_>>();
    let ratio = percent(data.output("ratio_h1")?);
    let linear = data.output("linear_ratio").map(percent);
    let mut series = Vec::new();
    for group in data.groups(&others) {
        let label = if group.key.is_empty() { "with friction".to_string() } else { group.legend() };
        let points = binned(&forcing_kn, &ratio, &group.rows);
        let name = if with_band { format!("{label}: median, 5–95% band") } else { format!("{label} (non-linear)") };
        let mut s = Series::new(name, points.iter().map(|p| (p.0, p.1)).collect(), Style::Line);
        if with_band {
            s.band = points.iter().map(|p| (p.0, p.2, p.3)).collect();
        }
        series.push(s);
    }
    if series.iter().all(|s| s.points.is_empty()) {
        return None; // no sample solved
    }
    let (lo, hi) = series
        .iter()
        .flat_map(|s| s.band.iter().flat_map(|b| [b.1, b.2]).chain(s.points.iter().map(|p| p.1)))
        .filter(|v| *v > 0.0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    // A tuned frictionless inerter cancels the response (~1e-13 %): off a log axis, so
    // drawn only on a linear one.
    let y_log = hi / lo > 20.0;
    if let Some(linear) = linear.as_ref().filter(|_| !y_log) {
        let points = binned(&forcing_kn, linear, &(0..data.rows.len()).collect::<Vec<_>>());
        series.push(Series::new(
            "linear (frictionless) inerter",
            points.iter().map(|p| (p.0, p.1)).collect(),
            Style::Dashed,
        ));
    }
    Some(Figure {
        title: "Airframe response vs N/rev hub force (paper Fig. 13/14)".into(),
        // Plotted in kN: the label of the input with that unit.
        x_label: format!("{} (kN)", data.spec.model_info().input("forcing_n").map_or("forcing_n", |d| d.label)),
        y_label: format!("Airframe accel. 1st harmonic (% of baseline{})", if y_log { ", log" } else { "" }),
        y_log,
        series,
        horizontal_lines: vec![(100.0, " baseline = 100%".into())],
        ..Default::default()
    })
}

/// Response vs excitation frequency, if it varies.
pub fn detuning(data: &StudyData) -> Option<Figure> {
    let excitation: Vec<f64> = data.output("excitation_hz")?.iter().map(|v| v.unwrap_or(f64::NAN)).collect();
    let finite: Vec<f64> = excitation.iter().copied().filter(|v| v.is_finite()).collect();
    let (lo, hi) = finite.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let spread = hi - lo;
    if spread.is_nan() || spread <= 1e-9 || !data.has_output("ratio_h1") {
        return None;
    }
    let grid_excitation = data.grid_inputs().iter().any(|g| g == "excitation_hz" || g == "rotor_speed_deviation_pct");
    let others: Vec<String> =
        data.grid_inputs().into_iter().filter(|g| g != "excitation_hz" && g != "rotor_speed_deviation_pct").collect();
    let ratio: Vec<Option<f64>> = data.output("ratio_h1")?.into_iter().map(|v| v.map(|v| 100.0 * v)).collect();
    let mut series = Vec::new();
    for group in data.groups(&others) {
        let label = if group.key.is_empty() { "with friction".to_string() } else { group.legend() };
        let points: Vec<(f64, f64)> = if grid_excitation {
            binned(&excitation, &ratio, &group.rows).iter().map(|p| (p.0, p.1)).collect()
        } else {
            group.rows.iter().filter_map(|&i| ratio[i].map(|r| (excitation[i], r))).collect()
        };
        series.push(Series::new(label, points, if grid_excitation { Style::Line } else { Style::Points }));
    }
    if let Some(linear) = data.output("linear_ratio").filter(|_| grid_excitation) {
        // The frictionless inerter cancels exactly at tuning (~1e-13 %): clipped so that
        // the axis keeps the friction curves readable.
        let floor = series.iter().flat_map(|s| s.points.iter().map(|p| p.1)).fold(f64::INFINITY, f64::min) / 10.0;
        let linear: Vec<Option<f64>> = linear.into_iter().map(|v| v.map(|v| (100.0 * v).max(floor))).collect();
        let points = binned(&excitation, &linear, &(0..data.rows.len()).collect::<Vec<_>>());
        let name = format!("linear (frictionless) inerter, clipped at {}%", super::cell::cell(floor));
        series.push(Series::new(name, points.iter().map(|p| (p.0, p.1)).collect(), Style::Dashed));
    }
    let mut vertical_lines = Vec::new();
    if let Some(pole) = data.output("pole_hz").and_then(|p| p.into_iter().flatten().next()) {
        vertical_lines.push((pole, format!("coupled pole {pole:.2} Hz")));
    }
    vertical_lines.push((data.spec.blade_passage_hz(), format!("tuning, N/rev = {} Hz", data.spec.blade_passage_hz())));
    Some(Figure {
        title: "Detuning: response vs excitation frequency".into(),
        x_label: data.spec.model_info().axis_label("excitation_hz"),
        y_label: "Airframe accel. 1st harmonic (% of baseline, log)".into(),
        y_log: true,
        series,
        vertical_lines,
        horizontal_lines: vec![(100.0, " baseline = 100%".into())],
        ..Default::default()
    })
}

/// Empirical CDF of `output` per group (at most 8 groups drawn).
pub fn ecdf(data: &StudyData, output: &str, groups: &[Group]) -> Option<Figure> {
    let column = data.output(output)?;
    let samples =
        groups.iter().take(8).map(|g| (g.legend(), g.rows.iter().filter_map(|&i| column[i]).collect())).collect();
    ecdf_of(format!("Distribution of {output}"), data.spec.model_info().axis_label(output), samples)
}

/// Empirical CDFs of named samples of an output (its axis label `x_label`, from the
/// model's definition); a logarithmic x axis when the values are positive and span more
/// than 50×.
pub fn ecdf_of(title: String, x_label: String, samples: Vec<(String, Vec<f64>)>) -> Option<Figure> {
    let mut series = Vec::new();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (name, mut v) in samples {
        if v.is_empty() {
            continue;
        }
        v.sort_by(f64::total_cmp);
        (lo, hi) = (lo.min(v[0]), hi.max(v[v.len() - 1]));
        let n = v.len() as f64;
        let points = v.iter().enumerate().flat_map(|(k, &x)| [(x, k as f64 / n), (x, (k + 1) as f64 / n)]).collect();
        series.push(Series::new(name, points, Style::Line));
    }
    if series.is_empty() {
        return None;
    }
    Some(Figure {
        title,
        x_label,
        y_label: "Cumulative probability".into(),
        x_log: lo > 0.0 && hi / lo > 50.0,
        series,
        ..Default::default()
    })
}

/// One Saltelli base point's outputs: at $A$, at $B$ and at each $A_B^{(i)}$.
type SaltelliOutputs = (Option<f64>, Option<f64>, Vec<Option<f64>>);

/// Sensitivity of `output` to the random inputs over `rows`.
pub enum Sensitivity {
    /// Sobol indices per input (Saltelli designs).
    Sobol(Vec<(String, SobolIndices)>),
    /// Spearman rank correlation per input.
    Spearman(Vec<(String, f64)>),
}

/// Whether sensitivity is better computed on $\log_{10}$ of `output`: strictly positive
/// with a range over two decades, where a few samples near a pole would otherwise own
/// the whole variance.
pub fn use_log(data: &StudyData, output: &str) -> bool {
    let values: Vec<f64> = data.output(output).unwrap_or_default().into_iter().flatten().collect();
    let (lo, hi) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    lo > 0.0 && hi / lo > 100.0
}

/// Sobol indices (Saltelli designs) or rank correlations of `output` (or of its
/// $\log_{10}$ when `log`) within `group`.
pub fn sensitivity(data: &StudyData, output: &str, group: &Group, log: bool) -> Option<Sensitivity> {
    let inputs = data.random_inputs();
    let column: Vec<Option<f64>> =
        data.output(output)?.into_iter().map(|v| if log { v.map(f64::log10) } else { v }).collect();
    if inputs.is_empty() {
        return None;
    }
    if data.spec.design == Design::Saltelli {
        let d = inputs.len();
        let per_cell = data.per_cell();
        let mut points: BTreeMap<u64, SaltelliOutputs> = BTreeMap::new();
        for &i in &group.rows {
            let index = data.rows[i].index;
            let (base, role) = saltelli_role(index % per_cell, d);
            let entry = points.entry(index / per_cell * per_cell + base).or_insert_with(|| (None, None, vec![None; d]));
            match role {
                SaltelliRole::A => entry.0 = column[i],
                SaltelliRole::B => entry.1 = column[i],
                SaltelliRole::Mixed(k) => entry.2[k] = column[i],
            }
        }
        // A base point counts only if all its d + 2 evaluations succeeded.
        let complete: Vec<SaltelliPoint> = points
            .into_values()
            .filter_map(|(a, b, mixed)| {
                Some(SaltelliPoint { a: a?, b: b?, mixed: mixed.into_iter().collect::<Option<Vec<f64>>>()? })
            })
            .collect();
        let indices = sobol_indices(&complete, data.spec.seed);
        return (!indices.is_empty()).then(|| Sensitivity::Sobol(inputs.into_iter().zip(indices).collect()));
    }
    let ok: Vec<usize> = group.rows.iter().copied().filter(|&i| column[i].is_some()).collect();
    if ok.len() < 3 {
        return None;
    }
    let y: Vec<f64> = ok.iter().map(|&i| column[i].unwrap_or_default()).collect();
    let correlations = inputs
        .into_iter()
        .filter_map(|name| {
            let x = data.input(&name)?;
            Some((name, spearman(&ok.iter().map(|&i| x[i]).collect::<Vec<_>>(), &y)))
        })
        .collect();
    Some(Sensitivity::Spearman(correlations))
}

/// Bar chart of a sensitivity result (`output` names what was analysed).
pub fn sensitivity_figure(output: &str, group: &Group, result: &Sensitivity) -> Figure {
    let (categories, series, y_label) = match result {
        Sensitivity::Sobol(indices) => {
            let categories = indices.iter().map(|(n, _)| n.clone()).collect();
            let bars = |pick: fn(&SobolIndices) -> super::sensitivity::Estimate, name: &str| {
                let mut s = Series::new(
                    name,
                    indices.iter().enumerate().map(|(k, (_, i))| (k as f64, pick(i).value)).collect(),
                    Style::Bars,
                );
                s.band = indices.iter().enumerate().map(|(k, (_, i))| (k as f64, pick(i).lo, pick(i).hi)).collect();
                s
            };
            (
                categories,
                vec![bars(|i| i.first_order, "first order S_i"), bars(|i| i.total, "total S_Ti")],
                "Sobol index (95% bootstrap)",
            )
        }
        Sensitivity::Spearman(correlations) => (
            correlations.iter().map(|(n, _)| n.clone()).collect(),
            vec![Series::new(
                "Spearman rank correlation",
                correlations.iter().enumerate().map(|(k, (_, r))| (k as f64, *r)).collect(),
                Style::Bars,
            )],
            "Spearman rank correlation",
        ),
    };
    Figure {
        title: format!("Sensitivity of {output} ({})", group.legend()),
        x_label: "Input".into(),
        y_label: y_label.into(),
        series,
        categories,
        ..Default::default()
    }
}

/// Convergence of $P\[Y > y_0\]$ with sample count, one curve per group (at most 8):
/// within a cell the design's points come in random order, across cells they do not.
pub fn convergence_figure(data: &StudyData, threshold: &Threshold, groups: &[Group]) -> Option<Figure> {
    let mut series = Vec::new();
    for group in groups.iter().take(8) {
        let points = convergence(data, threshold, &group.rows);
        if points.len() < 2 {
            continue;
        }
        let mut s = Series::new(group.legend(), points.iter().map(|p| (p.0 as f64, p.1)).collect(), Style::Line);
        s.band = points.iter().map(|p| (p.0 as f64, p.2, p.3)).collect();
        series.push(s);
    }
    if series.is_empty() {
        return None;
    }
    Some(Figure {
        title: format!("Convergence of P[{} > {}] (Wilson 95% bands)", threshold.output, threshold.value),
        x_label: "Samples used (log)".into(),
        y_label: "Exceedance probability".into(),
        x_log: true,
        series,
        ..Default::default()
    })
}
