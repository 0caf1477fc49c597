//! Compact storage of a mission's recorded frames and events: one BLOB per mission
//! (`mission_frames`) of MessagePack compressed with zstd: written as the mission runs, a
//! chunk of frames at a time ([`ChunkedEncoder`], `zstd+msgpack-chunks`), or whole in one
//! document ([`Encoder::encode`], `zstd+msgpack`, as earlier versions stored every blob).
//! Both are read by the same functions.
//!
//! Encoding runs on the simulation thread, so its time is throughput
//! lost; reading a replay is rare. The stored form is therefore the one cheapest to write:
//! MessagePack (self-describing, so the tagged events and optional grid fields round-trip)
//! is twice as fast to produce as JSON, and zstd level 1 compresses it faster and
//! smaller than gzip compresses the JSON (figures in docs/benchmarks.md). `GET
//! /api/missions/{id}/frames` decodes the blob and answers the same JSON document as
//! before, identical byte for byte (tested), streamed: [`stream_window`] decompresses
//! the blob as a stream and writes its frames one at a time, so a download never holds
//! the decoded document.

use serde::{Deserialize, Serialize};
// (`Deserialize::deserialize` on rmp_serde's deserializer reads one value at a time.)
use sim_core::{Event, Frame};
use uuid::Uuid;

use crate::store::FramesBlob;

/// The `encoding` of blobs written by [`encode`].
pub const ENCODING: &str = "zstd+msgpack";
/// The `encoding` of blobs written as the mission runs by [`ChunkedEncoder`]: one zstd
/// stream holding a sequence of MessagePack values: the map `{mission_id,
/// frame_rate_hz}`, then arrays of frames (each of at most [`CHUNK_FRAMES`]), then `nil`,
/// then the array of events.
pub const CHUNKED_ENCODING: &str = "zstd+msgpack-chunks";
/// Frames a simulation holds before encoding them ([`ChunkedEncoder::push_frames`]).
pub const CHUNK_FRAMES: usize = 500;
/// zstd level: 1 is the fastest of the standard levels, and these blobs (repetitive
/// MessagePack) compress well at it already.
const ZSTD_LEVEL: i32 = 1;

/// The replay document (`GET /api/missions/{id}/frames`).
#[derive(Serialize)]
pub struct Replay<'a> {
    /// The mission.
    pub mission_id: Uuid,
    /// Frame rate of the recording, Hz.
    pub frame_rate_hz: f64,
    /// Frames, in time order.
    pub frames: &'a [Frame],
    /// Events, in time order.
    pub events: &'a [Event],
}

/// [`Replay`] read back from a blob.
/// (The mission id and rate are in the blob too; the readers of this type know them.)
#[derive(Deserialize)]
struct StoredReplay {
    frames: Vec<Frame>,
    events: Vec<Event>,
}

/// The events of a stored blob alone: its frames are skipped as they stream past.
#[derive(Deserialize)]
struct StoredEvents {
    #[allow(dead_code)]
    frames: serde::de::IgnoredAny,
    events: Vec<Event>,
}

/// Decode only the events of a stored blob (`GET …/events`), without holding its frames.
pub fn decode_events(blob: &FramesBlob) -> std::io::Result<Vec<Event>> {
    check_encoding(blob)?;
    let mut de = rmp_serde::Deserializer::new(blob_reader(blob)?);
    let events = if blob.encoding == CHUNKED_ENCODING {
        (|| {
            ChunkedHead::deserialize(&mut de)?;
            while Option::<serde::de::IgnoredAny>::deserialize(&mut de)?.is_some() {}
            Vec::<Event>::deserialize(&mut de)
        })()
    } else {
        StoredEvents::deserialize(&mut de).map(|s| s.events)
    }
    .map_err(std::io::Error::other)?;
    check_length(blob, de.into_inner())?;
    Ok(events)
}

/// Serialise and compress a replay (with a fresh [`Encoder`]).
pub fn encode(replay: &Replay<'_>) -> std::io::Result<FramesBlob> {
    Encoder::new()?.encode(replay)
}

