//! The S-11 test vectors (docs/model.md, "Reference cases and test vectors"; an independent
//! reference implementation), held to 3e-6 relative on θ_e, z0, Fx, T, η_t and σ_max, with
//! the floors `F_z` for `F_x` and `R_u F_z` for `T`.
//!
//! Why 3e-6 and the floors: the vectors were computed with a fixed quadrature rule, and carry
//! its error. Where the contact is deep (the 9 kN braking row, `θ_e` = 66°), the converged
//! integral ([`tire::testing::check_against_reference`]) is `T` = 281.34037 N·m against the
//! row's 281.33573, a gap of 1.7e-5 of `T` but 1.3e-6 of `R_u F_z`; `F_x` differs by 1.7e-6
//! of `F_z`. The rows are checked against the physics to the accuracy they were made with.
use crate::common::*;
use terrain::{PassHistory, SoilModel};
use tire::{ContactQuery, ContactSolution, RigidWheel, TireModel};

struct Row {
    load: f64,
    slip: f64,
    theta_e: f64,
    z0: f64,
    fx: f64,
    t: f64,
    eta: Option<f64>,
    sigma_max: f64,
}

/// Tolerance of the rows (module docs).
const ROW_TOL: f64 = 3e-6;

fn check(label: &str, sol: &ContactSolution, r: &Row) {
    let radius = sol.rolling_radius_m + sol.deflection_m;
    let cases = [
        ("theta_e", sol.entry_angle_rad, r.theta_e, 1e-300),
        ("z0", sol.sinkage_m, r.z0, 1e-300),
        ("Fx", sol.drawbar_pull_n, r.fx, r.load),
        ("T", sol.torque_nm, r.t, radius * r.load),
        ("sigma_max", sol.max_normal_stress_pa, r.sigma_max, 1e-300),
    ];
    for (q, got, want, floor) in cases {
        let e = rel(got, want, floor);
        assert!(
            e <= ROW_TOL,
            "{label}: {q} = {got}, reference {want}, rel. error {e:e}"
        );
    }
    if let Some(eta) = r.eta {
        let got = sol.tractive_efficiency().unwrap();
        assert!(
            rel(got, eta, 1e-300) <= ROW_TOL,
            "{label}: eta {got} vs {eta}"
        );
    }
    assert!(
        (sol.vertical_force_n - r.load).abs() <= 1e-6 * r.load,
        "{label}: W = {}",
        sol.vertical_force_n
    );
}

fn solve(
    wheel: &RigidWheel,
    soil: &dyn SoilModel,
    load: f64,
    slip: f64,
    h: PassHistory,
) -> ContactSolution {
    wheel
        .solve(soil, &ContactQuery::new(load, slip).with_history(h), None)
        .unwrap()
}

#[test]
fn sand_rigid_first_pass_7000_n_driving() {
    let r = Row {
        load: 7000.0,
        slip: 0.2,
        theta_e: 0.882876827,
        z0: 0.146027509,
        fx: 793.999498,
        t: 1472.308505,
        eta: Some(0.17257242),
        sigma_max: 115123.39,
    };
    check(
        "sand 7 kN s=0.2",
        &solve(&rigid(), &sand(), r.load, r.slip, PassHistory::VIRGIN),
        &r,
    );
}

#[test]
fn sand_rigid_9000_n_braking() {
    let r = Row {
        load: 9000.0,
        slip: -0.5,
        theta_e: 1.150699673,
        z0: 0.236860518,
        fx: -4980.634378,
        t: 281.335728,
        eta: None,
        sigma_max: 153203.25,
    };
    check(
        "sand 9 kN s=-0.5",
        &solve(&rigid(), &sand(), r.load, r.slip, PassHistory::VIRGIN),
        &r,
    );
}

#[test]
fn sand_rigid_second_pass_after_driven() {
    let r = Row {
        load: 7000.0,
        slip: 0.2,
        theta_e: 0.831700507,
        z0: 0.130552029,
        fx: 993.188120,
        t: 1483.055404,
        eta: Some(0.21430096),
        sigma_max: 121819.32,
    };
    check(
        "sand 2nd pass driven",
        &solve(&rigid(), &sand(), r.load, r.slip, PassHistory::new(1, 0.2)),
        &r,
    );
}

