//! Parameter sweeps: a base mission request, axes to vary over it, teams and seeds,
//! expanded into a grid of points and then into missions.
//!
//! # Expansion (deterministic)
//! Axes are taken in the order of their names (a JSON object's keys have no order of
//! their own); the grid is their Cartesian product with the **last axis varying
//! fastest**, and point `i` is the `i`-th combination. A range `{"from", "to", "step"}`
//! expands to `from, from + step, …` up to `to` (inclusive within a millionth of a
//! step), each value rounded to 12 significant digits so that `0.1 × 3` reads `0.3`;
//! integral bounds and steps give integers. Missions run **seed-major**: for each seed,
//! every point, every team (a half-done sweep has every point on the same seeds).
//!
//! Each point is the base with its axis values set (`radio.loss` sets `loss` in the
//! base's `radio` object), parsed and checked exactly as a mission request is (one
//! validator); an error names `axes.<axis>` when an axis value is at fault and
//! `base.<field>` otherwise. A point's scenario is the base's (or the `scenario` axis's)
//! stored or built-in scenario, or one made by sim-core's generator from `generator`
//! (seed, rocks, victims, square arena side), sent inline with its missions under a name
//! that spells its parameters (`generated-s3-r10-v3-a4`), so that two different contents
//! never share a name. With both a scenario and generator parameters, the generator fills
//! that scenario's floor (with as many victims unless told): `scenario-1-gen-s0-r10-v3`.
//!
//! Team sizes are axes too: `uavs` (1–4) sets the drone team's UAV count at a point and
//! `ugvs` (1–4) every team's UGV count, so `teams: ["uav_ugv", "slam_ugv"]` with
//! `ugvs: [1, 2]` compares 1 + 1 with 0 + 1 and 1 + 2 with 0 + 2. A sweep compares one
//! drone team with one ground team at each point, so `teams` lists at most one
//! composition of each kind; every point's teams must have room to start on its scenario.
//!
//! # Statistics
//! Per point and team, the figures of [`crate::domain::stats`] (success rate with its
//! Wilson interval, RMST with its CI, the mean over successful runs labelled so), and
//! between the teams the RMST difference and ratio and A₁₂: the grid the sweep page plots.

use std::collections::HashMap;

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use sim_core::scenario::GeneratorParams;
use sim_core::{
    Detector, MissionResult, RadioOptions, Scenario, Spotting, Team, UgvPlanner, UgvStart,
    VisitOrder,
};
use uuid::Uuid;

use crate::domain::budget::{self, RecordingBudget};
use crate::domain::catalog;
use crate::domain::comparisons::{self, Precision};
use crate::domain::model::{
    BatchRecord, CommonOptions, MissionBrief, MissionSpec, NewBatch, NewMission, ProtocolRequest,
    RunProgress, StatusCounts, StoredSpec, UntilSpec, current_missions, explicit, rfc3339,
};
use crate::domain::plan::{new_batch, seeds_of, teams_of, until_of};
use crate::domain::stats::survival::{EffectSize, RmstComparison};
use crate::domain::stats::{Curves, Ratio, TeamStats, compare_teams_with, wilson};
use crate::http::error::AppError;
use crate::http::extract::parse_value;
use crate::store::MissionStore;

/// Most missions one sweep expands into.
pub const MAX_SWEEP_MISSIONS: usize = 100_000;
/// Most grid points of one sweep.
pub const MAX_SWEEP_POINTS: usize = 10_000;

/// The axes a sweep may vary: every mission option that changes behaviour, the
/// scenario, and the generator's parameters.
pub const AXES: &[&str] = &[
    "approach_limit_m",
    "avoid_timeout_s",
    "detector",
    "generator.arena_size_m",
    "generator.rocks",
    "generator.seed",
    "generator.victims",
    "noise",
    "radio.latency_steps",
    "radio.loss",
    "radio.range_m",
    "scenario",
    "share_sightings",
    "spotting",
    "time_limit_s",
    "uavs",
    "ugv_planner",
    "ugv_start",
    "ugvs",
    "visit_order",
];

/// `POST /api/sweeps` body.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepRequest {
    /// A mission request without `team`, `seed` and `pace`: `scenario` or `generator`,
    /// and any mission option.
    pub base: Map<String, Value>,
    /// Axis name → a list of values or a range `{"from", "to", "step"}` (none: one point).
    pub axes: Option<Map<String, Value>>,
    /// Teams (default both).
    pub teams: Option<Vec<Team>>,
    /// Explicit seeds (or `seed_start` + `count`).
    pub seeds: Option<Vec<u64>>,
    /// First seed of a range (default 0).
    pub seed_start: Option<u64>,
    /// Number of seeds of a range.
    pub count: Option<u64>,
    /// Add seeds until every point's RMST ratio CI is at most this wide on either side.
    pub until_ci_half_width: Option<f64>,
    /// With `until_ci_half_width`: seeds at the most.
    pub max_count: Option<u64>,
    /// Labels.
    pub tags: Option<Vec<String>>,
    /// Free text.
    pub note: Option<String>,
}

