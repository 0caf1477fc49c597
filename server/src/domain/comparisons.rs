//! Team comparisons over stored results, per protocol (their CSV is [`crate::domain::csv`]).
//!
//! The statistics themselves are [`crate::domain::stats`]'s (shared with `sar compare`):
//! per team `n` (every finished run, cancelled ones excluded), `succeeded` (outcome
//! `success`), `success_rate`; the restricted mean time to full rescue (RMST, every run
//! counted, one that did not rescue everyone as not done by its time limit) and the rescue curves (Kaplan–Meier);
//! and, labelled as over the successful runs only, mean / median / sample std / 95 %
//! Student-t CI of the mission time, mean search and rescue times. Between the teams: the
//! RMST difference and ratio, Vargha–Delaney A₁₂, and the ratio of mean mission times of
//! the successful runs.
//!
//! # Groups compare like with like
//! A group is one scenario *content* (its name and [`sim_core::Scenario::content_hash`]),
//! one simulation code (its sim-core version and its build, the content hash of sim-core's
//! sources and data that [`RunResult::sim_build`] records), and one protocol: every option
//! that changes what a team does.
//! Both teams read `noise`, `time_limit_s`, `ugv_planner`, `visit_order` and
//! `avoid_timeout_s`; only the drone team reads `detector`, `ugv_start`, `radio` and
//! `endurance` and `uav_flight`; only
//! the SLAM team reads `spotting`, `approach_limit_m` and (with several robots)
//! `share_sightings` (sim-core's `mission/teams.rs`); an explorer team (on the ground side)
//! also reads its own `explorer` options, so explorers run with different ones are not
//! pooled. A team's composition is part of its
//! side's protocol (`2uav_1ugv` is not `uav_ugv`), so a group pairs one drone composition
//! with one SLAM composition. So the drone-team runs of one drone protocol meet the SLAM
//! runs of one SLAM protocol whenever their shared options agree: a SLAM run serves every
//! detector and every drone composition it was not affected by. Seeds, frame rates and
//! pacing do not split groups.

use std::collections::BTreeMap;

use serde::Serialize;
use sim_core::{
    Detector, MissionOptions, MissionResult, RadioOptions, Spotting, Team, UgvPlanner, UgvStart,
    VisitOrder,
};

use crate::domain::model::RunResult;
use crate::domain::stats::paired::Paired;
use crate::domain::stats::survival::{EffectSize, RmstComparison};
use crate::domain::stats::verdict::Warning;
use crate::domain::stats::{Assessment, CurvePoint, Ratio, TeamStats, assess, compare_teams};

/// One team's figures in a comparison group.
#[derive(Debug, Clone, Serialize)]
pub struct TeamSummary {
    /// The team's own name (`uav_ugv`, `explorer_2ugv`, …; the study's team of its kind
    /// when the group has no run of that side).
    pub team: Team,
    /// Finished runs (cancelled excluded).
    pub n: usize,
    /// Runs that reached every victim.
    pub succeeded: usize,
    /// `succeeded / n`, null when `n == 0`.
    pub success_rate: Option<f64>,
    /// Mean mission time over the successful runs only, s (a team that often fails looks
    /// as fast as its lucky runs here: see `rmst_s`).
    pub mean_s: Option<f64>,
    /// Median mission time, s.
    pub median_s: Option<f64>,
    /// Sample standard deviation of the mission time, s.
    pub std_s: Option<f64>,
    /// 95 % CI of the mean mission time, `[low, high]` s.
    pub ci95: Option<[f64; 2]>,
    /// Mean search time, s.
    pub mean_search_s: Option<f64>,
    /// Mean rescue time, s.
    pub mean_rescue_s: Option<f64>,
    /// Mean `controller_done_s` (the study's own end point) over the runs that have one, s.
    pub mean_controller_done_s: Option<f64>,
    /// 95 % CI of that mean, `[low, high]` s.
    pub controller_done_ci95: Option<[f64; 2]>,
    /// Restricted mean time to full rescue up to the time limit over every run, s (a run
    /// that did not rescue everyone counts as not done by its time limit); null without
    /// runs.
    pub rmst_s: Option<f64>,
    /// Its 95 % CI, `[low, high]` s.
    pub rmst_ci95: Option<[f64; 2]>,
    /// Fraction of victims reached by time t (Kaplan–Meier, 95 % band).
    pub victims_curve: Vec<CurvePoint>,
    /// Fraction of runs with every victim reached by time t.
    pub runs_curve: Vec<CurvePoint>,
}

