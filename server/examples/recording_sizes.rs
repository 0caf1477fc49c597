//! Where a recording's bytes go: runs one mission and prints, for its stored frames (the
//! service's `zstd+msgpack-chunks` blob, encoded as a worker does), the bytes of each part
//! of the frames (the robots and victims, the grid's cells and tiles, the explorer's seen
//! layer, frontiers and estimates; beside them the whole frontier list of each grid frame,
//! which a patch carried before its tiles held their own), each compressed on its own (the
//! blob compresses them together), with the service's default options and seed 0 (as
//! `sar run`), and the dashboard's live
//! stream (the frames' JSON) per simulated second. The MCAP file's bytes per topic come
//! from `sar run --mcap` and `scripts/mcap-topics.py`. Figures: docs/recordings.md.
//!
//! `cargo run --example recording_sizes -- SCENARIO.json TEAM TIME_LIMIT_S [FRAME_RATE_HZ]`

use std::io::Write;

use sar_server::store::frames::{CHUNK_FRAMES, Encoder};
use sim_core::{Frame, MissionOptions, Scenario, Team};

/// One part of the frames: its MessagePack bytes, raw and compressed on their own.
struct Part {
    name: &'static str,
    raw: u64,
    zstd: zstd::stream::write::Encoder<'static, Counter>,
}

/// A sink that only counts.
#[derive(Default)]
struct Counter(u64);

impl Write for Counter {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        self.0 += b.len() as u64;
        Ok(b.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl Part {
    fn new(name: &'static str) -> Self {
        Self {
            name,
            raw: 0,
            zstd: zstd::stream::write::Encoder::new(Counter::default(), 1).expect("zstd"),
        }
    }

    fn add<T: serde::Serialize + ?Sized>(&mut self, value: &T) {
        let bytes = rmp_serde::to_vec_named(value).expect("msgpack");
        self.raw += bytes.len() as u64;
        self.zstd.write_all(&bytes).expect("zstd");
    }
}

/// The seed (`sar run`'s default).
const SEED: u64 = 0;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [file, team, limit, rest @ ..] = &args[..] else {
        eprintln!("usage: recording_sizes SCENARIO.json TEAM TIME_LIMIT_S [FRAME_RATE_HZ]");
        std::process::exit(2);
    };
    let scenario: Scenario =
        serde_json::from_str(&std::fs::read_to_string(file).expect("reading the scenario"))
            .expect("a scenario");
    let team: Team = team.parse().expect("a team");
    // The service's (and `sar run`'s) defaults for everything else.
    use sar_server::domain::model::{CommonOptions, MissionSpec, OptionsRequest};
    let common = CommonOptions::parse(
        OptionsRequest {
            time_limit_s: Some(limit.parse().expect("a time limit")),
            frame_rate_hz: rest.first().map(|r| r.parse().expect("a rate")),
            ..Default::default()
        },
        10.0,
    )
    .expect("valid options");
    let options: MissionOptions =
        MissionSpec::new(scenario.name.clone(), team, SEED, &common, None).options();
    let mut m = sim_core::Mission::new(&scenario, &options).expect("a valid mission");
    let mut encoder = Encoder::new().expect("zstd");
    let mut blob = encoder
        .chunked(uuid::Uuid::nil(), options.frame_rate_hz)
        .expect("zstd");
    let mut parts = [
        "robots and victims",
        "grid cells (whole)",
        "grid tiles' cells",
        "seen (whole)",
        "tiles' seen",
        "frontiers",
        "estimates",
        "frontiers, whole lists",
    ]
    .map(Part::new);
    let (mut frames, mut grids, mut keys, mut frontiers) = (0u64, 0u64, 0u64, 0u64);
    let (mut live, mut live_max) = (0u64, 0usize);
    // The grid rebuilt from its frames: its whole frontier list at each grid frame is
    // what a grid frame carried before a patch's tiles held their own.
    let mut whole: Option<sim_core::mission::GridFrame> = None;
    let mut measure = |chunk: &[Frame]| {
        for f in chunk {
            frames += 1;
            let text = serde_json::to_vec(f).expect("json");
            live += text.len() as u64;
            live_max = live_max.max(text.len());
            let mut bare = f.clone();
            let grid = bare.grid.take();
            parts[0].add(&bare);
            let Some(g) = grid else { continue };
            grids += 1;
            keys += u64::from(!g.patch);
            parts[1].add(&g.cells);
            for t in &g.tiles {
                parts[2].add(&t.cells);
                parts[4].add(&t.seen);
            }
            let w = whole.get_or_insert_with(|| sim_core::mission::GridFrame::unknown_like(&g));
            w.apply(&g);
            if let Some(e) = &w.explorer {
                parts[7].add(&e.frontiers);
            }
            if let Some(e) = &g.explorer {
                parts[3].add(&e.seen);
                parts[5].add(&e.frontiers);
                parts[6].add(&e.estimates);
                frontiers += e.frontiers.len() as u64;
            }
        }
    };
    loop {
        let going = m.step();
        if !going || m.frames().len() >= CHUNK_FRAMES {
            let chunk = m.take_frames();
            measure(&chunk);
            blob.push_frames(&chunk).expect("encoding");
        }
        if !going {
            break;
        }
    }
    let blob = blob.finish(m.events()).expect("encoding");
    let sim_s = m.time_s();
    println!(
        "{team} on {} for {sim_s:.0} s at {} Hz: {frames} frames ({grids} with the grid, {keys} whole), {} events",
        scenario.name,
        options.frame_rate_hz,
        m.events().len()
    );
    println!(
        "stored blob: {:.2} MB ({:.2} MB of MessagePack)",
        blob.data.len() as f64 / 1e6,
        blob.raw_bytes as f64 / 1e6
    );
    for p in parts {
        let zstd = p.zstd.finish().expect("zstd").0;
        println!(
            "  {:22} raw {:9.2} MB  zstd {:8.2} MB",
            p.name,
            p.raw as f64 / 1e6,
            zstd as f64 / 1e6
        );
    }
    println!(
        "frontiers: {frontiers} points over {grids} grid frames ({:.0} a grid frame)",
        frontiers as f64 / grids.max(1) as f64
    );
    println!(
        "live frames (JSON): {:.2} MB in all, {:.1} kB per simulated second, largest {:.2} MB",
        live as f64 / 1e6,
        live as f64 / sim_s.max(1e-9) / 1e3,
        live_max as f64 / 1e6
    );
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    if let Some(hwm) = status.lines().find(|l| l.starts_with("VmHWM")) {
        println!(
            "peak memory of this tool: {}",
            hwm.trim_start_matches("VmHWM:").trim()
        );
    }
}
