//! Where the store lives, as `--db` / `SAR_DB` names it: parsed once, at the edge.
//!
//! - `sqlite://PATH` or a bare path (as before there were two backends): one SQLite
//!   file, the embedded default.
//! - `postgres://…` or `postgresql://…`: a PostgreSQL database shared by any number of
//!   API and worker nodes.
//!
//! Any other `scheme://` is refused, so that `--db mysql://host/sar` cannot quietly
//! become a SQLite file inside a folder named `mysql:`.

use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// The database of `--db` (see the module docs).
#[derive(Clone, PartialEq, Eq)]
pub enum DbLocation {
    /// A SQLite file (created with its directory when missing).
    Sqlite(PathBuf),
    /// A PostgreSQL connection URL, kept whole for the driver (it may hold a password,
    /// so it is never printed as is: see [`DbLocation::redacted`]).
    Postgres(String),
}

impl DbLocation {
    /// The SQLite file, if this is one.
    pub fn sqlite_path(&self) -> Option<&Path> {
        match self {
            Self::Sqlite(p) => Some(p),
            Self::Postgres(_) => None,
        }
    }

    /// True for a PostgreSQL database (a store shared by several nodes).
    pub fn is_postgres(&self) -> bool {
        matches!(self, Self::Postgres(_))
    }

    /// For logs and messages: the URL with any password replaced by `***`.
    pub fn redacted(&self) -> String {
        match self {
            Self::Sqlite(p) => p.display().to_string(),
            Self::Postgres(url) => redact_password(url),
        }
    }

    /// Where derived files (the MCAP cache of finished missions) live: beside a SQLite
    /// file; for PostgreSQL, a folder of this machine's temporary directory named after
    /// the database (each node keeps its own cache; deleting it only costs a rewrite).
    pub fn derived_files_base(&self) -> PathBuf {
        match self {
            Self::Sqlite(p) => p.clone(),
            Self::Postgres(url) => {
                let name: String = redact_password(url)
                    .chars()
                    .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
                    .collect();
                std::env::temp_dir().join(format!("sar-{name}"))
            }
        }
    }
}

fn redact_password(url: &str) -> String {
    // postgres://user:password@host/db → postgres://user:***@host/db
    let Some((scheme, rest)) = url.split_once("://") else {
        return url.to_owned();
    };
    let (authority, tail) = match rest.find('/') {
        Some(i) => rest.split_at(i),
        None => (rest, ""),
    };
    match authority.rsplit_once('@') {
        Some((userinfo, host)) => match userinfo.split_once(':') {
            Some((user, _)) => format!("{scheme}://{user}:***@{host}{tail}"),
            None => url.to_owned(),
        },
        None => url.to_owned(),
    }
}

impl fmt::Debug for DbLocation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "DbLocation({})", self.redacted())
    }
}

impl fmt::Display for DbLocation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.redacted())
    }
}

impl From<PathBuf> for DbLocation {
    fn from(p: PathBuf) -> Self {
        Self::Sqlite(p)
    }
}

impl FromStr for DbLocation {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        if s.is_empty() {
            return Err("empty: give a SQLite file path or a postgres:// URL".into());
        }
        let Some((scheme, rest)) = s.split_once("://") else {
            return Ok(Self::Sqlite(PathBuf::from(s)));
        };
        match scheme.to_ascii_lowercase().as_str() {
            "sqlite" if rest.is_empty() => Err("sqlite:// needs a file path after it".into()),
            "sqlite" => Ok(Self::Sqlite(PathBuf::from(rest))),
            "postgres" | "postgresql" => Ok(Self::Postgres(s.to_owned())),
            other => Err(format!(
                "unsupported database scheme '{other}://': use a SQLite file path, \
                 sqlite://PATH or postgres://USER@HOST/DB"
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_form_of_db_is_parsed_or_refused() {
        let cases: &[(&str, Result<DbLocation, &str>)] = &[
            (
                "./data/sar.db",
                Ok(DbLocation::Sqlite("./data/sar.db".into())),
            ),
            (
                "sqlite:///tmp/x.db",
                Ok(DbLocation::Sqlite("/tmp/x.db".into())),
            ),
            ("sqlite://rel.db", Ok(DbLocation::Sqlite("rel.db".into()))),
            (
                "postgres://u@h/sar",
                Ok(DbLocation::Postgres("postgres://u@h/sar".into())),
            ),
            (
                "postgresql://u@h:5433/sar",
                Ok(DbLocation::Postgres("postgresql://u@h:5433/sar".into())),
            ),
            (
                "mysql://h/sar",
                Err("unsupported database scheme 'mysql://'"),
            ),
            ("sqlite://", Err("needs a file path")),
            ("", Err("empty")),
        ];
        for (input, expect) in cases {
            let got = input.parse::<DbLocation>();
            match (expect, &got) {
                (Ok(want), Ok(have)) => assert_eq!(want, have, "{input}"),
                (Err(msg), Err(e)) => assert!(e.contains(msg), "{input}: {e}"),
                _ => panic!("{input}: {got:?}"),
            }
        }
    }

    #[test]
    fn passwords_never_reach_the_logs() {
        let db: DbLocation = "postgres://sar:s3cret@db.lab:5432/sar".parse().unwrap();
        assert_eq!(db.to_string(), "postgres://sar:***@db.lab:5432/sar");
        assert!(!format!("{db:?}").contains("s3cret"));
        assert!(!db.derived_files_base().to_string_lossy().contains("s3cret"));
        let plain: DbLocation = "postgres://sar@db.lab/sar".parse().unwrap();
        assert_eq!(plain.to_string(), "postgres://sar@db.lab/sar");
    }
}
