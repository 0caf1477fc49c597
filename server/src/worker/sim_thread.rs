//! A worker's simulation thread: where a mission is stepped, off the async executor.
//!
//! One long-lived OS thread per worker runs that worker's missions one after the other,
//! at the `--worker-policy` priority, with one replay [`frames::Encoder`] for all of them
//! (each mission's frames are encoded in chunks as they are recorded).
//! The thread is kept rather than spawned per mission because a fresh thread starts with
//! a cold allocator arena and cold caches, which measurably slowed short missions (see
//! `docs/benchmarks.md`).

use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use sim_core::{Mission, MissionResult, Scenario};
use uuid::Uuid;

use super::RunControl;
use crate::config::WorkerPolicy;
use crate::domain::model::MissionSpec;
use crate::live::LiveChannel;
use crate::store::FramesBlob;
use crate::store::frames;

/// How a simulation on its thread ended.
pub(super) enum SimEnd {
    Finished {
        result: Box<MissionResult>,
        frames: FramesBlob,
    },
    Interrupted,
    Failed(String),
}

/// Why a simulation thread gave no answer.
pub(super) enum SimThreadError {
    /// The OS refused a new thread: why.
    Spawn(String),
    /// The simulation panicked (caught on its thread, which carries on).
    Panicked,
}

/// A job for a simulation thread, given the thread's replay encoder.
type SimTask = Box<dyn FnOnce(&mut frames::Encoder) + Send>;

/// A worker's simulation thread (see the module docs).
pub(super) struct SimThread {
    tx: std::sync::mpsc::Sender<SimTask>,
}

impl SimThread {
    pub(super) fn spawn(name: String, policy: WorkerPolicy, nice: i32) -> std::io::Result<Self> {
        let (tx, rx) = std::sync::mpsc::channel::<SimTask>();
        let mut encoder = frames::Encoder::new()?;
        std::thread::Builder::new().name(name).spawn(move || {
            lower_priority(policy, nice);
            // Ends when the worker drops its sender.
            while let Ok(task) = rx.recv() {
                task(&mut encoder);
            }
        })?;
        Ok(Self { tx })
    }

    /// Queue `f` on this thread (after what it is running now); its answer comes through
    /// the returned [`PendingEnd`]. A panic in `f` is caught here and reported as
    /// [`SimThreadError::Panicked`]; the thread stays usable.
    pub(super) fn start<F>(&self, f: F) -> PendingEnd
    where
        F: FnOnce(&mut frames::Encoder) -> SimEnd + Send + 'static,
    {
        let (tx, rx) = tokio::sync::oneshot::channel();
        let task: SimTask = Box::new(move |encoder: &mut frames::Encoder| {
            // Nothing outlives the task but its answer and the encoder (whose buffers
            // every encoding clears first), so unwinding cannot leave state half-updated
            // for anyone else.
            let run = || f(encoder);
            if let Ok(end) = std::panic::catch_unwind(std::panic::AssertUnwindSafe(run)) {
                let _ = tx.send(end);
            }
        });
        if self.tx.send(task).is_err() {
            return PendingEnd::failed(SimThreadError::Panicked);
        }
        PendingEnd(Ok(rx))
    }
}

/// A simulation's end on its way from the simulation thread.
pub(super) struct PendingEnd(Result<tokio::sync::oneshot::Receiver<SimEnd>, SimThreadError>);

impl PendingEnd {
    pub(super) fn failed(e: SimThreadError) -> Self {
        Self(Err(e))
    }

    pub(super) async fn wait(self) -> Result<SimEnd, SimThreadError> {
        match self.0 {
            Ok(rx) => rx.await.map_err(|_| SimThreadError::Panicked),
            Err(e) => Err(e),
        }
    }
}

