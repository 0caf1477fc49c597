//! Batch control, for batches, sweeps and reports alike: cancel, retry, extend, annotate, and the
//! automatic extension of a batch run `until_ci_half_width`.
//!
//! - **Cancel**: queued missions are cancelled at once; running ones are asked to stop
//!   and end `cancelled` at their next progress report (as a single mission's cancel).
//! - **Retry**: every failed or cancelled mission that no retry replaces yet is queued
//!   again as a *new* mission (a new id, `retry_of` naming the attempt it replaces); the
//!   old attempt stays in the history, and counts and statistics read only the missions
//!   that no retry replaces. Retrying twice retries only what failed since.
//! - **Extend**: more seeds (`count` after the largest so far, or explicit `seeds` not
//!   yet run), run at every scenario × team (every point × team of a sweep).
//!
//! Retry and extend are planned on what was read and stored only if the batch has not
//! changed meanwhile (its mission count), so two racing requests cannot queue the same
//! missions twice: the loser gets 409 and may simply send its request again.
//!
//! # Until a precision is reached
//! A batch or sweep with `until_ci_half_width` and `max_count` is extended, whenever all
//! its missions have ended, by as many seeds as it started with (never beyond
//! `max_count` seeds), until the widest RMST-ratio CI half-width over its groups (its
//! points) is at most the target. The node whose worker ended the last mission does it.
//!
//! This module holds the requests and the pure checks; what reads and writes the store
//! (finding the batch, planning a retry or an extension, growing an adaptive batch) is
//! `app::control`.

use serde::{Deserialize, Serialize};

use crate::domain::comparisons;
use crate::domain::error::DomainError;
use crate::domain::model::{
    BatchRecord, BatchSpec, MAX_BATCH_MISSIONS, NewBatch, StoredSpec, now_ms,
};
use crate::domain::plan::{annotations_of, seeds_of};
use crate::domain::sweeps::MAX_SWEEP_MISSIONS;

/// `POST /api/batches/{id}/extend` body.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExtendRequest {
    /// Explicit new seeds.
    pub seeds: Option<Vec<u64>>,
    /// Or this many seeds after the largest so far.
    pub count: Option<u64>,
}

/// `PATCH /api/batches/{id}` body: what is given is replaced (`null` is not a value).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnnotateRequest {
    /// New tags (all of them).
    #[serde(default, deserialize_with = "present")]
    pub tags: Option<Vec<String>>,
    /// New note.
    #[serde(default, deserialize_with = "present")]
    pub note: Option<String>,
}

/// A field that, when present, must hold a value (`null` is refused, naming the field).
fn present<'de, D, T>(d: D) -> Result<Option<T>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: Deserialize<'de>,
{
    T::deserialize(d).map(Some)
}

/// What a retry or extend queued.
#[derive(Debug, Clone, Serialize)]
pub struct Queued {
    /// Missions queued.
    pub queued: usize,
    /// Seeds added (extend; empty for a retry).
    pub seeds: Vec<u64>,
}

/// The batch row of missions added to `batch`, with its request now `request`.
pub fn extending(batch: &BatchRecord, request: StoredSpec) -> NewBatch {
    NewBatch {
        id: batch.id,
        request,
        created_at: now_ms(),
        tags: batch.tags.clone(),
        note: batch.note.clone(),
        extends: Some(batch.mission_count),
    }
}

/// Missions each seed runs, and the most a batch of this kind may hold.
fn shape(request: &StoredSpec) -> (usize, usize, &'static str) {
    match request {
        StoredSpec::Batch(b) => (
            b.scenarios.len() * b.teams.len(),
            MAX_BATCH_MISSIONS,
            "scenario-team pairs",
        ),
        StoredSpec::Sweep(s) => (
            s.point_count() * s.teams.len(),
            MAX_SWEEP_MISSIONS,
            "point-team pairs",
        ),
        StoredSpec::Report(r) => (r.per_seed(), MAX_SWEEP_MISSIONS, "layout-composition pairs"),
    }
}

/// The seeds an extension of `batch` (`POST …/extend`) adds, checked against what the
/// batch holds (a conflict with its state is [`DomainError::Conflict`]).
pub fn extension_seeds(batch: &BatchRecord, req: ExtendRequest) -> Result<Vec<u64>, DomainError> {
    let have = batch.request.seeds();
    let (per_seed, max_missions, unit) = shape(&batch.request);
    // What the batch already holds decides these: conflicts with its state (409).
    let full = |n: usize| DomainError::Conflict {
        code: "batch_full",
        message: format!(
            "{n} more seeds × {per_seed} {unit} would take the batch past {max_missions} missions"
        ),
    };
    let room = max_missions / per_seed.max(1) - have.len().min(max_missions / per_seed.max(1));
    let start = match (&req.seeds, req.count) {
        (None, Some(count)) => {
            if count as usize > room {
                return Err(full(count as usize));
            }
            let start = have.iter().max().map_or(0, |m| m.saturating_add(1));
            if start.checked_add(count.saturating_sub(1)).is_none() || have.contains(&u64::MAX) {
                return Err(DomainError::Conflict {
                    code: "seeds_exhausted",
                    message: "no seeds are left after the largest one; give explicit `seeds`"
                        .into(),
                });
            }
            Some(start)
        }
        (Some(seeds), None) => {
            if seeds.len() > room {
                return Err(full(seeds.len()));
            }
            if let Some(i) = seeds.iter().position(|s| have.contains(s)) {
                return Err(DomainError::Conflict {
                    code: "seed_taken",
                    message: format!("seeds[{i}]: seed {} has run already", seeds[i]),
                });
            }
            None
        }
        _ => None,
    };
    seeds_of(req.seeds, start, req.count, per_seed, room * per_seed, unit)
}

/// Check a `PATCH` body.
pub fn annotations(
    req: AnnotateRequest,
) -> Result<(Option<Vec<String>>, Option<String>), DomainError> {
    if req.tags.is_none() && req.note.is_none() {
        return Err(DomainError::invalid("body", "give `tags`, `note` or both"));
    }
    let (has_tags, has_note) = (req.tags.is_some(), req.note.is_some());
    let (tags, note) = annotations_of(req.tags, req.note)?;
    Ok((has_tags.then_some(tags), has_note.then_some(note)))
}

/// The precision curve of a plain batch.
pub fn batch_precision(
    spec: &BatchSpec,
    results: &[crate::domain::model::RunResult],
) -> Vec<comparisons::Precision> {
    comparisons::precision(
        &spec.seeds,
        results,
        |r| r.seed,
        comparisons::widest_half_width,
    )
}

/// Why an adaptive batch stopped adding seeds, or `None` while it may still grow.
pub fn until_state(request: &StoredSpec, widest: Option<f64>) -> Option<&'static str> {
    let until = request.until();
    let (target, max) = (until.until_ci_half_width?, until.max_count?);
    if widest.is_some_and(|w| w <= target) {
        Some("half_width_reached")
    } else if request.seeds().len() as u64 >= max {
        Some("max_count_reached")
    } else {
        None
    }
}

/// Seeds an adaptive batch adds at a time: as many as it started with, clipped to
/// `max_count`.
pub fn initial_step(request: &StoredSpec) -> u64 {
    let until = request.until();
    let have = request.seeds().len() as u64;
    let room = until.max_count.unwrap_or(0).saturating_sub(have);
    until.until_step.unwrap_or(1).min(room).max(1)
}
