//! Architecture invariant 5: outputs are byte-identical whatever the thread count.

use crate::common::{TempDir, quick_config};

#[test]
fn fig04_and_fig05_bytes_do_not_depend_on_the_number_of_threads() {
    let (one, two) = (TempDir::new("det1"), TempDir::new("det2"));
    let figs = ["fig04", "fig05"];
    experiments::run(&quick_config(one.path(), &figs, 1)).expect("run with 1 thread");
    experiments::run(&quick_config(two.path(), &figs, 2)).expect("run with 2 threads");
    for name in ["fig04.parquet", "fig05.parquet", "REPORT.md"] {
        let a = std::fs::read(one.path().join(name)).expect("read 1-thread output");
        let b = std::fs::read(two.path().join(name)).expect("read 2-thread output");
        assert!(a == b, "{name} differs between 1 and 2 threads");
    }
}
