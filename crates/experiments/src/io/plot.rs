//! Line plots and heat maps of the figures (PNG and SVG) with plotters and the committed
//! DejaVu Sans font.
//!
//! A [`PlotSpec`] is a grid of [`Panel`]s (rows × columns), each a set of labelled series,
//! laid out like the paper's panels (a), (b); a [`HeatSpec`] is a grid of heat maps.
//!
//! Drawing goes in two steps. [`layout`] (and [`heat_layout`]) compute everything a reader
//! sees as data: the title's lines measured with the embedded font's metrics, each panel's
//! letter and caption, its plotting rectangle in pixels, axis ranges and ticks, every series'
//! style and the pixels of its points, and the legend's rectangle. The drawing code draws
//! exactly that layout, and [`lint`] checks it, so a test of the layout checks what is drawn:
//!
//! * one colour per entity across the panels of a figure: a series' entity is its label, so a
//!   data series and its fit that share a label share a hue, markers for the data and a line
//!   for the model (one legend entry shows both);
//! * a colour-blind-safe palette ([`PALETTE`]) with line styles and marker shapes, so that no
//!   two entries of a panel look alike;
//! * integer ticks on an axis whose values are all integers;
//! * titles and captions wrapped to the canvas;
//! * panels lettered (a), (b), … in reading order, once per figure (a caption's own leading
//!   letter is replaced);
//! * the legend in a corner or edge of the axes that holds no plotted point, else above the
//!   data with headroom, else beside the axes.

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

/// One labelled series: a line, markers, or both.
///
/// The label names the series' entity: series with the same label share one style (colour,
/// line style, marker) in every panel of a figure and one legend entry per panel. Give a data
/// series (`line: false`) and the model fitted to it the same label to draw them in one hue,
/// markers for the data and a line for the model.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label, and the entity the series shows.
    pub label: String,
    /// Points `(x, y)` in plot units; non-finite points are skipped (a line breaks there).
    pub points: Vec<(f64, f64)>,
    /// Draw markers at the points as well as the line.
    pub markers: bool,
    /// Draw the line through the points (false: markers only, e.g. measured data).
    pub line: bool,
}

/// One panel (axes) of a figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Panel caption without its letter, e.g. `dry_sand, Fz = 7000 N` (the layout letters the
    /// panels of a figure with more than one).
    pub title: String,
    /// x-axis label with unit, e.g. `slip s [-]`.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Series: their lines drawn in this order (the last on top), then their markers.
    pub series: Vec<Series>,
}

/// A figure: panels laid out row by row.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotSpec {
    /// Figure caption (wrapped to the canvas width).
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

/// The colours of series: the Okabe–Ito palette, safe for the common colour-vision
/// deficiencies (M. Okabe and K. Ito, "Color Universal Design (CUD): how to make figures and
/// presentations that are friendly to colorblind people", 2002/2008,
/// <https://jfly.uni-koeln.de/color/>), without its yellow (240, 228, 66), which is too light
/// for a thin line on white.
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(0, 0, 0),       // black
];

/// The stroke pattern of a line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Dash {
    /// Unbroken.
    Solid,
    /// 8 px dashes, 5 px gaps.
    Dashed,
    /// 2 px dots, 4 px gaps.
    Dotted,
    /// Dash, dot, dash, dot.
    DashDot,
}

impl Dash {
    const ALL: [Self; 4] = [Self::Solid, Self::Dashed, Self::Dotted, Self::DashDot];

    /// On and off lengths in pixels, repeated along the line (empty: solid).
    fn pattern(self) -> &'static [f64] {
        match self {
            Self::Solid => &[],
            Self::Dashed => &[8.0, 5.0],
            Self::Dotted => &[2.0, 4.0],
            Self::DashDot => &[8.0, 4.0, 2.0, 4.0],
        }
    }
}

/// The shape of a marker.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Marker {
    /// Filled circle.
    Circle,
    /// Filled square.
    Square,
    /// Filled triangle, point up.
    Triangle,
    /// Filled diamond.
    Diamond,
}

impl Marker {
    const ALL: [Self; 4] = [Self::Circle, Self::Square, Self::Triangle, Self::Diamond];
}

/// How an entity is drawn: its colour ([`PALETTE`] index), line style and marker shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Style {
    /// Index into [`PALETTE`].
    pub color: usize,
    /// Line style (used where the entity has a line).
    pub dash: Dash,
    /// Marker shape (used where the entity has markers).
    pub marker: Marker,
}

impl Style {
    /// The style of the `k`-th entity of a figure: colours and line styles both cycle, so
    /// that the first `7 × 4 = 28` entities differ in colour or in line style and marker.
    pub fn of_entity(k: usize) -> Self {
        Self {
            color: k % PALETTE.len(),
            dash: Dash::ALL[k % Dash::ALL.len()],
            marker: Marker::ALL[k % Marker::ALL.len()],
        }
    }

    fn rgb(self) -> RGBColor {
        PALETTE[self.color % PALETTE.len()]
    }
}

/// A rectangle in pixels of the canvas, `x0..x1` × `y0..y1` (ends excluded), y down.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rect {
    /// Left edge.
    pub x0: i32,
    /// Top edge.
    pub y0: i32,
    /// Right edge (excluded).
    pub x1: i32,
    /// Bottom edge (excluded).
    pub y1: i32,
}

impl Rect {
    /// The `k`-th cell, row by row, of a grid of `cols` columns of cells `size` = (width,
    /// height) pixels, below a band of `top` pixels (the figure's title).
    fn cell(k: usize, cols: usize, size: (i32, i32), top: i32) -> Self {
        let (pw, ph) = size;
        let (r, c) = (
            i32::try_from(k / cols).unwrap_or(0),
            i32::try_from(k % cols).unwrap_or(0),
        );
        Self {
            x0: c * pw,
            y0: top + r * ph,
            x1: (c + 1) * pw,
            y1: top + (r + 1) * ph,
        }
    }

    /// Whether pixel `p` lies inside.
    pub fn contains(&self, p: (i32, i32)) -> bool {
        p.0 >= self.x0 && p.0 < self.x1 && p.1 >= self.y0 && p.1 < self.y1
    }

    /// The rectangle grown by `d` pixels on every side.
    pub fn grown(&self, d: i32) -> Self {
        Self {
            x0: self.x0 - d,
            y0: self.y0 - d,
            x1: self.x1 + d,
            y1: self.y1 + d,
        }
    }

