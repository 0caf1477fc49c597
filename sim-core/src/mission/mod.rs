//! Missions (docs/model.md §6): the step-wise runner. Its options (`options.rs`) and what it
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
//! - A victim counts as reached only once the team has detected it (docs/model.md §6.2); a drive-by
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
//!   controller is done. A team of several: every UAV's strip is flown, nothing is in
//!   flight to any UGV, and every UGV is idle with nothing left to claim (`claims.rs`);
//!   every SLAM controller is done. The search ends when every strip is flown (scanned).
//!   `explorer_ugv`: every explorer is done (nothing reachable left to see or visit); its
//!   search ends when no reachable frontier is left for any of them.
//! - Teams of several robots (`scenario/fleet.rs`, `claims.rs`): `ugv_path_m`,
//!   `ugv_collisions` and `uav_path_m` are the team's totals, `radio` counts a copy of each
//!   UAV report per receiving UGV, and `fleet` holds each robot's figures; robot 0 of each
//!   kind is named `uav` / `ugv`, the others `uav1`, `ugv1`, …; events of such teams name
//!   their robot.
//! - Radio `Dropped` deliveries are recorded as `MessageRejected` events with the text
//!   `(lost)`; the counters keep them apart.
//! - Frames: frame k is taken at the first step with t ≥ k / `frame_rate_hz` (so the
//!   first at t = 0.104 s at 10 Hz); `slam_ugv` frames carry the grid on every 10th frame
//!   (frames 0, 10, 20, …), `Mission::frame()` always does. At 0 Hz none is taken.

mod agents;
mod clock;
mod disturbance;
mod drone_explorer_team;
mod drones;
mod explorer_team;
mod grid_tiles;
mod ground;
mod options;
mod record;
mod sensor_noise;
mod teams;

use clock::NoClock;
pub use clock::StepClock;
pub use clock::StepPart;
pub use disturbance::{FieldNoise, GUST_SIGMA_N, GUST_TAU_S, TRACK_SIGMA, TRACK_TAU_S};
pub use drones::endurance_fits;
pub use grid_tiles::{
    KEYFRAME_CELLS_PER_GRID, KEYFRAME_EVERY, LARGE_GRID_EVERY, PATCH_MAX_TILES, PATCH_MIN_CELLS,
    TILE, keyframe_every,
};
pub use options::*;
pub use record::*;
pub use sensor_noise::{SensorNoise, noise};

use crate::scenario::Scenario;
/// Physics step, s (docs/model.md §1.2): every body and controller advances by it.
pub use crate::world::STEP_S;
use agents::TeamAgents;
use ground::GroundTeam;

pub use crate::scenario::REACH_RADIUS;

/// Per-victim ground truth and what was recorded about it.
#[derive(Debug, Clone)]
pub(crate) struct VictimTrack {
    pub(crate) id: String,
    pub(crate) position: [f64; 2],
    pub(crate) detected_by: Option<&'static str>,
    pub(crate) detected_at_s: Option<f64>,
    pub(crate) reported_position: Option<[f64; 2]>,
    pub(crate) reached_at_s: Option<f64>,
    /// The UGV that reached it.
    pub(crate) reached_by: Option<usize>,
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

/// One ground robot's ground truth and bookkeeping.
struct UgvBook {
    name: String,
    path_m: f64,
    last: [f64; 2],
    collisions: u32,
    /// Victims it reached first.
    victims: u32,
    busy_steps: u64,
    state_name: &'static str,
    /// IR rays and the pose they were cast from.
    ir_cache: Option<(crate::world::GroundPose, [[crate::ir::IrRay; 4]; 4])>,
}

/// Within this distance of a victim, a drone-guided robot's arrival at its target is a
/// visit of that victim, m.
const VISIT_RADIUS: f64 = 0.5;

/// A mission in progress, advanced step by step; the caller observes it between steps.
///
/// Each [`Mission::step`] is one 8 ms physics step: sensors are read from the world
/// (with seeded noise when `options.noise`), the cameras and detectors look, radio
/// messages are sent and delivered, the controllers run and their commands are applied,
/// rapier steps, and then ground truth (victims reached, path lengths, collisions),
/// events, frames and the outcome are updated.
///
/// A team of several robots steps every robot in the same step: the UGVs in
/// id order read their sensors (noise drawn in that order), then the UAVs fly and look,
/// then the UGVs hear and drive; robot 0 of each kind draws exactly what a one-robot team
/// draws, so the study's two teams run as they always have.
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
    /// Events and results name robots (a team of several).
    named: bool,
    /// Frames recorded and not yet taken by [`Mission::take_frames`].
    frames: Vec<Frame>,
    /// Frames handed out by [`Mission::take_frames`] so far.
    frames_taken: u64,
    /// Build frames at all ([`Mission::without_frames`]: a run for its result alone).
    records_frames: bool,
    /// A large grid's previous grid frame, to record only what changed.
    grid_recorder: grid_tiles::GridRecorder,
    finished: Option<Outcome>,
    mission_time_s: Option<f64>,
    controller_done_s: Option<f64>,
    ugvs: Vec<UgvBook>,
    uav_state_names: Vec<&'static str>,
    uav_busy_steps: Vec<u64>,
    reached_count: usize,
    /// Arrivals per victim (teams of several robots) and the duplicates among them.
    visits: Vec<u32>,
    duplicate_visits: u32,
    /// This step's UGV poses and sensor readings (reused buffers).
    poses: Vec<crate::world::GroundPose>,
    sensors: Vec<crate::ugv::UgvSensors>,
    /// Track speed errors and gusts (nothing unless on).
    disturbances: disturbance::Disturbances,
}

