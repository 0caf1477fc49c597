//! The two kinds of team as agent types, each with its own step: [`DroneTeam`] (k
//! quadrotors searching their strips, detection, the channel-1 radio and m drone-guided
//! UGVs that agree over the radio who goes where) and [`SlamTeam`] (m SLAM UGVs, each with
//! its front camera, scanning their strips). A step is handed the world, the shared
//! record ([`Shared`]: the victims' ground truth, tags, event log, noise) and the UGVs'
//! poses and sensor readings. With one robot of each kind they are the study's two teams,
//! step for step (the claims protocol runs only between two or more ground robots).

use super::disturbance::CameraStream;
use super::drones::Drones;
use super::ground::{GroundRobot, GroundTeam};
use super::{Event, MissionOptions, RadioStats, Shared, UavFrame, UgvPlanner, UgvStart};
use crate::camera::{FrontCamera, PixelNoise};
use crate::claims::{Allocator, Order, PEER_CHANNEL, PeerKind};
use crate::radio::RadioLink;
use crate::scenario::{Pose2, Pose3, Scenario};
use crate::ugv::{
    DroneGuidedConfig, DroneGuidedController, FrontObstacleCheck, SlamConfig, SlamController,
    UgvSensors,
};
use crate::world::{GroundPose, World};

/// The team-specific parts of a frame.
pub(super) struct FrameParts {
    pub(super) uavs: Vec<UavFrame>,
    pub(super) ugvs: Vec<UgvParts>,
    pub(super) grid: Option<super::GridFrame>,
}

