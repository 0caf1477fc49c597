//! Batch control over the store, for batches, sweeps and reports alike: the batch by id, a retry
//! or an extension planned on what is stored, and the growth of a batch run
//! `until_ci_half_width` after each of its missions (the rules: [`crate::domain::control`]).

use std::collections::HashMap;
use std::sync::Mutex;

use uuid::Uuid;

use crate::app::{Error, scenarios, sweeps};
use crate::domain::budget::RecordingBudget;
use crate::domain::comparisons;
use crate::domain::control::{
    ExtendRequest, extending, extension_seeds, initial_step, until_state,
};
use crate::domain::error::DomainError;
use crate::domain::model::{
    BatchRecord, BatchSpec, NewBatch, NewMission, StatusCounts, StoredSpec, current_missions,
};
use crate::domain::plan;
use crate::domain::sweeps::{SweepSpec, check_budget, sweep_missions, widest_over_points};
use crate::store::{MissionStore, ResultFilter};

/// The batch `id` of kind `kind` (`batch`, `sweep` or `report`), or 404 saying where it is.
pub async fn require_batch(
    store: &dyn MissionStore,
    id: Uuid,
    kind: &str,
) -> Result<BatchRecord, Error> {
    let batch = store.batch(id).await?;
    match batch {
        Some(b) if b.request.kind() == kind => Ok(b),
        Some(b) => Err(DomainError::NotFound(format!(
            "{id} is a {}: see /api/{}s/{id}",
            b.request.kind(),
            b.request.kind()
        ))
        .into()),
        None => Err(DomainError::NotFound(format!("no {kind} {id}")).into()),
    }
}

/// Plan a retry of `batch`'s failed and cancelled missions (409 when there are none).
pub async fn plan_retry(
    store: &dyn MissionStore,
    batch: &BatchRecord,
) -> Result<(NewBatch, Vec<NewMission>), Error> {
    let sources = store.retry_sources(batch.id).await?;
    if sources.is_empty() {
        return Err(DomainError::Conflict {
            code: "nothing_to_retry",
            message: "no failed or cancelled mission is waiting for a retry".into(),
        }
        .into());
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
) -> Result<(NewBatch, Vec<NewMission>), Error> {
    match &batch.request {
        StoredSpec::Batch(spec) => {
            let mut spec: BatchSpec = spec.clone();
            spec.seeds.extend(&seeds);
            // The budget holds for the batch as it will be, all its seeds.
            let mut resolved = Vec::with_capacity(spec.scenarios.len());
            for name in &spec.scenarios {
                resolved.push(scenarios::require(store, name, "scenarios").await?);
            }
            let floors = plan::batch_floors(&spec, &resolved)?;
            let pairs: Vec<(&sim_core::Scenario, sim_core::Team)> = floors
                .iter()
                .flat_map(|f| spec.teams.iter().map(move |&t| (&f.scenario, t)))
                .collect();
            plan::check_budget_total(budget, &pairs, &spec.common(), spec.seeds.len())?;
            let nb = extending(batch, StoredSpec::Batch(spec.clone()));
            let missions = plan::batch_missions(&spec, &floors, &seeds, &nb);
            Ok((nb, missions))
        }
        StoredSpec::Sweep(spec) => {
            let mut spec: SweepSpec = spec.clone();
            let points = sweeps::resolve_points(store, &spec.base, &spec.axes, None).await?;
            spec.seeds.extend(&seeds);
            check_budget(budget, &spec, &points, spec.seeds.len())?;
            let nb = extending(batch, StoredSpec::Sweep(spec.clone()));
            let missions = sweep_missions(&points, &spec.teams, &seeds, &nb);
            Ok((nb, missions))
        }
        StoredSpec::Report(report) => {
            let mut report = report.clone();
            let mut spec = report.sweep();
            let points = sweeps::resolve_points(
                store,
                &spec.base,
                &spec.axes,
                report.scenario_spec.as_ref(),
            )
            .await?;
            spec.seeds.extend(&seeds);
            check_budget(budget, &spec, &points, spec.seeds.len())?;
            report.seeds = spec.seeds;
            let nb = extending(batch, StoredSpec::Report(report));
            let missions = sweep_missions(&points, &spec.teams, &seeds, &nb);
            Ok((nb, missions))
        }
    }
}

/// Plan an extension of `batch` (`POST …/extend`).
pub async fn plan_extend(
    store: &dyn MissionStore,
    batch: &BatchRecord,
    req: ExtendRequest,
    budget: RecordingBudget,
) -> Result<(NewBatch, Vec<NewMission>), Error> {
    let seeds = extension_seeds(batch, req)?;
    plan_seeds(store, batch, seeds, budget).await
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

/// After a mission of batch `id` ended: if the batch is adaptive and every mission has
/// ended, add seeds unless the target or the maximum is reached. Returns the missions
/// queued.
pub async fn after_mission(
    store: &dyn MissionStore,
    adaptive: &AdaptiveBatches,
    id: Uuid,
    capacity: usize,
    budget: RecordingBudget,
) -> Result<usize, Error> {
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
        StoredSpec::Sweep(_) | StoredSpec::Report(_) => {
            let results = store.sweep_results(id).await?;
            widest_over_points(&results.iter().collect::<Vec<_>>())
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
