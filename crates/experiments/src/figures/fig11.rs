//! Fig. 11: power and slip difference vs torque split on dry sand, 10 % incline, 25 km/h
//! (scenario `fig11`, V-13 S11), dynamic runs and the steady-state solver, both sand readings.

use super::vehicle::{Method, SweepFigure, SweepResult, ends_failed, optimum_pct, sweep_figure};
use super::{Check, Context, Figure, FigureError, FigureOutput, check, fmt_opt};

/// Fig. 11 of the paper.
#[derive(Debug, Clone, Copy)]
pub struct Fig11;

const SCENARIO: &str = "fig11";

impl Figure for Fig11 {
    fn id(&self) -> &'static str {
        "fig11"
    }

    fn title(&self) -> &'static str {
        "Fig. 11: power and slip difference vs torque split, dry sand, 10 % incline, 25 km/h"
    }

    fn compute(&self, ctx: &Context) -> Result<FigureOutput, FigureError> {
        let fig = SweepFigure {
            id: self.id(),
            title: self.title(),
            scenarios: &[SCENARIO],
            power_axis_kw: (40.0, 80.0),
            slip_axis: 0.4,
            paper: "Fig. 11",
        };
        sweep_figure(ctx, &fig, checks)
    }
}

fn checks(sweep: &SweepResult, soil: &str) -> Vec<Check> {
    let mut out = Vec::new();
    let (ends, failed) = ends_failed(sweep, SCENARIO, soil);
    out.push(check(
        soil,
        "2WD ends (dynamic)",
        "pure FWD and RWD \"failed to complete the simulation (not enough traction)\" (Fig. 11)",
        ends,
        failed,
    ));
    let opt = optimum_pct(sweep, SCENARIO, soil);
    out.push(check(
        soil,
        "optimum split",
        "best efficiency with the torque biased to the rear: > 50 % (Fig. 11)",
        format!("{} % rear", fmt_opt(opt, 1)),
        opt.is_some_and(|o| o > 50.0),
    ));
    let transfer = |m: Method| {
        sweep
            .row_at(SCENARIO, soil, m, 50.0)
            .and_then(|r| r.values.filter(|_| r.ok()))
            .map(|v| v.load_rear_n / v.load_front_n - 1.0)
    };
    let (d, s) = (transfer(Method::Dynamic), transfer(Method::SteadyState));
    out.push(check(
        soil,
        "uphill load transfer at 50 %: Fz_rear / Fz_front − 1",
        "load transfer \"in the order of 10–15 %\" (Sec. 4)",
        format!(
            "dynamic {} %, steady state {} %",
            fmt_opt(d.map(|x| x * 100.0), 1),
            fmt_opt(s.map(|x| x * 100.0), 1)
        ),
        d.or(s).is_some_and(|x| (0.10..=0.15).contains(&x)),
    ));
    out
}
