//! A sweep's grid: axes expanded in name order (the last varying fastest), each point
//! the base with its axis values set, checked as a mission request is; the recording
//! budget over the grid; the missions of a plan, seed-major.

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use sim_core::scenario::GeneratorParams;
use sim_core::{Scenario, Team};
use uuid::Uuid;

use super::{AXES, MAX_SWEEP_MISSIONS, MAX_SWEEP_POINTS, PointRequest, SweepRequest};
use crate::domain::budget::{self, RecordingBudget};
use crate::domain::error::DomainError;
use crate::domain::json::parse_value;
use crate::domain::model::{
    CommonOptions, MissionSpec, NewBatch, NewMission, OptionsRequest, ProtocolRequest, StoredSpec,
    UntilSpec,
};
use crate::domain::plan::{check_team, new_batch, seeds_of, teams_of, until_of};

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
    /// The team every other team is compared with (absent: the first drone team, else
    /// the first team; see [`SweepSpec::reference_index`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference: Option<Team>,
    /// The deadline of the deadline view, s (absent: each point's time limit).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deadline_s: Option<f64>,
    /// The one axis to find the crossover along (absent: every numeric axis).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crossover_axis: Option<String>,
    /// Growth until a precision is reached (fields absent when not asked for).
    #[serde(flatten)]
    pub until: UntilSpec,
}

impl SweepSpec {
    /// The index in `teams` of the team the others are compared with: `reference` when
    /// given, else the first team with UAVs, else the first team.
    pub fn reference_index(&self) -> usize {
        self.reference
            .and_then(|r| self.teams.iter().position(|&t| t == r))
            .or_else(|| self.teams.iter().position(|t| t.has_uavs()))
            .unwrap_or(0)
    }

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
    /// The `ugv_controller` axis's value here: what the ground-only team's robots run
    /// (`slam` or `explorer`), if it is an axis.
    pub ugv_controller: Option<sim_core::UgvController>,
    /// The scenario's content.
    pub content: std::sync::Arc<Scenario>,
    /// With `layouts` at this point: the layouts of the scenario's floor every team runs
    /// on (each sent inline with its missions); empty: the scenario as it is.
    pub layouts: Vec<Scenario>,
}

impl Point {
    /// The floors of this point's missions: its layouts, or its scenario as it is.
    pub fn floors(&self) -> Vec<(&str, Option<&Scenario>)> {
        if self.layouts.is_empty() {
            vec![(self.scenario.as_str(), self.scenario_spec.as_ref())]
        } else {
            self.layouts
                .iter()
                .map(|l| (l.name.as_str(), Some(l)))
                .collect()
        }
    }
}

impl Point {
    /// The scenarios this point's missions run on, as the budget counts them: its
    /// layouts, or its scenario's content.
    pub fn budget_floors(&self) -> Vec<&Scenario> {
        if self.layouts.is_empty() {
            vec![&*self.content]
        } else {
            self.layouts.iter().collect()
        }
    }

    /// What `team` of the request is at this point: the `uavs` axis sets a drone team's
    /// UAV count (a SLAM team has none), the `ugvs` axis every team's UGV count.
    pub fn team_at(&self, team: Team) -> Team {
        team_at(team, self.uavs, self.ugvs, self.ugv_controller)
    }
}

/// What `team` of a request is where the `uavs`, `ugvs` and `ugv_controller` axes hold
/// these values: `uavs` sets a drone team's UAV count (a ground team has none), `ugvs`
/// every team's UGV count, `ugv_controller` a ground team's robots.
pub fn team_at(
    team: Team,
    uavs: Option<u8>,
    ugvs: Option<u8>,
    ugv_controller: Option<sim_core::UgvController>,
) -> Team {
    let uavs = match (team.has_uavs(), uavs) {
        (true, Some(k)) => k,
        _ => team.uavs,
    };
    let ugv_controller = match (team.has_uavs(), ugv_controller) {
        (false, Some(c)) => c,
        _ => team.ugv_controller,
    };
    Team {
        uavs,
        ugvs: ugvs.unwrap_or(team.ugvs),
        ugv_controller,
    }
}

