//! Project automation, run as `cargo xtask <task>` (alias in `.cargo/config.toml`).
//!
//! * `cargo xtask figures \[--only ID ...\] \[--out DIR\] \[--quick\] \[--jobs N\]`: builds the
//!   workspace in release and runs `tractive figures` with the given arguments.
//! * `cargo xtask fuzz --cases N \[--seed S\] \[--tables M\]`: fresh random exploration of
//!   every property test (tire models, soil contract, tabulated tire, parameter files) with
//!   `N` cases each (`M` tables of 1000 queries for the tabulated tire, default 100) from base
//!   seed `S` (default: from the clock); prints the seed first, so that a failure can be
//!   replayed. The README's test command runs the same properties on fixed seeds.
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

mod bench;
mod tidy;

const USAGE: &str = "\
usage: cargo xtask <task>

tasks:
  figures [--only ID ...] [--out DIR] [--quick] [--jobs N]
      build in release and compute the paper's figures (default output: target/figures)
  bench [--smoke]
      run the Criterion benchmarks and time the figure runs; print one table of medians
      against the speed targets (--smoke: only check that every benchmark runs)
  fuzz --cases N [--seed S] [--tables M]
      run every property test afresh: N cases each (M tables for the tabulated tire,
      default 100) from base seed S (default: from the clock; printed first)
  tidy
      check the code map and the architecture invariants of ARCHITECTURE.md
  help
      this message";

fn main() -> Result<()> {
    let mut args = std::env::args().skip(1);
    match args.next().as_deref() {
        Some("figures") => figures(args.collect()),
        Some("bench") => bench::run(args.collect()),
        Some("fuzz") => fuzz(args.collect()),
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

/// The release build of every target, the selection the tests compile (so a figure run
/// after the tests compiles nothing).
fn release_build(root: &Path) -> Result<()> {
    let status = cargo()
        .current_dir(root)
        .args(["build", "--release", "--workspace", "--all-targets"])
        .status()
        .context("running cargo build")?;
    if !status.success() {
        bail!("cargo build --release --workspace --all-targets failed ({status})");
    }
    Ok(())
}

fn figures(args: Vec<String>) -> Result<()> {
    check_figure_args(&args)?;
    let root = workspace_root();
    release_build(&root)?;
    let target =
        std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from);
    let exe = target
        .join("release")
        .join(format!("tractive{}", std::env::consts::EXE_SUFFIX));
    let status = Command::new(&exe)
        .current_dir(&root)
        .arg("figures")
        .args(&args)
        .status()
        .with_context(|| format!("running {}", exe.display()))?;
    if !status.success() {
        bail!("tractive figures failed ({status})");
    }
    Ok(())
}

/// Test-name filters that select the property tests (module paths) and the calibration's
/// interval-coverage tests (fresh seeds under a fuzz run).
const PROPERTY_FILTERS: [&str; 4] = [
    "proptests::",
    "zero_pass_identity::",
    "params_fuzz::",
    "coverage_of_",
];

fn fuzz(args: Vec<String>) -> Result<()> {
    let (mut cases, mut seed, mut tables) = (None, None, 100u64);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = |name: &str| -> Result<u64> {
            let v = it
                .next()
                .with_context(|| format!("`{name}` needs a value\n\n{USAGE}"))?;
            v.parse::<u64>()
                .with_context(|| format!("`{name} {v}`: not a whole number"))
        };
        match a.as_str() {
            "--cases" => cases = Some(value("--cases")?),
            "--seed" => seed = Some(value("--seed")?),
            "--tables" => tables = value("--tables")?,
            s => bail!("unknown argument `{s}`\n\n{USAGE}"),
        }
    }
    let Some(cases) = cases else {
        bail!("`fuzz` needs `--cases N`\n\n{USAGE}");
    };
    let seed = seed.unwrap_or_else(|| {
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(1, |d| d.as_nanos() as u64)
    });
    println!(
        "fuzz: base seed {seed}, {cases} cases per property, {tables} tables of 1000 queries \
         (replay: cargo xtask fuzz --cases {cases} --seed {seed} --tables {tables})"
    );
    let status = cargo()
        .current_dir(workspace_root())
        .env("TRACTIVE_FUZZ_CASES", cases.to_string())
        .env("TRACTIVE_FUZZ_SEED", seed.to_string())
        .env("TRACTIVE_FUZZ_CASES_TABULATED", tables.to_string())
        // The same package selection as the README's test command, so nothing is compiled
        // twice; the filters select the property tests.
        .args(["test", "--workspace", "--release", "--tests", "--"])
        .args(PROPERTY_FILTERS)
        .arg("--nocapture")
        .status()
        .context("running cargo test")?;
    println!(
        "fuzz: base seed {seed} ({})",
        if status.success() {
            "no failure"
        } else {
            "FAILED"
        }
    );
    if !status.success() {
        bail!("a property failed under base seed {seed}");
    }
    Ok(())
}