impl From<&TeamStats> for TeamSummary {
    fn from(t: &TeamStats) -> Self {
        Self {
            team: t.team,
            n: t.n,
            succeeded: t.successes,
            success_rate: t.success_rate,
            mean_s: t.mission_time_s.mean,
            median_s: t.mission_time_s.median,
            std_s: t.mission_time_s.std,
            ci95: t.mission_time_s.ci95,
            mean_search_s: t.search_time_s.mean,
            mean_rescue_s: t.rescue_time_s.mean,
            mean_controller_done_s: t.controller_done_s.mean,
            controller_done_ci95: t.controller_done_s.ci95,
            rmst_s: t.full_rescue_rmst.map(|r| r.value),
            rmst_ci95: t.full_rescue_rmst.map(|r| r.ci95),
            victims_curve: t.victims_curve.clone(),
            runs_curve: t.runs_curve.clone(),
        }
    }
}

/// Both teams.
#[derive(Debug, Clone, Serialize)]
pub struct TeamsSummary {
    /// The drone team (of any size).
    pub drone: TeamSummary,
    /// The ground team (SLAM or explorer robots, of any number).
    pub ground: TeamSummary,
    /// Deprecated: `drone`.
    pub uav_ugv: TeamSummary,
    /// Deprecated: `ground` (whatever its robots run).
    pub slam_ugv: TeamSummary,
}

impl TeamsSummary {
    fn of(drone: TeamSummary, ground: TeamSummary) -> Self {
        Self {
            uav_ugv: drone.clone(),
            slam_ugv: ground.clone(),
            drone,
            ground,
        }
    }
}

/// The options both teams read (see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SharedProtocol {
    /// Sensor noise on.
    pub noise: bool,
    /// Field noise that acted (none without `noise`, whatever was asked).
    pub field_noise: sim_core::FieldNoise,
    /// Sensor-noise sources that acted (none without `noise`, whatever was asked).
    pub sensor_noise: sim_core::SensorNoise,
    /// Time limit, s.
    pub time_limit_s: f64,
    /// How the UGV finds its way.
    pub ugv_planner: UgvPlanner,
    /// Order of victim visits.
    pub visit_order: VisitOrder,
    /// Blind-detour timeout, s (`null`: none).
    pub avoid_timeout_s: Option<f64>,
}

/// The options only the drone team reads, and its composition.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DroneProtocol {
    /// The drone team (`uav_ugv`, `2uav_1ugv`, …).
    pub team: Team,
    /// UAV detector.
    pub detector: Detector,
    /// When the UGV sets off.
    pub ugv_start: UgvStart,
    /// Radio link.
    pub radio: RadioOptions,
    /// The explorer's own parameters (a drone team whose ground robots explore only), so
    /// that such teams run with different options are not pooled.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub explorer: Option<sim_core::ExplorerOptions>,
    /// The UAVs' batteries, so that runs on different batteries (or unlimited ones) are
    /// not pooled.
    pub endurance: sim_core::Endurance,
    /// How the UAVs follow their paths, so that runs of the study's law and the lane law
    /// are not pooled.
    pub uav_flight: sim_core::uav::UavFlight,
}

/// The options only the SLAM team reads, and its composition.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SlamProtocol {
    /// The ground team (`slam_ugv`, `slam_2ugv`, …).
    pub team: Team,
    /// Several SLAM robots share their sightings.
    pub share_sightings: bool,
    /// Where a spotted victim is placed.
    pub spotting: Spotting,
    /// APPROACH limit, m (`null`: none).
    pub approach_limit_m: Option<f64>,
    /// The explorer's own parameters (explorer teams only; absent for SLAM teams), so
    /// that explorers run with different options are not pooled.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub explorer: Option<sim_core::ExplorerOptions>,
}

/// A group's protocol: the shared options, and each team's own (`null` when the group has
/// no run of that team).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Protocol {
    /// `reference`, or the improvements on (`grid_astar+ranged+nearest`).
    pub name: String,
    /// Options both teams read.
    #[serde(flatten)]
    pub shared: SharedProtocol,
    /// The drone team's own options.
    pub drone: Option<DroneProtocol>,
    /// The ground team's own options.
    pub ground: Option<SlamProtocol>,
    /// Deprecated: `drone`.
    pub uav_ugv: Option<DroneProtocol>,
    /// Deprecated: `ground`.
    pub slam_ugv: Option<SlamProtocol>,
}