/// The recording budget of every mission of `points` × `teams` and of them all on `seeds`
/// seeds (422 naming `base.frame_rate_hz`, or the axis, beyond it).
pub fn check_budget(
    budget: RecordingBudget,
    spec: &SweepSpec,
    points: &[Point],
    seeds: usize,
) -> Result<(), DomainError> {
    // Per mission at `rate`: the largest, the point it is at, and the sum per seed.
    let at_rate = |rate: f64| {
        let (mut largest, mut at, mut per_seed) = (0u64, 0usize, 0u64);
        for (k, p) in points.iter().enumerate() {
            let common = budget::at_rate(&p.common, rate);
            for &team in &spec.teams {
                // Each floor's own (a layout's `arena_size_m` makes it larger than the base).
                for floor in p.budget_floors() {
                    let units = budget::mission_frame_units(floor, p.team_at(team), &common);
                    if units > largest {
                        (largest, at) = (units, k);
                    }
                    per_seed = per_seed.saturating_add(units);
                }
            }
        }
        (largest, at, per_seed)
    };
    let seeds_u = u64::try_from(seeds).unwrap_or(u64::MAX);
    let floors: usize = points.iter().map(|p| p.layouts.len().max(1)).sum();
    let missions = seeds * floors * spec.teams.len();
    let fits = |rate: f64| {
        let (largest, _, per_seed) = at_rate(rate);
        budget.check_mission(largest).is_ok()
            && budget
                .check_batch(per_seed.saturating_mul(seeds_u), missions)
                .is_ok()
    };
    // Every point runs at the base's rate (an axis cannot set it).
    let rate = points.first().map_or(0.0, |p| p.common.frame_rate_hz);
    let (largest, at, per_seed) = at_rate(rate);
    let fitting = || budget::fitting_rate(rate, fits);
    if let Err(e) = budget.check_mission(largest) {
        let values = points
            .get(at)
            .map(|p| spec.point_values(p.index as usize))
            .unwrap_or_default();
        return Err(budget::with_fitting_rate(
            point_error(e, &spec.axes, &values),
            fitting(),
        ));
    }
    for p in points {
        for &team in &spec.teams {
            let t = p.team_at(team);
            for floor in p.budget_floors() {
                budget
                    .check_memory(budget::mission_memory_bytes(floor, t, &p.common), t)
                    .map_err(|e| {
                        point_error(e, &spec.axes, &spec.point_values(p.index as usize))
                    })?;
            }
        }
    }
    budget
        .check_batch(per_seed.saturating_mul(seeds_u), missions)
        .map_err(|e| budget::with_fitting_rate(point_error(e, &[], &Map::new()), fitting()))
}

/// A value of a range or list, rounded to 12 significant digits (so `0.1 × 3` is 0.3).
fn round12(v: f64) -> f64 {
    format!("{v:.11e}").parse().unwrap_or(v)
}

