//! # layered-soil: a user crate that plugs its own soil into tractive
//!
//! This crate uses tractive exactly as an outside crate would, through public APIs only. It
//! adds a soil model the library does not ship, [`LayeredSoil`] (a soft Bekker–Reece layer
//! over a stiff hardpan), and registers it as the soil kind `layered`, so that every command
//! of the `tractive` command line runs it: its binary is tractive's CLI with one more kind.
//!
//! It consists of four things:
//! * the model ([`LayeredSoil`], a [`terrain::SoilModel`], built from [`LayeredSoilParams`]
//!   through [`experiments::registry::SoilFromParams`]);
//! * its registration ([`registry`]; the binary's `main` is one line);
//! * a soil file with a `[layered]` table and a vehicle scenario that uses it
//!   (`data/soils/sand_over_hardpan.toml`, `data/scenarios/hardpan_fig10.toml`);
//! * its tests (the conformance kits, the hardpan's physics, file errors, the CLI end to end).
//!
//! ```sh
//! cargo run --release -p layered-soil -- run examples/layered-soil/data/scenarios/hardpan_fig10.toml --data data --quick
//! cargo run --release -p layered-soil -- wheel --soil examples/layered-soil/data/soils/sand_over_hardpan.toml --tire data/tires/p265_70r17.toml --load 7000 --slip 0.2
//! ```
//!
//! ## Conventions
//! Those of tractive: SI units inside (m, N, Pa, rad), non-SI only in file keys with a
//! suffix; slip `s = 1 − V/(ωR)` positive when driving; pass history travels as data in
//! [`terrain::SoilLoading`], never in hidden state.

mod soil;

pub use soil::{HardpanParams, LayeredSoil, LayeredSoilParams};

use experiments::registry::Registry;

/// tractive's built-in soil kinds plus `layered` ([`LayeredSoil`]). The macro records this
/// crate's name and version with the kind, so that every table's metadata and a map's
/// manifest say which code the soil came from.
pub fn registry() -> Registry {
    experiments::register_soil!(Registry::builtin(), LayeredSoil, "layered")
}
