//! SAR Mission Control service and CLI.
//!
//! # Layout
//! - [`config`]: flags and environment of the service.
//! - [`router`] / [`serve`]: the HTTP service on an injected listener and shutdown future.
//! - `main.rs` (binary `sar`): parses flags and calls into this library.

use std::future::Future;

use axum::{Router, routing::get};
use tokio::net::TcpListener;

pub mod cli;
pub mod config;
pub mod stats;

/// Build the HTTP router. A function so tests can drive the real app.
pub fn router() -> Router {
    Router::new().route("/healthz", get(healthz))
}

async fn healthz() -> &'static str {
    "ok"
}

/// Serve on an already bound listener until `shutdown` resolves.
pub async fn serve(
    listener: TcpListener,
    shutdown: impl Future<Output = ()> + Send + 'static,
) -> anyhow::Result<()> {
    axum::serve(listener, router())
        .with_graceful_shutdown(shutdown)
        .await?;
    Ok(())
}

/// Run the service as the `sar serve` command does: bind, serve until SIGINT/SIGTERM.
pub async fn run_service(config: config::ServeConfig) -> anyhow::Result<()> {
    let listener = TcpListener::bind(config.bind).await?;
    tracing::info!("serving on http://{}", listener.local_addr()?);
    serve(listener, shutdown_signal()).await
}

/// Resolves on SIGINT or SIGTERM.
pub async fn shutdown_signal() {
    let ctrl_c = async {
        let _ = tokio::signal::ctrl_c().await;
    };
    #[cfg(unix)]
    let term = async {
        if let Ok(mut s) = tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate())
        {
            s.recv().await;
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    tokio::select! { _ = ctrl_c => {}, _ = term => {} }
}
