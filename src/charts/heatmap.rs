//! The μ–t probability heatmap: where the output's probability lies over time.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;
use plotters_backend::{BackendCoord, DrawingErrorKind};

use super::colormap::viridis;
use super::style::{
    check_finite, check_intervals, check_len, clip_y, draw_intervals, draw_message, err, off_rail_entry,
    padded, split_legend, style_mesh, tick_count, widest, x_label_area, y_label_area, AxisFormat,
    LegendEntry, Mark, Style,
};

/// The deterministic curve's colour: viridis has no red, so a red line stands
/// out on every cell, dark purple and bright yellow alike, without the halo a
/// white line would need (a halo turns a 40 Hz ripple into a black smear).
const DETERMINISTIC_ON_MAP: RGBColor = RGBColor(0xff, 0x3b, 0x3b);
/// The strip over the times whose stated error exceeds the target: white,
/// which no viridis cell is, with the plot's frame below it.
const OVER_TARGET: RGBColor = RGBColor(0xff, 0xff, 0xff);

/// The data of the heatmap; all slices are borrowed from the study's report.
#[derive(Debug, Clone, Copy)]
pub struct Heatmap<'a> {
    /// Sample times in s, ascending (T values).
    pub t: &'a [f64],
    /// Bin edges of the output, ascending (B + 1 values).
    pub edges: &'a [f64],
    /// Probability of each bin at each time, `density[t][bin]` (T rows of B).
    pub density: &'a [Vec<f64>],
    /// The deterministic run's output (T values), drawn over the cells.
    pub deterministic: Option<&'a [f64]>,
    /// Samples that fell outside `edges` (over all times).
    pub clipped: usize,
    /// All samples drawn (over all times), for the "N of M" note.
    pub samples: usize,
    /// The output's name for the y axis, e.g. `μ_total`.
    pub label: &'a str,
    /// Its unit (empty for none), e.g. `-` or `m`.
    pub unit: &'a str,
    pub style: Style,
    /// Paint the cells into one image of the plot's pixels and hand it to
    /// the backend's `blit_bitmap`, instead of one rectangle per cell. Only
    /// for backends whose blit is one call (the page's canvas: a
    /// `putImageData` in place of thousands of `fillRect`s, each of which
    /// parses a CSS colour string); plotters' default blit and SVG's draw
    /// pixel by pixel. The pixels are the same either way.
    pub cells_as_image: bool,
    /// An adaptive study's times whose stated error exceeds its target
    /// (T flags, or empty for none): a strip along the plot's top over them.
    pub over_target: &'a [bool],
    /// The intervals [t_from, t_to] where the nominal run is off the rail
    /// or nearly (F_n < 5 % of static; docs/MODEL.md §10): veiled in white
    /// with a legend entry, so the PDF there is not read as friction levels.
    pub off_rail: &'a [[f64; 2]],
}

/// The white veil over the off-the-rail times: the cells stay visible, paler.
const OFF_RAIL_VEIL: f64 = 0.6;

