//! One output over time: the deterministic run, and the stochastic mean with
//! a ± one standard deviation band when a study has run; or, for the page's
//! live preview, the latest run over a pinned one drawn in grey.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::style::{
    band_outline, check_finite, check_intervals, check_len, curve, draw_dashed, draw_intervals,
    draw_linear_axes, draw_message, err, extent, linear_chart, off_rail_entry, padded, split_legend,
    tick_count, y_area_for, AxisFormat, LegendEntry, LinearAxis, Mark, Style, DETERMINISTIC, OFF_RAIL,
    STOCHASTIC,
};

/// The data of the time-series chart.
#[derive(Debug, Clone, Copy)]
pub struct SeriesChart<'a> {
    /// Sample times in s, ascending.
    pub t: &'a [f64],
    /// The deterministic run's output at each time.
    pub deterministic: &'a [f64],
    /// Stochastic mean at each time.
    pub mean: Option<&'a [f64]>,
    /// Standard deviation at each time: a band of ± std around the mean (or
    /// around the deterministic curve when no mean is given).
    pub std: Option<&'a [f64]>,
    /// The output's name, e.g. `z_r`.
    pub label: &'a str,
    /// Its unit, e.g. `m`.
    pub unit: &'a str,
    /// A reference curve `(t, values)` drawn in grey beneath the rest (the
    /// preview's pinned run); its own times, clipped to the span of `t`.
    pub reference: Option<(&'a [f64], &'a [f64])>,
    /// The intervals [t_from, t_to] where the wheel is off the rail or
    /// nearly (F_n < 5 % of static; docs/MODEL.md §10), shaded with a
    /// legend entry so μ there is not read as a friction level.
    pub off_rail: &'a [[f64; 2]],
    pub style: Style,
}

const BAND_OPACITY: f64 = 0.22;
/// The off-the-rail shade, beneath the curves.
const OFF_RAIL_OPACITY: f64 = 0.45;
/// The pinned reference: a light grey that reads as "before" under the coloured curves.
pub const REFERENCE: RGBColor = RGBColor(0x9a, 0x9a, 0x9a);

/// Draws the time series on `area`. Lengths that differ from `t`, non-finite
/// values or a negative std are refused; no samples draw a message.
pub fn draw<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, chart: &SeriesChart) -> Result<(), String> {
    let style = &chart.style;
    let n = chart.t.len();
    check_finite("t", chart.t)?;
    check_len("deterministic", chart.deterministic.len(), n)?;
    check_finite("deterministic", chart.deterministic)?;
    for (field, s) in [("mean", chart.mean), ("std", chart.std)] {
        if let Some(s) = s {
            check_len(field, s.len(), n)?;
            check_finite(field, s)?;
        }
    }
    if let Some((rt, rv)) = chart.reference {
        check_len("reference", rv.len(), rt.len())?;
        check_finite("reference", rt)?;
        check_finite("reference", rv)?;
    }
    check_intervals("off_rail", chart.off_rail)?;
    if chart.std.is_some_and(|s| s.iter().any(|&v| v < 0.0)) {
        return Err("std: a standard deviation cannot be negative".into());
    }
    if chart.t.windows(2).any(|w| w[1] < w[0]) {
        return Err("t: sample times must not decrease".into());
    }
    if n == 0 {
        return draw_message(area, "No time series to show", style);
    }
    area.fill(&WHITE).map_err(err)?;
    let (width, height) = area.dim_in_pixel();

    let reference: Option<Vec<(f64, f64)>> = chart.reference.map(|(rt, rv)| {
        let span = chart.t[0]..=chart.t[n - 1];
        curve(rt, rv)
            .into_iter()
            .filter(|(t, _)| span.contains(t))
            .collect()
    });
    let centre = chart.mean.unwrap_or(chart.deterministic);
    let band: Option<(Vec<f64>, Vec<f64>)> = chart.std.map(|s| {
        let lo = centre.iter().zip(s).map(|(m, s)| m - s).collect();
        let hi = centre.iter().zip(s).map(|(m, s)| m + s).collect();
        (lo, hi)
    });
    let all = chart
        .deterministic
        .iter()
        .chain(chart.mean.into_iter().flatten())
        .chain(band.iter().flat_map(|(lo, hi)| lo.iter().chain(hi)))
        .chain(reference.iter().flatten().map(|(_, v)| v));
    let (v_lo, v_hi) = extent(all).unwrap_or((0.0, 0.0));
    let y_range = padded(v_lo, v_hi, 0.05);
    let x_range = padded(chart.t[0], chart.t[n - 1], 0.0);
    let x_ticks = tick_count(width, style, 90.0);
    let y_ticks = tick_count(height, style, 45.0);
    let x_fmt = AxisFormat::linear(x_range.0, x_range.1, x_ticks);
    let y_fmt = AxisFormat::linear(y_range.0, y_range.1, y_ticks);
    let y_area = y_area_for(area, style, &y_fmt, y_range, y_ticks)?;

    let mut legend = vec![LegendEntry {
        mark: Mark::Line {
            color: DETERMINISTIC,
            width: 2.0,
            dashed: false,
        },
        text: "deterministic".into(),
    }];
    if reference.is_some() {
        legend.push(LegendEntry {
            mark: Mark::Line {
                color: REFERENCE,
                width: 2.0,
                dashed: false,
            },
            text: "pinned".into(),
        });
    }
    if chart.mean.is_some() {
        legend.push(LegendEntry {
            mark: Mark::Line {
                color: STOCHASTIC,
                width: 2.0,
                dashed: true,
            },
            text: "stochastic mean".into(),
        });
    }
    if chart.std.is_some() {
        let around = if chart.mean.is_some() {
            "mean"
        } else {
            "deterministic"
        };
        legend.push(LegendEntry {
            mark: Mark::Band {
                color: STOCHASTIC,
                opacity: BAND_OPACITY * 1.5,
            },
            text: format!("{around} ± 1 std"),
        });
    }
    let shaded = chart
        .off_rail
        .iter()
        .any(|&[a, b]| b > x_range.0 && a < x_range.1);
    if shaded {
        legend.push(off_rail_entry(OFF_RAIL_OPACITY));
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
            title: y_fmt.describe(chart.label, chart.unit),
        },
    )?;

    let plot = ctx.plotting_area();
    let t = chart.t;
    if shaded {
        draw_intervals(plot, chart.off_rail, x_range, y_range, OFF_RAIL, OFF_RAIL_OPACITY)?;
    }
    if let Some((lo, hi)) = &band {
        let outline = band_outline(t, lo, hi);
        plot.draw(&Polygon::new(outline, STOCHASTIC.mix(BAND_OPACITY).filled()))
            .map_err(err)?;
    }
    if let Some(points) = reference {
        plot.draw(&PathElement::new(
            points,
            ShapeStyle::from(&REFERENCE).stroke_width(style.stroke(1.5)),
        ))
        .map_err(err)?;
    }
    let line = |values: &[f64]| curve(t, values);
    plot.draw(&PathElement::new(
        line(chart.deterministic),
        ShapeStyle::from(&DETERMINISTIC).stroke_width(style.stroke(1.5)),
    ))
    .map_err(err)?;
    if let Some(m) = chart.mean {
        draw_dashed(
            plot,
            &line(m),
            ShapeStyle::from(&STOCHASTIC).stroke_width(style.stroke(1.5)),
            style,
        )?;
    }
    Ok(())
}