impl Mission {
    /// Set up a mission; validates the scenario and options.
    pub fn new(scenario: &Scenario, options: &MissionOptions) -> Result<Self, MissionError> {
        use rand::SeedableRng;
        options.validate()?;
        scenario.validate()?;

        let team = options.team;
        let (uav_starts, ugv_starts) = if team.is_single() {
            let uavs = if team.has_uavs() {
                vec![scenario.uav_start.clone()]
            } else {
                Vec::new()
            };
            (uavs, vec![scenario.ugv_start.clone()])
        } else {
            crate::scenario::fleet::start_poses(
                scenario,
                usize::from(team.uavs),
                usize::from(team.ugvs),
            )
            .ok_or_else(|| {
                MissionError::Option(
                    "team".into(),
                    format!(
                        "scenario '{}' has no room to start {} UAVs and {} UGVs clear of \
                         obstacles and of each other",
                        scenario.name, team.uavs, team.ugvs
                    ),
                )
            })?
        };
        drones::check_endurance(scenario, options, &uav_starts)?;
        let mut world = crate::world::World::with_fleet(scenario, &uav_starts, &ugv_starts);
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
                reached_by: None,
                passed_undetected_at_s: None,
                sightings: 0,
            })
            .collect();
        let truth: Vec<[f64; 2]> = tracks.iter().map(|t| t.position).collect();
        let agents = match team.ugv_controller {
            UgvController::Explorer if team.has_uavs() => {
                TeamAgents::DroneExplorer(Box::new(drone_explorer_team::DroneExplorerTeam::new(
                    scenario,
                    options,
                    &truth,
                    &uav_starts,
                    &ugv_starts,
                )))
            }
            UgvController::DroneGuided => TeamAgents::Drone(teams::DroneTeam::new(
                scenario,
                options,
                &truth,
                &uav_starts,
                &ugv_starts,
            )),
            UgvController::Slam => TeamAgents::Slam(Box::new(teams::SlamTeam::new(
                scenario,
                options,
                &ugv_starts,
            ))),
            UgvController::Explorer => TeamAgents::Explorer(Box::new(
                explorer_team::ExplorerTeam::new(scenario, options, &ugv_starts),
            )),
        };
        let n = victims.len();
        let ugvs = ugv_starts
            .iter()
            .enumerate()
            .map(|(i, p)| UgvBook {
                name: teams::robot_name("ugv", i),
                path_m: 0.0,
                last: p.position,
                collisions: 0,
                victims: 0,
                busy_steps: 0,
                state_name: "init",
                ir_cache: None,
            })
            .collect();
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
            named: !team.is_single(),
            frames: Vec::new(),
            frames_taken: 0,
            records_frames: true,
            grid_recorder: grid_tiles::GridRecorder::default(),
            finished: None,
            mission_time_s: None,
            controller_done_s: None,
            ugvs,
            uav_state_names: vec!["flying"; uav_starts.len()],
            uav_busy_steps: vec![0; uav_starts.len()],
            reached_count: 0,
            visits: vec![0; n],
            duplicate_visits: 0,
            poses: Vec::with_capacity(ugv_starts.len()),
            sensors: Vec::with_capacity(ugv_starts.len()),
            disturbances: disturbance::Disturbances::new(
                options.seed,
                options.noise,
                options.field_noise,
                ugv_starts.len(),
                uav_starts.len(),
            ),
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
        self.disturbances.apply(&mut self.world);
        self.sense_and_control();
        clock.lap(StepPart::Ours);
        self.world.step();
        clock.lap(StepPart::Physics);
        self.steps += 1;
        self.record();
        clock.lap(StepPart::Ours);
        self.finished.is_none()
    }

    /// UGV `i`'s sensor readings at `pose` (IR from the cache when the robot has not
    /// moved; noise when on).
    fn ugv_sensors(&mut self, i: usize, pose: &crate::world::GroundPose) -> crate::ugv::UgvSensors {
        // The scene is static: an unmoved robot sees the same (exact cache).
        let rays = match self.ugvs[i].ir_cache {
            Some((p, r)) if p == *pose => r,
            _ => {
                let r = self.world.ir_rays(pose);
                self.ugvs[i].ir_cache = Some((*pose, r));
                r
            }
        };
        let sh = &mut self.shared;
        let noisy = sh.options.noise;
        let ir_distance = rays.map(|sensor| crate::ir::effective_distance(&sensor));
        let on = sh.options.sensor_noise;
        let ir_raw = ir_distance.map(|d| {
            // A switched-off source still draws (`sensor_noise.rs`).
            let noisy_raw = noisy.then(|| crate::ir::noisy_raw(d, &mut sh.rng));
            match noisy_raw {
                Some(raw) if on.ir => raw,
                _ => crate::ir::raw_from_distance(d),
            }
        });
        let (mut position, mut heading) = (pose.position, pose.heading);
        if noisy {
            position[0] += sensor_noise::kept(on.gps, sh.gauss(noise::UGV_GPS));
            position[1] += sensor_noise::kept(on.gps, sh.gauss(noise::UGV_GPS));
            heading += sensor_noise::kept(on.compass, sh.gauss(noise::UGV_COMPASS));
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
        self.poses.clear();
        self.sensors.clear();
        for i in 0..self.ugvs.len() {
            let pose = self.world.ugv_pose_of(i);
            let sensors = self.ugv_sensors(i, &pose);
            self.poses.push(pose);
            self.sensors.push(sensors);
        }
        self.team.step(
            &mut self.shared,
            &mut self.world,
            t,
            self.steps,
            &self.poses,
            &self.sensors,
        );
    }

    /// Second part of a step: ground truth, events, frames, outcome.
    fn record(&mut self) {
        let t = self.time_s();
        for i in 0..self.ugvs.len() {
            let pose = self.world.ugv_pose_of(i);
            let book = &mut self.ugvs[i];
            book.path_m += (pose.position[0] - book.last[0]).hypot(pose.position[1] - book.last[1]);
            book.last = pose.position;
            let c = self.world.ugv_collisions_of(i);
            while book.collisions < c {
                book.collisions += 1;
                self.shared.events.push(Event::Collision {
                    t,
                    robot: self.named.then(|| book.name.clone()),
                });
            }
            self.record_reached(t, i, pose.position);
        }
        let done = match &mut self.team {
            TeamAgents::Drone(team) => {
                team.record(&self.world);
                for (i, busy) in self.uav_busy_steps.iter_mut().enumerate() {
                    *busy += u64::from(team.drones().uav_busy(i));
                }
                for (i, book) in self.ugvs.iter_mut().enumerate() {
                    book.busy_steps += u64::from(team.ugv_busy(i));
                }
                team.controller_done(&self.shared)
            }
            TeamAgents::Slam(team) => {
                for (i, book) in self.ugvs.iter_mut().enumerate() {
                    book.busy_steps += u64::from(team.ugv_busy(i));
                }
                team.controller_done(t)
            }
            TeamAgents::Explorer(team) => {
                for (i, book) in self.ugvs.iter_mut().enumerate() {
                    book.busy_steps += u64::from(team.ugv_busy(i));
                }
                team.controller_done(t)
            }
            TeamAgents::DroneExplorer(team) => {
                team.record(&self.world);
                for (i, busy) in self.uav_busy_steps.iter_mut().enumerate() {
                    *busy += u64::from(team.drones().uav_busy(i));
                }
                for (i, book) in self.ugvs.iter_mut().enumerate() {
                    book.busy_steps += u64::from(team.ground().ugv_busy(i));
                }
                team.controller_done(&self.shared, t)
            }
        };
        if self.named {
            self.record_visits(t);
        }
        self.record_phases(t);
        // Frame k is recorded at the first step with t ≥ k / rate (a fixed simulated rate
        // even when 1 / rate is not a whole number of steps).
        let due =
            (self.steps as f64 * STEP_S * self.shared.options.frame_rate_hz + 1e-9).floor() as u64;
        let recorded = self.frames_taken + self.frames.len() as u64;
        if due > recorded && self.records_frames {
            let with_grid = self.grid_recorder.due(recorded);
            let mut f = self.frame_with(with_grid);
            f.grid = f.grid.take().map(|g| self.grid_recorder.encode(g));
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

    /// Victims within [`REACH_RADIUS`] of UGV `i`: reached if the team has detected them,
    /// otherwise a drive-by that counts for nothing.
    fn record_reached(&mut self, t: f64, i: usize, ugv: [f64; 2]) {
        let sh = &mut self.shared;
        let book = &mut self.ugvs[i];
        for tr in &mut sh.tracks {
            if tr.reached_at_s.is_some()
                || (tr.position[0] - ugv[0]).hypot(tr.position[1] - ugv[1]) >= REACH_RADIUS
            {
                continue;
            }
            if tr.detected_at_s.is_some() {
                tr.reached_at_s = Some(t);
                tr.reached_by = Some(i);
                book.victims += 1;
                self.reached_count += 1;
                sh.events.push(Event::VictimReached {
                    t,
                    victim_id: tr.id.clone(),
                    robot: self.named.then(|| book.name.clone()),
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

    /// Drone-guided arrivals at a target this step: a visit of the victim nearest the
    /// target (within [`VISIT_RADIUS`]); a second or later visit is a duplicate.
    fn record_visits(&mut self, t: f64) {
        let TeamAgents::Drone(team) = &self.team else {
            return;
        };
        for i in 0..self.ugvs.len() {
            let Some(target) = team.arrival(i) else {
                continue;
            };
            let nearest = self
                .shared
                .tracks
                .iter()
                .enumerate()
                .map(|(k, tr)| {
                    (
                        k,
                        (tr.position[0] - target[0]).hypot(tr.position[1] - target[1]),
                    )
                })
                .filter(|&(_, d)| d <= VISIT_RADIUS)
                .min_by(|a, b| a.1.total_cmp(&b.1));
            let Some((k, _)) = nearest else { continue };
            self.visits[k] += 1;
            if self.visits[k] > 1 {
                self.duplicate_visits += 1;
                self.shared.events.push(Event::DuplicateVisit {
                    t,
                    victim_id: self.shared.tracks[k].id.clone(),
                    robot: self.ugvs[i].name.clone(),
                });
            }
        }
    }

    /// Phase-change events of the controllers (agent `uav`, `uav1`, …, `ugv`, `ugv1`, …).
    fn record_phases(&mut self, t: f64) {
        for i in 0..self.uav_state_names.len() {
            let Some(drones) = self.team.drones() else {
                break;
            };
            let name = drones.uav_state_name(i);
            if name != self.uav_state_names[i] {
                self.uav_state_names[i] = name;
                self.shared.events.push(Event::PhaseChanged {
                    t,
                    agent: teams::robot_name("uav", i),
                    phase: name.into(),
                });
            }
        }
        for i in 0..self.ugvs.len() {
            let name = match &self.team {
                TeamAgents::Drone(team) => team.ugv_state_name(i),
                TeamAgents::Slam(team) => team.ugv_state_name(i),
                TeamAgents::Explorer(team) => team.ugv_state_name(i),
                TeamAgents::DroneExplorer(team) => team.ground().ugv_state_name(i),
            };
            let book = &mut self.ugvs[i];
            if name != book.state_name {
                book.state_name = name;
                self.shared.events.push(Event::PhaseChanged {
                    t,
                    agent: book.name.clone(),
                    phase: name.into(),
                });
            }
        }
    }

    /// Stop early (the result's outcome becomes `cancelled`).
    pub fn cancel(&mut self) {
        self.finished.get_or_insert(Outcome::Cancelled);
    }

    /// Explorer robot `i`'s belief — its occupancy grid, seen layer, frontier cells and
    /// fused victim estimates (`None` for other teams). Frames carry the grid of robot 0
    /// as the SLAM team's do; this is the rest, on demand (it allocates).
    pub fn explorer_snapshot(&self, i: usize) -> Option<crate::ugv::explorer::ExplorerSnapshot> {
        match &self.team {
            TeamAgents::Explorer(team) => team.snapshot(i),
            TeamAgents::DroneExplorer(team) => team.ground().snapshot(i),
            TeamAgents::Drone(_) | TeamAgents::Slam(_) => None,
        }
    }

    /// The current state as a frame (with the occupancy grid for `slam_ugv`).
    pub fn frame(&self) -> Frame {
        self.frame_with(true)
    }

    fn frame_with(&self, with_grid: bool) -> Frame {
        let parts = match &self.team {
            TeamAgents::Drone(team) => team.frame_parts(&self.world),
            TeamAgents::Slam(team) => team.frame_parts(with_grid),
            TeamAgents::Explorer(team) => team.frame_parts(with_grid),
            TeamAgents::DroneExplorer(team) => team.frame_parts(&self.world, with_grid),
        };
        let mut ugvs = parts.ugvs.into_iter().enumerate().map(|(i, p)| {
            let pose = self.world.ugv_pose_of(i);
            UgvFrame {
                position: pose.position,
                yaw: pose.heading,
                state: p.state.into(),
                target: p.target,
                detour: p.detour,
            }
        });
        let ugv = ugvs.next().expect("every team has a UGV");
        let mut uavs = parts.uavs.into_iter();
        let uav = uavs.next();
        Frame {
            t: self.time_s(),
            uav,
            ugv,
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
            other_uavs: uavs.collect(),
            other_ugvs: ugvs.collect(),
        }
    }

    /// Frames recorded so far, at the options' frame rate (since the last
    /// [`take_frames`](Self::take_frames), if any).
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// This mission without its frames: none is built or kept (the result, events and
    /// behaviour are the same: a frame only reads the state). For a run wanted for its
    /// result alone ([`run`], `sar run --json`), whose memory does not grow with time.
    ///
    /// ```
    /// use sim_core::{Mission, MissionOptions};
    /// let s = sim_core::scenario::builtin("scenario-1").unwrap();
    /// let opts = MissionOptions { time_limit_s: 2.0, ..Default::default() };
    /// let mut m = Mission::new(&s, &opts).unwrap().without_frames();
    /// while m.step() {}
    /// assert!(m.frames().is_empty());
    /// ```
    pub fn without_frames(mut self) -> Self {
        self.records_frames = false;
        self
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

    /// Per robot and per team.
    fn fleet(&self, peer_radio: RadioStats) -> FleetSummary {
        let end = self.mission_time_s.unwrap_or(self.time_s());
        let secs = |steps: u64| steps as f64 * STEP_S;
        let total = secs(self.steps);
        let mut robots = Vec::with_capacity(self.uav_busy_steps.len() + self.ugvs.len());
        if let Some(drones) = self.team.drones() {
            for (i, &busy) in self.uav_busy_steps.iter().enumerate() {
                let (victims, path_m) = drones.uav_figures(i);
                robots.push(RobotSummary {
                    robot: teams::robot_name("uav", i),
                    path_m,
                    collisions: 0,
                    victims,
                    busy_s: secs(busy),
                    idle_s: total - secs(busy),
                    battery: drones.uav_battery(i),
                });
            }
        }
        for b in &self.ugvs {
            robots.push(RobotSummary {
                robot: b.name.clone(),
                path_m: b.path_m,
                collisions: b.collisions,
                victims: b.victims,
                busy_s: secs(b.busy_steps),
                idle_s: total - secs(b.busy_steps),
                battery: None,
            });
        }
        FleetSummary {
            robot_seconds: robots.len() as f64 * end,
            robots,
            duplicate_visits: self.duplicate_visits,
            robot_contacts: self.world.robot_contacts(),
            peer_radio,
        }
    }

    /// The result (call after the mission has ended, or to summarise it as it stands).
    pub fn result(&self) -> MissionResult {
        let (radio, peer_radio, uav_path_m) = match &self.team {
            TeamAgents::Drone(team) => {
                let (reports, peers) = team.radio_stats();
                (reports, peers, team.drones().uav_path_m())
            }
            TeamAgents::DroneExplorer(team) => {
                let (reports, peers) = team.radio_stats();
                (reports, peers, team.drones().uav_path_m())
            }
            TeamAgents::Slam(team) => (RadioStats::default(), team.peer_stats(), 0.0),
            TeamAgents::Explorer(team) => (RadioStats::default(), team.peer_stats(), 0.0),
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
                .zip(&self.visits)
                .map(|(tr, &visits)| VictimSummary {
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
                    reached_by: tr
                        .reached_by
                        .filter(|_| self.named)
                        .map(|i| self.ugvs[i].name.clone()),
                    visits,
                })
                .collect(),
            uav_path_m,
            ugv_path_m: self.ugvs.iter().map(|b| b.path_m).sum(),
            ugv_collisions: self.ugvs.iter().map(|b| b.collisions).sum(),
            false_detections: self.shared.false_detections,
            radio,
            fleet: Some(self.fleet(peer_radio)),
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

/// Run a whole mission to its end for its result: no frame is recorded
/// ([`Mission::without_frames`]; the result is the same as with them).
pub fn run(scenario: &Scenario, options: &MissionOptions) -> Result<MissionResult, MissionError> {
    let mut m = Mission::new(scenario, options)?.without_frames();
    while m.step() {}
    Ok(m.result())
}
