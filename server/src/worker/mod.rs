//! The worker pool: N workers, each claiming the next queued mission from the store and
//! simulating it on a dedicated OS thread, never on the async executor. Simulation
//! threads run at a lower CPU priority (`--worker-policy`: nice 10 by default, or
//! SCHED_IDLE) so that the API and the live viewers stay responsive while every core
//! simulates.
//!
//! While a mission runs, its simulation thread publishes every newly recorded frame and
//! event to the mission's live channel, paces itself when the request asked for a `pace`,
//! and checks its [`RunControl`] flags between steps. The async half of the worker reports
//! progress to the store every [`PROGRESS_EVERY`] and learns from the answer whether a
//! cancel was requested (so a cancel given to another process's API would reach it too).
//! As soon as a simulation's last step is taken, the worker claims the next mission
//! (while the simulation thread still encodes the replay) and queues it on the same
//! thread; the ended mission goes to a task of its own that awaits its encoded result and
//! stores it while the next mission simulates. So the core never waits on SQLite, nor on
//! the hand-offs between the threads.
//!
//! On shutdown the workers stop claiming; running missions get the configured grace
//! period to finish, then are interrupted and put back in the queue. Determinism makes a
//! re-run from the start give the same result as the interrupted run would have.
//!
//! # A full disk
//! When a result (with its recording), a failure or a re-queue cannot be written because
//! the disk is full or the database's files fail ([`StoreError::DiskFull`],
//! [`StoreError::Io`]), the worker keeps it — the mission stays `running` under its claim
//! — and writes it again with a growing pause ([`storage_backoff`]: 0.5 s doubling to
//! 30 s) until it is stored, whole, recording included: nothing is dropped, and the
//! mission is stored exactly once, the moment space is freed. Meanwhile that worker runs
//! at most one more mission (a worker has at most one end in flight), so the backlog held
//! in memory is bounded by the workers. A worker whose node stops while it waits gives up
//! after one last try; the mission, still `running`, is queued again at the next start
//! (SQLite) or when its lease expires (PostgreSQL) and re-runs to the same result.
//!
//! # Its log
//! Every line about a mission carries `mission_id` (and `batch_id` when it has one): the
//! `mission` span around its run and its store. `mission claimed` (with `worker` and
//! `node`), then `mission finished` (`outcome`), `mission cancelled`, `mission failed`
//! (`error`) or `mission re-queued`.
//!
//! # Layout
//! - this file: the pool, each worker's async loop (claim, progress, store, pipelining).
//! - `sim_thread.rs`: the simulation thread a worker keeps, and the blocking step loop.

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use sim_core::{Outcome, Scenario};
use tokio::sync::{Notify, watch};
use tokio::task::JoinHandle;
use tracing::Instrument;
use uuid::Uuid;

use crate::AppState;
use crate::domain::model::{MissionStatus, MissionView};
use crate::store::frames;
use crate::store::{ClaimedMission, Completion, StoreError};

mod sim_thread;

use sim_thread::{PendingEnd, SimEnd, SimThread, SimThreadError, simulate};

/// How often a running mission's progress is written to the store.
pub const PROGRESS_EVERY: Duration = Duration::from_millis(300);
/// How often an idle worker looks at the queue even without a wake-up (missions enqueued
/// by another process sharing the database).
pub const IDLE_POLL: Duration = Duration::from_millis(1000);

/// Flags between the API, the async worker and the simulation thread of one mission.
#[derive(Debug, Default)]
pub struct RunControl {
    cancel: AtomicBool,
    interrupt: AtomicBool,
    sim_time_bits: AtomicU64,
}

impl RunControl {
    /// Ask the mission to stop and finish as `cancelled` (its partial result is kept).
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Stop without storing anything (shutdown re-queue, or a lost claim).
    pub fn interrupt(&self) {
        self.interrupt.store(true, Ordering::Relaxed);
    }

    fn sim_time_s(&self) -> f64 {
        f64::from_bits(self.sim_time_bits.load(Ordering::Relaxed))
    }
}

/// The workers' shared state: wake-ups and the controls of running missions.
#[derive(Default)]
pub struct WorkerPool {
    controls: Mutex<HashMap<Uuid, Arc<RunControl>>>,
    wake: Notify,
}

impl WorkerPool {
    /// New missions are queued: wake idle workers.
    pub fn wake(&self) {
        self.wake.notify_waiters();
    }