/// Encodes replays into blobs, keeping its buffers and its zstd context from one replay
/// to the next. A simulation thread keeps one: a long `slam_ugv` replay is megabytes of
/// MessagePack, and growing fresh buffers to that size (page faults included) costs about
/// as much again as the encoding itself.
pub struct Encoder {
    packed: Vec<u8>,
    compressed: Vec<u8>,
    zstd: zstd::bulk::Compressor<'static>,
    /// The streaming context of [`ChunkedEncoder`]s, kept from one mission to the next
    /// (a fresh one allocates its tables again for every mission).
    stream: zstd::zstd_safe::CCtx<'static>,
}

impl Encoder {
    /// A new encoder at [`ZSTD_LEVEL`].
    pub fn new() -> std::io::Result<Self> {
        let mut stream = zstd::zstd_safe::CCtx::create();
        stream
            .set_parameter(zstd::zstd_safe::CParameter::CompressionLevel(ZSTD_LEVEL))
            .map_err(|code| {
                std::io::Error::other(format!(
                    "zstd level {ZSTD_LEVEL}: {}",
                    zstd::zstd_safe::get_error_name(code)
                ))
            })?;
        Ok(Self {
            packed: Vec::new(),
            compressed: Vec::new(),
            zstd: zstd::bulk::Compressor::new(ZSTD_LEVEL)?,
            stream,
        })
    }

    /// Serialise and compress a replay.
    pub fn encode(&mut self, replay: &Replay<'_>) -> std::io::Result<FramesBlob> {
        self.packed.clear();
        // Named fields (maps), so that the document is self-describing like the JSON.
        rmp_serde::encode::write_named(&mut self.packed, replay).map_err(std::io::Error::other)?;
        self.compressed.clear();
        self.compressed
            .reserve(zstd::zstd_safe::compress_bound(self.packed.len()));
        self.zstd
            .compress_to_buffer(&self.packed, &mut self.compressed)?;
        Ok(FramesBlob {
            encoding: ENCODING.into(),
            frame_count: replay.frames.len() as i64,
            event_count: replay.events.len() as i64,
            raw_bytes: self.packed.len() as i64,
            data: self.compressed.clone(),
        })
    }
}

/// The head of a chunked blob.
#[derive(Serialize, Deserialize)]
struct ChunkedHead {
    mission_id: Uuid,
    frame_rate_hz: f64,
}

/// Encodes a replay as its mission runs ([`CHUNKED_ENCODING`]): frames are pushed in
/// chunks and compressed at once, so a simulation holds its compressed recording and
/// one chunk of frames, never all of them.
pub struct ChunkedEncoder<'a> {
    /// Over the [`Encoder`]'s streaming context.
    zstd: zstd::stream::write::Encoder<'a, Vec<u8>>,
    /// Scratch for one value's MessagePack: the [`Encoder`]'s, reused.
    packed: &'a mut Vec<u8>,
    /// MessagePack bytes written so far (the blob's `raw_bytes`).
    raw_bytes: u64,
    frames: u64,
}

impl Encoder {
    /// Start the chunked blob of `mission_id`, recorded at `frame_rate_hz`, to be given its
    /// frames as they are recorded (see [`ChunkedEncoder`]).
    pub fn chunked(
        &mut self,
        mission_id: Uuid,
        frame_rate_hz: f64,
    ) -> std::io::Result<ChunkedEncoder<'_>> {
        let zstd = zstd::stream::write::Encoder::with_context(Vec::new(), &mut self.stream);
        ChunkedEncoder::start(zstd, &mut self.packed, mission_id, frame_rate_hz)
    }
}

impl<'a> ChunkedEncoder<'a> {
    fn start(
        zstd: zstd::stream::write::Encoder<'a, Vec<u8>>,
        packed: &'a mut Vec<u8>,
        mission_id: Uuid,
        frame_rate_hz: f64,
    ) -> std::io::Result<Self> {
        let mut e = Self {
            zstd,
            packed,
            raw_bytes: 0,
            frames: 0,
        };
        e.write(&ChunkedHead {
            mission_id,
            frame_rate_hz,
        })?;
        Ok(e)
    }

    fn write<T: Serialize + ?Sized>(&mut self, value: &T) -> std::io::Result<()> {
        use std::io::Write;
        self.packed.clear();
        rmp_serde::encode::write_named(&mut self.packed, value).map_err(std::io::Error::other)?;
        self.zstd.write_all(self.packed)?;
        self.raw_bytes += self.packed.len() as u64;
        Ok(())
    }

