//! Persistence: the queue and the history behind one narrow interface, [`MissionStore`].
//!
//! Everything the rest of the service needs from persistence goes through this trait:
//! the queue (enqueue, claim, report progress, finish / fail / re-queue, cancel, recover
//! after a crash) and the history (missions, frames, results, batches, scenarios).
//!
//! # Layout
//! - this file: the trait and the types it speaks in; no database library appears here.
//! - [`location`]: `--db` parsed: a SQLite file or a `postgres://` URL.
//! - [`sqlite`]: the embedded backend (its SQL, its start-up checks): one process.
//! - [`postgres`]: the shared backend (its SQL, leases and their sweeper, LISTEN/NOTIFY
//!   wake-ups): any number of API and worker nodes on one database.
//! - [`rows`]: stored rows decoded into these types, once for both backends.
//! - [`shared`]: the statements both backends run word for word (the history's reads).
//! - [`testing`]: fixtures of the behaviour suite both backends pass.
//! - [`cache`]: the one read cache of missions, in front of any backend.
//! - [`health`]: writes that fail for a full disk or an I/O error, counted and watched
//!   (the degraded state of `/healthz`).
//! - [`journal`]: the queue's log lines (each mission accepted, cancels).
//! - [`frames`]: how a mission's recorded frames and events are encoded in one blob.
//! - [`retention`]: the oldest recordings pruned beyond a size or an age (bounded disk).
//! - [`paging`]: missions read a page at a time, oldest first (streamed exports).
//!
//! Live frames are the other half of the interface: [`crate::live::LiveHub`] (in-process
//! broadcast), relayed between nodes by [`crate::live_relay`].
//!
//! # Exactly-once results
//! A claim hands out a fresh random token; `finish`, `fail`, `requeue` and progress
//! reports only take effect while the row is still `running` under that token, so a
//! worker that lost its claim (a re-queue after a restart, or on PostgreSQL an expired
//! lease swept back to the queue) can never store a second result.

use std::sync::Arc;

use axum::body::Bytes;
use futures::future::BoxFuture;
use sim_core::{Detector, Scenario};

use crate::domain::model::RunResult;
use tokio::sync::Notify;
use uuid::Uuid;

pub mod cache;
pub mod frames;
pub mod health;
pub mod journal;
pub mod location;
pub mod paging;
pub mod postgres;
pub mod retention;
pub(crate) mod rows;
pub(crate) mod shared;
pub mod sqlite;
pub mod testing;

pub use location::DbLocation;
pub use postgres::LeasePolicy;
pub use retention::RetentionPolicy;

use crate::domain::model::{
    BatchRecord, MissionFilter, MissionPage, MissionRecord, MissionSpec, MissionStatus,
    MissionView, NewBatch, NewMission, StatusCounts,
};

/// What can go wrong in the store.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    /// Accepting the missions would exceed the queue capacity.
    #[error("queue full: {depth} queued, capacity {capacity}")]
    QueueFull {
        /// Missions queued now.
        depth: usize,
        /// The capacity.
        capacity: usize,
    },
    /// A scenario with this name already exists.
    #[error("scenario name taken: {0}")]
    NameTaken(String),
    /// The pagination cursor is not one we issued.
    #[error("invalid cursor")]
    BadCursor,
    /// The database stayed locked beyond the busy timeout (temporary: retry).
    #[error("database busy: {0}")]
    Busy(BackendError),
    /// The batch changed while a request was being planned on it (retry the request).
    #[error("conflict: {0}")]
    Conflict(String),
    /// The disk holding the database is full (SQLite `SQLITE_FULL`, PostgreSQL SQLSTATE
    /// `53100`): the write was rolled back whole, nothing of it is stored; the same write
    /// succeeds once space is freed (see [`health`]).
    #[error("disk full: {0}")]
    DiskFull(BackendError),
    /// The database could not read or write its files (SQLite `SQLITE_IOERR`, PostgreSQL
    /// class `58`): the write was rolled back whole; temporary or a failing disk.
    #[error("storage I/O error: {0}")]
    Io(BackendError),
    /// Any other database error.
    #[error("database error: {0}")]
    Db(BackendError),
    /// A stored document does not parse (corruption or an incompatible writer).
    #[error("corrupt stored data: {0}")]
    Corrupt(String),
}

