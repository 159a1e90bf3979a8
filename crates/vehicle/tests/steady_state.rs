//! The direct steady-state solver (V-11) and the optimal-split finder: closed forms on the
//! V-15 rigid test soil (`Fx = −f_r Fz + C_s s Fz`, `T = R_u C_s s Fz`, `z0 = 0`), the
//! V-11.1 loads, typed infeasibility outcomes (V-11.4), the real rigid wheel on the k'φ×g
//! dry sand (V-14.2), and T9: agreement with the dynamic model (V-15).
#![allow(clippy::unwrap_used)] // tests

mod common;

use std::time::Instant;

use common::{NoSoil, TestTire};
use terrain::{BekkerReece, BekkerReeceParams, MultiPass, MultiPassParams};
use tire::{ChanSandu, Contact, DirectContact, RigidWheel, TireModel, TireParams};
use vehicle::{
    Axle, Chassis, DistributionSearch, OptimalDistribution, RunConfig, RunParams, SplitSearch,
    SteadyError, SteadyState,
};

use common::steady_at_split as steady_state;

/// [`vehicle::optimal_distribution`] of a two-axle vehicle with the split sweep `search`.
fn optimal_split(
    c: &Chassis,
    run: &RunConfig,
    contact: &dyn Contact,
    search: &SplitSearch,
) -> Result<OptimalDistribution, SteadyError> {
    let search = DistributionSearch {
        split: *search,
        ..DistributionSearch::default()
    };
    vehicle::optimal_distribution(c, run, contact, &search)
}

const TIRE: TestTire = TestTire {
    radius_m: 0.4,
    f_r: 0.05,
    c_s: 5.0,
    nan_torque_above_load_n: None,
};

fn run(split_pct: f64, v_kmh: f64, grade: f64, inflation_kpa: f64) -> RunConfig {
    RunConfig::try_from(RunParams {
        split_rear_pct: split_pct,
        target_speed_kmh: v_kmh,
        initial_speed_kmh: v_kmh - 5.0,
        grade,
        inflation_kpa,
        dt_s: 1e-3,
        t_end_s: 40.0,
    })
    .unwrap()
}

/// The Fig. 12 chassis: CG moved forward to `a = 1.30 m, b = 1.70 m` (V-2.2).
fn chassis_fig12() -> Chassis {
    let mut p = common::vehicle_params();
    p.cg_to_front_axle_m = Some(1.30);
    p.cg_to_rear_axle_m = Some(1.70);
    Chassis::try_from(p).unwrap()
}

