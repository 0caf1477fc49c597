//! The SLAM ground robot (SPEC §5.2): a lawn-mower scan that builds an occupancy grid
//! from the IR rays and spots victims with the front camera, then a revisit of every
//! stored victim.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{
    DriveLaw, FrontObstacleCheck, TrackCommand, UgvSensors, dist, ir_front, normalize_angle,
};
use crate::ir;
use crate::mapping::OccupancyGrid;

/// Parameters of the SLAM controller; defaults are the spec's (or, where it is silent,
/// the choice documented on the field).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlamConfig {
    /// Steps standing still at the start, as the drone-guided robot does (not in §5.2;
    /// 10 steps, 0.08 s).
    pub init_steps: u32,
    /// Pause at each scan waypoint, steps (50).
    pub waypoint_pause_steps: u32,
    /// Stop after spotting a victim, steps (50).
    pub spot_pause_steps: u32,
    /// Pause after each revisit, steps (50).
    pub revisit_pause_steps: u32,
    /// Pause after a blind detour, steps (50, as in §5.1).
    pub avoid_pause_steps: u32,
    /// A spotted victim is stored this far ahead of the robot, m (0.15).
    pub spot_ahead: f64,
    /// A new spot within this distance of a stored estimate is the same victim, m (0.3).
    /// The study's weakness (the same victim stored twice when seen from farther apart)
    /// is kept by default; a larger radius is the obvious mitigation, off by default.
    pub spot_merge_radius: f64,
    /// Revisit stand-off behind the estimate along its stored heading, m (0.3).
    pub standoff: f64,
    /// ALIGN ends when |normalise(θ − ψ)| is below this, rad (0.05).
    pub align_tolerance: f64,
    /// ALIGN track speed, m/s (0.08).
    pub align_speed: f64,
    /// APPROACH track speed, m/s (0.1).
    pub approach_speed: f64,
    /// APPROACH gives up after driving this far without green appearing and then
    /// disappearing, m (not in the spec: 1.0 m, three times the stand-off plus the spot
    /// distance, so a victim the camera misses cannot hold the robot forever).
    pub approach_max_distance: f64,
    /// Steps between path checks (10).
    pub path_check_interval: u64,
    /// The drive-to-target law.
    pub drive: DriveLaw,
    /// The reactive front check of §5.1.
    pub obstacle: FrontObstacleCheck,
}

impl Default for SlamConfig {
    fn default() -> Self {
        Self {
            init_steps: 10,
            waypoint_pause_steps: 50,
            spot_pause_steps: 50,
            revisit_pause_steps: 50,
            avoid_pause_steps: 50,
            spot_ahead: 0.15,
            spot_merge_radius: 0.3,
            standoff: 0.3,
            align_tolerance: 0.05,
            align_speed: 0.08,
            approach_speed: 0.1,
            approach_max_distance: 1.0,
            path_check_interval: 10,
            drive: DriveLaw::default(),
            obstacle: FrontObstacleCheck::default(),
        }
    }
}

/// A victim the robot believes it saw: where and facing which way.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StoredVictim {
    /// Estimated position: 0.15 m ahead of the robot when it saw green, m.
    pub estimate: [f64; 2],
    /// The robot's heading then, rad (the revisit approaches along it).
    pub heading: f64,
    /// Controller step at which it was stored.
    pub step: u64,
}

/// A driving leg: what a navigation state (and an avoidance interrupting it) is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Leg {
    /// Phase 1: to scan waypoint `wp`.
    Scan {
        /// Waypoint index.
        wp: usize,
    },
    /// Phase 2: to the stand-off point of stored victim `k`.
    Revisit {
        /// Stored-victim index.
        k: usize,
    },
}

/// What follows a PAUSE.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AfterPause {
    /// Back to an interrupted leg (after a blind detour).
    Resume(Leg),
    /// Scan waypoint `0` was reached: on to the next one, or to phase 2.
    NextWaypoint(usize),
    /// Stored victim `0` was revisited: on to the next one, or done.
    NextVictim(usize),
}