    /// Whether the segment from `a` to `b` passes through the rectangle (Liang–Barsky).
    fn meets_segment(&self, a: (i32, i32), b: (i32, i32)) -> bool {
        let (x0, y0) = (f64::from(a.0), f64::from(a.1));
        let (dx, dy) = (f64::from(b.0) - x0, f64::from(b.1) - y0);
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        let edges = [
            (-dx, x0 - f64::from(self.x0)),
            (dx, f64::from(self.x1) - x0),
            (-dy, y0 - f64::from(self.y0)),
            (dy, f64::from(self.y1) - y0),
        ];
        for (p, q) in edges {
            if p == 0.0 {
                if q < 0.0 {
                    return false;
                }
            } else {
                let t = q / p;
                if p < 0.0 {
                    t0 = t0.max(t);
                } else {
                    t1 = t1.min(t);
                }
                if t0 > t1 {
                    return false;
                }
            }
        }
        true
    }
}

/// One line of text as drawn: its words, its width measured with the embedded font, and its
/// top-left pixel.
#[derive(Debug, Clone, PartialEq)]
pub struct TextLine {
    /// The text.
    pub text: String,
    /// Width in pixels, from the embedded font's metrics at `size`.
    pub width: u32,
    /// Font size in pixels.
    pub size: u32,
    /// Left edge.
    pub x: i32,
    /// Top edge.
    pub y: i32,
}

/// One axis as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The label (with unit).
    pub label: String,
    /// The range of the axis, in plot units.
    pub range: (f64, f64),
    /// The tick values.
    pub ticks: Vec<f64>,
    /// Decimals of the tick labels.
    pub decimals: usize,
    /// Whether every value plotted on this axis is an integer (axle numbers, counts).
    pub integer: bool,
}

/// One series as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesLayout {
    /// Its label (entity).
    pub label: String,
    /// Its entity's style.
    pub style: Style,
    /// Whether a line is drawn.
    pub line: bool,
    /// Whether markers are drawn.
    pub markers: bool,
    /// Runs of consecutive finite points, in canvas pixels (a line is drawn along each run).
    pub runs: Vec<Vec<(i32, i32)>>,
}

/// One legend entry: an entity of the panel.
#[derive(Debug, Clone, PartialEq)]
pub struct LegendEntry {
    /// The label.
    pub label: String,
    /// The entity's style.
    pub style: Style,
    /// Whether the sample shows a line (some series of the entity has one).
    pub line: bool,
    /// Whether the sample shows a marker (some series of the entity has markers).
    pub marker: bool,
    /// The label's text as drawn.
    pub text: TextLine,
}

/// Where the legend of a panel went.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegendPlace {
    /// In a corner or at an edge of the axes, clear of the data.
    Inside,
    /// In the upper part of the axes, above the data (the y range extended for it).
    Headroom,
    /// Beside the axes, on the right.
    Outside,
}

/// The legend of a panel as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct Legend {
    /// Its box in canvas pixels.
    pub rect: Rect,
    /// Where it was placed.
    pub place: LegendPlace,
    /// Its entries, one per entity.
    pub entries: Vec<LegendEntry>,
}

/// One panel as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelLayout {
    /// The panel's cell of the canvas.
    pub area: Rect,
    /// The panel's letter, e.g. `(c)`, when the figure has more than one panel.
    pub letter: Option<String>,
    /// The caption's lines (letter first).
    pub caption: Vec<TextLine>,
    /// The plotting rectangle (inside the axes).
    pub plot: Rect,
    /// The x axis.
    pub x: Axis,
    /// The y axis.
    pub y: Axis,
    /// The series, in drawing order.
    pub series: Vec<SeriesLayout>,
    /// The legend, when the panel has labelled series with points.
    pub legend: Option<Legend>,
}

/// A figure as drawn: the canvas, the title's lines and the panels.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// Canvas size in pixels.
    pub canvas: (u32, u32),
    /// The title's lines.
    pub title: Vec<TextLine>,
    /// The panels, row-major.
    pub panels: Vec<PanelLayout>,
    /// The key area of a heat map (colour bar or category legend).
    pub key: Option<Rect>,
}

const PANEL_W: u32 = 640;
const PANEL_H: u32 = 420;
const HEAT_W: u32 = 520;
const KEY_W: u32 = 170;
const TITLE_SIZE: u32 = 22;
const CAPTION_SIZE: u32 = 18;
const LEGEND_SIZE: u32 = 13;
const MARGIN: i32 = 10;
const X_LABEL_AREA: i32 = 44;
const Y_LABEL_AREA: i32 = 64;
/// Marker radius in pixels; the legend keeps clear of a marker's whole disc.
pub const MARKER_R: i32 = 4;
const LEGEND_ROW: i32 = 18;
const LEGEND_SAMPLE: i32 = 30;
const LEGEND_PAD: i32 = 6;
const LEGEND_INSET: i32 = 6;

/// Width in pixels of `text` at `size`, from the embedded font, as plotters measures it when
/// it draws (zero before the font is registered).
pub fn text_width(text: &str, size: u32) -> u32 {
    if font().is_err() {
        return 0;
    }
    (FONT, f64::from(size))
        .into_font()
        .box_size(text)
        .map_or(0, |(w, _)| w)
}

/// Greedy word wrap of `text` into lines of at most `width` pixels at `size` (a single word
/// wider than that stays whole, and the lint reports it).
fn wrap(text: &str, size: u32, width: u32) -> Vec<(String, u32)> {
    let mut lines: Vec<(String, u32)> = Vec::new();
    let mut current = String::new();
    for word in text.split_whitespace() {
        let candidate = if current.is_empty() {
            word.to_owned()
        } else {
            format!("{current} {word}")
        };
        if current.is_empty() || text_width(&candidate, size) <= width {
            current = candidate;
        } else {
            let w = text_width(&current, size);
            lines.push((std::mem::take(&mut current), w));
            current = word.to_owned();
        }
    }
    if !current.is_empty() || lines.is_empty() {
        let w = text_width(&current, size);
        lines.push((current, w));
    }
    lines
}

fn line_height(size: u32) -> i32 {
    i32::try_from(size + size / 3).unwrap_or(24)
}

/// Centred text lines below `top` across `x0..x1`; returns the lines and the height used.
fn text_block(text: &str, size: u32, x0: i32, x1: i32, top: i32) -> (Vec<TextLine>, i32) {
    let avail = u32::try_from((x1 - x0 - 2 * MARGIN).max(1)).unwrap_or(1);
    let lines = wrap(text, size, avail);
    let lh = line_height(size);
    let out: Vec<TextLine> = lines
        .into_iter()
        .enumerate()
        .map(|(k, (text, width))| TextLine {
            x: x0 + (x1 - x0 - i32::try_from(width).unwrap_or(0)) / 2,
            y: top + 6 + lh * i32::try_from(k).unwrap_or(0),
            text,
            width,
            size,
        })
        .collect();
    let h = 6 + lh * i32::try_from(out.len()).unwrap_or(1) + 4;
    (out, h)
}

