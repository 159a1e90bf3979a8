//! Mobility-map files (`data/maps/*.toml`): loading and validation into a
//! [`MapSpec`], every error naming the file, the field and, where it can be found, the line.
//!
//! A map file names its vehicles, tire and soils by file stem (soils of any registered
//! kind), the grids and the split policy:
//!
//! ```toml
//! description = "the SUV on both dry-sand readings"
//! vehicles = ["suv_table4"]
//! tire = "p265_70r17"
//! soils = ["dry_sand", "dry_sand_kphi_g"]
//! grade_pct = { start = 0.0, stop = 40.0, step = 2.0 }   # or a list: [0.0, 5.0, 10.0]
//! speed_kmh = [10.0, 25.0, 40.0]
//! inflation_kpa = [160.0, 240.0]
//! method = "steady_state"                                # the only method of a map
//!
//! [splits]
//! policy = "optimal"    # or "fixed", with fixed_pct = [50.0, 70.0]
//! step_pct = 10.0       # optimal: the grid of the search
//! tol_pct = 0.5         # optimal: the golden-section tolerance
//!
//! [distributions]       # for each vehicle with three or more axles
//! truck_6x6 = [[33.4, 33.3, 33.3], [20.0, 30.0, 50.0]]   # % per axle, front to back
//! ```
//!
//! The split policy is a two-axle one. A vehicle with three or more axles runs the torque
//! distributions listed for it in `[distributions]`, each its own group (at least one, each
//! entry in [0, 100] %, summing to 100, no duplicates); `optimize-split` finds a point's
//! minimum-power distribution.
//!
//! Grades are `100 tan α` in `[0, 100]` %: a downhill point would need braking, which the
//! vehicle's controller does not do. Every grid must hold at least one value, without
//! duplicates.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use vehicle::Distribution;

use crate::engine::map::{MAX_GRADE_PCT, MapSpec, MapVehicle, SplitPolicy};
use crate::io::registry::Registry;
use crate::io::scenario::{Resolver, ScenarioError, VehicleFile, load_vehicle};
use crate::io::spans::{Doc, ParamsError, Step, read, stem};

/// Why a map file could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum MapError {
    /// Unreadable file, unknown or missing key, invalid value (file, line, key).
    #[error(transparent)]
    Params(#[from] ParamsError),
    /// A vehicle file's error, or a file the map names that does not exist.
    #[error(transparent)]
    File(#[from] ScenarioError),
    /// A map value outside its valid range or set.
    #[error("{}{}: field `{field}`: {problem}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
    Field {
        /// The map file.
        path: PathBuf,
        /// 1-based line of the field, when found.
        line: Option<usize>,
        /// The field (`grade_pct`, `splits.step_pct`).
        field: String,
        /// What is wrong, with the value and the valid range.
        problem: String,
    },
}

/// A grid as written: a list, or `{ start, stop, step }`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum AxisParams {
    /// The values.
    List(Vec<f64>),
    /// `start, start + step, …, stop`.
    Range(RangeParams),
}

impl<'de> Deserialize<'de> for AxisParams {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = AxisParams;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a list of numbers, or a table { start, stop, step }")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                seq: A,
            ) -> Result<AxisParams, A::Error> {
                Vec::deserialize(serde::de::value::SeqAccessDeserializer::new(seq))
                    .map(AxisParams::List)
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> Result<AxisParams, A::Error> {
                RangeParams::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(AxisParams::Range)
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// A grid range `start..=stop` by `step`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RangeParams {
    /// First value.
    pub start: f64,
    /// Last value (`≥ start`, a whole number of steps from it).
    pub stop: f64,
    /// Step (`> 0`).
    pub step: f64,
}

/// The split policy as written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PolicyKind {
    /// The minimum-power split for power, the maximum over splits for reserve and
    /// gradeability.
    Optimal,
    /// Each split of `fixed_pct` on its own.
    Fixed,
}

/// `[splits]` of a map file.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MapSplitsParams {
    /// `optimal` or `fixed`.
    pub policy: PolicyKind,
    /// Optimal: grid step of the search \[%\], in (0, 50] dividing 100 (default 10).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step_pct: Option<f64>,
    /// Optimal: golden-section tolerance \[%\], in (0, step] (default 0.5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tol_pct: Option<f64>,
    /// Fixed: the splits \[%\], each in [0, 100], at least one, no duplicates.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fixed_pct: Option<Vec<f64>>,
}

/// How a map's points are solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum MapMethod {
    /// The direct steady state ([`vehicle::mobility`]).
    #[default]
    SteadyState,
    /// Time integration: not offered by maps (module docs of `engine::map`); named so that
    /// the error says so.
    Dynamic,
}

