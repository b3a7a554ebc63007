//! Sobol indices over time: which uncertain parameter drives the output's
//! variance, alone (first order) and with its interactions (total).

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::style::{band_outline, draw_intervals, OFF_RAIL};
use super::style::{
    check_finite, check_len, clip_y, curve, draw_dashed, draw_linear_axes, draw_message, err, linear_chart,
    padded, split_legend, tick_count, y_area_for, AxisFormat, LegendEntry, LinearAxis, Mark, Style,
    CATEGORICAL, INK,
};

/// The intervals' band opacity (first order) and the total's whiskers.
const BAND_OPACITY: f64 = 0.14;
const WHISKER_OPACITY: f64 = 0.55;
/// About this many whiskers per total index across the chart.
const WHISKERS: usize = 24;
/// The shading of the times where a total index is not available.
const MISSING_OPACITY: f64 = 0.25;

/// The 95 % intervals of the indices, `[parameter][time]` (NaN where an
/// index has none; an empty slice: none at all), and the times where the
/// total index is not available, with why.
#[derive(Debug, Clone, Copy, Default)]
pub struct SobolIntervals<'a> {
    pub first_lo: &'a [Vec<f64>],
    pub first_hi: &'a [Vec<f64>],
    pub total_lo: &'a [Vec<f64>],
    pub total_hi: &'a [Vec<f64>],
    /// Per time (or empty): the total index is not available there.
    pub missing_total: &'a [bool],
    /// Why, for the legend.
    pub missing_note: Option<&'a str>,
}

/// The data of the Sobol chart: one row per uncertain parameter.
#[derive(Debug, Clone, Copy)]
pub struct SobolChart<'a> {
    /// Sample times in s, ascending.
    pub t: &'a [f64],
    /// Parameter names for the legend (one per row of `first` and `total`).
    pub names: &'a [String],
    /// First-order indices, `first[parameter][time]`.
    pub first: &'a [Vec<f64>],
    /// Total indices, `total[parameter][time]`.
    pub total: &'a [Vec<f64>],
    pub style: Style,
}

/// Draws the Sobol indices on `area`, y in [0, 1]: one colour per parameter,
/// first order solid, total dashed. Values a hair outside [0, 1] (rounding
/// in the PCE) are clipped at the axis. NaN is "not available here" (an
/// adaptive study's times shown from direct runs): a gap in the line.
/// Mismatched shapes or infinite values are refused; no parameters or no
/// samples draw a message.
pub fn draw<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, chart: &SobolChart) -> Result<(), String> {
    draw_with(area, chart, &SobolIntervals::default())
}

/// [`draw`] with the indices' intervals: a band around each first-order
/// line, whiskers on each total line, and the times where the total index
/// is not available shaded grey, the legend saying why.
pub fn draw_with<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &SobolChart,
    ci: &SobolIntervals,
) -> Result<(), String> {
    let style = &chart.style;
    let n = chart.t.len();
    let dims = chart.names.len();
    check_finite("t", chart.t)?;
    check_len("first", chart.first.len(), dims)?;
    check_len("total", chart.total.len(), dims)?;
    for (field, rows) in [("first", chart.first), ("total", chart.total)] {
        for (i, row) in rows.iter().enumerate() {
            let name = format!("{field}[{i}]");
            check_len(&name, row.len(), n)?;
            if let Some(x) = row.iter().find(|x| x.is_infinite()) {
                return Err(format!("{name}: {x} is not a finite index"));
            }
        }
    }
    check_intervals_shape(ci, dims, n)?;
    if n == 0 || dims == 0 {
        return draw_message(area, "No sensitivity indices to show", style);
    }
    let missing = spans(chart.t, ci.missing_total);
    area.fill(&WHITE).map_err(err)?;
    let (width, height) = area.dim_in_pixel();

    let x_range = padded(chart.t[0], chart.t[n - 1], 0.0);
    let y_range = (0.0, 1.0);
    let x_ticks = tick_count(width, style, 90.0);
    let y_ticks = tick_count(height, style, 45.0).min(6);
    let x_fmt = AxisFormat::linear(x_range.0, x_range.1, x_ticks);
    let y_fmt = AxisFormat::linear(y_range.0, y_range.1, y_ticks);
    let y_area = y_area_for(area, style, &y_fmt, y_range, y_ticks)?;

    let color = |i: usize| CATEGORICAL[i % CATEGORICAL.len()];
    let mut legend: Vec<LegendEntry> = chart
        .names
        .iter()
        .enumerate()
        .map(|(i, name)| LegendEntry {
            mark: Mark::Band {
                color: color(i),
                opacity: 1.0,
            },
            text: name.clone(),
        })
        .collect();
    legend.push(LegendEntry {
        mark: Mark::Line {
            color: INK,
            width: 1.8,
            dashed: false,
        },
        text: "first order".into(),
    });
    legend.push(LegendEntry {
        mark: Mark::Line {
            color: INK,
            width: 1.5,
            dashed: true,
        },
        text: "total".into(),
    });
    if !ci.first_lo.is_empty() || !ci.total_lo.is_empty() {
        legend.push(LegendEntry {
            mark: Mark::Band {
                color: INK,
                opacity: BAND_OPACITY * 1.5,
            },
            text: "95 % interval (band: first order, whiskers: total)".into(),
        });
    }
    if !missing.is_empty() {
        legend.push(LegendEntry {
            mark: Mark::Band {
                color: OFF_RAIL,
                opacity: MISSING_OPACITY * 1.5,
            },
            text: ci.missing_note.unwrap_or("total index not available").into(),
        });
    }
    let body = split_legend(area, &legend, style, y_area as i32, width as i32)?;
    let mut ctx = linear_chart(&body, style, y_area, x_range, y_range)?;
    draw_linear_axes(
        &mut ctx,
        style,
        LinearAxis {
            ticks: x_ticks,
            format: &x_fmt,
            title: x_fmt.describe("time", "s"),
        },
        LinearAxis {
            ticks: y_ticks,
            format: &y_fmt,
            title: "Sobol index".into(),
        },
    )?;

    let plot = ctx.plotting_area();
    let t = chart.t;
    draw_intervals(plot, &missing, x_range, y_range, OFF_RAIL, MISSING_OPACITY)?;
    draw_bands(plot, t, ci, &color)?;
    draw_whiskers(plot, t, ci, &color, style)?;
    // the finite runs of a row, each clipped to [0, 1]
    let line = |values: &[f64]| -> Vec<Vec<(f64, f64)>> {
        curve(t, values)
            .split(|p| p.1.is_nan())
            .filter(|run| !run.is_empty())
            .flat_map(|run| clip_y(run, 0.0, 1.0))
            .collect()
    };
    // Totals first so the first-order lines, the main message, stay on top.
    for (i, row) in chart.total.iter().enumerate() {
        let s = ShapeStyle::from(&color(i).mix(0.85)).stroke_width(style.stroke(1.5));
        for piece in line(row) {
            draw_dashed(plot, &piece, s, style)?;
        }
    }
    for (i, row) in chart.first.iter().enumerate() {
        let s = ShapeStyle::from(&color(i)).stroke_width(style.stroke(1.8));
        for piece in line(row) {
            plot.draw(&PathElement::new(piece, s)).map_err(err)?;
        }
    }
    Ok(())
}

