//! Missions (SPEC §1, §7): the step-wise runner. Its options (`options.rs`) and what it
//! records (`record.rs`) are the contract shared with `server/` and the dashboard; each
//! team is an agent type with its own step (`teams.rs`), handed the world and the shared
//! record.
//!
//! # Choices where the spec is silent
//! - Order inside a step: sensors are read at the step's start time `t`; detections, radio
//!   sends and deliveries and controller state changes are stamped `t`; rapier then steps,
//!   and ground truth (victims reached, collisions) is stamped `t + 8 ms`.
//! - The downward camera and both detectors update every physics step (8 ms); the camera
//!   pose is ground truth (a mechanically stabilised gimbal), the controller reads the
//!   (optionally noisy) sensors.
//! - A victim's `detected_by`/`detected_at_s`/`reported_position` come from the first
//!   report attributed to it: the victim the camera actually saw (renderer ground truth —
//!   for the UAV the one that gets tagged, for the SLAM UGV the one whose pixels filled the
//!   window at the sighting). `VictimDetected.victim_id` follows the same rule; a SLAM
//!   sighting of no victim is a false positive (`victim_id: None`, `false_detections`).
//! - A victim counts as reached only once the team has detected it (SPEC §1); a drive-by
//!   before that is recorded as `passed_undetected_at_s` (the first one) and an event.
//! - The mission runs until both end points are known: it ends when the controllers are
//!   done (`success` if every victim was reached, else `incomplete`), or at the time limit
//!   (`success` if every victim was reached by then, else `timeout`). So a successful
//!   run's `sim_time_s` can exceed its `mission_time_s`.
//! - `search_time_s` is `None` when the search did not end before the mission did;
//!   `rescue_time_s` (mission − search) is `None` then, and also when every victim was
//!   reached before the search ended (with `on_report`: no rescue phase followed it).
//! - Controllers done, `uav_ugv`: the UAV has finished its coverage path, no message is in
//!   flight, and the drone-guided UGV is idle with nothing queued; `slam_ugv`: the SLAM
//!   controller is done.
//! - Radio `Dropped` deliveries are recorded as `MessageRejected` events with the text
//!   `(lost)`; the counters keep them apart.
//! - Frames: frame k is taken at the first step with t ≥ k / `frame_rate_hz` (so the
//!   first at t = 0.104 s at 10 Hz); `slam_ugv` frames carry the grid on every 10th frame
//!   (frames 0, 10, 20, …), `Mission::frame()` always does.

mod options;
mod record;
mod teams;

pub use options::*;
pub use record::*;

use crate::scenario::Scenario;
/// Physics step, s (SPEC §2): every body and controller advances by it.
pub use crate::world::STEP_S;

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
pub(crate) struct VictimTrack {
    pub(crate) id: String,
    pub(crate) position: [f64; 2],
    pub(crate) detected_by: Option<&'static str>,
    pub(crate) detected_at_s: Option<f64>,
    pub(crate) reported_position: Option<[f64; 2]>,
    pub(crate) reached_at_s: Option<f64>,
    pub(crate) passed_undetected_at_s: Option<f64>,
    pub(crate) sightings: u32,
}

/// Ground truth and the record every team's step is handed besides the world.
pub(crate) struct Shared {
    /// The mission's options.
    pub(crate) options: MissionOptions,
    /// The victims' visual geometry.
    pub(crate) victims: Vec<crate::camera::VictimModel>,
    /// `tagged[i]`: victim i's shirt has turned red.
    pub(crate) tagged: Vec<bool>,
    /// Per victim: what was recorded.
    pub(crate) tracks: Vec<VictimTrack>,
    /// The event log.
    pub(crate) events: Vec<Event>,
    /// Sensor noise.
    pub(crate) rng: rand_chacha::ChaCha8Rng,
    /// When the search ended.
    pub(crate) search_time_s: Option<f64>,
    /// Detections of no victim.
    pub(crate) false_detections: u32,
}

impl Shared {
    /// A standard normal draw scaled by `sigma`.
    pub(crate) fn gauss(&mut self, sigma: f64) -> f64 {
        use rand::Rng;
        let n: f64 = self.rng.sample(rand_distr::StandardNormal);
        n * sigma
    }

