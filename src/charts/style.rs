//! What all charts share: sizes scaled for high-DPI canvases, colours, tick
//! formatting, the legend row, range and clipping helpers.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Drawing settings shared by every chart.
///
/// `scale` multiplies every font size, line width and margin. The page sizes
/// a canvas by `devicePixelRatio` (a 600 CSS px wide chart on a 2× screen is
/// a 1200 px canvas) and passes that ratio here, so text keeps its CSS size
/// and lines stay crisp. Values that are not finite and positive count as 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Style {
    pub scale: f64,
}

impl Default for Style {
    fn default() -> Self {
        Style { scale: 1.0 }
    }
}

/// Text and axes.
pub const INK: RGBColor = RGBColor(0x22, 0x22, 0x22);
/// Secondary text (notes, tick labels).
pub const MUTED: RGBColor = RGBColor(0x55, 0x55, 0x55);
/// Grid lines: visible but behind the data.
pub const GRID: RGBColor = RGBColor(0xe3, 0xe3, 0xe3);
/// Deterministic run: the reference every chart compares against.
pub const DETERMINISTIC: RGBColor = RGBColor(0x1f, 0x4e, 0x96);
/// Stochastic mean and its band.
pub const STOCHASTIC: RGBColor = RGBColor(0xd5, 0x5e, 0x00);
/// Thresholds and warnings.
pub const ALERT: RGBColor = RGBColor(0xc0, 0x1c, 0x28);

/// Okabe–Ito colours (distinguishable with colour-blindness), for one line per
/// parameter; yellow is left out because it vanishes on white.
pub const CATEGORICAL: [RGBColor; 7] = [
    RGBColor(0x00, 0x72, 0xb2),
    RGBColor(0xd5, 0x5e, 0x00),
    RGBColor(0x00, 0x9e, 0x73),
    RGBColor(0xcc, 0x79, 0xa7),
    RGBColor(0xe6, 0x9f, 0x00),
    RGBColor(0x56, 0xb4, 0xe9),
    RGBColor(0x00, 0x00, 0x00),
];

/// Font family: the browser's (canvas) or the viewer's (SVG) sans-serif.
const FAMILY: &str = "sans-serif";

impl Style {
    /// The effective scale (guarded against 0, negative and NaN).
    pub fn k(&self) -> f64 {
        if self.scale.is_finite() && self.scale > 0.0 {
            self.scale.clamp(0.25, 8.0)
        } else {
            1.0
        }
    }

    /// A length of `css` CSS pixels in canvas pixels.
    pub fn px(&self, css: f64) -> i32 {
        (css * self.k()).round() as i32
    }

    /// A line width of `css` CSS pixels (at least one canvas pixel).
    pub fn stroke(&self, css: f64) -> u32 {
        (css * self.k()).round().max(1.0) as u32
    }

    fn font(&self, css: f64) -> TextStyle<'static> {
        (FAMILY, css * self.k()).into_font().color(&INK)
    }

    /// Tick labels.
    pub fn tick_font(&self) -> TextStyle<'static> {
        self.font(12.0).color(&MUTED)
    }

    /// Axis descriptions.
    pub fn axis_font(&self) -> TextStyle<'static> {
        self.font(13.0)
    }

    /// Legend entries and notes.
    pub fn legend_font(&self) -> TextStyle<'static> {
        self.font(12.0)
    }

    /// Labels placed on the data (peak frequencies).
    pub fn annotation_font(&self) -> TextStyle<'static> {
        self.font(11.5)
    }

    /// The message shown instead of an empty chart.
    pub fn message_font(&self) -> TextStyle<'static> {
        self.font(14.0).color(&MUTED)
    }
}

/// A plotters error as the charts' `String` error.
pub(crate) fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Refuses slices whose length differs from `want` (a caller bug: the
/// message names the field so it is found fast).
pub(crate) fn check_len(field: &str, got: usize, want: usize) -> Result<(), String> {
    if got == want {
        Ok(())
    } else {
        Err(format!("{field}: {got} values, expected {want}"))
    }
}

/// Refuses NaN or infinite values: plotters would panic on a NaN range.
pub(crate) fn check_finite(field: &str, values: &[f64]) -> Result<(), String> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(format!("{field}: value {i} is {}", values[i])),
    }
}