/// A point's request: the base with the axis values set.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct PointRequest {
    scenario: Option<String>,
    generator: Option<GeneratorRequest>,
    detector: Option<Detector>,
    ugv_start: Option<UgvStart>,
    noise: Option<bool>,
    time_limit_s: Option<f64>,
    frame_rate_hz: Option<f64>,
    radio: Option<RadioOptions>,
    ugv_planner: Option<UgvPlanner>,
    spotting: Option<Spotting>,
    visit_order: Option<VisitOrder>,
    #[serde(default, deserialize_with = "explicit")]
    approach_limit_m: Option<Option<f64>>,
    #[serde(default, deserialize_with = "explicit")]
    avoid_timeout_s: Option<Option<f64>>,
    share_sightings: Option<bool>,
    /// The drone team's UAVs at this point (an axis; the base cannot set it).
    uavs: Option<u8>,
    /// Every team's UGVs at this point.
    ugvs: Option<u8>,
}

/// A generated scenario's parameters (sim-core's generator; defaults in brackets).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneratorRequest {
    /// Generator seed [0].
    pub seed: Option<u64>,
    /// Rocks [10].
    pub rocks: Option<usize>,
    /// Victims [3].
    pub victims: Option<usize>,
    /// Side of the square floor, m [4, the study's].
    pub arena_size_m: Option<f64>,
}

/// Most rocks or victims a generated scenario may ask for.
pub const MAX_GENERATED: usize = 500;
/// The generator's floor sides, m.
pub const ARENA_SIDE_RANGE: (f64, f64) = (2.0, 50.0);

impl GeneratorRequest {
    fn params(&self, field: &str) -> Result<GeneratorParams, AppError> {
        let mut p = GeneratorParams {
            seed: self.seed.unwrap_or(0),
            ..GeneratorParams::default()
        };
        for (name, value) in [("rocks", self.rocks), ("victims", self.victims)] {
            if let Some(n) = value {
                if n > MAX_GENERATED {
                    return Err(AppError::invalid(
                        format!("{field}.{name}"),
                        format!("must be 0 to {MAX_GENERATED}"),
                    ));
                }
                if name == "rocks" {
                    p.rocks = n;
                } else {
                    p.victims = n;
                }
            }
        }
        if p.victims == 0 {
            return Err(AppError::invalid(
                format!("{field}.victims"),
                "a scenario needs at least one victim",
            ));
        }
        if let Some(side) = self.arena_size_m {
            let (lo, hi) = ARENA_SIDE_RANGE;
            if !(side.is_finite() && (lo..=hi).contains(&side)) {
                return Err(AppError::invalid(
                    format!("{field}.arena_size_m"),
                    format!("must be {lo} to {hi} m"),
                ));
            }
            p.arena.size = [side, side];
            p.arena.center = [side / 2.0, side / 2.0];
        }
        Ok(p)
    }
}

/// One axis, expanded.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// Its name (one of [`AXES`]).
    pub name: String,
    /// Its values, in order.
    pub values: Vec<Value>,
}

/// The normalised sweep request, stored and answered.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepSpec {
    /// The base request (the frame rate filled in).
    pub base: Map<String, Value>,
    /// The axes, expanded, in grid order.
    pub axes: Vec<Axis>,
    /// Teams.
    pub teams: Vec<Team>,
    /// Every seed, run at every point for every team.
    pub seeds: Vec<u64>,
    /// Growth until a precision is reached (fields absent when not asked for).
    #[serde(flatten)]
    pub until: UntilSpec,
}

impl SweepSpec {
    /// Grid points.
    pub fn point_count(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// Point `index`'s value of each axis, by axis name.
    pub fn point_values(&self, index: usize) -> Map<String, Value> {
        let mut rest = index;
        let mut values = vec![Value::Null; self.axes.len()];
        for (k, axis) in self.axes.iter().enumerate().rev() {
            let n = axis.values.len();
            values[k] = axis.values[rest % n].clone();
            rest /= n;
        }
        self.axes
            .iter()
            .map(|a| a.name.clone())
            .zip(values)
            .collect()
    }
}

/// One grid point, resolved: what each of its missions runs.
#[derive(Debug, Clone)]
pub struct Point {
    /// Its index.
    pub index: u32,
    /// Scenario name.
    pub scenario: String,
    /// The scenario, when generated (sent inline with the missions).
    pub scenario_spec: Option<Scenario>,
    /// Its mission options.
    pub common: CommonOptions,
    /// The `uavs` and `ugvs` axes' values here, if they are axes.
    pub uavs: Option<u8>,
    /// See `uavs`.
    pub ugvs: Option<u8>,
    /// The scenario's content.
    pub content: std::sync::Arc<Scenario>,
}

impl Point {
    /// Frame units one mission of `team` here records at most.
    pub fn units_of(&self, team: Team) -> u64 {
        budget::mission_frame_units(&self.content, self.team_at(team), &self.common)
    }

