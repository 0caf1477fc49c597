//! What is answered about a sweep: its preview before launch, the grid of figures per
//! point and team (`GET /api/sweeps/{id}`), and that grid as CSV.

use serde::Serialize;
use serde_json::{Map, Value};
use sim_core::MissionResult;
use uuid::Uuid;

use super::{SweepPlan, SweepSpec};
use crate::domain::comparisons::{self, Precision};
use crate::domain::model::{
    BatchRecord, MissionBrief, RunProgress, RunResult, StatusCounts, current_missions, rfc3339,
};
use crate::domain::stats::crossover::{Crossover, Words, crossover};
use crate::domain::stats::deadline::{Within, within};
use crate::domain::stats::survival::{EffectSize, RmstComparison};
use std::collections::BTreeMap;

use sim_core::Team;

use crate::domain::stats::{
    Curves, Ratio, TeamStats, compare_pair, full_rescue, pairs_of, restriction, team_stats_with,
    wilson,
};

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
    /// The composition this team of the request is at this point (the `uavs`, `ugvs`
    /// and `ugv_controller` axes set it).
    pub team: Team,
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
    /// The probability of reaching everyone within the sweep's deadline (`deadline_s`,
    /// default the time limit), Kaplan–Meier, with its interval; null without runs.
    pub within_deadline: Option<Within>,
}

impl From<&TeamStats> for PointTeam {
    fn from(t: &TeamStats) -> Self {
        Self {
            team: t.team,
            n: t.n,
            succeeded: t.successes,
            success_rate: t.success_rate,
            success_ci95: wilson(t.successes, t.n),
            mean_s: t.mission_time_s.mean,
            ci95: t.mission_time_s.ci95,
            rmst_s: t.full_rescue_rmst.map(|r| r.value),
            rmst_ci95: t.full_rescue_rmst.map(|r| r.ci95),
            within_deadline: None,
        }
    }
}

/// One team of a sweep against its reference, over some runs (a point's, or the points
/// pooled over a layout-seed axis).
#[derive(Debug, Clone, Serialize)]
pub struct TeamVsReference {
    /// The team compared (its name in the request).
    pub team: Team,
    /// The team it is compared with (the request's `reference`).
    pub reference: Team,
    /// The side whose times are divided (`team` or `reference`): the drone team when the
    /// two are of different kinds, else `team`.
    pub first: Team,
    /// The other side.
    pub second: Team,
    /// RMST of `first` against `second` (difference `first − second`, ratio
    /// `first ÷ second`), failures counted.
    pub rmst: Option<RmstComparison>,
    /// Probability that a run of `first` rescues everyone sooner than a run of `second`.
    pub first_sooner_a12: Option<EffectSize>,
    /// Mean mission times of `first` ÷ `second`, over the successful runs only.
    pub mission_time_ratio: Option<Ratio>,
    /// The paired section (both sides on the same layouts and seeds).
    pub paired: Option<crate::domain::stats::paired::Paired>,
    /// What the reader must know before trusting the figures.
    pub warnings: Vec<crate::domain::stats::verdict::Warning>,
    /// One sentence built from the numbers; null unless both sides have runs.
    pub verdict: Option<String>,
}

/// The request's teams as they are at a point whose axis values are `values`.
fn teams_at(spec: &SweepSpec, values: &Map<String, Value>) -> Vec<Team> {
    let uavs = values.get("uavs").and_then(Value::as_u64).map(|n| n as u8);
    let ugvs = values.get("ugvs").and_then(Value::as_u64).map(|n| n as u8);
    let ctl = values
        .get("ugv_controller")
        .and_then(|v| serde_json::from_value(v.clone()).ok());
    spec.teams
        .iter()
        .map(|&t| super::team_at(t, uavs, ugvs, ctl))
        .collect()
}

