//! Mobility maps (docs/model.md, "Mobility maps"): whether a vehicle goes, at what power
//! and with which split, with how much traction reserve, over a grid of soil × grade ×
//! speed × inflation, and its gradeability.
//!
//! * A **point** is one vehicle, soil, grade, target speed, inflation and split policy.
//! * A **group** is one vehicle, soil, inflation, speed and policy (for a fixed-split list,
//!   one split): its points are the grades. The gradeability is a property of a group, so a
//!   group is the unit of work and of sharding: one shard computes a group whole, and no
//!   state crosses from one point to another (each solve starts cold), so the rows do not
//!   depend on how the groups are shared out.
//! * Point ids: `group_id · n_grades + grade index`; group ids in the order vehicle, soil,
//!   inflation, speed, split.
//! * **Copies**: where the inflation pressure provably cannot change a group's answer, the
//!   group is computed once, at its first inflation, and its rows are copied to the other
//!   inflations ([`MapSpec::copy_sources`]). That holds for a two-axle vehicle on the rigid
//!   wheel (a soil whose `tire_mode` is `rigid`) or on a user tire: neither contact depends on
//!   the pressure, and the two-axle steady state, its traction reserve and so the
//!   gradeability read the run's pressure nowhere else (its loads are statically determinate;
//!   the tire stiffness `k_t(p)` enters only the time simulation). It does not hold with
//!   three or more axles, whose loads depend on the series stiffness
//!   `k_k k_t(p) / (k_k + k_t(p))`, nor for `tire_mode` `flexible` or `auto`. A class of
//!   copies is sharded whole, so a shard never computes a group it does not own.
//!
//! Every point is solved by [`vehicle::mobility`] on the tabulated contact of its tire,
//! soil and inflation ([`ContactCache`]); its tables are solved on demand and give the
//! same answers whichever run solved a line first, so the rows are also independent of the
//! number of threads.

use std::sync::Arc;

use rayon::prelude::*;
use vehicle::{
    Chassis, Distribution, Mobility, RunConfig, RunParams, SteadyError, SteadyState, mobility,
    steady_state,
};

use tire::TireChoice;
use tire::roots::golden_section;

use super::models::{Soil, TireFile, TireSpec};
use super::vehicle::{ContactCache, EngineError, VehicleTire};

/// Width to which a gradeability is bisected \[percentage points\]: half the 0.1 pp
/// accuracy the map promises, so that the reported grade `+ 0.1` is past the bracket.
pub const GRADEABILITY_WIDTH_PCT: f64 = 0.05;

/// The steepest grade a map evaluates \[%\] (`tan α ≤ 1`, the vehicle model's range).
pub const MAX_GRADE_PCT: f64 = 100.0;

/// How a two-axle point's torque split is chosen (a vehicle with more axles runs the
/// distributions listed for it, [`MapVehicle::distributions`]).
#[derive(Debug, Clone, PartialEq)]
pub enum SplitPolicy {
    /// Each split of the list is its own group (rear-axle share \[%\]).
    Fixed(Vec<f64>),
    /// Power is the minimum-power split's; reserve and gradeability are the maximum over
    /// splits. Both are searched on the grid `0, step, …, 100 %`, then refined by a
    /// golden-section search between the best grid point's neighbours down to `tol_pct`.
    Optimal {
        /// Grid step \[%\].
        step_pct: f64,
        /// Golden-section tolerance \[%\].
        tol_pct: f64,
    },
}

impl SplitPolicy {
    /// `fixed` or `optimal`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Fixed(_) => "fixed",
            Self::Optimal { .. } => "optimal",
        }
    }
}

/// One vehicle of a map.
#[derive(Debug, Clone)]
pub struct MapVehicle {
    /// The vehicle file stem.
    pub name: String,
    /// The validated chassis.
    pub chassis: Chassis,
    /// With three or more axles, the torque distributions to evaluate, each its own group
    /// (the map's split policy is for two axles); empty for two axles.
    pub distributions: Vec<Distribution>,
}

