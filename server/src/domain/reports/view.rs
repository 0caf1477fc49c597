//! What is answered about a site report (`GET /api/reports/{id}`, `sar report`): the
//! ranked table, the cheapest composition that meets the level, one verdict sentence
//! led by the numbers, the rescue curves for the deadline chart, and warnings.

use std::cmp::Ordering;

use serde::Serialize;
use sim_core::{MissionResult, Outcome, Team};
use uuid::Uuid;

use super::{FEW_LAYOUTS, ReportSpec, Site};
use crate::domain::model::{BatchRecord, RunProgress, StatusCounts, current_missions, rfc3339};
use crate::domain::stats::deadline::{Within, within};
use crate::domain::stats::verdict::Warning;
use crate::domain::stats::{CurvePoint, Curves, full_rescue, team_stats_with};

/// One composition's row of the table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReportRow {
    /// The composition.
    pub team: Team,
    /// Its drones.
    pub uavs: u8,
    /// Its ground robots.
    pub ugvs: u8,
    /// What it costs (`costs` per robot of each kind).
    pub cost: f64,
    /// Finished runs counted (cancelled runs are not).
    pub n: usize,
    /// Runs that reached every victim.
    pub succeeded: usize,
    /// Restricted mean time to full rescue up to the time limit, failures counted, s.
    pub rmst_s: Option<f64>,
    /// Its 95 % CI, s.
    pub rmst_ci95: Option<[f64; 2]>,
    /// The probability of reaching everyone within the deadline (Kaplan–Meier) with its
    /// interval; null without runs.
    pub within_deadline: Option<Within>,
    /// Its point estimate is at least the level.
    pub meets_level: bool,
}

impl ReportRow {
    /// The row of `team` over `runs` (other teams' runs and cancelled runs ignored).
    pub fn of(team: Team, runs: &[MissionResult], spec: &ReportSpec) -> (Self, Vec<CurvePoint>) {
        let stats = team_stats_with(team, runs, Curves::Drawn);
        let obs: Vec<_> = runs
            .iter()
            .filter(|r| r.team == team && r.outcome != Outcome::Cancelled)
            .map(full_rescue)
            .collect();
        let w = within(&obs, spec.deadline_s);
        let row = Self {
            team,
            uavs: team.uavs,
            ugvs: team.ugvs,
            cost: spec.costs.of(team),
            n: stats.n,
            succeeded: stats.successes,
            rmst_s: stats.full_rescue_rmst.map(|r| r.value),
            rmst_ci95: stats.full_rescue_rmst.map(|r| r.ci95),
            within_deadline: w,
            meets_level: w.is_some_and(|w| w.probability >= spec.level),
        };
        (row, stats.runs_curve)
    }

    fn probability(&self) -> f64 {
        self.within_deadline.map_or(-1.0, |w| w.probability)
    }

    fn rmst(&self) -> f64 {
        self.rmst_s.unwrap_or(f64::INFINITY)
    }
}

/// The table's order: probability within the deadline (descending; rows without runs
/// last), then RMST (ascending), then cost (ascending), then name.
pub fn rank_order(a: &ReportRow, b: &ReportRow) -> Ordering {
    b.probability()
        .total_cmp(&a.probability())
        .then(a.rmst().total_cmp(&b.rmst()))
        .then(a.cost.total_cmp(&b.cost))
        .then_with(|| a.team.as_str().cmp(b.team.as_str()))
}

/// Rank `rows` (see [`rank_order`]).
pub fn rank(rows: &mut [ReportRow]) {
    rows.sort_by(rank_order);
}

/// The cheapest composition that meets the level: the least cost among the rows that do,
/// ties broken by probability (higher), then RMST (lower); `None` when no row does.
pub fn cheapest(rows: &[ReportRow]) -> Option<Team> {
    rows.iter()
        .filter(|r| r.meets_level)
        .min_by(|a, b| a.cost.total_cmp(&b.cost).then(rank_order(a, b)))
        .map(|r| r.team)
}

