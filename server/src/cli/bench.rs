//! `sar bench`: how fast whole missions run on ONE thread, per scenario, team and detector,
//! and how a step's time splits between rapier's own `step` and ours (sensors, cameras,
//! detection, radio, controllers).
//!
//! # Method
//! For each case, whole missions (set-up included, seed 0, default options) are run back to
//! back with [`Mission::step`] until `--seconds-per-case` of wall time have passed (at
//! least one mission); the real-time factor is total simulated time / total wall time and
//! steps/s is total steps / total wall time. Then missions are run again for the same
//! budget (at least one) with [`Mission::step_profiled`] and a [`StepClock`] that reads
//! [`Instant`], which attributes each lap to rapier or to us; that split is reported per
//! step. It is measured apart from the real-time factor so that the clock reads (about
//! 20–40 ns each) do not inflate it, and over many missions so that a preemption by
//! another process, which lands in whichever lap is running, averages out in proportion.
//!
//! On a shared machine wall time also counts time this thread waited for a core, so the
//! CPU time of the benchmarking thread is measured too (Linux: the on-CPU nanoseconds of
//! `/proc/thread-self/schedstat`), giving a second real-time factor, `sim / CPU time`, that
//! other processes do not depress; `cpu_share` = CPU / wall shows how contended the run
//! was (1.0 = it had a core to itself). Both are reported; neither is hidden.
//!
//! `slam_ugv` has no UAV, so the UAV detector does not change its run: it is benchmarked
//! once per scenario, with the detector shown as `n/a`. Teams of several robots (2 + 2,
//! 4 + 4, 2 and 4 SLAM robots) run once each with default options. Each team also runs (default
//! detector) with every strong-baseline option alone and all together, the `protocol`
//! column (`ranged` spotting only for `slam_ugv`, the only team that spots). `--site FILE`
//! adds a row per team (default options) for each scenario file given, e.g. an imported
//! site (docs/sites.md). `--arena-size M --rocks N` gives, instead of the built-ins' rows,
//! the rows of a generated M × M m site, each team whole to its end with its peak memory
//! (docs/benchmarks.md#site-scale).

use std::fmt::Write;
use std::time::{Duration, Instant};

use clap::Args;
use serde::Serialize;
use sim_core::{Detector, Mission, MissionOptions, Outcome, Scenario, StepClock, StepPart, Team};

use super::CliError;
use super::report::num;
use super::run::{mission_error, parse_positive};

/// Most missions run per case, whatever `--seconds-per-case` says (bounds the loop).
pub const MAX_MISSIONS_PER_CASE: u32 = 10_000;

/// Flags of `sar bench`.
#[derive(Debug, Clone, Args)]
pub struct BenchArgs {
    /// Wall-clock budget per case, s, spent twice: on plain missions for the real-time
    /// factor, then on profiled ones for the rapier/ours split (at least one mission each).
    #[arg(long, value_name = "N", default_value_t = 1.0, allow_negative_numbers = true,
          value_parser = parse_positive)]
    pub seconds_per_case: f64,
    /// Print the rows as JSON.
    #[arg(long)]
    pub json: bool,
    /// Instead of the study's rows, the generated site's rows: a generated square floor of
    /// this side, m, with `--rocks` rocks and 4 victims (seed 1), each of `uav_ugv`,
    /// `explorer_ugv`, `slam_ugv` and `4uav_4ugv` whole to its end
    /// (docs/benchmarks.md#site-scale).
    #[arg(long, value_name = "M")]
    pub arena_size: Option<f64>,
    /// Rocks of the `--arena-size` floor.
    #[arg(
        long,
        value_name = "N",
        default_value_t = 2000,
        requires = "arena_size"
    )]
    pub rocks: usize,
    /// Time limit of the `--arena-size` missions, s.
    #[arg(
        long,
        value_name = "S",
        default_value_t = 21_600.0,
        requires = "arena_size"
    )]
    pub time_limit: f64,
    /// The `--arena-size` teams (comma-separated names; default all four).
    #[arg(
        long,
        value_name = "TEAMS",
        value_delimiter = ',',
        requires = "arena_size"
    )]
    pub teams: Vec<Team>,
    /// A scenario file (e.g. an imported site, `sar scenario import`) to add rows for:
    /// each team once with default options, after the built-ins' rows. Repeatable.
    #[arg(long = "site", value_name = "FILE")]
    pub sites: Vec<std::path::PathBuf>,
    /// Only the `--site` rows (not the built-ins').
    #[arg(long, requires = "sites")]
    pub sites_only: bool,
}

