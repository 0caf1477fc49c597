//! Writing a finished mission as an MCAP file (the `mcap` crate): zstd-compressed chunks,
//! message indexes after each chunk and a summary (schemas, channels, statistics, chunk
//! and metadata indexes) so that Foxglove and Lichtblick seek without reading it all.
//!
//! Messages are the [`Translator`]'s (JSON, Foxglove well-known schemas), frames and events
//! merged in time order; metadata records carry the scenario, the options, the mission
//! (id, seed, code versions, start time) and the result.

use std::collections::{BTreeMap, HashMap};
use std::io::{Seek, Write};

use mcap::records::{MessageHeader, Metadata};
use sim_core::{Event, Frame, MissionOptions, MissionResult, Scenario};
use uuid::Uuid;

use super::channels::{Mode, Outbox, Topic, Translator, event_time};

/// Target uncompressed size of a chunk: the unit a player decompresses to seek.
pub const CHUNK_BYTES: u64 = 4 * 1024 * 1024;
/// zstd level of the chunks: 1, the fastest standard level (the recording is written
/// on request or after a run, and the data compress well at any level).
pub const ZSTD_LEVEL: u32 = 1;

/// Everything a recording is made of.
#[derive(Debug, Clone, Copy)]
pub struct MissionRecording<'a> {
    /// The mission (`None` for a `sar run` outside the service).
    pub mission_id: Option<Uuid>,
    /// Its scenario.
    pub scenario: &'a Scenario,
    /// Its options (team, seed, …).
    pub options: &'a MissionOptions,
    /// Wall-clock start, ms since the Unix epoch: log times are this plus simulated time.
    pub started_at_ms: i64,
    /// Frames, in time order.
    pub frames: &'a [Frame],
    /// Events, in time order.
    pub events: &'a [Event],
    /// The result, when the mission finished.
    pub result: Option<&'a MissionResult>,
}

