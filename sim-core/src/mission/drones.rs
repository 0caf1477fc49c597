//! The air side of a team with drones ([`Drones`]): k quadrotors flying their strips of the
//! coverage path, each with its downward camera, detector, radio to the ground robots and
//! battery (the endurance model: returns, swaps, the check that a path is in reach).

use super::disturbance::CameraStream;
use super::sensor_noise::kept;
use super::teams::{robot_name, robot_seed};
use super::{Event, MissionError, MissionOptions, RadioStats, Shared, UavFrame, noise};
use crate::camera::DownCamera;
use crate::detection::{Sighting, UavDetector};
use crate::radio::{Delivery, RadioLink};
use crate::scenario::{Pose3, Scenario};
use crate::uav::endurance::{BatteryCycle, Command, Transition};
use crate::uav::{FlightController, FlightSensors, UavFlight};
use crate::world::World;

/// One quadrotor of a drone team.
struct Uav {
    flight: FlightController,
    detector: UavDetector,
    last: [f64; 3],
    path_m: f64,
    /// Its strip is flown.
    done: bool,
    /// Victims it reported first.
    victims: u32,
    /// Its battery (`None`: `endurance: "none"`, unlimited).
    battery: Option<BatteryCycle>,
}

/// Where a UAV taking off at `start` lands for a battery swap: over the centre of the box
/// it took off from (the take-off pad; its start may be near the pad's edge, and a
/// landing is only as precise as the hover under gusts), at the start's height; else
/// its start.
pub(super) fn landing_point(scenario: &Scenario, start: [f64; 3]) -> [f64; 3] {
    scenario
        .obstacles
        .iter()
        .find_map(|o| match o {
            crate::scenario::Obstacle::Box(b)
                if crate::scenario::fleet::on_box(b, [start[0], start[1]])
                    && start[2] > b.position[2] =>
            {
                Some([b.position[0], b.position[1], start[2]])
            }
            _ => None,
        })
        .unwrap_or(start)
}

/// Each UAV's path: its strip of the coverage path (the whole path for one).
pub(super) fn uav_paths(scenario: &Scenario, uav_starts: &[Pose3]) -> Vec<Vec<[f64; 3]>> {
    if uav_starts.len() == 1 {
        vec![scenario.uav_path()]
    } else {
        crate::scenario::fleet::uav_paths(scenario, uav_starts)
    }
}

/// The air side of a team with drones: k quadrotors flying their strips, detecting, and
/// radioing each victim's coordinates (`"X, Y\0"`, channel 1) to every ground robot's own
/// receiver. The drone-guided team ([`DroneTeam`]) and the drone team whose ground robots
/// explore ([`super::drone_explorer_team::DroneExplorerTeam`]) both fly it.
pub(super) struct Drones {
    uavs: Vec<Uav>,
    /// Per UGV: the UAVs' reports to it.
    links: Vec<RadioLink>,
    /// Reports and events carry robot names (a team of several robots).
    pub(super) named: bool,
    /// This step's sightings (reused buffer).
    sightings: Vec<Sighting>,
    /// This step's deliveries (reused buffer).
    deliveries: Vec<Delivery>,
    /// How the UAVs follow their paths (`MissionOptions::uav_flight`).
    flight: UavFlight,
}

impl Drones {
    /// The quadrotors at `uav_starts` (each its strip of the coverage path; the whole path
    /// for one) and one report receiver per ground robot (`ugvs` of them), seeded as the
    /// drone-guided team's always were. Reports and events carry robot names in a team
    /// of several robots of either kind.
    pub(super) fn new(
        scenario: &Scenario,
        options: &MissionOptions,
        truth: &[[f64; 2]],
        uav_starts: &[Pose3],
        ugvs: usize,
    ) -> Self {
        let named = uav_starts.len() > 1 || ugvs > 1;
        let paths = uav_paths(scenario, uav_starts);
        let uavs = uav_starts
            .iter()
            .zip(paths)
            .enumerate()
            .map(|(i, (start, path))| Uav {
                done: path.is_empty(),
                flight: FlightController::new(path, start.position),
                detector: UavDetector::new(options.detector, truth.to_vec()).with_pixel_noise(
                    options.field_noise.camera_noise(
                        options.seed,
                        options.noise,
                        CameraStream::Uav(i),
                    ),
                ),
                last: start.position,
                path_m: 0.0,
                victims: 0,
                battery: options
                    .endurance
                    .battery()
                    .map(|b| BatteryCycle::new(b, landing_point(scenario, start.position))),
            })
            .collect();
        let links = (0..ugvs)
            .map(|i| RadioLink::new(&options.radio, robot_seed(options.seed, i)))
            .collect();
        Self {
            uavs,
            links,
            named,
            sightings: Vec::with_capacity(8),
            deliveries: Vec::with_capacity(8),
            flight: options.uav_flight,
        }
    }

