//! `/healthz`, `/metrics` and `/openapi.yaml`.

use axum::extract::State;
use axum::http::header;
use axum::response::IntoResponse;

use crate::AppState;
use crate::http::error::AppError;

/// The API contract, served verbatim.
pub const OPENAPI_YAML: &str = include_str!("../../../../openapi.yaml");

/// `GET /healthz`: 200 while the service and its database answer (503 otherwise), with
/// the body `ok`, or `degraded: …` (one sentence: since when and why) while writes fail
/// for a full disk or an I/O error — the service is alive and answers reads, so a
/// liveness probe must not restart it (a restart frees no space).
pub async fn healthz(State(state): State<AppState>) -> Result<String, AppError> {
    state
        .store
        .queue_depth()
        .await
        .map_err(|e| AppError::Unavailable(format!("database unavailable: {e}")))?;
    Ok(
        match state.store.storage_health().and_then(|h| h.degraded()) {
            Some(d) => d.sentence(),
            None => "ok".into(),
        },
    )
}

/// `GET /metrics`: Prometheus text format.
pub async fn metrics(State(state): State<AppState>) -> Result<impl IntoResponse, AppError> {
    let depth = state.store.queue_depth().await?;
    state.metrics.queue_depth.set(depth as i64);
    state.metrics.running.set(state.workers.running() as i64);
    state
        .metrics
        .heavy_in_flight
        .set(state.heavy.in_flight() as i64);
    let recordings = state.store.recording_bytes().await?;
    state.metrics.recordings_bytes.set(recordings as i64);
    let database = state.store.database_bytes().await?;
    state.metrics.database_bytes.set(database as i64);
    let degraded = state
        .store
        .storage_health()
        .is_some_and(|h| h.degraded().is_some());
    state.metrics.storage_degraded.set(i64::from(degraded));
    Ok((
        [(
            header::CONTENT_TYPE,
            "text/plain; version=0.0.4; charset=utf-8",
        )],
        state.metrics.render(),
    ))
}

/// `GET /openapi.yaml`.
pub async fn openapi() -> impl IntoResponse {
    ([(header::CONTENT_TYPE, "application/yaml")], OPENAPI_YAML)
}
