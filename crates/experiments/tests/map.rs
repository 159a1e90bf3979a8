//! Mobility maps: the definitions (go/no-go, traction reserve, gradeability) on the shipped
//! vehicle, tire and soils, and the dataset: shards whose union is bit-identical to one
//! process, resumption, `map-check`, and the errors that must exit 2 and leave nothing.
#![allow(missing_docs, clippy::unwrap_used)] // test code

mod common;

use common::{data_dir, exe, s, text};

use std::collections::BTreeMap;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

use experiments::engine::map::{Group, GroupPolicy, MapSpec, SplitPolicy, assess, evaluate_group};
use experiments::engine::vehicle::ContactCache;
use experiments::io::mapfile::load_map;
use experiments::registry::Registry;
use polars::prelude::*;

const SMALL: &str = r#"# Source: test map of crates/experiments/tests/map.rs.
description = "small: SUV on sand and loam"
vehicles = ["suv_table4"]
tire = "p265_70r17"
soils = ["dry_sand_kphi_g", "moist_loam"]
grade_pct = { start = 0.0, stop = 40.0, step = 8.0 }
speed_kmh = [10.0, 30.0]
inflation_kpa = [240.0]

[splits]
policy = "optimal"
step_pct = 20.0
tol_pct = 1.0
"#;

const AXLES: &str = r#"# Source: test map of crates/experiments/tests/map.rs.
description = "axles: the SUV, a 6x6 and an 8x8 on sand and loam"
vehicles = ["truck_6x6", "suv_table4", "truck_8x8"]
tire = "p265_70r17"
soils = ["dry_sand_kphi_g", "moist_loam"]
grade_pct = [0.0, 10.0, 20.0, 30.0]
speed_kmh = [25.0]
inflation_kpa = [240.0]

[splits]
policy = "fixed"
fixed_pct = [50.0]

[distributions]
truck_6x6 = [[33.4, 33.3, 33.3], [20.0, 30.0, 50.0]]
truck_8x8 = [[25.0, 25.0, 25.0, 25.0], [15.0, 20.0, 30.0, 35.0]]
"#;

/// A data folder `<dir>/data` with `soils/`, `tires/`, `vehicles/` and the shipped `files`
/// (paths relative to `data/`) copied into it.
fn own_data(dir: &Path, files: &[&str]) -> PathBuf {
    let own = dir.join("data");
    for sub in ["soils", "tires", "vehicles"] {
        std::fs::create_dir_all(own.join(sub)).unwrap();
    }
    for f in files {
        std::fs::copy(data_dir().join(f), own.join(f)).unwrap();
    }
    own
}

/// Writes a map file `<dir>/<name>.toml` with `text`.
fn map_file(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

/// Every file under `dir`, relative, with its bytes' length and modification time.
fn listing(dir: &Path) -> BTreeMap<String, (u64, SystemTime)> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_owned()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries {
            let e = e.unwrap();
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let m = e.metadata().unwrap();
                let rel = p.strip_prefix(dir).unwrap().to_string_lossy().into_owned();
                out.insert(rel, (m.len(), m.modified().unwrap()));
            }
        }
    }
    out
}

