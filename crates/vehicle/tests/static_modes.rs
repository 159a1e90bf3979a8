//! V-15 T1 (static equilibrium) and T2 (modes) on the rigid test soil with `Fx = T = 0`,
//! `C_α = 0`, at rest on flat ground.
#![allow(clippy::unwrap_used)] // tests

mod common;

use common::{NoSoil, TestTire};
use nalgebra::DMatrix;
use tire::DirectContact;
use vehicle::state::{self as ix, State};
use vehicle::{Chassis, Simulation, Vehicle};

const SOIL: NoSoil = NoSoil;
const TIRE: TestTire = TestTire {
    radius_m: 0.4,
    f_r: 0.0,
    c_s: 0.0,
    nan_torque_above_load_n: None,
};
/// The test tire bound to the test soil, for runs that outlive their function.
static CONTACT: DirectContact<&TestTire, &NoSoil> = DirectContact::new(&TIRE, &SOIL);

fn chassis(dampers: bool) -> Chassis {
    let mut p = common::vehicle_params();
    p.lateral.cornering_stiffness_n_per_rad = 0.0;
    if !dampers {
        p.damper_front_n_s_per_m = Some(0.0);
        p.damper_rear_n_s_per_m = Some(0.0);
    }
    Chassis::try_from(p).unwrap()
}

fn sim(dampers: bool) -> Simulation<'static> {
    let v = Vehicle::new(
        chassis(dampers),
        common::run(50.0, 0.0, 0.0, 0.0),
        vehicle::Distribution::two_axle(common::run(50.0, 0.0, 0.0, 0.0).split_rear).unwrap(),
        &CONTACT,
    )
    .unwrap();
    Simulation::new(v).unwrap()
}

/// The static equilibrium: Newton on `(Z, θ, σ_f, σ_r)` (left = right) from the V-12.2 pose,
/// residuals `(ẇ, q̇, σ̈_f, σ̈_r)`, finite-difference Jacobian.
fn equilibrium() -> State {
    let s = sim(true);
    let mut y = *s.state();
    let set = |y: &mut State, x: &[f64; 4]| {
        y[ix::Z] = x[0];
        y[ix::THETA] = x[1];
        y[ix::SIGMA] = x[2];
        y[ix::SIGMA + 1] = x[2];
        y[ix::SIGMA + 2] = x[3];
        y[ix::SIGMA + 3] = x[3];
    };
    let res = |y: &State| {
        let d = s.derivative_at(y).unwrap();
        nalgebra::Vector4::new(d[ix::W], d[ix::Q], d[ix::SIGMA_DOT], d[ix::SIGMA_DOT + 2])
    };
    let mut x = [y[ix::Z], y[ix::THETA], 0.0, 0.0];
    for _ in 0..20 {
        set(&mut y, &x);
        let r0 = res(&y);
        if r0.norm() < 1e-12 {
            break;
        }
        let mut jac = nalgebra::Matrix4::<f64>::zeros();
        for c in 0..4 {
            let mut xp = x;
            xp[c] += 1e-7;
            let mut yp = y;
            set(&mut yp, &xp);
            jac.set_column(c, &((res(&yp) - r0) / 1e-7));
        }
        let dx = jac.lu().solve(&(-r0)).unwrap();
        for c in 0..4 {
            x[c] += dx[c];
        }
    }
    set(&mut y, &x);
    y
}