    /// What `team` of the request is at this point: the `uavs` axis sets a drone team's
    /// UAV count (a SLAM team has none), the `ugvs` axis every team's UGV count.
    pub fn team_at(&self, team: Team) -> Team {
        let uavs = match (team.has_uavs(), self.uavs) {
            (true, Some(k)) => k,
            _ => team.uavs,
        };
        Team {
            uavs,
            ugvs: self.ugvs.unwrap_or(team.ugvs),
            ..team
        }
    }
}

/// The recording budget of every mission of `points` × `teams` and of them all on `seeds`
/// seeds (422 naming `base.frame_rate_hz`, or the axis, beyond it).
pub fn check_budget(
    budget: RecordingBudget,
    spec: &SweepSpec,
    points: &[Point],
    seeds: usize,
) -> Result<(), AppError> {
    let mut per_seed: u64 = 0;
    for p in points {
        for &team in &spec.teams {
            let units = p.units_of(team);
            budget
                .check_mission(units)
                .map_err(|e| point_error(e, &spec.axes, &spec.point_values(p.index as usize)))?;
            per_seed = per_seed.saturating_add(units);
        }
    }
    budget
        .check_batch(
            per_seed.saturating_mul(u64::try_from(seeds).unwrap_or(u64::MAX)),
            seeds * points.len() * spec.teams.len(),
        )
        .map_err(|e| point_error(e, &[], &Map::new()))
}

/// A value of a range or list, rounded to 12 significant digits (so `0.1 × 3` is 0.3).
fn round12(v: f64) -> f64 {
    format!("{v:.11e}").parse().unwrap_or(v)
}

fn axis_values(name: &str, spec: &Value) -> Result<Vec<Value>, AppError> {
    let field = format!("axes.{name}");
    let values = match spec {
        Value::Array(items) => {
            if items.is_empty() {
                return Err(AppError::invalid(field, "must hold at least one value"));
            }
            items.clone()
        }
        Value::Object(range) => {
            for k in range.keys() {
                if !["from", "to", "step"].contains(&k.as_str()) {
                    return Err(AppError::invalid(
                        format!("{field}.{k}"),
                        "unknown field: a range is {\"from\", \"to\", \"step\"}",
                    ));
                }
            }
            let num = |k: &str| -> Result<&serde_json::Number, AppError> {
                match range.get(k) {
                    Some(Value::Number(n)) if n.as_f64().is_some_and(f64::is_finite) => Ok(n),
                    _ => Err(AppError::invalid(
                        format!("{field}.{k}"),
                        "required: a finite number",
                    )),
                }
            };
            let (from, to, step) = (num("from")?, num("to")?, num("step")?);
            let (f, t, s) = (
                from.as_f64().unwrap_or(0.0),
                to.as_f64().unwrap_or(0.0),
                step.as_f64().unwrap_or(0.0),
            );
            if s <= 0.0 {
                return Err(AppError::invalid(format!("{field}.step"), "must be > 0"));
            }
            if t < f {
                return Err(AppError::invalid(
                    format!("{field}.to"),
                    "must be at least `from`",
                ));
            }
            let n = ((t - f) / s * (1.0 + 1e-12) + 1e-6).floor() + 1.0;
            if n > MAX_SWEEP_POINTS as f64 {
                return Err(AppError::invalid(
                    field,
                    format!("the range has more than {MAX_SWEEP_POINTS} values"),
                ));
            }
            let integral = [from, to, step]
                .iter()
                .all(|n| n.is_i64() || n.is_u64() || n.as_f64().is_some_and(|v| v.fract() == 0.0));
            (0..n as usize)
                .map(|i| {
                    let v = round12(f + i as f64 * s);
                    if integral {
                        Value::from(v as i64)
                    } else {
                        Value::from(v)
                    }
                })
                .collect()
        }
        _ => {
            return Err(AppError::invalid(
                field,
                "must be a list of values or a range {\"from\", \"to\", \"step\"}",
            ));
        }
    };
    for (i, v) in values.iter().enumerate() {
        if values[..i].contains(v) {
            return Err(AppError::invalid(
                format!("{field}[{i}]"),
                format!("{v} is listed twice"),
            ));
        }
    }
    Ok(values)
}

/// The axes of a request, checked and expanded, in name order.
fn axes_of(axes: &Map<String, Value>) -> Result<Vec<Axis>, AppError> {
    let mut out = Vec::with_capacity(axes.len());
    let mut names: Vec<&String> = axes.keys().collect();
    names.sort();
    for name in names {
        if !AXES.contains(&name.as_str()) {
            return Err(AppError::invalid(
                format!("axes.{name}"),
                format!("unknown axis; one of {}", AXES.join(", ")),
            ));
        }
        out.push(Axis {
            name: name.clone(),
            values: axis_values(name, &axes[name])?,
        });
    }
    let points = out
        .iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.values.len()));
    if points.is_none_or(|n| n > MAX_SWEEP_POINTS) {
        return Err(AppError::invalid(
            "axes",
            format!("the grid has more than {MAX_SWEEP_POINTS} points"),
        ));
    }
    Ok(out)
}

