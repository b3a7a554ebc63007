//! One of the page's charts as SVG: what `wheelrail plot` writes and what the
//! page's "SVG" downloads are (the wasm boundary's `Charts.svg`), drawn by the
//! same code as the page's canvases (`ChartData::draw_*`), with text as
//! `<text>` elements and the chart's text alternative as `<title>`/`<desc>`.
//!
//! The SVG backend cannot know how wide the viewer's font draws a label, so
//! it lays the chart out with an estimate (`EstimatedText`), the same number
//! natively and in wasm: the CLI and the page write the same bytes for the
//! same chart data and size. The page's canvases measure with the browser's
//! `measureText` instead, so a label area or a legend row may be a few pixels
//! wider or narrower on screen than in the SVG.

use plotters::prelude::*;
use plotters_backend::{BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind};

use super::chart_data::ChartData;
use super::LOO_WARNING;
use crate::error::{Error, Result};

/// The charts by name (`wheelrail plot --chart`), each with its page card's
/// title and canvas id.
pub const CHARTS: [(&str, &str, &str); 5] = [
    ("pdf", "PDF over time", "pdf-heatmap"),
    ("series", "Time series", "time-series"),
    ("fft", "Spectrum", "fft-plot"),
    ("sobol", "Sobol indices", "sobol-plot"),
    ("loo", "Surrogate quality", "loo-plot"),
];

/// Allowed SVG sizes in pixels: below 200 the axis labels overlap, above
/// 8000 the file is large for no visible gain.
pub const SIZE: (u32, u32) = (200, 8000);
/// The default width; the height follows the page's desktop proportions.
pub const DEFAULT_WIDTH: u32 = 960;

/// The chart `name` names (its `--chart` name or its page canvas id), as
/// its `--chart` name.
pub fn chart_name(name: &str) -> Result<&'static str> {
    CHARTS
        .iter()
        .find(|(n, _, id)| *n == name || *id == name)
        .map(|(n, _, _)| *n)
        .ok_or_else(|| {
            let names: Vec<&str> = CHARTS.iter().map(|(n, _, _)| *n).collect();
            Error::new(
                "chart",
                format!("'{name}' is not a chart; expected one of {}", names.join(", ")),
            )
        })
}

/// A width or height in pixels, refused outside [`SIZE`] (naming `field`).
pub fn size(field: &str, v: f64) -> Result<u32> {
    if v.is_finite() && v >= f64::from(SIZE.0) && v <= f64::from(SIZE.1) {
        Ok(v.round() as u32)
    } else {
        Err(Error::new(
            field,
            format!("{v} is outside the allowed range [{}, {}] pixels", SIZE.0, SIZE.1),
        ))
    }
}

/// The height of `chart` at `width` in the page's desktop proportions: the
/// heatmap card is 21:9, the others 16:9.
pub fn default_height(chart: &str, width: u32) -> u32 {
    let ratio = if chart == "pdf" { 21.0 / 9.0 } else { 16.0 / 9.0 };
    (f64::from(width) / ratio).round() as u32
}

/// `chart` of `data` as an SVG document of `width` × `height` pixels.
pub fn svg(data: &ChartData, chart: &str, (width, height): (u32, u32)) -> Result<String> {
    let chart = chart_name(chart)?;
    let (w, h) = (
        size("width", f64::from(width))?,
        size("height", f64::from(height))?,
    );
    let mut text = String::new();
    {
        let area = EstimatedText(SVGBackend::with_string(&mut text, (w, h))).into_drawing_area();
        // dpr 1: one SVG unit per CSS pixel, as on a standard screen.
        match chart {
            "pdf" => data.draw_heatmap_cells(&area, 1.0, false)?,
            "series" => data.draw_series(&area, 1.0)?,
            "fft" => data.draw_fft(&area, 1.0)?,
            "sobol" => data.draw_sobol(&area, 1.0)?,
            _ => data.draw_loo(&area, 1.0, LOO_WARNING)?,
        }
        area.present()
            .map_err(|e| Error::new("svg", format!("cannot draw the SVG: {e}")))?;
    }
    let texts = data.describe(LOO_WARNING);
    let desc = match chart {
        "pdf" => texts.heatmap,
        "series" => texts.series,
        "fft" => texts.fft,
        "sobol" => texts.sobol,
        _ => texts.loo,
    };
    let title = CHARTS.iter().find(|(n, _, _)| *n == chart).map_or("", |c| c.1);
    Ok(with_text_alternative(&canvas_font_sizes(&text), title, &desc))
}

