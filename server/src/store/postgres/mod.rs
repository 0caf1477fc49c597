//! The PostgreSQL backend of [`MissionStore`]: one queue and one history shared by any
//! number of API nodes and worker nodes on different machines. Every statement is bound
//! and runtime-checked (`sqlx::query`, no macros), as on SQLite.
//!
//! # The queue between nodes
//! - **Claims**: the highest-priority, oldest queued row, taken with
//!   `FOR UPDATE SKIP LOCKED` so concurrent claimers never wait for, nor take, the same
//!   row; the per-claim token makes `finish`, `fail`, `requeue` and progress exactly-once
//!   as on SQLite.
//! - **Leases**: a claim holds the row until `lease_expires_at` (database clock, `now()`),
//!   pushed forward by every progress report. The [`sweeper`] of every node returns
//!   expired claims to the queue (a node that died, hung or lost its network) and fails
//!   a mission whose lease ran out `max_attempts` times, with the reason stored. The
//!   sweep clears the token, so the old holder's result can never be stored.
//! - **Start-up**: unlike SQLite, a starting node re-queues nothing that is running —
//!   other nodes may be running it; [`recover_running`](MissionStore::recover_running)
//!   only sweeps expired leases.
//! - **Graceful stop**: [`close`](MissionStore::close) re-queues whatever this node still
//!   holds at once (the workers have re-queued theirs already), without waiting for the
//!   lease.
//! - **Wake-ups**: an enqueue sends `NOTIFY sar_queue` with one id (batch or mission) as
//!   payload, never more (its limit is 8,000 bytes); every node LISTENs and wakes its
//!   idle workers ([`queue_signal`](MissionStore::queue_signal)). Idle workers also poll,
//!   so a lost notification costs at most that poll.
//! - **Capacity**: the queue limit is checked and the missions inserted under one
//!   transaction-level advisory lock, so that it holds across all API nodes; a batch is
//!   inserted in one `INSERT … SELECT FROM UNNEST(…)` statement.
//!
//! # Documents
//! Requests, results and scenarios are TEXT (not JSONB, which rewrites numbers such as
//! `-0.0` and `1e-7`), so results read back bit for bit; frames are BYTEA.

use std::sync::{Arc, Mutex};
use std::time::Duration;

use anyhow::Context;
use futures::future::BoxFuture;
use sim_core::Scenario;

use crate::domain::model::RunResult;
use sqlx::postgres::{PgConnectOptions, PgPool, PgPoolOptions};
use sqlx::{Postgres, Row, Transaction};
use tokio::sync::Notify;
use tokio::task::JoinHandle;
use uuid::Uuid;

use crate::domain::model::{
    BatchRecord, MissionFilter, MissionPage, MissionRecord, MissionStatus, NewBatch, NewMission,
    now_ms,
};
use crate::store::rows::{self, to_doc};
use crate::store::{
    CancelOutcome, Claim, ClaimedMission, Completion, FramesBlob, ProgressAck, ResultFilter,
    StoreError,
};

pub mod sweeper;

/// The channel of queue wake-ups.
pub const QUEUE_CHANNEL: &str = "sar_queue";

/// Key of the transaction-level advisory lock that serialises enqueues across API nodes
/// (so the capacity check and the insert are one step). Any constant works; this one
/// spells "sarq".
const ENQUEUE_LOCK: i64 = 0x7361_7271;

/// How claims on this database are held (`--lease-s`, `--max-attempts`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeasePolicy {
    /// How long a claim holds without a progress report.
    pub lease: Duration,
    /// Lost leases after which a mission is failed instead of re-queued.
    pub max_attempts: u32,
}

impl Default for LeasePolicy {
    fn default() -> Self {
        Self {
            lease: Duration::from_secs(30),
            max_attempts: 3,
        }
    }
}

/// Missions, batches, frames, scenarios and nodes in one PostgreSQL database.
pub struct PgStore {
    pool: PgPool,
    /// This process's name in `missions.node` and `nodes`: host, pid and a random part
    /// (pids repeat across machines and restarts).
    node: String,
    policy: LeasePolicy,
    /// Notified on every `NOTIFY sar_queue` (and after a listener reconnect).
    queue_signal: Arc<Notify>,
    /// The sweeper and the listener; stopped by `close`.
    background: Mutex<Vec<JoinHandle<()>>>,
    /// Disk-full and I/O failures of every call (see [`crate::store::health`]).
    health: Arc<crate::store::health::StorageHealth>,
}

impl std::fmt::Debug for PgStore {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PgStore")
            .field("node", &self.node)
            .field("policy", &self.policy)
            .finish_non_exhaustive()
    }
}

