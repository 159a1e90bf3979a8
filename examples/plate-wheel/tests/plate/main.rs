//! Tests of the plate-wheel user crate: the tire contract on the paper's soils, the physics
//! the model must reduce to (Bekker's compaction resistance, the limit of Wong and Reece's
//! wheel), the errors of bad tire files, and the binary end to end with the dynamic and the
//! steady-state vehicle agreeing. One test binary; modules per topic.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failed setup should stop the test

mod common;
mod conformance;
mod end_to_end;
mod params_errors;
mod physics;
