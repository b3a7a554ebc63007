//! `wheelrail simulate`: one deterministic run as JSON or CSV.

use super::args::{ModelArgs, SeriesFormat, SimulateArgs};
use super::output::write_out;
use super::parse_assignment;
use serde_json::{json, Map, Value};
use wheelrail::error::{Error, Result};
use wheelrail::model::{simulate, ContactFactors, Method, Model, Output, Params, SolverOptions};

pub fn run(args: &SimulateArgs) -> Result<()> {
    let method = match &args.method {
        Some(id) => SolverOptions::parse_method("method", id.trim())?,
        None => SolverOptions::DEFAULT.method,
    };
    let (model, options) = model_for(method, &args.model)?;
    let outputs = selected_outputs(&args.series)?;
    let traj = simulate(&model, &options)?;
    let text = match args.format {
        SeriesFormat::Json => {
            let series: Map<String, Value> = outputs
                .iter()
                .map(|&o| (o.id().to_string(), json!(traj.get(o))))
                .collect();
            json!({"t": traj.t, "series": series, "stats": traj.stats, "contact_lost": traj.contact_lost})
                .to_string()
        }
        SeriesFormat::Csv => {
            let mut s = std::iter::once("t")
                .chain(outputs.iter().map(|o| o.id()))
                .collect::<Vec<_>>()
                .join(",");
            s.push('\n');
            for (k, t) in traj.t.iter().enumerate() {
                s += &t.to_string();
                for &o in &outputs {
                    s += &format!(",{}", traj.get(o)[k]);
                }
                s.push('\n');
            }
            s
        }
    };
    write_out(args.out.as_deref(), &text)
}

/// The parameters of `--set` and the tolerances, validated, for the default method.
pub fn model_from(args: &ModelArgs) -> Result<(Model, SolverOptions)> {
    model_for(SolverOptions::DEFAULT.method, args)
}

/// The same for `method`: its default tolerances unless `--rtol`/`--atol` say otherwise.
pub fn model_for(method: Method, args: &ModelArgs) -> Result<(Model, SolverOptions)> {
    let mut params = Params::default();
    for a in &args.set {
        let (id, v) = parse_assignment(a)?;
        params.set(&id, v)?;
    }
    let options = solver_options(method, args)?;
    Ok((Model::new(params, ContactFactors::default())?, options))
}

pub fn solver_options(method: Method, args: &ModelArgs) -> Result<SolverOptions> {
    let d = SolverOptions::for_method(method);
    let options = SolverOptions {
        rtol: args.rtol.unwrap_or(d.rtol),
        atol: args.atol.unwrap_or(d.atol),
        ..d
    };
    options.validate()?;
    Ok(options)
}

fn selected_outputs(ids: &[String]) -> Result<Vec<Output>> {
    if ids.is_empty() {
        return Ok(Output::ALL.to_vec());
    }
    ids.iter()
        .map(|id| {
            Output::from_id(id.trim()).ok_or_else(|| {
                Error::new(
                    "series",
                    format!("'{id}' is not an output id (see README: Outputs)"),
                )
            })
        })
        .collect()
}