    /// Every UAV flies, looks and reports (in id order). `true` on the step the last
    /// strip is flown: the search is over (`sh.search_time_s` is set then).
    pub(super) fn fly(&mut self, sh: &mut Shared, world: &mut World, t: f64, step: u64) -> bool {
        let mut finished = false;
        for i in 0..self.uavs.len() {
            finished |= self.fly_and_report(sh, world, t, step, i);
        }
        finished
    }

    /// UAV `i`'s sensors, camera and detector, its reports over the radio to every UGV,
    /// and its flight controller's wrench; `true` if the search ended with it.
    fn fly_and_report(
        &mut self,
        sh: &mut Shared,
        world: &mut World,
        t: f64,
        step: u64,
        i: usize,
    ) -> bool {
        let Some(st) = world.uav_state_of(i) else {
            return false;
        };
        let mut fs = FlightSensors::exact(&st);
        // The camera's yaw is the airframe's own (before the inertial unit's noise).
        let yaw = fs.rpy[2];
        if sh.options.noise {
            // A switched-off source still draws (`sensor_noise.rs`).
            let on = sh.options.sensor_noise;
            for p in &mut fs.position {
                *p += kept(on.gps, sh.gauss(noise::UAV_GPS));
            }
            for a in &mut fs.rpy {
                *a += kept(on.imu, sh.gauss(noise::UAV_IMU));
            }
            for r in &mut fs.rates {
                *r += kept(on.imu, sh.gauss(noise::UAV_GYRO));
            }
        }
        let uav = &mut self.uavs[i];
        // Camera (ground-truth pose: the gimbal is mechanically stabilised); off on the
        // pad with the motors off.
        let cam = crate::camera::down_camera_pose(&st.position, yaw);
        self.sightings.clear();
        if !uav.battery.as_ref().is_some_and(BatteryCycle::grounded) {
            uav.detector
                .update(&cam, &sh.render_scene(world), &mut self.sightings);
        }
        for s in &self.sightings {
            sh.tagged[s.victim] = true;
            let Some(p) = s.report else { continue };
            if sh.tracks[s.victim].detected_at_s.is_none() {
                uav.victims += 1;
            }
            sh.detect(t, "uav", Some(s.victim), p);
            let msg = crate::radio::format_message(p[0], p[1]);
            for link in &mut self.links {
                link.send(
                    step,
                    &msg,
                    [st.position.x, st.position.y],
                    crate::radio::RECEIVER_CHANNEL,
                );
            }
            let text = msg.strip_suffix(b"\0").unwrap_or(&msg);
            sh.events.push(Event::MessageSent {
                t,
                text: String::from_utf8_lossy(text).into_owned(),
                robot: self.named.then(|| robot_name("uav", i)),
            });
        }
        let command = match &mut uav.battery {
            None => Command::Follow,
            Some(battery) => {
                let target = (!uav.done).then(|| uav.flight.follower.target());
                let (command, transition) = battery.step(fs.position, target);
                if let Some(tr) = transition {
                    let robot = self.named.then(|| robot_name("uav", i));
                    sh.events
                        .push(battery_event(tr, t, battery, fs.position, robot));
                }
                command
            }
        };
        let (f, tq) = match command {
            Command::Follow => {
                let (f, tq, finished) = uav.flight.follow(self.flight, &fs, st.velocity.into());
                if finished {
                    uav.done = true;
                }
                (f, tq)
            }
            Command::FlyTo(target) => uav.flight.fly_to(target, &fs, st.velocity.into()),
            Command::MotorsOff => {
                // On the pad: the airframe rests on its legs, the wind does not move it.
                world.set_uav_gust(i, None);
                uav.flight.motors_off()
            }
        };
        let mut search_ended = false;
        if sh.search_time_s.is_none() && self.uavs.iter().all(|u| u.done) {
            sh.search_time_s = Some(t);
            search_ended = true;
        }
        world.apply_uav_wrench_of(i, f, tq);
        search_ended
    }

