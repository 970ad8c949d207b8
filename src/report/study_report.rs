//! `nrev report`: the full report of one study, written to a folder.
//!
//! Files: `report.md`, `report.html` (self-contained), `summary.csv` and
//! `summary.parquet` (statistics of every output per group), and each figure as PNG and
//! SVG. The report opens with the study's provenance and sample counts.

use super::cell::cell;
use super::document::{Block, Document};
use super::exceedance::{Threshold, exceedances};
use super::figures::{self, Sensitivity};
use super::frame::{Format, results_frame, write};
use super::statistics::{PERCENTILES, summarize};
use super::study_data::StudyData;
use crate::store::Provenance;
use crate::study::job::Parameter;
use polars::prelude::*;
use std::path::{Path, PathBuf};

/// Outputs shown in the report's tables and figures: the model's key outputs (in their
/// rank order) that the study stored.
pub fn key_outputs(data: &StudyData) -> Vec<String> {
    data.spec.model_info().key_outputs().into_iter().filter(|o| data.has_output(o)).map(str::to_string).collect()
}

/// Choices of the reader.
#[derive(Debug, Clone, Default)]
pub struct ReportOptions {
    /// Extra thresholds (beyond the job's `[report]`).
    pub thresholds: Vec<Threshold>,
    /// Grouping inputs; `None`: the job's `[report] group_by`, else its grid inputs.
    pub group_by: Option<Vec<String>>,
}

/// Thresholds of the job plus `extra`, checked against the stored outputs.
pub fn thresholds(data: &StudyData, extra: &[Threshold]) -> anyhow::Result<Vec<Threshold>> {
    let mut all: Vec<Threshold> = data
        .spec
        .report
        .thresholds
        .iter()
        .flat_map(|(output, values)| values.iter().map(|&value| Threshold { output: output.clone(), value }))
        .collect();
    all.extend(extra.iter().cloned());
    for t in &all {
        if !data.has_output(&t.output) {
            anyhow::bail!(
                "threshold on `{}`: not an output of study {} (outputs: {})",
                t.output,
                data.study.name,
                data.study.output_names.join(", ")
            );
        }
    }
    Ok(all)
}

/// Grouping inputs, checked.
pub fn group_by(data: &StudyData, choice: &Option<Vec<String>>) -> anyhow::Result<Vec<String>> {
    let chosen = match choice {
        Some(list) => list.clone(),
        None if !data.spec.report.group_by.is_empty() => data.spec.report.group_by.clone(),
        None => data.grid_inputs(),
    };
    for name in &chosen {
        if data.input(name).is_none() {
            anyhow::bail!(
                "group by `{name}`: not an input of study {} (inputs: {})",
                data.study.name,
                data.study.input_names.join(", ")
            );
        }
    }
    Ok(chosen)
}

fn describe(parameter: &Parameter) -> String {
    match parameter {
        Parameter::Fixed(v) => format!("fixed {v}"),
        Parameter::Grid(values) if values.len() <= 8 => {
            format!("grid [{}]", values.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(", "))
        }
        Parameter::Grid(values) => {
            format!("grid of {} values, {} … {}", values.len(), values[0], values[values.len() - 1])
        }
        Parameter::Random(d) => d.to_string(),
    }
}

/// The builds that ran a study, each with its run count: `1a2b3c4d5e6f-dirty (2 runs)`.
fn run_builds(runs: &[Provenance]) -> String {
    let mut builds: Vec<(String, usize)> = Vec::new();
    for label in runs.iter().map(|p| format!("nrev {} {}", p.nrev_version, p.revision_label())) {
        match builds.iter_mut().find(|(l, _)| *l == label) {
            Some((_, n)) => *n += 1,
            None => builds.push((label, 1)),
        }
    }
    let text: Vec<String> =
        builds.iter().map(|(l, n)| format!("{l} ({n} run{})", if *n == 1 { "" } else { "s" })).collect();
    if text.is_empty() { "none".into() } else { text.join(", ") }
}

/// A warning when a build with uncommitted changes created or ran the study.
pub fn dirty_warning(data: &StudyData, runs: &[Provenance]) -> Option<String> {
    let dirty = std::iter::once(&data.study.provenance).chain(runs).any(|p| p.git_dirty == Some(true));
    dirty.then(|| {
        format!(
            "Study {} was created or run by a build with uncommitted changes (`-dirty`): its git revision alone \
             does not reproduce these results.",
            data.study.name
        )
    })
}