/// Set `path` (`radio.loss`) in `base` to `value`.
fn set_path(base: &mut Map<String, Value>, path: &str, value: Value) {
    match path.split_once('.') {
        None => {
            base.insert(path.to_owned(), value);
        }
        Some((head, rest)) => {
            let entry = base
                .entry(head.to_owned())
                .or_insert_with(|| Value::Object(Map::new()));
            if !entry.is_object() {
                *entry = Value::Object(Map::new());
            }
            if let Value::Object(inner) = entry {
                set_path(inner, rest, value);
            }
        }
    }
}

/// Name an error of a point: `axes.<axis>` (with the value) when an axis set the field,
/// `base.<field>` otherwise.
fn point_error(e: AppError, axes: &[Axis], values: &Map<String, Value>) -> AppError {
    let AppError::Invalid { field, message } = e else {
        return e;
    };
    let field = if field == "body" {
        String::new()
    } else {
        field
    };
    for a in axes {
        if field == a.name || field.starts_with(&format!("{}.", a.name)) {
            let v = &values[&a.name];
            return AppError::invalid(format!("axes.{}", a.name), format!("{v}: {message}"));
        }
    }
    if field.is_empty() {
        AppError::invalid("base", message)
    } else {
        AppError::invalid(format!("base.{field}"), message)
    }
}

/// The generated scenario of `params`, under a name that spells them (and the scenario
/// whose floor it fills, if any).
fn generated(params: &GeneratorParams, floor: Option<&str>) -> Scenario {
    let mut s = sim_core::scenario::generate(params);
    s.name = match floor {
        Some(base) => format!(
            "{base}-gen-s{}-r{}-v{}",
            params.seed, params.rocks, params.victims
        ),
        None => format!(
            "generated-s{}-r{}-v{}-a{}",
            params.seed, params.rocks, params.victims, params.arena.size[0]
        ),
    };
    s
}

/// Resolve every point of `base` × `axes` (see the module docs); the base's frame rate
/// is the server's when absent.
pub async fn resolve_points(
    store: &dyn MissionStore,
    base: &Map<String, Value>,
    axes: &[Axis],
) -> Result<Vec<Point>, AppError> {
    let spec = SweepSpec {
        base: base.clone(),
        axes: axes.to_vec(),
        teams: Vec::new(),
        seeds: Vec::new(),
        until: UntilSpec::default(),
    };
    type Found = (String, Option<Scenario>, std::sync::Arc<Scenario>);
    let mut scenarios: HashMap<String, Found> = HashMap::new();
    let mut points = Vec::with_capacity(spec.point_count());
    for index in 0..spec.point_count() {
        let values = spec.point_values(index);
        let mut request = base.clone();
        for (k, v) in &values {
            set_path(&mut request, k, v.clone());
        }
        let req: PointRequest =
            parse_value(Value::Object(request)).map_err(|e| point_error(e, axes, &values))?;
        let common = CommonOptions::parse(
            req.detector,
            req.ugv_start,
            req.noise,
            req.time_limit_s,
            req.frame_rate_hz,
            req.radio.clone(),
            ProtocolRequest {
                ugv_planner: req.ugv_planner,
                spotting: req.spotting,
                visit_order: req.visit_order,
                approach_limit_m: req.approach_limit_m,
                avoid_timeout_s: req.avoid_timeout_s,
                share_sightings: req.share_sightings,
            },
            // Filled in by `build_sweep` before resolving.
            f64::NAN,
        )
        .map_err(|e| point_error(e, axes, &values))?;
        let key = serde_json::to_string(&(&req.scenario, &req.generator)).unwrap_or_default();
        let (scenario, scenario_spec, content) = match scenarios.get(&key) {
            Some(found) => found.clone(),
            None => {
                let found = match (&req.scenario, &req.generator) {
                    (None, None) => {
                        return Err(AppError::invalid(
                            "base.scenario",
                            "required: a scenario name (or `generator`, or a `scenario` axis)",
                        ));
                    }
                    (Some(name), None) => {
                        let content = catalog::require(store, name, "scenario")
                            .await
                            .map_err(|e| point_error(e, axes, &values))?;
                        (name.clone(), None, std::sync::Arc::new(content))
                    }
                    (floor, Some(g)) => {
                        let mut params = g
                            .params("generator")
                            .map_err(|e| point_error(e, axes, &values))?;
                        // With a named scenario the generator fills that scenario's floor
                        // (and, unless told, with as many victims).
                        if let Some(name) = floor {
                            let base = catalog::require(store, name, "scenario")
                                .await
                                .map_err(|e| point_error(e, axes, &values))?;
                            if g.arena_size_m.is_none() {
                                params.arena = base.arena.clone();
                            }
                            if g.victims.is_none() {
                                params.victims = base.victims.len().max(1);
                            }
                        }
                        let s = generated(&params, floor.as_deref());
                        if let Some((known, _)) = catalog::lookup(store, &s.name).await?
                            && known != s
                        {
                            return Err(point_error(
                                AppError::invalid(
                                    "generator",
                                    format!(
                                        "a stored scenario is named '{}'; rename it so that results are not mixed",
                                        s.name
                                    ),
                                ),
                                axes,
                                &values,
                            ));
                        }
                        (s.name.clone(), Some(s.clone()), std::sync::Arc::new(s))
                    }
                };
                scenarios.insert(key, found.clone());
                found
            }
        };
        for (name, v, low) in [("uavs", req.uavs, 1), ("ugvs", req.ugvs, 1)] {
            if let Some(n) = v
                && !(low..=4).contains(&n)
            {
                return Err(point_error(
                    AppError::invalid(name, format!("must be {low}–4")),
                    axes,
                    &values,
                ));
            }
        }
        points.push(Point {
            index: index as u32,
            scenario,
            scenario_spec,
            common,
            uavs: req.uavs,
            ugvs: req.ugvs,
            content,
        });
    }
    Ok(points)
}