/// Which of a team and its reference is divided by the other (`first ÷ second`) and what
/// the sentences call them: the drone team first when the two are of different kinds,
/// else the team first.
fn orientation(team: Team, reference: Team) -> (Team, Team, [&'static str; 2]) {
    if team.has_uavs() == reference.has_uavs() {
        (team, reference, ["team", "reference team"])
    } else if reference.has_uavs() {
        (reference, team, crate::domain::stats::verdict::DRONE_GROUND)
    } else {
        (team, reference, crate::domain::stats::verdict::DRONE_GROUND)
    }
}

/// Every team of the request but the reference against the reference, over `runs` (on
/// `scenario`), the teams being `here` (the request's, as they are at these runs).
fn against_reference(
    spec: &SweepSpec,
    here: &[Team],
    scenario: &str,
    runs: &[MissionResult],
) -> Vec<TeamVsReference> {
    let r = spec.reference_index();
    (0..spec.teams.len())
        .filter(|&k| k != r)
        .map(|k| {
            let (team, reference) = (here[k], here[r]);
            let (first, second, sides) = orientation(team, reference);
            let c = compare_pair(runs, first, second, Curves::Skipped);
            let crate::domain::stats::Assessment {
                paired,
                warnings,
                verdict,
            } = crate::domain::stats::assess_with(scenario, runs, &c, sides);
            TeamVsReference {
                team: spec.teams[k],
                reference: spec.teams[r],
                first: if first == team {
                    spec.teams[k]
                } else {
                    spec.teams[r]
                },
                second: if first == team {
                    spec.teams[r]
                } else {
                    spec.teams[k]
                },
                rmst: c.uav_slam_rmst,
                first_sooner_a12: c.uav_sooner_a12,
                mission_time_ratio: c.uav_slam_ratio,
                paired,
                warnings,
                verdict,
            }
        })
        .collect()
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
    /// Per team of the request, by its name in the request.
    pub teams: BTreeMap<String, PointTeam>,
    /// Every team but the reference against the reference, in the request's order.
    pub comparisons: Vec<TeamVsReference>,
    /// Deprecated (the first comparison's `rmst`).
    pub uav_slam_rmst: Option<RmstComparison>,
    /// Deprecated (the first comparison's `first_sooner_a12`).
    pub uav_sooner_a12: Option<EffectSize>,
    /// Deprecated (the first comparison's `mission_time_ratio`).
    pub uav_slam_ratio: Option<Ratio>,
    /// The first comparison's paired section.
    pub paired: Option<crate::domain::stats::paired::Paired>,
    /// The first comparison's warnings.
    pub warnings: Vec<crate::domain::stats::verdict::Warning>,
    /// The first comparison's verdict.
    pub verdict: Option<String>,
}

/// A sweep's points pooled over a layout-seed axis (`generator.seed`, `layouts.seed`):
/// the points that agree on every other axis, their runs compared as one experiment on
/// many layouts (paired, the bootstrap resampling layouts).
#[derive(Debug, Clone, Serialize)]
pub struct PooledPoints {
    /// The layout-seed axis pooled over.
    pub over: String,
    /// The other axes' values.
    pub values: Map<String, Value>,
    /// The points pooled.
    pub points: Vec<u32>,
    /// What the layouts are of (the points' scenario with the seed as `*`).
    pub scenario: String,
    /// Per team of the request, over the pooled runs.
    pub teams: BTreeMap<String, PointTeam>,
    /// Every team but the reference against the reference.
    pub comparisons: Vec<TeamVsReference>,
}

/// The crossover of one team against its reference along one numeric axis.
#[derive(Debug, Clone, Serialize)]
pub struct SweepCrossover {
    /// The axis.
    pub axis: String,
    /// The other axes' values held (a layout-seed axis is pooled, not held).
    pub values: Map<String, Value>,
    /// The points along the axis, in its order.
    pub points_along: Vec<u32>,
    /// The team compared (its name in the request).
    pub team: Team,
    /// Its reference.
    pub reference: Team,
    /// The side whose times are divided (the drone team when one side flies drones).
    pub first: Team,
    /// The other side.
    pub second: Team,
    /// The figures, the crossings, the warnings and the sentence.
    #[serde(flatten)]
    pub crossover: Crossover,
}

/// An axis in the sentences' words, and its unit.
pub fn axis_words(axis: &str) -> (&'static str, &'static str) {
    let leaf = axis.rsplit('.').next().unwrap_or(axis);
    match leaf {
        "arena_size_m" => ("arena side", "m"),
        "rocks_per_m2" => ("rocks per m²", ""),
        "rocks" => ("rock count", ""),
        "victims" => ("victim count", ""),
        "victims_per_100m2" => ("victims per 100 m²", ""),
        "time_limit_s" => ("time limit", "s"),
        "loss" => ("radio loss", ""),
        "uavs" => ("drone count", ""),
        "ugvs" => ("ground robot count", ""),
        "count" => ("layout count", ""),
        _ => ("axis value", ""),
    }
}

/// A team's observations of full rescue among `runs` (cancelled runs left out).
fn observations(
    team: Team,
    runs: &[MissionResult],
) -> Vec<crate::domain::stats::survival::Observation> {
    runs.iter()
        .filter(|r| r.team == team && r.outcome != sim_core::Outcome::Cancelled)
        .map(full_rescue)
        .collect()
}

/// The crossovers of a sweep (see [`SweepView::crossovers`]): along every axis whose
/// values are all numbers (at least two of them; not a layout seed), grouped by the other
/// axes' values.
fn crossovers(
    spec: &SweepSpec,
    points: &[SweepPoint],
    runs: &[Vec<MissionResult>],
) -> Vec<SweepCrossover> {
    let mut out = Vec::new();
    let r = spec.reference_index();
    for axis in &spec.axes {
        if spec
            .crossover_axis
            .as_ref()
            .is_some_and(|a| *a != axis.name)
            || LAYOUT_SEED_AXES.contains(&axis.name.as_str())
            || axis.values.len() < 2
            || !axis.values.iter().all(Value::is_number)
        {
            continue;
        }
        let mut groups: Vec<(Map<String, Value>, Vec<u32>)> = Vec::new();
        for p in points {
            let mut rest = p.values.clone();
            rest.retain(|k, _| *k != axis.name && !LAYOUT_SEED_AXES.contains(&k.as_str()));
            match groups.iter_mut().find(|(v, _)| *v == rest) {
                Some((_, idx)) => idx.push(p.index),
                None => groups.push((rest, vec![p.index])),
            }
        }
        let (axis_label, unit) = axis_words(&axis.name);
        for (values, idx) in groups {
            // Per axis value, the group's points there (several with a layout-seed axis).
            let mut along: Vec<(f64, Vec<u32>)> = Vec::new();
            for &i in &idx {
                let x = points[i as usize].values[&axis.name]
                    .as_f64()
                    .unwrap_or(f64::NAN);
                match along.iter_mut().find(|(v, _)| *v == x) {
                    Some((_, v)) => v.push(i),
                    None => along.push((x, vec![i])),
                }
            }
            for k in (0..spec.teams.len()).filter(|&k| k != r) {
                let mut sides = None;
                let mut deadline = spec.deadline_s.unwrap_or(f64::INFINITY);
                let at: Vec<(f64, Vec<crate::domain::stats::paired::Pair>)> = along
                    .iter()
                    .map(|(x, pts)| {
                        let here = teams_at(spec, &points[pts[0] as usize].values);
                        let (first, second, words) = orientation(here[k], here[r]);
                        let first_is_team = first == here[k];
                        sides.get_or_insert((first_is_team, words));
                        let all: Vec<MissionResult> = pts
                            .iter()
                            .flat_map(|&i| runs[i as usize].iter().cloned())
                            .collect();
                        if spec.deadline_s.is_none() && !all.is_empty() {
                            deadline = deadline.min(restriction(&all));
                        }
                        (*x, pairs_of(&all, first, second))
                    })
                    .collect();
                let Some((first_is_team, words)) = sides else {
                    continue;
                };
                let (team, reference) = (spec.teams[k], spec.teams[r]);
                let (first, second) = if first_is_team {
                    (team, reference)
                } else {
                    (reference, team)
                };
                let names = [
                    format!("the {} ({first})", words[0]),
                    format!("the {} ({second})", words[1]),
                ];
                let deadline = if deadline.is_finite() {
                    deadline
                } else {
                    spec.base
                        .get("time_limit_s")
                        .and_then(Value::as_f64)
                        .unwrap_or(sim_core::MissionOptions::default().time_limit_s)
                };
                let crossover = crossover(
                    &at,
                    deadline,
                    Words {
                        sides: [&names[0], &names[1]],
                        axis: axis_label,
                        unit,
                    },
                );
                let mut points_along: Vec<(f64, u32)> = along
                    .iter()
                    .flat_map(|(x, v)| v.iter().map(move |&i| (*x, i)))
                    .collect();
                points_along.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                out.push(SweepCrossover {
                    axis: axis.name.clone(),
                    values: values.clone(),
                    points_along: points_along.into_iter().map(|(_, i)| i).collect(),
                    team,
                    reference,
                    first,
                    second,
                    crossover,
                });
            }
        }
    }
    out
}

/// Axes whose values are layout seeds: categories, not quantities.
pub const LAYOUT_SEED_AXES: &[&str] = &["generator.seed", "layouts.seed"];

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
    /// With a layout-seed axis: the points pooled over it, one entry per combination of
    /// the other axes' values (empty without one).
    pub pooled: Vec<PooledPoints>,
    /// Along each numeric axis, for each combination of the other axes' values (a
    /// layout-seed axis pooled) and each team against its reference: where the RMST ratio
    /// and the deadline probabilities cross (`stats::crossover`).
    pub crossovers: Vec<SweepCrossover>,
    /// The widest RMST-ratio CI half-width over the points after each number of seeds.
    pub precision: Vec<Precision>,
}

