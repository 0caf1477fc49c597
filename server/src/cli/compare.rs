//! `sar compare`: both teams over a range of seeds, run in parallel across cores (rayon),
//! with a progress bar on stderr, summarised by [`crate::domain::stats`].

use std::fmt::Write;
use std::ops::Range;

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;
use sim_core::{MissionResult, Outcome, Team};

use super::CliError;
use super::report::{detector_label, interval, num};
use super::run::{MissionFlags, run_mission};
use super::scenarios::ScenarioSource;
use crate::domain::model::protocol_title;
use crate::domain::stats::{self, Summary, TeamComparison, TeamStats};

/// Most missions one `sar compare` may run (both teams together), to keep a typo such as
/// `--seeds 0..1000000000` from running for days.
pub const MAX_MISSIONS: u64 = 100_000;

/// Flags of `sar compare`.
#[derive(Debug, Clone, Args)]
pub struct CompareArgs {
    /// Which scenario.
    #[command(flatten)]
    pub source: ScenarioSource,
    /// Seeds: `A..B` (half-open, B excluded, as in Rust), `A..=B` (inclusive) or one seed `N`.
    #[arg(long, value_name = "A..B", allow_hyphen_values = true, value_parser = parse_seeds)]
    pub seeds: Range<u64>,
    /// Mission options (as for `sar run`).
    #[command(flatten)]
    pub mission: MissionFlags,
    /// Print the comparison (and every run's outcome and times) as JSON.
    #[arg(long)]
    pub json: bool,
    /// Run every team on this many layouts of the scenario's floor (its arena, walls, boxes
    /// and start poses kept; rocks and victims drawn anew, every victim reachable), each
    /// with the same seeds: the study's design. Without it, the scenario as it is.
    #[arg(long, value_name = "N")]
    pub layouts: Option<u32>,
    /// Rocks per layout: `A..B` (inclusive of both, as counts) or `N`.
    #[arg(long, value_name = "A..B", default_value = "4..12", value_parser = parse_count_range, requires = "layouts")]
    pub rocks: [u32; 2],
    /// Victims per layout: `A..B` (inclusive of both) or `N`.
    #[arg(long, value_name = "A..B", default_value = "3", value_parser = parse_count_range, requires = "layouts")]
    pub victims: [u32; 2],
    /// Seed of the layouts' draws (layout i is a function of the scenario, the ranges, this
    /// seed and i).
    #[arg(long, value_name = "N", default_value_t = 0, requires = "layouts")]
    pub layout_seed: u64,
    /// The two teams compared, drone team and ground team, by name (`uav_ugv,slam_ugv`).
    #[arg(
        long,
        value_name = "A,B",
        value_delimiter = ',',
        default_value = "uav_ugv,slam_ugv"
    )]
    pub teams: Vec<Team>,
    /// The deadline of the deadline view, s (default the time limit; e.g. 3600 for the
    /// golden hour): each team's probability of reaching everyone within it.
    #[arg(long, value_name = "S")]
    pub deadline: Option<f64>,
}

/// Parse a count range `A..B` (both ends included) or a single count `N`.
pub fn parse_count_range(s: &str) -> Result<[u32; 2], String> {
    let num = |t: &str| {
        t.trim()
            .parse::<u32>()
            .map_err(|_| format!("expected a count N or a range A..B of counts, got '{s}'"))
    };
    let (lo, hi) = match s.split_once("..=").or_else(|| s.split_once("..")) {
        Some((a, b)) => (num(a)?, num(b)?),
        None => {
            let n = num(s)?;
            (n, n)
        }
    };
    if lo > hi {
        return Err(format!("'{s}': the low end is above the high end"));
    }
    Ok([lo, hi])
}

/// Parse `A..B`, `A..=B` or `N` into a half-open range with at least one seed.
pub fn parse_seeds(s: &str) -> Result<Range<u64>, String> {
    let bad = || format!("expected A..B, A..=B or N with A < B, got '{s}'");
    let num = |t: &str| t.trim().parse::<u64>().map_err(|_| bad());
    let range = if let Some((a, b)) = s.split_once("..=") {
        let b = num(b)?;
        num(a)?..b.checked_add(1).ok_or_else(bad)?
    } else if let Some((a, b)) = s.split_once("..") {
        num(a)?..num(b)?
    } else {
        let n = num(s)?;
        n..n.checked_add(1).ok_or_else(bad)?
    };
    if range.is_empty() {
        return Err(bad());
    }
    if (range.end - range.start).saturating_mul(2) > MAX_MISSIONS {
        return Err(format!(
            "{} seeds is more than the {} missions one comparison may run",
            range.end - range.start,
            MAX_MISSIONS
        ));
    }
    Ok(range)
}

