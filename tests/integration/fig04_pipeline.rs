//! The fig04 pipeline end to end: run it on the quick grid into a temp dir, read the Parquet
//! back with polars, check the output contract (columns, units, metadata, rows) and the
//! physics the paper states for Fig. 4.

use std::fs::File;

use polars::prelude::*;

use crate::common::{TempDir, quick_config};

const CONTRACT: [(&str, &str); 16] = [
    ("soil", "-"),
    ("case", "-"),
    ("tire_mode", "-"),
    ("radius_m", "m"),
    ("width_m", "m"),
    ("inflation_pa", "Pa"),
    ("load_n", "N"),
    ("slip", "-"),
    ("drawbar_pull_n", "N"),
    ("torque_nm", "N*m"),
    ("sinkage_m", "m"),
    ("entry_angle_rad", "rad"),
    ("exit_angle_rad", "rad"),
    ("max_normal_stress_pa", "Pa"),
    ("tractive_efficiency", "-"),
    ("status", "-"),
];

const SOILS: [&str; 2] = ["dry_sand", "dry_sand_kphi_g"];
const LOADS_N: [f64; 3] = [5000.0, 7000.0, 9000.0];

struct Fig04 {
    df: DataFrame,
    schema: std::sync::Arc<ArrowSchema>,
    kv: Vec<(String, String)>,
    report: String,
}

