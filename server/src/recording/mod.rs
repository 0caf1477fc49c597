//! Standard recordings robotics tools open: every mission as an MCAP file for Foxglove and
//! Lichtblick, and running missions live over the Foxglove WebSocket protocol. See
//! `docs/recordings.md` for how to open them and the channel list.
//!
//! # Layout
//! - [`schemas`]: the JSON Schemas of the Foxglove well-known types we write.
//! - [`channels`]: the topics and the [`channels::Translator`] from frames and events to
//!   their messages, shared by the file and the live stream.
//! - [`export`]: the MCAP writer (zstd chunks, indexes, summary, metadata records).
//! - [`stored`]: a finished mission's recording read back from the store.
//! - [`files`]: the written files, cached next to the database and served with ranges.
//! - [`http`]: `GET /api/missions/{id}/recording.mcap`.
//! - [`live`]: the Foxglove WebSocket server of `--foxglove-port`.

pub mod channels;
pub mod export;
pub mod files;
pub mod http;
pub mod live;
pub mod schemas;
pub mod stored;

pub use export::{MissionRecording, mcap_bytes, write_mcap};
