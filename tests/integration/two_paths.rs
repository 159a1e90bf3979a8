//! The one vehicle model for 2 to 5 axles against the outputs of the code it replaced.
//!
//! Until the two-axle and the N-axle vehicles became one model, each had its own simulation,
//! steady-state solver, reserve search and optimiser. Their outputs for every vehicle figure
//! (quick grids), the scenarios that no figure runs and both shipped maps are kept in
//! `integration/fixtures/two_paths/` (see its README). The two paths did not run the same
//! algorithm as the one model does, so bit-identity is not the bound; this test holds the
//! one model's outputs to these bounds, column by column, and fails with the first violation:
//!
//! * every status, binding limit, method and other non-numeric cell identical, and every
//!   verdict of `REPORT.md`'s vehicle sections identical;
//! * steady-state loads and drawbar pulls within 1e-3 N, slips within 1e-9, powers, torques
//!   and everything else within 1e-6 relative;
//! * traction reserves within 1e-4 of the reserve, gradeabilities and their brackets within
//!   ±0.1 percentage points;
//! * dynamic runs' steady-window means (the `dynamic` sweep rows) within 1e-6 relative, and a
//!   run's end time within one step of the shipped scenarios (2 ms);
//! * time histories, which the bounds above do not name, within 1e-6 relative too, with a
//!   floor of 1e-7 in slip: the vehicles with more than two axles now record the first
//!   axle's raw slip in its rut, as two-axle vehicles always did, where they recorded
//!   `max(0, s)`; the wheels behind read `max(0, ·)` of the interpolated record, so where the
//!   first axle's slip changes sign in the transient the 6×6's second-axle slip moves by up
//!   to 7e-8. That is a thousandth of the 1e-4 by which the step-convergence test lets a slip
//!   differ between the shipped step and 1 ms.
//!
//! Relative bounds have absolute floors in each column's unit (1e-9 for slips and metres,
//! 1e-6 for newtons, newton metres and watts), so that values at zero compare sensibly.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use experiments::registry::Registry;
use polars::prelude::*;

use crate::common::{TempDir, data_dir, quick_config};

/// The time step of every shipped scenario \[s\] (their `dt_s`).
const STEP_S: f64 = 2e-3;

/// The vehicle figures: every figure whose table a vehicle computes.
const FIGURES: [&str; 9] = [
    "fig09",
    "fig10",
    "fig11",
    "fig12",
    "fig12a",
    "fig13",
    "fig14a",
    "fig14b",
    "fig_axles",
];

/// Scenarios that no figure runs.
const SCENARIOS: [&str; 2] = ["bekker_sands", "axles_6x6"];

/// The shipped maps.
const MAPS: [&str; 2] = ["example", "axles"];

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("integration/fixtures/two_paths")
}

/// What a cell may move by.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Bound {
    /// `|new − old| ≤ tol`.
    Abs(f64),
    /// `|new − old| ≤ max(rel |old|, floor)`.
    Rel { rel: f64, floor: f64 },
}

impl Bound {
    fn admits(self, old: f64, new: f64) -> bool {
        let d = (new - old).abs();
        match self {
            Self::Abs(tol) => d <= tol,
            Self::Rel { rel, floor } => d <= (rel * old.abs()).max(floor),
        }
    }
}

/// What a table row is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Row {
    /// A steady state (direct solve, reserve, optimum).
    Steady,
    /// The steady-window means of a run to its outcome.
    Means,
    /// A sample of a time history.
    History,
}

/// The floor of a relative bound by the column's unit.
fn floor_of(column: &str, row: Row) -> f64 {
    if column.starts_with("slip") {
        if row == Row::History { 1e-7 } else { 1e-9 }
    } else if column.ends_with("_m") || column.ends_with("_rad") {
        1e-9
    } else {
        1e-6
    }
}

/// The bound of `column` in a row of kind `row`.
fn bound(column: &str, row: Row) -> Bound {
    let rel = |rel| Bound::Rel {
        rel,
        floor: floor_of(column, row),
    };
    if column == "t_s" {
        return Bound::Abs(1e-12);
    }
    if column == "run_end_s" {
        return Bound::Abs(STEP_S + 1e-12);
    }
    if row != Row::Steady {
        return rel(1e-6);
    }
    if column.starts_with("slip") {
        Bound::Abs(1e-9)
    } else if column.starts_with("reserve_n") {
        Bound::Rel {
            rel: 1e-4,
            floor: 1e-3,
        }
    } else if column.starts_with("gradeability") || column.starts_with("bracket_") {
        Bound::Abs(0.1)
    } else if column.starts_with("load") || column.starts_with("drawbar_pull") {
        Bound::Abs(1e-3)
    } else {
        rel(1e-6)
    }
}

