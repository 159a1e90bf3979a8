//! # Rigid wheel (Wong–Reece)
//!
//! A rigid cylinder of radius `R` and width `b` on a [`SoilModel`]: the normal stress rises
//! from zero at the entry angle to a peak at `θ_m` and falls back to zero at the exit angle;
//! the shear stress follows from the shear displacement of each soil element.
//!
//! ## Equations (S-4, S-5)
//! * `θ_m = (c0 + c1|s|) θ_e` (paper eq 7), `θ_b` fixed (0 by default, S-10 (viii)).
//! * Front, `θ_m ≤ θ ≤ θ_e`: `σ = σ_soil(z(θ))` with local sinkage `z(θ) = R(cos θ − cos θ_e)`
//!   (eq 5 for the Reece soil); rear, `θ_b ≤ θ < θ_m`: `σ = σ_soil(z(θ*))`,
//!   `θ* = θ_e − (θ − θ_b)/(θ_m − θ_b)·(θ_e − θ_m)` (eq 6).
//! * Shear displacement (eq 3): `j(θ) = R[(θ_e − θ) − (1 − s)(sin θ_e − sin θ)]`, shear
//!   stress from the soil (eq 2).
//! * `W = bR∫(σ cos θ + τ sin θ)`, `F_x = bR∫(τ cos θ − σ sin θ)`, `T = bR²∫τ` (eqs 13–15)
//!   by composite Gauss–Legendre quadrature on `[θ_b, θ_m]` and `[θ_m, θ_e]`.
//! * `θ_e` from `W(θ_e) = F_z`, the first root from below (S-5); sinkage `z_0 = R(1 − cos θ_e)`.
//!
//! The rear nodes are the mirror images of the front nodes under the affine map `θ ↦ θ*`,
//! so each normal stress is computed once and used twice.
//!
//! ## Parameters
//! Radius and width of the tire file, and its `[rigid]` table ([`crate::RigidParams`]):
//! `c0 ∈ (0, 1)`, `c1 ≥ 0` with `c0 + 0.9c1 < 1`, exit angle in [−30°, 0°].
//!
//! ## Assumptions and limits
//! Steady state, planar; no soil rebound behind the wheel (θ_b = 0); slip in [−0.9, 0.9].
//!
//! ## References
//! Wong, J. Y., Reece, A. R. (1967), Prediction of rigid wheel performance based on the
//! analysis of soil-wheel stresses, Parts I and II, J. Terramechanics 4(1), 4(2);
//! Senatore & Sandu (2011), eqs (1)–(8), (13)–(18).
//!
//! ## Example
//! ```
//! use terrain::{BekkerReece, BekkerReeceParams, ExponentReading};
//! use tire::{ContactQuery, RigidWheel, TireModel};
//! let sand = BekkerReece::try_from(BekkerReeceParams { name: "dry sand".into(),
//!     cohesive_modulus: 34.0, frictional_modulus: 49.68, sinkage_exponent: 0.70,
//!     cohesion_pa: 1150.0, friction_angle_deg: 31.1, shear_modulus_m: 0.015,
//!     unit_weight_n_per_m3: 15696.0, slip_sinkage_n0: 0.8, slip_sinkage_n1: 0.6,
//!     exponent_reading: ExponentReading::SlipSinkage })?;
//! let wheel = RigidWheel::new(0.4, 0.265, 0.4, 0.2, 0.0)?;
//! let sol = wheel.solve(&sand, &ContactQuery::new(7000.0, 0.2), None)?;
//! assert!((sol.vertical_force_n - 7000.0).abs() < 1e-6);
//! assert!(sol.drawbar_pull_n > 0.0 && sol.torque_nm > 0.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use terrain::{ParamError, SoilLoading, SoilModel};

use crate::model::{
    ContactError, ContactQuery, ContactSolution, TireMode, TireModel, WarmStart, validate_query,
};
use crate::params::{TireParams, check, check_theta_m_law};
use crate::quadrature::GaussLegendre;
use crate::solve::{ContactIntegrals, Integrals, RootSearch, solve_entry_angle};

/// Default number of Gauss–Legendre nodes per piece (S-9).
pub const DEFAULT_NODES: usize = 48;
/// Nodes per piece of the coarse screening rule.
pub const COARSE_NODES: usize = 6;

/// One point of a stress distribution along the contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StressSample {
    /// Angle from the downward vertical `θ` \[rad\], positive forward.
    pub theta_rad: f64,
    /// Normal stress `σ` \[Pa\].
    pub normal_stress_pa: f64,
    /// Shear stress `τ` \[Pa\].
    pub shear_stress_pa: f64,
}

