//! The paper's stated trends, checked on the tables that `experiments` writes (fig03, fig05,
//! fig06 on the quick grids, read back with polars), and the report's numbers traced back to
//! those tables.

use std::collections::BTreeMap;
use std::fs::File;
use std::path::Path;

use polars::prelude::*;

use crate::common::{TempDir, quick_config};

const SOILS: [&str; 2] = ["dry_sand", "dry_sand_kphi_g"];

fn read(path: &Path) -> DataFrame {
    ParquetReader::new(File::open(path).expect("open"))
        .finish()
        .expect("read")
}

fn f64s(df: &DataFrame, name: &str) -> Vec<f64> {
    let ca = df.column(name).expect("column").f64().expect("f64");
    (0..ca.len())
        .map(|i| ca.get(i).expect("no null in an ok table"))
        .collect()
}

fn strs(df: &DataFrame, name: &str) -> Vec<String> {
    let ca = df.column(name).expect("column").str().expect("str");
    (0..ca.len())
        .map(|i| ca.get(i).unwrap_or_default().to_owned())
        .collect()
}

/// `(soil, case, load in N, slip in hundredths) -> value` of a sweep table.
fn index(df: &DataFrame, value: &str) -> BTreeMap<(String, String, i64, i64), f64> {
    let (soil, case) = (strs(df, "soil"), strs(df, "case"));
    let (load, slip, v) = (f64s(df, "load_n"), f64s(df, "slip"), f64s(df, value));
    (0..df.height())
        .map(|i| {
            (
                (
                    soil[i].clone(),
                    case[i].clone(),
                    load[i].round() as i64,
                    (slip[i] * 100.0).round() as i64,
                ),
                v[i],
            )
        })
        .collect()
}

struct Run {
    _dir: TempDir,
    fig03: DataFrame,
    fig05: DataFrame,
    fig06: DataFrame,
    report: String,
}

fn run() -> Run {
    let dir = TempDir::new("physics");
    let s = experiments::run(&quick_config(dir.path(), &["fig03", "fig05", "fig06"], 2))
        .expect("figures run");
    let p = |id: &str| {
        s.figures
            .iter()
            .find(|f| f.id == id)
            .map(|f| f.paths.parquet.clone())
            .expect("figure written")
    };
    Run {
        fig03: read(&p("fig03")),
        fig05: read(&p("fig05")),
        fig06: read(&p("fig06")),
        report: std::fs::read_to_string(&s.report).expect("report"),
        _dir: dir,
    }
}

#[test]
fn stated_trends_hold_and_the_report_quotes_the_tables() {
    let r = run();
    for df in [&r.fig03, &r.fig05, &r.fig06] {
        assert!(strs(df, "status").iter().all(|s| s == "ok"));
    }

    // Fig. 3: the undisturbed density is the soil's unit weight over g, and compaction raises
    // it with every pass, more after a slipping pass than after a towed one.
    let (soil, case) = (strs(&r.fig03, "soil"), strs(&r.fig03, "case"));
    let n = {
        let ca = r.fig03.column("n_passes").expect("n").u32().expect("u32");
        (0..ca.len())
            .map(|i| ca.get(i).unwrap_or(0))
            .collect::<Vec<_>>()
    };
    let rho = f64s(&r.fig03, "density_g_cm3");
    for i in 0..r.fig03.height() {
        if n[i] == 0 {
            assert!((rho[i] - 15696.0 / 9.81 / 1000.0).abs() < 1e-12);
        } else {
            assert_eq!((&soil[i], &case[i]), (&soil[i - 1], &case[i - 1]));
            assert!(
                rho[i] > rho[i - 1],
                "row {i}: density must grow with passes"
            );
        }
    }

    // Fig. 5: a second pass pulls more and sinks less; a driven first pass more so.
    let fx = index(&r.fig05, "drawbar_pull_n");
    let z = index(&r.fig05, "sinkage_m");
    let mut compared = 0;
    for ((soil, case, load, slip), f1) in &fx {
        if case != "first_pass" || *slip == 0 {
            continue;
        }
        let key = |c: &str| (soil.clone(), c.to_owned(), *load, *slip);
        let (ft, fd) = (
            fx[&key("second_pass_after_towed")],
            fx[&key("second_pass_after_driven")],
        );
        let (z1, zt, zd) = (
            z[&key("first_pass")],
            z[&key("second_pass_after_towed")],
            z[&key("second_pass_after_driven")],
        );
        assert!(
            fd > ft && ft > *f1,
            "{soil} {load} N s = {slip}%: Fx {f1} {ft} {fd}"
        );
        assert!(
            zd < zt && zt < z1,
            "{soil} {load} N s = {slip}%: z {z1} {zt} {zd}"
        );
        compared += 1;
    }
    assert_eq!(compared, 2 * 3 * 4);

    // Fig. 6: the efficiency peaks strictly inside the slip range, and the report quotes the
    // peak that the table holds.
    let eta = index(&r.fig06, "tractive_efficiency");
    for soil in SOILS {
        let curve: Vec<(i64, f64)> = eta
            .iter()
            .filter(|((s, c, _, _), _)| s == soil && c == "nominal")
            .map(|((_, _, _, slip), e)| (*slip, *e))
            .collect();
        let (first, last) = (curve[0].0, curve[curve.len() - 1].0);
        let best = curve
            .iter()
            .copied()
            .reduce(|a, b| if b.1 > a.1 { b } else { a })
            .expect("points");
        assert!(
            best.0 > first && best.0 < last,
            "{soil}: peak at {}%",
            best.0
        );
        let quoted = format!("{:.3} at s = {:.2}", best.1, best.0 as f64 / 100.0);
        assert!(
            r.report.lines().any(|l| l
                .starts_with(&format!("| {soil} | peak η_t: radius_0.45 vs nominal"))
                && l.contains(&format!("vs {quoted}"))),
            "{soil}: report does not quote the nominal peak {quoted}"
        );
    }
}
