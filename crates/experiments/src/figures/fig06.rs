//! Fig. 6: tractive efficiency vs slip 0.02…0.90 of the rigid wheel on dry sand: (a) tire
//! sizes and the multi-pass effect at 7 kN, (b) loads 5, 7, 9 kN with the nominal tire.

use super::{
    Check, Context, Figure, FigureError, FigureOutput, Grid, LOADS_N, NOMINAL_LOAD_N, SAND,
    all_solved_check, check, curve_rows, fmt_opt, peak, sweep_table, xy,
};
use crate::engine::slip::{Curve, HistoryRule, SweepRow, TireSize, slip_grid};
use crate::io::plot::{Panel, PlotSpec, Series};

/// Fig. 6 of the paper.
#[derive(Debug, Clone, Copy)]
pub struct Fig06;

/// One case: name, legend label, radius and width overrides \[m\], load \[N\], history.
#[derive(Debug, Clone, Copy)]
struct Case {
    name: &'static str,
    label: &'static str,
    radius_m: Option<f64>,
    width_m: Option<f64>,
    load_n: f64,
    history: HistoryRule,
}

const fn case(
    name: &'static str,
    label: &'static str,
    radius_m: Option<f64>,
    width_m: Option<f64>,
    load_n: f64,
    history: HistoryRule,
) -> Case {
    Case {
        name,
        label,
        radius_m,
        width_m,
        load_n,
        history,
    }
}

/// Panel (a): sizes and multi-pass at the nominal load.
const PANEL_A: [Case; 4] = [
    case(
        "nominal",
        "Nominal (R = 0.4 m, b = 0.265 m)",
        None,
        None,
        NOMINAL_LOAD_N,
        HistoryRule::Virgin,
    ),
    case(
        "second_pass_after_driven",
        "2nd pass (1st pass driven)",
        None,
        None,
        NOMINAL_LOAD_N,
        HistoryRule::PreviousAtSameSlip { n_passes: 1 },
    ),
    case(
        "radius_0.45",
        "R = 0.45 m, b = 0.265 m",
        Some(0.45),
        None,
        NOMINAL_LOAD_N,
        HistoryRule::Virgin,
    ),
    case(
        "radius_0.45_width_0.325",
        "R = 0.45 m, b = 0.325 m",
        Some(0.45),
        Some(0.325),
        NOMINAL_LOAD_N,
        HistoryRule::Virgin,
    ),
];

/// Panel (b): loads with the nominal tire.
const PANEL_B: [Case; 3] = [
    case(
        "load_5000",
        "Fz = 5000 N",
        None,
        None,
        LOADS_N[0],
        HistoryRule::Virgin,
    ),
    case(
        "load_7000",
        "Fz = 7000 N",
        None,
        None,
        LOADS_N[1],
        HistoryRule::Virgin,
    ),
    case(
        "load_9000",
        "Fz = 9000 N",
        None,
        None,
        LOADS_N[2],
        HistoryRule::Virgin,
    ),
];

/// The slip grid: 0.02…0.90 step 0.02 (quick: 0.08).
pub fn slips(grid: Grid) -> Vec<f64> {
    match grid {
        Grid::Full => slip_grid(2, 90, 2),
        Grid::Quick => slip_grid(2, 90, 8),
    }
}