/// The missions of `seeds` over `points` × `teams`, seed-major.
pub fn sweep_missions(
    points: &[Point],
    teams: &[Team],
    seeds: &[u64],
    batch: &NewBatch,
) -> Vec<NewMission> {
    let mut missions = Vec::with_capacity(seeds.len() * points.len() * teams.len());
    for &seed in seeds {
        for p in points {
            for &team in teams {
                missions.push(NewMission {
                    id: Uuid::now_v7(),
                    batch_id: Some(batch.id),
                    priority: 0,
                    spec: MissionSpec::new(
                        p.scenario.clone(),
                        p.team_at(team),
                        seed,
                        &p.common,
                        None,
                    ),
                    scenario_spec: p.scenario_spec.clone(),
                    created_at: batch.created_at,
                    sweep_point: Some(p.index),
                    retry_of: None,
                });
            }
        }
    }
    missions
}

/// A sweep request planned: the batch row, its points and its missions.
#[derive(Debug)]
pub struct SweepPlan {
    /// The batch row (`kind = 'sweep'`).
    pub batch: NewBatch,
    /// The normalised request.
    pub spec: SweepSpec,
    /// Every point, resolved.
    pub points: Vec<Point>,
    /// Every mission, seed-major.
    pub missions: Vec<NewMission>,
}

/// Expand and validate a sweep request (`POST /api/sweeps`, its preview, `sar sweep`).
pub async fn build_sweep(
    store: &dyn MissionStore,
    default_frame_rate: f64,
    budget: RecordingBudget,
    req: SweepRequest,
) -> Result<SweepPlan, AppError> {
    for reserved in ["team", "seed", "pace", "scenario_spec", "uavs", "ugvs"] {
        if req.base.contains_key(reserved) {
            return Err(AppError::invalid(
                format!("base.{reserved}"),
                match reserved {
                    "team" => "teams are given by `teams`, beside `base`",
                    "uavs" | "ugvs" => {
                        "team sizes are given by `teams` (or as `uavs` / `ugvs` axes)"
                    }
                    "seed" => "seeds are given by `seeds` or `count`, beside `base`",
                    "pace" => "sweeps run as fast as possible",
                    _ => "a sweep's scenario is `scenario` (a name) or `generator`",
                },
            ));
        }
    }
    let mut base = req.base;
    // Null is absent, as everywhere in requests: the server's rate, stored in the base so
    // that later points (an extension) run at the same rate.
    if base.get("frame_rate_hz").is_none_or(Value::is_null) {
        base.insert("frame_rate_hz".into(), Value::from(default_frame_rate));
    }
    let axes = axes_of(&req.axes.unwrap_or_default())?;
    let points = resolve_points(store, &base, &axes).await?;
    let teams = teams_of(req.teams)?;
    for kind in [true, false] {
        if teams.iter().filter(|t| t.has_uavs() == kind).count() > 1 {
            return Err(AppError::invalid(
                "teams",
                "a sweep compares one drone team with one ground team at each point: list at \
                 most one composition of each, and vary team sizes with the `uavs` and `ugvs` \
                 axes",
            ));
        }
    }
    for p in &points {
        for (i, &team) in teams.iter().enumerate() {
            crate::domain::plan::check_team(
                p.team_at(team),
                &format!("teams[{i}]"),
                Some(&p.content),
            )
            .map_err(|e| match e {
                AppError::Invalid { field, message } if p.uavs.is_some() || p.ugvs.is_some() => {
                    AppError::invalid(
                        field,
                        format!("at point {} ({}): {message}", p.index, p.team_at(team)),
                    )
                }
                e => e,
            })?;
        }
    }
    let per_seed = points.len() * teams.len();
    let seeds = seeds_of(
        req.seeds,
        req.seed_start,
        req.count,
        per_seed,
        MAX_SWEEP_MISSIONS,
        "point-team pairs",
    )?;
    let (until_ci_half_width, max_count) = until_of(
        req.until_ci_half_width,
        req.max_count,
        seeds.len(),
        MAX_SWEEP_MISSIONS / per_seed,
    )?;
    let spec = SweepSpec {
        base,
        axes,
        teams,
        until: UntilSpec::new(until_ci_half_width, max_count, seeds.len()),
        seeds,
    };
    check_budget(budget, &spec, &points, spec.seeds.len())?;
    let batch = new_batch(StoredSpec::Sweep(spec.clone()), req.tags, req.note)?;
    let missions = sweep_missions(&points, &spec.teams, &spec.seeds, &batch);
    Ok(SweepPlan {
        batch,
        spec,
        points,
        missions,
    })
}

