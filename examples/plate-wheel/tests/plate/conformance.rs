//! The tire contract of `tire::testing` holds for the plate wheel on the paper's soils: both
//! readings of the dry sand and the moist loam, virgin and after earlier passes (their
//! `[multi_pass]` tables), at the vehicle's range of wheel loads.

use tire::testing::check_tire_model;

use crate::common::{soil, tire};

#[test]
fn plate_wheel_passes_the_tire_conformance_kit_on_the_papers_soils() {
    let wheel = tire();
    for stem in ["dry_sand", "dry_sand_kphi_g", "moist_loam"] {
        let s = soil(stem);
        for load_n in [5000.0, 7000.0, 9000.0] {
            check_tire_model(&*wheel, &s.model, load_n)
                .unwrap_or_else(|e| panic!("{stem}, {load_n} N: {e}"));
        }
    }
}
