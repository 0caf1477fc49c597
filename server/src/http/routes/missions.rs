//! `/api/missions…`: submit, read, list, cancel, replay frames, CSV export.

use std::time::Duration;

use axum::Json;
use axum::extract::{Path, State};
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::Serialize;
use sim_core::{Detector, Team};

use uuid::Uuid;

use crate::AppState;
use crate::app::cancel::{self, MissionCancel};
use crate::app::submit;
use crate::domain::csv::{missions_csv, missions_csv_rows};
use crate::domain::model::{MissionFilter, MissionRequest, MissionStatus, MissionView};
use crate::domain::plan;
use crate::http::error::AppError;
use crate::http::extract::{ApiJson, QueryParams, parse_id};
use crate::http::routes::ensure_accepting;
use crate::store::StoreError;
use crate::store::{FramesBlob, frames};

/// Default page size of `GET /api/missions`.
pub const DEFAULT_LIMIT: usize = 50;
/// Largest page size.
pub const MAX_LIMIT: usize = 500;
/// How long `POST …/cancel` waits for a running mission to stop before answering 202.
pub const CANCEL_WAIT: Duration = Duration::from_secs(3);

/// Map a store error on enqueue, counting refusals.
pub fn enqueue_error(state: &AppState, e: StoreError) -> AppError {
    if matches!(e, StoreError::QueueFull { .. }) {
        state.metrics.rejected.inc();
    }
    e.into()
}

/// `POST /api/missions` → 202 + `Location` + the queued mission.
pub async fn create(
    State(state): State<AppState>,
    ApiJson(req): ApiJson<MissionRequest>,
) -> Result<Response, AppError> {
    ensure_accepting(&state)?;
    let mission = submit::build_mission(
        state.store.as_ref(),
        state.config.frame_rate,
        state.config.recording_budget(),
        req,
    )
    .await?;
    state
        .store
        .enqueue(
            None,
            std::slice::from_ref(&mission),
            state.config.queue_capacity,
        )
        .await
        .map_err(|e| enqueue_error(&state, e))?;
    state.metrics.accepted.inc();
    state.workers.wake();
    let location = format!("/api/missions/{}", mission.id);
    Ok(crate::http::routes::accepted(
        location,
        MissionView::from(plan::queued_record(&mission)),
    ))
}