/// `POST /api/sweeps/preview` answer: what a request expands into, before launch.
#[derive(Debug, Serialize)]
pub struct SweepPreview {
    /// Missions it would queue.
    pub mission_count: usize,
    /// Grid points.
    pub point_count: usize,
    /// The normalised request.
    pub request: SweepSpec,
    /// The first points (up to 5).
    pub examples: Vec<PointExample>,
}

/// One point in a preview.
#[derive(Debug, Serialize)]
pub struct PointExample {
    /// Index.
    pub index: u32,
    /// Axis values.
    pub values: Map<String, Value>,
    /// Scenario name.
    pub scenario: String,
}

impl SweepPreview {
    /// The preview of a plan.
    pub fn of(plan: &SweepPlan) -> Self {
        Self {
            mission_count: plan.missions.len(),
            point_count: plan.points.len(),
            request: plan.spec.clone(),
            examples: plan
                .points
                .iter()
                .take(5)
                .map(|p| PointExample {
                    index: p.index,
                    values: plan.spec.point_values(p.index as usize),
                    scenario: p.scenario.clone(),
                })
                .collect(),
        }
    }
}

/// One team's figures at a point.
#[derive(Debug, Clone, Serialize)]
pub struct PointTeam {
    /// Finished runs.
    pub n: usize,
    /// Runs that reached every victim.
    pub succeeded: usize,
    /// `succeeded / n`, null without runs.
    pub success_rate: Option<f64>,
    /// Its 95 % Wilson interval.
    pub success_ci95: Option<[f64; 2]>,
    /// Mean mission time over the successful runs only, s.
    pub mean_s: Option<f64>,
    /// Its 95 % CI.
    pub ci95: Option<[f64; 2]>,
    /// Restricted mean time to full rescue (failures counted), s.
    pub rmst_s: Option<f64>,
    /// Its 95 % CI.
    pub rmst_ci95: Option<[f64; 2]>,
}

impl From<&TeamStats> for PointTeam {
    fn from(t: &TeamStats) -> Self {
        Self {
            n: t.n,
            succeeded: t.successes,
            success_rate: t.success_rate,
            success_ci95: wilson(t.successes, t.n),
            mean_s: t.mission_time_s.mean,
            ci95: t.mission_time_s.ci95,
            rmst_s: t.full_rescue_rmst.map(|r| r.value),
            rmst_ci95: t.full_rescue_rmst.map(|r| r.ci95),
        }
    }
}

/// Both teams at a point.
#[derive(Debug, Clone, Serialize)]
pub struct PointTeams {
    /// Drone-assisted team.
    pub uav_ugv: PointTeam,
    /// Ground robot alone.
    pub slam_ugv: PointTeam,
}

/// One grid point of `GET /api/sweeps/{id}`.
#[derive(Debug, Clone, Serialize)]
pub struct SweepPoint {
    /// Index.
    pub index: u32,
    /// Axis values, by axis name.
    pub values: Map<String, Value>,
    /// Scenario name.
    pub scenario: String,
    /// Its missions by status (retried attempts not counted).
    pub counts: StatusCounts,
    /// Per team.
    pub teams: PointTeams,
    /// RMST of `uav_ugv` against `slam_ugv`, failures counted.
    pub uav_slam_rmst: Option<RmstComparison>,
    /// Probability that a drone-team run rescues everyone sooner.
    pub uav_sooner_a12: Option<EffectSize>,
    /// Mean mission times over the successful runs only.
    pub uav_slam_ratio: Option<Ratio>,
}

