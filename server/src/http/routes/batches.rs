//! `/api/batches…`: many seeds × scenarios × teams in one request, their comparison, and
//! batch control (cancel, retry, extend, tags and note), which sweeps share (the
//! `kind`-generic handlers here serve `/api/sweeps/{id}/…` too).

use axum::Json;
use axum::extract::{Path, State};
use axum::http::StatusCode;
use axum::response::Response;
use serde::Serialize;
use uuid::Uuid;

use crate::AppState;
use crate::app::{self, submit};
use crate::domain::comparisons::compare_on;
use crate::domain::control::{self, AnnotateRequest, ExtendRequest, Queued};
use crate::domain::model::{
    BatchRequest, BatchSpec, BatchView, MissionBrief, NewBatch, NewMission, RunProgress,
    StoredSpec, rfc3339,
};
use crate::domain::plan;
use crate::http::error::AppError;
use crate::http::extract::{ApiJson, QueryParams, parse_id};
use crate::http::routes::ensure_accepting;
use crate::http::routes::missions::enqueue_error;
use crate::store::{BatchCancel, ResultFilter};

/// `POST /api/batches` answer.
#[derive(Serialize)]
pub struct BatchAccepted {
    /// Batch id.
    pub id: Uuid,
    /// RFC 3339.
    pub created_at: String,
    /// The normalised request.
    pub request: BatchSpec,
    /// Labels.
    pub tags: Vec<String>,
    /// Free text.
    pub note: String,
    /// Number of missions.
    pub mission_count: usize,
    /// Its missions (all `queued`).
    pub missions: Vec<MissionBrief>,
}

/// Queue `missions` (with their batch row), or the error the store gave.
pub(crate) async fn queue(
    state: &AppState,
    batch: &NewBatch,
    missions: &[NewMission],
) -> Result<(), AppError> {
    state
        .store
        .enqueue(Some(batch), missions, state.config.queue_capacity)
        .await
        .map_err(|e| enqueue_error(state, e))?;
    state.metrics.accepted.inc_by(missions.len() as u64);
    state.workers.wake();
    Ok(())
}

/// `POST /api/batches` → 202 + `Location`.
pub async fn create(
    State(state): State<AppState>,
    ApiJson(req): ApiJson<BatchRequest>,
) -> Result<Response, AppError> {
    ensure_accepting(&state)?;
    let (batch, missions) = submit::build_batch(
        state.store.as_ref(),
        state.config.frame_rate,
        state.config.recording_budget(),
        req,
    )
    .await?;
    queue(&state, &batch, &missions).await?;
    let StoredSpec::Batch(request) = batch.request else {
        unreachable!("build_batch plans a batch")
    };
    let body = BatchAccepted {
        id: batch.id,
        created_at: rfc3339(batch.created_at),
        mission_count: missions.len(),
        missions: missions.iter().map(MissionBrief::queued).collect(),
        request,
        tags: batch.tags,
        note: batch.note,
    };
    Ok(crate::http::routes::accepted(
        format!("/api/batches/{}", body.id),
        body,
    ))
}