/// One UGV's controller-side frame parts.
pub(super) struct UgvParts {
    pub(super) state: &'static str,
    pub(super) target: Option<[f64; 2]>,
    pub(super) detour: Option<[f64; 2]>,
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

/// The name of robot `i` of a kind (`uav`, `uav1`, …).
pub(super) fn robot_name(kind: &str, i: usize) -> String {
    if i == 0 {
        kind.to_string()
    } else {
        format!("{kind}{i}")
    }
}

/// The seed of robot `i`'s own random stream from the mission's: robot 0 keeps the
/// mission's own, so a one-robot team draws exactly what it always drew.
pub(super) fn robot_seed(seed: u64, i: usize) -> u64 {
    if i == 0 {
        seed
    } else {
        seed ^ (0x9e37_79b9_7f4a_7c15u64.wrapping_mul(i as u64))
    }
}

/// A message one ground robot broadcasts to the others.
pub(super) struct Broadcast {
    pub(super) from: usize,
    pub(super) at: [f64; 2],
    pub(super) bytes: Vec<u8>,
}

/// Deliver `from`'s broadcasts into every other robot's peer link.
pub(super) fn broadcast(
    sh: &mut Shared,
    t: f64,
    step: u64,
    out: &mut Vec<Broadcast>,
    names: &[String],
    peers: &mut [&mut RadioLink],
) {
    for b in out.drain(..) {
        for (j, link) in peers.iter_mut().enumerate() {
            if j != b.from {
                link.send(step, &b.bytes, b.at, PEER_CHANNEL);
            }
        }
        let text = b.bytes.strip_suffix(b"\0").unwrap_or(&b.bytes);
        sh.events.push(Event::MessageSent {
            t,
            text: String::from_utf8_lossy(text).into_owned(),
            robot: Some(names[b.from].clone()),
        });
    }
}

/// Deliver the teammates' messages due at `step` on `peer` to a robot at `at`: each one
/// parsed is handed to `hear`, and logged (lost ones as `(lost)`) under the robot's name.
#[allow(clippy::too_many_arguments)]
pub(super) fn hear_peers(
    sh: &mut Shared,
    t: f64,
    step: u64,
    peer: &mut RadioLink,
    at: [f64; 2],
    name: &str,
    raw: &mut Vec<Option<Vec<u8>>>,
    mut hear: impl FnMut(&crate::claims::PeerMessage),
) {
    raw.clear();
    peer.deliver_raw(step, at, raw);
    for d in raw.drain(..) {
        let robot = Some(name.to_string());
        match d {
            Some(bytes) => {
                if let Some(m) = crate::claims::parse_peer(&bytes) {
                    hear(&m);
                }
                let body = bytes.strip_suffix(b"\0").unwrap_or(&bytes);
                sh.events.push(Event::MessageReceived {
                    t,
                    text: String::from_utf8_lossy(body).into_owned(),
                    robot,
                });
            }
            None => sh.events.push(Event::MessageRejected {
                t,
                text: "(lost)".into(),
                robot,
            }),
        }
    }
}

/// One drone-guided ground robot.
struct DroneUgv {
    ctl: DroneGuidedController,
    /// Its teammates' messages to it (teams of several UGVs).
    peer: RadioLink,
    /// Who goes where (teams of several UGVs).
    alloc: Option<Allocator>,
    /// Arrivals of its controller seen so far.
    arrivals: usize,
}

/// Quadrotors + drone-guided UGVs (`uav_ugv` and its larger compositions).
pub(super) struct DroneTeam {
    drones: Drones,
    ugvs: Vec<DroneUgv>,
    names: Vec<String>,
    start: UgvStart,
    raw: Vec<Option<Vec<u8>>>,
    outbox: Vec<Broadcast>,
    /// The time of the last arrival of any UGV's controller.
    last_arrival_s: Option<f64>,
    /// Per UGV arrival this step: the target it reached.
    arrived_at: Vec<Option<[f64; 2]>>,
}

impl DroneTeam {
    pub(super) fn new(
        scenario: &Scenario,
        options: &MissionOptions,
        truth: &[[f64; 2]],
        uav_starts: &[Pose3],
        ugv_starts: &[Pose2],
    ) -> Self {
        let config = DroneGuidedConfig {
            obstacle: obstacle_check(options),
            visit_order: options.visit_order,
            ..DroneGuidedConfig::default()
        };
        let several = ugv_starts.len() > 1;
        let ugvs = (0..ugv_starts.len())
            .map(|i| {
                let mut ctl = DroneGuidedController::with_config(options.ugv_start, config);
                if options.ugv_planner == UgvPlanner::GridAstar {
                    ctl = ctl.with_planner(scenario.arena.bounds());
                }
                DroneUgv {
                    ctl,
                    peer: peer_link(options, i),
                    alloc: several.then(|| Allocator::new(i as u8, options.visit_order)),
                    arrivals: 0,
                }
            })
            .collect();
        Self {
            drones: Drones::new(scenario, options, truth, uav_starts, ugv_starts.len()),
            ugvs,
            names: (0..ugv_starts.len())
                .map(|i| robot_name("ugv", i))
                .collect(),
            start: options.ugv_start,
            raw: Vec::with_capacity(8),
            outbox: Vec::new(),
            last_arrival_s: None,
            arrived_at: vec![None; ugv_starts.len()],
        }
    }

    /// The UAVs.
    pub(super) fn drones(&self) -> &Drones {
        &self.drones
    }

    /// One step: fly and look, report over the radio, deliver, allocate, drive the UGVs.
    pub(super) fn step(
        &mut self,
        sh: &mut Shared,
        world: &mut World,
        t: f64,
        step: u64,
        poses: &[GroundPose],
        sensors: &[UgvSensors],
    ) {
        if self.drones.fly(sh, world, t, step) {
            for g in &mut self.ugvs {
                g.ctl.search_finished();
            }
        }
        let search_over = sh.search_time_s.is_some();
        for (i, (pose, sensors)) in poses.iter().zip(sensors).enumerate() {
            self.deliver(sh, t, step, i, pose.position);
            let g = &mut self.ugvs[i];
            if let Some(alloc) = &mut g.alloc {
                let free = g.ctl.is_idle() && g.ctl.queued() == 0;
                let may_leave = self.start == UgvStart::OnReport || search_over;
                match alloc.step(step, sensors.position, free, may_leave) {
                    Order::Carry => {}
                    Order::Go([x, y]) => g.ctl.receive(x, y),
                    Order::Drop => g.ctl.cancel_target(),
                }
            }
            let before = g.ctl.target();
            let cmd = g.ctl.step(sensors);
            if let Some((target, why)) = g.ctl.take_abandoned() {
                sh.events.push(Event::TargetAbandoned {
                    t,
                    target,
                    reason: why.into(),
                });
            }
            self.arrived_at[i] = None;
            if g.ctl.targets_reached() > g.arrivals {
                g.arrivals = g.ctl.targets_reached();
                self.last_arrival_s = Some(t);
                self.arrived_at[i] = before;
                if let Some(alloc) = &mut g.alloc {
                    alloc.arrived();
                }
            }
            if let Some(alloc) = &mut g.alloc {
                self.outbox.extend(alloc.outbox().map(|bytes| Broadcast {
                    from: i,
                    at: pose.position,
                    bytes,
                }));
            }
            world.drive_ugv_of(i, cmd.left, cmd.right);
        }
        if !self.outbox.is_empty() {
            let mut peers: Vec<&mut RadioLink> =
                self.ugvs.iter_mut().map(|g| &mut g.peer).collect();
            broadcast(sh, t, step, &mut self.outbox, &self.names, &mut peers);
        }
    }

