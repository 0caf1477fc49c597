//! `sar teams`: the team-size question. Several compositions (default 0 + 1, 0 + 2, 1 + 1,
//! 2 + 1, 1 + 2, 2 + 2) over a seed range on several scenarios (built-in, and generated
//! square arenas of given sides), run in parallel (rayon) with a progress bar, and
//! summarised per scenario and team by [`crate::domain::stats`]: success rate with its
//! Wilson interval, the RMST of the time to full rescue with its CI (every run counted, a
//! failed one censored), the mean mission time over successful runs (labelled so), the
//! fraction of victims reached by fixed times (the Kaplan–Meier rescue curve, sampled),
//! robot-seconds and duplicate visits; then each team's RMST ratio to `uav_ugv` and to
//! the first team, and the ratio of `2uav_1ugv` to `1uav_2ugv` (a second drone against a
//! second ground robot) when both ran. Markdown on stdout (what `docs/team-size.md`
//! holds), or `--json`.

use std::fmt::Write;
use std::ops::Range;

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;
use sim_core::scenario::GeneratorParams;
use sim_core::{MissionResult, Scenario, Team};

use super::CliError;
use super::compare::parse_seeds;
use super::report::{interval, num};
use super::run::{MissionFlags, run_mission};
use crate::domain::comparisons::{TeamSize, team_size};
use crate::domain::model::protocol_title;
use crate::domain::stats::survival::{self, RmstComparison};
use crate::domain::stats::{self, TeamStats};

/// Most missions one `sar teams` may run.
pub const MAX_MISSIONS: u64 = 200_000;

/// Times at which the rescue curve is sampled, s.
pub const CURVE_AT_S: [f64; 4] = [30.0, 60.0, 120.0, 300.0];

/// Flags of `sar teams`.
#[derive(Debug, Clone, Args)]
pub struct TeamsArgs {
    /// Teams, comma-separated: names (`uav_ugv`, `2uav_1ugv`, `slam_2ugv`) or `k+m`.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "slam_ugv,slam_2ugv,uav_ugv,2uav_1ugv,1uav_2ugv,2uav_2ugv"
    )]
    pub teams: Vec<Team>,
    /// Built-in scenarios, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "scenario-1,scenario-2")]
    pub scenarios: Vec<String>,
    /// Also generated square arenas of these sides, m, comma-separated (sim-core's
    /// generator with its defaults and seed 1; victims scaled with the floor area).
    #[arg(long, value_delimiter = ',', value_name = "SIDES")]
    pub arenas: Vec<f64>,
    /// Seeds: `A..B` (half-open), `A..=B` or `N`.
    #[arg(long, value_name = "A..B", allow_hyphen_values = true, value_parser = parse_seeds)]
    pub seeds: Range<u64>,
    /// Mission options (as for `sar run`).
    #[command(flatten)]
    pub mission: MissionFlags,
    /// Print the figures as JSON.
    #[arg(long)]
    pub json: bool,
}

/// One team on one scenario: the service's figures for a batch over compositions
/// ([`TeamSize`], against `uav_ugv`), the team's statistics, and its sampled curve.
#[derive(Debug, Clone, Serialize)]
pub struct TeamRow {
    /// As `GET /api/batches/{id}` gives it in `team_sizes`.
    #[serde(flatten)]
    pub size: TeamSize,
    /// The team's figures.
    pub stats: TeamStats,
    /// Fraction of victims reached by each of [`CURVE_AT_S`].
    pub victims_by: Vec<Option<f64>>,
}

/// One scenario's figures.
#[derive(Debug, Clone, Serialize)]
pub struct ScenarioTeams {
    /// Scenario name.
    pub scenario: String,
    /// Arena size, m.
    pub arena_m: [f64; 2],
    /// Victims.
    pub victims: usize,
    /// Per team, in the order asked.
    pub teams: Vec<TeamRow>,
    /// `2uav_1ugv` against `1uav_2ugv`, when both ran.
    pub second_drone_vs_second_ugv: Option<RmstComparison>,
}