/// A validated map: what to evaluate.
#[derive(Debug, Clone)]
pub struct MapSpec {
    /// The map's name (its file stem).
    pub name: String,
    /// The vehicles.
    pub vehicles: Vec<MapVehicle>,
    /// The tire all vehicles run on.
    pub tire: TireFile,
    /// The soils.
    pub soils: Vec<Soil>,
    /// Grades \[%\] (`100 tan α`), increasing, in `[0, 100]`.
    pub grades_pct: Vec<f64>,
    /// Target speeds \[km/h\], increasing.
    pub speeds_kmh: Vec<f64>,
    /// Inflation pressures \[kPa\], increasing.
    pub inflations_kpa: Vec<f64>,
    /// The split policy.
    pub policy: SplitPolicy,
}

/// One group: a vehicle, soil, inflation, speed and policy (indices into the [`MapSpec`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Group {
    /// Group id.
    pub id: u32,
    /// Index into [`MapSpec::vehicles`].
    pub vehicle: usize,
    /// Index into [`MapSpec::soils`].
    pub soil: usize,
    /// Index into [`MapSpec::inflations_kpa`].
    pub inflation: usize,
    /// Index into [`MapSpec::speeds_kmh`].
    pub speed: usize,
    /// How its splits are chosen.
    pub policy: GroupPolicy,
}

/// The split policy of one group.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GroupPolicy {
    /// This split \[%\].
    Fixed(f64),
    /// This distribution over three or more axles.
    Distribution(Distribution),
    /// [`SplitPolicy::Optimal`] with this grid step and tolerance \[%\].
    Optimal {
        /// Grid step \[%\].
        step_pct: f64,
        /// Golden-section tolerance \[%\].
        tol_pct: f64,
    },
}

impl GroupPolicy {
    /// `fixed`, `optimal` or `distribution`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Fixed(_) => "fixed",
            Self::Optimal { .. } => "optimal",
            Self::Distribution(_) => "distribution",
        }
    }

    /// The fixed split \[%\], if any.
    pub fn fixed_split_pct(self) -> Option<f64> {
        match self {
            Self::Fixed(s) => Some(s),
            Self::Optimal { .. } | Self::Distribution(_) => None,
        }
    }

    /// The fixed distribution, if any.
    pub fn distribution(self) -> Option<Distribution> {
        match self {
            Self::Distribution(d) => Some(d),
            Self::Fixed(_) | Self::Optimal { .. } => None,
        }
    }
}

impl MapSpec {
    /// The groups, in id order.
    pub fn groups(&self) -> Vec<Group> {
        let splits: Vec<GroupPolicy> = match &self.policy {
            SplitPolicy::Fixed(v) => v.iter().copied().map(GroupPolicy::Fixed).collect(),
            &SplitPolicy::Optimal { step_pct, tol_pct } => {
                vec![GroupPolicy::Optimal { step_pct, tol_pct }]
            }
        };
        let mut out = Vec::new();
        for (vehicle, v) in self.vehicles.iter().enumerate() {
            let policies: Vec<GroupPolicy> = if v.chassis.axle_count() == 2 {
                splits.clone()
            } else {
                v.distributions
                    .iter()
                    .copied()
                    .map(GroupPolicy::Distribution)
                    .collect()
            };
            for soil in 0..self.soils.len() {
                for inflation in 0..self.inflations_kpa.len() {
                    for speed in 0..self.speeds_kmh.len() {
                        for &policy in &policies {
                            out.push(Group {
                                id: out.len() as u32,
                                vehicle,
                                soil,
                                inflation,
                                speed,
                                policy,
                            });
                        }
                    }
                }
            }
        }
        out
    }

    /// The most axles of a vehicle of the map.
    pub fn max_axles(&self) -> usize {
        self.vehicles
            .iter()
            .map(|v| v.chassis.axle_count())
            .max()
            .unwrap_or(2)
    }

    /// Number of points.
    pub fn n_points(&self) -> usize {
        self.groups().len() * self.grades_pct.len()
    }

    /// The id of the point of `group` at grade index `grade`.
    pub fn point_id(&self, group: u32, grade: usize) -> u32 {
        group * self.grades_pct.len() as u32 + grade as u32
    }

