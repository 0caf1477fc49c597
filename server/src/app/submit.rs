//! Mission and batch requests planned against the stored scenarios: what
//! `POST /api/missions` and `POST /api/batches` queue, every default filled in and every
//! field checked by the domain ([`crate::domain::plan`]).

use sim_core::{Scenario, Team};
use uuid::Uuid;

use crate::app::{Error, scenarios};
use crate::domain::budget::RecordingBudget;
use crate::domain::error::DomainError;
use crate::domain::model::{
    BatchRequest, BatchSpec, MAX_BATCH_MISSIONS, MissionRequest, MissionSpec, NewBatch, NewMission,
    StoredSpec, UntilSpec, now_ms, parse_pace, random_seed,
};
use crate::domain::plan::{
    batch_floors, batch_missions, check_budget_total, check_endurance, check_recording_budget,
    check_team, new_batch, seeds_of, teams_of, until_of,
};
use crate::store::MissionStore;

/// Resolve and validate a single-mission request (`POST /api/missions`) into what the queue stores.
pub async fn build_mission(
    store: &dyn MissionStore,
    default_frame_rate: f64,
    budget: RecordingBudget,
    req: MissionRequest,
) -> Result<NewMission, Error> {
    let common = req.options(default_frame_rate)?;
    let (name, inline) = match (req.scenario, req.scenario_spec) {
        (Some(_), Some(_)) => {
            return Err(DomainError::invalid(
                "scenario_spec",
                "give either `scenario` (a name) or `scenario_spec` (inline), not both",
            )
            .into());
        }
        (None, None) => {
            return Err(DomainError::invalid(
                "scenario",
                "required: a built-in or stored scenario name (or give `scenario_spec`)",
            )
            .into());
        }
        (Some(name), None) => {
            let scenario = scenarios::require(store, &name, "scenario").await?;
            check_team(req.team, "team", Some(&scenario))?;
            check_endurance(&scenario, req.team, &common)?;
            check_recording_budget(budget, &[(&scenario, req.team)], &common)?;
            (name, None)
        }
        (None, Some(spec)) => {
            scenarios::check_inline(store, &spec, "scenario_spec").await?;
            check_team(req.team, "team", Some(&spec))?;
            check_endurance(&spec, req.team, &common)?;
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
        sweep_point: None,
        retry_of: None,
    })
}

/// Expand and validate a batch request (`POST /api/batches`) into its missions,
/// seed-major.
pub async fn build_batch(
    store: &dyn MissionStore,
    default_frame_rate: f64,
    budget: RecordingBudget,
    req: BatchRequest,
) -> Result<(NewBatch, Vec<NewMission>), Error> {
    let common = req.options(default_frame_rate)?;
    let (scenarios, field) = match (req.scenario, req.scenarios) {
        (Some(_), Some(_)) => {
            return Err(DomainError::invalid(
                "scenarios",
                "give either `scenario` or `scenarios`, not both",
            )
            .into());
        }
        (None, None) => {
            return Err(
                DomainError::invalid("scenarios", "required: one or more scenario names").into(),
            );
        }
        (Some(s), None) => (vec![s], "scenario"),
        (None, Some(v)) => (v, "scenarios"),
    };
    if scenarios.is_empty() {
        return Err(DomainError::invalid("scenarios", "must name at least one scenario").into());
    }
    let mut resolved = Vec::with_capacity(scenarios.len());
    for (i, name) in scenarios.iter().enumerate() {
        let f = if field == "scenario" {
            "scenario".to_string()
        } else {
            format!("scenarios[{i}]")
        };
        if scenarios[..i].contains(name) {
            return Err(DomainError::invalid(f, format!("'{name}' is listed twice")).into());
        }
        resolved.push(scenarios::require(store, name, &f).await?);
    }
    let teams = teams_of(req.teams)?;
    for (i, &team) in teams.iter().enumerate() {
        for s in &resolved {
            check_team(team, &format!("teams[{i}]"), Some(s))?;
            check_endurance(s, team, &common)?;
        }
    }
    let layouts = req
        .layouts
        .as_ref()
        .map(|l| l.spec(&resolved))
        .transpose()?;
    let per_seed = scenarios.len() * teams.len() * layouts.as_ref().map_or(1, |l| l.count as usize);
    let seeds = seeds_of(
        req.seeds,
        req.seed_start,
        req.count,
        per_seed,
        MAX_BATCH_MISSIONS,
        if layouts.is_some() {
            "floor-team pairs (scenarios × layouts × teams)"
        } else {
            "scenario-team pairs"
        },
    )?;
    let (until_ci_half_width, max_count) = until_of(
        req.until_ci_half_width,
        req.max_count,
        seeds.len(),
        MAX_BATCH_MISSIONS / per_seed,
    )?;
    let spec = BatchSpec {
        scenarios,
        teams,
        detector: common.detector,
        ugv_start: common.ugv_start,
        noise: common.noise,
        field_noise: common.field_noise,
        sensor_noise: common.sensor_noise,
        time_limit_s: common.time_limit_s,
        frame_rate_hz: common.frame_rate_hz,
        radio: common.radio,
        ugv_planner: common.ugv_planner,
        spotting: common.spotting,
        visit_order: common.visit_order,
        approach_limit_m: common.approach_limit_m,
        avoid_timeout_s: common.avoid_timeout_s,
        share_sightings: common.share_sightings,
        explorer: common.explorer.clone(),
        endurance: common.endurance,
        uav_flight: common.uav_flight,
        until: UntilSpec::new(until_ci_half_width, max_count, seeds.len()),
        layouts,
        seeds,
    };
    let floors = batch_floors(&spec, &resolved)?;
    let pairs: Vec<(&Scenario, Team)> = floors
        .iter()
        .flat_map(|f| spec.teams.iter().map(move |&t| (&f.scenario, t)))
        .collect();
    check_budget_total(budget, &pairs, &spec.common(), spec.seeds.len())?;
    let batch = new_batch(StoredSpec::Batch(spec.clone()), req.tags, req.note)?;
    let missions = batch_missions(&spec, &floors, &spec.seeds, &batch);
    Ok((batch, missions))
}
