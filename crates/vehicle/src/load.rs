//! The per-wheel vertical load solve of V-10.3: tire spring and soil sinkage in series.
//!
//! `g(F) = F/k_t + z0(F, s(F)) − Δ = 0` on `F ∈ [F_min, F_hi]`, with
//! `s(F) = 1 − V_x/(ω R_l(F))`. A Newton step with the slope remembered from the last
//! accepted solve (secant-updated), safeguarded by the bracket that the evaluations build
//! up (bisection when the step leaves it). A tire failure at a load is treated as "too
//! heavy": the upper end moves below it, which finds the largest load the tire model still
//! solves when the root lies beyond it.

use terrain::PassHistory;
use tire::{Contact, ContactQuery, ContactSolution, WarmStart};

use crate::error::LoadSolveError;

/// Smallest load \[N\] that the vehicle treats as contact (V-6.5): below it the wheel is
/// unloaded.
pub const MIN_LOAD_N: f64 = 10.0;
/// Residual tolerance of the load solve `|g| ≤ 1e-8 m` (V-10.3).
pub const LOAD_TOL_M: f64 = 1e-8;
/// Smallest circumferential speed `ω R_l` \[m/s\] used in the slip (V-5.3 guard).
pub const MIN_WHEEL_SPEED_M_PER_S: f64 = 0.01;
/// Slip range passed to the tire model (V-5.3): the range the tabulated contact covers.
pub const SLIP_RANGE: (f64, f64) = tire::VEHICLE_SLIP_RANGE;
const MAX_ITER: u32 = 60;

/// Warm start for one wheel's load solve: where the last accepted solve ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelHint {
    /// Last accepted load `F_z` \[N\] (0 when unknown or unloaded).
    pub load_n: f64,
    /// Last slope `dg/dF` \[m/N\] of the residual (0 when unknown).
    pub slope_m_per_n: f64,
    /// The tire model's own warm start.
    pub tire: Option<WarmStart>,
}

impl WheelHint {
    /// No warm start.
    pub const NONE: Self = Self {
        load_n: 0.0,
        slope_m_per_n: 0.0,
        tire: None,
    };
}

/// What one wheel's load solve needs.
pub(crate) struct LoadProblem<'a> {
    pub contact: &'a dyn Contact,
    pub history: PassHistory,
    /// Overlap `Δ` \[m\] > 0.
    pub overlap_m: f64,
    /// Contact-frame longitudinal speed of the wheel centre `V_x` \[m/s\].
    pub vx: f64,
    /// Wheel spin `ω` \[rad/s\].
    pub omega: f64,
    /// Tire vertical stiffness `k_t(p)` \[N/m\].
    pub kt: f64,
    /// Upper bracket end `F_hi` \[N\].
    pub f_hi: f64,
}

/// A converged load solve.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LoadSolution {
    pub load_n: f64,
    /// Slip as computed from the kinematics (unclamped).
    pub slip_raw: f64,
    /// Whether the slip was clamped to [`SLIP_RANGE`].
    pub clamped: bool,
    pub contact: ContactSolution,
    pub slope_m_per_n: f64,
}

/// Kinematic slip `s = 1 − V_x/max(ω R_l, 0.01)` (eq 4 with the V-5.3 guard).
pub(crate) fn kinematic_slip(vx: f64, omega: f64, rolling_radius_m: f64) -> f64 {
    1.0 - vx / (omega * rolling_radius_m).max(MIN_WHEEL_SPEED_M_PER_S)
}

