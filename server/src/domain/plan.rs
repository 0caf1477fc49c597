//! Requests parsed into validated plans: a mission request or a batch request becomes the
//! missions the queue stores, every default filled in and every field checked (mission
//! options by sim-core's one validator, [`sim_core::MissionOptions::validate`], through
//! [`CommonOptions::parse`](crate::domain::model::CommonOptions::parse)). Handlers call these and only translate HTTP around them.

use sim_core::{Scenario, Team};
use uuid::Uuid;

use crate::domain::budget::{self, RecordingBudget};
use crate::domain::catalog;
use crate::domain::model::{
    BatchRequest, BatchSpec, CommonOptions, MAX_BATCH_MISSIONS, MissionRecord, MissionRequest,
    MissionSpec, MissionStatus, NewBatch, NewMission, now_ms, parse_pace, random_seed,
};
use crate::http::error::AppError;
use crate::store::MissionStore;

/// Resolve and validate a single-mission request (`POST /api/missions`) into what the queue stores.
pub async fn build_mission(
    store: &dyn MissionStore,
    default_frame_rate: f64,
    budget: RecordingBudget,
    req: MissionRequest,
) -> Result<NewMission, AppError> {
    let common = req.options(default_frame_rate)?;
    let (name, inline) = match (req.scenario, req.scenario_spec) {
        (Some(_), Some(_)) => {
            return Err(AppError::invalid(
                "scenario_spec",
                "give either `scenario` (a name) or `scenario_spec` (inline), not both",
            ));
        }
        (None, None) => {
            return Err(AppError::invalid(
                "scenario",
                "required: a built-in or stored scenario name (or give `scenario_spec`)",
            ));
        }
        (Some(name), None) => {
            let scenario = catalog::require(store, &name, "scenario").await?;
            check_recording_budget(budget, &[(&scenario, req.team)], &common)?;
            (name, None)
        }
        (None, Some(spec)) => {
            catalog::validate_client(&spec, "scenario_spec")?;
            if let Some((known, _)) = catalog::lookup(store, &spec.name).await?
                && known != spec
            {
                return Err(AppError::invalid(
                    "scenario_spec.name",
                    format!(
                        "'{}' names another scenario; rename the inline one so results are not mixed",
                        spec.name
                    ),
                ));
            }
            check_recording_budget(budget, &[(&spec, req.team)], &common)?;
            (spec.name.clone(), Some(spec))
        }
    };
    let pace = parse_pace(req.pace)?;
    let seed = req.seed.unwrap_or_else(random_seed);
    Ok(NewMission {
        id: Uuid::now_v7(),
        batch_id: None,
        priority: 1,
        spec: MissionSpec::new(name, req.team, seed, &common, pace),
        scenario_spec: inline,
        created_at: now_ms(),
    })
}

/// The record of a mission just accepted (what `POST /api/missions` answers).
pub fn queued_record(m: &NewMission) -> MissionRecord {
    MissionRecord {
        id: m.id,
        batch_id: m.batch_id,
        status: MissionStatus::Queued,
        spec: m.spec.clone(),
        inline_scenario: m.scenario_spec.is_some(),
        sim_time_s: 0.0,
        attempts: 0,
        cancel_requested: false,
        created_at: m.created_at,
        started_at: None,
        finished_at: None,
        error: None,
        result: None,
        recording_pruned_at: None,
    }
}

