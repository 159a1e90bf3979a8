//! Calibration files: the measured tests of a soil calibration, read into a
//! [`calibration::Problem`].
//!
//! ```toml
//! name = "cullinan_method_5"          # the soil file written is <name>.toml
//! law = "reece"                       # or "bekker"
//! unit_weight_n_per_m3 = 15088.0      # or density_kg_m3 (× g = 9.81)
//! sources = ["Kruger et al. (2023) ...", "..."]   # become the soil file's `# Source:` lines
//! # base_soil = "../soils/dry_sand.toml"           # start values and every non-free value
//! # free = ["sinkage_exponent", "frictional_modulus"]
//!
//! [fixed]                             # soil-file keys, with their units
//! cohesion_pa = 0.0
//!
//! [[plate]]
//! csv = "../measurements/cullinan/plate_sinkage/method_5_test_1.csv"  # sinkage_m, pressure_pa
//! shape = "circular"                  # b = radius; "rectangular": b = the smaller side
//! diameter_m = 0.1514
//! start_depth_m = 0.0
//!
//! [[shear]]
//! csv = "../measurements/cullinan/shear/method_5_sn93_test1.csv"  # displacement_m, shear_stress_pa
//! normal_stress_pa = 93000.0
//!
//! [[wheel]]
//! csv = "rig.csv"                     # slip and any of drawbar_pull_n, torque_nm, sinkage_m
//! tire = "../tires/p265_70r17.toml"
//! load_n = 7000.0
//! mode = "rigid"                      # the built-in pair's behaviour [default: rigid]
//! ```
//! Paths are relative to the calibration file.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use calibration::{
    BranchTolerance, CalibrationError, NaturalSoil, PlateLaw, PlateTest, Problem, ShearTest,
    SoilParam, WheelChannel, WheelTest,
};
use serde::Deserialize;
use tire::{TireChoice, TireModel};

use crate::engine::models::TireSpec;
use crate::engine::slip::{Tire, TireSize};
use crate::io::params::{ParamsError, line_of_key, parse_params, read_params_file};
use crate::io::registry::Registry;

/// Standard gravity [m/s²], for `density_kg_m3`.
const G: f64 = 9.81;

