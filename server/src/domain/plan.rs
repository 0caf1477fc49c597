//! Requests parsed into validated plans: the pure checks by which a mission request or a
//! batch request becomes the missions the queue stores (`app::submit` resolves their
//! scenarios over the store and calls these), every default filled in and every field checked (mission
//! options by sim-core's one validator, [`sim_core::MissionOptions::validate`], through
//! [`CommonOptions::parse`](crate::domain::model::CommonOptions::parse)). Handlers call these and only translate HTTP around them.

use sim_core::{Scenario, Team};
use uuid::Uuid;

use crate::domain::budget::{self, RecordingBudget};
use crate::domain::error::DomainError;
use crate::domain::model::{
    BatchSpec, CommonOptions, MissionRecord, MissionSpec, MissionStatus, NewBatch, NewMission,
    StoredSpec, now_ms,
};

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

/// A new batch row for `request`, with its checked tags and note.
pub fn new_batch(
    request: StoredSpec,
    tags: Option<Vec<String>>,
    note: Option<String>,
) -> Result<NewBatch, DomainError> {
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

/// One floor a batch runs every team on: a scenario as it is, or one of its layouts.
#[derive(Debug, Clone)]
pub struct Floor {
    /// The scenario (for a layout, the generated one, named `{base}.{family}.{i}`).
    pub scenario: Scenario,
    /// Which layout of its base it is (`None`: the scenario as it is).
    pub layout: Option<u32>,
}

/// The floors of a batch whose scenarios are `resolved` (in `spec.scenarios`' order): each
/// scenario, or with `layouts` each of its layouts, scenario-major.
pub fn batch_floors(spec: &BatchSpec, resolved: &[Scenario]) -> Result<Vec<Floor>, DomainError> {
    let Some(layouts) = &spec.layouts else {
        return Ok(resolved
            .iter()
            .map(|s| Floor {
                scenario: s.clone(),
                layout: None,
            })
            .collect());
    };
    let mut floors = Vec::with_capacity(resolved.len() * layouts.count as usize);
    for base in resolved {
        for i in 0..layouts.count {
            floors.push(Floor {
                scenario: layouts.layout(base, i)?,
                layout: Some(i),
            });
        }
    }
    Ok(floors)
}

/// The missions of `seeds` in a batch: seed-major, so that a batch that is half done
/// already holds both teams on the same seeds and its running comparison is balanced.
pub fn batch_missions(
    spec: &BatchSpec,
    floors: &[Floor],
    seeds: &[u64],
    batch: &NewBatch,
) -> Vec<NewMission> {
    let common = spec.common();
    let mut missions = Vec::with_capacity(seeds.len() * floors.len() * spec.teams.len());
    for &seed in seeds {
        for floor in floors {
            for &team in &spec.teams {
                missions.push(NewMission {
                    id: Uuid::now_v7(),
                    batch_id: Some(batch.id),
                    priority: 0,
                    spec: MissionSpec::new(floor.scenario.name.clone(), team, seed, &common, None),
                    // A layout is an inline scenario of its missions, stored with them.
                    scenario_spec: floor.layout.map(|_| floor.scenario.clone()),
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
) -> Result<(Vec<String>, String), DomainError> {
    let tags = tags.unwrap_or_default();
    if tags.len() > MAX_TAGS {
        return Err(DomainError::invalid(
            "tags",
            format!("at most {MAX_TAGS} tags"),
        ));
    }
    for (i, t) in tags.iter().enumerate() {
        if !is_tag(t) {
            return Err(DomainError::invalid(
                format!("tags[{i}]"),
                format!(
                    "a tag is 1 to {MAX_TAG_LEN} ASCII letters, digits, spaces and `_.:/+-`, not starting or ending with a space"
                ),
            ));
        }
        if tags[..i].contains(t) {
            return Err(DomainError::invalid(
                format!("tags[{i}]"),
                format!("'{t}' is listed twice"),
            ));
        }
    }
    let note = note.unwrap_or_default();
    if note.chars().count() > MAX_NOTE_LEN {
        return Err(DomainError::invalid(
            "note",
            format!("at most {MAX_NOTE_LEN} characters"),
        ));
    }
    Ok((tags, note))
}

/// Check a requested team: its composition (errors name `{field}.uavs`, `{field}.ugvs`,
/// `{field}.ugv_controller`) and, given the scenario, that it has room to start every
/// robot (`sim_core::scenario::fleet::start_poses`).
pub fn check_team(team: Team, field: &str, scenario: Option<&Scenario>) -> Result<(), DomainError> {
    team.check().map_err(|(f, m)| {
        let part = f.strip_prefix("team").unwrap_or(&f);
        DomainError::invalid(format!("{field}{part}"), m)
    })?;
    if let Some(s) = scenario
        && !team.is_single()
        && sim_core::scenario::fleet::start_poses(s, usize::from(team.uavs), usize::from(team.ugvs))
            .is_none()
    {
        return Err(DomainError::invalid(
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

/// Check that every UAV of `team` can fly its path on `scenario` with `common`'s
/// battery (`endurance`): a battery too short for the farthest waypoint is refused naming
/// `endurance.flight_s` (sim-core's `endurance_fits`), before the mission is accepted.
pub fn check_endurance(
    scenario: &Scenario,
    team: Team,
    common: &CommonOptions,
) -> Result<(), DomainError> {
    let options = MissionSpec::new(String::new(), team, 0, common, None).options();
    sim_core::mission::endurance_fits(scenario, &options).map_err(|e| match e {
        sim_core::MissionError::Option(field, msg) => DomainError::invalid(&field, msg),
        sim_core::MissionError::Scenario(e) => DomainError::invalid("scenario", e.to_string()),
    })
}

/// The teams of a batch or sweep request (default both), each named once.
pub fn teams_of(teams: Option<Vec<Team>>) -> Result<Vec<Team>, DomainError> {
    let teams = teams.unwrap_or_else(|| Team::ALL.to_vec());
    if teams.is_empty() {
        return Err(DomainError::invalid("teams", "must name at least one team"));
    }
    for (i, t) in teams.iter().enumerate() {
        check_team(*t, &format!("teams[{i}]"), None)?;
        if teams[..i].contains(t) {
            return Err(DomainError::invalid(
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
) -> Result<Vec<u64>, DomainError> {
    let max_seeds = max_missions / per_seed.max(1);
    let seeds: Vec<u64> = match (seeds, count) {
        (Some(_), Some(_)) => {
            return Err(DomainError::invalid(
                "count",
                "give either `seeds` or `count` (with `seed_start`), not both",
            ));
        }
        (Some(_), None) if seed_start.is_some() => {
            return Err(DomainError::invalid(
                "seed_start",
                "only with `count`, not with `seeds`",
            ));
        }
        (None, None) => {
            return Err(DomainError::invalid(
                "count",
                "required: a number of seeds (or give `seeds`)",
            ));
        }
        (Some(seeds), None) => {
            if seeds.is_empty() {
                return Err(DomainError::invalid("seeds", "must hold at least one seed"));
            }
            if seeds.len() > max_seeds {
                return Err(DomainError::invalid(
                    "seeds",
                    format!(
                        "{} seeds × {per_seed} {unit} exceeds {max_missions} missions",
                        seeds.len()
                    ),
                ));
            }
            for (i, s) in seeds.iter().enumerate() {
                if seeds[..i].contains(s) {
                    return Err(DomainError::invalid(
                        format!("seeds[{i}]"),
                        format!("seed {s} is listed twice"),
                    ));
                }
            }
            seeds
        }
        (None, Some(count)) => {
            if count == 0 || count as usize > max_seeds {
                return Err(DomainError::invalid(
                    "count",
                    format!(
                        "must be 1 to {max_seeds} ({max_missions} missions / {per_seed} {unit})"
                    ),
                ));
            }
            let start = seed_start.unwrap_or(0);
            if start.checked_add(count - 1).is_none() {
                return Err(DomainError::invalid(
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
) -> Result<(Option<f64>, Option<u64>), DomainError> {
    match (until_ci_half_width, max_count) {
        (None, None) => Ok((None, None)),
        (None, Some(_)) => Err(DomainError::invalid(
            "max_count",
            "only with `until_ci_half_width`",
        )),
        (Some(_), None) => Err(DomainError::invalid(
            "max_count",
            "required with `until_ci_half_width`: the most seeds to run",
        )),
        (Some(h), Some(m)) => {
            if !(h.is_finite() && h > 0.0) {
                return Err(DomainError::invalid(
                    "until_ci_half_width",
                    "must be a number > 0 (half the width of the RMST ratio's 95 % CI)",
                ));
            }
            if (m as usize) < first_seeds || m as usize > max_seeds {
                return Err(DomainError::invalid(
                    "max_count",
                    format!("must be {first_seeds} (the first seeds) to {max_seeds}"),
                ));
            }
            Ok((Some(h), Some(m)))
        }
    }
}

/// The recording budget and the memory bound of one mission, checked for each (scenario,
/// team) a request expands to (422 naming `frame_rate_hz`, or for memory the field that
/// contributes most, when one exceeds it; see [`budget`]). Batches
/// and sweeps then check their total with [`check_budget_total`].
pub fn check_recording_budget(
    budget: RecordingBudget,
    missions: &[(&Scenario, Team)],
    common: &CommonOptions,
) -> Result<(), DomainError> {
    let units = |rate: f64| {
        let at = budget::at_rate(common, rate);
        missions
            .iter()
            .map(|&(s, t)| budget::mission_frame_units(s, t, &at))
            .max()
            .unwrap_or(0)
    };
    budget
        .check_mission(units(common.frame_rate_hz))
        .map_err(|e| {
            let rate = budget::fitting_rate(common.frame_rate_hz, |r| {
                budget.check_mission(units(r)).is_ok()
            });
            budget::with_fitting_rate(e, rate)
        })?;
    for &(scenario, team) in missions {
        budget.check_memory(budget::mission_memory_bytes(scenario, team, common), team)?;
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
) -> Result<(), DomainError> {
    check_recording_budget(budget, pairs, common)?;
    let total = |rate: f64| {
        let at = budget::at_rate(common, rate);
        pairs
            .iter()
            .map(|&(s, t)| budget::mission_frame_units(s, t, &at))
            .sum::<u64>()
            .saturating_mul(u64::try_from(seeds).unwrap_or(u64::MAX))
    };
    budget
        .check_batch(total(common.frame_rate_hz), seeds * pairs.len())
        .map_err(|e| {
            let rate = budget::fitting_rate(common.frame_rate_hz, |r| {
                budget.check_batch(total(r), 0).is_ok()
            });
            budget::with_fitting_rate(e, rate)
        })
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
