//! Stored rows read back into the store's types, once for both backends.
//!
//! Both schemas keep the same columns under the same names, with documents as text, so
//! a mission, a batch's brief or a frames blob is decoded by one function whatever the
//! database. [`StoredRow`] is the small typed column access these functions need,
//! implemented for each backend's row type. Flags are 64-bit integers (0 / 1) on both,
//! as SQLite stores them.

use std::str::FromStr;

use serde::Serialize;
use serde::de::DeserializeOwned;
use sim_core::{MissionResult, Team};
use sqlx::Row;
use uuid::Uuid;

use crate::domain::model::{MissionBrief, MissionPage, MissionRecord, MissionStatus, StoredSpec};
use crate::store::{Claim, ClaimedMission, FramesBlob, RetrySource, StoreError};

/// The columns of a mission row that [`record`] reads, in the backends' `SELECT` lists
/// (a macro, for `concat!`: sqlx takes only static SQL).
macro_rules! mission_columns {
    () => {
        "id, batch_id, status, request, \
         CAST(CAST(scenario_spec IS NOT NULL AS INTEGER) AS BIGINT) AS inline_scenario, \
         sim_time_s, attempts, cancel_requested, created_at, started_at, finished_at, error, \
         result, seq, recording_pruned_at"
    };
}
pub(crate) use mission_columns;

/// Typed column access shared by the backends' rows (see the module docs).
pub(crate) trait StoredRow {
    /// A text column.
    fn text(&self, col: &str) -> Result<String, StoreError>;
    /// A nullable text column.
    fn opt_text(&self, col: &str) -> Result<Option<String>, StoreError>;
    /// An integer column (64-bit on both backends).
    fn int(&self, col: &str) -> Result<i64, StoreError>;
    /// A nullable integer column.
    fn opt_int(&self, col: &str) -> Result<Option<i64>, StoreError>;
    /// A floating-point column.
    fn real(&self, col: &str) -> Result<f64, StoreError>;
    /// A nullable floating-point column.
    fn opt_real(&self, col: &str) -> Result<Option<f64>, StoreError>;
    /// A binary column.
    fn bytes(&self, col: &str) -> Result<Vec<u8>, StoreError>;
}

macro_rules! stored_row {
    ($row:ty) => {
        impl StoredRow for $row {
            fn text(&self, col: &str) -> Result<String, StoreError> {
                Ok(self.try_get(col)?)
            }
            fn opt_text(&self, col: &str) -> Result<Option<String>, StoreError> {
                Ok(self.try_get(col)?)
            }
            fn int(&self, col: &str) -> Result<i64, StoreError> {
                Ok(self.try_get(col)?)
            }
            fn opt_int(&self, col: &str) -> Result<Option<i64>, StoreError> {
                Ok(self.try_get(col)?)
            }
            fn real(&self, col: &str) -> Result<f64, StoreError> {
                Ok(self.try_get(col)?)
            }
            fn opt_real(&self, col: &str) -> Result<Option<f64>, StoreError> {
                Ok(self.try_get(col)?)
            }
            fn bytes(&self, col: &str) -> Result<Vec<u8>, StoreError> {
                Ok(self.try_get(col)?)
            }
        }
    };
}

stored_row!(sqlx::sqlite::SqliteRow);
stored_row!(sqlx::postgres::PgRow);

/// A stored value that does not parse (corruption or an incompatible writer).
pub(crate) fn corrupt(what: &str, e: impl std::fmt::Display) -> StoreError {
    StoreError::Corrupt(format!("{what}: {e}"))
}

/// A stored id.
pub(crate) fn uuid(s: &str) -> Result<Uuid, StoreError> {
    Uuid::parse_str(s).map_err(|e| corrupt("uuid", e))
}

/// A stored JSON document (`what` names it in the error).
pub(crate) fn doc<T: DeserializeOwned>(what: &str, text: &str) -> Result<T, StoreError> {
    serde_json::from_str(text).map_err(|e| corrupt(what, e))
}

/// A document to store.
pub(crate) fn to_doc<T: Serialize>(what: &str, value: &T) -> Result<String, StoreError> {
    serde_json::to_string(value).map_err(|e| corrupt(what, e))
}

/// A stored status.
pub(crate) fn status(s: &str) -> Result<MissionStatus, StoreError> {
    MissionStatus::from_db(s).ok_or_else(|| corrupt("status", s))
}

/// The `outcome` column of a result (`success`, `timeout`, …).
pub(crate) fn outcome(r: &MissionResult) -> Option<String> {
    serde_json::to_value(r.outcome)
        .ok()
        .and_then(|v| v.as_str().map(str::to_owned))
}

/// The page cursor of `GET /api/missions`: only the form this API hands out
/// (`openapi.yaml`: `^[1-9][0-9]{0,17}$`), so that the contract can state it exactly.
pub(crate) fn cursor(c: Option<&str>) -> Result<Option<i64>, StoreError> {
    c.map(|c| {
        c.parse::<i64>()
            .ok()
            .filter(|v| *v > 0 && c.len() <= 18 && v.to_string() == c)
            .ok_or(StoreError::BadCursor)
    })
    .transpose()
}