    /// Radio deliveries to UGV `i` at `at`: the UAVs' reports, then its teammates'
    /// messages.
    fn deliver(&mut self, sh: &mut Shared, t: f64, step: u64, i: usize, at: [f64; 2]) {
        // The receiver's name, made only for an event (no allocation on a quiet step).
        let (named, names) = (self.drones.named, &self.names);
        let robot = || named.then(|| names[i].clone());
        let g = &mut self.ugvs[i];
        self.drones
            .deliver(sh, t, step, i, at, robot, |p| match &mut g.alloc {
                Some(alloc) => alloc.report(p),
                None => g.ctl.receive(p[0], p[1]),
            });
        let Some(alloc) = &mut g.alloc else { return };
        hear_peers(
            sh,
            t,
            step,
            &mut g.peer,
            at,
            &names[i],
            &mut self.raw,
            |m| alloc.hear(m, step),
        );
    }

    /// After rapier's step: the UAVs' path lengths.
    pub(super) fn record(&mut self, world: &World) {
        self.drones.record(world);
    }

    /// `Some(controller_done_s)` once the UGVs' controllers are done for good: the search
    /// is over, nothing is in flight and every UGV is idle with nothing queued and nothing
    /// left to claim. Its end point is then the last arrival of any of them at a coordinate
    /// it received (`None` if none ever arrived).
    pub(super) fn controller_done(&self, sh: &Shared) -> Option<Option<f64>> {
        let done = sh.search_time_s.is_some()
            && self.ugvs.iter().enumerate().all(|(i, g)| {
                self.drones.in_flight(i) == 0
                    && g.peer.in_flight() == 0
                    && g.ctl.is_idle()
                    && g.ctl.queued() == 0
                    && g.alloc.as_ref().is_none_or(Allocator::settled)
            });
        done.then_some(self.last_arrival_s)
    }

    /// The target UGV `i`'s controller reached this step, if it reached one.
    pub(super) fn arrival(&self, i: usize) -> Option<[f64; 2]> {
        self.arrived_at[i]
    }

    pub(super) fn ugv_state_name(&self, i: usize) -> &'static str {
        self.ugvs[i].ctl.state_name()
    }

    /// UGV `i` has a target.
    pub(super) fn ugv_busy(&self, i: usize) -> bool {
        self.ugvs[i].ctl.target().is_some()
    }

    /// The UAV reports' counters (summed over the receiving UGVs) and the ground robots'
    /// own.
    pub(super) fn radio_stats(&self) -> (RadioStats, RadioStats) {
        let mut peers = RadioStats::default();
        for g in &self.ugvs {
            peers.add(g.peer.stats());
        }
        (self.drones.report_stats(), peers)
    }

    pub(super) fn frame_parts(&self, world: &World) -> FrameParts {
        FrameParts {
            uavs: self.drones.frames(world),
            ugvs: self
                .ugvs
                .iter()
                .map(|g| UgvParts {
                    state: g.ctl.state_name(),
                    target: g.ctl.target(),
                    detour: g.ctl.detour(),
                })
                .collect(),
            grid: None,
        }
    }
}

