//! The channels of a recording and the translation of a mission's frames and events into
//! their messages (JSON, Foxglove well-known schemas): one [`Translator`] serves both the
//! MCAP export and the live Foxglove WebSocket, so the two carry the same messages.
//!
//! # Channels
//! | topic | schema | when |
//! |---|---|---|
//! | `/tf` | `foxglove.FrameTransforms` | every frame's `world → ugv`, `world → uav`, and `world → map`, and for a team of several `world → uav1`, `world → ugv1`, …; live: one message per frame; file: one per [`TF_WINDOW_S`] |
//! | `/scene` | `foxglove.SceneUpdate` | first frame, then whenever the victims' states or the estimates change |
//! | `/ugv/target` | `foxglove.SceneUpdate` | the UGV's current target and detour point: first frame, then whenever either changes |
//! | `/uav/path`, `/ugv/path` | `foxglove.PosesInFrame` | every [`PATH_PERIOD_S`] of simulated time while moving (a path over 2,000 poses at most every [`path_period_s`]), and at the last frame |
//! | `/slam/grid` | `foxglove.Grid` | live: every frame that carries the occupancy grid (`slam_ugv`); file: a grid that changed, at most every [`GRID_PERIOD_S`]; a large grid, live and in a file, at most every [`grid_period_s`] (a file ends with its last grid) |
//! | `/explorer/seen` | `foxglove.Grid` | an explorer's seen layer (field `seen`: 1 seen, 0 not), on the frames carrying its grid; file: when it changed, at most every [`GRID_PERIOD_S`] |
//! | `/explorer/frontiers` | `foxglove.SceneUpdate` | its frontier cells as cubes, as `/explorer/seen` |
//! | `/explorer/estimates` | `foxglove.SceneUpdate` | its fused victim estimates (a 2σ disc and the sightings), as `/explorer/seen` |
//! | `/events` | `foxglove.Log` | every event |
//! | `/state` | `sar.MissionState` | live: every frame; file: every [`STATE_PERIOD_S`] |
//!
//! # Choices
//! - `/tf` carries `foxglove.FrameTransforms` (the list type) rather than one
//!   `foxglove.FrameTransform` per message: after a seek a player restores each topic from
//!   its latest message only (Lichtblick preloads transforms only when asked), so every
//!   message must hold every frame.
//! - A file's `/tf` message holds a whole window of frames, each transform with its own
//!   timestamp, logged at the window's first frame: players keep transforms by their
//!   timestamps and interpolate between them, so motion stays smooth at the frame rate
//!   while the file has a tenth of the messages. Each message costs an uncompressed
//!   16-byte index entry plus its header, which at the usual frame rates outweighed the
//!   stored blob of the whole mission (figures in docs/recordings.md). `/state` feeds plots, for
//!   which 1 Hz is plenty over minutes-long missions.
//! - Every `/scene` message is a whole scene (it deletes all entities, then sets them), for
//!   the same reason as `/tf`: after a seek the latest one alone draws everything. Scenes
//!   change a few dozen times per mission, and zstd stores the repeated static part almost
//!   free. The UGV's target and detour change far more often (every leg of a sweep), so
//!   they are a small scene of their own, `/ugv/target`: the whole `/scene` was rewritten
//!   for each of them, and those rewrites were most of a SLAM mission's file.
//! - Paths keep a pose each [`PATH_STEP_M`] travelled or [`PATH_TURN_RAD`] turned, plus the
//!   current pose: a `PosesInFrame` is the whole path so far, so its size grows with the
//!   mission and its rate is kept low.
//! - A grid is a whole `foxglove.Grid` each time (the players keep the latest message of
//!   a topic, not a history of patches), so a large one goes at most every
//!   [`grid_period_s`]: its cells over [`LARGE_GRID_CELLS_PER_S`] (a 64 × 64 m explorer's
//!   1,280² map every 50 s), bounding the file's and a live client's grid bytes per
//!   simulated second whatever the site's area.
//! - Coordinates are rounded to 0.1 mm and quaternion components to 1e-5 (0.001°): the players draw
//!   them in f32, and shorter numbers are less to write and to compress.
//!
//! # Layout
//! - this file: the topics, the two modes (file, live) and the [`Outbox`] of messages.
//! - `messages`: the message shapes of the Foxglove well-known types, and their colours.
//! - `translator`: the [`Translator`], from frames and events to messages on each topic.
//! - `scene`: the static world (floor, rocks, obstacles) and scene updates.
//! - `events`: how each event reads in `/events`.

