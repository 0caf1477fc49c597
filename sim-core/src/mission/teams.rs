//! The two teams as agent types, each with its own step: [`DroneTeam`] (quadrotor search,
//! detection, the channel-1 radio and the drone-guided UGV) and [`SlamTeam`] (the SLAM UGV
//! with its front camera). A step is handed the world, the shared record ([`Shared`]: the
//! victims' ground truth, tags, event log, noise) and the UGV's sensor readings.

use super::{Event, MissionOptions, RadioStats, Shared, UavFrame, UgvPlanner, noise};
use crate::camera::{DownCamera, FrontCamera};
use crate::detection::{Sighting, UavDetector};
use crate::radio::{Delivery, RadioLink};
use crate::scenario::Scenario;
use crate::uav::{FlightController, FlightSensors};
use crate::ugv::{
    DroneGuidedConfig, DroneGuidedController, FrontObstacleCheck, SlamConfig, SlamController,
    UgvSensors,
};
use crate::world::{GroundPose, World};

/// The team-specific parts of a frame.
pub(super) struct FrameParts {
    pub(super) uav: Option<UavFrame>,
    pub(super) ugv_state: &'static str,
    pub(super) target: Option<[f64; 2]>,
    pub(super) detour: Option<[f64; 2]>,
    pub(super) grid: Option<super::GridFrame>,
}

/// The reactive check with the mission's avoidance timeout.
fn obstacle_check(options: &MissionOptions) -> FrontObstacleCheck {
    FrontObstacleCheck {
        max_detour_steps: options
            .avoid_timeout_s
            .map(|s| (s / crate::STEP_S).round() as u32),
        ..FrontObstacleCheck::default()
    }
}

/// Quadrotor + drone-guided UGV (`uav_ugv`).
pub(super) struct DroneTeam {
    flight: FlightController,
    detector: UavDetector,
    ugv: DroneGuidedController,
    radio: RadioLink,
    /// This step's sightings (reused buffer).
    sightings: Vec<Sighting>,
    /// This step's deliveries (reused buffer).
    deliveries: Vec<Delivery>,
    last_uav: [f64; 3],
    uav_path_m: f64,
    /// Arrivals of the UGV's controller seen so far, and the time of the last one.
    arrivals: usize,
    last_arrival_s: Option<f64>,
}

impl DroneTeam {
    pub(super) fn new(scenario: &Scenario, options: &MissionOptions, truth: Vec<[f64; 2]>) -> Self {
        let config = DroneGuidedConfig {
            obstacle: obstacle_check(options),
            visit_order: options.visit_order,
            ..DroneGuidedConfig::default()
        };
        let mut ugv = DroneGuidedController::with_config(options.ugv_start, config);
        if options.ugv_planner == UgvPlanner::GridAstar {
            ugv = ugv.with_planner(scenario.arena.bounds());
        }
        Self {
            flight: FlightController::new(scenario.uav_path(), scenario.uav_start.position),
            detector: UavDetector::new(options.detector, truth),
            ugv,
            radio: RadioLink::new(&options.radio, options.seed),
            sightings: Vec::with_capacity(8),
            deliveries: Vec::with_capacity(8),
            last_uav: scenario.uav_start.position,
            uav_path_m: 0.0,
            arrivals: 0,
            last_arrival_s: None,
        }
    }

    /// One step: fly and look, report over the radio, deliver, drive the UGV.
    pub(super) fn step(
        &mut self,
        sh: &mut Shared,
        world: &mut World,
        t: f64,
        step: u64,
        pose: GroundPose,
        sensors: UgvSensors,
    ) {
        self.fly_and_report(sh, world, t, step);
        self.deliver(sh, t, step, pose.position);
        let cmd = self.ugv.step(&sensors);
        if let Some((target, why)) = self.ugv.take_abandoned() {
            sh.events.push(Event::TargetAbandoned {
                t,
                target,
                reason: why.into(),
            });
        }
        if self.ugv.targets_reached() > self.arrivals {
            self.arrivals = self.ugv.targets_reached();
            self.last_arrival_s = Some(t);
        }
        world.drive_ugv(cmd.left, cmd.right);
    }

