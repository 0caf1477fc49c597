//! `/api/batches…`: many seeds × scenarios × teams in one request, and their comparison.

use axum::Json;
use axum::extract::{Path, State};
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::Serialize;
use uuid::Uuid;

use crate::AppState;
use crate::domain::comparisons::compare;
use crate::domain::model::{
    BatchRequest, BatchSpec, BatchView, MissionBrief, MissionStatus, rfc3339,
};
use crate::domain::plan;
use crate::http::error::AppError;
use crate::http::extract::{ApiJson, parse_id};
use crate::http::routes::ensure_accepting;
use crate::http::routes::missions::enqueue_error;
use crate::store::ResultFilter;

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
    let (batch, missions) = plan::build_batch(
        state.store.as_ref(),
        state.config.frame_rate,
        state.config.recording_budget(),
        req,
    )
    .await?;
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
    let results = state
        .store
        .results(&ResultFilter {
            batch: Some(id),
            ..Default::default()
        })
        .await?;
    Ok(Json(BatchView::new(batch, compare(results))))
}
