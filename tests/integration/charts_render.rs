//! Charts drawn on the SVG backend with realistic data: they must succeed,
//! draw what they claim (colours, labels), stay within a bounded number of
//! draw calls, and survive degenerate data. Set `CHARTS_OUT=/some/dir` to
//! also write the SVGs there for a look.

use std::f64::consts::PI;

use plotters::prelude::*;
use plotters_backend::{BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind};
use wheelrail::charts::{heatmap, loo, series, sobol, spectrum};
use wheelrail::charts::{Heatmap, LooChart, SeriesChart, SobolChart, SpectrumChart, Style};
use wheelrail::signal::{amplitude_spectrum, band, find_peaks, Window};
use wheelrail::study::chart_svg::canvas_font_sizes;

const W: u32 = 900;
const H: u32 = 420;

fn times() -> Vec<f64> {
    (0..=2100).map(|i| i as f64 / 525.0).collect()
}

/// A μ_total-like deterministic curve: a transient that settles by ~2 s plus
/// the 40 Hz roughness ripple.
fn mu_deterministic(t: &[f64]) -> Vec<f64> {
    t.iter()
        .map(|&t| 0.22 + 0.08 * (-1.5 * t).exp() + 0.01 * (2.0 * PI * 40.0 * t).sin())
        .collect()
}

/// Probability per bin of a normal distribution around the curve whose
/// spread grows with time, normalised per time (the clipped tails dropped).
fn mu_density(t: &[f64], det: &[f64], edges: &[f64]) -> Vec<Vec<f64>> {
    t.iter()
        .zip(det)
        .map(|(&t, &m)| {
            let sd = 0.006 + 0.02 * (1.0 - (-t).exp());
            let mut row: Vec<f64> = edges
                .windows(2)
                .map(|e| {
                    let c = 0.5 * (e[0] + e[1]);
                    (-0.5 * ((c - m) / sd).powi(2)).exp()
                })
                .collect();
            let sum: f64 = row.iter().sum();
            row.iter_mut().for_each(|p| *p /= sum.max(1e-300));
            row
        })
        .collect()
}

fn edges(lo: f64, hi: f64, bins: usize) -> Vec<f64> {
    (0..=bins)
        .map(|i| lo + (hi - lo) * i as f64 / bins as f64)
        .collect()
}

/// The μ_total heatmap the tests draw: 1000 samples, none clipped, cells as
/// rectangles; a test changes what it needs with `..`.
fn mu_heatmap<'a>(t: &'a [f64], det: &'a [f64], e: &'a [f64], density: &'a [Vec<f64>]) -> Heatmap<'a> {
    Heatmap {
        t,
        edges: e,
        density,
        deterministic: Some(det),
        clipped: 0,
        samples: 1000,
        label: "μ_total",
        unit: "-",
        style: Style::default(),
        cells_as_image: false,
        over_target: &[],
        off_rail: &[],
    }
}

/// Renders with `draw` into an SVG string (and into $CHARTS_OUT/name.svg).
fn render<F>(name: &str, w: u32, h: u32, draw: F) -> Result<String, String>
where
    F: FnOnce(&DrawingArea<SVGBackend, plotters::coord::Shift>) -> Result<(), String>,
{
    let mut svg = String::new();
    let result = {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        let r = draw(&root);
        root.present().map_err(|e| e.to_string())?;
        r
    };
    if let Ok(dir) = std::env::var("CHARTS_OUT") {
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(format!("{dir}/{name}.svg"), canvas_font_sizes(&svg)).unwrap();
    }
    result.map(|_| svg)
}

/// The text contents of the SVG (plotters writes each on its own line).
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let start = t.find('>')? + 1;
            let end = t.find("</text>")?;
            Some(t[start..end].trim().to_string())
        })
        .collect()
}

fn has_text(svg: &str, s: &str) -> bool {
    texts(svg).iter().any(|t| t == s)
}

