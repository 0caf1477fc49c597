//! A quick batch of one team over seeds, for measuring during development (the
//! documented table comes from `sar baselines`): `cargo run --release -p sim-core
//! --example explorer_batch -- <team> <scenario-1|scenario-2|generated> <seeds> [visit]`,
//! with `EXPLORER=<json>` for the explorer's options (as `--explorer`).

use std::time::Instant;

use sim_core::scenario::{GeneratorParams, builtin, generate};
use sim_core::{MissionOptions, Outcome, Team};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let team: Team = args.get(1).map_or("explorer_ugv", |s| s).parse().unwrap();
    let which = args.get(2).map_or("scenario-1", |s| s.as_str()).to_string();
    let seeds: u64 = args.get(3).map_or(10, |s| s.parse().unwrap());
    let mut opts = MissionOptions {
        team,
        noise: true,
        ..MissionOptions::default()
    };
    if let Some(v) = args.get(4) {
        opts.explorer.visit = serde_json::from_value(serde_json::json!(v)).unwrap();
    }
    // `EXPLORER='{"cell_m":0.1}'`: the explorer's options, as the CLI's `--explorer`.
    if let Ok(json) = std::env::var("EXPLORER") {
        let visit = opts.explorer.visit;
        opts.explorer = serde_json::from_str(&json).unwrap();
        if args.get(4).is_some() {
            opts.explorer.visit = visit;
        }
    }
    let (mut ok, mut sum_t, mut sum_done, mut n_done, mut sim, mut wall) =
        (0, 0.0, 0.0, 0, 0.0, 0.0);
    for seed in 0..seeds {
        let scenario = if which == "generated" {
            generate(&GeneratorParams {
                seed,
                rocks: 5 + (seed % 11) as usize,
                victims: 3,
                ..Default::default()
            })
        } else {
            builtin(&which).unwrap()
        };
        let o = MissionOptions {
            seed,
            ..opts.clone()
        };
        let t0 = Instant::now();
        let r = sim_core::run(&scenario, &o).unwrap();
        wall += t0.elapsed().as_secs_f64();
        sim += r.sim_time_s;
        let reached = r
            .victims
            .iter()
            .filter(|v| v.reached_at_s.is_some())
            .count();
        if r.outcome != Outcome::Success && std::env::var_os("DIAG").is_some() {
            for v in &r.victims {
                let sv = scenario.victims.iter().find(|x| x.id == v.id).unwrap();
                println!(
                    "   {} at {:?} {:?} z {:.2}: detected {:?} err {:?} reached {:?} passed {:?} sightings {}",
                    v.id,
                    v.position,
                    sv.posture,
                    sv.position[2],
                    v.detected_at_s,
                    v.report_error_m,
                    v.reached_at_s,
                    v.passed_undetected_at_s,
                    v.sightings
                );
            }
            let mut m = sim_core::Mission::new(&scenario, &o).unwrap();
            let mut best = vec![(f64::INFINITY, 0.0, String::new()); r.victims.len()];
            while m.step() {
                if let Some(f) = m.frames().last() {
                    for (k, v) in r.victims.iter().enumerate() {
                        let d = (f.ugv.position[0] - v.position[0])
                            .hypot(f.ugv.position[1] - v.position[1]);
                        if d < best[k].0 {
                            best[k] = (d, f.t, f.ugv.state.clone());
                        }
                    }
                }
            }
            println!("   closest approach per victim (d, t, state): {best:?}");
            let snap = m.explorer_snapshot(0).unwrap();
            for e in &snap.estimates {
                println!(
                    "   estimate {:?} sigma {:.2} n {} conf {} visited {}",
                    e.position, e.sigma_m, e.sightings, e.confirmed, e.visited
                );
            }
            let unseen = snap.seen.iter().filter(|s| !**s).count();
            println!(
                "   frontiers {} unseen cells {}",
                snap.frontiers.len(),
                unseen
            );
        }
        if r.outcome == Outcome::Success {
            ok += 1;
            sum_t += r.mission_time_s.unwrap();
        }
        if let Some(d) = r.controller_done_s {
            sum_done += d;
            n_done += 1;
        }
        println!(
            "seed {seed}: {:?} reached {reached}/{} mission {:?} done {:?} search {:?} collisions {} false {}",
            r.outcome,
            r.victims.len(),
            r.mission_time_s.map(|t| (t * 10.0).round() / 10.0),
            r.controller_done_s.map(|t| (t * 10.0).round() / 10.0),
            r.search_time_s.map(|t| (t * 10.0).round() / 10.0),
            r.ugv_collisions,
            r.false_detections,
        );
    }
    println!(
        "{team} {which}: success {ok}/{seeds}; mean mission time (successes) {:.1} s; mean controller_done {:.1} s ({n_done} runs); {:.0}x real time",
        sum_t / f64::from(ok.max(1)),
        sum_done / f64::from(n_done.max(1)),
        sim / wall
    );
}
