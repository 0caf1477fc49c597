//! A site report's request: the report's own fields taken out (compositions, seeds,
//! deadline, level, costs, an inline site), the rest the base of a sweep with no axes,
//! planned by the sweep's code; the normalised spec that is stored, and the site.

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use sim_core::{Scenario, Team};

use crate::domain::budget::RecordingBudget;
use crate::domain::error::DomainError;
use crate::domain::json::parse_value;
use crate::domain::model::{NewBatch, NewMission, StoredSpec, UntilSpec};
use crate::domain::sweeps::{Point, SweepRequest, SweepSpec, plan_sweep};

/// The compositions a report fields when the request names none: one and two explorers,
/// then one drone with one ground robot, two with one, two with two.
pub const DEFAULT_COMPOSITIONS: [&str; 5] = [
    "explorer_ugv",
    "explorer_2ugv",
    "uav_ugv",
    "2uav_1ugv",
    "2uav_2ugv",
];

/// The level a composition's probability within the deadline must reach, by default.
pub const DEFAULT_LEVEL: f64 = 0.9;

/// Fewer layouts than this and the report warns (`few_layouts`).
pub const FEW_LAYOUTS: usize = 10;

/// [`DEFAULT_COMPOSITIONS`] as teams.
pub fn default_compositions() -> Vec<Team> {
    DEFAULT_COMPOSITIONS
        .iter()
        .filter_map(|n| n.parse().ok())
        .collect()
}

/// `POST /api/reports` body: a JSON object with the site (`scenario`, `scenario_spec` or
/// `generator`), `layouts`, `compositions`, `seeds`, `deadline_s`, `level`, `costs`,
/// `tags`, `note` and any mission option as a batch takes it.
#[derive(Debug, Clone, Deserialize)]
#[serde(transparent)]
pub struct ReportRequest(pub Map<String, Value>);

/// What a robot of each kind costs (robots as the cost: one each by default).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Costs {
    /// One drone, in the planner's unit.
    #[serde(default = "one")]
    pub uav: f64,
    /// One ground robot.
    #[serde(default = "one")]
    pub ugv: f64,
}

fn one() -> f64 {
    1.0
}

impl Default for Costs {
    fn default() -> Self {
        Self { uav: 1.0, ugv: 1.0 }
    }
}

impl Costs {
    /// What `team` costs: its drones and ground robots at their prices.
    pub fn of(&self, team: Team) -> f64 {
        f64::from(team.uavs) * self.uav + f64::from(team.ugvs) * self.ugv
    }
}

/// What a report is about: its site as the missions run it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Site {
    /// The site's scenario name (the base of its layouts; a generated floor's name).
    pub name: String,
    /// The arena's size `[x, y]`, m (the layouts' floor).
    pub arena_m: [f64; 2],
    /// Victims per layout, `[fewest, most]`.
    pub victims: [usize; 2],
    /// Layouts run (0: the scenario as it is).
    pub layouts: usize,
}

impl Site {
    /// The site of a resolved point: its layouts, or its scenario as it is.
    pub fn of(point: &Point) -> Self {
        let floors = point.budget_floors();
        let count = |s: &Scenario| s.victims.len();
        Self {
            name: point.scenario.clone(),
            arena_m: floors.first().map_or([0.0, 0.0], |s| s.arena.size),
            victims: [
                floors.iter().map(|s| count(s)).min().unwrap_or(0),
                floors.iter().map(|s| count(s)).max().unwrap_or(0),
            ],
            layouts: point.layouts.len(),
        }
    }
}

/// The normalised report request, stored (`batches.kind = 'report'`) and answered.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReportSpec {
    /// The site and mission options as given (`scenario` the inline site's name when
    /// `scenario_spec` was sent; `frame_rate_hz` filled in): the sweep's base.
    pub base: Map<String, Value>,
    /// The teams fielded, in the request's order.
    pub compositions: Vec<Team>,
    /// Every seed, run by every composition on every layout.
    pub seeds: Vec<u64>,
    /// The deadline, s (at most the time limit).
    pub deadline_s: f64,
    /// The probability within the deadline a composition must reach, in (0, 1).
    pub level: f64,
    /// What a robot of each kind costs.
    pub costs: Costs,
    /// The site sent inline (absent: a built-in, stored or generated one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scenario_spec: Option<Scenario>,
    /// The site as planned.
    pub site: Site,
}

impl ReportSpec {
    /// The sweep this report runs: its base, no axes, its compositions and seeds.
    pub fn sweep(&self) -> SweepSpec {
        SweepSpec {
            base: self.base.clone(),
            axes: Vec::new(),
            teams: self.compositions.clone(),
            seeds: self.seeds.clone(),
            reference: None,
            deadline_s: Some(self.deadline_s),
            crossover_axis: None,
            until: UntilSpec::default(),
        }
    }

    /// Missions each seed runs: every composition on every layout.
    pub fn per_seed(&self) -> usize {
        self.site.layouts.max(1) * self.compositions.len()
    }
}

