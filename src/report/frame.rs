//! A study's samples and results as one polars [`DataFrame`]: `sample_index`, `status`,
//! one `f64` column per input, one nullable `f64` column per output (except outputs that
//! echo an input of the same name), `error`, `wall_time_s`. Written to CSV or Parquet by [`write()`].

use crate::store::{ResultRow, StudyRow};
use polars::prelude::*;
use polars_io::prelude::{CsvWriter, ParquetWriter, SerWriter};
use std::path::Path;

/// File formats of `nrev export`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Comma-separated values with a header row.
    Csv,
    /// Apache Parquet.
    Parquet,
}

/// Build the frame of `rows` of `study`.
pub fn results_frame(study: &StudyRow, rows: &[ResultRow]) -> PolarsResult<DataFrame> {
    let mut columns = vec![
        Column::new("sample_index".into(), rows.iter().map(|r| r.index).collect::<Vec<u64>>()),
        Column::new("status".into(), rows.iter().map(|r| r.status.as_str()).collect::<Vec<&str>>()),
    ];
    for (k, name) in study.input_names.iter().enumerate() {
        columns.push(Column::new(name.as_str().into(), rows.iter().map(|r| r.inputs[k]).collect::<Vec<f64>>()));
    }
    for (k, name) in study.output_names.iter().enumerate() {
        // Outputs that echo an input (`excitation_hz`, `inertance_kg` when given) equal it.
        if study.input_names.contains(name) {
            continue;
        }
        let values: Vec<Option<f64>> = rows.iter().map(|r| r.outputs.as_ref().map(|o| o[k])).collect();
        columns.push(Column::new(name.as_str().into(), values));
    }
    columns.push(Column::new("error".into(), rows.iter().map(|r| r.error.as_deref()).collect::<Vec<Option<&str>>>()));
    columns.push(Column::new("wall_time_s".into(), rows.iter().map(|r| r.wall_time_s).collect::<Vec<Option<f64>>>()));
    DataFrame::new(rows.len(), columns)
}

/// Write `frame` to `path` in `format`.
pub fn write(frame: &mut DataFrame, format: Format, path: &Path) -> anyhow::Result<()> {
    let file = std::fs::File::create(path).map_err(|e| anyhow::anyhow!("creating {}: {e}", path.display()))?;
    let written = match format {
        Format::Csv => CsvWriter::new(file).include_header(true).finish(frame),
        Format::Parquet => ParquetWriter::new(file).finish(frame).map(|_| ()),
    };
    written.map_err(|e| anyhow::anyhow!("writing {}: {e}", path.display()))
}