/// The controller's state; each variant carries what it needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum State {
    /// Standing still at the start.
    Init {
        /// Steps left.
        steps_left: u32,
    },
    /// Phase 1: driving to scan waypoint `wp` (via a planner detour if set).
    Scan {
        /// Waypoint index.
        wp: usize,
        /// Detour point from the path check, driven to first.
        detour: Option<[f64; 2]>,
    },
    /// Phase 1: stopped after spotting (and storing) a victim.
    VictimSpotted {
        /// Waypoint to resume.
        wp: usize,
        /// Steps left.
        steps_left: u32,
    },
    /// Phase 2: driving to the stand-off point of stored victim `k`.
    Revisit {
        /// Stored-victim index.
        k: usize,
        /// Detour point from the path check, driven to first.
        detour: Option<[f64; 2]>,
    },
    /// Stopped, confirming a front obstacle reading.
    ObstacleCheck {
        /// The interrupted leg.
        leg: Leg,
        /// Consecutive readings so far.
        count: u32,
    },
    /// Driving to the blind detour point.
    AvoidObstacle {
        /// The interrupted leg.
        leg: Leg,
        /// The detour point.
        detour: [f64; 2],
        /// Steps spent on it.
        steps: u32,
    },
    /// Phase 2: turning in place onto the stored heading of victim `k`.
    Align {
        /// Stored-victim index.
        k: usize,
    },
    /// Phase 2: creeping forward until green has been seen and has disappeared.
    Approach {
        /// Stored-victim index.
        k: usize,
        /// Green seen during this approach.
        seen_green: bool,
        /// Where the approach started (for the give-up distance).
        from: [f64; 2],
    },
    /// Standing still.
    Pause {
        /// Steps left.
        steps_left: u32,
        /// What comes next.
        then: AfterPause,
    },
    /// Every stored victim revisited: stopped for good.
    Done,
}

impl State {
    /// snake_case name for frames and events.
    pub fn name(&self) -> &'static str {
        match self {
            State::Init { .. } => "init",
            State::Scan { .. } => "scan",
            State::VictimSpotted { .. } => "victim_spotted",
            State::Revisit { .. } => "revisit",
            State::ObstacleCheck { .. } => "obstacle_check",
            State::AvoidObstacle { .. } => "avoid_obstacle",
            State::Align { .. } => "align",
            State::Approach { .. } => "approach",
            State::Pause { .. } => "pause",
            State::Done => "done",
        }
    }
}

/// The SLAM controller.
///
/// Every step it integrates all 16 IR rays into its [`OccupancyGrid`] (each ray's
/// distance from its raw value by [`ir::distance_from_raw`], from the robot's position),
/// then runs one transition. Every 10th step, on a leg without a planner detour, the
/// path check looks 0.1–0.5 m ahead towards the leg's goal; a blocked path takes the
/// clear detour candidate (both clear: a seeded coin; none: carry on). The reactive
/// front check of §5.1 interrupts any leg.
///
/// Choices where the spec is silent: victims are spotted only while scanning (not while
/// checking or avoiding an obstacle, nor during phase 2); a spot within
/// `spot_merge_radius` of a stored estimate is ignored without stopping (otherwise the
/// robot would stop again and again in front of the same victim); the path check runs
/// only when no planner detour is active (no detour chains); an APPROACH gives up after
/// `approach_max_distance`; an empty scan list ends the scan at once.
///
/// ```
/// use sim_core::mapping::OccupancyGrid;
/// use sim_core::scenario::Arena;
/// use sim_core::ugv::{SlamController, UgvSensors};
/// let grid = OccupancyGrid::for_arena(&Arena::builtin());
/// let mut c = SlamController::new(&[[3.0, 3.0]], grid, 7);
/// let s = UgvSensors::clear([1.0, 3.0], 0.0);
/// for _ in 0..10 {
///     c.step(&s);
/// }
/// assert_eq!(c.state_name(), "scan");
/// assert_eq!(c.target(), Some([3.0, 3.0]));
/// ```
#[derive(Debug, Clone)]
pub struct SlamController {
    /// Parameters.
    config: SlamConfig,
    /// Phase 1 waypoints.
    waypoints: Vec<[f64; 2]>,
    /// The map.
    grid: OccupancyGrid,
    /// Detour coin.
    rng: ChaCha8Rng,
    /// Current state.
    state: State,
    /// Spotted victims, in storage order.
    stored: Vec<StoredVictim>,
    /// Steps taken.
    steps: u64,
    /// Step at which phase 1 ended.
    scan_finished_at: Option<u64>,
    /// Previous front raw value (spike filter).
    prev_front: Option<f64>,
    /// Ray directions relative to the heading, per sensor, as (cos, sin): rotated by the
    /// heading each step instead of 16 `sin_cos` calls.
    ray_offsets: [[[f64; 2]; 4]; 4],
}

impl SlamController {
    /// A controller that scans `scan_waypoints` while mapping into `grid`; `seed` seeds
    /// the detour coin.
    pub fn new(scan_waypoints: &[[f64; 2]], grid: OccupancyGrid, seed: u64) -> Self {
        Self::with_config(scan_waypoints, grid, seed, SlamConfig::default())
    }

