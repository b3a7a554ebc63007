//! The tables users read: parameters, uncertain quantities, presets and
//! outputs. The CLI prints them and the page builds its controls from them.

use super::presets::PRESETS;
use super::uncertain::UNCERTAIN_QUANTITIES;
use crate::model::parameters::parameters;
use crate::model::{Output, Params};
use serde::Serialize;

#[derive(Debug, Clone, Serialize)]
pub struct ParamRow {
    pub id: &'static str,
    pub symbol: &'static str,
    pub unit: &'static str,
    /// `null` for a derived parameter.
    pub default: Option<f64>,
    /// The value in use with the defaults (derived ones computed).
    pub value: f64,
    pub min: f64,
    pub max: f64,
    pub meaning: &'static str,
}

#[derive(Debug, Clone, Serialize)]
pub struct UncertainRow {
    pub id: &'static str,
    pub meaning: &'static str,
}

#[derive(Debug, Clone, Serialize)]
pub struct PresetRow {
    pub name: &'static str,
    pub uncertain: &'static [&'static str],
}

#[derive(Debug, Clone, Serialize)]
pub struct OutputRow {
    pub id: &'static str,
    pub unit: &'static str,
    pub meaning: &'static str,
}

/// Everything a front end needs to offer the model.
#[derive(Debug, Clone, Serialize)]
pub struct Description {
    pub params: Vec<ParamRow>,
    pub uncertain: Vec<UncertainRow>,
    pub presets: Vec<PresetRow>,
    pub outputs: Vec<OutputRow>,
}

pub fn parameter_table() -> Vec<ParamRow> {
    let defaults = Params::default();
    parameters()
        .map(|s| ParamRow {
            id: s.id,
            symbol: s.symbol,
            unit: s.unit,
            default: s.default,
            value: defaults.get(s.id).expect("table ids are parameters"),
            min: s.min,
            max: s.max,
            meaning: s.meaning,
        })
        .collect()
}

pub fn uncertain_table() -> Vec<UncertainRow> {
    UNCERTAIN_QUANTITIES
        .iter()
        .map(|&(id, meaning)| UncertainRow { id, meaning })
        .collect()
}

pub fn describe() -> Description {
    Description {
        params: parameter_table(),
        uncertain: uncertain_table(),
        presets: PRESETS
            .iter()
            .map(|&(name, uncertain)| PresetRow { name, uncertain })
            .collect(),
        outputs: Output::ALL
            .iter()
            .map(|&o| OutputRow {
                id: o.id(),
                unit: o.unit(),
                meaning: o.meaning(),
            })
            .collect(),
    }
}