/// A team in words: "1 drone + 1 ground robot", "2 explorers", "1 drone + 1 explorer",
/// "1 SLAM robot".
pub fn team_words(team: Team) -> String {
    let n = |k: u8, one: &str, many: &str| format!("{k} {}", if k == 1 { one } else { many });
    match team.ugv_controller {
        sim_core::UgvController::Explorer if team.uavs > 0 => format!(
            "{} + {}",
            n(team.uavs, "drone", "drones"),
            n(team.ugvs, "explorer", "explorers")
        ),
        sim_core::UgvController::DroneGuided => format!(
            "{} + {}",
            n(team.uavs, "drone", "drones"),
            n(team.ugvs, "ground robot", "ground robots")
        ),
        sim_core::UgvController::Explorer => n(team.ugvs, "explorer", "explorers"),
        sim_core::UgvController::Slam => n(team.ugvs, "SLAM robot", "SLAM robots"),
    }
}

/// A duration in words: `1 h`, `1.5 h`, `10 min`, `90 s`.
pub fn duration_words(s: f64) -> String {
    let trim = |v: f64| {
        let t = format!("{v:.1}");
        t.strip_suffix(".0").map_or(t.clone(), str::to_owned)
    };
    if s >= 3600.0 && ((s / 360.0).fract()).abs() < 1e-9 {
        format!("{} h", trim(s / 3600.0))
    } else if s >= 120.0 && ((s / 6.0).fract()).abs() < 1e-9 {
        format!("{} min", trim(s / 60.0))
    } else {
        format!("{s:.0} s")
    }
}

fn metres(v: f64) -> String {
    if (v - v.round()).abs() < 0.05 {
        format!("{v:.0}")
    } else {
        format!("{v:.1}")
    }
}

fn pct(x: f64) -> String {
    format!("{:.0}", x * 100.0)
}

/// "96 % (90–99 %)", or "no finished run".
fn chance(r: &ReportRow) -> String {
    match r.within_deadline {
        Some(w) => format!(
            "{} % ({}–{} %)",
            pct(w.probability),
            pct(w.ci95[0]),
            pct(w.ci95[1])
        ),
        None => "no finished run".into(),
    }
}

/// What the verdict is built from besides the table.
#[derive(Debug, Clone, Copy)]
pub struct VerdictContext<'a> {
    /// The site.
    pub site: &'a Site,
    /// Seeds per layout.
    pub seeds: usize,
    /// The deadline, s.
    pub deadline_s: f64,
    /// The level.
    pub level: f64,
    /// Missions ended and all that count, when some are still going.
    pub partial: Option<(usize, usize)>,
}

/// The verdict sentence over a ranked table (module docs of [`super`]): the recommended
/// composition's probability within the deadline with its interval, beside the best
/// ground-only composition's (or, when a ground-only one is recommended, the best drone
/// team's), or that none meets the level; partial runs said first.
pub fn verdict(rows: &[ReportRow], cheapest: Option<Team>, c: VerdictContext<'_>) -> String {
    let site = c.site;
    let mut s = String::new();
    if let Some((ended, total)) = c.partial {
        s.push_str(&format!("Partial, {ended} of {total} missions ended: on "));
    } else {
        s.push_str("On ");
    }
    s.push_str(&format!(
        "{} ({} × {} m), ",
        site.name,
        metres(site.arena_m[0]),
        metres(site.arena_m[1])
    ));
    if rows.iter().all(|r| r.n == 0) {
        s.push_str("no run has finished yet: no composition can be recommended.");
        return s;
    }
    let victims = match site.victims {
        [1, 1] => "the victim".to_owned(),
        [2, 2] => "both victims".to_owned(),
        [a, b] if a == b => format!("all {a} victims"),
        [a, b] => format!("all victims ({a}–{b} a layout)"),
    };
    let unit = if site.layouts > 0 && c.seeds == 1 {
        "layouts"
    } else {
        "runs"
    };
    let within = format!("within {}", duration_words(c.deadline_s));
    let beside = |lead: &ReportRow| -> Option<&ReportRow> {
        rows.iter()
            .find(|r| r.team != lead.team && r.team.has_uavs() != lead.team.has_uavs())
    };
    let level = format!("{} %", pct(c.level));
    match cheapest.and_then(|t| rows.iter().find(|r| r.team == t)) {
        Some(rec) => {
            s.push_str(&format!(
                "{} reaches {victims} {within} in {} of {unit}",
                team_words(rec.team),
                chance(rec)
            ));
            let other = beside(rec);
            if let Some(o) = other {
                s.push_str(&format!("; {} in {}", team_words(o.team), chance(o)));
            }
            let send = if rec.team.has_uavs() {
                if other.is_some_and(|o| o.meets_level) {
                    format!("send {}, the cheaper at {level}", team_words(rec.team))
                } else if rec.team.uavs == 1 {
                    "send the drone".to_owned()
                } else {
                    "send the drones".to_owned()
                }
            } else if other.is_some() {
                format!(
                    "send {}: no drone is needed at {level}",
                    team_words(rec.team)
                )
            } else {
                format!("send {}", team_words(rec.team))
            };
            s.push_str(&format!(": {send}."));
        }
        None => {
            let best = &rows[0];
            s.push_str(&format!(
                "no composition reaches {victims} {within} in {level} of {unit}: the best, {}, in {}",
                team_words(best.team),
                chance(best)
            ));
            if let Some(o) = beside(best) {
                s.push_str(&format!("; {} in {}", team_words(o.team), chance(o)));
            }
            s.push('.');
        }
    }
    s
}