    /// Encode the next frames (nothing for none).
    pub fn push_frames(&mut self, frames: &[Frame]) -> std::io::Result<()> {
        if frames.is_empty() {
            return Ok(());
        }
        self.frames += frames.len() as u64;
        self.write(frames)
    }

    /// End the frames, add the events and close the blob.
    pub fn finish(mut self, events: &[Event]) -> std::io::Result<FramesBlob> {
        self.write(&())?;
        self.write(events)?;
        let data = self.zstd.finish()?;
        Ok(FramesBlob {
            encoding: CHUNKED_ENCODING.into(),
            frame_count: self.frames as i64,
            event_count: events.len() as i64,
            raw_bytes: self.raw_bytes as i64,
            data,
        })
    }
}

/// Which part of a replay to answer: frames (and events) with `from_s ≤ t ≤ to_s`, and of
/// those frames every `every`-th, starting with the first. The default is all of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// Earliest simulated time, s.
    pub from_s: Option<f64>,
    /// Latest simulated time, s.
    pub to_s: Option<f64>,
    /// Keep one frame in this many (≥ 1).
    pub every: usize,
}

impl Default for Window {
    fn default() -> Self {
        Self {
            from_s: None,
            to_s: None,
            every: 1,
        }
    }
}

impl Window {
    fn holds(&self, t: f64) -> bool {
        self.from_s.is_none_or(|f| t >= f) && self.to_s.is_none_or(|to| t <= to)
    }
}

/// Decode a stored blob to the JSON text of the replay document.
pub fn decode(blob: &FramesBlob) -> std::io::Result<Vec<u8>> {
    decode_window(blob, &Window::default())
}

/// Decode the part of a stored blob that `window` selects, as the replay document's JSON
/// (whole, in memory: [`stream_window`] collected; for tests and small replays).
pub fn decode_window(blob: &FramesBlob, window: &Window) -> std::io::Result<Vec<u8>> {
    let mut all = Vec::new();
    stream_window(blob, window, |chunk| {
        all.extend_from_slice(&chunk);
        true
    })?;
    Ok(all)
}

/// About how many bytes of JSON [`stream_window`] hands out at a time.
pub const STREAM_CHUNK_BYTES: usize = 64 * 1024;

/// Decode the part of a stored blob that `window` selects as the replay document's JSON,
/// handing it to `emit` in pieces of about [`STREAM_CHUNK_BYTES`] as it is decoded: the
/// blob is decompressed as a stream and its frames are read, filtered and written one at
/// a time, so memory stays at the compressed blob plus a chunk, whatever the recording's
/// length. The bytes are exactly those of serialising [`Replay`] whole. `emit` returns
/// false to stop (the client went away): then this returns an error of kind
/// `BrokenPipe`.
pub fn stream_window(
    blob: &FramesBlob,
    window: &Window,
    emit: impl FnMut(Vec<u8>) -> bool,
) -> std::io::Result<()> {
    check_encoding(blob)?;
    let mut de = rmp_serde::Deserializer::new(blob_reader(blob)?);
    let mut sink = JsonSink {
        window: *window,
        emit,
        out: Vec::with_capacity(STREAM_CHUNK_BYTES + 4096),
        stopped: false,
        mission_id: None,
        frame_rate_hz: None,
        in_window: 0,
        written: 0,
        whole_grid: None,
    };
    let read = if blob.encoding == CHUNKED_ENCODING {
        sink.read_chunked(&mut de)
    } else {
        serde::de::DeserializeSeed::deserialize(&mut sink, &mut de)
    };
    if sink.stopped {
        return Err(std::io::Error::new(
            std::io::ErrorKind::BrokenPipe,
            "the reader went away",
        ));
    }
    read.map_err(std::io::Error::other)?;
    check_length(blob, de.into_inner())?;
    sink.out.extend_from_slice(b"]}");
    let last = std::mem::take(&mut sink.out);
    (sink.emit)(last);
    Ok(())
}

/// A blob's MessagePack as it is decompressed, counted.
type BlobReader<'a> =
    std::io::BufReader<Counted<zstd::stream::read::Decoder<'a, std::io::BufReader<&'a [u8]>>>>;

/// The blob's MessagePack, decompressed as it is read (and counted, see [`check_length`]).
fn blob_reader(blob: &FramesBlob) -> std::io::Result<BlobReader<'_>> {
    Ok(std::io::BufReader::new(Counted {
        inner: zstd::stream::read::Decoder::new(&blob.data[..])?,
        unpacked: 0,
    }))
}

