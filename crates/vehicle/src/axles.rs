//! Axles: the `[[axle]]` tables of a vehicle file, their validation, and the torque
//! distribution over them.
//!
//! A vehicle has 2 to [`MAX_AXLES`] axles, listed front to back. Each has its position along
//! the body (from the sprung CG, positive forward), its suspension stiffness and damping per
//! wheel, the unsprung mass per wheel and its static load on flat hard ground. The static
//! loads must carry the weight and balance the pitch moment about the sprung CG (the loader
//! checks both, to [`BALANCE_TOL_N`] and [`BALANCE_TOL_NM`]); each wheel's suspension preload
//! follows from them. A two-axle file without `[[axle]]` tables derives the same quantities
//! from its front and rear keys, as it always has.
//!
//! Why at most five: an axle runs on soil that every axle ahead of it has passed over, and
//! Holm's multi-pass fit (the soil history every wheel is given) covers at most four earlier
//! passes.

use serde::{Deserialize, Serialize};

use crate::error::{ParamError, check};

/// Fewest axles a vehicle has.
pub const MIN_AXLES: usize = 2;

/// Most axles a vehicle has: the last one runs on soil four passes have compacted, the end
/// of the range of Holm's multi-pass fit.
pub const MAX_AXLES: usize = 5;

/// Tolerance of the static force balance `Σ S_k = m_t g` \[N\].
pub const BALANCE_TOL_N: f64 = 1.0;

/// Tolerance of the static moment balance about the sprung CG \[N m\].
pub const BALANCE_TOL_NM: f64 = 1.0;

/// One `[[axle]]` table of a vehicle file (raw, file units; validated into an [`Axle`]).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct AxleParams {
    /// Position of the axle along the body from the sprung CG `x_k` \[m\], positive forward,
    /// in [-10, 10]. Axles are listed front to back, so positions decrease.
    pub position_m: f64,
    /// Suspension spring rate per wheel `k_k` \[N/m\], in (0, 1e7].
    pub spring_n_per_m: f64,
    /// Suspension damping per wheel `c_k` [N s/m], in [0, 1e6].
    pub damper_n_s_per_m: f64,
    /// Unsprung mass per wheel `m_u,k` \[kg\], in (0, 1e4].
    pub unsprung_mass_kg: f64,
    /// Static load of the axle (both wheels) at rest on flat hard ground, at the tire's
    /// reference pressure, `S_k` \[N\], in (0, 1e7].
    pub static_load_n: f64,
}

/// A validated axle, SI units (see [`AxleParams`] for each quantity).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axle {
    /// `x_k` \[m\], positive forward of the sprung CG.
    pub position_m: f64,
    /// `k_k` \[N/m\] per wheel.
    pub spring_n_per_m: f64,
    /// `c_k` [N s/m] per wheel.
    pub damper_n_s_per_m: f64,
    /// `m_u,k` \[kg\] per wheel.
    pub unsprung_mass_kg: f64,
    /// `S_k` \[N\], both wheels, flat hard ground.
    pub static_load_n: f64,
    /// Suspension preload per wheel `F0_k = S_k/2 − m_u,k g` \[N\]: the sprung load each of the
    /// axle's springs carries at rest on flat hard ground.
    pub preload_n: f64,
    /// Design travel `σ̄_k` \[m\]: the suspension travel at which the spring carries `F0_k`.
    /// With three or more axles the tire deflections `S_k/(2 k_t0)` at rest need not lie on a
    /// straight line along the body; `σ̄_k` is each one's distance from the least-squares
    /// line through them, so that at rest on flat hard ground (at the tire's reference
    /// pressure) every axle carries its static load. Zero for two axles.
    pub design_travel_m: f64,
}