/// One composition's Kaplan–Meier curve of full rescue, for the deadline chart.
#[derive(Debug, Clone, Serialize)]
pub struct ReportCurve {
    /// The composition.
    pub team: Team,
    /// Fraction of runs with everyone reached by `t` ([`crate::domain::stats::rescue_curve`]).
    pub curve: Vec<CurvePoint>,
}

/// `GET /api/reports/{id}` answer.
#[derive(Debug, Serialize)]
pub struct ReportView {
    /// Id.
    pub id: Uuid,
    /// RFC 3339.
    pub created_at: String,
    /// The normalised request.
    pub request: ReportSpec,
    /// Labels.
    pub tags: Vec<String>,
    /// Free text.
    pub note: String,
    /// Counts and progress (retried attempts not counted).
    #[serde(flatten)]
    pub run: RunProgress,
    /// The site.
    pub site: Site,
    /// The deadline, s.
    pub deadline_s: f64,
    /// The level.
    pub level: f64,
    /// Every composition, ranked.
    pub table: Vec<ReportRow>,
    /// The cheapest composition whose probability within the deadline is at least the
    /// level; null when none is.
    pub cheapest: Option<Team>,
    /// One sentence led by the numbers.
    pub verdict: String,
    /// Per composition (the request's order), its rescue curve.
    pub curves: Vec<ReportCurve>,
    /// What the reader must know before trusting the table.
    pub warnings: Vec<Warning>,
}

/// The warnings of a report: few layouts, runs not done by the time limit, missions
/// unfinished or lost.
pub fn warnings(spec: &ReportSpec, rows: &[ReportRow], counts: &StatusCounts) -> Vec<Warning> {
    let mut out = Vec::new();
    let w = |code: &str, message: String| Warning {
        code: code.into(),
        message,
    };
    if spec.site.layouts < FEW_LAYOUTS {
        out.push(w(
            "few_layouts",
            format!(
                "only {} victim layout{} ({FEW_LAYOUTS} or more advised): the intervals are wide \
                 and one layout can decide the ranking",
                spec.site.layouts.max(1),
                if spec.site.layouts.max(1) == 1 {
                    ""
                } else {
                    "s"
                }
            ),
        ));
    }
    for r in rows.iter().filter(|r| r.n > r.succeeded) {
        out.push(w(
            "censored_at_limit",
            format!(
                "{} of {} runs of {} did not reach everyone by the time limit: each counts as \
                 not done by the deadline, and the RMST is restricted to the limit (a bound)",
                r.n - r.succeeded,
                r.n,
                r.team
            ),
        ));
    }
    if counts.queued + counts.running > 0 {
        out.push(w(
            "runs_unfinished",
            format!(
                "{} of {} missions have not ended: the table is partial and may change",
                counts.queued + counts.running,
                counts.total()
            ),
        ));
    }
    if counts.failed + counts.cancelled > 0 {
        out.push(w(
            "runs_missing",
            format!(
                "{} missions failed or were cancelled: the pairing is incomplete (retry them)",
                counts.failed + counts.cancelled
            ),
        ));
    }
    out
}