/// Draws the heatmap on `area`: one cell per (time, bin) coloured by its
/// probability (viridis, brightest = most probable) with a colour bar, the
/// deterministic curve on top and a note of the clipped samples.
///
/// When there are more time samples than plot pixels, adjacent samples are
/// merged into one column (their probabilities averaged), and equal-coloured
/// cells of a column are drawn as one rectangle: a 2101 × 100 study draws at
/// most (plot width) × 100 rectangles, usually far fewer.
///
/// Mismatched lengths, non-finite or negative values and edges that do not
/// increase are refused; no data (T = 0 or B = 0) draws a message instead.
pub fn draw<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, chart: &Heatmap) -> Result<(), String> {
    let style = &chart.style;
    let n_t = chart.t.len();
    let n_bins = chart.edges.len().saturating_sub(1);
    validate(chart, n_t, n_bins)?;
    if n_t == 0 || n_bins == 0 {
        return draw_message(area, "No probability data to show", style);
    }
    area.fill(&WHITE).map_err(err)?;
    let (width, height) = area.dim_in_pixel();

    let (y_lo, y_hi) = (chart.edges[0], chart.edges[n_bins]);
    let (x_lo, x_hi) = if n_t > 1 {
        (chart.t[0], chart.t[n_t - 1])
    } else {
        padded(chart.t[0], chart.t[0], 0.0)
    };
    let y_ticks = tick_count(height, style, 45.0);
    let x_ticks = tick_count(width, style, 90.0);
    let y_fmt = AxisFormat::linear(y_lo, y_hi, y_ticks);
    let x_fmt = AxisFormat::linear(x_lo, x_hi, x_ticks);
    let tick_font = style.tick_font();
    let y_label_w = widest(
        area,
        [y_lo, y_hi, 0.5 * (y_lo + y_hi)].map(|v| y_fmt.label(v)),
        &tick_font,
    )?;
    let y_area = y_label_area(style, y_label_w);

    // Colour bar: a strip, its tick labels and its rotated description.
    let bar_w = style.px(14.0);
    let bar_label_w = widest(area, ["0.00".to_string(), "0.000".to_string()], &tick_font)? as i32;
    let bar_area_w = style.px(12.0) + bar_w + bar_label_w + style.px(13.0 * 1.3 + 18.0);

    let mut legend = Vec::new();
    if chart.deterministic.is_some() {
        legend.push(LegendEntry {
            mark: Mark::Line {
                color: DETERMINISTIC_ON_MAP,
                width: 2.0,
                dashed: false,
            },
            text: "deterministic".into(),
        });
    }
    if chart.over_target.contains(&true) {
        legend.push(LegendEntry {
            mark: Mark::Band {
                color: OVER_TARGET,
                opacity: 1.0,
            },
            text: "stated error above the target".into(),
        });
    }
    let shaded = chart.off_rail.iter().any(|&[a, b]| b > x_lo && a < x_hi);
    if shaded {
        legend.push(off_rail_entry(1.0 - OFF_RAIL_VEIL));
    }
    legend.push(LegendEntry {
        mark: Mark::None,
        text: format!(
            "{} of {} samples outside range",
            group_digits(chart.clipped),
            group_digits(chart.samples)
        ),
    });
    let legend_x1 = width as i32 - bar_area_w;
    let body = split_legend(area, &legend, style, y_area as i32, legend_x1)?;
    let (main, bar) = body.split_horizontally(width as i32 - bar_area_w);

    let top = style.px(6.0);
    let x_area = x_label_area(style);
    let mut ctx = ChartBuilder::on(&main)
        .margin_top(top)
        .margin_right(style.px(4.0))
        .margin_bottom(style.px(4.0))
        .margin_left(style.px(4.0))
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)
        .map_err(err)?;
    let x_label = |v: &f64| x_fmt.label(*v);
    let y_label = |v: &f64| y_fmt.label(*v);
    let y_desc = y_fmt.describe(chart.label, chart.unit);
    let x_desc = x_fmt.describe("time", "s");
    let mut mesh = ctx.configure_mesh();
    style_mesh(&mut mesh, style, false);
    mesh.x_labels(x_ticks)
        .y_labels(y_ticks)
        .x_label_formatter(&x_label)
        .y_label_formatter(&y_label)
        .x_desc(x_desc)
        .y_desc(y_desc)
        .draw()
        .map_err(err)?;

    let plot_w = ctx.plotting_area().dim_in_pixel().0.max(1) as usize;
    let columns = merge_columns(chart.t, chart.density, plot_w, (x_lo, x_hi));
    let p_max = columns
        .iter()
        .flat_map(|c| c.p.iter())
        .fold(0.0f64, |m, &p| m.max(p));
    // All-zero densities (every sample clipped) still get a valid colour scale.
    let p_scale = if p_max > 0.0 { p_max } else { 1.0 };
    let plot = ctx.plotting_area();
    let mut cells = Cells::new(plot, chart.cells_as_image);
    for col in &columns {
        let mut b = 0;
        while b < n_bins {
            let color = viridis(col.p[b] / p_scale);
            let mut end = b + 1;
            while end < n_bins && viridis(col.p[end] / p_scale) == color {
                end += 1;
            }
            // Upper-left corner first: SVG refuses negative heights.
            cells.fill([(col.x0, chart.edges[end]), (col.x1, chart.edges[b])], color)?;
            b = end;
        }
    }
    cells.finish()?;
    if shaded {
        draw_intervals(
            plot,
            chart.off_rail,
            (x_lo, x_hi),
            (y_lo, y_hi),
            WHITE,
            OFF_RAIL_VEIL,
        )?;
    }

    if let Some(det) = chart.deterministic {
        let points: Vec<(f64, f64)> = chart.t.iter().copied().zip(det.iter().copied()).collect();
        let line = ShapeStyle::from(&DETERMINISTIC_ON_MAP).stroke_width(style.stroke(1.5));
        for piece in clip_y(&points, y_lo, y_hi) {
            plot.draw(&PathElement::new(piece, line)).map_err(err)?;
        }
    }

    draw_over_target(plot, chart, (x_lo, x_hi), (y_lo, y_hi))?;
    draw_colour_bar(&bar, style, p_max, top, x_area, bar_w)
}

