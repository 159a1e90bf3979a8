//! Attitude kinematics (V-1.2, V-5.1): the direction-cosine matrix of the yaw–pitch–roll
//! Euler angles and the Euler-angle rates of eq (26).

use nalgebra::{Matrix3, Vector3};

/// Direction-cosine matrix `C` (earth → body, `v_B = C v_E`) of yaw `psi`, pitch `theta`,
/// roll `phi` \[rad\], rotation order yaw → pitch → roll (V-1.2).
pub fn dcm(psi: f64, theta: f64, phi: f64) -> Matrix3<f64> {
    let (sps, cps) = psi.sin_cos();
    let (sth, cth) = theta.sin_cos();
    let (sph, cph) = phi.sin_cos();
    Matrix3::new(
        cth * cps,
        cth * sps,
        -sth,
        sph * sth * cps - cph * sps,
        sph * sth * sps + cph * cps,
        sph * cth,
        cph * sth * cps + sph * sps,
        cph * sth * sps - sph * cps,
        cph * cth,
    )
}

/// Euler angles `(ψ, θ, φ)` \[rad\] of a direction-cosine matrix (inverse of [`dcm`] for
/// `|θ| < π/2`).
pub fn euler_from_dcm(c: &Matrix3<f64>) -> (f64, f64, f64) {
    let theta = (-c[(0, 2)]).clamp(-1.0, 1.0).asin();
    let psi = c[(0, 1)].atan2(c[(0, 0)]);
    let phi = c[(1, 2)].atan2(c[(2, 2)]);
    (psi, theta, phi)
}

/// Euler-angle rates `(ψ̇, θ̇, φ̇)` \[rad/s\] for body rates `omega = (p, q, r)` \[rad/s\] at pitch
/// `theta` and roll `phi` \[rad\] (paper eq 26; singular only at `|θ| = π/2`).
pub fn euler_rates(theta: f64, phi: f64, omega: &Vector3<f64>) -> (f64, f64, f64) {
    let (p, q, r) = (omega.x, omega.y, omega.z);
    let (sph, cph) = phi.sin_cos();
    let (sth, cth) = theta.sin_cos();
    let a = q * sph + r * cph;
    let psi_dot = a / cth;
    let theta_dot = q * cph - r * sph;
    let phi_dot = p + a * sth / cth;
    (psi_dot, theta_dot, phi_dot)
}
