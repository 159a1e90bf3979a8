//! Classical fixed-step Runge–Kutta 4 over stack vectors (V-12.1).

use nalgebra::SVector;

/// A system `ẏ = f(t, y)` for the integrator. Evaluation may fail (e.g. a contact solve);
/// the error is passed through.
pub trait Dynamics<const N: usize> {
    /// Error of a failed evaluation.
    type Error;
    /// Writes `ẏ` at time `t` \[s\] and state `y` into `dy`.
    fn derivative(
        &mut self,
        t: f64,
        y: &SVector<f64, N>,
        dy: &mut SVector<f64, N>,
    ) -> Result<(), Self::Error>;
}

/// One classical RK4 step of size `dt` \[s\] from `(t, y)`; returns `y(t + dt)`. No heap.
pub fn rk4_step<const N: usize, D: Dynamics<N>>(
    sys: &mut D,
    t: f64,
    y: &SVector<f64, N>,
    dt: f64,
) -> Result<SVector<f64, N>, D::Error> {
    let mut k1 = SVector::<f64, N>::zeros();
    sys.derivative(t, y, &mut k1)?;
    rk4_finish(sys, t, y, dt, &k1)
}

/// The stages 2–4 of an RK4 step whose first stage `k1 = f(t, y)` is already known.
pub fn rk4_finish<const N: usize, D: Dynamics<N>>(
    sys: &mut D,
    t: f64,
    y: &SVector<f64, N>,
    dt: f64,
    k1: &SVector<f64, N>,
) -> Result<SVector<f64, N>, D::Error> {
    let mut k2 = SVector::<f64, N>::zeros();
    let mut k3 = SVector::<f64, N>::zeros();
    let mut k4 = SVector::<f64, N>::zeros();
    let h2 = 0.5 * dt;
    sys.derivative(t + h2, &(y + k1 * h2), &mut k2)?;
    sys.derivative(t + h2, &(y + k2 * h2), &mut k3)?;
    sys.derivative(t + dt, &(y + k3 * dt), &mut k4)?;
    Ok(y + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0))
}
