//! Writing a finished mission as an MCAP file (the `mcap` crate): zstd-compressed chunks,
//! message indexes after each chunk and a summary (schemas, channels, statistics, chunk
//! and metadata indexes) so that Foxglove and Lichtblick seek without reading it all.
//!
//! Messages are the [`Translator`]'s (JSON, Foxglove well-known schemas), frames and events
//! merged in time order; metadata records carry the scenario, the options, the mission
//! (id, seed, code versions, start time) and the result.

use std::collections::{BTreeMap, HashMap, VecDeque};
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
    /// What it is about: the mission, its scenario, options and start.
    pub head: RecordingHead<'a>,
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
    /// The stored frames did not decode.
    #[error("decoding the stored frames: {0}")]
    Frames(std::io::Error),
}

/// Write `rec` as an MCAP file into `w`; returns `w` (a [`McapStream`] given every
/// event and frame at once).
pub fn write_mcap<W: Write + Seek>(rec: &MissionRecording<'_>, w: W) -> Result<W, ExportError> {
    let mut stream = McapStream::start(&rec.head, w)?;
    stream.push_events(rec.events);
    stream.push_frames(rec.frames)?;
    stream.finish(rec.result)
}

/// What a recording is about, known before its first frame.
#[derive(Debug, Clone, Copy)]
pub struct RecordingHead<'a> {
    /// The mission (`None` for a `sar run` outside the service).
    pub mission_id: Option<Uuid>,
    /// Its scenario.
    pub scenario: &'a Scenario,
    /// Its options (team, seed, …).
    pub options: &'a MissionOptions,
    /// Wall-clock start, ms since the Unix epoch: log times are this plus simulated time.
    pub started_at_ms: i64,
}

/// An MCAP file written as its mission's frames and events come (a mission running, or
/// a stored recording decoded a chunk at a time), so that neither is ever held whole:
/// memory is one chunk of the file, the [`Translator`]'s state (the paths so far and, for
/// a grid, its latest whole copy) and the events not yet written. Give it every event
/// recorded so far before the frames recorded with them ([`Self::push_events`], then
/// [`Self::push_frames`]), then [`Self::finish`]: the file is the one [`write_mcap`]
/// writes of the same frames and events.
pub struct McapStream<'a, W: Write + Seek> {
    writer: mcap::Writer<W>,
    head: RecordingHead<'a>,
    translator: Translator,
    channels: HashMap<Topic, u16>,
    sequences: HashMap<Topic, u32>,
    out: Outbox,
    /// Events given and not yet written (they go before the first frame at or after
    /// their time).
    pending: VecDeque<Event>,
    frames: u64,
    events: u64,
}

impl<'a, W: Write + Seek> McapStream<'a, W> {
    /// Start the file of `head`'s mission in `w`: header, schemas, channels and the
    /// scenario's and options' metadata.
    pub fn start(head: &RecordingHead<'a>, w: W) -> Result<Self, ExportError> {
        let mut writer = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .compression_level(ZSTD_LEVEL)
            // One thread: the caller is a request or a CLI run, the other cores simulate.
            .compression_threads(0)
            .chunk_size(Some(CHUNK_BYTES))
            .profile("")
            .library(format!("sar-mission-control/{}", env!("CARGO_PKG_VERSION")))
            .create(w)?;
        let start_ns = u64::try_from(head.started_at_ms).unwrap_or(0) * 1_000_000;
        let translator =
            Translator::new(Mode::Recording, head.scenario, head.options.team, start_ns);
        let mut channels = HashMap::new();
        for &topic in translator.topics() {
            let schema = topic.schema();
            let schema_id =
                writer.add_schema(schema.name(), "jsonschema", schema.text().as_bytes())?;
            let id = writer.add_channel(schema_id, topic.name(), "json", &BTreeMap::new())?;
            channels.insert(topic, id);
        }
        for m in head_metadata(head)? {
            writer.write_metadata(&m)?;
        }
        Ok(Self {
            writer,
            head: *head,
            translator,
            channels,
            sequences: HashMap::new(),
            out: Outbox::default(),
            pending: VecDeque::new(),
            frames: 0,
            events: 0,
        })
    }

    /// The next events, in time order (each is written before the first frame at or
    /// after its time).
    pub fn push_events(&mut self, events: &[Event]) {
        self.pending.extend(events.iter().cloned());
    }

    /// The next frames, in time order.
    pub fn push_frames(&mut self, frames: &[Frame]) -> Result<(), ExportError> {
        for f in frames {
            while let Some(e) = self.pending.front()
                && event_time(e) <= f.t
            {
                self.translator.event(e, &mut self.out);
                self.pending.pop_front();
                self.events += 1;
            }
            self.translator.frame(f, &mut self.out);
            self.frames += 1;
            // A `/tf` batch is logged at its window's start, before the window's other
            // messages: write once it is out, sorted, so that the file is in time order.
            if self.out.iter().any(|(topic, _, _)| topic == Topic::Tf) {
                self.out.sort_by_time();
                self.flush()?;
            }
        }
        Ok(())
    }