/// `sar teams`.
pub fn execute(args: &TeamsArgs) -> Result<String, CliError> {
    for (i, t) in args.teams.iter().enumerate() {
        if args.teams[..i].contains(t) {
            return Err(CliError::input(format!("--teams: '{t}' is listed twice")));
        }
    }
    let mut scenarios = Vec::new();
    for name in &args.scenarios {
        scenarios.push(super::scenarios::builtin(name)?);
    }
    for &side in &args.arenas {
        if !(side.is_finite() && (2.0..=sim_core::scenario::MAX_ARENA_SIDE).contains(&side)) {
            return Err(CliError::input(format!(
                "--arenas: {side} is not a side between 2 and {} m",
                sim_core::scenario::MAX_ARENA_SIDE
            )));
        }
        scenarios.push(generated(side));
    }
    let seeds = args.seeds.end - args.seeds.start;
    let total = seeds * (args.teams.len() * scenarios.len()) as u64;
    if total > MAX_MISSIONS {
        return Err(CliError::input(format!(
            "--seeds: {total} missions is more than the {MAX_MISSIONS} one run may take"
        )));
    }
    for s in &scenarios {
        for (i, &t) in args.teams.iter().enumerate() {
            crate::domain::plan::check_team(t, "team", Some(s))
                .map_err(|e| CliError::input(format!("--teams[{i}] on {}: {e}", s.name)))?;
        }
    }
    let jobs: Vec<(usize, Team, u64)> = (0..scenarios.len())
        .flat_map(|k| {
            args.teams
                .iter()
                .flat_map(move |&t| args.seeds.clone().map(move |seed| (k, t, seed)))
        })
        .collect();
    let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} missions, {eta} left")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let results: Vec<(usize, MissionResult)> = jobs
        .par_iter()
        .map(|&(k, team, seed)| {
            let r = run_mission(&scenarios[k], &args.mission.options(team, seed));
            bar.inc(1);
            r.map(|r| (k, r))
        })
        .collect::<Result<_, _>>()?;
    bar.finish_and_clear();
    let figures: Vec<ScenarioTeams> = scenarios
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let runs: Vec<&MissionResult> = results
                .iter()
                .filter(|(i, _)| *i == k)
                .map(|(_, r)| r)
                .collect();
            summarise(s, &args.teams, &runs)
        })
        .collect();
    if args.json {
        return super::scenarios::to_json(&figures);
    }
    Ok(format_markdown(args, &figures))
}

/// A generated square arena of side `side` (seed 1, the generator's defaults, victims
/// scaled with the floor: three per 16 m²).
fn generated(side: f64) -> Scenario {
    let mut p = GeneratorParams {
        seed: 1,
        ..GeneratorParams::default()
    };
    p.arena.size = [side, side];
    p.arena.center = [side / 2.0, side / 2.0];
    p.victims = ((3.0 * side * side / 16.0).round() as usize).max(1);
    p.rocks = ((p.rocks as f64) * side * side / 16.0).round() as usize;
    let mut s = sim_core::scenario::generate(&p);
    s.name = format!("generated-{side}m");
    s
}