    /// Cancel a mission running in this process; `false` if it does not run here.
    pub fn signal_cancel(&self, id: Uuid) -> bool {
        let map = self.controls.lock().unwrap_or_else(|p| p.into_inner());
        match map.get(&id) {
            Some(c) => {
                c.cancel();
                true
            }
            None => false,
        }
    }

    /// Missions running in this process.
    pub fn running(&self) -> usize {
        self.controls
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .len()
    }
}

/// Start `n` workers; they run until `stop` turns true.
pub fn spawn_workers(
    state: &AppState,
    n: usize,
    stop: watch::Receiver<bool>,
) -> Vec<JoinHandle<()>> {
    state.metrics.workers.set(n as i64);
    (0..n)
        .map(|i| {
            let state = state.clone();
            let stop = stop.clone();
            tokio::spawn(async move { worker_loop(state, i, stop).await })
        })
        .collect()
}

/// Wake the idle workers whenever the store says another process queued missions
/// ([`crate::store::MissionStore::queue_signal`]); `None` when it never does.
pub fn relay_queue_signal(state: &AppState) -> Option<JoinHandle<()>> {
    let signal = state.store.queue_signal()?;
    let state = state.clone();
    Some(tokio::spawn(async move {
        loop {
            signal.notified().await;
            state.workers.wake();
        }
    }))
}

async fn worker_loop(state: AppState, index: usize, mut stop: watch::Receiver<bool>) {
    let name = format!("pid{}-w{index}", std::process::id());
    // Pipelining (why the loop is shaped this way): the previous mission's result is
    // stored by a task of its own while the next one simulates. Storing and claiming
    // wait on SQLite, and a worker that did them in turn with simulating left its core
    // idle for a share of every short mission that showed in the throughput benchmark
    // (`docs/benchmarks.md`). The claim is made as soon as the last step is taken, while
    // the simulation thread still encodes the replay, and the ended mission is handed to
    // its store task only after that claim, so the two writes never wait for each
    // other's lock (SQLite's busy handler sleeps rather than spins).
    let mut storing: Option<JoinHandle<()>> = None;
    let mut ended: Option<Ended> = None;
    // Started with the first mission, kept for the next ones.
    let mut sim_thread: Option<SimThread> = None;
    loop {
        if *stop.borrow() {
            break;
        }
        // Register for wake-ups before looking at the queue, so none is missed.
        let notified = state.workers.wake.notified();
        tokio::pin!(notified);
        notified.as_mut().enable();
        let claimed = state.store.claim(&name).await;
        if let Some(end) = ended.take() {
            // At most one store in flight per worker (the last one is long done: it had
            // a whole simulation's time).
            settle_previous(&mut storing).await;
            let state = state.clone();
            let span = mission_span(&end.job);
            storing = Some(tokio::spawn(
                async move { settle(&state, end).await }.instrument(span),
            ));
        }
        match claimed {
            Ok(Some(job)) => {
                let span = mission_span(&job);
                ended = run_job(&state, &name, &mut sim_thread, job, stop.clone())
                    .instrument(span)
                    .await;
            }
            Ok(None) => {
                settle_previous(&mut storing).await;
                tokio::select! {
                    _ = &mut notified => {}
                    _ = tokio::time::sleep(IDLE_POLL) => {}
                    _ = stop.changed() => {}
                }
            }
            Err(e) => {
                tracing::warn!(worker = %name, error = %e, "claiming a mission failed; retrying");
                tokio::select! {
                    _ = tokio::time::sleep(IDLE_POLL) => {}
                    _ = stop.changed() => {}
                }
            }
        }
    }
    settle_previous(&mut storing).await;
    if let Some(end) = ended.take() {
        let span = mission_span(&end.job);
        settle(&state, end).instrument(span).await;
    }
    tracing::debug!(worker = %name, "worker stopped");
}

async fn settle_previous(storing: &mut Option<JoinHandle<()>>) {
    if let Some(task) = storing.take()
        && let Err(e) = task.await
    {
        tracing::error!(error = %e, "storing a mission's end failed to complete");
    }
}

/// The pause before the `n`th retry (from 1) of a write that failed for a full disk or
/// an I/O error: 0.5 s doubling, at most 30 s.
pub fn storage_backoff(n: u32) -> Duration {
    Duration::from_millis(500u64.saturating_mul(1 << n.saturating_sub(1).min(6)))
        .min(Duration::from_secs(30))
}