    /// Whether the inflation pressure cannot change `group`'s rows (module docs, "Copies"):
    /// a two-axle vehicle on the rigid wheel, or on a user tire.
    pub fn inflation_changes_nothing(&self, group: &Group) -> bool {
        self.vehicles[group.vehicle].chassis.axle_count() == 2
            && match &self.tire.model {
                TireSpec::Pair(_) => self.soils[group.soil].tire_mode() == TireChoice::Rigid,
                // A user tire is used as it is: the pressure enters only the tire stiffness.
                TireSpec::Model(_) => true,
            }
    }

    /// For every group, in id order, the id of the group whose rows it takes: its own id
    /// when it is computed, else the first inflation of its vehicle, soil, speed and policy
    /// whose run settings are valid ([`MapSpec::inflation_changes_nothing`]). A group
    /// whose own settings are not valid is computed (and fails as it would alone).
    pub fn copy_sources(&self) -> Vec<u32> {
        let groups = self.groups();
        let valid = |g: &Group| {
            let split = g.policy.fixed_split_pct().unwrap_or(50.0);
            let grade = self.grades_pct.first().copied().unwrap_or(0.0);
            RunConfig::try_from(run_params(self, g, split, grade)).is_ok()
        };
        groups
            .iter()
            .map(|g| {
                if g.inflation == 0 || !self.inflation_changes_nothing(g) || !valid(g) {
                    return g.id;
                }
                // Within a vehicle, ids run over soil, inflation, speed, policy: one
                // inflation step is `n_speeds · n_policies` ids.
                let n_policies = match &self.policy {
                    SplitPolicy::Fixed(v) => v.len(),
                    SplitPolicy::Optimal { .. } => 1,
                } as u32;
                let stride = self.speeds_kmh.len() as u32 * n_policies;
                (0..g.inflation)
                    .map(|j| &groups[(g.id - (g.inflation - j) as u32 * stride) as usize])
                    .find(|c| {
                        (c.vehicle, c.soil, c.speed) == (g.vehicle, g.soil, g.speed)
                            && c.policy == g.policy
                            && valid(c)
                    })
                    .map_or(g.id, |c| c.id)
            })
            .collect()
    }

    /// The groups of each of `n_shards` shards, each in id order: the classes of groups
    /// that share their rows ([`MapSpec::copy_sources`]; a computed group alone is a class
    /// of one), in the order of their computed group, dealt out in turn, so that the shards
    /// differ by at most one computed group and no shard computes a group for another.
    pub fn shards(&self, n_shards: usize) -> Vec<Vec<u32>> {
        let n_shards = n_shards.max(1);
        let sources = self.copy_sources();
        let mut out = vec![Vec::new(); n_shards];
        // The shard of each computed group (a source is its own source, and comes first).
        let mut shard_of = vec![0; sources.len()];
        let mut classes = 0;
        for (id, &src) in sources.iter().enumerate() {
            if src as usize == id {
                shard_of[id] = classes % n_shards;
                classes += 1;
            }
            let shard = shard_of[src as usize];
            out[shard].push(id as u32);
        }
        out
    }

    /// The groups shard `shard` of `n_shards` owns ([`MapSpec::shards`]; none when `shard`
    /// is not below `n_shards`).
    pub fn shard_groups(&self, shard: usize, n_shards: usize) -> Vec<u32> {
        self.shards(n_shards)
            .into_iter()
            .nth(shard)
            .unwrap_or_default()
    }
}

/// The evaluation of one point (or one grade of a gradeability search).
#[derive(Debug, Clone, PartialEq)]
pub struct Assessment {
    /// `go`, or why not: `slip_limit`, `torque_cap`, `wheel_lift`, `tire_failure`,
    /// `no_equilibrium`, `needs_braking`, or `no_convergence` (a numerical failure of the
    /// solver, recorded at its point).
    pub status: &'static str,
    /// The steady state used for power (when the point goes): of the split below for two
    /// axles, of the group's distribution for three or more.
    pub steady: Option<SteadyState>,
    /// Two axles: the split of that steady state \[%\].
    pub split_rear_pct: Option<f64>,
    /// The traction reserve `R*` \[N\] and the split \[%\] attaining it, the torque at the
    /// maximum \[N m\] and what bounds it; `None` when no split has a feasible torque at all.
    pub reserve: Option<ReserveAt>,
}

