//! The in-flight limit of heavy routes: replay frames, MCAP recordings and CSV exports
//! read or encode a whole recording or history, so at most `--max-heavy-requests` of them
//! are answered at once; one more gets 429 + `Retry-After` at once (it never queues),
//! while light routes (`GET /api/missions/{id}` and the rest) are not limited at all.
//!
//! A permit is held until the answer's body has been sent in full (or the client went
//! away), not only until the handler returns: a streamed body is where the work is.

use std::pin::Pin;
use std::sync::Arc;
use std::task::{Context, Poll};

use axum::body::{Body, Bytes, HttpBody};
use axum::extract::{Request, State};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use tokio::sync::{OwnedSemaphorePermit, Semaphore};

use crate::AppState;
use crate::http::error::AppError;

/// `Retry-After` of a 429 from a heavy route, s: these answers take a second or so.
pub const HEAVY_RETRY_AFTER_S: u64 = 1;

/// The permits of heavy requests (`--max-heavy-requests`).
#[derive(Clone)]
pub struct HeavyLimit {
    permits: Arc<Semaphore>,
    limit: usize,
}

impl HeavyLimit {
    /// At most `limit` heavy requests at once.
    pub fn new(limit: usize) -> Self {
        Self {
            permits: Arc::new(Semaphore::new(limit)),
            limit,
        }
    }

    /// Heavy requests being answered now.
    pub fn in_flight(&self) -> usize {
        self.limit - self.permits.available_permits()
    }
}

/// Middleware of the heavy routes: take a permit or answer 429 (`too_many_requests`,
/// `Retry-After: 1`); the permit goes with the answer's body.
pub async fn limit_heavy(State(state): State<AppState>, req: Request, next: Next) -> Response {
    let Ok(permit) = state.heavy.permits.clone().try_acquire_owned() else {
        state.metrics.heavy_rejected.inc();
        return AppError::TooManyRequests {
            message: format!(
                "{} heavy requests (frames, recordings, CSV) are being answered, this \
                 server's limit (--max-heavy-requests); retry shortly",
                state.heavy.limit
            ),
            retry_after_s: HEAVY_RETRY_AFTER_S,
        }
        .into_response();
    };
    let resp = next.run(req).await;
    resp.map(|body| {
        Body::new(PermitBody {
            body,
            _permit: permit,
        })
    })
}

/// A body that holds its request's permit until it is dropped (sent or abandoned).
struct PermitBody {
    body: Body,
    _permit: OwnedSemaphorePermit,
}

impl HttpBody for PermitBody {
    type Data = Bytes;
    type Error = axum::Error;

    fn poll_frame(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
    ) -> Poll<Option<Result<http_body::Frame<Bytes>, axum::Error>>> {
        Pin::new(&mut self.body).poll_frame(cx)
    }

    fn is_end_stream(&self) -> bool {
        self.body.is_end_stream()
    }

    fn size_hint(&self) -> http_body::SizeHint {
        self.body.size_hint()
    }
}