/// A strip along the top of the plot, 4 % of its height, over each run of
/// times whose stated error exceeds the target (each time's cell reaches
/// halfway to its neighbours, as the cells do), outlined in black.
fn draw_over_target<DB: DrawingBackend>(
    plot: &Plot<DB>,
    chart: &Heatmap,
    (x_lo, x_hi): (f64, f64),
    (y_lo, y_hi): (f64, f64),
) -> Result<(), String> {
    let t = chart.t;
    let n = t.len();
    if chart.over_target.len() != n {
        return Ok(()); // none marked (validate refused any other length)
    }
    let left = |i: usize| if i == 0 { x_lo } else { 0.5 * (t[i - 1] + t[i]) };
    let right = |i: usize| if i + 1 == n { x_hi } else { 0.5 * (t[i] + t[i + 1]) };
    let y0 = y_hi - 0.04 * (y_hi - y_lo);
    let mut i = 0;
    while i < n {
        if !chart.over_target[i] {
            i += 1;
            continue;
        }
        let mut end = i;
        while end + 1 < n && chart.over_target[end + 1] {
            end += 1;
        }
        let corners = [(left(i), y_hi), (right(end), y0)];
        plot.draw(&Rectangle::new(corners, OVER_TARGET.filled()))
            .map_err(err)?;
        plot.draw(&Rectangle::new(
            corners,
            BLACK.stroke_width(chart.style.stroke(1.0)),
        ))
        .map_err(err)?;
        i = end + 1;
    }
    Ok(())
}

type Plot<DB> = DrawingArea<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Where the cells go: one rectangle each, or an RGB image of the plot's
/// pixels (white where no cell lands) blitted once at the end.
struct Cells<'p, DB: DrawingBackend> {
    plot: &'p Plot<DB>,
    image: Option<CellImage>,
}

impl<'p, DB: DrawingBackend> Cells<'p, DB> {
    fn new(plot: &'p Plot<DB>, as_image: bool) -> Self {
        let image = as_image.then(|| {
            let (xs, ys) = plot.get_pixel_range();
            let (w, h) = (
                (xs.end - xs.start).max(0) as u32,
                (ys.end - ys.start).max(0) as u32,
            );
            CellImage {
                origin: (xs.start, ys.start),
                size: (w, h),
                rgb: vec![0xff; 3 * w as usize * h as usize],
            }
        });
        Cells { plot, image }
    }

