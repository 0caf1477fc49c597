//! MCAP export benchmark: writing the recording of a whole mission (frames and events
//! already in memory, as `GET …/recording.mcap` has them after decoding the stored blob),
//! beside today's stored blob (`frames::Encoder`, zstd MessagePack) of the same mission.
//! Prints both sizes and their ratio once per configuration. Figures: docs/recordings.md.
//!
//! `cargo bench -p sar-server --bench recording`
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use sar_server::recording::export::RecordingHead;
use sar_server::recording::{MissionRecording, mcap_bytes};
use sar_server::store::frames::{Encoder, Replay};
use sim_core::{MissionOptions, Spotting, Team};
use uuid::Uuid;

fn recording(c: &mut Criterion) {
    // The third: a SLAM mission that runs its whole 600 s (the `ranged` spotting leaves
    // scenario-1's robot unfinished at the limit), the size the target names.
    for (name, team, spotting) in [
        ("scenario-1", Team::SLAM_UGV, Spotting::Reference),
        ("scenario-2", Team::SLAM_UGV, Spotting::Reference),
        ("scenario-1", Team::SLAM_UGV, Spotting::Ranged),
        ("scenario-2", Team::UAV_UGV, Spotting::Reference),
    ] {
        let scenario = sim_core::scenario::builtin(name).expect("built-in scenario");
        let options = MissionOptions {
            team,
            spotting,
            ..Default::default()
        };
        let mut m = sim_core::Mission::new(&scenario, &options).expect("valid mission");
        while m.step() {}
        let result = m.result();
        let rec = MissionRecording {
            head: RecordingHead {
                mission_id: Some(Uuid::nil()),
                scenario: &scenario,
                options: &options,
                started_at_ms: 1_765_000_000_000,
            },
            frames: m.frames(),
            events: m.events(),
            result: Some(&result),
        };
        let replay = Replay {
            mission_id: Uuid::nil(),
            frame_rate_hz: options.frame_rate_hz,
            frames: m.frames(),
            events: m.events(),
        };
        let mut encoder = Encoder::new().expect("zstd");
        let blob = encoder.encode(&replay).expect("blob");
        let t0 = Instant::now();
        let file = mcap_bytes(&rec).expect("mcap");
        let once = t0.elapsed();
        eprintln!(
            "{name} {team} spotting {spotting}: {:?} at {:.1} s, {} frames, {} events; stored blob {} B, MCAP {} B \
             ({:.2}× the blob), first write {:.1} ms",
            result.outcome,
            result.sim_time_s,
            m.frames().len(),
            m.events().len(),
            blob.data.len(),
            file.len(),
            file.len() as f64 / blob.data.len() as f64,
            once.as_secs_f64() * 1e3,
        );
        let mut group = c.benchmark_group(format!("{name}-{team}-{spotting}"));
        group.sample_size(20);
        group.warm_up_time(std::time::Duration::from_millis(500));
        group.measurement_time(std::time::Duration::from_secs(3));
        group.bench_function("mcap", |b| b.iter(|| mcap_bytes(&rec).expect("mcap")));
        group.bench_function("stored blob", |b| {
            b.iter(|| encoder.encode(&replay).expect("blob"))
        });
        group.finish();
    }
}

criterion_group!(benches, recording);
criterion_main!(benches);
