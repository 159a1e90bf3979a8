//! The code behind a map: a folder computed by one binary or one set of registered models is
//! never resumed by another (docs/model.md, "Mobility maps"), and the refusal names what
//! changed.
#![allow(missing_docs, clippy::unwrap_used)] // test code

mod common;

use std::io::Write as _;
use std::process::Command;

use common::{EXE, code, data_dir, s, temp_dir, text};

use experiments::io::mapfile::load_map;
use experiments::io::mapout::{FolderState, Manifest, MapDirError, check_folder};
use experiments::io::provenance::ModelsIdentity;
use experiments::registry::Registry;
use terrain::BekkerReece;

const TINY: &str = r#"# Source: test map of crates/experiments/tests/provenance.rs.
description = "provenance"
vehicles = ["suv_table4"]
tire = "p265_70r17"
soils = ["moist_loam"]
grade_pct = [0.0, 20.0]
speed_kmh = [25.0]
inflation_kpa = [240.0]

[splits]
policy = "fixed"
fixed_pct = [50.0]
"#;

/// The defect: after the user changed a model's code (without a version bump), `map` into
/// the same folder said "shard complete, skipped" and kept the old numbers. A rebuilt binary
/// is another executable: the second run must refuse the folder, name the change, and exit 2.
#[test]
fn a_rebuilt_binary_does_not_resume_an_old_folder() {
    let dir = temp_dir("provenance", "exe");
    let map = dir.join("tiny.toml");
    std::fs::write(&map, TINY).unwrap();
    let out = dir.join("out");
    // A private copy of the binary, which the test then "rebuilds".
    let bin = dir.join("tractive");
    std::fs::copy(EXE, &bin).unwrap();
    let run = || {
        Command::new(&bin)
            .args([
                "map",
                s(&map),
                "--out",
                s(&out),
                "--data",
                s(&data_dir()),
                "--jobs",
                "1",
            ])
            .output()
            .unwrap()
    };
    let first = run();
    assert_eq!(code(&first), 0, "{}", text(&first.stderr));
    let again = run();
    assert_eq!(code(&again), 0, "{}", text(&again.stderr));
    assert!(
        text(&again.stdout).contains("skipped"),
        "the same binary resumes"
    );
    let manifest_before = std::fs::read(out.join("manifest.json")).unwrap();

    // Changed code, same crate version: the executable's bytes differ (trailing bytes are
    // ignored by the loader, so the copy still runs).
    std::fs::OpenOptions::new()
        .append(true)
        .open(&bin)
        .unwrap()
        .write_all(b"an edited model")
        .unwrap();
    let changed = run();
    let stderr = text(&changed.stderr);
    assert_eq!(code(&changed), 2, "{}{stderr}", text(&changed.stdout));
    assert!(!text(&changed.stdout).contains("skipped"));
    assert!(
        stderr.contains("computed by other code") && stderr.contains("the executable changed"),
        "{stderr}"
    );
    assert!(stderr.contains(s(&out)), "{stderr}");
    assert_eq!(
        std::fs::read(out.join("manifest.json")).unwrap(),
        manifest_before
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Other registered models (a kind added, or one registered by another crate version) are
/// refused as well, before anything is written, with the kind named; equal ones resume.
#[test]
fn other_registered_models_do_not_resume_an_old_folder() {
    let dir = temp_dir("provenance", "models");
    let path = dir.join("tiny.toml");
    std::fs::write(&path, TINY).unwrap();
    let map = load_map(&path, &data_dir(), &Registry::builtin()).unwrap();
    let out = dir.join("out");
    let builtin = ModelsIdentity::of_running(Registry::builtin().models()).unwrap();
    let manifest = Manifest::new(&map, 1, builtin.clone());
    // The manifest as a shard of the built-in models publishes it.
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(
        out.join("manifest.json"),
        serde_json::to_string_pretty(&manifest).unwrap(),
    )
    .unwrap();
    assert_eq!(
        check_folder(&out, &Manifest::new(&map, 1, builtin), 0).unwrap(),
        FolderState::Open
    );

    let with_user = experiments::register_soil!(Registry::builtin(), BekkerReece, "my_sand");
    let other = Manifest::new(
        &map,
        1,
        ModelsIdentity::of_running(with_user.models()).unwrap(),
    );
    let e = check_folder(&out, &other, 0).unwrap_err();
    assert!(matches!(e, MapDirError::ModelsChanged { .. }), "{e}");
    assert!(e.is_invalid_input());
    let message = e.to_string();
    assert!(
        message.contains(
            "soil kind `my_sand` is registered now (terrain::BekkerReece of experiments 0.1.0), \
             not then"
        ),
        "{message}"
    );
    // Another map is still "another map's output", not a change of code.
    let mut moved = other.clone();
    moved.parameters_sha256 = "0".repeat(64);
    let e = check_folder(&out, &moved, 0).unwrap_err();
    assert!(matches!(e, MapDirError::Foreign { .. }), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A manifest written before the models were recorded has no `models` field: read, and
/// refused as recording no models.
#[test]
fn a_manifest_without_models_is_refused() {
    let dir = temp_dir("provenance", "old");
    let path = dir.join("tiny.toml");
    std::fs::write(&path, TINY).unwrap();
    let map = load_map(&path, &data_dir(), &Registry::builtin()).unwrap();
    let out = dir.join("out");
    let now = Manifest::new(
        &map,
        1,
        ModelsIdentity::of_running(Registry::builtin().models()).unwrap(),
    );
    let old = Manifest {
        models: None,
        ..now.clone()
    };
    let mut json: serde_json::Value = serde_json::to_value(&old).unwrap();
    json.as_object_mut().unwrap().remove("models");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("manifest.json"), json.to_string()).unwrap();
    let e = check_folder(&out, &now, 0).unwrap_err();
    assert!(e.to_string().contains("records no models"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