/// The traction reserve of a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReserveAt {
    /// `R*` \[N\].
    pub reserve_n: f64,
    /// The split attaining it \[%\] (`None` for a distribution over three or more axles).
    pub split_rear_pct: Option<f64>,
    /// `T_tot` at the maximum \[N m\].
    pub torque_total_nm: f64,
    /// What bounds it (`slip_limit`, `torque_cap`, `wheel_lift`, `tire_failure`,
    /// `peak_pull`).
    pub limit: &'static str,
}

impl Assessment {
    /// Whether the point goes.
    pub fn goes(&self) -> bool {
        self.steady.is_some()
    }

    /// Driveline power at the steady state \[W\], when the point goes.
    pub fn power_w(&self) -> Option<f64> {
        self.steady.as_ref().map(|s| s.power_w)
    }

    /// Total drive torque at the steady state \[N m\], when the point goes.
    pub fn torque_total_nm(&self) -> Option<f64> {
        self.steady.as_ref().map(|s| s.torque_total_nm)
    }
}

/// One point's row.
#[derive(Debug, Clone, PartialEq)]
pub struct PointRow {
    /// Point id.
    pub point_id: u32,
    /// Its group.
    pub group: Group,
    /// Grade \[%\].
    pub grade_pct: f64,
    /// What was found.
    pub assessment: Assessment,
}

/// A group's gradeability: the largest grade at which the reserve is `≥ 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct GradeabilityRow {
    /// The group.
    pub group: Group,
    /// `bracketed` (found to [`GRADEABILITY_WIDTH_PCT`]), `above_max_grade` (it still goes
    /// at [`MAX_GRADE_PCT`]) or `no_go` (it does not go on the flat).
    pub status: &'static str,
    /// The gradeability \[%\]: the largest grade found to go (`None` unless bracketed).
    pub gradeability_pct: Option<f64>,
    /// The bracket: the largest grade that goes and the smallest that does not \[%\].
    pub bracket_pct: (Option<f64>, Option<f64>),
    /// Why the upper end of the bracket does not go.
    pub limit: Option<&'static str>,
    /// The reserve at the gradeability \[N\] and the split attaining it \[%\].
    pub reserve_at: Option<ReserveAt>,
}

/// What a group gives: its points in grade order and its gradeability.
#[derive(Debug, Clone, PartialEq)]
pub struct GroupResult {
    /// The points.
    pub points: Vec<PointRow>,
    /// The gradeability.
    pub gradeability: GradeabilityRow,
    /// The group whose rows these are a copy of (module docs, "Copies"); `None` when the
    /// group was computed.
    pub copied_from: Option<u32>,
}

impl GroupResult {
    /// These rows as the rows of `group`: its id, point ids and inflation, the rest as
    /// computed.
    fn copied_to(&self, spec: &MapSpec, group: &Group) -> Self {
        Self {
            points: self
                .points
                .iter()
                .enumerate()
                .map(|(k, p)| PointRow {
                    point_id: spec.point_id(group.id, k),
                    group: *group,
                    ..p.clone()
                })
                .collect(),
            gradeability: GradeabilityRow {
                group: *group,
                ..self.gradeability.clone()
            },
            copied_from: Some(self.gradeability.group.id),
        }
    }
}

/// Evaluates the groups `ids` of `spec` in parallel on the current rayon pool, in id order.
/// A group whose inflation changes nothing takes a copy of its class's computed group
/// ([`MapSpec::copy_sources`]), which is computed once (even when it is not among `ids`).
pub fn run_groups(
    spec: &MapSpec,
    ids: &[u32],
    cache: &ContactCache,
) -> Result<Vec<GroupResult>, EngineError> {
    let groups = spec.groups();
    let sources = spec.copy_sources();
    let mut computed: Vec<u32> = ids.iter().map(|&id| sources[id as usize]).collect();
    computed.sort_unstable();
    computed.dedup();
    let results = computed
        .par_iter()
        .map(|&id| evaluate_group(spec, &groups[id as usize], cache))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(ids
        .iter()
        .map(|&id| {
            let src = sources[id as usize];
            // `computed` is sorted and holds every source.
            let k = computed.binary_search(&src).unwrap_or_default();
            if src == id {
                results[k].clone()
            } else {
                results[k].copied_to(spec, &groups[id as usize])
            }
        })
        .collect())
}