/// A report request split: the sweep it plans and the report's own fields.
#[derive(Debug, Clone)]
pub struct ReportParts {
    /// The sweep with no axes (its errors are renamed by [`report_error`]).
    pub sweep: SweepRequest,
    /// The site sent inline.
    pub scenario_spec: Option<Scenario>,
    /// The level, checked.
    pub level: f64,
    /// The costs, checked.
    pub costs: Costs,
}

/// Field `name` of `map`, typed (absent or null: `None`), taken out of it; errors name
/// the field by its path in the request.
fn take<T: DeserializeOwned>(
    map: &mut Map<String, Value>,
    name: &str,
) -> Result<Option<T>, DomainError> {
    #[derive(Deserialize)]
    struct One<T> {
        v: Option<T>,
    }
    let Some(v) = map.remove(name) else {
        return Ok(None);
    };
    let mut wrapped = Map::new();
    wrapped.insert("v".into(), v);
    parse_value::<One<T>>(Value::Object(wrapped))
        .map(|o| o.v)
        .map_err(|e| match e {
            DomainError::Invalid { field, message } => {
                let rest = field.strip_prefix('v').unwrap_or("");
                DomainError::invalid(format!("{name}{rest}"), message)
            }
            e => e,
        })
}

/// Fields a report does not take, and what to give instead.
const NOT_IN_A_REPORT: &[(&str, &str)] = &[
    ("team", "a report's teams are `compositions`"),
    ("teams", "a report's teams are `compositions`"),
    ("uavs", "a report's teams are `compositions`"),
    ("ugvs", "a report's teams are `compositions`"),
    ("ugv_controller", "a report's teams are `compositions`"),
    ("seed", "a report's seeds are `seeds` (default [0])"),
    ("count", "a report's seeds are `seeds` (default [0])"),
    ("seed_start", "a report's seeds are `seeds` (default [0])"),
    ("pace", "reports run as fast as possible"),
];

/// Split a report request (module docs): the report's fields checked, the rest the base
/// of a sweep with no axes.
pub fn split(req: ReportRequest) -> Result<ReportParts, DomainError> {
    let mut base = req.0;
    for (name, why) in NOT_IN_A_REPORT {
        if base.contains_key(*name) {
            return Err(DomainError::invalid(*name, *why));
        }
    }
    let compositions: Vec<Team> =
        take(&mut base, "compositions")?.unwrap_or_else(default_compositions);
    if compositions.is_empty() {
        return Err(DomainError::invalid(
            "compositions",
            "must name at least one team",
        ));
    }
    let seeds: Vec<u64> = take(&mut base, "seeds")?.unwrap_or_else(|| vec![0]);
    // Checked by the sweep's planner (> 0 and at most the time limit).
    let deadline_s: Option<f64> = take(&mut base, "deadline_s")?;
    let level: f64 = take(&mut base, "level")?.unwrap_or(DEFAULT_LEVEL);
    if !(level > 0.0 && level < 1.0) {
        return Err(DomainError::invalid(
            "level",
            "must be a probability strictly between 0 and 1",
        ));
    }
    let costs: Costs = take(&mut base, "costs")?.unwrap_or_default();
    for (name, c) in [("uav", costs.uav), ("ugv", costs.ugv)] {
        if !(c.is_finite() && c >= 0.0) {
            return Err(DomainError::invalid(
                format!("costs.{name}"),
                "must be a finite number ≥ 0",
            ));
        }
    }
    let tags: Option<Vec<String>> = take(&mut base, "tags")?;
    let note: Option<String> = take(&mut base, "note")?;
    let scenario_spec: Option<Scenario> = take(&mut base, "scenario_spec")?;
    let has = |k: &str| base.get(k).is_some_and(|v| !v.is_null());
    if let Some(s) = &scenario_spec {
        if has("scenario") {
            return Err(DomainError::invalid(
                "scenario_spec",
                "give either `scenario` (a name) or `scenario_spec` (inline), not both",
            ));
        }
        base.insert("scenario".into(), Value::from(s.name.clone()));
    } else if !has("scenario") && !has("generator") {
        return Err(DomainError::invalid(
            "scenario",
            "required: the site, as a scenario name, `scenario_spec` or `generator`",
        ));
    }
    Ok(ReportParts {
        sweep: SweepRequest {
            base,
            axes: None,
            teams: Some(compositions),
            reference: None,
            seeds: Some(seeds),
            seed_start: None,
            count: None,
            until_ci_half_width: None,
            max_count: None,
            deadline_s,
            crossover_axis: None,
            tags,
            note,
        },
        scenario_spec,
        level,
        costs,
    })
}

