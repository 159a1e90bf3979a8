//! Fig. 14b: power and slip difference vs torque split on flat moist loam at 50 km/h with the
//! tire at 168 kPa (scenario `fig14b`, V-13 S14b), dynamic runs and the steady-state solver.

use super::vehicle::{SweepFigure, SweepResult, optimum_pct, reference_optimum, sweep_figure};
use super::{Check, Context, Figure, FigureError, FigureOutput, check, fmt_opt};

/// Fig. 14b of the paper.
#[derive(Debug, Clone, Copy)]
pub struct Fig14b;

const SCENARIO: &str = "fig14b";

impl Figure for Fig14b {
    fn id(&self) -> &'static str {
        "fig14b"
    }

    fn title(&self) -> &'static str {
        "Fig. 14b: power and slip difference vs torque split, flat moist loam, 50 km/h, 168 kPa"
    }

    fn compute(&self, ctx: &Context) -> Result<FigureOutput, FigureError> {
        let fig = SweepFigure {
            id: self.id(),
            title: self.title(),
            scenarios: &[SCENARIO],
            power_axis_kw: (42.0, 48.0),
            slip_axis: 0.15,
            paper: "Fig. 14b",
        };
        let scenario = crate::io::scenario::load_scenario_with(
            &crate::io::scenario::scenario_path(&ctx.data_dir, SCENARIO),
            &ctx.data_dir,
            &ctx.registry,
        )?;
        // "≈ 10 % less power than Fig. 13": the nominal-pressure optimum on each soil.
        let mut nominal = Vec::new();
        for soil in &scenario.params.soils {
            let o = reference_optimum(ctx, self.id(), "fig13", soil)?;
            nominal.push((soil.clone(), o.map(|o| o.optimum.power_w)));
        }
        sweep_figure(ctx, &fig, |sweep, soil| {
            let p13 = nominal.iter().find(|n| n.0 == soil).and_then(|n| n.1);
            checks(sweep, soil, p13)
        })
    }
}

fn checks(sweep: &SweepResult, soil: &str, p13_w: Option<f64>) -> Vec<Check> {
    let opt = optimum_pct(sweep, SCENARIO, soil);
    let p = sweep.optimum(SCENARIO, soil).map(|o| o.optimum.power_w);
    let saving = p.zip(p13_w).map(|(a, b)| 1.0 - a / b);
    vec![
        check(
            soil,
            "optimum split",
            "best at 60 % rear (nearest 5 % grid point, Fig. 14b)",
            format!("{} % rear", fmt_opt(opt, 1)),
            opt.is_some_and(|o| (o - 60.0).abs() <= 2.5),
        ),
        check(
            soil,
            "optimum power at 168 kPa vs 240 kPa (fig13)",
            "≈ 10 % less power than Fig. 13 (under-inflation reduces compaction resistance): 5–15 % less",
            format!(
                "{} kW vs {} kW: {} % less",
                fmt_opt(p.map(|x| x / 1e3), 2),
                fmt_opt(p13_w.map(|x| x / 1e3), 2),
                fmt_opt(saving.map(|x| x * 100.0), 1)
            ),
            saving.is_some_and(|s| (0.05..=0.15).contains(&s)),
        ),
    ]
}
