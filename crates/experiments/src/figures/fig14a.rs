//! Fig. 14a: power and slip difference vs torque split on moist loam, 10 % incline, 50 km/h
//! (scenario `fig14a`, V-13 S14a), dynamic runs and the steady-state solver.

use super::vehicle::{
    SweepFigure, SweepResult, ends_failed, optimum_pct, power_variation, reference_optimum,
    sweep_figure,
};
use super::{Check, Context, Figure, FigureError, FigureOutput, SAND, check, fmt_opt};

/// Fig. 14a of the paper.
#[derive(Debug, Clone, Copy)]
pub struct Fig14a;

const SCENARIO: &str = "fig14a";

impl Figure for Fig14a {
    fn id(&self) -> &'static str {
        "fig14a"
    }

    fn title(&self) -> &'static str {
        "Fig. 14a: power and slip difference vs torque split, moist loam, 10 % incline, 50 km/h"
    }

    fn compute(&self, ctx: &Context) -> Result<FigureOutput, FigureError> {
        let fig = SweepFigure {
            id: self.id(),
            title: self.title(),
            scenarios: &[SCENARIO],
            power_axis_kw: (80.0, 120.0),
            slip_axis: 0.4,
            paper: "Fig. 14a",
        };
        // "Variation of P smaller than on sand": the incline on sand (Fig. 11), both readings,
        // from the steady-state solver's 5 % grid.
        let mut sand = Vec::new();
        for soil in SAND {
            let o = reference_optimum(ctx, self.id(), "fig11", soil)?;
            let feasible = o
                .as_ref()
                .and_then(|o| o.sweep.as_ref())
                .map_or(0, |s| s.feasible().count());
            sand.push((soil, o.as_ref().and_then(power_variation), feasible));
        }
        let mut out = sweep_figure(ctx, &fig, |sweep, soil| checks(sweep, soil, &sand))?;
        out.soils.extend(SAND.iter().map(|s| (*s).to_owned()));
        Ok(out)
    }
}

fn checks(sweep: &SweepResult, soil: &str, sand: &[(&str, Option<f64>, usize)]) -> Vec<Check> {
    let mut out = Vec::new();
    let opt = optimum_pct(sweep, SCENARIO, soil);
    out.push(check(
        soil,
        "optimum split",
        "best at 60 % rear (nearest 5 % grid point, Fig. 14a)",
        format!("{} % rear", fmt_opt(opt, 1)),
        opt.is_some_and(|o| (o - 60.0).abs() <= 2.5),
    ));
    let (ends, failed) = ends_failed(sweep, SCENARIO, soil);
    out.push(check(
        soil,
        "2WD ends (dynamic)",
        "FWD and RWD \"not able to travel at the desired speed\" (Fig. 14a)",
        ends,
        failed,
    ));
    let own = sweep.optimum(SCENARIO, soil).and_then(power_variation);
    for (sand_soil, v, feasible) in sand {
        out.push(check(
            soil,
            format!("variation of P over the split vs {sand_soil} on the incline (fig11)"),
            "variation of P smaller than on sand (Sec. 4); (max − min)/min of the steady-state grid",
            format!(
                "{} % vs {} % (over the {feasible} feasible sand splits)",
                fmt_opt(own.map(|x| x * 100.0), 1),
                fmt_opt(v.map(|x| x * 100.0), 1)
            ),
            matches!((own, v), (Some(a), Some(b)) if a < *b),
        ));
    }
    out
}
