//! `sar export --mission ID --mcap FILE --db PATH`: a stored mission as an MCAP file for
//! Foxglove or Lichtblick, read from the service's database (the service may be running:
//! SQLite in WAL mode lets it read beside the service).

use std::path::{Path, PathBuf};

use clap::Args;
use uuid::Uuid;

use super::CliError;
use sim_core::MissionResult;

use crate::recording::export::{ExportError, McapStream, RecordingHead};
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
    let file =
        std::fs::File::create(&args.mcap).map_err(|e| write_error(&args.mcap, e.to_string()))?;
    let w = mission
        .write_mcap(std::io::BufWriter::new(file))
        .map_err(|e| mcap_error(&args.mcap, e))?;
    let bytes = sync_file(&args.mcap, w)?;
    Ok(format!(
        "wrote {} ({bytes} bytes; {} frames, {} events)\n",
        args.mcap.display(),
        mission.frame_count(),
        mission.events.len()
    ))
}

/// Write `rec` to `path` as MCAP (`sar run --mcap` and `sar export`); returns its size.
pub fn write_file(path: &Path, rec: &MissionRecording<'_>) -> Result<u64, CliError> {
    let mut stream = create_stream(path, &rec.head)?;
    stream.push_events(rec.events);
    stream
        .push_frames(rec.frames)
        .map_err(|e| mcap_error(path, e))?;
    close_stream(path, stream, rec.result)
}

/// An MCAP file being written to `path`.
pub type FileStream<'a> = McapStream<'a, std::io::BufWriter<std::fs::File>>;

/// Start writing the recording of `head`'s mission to `path` (see [`McapStream`]).
pub fn create_stream<'a>(
    path: &Path,
    head: &RecordingHead<'a>,
) -> Result<FileStream<'a>, CliError> {
    let file = std::fs::File::create(path).map_err(|e| write_error(path, e.to_string()))?;
    McapStream::start(head, std::io::BufWriter::new(file)).map_err(|e| mcap_error(path, e))
}

/// Finish the file `stream` writes to `path`, with `result`; returns its size.
pub fn close_stream(
    path: &Path,
    stream: FileStream<'_>,
    result: Option<&MissionResult>,
) -> Result<u64, CliError> {
    let w = stream.finish(result).map_err(|e| mcap_error(path, e))?;
    sync_file(path, w)
}

/// Flush and sync the file written to `path`; returns its size.
fn sync_file(path: &Path, w: std::io::BufWriter<std::fs::File>) -> Result<u64, CliError> {
    let fail = |e: String| write_error(path, e);
    let file = w.into_inner().map_err(|e| fail(e.error().to_string()))?;
    file.sync_all().map_err(|e| fail(e.to_string()))?;
    file.metadata()
        .map(|m| m.len())
        .map_err(|e| fail(e.to_string()))
}

/// The error of writing `path`: `--mcap: cannot write 'PATH': …`.
pub fn mcap_error(path: &Path, e: ExportError) -> CliError {
    write_error(path, e.to_string())
}

fn write_error(path: &Path, e: String) -> CliError {
    CliError::input(format!("--mcap: cannot write '{}': {e}", path.display()))
}
