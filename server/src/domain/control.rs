//! Batch control, for batches and sweeps alike: cancel, retry, extend, annotate, and the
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

use std::collections::HashMap;
use std::sync::Mutex;

use serde::{Deserialize, Serialize};
use uuid::Uuid;

use crate::domain::budget::RecordingBudget;
use crate::domain::catalog;
use crate::domain::comparisons;
use crate::domain::model::{
    BatchRecord, BatchSpec, MAX_BATCH_MISSIONS, NewBatch, NewMission, StatusCounts, StoredSpec,
    current_missions, now_ms,
};
use crate::domain::plan::{self, annotations_of, seeds_of};
use crate::domain::sweeps::{self, MAX_SWEEP_MISSIONS, SweepSpec};
use crate::http::error::AppError;
use crate::store::{MissionStore, ResultFilter};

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

/// The batch `id` of kind `kind` (`batch` or `sweep`), or 404 saying where it is.
pub async fn require_batch(
    store: &dyn MissionStore,
    id: Uuid,
    kind: &str,
) -> Result<BatchRecord, AppError> {
    let batch = store.batch(id).await?;
    match batch {
        Some(b) if b.request.kind() == kind => Ok(b),
        Some(b) => Err(AppError::NotFound(format!(
            "{id} is a {}: see /api/{}s/{id}",
            b.request.kind(),
            b.request.kind()
        ))),
        None => Err(AppError::NotFound(format!("no {kind} {id}"))),
    }
}

/// The batch row of missions added to `batch`, with its request now `request`.
fn extending(batch: &BatchRecord, request: StoredSpec) -> NewBatch {
    NewBatch {
        id: batch.id,
        request,
        created_at: now_ms(),
        tags: batch.tags.clone(),
        note: batch.note.clone(),
        extends: Some(batch.mission_count),
    }
}

/// Plan a retry of `batch`'s failed and cancelled missions (409 when there are none).
pub async fn plan_retry(
    store: &dyn MissionStore,
    batch: &BatchRecord,
) -> Result<(NewBatch, Vec<NewMission>), AppError> {
    let sources = store.retry_sources(batch.id).await?;
    if sources.is_empty() {
        return Err(AppError::Conflict {
            code: "nothing_to_retry",
            message: "no failed or cancelled mission is waiting for a retry".into(),
        });
    }
    let nb = extending(batch, batch.request.clone());
    let missions = sources
        .into_iter()
        .map(|s| NewMission {
            id: Uuid::now_v7(),
            batch_id: Some(batch.id),
            priority: 0,
            spec: s.spec,
            scenario_spec: s.scenario_spec,
            created_at: nb.created_at,
            sweep_point: s.sweep_point,
            retry_of: Some(s.id),
        })
        .collect();
    Ok((nb, missions))
}

/// Plan `seeds` more of `batch`.
async fn plan_seeds(
    store: &dyn MissionStore,
    batch: &BatchRecord,
    seeds: Vec<u64>,
    budget: RecordingBudget,
) -> Result<(NewBatch, Vec<NewMission>), AppError> {
    match &batch.request {
        StoredSpec::Batch(spec) => {
            let mut spec: BatchSpec = spec.clone();
            spec.seeds.extend(&seeds);
            // The budget holds for the batch as it will be, all its seeds.
            let mut resolved = Vec::with_capacity(spec.scenarios.len());
            for name in &spec.scenarios {
                resolved.push(catalog::require(store, name, "scenarios").await?);
            }
            let pairs: Vec<(&sim_core::Scenario, sim_core::Team)> = resolved
                .iter()
                .flat_map(|s| spec.teams.iter().map(move |&t| (s, t)))
                .collect();
            plan::check_budget_total(budget, &pairs, &spec.common(), spec.seeds.len())?;
            let nb = extending(batch, StoredSpec::Batch(spec.clone()));
            let missions = plan::batch_missions(&spec, &seeds, &nb);
            Ok((nb, missions))
        }
        StoredSpec::Sweep(spec) => {
            let mut spec: SweepSpec = spec.clone();
            let points = sweeps::resolve_points(store, &spec.base, &spec.axes).await?;
            spec.seeds.extend(&seeds);
            sweeps::check_budget(budget, &spec, &points, spec.seeds.len())?;
            let nb = extending(batch, StoredSpec::Sweep(spec.clone()));
            let missions = sweeps::sweep_missions(&points, &spec.teams, &seeds, &nb);
            Ok((nb, missions))
        }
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
    }
}

