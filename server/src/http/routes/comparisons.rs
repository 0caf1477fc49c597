//! `/api/comparisons` and `/api/comparisons.csv`.

use axum::Json;
use axum::extract::State;
use axum::response::Response;
use serde::Serialize;
use sim_core::Detector;

use crate::AppState;
use crate::domain::comparisons::{ComparisonGroup, Versions, compare};
use crate::domain::csv::comparisons_csv;
use crate::http::error::AppError;
use crate::http::extract::QueryParams;
use crate::http::routes::missions::csv_response;
use crate::store::ResultFilter;

/// The store's filter, and the versions to keep.
fn filter(q: &QueryParams) -> Result<(ResultFilter, Versions), AppError> {
    q.check(&["scenario", "detector", "batch", "version"])?;
    let batch = q.uuid("batch")?;
    let versions = match q.get("version") {
        None => Versions::Current,
        Some("any") => Versions::Any,
        Some("") => {
            return Err(AppError::bad_parameter(
                "version",
                "must name a sim-core version, or `any`",
            ));
        }
        Some(v) => Versions::Only(v.to_owned()),
    };
    Ok((
        ResultFilter {
            scenario: q.get("scenario").map(str::to_owned),
            detector: q.parse::<Detector>("detector")?,
            batch,
        },
        versions,
    ))
}

/// The comparison groups of the results the query selects. A `scenario` selects the
/// groups of that name, the layouts of its floor among them (their runs are stored under
/// the layouts' own names, `{scenario}.L…`, and grouped under the base's).
async fn groups(state: &AppState, q: &QueryParams) -> Result<Vec<ComparisonGroup>, AppError> {
    let (mut f, versions) = filter(q)?;
    let scenario = f.scenario.take();
    let mut results = state.store.results(&f).await?;
    if let Some(name) = &scenario {
        results.retain(|r| {
            r.scenario == *name
                || sim_core::scenario::layout_family(&r.scenario).is_some_and(|(b, _)| b == name)
        });
    }
    Ok(compare(versions.select(results)))
}

/// `GET /api/comparisons` body.
#[derive(Serialize)]
pub struct Comparisons {
    /// One group per scenario content × version × protocol with results, sorted.
    pub groups: Vec<ComparisonGroup>,
}

/// `GET /api/comparisons?scenario&detector&batch&version`.
pub async fn get(
    State(state): State<AppState>,
    q: QueryParams,
) -> Result<Json<Comparisons>, AppError> {
    Ok(Json(Comparisons {
        groups: groups(&state, &q).await?,
    }))
}

/// `GET /api/comparisons.csv?scenario&detector&batch&version`: one row per group × team.
pub async fn csv(State(state): State<AppState>, q: QueryParams) -> Result<Response, AppError> {
    Ok(csv_response(
        comparisons_csv(&groups(&state, &q).await?),
        "comparisons.csv",
    ))
}
