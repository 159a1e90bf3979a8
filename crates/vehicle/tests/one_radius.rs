//! One rolling radius per query: the radius that defines the slip, the one each solution
//! reports and the one `η_t` and the wheel speed use are the same number in every path —
//! direct solve, tabulated contact, dynamic run and steady state — for the automatic
//! rigid/flexible tire on both sides of its pressure threshold. The expected radius is
//! computed from the tire file and the stated rule (`R_l = R_u − F_z / k_t`,
//! `k_t = k_t0 p_i / p_0`), not from a `TireModel` method.
#![allow(clippy::unwrap_used)] // tests

mod common;

use std::sync::Arc;

use terrain::{BekkerReece, MultiPass, SoilModel};
use tire::{
    AutoTire, Contact, ContactQuery, DirectContact, SharedContact, TableGrid, TabulatedContact,
    TireMode, TireModel, TireParams,
};
use vehicle::{Distribution, Simulation, Vehicle, steady_state};

fn tire_file() -> TireParams {
    let path = format!(
        "{}/../../data/tires/p265_70r17.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The stated rule from the file's numbers.
fn expected_radius(p: &TireParams, load_n: f64) -> f64 {
    let k_t =
        p.flexible.vertical_stiffness_n_per_m * p.inflation_kpa / p.flexible.reference_pressure_kpa;
    p.radius_m - load_n / k_t
}

/// The printed dry sand: the rigid wheel's peak pressure (about 115 kPa at 7 kN) stays
/// below the 240 kPa inflation pressure, so the auto tire stays rigid there.
fn printed_sand() -> MultiPass<BekkerReece> {
    let mut p = common::sand_kphi_g_params();
    p.frictional_modulus = 49.68;
    MultiPass::new(BekkerReece::try_from(p).unwrap(), common::HOLM).unwrap()
}

fn check_paths(soil: Arc<dyn SoilModel>, mode: TireMode) {
    let p = tire_file();
    let auto: Arc<dyn TireModel> = Arc::new(AutoTire::from_params(&p).unwrap());
    let q = ContactQuery::new(7000.0, 0.2);
    let r_l = expected_radius(&p, q.load_n);
    // Direct.
    let direct = auto.solve(&*soil, &q, None).unwrap();
    assert_eq!(direct.mode, mode);
    assert!(
        (direct.rolling_radius_m / r_l - 1.0).abs() < 1e-14,
        "direct"
    );
    assert_eq!(
        direct.rolling_radius_m.to_bits(),
        auto.rolling_radius_m(q.load_n).to_bits()
    );
    // Tabulated: the table itself answers this query, with the same radius (a load range
    // narrow enough that its stencil does not straddle the mode switch).
    let grid = TableGrid {
        load_knots: 8,
        load_min_n: 8000.0,
        load_max_n: 9500.0,
        slip_knots_per_side: 16,
        previous_slip_knots: 0,
        ..TableGrid::vehicle_default()
    };
    let direct: Arc<dyn Contact> = Arc::new(SharedContact::new(auto.clone(), soil.clone()));
    let table = TabulatedContact::build(direct, grid);
    let q_between = ContactQuery::new(8723.0, 0.11);
    assert!(table.answers(&q_between), "the table answers itself");
    let tab = table.solve(&q_between, None).unwrap();
    let dir = auto.solve(&*soil, &q_between, None).unwrap();
    assert_eq!(tab.mode, mode);
    assert_eq!(
        tab.rolling_radius_m.to_bits(),
        dir.rolling_radius_m.to_bits()
    );
    assert!((tab.rolling_radius_m / expected_radius(&p, 8723.0) - 1.0).abs() < 1e-14);
    // Steady state: every wheel's R_l is the rule's, and ω = V/(R_l (1 − s)).
    let chassis = common::chassis();
    let run = common::run(50.0, 25.0, 25.0, 0.0);
    let d = Distribution::two_axle(run.split_rear).unwrap();
    let st = steady_state(
        &chassis,
        &run,
        &d,
        &DirectContact::new(auto.as_ref(), &*soil),
    )
    .unwrap();
    for w in st.axles().iter().map(|a| &a.wheel) {
        let r = expected_radius(&p, w.load_n);
        assert!((w.rolling_radius_m / r - 1.0).abs() < 1e-14, "steady R_l");
        assert!(
            (w.contact.rolling_radius_m / r - 1.0).abs() < 1e-14,
            "steady contact"
        );
        let omega = st.speed_m_per_s / (r * (1.0 - w.slip));
        assert!((w.omega_rad_per_s / omega - 1.0).abs() < 1e-12, "steady ω");
    }
    // Dynamic: after a few steps every wheel in contact reports the rule's radius, and its
    // slip is the kinematic slip with that radius.
    let contact = DirectContact::new(auto.as_ref(), &*soil);
    let v = Vehicle::new(
        chassis,
        run,
        vehicle::Distribution::two_axle(run.split_rear).unwrap(),
        &contact,
    )
    .unwrap();
    let mut sim = Simulation::new(v).unwrap();
    for _ in 0..20 {
        sim.step().unwrap();
    }
    let ev = sim.evaluation();
    let mut in_contact = 0;
    for w in ev.wheels().iter().filter(|w| w.in_contact) {
        in_contact += 1;
        let r = expected_radius(&p, w.load_n);
        assert!(
            (w.rolling_radius_m / r - 1.0).abs() < 1e-14,
            "dynamic R_l {w:?}"
        );
        let slip = 1.0 - w.vx_m_per_s / (w.omega_rad_per_s * r);
        assert!(
            (w.slip - slip).abs() < 1e-12,
            "dynamic slip {} vs {slip}",
            w.slip
        );
    }
    assert_eq!(in_contact, 4);
}

#[test]
fn auto_tire_has_one_radius_in_every_path_below_the_threshold() {
    check_paths(Arc::new(printed_sand()), TireMode::Rigid);
}

#[test]
fn auto_tire_has_one_radius_in_every_path_above_the_threshold() {
    check_paths(Arc::new(common::sand_kphi_g()), TireMode::Flexible);
}