/// Plan an extension of `batch` (`POST …/extend`).
pub async fn plan_extend(
    store: &dyn MissionStore,
    batch: &BatchRecord,
    req: ExtendRequest,
    budget: RecordingBudget,
) -> Result<(NewBatch, Vec<NewMission>), AppError> {
    let have = batch.request.seeds();
    let (per_seed, max_missions, unit) = shape(&batch.request);
    // What the batch already holds decides these: conflicts with its state (409).
    let full = |n: usize| AppError::Conflict {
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
                return Err(AppError::Conflict {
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
                return Err(AppError::Conflict {
                    code: "seed_taken",
                    message: format!("seeds[{i}]: seed {} has run already", seeds[i]),
                });
            }
            None
        }
        _ => None,
    };
    let seeds = seeds_of(req.seeds, start, req.count, per_seed, room * per_seed, unit)?;
    plan_seeds(store, batch, seeds, budget).await
}

/// Check a `PATCH` body.
pub fn annotations(
    req: AnnotateRequest,
) -> Result<(Option<Vec<String>>, Option<String>), AppError> {
    if req.tags.is_none() && req.note.is_none() {
        return Err(AppError::invalid("body", "give `tags`, `note` or both"));
    }
    let (has_tags, has_note) = (req.tags.is_some(), req.note.is_some());
    let (tags, note) = annotations_of(req.tags, req.note)?;
    Ok((has_tags.then_some(tags), has_note.then_some(note)))
}

/// The precision curve of a plain batch.
pub fn batch_precision(
    spec: &BatchSpec,
    results: &[sim_core::MissionResult],
) -> Vec<comparisons::Precision> {
    comparisons::precision(
        &spec.seeds,
        results,
        |r| r.seed,
        comparisons::widest_half_width,
    )
}

/// Which batches this process knows to be adaptive (`until_ci_half_width`): asked after
/// every finished mission of a batch, so that a plain batch costs one map look-up, not
/// a read of the whole batch. Bounded: cleared past 10,000 batches.
#[derive(Debug, Default)]
pub struct AdaptiveBatches(Mutex<HashMap<Uuid, bool>>);

impl AdaptiveBatches {
    fn known(&self, id: Uuid) -> Option<bool> {
        self.0
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .get(&id)
            .copied()
    }

    fn remember(&self, id: Uuid, adaptive: bool) {
        let mut map = self.0.lock().unwrap_or_else(|p| p.into_inner());
        if map.len() >= 10_000 {
            map.clear();
        }
        map.insert(id, adaptive);
    }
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

/// After a mission of batch `id` ended: if the batch is adaptive and every mission has
/// ended, add seeds unless the target or the maximum is reached. Returns the missions
/// queued.
pub async fn after_mission(
    store: &dyn MissionStore,
    adaptive: &AdaptiveBatches,
    id: Uuid,
    capacity: usize,
    budget: RecordingBudget,
) -> Result<usize, AppError> {
    if adaptive.known(id) == Some(false) {
        return Ok(0);
    }
    let Some(batch) = store.batch(id).await? else {
        return Ok(0);
    };
    let adaptive_batch = batch.request.until().until_ci_half_width.is_some();
    adaptive.remember(id, adaptive_batch);
    if !adaptive_batch {
        return Ok(0);
    }
    let counts = StatusCounts::of(current_missions(&batch.missions));
    if counts.ended() < counts.total() {
        return Ok(0);
    }
    let widest = match &batch.request {
        StoredSpec::Batch(_) => {
            let results = store
                .results(&ResultFilter {
                    batch: Some(id),
                    ..Default::default()
                })
                .await?;
            comparisons::widest_half_width(&results.iter().collect::<Vec<_>>())
        }
        StoredSpec::Sweep(_) => {
            let results = store.sweep_results(id).await?;
            sweeps::widest_over_points(&results.iter().collect::<Vec<_>>())
        }
    };
    if until_state(&batch.request, widest).is_some() {
        return Ok(0);
    }
    // Grow by the first seed count (the batch's step), never past `max_count`.
    let step = initial_step(&batch.request);
    let (nb, missions) = plan_extend(
        store,
        &batch,
        ExtendRequest {
            seeds: None,
            count: Some(step),
        },
        budget,
    )
    .await?;
    store.enqueue(Some(&nb), &missions, capacity).await?;
    Ok(missions.len())
}

/// Seeds an adaptive batch adds at a time: as many as it started with, clipped to
/// `max_count`.
fn initial_step(request: &StoredSpec) -> u64 {
    let until = request.until();
    let have = request.seeds().len() as u64;
    let room = until.max_count.unwrap_or(0).saturating_sub(have);
    until.until_step.unwrap_or(1).min(room).max(1)
}
