//! `sar`: the SAR Mission Control service (default) and its headless CLI.
//! Thin: parse flags, set up tracing, hand over to the library ([`sar_server::cli`] for the
//! CLI commands, [`sar_server::run_service`] for `sar serve` and a bare `sar`,
//! [`sar_server::run_worker_node`] for `sar worker`).
use clap::{Parser, Subcommand};
use sar_server::cli;
use sar_server::config::{ServeConfig, WorkerConfig};
use sar_server::logging::{self, LogFormat, LogStream};

#[derive(Parser)]
#[command(
    name = "sar",
    version = sar_server::provenance::VERSION_LINE,
    about = "SAR Mission Control: simulate, serve and compare search-and-rescue missions",
    // `sar` alone serves: the service flags (and their environment variables) apply to it,
    // and they cannot be mixed with a subcommand.
    args_conflicts_with_subcommands = true
)]
struct Cli {
    /// Service flags for `sar` with no subcommand (same as `sar serve`).
    #[command(flatten)]
    serve: ServeConfig,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Run the HTTP service (API + dashboard). The default when no subcommand is given.
    Serve(ServeConfig),
    /// Run a worker-only node on a shared PostgreSQL database: claim, simulate and store
    /// missions that API nodes accepted (docs/operations.md, "Scaling out").
    Worker(WorkerConfig),
    #[command(flatten)]
    Cli(cli::Command),
}

fn main() {
    // Before anything else (threads, files): it may execute this binary again.
    sar_server::string_functions::reexec_if_helpful();
    let parsed = Cli::try_parse().unwrap_or_else(|e| cli::exit_on_parse_error(e));
    match parsed.command {
        Some(Command::Cli(command)) => {
            // Logs to stderr, quiet by default: stdout carries the results (`--json`).
            // sqlx's slow-statement warnings (a loaded machine's scratch store) are not
            // the command's business: errors keep to one line.
            logging::init(LogFormat::Text, LogStream::Stderr, "warn,sqlx::query=error");
            if let Err(e) = command.execute() {
                cli::exit_with(&e);
            }
        }
        Some(Command::Serve(config)) => serve(config),
        Some(Command::Worker(config)) => run(
            config.log_format,
            sar_server::run_worker_node(config, sar_server::shutdown_signal()),
        ),
        None => serve(parsed.serve),
    }
}

fn serve(config: ServeConfig) {
    run(config.log_format, sar_server::run_service(config));
}

/// Run a node (`serve` or `worker`) to its end, logging to stdout in `log_format`; a
/// start-up error is one line, exit 1.
fn run(log_format: LogFormat, node: impl std::future::Future<Output = anyhow::Result<()>>) {
    logging::init(log_format, LogStream::Stdout, "info");
    let result = tokio::runtime::Runtime::new()
        .map_err(anyhow::Error::from)
        .and_then(|rt| rt.block_on(node));
    if let Err(e) = result {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}
