//! Charts drawn with plotters on any backend: the page's `<canvas>` elements
//! (plotters-canvas) and, natively, SVG for tests and previews.
//!
//! Each chart is a `draw(area, &data) -> Result<(), String>` generic over the
//! backend, taking plain borrowed slices (no dependency on `model` or `uq`).
//! All sizes go through [`Style::scale`], so a canvas sized by
//! `devicePixelRatio` gets text of the same CSS size, drawn crisp.
//!
//! Text: on wasm plotters asks the browser to measure and draw it; natively,
//! with no `ttf` feature, it only estimates text sizes, so text can be drawn
//! only by backends that render it themselves (SVG, canvas). A
//! `BitMapBackend` would panic on the first label.

pub mod colormap;
pub mod heatmap;
pub mod loo;
pub mod series;
pub mod sobol;
pub mod spectrum;
pub mod style;

pub use heatmap::Heatmap;
pub use loo::LooChart;
pub use series::SeriesChart;
pub use sobol::SobolChart;
pub use spectrum::SpectrumChart;

pub use style::Style;