impl Figure for Fig06 {
    fn id(&self) -> &'static str {
        "fig06"
    }

    fn title(&self) -> &'static str {
        "Fig. 6: tractive efficiency vs slip, rigid wheel on dry sand"
    }

    fn compute(&self, ctx: &Context) -> Result<FigureOutput, FigureError> {
        let soils = ctx.soils_named(self.id(), &SAND)?;
        let tire = ctx.tire_params(self.id())?;
        let nominal = TireSize::of(tire);
        let mut curves = Vec::new();
        for soil in &soils {
            for c in PANEL_A.iter().chain(&PANEL_B) {
                curves.push(Curve {
                    soil,
                    case: c.name.to_owned(),
                    tire,
                    size: TireSize {
                        radius_m: c.radius_m.unwrap_or(nominal.radius_m),
                        width_m: c.width_m.unwrap_or(nominal.width_m),
                        ..nominal
                    },
                    load_n: c.load_n,
                    history: c.history,
                    slips: slips(ctx.grid),
                });
            }
        }
        let rows = ctx.solve(&curves);
        let mut panels = Vec::new();
        let mut checks = Vec::new();
        for soil in SAND {
            let series = |cases: &[Case]| {
                cases
                    .iter()
                    .map(|c| Series {
                        label: c.label.to_owned(),
                        points: eta_driving(&rows, soil, c),
                        markers: false,
                    })
                    .collect::<Vec<_>>()
            };
            panels.push(Panel {
                title: format!("(a) {soil}, Fz = {NOMINAL_LOAD_N:.0} N"),
                x_label: "slip s [-]".into(),
                y_label: "tractive efficiency [-]".into(),
                series: series(&PANEL_A),
            });
            panels.push(Panel {
                title: format!("(b) {soil}, nominal tire"),
                x_label: "slip s [-]".into(),
                y_label: "tractive efficiency [-]".into(),
                series: series(&PANEL_B),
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

fn eta(rows: &[SweepRow], soil: &str, c: &Case) -> Vec<(f64, f64)> {
    xy(&curve_rows(rows, soil, c.name, c.load_n), |p| {
        p.tractive_efficiency
    })
}

/// The driving part of an efficiency curve (`F_x > 0`, `T > 0`), the only part where η_t is
/// meaningful (S-6); the table keeps every point.
fn eta_driving(rows: &[SweepRow], soil: &str, c: &Case) -> Vec<(f64, f64)> {
    xy(&curve_rows(rows, soil, c.name, c.load_n), |p| {
        p.tractive_efficiency
            .filter(|_| p.drawbar_pull_n > 0.0 && p.torque_nm > 0.0)
    })
}

fn soil_checks(rows: &[SweepRow], soil: &str) -> Vec<Check> {
    let pk = |c: &Case| peak(&eta(rows, soil, c));
    let fmt_peak = |p: Option<(f64, f64)>| {
        p.map_or_else(
            || "n/a".to_owned(),
            |(s, e)| format!("{e:.3} at s = {s:.2}"),
        )
    };
    let all: Vec<(&Case, Option<(f64, f64)>)> =
        PANEL_A.iter().chain(&PANEL_B).map(|c| (c, pk(c))).collect();
    let mut out = vec![all_solved_check(rows, soil)];
    out.push(check(
        soil,
        "slip of the η_t peak, every case",
        "peak in the range 10–20 % slip (Sec. 2.4)",
        all.iter()
            .map(|(c, p)| format!("{} {}", c.name, fmt_opt(p.map(|p| p.0), 2)))
            .collect::<Vec<_>>()
            .join(", "),
        all.iter()
            .all(|(_, p)| p.is_some_and(|(s, _)| (0.10 - 1e-9..=0.20 + 1e-9).contains(&s))),
    ));
    let levels: Vec<f64> = all.iter().filter_map(|(_, p)| p.map(|p| p.1)).collect();
    let (lo, hi) = (
        super::fmin(levels.iter().copied()),
        super::fmax(levels.iter().copied()),
    );
    out.push(check(
        soil,
        "η_t peak level, every case",
        "axis 0–0.8 (Fig. 6); read as peaks in the upper half, 0.4–0.8",
        format!("{} … {}", fmt_opt(lo, 3), fmt_opt(hi, 3)),
        matches!((lo, hi), (Some(lo), Some(hi)) if lo >= 0.4 && hi <= 0.8),
    ));
    let nominal = pk(&PANEL_A[0]);
    for (c, claim) in [
        (&PANEL_A[2], "a larger tire is more efficient (Sec. 2.4)"),
        (
            &PANEL_A[3],
            "a larger and wider tire is more efficient (Sec. 2.4)",
        ),
        (
            &PANEL_A[1],
            "a successive pass is more efficient (Sec. 2.4)",
        ),
    ] {
        let p = pk(c);
        out.push(check(
            soil,
            format!("peak η_t: {} vs nominal", c.name),
            claim,
            format!("{} vs {}", fmt_peak(p), fmt_peak(nominal)),
            matches!((p, nominal), (Some(a), Some(b)) if a.1 > b.1),
        ));
    }
    let loads: Vec<Option<f64>> = PANEL_B.iter().map(|c| pk(c).map(|p| p.1)).collect();
    let (decreasing, spread) = match loads.as_slice() {
        [Some(a), Some(b), Some(c)] => (a > b && b > c, Some((a - c) / b)),
        _ => (false, None),
    };
    out.push(check(
        soil,
        "peak η_t at 5 / 7 / 9 kN",
        "higher load has a marginal negative effect (Sec. 2.4); read as decreasing with a \
         5→9 kN drop ≤ 10 % of the 7 kN peak",
        format!(
            "{}; drop {} %",
            loads
                .iter()
                .map(|v| fmt_opt(*v, 3))
                .collect::<Vec<_>>()
                .join(" / "),
            fmt_opt(spread.map(|s| s * 100.0), 1)
        ),
        decreasing && spread.is_some_and(|s| s <= 0.10),
    ));
    out
}