/// `GET /api/sweeps/{id}` answer.
#[derive(Debug, Serialize)]
pub struct SweepView {
    /// Id.
    pub id: Uuid,
    /// RFC 3339.
    pub created_at: String,
    /// The normalised request.
    pub request: SweepSpec,
    /// Labels.
    pub tags: Vec<String>,
    /// Free text.
    pub note: String,
    /// Counts and progress (retried attempts not counted).
    #[serde(flatten)]
    pub run: RunProgress,
    /// Grid points, by index.
    pub points: Vec<SweepPoint>,
    /// The widest RMST-ratio CI half-width over the points after each number of seeds.
    pub precision: Vec<Precision>,
}

/// The widest RMST-ratio half-width over the points of `results` (RMSTs alone).
pub(crate) fn widest_over_points(results: &[&(u32, MissionResult)]) -> Option<f64> {
    let mut by_point: std::collections::BTreeMap<u32, Vec<&MissionResult>> = Default::default();
    for (p, r) in results {
        by_point.entry(*p).or_default().push(r);
    }
    let comparisons: Vec<Option<RmstComparison>> = by_point
        .values()
        .map(|rs| crate::domain::stats::rmst_comparison(rs.iter().copied()))
        .collect();
    comparisons::widest(comparisons.iter().map(Option::as_ref))
}

impl SweepView {
    /// The view of a stored sweep (`spec` its request), `results` its finished missions'
    /// results with their points.
    pub fn new(batch: BatchRecord, spec: SweepSpec, results: Vec<(u32, MissionResult)>) -> Self {
        let n_points = spec.point_count();
        let current: Vec<&MissionBrief> = current_missions(&batch.missions).collect();
        let counts = StatusCounts::of(current.iter().copied());
        let mut runs: Vec<Vec<MissionResult>> = vec![Vec::new(); n_points];
        for (p, r) in &results {
            if let Some(v) = runs.get_mut(*p as usize) {
                v.push(r.clone());
            }
        }
        let mut briefs: Vec<Vec<&MissionBrief>> = vec![Vec::new(); n_points];
        for m in &current {
            if let Some(v) = m.point.and_then(|p| briefs.get_mut(p as usize)) {
                v.push(m);
            }
        }
        let points = (0..n_points)
            .map(|i| {
                // The grid shows no curves (`…/points/{i}` serves them): not drawn here.
                let c = compare_teams_with(&runs[i], Curves::Skipped);
                SweepPoint {
                    index: i as u32,
                    values: spec.point_values(i),
                    scenario: briefs[i]
                        .first()
                        .map(|m| m.scenario.clone())
                        .unwrap_or_default(),
                    counts: StatusCounts::of(briefs[i].iter().copied()),
                    teams: PointTeams {
                        uav_ugv: (&c.uav_ugv).into(),
                        slam_ugv: (&c.slam_ugv).into(),
                    },
                    uav_slam_rmst: c.uav_slam_rmst,
                    uav_sooner_a12: c.uav_sooner_a12,
                    uav_slam_ratio: c.uav_slam_ratio,
                }
            })
            .collect();
        let precision =
            comparisons::precision(&spec.seeds, &results, |(_, r)| r.seed, widest_over_points);
        Self {
            id: batch.id,
            created_at: rfc3339(batch.created_at),
            tags: batch.tags,
            note: batch.note,
            run: counts.into(),
            points,
            precision,
            request: spec,
        }
    }
}

/// Header of `GET /api/sweeps/{id}.csv` before the axis columns.
const SWEEP_CSV_HEAD: &[&str] = &["point", "scenario"];
/// Header of `GET /api/sweeps/{id}.csv` after the axis columns.
const SWEEP_CSV_TAIL: &[&str] = &[
    "team",
    "n",
    "succeeded",
    "success_rate",
    "success_ci95_low",
    "success_ci95_high",
    "mean_s",
    "ci95_low",
    "ci95_high",
    "rmst_s",
    "rmst_ci95_low",
    "rmst_ci95_high",
    "uav_slam_rmst_ratio",
    "rmst_ratio_ci95_low",
    "rmst_ratio_ci95_high",
    "uav_sooner_a12",
    "a12_ci95_low",
    "a12_ci95_high",
];

