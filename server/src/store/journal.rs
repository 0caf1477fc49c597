//! The queue's own log lines: each mission accepted (one line per mission, with its
//! `mission_id` and `batch_id`), and cancels that end missions without a worker (a queued
//! mission cancelled, a batch cancelled). Written by [`super::cache::CachedStore`], the
//! wrapper every write goes through, once the write is stored; the worker logs the rest
//! of a mission's life (claimed, finished, failed, cancelled while running, re-queued).

use uuid::Uuid;

use crate::domain::model::{NewBatch, NewMission};
use crate::store::{BatchCancel, CancelOutcome};

/// `missions` (and `batch`, when new) were stored as queued.
pub fn accepted(batch: Option<&NewBatch>, missions: &[NewMission]) {
    if let Some(b) = batch {
        tracing::info!(batch_id = %b.id, missions = missions.len(), "batch accepted");
    }
    for m in missions {
        match m.batch_id {
            Some(batch) => tracing::info!(
                mission_id = %m.id,
                batch_id = %batch,
                scenario = %m.spec.scenario,
                team = %m.spec.team,
                seed = m.spec.seed,
                "mission accepted"
            ),
            None => tracing::info!(
                mission_id = %m.id,
                scenario = %m.spec.scenario,
                team = %m.spec.team,
                seed = m.spec.seed,
                "mission accepted"
            ),
        }
    }
}

/// A cancel of mission `id` was stored.
pub fn cancel(id: Uuid, outcome: &CancelOutcome) {
    match outcome {
        CancelOutcome::Cancelled(_) => {
            tracing::info!(mission_id = %id, "mission cancelled (queued)")
        }
        CancelOutcome::Requested => {
            tracing::info!(mission_id = %id, "mission cancel requested (running)")
        }
        CancelOutcome::Finished(_) | CancelOutcome::NotFound => {}
    }
}

/// A cancel of batch `id` was stored.
pub fn batch_cancel(id: Uuid, done: &BatchCancel) {
    tracing::info!(
        batch_id = %id,
        cancelled = done.cancelled,
        stopping = done.stopping,
        "batch cancelled: its queued missions cancelled, its running ones asked to stop"
    );
}