/// The letter of the `k`-th panel: `(a)`, `(b)`, …, `(z)`, `(aa)`, ….
fn letter(k: usize) -> String {
    let a = |i: usize| char::from(b'a' + u8::try_from(i % 26).unwrap_or(0));
    if k < 26 {
        format!("({})", a(k))
    } else {
        format!("({}{})", a(k / 26 - 1), a(k))
    }
}

/// A caption without a leading panel letter such as `(b) `.
fn strip_letter(caption: &str) -> &str {
    let b = caption.as_bytes();
    if b.len() >= 4 && b[0] == b'(' && b[1].is_ascii_lowercase() && b[2] == b')' && b[3] == b' ' {
        &caption[4..]
    } else {
        caption
    }
}

/// The panel's caption: its letter (when the figure has several panels) and its text.
fn caption_text(k: usize, n: usize, title: &str) -> (Option<String>, String) {
    let title = strip_letter(title);
    if n > 1 {
        let l = letter(k);
        let text = if title.is_empty() {
            l.clone()
        } else {
            format!("{l} {title}")
        };
        (Some(l), text)
    } else {
        (None, title.to_owned())
    }
}

fn is_integer(v: f64) -> bool {
    (v - v.round()).abs() < 1e-9
}

/// The range and ticks of an axis over `values` (finite ones), with `room` ticks at most.
/// `extend_top` is a fraction of the data span added above (legend headroom).
fn axis(label: &str, values: &[f64], room: usize, extend_top: f64) -> Axis {
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    let integer = !finite.is_empty() && finite.iter().all(|v| is_integer(*v));
    let (lo, hi) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
    let span = hi - lo;
    let pad = if integer && span <= 12.0 {
        0.5
    } else if span > 0.0 {
        0.05 * span
    } else {
        0.5 * lo.abs().max(1.0)
    };
    let (r0, mut r1) = (lo - pad, hi + pad);
    if extend_top > 0.0 {
        r1 = r0 + (r1 - r0) / (1.0 - extend_top);
    }
    let (ticks, decimals) = ticks((r0, r1), room.max(2), integer);
    Axis {
        label: label.to_owned(),
        range: (r0, r1),
        ticks,
        decimals,
        integer,
    }
}

/// Ticks at a "nice" step (1, 2 or 5 × 10^k; integers at least 1 on an integer axis), at most
/// `room` of them inside `range`, and the decimals their labels need.
fn ticks(range: (f64, f64), room: usize, integer: bool) -> (Vec<f64>, usize) {
    let span = range.1 - range.0;
    if !(span > 0.0 && span.is_finite()) {
        return (vec![range.0], 0);
    }
    let raw = span / room as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let mut step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    if integer {
        step = step.max(1.0).round();
    }
    let k0 = (range.0 / step).ceil() as i64;
    let k1 = (range.1 / step).floor() as i64;
    let ticks: Vec<f64> = (k0..=k1).map(|k| k as f64 * step).collect();
    let decimals = if integer || step >= 1.0 {
        0
    } else {
        usize::try_from((-step.log10().floor()) as i64).unwrap_or(0)
    };
    (ticks, decimals)
}

fn tick_label(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    // No "-0".
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_owned()
    } else {
        s
    }
}

/// The pixel of `v` on an axis from `a` to `b` (`a` at the range's start, `b` at its end,
/// rounded towards `a`).
#[allow(clippy::float_cmp)] // a range of one value (the layout's ranges never are one)
fn map_px(v: f64, range: (f64, f64), a: i32, b: i32) -> i32 {
    if range.1 == range.0 {
        return (b - a) / 2;
    }
    let t = (v - range.0) / (range.1 - range.0);
    let len = f64::from(b - a);
    if b > a {
        a + (len * t + 1e-3).floor() as i32
    } else {
        a + (len * t - 1e-3).ceil() as i32
    }
}

fn to_px(p: (f64, f64), plot: Rect, x: &Axis, y: &Axis) -> (i32, i32) {
    (
        map_px(p.0, x.range, plot.x0, plot.x1 - 1),
        map_px(p.1, y.range, plot.y1 - 1, plot.y0),
    )
}

/// The plotting rectangle inside a chart area: its margins, and room for the tick labels
/// and axis labels on the left and below.
fn plot_rect(chart: Rect, right_extra: i32) -> Rect {
    Rect {
        x0: chart.x0 + MARGIN + Y_LABEL_AREA,
        y0: chart.y0 + MARGIN,
        x1: chart.x1 - MARGIN - right_extra,
        y1: chart.y1 - MARGIN - X_LABEL_AREA,
    }
}

/// The entities of a figure in order of first appearance; an entity's style is its index's.
fn entities(spec: &PlotSpec) -> Vec<&str> {
    let mut out: Vec<&str> = Vec::new();
    for s in spec.panels.iter().flat_map(|p| &p.series) {
        if !out.contains(&s.label.as_str()) {
            out.push(&s.label);
        }
    }
    out
}

