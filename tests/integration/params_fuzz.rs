//! Parameter-file loading never panics: arbitrary bytes and structured mutations of
//! the shipped soil and tire files, and of the user crates' `[layered]` soil and
//! `plate_wheel` tire files through their registries, either load or give a `ParamsError`
//! naming the file.

use std::path::Path;

use experiments::params::{parse_soil, parse_tire};
use proptest::prelude::*;

use crate::common::data_dir;

fn shipped(rel: &str) -> String {
    std::fs::read_to_string(data_dir().join(rel)).expect("shipped file")
}

/// One structured edit of a TOML text, by line.
#[derive(Debug, Clone)]
enum Mutation {
    DeleteLine(usize),
    DuplicateLine(usize),
    /// Replace the value of the key on a line with another literal.
    ReplaceValue(usize, String),
    /// Rename the key on a line.
    RenameKey(usize, String),
    Truncate(usize),
    Insert(usize, String),
}

fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<f64>().prop_map(|v| format!("{v:?}")),
        (-1e6..1e6f64).prop_map(|v| format!("{v}")),
        Just("nan".to_owned()),
        Just("inf".to_owned()),
        Just("-inf".to_owned()),
        Just("\"text\"".to_owned()),
        Just("[1, 2]".to_owned()),
        Just("{ a = 1 }".to_owned()),
        Just("true".to_owned()),
        Just(String::new()),
        any::<i64>().prop_map(|v| v.to_string()),
        "[a-z_ =\\[\\]\"#.0-9-]{0,12}",
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (0..60usize).prop_map(Mutation::DeleteLine),
        (0..60usize).prop_map(Mutation::DuplicateLine),
        (0..60usize, value()).prop_map(|(l, v)| Mutation::ReplaceValue(l, v)),
        (0..60usize, "[a-z_]{1,12}").prop_map(|(l, k)| Mutation::RenameKey(l, k)),
        (0..3000usize).prop_map(Mutation::Truncate),
        (0..60usize, "[ -~]{0,30}").prop_map(|(l, t)| Mutation::Insert(l, t)),
    ]
}

fn apply(text: &str, m: &Mutation) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let n = lines.len().max(1);
    match m {
        Mutation::DeleteLine(l) => {
            if !lines.is_empty() {
                lines.remove(l % n);
            }
        }
        Mutation::DuplicateLine(l) => {
            if !lines.is_empty() {
                let line = lines[l % n].clone();
                lines.insert(l % n, line);
            }
        }
        Mutation::ReplaceValue(l, v) => {
            if let Some(line) = lines.get_mut(l % n)
                && let Some((k, _)) = line.split_once('=')
            {
                *line = format!("{k}= {v}");
            }
        }
        Mutation::RenameKey(l, k) => {
            if let Some(line) = lines.get_mut(l % n)
                && let Some((_, v)) = line.split_once('=')
            {
                *line = format!("{k} ={v}");
            }
        }
        Mutation::Truncate(at) => {
            let mut s = lines.join("\n");
            let mut cut = (*at).min(s.len());
            while !s.is_char_boundary(cut) {
                cut -= 1;
            }
            s.truncate(cut);
            return s;
        }
        Mutation::Insert(l, t) => lines.insert(l % n, t.clone()),
    }
    lines.join("\n")
}

fn check_soil(text: &str) -> Result<(), TestCaseError> {
    let path = Path::new("/nowhere/fuzzed_soil.toml");
    if let Err(e) = parse_soil(path, text) {
        prop_assert!(e.to_string().contains("fuzzed_soil.toml"), "{e}");
    }
    Ok(())
}

fn check_tire(text: &str) -> Result<(), TestCaseError> {
    let path = Path::new("/nowhere/fuzzed_tire.toml");
    if let Err(e) = parse_tire(path, text) {
        prop_assert!(e.to_string().contains("fuzzed_tire.toml"), "{e}");
    }
    Ok(())
}

/// A file of a user crate (`examples/<krate>/data/<rel>`).
fn example_file(krate: &str, rel: &str) -> String {
    std::fs::read_to_string(
        data_dir()
            .join("../examples")
            .join(krate)
            .join("data")
            .join(rel),
    )
    .expect("example file")
}

/// The user kinds' parsing (`[kind]` tables masked with their lines, the `kind` key, the
/// stray-key checks) through the user crates' registries.
fn check_user_kinds(soil: &str, tire: &str) -> Result<(), TestCaseError> {
    let soil_path = Path::new("/nowhere/fuzzed_user_soil.toml");
    if let Err(e) = layered_soil::registry().parse_soil(soil_path, soil) {
        prop_assert!(e.to_string().contains("fuzzed_user_soil.toml"), "{e}");
    }
    let tire_path = Path::new("/nowhere/fuzzed_user_tire.toml");
    if let Err(e) = plate_wheel::registry().parse_tire(tire_path, tire) {
        prop_assert!(e.to_string().contains("fuzzed_user_tire.toml"), "{e}");
    }
    Ok(())
}

// Fixed seeds (`fuzzkit`): the same cases on every run; `cargo xtask fuzz` explores afresh.
proptest! {
    #![proptest_config(fuzzkit::config("params_soil_files", 20_000))]

    #[test]
    fn mutated_soil_files_never_panic(ms in prop::collection::vec(mutation(), 1..4), which in 0..3usize) {
        let file = ["soils/dry_sand.toml", "soils/moist_loam.toml", "soils/dry_sand_kphi_g.toml"][which];
        let text = ms.iter().fold(shipped(file), |t, m| apply(&t, m));
        check_soil(&text)?;
    }
}

proptest! {
    #![proptest_config(fuzzkit::config("params_tire_files", 20_000))]

    #[test]
    fn mutated_tire_files_never_panic(ms in prop::collection::vec(mutation(), 1..4)) {
        let text = ms.iter().fold(shipped("tires/p265_70r17.toml"), |t, m| apply(&t, m));
        check_tire(&text)?;
    }
}

proptest! {
    #![proptest_config(fuzzkit::config("params_user_kinds", 20_000))]

    #[test]
    fn mutated_user_kind_files_never_panic(ms in prop::collection::vec(mutation(), 1..4)) {
        let soil = ms.iter().fold(example_file("layered-soil", "soils/sand_over_hardpan.toml"), |t, m| apply(&t, m));
        let tire = ms.iter().fold(example_file("plate-wheel", "tires/plate_p265.toml"), |t, m| apply(&t, m));
        check_user_kinds(&soil, &tire)?;
    }
}

proptest! {
    #![proptest_config(fuzzkit::config("params_bytes", 20_000))]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        check_soil(&text)?;
        check_tire(&text)?;
    }
}

/// The unmutated files load: the property tests above start from valid inputs.
#[test]
fn shipped_files_parse() {
    for f in [
        "soils/dry_sand.toml",
        "soils/moist_loam.toml",
        "soils/dry_sand_kphi_g.toml",
    ] {
        parse_soil(&data_dir().join(f), &shipped(f)).expect(f);
    }
    parse_tire(
        &data_dir().join("tires/p265_70r17.toml"),
        &shipped("tires/p265_70r17.toml"),
    )
    .expect("tire");
}