/// Smallest and largest of the values (None if there are none).
pub(crate) fn extent<'a>(values: impl IntoIterator<Item = &'a f64>) -> Option<(f64, f64)> {
    values.into_iter().fold(None, |acc, &v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// Pads `[lo, hi]` by `frac` of its span on both sides; an empty span
/// (constant data) is widened around its value so the axis still has ticks.
pub(crate) fn padded(lo: f64, hi: f64, frac: f64) -> (f64, f64) {
    let span = hi - lo;
    let size = lo.abs().max(hi.abs());
    if span <= 1e-12 * size || span <= f64::MIN_POSITIVE {
        let d = if size > 0.0 { 0.05 * size } else { 1.0 };
        return (lo - d, hi + d);
    }
    (lo - frac * span, hi + frac * span)
}

/// Tick spacing plotters uses for a linear axis: the finest of 1, 2, 5 × 10^m
/// that gives at most `max_ticks` ticks.
fn tick_step(span: f64, max_ticks: usize) -> f64 {
    let max_ticks = max_ticks.max(2) as f64;
    let mut step = 10f64.powf((span / max_ticks).log10().floor());
    for _ in 0..8 {
        for m in [1.0, 2.0, 5.0] {
            if span / (step * m) < max_ticks {
                return step * m;
            }
        }
        step *= 10.0;
    }
    step
}

/// How a linear axis writes its tick labels: values divided by a power of ten
/// that then appears in the axis description (`z_r [×10⁻⁶ m]`), with as many
/// decimals as the tick step needs. Keeps labels short for micrometres and
/// giga-newtons alike.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AxisFormat {
    exponent: i32,
    decimals: usize,
    /// Expected tick step in label units, to tell a tick from a rounding.
    step: f64,
}

impl AxisFormat {
    pub(crate) fn linear(lo: f64, hi: f64, max_ticks: usize) -> Self {
        let size = lo.abs().max(hi.abs());
        let exponent = if size == 0.0 || (1e-2..1e4).contains(&size) {
            0
        } else {
            size.log10().floor() as i32
        };
        let unit = 10f64.powi(exponent);
        let step = tick_step((hi - lo).abs() / unit, max_ticks);
        let decimals = (-(step.log10() + 1e-9).floor()).clamp(0.0, 10.0) as usize;
        AxisFormat {
            exponent,
            decimals,
            step,
        }
    }

    pub(crate) fn label(&self, v: f64) -> String {
        let x = v / 10f64.powi(self.exponent);
        // plotters may pick a finer step than expected: add decimals until the
        // label is the tick's value (0.5 must not print as "1").
        let mut s = format!("{:.*}", self.decimals, x);
        for d in self.decimals + 1..=self.decimals + 3 {
            if s.parse::<f64>()
                .map_or(true, |r| (r - x).abs() <= 1e-6 * self.step)
            {
                break;
            }
            s = format!("{x:.d$}");
        }
        // "-0.0" reads as a different number from "0.0".
        if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
            s[1..].to_string()
        } else {
            s
        }
    }

    /// The axis description: `quantity [unit]`, with the power of ten.
    pub(crate) fn describe(&self, quantity: &str, unit: &str) -> String {
        let unit = unit.trim();
        match (self.exponent, unit.is_empty()) {
            (0, true) => quantity.to_string(),
            (0, false) => format!("{quantity} [{unit}]"),
            (e, true) => format!("{quantity} [×10{}]", superscript(e)),
            (e, false) => format!("{quantity} [×10{} {unit}]", superscript(e)),
        }
    }
}

/// `-6` as `⁻⁶`.
pub(crate) fn superscript(n: i32) -> String {
    n.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect()
}

/// Ticks that fit the axis length (about one per 90 CSS px across, one per
/// 45 px up).
pub(crate) fn tick_count(length_px: u32, style: &Style, per_tick_css: f64) -> usize {
    ((length_px as f64 / (per_tick_css * style.k())) as usize).clamp(2, 10)
}

