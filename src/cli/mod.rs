//! Argument parsing (clap) and dispatch to the subcommands.

mod args;
mod bench;
mod bench_adaptive;
mod budget;
mod examples;
mod lesson;
mod output;
mod params;
mod plot;
mod progress;
mod simulate;
mod study;
mod view;

use clap::Parser;
use wheelrail::error::Error;

/// Runs the CLI; returns the process exit code.
pub fn run() -> i32 {
    let cli = match args::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return clap_failure(e),
    };
    // Only the studies check for Ctrl-C; elsewhere it ends the process at
    // once, and during a write it never leaves a temporary file behind.
    progress::catch_ctrl_c(matches!(
        cli.command,
        args::Command::Pce(_)
            | args::Command::Mc(_)
            | args::Command::Fft(_)
            | args::Command::Bench(_)
            | args::Command::Plot(_)
    ));
    let ui = progress::Ui::new(cli.quiet);

    let result = match cli.command {
        args::Command::Params(a) => params::run(&a),
        args::Command::Simulate(a) => simulate::run(&a),
        args::Command::Pce(a) => study::pce(&a, ui),
        args::Command::Mc(a) => study::mc(&a, ui),
        args::Command::Fft(a) => study::fft(&a, ui),
        args::Command::Bench(a) => bench::bench(&a, ui),
        args::Command::Url(a) => view::url(&a),
        args::Command::Config(a) => view::config(&a),
        args::Command::Completions(a) => completions(&a),
        args::Command::Plot(a) => plot::run(&a, ui),
        // Its own exit codes: 1 for a claim that does not hold, 2 for a malformed file.
        args::Command::Lesson(a) => return lesson::run(&a),
    };
    match result {
        Ok(()) => 0,
        Err(e) if e.field == "cancelled" => {
            eprintln!("error: {e}; nothing written");
            progress::CANCELLED_EXIT
        }
        Err(e) => {
            eprintln!("error: {e}");
            2
        }
    }
}

/// `wheelrail completions SHELL`: clap_complete's script for the whole command line.
fn completions(args: &args::CompletionsArgs) -> Result<(), Error> {
    use clap::CommandFactory;
    let mut script = Vec::new();
    clap_complete::generate(args.shell, &mut args::Cli::command(), "wheelrail", &mut script);
    output::print(&String::from_utf8_lossy(&script))
}

/// Help and version go to stdout as clap writes them; a usage error
/// becomes one line (the first of clap's message) on stderr.
fn clap_failure(e: clap::Error) -> i32 {
    use clap::error::ErrorKind;
    if matches!(
        e.kind(),
        ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        let _ = e.print();
        return 0;
    }
    let text = e.render().to_string();
    let line = text
        .lines()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("invalid arguments");
    eprintln!("{}", line.trim());
    2
}

/// Parses `ID=VALUE` of `--set`, naming the parameter when VALUE is not a number.
pub fn parse_assignment(text: &str) -> Result<(String, f64), Error> {
    let Some((id, value)) = text.split_once('=') else {
        return Err(Error::new("set", format!("'{text}' is not of the form ID=VALUE")));
    };
    let id = id.trim();
    let v: f64 = value
        .trim()
        .parse()
        .map_err(|_| Error::new(id, format!("'{}' is not a number", value.trim())))?;
    Ok((id.to_string(), v))
}
