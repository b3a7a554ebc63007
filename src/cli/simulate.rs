//! `wheelrail simulate`: one deterministic run as JSON or CSV.

use super::args::{ModelArgs, SeriesFormat, SimulateArgs};
use super::output::Out;
use super::parse_assignment;
use serde::Serialize;
use serde_json::Value;
use std::collections::BTreeMap;
use std::io::{self, Write};
use wheelrail::error::{Error, Result};
use wheelrail::model::{
    simulate_recording, ContactFactors, Method, Model, Output, Params, SolverOptions, Trajectory,
};
use wheelrail::study::simulate_estimate;

pub fn run(args: &SimulateArgs) -> Result<()> {
    let method = match &args.method {
        Some(id) => SolverOptions::parse_method("method", id.trim())?,
        None => SolverOptions::DEFAULT.method,
    };
    let (model, options) = model_for(method, &args.model)?;
    let outputs = selected_outputs(&args.series)?;
    let out = Out::check("out", args.out.as_deref())?;
    super::budget::budget(args.max_memory.as_deref())?
        .check(&simulate_estimate(&model.params, outputs.len()))?;
    let traj = simulate_recording(&model, &options, &outputs)?;
    out.write(&|w| match args.format {
        SeriesFormat::Json => write_json(&traj, &outputs, w),
        SeriesFormat::Csv => write_csv(&traj, &outputs, w),
    })
}

/// The run as JSON. Keys in alphabetical order, the series' too: the
/// order of the `serde_json::Map` this object was first built as, so the
/// bytes stay those of the page's fixtures.
#[derive(Serialize)]
struct RunJson<'a> {
    /// The located intervals without contact, [t_from, t_to] (docs/MODEL.md §10).
    contact_lost: &'a [[f64; 2]],
    series: BTreeMap<&'static str, &'a [f64]>,
    stats: Value,
    t: &'a [f64],
}

/// Streams the run's JSON into `w`: the series are serialised from the
/// trajectory, never held as text.
fn write_json(traj: &Trajectory, outputs: &[Output], w: &mut dyn Write) -> io::Result<()> {
    let run = RunJson {
        contact_lost: &traj.contact_lost,
        series: outputs.iter().map(|&o| (o.id(), traj.get(o))).collect(),
        // Through a Value, so its keys are sorted as they were.
        stats: serde_json::to_value(traj.stats).map_err(io::Error::from)?,
        t: &traj.t,
    };
    serde_json::to_writer(w, &run).map_err(io::Error::from)
}

/// Streams the run as CSV, one row per sample (numbers as `Display` prints them).
fn write_csv(traj: &Trajectory, outputs: &[Output], w: &mut dyn Write) -> io::Result<()> {
    let header: Vec<&str> = std::iter::once("t")
        .chain(outputs.iter().map(|o| o.id()))
        .collect();
    writeln!(w, "{}", header.join(","))?;
    for (k, t) in traj.t.iter().enumerate() {
        write!(w, "{t}")?;
        for &o in outputs {
            write!(w, ",{}", traj.get(o)[k])?;
        }
        w.write_all(b"\n")?;
    }
    Ok(())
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
