//! The crate's binary end to end: tractive's command line with the `plate_wheel` kind runs
//! the crate's vehicle scenario (the plate wheel on both readings of the dry sand), writes
//! the sweep table with the figures' contract (unit metadata, the parameter hash over the
//! plate wheel's resolved parameters), and the dynamic vehicle agrees with the direct
//! steady-state solver (power within 1 %, slips within 0.005, wherever both are steady: the
//! vehicle's verification test T9 of docs/model.md); `wheel` and `validate` accept the tire file.

use std::collections::BTreeMap;
use std::fs::File;
use std::path::Path;
use std::process::Command;

use polars::prelude::*;

use crate::common::{TempDir, example_data_dir, tire_path, workspace_data_dir};

const EXE: &str = env!("CARGO_BIN_EXE_plate-wheel");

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
fn the_binary_runs_the_vehicle_on_the_plate_wheel_and_dynamic_agrees_with_steady_state() {
    let dir = TempDir::new("e2e");
    let scenario = example_data_dir().join("scenarios/plate_fig10.toml");
    let out = dir.path().join("out");
    let to_str = |p: &Path| p.to_str().unwrap().to_owned();
    run(&[
        "run",
        &to_str(&scenario),
        "--data",
        &to_str(&workspace_data_dir()),
        "--quick",
        "--out",
        &to_str(&out),
    ]);
    let (df, meta) = read(&out.join("plate_fig10_sweep.parquet"));
    let units: BTreeMap<String, String> =
        serde_json::from_str(&meta["units"]).expect("units entry");
    for (name, unit) in [
        ("power_kw", "kW"),
        ("slip_front", "-"),
        ("sinkage_rear_m", "m"),
    ] {
        assert_eq!(units.get(name).map(String::as_str), Some(unit), "{name}");
    }
    assert!(meta.contains_key("tractive.parameters_sha256"));
    let resolved = &meta["tractive.resolved_parameters"];
    assert!(
        resolved.contains("plate_p265") && resolved.contains("\"radius_m\":0.4"),
        "{resolved}"
    );
    // Both soils, both methods, the quick splits 0, 50, 100 %.
    assert_eq!(df.height(), 2 * 2 * 3);
    let (soil, method, split, status) = (
        strs(&df, "soil"),
        strs(&df, "method"),
        f64s(&df, "split_rear_pct"),
        strs(&df, "status"),
    );
    let (power, slip_f, slip_r) = (
        f64s(&df, "power_kw"),
        f64s(&df, "slip_front"),
        f64s(&df, "slip_rear"),
    );
    let find = |s: &str, m: &str, p: f64| {
        (0..df.height())
            .find(|&i| soil[i] == s && method[i] == m && split[i] == Some(p))
            .unwrap()
    };
    let mut compared = 0;
    for s in ["dry_sand", "dry_sand_kphi_g"] {
        for p in [0.0, 50.0, 100.0] {
            let (d, st) = (find(s, "dynamic", p), find(s, "steady_state", p));
            if status[d] != "steady" || status[st] != "steady" {
                continue;
            }
            let rel = power[d].unwrap() / power[st].unwrap() - 1.0;
            assert!(rel.abs() <= 0.01, "{s} {p} %: ΔP/P = {rel}");
            assert!((slip_f[d].unwrap() - slip_f[st].unwrap()).abs() <= 0.005);
            assert!((slip_r[d].unwrap() - slip_r[st].unwrap()).abs() <= 0.005);
            compared += 1;
        }
    }
    // The k'φ × g sand carries every split (as it does for the built-in wheel).
    assert!(
        compared >= 3,
        "only {compared} splits steady in both methods: {df}"
    );
}

#[test]
fn wheel_and_validate_take_the_plate_wheel_file() {
    let tire = tire_path();
    let soil = workspace_data_dir().join("soils/moist_loam.toml");
    let (soil, tire) = (soil.to_str().unwrap(), tire.to_str().unwrap());
    let o = run(&[
        "wheel", "--soil", soil, "--tire", tire, "--load", "7000", "--slip", "0.2",
    ]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("plate_p265") && text.contains("plate_wheel"),
        "{text}"
    );
    // The printed numbers are the library's solve of the same files, to the last digit.
    let printed = |name: &str| -> f64 {
        text.lines()
            .find_map(|l| {
                let mut w = l.split_whitespace();
                (w.nth(1) == Some(name)).then(|| w.next().unwrap().parse().unwrap())
            })
            .unwrap_or_else(|| panic!("no {name} in {text}"))
    };
    let loam = crate::common::soil("moist_loam");
    let sol = crate::common::tire()
        .solve(&loam.model, &tire::ContactQuery::new(7000.0, 0.2), None)
        .unwrap();
    assert_eq!(
        printed("drawbar_pull_n").to_bits(),
        sol.drawbar_pull_n.to_bits()
    );
    assert_eq!(printed("torque_nm").to_bits(), sol.torque_nm.to_bits());
    assert_eq!(printed("sinkage_m").to_bits(), sol.sinkage_m.to_bits());
    let o = run(&["validate", tire]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("1 of 1 files valid"));
}
