//! Fig. 7: tractive efficiency vs slip 0.02…0.90 of the flexible tire on moist loam: (a)
//! inflation pressure, tire size and the multi-pass effect at 7 kN, (b) loads 5, 7, 9 kN.

use terrain::{BekkerReece, MultiPass};
use tire::TireParams;

use super::{
    Check, Context, Figure, FigureError, FigureOutput, LOADS_N, NOMINAL_LOAD_N, SAND,
    all_solved_check, check, curve_rows, fig06, fmt_opt, peak, sweep_table, xy,
};
use crate::engine::slip::{Curve, HistoryRule, SweepRow, TireSize};
use crate::io::params::Soil;
use crate::io::plot::{Panel, PlotSpec, Series};

/// Fig. 7 of the paper.
#[derive(Debug, Clone, Copy)]
pub struct Fig07;

/// The soil of the figure.
pub const LOAM: &str = "moist_loam";

/// The reduced inflation pressure of panel (a) \[Pa\].
pub const REDUCED_INFLATION_PA: f64 = 168e3;

/// One case: name, legend label, radius override \[m\], inflation override \[Pa\], load \[N\],
/// history.
#[derive(Debug, Clone, Copy)]
struct Case {
    name: &'static str,
    label: &'static str,
    radius_m: Option<f64>,
    inflation_pa: Option<f64>,
    load_n: f64,
    history: HistoryRule,
}

const PANEL_A: [Case; 4] = [
    Case {
        name: "nominal",
        label: "Nominal (R = 0.4 m, 240 kPa)",
        radius_m: None,
        inflation_pa: None,
        load_n: NOMINAL_LOAD_N,
        history: HistoryRule::Virgin,
    },
    Case {
        name: "second_pass_after_driven",
        label: "2nd pass (1st pass driven)",
        radius_m: None,
        inflation_pa: None,
        load_n: NOMINAL_LOAD_N,
        history: HistoryRule::PreviousAtSameSlip { n_passes: 1 },
    },
    Case {
        name: "radius_0.45",
        label: "R = 0.45 m",
        radius_m: Some(0.45),
        inflation_pa: None,
        load_n: NOMINAL_LOAD_N,
        history: HistoryRule::Virgin,
    },
    Case {
        name: "inflation_168kpa",
        label: "p = 168 kPa",
        radius_m: None,
        inflation_pa: Some(REDUCED_INFLATION_PA),
        load_n: NOMINAL_LOAD_N,
        history: HistoryRule::Virgin,
    },
];

const fn load_case(name: &'static str, label: &'static str, load_n: f64) -> Case {
    Case {
        name,
        label,
        radius_m: None,
        inflation_pa: None,
        load_n,
        history: HistoryRule::Virgin,
    }
}

const PANEL_B: [Case; 3] = [
    load_case("load_5000", "Fz = 5000 N", LOADS_N[0]),
    load_case("load_7000", "Fz = 7000 N", LOADS_N[1]),
    load_case("load_9000", "Fz = 9000 N", LOADS_N[2]),
];

fn curve<'a>(ctx: &Context, tire: &'a TireParams, soil: &'a Soil, c: &Case) -> Curve<'a> {
    let nominal = TireSize::of(tire);
    Curve {
        soil,
        case: c.name.to_owned(),
        tire,
        size: TireSize {
            radius_m: c.radius_m.unwrap_or(nominal.radius_m),
            inflation_pa: c.inflation_pa.unwrap_or(nominal.inflation_pa),
            ..nominal
        },
        load_n: c.load_n,
        history: c.history,
        slips: fig06::slips(ctx.grid),
    }
}