fn lease_s(policy: &LeasePolicy) -> f64 {
    policy.lease.as_secs_f64()
}

/// This machine's host name (for node names in logs and `nodes`).
pub(crate) fn host_name() -> String {
    let mut buf = [0u8; 256];
    // SAFETY: the buffer is valid for its length; gethostname NUL-terminates on success.
    let ok = unsafe { libc::gethostname(buf.as_mut_ptr().cast(), buf.len()) } == 0;
    let end = buf.iter().position(|b| *b == 0).unwrap_or(0);
    match std::str::from_utf8(&buf[..end]) {
        Ok(s) if ok && !s.is_empty() => s.to_owned(),
        _ => "host".to_owned(),
    }
}

impl PgStore {
    /// Connect, apply the schema (`migrations/postgres/`), and start this node's sweeper
    /// and queue listener.
    ///
    /// Fails with one message naming the database (password hidden) when it cannot be
    /// reached or migrated.
    pub async fn open(url: &str, policy: LeasePolicy) -> anyhow::Result<Self> {
        let shown = crate::store::DbLocation::Postgres(url.to_owned()).redacted();
        let options: PgConnectOptions = url
            .parse()
            .with_context(|| format!("--db: {shown} is not a valid postgres:// URL"))?;
        let pool = PgPoolOptions::new()
            .max_connections(10)
            .acquire_timeout(Duration::from_secs(10))
            .connect_with(options)
            .await
            .with_context(|| {
                format!(
                    "cannot connect to PostgreSQL at {shown}: is it running, and may this user \
                     connect to that database?"
                )
            })?;
        sqlx::migrate!("../migrations/postgres")
            .run(&pool)
            .await
            .with_context(|| {
                format!(
                    "migrating PostgreSQL database {shown} (a schema from a newer sar needs \
                     that version)"
                )
            })?;
        let node = format!(
            "{}-{}-{}",
            host_name(),
            std::process::id(),
            &Uuid::new_v4().simple().to_string()[..8]
        );
        let queue_signal = Arc::new(Notify::new());
        let background = vec![
            tokio::spawn(sweeper::run(pool.clone(), policy, node.clone())),
            tokio::spawn(listen(pool.clone(), queue_signal.clone())),
        ];
        Ok(Self {
            pool,
            node,
            policy,
            queue_signal,
            background: Mutex::new(background),
            health: Default::default(),
        })
    }

    /// The connection pool (tests look at the tables directly).
    pub fn pool(&self) -> &PgPool {
        &self.pool
    }

    /// This node's name (as stored in `missions.node`).
    pub fn node(&self) -> &str {
        &self.node
    }

    /// Run one sweep now (the sweeper runs them periodically); see [`sweeper::sweep`].
    pub async fn sweep(&self) -> Result<sweeper::Swept, StoreError> {
        sweeper::sweep(&self.pool, self.policy.max_attempts).await
    }

    async fn do_enqueue(
        &self,
        batch: Option<&NewBatch>,
        missions: &[NewMission],
        capacity: usize,
    ) -> Result<(), StoreError> {
        let mut cols = MissionColumns::with_capacity(missions.len());
        for m in missions {
            cols.push(m)?;
        }
        let mut tx = self.begin_write().await?;
        sqlx::query("SELECT pg_advisory_xact_lock($1)")
            .bind(ENQUEUE_LOCK)
            .execute(&mut *tx)
            .await?;
        let depth = Self::depth(&mut tx).await?;
        if depth + missions.len() > capacity {
            return Err(StoreError::QueueFull { depth, capacity });
        }
        if let Some(b) = batch {
            Self::write_batch(&mut tx, b, missions.len()).await?;
        }
        sqlx::query(
            "INSERT INTO missions (id, batch_id, priority, status, scenario, team, detector, \
             seed, request, scenario_spec, time_limit_s, created_at, sweep_point, retry_of) \
             SELECT id, batch_id, priority, 'queued', scenario, team, detector, seed, request, \
                    scenario_spec, time_limit_s, created_at, sweep_point, retry_of \
             FROM UNNEST($1::TEXT[], $2::TEXT[], $3::BIGINT[], $4::TEXT[], $5::TEXT[], \
                         $6::TEXT[], $7::BIGINT[], $8::TEXT[], $9::TEXT[], \
                         $10::DOUBLE PRECISION[], $11::BIGINT[], $12::BIGINT[], $13::TEXT[]) \
                  WITH ORDINALITY \
                  AS m(id, batch_id, priority, scenario, team, detector, seed, request, \
                       scenario_spec, time_limit_s, created_at, sweep_point, retry_of, ord) \
             ORDER BY ord",
        )
        .bind(cols.id)
        .bind(cols.batch_id)
        .bind(cols.priority)
        .bind(cols.scenario)
        .bind(cols.team)
        .bind(cols.detector)
        .bind(cols.seed)
        .bind(cols.request)
        .bind(cols.scenario_spec)
        .bind(cols.time_limit_s)
        .bind(cols.created_at)
        .bind(cols.sweep_point)
        .bind(cols.retry_of)
        .execute(&mut *tx)
        .await?;
        if let Some(first) = missions.first() {
            let id = batch.map_or(first.id, |b| b.id);
            sqlx::query("SELECT pg_notify($1, $2)")
                .bind(QUEUE_CHANNEL)
                .bind(id.to_string())
                .execute(&mut *tx)
                .await?;
        }
        tx.commit().await?;
        Ok(())
    }