    /// The UAVs' reports due at `step` for UGV `i` at `at`: each accepted one is handed to
    /// `accept`, and every delivery logged under `robot` (the receiver's name, `None` in a
    /// team of one of each).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn deliver(
        &mut self,
        sh: &mut Shared,
        t: f64,
        step: u64,
        i: usize,
        at: [f64; 2],
        robot: impl Fn() -> Option<String>,
        mut accept: impl FnMut([f64; 2]),
    ) {
        self.deliveries.clear();
        self.links[i].deliver(step, at, &mut self.deliveries);
        for d in self.deliveries.drain(..) {
            match d {
                Delivery::Accepted { x, y, text } => {
                    accept([x, y]);
                    sh.events.push(Event::MessageReceived {
                        t,
                        text,
                        robot: robot(),
                    });
                }
                Delivery::Rejected { text } => sh.events.push(Event::MessageRejected {
                    t,
                    text,
                    robot: robot(),
                }),
                Delivery::Dropped => sh.events.push(Event::MessageRejected {
                    t,
                    text: "(lost)".into(),
                    robot: robot(),
                }),
            }
        }
    }

    /// Reports and events carry robot names.
    pub(super) fn named(&self) -> bool {
        self.named
    }

    /// Reports still on their way to UGV `i`.
    pub(super) fn in_flight(&self, i: usize) -> usize {
        self.links[i].in_flight()
    }

    /// After rapier's step: the UAVs' path lengths.
    pub(super) fn record(&mut self, world: &World) {
        for (i, uav) in self.uavs.iter_mut().enumerate() {
            if let Some(st) = world.uav_state_of(i) {
                let p: [f64; 3] = st.position.into();
                uav.path_m += ((p[0] - uav.last[0]).powi(2)
                    + (p[1] - uav.last[1]).powi(2)
                    + (p[2] - uav.last[2]).powi(2))
                .sqrt();
                uav.last = p;
            }
        }
    }

    /// UAV `i`'s state: its battery cycle's phase off its path, else the follower's.
    pub(super) fn uav_state_name(&self, i: usize) -> &'static str {
        let uav = &self.uavs[i];
        uav.battery
            .as_ref()
            .and_then(BatteryCycle::state_name)
            .unwrap_or_else(|| uav.flight.follower.state_name())
    }

    /// What UAV `i`'s batteries did (`None`: unlimited).
    pub(super) fn uav_battery(&self, i: usize) -> Option<super::BatterySummary> {
        self.uavs[i]
            .battery
            .as_ref()
            .map(|b| super::BatterySummary {
                swaps: b.swaps(),
                batteries: b.swaps() + 1,
                pad_s: b.pad_s(),
                min_soc: b.min_soc(),
                soc: b.soc(),
            })
    }

    /// UAV `i` is flying its strip.
    pub(super) fn uav_busy(&self, i: usize) -> bool {
        !self.uavs[i].done
    }

    /// Victims UAV `i` reported first, and its path length, m.
    pub(super) fn uav_figures(&self, i: usize) -> (u32, f64) {
        (self.uavs[i].victims, self.uavs[i].path_m)
    }

    /// The reports' counters, summed over the receiving UGVs.
    pub(super) fn report_stats(&self) -> RadioStats {
        let mut reports = RadioStats::default();
        for link in &self.links {
            reports.add(link.stats());
        }
        reports
    }

    pub(super) fn uav_path_m(&self) -> f64 {
        self.uavs.iter().map(|u| u.path_m).sum()
    }

    /// The UAVs as frames.
    pub(super) fn frames(&self, world: &World) -> Vec<UavFrame> {
        self.uavs
            .iter()
            .enumerate()
            .filter_map(|(i, uav)| {
                let camera: &DownCamera = uav.detector.camera();
                world.uav_state_of(i).map(|st| {
                    let (r, p, y) = st.rotation.euler_angles();
                    UavFrame {
                        position: st.position.into(),
                        rpy: [r, p, y],
                        waypoint: uav.flight.follower.index(),
                        state: self.uav_state_name(i).into(),
                        footprint_half: camera.footprint_half(st.position.z.max(0.0)),
                        battery: uav.battery.as_ref().map(BatteryCycle::soc),
                    }
                })
            })
            .collect()
    }
}