/// After a document was read: nothing follows it, and it is as long as the blob says.
fn check_length<R: std::io::Read>(
    blob: &FramesBlob,
    mut rest: std::io::BufReader<Counted<R>>,
) -> std::io::Result<()> {
    std::io::copy(&mut rest, &mut std::io::sink())?;
    let unpacked = rest.into_inner().unpacked;
    if i64::try_from(unpacked).ok() != Some(blob.raw_bytes) {
        return Err(std::io::Error::other(format!(
            "frames blob holds {unpacked} bytes, not the {} it records",
            blob.raw_bytes
        )));
    }
    Ok(())
}

/// A reader that counts the bytes read through it.
struct Counted<R> {
    inner: R,
    unpacked: u64,
}

impl<R: std::io::Read> std::io::Read for Counted<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.unpacked += n as u64;
        Ok(n)
    }
}

/// The streaming decoder's state: the stored document is read once, and each kept frame
/// or event is written as JSON into `out`, which goes to `emit` whenever it holds a chunk.
struct JsonSink<F> {
    window: Window,
    emit: F,
    out: Vec<u8>,
    /// `emit` said stop.
    stopped: bool,
    mission_id: Option<Uuid>,
    frame_rate_hz: Option<f64>,
    /// Frames inside the window so far (the stride counts these).
    in_window: usize,
    /// Items written into the current array (a comma before all but the first).
    written: usize,
    /// With a window or a stride: the whole grid as of the latest grid frame read (a large
    /// grid's frames carry only the tiles that changed since the previous grid frame,
    /// which the window may leave out, so a kept frame's grid is written whole).
    whole_grid: Option<sim_core::mission::GridFrame>,
}

impl<F: FnMut(Vec<u8>) -> bool> JsonSink<F> {
    /// Append one value's JSON to the current array; hand out a full chunk.
    fn write<T: Serialize, E: serde::de::Error>(&mut self, value: &T) -> Result<(), E> {
        if self.written > 0 {
            self.out.push(b',');
        }
        self.written += 1;
        serde_json::to_writer(&mut self.out, value).map_err(E::custom)?;
        if self.out.len() >= STREAM_CHUNK_BYTES {
            let chunk =
                std::mem::replace(&mut self.out, Vec::with_capacity(STREAM_CHUNK_BYTES + 4096));
            if !(self.emit)(chunk) {
                self.stopped = true;
                return Err(E::custom("stopped"));
            }
        }
        Ok(())
    }

    /// One stored frame: written if the window and the stride keep it.
    fn frame<E: serde::de::Error>(&mut self, f: &Frame) -> Result<(), E> {
        let filtered = self.window != Window::default();
        if filtered && let Some(g) = &f.grid {
            let w = self
                .whole_grid
                .get_or_insert_with(|| sim_core::mission::GridFrame::unknown_like(g));
            w.apply(g);
        }
        if self.window.holds(f.t) {
            let keep = self.in_window.is_multiple_of(self.window.every.max(1));
            self.in_window += 1;
            if keep {
                if filtered && f.grid.as_ref().is_some_and(|g| g.patch) {
                    let mut whole = f.clone();
                    whole.grid.clone_from(&self.whole_grid);
                    self.write(&whole)?;
                } else {
                    self.write(f)?;
                }
            }
        }
        Ok(())
    }

    /// One stored event: written if the window keeps it.
    fn event<E: serde::de::Error>(&mut self, e: &Event) -> Result<(), E> {
        if self.window.holds(e.t()) {
            self.write(e)?;
        }
        Ok(())
    }

    /// The document's opening, once `mission_id` and `frame_rate_hz` are known.
    fn open<E: serde::de::Error>(&mut self) -> Result<(), E> {
        let (Some(id), Some(rate)) = (self.mission_id, self.frame_rate_hz) else {
            return Err(E::custom("frames before mission_id and frame_rate_hz"));
        };
        self.out.extend_from_slice(b"{\"mission_id\":");
        serde_json::to_writer(&mut self.out, &id).map_err(E::custom)?;
        self.out.extend_from_slice(b",\"frame_rate_hz\":");
        let rate = rate / self.window.every.max(1) as f64;
        serde_json::to_writer(&mut self.out, &rate).map_err(E::custom)?;
        self.out.extend_from_slice(b",\"frames\":[");
        self.written = 0;
        Ok(())
    }

