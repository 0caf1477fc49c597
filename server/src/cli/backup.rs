//! `sar backup --db data/sar.db --to backup.db`: an online backup of the service's SQLite
//! database, taken while the service runs (see [`crate::store::sqlite::backup`]); restore
//! by serving the copy (`sar serve --db backup.db`). PostgreSQL is backed up with its own
//! tools (`pg_dump`; docs/operations.md, "Backup and restore").

use std::path::PathBuf;

use clap::Args;

use super::CliError;
use crate::store::DbLocation;

/// Flags of `sar backup`.
#[derive(Debug, Clone, Args)]
pub struct BackupArgs {
    /// The service's database (as `sar serve --db`); a SQLite file.
    #[arg(
        long,
        env = "SAR_DB",
        default_value = "./data/sar.db",
        hide_env_values = true
    )]
    pub db: DbLocation,
    /// The backup to write: a new file (an existing one is never overwritten).
    #[arg(long, value_name = "FILE")]
    pub to: PathBuf,
}

/// `sar backup`: copy, check, and say what the copy holds.
pub fn execute(args: &BackupArgs) -> Result<String, CliError> {
    let Some(from) = args.db.sqlite_path() else {
        return Err(CliError::input(
            "--db: sar backup copies a SQLite file; back a PostgreSQL database up with \
             pg_dump (docs/operations.md, \"Backup and restore\")",
        ));
    };
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .map_err(|e| CliError::input(format!("starting the runtime: {e}")))?;
    let s = runtime
        .block_on(crate::store::sqlite::backup::backup(from, &args.to))
        .map_err(|e| CliError::input(format!("{e:#}")))?;
    Ok(format!(
        "backed up {} to {} ({} bytes; {} missions, {} finished, {} recordings; integrity ok)\n",
        from.display(),
        args.to.display(),
        s.bytes,
        s.missions,
        s.finished,
        s.recordings
    ))
}