/// A backend's own error, kept whole for the logs; each backend sorts its errors into
/// [`StoreError::Busy`] and [`StoreError::Db`] itself.
pub type BackendError = Box<dyn std::error::Error + Send + Sync>;

/// A worker's hold on a running mission.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Claim {
    /// The mission.
    pub id: Uuid,
    /// Random per claim; only its holder can finish the mission.
    pub token: String,
}

/// A mission handed to a worker.
#[derive(Debug, Clone)]
pub struct ClaimedMission {
    /// The hold.
    pub claim: Claim,
    /// What to run.
    pub spec: MissionSpec,
    /// The inline scenario, if the request had one.
    pub scenario_spec: Option<Scenario>,
    /// 1 for the first start, more after re-queues.
    pub attempt: i64,
    /// Its batch (or sweep), for the log.
    pub batch_id: Option<Uuid>,
}

/// Answer to a progress report.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ProgressAck {
    /// Someone asked to cancel the mission: stop and finish as `cancelled`.
    pub cancel_requested: bool,
    /// The claim is still ours (false: stop without storing anything).
    pub owned: bool,
}

impl ProgressAck {
    /// From the `cancel_requested` flag a progress update returned (`None`: no row was
    /// updated, the claim is no longer ours).
    pub(crate) fn from_flag(cancel_requested: Option<i64>) -> Self {
        Self {
            cancel_requested: cancel_requested.is_some_and(|c| c != 0),
            owned: cancel_requested.is_some(),
        }
    }
}

/// What `cancel` did.
#[derive(Debug, Clone)]
pub enum CancelOutcome {
    /// It was queued and is now cancelled (no result).
    Cancelled(Box<MissionRecord>),
    /// It is running; its worker has been asked to stop.
    Requested,
    /// It had already finished with this status.
    Finished(MissionStatus),
    /// No such mission.
    NotFound,
}

/// A page of [`MissionStore::missions_after`]: its missions, oldest first, and the
/// position to go on after.
pub type MissionsAfter = (Vec<MissionRecord>, Option<i64>);

/// Recorded frames and events of one mission, compressed.
#[derive(Debug, Clone)]
pub struct FramesBlob {
    /// How `data` is encoded: `zstd+msgpack-chunks` (written as the mission ran) or
    /// `zstd+msgpack` (whole; earlier versions), see [`frames`].
    pub encoding: String,
    /// Frames in it.
    pub frame_count: i64,
    /// Events in it.
    pub event_count: i64,
    /// Size of the serialised document before compression, bytes.
    pub raw_bytes: i64,
    /// The encoded document.
    pub data: Vec<u8>,
}

/// A finished run to store.
#[derive(Debug, Clone)]
pub struct Completion {
    /// `finished` or `cancelled`.
    pub status: MissionStatus,
    /// The result (wall time set).
    pub result: crate::domain::model::RunResult,
    /// Its frames and events.
    pub frames: FramesBlob,
}

/// A batch or sweep in a listing.
#[derive(Debug, Clone)]
pub struct BatchSummary {
    /// Id.
    pub id: Uuid,
    /// `batch` or `sweep`.
    pub kind: String,
    /// Unix ms.
    pub created_at: i64,
    /// Labels.
    pub tags: Vec<String>,
    /// Free text.
    pub note: String,
    /// Missions that count, by status (retried attempts not counted).
    pub counts: StatusCounts,
}

/// What cancelling a batch did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct BatchCancel {
    /// Queued missions cancelled.
    pub cancelled: u64,
    /// Running missions asked to stop (they end `cancelled` within a progress report).
    pub stopping: u64,
}

/// A failed or cancelled mission to run again.
#[derive(Debug, Clone)]
pub struct RetrySource {
    /// The attempt.
    pub id: Uuid,
    /// Its request.
    pub spec: MissionSpec,
    /// Its inline scenario.
    pub scenario_spec: Option<Scenario>,
    /// Its sweep point.
    pub sweep_point: Option<u32>,
}

/// Which stored results a comparison uses.
#[derive(Debug, Clone, Default)]
pub struct ResultFilter {
    /// Scenario name.
    pub scenario: Option<String>,
    /// Detector.
    pub detector: Option<Detector>,
    /// Batch.
    pub batch: Option<Uuid>,
}

