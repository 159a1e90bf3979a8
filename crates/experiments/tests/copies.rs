//! Mobility maps copy the rows of groups whose inflation pressure cannot change the answer
//! (docs/model.md, "Mobility maps"): copied rows equal computed ones, the example map copies
//! its rigid-sand inflations, and vehicles of three or more axles and soils whose tire mode
//! reads the pressure are always computed.
#![allow(missing_docs, clippy::unwrap_used)] // test code

mod common;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use common::{data_dir, exe, s, temp_dir, text};

use experiments::engine::map::{MapSpec, evaluate_group, run_groups};
use experiments::engine::models::{Soil, TireFile};
use experiments::engine::vehicle::ContactCache;
use experiments::io::mapfile::load_map;
use experiments::registry::Registry;
use tire::{RigidWheel, TireChoice};

fn spec_of(dir: &Path, name: &str, text: &str) -> MapSpec {
    let p: PathBuf = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    load_map(&p, &data_dir(), &Registry::builtin())
        .unwrap()
        .spec
}

fn map_text(vehicles: &str, soils: &str, splits: &str, distributions: &str) -> String {
    format!(
        "# Source: test map of crates/experiments/tests/copies.rs.\n\
         description = \"copies\"\n\
         vehicles = {vehicles}\n\
         tire = \"p265_70r17\"\n\
         soils = {soils}\n\
         grade_pct = [0.0, 12.0, 24.0]\n\
         speed_kmh = [25.0]\n\
         inflation_kpa = [180.0, 240.0, 300.0]\n\
         {splits}\n{distributions}"
    )
}

/// Every group of `spec` through `run_groups` (copies allowed) and one by one through
/// `evaluate_group` (each computed): the rows must be equal, copied or not. Returns how
/// many were copied.
fn copies_equal_computed(spec: &MapSpec) -> usize {
    let ids: Vec<u32> = (0..spec.groups().len() as u32).collect();
    let run = run_groups(spec, &ids, &ContactCache::default()).unwrap();
    let cache = ContactCache::default();
    for (r, group) in run.iter().zip(spec.groups()) {
        let alone = evaluate_group(spec, &group, &cache).unwrap();
        assert_eq!(alone.copied_from, None);
        assert_eq!(r.points, alone.points, "points of group {}", group.id);
        assert_eq!(
            r.gradeability, alone.gradeability,
            "gradeability of group {}",
            group.id
        );
        if let Some(src) = r.copied_from {
            let source = &spec.groups()[src as usize];
            assert!(source.inflation < group.inflation);
            assert_eq!(
                (source.vehicle, source.soil, source.speed, source.policy),
                (group.vehicle, group.soil, group.speed, group.policy)
            );
        }
    }
    run.iter().filter(|r| r.copied_from.is_some()).count()
}

/// The defect: the example map computed its four inflations on the dry sand, where the
/// rigid wheel ignores the pressure, spending 4x the compute on identical rows. Now those
/// groups are copies, and a shard owns each class of copies whole.
#[test]
fn the_example_map_copies_the_rigid_sand_inflations() {
    let spec = load_map(
        &data_dir().join("maps/example.toml"),
        &data_dir(),
        &Registry::builtin(),
    )
    .unwrap()
    .spec;
    let groups = spec.groups();
    let sources = spec.copy_sources();
    let copied: Vec<_> = groups
        .iter()
        .filter(|g| sources[g.id as usize] != g.id)
        .collect();
    // 12 speeds x 3 of the 4 inflations on the sand; none on the loam (flexible).
    assert_eq!(copied.len(), 36);
    assert!(
        copied
            .iter()
            .all(|g| spec.soils[g.soil].name == "dry_sand_kphi_g")
    );
    assert!(copied.iter().all(|g| g.inflation > 0));
    for n in [1, 3, 4, 7] {
        let shards: Vec<Vec<u32>> = (0..n).map(|i| spec.shard_groups(i, n)).collect();
        let mut all: Vec<u32> = shards.concat();
        all.sort_unstable();
        assert_eq!(all, (0..groups.len() as u32).collect::<Vec<_>>(), "N = {n}");
        for ids in &shards {
            // Each copy's source is in its own shard.
            assert!(ids.iter().all(|&id| ids.contains(&sources[id as usize])));
        }
        let computed: Vec<usize> = shards
            .iter()
            .map(|ids| ids.iter().filter(|&&id| sources[id as usize] == id).count())
            .collect();
        let (lo, hi) = (computed.iter().min(), computed.iter().max());
        assert!(hi.unwrap() - lo.unwrap() <= 1, "N = {n}: {computed:?}");
    }
}

