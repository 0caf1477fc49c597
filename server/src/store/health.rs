//! Storage health: writes that fail because the disk holding the database is full
//! ([`StoreError::DiskFull`]) or its files cannot be written ([`StoreError::Io`]).
//!
//! Every call of a backend goes through [`StorageHealth::read`] or
//! [`StorageHealth::write`] (the forwarding macro of `store/mod.rs`), so every such failure
//! is seen wherever it happened — a submission, a worker storing a result, a progress
//! report, a read — and counted in `sar_storage_failures_total{kind}`. The first one puts
//! the store in the **degraded** state (`/healthz` says so in its body, and
//! `sar_storage_degraded` is 1). A full disk still takes the small writes that fit in the
//! pages the database already has (a progress report) while it refuses the ones that need
//! new space (a submission, a result's frames), so one stored write does not prove the
//! disk is back: the state ends at the first write stored after [`QUIET`] without a
//! failure, and never while a worker holds a result it could not store
//! ([`StorageHealth::hold`]). Nothing is refused
//! up front while degraded: each write is tried, so the service resumes by itself the
//! moment space is freed. While degraded and nothing else writes, [`spawn_probe`] makes
//! one small real write every [`PROBE_EVERY`], so the state ends without waiting for a
//! client.
//!
//! A failed write is rolled back whole by the database (SQLite's and PostgreSQL's atomic
//! commit), so nothing half-stored remains: a submission answered 507 stored nothing, a
//! worker keeps its result and tries again (see `worker/`).

use std::future::Future;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use prometheus::{IntCounterVec, Opts};
use tokio::sync::watch;
use tokio::task::JoinHandle;

use crate::domain::model::{now_ms, rfc3339};
use crate::store::{MissionStore, StoreError};

/// How often a degraded store tries a small write of its own.
pub const PROBE_EVERY: Duration = Duration::from_secs(2);

/// How long writes must go without a storage failure before a stored one ends the
/// degraded state.
pub const QUIET: Duration = Duration::from_secs(5);

/// What kind of storage failure (the `kind` label of `sar_storage_failures_total`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StorageFailure {
    /// The disk is full.
    DiskFull,
    /// The database's files could not be read or written.
    Io,
}

impl StorageFailure {
    /// The failure of a store error, if it is one.
    pub fn of(e: &StoreError) -> Option<Self> {
        match e {
            StoreError::DiskFull(_) => Some(Self::DiskFull),
            StoreError::Io(_) => Some(Self::Io),
            _ => None,
        }
    }

    /// Its metric label: `disk_full` or `io_error`.
    pub fn label(self) -> &'static str {
        match self {
            Self::DiskFull => "disk_full",
            Self::Io => "io_error",
        }
    }
}

/// Since when, and why, writes fail.
#[derive(Debug, Clone)]
pub struct Degraded {
    /// The latest failure's kind.
    pub kind: StorageFailure,
    /// Unix ms of the failure that began this degraded state.
    pub since_ms: i64,
    /// Failed calls since then.
    pub failures: u64,
    /// The latest failure, as the database said it.
    pub last_error: String,
    /// When the latest failure was seen.
    pub last_failure: Instant,
}

impl Degraded {
    /// One sentence for `/healthz` and the logs.
    pub fn sentence(&self) -> String {
        let cause = match self.kind {
            StorageFailure::DiskFull => "the disk holding the database is full",
            StorageFailure::Io => "the database's files cannot be written (I/O error)",
        };
        format!(
            "degraded: {cause} since {} ({} failed writes; last: {}); reads are answered, \
             submissions get 507 or 503 with Retry-After and nothing accepted is lost; writes \
             resume by themselves once space is freed",
            rfc3339(self.since_ms),
            self.failures,
            self.last_error
        )
    }
}

/// The storage health of one store; see the module docs.
pub struct StorageHealth {
    failures: IntCounterVec,
    state: Mutex<Option<Degraded>>,
    held: AtomicUsize,
}

/// A result a worker could not store and holds until it is (see [`StorageHealth::hold`]).
#[derive(Debug)]
pub struct Held<'a>(&'a StorageHealth);

impl Drop for Held<'_> {
    fn drop(&mut self) {
        self.0.held.fetch_sub(1, Ordering::SeqCst);
    }
}

impl std::fmt::Debug for StorageHealth {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("StorageHealth")
            .field("degraded", &self.degraded())
            .finish_non_exhaustive()
    }
}

impl Default for StorageHealth {
    fn default() -> Self {
        Self::new()
    }
}

impl StorageHealth {
    /// Healthy, with its counter (registered by [`crate::metrics::Metrics`]).
    pub fn new() -> Self {
        let failures = IntCounterVec::new(
            Opts::new(
                "sar_storage_failures_total",
                "Database calls that failed for a full disk (disk_full) or an I/O error (io_error)",
            ),
            &["kind"],
        )
        .expect("a valid metric");
        for kind in [StorageFailure::DiskFull, StorageFailure::Io] {
            failures.with_label_values(&[kind.label()]);
        }
        Self {
            failures,
            state: Mutex::new(None),
            held: AtomicUsize::new(0),
        }
    }

    /// `sar_storage_failures_total{kind}`.
    pub fn failures(&self) -> &IntCounterVec {
        &self.failures
    }

    /// The degraded state, `None` while writes are stored.
    pub fn degraded(&self) -> Option<Degraded> {
        self.state.lock().unwrap_or_else(|p| p.into_inner()).clone()
    }

