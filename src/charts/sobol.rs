//! Sobol indices over time: which uncertain parameter drives the output's
//! variance, alone (first order) and with its interactions (total).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::style::{
    check_finite, check_len, clip_y, curve, draw_dashed, draw_linear_axes, draw_message, err, linear_chart,
    padded, split_legend, tick_count, y_area_for, AxisFormat, LegendEntry, LinearAxis, Mark, Style,
    CATEGORICAL, INK,
};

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
    if n == 0 || dims == 0 {
        return draw_message(area, "No sensitivity indices to show", style);
    }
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