/// Why the axles of a vehicle file are not a vehicle. Every variant names the axle (1-based,
/// in file order) and carries the numbers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AxleError {
    /// Fewer than [`MIN_AXLES`] or more than [`MAX_AXLES`] axles.
    #[error(
        "a vehicle has {min} to {max} axles, this one has {count} (the last axle runs on soil \
         every axle ahead has passed, and Holm's multi-pass fit covers at most {passes} passes)",
        min = MIN_AXLES,
        max = MAX_AXLES,
        passes = MAX_AXLES - 1
    )]
    Count {
        /// Number of `[[axle]]` tables.
        count: usize,
    },
    /// A value of one axle is out of range.
    #[error("axle {axle}: {source}")]
    Field {
        /// The axle, 1-based.
        axle: usize,
        /// The field, value and range.
        source: ParamError,
    },
    /// An axle is not behind the one listed before it.
    #[error(
        "axle {axle} at position_m = {position_m} m is not behind axle {} at {previous_m} m: \
         list the axles front to back, each at its own position",
        axle - 1
    )]
    OutOfOrder {
        /// The axle, 1-based.
        axle: usize,
        /// Its position \[m\].
        position_m: f64,
        /// The position of the axle before it \[m\].
        previous_m: f64,
    },
    /// Two neighbouring axles are closer than the wheel diameter: their wheels would overlap.
    #[error(
        "axles {} and {axle} are {spacing_m:.3} m apart, less than the wheel diameter \
         {diameter_m:.3} m: their wheels overlap",
        axle - 1
    )]
    Overlapping {
        /// The rear axle of the pair, 1-based.
        axle: usize,
        /// Their spacing \[m\].
        spacing_m: f64,
        /// The wheel diameter `2 R_u` \[m\].
        diameter_m: f64,
    },
    /// An axle's static load does not carry its own unsprung masses.
    #[error(
        "axle {axle}: static_load_n = {static_load_n} N does not carry its two unsprung masses \
         ({unsprung_weight_n:.1} N): the suspension preload would not be positive"
    )]
    NoPreload {
        /// The axle, 1-based.
        axle: usize,
        /// Its static load \[N\].
        static_load_n: f64,
        /// Weight of its two unsprung masses \[N\].
        unsprung_weight_n: f64,
    },
    /// The static loads do not balance the weight and the pitch moment about the sprung CG.
    #[error(
        "the static loads do not balance the vehicle: they sum to {load_sum_n:.3} N against a \
         weight of {weight_n:.3} N (tolerance {tol_n} N), and leave {moment_nm:.3} N m of pitch \
         moment about the sprung CG (tolerance {tol_nm} N m)",
        tol_n = BALANCE_TOL_N,
        tol_nm = BALANCE_TOL_NM
    )]
    Unbalanced {
        /// `Σ S_k` \[N\].
        load_sum_n: f64,
        /// `m_t g` \[N\].
        weight_n: f64,
        /// `Σ S_k x_k − 2 g Σ m_u,k x_k` \[N m\].
        moment_nm: f64,
    },
    /// A two-axle key and `[[axle]]` tables both given, or neither.
    #[error("{0}")]
    Layout(&'static str),
    /// A two-axle vehicle given in `[[axle]]` tables with different unsprung masses per axle:
    /// the two-axle model has one unsprung mass per corner.
    #[error(
        "a two-axle vehicle has one unsprung mass per corner; the axles give {front_kg} kg and \
         {rear_kg} kg"
    )]
    UnequalUnsprung {
        /// Front axle's unsprung mass per wheel \[kg\].
        front_kg: f64,
        /// Rear axle's \[kg\].
        rear_kg: f64,
    },
}

impl AxleError {
    /// The axle the error is about (1-based) and the field in its table, when the error is
    /// about one value of one axle.
    pub fn axle_field(&self) -> Option<(usize, &'static str)> {
        match self {
            Self::Field { axle, source } => Some((*axle, source.field())),
            Self::OutOfOrder { axle, .. } | Self::Overlapping { axle, .. } => {
                Some((*axle, "position_m"))
            }
            Self::NoPreload { axle, .. } => Some((*axle, "static_load_n")),
            _ => None,
        }
    }
}

