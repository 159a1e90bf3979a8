//! Bad layered-soil files give typed errors that name the table, the field, the value and
//! the line; typos and missing keys are rejected by the parser with the key's name.

use std::path::Path;

use layered_soil::{LayeredSoil, LayeredSoilError, LoadError, parse_soil};
use terrain::ParamError;

use crate::common::{soil, soil_path};

fn shipped_text() -> String {
    std::fs::read_to_string(soil_path()).unwrap()
}

/// The shipped file with the line starting with `key =` inside `[table]` replaced.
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
        ("hardpan", "depth_m", "depth_m = -0.01", "-0.01", "(0, 2] m"),
        (
            "hardpan",
            "sinkage_exponent",
            "sinkage_exponent = 3.0",
            "3",
            "(0, 2]",
        ),
        (
            "hardpan",
            "unit_weight_n_per_m3",
            "unit_weight_n_per_m3 = 0.0",
            "0",
            "(0, 1e5] N/m^3",
        ),
        (
            "soft",
            "friction_angle_deg",
            "friction_angle_deg = 95.0",
            "95",
            "[0, 90) deg",
        ),
        ("multi_pass", "k2", "k2 = 1.5", "1.5", "[0, 1)"),
    ];
    for (table, field, line, value, range) in cases {
        let text = edited(table, field, line);
        let err = parse_soil(Path::new("bad.toml"), &text).unwrap_err();
        let LoadError::OutOfRange {
            line: Some(at),
            table: t,
            error:
                ParamError::OutOfRange {
                    field: f,
                    value: v,
                    range: r,
                },
            ..
        } = &err
        else {
            panic!("{field}: unexpected error {err:?}");
        };
        assert_eq!((*t, *f, *r), (table, field, range));
        assert_eq!(*at, line_of(&text, line));
        assert!((v - value.parse::<f64>().unwrap()).abs() < 1e-12);
        assert_eq!(err.field(), Some(field));
        let msg = err.to_string();
        for part in ["bad.toml", table, field, value, range] {
            assert!(msg.contains(part), "`{part}` missing from: {msg}");
        }
    }
}

#[test]
fn non_finite_and_carrying_no_pressure_are_rejected() {
    let text = edited("hardpan", "depth_m", "depth_m = nan");
    let err = parse_soil(Path::new("bad.toml"), &text).unwrap_err();
    assert!(
        matches!(
            err,
            LoadError::OutOfRange {
                table: "hardpan",
                error: ParamError::NonFinite {
                    field: "depth_m",
                    ..
                },
                ..
            }
        ),
        "{err:?}"
    );
    // A hardpan with neither modulus carries no pressure.
    let mut p = soil().layered.inner().params().clone();
    p.hardpan.frictional_modulus = 0.0;
    p.hardpan.cohesive_modulus = 0.0;
    let err = LayeredSoil::try_from(p).unwrap_err();
    assert_eq!(
        (err.table(), err.field()),
        ("hardpan", "frictional_modulus")
    );
    assert!(matches!(
        err,
        LayeredSoilError::Hardpan(ParamError::OutOfRange { .. })
    ));
    assert!(err.to_string().contains("must carry pressure"), "{err}");
}

#[test]
fn unknown_and_missing_keys_are_parse_errors_naming_the_key() {
    let typo = edited("hardpan", "depth_m", "depth_mm = 20.0");
    let err = parse_soil(Path::new("typo.toml"), &typo).unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, LoadError::Parse { .. }), "{err:?}");
    assert!(
        msg.contains("typo.toml") && msg.contains("depth_mm"),
        "{msg}"
    );

    let missing = shipped_text().replace("[multi_pass]", "[ignored]");
    let err = parse_soil(Path::new("missing.toml"), &missing).unwrap_err();
    assert!(matches!(err, LoadError::Parse { .. }), "{err:?}");
    assert!(err.to_string().contains("ignored") || err.to_string().contains("multi_pass"));

    let err = layered_soil::load_soil(Path::new("/nonexistent/soil.toml")).unwrap_err();
    assert!(matches!(err, LoadError::Io { .. }), "{err:?}");
}