/// The grid as CSV: one row per point × team, one column per axis (named by the axis).
pub fn sweep_csv(view: &SweepView) -> String {
    let num = comparisons::num;
    let mut w = csv::Writer::from_writer(Vec::new());
    let header: Vec<String> = SWEEP_CSV_HEAD
        .iter()
        .map(|s| s.to_string())
        .chain(view.request.axes.iter().map(|a| a.name.clone()))
        .chain(SWEEP_CSV_TAIL.iter().map(|s| s.to_string()))
        .collect();
    let mut rows = vec![header];
    for p in &view.points {
        let (rmst, a12) = (p.uav_slam_rmst, p.uav_sooner_a12);
        for (team, t) in [
            ("uav_ugv", &p.teams.uav_ugv),
            ("slam_ugv", &p.teams.slam_ugv),
        ] {
            let mut row = vec![p.index.to_string(), p.scenario.clone()];
            row.extend(view.request.axes.iter().map(|a| match &p.values[&a.name] {
                Value::String(s) => s.clone(),
                v => v.to_string(),
            }));
            row.extend([
                team.to_owned(),
                t.n.to_string(),
                t.succeeded.to_string(),
                num(t.success_rate),
                num(t.success_ci95.map(|c| c[0])),
                num(t.success_ci95.map(|c| c[1])),
                num(t.mean_s),
                num(t.ci95.map(|c| c[0])),
                num(t.ci95.map(|c| c[1])),
                num(t.rmst_s),
                num(t.rmst_ci95.map(|c| c[0])),
                num(t.rmst_ci95.map(|c| c[1])),
            ]);
            row.extend(comparisons::ratio_a12_cells(rmst.as_ref(), a12.as_ref()));
            rows.push(row);
        }
    }
    for r in &rows {
        // Writing to memory cannot fail; every row has the header's length.
        w.write_record(r)
            .expect("CSV rows have the header's length");
    }
    String::from_utf8(w.into_inner().expect("CSV to memory")).expect("CSV of UTF-8 is UTF-8")
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn axes(v: Value) -> Result<Vec<Axis>, AppError> {
        axes_of(v.as_object().unwrap())
    }

    #[test]
    fn ranges_expand_inclusively_and_round() {
        let a = axes(json!({"radio.loss": {"from": 0.0, "to": 0.5, "step": 0.1}})).unwrap();
        assert_eq!(
            a[0].values,
            vec![
                json!(0.0),
                json!(0.1),
                json!(0.2),
                json!(0.3),
                json!(0.4),
                json!(0.5)
            ]
        );
        let a = axes(json!({"generator.rocks": {"from": 5, "to": 20, "step": 5}})).unwrap();
        assert_eq!(a[0].values, vec![json!(5), json!(10), json!(15), json!(20)]);
        let a = axes(json!({"generator.rocks": {"from": 5, "to": 19, "step": 5}})).unwrap();
        assert_eq!(a[0].values, vec![json!(5), json!(10), json!(15)]);
    }

    #[test]
    fn bad_axes_name_the_field() {
        let field = |v: Value| axes(v).unwrap_err().field().map(str::to_owned).unwrap();
        assert_eq!(field(json!({"radio.los": [0.1]})), "axes.radio.los");
        assert_eq!(field(json!({"noise": []})), "axes.noise");
        assert_eq!(
            field(json!({"time_limit_s": {"from": 1, "to": 5, "step": 0}})),
            "axes.time_limit_s.step"
        );
        assert_eq!(
            field(json!({"time_limit_s": {"from": 5, "to": 1, "step": 1}})),
            "axes.time_limit_s.to"
        );
        assert_eq!(
            field(json!({"radio.loss": [0.1, 0.1]})),
            "axes.radio.loss[1]"
        );
        assert_eq!(field(json!({"noise": true})), "axes.noise");
        assert_eq!(
            field(json!({"generator.seed": {"from": 0, "to": 200, "step": 1},
                          "generator.rocks": {"from": 0, "to": 100, "step": 1}})),
            "axes"
        );
    }

    #[test]
    fn points_are_the_product_last_axis_fastest_in_name_order() {
        let spec = SweepSpec {
            base: Map::new(),
            axes: axes(json!({"radio.loss": [0.0, 0.5], "noise": [false, true]})).unwrap(),
            teams: vec![],
            seeds: vec![],
            until: UntilSpec::default(),
        };
        assert_eq!(spec.axes[0].name, "noise");
        assert_eq!(spec.point_count(), 4);
        let v: Vec<Value> = (0..4)
            .map(|i| Value::Object(spec.point_values(i)))
            .collect();
        assert_eq!(
            v,
            vec![
                json!({"noise": false, "radio.loss": 0.0}),
                json!({"noise": false, "radio.loss": 0.5}),
                json!({"noise": true, "radio.loss": 0.0}),
                json!({"noise": true, "radio.loss": 0.5}),
            ]
        );
    }

    #[test]
    fn axis_paths_set_nested_fields() {
        let mut base = json!({"radio": {"range_m": 3.0}})
            .as_object()
            .unwrap()
            .clone();
        set_path(&mut base, "radio.loss", json!(0.2));
        set_path(&mut base, "generator.rocks", json!(5));
        assert_eq!(
            Value::Object(base),
            json!({"radio": {"range_m": 3.0, "loss": 0.2}, "generator": {"rocks": 5}})
        );
    }
}