/// Evaluates one group: its grid grades, then its gradeability.
pub fn evaluate_group(
    spec: &MapSpec,
    group: &Group,
    cache: &ContactCache,
) -> Result<GroupResult, EngineError> {
    let point = Evaluator::new(spec, group, cache)?;
    let mut points = Vec::with_capacity(spec.grades_pct.len());
    for (k, &grade_pct) in spec.grades_pct.iter().enumerate() {
        points.push(PointRow {
            point_id: spec.point_id(group.id, k),
            group: *group,
            grade_pct,
            assessment: point.assess(grade_pct, true)?,
        });
    }
    let gradeability = point.gradeability(&points)?;
    Ok(GroupResult {
        points,
        gradeability,
        copied_from: None,
    })
}

/// The point of `group` at grade `grade_pct` \[%\] (any grade in `[0, 100]`, on the grid or
/// not), as a map row has it.
pub fn assess(
    spec: &MapSpec,
    group: &Group,
    grade_pct: f64,
    cache: &ContactCache,
) -> Result<Assessment, EngineError> {
    Evaluator::new(spec, group, cache)?.assess(grade_pct, true)
}

/// A group's fixed settings, evaluating grades.
struct Evaluator<'a> {
    spec: &'a MapSpec,
    group: Group,
    chassis: &'a Chassis,
    contact: Arc<VehicleTire>,
}

impl<'a> Evaluator<'a> {
    fn new(spec: &'a MapSpec, group: &Group, cache: &ContactCache) -> Result<Self, EngineError> {
        let soil = &spec.soils[group.soil];
        let inflation_pa = spec.inflations_kpa[group.inflation] * 1e3;
        Ok(Self {
            spec,
            group: *group,
            chassis: &spec.vehicles[group.vehicle].chassis,
            contact: cache.get(soil, &spec.tire, inflation_pa)?,
        })
    }

    fn config(&self, split_pct: f64, grade_pct: f64) -> Result<RunConfig, EngineError> {
        RunConfig::try_from(run_params(self.spec, &self.group, split_pct, grade_pct)).map_err(
            |source| EngineError::RunSettings {
                scenario: self.spec.name.clone(),
                split_rear_pct: split_pct,
                source,
            },
        )
    }