impl SharedProtocol {
    fn of(o: &MissionOptions) -> Self {
        Self {
            noise: o.noise,
            field_noise: if o.noise {
                o.field_noise
            } else {
                sim_core::FieldNoise::NONE
            },
            sensor_noise: if o.noise {
                o.sensor_noise
            } else {
                sim_core::SensorNoise::NONE
            },
            time_limit_s: o.time_limit_s,
            ugv_planner: o.ugv_planner,
            visit_order: o.visit_order,
            avoid_timeout_s: o.avoid_timeout_s,
        }
    }
}

/// One comparison group: a scenario content, a version, a protocol.
#[derive(Debug, Clone, Serialize)]
pub struct ComparisonGroup {
    /// Scenario name.
    pub scenario: String,
    /// Its content hash (empty for results stored before hashes were recorded).
    pub scenario_hash: String,
    /// The sim-core version of the runs.
    pub version: String,
    /// The build of the simulation code of the runs ([`RunResult::sim_build`]).
    pub sim_build: String,
    /// The drone team's detector (or the recorded one of a group of SLAM runs alone);
    /// the `supervisor` detector is an oracle: label it so when showing it.
    pub detector: Detector,
    /// Every option that changes behaviour.
    pub protocol: Protocol,
    /// Per team.
    pub teams: TeamsSummary,
    /// Mean mission time of the drone team ÷ the ground team's over the successful runs
    /// only (< 1: the drone team is faster), with its 95 % CI; null unless both teams
    /// have a success.
    pub drone_vs_ground_ratio: Option<Ratio>,
    /// Restricted mean times to full rescue compared (drone team − / ÷ ground team),
    /// failures counted.
    pub drone_vs_ground_rmst: Option<RmstComparison>,
    /// Probability that a drone-team run rescues everyone sooner than a ground-team run.
    pub drone_sooner_a12: Option<EffectSize>,
    /// Deprecated: `drone_vs_ground_ratio`.
    pub uav_slam_ratio: Option<Ratio>,
    /// Deprecated: `drone_vs_ground_rmst`.
    pub uav_slam_rmst: Option<RmstComparison>,
    /// Deprecated: `drone_sooner_a12`.
    pub uav_sooner_a12: Option<EffectSize>,
    /// The paired section: the teams on the same layouts with the same seeds (null when
    /// the group holds no such pair).
    pub paired: Option<Paired>,
    /// What the reader must know before trusting the figures (code and sentence).
    pub warnings: Vec<Warning>,
    /// One sentence built from the numbers; null unless both teams have runs.
    pub verdict: Option<String>,
    /// Layouts of the scenario's floor pooled in this group (its runs are on generated
    /// layouts of one family, which `scenario_hash` then names: `L` and 8 hex digits);
    /// null for a scenario as it is.
    pub layouts: Option<usize>,
}

/// Group results by scenario content, version and protocol (module docs; sorted) and
/// compare the teams in each.
pub fn compare(results: Vec<RunResult>) -> Vec<ComparisonGroup> {
    compare_on(results, &BTreeMap::new())
}

