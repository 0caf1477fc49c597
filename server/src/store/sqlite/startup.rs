//! Start-up checks of the database, so that a bad `--db` stops the service with one clear
//! line (and exit code 1, from `main`) instead of a panic or a server that answers 500.
//!
//! - [`explain_db_error`] turns the error of opening / migrating the file into a message
//!   that says what is wrong and what to do: not a SQLite file or damaged (SQLite codes
//!   26 / 11), cannot be opened (14: a directory, a missing parent), read-only (8), locked
//!   by another process beyond the busy timeout (5 / 6), or written by a newer `sar` (a
//!   migration this binary does not know).
//! - [`check_writable`] proves the file can be written before the first request: SQLite
//!   silently opens a file it may not write read-only, and every submission would then
//!   fail. It changes nothing: a table created inside a transaction that is rolled back.
//!
//! Both run inside [`SqliteStore::open`](super::SqliteStore::open). The probe's SQL is
//! the one statement of the backend outside its `mod.rs`: it is not part of the store's
//! interface, it only asks SQLite whether writing is possible.

use std::path::Path;

use sqlx::SqlitePool;

/// SQLite primary result codes the messages distinguish.
const SQLITE_BUSY: i32 = 5;
const SQLITE_LOCKED: i32 = 6;
const SQLITE_READONLY: i32 = 8;
const SQLITE_CORRUPT: i32 = 11;
const SQLITE_CANTOPEN: i32 = 14;
const SQLITE_NOTADB: i32 = 26;

fn sqlite_code(e: &anyhow::Error) -> Option<i32> {
    e.chain().find_map(|c| {
        let db = match c.downcast_ref::<sqlx::Error>() {
            Some(e) => e.as_database_error(),
            None => match c.downcast_ref::<sqlx::migrate::MigrateError>() {
                Some(sqlx::migrate::MigrateError::Execute(e)) => e.as_database_error(),
                _ => None,
            },
        }?;
        db.code()?.parse::<i32>().ok().map(|c| c & 0xff)
    })
}

/// What to tell the user when `--db` cannot be used (see the module docs).
pub fn explain_db_error(e: anyhow::Error, path: &Path) -> anyhow::Error {
    let file = path.display();
    let hint = match sqlite_code(&e) {
        Some(SQLITE_NOTADB | SQLITE_CORRUPT) => format!(
            "{file} is not a SQLite database or is damaged; restore it from a backup, or move it \
             away to start with an empty one"
        ),
        Some(SQLITE_CANTOPEN) => format!(
            "cannot open {file}: check that it is a file (not a directory) in a directory this \
             user may write"
        ),
        Some(SQLITE_READONLY) => format!(
            "{file} is read-only: the service must write missions and results; fix its \
             permissions (and those of its directory, for the -wal and -shm files)"
        ),
        Some(SQLITE_BUSY | SQLITE_LOCKED) => {
            format!("{file} stayed locked by another process; is another sar running on it?")
        }
        _ => {
            let version_missing =
                e.chain()
                    .find_map(|c| match c.downcast_ref::<sqlx::migrate::MigrateError>() {
                        Some(sqlx::migrate::MigrateError::VersionMissing(v)) => Some(*v),
                        _ => None,
                    });
            match version_missing {
                Some(v) => format!(
                    "{file} has schema version {v}, written by a newer sar; run that version, \
                     or pass another --db"
                ),
                None if e
                    .chain()
                    .any(|c| c.downcast_ref::<std::io::Error>().is_some()) =>
                {
                    format!("cannot create {file} or its directory")
                }
                None => format!("cannot use the database {file}"),
            }
        }
    };
    anyhow::anyhow!("{hint} ({e:#})")
}

/// Fail unless the database can be written (see the module docs).
pub async fn check_writable(pool: &SqlitePool, path: &Path) -> anyhow::Result<()> {
    let probe = async {
        let mut tx = pool.begin_with("BEGIN IMMEDIATE").await?;
        // A schema change is a write to the main database file; rolled back at once.
        sqlx::query("CREATE TABLE sar_write_probe (x INTEGER)")
            .execute(&mut *tx)
            .await?;
        tx.rollback().await?;
        Ok::<(), sqlx::Error>(())
    };
    probe
        .await
        .map_err(|e| explain_db_error(anyhow::Error::new(e), path))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[tokio::test]
    async fn a_file_that_is_not_a_database_is_explained() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.db");
        std::fs::write(&path, vec![7u8; 8192]).unwrap();
        let msg = super::super::SqliteStore::open(&path)
            .await
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("is not a SQLite database or is damaged"),
            "{msg}"
        );
        assert!(msg.contains("x.db"), "{msg}");
    }

    #[tokio::test]
    async fn a_fresh_database_is_writable() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("ok.db");
        let store = super::super::SqliteStore::open(&path).await.unwrap();
        check_writable(store.pool(), &path).await.unwrap();
    }
}
