//! Bad parameter files: every error names the file, the field and the reason, with the line,
//! and the kinds (missing file, unknown key, missing key, invalid value, out of range) are
//! distinct variants.

use std::path::{Path, PathBuf};

use experiments::params::{ParamsError, load_soil, load_tire};

use crate::common::{TempDir, data_dir};

fn nominal(rel: &str) -> String {
    std::fs::read_to_string(data_dir().join(rel)).expect("nominal file")
}

/// Writes `text` as `<dir>/<name>` and returns the path.
fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write case file");
    p
}

/// Replaces the first line starting with `key =` (after indentation) by `line`.
fn set(text: &str, key: &str, line: &str) -> String {
    let mut done = false;
    text.lines()
        .map(|l| {
            if !done && l.trim_start().starts_with(&format!("{key} ")) {
                done = true;
                line.to_owned()
            } else {
                l.to_owned()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn remove(text: &str, key: &str) -> String {
    text.lines()
        .filter(|l| !l.trim_start().starts_with(&format!("{key} ")))
        .collect::<Vec<_>>()
        .join("\n")
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Io,
    Unknown,
    Missing,
    Invalid,
    Range,
}

fn kind(e: &ParamsError) -> Kind {
    match e {
        ParamsError::Io { .. } => Kind::Io,
        ParamsError::UnknownKey { .. } => Kind::Unknown,
        ParamsError::MissingKey { .. } => Kind::Missing,
        ParamsError::Invalid { .. } => Kind::Invalid,
        ParamsError::OutOfRange { .. } => Kind::Range,
        ParamsError::BadName { .. } => Kind::Invalid,
        ParamsError::UnknownKind { .. } | ParamsError::UnknownTireKind { .. } => Kind::Unknown,
        ParamsError::NoModel { .. } | ParamsError::SeveralModels { .. } => Kind::Missing,
    }
}

#[test]
fn nominal_files_load() {
    for stem in ["dry_sand", "dry_sand_kphi_g", "moist_loam"] {
        let soil = load_soil(&data_dir().join(format!("soils/{stem}.toml"))).expect("loads");
        assert_eq!(soil.name, stem);
    }
    let tire = load_tire(&data_dir().join("tires/p265_70r17.toml")).expect("loads");
    assert_eq!(tire.name, "p265_70r17");
}

#[test]
fn bad_soil_and_tire_files_give_specific_errors() {
    let dir = TempDir::new("params");
    let soil = nominal("soils/dry_sand.toml");
    let tire = nominal("tires/p265_70r17.toml");
    // (case, soil file? , text, kind, words the message must contain)
    let cases: Vec<(&str, bool, String, Kind, Vec<&str>)> = vec![
        (
            "negative_cohesion",
            true,
            set(&soil, "cohesion_pa", "cohesion_pa = -5.0"),
            Kind::Range,
            vec!["cohesion_pa", "-5", "[0, 1e6] Pa"],
        ),
        (
            "phi_90",
            true,
            set(&soil, "friction_angle_deg", "friction_angle_deg = 90.0"),
            Kind::Range,
            vec!["friction_angle_deg", "90", "[0, 90) deg"],
        ),
        (
            "n_zero",
            true,
            set(&soil, "sinkage_exponent", "sinkage_exponent = 0.0"),
            Kind::Range,
            vec!["sinkage_exponent", "(0, 2]"],
        ),
        (
            "n0_negative",
            true,
            set(&soil, "slip_sinkage_n0", "slip_sinkage_n0 = -0.8"),
            Kind::Range,
            vec!["slip_sinkage_n0", "-0.8"],
        ),
        (
            "kx_zero",
            true,
            set(&soil, "shear_modulus_m", "shear_modulus_m = 0.0"),
            Kind::Range,
            vec!["shear_modulus_m", "(0, 1] m"],
        ),
        (
            "gamma_nan",
            true,
            set(&soil, "unit_weight_n_per_m3", "unit_weight_n_per_m3 = nan"),
            Kind::Range,
            vec!["unit_weight_n_per_m3", "not finite"],
        ),
        (
            "k1_zero",
            true,
            set(&soil, "k1", "k1 = 0.0"),
            Kind::Range,
            vec!["multi_pass", "k1"],
        ),
        (
            "unknown_key_in_table",
            true,
            soil.replace("[multi_pass]", "[multi_pass]\nk4 = 1.0"),
            Kind::Unknown,
            vec!["k4", "unknown"],
        ),
        (
            "unknown_top_level_key",
            true,
            format!("colour = \"red\"\n{soil}"),
            Kind::Unknown,
            vec!["colour"],
        ),
        (
            "missing_cohesion",
            true,
            remove(&soil, "cohesion_pa"),
            Kind::Missing,
            vec!["cohesion_pa", "missing"],
        ),
        (
            "missing_tire_mode",
            true,
            remove(&soil, "tire_mode"),
            Kind::Missing,
            vec!["tire_mode"],
        ),
        (
            "bad_tire_mode",
            true,
            set(&soil, "tire_mode", "tire_mode = \"hovercraft\""),
            Kind::Invalid,
            vec!["hovercraft"],
        ),
        (
            "string_for_number",
            true,
            set(&soil, "cohesion_pa", "cohesion_pa = \"1150\""),
            Kind::Invalid,
            vec!["cohesion_pa"],
        ),
        (
            "not_toml",
            true,
            "tire_mode = = rigid".to_owned(),
            Kind::Invalid,
            vec![":1"],
        ),
        (
            "tire_zero_radius",
            false,
            set(&tire, "radius_m", "radius_m = 0.0"),
            Kind::Range,
            vec!["radius_m", "(0, 5] m"],
        ),
        (
            "tire_negative_width",
            false,
            set(&tire, "width_m", "width_m = -0.265"),
            Kind::Range,
            vec!["width_m", "-0.265"],
        ),
        (
            "tire_c0_one",
            false,
            set(&tire, "theta_m_c0", "theta_m_c0 = 1.0"),
            Kind::Range,
            vec!["theta_m_c0", "(0, 1)"],
        ),
        (
            "tire_unknown_key",
            false,
            tire.replace("[rigid]", "[rigid]\nrebound = 0.1"),
            Kind::Unknown,
            vec!["rebound"],
        ),
        (
            "tire_missing_rigid_table",
            false,
            tire.replace("[rigid]", "[ignored]"),
            Kind::Unknown,
            vec!["ignored"],
        ),
    ];
    assert!(cases.len() >= 15);
    for (name, is_soil, text, want, words) in cases {
        let path = write(dir.path(), &format!("{name}.toml"), &text);
        let err = if is_soil {
            load_soil(&path).map(|_| ()).expect_err(name)
        } else {
            load_tire(&path).map(|_| ()).expect_err(name)
        };
        let msg = err.to_string();
        assert_eq!(kind(&err), want, "{name}: {msg}");
        assert_eq!(err.path(), path.as_path(), "{name}");
        assert!(msg.contains(&path.display().to_string()), "{name}: {msg}");
        for w in words {
            assert!(msg.contains(w), "{name}: `{w}` not in: {msg}");
        }
        if want != Kind::Io {
            assert!(err.line().is_some(), "{name}: no line in {msg}");
        }
    }
}

#[test]
fn out_of_range_errors_point_at_the_line_of_the_field() {
    let dir = TempDir::new("params-line");
    let soil = nominal("soils/dry_sand.toml");
    let text = set(&soil, "friction_angle_deg", "friction_angle_deg = 95.0");
    let line = text
        .lines()
        .position(|l| l.starts_with("friction_angle_deg"))
        .map(|i| i + 1);
    let err = load_soil(&write(dir.path(), "phi.toml", &text)).expect_err("phi 95");
    assert_eq!(err.line(), line);
}

#[test]
fn missing_file_is_an_io_error_naming_the_path() {
    let path = data_dir().join("soils/no_such_soil.toml");
    let err = load_soil(&path).expect_err("missing");
    assert_eq!(kind(&err), Kind::Io);
    assert!(err.to_string().contains("no_such_soil.toml"));
}

/// The `[bekker_reece]` table of the dry sand written as an inline table over several lines
/// (TOML 1.1), with `cohesion_pa` replaced by `line`; and the line of `cohesion_pa` in it.
fn inline_soil(line: &str) -> (String, usize) {
    let soil = nominal("soils/dry_sand.toml");
    let (before, rest) = soil.split_once("[bekker_reece]\n").expect("model table");
    let (table, after) = rest.split_once("\n[multi_pass]").expect("multi_pass table");
    let mut text = format!("{before}bekker_reece = {{\n");
    let mut at = 0;
    for l in table.lines().filter(|l| !l.trim().is_empty()) {
        let kv = l.split_once('#').map_or(l, |(kv, _)| kv).trim();
        let kv = if kv.starts_with("cohesion_pa ") {
            at = text.lines().count() + 1;
            line
        } else {
            kv
        };
        text.push_str(&format!("  {kv},\n"));
    }
    text.push_str(&format!("}}\n\n[multi_pass]{after}"));
    (text, at)
}

/// An inline model table (`bekker_reece = { … }`) and dotted keys (`bekker_reece.key = …`)
/// are read like a `[bekker_reece]` table, and a value out of range in them is reported at
/// the line of its field. (The text scanners that located fields before the toml crate's
/// spans refused both forms.)
#[test]
fn inline_and_dotted_model_tables_report_the_line_of_the_field() {
    let dir = TempDir::new("params-inline");
    let (text, line) = inline_soil("cohesion_pa = -5.0");
    assert!(line > 0);
    let err = load_soil(&write(dir.path(), "inline.toml", &text)).expect_err("c < 0");
    assert_eq!(kind(&err), Kind::Range, "{err}");
    assert_eq!(err.line(), Some(line), "{err}");
    let msg = err.to_string();
    assert!(
        msg.contains(&format!("inline.toml:{line}: [bekker_reece]")),
        "{msg}"
    );
    assert!(
        msg.contains("cohesion_pa") && msg.contains("[0, 1e6] Pa"),
        "{msg}"
    );
    // The same soil, valid, loads as the table form does.
    let (valid, _) = inline_soil("cohesion_pa = 1150.0");
    let inline = load_soil(&write(dir.path(), "dry_sand.toml", &valid)).expect("inline loads");
    let table = load_soil(&data_dir().join("soils/dry_sand.toml")).expect("shipped");
    assert_eq!(inline.params, table.params);
    // A missing key is reported at the inline table's first line.
    let (without, _) = inline_soil("cohesion_pa = 1150.0");
    let without = without.replace("  cohesion_pa = 1150.0,\n", "");
    let open = without
        .lines()
        .position(|l| l.starts_with("bekker_reece = {"))
        .map(|i| i + 1);
    let err = load_soil(&write(dir.path(), "missing.toml", &without)).expect_err("no c");
    assert_eq!(kind(&err), Kind::Missing, "{err}");
    assert_eq!(err.line(), open, "{err}");
    assert!(err.to_string().contains("cohesion_pa"), "{err}");
    // Dotted keys.
    let soil = nominal("soils/dry_sand.toml");
    let dotted = soil
        .replace("[bekker_reece]\n", "")
        .lines()
        .map(|l| {
            let plain = !l.starts_with('#') && !l.starts_with("tire_mode") && l.contains(" = ");
            if plain && !l.starts_with('[') && !soil_is_multi_pass(&soil, l) {
                format!("bekker_reece.{l}")
            } else {
                l.to_owned()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let dotted = set(
        &dotted,
        "bekker_reece.friction_angle_deg",
        "bekker_reece.friction_angle_deg = 95.0",
    );
    let line = dotted
        .lines()
        .position(|l| l.starts_with("bekker_reece.friction_angle_deg"))
        .map(|i| i + 1);
    let err = load_soil(&write(dir.path(), "dotted.toml", &dotted)).expect_err("phi 95");
    assert_eq!(kind(&err), Kind::Range, "{err}");
    assert_eq!(err.line(), line, "{err}");
}

/// Whether `line` of the soil text belongs to its `[multi_pass]` table.
fn soil_is_multi_pass(soil: &str, line: &str) -> bool {
    soil.split_once("[multi_pass]")
        .is_some_and(|(_, table)| table.lines().any(|l| l == line))
}

/// The tire pair's `[flexible]` table written inline: a value out of range in it is
/// reported at its line (the old scanner found no `[flexible]` header and gave no line).
#[test]
fn an_inline_flexible_table_reports_the_line_of_the_field() {
    let dir = TempDir::new("params-inline-tire");
    let tire = nominal("tires/p265_70r17.toml");
    let (before, table) = tire.split_once("[flexible]\n").expect("flexible table");
    let fields: Vec<String> = table
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            if l.starts_with("beta ") {
                "beta = 0.0".to_owned()
            } else {
                l.to_owned()
            }
        })
        .collect();
    // A key of the top level: before the `[rigid]` header.
    let inline = format!("flexible = {{\n  {}\n}}\n\n[rigid]", fields.join(",\n  "));
    let text = before.replacen("[rigid]", &inline, 1);
    let line = text
        .lines()
        .position(|l| l.trim_start().starts_with("beta = 0.0"))
        .map(|i| i + 1);
    let err = load_tire(&write(dir.path(), "inline_tire.toml", &text)).expect_err("beta 0");
    assert_eq!(kind(&err), Kind::Range, "{err}");
    assert_eq!(err.line(), line, "{err}");
    let msg = err.to_string();
    assert!(
        msg.contains("[flexible]") && msg.contains("beta") && msg.contains("(0, 100]"),
        "{msg}"
    );
}