/// One run, as listed in the JSON output.
#[derive(Debug, Clone, Serialize)]
pub struct RunRow {
    /// Team.
    pub team: Team,
    /// Seed.
    pub seed: u64,
    /// The layout (with `--layouts`), from 0.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub layout: Option<u32>,
    /// Outcome.
    pub outcome: Outcome,
    /// Mission time, s (success only).
    pub mission_time_s: Option<f64>,
    /// Simulated time when the run stopped, s.
    pub sim_time_s: f64,
    /// When each victim (in the scenario's order) was reached, s; `null`: not reached.
    pub victims_reached_s: Vec<Option<f64>>,
    /// Search time, s.
    pub search_time_s: Option<f64>,
    /// Rescue time, s.
    pub rescue_time_s: Option<f64>,
    /// When the UGV's controller believed it was done, s (the study's end point).
    pub controller_done_s: Option<f64>,
    /// Wall-clock time of the run, s.
    pub wall_time_s: f64,
}

/// The `--json` output of `sar compare`.
#[derive(Debug, Clone, Serialize)]
pub struct CompareReport {
    /// Scenario name.
    pub scenario: String,
    /// Detector (the UAV's; `supervisor` is the oracle).
    pub detector: sim_core::Detector,
    /// When the drone-guided UGV sets off.
    pub ugv_start: sim_core::UgvStart,
    /// Sensor noise on.
    pub noise: bool,
    /// How the UGV finds its way.
    pub ugv_planner: sim_core::UgvPlanner,
    /// Where the SLAM robot places a spotted victim.
    pub spotting: sim_core::Spotting,
    /// Order of victim visits.
    pub visit_order: sim_core::VisitOrder,
    /// The SLAM APPROACH limit, m (`None`: none, as in the reference).
    pub approach_limit_m: Option<f64>,
    /// The blind-detour timeout, s (`None`: none, as in the reference).
    pub avoid_timeout_s: Option<f64>,
    /// The simulated-time limit of every run, s.
    pub time_limit_s: f64,
    /// Seeds run, half-open `[start, end)`.
    pub seeds: [u64; 2],
    /// The protocol as the table's title says it ([`protocol_title`]; not in the JSON,
    /// whose fields say it one by one).
    #[serde(skip)]
    pub protocol: String,
    /// The layouts run (with `--layouts`): their count, ranges and seed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub layouts: Option<LayoutsRun>,
    /// One sentence built from the numbers (`null` unless both teams have runs).
    pub verdict: Option<String>,
    /// What the reader must know before trusting the figures.
    pub warnings: Vec<stats::verdict::Warning>,
    /// Both teams ran every seed: the paired statistics.
    pub paired: Option<stats::paired::Paired>,
    /// Each team's probability of reaching everyone within the deadline (`--deadline`,
    /// default the time limit), drone team first.
    pub within_deadline: Vec<TeamWithin>,
    /// Statistics of both teams and the ratio of the drone team's times to the ground
    /// team's (its JSON keeps the field names of [`TeamComparison`]).
    pub comparison: TeamComparison,
    /// Every run, by team then seed.
    pub runs: Vec<RunRow>,
}

/// One team's probability of reaching everyone within the deadline.
#[derive(Debug, Clone, Serialize)]
pub struct TeamWithin {
    /// The team.
    pub team: Team,
    /// The probability with its interval (`stats::deadline`).
    #[serde(flatten)]
    pub within: stats::deadline::Within,
}

/// The layouts of a comparison, as run.
#[derive(Debug, Clone, Serialize)]
pub struct LayoutsRun {
    /// How many.
    pub count: u32,
    /// Rocks per layout, `[low, high]`.
    pub rocks: [u32; 2],
    /// Victims per layout, `[low, high]`.
    pub victims: [u32; 2],
    /// The draws' seed.
    pub seed: u64,
    /// Each layout's content hash, by index.
    pub hashes: Vec<String>,
}

