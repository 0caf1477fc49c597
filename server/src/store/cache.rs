//! The one read cache of missions, in front of any [`MissionStore`]: it serves
//! `GET /api/missions/{id}`, the hottest route, and every other read of one mission.
//!
//! Clients watching a mission poll it, often many times a second. Without the cache every
//! poll is a database read, a hop to the database thread and back, whose context switches
//! cost more than the read itself; and a finished mission's answer would be serialised
//! again for every poll. So a mission read once is kept:
//! - a **finished** mission (`finished`, `failed`, `cancelled`) changes only once more,
//!   when retention prunes its recording: its record and its serialised JSON answer are
//!   kept until the cache is full (this process's prunes drop them), and on a database
//!   shared with other nodes for at most [`SHARED_FINISHED_TTL`], within which another
//!   node's prune shows;
//! - a **queued or running** one is kept until something changes it, and at most
//!   [`DEFAULT_TTL`].
//!
//! An entry's JSON answer is serialised from its record the first time it is asked for
//! and served from then on, whatever the status: it lives and goes with its record, so
//! it is exactly as current. (A queued mission polled at 10,000 req/s was serialised
//! 10,000 times a second before; see docs/benchmarks.md.)
//!
//! # Why it is exact in one process: the generation guard
//! Every write that can change a mission row goes through this wrapper
//! ([`claim`](MissionStore::claim), progress, finish, fail, re-queue, cancel, recovery),
//! and drops the mission's entry once the write returns. That alone is not enough: a read
//! that started before a write can finish after it and put back the record the write
//! replaced. So every drop bumps a generation counter and records it as that mission's
//! last write, and a read's record is kept only if *that mission* was not written (nor
//! everything dropped) between the start of the read and the insert (checked under the
//! same lock the drop takes). A raced read is answered but not kept; the next read fetches
//! afresh. Writes to other missions (the workers' progress reports, several a second) do
//! not void a read: with one global generation they did, and under load the entry of a
//! polled mission went unkept for long stretches.
//!
//! Writes by another process sharing the database (other nodes on PostgreSQL) become
//! visible within [`DEFAULT_TTL`] (two while a refresh is under way, below). Bounded: when full, every entry is dropped and the
//! cache refills on demand (simple, and a cold cache costs only reads).
//!
//! # One read per miss: single flight
//! When a queued or running mission's entry expires under load (thirty-two clients
//! polling it), every poll misses at once. So a read of a mission that another read of it
//! is already fetching, begun after the mission's last write, waits for that read's answer
//! instead of asking the database again: one query per miss, not one per client (without
//! it, each expiry sent a burst of queries to the database's few connections; figures in
//! docs/benchmarks.md). A read never joins one that began before the last
//! write (the generation differs), so a client still reads its own writes; if the first
//! read fails or is dropped, the others read for themselves. While such a refresh is under
//! way, readers that find the expired record (at most one TTL past its time) are answered
//! with it instead of waiting: only the refreshing reader waits for the database. So
//! another process's write shows within two TTLs at the worst.

use std::collections::HashMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, OnceLock, RwLock};
use std::time::{Duration, Instant};

use axum::body::Bytes;
use futures::future::BoxFuture;
use sim_core::Scenario;

use crate::domain::model::RunResult;
use uuid::Uuid;

use crate::domain::model::{
    BatchRecord, MissionFilter, MissionPage, MissionRecord, NewBatch, NewMission,
};
use crate::store::{
    BatchCancel, BatchSummary, CancelOutcome, Claim, ClaimedMission, Completion, FramesBlob,
    MissionStore, MissionsAfter, ProgressAck, ResultFilter, RetrySource, StoreError, view_json,
};

/// The longest a queued or running mission is kept (bounds staleness from writers in
/// other processes; finished missions never change and are kept regardless).
pub const DEFAULT_TTL: Duration = Duration::from_millis(250);
/// On a database shared with other processes, the longest a finished mission is kept:
/// it changes once more when another node's retention prunes its recording
/// (`recording_pruned`).
pub const SHARED_FINISHED_TTL: Duration = Duration::from_secs(10);
/// Missions kept at most.
pub const DEFAULT_CAPACITY: usize = 10_000;

/// One kept mission (shared by every reader it answers).
struct Entry {
    /// When it was read.
    at: Instant,
    record: MissionRecord,
    /// Its JSON answer, serialised from `record` once asked for (or why it could not be).
    json: OnceLock<Result<Bytes, String>>,
}

