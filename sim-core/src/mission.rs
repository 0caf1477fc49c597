//! Missions (SPEC §1, §7): options, the step-wise runner, and what a mission records.
//!
//! CONTRACT shared with `server/` and the dashboard: the serde shapes of
//! [`MissionOptions`], [`MissionResult`], [`Frame`] and [`Event`] are the JSON the API
//! serves. Extend with new fields freely; do not rename or remove.

use serde::{Deserialize, Serialize};

use crate::scenario::{Scenario, ScenarioError};

/// Which team runs the mission.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Team {
    /// Quadrotor search + drone-guided ground robot.
    UavUgv,
    /// Ground robot alone with occupancy-grid SLAM sweep and revisit.
    SlamUgv,
}

/// UAV victim detector (SPEC §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Detector {
    /// Every pixel, connected blobs, centroid projected to the ground (default).
    #[default]
    Frame,
    /// The study's description: only the centre pixel.
    CenterPixel,
    /// The reference code's oracle: true positions of all unreported victims on any hit.
    Supervisor,
}

/// When the drone-guided UGV sets off (SPEC §5.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum UgvStart {
    /// As soon as the first coordinate arrives (default).
    #[default]
    OnReport,
    /// Only after the UAV has finished its coverage path (the study's protocol).
    AfterSearch,
}

macro_rules! snake_enum {
    ($t:ty { $($v:ident => $s:literal),+ $(,)? }) => {
        impl $t {
            /// Every value, in declaration order.
            pub const ALL: &'static [$t] = &[$(<$t>::$v),+];
            /// The snake_case name used in the API and CLI.
            pub fn as_str(self) -> &'static str {
                match self { $(<$t>::$v => $s),+ }
            }
        }
        impl std::fmt::Display for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.as_str())
            }
        }
        impl std::str::FromStr for $t {
            type Err = String;
            fn from_str(s: &str) -> Result<Self, String> {
                match s {
                    $($s => Ok(<$t>::$v),)+
                    _ => Err(format!(
                        "unknown value '{s}', expected one of: {}",
                        [$($s),+].join(", ")
                    )),
                }
            }
        }
    };
}
snake_enum!(Team { UavUgv => "uav_ugv", SlamUgv => "slam_ugv" });
snake_enum!(Detector { Frame => "frame", CenterPixel => "center_pixel", Supervisor => "supervisor" });
snake_enum!(UgvStart { OnReport => "on_report", AfterSearch => "after_search" });

/// Radio link model (SPEC §4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RadioOptions {
    /// Maximum range, m; `None` = unlimited.
    pub range_m: Option<f64>,
    /// Delivery latency in physics steps (default 1).
    pub latency_steps: u32,
    /// Probability in [0, 1] that a message is lost.
    pub loss: f64,
}

impl Default for RadioOptions {
    fn default() -> Self {
        Self {
            range_m: None,
            latency_steps: 1,
            loss: 0.0,
        }
    }
}

/// Everything that selects a run besides the scenario. Same scenario + options → same result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MissionOptions {
    /// Which team.
    pub team: Team,
    /// UAV detector.
    pub detector: Detector,
    /// When the drone-guided UGV leaves.
    pub ugv_start: UgvStart,
    /// Seed of every random choice and noise source.
    pub seed: u64,
    /// Seeded sensor noise (GPS, IMU, gyro, IR, compass) on.
    pub noise: bool,
    /// Simulated-time limit, s (default 600).
    pub time_limit_s: f64,
    /// Rate of recorded frames, Hz (default 10).
    pub frame_rate_hz: f64,
    /// Radio link model.
    pub radio: RadioOptions,
}

impl Default for MissionOptions {
    fn default() -> Self {
        Self {
            team: Team::UavUgv,
            detector: Detector::Frame,
            ugv_start: UgvStart::OnReport,
            seed: 0,
            noise: false,
            time_limit_s: 600.0,
            frame_rate_hz: 10.0,
            radio: RadioOptions::default(),
        }
    }
}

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
    /// When the UGV first came within 0.25 m, s.
    pub reached_at_s: Option<f64>,
}

/// Radio counters.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RadioStats {
    /// Messages emitted.
    pub sent: u32,
    /// Messages received and parsed.
    pub received: u32,
    /// Messages received but rejected by the parser.
    pub rejected: u32,
    /// Messages lost (range or loss model).
    pub dropped: u32,
}

/// Everything a finished mission records (SPEC §7).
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
    /// Radio counters.
    pub radio: RadioStats,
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

