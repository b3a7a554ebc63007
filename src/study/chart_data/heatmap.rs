//! The heatmap's numbers alone: what the page's first picture needs. `make
//! dist` computes the default view's study with the page's own wasm and
//! writes this part of its chart data into the site; the page draws it as
//! soon as its engine is up, then compares the study it computes with it
//! bit for bit (docs/page-speed.md, "The first picture at build time").
//!
//! Packed like [`ChartData::pack`] (each vector as its length, then its
//! values), but only t, the deterministic run, the bin edges, the density
//! rows and the stated errors: a fifth of the whole chart data gzipped.

use super::{bad, ChartData, ChartMeta, Reader, Writer};
use crate::error::Result;

impl ChartData {
    /// Only what [`ChartData::draw_heatmap`] reads; every other field empty.
    pub fn heatmap_only(&self) -> ChartData {
        let m = &self.meta;
        ChartData {
            meta: ChartMeta {
                label: m.label.clone(),
                unit: m.unit.clone(),
                clipped: m.clipped,
                samples: m.samples,
                names: Vec::new(),
                fft_label: String::new(),
                fft_unit: String::new(),
                peaks: Vec::new(),
                fft_stochastic: false,
                target_error: m.target_error,
                runs: None,
                off_rail: m.off_rail.clone(),
                sobol_note: None,
                sobol_sources: Vec::new(),
            },
            t: self.t.clone(),
            deterministic: self.deterministic.clone(),
            edges: self.edges.clone(),
            density: self.density.clone(),
            pdf_error: self.pdf_error.clone(),
            ..ChartData::empty(self.meta.clone())
        }
    }

    /// The heatmap's part, `(meta JSON, numbers)`: equal for two studies
    /// exactly when their heatmaps draw from the same bits.
    pub fn pack_heatmap(&self) -> (String, Vec<f64>) {
        let h = self.heatmap_only();
        let mut w = Writer(Vec::with_capacity(
            3 * h.t.len() + h.density.iter().map(|r| r.len() + 1).sum::<usize>() + 8,
        ));
        w.vec(&h.t);
        w.vec(&h.deterministic);
        w.vec(&h.edges);
        w.rows(&h.density);
        w.vec(&h.pdf_error);
        (serde_json::to_string(&h.meta).unwrap_or_default(), w.0)
    }

    /// A [`ChartData::pack_heatmap`] read back: only its heatmap draws.
    pub fn unpack_heatmap(meta: &str, data: &[f64]) -> Result<ChartData> {
        let meta: ChartMeta = serde_json::from_str(meta).map_err(|e| bad(&e.to_string()))?;
        let mut r = Reader { data, at: 0 };
        let c = ChartData {
            t: r.vec()?,
            deterministic: r.vec()?,
            edges: r.vec()?,
            density: r.rows()?,
            pdf_error: r.vec()?,
            ..ChartData::empty(meta)
        };
        r.end()?;
        let (n, bins) = (c.t.len(), c.edges.len().saturating_sub(1));
        if c.deterministic.len() != n
            || c.density.len() != n
            || c.density.iter().any(|row| row.len() != bins)
            || !(c.pdf_error.is_empty() || c.pdf_error.len() == n)
        {
            return Err(bad("inconsistent lengths"));
        }
        Ok(c)
    }

    fn empty(meta: ChartMeta) -> ChartData {
        ChartData {
            meta,
            t: Vec::new(),
            deterministic: Vec::new(),
            mean: Vec::new(),
            std: Vec::new(),
            loo: Vec::new(),
            edges: Vec::new(),
            density: Vec::new(),
            first: Vec::new(),
            total: Vec::new(),
            freq: Vec::new(),
            amplitude: Vec::new(),
            fft_mean: Vec::new(),
            fft_p05: Vec::new(),
            fft_p95: Vec::new(),
            pdf_error: Vec::new(),
            first_lo: Vec::new(),
            first_hi: Vec::new(),
            total_lo: Vec::new(),
            total_hi: Vec::new(),
            total_missing: Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::prelude::*;

    /// A small study's chart data by hand: three times, two bins, one input.
    fn small() -> ChartData {
        let mut c = ChartData::empty(ChartMeta {
            label: "μ_total".into(),
            unit: String::new(),
            clipped: 3,
            samples: 30,
            names: vec!["marr".into()],
            fft_label: "z_r".into(),
            fft_unit: "m".into(),
            peaks: vec![(33.3, 1e-5)],
            fft_stochastic: false,
            target_error: None,
            runs: None,
            off_rail: vec![[0.0, 0.5]],
            sobol_note: None,
            sobol_sources: Vec::new(),
        });
        c.t = vec![0.0, 0.5, 1.0];
        c.deterministic = vec![0.2, 0.25, 0.3];
        c.mean = vec![0.21, 0.26, 0.31];
        c.std = vec![0.01, 0.02, 0.03];
        c.loo = vec![1e-3, 2e-3, 3e-3];
        c.edges = vec![0.1, 0.25, 0.4];
        c.density = vec![vec![0.7, 0.3], vec![0.5, 0.5], vec![0.1, 0.9]];
        c.first = vec![vec![1.0, 1.0, 1.0]];
        c.total = vec![vec![1.0, 1.0, 1.0]];
        c.freq = vec![0.0, 1.0];
        c.amplitude = vec![0.0, 1e-5];
        c
    }

    fn heatmap_svg(c: &ChartData) -> String {
        let mut s = String::new();
        {
            let area = SVGBackend::with_string(&mut s, (640, 280)).into_drawing_area();
            c.draw_heatmap_cells(&area, 1.0, false).expect("draws");
        }
        s
    }

    #[test]
    fn the_heatmaps_part_packs_back_and_draws_the_same_heatmap() {
        let full = small();
        let (meta, data) = full.pack_heatmap();
        let back = ChartData::unpack_heatmap(&meta, &data).expect("unpacks");
        assert_eq!(back, full.heatmap_only());
        assert_eq!(back.pack_heatmap(), (meta, data), "pack ∘ unpack is the identity");
        assert_eq!(heatmap_svg(&back), heatmap_svg(&full));
    }

    #[test]
    fn another_bit_anywhere_in_the_heatmap_changes_its_part() {
        let full = small();
        let mut other = full.clone();
        other.density[1][0] = f64::from_bits(other.density[1][0].to_bits() + 1);
        assert_ne!(other.pack_heatmap(), full.pack_heatmap());
        // what the heatmap does not draw does not count
        other = full.clone();
        other.mean[0] += 1.0;
        assert_eq!(other.pack_heatmap(), full.pack_heatmap());
    }

    #[test]
    fn a_heatmap_of_inconsistent_lengths_is_refused() {
        let (meta, data) = small().pack_heatmap();
        let mut short_row = data.clone();
        // the first density row's length (after t, deterministic and edges, then the row count)
        short_row[1 + 3 + 1 + 3 + 1 + 3 + 1] = 1.0;
        for d in [
            short_row,
            data[..data.len() - 1].to_vec(),
            [data.as_slice(), &[0.0]].concat(),
        ] {
            let e = ChartData::unpack_heatmap(&meta, &d).unwrap_err().to_string();
            assert!(e.starts_with("charts: not chart data"), "{e}");
        }
    }
}
