//! # Automatic rigid/flexible choice (S-7.1, optional rule)
//!
//! The paper: a tire "can be approximated as a rigid wheel if the pressure distribution along
//! the contact patch does not exceed the carcass stiffness" (plus the inflation pressure).
//! [`AutoTire`] applies that rule per contact: it solves the rigid wheel first and keeps it
//! when the rigid wheel's peak normal stress stays at or below `p_i + p_c`; otherwise it
//! solves the flexible tire. Each solution records the mode it was solved in
//! ([`crate::ContactSolution::mode`]).
//!
//! ## One rolling radius
//! The slip is an input, so the radius that defines it must be known before the mode is.
//! An [`AutoTire`] therefore refers its slip to one radius in **both** modes, the loaded
//! radius of the flexible tire `R_l = R_u − δ(F_z)` (a function of the load alone), and every
//! solution reports it ([`TireModel::rolling_radius_m`] returns the same number). Where the
//! tire deforms, the contact is the Chan–Sandu tire's own, slip and all. A rigid-mode
//! contact is the rigid wheel of radius `R_u` at the same wheel kinematics: with
//! `V = (1 − s) ω R_l` its own slip is `s_r = 1 − (1 − s) R_l / R_u`; the pressure rule is
//! evaluated on that contact, and drawbar pull, torque and sinkage are its. The efficiency
//! `η_t = F_x (1 − s) R_l / T = F_x V/(ω T)` is the same physical number either way. Where
//! `s_r` leaves the rigid model's slip range `[−0.9, 0.9]` (driving slips near 0.9) the solve
//! is an [`ContactError::InvalidQuery`] naming `s_r`; where the deflection reaches the radius
//! the tire has no loaded radius and the solve is the flexible tire's
//! [`ContactError::InvalidShape`].
//!
//! This is **not** the default for the paper's results: with Table 1 the rule does not
//! reproduce the paper's statements (the rigid wheel's peak stresses on sand and loam overlap
//! and stay below 240 kPa for most loads and slips), so the soil file's declared mode is used
//! there (docs/model.md, "The automatic rigid/flexible rule").
//!
//! ## Parameters
//! Those of the rigid wheel and the flexible tire of the same tire file; the threshold is the
//! inflation pressure plus the carcass pressure `p_c` (`flexible.carcass_pressure_kpa`, 0 by
//! default: not in the paper).
//!
//! ## References
//! Senatore & Sandu (2011), Sec. 2.3 ("a tire can be approximated as a rigid wheel if the
//! pressure distribution along the contact patch does not exceed the carcass stiffness").
//!
//! ## Example
//! ```
//! use terrain::{BekkerReece, BekkerReeceParams, ExponentReading};
//! use tire::{AutoTire, ContactQuery, TireMode, TireModel};
//! let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/tires/p265_70r17.toml"))?;
//! let tire = AutoTire::from_params(&toml::from_str(&text)?)?;
//! // The k'φ × g sand: the rigid wheel's peak pressure (258 kPa at 7 kN, s = 0.2, S-11)
//! // exceeds the 240 kPa inflation pressure, so the carcass deforms.
//! let sand = BekkerReece::try_from(BekkerReeceParams { name: "dry sand (k'phi x g)".into(),
//!     cohesive_modulus: 34.0, frictional_modulus: 487.3608, sinkage_exponent: 0.70,
//!     cohesion_pa: 1150.0, friction_angle_deg: 31.1, shear_modulus_m: 0.015,
//!     unit_weight_n_per_m3: 15696.0, slip_sinkage_n0: 0.8, slip_sinkage_n1: 0.6,
//!     exponent_reading: ExponentReading::SlipSinkage })?;
//! let sol = tire.solve(&sand, &ContactQuery::new(7000.0, 0.2), None)?;
//! assert_eq!(sol.mode, TireMode::Flexible);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use terrain::{ParamError, SoilModel};

use crate::flexible::ChanSandu;
use crate::model::{
    ContactError, ContactQuery, ContactSolution, MAX_SLIP, SLIP_RANGE_TEXT, TireMode, TireModel,
    WarmStart, validate_query,
};
use crate::params::TireParams;
use crate::rigid::RigidWheel;