/// The persistence interface of the service; see the module docs.
pub trait MissionStore: Send + Sync + 'static {
    // ---- queue ----

    /// Store a batch (optional) and its missions as `queued`, atomically, unless the queue
    /// would then hold more than `capacity` missions. Durable when this returns.
    fn enqueue<'a>(
        &'a self,
        batch: Option<&'a NewBatch>,
        missions: &'a [NewMission],
        capacity: usize,
    ) -> BoxFuture<'a, Result<(), StoreError>>;

    /// Take the next queued mission (highest priority, oldest first) for `worker`.
    fn claim<'a>(
        &'a self,
        worker: &'a str,
    ) -> BoxFuture<'a, Result<Option<ClaimedMission>, StoreError>>;

    /// Record simulated progress; learn whether a cancel was asked for.
    fn report_progress<'a>(
        &'a self,
        claim: &'a Claim,
        sim_time_s: f64,
    ) -> BoxFuture<'a, Result<ProgressAck, StoreError>>;

    /// Store the result, victims and frames once; `false` if the claim was lost.
    fn finish<'a>(
        &'a self,
        claim: &'a Claim,
        done: &'a Completion,
    ) -> BoxFuture<'a, Result<bool, StoreError>>;

    /// Mark the mission failed with `error`; `false` if the claim was lost.
    fn fail<'a>(
        &'a self,
        claim: &'a Claim,
        error: &'a str,
    ) -> BoxFuture<'a, Result<bool, StoreError>>;

    /// Put a running mission back in the queue (graceful shutdown); `false` if lost.
    fn requeue<'a>(&'a self, claim: &'a Claim) -> BoxFuture<'a, Result<bool, StoreError>>;

    /// At start-up: missions whose holder is gone go back to `queued`; returns how many.
    /// SQLite (one process): every mission left `running`. PostgreSQL: only those whose
    /// lease expired, never one a live node is running.
    fn recover_running(&self) -> BoxFuture<'_, Result<u64, StoreError>>;

    /// Cancel a queued mission, or ask the worker of a running one to stop.
    fn cancel(&self, id: Uuid) -> BoxFuture<'_, Result<CancelOutcome, StoreError>>;

    /// Missions waiting.
    fn queue_depth(&self) -> BoxFuture<'_, Result<usize, StoreError>>;

    /// Notified when another process queued missions (or returned some to the queue), so
    /// idle workers wake at once; `None` when only this process's own submissions wake
    /// them (SQLite: other processes are noticed by the workers' polling).
    fn queue_signal(&self) -> Option<Arc<Notify>> {
        None
    }

    /// Announce this node (it runs workers) and the URL of its internal live endpoint,
    /// from which API nodes relay the streams of the missions it runs. Nothing to do on
    /// a backend of one process (SQLite: the only node serves its own viewers).
    fn announce_node<'a>(
        &'a self,
        _live_url: &'a str,
        _workers: usize,
    ) -> BoxFuture<'a, Result<(), StoreError>> {
        Box::pin(async { Ok(()) })
    }

    /// The live endpoint of the node running mission `id` now, if another node may run
    /// it (`None` on SQLite, for a mission not running, or a node that announced none).
    fn live_endpoint(&self, _id: Uuid) -> BoxFuture<'_, Result<Option<String>, StoreError>> {
        Box::pin(async { Ok(None) })
    }

    // ---- history ----

    /// One mission.
    fn mission(&self, id: Uuid) -> BoxFuture<'_, Result<Option<MissionRecord>, StoreError>>;

    /// The inline scenario of a mission (`None` if it used a named one or does not exist).
    fn mission_scenario_spec(
        &self,
        id: Uuid,
    ) -> BoxFuture<'_, Result<Option<Scenario>, StoreError>>;

    /// A page of missions, newest first; `cursor` is a previous page's `next`.
    fn list<'a>(
        &'a self,
        filter: &'a MissionFilter,
        cursor: Option<&'a str>,
        limit: usize,
    ) -> BoxFuture<'a, Result<MissionPage, StoreError>>;

    /// Every mission matching `filter`, oldest first (CSV export).
    fn all_missions<'a>(
        &'a self,
        filter: &'a MissionFilter,
    ) -> BoxFuture<'a, Result<Vec<MissionRecord>, StoreError>>;

    /// The recorded frames of a finished mission.
    fn frames(&self, id: Uuid) -> BoxFuture<'_, Result<Option<FramesBlob>, StoreError>>;

    /// Results of `finished` missions matching `filter` (comparisons).
    fn results<'a>(
        &'a self,
        filter: &'a ResultFilter,
    ) -> BoxFuture<'a, Result<Vec<RunResult>, StoreError>>;

    /// A batch and its missions in short.
    fn batch(&self, id: Uuid) -> BoxFuture<'_, Result<Option<BatchRecord>, StoreError>>;

    /// A sweep's finished results with their grid points.
    fn sweep_results(&self, id: Uuid) -> BoxFuture<'_, Result<Vec<(u32, RunResult)>, StoreError>>;

    /// Batches, sweeps and reports (`kind`: only `batch`, `sweep` or `report`), newest first.
    fn batches<'a>(
        &'a self,
        kind: Option<&'a str>,
    ) -> BoxFuture<'a, Result<Vec<BatchSummary>, StoreError>>;

    /// Cancel a batch's queued missions and ask its running ones to stop; `None` when
    /// there is no such batch.
    fn cancel_batch(&self, id: Uuid) -> BoxFuture<'_, Result<Option<BatchCancel>, StoreError>>;

    /// A batch's failed and cancelled missions that no retry replaces yet, oldest first.
    fn retry_sources(&self, id: Uuid) -> BoxFuture<'_, Result<Vec<RetrySource>, StoreError>>;

    /// Replace a batch's tags and/or note; `false` when there is no such batch.
    fn annotate_batch<'a>(
        &'a self,
        id: Uuid,
        tags: Option<&'a [String]>,
        note: Option<&'a str>,
    ) -> BoxFuture<'a, Result<bool, StoreError>>;

    /// Store a custom scenario (already validated); `NameTaken` if the name exists.
    fn insert_scenario<'a>(
        &'a self,
        scenario: &'a Scenario,
    ) -> BoxFuture<'a, Result<(), StoreError>>;

    /// A stored custom scenario.
    fn scenario<'a>(&'a self, name: &'a str)
    -> BoxFuture<'a, Result<Option<Scenario>, StoreError>>;

    /// All stored custom scenarios, by name.
    fn scenarios(&self) -> BoxFuture<'_, Result<Vec<Scenario>, StoreError>>;

    // ---- answers and lifetime ----

    /// The JSON answer of `GET /api/missions/{id}` (its [`MissionView`]), `None` when
    /// there is no such mission. Serialised from [`mission`](Self::mission) here;
    /// [`cache::CachedStore`] keeps it for finished missions, which never change.
    fn mission_json(&self, id: Uuid) -> BoxFuture<'_, Result<Option<Bytes>, StoreError>> {
        Box::pin(async move { self.mission(id).await?.map(view_json).transpose() })
    }

    /// Close the backend's connections at shutdown, once the workers have stopped.
    fn close(&self) -> BoxFuture<'_, ()>;

    // ---- storage health (a full disk, I/O errors; see [`health`]) ----

    /// The backend's storage health: its failures and degraded state.
    fn storage_health(&self) -> Option<Arc<health::StorageHealth>>;

    /// One small write that is committed (SQLite: the header's `user_version` rewritten
    /// unchanged; PostgreSQL: a transaction id committed), to learn whether writes are
    /// stored again after a full disk; changes no data.
    fn write_probe(&self) -> BoxFuture<'_, Result<(), StoreError>>;

    // ---- retention (bounded disk, see [`retention`]) ----

    /// Delete the recordings `policy` no longer keeps (the oldest first), marking their
    /// missions `recording_pruned_at`; returns those missions.
    fn prune_recordings<'a>(
        &'a self,
        policy: &'a RetentionPolicy,
    ) -> BoxFuture<'a, Result<Vec<Uuid>, StoreError>>;

    /// Bytes of the stored (compressed) recordings.
    fn recording_bytes(&self) -> BoxFuture<'_, Result<u64, StoreError>>;

    /// Size of the database on disk, bytes (SQLite: its pages, free ones included, which
    /// new recordings reuse; PostgreSQL: `pg_database_size`).
    fn database_bytes(&self) -> BoxFuture<'_, Result<u64, StoreError>>;

    /// Up to `limit` missions matching `filter`, oldest first, after the one whose
    /// position was `after` (`None`: from the first), and the position to go on after:
    /// the pages of a streamed `missions.csv` (see [`paging`]).
    fn missions_after<'a>(
        &'a self,
        filter: &'a MissionFilter,
        after: Option<i64>,
        limit: usize,
    ) -> BoxFuture<'a, Result<MissionsAfter, StoreError>>;
}

