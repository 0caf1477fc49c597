//! SAR Mission Control service and CLI.
//!
//! # Layout
//! The layers run one way: sim-core ← [`domain`] ← [`app`] ← [`http`], [`cli`],
//! [`worker`]; [`store`] speaks in domain types and is reached through [`app`] or
//! directly for plain reads and writes.
//! - [`domain`]: pure types and rules: requests, stored records and answered views,
//!   mission options declared once, validation into plans, sweeps, comparisons and their
//!   CSV, statistics. No HTTP, no SQL.
//! - [`app`]: the use cases over the store: a mission, batch or sweep planned against the
//!   stored scenarios, batch control, a mission's scenario found.
//! - [`store`]: persistence: the narrow queue + history trait, its SQLite and PostgreSQL
//!   backends (all SQL, start-up checks), the one read cache of missions, compact replay
//!   frames, recording retention.
//! - [`http`]: the edge: the [`router`] and its layers, the one JSON error shape (the
//!   domain's refusals and the store's failures mapped to answers), extractors that name
//!   the bad field, the API token and CORS, and `routes/`, one module per resource, whose
//!   handlers only translate HTTP.
//! - [`worker`]: the worker pool running simulations off the async executor, storing each
//!   result with the build that produced it.
//! - [`live`]: the per-mission broadcast of frames to WebSocket viewers, and its last
//!   message; [`live_relay`]: the same streams across nodes (PostgreSQL: a worker node's
//!   internal live endpoint, relayed by the API node a viewer is connected to).
//! - [`recording`]: missions as MCAP files for Foxglove / Lichtblick, and the live
//!   Foxglove WebSocket view (`--foxglove-port`).
//! - [`cli`]: the headless `sar` subcommands (run, compare, teams, sweep, bench, report,
//!   export, scenarios).
//! - [`config`]: flags and environment of the service (`sar serve --help`), checked at
//!   start-up.
//! - [`provenance`]: the build identity of the simulation code (a hash of sim-core's
//!   sources and data made by `build.rs`), recorded with every result.
//! - [`metrics`]: the Prometheus metrics of `/metrics`.
//! - [`logging`]: the log's two formats (text, coloured on a terminal only; JSON lines
//!   with the request, mission and batch ids of their spans).
//! - [`string_functions`]: re-executes the binary so that glibc's `memset`/`memmove` are
//!   not its AVX-512 variants (slower for rapier's many tiny clears).
//! - `main.rs` (binary `sar`): parses flags and calls into this library.

#![deny(missing_docs)]

use std::future::Future;
use std::ops::Deref;
use std::sync::Arc;
use std::time::Duration;

use tokio::net::TcpListener;
use tokio::sync::watch;

pub mod app;
pub mod cli;
pub mod config;
pub mod domain;
pub mod http;
pub mod live;
pub mod live_relay;
pub mod logging;
pub mod metrics;
pub mod provenance;
pub mod recording;
pub mod store;
pub mod string_functions;
pub mod worker;

pub use http::router;

/// Everything a handler or worker needs, cheap to clone.
#[derive(Clone)]
pub struct AppState(Arc<AppInner>);

/// The shared state behind [`AppState`].
pub struct AppInner {
    /// Queue and history.
    pub store: Arc<dyn store::MissionStore>,
    /// Live frames of running missions.
    pub hub: live::LiveHub,
    /// Streams of missions run by other nodes, relayed here for this node's viewers.
    pub relays: live_relay::Relays,
    /// Wake-ups and run controls of the workers.
    pub workers: worker::WorkerPool,
    /// Prometheus metrics.
    pub metrics: metrics::Metrics,
    /// Which batches grow until a precision is reached (see [`app::control`]).
    pub adaptive: app::control::AdaptiveBatches,
    /// Permits of heavy requests (`--max-heavy-requests`).
    pub heavy: http::heavy::HeavyLimit,
    /// The configuration it was started with.
    pub config: config::ServeConfig,
    /// Turns true when shutdown begins (workers stop claiming, viewers are closed, new
    /// submissions get 503).
    pub shutdown: watch::Receiver<bool>,
}

impl Deref for AppState {
    type Target = AppInner;
    fn deref(&self) -> &AppInner {
        &self.0
    }
}

impl AppState {
    /// Assemble the state around a store.
    pub fn new(
        store: Arc<dyn store::MissionStore>,
        config: config::ServeConfig,
        shutdown: watch::Receiver<bool>,
    ) -> Self {
        let metrics = metrics::Metrics::new();
        if let Some(health) = store.storage_health() {
            metrics.register_storage(&health);
        }
        Self(Arc::new(AppInner {
            store,
            hub: live::LiveHub::default(),
            relays: live_relay::Relays::default(),
            workers: worker::WorkerPool::default(),
            metrics,
            adaptive: Default::default(),
            heavy: http::heavy::HeavyLimit::new(config.max_heavy_requests),
            config,
            shutdown,
        }))
    }
}