    /// A controller with explicit parameters.
    pub fn with_config(
        scan_waypoints: &[[f64; 2]],
        grid: OccupancyGrid,
        seed: u64,
        config: SlamConfig,
    ) -> Self {
        Self {
            config,
            waypoints: scan_waypoints.to_vec(),
            grid,
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x736c_616d_0000_0002),
            state: State::Init {
                steps_left: config.init_steps,
            },
            stored: Vec::with_capacity(16),
            steps: 0,
            scan_finished_at: None,
            prev_front: None,
            ray_offsets: std::array::from_fn(|sensor| {
                ir::ray_angles(sensor).map(|a| {
                    let (s, c) = a.sin_cos();
                    [c, s]
                })
            }),
        }
    }

    /// One 8 ms step: map, maybe change state, return the track speeds.
    pub fn step(&mut self, sensors: &UgvSensors) -> TrackCommand {
        self.steps += 1;
        let (hs, hc) = sensors.heading.sin_cos();
        for (sensor, offsets) in self.ray_offsets.iter().enumerate() {
            for (k, &[oc, os]) in offsets.iter().enumerate() {
                let d = ir::distance_from_raw(sensors.ir_ray_raw[sensor][k]);
                let dir = [hc * oc - hs * os, hs * oc + hc * os];
                self.grid.integrate_ray_dir(sensors.position, dir, d);
            }
        }
        let front = ir_front(sensors);
        let reading = self.config.obstacle.reading(front, self.prev_front);
        self.prev_front = Some(front);
        let (next, command) = self.transition(sensors, reading);
        self.state = next;
        command
    }

    /// The transition function: every state is named, no catch-all.
    fn transition(&mut self, s: &UgvSensors, reading: bool) -> (State, TrackCommand) {
        let cfg = self.config;
        let stop = TrackCommand::STOP;
        match self.state {
            State::Init { steps_left } => {
                if steps_left <= 1 {
                    (self.start_waypoint(0), stop)
                } else {
                    (
                        State::Init {
                            steps_left: steps_left - 1,
                        },
                        stop,
                    )
                }
            }
            State::Scan { wp, detour } => {
                if s.camera_green {
                    let (c, si) = (s.heading.cos(), s.heading.sin());
                    let estimate = [
                        s.position[0] + cfg.spot_ahead * c,
                        s.position[1] + cfg.spot_ahead * si,
                    ];
                    let known = self
                        .stored
                        .iter()
                        .any(|v| dist(v.estimate, estimate) <= cfg.spot_merge_radius);
                    if !known {
                        self.stored.push(StoredVictim {
                            estimate,
                            heading: s.heading,
                            step: self.steps,
                        });
                        return (
                            State::VictimSpotted {
                                wp,
                                steps_left: cfg.spot_pause_steps,
                            },
                            stop,
                        );
                    }
                }
                self.drive_leg(Leg::Scan { wp }, detour, s, reading)
            }
            State::VictimSpotted { wp, steps_left } => {
                if steps_left <= 1 {
                    (State::Scan { wp, detour: None }, stop)
                } else {
                    (
                        State::VictimSpotted {
                            wp,
                            steps_left: steps_left - 1,
                        },
                        stop,
                    )
                }
            }
            State::Revisit { k, detour } => self.drive_leg(Leg::Revisit { k }, detour, s, reading),
            State::ObstacleCheck { leg, count } => {
                let d = dist(s.position, self.goal(leg));
                if reading && d > cfg.obstacle.min_target_distance {
                    (self.confirm_or_check(leg, count + 1, s), stop)
                } else {
                    (Self::leg_state(leg, None), stop)
                }
            }
            State::AvoidObstacle { leg, detour, steps } => {
                let out = cfg.drive.command(s.position, s.heading, detour);
                if out.arrived || steps >= cfg.obstacle.max_detour_steps {
                    (
                        State::Pause {
                            steps_left: cfg.avoid_pause_steps,
                            then: AfterPause::Resume(leg),
                        },
                        stop,
                    )
                } else {
                    (
                        State::AvoidObstacle {
                            leg,
                            detour,
                            steps: steps + 1,
                        },
                        out.command,
                    )
                }
            }
            State::Align { k } => {
                let err = normalize_angle(self.stored[k].heading - s.heading);
                if err.abs() < cfg.align_tolerance {
                    (
                        State::Approach {
                            k,
                            seen_green: false,
                            from: s.position,
                        },
                        stop,
                    )
                } else {
                    (
                        State::Align { k },
                        TrackCommand::pivot(cfg.align_speed, err > 0.0),
                    )
                }
            }
            State::Approach {
                k,
                seen_green,
                from,
            } => {
                let gone = seen_green && !s.camera_green;
                let too_far = dist(s.position, from) > cfg.approach_max_distance;
                if gone || too_far {
                    (
                        State::Pause {
                            steps_left: cfg.revisit_pause_steps,
                            then: AfterPause::NextVictim(k),
                        },
                        stop,
                    )
                } else {
                    (
                        State::Approach {
                            k,
                            seen_green: seen_green || s.camera_green,
                            from,
                        },
                        TrackCommand::straight(cfg.approach_speed),
                    )
                }
            }
            State::Pause { steps_left, then } => {
                if steps_left > 1 {
                    return (
                        State::Pause {
                            steps_left: steps_left - 1,
                            then,
                        },
                        stop,
                    );
                }
                let next = match then {
                    AfterPause::Resume(leg) => Self::leg_state(leg, None),
                    AfterPause::NextWaypoint(wp) => self.start_waypoint(wp + 1),
                    AfterPause::NextVictim(k) => {
                        if k + 1 < self.stored.len() {
                            State::Revisit {
                                k: k + 1,
                                detour: None,
                            }
                        } else {
                            State::Done
                        }
                    }
                };
                (next, stop)
            }
            State::Done => (State::Done, stop),
        }
    }

    /// Scan waypoint `wp`, or the end of phase 1 when there is none.
    fn start_waypoint(&mut self, wp: usize) -> State {
        if wp < self.waypoints.len() {
            return State::Scan { wp, detour: None };
        }
        self.scan_finished_at.get_or_insert(self.steps);
        if self.stored.is_empty() {
            State::Done
        } else {
            State::Revisit { k: 0, detour: None }
        }
    }

    /// A leg's navigation state.
    fn leg_state(leg: Leg, detour: Option<[f64; 2]>) -> State {
        match leg {
            Leg::Scan { wp } => State::Scan { wp, detour },
            Leg::Revisit { k } => State::Revisit { k, detour },
        }
    }

    /// Where a leg goes: the scan waypoint, or the stand-off point 0.3 m behind the
    /// stored estimate along its stored heading.
    pub fn goal(&self, leg: Leg) -> [f64; 2] {
        match leg {
            Leg::Scan { wp } => self.waypoints[wp],
            Leg::Revisit { k } => {
                let v = &self.stored[k];
                [
                    v.estimate[0] - self.config.standoff * v.heading.cos(),
                    v.estimate[1] - self.config.standoff * v.heading.sin(),
                ]
            }
        }
    }

    /// One navigation step of a leg: arrival, path check, reactive check, drive.
    fn drive_leg(
        &mut self,
        leg: Leg,
        detour: Option<[f64; 2]>,
        s: &UgvSensors,
        reading: bool,
    ) -> (State, TrackCommand) {
        let cfg = self.config;
        let goal = self.goal(leg);
        let target = detour.unwrap_or(goal);
        let out = cfg.drive.command(s.position, s.heading, target);
        if out.arrived {
            let next = match (detour, leg) {
                (Some(_), _) => Self::leg_state(leg, None),
                (None, Leg::Scan { wp }) => State::Pause {
                    steps_left: cfg.waypoint_pause_steps,
                    then: AfterPause::NextWaypoint(wp),
                },
                (None, Leg::Revisit { k }) => State::Align { k },
            };
            return (next, TrackCommand::STOP);
        }
        if detour.is_none()
            && self.steps.is_multiple_of(cfg.path_check_interval.max(1))
            && let Some(chosen) = self.plan_detour(s.position, goal)
        {
            return (Self::leg_state(leg, Some(chosen)), out.command);
        }
        if reading && out.distance > cfg.obstacle.min_target_distance {
            return (self.confirm_or_check(leg, 1, s), TrackCommand::STOP);
        }
        (Self::leg_state(leg, detour), out.command)
    }

    /// The path check and detour choice towards `goal`; `None` when the path is clear or
    /// no candidate is.
    fn plan_detour(&mut self, position: [f64; 2], goal: [f64; 2]) -> Option<[f64; 2]> {
        let p0 = self.grid.path_check(position, goal)?;
        let d = dist(position, goal);
        let u = [(goal[0] - position[0]) / d, (goal[1] - position[1]) / d];
        let (left, right) = OccupancyGrid::detour_candidates(p0, u);
        match (self.grid.is_clear(left), self.grid.is_clear(right)) {
            (true, true) => Some(if self.rng.random_bool(0.5) {
                left
            } else {
                right
            }),
            (true, false) => Some(left),
            (false, true) => Some(right),
            (false, false) => None,
        }
    }

    fn confirm_or_check(&self, leg: Leg, count: u32, s: &UgvSensors) -> State {
        if count >= self.config.obstacle.confirm_steps {
            State::AvoidObstacle {
                leg,
                detour: self.config.obstacle.detour(s.position, s.heading),
                steps: 0,
            }
        } else {
            State::ObstacleCheck { leg, count }
        }
    }

    /// The current state.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// The current state's snake_case name.
    pub fn state_name(&self) -> &'static str {
        self.state.name()
    }

    /// The current leg's goal (scan waypoint or stand-off point; during ALIGN and
    /// APPROACH the victim's estimate), if any.
    pub fn target(&self) -> Option<[f64; 2]> {
        match self.state {
            State::Init { .. } | State::Done => None,
            State::Scan { wp, .. } | State::VictimSpotted { wp, .. } => Some(self.waypoints[wp]),
            State::Revisit { k, .. } => Some(self.goal(Leg::Revisit { k })),
            State::ObstacleCheck { leg, .. } | State::AvoidObstacle { leg, .. } => {
                Some(self.goal(leg))
            }
            State::Align { k } | State::Approach { k, .. } => Some(self.stored[k].estimate),
            State::Pause { then, .. } => match then {
                AfterPause::Resume(leg) => Some(self.goal(leg)),
                AfterPause::NextWaypoint(wp) => Some(self.waypoints[wp]),
                AfterPause::NextVictim(k) => Some(self.stored[k].estimate),
            },
        }
    }

    /// The detour point being driven to (planner or blind), if any.
    pub fn detour(&self) -> Option<[f64; 2]> {
        match self.state {
            State::Scan { detour, .. } | State::Revisit { detour, .. } => detour,
            State::AvoidObstacle { detour, .. } => Some(detour),
            State::Init { .. }
            | State::VictimSpotted { .. }
            | State::ObstacleCheck { .. }
            | State::Align { .. }
            | State::Approach { .. }
            | State::Pause { .. }
            | State::Done => None,
        }
    }

    /// Victims stored so far, in storage order (the same victim may appear twice: the
    /// study's known weakness).
    pub fn stored_victims(&self) -> &[StoredVictim] {
        &self.stored
    }

    /// Phase 1 is over.
    pub fn scan_finished(&self) -> bool {
        self.scan_finished_at.is_some()
    }

    /// The controller step at which phase 1 ended.
    pub fn scan_finished_step(&self) -> Option<u64> {
        self.scan_finished_at
    }

    /// Every stored victim has been revisited (or none was stored): stopped for good.
    pub fn done(&self) -> bool {
        matches!(self.state, State::Done)
    }

    /// The map.
    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    /// The scan waypoints.
    pub fn waypoints(&self) -> &[[f64; 2]] {
        &self.waypoints
    }
}

