//! `sar export --mission ID --mcap FILE --db PATH`: a stored mission as an MCAP file for
//! Foxglove or Lichtblick, read from the service's database (the service may be running:
//! SQLite in WAL mode lets it read beside the service).

use std::path::{Path, PathBuf};

use clap::Args;
use uuid::Uuid;

use super::CliError;
use crate::recording::{self, MissionRecording};

/// Flags of `sar export`.
#[derive(Debug, Clone, Args)]
pub struct ExportArgs {
    /// The mission's id (as the API shows it).
    #[arg(long, value_name = "ID")]
    pub mission: String,
    /// Write its recording to FILE as MCAP (see docs/recordings.md).
    #[arg(long, value_name = "FILE")]
    pub mcap: PathBuf,
    /// The service's database: a SQLite file or a `postgres://` URL (as `sar serve --db`).
    #[arg(
        long,
        env = "SAR_DB",
        default_value = "./data/sar.db",
        hide_env_values = true
    )]
    pub db: crate::store::DbLocation,
}

/// `sar export`: write the file; the line to print says what was written.
pub fn execute(args: &ExportArgs) -> Result<String, CliError> {
    let id = Uuid::parse_str(&args.mission)
        .map_err(|_| CliError::input(format!("--mission: '{}' is not a UUID", args.mission)))?;
    if let Some(path) = args.db.sqlite_path()
        && !path.is_file()
    {
        return Err(CliError::input(format!(
            "--db: no database at '{}'",
            path.display()
        )));
    }
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .map_err(|e| CliError::input(format!("starting the runtime: {e}")))?;
    let mission = runtime.block_on(async {
        let store = crate::store::open(&args.db, crate::store::LeasePolicy::default())
            .await
            .map_err(|e| CliError::input(format!("--db: {e:#}")))?;
        let loaded = recording::stored::load(store.as_ref(), id).await;
        store.close().await;
        loaded.map_err(|e| CliError::input(format!("--mission: {e}")))
    })?;
    let bytes = write_file(&args.mcap, &mission.recording())?;
    Ok(format!(
        "wrote {} ({bytes} bytes; {} frames, {} events)\n",
        args.mcap.display(),
        mission.frames.len(),
        mission.events.len()
    ))
}

/// Write `rec` to `path` as MCAP (`sar run --mcap` and `sar export`); returns its size.
pub fn write_file(path: &Path, rec: &MissionRecording<'_>) -> Result<u64, CliError> {
    let fail =
        |e: String| CliError::input(format!("--mcap: cannot write '{}': {e}", path.display()));
    let file = std::fs::File::create(path).map_err(|e| fail(e.to_string()))?;
    let w = recording::write_mcap(rec, std::io::BufWriter::new(file))
        .map_err(|e| fail(e.to_string()))?;
    let file = w.into_inner().map_err(|e| fail(e.error().to_string()))?;
    file.sync_all().map_err(|e| fail(e.to_string()))?;
    file.metadata()
        .map(|m| m.len())
        .map_err(|e| fail(e.to_string()))
}