    /// The UAV's sensors, camera and detector, its reports over the radio, and its flight
    /// controller's wrench.
    fn fly_and_report(&mut self, sh: &mut Shared, world: &mut World, t: f64, step: u64) {
        let st = world.uav_state().expect("uav_ugv has a UAV");
        let (roll, pitch, yaw) = st.rotation.euler_angles();
        let mut fs = FlightSensors {
            position: st.position.into(),
            rpy: [roll, pitch, yaw],
            rates: [st.body_rates.x, st.body_rates.y],
        };
        if sh.options.noise {
            for p in &mut fs.position {
                *p += sh.gauss(noise::UAV_GPS);
            }
            for a in &mut fs.rpy {
                *a += sh.gauss(noise::UAV_IMU);
            }
            for r in &mut fs.rates {
                *r += sh.gauss(noise::UAV_GYRO);
            }
        }
        // Camera (ground-truth pose: the gimbal is mechanically stabilised).
        let cam = crate::camera::down_camera_pose(&st.position, yaw);
        self.sightings.clear();
        self.detector
            .update(&cam, &sh.render_scene(world), &mut self.sightings);
        for s in &self.sightings {
            sh.tagged[s.victim] = true;
            let Some(p) = s.report else { continue };
            sh.detect(t, "uav", Some(s.victim), p);
            let msg = crate::radio::format_message(p[0], p[1]);
            self.radio.send(
                step,
                &msg,
                [st.position.x, st.position.y],
                crate::radio::RECEIVER_CHANNEL,
            );
            let text = msg.strip_suffix(b"\0").unwrap_or(&msg);
            sh.events.push(Event::MessageSent {
                t,
                text: String::from_utf8_lossy(text).into_owned(),
            });
        }
        let (f, tq, finished) = self.flight.step(&fs);
        if finished && sh.search_time_s.is_none() {
            sh.search_time_s = Some(t);
            self.ugv.search_finished();
        }
        world.apply_uav_wrench(f, tq);
    }

    /// Radio deliveries to the UGV at `ugv`.
    fn deliver(&mut self, sh: &mut Shared, t: f64, step: u64, ugv: [f64; 2]) {
        self.deliveries.clear();
        self.radio.deliver(step, ugv, &mut self.deliveries);
        for d in self.deliveries.drain(..) {
            match d {
                Delivery::Accepted { x, y, text } => {
                    self.ugv.receive(x, y);
                    sh.events.push(Event::MessageReceived { t, text });
                }
                Delivery::Rejected { text } => sh.events.push(Event::MessageRejected { t, text }),
                Delivery::Dropped => sh.events.push(Event::MessageRejected {
                    t,
                    text: "(lost)".into(),
                }),
            }
        }
    }

    /// After rapier's step: the UAV's path length.
    pub(super) fn record(&mut self, world: &World) {
        if let Some(st) = world.uav_state() {
            let p: [f64; 3] = st.position.into();
            self.uav_path_m += ((p[0] - self.last_uav[0]).powi(2)
                + (p[1] - self.last_uav[1]).powi(2)
                + (p[2] - self.last_uav[2]).powi(2))
            .sqrt();
            self.last_uav = p;
        }
    }

    /// `Some(controller_done_s)` once the UGV's controller is done for good: the search is
    /// over, nothing is in flight and the UGV is idle with nothing queued. Its end point is
    /// then its arrival at the last coordinate it received (`None` if it received none).
    pub(super) fn controller_done(&self, sh: &Shared) -> Option<Option<f64>> {
        let done = sh.search_time_s.is_some()
            && self.radio.in_flight() == 0
            && self.ugv.is_idle()
            && self.ugv.queued() == 0;
        done.then_some(self.last_arrival_s)
    }

    pub(super) fn uav_state_name(&self) -> &'static str {
        self.flight.follower.state_name()
    }

    pub(super) fn ugv_state_name(&self) -> &'static str {
        self.ugv.state_name()
    }

    pub(super) fn radio_stats(&self) -> RadioStats {
        self.radio.stats().clone()
    }

    pub(super) fn uav_path_m(&self) -> f64 {
        self.uav_path_m
    }

    pub(super) fn frame_parts(&self, world: &World) -> FrameParts {
        let camera: &DownCamera = self.detector.camera();
        let uav = world.uav_state().map(|st| {
            let (r, p, y) = st.rotation.euler_angles();
            UavFrame {
                position: st.position.into(),
                rpy: [r, p, y],
                waypoint: self.flight.follower.index(),
                state: self.flight.follower.state_name().into(),
                footprint_half: camera.footprint_half(st.position.z.max(0.0)),
            }
        });
        FrameParts {
            uav,
            ugv_state: self.ugv.state_name(),
            target: self.ugv.target(),
            detour: self.ugv.detour(),
            grid: None,
        }
    }
}

