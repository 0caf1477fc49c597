//! Whole-mission benchmarks: every team × detector on both study scenarios, one whole
//! mission per iteration (default options, seed 0, on_report). Throughput is reported in
//! physics steps, so the real-time factor is `steps/s × 0.008`; the simulated time and
//! the real-time factor of each configuration are also printed.
//!
//! `cargo bench -p sim-core --bench missions`
use std::time::Instant;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sim_core::{Detector, MissionOptions, Team};

fn configs() -> Vec<(Team, Detector)> {
    vec![
        (Team::UavUgv, Detector::Frame),
        (Team::UavUgv, Detector::CenterPixel),
        (Team::UavUgv, Detector::Supervisor),
        (Team::SlamUgv, Detector::Frame),
    ]
}

fn missions(c: &mut Criterion) {
    for name in ["scenario-1", "scenario-2"] {
        let scenario = sim_core::scenario::builtin(name).expect("built-in scenario");
        let mut group = c.benchmark_group(name);
        group.sample_size(10);
        group.warm_up_time(std::time::Duration::from_millis(500));
        group.measurement_time(std::time::Duration::from_secs(3));
        for (team, detector) in configs() {
            let options = MissionOptions {
                team,
                detector,
                ..Default::default()
            };
            let t0 = Instant::now();
            let probe = sim_core::run(&scenario, &options).expect("valid mission");
            let wall = t0.elapsed().as_secs_f64();
            eprintln!(
                "{name} {team} {detector}: {:?}, {:.1} s simulated in {:.1} ms → {:.0}× real time",
                probe.outcome,
                probe.sim_time_s,
                wall * 1e3,
                probe.sim_time_s / wall
            );
            group.throughput(Throughput::Elements(probe.steps));
            let id = match team {
                Team::UavUgv => format!("{team}/{detector}"),
                Team::SlamUgv => team.to_string(),
            };
            group.bench_function(id, |b| {
                b.iter(|| sim_core::run(&scenario, &options).expect("valid mission"))
            });
        }
        group.finish();
    }
}

criterion_group!(benches, missions);
criterion_main!(benches);