/// [`compare`], knowing the imported sites among the results' scenarios by name: a group
/// on a site (or on its layouts, which keep its walls and start) also carries the
/// `scan_path_blocked` warning when the site's walls block the SLAM robot's fixed scan
/// path ([`crate::domain::stats::verdict::scan_path_blocked`]). A group run on a
/// scenario as it is must have the site's content (an inline scenario of the same name is
/// not judged by it).
pub fn compare_on(
    results: Vec<RunResult>,
    sites: &BTreeMap<String, sim_core::Scenario>,
) -> Vec<ComparisonGroup> {
    // (scenario, hash, version, build, shared options) → the runs of each team by its own
    // options.
    type Runs = BTreeMap<String, Vec<MissionResult>>;
    type Key = (String, String, String, String, String);
    let mut groups: BTreeMap<Key, (SharedProtocol, Runs, Runs)> = BTreeMap::new();
    for r in results {
        let shared = SharedProtocol::of(&r.options);
        // The layouts of one family pool into one group: the base's name, the family for
        // its content (each layout keeps its own name and hash in its runs).
        let (scenario, content) = match sim_core::scenario::layout_family(&r.scenario) {
            Some((base, family)) => (base.to_owned(), family.to_owned()),
            None => (r.scenario.clone(), r.scenario_hash.clone()),
        };
        let entry = groups
            .entry((
                scenario,
                content,
                r.version.clone(),
                r.sim_build.clone(),
                key(&shared),
            ))
            .or_insert_with(|| (shared, Runs::new(), Runs::new()));
        // Either drone kind is the drone side and either ground-only kind the other;
        // each key holds its team, so `uav_ugv` and `uav_explorer_ugv` runs are two drone
        // sides of one group, `slam_ugv` and `explorer_ugv` runs two ground sides.
        let (own, side) = if r.team.has_uavs() {
            (key(&drone(&r.options)), &mut entry.1)
        } else {
            (key(&slam(&r.options)), &mut entry.2)
        };
        side.entry(own).or_default().push(r.result);
    }
    let mut out = Vec::new();
    for ((scenario, scenario_hash, version, sim_build, _), (shared, uav, slam_runs)) in groups {
        let none = Vec::new();
        let uav_sides: Vec<&Vec<MissionResult>> = if uav.is_empty() {
            vec![&none]
        } else {
            uav.values().collect()
        };
        let slam_sides: Vec<&Vec<MissionResult>> = if slam_runs.is_empty() {
            vec![&none]
        } else {
            slam_runs.values().collect()
        };
        for u in &uav_sides {
            for s in &slam_sides {
                let rs: Vec<MissionResult> = u.iter().chain(s.iter()).cloned().collect();
                let Some(first) = rs.first() else { continue };
                let c = compare_teams(&rs);
                let Assessment {
                    paired,
                    mut warnings,
                    verdict,
                } = assess(&scenario, &rs, &c);
                if let Some(site) = sites.get(&scenario).filter(|site| {
                    sim_core::scenario::layout_family(&first.scenario).is_some()
                        || site.content_hash() == scenario_hash
                }) {
                    warnings.extend(crate::domain::stats::verdict::scan_path_blocked(site, &rs));
                }
                let mut naming = first.options.clone();
                if let Some(r) = s.first() {
                    naming.spotting = r.options.spotting;
                }
                let drone_protocol = u.first().map(|r| drone(&r.options));
                out.push(ComparisonGroup {
                    scenario: scenario.clone(),
                    scenario_hash: scenario_hash.clone(),
                    version: version.clone(),
                    sim_build: sim_build.clone(),
                    detector: drone_protocol
                        .as_ref()
                        .map_or(first.detector, |d| d.detector),
                    protocol: Protocol {
                        name: naming.protocol_name(),
                        shared: shared.clone(),
                        uav_ugv: drone_protocol.clone(),
                        slam_ugv: s.first().map(|r| slam(&r.options)),
                        drone: drone_protocol,
                        ground: s.first().map(|r| slam(&r.options)),
                    },
                    teams: TeamsSummary::of((&c.uav_ugv).into(), (&c.slam_ugv).into()),
                    drone_vs_ground_ratio: c.uav_slam_ratio.clone(),
                    drone_vs_ground_rmst: c.uav_slam_rmst,
                    drone_sooner_a12: c.uav_sooner_a12,
                    uav_slam_ratio: c.uav_slam_ratio,
                    uav_slam_rmst: c.uav_slam_rmst,
                    uav_sooner_a12: c.uav_sooner_a12,
                    paired,
                    warnings,
                    verdict,
                    layouts: sim_core::scenario::layout_family(&first.scenario).map(|_| {
                        rs.iter()
                            .map(|r| (&r.scenario, &r.scenario_hash))
                            .collect::<std::collections::BTreeSet<_>>()
                            .len()
                    }),
                });
            }
        }
    }
    out
}

fn drone(o: &MissionOptions) -> DroneProtocol {
    DroneProtocol {
        team: o.team,
        detector: o.detector,
        ugv_start: o.ugv_start,
        radio: o.radio.clone(),
        explorer: explorer_of(o),
        endurance: o.endurance,
        uav_flight: o.uav_flight,
    }
}

/// The explorer's own parameters, for a team whose ground robots explore.
fn explorer_of(o: &MissionOptions) -> Option<sim_core::ExplorerOptions> {
    (o.team.ugv_controller == sim_core::UgvController::Explorer).then(|| o.explorer.clone())
}