/// Why a recording could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The MCAP writer failed (including I/O errors of the output).
    #[error("writing MCAP: {0}")]
    Mcap(#[from] mcap::McapError),
    /// A metadata document did not serialise.
    #[error("serialising metadata: {0}")]
    Json(#[from] serde_json::Error),
}

/// Write `rec` as an MCAP file into `w`; returns `w`.
pub fn write_mcap<W: Write + Seek>(rec: &MissionRecording<'_>, w: W) -> Result<W, ExportError> {
    let mut writer = mcap::WriteOptions::new()
        .compression(Some(mcap::Compression::Zstd))
        .compression_level(ZSTD_LEVEL)
        // One thread: the caller is a request or a CLI run, the other cores simulate.
        .compression_threads(0)
        .chunk_size(Some(CHUNK_BYTES))
        .profile("")
        .library(format!("sar-mission-control/{}", env!("CARGO_PKG_VERSION")))
        .create(w)?;

    let start_ns = u64::try_from(rec.started_at_ms).unwrap_or(0) * 1_000_000;
    let mut translator = Translator::new(Mode::Recording, rec.scenario, rec.options.team, start_ns);
    let mut channels = HashMap::new();
    for &topic in translator.topics() {
        let schema = topic.schema();
        let schema_id = writer.add_schema(schema.name(), "jsonschema", schema.text().as_bytes())?;
        let id = writer.add_channel(schema_id, topic.name(), "json", &BTreeMap::new())?;
        channels.insert(topic, id);
    }
    for m in metadata(rec)? {
        writer.write_metadata(&m)?;
    }

    let mut sequences: HashMap<Topic, u32> = HashMap::new();
    let mut out = Outbox::default();
    let mut flush = |writer: &mut mcap::Writer<W>, out: &mut Outbox| -> Result<(), ExportError> {
        for (topic, log_time, data) in out.iter() {
            let Some(&channel_id) = channels.get(&topic) else {
                continue;
            };
            let seq = sequences.entry(topic).or_insert(0);
            *seq += 1;
            writer.write_to_known_channel(
                &MessageHeader {
                    channel_id,
                    sequence: *seq,
                    log_time,
                    publish_time: log_time,
                },
                data,
            )?;
        }
        out.clear();
        Ok(())
    };
    let mut events = rec.events.iter().peekable();
    for f in rec.frames {
        while let Some(e) = events.next_if(|e| event_time(e) <= f.t) {
            translator.event(e, &mut out);
        }
        translator.frame(f, &mut out);
        // A `/tf` batch is logged at its window's start, before the window's other
        // messages: write once it is out, sorted, so that the file is in time order.
        if out.iter().any(|(topic, _, _)| topic == Topic::Tf) {
            out.sort_by_time();
            flush(&mut writer, &mut out)?;
        }
    }
    for e in events {
        translator.event(e, &mut out);
    }
    translator.finish(&mut out);
    out.sort_by_time();
    flush(&mut writer, &mut out)?;
    writer.finish()?;
    Ok(writer.into_inner())
}

/// Write `rec` as MCAP bytes.
pub fn mcap_bytes(rec: &MissionRecording<'_>) -> Result<Vec<u8>, ExportError> {
    Ok(write_mcap(rec, std::io::Cursor::new(Vec::new()))?.into_inner())
}

/// The metadata records: `scenario`, `options`, `mission`, and `result` when there is one.
/// Each has its document as JSON under `json`, plus its main fields as plain strings so
/// that a player's metadata panel shows them at a glance.
fn metadata(rec: &MissionRecording<'_>) -> Result<Vec<Metadata>, serde_json::Error> {
    let record = |name: &str, fields: Vec<(&str, String)>| Metadata {
        name: name.into(),
        metadata: fields.into_iter().map(|(k, v)| (k.to_owned(), v)).collect(),
    };
    let o = rec.options;
    let mut out = vec![
        record(
            "scenario",
            vec![
                ("name", rec.scenario.name.clone()),
                ("json", serde_json::to_string(rec.scenario)?),
            ],
        ),
        record(
            "options",
            vec![
                ("team", o.team.to_string()),
                ("detector", o.detector.to_string()),
                ("ugv_start", o.ugv_start.to_string()),
                ("seed", o.seed.to_string()),
                ("noise", o.noise.to_string()),
                ("time_limit_s", o.time_limit_s.to_string()),
                ("frame_rate_hz", o.frame_rate_hz.to_string()),
                ("json", serde_json::to_string(o)?),
            ],
        ),
        record(
            "mission",
            vec![
                (
                    "id",
                    rec.mission_id.map(|id| id.to_string()).unwrap_or_default(),
                ),
                ("seed", o.seed.to_string()),
                ("sim_core_version", sim_core::VERSION.to_string()),
                ("server_version", env!("CARGO_PKG_VERSION").to_string()),
                ("started_at_ms", rec.started_at_ms.to_string()),
                ("frames", rec.frames.len().to_string()),
                ("events", rec.events.len().to_string()),
            ],
        ),
    ];
    if let Some(r) = rec.result {
        let opt = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
        out.push(record(
            "result",
            vec![
                (
                    "outcome",
                    serde_json::to_value(r.outcome)?
                        .as_str()
                        .unwrap_or("")
                        .to_owned(),
                ),
                ("mission_time_s", opt(r.mission_time_s)),
                ("search_time_s", opt(r.search_time_s)),
                ("rescue_time_s", opt(r.rescue_time_s)),
                ("sim_time_s", r.sim_time_s.to_string()),
                ("version", r.version.clone()),
                ("json", serde_json::to_string(r)?),
            ],
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use sim_core::Team;

    fn run(team: Team, limit: f64) -> (Scenario, MissionOptions, sim_core::Mission) {
        let scenario = sim_core::scenario::builtin("scenario-2").unwrap();
        let options = MissionOptions {
            team,
            time_limit_s: limit,
            ..Default::default()
        };
        let mut m = sim_core::Mission::new(&scenario, &options).unwrap();
        while m.step() {}
        (scenario, options, m)
    }

    /// The crate's own reader (a second implementation is the Python test) reads the
    /// file back: summary channels, counts per channel, time order, metadata.
    #[test]
    fn a_recording_reads_back() {
        for team in [Team::UAV_UGV, Team::SLAM_UGV] {
            let (scenario, options, m) = run(team, 30.0);
            let result = m.result();
            let rec = MissionRecording {
                mission_id: Some(Uuid::nil()),
                scenario: &scenario,
                options: &options,
                started_at_ms: 1_700_000_000_000,
                frames: m.frames(),
                events: m.events(),
                result: Some(&result),
            };
            let bytes = mcap_bytes(&rec).unwrap();
            let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
            let topics: Vec<&str> = {
                let mut t: Vec<&str> = summary
                    .channels
                    .values()
                    .map(|c| c.topic.as_str())
                    .collect();
                t.sort();
                t
            };
            let mut want: Vec<&str> = Topic::for_team(team).iter().map(|t| t.name()).collect();
            want.sort();
            assert_eq!(topics, want, "{team:?}");
            assert!(!summary.chunk_indexes.is_empty());
            let mut counts: HashMap<String, usize> = HashMap::new();
            let mut last = 0u64;
            for msg in mcap::MessageStream::new(&bytes).unwrap() {
                let msg = msg.unwrap();
                assert!(msg.log_time >= last, "{team:?}: out of order");
                last = msg.log_time;
                *counts.entry(msg.channel.topic.clone()).or_default() += 1;
                let _: serde_json::Value = serde_json::from_slice(&msg.data).unwrap();
            }
            let windows = |period: f64| {
                let mut b: Vec<i64> = m
                    .frames()
                    .iter()
                    .map(|f| (f.t / period).floor() as i64)
                    .collect();
                b.dedup();
                b.len()
            };
            assert_eq!(counts["/tf"], windows(super::super::channels::TF_WINDOW_S));
            assert_eq!(
                counts["/state"],
                windows(super::super::channels::STATE_PERIOD_S)
            );
            assert_eq!(counts["/events"], m.events().len());
            if team == Team::SLAM_UGV {
                // The grids that changed, at most every GRID_PERIOD_S, the first included.
                let (mut last, mut at, mut grids) = (None, f64::NEG_INFINITY, 0);
                for f in m.frames() {
                    let Some(g) = &f.grid else { continue };
                    let period = super::super::channels::GRID_PERIOD_S;
                    if last != Some(&g.cells) && f.t - at >= period - 1e-9 {
                        grids += 1;
                        (last, at) = (Some(&g.cells), f.t);
                    }
                }
                assert!(grids > 0);
                assert_eq!(counts["/slam/grid"], grids);
            }
            let stats = summary.stats.unwrap();
            assert_eq!(stats.metadata_count, 4);
            let first_t = m
                .events()
                .first()
                .map_or(m.frames()[0].t, |e| event_time(e).min(m.frames()[0].t));
            assert_eq!(
                stats.message_start_time,
                1_700_000_000_000_000_000 + (first_t * 1e9).round() as u64
            );
        }
    }
}