#[cfg(test)]
mod tests {
    use super::super::testkit::KinematicWorld;
    use super::*;
    use crate::scenario::Arena;

    fn grid() -> OccupancyGrid {
        OccupancyGrid::for_arena(&Arena::builtin())
    }

    fn ctl(wps: &[[f64; 2]], state: State) -> SlamController {
        let mut c = SlamController::new(wps, grid(), 1);
        c.state = state;
        c
    }

    fn at(pos: [f64; 2], heading: f64) -> UgvSensors {
        UgvSensors::clear(pos, heading)
    }

    #[test]
    fn init_then_first_waypoint() {
        let mut c = SlamController::new(&[[2.0, 2.0]], grid(), 0);
        for _ in 0..9 {
            c.step(&at([1.0, 1.0], 0.0));
            assert_eq!(c.state_name(), "init");
        }
        c.step(&at([1.0, 1.0], 0.0));
        assert_eq!(
            c.state,
            State::Scan {
                wp: 0,
                detour: None
            }
        );
    }

    #[test]
    fn empty_scan_list_is_done_at_once() {
        let mut c = ctl(&[], State::Init { steps_left: 1 });
        c.step(&at([1.0, 1.0], 0.0));
        assert!(c.done() && c.scan_finished());
    }

    #[test]
    fn waypoint_reached_pauses_then_next() {
        let wps = [[1.0, 1.0], [2.0, 1.0]];
        let mut c = ctl(
            &wps,
            State::Scan {
                wp: 0,
                detour: None,
            },
        );
        c.step(&at([1.03, 1.0], 0.0));
        assert_eq!(
            c.state,
            State::Pause {
                steps_left: 50,
                then: AfterPause::NextWaypoint(0)
            }
        );
        for _ in 0..50 {
            c.step(&at([1.03, 1.0], 0.0));
        }
        assert_eq!(
            c.state,
            State::Scan {
                wp: 1,
                detour: None
            }
        );
        assert!(!c.scan_finished());
    }

