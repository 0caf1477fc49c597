//! `sar`: the SAR Mission Control service (default) and its headless CLI.
//! Thin: parse flags, set up tracing, hand over to the library.
use clap::{Parser, Subcommand};
use sar_server::config::ServeConfig;

#[derive(Parser)]
#[command(
    name = "sar",
    version,
    about = "SAR Mission Control: simulate, serve and compare search-and-rescue missions"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Run the HTTP service (API + dashboard). The default when no subcommand is given.
    Serve(ServeConfig),
}

#[tokio::main]
async fn main() -> anyhow::Result<()> {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| "info".into()),
        )
        .init();
    let cli = Cli::parse();
    match cli.command {
        Some(Command::Serve(config)) => sar_server::run_service(config).await,
        None => sar_server::run_service(ServeConfig::default()).await,
    }
}
