//! Leave-one-out error of the surrogate over time: where the PCE can be
//! trusted, on a log axis, with the times above a threshold shaded.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::style::{
    check_finite, check_len, draw_message, err, padded, split_legend, style_mesh, superscript, tick_count,
    widest, x_label_area, y_label_area, AxisFormat, LegendEntry, Mark, Style, ALERT, DETERMINISTIC,
};

/// The data of the LOO chart.
#[derive(Debug, Clone, Copy)]
pub struct LooChart<'a> {
    /// Sample times in s, ascending.
    pub t: &'a [f64],
    /// Relative leave-one-out error at each time (>= 0; 0 where the output
    /// has no variance).
    pub loo: &'a [f64],
    /// Errors above this are shaded (e.g. 1e-2).
    pub threshold: f64,
    pub style: Style,
}

/// Most decades the axis spans below its top: errors smaller than that are
/// all "negligible" and drawn on the bottom edge, like exact zeros.
const MAX_DECADES: i32 = 10;

const SHADE_OPACITY: f64 = 0.13;

/// Draws the LOO error on `area` (log y). Mismatched lengths, non-finite or
/// negative errors and a threshold that is not positive are refused; no
/// samples draw a message.
pub fn draw<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, chart: &LooChart) -> Result<(), String> {
    let style = &chart.style;
    let n = chart.t.len();
    check_finite("t", chart.t)?;
    check_len("loo", chart.loo.len(), n)?;
    check_finite("loo", chart.loo)?;
    if chart.loo.iter().any(|&v| v < 0.0) {
        return Err("loo: a relative error cannot be negative".into());
    }
    let threshold = chart.threshold;
    if !(threshold.is_finite() && threshold > 0.0) {
        return Err(format!("threshold: {threshold} must be a positive number"));
    }
    if chart.t.windows(2).any(|w| w[1] < w[0]) {
        return Err("t: sample times must not decrease".into());
    }
    if n == 0 {
        return draw_message(area, "No leave-one-out error to show", style);
    }
    area.fill(&WHITE).map_err(err)?;
    let (width, height) = area.dim_in_pixel();

    let max = chart.loo.iter().fold(threshold, |m, &v| m.max(v));
    let min_positive = chart
        .loo
        .iter()
        .filter(|&&v| v > 0.0)
        .fold(threshold, |m, &v| m.min(v));
    // A decade boundary at least 3× above the largest error (or threshold)
    // keeps the curve off the top edge.
    let top = (3.0 * max).log10().floor() as i32 + 1;
    let bottom = (min_positive.log10().floor() as i32).clamp(top - MAX_DECADES, top - 1);
    // Widened by a hair: plotters rounds the end decades away otherwise.
    let y_range = (10f64.powi(bottom) * (1.0 - 1e-9), 10f64.powi(top) * (1.0 + 1e-9));
    let decades = (top - bottom) as usize;
    let y_ticks = tick_count(height, style, 30.0).min(decades + 1);

    let x_range = padded(chart.t[0], chart.t[n - 1], 0.0);
    let x_ticks = tick_count(width, style, 90.0);
    let x_fmt = AxisFormat::linear(x_range.0, x_range.1, x_ticks);
    let y_label_w = widest(
        area,
        [bottom, top].map(|e| format!("10{}", superscript(e))),
        &style.tick_font(),
    )?;
    let y_area = y_label_area(style, y_label_w);

    let legend = vec![
        LegendEntry {
            mark: Mark::Line {
                color: DETERMINISTIC,
                width: 2.0,
                dashed: false,
            },
            text: "LOO error".into(),
        },
        LegendEntry {
            mark: Mark::Line {
                color: ALERT,
                width: 1.5,
                dashed: true,
            },
            text: format!("threshold {}", short_number(threshold)),
        },
        LegendEntry {
            mark: Mark::Band {
                color: ALERT,
                opacity: SHADE_OPACITY * 2.0,
            },
            text: "above threshold".into(),
        },
    ];
    let body = split_legend(area, &legend, style, y_area as i32, width as i32)?;
    let mut ctx = ChartBuilder::on(&body)
        .margin_top(style.px(6.0))
        .margin_right(style.px(18.0))
        .x_label_area_size(x_label_area(style))
        .y_label_area_size(y_area)
        .margin_bottom(style.px(4.0))
        .margin_left(style.px(4.0))
        .build_cartesian_2d(x_range.0..x_range.1, (y_range.0..y_range.1).log_scale())
        .map_err(err)?;
    let x_label = |v: &f64| x_fmt.label(*v);
    let y_label = |v: &f64| log_label(*v);
    let mut mesh = ctx.configure_mesh();
    style_mesh(&mut mesh, style, true);
    mesh.x_labels(x_ticks)
        .y_labels(y_ticks)
        .x_label_formatter(&x_label)
        .y_label_formatter(&y_label)
        .x_desc(x_fmt.describe("time", "s"))
        .y_desc("relative LOO error")
        .draw()
        .map_err(err)?;

    let plot = ctx.plotting_area();
    let t = chart.t;
    // A sample's span reaches halfway to its neighbours, so a single sample
    // above the threshold still gets a visible stripe.
    let left = |i: usize| {
        if i == 0 {
            x_range.0
        } else {
            0.5 * (t[i - 1] + t[i])
        }
    };
    let right = |i: usize| {
        if i + 1 == n {
            x_range.1
        } else {
            0.5 * (t[i] + t[i + 1])
        }
    };
    let mut i = 0;
    while i < n {
        if chart.loo[i] > threshold {
            let start = i;
            while i + 1 < n && chart.loo[i + 1] > threshold {
                i += 1;
            }
            let shade = Rectangle::new(
                [(left(start), y_range.1), (right(i), y_range.0)],
                ALERT.mix(SHADE_OPACITY).filled(),
            );
            plot.draw(&shade).map_err(err)?;
        }
        i += 1;
    }
    let dashed = plotters::element::DashedPathElement::new(
        vec![(x_range.0, threshold), (x_range.1, threshold)],
        style.px(6.0),
        style.px(4.0),
        ShapeStyle::from(&ALERT).stroke_width(style.stroke(1.5)),
    );
    plot.draw(&dashed).map_err(err)?;
    let floor = y_range.0;
    let points: Vec<(f64, f64)> = t
        .iter()
        .zip(chart.loo)
        .map(|(&t, &v)| (t, v.max(floor)))
        .collect();
    plot.draw(&PathElement::new(
        points,
        ShapeStyle::from(&DETERMINISTIC).stroke_width(style.stroke(1.5)),
    ))
    .map_err(err)?;
    Ok(())
}

/// A log-axis tick: powers of ten as `10⁻³`, anything else in short form.
fn log_label(v: f64) -> String {
    let e = v.log10().round() as i32;
    if (v / 10f64.powi(e) - 1.0).abs() < 1e-6 {
        format!("10{}", superscript(e))
    } else {
        short_number(v)
    }
}

/// `0.01`, `0.5`, `2×10⁻⁴`: at most three significant digits.
fn short_number(v: f64) -> String {
    if (1e-3..1e4).contains(&v.abs()) {
        let s = format!("{v:.3}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        let e = v.abs().log10().floor() as i32;
        let m = v / 10f64.powi(e);
        let m = format!("{m:.2}");
        let m = m.trim_end_matches('0').trim_end_matches('.');
        if m == "1" {
            format!("10{}", superscript(e))
        } else {
            format!("{m}×10{}", superscript(e))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short() {
        assert_eq!(short_number(0.01), "0.01");
        assert_eq!(short_number(0.5), "0.5");
        assert_eq!(short_number(2e-4), "2×10⁻⁴");
        assert_eq!(short_number(1e-6), "10⁻⁶");
        assert_eq!(log_label(1e-3), "10⁻³");
        assert_eq!(log_label(1.0), "10⁰");
    }
}
