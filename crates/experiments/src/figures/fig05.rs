//! Fig. 5: multi-pass influence on drawbar pull (a) and sinkage (b) of the rigid wheel on dry
//! sand, slip 0…0.8, `F_z` = 5, 7, 9 kN, first pass and second passes after a towed or a
//! driven first pass (S-8). The sinkage of a second pass is below the rut.

use terrain::PassHistory;

use super::slip::{
    Bound, CaseSet, Claim, Direction, Interval, Order, Quantity, RangeWithin, Sample, SeriesOf,
    SlipCase, SlipFigure, SlipGrid, SlipPanel, Statement,
};
use super::{LOADS_N, NOMINAL_LOAD_N, SAND};
use crate::engine::slip::HistoryRule;

const FIRST: &str = "first_pass";
const AFTER_TOWED: &str = "second_pass_after_towed";
const AFTER_DRIVEN: &str = "second_pass_after_driven";
const CASES: [&str; 3] = [FIRST, AFTER_TOWED, AFTER_DRIVEN];

const MORE_FX: &str = "drawbar pull increases at the successive passage (Sec. 2.3)";
const LESS_Z: &str = "relative sinkage decreases because of compaction (Sec. 2.3)";

/// Fig. 5 of the paper. The slip grid is 0…0.8 step 0.05 (quick: 0.20).
pub static FIG05: SlipFigure = SlipFigure {
    id: "fig05",
    title: "Fig. 5: multi-pass drawbar pull and sinkage vs slip, rigid wheel on dry sand",
    soils: &SAND,
    cases: &[
        SlipCase::new(FIRST, "1st pass"),
        SlipCase::new(AFTER_TOWED, "2nd pass (1st pass towed)").history(HistoryRule::Fixed(
            PassHistory {
                n_passes: 1,
                previous_slip: 0.0,
            },
        )),
        SlipCase::new(AFTER_DRIVEN, "2nd pass (1st pass driven)")
            .history(HistoryRule::PreviousAtSameSlip { n_passes: 1 }),
    ],
    loads: &LOADS_N,
    slips: SlipGrid {
        from_pct: 0,
        to_pct: 80,
        step_pct: 5,
        quick_step_pct: 20,
        quick_also_pct: &[],
    },
    panels: &[
        SlipPanel {
            title: "{soil}, Fz = 7000 N",
            y_label: "Fx [kN]",
            quantity: Quantity::DrawbarPull,
            series: SeriesOf::Cases {
                cases: &CASES,
                load_n: Some(NOMINAL_LOAD_N),
            },
        },
        SlipPanel {
            title: "{soil}, Fz = 7000 N",
            y_label: "sinkage below the rut [mm]",
            quantity: Quantity::Sinkage,
            series: SeriesOf::Cases {
                cases: &CASES,
                load_n: Some(NOMINAL_LOAD_N),
            },
        },
    ],
    claims: &[
        // The paper's Fig. 5 has one load (not stated); S-10a compares each load with its axes.
        Claim::EachLoad(&[
            Claim::RangeWithin(RangeWithin {
                says: Statement {
                    quantity: "Fx range at {load} N, all cases",
                    paper: "axis −0.5…3 kN: minimum in (−0.5, 0) kN, maximum above 2.5 kN \
                            (Fig. 5a, S-10a)",
                },
                of: Quantity::DrawbarPull,
                cases: CaseSet::All,
                sample: Sample::Points,
                min: Interval::open(-0.5, 0.0),
                max: Interval::new(Bound::Open(2.5), Bound::Closed(3.0)),
                largest_magnitude: Interval::ANY,
            }),
            Claim::RangeWithin(RangeWithin {
                says: Statement {
                    quantity: "sinkage range at {load} N, all cases",
                    paper: "axis 0–200 mm, maximum above 150 mm (Fig. 5b, S-10a)",
                },
                of: Quantity::Sinkage,
                cases: CaseSet::All,
                sample: Sample::Points,
                min: Interval::ANY,
                max: Interval::new(Bound::Open(150.0), Bound::Closed(200.0)),
                largest_magnitude: Interval::ANY,
            }),
        ]),
        order(
            "Fx: 2nd pass (towed 1st) − 1st pass",
            MORE_FX,
            Quantity::DrawbarPull,
            (FIRST, AFTER_TOWED),
            Direction::Higher,
        ),
        order(
            "Fx: 2nd pass (driven 1st) − 1st pass",
            MORE_FX,
            Quantity::DrawbarPull,
            (FIRST, AFTER_DRIVEN),
            Direction::Higher,
        ),
        order(
            "sinkage: 2nd pass (towed 1st) − 1st pass",
            LESS_Z,
            Quantity::Sinkage,
            (FIRST, AFTER_TOWED),
            Direction::Lower,
        ),
        order(
            "sinkage: 2nd pass (driven 1st) − 1st pass",
            LESS_Z,
            Quantity::Sinkage,
            (FIRST, AFTER_DRIVEN),
            Direction::Lower,
        ),
        order(
            "Fx: 2nd pass after driven − after towed",
            "a slipping first pass changes the soil more than a towed one (Sec. 2.2, Fig. 3)",
            Quantity::DrawbarPull,
            (AFTER_TOWED, AFTER_DRIVEN),
            Direction::Higher,
        ),
    ],
};

/// `other` lies on side `other_is` of `base` at every load and slip `s > 0`.
const fn order(
    quantity: &'static str,
    paper: &'static str,
    of: Quantity,
    (base, other): (&'static str, &'static str),
    other_is: Direction,
) -> Claim {
    Claim::Order(Order {
        says: Statement { quantity, paper },
        of,
        base,
        other,
        other_is,
    })
}