fn runs(points: &[(f64, f64)], plot: Rect, x: &Axis, y: &Axis) -> Vec<Vec<(i32, i32)>> {
    let mut out: Vec<Vec<(i32, i32)>> = Vec::new();
    let mut current = Vec::new();
    for &p in points {
        if p.0.is_finite() && p.1.is_finite() {
            current.push(to_px(p, plot, x, y));
        } else if !current.is_empty() {
            out.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        out.push(current);
    }
    out
}

/// Whether a legend at `rect` covers a point (the point's marker disc) or, with `lines`, a
/// drawn line of the panel.
fn covers(rect: Rect, series: &[SeriesLayout], lines: bool) -> bool {
    let grown = rect.grown(MARKER_R);
    series.iter().any(|s| {
        s.runs.iter().any(|run| {
            run.iter().any(|p| grown.contains(*p))
                || (lines
                    && s.line
                    && run
                        .windows(2)
                        .any(|w| rect.grown(2).meets_segment(w[0], w[1])))
        })
    })
}

/// Whether a series is drawn with markers: when it asks for them, when it has no line, and
/// when its line has no segment (a single point, or points between gaps), which would
/// otherwise draw nothing.
fn has_markers(s: &Series) -> bool {
    let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    s.markers || !s.line || !s.points.windows(2).any(|w| finite(&w[0]) && finite(&w[1]))
}

/// The legend's entries of a panel: its entities with points, in order of first series.
fn legend_entries(panel: &Panel, styles: &[(&str, Style)]) -> Vec<(String, Style, bool, bool)> {
    let mut out: Vec<(String, Style, bool, bool)> = Vec::new();
    for s in &panel.series {
        if !s.points.iter().any(|p| p.0.is_finite() && p.1.is_finite()) {
            continue;
        }
        let style = styles
            .iter()
            .find(|(l, _)| *l == s.label)
            .map_or(Style::of_entity(0), |e| e.1);
        let has_marker = has_markers(s);
        match out.iter_mut().find(|e| e.0 == s.label) {
            Some(e) => {
                e.2 |= s.line;
                e.3 |= has_marker;
            }
            None => out.push((s.label.clone(), style, s.line, has_marker)),
        }
    }
    out
}

fn legend_size(entries: &[(String, Style, bool, bool)]) -> (i32, i32, Vec<u32>) {
    let widths: Vec<u32> = entries
        .iter()
        .map(|e| text_width(&e.0, LEGEND_SIZE))
        .collect();
    let text = i32::try_from(widths.iter().copied().max().unwrap_or(0)).unwrap_or(0);
    let n = i32::try_from(entries.len()).unwrap_or(0);
    (
        3 * LEGEND_PAD + LEGEND_SAMPLE + text,
        2 * LEGEND_PAD + n * LEGEND_ROW,
        widths,
    )
}

/// Candidate legend boxes of size `w × h` inside `plot`, in order of preference: the four
/// corners, then the middles of the top, bottom, left and right edges.
fn candidates(plot: Rect, w: i32, h: i32) -> Vec<Rect> {
    let (l, r) = (plot.x0 + LEGEND_INSET, plot.x1 - LEGEND_INSET - w);
    let (t, b) = (plot.y0 + LEGEND_INSET, plot.y1 - LEGEND_INSET - h);
    let (cx, cy) = ((plot.x0 + plot.x1 - w) / 2, (plot.y0 + plot.y1 - h) / 2);
    [
        (l, t),
        (r, t),
        (r, b),
        (l, b),
        (cx, t),
        (cx, b),
        (l, cy),
        (r, cy),
    ]
    .into_iter()
    .filter(|&(x, y)| x >= plot.x0 && y >= plot.y0 && x + w <= plot.x1 && y + h <= plot.y1)
    .map(|(x, y)| Rect {
        x0: x,
        y0: y,
        x1: x + w,
        y1: y + h,
    })
    .collect()
}

/// Lays out one panel in `area` (its cell of the canvas).
fn panel_layout(
    panel: &Panel,
    k: usize,
    n: usize,
    area: Rect,
    styles: &[(&str, Style)],
) -> PanelLayout {
    let (letter, caption) = caption_text(k, n, &panel.title);
    let (caption, cap_h) = text_block(&caption, CAPTION_SIZE, area.x0, area.x1, area.y0);
    let chart = Rect {
        y0: area.y0 + cap_h,
        ..area
    };
    let xs: Vec<f64> = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .collect();
    let ys: Vec<f64> = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .collect();
    let entries = legend_entries(panel, styles);
    let (lw, lh, widths) = legend_size(&entries);
    let build = |right_extra: i32, extend_top: f64| {
        let plot = plot_rect(chart, right_extra);
        let x = axis(
            &panel.x_label,
            &xs,
            usize::try_from((plot.x1 - plot.x0) / 70).unwrap_or(2),
            0.0,
        );
        let y = axis(
            &panel.y_label,
            &ys,
            usize::try_from((plot.y1 - plot.y0) / 45).unwrap_or(2),
            extend_top,
        );
        let series: Vec<SeriesLayout> = panel
            .series
            .iter()
            .map(|s| SeriesLayout {
                label: s.label.clone(),
                style: styles
                    .iter()
                    .find(|(l, _)| *l == s.label)
                    .map_or(Style::of_entity(0), |e| e.1),
                line: s.line,
                markers: has_markers(s),
                runs: runs(&s.points, plot, &x, &y),
            })
            .collect();
        (plot, x, y, series)
    };
    let (mut plot, mut x, mut y, mut series) = build(0, 0.0);
    let mut legend_rect = None;
    if !entries.is_empty() {
        let inside = candidates(plot, lw, lh);
        let found = inside
            .iter()
            .find(|r| !covers(**r, &series, true))
            .or_else(|| inside.iter().find(|r| !covers(**r, &series, false)));
        if let Some(r) = found {
            legend_rect = Some((*r, LegendPlace::Inside));
        } else {
            let frac = f64::from(lh + 2 * LEGEND_INSET + MARKER_R) / f64::from(plot.y1 - plot.y0);
            if frac <= 0.4 {
                let (p2, x2, y2, s2) = build(0, frac);
                let top = candidates(p2, lw, lh);
                if let Some(r) = top.iter().take(2).find(|r| !covers(**r, &s2, false)) {
                    legend_rect = Some((*r, LegendPlace::Headroom));
                    (plot, x, y, series) = (p2, x2, y2, s2);
                }
            }
            if legend_rect.is_none() {
                let (p2, x2, y2, s2) = build(lw + LEGEND_INSET, 0.0);
                let r = Rect {
                    x0: p2.x1 + LEGEND_INSET,
                    y0: p2.y0,
                    x1: p2.x1 + LEGEND_INSET + lw,
                    y1: p2.y0 + lh,
                };
                legend_rect = Some((r, LegendPlace::Outside));
                (plot, x, y, series) = (p2, x2, y2, s2);
            }
        }
    }
    let legend = legend_rect.map(|(rect, place)| Legend {
        rect,
        place,
        entries: entries
            .into_iter()
            .zip(widths)
            .enumerate()
            .map(|(i, ((label, style, line, marker), width))| LegendEntry {
                text: TextLine {
                    text: label.clone(),
                    width,
                    size: LEGEND_SIZE,
                    x: rect.x0 + 2 * LEGEND_PAD + LEGEND_SAMPLE,
                    y: rect.y0 + LEGEND_PAD + LEGEND_ROW * i32::try_from(i).unwrap_or(0) + 2,
                },
                label,
                style,
                line,
                marker,
            })
            .collect(),
    });
    PanelLayout {
        area,
        letter,
        caption,
        plot,
        x,
        y,
        series,
        legend,
    }
}

/// The layout of a line-plot figure: 640 × 420 pixels per panel below the wrapped title.
pub fn layout(spec: &PlotSpec) -> Layout {
    let cols = spec.cols.max(1);
    let rows = spec.rows.max(1);
    let width = PANEL_W * u32::try_from(cols).unwrap_or(1);
    let w = i32::try_from(width).unwrap_or(i32::MAX);
    let (title, title_h) = text_block(&spec.title, TITLE_SIZE, 0, w, 0);
    let names = entities(spec);
    let styles: Vec<(&str, Style)> = names
        .iter()
        .enumerate()
        .map(|(k, l)| (*l, Style::of_entity(k)))
        .collect();
    let (pw, ph) = (
        i32::try_from(PANEL_W).unwrap_or(640),
        i32::try_from(PANEL_H).unwrap_or(420),
    );
    let n = spec.panels.len();
    let panels = spec
        .panels
        .iter()
        .take(rows * cols)
        .enumerate()
        .map(|(k, p)| {
            let area = Rect::cell(k, cols, (pw, ph), title_h);
            panel_layout(p, k, n, area, &styles)
        })
        .collect();
    let height = u32::try_from(title_h).unwrap_or(0) + PANEL_H * u32::try_from(rows).unwrap_or(1);
    Layout {
        canvas: (width, height),
        title,
        panels,
        key: None,
    }
}

fn draw_text<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    line: &TextLine,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.draw(&Text::new(
        line.text.clone(),
        (line.x, line.y),
        (FONT, f64::from(line.size)).into_font().color(&BLACK),
    ))
}

