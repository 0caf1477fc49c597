//! The SQLite backend of [`MissionStore`]: every SQL statement of the service lives here
//! (and the write probe of [`startup`]), all with bound parameters, all runtime-checked
//! (`sqlx::query`, no macros), so a fresh build needs no database.
//!
//! The database runs in WAL mode (readers never block the writer), `synchronous = FULL`
//! (an accepted mission survives a power cut, not only a crash), with a busy timeout so
//! concurrent writers wait instead of failing, and foreign keys on. Write transactions
//! that read first start with `BEGIN IMMEDIATE`, so they take the write lock up front and
//! cannot fail half-way with `SQLITE_BUSY` on lock upgrade.

use std::path::Path;
use std::time::Duration;

use anyhow::Context;
use futures::future::BoxFuture;
use sim_core::Scenario;

use crate::domain::model::RunResult;
use sqlx::sqlite::{
    SqliteConnectOptions, SqliteJournalMode, SqlitePool, SqlitePoolOptions, SqliteSynchronous,
};
use sqlx::{Row, Sqlite, Transaction};
use uuid::Uuid;

use crate::domain::model::{
    BatchRecord, MissionFilter, MissionPage, MissionRecord, MissionStatus, NewBatch, NewMission,
    now_ms,
};
use crate::store::rows::{self, corrupt};
use crate::store::{
    CancelOutcome, Claim, ClaimedMission, Completion, FramesBlob, ProgressAck, ResultFilter,
    StoreError,
};

pub mod backup;
pub mod startup;

/// How long a statement waits for a lock held by another connection before giving up.
pub const BUSY_TIMEOUT: Duration = Duration::from_secs(10);

/// Missions, batches, frames and scenarios in one SQLite file.
#[derive(Debug, Clone)]
pub struct SqliteStore {
    pool: SqlitePool,
    /// Disk-full and I/O failures of every call (see [`crate::store::health`]).
    health: std::sync::Arc<crate::store::health::StorageHealth>,
}

impl SqliteStore {
    /// Open (creating the file and its directory if needed), migrate, and prove the
    /// database writable.
    ///
    /// Fails with one message naming the file and saying what to do when it cannot be
    /// created, is not a SQLite database, is read-only or locked, or has a schema from a
    /// newer version (see [`startup`]).
    pub async fn open(path: &Path) -> anyhow::Result<Self> {
        let store = Self::open_unchecked(path)
            .await
            .map_err(|e| startup::explain_db_error(e, path))?;
        startup::check_writable(&store.pool, path).await?;
        Ok(store)
    }