    /// A write transaction (rows are locked by the statements themselves).
    async fn begin_write(&self) -> Result<Transaction<'static, Postgres>, StoreError> {
        Ok(self.pool.begin().await?)
    }

    /// A result's victims, in one `INSERT … SELECT FROM UNNEST(…)`.
    async fn insert_victims(
        tx: &mut Transaction<'static, Postgres>,
        id: Uuid,
        victims: &[sim_core::VictimSummary],
    ) -> Result<(), StoreError> {
        let v = victims;
        sqlx::query(
            "INSERT INTO mission_victims (mission_id, victim_id, true_x, true_y, detected_by, \
             detected_at_s, reported_x, reported_y, report_error_m, reached_at_s, \
             passed_undetected_at_s, sightings) \
             SELECT $1, * FROM UNNEST($2::TEXT[], $3::DOUBLE PRECISION[], \
                 $4::DOUBLE PRECISION[], $5::TEXT[], $6::DOUBLE PRECISION[], \
                 $7::DOUBLE PRECISION[], $8::DOUBLE PRECISION[], $9::DOUBLE PRECISION[], \
                 $10::DOUBLE PRECISION[], $11::DOUBLE PRECISION[], $12::BIGINT[])",
        )
        .bind(id.to_string())
        .bind(v.iter().map(|v| v.id.clone()).collect::<Vec<_>>())
        .bind(v.iter().map(|v| v.position[0]).collect::<Vec<_>>())
        .bind(v.iter().map(|v| v.position[1]).collect::<Vec<_>>())
        .bind(v.iter().map(|v| v.detected_by.clone()).collect::<Vec<_>>())
        .bind(v.iter().map(|v| v.detected_at_s).collect::<Vec<_>>())
        .bind(
            v.iter()
                .map(|v| v.reported_position.map(|p| p[0]))
                .collect::<Vec<_>>(),
        )
        .bind(
            v.iter()
                .map(|v| v.reported_position.map(|p| p[1]))
                .collect::<Vec<_>>(),
        )
        .bind(v.iter().map(|v| v.report_error_m).collect::<Vec<_>>())
        .bind(v.iter().map(|v| v.reached_at_s).collect::<Vec<_>>())
        .bind(
            v.iter()
                .map(|v| v.passed_undetected_at_s)
                .collect::<Vec<_>>(),
        )
        .bind(v.iter().map(|v| i64::from(v.sightings)).collect::<Vec<_>>())
        .execute(&mut **tx)
        .await?;
        Ok(())
    }

    async fn do_claim(&self, worker: &str) -> Result<Option<ClaimedMission>, StoreError> {
        let token = Uuid::new_v4().to_string();
        let row = sqlx::query(
            "UPDATE missions SET status = 'running', started_at = $1, attempts = attempts + 1, \
             claim_token = $2, worker = $3, node = $4, sim_time_s = 0, \
             lease_expires_at = now() + make_interval(secs => $5) \
             WHERE seq = (SELECT seq FROM missions WHERE status = 'queued' \
                          ORDER BY priority DESC, seq LIMIT 1 FOR UPDATE SKIP LOCKED) \
             RETURNING id, batch_id, request, scenario_spec, attempts",
        )
        .bind(now_ms())
        .bind(&token)
        .bind(worker)
        .bind(&self.node)
        .bind(lease_s(&self.policy))
        .fetch_optional(&self.pool)
        .await?;
        row.as_ref().map(|r| rows::claimed(r, token)).transpose()
    }

    async fn do_progress(&self, claim: &Claim, sim_time_s: f64) -> Result<ProgressAck, StoreError> {
        let cancel: Option<i64> = sqlx::query_scalar(
            "UPDATE missions SET sim_time_s = $1, \
             lease_expires_at = now() + make_interval(secs => $4) \
             WHERE id = $2 AND claim_token = $3 AND status = 'running' \
             RETURNING cancel_requested",
        )
        .bind(sim_time_s)
        .bind(claim.id.to_string())
        .bind(&claim.token)
        .bind(lease_s(&self.policy))
        .fetch_optional(&self.pool)
        .await?;
        Ok(ProgressAck::from_flag(cancel))
    }

    async fn do_requeue(&self, claim: &Claim) -> Result<bool, StoreError> {
        let n = sqlx::query(concat!(
            "UPDATE missions SET ",
            requeued_columns!(),
            " WHERE id = $1 AND claim_token = $2 AND status = 'running'"
        ))
        .bind(claim.id.to_string())
        .bind(&claim.token)
        .execute(&self.pool)
        .await?
        .rows_affected();
        if n > 0 {
            self.notify(claim.id).await?;
        }
        Ok(n > 0)
    }

    async fn notify(&self, id: Uuid) -> Result<(), StoreError> {
        sqlx::query("SELECT pg_notify($1, $2)")
            .bind(QUEUE_CHANNEL)
            .bind(id.to_string())
            .execute(&self.pool)
            .await?;
        Ok(())
    }

    /// Every claim this node still holds goes back to the queue (graceful stop).
    async fn release_node(&self) -> Result<u64, StoreError> {
        let n = sqlx::query(concat!(
            "UPDATE missions SET ",
            requeued_columns!(),
            " WHERE node = $1 AND status = 'running' AND cancel_requested = 0"
        ))
        .bind(&self.node)
        .execute(&self.pool)
        .await?
        .rows_affected();
        sqlx::query(
            "UPDATE missions SET status = 'cancelled', finished_at = $2, claim_token = NULL, \
             lease_expires_at = NULL \
             WHERE node = $1 AND status = 'running' AND cancel_requested = 1",
        )
        .bind(&self.node)
        .bind(now_ms())
        .execute(&self.pool)
        .await?;
        sqlx::query("DELETE FROM nodes WHERE node = $1")
            .bind(&self.node)
            .execute(&self.pool)
            .await?;
        if n > 0 {
            sqlx::query("SELECT pg_notify($1, $2)")
                .bind(QUEUE_CHANNEL)
                .bind(&self.node)
                .execute(&self.pool)
                .await?;
        }
        Ok(n)
    }

    async fn do_announce_node(&self, live_url: &str, workers: usize) -> Result<(), StoreError> {
        sqlx::query(
            "INSERT INTO nodes (node, live_url, workers) VALUES ($1, $2, $3) \
             ON CONFLICT (node) DO UPDATE SET live_url = $2, workers = $3, heartbeat_at = now()",
        )
        .bind(&self.node)
        .bind(live_url)
        .bind(workers as i64)
        .execute(&self.pool)
        .await?;
        Ok(())
    }

    async fn do_live_endpoint(&self, id: Uuid) -> Result<Option<String>, StoreError> {
        let url: Option<Option<String>> = sqlx::query_scalar(
            "SELECT n.live_url FROM missions m JOIN nodes n ON n.node = m.node \
             WHERE m.id = $1 AND m.status = 'running'",
        )
        .bind(id.to_string())
        .fetch_optional(&self.pool)
        .await?;
        Ok(url.flatten())
    }

    /// Only expired leases: live nodes may be running every other `running` mission.
    async fn do_recover(&self) -> Result<u64, StoreError> {
        Ok(self.sweep().await?.requeued)
    }

    /// A transaction id assigned and committed: a commit record written to the WAL.
    async fn do_write_probe(&self) -> Result<(), StoreError> {
        let mut tx = self.pool.begin().await?;
        sqlx::query("SELECT pg_current_xact_id()::text")
            .execute(&mut *tx)
            .await?;
        tx.commit().await?;
        Ok(())
    }

    async fn do_close(&self) {
        for task in self
            .background
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .drain(..)
        {
            task.abort();
        }
        match self.release_node().await {
            Ok(0) => {}
            Ok(n) => {
                tracing::info!(requeued = n, node = %self.node, "missions this node held are queued again")
            }
            Err(e) => {
                tracing::warn!(error = %e, "releasing this node's missions failed; their leases expire")
            }
        }
        self.pool.close().await;
    }
}