/// Cuts a pixel path into the drawn pieces of `dash`'s pattern.
fn dash_pieces(path: &[(i32, i32)], dash: Dash) -> Vec<Vec<(i32, i32)>> {
    let pattern = dash.pattern();
    if pattern.is_empty() || path.len() < 2 {
        return vec![path.to_vec()];
    }
    let mut pieces = Vec::new();
    let mut current: Vec<(i32, i32)> = Vec::new();
    let (mut k, mut left, mut on) = (0usize, pattern[0], true);
    let px = |x: f64, y: f64| (x.round() as i32, y.round() as i32);
    for w in path.windows(2) {
        let (ax, ay) = (f64::from(w[0].0), f64::from(w[0].1));
        let (bx, by) = (f64::from(w[1].0), f64::from(w[1].1));
        let len = (bx - ax).hypot(by - ay);
        let mut t = 0.0;
        if on && current.is_empty() {
            current.push(w[0]);
        }
        while len - t > left {
            t += left;
            let p = px(ax + (bx - ax) * t / len, ay + (by - ay) * t / len);
            if on {
                current.push(p);
                pieces.push(std::mem::take(&mut current));
            } else {
                current.push(p);
            }
            on = !on;
            k = (k + 1) % pattern.len();
            left = pattern[k];
        }
        left -= len - t;
        if on {
            current.push(w[1]);
        }
    }
    if on && current.len() > 1 {
        pieces.push(current);
    }
    pieces
}

fn draw_marker<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    marker: Marker,
    color: RGBColor,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let style = ShapeStyle::from(&color).filled();
    let r = MARKER_R;
    match marker {
        Marker::Circle => root.draw(&Circle::new((x, y), r, style)),
        Marker::Square => root.draw(&Rectangle::new(
            [(x - r + 1, y - r + 1), (x + r - 1, y + r - 1)],
            style,
        )),
        Marker::Triangle => root.draw(&Polygon::new(
            vec![(x, y - r - 1), (x + r + 1, y + r), (x - r - 1, y + r)],
            style,
        )),
        Marker::Diamond => root.draw(&Polygon::new(
            vec![
                (x, y - r - 1),
                (x + r + 1, y),
                (x, y + r + 1),
                (x - r - 1, y),
            ],
            style,
        )),
    }
}

fn draw_line<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    path: &[(i32, i32)],
    style: Style,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let stroke = ShapeStyle::from(&style.rgb()).stroke_width(2);
    for piece in dash_pieces(path, style.dash) {
        root.draw(&PathElement::new(piece, stroke))?;
    }
    Ok(())
}

fn draw_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    legend: &Legend,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let r = legend.rect;
    root.draw(&Rectangle::new(
        [(r.x0, r.y0), (r.x1, r.y1)],
        WHITE.mix(0.9).filled(),
    ))?;
    root.draw(&Rectangle::new([(r.x0, r.y0), (r.x1, r.y1)], BLACK))?;
    for e in &legend.entries {
        let cy = e.text.y + i32::try_from(LEGEND_SIZE / 2).unwrap_or(6);
        let (x0, x1) = (r.x0 + LEGEND_PAD, r.x0 + LEGEND_PAD + LEGEND_SAMPLE);
        if e.line {
            draw_line(root, &[(x0, cy), (x1, cy)], e.style)?;
        }
        if e.marker {
            draw_marker(root, ((x0 + x1) / 2, cy), e.style.marker, e.style.rgb())?;
        }
        draw_text(root, &e.text)?;
    }
    Ok(())
}

/// The axes of a panel, drawn from its layout: grid lines (with `mesh`), the axis lines,
/// ticks and their labels, and the axis labels.
fn draw_axes<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    p: &PanelLayout,
    mesh: bool,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    let r = p.plot;
    let grid = ShapeStyle::from(&RGBColor(228, 228, 228)).stroke_width(1);
    let ink = ShapeStyle::from(&BLACK).stroke_width(1);
    let label = |h, v| (FONT, 14).into_font().color(&BLACK).pos(Pos::new(h, v));
    let xs: Vec<(i32, f64)> =
        p.x.ticks
            .iter()
            .map(|&t| (map_px(t, p.x.range, r.x0, r.x1 - 1), t))
            .collect();
    let ys: Vec<(i32, f64)> =
        p.y.ticks
            .iter()
            .map(|&t| (map_px(t, p.y.range, r.y1 - 1, r.y0), t))
            .collect();
    if mesh {
        for &(x, _) in &xs {
            root.draw(&PathElement::new(vec![(x, r.y0), (x, r.y1 - 1)], grid))?;
        }
        for &(y, _) in &ys {
            root.draw(&PathElement::new(vec![(r.x0, y), (r.x1 - 1, y)], grid))?;
        }
    }
    root.draw(&PathElement::new(
        vec![(r.x0, r.y0), (r.x0, r.y1 - 1), (r.x1 - 1, r.y1 - 1)],
        ink,
    ))?;
    for &(x, t) in &xs {
        root.draw(&PathElement::new(vec![(x, r.y1 - 1), (x, r.y1 + 4)], ink))?;
        root.draw(&Text::new(
            tick_label(t, p.x.decimals),
            (x, r.y1 + 7),
            label(HPos::Center, VPos::Top),
        ))?;
    }
    for &(y, t) in &ys {
        root.draw(&PathElement::new(vec![(r.x0 - 5, y), (r.x0, y)], ink))?;
        root.draw(&Text::new(
            tick_label(t, p.y.decimals),
            (r.x0 - 8, y),
            label(HPos::Right, VPos::Center),
        ))?;
    }
    let desc = (FONT, 15).into_font().color(&BLACK);
    root.draw(&Text::new(
        p.x.label.clone(),
        ((r.x0 + r.x1) / 2, r.y1 + 26),
        desc.pos(Pos::new(HPos::Center, VPos::Top)),
    ))?;
    root.draw(&Text::new(
        p.y.label.clone(),
        (p.area.x0 + MARGIN, (r.y0 + r.y1) / 2),
        desc.transform(FontTransform::Rotate270)
            .pos(Pos::new(HPos::Center, VPos::Top)),
    ))?;
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    p: &PanelLayout,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    for line in &p.caption {
        draw_text(root, line)?;
    }
    draw_axes(root, p, true)?;
    // Lines first, then every marker over them: data stay visible on top of the models.
    for s in p.series.iter().filter(|s| s.line) {
        for run in &s.runs {
            draw_line(root, run, s.style)?;
        }
    }
    for s in p.series.iter().filter(|s| s.markers) {
        for &px in s.runs.iter().flatten() {
            draw_marker(root, px, s.style.marker, s.style.rgb())?;
        }
    }
    if let Some(legend) = &p.legend {
        draw_legend(root, legend)?;
    }
    Ok(())
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    layout: &Layout,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    for line in &layout.title {
        draw_text(root, line)?;
    }
    for p in &layout.panels {
        draw_panel(root, p)?;
    }
    root.present()?;
    Ok(())
}