mod events;
mod messages;
mod scene;
mod translator;

pub use translator::{Translator, grid_period_s, path_period_s};

use std::ops::Range;

use serde::Serialize;
use sim_core::{Event, Team};

use super::schemas::SchemaKind;

/// Seconds of simulated time between two path messages.
pub const PATH_PERIOD_S: f64 = 10.0;
/// Poses of whole path messages per simulated second a long path is written at, at most
/// (file and live): see [`path_period_s`].
pub const PATH_POSES_PER_S: f64 = 200.0;
/// Distance travelled that adds a pose to a path, m.
pub const PATH_STEP_M: f64 = 0.2;
/// Heading change that adds a pose to a path, rad.
pub const PATH_TURN_RAD: f64 = 0.35;

/// Simulated seconds of robot transforms one `/tf` message of a file holds.
pub const TF_WINDOW_S: f64 = 1.0;
/// Fewest simulated seconds between two `/slam/grid` messages of a file.
pub const GRID_PERIOD_S: f64 = 2.0;
/// Cells of whole `foxglove.Grid` messages per simulated second a large grid is written
/// at, at most (file and live): see [`grid_period_s`].
pub const LARGE_GRID_CELLS_PER_S: f64 = 32_768.0;
/// Simulated seconds between two `/state` messages of a file.
pub const STATE_PERIOD_S: f64 = 1.0;

/// Whom the messages are for: a file keeps itself small, a live client gets every frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// An MCAP file: `/tf` batches the transforms of [`TF_WINDOW_S`] per message (each
    /// with its own timestamp, logged at the window's first frame), `/state` every
    /// [`STATE_PERIOD_S`].
    Recording,
    /// The live stream: one `/tf` and one `/state` message per frame, as it happens.
    Live,
}

/// A channel of the recording.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Topic {
    /// `/tf`.
    Tf,
    /// `/scene`.
    Scene,
    /// `/uav/path`.
    UavPath,
    /// `/ugv/path`.
    UgvPath,
    /// `/ugv/target`.
    UgvTarget,
    /// `/slam/grid`.
    Grid,
    /// `/explorer/seen`: an explorer's seen layer.
    ExplorerSeen,
    /// `/explorer/frontiers`: an explorer's frontier cells.
    ExplorerFrontiers,
    /// `/explorer/estimates`: an explorer's fused victim estimates.
    ExplorerEstimates,
    /// `/events`.
    Events,
    /// `/state`.
    State,
}

impl Topic {
    /// The topic name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Tf => "/tf",
            Self::Scene => "/scene",
            Self::UavPath => "/uav/path",
            Self::UgvPath => "/ugv/path",
            Self::UgvTarget => "/ugv/target",
            Self::Grid => "/slam/grid",
            Self::ExplorerSeen => "/explorer/seen",
            Self::ExplorerFrontiers => "/explorer/frontiers",
            Self::ExplorerEstimates => "/explorer/estimates",
            Self::Events => "/events",
            Self::State => "/state",
        }
    }

    /// Its message type.
    pub fn schema(self) -> SchemaKind {
        match self {
            Self::Tf => SchemaKind::FrameTransforms,
            Self::Scene | Self::UgvTarget | Self::ExplorerFrontiers | Self::ExplorerEstimates => {
                SchemaKind::SceneUpdate
            }
            Self::UavPath | Self::UgvPath => SchemaKind::PosesInFrame,
            Self::Grid | Self::ExplorerSeen => SchemaKind::Grid,
            Self::Events => SchemaKind::Log,
            Self::State => SchemaKind::MissionState,
        }
    }

    /// The channels a mission of `team` records (no UAV path without a UAV, no grid
    /// without a map, the seen layer, frontiers and estimates for explorers only).
    pub fn for_team(team: Team) -> &'static [Topic] {
        // The explorer's grid goes out on the SLAM grid's channel, the rest of its belief
        // on channels of its own; with drones, the UAV's path last.
        const EXPLORER: &[Topic] = &[
            Topic::Tf,
            Topic::Scene,
            Topic::UgvPath,
            Topic::UgvTarget,
            Topic::Grid,
            Topic::ExplorerSeen,
            Topic::ExplorerFrontiers,
            Topic::ExplorerEstimates,
            Topic::Events,
            Topic::State,
            Topic::UavPath,
        ];
        match team.ugv_controller {
            sim_core::UgvController::DroneGuided => &[
                Self::Tf,
                Self::Scene,
                Self::UavPath,
                Self::UgvPath,
                Self::UgvTarget,
                Self::Events,
                Self::State,
            ],
            sim_core::UgvController::Slam => &[
                Self::Tf,
                Self::Scene,
                Self::UgvPath,
                Self::UgvTarget,
                Self::Grid,
                Self::Events,
                Self::State,
            ],
            sim_core::UgvController::Explorer if team.has_uavs() => EXPLORER,
            sim_core::UgvController::Explorer => &EXPLORER[..EXPLORER.len() - 1],
        }
    }
}