/// The columns a mission returned to the queue gets (its claim void, a fresh start).
macro_rules! requeued_columns {
    () => {
        "status = 'queued', claim_token = NULL, worker = NULL, node = NULL, \
         lease_expires_at = NULL, started_at = NULL, sim_time_s = 0"
    };
}
use requeued_columns;

/// The missions of one enqueue as column arrays, for `UNNEST`.
struct MissionColumns {
    id: Vec<String>,
    batch_id: Vec<Option<String>>,
    priority: Vec<i64>,
    scenario: Vec<String>,
    team: Vec<&'static str>,
    detector: Vec<&'static str>,
    seed: Vec<i64>,
    request: Vec<String>,
    scenario_spec: Vec<Option<String>>,
    time_limit_s: Vec<f64>,
    created_at: Vec<i64>,
    sweep_point: Vec<Option<i64>>,
    retry_of: Vec<Option<String>>,
}

impl MissionColumns {
    fn with_capacity(n: usize) -> Self {
        Self {
            id: Vec::with_capacity(n),
            batch_id: Vec::with_capacity(n),
            priority: Vec::with_capacity(n),
            scenario: Vec::with_capacity(n),
            team: Vec::with_capacity(n),
            detector: Vec::with_capacity(n),
            seed: Vec::with_capacity(n),
            request: Vec::with_capacity(n),
            scenario_spec: Vec::with_capacity(n),
            time_limit_s: Vec::with_capacity(n),
            created_at: Vec::with_capacity(n),
            sweep_point: Vec::with_capacity(n),
            retry_of: Vec::with_capacity(n),
        }
    }

