//! What a mission records (docs/model.md §6): its outcome and end points, per-victim summaries,
//! frames for replay and live viewing, and events. CONTRACT: these serde shapes are the
//! JSON the API serves; extend with new fields freely (with `#[serde(default)]` so stored
//! results of the old shape still read), never rename or remove.

use serde::{Deserialize, Serialize};

use super::options::{Detector, MissionOptions, Team};
pub use crate::mapping::{EstimateFrame, ExplorerLayers, GridFrame, GridTile};
pub use crate::radio::RadioStats;
use crate::scenario::ScenarioError;

/// How a mission ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Every victim reached.
    Success,
    /// The controllers finished without reaching every victim.
    Incomplete,
    /// The simulated-time limit ran out.
    Timeout,
    /// Stopped early by the caller.
    Cancelled,
}

/// Per-victim summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VictimSummary {
    /// Scenario id.
    pub id: String,
    /// True position (x, y).
    pub position: [f64; 2],
    /// Who detected it (`uav` or `ugv`), `None` if never.
    pub detected_by: Option<String>,
    /// When it was first detected, s.
    pub detected_at_s: Option<f64>,
    /// Position the detector reported (x, y).
    pub reported_position: Option<[f64; 2]>,
    /// Distance between reported and true position, m.
    pub report_error_m: Option<f64>,
    /// When the UGV first came within 0.25 m after the team had detected it, s (docs/model.md §6.2:
    /// only then does it count as reached).
    pub reached_at_s: Option<f64>,
    /// When the UGV first came within 0.25 m while nobody had detected it yet, s: a
    /// drive-by that counts for nothing.
    #[serde(default)]
    pub passed_undetected_at_s: Option<f64>,
    /// How many detector reports (UAV) or stored SLAM sightings were of this victim (the
    /// SLAM team can store one victim twice: a known weakness of the study's robot).
    #[serde(default)]
    pub sightings: u32,
    /// The ground robot that reached it (`ugv`, `ugv1`, …; teams of several robots only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reached_by: Option<String>,
    /// Arrivals of drone-guided robots at it: each time a robot's controller reached a
    /// target within 0.5 m of it (teams of several robots only; more than one is a
    /// duplicate visit).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub visits: u32,
}

fn is_zero(n: &u32) -> bool {
    *n == 0
}

/// What one robot of a team did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotSummary {
    /// `uav`, `uav1`, … or `ugv`, `ugv1`, … (robot 0 of a kind has the bare name).
    pub robot: String,
    /// Path length, m.
    pub path_m: f64,
    /// UGVs: collision starts with rocks, boxes, walls (teammates are counted in
    /// [`FleetSummary::robot_contacts`]); UAVs: 0.
    pub collisions: u32,
    /// UGVs: victims it reached first (docs/model.md §6.2); UAVs: victims it reported first.
    pub victims: u32,
    /// Seconds it had work: a UAV flying its strip; a drone-guided UGV with a target; a
    /// SLAM UGV before it was done.
    pub busy_s: f64,
    /// Seconds without (waiting, or done), until the mission ended.
    pub idle_s: f64,
    /// A UAV's batteries (absent for UGVs, and with `endurance: "none"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub battery: Option<BatterySummary>,
}

/// What a UAV's batteries did (docs/model.md §3.5).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BatterySummary {
    /// Battery swaps on the pad.
    pub swaps: u32,
    /// Batteries used: the swaps plus the first.
    pub batteries: u32,
    /// Time on the pad for the swaps, s.
    pub pad_s: f64,
    /// The lowest state of charge in flight, 0–1 (at least the reserve when every flight
    /// home went as planned).
    pub min_soc: f64,
    /// State of charge at the end, 0–1.
    pub soc: f64,
}

/// What a team did as a team (every team records it; a team of one robot of each kind
/// has no duplicates and no claims).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct FleetSummary {
    /// The UAVs, then the UGVs, in id order.
    pub robots: Vec<RobotSummary>,
    /// Robot-seconds spent: robots × the time the mission took (to full rescue when it
    /// succeeded, else until it stopped), a cost figure beside the time.
    pub robot_seconds: f64,
    /// Arrivals of a drone-guided UGV at a victim another UGV had already arrived at (a
    /// lost claim or `DONE` message sends two robots to one victim).
    pub duplicate_visits: u32,
    /// Collision starts between two UGVs.
    pub robot_contacts: u32,
    /// The ground robots' own messages (claims, `DONE`, `FREE`, `SEEN`: see
    /// `claims.rs`), a copy per receiver: `sent` copies, and what became of them.
    pub peer_radio: RadioStats,
}

