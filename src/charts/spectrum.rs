//! The amplitude spectrum: deterministic against the stochastic mean and its
//! 5–95 % band, with the peak frequencies written on the peaks.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::style::{
    band_outline, check_finite, check_len, curve, draw_dashed, draw_linear_axes, draw_message, err,
    linear_chart, split_legend, tick_count, y_area_for, AxisFormat, LegendEntry, LinearAxis, Mark, Style,
    DETERMINISTIC, INK, STOCHASTIC,
};

/// The data of the spectrum chart.
#[derive(Debug, Clone, Copy)]
pub struct SpectrumChart<'a> {
    /// Frequencies in Hz, ascending.
    pub freq: &'a [f64],
    /// Amplitude of the deterministic run at each frequency.
    pub deterministic: &'a [f64],
    /// Mean amplitude over the collocation trajectories (same grid).
    pub mean: Option<&'a [f64]>,
    /// 5 % and 95 % quantiles: the band is drawn when both are given.
    pub p05: Option<&'a [f64]>,
    pub p95: Option<&'a [f64]>,
    /// Peaks to label, `(frequency in Hz, amplitude)`, most important first:
    /// when labels would collide, the later ones give way.
    pub peaks: &'a [(f64, f64)],
    /// The quantity on the y axis, e.g. `amplitude of z_r`.
    pub label: &'a str,
    /// Its unit, e.g. `m`.
    pub unit: &'a str,
    /// Upper end of the frequency axis in Hz (default: the last frequency,
    /// i.e. Nyquist). The paper's lines lie below 50 Hz.
    pub f_max: Option<f64>,
    pub style: Style,
}

/// Opacity of the 5–95 % band.
const BAND_OPACITY: f64 = 0.22;

/// Draws the spectrum chart on `area`. Lengths that differ from `freq`, or
/// non-finite values, are refused; fewer than two frequencies (or an empty
/// range below `f_max`) draw a message.
pub fn draw<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, chart: &SpectrumChart) -> Result<(), String> {
    let style = &chart.style;
    let n = chart.freq.len();
    check_finite("freq", chart.freq)?;
    check_len("deterministic", chart.deterministic.len(), n)?;
    check_finite("deterministic", chart.deterministic)?;
    for (field, s) in [("mean", chart.mean), ("p05", chart.p05), ("p95", chart.p95)] {
        if let Some(s) = s {
            check_len(field, s.len(), n)?;
            check_finite(field, s)?;
        }
    }
    if chart.freq.windows(2).any(|w| w[1] <= w[0]) {
        return Err("freq: frequencies must increase".into());
    }
    let f_lo = chart.freq.first().copied().unwrap_or(0.0);
    let f_hi = match chart.f_max {
        Some(f) if f.is_finite() && f > f_lo => f.min(chart.freq[n - 1]),
        Some(f) if !f.is_finite() => return Err(format!("f_max: {f} is not a finite frequency")),
        _ => chart.freq.last().copied().unwrap_or(0.0),
    };
    // Bins shown: up to f_max (an axis ending between bins ends the curves
    // at the last bin below it).
    let shown = chart.freq.partition_point(|&f| f <= f_hi);
    if n < 2 || shown < 2 {
        return draw_message(area, "No spectrum to show", style);
    }
    area.fill(&WHITE).map_err(err)?;
    let (width, height) = area.dim_in_pixel();

    let band = match (chart.p05, chart.p95) {
        (Some(lo), Some(hi)) => Some((&lo[..shown], &hi[..shown])),
        _ => None,
    };
    let mean = chart.mean.map(|m| &m[..shown]);
    let det = &chart.deterministic[..shown];
    let freq = &chart.freq[..shown];
    let a_max = det
        .iter()
        .chain(mean.into_iter().flatten())
        .chain(band.into_iter().flat_map(|(_, hi)| hi.iter()))
        .fold(0.0f64, |m, &v| m.max(v.abs()));
    let a_min = det
        .iter()
        .chain(mean.into_iter().flatten())
        .fold(0.0f64, |m, &v| m.min(v));
    let a_max = if a_max > 0.0 { a_max } else { 1.0 };
    // Headroom for up to two rows of peak labels above the highest peak.
    let plot_h_est = (height as f64 - style.px(80.0) as f64).max(1.0);
    let label_px = style.px(2.0 * 15.0 + 8.0) as f64;
    let head = (label_px / plot_h_est).min(0.45);
    let y_range = (a_min, a_max / (1.0 - head));
    let x_ticks = tick_count(width, style, 80.0);
    let y_ticks = tick_count(height, style, 45.0);
    let x_fmt = AxisFormat::linear(f_lo, f_hi, x_ticks);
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
    if mean.is_some() {
        legend.push(LegendEntry {
            mark: Mark::Line {
                color: STOCHASTIC,
                width: 2.0,
                dashed: true,
            },
            text: "stochastic mean".into(),
        });
    }
    if band.is_some() {
        legend.push(LegendEntry {
            mark: Mark::Band {
                color: STOCHASTIC,
                opacity: BAND_OPACITY * 1.5,
            },
            text: "5–95 % band".into(),
        });
    }
    let body = split_legend(area, &legend, style, y_area as i32, width as i32)?;
    let mut ctx = linear_chart(&body, style, y_area, (f_lo, f_hi), y_range)?;
    draw_linear_axes(
        &mut ctx,
        style,
        LinearAxis {
            ticks: x_ticks,
            format: &x_fmt,
            title: x_fmt.describe("frequency", "Hz"),
        },
        LinearAxis {
            ticks: y_ticks,
            format: &y_fmt,
            title: y_fmt.describe(chart.label, chart.unit),
        },
    )?;

    let plot = ctx.plotting_area();
    if let Some((lo, hi)) = band {
        let outline = band_outline(freq, lo, hi);
        plot.draw(&Polygon::new(outline, STOCHASTIC.mix(BAND_OPACITY).filled()))
            .map_err(err)?;
    }
    let line = |values: &[f64]| curve(freq, values);
    plot.draw(&PathElement::new(
        line(det),
        ShapeStyle::from(&DETERMINISTIC).stroke_width(style.stroke(1.5)),
    ))
    .map_err(err)?;
    if let Some(m) = mean {
        draw_dashed(
            plot,
            &line(m),
            ShapeStyle::from(&STOCHASTIC).stroke_width(style.stroke(1.5)),
            style,
        )?;
    }
    draw_peak_labels(&ctx, chart, (f_lo, f_hi), y_range.1)
}

