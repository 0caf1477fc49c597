//! `sar baselines` (issues #25, #36): each drone team — the study's `uav_ugv` and
//! `uav_explorer_ugv`, whose ground robot is the explorer — against each ground-only
//! baseline — the study's faithful `slam_ugv` and the strong `explorer_ugv` — on both
//! built-in scenarios and on generated layouts, under the service's defaults
//! ([`service_defaults`]: sensor and field noise on): success, restricted mean time to
//! full rescue with its 95 % interval, their ratio and Vargha–Delaney A₁₂, as Markdown
//! (`docs/baselines.md`) whose title names the protocol. Runs go in parallel across
//! cores (rayon).

use std::fmt::Write;
use std::ops::Range;

use clap::Args;
use rayon::prelude::*;
use sim_core::scenario::{GeneratorParams, Scenario};
use sim_core::{MissionResult, Team};

use super::CliError;
use super::compare::parse_seeds;
use super::run::run_mission;
use crate::domain::model::{protocol_title, service_defaults};
use crate::domain::stats::{self, TeamStats};

/// Flags of `sar baselines`.
#[derive(Debug, Clone, Args)]
pub struct BaselinesArgs {
    /// Mission seeds on each built-in scenario: `A..B`, `A..=B` or `N`.
    #[arg(long, default_value = "0..100", value_parser = parse_seeds)]
    pub seeds: Range<u64>,
    /// Generator seeds of the generated layouts (one mission each, with that seed): the
    /// built-in floor, 3 victims, 5 + seed mod 11 rocks asked for (5–15; the generator
    /// places fewer when the floor is full).
    #[arg(long, default_value = "0..100", value_parser = parse_seeds)]
    pub layouts: Range<u64>,
}

/// The drone teams, each compared with every ground-only baseline.
const DRONE_TEAMS: [Team; 2] = [Team::UAV_UGV, Team::UAV_EXPLORER_UGV];
/// The ground-only baselines.
const GROUND_TEAMS: [Team; 2] = [Team::SLAM_UGV, Team::EXPLORER_UGV];

/// Generated layout `seed`: the built-in floor, 3 victims, 5 + seed mod 11 rocks.
pub fn layout(seed: u64) -> Scenario {
    let mut s = sim_core::scenario::generate(&GeneratorParams {
        seed,
        rocks: 5 + (seed % 11) as usize,
        victims: 3,
        ..GeneratorParams::default()
    });
    s.name = format!("generated-{seed}");
    s
}

/// `sar baselines`: run everything, then the Markdown table.
pub fn execute(args: &BaselinesArgs) -> Result<String, CliError> {
    let mut groups: Vec<(String, Vec<(Scenario, u64)>)> = Vec::new();
    for name in ["scenario-1", "scenario-2"] {
        let s = super::scenarios::builtin(name)?;
        groups.push((
            name.to_string(),
            args.seeds.clone().map(|k| (s.clone(), k)).collect(),
        ));
    }
    groups.push((
        format!(
            "generated ({} layouts)",
            args.layouts.end - args.layouts.start
        ),
        args.layouts.clone().map(|k| (layout(k), k)).collect(),
    ));
    let mut out = String::new();
    let _ = writeln!(
        out,
        "**Drone teams against ground-only baselines, {}** — `sar baselines --seeds {}..{} --layouts {}..{}`, sim-core {}.\n",
        protocol_title(&service_defaults(Team::UAV_UGV, 0)),
        args.seeds.start,
        args.seeds.end,
        args.layouts.start,
        args.layouts.end,
        sim_core::VERSION
    );
    let _ = writeln!(
        out,
        "| scenario | team | runs | success (95 % CI) | RMST full rescue, s (95 % CI) | controller done, mean s | RMST ratio, the drone team above / this (95 % CI) | A12 that drone team sooner (95 % CI) |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|");
    for (label, jobs) in &groups {
        let runs: Vec<(Scenario, u64, Team)> = jobs
            .iter()
            .flat_map(|(s, k)| {
                DRONE_TEAMS
                    .iter()
                    .chain(&GROUND_TEAMS)
                    .map(move |&t| (s.clone(), *k, t))
            })
            .collect();
        let results: Vec<MissionResult> = runs
            .par_iter()
            .map(|(s, seed, team)| run_mission(s, &service_defaults(*team, *seed)))
            .collect::<Result<_, _>>()?;
        let of = |t: Team| -> Vec<MissionResult> {
            results.iter().filter(|r| r.team == t).cloned().collect()
        };
        for drone_team in DRONE_TEAMS {
            let drone = of(drone_team);
            let drone_stats = stats::team_stats(drone_team, &drone);
            row(&mut out, label, &drone_stats, None);
            for ground in GROUND_TEAMS {
                let mut both = drone.clone();
                both.extend(of(ground));
                let c = stats::compare_teams_with(&both, stats::Curves::Skipped);
                row(&mut out, label, &c.slam_ugv, Some(&c));
            }
        }
    }
    Ok(out)
}

fn ci(v: Option<[f64; 2]>, digits: usize) -> String {
    v.map_or("–".into(), |[a, b]| format!("{a:.digits$}–{b:.digits$}"))
}

fn row(out: &mut String, label: &str, t: &TeamStats, c: Option<&stats::TeamComparison>) {
    let success = match t.success_rate {
        Some(r) => format!(
            "{}/{} = {:.0} % ({} %)",
            t.successes,
            t.n,
            100.0 * r,
            ci(
                stats::wilson(t.successes, t.n).map(|[a, b]| [100.0 * a, 100.0 * b]),
                0
            )
        ),
        None => "–".into(),
    };
    let rmst = t.full_rescue_rmst.as_ref().map_or("–".into(), |r| {
        format!("{:.1} ({})", r.value, ci(Some(r.ci95), 1))
    });
    let done = t
        .controller_done_s
        .mean
        .map_or("–".into(), |m| format!("{m:.1}"));
    let (ratio, a12) = match c {
        None => ("(reference)".to_string(), "–".to_string()),
        Some(c) => (
            c.uav_slam_rmst.as_ref().map_or("–".into(), |r| {
                format!("{:.2} ({})", r.ratio, ci(Some(r.ratio_ci95), 2))
            }),
            c.uav_sooner_a12.as_ref().map_or("–".into(), |e| {
                format!("{:.2} ({})", e.a12, ci(e.ci95, 2))
            }),
        ),
    };
    let _ = writeln!(
        out,
        "| {label} | {} | {} | {success} | {rmst} | {done} | {ratio} | {a12} |",
        t.team, t.n
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layouts_have_three_victims_and_five_to_fifteen_rocks() {
        for seed in [0, 10, 11] {
            let s = layout(seed);
            assert_eq!(s.victims.len(), 3);
            let rocks = 5 + (seed % 11) as usize;
            let n = s
                .obstacles
                .iter()
                .filter(|o| matches!(o, sim_core::scenario::Obstacle::Rock(_)))
                .count();
            // The generator places fewer when the floor is full (seed 10: 14 of 15).
            assert!(
                n <= rocks && n >= rocks.min(5) && (seed != 0 || n == 5),
                "seed {seed}: {n}"
            );
        }
    }
}
