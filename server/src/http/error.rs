//! One error type for the whole API, one JSON shape for every error answer:
//!
//! ```json
//! {"error": {"code": "invalid_field", "message": "must be > 0", "field": "time_limit_s"}}
//! ```
//!
//! `field` names what the client got wrong (a JSON path such as `scenario_spec.victims[1]`,
//! a query parameter, or `id` for a path parameter) and is `null` when no single field is
//! to blame. Internal errors are logged with their context and shown as a plain 500.
//! Errors produced outside our handlers (axum's 404/405, tower-http's 413 and 408) are
//! rewritten into the same shape by [`json_errors`].

use axum::Json;
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::Serialize;

use crate::app;
use crate::domain::error::DomainError;
use crate::store::StoreError;

/// `Retry-After` of a 503 answer, s.
pub const UNAVAILABLE_RETRY_AFTER_S: u64 = 2;
/// `Retry-After` of a 507 answer (the disk is full), s: freeing space takes a person.
pub const DISK_FULL_RETRY_AFTER_S: u64 = 30;

/// Everything a request can fail with.
#[derive(Debug, thiserror::Error)]
pub enum AppError {
    /// 400: the request cannot be parsed at all (JSON syntax, bad query parameter, bad id).
    #[error("{message}")]
    BadRequest {
        /// Machine-readable code (`invalid_json`, `invalid_parameter`).
        code: &'static str,
        /// What is wrong.
        message: String,
        /// The offending field, if one.
        field: Option<String>,
    },
    /// 422: well-formed, but a field has the wrong type, is unknown, missing or out of range.
    #[error("{field}: {message}")]
    Invalid {
        /// The offending field (JSON path).
        field: String,
        /// What is wrong with it.
        message: String,
    },
    /// 401: a mutating request without the configured token.
    #[error("missing or wrong API token")]
    Unauthorized,
    /// 404.
    #[error("{0}")]
    NotFound(String),
    /// 409: the request conflicts with the resource's state (finished mission, taken name).
    #[error("{message}")]
    Conflict {
        /// Machine-readable code (`already_finished`, `name_taken`, `not_finished`).
        code: &'static str,
        /// What conflicts.
        message: String,
    },
    /// 410: the resource existed and was deleted on purpose (a recording pruned by the
    /// retention policy).
    #[error("{0}")]
    Gone(String),
    /// 413.
    #[error("request body larger than {limit} bytes")]
    PayloadTooLarge {
        /// The configured limit.
        limit: usize,
    },
    /// 415: a body that is not `application/json`.
    #[error("expected Content-Type: application/json")]
    UnsupportedMediaType,
    /// 429: the queue is full; retry after the given seconds.
    #[error("queue full ({depth} of {capacity} queued); retry later")]
    QueueFull {
        /// Missions queued now.
        depth: usize,
        /// The capacity.
        capacity: usize,
        /// Suggested wait, s (the `Retry-After` header).
        retry_after_s: u64,
    },
    /// 429: too many heavy requests (frames, recordings, CSV) in flight; retry after the
    /// given seconds.
    #[error("{message}")]
    TooManyRequests {
        /// What is busy.
        message: String,
        /// Suggested wait, s (the `Retry-After` header).
        retry_after_s: u64,
    },
    /// 503: shutting down, or the database is unreachable.
    #[error("{0}")]
    Unavailable(String),
    /// 507: the disk holding the database (or the recordings' folder) is full; nothing
    /// was stored; retry after `Retry-After` s.
    #[error("{0}")]
    InsufficientStorage(String),
    /// 500: a bug or an I/O failure; details are logged, not shown.
    #[error(transparent)]
    Internal(#[from] anyhow::Error),
}

#[derive(Serialize)]
struct ErrorBody<'a> {
    error: ErrorDetail<'a>,
}

#[derive(Serialize)]
struct ErrorDetail<'a> {
    code: &'a str,
    message: String,
    field: Option<&'a str>,
}