fn slam(o: &MissionOptions) -> SlamProtocol {
    SlamProtocol {
        team: o.team,
        // Read only by SLAM teams of several robots.
        share_sightings: o.share_sightings || o.team.ugvs == 1,
        spotting: o.spotting,
        approach_limit_m: o.approach_limit_m,
        explorer: explorer_of(o),
    }
}

/// One team of a batch over compositions ([`team_sizes`]).
#[derive(Debug, Clone, Serialize)]
pub struct TeamSize {
    /// The team.
    pub team: Team,
    /// Finished runs (cancelled excluded).
    pub n: usize,
    /// Runs that reached every victim.
    pub succeeded: usize,
    /// `succeeded / n`.
    pub success_rate: Option<f64>,
    /// Wilson 95 % interval of the success rate.
    pub success_ci95: Option<[f64; 2]>,
    /// Restricted mean time to full rescue, s (every run counted).
    pub rmst_s: Option<f64>,
    /// Its 95 % CI.
    pub rmst_ci95: Option<[f64; 2]>,
    /// This team's RMST against the reference team's (difference and ratio with CIs;
    /// ratio < 1: done sooner); null for the reference itself, or without runs.
    pub rmst_vs_reference: Option<RmstComparison>,
    /// Mean robot-seconds per run (robots × the time the mission took).
    pub mean_robot_seconds: Option<f64>,
    /// Mean duplicate visits per run.
    pub mean_duplicate_visits: Option<f64>,
}

/// Every team of a batch side by side on one scenario content and sim-core version.
#[derive(Debug, Clone, Serialize)]
pub struct TeamSizes {
    /// Scenario name.
    pub scenario: String,
    /// Its content hash.
    pub scenario_hash: String,
    /// sim-core version.
    pub version: String,
    /// The build of the simulation code ([`RunResult::sim_build`]).
    pub sim_build: String,
    /// The team the others are compared with (the first listed).
    pub reference: Team,
    /// Per team, in the batch's order.
    pub teams: Vec<TeamSize>,
}

/// The figures of the team of `st` (its statistics over `runs`), its RMST compared
/// with `reference`'s.
pub fn team_size<'a>(
    st: &TeamStats,
    runs: impl IntoIterator<Item = &'a MissionResult>,
    reference: Option<&crate::domain::stats::survival::Rmst>,
) -> TeamSize {
    let team = st.team;
    let fleet: Vec<&sim_core::mission::FleetSummary> = runs
        .into_iter()
        .filter(|r| r.team == team && r.outcome != sim_core::Outcome::Cancelled)
        .filter_map(|r| r.fleet.as_ref())
        .collect();
    let mean = |f: fn(&sim_core::mission::FleetSummary) -> f64| {
        (!fleet.is_empty()).then(|| fleet.iter().map(|x| f(x)).sum::<f64>() / fleet.len() as f64)
    };
    TeamSize {
        team,
        n: st.n,
        succeeded: st.successes,
        success_rate: st.success_rate,
        success_ci95: crate::domain::stats::wilson(st.successes, st.n),
        rmst_s: st.full_rescue_rmst.map(|r| r.value),
        rmst_ci95: st.full_rescue_rmst.map(|r| r.ci95),
        rmst_vs_reference: st
            .full_rescue_rmst
            .as_ref()
            .zip(reference)
            .and_then(|(a, b)| crate::domain::stats::survival::compare_rmst(a, b)),
        mean_robot_seconds: mean(|f| f.robot_seconds),
        mean_duplicate_visits: mean(|f| f64::from(f.duplicate_visits)),
    }
}