    async fn open_unchecked(path: &Path) -> anyhow::Result<Self> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("creating database directory {}", dir.display()))?;
        }
        let options = SqliteConnectOptions::new()
            .filename(path)
            .create_if_missing(true)
            .journal_mode(SqliteJournalMode::Wal)
            .synchronous(SqliteSynchronous::Full)
            .busy_timeout(BUSY_TIMEOUT)
            .foreign_keys(true);
        let pool = SqlitePoolOptions::new()
            .max_connections(8)
            .connect_with(options)
            .await
            .with_context(|| format!("opening SQLite database {}", path.display()))?;
        sqlx::migrate!("../migrations/sqlite")
            .run(&pool)
            .await
            .with_context(|| format!("migrating SQLite database {}", path.display()))?;
        Ok(Self {
            pool,
            health: Default::default(),
        })
    }

    /// The connection pool (tests look at the tables directly).
    #[cfg(test)]
    pub(crate) fn pool(&self) -> &SqlitePool {
        &self.pool
    }

    /// A write transaction: `BEGIN IMMEDIATE` (see the module docs).
    async fn begin_write(&self) -> Result<Transaction<'static, Sqlite>, StoreError> {
        Ok(self.pool.begin_with("BEGIN IMMEDIATE").await?)
    }

    /// A result's victims, one row each.
    async fn insert_victims(
        tx: &mut Transaction<'static, Sqlite>,
        id: Uuid,
        victims: &[sim_core::VictimSummary],
    ) -> Result<(), StoreError> {
        for v in victims {
            sqlx::query(
                "INSERT INTO mission_victims (mission_id, victim_id, true_x, true_y, detected_by, \
                 detected_at_s, reported_x, reported_y, report_error_m, reached_at_s, \
                 passed_undetected_at_s, sightings) \
                 VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)",
            )
            .bind(id.to_string())
            .bind(&v.id)
            .bind(v.position[0])
            .bind(v.position[1])
            .bind(&v.detected_by)
            .bind(v.detected_at_s)
            .bind(v.reported_position.map(|p| p[0]))
            .bind(v.reported_position.map(|p| p[1]))
            .bind(v.report_error_m)
            .bind(v.reached_at_s)
            .bind(v.passed_undetected_at_s)
            .bind(i64::from(v.sightings))
            .execute(&mut **tx)
            .await?;
        }
        Ok(())
    }

    async fn do_enqueue(
        &self,
        batch: Option<&NewBatch>,
        missions: &[NewMission],
        capacity: usize,
    ) -> Result<(), StoreError> {
        let mut tx = self.begin_write().await?;
        let depth = Self::depth(&mut tx).await?;
        if depth + missions.len() > capacity {
            return Err(StoreError::QueueFull { depth, capacity });
        }
        if let Some(b) = batch {
            Self::write_batch(&mut tx, b, missions.len()).await?;
        }
        for m in missions {
            let request = serde_json::to_string(&m.spec).map_err(|e| corrupt("request", e))?;
            let spec = m
                .scenario_spec
                .as_ref()
                .map(serde_json::to_string)
                .transpose()
                .map_err(|e| corrupt("scenario_spec", e))?;
            sqlx::query(
                "INSERT INTO missions (id, batch_id, priority, status, scenario, team, detector, \
                 seed, request, scenario_spec, time_limit_s, created_at, sweep_point, retry_of) \
                 VALUES (?1, ?2, ?3, 'queued', ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13)",
            )
            .bind(m.id.to_string())
            .bind(m.batch_id.map(|b| b.to_string()))
            .bind(m.priority)
            .bind(&m.spec.scenario)
            .bind(m.spec.team.as_str())
            .bind(m.spec.detector.as_str())
            // u64 seeds are stored bit for bit in SQLite's signed 64-bit INTEGER.
            .bind(m.spec.seed as i64)
            .bind(request)
            .bind(spec)
            .bind(m.spec.time_limit_s)
            .bind(m.created_at)
            .bind(m.sweep_point.map(i64::from))
            .bind(m.retry_of.map(|r| r.to_string()))
            .execute(&mut *tx)
            .await?;
        }
        tx.commit().await?;
        Ok(())
    }

    async fn do_claim(&self, worker: &str) -> Result<Option<ClaimedMission>, StoreError> {
        let token = Uuid::new_v4().to_string();
        let row = sqlx::query(
            "UPDATE missions SET status = 'running', started_at = ?1, attempts = attempts + 1, \
             claim_token = ?2, worker = ?3, sim_time_s = 0 \
             WHERE seq = (SELECT seq FROM missions WHERE status = 'queued' \
                          ORDER BY priority DESC, seq LIMIT 1) \
             RETURNING id, batch_id, request, scenario_spec, attempts",
        )
        .bind(now_ms())
        .bind(&token)
        .bind(worker)
        .fetch_optional(&self.pool)
        .await?;
        row.as_ref().map(|r| rows::claimed(r, token)).transpose()
    }

    async fn do_progress(&self, claim: &Claim, sim_time_s: f64) -> Result<ProgressAck, StoreError> {
        let cancel: Option<i64> = sqlx::query_scalar(
            "UPDATE missions SET sim_time_s = ?1 \
             WHERE id = ?2 AND claim_token = ?3 AND status = 'running' \
             RETURNING cancel_requested",
        )
        .bind(sim_time_s)
        .bind(claim.id.to_string())
        .bind(&claim.token)
        .fetch_optional(&self.pool)
        .await?;
        Ok(ProgressAck::from_flag(cancel))
    }

    async fn do_requeue(&self, claim: &Claim) -> Result<bool, StoreError> {
        let n = sqlx::query(
            "UPDATE missions SET status = 'queued', claim_token = NULL, worker = NULL, \
             started_at = NULL, sim_time_s = 0 \
             WHERE id = ?1 AND claim_token = ?2 AND status = 'running'",
        )
        .bind(claim.id.to_string())
        .bind(&claim.token)
        .execute(&self.pool)
        .await?
        .rows_affected();
        Ok(n > 0)
    }

    async fn do_recover(&self) -> Result<u64, StoreError> {
        let mut tx = self.begin_write().await?;
        // A cancel asked for before the crash still holds.
        sqlx::query(
            "UPDATE missions SET status = 'cancelled', finished_at = ?1, claim_token = NULL \
             WHERE status = 'running' AND cancel_requested = 1",
        )
        .bind(now_ms())
        .execute(&mut *tx)
        .await?;
        let n = sqlx::query(
            "UPDATE missions SET status = 'queued', claim_token = NULL, worker = NULL, \
             started_at = NULL, sim_time_s = 0 WHERE status = 'running'",
        )
        .execute(&mut *tx)
        .await?
        .rows_affected();
        tx.commit().await?;
        Ok(n)
    }

    /// The header's `user_version` written again unchanged: one page committed to the
    /// WAL (and synced), which fails while the disk is full.
    async fn do_write_probe(&self) -> Result<(), StoreError> {
        let mut tx = self.begin_write().await?;
        let version: i64 = sqlx::query_scalar("PRAGMA user_version")
            .fetch_one(&mut *tx)
            .await?;
        // A PRAGMA takes no bound parameters; the value is the integer just read.
        sqlx::query(sqlx::AssertSqlSafe(format!(
            "PRAGMA user_version = {version}"
        )))
        .execute(&mut *tx)
        .await?;
        tx.commit().await?;
        Ok(())
    }

    async fn do_close(&self) {
        self.pool.close().await;
    }
}

