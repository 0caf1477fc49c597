//! `/api/comparisons` and `/api/comparisons.csv`.

use axum::Json;
use axum::extract::State;
use axum::response::Response;
use serde::Serialize;
use sim_core::Detector;

use crate::AppState;
use crate::domain::comparisons::{ComparisonGroup, compare, comparisons_csv};
use crate::http::error::AppError;
use crate::http::extract::QueryParams;
use crate::http::routes::missions::csv_response;
use crate::store::ResultFilter;

fn filter(q: &QueryParams) -> Result<ResultFilter, AppError> {
    q.check(&["scenario", "detector", "batch"])?;
    let batch = q.uuid("batch")?;
    Ok(ResultFilter {
        scenario: q.get("scenario").map(str::to_owned),
        detector: q.parse::<Detector>("detector")?,
        batch,
    })
}

/// `GET /api/comparisons` body.
#[derive(Serialize)]
pub struct Comparisons {
    /// One group per scenario × detector with results, sorted.
    pub groups: Vec<ComparisonGroup>,
}

/// `GET /api/comparisons?scenario&detector&batch`.
pub async fn get(
    State(state): State<AppState>,
    q: QueryParams,
) -> Result<Json<Comparisons>, AppError> {
    let f = filter(&q)?;
    let results = state.store.results(&f).await?;
    Ok(Json(Comparisons {
        groups: compare(results),
    }))
}

/// `GET /api/comparisons.csv?scenario&detector&batch`: one row per group × team.
pub async fn csv(State(state): State<AppState>, q: QueryParams) -> Result<Response, AppError> {
    let f = filter(&q)?;
    let results = state.store.results(&f).await?;
    Ok(csv_response(
        comparisons_csv(&compare(results)),
        "comparisons.csv",
    ))
}