/// A mission row selected with [`mission_columns!`].
pub(crate) fn record(row: &impl StoredRow) -> Result<MissionRecord, StoreError> {
    Ok(MissionRecord {
        id: uuid(&row.text("id")?)?,
        batch_id: row.opt_text("batch_id")?.as_deref().map(uuid).transpose()?,
        status: status(&row.text("status")?)?,
        spec: doc("request", &row.text("request")?)?,
        inline_scenario: row.int("inline_scenario")? != 0,
        sim_time_s: row.real("sim_time_s")?,
        attempts: row.int("attempts")?,
        cancel_requested: row.int("cancel_requested")? != 0,
        created_at: row.int("created_at")?,
        started_at: row.opt_int("started_at")?,
        finished_at: row.opt_int("finished_at")?,
        error: row.opt_text("error")?,
        result: row
            .opt_text("result")?
            .as_deref()
            .map(|r| doc::<crate::domain::model::RunResult>("result", r))
            .transpose()?,
        recording_pruned_at: row.opt_int("recording_pruned_at")?,
    })
}

/// A batch's mission in short: `id, scenario, team, detector, seed, status, outcome,
/// mission_time_s`.
pub(crate) fn brief(r: &impl StoredRow) -> Result<MissionBrief, StoreError> {
    let team = r.text("team")?;
    let detector = r.text("detector")?;
    Ok(MissionBrief {
        id: uuid(&r.text("id")?)?,
        scenario: r.text("scenario")?,
        team: Team::from_str(&team).map_err(|e| corrupt("team", e))?,
        detector: detector
            .parse()
            .map_err(|e: String| corrupt("detector", e))?,
        // u64 seeds are stored bit for bit in a signed 64-bit integer.
        seed: r.int("seed")? as u64,
        status: status(&r.text("status")?)?,
        outcome: r.opt_text("outcome")?,
        mission_time_s: r.opt_real("mission_time_s")?,
        point: sweep_point(r)?,
        retry_of: r.opt_text("retry_of")?.as_deref().map(uuid).transpose()?,
    })
}

/// A mission row's `sweep_point` (a sweep's grid point, or none).
fn sweep_point(r: &impl StoredRow) -> Result<Option<u32>, StoreError> {
    r.opt_int("sweep_point")?
        .map(|p| u32::try_from(p).map_err(|e| corrupt("sweep_point", e)))
        .transpose()
}

/// A batch row's request, by its kind.
pub(crate) fn stored_spec(kind: &str, request: &str) -> Result<StoredSpec, StoreError> {
    match kind {
        "batch" => Ok(StoredSpec::Batch(doc("batch", request)?)),
        "sweep" => Ok(StoredSpec::Sweep(doc("sweep", request)?)),
        "report" => Ok(StoredSpec::Report(doc("report", request)?)),
        other => Err(corrupt("batch kind", other)),
    }
}

/// A failed or cancelled mission (`id, request, scenario_spec, sweep_point`).
pub(crate) fn retry_source(r: &impl StoredRow) -> Result<RetrySource, StoreError> {
    Ok(RetrySource {
        id: uuid(&r.text("id")?)?,
        spec: doc("request", &r.text("request")?)?,
        scenario_spec: r
            .opt_text("scenario_spec")?
            .as_deref()
            .map(|s| doc("scenario_spec", s))
            .transpose()?,
        sweep_point: sweep_point(r)?,
    })
}

/// The row a claim returns (`RETURNING id, request, scenario_spec, attempts`), held
/// under `token`.
pub(crate) fn claimed(row: &impl StoredRow, token: String) -> Result<ClaimedMission, StoreError> {
    Ok(ClaimedMission {
        claim: Claim {
            id: uuid(&row.text("id")?)?,
            token,
        },
        spec: doc("request", &row.text("request")?)?,
        scenario_spec: row
            .opt_text("scenario_spec")?
            .as_deref()
            .map(|s| doc("scenario_spec", s))
            .transpose()?,
        attempt: row.int("attempts")?,
        batch_id: row.opt_text("batch_id")?.as_deref().map(uuid).transpose()?,
    })
}

/// A `mission_frames` row.
pub(crate) fn frames(r: &impl StoredRow) -> Result<FramesBlob, StoreError> {
    Ok(FramesBlob {
        encoding: r.text("encoding")?,
        frame_count: r.int("frame_count")?,
        event_count: r.int("event_count")?,
        raw_bytes: r.int("raw_bytes")?,
        data: r.bytes("data")?,
    })
}

/// A page of `GET /api/missions` from up to `limit + 1` rows selected newest first with
/// [`mission_columns!`]: the extra row only says that there is a next page.
pub(crate) fn page(found: &[impl StoredRow], limit: usize) -> Result<MissionPage, StoreError> {
    let mut missions = Vec::with_capacity(limit.min(found.len()));
    let mut last_seq = None;
    for row in found.iter().take(limit) {
        missions.push(record(row)?);
        last_seq = Some(row.int("seq")?);
    }
    Ok(MissionPage {
        missions,
        next: if found.len() > limit {
            last_seq.map(|s| s.to_string())
        } else {
            None
        },
    })
}