/// The JSON of a mission's [`MissionView`].
pub(crate) fn view_json(record: MissionRecord) -> Result<Bytes, StoreError> {
    let id = record.id;
    serde_json::to_vec(&MissionView::from(record))
        .map(Bytes::from)
        .map_err(|e| StoreError::Corrupt(format!("serialising mission {id}: {e}")))
}

/// Open the store the service runs on, behind the read [`cache`]: the SQLite file
/// (created and migrated, proven writable, its errors explained) or the PostgreSQL
/// database (migrated; claims held under `leases`).
pub async fn open(db: &DbLocation, leases: LeasePolicy) -> anyhow::Result<Arc<dyn MissionStore>> {
    let backend: Arc<dyn MissionStore> = match db {
        DbLocation::Sqlite(path) => Arc::new(sqlite::SqliteStore::open(path).await?),
        DbLocation::Postgres(url) => Arc::new(postgres::PgStore::open(url, leases).await?),
    };
    Ok(Arc::new(cache::CachedStore::new(backend)))
}

/// The databases' own errors sorted for the trait. [`StoreError::Busy`] (temporary:
/// retry) is SQLite's `SQLITE_BUSY` (5) and `SQLITE_LOCKED` (6) with their extended
/// codes; PostgreSQL's serialization failures, deadlocks and lock timeouts (SQLSTATE
/// 40001, 40P01, 55P03); and a lost or unavailable connection (a restarting PostgreSQL).
/// [`StoreError::DiskFull`] is `SQLITE_FULL` (13) and SQLSTATE 53100;
/// [`StoreError::Io`] is `SQLITE_IOERR` (10, with its extended codes) and class 58
/// (58000, 58030). Anything else is [`StoreError::Db`].
impl From<sqlx::Error> for StoreError {
    fn from(e: sqlx::Error) -> Self {
        // The only unique key a client can race for is a retry's `retry_of`.
        if let sqlx::Error::Database(d) = &e
            && d.is_unique_violation()
            && d.message().contains("retry_of")
        {
            return Self::Conflict("that mission was retried meanwhile".into());
        }
        Storage::of(&e).wrap(e)
    }
}

