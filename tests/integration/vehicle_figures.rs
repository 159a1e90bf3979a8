//! The vehicle figures end to end: a torque-split sweep (fig10) on the quick split
//! grid written to a temp dir and read back with polars — the table contract, units, nulls
//! for failed splits, no NaN — and its physics: the dynamic runs against the project's own
//! steady-state solver (V-15 T9), the central differential's split (V-6.4), the interior
//! power minimum on flat k'φ×g sand (V-14.2); the Fig. 12a load history; and byte-identical
//! tables for 1 and 2 threads.

use std::fs::File;

use polars::prelude::*;

use crate::common::{TempDir, quick_config};

const CONTRACT: [(&str, &str); 19] = [
    ("scenario", "-"),
    ("soil", "-"),
    ("method", "-"),
    ("split_rear_pct", "%"),
    ("status", "-"),
    ("power_kw", "kW"),
    ("slip_difference", "-"),
    ("slip_front", "-"),
    ("slip_rear", "-"),
    ("torque_total_nm", "N*m"),
    ("torque_front_axle_nm", "N*m"),
    ("torque_rear_axle_nm", "N*m"),
    ("load_front_n", "N"),
    ("load_rear_n", "N"),
    ("drawbar_pull_front_n", "N"),
    ("drawbar_pull_rear_n", "N"),
    ("sinkage_front_m", "m"),
    ("sinkage_rear_m", "m"),
    ("speed_kmh", "km/h"),
];

fn read(path: &std::path::Path) -> (DataFrame, std::sync::Arc<ArrowSchema>) {
    let df = ParquetReader::new(File::open(path).expect("open"))
        .finish()
        .expect("polars reads the table back");
    let schema = ParquetReader::new(File::open(path).expect("open"))
        .schema()
        .expect("arrow schema");
    (df, schema)
}

fn f64s(df: &DataFrame, name: &str) -> Vec<Option<f64>> {
    df.column(name)
        .expect("column")
        .f64()
        .map(|ca| (0..ca.len()).map(|i| ca.get(i)).collect())
        .expect("f64")
}

fn strs(df: &DataFrame, name: &str) -> Vec<String> {
    df.column(name)
        .expect("column")
        .str()
        .map(|ca| {
            (0..ca.len())
                .map(|i| ca.get(i).unwrap_or_default().to_owned())
                .collect()
        })
        .expect("str")
}

/// One row, by column name.
struct Row {
    soil: String,
    method: String,
    split: f64,
    status: String,
    v: std::collections::BTreeMap<&'static str, Option<f64>>,
}

