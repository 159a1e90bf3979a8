//! The optimal torque distribution: the point of least steady power on the simplex of
//! distributions, one entry for every number of axles. With two axles the simplex is the
//! segment of splits, and the search is a sweep over `0..=100 %` rear then the golden-section
//! minimiser of [`tire::roots`] between the neighbours of the best grid point. With three or
//! more it is a Nelder–Mead search on the simplex (the shares projected onto it, with a
//! penalty outside), started from equal shares and from each axle alone; the best of the
//! starts is returned. Infeasible distributions cost infinitely much; a solve that fails
//! numerically costs its point and is counted, and does not end the search.

use tire::Contact;
use tire::roots::golden_section;

use super::{SteadyError, SteadyState, steady_state};
use crate::axles::{Distribution, MAX_AXLES};
use crate::params::{Chassis, RunConfig};

/// The split sweep of two axles: its grid and where its refinement stops.
/// `Default`: the 5 % sweep of V-13 and a 0.1 % tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SplitSearch {
    /// Grid step of the sweep over `0..=100 %` rear [%] (5).
    pub step_pct: f64,
    /// Width of the golden-section bracket at which the refinement stops [%] (0.1).
    pub tol_pct: f64,
}

impl Default for SplitSearch {
    fn default() -> Self {
        Self {
            step_pct: 5.0,
            tol_pct: 0.1,
        }
    }
}

/// Settings of [`optimal_distribution`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DistributionSearch {
    /// Two axles: the split sweep and its refinement.
    pub split: SplitSearch,
    /// Three or more: edge of each start's first simplex, as a fraction of the way to the
    /// other vertices [-] (0.25).
    pub initial_step: f64,
    /// Three or more: a start stops when its simplex is this small in the shares [-] (1e-4).
    pub tol: f64,
    /// Three or more: most steady solves per start (400).
    pub max_evaluations: usize,
}

impl Default for DistributionSearch {
    fn default() -> Self {
        Self {
            split: SplitSearch::default(),
            initial_step: 0.25,
            tol: 1e-4,
            max_evaluations: 400,
        }
    }
}

/// One split of the two-axle sweep and its steady state (or the reason it has none).
#[derive(Debug, Clone, PartialEq)]
pub struct SplitPoint {
    /// Rear-axle share `100 λ` [%].
    pub split_rear_pct: f64,
    /// The steady state, or the infeasibility outcome.
    pub result: Result<SteadyState, SteadyError>,
}

/// What the two-axle search found besides the optimum.
#[derive(Debug, Clone, PartialEq)]
pub struct SplitSweep {
    /// The grid sweep, in increasing split order.
    pub grid: Vec<SplitPoint>,
    /// The optimum split `100 λ*` [%] (golden-section refined).
    pub split_rear_pct: f64,
    /// Grid split with the smallest slip difference `Δs` [%].
    pub min_slip_difference_split_pct: f64,
}

impl SplitSweep {
    /// The feasible grid points: `(split [%], steady state)`.
    pub fn feasible(&self) -> impl Iterator<Item = (f64, &SteadyState)> {
        self.grid
            .iter()
            .filter_map(|p| p.result.as_ref().ok().map(|s| (p.split_rear_pct, s)))
    }
}

/// The minimum-power distribution of [`optimal_distribution`].
#[derive(Debug, Clone, PartialEq)]
pub struct OptimalDistribution {
    /// The steady state at the optimum (its `distribution` is the optimum).
    pub optimum: SteadyState,
    /// The steady state at equal shares (50/50 for two axles), or why it has none.
    pub at_equal: Result<SteadyState, SteadyError>,
    /// Power saved at the optimum against equal shares \[W\] (`None` when equal shares are
    /// infeasible).
    pub power_saved_vs_equal_w: Option<f64>,
    /// Steady solves of the search (two axles: the points of the split sweep, without the
    /// golden-section refinement's).
    pub evaluations: usize,
    /// Solves of the search that failed numerically (not as an outcome); each counted as
    /// infinitely expensive.
    pub failed_solves: usize,
    /// Two axles: the split sweep it came from.
    pub sweep: Option<SplitSweep>,
}

impl OptimalDistribution {
    /// The optimum's rear-axle share \[%\]: for two axles the refined split of the sweep.
    pub fn split_rear_pct(&self) -> f64 {
        match &self.sweep {
            Some(s) => s.split_rear_pct,
            None => {
                100.0
                    * self
                        .optimum
                        .distribution
                        .shares()
                        .last()
                        .copied()
                        .unwrap_or(0.0)
            }
        }
    }

