//! Charts drawn with plotters on any backend (canvas in the page, bitmap/SVG natively).
