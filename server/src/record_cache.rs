//! A read cache of mission records in front of any [`MissionStore`], for
//! `GET /api/missions/{id}` on queued and running missions (finished ones are served from
//! [`crate::cache`] as ready JSON).
//!
//! Clients watching a mission poll it, often many times a second; every poll used to be a
//! SQLite read, a hop to the database thread and back, which at 10,000 requests/s costs
//! more in context switches than the read itself. Here a record read once is kept until
//! something changes it: every write that can change a mission row goes through this
//! wrapper ([`claim`](MissionStore::claim), progress, finish, fail, re-queue, cancel,
//! recovery), and drops the mission's entry once the write returns. A read that raced a
//! write cannot put back what the write replaced: a generation counter, bumped by every
//! drop, must be unchanged between the start of the read and the insert.
//!
//! So in one process the cache is exact. Writes by another process sharing the database
//! (the planned multi-node store) become visible within [`DEFAULT_TTL`], the most an
//! entry is kept. Bounded: when full, every entry is dropped and the cache refills on
//! demand.

use std::collections::HashMap;
use std::sync::Arc;
use std::sync::RwLock;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use futures::future::BoxFuture;
use sim_core::{MissionResult, Scenario};
use uuid::Uuid;

use crate::model::{BatchRecord, MissionFilter, MissionPage, MissionRecord, NewBatch, NewMission};
use crate::store::{
    CancelOutcome, Claim, ClaimedMission, Completion, FramesBlob, MissionStore, ProgressAck,
    ResultFilter, StoreError,
};

/// The longest an entry is kept (bounds staleness from writers in other processes).
pub const DEFAULT_TTL: Duration = Duration::from_millis(250);
/// Entries kept at most.
pub const DEFAULT_CAPACITY: usize = 10_000;

/// `inner` with mission reads cached; see the module docs.
pub struct CachedStore {
    inner: Arc<dyn MissionStore>,
    entries: RwLock<HashMap<Uuid, (Instant, MissionRecord)>>,
    generation: AtomicU64,
    ttl: Duration,
    capacity: usize,
}

impl CachedStore {
    /// Wrap `inner` with the default TTL and capacity.
    pub fn new(inner: Arc<dyn MissionStore>) -> Self {
        Self::with_limits(inner, DEFAULT_TTL, DEFAULT_CAPACITY)
    }

    /// Wrap `inner`, keeping at most `capacity` entries for at most `ttl` each.
    pub fn with_limits(inner: Arc<dyn MissionStore>, ttl: Duration, capacity: usize) -> Self {
        Self {
            inner,
            entries: RwLock::new(HashMap::new()),
            generation: AtomicU64::new(0),
            ttl,
            capacity: capacity.max(1),
        }
    }

    fn forget(&self, id: Uuid) {
        self.generation.fetch_add(1, Ordering::SeqCst);
        self.entries
            .write()
            .unwrap_or_else(|p| p.into_inner())
            .remove(&id);
    }

    /// Run `write` for mission `id`, then drop its entry (whatever the outcome: a failed
    /// write may still have changed the row).
    async fn forgetting<T>(&self, id: Uuid, write: BoxFuture<'_, T>) -> T {
        let out = write.await;
        self.forget(id);
        out
    }

    fn forget_all(&self) {
        self.generation.fetch_add(1, Ordering::SeqCst);
        self.entries
            .write()
            .unwrap_or_else(|p| p.into_inner())
            .clear();
    }

    fn cached(&self, id: Uuid) -> Option<MissionRecord> {
        let entries = self.entries.read().unwrap_or_else(|p| p.into_inner());
        let (at, rec) = entries.get(&id)?;
        (at.elapsed() < self.ttl).then(|| rec.clone())
    }

    async fn read_mission(&self, id: Uuid) -> Result<Option<MissionRecord>, StoreError> {
        if let Some(rec) = self.cached(id) {
            return Ok(Some(rec));
        }
        let generation = self.generation.load(Ordering::SeqCst);
        let rec = self.inner.mission(id).await?;
        if let Some(rec) = &rec {
            self.keep(id, rec, generation);
        }
        Ok(rec)
    }

    /// Keep `rec`, read when the generation was `seen`, unless a write dropped anything
    /// since (it may be older than that write).
    fn keep(&self, id: Uuid, rec: &MissionRecord, seen: u64) {
        let mut entries = self.entries.write().unwrap_or_else(|p| p.into_inner());
        // Checked under the lock that `forget` takes after bumping the generation.
        if self.generation.load(Ordering::SeqCst) == seen {
            if entries.len() >= self.capacity {
                entries.clear();
            }
            entries.insert(id, (Instant::now(), rec.clone()));
        }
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
        self.inner.enqueue(batch, missions, capacity)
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
        Box::pin(self.forgetting(id, self.inner.cancel(id)))
    }

    fn queue_depth(&self) -> BoxFuture<'_, Result<usize, StoreError>> {
        self.inner.queue_depth()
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
    ) -> BoxFuture<'a, Result<Vec<MissionResult>, StoreError>> {
        self.inner.results(filter)
    }

    fn batch(&self, id: Uuid) -> BoxFuture<'_, Result<Option<BatchRecord>, StoreError>> {
        self.inner.batch(id)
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
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::MissionStatus;
    use crate::repo::tests::{completion, new_mission, store};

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
        assert_eq!(done.status, MissionStatus::Succeeded);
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
        s.keep(m.id, &old, seen);
        assert!(s.cached(m.id).is_none(), "the pre-cancel record was kept");
        assert_eq!(status(&s, m.id).await, MissionStatus::Cancelled);
        assert!(s.cached(m.id).is_some(), "an unraced read is kept");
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
        let n = s.entries.read().unwrap().len();
        assert_eq!(n, 1, "cleared at capacity, then the third inserted");
        assert!(s.cached(ms[2].id).is_some());
    }
}
