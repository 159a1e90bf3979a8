//! # Contacts: a tire bound to the soil it rolls on
//!
//! A [`TireModel`] answers for any soil it is handed; a vehicle wheel, a sweep or a table
//! always asks about one soil. A [`Contact`] is that pairing: query in, solution out, no soil
//! argument. The vehicle, its steady-state solver and the optimal-split finder take contacts,
//! so a tabulated contact ([`crate::TabulatedContact`]) is just another contact, built from a
//! direct one, and nothing has to recognise which soil a table belongs to.
//!
//! [`DirectContact`] is the plain pairing. It is generic over how it holds its parts, so the
//! same type binds borrowed models (`DirectContact::new(&wheel, &soil)`, for a test or a
//! short-lived solve) or shared ones (`Arc<dyn TireModel>`, `Arc<dyn SoilModel>`, for a run
//! that outlives its loader).
//!
//! ## Example
//! ```
//! use terrain::{BekkerReece, BekkerReeceParams, ExponentReading};
//! use tire::{Contact, ContactQuery, DirectContact, RigidWheel};
//! let sand = BekkerReece::try_from(BekkerReeceParams { name: "dry sand (k'phi x g)".into(),
//!     cohesive_modulus: 34.0, frictional_modulus: 487.3608, sinkage_exponent: 0.70,
//!     cohesion_pa: 1150.0, friction_angle_deg: 31.1, shear_modulus_m: 0.015,
//!     unit_weight_n_per_m3: 15696.0, slip_sinkage_n0: 0.8, slip_sinkage_n1: 0.6,
//!     exponent_reading: ExponentReading::SlipSinkage })?;
//! let wheel = RigidWheel::new(0.4, 0.265, 0.4, 0.2, 0.0)?;
//! let contact = DirectContact::new(&wheel, &sand);
//! let sol = contact.solve(&ContactQuery::new(7000.0, 0.2), None)?;
//! assert!((sol.vertical_force_n - 7000.0).abs() <= 7000.0 * 1e-6);
//! assert_eq!(contact.rolling_radius_m(7000.0), 0.4);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::fmt::Debug;
use std::sync::Arc;

use terrain::SoilModel;

use crate::model::{ContactError, ContactQuery, ContactSolution, TireModel, WarmStart};

/// A tire bound to the soil it rolls on: solves steady-state contact queries on that soil.
///
/// Implementations are pure, like [`TireModel`]: warm starts travel as data. The rolling
/// radius is the bound tire's ([`TireModel::rolling_radius_m`]), and every solution reports it.
/// A query with a slip angle on a tire without a lateral model ([`TireModel::lateral`]) is
/// refused with [`ContactError::NoLateralModel`].
pub trait Contact: Debug + Send + Sync {
    /// Solves `query` on the bound soil, optionally starting from `warm` (which changes only
    /// the cost, never the root).
    fn solve(
        &self,
        query: &ContactQuery,
        warm: Option<WarmStart>,
    ) -> Result<ContactSolution, ContactError>;

    /// The bound tire model.
    fn tire(&self) -> &dyn TireModel;

    /// The bound soil model.
    fn soil(&self) -> &dyn SoilModel;

    /// Rolling radius `R_l` \[m\] of the slip definition under vertical load `load_n` \[N\]
    /// (the bound tire's).
    fn rolling_radius_m(&self, load_n: f64) -> f64 {
        self.tire().rolling_radius_m(load_n)
    }

    /// Undeformed radius `R_u` \[m\] of the bound tire.
    fn radius_m(&self) -> f64 {
        self.tire().radius_m()
    }

    /// A short human-readable name: the tire's and the soil's.
    fn name(&self) -> String {
        format!("{} on {}", self.tire().name(), self.soil().name())
    }
}

/// The direct contact: every query is solved by the tire model on the soil.
#[derive(Debug, Clone)]
pub struct DirectContact<T, S> {
    tire: T,
    soil: S,
}

impl<T: TireModel, S: SoilModel> DirectContact<T, S> {
    /// Binds `tire` to `soil` (each held by value, reference, `Box` or `Arc`).
    pub const fn new(tire: T, soil: S) -> Self {
        Self { tire, soil }
    }

    /// The bound tire, as held.
    pub fn bound_tire(&self) -> &T {
        &self.tire
    }

    /// The bound soil, as held.
    pub fn bound_soil(&self) -> &S {
        &self.soil
    }
}

/// A direct contact over shared models, as a run or a table holds one.
pub type SharedContact = DirectContact<Arc<dyn TireModel>, Arc<dyn SoilModel>>;

impl<T: TireModel, S: SoilModel> Contact for DirectContact<T, S> {
    fn solve(
        &self,
        query: &ContactQuery,
        warm: Option<WarmStart>,
    ) -> Result<ContactSolution, ContactError> {
        // A tire without a lateral model would answer a slip angle as if it were zero.
        if query.slip_angle_rad != 0.0 && !self.tire.lateral() {
            return Err(ContactError::NoLateralModel {
                model: self.tire.name(),
                slip_angle_rad: query.slip_angle_rad,
            });
        }
        self.tire.solve(&self.soil, query, warm)
    }

    fn tire(&self) -> &dyn TireModel {
        &self.tire
    }

    fn soil(&self) -> &dyn SoilModel {
        &self.soil
    }
}

macro_rules! forward_contact {
    ($($ptr:ty),*) => {$(
        impl<C: Contact + ?Sized> Contact for $ptr {
            fn solve(
                &self,
                query: &ContactQuery,
                warm: Option<WarmStart>,
            ) -> Result<ContactSolution, ContactError> {
                (**self).solve(query, warm)
            }
            fn tire(&self) -> &dyn TireModel {
                (**self).tire()
            }
            fn soil(&self) -> &dyn SoilModel {
                (**self).soil()
            }
            fn rolling_radius_m(&self, load_n: f64) -> f64 {
                (**self).rolling_radius_m(load_n)
            }
            fn radius_m(&self) -> f64 {
                (**self).radius_m()
            }
            fn name(&self) -> String {
                (**self).name()
            }
        }
    )*};
}

forward_contact!(&C, Box<C>, Arc<C>);