/// A figure that any plotters backend can draw from its layout.
trait Figure {
    fn layout(&self) -> Layout;
    fn draw_on<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        layout: &Layout,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>;
}

impl Figure for PlotSpec {
    fn layout(&self) -> Layout {
        layout(self)
    }
    fn draw_on<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        layout: &Layout,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        draw(root, layout)
    }
}

/// Draws `figure` to `png` and `svg`, each written atomically.
fn write_figure(figure: &impl Figure, png: &Path, svg: &Path) -> Result<(), PlotError> {
    font()?;
    let layout = figure.layout();
    let dims = layout.canvas;
    let err = |path: &Path, e: &dyn std::fmt::Display| PlotError::Draw {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    for (path, is_png) in [(png, true), (svg, false)] {
        let tmp = temp_path(path);
        let drawn = if is_png {
            figure
                .draw_on(&BitMapBackend::new(&tmp, dims).into_drawing_area(), &layout)
                .map_err(|e| err(path, &e))
        } else {
            figure
                .draw_on(&SVGBackend::new(&tmp, dims).into_drawing_area(), &layout)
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
    write_figure(spec, png, svg)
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
    /// Panel caption without its letter.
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
    /// Figure caption (wrapped to the canvas width).
    pub title: String,
    /// Number of panel columns (rows follow).
    pub cols: usize,
    /// The panels.
    pub panels: Vec<HeatPanel>,
    /// The colouring.
    pub fill: Fill,
}

/// Categorical colours of heat maps (the first is `go`): the Okabe–Ito palette (see
/// [`PALETTE`]), its yellow last.
const CATEGORY_COLORS: [RGBColor; 8] = [
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(230, 159, 0),   // orange
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(0, 0, 0),       // black
    RGBColor(0, 114, 178),   // blue
    RGBColor(240, 228, 66),  // yellow
];

/// The scale's colour at `t ∈ [0, 1]`: light yellow to dark blue (ColorBrewer's YlGnBu,
/// sequential and safe for the common colour-vision deficiencies).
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

/// A heat map's axis: the cell edges' range, ticks at the cell centres when they fit (else
/// nice ticks).
fn heat_axis(label: &str, centres: &[f64], room: usize) -> Axis {
    let e = edges(centres);
    let range = (e[0], e[e.len() - 1]);
    let integer = !centres.is_empty() && centres.iter().all(|v| is_integer(*v));
    let (ticks, decimals) = if !centres.is_empty() && centres.len() <= room.max(2) {
        let decimals = if integer {
            0
        } else {
            (0..4)
                .find(|d| {
                    centres.iter().all(|v| {
                        let s = 10f64.powi(*d);
                        ((v * s) - (v * s).round()).abs() < 1e-6
                    })
                })
                .map_or(3, |d| usize::try_from(d).unwrap_or(3))
        };
        (centres.to_vec(), decimals)
    } else {
        ticks(range, room.max(2), integer)
    };
    Axis {
        label: label.to_owned(),
        range,
        ticks,
        decimals,
        integer,
    }
}

/// The layout of a heat-map figure: 520 × 420 pixels per panel and a key on the right, below
/// the wrapped title.
pub fn heat_layout(spec: &HeatSpec) -> Layout {
    let cols = spec.cols.max(1);
    let rows = spec.panels.len().div_ceil(cols).max(1);
    let width = HEAT_W * u32::try_from(cols).unwrap_or(1) + KEY_W;
    let w = i32::try_from(width).unwrap_or(i32::MAX);
    let (title, title_h) = text_block(&spec.title, TITLE_SIZE, 0, w, 0);
    let (pw, ph) = (
        i32::try_from(HEAT_W).unwrap_or(520),
        i32::try_from(PANEL_H).unwrap_or(420),
    );
    let n = spec.panels.len();
    let panels = spec
        .panels
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let area = Rect::cell(k, cols, (pw, ph), title_h);
            let (letter, caption) = caption_text(k, n, &p.title);
            let (caption, cap_h) = text_block(&caption, CAPTION_SIZE, area.x0, area.x1, area.y0);
            let plot = plot_rect(
                Rect {
                    y0: area.y0 + cap_h,
                    ..area
                },
                0,
            );
            PanelLayout {
                area,
                letter,
                caption,
                x: heat_axis(
                    &p.x_label,
                    &p.x,
                    usize::try_from((plot.x1 - plot.x0) / 45).unwrap_or(2),
                ),
                y: heat_axis(
                    &p.y_label,
                    &p.y,
                    usize::try_from((plot.y1 - plot.y0) / 30).unwrap_or(2),
                ),
                plot,
                series: Vec::new(),
                legend: None,
            }
        })
        .collect();
    let height = u32::try_from(title_h).unwrap_or(0) + PANEL_H * u32::try_from(rows).unwrap_or(1);
    Layout {
        canvas: (width, height),
        title,
        panels,
        key: Some(Rect {
            x0: w - i32::try_from(KEY_W).unwrap_or(170),
            y0: title_h,
            x1: w,
            y1: i32::try_from(height).unwrap_or(i32::MAX),
        }),
    }
}

fn draw_heat_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    p: &PanelLayout,
    panel: &HeatPanel,
    fill: &Fill,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    for line in &p.caption {
        draw_text(root, line)?;
    }
    draw_axes(root, p, false)?;
    let (ex, ey) = (edges(&panel.x), edges(&panel.y));
    let nx = panel.x.len().max(1);
    for (k, v) in panel.values.iter().enumerate() {
        let (i, j) = (k % nx, k / nx);
        if i + 1 >= ex.len() || j + 1 >= ey.len() {
            continue;
        }
        let a = to_px((ex[i], ey[j + 1]), p.plot, &p.x, &p.y);
        let b = to_px((ex[i + 1], ey[j]), p.plot, &p.x, &p.y);
        root.draw(&Rectangle::new([a, b], cell_color(fill, *v).filled()))?;
    }
    Ok(())
}