/// Write until stored: on a busy database a few more times (the busy timeout already
/// waited); on a full disk or an I/O error until it is stored, pausing
/// [`storage_backoff`] between tries, or until the node stops (then after one last try
/// the error is returned). See the module docs.
async fn with_retry<T, F, Fut>(state: &AppState, what: &str, mut f: F) -> Result<T, StoreError>
where
    F: FnMut() -> Fut,
    Fut: std::future::Future<Output = Result<T, StoreError>>,
{
    let mut busy = 0;
    let mut storage = 0;
    let health = state.store.storage_health();
    let mut _held = None;
    let mut stop = state.shutdown.clone();
    let mut stopping = *stop.borrow();
    loop {
        match f().await {
            Err(StoreError::Busy(e)) if busy < 5 => {
                busy += 1;
                tracing::warn!(error = %e, attempt = busy, "{what}: database busy, retrying");
                tokio::time::sleep(Duration::from_millis(100 * busy)).await;
            }
            Err(e @ (StoreError::DiskFull(_) | StoreError::Io(_))) if !stopping => {
                storage += 1;
                let pause = storage_backoff(storage);
                if storage == 1 {
                    _held = health.as_deref().map(|h| h.hold());
                    tracing::warn!(error = %e, "{what} failed; kept, and written again until it is stored");
                } else {
                    tracing::debug!(error = %e, attempt = storage, "{what}: still failing");
                }
                tokio::select! {
                    _ = tokio::time::sleep(pause) => {}
                    changed = stop.changed() => stopping = changed.is_err() || *stop.borrow(),
                }
            }
            Ok(v) => {
                if storage > 0 {
                    tracing::info!(attempts = storage + 1, "{what}: stored once space was back");
                }
                return Ok(v);
            }
            other => return other,
        }
    }
}

/// The span of one mission's run and store: every line in it carries `mission_id` and,
/// in a batch, `batch_id`.
fn mission_span(job: &ClaimedMission) -> tracing::Span {
    match job.batch_id {
        Some(batch) => {
            tracing::info_span!("mission", mission_id = %job.claim.id, batch_id = %batch)
        }
        None => tracing::info_span!("mission", mission_id = %job.claim.id),
    }
}

/// This machine's name, for the `node` of `mission claimed`.
fn node_name() -> &'static str {
    static NAME: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    NAME.get_or_init(crate::store::postgres::host_name)
}

async fn resolve_scenario(state: &AppState, job: &ClaimedMission) -> Result<Scenario, String> {
    if let Some(s) = &job.scenario_spec {
        return Ok(s.clone());
    }
    let (id, name) = (job.claim.id, &job.spec.scenario);
    match crate::app::scenarios::of_mission(state.store.as_ref(), id, name, false).await {
        Ok(Some(s)) => Ok(s),
        Ok(None) => Err(format!("scenario '{}' no longer exists", job.spec.scenario)),
        Err(e) => Err(format!("looking up scenario '{}': {e}", job.spec.scenario)),
    }
}

/// A simulation that has taken its last step, to be stored once its end is encoded.
struct Ended {
    job: ClaimedMission,
    end: PendingEnd,
}

