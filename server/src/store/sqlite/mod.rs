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
use sim_core::{MissionResult, Scenario};
use sqlx::sqlite::{
    SqliteConnectOptions, SqliteJournalMode, SqlitePool, SqlitePoolOptions, SqliteSynchronous,
};
use sqlx::{Row, Sqlite, Transaction};
use uuid::Uuid;

use crate::domain::model::{
    BatchRecord, BatchSpec, MissionFilter, MissionPage, MissionRecord, MissionSpec, MissionStatus,
    NewBatch, NewMission, now_ms,
};
use crate::store::rows::{self, corrupt, mission_columns, record};
use crate::store::{
    CancelOutcome, Claim, ClaimedMission, Completion, FramesBlob, ProgressAck, ResultFilter,
    StoreError,
};

pub mod startup;

/// How long a statement waits for a lock held by another connection before giving up.
pub const BUSY_TIMEOUT: Duration = Duration::from_secs(10);

/// Missions, batches, frames and scenarios in one SQLite file.
#[derive(Debug, Clone)]
pub struct SqliteStore {
    pool: SqlitePool,
}

/// `?n IS NULL OR column = ?n` for the five list filters (bound as ?1..?5).
macro_rules! mission_filter {
    () => {
        "(?1 IS NULL OR scenario = ?1) AND (?2 IS NULL OR team = ?2) \
         AND (?3 IS NULL OR detector = ?3) AND (?4 IS NULL OR status = ?4) \
         AND (?5 IS NULL OR batch_id = ?5)"
    };
}

