//! The binary's library function end to end: both tables written into a temp dir, read back
//! with polars, columns and unit metadata checked, and the physics visible in them.

use std::collections::BTreeMap;
use std::fs::File;

use layered_soil::run::{RunOptions, SOFT_ONLY_SUFFIX, run};
use polars::prelude::*;

use crate::common::TempDir;

const WHEEL_COLUMNS: [(&str, &str); 10] = [
    ("soil", "-"),
    ("case", "-"),
    ("hardpan_depth_m", "m"),
    ("load_n", "N"),
    ("slip", "-"),
    ("drawbar_pull_n", "N"),
    ("torque_nm", "N*m"),
    ("sinkage_m", "m"),
    ("tractive_efficiency", "-"),
    ("status", "-"),
];

const SPLIT_COLUMNS: [(&str, &str); 10] = [
    ("soil", "-"),
    ("case", "-"),
    ("split_rear_pct", "%"),
    ("power_kw", "kW"),
    ("slip_front", "-"),
    ("slip_rear", "-"),
    ("sinkage_front_m", "m"),
    ("sinkage_rear_m", "m"),
    ("torque_total_nm", "N*m"),
    ("status", "-"),
];

fn read(path: &std::path::Path) -> (DataFrame, BTreeMap<String, String>) {
    let df = ParquetReader::new(File::open(path).unwrap())
        .finish()
        .unwrap();
    let mut reader = ParquetReader::new(File::open(path).unwrap());
    let schema = reader.schema().unwrap();
    let units = schema
        .iter_values()
        .map(|f| {
            let unit = f
                .metadata
                .as_ref()
                .and_then(|m| m.get("unit"))
                .map(ToString::to_string)
                .unwrap_or_default();
            (f.name.to_string(), unit)
        })
        .collect();
    (df, units)
}

fn f64s(df: &DataFrame, name: &str) -> Vec<Option<f64>> {
    let ca = df.column(name).unwrap().f64().unwrap().clone();
    (0..ca.len()).map(|i| ca.get(i)).collect()
}

fn strs(df: &DataFrame, name: &str) -> Vec<String> {
    let ca = df.column(name).unwrap().str().unwrap().clone();
    (0..ca.len())
        .map(|i| ca.get(i).unwrap_or_default().to_owned())
        .collect()
}

fn check_columns(df: &DataFrame, units: &BTreeMap<String, String>, expected: &[(&str, &str)]) {
    let names: Vec<String> = df
        .get_column_names()
        .iter()
        .map(|s| s.to_string())
        .collect();
    let want: Vec<String> = expected.iter().map(|(n, _)| (*n).to_owned()).collect();
    assert_eq!(names, want);
    for (name, unit) in expected {
        assert_eq!(units.get(*name).map(String::as_str), Some(*unit), "{name}");
    }
}

#[test]
fn run_writes_both_tables_with_units_and_the_hardpan_shows_in_them() {
    let dir = TempDir::new("e2e");
    let summary = run(&RunOptions::new(dir.path())).unwrap();
    assert!(summary.wheel_table.starts_with(dir.path()));

    // Wheel sweep: 2 soils x 2 cases x 17 slips, all solved.
    let (df, units) = read(&summary.wheel_table);
    check_columns(&df, &units, &WHEEL_COLUMNS);
    assert_eq!(df.height(), 2 * 2 * 17);
    assert!(strs(&df, "status").iter().all(|s| s == "ok"));
    let (soils, cases) = (strs(&df, "soil"), strs(&df, "case"));
    let (slip, z0, fx) = (
        f64s(&df, "slip"),
        f64s(&df, "sinkage_m"),
        f64s(&df, "drawbar_pull_n"),
    );
    let depth = f64s(&df, "hardpan_depth_m");
    let d = depth[0].unwrap();
    // Point by point, first pass: the layered soil never sinks deeper than its soft layer
    // alone, and at s = 0.8 it sinks clearly less and pulls more.
    let first = |layered: bool| -> Vec<usize> {
        (0..df.height())
            .filter(|&i| {
                cases[i] == "first_pass" && soils[i].ends_with(SOFT_ONLY_SUFFIX) != layered
            })
            .collect()
    };
    let (lay, homo) = (first(true), first(false));
    assert_eq!(lay.len(), homo.len());
    for (&i, &j) in lay.iter().zip(&homo) {
        assert!((slip[i].unwrap() - slip[j].unwrap()).abs() < 1e-12);
        assert_eq!(depth[i], Some(d));
        assert_eq!(depth[j], None);
        assert!(
            z0[i].unwrap() <= z0[j].unwrap() + 1e-12,
            "slip {:?}",
            slip[i]
        );
    }
    let (i, j) = (*lay.last().unwrap(), *homo.last().unwrap());
    assert!(
        z0[j].unwrap() - z0[i].unwrap() > 0.01,
        "{:?} vs {:?}",
        z0[i],
        z0[j]
    );
    assert!(fx[i].unwrap() > fx[j].unwrap());

    // Split sweep: per soil 11 grid splits plus the optimum.
    let (df, units) = read(&summary.split_table);
    check_columns(&df, &units, &SPLIT_COLUMNS);
    assert_eq!(df.height(), 2 * 12);
    let (soils, cases, status) = (strs(&df, "soil"), strs(&df, "case"), strs(&df, "status"));
    let (split, power) = (f64s(&df, "split_rear_pct"), f64s(&df, "power_kw"));
    let mut optimum_power = BTreeMap::new();
    for soil in [soils[0].clone(), soils[12].clone()] {
        let rows: Vec<usize> = (0..df.height()).filter(|&i| soils[i] == soil).collect();
        let grid: Vec<usize> = rows
            .iter()
            .copied()
            .filter(|&i| cases[i] == "grid")
            .collect();
        let pcts: Vec<f64> = grid.iter().map(|&i| split[i].unwrap()).collect();
        let want: Vec<f64> = (0..=10).map(|k| f64::from(k) * 10.0).collect();
        assert_eq!(pcts, want);
        let opt = rows
            .iter()
            .copied()
            .find(|&i| cases[i] == "optimum")
            .unwrap();
        assert_eq!(status[opt], "ok");
        let p_opt = power[opt].unwrap();
        // The optimum is the minimum power: no feasible grid split needs less.
        for &i in &grid {
            if let Some(p) = power[i] {
                assert!(
                    p_opt <= p + 1e-9,
                    "{soil}: optimum {p_opt} kW, {} % {p} kW",
                    split[i].unwrap()
                );
            } else {
                assert_ne!(status[i], "ok");
            }
        }
        // Driving the SUV at 25 km/h on sand costs power, of the order of tens of kW.
        assert!(p_opt > 1.0 && p_opt < 200.0, "{soil}: {p_opt} kW");
        optimum_power.insert(soil, p_opt);
    }
    // A shallower rut means less compaction resistance: the layered soil needs less power.
    let layered = optimum_power[&soils[0]];
    let homo = optimum_power[&soils[12]];
    assert!(soils[12].ends_with(SOFT_ONLY_SUFFIX));
    assert!(
        layered < homo,
        "layered {layered} kW vs homogeneous {homo} kW"
    );
}
