//! `tractive map`, `map-check` and `map-plot`: mobility maps, sharded so that any scheduler
//! (a Slurm job array, a Kubernetes Indexed Job, a shell loop) can drive them.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context as _;

use crate::engine::map::run_groups;
use crate::engine::vehicle::ContactCache;
use crate::io::mapfile::{load_map, map_data_dir};
use crate::io::mapout::{
    FolderState, Manifest, check_folder, check_map, preflight, remove_all_staging,
    remove_stale_staging, write_shard,
};
use crate::io::provenance::ModelsIdentity;
use crate::io::registry::Registry;
use crate::io::{default_data_dir, default_target_dir};

use super::commands::InvalidInput;

/// A shard `I/N` of `--shard`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// `I`, below `n`.
    pub index: usize,
    /// `N ≥ 1`.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| format!("`{s}` is not I/N (for example 0/4)"))?;
        let index: usize = i
            .trim()
            .parse()
            .map_err(|_| format!("shard index `{i}` is not a whole number"))?;
        let count: usize = n
            .trim()
            .parse()
            .map_err(|_| format!("shard count `{n}` is not a whole number"))?;
        if count == 0 {
            return Err("the shard count N must be at least 1".into());
        }
        if index >= count {
            return Err(format!(
                "shard index {index} is not below the shard count {count} (shards are 0..N-1)"
            ));
        }
        Ok(Self { index, count })
    }
}

/// Arguments of `map`.
#[derive(Debug)]
pub struct MapArgs {
    /// The map file.
    pub map: PathBuf,
    /// `--out` [default: `target/maps/<stem>`].
    pub out: Option<PathBuf>,
    /// `--shard`.
    pub shard: Shard,
    /// `--jobs`.
    pub jobs: Option<usize>,
    /// `--data`.
    pub data: Option<PathBuf>,
}

/// `tractive map`: computes shard `I/N` of the map and writes its parts.
pub fn map(registry: &Registry, a: &MapArgs) -> anyhow::Result<ExitCode> {
    let data_dir = a
        .data
        .clone()
        .unwrap_or_else(|| map_data_dir(&a.map, &default_data_dir()));
    let map = load_map(&a.map, &data_dir, registry)?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| default_target_dir().join("maps").join(&map.spec.name));
    let Shard { index, count } = a.shard;
    let manifest = Manifest::new(&map, count, ModelsIdentity::of_running(registry.models())?);
    // Before anything is written: a folder of another map is refused.
    let state = check_folder(&out, &manifest, index)?;
    // What killed runs left in the staging folder (this shard's, and dead processes' of
    // this host) goes first.
    for p in remove_stale_staging(&out, index, count)? {
        outln!(
            "removed the staging folder of a killed run: {}",
            p.display()
        );
    }
    match state {
        FolderState::Complete(marker) => {
            outln!(
                "map {}: shard {index}/{count} is complete ({} points in {}, verified), skipped",
                map.spec.name,
                marker.points,
                out.display()
            );
            return Ok(ExitCode::SUCCESS);
        }
        FolderState::Invalid(problem) => {
            outln!(
                "map {}: shard {index}/{count}: {problem}: computing it again",
                map.spec.name
            );
        }
        FolderState::Open => {}
    }
    // Before computing: a writable folder with room for the output.
    preflight(&out, &map.spec, &manifest, index)?;
    let groups = manifest.shard_groups[index].clone();
    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(j) = a.jobs {
            b = b.num_threads(j.max(1));
        }
        b.build().context("building the thread pool")?
    };
    let threads = pool.current_num_threads();
    let cache = ContactCache::default();
    let t0 = Instant::now();
    let results = pool.install(|| run_groups(&map.spec, &groups, &cache))?;
    let seconds = t0.elapsed().as_secs_f64();
    // Only a computed shard publishes the manifest, its parts and last its marker.
    let marker = write_shard(&out, &map, &manifest, index, &results)?;
    let n_go = results
        .iter()
        .flat_map(|g| &g.points)
        .filter(|p| p.assessment.goes())
        .count();
    let copied: Vec<_> = results.iter().filter(|g| g.copied_from.is_some()).collect();
    let copied_points: usize = copied.iter().map(|g| g.points.len()).sum();
    outln!(
        "map {}: shard {index}/{count}: {} points ({n_go} go) in {} groups, {seconds:.1} s on \
         {threads} threads ({:.1} computed points/s per thread)",
        map.spec.name,
        marker.points,
        groups.len(),
        (marker.points - copied_points) as f64 / seconds.max(1e-9) / threads as f64,
    );
    if !copied.is_empty() {
        outln!(
            "  {} groups ({copied_points} points) copied rather than computed: the inflation \
             changes nothing for two axles on a rigid wheel or a user tire",
            copied.len(),
        );
    }
    for f in &marker.files {
        outln!("  wrote {}", out.join(&f.path).display());
    }
    Ok(ExitCode::SUCCESS)
}

