//! `layered-soil`: runs the example's wheel slip sweep and vehicle torque-split sweep on the
//! layered soil and its soft layer alone, writes both tables as Parquet and prints where.

use std::path::PathBuf;

use anyhow::Context;
use clap::Parser;
use layered_soil::run::{RunOptions, run};

/// A soft sand layer over a hardpan: wheel slip sweep and torque-split sweep.
#[derive(Debug, Parser)]
#[command(version, about)]
struct Cli {
    /// Output directory of the Parquet tables.
    #[arg(long, default_value = "target/layered-soil")]
    out: PathBuf,
    /// Layered-soil file (default: the example's data/sand_over_hardpan.toml).
    #[arg(long)]
    soil: Option<PathBuf>,
    /// Vertical wheel load of the slip sweep [N].
    #[arg(long, default_value_t = 7000.0)]
    load: f64,
}

fn main() -> anyhow::Result<()> {
    let cli = Cli::parse();
    let mut opts = RunOptions::new(cli.out);
    if let Some(soil) = cli.soil {
        opts.soil_file = soil;
    }
    opts.load_n = cli.load;
    let summary = run(&opts).context("the layered-soil example failed")?;

    println!("wheel sweep, rigid wheel at {} N:", opts.load_n);
    println!(
        "  {:<40} {:<12} {:>5} {:>10} {:>10}",
        "soil", "case", "slip", "z0 [mm]", "Fx [N]"
    );
    for r in summary.wheel_rows.iter().filter(|r| {
        let pct = (r.slip * 100.0).round();
        [0.0, 20.0, 40.0, 80.0].contains(&pct)
    }) {
        match &r.result {
            Ok(s) => println!(
                "  {:<40} {:<12} {:>5.2} {:>10.2} {:>10.1}",
                r.soil,
                r.case,
                r.slip,
                s.sinkage_m * 1e3,
                s.drawbar_pull_n
            ),
            Err(e) => println!(
                "  {:<40} {:<12} {:>5.2} {}",
                r.soil,
                r.case,
                r.slip,
                e.kind()
            ),
        }
    }
    println!("torque-split sweep at {} km/h, flat:", opts.speed_kmh);
    println!(
        "  {:<40} {:<8} {:>7} {:>9} {:>8} {:>8}",
        "soil", "case", "rear %", "P [kW]", "s_front", "s_rear"
    );
    for r in &summary.split_rows {
        match &r.result {
            Ok(s) => println!(
                "  {:<40} {:<8} {:>7.1} {:>9.2} {:>8.4} {:>8.4}",
                r.soil,
                r.case,
                r.split_rear_pct,
                s.power_w / 1e3,
                s.front.slip,
                s.rear.slip
            ),
            Err(e) => println!(
                "  {:<40} {:<8} {:>7.1} {}",
                r.soil,
                r.case,
                r.split_rear_pct,
                e.kind()
            ),
        }
    }
    println!("optimal torque split:");
    for (soil, best) in &summary.optima {
        match best {
            Ok(b) => println!(
                "  {soil}: {:.1} % rear, P = {:.2} kW (50/50: {})",
                b.split_rear_pct,
                b.optimum.power_w / 1e3,
                b.power_at_50_w
                    .map_or("infeasible".to_owned(), |p| format!("{:.2} kW", p / 1e3))
            ),
            Err(e) => println!("  {soil}: {e}"),
        }
    }
    println!("wrote {}", summary.wheel_table.display());
    println!("wrote {}", summary.split_table.display());
    Ok(())
}