/// Validates the `[[axle]]` tables of a vehicle with sprung mass `m_s` \[kg\] under gravity
/// `g` \[m/s²\].
pub(crate) fn validate(params: &[AxleParams], m_s: f64, g: f64) -> Result<Vec<Axle>, AxleError> {
    if !(MIN_AXLES..=MAX_AXLES).contains(&params.len()) {
        return Err(AxleError::Count {
            count: params.len(),
        });
    }
    let mut axles = Vec::with_capacity(params.len());
    for (i, p) in params.iter().enumerate() {
        let axle = i + 1;
        let field = |source| AxleError::Field { axle, source };
        let position_m = check("position_m", p.position_m, "[-10, 10] m", |x| {
            (-10.0..=10.0).contains(&x)
        })
        .map_err(field)?;
        let spring = check("spring_n_per_m", p.spring_n_per_m, "(0, 1e7] N/m", |x| {
            x > 0.0 && x <= 1e7
        })
        .map_err(field)?;
        let damper = check(
            "damper_n_s_per_m",
            p.damper_n_s_per_m,
            "[0, 1e6] N s/m",
            |x| (0.0..=1e6).contains(&x),
        )
        .map_err(field)?;
        let m_u = check("unsprung_mass_kg", p.unsprung_mass_kg, "(0, 1e4] kg", |x| {
            x > 0.0 && x <= 1e4
        })
        .map_err(field)?;
        let load = check("static_load_n", p.static_load_n, "(0, 1e7] N", |x| {
            x > 0.0 && x <= 1e7
        })
        .map_err(field)?;
        if let Some(prev) = axles.last().map(|a: &Axle| a.position_m)
            && position_m >= prev
        {
            return Err(AxleError::OutOfOrder {
                axle,
                position_m,
                previous_m: prev,
            });
        }
        let preload = 0.5 * load - m_u * g;
        if preload <= 0.0 {
            return Err(AxleError::NoPreload {
                axle,
                static_load_n: load,
                unsprung_weight_n: 2.0 * m_u * g,
            });
        }
        axles.push(Axle {
            position_m,
            spring_n_per_m: spring,
            damper_n_s_per_m: damper,
            unsprung_mass_kg: m_u,
            static_load_n: load,
            preload_n: preload,
            design_travel_m: 0.0,
        });
    }
    let unsprung: f64 = axles.iter().map(|a| 2.0 * a.unsprung_mass_kg).sum();
    let weight = (m_s + unsprung) * g;
    let load_sum: f64 = axles.iter().map(|a| a.static_load_n).sum();
    // The unsprung weights act at their axles; the sprung weight at the CG (no moment).
    let moment: f64 = axles
        .iter()
        .map(|a| (a.static_load_n - 2.0 * a.unsprung_mass_kg * g) * a.position_m)
        .sum();
    if (load_sum - weight).abs() > BALANCE_TOL_N || moment.abs() > BALANCE_TOL_NM {
        return Err(AxleError::Unbalanced {
            load_sum_n: load_sum,
            weight_n: weight,
            moment_nm: moment,
        });
    }
    Ok(axles)
}

/// Sets each axle's design travel `σ̄_k` for the tire stiffness `kt0` \[N/m\] at the tire's
/// reference pressure (see [`Axle::design_travel_m`]); two axles keep 0 exactly.
pub(crate) fn set_design_travel(axles: &mut [Axle], kt0: f64) {
    if axles.len() <= 2 {
        return;
    }
    let n = axles.len() as f64;
    let deflection = |a: &Axle| a.static_load_n / (2.0 * kt0);
    let (sx, sd) = axles.iter().fold((0.0, 0.0), |(x, d), a| {
        (x + a.position_m, d + deflection(a))
    });
    let (sxx, sxd) = axles.iter().fold((0.0, 0.0), |(xx, xd), a| {
        (
            xx + a.position_m * a.position_m,
            xd + a.position_m * deflection(a),
        )
    });
    let slope = (n * sxd - sx * sd) / (n * sxx - sx * sx);
    let c0 = (sd - slope * sx) / n;
    for a in axles {
        a.design_travel_m = deflection(a) - (c0 + slope * a.position_m);
    }
}

/// Checks that neighbouring axles are at least a wheel diameter `2 r_u` apart (the tire is
/// known only when a vehicle is bound to its contacts).
pub fn check_spacing(axles: &[Axle], r_u: f64) -> Result<(), AxleError> {
    for (i, pair) in axles.windows(2).enumerate() {
        let spacing = pair[0].position_m - pair[1].position_m;
        if spacing < 2.0 * r_u {
            return Err(AxleError::Overlapping {
                axle: i + 2,
                spacing_m: spacing,
                diameter_m: 2.0 * r_u,
            });
        }
    }
    Ok(())
}

/// Tolerance on the sum of a distribution's percentages \[%\].
pub const DISTRIBUTION_SUM_TOL_PCT: f64 = 1e-6;

/// The share of the total drive torque each axle gets, front to back, each split equally
/// between its two wheels: a point on the simplex. Built with [`Distribution::from_pct`] (a
/// scenario's `distribution_pct`) or [`Distribution::from_shares`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Distribution {
    shares: [f64; MAX_AXLES],
    len: usize,
}