    /// One split at one grade: its mobility, or the outcome that leaves it no feasible
    /// torque (`Err` with its status name).
    fn split(
        &self,
        split_pct: f64,
        grade_pct: f64,
    ) -> Result<Result<Mobility, &'static str>, EngineError> {
        let cfg = self.config(split_pct, grade_pct)?;
        let d = self.two_axle(split_pct, grade_pct)?;
        match mobility(self.chassis, &cfg, &d, &self.contact.table) {
            Ok(m) => Ok(Ok(m)),
            Err(e) if e.is_infeasible() => Ok(Err(outcome_status(&e))),
            // A numerical failure is recorded at its point, not fatal to the map.
            Err(e) if e.is_numerical() => Ok(Err("no_convergence")),
            Err(e) => Err(self.run_error(split_pct, grade_pct, &e)),
        }
    }

    /// The two-axle distribution of split `split_pct` \[%\].
    fn two_axle(&self, split_pct: f64, grade_pct: f64) -> Result<Distribution, EngineError> {
        Distribution::two_axle(split_pct / 100.0)
            .map_err(|e| self.run_error(split_pct, grade_pct, &SteadyError::from(e)))
    }

    fn run_error(&self, split_pct: f64, grade_pct: f64, e: &SteadyError) -> EngineError {
        EngineError::Run {
            scenario: self.spec.name.clone(),
            soil: self.spec.soils[self.group.soil].name.clone(),
            split_rear_pct: split_pct,
            message: format!("grade {grade_pct} %: {e}"),
        }
    }

    /// The point at `grade_pct` under the group's policy; without `with_power` the optimal
    /// policy skips the minimum-power refinement (a gradeability search needs only whether
    /// the point goes, and its steady state is then the largest reserve's split's).
    fn assess(&self, grade_pct: f64, with_power: bool) -> Result<Assessment, EngineError> {
        match self.group.policy {
            GroupPolicy::Fixed(split) => {
                let r = self.split(split, grade_pct)?;
                Ok(single(split, &r))
            }
            GroupPolicy::Optimal { step_pct, tol_pct } => {
                self.optimal(grade_pct, step_pct, tol_pct, with_power)
            }
            GroupPolicy::Distribution(d) => self.distribution(&d, grade_pct),
        }
    }

    /// One distribution over three or more axles at one grade: the joint loads' mobility.
    fn distribution(&self, d: &Distribution, grade_pct: f64) -> Result<Assessment, EngineError> {
        let cfg = self.config(0.0, grade_pct)?;
        let none = |status| Assessment {
            status,
            steady: None,
            split_rear_pct: None,
            reserve: None,
        };
        match mobility(self.chassis, &cfg, d, &self.contact.table) {
            Ok(m) => Ok(Assessment {
                status: if m.goes() { "go" } else { m.limit.status() },
                steady: m.steady,
                split_rear_pct: None,
                reserve: Some(ReserveAt {
                    reserve_n: m.reserve.reserve_n,
                    split_rear_pct: None,
                    torque_total_nm: m.reserve.at_max.torque_total_nm,
                    limit: m.reserve.limit.as_str(),
                }),
            }),
            Err(e) if e.is_infeasible() => Ok(none(outcome_status(&e))),
            // A numerical failure is recorded at its point, not fatal to the map.
            Err(e) if e.is_numerical() => Ok(none("no_convergence")),
            Err(e) => Err(EngineError::RunDistribution {
                scenario: self.spec.name.clone(),
                soil: self.spec.soils[self.group.soil].name.clone(),
                distribution: *d,
                message: format!("grade {grade_pct} %: {e}"),
            }),
        }
    }

    /// The optimal policy: the grid of splits, then golden-section refinements of the
    /// minimum power and of the maximum reserve.
    fn optimal(
        &self,
        grade_pct: f64,
        step_pct: f64,
        tol_pct: f64,
        with_power: bool,
    ) -> Result<Assessment, EngineError> {
        let n = (100.0 / step_pct).round() as usize;
        let mut grid = Vec::with_capacity(n + 1);
        for k in 0..=n {
            let pct = (k as f64 * step_pct).min(100.0);
            grid.push((pct, self.split(pct, grade_pct)?));
        }
        let power = |r: &Result<Mobility, &'static str>| match r {
            Ok(m) => m.steady.map_or(f64::INFINITY, |s| s.power_w),
            Err(_) => f64::INFINITY,
        };
        let reserve = |r: &Result<Mobility, &'static str>| match r {
            Ok(m) => m.reserve.reserve_n,
            Err(_) => f64::NEG_INFINITY,
        };
        // Maximum reserve over the splits.
        let k_res = argbest(&grid, reserve, |a, b| a > b);
        let mut best_res = grid[k_res];
        if reserve(&best_res.1).is_finite() {
            let (lo, hi) = neighbours(&grid, k_res);
            golden_section(
                |pct| {
                    let r = self.split(pct, grade_pct)?;
                    let v = reserve(&r);
                    if v > reserve(&best_res.1) {
                        best_res = (pct, r);
                    }
                    Ok(-v)
                },
                lo,
                hi,
                tol_pct,
            )?;
        }
        // Minimum power over the splits that go. The refinement needs only the steady
        // states: the bracketing solver of `steady_state` gives the same root as
        // `mobility` where it finds one, and a split it misses counts as infeasible.
        let k_pow = argbest(&grid, power, |a, b| a < b);
        let mut best_pow = match &grid[k_pow].1 {
            Ok(m) => m.steady.map(|s| (grid[k_pow].0, s)),
            Err(_) => None,
        };
        if !with_power {
            // Only whether it goes: the split of the largest reserve goes if any does.
            if let Ok(m) = &best_res.1 {
                best_pow = m.steady.map(|s| (best_res.0, s)).or(best_pow);
            }
        } else if let Some(first) = best_pow {
            let mut best = first;
            let (lo, hi) = neighbours(&grid, k_pow);
            golden_section(
                |pct| {
                    let cfg = self.config(pct, grade_pct)?;
                    let d = self.two_axle(pct, grade_pct)?;
                    Ok(
                        match steady_state(self.chassis, &cfg, &d, &self.contact.table) {
                            Ok(s) => {
                                if s.power_w < best.1.power_w {
                                    best = (pct, s);
                                }
                                s.power_w
                            }
                            Err(e) if e.is_infeasible() || e.is_numerical() => f64::INFINITY,
                            Err(e) => return Err(self.run_error(pct, grade_pct, &e)),
                        },
                    )
                },
                lo,
                hi,
                tol_pct,
            )?;
            best_pow = Some(best);
        } else if let Ok(m) = &best_res.1 {
            // No grid split goes, but the refined reserve's split does.
            best_pow = m.steady.map(|s| (best_res.0, s));
        }
        let reserve_at = reserve_of(best_res.0, &best_res.1);
        let status = if best_pow.is_some() {
            "go"
        } else {
            match &best_res.1 {
                Ok(m) => m.limit.status(),
                Err(s) => s,
            }
        };
        Ok(Assessment {
            status,
            steady: best_pow.map(|p| p.1),
            split_rear_pct: best_pow.map(|p| p.0),
            reserve: reserve_at,
        })
    }

    /// The gradeability of the group from its grid points (module docs).
    fn gradeability(&self, points: &[PointRow]) -> Result<GradeabilityRow, EngineError> {
        let grades = &self.spec.grades_pct;
        let last_go = points.iter().rposition(|p| p.assessment.goes());
        let row = |status, lo: Option<(f64, &Assessment)>, hi: Option<(f64, &Assessment)>| {
            GradeabilityRow {
                group: self.group,
                status,
                gradeability_pct: match status {
                    "bracketed" => lo.map(|l| l.0),
                    _ => None,
                },
                bracket_pct: (lo.map(|l| l.0), hi.map(|h| h.0)),
                limit: hi.map(|h| h.1.status),
                reserve_at: lo.and_then(|l| l.1.reserve),
            }
        };
        // The bracket [lo, hi]: the largest grade that goes and the next that does not.
        let (mut lo, mut hi) = match last_go {
            Some(k) if k + 1 < points.len() => (
                (grades[k], points[k].assessment.clone()),
                (grades[k + 1], points[k + 1].assessment.clone()),
            ),
            Some(k) => {
                // It goes on the steepest grid grade: step on, from the grid's last step (at
                // least 1 pp) doubling, up to the steepest grade of a map.
                let mut step = if k > 0 {
                    grades[k] - grades[k - 1]
                } else {
                    5.0
                }
                .max(1.0);
                let mut lo = (grades[k], points[k].assessment.clone());
                loop {
                    if lo.0 >= MAX_GRADE_PCT {
                        return Ok(row("above_max_grade", Some((lo.0, &lo.1)), None));
                    }
                    let g = (lo.0 + step).min(MAX_GRADE_PCT);
                    let a = self.assess(g, false)?;
                    if a.goes() {
                        lo = (g, a);
                        step *= 2.0;
                    } else {
                        break (lo, (g, a));
                    }
                }
            }
            None => {
                let first = (grades[0], points[0].assessment.clone());
                if grades[0] <= 0.0 {
                    return Ok(row("no_go", None, Some((first.0, &first.1))));
                }
                let flat = self.assess(0.0, false)?;
                if !flat.goes() {
                    return Ok(row("no_go", None, Some((0.0, &flat))));
                }
                ((0.0, flat), first)
            }
        };
        // The reserve is nearly linear in the grade: a secant step between the bracket's
        // reserves, then a probe just across it, usually closes the bracket in two
        // evaluations; where a reserve is missing, or after three secant steps, bisection.
        let width = GRADEABILITY_WIDTH_PCT;
        let mut secant_steps = 0;
        while hi.0 - lo.0 > width {
            let secant = match (lo.1.reserve, hi.1.reserve) {
                (Some(a), Some(b)) if secant_steps < 3 && a.reserve_n > b.reserve_n => {
                    secant_steps += 1;
                    let g = lo.0 + (hi.0 - lo.0) * a.reserve_n / (a.reserve_n - b.reserve_n);
                    Some(g.clamp(lo.0 + 0.1 * width, hi.0 - 0.1 * width))
                }
                _ => None,
            };
            let x = secant.unwrap_or(0.5 * (lo.0 + hi.0));
            let a = self.assess(x, false)?;
            let goes = a.goes();
            if goes {
                lo = (x, a);
            } else {
                hi = (x, a);
            }
            if secant.is_some() && hi.0 - lo.0 > width {
                // Probe just across the secant's point.
                let y = if goes {
                    x + 0.8 * width
                } else {
                    x - 0.8 * width
                };
                if y > lo.0 && y < hi.0 {
                    let b = self.assess(y, false)?;
                    if b.goes() {
                        lo = (y, b);
                    } else {
                        hi = (y, b);
                    }
                }
            }
        }
        Ok(row("bracketed", Some((lo.0, &lo.1)), Some((hi.0, &hi.1))))
    }
}