    /// Between the frames and the events.
    fn close_frames(&mut self) {
        self.out.extend_from_slice(b"],\"events\":[");
        self.written = 0;
    }

    /// A [`CHUNKED_ENCODING`] document: its head, frame chunks up to `nil`, its events.
    fn read_chunked<R: std::io::Read>(
        &mut self,
        de: &mut rmp_serde::Deserializer<rmp_serde::decode::ReadReader<R>>,
    ) -> Result<(), rmp_serde::decode::Error> {
        let head = ChunkedHead::deserialize(&mut *de)?;
        self.mission_id = Some(head.mission_id);
        self.frame_rate_hz = Some(head.frame_rate_hz);
        type E = rmp_serde::decode::Error;
        self.open::<E>()?;
        while let Some(chunk) = Option::<Vec<Frame>>::deserialize(&mut *de)? {
            for f in &chunk {
                self.frame::<E>(f)?;
            }
        }
        self.close_frames();
        for e in &Vec::<Event>::deserialize(&mut *de)? {
            self.event::<E>(e)?;
        }
        Ok(())
    }
}

impl<'de, F: FnMut(Vec<u8>) -> bool> serde::de::DeserializeSeed<'de> for &mut JsonSink<F> {
    type Value = ();
    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_map(self)
    }
}

impl<'de, F: FnMut(Vec<u8>) -> bool> serde::de::Visitor<'de> for &mut JsonSink<F> {
    type Value = ();

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a replay document")
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        let mut seen_frames = false;
        while let Some(key) = map.next_key::<String>()? {
            match key.as_str() {
                "mission_id" => self.mission_id = Some(map.next_value()?),
                "frame_rate_hz" => self.frame_rate_hz = Some(map.next_value()?),
                "frames" => {
                    self.open()?;
                    map.next_value_seed(Items {
                        sink: &mut *self,
                        frames: true,
                    })?;
                    self.close_frames();
                    seen_frames = true;
                }
                "events" if seen_frames => map.next_value_seed(Items {
                    sink: &mut *self,
                    frames: false,
                })?,
                other => {
                    return Err(serde::de::Error::custom(format!(
                        "unexpected field '{other}' in a replay document"
                    )));
                }
            }
        }
        if !seen_frames {
            return Err(serde::de::Error::custom("a replay document without frames"));
        }
        Ok(())
    }
}

/// The `frames` or `events` array of a stored document, visited element by element.
struct Items<'s, F> {
    sink: &'s mut JsonSink<F>,
    frames: bool,
}

impl<'de, F: FnMut(Vec<u8>) -> bool> serde::de::DeserializeSeed<'de> for Items<'_, F> {
    type Value = ();
    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de, F: FnMut(Vec<u8>) -> bool> serde::de::Visitor<'de> for Items<'_, F> {
    type Value = ();

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("an array of frames or events")
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        if self.frames {
            while let Some(f) = seq.next_element::<Frame>()? {
                self.sink.frame(&f)?;
            }
        } else {
            while let Some(e) = seq.next_element::<Event>()? {
                self.sink.event(&e)?;
            }
        }
        Ok(())
    }
}

/// Decode a stored blob's frames and events (all of them held: for tests and small
/// recordings; [`for_each_frames`] hands them out a chunk at a time).
pub fn decode_parts(blob: &FramesBlob) -> std::io::Result<(Vec<Frame>, Vec<Event>)> {
    let mut frames = Vec::new();
    let events = for_each_frames(blob, |chunk| {
        frames.extend(chunk);
        Ok(())
    })?;
    Ok((frames, events))
}

/// Decode a stored blob's frames in order, handing them to `each` a chunk at a time as
/// they were recorded (a whole, [`ENCODING`], blob: all at once), then return its
/// events: memory is the compressed blob plus one chunk. An error of `each` stops it.
pub fn for_each_frames(
    blob: &FramesBlob,
    mut each: impl FnMut(Vec<Frame>) -> std::io::Result<()>,
) -> std::io::Result<Vec<Event>> {
    if blob.encoding == CHUNKED_ENCODING {
        let mut de = rmp_serde::Deserializer::new(blob_reader(blob)?);
        ChunkedHead::deserialize(&mut de).map_err(std::io::Error::other)?;
        while let Some(chunk) =
            Option::<Vec<Frame>>::deserialize(&mut de).map_err(std::io::Error::other)?
        {
            each(chunk)?;
        }
        let events = Vec::<Event>::deserialize(&mut de).map_err(std::io::Error::other)?;
        check_length(blob, de.into_inner())?;
        return Ok(events);
    }
    let r = unpack(blob)?;
    each(r.frames)?;
    Ok(r.events)
}

