//! Text alternatives of the charts: what each shows and its key numbers,
//! written from the same [`ChartData`] the chart is drawn from, so the two
//! cannot disagree. The page puts them behind each canvas
//! (`aria-describedby`), `wheelrail plot` into the SVG's `<desc>`.

use serde::Serialize;

use super::chart_data::ChartData;

/// One sentence or a few per chart, keyed like the page's canvases.
#[derive(Serialize, Clone, Debug, PartialEq)]
pub struct ChartTexts {
    #[serde(rename = "pdf-heatmap")]
    pub heatmap: String,
    #[serde(rename = "time-series")]
    pub series: String,
    #[serde(rename = "fft-plot")]
    pub fft: String,
    #[serde(rename = "sobol-plot")]
    pub sobol: String,
    #[serde(rename = "loo-plot")]
    pub loo: String,
}

/// Four significant digits, exponent form for very small or large values.
fn num(x: f64) -> String {
    if !x.is_finite() {
        return "–".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{x:.3e}");
    }
    let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

fn unit_suffix(unit: &str) -> String {
    match unit.trim() {
        "" | "-" => String::new(),
        u => format!(" {u}"),
    }
}

/// The largest finite value and its index.
fn arg_max(v: &[f64]) -> Option<(usize, f64)> {
    v.iter()
        .copied()
        .enumerate()
        .filter(|(_, x)| x.is_finite())
        .fold(None, |best, (i, x)| match best {
            Some((_, b)) if b >= x => best,
            _ => Some((i, x)),
        })
}

fn mean(v: &[f64]) -> f64 {
    let finite: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if finite.is_empty() {
        f64::NAN
    } else {
        finite.iter().sum::<f64>() / finite.len() as f64
    }
}

impl ChartData {
    /// The text alternative of every chart; `loo_threshold` is the LOO
    /// chart's warning line.
    pub fn describe(&self, loo_threshold: f64) -> ChartTexts {
        ChartTexts {
            heatmap: self.heatmap_text(),
            series: self.series_text(),
            fft: self.fft_text(),
            sobol: self.sobol_text(),
            loo: self.loo_text(loo_threshold),
        }
    }

    fn span(&self) -> String {
        match (self.t.first(), self.t.last()) {
            (Some(a), Some(b)) => format!("{}–{} s", num(*a), num(*b)),
            _ => "no time samples".into(),
        }
    }

    fn last_stats(&self) -> String {
        let u = unit_suffix(&self.meta.unit);
        match (self.t.last(), self.mean.last(), self.std.last()) {
            (Some(t), Some(m), Some(s)) => {
                format!(
                    "At t = {} s the mean is {}{u} and the standard deviation {}{u}.",
                    num(*t),
                    num(*m),
                    num(*s)
                )
            }
            _ => String::new(),
        }
    }

    fn heatmap_text(&self) -> String {
        let (label, u) = (&self.meta.label, unit_suffix(&self.meta.unit));
        let bins = self.edges.len().saturating_sub(1);
        let range = match (self.edges.first(), self.edges.last()) {
            (Some(lo), Some(hi)) => format!("{bins} bins from {} to {}{u}", num(*lo), num(*hi)),
            _ => "no bins".into(),
        };
        let mut s = format!(
            "Probability of each value of {label} at each time over {}, {range}; the line is the deterministic run. {}",
            self.span(),
            self.last_stats()
        );
        if let Some((b, p)) = self.density.last().and_then(|row| arg_max(row)) {
            if b + 1 < self.edges.len() {
                s += &format!(
                    " The most probable bin at the end is {} to {}{u} ({} %).",
                    num(self.edges[b]),
                    num(self.edges[b + 1]),
                    num(100.0 * p)
                );
            }
        }
        if let Some(target) = self.meta.target_error {
            let over = self.over_target().iter().filter(|&&o| o).count();
            let worst = self.pdf_error.iter().copied().fold(0.0, f64::max);
            s += &format!(
                " Adaptive study: the largest stated error is {}; {over} of {} times exceed the target {} (marked along the top).",
                num(worst),
                self.t.len(),
                num(target)
            );
        }
        if self.meta.clipped > 0 {
            s += &format!(
                " {} of {} samples lie outside the range.",
                self.meta.clipped, self.meta.samples
            );
        }
        s += &self.off_rail_text("the nominal run is", "paled");
        s
    }

    /// The shaded stretches where the wheel is off the rail or nearly,
    /// in words (empty without any): μ there is not a friction level.
    fn off_rail_text(&self, who: &str, how: &str) -> String {
        let off = &self.meta.off_rail;
        if off.is_empty() {
            return String::new();
        }
        let list: Vec<String> = off
            .iter()
            .take(4)
            .map(|[a, b]| format!("{}–{} s", num(*a), num(*b)))
            .collect();
        let more = if off.len() > 4 {
            format!(" and {} more", off.len() - 4)
        } else {
            String::new()
        };
        format!(
            " {} time span{} where {who} off the rail or nearly (normal force under 5 % of the static one) {} {how}: {}{more}; values there, μ above all, are not friction levels.",
            off.len(),
            if off.len() == 1 { "" } else { "s" },
            if off.len() == 1 { "is" } else { "are" },
            list.join(", ")
        )
    }

    fn series_text(&self) -> String {
        let (label, u) = (&self.meta.label, unit_suffix(&self.meta.unit));
        let lo = self
            .deterministic
            .iter()
            .copied()
            .filter(|x| x.is_finite())
            .fold(f64::INFINITY, f64::min);
        let hi = self
            .deterministic
            .iter()
            .copied()
            .filter(|x| x.is_finite())
            .fold(f64::NEG_INFINITY, f64::max);
        let det_last = self.deterministic.last().map_or("–".into(), |d| num(*d));
        format!(
            "{label} over {}: the deterministic run, the stochastic mean and a band of one standard deviation. The deterministic run goes from {} to {}{u} and ends at {det_last}{u}. {}{}",
            self.span(),
            num(lo),
            num(hi),
            self.last_stats(),
            self.off_rail_text("the wheel is", "shaded grey")
        )
    }

    fn fft_text(&self) -> String {
        let u = unit_suffix(&self.meta.fft_unit);
        let what = if self.meta.fft_stochastic {
            "deterministic, and the stochastic mean with its 5–95 % band"
        } else {
            "deterministic"
        };
        let peaks = if self.meta.peaks.is_empty() {
            "no peaks found".to_string()
        } else {
            let list: Vec<String> = self
                .meta
                .peaks
                .iter()
                .map(|(f, a)| format!("{} Hz ({}{u})", num(*f), num(*a)))
                .collect();
            format!("peaks at {}", list.join(", "))
        };
        format!("Amplitude spectrum of {}, {what}; {peaks}.", self.meta.fft_label)
    }

    fn sobol_text(&self) -> String {
        let names = &self.meta.names;
        if names.is_empty() {
            return "Sobol indices: no uncertain parameter.".into();
        }
        let averages: Vec<String> = names
            .iter()
            .zip(&self.first)
            .zip(&self.total)
            .map(|((n, f), t)| format!("{n} {} (total {})", num(mean(f)), num(mean(t))))
            .collect();
        let largest = names
            .iter()
            .zip(&self.first)
            .filter_map(|(n, f)| arg_max(f).map(|(k, v)| (n, k, v)))
            .fold(None, |best: Option<(&String, usize, f64)>, c| match best {
                Some(b) if b.2 >= c.2 => Some(b),
                _ => Some(c),
            });
        let mut s = format!(
            "First-order and total Sobol indices over time of {}. Averaged over time, first-order: {}.",
            names.join(", "),
            averages.join("; ")
        );
        if let Some((n, k, v)) = largest {
            s += &format!(
                " The largest first-order index is {n}'s, {} at t = {} s.",
                num(v),
                self.t.get(k).map_or("–".into(), |t| num(*t))
            );
        }
        if !self.meta.sobol_sources.is_empty() {
            let from: Vec<String> = self
                .meta
                .sobol_sources
                .iter()
                .map(|(k, n)| format!("{} at {n} of the {} times", source_words(k), self.t.len()))
                .collect();
            s += &format!(" The indices come from {}.", from.join(", "));
        }
        if !self.first_lo.is_empty() {
            s += " Bands and whiskers: 95 % intervals.";
        }
        let missing = self.total_missing.iter().filter(|&&m| m > 0.0).count();
        if missing > 0 {
            s += &format!(
                " The total index is not available at {missing} of the {} times (shaded): {}.",
                self.t.len(),
                self.meta.sobol_note.as_deref().unwrap_or("no estimator applies")
            );
        }
        s
    }

    fn loo_text(&self, threshold: f64) -> String {
        let over = self.loo.iter().filter(|e| **e > threshold).count();
        let share = if self.loo.is_empty() {
            0.0
        } else {
            100.0 * over as f64 / self.loo.len() as f64
        };
        let worst = arg_max(&self.loo).map_or("no values".to_string(), |(k, e)| {
            format!(
                "largest {} at t = {} s",
                num(e),
                self.t.get(k).map_or("–".into(), |t| num(*t))
            )
        });
        format!(
            "Relative leave-one-out error of the surrogate over {}: {worst}; above the warning line {} at {} % of the times.",
            self.span(),
            num(threshold),
            num(share)
        )
    }
}

/// An adaptive report's `sobol_source`, in words.
fn source_words(source: &str) -> &str {
    match source {
        "surrogate" => "the PDF's surrogate (first and total)",
        "surrogate_q2" => "a surrogate with validation Q² ≥ 0.9 (first and total)",
        "pick_freeze" => "a pick-freeze design (first and total)",
        "given_data" => "the direct runs (first order only)",
        "one_input" => "the one input (exactly 1)",
        "none" => "no estimator",
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_as_on_the_page() {
        assert_eq!(num(40.0), "40");
        assert_eq!(num(33.33333), "33.33");
        assert_eq!(num(0.012345), "0.01235");
        assert_eq!(num(1.55e11), "1.550e11");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(f64::NAN), "–");
    }

    #[test]
    fn arg_max_skips_non_finite() {
        assert_eq!(arg_max(&[1.0, f64::NAN, 3.0, 2.0]), Some((2, 3.0)));
        assert_eq!(arg_max(&[]), None);
    }
}