/// Run the whole service on an already bound listener until `shutdown` resolves: open and
/// migrate the database, put missions left `running` by a previous process back in the
/// queue, start the workers, serve; then stop accepting, close viewers, give running
/// missions `shutdown_grace_s` to finish (the rest are re-queued) and close the database.
///
/// Tests call this with a listener on `127.0.0.1:0` and a temporary database.
pub async fn serve(
    config: config::ServeConfig,
    listener: TcpListener,
    shutdown: impl Future<Output = ()> + Send + 'static,
) -> anyhow::Result<()> {
    let node = Node::start(config.clone()).await?;
    let state = node.state.clone();
    let mut app = router(state.clone());
    if config.db.is_postgres() && config.workers > 0 {
        // Other API nodes relay the live view of the missions this node runs.
        app = app.merge(live_relay::endpoint::router().with_state(state.clone()));
    }
    node.announce(listener.local_addr()?).await?;
    let foxglove = match config.foxglove_port {
        Some(port) => {
            let listener = recording::live::bind(&config, port).await?;
            tracing::info!("Foxglove WebSocket on ws://{}", listener.local_addr()?);
            Some(tokio::spawn(recording::live::serve(
                state.clone(),
                listener,
            )))
        }
        None => None,
    };
    http::auth::warn_if_exposed(&config, listener.local_addr()?);
    // Logged once the database is open and migrated: from here on the service answers.
    tracing::info!("serving on http://{}", listener.local_addr()?);
    tracing::info!(
        addr = %listener.local_addr()?,
        workers = config.workers,
        db = %config.db,
        string_functions = %string_functions::describe(),
        "SAR Mission Control serving"
    );
    let signal = {
        let stop_tx = node.stop_tx.clone();
        async move {
            shutdown.await;
            tracing::info!("shutting down: no new missions; closing viewers");
            let _ = stop_tx.send(true);
        }
    };
    let served = axum::serve(listener, app)
        .with_graceful_shutdown(signal)
        .await;
    let _ = node.stop_tx.send(true);
    if let Some(task) = foxglove {
        // Its connections close on the shutdown signal; bounded like the workers.
        let _ = tokio::time::timeout(Duration::from_secs(10), task).await;
    }
    node.stop().await;
    served?;
    Ok(())
}

/// Run a worker-only node (`sar worker`) until `shutdown` resolves: claim, simulate and
/// store missions of a shared database; then stop claiming, give running missions
/// `shutdown_grace_s` (0 by default: at once) and put the rest back in the queue.
pub async fn run_worker_node(
    config: config::WorkerConfig,
    shutdown: impl Future<Output = ()> + Send + 'static,
) -> anyhow::Result<()> {
    let config = config.into_serve_config()?;
    let listener = TcpListener::bind(config.bind)
        .await
        .map_err(|e| anyhow::anyhow!("--live-bind {}: {e}", config.bind))?;
    let node = Node::start(config.clone()).await?;
    node.announce(listener.local_addr()?).await?;
    tracing::info!("live endpoint on http://{}", listener.local_addr()?);
    tracing::info!(
        workers = config.workers,
        db = %config.db,
        "worker node ready"
    );
    let live = axum::serve(
        listener,
        live_relay::endpoint::worker_node_router(node.state.clone()),
    )
    .with_graceful_shutdown({
        let stop_tx = node.stop_tx.clone();
        async move {
            shutdown.await;
            tracing::info!(
                "worker node stopping: no new claims; unfinished missions go back to the queue"
            );
            let _ = stop_tx.send(true);
        }
    })
    .await;
    node.stop().await;
    live?;
    Ok(())
}

/// What every node runs, API or worker: the store, the state and the workers.
struct Node {
    store: Arc<dyn store::MissionStore>,
    state: AppState,
    /// Turns true when the node stops (workers stop claiming, viewers close).
    stop_tx: watch::Sender<bool>,
    workers: Vec<tokio::task::JoinHandle<()>>,
    /// Wakes idle workers on other processes' enqueues (PostgreSQL NOTIFY).
    wakeups: Option<tokio::task::JoinHandle<()>>,
}

impl Node {
    /// Validate, open and migrate the database, recover what a previous process left
    /// (SQLite: every running mission; PostgreSQL: expired leases only), start workers.
    async fn start(config: config::ServeConfig) -> anyhow::Result<Self> {
        config.validate()?;
        let store = store::open(&config.db, config.lease_policy()).await?;
        let requeued = store.recover_running().await?;
        if requeued > 0 {
            tracing::info!(
                requeued,
                "missions left running by a previous process are queued again"
            );
        }
        let (stop_tx, stop_rx) = watch::channel(false);
        let workers_n = config.workers;
        let state = AppState::new(store.clone(), config, stop_rx.clone());
        // Ends with the node (it watches `stop_rx`).
        drop(store::health::spawn_probe(store.clone(), stop_rx.clone()));
        let workers = worker::spawn_workers(&state, workers_n, stop_rx);
        let wakeups = worker::relay_queue_signal(&state);
        Ok(Self {
            store,
            state,
            stop_tx,
            workers,
            wakeups,
        })
    }

    /// On a shared database with workers here: tell the other nodes where this node's
    /// internal live endpoint is (`--live-url`, default `http://<addr>`).
    async fn announce(&self, addr: std::net::SocketAddr) -> anyhow::Result<()> {
        let config = &self.state.config;
        if !config.db.is_postgres() || config.workers == 0 {
            return Ok(());
        }
        let url = config
            .live_url
            .clone()
            .unwrap_or_else(|| format!("http://{addr}"));
        self.store.announce_node(&url, config.workers).await?;
        Ok(())
    }

    /// Stop the workers (bounded: the grace period and 30 s more), then close the store.
    async fn stop(self) {
        let _ = self.stop_tx.send(true);
        let grace = self.state.config.shutdown_grace_s;
        let wait = Duration::from_secs_f64(grace) + Duration::from_secs(30);
        if tokio::time::timeout(wait, futures::future::join_all(self.workers))
            .await
            .is_err()
        {
            tracing::warn!("workers did not stop in time; their missions re-run on the next start");
        }
        if let Some(task) = self.wakeups {
            task.abort();
        }
        self.store.close().await;
    }
}

/// Run the service as the `sar serve` command does: bind, serve until SIGINT/SIGTERM.
pub async fn run_service(config: config::ServeConfig) -> anyhow::Result<()> {
    let listener = TcpListener::bind(config.bind).await?;
    serve(config, listener, shutdown_signal()).await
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
