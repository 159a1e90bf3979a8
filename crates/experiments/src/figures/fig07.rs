//! Fig. 7: tractive efficiency vs slip 0.02…0.90 of the flexible tire on moist loam: (a)
//! inflation pressure, tire size and the multi-pass effect at 7 kN, (b) loads 5, 7, 9 kN.

use terrain::{BekkerReece, MultiPass};

use super::fig06::{LARGER, LOAD_CASES, SECOND_PASS, more_efficient};
use super::slip::{
    BeatsNominal, CaseSet, Claim, ClaimContext, Direction, Interval, Measure, NOMINAL,
    PeakSlipWithin, Quantity, RangeWithin, Sample, SeriesOf, SlipCase, SlipFigure, SlipPanel,
    Statement, Trend, fmt_peak, points, value_at,
};
use super::{Check, FigureError, LOADS_N, NOMINAL_LOAD_N, SAND, check, fig06, fmt_opt, peak};
use crate::engine::slip::{HistoryRule, SweepRow};
use crate::io::params::Soil;

/// The soil of the figure.
pub const LOAM: &str = "moist_loam";

/// The reduced inflation pressure of panel (a) \[Pa\].
pub const REDUCED_INFLATION_PA: f64 = 168e3;

const SOFTER: &str = "inflation_168kpa";

/// The slip at which the load effect is read \[-\]: the loam's peaks sit at the first grid
/// point, so the load effect is read at s = 0.1, as in S-10a, for the loam and for both sand
/// readings alike.
const LOAD_EFFECT_SLIP: f64 = 0.1;

/// Fig. 7 of the paper, on the slip grid of Fig. 6.
pub static FIG07: SlipFigure = SlipFigure {
    id: "fig07",
    title: "Fig. 7: tractive efficiency vs slip, flexible tire on moist loam",
    soils: &[LOAM],
    cases: &[
        SlipCase::new(NOMINAL, "Nominal (R = 0.4 m, 240 kPa)"),
        SlipCase::new(SECOND_PASS, "2nd pass (1st pass driven)")
            .history(HistoryRule::PreviousAtSameSlip { n_passes: 1 }),
        SlipCase::new(LARGER, "R = 0.45 m").radius(0.45),
        SlipCase::new(SOFTER, "p = 168 kPa").inflation(REDUCED_INFLATION_PA),
        SlipCase::new(LOAD_CASES[0], "Fz = 5000 N").load(LOADS_N[0]),
        SlipCase::new(LOAD_CASES[1], "Fz = 7000 N").load(LOADS_N[1]),
        SlipCase::new(LOAD_CASES[2], "Fz = 9000 N").load(LOADS_N[2]),
    ],
    loads: &[NOMINAL_LOAD_N],
    slips: fig06::SLIPS,
    panels: &[
        SlipPanel {
            title: "{soil}, flexible tire, Fz = 7000 N",
            y_label: "tractive efficiency [-]",
            quantity: Quantity::DrivingEfficiency,
            series: SeriesOf::Cases {
                cases: &[NOMINAL, SECOND_PASS, LARGER, SOFTER],
                load_n: None,
            },
        },
        SlipPanel {
            title: "{soil}, flexible tire, nominal size and pressure",
            y_label: "tractive efficiency [-]",
            quantity: Quantity::DrivingEfficiency,
            series: SeriesOf::Cases {
                cases: &LOAD_CASES,
                load_n: None,
            },
        },
    ],
    claims: &[
        Claim::PeakSlipWithin(PeakSlipWithin {
            says: Statement {
                quantity: "slip of the η_t peak, every case",
                paper: "peak in the range 10–20 % slip (Sec. 2.4)",
            },
            of: Quantity::TractiveEfficiency,
            cases: CaseSet::All,
            slip: Interval::closed(0.10, 0.20),
        }),
        Claim::RangeWithin(RangeWithin {
            says: Statement {
                quantity: "η_t peak level, every case",
                paper: "axis 0–1 (Fig. 7); read as peaks in the upper half, 0.5–1",
            },
            of: Quantity::TractiveEfficiency,
            cases: CaseSet::All,
            sample: Sample::Each(Measure::Peak),
            min: Interval::at_least(0.5),
            max: Interval::at_most(1.0),
            largest_magnitude: Interval::ANY,
        }),
        Claim::Custom(low_slip_peak),
        more_efficient(
            SOFTER,
            "lower inflation pressure is more efficient (Sec. 2.4)",
        ),
        less_sinkage(SOFTER),
        more_efficient(LARGER, "a larger tire is more efficient (Sec. 2.4)"),
        less_sinkage(LARGER),
        more_efficient(
            SECOND_PASS,
            "a successive pass is more efficient (Sec. 2.4)",
        ),
        less_sinkage(SECOND_PASS),
        Claim::Trend(Trend {
            says: Statement {
                quantity: "η_t at s = 0.1 at 5 / 7 / 9 kN",
                paper: "higher load, lower efficiency (Fig. 7b)",
            },
            of: Quantity::TractiveEfficiency,
            measure: Measure::AtSlip(LOAD_EFFECT_SLIP),
            cases: &LOAD_CASES,
            each: Direction::Lower,
            max_drop: None,
        }),
        Claim::Custom(load_effect_vs_sand),
    ],
};