/// Simulate a claimed mission until its last step is taken (the simulation thread then
/// encodes the result while the caller claims the next one); `None` when it failed before
/// simulating (the failure is already stored).
async fn run_job(
    state: &AppState,
    worker: &str,
    sim_thread: &mut Option<SimThread>,
    job: ClaimedMission,
    mut stop: watch::Receiver<bool>,
) -> Option<Ended> {
    let id = job.claim.id;
    let claim = job.claim.clone();
    tracing::info!(
        worker,
        node = %node_name(),
        attempt = job.attempt,
        scenario = %job.spec.scenario,
        team = %job.spec.team,
        "mission claimed"
    );
    let scenario = match resolve_scenario(state, &job).await {
        Ok(s) => s,
        Err(msg) => {
            finish_failed(state, &job, &msg).await;
            return None;
        }
    };
    let control = Arc::new(RunControl::default());
    state
        .workers
        .controls
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .insert(id, control.clone());
    let channel = state.hub.open_run(id);
    state.metrics.running.inc();

    let (sim_control, sim_channel, spec) = (control.clone(), channel.clone(), job.spec.clone());
    // Dropped by the simulation thread after the last step (or when the task is dropped
    // unrun, or unwinds).
    let (stepped_tx, stepped_rx) = tokio::sync::oneshot::channel::<()>();
    let task = move |encoder: &mut frames::Encoder| {
        simulate(
            id,
            &scenario,
            &spec,
            &sim_control,
            &sim_channel,
            stepped_tx,
            encoder,
        )
    };
    let end = match sim_thread {
        Some(thread) => thread.start(task),
        None => match SimThread::spawn(
            format!("sim-{worker}"),
            state.config.worker_policy,
            state.config.worker_nice,
        ) {
            Ok(thread) => sim_thread.insert(thread).start(task),
            Err(e) => {
                tracing::error!(worker, error = %e, "could not start a simulation thread");
                PendingEnd::failed(SimThreadError::Spawn(e.to_string()))
            }
        },
    };
    tokio::pin!(stepped_rx);
    let grace = Duration::from_secs_f64(state.config.shutdown_grace_s);
    let mut grace_deadline: Option<tokio::time::Instant> = None;
    let mut progress_failing = false;
    // First report after one period (a report at 0 s says nothing; short missions end
    // before any).
    let mut tick =
        tokio::time::interval_at(tokio::time::Instant::now() + PROGRESS_EVERY, PROGRESS_EVERY);
    tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
    loop {
        let deadline = grace_deadline;
        tokio::select! {
            _ = &mut stepped_rx => break,
            _ = tick.tick() => {
                match state.store.report_progress(&claim, control.sim_time_s()).await {
                    Ok(ack) => {
                        if ack.cancel_requested { control.cancel(); }
                        if !ack.owned { control.interrupt(); }
                    }
                    Err(e) if !progress_failing => {
                        progress_failing = true;
                        tracing::warn!(error = %e, "progress report failed (retried every report; logged once)");
                    }
                    Err(_) => {}
                }
            }
            _ = stop.changed(), if deadline.is_none() => {
                grace_deadline = Some(tokio::time::Instant::now() + grace);
            }
            _ = async { tokio::time::sleep_until(deadline.unwrap()).await }, if deadline.is_some() => {
                tracing::info!("shutdown grace over: interrupting to re-queue");
                control.interrupt();
                grace_deadline = Some(tokio::time::Instant::now() + Duration::from_secs(3600));
            }
        }
    }

    state
        .workers
        .controls
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .remove(&id);
    channel.set_running(false);
    state.metrics.running.dec();
    Some(Ended { job, end })
}

/// Store how a simulation ended and tell the viewers.
async fn settle(state: &AppState, Ended { job, end }: Ended) {
    let (id, claim) = (job.claim.id, &job.claim);
    match end.wait().await {
        Ok(SimEnd::Finished { result, frames }) => {
            let status = if result.outcome == Outcome::Cancelled {
                MissionStatus::Cancelled
            } else {
                MissionStatus::Finished
            };
            let done = Completion {
                status,
                // The server records which simulation code produced it.
                result: crate::domain::model::RunResult::of_this_build(*result),
                frames,
            };
            match with_retry(state, "storing the result", || {
                state.store.finish(claim, &done)
            })
            .await
            {
                Ok(true) => {
                    let r = &done.result;
                    let outcome = serde_json::to_value(r.outcome)
                        .ok()
                        .and_then(|v| v.as_str().map(str::to_owned))
                        .unwrap_or_default();
                    state.metrics.finished.with_label_values(&[&outcome]).inc();
                    state.metrics.wall_seconds.observe(r.wall_time_s);
                    state.metrics.sim_seconds.observe(r.sim_time_s);
                    if r.real_time_factor.is_finite() {
                        state.metrics.real_time_factor.observe(r.real_time_factor);
                    }
                    if done.status == MissionStatus::Cancelled {
                        tracing::info!(sim_s = r.sim_time_s, "mission cancelled");
                    } else {
                        tracing::info!(outcome = %outcome, sim_s = r.sim_time_s, wall_s = r.wall_time_s, "mission finished");
                    }
                    publish_final(state, id).await;
                    grow_adaptive_batch(state, id).await;
                    prune_recordings(state).await;
                }
                Ok(false) => {
                    tracing::warn!("claim lost before the result was stored; result dropped");
                    state.hub.close(id);
                }
                Err(e) => {
                    tracing::error!(error = %e, "storing the result failed; re-queueing");
                    requeue_or_leave(state, claim).await;
                    state.hub.close(id);
                }
            }
        }
        Ok(SimEnd::Interrupted) => {
            requeue_or_leave(state, claim).await;
            state.hub.close(id);
        }
        Ok(SimEnd::Failed(msg)) => finish_failed(state, &job, &msg).await,
        Err(SimThreadError::Spawn(e)) => {
            let msg = format!("could not start a simulation thread: {e}");
            finish_failed(state, &job, &msg).await;
        }
        Err(SimThreadError::Panicked) => {
            let msg = "the simulation panicked (a bug: please report it with the request)";
            tracing::error!("simulation thread panicked");
            finish_failed(state, &job, msg).await;
        }
    }
}