    fn push(&mut self, m: &NewMission) -> Result<(), StoreError> {
        self.id.push(m.id.to_string());
        self.batch_id.push(m.batch_id.map(|b| b.to_string()));
        self.priority.push(m.priority);
        self.scenario.push(m.spec.scenario.clone());
        self.team.push(m.spec.team.as_str());
        self.detector.push(m.spec.detector.as_str());
        // u64 seeds are stored bit for bit in a signed BIGINT.
        self.seed.push(m.spec.seed as i64);
        self.request.push(to_doc("request", &m.spec)?);
        self.scenario_spec.push(
            m.scenario_spec
                .as_ref()
                .map(|s| to_doc("scenario_spec", s))
                .transpose()?,
        );
        self.time_limit_s.push(m.spec.time_limit_s);
        self.created_at.push(m.created_at);
        self.sweep_point.push(m.sweep_point.map(i64::from));
        self.retry_of.push(m.retry_of.map(|r| r.to_string()));
        Ok(())
    }
}

/// This node's LISTEN: every notification (and every reconnect, after which some may
/// have been missed) wakes the idle workers. Runs until aborted by `close`.
async fn listen(pool: PgPool, signal: Arc<Notify>) {
    loop {
        let mut listener = match sqlx::postgres::PgListener::connect_with(&pool).await {
            Ok(l) => l,
            Err(e) => {
                tracing::warn!(error = %e, "LISTEN connection failed; workers poll meanwhile");
                tokio::time::sleep(Duration::from_secs(1)).await;
                continue;
            }
        };
        if let Err(e) = listener.listen(QUEUE_CHANNEL).await {
            tracing::warn!(error = %e, "LISTEN failed; workers poll meanwhile");
            tokio::time::sleep(Duration::from_secs(1)).await;
            continue;
        }
        loop {
            match listener.try_recv().await {
                Ok(Some(_)) => signal.notify_waiters(),
                // The connection was lost and is re-established on the next call.
                Ok(None) => signal.notify_waiters(),
                Err(e) => {
                    tracing::warn!(error = %e, "LISTEN connection lost; reconnecting");
                    tokio::time::sleep(Duration::from_secs(1)).await;
                    break;
                }
            }
        }
    }
}

crate::store::shared::shared_statements!(
    PgStore,
    sqlx::Postgres,
    released: ", lease_expires_at = NULL",
    row_lock: " FOR UPDATE"
);

crate::store::paging::paging_statements!(PgStore);

crate::store::retention::retention_statements!(
    PgStore,
    length: "octet_length",
    db_size: "SELECT CAST(pg_database_size(current_database()) AS BIGINT)"
);

crate::store::forward_to_backend!(PgStore {
    fn queue_signal(&self) -> Option<Arc<Notify>> {
        Some(self.queue_signal.clone())
    }
    fn announce_node<'a>(
        &'a self,
        live_url: &'a str,
        workers: usize,
    ) -> BoxFuture<'a, Result<(), StoreError>> {
        Box::pin(self.do_announce_node(live_url, workers))
    }
    fn live_endpoint(&self, id: Uuid) -> BoxFuture<'_, Result<Option<String>, StoreError>> {
        Box::pin(self.do_live_endpoint(id))
    }
});