/// The legend or colour bar of a heat map, in its own area.
fn draw_key<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    key: Rect,
    fill: &Fill,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let area = root
        .clone()
        .shrink((key.x0, key.y0), (key.x1 - key.x0, key.y1 - key.y0));
    let h = key.y1 - key.y0;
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
        }
    }
    Ok(())
}

impl Figure for HeatSpec {
    fn layout(&self) -> Layout {
        heat_layout(self)
    }
    fn draw_on<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        layout: &Layout,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        for line in &layout.title {
            draw_text(root, line)?;
        }
        for (p, panel) in layout.panels.iter().zip(&self.panels) {
            draw_heat_panel(root, p, panel, &self.fill)?;
        }
        if let Some(key) = layout.key {
            draw_key(root, key, &self.fill)?;
        }
        root.present()?;
        Ok(())
    }
}

/// Draws the heat maps of `spec` to `png` and `svg`, each written atomically.
pub fn render_heat(spec: &HeatSpec, png: &Path, svg: &Path) -> Result<(), PlotError> {
    write_figure(spec, png, svg)
}

/// What a reader of a figure would trip over, found by [`lint`] in its layout.
#[derive(Debug, Clone, PartialEq)]
pub enum Defect {
    /// An axis label that names nothing (empty, or only punctuation such as `-`).
    EmptyAxisLabel {
        /// Panel index.
        panel: usize,
        /// `x` or `y`.
        axis: &'static str,
    },
    /// An axis label without a unit in brackets (`[-]` for a pure number).
    NoUnit {
        /// Panel index.
        panel: usize,
        /// `x` or `y`.
        axis: &'static str,
        /// The label.
        label: String,
    },
    /// A line of the title (or of a caption) wider than the canvas (or than its panel).
    TooWide {
        /// The panel of a caption, `None` for the figure's title.
        panel: Option<usize>,
        /// The line.
        text: String,
        /// Its width in pixels.
        width: u32,
        /// The width available.
        room: u32,
    },
    /// Two legend entries of one panel drawn alike (same colour and line style or marker).
    SameStyle {
        /// Panel index.
        panel: usize,
        /// The first entry.
        first: String,
        /// The second.
        second: String,
    },
    /// The legend box covers a plotted point.
    LegendCoversPoint {
        /// Panel index.
        panel: usize,
        /// The series of the point.
        series: String,
        /// The point's pixel.
        pixel: (i32, i32),
    },
    /// Two panels of the figure carry the same letter.
    RepeatedLetter {
        /// The letter.
        letter: String,
    },
    /// A tick between the integers of an integer axis.
    FractionalTick {
        /// Panel index.
        panel: usize,
        /// `x` or `y`.
        axis: &'static str,
        /// The tick's value.
        tick: f64,
    },
}

impl std::fmt::Display for Defect {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::EmptyAxisLabel { panel, axis } => {
                write!(f, "panel {panel}: empty {axis} axis label")
            }
            Self::NoUnit { panel, axis, label } => {
                write!(
                    f,
                    "panel {panel}: {axis} axis label `{label}` has no [unit]"
                )
            }
            Self::TooWide {
                panel,
                text,
                width,
                room,
            } => match panel {
                Some(p) => write!(
                    f,
                    "panel {p}: caption `{text}` is {width} px wide in {room} px"
                ),
                None => write!(f, "title `{text}` is {width} px wide in {room} px"),
            },
            Self::SameStyle {
                panel,
                first,
                second,
            } => write!(f, "panel {panel}: `{first}` and `{second}` are drawn alike"),
            Self::LegendCoversPoint {
                panel,
                series,
                pixel,
            } => write!(
                f,
                "panel {panel}: the legend covers a point of `{series}` at {pixel:?}"
            ),
            Self::RepeatedLetter { letter } => write!(f, "two panels are lettered {letter}"),
            Self::FractionalTick { panel, axis, tick } => {
                write!(f, "panel {panel}: tick {tick} on the integer {axis} axis")
            }
        }
    }
}

/// The letter a caption starts with, e.g. `(b)`.
fn leading_letter(caption: &str) -> Option<&str> {
    let end = caption.find(')')?;
    let inner = caption.get(1..end)?;
    (caption.starts_with('(') && !inner.is_empty() && inner.chars().all(|c| c.is_ascii_lowercase()))
        .then(|| &caption[..=end])
}

/// The legend entries' look as a reader compares them: colour, and the line style where a
/// line is drawn, and the marker where markers are.
fn look(e: &LegendEntry) -> (usize, Option<Dash>, Option<Marker>) {
    (
        e.style.color,
        e.line.then_some(e.style.dash),
        e.marker.then_some(e.style.marker),
    )
}