/// A batch over team compositions (more than the study's two teams, or any team of
/// several robots): per scenario content and version, every team side by side, each
/// against the first listed; empty for a batch of the study's teams alone (its
/// `comparison` says it all).
pub fn team_sizes(teams: &[Team], results: &[RunResult]) -> Vec<TeamSizes> {
    if teams.is_empty() || (teams.len() <= 2 && teams.iter().all(|t| t.is_single())) {
        return Vec::new();
    }
    type Key = (String, String, String, String);
    let mut groups: BTreeMap<Key, Vec<&MissionResult>> = BTreeMap::new();
    for r in results {
        groups
            .entry((
                r.scenario.clone(),
                r.scenario_hash.clone(),
                r.version.clone(),
                r.sim_build.clone(),
            ))
            .or_default()
            .push(&r.result);
    }
    groups
        .into_iter()
        .map(|((scenario, scenario_hash, version, sim_build), runs)| {
            let stats: Vec<TeamStats> = teams
                .iter()
                .map(|&t| crate::domain::stats::team_stats(t, runs.iter().copied()))
                .collect();
            let first = stats[0].full_rescue_rmst;
            let rows = stats
                .iter()
                .enumerate()
                .map(|(i, st)| {
                    let base = if i == 0 { None } else { first.as_ref() };
                    team_size(st, runs.iter().copied(), base)
                })
                .collect();
            TeamSizes {
                scenario,
                scenario_hash,
                version,
                sim_build,
                reference: teams[0],
                teams: rows,
            }
        })
        .collect()
}

/// "Have I run enough seeds?": the widest half-width of the RMST ratio's 95 % CI over a
/// batch's groups (a sweep's points) once its first `seeds` seeds are counted.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Precision {
    /// Seeds counted (the first ones of the request).
    pub seeds: usize,
    /// Half the width of the widest interval (`(high − low) / 2`, the interval being
    /// asymmetric on the ratio scale); null while a group has no RMST ratio.
    pub half_width: Option<f64>,
}

/// Half the width of an RMST ratio's 95 % CI.
pub fn half_width(c: &RmstComparison) -> f64 {
    0.5 * (c.ratio_ci95[1] - c.ratio_ci95[0])
}

/// The widest RMST-ratio half-width over the groups of `results` (null when a group has
/// no ratio, or without groups): grouped as [`compare`] groups, but only the RMSTs
/// computed.
pub fn widest_half_width(results: &[&RunResult]) -> Option<f64> {
    let groups = group_runs(results.iter().copied());
    let comparisons: Vec<Option<RmstComparison>> = groups
        .iter()
        .map(|(u, s)| crate::domain::stats::rmst_comparison(u.iter().chain(s.iter()).copied()))
        .collect();
    widest(comparisons.iter().map(Option::as_ref))
}

/// The runs of each comparison group (as [`compare`] pairs them): per group, the drone
/// team's runs of one drone protocol and the SLAM runs of one SLAM protocol.
fn group_runs<'a>(
    results: impl Iterator<Item = &'a RunResult>,
) -> Vec<(Vec<&'a MissionResult>, Vec<&'a MissionResult>)> {
    type Runs<'a> = BTreeMap<String, Vec<&'a MissionResult>>;
    type Key = (String, String, String, String, String);
    let mut groups: BTreeMap<Key, (Runs<'a>, Runs<'a>)> = BTreeMap::new();
    for stamped in results {
        let r = &stamped.result;
        let entry = groups
            .entry((
                r.scenario.clone(),
                r.scenario_hash.clone(),
                r.version.clone(),
                stamped.sim_build.clone(),
                key(&SharedProtocol::of(&r.options)),
            ))
            .or_default();
        if r.team.has_uavs() {
            entry.0.entry(key(&drone(&r.options))).or_default().push(r)
        } else {
            entry.1.entry(key(&slam(&r.options))).or_default().push(r)
        }
    }
    let mut out = Vec::new();
    for (uav, slam_runs) in groups.into_values() {
        let sides = |m: Runs<'a>| -> Vec<Vec<&'a MissionResult>> {
            if m.is_empty() {
                vec![Vec::new()]
            } else {
                m.into_values().collect()
            }
        };
        let slam_sides = sides(slam_runs);
        for u in sides(uav) {
            for s in &slam_sides {
                if !(u.is_empty() && s.is_empty()) {
                    out.push((u.clone(), s.clone()));
                }
            }
        }
    }
    out
}

/// The widest half-width of some comparisons (null if one is missing, or none given).
pub fn widest<'a>(comparisons: impl Iterator<Item = Option<&'a RmstComparison>>) -> Option<f64> {
    let mut widest: Option<f64> = None;
    for c in comparisons {
        let h = half_width(c?);
        widest = Some(widest.map_or(h, |w| w.max(h)));
    }
    widest
}

