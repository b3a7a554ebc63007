//! A study's memory, estimated before it starts, and the budget it must fit
//! (docs/MODEL.md §15, "Memory"). A study's memory grows with the sample
//! times T = t_end·sample_rate + 1 times what is held per time: the runs'
//! recorded outputs, the fit's matrices, the report (its PDF above all) and
//! its text. A setting whose estimate exceeds the budget is refused by name
//! before any run, instead of exhausting the machine or trapping in wasm.

use super::config::StudyConfig;
use super::plan::StudyPlan;
use crate::error::{Error, Result};
use crate::model::{sample_times, Output, Params};
use crate::uq::pdf::working_values;

const F64: f64 = 8.0;
/// A `Vec<f64>` row of the PDF: its header and the allocator's own words.
const ROW_OVERHEAD: f64 = 40.0;
/// Bytes of the report's text per number: serde_json's shortest form of a
/// double and a comma (about 10 characters, many densities being "0.0"),
/// twice for the growth of the string it is written into.
const TEXT_PER_NUMBER: f64 = 20.0;
/// What the process holds whatever the study: code, tables, the allocator.
const BASELINE: f64 = 4.0 * 1_048_576.0;
/// The page's budget per worker. wasm32's memory is at most 4 GiB per
/// worker, and browsers often give a page far less (mobile browsers and
/// 32-bit builds 1–2 GiB in all): 1 GiB leaves the page, its other workers
/// and the browser room on a 4–8 GB classroom machine.
pub const WASM_WORKER_BUDGET: u64 = 1 << 30;
/// Native default where the machine's memory cannot be read (not Linux).
pub const FALLBACK_BUDGET: u64 = 4 << 30;
/// The share of the machine's available memory a study may take by default:
/// the rest stays for the system and other programs.
const AVAILABLE_SHARE: f64 = 0.75;

/// What a study is estimated to need, and what would lower it.
#[derive(Debug, Clone, PartialEq)]
pub struct MemoryEstimate {
    pub bytes: f64,
    /// What grows, e.g. "t_end × sample_rate × 70 runs × 1 output".
    pub what: String,
    /// The settings that lower it, e.g. "lower sample_rate or t_end".
    pub remedy: String,
}

/// The most a study may take, and where that figure comes from.
/// **Decision (memory budget)**, docs/MODEL.md §15: natively 3/4 of the
/// memory available, in the page 1 GiB per worker; `--max-memory` sets it.
#[derive(Debug, Clone, PartialEq)]
pub struct MemoryBudget {
    pub bytes: u64,
    pub source: String,
}

impl MemoryBudget {
    /// `--max-memory`'s figure.
    pub fn given(bytes: u64) -> MemoryBudget {
        MemoryBudget {
            bytes,
            source: "--max-memory".into(),
        }
    }

    /// The native default: three quarters of the memory available now
    /// (Linux's MemAvailable, else MemTotal), or [`FALLBACK_BUDGET`].
    pub fn native_default() -> MemoryBudget {
        let meminfo = std::fs::read_to_string("/proc/meminfo").unwrap_or_default();
        let kib = |key: &str| {
            meminfo.lines().find_map(|l| {
                l.strip_prefix(key)?
                    .trim()
                    .strip_suffix("kB")?
                    .trim()
                    .parse::<u64>()
                    .ok()
            })
        };
        match kib("MemAvailable:").or_else(|| kib("MemTotal:")) {
            Some(k) => MemoryBudget {
                bytes: ((k * 1024) as f64 * AVAILABLE_SHARE) as u64,
                source: format!("3/4 of the {} available", size_text((k * 1024) as f64)),
            },
            None => MemoryBudget {
                bytes: FALLBACK_BUDGET,
                source: "the default where the machine's memory is unknown; see --max-memory".into(),
            },
        }
    }

    /// The page's budget of one worker.
    pub fn wasm_worker() -> MemoryBudget {
        MemoryBudget {
            bytes: WASM_WORKER_BUDGET,
            source: "a browser worker's share".into(),
        }
    }