fn summarise(s: &Scenario, teams: &[Team], runs: &[&MissionResult]) -> ScenarioTeams {
    let stats: Vec<TeamStats> = teams
        .iter()
        .map(|&t| stats::team_stats(t, runs.iter().copied()))
        .collect();
    let rmst_of = |team: Team| -> Option<survival::Rmst> {
        match teams.iter().position(|&t| t == team) {
            Some(k) => stats[k].full_rescue_rmst,
            None => stats::team_stats(team, runs.iter().copied()).full_rescue_rmst,
        }
    };
    let reference = rmst_of(Team::UAV_UGV);
    let (two_one, one_two) = (Team::new(2, 1), Team::new(1, 2));
    let second = (teams.contains(&two_one) && teams.contains(&one_two))
        .then(|| rmst_of(two_one).zip(rmst_of(one_two)))
        .flatten()
        .and_then(|(a, b)| survival::compare_rmst(&a, &b));
    let rows = stats
        .into_iter()
        .map(|st| {
            let base = (st.team != Team::UAV_UGV)
                .then_some(reference.as_ref())
                .flatten();
            let size = team_size(&st, runs.iter().copied(), base);
            // No point at all: no victim was ever reached (0 once there are runs).
            let victims_by = CURVE_AT_S
                .iter()
                .map(|&t| {
                    let before = st.victims_curve.iter().take_while(|p| p.t <= t).last();
                    (st.n > 0).then(|| before.map_or(0.0, |p| p.fraction))
                })
                .collect();
            TeamRow {
                size,
                stats: st,
                victims_by,
            }
        })
        .collect();
    ScenarioTeams {
        scenario: s.name.clone(),
        arena_m: s.arena.size,
        victims: s.victims.len(),
        teams: rows,
        second_drone_vs_second_ugv: second,
    }
}

fn ratio(c: &Option<RmstComparison>) -> String {
    match c {
        Some(c) => format!("{:.2} {}", c.ratio, interval(Some(c.ratio_ci95), 2)),
        None => "—".into(),
    }
}

/// The Markdown report.
pub fn format_markdown(args: &TeamsArgs, figures: &[ScenarioTeams]) -> String {
    let mut s = String::new();
    let seeds = args.seeds.end - args.seeds.start;
    let _ = writeln!(
        s,
        "sar teams, {}.\n\nSeeds {}..{} ({seeds} per team and scenario), noise {}, time limit {} s, \
         detector {}, protocol {}.\n",
        protocol_title(&args.mission.options(Team::UAV_UGV, 0)),
        args.seeds.start,
        args.seeds.end,
        if args.mission.noise { "on" } else { "off" },
        args.mission.time_limit,
        args.mission.detector,
        args.mission.options(Team::UAV_UGV, 0).protocol_name()
    );
    for f in figures {
        let _ = writeln!(
            s,
            "### {} ({} × {} m, {} victims)\n",
            f.scenario, f.arena_m[0], f.arena_m[1], f.victims
        );
        let _ = write!(
            s,
            "| team | runs | success (95 % CI) | RMST s (95 % CI) | RMST ÷ uav_ugv (95 % CI) | mean s, successes only |"
        );
        for t in CURVE_AT_S {
            let _ = write!(s, " victims by {t} s |");
        }
        let _ = writeln!(s, " robot-s | duplicate visits |");
        let _ = writeln!(s, "|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|");
        for r in &f.teams {
            let st = &r.stats;
            let _ = write!(
                s,
                "| {} | {} | {} {} | {} {} | {} | {} |",
                st.team,
                st.n,
                num(st.success_rate, 2),
                interval(r.size.success_ci95, 2),
                num(st.full_rescue_rmst.map(|x| x.value), 1),
                interval(st.full_rescue_rmst.map(|x| x.ci95), 1),
                if st.team == Team::UAV_UGV {
                    "1 (reference)".to_string()
                } else {
                    ratio(&r.size.rmst_vs_reference)
                },
                num(st.mission_time_s.mean, 1),
            );
            for v in &r.victims_by {
                let _ = write!(s, " {} |", num(*v, 2));
            }
            let _ = writeln!(
                s,
                " {} | {} |",
                num(r.size.mean_robot_seconds, 0),
                num(r.size.mean_duplicate_visits, 2)
            );
        }
        if f.second_drone_vs_second_ugv.is_some() {
            let _ = writeln!(
                s,
                "\nA second drone against a second ground robot (RMST of `2uav_1ugv` ÷ \
                 `1uav_2ugv`, < 1: the second drone is worth more): {}",
                ratio(&f.second_drone_vs_second_ugv)
            );
        }
        s.push('\n');
    }
    s
}
