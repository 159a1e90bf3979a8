//! The `tractive` command line with the `plate_wheel` tire kind registered.

use std::process::ExitCode;

fn main() -> ExitCode {
    experiments::cli::main_with(plate_wheel::registry())
}
