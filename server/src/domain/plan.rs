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
    MissionSpec, MissionStatus, NewBatch, NewMission, StoredSpec, UntilSpec, now_ms, parse_pace,
    random_seed,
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
            check_team(req.team, "team", Some(&scenario))?;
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
            check_team(req.team, "team", Some(&spec))?;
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
    let teams = teams_of(req.teams)?;
    for (i, &team) in teams.iter().enumerate() {
        for s in &resolved {
            check_team(team, &format!("teams[{i}]"), Some(s))?;
        }
    }
    let per_seed = scenarios.len() * teams.len();
    let seeds = seeds_of(
        req.seeds,
        req.seed_start,
        req.count,
        per_seed,
        MAX_BATCH_MISSIONS,
        "scenario-team pairs",
    )?;
    let (until_ci_half_width, max_count) = until_of(
        req.until_ci_half_width,
        req.max_count,
        seeds.len(),
        MAX_BATCH_MISSIONS / per_seed,
    )?;
    let pairs: Vec<(&Scenario, Team)> = resolved
        .iter()
        .flat_map(|s| teams.iter().map(move |&t| (s, t)))
        .collect();
    check_budget_total(budget, &pairs, &common, seeds.len())?;
    let spec = BatchSpec {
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
        share_sightings: common.share_sightings,
        until: UntilSpec::new(until_ci_half_width, max_count, seeds.len()),
        seeds,
    };
    let batch = new_batch(StoredSpec::Batch(spec.clone()), req.tags, req.note)?;
    let missions = batch_missions(&spec, &spec.seeds, &batch);
    Ok((batch, missions))
}

/// A new batch row for `request`, with its checked tags and note.
pub fn new_batch(
    request: StoredSpec,
    tags: Option<Vec<String>>,
    note: Option<String>,
) -> Result<NewBatch, AppError> {
    let (tags, note) = annotations_of(tags, note)?;
    Ok(NewBatch {
        id: Uuid::now_v7(),
        created_at: now_ms(),
        request,
        tags,
        note,
        extends: None,
    })
}

/// The missions of `seeds` in a batch: seed-major, so that a batch that is half done
/// already holds both teams on the same seeds and its running comparison is balanced.
pub fn batch_missions(spec: &BatchSpec, seeds: &[u64], batch: &NewBatch) -> Vec<NewMission> {
    let common = spec.common();
    let mut missions = Vec::with_capacity(seeds.len() * spec.scenarios.len() * spec.teams.len());
    for &seed in seeds {
        for scenario in &spec.scenarios {
            for &team in &spec.teams {
                missions.push(NewMission {
                    id: Uuid::now_v7(),
                    batch_id: Some(batch.id),
                    priority: 0,
                    spec: MissionSpec::new(scenario.clone(), team, seed, &common, None),
                    scenario_spec: None,
                    created_at: batch.created_at,
                    sweep_point: None,
                    retry_of: None,
                });
            }
        }
    }
    missions
}

/// Most tags on one batch or sweep.
pub const MAX_TAGS: usize = 20;
/// Longest tag, characters.
pub const MAX_TAG_LEN: usize = 64;
/// Longest note, characters.
pub const MAX_NOTE_LEN: usize = 10_000;

/// A tag: 1 to 64 of `A-Z a-z 0-9 _ . : / + -` and inner spaces (`openapi.yaml`'s `Tag`).
pub fn is_tag(t: &str) -> bool {
    let ok = |c: char| c.is_ascii_alphanumeric() || "_.:/+-".contains(c);
    !t.is_empty()
        && t.len() <= MAX_TAG_LEN
        && t.chars().all(|c| ok(c) || c == ' ')
        && !t.starts_with(' ')
        && !t.ends_with(' ')
}

/// Tags and note of a batch or sweep (create or `PATCH`): at most 20 distinct tags (see
/// `is_tag`), a note of at most 10,000 characters.
pub fn annotations_of(
    tags: Option<Vec<String>>,
    note: Option<String>,
) -> Result<(Vec<String>, String), AppError> {
    let tags = tags.unwrap_or_default();
    if tags.len() > MAX_TAGS {
        return Err(AppError::invalid(
            "tags",
            format!("at most {MAX_TAGS} tags"),
        ));
    }
    for (i, t) in tags.iter().enumerate() {
        if !is_tag(t) {
            return Err(AppError::invalid(
                format!("tags[{i}]"),
                format!(
                    "a tag is 1 to {MAX_TAG_LEN} ASCII letters, digits, spaces and `_.:/+-`, not starting or ending with a space"
                ),
            ));
        }
        if tags[..i].contains(t) {
            return Err(AppError::invalid(
                format!("tags[{i}]"),
                format!("'{t}' is listed twice"),
            ));
        }
    }
    let note = note.unwrap_or_default();
    if note.chars().count() > MAX_NOTE_LEN {
        return Err(AppError::invalid(
            "note",
            format!("at most {MAX_NOTE_LEN} characters"),
        ));
    }
    Ok((tags, note))
}

/// Check a requested team: its composition (errors name `{field}.uavs`, `{field}.ugvs`,
/// `{field}.ugv_controller`) and, given the scenario, that it has room to start every
/// robot (`sim_core::scenario::fleet::start_poses`).
pub fn check_team(team: Team, field: &str, scenario: Option<&Scenario>) -> Result<(), AppError> {
    team.check().map_err(|(f, m)| {
        let part = f.strip_prefix("team").unwrap_or(&f);
        AppError::invalid(format!("{field}{part}"), m)
    })?;
    if let Some(s) = scenario
        && !team.is_single()
        && sim_core::scenario::fleet::start_poses(s, usize::from(team.uavs), usize::from(team.ugvs))
            .is_none()
    {
        return Err(AppError::invalid(
            field,
            format!(
                "scenario '{}' has no room to start {} UAVs and {} UGVs clear of obstacles, \
                 victims and each other",
                s.name, team.uavs, team.ugvs
            ),
        ));
    }
    Ok(())
}

