//! `/api/batches…`: many seeds × scenarios × teams in one request, and their comparison.

use axum::Json;
use axum::extract::{Path, State};
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::Serialize;
use sim_core::Team;
use uuid::Uuid;

use crate::AppState;
use crate::catalog;
use crate::comparisons::{ComparisonGroup, compare};
use crate::error::AppError;
use crate::extract::{ApiJson, parse_id};
use crate::model::{
    BatchRequest, BatchSpec, CommonOptions, MAX_BATCH_MISSIONS, MissionBrief, MissionSpec,
    MissionStatus, NewBatch, NewMission, now_ms, rfc3339,
};
use crate::routes::ensure_accepting;
use crate::routes::missions::enqueue_error;
use crate::store::ResultFilter;

/// Expand and validate a batch request.
pub async fn build_batch(
    state: &AppState,
    req: BatchRequest,
) -> Result<(NewBatch, Vec<NewMission>), AppError> {
    let protocol = req.protocol();
    let (scenarios, field) = match (req.scenario, req.scenarios) {
        (Some(_), Some(_)) => {
            return Err(AppError::invalid(
                "scenarios",
                "give either `scenario` or `scenarios`, not both",
            ));
        }
        (None, None) => {
            return Err(AppError::invalid(
                "scenarios",
                "required: one or more scenario names",
            ));
        }
        (Some(s), None) => (vec![s], "scenario"),
        (None, Some(v)) => (v, "scenarios"),
    };
    if scenarios.is_empty() {
        return Err(AppError::invalid(
            "scenarios",
            "must name at least one scenario",
        ));
    }
    for (i, name) in scenarios.iter().enumerate() {
        let f = if field == "scenario" {
            "scenario".to_string()
        } else {
            format!("scenarios[{i}]")
        };
        if scenarios[..i].contains(name) {
            return Err(AppError::invalid(f, format!("'{name}' is listed twice")));
        }
        catalog::require(state.store.as_ref(), name, &f).await?;
    }
    let teams = req.teams.unwrap_or_else(|| Team::ALL.to_vec());
    if teams.is_empty() {
        return Err(AppError::invalid("teams", "must name at least one team"));
    }
    for (i, t) in teams.iter().enumerate() {
        if teams[..i].contains(t) {
            return Err(AppError::invalid(
                format!("teams[{i}]"),
                format!("'{t}' is listed twice"),
            ));
        }
    }
    let per_seed = scenarios.len() * teams.len();
    let max_seeds = MAX_BATCH_MISSIONS / per_seed;
    let seeds: Vec<u64> = match (req.seeds, req.count) {
        (Some(_), Some(_)) => {
            return Err(AppError::invalid(
                "count",
                "give either `seeds` or `count` (with `seed_start`), not both",
            ));
        }
        (Some(_), None) if req.seed_start.is_some() => {
            return Err(AppError::invalid(
                "seed_start",
                "only with `count`, not with `seeds`",
            ));
        }
        (None, None) => {
            return Err(AppError::invalid(
                "count",
                "required: a number of seeds (or give `seeds`)",
            ));
        }
        (Some(seeds), None) => {
            if seeds.is_empty() {
                return Err(AppError::invalid("seeds", "must hold at least one seed"));
            }
            if seeds.len() > max_seeds {
                return Err(AppError::invalid(
                    "seeds",
                    format!(
                        "{} seeds × {per_seed} scenario-team pairs exceeds {MAX_BATCH_MISSIONS} missions",
                        seeds.len()
                    ),
                ));
            }
            for (i, s) in seeds.iter().enumerate() {
                if seeds[..i].contains(s) {
                    return Err(AppError::invalid(
                        format!("seeds[{i}]"),
                        format!("seed {s} is listed twice"),
                    ));
                }
            }
            seeds
        }
        (None, Some(count)) => {
            if count == 0 || count as usize > max_seeds {
                return Err(AppError::invalid(
                    "count",
                    format!(
                        "must be 1 to {max_seeds} ({MAX_BATCH_MISSIONS} missions / {per_seed} scenario-team pairs)"
                    ),
                ));
            }
            let start = req.seed_start.unwrap_or(0);
            if start.checked_add(count - 1).is_none() {
                return Err(AppError::invalid(
                    "seed_start",
                    "seed_start + count overflows u64",
                ));
            }
            (start..start + count).collect()
        }
    };
    let common = CommonOptions::parse(
        req.detector,
        req.ugv_start,
        req.noise,
        req.time_limit_s,
        req.frame_rate_hz,
        req.radio.clone(),
        protocol,
        state.config.frame_rate,
    )?;
    let created_at = now_ms();
    let batch_id = Uuid::now_v7();
    // Seed-major order: a batch that is half done already holds both teams on the same
    // seeds, so its running comparison is balanced.
    let mut missions = Vec::with_capacity(seeds.len() * per_seed);
    for &seed in &seeds {
        for scenario in &scenarios {
            for &team in &teams {
                missions.push(NewMission {
                    id: Uuid::now_v7(),
                    batch_id: Some(batch_id),
                    priority: 0,
                    spec: MissionSpec::new(scenario.clone(), team, seed, &common, None),
                    scenario_spec: None,
                    created_at,
                });
            }
        }
    }
    let batch = NewBatch {
        id: batch_id,
        request: BatchSpec {
            scenarios,
            teams,
            detector: common.detector,
            ugv_start: common.ugv_start,
            noise: common.noise,
            time_limit_s: common.time_limit_s,
            frame_rate_hz: common.frame_rate_hz,
            radio: common.radio,
            ugv_planner: common.ugv_planner,
            spotting: common.spotting,
            visit_order: common.visit_order,
            approach_limit_m: common.approach_limit_m,
            avoid_timeout_s: common.avoid_timeout_s,
            seeds,
        },
        created_at,
    };
    Ok((batch, missions))
}

