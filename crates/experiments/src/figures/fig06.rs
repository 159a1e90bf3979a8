//! Fig. 6: tractive efficiency vs slip 0.02…0.90 of the rigid wheel on dry sand: (a) tire
//! sizes and the multi-pass effect at 7 kN, (b) loads 5, 7, 9 kN with the nominal tire.

use super::slip::{
    BeatsNominal, CaseSet, Claim, Direction, Interval, Measure, NOMINAL, PeakSlipWithin, Quantity,
    RangeWithin, RelativeDrop, Sample, SeriesOf, SlipCase, SlipFigure, SlipGrid, SlipPanel,
    Statement, Trend,
};
use super::{LOADS_N, NOMINAL_LOAD_N, SAND};
use crate::engine::slip::HistoryRule;

/// The slip grid of the efficiency figures: 0.02…0.90 step 0.02 (quick: step 0.08, plus
/// s = 0.20, where Fig. 7's sinkage claims read).
pub const SLIPS: SlipGrid = SlipGrid {
    from_pct: 2,
    to_pct: 90,
    step_pct: 2,
    quick_step_pct: 8,
    quick_also_pct: &[20],
};

/// The case of a second pass after a driven first pass at the same slip (Figs 6 and 7).
pub(super) const SECOND_PASS: &str = "second_pass_after_driven";
/// The case of the larger tire, R = 0.45 m (Figs 6 and 7).
pub(super) const LARGER: &str = "radius_0.45";
const LARGER_WIDER: &str = "radius_0.45_width_0.325";
/// The cases of the load panel: the nominal tire at 5, 7 and 9 kN (Figs 6 and 7).
pub(super) const LOAD_CASES: [&str; 3] = ["load_5000", "load_7000", "load_9000"];

/// Fig. 6 of the paper.
pub static FIG06: SlipFigure = SlipFigure {
    id: "fig06",
    title: "Fig. 6: tractive efficiency vs slip, rigid wheel on dry sand",
    soils: &SAND,
    cases: &[
        // Panel (a): sizes and multi-pass at the nominal load.
        SlipCase::new(NOMINAL, "Nominal (R = 0.4 m, b = 0.265 m)"),
        SlipCase::new(SECOND_PASS, "2nd pass (1st pass driven)")
            .history(HistoryRule::PreviousAtSameSlip { n_passes: 1 }),
        SlipCase::new(LARGER, "R = 0.45 m, b = 0.265 m").radius(0.45),
        SlipCase::new(LARGER_WIDER, "R = 0.45 m, b = 0.325 m")
            .radius(0.45)
            .width(0.325),
        // Panel (b): loads with the nominal tire.
        SlipCase::new(LOAD_CASES[0], "Fz = 5000 N").load(LOADS_N[0]),
        SlipCase::new(LOAD_CASES[1], "Fz = 7000 N").load(LOADS_N[1]),
        SlipCase::new(LOAD_CASES[2], "Fz = 9000 N").load(LOADS_N[2]),
    ],
    loads: &[NOMINAL_LOAD_N],
    slips: SLIPS,
    panels: &[
        SlipPanel {
            title: "{soil}, Fz = 7000 N",
            y_label: "tractive efficiency [-]",
            quantity: Quantity::DrivingEfficiency,
            series: SeriesOf::Cases {
                cases: &[NOMINAL, SECOND_PASS, LARGER, LARGER_WIDER],
                load_n: None,
            },
        },
        SlipPanel {
            title: "{soil}, nominal tire",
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
                paper: "axis 0–0.8 (Fig. 6); read as peaks in the upper half, 0.4–0.8",
            },
            of: Quantity::TractiveEfficiency,
            cases: CaseSet::All,
            sample: Sample::Each(Measure::Peak),
            min: Interval::at_least(0.4),
            max: Interval::at_most(0.8),
            largest_magnitude: Interval::ANY,
        }),
        more_efficient(LARGER, "a larger tire is more efficient (Sec. 2.4)"),
        more_efficient(
            LARGER_WIDER,
            "a larger and wider tire is more efficient (Sec. 2.4)",
        ),
        more_efficient(
            SECOND_PASS,
            "a successive pass is more efficient (Sec. 2.4)",
        ),
        Claim::Trend(Trend {
            says: Statement {
                quantity: "peak η_t at 5 / 7 / 9 kN",
                paper: "higher load has a marginal negative effect (Sec. 2.4); read as decreasing \
                        with a 5→9 kN drop ≤ 10 % of the 7 kN peak",
            },
            of: Quantity::TractiveEfficiency,
            measure: Measure::Peak,
            cases: &LOAD_CASES,
            each: Direction::Lower,
            max_drop: Some(RelativeDrop {
                relative_to: LOAD_CASES[1],
                at_most: 0.10,
            }),
        }),
    ],
};

/// Claim: `case` has a higher peak η_t than the nominal case.
pub(super) const fn more_efficient(case: &'static str, paper: &'static str) -> Claim {
    Claim::BeatsNominal(BeatsNominal {
        says: Statement {
            quantity: "peak η_t: {case} vs nominal",
            paper,
        },
        case,
        of: Quantity::TractiveEfficiency,
        measure: Measure::Peak,
        better: Direction::Higher,
    })
}
