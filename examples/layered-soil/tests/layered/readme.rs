//! The README's walkthrough is this crate's `examples/walkthrough.rs`: every block between
//! its `// --- ` markers, and its `use` lines, appear verbatim in the README (so the README's
//! code compiles and runs, as `cargo run --release -p layered-soil --example walkthrough`).

use std::path::Path;

fn dedent(line: &str) -> &str {
    line.strip_prefix("    ").unwrap_or(line)
}

#[test]
fn the_readme_walkthrough_is_the_example_program() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("../../README.md")).unwrap();
    let program = std::fs::read_to_string(root.join("examples/walkthrough.rs")).unwrap();
    let mut blocks: Vec<String> = Vec::new();
    let mut current: Option<Vec<&str>> = None;
    for line in program.lines() {
        if line.trim_start().starts_with("// ---") {
            if let Some(b) = current.take() {
                blocks.push(b.join("\n"));
            }
            let titled = line.trim_start().len() > "// ---".len();
            current = titled.then(Vec::new);
        } else if let Some(b) = current.as_mut() {
            b.push(dedent(line));
        }
    }
    assert_eq!(blocks.len(), 5, "the walkthrough has five steps");
    for b in &blocks {
        assert!(readme.contains(b.trim_end()), "README lacks:\n{b}");
    }
    let uses: Vec<&str> = program
        .lines()
        .filter(|l| l.starts_with("use experiments") || l.starts_with("use tire"))
        .collect();
    assert!(
        readme.contains(&uses.join("\n")),
        "README lacks the use lines:\n{uses:?}"
    );
}