/// A sweep's refusal in the report's words: `base.<field>` is the request's `<field>`,
/// `teams` its `compositions`.
pub fn report_error(e: DomainError) -> DomainError {
    let DomainError::Invalid { field, message } = e else {
        return e;
    };
    let field = if field == "base" {
        "body".to_owned()
    } else if let Some(rest) = field.strip_prefix("base.") {
        rest.to_owned()
    } else if let Some(rest) = field.strip_prefix("teams") {
        format!("compositions{rest}")
    } else {
        field
    };
    DomainError::Invalid {
        field,
        message: message.replace("teams[", "compositions["),
    }
}

/// A report request planned: the batch row (kind `report`), its spec and missions.
#[derive(Debug)]
pub struct ReportPlan {
    /// The batch row.
    pub batch: NewBatch,
    /// The normalised request.
    pub spec: ReportSpec,
    /// The site's one point, resolved.
    pub point: Point,
    /// Every mission, seed-major (each composition on each layout per seed).
    pub missions: Vec<NewMission>,
}

/// The second half of planning a report, once the site is resolved into its one
/// `point` (the base's frame rate filled in): compositions, seeds, the deadline (> 0, at
/// most the time limit) and the recording budget checked by the sweep's planner.
pub fn plan_report(
    parts: ReportParts,
    base: Map<String, Value>,
    point: Point,
    budget: RecordingBudget,
) -> Result<ReportPlan, DomainError> {
    let limit = point.common.time_limit_s;
    let plan =
        plan_sweep(parts.sweep, base, Vec::new(), vec![point], budget).map_err(report_error)?;
    let point = plan.points.into_iter().next().ok_or_else(|| {
        DomainError::invalid("scenario", "the site resolved to no point (unexpected)")
    })?;
    let spec = ReportSpec {
        deadline_s: plan.spec.deadline_s.unwrap_or(limit),
        base: plan.spec.base,
        compositions: plan.spec.teams,
        seeds: plan.spec.seeds,
        level: parts.level,
        costs: parts.costs,
        scenario_spec: parts.scenario_spec,
        site: Site::of(&point),
    };
    let mut batch = plan.batch;
    batch.request = StoredSpec::Report(spec.clone());
    Ok(ReportPlan {
        batch,
        spec,
        point,
        missions: plan.missions,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn req(v: Value) -> ReportRequest {
        ReportRequest(v.as_object().unwrap().clone())
    }

    fn field(v: Value) -> String {
        split(req(v)).unwrap_err().field().unwrap().to_owned()
    }

    #[test]
    fn defaults_are_the_five_compositions_seed_zero_and_ninety_percent() {
        let p = split(req(json!({"scenario": "scenario-1"}))).unwrap();
        assert_eq!(
            p.sweep
                .teams
                .unwrap()
                .iter()
                .map(|t| t.to_string())
                .collect::<Vec<_>>(),
            DEFAULT_COMPOSITIONS
        );
        assert_eq!(p.sweep.seeds, Some(vec![0]));
        assert_eq!(
            (p.level, p.sweep.deadline_s, p.costs),
            (0.9, None, Costs::default())
        );
        assert_eq!(
            p.sweep.base,
            *json!({"scenario": "scenario-1"}).as_object().unwrap()
        );
    }

    #[test]
    fn bad_report_fields_are_named() {
        let s = |mut extra: Value| {
            extra["scenario"] = json!("scenario-1");
            extra
        };
        assert_eq!(field(s(json!({"compositions": []}))), "compositions");
        assert_eq!(
            field(s(json!({"compositions": ["uav_ugv", "9uav_1ugv"]}))),
            "compositions[1]"
        );
        assert_eq!(field(s(json!({"deadline_s": "soon"}))), "deadline_s");
        assert_eq!(field(s(json!({"level": 1}))), "level");
        assert_eq!(field(s(json!({"level": 0.0}))), "level");
        assert_eq!(field(s(json!({"level": "high"}))), "level");
        assert_eq!(field(s(json!({"costs": {"uav": -1}}))), "costs.uav");
        assert_eq!(field(s(json!({"costs": {"boat": 1}}))), "costs.boat");
        assert_eq!(field(s(json!({"team": "uav_ugv"}))), "team");
        assert_eq!(field(s(json!({"seeds": [1, -1]}))), "seeds[1]");
        assert_eq!(field(json!({"layouts": {"count": 3}})), "scenario");
    }

    #[test]
    fn sweep_errors_read_in_the_reports_words() {
        let e = report_error(DomainError::invalid("base.time_limit_s", "too long"));
        assert_eq!(e.field(), Some("time_limit_s"));
        let e = report_error(DomainError::invalid(
            "teams[2].uavs",
            "both teams[0] and teams[2]",
        ));
        assert_eq!(
            e,
            DomainError::invalid(
                "compositions[2].uavs",
                "both compositions[0] and compositions[2]"
            )
        );
    }

    #[test]
    fn costs_count_robots_by_kind() {
        let c = Costs { uav: 3.0, ugv: 1.0 };
        assert_eq!(c.of("2uav_1ugv".parse().unwrap()), 7.0);
        assert_eq!(c.of(Team::explorer(2)), 2.0);
    }
}