/// Provenance table rows; `runs` holds the provenance of every run of the study.
pub fn provenance_rows(data: &StudyData, runs: &[Provenance]) -> Vec<Vec<String>> {
    let s = &data.study;
    let (ok, failed, pending) = data.status_counts();
    let compute_s: f64 = data.rows.iter().filter_map(|r| r.wall_time_s).sum();
    [
        ("study", s.name.clone()),
        ("description", data.spec.description.clone().unwrap_or_default()),
        ("model / solver / design", format!("{} / {} / {}", s.model, s.solver, s.design)),
        ("seed", s.seed.to_string()),
        ("spec hash", s.spec_hash.clone()),
        ("nrev version", s.provenance.nrev_version.clone()),
        ("git revision (created by)", s.provenance.revision_label()),
        ("builds of the runs", run_builds(runs)),
        ("host", s.provenance.host.clone()),
        (
            "created / finished",
            format!("{} / {}", s.created_at, s.finished_at.clone().unwrap_or_else(|| "not finished".into())),
        ),
        ("samples", format!("{} total: {ok} ok, {failed} failed, {pending} pending", s.n_samples)),
        ("runs / compute time", format!("{} / {compute_s:.2} s of solver time", runs.len())),
    ]
    .into_iter()
    .map(|(k, v)| vec![k.to_string(), v])
    .collect()
}

fn statistics_header(group_inputs: &[String]) -> Vec<String> {
    let mut header: Vec<String> = group_inputs.to_vec();
    header.extend(["output", "n", "failed", "mean", "std", "min"].map(String::from));
    header.extend(PERCENTILES.iter().map(|(n, _)| n.to_uppercase()));
    header.push("max".into());
    header
}

/// Rows of the statistics table for the `key` outputs.
fn statistics_rows(summary: &DataFrame, group_inputs: &[String], key: &[String]) -> PolarsResult<Vec<Vec<String>>> {
    let mut rows = Vec::new();
    for i in 0..summary.height() {
        let output = summary.column("output")?.str()?.get(i).unwrap_or_default().to_string();
        if !key.contains(&output) {
            continue;
        }
        let mut row: Vec<String> = group_inputs
            .iter()
            .map(|g| summary.column(g).and_then(|c| c.get(i).map(|v| v.to_string())))
            .collect::<PolarsResult<_>>()?;
        row.push(output);
        for name in ["count", "failed"] {
            row.push(summary.column(name)?.get(i)?.to_string());
        }
        for name in ["mean", "std", "min", "p05", "p50", "p95", "p99", "max"] {
            row.push(cell(summary.column(name)?.get(i)?.extract::<f64>().unwrap_or(f64::NAN)));
        }
        rows.push(row);
    }
    Ok(rows)
}