/// One row of the benchmark table.
#[derive(Debug, Clone, Serialize)]
pub struct BenchRow {
    /// Scenario name.
    pub scenario: String,
    /// Team.
    pub team: Team,
    /// UAV detector; `None` for `slam_ugv` (no UAV).
    pub detector: Option<Detector>,
    /// The options beside the study's protocol: `reference`, or the improvements on.
    pub protocol: String,
    /// Outcome of the mission.
    pub outcome: Outcome,
    /// Mission time, s, if it succeeded.
    pub mission_time_s: Option<f64>,
    /// Whole missions run for the timing.
    pub missions: u32,
    /// Simulated time of one mission, s.
    pub sim_time_s: f64,
    /// Mean wall-clock time of one mission, s (set-up included).
    pub wall_time_s: f64,
    /// Simulated time / wall time.
    pub real_time_factor: f64,
    /// Mean CPU time of this thread per mission, s; `None` where it cannot be read.
    pub cpu_time_s: Option<f64>,
    /// Simulated time / CPU time: the speed with a core to itself.
    pub cpu_real_time_factor: Option<f64>,
    /// CPU time / wall time of the timing loop (1.0 = no contention).
    pub cpu_share: Option<f64>,
    /// Physics steps per wall-clock second.
    pub steps_per_s: f64,
    /// Mean time per step in rapier's own `step`, µs (profiled run).
    pub rapier_us_per_step: f64,
    /// Mean time per step in our code (sensors, cameras, controllers…), µs (profiled run).
    pub ours_us_per_step: f64,
    /// `ours / rapier` (≤ 1 is the target); `None` if rapier took no measurable time.
    pub ours_over_rapier: Option<f64>,
    /// Peak resident memory of the process over this case, MB (Linux: `VmHWM` after
    /// resetting it with `/proc/self/clear_refs`); `None` where it cannot be read.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_mb: Option<f64>,
    /// Obstacles of the scenario (walls not counted).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub obstacles: Option<usize>,
}

/// Reset the process's peak resident memory (Linux `clear_refs` 5); false where it
/// cannot be.
pub fn reset_peak_memory() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// The process's peak resident memory since the last reset, MB (Linux `VmHWM`).
pub fn peak_memory_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let kb: f64 = status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))?
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    Some(kb / 1024.0)
}

/// A [`StepClock`] on [`Instant`]: each lap's time goes to the part that just ended.
#[derive(Debug)]
pub struct InstantClock {
    last: Instant,
    /// Time attributed to our code.
    pub ours: Duration,
    /// Time attributed to rapier's own step.
    pub physics: Duration,
}

impl InstantClock {
    /// A clock whose first lap counts from now.
    pub fn start() -> Self {
        Self {
            last: Instant::now(),
            ours: Duration::ZERO,
            physics: Duration::ZERO,
        }
    }
}

impl StepClock for InstantClock {
    fn lap(&mut self, part: StepPart) {
        let now = Instant::now();
        let d = now - self.last;
        self.last = now;
        match part {
            StepPart::Ours => self.ours += d,
            StepPart::Physics => self.physics += d,
        }
    }
}

/// CPU time consumed by the calling thread so far (Linux `/proc/thread-self/schedstat`,
/// nanosecond resolution); `None` on other systems.
pub fn thread_cpu_time() -> Option<Duration> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: u64 = text.split_whitespace().next()?.parse().ok()?;
    Some(Duration::from_nanos(ns))
}

