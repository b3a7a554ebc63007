//! The accuracy criterion of the default integrator on a seeded random
//! draw of settings (docs/integrator.md, "The accuracy criterion"),
//! shared by `tests/integration/model_accuracy.rs` (a fixed seed in CI) and
//! `examples/accuracy_draw.rs` (the full draw, its worst cases printed).
//!
//! A setting takes one to four parameters from [`POOL`], each scaled by
//! 1 + 0.5·ζ with ζ uniform on [−1, 1]; against Dormand–Prince at rtol
//! 1e-10 the default must keep |Δμ_total| ≤ 1e-3·max(1, |μ_total|) at every
//! sample where the reference's normal force is at least 5 % of the
//! static contact force, and locate the same intervals without contact to
//! within one sample period.

#![allow(dead_code)]

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use wheelrail::model::{simulate, ContactFactors, Method, Model, Output, Params, SolverOptions, Trajectory};
use wheelrail::study::UncertainInput;

/// |Δμ_total| allowed, relative to max(1, |μ_total|).
pub const CRITERION: f64 = 1e-3;
/// Samples with F_n under this fraction of the static contact force are
/// not held to [`CRITERION`] (docs/MODEL.md §10, "Near loss of contact").
pub const CONTACT_FLOOR: f64 = 0.05;

pub const REFERENCE: SolverOptions = SolverOptions {
    method: Method::Dopri5,
    rtol: 1e-10,
    atol: 1e-12,
};

/// What a setting may scale: the paper's eight uncertain quantities, the
/// train speed, the track, the masses, the wavelength and the wheel radius.
pub const POOL: &[&str] = &[
    "marr",
    "a_over_b",
    "a",
    "b",
    "lateral",
    "track_stiffness",
    "track_damping",
    "sleeper_distance",
    "train_speed",
    "k_pad",
    "c_pad",
    "k_sleeper",
    "c_sleeper",
    "k_ballast",
    "c_ballast",
    "rail_area",
    "m_body",
    "m_wheel",
    "j_wheel",
    "m_rail",
    "wavelength",
    "wheel_radius",
];

/// One drawn setting: (id, ζ) pairs, each id scaled by 1 + 0.5·ζ.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting(pub Vec<(&'static str, f64)>);

impl Setting {
    pub fn model(&self) -> Model {
        let base = Params::default();
        let (mut params, mut factors) = (base.clone(), ContactFactors::default());
        for &(id, zeta) in &self.0 {
            let input = UncertainInput::new(id, 0.5, 0.0, 0.0, &base).expect("a pool id");
            input
                .apply(zeta, &mut params, &mut factors)
                .expect("within range");
        }
        Model::new(params, factors).expect("a valid setting")
    }

    /// The setting as the parameters' values (ids of the paper's
    /// quantities as their factor 1 + 0.5·ζ).
    pub fn describe(&self) -> String {
        let base = Params::default();
        self.0
            .iter()
            .map(|&(id, zeta)| match base.get(id) {
                Ok(v) => format!("{id}={:.4e}", v * (1.0 + 0.5 * zeta)),
                Err(_) => format!("{id}×{:.4}", 1.0 + 0.5 * zeta),
            })
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// `n` settings from `seed`: one to four distinct pool ids each.
pub fn draw(seed: u64, n: usize) -> Vec<Setting> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let count = rng.random_range(1..=4);
            let mut ids: Vec<&'static str> = Vec::new();
            while ids.len() < count {
                let id = POOL[rng.random_range(0..POOL.len())];
                if !ids.contains(&id) {
                    ids.push(id);
                }
            }
            Setting(
                ids.into_iter()
                    .map(|id| (id, rng.random_range(-1.0..=1.0)))
                    .collect(),
            )
        })
        .collect()
}

/// How one setting fares against the reference.
#[derive(Debug, Clone)]
pub struct Outcome {
    pub setting: Setting,
    /// The worst |Δμ_total|/max(1, |μ_total|) where F_n is above the floor,
    /// at this time, with the reference's μ there.
    pub worst: f64,
    pub worst_t: f64,
    pub worst_mu: f64,
    /// The worst over every sample (the floor ignored), for the record.
    pub worst_anywhere: f64,
    /// The largest distance of an interval end from the reference's, in
    /// samples; infinite when the counts differ.
    pub interval_miss: f64,
    pub intervals: usize,
    pub steps: u64,
    /// Why a run failed, if one did.
    pub error: Option<String>,
}