    /// The cell between two corners in data coordinates, upper left first.
    fn fill(&mut self, corners: [(f64, f64); 2], color: RGBColor) -> Result<(), String> {
        match &mut self.image {
            None => self
                .plot
                .draw(&Rectangle::new(corners, color.filled()))
                .map_err(err),
            Some(image) => {
                // The pixels a filled rectangle covers: [x0, x1) × [y0, y1)
                // between the corners' backend coordinates.
                let a = self.plot.map_coordinate(&corners[0]);
                let b = self.plot.map_coordinate(&corners[1]);
                image.fill((a.0.min(b.0), a.1.min(b.1)), (a.0.max(b.0), a.1.max(b.1)), color);
                Ok(())
            }
        }
    }

    fn finish(self) -> Result<(), String> {
        match self.image {
            Some(image) if image.size.0 > 0 && image.size.1 > 0 => {
                self.plot.strip_coord_spec().draw(&image).map_err(err)
            }
            _ => Ok(()),
        }
    }
}

/// An RGB image (3 bytes a pixel, rows top down) at a backend position.
struct CellImage {
    origin: (i32, i32),
    size: (u32, u32),
    rgb: Vec<u8>,
}

impl CellImage {
    /// Backend pixels [x0, x1) × [y0, y1), clipped to the image.
    fn fill(&mut self, (x0, y0): (i32, i32), (x1, y1): (i32, i32), color: RGBColor) {
        let (w, h) = (self.size.0 as i32, self.size.1 as i32);
        let clip = |v: i32, origin: i32, len: i32| (v - origin).clamp(0, len) as usize;
        let (c0, c1) = (clip(x0, self.origin.0, w), clip(x1, self.origin.0, w));
        let (r0, r1) = (clip(y0, self.origin.1, h), clip(y1, self.origin.1, h));
        let RGBColor(r, g, b) = color;
        for row in r0..r1 {
            let line = &mut self.rgb[3 * row * w as usize..3 * (row + 1) * w as usize];
            for px in line[3 * c0..3 * c1].chunks_exact_mut(3) {
                px.copy_from_slice(&[r, g, b]);
            }
        }
    }
}

impl<'a> PointCollection<'a, (i32, i32)> for &'a CellImage {
    type Point = (i32, i32);
    type IntoIter = std::iter::Once<(i32, i32)>;
    fn point_iter(self) -> Self::IntoIter {
        // drawn on a Shift area whose origin is the image's
        std::iter::once((0, 0))
    }
}

impl<DB: DrawingBackend> Drawable<DB> for CellImage {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut at: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        match at.next() {
            Some(pos) => backend.blit_bitmap(pos, self.size, &self.rgb),
            None => Ok(()),
        }
    }
}

fn validate(chart: &Heatmap, n_t: usize, n_bins: usize) -> Result<(), String> {
    check_len("density", chart.density.len(), n_t)?;
    check_finite("t", chart.t)?;
    check_finite("edges", chart.edges)?;
    if chart.t.windows(2).any(|w| w[1] < w[0]) {
        return Err("t: sample times must not decrease".into());
    }
    if chart.edges.windows(2).any(|w| w[1] <= w[0]) {
        return Err("edges: bin edges must increase".into());
    }
    for (i, row) in chart.density.iter().enumerate() {
        check_len(&format!("density[{i}]"), row.len(), n_bins)?;
        if let Some(p) = row.iter().find(|p| !p.is_finite() || **p < 0.0) {
            return Err(format!(
                "density[{i}]: probability {p} is not a finite non-negative number"
            ));
        }
    }
    check_intervals("off_rail", chart.off_rail)?;
    if !chart.over_target.is_empty() {
        check_len("over_target", chart.over_target.len(), n_t)?;
    }
    if let Some(det) = chart.deterministic {
        check_len("deterministic", det.len(), n_t)?;
        check_finite("deterministic", det)?;
    }
    Ok(())
}

/// One drawn column: its time extent and the probability of each bin.
struct Column {
    x0: f64,
    x1: f64,
    p: Vec<f64>,
}