/// Why a calibration file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum CalibFileError {
    /// The TOML itself (syntax, unknown or missing keys, types).
    #[error(transparent)]
    Params(#[from] ParamsError),
    /// A value outside its range, or an inconsistent combination.
    #[error("{}{}: {message}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
    Invalid {
        /// The calibration file.
        path: PathBuf,
        /// 1-based line of the key, when found.
        line: Option<usize>,
        /// What is wrong, naming the field and its valid range.
        message: String,
    },
    /// A data file: unreadable, empty, wrong columns, a value that is not a number.
    #[error("{}{}: {message}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
    Csv {
        /// The CSV file.
        path: PathBuf,
        /// 1-based line, when the problem is on one.
        line: Option<usize>,
        /// What is wrong.
        message: String,
    },
    /// A test the calibration refuses (too few rows, bad geometry, non-finite values).
    #[error("{}: [[{table}]] #{index}: {source}", path.display())]
    Test {
        /// The calibration file.
        path: PathBuf,
        /// `plate`, `shear` or `wheel`.
        table: &'static str,
        /// 1-based position of the test in its table array.
        index: usize,
        /// The calibration's error.
        source: CalibrationError,
    },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    name: String,
    law: String,
    unit_weight_n_per_m3: Option<f64>,
    density_kg_m3: Option<f64>,
    #[serde(default)]
    sources: Vec<String>,
    base_soil: Option<PathBuf>,
    free: Option<Vec<String>>,
    #[serde(default)]
    fixed: toml::Table,
    branch: Option<RawBranch>,
    #[serde(default)]
    plate: Vec<RawPlate>,
    #[serde(default)]
    shear: Vec<RawShear>,
    #[serde(default)]
    wheel: Vec<RawWheel>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBranch {
    relative: f64,
    absolute_pa: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPlate {
    csv: PathBuf,
    shape: String,
    diameter_m: Option<f64>,
    width_m: Option<f64>,
    length_m: Option<f64>,
    #[serde(default)]
    start_depth_m: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawShear {
    csv: PathBuf,
    normal_stress_pa: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWheel {
    csv: PathBuf,
    tire: PathBuf,
    load_n: f64,
    mode: Option<TireChoice>,
}

/// A calibration file, read and checked.
#[derive(Debug, Clone)]
pub struct CalibFile {
    /// The file.
    pub path: PathBuf,
    /// The calibrated soil's name (its file stem).
    pub name: String,
    /// Citation lines for the soil file's header.
    pub sources: Vec<String>,
    /// The data files read, relative paths as written.
    pub data_files: Vec<PathBuf>,
    /// The fit problem.
    pub problem: Problem,
    /// The base soil's path, if any.
    pub base_soil: Option<PathBuf>,
}

/// A CSV of numeric columns: the header names and the values by column.
#[derive(Debug, Clone, PartialEq)]
pub struct Csv {
    /// Column names.
    pub header: Vec<String>,
    /// Values, one vector per column.
    pub columns: Vec<Vec<f64>>,
}

impl Csv {
    /// Reads a CSV of numbers with a header line.
    pub fn read(path: &Path) -> Result<Self, CalibFileError> {
        let err = |line: Option<usize>, message: String| CalibFileError::Csv {
            path: path.to_owned(),
            line,
            message,
        };
        let text =
            std::fs::read_to_string(path).map_err(|e| err(None, format!("cannot read: {e}")))?;
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, head) = lines
            .next()
            .ok_or_else(|| err(None, "empty file (no header)".into()))?;
        let header: Vec<String> = head.split(',').map(|h| h.trim().to_owned()).collect();
        let mut columns = vec![Vec::new(); header.len()];
        for (i, line) in lines {
            let cells: Vec<&str> = line.split(',').collect();
            if cells.len() != header.len() {
                return Err(err(
                    Some(i + 1),
                    format!("{} fields, the header has {}", cells.len(), header.len()),
                ));
            }
            for (col, cell) in columns.iter_mut().zip(&cells) {
                let v: f64 = cell
                    .trim()
                    .parse()
                    .map_err(|_| err(Some(i + 1), format!("`{}` is not a number", cell.trim())))?;
                col.push(v);
            }
        }
        if columns.first().is_none_or(Vec::is_empty) {
            return Err(err(None, "no data rows".into()));
        }
        Ok(Self { header, columns })
    }

    /// The column named `name`.
    pub fn column(&self, path: &Path, name: &str) -> Result<&[f64], CalibFileError> {
        self.header
            .iter()
            .position(|h| h == name)
            .map(|i| self.columns[i].as_slice())
            .ok_or_else(|| CalibFileError::Csv {
                path: path.to_owned(),
                line: Some(1),
                message: format!(
                    "no column `{name}` (the header has {})",
                    self.header.join(", ")
                ),
            })
    }
}

/// The soil-file key of a parameter under a law, and the factor from the file's unit to SI.
fn file_key(q: SoilParam, law: PlateLaw) -> (&'static str, f64) {
    match (q, law) {
        (SoilParam::SinkageExponent, _) => ("sinkage_exponent", 1.0),
        (SoilParam::CohesiveModulus, PlateLaw::Bekker) => ("cohesive_modulus_kn", 1e3),
        (SoilParam::FrictionalModulus, PlateLaw::Bekker) => ("frictional_modulus_kn", 1e3),
        (SoilParam::CohesiveModulus, PlateLaw::Reece) => ("cohesive_modulus", 1.0),
        (SoilParam::FrictionalModulus, PlateLaw::Reece) => ("frictional_modulus", 1.0),
        (SoilParam::Cohesion, _) => ("cohesion_pa", 1.0),
        (SoilParam::FrictionAngle, _) => ("friction_angle_deg", std::f64::consts::PI / 180.0),
        (SoilParam::ShearModulus, _) => ("shear_modulus_m", 1.0),
    }
}

/// Reads and checks a calibration file; `registry` loads its tires and base soil.
pub fn load_calibration(registry: &Registry, path: &Path) -> Result<CalibFile, CalibFileError> {
    let text = read_params_file(path)?;
    let raw: RawFile = parse_params(path, &text)?;
    let invalid = |table: Option<&str>, key: &str, message: String| CalibFileError::Invalid {
        path: path.to_owned(),
        line: line_of_key(&text, table, key),
        message,
    };
    let dir = path.parent().unwrap_or(Path::new("."));
    let law = match raw.law.as_str() {
        "bekker" => PlateLaw::Bekker,
        "reece" => PlateLaw::Reece,
        other => {
            return Err(invalid(
                None,
                "law",
                format!("law `{other}`: expected `bekker` or `reece`"),
            ));
        }
    };
    if raw.name.is_empty() || raw.name.contains(['/', '\\']) || raw.name.starts_with('.') {
        return Err(invalid(
            None,
            "name",
            format!("name `{}` cannot name a file", raw.name),
        ));
    }
    // Base soil.
    let base = match &raw.base_soil {
        None => None,
        Some(rel) => {
            let soil = registry.load_soil(&dir.join(rel))?;
            let deg = std::f64::consts::PI / 180.0;
            let nat = match (soil.bekker_reece(), soil.bekker()) {
                (Some(p), _) if law == PlateLaw::Reece => NaturalSoil {
                    law,
                    n: p.sinkage_exponent,
                    kc: p.cohesive_modulus,
                    kphi: p.frictional_modulus,
                    c: p.cohesion_pa,
                    phi: p.friction_angle_deg * deg,
                    k: p.shear_modulus_m,
                    gamma: p.unit_weight_n_per_m3,
                    n1: p.slip_sinkage_n1,
                },
                (_, Some(p)) if law == PlateLaw::Bekker => NaturalSoil {
                    law,
                    n: p.sinkage_exponent,
                    kc: p.cohesive_modulus_kn * 1e3,
                    kphi: p.frictional_modulus_kn * 1e3,
                    c: p.cohesion_kpa * 1e3,
                    phi: p.friction_angle_deg * deg,
                    k: p.shear_modulus_m,
                    gamma: p.unit_weight_n_per_m3,
                    n1: 0.0,
                },
                _ => {
                    return Err(invalid(
                        None,
                        "base_soil",
                        format!(
                            "base soil {} is a `{}` soil; law `{}` needs a `{}` one",
                            rel.display(),
                            soil.kind,
                            law.as_str(),
                            if law == PlateLaw::Reece {
                                "bekker_reece"
                            } else {
                                "bekker"
                            }
                        ),
                    ));
                }
            };
            Some(nat)
        }
    };
    let unit_weight = match (raw.unit_weight_n_per_m3, raw.density_kg_m3, base) {
        (Some(g), None, _) => g,
        (None, Some(d), _) => d * G,
        (None, None, Some(b)) => b.gamma,
        (Some(_), Some(_), _) => {
            return Err(invalid(
                None,
                "density_kg_m3",
                "give unit_weight_n_per_m3 or density_kg_m3, not both".into(),
            ));
        }
        (None, None, None) => {
            return Err(invalid(
                None,
                "name",
                "missing unit_weight_n_per_m3 (or density_kg_m3, or a base soil)".into(),
            ));
        }
    };
    if !(unit_weight > 0.0 && unit_weight <= 1e5) {
        return Err(invalid(
            None,
            "unit_weight_n_per_m3",
            format!("unit weight {unit_weight} N/m^3 outside (0, 1e5]"),
        ));
    }
    // Fixed parameters, by their soil-file keys.
    let mut fixed = Vec::new();
    for (key, value) in &raw.fixed {
        let q = SoilParam::ALL
            .into_iter()
            .find(|&q| file_key(q, law).0 == key)
            .ok_or_else(|| {
                let keys: Vec<&str> = SoilParam::ALL.iter().map(|&q| file_key(q, law).0).collect();
                invalid(
                    Some("fixed"),
                    key,
                    format!(
                        "[fixed] unknown key `{key}` for law `{}`: expected one of {}",
                        law.as_str(),
                        keys.join(", ")
                    ),
                )
            })?;
        let v = value
            .as_float()
            .or_else(|| value.as_integer().map(|i| i as f64))
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                invalid(
                    Some("fixed"),
                    key,
                    format!("[fixed] {key} must be a number"),
                )
            })?;
        fixed.push((q, v * file_key(q, law).1));
    }
    let free = match &raw.free {
        None => None,
        Some(names) => Some(
            names
                .iter()
                .map(|n| {
                    SoilParam::ALL
                        .into_iter()
                        .find(|q| q.name() == n)
                        .ok_or_else(|| {
                            let known: Vec<&str> =
                                SoilParam::ALL.iter().map(|q| q.name()).collect();
                            invalid(
                                None,
                                "free",
                                format!(
                                    "free: unknown parameter `{n}` (one of {})",
                                    known.join(", ")
                                ),
                            )
                        })
                })
                .collect::<Result<Vec<_>, _>>()?,
        ),
    };
    let tol = match raw.branch {
        None => BranchTolerance::default(),
        Some(b) => {
            if !(b.relative >= 0.0 && b.absolute_pa >= 0.0) {
                return Err(invalid(
                    Some("branch"),
                    "relative",
                    "[branch] relative and absolute_pa must be ≥ 0".into(),
                ));
            }
            BranchTolerance {
                relative: b.relative,
                absolute_pa: b.absolute_pa,
            }
        }
    };
    let test_err = |table: &'static str, index: usize| {
        move |source: CalibrationError| CalibFileError::Test {
            path: path.to_owned(),
            table,
            index: index + 1,
            source,
        }
    };
    let name_of = |csv: &Path| {
        csv.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    let mut data_files = Vec::new();
    let mut plates = Vec::new();
    for (i, t) in raw.plate.iter().enumerate() {
        let width = match (t.shape.as_str(), t.diameter_m, t.width_m, t.length_m) {
            ("circular", Some(d), None, None) => d / 2.0,
            ("rectangular", None, Some(w), Some(l)) => w.min(l),
            ("circular", ..) => {
                return Err(invalid(
                    Some("plate"),
                    "shape",
                    format!(
                        "[[plate]] #{}: a circular plate needs diameter_m (only)",
                        i + 1
                    ),
                ));
            }
            ("rectangular", ..) => {
                return Err(invalid(
                    Some("plate"),
                    "shape",
                    format!(
                        "[[plate]] #{}: a rectangular plate needs width_m and length_m",
                        i + 1
                    ),
                ));
            }
            (other, ..) => {
                return Err(invalid(
                    Some("plate"),
                    "shape",
                    format!(
                        "[[plate]] #{}: shape `{other}`: expected `circular` or `rectangular`",
                        i + 1
                    ),
                ));
            }
        };
        let csv_path = dir.join(&t.csv);
        let csv = Csv::read(&csv_path)?;
        let z = csv.column(&csv_path, "sinkage_m")?;
        let p = csv.column(&csv_path, "pressure_pa")?;
        plates.push(
            PlateTest::new(&name_of(&t.csv), width, t.start_depth_m, z, p, tol)
                .map_err(test_err("plate", i))?,
        );
        data_files.push(t.csv.clone());
    }
    let mut shears = Vec::new();
    for (i, t) in raw.shear.iter().enumerate() {
        let csv_path = dir.join(&t.csv);
        let csv = Csv::read(&csv_path)?;
        let j = csv.column(&csv_path, "displacement_m")?;
        let s = csv.column(&csv_path, "shear_stress_pa")?;
        shears.push(
            ShearTest::new(&name_of(&t.csv), t.normal_stress_pa, j, s)
                .map_err(test_err("shear", i))?,
        );
        data_files.push(t.csv.clone());
    }
    let mut wheels = Vec::new();
    for (i, t) in raw.wheel.iter().enumerate() {
        let tire_file = registry.load_tire(&dir.join(&t.tire))?;
        let model: Arc<dyn TireModel> = match &tire_file.model {
            TireSpec::Pair(params) => Tire::build(
                t.mode.unwrap_or(TireChoice::Rigid),
                params,
                TireSize::of(params),
            )
            .map_err(|e| invalid(Some("wheel"), "tire", format!("[[wheel]] #{}: {e}", i + 1)))?
            .into_shared(),
            TireSpec::Model(m) => Arc::clone(m),
        };
        let csv_path = dir.join(&t.csv);
        let csv = Csv::read(&csv_path)?;
        let slip = csv.column(&csv_path, "slip")?.to_vec();
        let channels: Vec<(WheelChannel, Vec<f64>)> = [
            WheelChannel::DrawbarPull,
            WheelChannel::Torque,
            WheelChannel::Sinkage,
        ]
        .into_iter()
        .filter_map(|ch| {
            csv.column(&csv_path, ch.name())
                .ok()
                .map(|v| (ch, v.to_vec()))
        })
        .collect();
        wheels.push(
            WheelTest::new(&name_of(&t.csv), model, t.load_n, slip, channels)
                .map_err(test_err("wheel", i))?,
        );
        data_files.push(t.csv.clone());
    }
    if plates.is_empty() && shears.is_empty() && wheels.is_empty() {
        return Err(invalid(
            None,
            "name",
            "no [[plate]], [[shear]] or [[wheel]] test".into(),
        ));
    }
    Ok(CalibFile {
        path: path.to_owned(),
        name: raw.name,
        sources: raw.sources,
        data_files,
        problem: Problem {
            law,
            plates,
            shears,
            wheels,
            fixed,
            base,
            free,
            unit_weight_n_per_m3: unit_weight,
        },
        base_soil: raw.base_soil,
    })
}
