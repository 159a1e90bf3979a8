//! Bad layered-soil files: every error is the registry's typed error, naming the file, the
//! table (`layered.hardpan`, `layered.soft`, `multi_pass`), the field, the value, the valid
//! range and the line — the same errors, through the same loader, as every command gets.

use std::path::Path;

use experiments::params::ParamsError;
use layered_soil::{LayeredSoil, registry};
use terrain::ParamError;

use crate::common::{soil, soil_path};

fn shipped_text() -> String {
    std::fs::read_to_string(soil_path()).unwrap()
}

/// The shipped text with the line `key = ...` of `[table]` replaced by `new_line`.
fn edited(table: &str, key: &str, new_line: &str) -> String {
    let mut in_table = false;
    let mut replaced = false;
    let lines: Vec<String> = shipped_text()
        .lines()
        .map(|l| {
            if l.starts_with('[') {
                in_table = l.starts_with(&format!("[{table}]"));
            }
            if in_table && !replaced && l.starts_with(&format!("{key} =")) {
                replaced = true;
                new_line.to_owned()
            } else {
                l.to_owned()
            }
        })
        .collect();
    assert!(replaced, "no `{key}` in [{table}]");
    lines.join("\n")
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.starts_with(needle)).unwrap() + 1
}

#[test]
fn out_of_range_values_name_table_field_value_range_and_line() {
    let cases = [
        (
            "layered.hardpan",
            "depth_m",
            "depth_m = -0.01",
            "-0.01",
            "(0, 2] m",
        ),
        (
            "layered.hardpan",
            "sinkage_exponent",
            "sinkage_exponent = 3.0",
            "3",
            "(0, 2]",
        ),
        (
            "layered.hardpan",
            "unit_weight_n_per_m3",
            "unit_weight_n_per_m3 = 0.0",
            "0",
            "(0, 1e5] N/m^3",
        ),
        (
            "layered.soft",
            "friction_angle_deg",
            "friction_angle_deg = 95.0",
            "95",
            "[0, 90) deg",
        ),
        ("multi_pass", "k2", "k2 = 1.5", "1.5", "[0, 1)"),
    ];
    for (table, field, line, value, range) in cases {
        let text = edited(table, field, line);
        let err = registry()
            .parse_soil(Path::new("bad.toml"), &text)
            .unwrap_err();
        let ParamsError::OutOfRange {
            line: Some(at),
            table: t,
            source: ParamError::OutOfRange {
                value: v, range: r, ..
            },
            ..
        } = &err
        else {
            panic!("{field}: unexpected error {err:?}");
        };
        assert_eq!((t.as_str(), *r), (table, range));
        assert_eq!(*at, line_of(&text, line), "{field}");
        assert!((v - value.parse::<f64>().unwrap()).abs() < 1e-12);
        let msg = err.to_string();
        for part in ["bad.toml", table, field, value, range] {
            assert!(msg.contains(part), "`{part}` missing from: {msg}");
        }
    }
}

#[test]
fn non_finite_and_carrying_no_pressure_are_rejected() {
    let text = edited("layered.hardpan", "depth_m", "depth_m = nan");
    let err = registry()
        .parse_soil(Path::new("bad.toml"), &text)
        .unwrap_err();
    assert!(
        matches!(
            &err,
            ParamsError::OutOfRange {
                source: ParamError::NonFinite {
                    field: "hardpan.depth_m",
                    ..
                },
                ..
            }
        ),
        "{err:?}"
    );
    let mut p = soil().params;
    p.hardpan.frictional_modulus = 0.0;
    p.hardpan.cohesive_modulus = 0.0;
    let err = LayeredSoil::try_from(p).unwrap_err();
    assert!(
        matches!(
            err,
            ParamError::OutOfRange {
                field: "hardpan.frictional_modulus",
                ..
            }
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("must carry pressure"), "{err}");
}

#[test]
fn unknown_and_missing_keys_and_kinds_are_typed_errors() {
    let typo = edited("layered.hardpan", "depth_m", "depth_mm = 20.0");
    let err = registry()
        .parse_soil(Path::new("typo.toml"), &typo)
        .unwrap_err();
    assert!(matches!(err, ParamsError::UnknownKey { .. }), "{err:?}");
    let msg = err.to_string();
    assert!(
        msg.contains("typo.toml") && msg.contains("depth_mm"),
        "{msg}"
    );

    // Without this crate's registration the kind is unknown, and the error lists the kinds.
    let err = experiments::registry::Registry::builtin()
        .parse_soil(Path::new("plain.toml"), &shipped_text())
        .unwrap_err();
    assert!(matches!(err, ParamsError::UnknownKind { .. }), "{err:?}");
    assert!(err.to_string().contains("`[bekker_reece]`"), "{err}");

    let err = registry()
        .load_soil(Path::new("/nonexistent/soil.toml"))
        .unwrap_err();
    assert!(matches!(err, ParamsError::Io { .. }), "{err:?}");
}
