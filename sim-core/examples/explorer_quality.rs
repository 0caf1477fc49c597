//! How good a robot the explorer is (issue #37): per floor, the share of runs that rescue
//! everyone, the median error of its victim estimates at detection
//! (`victims[].report_error_m`) and the median collisions per mission (`ugv_collisions`),
//! under the service's protocol (sensor and field noise on).
//!
//! `cargo build --workspace --example explorer_quality` then
//! `target/debug/examples/explorer_quality <floors> <seeds> [threads]`, with `<floors>` a
//! comma-separated list of `scenario-1`, `scenario-2` and generated square floors
//! `gen<side>` (the study's clutter, 0.3 rocks per m², 4 victims, generator seed = mission
//! seed, time limit 7,200 s) and `<seeds>` a range `a..b`. `EXPLORER=<json>` sets the
//! explorer's options (as `--explorer`); `DIAG=1` prints every victim of every run.

use std::sync::Mutex;
use std::time::Instant;

use sim_core::scenario::{GeneratorParams, Scenario, builtin, generate};
use sim_core::{FieldNoise, MissionOptions, Outcome, Team};

/// One run's figures.
struct Run {
    seed: u64,
    success: bool,
    errors: Vec<f64>,
    collisions: u32,
    mission_s: Option<f64>,
    sim_s: f64,
    wall_s: f64,
    lines: Vec<String>,
}

fn scenario(floor: &str, seed: u64) -> (Scenario, f64) {
    if let Some(side) = floor.strip_prefix("gen") {
        let side: f64 = side.parse().expect("gen<side>");
        let mut p = GeneratorParams {
            seed,
            rocks: (0.3 * side * side).round() as usize,
            victims: 4,
            ..GeneratorParams::default()
        };
        p.arena.size = [side, side];
        p.arena.center = [side / 2.0, side / 2.0];
        (generate(&p), 7200.0)
    } else {
        (builtin(floor).expect("a built-in scenario"), 600.0)
    }
}

fn run(floor: &str, seed: u64, base: &MissionOptions) -> Run {
    let (s, limit) = scenario(floor, seed);
    let o = MissionOptions {
        seed,
        time_limit_s: limit,
        ..base.clone()
    };
    let t0 = Instant::now();
    let r = sim_core::run(&s, &o).expect("a valid mission");
    let wall_s = t0.elapsed().as_secs_f64();
    let mut lines = Vec::new();
    if std::env::var_os("DIAG").is_some() {
        for v in &r.victims {
            let sv = s.victims.iter().find(|x| x.id == v.id).expect("its victim");
            lines.push(format!(
                "    {floor} seed {seed} {} at ({:.2}, {:.2}) {:?} z {:.2}: detected {:?} err {} reached {:?} sightings {}",
                v.id,
                v.position[0],
                v.position[1],
                sv.posture,
                sv.position[2],
                v.detected_at_s.map(|t| (t * 10.0).round() / 10.0),
                v.report_error_m.map_or("-".into(), |e| format!("{e:.2}")),
                v.reached_at_s.map(|t| (t * 10.0).round() / 10.0),
                v.sightings
            ));
        }
    }
    Run {
        seed,
        success: r.outcome == Outcome::Success,
        errors: r.victims.iter().filter_map(|v| v.report_error_m).collect(),
        collisions: r.ugv_collisions,
        mission_s: r.mission_time_s,
        sim_s: r.sim_time_s,
        wall_s,
        lines,
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let floors: Vec<String> = args
        .get(1)
        .map_or("scenario-1,scenario-2", |s| s.as_str())
        .split(',')
        .map(str::to_string)
        .collect();
    let (a, b) = args
        .get(2)
        .map_or("0..5", |s| s.as_str())
        .split_once("..")
        .expect("seeds a..b");
    let seeds: Vec<u64> = (a.parse().unwrap()..b.parse().unwrap()).collect();
    let threads: usize = args.get(3).map_or(2, |s| s.parse().unwrap());
    let mut base = MissionOptions {
        team: Team::EXPLORER_UGV,
        noise: true,
        field_noise: FieldNoise::ALL,
        ..MissionOptions::default()
    };
    if let Ok(json) = std::env::var("EXPLORER") {
        base.explorer = serde_json::from_str(&json).expect("explorer options");
    }
    println!(
        "| floor | runs | everyone rescued | median report error, m | max report error, m | median collisions | max collisions | mean mission s (successes) | sim s / wall s |"
    );
    println!("|---|--:|--:|--:|--:|--:|--:|--:|--:|");
    for floor in &floors {
        let jobs = Mutex::new(seeds.clone().into_iter());
        let runs = Mutex::new(Vec::new());
        std::thread::scope(|sc| {
            for _ in 0..threads {
                sc.spawn(|| {
                    loop {
                        let Some(seed) = jobs.lock().unwrap().next() else {
                            break;
                        };
                        let r = run(floor, seed, &base);
                        runs.lock().unwrap().push(r);
                    }
                });
            }
        });
        let mut runs = runs.into_inner().unwrap();
        runs.sort_by_key(|r| r.seed);
        for r in &runs {
            for l in &r.lines {
                println!("{l}");
            }
            if std::env::var_os("DIAG").is_some() {
                println!(
                    "    {floor} seed {}: success {} collisions {} mission {:?}",
                    r.seed, r.success, r.collisions, r.mission_s
                );
            }
        }
        let ok = runs.iter().filter(|r| r.success).count();
        let errors: Vec<f64> = runs.iter().flat_map(|r| r.errors.iter().copied()).collect();
        let max_err = errors.iter().copied().fold(f64::NAN, f64::max);
        let cols: Vec<f64> = runs.iter().map(|r| f64::from(r.collisions)).collect();
        let max_cols = runs.iter().map(|r| r.collisions).max().unwrap_or(0);
        let done: Vec<f64> = runs.iter().filter_map(|r| r.mission_s).collect();
        let mean_done = done.iter().sum::<f64>() / done.len().max(1) as f64;
        let (sim, wall) = runs
            .iter()
            .fold((0.0, 0.0), |(s, w), r| (s + r.sim_s, w + r.wall_s));
        println!(
            "| {floor} | {} | {ok}/{} = {:.0} % | {:.2} | {:.2} | {} | {max_cols} | {:.1} | {:.0} |",
            runs.len(),
            runs.len(),
            100.0 * ok as f64 / runs.len().max(1) as f64,
            median(errors),
            max_err,
            median(cols),
            mean_done,
            sim / wall.max(1e-9)
        );
    }
}
