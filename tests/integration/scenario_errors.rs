//! Bad scenario and vehicle files: each gives a typed error naming the file and the
//! field (and the line where it can be found); the shipped scenario files all load.

use std::path::{Path, PathBuf};

use experiments::scenario::{ScenarioError, load_scenario, load_vehicle, scenario_path};

use crate::common::{TempDir, data_dir};

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write test file");
    p
}

fn nominal(name: &str) -> String {
    std::fs::read_to_string(scenario_path(&data_dir(), name)).expect("shipped scenario")
}

/// `key = ...` replaced by `line` (the first such line).
fn set(text: &str, key: &str, line: &str) -> String {
    let mut done = false;
    text.lines()
        .map(|l| {
            if !done && l.split('=').next().map(str::trim) == Some(key) && l.contains('=') {
                done = true;
                line.to_owned()
            } else {
                l.to_owned()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn load_bad(text: &str) -> (PathBuf, ScenarioError, TempDir) {
    let dir = TempDir::new("scenario");
    let path = write(dir.path(), "bad.toml", text);
    let err = load_scenario(&path, &data_dir()).expect_err("bad scenario is rejected");
    (path, err, dir)
}

#[test]
fn shipped_scenarios_load() {
    for name in [
        "fig09", "fig10", "fig11", "fig12", "sand50", "fig13", "fig14a", "fig14b",
    ] {
        let s = load_scenario(&scenario_path(&data_dir(), name), &data_dir())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(s.name, name);
        let text = nominal(name);
        assert!(
            text.starts_with("# Source:"),
            "{name} has no provenance line"
        );
        // V-13: every run starts 5 km/h below its set speed.
        let p = &s.params;
        assert!((p.target_speed_kmh - p.initial_speed_kmh - 5.0).abs() < 1e-12);
    }
    let full = load_scenario(&scenario_path(&data_dir(), "fig10"), &data_dir()).expect("fig10");
    let splits = full.splits(experiments::figures::Grid::Full);
    assert_eq!(splits.len(), 21);
    assert!(
        splits
            .iter()
            .enumerate()
            .all(|(k, s)| (s - 5.0 * k as f64).abs() < 1e-12)
    );
}

#[test]
fn bad_scenario_files_name_the_file_and_the_field() {
    let base = nominal("fig10");
    // Unknown key.
    let (path, e, _d) = load_bad(&format!("{base}\nspeed_kmh = 3.0\n"));
    let msg = e.to_string();
    assert!(matches!(e, ScenarioError::Params(_)), "{e:?}");
    assert!(
        msg.contains(&path.display().to_string()) && msg.contains("speed_kmh"),
        "{msg}"
    );
    // Split outside 0–100 %.
    let (path, e, _d) = load_bad(&set(&base, "stop_pct", "stop_pct = 120.0"));
    match &e {
        ScenarioError::OutOfRange {
            path: p,
            field,
            value,
            line,
            ..
        } => {
            assert_eq!(p, &path);
            assert_eq!(field, "splits.stop_pct");
            assert!((value - 120.0).abs() < 1e-12);
            assert!(line.is_some());
        }
        other => panic!("unexpected {other:?}"),
    }
    let (_, e, _d) = load_bad(&set(&base, "quick_pct", "quick_pct = [0.0, -5.0]"));
    assert!(e.to_string().contains("splits.quick_pct"), "{e}");
    // dt ≤ 0: the vehicle model's validation, with the scenario file and line.
    let (path, e, _d) = load_bad(&set(&base, "dt_s", "dt_s = 0.0"));
    match &e {
        ScenarioError::Vehicle {
            path: p,
            line,
            source,
        } => {
            assert_eq!(p, &path);
            assert!(source.to_string().contains("dt_s"), "{source}");
            let expected = base
                .lines()
                .position(|l| l.starts_with("dt_s"))
                .map(|i| i + 1);
            assert_eq!(*line, expected);
        }
        other => panic!("unexpected {other:?}"),
    }
    // A soil file that does not exist.
    let (path, e, _d) = load_bad(&set(
        &base,
        "soils",
        "soils = [\"dry_sand\", \"no_such_soil\"]",
    ));
    match &e {
        ScenarioError::MissingFile {
            path: p,
            field,
            missing,
            ..
        } => {
            assert_eq!(p, &path);
            assert_eq!(*field, "soils");
            assert!(
                missing.ends_with("soils/no_such_soil.toml"),
                "{}",
                missing.display()
            );
        }
        other => panic!("unexpected {other:?}"),
    }
    // A CG override outside the vehicle model's range.
    let cg = format!("{base}\n[cg]\ncg_to_front_axle_m = -1.3\ncg_to_rear_axle_m = 1.7\n");
    let (_, e, _d) = load_bad(&cg);
    assert!(e.to_string().contains("cg_to_front_axle_m"), "{e}");
    // A missing key.
    let (_, e, _d) = load_bad(&set(&base, "grade", ""));
    assert!(e.to_string().contains("grade"), "{e}");
}

#[test]
fn bad_vehicle_file_names_the_file_field_and_line() {
    let text =
        std::fs::read_to_string(data_dir().join("vehicles/suv_table4.toml")).expect("vehicle");
    let dir = TempDir::new("vehicle");
    let bad = set(&text, "sprung_mass_kg", "sprung_mass_kg = -2500.0");
    let path = write(dir.path(), "bad_suv.toml", &bad);
    let e = load_vehicle(&path).expect_err("negative mass is rejected");
    match &e {
        ScenarioError::Chassis {
            path: p,
            line,
            source,
        } => {
            assert_eq!(p, &path);
            let expected = bad
                .lines()
                .position(|l| l.starts_with("sprung_mass_kg"))
                .map(|i| i + 1);
            assert_eq!(*line, expected);
            assert!(source.to_string().contains("sprung_mass_kg"), "{source}");
        }
        other => panic!("unexpected {other:?}"),
    }
    // A nested field: the line inside its table.
    let bad = set(&text, "kp_nm_per_m_per_s", "kp_nm_per_m_per_s = -1.0");
    let path = write(dir.path(), "bad_pi.toml", &bad);
    let e = load_vehicle(&path).expect_err("negative gain is rejected");
    let msg = e.to_string();
    assert!(msg.contains("cruise_control.kp_nm_per_m_per_s"), "{msg}");
    let line = bad
        .lines()
        .position(|l| l.starts_with("kp_nm_per_m_per_s"))
        .map(|i| i + 1);
    assert!(msg.contains(&format!(":{}:", line.expect("line"))), "{msg}");
}
