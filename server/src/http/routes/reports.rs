//! `/api/reports…`: site reports (see [`crate::domain::reports`]) — the compositions a
//! planner can field on a site, ranked with a verdict — and the batch control they share
//! with batches and sweeps.

use axum::Json;
use axum::extract::{Path, State};
use axum::response::Response;
use serde::Serialize;

use crate::AppState;
use crate::app;
use crate::domain::model::{StoredSpec, rfc3339};
use crate::domain::reports::{ReportPlan, ReportRequest, ReportSpec, ReportView, Site};
use crate::http::error::AppError;
use crate::http::extract::{ApiJson, parse_id};
use crate::http::routes::batches::{LayoutView, queue};
use crate::http::routes::ensure_accepting;

/// `POST /api/reports` answer.
#[derive(Serialize)]
pub struct ReportAccepted {
    /// Report id.
    pub id: uuid::Uuid,
    /// RFC 3339.
    pub created_at: String,
    /// Missions queued.
    pub mission_count: usize,
    /// The normalised request.
    pub request: ReportSpec,
    /// Labels.
    pub tags: Vec<String>,
    /// Free text.
    pub note: String,
}

/// `POST /api/reports/preview` answer: what a request would run, before launch.
#[derive(Serialize)]
pub struct ReportPreview {
    /// Missions it would queue.
    pub mission_count: usize,
    /// The normalised request.
    pub request: ReportSpec,
    /// The site.
    pub site: Site,
}

/// A report request planned with this server's defaults and recording budget.
async fn plan(state: &AppState, req: ReportRequest) -> Result<ReportPlan, AppError> {
    app::reports::build_report(
        state.store.as_ref(),
        state.config.frame_rate,
        state.config.recording_budget(),
        req,
    )
    .await
    .map_err(AppError::from)
}

/// `POST /api/reports` → 202 + `Location`: planned, checked and queued in one
/// transaction.
pub async fn create(
    State(state): State<AppState>,
    ApiJson(req): ApiJson<ReportRequest>,
) -> Result<Response, AppError> {
    ensure_accepting(&state)?;
    let plan = plan(&state, req).await?;
    queue(&state, &plan.batch, &plan.missions).await?;
    let body = ReportAccepted {
        id: plan.batch.id,
        created_at: rfc3339(plan.batch.created_at),
        mission_count: plan.missions.len(),
        request: plan.spec,
        tags: plan.batch.tags,
        note: plan.batch.note,
    };
    Ok(crate::http::routes::accepted(
        format!("/api/reports/{}", body.id),
        body,
    ))
}

/// `POST /api/reports/preview`: what the body would run; nothing is queued.
pub async fn preview(
    State(state): State<AppState>,
    ApiJson(req): ApiJson<ReportRequest>,
) -> Result<Json<ReportPreview>, AppError> {
    let plan = plan(&state, req).await?;
    Ok(Json(ReportPreview {
        mission_count: plan.missions.len(),
        site: plan.spec.site.clone(),
        request: plan.spec,
    }))
}

/// The stored report `id` and its spec.
async fn stored(
    state: &AppState,
    id: &str,
) -> Result<(crate::domain::model::BatchRecord, ReportSpec), AppError> {
    let id = parse_id(id)?;
    let batch = app::control::require_batch(state.store.as_ref(), id, "report").await?;
    let StoredSpec::Report(spec) = batch.request.clone() else {
        unreachable!("require_batch checked the kind")
    };
    Ok((batch, spec))
}

/// `GET /api/reports/{id}`: progress, the ranked table, the verdict, the curves.
pub async fn get(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<ReportView>, AppError> {
    let (batch, spec) = stored(&state, &id).await?;
    let runs = state
        .store
        .sweep_results(batch.id)
        .await?
        .into_iter()
        .map(|(_, r)| r.result)
        .collect();
    Ok(Json(ReportView::new(batch, spec, runs)))
}

/// `GET /api/reports/{id}/site`: the site's picture — its first layout, or its scenario.
pub async fn site(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<LayoutView>, AppError> {
    let (_, spec) = stored(&state, &id).await?;
    let scenario = app::reports::site_picture(state.store.as_ref(), &spec).await?;
    Ok(Json(LayoutView {
        index: 0,
        base: spec.site.name.clone(),
        scenario_hash: scenario.content_hash(),
        scenario,
    }))
}

crate::http::routes::batches::batch_control_handlers!("report", "/api/reports");