/// All rows of `<dir>/<table>/soil=*/part-*.parquet`, with the soil from the folder name,
/// sorted by `key`.
fn union(dir: &Path, table: &str, key: &str) -> DataFrame {
    let mut frames = Vec::new();
    let root = dir.join(table);
    let mut soils: Vec<_> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    soils.sort();
    for soil_dir in soils {
        let soil = soil_dir
            .file_name()
            .unwrap()
            .to_string_lossy()
            .strip_prefix("soil=")
            .unwrap()
            .to_owned();
        let mut parts: Vec<_> = std::fs::read_dir(&soil_dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        parts.sort();
        for part in parts {
            let mut df = ParquetReader::new(File::open(&part).unwrap())
                .finish()
                .unwrap();
            let n = df.height();
            df.with_column(Column::new("soil".into(), vec![soil.clone(); n]))
                .unwrap();
            frames.push(df);
        }
    }
    let mut all = frames.remove(0);
    for f in frames {
        all.vstack_mut(&f).unwrap();
    }
    all.sort([key], SortMultipleOptions::default()).unwrap()
}

/// One process and three shards (one thread and two) give the same rows, bit for bit; a
/// re-run shard is skipped; `map-check` finds missing and duplicate points.
#[test]
fn shards_are_bit_identical_to_one_process_and_resume() {
    let dir = temp_dir("shards");
    let map = map_file(&dir, "small", SMALL);
    let data = data_dir();
    let one = dir.join("one");
    let o = exe(&[
        "map",
        s(&map),
        "--data",
        s(&data),
        "--out",
        s(&one),
        "--jobs",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let three = dir.join("three");
    for i in 0..3 {
        let shard = format!("{i}/3");
        let o = exe(&[
            "map",
            s(&map),
            "--data",
            s(&data),
            "--out",
            s(&three),
            "--shard",
            &shard,
            "--jobs",
            "1",
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    }
    for (table, key) in [("points", "point_id"), ("gradeability", "group_id")] {
        let a = union(&one, table, key);
        let b = union(&three, table, key);
        assert!(a.height() > 0);
        assert!(
            a.equals_missing(&b),
            "{table}: shards differ from one process"
        );
    }
    assert_eq!(union(&one, "points", "point_id").height(), 2 * 6 * 2);

    let o = exe(&["map-check", s(&three)]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));
    // A re-submitted shard is skipped: nothing is rewritten.
    let before = listing(&three);
    let o = exe(&[
        "map",
        s(&map),
        "--data",
        s(&data),
        "--out",
        s(&three),
        "--shard",
        "1/3",
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert!(text(&o.stdout).contains("skipped"), "{}", text(&o.stdout));
    assert_eq!(before, listing(&three));

    // A duplicated part and a missing part are both found.
    // Shard 1 of 3 holds group 1 only (the sand at 30 km/h).
    let part = three.join("points/soil=dry_sand_kphi_g/part-1-of-3.parquet");
    let copy = three.join("points/soil=moist_loam/part-9-of-3.parquet");
    std::fs::copy(&part, &copy).unwrap();
    let o = exe(&["map-check", s(&three)]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o.stdout).contains("duplicate points"),
        "{}",
        text(&o.stdout)
    );
    std::fs::remove_file(&copy).unwrap();
    std::fs::remove_file(&part).unwrap();
    let o = exe(&["map-check", s(&three)]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o.stdout).contains("missing points"),
        "{}",
        text(&o.stdout)
    );
    // The shard whose part is gone is no longer complete: it runs again and the check
    // passes.
    let o = exe(&[
        "map",
        s(&map),
        "--data",
        s(&data),
        "--out",
        s(&three),
        "--shard",
        "1/3",
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert!(!text(&o.stdout).contains("skipped"));
    let o = exe(&["map-check", s(&three)]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));
    let _ = std::fs::remove_dir_all(&dir);
}

/// An empty grid, a shard index not below N, an unknown soil kind and a folder holding
/// another map's shards: each a clear error, exit 2, and nothing written.
#[test]
fn bad_maps_exit_2_and_leave_nothing() {
    let dir = temp_dir("bad");
    let data = data_dir();
    let run = |map: &Path, out: &Path, extra: &[&str]| {
        let mut args = vec!["map", s(map), "--data", s(&data), "--out", s(out)];
        args.extend_from_slice(extra);
        exe(&args)
    };

    let empty = map_file(
        &dir,
        "empty",
        &SMALL.replace("speed_kmh = [10.0, 30.0]", "speed_kmh = []"),
    );
    let out = dir.join("out-empty");
    let o = run(&empty, &out, &[]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(
        err.contains("empty.toml:7") && err.contains("speed_kmh") && err.contains("empty"),
        "{err}"
    );
    assert!(!out.exists());

    let small = map_file(&dir, "small", SMALL);
    let out = dir.join("out-shard");
    let o = run(&small, &out, &["--shard", "3/3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("not below the shard count 3"),
        "{}",
        text(&o.stderr)
    );
    assert!(!out.exists());

    // A data folder with the shipped tire and vehicle, and a soil of a kind nobody
    // registered.
    let own = own_data(&dir, &["tires/p265_70r17.toml", "vehicles/suv_table4.toml"]);
    std::fs::write(
        own.join("soils/mystery.toml"),
        "tire_mode = \"rigid\"\n\n[mystery_kind]\nk = 1.0\n",
    )
    .unwrap();
    let mystery = map_file(
        &dir,
        "mystery",
        &SMALL.replace(
            r#"soils = ["dry_sand_kphi_g", "moist_loam"]"#,
            r#"soils = ["mystery"]"#,
        ),
    );
    let out = dir.join("out-kind");
    let o = exe(&["map", s(&mystery), "--data", s(&own), "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(
        err.contains("mystery.toml") && err.contains("mystery_kind"),
        "{err}"
    );
    assert!(!out.exists());

    // A folder with another map's shards: another grid (another hash), then another N.
    let out = dir.join("out-foreign");
    let o = run(&small, &out, &["--shard", "0/2"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let before = listing(&out);
    let other = map_file(&dir, "small2", &SMALL.replace("step = 8.0", "step = 10.0"));
    let o = run(&other, &out, &["--shard", "1/2"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("another map's output"),
        "{}",
        text(&o.stderr)
    );
    let o = run(&small, &out, &["--shard", "1/3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("3 shards"), "{}", text(&o.stderr));
    assert_eq!(before, listing(&out), "a refused run changed the folder");
    // map-check on a folder that is not a map.
    let o = exe(&["map-check", s(&dir.join("data"))]);
    assert_eq!(o.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}

fn small_spec(dir: &Path) -> MapSpec {
    let map = map_file(dir, "small", SMALL);
    load_map(&map, &data_dir(), &Registry::builtin())
        .unwrap()
        .spec
}

/// The definitions on every group of the small map: a point goes exactly when its reserve
/// is `≥ 0`; a go point balances with its slips within `s_max` and its torque within the
/// cap; the gradeability `g` has `g − 0.1` going and `g + 0.1` not, and the reserve falls
/// to zero as the grade approaches it.
#[test]
fn gradeability_and_reserve_follow_their_definitions() {
    let dir = temp_dir("defs");
    let spec = small_spec(&dir);
    let cache = ContactCache::default();
    let s_max = spec.vehicles[0].chassis.failure_slip();
    let t_cap = spec.vehicles[0]
        .chassis
        .params()
        .cruise_control
        .max_torque_nm;
    let mut bracketed = 0;
    for group in spec.groups() {
        let r = evaluate_group(&spec, &group, &cache).unwrap();
        for p in &r.points {
            let a = &p.assessment;
            let reserve = a.reserve.map(|x| x.reserve_n);
            assert_eq!(a.goes(), a.status == "go");
            if let Some(res) = reserve {
                assert_eq!(a.goes(), res >= 0.0, "grade {}: {a:?}", p.grade_pct);
            }
            if let Some(st) = a.steady {
                assert!(st.residual_n.abs() < 1e-2, "{}", st.residual_n);
                assert!(st.axles().iter().all(|x| x.wheel.slip <= s_max));
                assert!(st.torque_total_nm <= t_cap);
            }
        }
        // The reserve falls with the grade.
        let reserves: Vec<f64> = r
            .points
            .iter()
            .filter_map(|p| p.assessment.reserve.map(|x| x.reserve_n))
            .collect();
        assert!(reserves.windows(2).all(|w| w[1] < w[0]), "{reserves:?}");

        let g = &r.gradeability;
        if g.status != "bracketed" {
            continue;
        }
        bracketed += 1;
        let grade = g.gradeability_pct.unwrap();
        let (lo, hi) = g.bracket_pct;
        assert!(hi.unwrap() - lo.unwrap() <= 0.05 + 1e-12);
        assert!(assess(&spec, &group, grade - 0.1, &cache).unwrap().goes());
        assert!(!assess(&spec, &group, grade + 0.1, &cache).unwrap().goes());
        // Reserve → 0: it falls towards the gradeability and is within the slope of the
        // map's reserve times the bracket width of zero there.
        let at = |x: f64| {
            assess(&spec, &group, x, &cache)
                .unwrap()
                .reserve
                .unwrap()
                .reserve_n
        };
        let (r2, r1, r0) = (at(grade - 2.0), at(grade - 1.0), at(grade));
        assert!(r2 > r1 && r1 > r0 && r0 >= 0.0, "{r2} {r1} {r0}");
        let slope = r2 - r1; // N per percentage point
        assert!(
            r0 <= 0.05 * slope * 1.5,
            "reserve {r0} N at the gradeability, slope {slope} N/%"
        );
    }
    assert!(bracketed >= 2, "only {bracketed} groups bracketed");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The optimal policy's power is at most that of any fixed split, and its reserve at least
/// theirs (the minimum and the maximum over splits).
#[test]
fn optimal_policy_bounds_the_fixed_splits() {
    let dir = temp_dir("optimal");
    let optimal = small_spec(&dir);
    let fixed = MapSpec {
        policy: SplitPolicy::Fixed(vec![30.0, 50.0, 70.0]),
        ..optimal.clone()
    };
    let cache = ContactCache::default();
    let mut compared = 0;
    for group in optimal.groups() {
        for grade in [0.0, 12.0, 24.0] {
            let o = assess(&optimal, &group, grade, &cache).unwrap();
            for split in [30.0, 50.0, 70.0] {
                let g = Group {
                    policy: GroupPolicy::Fixed(split),
                    ..group
                };
                let f = assess(&fixed, &g, grade, &cache).unwrap();
                if let (Some(fr), Some(or)) = (f.reserve, o.reserve) {
                    assert!(
                        or.reserve_n >= fr.reserve_n - 1e-4 * fr.reserve_n.abs(),
                        "{or:?} vs {fr:?}"
                    );
                }
                if let Some(fs) = f.steady {
                    let os = o.steady.expect("a fixed split goes, so the optimum does");
                    // The golden section stops within `tol_pct` of the optimum, where the power is
                    // flat to far below 1e-4.
                    assert!(
                        os.power_w <= fs.power_w * (1.0 + 1e-4),
                        "{} vs {}",
                        os.power_w,
                        fs.power_w
                    );
                    compared += 1;
                }
            }
        }
    }
    assert!(compared > 10);
    let _ = std::fs::remove_dir_all(&dir);
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `tractive map --help`'s long flags.
fn map_flags() -> Vec<String> {
    let help = text(&exe(&["map", "--help"]).stdout);
    help.split_whitespace()
        .filter(|w| w.starts_with("--"))
        .map(|w| w.trim_end_matches(',').to_owned())
        .collect()
}

/// The `tractive` arguments of a container's command (`[tractive, ...]` or
/// `[sh, -c, "exec tractive ..."]`), split on whitespace with quotes removed.
fn tractive_args(command: &[String]) -> Vec<String> {
    let script = match command {
        [sh, c, script] if sh == "sh" && c == "-c" => script.clone(),
        other => other.join(" "),
    };
    let words: Vec<String> = script
        .split_whitespace()
        .map(|w| w.trim_matches('"').to_owned())
        .collect();
    let start = words.iter().position(|w| w == "tractive").unwrap() + 1;
    words[start..].to_vec()
}

fn arg_after<'a>(args: &'a [String], flag: &str) -> &'a str {
    let k = args
        .iter()
        .position(|a| a == flag)
        .unwrap_or_else(|| panic!("no {flag} in {args:?}"));
    &args[k + 1]
}

/// The Kubernetes manifest, parsed: an Indexed Job whose `--shard I/N` takes I from
/// `JOB_COMPLETION_INDEX` and N from `completions`, a map file the image holds, flags the
/// binary has, an output folder on a ReadWriteMany volume of the same file, and a check Job
/// on the same folder.
#[test]
fn kubernetes_manifest_drives_the_binary_it_ships() {
    use yaml_rust2::{Yaml, YamlLoader};
    let text_of = |p: &str| std::fs::read_to_string(repo().join(p)).unwrap();
    let docs = YamlLoader::load_from_str(&text_of("deploy/k8s/map-job.yaml")).unwrap();
    let kind = |d: &Yaml| d["kind"].as_str().unwrap_or("").to_owned();
    let strings = |y: &Yaml| -> Vec<String> {
        y.as_vec()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap().to_owned())
            .collect()
    };
    let pvcs: Vec<&Yaml> = docs
        .iter()
        .filter(|d| kind(d) == "PersistentVolumeClaim")
        .collect();
    let jobs: Vec<&Yaml> = docs.iter().filter(|d| kind(d) == "Job").collect();
    let map_job = jobs
        .iter()
        .find(|j| j["spec"]["completionMode"].as_str() == Some("Indexed"))
        .expect("an Indexed Job");
    assert_eq!(map_job["apiVersion"].as_str(), Some("batch/v1"));
    let spec = &map_job["spec"];
    let completions = spec["completions"].as_i64().unwrap();
    assert!(spec["parallelism"].as_i64().unwrap() >= 1);
    let pod = &spec["template"]["spec"];
    assert!(matches!(
        pod["restartPolicy"].as_str(),
        Some("Never" | "OnFailure")
    ));
    let container = &pod["containers"][0];
    let args = tractive_args(&strings(&container["command"]));
    assert_eq!(args[0], "map");
    // The shard: I from the completion index, N = completions.
    let shard = arg_after(&args, "--shard");
    let (i, n) = shard.split_once('/').unwrap();
    assert!(i.contains("JOB_COMPLETION_INDEX"), "{shard}");
    assert_eq!(n.parse::<i64>().unwrap(), completions);
    // Every flag is one the binary has.
    let flags = map_flags();
    for a in args.iter().filter(|a| a.starts_with("--")) {
        assert!(
            flags.contains(a),
            "{a} is not a flag of `tractive map`: {flags:?}"
        );
    }
    // The map file and the data folder are the repository's, as the Dockerfile copies them.
    let docker = text_of("deploy/docker/Dockerfile");
    let copy = docker
        .lines()
        .find(|l| l.starts_with("COPY data/"))
        .expect("the Dockerfile copies data/");
    let image_data = copy
        .split_whitespace()
        .nth(2)
        .unwrap()
        .trim_end_matches('/')
        .to_owned();
    assert!(docker.contains("--bin tractive"));
    let map_path = &args[1];
    let rel = map_path
        .strip_prefix(&format!("{image_data}/"))
        .expect("the map is in the image's data");
    assert!(repo().join("data").join(rel).is_file(), "{rel}");
    assert_eq!(arg_after(&args, "--data"), image_data);
    // The output folder is on a mounted ReadWriteMany claim of this file.
    let out = arg_after(&args, "--out");
    let mount = container["volumeMounts"]
        .as_vec()
        .unwrap()
        .iter()
        .find(|m| out.starts_with(m["mountPath"].as_str().unwrap()))
        .expect("--out is on a mounted volume");
    let volume = pod["volumes"]
        .as_vec()
        .unwrap()
        .iter()
        .find(|v| v["name"] == mount["name"])
        .unwrap();
    let claim = volume["persistentVolumeClaim"]["claimName"]
        .as_str()
        .unwrap();
    let pvc = pvcs
        .iter()
        .find(|p| p["metadata"]["name"].as_str() == Some(claim))
        .expect("the claim is defined in the manifest");
    assert!(strings(&pvc["spec"]["accessModes"]).contains(&"ReadWriteMany".to_owned()));
    // A check Job runs map-check on the same folder.
    let checks = jobs
        .iter()
        .filter(|j| !std::ptr::eq(**j, *map_job))
        .map(|j| {
            tractive_args(&strings(
                &j["spec"]["template"]["spec"]["containers"][0]["command"],
            ))
        })
        .find(|a| a[0] == "map-check")
        .expect("a map-check Job");
    assert_eq!(checks[1], out);
}

/// The Slurm script computes I and N from the array variables and passes flags the binary
/// has.
#[test]
fn slurm_script_numbers_shards_from_the_array() {
    let script = std::fs::read_to_string(repo().join("deploy/slurm/map.sbatch")).unwrap();
    assert!(script.contains("SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN"));
    assert!(script.contains("SLURM_ARRAY_TASK_COUNT"));
    let line = script
        .lines()
        .find(|l| l.contains("\" map \"$MAP\""))
        .expect("the tractive map line");
    let flags = map_flags();
    for f in line.split_whitespace().filter(|w| w.starts_with("--")) {
        assert!(flags.contains(&f.to_owned()), "{f}: {flags:?}");
    }
}

/// A hitch 2.5 m up moves the drawbar load's moment onto the rear axle: reserves change,
/// but whether a point goes, its limit and (to the search's width) the gradeability do not,
/// and a point goes exactly when its reserve is `≥ 0`.
#[test]
fn a_high_hitch_changes_the_reserve_not_go() {
    let dir = temp_dir("hitch");
    let data = data_dir();
    let own = own_data(
        &dir,
        &[
            "soils/dry_sand_kphi_g.toml",
            "soils/moist_loam.toml",
            "tires/p265_70r17.toml",
        ],
    );
    let vehicle = std::fs::read_to_string(data.join("vehicles/suv_table4.toml")).unwrap();
    let vehicle = vehicle.replacen(
        "\n[cruise_control]",
        "\nhitch_height_m = 2.5\n\n[cruise_control]",
        1,
    );
    std::fs::write(own.join("vehicles/suv_table4.toml"), vehicle).unwrap();
    let map = map_file(&dir, "small", SMALL);
    let low = load_map(&map, &data, &Registry::builtin()).unwrap().spec;
    let high = load_map(&map, &own, &Registry::builtin()).unwrap().spec;
    let cache = ContactCache::default();
    let mut changed = 0;
    for group in low.groups() {
        let a = evaluate_group(&low, &group, &cache).unwrap();
        let b = evaluate_group(&high, &group, &cache).unwrap();
        for (p, q) in a.points.iter().zip(&b.points) {
            assert_eq!(
                p.assessment.status, q.assessment.status,
                "grade {}",
                p.grade_pct
            );
            if let Some(r) = q.assessment.reserve {
                assert_eq!(q.assessment.goes(), r.reserve_n >= 0.0);
                let r0 = p.assessment.reserve.unwrap().reserve_n;
                if (r.reserve_n - r0).abs() > 1.0 {
                    changed += 1;
                }
            }
        }
        let (ga, gb) = (
            a.gradeability.gradeability_pct,
            b.gradeability.gradeability_pct,
        );
        if let (Some(x), Some(y)) = (ga, gb) {
            assert!((x - y).abs() <= 0.1, "{x} vs {y}");
        }
        assert_eq!(ga.is_some(), gb.is_some());
    }
    assert!(changed > 5, "the hitch changed only {changed} reserves");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A grid whose steepest grade still goes is extended by doubling steps: a grid of 0 and
/// 0.1 % on the loam (gradeability about 50 %) brackets it in a few evaluations.
#[test]
fn a_grid_below_the_gradeability_is_extended_by_doubling() {
    let dir = temp_dir("extend");
    let text = SMALL
        .replace(
            "grade_pct = { start = 0.0, stop = 40.0, step = 8.0 }",
            "grade_pct = [0.0, 0.1]",
        )
        .replace(
            r#"soils = ["dry_sand_kphi_g", "moist_loam"]"#,
            r#"soils = ["moist_loam"]"#,
        )
        .replace(
            "policy = \"optimal\"\nstep_pct = 20.0\ntol_pct = 1.0",
            "policy = \"fixed\"\nfixed_pct = [60.0]",
        );
    let map = map_file(&dir, "extend", &text);
    let spec = load_map(&map, &data_dir(), &Registry::builtin())
        .unwrap()
        .spec;
    let cache = ContactCache::default();
    let group = spec.groups()[0];
    let g = evaluate_group(&spec, &group, &cache).unwrap().gradeability;
    assert_eq!(g.status, "bracketed");
    let grade = g.gradeability_pct.unwrap();
    assert!(grade > 30.0 && grade < 80.0, "{grade}");
    assert!(assess(&spec, &group, grade - 0.1, &cache).unwrap().goes());
    assert!(!assess(&spec, &group, grade + 0.1, &cache).unwrap().goes());
    let _ = std::fs::remove_dir_all(&dir);
}

fn temp_dir(label: &str) -> PathBuf {
    common::temp_dir("map", label)
}

/// Vehicles with three or more axles in a map: each listed distribution is a group; their
/// points follow the definitions (go exactly when the reserve is `≥ 0`, balanced steady
/// states within `s_max`, the reserve falling with the grade, the gradeability between a
/// grade that goes and one that does not), and the two-axle vehicle beside them gives the
/// rows it gives alone.
#[test]
fn vehicles_with_more_axles_follow_the_definitions() {
    let dir = temp_dir("axles");
    let spec = load_map(
        &map_file(&dir, "axles", AXLES),
        &data_dir(),
        &Registry::builtin(),
    )
    .unwrap()
    .spec;
    assert_eq!(spec.max_axles(), 4);
    let groups = spec.groups();
    let policies: Vec<&str> = groups.iter().map(|g| g.policy.as_str()).collect();
    let mut want = vec!["distribution"; 4];
    want.extend(["fixed"; 2]);
    want.extend(["distribution"; 4]);
    assert_eq!(policies, want);
    // The SUV alone: its groups are 0 and 1 there, 4 and 5 here.
    let alone = MapSpec {
        vehicles: spec.vehicles[1..2].to_vec(),
        ..spec.clone()
    };
    let cache = ContactCache::default();
    let mut bracketed = 0;
    for group in &groups {
        let r = evaluate_group(&spec, group, &cache).unwrap();
        let chassis = &spec.vehicles[group.vehicle].chassis;
        let n = chassis.axle_count();
        if n == 2 {
            let solo =
                evaluate_group(&alone, &alone.groups()[group.id as usize - 4], &cache).unwrap();
            assert_eq!(r.points.len(), solo.points.len());
            for (a, b) in r.points.iter().zip(&solo.points) {
                assert_eq!(a.grade_pct.to_bits(), b.grade_pct.to_bits());
                assert_eq!(
                    a.assessment, b.assessment,
                    "the SUV's rows depend on the vehicles beside it"
                );
            }
            let (ga, gb) = (&r.gradeability, &solo.gradeability);
            assert_eq!(
                (
                    ga.status,
                    ga.gradeability_pct,
                    ga.bracket_pct,
                    ga.limit,
                    ga.reserve_at
                ),
                (
                    gb.status,
                    gb.gradeability_pct,
                    gb.bracket_pct,
                    gb.limit,
                    gb.reserve_at
                )
            );
            continue;
        }
        let d = group.policy.distribution().unwrap();
        assert_eq!(d.len(), n);
        for p in &r.points {
            let a = &p.assessment;
            assert_eq!(a.goes(), a.status == "go");
            assert!(a.split_rear_pct.is_none(), "no split for {n} axles");
            let res = a.reserve.expect("a reserve at every grade of these soils");
            assert_eq!(
                a.goes(),
                res.reserve_n >= 0.0,
                "grade {}: {a:?}",
                p.grade_pct
            );
            assert!(res.split_rear_pct.is_none());
            if let Some(st) = &a.steady {
                assert_eq!(st.axles().len(), n);
                assert!(st.residual_n.abs() < 1e-2, "{}", st.residual_n);
                assert!(
                    st.axles()
                        .iter()
                        .all(|x| x.wheel.slip <= chassis.failure_slip())
                );
                assert_eq!(st.distribution, d);
            }
        }
        let reserves: Vec<f64> = r
            .points
            .iter()
            .filter_map(|p| p.assessment.reserve.map(|x| x.reserve_n))
            .collect();
        assert!(reserves.windows(2).all(|w| w[1] < w[0]), "{reserves:?}");
        let g = &r.gradeability;
        eprintln!(
            "{} {d}: gradeability {:?} ({}), reserves {reserves:.0?}",
            spec.vehicles[group.vehicle].name, g.gradeability_pct, g.status
        );
        if g.status == "bracketed" {
            bracketed += 1;
            let grade = g.gradeability_pct.unwrap();
            assert!(assess(&spec, group, grade - 0.1, &cache).unwrap().goes());
            assert!(!assess(&spec, group, grade + 0.1, &cache).unwrap().goes());
        }
    }
    assert!(bracketed >= 4, "only {bracketed} groups bracketed");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The dataset of a map with more axles: the axle count, the fixed distribution and a
/// column per axle, null beyond each vehicle's axles; bad `[distributions]` are named errors
/// that leave nothing.
#[test]
fn map_tables_of_more_axles_have_a_column_per_axle() {
    let dir = temp_dir("axles-table");
    let data = data_dir();
    let map = map_file(&dir, "axles", AXLES);
    let out = dir.join("out");
    let o = exe(&["map", s(&map), "--data", s(&data), "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let points = union(&out, "points", "point_id");
    assert_eq!(points.height(), 10 * 4);
    let axles: Vec<u32> = points
        .column("axles")
        .unwrap()
        .u32()
        .unwrap()
        .into_no_null_iter()
        .collect();
    let col = |name: &str| -> Vec<Option<f64>> {
        points.column(name).unwrap().f64().unwrap().iter().collect()
    };
    let (load3, load4, slip1, d1) = (
        col("load_3_n"),
        col("load_4_n"),
        col("slip_1"),
        col("fixed_distribution_1_pct"),
    );
    let status: Vec<String> = points
        .column("status")
        .unwrap()
        .str()
        .unwrap()
        .iter()
        .map(|v| v.unwrap().to_owned())
        .collect();
    for k in 0..points.height() {
        let goes = status[k] == "go";
        assert_eq!(slip1[k].is_some(), goes, "row {k}");
        assert_eq!(load3[k].is_some(), goes && axles[k] >= 3, "row {k}");
        assert_eq!(load4[k].is_some(), goes && axles[k] >= 4, "row {k}");
        assert_eq!(d1[k].is_some(), axles[k] >= 3, "row {k}");
    }
    let o = exe(&["map-check", s(&out)]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));

    for (name, edit, want) in [
        (
            "nodist",
            AXLES.replace(
                "truck_8x8 = [[25.0, 25.0, 25.0, 25.0], [15.0, 20.0, 30.0, 35.0]]\n",
                "",
            ),
            "truck_8x8` has 4 axles",
        ),
        (
            "sum",
            AXLES.replace("[20.0, 30.0, 50.0]", "[20.0, 30.0, 40.0]"),
            "distributions.truck_6x6",
        ),
        (
            "length",
            AXLES.replace("[20.0, 30.0, 50.0]", "[50.0, 50.0]"),
            "distribution 2 of 2",
        ),
        (
            "twice",
            AXLES.replace("[20.0, 30.0, 50.0]", "[33.4, 33.3, 33.3]"),
            "distributions 1 and 2 are the same",
        ),
        (
            "suv",
            AXLES.replace(
                "[distributions]\n",
                "[distributions]\nsuv_table4 = [[50.0, 50.0]]\n",
            ),
            "its torque split comes from [splits]",
        ),
    ] {
        let bad = map_file(&dir, name, &edit);
        let out = dir.join(format!("out-{name}"));
        let o = exe(&["map", s(&bad), "--data", s(&data), "--out", s(&out)]);
        assert_eq!(o.status.code(), Some(2), "{name}");
        let err = text(&o.stderr);
        assert!(
            err.contains(&format!("{name}.toml")) && err.contains(want),
            "{name}: {err}"
        );
        assert!(!out.exists(), "{name}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