/// A soil file of `data/soils/`: `[bekker_reece]` wrapped in `MultiPass` with `[multi_pass]`.
fn soil_file(name: &str) -> MultiPass<BekkerReece> {
    let path = format!("{}/../../data/soils/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let table: toml::Table = toml::from_str(&text).unwrap();
    let br: BekkerReeceParams = table["bekker_reece"].clone().try_into().unwrap();
    let mp: MultiPassParams = table["multi_pass"].clone().try_into().unwrap();
    MultiPass::new(BekkerReece::try_from(br).unwrap(), mp).unwrap()
}

fn tire_file() -> TireParams {
    let path = format!(
        "{}/../../data/tires/p265_70r17.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// V-11.1 per-wheel loads at total torque `t` [N m], written out from V-11.1.
fn v11_loads(c: &Chassis, v_kmh: f64, grade: f64, t: f64) -> (f64, f64) {
    let p = c.params();
    let (ms, mu, a, b) = (
        p.sprung_mass_kg,
        p.unsprung_mass_kg.unwrap(),
        p.cg_to_front_axle_m.unwrap(),
        p.cg_to_rear_axle_m.unwrap(),
    );
    let (g, e, l) = (c.gravity(), p.cg_height_m - 0.4, a + b);
    let (sa, ca) = grade.atan().sin_cos();
    let d = c.drag_n(v_kmh / 3.6);
    let fz_f = (b * ms * g * ca - e * (ms * g * sa + d) - t) / (2.0 * l) + mu * g * ca;
    let fz_r = (a * ms * g * ca + e * (ms * g * sa + d) + t) / (2.0 * l) + mu * g * ca;
    (fz_f, fz_r)
}

/// The rolling radius `R_l` of the slip definition (eq 4), from the tire's parameters and
/// the stated rule — never from a `TireModel` method, so that the bookkeeping check does not
/// reuse the implementation's own radius: `R_u` for a rigid wheel, `R_u − F_z / k_t` with
/// `k_t = k_t0 p_i / p_0` for the flexible tire (deflection from load).
#[derive(Debug, Clone, Copy)]
enum RadiusRule {
    Rigid {
        radius_m: f64,
    },
    Flexible {
        radius_m: f64,
        stiffness_n_per_m: f64,
    },
}

impl RadiusRule {
    const TEST_TIRE: Self = Self::Rigid { radius_m: 0.4 };

    /// The rigid wheel of the shipped tire file.
    fn rigid_file() -> Self {
        Self::Rigid {
            radius_m: tire_file().radius_m,
        }
    }

    /// The flexible tire of the shipped tire file at `inflation_kpa`.
    fn flexible_file(inflation_kpa: f64) -> Self {
        let p = tire_file();
        Self::Flexible {
            radius_m: p.radius_m,
            stiffness_n_per_m: p.flexible.vertical_stiffness_n_per_m * inflation_kpa
                / p.flexible.reference_pressure_kpa,
        }
    }

    fn rolling_radius_m(self, load_n: f64) -> f64 {
        match self {
            Self::Rigid { radius_m } => radius_m,
            Self::Flexible {
                radius_m,
                stiffness_n_per_m,
            } => radius_m - load_n / stiffness_n_per_m,
        }
    }
}

/// Checks the V-11.3 bookkeeping of any steady state: force balance, `T_rear = λ T_tot`,
/// `P = Σ T ω` with `ω = V/(R_l (1 − s))`, wheel torque balance, rear history `max(0, s_f)`.
/// `R_l` comes from the tire's parameters ([`RadiusRule`]), and the reported `R_l` must be it.
fn check_bookkeeping(c: &Chassis, radius: RadiusRule, s: &SteadyState) {
    let (sa, _) = s.slope_rad.sin_cos();
    let resist = s.drag_n + c.total_mass_kg() * c.gravity() * sa;
    let sum_fx = 2.0 * s.axles()[0].wheel.drawbar_pull_n + 2.0 * s.axles()[1].wheel.drawbar_pull_n;
    assert!((sum_fx - resist).abs() < 0.01, "ΣFx {sum_fx} vs {resist}");
    assert!((s.residual_n).abs() < 0.01, "residual {}", s.residual_n);
    let t = s.torque_total_nm;
    assert!((s.axles()[1].torque_nm - s.distribution.shares()[1] * t).abs() <= 1e-12 * t.abs());
    assert!((s.axles()[0].torque_nm + s.axles()[1].torque_nm - t).abs() <= 1e-12 * t.abs());
    assert!(
        (2.0 * s.axles()[1].wheel.drive_torque_nm - s.axles()[1].torque_nm).abs()
            <= 1e-12 * t.abs()
    );
    let mut p = 0.0;
    for w in [&s.axles()[0].wheel, &s.axles()[1].wheel] {
        let r_l = radius.rolling_radius_m(w.load_n);
        assert!(
            (w.rolling_radius_m / r_l - 1.0).abs() < 1e-12,
            "reported R_l {} m vs {r_l} m",
            w.rolling_radius_m
        );
        let omega = s.speed_m_per_s / (r_l * (1.0 - w.slip));
        assert!(
            (w.omega_rad_per_s / omega - 1.0).abs() < 1e-12,
            "ω {} vs {omega}",
            w.omega_rad_per_s
        );
        p += 2.0 * w.drive_torque_nm * omega;
        // The inverted slip balances the wheel: soil torque = drive torque.
        assert!(
            (w.soil_torque_nm - w.drive_torque_nm).abs() < 1e-3,
            "T_s {} vs T_d {}",
            w.soil_torque_nm,
            w.drive_torque_nm
        );
        assert!(w.slip >= -0.8 && w.slip <= c.failure_slip());
    }
    assert!(
        (s.power_w / p - 1.0).abs() < 1e-12,
        "P {} vs {p}",
        s.power_w
    );
    assert!((s.soil_power_w / s.power_w - 1.0).abs() < 1e-6);
    assert_eq!(s.axles()[0].wheel.history.n_passes, 0);
    assert_eq!(s.axles()[1].wheel.history.n_passes, 1);
    assert!(
        (s.axles()[1].wheel.history.previous_slip - s.axles()[0].wheel.slip.max(0.0)).abs() < 1e-15
    );
    assert!(
        (s.slip_difference() - (s.axles()[0].wheel.slip - s.axles()[1].wheel.slip).abs()).abs()
            < 1e-15
    );
    assert!(s.power_w > s.useful_power_w, "η < 1");
}

#[test]
fn v11_1_static_loads_flat_and_fig12_cg() {
    // Zero rolling resistance and no air: the steady torque is 0, the loads are static.
    let tire = TestTire::new(0.0, 5.0);
    for (c, (f, r)) in [
        (common::chassis(), (6644.6, 6481.1)),
        (chassis_fig12(), (7380.4, 5745.4)),
    ] {
        let mut p = c.params().clone();
        p.air_density_kg_per_m3 = 0.0;
        let c = Chassis::try_from(p).unwrap();
        let s = steady_state(
            &c,
            &run(50.0, 25.0, 0.0, 240.0),
            &DirectContact::new(&tire, &NoSoil),
        )
        .unwrap();
        assert!(s.torque_total_nm.abs() < 1e-3, "T {}", s.torque_total_nm);
        assert!(
            (s.axles()[0].wheel.load_n - f).abs() < 0.05,
            "front {}",
            s.axles()[0].wheel.load_n
        );
        assert!(
            (s.axles()[1].wheel.load_n - r).abs() < 0.05,
            "rear {}",
            s.axles()[1].wheel.load_n
        );
        assert!(
            (2.0 * (s.axles()[0].wheel.load_n + s.axles()[1].wheel.load_n)
                - c.total_mass_kg() * c.gravity())
            .abs()
                < 1e-6
        );
    }
}

#[test]
fn t3_closed_form_torque_loads_and_balances_on_the_slope() {
    let c = common::chassis();
    let (mt, g) = (c.total_mass_kg(), c.gravity());
    let (sa, ca) = 0.1f64.atan().sin_cos();
    let d = c.drag_n(25.0 / 3.6);
    // V-15: T_tot = R_u (D + m_t g sin α + f_r m_t g cos α) = 1580.8 N m.
    let closed = 0.4 * (d + mt * g * sa + 0.05 * mt * g * ca);
    assert!((closed - 1580.8).abs() < 0.05);
    let s = steady_state(
        &c,
        &run(50.0, 25.0, 0.1, 240.0),
        &DirectContact::new(&TIRE, &NoSoil),
    )
    .unwrap();
    assert!(
        (s.torque_total_nm / 1580.8 - 1.0).abs() < 1e-3,
        "T {}",
        s.torque_total_nm
    );
    assert!((s.torque_total_nm - closed).abs() < 1e-3);
    // V-11.1 loads with this torque: 6224.5 / 6836.2 N (V-15 T3).
    assert!(
        (s.axles()[0].wheel.load_n - 6224.5).abs() < 0.1,
        "{}",
        s.axles()[0].wheel.load_n
    );
    assert!(
        (s.axles()[1].wheel.load_n - 6836.2).abs() < 0.1,
        "{}",
        s.axles()[1].wheel.load_n
    );
    let (f, r) = v11_loads(&c, 25.0, 0.1, s.torque_total_nm);
    assert!(
        (s.axles()[0].wheel.load_n - f).abs() < 1e-9
            && (s.axles()[1].wheel.load_n - r).abs() < 1e-9
    );
    // Linear test tire: s = T_w / (R_u C_s Fz), Fx = (−f_r + C_s s) Fz.
    for w in [&s.axles()[0].wheel, &s.axles()[1].wheel] {
        let slip = w.drive_torque_nm / (0.4 * 5.0 * w.load_n);
        assert!((w.slip - slip).abs() < 1e-9, "slip {} vs {slip}", w.slip);
        assert!((w.drawbar_pull_n - (-0.05 + 5.0 * slip) * w.load_n).abs() < 1e-5);
        assert!(w.sinkage_m.abs() < 1e-15);
    }
    check_bookkeeping(&c, RadiusRule::TEST_TIRE, &s);
    // For the linear tire the total torque does not depend on the split; the power does.
    for pct in [0.0, 30.0, 100.0] {
        let o = steady_state(
            &c,
            &run(pct, 25.0, 0.1, 240.0),
            &DirectContact::new(&TIRE, &NoSoil),
        )
        .unwrap();
        assert!((o.torque_total_nm - closed).abs() < 1e-3, "{pct}%: {o:?}");
        check_bookkeeping(&c, RadiusRule::TEST_TIRE, &o);
    }
}

#[test]
fn weak_tire_fails_traction_at_the_closed_form_saturation_edge() {
    // C_s = 0.1: a wheel carries at most T(s_max) = R_u C_s s_max Fz (Fx = 0.03 Fz there).
    let tire = TestTire::new(0.05, 0.1);
    let c = common::chassis();
    let s_max = c.failure_slip();
    let k = 2.0 * 0.4 * 0.1 * s_max;
    let l2 = 2.0 * c.wheelbase_m();
    // FWD, flat: T/2 = R_u C_s s_max Fz_f(T) with Fz_f(T) = A − T/(2L).
    let (a_f, _) = v11_loads(&c, 25.0, 0.0, 0.0);
    let t_sat = k * a_f / (1.0 + k / l2);
    let err = steady_state(
        &c,
        &run(0.0, 25.0, 0.0, 240.0),
        &DirectContact::new(&tire, &NoSoil),
    )
    .unwrap_err();
    assert!(
        err.is_infeasible() && err.kind() == "failed_traction",
        "{err}"
    );
    assert_eq!(err.status(), Some(vehicle::Status::FailedTraction));
    let SteadyError::FailedTraction {
        axle,
        torque_total_nm,
        residual_n,
        ..
    } = err
    else {
        panic!("{err:?}")
    };
    assert_eq!(axle, Axle::Front);
    assert!(
        (torque_total_nm - t_sat).abs() < 1e-2,
        "{torque_total_nm} vs {t_sat}"
    );
    // There: front at s_max (Fx = (−f_r + C_s s_max) Fz_f), rear towed at s = 0.
    let (f, r) = v11_loads(&c, 25.0, 0.0, t_sat);
    let resid = 2.0 * (-0.05 + 0.1 * s_max) * f - 2.0 * 0.05 * r - c.drag_n(25.0 / 3.6);
    assert!((residual_n - resid).abs() < 0.05, "{residual_n} vs {resid}");
    assert!(residual_n < 0.0);
    // RWD saturates the rear axle; 50/50 can pull: T_tot = R_u (D + f_r m_t g).
    let err = steady_state(
        &c,
        &run(100.0, 25.0, 0.0, 240.0),
        &DirectContact::new(&tire, &NoSoil),
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            SteadyError::FailedTraction {
                axle: Axle::Rear,
                ..
            }
        ),
        "{err}"
    );
    let s = steady_state(
        &c,
        &run(50.0, 25.0, 0.0, 240.0),
        &DirectContact::new(&tire, &NoSoil),
    )
    .unwrap();
    let closed = 0.4 * (c.drag_n(25.0 / 3.6) + 0.05 * c.total_mass_kg() * c.gravity());
    assert!((s.torque_total_nm - closed).abs() < 1e-3);
    check_bookkeeping(&c, RadiusRule::TEST_TIRE, &s);
    // On the 10 % incline no split of this tire can pull the grade (ΣFx ≤ 0.03 m_t g).
    for pct in [0.0, 50.0, 100.0] {
        let e = steady_state(
            &c,
            &run(pct, 25.0, 0.1, 240.0),
            &DirectContact::new(&tire, &NoSoil),
        )
        .unwrap_err();
        assert!(e.is_infeasible(), "{pct}%: {e}");
    }
    let e = optimal_split(
        &c,
        &run(50.0, 25.0, 0.1, 240.0),
        &DirectContact::new(&tire, &NoSoil),
        &SplitSearch::default(),
    )
    .unwrap_err();
    assert!(
        matches!(e, SteadyError::NoFeasibleDistribution { evaluated: 21 }),
        "{e}"
    );
}

#[test]
fn bad_inputs_and_infeasible_scenarios_are_typed_outcomes() {
    let c = common::chassis();
    // Downhill 30 %: with zero torque the net force pushes the car: it would need brakes.
    let err = steady_state(
        &c,
        &run(50.0, 25.0, -0.3, 240.0),
        &DirectContact::new(&TIRE, &NoSoil),
    )
    .unwrap_err();
    let (sa, ca) = (-0.3f64).atan().sin_cos();
    let (mt, g) = (c.total_mass_kg(), c.gravity());
    let r0 = -0.05 * mt * g * ca - c.drag_n(25.0 / 3.6) - mt * g * sa;
    match err {
        SteadyError::NeedsBraking { residual_n, .. } => {
            assert!((residual_n - r0).abs() < 1e-6, "{residual_n} vs {r0}")
        }
        ref e => panic!("{e:?}"),
    }
    assert_eq!(err.status(), Some(vehicle::Status::NotSteady));
    // A controller limit below the closed-form torque: torque_limit, with R(T_max) in closed form.
    let mut p = c.params().clone();
    p.cruise_control.max_torque_nm = 1000.0;
    let weak = Chassis::try_from(p).unwrap();
    let err = steady_state(
        &weak,
        &run(50.0, 25.0, 0.1, 240.0),
        &DirectContact::new(&TIRE, &NoSoil),
    )
    .unwrap_err();
    let (sa, ca) = 0.1f64.atan().sin_cos();
    let r_max = 1000.0 / 0.4 - (c.drag_n(25.0 / 3.6) + mt * g * sa + 0.05 * mt * g * ca);
    match err {
        SteadyError::TorqueLimit {
            torque_limit_nm,
            residual_n,
            ..
        } => {
            assert!((torque_limit_nm - 1000.0).abs() < 1e-12);
            assert!((residual_n - r_max).abs() < 1e-3, "{residual_n} vs {r_max}");
        }
        ref e => panic!("{e:?}"),
    }
    assert_eq!(err.status(), Some(vehicle::Status::FailedSpeed));
    // Bad run settings (the RunConfig fields are public): typed errors, never a panic.
    let good = run(50.0, 25.0, 0.0, 240.0);
    for (bad, field) in [
        (
            RunConfig {
                target_speed: 0.0,
                ..good
            },
            "target_speed",
        ),
        (
            RunConfig {
                target_speed: f64::NAN,
                ..good
            },
            "target_speed",
        ),
        (
            RunConfig {
                split_rear: 1.5,
                ..good
            },
            "split_rear",
        ),
        (
            RunConfig {
                split_rear: f64::NAN,
                ..good
            },
            "split_rear",
        ),
        (
            RunConfig {
                slope_rad: f64::INFINITY,
                ..good
            },
            "slope_rad",
        ),
    ] {
        match steady_state(&c, &bad, &DirectContact::new(&TIRE, &NoSoil)) {
            Err(SteadyError::InvalidInput { field: f, .. }) => assert_eq!(f, field),
            // A split outside [0, 1] is no distribution.
            Err(SteadyError::Distribution(_)) => assert_eq!(field, "split_rear"),
            other => panic!("{field}: {other:?}"),
        }
    }
    let e = optimal_split(
        &c,
        &good,
        &DirectContact::new(&TIRE, &NoSoil),
        &SplitSearch {
            step_pct: 0.0,
            tol_pct: 0.1,
        },
    )
    .unwrap_err();
    assert!(!e.is_infeasible() && e.kind() == "invalid_input", "{e}");
    // The real rigid wheel on sand up a 60 % grade or at 150 km/h: an outcome, not a panic.
    let soil = soil_file("dry_sand_kphi_g.toml");
    let wheel = common::rigid_wheel();
    let steep = steady_state(
        &c,
        &run(50.0, 25.0, 0.6, 240.0),
        &DirectContact::new(&wheel, &soil),
    );
    let err = steep.unwrap_err();
    assert!(err.is_infeasible(), "{err}");
    match steady_state(
        &c,
        &run(50.0, 150.0, 0.0, 240.0),
        &DirectContact::new(&wheel, &soil),
    ) {
        Ok(s) => check_bookkeeping(&c, RadiusRule::rigid_file(), &s),
        Err(e) => assert!(e.is_infeasible(), "{e}"),
    }
}

#[test]
fn sand_flat_power_has_an_interior_minimum_near_50_pct_and_the_rear_sinks_less() {
    // V-14.2 (k'φ×g reading): minimum power near 50 %, the rear sinks less (multi-pass).
    let c = common::chassis();
    let soil = soil_file("dry_sand_kphi_g.toml");
    let wheel = common::rigid_wheel();
    let cfg = run(50.0, 25.0, 0.0, 240.0);
    let opt = optimal_split(
        &c,
        &cfg,
        &DirectContact::new(&wheel, &soil),
        &SplitSearch::default(),
    )
    .unwrap();
    let pts: Vec<_> = opt.sweep.as_ref().unwrap().feasible().collect();
    for (pct, s) in &pts {
        check_bookkeeping(&c, RadiusRule::rigid_file(), s);
        eprintln!(
            "fig10 {pct:5.1}%: P = {:7.3} kW, Δs = {:.4}, s_f = {:.4}, s_r = {:.4}, \
             z0 f/r = {:.4}/{:.4} m, T = {:.1} N m",
            s.power_w / 1e3,
            s.slip_difference(),
            s.axles()[0].wheel.slip,
            s.axles()[1].wheel.slip,
            s.axles()[0].wheel.sinkage_m,
            s.axles()[1].wheel.sinkage_m,
            s.torque_total_nm
        );
    }
    let p_opt = opt.optimum.power_w;
    eprintln!(
        "fig10 optimum {:.2}% rear, P = {:.3} kW, saved vs 50/50 {:?} W, min Δs at {}%",
        opt.split_rear_pct(),
        p_opt / 1e3,
        opt.power_saved_vs_equal_w,
        opt.min_slip_difference_split_pct()
    );
    // The refined optimum is no worse than any grid point and lies inside the sweep.
    assert!(pts.iter().all(|(_, s)| p_opt <= s.power_w + 1e-9));
    assert!(opt.split_rear_pct() > 0.0 && opt.split_rear_pct() < 100.0);
    assert!(
        (35.0..=65.0).contains(&opt.split_rear_pct()),
        "optimum {}% not near 50 %",
        opt.split_rear_pct()
    );
    // Both 2WD ends are feasible on flat sand (Fig. 10) and dearer than the optimum.
    let end = |k: usize| {
        opt.sweep.as_ref().unwrap().grid[k]
            .result
            .as_ref()
            .unwrap()
            .power_w
    };
    let (p_fwd, p_rwd) = (end(0), end(opt.sweep.as_ref().unwrap().grid.len() - 1));
    assert!(p_fwd > p_opt && p_rwd > p_opt, "{p_fwd} {p_rwd} {p_opt}");
    let saved = opt.power_saved_vs_equal_w.unwrap();
    assert!(
        (0.0..=0.1 * p_opt).contains(&saved),
        "saved {saved} W vs 50/50"
    );
    assert!(p_fwd.max(p_rwd) - p_opt > saved);
    // Multi-pass: the rear wheels sink less than the front wheels at 50/50, and the towed
    // axle of a 2WD run drags at negative slip (compaction resistance, V-10.2).
    let s50 = steady_state(&c, &cfg, &DirectContact::new(&wheel, &soil)).unwrap();
    assert!(
        s50.axles()[1].wheel.sinkage_m < s50.axles()[0].wheel.sinkage_m,
        "{s50:?}"
    );
    let fwd = opt.sweep.as_ref().unwrap().grid[0].result.as_ref().unwrap();
    assert!(fwd.axles()[1].wheel.slip < 0.0 && fwd.axles()[1].wheel.drawbar_pull_n < 0.0);
    let rwd = opt.sweep.as_ref().unwrap().grid[opt.sweep.as_ref().unwrap().grid.len() - 1]
        .result
        .as_ref()
        .unwrap();
    assert!(rwd.axles()[0].wheel.slip < 0.0 && rwd.axles()[0].wheel.drawbar_pull_n < 0.0);
}

#[test]
fn sand_incline_ends_are_infeasible_or_dearer_and_the_optimum_is_inside() {
    let c = common::chassis();
    let soil = soil_file("dry_sand_kphi_g.toml");
    let wheel = common::rigid_wheel();
    let cfg = run(50.0, 25.0, 0.1, 240.0);
    let opt = optimal_split(
        &c,
        &cfg,
        &DirectContact::new(&wheel, &soil),
        &SplitSearch::default(),
    )
    .unwrap();
    for p in &opt.sweep.as_ref().unwrap().grid {
        match &p.result {
            Ok(s) => {
                check_bookkeeping(&c, RadiusRule::rigid_file(), s);
                eprintln!(
                    "fig11 {:5.1}%: P = {:7.3} kW, Δs = {:.4}, Fz f/r = {:.0}/{:.0} N",
                    p.split_rear_pct,
                    s.power_w / 1e3,
                    s.slip_difference(),
                    s.axles()[0].wheel.load_n,
                    s.axles()[1].wheel.load_n
                );
                // Uphill: load transfer to the rear.
                assert!(s.axles()[1].wheel.load_n > s.axles()[0].wheel.load_n);
            }
            Err(e) => {
                eprintln!("fig11 {:5.1}%: {e}", p.split_rear_pct);
                assert!(e.is_infeasible());
            }
        }
    }
    eprintln!(
        "fig11 optimum {:.2}% rear, P = {:.3} kW, saved vs 50/50 {:?} W",
        opt.split_rear_pct(),
        opt.optimum.power_w / 1e3,
        opt.power_saved_vs_equal_w
    );
    assert!(opt.split_rear_pct() > 0.0 && opt.split_rear_pct() < 100.0);
    for k in [0, opt.sweep.as_ref().unwrap().grid.len() - 1] {
        if let Ok(s) = &opt.sweep.as_ref().unwrap().grid[k].result {
            assert!(s.power_w > opt.optimum.power_w);
        }
    }
    // V-14.2: with the k'φ×g reading both ends of the incline sweep fail.
    assert!(
        opt.sweep.as_ref().unwrap().grid[0].result.is_err()
            && opt.sweep.as_ref().unwrap().grid[opt.sweep.as_ref().unwrap().grid.len() - 1]
                .result
                .is_err()
    );
    // The paper: best efficiency with torque biased to the rear.
    assert!(
        opt.split_rear_pct() > 50.0,
        "optimum {}%",
        opt.split_rear_pct()
    );
}

/// V-15 T9 for one split: dynamic run to steady state vs the direct solution, same tire
/// (16-node rigid wheel) on the same soil.
fn t9_case(split_pct: f64, grade: f64) {
    let c = common::chassis();
    let soil = soil_file("dry_sand_kphi_g.toml");
    let wheel: RigidWheel = common::rigid_wheel();
    let cfg = run(split_pct, 25.0, grade, 240.0);
    let t0 = Instant::now();
    let st = steady_state(&c, &cfg, &DirectContact::new(&wheel, &soil)).unwrap();
    let t_steady = t0.elapsed();
    let t0 = Instant::now();
    let contact = DirectContact::new(&wheel, &soil);
    let v = vehicle::Vehicle::new(
        c.clone(),
        cfg,
        vehicle::Distribution::two_axle(cfg.split_rear).unwrap(),
        &contact,
    )
    .unwrap();
    let mut sim = vehicle::Simulation::new(v).unwrap();
    let out =
        vehicle::run_to_outcome(&mut sim, &vehicle::SteadyCriteria::default(), &mut ()).unwrap();
    eprintln!(
        "T9 {split_pct}% grade {grade}: dynamic {:?} at {:.2} s in {:.1} s wall; steady in {:.2} ms",
        out.status,
        out.t_end_s,
        t0.elapsed().as_secs_f64(),
        t_steady.as_secs_f64() * 1e3
    );
    assert_eq!(out.status, vehicle::Status::Steady, "{out:?}");
    let m = &out.means;
    let mean = vehicle::WindowMeans::axle_mean;
    let (s_f, s_r) = (mean(&m.slip, 0), mean(&m.slip, 1));
    let (fz_f, fz_r) = (mean(&m.load_n, 0), mean(&m.load_n, 1));
    eprintln!(
        "T9 {split_pct}% grade {grade}: P {:.1} / {:.1} W, s_f {:.4} / {:.4}, s_r {:.4} / {:.4}, \
         Fz_f {:.1} / {:.1} N, Fz_r {:.1} / {:.1} N (dynamic / steady)",
        m.drive_power_w,
        st.power_w,
        s_f,
        st.axles()[0].wheel.slip,
        s_r,
        st.axles()[1].wheel.slip,
        fz_f,
        st.axles()[0].wheel.load_n,
        fz_r,
        st.axles()[1].wheel.load_n
    );
    assert!((m.drive_power_w / st.power_w - 1.0).abs() <= 0.01);
    assert!((s_f - st.axles()[0].wheel.slip).abs() <= 0.005);
    assert!((s_r - st.axles()[1].wheel.slip).abs() <= 0.005);
    assert!((fz_f / st.axles()[0].wheel.load_n - 1.0).abs() <= 0.015);
    assert!((fz_r / st.axles()[1].wheel.load_n - 1.0).abs() <= 0.015);
}

#[test]
fn t9_fig10_awd_50_dynamic_agrees_with_steady_state() {
    t9_case(50.0, 0.0);
}

#[test]
fn t9_fig10_fwd_dynamic_agrees_with_steady_state() {
    t9_case(0.0, 0.0);
}

#[test]
fn t9_fig10_rwd_dynamic_agrees_with_steady_state() {
    t9_case(100.0, 0.0);
}

#[test]
fn t9_fig11_60_pct_dynamic_agrees_with_steady_state() {
    t9_case(60.0, 0.1);
}

#[test]
fn steady_solve_timing() {
    // Timing only (the criterion bench belongs to the crate's bench file): one solve of the
    // fig10 50 % case with the 16-node and the default 12-node rigid wheel, and one search.
    let c = common::chassis();
    let soil = soil_file("dry_sand_kphi_g.toml");
    let cfg = run(50.0, 25.0, 0.0, 240.0);
    let fine = RigidWheel::from_params(&tire_file()).unwrap();
    for (name, wheel) in [("16 nodes", common::rigid_wheel()), ("12 nodes", fine)] {
        let s = steady_state(&c, &cfg, &DirectContact::new(&wheel, &soil)).unwrap();
        let n = 20;
        let t0 = Instant::now();
        for _ in 0..n {
            std::hint::black_box(
                steady_state(&c, &cfg, &DirectContact::new(&wheel, &soil)).unwrap(),
            );
        }
        let per = t0.elapsed().as_secs_f64() / f64::from(n);
        eprintln!(
            "steady solve ({name}): {:.3} ms per solve, P = {:.4} kW",
            per * 1e3,
            s.power_w / 1e3
        );
        let t0 = Instant::now();
        let o = optimal_split(
            &c,
            &cfg,
            &DirectContact::new(&wheel, &soil),
            &SplitSearch::default(),
        )
        .unwrap();
        eprintln!(
            "optimal split ({name}): {:.1} ms, {:.2}% rear",
            t0.elapsed().as_secs_f64() * 1e3,
            o.split_rear_pct()
        );
    }
}

/// One scenario of V-13 for the report table.
struct Scenario {
    name: &'static str,
    chassis: Chassis,
    v_kmh: f64,
    grade: f64,
    inflation_kpa: f64,
}

/// The optimal split of every V-13 scenario on both sand readings (rigid wheel, default nodes) and
/// on loam (flexible tire), printed as a table; asserts the bookkeeping of every feasible
/// split and the trends that V-14.2 reports for the reference implementation and that follow
/// from the load transfer: the incline and the forward CG move the optimum, under-inflation
/// saves power on loam, the printed sand fails both 2WD ends even on the flat.
#[test]
fn scenario_optima_follow_the_reference_trends() {
    let nominal = common::chassis();
    let sc = |name, chassis: &Chassis, v_kmh, grade, inflation_kpa| Scenario {
        name,
        chassis: chassis.clone(),
        v_kmh,
        grade,
        inflation_kpa,
    };
    let fig12 = chassis_fig12();
    let sand = [
        sc("fig10", &nominal, 25.0, 0.0, 240.0),
        sc("fig11", &nominal, 25.0, 0.1, 240.0),
        sc("fig12", &fig12, 50.0, 0.0, 240.0),
        sc("sand50", &nominal, 50.0, 0.0, 240.0),
    ];
    let loam = [
        sc("fig13", &nominal, 50.0, 0.0, 240.0),
        sc("fig14a", &nominal, 50.0, 0.1, 240.0),
        sc("fig14b", &nominal, 50.0, 0.0, 168.0),
    ];
    let rigid = RigidWheel::from_params(&tire_file()).unwrap();
    type Case<'a> = (
        &'a Scenario,
        &'static str,
        Box<dyn TireModel>,
        RadiusRule,
        MultiPass<BekkerReece>,
    );
    let mut cases: Vec<Case<'_>> = vec![];
    for s in &sand {
        for f in ["dry_sand_kphi_g.toml", "dry_sand.toml"] {
            cases.push((
                s,
                f,
                Box::new(rigid.clone()),
                RadiusRule::rigid_file(),
                soil_file(f),
            ));
        }
    }
    for s in &loam {
        let t = ChanSandu::from_params(&tire_file())
            .unwrap()
            .with_inflation_pa(s.inflation_kpa * 1e3)
            .unwrap();
        cases.push((
            s,
            "moist_loam.toml",
            Box::new(t),
            RadiusRule::flexible_file(s.inflation_kpa),
            soil_file("moist_loam.toml"),
        ));
    }
    let mut found = std::collections::BTreeMap::new();
    for (s, soil_name, tire, radius, soil) in &cases {
        let cfg = run(50.0, s.v_kmh, s.grade, s.inflation_kpa);
        let t0 = Instant::now();
        let o = optimal_split(
            &s.chassis,
            &cfg,
            &DirectContact::new(tire.as_ref(), soil),
            &SplitSearch::default(),
        )
        .unwrap();
        let failed: Vec<_> = o
            .sweep
            .as_ref()
            .unwrap()
            .grid
            .iter()
            .filter(|p| p.result.is_err())
            .map(|p| p.split_rear_pct)
            .collect();
        for p in &o.sweep.as_ref().unwrap().grid {
            match &p.result {
                Ok(st) => {
                    check_bookkeeping(&s.chassis, *radius, st);
                    assert!(o.optimum.power_w <= st.power_w + 1e-9);
                }
                Err(e) => assert!(e.is_infeasible(), "{e}"),
            }
        }
        let pw = |k: usize| {
            o.sweep.as_ref().unwrap().grid[k]
                .result
                .as_ref()
                .map_or("failed".to_owned(), |x| format!("{:.2}", x.power_w / 1e3))
        };
        eprintln!(
            "{:7} {:22} opt {:6.2}% P {:7.3} kW  50/50 {:>7} kW saved {:>6} W  \
             FWD {:>7} RWD {:>7} kW  min Δs at {:4.0}%  failed {:?}  ({:.2} s)",
            s.name,
            soil_name,
            o.split_rear_pct(),
            o.optimum.power_w / 1e3,
            o.power_at_equal_w()
                .map_or("failed".into(), |p| format!("{:.3}", p / 1e3)),
            o.power_saved_vs_equal_w
                .map_or("-".into(), |p| format!("{p:.0}")),
            pw(0),
            pw(o.sweep.as_ref().unwrap().grid.len() - 1),
            o.min_slip_difference_split_pct(),
            failed,
            t0.elapsed().as_secs_f64()
        );
        assert!(o.split_rear_pct() > 0.0 && o.split_rear_pct() < 100.0);
        found.insert((s.name, *soil_name), o);
    }
    let opt = |name, soil| found[&(name, soil)].split_rear_pct();
    let power = |name, soil| found[&(name, soil)].optimum.power_w;
    let ends_fail = |name, soil| {
        let g = &found[&(name, soil)].sweep.as_ref().unwrap().grid;
        g[0].result.is_err() && g[g.len() - 1].result.is_err()
    };
    for soil in ["dry_sand_kphi_g.toml", "dry_sand.toml"] {
        // Uphill the load moves to the rear, and so does the optimum.
        assert!(opt("fig11", soil) > opt("fig10", soil), "{soil}");
        assert!(ends_fail("fig11", soil), "{soil}");
    }
    // V-14.2: the forward CG moves the optimum toward the front (k'φ×g reading).
    assert!(opt("fig12", "dry_sand_kphi_g.toml") < opt("sand50", "dry_sand_kphi_g.toml"));
    // V-14.2: with Table 1 as printed even the flat-sand FWD and RWD fail.
    assert!(ends_fail("fig10", "dry_sand.toml"));
    assert!(!ends_fail("fig10", "dry_sand_kphi_g.toml"));
    // V-14.2: on loam no split fails, on the incline neither.
    for name in ["fig13", "fig14a", "fig14b"] {
        assert!(
            found[&(name, "moist_loam.toml")]
                .sweep
                .as_ref()
                .unwrap()
                .grid
                .iter()
                .all(|p| p.result.is_ok()),
            "{name}"
        );
    }
    assert!(opt("fig14a", "moist_loam.toml") > opt("fig13", "moist_loam.toml"));
    // Under-inflation (168 kPa) reduces the power on loam (V-14.1: ≈ 10 % less than S13).
    assert!(power("fig14b", "moist_loam.toml") < power("fig13", "moist_loam.toml"));
}

/// The roots meet their stated tolerances: each wheel's slip is within [`vehicle::SLIP_TOL`]
/// of the root of `T(s) = T_wheel`, and the total torque within [`vehicle::TORQUE_TOL_NM`] of
/// the root of `R(T_tot)`, with the errors estimated from local slopes. The slip error is
/// `|T_s − T_d| / (dT/ds)`, `dT/ds` by a central difference of the contact at the returned
/// slip. The torque error is `|R| / (dR/dT)`, bounded with a lower bound of `dR/dT`: each
/// N·m of wheel torque adds at least `1/(2 R_u)` N of pull on these soils (the slips are far
/// below the peak of `F_x(s)`), and `R` counts two wheels per axle. Splits 0–100 % on both
/// sand readings, flat and at 10 %; infeasible splits are skipped.
#[test]
fn slips_and_torque_meet_their_tolerances() {
    let c = common::chassis();
    let wheel = common::rigid_wheel();
    let r_u = wheel.radius_m();
    let mut checked = 0;
    for soil_name in ["dry_sand_kphi_g.toml", "dry_sand.toml"] {
        let soil = soil_file(soil_name);
        let contact = DirectContact::new(&wheel, &soil);
        for grade in [0.0, 0.1] {
            for split in (0..=10).map(|k| 10.0 * f64::from(k)) {
                let Ok(s) = steady_state(&c, &run(split, 25.0, grade, 240.0), &contact) else {
                    continue;
                };
                for w in [&s.axles()[0].wheel, &s.axles()[1].wheel] {
                    let h = 1e-6;
                    let torque = |slip: f64| {
                        let q = tire::ContactQuery::new(w.load_n, slip).with_history(w.history);
                        tire::Contact::solve(&contact, &q, None).unwrap().torque_nm
                    };
                    let slope = (torque(w.slip + h) - torque(w.slip - h)) / (2.0 * h);
                    assert!(slope > 0.0, "{soil_name} {split}% {grade}: dT/ds {slope}");
                    let slip_error = (w.soil_torque_nm - w.drive_torque_nm).abs() / slope;
                    assert!(
                        slip_error <= vehicle::SLIP_TOL,
                        "{soil_name} {split}% grade {grade}: slip error {slip_error:e}"
                    );
                }
                let min_slope = 2.0 / (2.0 * r_u);
                let torque_error = s.residual_n.abs() / min_slope;
                assert!(
                    torque_error <= vehicle::TORQUE_TOL_NM,
                    "{soil_name} {split}% grade {grade}: torque error {torque_error:e}"
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 20, "only {checked} feasible cases");
}
