//! Missions (SPEC §1, §7): options, the step-wise runner, and what a mission records.
//!
//! CONTRACT shared with `server/` and the dashboard: the serde shapes of
//! [`MissionOptions`], [`MissionResult`], [`Frame`] and [`Event`] are the JSON the API
//! serves. Extend with new fields freely; do not rename or remove.
//!
//! # Choices where the spec is silent
//! - Order inside a step: sensors are read at the step's start time `t`; detections, radio
//!   sends and deliveries and controller state changes are stamped `t`; rapier then steps,
//!   and ground truth (victims reached, collisions) is stamped `t + 8 ms`.
//! - The downward camera and both detectors update every physics step (8 ms); the camera
//!   pose is ground truth (a mechanically stabilised gimbal), the controller reads the
//!   (optionally noisy) sensors.
//! - A victim's `detected_by`/`detected_at_s`/`reported_position` come from the first
//!   report attributed to it: for the UAV the victim the camera actually saw (renderer
//!   ground truth, the one that gets tagged), for the SLAM UGV the true victim nearest to
//!   the stored estimate. `VictimDetected.victim_id` follows the same rule.
//! - `search_time_s` is `None` when the mission ended before the search did (with
//!   `on_report` the UGV can reach every victim before the UAV finishes its coverage
//!   path); `rescue_time_s` is then `None` too.
//! - `incomplete` for `uav_ugv`: the UAV has finished its coverage path, no message is in
//!   flight, and the drone-guided UGV is idle with nothing queued; for `slam_ugv`: the SLAM
//!   controller is done. Success is checked first, then incomplete, then the time limit.
//! - Radio `Dropped` deliveries are recorded as `MessageRejected` events with the text
//!   `(lost)` (the event enum has no separate variant); the counters keep them apart.
//! - Frames: frame k is taken at the first step with t ≥ k / `frame_rate_hz` (so the
//!   first at t = 0.104 s at 10 Hz); `slam_ugv` frames carry the grid on every 10th frame
//!   (frames 0, 10, 20, …), `Mission::frame()` always does.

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

/// Sensor noise standard deviations used when `options.noise` is on (SPEC is silent on
/// values; these are typical of a consumer GPS/IMU after filtering, scaled to an indoor
/// 4 m arena): UAV GPS 0.01 m per axis, inertial unit 0.002 rad, gyro 0.005 rad/s; UGV
/// GPS 0.005 m, compass 0.005 rad; IR uses the table's relative noise column.
pub mod noise {
    /// UAV GPS σ per axis, m.
    pub const UAV_GPS: f64 = 0.01;
    /// UAV inertial unit σ per angle, rad.
    pub const UAV_IMU: f64 = 0.002;
    /// UAV gyro σ per axis, rad/s.
    pub const UAV_GYRO: f64 = 0.005;
    /// UGV GPS σ per axis, m.
    pub const UGV_GPS: f64 = 0.005;
    /// UGV compass σ, rad.
    pub const UGV_COMPASS: f64 = 0.005;
}

/// The UGV radius within which a victim counts as reached, m (SPEC §1).
pub const REACH_RADIUS: f64 = 0.25;

/// Per-victim ground truth and what was recorded about it.
#[derive(Debug, Clone)]
struct VictimTrack {
    id: String,
    position: [f64; 2],
    detected_by: Option<&'static str>,
    detected_at_s: Option<f64>,
    reported_position: Option<[f64; 2]>,
    reached_at_s: Option<f64>,
}

/// The team-specific agents (one per mission, so the size difference does not matter).
#[allow(clippy::large_enum_variant)]
enum Agents {
    /// Quadrotor + drone-guided UGV.
    UavUgv {
        flight: crate::uav::FlightController,
        detector: crate::detection::UavDetector,
        ugv: crate::ugv::DroneGuidedController,
        radio: crate::radio::RadioLink,
        sightings: Vec<crate::detection::Sighting>,
        deliveries: Vec<crate::radio::Delivery>,
        last_uav: [f64; 3],
    },
    /// SLAM UGV alone.
    SlamUgv {
        slam: Box<crate::ugv::SlamController>,
        camera: crate::camera::FrontCamera,
        stored_seen: usize,
        /// Last camera answer and the pose it was computed at (victims are never tagged
        /// in this team, so an unmoved robot sees the same).
        camera_cache: Option<(crate::world::GroundPose, bool)>,
    },
}