/// An error unless `blob` is of one of the two encodings there are ([`ENCODING`], whole;
/// [`CHUNKED_ENCODING`], written as the mission ran).
pub fn check_encoding(blob: &FramesBlob) -> std::io::Result<()> {
    if blob.encoding != ENCODING && blob.encoding != CHUNKED_ENCODING {
        return Err(std::io::Error::other(format!(
            "unknown frames encoding '{}'",
            blob.encoding
        )));
    }
    Ok(())
}

/// Decompress and parse a whole ([`ENCODING`]) blob.
fn unpack(blob: &FramesBlob) -> std::io::Result<StoredReplay> {
    if blob.encoding != ENCODING {
        return Err(std::io::Error::other(format!(
            "unknown frames encoding '{}'",
            blob.encoding
        )));
    }
    let raw = usize::try_from(blob.raw_bytes).unwrap_or(0);
    let packed = zstd::bulk::decompress(&blob.data, raw)?;
    rmp_serde::from_slice(&packed).map_err(std::io::Error::other)
}

#[cfg(test)]
mod tests {
    use super::*;
    use sim_core::{MissionOptions, Team, UgvFrame};

    fn synthetic(n: usize) -> Vec<Frame> {
        (0..n)
            .map(|i| Frame {
                t: i as f64 * 0.1,
                uav: None,
                ugv: UgvFrame {
                    position: [1.0 + i as f64 * 0.001, 3.32],
                    yaw: 0.0,
                    state: "navigate".into(),
                    target: Some([2.0, 2.0]),
                    detour: None,
                },
                victims: vec![],
                grid: None,
                other_uavs: vec![],
                other_ugvs: vec![],
            })
            .collect()
    }

    #[test]
    fn round_trip_and_compresses() {
        let frames = synthetic(600);
        let id = Uuid::new_v4();
        let blob = encode(&Replay {
            mission_id: id,
            frame_rate_hz: 10.0,
            frames: &frames,
            events: &[],
        })
        .unwrap();
        assert_eq!(blob.encoding, ENCODING);
        assert_eq!(blob.frame_count, 600);
        assert!(
            blob.data.len() * 4 < blob.raw_bytes as usize,
            "{} vs {}",
            blob.data.len(),
            blob.raw_bytes
        );
        let v: serde_json::Value = serde_json::from_slice(&decode(&blob).unwrap()).unwrap();
        assert_eq!(v["frames"].as_array().unwrap().len(), 600);
        assert_eq!(v["mission_id"], id.to_string());
    }

    /// One encoder used for a long replay, then a short one, then the long one again gives
    /// the blobs fresh encoders give: nothing of one replay is left in the next.
    #[test]
    fn a_reused_encoder_gives_what_a_fresh_one_gives() {
        let (long, short) = (synthetic(900), synthetic(7));
        let replay = |frames| Replay {
            mission_id: Uuid::nil(),
            frame_rate_hz: 10.0,
            frames,
            events: &[],
        };
        let mut encoder = Encoder::new().unwrap();
        for frames in [&long[..], &short[..], &long[..]] {
            let reused = encoder.encode(&replay(frames)).unwrap();
            let fresh = encode(&replay(frames)).unwrap();
            assert_eq!(reused.data, fresh.data);
            assert_eq!(reused.raw_bytes, fresh.raw_bytes);
            let v: serde_json::Value = serde_json::from_slice(&decode(&reused).unwrap()).unwrap();
            assert_eq!(v["frames"].as_array().unwrap().len(), frames.len());
        }
    }