#[test]
fn copied_rows_equal_computed_rows() {
    let dir = temp_dir("copies", "equal");
    let soils = r#"["dry_sand_kphi_g", "moist_loam"]"#;
    let optimal = spec_of(
        &dir,
        "optimal",
        &map_text(
            r#"["suv_table4"]"#,
            soils,
            "[splits]\npolicy = \"optimal\"\nstep_pct = 25.0\ntol_pct = 2.0",
            "",
        ),
    );
    // Two of the three inflations on the sand; the loam is flexible.
    assert_eq!(copies_equal_computed(&optimal), 2);
    let fixed = spec_of(
        &dir,
        "fixed",
        &map_text(
            r#"["suv_table4"]"#,
            soils,
            "[splits]\npolicy = \"fixed\"\nfixed_pct = [30.0, 70.0]",
            "",
        ),
    );
    assert_eq!(copies_equal_computed(&fixed), 4);
    // A user tire is used as it is on every soil: its inflations are copies on the loam too.
    let pair = fixed.tire.pair().unwrap();
    let wheel = RigidWheel::from_params(pair).unwrap();
    let user = MapSpec {
        tire: TireFile::from_model("user_rigid", Arc::new(wheel)),
        ..fixed.clone()
    };
    assert_eq!(copies_equal_computed(&user), 8);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Three or more axles: the loads move with the pressure through the series stiffness, so
/// the 6x6's rows differ between inflations and nothing is copied, even on the rigid sand;
/// `auto` and `flexible` soils read the pressure in the tire, and are computed too.
#[test]
fn more_axles_and_pressure_reading_tires_are_computed() {
    let dir = temp_dir("copies", "none");
    let axles = spec_of(
        &dir,
        "axles",
        &map_text(
            r#"["truck_6x6"]"#,
            r#"["dry_sand_kphi_g"]"#,
            "[splits]\npolicy = \"fixed\"\nfixed_pct = [50.0]",
            "[distributions]\ntruck_6x6 = [[33.4, 33.3, 33.3]]",
        ),
    );
    assert_eq!(copies_equal_computed(&axles), 0);
    let run = run_groups(&axles, &[0, 1, 2], &ContactCache::default()).unwrap();
    let loads = |k: usize| -> Vec<f64> {
        run[k]
            .points
            .iter()
            .filter_map(|p| p.assessment.steady.as_ref())
            .flat_map(|a| a.axles().iter().map(|x| x.wheel.load_n))
            .collect()
    };
    assert!(!loads(0).is_empty());
    assert_ne!(
        loads(0),
        loads(2),
        "the 6x6's loads do not move with inflation"
    );

    let sand = spec_of(
        &dir,
        "sand",
        &map_text(
            r#"["suv_table4"]"#,
            r#"["dry_sand_kphi_g"]"#,
            "[splits]\npolicy = \"fixed\"\nfixed_pct = [50.0]",
            "",
        ),
    );
    assert_eq!(sand.copy_sources(), vec![0, 0, 0]);
    for mode in [TireChoice::Auto, TireChoice::Flexible] {
        let soil = Soil {
            tire_mode: mode,
            ..sand.soils[0].clone()
        };
        let spec = MapSpec {
            soils: vec![soil],
            ..sand.clone()
        };
        assert_eq!(spec.copy_sources(), vec![0, 1, 2], "{mode:?}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `tractive map` says how many groups and points it copied.
#[test]
fn the_map_command_counts_its_copies() {
    let dir = temp_dir("copies", "cli");
    let map = dir.join("tiny.toml");
    std::fs::write(
        &map,
        map_text(
            r#"["suv_table4"]"#,
            r#"["dry_sand_kphi_g"]"#,
            "[splits]\npolicy = \"fixed\"\nfixed_pct = [50.0]",
            "",
        ),
    )
    .unwrap();
    let out = dir.join("out");
    let o = exe(&[
        "map",
        s(&map),
        "--out",
        s(&out),
        "--data",
        s(&data_dir()),
        "--jobs",
        "1",
    ]);
    let stdout = text(&o.stdout);
    assert!(o.status.success(), "{stdout}{}", text(&o.stderr));
    assert!(
        stdout.contains("2 groups (6 points) copied rather than computed"),
        "{stdout}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