#[test]
fn t1_pose_derivative_and_static_equilibrium() {
    let s = sim(true);
    let dy = s.derivative();
    // At the V-12.2 pose only the pitch accelerates (−2.77e-4 rad/s², ±1 %).
    assert!(
        (dy[ix::Q] / -2.77e-4 - 1.0).abs() < 0.01,
        "q_dot = {:e}",
        dy[ix::Q]
    );
    for k in [ix::U, ix::V, ix::P, ix::R] {
        assert!(dy[k].abs() < 1e-6, "d{k} = {:e}", dy[k]);
    }

    let y = equilibrium();
    let mut s = sim(true);
    s.set_state(y).unwrap();
    let dy = s.derivative();
    for k in [ix::U, ix::V, ix::W, ix::P, ix::Q, ix::R] {
        assert!(dy[k].abs() < 1e-9, "acceleration {k} = {:e}", dy[k]);
    }
    for i in 0..4 {
        assert!(dy[ix::SIGMA_DOT + i].abs() < 1e-9);
    }
    let theta = y[ix::THETA];
    assert!((theta / -2.097e-4 - 1.0).abs() < 0.005, "theta = {theta:e}");
    assert!(
        (y[ix::SIGMA] / -1.03e-5 - 1.0).abs() < 0.02,
        "sigma_f = {:e}",
        y[ix::SIGMA]
    );
    assert!(
        (y[ix::SIGMA + 2] / 1.23e-5 - 1.0).abs() < 0.02,
        "sigma_r = {:e}",
        y[ix::SIGMA + 2]
    );
    let w = &s.evaluation().wheels();
    assert!(
        (w[0].load_n - 6644.90).abs() < 0.05,
        "Fz_f = {}",
        w[0].load_n
    );
    assert!(
        (w[2].load_n - 6480.88).abs() < 0.05,
        "Fz_r = {}",
        w[2].load_n
    );
    let sum: f64 = w.iter().map(|w| w.load_n).sum();
    assert!((sum - 26_251.56).abs() < 0.01, "sum Fz = {sum}");
}

/// Eigenvalues of the finite-difference Jacobian of the vertical/pitch/roll subsystem.
fn modes(s: &Simulation<'_>, y0: &State) -> Vec<(f64, f64)> {
    let dofs: Vec<usize> = [ix::Z, ix::THETA, ix::PHI, ix::W, ix::P, ix::Q]
        .into_iter()
        .chain((0..4).map(ix::sigma))
        .chain((0..4).map(ix::sigma_dot))
        .collect();
    let n = dofs.len();
    let mut jac = DMatrix::<f64>::zeros(n, n);
    for (c, &k) in dofs.iter().enumerate() {
        let h = 1e-7;
        let mut yp = *y0;
        yp[k] += h;
        let mut ym = *y0;
        ym[k] -= h;
        let fp = s.derivative_at(&yp).unwrap();
        let fm = s.derivative_at(&ym).unwrap();
        for (r, &kr) in dofs.iter().enumerate() {
            jac[(r, c)] = (fp[kr] - fm[kr]) / (2.0 * h);
        }
    }
    let mut out: Vec<(f64, f64)> = jac
        .complex_eigenvalues()
        .iter()
        .filter(|l| l.im > 1e-6)
        .map(|l| {
            let wn = l.norm();
            (wn / (2.0 * std::f64::consts::PI), -l.re / wn)
        })
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a / b - 1.0).abs() <= rel
}

#[test]
fn t2_mode_frequencies_and_damping() {
    let y0 = equilibrium();
    let mut s = sim(false);
    s.set_state(y0).unwrap();
    let undamped = modes(&s, &y0);
    assert_eq!(undamped.len(), 7, "{undamped:?}");
    let f: Vec<f64> = undamped.iter().map(|m| m.0).collect();
    // Pitch–bounce 0.896 / 0.960 Hz, roll 1.082 Hz (0.971 would mean the wrong roll arm).
    for (got, want) in f[..3].iter().zip([0.896, 0.960, 1.082]) {
        assert!(close(*got, want, 0.01), "body modes {f:?}");
    }
    // Wheel hop 12.95 Hz (rear, two) and 13.04 Hz (front, two).
    for (got, want) in f[3..].iter().zip([12.95, 12.95, 13.04, 13.04]) {
        assert!(close(*got, want, 0.01), "hop modes {f:?}");
    }
    for m in &undamped {
        assert!(m.1.abs() < 1e-3, "undamped mode has damping {m:?}");
    }

    let mut s = sim(true);
    s.set_state(y0).unwrap();
    let damped = modes(&s, &y0);
    assert_eq!(damped.len(), 7, "{damped:?}");
    for (got, (fw, zw)) in damped[..3]
        .iter()
        .zip([(0.924, 0.43), (0.976, 0.31), (1.123, 0.48)])
    {
        assert!(
            close(got.0, fw, 0.01) && (got.1 - zw).abs() < 0.01,
            "damped body {damped:?}"
        );
    }
    for m in &damped[3..] {
        assert!(
            (12.58 * 0.99..=12.91 * 1.01).contains(&m.0),
            "hop {damped:?}"
        );
        assert!((0.37..=0.49).contains(&m.1), "hop damping {damped:?}");
    }
}