    #[test]
    fn last_waypoint_ends_scan_done_or_revisit() {
        let mut c = ctl(
            &[[1.0, 1.0]],
            State::Pause {
                steps_left: 1,
                then: AfterPause::NextWaypoint(0),
            },
        );
        c.step(&at([1.0, 1.0], 0.0));
        assert!(c.scan_finished() && c.done());

        let mut c = ctl(
            &[[1.0, 1.0]],
            State::Pause {
                steps_left: 1,
                then: AfterPause::NextWaypoint(0),
            },
        );
        c.stored.push(StoredVictim {
            estimate: [2.0, 2.0],
            heading: 0.0,
            step: 0,
        });
        c.step(&at([1.0, 1.0], 0.0));
        assert_eq!(c.state, State::Revisit { k: 0, detour: None });
        // stand-off 0.3 m behind along heading 0
        assert_eq!(c.target(), Some([1.7, 2.0]));
    }

    #[test]
    fn spotting_stores_estimate_ahead_and_pauses() {
        let mut c = ctl(
            &[[3.0, 1.0]],
            State::Scan {
                wp: 0,
                detour: None,
            },
        );
        let mut s = at([1.0, 1.0], std::f64::consts::FRAC_PI_2);
        s.camera_green = true;
        c.step(&s);
        assert_eq!(
            c.state,
            State::VictimSpotted {
                wp: 0,
                steps_left: 50
            }
        );
        let v = c.stored_victims()[0];
        assert!((v.estimate[0] - 1.0).abs() < 1e-12 && (v.estimate[1] - 1.15).abs() < 1e-12);
        assert_eq!(v.heading, std::f64::consts::FRAC_PI_2);
        for _ in 0..50 {
            c.step(&s);
        }
        assert_eq!(
            c.state,
            State::Scan {
                wp: 0,
                detour: None
            }
        );
        // still green from the same place: known (within 0.3 m), no new stop
        c.step(&s);
        assert_eq!(c.state_name(), "scan");
        assert_eq!(c.stored_victims().len(), 1);
    }