    /// Refuses `estimate` by name if it exceeds the budget.
    pub fn check(&self, estimate: &MemoryEstimate) -> Result<()> {
        if estimate.bytes <= self.bytes as f64 {
            return Ok(());
        }
        Err(Error::new(
            "sample_rate",
            format!(
                "{} needs ~{}; the limit here is {} ({}): {}",
                estimate.what,
                size_text(estimate.bytes),
                size_text(self.bytes as f64),
                self.source,
                estimate.remedy
            ),
        ))
    }
}

/// Reads a size such as `2G`, `500M`, `1.5GiB`, `800k` or `1000000` (bytes;
/// units are powers of 1024), naming `field` when it cannot.
pub fn parse_size(field: &str, text: &str) -> Result<u64> {
    let t = text.trim();
    let split = t.find(|c: char| c.is_ascii_alphabetic()).unwrap_or(t.len());
    let (number, unit) = t.split_at(split);
    let scale = match unit.to_ascii_lowercase().as_str() {
        "" | "b" => 1u64,
        "k" | "kb" | "kib" => 1 << 10,
        "m" | "mb" | "mib" => 1 << 20,
        "g" | "gb" | "gib" => 1 << 30,
        "t" | "tb" | "tib" => 1 << 40,
        _ => 0,
    };
    let value: f64 = number.trim().parse().unwrap_or(f64::NAN);
    let bytes = value * scale as f64;
    if scale == 0 || !bytes.is_finite() || bytes < (1 << 20) as f64 || bytes > (1u64 << 50) as f64 {
        return Err(Error::new(
            field,
            format!("'{text}' is not a size from 1M to 1024T, e.g. 2G, 500M or 1.5GiB"),
        ));
    }
    Ok(bytes as u64)
}

/// A size as people read it: "9.1 GiB", "512 MiB".
pub fn size_text(bytes: f64) -> String {
    let (value, unit) = [(40, "TiB"), (30, "GiB"), (20, "MiB"), (10, "KiB")]
        .iter()
        .map(|&(p, u)| (bytes / (1u64 << p) as f64, u))
        .find(|&(v, _)| v >= 1.0)
        .unwrap_or((bytes, "B"));
    if value < 10.0 {
        format!("{value:.1} {unit}")
    } else {
        format!("{value:.0} {unit}")
    }
}

/// The sample times of a run of `params`.
fn times(params: &Params) -> f64 {
    sample_times(params.t_end, params.sample_rate).len() as f64
}

fn runs_text(t_len: f64, runs: usize, outputs: usize) -> String {
    format!(
        "t_end × sample_rate ({t_len:.0} times) × {runs} runs × {outputs} output{}",
        if outputs == 1 { "" } else { "s" }
    )
}

/// The numbers per time of the report of one output over time
/// (`PceReport`, `McReport`): its vectors (Sobol indices with their
/// temporaries) and the PDF's row.
fn report_numbers(config: &StudyConfig, inputs: usize) -> f64 {
    9.0 + 4.0 * inputs as f64 + config.bins as f64
}

/// The report per time: its numbers and the PDF row's header.
fn report_per_time(config: &StudyConfig, inputs: usize) -> f64 {
    report_numbers(config, inputs) * F64 + ROW_OVERHEAD
}

/// The report's text per time, written once the fit's matrices are freed.
fn text_per_time(config: &StudyConfig, inputs: usize) -> f64 {
    report_numbers(config, inputs) * TEXT_PER_NUMBER
}

/// The PDF pass's working memory for `plan` over `workers` threads.
fn pdf_scratch(plan: &StudyPlan, workers: f64) -> f64 {
    let t = times(plan.base()) as usize;
    let values = working_values(
        plan.config().samples,
        plan.basis_size(),
        plan.inputs().len(),
        t,
        workers as usize,
    );
    values as f64 * F64
}