    /// A worker holds a result it could not store: the store stays degraded until every
    /// such guard is dropped (the result stored, or given up at shutdown).
    pub fn hold(&self) -> Held<'_> {
        self.held.fetch_add(1, Ordering::SeqCst);
        Held(self)
    }

    /// A read: a storage failure is counted.
    pub async fn read<T>(
        &self,
        call: impl Future<Output = Result<T, StoreError>>,
    ) -> Result<T, StoreError> {
        let out = call.await;
        if let Err(e) = &out {
            self.failed(e);
        }
        out
    }

    /// A write: a storage failure is counted; an answer for which `stored` is true (the
    /// write changed rows) ends the degraded state.
    pub async fn write<T>(
        &self,
        call: impl Future<Output = Result<T, StoreError>>,
        stored: impl FnOnce(&T) -> bool,
    ) -> Result<T, StoreError> {
        let out = call.await;
        match &out {
            Err(e) => self.failed(e),
            Ok(v) if stored(v) => self.stored(),
            Ok(_) => {}
        }
        out
    }

    fn failed(&self, e: &StoreError) {
        let Some(kind) = StorageFailure::of(e) else {
            return;
        };
        self.failures.with_label_values(&[kind.label()]).inc();
        let mut state = self.state.lock().unwrap_or_else(|p| p.into_inner());
        match state.as_mut() {
            Some(d) => {
                d.kind = kind;
                d.failures += 1;
                d.last_error = e.to_string();
                d.last_failure = Instant::now();
            }
            None => {
                let d = Degraded {
                    kind,
                    since_ms: now_ms(),
                    failures: 1,
                    last_error: e.to_string(),
                    last_failure: Instant::now(),
                };
                tracing::error!(kind = kind.label(), error = %e, "storage {}", d.sentence());
                *state = Some(d);
            }
        }
    }

    fn stored(&self) {
        let mut state = self.state.lock().unwrap_or_else(|p| p.into_inner());
        let over = state.as_ref().is_some_and(|d| {
            d.last_failure.elapsed() >= QUIET && self.held.load(Ordering::SeqCst) == 0
        });
        if !over {
            return;
        }
        if let Some(d) = state.take() {
            tracing::warn!(
                failures = d.failures,
                since = %rfc3339(d.since_ms),
                "storage writable again: writes are stored"
            );
        }
    }
}

/// While `store` is degraded, try one small write every [`PROBE_EVERY`] (so `/healthz`
/// turns `ok` once space is back even when nothing else writes), until `stop`.
pub fn spawn_probe(
    store: Arc<dyn MissionStore>,
    mut stop: watch::Receiver<bool>,
) -> JoinHandle<()> {
    tokio::spawn(async move {
        let Some(health) = store.storage_health() else {
            return;
        };
        loop {
            tokio::select! {
                _ = tokio::time::sleep(PROBE_EVERY) => {}
                _ = stop.changed() => return,
            }
            if *stop.borrow() {
                return;
            }
            if health.degraded().is_some() {
                // Counted and judged by `write` like any other write.
                let _ = store.write_probe().await;
            }
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn full() -> StoreError {
        StoreError::DiskFull("database or disk is full".into())
    }

    /// Ages the latest failure past [`QUIET`].
    fn quiet(h: &StorageHealth) {
        let mut state = h.state.lock().unwrap();
        let d = state.as_mut().unwrap();
        d.last_failure = Instant::now() - QUIET - Duration::from_millis(1);
    }

    #[tokio::test]
    async fn a_write_stored_right_after_a_failure_or_while_a_result_is_held_does_not_end_it() {
        let h = StorageHealth::new();
        let _ = h.write(async { Err::<(), _>(full()) }, |_| true).await;
        // A progress report that fits in the pages the file already has.
        let _ = h.write(async { Ok::<_, StoreError>(true) }, |b| *b).await;
        assert!(h.degraded().is_some(), "stored within QUIET of a failure");
        let held = h.hold();
        quiet(&h);
        let _ = h.write(async { Ok::<_, StoreError>(true) }, |b| *b).await;
        assert!(h.degraded().is_some(), "stored while a result is held");
        drop(held);
        let _ = h.write(async { Ok::<_, StoreError>(true) }, |b| *b).await;
        assert!(h.degraded().is_none());
    }

    #[tokio::test]
    async fn a_failure_degrades_until_a_write_is_stored() {
        let h = StorageHealth::new();
        assert!(h.degraded().is_none());
        let _ = h.write(async { Err::<(), _>(full()) }, |_| true).await;
        let _ = h.read(async { Err::<(), _>(full()) }).await;
        let d = h.degraded().expect("degraded");
        assert_eq!((d.kind, d.failures), (StorageFailure::DiskFull, 2));
        assert!(d.sentence().contains("disk holding the database is full"));
        // A write that changed nothing (a claim of an empty queue) proves nothing.
        let _ = h
            .write(async { Ok::<_, StoreError>(None::<u8>) }, Option::is_some)
            .await;
        assert!(h.degraded().is_some());
        // Other errors are not storage failures.
        let _ = h.read(async { Err::<(), _>(StoreError::BadCursor) }).await;
        assert_eq!(h.degraded().unwrap().failures, 2);
        quiet(&h);
        let _ = h.write(async { Ok::<_, StoreError>(true) }, |b| *b).await;
        assert!(h.degraded().is_none());
        assert_eq!(h.failures().with_label_values(&["disk_full"]).get(), 2);
        assert_eq!(h.failures().with_label_values(&["io_error"]).get(), 0);
    }
}