fn hex(c: RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

#[test]
fn heatmap_draws_realistic_study() {
    let t = times();
    let det = mu_deterministic(&t);
    let e = edges(0.14, 0.36, 10);
    let density = mu_density(&t, &det, &e);
    for (name, scale, w, h) in [("heatmap", 1.0, W, H), ("heatmap_2x", 2.0, 2 * W, 2 * H)] {
        let chart = Heatmap {
            clipped: 1234,
            samples: 5000 * 2101,
            style: Style { scale },
            ..mu_heatmap(&t, &det, &e, &density)
        };
        let svg = render(name, w, h, |a| heatmap::draw(a, &chart)).unwrap();
        assert!(
            svg.contains("1,234 of 10,505,000 samples outside range"),
            "note missing"
        );
        assert!(svg.contains("time [s]"));
        assert!(svg.contains("μ_total [-]"));
        // The most probable cell is drawn in the brightest colour.
        let top = hex(wheelrail::charts::colormap::viridis(1.0));
        assert!(svg.to_uppercase().contains(&top), "no cell in {top}");
        // Columns merged per pixel: far fewer rectangles than 2101 × 10.
        let rects = svg.matches("<rect").count();
        assert!(rects < 10 * w as usize, "{rects} rectangles");
    }
}

#[test]
fn heatmap_marks_the_times_above_the_target_along_its_top() {
    let t = times();
    let det = mu_deterministic(&t);
    let e = edges(0.14, 0.36, 10);
    let density = mu_density(&t, &det, &e);
    let none = render("heatmap_unmarked", W, H, |a| {
        heatmap::draw(a, &mu_heatmap(&t, &det, &e, &density))
    })
    .unwrap();
    // two runs of marked times: two strips, each a filled and an outlined rectangle
    let over: Vec<bool> = t.iter().map(|&x| (1.0..1.5).contains(&x) || x > 3.5).collect();
    let chart = Heatmap {
        over_target: &over,
        off_rail: &[],
        ..mu_heatmap(&t, &det, &e, &density)
    };
    let marked = render("heatmap_marked", W, H, |a| heatmap::draw(a, &chart)).unwrap();
    assert!(has_text(&marked, "stated error above the target"));
    assert!(!has_text(&none, "stated error above the target"));
    let rects = |svg: &str| svg.matches("<rect").count();
    // the legend's swatch, then two strips of two rectangles
    assert_eq!(rects(&marked), rects(&none) + 1 + 4, "strips");
    let short = vec![true; 3];
    let bad = Heatmap {
        over_target: &short,
        off_rail: &[],
        ..mu_heatmap(&t, &det, &e, &density)
    };
    let err = render("heatmap_bad_marks", W, H, |a| heatmap::draw(a, &bad)).unwrap_err();
    assert!(err.contains("over_target"), "{err}");
}

/// A backend that records what is drawn: how many rectangles, paths and
/// images, every text, and the pixels of filled rectangles (as the canvas's
/// fillRect fills them, [x0, x1) × [y0, y1)) and of images blitted as they
/// are. Lines leave no pixels (the heatmap draws them alike either way).
struct Recorder {
    rects: usize,
    paths: usize,
    blits: usize,
    texts: Vec<String>,
    rgb: Vec<u8>,
}

impl Recorder {
    fn new() -> Self {
        Recorder {
            rects: 0,
            paths: 0,
            blits: 0,
            texts: Vec::new(),
            rgb: vec![0; 3 * (W * H) as usize],
        }
    }
    fn put(&mut self, (x, y): BackendCoord, rgb: [u8; 3]) {
        if (0..W as i32).contains(&x) && (0..H as i32).contains(&y) {
            let at = 3 * (y as usize * W as usize + x as usize);
            self.rgb[at..at + 3].copy_from_slice(&rgb);
        }
    }
    /// Draws with `draw` on a fresh recorder and returns it.
    fn record(draw: impl FnOnce(&DrawingArea<Recorder, plotters::coord::Shift>)) -> Recorder {
        let backend = std::rc::Rc::new(std::cell::RefCell::new(Recorder::new()));
        draw(&DrawingArea::from(&backend));
        std::rc::Rc::try_unwrap(backend).ok().unwrap().into_inner()
    }
}

#[derive(Debug)]
struct NoError;
impl std::fmt::Display for NoError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("none")
    }
}
impl std::error::Error for NoError {}