/// The seed counts at which precision is reported: 2 to 10, then about a quarter more
/// each step, and the total (so a curve of at most ~40 points whatever the batch size).
pub fn precision_steps(total: usize) -> Vec<usize> {
    let mut steps: Vec<usize> = (2..=total.min(10)).collect();
    let mut n = 10usize;
    while n < total {
        n = (n + n.div_ceil(4)).min(total);
        steps.push(n);
    }
    steps.dedup();
    steps
}

/// The precision curve of `items` (results, or a sweep's results with their points)
/// whose seeds are `seeds` in request order: at each step of [`precision_steps`],
/// `widest` of the items of the first seeds.
pub fn precision<T>(
    seeds: &[u64],
    items: &[T],
    seed_of: impl Fn(&T) -> u64,
    widest: impl Fn(&[&T]) -> Option<f64>,
) -> Vec<Precision> {
    let order: std::collections::HashMap<u64, usize> =
        seeds.iter().enumerate().map(|(i, s)| (*s, i)).collect();
    let mut ranked: Vec<(usize, &T)> = items
        .iter()
        .filter_map(|t| order.get(&seed_of(t)).map(|i| (*i, t)))
        .collect();
    ranked.sort_by_key(|(i, _)| *i);
    precision_steps(seeds.len())
        .into_iter()
        .map(|n| {
            let first: Vec<&T> = ranked
                .iter()
                .take_while(|(i, _)| *i < n)
                .map(|(_, t)| *t)
                .collect();
            Precision {
                seeds: n,
                half_width: widest(&first),
            }
        })
        .collect()
}

/// Which sim-core versions a comparison reads: results of different versions are
/// grouped apart anyway; by default only the running version's are compared.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Versions {
    /// [`sim_core::VERSION`] (the default).
    Current,
    /// Every version (`version=any`), each in its own groups.
    Any,
    /// One version.
    Only(String),
}

impl Versions {
    /// The results of the selected versions.
    pub fn select(&self, mut results: Vec<RunResult>) -> Vec<RunResult> {
        match self {
            Versions::Any => {}
            Versions::Current => results.retain(|r| r.version == sim_core::VERSION),
            Versions::Only(v) => results.retain(|r| &r.version == v),
        }
        results
    }
}