/// A mission in progress, advanced step by step; the caller observes it between steps.
///
/// Each [`Mission::step`] is one 8 ms physics step: sensors are read from the world
/// (with seeded noise when `options.noise`), the cameras and detectors look, radio
/// messages are sent and delivered, the controllers run and their commands are applied,
/// rapier steps, and then ground truth (victims reached, path lengths, collisions),
/// events, frames and the outcome are updated.
///
/// ```
/// use sim_core::{Mission, MissionOptions, Outcome};
/// let s = sim_core::scenario::builtin("scenario-1").unwrap();
/// let opts = MissionOptions { time_limit_s: 2.0, ..Default::default() };
/// let mut m = Mission::new(&s, &opts).unwrap();
/// while m.step() {}
/// assert_eq!(m.outcome(), Some(Outcome::Timeout));
/// assert_eq!(m.frames().len(), 20); // 10 Hz
/// ```
pub struct Mission {
    scenario_name: String,
    options: MissionOptions,
    steps: u64,
    world: crate::world::World,
    victims: Vec<crate::camera::VictimModel>,
    tagged: Vec<bool>,
    tracks: Vec<VictimTrack>,
    agents: Agents,
    rng: rand_chacha::ChaCha8Rng,
    frames: Vec<Frame>,
    events: Vec<Event>,
    finished: Option<Outcome>,
    mission_time_s: Option<f64>,
    search_time_s: Option<f64>,
    uav_path_m: f64,
    ugv_path_m: f64,
    last_ugv: [f64; 2],
    collisions: u32,
    uav_state_name: &'static str,
    ugv_state_name: &'static str,
    reached_count: usize,
    /// IR distances and the pose they were cast from.
    ir_cache: Option<(crate::world::GroundPose, [[f64; 4]; 4])>,
}

