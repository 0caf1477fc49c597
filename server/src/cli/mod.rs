//! The headless commands of the `sar` binary: `run`, `compare`, `sweep`, `report`, `bench`, `export`, `scenarios` and
//! `scenario generate|validate|show`.
//!
//! # Layout
//! - [`run`]: one mission, as a readable mission report or as the `MissionResult` JSON.
//! - [`baselines`]: the drone team against both ground-only baselines (issue #25)
//! - [`compare`]: both teams over a seed range in parallel, with statistics
//!   ([`crate::domain::stats`]).
//! - [`sweep`]: a parameter sweep, expanded by the API's own code, run in parallel.
//! - [`site_report`]: a site report (`sar report`), planned by the API's own code.
//! - [`bench`]: real-time factor, steps/s and the rapier-vs-ours split of a step.
//! - [`scenarios`]: listing, generating, validating and loading scenarios.
//! - [`export`]: a stored mission as an MCAP file (`sar export`; `sar run --mcap`).
//! - [`backup`]: an online backup of the service's SQLite database (`sar backup`).
//! - [`report`]: text formatting shared by the commands.
//!
//! # Conventions
//! - Option names and values are those of the API (snake_case values such as `uav_ugv`).
//! - Results go to stdout (`--json`: JSON alone on stdout); progress and errors to stderr.
//! - Bad input exits non-zero with exactly one line on stderr naming what was wrong:
//!   exit code 2 for flags clap rejects (clap's convention), 1 for everything found
//!   after parsing (unknown scenario, unreadable or invalid scenario file, …).

use std::fmt;
use std::io::Write;

use clap::Subcommand;

pub mod backup;
pub mod baselines;
pub mod bench;
pub mod compare;
pub mod export;
pub mod report;
pub mod run;
pub mod scenarios;
pub mod site_report;
pub mod sweep;
pub mod teams;

/// The CLI commands (everything but `serve`, which the binary dispatches to the service).
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run one mission and print a mission report (or, with --json, the MissionResult).
    Run(run::RunArgs),
    /// Run both teams over a seed range in parallel and compare their times.
    Compare(compare::CompareArgs),
    /// Run a parameter sweep (the body of `POST /api/sweeps`) and print its grid.
    Sweep(sweep::SweepArgs),
    /// A site report: the compositions a planner can field on one site's victim layouts,
    /// ranked by their chance of reaching everyone within a deadline, with a verdict.
    Report(Box<site_report::ReportArgs>),
    /// Compare team compositions (0 + 1 … 2 + 2) over seeds and scenarios: the team-size
    /// question, as Markdown (docs/team-size.md) or JSON.
    Teams(teams::TeamsArgs),
    /// Measure real-time factor and steps/s per team and detector on the built-in scenarios.
    Bench(bench::BenchArgs),
    /// The drone team against both ground-only baselines (slam_ugv, explorer_ugv) on both
    /// scenarios and generated layouts, as Markdown (docs/baselines.md).
    Baselines(baselines::BaselinesArgs),
    /// Write a stored mission's recording as an MCAP file (Foxglove, Lichtblick).
    Export(export::ExportArgs),
    /// Back the service's SQLite database up while it runs (a consistent, checked copy;
    /// restore with `sar serve --db COPY`).
    Backup(backup::BackupArgs),
    /// List the built-in scenarios.
    Scenarios(scenarios::ListArgs),
    /// Generate, validate or show a scenario.
    Scenario {
        /// What to do with a scenario.
        #[command(subcommand)]
        command: scenarios::ScenarioCommand,
    },
}

/// A failed command: a one-line message for stderr and the exit code.
#[derive(Debug, Clone, PartialEq)]
pub struct CliError {
    /// What was wrong, naming the flag or field (no `error:` prefix, no newline).
    pub message: String,
    /// Process exit code (non-zero).
    pub code: i32,
}

impl CliError {
    /// Bad input found after parsing (exit code 1).
    pub fn input(message: impl Into<String>) -> Self {
        Self {
            message: one_line(&message.into()),
            code: 1,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for CliError {}

/// Collapse a message onto one line (some underlying errors span several).
fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

impl Command {
    /// Run the command, writing its output to stdout.
    pub fn execute(self) -> Result<(), CliError> {
        let out = match self {
            Command::Run(a) => run::execute(&a)?,
            Command::Compare(a) => compare::execute(&a)?,
            Command::Sweep(a) => sweep::execute(&a)?,
            Command::Report(a) => site_report::execute(&a)?,
            Command::Teams(a) => teams::execute(&a)?,
            Command::Bench(a) => bench::execute(&a)?,
            Command::Baselines(a) => baselines::execute(&a)?,
            Command::Export(a) => export::execute(&a)?,
            Command::Backup(a) => backup::execute(&a)?,
            Command::Scenarios(a) => scenarios::list(&a)?,
            Command::Scenario { command } => scenarios::execute(&command)?,
        };
        write_stdout(&out)
    }
}

/// Write all of `text` to stdout; a closed pipe (`sar run --json | head -1`) is not an
/// error worth reporting.
fn write_stdout(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(CliError::input(format!("writing to stdout: {e}"))),
    }
}

/// Print `error: <message>` on one line of stderr and exit with its code.
pub fn exit_with(e: &CliError) -> ! {
    eprintln!("error: {}", e.message);
    std::process::exit(e.code)
}

/// Turn a clap parse error into the CLI's one-line form: `--help` and `--version` print
/// as usual and exit 0; any other error prints one line naming the flag and exits 2,
/// e.g. `error: --team: unknown value 'x', expected one of: uav_ugv, slam_ugv`.
pub fn exit_on_parse_error(e: clap::Error) -> ! {
    use clap::error::ErrorKind;
    match e.kind() {
        ErrorKind::DisplayHelp
        | ErrorKind::DisplayVersion
        | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => e.exit(),
        _ => exit_with(&CliError {
            message: parse_error_line(&e),
            code: 2,
        }),
    }
}

/// The one-line message of a clap error (see [`exit_on_parse_error`]).
pub fn parse_error_line(e: &clap::Error) -> String {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    if matches!(
        e.kind(),
        ErrorKind::InvalidValue | ErrorKind::ValueValidation
    ) {
        let flag = match e.get(ContextKind::InvalidArg) {
            Some(ContextValue::String(s)) => s.split_whitespace().next().map(str::to_owned),
            _ => None,
        };
        let value = match e.get(ContextKind::InvalidValue) {
            Some(ContextValue::String(s)) => Some(s.clone()),
            _ => None,
        };
        let reason = std::error::Error::source(e)
            .map(|s| s.to_string())
            .or_else(|| match e.get(ContextKind::ValidValue) {
                Some(ContextValue::Strings(v)) => Some(format!(
                    "unknown value '{}', expected one of: {}",
                    value.clone().unwrap_or_default(),
                    v.join(", ")
                )),
                _ => None,
            });
        if let (Some(flag), Some(reason)) = (flag, reason) {
            return one_line(&format!("{flag}: {reason}"));
        }
    }
    // Generic: the error's text up to the usage line, on one line, without the prefix.
    let text = e.render().to_string();
    let head: Vec<&str> = text
        .lines()
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .collect();
    let line = one_line(&head.join(" "));
    line.strip_prefix("error: ").unwrap_or(&line).to_owned()
}