    /// Two axles: the grid split with the smallest slip difference \[%\] (NaN otherwise).
    pub fn min_slip_difference_split_pct(&self) -> f64 {
        self.sweep
            .as_ref()
            .map_or(f64::NAN, |s| s.min_slip_difference_split_pct)
    }

    /// Power at equal shares \[W\] (`None` when they are infeasible).
    pub fn power_at_equal_w(&self) -> Option<f64> {
        self.at_equal.as_ref().ok().map(|s| s.power_w)
    }
}

/// The distribution of minimum steady power for `chassis` in the scenario `run` (its
/// `split_rear` is ignored), every wheel on `contact` (module docs for the search). Errors
/// on bad input, on an error of a solve that is neither an outcome nor numerical, or when
/// nothing tried is feasible.
pub fn optimal_distribution(
    chassis: &Chassis,
    run: &RunConfig,
    contact: &dyn Contact,
    search: &DistributionSearch,
) -> Result<OptimalDistribution, SteadyError> {
    let n = chassis.axle_count();
    let equal = Distribution::equal(n)?;
    let mut failed_solves = 0;
    let mut best: Option<SteadyState> = None;
    // One solve of the search: its result, with a numerical failure counted.
    let mut solve = |d: &Distribution| -> Result<Result<SteadyState, SteadyError>, SteadyError> {
        match steady_state(chassis, run, d, contact) {
            Ok(s) => {
                if best.is_none_or(|b| s.power_w < b.power_w) {
                    best = Some(s);
                }
                Ok(Ok(s))
            }
            Err(e) if e.is_infeasible() => Ok(Err(e)),
            // A numerical failure at one point of the search costs that point, not the search.
            Err(e) if e.is_numerical() => {
                failed_solves += 1;
                Ok(Err(e))
            }
            Err(e) => Err(e),
        }
    };
    let (evaluations, sweep) = if n == 2 {
        let sweep = split_search(&search.split, &mut solve)?;
        (sweep.grid.len(), Some(sweep))
    } else {
        (simplex_search(n, search, &mut solve)?, None)
    };
    let Some(optimum) = best else {
        return Err(SteadyError::NoFeasibleDistribution {
            evaluated: evaluations,
        });
    };
    let at_equal = match sweep.as_ref().and_then(|s| {
        s.grid
            .iter()
            .find(|p| (p.split_rear_pct - 50.0).abs() < 1e-9)
    }) {
        Some(p) => p.result.clone(),
        None => steady_state(chassis, run, &equal, contact),
    };
    let saved = at_equal.as_ref().ok().map(|s| s.power_w - optimum.power_w);
    Ok(OptimalDistribution {
        optimum,
        at_equal,
        power_saved_vs_equal_w: saved,
        evaluations: if n == 2 { evaluations } else { evaluations + 1 },
        failed_solves,
        sweep,
    })
}

/// What one solve of the search gives: the steady state, or why there is none (an outcome
/// or a counted numerical failure); `Err` for what ends the search.
type Solve<'s> =
    dyn FnMut(&Distribution) -> Result<Result<SteadyState, SteadyError>, SteadyError> + 's;