/// Ground robot `i`'s receiver of its teammates' messages (channel 2), seeded from its own
/// stream as every team's always was.
pub(super) fn peer_link(options: &MissionOptions, i: usize) -> RadioLink {
    RadioLink::new(
        &options.radio,
        robot_seed(options.seed, i) ^ 0x7065_6572_0000_0003,
    )
    .listening_on(PEER_CHANNEL)
}

/// One SLAM ground robot.
pub(super) struct SlamUgv {
    slam: SlamController,
    camera: FrontCamera,
    /// Stored victims already recorded as detections.
    stored_seen: usize,
    /// Last camera answer (its owner, ground truth) and the pose it was computed at:
    /// victims are never tagged in this team, so an unmoved robot sees the same.
    camera_cache: Option<(GroundPose, Option<usize>)>,
    /// Camera pixel noise (`field_noise.camera`): a new image every step, so no cache.
    noise: Option<PixelNoise>,
    /// The victim in the window when the controller last began a spotting stop.
    sighting: Option<usize>,
    /// `spotting: ranged`: the last ranged estimate and the victim it was of. The victims
    /// do not move, so while the same victim fills the window its estimate is reused; it
    /// is computed afresh for a new victim and at the end of a spotting stop.
    ranged: Option<(usize, Option<[f64; 2]>)>,
    /// Its teammates' `SEEN` messages (teams of several sharing sightings).
    peer: RadioLink,
}

impl GroundRobot for SlamUgv {
    fn done(&self) -> bool {
        self.slam.done()
    }
    fn state_name(&self) -> &'static str {
        self.slam.state_name()
    }
    fn peer(&self) -> &RadioLink {
        &self.peer
    }
}

impl GroundTeam for SlamTeam {
    type Robot = SlamUgv;
    fn robots(&self) -> &[SlamUgv] {
        &self.ugvs
    }
    fn done_at(&mut self) -> &mut Option<f64> {
        &mut self.done_at
    }
}

/// SLAM UGVs alone (`slam_ugv` and its larger compositions).
pub(super) struct SlamTeam {
    ugvs: Vec<SlamUgv>,
    names: Vec<String>,
    /// Share sightings over the radio (several robots and `share_sightings`).
    share: bool,
    /// When every controller was done.
    done_at: Option<f64>,
    raw: Vec<Option<Vec<u8>>>,
    outbox: Vec<Broadcast>,
}

impl SlamTeam {
    pub(super) fn new(scenario: &Scenario, options: &MissionOptions, starts: &[Pose2]) -> Self {
        let config = SlamConfig {
            approach_max_distance: options.approach_limit_m,
            spotting: options.spotting,
            visit_order: options.visit_order,
            obstacle: obstacle_check(options),
            ..SlamConfig::default()
        };
        let paths = crate::scenario::fleet::ugv_scan_paths(scenario, starts);
        let ugvs = paths
            .iter()
            .enumerate()
            .map(|(i, path)| {
                let seed = robot_seed(options.seed, i);
                let mut slam = SlamController::with_config(
                    path,
                    crate::mapping::OccupancyGrid::for_arena(&scenario.arena),
                    seed,
                    config,
                );
                if options.ugv_planner == UgvPlanner::GridAstar {
                    slam = slam.with_planner(scenario.arena.bounds());
                }
                SlamUgv {
                    slam,
                    camera: FrontCamera::new(),
                    stored_seen: 0,
                    camera_cache: None,
                    noise: options.field_noise.camera_noise(
                        options.seed,
                        options.noise,
                        CameraStream::Ugv(i),
                    ),
                    sighting: None,
                    ranged: None,
                    peer: peer_link(options, i),
                }
            })
            .collect();
        Self {
            ugvs,
            names: (0..starts.len()).map(|i| robot_name("ugv", i)).collect(),
            share: starts.len() > 1 && options.share_sightings,
            done_at: None,
            raw: Vec::new(),
            outbox: Vec::new(),
        }
    }

