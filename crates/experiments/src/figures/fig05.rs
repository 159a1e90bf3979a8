//! Fig. 5: multi-pass influence on drawbar pull (a) and sinkage (b) of the rigid wheel on dry
//! sand, slip 0…0.8, `F_z` = 5, 7, 9 kN, first pass and second passes after a towed or a
//! driven first pass (S-8). The sinkage of a second pass is below the rut.

use terrain::PassHistory;

use super::{
    Check, Context, Figure, FigureError, FigureOutput, Grid, LOADS_N, NOMINAL_LOAD_N, SAND,
    all_solved_check, check, curve_rows, fmax, fmin, fmt_opt, sweep_table, xy,
};
use crate::engine::slip::{Curve, HistoryRule, PointSolution, SweepRow, TireSize, slip_grid};
use crate::io::plot::{Panel, PlotSpec, Series};

/// Fig. 5 of the paper.
#[derive(Debug, Clone, Copy)]
pub struct Fig05;

/// The cases: name, legend label and pass-history rule.
pub const CASES: [(&str, &str, HistoryRule); 3] = [
    ("first_pass", "1st pass", HistoryRule::Virgin),
    (
        "second_pass_after_towed",
        "2nd pass (1st pass towed)",
        HistoryRule::Fixed(PassHistory {
            n_passes: 1,
            previous_slip: 0.0,
        }),
    ),
    (
        "second_pass_after_driven",
        "2nd pass (1st pass driven)",
        HistoryRule::PreviousAtSameSlip { n_passes: 1 },
    ),
];

/// The slip grid: 0…0.8 step 0.05 (quick: 0.20).
pub fn slips(grid: Grid) -> Vec<f64> {
    match grid {
        Grid::Full => slip_grid(0, 80, 5),
        Grid::Quick => slip_grid(0, 80, 20),
    }
}