/// The event of a battery cycle's transition at `t`, the UAV at `p`.
fn battery_event(
    tr: Transition,
    t: f64,
    battery: &BatteryCycle,
    p: [f64; 3],
    robot: Option<String>,
) -> Event {
    match tr {
        Transition::LowReturn => Event::BatteryLowReturn {
            t,
            battery: battery.soc(),
            position: p,
            robot,
        },
        Transition::LandedForSwap => Event::LandedForSwap {
            t,
            battery: battery.soc(),
            robot,
        },
        Transition::SwapDone => Event::SwapDone {
            t,
            swaps: battery.swaps(),
            robot,
        },
    }
}

/// Can every UAV of `options.team` fly its path on `options.endurance`'s battery on
/// `scenario`? `Err` naming `endurance.flight_s` when a waypoint is too far to reach on a
/// fresh battery and come back with the reserve left ([`crate::uav::endurance::check_path`]);
/// `Ok` with no battery or no UAV. [`Mission::new`] checks it; a service checks it before
/// it accepts a mission.
///
/// ```
/// use sim_core::{Battery, Endurance, MissionOptions};
/// let s = sim_core::scenario::builtin("scenario-1").unwrap();
/// let short = Endurance::Battery(Battery { flight_s: 20.0, ..Battery::MAVIC_2_PRO });
/// let o = MissionOptions { endurance: short, ..Default::default() };
/// let e = sim_core::mission::endurance_fits(&s, &o).unwrap_err();
/// assert!(e.to_string().starts_with("endurance.flight_s: "), "{e}");
/// assert!(sim_core::mission::endurance_fits(&s, &MissionOptions::default()).is_ok());
/// ```
pub fn endurance_fits(scenario: &Scenario, options: &MissionOptions) -> Result<(), MissionError> {
    let team = options.team;
    if options.endurance.battery().is_none() || !team.has_uavs() {
        return Ok(());
    }
    let uav_starts = if team.is_single() {
        vec![scenario.uav_start.clone()]
    } else {
        // No room to start the team is the team's error, reported by `Mission::new`.
        let Some((uavs, _)) = crate::scenario::fleet::start_poses(
            scenario,
            usize::from(team.uavs),
            usize::from(team.ugvs),
        ) else {
            return Ok(());
        };
        uavs
    };
    check_endurance(scenario, options, &uav_starts)
}

/// [`endurance_fits`] for the UAVs starting at `uav_starts`.
pub(super) fn check_endurance(
    scenario: &Scenario,
    options: &MissionOptions,
    uav_starts: &[crate::scenario::Pose3],
) -> Result<(), MissionError> {
    let Some(battery) = options.endurance.battery() else {
        return Ok(());
    };
    if uav_starts.is_empty() {
        return Ok(());
    }
    for (i, (start, path)) in uav_starts
        .iter()
        .zip(uav_paths(scenario, uav_starts))
        .enumerate()
    {
        let pad = landing_point(scenario, start.position);
        crate::uav::endurance::check_path(&battery, pad, &path).map_err(|m| {
            let who = if uav_starts.len() > 1 {
                format!("{}: ", robot_name("uav", i))
            } else {
                String::new()
            };
            MissionError::Option(
                "endurance.flight_s".into(),
                format!("{who}{m} (scenario '{}')", scenario.name),
            )
        })?;
    }
    Ok(())
}