impl DrawingBackend for Recorder {
    type ErrorType = NoError;
    fn get_size(&self) -> (u32, u32) {
        (W, H)
    }
    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<NoError>> {
        Ok(())
    }
    fn present(&mut self) -> Result<(), DrawingErrorKind<NoError>> {
        Ok(())
    }
    fn draw_pixel(&mut self, at: BackendCoord, c: BackendColor) -> Result<(), DrawingErrorKind<NoError>> {
        let (r, g, b) = c.rgb;
        self.put(at, [r, g, b]);
        Ok(())
    }
    fn draw_line<S: BackendStyle>(
        &mut self,
        _: BackendCoord,
        _: BackendCoord,
        _: &S,
    ) -> Result<(), DrawingErrorKind<NoError>> {
        Ok(())
    }
    fn draw_rect<S: BackendStyle>(
        &mut self,
        a: BackendCoord,
        b: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<NoError>> {
        self.rects += 1;
        if fill {
            let (r, g, bl) = style.color().rgb;
            for y in a.1..b.1 {
                for x in a.0..b.0 {
                    self.put((x, y), [r, g, bl]);
                }
            }
        }
        Ok(())
    }
    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        _: I,
        _: &S,
    ) -> Result<(), DrawingErrorKind<NoError>> {
        self.paths += 1;
        Ok(())
    }
    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        _: &S,
        _: BackendCoord,
    ) -> Result<(), DrawingErrorKind<NoError>> {
        self.texts.push(text.to_string());
        Ok(())
    }
    fn blit_bitmap(
        &mut self,
        (x0, y0): BackendCoord,
        (w, h): (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<NoError>> {
        self.blits += 1;
        for y in 0..h as i32 {
            for x in 0..w as i32 {
                let at = 3 * (y as usize * w as usize + x as usize);
                self.put((x0 + x, y0 + y), [src[at], src[at + 1], src[at + 2]]);
            }
        }
        Ok(())
    }
}

#[test]
fn heatmap_draw_calls_are_bounded_by_pixels_not_samples() {
    // 20001 time samples × 100 bins would be two million cells.
    let t: Vec<f64> = (0..=20000).map(|i| i as f64 / 5000.0).collect();
    let det = mu_deterministic(&t);
    let e = edges(0.14, 0.36, 100);
    let density = mu_density(&t, &det, &e);
    let chart = mu_heatmap(&t, &det, &e, &density);
    let c = Recorder::record(|area| heatmap::draw(area, &chart).unwrap());
    assert!(c.rects <= (W as usize) * 100, "{} rectangles", c.rects);
    assert!(
        c.texts.iter().any(|s| s == "0 of 1,000 samples outside range"),
        "{:?}",
        c.texts
    );
}

#[test]
fn heatmap_cells_as_one_image_paint_the_same_pixels_as_rectangles() {
    let t = times();
    let det = mu_deterministic(&t);
    let e = edges(0.14, 0.36, 10);
    let density = mu_density(&t, &det, &e);
    let draw = |as_image: bool| {
        let chart = Heatmap {
            cells_as_image: as_image,
            ..mu_heatmap(&t, &det, &e, &density)
        };
        Recorder::record(|area| heatmap::draw(area, &chart).unwrap())
    };
    let (rects, image) = (draw(false), draw(true));
    assert_eq!(rects.blits, 0);
    assert_eq!(image.blits, 1);
    // the cells' hundreds of rectangles are gone: what is left is the
    // background and the colour bar's 96 steps
    assert!(rects.rects > 500, "{} rectangles", rects.rects);
    assert!(image.rects <= 100, "{} rectangles", image.rects);
    let differ = rects
        .rgb
        .chunks(3)
        .zip(image.rgb.chunks(3))
        .filter(|(a, b)| a != b)
        .count();
    assert_eq!(differ, 0, "{differ} pixels differ");
    // and the cells are there: the brightest colour covers some pixels
    let RGBColor(r, g, b) = wheelrail::charts::colormap::viridis(1.0);
    assert!(image.rgb.chunks(3).any(|p| p == [r, g, b]));
}

/// A rail-displacement-like series: the paper's three lines over a settling transient.
fn rail_displacement(t: &[f64], gain: f64) -> Vec<f64> {
    t.iter()
        .map(|&t| {
            -5.6e-7
                + 3e-6 * (-3.0 * t).exp()
                + gain * 2e-6 * (2.0 * PI * 40.0 * t).sin()
                + 1e-6 * (2.0 * PI * 100.0 / 3.0 * t + 0.3).sin()
                + 5e-7 * (2.0 * PI * 6.9 * t + 1.0).sin()
        })
        .collect()
}

#[test]
fn spectrum_draws_band_and_labels_the_peaks() {
    let t = times();
    let det = amplitude_spectrum(&t, &rail_displacement(&t, 1.0), 1.7, 4.0, Window::Hann).unwrap();
    let spectra: Vec<_> = (0..15)
        .map(|i| {
            let x = rail_displacement(&t, 0.7 + 0.04 * i as f64);
            amplitude_spectrum(&t, &x, 1.7, 4.0, Window::Hann).unwrap()
        })
        .collect();
    let stoch = band(&spectra).unwrap();
    let peaks: Vec<(f64, f64)> = find_peaks(&det, 5).iter().map(|p| (p.f, p.amplitude)).collect();
    for (name, f_max, scale, w, h) in [
        ("spectrum", Some(60.0), 1.0, W, H),
        ("spectrum_full", None, 2.0, 2 * W, 2 * H),
    ] {
        let chart = SpectrumChart {
            freq: &det.freq,
            deterministic: &det.amplitude,
            mean: Some(&stoch.mean),
            p05: Some(&stoch.p05),
            p95: Some(&stoch.p95),
            peaks: &peaks,
            label: "amplitude of z_r",
            unit: "m",
            f_max,
            style: Style { scale },
        };
        let svg = render(name, w, h, |a| spectrum::draw(a, &chart)).unwrap();
        assert!(has_text(&svg, "40.0 Hz"), "40 Hz label missing");
        assert!(has_text(&svg, "33.3 Hz"), "33.3 Hz label missing");
        assert!(has_text(&svg, "6.9 Hz"), "6.9 Hz label missing");
        assert!(svg.contains("frequency [Hz]"));
        assert!(svg.contains("amplitude of z_r [×10⁻⁶ m]"));
        assert!(svg.contains("<polygon"), "band missing");
    }
}

#[test]
fn series_draws_deterministic_mean_and_band() {
    let t = times();
    let det = rail_displacement(&t, 1.0);
    let mean = rail_displacement(&t, 0.9);
    let std: Vec<f64> = t.iter().map(|&t| 2e-7 + 3e-7 * t / 4.0).collect();
    let chart = SeriesChart {
        t: &t,
        deterministic: &det,
        mean: Some(&mean),
        std: Some(&std),
        label: "z_r",
        unit: "m",
        reference: None,
        off_rail: &[],
        style: Style::default(),
    };
    let svg = render("series", W, H, |a| series::draw(a, &chart)).unwrap();
    assert!(svg.contains("mean ± 1 std"));
    assert!(svg.contains("z_r [×10⁻⁶ m]"));
    assert!(svg.contains("<polygon"));
    let only = SeriesChart {
        mean: None,
        std: None,
        ..chart
    };
    let svg = render("series_deterministic", W, H, |a| series::draw(a, &only)).unwrap();
    assert!(!svg.contains("<polygon"));
}

/// The preview's pinned run: a grey curve with its own legend entry, its
/// values inside the y range, and a reference of another length refused.
#[test]
fn series_draws_a_grey_reference_curve() {
    let t = times();
    let det = rail_displacement(&t, 1.0);
    // the pinned run swings three times as far: the axis must make room for it
    let pinned = rail_displacement(&t, 3.0);
    let base = SeriesChart {
        t: &t,
        deterministic: &det,
        mean: None,
        std: None,
        label: "z_r",
        unit: "m",
        reference: None,
        off_rail: &[],
        style: Style::default(),
    };
    let grey = format!(
        "#{:02X}{:02X}{:02X}",
        series::REFERENCE.0,
        series::REFERENCE.1,
        series::REFERENCE.2
    );
    let without = render("series_no_reference", W, H, |a| series::draw(a, &base)).unwrap();
    assert!(!without.contains("pinned"));
    assert!(!without.to_uppercase().contains(&grey));
    let with = SeriesChart {
        reference: Some((&t, &pinned)),
        off_rail: &[],
        ..base
    };
    let svg = render("series_reference", W, H, |a| series::draw(a, &with)).unwrap();
    assert!(svg.contains("pinned"), "legend names the pinned curve");
    assert!(
        svg.to_uppercase().contains(&grey),
        "the pinned curve is drawn in grey"
    );
    assert_ne!(svg, without);
    let short = SeriesChart {
        reference: Some((&t[..10], &pinned)),
        off_rail: &[],
        ..base
    };
    assert!(series::draw(
        &SVGBackend::with_string(&mut String::new(), (W, H)).into_drawing_area(),
        &short
    )
    .is_err());
}

fn sobol_data(t: &[f64]) -> (Vec<String>, Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let names = vec![
        "mu_s".to_string(),
        "mu_d".to_string(),
        "V".to_string(),
        "E".to_string(),
    ];
    let mut first = Vec::new();
    let mut total = Vec::new();
    for (k, _) in names.iter().enumerate() {
        let f: Vec<f64> = t
            .iter()
            .map(|&t| {
                let w = [
                    0.55 * (-t).exp() + 0.1,
                    0.25 * (1.0 - (-t).exp()) + 0.05,
                    0.15,
                    0.05,
                ][k];
                (w * (1.0 + 0.1 * (2.0 * PI * 40.0 * t).sin())).clamp(0.0, 1.0)
            })
            .collect();
        total.push(f.iter().map(|v| (v * 1.15 + 0.02).min(1.0)).collect());
        first.push(f);
    }
    (names, first, total)
}

#[test]
fn sobol_draws_a_line_per_parameter_and_legend() {
    let t = times();
    let (names, first, total) = sobol_data(&t);
    let chart = SobolChart {
        t: &t,
        names: &names,
        first: &first,
        total: &total,
        style: Style::default(),
    };
    let svg = render("sobol", W, H, |a| sobol::draw(a, &chart)).unwrap();
    for n in &names {
        assert!(has_text(&svg, n), "legend {n} missing");
    }
    assert!(svg.contains("first order") && svg.contains("total"));
    assert!(svg.contains("Sobol index"));
}

/// With intervals: a band per first-order line, whiskers on the totals,
/// the times without a total index shaded, the legend saying why; bad
/// shapes refused by name.
#[test]
fn sobol_draws_intervals_and_marks_the_missing_totals() {
    let t = times();
    let (names, first, total) = sobol_data(&t);
    let chart = SobolChart {
        t: &t,
        names: &names,
        first: &first,
        total: &total,
        style: Style::default(),
    };
    let around = |rows: &[Vec<f64>], d: f64| -> Vec<Vec<f64>> {
        rows.iter()
            .map(|r| r.iter().map(|v| (v + d).clamp(0.0, 1.0)).collect())
            .collect()
    };
    let (first_lo, first_hi) = (around(&first, -0.05), around(&first, 0.05));
    let (total_lo, total_hi) = (around(&total, -0.05), around(&total, 0.05));
    let missing: Vec<bool> = (0..t.len()).map(|k| k < t.len() / 4).collect();
    let ci = sobol::SobolIntervals {
        first_lo: &first_lo,
        first_hi: &first_hi,
        total_lo: &total_lo,
        total_hi: &total_hi,
        missing_total: &missing,
        missing_note: Some("no total index: a reason"),
    };
    let plain = render("sobol", W, H, |a| sobol::draw(a, &chart)).unwrap();
    let svg = render("sobol", W, H, |a| sobol::draw_with(a, &chart, &ci)).unwrap();
    assert!(svg.contains("95 % interval") && svg.contains("no total index: a reason"));
    assert!(svg.matches("<polygon").count() >= plain.matches("<polygon").count() + names.len());
    let short = sobol::SobolIntervals {
        first_lo: &first_lo[..1],
        ..ci
    };
    let e = render("sobol", W, H, |a| sobol::draw_with(a, &chart, &short)).unwrap_err();
    assert!(e.contains("first_lo"), "{e}");
}

#[test]
fn loo_draws_threshold_and_shading() {
    let t = times();
    let loo: Vec<f64> = t
        .iter()
        .map(|&t| {
            if t == 0.0 {
                0.0
            } else {
                2e-4 * (1.0 + 30.0 * (-((t - 0.4) / 0.1).powi(2)).exp())
                    * (1.0 + 0.5 * (2.0 * PI * 3.0 * t).sin())
            }
        })
        .collect();
    let chart = LooChart {
        t: &t,
        loo: &loo,
        threshold: 1e-3,
        style: Style::default(),
    };
    let svg = render("loo", W, H, |a| loo::draw(a, &chart)).unwrap();
    assert!(svg.contains("threshold 0.001"));
    assert!(svg.contains("10⁻³"), "decade labels missing");
}

type DrawFn<'a> = dyn Fn(&DrawingArea<SVGBackend, plotters::coord::Shift>) -> Result<(), String> + 'a;

#[test]
fn degenerate_inputs_do_not_panic() {
    let empty: [f64; 0] = [];
    let no_rows: [Vec<f64>; 0] = [];
    let one = [1.0];
    let flat = vec![0.3; 50];
    let t: Vec<f64> = (0..50).map(|i| i as f64 * 0.01).collect();
    let zeros = vec![0.0; 50];
    let draw = |name: &str, f: &DrawFn| render(name, 400, 240, f);

    // Heatmap: no data, one time, one bin, all zero density.
    let hm = Heatmap {
        t: &empty,
        edges: &empty,
        density: &no_rows,
        deterministic: None,
        clipped: 0,
        samples: 0,
        label: "μ",
        unit: "",
        style: Style::default(),
        cells_as_image: false,
        over_target: &[],
        off_rail: &[],
    };
    assert!(draw("d_hm_empty", &|a| heatmap::draw(a, &hm))
        .unwrap()
        .contains("No probability data"));
    let e = [0.0, 1.0];
    let rows = vec![vec![0.0]];
    let hm1 = Heatmap {
        t: &one,
        edges: &e,
        density: &rows,
        deterministic: Some(&one),
        ..hm
    };
    draw("d_hm_one", &|a| heatmap::draw(a, &hm1)).unwrap();
    let bad_rows = vec![vec![0.5, 0.5]];
    assert!(draw("d_hm_bad", &|a| heatmap::draw(
        a,
        &Heatmap {
            density: &bad_rows,
            ..hm1
        }
    ))
    .is_err());
    let bad_edges = [1.0, 1.0];
    assert!(draw("d_hm_edges", &|a| heatmap::draw(
        a,
        &Heatmap {
            edges: &bad_edges,
            ..hm1
        }
    ))
    .is_err());

    // Spectrum: empty, constant zero, f_max below the grid, NaN.
    let sp = SpectrumChart {
        freq: &empty,
        deterministic: &empty,
        mean: None,
        p05: None,
        p95: None,
        peaks: &[],
        label: "amplitude",
        unit: "m",
        f_max: None,
        style: Style { scale: f64::NAN },
    };
    draw("d_sp_empty", &|a| spectrum::draw(a, &sp)).unwrap();
    let sp0 = SpectrumChart {
        freq: &t,
        deterministic: &zeros,
        peaks: &[(0.2, 0.0), (f64::NAN, 1.0)],
        ..sp
    };
    draw("d_sp_zero", &|a| spectrum::draw(a, &sp0)).unwrap();
    draw("d_sp_fmax", &|a| {
        spectrum::draw(
            a,
            &SpectrumChart {
                f_max: Some(-1.0),
                ..sp0
            },
        )
    })
    .unwrap();
    let nan = [f64::NAN; 50];
    assert!(draw("d_sp_nan", &|a| spectrum::draw(
        a,
        &SpectrumChart {
            deterministic: &nan,
            ..sp0
        }
    ))
    .is_err());
    assert!(draw("d_sp_len", &|a| spectrum::draw(
        a,
        &SpectrumChart {
            mean: Some(&one),
            ..sp0
        }
    ))
    .is_err());

    // Series: empty, one sample, flat.
    let se = SeriesChart {
        t: &empty,
        deterministic: &empty,
        mean: None,
        std: None,
        label: "z",
        unit: "m",
        reference: None,
        off_rail: &[],
        style: Style::default(),
    };
    draw("d_se_empty", &|a| series::draw(a, &se)).unwrap();
    draw("d_se_one", &|a| {
        series::draw(
            a,
            &SeriesChart {
                t: &one,
                deterministic: &one,
                ..se
            },
        )
    })
    .unwrap();
    draw("d_se_flat", &|a| {
        series::draw(
            a,
            &SeriesChart {
                t: &t,
                deterministic: &flat,
                std: Some(&zeros),
                ..se
            },
        )
    })
    .unwrap();

    // Sobol: no parameters, all-zero indices, mismatched names.
    let no_names: [String; 0] = [];
    let so = SobolChart {
        t: &t,
        names: &no_names,
        first: &no_rows,
        total: &no_rows,
        style: Style::default(),
    };
    draw("d_so_empty", &|a| sobol::draw(a, &so)).unwrap();
    let names = vec!["a".to_string()];
    let z = vec![zeros.clone()];
    draw("d_so_zero", &|a| {
        sobol::draw(
            a,
            &SobolChart {
                names: &names,
                first: &z,
                total: &z,
                ..so
            },
        )
    })
    .unwrap();
    assert!(draw("d_so_bad", &|a| sobol::draw(
        a,
        &SobolChart {
            names: &names,
            first: &z,
            total: &no_rows,
            ..so
        }
    ))
    .is_err());

    // LOO: empty, all zero, bad threshold.
    let lo = LooChart {
        t: &empty,
        loo: &empty,
        threshold: 1e-2,
        style: Style::default(),
    };
    draw("d_lo_empty", &|a| loo::draw(a, &lo)).unwrap();
    draw("d_lo_zero", &|a| {
        loo::draw(
            a,
            &LooChart {
                t: &t,
                loo: &zeros,
                ..lo
            },
        )
    })
    .unwrap();
    assert!(draw("d_lo_thr", &|a| loo::draw(
        a,
        &LooChart {
            t: &t,
            loo: &zeros,
            threshold: 0.0,
            ..lo
        }
    ))
    .is_err());

    // A drawing area too small for anything still returns.
    let tiny = render("d_tiny", 20, 10, |a| heatmap::draw(a, &hm1));
    let _ = tiny;
}

/// The stretches off the rail or nearly: a grey shade with its legend entry
/// on the time series, a white veil with the same entry on the heatmap;
/// an interval that ends before it starts is refused by name.
#[test]
fn off_rail_stretches_are_shaded_with_a_legend_entry() {
    let t = times();
    let det = rail_displacement(&t, 1.0);
    let off = [[0.5, 0.9], [3.5, 9.0]];
    let chart = SeriesChart {
        t: &t,
        deterministic: &det,
        mean: None,
        std: None,
        label: "z_r",
        unit: "m",
        reference: None,
        off_rail: &off,
        style: Style::default(),
    };
    let svg = render("series_off_rail", W, H, |a| series::draw(a, &chart)).unwrap();
    assert!(
        svg.contains(&wheelrail::charts::style::OFF_RAIL_LABEL.replace('<', "&lt;")),
        "legend entry missing"
    );
    let grey = svg.matches("fill=\"#BDBDBD\"").count();
    // Two shaded stretches and the legend's swatch.
    assert!(grey >= 3, "{grey} grey rectangles");
    let none = SeriesChart {
        off_rail: &[],
        ..chart
    };
    let svg = render("series_on_rail", W, H, |a| series::draw(a, &none)).unwrap();
    assert!(!svg.contains(&wheelrail::charts::style::OFF_RAIL_LABEL.replace('<', "&lt;")));
    let bad = SeriesChart {
        off_rail: &[[1.0, 0.5]],
        ..chart
    };
    let err = render("series_bad_off_rail", W, H, |a| series::draw(a, &bad)).unwrap_err();
    assert!(err.contains("off_rail"), "{err}");

    let e = edges(0.0, 0.5, 20);
    let density: Vec<Vec<f64>> = t.iter().map(|_| vec![0.05; 20]).collect();
    let mu: Vec<f64> = t.iter().map(|_| 0.2).collect();
    let heatmap = Heatmap {
        off_rail: &off,
        ..mu_heatmap(&t, &mu, &e, &density)
    };
    let svg = render("heatmap_off_rail", W, H, |a| heatmap::draw(a, &heatmap)).unwrap();
    assert!(
        svg.contains(&wheelrail::charts::style::OFF_RAIL_LABEL.replace('<', "&lt;")),
        "legend entry missing"
    );
}