impl AppError {
    /// 422 naming `field`.
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::Invalid {
            field: field.into(),
            message: message.into(),
        }
    }

    /// 400 for a query or path parameter.
    pub fn bad_parameter(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::BadRequest {
            code: "invalid_parameter",
            message: message.into(),
            field: Some(field.into()),
        }
    }

    /// The 410 of a mission whose recording the retention policy pruned (`None` if it
    /// was not).
    pub fn recording_pruned(record: &crate::domain::model::MissionRecord) -> Option<Self> {
        record.recording_pruned_notice().map(Self::Gone)
    }

    /// The field this error names, if any.
    pub fn field(&self) -> Option<&str> {
        match self {
            Self::BadRequest { field, .. } => field.as_deref(),
            Self::Invalid { field, .. } => Some(field),
            _ => None,
        }
    }

    /// HTTP status of this error.
    pub fn status(&self) -> StatusCode {
        match self {
            Self::BadRequest { .. } => StatusCode::BAD_REQUEST,
            Self::Invalid { .. } => StatusCode::UNPROCESSABLE_ENTITY,
            Self::Unauthorized => StatusCode::UNAUTHORIZED,
            Self::NotFound(_) => StatusCode::NOT_FOUND,
            Self::Conflict { .. } => StatusCode::CONFLICT,
            Self::Gone(_) => StatusCode::GONE,
            Self::PayloadTooLarge { .. } => StatusCode::PAYLOAD_TOO_LARGE,
            Self::UnsupportedMediaType => StatusCode::UNSUPPORTED_MEDIA_TYPE,
            Self::QueueFull { .. } => StatusCode::TOO_MANY_REQUESTS,
            Self::TooManyRequests { .. } => StatusCode::TOO_MANY_REQUESTS,
            Self::Unavailable(_) => StatusCode::SERVICE_UNAVAILABLE,
            Self::InsufficientStorage(_) => StatusCode::INSUFFICIENT_STORAGE,
            Self::Internal(_) => StatusCode::INTERNAL_SERVER_ERROR,
        }
    }

    fn code(&self) -> &'static str {
        match self {
            Self::BadRequest { code, .. } => code,
            Self::Invalid { .. } => "invalid_field",
            Self::Unauthorized => "unauthorized",
            Self::NotFound(_) => "not_found",
            Self::Conflict { code, .. } => code,
            Self::Gone(_) => "recording_pruned",
            Self::PayloadTooLarge { .. } => "payload_too_large",
            Self::UnsupportedMediaType => "unsupported_media_type",
            Self::QueueFull { .. } => "queue_full",
            Self::TooManyRequests { .. } => "too_many_requests",
            Self::Unavailable(_) => "unavailable",
            Self::InsufficientStorage(_) => "insufficient_storage",
            Self::Internal(_) => "internal",
        }
    }
}

impl From<StoreError> for AppError {
    fn from(e: StoreError) -> Self {
        match e {
            StoreError::QueueFull { depth, capacity } => AppError::QueueFull {
                depth,
                capacity,
                retry_after_s: 5,
            },
            StoreError::NameTaken(name) => AppError::Conflict {
                code: "name_taken",
                message: format!("a scenario named '{name}' already exists"),
            },
            StoreError::Conflict(message) => AppError::Conflict {
                code: "changed_meanwhile",
                message,
            },
            StoreError::Busy(e) => {
                tracing::warn!(error = %e, "database busy");
                AppError::Unavailable("database busy; retry shortly".into())
            }
            StoreError::DiskFull(e) => {
                tracing::warn!(error = %e, "a write failed: disk full");
                AppError::InsufficientStorage(DISK_FULL_MESSAGE.into())
            }
            StoreError::Io(e) => {
                tracing::warn!(error = %e, "a write failed: storage I/O error");
                AppError::Unavailable(format!(
                    "the database could not write its files (I/O error: {e}); nothing was \
                     stored; retry later"
                ))
            }
            other => AppError::Internal(anyhow::Error::new(other)),
        }
    }
}

/// The message of a 507 answered for a full disk.
pub const DISK_FULL_MESSAGE: &str = "the disk holding the database is full: nothing of this \
     request was stored; retry once space is freed (missions accepted before are kept and \
     run when it is)";

impl From<DomainError> for AppError {
    fn from(e: DomainError) -> Self {
        match e {
            DomainError::Malformed { message } => AppError::BadRequest {
                code: "invalid_json",
                message,
                field: None,
            },
            DomainError::Invalid { field, message } => AppError::Invalid { field, message },
            DomainError::NotFound(message) => AppError::NotFound(message),
            DomainError::Conflict { code, message } => AppError::Conflict { code, message },
        }
    }
}

impl From<app::Error> for AppError {
    fn from(e: app::Error) -> Self {
        match e {
            app::Error::Domain(e) => e.into(),
            app::Error::Store(e) => e.into(),
        }
    }
}

/// Build the JSON error response for a status, code, message and field.
pub fn error_response(
    status: StatusCode,
    code: &str,
    message: String,
    field: Option<&str>,
) -> Response {
    let body = ErrorBody {
        error: ErrorDetail {
            code,
            message,
            field,
        },
    };
    (status, Json(body)).into_response()
}

impl IntoResponse for AppError {
    fn into_response(self) -> Response {
        let status = self.status();
        let message = match &self {
            Self::Internal(e) => {
                tracing::error!(error = ?e, "internal error");
                "internal server error".to_string()
            }
            // The field is in its own member; the message need not repeat it.
            Self::Invalid { message, .. } => message.clone(),
            other => other.to_string(),
        };
        let mut resp = error_response(status, self.code(), message, self.field());
        if let Self::QueueFull { retry_after_s, .. } | Self::TooManyRequests { retry_after_s, .. } =
            self
        {
            resp.headers_mut()
                .insert(header::RETRY_AFTER, HeaderValue::from(retry_after_s));
        }
        // 503 is temporary (a database locked beyond the busy timeout, or a restart),
        // and so is 507 (a full disk, once space is freed): tell clients when to try
        // again rather than leave them guessing.
        let retry_after = match status {
            StatusCode::SERVICE_UNAVAILABLE => Some(UNAVAILABLE_RETRY_AFTER_S),
            StatusCode::INSUFFICIENT_STORAGE => Some(DISK_FULL_RETRY_AFTER_S),
            _ => None,
        };
        if let Some(s) = retry_after {
            resp.headers_mut()
                .insert(header::RETRY_AFTER, HeaderValue::from(s));
        }
        resp
    }
}

