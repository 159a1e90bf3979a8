//! Figs 2 and 7 (the flexible tire on moist loam) as written to Parquet: the geometry of the
//! deformed tire and the trends the paper states, read back with polars.

use std::collections::BTreeMap;
use std::fs::File;

use polars::prelude::*;

use crate::common::{TempDir, quick_config};

fn read(path: &std::path::Path) -> DataFrame {
    ParquetReader::new(File::open(path).expect("open"))
        .finish()
        .expect("read")
}

fn col_f64(df: &DataFrame, name: &str) -> Vec<Option<f64>> {
    let ca = df.column(name).expect("column").f64().expect("f64");
    (0..ca.len()).map(|i| ca.get(i)).collect()
}

fn col_str(df: &DataFrame, name: &str) -> Vec<String> {
    let ca = df.column(name).expect("column").str().expect("str");
    (0..ca.len())
        .map(|i| ca.get(i).unwrap_or_default().to_owned())
        .collect()
}

#[test]
fn fig02_and_fig07_tables_hold_the_flexible_tire_physics() {
    let dir = TempDir::new("flexible");
    let summary = experiments::run(&quick_config(dir.path(), &["fig02", "fig07"], 2)).expect("run");
    let path = |id: &str| {
        summary
            .figures
            .iter()
            .find(|f| f.id == id)
            .expect("written")
            .paths
            .parquet
            .clone()
    };

    // Fig. 2: the flat section lies at depth R_u − δ (eq 9) between θ_r and θ_f, the profile
    // is at most R_u from the axle everywhere, and on loam the entry point lies on the
    // undisturbed surface, above the flat by the sinkage.
    let f2 = read(&path("fig02"));
    let (case, element) = (col_str(&f2, "case"), col_str(&f2, "element"));
    let (theta, x, z) = (
        col_f64(&f2, "theta_rad"),
        col_f64(&f2, "x_m"),
        col_f64(&f2, "z_m"),
    );
    let delta = col_f64(&f2, "deflection_m")[0].expect("deflection");
    assert!(col_str(&f2, "status").iter().all(|s| s == "ok"));
    let angle = |c: &str, e: &str| {
        (0..f2.height())
            .find(|&i| case[i] == c && element[i] == e)
            .and_then(|i| theta[i])
            .expect("marker")
    };
    let (tf, tr) = (
        angle("rolling_moist_loam", "theta_f"),
        angle("rolling_moist_loam", "theta_r"),
    );
    let te = angle("rolling_moist_loam", "theta_e");
    assert!(tr < 0.0 && 0.0 < tf && tf < te);
    for i in (0..f2.height()).filter(|&i| element[i] == "profile") {
        let (t, xi, zi) = (theta[i].expect("theta"), x[i].expect("x"), z[i].expect("z"));
        let r = xi.hypot(zi);
        assert!(
            r <= 0.4 + 1e-12 && r >= 0.4 - delta - 1e-12,
            "row {i}: radius {r}"
        );
        if (tr..=tf).contains(&t) {
            assert!(
                (zi + (0.4 - delta)).abs() < 1e-12,
                "row {i}: the flat section is flat"
            );
        }
    }
    let surface: Vec<f64> = (0..f2.height())
        .filter(|&i| element[i] == "soil_surface")
        .map(|i| z[i].expect("z"))
        .collect();
    let sinkage = surface[0] + (0.4 - delta);
    assert!(sinkage > 0.0 && (surface[0] - surface[1]).abs() < 1e-15);

    // Fig. 7: lower inflation, a larger tire and a second pass give more efficiency and less
    // sinkage on loam (Sec. 2.4), at every driving slip of the quick grid checked here; every
    // row is flexible and solved.
    let f7 = read(&path("fig07"));
    assert!(col_str(&f7, "tire_mode").iter().all(|m| m == "flexible"));
    assert!(col_str(&f7, "status").iter().all(|s| s == "ok"));
    let (c7, slip) = (col_str(&f7, "case"), col_f64(&f7, "slip"));
    let (eta, z0) = (
        col_f64(&f7, "tractive_efficiency"),
        col_f64(&f7, "sinkage_m"),
    );
    let mut by_case: BTreeMap<(String, i64), (f64, f64)> = BTreeMap::new();
    for i in 0..f7.height() {
        let key = (
            c7[i].clone(),
            (slip[i].expect("slip") * 100.0).round() as i64,
        );
        by_case.insert(key, (eta[i].expect("eta"), z0[i].expect("z0")));
    }
    for s in [10, 18, 26, 50] {
        let nominal = by_case[&("nominal".to_owned(), s)];
        for case in [
            "inflation_168kpa",
            "radius_0.45",
            "second_pass_after_driven",
        ] {
            let other = by_case[&(case.to_owned(), s)];
            assert!(
                other.0 > nominal.0 && other.1 < nominal.1,
                "{case} at s = {s}: {other:?} vs {nominal:?}"
            );
        }
    }
    let report = std::fs::read_to_string(&summary.report).expect("report");
    assert!(report.contains("## fig02") && report.contains("## fig07"));
}
