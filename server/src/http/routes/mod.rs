//! The API's handlers, one module per resource; the [`router`](crate::http::router) puts
//! them on their paths.

use crate::AppState;
use crate::http::error::AppError;

pub mod batches;
pub mod comparisons;
pub mod generator;
pub mod live;
pub mod missions;
pub mod ops;
pub mod reports;
pub mod scenarios;
pub mod sweeps;

/// Refuse new work while shutting down (503).
pub(crate) fn ensure_accepting(state: &AppState) -> Result<(), AppError> {
    if *state.shutdown.borrow() {
        return Err(AppError::Unavailable(
            "shutting down; not accepting missions".into(),
        ));
    }
    Ok(())
}

/// 202 Accepted with `Location: location` and `body`: what every create answers (a
/// mission, a batch, a sweep, a report), stored before the answer.
pub(crate) fn accepted(location: String, body: impl serde::Serialize) -> axum::response::Response {
    use axum::response::IntoResponse;
    (
        axum::http::StatusCode::ACCEPTED,
        [(axum::http::header::LOCATION, location)],
        axum::Json(body),
    )
        .into_response()
}
