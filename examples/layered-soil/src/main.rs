//! The `tractive` command line with the `layered` soil kind registered.

use std::process::ExitCode;

fn main() -> ExitCode {
    experiments::cli::main_with(layered_soil::registry())
}