fn read(path: &Path) -> DataFrame {
    ParquetReader::new(File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())))
        .finish()
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Compares `new` with the fixture `old` cell by cell; the first violation, if any.
fn compare(name: &str, old: &DataFrame, new: &DataFrame) -> Result<(), String> {
    let cols = |df: &DataFrame| -> Vec<String> {
        df.get_column_names()
            .iter()
            .map(|c| c.to_string())
            .collect()
    };
    if cols(old) != cols(new) {
        return Err(format!(
            "{name}: columns {:?}, the fixture has {:?}",
            cols(new),
            cols(old)
        ));
    }
    if old.height() != new.height() {
        return Err(format!(
            "{name}: {} rows, the fixture has {}",
            new.height(),
            old.height()
        ));
    }
    // A time history (a `t_s` column) is dynamic throughout; a sweep row is when its method
    // says so.
    let history = old.column("t_s").is_ok();
    let method: Option<Vec<Option<String>>> = old.column("method").ok().map(|c| {
        let c = c.str().expect("method is text");
        (0..c.len()).map(|i| c.get(i).map(str::to_owned)).collect()
    });
    let kind = |row: usize| {
        if history {
            Row::History
        } else if method
            .as_ref()
            .is_some_and(|m| m[row].as_deref() == Some("dynamic"))
        {
            Row::Means
        } else {
            Row::Steady
        }
    };
    for column in cols(old) {
        let (a, b) = (
            old.column(&column).expect("column"),
            new.column(&column).expect("column"),
        );
        if a.dtype() != b.dtype() {
            return Err(format!(
                "{name}.{column}: type {}, the fixture has {}",
                b.dtype(),
                a.dtype()
            ));
        }
        if a.dtype() == &DataType::Float64 {
            let (a, b) = (a.f64().expect("f64"), b.f64().expect("f64"));
            for row in 0..a.len() {
                let (x, y) = (a.get(row), b.get(row));
                let ok = match (x, y) {
                    (None, None) => true,
                    (Some(x), Some(y)) => bound(&column, kind(row)).admits(x, y),
                    _ => false,
                };
                if !ok {
                    return Err(format!(
                        "{name}.{column} row {row}: {y:?} against the fixture's {x:?} (bound {:?})",
                        bound(&column, kind(row))
                    ));
                }
            }
        } else {
            let (a, b) = (a.as_materialized_series(), b.as_materialized_series());
            for row in 0..a.len() {
                let (x, y) = (a.get(row).expect("cell"), b.get(row).expect("cell"));
                if x != y {
                    return Err(format!(
                        "{name}.{column} row {row}: {y} against the fixture's {x}"
                    ));
                }
            }
        }
    }
    Ok(())
}

/// `(section, row without its verdict, verdict)` of every table row of `REPORT.md`'s
/// sections of the vehicle figures.
fn verdicts(report: &str) -> Vec<(String, String, String)> {
    let mut section = String::new();
    let mut out = Vec::new();
    for line in report.lines() {
        if let Some(title) = line.strip_prefix("## ") {
            section = title.split(':').next().unwrap_or_default().to_owned();
            continue;
        }
        if !FIGURES.contains(&section.as_str()) || !line.starts_with("| ") {
            continue;
        }
        let cells: Vec<&str> = line.trim_matches('|').split(" | ").collect();
        if cells.len() < 3 || cells[0].starts_with("---") {
            continue;
        }
        // The row's key is what it checks (its first two cells: soil or scenario, quantity);
        // its verdict is the last cell.
        let key = format!("{} | {}", cells[0].trim(), cells[1].trim());
        out.push((
            section.clone(),
            key,
            cells[cells.len() - 1].trim().to_owned(),
        ));
    }
    out
}

