//! The crate's binary end to end: tractive's command line with the `layered` kind runs the
//! crate's scenario (its soil beside the same sand without the hardpan), writes the sweep
//! table with the figures' contract (columns, unit metadata, parameter hash over the
//! layered soil's resolved parameters), and the hardpan shows in it; `wheel` and `validate`
//! accept the soil file.

use std::collections::BTreeMap;
use std::fs::File;
use std::path::Path;
use std::process::Command;

use polars::prelude::*;

use crate::common::{TempDir, example_data_dir, soil_path, workspace_data_dir};

const EXE: &str = env!("CARGO_BIN_EXE_layered-soil");

/// The first columns of every vehicle sweep table, with their units.
const SWEEP_COLUMNS: [(&str, &str); 8] = [
    ("scenario", "-"),
    ("soil", "-"),
    ("method", "-"),
    ("split_rear_pct", "%"),
    ("status", "-"),
    ("power_kw", "kW"),
    ("slip_difference", "-"),
    ("sinkage_front_m", "m"),
];

fn run(args: &[&str]) -> std::process::Output {
    let o = Command::new(EXE)
        .args(args)
        .output()
        .expect("run the binary");
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn read(path: &Path) -> (DataFrame, BTreeMap<String, String>) {
    let mut reader = ParquetReader::new(File::open(path).expect("table"));
    let meta: BTreeMap<String, String> = reader
        .get_metadata()
        .expect("footer")
        .key_value_metadata()
        .as_ref()
        .map(|kv| {
            kv.iter()
                .map(|e| (e.key.clone(), e.value.clone().unwrap_or_default()))
                .collect()
        })
        .unwrap_or_default();
    (reader.finish().expect("read"), meta)
}

fn strs(df: &DataFrame, name: &str) -> Vec<String> {
    let ca = df.column(name).unwrap().str().unwrap();
    (0..ca.len())
        .map(|i| ca.get(i).unwrap_or_default().to_owned())
        .collect()
}

fn f64s(df: &DataFrame, name: &str) -> Vec<Option<f64>> {
    let ca = df.column(name).unwrap().f64().unwrap();
    (0..ca.len()).map(|i| ca.get(i)).collect()
}

#[test]
fn the_binary_runs_the_scenario_and_the_hardpan_shows_in_the_table() {
    let dir = TempDir::new("e2e");
    let scenario = example_data_dir().join("scenarios/hardpan_fig10.toml");
    let data = workspace_data_dir();
    let out = dir.path().join("out");
    let to_str = |p: &Path| p.to_str().unwrap().to_owned();
    run(&[
        "run",
        &to_str(&scenario),
        "--data",
        &to_str(&data),
        "--quick",
        "--out",
        &to_str(&out),
    ]);
    let (df, meta) = read(&out.join("hardpan_fig10_sweep.parquet"));
    let names: Vec<&str> = df.get_column_names().iter().map(|n| n.as_str()).collect();
    assert_eq!(
        &names[..5],
        ["scenario", "soil", "method", "split_rear_pct", "status"]
    );
    let units: BTreeMap<String, String> =
        serde_json::from_str(&meta["units"]).expect("units entry");
    for (name, unit) in SWEEP_COLUMNS {
        assert_eq!(units.get(name).map(String::as_str), Some(unit), "{name}");
    }
    assert!(meta.contains_key("tractive.parameters_sha256"));
    let resolved = &meta["tractive.resolved_parameters"];
    assert!(
        resolved.contains("\"layered\"") && resolved.contains("hardpan"),
        "{resolved}"
    );
    // The registration macro expanded in this crate: the table names it and its version.
    let layered = format!(
        "{{\"role\":\"soil\",\"kind\":\"layered\",\"model\":\"layered_soil::LayeredSoil\",\
         \"crate\":\"layered-soil\",\"version\":\"{}\"}}",
        env!("CARGO_PKG_VERSION")
    );
    assert!(
        meta["tractive.models"].contains(&layered),
        "{}",
        meta["tractive.models"]
    );
    // Both soils, both methods, the quick splits 0, 50, 100 %: all steady.
    assert_eq!(df.height(), 2 * 2 * 3);
    assert!(strs(&df, "status").iter().all(|s| s == "steady"), "{df}");
    // The hardpan holds the front wheels up: less sinkage at every split and method.
    let (soil, method, split) = (
        strs(&df, "soil"),
        strs(&df, "method"),
        f64s(&df, "split_rear_pct"),
    );
    let z = f64s(&df, "sinkage_front_m");
    let find = |s: &str, m: &str, p: f64| {
        (0..df.height())
            .find(|&i| soil[i] == s && method[i] == m && split[i] == Some(p))
            .map(|i| z[i].unwrap())
            .unwrap()
    };
    for m in ["dynamic", "steady_state"] {
        for p in [0.0, 50.0, 100.0] {
            let (layered, plain) = (
                find("sand_over_hardpan", m, p),
                find("dry_sand_kphi_g", m, p),
            );
            assert!(layered < plain, "{m} {p} %: {layered} m vs {plain} m");
        }
    }
}

#[test]
fn wheel_and_validate_take_the_layered_soil_file() {
    let soil = soil_path();
    let tire = workspace_data_dir().join("tires/p265_70r17.toml");
    let (soil, tire) = (soil.to_str().unwrap(), tire.to_str().unwrap());
    let o = run(&[
        "wheel", "--soil", soil, "--tire", tire, "--load", "7000", "--slip", "0.8",
    ]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("sand_over_hardpan"), "{text}");
    let o = run(&["validate", soil]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("1 of 1 files valid"));
}