/// Width of the widest of `labels` in `font` on `area`.
pub(crate) fn widest<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    labels: impl IntoIterator<Item = String>,
    font: &TextStyle,
) -> Result<u32, String> {
    let mut w = 0;
    for s in labels {
        w = w.max(area.estimate_text_size(&s, font).map_err(err)?.0);
    }
    Ok(w)
}

/// Room left of the plot for tick labels of width `label_w`, the tick marks
/// and the rotated axis description.
pub(crate) fn y_label_area(style: &Style, label_w: u32) -> u32 {
    label_w + style.px(13.0 * 1.3 + 16.0) as u32
}

/// Room below the plot for one row of tick labels and the axis description.
pub(crate) fn x_label_area(style: &Style) -> u32 {
    style.px(12.0 * 1.3 + 13.0 * 1.3 + 14.0) as u32
}

/// The look of the grid, ticks and axis descriptions, identical on all charts.
pub(crate) fn style_mesh<'a, 'b, X, Y, DB>(
    mesh: &mut plotters::chart::MeshStyle<'a, 'b, X, Y, DB>,
    style: &Style,
    grid: bool,
) where
    X: plotters::coord::ranged1d::Ranged<ValueType = f64>,
    Y: plotters::coord::ranged1d::Ranged<ValueType = f64>,
    DB: DrawingBackend,
{
    mesh.axis_style(ShapeStyle::from(&MUTED).stroke_width(style.stroke(1.0)))
        .bold_line_style(ShapeStyle::from(&GRID).stroke_width(style.stroke(1.0)))
        .max_light_lines(0)
        .set_all_tick_mark_size(style.px(4.0))
        .label_style(style.tick_font())
        .axis_desc_style(style.axis_font());
    if !grid {
        mesh.disable_mesh();
    }
}

/// The shade over the times where the wheel is off the rail or nearly
/// (F_n under 5 % of the static force, docs/MODEL.md §10): μ there is not a
/// friction level.
pub const OFF_RAIL: RGBColor = RGBColor(0xbd, 0xbd, 0xbd);
/// Its legend text.
pub const OFF_RAIL_LABEL: &str = "off or nearly off the rail (F_n < 5 % of static)";

/// Its legend entry.
pub(crate) fn off_rail_entry(opacity: f64) -> LegendEntry {
    LegendEntry {
        mark: Mark::Band {
            color: OFF_RAIL,
            opacity,
        },
        text: OFF_RAIL_LABEL.into(),
    }
}

/// Shades each interval [t_from, t_to] (clipped to the x range) over the
/// plot's whole height in `color` at `opacity`.
pub(crate) fn draw_intervals<DB: DrawingBackend>(
    plot: &DrawingArea<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    intervals: &[[f64; 2]],
    (x_lo, x_hi): (f64, f64),
    (y_lo, y_hi): (f64, f64),
    color: RGBColor,
    opacity: f64,
) -> Result<(), String> {
    for &[from, to] in intervals {
        let (a, b) = (from.max(x_lo), to.min(x_hi));
        if b > a {
            plot.draw(&Rectangle::new(
                [(a, y_hi), (b, y_lo)],
                color.mix(opacity).filled(),
            ))
            .map_err(err)?;
        }
    }
    Ok(())
}

/// Refuses intervals that are not finite or end before they start.
pub(crate) fn check_intervals(field: &str, intervals: &[[f64; 2]]) -> Result<(), String> {
    if intervals
        .iter()
        .any(|[a, b]| !(a.is_finite() && b.is_finite() && a <= b))
    {
        return Err(format!(
            "{field}: an interval must be finite and end after it starts"
        ));
    }
    Ok(())
}

/// How an entry of the legend row is marked.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Mark {
    Line {
        color: RGBColor,
        width: f64,
        dashed: bool,
    },
    /// A filled swatch (bands, shaded regions).
    Band { color: RGBColor, opacity: f64 },
    /// Text only (notes).
    None,
}

pub(crate) struct LegendEntry {
    pub mark: Mark,
    pub text: String,
}