impl LoadProblem<'_> {
    fn eval(
        &self,
        f: f64,
        warm: Option<WarmStart>,
    ) -> Result<(f64, f64, bool, ContactSolution), tire::ContactError> {
        let slip_raw = kinematic_slip(self.vx, self.omega, self.contact.rolling_radius_m(f));
        let slip = slip_raw.clamp(SLIP_RANGE.0, SLIP_RANGE.1);
        let q = ContactQuery::new(f, slip).with_history(self.history);
        let sol = self.contact.solve(&q, warm)?;
        let g = f / self.kt + sol.sinkage_m - self.overlap_m;
        let clamped = !(SLIP_RANGE.0..=SLIP_RANGE.1).contains(&slip_raw);
        Ok((g, slip_raw, clamped, sol))
    }

    /// Solves for the load; `Ok(None)` when the wheel carries less than [`MIN_LOAD_N`].
    pub(crate) fn solve(&self, hint: &WheelHint) -> Result<Option<LoadSolution>, LoadSolveError> {
        // z0 ≥ 0, so g(F_min) ≥ F_min/k_t − Δ: a smaller overlap cannot carry F_min.
        if self.overlap_m <= MIN_LOAD_N / self.kt {
            return Ok(None);
        }
        let mut slope = if hint.slope_m_per_n.is_finite() && hint.slope_m_per_n > 0.0 {
            hint.slope_m_per_n
        } else {
            1.0 / self.kt
        };
        let mut f = if hint.load_n.is_finite() && hint.load_n >= MIN_LOAD_N {
            hint.load_n.min(self.f_hi)
        } else {
            (self.kt * self.overlap_m).clamp(MIN_LOAD_N, self.f_hi)
        };
        let mut warm = hint.tire;
        // Bracket: lo has g < 0 when `lo_known`, hi has g > 0 (or a tire failure) when
        // `hi_known`.
        let (mut lo, mut lo_known) = (MIN_LOAD_N, false);
        let (mut hi, mut hi_known) = (self.f_hi, false);
        let mut prev: Option<(f64, f64)> = None;
        let mut last_err = None;
        for _ in 0..MAX_ITER {
            match self.eval(f, warm) {
                Err(e) => {
                    if f <= MIN_LOAD_N || (lo_known && f - lo <= 1e-9 * f) {
                        return Err(LoadSolveError::Tire {
                            load_n: f,
                            overlap_m: self.overlap_m,
                            source: e,
                        });
                    }
                    hi = f;
                    hi_known = true;
                    last_err = Some(e);
                    prev = None;
                    f = 0.5 * (lo + hi);
                    continue;
                }
                Ok((g, slip_raw, clamped, sol)) => {
                    warm = Some(sol.warm_start());
                    if let Some((fp, gp)) = prev {
                        let s = (g - gp) / (f - fp);
                        if s.is_finite() && s > 0.0 {
                            slope = s;
                        }
                    }
                    if g.abs() <= LOAD_TOL_M {
                        return Ok(Some(LoadSolution {
                            load_n: f,
                            slip_raw,
                            clamped,
                            contact: sol,
                            slope_m_per_n: slope,
                        }));
                    }
                    if g < 0.0 {
                        if f >= self.f_hi {
                            return Err(LoadSolveError::Overloaded {
                                max_load_n: self.f_hi,
                                overlap_m: self.overlap_m,
                                residual_m: g,
                            });
                        }
                        lo = f;
                        lo_known = true;
                    } else {
                        if f <= MIN_LOAD_N {
                            return Ok(None);
                        }
                        hi = f;
                        hi_known = true;
                    }
                    prev = Some((f, g));
                    let newton = f - g / slope;
                    f = if newton > lo && newton < hi {
                        newton
                    } else if newton <= lo && !lo_known {
                        lo
                    } else if newton >= hi && !hi_known {
                        hi
                    } else {
                        0.5 * (lo + hi)
                    };
                }
            }
        }
        match last_err {
            Some(e) if hi - lo <= 1e-6 * hi => Err(LoadSolveError::Tire {
                load_n: hi,
                overlap_m: self.overlap_m,
                source: e,
            }),
            _ => Err(LoadSolveError::NoConvergence {
                iterations: MAX_ITER,
                lo_n: lo,
                hi_n: hi,
            }),
        }
    }
}