/// Why a torque distribution is not one.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DistributionError {
    /// The distribution has a different number of entries than the vehicle has axles.
    #[error("distribution_pct has {entries} entries for a vehicle with {axles} axles")]
    Length {
        /// Entries given.
        entries: usize,
        /// Axles of the vehicle.
        axles: usize,
    },
    /// An entry is negative or not finite.
    #[error("distribution_pct: axle {axle} gets {value} %, outside [0, 100] %")]
    Entry {
        /// The axle, 1-based.
        axle: usize,
        /// The entry \[%\].
        value: f64,
    },
    /// The entries do not sum to 100 %.
    #[error("distribution_pct sums to {sum} %, not 100 %")]
    Sum {
        /// The sum \[%\].
        sum: f64,
    },
}

impl Distribution {
    /// A distribution from percentages per axle, front to back, for a vehicle with `axles`
    /// axles: each in [0, 100], summing to 100 within [`DISTRIBUTION_SUM_TOL_PCT`]. The shares
    /// are kept as given (divided by 100), not renormalised.
    pub fn from_pct(pct: &[f64], axles: usize) -> Result<Self, DistributionError> {
        if pct.len() != axles || !(MIN_AXLES..=MAX_AXLES).contains(&axles) {
            return Err(DistributionError::Length {
                entries: pct.len(),
                axles,
            });
        }
        let mut shares = [0.0; MAX_AXLES];
        for (i, &p) in pct.iter().enumerate() {
            if !(p.is_finite() && (0.0..=100.0).contains(&p)) {
                return Err(DistributionError::Entry {
                    axle: i + 1,
                    value: p,
                });
            }
            shares[i] = p / 100.0;
        }
        let sum: f64 = pct.iter().sum();
        if (sum - 100.0).abs() > DISTRIBUTION_SUM_TOL_PCT {
            return Err(DistributionError::Sum { sum });
        }
        Ok(Self { shares, len: axles })
    }

    /// A distribution from shares in [0, 1] summing to 1 (same rules as [`Self::from_pct`]).
    pub fn from_shares(shares: &[f64]) -> Result<Self, DistributionError> {
        let mut pct = [0.0; MAX_AXLES];
        let n = shares.len().min(MAX_AXLES);
        for (p, s) in pct.iter_mut().zip(shares) {
            *p = s * 100.0;
        }
        if shares.len() > MAX_AXLES {
            return Err(DistributionError::Length {
                entries: shares.len(),
                axles: MAX_AXLES,
            });
        }
        // Shares within a rounding of [0, 1] (a projection's) are the bounds.
        let mut exact = [0.0; MAX_AXLES];
        for (e, s) in exact.iter_mut().zip(shares) {
            *e = if (-1e-12..0.0).contains(s) {
                0.0
            } else if (1.0..1.0 + 1e-12).contains(s) {
                1.0
            } else {
                *s
            };
        }
        let shares = &exact[..n];
        let mut d = Self::from_pct(&pct[..n], n)?;
        // Keep the shares exactly as given.
        d.shares[..n].copy_from_slice(shares);
        Ok(d)
    }

    /// Equal shares over `axles` axles.
    pub fn equal(axles: usize) -> Result<Self, DistributionError> {
        let pct = [100.0 / axles.max(1) as f64; MAX_AXLES];
        let n = axles.min(MAX_AXLES);
        let mut d = Self::from_pct(&pct[..n], axles)?;
        d.shares[..n].fill(1.0 / axles as f64);
        Ok(d)
    }

    /// The two-axle distribution of a rear share `λ` in [0, 1].
    pub fn two_axle(split_rear: f64) -> Result<Self, DistributionError> {
        Self::from_shares(&[1.0 - split_rear, split_rear])
    }

    /// The shares, front to back, each in [0, 1], summing to 1.
    pub fn shares(&self) -> &[f64] {
        &self.shares[..self.len]
    }

    /// The shares in percent.
    pub fn pct(&self) -> impl Iterator<Item = f64> + '_ {
        self.shares().iter().map(|s| s * 100.0)
    }

    /// Number of axles.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Always false: a distribution has at least two axles.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

impl std::fmt::Display for Distribution {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("[")?;
        for (i, p) in self.pct().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            write!(f, "{p:.1}")?;
        }
        f.write_str("] %")
    }
}
