//! `experiments figures [--only ID ...] [--out DIR] [--quick] [--jobs N] [--data DIR]`:
//! computes the paper's figures and prints where each file went.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context as _;
use clap::{Parser, Subcommand};
use experiments::run::{default_data_dir, default_out_dir};
use experiments::{RunConfig, run};

/// Figures of Senatore & Sandu (2011) from the parameter files.
#[derive(Debug, Parser)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Compute the figures: Parquet tables, PNG and SVG plots, REPORT.md.
    Figures {
        /// Only these figures (repeatable), e.g. `--only fig04`.
        #[arg(long, value_name = "ID", num_args = 1..)]
        only: Vec<String>,
        /// Output directory [default: target/figures].
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Coarser slip grids (for CI).
        #[arg(long)]
        quick: bool,
        /// Worker threads [default: one per core]. Outputs do not depend on it.
        #[arg(long, value_name = "N")]
        jobs: Option<usize>,
        /// Data directory with `soils/` and `tires/` [default: the workspace's data/].
        #[arg(long, value_name = "DIR")]
        data: Option<PathBuf>,
    },
    /// List the figures of the registry.
    List,
}

fn main() -> anyhow::Result<()> {
    match Cli::parse().command {
        Command::List => {
            for f in experiments::figures::registry() {
                println!("{}  {}", f.id(), f.title());
            }
        }
        Command::Figures {
            only,
            out,
            quick,
            jobs,
            data,
        } => {
            let cfg = RunConfig {
                data_dir: data.unwrap_or_else(default_data_dir),
                out_dir: out.unwrap_or_else(default_out_dir),
                only,
                quick,
                jobs,
                progress: true,
            };
            let start = Instant::now();
            let summary = run(&cfg).with_context(|| {
                format!(
                    "computing figures from {} into {}",
                    cfg.data_dir.display(),
                    cfg.out_dir.display()
                )
            })?;
            for f in &summary.figures {
                println!(
                    "{}: {} rows, report {}/{} lines match",
                    f.id, f.rows, f.matched.0, f.matched.1
                );
                for p in [&f.paths.parquet, &f.paths.png, &f.paths.svg] {
                    println!("  wrote {}", p.display());
                }
            }
            println!("wrote {}", summary.report.display());
            println!("done in {:.1} s", start.elapsed().as_secs_f64());
        }
    }
    Ok(())
}
