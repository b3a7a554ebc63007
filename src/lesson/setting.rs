//! A claim's setting: a partial view state (as a `setup` block's `state`,
//! as `wheelrail pce --config` reads it) turned into the study it runs.
//!
//! Unlike the page, a claim's `adaptive` is false unless it says so: a claim
//! is about the paper's method by default, and the kinds that need the
//! adaptive study (`error`) force it on.

use crate::error::Result;
use crate::model::{ContactFactors, Model, Params, SolverOptions};
use crate::study::{StudyConfig, ViewState};
use serde_json::{Map, Value};

/// What a claim runs: the study config and the parameters of its nominal run.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    pub config: StudyConfig,
    pub params: Params,
}

/// Whether the adaptive study is the setting's own choice or forced on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Adaptive {
    AsGiven,
    Forced,
}

impl Setting {
    /// Reads a setting (`None`: the defaults), refusing by name whatever
    /// the view state or the parameter table refuses.
    pub fn from_json(value: Option<&Value>, adaptive: Adaptive) -> Result<Setting> {
        let mut state = match value {
            None | Some(Value::Null) => Map::new(),
            Some(Value::Object(m)) => m.clone(),
            Some(other) => {
                return Err(crate::error::Error::new(
                    "setting",
                    format!("expected a (partial) view state object, got {other}"),
                ))
            }
        };
        match adaptive {
            Adaptive::Forced => {
                state.insert("adaptive".into(), Value::Bool(true));
            }
            Adaptive::AsGiven => {
                state.entry("adaptive").or_insert(Value::Bool(false));
            }
        }
        let fft_given = |key: &str| state.get("fft").and_then(|f| f.get(key)).is_some();
        let (t0_given, t1_given) = (fft_given("t0"), fft_given("t1"));
        let mut config = ViewState::from_json(Value::Object(state))?.to_config()?;
        // The view's spectrum window is the paper's 1.7–4 s; a claim on a
        // shorter run that names none takes the run's own default window.
        if !t0_given {
            config.fft.t0 = None;
        }
        if !t1_given {
            config.fft.t1 = None;
        }
        let mut params = Params::default();
        for (id, &v) in &config.set {
            params.set(id, v)?;
        }
        params.validate()?;
        Ok(Setting { config, params })
    }

    /// The nominal run's model and solver options (every uncertain input at
    /// its nominal value): what `StudyPlan::run_deterministic` runs.
    pub fn nominal_model(&self) -> Result<(Model, SolverOptions)> {
        let d = SolverOptions::default();
        let options = SolverOptions {
            rtol: self.config.rtol.unwrap_or(d.rtol),
            atol: self.config.atol.unwrap_or(d.atol),
            ..d
        };
        options.validate()?;
        Ok((
            Model::new(self.params.clone(), ContactFactors::default())?,
            options,
        ))
    }

    /// Two settings with the same key have the same nominal run.
    pub fn nominal_key(&self) -> String {
        serde_json::to_string(&(&self.config.set, self.config.rtol, self.config.atol)).unwrap_or_default()
    }

    /// Two settings with the same key run the same study.
    pub fn study_key(&self) -> String {
        serde_json::to_string(&self.config).unwrap_or_default()
    }

    /// The ids of the setting's uncertain inputs.
    pub fn uncertain_ids(&self) -> Vec<&str> {
        self.config.uncertain.iter().map(|u| u.id.as_str()).collect()
    }
}
