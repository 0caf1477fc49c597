//! `/api/scenarios…`: the built-in and stored scenarios; store a custom one.

use axum::Json;
use axum::extract::{Path, State};
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::Serialize;
use sim_core::Scenario;

use crate::AppState;
use crate::app::scenarios;
use crate::domain::catalog;
use crate::domain::model::ScenarioBrief;
use crate::http::error::AppError;
use crate::http::extract::ApiJson;

/// `GET /api/scenarios` body.
#[derive(Serialize)]
pub struct ScenarioList {
    /// Built-ins first, then stored ones by name.
    pub scenarios: Vec<ScenarioBrief>,
}

/// `GET /api/scenarios`.
pub async fn list(State(state): State<AppState>) -> Result<Json<ScenarioList>, AppError> {
    let mut scenarios: Vec<ScenarioBrief> = catalog::builtin_names()
        .iter()
        .filter_map(|n| catalog::builtin(n))
        .map(|s| ScenarioBrief::of(&s, true))
        .collect();
    scenarios.extend(
        state
            .store
            .scenarios()
            .await?
            .iter()
            .map(|s| ScenarioBrief::of(s, false)),
    );
    Ok(Json(ScenarioList { scenarios }))
}

/// `GET /api/scenarios/{name}`: the full scenario.
pub async fn get(
    State(state): State<AppState>,
    Path(name): Path<String>,
) -> Result<Json<Scenario>, AppError> {
    match scenarios::lookup(state.store.as_ref(), &name).await? {
        Some((s, _)) => Ok(Json(s)),
        None => Err(AppError::NotFound(format!("no scenario '{name}'"))),
    }
}

/// `POST /api/scenarios`: validate and store → 201 + `Location`; 409 on a taken name.
pub async fn create(
    State(state): State<AppState>,
    ApiJson(s): ApiJson<Scenario>,
) -> Result<Response, AppError> {
    catalog::validate_client(&s, "")?;
    if catalog::builtin(&s.name).is_some() {
        return Err(AppError::Conflict {
            code: "name_taken",
            message: format!("'{}' is a built-in scenario", s.name),
        });
    }
    state.store.insert_scenario(&s).await?;
    Ok((
        StatusCode::CREATED,
        [(header::LOCATION, format!("/api/scenarios/{}", s.name))],
        Json(s),
    )
        .into_response())
}

/// Most parts of one import upload (a YAML, its image and the option fields).
const MAX_IMPORT_PARTS: usize = 16;

/// `POST /api/scenarios/import` (multipart): the site's files (parts with a file name) and
/// its options (text parts) → 201 + `Location`, the stored name, format and what was
/// skipped. Only translates: the parts go to `app::scenarios::import`.
pub async fn import(
    State(state): State<AppState>,
    mut form: axum::extract::Multipart,
) -> Result<Response, AppError> {
    let bad = |e: axum::extract::multipart::MultipartError| AppError::BadRequest {
        code: "invalid_multipart",
        message: format!("not a readable multipart/form-data body: {e}"),
        field: None,
    };
    let mut files = Vec::new();
    let mut fields = Vec::new();
    let mut parts = 0;
    while let Some(part) = form.next_field().await.map_err(bad)? {
        parts += 1;
        if parts > MAX_IMPORT_PARTS {
            return Err(AppError::Invalid {
                field: "file".into(),
                message: format!("more than {MAX_IMPORT_PARTS} parts"),
            });
        }
        let name = part.name().unwrap_or("").to_string();
        match part.file_name().map(str::to_string) {
            Some(file) => {
                let bytes = part.bytes().await.map_err(bad)?.to_vec();
                files.push(sim_core::scenario::import::Upload { name: file, bytes });
            }
            None => {
                let text = part.text().await.map_err(bad)?;
                fields.push((name, text));
            }
        }
    }
    let site = scenarios::import(state.store.as_ref(), files, &fields).await?;
    Ok((
        StatusCode::CREATED,
        [(header::LOCATION, format!("/api/scenarios/{}", site.name))],
        Json(site),
    )
        .into_response())
}