/// The teams of a batch or sweep request (default both), each named once.
pub fn teams_of(teams: Option<Vec<Team>>) -> Result<Vec<Team>, AppError> {
    let teams = teams.unwrap_or_else(|| Team::ALL.to_vec());
    if teams.is_empty() {
        return Err(AppError::invalid("teams", "must name at least one team"));
    }
    for (i, t) in teams.iter().enumerate() {
        check_team(*t, &format!("teams[{i}]"), None)?;
        if teams[..i].contains(t) {
            return Err(AppError::invalid(
                format!("teams[{i}]"),
                format!("'{t}' is listed twice"),
            ));
        }
    }
    Ok(teams)
}

/// The seeds of a batch or sweep request: `seeds`, or `count` from `seed_start` (default
/// 0); each seed runs `per_seed` missions (`unit` names them in messages), at most
/// `max_missions` in all.
pub fn seeds_of(
    seeds: Option<Vec<u64>>,
    seed_start: Option<u64>,
    count: Option<u64>,
    per_seed: usize,
    max_missions: usize,
    unit: &str,
) -> Result<Vec<u64>, AppError> {
    let max_seeds = max_missions / per_seed.max(1);
    let seeds: Vec<u64> = match (seeds, count) {
        (Some(_), Some(_)) => {
            return Err(AppError::invalid(
                "count",
                "give either `seeds` or `count` (with `seed_start`), not both",
            ));
        }
        (Some(_), None) if seed_start.is_some() => {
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
                        "{} seeds × {per_seed} {unit} exceeds {max_missions} missions",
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
                        "must be 1 to {max_seeds} ({max_missions} missions / {per_seed} {unit})"
                    ),
                ));
            }
            let start = seed_start.unwrap_or(0);
            if start.checked_add(count - 1).is_none() {
                return Err(AppError::invalid(
                    "seed_start",
                    "seed_start + count overflows u64",
                ));
            }
            // Inclusive: `start + count` itself may not fit in 64 bits.
            (start..=start + (count - 1)).collect()
        }
    };
    Ok(seeds)
}

/// `until_ci_half_width` and its `max_count` (seeds at the most), checked: a positive
/// half-width needs a `max_count` of at least the first seeds and within the limit.
pub fn until_of(
    until_ci_half_width: Option<f64>,
    max_count: Option<u64>,
    first_seeds: usize,
    max_seeds: usize,
) -> Result<(Option<f64>, Option<u64>), AppError> {
    match (until_ci_half_width, max_count) {
        (None, None) => Ok((None, None)),
        (None, Some(_)) => Err(AppError::invalid(
            "max_count",
            "only with `until_ci_half_width`",
        )),
        (Some(_), None) => Err(AppError::invalid(
            "max_count",
            "required with `until_ci_half_width`: the most seeds to run",
        )),
        (Some(h), Some(m)) => {
            if !(h.is_finite() && h > 0.0) {
                return Err(AppError::invalid(
                    "until_ci_half_width",
                    "must be a number > 0 (half the width of the RMST ratio's 95 % CI)",
                ));
            }
            if (m as usize) < first_seeds || m as usize > max_seeds {
                return Err(AppError::invalid(
                    "max_count",
                    format!("must be {first_seeds} (the first seeds) to {max_seeds}"),
                ));
            }
            Ok((Some(h), Some(m)))
        }
    }
}

/// The recording budget of one mission, checked for each (scenario, team) a request
/// expands to (422 naming `frame_rate_hz` when one exceeds it; see [`budget`]). Batches
/// and sweeps then check their total with [`check_budget_total`].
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

/// The budget of each mission of `pairs` (scenario × team, each run on every one of
/// `seeds` seeds), and of them all together ([`RecordingBudget::check_batch`]).
pub fn check_budget_total(
    budget: RecordingBudget,
    pairs: &[(&Scenario, Team)],
    common: &CommonOptions,
    seeds: usize,
) -> Result<(), AppError> {
    check_recording_budget(budget, pairs, common)?;
    let per_seed_units: u64 = pairs
        .iter()
        .map(|&(s, t)| budget::mission_frame_units(s, t, common))
        .sum();
    budget.check_batch(
        per_seed_units.saturating_mul(u64::try_from(seeds).unwrap_or(u64::MAX)),
        seeds * pairs.len(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_range_may_end_at_the_last_seed() {
        let seeds = seeds_of(None, Some(u64::MAX - 4), Some(5), 2, 10_000, "pairs").unwrap();
        assert_eq!(seeds.len(), 5);
        assert_eq!(seeds.last(), Some(&u64::MAX));
        let past = seeds_of(None, Some(u64::MAX - 3), Some(5), 2, 10_000, "pairs");
        assert_eq!(past.unwrap_err().field(), Some("seed_start"));
    }

    #[test]
    fn tags_are_plain_and_bounded() {
        for ok in ["a", "run 1", "radio/loss:0.2", &"x".repeat(64)] {
            assert!(is_tag(ok), "{ok}");
        }
        for bad in ["", " a", "a ", "tab\there", "é", &"x".repeat(65)] {
            assert!(!is_tag(bad), "{bad}");
        }
    }
}