#[test]
fn sand_rigid_second_pass_after_towed() {
    let r = Row {
        load: 7000.0,
        slip: 0.2,
        theta_e: 0.871533223,
        z0: 0.142538439,
        fx: 836.673970,
        t: 1474.064326,
        eta: Some(0.18163093),
        sigma_max: 116545.78,
    };
    check(
        "sand 2nd pass towed",
        &solve(&rigid(), &sand(), r.load, r.slip, PassHistory::new(1, 0.0)),
        &r,
    );
}

#[test]
fn loam_forced_rigid() {
    let r = Row {
        load: 7000.0,
        slip: 0.2,
        theta_e: 0.690062612,
        z0: 0.091517537,
        fx: 1936.621089,
        t: 1666.291150,
        eta: Some(0.37191505),
        sigma_max: 143521.61,
    };
    check(
        "loam forced rigid",
        &solve(&rigid(), &loam(), r.load, r.slip, PassHistory::VIRGIN),
        &r,
    );
}

#[test]
fn sand_kphi_g_reading() {
    let r = Row {
        load: 7000.0,
        slip: 0.2,
        theta_e: 0.417446093,
        z0: 0.034349062,
        fx: 1472.018284,
        t: 1142.054879,
        eta: Some(0.41245465),
        sigma_max: 258066.08,
    };
    check(
        "sand k'phi x g",
        &solve(
            &rigid(),
            &sand_kphi_g(),
            r.load,
            r.slip,
            PassHistory::VIRGIN,
        ),
        &r,
    );
}

fn check_flex(
    label: &str,
    tire: &tire::ChanSandu,
    r: &Row,
    delta: f64,
    theta_f: f64,
    theta_r: f64,
) {
    let shape = tire.shape(r.load).unwrap();
    for (q, got, want) in [
        ("delta", shape.deflection_m, delta),
        ("theta_f", shape.theta_f_rad, theta_f),
        ("theta_r", shape.theta_r_rad, theta_r),
    ] {
        assert!(
            rel(got, want, 1e-300) <= 1e-6,
            "{label}: {q} = {got} vs {want}"
        );
    }
    let sol = tire
        .solve(&loam(), &ContactQuery::new(r.load, r.slip), None)
        .unwrap();
    check(label, &sol, r);
}

#[test]
fn loam_flexible_nominal() {
    let r = Row {
        load: 7000.0,
        slip: 0.2,
        theta_e: 0.625564292,
        z0: 0.050696575,
        fx: 3397.422122,
        t: 1735.798016,
        eta: Some(0.58578991),
        sigma_max: 102337.27,
    };
    check_flex(
        "loam flexible 240 kPa",
        &flexible(),
        &r,
        0.025888053,
        0.247720770,
        -0.232285312,
    );
}

#[test]
fn loam_flexible_168_kpa() {
    let r = Row {
        load: 7000.0,
        slip: 0.2,
        theta_e: 0.644742040,
        z0: 0.044801196,
        fx: 3624.423506,
        t: 1727.766743,
        eta: Some(0.60921538),
        sigma_max: 91335.57,
    };
    check_flex(
        "loam flexible 168 kPa",
        &flexible().with_inflation_pa(168e3).unwrap(),
        &r,
        0.036982932,
        0.316110151,
        -0.299462602,
    );
}

#[test]
fn loam_flexible_5000_n_braking() {
    let r = Row {
        load: 5000.0,
        slip: -0.3,
        theta_e: 0.614713541,
        z0: 0.055231224,
        fx: -4516.385256,
        t: -1412.969575,
        eta: None,
        sigma_max: 100785.89,
    };
    check_flex(
        "loam flexible 5 kN s=-0.3",
        &flexible(),
        &r,
        0.018491466,
        0.195134250,
        -0.181064003,
    );
}
