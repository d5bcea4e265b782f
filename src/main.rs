//! The `poresph` binary: parses arguments, runs the library, maps errors to exit codes.

use std::process::ExitCode;

fn main() -> ExitCode {
    match poresph::cli::run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("poresph: error: {err:#}");
            ExitCode::from(2)
        }
    }
}