/// The chart's title and text alternative (the page's, `ChartData::describe`)
/// as the SVG's first children, `<title>` and `<desc>`, which screen readers
/// and search read.
fn with_text_alternative(svg: &str, title: &str, desc: &str) -> String {
    let esc = |s: &str| s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
    match svg
        .find("<svg")
        .and_then(|i| svg[i..].find('>').map(|j| i + j + 1))
    {
        Some(at) => format!(
            "{}\n<title>{}</title>\n<desc>{}</desc>{}",
            &svg[..at],
            esc(title),
            esc(desc),
            &svg[at..]
        ),
        None => svg.to_string(),
    }
}

/// plotters' SVG backend writes `font-size` as the size / 1.24 while its
/// canvas backend uses the size itself; the SVG gets the canvas' size, so
/// it shows the text as the page does.
pub fn canvas_font_sizes(svg: &str) -> String {
    let mut out = String::with_capacity(svg.len());
    let mut rest = svg;
    while let Some(i) = rest.find("font-size=\"") {
        let (head, tail) = rest.split_at(i + 11);
        out.push_str(head);
        let end = tail.find('"').unwrap_or(0);
        match tail[..end].parse::<f64>() {
            Ok(size) => out.push_str(&format!("{:.2}", size * 1.24)),
            Err(_) => out.push_str(&tail[..end]),
        }
        rest = &tail[end..];
    }
    out.push_str(rest);
    out
}

/// A backend that measures text by plotters' own estimate for fontless
/// builds (its `naive` font: 0.7 em a byte of UTF-8, em = size / 1.24²) and passes
/// everything else to the backend inside. Natively that is what plotters
/// measures with anyway; in wasm plotters would measure with the document's
/// fonts (which a worker has not, and which differ from machine to machine),
/// so this keeps the page's SVG the CLI's, byte for byte.
struct EstimatedText<B>(B);

impl<B: DrawingBackend> DrawingBackend for EstimatedText<B> {
    type ErrorType = B::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.0.get_size()
    }
    fn ensure_prepared(&mut self) -> std::result::Result<(), DrawingErrorKind<B::ErrorType>> {
        self.0.ensure_prepared()
    }
    fn present(&mut self) -> std::result::Result<(), DrawingErrorKind<B::ErrorType>> {
        self.0.present()
    }
    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> std::result::Result<(), DrawingErrorKind<B::ErrorType>> {
        self.0.draw_pixel(point, color)
    }
    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> std::result::Result<(), DrawingErrorKind<B::ErrorType>> {
        self.0.draw_line(from, to, style)
    }
    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> std::result::Result<(), DrawingErrorKind<B::ErrorType>> {
        self.0.draw_rect(upper_left, bottom_right, style, fill)
    }
    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> std::result::Result<(), DrawingErrorKind<B::ErrorType>> {
        self.0.draw_path(path, style)
    }
    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> std::result::Result<(), DrawingErrorKind<B::ErrorType>> {
        self.0.draw_circle(center, radius, style, fill)
    }
    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> std::result::Result<(), DrawingErrorKind<B::ErrorType>> {
        self.0.fill_polygon(vert, style)
    }
    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> std::result::Result<(), DrawingErrorKind<B::ErrorType>> {
        self.0.draw_text(text, style, pos)
    }
    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> std::result::Result<(u32, u32), DrawingErrorKind<B::ErrorType>> {
        let em = style.size() / 1.24 / 1.24;
        let width = (em * 0.7 * text.len() as f64).round();
        let height = (em * 0.24).round() + em.round();
        Ok((width as u32, height as u32))
    }
    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        (iw, ih): (u32, u32),
        src: &[u8],
    ) -> std::result::Result<(), DrawingErrorKind<B::ErrorType>> {
        self.0.blit_bitmap(pos, (iw, ih), src)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn charts_are_named_by_cli_name_or_canvas_id() {
        assert_eq!(chart_name("pdf").unwrap(), "pdf");
        assert_eq!(chart_name("loo-plot").unwrap(), "loo");
        let e = chart_name("pie").unwrap_err().to_string();
        assert!(e.starts_with("chart: 'pie' is not a chart"), "{e}");
    }

    #[test]
    fn sizes_outside_the_range_are_refused_by_name() {
        assert_eq!(size("width", 640.0).unwrap(), 640);
        for v in [199.0, 8001.0, f64::NAN, -1.0] {
            assert!(size("height", v).unwrap_err().to_string().starts_with("height: "));
        }
    }

    #[test]
    fn text_is_measured_as_plotters_fontless_estimate() {
        // 12 px: em = 12 / 1.24² = 7.80; "0.25" is 4 bytes, 0.7 em each.
        let mut s = String::new();
        let b = EstimatedText(SVGBackend::with_string(&mut s, (10, 10)));
        let font: TextStyle = ("sans-serif", 12.0).into();
        assert_eq!(b.estimate_text_size("0.25", &font).unwrap(), (22, 10));
    }
}
