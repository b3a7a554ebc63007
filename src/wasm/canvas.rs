//! The page's canvas as a plotters backend: plotters-canvas's, with an image
//! blit of its own.
//!
//! plotters-canvas leaves `blit_bitmap` to plotters' default, which draws an
//! image pixel by pixel, a `fillRect` each. Here an image is one
//! `putImageData`, so the heatmap paints its cells into an image
//! ([`crate::charts::Heatmap::cells_as_image`]) rather than issuing a
//! `fillRect` per cell, each behind a CSS colour string that the browser
//! parses again (thousands per draw, and the page redraws the heatmap as
//! runs arrive). Text is measured with the canvas too (see
//! `estimate_text_size`), and drawn as plotters-canvas draws it but with
//! the context's font, baseline and alignment set only when they change
//! (a chart draws a hundred labels or so in a few fonts; each set is a
//! call into the browser, the font a string it decodes). Everything else
//! is delegated.

use std::cell::RefCell;

use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
    FontTransform,
};
use plotters_canvas::CanvasBackend;
use wasm_bindgen::{Clamped, JsCast};
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement, ImageData};

pub struct Canvas {
    inner: CanvasBackend,
    context: CanvasRenderingContext2d,
    /// The context's text settings as last set here (None: not yet).
    text: RefCell<TextState>,
}

#[derive(Debug, Clone, Default)]
struct TextState {
    font: Option<String>,
    baseline: Option<&'static str>,
    align: Option<&'static str>,
}

impl Canvas {
    /// None without a 2-D context (the same one plotters-canvas draws on:
    /// `getContext('2d')` returns one object per canvas).
    pub fn new(canvas: HtmlCanvasElement) -> Option<Self> {
        let context = canvas.get_context("2d").ok()??.dyn_into().ok()?;
        let inner = CanvasBackend::with_canvas_object(canvas)?;
        Some(Canvas {
            inner,
            context,
            text: RefCell::default(),
        })
    }

    fn set_font(&self, font: String) {
        let mut state = self.text.borrow_mut();
        if state.font.as_deref() != Some(font.as_str()) {
            self.context.set_font(&font);
            state.font = Some(font);
        }
    }

    fn set_anchor(&self, baseline: &'static str, align: &'static str) {
        let mut state = self.text.borrow_mut();
        if state.baseline != Some(baseline) {
            self.context.set_text_baseline(baseline);
            state.baseline = Some(baseline);
        }
        if state.align != Some(align) {
            self.context.set_text_align(align);
            state.align = Some(align);
        }
    }
}

/// A drawing failure: plotters-canvas's, or one of the blit's JS calls
/// (plotters-canvas's own error type is private to it).
#[derive(Debug)]
pub struct CanvasFailure(String);

impl std::fmt::Display for CanvasFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for CanvasFailure {}

type Drawn<T = ()> = Result<T, DrawingErrorKind<CanvasFailure>>;

fn lift<T, E: std::error::Error + Send + Sync>(r: Result<T, DrawingErrorKind<E>>) -> Drawn<T> {
    r.map_err(|e| match e {
        DrawingErrorKind::DrawingError(e) => DrawingErrorKind::DrawingError(CanvasFailure(e.to_string())),
        DrawingErrorKind::FontError(f) => DrawingErrorKind::FontError(f),
    })
}

fn js_error(e: wasm_bindgen::JsValue) -> DrawingErrorKind<CanvasFailure> {
    DrawingErrorKind::DrawingError(CanvasFailure(format!("{e:?}")))
}

/// The CSS font plotters-canvas draws text in (its `draw_text`).
fn css_font<S: BackendTextStyle>(style: &S) -> String {
    format!(
        "{} {}px {}",
        style.style().as_str(),
        style.size(),
        style.family().as_str()
    )
}

impl DrawingBackend for Canvas {
    type ErrorType = CanvasFailure;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Drawn {
        lift(self.inner.ensure_prepared())
    }