impl StressSample {
    /// The stresses `at(θ) = (σ, τ)` at `n_points` (≥ 2) equally spaced angles from `exit`
    /// to `entry` \[rad\], both included.
    pub(crate) fn profile(
        exit: f64,
        entry: f64,
        n_points: usize,
        at: impl Fn(f64) -> (f64, f64),
    ) -> Vec<Self> {
        let n = n_points.max(2);
        (0..n)
            .map(|i| {
                let theta_rad = exit + (entry - exit) * i as f64 / (n - 1) as f64;
                let (normal_stress_pa, shear_stress_pa) = at(theta_rad);
                Self {
                    theta_rad,
                    normal_stress_pa,
                    shear_stress_pa,
                }
            })
            .collect()
    }
}

/// The Wong–Reece rigid wheel (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct RigidWheel {
    radius_m: f64,
    width_m: f64,
    c0: f64,
    c1: f64,
    exit_angle_rad: f64,
    fine: GaussLegendre,
    coarse: GaussLegendre,
    search: RootSearch,
}

impl RigidWheel {
    /// A rigid wheel of radius `radius_m` \[m\] and width `width_m` \[m\] with the `θ_m` law
    /// `(c0 + c1|s|)θ_e` and exit angle `exit_angle_rad` \[rad\] (≤ 0).
    pub fn new(
        radius_m: f64,
        width_m: f64,
        c0: f64,
        c1: f64,
        exit_angle_rad: f64,
    ) -> Result<Self, ParamError> {
        check("radius_m", radius_m, "(0, 5] m", |v| v > 0.0 && v <= 5.0)?;
        check("width_m", width_m, "(0, 5] m", |v| v > 0.0 && v <= 5.0)?;
        check_theta_m_law("theta_m_c0", c0, "theta_m_c1", c1)?;
        check(
            "exit_angle_deg",
            exit_angle_rad.to_degrees(),
            "[-30, 0] deg",
            |v| (-30.0..=0.0).contains(&v),
        )?;
        Ok(Self {
            radius_m,
            width_m,
            c0,
            c1,
            exit_angle_rad,
            fine: GaussLegendre::new(DEFAULT_NODES),
            coarse: GaussLegendre::new(COARSE_NODES),
            search: RootSearch::Fast,
        })
    }

    /// The rigid wheel of a tire file.
    pub fn from_params(p: &TireParams) -> Result<Self, ParamError> {
        p.validate_common()?;
        Self::new(
            p.radius_m,
            p.width_m,
            p.rigid.theta_m_c0,
            p.rigid.theta_m_c1,
            p.rigid.exit_angle_deg.to_radians(),
        )
    }

    /// The same wheel with another radius \[m\] and width \[m\] (e.g. the larger-tire cases
    /// of Fig. 6); errors outside (0, 5] m.
    pub fn with_size(self, radius_m: f64, width_m: f64) -> Result<Self, ParamError> {
        check("radius_m", radius_m, "(0, 5] m", |v| v > 0.0 && v <= 5.0)?;
        check("width_m", width_m, "(0, 5] m", |v| v > 0.0 && v <= 5.0)?;
        Ok(Self {
            radius_m,
            width_m,
            ..self
        })
    }

    /// The same wheel with `n` Gauss–Legendre nodes per piece (default 48).
    #[must_use]
    pub fn with_nodes(mut self, n: usize) -> Self {
        self.fine = GaussLegendre::new(n.max(2));
        self
    }

    /// The same wheel with another entry-angle search strategy.
    #[must_use]
    pub fn with_search(mut self, search: RootSearch) -> Self {
        self.search = search;
        self
    }

    /// Exit angle `θ_b` \[rad\].
    pub fn exit_angle_rad(&self) -> f64 {
        self.exit_angle_rad
    }

    /// `θ_m` \[rad\] for an entry angle and slip (eq 7).
    pub fn max_stress_angle(&self, theta_e: f64, slip: f64) -> f64 {
        (self.c0 + self.c1 * slip.abs()) * theta_e
    }

    fn contact<'a>(&'a self, soil: &'a dyn SoilModel, at: SoilLoading) -> RigidContact<'a> {
        RigidContact {
            wheel: self,
            soil,
            at,
        }
    }

    /// Normal and shear stress at angle `theta_rad` \[rad\] of a solution (zero outside the
    /// contact `[θ_b, θ_e]`).
    pub fn stresses_at(
        &self,
        soil: &dyn SoilModel,
        solution: &ContactSolution,
        theta_rad: f64,
    ) -> Result<StressSample, ContactError> {
        let q = solution.query;
        let at = soil.prepare(SoilLoading::new(self.width_m, q.slip, q.history))?;
        let (sigma, tau) = self
            .contact(soil, at)
            .stresses(theta_rad, solution.entry_angle_rad);
        Ok(StressSample {
            theta_rad,
            normal_stress_pa: sigma,
            shear_stress_pa: tau,
        })
    }