/// A map file as written.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MapParams {
    /// One line on what the map is.
    pub description: String,
    /// Vehicle file stems (`data/vehicles/<stem>.toml`).
    pub vehicles: Vec<String>,
    /// Tire file stem (`data/tires/<stem>.toml`).
    pub tire: String,
    /// Soil file stems (`data/soils/<stem>.toml`, any registered kind).
    pub soils: Vec<String>,
    /// Grades `100 tan α` \[%\], in [0, 100].
    pub grade_pct: AxisParams,
    /// Target speeds \[km/h\], in (0, 200].
    pub speed_kmh: AxisParams,
    /// Inflation pressures \[kPa\], in (0, 2000].
    pub inflation_kpa: AxisParams,
    /// `steady_state` (default).
    #[serde(default)]
    pub method: MapMethod,
    /// The split policy.
    pub splits: MapSplitsParams,
    /// The torque distributions \[% per axle, front to back\] of each vehicle with three or
    /// more axles, by vehicle file stem.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub distributions: BTreeMap<String, Vec<Vec<f64>>>,
}

/// A loaded map: the spec and what it was read from.
#[derive(Debug, Clone)]
pub struct MapFile {
    /// The file.
    pub path: PathBuf,
    /// The parameters as read.
    pub params: MapParams,
    /// The vehicle files.
    pub vehicle_files: Vec<VehicleFile>,
    /// What to evaluate.
    pub spec: MapSpec,
    /// SHA-256 of the resolved parameters (map, vehicles, tire, soils) and of the crate
    /// version, hex: two runs with the same hash compute the same rows.
    pub parameters_sha256: String,
}

/// The data directory behind a map file: `fallback`. The files beside the map (the
/// `soils/`, `tires/` and `vehicles/` folders next to its `maps/` folder) need no data
/// directory of their own: [`load_map`] looks there first, file by file, and then in the
/// data directory, as a scenario does; a map with its own soils still finds the shipped
/// vehicles and tires.
pub fn map_data_dir(path: &Path, fallback: &Path) -> PathBuf {
    let _ = path;
    fallback.to_owned()
}

struct Fields<'a> {
    doc: &'a Doc<'a>,
}

impl Fields<'_> {
    fn bad(&self, table: Option<&str>, key: &str, problem: String) -> MapError {
        self.bad_at(table, key, None, problem)
    }

    /// An error of the field `key` of `table`, at its element `entry` when given (0-based,
    /// as written).
    fn bad_at(
        &self,
        table: Option<&str>,
        key: &str,
        entry: Option<usize>,
        problem: String,
    ) -> MapError {
        let mut steps: Vec<Step<'_>> = table.map(Step::Key).into_iter().collect();
        steps.push(Step::Key(key));
        steps.extend(entry.map(Step::Index));
        MapError::Field {
            path: self.doc.path().to_owned(),
            line: self.doc.nearest_line(&steps),
            field: table.map_or_else(|| key.to_owned(), |t| format!("{t}.{key}")),
            problem,
        }
    }

    /// The values of a grid, validated: each finite and in `range` (`ok`), increasing
    /// without duplicates, at least one, at most 10 000.
    fn axis(
        &self,
        key: &str,
        axis: &AxisParams,
        range: &str,
        ok: impl Fn(f64) -> bool,
    ) -> Result<Vec<f64>, MapError> {
        let mut values = match axis {
            AxisParams::List(v) => v.clone(),
            AxisParams::Range(r) => {
                let steps = (r.stop - r.start) / r.step;
                let n = steps.round();
                if !(r.start.is_finite() && r.stop.is_finite() && r.step.is_finite())
                    || r.step <= 0.0
                    || r.stop < r.start
                    || (steps - n).abs() > 1e-9 * n.max(1.0)
                    || n > 10_000.0
                {
                    return Err(self.bad(
                        None,
                        key,
                        format!(
                            "range {{ start = {}, stop = {}, step = {} }} needs step > 0, \
                             stop >= start and a whole number of steps (at most 10000)",
                            r.start, r.stop, r.step
                        ),
                    ));
                }
                (0..=n as usize)
                    .map(|k| r.start + k as f64 * r.step)
                    .collect()
            }
        };
        if values.is_empty() {
            return Err(self.bad(
                None,
                key,
                "the grid is empty: give at least one value".into(),
            ));
        }
        if values.len() > 10_000 {
            return Err(self.bad(None, key, format!("{} values: at most 10000", values.len())));
        }
        // A list's value is reported at its entry; a range's at the range.
        let entry = |i: usize| matches!(axis, AxisParams::List(_)).then_some(i);
        if let Some(i) = values.iter().position(|v| !(v.is_finite() && ok(*v))) {
            return Err(self.bad_at(
                None,
                key,
                entry(i),
                format!("value {} is outside the valid range {range}", values[i]),
            ));
        }
        // Two equal values: reported at the later one as written.
        let mut order: Vec<usize> = (0..values.len()).collect();
        order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
        if let Some(w) = order
            .windows(2)
            .find(|w| (values[w[1]] - values[w[0]]).abs() < 1e-9)
        {
            return Err(self.bad_at(
                None,
                key,
                entry(w[0].max(w[1])),
                format!("value {} appears twice", values[w[0].min(w[1])]),
            ));
        }
        values.sort_by(f64::total_cmp);
        Ok(values)
    }
}