/// Benchmark one case (see the module docs).
pub fn bench_case(
    scenario: &Scenario,
    options: &MissionOptions,
    budget: Duration,
) -> Result<BenchRow, CliError> {
    bench_case_with(scenario, options, budget, true)
}

/// [`bench_case`], the profiled pass only if `profile` (else the split reads 0). Frames
/// are recorded and handed out a chunk at a time, as the workers do.
pub fn bench_case_with(
    scenario: &Scenario,
    options: &MissionOptions,
    budget: Duration,
    profile: bool,
) -> Result<BenchRow, CliError> {
    let peak_reset = reset_peak_memory();
    let mut missions = 0u32;
    let mut steps = 0u64;
    let mut sim = 0.0f64;
    let mut last = None;
    let cpu_start = thread_cpu_time();
    let start = Instant::now();
    while missions == 0 || (start.elapsed() < budget && missions < MAX_MISSIONS_PER_CASE) {
        let mut m = Mission::new(scenario, options).map_err(mission_error)?;
        while m.step() {
            if m.frames().len() >= CHUNK_FRAMES {
                drop(m.take_frames());
            }
        }
        let r = m.result();
        steps += r.steps;
        sim += r.sim_time_s;
        missions += 1;
        last = Some(r);
    }
    let wall = start.elapsed().as_secs_f64();
    let cpu = cpu_start
        .zip(thread_cpu_time())
        .map(|(a, b)| b.saturating_sub(a).as_secs_f64())
        .filter(|&c| c > 0.0);
    let Some(r) = last else {
        return Err(CliError::input("no mission ran"));
    };

    let mut clock = InstantClock::start();
    let mut profiled_steps = 0u64;
    let mut profiled = 0u32;
    let start = Instant::now();
    while profile
        && (profiled == 0 || (start.elapsed() < budget && profiled < MAX_MISSIONS_PER_CASE))
    {
        let mut m = Mission::new(scenario, options).map_err(mission_error)?;
        // Set-up is not a step: start the laps at the first step.
        clock.last = Instant::now();
        while m.step_profiled(&mut clock) {
            if m.frames().len() >= CHUNK_FRAMES {
                drop(m.take_frames());
            }
        }
        profiled_steps += m.result().steps;
        profiled += 1;
    }
    let per_step = |d: Duration| d.as_secs_f64() * 1e6 / (profiled_steps.max(1) as f64);
    let (rapier, ours) = (per_step(clock.physics), per_step(clock.ours));
    Ok(BenchRow {
        scenario: scenario.name.clone(),
        team: options.team,
        detector: options.team.has_uavs().then_some(options.detector),
        protocol: options.protocol_name(),
        outcome: r.outcome,
        mission_time_s: r.mission_time_s,
        missions,
        sim_time_s: r.sim_time_s,
        wall_time_s: wall / f64::from(missions),
        real_time_factor: sim / wall,
        cpu_time_s: cpu.map(|c| c / f64::from(missions)),
        cpu_real_time_factor: cpu.map(|c| sim / c),
        cpu_share: cpu.map(|c| c / wall),
        steps_per_s: steps as f64 / wall,
        rapier_us_per_step: rapier,
        ours_us_per_step: ours,
        ours_over_rapier: (rapier > 0.0).then(|| ours / rapier),
        peak_mb: peak_reset.then(peak_memory_mb).flatten(),
        obstacles: Some(scenario.obstacles.len()),
    })
}

/// Frames held before they are handed out (the workers' chunk).
const CHUNK_FRAMES: usize = crate::store::frames::CHUNK_FRAMES;