/// Lower the calling thread's CPU priority (Linux threads have their own; lowering needs
/// no privilege). A simulation thread holds a lock only for the microseconds of
/// publishing a frame, and no API request waits on it (a joining viewer's snapshot
/// does), so the lowest priority cannot stall the service.
fn lower_priority(policy: WorkerPolicy, nice: i32) {
    #[cfg(target_os = "linux")]
    match policy {
        WorkerPolicy::Idle => {
            let param = libc::sched_param { sched_priority: 0 };
            // SAFETY: sched_setscheduler reads `param` only; pid 0 is this thread.
            let rc = unsafe { libc::sched_setscheduler(0, libc::SCHED_IDLE, &param) };
            if rc != 0 {
                tracing::warn!("could not give the simulation thread the idle policy");
            }
        }
        WorkerPolicy::Nice if nice > 0 => {
            // SAFETY: setpriority only reads its integer arguments; `who = 0` is this thread.
            let rc = unsafe { libc::setpriority(libc::PRIO_PROCESS, 0, nice) };
            if rc != 0 {
                tracing::warn!(nice, "could not lower the simulation thread's priority");
            }
        }
        WorkerPolicy::Nice => {}
    }
    #[cfg(not(target_os = "linux"))]
    let _ = (policy, nice);
}

/// This thread's scheduling policy and nice value (Linux), for tests.
#[cfg(all(test, target_os = "linux"))]
fn current_priority() -> (i32, i32) {
    // SAFETY: plain queries about the calling thread.
    unsafe {
        (
            libc::sched_getscheduler(0),
            libc::getpriority(libc::PRIO_PROCESS, 0),
        )
    }
}