fn rows(df: &DataFrame) -> Vec<Row> {
    let (soil, method, status) = (strs(df, "soil"), strs(df, "method"), strs(df, "status"));
    let split = f64s(df, "split_rear_pct");
    let cols: Vec<(&'static str, Vec<Option<f64>>)> = CONTRACT[5..]
        .iter()
        .map(|(n, _)| (*n, f64s(df, n)))
        .collect();
    (0..df.height())
        .map(|i| Row {
            soil: soil[i].clone(),
            method: method[i].clone(),
            split: split[i].expect("split is never null"),
            status: status[i].clone(),
            v: cols.iter().map(|(n, c)| (*n, c[i])).collect(),
        })
        .collect()
}

impl Row {
    fn get(&self, name: &str) -> f64 {
        self.v[name].unwrap_or_else(|| panic!("{name} of an ok row"))
    }
    fn ok(&self) -> bool {
        self.status == "steady"
    }
}

#[test]
fn fig10_quick_sweep_follows_the_contract_and_the_physics() {
    let dir = TempDir::new("fig10");
    let summary = experiments::run(&quick_config(dir.path(), &["fig10"], 2)).expect("fig10 runs");
    let files = &summary.figures[0].paths;
    for p in [&files.parquet, &files.png, &files.svg, &summary.report] {
        assert!(p.is_file(), "{} missing", p.display());
    }
    let (df, schema) = read(&files.parquet);
    let names: Vec<&str> = df.get_column_names().iter().map(|n| n.as_str()).collect();
    let expected: Vec<&str> = CONTRACT.iter().map(|c| c.0).collect();
    assert_eq!(
        &names[..CONTRACT.len()],
        &expected[..],
        "contract columns first, in order"
    );
    for (name, unit) in CONTRACT {
        let md = schema
            .get(name)
            .and_then(|f| f.metadata.as_ref())
            .expect("field metadata");
        assert_eq!(
            md.get("unit").map(|u| u.as_str()),
            Some(unit),
            "unit of {name}"
        );
    }
    // Quick grid: splits 0, 50, 100 × 2 methods × 2 sand readings, sorted.
    let rows = rows(&df);
    assert_eq!(rows.len(), 3 * 2 * 2);
    let keys: Vec<(String, String, f64)> = rows
        .iter()
        .map(|r| (r.soil.clone(), r.method.clone(), r.split))
        .collect();
    let mut sorted = keys.clone();
    sorted.sort_by(|a, b| (&a.0, &a.1).cmp(&(&b.0, &b.1)).then(a.2.total_cmp(&b.2)));
    assert_eq!(keys, sorted, "rows sorted by soil, method, split");
    assert!(strs(&df, "scenario").iter().all(|s| s == "fig10"));
    for r in &rows {
        assert!(r.method == "dynamic" || r.method == "steady_state");
        // No NaN anywhere; a split without an operating point is null in every value column.
        for (name, v) in &r.v {
            if let Some(x) = v {
                assert!(x.is_finite(), "{name} = {x}");
            }
        }
        let has_values = r.v["power_kw"].is_some();
        let operating = r.status == "steady" || r.status == "not_steady";
        assert_eq!(
            has_values, operating,
            "{} {} {}% {}",
            r.soil, r.method, r.split, r.status
        );
        if !operating {
            assert!(r.v.values().all(Option::is_none), "failed row has values");
        }
        if r.ok() {
            // V-6.4: the central differential delivers λ T_tot to the rear axle.
            let (t, front, rear) = (
                r.get("torque_total_nm"),
                r.get("torque_front_axle_nm"),
                r.get("torque_rear_axle_nm"),
            );
            assert!(t > 0.0);
            assert!(
                (rear - r.split / 100.0 * t).abs() <= 1e-9 * t,
                "{rear} vs {t}"
            );
            assert!((front + rear - t).abs() <= 1e-9 * t);
            assert!(
                (r.get("slip_difference") - (r.get("slip_front") - r.get("slip_rear")).abs()).abs()
                    < 1e-12
            );
            assert!(
                (r.get("speed_kmh") - 25.0).abs() < 0.1,
                "speed {}",
                r.get("speed_kmh")
            );
            // Flat ground: the drawbar pulls balance the drag only (< 40 N at 25 km/h).
            let sum_fx = 2.0 * (r.get("drawbar_pull_front_n") + r.get("drawbar_pull_rear_n"));
            assert!((0.0..60.0).contains(&sum_fx), "ΣFx {sum_fx} N");
        }
    }
    let find = |soil: &str, method: &str, split: f64| {
        rows.iter()
            .find(|r| r.soil == soil && r.method == method && (r.split - split).abs() < 1e-9)
            .unwrap_or_else(|| panic!("{soil} {method} {split}"))
    };
    // V-15 T9: dynamic vs steady-state power within 1 % wherever both are steady.
    let mut compared = 0;
    for soil in ["dry_sand", "dry_sand_kphi_g"] {
        for split in [0.0, 50.0, 100.0] {
            let (d, s) = (
                find(soil, "dynamic", split),
                find(soil, "steady_state", split),
            );
            if d.ok() && s.ok() {
                let rel = d.get("power_kw") / s.get("power_kw") - 1.0;
                assert!(rel.abs() <= 0.01, "{soil} {split}%: ΔP/P = {rel}");
                assert!((d.get("slip_front") - s.get("slip_front")).abs() <= 0.005);
                assert!((d.get("slip_rear") - s.get("slip_rear")).abs() <= 0.005);
                compared += 1;
            }
        }
    }
    assert!(
        compared >= 3,
        "only {compared} splits steady in both methods"
    );
    // V-14.2 (k'φ×g reading): every split is feasible on flat sand and the power minimum is
    // interior — AWD 50/50 is cheaper than either 2WD end, in both methods.
    for method in ["dynamic", "steady_state"] {
        let p = |s| find("dry_sand_kphi_g", method, s).get("power_kw");
        assert!(
            p(50.0) < p(0.0) && p(50.0) < p(100.0),
            "{method}: {} {} {}",
            p(0.0),
            p(50.0),
            p(100.0)
        );
        // The towed axle of a 2WD run drags at negative slip (compaction resistance).
        let fwd = find("dry_sand_kphi_g", method, 0.0);
        assert!(fwd.get("slip_rear") < 0.0 && fwd.get("drawbar_pull_rear_n") < 0.0);
    }
    let report = std::fs::read_to_string(&summary.report).expect("report");
    assert!(report.contains("## fig10"));
    assert!(report.contains("dynamic vs steady-state power"));
}

#[test]
fn fig12a_fwd_load_history_puts_more_load_on_the_front_wheels() {
    let dir = TempDir::new("fig12a");
    let summary = experiments::run(&quick_config(dir.path(), &["fig12a"], 2)).expect("fig12a runs");
    let (df, _) = read(&summary.figures[0].paths.parquet);
    let (soil, drive, t) = (strs(&df, "soil"), strs(&df, "drive"), f64s(&df, "t_s"));
    let (ff, fr) = (f64s(&df, "load_front_n"), f64s(&df, "load_rear_n"));
    let mut n = 0;
    for i in 0..df.height() {
        assert_eq!(drive[i], "FWD");
        let (t, f, r) = (
            t[i].expect("t"),
            ff[i].expect("Fz front"),
            fr[i].expect("Fz rear"),
        );
        assert!((0.0..=15.0 + 1e-9).contains(&t));
        if soil[i] == "dry_sand_kphi_g" {
            // CG at a = 1.30 m: front above rear at every sample (static 7380 / 5745 N, V-3).
            assert!(f > r, "t = {t}: {f} vs {r}");
            n += 1;
        }
    }
    // 100 Hz over 0–15 s.
    assert_eq!(n, 1501);
}

#[test]
fn vehicle_figure_bytes_do_not_depend_on_the_number_of_threads() {
    let (one, two) = (TempDir::new("vdet1"), TempDir::new("vdet2"));
    let figs = ["fig10"];
    experiments::run(&quick_config(one.path(), &figs, 1)).expect("run with 1 thread");
    experiments::run(&quick_config(two.path(), &figs, 2)).expect("run with 2 threads");
    for name in ["fig10.parquet", "REPORT.md"] {
        let a = std::fs::read(one.path().join(name)).expect("read 1-thread output");
        let b = std::fs::read(two.path().join(name)).expect("read 2-thread output");
        assert!(a == b, "{name} differs between 1 and 2 threads");
    }
}
