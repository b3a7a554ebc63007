//! The reports as CSV tables for spreadsheets and pandas: one function per
//! table, called by the CLI (`--format csv`, `--pdf-csv`) and by the page's
//! downloads (`Study.statsCsv`, `Study.heatmapCsv`), so both write the same
//! columns from the same code. Each table is written row by row into a
//! writer (`write_…`, the CLI's file) or, for the page, into a `String`.
//!
//! Written by hand rather than with a CSV crate: every cell is a number or
//! an id (ids and the adaptive table's estimator names have no commas,
//! quotes or line breaks), so there is nothing to quote. Numbers are printed as the shortest text that reads back as the
//! same double (Rust's `{:?}`, exponent form for very small and large
//! values), so a table holds exactly the report's values; a non-finite value
//! is an empty cell, as JSON's `null` is.

use super::adaptive::AdaptiveReport;
use super::analysis::{PceReport, PdfReport, Quantiles};
use super::monte_carlo::McReport;
use super::spectrum::FftReport;
use std::collections::BTreeMap;
use std::io::{self, Write};

/// A column's cells: numbers, or ids (no commas, quotes or line breaks).
enum Cells<'a> {
    Numbers(&'a [f64]),
    Ids(&'a [&'a str]),
}

impl Cells<'_> {
    fn len(&self) -> usize {
        match self {
            Cells::Numbers(v) => v.len(),
            Cells::Ids(v) => v.len(),
        }
    }

    fn write(&self, w: &mut dyn Write, k: usize) -> io::Result<()> {
        match self {
            Cells::Numbers(v) => v.get(k).map_or(Ok(()), |&x| write_number(w, x)),
            Cells::Ids(v) => v.get(k).map_or(Ok(()), |s| w.write_all(s.as_bytes())),
        }
    }
}

/// Named columns of equal length, written as CSV.
struct Table<'a> {
    columns: Vec<(String, Cells<'a>)>,
}

impl<'a> Table<'a> {
    fn new() -> Self {
        Table { columns: Vec::new() }
    }

    fn column(mut self, name: impl Into<String>, values: &'a [f64]) -> Self {
        self.columns.push((name.into(), Cells::Numbers(values)));
        self
    }

    fn ids(mut self, name: impl Into<String>, values: &'a [&'a str]) -> Self {
        self.columns.push((name.into(), Cells::Ids(values)));
        self
    }

    /// `mean, std, p05, p50, p95`: the statistics every table of a study has.
    fn moments(self, mean: &'a [f64], std: &'a [f64], q: &'a Quantiles) -> Self {
        self.column("mean", mean)
            .column("std", std)
            .column("p05", &q.p05)
            .column("p50", &q.p50)
            .column("p95", &q.p95)
    }

    /// One column per parameter, named `prefix:id`, in the report's (sorted) order.
    fn per_parameter(
        mut self,
        prefix: &str,
        by_id: impl IntoIterator<Item = (&'a String, &'a Vec<f64>)>,
    ) -> Self {
        for (id, values) in by_id {
            self.columns
                .push((format!("{prefix}:{id}"), Cells::Numbers(values)));
        }
        self
    }

    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        let rows = self.columns.iter().map(|(_, v)| v.len()).max().unwrap_or(0);
        let names: Vec<&str> = self.columns.iter().map(|(n, _)| n.as_str()).collect();
        writeln!(w, "{}", names.join(","))?;
        for k in 0..rows {
            for (j, (_, values)) in self.columns.iter().enumerate() {
                if j > 0 {
                    w.write_all(b",")?;
                }
                values.write(w, k)?;
            }
            w.write_all(b"\n")?;
        }
        Ok(())
    }

    #[cfg(test)]
    fn csv(&self) -> String {
        to_string(|w| self.write_csv(w))
    }
}