/// The blocking half: step the mission, publish, pace, obey the flags.
pub(super) fn simulate(
    id: Uuid,
    scenario: &Scenario,
    spec: &MissionSpec,
    control: &RunControl,
    channel: &LiveChannel,
    stepped: tokio::sync::oneshot::Sender<()>,
    encoder: &mut frames::Encoder,
) -> SimEnd {
    let started = Instant::now();
    let mut mission = match Mission::new(scenario, &spec.options()) {
        Ok(m) => m,
        Err(e) => return SimEnd::Failed(e.to_string()),
    };
    // Frames are encoded as they are recorded, a chunk at a time: the mission holds at
    // most one chunk of them, the encoder their compressed bytes.
    let mut recording = match encoder.chunked(id, spec.frame_rate_hz) {
        Ok(r) => r,
        Err(e) => return SimEnd::Failed(format!("encoding frames: {e}")),
    };
    let (mut frames_sent, mut events_sent) = (0usize, 0usize);
    loop {
        if control.interrupt.load(Ordering::Relaxed) {
            return SimEnd::Interrupted;
        }
        if control.cancel.load(Ordering::Relaxed) {
            mission.cancel();
        }
        let going = mission.step();
        let frames = mission.frames();
        for f in &frames[frames_sent..] {
            channel.frame(f);
        }
        frames_sent = frames.len();
        if frames_sent >= frames::CHUNK_FRAMES {
            if let Err(e) = recording.push_frames(&mission.take_frames()) {
                return SimEnd::Failed(format!("encoding frames: {e}"));
            }
            frames_sent = 0;
        }
        let events = mission.events();
        for e in &events[events_sent..] {
            channel.event(e);
        }
        events_sent = events.len();
        let t = mission.time_s();
        control.sim_time_bits.store(t.to_bits(), Ordering::Relaxed);
        if !going {
            break;
        }
        if let Some(pace) = spec.pace {
            // Keep simulated time at wall time × pace: sleep when ahead by more than 2 ms,
            // in slices of at most 50 ms so that flags are still seen promptly.
            let ahead = t / pace - started.elapsed().as_secs_f64();
            if ahead > 0.002 {
                std::thread::sleep(Duration::from_secs_f64(ahead.min(0.05)));
            }
        }
    }
    let mut result = mission.result();
    result.set_wall_time(started.elapsed().as_secs_f64());
    // The worker claims the next mission while this thread encodes.
    drop(stepped);
    let encoded = recording
        .push_frames(mission.frames())
        .and_then(|()| recording.finish(mission.events()));
    match encoded {
        Ok(frames) => SimEnd::Finished {
            result: Box::new(result),
            frames,
        },
        Err(e) => SimEnd::Failed(format!("encoding frames: {e}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What the flags do to a running simulation: `cancel` ends it `cancelled` at once with
    /// its partial result, `interrupt` ends it with nothing to store, and without either it
    /// runs to its end, reporting its simulated time as it goes.
    #[test]
    fn the_flags_stop_a_running_simulation() {
        let s = sim_core::scenario::builtin("scenario-1").unwrap();
        let common = crate::domain::model::CommonOptions::parse(
            crate::domain::model::OptionsRequest {
                noise: Some(false),
                time_limit_s: Some(2.0),
                ..Default::default()
            },
            10.0,
        )
        .unwrap();
        let spec = MissionSpec::new(
            "scenario-1".into(),
            sim_core::Team::UAV_UGV,
            1,
            &common,
            None,
        );
        let hub = crate::live::LiveHub::default();
        let run = |control: &RunControl| {
            let (tx, _rx) = tokio::sync::oneshot::channel();
            let mut encoder = frames::Encoder::new().unwrap();
            let id = Uuid::now_v7();
            simulate(id, &s, &spec, control, &hub.channel(id), tx, &mut encoder)
        };
        let whole = RunControl::default();
        match run(&whole) {
            SimEnd::Finished { result, .. } => {
                assert_eq!(result.outcome, sim_core::Outcome::Timeout);
                assert!((whole.sim_time_s() - result.sim_time_s).abs() < 1e-12);
                assert!(
                    (result.sim_time_s - 2.0).abs() < 0.01,
                    "{}",
                    result.sim_time_s
                );
            }
            _ => panic!("a plain run finishes"),
        }
        let cancelled = RunControl::default();
        cancelled.cancel();
        match run(&cancelled) {
            SimEnd::Finished { result, .. } => {
                assert_eq!(result.outcome, sim_core::Outcome::Cancelled);
                assert!(
                    result.sim_time_s < 0.1,
                    "stopped at once: {}",
                    result.sim_time_s
                );
            }
            _ => panic!("a cancelled run finishes as cancelled"),
        }
        let interrupted = RunControl::default();
        interrupted.interrupt();
        assert!(matches!(run(&interrupted), SimEnd::Interrupted));
    }

    #[tokio::test]
    async fn a_panicking_simulation_is_reported_not_propagated() {
        let thread = SimThread::spawn("sim-test".into(), WorkerPolicy::Nice, 10).unwrap();
        let r = thread.start(|_| panic!("simulated bug")).wait().await;
        assert!(matches!(r, Err(SimThreadError::Panicked)));
        // The same thread runs the next simulation.
        let r = thread.start(|_| SimEnd::Interrupted).wait().await;
        assert!(matches!(r, Ok(SimEnd::Interrupted)));
    }

    #[cfg(target_os = "linux")]
    #[tokio::test]
    async fn simulation_threads_get_the_configured_priority() {
        async fn priority_of(policy: WorkerPolicy, nice: i32) -> (i32, i32) {
            let thread = SimThread::spawn("sim-priority".into(), policy, nice).unwrap();
            let (tx, rx) = std::sync::mpsc::channel();
            let _ = thread
                .start(move |_| {
                    tx.send(current_priority()).unwrap();
                    SimEnd::Interrupted
                })
                .wait()
                .await;
            rx.recv().unwrap()
        }
        assert_eq!(
            priority_of(WorkerPolicy::Idle, 10).await.0,
            libc::SCHED_IDLE
        );
        assert_eq!(
            priority_of(WorkerPolicy::Nice, 7).await,
            (libc::SCHED_OTHER, 7)
        );
    }
}