/// Groups consecutive time samples so there are at most `plot_w` columns
/// (one per pixel), averaging the probabilities of a group. A sample's cell
/// reaches halfway to its neighbours, so the cells tile the time axis.
fn merge_columns(t: &[f64], density: &[Vec<f64>], plot_w: usize, (x_lo, x_hi): (f64, f64)) -> Vec<Column> {
    let n = t.len();
    let group = n.div_ceil(plot_w).max(1);
    let left = |i: usize| {
        if i == 0 {
            x_lo
        } else {
            0.5 * (t[i - 1] + t[i])
        }
    };
    let right = |i: usize| {
        if i + 1 == n {
            x_hi
        } else {
            0.5 * (t[i] + t[i + 1])
        }
    };
    (0..n)
        .step_by(group)
        .map(|i0| {
            let i1 = (i0 + group).min(n);
            let mut p = vec![0.0; density[i0].len()];
            for row in &density[i0..i1] {
                for (acc, v) in p.iter_mut().zip(row) {
                    *acc += v;
                }
            }
            let k = (i1 - i0) as f64;
            p.iter_mut().for_each(|v| *v /= k);
            Column {
                x0: left(i0),
                x1: right(i1 - 1),
                p,
            }
        })
        .collect()
}

/// The colour scale: a vertical gradient from 0 to `p_max` with ticks,
/// aligned with the plot (same top margin, same room below).
fn draw_colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    style: &Style,
    p_max: f64,
    top: i32,
    x_area: u32,
    bar_w: i32,
) -> Result<(), String> {
    let (w, h) = area.dim_in_pixel();
    let hi = if p_max > 0.0 { p_max } else { 1.0 };
    let ticks = tick_count(h, style, 45.0);
    let fmt = AxisFormat::linear(0.0, hi, ticks);
    let label = |v: &f64| fmt.label(*v);
    let bar_x = style.px(12.0);
    let right_area = (w as i32 - bar_x - bar_w).max(0) as u32;
    let mut ctx = ChartBuilder::on(area)
        .margin_top(top)
        .margin_bottom(x_area as i32 + style.px(4.0))
        .margin_left(bar_x)
        .right_y_label_area_size(right_area)
        .build_cartesian_2d(0.0..1.0, 0.0..hi)
        .map_err(err)?;
    let steps = 96;
    let plot = ctx.plotting_area();
    for i in 0..steps {
        let (a, b) = (i as f64 / steps as f64, (i + 1) as f64 / steps as f64);
        let color = viridis(0.5 * (a + b));
        plot.draw(&Rectangle::new([(0.0, b * hi), (1.0, a * hi)], color.filled()))
            .map_err(err)?;
    }
    let mut mesh = ctx.configure_mesh();
    style_mesh(&mut mesh, style, false);
    mesh.disable_x_axis()
        .y_labels(ticks)
        .y_label_formatter(&label)
        .y_desc(fmt.describe("probability per bin", ""))
        .draw()
        .map_err(err)?;
    Ok(())
}

/// 21010000 as "21,010,000": a count of millions should read at a glance.
fn group_digits(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::with_capacity(digits.len() + digits.len() / 3);
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn groups_digits() {
        assert_eq!(group_digits(0), "0");
        assert_eq!(group_digits(999), "999");
        assert_eq!(group_digits(21_010_000), "21,010,000");
    }

    #[test]
    fn merged_columns_tile_the_time_axis_and_keep_probability() {
        let t: Vec<f64> = (0..2101).map(|i| i as f64 / 525.0).collect();
        let density: Vec<Vec<f64>> = (0..2101)
            .map(|i| vec![(i % 2) as f64, 1.0 - (i % 2) as f64])
            .collect();
        let cols = merge_columns(&t, &density, 700, (0.0, 4.0));
        assert!(cols.len() <= 700, "{}", cols.len());
        assert_eq!(cols[0].x0, 0.0);
        assert_eq!(cols.last().unwrap().x1, 4.0);
        for w in cols.windows(2) {
            assert!((w[0].x1 - w[1].x0).abs() < 1e-12);
        }
        for c in &cols {
            assert!((c.p.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        }
        let unmerged = merge_columns(&t[..10], &density[..10], 700, (0.0, t[9]));
        assert_eq!(unmerged.len(), 10);
    }
}