/// What a table writer writes, as text (the page's downloads).
fn to_string(write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> String {
    let mut bytes = Vec::new();
    write(&mut bytes).expect("writing to memory cannot fail");
    String::from_utf8(bytes).expect("tables are ASCII")
}

/// The shortest text that parses back to `x`; nothing for NaN or ±∞.
fn write_number(w: &mut dyn Write, x: f64) -> io::Result<()> {
    if x.is_finite() {
        write!(w, "{x:?}")?;
    }
    Ok(())
}

/// The PCE statistics over time: `t, deterministic, mean, std, p05, p50,
/// p95, loo_error`, then `sobol_first:ID` and `sobol_total:ID` per
/// uncertain parameter.
pub fn pce_stats_csv(r: &PceReport) -> String {
    to_string(|w| write_pce_stats_csv(r, w))
}

/// [`pce_stats_csv`] written into `w`.
pub fn write_pce_stats_csv(r: &PceReport, w: &mut dyn Write) -> io::Result<()> {
    Table::new()
        .column("t", &r.t)
        .column("deterministic", &r.deterministic)
        .moments(&r.mean, &r.std, &r.quantiles)
        .column("loo_error", &r.loo_error)
        .per_parameter("sobol_first", &r.sobol_first)
        .per_parameter("sobol_total", &r.sobol_total)
        .write_csv(w)
}

/// The adaptive study's statistics over time: the columns of
/// [`pce_stats_csv`] with `pdf_error` after the quantiles, then
/// `sobol_first_lo:ID` and `sobol_first_hi:ID`, the interval of a
/// first-order index estimated from direct runs, then `sobol_total_lo:ID`
/// and `sobol_total_hi:ID` (`sobol_total_ci`), and `sobol_source` (the
/// estimator's name) and `sobol_q2` per time; a value that is not
/// available at a time is an empty cell, as it is `null` in the JSON.
/// (`sobol_note`, free text, is in the JSON only.)
pub fn adaptive_stats_csv(r: &AdaptiveReport) -> String {
    to_string(|w| write_adaptive_stats_csv(r, w))
}

/// [`adaptive_stats_csv`] written into `w`.
pub fn write_adaptive_stats_csv(r: &AdaptiveReport, w: &mut dyn Write) -> io::Result<()> {
    let nulls_empty = |by_id: &BTreeMap<String, Vec<Option<f64>>>| -> BTreeMap<String, Vec<f64>> {
        by_id
            .iter()
            .map(|(id, v)| (id.clone(), v.iter().map(|x| x.unwrap_or(f64::NAN)).collect()))
            .collect()
    };
    let (first, total) = (nulls_empty(&r.sobol_first), nulls_empty(&r.sobol_total));
    let end =
        |by_id: &BTreeMap<String, Vec<Option<[f64; 2]>>>, e: usize| -> BTreeMap<String, Vec<Option<f64>>> {
            by_id
                .iter()
                .map(|(id, v)| (id.clone(), v.iter().map(|x| x.map(|i| i[e])).collect()))
                .collect()
        };
    let ends = |by_id| (nulls_empty(&end(by_id, 0)), nulls_empty(&end(by_id, 1)));
    let (lo, hi) = ends(&r.sobol_first_interval);
    let (total_lo, total_hi) = ends(&r.sobol_total_ci);
    let q2: Vec<f64> = r.sobol_q2.iter().map(|x| x.unwrap_or(f64::NAN)).collect();
    Table::new()
        .column("t", &r.t)
        .column("deterministic", &r.deterministic)
        .moments(&r.mean, &r.std, &r.quantiles)
        .column("pdf_error", &r.pdf_error)
        .column("loo_error", &r.loo_error)
        .per_parameter("sobol_first", &first)
        .per_parameter("sobol_total", &total)
        .per_parameter("sobol_first_lo", &lo)
        .per_parameter("sobol_first_hi", &hi)
        .per_parameter("sobol_total_lo", &total_lo)
        .per_parameter("sobol_total_hi", &total_hi)
        .ids("sobol_source", &r.sobol_source)
        .column("sobol_q2", &q2)
        .write_csv(w)
}

/// The Monte Carlo statistics over time: `t, mean, std, p05, p50, p95`,
/// then the surrogate's `pce_mean, pce_std` and the distances to it per
/// time `wasserstein, ks, rmse`.
pub fn mc_stats_csv(r: &McReport) -> String {
    to_string(|w| write_mc_stats_csv(r, w))
}

/// [`mc_stats_csv`] written into `w`.
pub fn write_mc_stats_csv(r: &McReport, w: &mut dyn Write) -> io::Result<()> {
    let c = &r.comparison;
    Table::new()
        .column("t", &r.t)
        .moments(&r.mean, &r.std, &r.quantiles)
        .column("pce_mean", &c.pce_mean)
        .column("pce_std", &c.pce_std)
        .column("wasserstein", &c.wasserstein)
        .column("ks", &c.ks)
        .column("rmse", &c.rmse)
        .write_csv(w)
}

/// The spectrum: `freq, amplitude`, and with uncertain inputs the band of
/// the collocation spectra `mean, p05, p95`.
pub fn fft_csv(r: &FftReport) -> String {
    to_string(|w| write_fft_csv(r, w))
}

/// [`fft_csv`] written into `w`.
pub fn write_fft_csv(r: &FftReport, w: &mut dyn Write) -> io::Result<()> {
    let table = Table::new()
        .column("freq", &r.freq)
        .column("amplitude", &r.amplitude);
    match &r.stochastic {
        None => table,
        Some(s) => table
            .column("mean", &s.mean)
            .column("p05", &s.p05)
            .column("p95", &s.p95),
    }
    .write_csv(w)
}

/// The PDF over time as a long table `t, bin_lo, bin_hi, density`: one row
/// per sample time and bin, times in order, bins from low to high.
pub fn heatmap_csv(t: &[f64], pdf: &PdfReport) -> String {
    to_string(|w| write_heatmap_csv(t, pdf, w))
}

/// [`heatmap_csv`] written into `w`.
pub fn write_heatmap_csv(t: &[f64], pdf: &PdfReport, w: &mut dyn Write) -> io::Result<()> {
    w.write_all(b"t,bin_lo,bin_hi,density\n")?;
    for (&tk, row) in t.iter().zip(&pdf.density) {
        for (b, &density) in row.iter().enumerate() {
            for (j, x) in [tk, pdf.edges[b], pdf.edges[b + 1], density]
                .into_iter()
                .enumerate()
            {
                if j > 0 {
                    w.write_all(b",")?;
                }
                write_number(w, x)?;
            }
            w.write_all(b"\n")?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pdf() -> PdfReport {
        PdfReport {
            edges: vec![0.0, 0.5, 1.0],
            density: vec![vec![0.25, 0.75], vec![1.0, 0.0]],
            clipped: 0,
            samples: 4,
        }
    }

    #[test]
    fn the_heatmap_is_one_row_per_time_and_bin() {
        let csv = heatmap_csv(&[0.0, 0.1], &pdf());
        assert_eq!(
            csv,
            "t,bin_lo,bin_hi,density\n0.0,0.0,0.5,0.25\n0.0,0.5,1.0,0.75\n0.1,0.0,0.5,1.0\n0.1,0.5,1.0,0.0\n"
        );
    }

    #[test]
    fn numbers_read_back_exactly_and_non_finite_cells_are_empty() {
        let values = [0.1 + 0.2, 1e-300, 6.02e23, -3.5, f64::NAN];
        let csv = Table::new().column("x", &values).csv();
        let cells: Vec<&str> = csv.lines().skip(1).collect();
        assert_eq!(cells.len(), values.len());
        for (cell, &x) in cells.iter().zip(&values[..4]) {
            assert_eq!(cell.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{cell}");
        }
        assert_eq!(cells[4], "");
        assert_eq!(cells[1], "1e-300", "exponent form, not 300 zeros");
    }

    #[test]
    fn the_fft_table_adds_the_band_only_when_there_is_one() {
        let mut r = FftReport {
            series: "z_r".into(),
            unit: "m".into(),
            t0: 0.0,
            t1: 1.0,
            window: "hann".into(),
            freq: vec![0.0, 1.0],
            amplitude: vec![2.0, 3.0],
            peaks: Vec::new(),
            stochastic: None,
        };
        assert_eq!(fft_csv(&r), "freq,amplitude\n0.0,2.0\n1.0,3.0\n");
        r.stochastic = Some(super::super::spectrum::StochasticSpectrum {
            mean: vec![1.0, 2.0],
            p05: vec![0.5, 1.5],
            p95: vec![1.5, 2.5],
        });
        assert_eq!(fft_csv(&r).lines().next().unwrap(), "freq,amplitude,mean,p05,p95");
    }
}