/// A grouping key: a protocol part's JSON (fields in declaration order, so equal parts
/// give equal keys, and keys sort deterministically).
fn key(part: &impl Serialize) -> String {
    serde_json::to_string(part).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use sim_core::Outcome;

    fn result(scenario: &str, team: Team, t: Option<f64>) -> RunResult {
        let outcome = if t.is_some() {
            Outcome::Success
        } else {
            Outcome::Timeout
        };
        let mut r = crate::domain::stats::tests::run(team, outcome, t, Some(50.0));
        r.scenario = scenario.into();
        RunResult::of_this_build(r)
    }

    #[test]
    fn groups_by_scenario_and_compares_teams() {
        let rs = vec![
            result("b", Team::UAV_UGV, Some(100.0)),
            result("a", Team::UAV_UGV, Some(100.0)),
            result("a", Team::UAV_UGV, Some(120.0)),
            result("a", Team::SLAM_UGV, Some(200.0)),
            result("a", Team::SLAM_UGV, None),
        ];
        let g = compare(rs);
        assert_eq!(g.len(), 2);
        assert_eq!(g[0].scenario, "a");
        assert_eq!(g[0].teams.uav_ugv.n, 2);
        assert_eq!(g[0].teams.uav_ugv.mean_s, Some(110.0));
        assert_eq!(g[0].teams.slam_ugv.succeeded, 1);
        assert_eq!(g[0].teams.slam_ugv.success_rate, Some(0.5));
        assert!((g[0].uav_slam_ratio.as_ref().unwrap().ratio - 0.55).abs() < 1e-12);
        assert!(g[1].uav_slam_ratio.is_none());
        let csv = crate::domain::csv::comparisons_csv(&g);
        assert_eq!(csv.lines().count(), 1 + 4);
        assert!(
            csv.lines()
                .nth(1)
                .unwrap()
                .starts_with("a,frame,uav_ugv,2,2,1,110,")
        );
    }

    /// Drone runs of two detectors and SLAM runs of one spotting method make two groups,
    /// each with every SLAM run (SLAM runs do not read the detector); another spotting
    /// method, another scenario content or another version is a group of its own.
    #[test]
    fn groups_compare_like_with_like() {
        let at = |team: Team, detector: Detector, spotting: Spotting| {
            let mut r = result("a", team, Some(100.0));
            r.options.detector = detector;
            r.detector = detector;
            r.options.spotting = spotting;
            r
        };
        use Detector::{CenterPixel, Frame};
        use Spotting::{Ranged, Reference};
        let mut rs = vec![
            at(Team::UAV_UGV, Frame, Reference),
            at(Team::UAV_UGV, CenterPixel, Reference),
            at(Team::SLAM_UGV, Frame, Reference),
            at(Team::SLAM_UGV, CenterPixel, Reference),
        ];
        let g = compare(rs.clone());
        assert_eq!(g.len(), 2, "{g:#?}");
        for group in &g {
            assert_eq!(group.teams.uav_ugv.n, 1);
            assert_eq!(group.teams.slam_ugv.n, 2, "SLAM runs serve every detector");
            assert_eq!(group.protocol.name, "reference");
        }
        assert_eq!(
            g.iter().map(|g| g.detector).collect::<Vec<_>>(),
            vec![CenterPixel, Frame]
        );
        // A ranged SLAM run splits the SLAM side: 2 drone protocols × 2 SLAM protocols.
        rs.push(at(Team::SLAM_UGV, Frame, Ranged));
        let g = compare(rs.clone());
        assert_eq!(g.len(), 4);
        assert!(g.iter().any(|g| g.protocol.name == "ranged"
            && g.teams.slam_ugv.n == 1
            && g.protocol.slam_ugv.as_ref().unwrap().spotting == Ranged));
        // One name, two contents; and another version.
        let mut other = at(Team::UAV_UGV, Frame, Reference);
        other.scenario_hash = "beef".into();
        let mut old = at(Team::UAV_UGV, Frame, Reference);
        old.version = "0.0.1".into();
        let g = compare(vec![
            other.clone(),
            old.clone(),
            at(Team::UAV_UGV, Frame, Reference),
        ]);
        assert_eq!(g.len(), 3);
        assert_eq!(
            Versions::Current
                .select(vec![old.clone(), other.clone()])
                .len(),
            1
        );
        assert_eq!(
            Versions::Any.select(vec![old.clone(), other.clone()]).len(),
            2
        );
        assert_eq!(
            Versions::Only("0.0.1".into()).select(vec![old, other])[0].version,
            "0.0.1"
        );
    }

    /// A team that fails most of the time looks as fast as its lucky runs by the mean over
    /// successes; the RMST and A12 count the failures.
    #[test]
    fn failures_count_in_rmst_and_a12() {
        let mut rs: Vec<RunResult> = (0..10)
            .map(|i| result("a", Team::UAV_UGV, Some(100.0 + i as f64)))
            .collect();
        // SLAM: 3 fast successes, 7 timeouts at the 600 s limit.
        rs.extend((0..3).map(|i| result("a", Team::SLAM_UGV, Some(60.0 + i as f64))));
        rs.extend((0..7).map(|_| result("a", Team::SLAM_UGV, None)));
        let g = &compare(rs)[0];
        let (uav, slam) = (&g.teams.uav_ugv, &g.teams.slam_ugv);
        assert!(
            slam.mean_s.unwrap() < uav.mean_s.unwrap(),
            "the mean flatters SLAM"
        );
        // RMST: UAV = mean of its times (all done); SLAM = (60+61+62)/10 + 0.7·600 … by
        // the KM: S drops 0.1 at 60, 61, 62 then stays 0.7 to 600.
        assert!((uav.rmst_s.unwrap() - 104.5).abs() < 1e-9);
        let want = 60.0 + 0.9 * 1.0 + 0.8 * 1.0 + 0.7 * (600.0 - 62.0);
        assert!(
            (slam.rmst_s.unwrap() - want).abs() < 1e-9,
            "{:?}",
            slam.rmst_s
        );
        let rmst = g.uav_slam_rmst.unwrap();
        assert!(rmst.difference < 0.0 && rmst.ratio < 1.0);
        // A12: each UAV run beats the 7 timeouts and loses to the 3 fast ones.
        assert!((g.uav_sooner_a12.unwrap().a12 - 0.7).abs() < 1e-12);
        // The curves: every UAV run done by 109 s; 30 % of SLAM runs ever.
        assert_eq!(uav.runs_curve.last().unwrap().fraction, 1.0);
        assert!((slam.runs_curve.last().unwrap().fraction - 0.3).abs() < 1e-12);
    }
}
