//! The `nrev` binary: parse arguments, run, map errors to exit codes.

fn main() -> std::process::ExitCode {
    nrev::cli::main()
}
