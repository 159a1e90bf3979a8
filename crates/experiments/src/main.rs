//! The `tractive` command line with the built-in models (see [`experiments::cli`]).

use std::process::ExitCode;

fn main() -> ExitCode {
    experiments::cli::main_with(experiments::registry::Registry::builtin())
}