impl Entry {
    fn new(record: MissionRecord) -> Arc<Self> {
        Arc::new(Self {
            at: Instant::now(),
            record,
            json: OnceLock::new(),
        })
    }

    /// The JSON answer of `record`, serialised by the first reader that asks.
    fn json(&self) -> Result<Bytes, StoreError> {
        self.json
            .get_or_init(|| view_json(self.record.clone()).map_err(|e| e.to_string()))
            .clone()
            .map_err(StoreError::Corrupt)
    }

    /// Still answerable: a finished mission for ever on a database of its own (or for
    /// `finished_ttl` on a shared one), another for `ttl`.
    fn fresh(&self, ttl: Duration, finished_ttl: Option<Duration>) -> bool {
        if self.record.status.is_terminal() {
            finished_ttl.is_none_or(|t| self.at.elapsed() < t)
        } else {
            self.at.elapsed() < ttl
        }
    }
}

/// The kept missions and, for the generation guard, when each was last written.
#[derive(Default)]
struct Table {
    map: HashMap<Uuid, Arc<Entry>>,
    /// The generation of the last write to each mission written since `last_all`.
    written: HashMap<Uuid, u64>,
    /// The generation of the last drop of everything (or of forgetting `written`).
    last_all: u64,
}

impl Table {
    /// No write to mission `id` since generation `seen`.
    fn unwritten_since(&self, id: Uuid, seen: u64) -> bool {
        self.last_all <= seen && self.written.get(&id).is_none_or(|w| *w <= seen)
    }
}

/// A read of one mission in flight, which later readers at the same generation join.
struct Flight {
    generation: u64,
    /// `Some(Ok(entry))` once the read is done, `Some(Err(()))` if it failed.
    answer: tokio::sync::watch::Receiver<Option<Result<Option<Arc<Entry>>, ()>>>,
}

/// `inner` with mission reads cached; see the module docs.
pub struct CachedStore {
    inner: Arc<dyn MissionStore>,
    entries: RwLock<Table>,
    generation: AtomicU64,
    ttl: Duration,
    /// `Some` on a database shared with other processes ([`SHARED_FINISHED_TTL`]).
    finished_ttl: Option<Duration>,
    capacity: usize,
    flights: Mutex<HashMap<Uuid, Arc<Flight>>>,
    /// Reads that went to `inner` (tests and metrics).
    misses: AtomicU64,
}

impl CachedStore {
    /// Wrap `inner` with the default TTL and capacity.
    pub fn new(inner: Arc<dyn MissionStore>) -> Self {
        Self::with_limits(inner, DEFAULT_TTL, DEFAULT_CAPACITY)
    }

    /// Wrap `inner`, keeping at most `capacity` missions, queued and running ones for at
    /// most `ttl` each.
    pub fn with_limits(inner: Arc<dyn MissionStore>, ttl: Duration, capacity: usize) -> Self {
        // Other processes write a shared database (PostgreSQL, which signals its queue).
        let finished_ttl = inner.queue_signal().map(|_| SHARED_FINISHED_TTL);
        Self {
            finished_ttl,
            inner,
            entries: RwLock::new(Table::default()),
            generation: AtomicU64::new(0),
            ttl,
            capacity: capacity.max(1),
            flights: Mutex::new(HashMap::new()),
            misses: AtomicU64::new(0),
        }
    }

    /// Reads of missions that went to the backend so far.
    pub fn misses(&self) -> u64 {
        self.misses.load(Ordering::Relaxed)
    }

    fn forget(&self, id: Uuid) {
        let g = self.generation.fetch_add(1, Ordering::SeqCst) + 1;
        let mut t = self.entries.write().unwrap_or_else(|p| p.into_inner());
        t.map.remove(&id);
        t.written.insert(id, g);
        if t.written.len() > self.capacity {
            // Bounded: forgetting which missions were written counts as a write to all.
            t.written.clear();
            t.last_all = g;
        }
    }

    /// Run `write` for mission `id`, then drop its entry (whatever the outcome: a failed
    /// write may still have changed the row).
    async fn forgetting<T>(&self, id: Uuid, write: BoxFuture<'_, T>) -> T {
        let out = write.await;
        self.forget(id);
        out
    }