/// `GET /api/batches/{id}`.
pub async fn get(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<BatchView>, AppError> {
    let id = parse_id(&id)?;
    let batch = app::control::require_batch(state.store.as_ref(), id, "batch").await?;
    let StoredSpec::Batch(spec) = batch.request.clone() else {
        unreachable!("require_batch checked the kind")
    };
    let results = state
        .store
        .results(&ResultFilter {
            batch: Some(id),
            ..Default::default()
        })
        .await?;
    let precision = control::batch_precision(&spec, &results);
    let team_sizes = crate::domain::comparisons::team_sizes(&spec.teams, &results);
    let sites = crate::app::scenarios::sites_of(state.store.as_ref(), &results).await?;
    Ok(Json(BatchView::new(
        batch,
        spec,
        compare_on(results, &sites),
        precision,
        team_sizes,
    )))
}

/// `GET /api/batches/{id}/layouts/{index}`: one layout a batch runs every team on.
#[derive(Serialize)]
pub struct LayoutView {
    /// Its index among the batch's layouts (scenario-major).
    pub index: u64,
    /// The scenario whose floor it was drawn on.
    pub base: String,
    /// The content hash its missions' results record.
    pub scenario_hash: String,
    /// The layout itself, as its missions ran in it.
    pub scenario: sim_core::Scenario,
}

/// `GET /api/batches/{id}/layouts/{index}`.
pub async fn layout(
    State(state): State<AppState>,
    Path((id, index)): Path<(String, String)>,
) -> Result<Json<LayoutView>, AppError> {
    let id = parse_id(&id)?;
    let index: u64 = index
        .parse()
        .map_err(|_| AppError::NotFound(format!("no layout '{index}': an index is 0 or more")))?;
    let batch = app::control::require_batch(state.store.as_ref(), id, "batch").await?;
    let StoredSpec::Batch(spec) = &batch.request else {
        unreachable!("require_batch checked the kind")
    };
    let (base, scenario) = app::scenarios::batch_layout(state.store.as_ref(), spec, index).await?;
    Ok(Json(LayoutView {
        index,
        base,
        scenario_hash: scenario.content_hash(),
        scenario,
    }))
}

/// One batch or sweep in a listing.
#[derive(Serialize)]
pub struct BatchListItem {
    /// Id.
    pub id: Uuid,
    /// `batch` or `sweep`.
    pub kind: String,
    /// RFC 3339.
    pub created_at: String,
    /// Labels.
    pub tags: Vec<String>,
    /// Free text.
    pub note: String,
    /// Counts and progress.
    #[serde(flatten)]
    pub run: RunProgress,
}

/// `GET /api/batches` (and `/api/sweeps`) body.
#[derive(Serialize)]
pub struct BatchList {
    /// Newest first.
    pub items: Vec<BatchListItem>,
}

/// The batches of `kind`, newest first, those carrying the `tag` query parameter only.
pub(crate) async fn list_kind(
    state: &AppState,
    q: &QueryParams,
    kind: &str,
) -> Result<Json<BatchList>, AppError> {
    q.check(&["tag"])?;
    let tag = q.get("tag");
    if let Some(t) = tag
        && !plan::is_tag(t)
    {
        return Err(AppError::bad_parameter(
            "tag",
            "a tag is 1 to 64 ASCII letters, digits, inner spaces and `_.:/+-`",
        ));
    }
    let items = state
        .store
        .batches(Some(kind))
        .await?
        .into_iter()
        .filter(|b| tag.is_none_or(|t| b.tags.iter().any(|x| x == t)))
        .map(|b| BatchListItem {
            id: b.id,
            kind: b.kind,
            created_at: rfc3339(b.created_at),
            tags: b.tags,
            note: b.note,
            run: b.counts.into(),
        })
        .collect();
    Ok(Json(BatchList { items }))
}

/// `POST …/{id}/cancel` of `kind`.
pub(crate) async fn cancel_kind(
    state: &AppState,
    id: &str,
    kind: &str,
) -> Result<Json<BatchCancel>, AppError> {
    let id = parse_id(id)?;
    let (done, stopping) = app::cancel::batch(state.store.as_ref(), id, kind).await?;
    // Running missions of this process stop at once rather than at their next report.
    for m in stopping {
        state.workers.signal_cancel(m);
    }
    Ok(Json(done))
}

/// `POST …/{id}/retry` of `kind` → 202.
pub(crate) async fn retry_kind(
    state: &AppState,
    id: &str,
    kind: &str,
) -> Result<(StatusCode, Json<Queued>), AppError> {
    ensure_accepting(state)?;
    let id = parse_id(id)?;
    let batch = app::control::require_batch(state.store.as_ref(), id, kind).await?;
    let (nb, missions) = app::control::plan_retry(state.store.as_ref(), &batch).await?;
    queue(state, &nb, &missions).await?;
    Ok((
        StatusCode::ACCEPTED,
        Json(Queued {
            queued: missions.len(),
            seeds: Vec::new(),
        }),
    ))
}

/// `POST …/{id}/extend` of `kind` → 202.
pub(crate) async fn extend_kind(
    state: &AppState,
    id: &str,
    kind: &str,
    req: ExtendRequest,
) -> Result<(StatusCode, Json<Queued>), AppError> {
    ensure_accepting(state)?;
    let id = parse_id(id)?;
    let batch = app::control::require_batch(state.store.as_ref(), id, kind).await?;
    let before = batch.request.seeds().len();
    let (nb, missions) = app::control::plan_extend(
        state.store.as_ref(),
        &batch,
        req,
        state.config.recording_budget(),
    )
    .await?;
    queue(state, &nb, &missions).await?;
    Ok((
        StatusCode::ACCEPTED,
        Json(Queued {
            queued: missions.len(),
            seeds: nb.request.seeds()[before..].to_vec(),
        }),
    ))
}

/// Tags and note after a `PATCH`.
#[derive(Serialize)]
pub struct Annotations {
    /// Id.
    pub id: Uuid,
    /// Labels.
    pub tags: Vec<String>,
    /// Free text.
    pub note: String,
}

/// `PATCH …/{id}` of `kind`.
pub(crate) async fn annotate_kind(
    state: &AppState,
    id: &str,
    kind: &str,
    req: AnnotateRequest,
) -> Result<Json<Annotations>, AppError> {
    let id = parse_id(id)?;
    let (tags, note) = control::annotations(req)?;
    app::control::require_batch(state.store.as_ref(), id, kind).await?;
    if !state
        .store
        .annotate_batch(id, tags.as_deref(), note.as_deref())
        .await?
    {
        return Err(AppError::NotFound(format!("no {kind} {id}")));
    }
    let b = app::control::require_batch(state.store.as_ref(), id, kind).await?;
    Ok(Json(Annotations {
        id,
        tags: b.tags,
        note: b.note,
    }))
}

/// The batch-control handlers of one kind (`list`, `cancel`, `retry`, `extend`,
/// `annotate`), each the `*_kind` function above for `$kind` under `$path`: batches,
/// sweeps and reports share them.
macro_rules! batch_control_handlers {
    ($kind:literal, $path:literal) => {
        #[doc = concat!("`GET ", $path, "?tag=`.")]
        pub async fn list(
            axum::extract::State(state): axum::extract::State<crate::AppState>,
            q: crate::http::extract::QueryParams,
        ) -> Result<axum::Json<crate::http::routes::batches::BatchList>, crate::http::error::AppError>
        {
            crate::http::routes::batches::list_kind(&state, &q, $kind).await
        }

        #[doc = concat!("`POST ", $path, "/{id}/cancel`.")]
        pub async fn cancel(
            axum::extract::State(state): axum::extract::State<crate::AppState>,
            axum::extract::Path(id): axum::extract::Path<String>,
        ) -> Result<axum::Json<crate::store::BatchCancel>, crate::http::error::AppError> {
            crate::http::routes::batches::cancel_kind(&state, &id, $kind).await
        }

        #[doc = concat!("`POST ", $path, "/{id}/retry`.")]
        pub async fn retry(
            axum::extract::State(state): axum::extract::State<crate::AppState>,
            axum::extract::Path(id): axum::extract::Path<String>,
        ) -> Result<
            (axum::http::StatusCode, axum::Json<crate::domain::control::Queued>),
            crate::http::error::AppError,
        > {
            crate::http::routes::batches::retry_kind(&state, &id, $kind).await
        }

        #[doc = concat!("`POST ", $path, "/{id}/extend`: more seeds.")]
        pub async fn extend(
            axum::extract::State(state): axum::extract::State<crate::AppState>,
            axum::extract::Path(id): axum::extract::Path<String>,
            crate::http::extract::ApiJson(req): crate::http::extract::ApiJson<
                crate::domain::control::ExtendRequest,
            >,
        ) -> Result<
            (axum::http::StatusCode, axum::Json<crate::domain::control::Queued>),
            crate::http::error::AppError,
        > {
            crate::http::routes::batches::extend_kind(&state, &id, $kind, req).await
        }

        #[doc = concat!("`PATCH ", $path, "/{id}`: tags and note.")]
        pub async fn annotate(
            axum::extract::State(state): axum::extract::State<crate::AppState>,
            axum::extract::Path(id): axum::extract::Path<String>,
            crate::http::extract::ApiJson(req): crate::http::extract::ApiJson<
                crate::domain::control::AnnotateRequest,
            >,
        ) -> Result<axum::Json<crate::http::routes::batches::Annotations>, crate::http::error::AppError>
        {
            crate::http::routes::batches::annotate_kind(&state, &id, $kind, req).await
        }
    };
}
pub(crate) use batch_control_handlers;

batch_control_handlers!("batch", "/api/batches");