fn axis_values(name: &str, spec: &Value) -> Result<Vec<Value>, DomainError> {
    let field = format!("axes.{name}");
    let values = match spec {
        Value::Array(items) => {
            if items.is_empty() {
                return Err(DomainError::invalid(field, "must hold at least one value"));
            }
            items.clone()
        }
        Value::Object(range) => {
            for k in range.keys() {
                if !["from", "to", "step"].contains(&k.as_str()) {
                    return Err(DomainError::invalid(
                        format!("{field}.{k}"),
                        "unknown field: a range is {\"from\", \"to\", \"step\"}",
                    ));
                }
            }
            let num = |k: &str| -> Result<&serde_json::Number, DomainError> {
                match range.get(k) {
                    Some(Value::Number(n)) if n.as_f64().is_some_and(f64::is_finite) => Ok(n),
                    _ => Err(DomainError::invalid(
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
                return Err(DomainError::invalid(format!("{field}.step"), "must be > 0"));
            }
            if t < f {
                return Err(DomainError::invalid(
                    format!("{field}.to"),
                    "must be at least `from`",
                ));
            }
            let n = ((t - f) / s * (1.0 + 1e-12) + 1e-6).floor() + 1.0;
            if n > MAX_SWEEP_POINTS as f64 {
                return Err(DomainError::invalid(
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
            return Err(DomainError::invalid(
                field,
                "must be a list of values or a range {\"from\", \"to\", \"step\"}",
            ));
        }
    };
    for (i, v) in values.iter().enumerate() {
        if values[..i].contains(v) {
            return Err(DomainError::invalid(
                format!("{field}[{i}]"),
                format!("{v} is listed twice"),
            ));
        }
    }
    Ok(values)
}

/// The axes of a request, checked and expanded, in name order.
pub(crate) fn axes_of(axes: &Map<String, Value>) -> Result<Vec<Axis>, DomainError> {
    let mut out = Vec::with_capacity(axes.len());
    let mut names: Vec<&String> = axes.keys().collect();
    names.sort();
    for name in names {
        if !AXES.contains(&name.as_str()) {
            return Err(DomainError::invalid(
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
        return Err(DomainError::invalid(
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
pub fn point_error(e: DomainError, axes: &[Axis], values: &Map<String, Value>) -> DomainError {
    let DomainError::Invalid { field, message } = e else {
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
            return DomainError::invalid(format!("axes.{}", a.name), format!("{v}: {message}"));
        }
    }
    if field.is_empty() {
        DomainError::invalid("base", message)
    } else {
        DomainError::invalid(format!("base.{field}"), message)
    }
}

/// The generated scenario of `params`, under a name that spells them: the scenario whose
/// floor it fills, if any and unless `own_arena` (a floor of its own size takes nothing
/// of that scenario's but, perhaps, its victim count, which the name spells: so one
/// content has one name, whichever way it was asked for, and two floors of different
/// sizes never share one).
pub fn generated(params: &GeneratorParams, floor: Option<&str>, own_arena: bool) -> Scenario {
    let mut s = sim_core::scenario::generate(params);
    s.name = match floor.filter(|_| !own_arena) {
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
            for (name, inline) in p.floors() {
                for &team in teams {
                    missions.push(NewMission {
                        id: Uuid::now_v7(),
                        batch_id: Some(batch.id),
                        priority: 0,
                        spec: MissionSpec::new(
                            name.to_owned(),
                            p.team_at(team),
                            seed,
                            &p.common,
                            None,
                        ),
                        scenario_spec: inline.cloned(),
                        created_at: batch.created_at,
                        sweep_point: Some(p.index),
                        retry_of: None,
                    });
                }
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

/// The request of point `index` of `base` × `axes`: its axis values, the request the
/// base becomes with them set, and its mission options checked (errors named by
/// [`point_error`]). The frame rate is the base's, filled in by [`sweep_base`].
pub(crate) fn point_request(
    spec: &SweepSpec,
    index: usize,
) -> Result<(Map<String, Value>, PointRequest, CommonOptions), DomainError> {
    let values = spec.point_values(index);
    let mut request = spec.base.clone();
    for (k, v) in &values {
        set_path(&mut request, k, v.clone());
    }
    let req: PointRequest =
        parse_value(Value::Object(request)).map_err(|e| point_error(e, &spec.axes, &values))?;
    let common = CommonOptions::parse(
        OptionsRequest {
            detector: req.detector,
            ugv_start: req.ugv_start,
            noise: req.noise,
            field_noise: req.field_noise,
            sensor_noise: req.sensor_noise,
            time_limit_s: req.time_limit_s,
            frame_rate_hz: req.frame_rate_hz,
            radio: req.radio.clone(),
            protocol: ProtocolRequest {
                ugv_planner: req.ugv_planner,
                spotting: req.spotting,
                visit_order: req.visit_order,
                approach_limit_m: req.approach_limit_m,
                avoid_timeout_s: req.avoid_timeout_s,
                share_sightings: req.share_sightings,
                explorer: req.explorer.clone(),
                endurance: req.endurance,
                uav_flight: req.uav_flight,
            },
        },
        // Filled in by `sweep_base` before resolving.
        f64::NAN,
    )
    .map_err(|e| point_error(e, &spec.axes, &values))?;
    Ok((values, req, common))
}

/// The team sizes a point's request sets (the `uavs` and `ugvs` axes): 1 to 4 each.
pub(crate) fn check_point_sizes(
    req: &PointRequest,
    axes: &[Axis],
    values: &Map<String, Value>,
) -> Result<(), DomainError> {
    if req.ugv_controller == Some(sim_core::UgvController::DroneGuided) {
        return Err(point_error(
            DomainError::invalid(
                "ugv_controller",
                "the ground-only team's robots run `slam` or `explorer` (the drone team's are drone-guided)",
            ),
            axes,
            values,
        ));
    }
    for (name, v, low) in [("uavs", req.uavs, 1), ("ugvs", req.ugvs, 1)] {
        if let Some(n) = v
            && !(low..=4).contains(&n)
        {
            return Err(point_error(
                DomainError::invalid(name, format!("must be {low}–4")),
                axes,
                values,
            ));
        }
    }
    Ok(())
}

/// The first half of planning a sweep: the base checked for what a sweep gives
/// elsewhere, its frame rate filled in (the server's when absent), and its axes
/// expanded. The points are then resolved over the store, and [`plan_sweep`] finishes.
pub fn sweep_base(
    req: &SweepRequest,
    default_frame_rate: f64,
) -> Result<(Map<String, Value>, Vec<Axis>), DomainError> {
    for reserved in [
        "team",
        "seed",
        "pace",
        "scenario_spec",
        "uavs",
        "ugvs",
        "ugv_controller",
    ] {
        if req.base.contains_key(reserved) {
            return Err(DomainError::invalid(
                format!("base.{reserved}"),
                match reserved {
                    "team" => "teams are given by `teams`, beside `base`",
                    "uavs" | "ugvs" => {
                        "team sizes are given by `teams` (or as `uavs` / `ugvs` axes)"
                    }
                    "ugv_controller" => {
                        "the ground team is given by `teams` (or as a `ugv_controller` axis)"
                    }
                    "seed" => "seeds are given by `seeds` or `count`, beside `base`",
                    "pace" => "sweeps run as fast as possible",
                    _ => "a sweep's scenario is `scenario` (a name) or `generator`",
                },
            ));
        }
    }
    let mut base = req.base.clone();
    // Null is absent, as everywhere in requests: the server's rate, stored in the base so
    // that later points (an extension) run at the same rate.
    if base.get("frame_rate_hz").is_none_or(Value::is_null) {
        base.insert("frame_rate_hz".into(), Value::from(default_frame_rate));
    }
    let axes = axes_of(&req.axes.clone().unwrap_or_default())?;
    Ok((base, axes))
}

/// The second half of planning a sweep, once its `points` are resolved: teams, seeds and
/// growth checked, the recording budget held, the batch row and its missions.
pub fn plan_sweep(
    req: SweepRequest,
    base: Map<String, Value>,
    axes: Vec<Axis>,
    points: Vec<Point>,
    budget: RecordingBudget,
) -> Result<SweepPlan, DomainError> {
    let teams = teams_of(req.teams)?;
    if let Some(r) = req.reference
        && !teams.contains(&r)
    {
        return Err(DomainError::invalid(
            "reference",
            format!("{r} is not one of the sweep's teams"),
        ));
    }
    if let Some(d) = req.deadline_s {
        let limit = points
            .iter()
            .map(|p| p.common.time_limit_s)
            .fold(f64::INFINITY, f64::min);
        if !(d.is_finite() && d > 0.0) {
            return Err(DomainError::invalid("deadline_s", "must be a number > 0 s"));
        }
        if d > limit {
            return Err(DomainError::invalid(
                "deadline_s",
                format!(
                    "must be at most the time limit ({limit} s): a run says nothing about \
                     times after it stopped"
                ),
            ));
        }
    }
    if let Some(name) = &req.crossover_axis {
        let field = |m: String| Err(DomainError::invalid("crossover_axis", m));
        match axes.iter().find(|a| a.name == *name) {
            None => return field(format!("{name} is not an axis of this sweep")),
            Some(_) if super::view::LAYOUT_SEED_AXES.contains(&name.as_str()) => {
                return field(format!(
                    "{name} is a layout seed, a category: a crossover needs a quantity"
                ));
            }
            Some(a) if !a.values.iter().all(Value::is_number) => {
                return field(format!(
                    "{name} is not a numeric axis: a crossover needs numbers to interpolate"
                ));
            }
            Some(a) if a.values.len() < 2 => {
                return field(format!(
                    "{name} has one value: a crossover needs at least two points"
                ));
            }
            Some(_) => {}
        }
    }
    for p in &points {
        let here: Vec<Team> = teams.iter().map(|&t| p.team_at(t)).collect();
        for (i, t) in here.iter().enumerate() {
            if let Some(j) = here[..i].iter().position(|u| u == t) {
                return Err(DomainError::invalid(
                    format!("teams[{i}]"),
                    format!(
                        "at point {} both teams[{j}] and teams[{i}] are {t}: the `uavs`, \
                         `ugvs` or `ugv_controller` axis makes them one team",
                        p.index
                    ),
                ));
            }
        }
    }
    for p in &points {
        for (i, &team) in teams.iter().enumerate() {
            check_team(p.team_at(team), &format!("teams[{i}]"), Some(&p.content)).map_err(|e| {
                match e {
                    DomainError::Invalid { field, message }
                        if p.uavs.is_some() || p.ugvs.is_some() =>
                    {
                        DomainError::invalid(
                            field,
                            format!("at point {} ({}): {message}", p.index, p.team_at(team)),
                        )
                    }
                    e => e,
                }
            })?;
        }
    }
    let per_seed = points.iter().map(|p| p.layouts.len().max(1)).sum::<usize>() * teams.len();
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
        reference: req.reference,
        deadline_s: req.deadline_s,
        crossover_axis: req.crossover_axis,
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

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn axes(v: Value) -> Result<Vec<Axis>, DomainError> {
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
            reference: None,
            deadline_s: None,
            crossover_axis: None,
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
