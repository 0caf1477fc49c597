//! Whole-mission benchmarks: the cases `sar bench` measures ([`sim_core::benchmark_cases`]:
//! every detector with the study's protocol, each improvement alone and all together) on
//! both study scenarios, one whole mission per iteration (seed 0). Throughput is reported
//! in physics steps, so the real-time factor is `steps/s × 0.008`; the simulated time and
//! the real-time factor of each case are also printed. `sar bench` adds the CPU-time
//! factor and the rapier/ours split of the same cases.
//!
//! `cargo bench -p sim-core --bench missions`
use std::time::Instant;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sim_core::Team;

fn missions(c: &mut Criterion) {
    for name in ["scenario-1", "scenario-2"] {
        let scenario = sim_core::scenario::builtin(name).expect("built-in scenario");
        let mut group = c.benchmark_group(name);
        group.sample_size(10);
        group.warm_up_time(std::time::Duration::from_millis(500));
        group.measurement_time(std::time::Duration::from_secs(3));
        for options in Team::ALL
            .iter()
            .flat_map(|&t| sim_core::benchmark_cases(t))
            .chain(sim_core::team_benchmark_cases())
        {
            let (team, detector) = (options.team, options.detector);
            let t0 = Instant::now();
            let probe = sim_core::run(&scenario, &options).expect("valid mission");
            let wall = t0.elapsed().as_secs_f64();
            eprintln!(
                "{name} {team} {detector} {}: {:?}, {:.1} s simulated in {:.1} ms → {:.0}× real time",
                options.protocol_name(),
                probe.outcome,
                probe.sim_time_s,
                wall * 1e3,
                probe.sim_time_s / wall
            );
            group.throughput(Throughput::Elements(probe.steps));
            let id = if team.has_uavs() {
                format!("{team}/{detector}/{}", options.protocol_name())
            } else {
                format!("{team}/{}", options.protocol_name())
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
