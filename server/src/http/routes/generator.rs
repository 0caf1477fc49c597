//! `POST /api/generator`: a floor made by sim-core's generator, as a scenario, for a form
//! that launches a mission on it (`scenario_spec`): the same content and name a sweep's
//! `generator` gives (`generated-s0-r30-v3-a12`), nothing stored.

use axum::Json;
use sim_core::Scenario;

use crate::domain::sweeps::{GeneratorRequest, generated};
use crate::http::error::AppError;
use crate::http::extract::ApiJson;

/// `POST /api/generator`: the scenario of these generator parameters (422 naming
/// `rocks`, `victims` or `arena_size_m` when out of range).
pub async fn generate(ApiJson(req): ApiJson<GeneratorRequest>) -> Result<Json<Scenario>, AppError> {
    let params = req.params("").map_err(|e| match e {
        crate::domain::error::DomainError::Invalid { field, message } => {
            crate::domain::error::DomainError::invalid(field.trim_start_matches('.'), message)
        }
        e => e,
    })?;
    Ok(Json(generated(&params, None, true)))
}
