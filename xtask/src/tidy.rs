//! `cargo xtask tidy`: the checks that keep `ARCHITECTURE.md` true.
//!
//! * The code map names only paths that exist, and every top-level folder and every crate
//!   (`crates/*`, `examples/*`) appears in it.
//! * Invariant 1: `terrain` depends on no other workspace crate, no polars, and does no I/O.
//! * Invariant 2: `tire` never names a concrete soil model (`BekkerReece`, `Bekker`) in code.
//! * Invariant 3: `vehicle` never names a concrete soil or tire model in code.
//! * Invariant 4: only `experiments` (and binaries) do I/O: no `std::fs`, `File::` or
//!   printing in the library code of `terrain`, `tire`, `vehicle`, and none of them depends
//!   on polars or plotters (`cargo tree`).
//! * Invariant 5: the layers of `experiments` (engine, io, figures, cli) import only from the
//!   layers before them; `io`'s file inputs (`params`, `registry`, `provenance`, `scenario`, `mapfile`, `calibfile`,
//!   `files`) never import its outputs (`table`, `tables`, `metadata`, `plot`, `mapout`,
//!   `calibout`); the
//!   engine does no I/O and
//!   names neither polars nor plotters; and `experiments` without its default features
//!   depends on neither (`cargo tree`).
//! * Every data file (`data/**/*.toml`) opens with a `# Source:` line.
//!
//! Comment lines (`//`, `///`, `//!`) are not code: doc examples may use concrete models.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};

/// Runs every check and reports all failures at once.
pub fn run(root: &Path) -> Result<()> {
    let mut problems = Vec::new();
    code_map(root, &mut problems)?;
    for (krate, forbidden) in [
        (
            "terrain",
            &[
                "BekkerReece::",
                "RigidWheel",
                "ChanSandu",
                "TireModel",
                "polars",
            ][..],
        ),
        (
            "tire",
            &["BekkerReece", "Bekker::", "BekkerParams", "polars"][..],
        ),
        (
            "vehicle",
            &[
                "BekkerReece",
                "Bekker::",
                "RigidWheel",
                "ChanSandu",
                "AutoTire",
                "polars",
            ][..],
        ),
        ("calibration", &["polars", "plotters"][..]),
    ] {
        names_in_code(root, krate, forbidden, &mut problems)?;
        no_io(root, krate, &mut problems)?;
        dependency_tree(root, krate, &mut problems)?;
    }
    manifest_deps(
        root,
        "terrain",
        &["tire", "vehicle", "experiments"],
        &mut problems,
    )?;
    manifest_deps(root, "tire", &["vehicle", "experiments"], &mut problems)?;
    manifest_deps(root, "vehicle", &["experiments"], &mut problems)?;
    manifest_deps(
        root,
        "calibration",
        &["vehicle", "experiments"],
        &mut problems,
    )?;
    layers(root, &mut problems)?;
    engine_only_tree(root, &mut problems)?;
    provenance(&root.join("data"), &mut problems)?;
    if problems.is_empty() {
        println!("tidy: code map and architecture invariants hold");
        Ok(())
    } else {
        for p in &problems {
            eprintln!("tidy: {p}");
        }
        bail!("{} tidy problem(s)", problems.len())
    }
}

/// Paths in backticks in the first column of the code-map table.
fn code_map_paths(text: &str) -> Vec<String> {
    let Some(start) = text.find("## Code map") else {
        return Vec::new();
    };
    let section = &text[start..];
    let end = section[3..].find("\n## ").map_or(section.len(), |i| i + 3);
    section[..end]
        .lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .filter_map(|l| l.split('`').next())
        .map(|p| p.trim_end_matches('/').to_owned())
        .collect()
}