impl Figure for Fig07 {
    fn id(&self) -> &'static str {
        "fig07"
    }

    fn title(&self) -> &'static str {
        "Fig. 7: tractive efficiency vs slip, flexible tire on moist loam"
    }

    fn compute(&self, ctx: &Context) -> Result<FigureOutput, FigureError> {
        let loam = ctx.soil(self.id(), LOAM)?;
        let tire = ctx.tire_params(self.id())?;
        let curves: Vec<Curve<'_>> = PANEL_A
            .iter()
            .chain(&PANEL_B)
            .map(|c| curve(ctx, tire, loam, c))
            .collect();
        let rows = ctx.solve(&curves);
        // For the comparison the paper makes with dry sand (Sec. 2.4): the nominal rigid wheel
        // at 5 and 9 kN on both sand readings, and, to show why the loam peaks at low slip,
        // the loam with a five times larger shear modulus k_x. Neither is written to the table.
        let sands = ctx.soils_named(self.id(), &SAND)?;
        let mut extra: Vec<Curve<'_>> = Vec::new();
        for soil in &sands {
            extra.push(curve(ctx, tire, soil, &PANEL_B[0]));
            extra.push(curve(ctx, tire, soil, &PANEL_B[2]));
        }
        let soft = soft_shear_loam(loam);
        if let Some(soft) = &soft {
            extra.push(curve(ctx, tire, soft, &PANEL_A[0]));
        }
        let extra_rows = ctx.solve(&extra);

        let series = |cases: &[Case]| {
            cases
                .iter()
                .map(|c| Series {
                    label: c.label.to_owned(),
                    points: eta_driving(&rows, LOAM, c),
                    markers: false,
                })
                .collect::<Vec<_>>()
        };
        let panels = vec![
            Panel {
                title: format!("(a) {LOAM}, flexible tire, Fz = {NOMINAL_LOAD_N:.0} N"),
                x_label: "slip s [-]".into(),
                y_label: "tractive efficiency [-]".into(),
                series: series(&PANEL_A),
            },
            Panel {
                title: format!("(b) {LOAM}, flexible tire, nominal size and pressure"),
                x_label: "slip s [-]".into(),
                y_label: "tractive efficiency [-]".into(),
                series: series(&PANEL_B),
            },
        ];
        let checks = checks(&rows, &extra_rows, soft.as_ref());
        Ok(FigureOutput {
            table: sweep_table(&rows),
            plot: PlotSpec {
                title: self.title().into(),
                rows: 1,
                cols: 2,
                panels,
            },
            checks,
            soils: vec![LOAM.to_owned()],
        })
    }
}

/// The loam with `k_x × 5` (a diagnostic soil for the report, never written to a table).
fn soft_shear_loam(loam: &Soil) -> Option<Soil> {
    let mut br = loam.bekker_reece()?;
    br.shear_modulus_m *= 5.0;
    let model = MultiPass::new(BekkerReece::try_from(br.clone()).ok()?, loam.multi_pass()?).ok()?;
    let mut params = loam.params.clone();
    params["bekker_reece"] = serde_json::to_value(&br).ok()?;
    Some(Soil {
        name: format!("{LOAM}_kx_x5"),
        params,
        model: std::sync::Arc::new(model),
        ..loam.clone()
    })
}

fn eta(rows: &[SweepRow], soil: &str, c: &Case) -> Vec<(f64, f64)> {
    xy(&curve_rows(rows, soil, c.name, c.load_n), |p| {
        p.tractive_efficiency
    })
}

/// The driving part of an efficiency curve (`F_x > 0`, `T > 0`, S-6).
fn eta_driving(rows: &[SweepRow], soil: &str, c: &Case) -> Vec<(f64, f64)> {
    xy(&curve_rows(rows, soil, c.name, c.load_n), |p| {
        p.tractive_efficiency
            .filter(|_| p.drawbar_pull_n > 0.0 && p.torque_nm > 0.0)
    })
}

fn sinkage_at(rows: &[SweepRow], c: &Case, slip: f64) -> Option<f64> {
    curve_rows(rows, LOAM, c.name, c.load_n)
        .iter()
        .find(|r| (r.slip - slip).abs() < 1e-9)
        .and_then(|r| r.result.as_ref().ok().map(|p| p.sinkage_m))
}

fn fmt_peak(p: Option<(f64, f64)>) -> String {
    p.map_or_else(
        || "n/a".to_owned(),
        |(s, e)| format!("{e:.3} at s = {s:.2}"),
    )
}