/// `POST /api/batches` answer.
#[derive(Serialize)]
pub struct BatchAccepted {
    /// Batch id.
    pub id: Uuid,
    /// RFC 3339.
    pub created_at: String,
    /// The normalised request.
    pub request: BatchSpec,
    /// Number of missions.
    pub mission_count: usize,
    /// Its missions (all `queued`).
    pub missions: Vec<MissionBrief>,
}

/// `POST /api/batches` → 202 + `Location`.
pub async fn create(
    State(state): State<AppState>,
    ApiJson(req): ApiJson<BatchRequest>,
) -> Result<Response, AppError> {
    ensure_accepting(&state)?;
    let (batch, missions) = build_batch(&state, req).await?;
    state
        .store
        .enqueue(Some(&batch), &missions, state.config.queue_capacity)
        .await
        .map_err(|e| enqueue_error(&state, e))?;
    state.metrics.accepted.inc_by(missions.len() as u64);
    state.workers.wake();
    let body = BatchAccepted {
        id: batch.id,
        created_at: rfc3339(batch.created_at),
        mission_count: missions.len(),
        missions: missions
            .iter()
            .map(|m| MissionBrief {
                id: m.id,
                scenario: m.spec.scenario.clone(),
                team: m.spec.team,
                detector: m.spec.detector,
                seed: m.spec.seed,
                status: MissionStatus::Queued,
                outcome: None,
                mission_time_s: None,
            })
            .collect(),
        request: batch.request,
    };
    Ok((
        StatusCode::ACCEPTED,
        [(header::LOCATION, format!("/api/batches/{}", body.id))],
        Json(body),
    )
        .into_response())
}

/// Missions of a batch by status.
#[derive(Serialize, Default)]
pub struct StatusCounts {
    /// Waiting.
    pub queued: usize,
    /// Being simulated.
    pub running: usize,
    /// Ran to their end (whatever their outcome).
    pub finished: usize,
    /// Could not run.
    pub failed: usize,
    /// Stopped by a user.
    pub cancelled: usize,
}

/// `GET /api/batches/{id}` answer.
#[derive(Serialize)]
pub struct BatchView {
    /// Batch id.
    pub id: Uuid,
    /// RFC 3339.
    pub created_at: String,
    /// The normalised request.
    pub request: BatchSpec,
    /// Number of missions.
    pub mission_count: usize,
    /// Missions by status.
    pub counts: StatusCounts,
    /// Finished missions / all, in [0, 1].
    pub progress: f64,
    /// Every mission has finished.
    pub done: bool,
    /// Its missions in short, in submission order.
    pub missions: Vec<MissionBrief>,
    /// Team comparison over its finished missions, per scenario × detector.
    pub comparison: Vec<ComparisonGroup>,
}

/// `GET /api/batches/{id}`.
pub async fn get(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<BatchView>, AppError> {
    let id = parse_id(&id)?;
    let batch = state
        .store
        .batch(id)
        .await?
        .ok_or_else(|| AppError::NotFound(format!("no batch {id}")))?;
    let mut counts = StatusCounts::default();
    for m in &batch.missions {
        match m.status {
            MissionStatus::Queued => counts.queued += 1,
            MissionStatus::Running => counts.running += 1,
            MissionStatus::Finished => counts.finished += 1,
            MissionStatus::Failed => counts.failed += 1,
            MissionStatus::Cancelled => counts.cancelled += 1,
        }
    }
    let total = batch.missions.len();
    let finished = counts.finished + counts.failed + counts.cancelled;
    let results = state
        .store
        .results(&ResultFilter {
            batch: Some(id),
            ..Default::default()
        })
        .await?;
    Ok(Json(BatchView {
        id,
        created_at: rfc3339(batch.created_at),
        request: batch.request,
        mission_count: total,
        counts,
        progress: if total == 0 {
            1.0
        } else {
            finished as f64 / total as f64
        },
        done: finished == total,
        missions: batch.missions,
        comparison: compare(results),
    }))
}