/// Claim: `case` sinks less than the nominal case at s = 0.2.
const fn less_sinkage(case: &'static str) -> Claim {
    Claim::BeatsNominal(BeatsNominal {
        says: Statement {
            quantity: "sinkage at s = 0.2: {case} vs nominal",
            paper: "in these conditions sinkage decreases (Sec. 2.4)",
        },
        case,
        of: Quantity::Sinkage,
        measure: Measure::AtSlip(0.2),
        better: Direction::Lower,
    })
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

/// Why the loam peaks at low slip: k_x = 7.6 mm mobilises the shear strength within a few
/// millimetres of shear displacement, so thrust saturates at small slip while the slip loss
/// 1 − s keeps growing (S-10 (v)). Shown by the same tire on the loam with 5 k_x, a soil of
/// the report's own, which the vocabulary does not reach.
fn low_slip_peak(cx: &ClaimContext<'_>) -> Result<Vec<Check>, FigureError> {
    let loam = cx.ctx.soil(cx.figure.id, cx.soil)?;
    let eta = Quantity::TractiveEfficiency;
    let nominal = peak(&cx.points(NOMINAL, NOMINAL_LOAD_N, eta));
    let soft_peak = soft_shear_loam(loam).and_then(|soft| {
        let rows = cx.solve_on(&soft, &[NOMINAL]);
        peak(&points(&rows, &soft.name, NOMINAL, NOMINAL_LOAD_N, eta))
    });
    Ok(vec![check(
        cx.soil,
        "why the loam peak sits at low slip (k_x)",
        "not stated in the paper; S-10 (v): a small k_x (7.6 mm) saturates the thrust at \
         small slip. Check: with k_x × 5 the peak moves to a higher slip",
        format!(
            "nominal {}; k_x × 5: {}",
            fmt_peak(nominal, eta.digits()),
            fmt_peak(soft_peak, eta.digits())
        ),
        matches!((nominal, soft_peak), (Some(a), Some(b)) if b.0 > a.0),
    )])
}

/// The loam's load effect against the rigid wheel's on each sand reading: the drop of
/// η_t(s = 0.1) from 5 to 9 kN, which needs curves on soils outside the figure.
fn load_effect_vs_sand(cx: &ClaimContext<'_>) -> Result<Vec<Check>, FigureError> {
    let sands = cx.ctx.soils_named(cx.figure.id, &SAND)?;
    let (light, heavy) = ((LOAD_CASES[0], LOADS_N[0]), (LOAD_CASES[2], LOADS_N[2]));
    let drop = |rows: &[SweepRow], soil: &str| {
        let at = |(case, load_n): (&str, f64)| {
            value_at(
                &points(rows, soil, case, load_n, Quantity::TractiveEfficiency),
                LOAD_EFFECT_SLIP,
            )
        };
        match (at(light), at(heavy)) {
            (Some(a), Some(c)) => Some(a - c),
            _ => None,
        }
    };
    let loam_drop = drop(cx.rows, cx.soil);
    let mut out = Vec::new();
    for sand in sands {
        let rows = cx.solve_on(sand, &[light.0, heavy.0]);
        let sand_drop = drop(&rows, &sand.name);
        out.push(check(
            cx.soil,
            format!(
                "load effect vs {}: drop of η_t(s = 0.1) from 5 to 9 kN",
                sand.name
            ),
            "on loamy soil the increase in vertical load has a stronger impact than on dry sand \
             (Sec. 2.4)",
            format!(
                "loam {} vs {} (rigid) {}",
                fmt_opt(loam_drop, 3),
                sand.name,
                fmt_opt(sand_drop, 3)
            ),
            matches!((loam_drop, sand_drop), (Some(l), Some(s)) if l > s),
        ));
    }
    Ok(out)
}