/// Nanoseconds since the Unix epoch of simulated time `t` of a mission started at
/// `start_ns` (the players' timeline is wall-clock time).
pub fn log_time_ns(start_ns: u64, t: f64) -> u64 {
    start_ns.saturating_add((t.max(0.0) * 1e9).round() as u64)
}

/// Simulated time of an event, s.
pub fn event_time(e: &Event) -> f64 {
    e.t()
}

/// Messages produced by one call of the [`Translator`]: their bytes in one buffer.
#[derive(Debug, Default)]
pub struct Outbox {
    data: Vec<u8>,
    messages: Vec<(Topic, u64, Range<usize>)>,
}

impl Outbox {
    /// Forget the messages (the buffers are kept for the next call).
    pub fn clear(&mut self) {
        self.data.clear();
        self.messages.clear();
    }

    /// The messages, in the order produced (time order): topic, log time (ns), JSON.
    pub fn iter(&self) -> impl Iterator<Item = (Topic, u64, &[u8])> {
        self.messages
            .iter()
            .map(|(topic, t, r)| (*topic, *t, &self.data[r.clone()]))
    }

    /// Order the messages by log time (stable: equal times keep their order).
    pub fn sort_by_time(&mut self) {
        self.messages.sort_by_key(|(_, t, _)| *t);
    }

    /// Messages held.
    pub fn len(&self) -> usize {
        self.messages.len()
    }

    /// No message held.
    pub fn is_empty(&self) -> bool {
        self.messages.is_empty()
    }

    fn push(&mut self, topic: Topic, log_time: u64, body: impl Serialize) {
        let start = self.data.len();
        // Our own plain structs: serialising into a Vec cannot fail.
        serde_json::to_writer(&mut self.data, &body).expect("serialising a message");
        self.messages
            .push((topic, log_time, start..self.data.len()));
    }

    fn push_raw(&mut self, topic: Topic, log_time: u64, write: impl FnOnce(&mut Vec<u8>)) {
        let start = self.data.len();
        write(&mut self.data);
        self.messages
            .push((topic, log_time, start..self.data.len()));
    }
}

#[cfg(test)]
mod tests {
    use super::Topic;
    use sim_core::Team;

    /// Each team records the channels of its robots: the UAV's path with drones (either
    /// kind), the explorer's belief with explorers (with drones or without), and the
    /// explorer team alone keeps its channels in their order.
    #[test]
    fn each_team_records_its_robots_channels() {
        let has = |t: Team, topic: Topic| Topic::for_team(t).contains(&topic);
        for t in [Team::UAV_UGV, Team::UAV_EXPLORER_UGV] {
            assert!(has(t, Topic::UavPath), "{t}");
        }
        for t in [Team::EXPLORER_UGV, Team::UAV_EXPLORER_UGV] {
            assert!(has(t, Topic::ExplorerSeen) && has(t, Topic::Grid), "{t}");
        }
        assert!(!has(Team::EXPLORER_UGV, Topic::UavPath));
        assert!(!has(Team::UAV_UGV, Topic::ExplorerSeen));
        assert_eq!(
            Topic::for_team(Team::EXPLORER_UGV),
            &Topic::for_team(Team::UAV_EXPLORER_UGV)[..10]
        );
    }
}