    #[test]
    fn double_storage_weakness_is_kept() {
        // the same victim seen from two spots 0.4 m apart is stored twice
        let mut c = ctl(
            &[[3.0, 3.0]],
            State::Scan {
                wp: 0,
                detour: None,
            },
        );
        let mut s = at([1.0, 1.0], 0.0);
        s.camera_green = true;
        c.step(&s);
        c.state = State::Scan {
            wp: 0,
            detour: None,
        };
        s.position = [1.4, 1.0];
        c.step(&s);
        assert_eq!(c.stored_victims().len(), 2);
        // with a larger merge radius (the mitigation, off by default) it is stored once
        let cfg = SlamConfig {
            spot_merge_radius: 0.5,
            ..SlamConfig::default()
        };
        let mut c = SlamController::with_config(&[[3.0, 3.0]], grid(), 1, cfg);
        c.state = State::Scan {
            wp: 0,
            detour: None,
        };
        s.position = [1.0, 1.0];
        c.step(&s);
        c.state = State::Scan {
            wp: 0,
            detour: None,
        };
        s.position = [1.4, 1.0];
        c.step(&s);
        assert_eq!(c.stored_victims().len(), 1);
    }

    /// Occupy the cell holding `p`.
    fn occupy(c: &mut SlamController, p: [f64; 2]) {
        let (i, j) = c.grid.index(p);
        c.grid.set(i, j, 1.0);
    }

    #[test]
    fn path_check_every_tenth_step_takes_the_clear_detour() {
        // robot (1, 2) heading +x to (3, 2); the cell x ∈ [1.465, 1.66), y ∈ [1.95, 2.145)
        // is occupied (beyond the 0.35 m the rays free). The first blocking sample is
        // t = 0.5 → p0 = (1.5, 2.0). D_L = (1.5, 2.3) has p0's cell in its 3 × 3
        // neighbourhood; D_R = (1.5, 1.7) is clear.
        let mut c = ctl(
            &[[3.0, 2.0]],
            State::Scan {
                wp: 0,
                detour: None,
            },
        );
        occupy(&mut c, [1.5, 2.0]);
        c.steps = 8; // the next step is the 9th: no check
        c.step(&at([1.0, 2.0], 0.0));
        assert_eq!(c.detour(), None);
        c.step(&at([1.0, 2.0], 0.0)); // 10th: check
        let d = c.detour().expect("detour");
        assert!(
            (d[0] - 1.5).abs() < 1e-9 && (d[1] - 1.7).abs() < 1e-9,
            "{d:?}"
        );
        assert_eq!(c.target(), Some([3.0, 2.0]));
        // reaching the detour returns to the waypoint
        c.step(&at([1.5, 1.71], 0.0));
        assert_eq!(
            c.state,
            State::Scan {
                wp: 0,
                detour: None
            }
        );
    }