    fn flush(&mut self) -> Result<(), ExportError> {
        for (topic, log_time, data) in self.out.iter() {
            let Some(&channel_id) = self.channels.get(&topic) else {
                continue;
            };
            let seq = self.sequences.entry(topic).or_insert(0);
            *seq += 1;
            self.writer.write_to_known_channel(
                &MessageHeader {
                    channel_id,
                    sequence: *seq,
                    log_time,
                    publish_time: log_time,
                },
                data,
            )?;
        }
        self.out.clear();
        Ok(())
    }

    /// Write the events left, the last paths, the mission's metadata (and the result's,
    /// when there is one) and the summary; returns the output.
    pub fn finish(mut self, result: Option<&MissionResult>) -> Result<W, ExportError> {
        while let Some(e) = self.pending.pop_front() {
            self.translator.event(&e, &mut self.out);
            self.events += 1;
        }
        self.translator.finish(&mut self.out);
        self.out.sort_by_time();
        self.flush()?;
        for m in tail_metadata(&self.head, self.frames, self.events, result)? {
            self.writer.write_metadata(&m)?;
        }
        self.writer.finish()?;
        Ok(self.writer.into_inner())
    }
}

/// Write `rec` as MCAP bytes.
pub fn mcap_bytes(rec: &MissionRecording<'_>) -> Result<Vec<u8>, ExportError> {
    Ok(write_mcap(rec, std::io::Cursor::new(Vec::new()))?.into_inner())
}

fn record(name: &str, fields: Vec<(&str, String)>) -> Metadata {
    Metadata {
        name: name.into(),
        metadata: fields.into_iter().map(|(k, v)| (k.to_owned(), v)).collect(),
    }
}

/// The metadata records written first: `scenario` and `options`. Each has its document
/// as JSON under `json`, plus its main fields as plain strings so that a player's
/// metadata panel shows them at a glance.
fn head_metadata(head: &RecordingHead<'_>) -> Result<Vec<Metadata>, serde_json::Error> {
    let o = head.options;
    Ok(vec![
        record(
            "scenario",
            vec![
                ("name", head.scenario.name.clone()),
                ("json", serde_json::to_string(head.scenario)?),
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
    ])
}

/// The metadata records written last: `mission` (with its counts of frames and events),
/// and `result` when there is one.
fn tail_metadata(
    head: &RecordingHead<'_>,
    frames: u64,
    events: u64,
    result: Option<&MissionResult>,
) -> Result<Vec<Metadata>, serde_json::Error> {
    let o = head.options;
    let mut out = vec![record(
        "mission",
        vec![
            (
                "id",
                head.mission_id.map(|id| id.to_string()).unwrap_or_default(),
            ),
            ("seed", o.seed.to_string()),
            ("sim_core_version", sim_core::VERSION.to_string()),
            ("server_version", env!("CARGO_PKG_VERSION").to_string()),
            ("started_at_ms", head.started_at_ms.to_string()),
            ("frames", frames.to_string()),
            ("events", events.to_string()),
        ],
    )];
    if let Some(r) = result {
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

    /// A file written as the mission runs (events so far, then the frames recorded with
    /// them, a few at a time) is the file of the whole recording written at the end, byte
    /// for byte: streaming changes no message and no order.
    #[test]
    fn a_file_written_as_the_mission_runs_is_the_whole_recordings() {
        for team in [Team::UAV_UGV, Team::SLAM_UGV, Team::EXPLORER_UGV] {
            let scenario = sim_core::scenario::builtin("scenario-2").unwrap();
            let options = MissionOptions {
                team,
                time_limit_s: 40.0,
                ..Default::default()
            };
            let head = RecordingHead {
                mission_id: Some(Uuid::nil()),
                scenario: &scenario,
                options: &options,
                started_at_ms: 1_700_000_000_000,
            };
            let mut m = sim_core::Mission::new(&scenario, &options).unwrap();
            let mut stream = McapStream::start(&head, std::io::Cursor::new(Vec::new())).unwrap();
            let (mut all, mut events) = (Vec::new(), 0);
            loop {
                let going = m.step();
                if !going || m.frames().len() >= 7 {
                    stream.push_events(&m.events()[events..]);
                    events = m.events().len();
                    let frames = m.take_frames();
                    stream.push_frames(&frames).unwrap();
                    all.extend(frames);
                }
                if !going {
                    break;
                }
            }
            let result = m.result();
            let streamed = stream.finish(Some(&result)).unwrap().into_inner();
            let whole = mcap_bytes(&MissionRecording {
                head,
                frames: &all,
                events: m.events(),
                result: Some(&result),
            })
            .unwrap();
            assert!(all.len() > 300 && m.events().len() > 2, "{team}");
            assert!(streamed == whole, "{team}: the streamed file differs");
        }
    }

    /// The crate's own reader (a second implementation is the Python test) reads the
    /// file back: summary channels, counts per channel, time order, metadata.
    #[test]
    fn a_recording_reads_back() {
        for team in [Team::UAV_UGV, Team::SLAM_UGV] {
            let (scenario, options, m) = run(team, 30.0);
            let result = m.result();
            let rec = MissionRecording {
                head: RecordingHead {
                    mission_id: Some(Uuid::nil()),
                    scenario: &scenario,
                    options: &options,
                    started_at_ms: 1_700_000_000_000,
                },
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