    fn forget_all(&self) {
        let g = self.generation.fetch_add(1, Ordering::SeqCst) + 1;
        let mut t = self.entries.write().unwrap_or_else(|p| p.into_inner());
        t.map.clear();
        t.written.clear();
        t.last_all = g;
    }

    fn cached(&self, id: Uuid) -> Option<Arc<Entry>> {
        let entries = self.entries.read().unwrap_or_else(|p| p.into_inner());
        let entry = entries.map.get(&id)?;
        entry
            .fresh(self.ttl, self.finished_ttl)
            .then(|| entry.clone())
    }

    /// A queued or running mission's expired record, if it expired less than one TTL ago
    /// (served to readers that would otherwise wait for a refresh already under way).
    fn stale(&self, id: Uuid) -> Option<Arc<Entry>> {
        let entries = self.entries.read().unwrap_or_else(|p| p.into_inner());
        let entry = entries.map.get(&id)?;
        (entry.at.elapsed() < 2 * self.ttl).then(|| entry.clone())
    }

    /// Mission `id`'s entry: the kept one while fresh, else read (one read per miss).
    async fn read_entry(&self, id: Uuid) -> Result<Option<Arc<Entry>>, StoreError> {
        if let Some(entry) = self.cached(id) {
            return Ok(Some(entry));
        }
        let generation = self.generation.load(Ordering::SeqCst);
        // Join a read of this mission begun at this generation, or lead one.
        let (flight, sender) = {
            let mut flights = self.flights.lock().unwrap_or_else(|p| p.into_inner());
            let joinable = |f: &Flight| {
                self.entries
                    .read()
                    .unwrap_or_else(|p| p.into_inner())
                    .unwritten_since(id, f.generation)
            };
            match flights.get(&id) {
                Some(f) if joinable(f) => (f.clone(), None),
                _ => {
                    let (tx, rx) = tokio::sync::watch::channel(None);
                    let f = Arc::new(Flight {
                        generation,
                        answer: rx,
                    });
                    flights.insert(id, f.clone());
                    (f, Some(tx))
                }
            }
        };
        let Some(tx) = sender else {
            // A refresh is under way at this generation (no write since): the record it
            // replaces is at most one TTL past its time; answer with it rather than wait.
            if let Some(rec) = self.stale(id) {
                return Ok(Some(rec));
            }
            let mut rx = flight.answer.clone();
            if let Ok(answer) = rx.wait_for(Option::is_some).await
                && let Some(Ok(entry)) = answer.as_ref()
            {
                return Ok(entry.clone());
            }
            // The leader failed or was dropped: read alone.
            return self.fetch(id, generation).await;
        };
        let out = self.fetch(id, generation).await;
        let _ = tx.send(Some(out.as_ref().map(Clone::clone).map_err(|_| ())));
        let mut flights = self.flights.lock().unwrap_or_else(|p| p.into_inner());
        if flights.get(&id).is_some_and(|f| Arc::ptr_eq(f, &flight)) {
            flights.remove(&id);
        }
        out
    }

    /// Read mission `id` from the backend (the generation was `generation` before) and
    /// keep it unless a write raced the read.
    async fn fetch(&self, id: Uuid, generation: u64) -> Result<Option<Arc<Entry>>, StoreError> {
        self.misses.fetch_add(1, Ordering::Relaxed);
        let rec = self.inner.mission(id).await?;
        Ok(rec.map(|rec| self.keep(id, rec, generation)))
    }

    /// Keep `rec`, read when the generation was `seen`, unless this mission was written
    /// (or everything dropped) since: the record may be older than that write (the
    /// generation guard of the module docs). Its entry either way.
    fn keep(&self, id: Uuid, rec: MissionRecord, seen: u64) -> Arc<Entry> {
        let entry = Entry::new(rec);
        let mut t = self.entries.write().unwrap_or_else(|p| p.into_inner());
        // Checked under the lock that `forget` takes to record its write.
        if t.unwritten_since(id, seen) {
            if t.map.len() >= self.capacity {
                t.map.clear();
            }
            t.map.insert(id, entry.clone());
        }
        entry
    }

    async fn read_mission(&self, id: Uuid) -> Result<Option<MissionRecord>, StoreError> {
        Ok(self.read_entry(id).await?.map(|e| e.record.clone()))
    }

    async fn read_mission_json(&self, id: Uuid) -> Result<Option<Bytes>, StoreError> {
        self.read_entry(id).await?.map(|e| e.json()).transpose()
    }
}

