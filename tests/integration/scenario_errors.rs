//! Bad scenario, vehicle and map files: each gives a typed error naming the file and the
//! field (and the line where it can be found, inside arrays written over several lines
//! too); the shipped scenario files all load; scenarios and maps find the files they name
//! beside them first.

use std::path::{Path, PathBuf};

use experiments::io::mapfile::{MapError, load_map};
use experiments::registry::Registry;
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

/// The 1-based line of the first line of `text` that starts (after indentation) with
/// `start`.
fn line_starting(text: &str, start: &str) -> Option<usize> {
    text.lines()
        .position(|l| l.trim_start().starts_with(start))
        .map(|i| i + 1)
}

/// A value out of range in an array written over several lines is reported at the line of
/// its entry, not of the key (the old scanner knew lines of keys only).
#[test]
fn an_entry_of_a_multi_line_array_is_reported_at_its_line() {
    let base = nominal("fig10");
    let text = set(
        &base,
        "quick_pct",
        "quick_pct = [\n    0.0,\n    50.0,  # the middle\n    150.0,\n]",
    );
    let (_, e, _d) = load_bad(&text);
    match &e {
        ScenarioError::OutOfRange {
            field, value, line, ..
        } => {
            assert_eq!(field, "splits.quick_pct");
            assert!((value - 150.0).abs() < 1e-12);
            assert_eq!(*line, line_starting(&text, "150.0"), "{e}");
        }
        other => panic!("unexpected {other:?}"),
    }
}

/// The example map over the 6x6 and the 8x8 in `dir/maps/<name>.toml`, its distributions
/// written over several lines and the 8x8's second one `bad`; the map's path.
fn axles_map(dir: &Path, name: &str, bad: &str) -> PathBuf {
    let text = format!(
        "description = \"6x6 and 8x8\"\n\
         vehicles = [\"truck_6x6\", \"truck_8x8\"]\n\
         tire = \"p265_70r17\"\n\
         soils = [\"dry_sand_kphi_g\"]\n\
         grade_pct = [0.0, 10.0]\n\
         speed_kmh = [10.0]\n\
         inflation_kpa = [240.0]\n\
         \n\
         [splits]\n\
         policy = \"optimal\"\n\
         \n\
         [distributions]\n\
         truck_6x6 = [\n\
         \x20 [33.4, 33.3, 33.3],\n\
         \x20 [20.0, 30.0, 50.0],\n\
         ]\n\
         truck_8x8 = [\n\
         \x20 [25.0, 25.0, 25.0, 25.0],\n\
         \x20 {bad},\n\
         ]\n"
    );
    let maps = dir.join("maps");
    std::fs::create_dir_all(&maps).expect("maps folder");
    write(&maps, &format!("{name}.toml"), &text)
}

/// A map's distribution that does not sum to 100 % is reported at its own line, also after
/// a key whose nested array spans several lines (whose `[` lines the old scanner took for
/// table headers, losing the line of every later key).
#[test]
fn a_map_distribution_is_reported_at_its_line() {
    let dir = TempDir::new("map-lines");
    let registry = Registry::builtin();
    let good = axles_map(dir.path(), "good", "[15.0, 20.0, 30.0, 35.0]");
    load_map(&good, &data_dir(), &registry).expect("the map loads");
    let bad = axles_map(dir.path(), "bad", "[15.0, 20.0, 30.0, 30.0]");
    let text = std::fs::read_to_string(&bad).expect("map text");
    let e = load_map(&bad, &data_dir(), &registry).expect_err("sum 95 %");
    match &e {
        MapError::Field {
            field,
            line,
            problem,
            ..
        } => {
            assert_eq!(field, "distributions.truck_8x8");
            assert!(problem.contains("distribution 2 of 2"), "{problem}");
            assert_eq!(
                *line,
                line_starting(&text, "[15.0, 20.0, 30.0, 30.0]"),
                "{e}"
            );
        }
        other => panic!("unexpected {other:?}"),
    }
}

