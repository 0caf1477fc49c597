//! Team comparisons over stored results, per scenario × detector, and the CSV exports.
//!
//! The statistics themselves are [`crate::stats`]'s (shared with `sar compare`): per team
//! `n` (every finished run, cancelled ones excluded), `succeeded` (outcome `success`),
//! `success_rate`, and mean / median / sample std / 95 % Student-t CI of the mission time
//! over the successful runs (only they have a mission time), mean search time over the
//! runs that finished their search phase, mean rescue time over the successful runs, and
//! the UAV/SLAM ratio of mean mission times with its log-scale delta-method CI.
//!
//! Groups are keyed by scenario and detector only: runs that differ in `ugv_start`,
//! `noise` or the time limit are pooled. Filter by `batch` to compare one protocol.

use std::collections::BTreeMap;

use serde::Serialize;
use sim_core::{Detector, MissionResult};

use crate::domain::model::MissionRecord;
use crate::domain::stats::{Ratio, TeamStats, compare_teams};

/// One team's figures in a comparison group.
#[derive(Debug, Clone, Serialize)]
pub struct TeamSummary {
    /// Finished runs (cancelled excluded).
    pub n: usize,
    /// Runs that reached every victim.
    pub succeeded: usize,
    /// `succeeded / n`, null when `n == 0`.
    pub success_rate: Option<f64>,
    /// Mean mission time of the successful runs, s.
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
}

impl From<&TeamStats> for TeamSummary {
    fn from(t: &TeamStats) -> Self {
        Self {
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
        }
    }
}

/// Both teams.
#[derive(Debug, Clone, Serialize)]
pub struct TeamsSummary {
    /// Drone-assisted team.
    pub uav_ugv: TeamSummary,
    /// Ground robot alone.
    pub slam_ugv: TeamSummary,
}

/// One scenario × detector comparison.
#[derive(Debug, Clone, Serialize)]
pub struct ComparisonGroup {
    /// Scenario name.
    pub scenario: String,
    /// Detector (the `supervisor` detector is an oracle: label it so when showing it).
    pub detector: Detector,
    /// Per team.
    pub teams: TeamsSummary,
    /// Mean mission time of `uav_ugv` / of `slam_ugv` (< 1: the drone team is faster),
    /// with its 95 % CI; null unless both teams have a success.
    pub uav_slam_ratio: Option<Ratio>,
}

/// Group results by scenario × detector (sorted) and compare the teams in each.
pub fn compare(results: Vec<MissionResult>) -> Vec<ComparisonGroup> {
    let mut groups: BTreeMap<(String, &'static str), (Detector, Vec<MissionResult>)> =
        BTreeMap::new();
    for r in results {
        groups
            .entry((r.scenario.clone(), r.detector.as_str()))
            .or_insert_with(|| (r.detector, Vec::new()))
            .1
            .push(r);
    }
    groups
        .into_iter()
        .map(|((scenario, _), (detector, rs))| {
            let c = compare_teams(&rs);
            ComparisonGroup {
                scenario,
                detector,
                teams: TeamsSummary {
                    uav_ugv: (&c.uav_ugv).into(),
                    slam_ugv: (&c.slam_ugv).into(),
                },
                uav_slam_ratio: c.uav_slam_ratio,
            }
        })
        .collect()
}

fn num(v: Option<f64>) -> String {
    v.map(|x| format!("{x}")).unwrap_or_default()
}

/// A CSV document (RFC 4180 quoting by the `csv` crate): the header, then the rows.
fn csv_document(header: &str, rows: impl Iterator<Item = Vec<String>>) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    // Writing to memory cannot fail; a row of the wrong length would be a bug here.
    let mut write = |record: &[String]| {
        w.write_record(record)
            .expect("CSV rows have the header's length")
    };
    write(&header.split(',').map(str::to_owned).collect::<Vec<_>>());
    for row in rows {
        write(&row);
    }
    let bytes = w.into_inner().expect("CSV to memory");
    String::from_utf8(bytes).expect("CSV of UTF-8 fields is UTF-8")
}

/// Header of `GET /api/comparisons.csv`.
pub const COMPARISON_CSV_HEADER: &str = "scenario,detector,team,n,succeeded,success_rate,mean_s,median_s,std_s,ci95_low,ci95_high,mean_search_s,mean_rescue_s,uav_slam_ratio,ratio_ci95_low,ratio_ci95_high,mean_controller_done_s,controller_done_ci95_low,controller_done_ci95_high";

/// One row per group × team.
pub fn comparisons_csv(groups: &[ComparisonGroup]) -> String {
    let rows = groups.iter().flat_map(|g| {
        let ratio = g.uav_slam_ratio.as_ref();
        [
            ("uav_ugv", &g.teams.uav_ugv),
            ("slam_ugv", &g.teams.slam_ugv),
        ]
        .map(|(team, t)| {
            vec![
                g.scenario.clone(),
                g.detector.to_string(),
                team.to_owned(),
                t.n.to_string(),
                t.succeeded.to_string(),
                num(t.success_rate),
                num(t.mean_s),
                num(t.median_s),
                num(t.std_s),
                num(t.ci95.map(|c| c[0])),
                num(t.ci95.map(|c| c[1])),
                num(t.mean_search_s),
                num(t.mean_rescue_s),
                num(ratio.map(|r| r.ratio)),
                num(ratio.and_then(|r| r.ci95).map(|c| c[0])),
                num(ratio.and_then(|r| r.ci95).map(|c| c[1])),
                num(t.mean_controller_done_s),
                num(t.controller_done_ci95.map(|c| c[0])),
                num(t.controller_done_ci95.map(|c| c[1])),
            ]
        })
    });
    csv_document(COMPARISON_CSV_HEADER, rows)
}

