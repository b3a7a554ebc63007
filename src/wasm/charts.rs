//! The chart data the page's charts draw lives engine-side
//! (`crate::study::chart_data`), where the CLI's `wheelrail plot` draws the
//! same charts as SVG; the boundary uses it under its old path.

pub use crate::study::chart_data::{ChartData, ChartMeta, McChart, McMeta};
