//! Written MCAP files, cached on disk next to the database: `<db file>.recordings/<id>.mcap`.
//!
//! A finished mission never changes, so its file is written once, on the first request,
//! and served from disk after that. On disk rather than as a second blob in SQLite:
//! the file is derived data (deleting the folder only costs a rewrite), it does not grow
//! the database or its backups, and a file can be served in ranges straight from the
//! page cache (`tower_http::services::ServeFile`: `206` with `Content-Range`, `416`,
//! `If-Range`, `HEAD`) without reading a blob into memory per range request — players
//! fetch many small ranges. Files are written to a temporary name and renamed, so a
//! reader never sees half a file and two requests racing write the same bytes.

use std::path::{Path, PathBuf};

use uuid::Uuid;

use crate::http::error::AppError;
use crate::store::MissionStore;

/// The cache folder of one database.
#[derive(Debug, Clone)]
pub struct RecordingFiles {
    dir: PathBuf,
}

impl RecordingFiles {
    /// The folder beside database file `db`: `sar.db` → `sar.db.recordings/`.
    pub fn for_db(db: &Path) -> Self {
        let mut name = db.file_name().unwrap_or_default().to_os_string();
        name.push(".recordings");
        Self {
            dir: db.with_file_name(name),
        }
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Where the file of mission `id` lives (written or not).
    pub fn path(&self, id: Uuid) -> PathBuf {
        self.dir.join(format!("{id}.mcap"))
    }

    /// The file of finished mission `id`, written first if it is not cached yet. Errors
    /// as [`super::stored::load`] (404, 409) or 500 when the file cannot be written.
    pub async fn ensure(&self, store: &dyn MissionStore, id: Uuid) -> Result<PathBuf, AppError> {
        let path = self.path(id);
        if tokio::fs::metadata(&path).await.is_ok_and(|m| m.is_file()) {
            return Ok(path);
        }
        let mission = super::stored::load(store, id).await?;
        let (dir, target) = (self.dir.clone(), path.clone());
        tokio::task::spawn_blocking(move || write_atomically(&dir, &target, &mission))
            .await
            .map_err(|e| AppError::Internal(anyhow::anyhow!("writing the MCAP of {id}: {e}")))?
            .map_err(|e| {
                // A full disk is temporary and named (507 + Retry-After), not a 500.
                let full = e.chain().any(|c| {
                    c.downcast_ref::<std::io::Error>()
                        .is_some_and(|io| io.kind() == std::io::ErrorKind::StorageFull)
                }) || format!("{e:#}").contains("(os error 28)");
                if full {
                    AppError::InsufficientStorage(format!(
                        "the disk holding the recordings' folder ({}) is full: the MCAP file \
                         of mission {id} could not be written; retry once space is freed (its \
                         replay, GET /api/missions/{id}/frames, is still answered)",
                        self.dir.display()
                    ))
                } else {
                    AppError::Internal(anyhow::anyhow!("writing the MCAP of {id}: {e}"))
                }
            })?;
        Ok(path)
    }
}

fn write_atomically(
    dir: &Path,
    target: &Path,
    mission: &super::stored::StoredMission,
) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)?;
    let tmp = dir.join(format!(
        ".{}.{}.tmp",
        target.file_name().unwrap_or_default().to_string_lossy(),
        Uuid::new_v4()
    ));
    let result = (|| -> anyhow::Result<()> {
        let file = std::fs::File::create(&tmp)?;
        let file = mission.write_mcap(std::io::BufWriter::new(file))?;
        file.into_inner()
            .map_err(|e| anyhow::anyhow!("flushing: {}", e.error()))?
            .sync_all()?;
        std::fs::rename(&tmp, target)?;
        Ok(())
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_folder_sits_beside_the_database() {
        let f = RecordingFiles::for_db(Path::new("/var/lib/sar/sar.db"));
        assert_eq!(f.dir(), Path::new("/var/lib/sar/sar.db.recordings"));
        assert_eq!(
            f.path(Uuid::nil()),
            Path::new("/var/lib/sar/sar.db.recordings/00000000-0000-0000-0000-000000000000.mcap")
        );
        let rel = RecordingFiles::for_db(Path::new("sar.db"));
        assert_eq!(rel.dir(), Path::new("sar.db.recordings"));
    }
}
