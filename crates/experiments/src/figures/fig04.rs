//! Fig. 4: drawbar pull (a) and torque (b) vs slip −0.8…0.8 of the rigid wheel on dry sand
//! for `F_z` = 5, 7, 9 kN (both sand readings).

use super::{
    Context, Figure, FigureError, FigureOutput, Grid, LOADS_N, SAND, all_solved_check, check,
    curve_rows, fmax, fmin, sweep_table, xy,
};
use crate::engine::slip::{Curve, HistoryRule, SweepRow, TireSize, slip_grid};
use crate::io::plot::{Panel, PlotSpec, Series};

/// Fig. 4 of the paper.
#[derive(Debug, Clone, Copy)]
pub struct Fig04;

/// Case name of every curve.
pub const CASE: &str = "first_pass";

/// The slip grid: step 0.05 (quick: 0.10, which keeps s = ±0.5), both ends included.
pub fn slips(grid: Grid) -> Vec<f64> {
    match grid {
        Grid::Full => slip_grid(-80, 80, 5),
        Grid::Quick => slip_grid(-80, 80, 10),
    }
}

impl Figure for Fig04 {
    fn id(&self) -> &'static str {
        "fig04"
    }

    fn title(&self) -> &'static str {
        "Fig. 4: drawbar pull and torque vs slip, rigid wheel on dry sand, Fz = 5/7/9 kN"
    }

    fn compute(&self, ctx: &Context) -> Result<FigureOutput, FigureError> {
        let soils = ctx.soils_named(self.id(), &SAND)?;
        let tire = ctx.tire_params(self.id())?;
        let mut curves = Vec::new();
        for soil in &soils {
            for load_n in LOADS_N {
                curves.push(Curve {
                    soil,
                    case: CASE.to_owned(),
                    tire,
                    size: TireSize::of(tire),
                    load_n,
                    history: HistoryRule::Virgin,
                    slips: slips(ctx.grid),
                });
            }
        }
        let rows = ctx.solve(&curves);
        let mut panels = Vec::new();
        let mut checks = Vec::new();
        for soil in SAND {
            let per_load = |f: fn(&crate::engine::slip::PointSolution) -> Option<f64>| {
                LOADS_N
                    .iter()
                    .map(|&l| Series {
                        label: format!("Fz = {l:.0} N"),
                        points: xy(&curve_rows(&rows, soil, CASE, l), f),
                        markers: false,
                    })
                    .collect::<Vec<_>>()
            };
            panels.push(Panel {
                title: format!("(a) {soil}"),
                x_label: "slip s [-]".into(),
                y_label: "Fx [kN]".into(),
                series: per_load(|p| Some(p.drawbar_pull_n / 1e3)),
            });
            panels.push(Panel {
                title: format!("(b) {soil}"),
                x_label: "slip s [-]".into(),
                y_label: "T [kN m]".into(),
                series: per_load(|p| Some(p.torque_nm / 1e3)),
            });
            checks.extend(soil_checks(&rows, soil));
        }
        Ok(FigureOutput {
            table: sweep_table(&rows),
            plot: PlotSpec {
                title: self.title().into(),
                rows: SAND.len(),
                cols: 2,
                panels,
            },
            checks,
            soils: SAND.iter().map(|s| (*s).to_owned()).collect(),
        })
    }
}

/// The value of a curve at slip `s` (to 1e-9).
fn at(points: &[(f64, f64)], s: f64) -> Option<f64> {
    points.iter().find(|p| (p.0 - s).abs() < 1e-9).map(|p| p.1)
}

fn soil_checks(rows: &[SweepRow], soil: &str) -> Vec<super::Check> {
    let curve = |l: f64, f: fn(&crate::engine::slip::PointSolution) -> f64| {
        xy(&curve_rows(rows, soil, CASE, l), |p| Some(f(p)))
    };
    let fx: Vec<Vec<(f64, f64)>> = LOADS_N
        .iter()
        .map(|&l| curve(l, |p| p.drawbar_pull_n / 1e3))
        .collect();
    let t: Vec<Vec<(f64, f64)>> = LOADS_N
        .iter()
        .map(|&l| curve(l, |p| p.torque_nm / 1e3))
        .collect();
    let all = |c: &[Vec<(f64, f64)>]| c.iter().flatten().map(|p| p.1).collect::<Vec<_>>();
    let (fx_min, fx_max) = (fmin(all(&fx)), fmax(all(&fx)));
    let (t_min, t_max) = (fmin(all(&t)), fmax(all(&t)));
    let mut out = vec![all_solved_check(rows, soil)];
    out.push(check(
        soil,
        "Fx range over ±0.8 slip, all loads",
        "axis −15…5 kN, minimum below −10 kN (Fig. 4a, S-10a)",
        format!(
            "{} … {} kN",
            super::fmt_opt(fx_min, 2),
            super::fmt_opt(fx_max, 2)
        ),
        matches!((fx_min, fx_max), (Some(lo), Some(hi)) if (-15.0..-10.0).contains(&lo) && hi <= 5.0),
    ));
    out.push(check(
        soil,
        "T range over ±0.8 slip, all loads",
        "axis −3…3 kN·m, |T| above 2 kN·m (Fig. 4b, S-10a)",
        format!(
            "{} … {} kN·m",
            super::fmt_opt(t_min, 2),
            super::fmt_opt(t_max, 2)
        ),
        matches!((t_min, t_max), (Some(lo), Some(hi))
            if lo >= -3.0 && hi <= 3.0 && lo.abs().max(hi.abs()) > 2.0),
    ));
    let t_m08: Vec<Option<f64>> = t.iter().map(|c| at(c, -0.8)).collect();
    out.push(check(
        soil,
        "T at s = −0.8 for 5 / 7 / 9 kN",
        "negative, reaching −2…−3 kN·m (S-10 (vii))",
        t_m08
            .iter()
            .map(|v| super::fmt_opt(*v, 2))
            .collect::<Vec<_>>()
            .join(" / ")
            + " kN·m",
        t_m08.iter().all(|v| v.is_some_and(|v| v < 0.0))
            && fmin(t_m08.iter().flatten().copied()).is_some_and(|m| (-3.0..=-2.0).contains(&m)),
    ));
    let ratios: Vec<Option<f64>> = fx
        .iter()
        .map(|c| match (at(c, -0.5), at(c, 0.5)) {
            (Some(neg), Some(pos)) if pos.abs() > 0.0 => Some(neg.abs() / pos.abs()),
            _ => None,
        })
        .collect();
    out.push(check(
        soil,
        "|Fx(−0.5)| / |Fx(+0.5)| for 5 / 7 / 9 kN",
        "|Fx| much higher for negative slip: compaction always resists motion (Sec. 2.3); \
         read as a ratio ≥ 2",
        ratios
            .iter()
            .map(|v| super::fmt_opt(*v, 1))
            .collect::<Vec<_>>()
            .join(" / "),
        ratios.iter().all(|r| r.is_some_and(|r| r >= 2.0)),
    ));
    out
}