/// The run settings of `group` at split `split_pct` \[%\] and grade `grade_pct` \[%\]
/// (the steady-state solvers read the split, speed, grade and, with three or more axles,
/// the pressure; the time step and duration are the time simulation's).
fn run_params(spec: &MapSpec, group: &Group, split_pct: f64, grade_pct: f64) -> RunParams {
    let speed = spec.speeds_kmh[group.speed];
    RunParams {
        split_rear_pct: split_pct,
        target_speed_kmh: speed,
        initial_speed_kmh: speed,
        grade: grade_pct / 100.0,
        inflation_kpa: spec.inflations_kpa[group.inflation],
        dt_s: 2e-3,
        t_end_s: 40.0,
    }
}

/// The status name of an outcome that leaves a distribution no feasible torque.
fn outcome_status(e: &SteadyError) -> &'static str {
    match e {
        SteadyError::FailedTraction { .. } => "slip_limit",
        SteadyError::TorqueLimit { .. } => "torque_cap",
        SteadyError::WheelLift { .. } | SteadyError::AxleLifted { .. } => "wheel_lift",
        SteadyError::NeedsBraking { .. } => "needs_braking",
        _ => "tire_failure",
    }
}

fn reserve_of(split_pct: f64, r: &Result<Mobility, &'static str>) -> Option<ReserveAt> {
    r.as_ref().ok().map(|m| ReserveAt {
        reserve_n: m.reserve.reserve_n,
        split_rear_pct: Some(split_pct),
        torque_total_nm: m.reserve.at_max.torque_total_nm,
        limit: m.reserve.limit.as_str(),
    })
}

