//! An online backup of a SQLite database (`sar backup`), taken while the service runs and
//! its workers write.
//!
//! `VACUUM INTO` copies the database as one read transaction sees it: in WAL mode that
//! snapshot is consistent (every mission stored before it began is in the copy, with its
//! result, victims and recording; nothing stored after it is), and it blocks neither the
//! service's readers nor its writer. The copy is written to a temporary name beside the
//! target, synced, checked (`PRAGMA integrity_check`), and only then renamed to the
//! target, so a target that exists is always a whole, checked backup. It is a compacted
//! database in rollback-journal mode; `sar serve --db <copy>` opens it (switching it to
//! WAL) and, as after any stop, queues again the missions that were running at the moment
//! of the copy.

use std::path::Path;

use anyhow::Context;
use sqlx::sqlite::{SqliteConnectOptions, SqliteJournalMode};
use sqlx::{ConnectOptions, Connection};

/// What a backup holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BackupSummary {
    /// Its size, bytes.
    pub bytes: u64,
    /// Missions in it.
    pub missions: i64,
    /// Of which `finished` (with their results).
    pub finished: i64,
    /// Recordings in it.
    pub recordings: i64,
}

/// Copy the database at `from` to `to` (which must not exist) and check the copy; see
/// the module docs.
pub async fn backup(from: &Path, to: &Path) -> anyhow::Result<BackupSummary> {
    if !from.is_file() {
        anyhow::bail!("--db: no database at '{}'", from.display());
    }
    if to.exists() {
        anyhow::bail!(
            "--to: '{}' exists; give a new file (a backup never overwrites)",
            to.display()
        );
    }
    let dir = to
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let partial = dir.join(format!(
        ".{}.partial-{}",
        to.file_name().unwrap_or_default().to_string_lossy(),
        uuid::Uuid::new_v4().simple()
    ));
    let result = copy_and_check(from, &partial).await;
    match result {
        Ok(summary) => {
            std::fs::rename(&partial, to)
                .with_context(|| format!("--to: renaming the copy to '{}'", to.display()))?;
            if let Ok(d) = std::fs::File::open(dir) {
                let _ = d.sync_all();
            }
            Ok(summary)
        }
        Err(e) => {
            let _ = std::fs::remove_file(&partial);
            Err(e)
        }
    }
}

async fn copy_and_check(from: &Path, partial: &Path) -> anyhow::Result<BackupSummary> {
    // The service's own connection settings: WAL (it is in WAL already), a busy timeout
    // for the moment a checkpoint holds a lock; never created, never migrated.
    let source = SqliteConnectOptions::new()
        .filename(from)
        .journal_mode(SqliteJournalMode::Wal)
        .busy_timeout(super::BUSY_TIMEOUT);
    let mut conn = source
        .connect()
        .await
        .with_context(|| format!("--db: opening '{}'", from.display()))?;
    let target = partial
        .to_str()
        .with_context(|| format!("--to: '{}' is not UTF-8", partial.display()))?;
    sqlx::query("VACUUM INTO ?1")
        .bind(target)
        .execute(&mut conn)
        .await
        .map_err(crate::store::StoreError::from)
        .with_context(|| format!("--to: copying '{}' into '{}'", from.display(), target))?;
    conn.close().await.ok();
    std::fs::File::open(partial)
        .and_then(|f| f.sync_all())
        .with_context(|| format!("--to: syncing '{target}'"))?;
    let mut copy = SqliteConnectOptions::new()
        .filename(partial)
        .read_only(true)
        .connect()
        .await
        .with_context(|| format!("--to: opening the copy '{target}'"))?;
    let check: String = sqlx::query_scalar("PRAGMA integrity_check")
        .fetch_one(&mut copy)
        .await?;
    if check != "ok" {
        anyhow::bail!("the copy failed its integrity check: {check}");
    }
    let (missions, finished): (i64, i64) =
        sqlx::query_as("SELECT COUNT(*), COALESCE(SUM(status = ?1), 0) FROM missions")
            .bind(crate::domain::model::MissionStatus::Finished.db_name())
            .fetch_one(&mut copy)
            .await?;
    let recordings: i64 = sqlx::query_scalar("SELECT COUNT(*) FROM mission_frames")
        .fetch_one(&mut copy)
        .await?;
    copy.close().await.ok();
    Ok(BackupSummary {
        bytes: std::fs::metadata(partial)?.len(),
        missions,
        finished,
        recordings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::store::MissionStore;
    use crate::store::testing::{completion, new_mission};

    #[tokio::test]
    async fn a_backup_holds_what_was_stored_and_never_overwrites() {
        let dir = tempfile::tempdir().unwrap();
        let db = dir.path().join("sar.db");
        let store = crate::store::sqlite::SqliteStore::open(&db).await.unwrap();
        store
            .enqueue(None, &[new_mission(0, 1), new_mission(0, 2)], 10)
            .await
            .unwrap();
        let job = store.claim("w").await.unwrap().unwrap();
        assert!(
            store
                .finish(&job.claim, &completion(job.claim.id))
                .await
                .unwrap()
        );
        let to = dir.path().join("copy.db");
        let summary = backup(&db, &to).await.unwrap();
        assert_eq!(
            (summary.missions, summary.finished, summary.recordings),
            (2, 1, 1)
        );
        let copy = crate::store::sqlite::SqliteStore::open(&to).await.unwrap();
        let rec = copy.mission(job.claim.id).await.unwrap().unwrap();
        assert!(rec.result.is_some());
        assert!(copy.frames(job.claim.id).await.unwrap().is_some());
        let again = backup(&db, &to).await.unwrap_err().to_string();
        assert!(again.contains("exists"), "{again}");
        store.close().await;
        copy.close().await;
    }
}