/// Put an interrupted (or unstorable) mission back in the queue, retried as any store
/// write; when that fails too it stays `running` and is queued again at the next start
/// (SQLite) or when its lease expires (PostgreSQL).
async fn requeue_or_leave(state: &AppState, claim: &crate::store::Claim) {
    match with_retry(state, "re-queueing", || state.store.requeue(claim)).await {
        Ok(true) => tracing::info!("mission re-queued"),
        Ok(false) => tracing::info!("interrupted mission no longer ours"),
        Err(e) => tracing::error!(
            error = %e,
            "re-queue failed; the mission is queued again at the next start (SQLite) or when its lease expires (PostgreSQL)"
        ),
    }
}

async fn finish_failed(state: &AppState, job: &ClaimedMission, msg: &str) {
    let id = job.claim.id;
    match with_retry(state, "storing the failure", || {
        state.store.fail(&job.claim, msg)
    })
    .await
    {
        Ok(true) => {
            tracing::warn!(error = %msg, "mission failed");
            state.metrics.finished.with_label_values(&["failed"]).inc();
            publish_final(state, id).await;
        }
        Ok(false) => {
            tracing::warn!(error = %msg, "mission failed after its claim was lost; not stored");
            state.hub.close(id);
        }
        Err(e) => {
            tracing::error!(error = %e, reason = %msg, "storing the failure failed");
            requeue_or_leave(state, &job.claim).await;
            state.hub.close(id);
        }
    }
}

/// After mission `id` ended: if its batch runs until a precision is reached, add seeds
/// when due (see [`crate::app::control`]). A failure is logged; the batch can be
/// extended by hand.
async fn grow_adaptive_batch(state: &AppState, id: Uuid) {
    let Ok(Some(m)) = state.store.mission(id).await else {
        return;
    };
    let Some(batch) = m.batch_id else { return };
    match crate::app::control::after_mission(
        state.store.as_ref(),
        &state.adaptive,
        batch,
        state.config.queue_capacity,
        state.config.recording_budget(),
    )
    .await
    {
        Ok(0) => {}
        Ok(n) => {
            tracing::info!(%batch, queued = n, "precision not reached yet: seeds added");
            state.metrics.accepted.inc_by(n as u64);
            state.workers.wake();
        }
        Err(e) => tracing::warn!(%batch, error = %e, "adding seeds to an adaptive batch failed"),
    }
}

/// After a recording was stored: apply the retention policy (the oldest recordings beyond
/// `--max-recordings-bytes` or `--max-recording-age-s` go, with their cached MCAP files
/// on this node). A failure is logged; the next stored mission tries again.
async fn prune_recordings(state: &AppState) {
    let policy = state.config.retention_policy();
    if policy.keeps_everything() {
        return;
    }
    match state.store.prune_recordings(&policy).await {
        Ok(pruned) if pruned.is_empty() => {}
        Ok(pruned) => {
            state.metrics.recordings_pruned.inc_by(pruned.len() as u64);
            let files = crate::recording::files::RecordingFiles::for_db(
                &state.config.db.derived_files_base(),
            );
            for id in &pruned {
                let _ = tokio::fs::remove_file(files.path(*id)).await;
            }
            tracing::info!(
                pruned = pruned.len(),
                "recordings pruned by the retention policy"
            );
        }
        Err(e) => {
            tracing::warn!(error = %e, "pruning recordings failed; retried after the next mission")
        }
    }
}

/// Send the stored final state to the viewers and drop the channel.
pub async fn publish_final(state: &AppState, id: Uuid) {
    match state.store.mission(id).await {
        Ok(Some(rec)) => {
            state.hub.finish_mission(id, &MissionView::from(rec));
        }
        _ => state.hub.close(id),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn storage_backoff_grows_from_half_a_second_to_30_s() {
        assert_eq!(storage_backoff(1), Duration::from_millis(500));
        assert_eq!(storage_backoff(2), Duration::from_secs(1));
        assert_eq!(storage_backoff(6), Duration::from_secs(16));
        assert_eq!(storage_backoff(7), Duration::from_secs(30));
        assert_eq!(storage_backoff(1000), Duration::from_secs(30));
    }

    #[test]
    fn a_new_control_neither_cancels_nor_interrupts() {
        let c = RunControl::default();
        assert!(!c.cancel.load(Ordering::Relaxed) && !c.interrupt.load(Ordering::Relaxed));
        assert_eq!(c.sim_time_s(), 0.0);
    }
}
