//! Uncertain inputs: p = p_nominal·(1 + δζ), ζ ∈ [−1, 1] Beta-distributed,
//! and how each of the paper's quantities enters the model (docs/MODEL.md §11).

use crate::error::{Error, Result};
use crate::model::parameters::spec;
use crate::model::{ContactFactors, Params};

/// The paper's uncertain quantities beyond plain parameters, with meaning.
pub const UNCERTAIN_QUANTITIES: &[(&str, &str)] = &[
    (
        "marr",
        "maximum amplitude of rail roughness r_max (σ_long follows it)",
    ),
    (
        "a_over_b",
        "ratio a/b, inside the CoF only (both a/b terms and T)",
    ),
    ("a", "longitudinal semi-axis a, wherever used after Eq. 3.20"),
    ("b", "lateral semi-axis b, wherever used after Eq. 3.20"),
    ("lateral", "lateral displacement y used for the contact geometry"),
    (
        "track_stiffness",
        "K_pad, K_sleeper and K_ballast, scaled together",
    ),
    ("track_damping", "C_pad, C_sleeper and C_ballast, scaled together"),
    (
        "sleeper_distance",
        "sleeper distance: rail mass Area·ρ·dist and ω_t = 2πV/dist",
    ),
];

/// Where an uncertain id acts.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Target {
    /// One parameter by id (marr, sleeper_distance, or any scalar parameter).
    Parameter(&'static str),
    /// Several parameters scaled together.
    Group(&'static [&'static str]),
    /// A multiplier on an intermediate result of the model.
    Factor(Factor),
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Factor {
    A,
    B,
    AOverB,
    Lateral,
}

impl Factor {
    fn of(self, f: &mut ContactFactors) -> &mut f64 {
        match self {
            Factor::A => &mut f.a,
            Factor::B => &mut f.b,
            Factor::AOverB => &mut f.a_over_b,
            Factor::Lateral => &mut f.lateral,
        }
    }
}

fn target(id: &str) -> Result<Target> {
    Ok(match id {
        "a_over_b" => Target::Factor(Factor::AOverB),
        "a" => Target::Factor(Factor::A),
        "b" => Target::Factor(Factor::B),
        // **Decision (lateral)**, docs/MODEL.md §11: scales the y of the contact geometry, not the state.
        "lateral" => Target::Factor(Factor::Lateral),
        "track_stiffness" => Target::Group(&["k_pad", "k_sleeper", "k_ballast"]),
        "track_damping" => Target::Group(&["c_pad", "c_sleeper", "c_ballast"]),
        _ => Target::Parameter(
            spec(id)
                .map_err(|_| {
                    Error::new(
                        "uncertain",
                        format!("'{id}' is neither an uncertain quantity of the paper nor a parameter id"),
                    )
                })?
                .id,
        ),
    })
}

/// One uncertain input with its spread δ and Jacobi (α, β).
#[derive(Debug, Clone, PartialEq)]
pub struct UncertainInput {
    pub id: String,
    pub delta: f64,
    pub alpha: f64,
    pub beta: f64,
    target: Target,
}

impl UncertainInput {
    /// Checks δ, α, β and that every scaled value stays physical over ζ ∈ [−1, 1].
    pub fn new(id: &str, delta: f64, alpha: f64, beta: f64, base: &Params) -> Result<Self> {
        let target = target(id)?;
        if !delta.is_finite() || delta <= 0.0 || delta >= 1.0 {
            return Err(Error::new(
                "delta",
                format!("{delta} for '{id}' is outside (0, 1): p·(1 ± δ) must stay positive"),
            ));
        }
        for (name, v) in [("alpha", alpha), ("beta", beta)] {
            if !v.is_finite() || !(-0.9..=50.0).contains(&v) {
                return Err(Error::new(name, format!("{v} for '{id}' is outside [-0.9, 50]")));
            }
        }
        let input = UncertainInput {
            id: id.to_string(),
            delta,
            alpha,
            beta,
            target,
        };
        input.check_range(base)?;
        Ok(input)
    }

    fn scaled_ids(&self) -> &[&'static str] {
        match &self.target {
            Target::Parameter(id) => std::slice::from_ref(id),
            Target::Group(ids) => ids,
            Target::Factor(_) => &[],
        }
    }

    /// Both ends ζ = ±1 must lie inside every scaled parameter's range.
    fn check_range(&self, base: &Params) -> Result<()> {
        for &pid in self.scaled_ids() {
            let nominal = base.get(pid)?;
            if nominal == 0.0 && self.scaled_ids().len() == 1 {
                return Err(Error::new(
                    "uncertain",
                    format!("'{pid}' is 0 here, so a relative spread would not change it"),
                ));
            }
            let s = spec(pid)?;
            for end in [1.0 - self.delta, 1.0 + self.delta] {
                s.check(nominal * end).map_err(|e| {
                    Error::new(
                        "delta",
                        format!(
                            "{} for '{}' takes {pid} out of range ({})",
                            self.delta, self.id, e.message
                        ),
                    )
                })?;
            }
        }
        Ok(())
    }

    /// Applies this input at ζ to the parameters and factors.
    pub fn apply(&self, zeta: f64, params: &mut Params, factors: &mut ContactFactors) -> Result<()> {
        let scale = 1.0 + self.delta * zeta;
        match &self.target {
            Target::Factor(factor) => *factor.of(factors) *= scale,
            _ => {
                for &pid in self.scaled_ids() {
                    let v = params.get(pid)?;
                    params.set(pid, v * scale)?;
                }
            }
        }
        Ok(())
    }
}
