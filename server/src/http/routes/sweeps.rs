//! `/api/sweeps…`: parameter sweeps (see [`crate::domain::sweeps`]), their grid
//! statistics and CSV, and the batch control they share with batches.

use axum::Json;
use axum::extract::{Path, State};
use axum::response::Response;
use serde::Serialize;

use crate::AppState;
use crate::app;
use crate::domain::comparisons::{ComparisonGroup, compare_on};
use crate::domain::model::{StoredSpec, rfc3339};
use crate::domain::sweeps::{self, SweepPreview, SweepRequest, SweepView};
use crate::http::error::AppError;
use crate::http::extract::{ApiJson, parse_id};
use crate::http::routes::batches::queue;
use crate::http::routes::ensure_accepting;
use crate::http::routes::missions::csv_response;

/// `POST /api/sweeps` answer.
#[derive(Serialize)]
pub struct SweepAccepted {
    /// Sweep id.
    pub id: uuid::Uuid,
    /// RFC 3339.
    pub created_at: String,
    /// Missions queued.
    pub mission_count: usize,
    /// Grid points.
    pub point_count: usize,
    /// The normalised request.
    pub request: sweeps::SweepSpec,
    /// Labels.
    pub tags: Vec<String>,
    /// Free text.
    pub note: String,
}

/// A sweep request planned with this server's defaults and recording budget.
async fn plan(state: &AppState, req: SweepRequest) -> Result<sweeps::SweepPlan, AppError> {
    app::sweeps::build_sweep(
        state.store.as_ref(),
        state.config.frame_rate,
        state.config.recording_budget(),
        req,
    )
    .await
    .map_err(AppError::from)
}

/// `POST /api/sweeps` → 202 + `Location`: expanded, checked and queued in one
/// transaction.
pub async fn create(
    State(state): State<AppState>,
    ApiJson(req): ApiJson<SweepRequest>,
) -> Result<Response, AppError> {
    ensure_accepting(&state)?;
    let plan = plan(&state, req).await?;
    queue(&state, &plan.batch, &plan.missions).await?;
    let body = SweepAccepted {
        id: plan.batch.id,
        created_at: rfc3339(plan.batch.created_at),
        mission_count: plan.missions.len(),
        point_count: plan.points.len(),
        request: plan.spec,
        tags: plan.batch.tags,
        note: plan.batch.note,
    };
    Ok(crate::http::routes::accepted(
        format!("/api/sweeps/{}", body.id),
        body,
    ))
}

/// `POST /api/sweeps/preview`: what the body would expand into; nothing is queued.
pub async fn preview(
    State(state): State<AppState>,
    ApiJson(req): ApiJson<SweepRequest>,
) -> Result<Json<SweepPreview>, AppError> {
    let plan = plan(&state, req).await?;
    Ok(Json(SweepPreview::of(&plan)))
}

/// The view of sweep `id`.
async fn view(state: &AppState, id: &str) -> Result<SweepView, AppError> {
    let id = parse_id(id)?;
    let batch = app::control::require_batch(state.store.as_ref(), id, "sweep").await?;
    let StoredSpec::Sweep(spec) = batch.request.clone() else {
        unreachable!("require_batch checked the kind")
    };
    let results = state.store.sweep_results(id).await?;
    Ok(SweepView::new(batch, spec, results))
}

/// `GET /api/sweeps/{id}`: counts and the statistics of every grid point.
pub async fn get(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<SweepView>, AppError> {
    Ok(Json(view(&state, &id).await?))
}

/// `GET /api/sweeps/{id}/points.csv`: one row per point × team.
pub async fn csv(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Response, AppError> {
    let v = view(&state, &id).await?;
    Ok(csv_response(sweeps::sweep_csv(&v), "sweep-points.csv"))
}

/// `GET /api/sweeps/{id}/points/{index}` body.
#[derive(Serialize)]
pub struct PointDetail {
    /// Index.
    pub index: u32,
    /// Axis values.
    pub values: serde_json::Map<String, serde_json::Value>,
    /// The full comparison of the point's runs (rescue curves included).
    pub groups: Vec<ComparisonGroup>,
}

/// `GET /api/sweeps/{id}/points/{index}`: one point's full comparison, curves included.
pub async fn point(
    State(state): State<AppState>,
    Path((id, index)): Path<(String, String)>,
) -> Result<Json<PointDetail>, AppError> {
    let id = parse_id(&id)?;
    let batch = app::control::require_batch(state.store.as_ref(), id, "sweep").await?;
    let StoredSpec::Sweep(spec) = &batch.request else {
        unreachable!("require_batch checked the kind")
    };
    let n = spec.point_count();
    let index: u32 = index
        .parse()
        .ok()
        .filter(|i| (*i as usize) < n)
        .ok_or_else(|| AppError::NotFound(format!("sweep {id} has points 0 to {}", n - 1)))?;
    let results = state
        .store
        .sweep_results(id)
        .await?
        .into_iter()
        .filter(|(p, _)| *p == index)
        .map(|(_, r)| r)
        .collect::<Vec<_>>();
    let sites = crate::app::scenarios::sites_of(state.store.as_ref(), &results).await?;
    Ok(Json(PointDetail {
        index,
        values: spec.point_values(index as usize),
        groups: compare_on(results, &sites),
    }))
}

crate::http::routes::batches::batch_control_handlers!("sweep", "/api/sweeps");