/// Every interval row has one value per time, one row per parameter (or none).
fn check_intervals_shape(ci: &SobolIntervals, dims: usize, n: usize) -> Result<(), String> {
    for (field, rows) in [
        ("first_lo", ci.first_lo),
        ("first_hi", ci.first_hi),
        ("total_lo", ci.total_lo),
        ("total_hi", ci.total_hi),
    ] {
        if rows.is_empty() {
            continue;
        }
        check_len(field, rows.len(), dims)?;
        for (i, row) in rows.iter().enumerate() {
            check_len(&format!("{field}[{i}]"), row.len(), n)?;
        }
    }
    if !ci.missing_total.is_empty() {
        check_len("missing_total", ci.missing_total.len(), n)?;
    }
    Ok(())
}

/// The runs of marked times as [t_from, t_to], half a step wider each side.
fn spans(t: &[f64], marked: &[bool]) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    let mut k = 0;
    while k < marked.len() {
        if !marked[k] {
            k += 1;
            continue;
        }
        let start = k;
        while k + 1 < marked.len() && marked[k + 1] {
            k += 1;
        }
        let half = |a: usize, b: usize| (t[b] - t[a]).abs() / 2.0;
        let lo = if start > 0 {
            t[start] - half(start - 1, start)
        } else {
            t[start]
        };
        let hi = if k + 1 < t.len() {
            t[k] + half(k, k + 1)
        } else {
            t[k]
        };
        out.push([lo, hi]);
        k += 1;
    }
    out
}

/// The first-order intervals as bands, one per parameter, over the runs of
/// times where they are finite.
fn draw_bands<DB: DrawingBackend>(
    plot: &DrawingArea<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    t: &[f64],
    ci: &SobolIntervals,
    color: &dyn Fn(usize) -> RGBColor,
) -> Result<(), String> {
    for (i, (lo, hi)) in ci.first_lo.iter().zip(ci.first_hi).enumerate() {
        let mut k = 0;
        while k < t.len() {
            if !(lo[k].is_finite() && hi[k].is_finite()) {
                k += 1;
                continue;
            }
            let start = k;
            while k < t.len() && lo[k].is_finite() && hi[k].is_finite() {
                k += 1;
            }
            let clip = |v: &[f64]| v.iter().map(|x| x.clamp(0.0, 1.0)).collect::<Vec<_>>();
            let outline = band_outline(&t[start..k], &clip(&lo[start..k]), &clip(&hi[start..k]));
            plot.draw(&Polygon::new(outline, color(i).mix(BAND_OPACITY).filled()))
                .map_err(err)?;
        }
    }
    Ok(())
}

/// The total intervals as whiskers at about [`WHISKERS`] evenly spread
/// times, each parameter's a little offset so that they do not overlap.
fn draw_whiskers<DB: DrawingBackend>(
    plot: &DrawingArea<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    t: &[f64],
    ci: &SobolIntervals,
    color: &dyn Fn(usize) -> RGBColor,
    style: &Style,
) -> Result<(), String> {
    let n = t.len();
    let dims = ci.total_lo.len().max(1);
    let step = (n / WHISKERS).max(1);
    for (i, (lo, hi)) in ci.total_lo.iter().zip(ci.total_hi).enumerate() {
        let s = ShapeStyle::from(&color(i).mix(WHISKER_OPACITY)).stroke_width(style.stroke(1.2));
        let offset = (step * i) / dims;
        for k in (offset..n).step_by(step) {
            if lo[k].is_finite() && hi[k].is_finite() {
                let x = t[k];
                let seg = vec![(x, lo[k].clamp(0.0, 1.0)), (x, hi[k].clamp(0.0, 1.0))];
                plot.draw(&PathElement::new(seg, s)).map_err(err)?;
            }
        }
    }
    Ok(())
}