/// `tractive map-check DIR [--repair]`: exit 0 when every point of the manifest is there
/// once and every marker verifies, 1 when a point is missing or duplicated, a part is
/// unreadable or differs from its marker, or a file that is not a part is in the tables'
/// folders (each named). `repair` first removes every staging folder (of killed runs; only
/// while no shard of the map runs).
pub fn map_check(dir: &Path, repair: bool) -> anyhow::Result<ExitCode> {
    if !dir.is_dir() {
        return Err(InvalidInput(format!("{}: no such folder", dir.display())).into());
    }
    if repair {
        // Refuses a folder that is not a map (or of another format) before removing anything.
        check_map(dir)?;
        for p in remove_all_staging(dir)? {
            outln!("removed {}", p.display());
        }
    }
    let r = check_map(dir)?;
    let list = |ids: &[u32]| {
        let head: Vec<String> = ids.iter().take(10).map(u32::to_string).collect();
        let more = if ids.len() > 10 { ", …" } else { "" };
        format!("{} ({}{more})", ids.len(), head.join(", "))
    };
    outln!(
        "{}: {} of {} points, {}/{} shards complete",
        dir.display(),
        r.found_points,
        r.expected_points,
        r.complete_shards,
        r.shards
    );
    if r.staging_files > 0 {
        outln!(
            "  {} files in {}/ of a running or killed shard (no reader takes them; \
             `map-check --repair` removes them when no shard runs)",
            r.staging_files,
            dir.join(crate::io::mapout::STAGING).display()
        );
    }
    if r.ok() {
        outln!("  every point exactly once");
        return Ok(ExitCode::SUCCESS);
    }
    if !r.missing_points.is_empty() {
        outln!("  missing points: {}", list(&r.missing_points));
    }
    if !r.duplicate_points.is_empty() {
        outln!("  duplicate points: {}", list(&r.duplicate_points));
    }
    if !r.unknown_points.is_empty() {
        outln!("  points not in the manifest: {}", list(&r.unknown_points));
    }
    if !r.bad_groups.is_empty() {
        outln!(
            "  groups without exactly one gradeability row: {}",
            list(&r.bad_groups)
        );
    }
    for f in &r.foreign_files {
        outln!("  part file of another shard count: {}", f.display());
    }
    for (f, problem) in &r.unreadable_files {
        outln!("  unreadable part file: {}: {problem}", f.display());
    }
    for f in &r.stray_files {
        outln!(
            "  not a part file (a hive reader would take it or fail on it): {}",
            f.display()
        );
    }
    for problem in &r.bad_markers {
        outln!("  shard marker does not verify: {problem}");
    }
    Ok(ExitCode::from(1))
}

/// The statuses of a map point, in the order of the go/no-go plots' colours.
const STATUSES: [&str; 7] = [
    "go",
    "slip_limit",
    "no_equilibrium",
    "torque_cap",
    "wheel_lift",
    "tire_failure",
    "needs_braking",
];

/// Text and numbers of a polars column, with the column named in the error.
fn strs(df: &polars::prelude::DataFrame, c: &str) -> anyhow::Result<Vec<String>> {
    Ok(df
        .column(c)
        .and_then(|c| c.str().cloned())
        .with_context(|| format!("column `{c}`"))?
        .iter()
        .map(|v| v.unwrap_or_default().to_owned())
        .collect())
}