    #[test]
    fn path_check_no_clear_candidate_carries_on() {
        let mut c = ctl(
            &[[3.0, 2.0]],
            State::Scan {
                wp: 0,
                detour: None,
            },
        );
        occupy(&mut c, [1.5, 2.0]);
        occupy(&mut c, [1.5, 1.7]);
        c.steps = 9;
        let cmd = c.step(&at([1.0, 2.0], 0.0));
        assert_eq!(c.detour(), None);
        assert_eq!(cmd, TrackCommand::straight(0.25));
    }

    #[test]
    fn both_clear_is_a_seeded_coin() {
        // robot on the centre line of row j = 10 (y = 2.0475): D_L and D_R land two rows
        // away on either side, both clear
        let pick = |seed| {
            let mut c = SlamController::new(&[[3.0, 2.05]], grid(), seed);
            c.state = State::Scan {
                wp: 0,
                detour: None,
            };
            occupy(&mut c, [1.5, 2.05]);
            c.steps = 9;
            c.step(&at([1.0, 2.05], 0.0));
            c.detour().unwrap()
        };
        let picks: Vec<_> = (0..16).map(pick).collect();
        assert_eq!(
            picks,
            (0..16).map(pick).collect::<Vec<_>>(),
            "deterministic"
        );
        assert!(picks.iter().any(|d| d[1] > 2.05) && picks.iter().any(|d| d[1] < 2.05));
    }

    #[test]
    fn reactive_check_interrupts_and_resumes_leg() {
        let mut c = ctl(
            &[[3.0, 2.0]],
            State::Scan {
                wp: 0,
                detour: None,
            },
        );
        let mut s = at([1.0, 2.0], 0.0);
        s.ir_raw[0] = 40.0;
        c.step(&s);
        assert_eq!(
            c.state,
            State::ObstacleCheck {
                leg: Leg::Scan { wp: 0 },
                count: 1
            }
        );
        for _ in 0..4 {
            c.step(&s);
        }
        let State::AvoidObstacle { leg, detour, .. } = c.state else {
            panic!("{:?}", c.state)
        };
        assert_eq!(leg, Leg::Scan { wp: 0 });
        assert!((detour[1] - 1.7).abs() < 1e-12);
        c.step(&at([1.0, 1.71], 0.0));
        assert_eq!(
            c.state,
            State::Pause {
                steps_left: 50,
                then: AfterPause::Resume(Leg::Scan { wp: 0 })
            }
        );
        for _ in 0..50 {
            c.step(&at([1.0, 1.71], 0.0));
        }
        assert_eq!(
            c.state,
            State::Scan {
                wp: 0,
                detour: None
            }
        );
        // a reading that goes away during the check returns to the leg
        let mut c = ctl(
            &[[3.0, 2.0]],
            State::ObstacleCheck {
                leg: Leg::Scan { wp: 0 },
                count: 2,
            },
        );
        c.step(&at([1.0, 2.0], 0.0));
        assert_eq!(
            c.state,
            State::Scan {
                wp: 0,
                detour: None
            }
        );
    }

    fn with_victim(state: State, heading: f64) -> SlamController {
        let mut c = ctl(&[[1.0, 1.0]], state);
        c.stored.push(StoredVictim {
            estimate: [2.0, 2.0],
            heading,
            step: 0,
        });
        c.scan_finished_at = Some(0);
        c
    }

    #[test]
    fn revisit_arrival_aligns() {
        let mut c = with_victim(State::Revisit { k: 0, detour: None }, 0.0);
        c.step(&at([1.72, 2.0], 2.0));
        assert_eq!(c.state, State::Align { k: 0 });
    }

    #[test]
    fn align_turns_at_008_towards_heading_then_approaches() {
        let mut c = with_victim(State::Align { k: 0 }, 0.5);
        let cmd = c.step(&at([1.7, 2.0], 0.0));
        assert_eq!(
            cmd,
            TrackCommand {
                left: -0.08,
                right: 0.08
            }
        );
        let cmd = c.step(&at([1.7, 2.0], 1.0));
        assert_eq!(
            cmd,
            TrackCommand {
                left: 0.08,
                right: -0.08
            }
        );
        c.step(&at([1.7, 2.0], 0.46));
        assert_eq!(
            c.state,
            State::Approach {
                k: 0,
                seen_green: false,
                from: [1.7, 2.0]
            }
        );
    }