impl Outcome {
    pub fn passes(&self) -> bool {
        self.error.is_none() && self.worst <= CRITERION && self.interval_miss <= 1.0
    }
}

/// The default and the reference on `setting`, compared.
pub fn judge(setting: &Setting) -> Outcome {
    let model = setting.model();
    let failed = |e: String| Outcome {
        setting: setting.clone(),
        worst: f64::INFINITY,
        worst_t: f64::NAN,
        worst_mu: f64::NAN,
        worst_anywhere: f64::INFINITY,
        interval_miss: f64::INFINITY,
        intervals: 0,
        steps: 0,
        error: Some(e),
    };
    let reference = match simulate(&model, &REFERENCE) {
        Ok(r) => r,
        Err(e) => return failed(format!("reference: {e}")),
    };
    let run = match simulate(&model, &SolverOptions::DEFAULT) {
        Ok(r) => r,
        Err(e) => return failed(format!("default: {e}")),
    };
    compare(setting, &run, &reference, 1.0 / model.params.sample_rate)
}

/// `run` against `reference` by the criterion (sample period `period`).
pub fn compare(setting: &Setting, run: &Trajectory, reference: &Trajectory, period: f64) -> Outcome {
    let (mu, mu_ref) = (run.get(Output::MuTotal), reference.get(Output::MuTotal));
    let f_n = reference.get(Output::FN);
    let floor = CONTACT_FLOOR * f_n[0];
    let mut outcome = Outcome {
        setting: setting.clone(),
        worst: 0.0,
        worst_t: 0.0,
        worst_mu: 0.0,
        worst_anywhere: 0.0,
        interval_miss: interval_miss(&run.contact_lost, &reference.contact_lost, period),
        intervals: reference.contact_lost.len(),
        steps: run.stats.steps,
        error: None,
    };
    for k in 0..mu.len() {
        let d = (mu[k] - mu_ref[k]).abs() / mu_ref[k].abs().max(1.0);
        outcome.worst_anywhere = outcome.worst_anywhere.max(d);
        if f_n[k] >= floor && d > outcome.worst {
            outcome.worst = d;
            outcome.worst_t = run.t[k];
            outcome.worst_mu = mu_ref[k];
        }
    }
    outcome
}

/// The largest distance between matching interval ends, in periods.
pub fn interval_miss(a: &[[f64; 2]], b: &[[f64; 2]], period: f64) -> f64 {
    if a.len() != b.len() {
        return f64::INFINITY;
    }
    a.iter()
        .zip(b)
        .flat_map(|(p, q)| [(p[0] - q[0]).abs(), (p[1] - q[1]).abs()])
        .fold(0.0, f64::max)
        / period
}

/// Every setting judged, on all cores (plain threads: the draws are
/// independent), in the draw's order.
pub fn judge_all(settings: &[Setting]) -> Vec<Outcome> {
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut outcomes: Vec<Option<Outcome>> = vec![None; settings.len()];
    let results = std::sync::Mutex::new(&mut outcomes);
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(setting) = settings.get(i) else { break };
                let outcome = judge(setting);
                results.lock().unwrap()[i] = Some(outcome);
            });
        }
    });
    outcomes
        .into_iter()
        .map(|o| o.expect("every setting judged"))
        .collect()
}

/// One line per outcome, for a failure message or the example.
pub fn line(i: usize, o: &Outcome) -> String {
    match &o.error {
        Some(e) => format!("#{i:3} {}: {e}", o.setting.describe()),
        None => format!(
            "#{i:3} {:.2e} at t = {:.4} s (μ {:.3}); anywhere {:.2e}; intervals {} (ends within {:.2} samples); {} steps — {}",
            o.worst,
            o.worst_t,
            o.worst_mu,
            o.worst_anywhere,
            o.intervals,
            o.interval_miss,
            o.steps,
            o.setting.describe()
        ),
    }
}
