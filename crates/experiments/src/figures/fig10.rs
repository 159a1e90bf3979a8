//! Fig. 10: power and slip difference vs torque split on flat dry sand at 25 km/h
//! (scenario `fig10`, V-13 S10), dynamic runs and the steady-state solver, both sand readings.

use super::vehicle::{Method, SweepFigure, SweepResult, optimum_pct, sweep_figure};
use super::{Check, Context, Figure, FigureError, FigureOutput, check, fmt_opt};

/// Fig. 10 of the paper.
#[derive(Debug, Clone, Copy)]
pub struct Fig10;

const SCENARIO: &str = "fig10";

impl Figure for Fig10 {
    fn id(&self) -> &'static str {
        "fig10"
    }

    fn title(&self) -> &'static str {
        "Fig. 10: power and slip difference vs torque split, flat dry sand, 25 km/h"
    }

    fn compute(&self, ctx: &Context) -> Result<FigureOutput, FigureError> {
        let fig = SweepFigure {
            id: self.id(),
            title: self.title(),
            scenarios: &[SCENARIO],
            power_axis_kw: (20.0, 26.0),
            slip_axis: 0.3,
            paper: "Fig. 10",
        };
        sweep_figure(ctx, &fig, checks)
    }
}

/// The grid split of the smallest value of `points` (`(split, value)`).
pub fn argmin(points: &[(f64, f64)]) -> Option<f64> {
    points
        .iter()
        .copied()
        .reduce(|a, b| if b.1 < a.1 { b } else { a })
        .map(|p| p.0)
}

fn checks(sweep: &SweepResult, soil: &str) -> Vec<Check> {
    let mut out = Vec::new();
    let opt = optimum_pct(sweep, SCENARIO, soil);
    out.push(check(
        soil,
        "optimum split",
        "minimum power \"in the vicinity of 50 %\", slightly toward the rear: (50, 60] % (Fig. 10)",
        format!("{} % rear", fmt_opt(opt, 1)),
        opt.is_some_and(|o| o > 50.0 && o <= 60.0),
    ));
    let p = sweep.points(SCENARIO, soil, Method::Dynamic, |v| v.power_kw);
    let at = |s: f64| p.iter().find(|q| (q.0 - s).abs() < 1e-9).map(|q| q.1);
    let interior_max = super::fmax(p.iter().filter(|q| q.0 > 0.0 && q.0 < 100.0).map(|q| q.1));
    let (fwd, rwd) = (at(0.0), at(100.0));
    out.push(check(
        soil,
        "2WD ends: complete and most expensive (dynamic)",
        "FWD and RWD complete the run and need the most power (Fig. 10)",
        format!(
            "FWD {} kW, RWD {} kW, max of the AWD splits {} kW",
            fmt_opt(fwd, 2),
            fmt_opt(rwd, 2),
            fmt_opt(interior_max, 2)
        ),
        matches!((fwd, rwd, interior_max), (Some(f), Some(r), Some(m)) if f > m && r > m),
    ));
    let ds = sweep.points(SCENARIO, soil, Method::Dynamic, |v| v.slip_difference);
    let (p_min, ds_min) = (argmin(&p), argmin(&ds));
    out.push(check(
        soil,
        "split of minimum P vs of minimum Δs (dynamic, grid)",
        "\"very close\" but not identical (Fig. 10)",
        format!("P at {} %, Δs at {} %", fmt_opt(p_min, 0), fmt_opt(ds_min, 0)),
        matches!((p_min, ds_min), (Some(a), Some(b)) if (a - b).abs() > 1e-9 && (a - b).abs() <= 15.0),
    ));
    out
}