/// Everything a finished mission records (docs/model.md §6.3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MissionResult {
    /// How it ended.
    pub outcome: Outcome,
    /// Time at which every victim was reached; `None` unless `outcome == success`.
    pub mission_time_s: Option<f64>,
    /// UAV: coverage path finished; SLAM: initial scan finished.
    pub search_time_s: Option<f64>,
    /// mission − search.
    pub rescue_time_s: Option<f64>,
    /// The study's own end point (docs/model.md §6.2): when the UGV's controller believed its work
    /// was finished — `uav_ugv`: its arrival at the last coordinate it received (known once
    /// the search is over and nothing is in flight); `slam_ugv`: the end of its last
    /// revisit. `None` when that never happened within the time limit (or nothing was
    /// ever received). The mission runs on past success until it is known.
    #[serde(default)]
    pub controller_done_s: Option<f64>,
    /// Simulated time at the end.
    pub sim_time_s: f64,
    /// Wall-clock time of the run, s: filled in by the caller (sim-core has no clock);
    /// the only field that differs between identical runs.
    pub wall_time_s: f64,
    /// sim_time_s / wall_time_s, filled in by the caller.
    pub real_time_factor: f64,
    /// Physics steps taken.
    pub steps: u64,
    /// Per victim.
    pub victims: Vec<VictimSummary>,
    /// UAV path length, m (0 for `slam_ugv`).
    pub uav_path_m: f64,
    /// UGV path length, m.
    pub ugv_path_m: f64,
    /// Number of UGV collision starts with rocks, boxes or walls.
    pub ugv_collisions: u32,
    /// Detections attributed to no victim (a SLAM sighting whose window showed no
    /// victim's pixels): false positives.
    #[serde(default)]
    pub false_detections: u32,
    /// Radio counters (UAV reports; with several UGVs a copy per receiving UGV).
    pub radio: RadioStats,
    /// Per robot and per team (absent in results stored before teams of several robots).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fleet: Option<FleetSummary>,
    /// Scenario name.
    pub scenario: String,
    /// Team.
    pub team: Team,
    /// Detector.
    pub detector: Detector,
    /// Seed.
    pub seed: u64,
    /// sim-core version.
    pub version: String,
    /// [`crate::Scenario::content_hash`] of the scenario it ran on (empty in results
    /// stored before it was recorded).
    #[serde(default)]
    pub scenario_hash: String,
    /// All options, for exact replay.
    pub options: MissionOptions,
}

impl MissionResult {
    /// Record the wall-clock time of the run (measured by the caller).
    pub fn set_wall_time(&mut self, wall_time_s: f64) {
        self.wall_time_s = wall_time_s;
        self.real_time_factor = if wall_time_s > 0.0 {
            self.sim_time_s / wall_time_s
        } else {
            f64::INFINITY
        };
    }
}

/// UAV state in a frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UavFrame {
    /// Position (x, y, z).
    pub position: [f64; 3],
    /// Roll, pitch, yaw, rad.
    pub rpy: [f64; 3],
    /// Index of the current target waypoint.
    pub waypoint: usize,
    /// Controller state name (e.g. `flying`, `hovering`).
    pub state: String,
    /// Camera footprint on the ground: half-extents (x, y) in the body-yawed frame, m.
    pub footprint_half: [f64; 2],
    /// State of charge of its battery, 0–1 (absent with `endurance: "none"`, and in
    /// frames recorded before batteries were modelled). Its phase is `state`:
    /// `returning`, `landing`, `swapping`, `taking_off`, `resuming`, `landed`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub battery: Option<f64>,
}

/// UGV state in a frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UgvFrame {
    /// Position (x, y).
    pub position: [f64; 2],
    /// Heading, rad.
    pub yaw: f64,
    /// Controller state name (e.g. `idle`, `navigate`, `avoid_obstacle`).
    pub state: String,
    /// Current goal, if any.
    pub target: Option<[f64; 2]>,
    /// Current detour point, if any.
    pub detour: Option<[f64; 2]>,
}

/// Victim state in a frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VictimFrame {
    /// Scenario id.
    pub id: String,
    /// Reported by the UAV (shirt turned red).
    pub tagged: bool,
    /// Reached by the UGV.
    pub reached: bool,
}

/// One recorded frame at the mission's frame rate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// Simulated time, s.
    pub t: f64,
    /// UAV, absent for `slam_ugv`.
    pub uav: Option<UavFrame>,
    /// UGV.
    pub ugv: UgvFrame,
    /// Victims, in scenario order.
    pub victims: Vec<VictimFrame>,
    /// Occupancy grid (SLAM and explorer teams, every 10th frame; a large grid as the
    /// tiles that changed between key frames, [`GridFrame::patch`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grid: Option<GridFrame>,
    /// UAVs 1, 2, … of a team of several (UAV 0 is `uav`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub other_uavs: Vec<UavFrame>,
    /// UGVs 1, 2, … of a team of several (UGV 0 is `ugv`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub other_ugvs: Vec<UgvFrame>,
}

