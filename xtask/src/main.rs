//! Project automation, run as `cargo xtask <task>` (alias in `.cargo/config.toml`).
//!
//! * `cargo xtask figures \[--only ID ...\] \[--out DIR\] \[--quick\] \[--jobs N\]`: builds the
//!   workspace in release and runs `experiments figures` with the given arguments.
//! * `cargo xtask tidy`: checks that `ARCHITECTURE.md`'s code map names every top-level
//!   folder and crate and only folders that exist, that the architecture invariants hold
//!   (no I/O, polars or concrete models where they do not belong), and that every data file
//!   opens with its provenance.
//!
//! xtask never links `experiments`: it spawns cargo, so that `cargo xtask` itself compiles in
//! seconds and polars is compiled once, in the release profile. The build step is
//! `cargo build --release --workspace --all-targets`, the same package and target selection
//! as `cargo test --workspace --release`, so both resolve the same features and share every
//! compiled dependency (a `cargo run -p experiments` resolves features for that package alone
//! and would compile polars a second time).

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};

mod tidy;

const USAGE: &str = "\
usage: cargo xtask <task>

tasks:
  figures [--only ID ...] [--out DIR] [--quick] [--jobs N]
      build in release and compute the paper's figures (default output: target/figures)
  tidy
      check the code map and the architecture invariants of ARCHITECTURE.md
  help
      this message";

fn main() -> Result<()> {
    let mut args = std::env::args().skip(1);
    match args.next().as_deref() {
        Some("figures") => figures(args.collect()),
        Some("tidy") => tidy::run(&workspace_root()),
        Some("help" | "--help" | "-h") | None => {
            println!("{USAGE}");
            Ok(())
        }
        Some(other) => bail!("unknown task `{other}`\n\n{USAGE}"),
    }
}

/// The workspace root (xtask lives one level below it).
fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

fn cargo() -> Command {
    Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()))
}

/// Checks the arguments of `figures` so that a typo fails before the build.
fn check_figure_args(args: &[String]) -> Result<()> {
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--quick" => {}
            // The guard consumes the option's value; the arm below accepts the option.
            "--out" | "--jobs" | "--data" if it.next().is_none() => {
                bail!("`{a}` needs a value\n\n{USAGE}")
            }
            "--out" | "--jobs" | "--data" => {}
            "--only" => {}
            s if s.starts_with("--") => bail!("unknown option `{s}`\n\n{USAGE}"),
            // Values of `--only` (it takes one or more ids).
            _ => {}
        }
    }
    Ok(())
}

fn figures(args: Vec<String>) -> Result<()> {
    check_figure_args(&args)?;
    let root = workspace_root();
    let status = cargo()
        .current_dir(&root)
        .args(["build", "--release", "--workspace", "--all-targets"])
        .status()
        .context("running cargo build")?;
    if !status.success() {
        bail!("cargo build --release --workspace --all-targets failed ({status})");
    }
    let target =
        std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from);
    let exe = target
        .join("release")
        .join(format!("experiments{}", std::env::consts::EXE_SUFFIX));
    let status = Command::new(&exe)
        .current_dir(&root)
        .arg("figures")
        .args(&args)
        .status()
        .with_context(|| format!("running {}", exe.display()))?;
    if !status.success() {
        bail!("experiments figures failed ({status})");
    }
    Ok(())
}