/// `GET /api/missions/{id}`: the store's JSON answer (finished missions' answers are kept
/// by the read cache, [`crate::store::cache`]).
pub async fn get(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Response, AppError> {
    let id = parse_id(&id)?;
    let json = state
        .store
        .mission_json(id)
        .await?
        .ok_or_else(|| AppError::NotFound(format!("no mission {id}")))?;
    Ok(([(header::CONTENT_TYPE, "application/json")], json).into_response())
}

/// Parse the shared filters of the list and CSV routes.
pub fn parse_filter(q: &QueryParams) -> Result<MissionFilter, AppError> {
    let status = q
        .get("status")
        .map(|s| {
            MissionStatus::parse(s).ok_or_else(|| {
                AppError::bad_parameter(
                    "status",
                    format!("'{s}': expected one of queued, running, finished, failed, cancelled"),
                )
            })
        })
        .transpose()?;
    let batch = q.uuid("batch")?;
    Ok(MissionFilter {
        scenario: q.get("scenario").map(str::to_owned),
        team: q.parse::<Team>("team")?,
        detector: q.parse::<Detector>("detector")?,
        status,
        batch,
    })
}

/// `GET /api/missions` body.
#[derive(Serialize)]
pub struct MissionList {
    /// Newest first.
    pub missions: Vec<MissionView>,
    /// Pass as `next` for the following (older) page; null on the last page.
    pub next: Option<String>,
}

/// `GET /api/missions?scenario&team&detector&status&batch&limit&next`.
pub async fn list(
    State(state): State<AppState>,
    q: QueryParams,
) -> Result<Json<MissionList>, AppError> {
    q.check(&[
        "scenario", "team", "detector", "status", "batch", "limit", "next",
    ])?;
    let filter = parse_filter(&q)?;
    let limit = q.parse::<usize>("limit")?.unwrap_or(DEFAULT_LIMIT);
    if !(1..=MAX_LIMIT).contains(&limit) {
        return Err(AppError::bad_parameter(
            "limit",
            format!("must be 1 to {MAX_LIMIT}"),
        ));
    }
    let page = state
        .store
        .list(&filter, q.get("next"), limit)
        .await
        .map_err(|e| match e {
            StoreError::BadCursor => {
                AppError::bad_parameter("next", "not a cursor this API returned")
            }
            other => other.into(),
        })?;
    Ok(Json(MissionList {
        missions: page.missions.into_iter().map(MissionView::from).collect(),
        next: page.next,
    }))
}

/// Missions per page of a streamed `missions.csv`.
pub const CSV_PAGE: usize = 1_000;

/// `GET /api/missions.csv?scenario&team&detector&status&batch`: every matching mission,
/// oldest first, streamed a page of [`CSV_PAGE`] missions at a time (the first page is
/// read before answering, so a database error is still a proper error answer; one later
/// cuts the stream).
pub async fn csv(State(state): State<AppState>, q: QueryParams) -> Result<Response, AppError> {
    q.check(&["scenario", "team", "detector", "status", "batch"])?;
    let filter = parse_filter(&q)?;
    let (first, after) = state.store.missions_after(&filter, None, CSV_PAGE).await?;
    let more = first.len() == CSV_PAGE;
    let head = axum::body::Bytes::from(missions_csv(&first));
    let store = state.store.clone();
    let rest = futures::stream::unfold(more.then_some((store, filter, after)), |page| async move {
        let (store, filter, after) = page?;
        match store.missions_after(&filter, after, CSV_PAGE).await {
            Ok((missions, next)) => {
                let text = axum::body::Bytes::from(missions_csv_rows(&missions));
                let more = missions.len() == CSV_PAGE;
                Some((Ok(text), more.then_some((store, filter, next))))
            }
            Err(e) => {
                tracing::error!(error = %e, "reading missions for missions.csv failed midway");
                Some((Err(std::io::Error::other(e.to_string())), None))
            }
        }
    });
    let body = futures::StreamExt::fuse(futures::StreamExt::chain(
        futures::stream::once(async move { Ok::<_, std::io::Error>(head) }),
        rest,
    ));
    Ok(csv_response(
        axum::body::Body::from_stream(body),
        "missions.csv",
    ))
}

/// A `text/csv` attachment.
pub fn csv_response(body: impl Into<axum::body::Body>, filename: &str) -> Response {
    (
        [
            (header::CONTENT_TYPE, "text/csv; charset=utf-8".to_string()),
            (
                header::CONTENT_DISPOSITION,
                format!("attachment; filename=\"{filename}\""),
            ),
        ],
        body.into(),
    )
        .into_response()
}

/// `POST /api/missions/{id}/cancel`: a queued mission is cancelled at once (200); a
/// running one is asked to stop, and the answer waits up to 3 s for it (200 once
/// cancelled, 202 if it is still stopping). 409 when already finished.
pub async fn cancel(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Response, AppError> {
    let id = parse_id(&id)?;
    match cancel::mission(state.store.as_ref(), id).await? {
        MissionCancel::Cancelled(rec) => {
            let view = MissionView::from(*rec);
            state.hub.finish_mission(id, &view);
            state
                .metrics
                .finished
                .with_label_values(&["cancelled"])
                .inc();
            Ok((StatusCode::OK, Json(view)).into_response())
        }
        MissionCancel::Requested => {
            state.workers.signal_cancel(id);
            let deadline = tokio::time::Instant::now() + CANCEL_WAIT;
            loop {
                let rec = state
                    .store
                    .mission(id)
                    .await?
                    .ok_or_else(|| AppError::NotFound(format!("no mission {id}")))?;
                if rec.status.is_terminal() || tokio::time::Instant::now() >= deadline {
                    let code = if rec.status.is_terminal() {
                        StatusCode::OK
                    } else {
                        StatusCode::ACCEPTED
                    };
                    return Ok((code, Json(MissionView::from(rec))).into_response());
                }
                tokio::time::sleep(Duration::from_millis(20)).await;
            }
        }
    }
}

/// The stored recording of a finished mission: 409 while queued or running; 404 when it
/// never ran (failed, or cancelled while queued); 410 when the retention policy pruned it.
async fn recorded(state: &AppState, id: Uuid) -> Result<FramesBlob, AppError> {
    recording_of(state, id).await?.map_err(|status| {
        AppError::NotFound(format!(
            "mission {id} recorded no frames ({})",
            status.api_name()
        ))
    })
}

/// The stored recording of an ended mission, or `Err(status)` when it ended without
/// recording anything (failed, or cancelled while queued). 404 for an unknown mission,
/// 410 when the retention policy pruned its recording, 409 while queued or running.
async fn recording_of(
    state: &AppState,
    id: Uuid,
) -> Result<Result<FramesBlob, MissionStatus>, AppError> {
    if let Some(blob) = state.store.frames(id).await? {
        return Ok(Ok(blob));
    }
    let rec = state
        .store
        .mission(id)
        .await?
        .ok_or_else(|| AppError::NotFound(format!("no mission {id}")))?;
    if let Some(pruned) = AppError::recording_pruned(&rec) {
        return Err(pruned);
    }
    if rec.status.is_terminal() {
        Ok(Err(rec.status))
    } else {
        Err(AppError::Conflict {
            code: "not_finished",
            message: format!(
                "mission {id} is {}; frames are stored when it ends (watch it live instead)",
                rec.status.api_name()
            ),
        })
    }
}

/// Largest `every` of `GET …/frames`.
pub const MAX_FRAME_STRIDE: usize = 1_000_000;

/// The optional window of `GET …/frames`: `from_s`, `to_s` (simulated seconds, finite,
/// ≥ 0) and `every` (1 to [`MAX_FRAME_STRIDE`]).
fn frames_window(q: &QueryParams) -> Result<frames::Window, AppError> {
    q.check(&["from_s", "to_s", "every"])?;
    let time = |name: &str| -> Result<Option<f64>, AppError> {
        match q.parse::<f64>(name)? {
            Some(t) if !(t.is_finite() && t >= 0.0) => Err(AppError::bad_parameter(
                name,
                "must be a finite number of simulated seconds ≥ 0",
            )),
            t => Ok(t),
        }
    };
    // `to_s` before `from_s` is an empty window, not an error.
    let (from_s, to_s) = (time("from_s")?, time("to_s")?);
    let every = match q.parse::<usize>("every")? {
        None => 1,
        Some(n) if (1..=MAX_FRAME_STRIDE).contains(&n) => n,
        Some(_) => {
            return Err(AppError::bad_parameter(
                "every",
                format!("must be 1 to {MAX_FRAME_STRIDE}"),
            ));
        }
    };
    Ok(frames::Window {
        from_s,
        to_s,
        every,
    })
}

/// `GET /api/missions/{id}/frames?from_s&to_s&every`: the recorded frames and events of a
/// finished mission, decoded from the stored blob (see [`frames`](crate::store::frames)),
/// or the part of them the window selects; streamed as it is decoded.
pub async fn frames(
    State(state): State<AppState>,
    Path(id): Path<String>,
    q: QueryParams,
) -> Result<Response, AppError> {
    let id = parse_id(&id)?;
    let window = frames_window(&q)?;
    let blob = recorded(&state, id).await?;
    frames::check_encoding(&blob)
        .map_err(|e| AppError::Internal(anyhow::anyhow!("frames of {id}: {e}")))?;
    Ok((
        [(header::CONTENT_TYPE, "application/json")],
        streamed_replay(id, blob, window),
    )
        .into_response())
}

/// Chunks of JSON a streamed replay keeps queued for a slow client (each about
/// [`frames::STREAM_CHUNK_BYTES`]): the decoder waits when they are all unsent.
const REPLAY_CHUNKS_QUEUED: usize = 4;

/// The replay document of `blob` as a streamed body: decoded on a blocking thread (CPU
/// work stays off the executor) a chunk at a time into a bounded channel, so a download
/// holds the compressed blob and a few chunks, never the whole document; the decoder
/// stops when the client goes away. A blob damaged midway ends the body with an error
/// (the client sees a cut connection rather than a short document).
fn streamed_replay(id: Uuid, blob: FramesBlob, window: frames::Window) -> axum::body::Body {
    let (tx, rx) = tokio::sync::mpsc::channel::<std::io::Result<Vec<u8>>>(REPLAY_CHUNKS_QUEUED);
    tokio::task::spawn_blocking(move || {
        let sent =
            frames::stream_window(&blob, &window, |chunk| tx.blocking_send(Ok(chunk)).is_ok());
        match sent {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {}
            Err(e) => {
                tracing::error!(mission = %id, error = %e, "decoding frames failed midway");
                let _ = tx.blocking_send(Err(e));
            }
        }
    });
    // Fused: the compression layer may poll again after the end.
    let chunks = futures::StreamExt::fuse(futures::stream::unfold(rx, |mut rx| async move {
        rx.recv().await.map(|chunk| (chunk, rx))
    }));
    axum::body::Body::from_stream(chunks)
}

/// `GET /api/missions/{id}/events` body.
#[derive(Serialize)]
pub struct MissionEvents {
    /// The mission.
    pub mission_id: Uuid,
    /// Its recorded events, in time order.
    pub events: Vec<sim_core::Event>,
}

/// `GET /api/missions/{id}/events`: the recorded events of an ended mission (detections,
/// radio messages, phase changes, arrivals, collisions), without the frames; an empty list
/// for a mission that ended without running (failed, or cancelled while queued).
pub async fn events(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<MissionEvents>, AppError> {
    let id = parse_id(&id)?;
    let Ok(blob) = recording_of(&state, id).await? else {
        return Ok(Json(MissionEvents {
            mission_id: id,
            events: Vec::new(),
        }));
    };
    let events = tokio::task::spawn_blocking(move || frames::decode_events(&blob))
        .await
        .map_err(|e| AppError::Internal(anyhow::anyhow!("decoding events of {id}: {e}")))?
        .map_err(|e| AppError::Internal(anyhow::anyhow!("decoding events of {id}: {e}")))?;
    Ok(Json(MissionEvents {
        mission_id: id,
        events,
    }))
}
