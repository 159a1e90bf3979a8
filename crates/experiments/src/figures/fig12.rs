//! Fig. 12b: power and slip difference vs torque split on flat dry sand at 50 km/h with the
//! CG moved toward the front axle (scenario `fig12`, V-13 S12), next to the nominal-CG
//! reference (scenario `sand50`, S12-ref), dynamic runs and the steady-state solver.

use super::vehicle::{SweepFigure, SweepResult, optimum_pct, sweep_figure};
use super::{Check, Context, Figure, FigureError, FigureOutput, check, fmt_opt};

/// Fig. 12b of the paper (the load history of Fig. 12a is [`super::fig12a::Fig12a`]).
#[derive(Debug, Clone, Copy)]
pub struct Fig12;

const SCENARIO: &str = "fig12";
const REFERENCE: &str = "sand50";

impl Figure for Fig12 {
    fn id(&self) -> &'static str {
        "fig12"
    }

    fn title(&self) -> &'static str {
        "Fig. 12b: power and slip difference vs torque split, flat dry sand, 50 km/h, CG forward (and sand50: nominal CG)"
    }

    fn compute(&self, ctx: &Context) -> Result<FigureOutput, FigureError> {
        let fig = SweepFigure {
            id: self.id(),
            title: self.title(),
            scenarios: &[SCENARIO, REFERENCE],
            power_axis_kw: (45.0, 65.0),
            slip_axis: 0.4,
            paper: "Fig. 12b",
        };
        sweep_figure(ctx, &fig, checks)
    }
}

fn checks(sweep: &SweepResult, soil: &str) -> Vec<Check> {
    let opt = optimum_pct(sweep, SCENARIO, soil);
    let reference = optimum_pct(sweep, REFERENCE, soil);
    vec![
        check(
            soil,
            "optimum split, CG forward",
            "\"still close to 50/50\": within 10 % of 50 % (Fig. 12b)",
            format!("{} % rear", fmt_opt(opt, 1)),
            opt.is_some_and(|o| (o - 50.0).abs() <= 10.0),
        ),
        check(
            soil,
            "optimum: CG forward (fig12) vs nominal CG (sand50)",
            "\"only marginally moved toward the front axle\": smaller, by at most 10 % (Sec. 4)",
            format!("{} % vs {} %", fmt_opt(opt, 1), fmt_opt(reference, 1)),
            matches!((opt, reference), (Some(a), Some(b)) if a < b && b - a <= 10.0),
        ),
    ]
}
