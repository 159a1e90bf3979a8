//! Determinism: every figure's quick-mode table is byte-identical between
//! `--jobs 1` and `--jobs 2`, and its SHA-256 equals the one stored in
//! `tests/integration/goldens/quick_digests.txt`. A change of any table — a model change, a
//! new column, a polars upgrade — fails this test on purpose. Re-minting the digests is a
//! deliberate, reviewed act (as with rapier's golden snapshots):
//!
//! ```sh
//! TRACTIVE_MINT_GOLDENS=1 cargo test --workspace --release --test integration goldens
//! ```
//!
//! then review the changed lines of the digest file in the commit, next to the change that
//! explains them.

use std::collections::BTreeMap;
use std::path::Path;

use sha2::{Digest, Sha256};

use crate::common::{TempDir, quick_config};

const GOLDENS: &str = "goldens/quick_digests.txt";

fn digests(dir: &Path) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    for entry in std::fs::read_dir(dir).expect("output dir") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "parquet") {
            let bytes = std::fs::read(&path).expect("table");
            let hex: String = Sha256::digest(&bytes)
                .iter()
                .map(|b| format!("{b:02x}"))
                .collect();
            let stem = path
                .file_stem()
                .expect("stem")
                .to_string_lossy()
                .into_owned();
            out.insert(stem, hex);
        }
    }
    out
}

#[test]
fn quick_tables_are_deterministic_and_match_the_golden_digests() {
    let (one, two) = (TempDir::new("golden1"), TempDir::new("golden2"));
    experiments::run(&quick_config(one.path(), &[], 1)).expect("run with 1 thread");
    experiments::run(&quick_config(two.path(), &[], 2)).expect("run with 2 threads");
    let (d1, d2) = (digests(one.path()), digests(two.path()));
    assert!(!d1.is_empty());
    assert_eq!(d1, d2, "tables differ between --jobs 1 and --jobs 2");
    let report = |p: &Path| std::fs::read(p.join("REPORT.md")).expect("report");
    assert!(
        report(one.path()) == report(two.path()),
        "REPORT.md differs between thread counts"
    );

    let file = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("integration")
        .join(GOLDENS);
    let text: String = d1.iter().map(|(k, v)| format!("{k} {v}\n")).collect();
    if std::env::var_os("TRACTIVE_MINT_GOLDENS").is_some() {
        std::fs::create_dir_all(file.parent().expect("parent")).expect("goldens dir");
        std::fs::write(&file, &text).expect("write goldens");
        eprintln!("minted {} digests into {}", d1.len(), file.display());
        return;
    }
    let stored = std::fs::read_to_string(&file).unwrap_or_default();
    let stored: BTreeMap<String, String> = stored
        .lines()
        .filter_map(|l| l.split_once(' '))
        .map(|(k, v)| (k.to_owned(), v.to_owned()))
        .collect();
    let changed: Vec<&String> = d1
        .keys()
        .chain(stored.keys())
        .filter(|k| d1.get(*k) != stored.get(*k))
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    assert!(
        changed.is_empty(),
        "quick-mode tables changed against {}: {changed:?}. If the change is intended, re-mint \
         with TRACTIVE_MINT_GOLDENS=1 (see this file's docs) and commit the digests with it.",
        file.display()
    );
}