/// Middleware: give every error answer that is not already ours (axum's 404/405 and
/// rejections, tower-http's 413 and 408, `ServeDir`'s 404) the one JSON error shape.
pub async fn json_errors(resp: Response) -> Response {
    let status = resp.status();
    if !(status.is_client_error() || status.is_server_error()) {
        return resp;
    }
    let is_json = resp
        .headers()
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| v.starts_with("application/json"));
    if is_json {
        return resp;
    }
    let (parts, body) = resp.into_parts();
    // Keep the original text as the message when it is short (axum's rejections say
    // what was wrong, e.g. a missing WebSocket upgrade header).
    let text = axum::body::to_bytes(body, 4096)
        .await
        .ok()
        .and_then(|b| String::from_utf8(b.to_vec()).ok())
        .filter(|t| !t.trim().is_empty());
    let (code, default_message) = match status {
        StatusCode::NOT_FOUND => ("not_found", "no such route or resource"),
        StatusCode::METHOD_NOT_ALLOWED => {
            ("method_not_allowed", "method not allowed on this route")
        }
        StatusCode::PAYLOAD_TOO_LARGE => ("payload_too_large", "request body too large"),
        StatusCode::REQUEST_TIMEOUT => ("timeout", "request timed out"),
        StatusCode::UNSUPPORTED_MEDIA_TYPE => ("unsupported_media_type", "unsupported media type"),
        StatusCode::UNAUTHORIZED => ("unauthorized", "missing or wrong API token"),
        s if s.is_server_error() => ("internal", "internal server error"),
        _ => ("bad_request", "bad request"),
    };
    let message = text.unwrap_or_else(|| default_message.to_string());
    let mut out = error_response(status, code, message, None);
    // Keep headers such as `Allow` (405) and `Retry-After`.
    for (name, value) in parts.headers.iter() {
        if name != header::CONTENT_TYPE && name != header::CONTENT_LENGTH {
            out.headers_mut().insert(name.clone(), value.clone());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[tokio::test]
    async fn every_error_has_the_one_shape() {
        let resp = AppError::invalid("team", "unknown").into_response();
        assert_eq!(resp.status(), StatusCode::UNPROCESSABLE_ENTITY);
        let body = axum::body::to_bytes(resp.into_body(), 1 << 16)
            .await
            .unwrap();
        let v: serde_json::Value = serde_json::from_slice(&body).unwrap();
        assert_eq!(v["error"]["code"], "invalid_field");
        assert_eq!(v["error"]["field"], "team");
    }

    #[tokio::test]
    async fn queue_full_sets_retry_after() {
        let resp = AppError::QueueFull {
            depth: 3,
            capacity: 3,
            retry_after_s: 5,
        }
        .into_response();
        assert_eq!(resp.status(), StatusCode::TOO_MANY_REQUESTS);
        assert_eq!(resp.headers()[header::RETRY_AFTER], "5");
    }

    #[tokio::test]
    async fn unavailable_sets_retry_after() {
        let resp = AppError::Unavailable("database busy; retry shortly".into()).into_response();
        assert_eq!(resp.status(), StatusCode::SERVICE_UNAVAILABLE);
        assert_eq!(resp.headers()[header::RETRY_AFTER], "2");
    }

    #[tokio::test]
    async fn a_full_disk_is_507_with_retry_after_naming_the_cause() {
        let e: AppError = StoreError::DiskFull("database or disk is full".into()).into();
        let resp = e.into_response();
        assert_eq!(resp.status(), StatusCode::INSUFFICIENT_STORAGE);
        assert_eq!(resp.headers()[header::RETRY_AFTER], "30");
        let body = axum::body::to_bytes(resp.into_body(), 1 << 16)
            .await
            .unwrap();
        let v: serde_json::Value = serde_json::from_slice(&body).unwrap();
        assert_eq!(v["error"]["code"], "insufficient_storage");
        assert!(v["error"]["message"].as_str().unwrap().contains("disk"));
        let e: AppError = StoreError::Io("disk I/O error".into()).into();
        assert_eq!(e.status(), StatusCode::SERVICE_UNAVAILABLE);
    }

    #[tokio::test]
    async fn plain_errors_are_rewritten() {
        let plain = (StatusCode::METHOD_NOT_ALLOWED, "").into_response();
        let resp = json_errors(plain).await;
        assert_eq!(resp.status(), StatusCode::METHOD_NOT_ALLOWED);
        let body = axum::body::to_bytes(resp.into_body(), 1 << 16)
            .await
            .unwrap();
        let v: serde_json::Value = serde_json::from_slice(&body).unwrap();
        assert_eq!(v["error"]["code"], "method_not_allowed");
        assert!(v["error"]["field"].is_null());
    }
}