/// Checks a figure's layout for what a reader would trip over: empty axis labels and labels
/// without a unit, title or caption lines wider than their room (measured with the embedded
/// font), two legend entries of a panel drawn alike, a legend box over a plotted point (or its
/// marker), a panel letter used twice, and ticks between the integers of an integer axis.
pub fn lint(layout: &Layout) -> Vec<Defect> {
    let mut out = Vec::new();
    for line in &layout.title {
        if line.width > layout.canvas.0 {
            out.push(Defect::TooWide {
                panel: None,
                text: line.text.clone(),
                width: line.width,
                room: layout.canvas.0,
            });
        }
    }
    let mut letters: Vec<&str> = Vec::new();
    for (k, p) in layout.panels.iter().enumerate() {
        let room = u32::try_from(p.area.x1 - p.area.x0).unwrap_or(0);
        for line in &p.caption {
            if line.width > room {
                out.push(Defect::TooWide {
                    panel: Some(k),
                    text: line.text.clone(),
                    width: line.width,
                    room,
                });
            }
        }
        if let Some(l) = p.caption.first().and_then(|c| leading_letter(&c.text)) {
            if letters.contains(&l) {
                out.push(Defect::RepeatedLetter {
                    letter: l.to_owned(),
                });
            }
            letters.push(l);
        }
        for (name, axis) in [("x", &p.x), ("y", &p.y)] {
            if !axis.label.chars().any(char::is_alphanumeric) {
                out.push(Defect::EmptyAxisLabel {
                    panel: k,
                    axis: name,
                });
            } else if !(axis.label.contains('[') && axis.label.contains(']')) {
                out.push(Defect::NoUnit {
                    panel: k,
                    axis: name,
                    label: axis.label.clone(),
                });
            }
            if axis.integer {
                for &t in &axis.ticks {
                    if !is_integer(t) {
                        out.push(Defect::FractionalTick {
                            panel: k,
                            axis: name,
                            tick: t,
                        });
                    }
                }
            }
        }
        let Some(legend) = &p.legend else { continue };
        for (i, a) in legend.entries.iter().enumerate() {
            for b in &legend.entries[i + 1..] {
                if look(a) == look(b) {
                    out.push(Defect::SameStyle {
                        panel: k,
                        first: a.label.clone(),
                        second: b.label.clone(),
                    });
                }
            }
        }
        let covered = legend.rect.grown(MARKER_R);
        for s in &p.series {
            if let Some(px) = s.runs.iter().flatten().find(|px| covered.contains(**px)) {
                out.push(Defect::LegendCoversPoint {
                    panel: k,
                    series: s.label.clone(),
                    pixel: *px,
                });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(label: &str, points: Vec<(f64, f64)>, line: bool) -> Series {
        Series {
            label: label.into(),
            points,
            markers: !line,
            line,
        }
    }

    fn spec(panels: Vec<Panel>) -> PlotSpec {
        PlotSpec {
            title: "test".into(),
            rows: 1,
            cols: panels.len(),
            panels,
        }
    }

    #[test]
    fn an_integer_axis_has_integer_ticks() {
        let s = spec(vec![Panel {
            title: String::new(),
            x_label: "axle [-]".into(),
            y_label: "share [%]".into(),
            series: vec![series(
                "a",
                vec![(1.0, 20.0), (2.0, 30.0), (3.0, 50.0)],
                true,
            )],
        }]);
        let l = layout(&s);
        assert!(l.panels[0].x.integer);
        assert_eq!(l.panels[0].x.ticks, vec![1.0, 2.0, 3.0]);
        assert!(lint(&l).is_empty(), "{:?}", lint(&l));
    }

    #[test]
    fn panels_are_lettered_once_per_figure() {
        let p = |t: &str| Panel {
            title: t.into(),
            x_label: "x [m]".into(),
            y_label: "y [m]".into(),
            series: vec![],
        };
        let l = layout(&spec(vec![p("(a) sand"), p("(b) sand"), p("(a) loam")]));
        let letters: Vec<String> = l.panels.iter().map(|p| p.caption[0].text.clone()).collect();
        assert_eq!(letters, ["(a) sand", "(b) sand", "(c) loam"]);
    }

    #[test]
    fn long_titles_wrap_inside_the_canvas() {
        let mut s = spec(vec![Panel {
            title: "a caption long enough to need two lines in one panel of six hundred and forty pixels".into(),
            x_label: "x [m]".into(),
            y_label: "y [m]".into(),
            series: vec![],
        }]);
        s.title = "word ".repeat(60);
        let l = layout(&s);
        assert!(l.title.len() > 1 && l.panels[0].caption.len() > 1);
        assert!(lint(&l).is_empty(), "{:?}", lint(&l));
    }

    #[test]
    fn the_legend_avoids_the_data() {
        // Points in every corner and along every edge's middle: the legend goes above them.
        let mut pts = Vec::new();
        for i in 0..=20 {
            for j in [0, 10, 20] {
                pts.push((f64::from(i), f64::from(j)));
                pts.push((f64::from(j), f64::from(i)));
            }
        }
        let s = spec(vec![Panel {
            title: String::new(),
            x_label: "x [m]".into(),
            y_label: "y [m]".into(),
            series: vec![
                series("data", pts, false),
                series("more", vec![(5.0, 5.0)], false),
            ],
        }]);
        let l = layout(&s);
        let legend = l.panels[0].legend.as_ref().expect("legend");
        assert_ne!(legend.place, LegendPlace::Inside);
        assert!(lint(&l).is_empty(), "{:?}", lint(&l));
    }

    #[test]
    fn a_data_series_and_its_fit_share_an_entry_and_a_hue() {
        let s = spec(vec![Panel {
            title: String::new(),
            x_label: "x [m]".into(),
            y_label: "y [m]".into(),
            series: vec![
                series("m1", vec![(0.0, 0.0), (1.0, 1.0)], false),
                series("m1", vec![(0.0, 0.1), (1.0, 0.9)], true),
                series("m2", vec![(0.0, 1.0), (1.0, 2.0)], true),
            ],
        }]);
        let l = layout(&s);
        let legend = l.panels[0].legend.as_ref().expect("legend");
        assert_eq!(legend.entries.len(), 2);
        assert!(legend.entries[0].line && legend.entries[0].marker);
        assert_eq!(l.panels[0].series[0].style, l.panels[0].series[1].style);
        assert_ne!(l.panels[0].series[0].style, l.panels[0].series[2].style);
    }

    #[test]
    fn a_line_of_one_point_is_drawn_as_a_marker() {
        let s = spec(vec![Panel {
            title: String::new(),
            x_label: "x [m]".into(),
            y_label: "y [m]".into(),
            series: vec![
                series("one point", vec![(1.0, 2.0)], true),
                series("two", vec![(0.0, 0.0), (2.0, 3.0)], true),
            ],
        }]);
        let l = layout(&s);
        assert!(l.panels[0].series[0].markers && !l.panels[0].series[1].markers);
        let legend = l.panels[0].legend.as_ref().expect("legend");
        assert!(legend.entries[0].marker && !legend.entries[1].marker);
    }

    #[test]
    fn the_lint_names_each_defect() {
        let mut l = layout(&spec(vec![
            Panel {
                title: String::new(),
                x_label: "-".into(),
                y_label: "y".into(),
                series: vec![
                    series("a", vec![(0.0, 0.0), (1.0, 1.0)], true),
                    series("b", vec![(0.0, 1.0), (1.0, 0.0)], true),
                ],
            },
            Panel {
                title: String::new(),
                x_label: "x [m]".into(),
                y_label: "y [m]".into(),
                series: vec![],
            },
        ]));
        l.title[0].width = l.canvas.0 + 1;
        l.panels[1].caption[0].text = "(a)".into();
        let p = &mut l.panels[0];
        p.x.integer = true;
        p.x.ticks = vec![0.5];
        let legend = p.legend.as_mut().expect("legend");
        legend.entries[1].style = legend.entries[0].style;
        legend.rect = p.plot;
        let found: Vec<String> = lint(&l)
            .iter()
            .map(|d| {
                format!("{d:?}")
                    .split([' ', '{'])
                    .next()
                    .unwrap_or("")
                    .to_owned()
            })
            .collect();
        for kind in [
            "TooWide",
            "EmptyAxisLabel",
            "NoUnit",
            "SameStyle",
            "LegendCoversPoint",
            "RepeatedLetter",
            "FractionalTick",
        ] {
            assert!(found.iter().any(|f| f == kind), "{kind} not in {found:?}");
        }
    }

    #[test]
    fn dashes_cut_a_line_into_pieces() {
        let path = [(0, 0), (100, 0)];
        assert_eq!(dash_pieces(&path, Dash::Solid).len(), 1);
        let dashed = dash_pieces(&path, Dash::Dashed);
        assert!(dashed.len() >= 7, "{dashed:?}");
        assert!(dashed.iter().all(|d| d.len() >= 2));
        assert!(dash_pieces(&path, Dash::DashDot).len() > dashed.len());
    }
}