const MARK_CSS: f64 = 22.0;

/// Lays out legend entries left to right from `x0`, wrapping at `x1`.
/// Returns each entry's position (x, row) and the number of rows.
fn layout_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    style: &Style,
    x0: i32,
    x1: i32,
) -> Result<(Vec<(i32, usize)>, usize), String> {
    let font = style.legend_font();
    let gap = style.px(16.0);
    let mut placed = Vec::with_capacity(entries.len());
    let (mut x, mut row) = (x0, 0);
    for e in entries {
        let text_w = area.estimate_text_size(&e.text, &font).map_err(err)?.0 as i32;
        let mark_w = match e.mark {
            Mark::None => 0,
            _ => style.px(MARK_CSS + 6.0),
        };
        let w = mark_w + text_w;
        if x > x0 && x + w > x1 {
            row += 1;
            x = x0;
        }
        placed.push((x, row));
        x += w + gap;
    }
    let rows = if entries.is_empty() { 0 } else { row + 1 };
    Ok((placed, rows))
}

/// Height of one legend row.
pub(crate) fn legend_row_height(style: &Style) -> i32 {
    style.px(20.0)
}

/// Height the legend needs when laid out between `x0` and `x1` of `area`.
pub(crate) fn legend_height<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    style: &Style,
    x0: i32,
    x1: i32,
) -> Result<i32, String> {
    let (_, rows) = layout_legend(area, entries, style, x0, x1)?;
    Ok(rows as i32 * legend_row_height(style))
}

/// Draws the legend row(s) on `area` (a strip above the plot): legends sit
/// outside the data so they never hide it.
pub(crate) fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    style: &Style,
    x0: i32,
    x1: i32,
) -> Result<(), String> {
    let (placed, _) = layout_legend(area, entries, style, x0, x1)?;
    let font = style.legend_font().pos(Pos::new(HPos::Left, VPos::Center));
    let row_h = legend_row_height(style);
    let mark_w = style.px(MARK_CSS);
    for (e, &(x, row)) in entries.iter().zip(&placed) {
        let y = row as i32 * row_h + row_h / 2;
        let text_x = match e.mark {
            Mark::None => x,
            Mark::Line { color, width, dashed } => {
                let s = ShapeStyle::from(&color).stroke_width(style.stroke(width));
                let pts = [(x, y), (x + mark_w, y)];
                if dashed {
                    let dash =
                        plotters::element::DashedPathElement::new(pts, style.px(5.0), style.px(3.0), s);
                    area.draw(&dash).map_err(err)?;
                } else {
                    area.draw(&PathElement::new(pts, s)).map_err(err)?;
                }
                x + mark_w + style.px(6.0)
            }
            Mark::Band { color, opacity } => {
                let h = style.px(5.0);
                let rect = Rectangle::new([(x, y - h), (x + mark_w, y + h)], color.mix(opacity).filled());
                area.draw(&rect).map_err(err)?;
                x + mark_w + style.px(6.0)
            }
        };
        area.draw(&Text::new(e.text.clone(), (text_x, y), font.clone()))
            .map_err(err)?;
    }
    Ok(())
}

/// Draws `legend` in a strip at the top of `area` (starting at `x0`, where
/// the plot starts, and wrapping before `x1`) and returns the rest of `area`.
pub(crate) fn split_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    legend: &[LegendEntry],
    style: &Style,
    x0: i32,
    x1: i32,
) -> Result<DrawingArea<DB, Shift>, String> {
    let top = style.px(6.0);
    let h = legend_height(area, legend, style, x0, x1)? + top + style.px(2.0);
    let (header, body) = area.split_vertically(h);
    draw_legend(&header.margin(top, 0, 0, 0), legend, style, x0, x1)?;
    Ok(body)
}