/// Occupancy grid snapshot (`slam_ugv`), row-major by i then j... see `cells`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GridFrame {
    /// Cells per side.
    pub n: usize,
    /// Grid bounds: x_min, x_max, y_min, y_max.
    pub bounds: [f64; 4],
    /// `cells[i * n + j]`, i along x, j along y; −1 unknown, 0 free … 1 occupied.
    pub cells: Vec<f32>,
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
    /// Occupancy grid (`slam_ugv` only, every 10th frame).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grid: Option<GridFrame>,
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
        /// Matched scenario victim (nearest true victim), if any.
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
    },
    /// A radio message was received and accepted.
    MessageReceived {
        /// Time, s.
        t: f64,
        /// The text.
        text: String,
    },
    /// A radio message was received but rejected, or lost.
    MessageRejected {
        /// Time, s.
        t: f64,
        /// The text (lossy UTF-8).
        text: String,
    },
    /// The UGV came within 0.25 m of a victim.
    VictimReached {
        /// Time, s.
        t: f64,
        /// Scenario id.
        victim_id: String,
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

/// A mission in progress, advanced step by step; the caller observes it between steps.
///
/// PLACEHOLDER implementation until the sim-core work lands: it only advances time.
pub struct Mission {
    scenario_name: String,
    options: MissionOptions,
    steps: u64,
    victims: Vec<String>,
    frames: Vec<Frame>,
    events: Vec<Event>,
    finished: Option<Outcome>,
}

/// Which part of a step just ended, for [`Mission::step_profiled`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepPart {
    /// Our sensors, cameras, detection, radio and controllers.
    Ours,
    /// rapier's own `PhysicsPipeline::step`.
    Physics,
}

/// Receives a lap mark after each part of a profiled step.
pub trait StepClock {
    /// The part that just ended.
    fn lap(&mut self, part: StepPart);
}

/// Physics step, s (SPEC §2).
pub const STEP_S: f64 = 0.008;

impl Mission {
    /// Set up a mission; validates the scenario and options.
    pub fn new(scenario: &Scenario, options: &MissionOptions) -> Result<Self, MissionError> {
        if !(options.time_limit_s.is_finite() && options.time_limit_s > 0.0) {
            return Err(MissionError::Option(
                "time_limit_s".into(),
                "must be > 0".into(),
            ));
        }
        Ok(Self {
            scenario_name: scenario.name.clone(),
            options: options.clone(),
            steps: 0,
            victims: scenario.victims.iter().map(|v| v.id.clone()).collect(),
            frames: Vec::new(),
            events: Vec::new(),
            finished: None,
        })
    }

    /// Simulated time, s.
    pub fn time_s(&self) -> f64 {
        self.steps as f64 * STEP_S
    }

    /// `Some(outcome)` once the mission has ended.
    pub fn outcome(&self) -> Option<Outcome> {
        self.finished
    }

    /// Advance one physics step. Returns `true` while the mission goes on.
    pub fn step(&mut self) -> bool {
        if self.finished.is_some() {
            return false;
        }
        self.steps += 1;
        let every = (1.0 / (self.options.frame_rate_hz * STEP_S))
            .round()
            .max(1.0) as u64;
        if self.steps.is_multiple_of(every) {
            self.frames.push(self.frame());
        }
        if self.time_s() >= self.options.time_limit_s {
            self.finished = Some(Outcome::Timeout);
        }
        self.finished.is_none()
    }

    /// Advance one step like [`Mission::step`], calling `clock.lap(part)` after each part
    /// of the step so a caller with a clock (the CLI's `bench`) can attribute time to
    /// rapier's own `step` versus our sensors, cameras and controllers. sim-core itself
    /// reads no clock.
    pub fn step_profiled(&mut self, clock: &mut impl StepClock) -> bool {
        clock.lap(StepPart::Ours);
        let going = self.step();
        clock.lap(StepPart::Physics);
        going
    }

    /// Stop early (the result's outcome becomes `cancelled`).
    pub fn cancel(&mut self) {
        self.finished.get_or_insert(Outcome::Cancelled);
    }

    /// The current state as a frame.
    pub fn frame(&self) -> Frame {
        Frame {
            t: self.time_s(),
            uav: None,
            ugv: UgvFrame {
                position: [0.0; 2],
                yaw: 0.0,
                state: "idle".into(),
                target: None,
                detour: None,
            },
            victims: self
                .victims
                .iter()
                .map(|id| VictimFrame {
                    id: id.clone(),
                    tagged: false,
                    reached: false,
                })
                .collect(),
            grid: None,
        }
    }

    /// Frames recorded so far, at the options' frame rate.
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// Events recorded so far, in time order.
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// The result (call after the mission has ended, or to summarise it as it stands).
    pub fn result(&self) -> MissionResult {
        MissionResult {
            outcome: self.finished.unwrap_or(Outcome::Cancelled),
            mission_time_s: None,
            search_time_s: None,
            rescue_time_s: None,
            sim_time_s: self.time_s(),
            wall_time_s: 0.0,
            real_time_factor: 0.0,
            steps: self.steps,
            victims: Vec::new(),
            uav_path_m: 0.0,
            ugv_path_m: 0.0,
            ugv_collisions: 0,
            radio: RadioStats::default(),
            scenario: self.scenario_name.clone(),
            team: self.options.team,
            detector: self.options.detector,
            seed: self.options.seed,
            version: crate::VERSION.to_string(),
            options: self.options.clone(),
        }
    }
}

/// Run a whole mission to its end.
pub fn run(scenario: &Scenario, options: &MissionOptions) -> Result<MissionResult, MissionError> {
    let mut m = Mission::new(scenario, options)?;
    while m.step() {}
    Ok(m.result())
}