/// A point of one fixed split.
fn single(split_pct: f64, r: &Result<Mobility, &'static str>) -> Assessment {
    match r {
        Ok(m) => Assessment {
            status: if m.goes() { "go" } else { m.limit.status() },
            steady: m.steady,
            split_rear_pct: m.steady.map(|_| split_pct),
            reserve: reserve_of(split_pct, r),
        },
        Err(status) => Assessment {
            status,
            steady: None,
            split_rear_pct: None,
            reserve: None,
        },
    }
}

/// The index of the best grid point by `value` under `better` (the first of equals).
fn argbest(
    grid: &[(f64, Result<Mobility, &'static str>)],
    value: impl Fn(&Result<Mobility, &'static str>) -> f64,
    better: impl Fn(f64, f64) -> bool,
) -> usize {
    let mut k = 0;
    for (i, (_, r)) in grid.iter().enumerate() {
        if better(value(r), value(&grid[k].1)) {
            k = i;
        }
    }
    k
}

/// The splits of the grid neighbours of point `k` \[%\].
fn neighbours(grid: &[(f64, Result<Mobility, &'static str>)], k: usize) -> (f64, f64) {
    (
        grid[k.saturating_sub(1)].0,
        grid[(k + 1).min(grid.len() - 1)].0,
    )
}
