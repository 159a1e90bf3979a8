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
    /// Draw the line through the points (false: markers only, e.g. a scattered grid).
    pub line: bool,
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
        let line = if s.line { s.points.as_slice() } else { &[] };
        chart
            .draw_series(LineSeries::new(line.iter().copied(), style))?
            .label(s.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        if s.markers || !s.line {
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

/// A figure that any plotters backend can draw.
trait Figure {
    fn draw_on<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>;
}

impl Figure for PlotSpec {
    fn draw_on<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        draw(root, self)
    }
}

/// Draws `figure` at `dims` pixels to `png` and `svg`, each written atomically.
fn write_figure(
    figure: &impl Figure,
    dims: (u32, u32),
    png: &Path,
    svg: &Path,
) -> Result<(), PlotError> {
    font()?;
    let err = |path: &Path, e: &dyn std::fmt::Display| PlotError::Draw {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    for (path, is_png) in [(png, true), (svg, false)] {
        let tmp = temp_path(path);
        let drawn = if is_png {
            figure
                .draw_on(BitMapBackend::new(&tmp, dims).into_drawing_area())
                .map_err(|e| err(path, &e))
        } else {
            figure
                .draw_on(SVGBackend::new(&tmp, dims).into_drawing_area())
                .map_err(|e| err(path, &e))
        };
        if let Err(e) = drawn.and_then(|()| commit_temp(&tmp, path).map_err(|e| err(path, &e))) {
            let _ = std::fs::remove_file(&tmp);
            return Err(e);
        }
    }
    Ok(())
}

/// Draws `spec` to `png` and `svg`, each written atomically.
pub fn render(spec: &PlotSpec, png: &Path, svg: &Path) -> Result<(), PlotError> {
    write_figure(spec, size(spec), png, svg)
}

/// How the cells of a heat map are coloured.
#[derive(Debug, Clone, PartialEq)]
pub enum Fill {
    /// A continuous value from `min` to `max` (light yellow to dark blue), with the colour
    /// bar's label.
    Scale {
        /// Value of the lightest colour.
        min: f64,
        /// Value of the darkest colour.
        max: f64,
        /// Colour-bar label with unit.
        label: String,
    },
    /// Categories: a cell's value is the index into this list of labels.
    Categories(Vec<String>),
}

/// One heat-map panel: cells on the grid `x × y`, `values[j * x.len() + i]` at
/// `(x[i], y[j])`, `None` for a cell with no value (drawn grey).
#[derive(Debug, Clone, PartialEq)]
pub struct HeatPanel {
    /// Panel caption.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Cell centres along x, increasing.
    pub x: Vec<f64>,
    /// Cell centres along y, increasing.
    pub y: Vec<f64>,
    /// The values, row by row (`y` outer).
    pub values: Vec<Option<f64>>,
}

/// A figure of heat maps sharing one [`Fill`].
#[derive(Debug, Clone, PartialEq)]
pub struct HeatSpec {
    /// Figure caption.
    pub title: String,
    /// Number of panel columns (rows follow).
    pub cols: usize,
    /// The panels.
    pub panels: Vec<HeatPanel>,
    /// The colouring.
    pub fill: Fill,
}

/// Categorical colours of heat maps (the first is `go`).
const CATEGORY_COLORS: [RGBColor; 8] = [
    RGBColor(26, 150, 65),
    RGBColor(253, 174, 97),
    RGBColor(215, 25, 28),
    RGBColor(120, 80, 170),
    RGBColor(140, 90, 40),
    RGBColor(40, 40, 40),
    RGBColor(150, 150, 150),
    RGBColor(0, 170, 190),
];

/// The scale's colour at `t ∈ [0, 1]`: light yellow to dark blue.
fn scale_color(t: f64) -> RGBColor {
    let stops = [
        (255.0, 255.0, 204.0),
        (161.0, 218.0, 180.0),
        (65.0, 182.0, 196.0),
        (44.0, 127.0, 184.0),
        (37.0, 52.0, 148.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (stops.len() - 1) as f64;
    let k = (x.floor() as usize).min(stops.len() - 2);
    let f = x - k as f64;
    let (a, b) = (stops[k], stops[k + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

fn cell_color(fill: &Fill, v: Option<f64>) -> RGBColor {
    match (fill, v) {
        (_, None) => RGBColor(225, 225, 225),
        (Fill::Scale { min, max, .. }, Some(v)) => {
            let span = if max > min { max - min } else { 1.0 };
            scale_color((v - min) / span)
        }
        (Fill::Categories(_), Some(v)) => {
            CATEGORY_COLORS[(v.max(0.0) as usize) % CATEGORY_COLORS.len()]
        }
    }
}

/// Cell edges: midpoints between centres, half a step beyond the ends.
fn edges(c: &[f64]) -> Vec<f64> {
    match c {
        [] => vec![0.0, 1.0],
        [one] => vec![one - 0.5, one + 0.5],
        _ => {
            let mut e = Vec::with_capacity(c.len() + 1);
            e.push(c[0] - 0.5 * (c[1] - c[0]));
            for w in c.windows(2) {
                e.push(0.5 * (w[0] + w[1]));
            }
            let n = c.len();
            e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
            e
        }
    }
}

fn draw_heat_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &HeatPanel,
    fill: &Fill,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (ex, ey) = (edges(&panel.x), edges(&panel.y));
    let (x0, x1) = (ex[0], ex[ex.len() - 1]);
    let (y0, y1) = (ey[0], ey[ey.len() - 1]);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, (FONT, 18))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .draw()?;
    let nx = panel.x.len();
    chart.draw_series(panel.values.iter().enumerate().map(|(k, v)| {
        let (i, j) = (k % nx.max(1), k / nx.max(1));
        let (xa, xb) = (ex[i], ex[(i + 1).min(ex.len() - 1)]);
        let (ya, yb) = (ey[j.min(ey.len() - 2)], ey[(j + 1).min(ey.len() - 1)]);
        Rectangle::new([(xa, ya), (xb, yb)], cell_color(fill, *v).filled())
    }))?;
    Ok(())
}

/// The legend or colour bar of a heat map, in its own area.
fn draw_key<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fill: &Fill,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (w, h) = area.dim_in_pixel();
    let (w, h) = (i32::try_from(w).unwrap_or(0), i32::try_from(h).unwrap_or(0));
    let text = TextStyle::from((FONT, 14).into_font());
    match fill {
        Fill::Categories(labels) => {
            for (k, label) in labels.iter().enumerate() {
                let y = 60 + 26 * i32::try_from(k).unwrap_or(0);
                let color = CATEGORY_COLORS[k % CATEGORY_COLORS.len()];
                area.draw(&Rectangle::new([(10, y), (28, y + 18)], color.filled()))?;
                area.draw(&Text::new(label.clone(), (34, y + 2), text.clone()))?;
            }
            let y = 60 + 26 * i32::try_from(labels.len()).unwrap_or(0);
            area.draw(&Rectangle::new(
                [(10, y), (28, y + 18)],
                RGBColor(225, 225, 225).filled(),
            ))?;
            area.draw(&Text::new("no point", (34, y + 2), text))?;
        }
        Fill::Scale { min, max, label } => {
            let (top, bottom) = (60, (h - 60).max(80));
            let steps = 100;
            for s in 0..steps {
                let t0 = top + (bottom - top) * s / steps;
                let t1 = top + (bottom - top) * (s + 1) / steps;
                let v = 1.0 - f64::from(s) / f64::from(steps);
                area.draw(&Rectangle::new(
                    [(10, t0), (34, t1)],
                    scale_color(v).filled(),
                ))?;
            }
            area.draw(&Text::new(format!("{max:.0}"), (40, top - 6), text.clone()))?;
            area.draw(&Text::new(
                format!("{min:.0}"),
                (40, bottom - 8),
                text.clone(),
            ))?;
            area.draw(&Text::new(label.clone(), (6, 20), text.clone()))?;
            area.draw(&Text::new(
                "grey: no go",
                (6, (bottom + 20).min(h - 20)),
                text,
            ))?;
            let _ = w;
        }
    }
    Ok(())
}

fn draw_heat<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    spec: &HeatSpec,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let root = root.titled(&spec.title, (FONT, 20))?;
    let (w, _) = root.dim_in_pixel();
    let (maps, key) = root.split_horizontally(w.saturating_sub(170));
    let cols = spec.cols.max(1);
    let rows = spec.panels.len().div_ceil(cols).max(1);
    for (area, panel) in maps.split_evenly((rows, cols)).iter().zip(&spec.panels) {
        draw_heat_panel(area, panel, &spec.fill)?;
    }
    draw_key(&key, &spec.fill)?;
    root.present()?;
    Ok(())
}

impl Figure for HeatSpec {
    fn draw_on<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        draw_heat(root, self)
    }
}

/// Draws the heat maps of `spec` to `png` and `svg`, each written atomically: 520 × 420
/// pixels per panel, and a key on the right.
pub fn render_heat(spec: &HeatSpec, png: &Path, svg: &Path) -> Result<(), PlotError> {
    let cols = spec.cols.max(1);
    let rows = spec.panels.len().div_ceil(cols).max(1);
    let dims = (
        520 * u32::try_from(cols).unwrap_or(1) + 170,
        420 * u32::try_from(rows).unwrap_or(1) + 40,
    );
    write_figure(spec, dims, png, svg)
}