/// The scenarios a comparison runs on: the scenario itself, or its layouts.
fn floors(
    base: &sim_core::Scenario,
    args: &CompareArgs,
) -> Result<(Vec<sim_core::Scenario>, Option<LayoutsRun>), CliError> {
    let Some(count) = args.layouts else {
        return Ok((vec![base.clone()], None));
    };
    let params = sim_core::scenario::LayoutParams {
        count,
        rocks: args.rocks,
        victims: args.victims,
        seed: args.layout_seed,
    };
    let flag = |e: sim_core::scenario::LayoutError| {
        CliError::input(
            e.to_string()
                .replace("layouts.count", "--layouts")
                .replace("layouts.rocks", "--rocks")
                .replace("layouts.victims", "--victims"),
        )
    };
    params.validate().map_err(flag)?;
    let all = (0..count)
        .map(|i| sim_core::scenario::layout(base, &params, i).map_err(flag))
        .collect::<Result<Vec<_>, _>>()?;
    let run = LayoutsRun {
        count,
        rocks: args.rocks,
        victims: args.victims,
        seed: args.layout_seed,
        hashes: all.iter().map(|s| s.content_hash()).collect(),
    };
    Ok((all, Some(run)))
}

/// `sar compare`: run, summarise, format.
pub fn execute(args: &CompareArgs) -> Result<String, CliError> {
    let scenario = args.source.load()?;
    let teams = match args.teams[..] {
        [a, b] if a.has_uavs() && !b.has_uavs() => [a, b],
        _ => {
            return Err(CliError::input(format!(
                "--teams: expected a drone team and a ground team, as uav_ugv,slam_ugv; got {}",
                args.teams
                    .iter()
                    .map(Team::to_string)
                    .collect::<Vec<_>>()
                    .join(",")
            )));
        }
    };
    let deadline = args.deadline.unwrap_or(args.mission.time_limit);
    if !(deadline.is_finite() && deadline > 0.0 && deadline <= args.mission.time_limit) {
        return Err(CliError::input(format!(
            "--deadline: must be > 0 s and at most the time limit ({} s); got {deadline}",
            args.mission.time_limit
        )));
    }
    let (floors, layouts) = floors(&scenario, args)?;
    let runs_wanted = (args.seeds.end - args.seeds.start)
        .saturating_mul(2)
        .saturating_mul(floors.len() as u64);
    if runs_wanted > MAX_MISSIONS {
        return Err(CliError::input(format!(
            "--layouts: {runs_wanted} missions is more than the {MAX_MISSIONS} one comparison may run"
        )));
    }
    let jobs: Vec<(usize, Team, u64)> = (0..floors.len())
        .flat_map(|f| {
            teams
                .iter()
                .flat_map(move |&t| args.seeds.clone().map(move |s| (f, t, s)))
        })
        .collect();
    // Surface option errors once, before spawning hundreds of failing runs.
    sim_core::Mission::new(
        &scenario,
        &args.mission.options(Team::UAV_UGV, args.seeds.start),
    )
    .map_err(super::run::mission_error)?;

    let bar = ProgressBar::with_draw_target(Some(jobs.len() as u64), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template(
        "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} missions ({eta} left)",
    ) {
        bar.set_style(style);
    }
    let results: Vec<MissionResult> = jobs
        .par_iter()
        .map(|&(floor, team, seed)| {
            let r = run_mission(&floors[floor], &args.mission.options(team, seed));
            bar.inc(1);
            r
        })
        .collect::<Result<_, _>>()?;
    bar.finish_and_clear();

    let comparison = stats::compare_teams(&results);
    let stats::Assessment {
        paired,
        mut warnings,
        verdict,
    } = stats::assess(&scenario.name, &results, &comparison);
    // On a site, the faithful SLAM robot's fixed scan path may run into walls (its layouts
    // keep the walls and the start, so the base scenario tells).
    warnings.extend(stats::verdict::scan_path_blocked(&scenario, &results));
    let within_deadline = teams
        .iter()
        .filter_map(|&team| {
            let obs: Vec<_> = results
                .iter()
                .filter(|r| r.team == team)
                .map(stats::full_rescue)
                .collect();
            stats::deadline::within(&obs, deadline).map(|within| TeamWithin { team, within })
        })
        .collect();
    let report = CompareReport {
        verdict,
        warnings,
        paired,
        within_deadline,
        scenario: scenario.name.clone(),
        detector: args.mission.detector,
        ugv_start: args.mission.ugv_start,
        noise: args.mission.noise,
        ugv_planner: args.mission.ugv_planner,
        spotting: args.mission.spotting,
        visit_order: args.mission.visit_order,
        approach_limit_m: args.mission.approach_limit.0,
        avoid_timeout_s: args.mission.avoid_timeout.0,
        time_limit_s: args.mission.time_limit,
        seeds: [args.seeds.start, args.seeds.end],
        protocol: protocol_title(&args.mission.options(teams[0], args.seeds.start)),
        layouts,
        comparison,
        runs: results
            .iter()
            .zip(&jobs)
            .map(|(r, &(floor, _, _))| RunRow {
                team: r.team,
                seed: r.seed,
                layout: args.layouts.map(|_| floor as u32),
                outcome: r.outcome,
                mission_time_s: r.mission_time_s,
                sim_time_s: r.sim_time_s,
                victims_reached_s: r.victims.iter().map(|v| v.reached_at_s).collect(),
                search_time_s: r.search_time_s,
                rescue_time_s: r.rescue_time_s,
                controller_done_s: r.controller_done_s,
                wall_time_s: r.wall_time_s,
            })
            .collect(),
    };
    if args.json {
        return super::scenarios::to_json(&report);
    }
    Ok(format_report(&report))
}

/// The paired section of the text report, the drone team `a` against the ground team `b`
/// (by name).
fn paired_lines(s: &mut String, p: &stats::paired::Paired, a: &str, b: &str) {
    let _ = writeln!(
        s,
        "Paired ({} pairs, {} layout{}, same seeds): {a} rescued everyone first in {}, {b} in {}, {} tied; {a} win rate {:.2}, 95 % CI {}",
        p.pairs,
        p.layouts,
        if p.layouts == 1 { "" } else { "s" },
        p.drone_first,
        p.ground_first,
        p.ties,
        p.drone_win_rate,
        interval(Some(p.drone_win_rate_ci95), 2)
    );
    let _ = writeln!(
        s,
        "Paired restricted times up to {:.0} s: {a} {:.2} s, {b} {:.2} s; difference {:.2} s, 95 % CI {}; ratio {}, 95 % CI {}{} (intervals: bootstrap over layouts)",
        p.tau_s,
        p.drone_mean_s,
        p.ground_mean_s,
        p.difference_s,
        interval(p.difference_ci95, 2),
        num(p.ratio, 3),
        interval(p.ratio_ci95, 3),
        if p.ground_never_done {
            format!(" — a bound: {b} never rescued everyone")
        } else {
            String::new()
        }
    );
    if let Some(q) = &p.layout_ratios
        && p.layouts > 1
    {
        let _ = writeln!(
            s,
            "Per-layout ratios: median {:.3}, quartiles [{:.3}, {:.3}]",
            q.median, q.q1, q.q3
        );
    }
}

fn summary_row(s: &mut String, lead: &str, metric: &str, x: &Summary) {
    let _ = writeln!(
        s,
        "{lead:<24} {metric:<8} {:>4} {:>9} {:>9} {:>8}  {}",
        x.n,
        num(x.mean, 2),
        num(x.median, 2),
        num(x.std, 2),
        interval(x.ci95, 2)
    );
}

fn team_rows(s: &mut String, t: &TeamStats) {
    let rate = t
        .success_rate
        .map(|r| format!(" ({:.0} %)", r * 100.0))
        .unwrap_or_default();
    let lead = format!("{:<9} {}/{}{rate}", t.team.as_str(), t.successes, t.n);
    summary_row(s, &lead, "mission", &t.mission_time_s);
    summary_row(s, "", "search", &t.search_time_s);
    summary_row(s, "", "rescue", &t.rescue_time_s);
    summary_row(s, "", "ctl done", &t.controller_done_s);
}

/// The text table of `sar compare`.
pub fn format_report(r: &CompareReport) -> String {
    let mut s = String::new();
    let c = &r.comparison;
    let _ = writeln!(s, "sar compare, {}", r.protocol);
    let _ = writeln!(
        s,
        "sar compare: {}; detector {}; ugv_start {}; noise {}; seeds {}..{} ({} per team)",
        r.scenario,
        detector_label(r.detector, Team::UAV_UGV),
        r.ugv_start,
        if r.noise { "on" } else { "off" },
        r.seeds[0],
        r.seeds[1],
        r.seeds[1] - r.seeds[0]
    );
    let limit =
        |v: Option<f64>, unit: &str| v.map_or("none".to_string(), |x| format!("{x} {unit}"));
    let _ = writeln!(
        s,
        "protocol: ugv_planner {}; spotting {}; visit_order {}; approach_limit {}; avoid_timeout {}",
        r.ugv_planner,
        r.spotting,
        r.visit_order,
        limit(r.approach_limit_m, "m"),
        limit(r.avoid_timeout_s, "s")
    );
    let _ = writeln!(s);
    if let Some(v) = &r.verdict {
        let _ = writeln!(s, "Verdict: {v}");
    }
    for w in &r.warnings {
        let _ = writeln!(s, "Warning ({}): {}", w.code, w.message);
    }
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "{:<24} {:<8} {:>4} {:>9} {:>9} {:>8}  95 % CI of the mean",
        "team      successes/runs", "time s", "n", "mean", "median", "std"
    );
    team_rows(&mut s, &c.uav_ugv);
    team_rows(&mut s, &c.slam_ugv);
    let _ = writeln!(s);
    // The teams compared, by name: the drone team and the ground team (either kind).
    let (a, b) = (c.uav_ugv.team.as_str(), c.slam_ugv.team.as_str());
    match &c.uav_slam_ratio {
        Some(q) => {
            let _ = writeln!(
                s,
                "Drone team / ground team ratio ({a} / {b}) of mean mission times: {:.3}, 95 % CI {} (delta method on the log scale); {}",
                q.ratio,
                interval(q.ci95, 3),
                if q.ratio < 1.0 {
                    format!("< 1: {a} is faster")
                } else {
                    format!("≥ 1: {a} is not faster")
                }
            );
        }
        None => {
            let _ = writeln!(
                s,
                "Drone team / ground team ratio ({a} / {b}) of mean mission times: — (a team has no successful run)"
            );
        }
    }
    if let Some(q) = &c.uav_slam_controller_done_ratio {
        let _ = writeln!(
            s,
            "Drone team / ground team ratio ({a} / {b}) of mean controller-done times (the study's end point): {:.3}, 95 % CI {}",
            q.ratio,
            interval(q.ci95, 3)
        );
    }
    // Failures counted: the restricted mean time to full rescue and the effect size.
    let rmst = |t: &TeamStats| {
        t.full_rescue_rmst.map_or("—".to_string(), |r| {
            format!("{:.2} s, 95 % CI {}", r.value, interval(Some(r.ci95), 2))
        })
    };
    let _ = writeln!(
        s,
        "Restricted mean time to full rescue up to the time limit (every run; one that did not rescue everyone counts as not done by its time limit): {a} {}; {b} {}",
        rmst(&c.uav_ugv),
        rmst(&c.slam_ugv)
    );
    if let Some(q) = &c.uav_slam_rmst {
        let _ = writeln!(
            s,
            "Drone team − ground team ({a} − {b}) restricted mean: {:.2} s, 95 % CI {}; ratio {:.3}, 95 % CI {}",
            q.difference,
            interval(Some(q.difference_ci95), 2),
            q.ratio,
            interval(Some(q.ratio_ci95), 3)
        );
    }
    for w in &r.within_deadline {
        let _ = writeln!(
            s,
            "Everyone reached within {} s ({}, Kaplan–Meier): {:.3}, 95 % CI {} ({} of {} runs)",
            w.within.deadline_s,
            w.team,
            w.within.probability,
            interval(Some(w.within.ci95), 3),
            w.within.done,
            w.within.n
        );
    }
    if let Some(p) = &r.paired {
        paired_lines(&mut s, p, a, b);
    }
    if let Some(e) = &c.uav_sooner_a12 {
        let _ = writeln!(
            s,
            "A12 (probability that a run of {a} rescues everyone sooner than a run of {b}, failures last): {:.3}, 95 % CI {}",
            e.a12,
            interval(e.ci95, 3)
        );
    }
    let _ = writeln!(
        s,
        "Mission and rescue times are over successful runs only; search time over runs that finished their search; ctl done (when the UGV's controller believed it was done) over runs where it was."
    );
    if let (Some(a), Some(b)) = (c.uav_ugv.success_rate, c.slam_ugv.success_rate)
        && c.uav_slam_ratio.is_some()
        && a != b
    {
        let _ = writeln!(
            s,
            "Caution: the success rates differ ({:.0} % vs {:.0} %), so the ratio compares each team's successful runs only.",
            a * 100.0,
            b * 100.0
        );
    }
    if !r.noise {
        let _ = writeln!(
            s,
            "Noise is off: seeds change only seeded choices (e.g. SLAM detours), so runs may coincide; add --noise for sensor noise."
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_ranges() {
        assert_eq!(parse_seeds("0..10"), Ok(0..10));
        assert_eq!(parse_seeds("3..=5"), Ok(3..6));
        assert_eq!(parse_seeds("7"), Ok(7..8));
        assert_eq!(parse_seeds(" 1 .. 3 "), Ok(1..3));
        assert!(parse_seeds("5..5").is_err());
        assert!(parse_seeds("5..2").is_err());
        assert!(parse_seeds("a..b").is_err());
        assert!(parse_seeds("-1..3").is_err());
        assert!(parse_seeds("0..=18446744073709551615").is_err());
        assert!(parse_seeds("0..1000000").is_err());
    }
}