/// Two axles: the sweep over `0..=100 %` rear in `search.step_pct` steps, then the
/// golden-section minimiser between the neighbours of the best feasible grid point down to
/// `search.tol_pct` (the lowest power seen is the optimum, kept by `solve`).
fn split_search(search: &SplitSearch, solve: &mut Solve<'_>) -> Result<SplitSweep, SteadyError> {
    if !(search.step_pct.is_finite() && search.step_pct > 0.0 && search.step_pct <= 100.0) {
        return Err(SteadyError::InvalidInput {
            field: "step_pct",
            value: search.step_pct,
            range: "(0, 100] %",
        });
    }
    if !(search.tol_pct.is_finite() && search.tol_pct > 0.0) {
        return Err(SteadyError::InvalidInput {
            field: "tol_pct",
            value: search.tol_pct,
            range: "(0, inf) %",
        });
    }
    let mut at = |pct: f64| solve(&Distribution::two_axle(pct / 100.0)?);
    let n = (100.0 / search.step_pct).floor() as usize;
    let mut pcts: Vec<f64> = (0..=n).map(|k| k as f64 * search.step_pct).collect();
    if pcts.last().is_some_and(|&p| p < 100.0 - 1e-9) {
        pcts.push(100.0);
    }
    let mut grid = Vec::with_capacity(pcts.len());
    for &pct in &pcts {
        grid.push(SplitPoint {
            split_rear_pct: pct,
            result: at(pct)?,
        });
    }
    let power = |p: &SplitPoint| p.result.as_ref().map_or(f64::INFINITY, |s| s.power_w);
    // The first of equal lowest powers.
    let best = grid
        .iter()
        .enumerate()
        .filter(|(_, p)| p.result.is_ok())
        .min_by(|x, y| power(x.1).total_cmp(&power(y.1)))
        .map(|(k, _)| k);
    let Some(k_best) = best else {
        return Err(SteadyError::NoFeasibleDistribution {
            evaluated: grid.len(),
        });
    };
    let min_slip_difference_split_pct = grid
        .iter()
        .filter_map(|p| {
            p.result
                .as_ref()
                .ok()
                .map(|s| (p.split_rear_pct, s.slip_difference()))
        })
        .min_by(|x, y| x.1.total_cmp(&y.1))
        .map_or(f64::NAN, |x| x.0);
    let mut best_pct = grid[k_best].split_rear_pct;
    let mut best_power = power(&grid[k_best]);
    let lo = grid[k_best.saturating_sub(1)].split_rear_pct;
    let hi = grid[(k_best + 1).min(grid.len() - 1)].split_rear_pct;
    golden_section(
        |pct| {
            Ok::<_, SteadyError>(match at(pct)? {
                Ok(s) => {
                    if s.power_w < best_power {
                        (best_pct, best_power) = (pct, s.power_w);
                    }
                    s.power_w
                }
                Err(_) => f64::INFINITY,
            })
        },
        lo,
        hi,
        search.tol_pct,
    )?;
    Ok(SplitSweep {
        grid,
        split_rear_pct: best_pct,
        min_slip_difference_split_pct,
    })
}

/// Three or more axles: Nelder–Mead from equal shares and from each axle alone. Returns the
/// solves it took.
fn simplex_search(
    n: usize,
    search: &DistributionSearch,
    solve: &mut Solve<'_>,
) -> Result<usize, SteadyError> {
    for (field, value, ok) in [
        (
            "initial_step",
            search.initial_step,
            search.initial_step > 0.0 && search.initial_step <= 1.0,
        ),
        ("tol", search.tol, search.tol > 0.0 && search.tol < 0.1),
    ] {
        if !(value.is_finite() && ok) {
            return Err(SteadyError::InvalidInput {
                field,
                value,
                range: "initial_step in (0, 1], tol in (0, 0.1)",
            });
        }
    }
    let mut evaluations = 0;
    let mut cost = |shares: &[f64]| -> Result<f64, SteadyError> {
        let d = Distribution::from_shares(shares)?;
        evaluations += 1;
        Ok(solve(&d)?.map_or(f64::INFINITY, |s| s.power_w))
    };
    let mut starts = [[0.0; MAX_AXLES]; MAX_AXLES + 1];
    starts[0][..n].fill(1.0 / n as f64);
    for k in 0..n {
        starts[k + 1][k] = 1.0;
    }
    for start in &starts[..=n] {
        nelder_mead(n, &start[..n], search, &mut cost)?;
    }
    Ok(evaluations)
}

/// The Euclidean projection of `y` onto the simplex `{d ≥ 0, Σ d = 1}` (sort-based; `n` ≤
/// [`MAX_AXLES`]), and the distance moved.
fn project(y: &[f64]) -> ([f64; MAX_AXLES], f64) {
    let n = y.len();
    let mut sorted = [0.0; MAX_AXLES];
    sorted[..n].copy_from_slice(y);
    sorted[..n].sort_by(|a, b| b.total_cmp(a));
    let (mut cum, mut tau) = (0.0, 0.0);
    for (i, &v) in sorted[..n].iter().enumerate() {
        cum += v;
        let t = (cum - 1.0) / (i + 1) as f64;
        if v - t > 0.0 {
            tau = t;
        }
    }
    let mut d = [0.0; MAX_AXLES];
    let mut dist2 = 0.0;
    for i in 0..n {
        d[i] = (y[i] - tau).clamp(0.0, 1.0);
        dist2 += (d[i] - y[i]) * (d[i] - y[i]);
    }
    (d, dist2.sqrt())
}