fn bind_filter<'q>(
    q: sqlx::query::Query<'q, Sqlite, sqlx::sqlite::SqliteArguments>,
    f: &MissionFilter,
) -> sqlx::query::Query<'q, Sqlite, sqlx::sqlite::SqliteArguments> {
    q.bind(f.scenario.clone())
        .bind(f.team.map(|t| t.as_str()))
        .bind(f.detector.map(|d| d.as_str()))
        .bind(f.status.map(|s| s.db_name()))
        .bind(f.batch.map(|b| b.to_string()))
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
        Ok(Self { pool })
    }

    /// The connection pool (tests look at the tables directly).
    #[cfg(test)]
    pub(crate) fn pool(&self) -> &SqlitePool {
        &self.pool
    }

    async fn begin_immediate(&self) -> Result<Transaction<'static, Sqlite>, StoreError> {
        Ok(self.pool.begin_with("BEGIN IMMEDIATE").await?)
    }

    async fn depth(tx: &mut Transaction<'static, Sqlite>) -> Result<usize, StoreError> {
        let n: i64 = sqlx::query_scalar("SELECT COUNT(*) FROM missions WHERE status = 'queued'")
            .fetch_one(&mut **tx)
            .await?;
        Ok(n as usize)
    }

    async fn do_enqueue(
        &self,
        batch: Option<&NewBatch>,
        missions: &[NewMission],
        capacity: usize,
    ) -> Result<(), StoreError> {
        let mut tx = self.begin_immediate().await?;
        let depth = Self::depth(&mut tx).await?;
        if depth + missions.len() > capacity {
            return Err(StoreError::QueueFull { depth, capacity });
        }
        if let Some(b) = batch {
            let request = serde_json::to_string(&b.request).map_err(|e| corrupt("batch", e))?;
            sqlx::query(
                "INSERT INTO batches (id, request, mission_count, created_at) VALUES (?1, ?2, ?3, ?4)",
            )
            .bind(b.id.to_string())
            .bind(request)
            .bind(missions.len() as i64)
            .bind(b.created_at)
            .execute(&mut *tx)
            .await?;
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
                 seed, request, scenario_spec, time_limit_s, created_at) \
                 VALUES (?1, ?2, ?3, 'queued', ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)",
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
             RETURNING id, request, scenario_spec, attempts",
        )
        .bind(now_ms())
        .bind(&token)
        .bind(worker)
        .fetch_optional(&self.pool)
        .await?;
        let Some(row) = row else { return Ok(None) };
        let id: String = row.try_get("id")?;
        let request: String = row.try_get("request")?;
        let spec: Option<String> = row.try_get("scenario_spec")?;
        Ok(Some(ClaimedMission {
            claim: Claim {
                id: rows::uuid(&id)?,
                token,
            },
            spec: serde_json::from_str::<MissionSpec>(&request)
                .map_err(|e| corrupt("request", e))?,
            scenario_spec: spec
                .as_deref()
                .map(serde_json::from_str::<Scenario>)
                .transpose()
                .map_err(|e| corrupt("scenario_spec", e))?,
            attempt: row.try_get("attempts")?,
        }))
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
        Ok(ProgressAck {
            cancel_requested: cancel.is_some_and(|c| c != 0),
            owned: cancel.is_some(),
        })
    }

    async fn do_finish(&self, claim: &Claim, done: &Completion) -> Result<bool, StoreError> {
        let r = &done.result;
        let result = serde_json::to_string(r).map_err(|e| corrupt("result", e))?;
        let mut tx = self.begin_immediate().await?;
        let updated = sqlx::query(
            "UPDATE missions SET status = ?1, finished_at = ?2, sim_time_s = ?3, outcome = ?4, \
             mission_time_s = ?5, search_time_s = ?6, rescue_time_s = ?7, wall_time_s = ?8, \
             result = ?9, claim_token = NULL, controller_done_s = ?12 \
             WHERE id = ?10 AND claim_token = ?11 AND status = 'running'",
        )
        .bind(done.status.db_name())
        .bind(now_ms())
        .bind(r.sim_time_s)
        .bind(
            serde_json::to_value(r.outcome)
                .ok()
                .and_then(|v| v.as_str().map(str::to_owned)),
        )
        .bind(r.mission_time_s)
        .bind(r.search_time_s)
        .bind(r.rescue_time_s)
        .bind(r.wall_time_s)
        .bind(result)
        .bind(claim.id.to_string())
        .bind(&claim.token)
        .bind(r.controller_done_s)
        .execute(&mut *tx)
        .await?
        .rows_affected();
        if updated == 0 {
            tx.rollback().await?;
            return Ok(false);
        }
        for v in &r.victims {
            sqlx::query(
                "INSERT INTO mission_victims (mission_id, victim_id, true_x, true_y, detected_by, \
                 detected_at_s, reported_x, reported_y, report_error_m, reached_at_s, \
                 passed_undetected_at_s, sightings) \
                 VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)",
            )
            .bind(claim.id.to_string())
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
            .execute(&mut *tx)
            .await?;
        }
        let f = &done.frames;
        sqlx::query(
            "INSERT INTO mission_frames (mission_id, encoding, frame_count, event_count, raw_bytes, data) \
             VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
        )
        .bind(claim.id.to_string())
        .bind(&f.encoding)
        .bind(f.frame_count)
        .bind(f.event_count)
        .bind(f.raw_bytes)
        .bind(&f.data)
        .execute(&mut *tx)
        .await?;
        tx.commit().await?;
        Ok(true)
    }

    async fn do_fail(&self, claim: &Claim, error: &str) -> Result<bool, StoreError> {
        let n = sqlx::query(
            "UPDATE missions SET status = 'failed', error = ?1, finished_at = ?2, claim_token = NULL \
             WHERE id = ?3 AND claim_token = ?4 AND status = 'running'",
        )
        .bind(error)
        .bind(now_ms())
        .bind(claim.id.to_string())
        .bind(&claim.token)
        .execute(&self.pool)
        .await?
        .rows_affected();
        Ok(n > 0)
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
        let mut tx = self.begin_immediate().await?;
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

    async fn do_cancel(&self, id: Uuid) -> Result<CancelOutcome, StoreError> {
        let mut tx = self.begin_immediate().await?;
        let status: Option<String> =
            sqlx::query_scalar("SELECT status FROM missions WHERE id = ?1")
                .bind(id.to_string())
                .fetch_optional(&mut *tx)
                .await?;
        let Some(status) = status else {
            return Ok(CancelOutcome::NotFound);
        };
        let status = MissionStatus::from_db(&status).ok_or_else(|| corrupt("status", &status))?;
        let outcome = match status {
            MissionStatus::Queued => {
                let row = sqlx::query(concat!(
                    "UPDATE missions SET status = 'cancelled', finished_at = ?1, cancel_requested = 1 \
                     WHERE id = ?2 RETURNING ",
                    mission_columns!()
                ))
                .bind(now_ms())
                .bind(id.to_string())
                .fetch_one(&mut *tx)
                .await?;
                CancelOutcome::Cancelled(Box::new(record(&row)?))
            }
            MissionStatus::Running => {
                sqlx::query("UPDATE missions SET cancel_requested = 1 WHERE id = ?1")
                    .bind(id.to_string())
                    .execute(&mut *tx)
                    .await?;
                CancelOutcome::Requested
            }
            finished => CancelOutcome::Finished(finished),
        };
        tx.commit().await?;
        Ok(outcome)
    }

    async fn do_queue_depth(&self) -> Result<usize, StoreError> {
        let n: i64 = sqlx::query_scalar("SELECT COUNT(*) FROM missions WHERE status = 'queued'")
            .fetch_one(&self.pool)
            .await?;
        Ok(n as usize)
    }

    async fn do_mission(&self, id: Uuid) -> Result<Option<MissionRecord>, StoreError> {
        let row = sqlx::query(concat!(
            "SELECT ",
            mission_columns!(),
            " FROM missions WHERE id = ?1"
        ))
        .bind(id.to_string())
        .fetch_optional(&self.pool)
        .await?;
        row.as_ref().map(record).transpose()
    }

    async fn do_mission_scenario_spec(&self, id: Uuid) -> Result<Option<Scenario>, StoreError> {
        let spec: Option<Option<String>> =
            sqlx::query_scalar("SELECT scenario_spec FROM missions WHERE id = ?1")
                .bind(id.to_string())
                .fetch_optional(&self.pool)
                .await?;
        spec.flatten()
            .as_deref()
            .map(serde_json::from_str)
            .transpose()
            .map_err(|e| corrupt("scenario_spec", e))
    }

    async fn do_list(
        &self,
        filter: &MissionFilter,
        cursor: Option<&str>,
        limit: usize,
    ) -> Result<MissionPage, StoreError> {
        let before = rows::cursor(cursor)?;
        let sql = concat!(
            "SELECT ",
            mission_columns!(),
            " FROM missions WHERE ",
            mission_filter!(),
            " AND (?6 IS NULL OR seq < ?6) ORDER BY seq DESC LIMIT ?7"
        );
        let found = bind_filter(sqlx::query(sql), filter)
            .bind(before)
            .bind((limit + 1) as i64)
            .fetch_all(&self.pool)
            .await?;
        rows::page(&found, limit)
    }

    async fn do_all_missions(
        &self,
        filter: &MissionFilter,
    ) -> Result<Vec<MissionRecord>, StoreError> {
        let sql = concat!(
            "SELECT ",
            mission_columns!(),
            " FROM missions WHERE ",
            mission_filter!(),
            " ORDER BY seq"
        );
        let found = bind_filter(sqlx::query(sql), filter)
            .fetch_all(&self.pool)
            .await?;
        found.iter().map(record).collect()
    }

    async fn do_frames(&self, id: Uuid) -> Result<Option<FramesBlob>, StoreError> {
        let row = sqlx::query(
            "SELECT encoding, frame_count, event_count, raw_bytes, data FROM mission_frames \
             WHERE mission_id = ?1",
        )
        .bind(id.to_string())
        .fetch_optional(&self.pool)
        .await?;
        row.as_ref().map(rows::frames).transpose()
    }

    async fn do_results(&self, filter: &ResultFilter) -> Result<Vec<MissionResult>, StoreError> {
        let rows: Vec<String> = sqlx::query_scalar(
            "SELECT result FROM missions WHERE status = 'succeeded' AND result IS NOT NULL \
             AND (?1 IS NULL OR scenario = ?1) AND (?2 IS NULL OR detector = ?2) \
             AND (?3 IS NULL OR batch_id = ?3) ORDER BY seq",
        )
        .bind(filter.scenario.clone())
        .bind(filter.detector.map(|d| d.as_str()))
        .bind(filter.batch.map(|b| b.to_string()))
        .fetch_all(&self.pool)
        .await?;
        rows.iter()
            .map(|r| serde_json::from_str(r).map_err(|e| corrupt("result", e)))
            .collect()
    }

    async fn do_batch(&self, id: Uuid) -> Result<Option<BatchRecord>, StoreError> {
        let row = sqlx::query("SELECT request, created_at FROM batches WHERE id = ?1")
            .bind(id.to_string())
            .fetch_optional(&self.pool)
            .await?;
        let Some(row) = row else { return Ok(None) };
        let request: String = row.try_get("request")?;
        let request: BatchSpec = serde_json::from_str(&request).map_err(|e| corrupt("batch", e))?;
        let found = sqlx::query(
            "SELECT id, scenario, team, detector, seed, status, outcome, mission_time_s \
             FROM missions WHERE batch_id = ?1 ORDER BY seq",
        )
        .bind(id.to_string())
        .fetch_all(&self.pool)
        .await?;
        Ok(Some(BatchRecord {
            id,
            request,
            created_at: row.try_get("created_at")?,
            missions: found.iter().map(rows::brief).collect::<Result<_, _>>()?,
        }))
    }

    async fn do_insert_scenario(&self, scenario: &Scenario) -> Result<(), StoreError> {
        let spec = serde_json::to_string(scenario).map_err(|e| corrupt("scenario", e))?;
        let n = sqlx::query(
            "INSERT INTO scenarios (name, spec, created_at) VALUES (?1, ?2, ?3) \
             ON CONFLICT(name) DO NOTHING",
        )
        .bind(&scenario.name)
        .bind(spec)
        .bind(now_ms())
        .execute(&self.pool)
        .await?
        .rows_affected();
        if n == 0 {
            return Err(StoreError::NameTaken(scenario.name.clone()));
        }
        Ok(())
    }

    async fn do_scenario(&self, name: &str) -> Result<Option<Scenario>, StoreError> {
        let spec: Option<String> = sqlx::query_scalar("SELECT spec FROM scenarios WHERE name = ?1")
            .bind(name)
            .fetch_optional(&self.pool)
            .await?;
        spec.as_deref()
            .map(serde_json::from_str)
            .transpose()
            .map_err(|e| corrupt("scenario", e))
    }

    async fn do_close(&self) {
        self.pool.close().await;
    }

    async fn do_scenarios(&self) -> Result<Vec<Scenario>, StoreError> {
        let specs: Vec<String> = sqlx::query_scalar("SELECT spec FROM scenarios ORDER BY name")
            .fetch_all(&self.pool)
            .await?;
        specs
            .iter()
            .map(|s| serde_json::from_str(s).map_err(|e| corrupt("scenario", e)))
            .collect()
    }
}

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