/// How [`From<sqlx::Error>`](StoreError) sorts a database error.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Storage {
    Busy,
    Full,
    Io,
    Other,
}

impl Storage {
    fn of(e: &sqlx::Error) -> Self {
        match e {
            sqlx::Error::Io(_) | sqlx::Error::PoolTimedOut => Self::Busy,
            sqlx::Error::Database(d) => {
                if let Some(pg) = d.try_downcast_ref::<sqlx::postgres::PgDatabaseError>() {
                    Self::of_sqlstate(pg.code())
                } else {
                    d.code()
                        .and_then(|c| c.parse::<i32>().ok())
                        .map_or(Self::Other, Self::of_sqlite)
                }
            }
            _ => Self::Other,
        }
    }

    /// A SQLite result code (primary code in the low byte).
    fn of_sqlite(code: i32) -> Self {
        match code & 0xff {
            5 | 6 => Self::Busy,
            13 => Self::Full,
            10 => Self::Io,
            _ => Self::Other,
        }
    }

    /// A PostgreSQL SQLSTATE.
    fn of_sqlstate(code: &str) -> Self {
        match code {
            "40001" | "40P01" | "55P03" | "57P01" | "57P03" => Self::Busy,
            "53100" => Self::Full,
            c if c.starts_with("58") => Self::Io,
            _ => Self::Other,
        }
    }

    fn wrap(self, e: sqlx::Error) -> StoreError {
        let e: BackendError = Box::new(e);
        match self {
            Self::Busy => StoreError::Busy(e),
            Self::Full => StoreError::DiskFull(e),
            Self::Io => StoreError::Io(e),
            Self::Other => StoreError::Db(e),
        }
    }
}

