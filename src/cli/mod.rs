//! The `nrev` command line: argument definitions and one function per subcommand.
//!
//! Exit codes: 0 success, 1 a failure while running, 2 bad input (arguments, files,
//! parameters out of range).

mod quarter;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Robustness studies of strut-mounted roller-screw inerters against helicopter N/rev vibration.
#[derive(Debug, Parser)]
#[command(name = "nrev", version, about, args_conflicts_with_subcommands = true)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// One operating point of the quarter-helicopter model (paper §3.1, Table 1 defaults).
    Quarter(quarter::QuarterArgs),
}

/// An error with the exit code it maps to.
#[derive(Debug)]
pub struct Failure {
    /// The error chain to print.
    pub error: anyhow::Error,
    /// Process exit code.
    pub code: u8,
}

impl Failure {
    /// Bad input: exit code 2.
    pub fn input(error: impl Into<anyhow::Error>) -> Self {
        Self { error: error.into(), code: 2 }
    }

    /// Failure while running: exit code 1.
    pub fn runtime(error: impl Into<anyhow::Error>) -> Self {
        Self { error: error.into(), code: 1 }
    }
}

/// Parse the process arguments and run; errors print as `error: ...` with their chain.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let outcome = match cli.command {
        Command::Quarter(args) => quarter::run(&args),
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("error: {:#}", failure.error);
            ExitCode::from(failure.code)
        }
    }
}