fn threads() -> f64 {
    #[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
    {
        rayon::current_num_threads() as f64
    }
    #[cfg(not(all(feature = "parallel", not(target_arch = "wasm32"))))]
    {
        1.0
    }
}

/// `pce` (and `plot`, `fft` over a study): the nominal run and the Q design
/// runs of the plan's recorded outputs (each with its sample times) and the
/// report throughout; the fit (responses, coefficients, fitted values:
/// Q + S + Q per time) and then, in its place, the report's text; and the
/// PDF pass's working memory.
pub fn pce_estimate(plan: &StudyPlan) -> MemoryEstimate {
    let t = times(plan.base());
    let (c, d) = (plan.config(), plan.inputs().len());
    let (q, s, k) = (plan.n_points(), plan.basis_size(), plan.recorded().len());
    let held = (q + 1) as f64 * (k + 1) as f64 * F64;
    let fit = (2 * q + s) as f64 * F64;
    let per_time = held + report_per_time(c, d) + fit.max(text_per_time(c, d));
    MemoryEstimate {
        bytes: BASELINE + pdf_scratch(plan, threads()) + t * per_time,
        what: runs_text(t, q + 1, k),
        remedy: "lower sample_rate or t_end (or order or points: fewer runs)".into(),
    }
}

/// `mc --runs n`: the PCE study, then the n direct runs and their two n × T
/// matrices (direct and surrogate values) and a second report.
pub fn mc_estimate(plan: &StudyPlan, n: usize) -> MemoryEstimate {
    let pce = pce_estimate(plan);
    let t = times(plan.base());
    let k = plan.recorded().len();
    let direct = n as f64 * ((k + 1) as f64 + 2.0) * F64
        + report_per_time(plan.config(), 0)
        + text_per_time(plan.config(), 0);
    MemoryEstimate {
        bytes: pce.bytes + t * direct,
        what: runs_text(t, plan.n_points() + 1 + n, k),
        remedy: "lower sample_rate, t_end or runs".into(),
    }
}

/// The adaptive study: the design's runs, then up to `max_runs` rows of the
/// output (each batch's runs while it runs, its rows stacked onto the rest:
/// twice the rows while they are joined), the surrogate's and the report.
pub fn adaptive_estimate(plan: &StudyPlan) -> MemoryEstimate {
    let c = plan.config();
    let t = times(plan.base());
    let k = plan.recorded().len();
    let budget = c.max_runs.max(plan.n_points() + 1) as f64;
    let d = plan.inputs().len();
    let per_time = budget * (2.0 + (k + 1) as f64) * F64 + 4.0 * report_per_time(c, d) + text_per_time(c, d);
    MemoryEstimate {
        bytes: BASELINE + pdf_scratch(plan, threads()) + t * per_time,
        what: runs_text(t, c.max_runs, k),
        remedy: "lower sample_rate, t_end or max_runs".into(),
    }
}

/// One run of `params` keeping `outputs` (and its sample times): `fft`
/// without uncertain inputs, the page's preview.
pub fn run_estimate(params: &Params, outputs: usize) -> MemoryEstimate {
    let t = times(params);
    MemoryEstimate {
        bytes: BASELINE + t * (outputs + 1) as f64 * F64,
        what: runs_text(t, 1, outputs),
        remedy: "lower sample_rate or t_end".into(),
    }
}

/// `simulate`: one run of `outputs`; its JSON or CSV is streamed into the
/// file from the run, so no text of it is held.
pub fn simulate_estimate(params: &Params, outputs: usize) -> MemoryEstimate {
    MemoryEstimate {
        remedy: "lower sample_rate or t_end, or give fewer --series".into(),
        ..run_estimate(params, outputs)
    }
}