/// A chart with linear axes and the shared margins, on `body`.
pub(crate) fn linear_chart<'a, DB: DrawingBackend>(
    body: &'a DrawingArea<DB, Shift>,
    style: &Style,
    y_area: u32,
    (x_lo, x_hi): (f64, f64),
    (y_lo, y_hi): (f64, f64),
) -> Result<ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>, String> {
    ChartBuilder::on(body)
        .margin_top(style.px(6.0))
        .margin_right(style.px(18.0))
        .margin_bottom(style.px(4.0))
        .margin_left(style.px(4.0))
        .x_label_area_size(x_label_area(style))
        .y_label_area_size(y_area)
        .build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)
        .map_err(err)
}

/// A linear axis of a chart: how many ticks, how they print, its title.
pub(crate) struct LinearAxis<'f> {
    pub ticks: usize,
    pub format: &'f AxisFormat,
    pub title: String,
}

/// Grid, ticks and axis titles of a linear chart, styled alike in every chart.
pub(crate) fn draw_linear_axes<DB: DrawingBackend>(
    ctx: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    style: &Style,
    x: LinearAxis,
    y: LinearAxis,
) -> Result<(), String> {
    let x_label = |v: &f64| x.format.label(*v);
    let y_label = |v: &f64| y.format.label(*v);
    let mut mesh = ctx.configure_mesh();
    style_mesh(&mut mesh, style, true);
    mesh.x_labels(x.ticks)
        .y_labels(y.ticks)
        .x_label_formatter(&x_label)
        .y_label_formatter(&y_label)
        .x_desc(x.title)
        .y_desc(y.title)
        .draw()
        .map_err(err)
}

/// Tick values a linear axis over `[lo, hi]` will show (for measuring labels).
pub(crate) fn sample_ticks(lo: f64, hi: f64, max_ticks: usize) -> Vec<f64> {
    let step = tick_step(hi - lo, max_ticks);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last.max(first))
        .take(12)
        .map(|i| i as f64 * step)
        .collect()
}

/// Room for the y tick labels of a linear axis, measured.
pub(crate) fn y_area_for<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    style: &Style,
    fmt: &AxisFormat,
    (lo, hi): (f64, f64),
    max_ticks: usize,
) -> Result<u32, String> {
    let labels = sample_ticks(lo, hi, max_ticks).into_iter().map(|v| fmt.label(v));
    Ok(y_label_area(style, widest(area, labels, &style.tick_font())?))
}

/// Draws a dashed polyline through data `points` on `plot`. Points closer
/// than 3 px to the last kept one are dropped first: plotters measures dashes
/// along integer pixel steps, so thousands of sub-pixel segments give ragged,
/// uneven dashes.
pub(crate) fn draw_dashed<DB, CT>(
    plot: &DrawingArea<DB, CT>,
    points: &[(f64, f64)],
    line: ShapeStyle,
    style: &Style,
) -> Result<(), String>
where
    DB: DrawingBackend,
    CT: plotters::coord::CoordTranslate<From = (f64, f64)>,
{
    let min_step = style.px(3.0).max(2) as i64;
    let mut kept: Vec<(f64, f64)> = Vec::with_capacity(points.len().min(4096));
    let mut last: Option<(i32, i32)> = None;
    for (i, &p) in points.iter().enumerate() {
        let px = plot.map_coordinate(&p);
        let far = match last {
            None => true,
            Some(q) => {
                let (dx, dy) = ((px.0 - q.0) as i64, (px.1 - q.1) as i64);
                dx * dx + dy * dy >= min_step * min_step
            }
        };
        if far || i + 1 == points.len() {
            kept.push(p);
            last = Some(px);
        }
    }
    let dash = plotters::element::DashedPathElement::new(kept, style.px(6.0), style.px(4.0), line);
    plot.draw(&dash).map_err(err)
}

/// Fills `area` white and writes `message` in its middle: what a chart shows
/// when there is nothing to plot.
pub(crate) fn draw_message<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    message: &str,
    style: &Style,
) -> Result<(), String> {
    area.fill(&WHITE).map_err(err)?;
    let (w, h) = area.dim_in_pixel();
    let font = style.message_font().pos(Pos::new(HPos::Center, VPos::Center));
    area.draw(&Text::new(
        message.to_string(),
        (w as i32 / 2, h as i32 / 2),
        font,
    ))
    .map_err(err)?;
    Ok(())
}