/// Every Parquet file below `dir`, relative to it, sorted.
fn parquet_files(dir: &Path) -> Vec<PathBuf> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).expect("read dir") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                walk(root, &path, out);
            } else if path.extension().is_some_and(|e| e == "parquet") {
                out.push(path.strip_prefix(root).expect("below root").to_owned());
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

/// Compares every fixture table below `fixture` with the same file below `output`.
fn compare_tree(label: &str, fixture: &Path, output: &Path) {
    let files = parquet_files(fixture);
    assert!(!files.is_empty(), "{label}: no fixture tables");
    for rel in files {
        let new = output.join(&rel);
        assert!(new.exists(), "{label}: {} was not written", rel.display());
        let name = format!("{label}/{}", rel.display());
        if let Err(e) = compare(&name, &read(&fixture.join(&rel)), &read(&new)) {
            panic!("{e}");
        }
    }
}

fn tractive(args: &[&str]) {
    let mut argv = vec!["tractive"];
    argv.extend_from_slice(args);
    let code = experiments::cli::main_from(argv, Registry::builtin());
    assert!(code == ExitCode::SUCCESS, "tractive {args:?} failed");
}

#[test]
fn vehicle_figures_stay_within_the_bounds_of_the_two_paths() {
    let out = TempDir::new("two-paths-figures");
    experiments::run(&quick_config(out.path(), &FIGURES, 2)).expect("quick vehicle figures");
    compare_tree("figures", &fixtures().join("figures"), out.path());
    let report = |p: &Path| std::fs::read_to_string(p.join("REPORT.md")).expect("report");
    let (old, new) = (
        verdicts(&report(&fixtures().join("figures"))),
        verdicts(&report(out.path())),
    );
    assert!(!old.is_empty(), "no vehicle checks in the fixture report");
    assert_eq!(old.len(), new.len(), "a different number of vehicle checks");
    for (o, n) in old.iter().zip(&new) {
        assert_eq!(
            (&o.0, &o.1, &o.2),
            (&n.0, &n.1, &n.2),
            "a REPORT verdict changed"
        );
    }
}

#[test]
fn scenarios_stay_within_the_bounds_of_the_two_paths() {
    for scenario in SCENARIOS {
        let out = TempDir::new("two-paths-scenario");
        let file = data_dir().join(format!("scenarios/{scenario}.toml"));
        tractive(&[
            "run",
            file.to_str().expect("utf-8 path"),
            "--quick",
            "--out",
            out.path().to_str().expect("utf-8 path"),
        ]);
        compare_tree(
            scenario,
            &fixtures().join("scenarios").join(scenario),
            out.path(),
        );
    }
}

#[test]
fn maps_stay_within_the_bounds_of_the_two_paths() {
    for map in MAPS {
        let out = TempDir::new("two-paths-map");
        let file = data_dir().join(format!("maps/{map}.toml"));
        tractive(&[
            "map",
            file.to_str().expect("utf-8 path"),
            "--jobs",
            "2",
            "--out",
            out.path().join("map").to_str().expect("utf-8 path"),
        ]);
        compare_tree(
            map,
            &fixtures().join("maps").join(map),
            &out.path().join("map"),
        );
    }
}

/// The comparison is not vacuous: each kind of bound rejects a change just beyond it.
#[test]
fn the_bounds_reject_changes_beyond_them() {
    let table = |slip: f64, load: f64, status: &str| {
        df!(
            "method" => ["steady_state"],
            "slip_front" => [slip],
            "load_front_n" => [load],
            "status" => [status],
        )
        .expect("frame")
    };
    let old = table(0.1, 3000.0, "steady");
    assert!(compare("t", &old, &table(0.1 + 5e-10, 3000.0 + 5e-4, "steady")).is_ok());
    assert!(compare("t", &old, &table(0.1 + 2e-9, 3000.0, "steady")).is_err());
    assert!(compare("t", &old, &table(0.1, 3000.0 + 2e-3, "steady")).is_err());
    assert!(compare("t", &old, &table(0.1, 3000.0, "failed_traction")).is_err());
    assert!(bound("reserve_n", Row::Steady).admits(1000.0, 1000.09));
    assert!(!bound("reserve_n", Row::Steady).admits(1000.0, 1000.11));
    assert!(!bound("gradeability_pct", Row::Steady).admits(20.0, 20.11));
    assert!(!bound("run_end_s", Row::Means).admits(1.0, 1.0 + 2.1e-3));
    assert!(!bound("power_kw", Row::Means).admits(50.0, 50.0 * (1.0 + 2e-6)));
    assert!(!bound("slip_front", Row::Means).admits(0.01, 0.01 + 2e-8));
    assert!(!bound("slip_2", Row::History).admits(0.01, 0.01 + 2e-7));
    let report = "## fig10: x\n\n| a | b | c | ✓ yes |\n|---|---|---|---|\n";
    assert_eq!(verdicts(report).len(), 1);
    assert_eq!(verdicts(report)[0].2, "✓ yes");
}