/// The `--arena-size` rows: a generated floor, each team whole once.
fn site_rows(args: &BenchArgs, side: f64) -> Result<Vec<BenchRow>, CliError> {
    let params = crate::domain::sweeps::GeneratorRequest {
        seed: Some(1),
        rocks: Some(args.rocks),
        victims: Some(4),
        arena_size_m: Some(side),
        rocks_per_m2: None,
        victims_per_100m2: None,
    }
    .params("")
    .map_err(|e| CliError::input(format!("--arena-size/--rocks: {e}")))?;
    let mut scenario = sim_core::scenario::generate(&params);
    scenario.name = format!("site-{side}m-{}r", scenario.rocks().count());
    let teams = if args.teams.is_empty() {
        vec![
            Team::UAV_UGV,
            Team::EXPLORER_UGV,
            Team::SLAM_UGV,
            Team {
                uavs: 4,
                ugvs: 4,
                ugv_controller: sim_core::UgvController::DroneGuided,
            },
        ]
    } else {
        args.teams.clone()
    };
    let budget = Duration::from_secs_f64(args.seconds_per_case);
    let mut rows = Vec::new();
    for team in teams {
        let options = MissionOptions {
            team,
            time_limit_s: args.time_limit,
            ..MissionOptions::default()
        };
        let row = bench_case_with(&scenario, &options, budget, false)?;
        if !args.json {
            eprintln!(
                "  {} {team}: {}x real time ({}x per CPU second), peak {} MB",
                row.scenario,
                num(Some(row.real_time_factor), 0),
                num(row.cpu_real_time_factor, 0),
                num(row.peak_mb, 0)
            );
        }
        rows.push(row);
    }
    Ok(rows)
}

/// `sar bench`: every case on both built-in scenarios, as a table or JSON.
pub fn execute(args: &BenchArgs) -> Result<String, CliError> {
    let budget = Duration::from_secs_f64(args.seconds_per_case);
    let mut rows = Vec::new();
    let builtins: &[&str] = if args.sites_only || args.arena_size.is_some() {
        &[]
    } else {
        sim_core::scenario::builtin_names()
    };
    if let Some(side) = args.arena_size {
        rows = site_rows(args, side)?;
    }
    for name in builtins {
        let scenario = super::scenarios::builtin(name)?;
        let cases = Team::ALL
            .iter()
            .flat_map(|&team| sim_core::benchmark_cases(team))
            .chain(sim_core::team_benchmark_cases())
            .chain(sim_core::explorer_benchmark_cases());
        {
            for options in cases {
                let team = options.team;
                let row = bench_case(&scenario, &options, budget)?;
                if !args.json {
                    let shown = row.detector.map_or("n/a", Detector::as_str);
                    eprintln!(
                        "  {} {team} {shown} {}: {}x real time ({}x per CPU second)",
                        row.scenario,
                        row.protocol,
                        num(Some(row.real_time_factor), 0),
                        num(row.cpu_real_time_factor, 0)
                    );
                }
                rows.push(row);
            }
        }
    }
    // Imported sites: each team once, default options (docs/sites.md).
    for path in &args.sites {
        let scenario = super::scenarios::load_file(path)?;
        for team in [Team::UAV_UGV, Team::SLAM_UGV, Team::EXPLORER_UGV] {
            let options = MissionOptions {
                team,
                ..MissionOptions::default()
            };
            let row = bench_case(&scenario, &options, budget)?;
            if !args.json {
                eprintln!(
                    "  {} {team}: {}x real time ({}x per CPU second)",
                    row.scenario,
                    num(Some(row.real_time_factor), 0),
                    num(row.cpu_real_time_factor, 0)
                );
            }
            rows.push(row);
        }
    }
    if args.json {
        return super::scenarios::to_json(&rows);
    }
    if args.arena_size.is_some() {
        return Ok(format_site_table(&rows));
    }
    Ok(format_table(&rows))
}