/// Header of `GET /api/missions.csv`.
pub const MISSIONS_CSV_HEADER: &str = "id,batch_id,status,scenario,team,detector,ugv_start,seed,noise,time_limit_s,outcome,mission_time_s,search_time_s,rescue_time_s,sim_time_s,wall_time_s,real_time_factor,steps,victims,victims_reached,ugv_collisions,uav_path_m,ugv_path_m,radio_sent,radio_received,radio_rejected,created_at,finished_at,error,controller_done_s,victims_passed_undetected,false_detections,ugv_planner,spotting,visit_order,approach_limit_m,avoid_timeout_s";

/// One row per mission.
pub fn missions_csv(missions: &[MissionRecord]) -> String {
    let rows = missions.iter().map(|m| {
        let r = m.result.as_ref();
        let outcome = r
            .and_then(|r| serde_json::to_value(r.outcome).ok())
            .and_then(|v| v.as_str().map(str::to_owned))
            .unwrap_or_default();
        let opt = |f: &dyn Fn(&MissionResult) -> String| r.map(f).unwrap_or_default();
        vec![
            m.id.to_string(),
            m.batch_id.map(|b| b.to_string()).unwrap_or_default(),
            m.status.api_name().to_owned(),
            m.spec.scenario.clone(),
            m.spec.team.to_string(),
            m.spec.detector.to_string(),
            m.spec.ugv_start.to_string(),
            m.spec.seed.to_string(),
            m.spec.noise.to_string(),
            m.spec.time_limit_s.to_string(),
            outcome,
            opt(&|r| num(r.mission_time_s)),
            opt(&|r| num(r.search_time_s)),
            opt(&|r| num(r.rescue_time_s)),
            opt(&|r| r.sim_time_s.to_string()),
            opt(&|r| r.wall_time_s.to_string()),
            opt(&|r| r.real_time_factor.to_string()),
            opt(&|r| r.steps.to_string()),
            opt(&|r| r.victims.len().to_string()),
            opt(&|r| {
                r.victims
                    .iter()
                    .filter(|v| v.reached_at_s.is_some())
                    .count()
                    .to_string()
            }),
            opt(&|r| r.ugv_collisions.to_string()),
            opt(&|r| r.uav_path_m.to_string()),
            opt(&|r| r.ugv_path_m.to_string()),
            opt(&|r| r.radio.sent.to_string()),
            opt(&|r| r.radio.received.to_string()),
            opt(&|r| r.radio.rejected.to_string()),
            crate::domain::model::rfc3339(m.created_at),
            m.finished_at
                .map(crate::domain::model::rfc3339)
                .unwrap_or_default(),
            m.error.clone().unwrap_or_default(),
            opt(&|r| num(r.controller_done_s)),
            opt(&|r| {
                r.victims
                    .iter()
                    .filter(|v| v.passed_undetected_at_s.is_some())
                    .count()
                    .to_string()
            }),
            opt(&|r| r.false_detections.to_string()),
            m.spec.ugv_planner.to_string(),
            m.spec.spotting.to_string(),
            m.spec.visit_order.to_string(),
            num(m.spec.approach_limit_m),
            num(m.spec.avoid_timeout_s),
        ]
    });
    csv_document(MISSIONS_CSV_HEADER, rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use sim_core::{Outcome, Team};

    fn result(scenario: &str, team: Team, t: Option<f64>) -> MissionResult {
        let outcome = if t.is_some() {
            Outcome::Success
        } else {
            Outcome::Timeout
        };
        let mut r = crate::domain::stats::tests::run(team, outcome, t, Some(50.0));
        r.scenario = scenario.into();
        r
    }

    #[test]
    fn groups_by_scenario_and_compares_teams() {
        let rs = vec![
            result("b", Team::UavUgv, Some(100.0)),
            result("a", Team::UavUgv, Some(100.0)),
            result("a", Team::UavUgv, Some(120.0)),
            result("a", Team::SlamUgv, Some(200.0)),
            result("a", Team::SlamUgv, None),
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
        let csv = comparisons_csv(&g);
        assert_eq!(csv.lines().count(), 1 + 4);
        assert!(
            csv.lines()
                .nth(1)
                .unwrap()
                .starts_with("a,frame,uav_ugv,2,2,1,110,")
        );
    }

    #[test]
    fn csv_fields_are_quoted() {
        let doc = csv_document(
            "a,b,c",
            [vec!["a,b".into(), "say \"x\"".into(), "plain".into()]].into_iter(),
        );
        assert_eq!(doc, "a,b,c\n\"a,b\",\"say \"\"x\"\"\",plain\n");
    }
}
