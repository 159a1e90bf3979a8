//! # plate-wheel: a user crate that plugs its own tire into tractive
//!
//! This crate uses tractive exactly as an outside crate would, through public APIs only. It
//! adds a tire model the library does not ship, [`PlateWheel`], and registers it as the tire
//! kind `plate_wheel`, so that every command of the `tractive` command line runs it: its
//! binary is tractive's CLI with one more kind.
//!
//! **The model is illustrative.** It is the simplest rigid-wheel model of the Bekker school:
//! the normal stress at every point of the rim is the plate pressure of the soil at that
//! point's sinkage, so that the stress peaks at the bottom of the wheel, with no shift of the
//! peak towards the front as Wong and Reece observed. It shows how a new wheel geometry is
//! written (its contact integrals, handed to tractive's entry-angle search through
//! [`tire::solve::ContactIntegrals`]); it is not a better model than the built-in ones.
//!
//! It consists of four things:
//! * the model ([`PlateWheel`], a [`tire::TireModel`], built from [`PlateWheelParams`]
//!   through [`experiments::registry::TireFromParams`]);
//! * its registration ([`registry`]; the binary's `main` is one line);
//! * a tire file with `kind = "plate_wheel"` and a vehicle scenario that uses it
//!   (`data/tires/plate_p265.toml`, `data/scenarios/plate_fig10.toml`);
//! * its tests (the conformance kit, Bekker's compaction resistance, the limit of the built-in
//!   rigid wheel, file errors, the CLI end to end with dynamic and steady state agreeing).
//!
//! ```sh
//! cargo run --release -p plate-wheel -- run examples/plate-wheel/data/scenarios/plate_fig10.toml --data data --quick
//! cargo run --release -p plate-wheel -- wheel --soil data/soils/dry_sand.toml --tire examples/plate-wheel/data/tires/plate_p265.toml --load 7000 --slip 0.2
//! ```
//!
//! ## Conventions
//! Those of tractive: SI units inside (m, N, Pa, rad); slip `s = 1 − V/(ωR)` positive when
//! driving; forces act on the wheel; pass history travels as data in
//! [`terrain::SoilLoading`], never in hidden state.

mod wheel;

pub use wheel::{PlateWheel, PlateWheelParams};

use experiments::registry::Registry;

/// tractive's built-in kinds plus the tire kind `plate_wheel` ([`PlateWheel`]).
///
/// The macro records this crate's name and version with the kind, so that every table's
/// metadata and a map's manifest say which code the tire came from.
pub fn registry() -> Registry {
    experiments::register_tire!(Registry::builtin(), PlateWheel, "plate_wheel")
}