/// A map finds the soil, tire and vehicle files it names beside it first (the `soils/`,
/// `tires/` and `vehicles/` folders next to its `maps/` folder), then in the data folder,
/// as a scenario does; a file in neither is named with the map's line.
#[test]
fn a_map_resolves_its_files_as_a_scenario_does() {
    let dir = TempDir::new("map-resolve");
    let root = dir.path();
    // Its own soil and vehicle beside it; the tire and the other soil from the data folder.
    for sub in ["soils", "vehicles", "maps", "scenarios"] {
        std::fs::create_dir_all(root.join(sub)).expect("folder");
    }
    std::fs::copy(
        data_dir().join("soils/dry_sand.toml"),
        root.join("soils/own_sand.toml"),
    )
    .expect("copy soil");
    std::fs::copy(
        data_dir().join("vehicles/suv_table4.toml"),
        root.join("vehicles/own_suv.toml"),
    )
    .expect("copy vehicle");
    let map = "description = \"own files\"\nvehicles = [\"own_suv\"]\ntire = \"p265_70r17\"\n\
               soils = [\"own_sand\", \"moist_loam\"]\ngrade_pct = [0.0]\nspeed_kmh = [10.0]\n\
               inflation_kpa = [240.0]\n\n[splits]\npolicy = \"optimal\"\n";
    let path = write(&root.join("maps"), "own.toml", map);
    let file = load_map(&path, &data_dir(), &Registry::builtin()).expect("own files found");
    let soils: Vec<&Path> = file.spec.soils.iter().map(|s| s.path.as_path()).collect();
    assert_eq!(soils[0], root.join("soils/own_sand.toml"));
    assert!(soils[1].starts_with(data_dir()), "{}", soils[1].display());
    assert_eq!(
        file.vehicle_files[0].path,
        root.join("vehicles/own_suv.toml")
    );
    assert!(file.spec.tire.path.starts_with(data_dir()));
    // The scenario beside it finds the same files.
    let scenario = set(
        &set(
            &set(&nominal("fig10"), "soils", "soils = [\"own_sand\"]"),
            "vehicle",
            "vehicle = \"own_suv\"",
        ),
        "tire",
        "tire = \"p265_70r17\"",
    );
    let sc = write(&root.join("scenarios"), "own.toml", &scenario);
    let s = load_scenario(&sc, &data_dir()).expect("scenario loads");
    assert_eq!(s.soil_paths[0], soils[0]);
    assert_eq!(s.vehicle.path, file.vehicle_files[0].path);
    // A soil in neither folder: named, with the line of its entry.
    let missing = map.replace("\"moist_loam\"]", "\n  \"no_such_soil\",\n]");
    let path = write(&root.join("maps"), "missing.toml", &missing);
    let e = load_map(&path, &data_dir(), &Registry::builtin()).expect_err("missing soil");
    match &e {
        MapError::Field {
            field,
            line,
            problem,
            ..
        } => {
            assert_eq!(field, "soils");
            assert!(problem.contains("no_such_soil.toml"), "{problem}");
            assert_eq!(*line, line_starting(&missing, "\"no_such_soil\""), "{e}");
        }
        other => panic!("unexpected {other:?}"),
    }
}

/// The 6x6's `[[axle]]` tables written as one array of inline tables, one axle a line,
/// with the front axle's `position_m` set to `front`.
fn inline_axles(front: f64) -> String {
    let truck =
        std::fs::read_to_string(data_dir().join("vehicles/truck_6x6.toml")).expect("vehicle");
    let (head, axles) = truck.split_once("[[axle]]").expect("axle tables");
    let entries: Vec<String> = axles
        .split("[[axle]]")
        .enumerate()
        .map(|(i, table)| {
            let fields: Vec<String> = table
                .lines()
                .skip(1)
                .map(|l| l.split_once('#').map_or(l, |(kv, _)| kv).trim())
                .filter(|kv| !kv.is_empty())
                .map(|kv| {
                    if i == 0 && kv.starts_with("position_m") {
                        format!("position_m = {front:?}")
                    } else {
                        kv.to_owned()
                    }
                })
                .collect();
            format!("  {{ {} }},", fields.join(", "))
        })
        .collect();
    // A key of the top level: before the first table.
    let array = format!("axle = [\n{}\n]\n\n[cruise_control]", entries.join("\n"));
    head.replacen("[cruise_control]", &array, 1)
}

/// An axle's validation error is reported at the line of its entry when the `[[axle]]`
/// tables are written as an array of inline tables (the old scanner looked for
/// `[[axle]]` headers only, and gave no line).
#[test]
fn an_axle_of_an_inline_array_is_reported_at_its_line() {
    let dir = TempDir::new("vehicle-inline-axles");
    let good = write(dir.path(), "good.toml", &inline_axles(2.0));
    let (_, chassis) = load_vehicle(&good).expect("the inline axles load");
    assert_eq!(chassis.axle_count(), 3);
    let text = inline_axles(-0.5);
    let path = write(dir.path(), "bad.toml", &text);
    let e = load_vehicle(&path).expect_err("axle 2 not behind axle 1");
    match &e {
        ScenarioError::Chassis { line, source, .. } => {
            assert!(source.to_string().contains("axle 2"), "{source}");
            assert_eq!(*line, line_starting(&text, "{ position_m = -0.4"), "{e}");
        }
        other => panic!("unexpected {other:?}"),
    }
}