    /// One step of every robot: its teammates' sightings arrive, the front camera looks,
    /// the controller steps, new stored victims are recorded as detections attributed to
    /// the victim seen at their sighting (and radioed when sharing).
    pub(super) fn step(
        &mut self,
        sh: &mut Shared,
        world: &mut World,
        t: f64,
        step: u64,
        poses: &[GroundPose],
        sensors: &[UgvSensors],
    ) {
        for (i, (&pose, &sensors)) in poses.iter().zip(sensors).enumerate() {
            if self.share {
                self.hear(sh, t, step, i, pose.position);
            }
            let g = &mut self.ugvs[i];
            g.camera.set_noise(g.noise.map(|n| n.frame(step)));
            self.step_one(sh, world, t, i, pose, sensors);
        }
        if sh.search_time_s.is_none() && self.ugvs.iter().all(|g| g.slam.scan_finished()) {
            sh.search_time_s = Some(t);
        }
        if !self.outbox.is_empty() {
            let mut peers: Vec<&mut RadioLink> =
                self.ugvs.iter_mut().map(|g| &mut g.peer).collect();
            broadcast(sh, t, step, &mut self.outbox, &self.names, &mut peers);
        }
    }

    fn hear(&mut self, sh: &mut Shared, t: f64, step: u64, i: usize, at: [f64; 2]) {
        let g = &mut self.ugvs[i];
        hear_peers(
            sh,
            t,
            step,
            &mut g.peer,
            at,
            &self.names[i],
            &mut self.raw,
            |m| {
                if m.kind == PeerKind::Seen {
                    g.slam.add_shared(m.at);
                }
            },
        );
    }

    fn step_one(
        &mut self,
        sh: &mut Shared,
        world: &mut World,
        t: f64,
        i: usize,
        pose: GroundPose,
        mut sensors: UgvSensors,
    ) {
        let g = &mut self.ugvs[i];
        // A state that does not read the camera skips the look (`wants_camera`); a
        // noise-free image from the same pose is the same image.
        let owner = match g.camera_cache {
            _ if !g.slam.wants_camera() => None,
            Some((p, owner)) if p == pose && g.noise.is_none() => owner,
            _ => {
                let cam = g.camera.pose(pose.position, pose.heading);
                let owner = g.camera.look(&cam, &sh.render_scene(world));
                g.camera_cache = Some((pose, owner));
                owner
            }
        };
        sensors.camera_green = owner.is_some();
        if let (crate::mission::Spotting::Ranged, Some(victim)) = (sh.options.spotting, owner)
            && g.slam.wants_estimate()
        {
            sensors.camera_estimate = match g.ranged {
                Some((v, estimate)) if v == victim && !g.slam.spotting() => estimate,
                _ => {
                    let cam = g.camera.pose(pose.position, pose.heading);
                    let estimate = g
                        .camera
                        .ranged_estimate(&cam, &sh.render_scene(world), victim);
                    g.ranged = Some((victim, estimate));
                    estimate
                }
            };
        }
        let was_spotting = g.slam.spotting();
        let cmd = g.slam.step(&sensors);
        if !was_spotting && g.slam.spotting() {
            g.sighting = owner;
        }
        world.drive_ugv_of(i, cmd.left, cmd.right);
        if let Some((target, why)) = g.slam.take_abandoned() {
            sh.events.push(Event::TargetAbandoned {
                t,
                target,
                reason: why.into(),
            });
        }
        let stored = g.slam.stored_victims();
        while g.stored_seen < stored.len() {
            let p = stored[g.stored_seen].estimate;
            g.stored_seen += 1;
            sh.detect(t, "ugv", g.sighting, p);
            if self.share {
                self.outbox.push(Broadcast {
                    from: i,
                    at: pose.position,
                    bytes: crate::claims::format_peer(PeerKind::Seen, i as u8, p),
                });
            }
        }
    }

    pub(super) fn frame_parts(&self, with_grid: bool) -> FrameParts {
        FrameParts {
            uavs: Vec::new(),
            ugvs: self
                .ugvs
                .iter()
                .map(|g| UgvParts {
                    state: g.slam.state_name(),
                    target: g.slam.target(),
                    detour: g.slam.detour(),
                })
                .collect(),
            // The map of robot 0 (each robot keeps its own).
            grid: with_grid.then(|| self.ugvs[0].slam.grid().to_frame()),
        }
    }
}