    /// Whole missions of both teams (UAV poses, events, occupancy grids): the decoded JSON
    /// is byte for byte what serialising the recording directly gives.
    #[test]
    fn real_missions_decode_to_the_exact_json() {
        let scenario = sim_core::scenario::builtin("scenario-2").unwrap();
        for team in [Team::UAV_UGV, Team::SLAM_UGV] {
            let options = MissionOptions {
                team,
                noise: true,
                time_limit_s: 60.0,
                ..Default::default()
            };
            let mut m = sim_core::Mission::new(&scenario, &options).unwrap();
            while m.step() {}
            let replay = Replay {
                mission_id: Uuid::new_v4(),
                frame_rate_hz: 10.0,
                frames: m.frames(),
                events: m.events(),
            };
            assert!(!replay.events.is_empty(), "{team:?} recorded no events");
            if team == Team::SLAM_UGV {
                assert!(replay.frames.iter().any(|f| f.grid.is_some()));
            }
            let direct = serde_json::to_vec(&replay).unwrap();
            let blob = encode(&replay).unwrap();
            assert!(
                blob.data.len() * 5 < direct.len(),
                "{team:?}: {} B",
                blob.data.len()
            );
            assert_eq!(decode(&blob).unwrap(), direct, "{team:?}");
        }
    }

    /// A long explorer mission on a large floor (16 × 16 m at the study's clutter: a
    /// 320² map; 600 s at 10 Hz) stores and streams a bounded recording: each patch holds
    /// at most PATCH_MAX_TILES tiles and no whole layer (cells, seen floor, frontiers), whole
    /// grids come every `keyframe_every`-th grid frame only, and the MessagePack stored and
    /// the JSON streamed stay within what that allows — under a tenth of what whole
    /// grids with every 10th frame (as before patches) would store.
    #[test]
    fn a_long_explorer_mission_on_a_large_floor_records_boundedly() {
        use sim_core::mission::{PATCH_MAX_TILES, TILE, keyframe_every};
        let side = 16.0;
        let scenario = sim_core::scenario::generate(&sim_core::scenario::GeneratorParams {
            seed: 1,
            rocks: 77,
            victims: 4,
            arena: sim_core::scenario::Arena {
                center: [side / 2.0, side / 2.0],
                size: [side, side],
                ..sim_core::scenario::GeneratorParams::default().arena
            },
        });
        let options = MissionOptions {
            team: Team::EXPLORER_UGV,
            time_limit_s: 600.0,
            ..Default::default()
        };
        let mut m = sim_core::Mission::new(&scenario, &options).unwrap();
        let mut encoder = Encoder::new().unwrap();
        let mut chunked = encoder.chunked(Uuid::nil(), 10.0).unwrap();
        let (mut frames, mut grids, mut keys, mut json, mut cells) = (0u64, 0u64, 0u64, 0u64, 0);
        let mut frontiers = 0u64;
        loop {
            let going = m.step();
            if !going || m.frames().len() >= CHUNK_FRAMES {
                let chunk = m.take_frames();
                for f in &chunk {
                    frames += 1;
                    json += serde_json::to_vec(f).unwrap().len() as u64;
                    let Some(g) = &f.grid else { continue };
                    grids += 1;
                    cells = g.n * g.n;
                    let e = g.explorer.as_ref().expect("the explorer's layers");
                    frontiers += (e.frontiers.len()
                        + g.tiles.iter().map(|t| t.frontiers.len()).sum::<usize>())
                        as u64;
                    if g.patch {
                        assert!(g.cells.is_empty() && e.seen.is_empty() && e.frontiers.is_empty());
                        assert!(g.tiles.len() <= PATCH_MAX_TILES, "{}", g.tiles.len());
                    } else {
                        keys += 1;
                    }
                }
                chunked.push_frames(&chunk).unwrap();
            }
            if !going {
                break;
            }
        }
        let blob = chunked.finish(m.events()).unwrap();
        let sim_s = m.time_s();
        assert!(sim_s > 599.0, "the mission ran its 600 s ({sim_s})");
        assert_eq!(cells, 320 * 320);
        let cells = cells as u64;
        assert!(
            keys <= grids.div_ceil(keyframe_every(cells)),
            "{keys} of {grids}"
        );
        // A frame without its grid ≤ 400 B; a cell ≤ 6 B with its seen flag, a frontier
        // point ≤ 20 B (MessagePack), a grid's estimates and tile headers ≤ 4 kB.
        let tile_cells = (PATCH_MAX_TILES * TILE * TILE) as u64;
        let bound = frames * 400
            + keys * cells * 6
            + (grids - keys) * tile_cells * 6
            + frontiers * 20
            + grids * 4096;
        assert!(
            (blob.raw_bytes as u64) <= bound,
            "{} B stored, bound {bound}",
            blob.raw_bytes
        );
        assert!(
            json <= 3 * bound,
            "{json} B of live JSON, bound {}",
            3 * bound
        );
        let whole_every_tenth = frames.div_ceil(10) * cells * 6;
        assert!(
            10 * bound < whole_every_tenth,
            "{bound} vs {whole_every_tenth}"
        );
    }