impl ReportView {
    /// The view of a stored report (`spec` its request), `runs` its finished missions'
    /// results.
    pub fn new(batch: BatchRecord, spec: ReportSpec, runs: Vec<MissionResult>) -> Self {
        let counts = StatusCounts::of(current_missions(&batch.missions));
        let mut curves = Vec::with_capacity(spec.compositions.len());
        let mut table = Vec::with_capacity(spec.compositions.len());
        for &team in &spec.compositions {
            let (row, curve) = ReportRow::of(team, &runs, &spec);
            table.push(row);
            curves.push(ReportCurve { team, curve });
        }
        rank(&mut table);
        let cheapest = cheapest(&table);
        let run: RunProgress = counts.clone().into();
        let verdict = verdict(
            &table,
            cheapest,
            VerdictContext {
                site: &spec.site,
                seeds: spec.seeds.len(),
                deadline_s: spec.deadline_s,
                level: spec.level,
                partial: (!run.done).then(|| (counts.ended(), counts.total())),
            },
        );
        Self {
            id: batch.id,
            created_at: rfc3339(batch.created_at),
            tags: batch.tags,
            note: batch.note,
            run,
            site: spec.site.clone(),
            deadline_s: spec.deadline_s,
            level: spec.level,
            warnings: warnings(&spec, &table, &counts),
            table,
            cheapest,
            verdict,
            curves,
            request: spec,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(team: &str, cost: f64, p: Option<f64>, rmst: f64, level: f64) -> ReportRow {
        let team: Team = team.parse().unwrap();
        ReportRow {
            team,
            uavs: team.uavs,
            ugvs: team.ugvs,
            cost,
            n: 20,
            succeeded: 18,
            rmst_s: Some(rmst),
            rmst_ci95: Some([rmst - 10.0, rmst + 10.0]),
            within_deadline: p.map(|p| Within {
                deadline_s: 600.0,
                n: 20,
                done: (p * 20.0) as usize,
                probability: p,
                ci95: [p - 0.1, (p + 0.05).min(1.0)],
                beyond_limits: false,
            }),
            meets_level: p.is_some_and(|p| p >= level),
        }
    }

    fn site() -> Site {
        Site {
            name: "willow".into(),
            arena_m: [56.0, 61.0],
            victims: [5, 5],
            layouts: 20,
        }
    }

    fn ctx(site: &Site, level: f64) -> VerdictContext<'_> {
        VerdictContext {
            site,
            seeds: 1,
            deadline_s: 3600.0,
            level,
            partial: None,
        }
    }

    fn names(rows: &[ReportRow]) -> Vec<String> {
        rows.iter().map(|r| r.team.to_string()).collect()
    }

    #[test]
    fn ranked_by_probability_then_rmst_then_cost() {
        let mut rows = vec![
            row("explorer_ugv", 1.0, Some(0.41), 900.0, 0.9),
            row("uav_ugv", 2.0, Some(0.96), 700.0, 0.9),
            // A tie on probability: the lower RMST first.
            row("2uav_1ugv", 3.0, Some(0.96), 650.0, 0.9),
            // A tie on probability and RMST: the cheaper first.
            row("explorer_2ugv", 2.0, Some(0.5), 800.0, 0.9),
            row("slam_2ugv", 2.5, Some(0.5), 800.0, 0.9),
            row("slam_ugv", 1.0, None, 0.0, 0.9),
        ];
        rows[5].rmst_s = None;
        rank(&mut rows);
        assert_eq!(
            names(&rows),
            [
                "2uav_1ugv",
                "uav_ugv",
                "explorer_2ugv",
                "slam_2ugv",
                "explorer_ugv",
                "slam_ugv"
            ]
        );
        // Both drone teams meet 90 %: the cheaper one is recommended, not the first.
        assert_eq!(cheapest(&rows), Some(Team::UAV_UGV));
    }

    #[test]
    fn a_cost_tie_goes_to_the_higher_probability_and_costs_change_the_pick() {
        let rows = |uav: f64| {
            let mut v = vec![
                row("uav_ugv", uav + 1.0, Some(0.92), 700.0, 0.9),
                row("explorer_2ugv", 2.0, Some(0.95), 800.0, 0.9),
                row("explorer_ugv", 1.0, Some(0.4), 900.0, 0.9),
            ];
            rank(&mut v);
            v
        };
        // Robots as the cost: 2 each, the higher probability wins the tie.
        assert_eq!(cheapest(&rows(1.0)), Some(Team::explorer(2)));
        // A cheap drone makes the drone team the pick.
        assert_eq!(cheapest(&rows(0.5)), Some(Team::UAV_UGV));
        // A dear drone leaves the explorers.
        assert_eq!(cheapest(&rows(5.0)), Some(Team::explorer(2)));
    }

    #[test]
    fn the_verdict_leads_with_the_pick_beside_the_best_ground_team() {
        let mut rows = vec![
            row("explorer_2ugv", 2.0, Some(0.41), 900.0, 0.9),
            row("uav_ugv", 2.0, Some(0.96), 700.0, 0.9),
        ];
        rows[1].within_deadline.as_mut().unwrap().ci95 = [0.90, 0.99];
        rows[0].within_deadline.as_mut().unwrap().ci95 = [0.31, 0.52];
        rank(&mut rows);
        let pick = cheapest(&rows);
        let site = site();
        assert_eq!(
            verdict(&rows, pick, ctx(&site, 0.9)),
            "On willow (56 × 61 m), 1 drone + 1 ground robot reaches all 5 victims within 1 h \
             in 96 % (90–99 %) of layouts; 2 explorers in 41 % (31–52 %): send the drone."
        );
    }

    #[test]
    fn none_meeting_the_level_is_said_and_nothing_is_recommended() {
        let mut rows = vec![
            row("explorer_ugv", 1.0, Some(0.41), 900.0, 0.99),
            row("uav_ugv", 2.0, Some(0.96), 700.0, 0.99),
        ];
        rank(&mut rows);
        assert_eq!(cheapest(&rows), None);
        let site = site();
        let v = verdict(&rows, None, ctx(&site, 0.99));
        assert!(
            v.starts_with(
                "On willow (56 × 61 m), no composition reaches all 5 victims within 1 h in 99 % \
                 of layouts: the best, 1 drone + 1 ground robot, in 96 %"
            ),
            "{v}"
        );
        assert!(v.contains("; 1 explorer in 41 %"), "{v}");
    }

    #[test]
    fn a_partial_report_says_so_and_a_ground_pick_says_no_drone_is_needed() {
        let mut rows = vec![
            row("uav_ugv", 2.0, Some(0.95), 700.0, 0.9),
            row("explorer_ugv", 1.0, Some(0.92), 900.0, 0.9),
        ];
        rank(&mut rows);
        let pick = cheapest(&rows);
        assert_eq!(pick, Some(Team::EXPLORER_UGV));
        let site = site();
        let mut c = ctx(&site, 0.9);
        c.partial = Some((30, 100));
        c.deadline_s = 600.0;
        let v = verdict(&rows, pick, c);
        assert!(
            v.starts_with("Partial, 30 of 100 missions ended: on willow"),
            "{v}"
        );
        assert!(
            v.contains("1 explorer reaches all 5 victims within 10 min"),
            "{v}"
        );
        assert!(
            v.ends_with("send 1 explorer: no drone is needed at 90 %."),
            "{v}"
        );
        let mut empty = rows.clone();
        for r in &mut empty {
            r.n = 0;
        }
        assert!(verdict(&empty, None, c).contains("no run has finished yet"));
    }

    #[test]
    fn durations_in_words() {
        assert_eq!(duration_words(3600.0), "1 h");
        assert_eq!(duration_words(5400.0), "1.5 h");
        assert_eq!(duration_words(600.0), "10 min");
        assert_eq!(duration_words(90.0), "90 s");
        assert_eq!(
            team_words("2uav_2ugv".parse().unwrap()),
            "2 drones + 2 ground robots"
        );
        assert_eq!(team_words(Team::SLAM_UGV), "1 SLAM robot");
        // The explorer with a drone is not the explorer alone, nor the drone-guided robot.
        assert_eq!(
            team_words("uav_explorer_ugv".parse().unwrap()),
            "1 drone + 1 explorer"
        );
        assert_eq!(team_words(Team::EXPLORER_UGV), "1 explorer");
    }
}
