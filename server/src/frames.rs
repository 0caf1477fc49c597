//! Compact storage of a mission's recorded frames and events: one JSON document,
//! gzip-compressed, in one BLOB per mission (`mission_frames`).
//!
//! The stored document is exactly the body of `GET /api/missions/{id}/frames`, so a client
//! that accepts gzip gets the stored bytes as they are (`Content-Encoding: gzip`), with no
//! decompression or re-serialisation on the server. Frames at 10 Hz compress well (poses
//! change little between frames; names and victim lists repeat): see the README for the
//! measured bytes per mission.

use std::io::{Read, Write};

use flate2::Compression;
use flate2::read::GzDecoder;
use flate2::write::GzEncoder;
use serde::Serialize;
use sim_core::{Event, Frame};
use uuid::Uuid;

use crate::store::FramesBlob;

/// The `encoding` of blobs written by [`encode`].
pub const ENCODING: &str = "gzip+json";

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

/// Serialise and compress a replay.
pub fn encode(replay: &Replay<'_>) -> std::io::Result<FramesBlob> {
    let json = serde_json::to_vec(replay)?;
    // Level 1: several times faster than the default level 6 on these repetitive
    // documents for a modestly larger blob; encoding runs on the worker after every
    // mission, so its time is throughput lost (see the README's measurements).
    let mut gz = GzEncoder::new(Vec::with_capacity(json.len() / 8 + 64), Compression::fast());
    gz.write_all(&json)?;
    let data = gz.finish()?;
    Ok(FramesBlob {
        encoding: ENCODING.into(),
        frame_count: replay.frames.len() as i64,
        event_count: replay.events.len() as i64,
        raw_bytes: json.len() as i64,
        data,
    })
}

/// Decompress a stored blob back to its JSON text.
pub fn decode(blob: &FramesBlob) -> std::io::Result<Vec<u8>> {
    if blob.encoding != ENCODING {
        return Err(std::io::Error::other(format!(
            "unknown frames encoding '{}'",
            blob.encoding
        )));
    }
    let mut out = Vec::with_capacity(blob.raw_bytes.max(0) as usize);
    GzDecoder::new(&blob.data[..]).read_to_end(&mut out)?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use sim_core::UgvFrame;

    #[test]
    fn round_trip_and_compresses() {
        let frames: Vec<Frame> = (0..600)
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
            })
            .collect();
        let id = Uuid::new_v4();
        let blob = encode(&Replay {
            mission_id: id,
            frame_rate_hz: 10.0,
            frames: &frames,
            events: &[],
        })
        .unwrap();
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
}