/// The pressure rule (S-7.1) over a rigid wheel and a flexible tire of the same size.
#[derive(Debug, Clone, PartialEq)]
pub struct AutoTire {
    rigid: RigidWheel,
    flexible: ChanSandu,
}

impl AutoTire {
    /// The rule over a rigid wheel and a flexible tire (of the same size, normally).
    pub fn new(rigid: RigidWheel, flexible: ChanSandu) -> Self {
        Self { rigid, flexible }
    }

    /// Both behaviours of a tire file.
    pub fn from_params(p: &TireParams) -> Result<Self, ParamError> {
        Ok(Self {
            rigid: RigidWheel::from_params(p)?,
            flexible: ChanSandu::from_params(p)?,
        })
    }

    /// The pressure above which the tire deforms, `p_i + p_c` \[Pa\].
    pub fn threshold_pa(&self) -> f64 {
        self.flexible.inflation_pa() + self.flexible.carcass_pressure_pa()
    }

    /// The rigid behaviour.
    pub fn rigid(&self) -> &RigidWheel {
        &self.rigid
    }

    /// The flexible behaviour.
    pub fn flexible(&self) -> &ChanSandu {
        &self.flexible
    }

    /// The rigid wheel's own slip `s_r = 1 − (1 − s) R_l/R_u` at the wheel kinematics of
    /// slip `slip` referred to `R_l = R_u − δ(F_z)` (module docs, "One rolling radius").
    pub fn rigid_slip(&self, load_n: f64, slip: f64) -> f64 {
        1.0 - (1.0 - slip) * self.flexible.rolling_radius_m(load_n) / self.rigid.radius_m()
    }
}

impl TireModel for AutoTire {
    fn solve(
        &self,
        soil: &dyn SoilModel,
        query: &ContactQuery,
        warm: Option<WarmStart>,
    ) -> Result<ContactSolution, ContactError> {
        validate_query(query)?;
        let r_l = self.flexible.rolling_radius_m(query.load_n);
        if r_l.is_nan() || r_l <= 0.0 {
            // Deflection past the radius: no loaded radius, the flexible model says why.
            return self.flexible.solve(soil, query, warm);
        }
        let slip_r = self.rigid_slip(query.load_n, query.slip);
        if !(-MAX_SLIP..=MAX_SLIP).contains(&slip_r) {
            return Err(ContactError::InvalidQuery {
                field: "rigid-mode slip (1 - (1 - s) (R_u - delta) / R_u)",
                value: slip_r,
                range: SLIP_RANGE_TEXT,
            });
        }
        // A warm start is only meaningful for the behaviour it came from; entry angles of the
        // two models are close but their lower bounds differ, and the search re-checks it.
        let rigid_query = ContactQuery {
            slip: slip_r,
            ..*query
        };
        match self.rigid.solve(soil, &rigid_query, warm) {
            Ok(sol) if sol.max_normal_stress_pa <= self.threshold_pa() => Ok(ContactSolution {
                query: *query,
                rolling_radius_m: r_l,
                ..sol
            }),
            // Above the threshold, or buried as a rigid wheel: the carcass deforms.
            Ok(_) | Err(ContactError::Buried { .. }) => self.flexible.solve(soil, query, warm),
            Err(e) => Err(e),
        }
    }

    /// Both behaviours have the lateral model, with one `j_y = V_y (θ_e − θ)/ω` (the rigid
    /// mode's slip is referred to `R_u`, so `R_u (1 − s_r) = R_l (1 − s)`).
    fn lateral(&self) -> bool {
        true
    }

    /// The behaviour tried first; each solution records the one actually used.
    fn mode(&self) -> TireMode {
        TireMode::Rigid
    }

    fn radius_m(&self) -> f64 {
        self.rigid.radius_m()
    }

    fn width_m(&self) -> f64 {
        self.rigid.width_m()
    }

    /// `R_u − δ(F_z)` in both modes (module docs, "One rolling radius"): the radius of the
    /// slip definition and of every solution's `rolling_radius_m`.
    fn rolling_radius_m(&self, load_n: f64) -> f64 {
        self.flexible.rolling_radius_m(load_n)
    }

    fn name(&self) -> String {
        format!(
            "automatic rigid/flexible tire (threshold {} kPa)",
            self.threshold_pa() * 1e-3
        )
    }
}