    /// The normal and shear stress at `n_points` equally spaced angles from `θ_b` to `θ_e`
    /// of a solution (Fig. 1). Allocates; not for the force path.
    pub fn stress_profile(
        &self,
        soil: &dyn SoilModel,
        solution: &ContactSolution,
        n_points: usize,
    ) -> Result<Vec<StressSample>, ContactError> {
        let q = solution.query;
        let at = soil.prepare(SoilLoading::new(self.width_m, q.slip, q.history))?;
        let c = self.contact(soil, at);
        let te = solution.entry_angle_rad;
        Ok(StressSample::profile(
            self.exit_angle_rad,
            te,
            n_points,
            |theta| c.stresses(theta, te),
        ))
    }
}

impl TryFrom<&TireParams> for RigidWheel {
    type Error = ParamError;
    fn try_from(p: &TireParams) -> Result<Self, ParamError> {
        Self::from_params(p)
    }
}

/// `cos a − cos b = 2 sin((b + a)/2) sin((b − a)/2)`, without the cancellation of the direct
/// difference when `a` and `b` are small or close.
fn cos_difference(a: f64, b: f64) -> f64 {
    2.0 * (0.5 * (b + a)).sin() * (0.5 * (b - a)).sin()
}

/// One contact solve's fixed data: the wheel, the soil and the prepared loading.
struct RigidContact<'a> {
    wheel: &'a RigidWheel,
    soil: &'a dyn SoilModel,
    at: SoilLoading,
}

impl RigidContact<'_> {
    /// `(σ, τ)` at angle `θ` for entry angle `θ_e` (eqs 5, 6, 3, 2).
    fn stresses(&self, theta: f64, theta_e: f64) -> (f64, f64) {
        let w = self.wheel;
        let r = w.radius_m;
        let tb = w.exit_angle_rad;
        let tm = w.max_stress_angle(theta_e, self.at.slip);
        if theta > theta_e || theta < tb {
            return (0.0, 0.0);
        }
        let theta_star = if theta >= tm {
            theta
        } else {
            theta_e - (theta - tb) / (tm - tb) * (theta_e - tm)
        };
        let sigma = self
            .soil
            .normal_stress((r * cos_difference(theta_star, theta_e)).max(0.0), &self.at);
        let j = r * ((theta_e - theta) - (1.0 - self.at.slip) * (theta_e.sin() - theta.sin()));
        (sigma, self.soil.shear_stress(sigma, j, &self.at))
    }

    /// The integrals (13)–(15) with a given rule.
    fn integrals(&self, rule: &GaussLegendre, theta_e: f64) -> Integrals {
        let w = self.wheel;
        let (r, b, s) = (w.radius_m, w.width_m, self.at.slip);
        let tb = w.exit_angle_rad;
        let tm = w.max_stress_angle(theta_e, s);
        let (sin_e, cos_e) = theta_e.sin_cos();
        let q = 1.0 - s;
        let hf = 0.5 * (theta_e - tm);
        let hr = 0.5 * (tm - tb);
        let (cf, cr) = (tm + hf, tb + hr);
        let (sin_cf, cos_cf) = cf.sin_cos();
        let (sin_cr, cos_cr) = cr.sin_cos();
        let mut acc = [0.0f64; 3];
        // One node of the front piece at angle θ with stress σ, weight wt (already scaled).
        let mut node = |theta: f64, sin_t: f64, cos_t: f64, sigma: f64, wt: f64| {
            // Paper eq (3), closed form for the rigid wheel, then eq (2).
            let j = r * ((theta_e - theta) - q * (sin_e - sin_t));
            let tau = self.soil.shear_stress(sigma, j, &self.at);
            acc[0] += wt * (sigma * cos_t + tau * sin_t);
            acc[1] += wt * (tau * cos_t - sigma * sin_t);
            acc[2] += wt * tau;
        };
        // Local sinkage R(cos θ − cos θ_e) as R(vers θ_e − vers θ), vers x = sin²x/(1 + cos x):
        // two small numbers each to full relative precision, so a shallow contact (θ_e of a
        // few µrad) keeps its sinkage to rounding instead of losing it to 1 − cos cancellation.
        let vers_e = sin_e * sin_e / (1.0 + cos_e);
        let sigma_at = |sin_t: f64, cos_t: f64| {
            let vers_t = sin_t * sin_t / (1.0 + cos_t);
            self.soil
                .normal_stress((r * (vers_e - vers_t)).max(0.0), &self.at)
        };
        // Nodes come in symmetric pairs ±x about each piece's centre, so one sin_cos of the
        // offset serves both (angle addition). Under eq (6) the rear node θ_b + hr(1 − x) maps
        // onto the front node θ_m + hf(1 + x): the two share σ (eq 5 = eq 6 there).
        let nodes = rule.nodes();
        let weights = rule.weights();
        let n = nodes.len();
        for k in n / 2..n {
            let (x, wt) = (nodes[k], weights[k]);
            let (sf, cfo) = (hf * x).sin_cos();
            let (sr, cro) = (hr * x).sin_cos();
            let paired = x > 0.0;
            // Front nodes cf ± hf x and rear nodes cr ± hr x.
            let (sin_fp, cos_fp) = (sin_cf * cfo + cos_cf * sf, cos_cf * cfo - sin_cf * sf);
            let (sin_rm, cos_rm) = (sin_cr * cro - cos_cr * sr, cos_cr * cro + sin_cr * sr);
            let sigma_p = sigma_at(sin_fp, cos_fp);
            node(cf + hf * x, sin_fp, cos_fp, sigma_p, wt * hf);
            node(cr - hr * x, sin_rm, cos_rm, sigma_p, wt * hr);
            if paired {
                let (sin_fm, cos_fm) = (sin_cf * cfo - cos_cf * sf, cos_cf * cfo + sin_cf * sf);
                let (sin_rp, cos_rp) = (sin_cr * cro + cos_cr * sr, cos_cr * cro - sin_cr * sr);
                let sigma_m = sigma_at(sin_fm, cos_fm);
                node(cf - hf * x, sin_fm, cos_fm, sigma_m, wt * hf);
                node(cr + hr * x, sin_rp, cos_rp, sigma_m, wt * hr);
            }
        }
        Integrals {
            w: b * r * acc[0],
            fx: b * r * acc[1],
            t: b * r * r * acc[2],
        }
    }
}