    fn present(&mut self) -> Drawn {
        lift(self.inner.present())
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Drawn {
        lift(self.inner.draw_pixel(point, color))
    }

    fn draw_line<S: BackendStyle>(&mut self, from: BackendCoord, to: BackendCoord, style: &S) -> Drawn {
        lift(self.inner.draw_line(from, to, style))
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Drawn {
        lift(self.inner.draw_rect(upper_left, bottom_right, style, fill))
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Drawn {
        lift(self.inner.draw_path(path, style))
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Drawn {
        lift(self.inner.fill_polygon(vert, style))
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Drawn {
        lift(self.inner.draw_circle(center, radius, style, fill))
    }

    /// plotters-canvas's `draw_text`, the same calls but for the settings
    /// already in place.
    fn draw_text<S: BackendTextStyle>(&mut self, text: &str, style: &S, pos: BackendCoord) -> Drawn {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let degree = match style.transform() {
            FontTransform::None => 0.0,
            FontTransform::Rotate90 => 90.0,
            FontTransform::Rotate180 => 180.0,
            FontTransform::Rotate270 => 270.0,
        } / 180.0
            * std::f64::consts::PI;
        let (mut x, mut y) = (f64::from(pos.0), f64::from(pos.1));
        // restore() brings back the settings of save(): so does the record of them
        let saved = (degree != 0.0).then(|| self.text.borrow().clone());
        if saved.is_some() {
            self.context.save();
            self.context.translate(x, y).map_err(js_error)?;
            self.context.rotate(degree).map_err(js_error)?;
            (x, y) = (0.0, 0.0);
        }
        let baseline = match style.anchor().v_pos {
            VPos::Top => "top",
            VPos::Center => "middle",
            VPos::Bottom => "bottom",
        };
        let align = match style.anchor().h_pos {
            HPos::Left => "start",
            HPos::Right => "end",
            HPos::Center => "center",
        };
        self.set_anchor(baseline, align);
        let (r, g, b) = color.rgb;
        self.context
            .set_fill_style_str(&format!("rgba({},{},{},{})", r, g, b, color.alpha));
        self.set_font(css_font(style));
        self.context.fill_text(text, x, y).map_err(js_error)?;
        if let Some(saved) = saved {
            self.context.restore();
            *self.text.borrow_mut() = saved;
        }
        Ok(())
    }

    /// The text's unrotated box, as plotters' default gives it (its web
    /// font code lays out a `<span>` in the document and reads its
    /// offsetWidth/Height), but from the canvas's `measureText`: the span
    /// forces a layout of the whole page for every label measured, dozens
    /// per chart, which cost more than the drawing itself. Height: the
    /// font's ascent + descent, what a span's line box holds.
    fn estimate_text_size<S: BackendTextStyle>(&self, text: &str, style: &S) -> Drawn<(u32, u32)> {
        self.set_font(css_font(style));
        let m = self.context.measure_text(text).map_err(js_error)?;
        let h = m.font_bounding_box_ascent() + m.font_bounding_box_descent();
        Ok((m.width().round().max(0.0) as u32, h.round().max(0.0) as u32))
    }

    /// `src` is RGB, 3 bytes a pixel, rows top down (plotters' convention);
    /// the canvas wants RGBA. putImageData ignores the context's transform
    /// and clip, which plotters-canvas never sets: backend coordinates are
    /// the canvas's pixels.
    fn blit_bitmap(&mut self, pos: BackendCoord, (w, h): (u32, u32), src: &[u8]) -> Drawn {
        if w == 0 || h == 0 || src.len() < 3 * w as usize * h as usize {
            return Ok(());
        }
        let mut rgba = vec![0xff; 4 * w as usize * h as usize];
        for (to, from) in rgba.chunks_exact_mut(4).zip(src.chunks_exact(3)) {
            to[..3].copy_from_slice(from);
        }
        let image = ImageData::new_with_u8_clamped_array_and_sh(Clamped(&rgba), w, h).map_err(js_error)?;
        self.context
            .put_image_data(&image, f64::from(pos.0), f64::from(pos.1))
            .map_err(js_error)
    }
}