    /// A mission encoded in chunks as it runs decodes to the very bytes, frames and
    /// events of the same mission encoded whole (windows and strides too); old whole
    /// blobs and chunked ones are read by the same functions.
    #[test]
    fn chunked_blobs_decode_as_whole_ones_do() {
        let scenario = sim_core::scenario::builtin("scenario-1").unwrap();
        let options = MissionOptions {
            team: Team::SLAM_UGV,
            time_limit_s: 40.0,
            frame_rate_hz: 25.0,
            ..Default::default()
        };
        let id = Uuid::new_v4();
        let mut whole = sim_core::Mission::new(&scenario, &options).unwrap();
        while whole.step() {}
        let whole_blob = encode(&Replay {
            mission_id: id,
            frame_rate_hz: 25.0,
            frames: whole.frames(),
            events: whole.events(),
        })
        .unwrap();
        let mut encoder = Encoder::new().unwrap();
        let run = |encoder: &mut Encoder| {
            let mut m = sim_core::Mission::new(&scenario, &options).unwrap();
            let mut chunked = encoder.chunked(id, 25.0).unwrap();
            while m.step() {
                if m.frames().len() >= 77 {
                    chunked.push_frames(&m.take_frames()).unwrap();
                }
            }
            chunked.push_frames(m.frames()).unwrap();
            chunked.finish(m.events()).unwrap()
        };
        let blob = run(&mut encoder);
        // The encoder's context carries nothing from one mission to the next.
        assert_eq!(run(&mut encoder).data, blob.data);
        assert_eq!(run(&mut Encoder::new().unwrap()).data, blob.data);
        assert_eq!(blob.encoding, CHUNKED_ENCODING);
        assert_eq!(blob.frame_count, whole_blob.frame_count);
        assert_eq!(blob.event_count, whole_blob.event_count);
        assert!(blob.data.len() < whole_blob.raw_bytes as usize / 4);
        assert_eq!(decode(&blob).unwrap(), decode(&whole_blob).unwrap());
        for window in [
            Window {
                from_s: Some(3.0),
                to_s: Some(17.5),
                every: 3,
            },
            Window {
                from_s: Some(39.0),
                to_s: Some(1.0),
                every: 1,
            },
        ] {
            assert_eq!(
                decode_window(&blob, &window).unwrap(),
                decode_window(&whole_blob, &window).unwrap()
            );
        }
        assert_eq!(
            decode_parts(&blob).unwrap(),
            (whole.frames().to_vec(), whole.events().to_vec())
        );
        assert_eq!(decode_events(&blob).unwrap(), whole.events());
        assert_eq!(decode_events(&whole_blob).unwrap(), whole.events());
        // Cut short or mislabelled: errors, not panics.
        let mut cut = blob.clone();
        cut.data.truncate(cut.data.len() / 2);
        assert!(decode(&cut).is_err());
        assert!(decode_parts(&cut).is_err());
        let wrong = FramesBlob {
            raw_bytes: blob.raw_bytes + 1,
            ..blob
        };
        assert!(decode(&wrong).is_err());
    }

    #[test]
    fn unknown_or_damaged_blobs_are_errors_not_panics() {
        let blob = encode(&Replay {
            mission_id: Uuid::nil(),
            frame_rate_hz: 10.0,
            frames: &synthetic(10),
            events: &[],
        })
        .unwrap();
        let other = FramesBlob {
            encoding: "brotli+cbor".into(),
            ..blob.clone()
        };
        assert!(
            decode(&other)
                .unwrap_err()
                .to_string()
                .contains("brotli+cbor")
        );
        let mut cut = blob.clone();
        cut.data.truncate(cut.data.len() / 2);
        assert!(decode(&cut).is_err());
        let wrong_size = FramesBlob {
            raw_bytes: 3,
            ..blob
        };
        assert!(decode(&wrong_size).is_err());
    }
}