impl Mission {
    /// Set up a mission; validates the scenario and options.
    pub fn new(scenario: &Scenario, options: &MissionOptions) -> Result<Self, MissionError> {
        use rand::SeedableRng;
        if !(options.time_limit_s.is_finite() && options.time_limit_s > 0.0) {
            return Err(MissionError::Option(
                "time_limit_s".into(),
                "must be a finite number > 0".into(),
            ));
        }
        if !(options.frame_rate_hz.is_finite()
            && options.frame_rate_hz > 0.0
            && options.frame_rate_hz <= 1.0 / STEP_S)
        {
            return Err(MissionError::Option(
                "frame_rate_hz".into(),
                format!(
                    "must be > 0 and at most {} (one frame per step)",
                    1.0 / STEP_S
                ),
            ));
        }
        crate::radio::check_options(&options.radio).map_err(|(f, m)| MissionError::Option(f, m))?;
        scenario.validate()?;

        let team = options.team;
        let mut world = crate::world::World::new(scenario, team == Team::UavUgv);
        world.set_solver_iterations(crate::world::SOLVER_ITERATIONS);
        let victims: Vec<crate::camera::VictimModel> = scenario
            .victims
            .iter()
            .map(crate::camera::VictimModel::new)
            .collect();
        let tracks: Vec<VictimTrack> = scenario
            .victims
            .iter()
            .map(|v| VictimTrack {
                id: v.id.clone(),
                position: [v.position[0], v.position[1]],
                detected_by: None,
                detected_at_s: None,
                reported_position: None,
                reached_at_s: None,
            })
            .collect();
        let truth: Vec<[f64; 2]> = tracks.iter().map(|t| t.position).collect();
        let agents = match team {
            Team::UavUgv => Agents::UavUgv {
                flight: crate::uav::FlightController::new(
                    scenario.uav_path(),
                    scenario.uav_start.position,
                ),
                detector: crate::detection::UavDetector::new(options.detector, truth),
                ugv: crate::ugv::DroneGuidedController::new(options.ugv_start),
                radio: crate::radio::RadioLink::new(&options.radio, options.seed),
                sightings: Vec::with_capacity(8),
                deliveries: Vec::with_capacity(8),
                last_uav: scenario.uav_start.position,
            },
            Team::SlamUgv => Agents::SlamUgv {
                slam: Box::new(crate::ugv::SlamController::new(
                    &scenario.ugv_scan_path(),
                    crate::mapping::OccupancyGrid::for_arena(&scenario.arena),
                    options.seed,
                )),
                camera: crate::camera::FrontCamera::new(),
                stored_seen: 0,
                camera_cache: None,
            },
        };
        let n = victims.len();
        Ok(Self {
            scenario_name: scenario.name.clone(),
            options: options.clone(),
            steps: 0,
            world,
            victims,
            tagged: vec![false; n],
            tracks,
            agents,
            rng: rand_chacha::ChaCha8Rng::seed_from_u64(options.seed ^ 0x5e45_0000_0000_0001),
            frames: Vec::new(),
            events: Vec::new(),
            finished: None,
            mission_time_s: None,
            search_time_s: None,
            uav_path_m: 0.0,
            ugv_path_m: 0.0,
            last_ugv: scenario.ugv_start.position,
            collisions: 0,
            uav_state_name: "flying",
            ugv_state_name: "init",
            reached_count: 0,
            ir_cache: None,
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
        self.step_profiled(&mut NoClock)
    }

    /// Advance one step like [`Mission::step`], calling `clock.lap(part)` after each part
    /// of the step so a caller with a clock (the CLI's `bench`) can attribute time to
    /// rapier's own `step` versus our sensors, cameras and controllers. sim-core itself
    /// reads no clock. Laps: `Ours` (sensors, detection, radio, controllers), `Physics`
    /// (rapier's step alone), `Ours` (ground truth, events, frames).
    pub fn step_profiled(&mut self, clock: &mut impl StepClock) -> bool {
        if self.finished.is_some() {
            return false;
        }
        self.sense_and_control();
        clock.lap(StepPart::Ours);
        self.world.step();
        clock.lap(StepPart::Physics);
        self.steps += 1;
        self.record();
        clock.lap(StepPart::Ours);
        self.finished.is_none()
    }

    fn gauss(rng: &mut rand_chacha::ChaCha8Rng, sigma: f64) -> f64 {
        use rand::Rng;
        let n: f64 = rng.sample(rand_distr::StandardNormal);
        n * sigma
    }

    fn ugv_sensors(&mut self, pose: &crate::world::GroundPose) -> crate::ugv::UgvSensors {
        // The scene is static: an unmoved robot sees the same distances (exact cache).
        let dist = match self.ir_cache {
            Some((p, d)) if p == *pose => d,
            _ => {
                let d = self.world.ir_ray_distances(pose);
                self.ir_cache = Some((*pose, d));
                d
            }
        };
        let noisy = self.options.noise;
        let mut ray_raw = [[0.0; 4]; 4];
        let mut raw = [0.0; 4];
        for k in 0..4 {
            for j in 0..4 {
                ray_raw[k][j] = if noisy {
                    crate::ir::noisy_raw(dist[k][j], &mut self.rng)
                } else {
                    crate::ir::raw_from_distance(dist[k][j])
                };
            }
            raw[k] = crate::ir::sensor_raw(&ray_raw[k]);
        }
        let (mut position, mut heading) = (pose.position, pose.heading);
        if noisy {
            position[0] += Self::gauss(&mut self.rng, noise::UGV_GPS);
            position[1] += Self::gauss(&mut self.rng, noise::UGV_GPS);
            heading += Self::gauss(&mut self.rng, noise::UGV_COMPASS);
        }
        crate::ugv::UgvSensors {
            position,
            heading,
            ir_ray_distance: dist,
            ir_ray_raw: ray_raw,
            ir_raw: raw,
            camera_green: false,
        }
    }

    /// First part of a step: sensors → detection/radio → controllers → commands.
    fn sense_and_control(&mut self) {
        let t = self.time_s();
        let step = self.steps;
        let pose = self.world.ugv_pose();
        let mut sensors = self.ugv_sensors(&pose);
        let noisy = self.options.noise;
        match &mut self.agents {
            Agents::UavUgv {
                flight,
                detector,
                ugv,
                radio,
                sightings,
                deliveries,
                ..
            } => {
                let st = self.world.uav_state().expect("uav_ugv has a UAV");
                let (roll, pitch, yaw) = st.rotation.euler_angles();
                let mut fs = crate::uav::FlightSensors {
                    position: st.position.into(),
                    rpy: [roll, pitch, yaw],
                    rates: [st.body_rates.x, st.body_rates.y],
                };
                if noisy {
                    for p in &mut fs.position {
                        *p += Self::gauss(&mut self.rng, noise::UAV_GPS);
                    }
                    for a in &mut fs.rpy {
                        *a += Self::gauss(&mut self.rng, noise::UAV_IMU);
                    }
                    for r in &mut fs.rates {
                        *r += Self::gauss(&mut self.rng, noise::UAV_GYRO);
                    }
                }
                // Camera (ground-truth pose: the gimbal is mechanically stabilised).
                let cam = crate::camera::down_camera_pose(&st.position, yaw);
                sightings.clear();
                let scene = crate::camera::RenderScene {
                    statics: &self.world.scene,
                    victims: &self.victims,
                    tagged: &self.tagged,
                };
                detector.update(&cam, &scene, sightings);
                for s in sightings.iter() {
                    self.tagged[s.victim] = true;
                    if let Some(p) = s.report {
                        let tr = &mut self.tracks[s.victim];
                        if tr.detected_at_s.is_none() {
                            tr.detected_by = Some("uav");
                            tr.detected_at_s = Some(t);
                            tr.reported_position = Some(p);
                        }
                        self.events.push(Event::VictimDetected {
                            t,
                            by: "uav".into(),
                            victim_id: Some(tr.id.clone()),
                            position: p,
                        });
                        let msg = crate::radio::format_message(p[0], p[1]);
                        radio.send(
                            step,
                            &msg,
                            [st.position.x, st.position.y],
                            crate::radio::RECEIVER_CHANNEL,
                        );
                        let text = msg.strip_suffix(b"\0").unwrap_or(&msg);
                        self.events.push(Event::MessageSent {
                            t,
                            text: String::from_utf8_lossy(text).into_owned(),
                        });
                    }
                }
                let (f, tq, finished) = flight.step(&fs);
                if finished && self.search_time_s.is_none() {
                    self.search_time_s = Some(t);
                    ugv.search_finished();
                }
                self.world.apply_uav_wrench(f, tq);
                // Radio → UGV.
                deliveries.clear();
                radio.deliver(step, pose.position, deliveries);
                for d in deliveries.drain(..) {
                    match d {
                        crate::radio::Delivery::Accepted { x, y, text } => {
                            ugv.receive(x, y);
                            self.events.push(Event::MessageReceived { t, text });
                        }
                        crate::radio::Delivery::Rejected { text } => {
                            self.events.push(Event::MessageRejected { t, text });
                        }
                        crate::radio::Delivery::Dropped => {
                            self.events.push(Event::MessageRejected {
                                t,
                                text: "(lost)".into(),
                            });
                        }
                    }
                }
                let cmd = ugv.step(&sensors);
                self.world.drive_ugv(cmd.left, cmd.right);
            }
            Agents::SlamUgv {
                slam,
                camera,
                stored_seen,
                camera_cache,
            } => {
                let scene = crate::camera::RenderScene {
                    statics: &self.world.scene,
                    victims: &self.victims,
                    tagged: &self.tagged,
                };
                sensors.camera_green = match *camera_cache {
                    Some((p, seen)) if p == pose => seen,
                    _ => {
                        let cam = camera.pose(pose.position, pose.heading);
                        let seen = camera.sees_victim_fast(&cam, &scene);
                        *camera_cache = Some((pose, seen));
                        seen
                    }
                };
                let cmd = slam.step(&sensors);
                self.world.drive_ugv(cmd.left, cmd.right);
                let stored = slam.stored_victims();
                while *stored_seen < stored.len() {
                    let p = stored[*stored_seen].estimate;
                    *stored_seen += 1;
                    let nearest = nearest_victim(&self.tracks, p);
                    let mut victim_id = None;
                    if let Some(i) = nearest {
                        let tr = &mut self.tracks[i];
                        victim_id = Some(tr.id.clone());
                        if tr.detected_at_s.is_none() {
                            tr.detected_by = Some("ugv");
                            tr.detected_at_s = Some(t);
                            tr.reported_position = Some(p);
                        }
                    }
                    self.events.push(Event::VictimDetected {
                        t,
                        by: "ugv".into(),
                        victim_id,
                        position: p,
                    });
                }
                if slam.scan_finished() && self.search_time_s.is_none() {
                    self.search_time_s = Some(t);
                }
            }
        }
    }

    /// Second part of a step: ground truth, events, frames, outcome.
    fn record(&mut self) {
        let t = self.time_s();
        let pose = self.world.ugv_pose();
        self.ugv_path_m +=
            (pose.position[0] - self.last_ugv[0]).hypot(pose.position[1] - self.last_ugv[1]);
        self.last_ugv = pose.position;
        let c = self.world.ugv_collisions();
        while self.collisions < c {
            self.collisions += 1;
            self.events.push(Event::Collision { t });
        }
        for tr in &mut self.tracks {
            if tr.reached_at_s.is_none()
                && (tr.position[0] - pose.position[0]).hypot(tr.position[1] - pose.position[1])
                    < REACH_RADIUS
            {
                tr.reached_at_s = Some(t);
                self.reached_count += 1;
                self.events.push(Event::VictimReached {
                    t,
                    victim_id: tr.id.clone(),
                });
            }
        }
        let (uav_name, ugv_name, controllers_done) = match &mut self.agents {
            Agents::UavUgv {
                flight,
                ugv,
                radio,
                last_uav,
                ..
            } => {
                if let Some(st) = self.world.uav_state() {
                    let p: [f64; 3] = st.position.into();
                    self.uav_path_m += ((p[0] - last_uav[0]).powi(2)
                        + (p[1] - last_uav[1]).powi(2)
                        + (p[2] - last_uav[2]).powi(2))
                    .sqrt();
                    *last_uav = p;
                }
                let done = self.search_time_s.is_some() && radio.in_flight() == 0 && ugv.is_idle();
                (flight.follower.state_name(), ugv.state_name(), done)
            }
            Agents::SlamUgv { slam, .. } => ("", slam.state_name(), slam.done()),
        };
        if !uav_name.is_empty() && uav_name != self.uav_state_name {
            self.uav_state_name = uav_name;
            self.events.push(Event::PhaseChanged {
                t,
                agent: "uav".into(),
                phase: uav_name.into(),
            });
        }
        if ugv_name != self.ugv_state_name {
            self.ugv_state_name = ugv_name;
            self.events.push(Event::PhaseChanged {
                t,
                agent: "ugv".into(),
                phase: ugv_name.into(),
            });
        }
        // Frame k is recorded at the first step with t ≥ k / rate (a fixed simulated rate
        // even when 1 / rate is not a whole number of steps).
        let due = (self.steps as f64 * STEP_S * self.options.frame_rate_hz + 1e-9).floor() as u64;
        if due > self.frames.len() as u64 {
            let with_grid = (self.frames.len() as u64).is_multiple_of(10);
            let f = self.frame_with(with_grid);
            self.frames.push(f);
        }
        if self.reached_count == self.tracks.len() {
            self.mission_time_s = Some(t);
            self.finished = Some(Outcome::Success);
        } else if controllers_done {
            self.finished = Some(Outcome::Incomplete);
        } else if t >= self.options.time_limit_s - 1e-9 {
            self.finished = Some(Outcome::Timeout);
        }
    }

    /// Stop early (the result's outcome becomes `cancelled`).
    pub fn cancel(&mut self) {
        self.finished.get_or_insert(Outcome::Cancelled);
    }

    /// The current state as a frame (with the occupancy grid for `slam_ugv`).
    pub fn frame(&self) -> Frame {
        self.frame_with(true)
    }

    fn frame_with(&self, with_grid: bool) -> Frame {
        let pose = self.world.ugv_pose();
        let (uav, ugv_state, target, detour, grid) = match &self.agents {
            Agents::UavUgv {
                flight,
                detector,
                ugv,
                ..
            } => {
                let uav = self.world.uav_state().map(|st| {
                    let (r, p, y) = st.rotation.euler_angles();
                    UavFrame {
                        position: st.position.into(),
                        rpy: [r, p, y],
                        waypoint: flight.follower.index(),
                        state: flight.follower.state_name().into(),
                        footprint_half: detector.camera().footprint_half(st.position.z.max(0.0)),
                    }
                });
                (uav, ugv.state_name(), ugv.target(), ugv.detour(), None)
            }
            Agents::SlamUgv { slam, .. } => (
                None,
                slam.state_name(),
                slam.target(),
                slam.detour(),
                with_grid.then(|| slam.grid().to_frame()),
            ),
        };
        Frame {
            t: self.time_s(),
            uav,
            ugv: UgvFrame {
                position: pose.position,
                yaw: pose.heading,
                state: ugv_state.into(),
                target,
                detour,
            },
            victims: self
                .tracks
                .iter()
                .zip(&self.tagged)
                .map(|(tr, tagged)| VictimFrame {
                    id: tr.id.clone(),
                    tagged: *tagged,
                    reached: tr.reached_at_s.is_some(),
                })
                .collect(),
            grid,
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
        let radio = match &self.agents {
            Agents::UavUgv { radio, .. } => radio.stats().clone(),
            Agents::SlamUgv { .. } => RadioStats::default(),
        };
        let rescue = match (self.mission_time_s, self.search_time_s) {
            (Some(m), Some(s)) => Some(m - s),
            _ => None,
        };
        MissionResult {
            outcome: self.finished.unwrap_or(Outcome::Cancelled),
            mission_time_s: self.mission_time_s,
            search_time_s: self.search_time_s,
            rescue_time_s: rescue,
            sim_time_s: self.time_s(),
            wall_time_s: 0.0,
            real_time_factor: 0.0,
            steps: self.steps,
            victims: self
                .tracks
                .iter()
                .map(|tr| VictimSummary {
                    id: tr.id.clone(),
                    position: tr.position,
                    detected_by: tr.detected_by.map(str::to_string),
                    detected_at_s: tr.detected_at_s,
                    reported_position: tr.reported_position,
                    report_error_m: tr
                        .reported_position
                        .map(|p| (p[0] - tr.position[0]).hypot(p[1] - tr.position[1])),
                    reached_at_s: tr.reached_at_s,
                })
                .collect(),
            uav_path_m: self.uav_path_m,
            ugv_path_m: self.ugv_path_m,
            ugv_collisions: self.collisions,
            radio,
            scenario: self.scenario_name.clone(),
            team: self.options.team,
            detector: self.options.detector,
            seed: self.options.seed,
            version: crate::VERSION.to_string(),
            options: self.options.clone(),
        }
    }
}

/// A clock that ignores laps ([`Mission::step`]).
struct NoClock;

impl StepClock for NoClock {
    #[inline]
    fn lap(&mut self, _part: StepPart) {}
}

/// Index of the true victim nearest to `p`.
fn nearest_victim(tracks: &[VictimTrack], p: [f64; 2]) -> Option<usize> {
    tracks
        .iter()
        .enumerate()
        .map(|(i, tr)| (i, (tr.position[0] - p[0]).hypot(tr.position[1] - p[1])))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}

/// Run a whole mission to its end.
pub fn run(scenario: &Scenario, options: &MissionOptions) -> Result<MissionResult, MissionError> {
    let mut m = Mission::new(scenario, options)?;
    while m.step() {}
    Ok(m.result())
}
