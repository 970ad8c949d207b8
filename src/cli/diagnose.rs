//! `nrev diagnose CAMPAIGN`: locate where recordings and the nominal model differ, name
//! the physics left out, fit it, and write the report and the improved device model.

use super::Failure;
use super::table;
use crate::ident::campaign;
use crate::ident::diagnose::{self, Diagnosis, Options};
use crate::ident::error::Error;
use crate::report::cell::cell;
use crate::report::diagnose_report;
use clap::Args;
use std::path::{Path, PathBuf};

/// Arguments of `nrev diagnose`.
#[derive(Debug, Args)]
pub struct DiagnoseArgs {
    /// Campaign folder (campaign.toml and CSV recordings).
    campaign: PathBuf,
    /// Print the diagnosis as JSON.
    #[arg(long)]
    json: bool,
    /// Output folder for figures, report and device model [default: reports/<campaign>/diagnose].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Most effects to add to the nominal model.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u8).range(0..=4))]
    max_effects: u8,
}

/// Run `nrev diagnose`.
pub fn run(args: &DiagnoseArgs) -> Result<(), Failure> {
    let campaign = campaign::load(&args.campaign).map_err(failure)?;
    for r in &campaign.recordings {
        for w in &r.warnings {
            eprintln!("warning: {w}");
        }
    }
    let options = Options { max_effects: args.max_effects as usize, ..Options::default() };
    let (diagnosis, details) = diagnose::diagnose(&campaign, options).map_err(failure)?;
    let out = args.out.clone().unwrap_or_else(|| Path::new("reports").join(&campaign.name).join("diagnose"));
    diagnose_report::write(&campaign, &diagnosis, &details, &out).map_err(Failure::runtime)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&diagnosis).map_err(Failure::runtime)?);
    } else {
        print_summary(&diagnosis);
        println!("report, figures and device.toml in {}", out.display());
    }
    Ok(())
}

/// Bad input exits 2, a numeric failure on a valid campaign exits 1.
fn failure(error: Error) -> Failure {
    if error.is_bad_input() { Failure::input(error) } else { Failure::runtime(error) }
}

fn print_summary(d: &Diagnosis) {
    println!("where the nominal's residual lives:");
    for line in &d.location.summary {
        println!("  - {line}");
    }
    if d.effects.is_empty() {
        println!("no missing physics: nothing beats the calibrated nominal beyond the noise");
    }
    let mut rows =
        vec![["effect", "parameter", "value", "95% interval", "ΔBIC", "held-out RSS ratio"].map(String::from).to_vec()];
    for e in &d.effects {
        for (k, (name, value)) in e.params.iter().enumerate() {
            let ci = e.ci95[name];
            rows.push(vec![
                if k == 0 { e.name.to_string() } else { String::new() },
                name.to_string(),
                cell(*value),
                format!("[{}, {}]", cell(ci[0]), cell(ci[1])),
                if k == 0 { cell(e.evidence.delta_bic) } else { String::new() },
                if k == 0 { cell(e.evidence.validation_rss_ratio) } else { String::new() },
            ]);
        }
    }
    if rows.len() > 1 {
        print!("{}", table::render(&rows));
    }
    let f = &d.fit;
    println!(
        "NRMSE fit {} -> {}, held out {} -> {}",
        cell(f.nrmse_nominal),
        cell(f.nrmse_augmented),
        cell(f.nrmse_nominal_validation),
        cell(f.nrmse_augmented_validation)
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_input_exits_2_and_numeric_failure_exits_1() {
        let input = Error::Unsuitable("config a: every recording is held out".into());
        let numeric = Error::Numeric("the nominal model's fit failed".into());
        assert_eq!(failure(input).code, 2);
        assert_eq!(failure(numeric).code, 1);
    }
}