fn code_map(root: &Path, problems: &mut Vec<String>) -> Result<()> {
    let text =
        std::fs::read_to_string(root.join("ARCHITECTURE.md")).context("reading ARCHITECTURE.md")?;
    let listed = code_map_paths(&text);
    if listed.is_empty() {
        problems.push("ARCHITECTURE.md has no code map table".into());
    }
    for p in &listed {
        if !root.join(p).exists() {
            problems.push(format!("code map names `{p}`, which does not exist"));
        }
    }
    let mut expected: Vec<String> = Vec::new();
    for entry in std::fs::read_dir(root).context("listing the workspace")? {
        let entry = entry?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let tracked_dir = entry.file_type()?.is_dir() && !name.starts_with('.') && name != "target";
        if tracked_dir && !matches!(name.as_str(), "crates" | "examples") {
            expected.push(name);
        }
    }
    for group in ["crates", "examples"] {
        if let Ok(dir) = std::fs::read_dir(root.join(group)) {
            for entry in dir {
                let entry = entry?;
                if entry.path().join("Cargo.toml").exists() {
                    expected.push(format!("{group}/{}", entry.file_name().to_string_lossy()));
                }
            }
        }
    }
    for e in expected {
        if !listed
            .iter()
            .any(|l| l == &e || l.starts_with(&format!("{e}/")))
        {
            problems.push(format!("`{e}` exists but the code map does not name it"));
        }
    }
    Ok(())
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
    for entry in std::fs::read_dir(dir).with_context(|| format!("listing {}", dir.display()))? {
        let path = entry?.path();
        if path.is_dir() {
            rust_files(&path, out)?;
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
    Ok(())
}

/// Code lines of a library source file: comments and `#[cfg(test)]` modules removed.
fn code_lines(text: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut in_tests = false;
    for (i, line) in text.lines().enumerate() {
        let t = line.trim_start();
        if t.starts_with("#[cfg(test)]") {
            // Test modules sit at the end of a file in this code base.
            in_tests = true;
        }
        if in_tests || t.starts_with("//") {
            continue;
        }
        out.push((i + 1, line));
    }
    out
}

fn names_in_code(
    root: &Path,
    krate: &str,
    forbidden: &[&str],
    problems: &mut Vec<String>,
) -> Result<()> {
    let mut files = Vec::new();
    rust_files(&root.join("crates").join(krate).join("src"), &mut files)?;
    for f in files {
        let text = std::fs::read_to_string(&f)?;
        for (n, line) in code_lines(&text) {
            for name in forbidden {
                if line.contains(name) {
                    problems.push(format!("{}:{n}: `{krate}` names `{name}`", f.display()));
                }
            }
        }
    }
    Ok(())
}

fn no_io(root: &Path, krate: &str, problems: &mut Vec<String>) -> Result<()> {
    let mut files = Vec::new();
    rust_files(&root.join("crates").join(krate).join("src"), &mut files)?;
    for f in files {
        let text = std::fs::read_to_string(&f)?;
        for (n, line) in code_lines(&text) {
            for io in [
                "std::fs",
                "File::",
                "println!",
                "eprintln!",
                "std::io::stdout",
            ] {
                if line.contains(io) {
                    problems.push(format!("{}:{n}: I/O (`{io}`) in `{krate}`", f.display()));
                }
            }
        }
    }
    Ok(())
}

/// The layers of `experiments`, lowest first, with the module paths that name each (the
/// crate root re-exports `params`, `registry` and `scenario` of `io`).
const LAYERS: [(&str, &[&str]); 4] = [
    ("engine", &["crate::engine"]),
    (
        "io",
        &[
            "crate::io",
            "crate::params",
            "crate::registry",
            "crate::scenario",
        ],
    ),
    (
        "figures",
        &["crate::figures", "crate::run", "crate::RunConfig"],
    ),
    ("cli", &["crate::cli"]),
];

/// `io`'s output modules, which its input modules must not import.
const IO_OUTPUTS: [&str; 6] = [
    "crate::io::table",
    "crate::io::tables",
    "crate::io::metadata",
    "crate::io::plot",
    "crate::io::mapout",
    "crate::io::calibout",
];

/// Invariant 5 on the code lines of `crates/experiments/src/<layer>/`.
fn layers(root: &Path, problems: &mut Vec<String>) -> Result<()> {
    let src = root.join("crates/experiments/src");
    for (i, (layer, _)) in LAYERS.iter().enumerate() {
        let mut files = Vec::new();
        rust_files(&src.join(layer), &mut files)?;
        for f in files {
            let text = std::fs::read_to_string(&f)?;
            let name = f.file_stem().and_then(|n| n.to_str()).unwrap_or("");
            let io_input = *layer == "io"
                && [
                    "spans",
                    "params",
                    "registry",
                    "provenance",
                    "scenario",
                    "mapfile",
                    "calibfile",
                    "files",
                    "mod",
                ]
                .contains(&name);
            // Inside a multi-line `use crate::{ … };`, each line is read as if it followed
            // `crate::{` (rustfmt puts one path a line).
            let mut in_group = false;
            for (n, line) in code_lines(&text) {
                let as_grouped = if in_group {
                    format!("crate::{{{line}")
                } else {
                    line.to_owned()
                };
                if line.contains("crate::{") && !line.contains('}') {
                    in_group = true;
                } else if in_group && line.contains("};") {
                    in_group = false;
                }
                for (higher, paths) in &LAYERS[i + 1..] {
                    let grouped = grouped_import_names(&as_grouped, higher);
                    if let Some(p) = paths
                        .iter()
                        .find(|p| line.contains(*p))
                        .copied()
                        .or(grouped)
                    {
                        problems.push(format!(
                            "{}:{n}: `{layer}` imports `{p}` of the higher layer `{higher}` (invariant 5)",
                            f.display()
                        ));
                    }
                }
                if line.contains("super::super") {
                    problems.push(format!(
                        "{}:{n}: `super::super` reaches across layers; name the module by its \
                         `crate::` path (invariant 5)",
                        f.display()
                    ));
                }
                if let Some(p) = IO_OUTPUTS
                    .iter()
                    .find(|p| io_input && name != "mod" && line.contains(*p))
                {
                    problems.push(format!(
                        "{}:{n}: io's file inputs import its output module `{p}` (invariant 5)",
                        f.display()
                    ));
                }
                if *layer == "engine" {
                    for banned in [
                        "polars",
                        "plotters",
                        "indicatif",
                        "clap",
                        "std::fs",
                        "File::",
                        "println!",
                        "eprintln!",
                    ] {
                        if line.contains(banned) {
                            problems.push(format!(
                                "{}:{n}: the engine names `{banned}` (invariant 5)",
                                f.display()
                            ));
                        }
                    }
                }
            }
        }
    }
    Ok(())
}

/// `crate::higher` when `line` is a grouped import (`use crate::{…}`) naming the module
/// `higher` inside its braces.
fn grouped_import_names(line: &str, higher: &str) -> Option<&'static str> {
    let inside = line.split_once("crate::{")?.1;
    let named = inside
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .any(|word| word == higher);
    named.then_some("crate::{…}")
}

/// `experiments` without default features compiles neither polars nor plotters.
fn engine_only_tree(root: &Path, problems: &mut Vec<String>) -> Result<()> {
    for name in heavy_deps(root, &["-p", "experiments", "--no-default-features"])? {
        problems.push(format!(
            "`experiments` without default features depends on `{name}` (invariant 5)"
        ));
    }
    Ok(())
}

fn dependency_tree(root: &Path, krate: &str, problems: &mut Vec<String>) -> Result<()> {
    for name in heavy_deps(root, &["-p", krate])? {
        problems.push(format!("`{krate}` depends on `{name}` (invariant 4)"));
    }
    Ok(())
}

/// The table and plot crates (polars, Parquet, Arrow, plotters) in the normal and build
/// dependencies of the `cargo tree` selection `selection`.
fn heavy_deps(root: &Path, selection: &[&str]) -> Result<Vec<String>> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let out = Command::new(cargo)
        .current_dir(root)
        .arg("tree")
        .args(selection)
        .args(["-e", "normal,build", "--prefix", "none"])
        .output()
        .context("running cargo tree")?;
    if !out.status.success() {
        bail!(
            "cargo tree {} failed: {}",
            selection.join(" "),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    Ok(String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|line| line.split_whitespace().next().unwrap_or("").to_owned())
        .filter(|name| {
            ["polars", "parquet", "plotters", "arrow"]
                .iter()
                .any(|f| name.starts_with(f))
        })
        .collect())
}

fn manifest_deps(
    root: &Path,
    krate: &str,
    forbidden: &[&str],
    problems: &mut Vec<String>,
) -> Result<()> {
    let text = std::fs::read_to_string(root.join("crates").join(krate).join("Cargo.toml"))?;
    let deps = text
        .split("[dependencies]")
        .nth(1)
        .unwrap_or("")
        .split("\n[")
        .next()
        .unwrap_or("");
    for line in deps.lines() {
        let name = line.split(['.', '=', ' ']).next().unwrap_or("").trim();
        if forbidden.contains(&name) {
            problems.push(format!("crates/{krate}/Cargo.toml depends on `{name}`"));
        }
    }
    Ok(())
}

fn provenance(dir: &Path, problems: &mut Vec<String>) -> Result<()> {
    for entry in std::fs::read_dir(dir).with_context(|| format!("listing {}", dir.display()))? {
        let path = entry?.path();
        if path.is_dir() {
            provenance(&path, problems)?;
        } else if path.extension().is_some_and(|e| e == "toml") {
            let text = std::fs::read_to_string(&path)?;
            if !text.starts_with("# Source:") {
                problems.push(format!(
                    "{}: does not open with a `# Source:` line",
                    path.display()
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn code_map_paths_are_read_from_the_table() {
        let text = "# A\n\n## Code map\n\n| path | what |\n|---|---|\n| `crates/terrain/` | x |\n| `xtask/` | y |\n\n## Invariants\n| `nope/` | z |\n";
        assert_eq!(code_map_paths(text), ["crates/terrain", "xtask"]);
    }

    #[test]
    fn comments_and_test_modules_are_not_code() {
        let text =
            "use a;\n/// BekkerReece in docs\nfn f() {}\n#[cfg(test)]\nmod tests { BekkerReece }\n";
        let lines: Vec<&str> = code_lines(text).into_iter().map(|(_, l)| l).collect();
        assert_eq!(lines, ["use a;", "fn f() {}"]);
    }
}
