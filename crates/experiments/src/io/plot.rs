//! Line plots of the figures (PNG and SVG) with plotters and the committed DejaVu Sans font.
//!
//! A [`PlotSpec`] is a grid of [`Panel`]s (rows × columns), each a set of labelled line series,
//! laid out like the paper's panels (a), (b); one row per soil reading.

use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

use crate::io::files::{commit_temp, temp_path};

/// The font family name the embedded font is registered under.
const FONT: &str = "sans-serif";
/// DejaVu Sans (licence in `assets/fonts/DejaVu-LICENSE.txt`), embedded so that plots never
/// depend on system fonts.
static FONT_BYTES: &[u8] = include_bytes!("../../../../assets/fonts/DejaVuSans.ttf");

/// Why a plot could not be drawn.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlotError {
    /// The embedded font could not be registered.
    #[error("the embedded font could not be loaded")]
    Font,
    /// plotters failed to draw or to write the file.
    #[error("{path}: plotting failed: {message}")]
    Draw {
        /// The file being drawn.
        path: String,
        /// The backend's message.
        message: String,
    },
}

/// One labelled line.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points `(x, y)` in plot units.
    pub points: Vec<(f64, f64)>,
    /// Draw markers at the points as well as the line.
    pub markers: bool,
}

/// One panel (axes) of a figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Panel caption, e.g. `(a) dry_sand`.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Lines.
    pub series: Vec<Series>,
}

/// A figure: panels laid out row by row.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotSpec {
    /// Figure caption.
    pub title: String,
    /// Number of panel rows.
    pub rows: usize,
    /// Number of panel columns.
    pub cols: usize,
    /// Panels, row-major.
    pub panels: Vec<Panel>,
}

fn font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok());
    if ok { Ok(()) } else { Err(PlotError::Font) }
}

const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 90, 181),
    RGBColor(220, 50, 32),
    RGBColor(0, 140, 70),
    RGBColor(150, 60, 170),
    RGBColor(230, 140, 0),
    RGBColor(90, 90, 90),
    RGBColor(0, 170, 190),
];

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 0.5 };
    (lo - pad, hi + pad)
}

/// The corner of the axes with the fewest points, where the legend hides the least.
fn emptiest_corner(panel: &Panel, x: (f64, f64), y: (f64, f64)) -> SeriesLabelPosition {
    // Legend box as a fraction of the axes: about 45 % wide, 8 % high per series.
    let (fx, fy) = (0.45, (0.08 * panel.series.len() as f64).min(0.6));
    let corners = [
        (SeriesLabelPosition::UpperLeft, false, true),
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::LowerRight, true, false),
        (SeriesLabelPosition::LowerLeft, false, false),
    ];
    let count = |right: bool, upper: bool| {
        panel
            .series
            .iter()
            .flat_map(|s| &s.points)
            .filter(|p| {
                let u = (p.0 - x.0) / (x.1 - x.0);
                let v = (p.1 - y.0) / (y.1 - y.0);
                let in_x = if right { u >= 1.0 - fx } else { u <= fx };
                let in_y = if upper { v >= 1.0 - fy } else { v <= fy };
                in_x && in_y
            })
            .count()
    };
    // Ties keep the earlier corner (upper left first), so the choice is deterministic.
    let mut best = (SeriesLabelPosition::UpperLeft, usize::MAX);
    for (pos, right, upper) in corners {
        let n = count(right, upper);
        if n < best.1 {
            best = (pos, n);
        }
    }
    best.0
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let pts = || panel.series.iter().flat_map(|s| s.points.iter());
    let (x0, x1) = range(pts().map(|p| p.0));
    let (y0, y1) = range(pts().map(|p| p.1));
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, (FONT, 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for (i, s) in panel.series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let style = ShapeStyle::from(&color).stroke_width(2);
        chart
            .draw_series(LineSeries::new(s.points.iter().copied(), style))?
            .label(s.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        if s.markers {
            chart.draw_series(
                s.points
                    .iter()
                    .map(|&p| Circle::new(p, 3, ShapeStyle::from(&color).filled())),
            )?;
        }
    }
    chart
        .configure_series_labels()
        .label_font((FONT, 13))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(emptiest_corner(panel, (x0, x1), (y0, y1)))
        .draw()?;
    Ok(())
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    spec: &PlotSpec,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let root = root.titled(&spec.title, (FONT, 22))?;
    let areas = root.split_evenly((spec.rows.max(1), spec.cols.max(1)));
    for (area, panel) in areas.iter().zip(&spec.panels) {
        draw_panel(area, panel)?;
    }
    root.present()?;
    Ok(())
}

/// Pixel size of a figure: 640 × 420 per panel plus the title.
fn size(spec: &PlotSpec) -> (u32, u32) {
    let cols = u32::try_from(spec.cols.max(1)).unwrap_or(1);
    let rows = u32::try_from(spec.rows.max(1)).unwrap_or(1);
    (640 * cols, 420 * rows + 40)
}

/// Draws `spec` to `png` and `svg`, each written atomically.
pub fn render(spec: &PlotSpec, png: &Path, svg: &Path) -> Result<(), PlotError> {
    font()?;
    let err = |path: &Path, e: &dyn std::fmt::Display| PlotError::Draw {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let dims = size(spec);
    for (path, is_png) in [(png, true), (svg, false)] {
        let tmp = temp_path(path);
        let drawn = if is_png {
            draw(BitMapBackend::new(&tmp, dims).into_drawing_area(), spec)
                .map_err(|e| err(path, &e))
        } else {
            draw(SVGBackend::new(&tmp, dims).into_drawing_area(), spec).map_err(|e| err(path, &e))
        };
        if let Err(e) = drawn.and_then(|()| commit_temp(&tmp, path).map_err(|e| err(path, &e))) {
            let _ = std::fs::remove_file(&tmp);
            return Err(e);
        }
    }
    Ok(())
}
