//! The HTTP edge: the [`router`] with its layers, the one error shape ([`error`]),
//! extractors that name the bad field ([`extract`]), the API token and CORS ([`auth`]),
//! the in-flight limit of heavy routes ([`heavy`]),
//! and the handlers ([`routes`]), one file per resource, which only translate between
//! HTTP and the domain ([`crate::domain`]) and the store.

use std::time::Duration;

use axum::Router;
use axum::extract::{DefaultBodyLimit, Request};
use axum::http::StatusCode;
use axum::middleware;
use axum::routing::{get, post};
use tower_http::compression::CompressionLayer;
use tower_http::compression::predicate::{NotForContentType, Predicate};
use tower_http::limit::RequestBodyLimitLayer;
use tower_http::request_id::{MakeRequestUuid, PropagateRequestIdLayer, SetRequestIdLayer};
use tower_http::services::ServeDir;
use tower_http::timeout::TimeoutLayer;
use tower_http::trace::{DefaultOnResponse, TraceLayer};

use crate::AppState;
use crate::http::error::json_errors;
use crate::http::routes::{
    batches, comparisons, generator, live, missions, ops, reports, scenarios, sweeps,
};

pub mod auth;
pub mod error;
pub mod extract;
pub mod heavy;
pub mod routes;

/// Build the whole HTTP service on `state`: the API, `/healthz`, `/metrics`,
/// `/openapi.yaml` and the dashboard (`ServeDir` of the static directory at `/`).
///
/// Layers, outermost first: request id (`x-request-id`, set when absent and echoed),
/// tracing (one span per request with its id), compression (gzip), the JSON error shape
/// for every error answer below it, timeout (408), body limit (413), the API-token check
/// ([`crate::auth`]); CORS around all of it when configured. The heavy routes (frames,
/// events, the MCAP recording, the CSV exports) also hold a permit of [`heavy`] each.
pub fn router(state: AppState) -> Router {
    let static_dir =
        ServeDir::new(state.config.dashboard_dir()).append_index_html_on_directories(true);
    let timeout = Duration::from_secs_f64(state.config.request_timeout_s);
    let limit = state.config.max_body_bytes;
    // Heavy routes hold one of `--max-heavy-requests` permits while they answer.
    let heavy = || middleware::from_fn_with_state(state.clone(), heavy::limit_heavy);
    let app = Router::new()
        .route("/api/missions", post(missions::create).get(missions::list))
        .route(
            "/api/missions.csv",
            get(missions::csv).route_layer(heavy()),
        )
        .route("/api/missions/{id}", get(missions::get))
        .route("/api/missions/{id}/cancel", post(missions::cancel))
        .route(
            "/api/missions/{id}/frames",
            get(missions::frames).route_layer(heavy()),
        )
        .route(
            "/api/missions/{id}/events",
            get(missions::events).route_layer(heavy()),
        )
        .route("/api/missions/{id}/live", get(live::live))
        .route(
            "/api/missions/{id}/recording.mcap",
            get(crate::recording::http::recording).route_layer(heavy()),
        )
        .route("/api/batches", post(batches::create).get(batches::list))
        .route("/api/batches/{id}", get(batches::get).patch(batches::annotate))
        .route("/api/batches/{id}/layouts/{index}", get(batches::layout))
        .route("/api/batches/{id}/cancel", post(batches::cancel))
        .route("/api/batches/{id}/retry", post(batches::retry))
        .route("/api/batches/{id}/extend", post(batches::extend))
        .route("/api/sweeps", post(sweeps::create).get(sweeps::list))
        .route("/api/sweeps/preview", post(sweeps::preview))
        .route("/api/sweeps/{id}", get(sweeps::get).patch(sweeps::annotate))
        .route("/api/sweeps/{id}/points.csv", get(sweeps::csv))
        .route("/api/sweeps/{id}/points/{index}", get(sweeps::point))
        .route("/api/sweeps/{id}/cancel", post(sweeps::cancel))
        .route("/api/sweeps/{id}/retry", post(sweeps::retry))
        .route("/api/sweeps/{id}/extend", post(sweeps::extend))
        .route("/api/reports", post(reports::create).get(reports::list))
        .route("/api/reports/preview", post(reports::preview))
        .route("/api/reports/{id}", get(reports::get).patch(reports::annotate))
        .route("/api/reports/{id}/site", get(reports::site))
        .route("/api/reports/{id}/cancel", post(reports::cancel))
        .route("/api/reports/{id}/retry", post(reports::retry))
        .route("/api/reports/{id}/extend", post(reports::extend))
        .route("/api/comparisons", get(comparisons::get))
        .route(
            "/api/comparisons.csv",
            get(comparisons::csv).route_layer(heavy()),
        )
        .route("/api/scenarios", get(scenarios::list).post(scenarios::create))
        .route("/api/scenarios/import", post(scenarios::import))
        .route("/api/scenarios/{name}", get(scenarios::get))
        .route("/api/generator", post(generator::generate))
        .route("/healthz", get(ops::healthz))
        .route("/metrics", get(ops::metrics))
        .route("/openapi.yaml", get(ops::openapi))
        .fallback_service(static_dir)
        .layer(middleware::from_fn_with_state(
            state.clone(),
            crate::http::auth::require_token,
        ))
        .layer(DefaultBodyLimit::max(limit))
        .layer(RequestBodyLimitLayer::new(limit))
        .layer(TimeoutLayer::with_status_code(StatusCode::REQUEST_TIMEOUT, timeout))
        .layer(middleware::map_response(json_errors))
        // Not the MCAP recordings (zstd already, and served in ranges).
        .layer(CompressionLayer::new().compress_when(
            tower_http::compression::DefaultPredicate::new().and(NotForContentType::const_new(
                crate::recording::http::CONTENT_TYPE,
            )),
        ))
        .layer(
            TraceLayer::new_for_http().make_span_with(|req: &Request| {
                let id = req
                    .headers()
                    .get("x-request-id")
                    .and_then(|v| v.to_str().ok())
                    .unwrap_or("-");
                tracing::info_span!("request", method = %req.method(), uri = %req.uri(), request_id = %id)
            })
            // The access log: one INFO line per answer (status, latency) in the span
            // above, so every line carries the request id.
            .on_response(DefaultOnResponse::new().level(tracing::Level::INFO)),
        )
        .layer(PropagateRequestIdLayer::x_request_id())
        .layer(SetRequestIdLayer::x_request_id(MakeRequestUuid))
        .with_state(state.clone());
    // CORS only when configured (`--cors-origin`); outermost, so that error answers
    // (401, 413, 429) carry the headers too and a browser can read them.
    match crate::http::auth::cors_layer(&state.config) {
        Some(cors) => app.layer(cors),
        None => app,
    }
}
