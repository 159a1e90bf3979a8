//! Fig. 4: drawbar pull (a) and torque (b) vs slip −0.8…0.8 of the rigid wheel on dry sand
//! for `F_z` = 5, 7, 9 kN (both sand readings).

use super::slip::{
    Bound, CaseSet, Claim, ClaimContext, Interval, Measure, Quantity, RangeWithin, Sample,
    SeriesOf, SlipCase, SlipFigure, SlipGrid, SlipPanel, Statement, value_at,
};
use super::{Check, FigureError, LOADS_N, SAND, check, fmt_opt};

/// Case name of every curve.
pub const CASE: &str = "first_pass";

/// Fig. 4 of the paper. The slip grid has step 0.05 (quick: 0.10, which keeps s = ±0.5).
pub static FIG04: SlipFigure = SlipFigure {
    id: "fig04",
    title: "Fig. 4: drawbar pull and torque vs slip, rigid wheel on dry sand, Fz = 5/7/9 kN",
    soils: &SAND,
    cases: &[SlipCase::new(CASE, "1st pass")],
    loads: &LOADS_N,
    slips: SlipGrid {
        from_pct: -80,
        to_pct: 80,
        step_pct: 5,
        quick_step_pct: 10,
        quick_also_pct: &[],
    },
    panels: &[
        SlipPanel {
            title: "{soil}",
            y_label: "Fx [kN]",
            quantity: Quantity::DrawbarPull,
            series: SeriesOf::Loads(CASE),
        },
        SlipPanel {
            title: "{soil}",
            y_label: "T [kN m]",
            quantity: Quantity::Torque,
            series: SeriesOf::Loads(CASE),
        },
    ],
    claims: &[
        Claim::RangeWithin(RangeWithin {
            says: Statement {
                quantity: "Fx range over ±0.8 slip, all loads",
                paper: "axis −15…5 kN, minimum below −10 kN (Fig. 4a, S-10a)",
            },
            of: Quantity::DrawbarPull,
            cases: CaseSet::All,
            sample: Sample::Points,
            min: Interval::new(Bound::Closed(-15.0), Bound::Open(-10.0)),
            max: Interval::at_most(5.0),
            largest_magnitude: Interval::ANY,
        }),
        Claim::RangeWithin(RangeWithin {
            says: Statement {
                quantity: "T range over ±0.8 slip, all loads",
                paper: "axis −3…3 kN·m, |T| above 2 kN·m (Fig. 4b, S-10a)",
            },
            of: Quantity::Torque,
            cases: CaseSet::All,
            sample: Sample::Points,
            min: Interval::at_least(-3.0),
            max: Interval::at_most(3.0),
            largest_magnitude: Interval::above(2.0),
        }),
        Claim::RangeWithin(RangeWithin {
            says: Statement {
                quantity: "T at s = −0.8 for 5 / 7 / 9 kN",
                paper: "negative, reaching −2…−3 kN·m (S-10 (vii))",
            },
            of: Quantity::Torque,
            cases: CaseSet::All,
            sample: Sample::Each(Measure::AtSlip(-0.8)),
            min: Interval::closed(-3.0, -2.0),
            max: Interval::below(0.0),
            largest_magnitude: Interval::ANY,
        }),
        Claim::Custom(braking_asymmetry),
    ],
};

/// `|F_x(−0.5)| / |F_x(+0.5)|` at each load: compaction resists motion whether the wheel
/// brakes or drives, so braking pulls far harder than driving pushes. A ratio of two readings
/// of one curve, which no claim of the vocabulary takes.
fn braking_asymmetry(cx: &ClaimContext<'_>) -> Result<Vec<Check>, FigureError> {
    let ratios: Vec<Option<f64>> = cx
        .figure
        .loads
        .iter()
        .map(|&l| {
            let fx = cx.points(CASE, l, Quantity::DrawbarPull);
            match (value_at(&fx, -0.5), value_at(&fx, 0.5)) {
                (Some(neg), Some(pos)) if pos.abs() > 0.0 => Some(neg.abs() / pos.abs()),
                _ => None,
            }
        })
        .collect();
    Ok(vec![check(
        cx.soil,
        "|Fx(−0.5)| / |Fx(+0.5)| for 5 / 7 / 9 kN",
        "|Fx| much higher for negative slip: compaction always resists motion (Sec. 2.3); \
         read as a ratio ≥ 2",
        ratios
            .iter()
            .map(|v| fmt_opt(*v, 1))
            .collect::<Vec<_>>()
            .join(" / "),
        ratios.iter().all(|r| r.is_some_and(|r| r >= 2.0)),
    )])
}