impl ContactIntegrals for RigidContact<'_> {
    fn lower_bound(&self) -> f64 {
        // θ_e must exceed both θ_b and 0 so that θ_b < θ_m < θ_e.
        self.wheel.exit_angle_rad.max(0.0)
    }

    fn monotone(&self) -> bool {
        // For s ≥ 0 and θ_b ≥ 0 every integrand of (13) is non-negative and grows with θ_e.
        self.at.slip >= 0.0 && self.wheel.exit_angle_rad >= 0.0
    }

    fn coarse_w(&self, theta_e: f64) -> f64 {
        self.integrals(&self.wheel.coarse, theta_e).w
    }

    fn integrals_at(&self, theta_e: f64) -> Integrals {
        self.integrals(&self.wheel.fine, theta_e)
    }

    fn soil_name(&self) -> String {
        self.soil.name()
    }
}

impl TireModel for RigidWheel {
    fn solve(
        &self,
        soil: &dyn SoilModel,
        query: &ContactQuery,
        warm: Option<WarmStart>,
    ) -> Result<ContactSolution, ContactError> {
        validate_query(query)?;
        let at = soil.prepare(SoilLoading::new(self.width_m, query.slip, query.history))?;
        let contact = self.contact(soil, at);
        let root = solve_entry_angle(&contact, query.load_n, self.search, warm)?;
        let theta_e = root.theta_e;
        let tm = self.max_stress_angle(theta_e, query.slip);
        let r = self.radius_m;
        let sigma_max = soil.normal_stress((r * cos_difference(tm, theta_e)).max(0.0), &at);
        Ok(ContactSolution {
            mode: TireMode::Rigid,
            query: *query,
            entry_angle_rad: theta_e,
            exit_angle_rad: self.exit_angle_rad,
            max_stress_angle_rad: tm,
            sinkage_m: r * cos_difference(0.0, theta_e),
            vertical_force_n: root.integrals.w,
            drawbar_pull_n: root.integrals.fx,
            torque_nm: root.integrals.t,
            max_normal_stress_pa: sigma_max,
            rolling_radius_m: r,
            deflection_m: 0.0,
            slope_n_per_rad: root.slope,
        })
    }

    fn mode(&self) -> TireMode {
        TireMode::Rigid
    }

    fn radius_m(&self) -> f64 {
        self.radius_m
    }

    fn width_m(&self) -> f64 {
        self.width_m
    }

    fn name(&self) -> String {
        format!(
            "rigid wheel R = {} m, b = {} m",
            self.radius_m, self.width_m
        )
    }
}
