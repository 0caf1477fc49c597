//! The internal live endpoint of a node that runs workers on a shared database:
//! `GET /internal/live/{id}` (WebSocket) streams what this process's viewers of the
//! mission get — first a [`RelaySnapshot`] (latest frame and events so far), then every
//! frame, event and the result as the same JSON texts — for the API nodes' relays.
//!
//! It is internal: API nodes reach it at the URL the node announced, on the private
//! network between the nodes. With `--api-token` it answers only requests bearing that
//! token (API nodes send theirs: give every node the same one), as a `--private`
//! service's reads. It closes with 1012 (service restart) when the mission does not run
//! here (any more), and the relay then looks again.

use axum::Router;
use axum::extract::ws::{CloseFrame, Message, Utf8Bytes, WebSocket, WebSocketUpgrade, close_code};
use axum::extract::{Path, State};
use axum::http::HeaderMap;
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use tokio::sync::broadcast::error::RecvError;
use uuid::Uuid;

use super::RelaySnapshot;
use crate::AppState;
use crate::http::error::AppError;
use crate::live::LiveKind;

/// The endpoint's route, for the router of any node that runs workers.
pub fn router() -> Router<AppState> {
    Router::new().route("/internal/live/{id}", get(upgrade))
}

/// The router of a worker-only node: the endpoint, `/healthz` and `/metrics` (its
/// workers' counters and histograms: what it ran, how fast; with `--private` and
/// `--api-token` the metrics need the token, as on an API node).
pub fn worker_node_router(state: AppState) -> Router {
    router()
        .route("/healthz", get(crate::http::routes::ops::healthz))
        .route("/metrics", get(crate::http::routes::ops::metrics))
        .layer(axum::middleware::from_fn_with_state(
            state.clone(),
            crate::http::auth::require_token,
        ))
        .with_state(state)
}

/// The WebSocket URL of mission `id` on the node whose announced base URL is `base`
/// (`http://host:port` or `https://…`).
pub fn url(base: &str, id: Uuid) -> anyhow::Result<String> {
    let base = base.trim_end_matches('/');
    let ws = if let Some(rest) = base.strip_prefix("http://") {
        format!("ws://{rest}")
    } else if let Some(rest) = base.strip_prefix("https://") {
        format!("wss://{rest}")
    } else {
        anyhow::bail!("announced live URL '{base}' is not http:// or https://");
    };
    Ok(format!("{ws}/internal/live/{id}"))
}

async fn upgrade(
    State(state): State<AppState>,
    Path(id): Path<String>,
    headers: HeaderMap,
    ws: WebSocketUpgrade,
) -> Response {
    if let Some(token) = state.config.api_token.as_deref() {
        let given = crate::http::auth::bearer_of(&headers);
        if !given.is_some_and(|g| crate::http::auth::token_matches(g.as_bytes(), token.as_bytes()))
        {
            return AppError::Unauthorized.into_response();
        }
    }
    let id = Uuid::parse_str(&id).ok();
    ws.on_upgrade(move |socket| async move {
        if let Some(id) = id {
            if let Err(e) = stream(&state, id, socket).await {
                tracing::debug!(mission = %id, error = %e, "relay connection ended");
            }
            state.hub.release(id);
        }
    })
}

async fn close(socket: &mut WebSocket, code: u16, reason: &'static str) -> Result<(), axum::Error> {
    socket
        .send(Message::Close(Some(CloseFrame {
            code,
            reason: Utf8Bytes::from_static(reason),
        })))
        .await
}

async fn stream(state: &AppState, id: Uuid, mut socket: WebSocket) -> Result<(), axum::Error> {
    let channel = state.hub.channel(id);
    if !channel.is_running() {
        return close(&mut socket, close_code::RESTART, "mission not running here").await;
    }
    let (mut rx, snap) = channel.join();
    drop(channel);
    let first = serde_json::to_string(&RelaySnapshot {
        frame: snap.frame,
        events: snap.events,
    })
    .map_err(axum::Error::new)?;
    socket.send(Message::Text(Utf8Bytes::from(first))).await?;
    let mut shutdown = state.shutdown.clone();
    loop {
        tokio::select! {
            msg = rx.recv() => match msg {
                Ok(m) if m.seq <= snap.seq => {}
                Ok(m) => {
                    let last = m.kind == LiveKind::Result;
                    socket.send(Message::Text(m.text)).await?;
                    if last {
                        return close(&mut socket, close_code::NORMAL, "mission finished").await;
                    }
                }
                // The relay fell behind: its viewers skip these, as local ones would.
                Err(RecvError::Lagged(n)) => state.metrics.lagged.inc_by(n),
                Err(RecvError::Closed) => {
                    return close(&mut socket, close_code::RESTART, "mission left this node").await;
                }
            },
            _ = shutdown.changed() => {
                return close(&mut socket, close_code::AWAY, "node shutting down").await;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn announced_urls_become_websocket_urls_or_are_refused() {
        let id = Uuid::nil();
        let tail = format!("/internal/live/{id}");
        assert_eq!(
            url("http://w1:8090", id).unwrap(),
            format!("ws://w1:8090{tail}")
        );
        assert_eq!(url("https://w1/", id).unwrap(), format!("wss://w1{tail}"));
        let err = url("ftp://w1", id).unwrap_err().to_string();
        assert!(err.contains("not http:// or https://"), "{err}");
    }
}