/// Expand and validate a batch request (`POST /api/batches`) into its missions,
/// seed-major.
pub async fn build_batch(
    store: &dyn MissionStore,
    default_frame_rate: f64,
    budget: RecordingBudget,
    req: BatchRequest,
) -> Result<(NewBatch, Vec<NewMission>), AppError> {
    let common = req.options(default_frame_rate)?;
    let (scenarios, field) = match (req.scenario, req.scenarios) {
        (Some(_), Some(_)) => {
            return Err(AppError::invalid(
                "scenarios",
                "give either `scenario` or `scenarios`, not both",
            ));
        }
        (None, None) => {
            return Err(AppError::invalid(
                "scenarios",
                "required: one or more scenario names",
            ));
        }
        (Some(s), None) => (vec![s], "scenario"),
        (None, Some(v)) => (v, "scenarios"),
    };
    if scenarios.is_empty() {
        return Err(AppError::invalid(
            "scenarios",
            "must name at least one scenario",
        ));
    }
    let mut resolved = Vec::with_capacity(scenarios.len());
    for (i, name) in scenarios.iter().enumerate() {
        let f = if field == "scenario" {
            "scenario".to_string()
        } else {
            format!("scenarios[{i}]")
        };
        if scenarios[..i].contains(name) {
            return Err(AppError::invalid(f, format!("'{name}' is listed twice")));
        }
        resolved.push(catalog::require(store, name, &f).await?);
    }
    let teams = req.teams.unwrap_or_else(|| Team::ALL.to_vec());
    if teams.is_empty() {
        return Err(AppError::invalid("teams", "must name at least one team"));
    }
    for (i, t) in teams.iter().enumerate() {
        if teams[..i].contains(t) {
            return Err(AppError::invalid(
                format!("teams[{i}]"),
                format!("'{t}' is listed twice"),
            ));
        }
    }
    let per_seed = scenarios.len() * teams.len();
    let max_seeds = MAX_BATCH_MISSIONS / per_seed;
    let seeds: Vec<u64> = match (req.seeds, req.count) {
        (Some(_), Some(_)) => {
            return Err(AppError::invalid(
                "count",
                "give either `seeds` or `count` (with `seed_start`), not both",
            ));
        }
        (Some(_), None) if req.seed_start.is_some() => {
            return Err(AppError::invalid(
                "seed_start",
                "only with `count`, not with `seeds`",
            ));
        }
        (None, None) => {
            return Err(AppError::invalid(
                "count",
                "required: a number of seeds (or give `seeds`)",
            ));
        }
        (Some(seeds), None) => {
            if seeds.is_empty() {
                return Err(AppError::invalid("seeds", "must hold at least one seed"));
            }
            if seeds.len() > max_seeds {
                return Err(AppError::invalid(
                    "seeds",
                    format!(
                        "{} seeds × {per_seed} scenario-team pairs exceeds {MAX_BATCH_MISSIONS} missions",
                        seeds.len()
                    ),
                ));
            }
            for (i, s) in seeds.iter().enumerate() {
                if seeds[..i].contains(s) {
                    return Err(AppError::invalid(
                        format!("seeds[{i}]"),
                        format!("seed {s} is listed twice"),
                    ));
                }
            }
            seeds
        }
        (None, Some(count)) => {
            if count == 0 || count as usize > max_seeds {
                return Err(AppError::invalid(
                    "count",
                    format!(
                        "must be 1 to {max_seeds} ({MAX_BATCH_MISSIONS} missions / {per_seed} scenario-team pairs)"
                    ),
                ));
            }
            let start = req.seed_start.unwrap_or(0);
            if start.checked_add(count - 1).is_none() {
                return Err(AppError::invalid(
                    "seed_start",
                    "seed_start + count overflows u64",
                ));
            }
            (start..start + count).collect()
        }
    };
    let pairs: Vec<(&Scenario, Team)> = resolved
        .iter()
        .flat_map(|s| teams.iter().map(move |&t| (s, t)))
        .collect();
    check_recording_budget(budget, &pairs, &common)?;
    let seed_count = u64::try_from(seeds.len()).unwrap_or(u64::MAX);
    let per_seed_units: u64 = pairs
        .iter()
        .map(|&(s, t)| budget::mission_frame_units(s, t, &common))
        .sum();
    budget.check_batch(
        per_seed_units.saturating_mul(seed_count),
        seeds.len() * per_seed,
    )?;
    let created_at = now_ms();
    let batch_id = Uuid::now_v7();
    // Seed-major order: a batch that is half done already holds both teams on the same
    // seeds, so its running comparison is balanced.
    let mut missions = Vec::with_capacity(seeds.len() * per_seed);
    for &seed in &seeds {
        for scenario in &scenarios {
            for &team in &teams {
                missions.push(NewMission {
                    id: Uuid::now_v7(),
                    batch_id: Some(batch_id),
                    priority: 0,
                    spec: MissionSpec::new(scenario.clone(), team, seed, &common, None),
                    scenario_spec: None,
                    created_at,
                });
            }
        }
    }
    let batch = NewBatch {
        id: batch_id,
        request: BatchSpec {
            scenarios,
            teams,
            detector: common.detector,
            ugv_start: common.ugv_start,
            noise: common.noise,
            time_limit_s: common.time_limit_s,
            frame_rate_hz: common.frame_rate_hz,
            radio: common.radio,
            ugv_planner: common.ugv_planner,
            spotting: common.spotting,
            visit_order: common.visit_order,
            approach_limit_m: common.approach_limit_m,
            avoid_timeout_s: common.avoid_timeout_s,
            seeds,
        },
        created_at,
    };
    Ok((batch, missions))
}

/// The recording budget of one mission, checked for each (scenario, team) a request
/// expands to (422 naming `frame_rate_hz` when one exceeds it; see [`budget`]). Batches
/// then check their total with [`RecordingBudget::check_batch`].
pub fn check_recording_budget(
    budget: RecordingBudget,
    missions: &[(&Scenario, Team)],
    common: &CommonOptions,
) -> Result<(), AppError> {
    for &(scenario, team) in missions {
        budget.check_mission(budget::mission_frame_units(scenario, team, common))?;
    }
    Ok(())
}