/// Loads and validates the map file `path`, with the vehicle, tire and soil files it names
/// through `registry`: from the `vehicles/`, `tires/` and `soils/` folders beside the map's
/// `maps/` folder when they hold the file, else from `data_dir`, as a scenario finds its
/// files.
pub fn load_map(path: &Path, data_dir: &Path, registry: &Registry) -> Result<MapFile, MapError> {
    let text = read(path)?;
    let name = stem(path)?;
    let doc = Doc::parse(path, &text)?;
    let params: MapParams = doc.deserialize()?;
    let f = Fields { doc: &doc };
    if params.method == MapMethod::Dynamic {
        return Err(f.bad(
            None,
            "method",
            "`dynamic` is not a map method: maps use `steady_state` (run a scenario file \
             for time histories)"
                .into(),
        ));
    }
    let grades_pct = f.axis(
        "grade_pct",
        &params.grade_pct,
        "[0, 100] % (100 tan of the slope angle; downhill needs braking)",
        |g| (0.0..=MAX_GRADE_PCT).contains(&g),
    )?;
    let speeds_kmh = f.axis("speed_kmh", &params.speed_kmh, "(0, 200] km/h", |v| {
        v > 0.0 && v <= 200.0
    })?;
    let inflations_kpa = f.axis(
        "inflation_kpa",
        &params.inflation_kpa,
        "(0, 2000] kPa",
        |p| p > 0.0 && p <= 2000.0,
    )?;
    let s = &params.splits;
    let sp = Some("splits");
    let policy = match s.policy {
        PolicyKind::Optimal => {
            if s.fixed_pct.is_some() {
                return Err(f.bad(sp, "fixed_pct", "only for policy = \"fixed\"".into()));
            }
            let step = s.step_pct.unwrap_or(10.0);
            let n = 100.0 / step;
            if !(step.is_finite() && step > 0.0 && step <= 50.0 && (n - n.round()).abs() < 1e-9) {
                return Err(f.bad(
                    sp,
                    "step_pct",
                    format!("value {step} is outside the valid range (0, 50] % dividing 100"),
                ));
            }
            let tol = s.tol_pct.unwrap_or(0.5);
            if !(tol.is_finite() && tol > 0.0 && tol <= step) {
                return Err(f.bad(
                    sp,
                    "tol_pct",
                    format!("value {tol} is outside the valid range (0, step_pct] %"),
                ));
            }
            SplitPolicy::Optimal {
                step_pct: step,
                tol_pct: tol,
            }
        }
        PolicyKind::Fixed => {
            for key in ["step_pct", "tol_pct"] {
                let given = if key == "step_pct" {
                    s.step_pct
                } else {
                    s.tol_pct
                };
                if given.is_some() {
                    return Err(f.bad(sp, key, "only for policy = \"optimal\"".into()));
                }
            }
            let list = s.fixed_pct.clone().unwrap_or_default();
            let bad = |problem| f.bad(sp, "fixed_pct", problem);
            if list.is_empty() {
                return Err(bad("policy = \"fixed\" needs at least one split".into()));
            }
            if let Some(i) = list
                .iter()
                .position(|v| !(v.is_finite() && (0.0..=100.0).contains(v)))
            {
                return Err(f.bad_at(
                    sp,
                    "fixed_pct",
                    Some(i),
                    format!("value {} is outside the valid range [0, 100] %", list[i]),
                ));
            }
            let mut sorted = list.clone();
            sorted.sort_by(f64::total_cmp);
            if let Some(w) = sorted.windows(2).find(|w| (w[1] - w[0]).abs() < 1e-9) {
                return Err(bad(format!("value {} appears twice", w[0])));
            }
            SplitPolicy::Fixed(sorted)
        }
    };
    for (key, list) in [("vehicles", &params.vehicles), ("soils", &params.soils)] {
        if list.is_empty() {
            return Err(f.bad(None, key, "give at least one".into()));
        }
        // Reported at the second occurrence as written.
        if let Some(j) = (1..list.len()).find(|&j| list[..j].contains(&list[j])) {
            return Err(f.bad_at(None, key, Some(j), format!("`{}` appears twice", list[j])));
        }
    }
    let files = Resolver::new(path, "maps", data_dir);
    // The file of entry `entry` of the field `key` (or of the field itself).
    let file = |key: &str, entry: Option<usize>, folder: &str, stem: &str| {
        files
            .find(folder, stem)
            .map_err(|p| f.bad_at(None, key, entry, format!("no file {}", p.display())))
    };
    let mut vehicles = Vec::new();
    let mut vehicle_files = Vec::new();
    let dp = Some("distributions");
    if let Some(stem) = params
        .distributions
        .keys()
        .find(|k| !params.vehicles.contains(k))
    {
        return Err(f.bad(
            dp,
            stem,
            format!("`{stem}` is not one of the map's vehicles"),
        ));
    }
    for (index, v) in params.vehicles.iter().enumerate() {
        let (vf, chassis) = load_vehicle(&file("vehicles", Some(index), "vehicles", v)?)?;
        let n = chassis.axle_count();
        let listed = params.distributions.get(v);
        let distributions = match (n, listed) {
            (2, None) => Vec::new(),
            (2, Some(_)) => {
                return Err(f.bad(
                    dp,
                    v,
                    format!("`{v}` has two axles: its torque split comes from [splits]"),
                ));
            }
            (_, None) => {
                return Err(f.bad(
                    None,
                    "vehicles",
                    format!(
                        "`{v}` has {n} axles: list its torque distributions in [distributions] \
                         (`{v} = [[...], ...]`, {n} entries in % front to back, summing to \
                         100); [splits] is for two axles"
                    ),
                ));
            }
            (_, Some(list)) => {
                if list.is_empty() {
                    return Err(f.bad(dp, v, "give at least one distribution".into()));
                }
                let mut out: Vec<Distribution> = Vec::with_capacity(list.len());
                for (i, pct) in list.iter().enumerate() {
                    let d = Distribution::from_pct(pct, n).map_err(|e| {
                        f.bad_at(
                            dp,
                            v,
                            Some(i),
                            format!("distribution {} of {}: {e}", i + 1, list.len()),
                        )
                    })?;
                    if let Some(j) = out.iter().position(|o| {
                        o.shares()
                            .iter()
                            .zip(d.shares())
                            .all(|(a, b)| (a - b).abs() < 1e-11)
                    }) {
                        return Err(f.bad_at(
                            dp,
                            v,
                            Some(i),
                            format!("distributions {} and {} are the same", j + 1, i + 1),
                        ));
                    }
                    out.push(d);
                }
                out
            }
        };
        vehicles.push(MapVehicle {
            name: vf.name.clone(),
            chassis,
            distributions,
        });
        vehicle_files.push(vf);
    }
    let tire = registry.load_tire(&file("tire", None, "tires", &params.tire)?)?;
    // Wheels of neighbouring axles must not overlap on this tire.
    for v in &vehicles {
        if let Err(e) = vehicle::axles::check_spacing(v.chassis.axles(), tire.radius_m()) {
            return Err(f.bad(
                None,
                "tire",
                format!("vehicle `{}` on this tire: {e}", v.name),
            ));
        }
    }
    let soils = params
        .soils
        .iter()
        .enumerate()
        .map(|(i, s)| Ok(registry.load_soil(&file("soils", Some(i), "soils", s)?)?))
        .collect::<Result<Vec<_>, MapError>>()?;
    let per_vehicle: usize = vehicles
        .iter()
        .map(|v| match (&policy, v.distributions.len()) {
            (_, k) if k > 0 => k,
            (SplitPolicy::Fixed(s), _) => s.len(),
            (SplitPolicy::Optimal { .. }, _) => 1,
        })
        .sum();
    let n_groups = per_vehicle * soils.len() * inflations_kpa.len() * speeds_kmh.len();
    let n_points = n_groups.saturating_mul(grades_pct.len());
    // The manifest lists every point id: 2 million keep it near 20 MB.
    if n_points > 2_000_000 {
        return Err(f.bad(
            None,
            "grade_pct",
            format!("the map has {n_points} points: at most 2 000 000 (split it into maps)"),
        ));
    }
    let resolved = serde_json::json!({
        "tractive_version": env!("CARGO_PKG_VERSION"),
        "map": &params,
        "vehicles": vehicle_files.iter()
            .map(|v| serde_json::json!({"name": v.name, "params": v.params}))
            .collect::<Vec<_>>(),
        "tire": {"name": tire.name, "kind": tire.kind, "params": tire.params},
        "soils": soils.iter()
            .map(|s| serde_json::json!({"name": s.name, "kind": s.kind, "params": s.params}))
            .collect::<Vec<_>>(),
    });
    let hash = Sha256::digest(resolved.to_string().as_bytes());
    let parameters_sha256 = hash.iter().map(|b| format!("{b:02x}")).collect();
    Ok(MapFile {
        path: path.to_owned(),
        params,
        vehicle_files,
        spec: MapSpec {
            name,
            vehicles,
            tire,
            soils,
            grades_pct,
            speeds_kmh,
            inflations_kpa,
            policy,
        },
        parameters_sha256,
    })
}