/// The SLAM UGV alone (`slam_ugv`).
pub(super) struct SlamTeam {
    slam: SlamController,
    camera: FrontCamera,
    /// Stored victims already recorded as detections.
    stored_seen: usize,
    /// Last camera answer (its owner, ground truth) and the pose it was computed at:
    /// victims are never tagged in this team, so an unmoved robot sees the same.
    camera_cache: Option<(GroundPose, Option<usize>)>,
    /// The victim in the window when the controller last began a spotting stop.
    sighting: Option<usize>,
    /// When the controller was done.
    done_at: Option<f64>,
    /// `spotting: ranged`: the last ranged estimate and the victim it was of. The victims
    /// do not move, so while the same victim fills the window its estimate is reused; it
    /// is computed afresh for a new victim and at the end of a spotting stop.
    ranged: Option<(usize, Option<[f64; 2]>)>,
}

impl SlamTeam {
    pub(super) fn new(scenario: &Scenario, options: &MissionOptions) -> Self {
        let config = SlamConfig {
            approach_max_distance: options.approach_limit_m,
            spotting: options.spotting,
            visit_order: options.visit_order,
            obstacle: obstacle_check(options),
            ..SlamConfig::default()
        };
        let mut slam = SlamController::with_config(
            &scenario.ugv_scan_path(),
            crate::mapping::OccupancyGrid::for_arena(&scenario.arena),
            options.seed,
            config,
        );
        if options.ugv_planner == UgvPlanner::GridAstar {
            slam = slam.with_planner(scenario.arena.bounds());
        }
        Self {
            slam,
            camera: FrontCamera::new(),
            stored_seen: 0,
            camera_cache: None,
            sighting: None,
            done_at: None,
            ranged: None,
        }
    }

    /// One step: the front camera looks, the controller steps, new stored victims are
    /// recorded as detections attributed to the victim seen at their sighting.
    pub(super) fn step(
        &mut self,
        sh: &mut Shared,
        world: &mut World,
        t: f64,
        pose: GroundPose,
        mut sensors: UgvSensors,
    ) {
        let owner = match self.camera_cache {
            Some((p, owner)) if p == pose => owner,
            _ => {
                let cam = self.camera.pose(pose.position, pose.heading);
                let owner = self.camera.look(&cam, &sh.render_scene(world));
                self.camera_cache = Some((pose, owner));
                owner
            }
        };
        sensors.camera_green = owner.is_some();
        if let (crate::mission::Spotting::Ranged, Some(victim)) = (sh.options.spotting, owner)
            && self.slam.wants_estimate()
        {
            sensors.camera_estimate = match self.ranged {
                Some((v, estimate)) if v == victim && !self.slam.spotting() => estimate,
                _ => {
                    let cam = self.camera.pose(pose.position, pose.heading);
                    let estimate =
                        self.camera
                            .ranged_estimate(&cam, &sh.render_scene(world), victim);
                    self.ranged = Some((victim, estimate));
                    estimate
                }
            };
        }
        let was_spotting = self.slam.spotting();
        let cmd = self.slam.step(&sensors);
        if !was_spotting && self.slam.spotting() {
            self.sighting = owner;
        }
        world.drive_ugv(cmd.left, cmd.right);
        if let Some((target, why)) = self.slam.take_abandoned() {
            sh.events.push(Event::TargetAbandoned {
                t,
                target,
                reason: why.into(),
            });
        }
        let stored = self.slam.stored_victims();
        while self.stored_seen < stored.len() {
            let p = stored[self.stored_seen].estimate;
            self.stored_seen += 1;
            sh.detect(t, "ugv", self.sighting, p);
        }
        if self.slam.scan_finished() && sh.search_time_s.is_none() {
            sh.search_time_s = Some(t);
        }
    }

    /// `Some(controller_done_s)` once the SLAM controller is done.
    pub(super) fn controller_done(&mut self, t: f64) -> Option<Option<f64>> {
        if self.slam.done() {
            self.done_at.get_or_insert(t);
        }
        self.done_at.map(Some)
    }

    pub(super) fn ugv_state_name(&self) -> &'static str {
        self.slam.state_name()
    }

    pub(super) fn frame_parts(&self, with_grid: bool) -> FrameParts {
        FrameParts {
            uav: None,
            ugv_state: self.slam.state_name(),
            target: self.slam.target(),
            detour: self.slam.detour(),
            grid: with_grid.then(|| self.slam.grid().to_frame()),
        }
    }
}