/// The page's fit worker, the heaviest of its workers: it holds every run
/// with the plan's recorded outputs (all of them, so that the output menu
/// switches without a run, unless [`page_plan`] narrowed them), the nominal
/// run and a run being decoded (two copies), the fit and the report; a pool
/// worker holds one run and its encoded copies, far less. An adaptive
/// study's loop keeps up to `max_runs` rows of the output there as well.
/// Its `what` says which form the plan has.
pub fn page_estimate(plan: &StudyPlan) -> MemoryEstimate {
    let c = plan.config();
    let t = times(plan.base());
    let (q, s, k) = (plan.n_points(), plan.basis_size(), plan.recorded().len());
    let nominal = plan.deterministic_recorded().len();
    let held = (q * (k + 1) + 3 * (nominal + 1)) as f64 * F64;
    let fit = (2 * q + s) as f64 * F64;
    let refine = if c.adaptive {
        c.max_runs as f64 * 2.0 * F64
    } else {
        0.0
    };
    let per_time = held + fit + refine + report_per_time(c, plan.inputs().len()) + text_per_time(c, 0);
    let form = if k < Output::COUNT {
        " (only the study's output and the spectrum's series kept)"
    } else {
        ""
    };
    MemoryEstimate {
        bytes: BASELINE + pdf_scratch(plan, 1.0) + t * per_time,
        what: format!("{}{form}", runs_text(t, q + 1, k)),
        remedy: "lower sample_rate or t_end".into(),
    }
}

/// The plan the page runs within `budget`: **Decision (the page's
/// outputs)**, docs/MODEL.md §15: every output kept, so the output menu
/// switches without a run, if that fits; else only the study's output and
/// the spectrum chart's series (the nominal run also F_n); else refused by
/// name with the estimate of that narrower form.
pub fn page_plan(plan: StudyPlan, budget: &MemoryBudget) -> Result<StudyPlan> {
    if budget.check(&page_estimate(&plan)).is_ok() {
        return Ok(plan);
    }
    let series: Vec<Output> = Output::from_id(&plan.config().fft.series).into_iter().collect();
    let narrow = plan.recording(&series);
    budget.check(&page_estimate(&narrow))?;
    Ok(narrow)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_with_binary_units_and_errors_name_the_field() {
        assert_eq!(parse_size("max-memory", "2G").unwrap(), 2 << 30);
        assert_eq!(parse_size("max-memory", "500M").unwrap(), 500 << 20);
        assert_eq!(parse_size("max-memory", "1.5GiB").unwrap(), 3 << 29);
        assert_eq!(parse_size("max-memory", "2048k").unwrap(), 2 << 20);
        assert_eq!(parse_size("max-memory", "1048576").unwrap(), 1 << 20);
        for bad in ["", "G", "2X", "-1G", "10", "nanG", "2 Gigs"] {
            let e = parse_size("max-memory", bad).unwrap_err();
            assert_eq!(e.field, "max-memory", "{bad}");
        }
    }

    #[test]
    fn sizes_read_as_people_write_them() {
        assert_eq!(size_text((9u64 << 30) as f64), "9.0 GiB");
        assert_eq!(size_text((512u64 << 20) as f64), "512 MiB");
        assert_eq!(size_text(100.0), "100 B");
        assert_eq!(size_text(1536.0), "1.5 KiB");
    }

    #[test]
    fn a_refusal_names_the_estimate_the_limit_and_the_remedy() {
        let e = MemoryEstimate {
            bytes: (9u64 << 30) as f64,
            what: "t_end × sample_rate × 70 runs".into(),
            remedy: "lower sample_rate or t_end".into(),
        };
        let err = MemoryBudget::given(2 << 30).check(&e).unwrap_err();
        assert_eq!(err.field, "sample_rate");
        assert_eq!(
            err.message,
            "t_end × sample_rate × 70 runs needs ~9.0 GiB; the limit here is 2.0 GiB (--max-memory): lower sample_rate or t_end"
        );
        assert!(MemoryBudget::given(10 << 30).check(&e).is_ok());
    }

    #[test]
    fn the_native_default_is_a_share_of_the_machine() {
        let b = MemoryBudget::native_default();
        assert!(b.bytes >= 1 << 20, "{b:?}");
    }
}