/// The `--arena-size` table: per team, the outcome, simulated and wall time, real-time factors
/// and the process's peak memory over the case.
pub fn format_site_table(rows: &[BenchRow]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| scenario | obstacles | team | outcome | mission s | sim s | wall s | real-time factor | real-time factor (CPU) | peak MB |"
    );
    let _ = writeln!(s, "|---|--:|---|---|--:|--:|--:|--:|--:|--:|");
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:?} | {} | {:.0} | {:.2} | {:.0} | {} | {} |",
            r.scenario,
            r.obstacles.map_or_else(|| "—".into(), |n| n.to_string()),
            r.team,
            r.outcome,
            num(r.mission_time_s, 1),
            r.sim_time_s,
            r.wall_time_s,
            r.real_time_factor,
            num(r.cpu_real_time_factor, 0),
            num(r.peak_mb, 0)
        );
    }
    s
}

/// The benchmark table (also pasted into the README).
pub fn format_table(rows: &[BenchRow]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| scenario | team | detector | protocol | outcome | mission s | sim s | wall ms | real-time factor | real-time factor (CPU) | CPU share | steps/s | rapier µs/step | ours µs/step | ours/rapier |"
    );
    let _ = writeln!(
        s,
        "|---|---|---|---|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|"
    );
    for r in rows {
        let detector = match r.detector {
            Some(Detector::Supervisor) => "supervisor (oracle)".to_owned(),
            Some(d) => d.to_string(),
            None => "n/a".to_owned(),
        };
        let outcome = match r.outcome {
            Outcome::Success => "success",
            Outcome::Incomplete => "incomplete",
            Outcome::Timeout => "timeout",
            Outcome::Cancelled => "cancelled",
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {:.1} | {:.1} | {:.0} | {} | {} | {:.0} | {:.2} | {:.2} | {} |",
            r.scenario,
            r.team,
            detector,
            r.protocol,
            outcome,
            num(r.mission_time_s, 1),
            r.sim_time_s,
            r.wall_time_s * 1e3,
            r.real_time_factor,
            num(r.cpu_real_time_factor, 0),
            num(r.cpu_share, 2),
            r.steps_per_s,
            r.rapier_us_per_step,
            r.ours_us_per_step,
            num(r.ours_over_rapier, 2)
        );
    }
    let _ = writeln!(
        s,
        "\nOne thread; whole missions with set-up, seed 0, default options but the protocol's; real-time factor = simulated / wall time, (CPU) = simulated / this thread's CPU time, CPU share = CPU / wall (< 1: the machine was busy); the rapier/ours split is from profiled missions run apart for the same budget; {}.",
        crate::string_functions::describe()
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_lap_goes_to_the_part_that_ended() {
        let mut c = InstantClock::start();
        c.lap(StepPart::Physics);
        c.lap(StepPart::Physics);
        assert_eq!(c.ours, Duration::ZERO, "no Ours lap, no Ours time");
        let physics = c.physics;
        c.lap(StepPart::Ours);
        assert_eq!(c.physics, physics, "an Ours lap leaves Physics alone");
    }

    #[test]
    fn table_labels_the_oracle_and_missing_detector() {
        let row = |team, detector| BenchRow {
            scenario: "scenario-1".into(),
            team,
            detector,
            protocol: "reference".into(),
            outcome: Outcome::Success,
            mission_time_s: Some(60.0),
            missions: 3,
            sim_time_s: 60.0,
            wall_time_s: 0.05,
            real_time_factor: 1200.0,
            cpu_time_s: Some(0.04),
            cpu_real_time_factor: Some(1500.0),
            cpu_share: Some(0.8),
            steps_per_s: 150_000.0,
            rapier_us_per_step: 4.0,
            ours_us_per_step: 2.0,
            ours_over_rapier: Some(0.5),
            peak_mb: None,
            obstacles: None,
        };
        let t = format_table(&[
            row(Team::UAV_UGV, Some(Detector::Supervisor)),
            row(Team::SLAM_UGV, None),
        ]);
        assert!(t.contains("| supervisor (oracle) |"), "{t}");
        assert!(t.contains("| slam_ugv | n/a | reference |"), "{t}");
        assert!(
            t.contains("| 1200 | 1500 | 0.80 | 150000 | 4.00 | 2.00 | 0.50 |"),
            "{t}"
        );
    }
}