/// The widest RMST-ratio half-width over the points of `results` (RMSTs alone).
pub(crate) fn widest_over_points(results: &[&(u32, RunResult)]) -> Option<f64> {
    let mut by_point: std::collections::BTreeMap<u32, Vec<&MissionResult>> = Default::default();
    for (p, r) in results {
        by_point.entry(*p).or_default().push(&r.result);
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
    pub fn new(batch: BatchRecord, spec: SweepSpec, results: Vec<(u32, RunResult)>) -> Self {
        let n_points = spec.point_count();
        let current: Vec<&MissionBrief> = current_missions(&batch.missions).collect();
        let counts = StatusCounts::of(current.iter().copied());
        let mut runs: Vec<Vec<MissionResult>> = vec![Vec::new(); n_points];
        for (p, r) in &results {
            if let Some(v) = runs.get_mut(*p as usize) {
                v.push(r.result.clone());
            }
        }
        let mut briefs: Vec<Vec<&MissionBrief>> = vec![Vec::new(); n_points];
        for m in &current {
            if let Some(v) = m.point.and_then(|p| briefs.get_mut(p as usize)) {
                v.push(m);
            }
        }
        let scenario_of = |i: usize| {
            // On layouts, the point's scenario is their base.
            briefs[i]
                .first()
                .map(|m| match sim_core::scenario::layout_family(&m.scenario) {
                    Some((base, _)) => base.to_owned(),
                    None => m.scenario.clone(),
                })
                .unwrap_or_default()
        };
        let team_map = |here: &[Team], runs: &[MissionResult]| -> BTreeMap<String, PointTeam> {
            let deadline = spec.deadline_s.unwrap_or_else(|| restriction(runs));
            spec.teams
                .iter()
                .zip(here)
                .map(|(t, &h)| {
                    let st = team_stats_with(h, runs, Curves::Skipped);
                    let mut row: PointTeam = (&st).into();
                    row.within_deadline = within(&observations(h, runs), deadline);
                    (t.to_string(), row)
                })
                .collect()
        };
        let points: Vec<SweepPoint> = (0..n_points)
            .map(|i| {
                let values = spec.point_values(i);
                let here = teams_at(&spec, &values);
                let scenario = scenario_of(i);
                let comparisons = against_reference(&spec, &here, &scenario, &runs[i]);
                let first = comparisons.first();
                SweepPoint {
                    index: i as u32,
                    teams: team_map(&here, &runs[i]),
                    values,
                    counts: StatusCounts::of(briefs[i].iter().copied()),
                    uav_slam_rmst: first.and_then(|c| c.rmst),
                    uav_sooner_a12: first.and_then(|c| c.first_sooner_a12),
                    uav_slam_ratio: first.and_then(|c| c.mission_time_ratio.clone()),
                    paired: first.and_then(|c| c.paired.clone()),
                    warnings: first.map(|c| c.warnings.clone()).unwrap_or_default(),
                    verdict: first.and_then(|c| c.verdict.clone()),
                    comparisons,
                    scenario,
                }
            })
            .collect();
        let mut pooled = Vec::new();
        if let Some(over) = spec
            .axes
            .iter()
            .find(|a| LAYOUT_SEED_AXES.contains(&a.name.as_str()))
        {
            let mut groups: Vec<(Map<String, Value>, Vec<u32>)> = Vec::new();
            for p in &points {
                let mut rest = p.values.clone();
                rest.remove(&over.name);
                match groups.iter_mut().find(|(v, _)| *v == rest) {
                    Some((_, idx)) => idx.push(p.index),
                    None => groups.push((rest, vec![p.index])),
                }
            }
            for (values, idx) in groups {
                let all: Vec<MissionResult> = idx
                    .iter()
                    .flat_map(|&i| runs[i as usize].iter().cloned())
                    .collect();
                let first = idx[0] as usize;
                let here = teams_at(&spec, &points[first].values);
                let scenario =
                    match points[first].values.get(&over.name) {
                        Some(v) if over.name == "generator.seed" => points[first]
                            .scenario
                            .replacen(&format!("-s{v}-"), "-s*-", 1),
                        _ => points[first].scenario.clone(),
                    };
                pooled.push(PooledPoints {
                    over: over.name.clone(),
                    teams: team_map(&here, &all),
                    comparisons: against_reference(&spec, &here, &scenario, &all),
                    values,
                    points: idx,
                    scenario,
                });
            }
        }
        let crossovers = crossovers(&spec, &points, &runs);
        let precision =
            comparisons::precision(&spec.seeds, &results, |(_, r)| r.seed, widest_over_points);
        Self {
            id: batch.id,
            created_at: rfc3339(batch.created_at),
            tags: batch.tags,
            note: batch.note,
            run: counts.into(),
            points,
            pooled,
            crossovers,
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
    "ratio_of",
];
/// Header of `GET /api/sweeps/{id}.csv` after the paired columns: the deadline view and
/// the crossover of the row's comparison.
const SWEEP_CSV_CROSSOVER: &[&str] = &[
    "deadline_s",
    "p_within_deadline",
    "p_within_deadline_ci95_low",
    "p_within_deadline_ci95_high",
    "crossover_axis",
    "crossover_value",
    "crossover_ci95_low",
    "crossover_ci95_high",
    "crossover_no_crossing_share",
    "deadline_crossover_value",
];

/// The grid as CSV: one row per point × team, one column per axis (named by the axis).
pub fn sweep_csv(view: &SweepView) -> String {
    let num = crate::domain::csv::num;
    let mut w = csv::Writer::from_writer(Vec::new());
    let header: Vec<String> = SWEEP_CSV_HEAD
        .iter()
        .map(|s| s.to_string())
        .chain(view.request.axes.iter().map(|a| a.name.clone()))
        .chain(SWEEP_CSV_TAIL.iter().map(|s| s.to_string()))
        .chain(
            crate::domain::csv::PAIRED_CSV_COLUMNS
                .split(',')
                .map(str::to_owned),
        )
        .chain(SWEEP_CSV_CROSSOVER.iter().map(|s| s.to_string()))
        .collect();
    let mut rows = vec![header];
    let reference = view.request.reference_index();
    for p in &view.points {
        for (k, name) in view.request.teams.iter().enumerate() {
            let t = &p.teams[&name.to_string()];
            // A team's row carries its comparison with the reference; the reference's row
            // the first comparison (a sweep of two teams: the same cells on both rows).
            let c = if k == reference {
                p.comparisons.first()
            } else {
                p.comparisons.iter().find(|c| c.team == *name)
            };
            let mut row = vec![p.index.to_string(), p.scenario.clone()];
            row.extend(view.request.axes.iter().map(|a| match &p.values[&a.name] {
                Value::String(s) => s.clone(),
                v => v.to_string(),
            }));
            row.extend([
                t.team.to_string(),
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
            row.extend(crate::domain::csv::ratio_a12_cells(
                c.and_then(|c| c.rmst.as_ref()),
                c.and_then(|c| c.first_sooner_a12.as_ref()),
            ));
            row.push(c.map_or(String::new(), |c| {
                let of = |t: Team| p.teams[&t.to_string()].team;
                format!("{}/{}", of(c.first), of(c.second))
            }));
            row.extend(crate::domain::csv::paired_cells(
                c.and_then(|c| c.paired.as_ref()),
                c.map_or(&[][..], |c| c.warnings.as_slice()),
                c.and_then(|c| c.verdict.as_deref()),
            ));
            let w = t.within_deadline.as_ref();
            row.extend([
                num(w.map(|w| w.deadline_s)),
                num(w.map(|w| w.probability)),
                num(w.map(|w| w.ci95[0])),
                num(w.map(|w| w.ci95[1])),
            ]);
            // The crossover of this row's comparison through this point (the first axis's).
            let x = c.and_then(|c| {
                view.crossovers
                    .iter()
                    .find(|x| x.team == c.team && x.points_along.contains(&p.index))
            });
            let r = x.map(|x| &x.crossover.rmst_ratio);
            row.extend([
                x.map_or(String::new(), |x| x.axis.clone()),
                num(r.and_then(|r| r.value)),
                num(r.and_then(|r| r.ci95).map(|c| c[0])),
                num(r.and_then(|r| r.ci95).map(|c| c[1])),
                num(r.and_then(|r| r.no_crossing_share)),
                num(x.and_then(|x| x.crossover.deadline.value)),
            ]);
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