fn nums(df: &polars::prelude::DataFrame, c: &str) -> anyhow::Result<Vec<Option<f64>>> {
    Ok(df
        .column(c)
        .and_then(|c| c.f64().cloned())
        .with_context(|| format!("column `{c}`"))?
        .iter()
        .collect())
}

/// Each row's `policy`, `fixed_split_pct` and fixed distribution as one label: `optimal`,
/// `split50` or `dist20-30-50` (the distribution columns are there when the map has a
/// vehicle with three or more axles).
fn policy_labels(df: &polars::prelude::DataFrame) -> anyhow::Result<Vec<String>> {
    let policy = strs(df, "policy")?;
    let split = nums(df, "fixed_split_pct")?;
    let mut shares: Vec<Vec<Option<f64>>> = Vec::new();
    for k in 1..=vehicle::MAX_AXLES {
        let name = format!("fixed_distribution_{k}_pct");
        if df.column(&name).is_ok() {
            shares.push(nums(df, &name)?);
        }
    }
    Ok((0..df.height())
        .map(|i| {
            let dist: Vec<String> = shares
                .iter()
                .filter_map(|c| c[i])
                .map(|p| format!("{p:.1}").trim_end_matches(".0").to_owned())
                .collect();
            match split[i] {
                Some(s) => format!("split{s}"),
                None if !dist.is_empty() => format!("dist{}", dist.join("-")),
                None => policy[i].clone(),
            }
        })
        .collect())
}

fn sorted_unique(v: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = v.collect();
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    v
}