fn checks(rows: &[SweepRow], extra: &[SweepRow], soft: Option<&Soil>) -> Vec<Check> {
    let pk = |c: &Case| peak(&eta(rows, LOAM, c));
    let all: Vec<(&Case, Option<(f64, f64)>)> =
        PANEL_A.iter().chain(&PANEL_B).map(|c| (c, pk(c))).collect();
    let mut out = vec![all_solved_check(rows, LOAM)];
    out.push(check(
        LOAM,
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
        LOAM,
        "η_t peak level, every case",
        "axis 0–1 (Fig. 7); read as peaks in the upper half, 0.5–1",
        format!("{} … {}", fmt_opt(lo, 3), fmt_opt(hi, 3)),
        matches!((lo, hi), (Some(lo), Some(hi)) if lo >= 0.5 && hi <= 1.0),
    ));
    // Why the loam peaks at low slip: k_x = 7.6 mm mobilises the shear strength within a few
    // millimetres of shear displacement, so thrust saturates at small slip while the slip loss
    // 1 − s keeps growing (S-10 (v)). Shown by the same tire on the loam with 5 k_x.
    let soft_peak = soft.and_then(|s| peak(&eta(extra, &s.name, &PANEL_A[0])));
    out.push(check(
        LOAM,
        "why the loam peak sits at low slip (k_x)",
        "not stated in the paper; S-10 (v): a small k_x (7.6 mm) saturates the thrust at \
         small slip. Check: with k_x × 5 the peak moves to a higher slip",
        format!(
            "nominal {}; k_x × 5: {}",
            fmt_peak(pk(&PANEL_A[0])),
            fmt_peak(soft_peak)
        ),
        matches!((pk(&PANEL_A[0]), soft_peak), (Some(a), Some(b)) if b.0 > a.0),
    ));
    let nominal = pk(&PANEL_A[0]);
    let z_nominal = sinkage_at(rows, &PANEL_A[0], 0.2);
    for c in [&PANEL_A[3], &PANEL_A[2], &PANEL_A[1]] {
        let claim = match c.name {
            "inflation_168kpa" => "lower inflation pressure is more efficient (Sec. 2.4)",
            "radius_0.45" => "a larger tire is more efficient (Sec. 2.4)",
            _ => "a successive pass is more efficient (Sec. 2.4)",
        };
        let p = pk(c);
        out.push(check(
            LOAM,
            format!("peak η_t: {} vs nominal", c.name),
            claim,
            format!("{} vs {}", fmt_peak(p), fmt_peak(nominal)),
            matches!((p, nominal), (Some(a), Some(b)) if a.1 > b.1),
        ));
        let z = sinkage_at(rows, c, 0.2);
        out.push(check(
            LOAM,
            format!("sinkage at s = 0.2: {} vs nominal", c.name),
            "in these conditions sinkage decreases (Sec. 2.4)",
            format!(
                "{} mm vs {} mm",
                fmt_opt(z.map(|v| v * 1e3), 1),
                fmt_opt(z_nominal.map(|v| v * 1e3), 1)
            ),
            matches!((z, z_nominal), (Some(a), Some(b)) if a < b),
        ));
    }
    // The loam's peaks sit at the first grid point, so the load effect is read at s = 0.1,
    // as in S-10a, for the loam and for both sand readings alike.
    let at = |rows: &[SweepRow], soil: &str, c: &Case| {
        curve_rows(rows, soil, c.name, c.load_n)
            .iter()
            .find(|r| (r.slip - 0.1).abs() < 1e-9)
            .and_then(|r| r.result.as_ref().ok().and_then(|p| p.tractive_efficiency))
    };
    let loads: Vec<Option<f64>> = PANEL_B.iter().map(|c| at(rows, LOAM, c)).collect();
    out.push(check(
        LOAM,
        "η_t at s = 0.1 at 5 / 7 / 9 kN",
        "higher load, lower efficiency (Fig. 7b)",
        loads
            .iter()
            .map(|v| fmt_opt(*v, 3))
            .collect::<Vec<_>>()
            .join(" / "),
        matches!(loads.as_slice(), [Some(a), Some(b), Some(c)] if a > b && b > c),
    ));
    let drop = |rows: &[SweepRow], soil: &str| match (
        at(rows, soil, &PANEL_B[0]),
        at(rows, soil, &PANEL_B[2]),
    ) {
        (Some(a), Some(c)) => Some(a - c),
        _ => None,
    };
    let loam_drop = drop(rows, LOAM);
    for sand in SAND {
        let sand_drop = drop(extra, sand);
        out.push(check(
            LOAM,
            format!("load effect vs {sand}: drop of η_t(s = 0.1) from 5 to 9 kN"),
            "on loamy soil the increase in vertical load has a stronger impact than on dry sand \
             (Sec. 2.4)",
            format!(
                "loam {} vs {sand} (rigid) {}",
                fmt_opt(loam_drop, 3),
                fmt_opt(sand_drop, 3)
            ),
            matches!((loam_drop, sand_drop), (Some(l), Some(s)) if l > s),
        ));
    }
    out
}
