//! `nrev compare A B`: how two historic studies differ, in their inputs and in their
//! outputs.
//!
//! - Inputs: every parameter whose setting differs, and the model settings.
//! - Outputs (common key outputs): means with the Welch 95% interval of the difference
//!   $\bar y_A - \bar y_B \pm 1.96\sqrt{s_A^2/n_A + s_B^2/n_B}$, and the P95s.
//! - Exceedances (thresholds of either job or the command line): both probabilities
//!   with Wilson intervals and Newcombe's hybrid-score interval of the difference,
//!   $d \mp \sqrt{(\hat p_A - l_A)^2 + (u_B - \hat p_B)^2}$ (lower) and
//!   $d + \sqrt{(u_A - \hat p_A)^2 + (\hat p_B - l_B)^2}$ (upper).
//!
//! Files: `compare.md`, `compare.html`, `compare.csv` and the overlaid ECDF figure.

use super::cell::cell;
use super::document::{Block, Document};
use super::exceedance::{Threshold, exceedances};
use super::figures::ecdf_of;
use super::frame::{Format, write};
use super::intervals::Z95;
use super::study_data::StudyData;
use super::study_report::{dirty_warning, key_outputs, provenance_rows, thresholds};
use crate::store::Provenance;
use crate::study::job::Parameter;
use polars::prelude::*;
use std::path::{Path, PathBuf};

/// Mean, sample standard deviation and count of the ok values of `output` over the
/// independent rows.
fn moments(data: &StudyData, output: &str) -> Option<(f64, f64, usize, Vec<f64>)> {
    let column = data.output(output)?;
    let mut v: Vec<f64> = (0..data.rows.len()).filter(|&i| data.is_independent(i)).filter_map(|i| column[i]).collect();
    if v.len() < 2 {
        return None;
    }
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let std = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    v.sort_by(f64::total_cmp);
    Some((mean, std, v.len(), v))
}

/// Welch interval of the difference of two means.
pub fn welch_difference(a: (f64, f64, usize), b: (f64, f64, usize)) -> (f64, f64, f64) {
    let d = a.0 - b.0;
    let half = Z95 * (a.1 * a.1 / a.2 as f64 + b.1 * b.1 / b.2 as f64).sqrt();
    (d, d - half, d + half)
}

/// Newcombe's hybrid-score interval of $p_A - p_B$ from the two Wilson intervals.
pub fn newcombe_difference(pa: f64, wa: (f64, f64), pb: f64, wb: (f64, f64)) -> (f64, f64, f64) {
    let d = pa - pb;
    (d, d - ((pa - wa.0).powi(2) + (wb.1 - pb).powi(2)).sqrt(), d + ((wa.1 - pa).powi(2) + (pb - wb.0).powi(2)).sqrt())
}

fn setting(p: Option<&Parameter>) -> String {
    match p {
        None => "default".into(),
        Some(Parameter::Fixed(v)) => format!("fixed {v}"),
        Some(Parameter::Grid(values)) => {
            format!("grid of {} ({} … {})", values.len(), values[0], values[values.len() - 1])
        }
        Some(Parameter::Random(d)) => d.to_string(),
    }
}

