//! Every figure as a reader of a paper would look at it: each quick figure is computed (in
//! memory, nothing is written), laid out as it is drawn, and checked by the plot lint
//! (`experiments::io::plot::lint`): no empty axis label or label without a unit, no title or
//! caption wider than its room in the embedded font, no two legend entries of a panel drawn
//! alike, no legend box over a plotted point, no panel letter used twice, no fractional tick
//! on an integer axis.

use std::path::Path;

use experiments::figures::{Context, Grid, registry};
use experiments::io::plot::{layout, lint};
use experiments::registry::Registry;

#[test]
fn every_quick_figure_passes_the_plot_lint() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data");
    let reg = Registry::builtin();
    let soils = reg.load_soil_dir(&data.join("soils")).expect("soils");
    let tire = reg
        .load_tire(
            &data
                .join("tires")
                .join(format!("{}.toml", experiments::figures::run::NOMINAL_TIRE)),
        )
        .expect("tire");
    let mut ctx = Context::new(soils, tire, Grid::Quick);
    ctx.data_dir = data;
    let mut defects = Vec::new();
    let mut linted = 0;
    for figure in registry() {
        let out = figure.compute(&ctx).expect("figure");
        let l = layout(&out.plot);
        assert_eq!(l.panels.len(), out.plot.panels.len(), "{}", figure.id());
        linted += 1;
        defects.extend(lint(&l).iter().map(|d| format!("{}: {d}", figure.id())));
    }
    assert_eq!(linted, registry().len());
    assert!(defects.is_empty(), "{}", defects.join("\n"));
}