crate::store::shared::shared_statements!(SqliteStore, sqlx::Sqlite, released: "", row_lock: "");

crate::store::paging::paging_statements!(SqliteStore);

crate::store::retention::retention_statements!(
    SqliteStore,
    length: "length",
    db_size: "SELECT CAST(page_count * page_size AS BIGINT) FROM pragma_page_count(), pragma_page_size()"
);

crate::store::forward_to_backend!(SqliteStore {});

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::store::MissionStore;
    pub(crate) use crate::store::testing::{completion, new_mission};

    pub(crate) async fn store() -> (tempfile::TempDir, SqliteStore) {
        let dir = tempfile::tempdir().unwrap();
        let s = SqliteStore::open(&dir.path().join("nested/dir/t.db"))
            .await
            .unwrap();
        (dir, s)
    }

    /// Single-process recovery: every mission left `running` goes back to the queue (the
    /// PostgreSQL backend must not do this; the shared suite `tests/store.rs` covers the
    /// rest of the behaviour on both backends).
    #[tokio::test]
    async fn recovery_requeues_everything_running_and_keeps_cancels() {
        let (_dir, s) = store().await;
        let (a, b) = (new_mission(0, 1), new_mission(0, 2));
        s.enqueue(None, &[a.clone(), b.clone()], 10).await.unwrap();
        let first = s.claim("w").await.unwrap().unwrap();
        let second = s.claim("w").await.unwrap().unwrap();
        assert!(matches!(
            s.cancel(second.claim.id).await.unwrap(),
            CancelOutcome::Requested
        ));
        assert_eq!(s.recover_running().await.unwrap(), 1);
        let ack = s.report_progress(&first.claim, 0.5).await.unwrap();
        assert!(!ack.owned, "the old claim is void after recovery");
        let again = s.claim("w").await.unwrap().unwrap();
        assert_eq!((again.claim.id, again.attempt), (first.claim.id, 2));
        assert_eq!(
            s.mission(second.claim.id).await.unwrap().unwrap().status,
            MissionStatus::Cancelled
        );
    }
}