/// Write the report of `data` into `out_dir`; returns the files written.
pub fn write_study_report(
    data: &StudyData,
    runs: &[Provenance],
    options: &ReportOptions,
    out_dir: &Path,
) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out_dir).map_err(|e| anyhow::anyhow!("creating {}: {e}", out_dir.display()))?;
    let thresholds = thresholds(data, &options.thresholds)?;
    let group_inputs = group_by(data, &options.group_by)?;
    let groups = data.groups(&group_inputs);
    let key = key_outputs(data);
    let mut files = Vec::new();
    let mut doc = Document { title: format!("nrev report: {}", data.study.name), blocks: Vec::new() };

    doc.push(Block::Heading(1, "Provenance".into()));
    doc.push(Block::Table(vec!["".into(), "".into()], provenance_rows(data, runs)));
    doc.blocks.extend(dirty_warning(data, runs).map(Block::Paragraph));
    doc.push(Block::Heading(1, "Inputs".into()));
    doc.push(Block::Table(
        vec!["input".into(), "set as".into()],
        data.spec.parameters.iter().map(|(n, p)| vec![n.clone(), describe(p)]).collect(),
    ));

    let failed: Vec<&crate::store::ResultRow> = data.rows.iter().filter(|r| r.status == "failed").collect();
    doc.push(Block::Heading(1, format!("Failed samples: {}", failed.len())));
    if failed.is_empty() {
        doc.push(Block::Paragraph("Every sample solved.".into()));
    } else {
        let mut header = vec!["sample".to_string()];
        header.extend(data.study.input_names.iter().cloned());
        header.push("error".into());
        let rows = failed
            .iter()
            .take(50)
            .map(|r| {
                let mut row = vec![r.index.to_string()];
                row.extend(r.inputs.iter().map(|v| cell(*v)));
                row.push(r.error.clone().unwrap_or_default());
                row
            })
            .collect();
        doc.push(Block::Table(header, rows));
        if failed.len() > 50 {
            doc.push(Block::Paragraph(format!(
                "{} more: `nrev query {} --where status=failed`.",
                failed.len() - 50,
                data.study.name
            )));
        }
    }

    // Statistics with polars; every output goes to summary.csv/parquet, key ones to the page.
    let frame = results_frame(&data.study, &data.rows)?;
    let summarized: Vec<String> =
        data.study.output_names.iter().filter(|o| !data.study.input_names.contains(o)).cloned().collect();
    let mut summary = summarize(&frame, &group_inputs, &summarized)?;
    for (format, name) in [(Format::Csv, "summary.csv"), (Format::Parquet, "summary.parquet")] {
        write(&mut summary, format, &out_dir.join(name))?;
        files.push(out_dir.join(name));
    }
    doc.push(Block::Heading(1, "Statistics".into()));
    let per_group = if group_inputs.is_empty() { String::new() } else { format!(" per {}", group_inputs.join(" × ")) };
    let one_each = groups.iter().all(|g| g.rows.len() == 1);
    doc.push(Block::Paragraph(if one_each {
        format!("One sample{per_group}: the values of the key outputs. Statistics of all outputs are in summary.csv / summary.parquet.")
    } else {
        format!("Key outputs{per_group}: ok samples, failed samples, mean, standard deviation, min, percentiles (linear interpolation) and max. All outputs are in summary.csv / summary.parquet.")
    }));
    if one_each {
        // One sample per group (a factorial grid): the values themselves, one row each.
        let mut header: Vec<String> = group_inputs.clone();
        header.extend(key.iter().cloned());
        let columns: Vec<Vec<Option<f64>>> = key.iter().filter_map(|o| data.output(o)).collect();
        let rows = groups
            .iter()
            .map(|g| {
                let i = g.rows[0];
                let mut row: Vec<String> = g.key.iter().map(|(_, v)| v.to_string()).collect();
                row.extend(columns.iter().map(|c| c[i].map_or_else(|| data.rows[i].status.clone(), cell)));
                row
            })
            .collect();
        doc.push(Block::Table(header, rows));
    } else {
        doc.push(Block::Table(statistics_header(&group_inputs), statistics_rows(&summary, &group_inputs, &key)?));
    }

    doc.push(Block::Heading(1, "Exceedance probabilities".into()));
    if thresholds.is_empty() {
        doc.push(Block::Paragraph(
            "No thresholds: set [report] thresholds in the job or pass --threshold OUTPUT=VALUE.".into(),
        ));
    } else {
        doc.push(Block::Paragraph(
            "P[output > threshold] with 95% Wilson and Clopper–Pearson intervals. Binomial intervals assume independent samples; for Latin-hypercube and Sobol designs they are conservative. A Saltelli design counts its A and B points only.".into(),
        ));
        let rows = exceedances(data, &thresholds, &groups)
            .iter()
            .map(|e| {
                vec![
                    format!("P[{} > {}]", e.threshold.output, e.threshold.value),
                    e.group.clone(),
                    format!("{}/{}", e.exceed, e.trials),
                    cell(e.estimate),
                    format!("[{}, {}]", cell(e.wilson.0), cell(e.wilson.1)),
                    format!("[{}, {}]", cell(e.clopper_pearson.0), cell(e.clopper_pearson.1)),
                ]
            })
            .collect();
        doc.push(Block::Table(
            ["event", "group", "k/n", "estimate", "Wilson 95%", "Clopper–Pearson 95%"].map(String::from).to_vec(),
            rows,
        ));
    }

    doc.push(Block::Heading(1, "Sensitivity".into()));
    let sensitivity_output = key.first().cloned();
    match sensitivity_output.as_deref().filter(|_| !data.random_inputs().is_empty()) {
        None => {
            doc.push(Block::Paragraph("No random inputs: the design is a grid; see the figures for trends.".into()))
        }
        Some(output) => {
            let log = figures::use_log(data, output);
            let analysed = if log { format!("log10 {output}") } else { output.to_string() };
            let mut rows = Vec::new();
            let mut first = None;
            for group in &groups {
                match figures::sensitivity(data, output, group, log) {
                    Some(Sensitivity::Sobol(indices)) => {
                        for (name, s) in &indices {
                            rows.push(vec![
                                group.label(),
                                name.clone(),
                                format!(
                                    "{} [{}, {}]",
                                    cell(s.first_order.value),
                                    cell(s.first_order.lo),
                                    cell(s.first_order.hi)
                                ),
                                format!("{} [{}, {}]", cell(s.total.value), cell(s.total.lo), cell(s.total.hi)),
                            ]);
                        }
                        first.get_or_insert((group.clone(), Sensitivity::Sobol(indices)));
                    }
                    Some(Sensitivity::Spearman(correlations)) => {
                        for (name, r) in &correlations {
                            rows.push(vec![group.label(), name.clone(), cell(*r), String::new()]);
                        }
                        first.get_or_insert((group.clone(), Sensitivity::Spearman(correlations)));
                    }
                    None => {}
                }
            }
            let sobol = matches!(first, Some((_, Sensitivity::Sobol(_))));
            let why_log = if log {
                format!(" {output} spans more than two decades, so its logarithm is analysed.")
            } else {
                String::new()
            };
            doc.push(Block::Paragraph(if sobol {
                format!("Sobol indices of {analysed} (Saltelli design; first order and total, 95% bootstrap intervals). S_Ti well above S_i means the input acts through interactions.{why_log}")
            } else {
                format!("Spearman rank correlation of {analysed} with each random input (use design = \"saltelli\" for Sobol indices).{why_log}")
            }));
            let header = if sobol {
                ["group", "input", "S_i [95%]", "S_Ti [95%]"]
            } else {
                ["group", "input", "Spearman ρ", ""]
            };
            doc.push(Block::Table(header.map(String::from).to_vec(), rows));
            if let Some((group, result)) = first {
                let stem = "sensitivity";
                figures::sensitivity_figure(&analysed, &group, &result).save(&out_dir.join(stem))?;
                doc.push(Block::Figure {
                    stem: stem.into(),
                    caption: format!("Sensitivity of {analysed}, {}", group.legend()),
                });
            }
        }
    }

    doc.push(Block::Heading(1, "Figures".into()));
    let mut figure_list: Vec<(String, String, super::plot::Figure)> = Vec::new();
    if let Some(f) = figures::forcing_response(data) {
        figure_list.push((
            "forcing_response".into(),
            "Fig. 13/14: airframe response (% of baseline) vs hub force".into(),
            f,
        ));
    }
    if let Some(f) = figures::detuning(data) {
        figure_list.push(("detuning".into(), "Response vs excitation frequency; the coupled pole amplifies".into(), f));
    }
    for output in key.iter().filter(|o| ["ratio_h1", "strut_elongation_ratio"].contains(&o.as_str())) {
        if let Some(f) = figures::ecdf(data, output, &groups) {
            figure_list.push((format!("ecdf_{output}"), format!("Empirical distribution of {output}"), f));
        }
    }
    for (k, t) in thresholds.iter().take(4).enumerate() {
        if data.random_inputs().is_empty() {
            break;
        }
        if let Some(f) = figures::convergence_figure(data, t, &groups) {
            figure_list.push((format!("convergence_{k}"), format!("Convergence of P[{} > {}]", t.output, t.value), f));
        }
    }
    for (stem, caption, figure) in figure_list {
        figure.save(&out_dir.join(&stem))?;
        doc.push(Block::Figure { stem, caption });
    }

    for (name, text) in [("report.md", doc.markdown()), ("report.html", doc.html(out_dir)?)] {
        let path = out_dir.join(name);
        std::fs::write(&path, text).map_err(|e| anyhow::anyhow!("writing {}: {e}", path.display()))?;
        files.push(path);
    }
    for entry in std::fs::read_dir(out_dir)? {
        let path = entry?.path();
        if matches!(path.extension().and_then(|e| e.to_str()), Some("png" | "svg")) {
            files.push(path);
        }
    }
    files.sort();
    Ok(files)
}