/// Nelder–Mead over the first `n − 1` shares (the last is `1 − Σ`), from the simplex at
/// `start` with edges `initial_step` of the way towards the other vertices of the simplex of
/// distributions. Points off the simplex cost the power at their projection times
/// `1 + 10 · distance`.
fn nelder_mead(
    n: usize,
    start: &[f64],
    search: &DistributionSearch,
    cost: &mut impl FnMut(&[f64]) -> Result<f64, SteadyError>,
) -> Result<(), SteadyError> {
    let m = n - 1;
    let mut f_at = |y: &[f64; MAX_AXLES]| -> Result<f64, SteadyError> {
        let mut full = [0.0; MAX_AXLES];
        full[..m].copy_from_slice(&y[..m]);
        full[m] = 1.0 - y[..m].iter().sum::<f64>();
        let (d, dist) = project(&full[..n]);
        Ok(cost(&d[..n])? * (1.0 + 10.0 * dist))
    };
    // Vertices: the start and, for each other vertex e_j of the simplex of distributions but
    // one, the point `initial_step` of the way towards it.
    let mut simplex = [[0.0; MAX_AXLES]; MAX_AXLES];
    let mut values = [f64::INFINITY; MAX_AXLES];
    simplex[0][..m].copy_from_slice(&start[..m]);
    let others = (0..n).filter(|&j| start[j] < 1.0 - 1e-12).take(m);
    for (v, j) in others.enumerate() {
        let vertex = &mut simplex[v + 1];
        for i in 0..m {
            let target = if i == j { 1.0 } else { 0.0 };
            vertex[i] = start[i] + search.initial_step * (target - start[i]);
        }
    }
    let mut used = 0;
    for v in 0..=m {
        values[v] = f_at(&simplex[v])?;
        used += 1;
    }
    if values[..=m].iter().all(|v| v.is_infinite()) {
        return Ok(());
    }
    while used < search.max_evaluations {
        // Order the vertices by value (stable, so ties keep their order).
        let mut order = [0usize, 1, 2, 3, 4];
        order[..=m].sort_by(|&a, &b| values[a].total_cmp(&values[b]));
        let (best, worst, second) = (order[0], order[m], order[m.saturating_sub(1)]);
        let size = (0..=m)
            .map(|v| {
                (0..m)
                    .map(|i| (simplex[v][i] - simplex[best][i]).abs())
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max);
        if size < search.tol {
            break;
        }
        let mut centroid = [0.0; MAX_AXLES];
        for &v in &order[..m] {
            for i in 0..m {
                centroid[i] += simplex[v][i] / m as f64;
            }
        }
        let along = |coef: f64| {
            let mut p = [0.0; MAX_AXLES];
            for i in 0..m {
                p[i] = centroid[i] + coef * (simplex[worst][i] - centroid[i]);
            }
            p
        };
        let reflected = along(-1.0);
        let f_r = f_at(&reflected)?;
        used += 1;
        if f_r < values[best] {
            let expanded = along(-2.0);
            let f_e = f_at(&expanded)?;
            used += 1;
            (simplex[worst], values[worst]) = if f_e < f_r {
                (expanded, f_e)
            } else {
                (reflected, f_r)
            };
            continue;
        }
        if f_r < values[second] {
            (simplex[worst], values[worst]) = (reflected, f_r);
            continue;
        }
        let (contracted, f_c) = if f_r < values[worst] {
            let c = along(-0.5);
            let f = f_at(&c)?;
            (c, f)
        } else {
            let c = along(0.5);
            let f = f_at(&c)?;
            (c, f)
        };
        used += 1;
        if f_c < values[worst].min(f_r) {
            (simplex[worst], values[worst]) = (contracted, f_c);
            continue;
        }
        // Shrink towards the best vertex.
        let anchor = simplex[best];
        for &v in &order[1..=m] {
            for (x, b) in simplex[v][..m].iter_mut().zip(&anchor) {
                *x = b + 0.5 * (*x - b);
            }
            values[v] = f_at(&simplex[v])?;
            used += 1;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::project;

    #[test]
    fn projection_keeps_points_on_the_simplex_and_moves_others_onto_it() {
        let (d, dist) = project(&[0.2, 0.3, 0.5]);
        assert!(dist < 1e-15 && (d[0] - 0.2).abs() < 1e-15 && (d[2] - 0.5).abs() < 1e-15);
        let (d, dist) = project(&[1.2, -0.1, -0.1]);
        assert!((d[0] - 1.0).abs() < 1e-12 && d[1] == 0.0 && d[2] == 0.0);
        assert!((dist - (0.04f64 + 0.01 + 0.01).sqrt()).abs() < 1e-12);
        let (d, _) = project(&[0.6, 0.6, -0.2]);
        assert!((d[0] - 0.5).abs() < 1e-12 && (d[1] - 0.5).abs() < 1e-12 && d[2] == 0.0);
    }
}