/// Splits a polyline into the pieces inside `lo <= y <= hi`, adding the
/// crossing points, so a curve leaving the axis range ends at its edge
/// instead of being drawn over the margins (plotters does not clip).
pub(crate) fn clip_y(points: &[(f64, f64)], lo: f64, hi: f64) -> Vec<Vec<(f64, f64)>> {
    let inside = |y: f64| (lo..=hi).contains(&y);
    let cross = |a: (f64, f64), b: (f64, f64), level: f64| {
        let s = (level - a.1) / (b.1 - a.1);
        (a.0 + s * (b.0 - a.0), level)
    };
    let mut pieces = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    for (i, &p) in points.iter().enumerate() {
        let prev = if i > 0 { Some(points[i - 1]) } else { None };
        match (prev, inside(p.1)) {
            (None, true) => current.push(p),
            (None, false) => {}
            (Some(q), true) => {
                if !inside(q.1) {
                    let level = if q.1 > hi { hi } else { lo };
                    current.push(cross(q, p, level));
                }
                current.push(p);
            }
            (Some(q), false) => {
                if inside(q.1) {
                    let level = if p.1 > hi { hi } else { lo };
                    current.push(cross(q, p, level));
                    pieces.push(std::mem::take(&mut current));
                } else if (q.1 > hi && p.1 < lo) || (q.1 < lo && p.1 > hi) {
                    // Jumps across the whole range between two samples.
                    let (a, b) = if q.1 > hi { (hi, lo) } else { (lo, hi) };
                    pieces.push(vec![cross(q, p, a), cross(q, p, b)]);
                }
            }
        }
    }
    if !current.is_empty() {
        pieces.push(current);
    }
    pieces
}

/// The points (x_k, y_k) of a curve.
pub(crate) fn curve(x: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    x.iter().copied().zip(y.iter().copied()).collect()
}

/// The closed outline of the band between `lo` and `hi` over `x`: along
/// the top, then back along the bottom.
pub(crate) fn band_outline(x: &[f64], lo: &[f64], hi: &[f64]) -> Vec<(f64, f64)> {
    let mut outline = curve(x, hi);
    outline.extend(x.iter().copied().zip(lo.iter().copied()).rev());
    outline
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_format_moves_small_magnitudes_into_the_description() {
        let f = AxisFormat::linear(0.0, 2.2e-6, 6);
        assert_eq!(f.describe("z_r", "m"), "z_r [×10⁻⁶ m]");
        assert_eq!(f.label(1.5e-6), "1.5");
        let f = AxisFormat::linear(0.0, 262.5, 6);
        assert_eq!(f.describe("frequency", "Hz"), "frequency [Hz]");
        assert_eq!(f.label(50.0), "50");
        let f = AxisFormat::linear(-0.1, 0.35, 8);
        assert_eq!(f.label(-0.0), "0.0");
        assert_eq!(f.label(-0.1), "-0.1");
        assert_eq!(f.label(0.05), "0.05");
        assert_eq!(f.label(0.025), "0.025");
    }

    #[test]
    fn padded_widens_constant_data() {
        assert_eq!(padded(0.0, 0.0, 0.05), (-1.0, 1.0));
        let (lo, hi) = padded(2.0, 2.0, 0.05);
        assert!(lo < 2.0 && hi > 2.0);
        assert_eq!(padded(0.0, 10.0, 0.1), (-1.0, 11.0));
    }

    #[test]
    fn clip_y_cuts_at_the_range_edges() {
        let pts = [(0.0, 0.0), (1.0, 2.0), (2.0, 0.0), (3.0, -5.0), (4.0, 5.0)];
        let pieces = clip_y(&pts, -1.0, 1.0);
        assert_eq!(pieces.len(), 3, "{pieces:?}");
        assert_eq!(pieces[0], vec![(0.0, 0.0), (0.5, 1.0)]);
        assert_eq!(pieces[1], vec![(1.5, 1.0), (2.0, 0.0), (2.2, -1.0)]);
        assert_eq!(pieces[2].len(), 2);
        assert!(clip_y(&[], 0.0, 1.0).is_empty());
    }
}