    /// Record a detection at `t` by `by` at `position`, attributed to `victim` (ground
    /// truth; `None`: a false positive).
    pub(crate) fn detect(
        &mut self,
        t: f64,
        by: &'static str,
        victim: Option<usize>,
        position: [f64; 2],
    ) {
        let victim_id = match victim {
            Some(i) => {
                let tr = &mut self.tracks[i];
                tr.sightings += 1;
                if tr.detected_at_s.is_none() {
                    tr.detected_by = Some(by);
                    tr.detected_at_s = Some(t);
                    tr.reported_position = Some(position);
                }
                Some(tr.id.clone())
            }
            None => {
                self.false_detections += 1;
                None
            }
        };
        self.events.push(Event::VictimDetected {
            t,
            by: by.into(),
            victim_id,
            position,
        });
    }

    /// What the cameras render: the static scene and the victims with their tag state.
    pub(crate) fn render_scene<'a>(
        &'a self,
        world: &'a crate::world::World,
    ) -> crate::camera::RenderScene<'a> {
        crate::camera::RenderScene {
            statics: &world.scene,
            victims: &self.victims,
            tagged: &self.tagged,
        }
    }
}

/// The team in the field: one agent type per team, each with its own step.
#[allow(clippy::large_enum_variant)]
enum TeamAgents {
    /// Quadrotor + drone-guided UGV.
    Drone(teams::DroneTeam),
    /// SLAM UGV alone.
    Slam(Box<teams::SlamTeam>),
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
    scenario_hash: String,
    steps: u64,
    world: crate::world::World,
    shared: Shared,
    team: TeamAgents,
    /// Frames recorded and not yet taken by [`Mission::take_frames`].
    frames: Vec<Frame>,
    /// Frames handed out by [`Mission::take_frames`] so far.
    frames_taken: u64,
    finished: Option<Outcome>,
    mission_time_s: Option<f64>,
    controller_done_s: Option<f64>,
    ugv_path_m: f64,
    last_ugv: [f64; 2],
    collisions: u32,
    uav_state_name: &'static str,
    ugv_state_name: &'static str,
    reached_count: usize,
    /// IR rays and the pose they were cast from.
    ir_cache: Option<(crate::world::GroundPose, [[crate::ir::IrRay; 4]; 4])>,
}

