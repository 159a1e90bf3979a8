//! V-15 T5: eq (26) integrated with RK4 reproduces the exact attitude for constant body rates.
#![allow(clippy::unwrap_used)] // tests

use nalgebra::{Rotation3, SVector, Vector3};
use vehicle::integrate::{Dynamics, rk4_step};
use vehicle::kinematics::{dcm, euler_from_dcm, euler_rates};

struct Euler(Vector3<f64>);

impl Dynamics<3> for Euler {
    type Error = std::convert::Infallible;
    fn derivative(
        &mut self,
        _t: f64,
        y: &SVector<f64, 3>,
        dy: &mut SVector<f64, 3>,
    ) -> Result<(), Self::Error> {
        let (psi_dot, theta_dot, phi_dot) = euler_rates(y[1], y[2], &self.0);
        dy[0] = psi_dot;
        dy[1] = theta_dot;
        dy[2] = phi_dot;
        Ok(())
    }
}

fn wrap(a: f64) -> f64 {
    (a + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI
}

#[test]
fn t5_euler_rates_match_exact_rotation() {
    let omega = Vector3::new(0.1, 0.05, 0.2);
    let mut sys = Euler(omega);
    let mut y = SVector::<f64, 3>::zeros();
    let dt = 1e-3;
    let mut max_err: f64 = 0.0;
    for k in 1..=10_000 {
        y = rk4_step(&mut sys, 0.0, &y, dt).unwrap();
        if k % 500 == 0 {
            let t = k as f64 * dt;
            // Ċ = −[ω]× C with C(0) = I  ⇒  C(t) = exp(−[ω]× t).
            let c = Rotation3::new(-omega * t).into_inner();
            let (psi, theta, phi) = euler_from_dcm(&c);
            for (a, b) in [(y[0], psi), (y[1], theta), (y[2], phi)] {
                max_err = max_err.max(wrap(a - b).abs());
            }
        }
    }
    assert!(max_err < 1e-8, "max Euler-angle error {max_err:e} rad");
}

#[test]
fn dcm_is_orthonormal_and_round_trips() {
    let c = dcm(0.3, -0.2, 0.1);
    assert!((c * c.transpose() - nalgebra::Matrix3::identity()).norm() < 1e-14);
    let (psi, theta, phi) = euler_from_dcm(&c);
    assert!((psi - 0.3).abs() < 1e-14 && (theta + 0.2).abs() < 1e-14 && (phi - 0.1).abs() < 1e-14);
    // Positive pitch is nose up: the body x axis points up (−Z) in the earth frame.
    let nose = dcm(0.0, 0.1, 0.0).transpose() * Vector3::x();
    assert!(nose.z < 0.0);
}