fn run_fig04() -> Fig04 {
    let dir = TempDir::new("fig04");
    let summary = experiments::run(&quick_config(dir.path(), &["fig04"], 1)).expect("fig04 runs");
    assert_eq!(summary.figures.len(), 1);
    let files = &summary.figures[0].paths;
    for p in [&files.parquet, &files.png, &files.svg, &summary.report] {
        assert!(p.is_file(), "{} missing", p.display());
    }
    let df = ParquetReader::new(File::open(&files.parquet).expect("open"))
        .finish()
        .expect("polars reads the table back");
    let mut reader = ParquetReader::new(File::open(&files.parquet).expect("open"));
    let schema = reader.schema().expect("arrow schema");
    let kv = reader
        .get_metadata()
        .expect("file metadata")
        .key_value_metadata()
        .clone()
        .unwrap_or_default()
        .into_iter()
        .map(|kv| (kv.key, kv.value.unwrap_or_default()))
        .collect();
    let report = std::fs::read_to_string(&summary.report).expect("report");
    Fig04 {
        df,
        schema,
        kv,
        report,
    }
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

/// `(slip, Fx, T)` of one soil and load, in file order.
fn curve(df: &DataFrame, soil: &str, load: f64) -> Vec<(f64, f64, f64)> {
    let (soils, loads) = (strs(df, "soil"), f64s(df, "load_n"));
    let (s, fx, t) = (
        f64s(df, "slip"),
        f64s(df, "drawbar_pull_n"),
        f64s(df, "torque_nm"),
    );
    (0..df.height())
        .filter(|&i| soils[i] == soil && loads[i].is_some_and(|l| (l - load).abs() < 1e-9))
        .map(|i| {
            (
                s[i].expect("slip"),
                fx[i].expect("Fx of an ok point"),
                t[i].expect("T of an ok point"),
            )
        })
        .collect()
}

fn at(c: &[(f64, f64, f64)], slip: f64) -> (f64, f64) {
    let p = c
        .iter()
        .find(|p| (p.0 - slip).abs() < 1e-9)
        .unwrap_or_else(|| panic!("slip {slip} on the grid"));
    (p.1, p.2)
}

#[test]
fn fig04_table_follows_the_output_contract() {
    let f = run_fig04();
    let names: Vec<&str> = f.df.get_column_names().iter().map(|n| n.as_str()).collect();
    let expected: Vec<&str> = CONTRACT.iter().map(|c| c.0).collect();
    assert_eq!(names, expected);
    // Quick grid: slip −0.8..0.8 step 0.1 (17 points) × 3 loads × 2 soil readings.
    assert_eq!(f.df.height(), 17 * 3 * 2);
    for (name, unit) in CONTRACT {
        let field = f.schema.get(name).expect("field in the arrow schema");
        let md = field.metadata.as_ref().expect("field metadata");
        assert_eq!(
            md.get("unit").map(|u| u.as_str()),
            Some(unit),
            "unit of {name}"
        );
    }
    let get = |k: &str| {
        f.kv.iter()
            .find(|(key, _)| key == k)
            .map(|(_, v)| v.clone())
            .unwrap_or_else(|| panic!("file metadata `{k}`"))
    };
    let units: serde_json::Value = serde_json::from_str(&get("units")).expect("units JSON");
    for (name, unit) in CONTRACT {
        assert_eq!(units[name].as_str(), Some(unit), "units entry of {name}");
    }
    assert_eq!(get("tractive.crate_version"), env!("CARGO_PKG_VERSION"));
    let files = get("tractive.parameter_files");
    for file in [
        "soils/dry_sand.toml",
        "soils/dry_sand_kphi_g.toml",
        "tires/p265_70r17.toml",
    ] {
        assert!(files.contains(file), "{file} in {files}");
    }
    let hash = get("tractive.parameters_sha256");
    assert_eq!(hash.len(), 64);
    assert!(hash.chars().all(|c| c.is_ascii_hexdigit()));
    assert!(f.report.contains("## fig04"));
}

#[test]
fn fig04_rows_are_sorted_complete_and_finite() {
    let f = run_fig04();
    assert!(strs(&f.df, "status").iter().all(|s| s == "ok"));
    assert!(strs(&f.df, "tire_mode").iter().all(|s| s == "rigid"));
    for (name, unit) in CONTRACT {
        if unit == "-" && matches!(name, "soil" | "case" | "tire_mode" | "status") {
            continue;
        }
        let v = f64s(&f.df, name);
        let allowed_null = name == "tractive_efficiency";
        for x in v {
            match x {
                Some(x) => assert!(x.is_finite(), "{name} = {x}"),
                None => assert!(allowed_null, "{name} is null on an ok point"),
            }
        }
    }
    // Sorted by soil, case, load, slip.
    let (soils, loads, slips) = (
        strs(&f.df, "soil"),
        f64s(&f.df, "load_n"),
        f64s(&f.df, "slip"),
    );
    for i in 1..f.df.height() {
        let key = |j: usize| {
            (
                soils[j].clone(),
                loads[j].unwrap_or(0.0),
                slips[j].unwrap_or(0.0),
            )
        };
        let (a, b) = (key(i - 1), key(i));
        assert!(
            a.0 < b.0 || (a.0 == b.0 && (a.1 < b.1 || (a.1 <= b.1 && a.2 < b.2))),
            "rows {} and {i} out of order",
            i - 1
        );
    }
}

#[test]
fn fig04_physics_compaction_dominates_braking() {
    let f = run_fig04();
    for soil in SOILS {
        for load in LOADS_N {
            let c = curve(&f.df, soil, load);
            // Paper Sec. 2.3: |Fx| is much larger for negative slip, because compaction
            // resistance always acts against the direction of travel.
            let (fx_neg, _) = at(&c, -0.5);
            let (fx_pos, _) = at(&c, 0.5);
            assert!(
                fx_neg < 0.0 && fx_neg.abs() > 2.0 * fx_pos.abs(),
                "{soil} {load} N: Fx(-0.5) = {fx_neg}, Fx(+0.5) = {fx_pos}"
            );
            // More braking slip, more braking force: Fx increases with slip on [-0.8, 0].
            let braking: Vec<f64> = c.iter().filter(|p| p.0 <= 1e-12).map(|p| p.1).collect();
            assert!(
                braking.windows(2).all(|w| w[1] > w[0]),
                "{soil} {load} N: Fx not increasing on [-0.8, 0]: {braking:?}"
            );
            // A driven wheel pulls: Fx > 0 at s = 0.2 and the torque is positive.
            let (fx_02, t_02) = at(&c, 0.2);
            assert!(fx_02 > 0.0 && t_02 > 0.0, "{soil} {load} N at s = 0.2");
            // Shear grows with slip, so the driving torque does: T(0.8) > T(0) > T(-0.8).
            let (t_m, t_0, t_p) = (at(&c, -0.8).1, at(&c, 0.0).1, at(&c, 0.8).1);
            assert!(t_p > t_0 && t_0 > t_m, "{soil} {load} N torque order");
        }
        // Heavier wheels sink deeper and brake harder: Fx(-0.8) falls with load.
        let fx_m08: Vec<f64> = LOADS_N
            .iter()
            .map(|&l| at(&curve(&f.df, soil, l), -0.8).0)
            .collect();
        assert!(
            fx_m08[0] > fx_m08[2],
            "{soil}: Fx(-0.8) at 5 kN {} vs 9 kN {}",
            fx_m08[0],
            fx_m08[2]
        );
    }
}