/// Write the comparison of `a` and `b` into `out_dir`; returns the files written.
pub fn write_comparison(
    a: &StudyData,
    b: &StudyData,
    runs: (&[Provenance], &[Provenance]),
    extra: &[Threshold],
    out_dir: &Path,
) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out_dir).map_err(|e| anyhow::anyhow!("creating {}: {e}", out_dir.display()))?;
    let (na, nb) = (&a.study.name, &b.study.name);
    let mut doc = Document { title: format!("nrev comparison: {na} vs {nb}"), blocks: Vec::new() };
    doc.push(Block::Heading(1, "Provenance".into()));
    let (pa, pb) = (provenance_rows(a, runs.0), provenance_rows(b, runs.1));
    doc.push(Block::Table(
        vec!["".into(), na.clone(), nb.clone()],
        pa.iter().zip(&pb).map(|(x, y)| vec![x[0].clone(), x[1].clone(), y[1].clone()]).collect(),
    ));
    doc.blocks.extend([dirty_warning(a, runs.0), dirty_warning(b, runs.1)].into_iter().flatten().map(Block::Paragraph));

    doc.push(Block::Heading(1, "What differs in the inputs".into()));
    let mut names: Vec<&String> = a.spec.parameters.keys().chain(b.spec.parameters.keys()).collect();
    names.sort();
    names.dedup();
    let mut rows: Vec<Vec<String>> = names
        .into_iter()
        .filter_map(|n| {
            let (x, y) = (setting(a.spec.parameters.get(n)), setting(b.spec.parameters.get(n)));
            (x != y).then(|| vec![n.clone(), x, y])
        })
        .collect();
    for (what, x, y) in [
        ("solver", a.study.solver.clone(), b.study.solver.clone()),
        ("design", a.study.design.clone(), b.study.design.clone()),
        ("seed", a.study.seed.to_string(), b.study.seed.to_string()),
    ] {
        if x != y {
            rows.push(vec![what.to_string(), x, y]);
        }
    }
    if let (Some(x), Some(y)) = (a.spec.model.nominal_description(), b.spec.model.nominal_description())
        && x != y
    {
        rows.push(vec!["nominal model".to_string(), x, y]);
    }
    if rows.is_empty() {
        doc.push(Block::Paragraph("The two studies have the same inputs.".into()));
    } else {
        doc.push(Block::Table(vec!["setting".into(), na.clone(), nb.clone()], rows));
    }

    doc.push(Block::Heading(1, "Outputs".into()));
    doc.push(Block::Paragraph(format!(
        "Means with the Welch 95% interval of the difference ({na} − {nb}); P95 of each."
    )));
    let mut table = Vec::new();
    let (mut col_out, mut col_ma, mut col_mb, mut col_d, mut col_lo, mut col_hi) =
        (vec![], vec![], vec![], vec![], vec![], vec![]);
    let mut ecdf_samples = Vec::new();
    for output in key_outputs(a).iter().filter(|o| b.has_output(o)) {
        let (Some(ma), Some(mb)) = (moments(a, output), moments(b, output)) else { continue };
        let (d, lo, hi) = welch_difference((ma.0, ma.1, ma.2), (mb.0, mb.1, mb.2));
        let p95 = |v: &[f64]| crate::numeric::rank::percentile(v, 0.95);
        table.push(vec![
            output.to_string(),
            cell(ma.0),
            cell(mb.0),
            format!("{} [{}, {}]", cell(d), cell(lo), cell(hi)),
            cell(p95(&ma.3)),
            cell(p95(&mb.3)),
        ]);
        col_out.push(output.to_string());
        col_ma.push(ma.0);
        col_mb.push(mb.0);
        col_d.push(d);
        col_lo.push(lo);
        col_hi.push(hi);
        if *output == "ratio_h1" {
            ecdf_samples = vec![(na.clone(), ma.3.clone()), (nb.clone(), mb.3.clone())];
        }
    }
    doc.push(Block::Table(
        [
            "output",
            &format!("mean {na}"),
            &format!("mean {nb}"),
            "difference [95%]",
            &format!("P95 {na}"),
            &format!("P95 {nb}"),
        ]
        .map(String::from)
        .to_vec(),
        table,
    ));
    let mut frame = DataFrame::new(
        col_out.len(),
        vec![
            Column::new("output".into(), col_out),
            Column::new(format!("mean_{na}").into(), col_ma),
            Column::new(format!("mean_{nb}").into(), col_mb),
            Column::new("difference".into(), col_d),
            Column::new("difference_lo95".into(), col_lo),
            Column::new("difference_hi95".into(), col_hi),
        ],
    )?;
    let mut files = vec![out_dir.join("compare.csv")];
    write(&mut frame, Format::Csv, &files[0])?;

    let mut all_thresholds = thresholds(a, extra).unwrap_or_default();
    for t in thresholds(b, &[]).unwrap_or_default() {
        if !all_thresholds.contains(&t) {
            all_thresholds.push(t);
        }
    }
    all_thresholds.retain(|t| a.has_output(&t.output) && b.has_output(&t.output));
    if !all_thresholds.is_empty() {
        doc.push(Block::Heading(1, "Exceedance probabilities".into()));
        let one = |d: &StudyData, ts: &[Threshold]| exceedances(d, ts, &d.groups(&[]));
        let rows = all_thresholds
            .iter()
            .map(|t| {
                let (ea, eb) = (&one(a, std::slice::from_ref(t))[0], &one(b, std::slice::from_ref(t))[0]);
                let (d, lo, hi) = newcombe_difference(ea.estimate, ea.wilson, eb.estimate, eb.wilson);
                vec![
                    format!("P[{} > {}]", t.output, t.value),
                    format!("{} [{}, {}]", cell(ea.estimate), cell(ea.wilson.0), cell(ea.wilson.1)),
                    format!("{} [{}, {}]", cell(eb.estimate), cell(eb.wilson.0), cell(eb.wilson.1)),
                    format!("{} [{}, {}]", cell(d), cell(lo), cell(hi)),
                ]
            })
            .collect();
        doc.push(Block::Table(
            ["event", &format!("{na} [Wilson 95%]"), &format!("{nb} [Wilson 95%]"), "difference [Newcombe 95%]"]
                .map(String::from)
                .to_vec(),
            rows,
        ));
    }

    if let Some(figure) =
        ecdf_of(format!("ratio_h1: {na} vs {nb}"), a.spec.model_info().axis_label("ratio_h1"), ecdf_samples)
    {
        figure.save(&out_dir.join("compare_ecdf_ratio_h1"))?;
        doc.push(Block::Figure {
            stem: "compare_ecdf_ratio_h1".into(),
            caption: "Empirical distributions of ratio_h1".into(),
        });
        files.extend(["compare_ecdf_ratio_h1.png", "compare_ecdf_ratio_h1.svg"].map(|f| out_dir.join(f)));
    }
    for (name, text) in [("compare.md", doc.markdown()), ("compare.html", doc.html(out_dir)?)] {
        let path = out_dir.join(name);
        std::fs::write(&path, text).map_err(|e| anyhow::anyhow!("writing {}: {e}", path.display()))?;
        files.push(path);
    }
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn difference_intervals() {
        let (d, lo, hi) = welch_difference((10.0, 2.0, 100), (9.0, 2.0, 100));
        assert!((d - 1.0).abs() < 1e-12);
        assert!((hi - d - Z95 * (0.08f64).sqrt()).abs() < 1e-12 && (d - lo - (hi - d)).abs() < 1e-12);
        // Newcombe (1998) example 1: 56/70 vs 48/80 gives [0.0524, 0.3339].
        let (wa, wb) = (super::super::intervals::wilson(56, 70, Z95), super::super::intervals::wilson(48, 80, Z95));
        let (_, lo, hi) = newcombe_difference(0.8, wa, 0.6, wb);
        assert!((lo - 0.0524).abs() < 5e-4 && (hi - 0.3339).abs() < 5e-4, "{lo} {hi}");
    }
}
