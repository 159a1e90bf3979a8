//! # layered-soil: a user crate that plugs its own soil into tractive
//!
//! This crate uses the tractive workspace exactly as an outside crate would, through public
//! APIs only. It adds a soil model the library does not ship, [`LayeredSoil`] (a soft
//! Bekker–Reece layer over a stiff hardpan), and runs it through the library's machinery:
//! * [`terrain::SoilModel`] implemented here, checked by `terrain::testing::check_soil_model`
//!   and wrapped unchanged in [`terrain::MultiPass`] for Holm's pass history;
//! * the rigid wheel [`tire::RigidWheel`] solving its own sinkage on it;
//! * the vehicle steady state [`vehicle::steady_state`] and [`vehicle::optimal_split`];
//! * Parquet tables with unit metadata through [`experiments::table::Table`].
//!
//! ## Conventions
//! Those of the workspace: SI units inside (m, N, Pa, rad), non-SI only in file keys with a
//! suffix; slip `s = 1 − V/(ωR)` positive when driving; pass history travels as data in
//! [`terrain::SoilLoading`], never in hidden state.
//!
//! ## Main items
//! [`LayeredSoil`] from [`LayeredSoilParams`] (`TryFrom`, errors [`LayeredSoilError`]),
//! files through [`load_soil`] ([`LoadError`] names file, table, field, line), and
//! [`run::run`] for both studies (the `layered-soil` binary).

mod file;
pub mod run;
mod soil;

pub use file::{LayeredSoilFile, LoadError, LoadedSoil, load_soil, parse_soil};
pub use soil::{HardpanParams, LayeredSoil, LayeredSoilError, LayeredSoilParams};
