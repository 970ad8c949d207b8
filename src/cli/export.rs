//! `nrev export STUDY --format csv|parquet --out FILE`: every sample of a study, with its
//! inputs, outputs, status and error, as one table.

use super::{Failure, database_arg, find_study, runtime};
use crate::report::frame::{Format, results_frame, write};
use clap::{Args, ValueEnum};
use std::path::PathBuf;

/// Arguments of `nrev export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// Study name.
    study: String,
    /// File format.
    #[arg(long, value_enum)]
    format: ExportFormat,
    /// Output file.
    #[arg(long)]
    out: PathBuf,
    /// Results database.
    #[arg(long, default_value = database_arg::DEFAULT)]
    db: PathBuf,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum ExportFormat {
    Csv,
    Parquet,
}

/// Run `nrev export`.
pub fn run(args: &ExportArgs) -> Result<(), Failure> {
    runtime()?.block_on(async {
        let (mut store, study) = find_study(&args.db, &args.study).await?;
        let rows = store.query(&study, &[], None).await.map_err(Failure::runtime)?;
        let mut frame = results_frame(&study, &rows).map_err(Failure::runtime)?;
        let format = match args.format {
            ExportFormat::Csv => Format::Csv,
            ExportFormat::Parquet => Format::Parquet,
        };
        write(&mut frame, format, &args.out).map_err(Failure::runtime)?;
        eprintln!("wrote {} samples of {} to {}", rows.len(), study.name, args.out.display());
        Ok(())
    })
}