/// Something that happened during a mission.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Event {
    /// A detector reported a victim.
    VictimDetected {
        /// Time, s.
        t: f64,
        /// `uav` or `ugv`.
        by: String,
        /// The scenario victim the camera actually saw (renderer ground truth, never given
        /// to a controller); `None`: a false positive.
        victim_id: Option<String>,
        /// Reported position.
        position: [f64; 2],
    },
    /// A radio message was emitted.
    MessageSent {
        /// Time, s.
        t: f64,
        /// The text, without the trailing NUL.
        text: String,
        /// The sender (teams of several robots only).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        robot: Option<String>,
    },
    /// A radio message was received and accepted.
    MessageReceived {
        /// Time, s.
        t: f64,
        /// The text.
        text: String,
        /// The receiver (teams of several robots only).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        robot: Option<String>,
    },
    /// A radio message was received but rejected, or lost.
    MessageRejected {
        /// Time, s.
        t: f64,
        /// The text (lossy UTF-8).
        text: String,
        /// The receiver (teams of several robots only).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        robot: Option<String>,
    },
    /// The UGV came within 0.25 m of a victim the team had detected.
    VictimReached {
        /// Time, s.
        t: f64,
        /// Scenario id.
        victim_id: String,
        /// The ground robot (teams of several robots only).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        robot: Option<String>,
    },
    /// The UGV came within 0.25 m of a victim nobody had detected yet (counts for nothing).
    VictimPassedUndetected {
        /// Time, s.
        t: f64,
        /// Scenario id.
        victim_id: String,
    },
    /// A ground robot gave up a target it could not reach (`ugv_planner: grid_astar`).
    TargetAbandoned {
        /// Time, s.
        t: f64,
        /// The target, m.
        target: [f64; 2],
        /// Why (e.g. `no path`, `effort`).
        reason: String,
    },
    /// A controller changed phase or state.
    PhaseChanged {
        /// Time, s.
        t: f64,
        /// `uav` or `ugv`.
        agent: String,
        /// New phase / state name.
        phase: String,
    },
    /// The UGV started touching an obstacle or wall.
    Collision {
        /// Time, s.
        t: f64,
        /// The ground robot (teams of several robots only).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        robot: Option<String>,
    },
    /// A UAV's battery left above its reserve fell to its time home: it breaks off its
    /// path for its take-off point.
    BatteryLowReturn {
        /// Time, s.
        t: f64,
        /// State of charge, 0–1.
        battery: f64,
        /// Where it broke off (its GPS position), m.
        position: [f64; 3],
        /// The UAV (teams of several robots only).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        robot: Option<String>,
    },
    /// A UAV landed on its take-off point with its motors off, for a battery swap.
    LandedForSwap {
        /// Time, s.
        t: f64,
        /// State of charge on landing, 0–1.
        battery: f64,
        /// The UAV (teams of several robots only).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        robot: Option<String>,
    },
    /// A UAV's battery swap is done: it takes off again to resume its path.
    SwapDone {
        /// Time, s.
        t: f64,
        /// Its swaps so far.
        swaps: u32,
        /// The UAV (teams of several robots only).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        robot: Option<String>,
    },
    /// A drone-guided UGV arrived at a victim another had already arrived at.
    DuplicateVisit {
        /// Time, s.
        t: f64,
        /// Scenario id.
        victim_id: String,
        /// The robot that came second (or later).
        robot: String,
    },
}

/// Why a mission could not be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MissionError {
    /// The scenario failed validation.
    #[error("invalid scenario: {0}")]
    Scenario(#[from] ScenarioError),
    /// An option is out of range; the first field names it (e.g. `time_limit_s`).
    #[error("{0}: {1}")]
    Option(String, String),
}

impl Event {
    /// Simulated time of the event, s.
    pub fn t(&self) -> f64 {
        match self {
            Event::VictimDetected { t, .. }
            | Event::MessageSent { t, .. }
            | Event::MessageReceived { t, .. }
            | Event::MessageRejected { t, .. }
            | Event::VictimReached { t, .. }
            | Event::VictimPassedUndetected { t, .. }
            | Event::TargetAbandoned { t, .. }
            | Event::PhaseChanged { t, .. }
            | Event::DuplicateVisit { t, .. }
            | Event::BatteryLowReturn { t, .. }
            | Event::LandedForSwap { t, .. }
            | Event::SwapDone { t, .. }
            | Event::Collision { t, .. } => *t,
        }
    }
}