/// Marks each peak and writes its frequency above it. A label that would
/// overlap one already placed moves up a row (with a leader line), and is
/// left out if neither of two rows is free: crowded labels help no one.
fn draw_peak_labels<DB: DrawingBackend>(
    ctx: &ChartContext<
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    chart: &SpectrumChart,
    (f_lo, f_hi): (f64, f64),
    y_hi: f64,
) -> Result<(), String> {
    let style = &chart.style;
    let plot = ctx.plotting_area();
    let font = style.annotation_font().pos(Pos::new(HPos::Center, VPos::Bottom));
    let (x_px, y_px) = plot.get_pixel_range();
    let mut placed: Vec<(i32, i32, i32, i32)> = Vec::new();
    let marker = style.px(3.5);
    let gap = style.px(5.0);
    for &(f, a) in chart.peaks {
        if !(f.is_finite() && a.is_finite()) || f < f_lo || f > f_hi {
            continue;
        }
        let a = a.min(y_hi);
        plot.draw(&Circle::new(
            (f, a),
            marker,
            ShapeStyle::from(&INK).stroke_width(style.stroke(1.2)),
        ))
        .map_err(err)?;
        let text = format!("{f:.1} Hz");
        let (tw, th) = plot.estimate_text_size(&text, &font).map_err(err)?;
        let (tw, th) = (tw as i32, th as i32);
        let (px, py) = ctx.backend_coord(&(f, a));
        // Labels near the axis ends slide inwards rather than cross the axis.
        let lx = px.clamp(
            x_px.start + tw / 2 + 2,
            (x_px.end - tw / 2 - 2).max(x_px.start + tw / 2 + 2),
        );
        let row_h = th + style.px(3.0);
        let spot = (0..3)
            .map(|row| (row, py - marker - gap - row * row_h))
            .find(|&(_, bottom)| {
                let rect = (lx - tw / 2 - 2, bottom - th, lx + tw / 2 + 2, bottom);
                rect.1 >= y_px.start && !placed.iter().any(|p| overlaps(*p, rect))
            });
        let Some((row, bottom)) = spot else { continue };
        placed.push((lx - tw / 2 - 2, bottom - th, lx + tw / 2 + 2, bottom));
        let (dx, dy) = (lx - px, bottom - py);
        if row > 0 {
            let leader = EmptyElement::at((f, a))
                + PathElement::new(
                    vec![(0, -marker - 1), (0, dy + 1)],
                    ShapeStyle::from(&INK.mix(0.5)).stroke_width(1),
                );
            plot.draw(&leader).map_err(err)?;
        }
        plot.draw(&(EmptyElement::at((f, a)) + Text::new(text, (dx, dy), font.clone())))
            .map_err(err)?;
    }
    Ok(())
}

fn overlaps(a: (i32, i32, i32, i32), b: (i32, i32, i32, i32)) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}
