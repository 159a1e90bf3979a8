//! Fig. 13: power and slip difference vs torque split on flat moist loam at 50 km/h
//! (scenario `fig13`, V-13 S13), dynamic runs and the steady-state solver.

use super::vehicle::{SweepFigure, SweepResult, optimum_pct, sweep_figure};
use super::{Check, Context, Figure, FigureError, FigureOutput, check, fmt_opt};

/// Fig. 13 of the paper.
#[derive(Debug, Clone, Copy)]
pub struct Fig13;

const SCENARIO: &str = "fig13";

impl Figure for Fig13 {
    fn id(&self) -> &'static str {
        "fig13"
    }

    fn title(&self) -> &'static str {
        "Fig. 13: power and slip difference vs torque split, flat moist loam, 50 km/h"
    }

    fn compute(&self, ctx: &Context) -> Result<FigureOutput, FigureError> {
        let fig = SweepFigure {
            id: self.id(),
            title: self.title(),
            scenarios: &[SCENARIO],
            power_axis_kw: (46.0, 56.0),
            slip_axis: 0.2,
            paper: "Fig. 13",
        };
        sweep_figure(ctx, &fig, checks)
    }
}

fn checks(sweep: &SweepResult, soil: &str) -> Vec<Check> {
    let opt = optimum_pct(sweep, SCENARIO, soil);
    vec![check(
        soil,
        "optimum split",
        "\"a moderate shift of torque toward the rear axle guarantees better efficiency\": (50, 70] % (Fig. 13)",
        format!("{} % rear", fmt_opt(opt, 1)),
        opt.is_some_and(|o| o > 50.0 && o <= 70.0),
    )]
}