    #[test]
    fn approach_until_green_seen_then_gone() {
        let mut c = with_victim(
            State::Approach {
                k: 0,
                seen_green: false,
                from: [1.7, 2.0],
            },
            0.0,
        );
        let cmd = c.step(&at([1.75, 2.0], 0.0));
        assert_eq!(cmd, TrackCommand::straight(0.1));
        let mut g = at([1.8, 2.0], 0.0);
        g.camera_green = true;
        c.step(&g);
        assert_eq!(c.state_name(), "approach");
        c.step(&at([1.9, 2.0], 0.0));
        assert_eq!(
            c.state,
            State::Pause {
                steps_left: 50,
                then: AfterPause::NextVictim(0)
            }
        );
        for _ in 0..50 {
            c.step(&at([1.9, 2.0], 0.0));
        }
        assert!(c.done());
    }

    #[test]
    fn approach_gives_up_after_a_metre() {
        let mut c = with_victim(
            State::Approach {
                k: 0,
                seen_green: false,
                from: [1.0, 2.0],
            },
            0.0,
        );
        c.step(&at([2.01, 2.0], 0.0));
        assert_eq!(c.state_name(), "pause");
    }

    #[test]
    fn next_victim_after_pause() {
        let mut c = with_victim(
            State::Pause {
                steps_left: 1,
                then: AfterPause::NextVictim(0),
            },
            0.0,
        );
        c.stored.push(StoredVictim {
            estimate: [3.0, 3.0],
            heading: 1.0,
            step: 5,
        });
        c.step(&at([1.0, 1.0], 0.0));
        assert_eq!(c.state, State::Revisit { k: 1, detour: None });
    }

    #[test]
    fn marks_a_rock_it_passes_as_occupied() {
        // drive along y = 1 from x = 0.5 to 3.0; a rock (r 0.15) at (1.8, 1.45), its
        // surface 0.3 m to the left of the lane
        let rock = [1.8, 1.45];
        let mut w = KinematicWorld::new([0.5, 1.0], 0.0);
        w.circles.push((rock, 0.15));
        let mut c = SlamController::new(&[[3.0, 1.0]], grid(), 3);
        for _ in 0..3000 {
            let cmd = c.step(&w.sense());
            w.apply(cmd, 0.008);
            if c.scan_finished() {
                break;
            }
        }
        assert!(c.scan_finished());
        let g = c.grid();
        let n = g.n();
        let [x0, x1, y0, y1] = g.bounds();
        let centre = |i: usize, j: usize| {
            [
                x0 + (i as f64 + 0.5) * (x1 - x0) / n as f64,
                y0 + (j as f64 + 0.5) * (y1 - y0) / n as f64,
            ]
        };
        let mut near_rock = 0;
        for i in 0..n {
            for j in 0..n {
                let v = g.get(i, j);
                let p = centre(i, j);
                if v > 0.6 {
                    // every occupied cell is by the rock (or the lane's end wall: none here)
                    assert!(dist(p, rock) < 0.35, "occupied cell at {p:?}");
                    near_rock += 1;
                }
            }
        }
        assert!(near_rock >= 1, "the rock was mapped");
        // the lane it drove along is free
        for x in [0.8, 1.2, 1.6, 2.0, 2.4] {
            let v = g.value([x, 1.0]);
            assert!((0.0..0.3).contains(&v), "lane at x {x}: {v}");
        }
        assert_eq!(g.value([3.5, 3.5]), -1.0, "never observed");
    }

    #[test]
    fn scans_spots_and_revisits_a_victim() {
        // one lane; a victim disc at (2.0, 1.0) right on it
        let mut w = KinematicWorld::new([0.5, 1.0], 0.0);
        w.green.push(([2.0, 1.0], 0.05));
        let mut c = SlamController::new(&[[3.0, 1.0], [3.0, 2.0]], grid(), 3);
        let mut closest = f64::INFINITY;
        let mut phase2_closest = f64::INFINITY;
        for _ in 0..40_000 {
            let cmd = c.step(&w.sense());
            w.apply(cmd, 0.008);
            let d = dist(w.position, [2.0, 1.0]);
            closest = closest.min(d);
            if c.scan_finished() {
                phase2_closest = phase2_closest.min(d);
            }
            if c.done() {
                break;
            }
        }
        assert!(c.done(), "state {}", c.state_name());
        assert_eq!(c.stored_victims().len(), 1);
        let v = c.stored_victims()[0];
        assert!(dist(v.estimate, [2.0, 1.0]) < 0.5, "{v:?}");
        assert!(
            phase2_closest < 0.25,
            "revisit came within {phase2_closest}"
        );
    }
}
