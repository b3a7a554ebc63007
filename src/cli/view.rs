//! `wheelrail url` and `wheelrail config --from-url`: the page's view state
//! to a page link and back, and reading a study file for `--config`.

use super::args::{ConfigArgs, UrlArgs};
use super::output::print;
use std::io::Read;
use std::path::Path;
use wheelrail::error::{Error, Result};
use wheelrail::study::{StudyPlan, ViewState};

/// A study file (`-` is stdin): the page's view state, or its whole-result download.
pub fn read_view_state(path: &Path) -> Result<ViewState> {
    let shown = path.display();
    let text = if path == Path::new("-") {
        let mut s = String::new();
        std::io::stdin()
            .read_to_string(&mut s)
            .map(|_| s)
            .map_err(|e| Error::new("config", format!("cannot read stdin: {e}")))?
    } else {
        std::fs::read_to_string(path)
            .map_err(|e| Error::new("config", format!("cannot read {shown}: {e}")))?
    };
    let value =
        serde_json::from_str(&text).map_err(|e| Error::new("config", format!("{shown} is not JSON: {e}")))?;
    ViewState::from_json(value)
}

/// Refuses a state the page would refuse when it runs (the engine decides,
/// as there). Whether this build runs adaptive studies is the run's
/// business, not the link's.
fn check(state: &ViewState) -> Result<()> {
    let runnable = ViewState {
        adaptive: false,
        ..state.clone()
    };
    StudyPlan::new(runnable.to_config()?).map(|_| ())
}

pub fn url(args: &UrlArgs) -> Result<()> {
    let state = read_view_state(&args.file)?;
    check(&state)?;
    let base = args.base.split(['?', '#']).next().unwrap_or("");
    print(&format!("{base}{}", state.to_query()))
}

pub fn config(args: &ConfigArgs) -> Result<()> {
    let state = ViewState::from_url(&args.from_url)?;
    check(&state)?;
    print(&serde_json::to_string_pretty(&state).expect("the view state is plain data"))
}