/// `impl MissionStore for $backend` by forwarding every method to the backend's inherent
/// `async fn do_<method>` (one list of signatures for both backends), each call watched
/// by the backend's `health: Arc<StorageHealth>` (a read, or a write with what proves it
/// stored something; see [`health`]); `$extra` items (trait methods with a body of their
/// own) go into the same impl.
macro_rules! forward_to_backend {
    ($backend:ty { $($extra:item)* }) => {
        impl $crate::store::MissionStore for $backend {
            fn enqueue<'a>(
                &'a self,
                batch: Option<&'a NewBatch>,
                missions: &'a [NewMission],
                capacity: usize,
            ) -> BoxFuture<'a, Result<(), StoreError>> {
                Box::pin(self.health.write(self.do_enqueue(batch, missions, capacity), |_| true))
            }
            fn claim<'a>(
                &'a self,
                worker: &'a str,
            ) -> BoxFuture<'a, Result<Option<ClaimedMission>, StoreError>> {
                Box::pin(self.health.write(self.do_claim(worker), Option::is_some))
            }
            fn report_progress<'a>(
                &'a self,
                claim: &'a Claim,
                sim_time_s: f64,
            ) -> BoxFuture<'a, Result<ProgressAck, StoreError>> {
                Box::pin(self.health.write(self.do_progress(claim, sim_time_s), |a| a.owned))
            }
            fn finish<'a>(
                &'a self,
                claim: &'a Claim,
                done: &'a Completion,
            ) -> BoxFuture<'a, Result<bool, StoreError>> {
                Box::pin(self.health.write(self.do_finish(claim, done), |b| *b))
            }
            fn fail<'a>(
                &'a self,
                claim: &'a Claim,
                error: &'a str,
            ) -> BoxFuture<'a, Result<bool, StoreError>> {
                Box::pin(self.health.write(self.do_fail(claim, error), |b| *b))
            }
            fn requeue<'a>(&'a self, claim: &'a Claim) -> BoxFuture<'a, Result<bool, StoreError>> {
                Box::pin(self.health.write(self.do_requeue(claim), |b| *b))
            }
            fn recover_running(&self) -> BoxFuture<'_, Result<u64, StoreError>> {
                Box::pin(self.health.write(self.do_recover(), |n| *n > 0))
            }
            fn cancel(&self, id: Uuid) -> BoxFuture<'_, Result<CancelOutcome, StoreError>> {
                Box::pin(self.health.write(self.do_cancel(id), |o| matches!(o, $crate::store::CancelOutcome::Cancelled(_) | $crate::store::CancelOutcome::Requested)))
            }
            fn queue_depth(&self) -> BoxFuture<'_, Result<usize, StoreError>> {
                Box::pin(self.health.read(self.do_queue_depth()))
            }
            fn mission(&self, id: Uuid) -> BoxFuture<'_, Result<Option<MissionRecord>, StoreError>> {
                Box::pin(self.health.read(self.do_mission(id)))
            }
            fn mission_scenario_spec(
                &self,
                id: Uuid,
            ) -> BoxFuture<'_, Result<Option<Scenario>, StoreError>> {
                Box::pin(self.health.read(self.do_mission_scenario_spec(id)))
            }
            fn list<'a>(
                &'a self,
                filter: &'a MissionFilter,
                cursor: Option<&'a str>,
                limit: usize,
            ) -> BoxFuture<'a, Result<MissionPage, StoreError>> {
                Box::pin(self.health.read(self.do_list(filter, cursor, limit)))
            }
            fn all_missions<'a>(
                &'a self,
                filter: &'a MissionFilter,
            ) -> BoxFuture<'a, Result<Vec<MissionRecord>, StoreError>> {
                Box::pin(self.health.read(self.do_all_missions(filter)))
            }
            fn frames(&self, id: Uuid) -> BoxFuture<'_, Result<Option<FramesBlob>, StoreError>> {
                Box::pin(self.health.read(self.do_frames(id)))
            }
            fn results<'a>(
                &'a self,
                filter: &'a ResultFilter,
            ) -> BoxFuture<'a, Result<Vec<RunResult>, StoreError>> {
                Box::pin(self.health.read(self.do_results(filter)))
            }
            fn batch(&self, id: Uuid) -> BoxFuture<'_, Result<Option<BatchRecord>, StoreError>> {
                Box::pin(self.health.read(self.do_batch(id)))
            }
            fn sweep_results(
                &self,
                id: Uuid,
            ) -> BoxFuture<'_, Result<Vec<(u32, RunResult)>, StoreError>> {
                Box::pin(self.health.read(self.do_sweep_results(id)))
            }
            fn batches<'a>(
                &'a self,
                kind: Option<&'a str>,
            ) -> BoxFuture<'a, Result<Vec<$crate::store::BatchSummary>, StoreError>> {
                Box::pin(self.health.read(self.do_batches(kind)))
            }
            fn cancel_batch(
                &self,
                id: Uuid,
            ) -> BoxFuture<'_, Result<Option<$crate::store::BatchCancel>, StoreError>> {
                Box::pin(self.health.write(self.do_cancel_batch(id), |c| c.is_some()))
            }
            fn retry_sources(
                &self,
                id: Uuid,
            ) -> BoxFuture<'_, Result<Vec<$crate::store::RetrySource>, StoreError>> {
                Box::pin(self.health.read(self.do_retry_sources(id)))
            }
            fn annotate_batch<'a>(
                &'a self,
                id: Uuid,
                tags: Option<&'a [String]>,
                note: Option<&'a str>,
            ) -> BoxFuture<'a, Result<bool, StoreError>> {
                Box::pin(self.health.write(self.do_annotate_batch(id, tags, note), |b| *b))
            }
            fn insert_scenario<'a>(
                &'a self,
                scenario: &'a Scenario,
            ) -> BoxFuture<'a, Result<(), StoreError>> {
                Box::pin(self.health.write(self.do_insert_scenario(scenario), |_| true))
            }
            fn scenario<'a>(
                &'a self,
                name: &'a str,
            ) -> BoxFuture<'a, Result<Option<Scenario>, StoreError>> {
                Box::pin(self.health.read(self.do_scenario(name)))
            }
            fn scenarios(&self) -> BoxFuture<'_, Result<Vec<Scenario>, StoreError>> {
                Box::pin(self.health.read(self.do_scenarios()))
            }
            fn close(&self) -> BoxFuture<'_, ()> {
                Box::pin(self.do_close())
            }
            fn storage_health(&self) -> Option<std::sync::Arc<$crate::store::health::StorageHealth>> {
                Some(self.health.clone())
            }
            fn write_probe(&self) -> BoxFuture<'_, Result<(), StoreError>> {
                Box::pin(self.health.write(self.do_write_probe(), |_| true))
            }
            fn prune_recordings<'a>(
                &'a self,
                policy: &'a $crate::store::RetentionPolicy,
            ) -> BoxFuture<'a, Result<Vec<Uuid>, StoreError>> {
                Box::pin(self.health.write(self.do_prune_recordings(policy), |ids| !ids.is_empty()))
            }
            fn recording_bytes(&self) -> BoxFuture<'_, Result<u64, StoreError>> {
                Box::pin(self.health.read(self.do_recording_bytes()))
            }
            fn database_bytes(&self) -> BoxFuture<'_, Result<u64, StoreError>> {
                Box::pin(self.health.read(self.do_database_bytes()))
            }
            fn missions_after<'a>(
                &'a self,
                filter: &'a MissionFilter,
                after: Option<i64>,
                limit: usize,
            ) -> BoxFuture<'a, Result<$crate::store::MissionsAfter, StoreError>> {
                Box::pin(self.health.read(self.do_missions_after(filter, after, limit)))
            }
            $($extra)*
        }
    };
}
pub(crate) use forward_to_backend;

#[cfg(test)]
mod sorting_tests {
    use super::Storage;

    #[test]
    fn full_disks_and_io_errors_are_told_apart_from_busy_and_other_errors() {
        // SQLITE_FULL, SQLITE_IOERR_WRITE (778), SQLITE_IOERR_SHMSIZE (4874), SQLITE_BUSY_SNAPSHOT (517).
        assert_eq!(Storage::of_sqlite(13), Storage::Full);
        assert_eq!(Storage::of_sqlite(778), Storage::Io);
        assert_eq!(Storage::of_sqlite(4874), Storage::Io);
        assert_eq!(Storage::of_sqlite(517), Storage::Busy);
        assert_eq!(Storage::of_sqlite(19), Storage::Other);
        assert_eq!(Storage::of_sqlstate("53100"), Storage::Full);
        assert_eq!(Storage::of_sqlstate("58030"), Storage::Io);
        assert_eq!(Storage::of_sqlstate("40001"), Storage::Busy);
        assert_eq!(Storage::of_sqlstate("23505"), Storage::Other);
    }
}