impl Figure for Fig05 {
    fn id(&self) -> &'static str {
        "fig05"
    }

    fn title(&self) -> &'static str {
        "Fig. 5: multi-pass drawbar pull and sinkage vs slip, rigid wheel on dry sand"
    }

    fn compute(&self, ctx: &Context) -> Result<FigureOutput, FigureError> {
        let soils = ctx.soils_named(self.id(), &SAND)?;
        let tire = ctx.tire_params(self.id())?;
        let mut curves = Vec::new();
        for soil in &soils {
            for (case, _, history) in CASES {
                for load_n in LOADS_N {
                    curves.push(Curve {
                        soil,
                        case: case.to_owned(),
                        tire,
                        size: TireSize::of(tire),
                        load_n,
                        history,
                        slips: slips(ctx.grid),
                    });
                }
            }
        }
        let rows = ctx.solve(&curves);
        let mut panels = Vec::new();
        let mut checks = Vec::new();
        for soil in SAND {
            let per_case = |f: fn(&PointSolution) -> Option<f64>| {
                CASES
                    .iter()
                    .map(|(case, label, _)| Series {
                        label: (*label).to_owned(),
                        points: xy(&curve_rows(&rows, soil, case, NOMINAL_LOAD_N), f),
                        markers: false,
                    })
                    .collect::<Vec<_>>()
            };
            panels.push(Panel {
                title: format!("(a) {soil}, Fz = {NOMINAL_LOAD_N:.0} N"),
                x_label: "slip s [-]".into(),
                y_label: "Fx [kN]".into(),
                series: per_case(|p| Some(p.drawbar_pull_n / 1e3)),
            });
            panels.push(Panel {
                title: format!("(b) {soil}, Fz = {NOMINAL_LOAD_N:.0} N"),
                x_label: "slip s [-]".into(),
                y_label: "sinkage below the rut [mm]".into(),
                series: per_case(|p| Some(p.sinkage_m * 1e3)),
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

/// Pairs `(a, b)` of the same slip of two curves, over `s > 0`.
fn paired(a: &[(f64, f64)], b: &[(f64, f64)]) -> Vec<(f64, f64)> {
    a.iter()
        .filter(|p| p.0 > 1e-12)
        .filter_map(|p| {
            b.iter()
                .find(|q| (q.0 - p.0).abs() < 1e-9)
                .map(|q| (p.1, q.1))
        })
        .collect()
}

fn soil_checks(rows: &[SweepRow], soil: &str) -> Vec<Check> {
    let curve = |case: &str, load: f64, f: fn(&PointSolution) -> f64| {
        xy(&curve_rows(rows, soil, case, load), |p| Some(f(p)))
    };
    let fx_kn: fn(&PointSolution) -> f64 = |p| p.drawbar_pull_n / 1e3;
    let z_mm: fn(&PointSolution) -> f64 = |p| p.sinkage_m * 1e3;
    let mut out = vec![all_solved_check(rows, soil)];
    // The paper's Fig. 5 has one load (not stated); S-10a compares each load with its axes.
    for load in LOADS_N {
        let values = |f: fn(&PointSolution) -> f64| -> Vec<f64> {
            CASES
                .iter()
                .flat_map(|(case, _, _)| curve(case, load, f))
                .map(|p| p.1)
                .collect()
        };
        let (fx, z) = (values(fx_kn), values(z_mm));
        let (fx_lo, fx_hi) = (fmin(fx.iter().copied()), fmax(fx.iter().copied()));
        let (z_lo, z_hi) = (fmin(z.iter().copied()), fmax(z.iter().copied()));
        out.push(check(
            soil,
            format!("Fx range at {load:.0} N, all cases"),
            "axis −0.5…3 kN: minimum in (−0.5, 0) kN, maximum above 2.5 kN (Fig. 5a, S-10a)",
            format!("{} … {} kN", fmt_opt(fx_lo, 2), fmt_opt(fx_hi, 2)),
            matches!((fx_lo, fx_hi), (Some(lo), Some(hi))
                if lo > -0.5 && lo < 0.0 && hi > 2.5 && hi <= 3.0),
        ));
        out.push(check(
            soil,
            format!("sinkage range at {load:.0} N, all cases"),
            "axis 0–200 mm, maximum above 150 mm (Fig. 5b, S-10a)",
            format!("{} … {} mm", fmt_opt(z_lo, 1), fmt_opt(z_hi, 1)),
            z_hi.is_some_and(|z| z > 150.0 && z <= 200.0),
        ));
    }
    // Trends over every load and slip s > 0 (at s = 0 a driven and a towed pass coincide).
    let mut trend = |quantity: &str,
                     paper: &str,
                     (a, b): (&str, &str),
                     (f, unit): (fn(&PointSolution) -> f64, &str),
                     higher: bool| {
        let mut pairs = Vec::new();
        for load in LOADS_N {
            pairs.extend(paired(&curve(a, load, f), &curve(b, load, f)));
        }
        let holds = pairs
            .iter()
            .filter(|(x, y)| if higher { y > x } else { y < x })
            .count();
        let diff: Vec<f64> = pairs.iter().map(|(x, y)| y - x).collect();
        out.push(check(
            soil,
            quantity,
            paper,
            format!(
                "holds at {holds} of {} points (s > 0, all loads); difference {} … {} {unit}",
                pairs.len(),
                fmt_opt(fmin(diff.iter().copied()), 3),
                fmt_opt(fmax(diff.iter().copied()), 3)
            ),
            !pairs.is_empty() && holds == pairs.len(),
        ));
    };
    let fx = (fx_kn, "kN");
    let z = (z_mm, "mm");
    let more_fx = "drawbar pull increases at the successive passage (Sec. 2.3)";
    let less_z = "relative sinkage decreases because of compaction (Sec. 2.3)";
    trend(
        "Fx: 2nd pass (towed 1st) − 1st pass",
        more_fx,
        ("first_pass", "second_pass_after_towed"),
        fx,
        true,
    );
    trend(
        "Fx: 2nd pass (driven 1st) − 1st pass",
        more_fx,
        ("first_pass", "second_pass_after_driven"),
        fx,
        true,
    );
    trend(
        "sinkage: 2nd pass (towed 1st) − 1st pass",
        less_z,
        ("first_pass", "second_pass_after_towed"),
        z,
        false,
    );
    trend(
        "sinkage: 2nd pass (driven 1st) − 1st pass",
        less_z,
        ("first_pass", "second_pass_after_driven"),
        z,
        false,
    );
    trend(
        "Fx: 2nd pass after driven − after towed",
        "a slipping first pass changes the soil more than a towed one (Sec. 2.2, Fig. 3)",
        ("second_pass_after_towed", "second_pass_after_driven"),
        fx,
        true,
    );
    out
}
