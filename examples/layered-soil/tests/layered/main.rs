//! Tests of the layered-soil user crate: the soil contract, the hardpan's physics on the
//! rigid wheel, the pass history through `MultiPass`, the binary's run end to end, and the
//! errors of bad parameter files. One test binary; modules per topic.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failed setup should stop the test

mod common;
mod conformance;
mod end_to_end;
mod hardpan;
mod multi_pass;
mod params_errors;
mod readme;