impl Mission {
    /// Set up a mission; validates the scenario and options.
    pub fn new(scenario: &Scenario, options: &MissionOptions) -> Result<Self, MissionError> {
        use rand::SeedableRng;
        options.validate()?;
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
                passed_undetected_at_s: None,
                sightings: 0,
            })
            .collect();
        let truth: Vec<[f64; 2]> = tracks.iter().map(|t| t.position).collect();
        let agents = match team {
            Team::UavUgv => TeamAgents::Drone(teams::DroneTeam::new(scenario, options, truth)),
            Team::SlamUgv => TeamAgents::Slam(Box::new(teams::SlamTeam::new(scenario, options))),
        };
        let n = victims.len();
        Ok(Self {
            scenario_name: scenario.name.clone(),
            scenario_hash: scenario.content_hash(),
            steps: 0,
            world,
            shared: Shared {
                options: options.clone(),
                victims,
                tagged: vec![false; n],
                tracks,
                events: Vec::with_capacity(256),
                rng: rand_chacha::ChaCha8Rng::seed_from_u64(options.seed ^ 0x5e45_0000_0000_0001),
                search_time_s: None,
                false_detections: 0,
            },
            team: agents,
            frames: Vec::new(),
            frames_taken: 0,
            finished: None,
            mission_time_s: None,
            controller_done_s: None,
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

    /// The UGV's sensor readings at `pose` (IR from the cache when the robot has not
    /// moved; noise when on).
    fn ugv_sensors(&mut self, pose: &crate::world::GroundPose) -> crate::ugv::UgvSensors {
        // The scene is static: an unmoved robot sees the same (exact cache).
        let rays = match self.ir_cache {
            Some((p, r)) if p == *pose => r,
            _ => {
                let r = self.world.ir_rays(pose);
                self.ir_cache = Some((*pose, r));
                r
            }
        };
        let sh = &mut self.shared;
        let noisy = sh.options.noise;
        let ir_distance = rays.map(|sensor| crate::ir::effective_distance(&sensor));
        let ir_raw = ir_distance.map(|d| {
            if noisy {
                crate::ir::noisy_raw(d, &mut sh.rng)
            } else {
                crate::ir::raw_from_distance(d)
            }
        });
        let (mut position, mut heading) = (pose.position, pose.heading);
        if noisy {
            position[0] += sh.gauss(noise::UGV_GPS);
            position[1] += sh.gauss(noise::UGV_GPS);
            heading += sh.gauss(noise::UGV_COMPASS);
        }
        crate::ugv::UgvSensors {
            position,
            heading,
            ir_distance,
            ir_raw,
            camera_green: false,
            camera_estimate: None,
        }
    }

    /// First part of a step: sensors → the team's own step (detection, radio,
    /// controllers, commands).
    fn sense_and_control(&mut self) {
        let t = self.time_s();
        let pose = self.world.ugv_pose();
        let sensors = self.ugv_sensors(&pose);
        match &mut self.team {
            TeamAgents::Drone(team) => team.step(
                &mut self.shared,
                &mut self.world,
                t,
                self.steps,
                pose,
                sensors,
            ),
            TeamAgents::Slam(team) => {
                team.step(&mut self.shared, &mut self.world, t, pose, sensors)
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
            self.shared.events.push(Event::Collision { t });
        }
        self.record_reached(t, pose.position);
        let (uav_name, ugv_name, done) = match &mut self.team {
            TeamAgents::Drone(team) => {
                team.record(&self.world);
                (
                    team.uav_state_name(),
                    team.ugv_state_name(),
                    team.controller_done(&self.shared),
                )
            }
            TeamAgents::Slam(team) => ("", team.ugv_state_name(), team.controller_done(t)),
        };
        self.record_phases(t, uav_name, ugv_name);
        // Frame k is recorded at the first step with t ≥ k / rate (a fixed simulated rate
        // even when 1 / rate is not a whole number of steps).
        let due =
            (self.steps as f64 * STEP_S * self.shared.options.frame_rate_hz + 1e-9).floor() as u64;
        let recorded = self.frames_taken + self.frames.len() as u64;
        if due > recorded {
            let with_grid = recorded.is_multiple_of(10);
            let f = self.frame_with(with_grid);
            self.frames.push(f);
        }
        let all_reached = self.reached_count == self.shared.tracks.len();
        if all_reached && self.mission_time_s.is_none() {
            self.mission_time_s = Some(t);
        }
        if let Some(done_at) = done {
            self.controller_done_s = done_at;
            self.finished = Some(if all_reached {
                Outcome::Success
            } else {
                Outcome::Incomplete
            });
        } else if t >= self.shared.options.time_limit_s - 1e-9 {
            self.finished = Some(if all_reached {
                Outcome::Success
            } else {
                Outcome::Timeout
            });
        }
    }

    /// Victims within [`REACH_RADIUS`] of the UGV: reached if the team has detected them,
    /// otherwise a drive-by that counts for nothing.
    fn record_reached(&mut self, t: f64, ugv: [f64; 2]) {
        let sh = &mut self.shared;
        for tr in &mut sh.tracks {
            if tr.reached_at_s.is_some()
                || (tr.position[0] - ugv[0]).hypot(tr.position[1] - ugv[1]) >= REACH_RADIUS
            {
                continue;
            }
            if tr.detected_at_s.is_some() {
                tr.reached_at_s = Some(t);
                self.reached_count += 1;
                sh.events.push(Event::VictimReached {
                    t,
                    victim_id: tr.id.clone(),
                });
            } else if tr.passed_undetected_at_s.is_none() {
                tr.passed_undetected_at_s = Some(t);
                sh.events.push(Event::VictimPassedUndetected {
                    t,
                    victim_id: tr.id.clone(),
                });
            }
        }
    }

    /// Phase-change events of the controllers.
    fn record_phases(&mut self, t: f64, uav_name: &'static str, ugv_name: &'static str) {
        if !uav_name.is_empty() && uav_name != self.uav_state_name {
            self.uav_state_name = uav_name;
            self.shared.events.push(Event::PhaseChanged {
                t,
                agent: "uav".into(),
                phase: uav_name.into(),
            });
        }
        if ugv_name != self.ugv_state_name {
            self.ugv_state_name = ugv_name;
            self.shared.events.push(Event::PhaseChanged {
                t,
                agent: "ugv".into(),
                phase: ugv_name.into(),
            });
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
        let parts = match &self.team {
            TeamAgents::Drone(team) => team.frame_parts(&self.world),
            TeamAgents::Slam(team) => team.frame_parts(with_grid),
        };
        Frame {
            t: self.time_s(),
            uav: parts.uav,
            ugv: UgvFrame {
                position: pose.position,
                yaw: pose.heading,
                state: parts.ugv_state.into(),
                target: parts.target,
                detour: parts.detour,
            },
            victims: self
                .shared
                .tracks
                .iter()
                .zip(&self.shared.tagged)
                .map(|(tr, tagged)| VictimFrame {
                    id: tr.id.clone(),
                    tagged: *tagged,
                    reached: tr.reached_at_s.is_some(),
                })
                .collect(),
            grid: parts.grid,
        }
    }

    /// Frames recorded so far, at the options' frame rate (since the last
    /// [`take_frames`](Self::take_frames), if any).
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// Hand out the frames recorded since the last call, so that a long mission need not
    /// hold all of its frames (a caller encoding them as they come, say). Recording goes
    /// on exactly as before: the frames taken and kept together are what
    /// [`frames`](Self::frames) would have held.
    pub fn take_frames(&mut self) -> Vec<Frame> {
        let taken = std::mem::take(&mut self.frames);
        self.frames_taken += taken.len() as u64;
        taken
    }

    /// Events recorded so far, in time order.
    pub fn events(&self) -> &[Event] {
        &self.shared.events
    }

    /// The result (call after the mission has ended, or to summarise it as it stands).
    pub fn result(&self) -> MissionResult {
        let (radio, uav_path_m) = match &self.team {
            TeamAgents::Drone(team) => (team.radio_stats(), team.uav_path_m()),
            TeamAgents::Slam(_) => (RadioStats::default(), 0.0),
        };
        let search_time_s = self.shared.search_time_s;
        // The rescue phase follows the search: with `on_report` the UGV can reach every
        // victim before the UAV has finished its path, and then there is no rescue phase.
        let rescue = match (self.mission_time_s, search_time_s) {
            (Some(m), Some(s)) if m >= s => Some(m - s),
            _ => None,
        };
        let options = &self.shared.options;
        MissionResult {
            outcome: self.finished.unwrap_or(Outcome::Cancelled),
            mission_time_s: self.mission_time_s,
            search_time_s,
            rescue_time_s: rescue,
            controller_done_s: self.controller_done_s,
            sim_time_s: self.time_s(),
            wall_time_s: 0.0,
            real_time_factor: 0.0,
            steps: self.steps,
            victims: self
                .shared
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
                    passed_undetected_at_s: tr.passed_undetected_at_s,
                    sightings: tr.sightings,
                })
                .collect(),
            uav_path_m,
            ugv_path_m: self.ugv_path_m,
            ugv_collisions: self.collisions,
            false_detections: self.shared.false_detections,
            radio,
            scenario: self.scenario_name.clone(),
            team: options.team,
            detector: options.detector,
            seed: options.seed,
            version: crate::VERSION.to_string(),
            scenario_hash: self.scenario_hash.clone(),
            options: options.clone(),
        }
    }
}

/// A clock that ignores laps ([`Mission::step`]).
struct NoClock;

impl StepClock for NoClock {
    #[inline]
    fn lap(&mut self, _part: StepPart) {}
}

/// Run a whole mission to its end.
pub fn run(scenario: &Scenario, options: &MissionOptions) -> Result<MissionResult, MissionError> {
    let mut m = Mission::new(scenario, options)?;
    while m.step() {}
    Ok(m.result())
}