impl MissionStore for CachedStore {
    fn enqueue<'a>(
        &'a self,
        batch: Option<&'a NewBatch>,
        missions: &'a [NewMission],
        capacity: usize,
    ) -> BoxFuture<'a, Result<(), StoreError>> {
        // New rows only: nothing cached can change.
        Box::pin(async move {
            let out = self.inner.enqueue(batch, missions, capacity).await;
            if out.is_ok() {
                crate::store::journal::accepted(batch, missions);
            }
            out
        })
    }

    fn claim<'a>(
        &'a self,
        worker: &'a str,
    ) -> BoxFuture<'a, Result<Option<ClaimedMission>, StoreError>> {
        Box::pin(async move {
            let claimed = self.inner.claim(worker).await;
            if let Ok(Some(job)) = &claimed {
                self.forget(job.claim.id);
            }
            claimed
        })
    }

    fn report_progress<'a>(
        &'a self,
        claim: &'a Claim,
        sim_time_s: f64,
    ) -> BoxFuture<'a, Result<ProgressAck, StoreError>> {
        Box::pin(self.forgetting(claim.id, self.inner.report_progress(claim, sim_time_s)))
    }

    fn finish<'a>(
        &'a self,
        claim: &'a Claim,
        done: &'a Completion,
    ) -> BoxFuture<'a, Result<bool, StoreError>> {
        Box::pin(self.forgetting(claim.id, self.inner.finish(claim, done)))
    }

    fn fail<'a>(
        &'a self,
        claim: &'a Claim,
        error: &'a str,
    ) -> BoxFuture<'a, Result<bool, StoreError>> {
        Box::pin(self.forgetting(claim.id, self.inner.fail(claim, error)))
    }

    fn requeue<'a>(&'a self, claim: &'a Claim) -> BoxFuture<'a, Result<bool, StoreError>> {
        Box::pin(self.forgetting(claim.id, self.inner.requeue(claim)))
    }

    fn recover_running(&self) -> BoxFuture<'_, Result<u64, StoreError>> {
        Box::pin(async move {
            let n = self.inner.recover_running().await;
            self.forget_all();
            n
        })
    }

    fn cancel(&self, id: Uuid) -> BoxFuture<'_, Result<CancelOutcome, StoreError>> {
        Box::pin(async move {
            let out = self.forgetting(id, self.inner.cancel(id)).await;
            if let Ok(o) = &out {
                crate::store::journal::cancel(id, o);
            }
            out
        })
    }

    fn queue_depth(&self) -> BoxFuture<'_, Result<usize, StoreError>> {
        self.inner.queue_depth()
    }

    fn queue_signal(&self) -> Option<Arc<tokio::sync::Notify>> {
        self.inner.queue_signal()
    }

    fn announce_node<'a>(
        &'a self,
        live_url: &'a str,
        workers: usize,
    ) -> BoxFuture<'a, Result<(), StoreError>> {
        self.inner.announce_node(live_url, workers)
    }

    fn live_endpoint(&self, id: Uuid) -> BoxFuture<'_, Result<Option<String>, StoreError>> {
        self.inner.live_endpoint(id)
    }

    fn mission(&self, id: Uuid) -> BoxFuture<'_, Result<Option<MissionRecord>, StoreError>> {
        Box::pin(self.read_mission(id))
    }

    fn mission_scenario_spec(
        &self,
        id: Uuid,
    ) -> BoxFuture<'_, Result<Option<Scenario>, StoreError>> {
        self.inner.mission_scenario_spec(id)
    }

    fn list<'a>(
        &'a self,
        filter: &'a MissionFilter,
        cursor: Option<&'a str>,
        limit: usize,
    ) -> BoxFuture<'a, Result<MissionPage, StoreError>> {
        self.inner.list(filter, cursor, limit)
    }

    fn all_missions<'a>(
        &'a self,
        filter: &'a MissionFilter,
    ) -> BoxFuture<'a, Result<Vec<MissionRecord>, StoreError>> {
        self.inner.all_missions(filter)
    }

    fn frames(&self, id: Uuid) -> BoxFuture<'_, Result<Option<FramesBlob>, StoreError>> {
        self.inner.frames(id)
    }

    fn results<'a>(
        &'a self,
        filter: &'a ResultFilter,
    ) -> BoxFuture<'a, Result<Vec<RunResult>, StoreError>> {
        self.inner.results(filter)
    }

    fn batch(&self, id: Uuid) -> BoxFuture<'_, Result<Option<BatchRecord>, StoreError>> {
        self.inner.batch(id)
    }

    fn sweep_results(&self, id: Uuid) -> BoxFuture<'_, Result<Vec<(u32, RunResult)>, StoreError>> {
        self.inner.sweep_results(id)
    }

    fn batches<'a>(
        &'a self,
        kind: Option<&'a str>,
    ) -> BoxFuture<'a, Result<Vec<BatchSummary>, StoreError>> {
        self.inner.batches(kind)
    }

    /// Many missions change at once: everything kept is dropped.
    fn cancel_batch(&self, id: Uuid) -> BoxFuture<'_, Result<Option<BatchCancel>, StoreError>> {
        Box::pin(async move {
            let out = self.inner.cancel_batch(id).await;
            self.forget_all();
            if let Ok(Some(done)) = &out {
                crate::store::journal::batch_cancel(id, done);
            }
            out
        })
    }

    fn retry_sources(&self, id: Uuid) -> BoxFuture<'_, Result<Vec<RetrySource>, StoreError>> {
        self.inner.retry_sources(id)
    }

    fn annotate_batch<'a>(
        &'a self,
        id: Uuid,
        tags: Option<&'a [String]>,
        note: Option<&'a str>,
    ) -> BoxFuture<'a, Result<bool, StoreError>> {
        self.inner.annotate_batch(id, tags, note)
    }

    fn insert_scenario<'a>(
        &'a self,
        scenario: &'a Scenario,
    ) -> BoxFuture<'a, Result<(), StoreError>> {
        self.inner.insert_scenario(scenario)
    }

    fn scenario<'a>(
        &'a self,
        name: &'a str,
    ) -> BoxFuture<'a, Result<Option<Scenario>, StoreError>> {
        self.inner.scenario(name)
    }

    fn scenarios(&self) -> BoxFuture<'_, Result<Vec<Scenario>, StoreError>> {
        self.inner.scenarios()
    }

    fn mission_json(&self, id: Uuid) -> BoxFuture<'_, Result<Option<Bytes>, StoreError>> {
        Box::pin(self.read_mission_json(id))
    }

    fn close(&self) -> BoxFuture<'_, ()> {
        self.inner.close()
    }

    fn storage_health(&self) -> Option<Arc<crate::store::health::StorageHealth>> {
        self.inner.storage_health()
    }

    fn write_probe(&self) -> BoxFuture<'_, Result<(), StoreError>> {
        self.inner.write_probe()
    }

    /// A pruned mission's row changed (`recording_pruned_at`): its entry goes, although
    /// it is finished. (Other nodes' caches keep the finished answer they hold, whose
    /// `recording_pruned` may then lag; their `…/frames` reads the database and says 410.)
    fn prune_recordings<'a>(
        &'a self,
        policy: &'a crate::store::RetentionPolicy,
    ) -> BoxFuture<'a, Result<Vec<Uuid>, StoreError>> {
        Box::pin(async move {
            let pruned = self.inner.prune_recordings(policy).await;
            if let Ok(ids) = &pruned {
                for &id in ids {
                    self.forget(id);
                }
            }
            pruned
        })
    }

    fn recording_bytes(&self) -> BoxFuture<'_, Result<u64, StoreError>> {
        self.inner.recording_bytes()
    }

    fn database_bytes(&self) -> BoxFuture<'_, Result<u64, StoreError>> {
        self.inner.database_bytes()
    }

    fn missions_after<'a>(
        &'a self,
        filter: &'a MissionFilter,
        after: Option<i64>,
        limit: usize,
    ) -> BoxFuture<'a, Result<MissionsAfter, StoreError>> {
        self.inner.missions_after(filter, after, limit)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::model::MissionStatus;
    use crate::store::sqlite::tests::{completion, new_mission, store};

    async fn status(s: &dyn MissionStore, id: Uuid) -> MissionStatus {
        s.mission(id).await.unwrap().expect("exists").status
    }

    /// Every write through the wrapper shows in the next read: the cache is exact.
    #[tokio::test]
    async fn writes_through_the_wrapper_are_read_back_at_once() {
        let (_dir, sqlite) = store().await;
        let s = CachedStore::with_limits(Arc::new(sqlite), Duration::from_secs(3600), 100);
        let (a, b) = (new_mission(0, 1), new_mission(0, 2));
        s.enqueue(None, &[a.clone(), b.clone()], 10).await.unwrap();
        assert!(s.mission(Uuid::now_v7()).await.unwrap().is_none());
        assert_eq!(status(&s, a.id).await, MissionStatus::Queued);
        let job = s.claim("w").await.unwrap().expect("claimable");
        assert_eq!(job.claim.id, a.id);
        assert_eq!(status(&s, a.id).await, MissionStatus::Running);
        s.report_progress(&job.claim, 12.5).await.unwrap();
        assert_eq!(s.mission(a.id).await.unwrap().unwrap().sim_time_s, 12.5);
        assert!(s.finish(&job.claim, &completion(a.id)).await.unwrap());
        let done = s.mission(a.id).await.unwrap().unwrap();
        assert_eq!(done.status, MissionStatus::Finished);
        assert!(done.result.is_some());
        assert_eq!(status(&s, b.id).await, MissionStatus::Queued);
        s.cancel(b.id).await.unwrap();
        assert_eq!(status(&s, b.id).await, MissionStatus::Cancelled);
    }

    /// Reads are served from the cache: a write that bypasses the wrapper (another
    /// process) is not seen while the entry lives, and is once the TTL is zero.
    #[tokio::test]
    async fn reads_are_cached_until_the_ttl() {
        let (_dir, sqlite) = store().await;
        let sqlite: Arc<dyn MissionStore> = Arc::new(sqlite);
        let m = new_mission(0, 1);
        sqlite
            .enqueue(None, std::slice::from_ref(&m), 10)
            .await
            .unwrap();
        let kept = CachedStore::with_limits(sqlite.clone(), Duration::from_secs(3600), 100);
        let fresh = CachedStore::with_limits(sqlite.clone(), Duration::ZERO, 100);
        assert_eq!(status(&kept, m.id).await, MissionStatus::Queued);
        assert_eq!(status(&fresh, m.id).await, MissionStatus::Queued);
        sqlite.cancel(m.id).await.unwrap();
        assert_eq!(status(&kept, m.id).await, MissionStatus::Queued);
        assert_eq!(status(&fresh, m.id).await, MissionStatus::Cancelled);
        kept.recover_running().await.unwrap();
        assert_eq!(status(&kept, m.id).await, MissionStatus::Cancelled);
    }

    /// A read that began before a write must not put the old record back after it.
    #[tokio::test]
    async fn a_read_racing_a_write_is_not_kept() {
        let (_dir, sqlite) = store().await;
        let m = new_mission(0, 1);
        let s = CachedStore::with_limits(Arc::new(sqlite), Duration::from_secs(3600), 100);
        s.enqueue(None, std::slice::from_ref(&m), 10).await.unwrap();
        let old = s.inner.mission(m.id).await.unwrap().unwrap();
        let seen = s.generation.load(Ordering::SeqCst);
        // A write (here: a cancel) lands between the read and the keep.
        s.cancel(m.id).await.unwrap();
        s.keep(m.id, old, seen);
        assert!(s.cached(m.id).is_none(), "the pre-cancel record was kept");
        assert_eq!(status(&s, m.id).await, MissionStatus::Cancelled);
        assert!(s.cached(m.id).is_some(), "an unraced read is kept");
    }

    /// Another node's prune (a write that bypasses this wrapper) of a finished mission's
    /// recording: a cache of its own database keeps the finished record; one of a shared
    /// database sees the prune once its finished TTL is over.
    #[tokio::test]
    async fn on_a_shared_database_finished_missions_expire() {
        let (_dir, sqlite) = store().await;
        let sqlite: Arc<dyn MissionStore> = Arc::new(sqlite);
        let own = CachedStore::with_limits(sqlite.clone(), Duration::from_secs(3600), 100);
        let mut shared = CachedStore::with_limits(sqlite.clone(), Duration::from_secs(3600), 100);
        assert_eq!(own.finished_ttl, None, "SQLite is not shared");
        shared.finished_ttl = Some(Duration::ZERO);
        let m = new_mission(0, 1);
        own.enqueue(None, std::slice::from_ref(&m), 10)
            .await
            .unwrap();
        let job = own.claim("w").await.unwrap().unwrap();
        assert!(own.finish(&job.claim, &completion(m.id)).await.unwrap());
        for s in [&own, &shared] {
            let rec = s.mission(m.id).await.unwrap().unwrap();
            assert!(rec.recording_pruned_at.is_none());
            assert!(s.mission_json(m.id).await.unwrap().is_some());
        }
        let everything = crate::store::RetentionPolicy {
            max_bytes: Some(0),
            max_age_ms: None,
        };
        assert_eq!(
            sqlite.prune_recordings(&everything).await.unwrap(),
            vec![m.id]
        );
        assert!(
            own.mission(m.id)
                .await
                .unwrap()
                .unwrap()
                .recording_pruned_at
                .is_none()
        );
        assert!(
            shared
                .mission(m.id)
                .await
                .unwrap()
                .unwrap()
                .recording_pruned_at
                .is_some()
        );
        let json = shared.mission_json(m.id).await.unwrap().unwrap();
        assert!(
            std::str::from_utf8(&json)
                .unwrap()
                .contains(r#""recording_pruned":true"#)
        );
    }

    /// A write to another mission while a read is under way does not void the read.
    #[tokio::test]
    async fn a_write_to_another_mission_does_not_void_a_read() {
        let (_dir, sqlite) = store().await;
        let (a, b) = (new_mission(0, 1), new_mission(0, 2));
        let s = CachedStore::with_limits(Arc::new(sqlite), Duration::from_secs(3600), 100);
        s.enqueue(None, &[a.clone(), b.clone()], 10).await.unwrap();
        let rec = s.inner.mission(a.id).await.unwrap().unwrap();
        let seen = s.generation.load(Ordering::SeqCst);
        s.cancel(b.id).await.unwrap();
        s.keep(a.id, rec, seen);
        assert!(s.cached(a.id).is_some(), "a's read was voided by b's write");
        assert!(s.cached(b.id).is_none());
    }

    /// Concurrent readers of one expired mission cost one backend read, not one each;
    /// a reader after a write never joins a read from before it.
    #[tokio::test]
    async fn concurrent_misses_share_one_read_but_not_across_a_write() {
        let (_dir, sqlite) = store().await;
        let s = CachedStore::with_limits(Arc::new(sqlite), Duration::ZERO, 100);
        let m = new_mission(0, 1);
        s.enqueue(None, std::slice::from_ref(&m), 10).await.unwrap();
        let before = s.misses();
        let reads = futures::future::join_all((0..64).map(|_| s.mission(m.id))).await;
        assert!(
            reads
                .iter()
                .all(|r| r.as_ref().unwrap().as_ref().unwrap().id == m.id)
        );
        // One read per flight; the join polls in rounds, so a late round may lead its own.
        let reads = s.misses() - before;
        assert!(
            (1..=4).contains(&reads),
            "64 concurrent misses, {reads} reads"
        );
        // A write lands while a read is in flight (here a flight whose answer never
        // comes): a read begun after the write does not join it, and sees the write.
        let (_refresh, answer) = tokio::sync::watch::channel(None);
        let generation = s.generation.load(Ordering::SeqCst);
        s.flights
            .lock()
            .unwrap()
            .insert(m.id, Arc::new(Flight { generation, answer }));
        s.cancel(m.id).await.unwrap();
        let second = tokio::time::timeout(Duration::from_secs(10), s.mission(m.id))
            .await
            .expect("the read after the write waited for the older flight")
            .unwrap()
            .unwrap();
        assert_eq!(second.status, MissionStatus::Cancelled);
        assert!(
            s.flights.lock().unwrap().is_empty(),
            "finished flights are removed"
        );
    }

    /// While one reader refreshes an expired entry, another is answered at once with the
    /// expired record (at most one TTL old) instead of waiting for the database.
    #[tokio::test]
    async fn readers_during_a_refresh_get_the_expired_record_at_once() {
        let (_dir, sqlite) = store().await;
        let ttl = Duration::from_millis(100);
        let s = CachedStore::with_limits(Arc::new(sqlite), ttl, 100);
        let m = new_mission(0, 1);
        s.enqueue(None, std::slice::from_ref(&m), 10).await.unwrap();
        assert!(s.mission(m.id).await.unwrap().is_some());
        tokio::time::sleep(ttl + Duration::from_millis(20)).await;
        // A refresh under way at this generation (its answer never comes in this test).
        let (_refresh, answer) = tokio::sync::watch::channel(None);
        let generation = s.generation.load(Ordering::SeqCst);
        s.flights
            .lock()
            .unwrap()
            .insert(m.id, Arc::new(Flight { generation, answer }));
        let mut follower = Box::pin(s.mission(m.id));
        let got = futures::poll!(&mut follower);
        assert!(
            matches!(&got, std::task::Poll::Ready(Ok(Some(r))) if r.id == m.id),
            "the follower waited"
        );
    }

    /// The answer kept with an entry, if it was serialised.
    fn kept_json(s: &CachedStore, id: Uuid) -> Option<Bytes> {
        s.cached(id)?.json.get()?.clone().ok()
    }

    /// Mission `id`'s answer, which must contain `part`.
    async fn answer_with(s: &CachedStore, id: Uuid, part: &str) -> Bytes {
        let json = s.mission_json(id).await.unwrap().expect("exists");
        let text = std::str::from_utf8(&json).unwrap();
        assert!(text.contains(part), "no {part} in {text}");
        json
    }

    /// An answer is serialised once per kept record, whatever the status, and goes with
    /// it: a write shows in the next answer, with no TTL to wait for.
    #[tokio::test]
    async fn answers_are_kept_with_their_record_and_go_with_it() {
        let (_dir, sqlite) = store().await;
        let s = CachedStore::with_limits(Arc::new(sqlite), Duration::from_secs(3600), 100);
        let m = new_mission(0, 1);
        s.enqueue(None, std::slice::from_ref(&m), 10).await.unwrap();
        let queued = answer_with(&s, m.id, r#""status":"queued""#).await;
        assert_eq!(kept_json(&s, m.id).as_ref(), Some(&queued));
        let misses = s.misses();
        assert_eq!(s.mission_json(m.id).await.unwrap().as_ref(), Some(&queued));
        assert_eq!(s.misses(), misses, "a kept answer was read again");
        let job = s.claim("w").await.unwrap().unwrap();
        assert!(
            kept_json(&s, m.id).is_none(),
            "the claim left the queued answer"
        );
        let running = answer_with(&s, m.id, r#""status":"running""#).await;
        s.report_progress(&job.claim, 7.25).await.unwrap();
        let progressed = answer_with(&s, m.id, r#""sim_time_s":7.25"#).await;
        assert_ne!(running, progressed);
        assert!(s.finish(&job.claim, &completion(m.id)).await.unwrap());
        let done = answer_with(&s, m.id, r#""status":"finished""#).await;
        assert_eq!(kept_json(&s, m.id).as_ref(), Some(&done));
        assert!(s.mission_json(Uuid::now_v7()).await.unwrap().is_none());
    }

    /// With a zero TTL only a finished mission is served from the cache.
    #[tokio::test]
    async fn with_a_zero_ttl_only_finished_answers_are_served_kept() {
        let (_dir, sqlite) = store().await;
        let s = CachedStore::with_limits(Arc::new(sqlite), Duration::ZERO, 100);
        let m = new_mission(0, 1);
        s.enqueue(None, std::slice::from_ref(&m), 10).await.unwrap();
        let job = s.claim("w").await.unwrap().unwrap();
        s.mission_json(m.id).await.unwrap().expect("exists");
        assert!(
            s.cached(m.id).is_none(),
            "a running record outlived a zero TTL"
        );
        assert!(s.finish(&job.claim, &completion(m.id)).await.unwrap());
        let done = s.mission_json(m.id).await.unwrap().expect("exists");
        let misses = s.misses();
        assert_eq!(s.mission_json(m.id).await.unwrap().as_ref(), Some(&done));
        assert_eq!(s.misses(), misses);
    }

    #[tokio::test]
    async fn a_full_cache_starts_over() {
        let (_dir, sqlite) = store().await;
        let s = CachedStore::with_limits(Arc::new(sqlite), Duration::from_secs(3600), 2);
        let ms: Vec<_> = (0..3).map(|i| new_mission(0, i)).collect();
        s.enqueue(None, &ms, 10).await.unwrap();
        for m in &ms {
            s.mission(m.id).await.unwrap();
        }
        let n = s.entries.read().unwrap().map.len();
        assert_eq!(n, 1, "cleared at capacity, then the third inserted");
        assert!(s.cached(ms[2].id).is_some());
    }
}