/// `tractive map-plot DIR`: go/no-go and power heat maps over grade × speed, one figure per
/// vehicle, soil and policy with a panel per inflation, and the gradeability against speed
/// per vehicle and policy with a panel per soil, into `DIR/plots/`.
pub fn map_plot(dir: &Path) -> anyhow::Result<ExitCode> {
    use crate::io::mapout::read_union;
    use crate::io::plot::{render, render_heat};

    if !dir.is_dir() {
        return Err(InvalidInput(format!("{}: no such folder", dir.display())).into());
    }
    let points = read_union(dir, "points")?;
    let grades = read_union(dir, "gradeability")?;
    let out = dir.join("plots");
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let mut written = Vec::new();
    for figure in map_plot_specs(&points, &grades)? {
        let (MapFigure::Heat(stem, _) | MapFigure::Lines(stem, _)) = &figure;
        let (png, svg) = (
            out.join(format!("{stem}.png")),
            out.join(format!("{stem}.svg")),
        );
        match &figure {
            MapFigure::Heat(_, spec) => render_heat(spec, &png, &svg)?,
            MapFigure::Lines(_, spec) => render(spec, &png, &svg)?,
        }
        written.extend([png, svg]);
    }
    for p in &written {
        outln!("wrote {}", p.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// A figure of `map-plot` with its file stem: heat maps, or lines.
#[derive(Debug)]
enum MapFigure {
    Heat(String, crate::io::plot::HeatSpec),
    Lines(String, crate::io::plot::PlotSpec),
}

/// The figures of `map-plot` from a map's points and gradeability tables.
fn map_plot_specs(
    points: &polars::prelude::DataFrame,
    grades: &polars::prelude::DataFrame,
) -> anyhow::Result<Vec<MapFigure>> {
    use crate::io::plot::{Fill, HeatPanel, HeatSpec, Panel, PlotSpec, Series};
    use std::collections::BTreeMap;
    let mut written = Vec::new();

    // (vehicle, soil, policy) → inflation → ((speed, grade) → (status, power)).
    type Cells = BTreeMap<(u64, u64), (usize, Option<f64>)>;
    let mut figures: BTreeMap<(String, String, String), BTreeMap<u64, Cells>> = BTreeMap::new();
    let (veh, soil, labels) = (
        strs(points, "vehicle")?,
        strs(points, "soil")?,
        policy_labels(points)?,
    );
    let (infl, speed, grade) = (
        nums(points, "inflation_kpa")?,
        nums(points, "speed_kmh")?,
        nums(points, "grade_pct")?,
    );
    let (status, power) = (strs(points, "status")?, nums(points, "power_w")?);
    for k in 0..points.height() {
        let key = (veh[k].clone(), soil[k].clone(), labels[k].clone());
        let cat = STATUSES
            .iter()
            .position(|s| *s == status[k])
            .unwrap_or(STATUSES.len() - 1);
        let bits = |v: Option<f64>| v.unwrap_or(0.0).to_bits();
        figures
            .entry(key)
            .or_default()
            .entry(bits(infl[k]))
            .or_default()
            .insert((bits(speed[k]), bits(grade[k])), (cat, power[k]));
    }
    for ((vehicle, soil, policy), by_inflation) in &figures {
        let mut status_panels = Vec::new();
        let mut power_panels = Vec::new();
        let mut p_range = (f64::INFINITY, f64::NEG_INFINITY);
        for (inflation, cells) in by_inflation {
            let xs = sorted_unique(cells.keys().map(|k| f64::from_bits(k.0)));
            let ys = sorted_unique(cells.keys().map(|k| f64::from_bits(k.1)));
            let lookup = |x: f64, y: f64| cells.get(&(x.to_bits(), y.to_bits()));
            let mut sv = Vec::new();
            let mut pv = Vec::new();
            for &y in &ys {
                for &x in &xs {
                    let c = lookup(x, y);
                    sv.push(c.map(|c| c.0 as f64));
                    let p = c.and_then(|c| c.1).map(|w| w / 1e3);
                    if let Some(p) = p {
                        p_range = (p_range.0.min(p), p_range.1.max(p));
                    }
                    pv.push(p);
                }
            }
            let title = format!("{soil}, {:.0} kPa", f64::from_bits(*inflation));
            let panel = |values| HeatPanel {
                title: title.clone(),
                x_label: "target speed [km/h]".into(),
                y_label: "grade [%]".into(),
                x: xs.clone(),
                y: ys.clone(),
                values,
            };
            status_panels.push(panel(sv));
            power_panels.push(panel(pv));
        }
        let cols = status_panels.len().min(2);
        let stem = format!("{vehicle}_{soil}_{policy}").replace('/', "_");
        let status = HeatSpec {
            title: format!("{vehicle} on {soil} ({policy}): go / no-go and the binding limit"),
            cols,
            panels: status_panels,
            fill: Fill::Categories(STATUSES.iter().map(|s| (*s).to_owned()).collect()),
        };
        written.push(MapFigure::Heat(format!("{stem}_status"), status));
        let power = HeatSpec {
            title: format!("{vehicle} on {soil} ({policy}): steady power"),
            cols,
            panels: power_panels,
            fill: Fill::Scale {
                min: if p_range.0.is_finite() {
                    p_range.0
                } else {
                    0.0
                },
                max: if p_range.1.is_finite() {
                    p_range.1
                } else {
                    1.0
                },
                label: "power [kW]".into(),
            },
        };
        written.push(MapFigure::Heat(format!("{stem}_power"), power));
    }

    // Gradeability: (vehicle, policy) → soil → inflation → (speed, grade).
    type Lines = BTreeMap<u64, Vec<(f64, f64)>>;
    let mut g_figs: BTreeMap<(String, String), BTreeMap<String, Lines>> = BTreeMap::new();
    let (veh, soil, labels) = (
        strs(grades, "vehicle")?,
        strs(grades, "soil")?,
        policy_labels(grades)?,
    );
    let (infl, speed, value) = (
        nums(grades, "inflation_kpa")?,
        nums(grades, "speed_kmh")?,
        nums(grades, "gradeability_pct")?,
    );
    for k in 0..grades.height() {
        let (Some(v), Some(s)) = (value[k], speed[k]) else {
            continue;
        };
        g_figs
            .entry((veh[k].clone(), labels[k].clone()))
            .or_default()
            .entry(soil[k].clone())
            .or_default()
            .entry(infl[k].unwrap_or(0.0).to_bits())
            .or_default()
            .push((s, v));
    }
    for ((vehicle, policy), by_soil) in &g_figs {
        let panels: Vec<Panel> = by_soil
            .iter()
            .map(|(soil, lines)| Panel {
                title: soil.clone(),
                x_label: "target speed [km/h]".into(),
                y_label: "gradeability [%]".into(),
                series: lines
                    .iter()
                    .map(|(p, pts)| {
                        let mut pts = pts.clone();
                        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                        Series {
                            label: format!("{:.0} kPa", f64::from_bits(*p)),
                            points: pts,
                            markers: true,
                            line: true,
                        }
                    })
                    .collect(),
            })
            .collect();
        let spec = PlotSpec {
            title: format!("{vehicle} ({policy}): gradeability"),
            rows: panels.len().div_ceil(2),
            cols: panels.len().min(2),
            panels,
        };
        written.push(MapFigure::Lines(
            format!("{vehicle}_{policy}_gradeability"),
            spec,
        ));
    }
    Ok(written)
}

#[cfg(test)]
mod map_plot_tests {
    use super::{MapFigure, map_plot_specs};
    use crate::io::plot::{heat_layout, layout, lint};
    use polars::prelude::{Column, DataFrame};

    /// A map of one vehicle on two soils at two inflations: speeds 5 to 40 km/h, grades 0 to
    /// 30 %, a go region below a speed-dependent grade and the limits beyond it.
    fn tables() -> (DataFrame, DataFrame) {
        let (mut soils, mut inflations, mut speeds, mut grades_pct) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let (mut status, mut power) = (Vec::new(), Vec::new());
        let (mut g_soils, mut g_inflations, mut g_speeds, mut g_values) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for soil in ["dry_sand_kphi_g", "moist_loam"] {
            for inflation in [160.0, 240.0] {
                for k in 1..=8 {
                    let speed = 5.0 * f64::from(k);
                    let limit = 28.0 - 0.4 * speed - inflation / 40.0;
                    for j in 0..=6 {
                        let grade = 5.0 * f64::from(j);
                        soils.push(soil);
                        inflations.push(inflation);
                        speeds.push(speed);
                        grades_pct.push(grade);
                        let go = grade <= limit;
                        status.push(if go {
                            "go"
                        } else if j % 2 == 0 {
                            "slip_limit"
                        } else {
                            "torque_cap"
                        });
                        power.push(go.then_some(1e3 * (10.0 + speed + 2.0 * grade)));
                    }
                    g_soils.push(soil);
                    g_inflations.push(inflation);
                    g_speeds.push(speed);
                    g_values.push(limit.max(0.0));
                }
            }
        }
        let n = soils.len();
        let points = DataFrame::new(
            n,
            vec![
                Column::new("vehicle".into(), vec!["suv_table4"; n].as_slice()),
                Column::new("soil".into(), soils.as_slice()),
                Column::new("policy".into(), vec!["optimal"; n].as_slice()),
                Column::new("fixed_split_pct".into(), vec![None::<f64>; n]),
                Column::new("inflation_kpa".into(), inflations.as_slice()),
                Column::new("speed_kmh".into(), speeds.as_slice()),
                Column::new("grade_pct".into(), grades_pct.as_slice()),
                Column::new("status".into(), status.as_slice()),
                Column::new("power_w".into(), power),
            ],
        )
        .expect("points");
        let m = g_soils.len();
        let grades = DataFrame::new(
            m,
            vec![
                Column::new("vehicle".into(), vec!["suv_table4"; m].as_slice()),
                Column::new("soil".into(), g_soils.as_slice()),
                Column::new("policy".into(), vec!["optimal"; m].as_slice()),
                Column::new("fixed_split_pct".into(), vec![None::<f64>; m]),
                Column::new("inflation_kpa".into(), g_inflations.as_slice()),
                Column::new("speed_kmh".into(), g_speeds.as_slice()),
                Column::new("gradeability_pct".into(), g_values.as_slice()),
            ],
        )
        .expect("gradeability");
        (points, grades)
    }

    #[test]
    fn every_map_plot_passes_the_plot_lint() {
        let (points, grades) = tables();
        let figures = map_plot_specs(&points, &grades).expect("specs");
        // Status and power of two soils, and one gradeability figure.
        assert_eq!(figures.len(), 5);
        let mut defects = Vec::new();
        for f in &figures {
            let (stem, l) = match f {
                MapFigure::Heat(stem, spec) => (stem, heat_layout(spec)),
                MapFigure::Lines(stem, spec) => (stem, layout(spec)),
            };
            defects.extend(lint(&l).iter().map(|d| format!("{stem}: {d}")));
        }
        assert!(defects.is_empty(), "{}", defects.join("\n"));
    }
}
