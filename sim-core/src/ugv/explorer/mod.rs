//! The `explorer` ground controller (issue #25): a strong ground-only baseline on the
//! study's hardware (tracks, the four IR cones, the front camera 0.037 m up, GPS, compass).
//!
//! - Map ([`grid`]): a 0.05 m log-odds occupancy grid from the IR cones and the camera's
//!   floor ranges, obstacles inflated for planning, and a *seen* layer of floor where a
//!   lying victim would have been detected.
//! - Exploration ([`frontier`]): frontiers of the seen layer (Yamauchi 1997), the next
//!   viewpoint by gain over path cost from one wavefront over the inflated grid; it ends
//!   when no reachable frontier is left (or at the time limit).
//! - Detection ([`crate::camera::FrontView`]): green blobs anywhere in the image, located
//!   on the floor by the ground-plane intersection of their lowest row (bearing only for a
//!   raised victim), fused over sightings with gated association and merging
//!   ([`fusion`]).
//! - Rescue: each believed victim is driven to, nearest by path cost first
//!   (`visit: immediate`), or after the search on a nearest-first tour improved by 2-opt
//!   (`visit: after_search`).
//!
//! The controller is a finite-state machine ([`State`]) with one transition function
//! whose `match` names every state. It reads only its sensors (the believed pose, the IR
//! raw values) and what the camera's image shows ([`ExplorerController::look`]); every
//! buffer is allocated in [`ExplorerController::new`].

mod frontier;
mod fusion;
mod grid;
mod options;

pub use frontier::{FrontierChoice, UNREACHED, Wavefront};
pub use fusion::{Sighting, VictimEstimate, VictimFusion};
pub use grid::ExplorerMap;
pub use options::{ExplorerOptions, ExplorerVisit};

use super::{DriveLaw, TrackCommand, UgvSensors, dist, normalize_angle};
use crate::camera::{CameraPose, FRONT_OFFSET, FrontCamera, FrontView, ImageBlob, VIEW_COLUMNS};
use crate::mapping::{EstimateFrame, ExplorerLayers, GridFrame};

/// Look-ahead along the path, m (0.15 before issue #37: its corner cutting brought the
/// body into rocks' inflation).
const LOOKAHEAD: f64 = 0.08;
/// Track speed of a look-around pivot, m/s (1.5 rad/s: a look every 0.1 s sees a new
/// tenth of the field of view, no gaps).
const LOOK_PIVOT: f64 = 0.06;
/// Most victim estimates held.
const MAX_ESTIMATES: usize = 64;
/// A look-around at a frontier gives up after this long, s.
const FACE_TIMEOUT_S: f64 = 3.0;
/// Frontier cells within this distance of a viewpoint the robot has looked from are
/// given up if still unseen, m.
const VIEWPOINT_RADIUS: f64 = 0.3;
/// A victim's goal is the reachable cell within this distance of its estimate, m.
const GOAL_RADIUS: f64 = 0.15;
/// Progress that resets the stuck timer, m.
const PROGRESS_M: f64 = 0.05;
/// The standard deviation given to a position radioed by another robot (a teammate's
/// find, a drone's report): the two decimals it is sent with, m.
const RADIOED_SIGMA_M: f64 = 0.05;

/// The explorer's states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum State {
    /// A full turn on the spot at the start, to see around.
    Spin {
        /// Heading turned so far, rad.
        turned: f64,
        /// Heading at the previous step, rad.
        last: f64,
    },
    /// Driving along the path to a frontier viewpoint.
    Explore {
        /// The viewpoint's cell.
        goal: usize,
        /// Heading to look in from there, rad.
        look: f64,
    },
    /// Turning at a viewpoint to look at the unseen floor it borders.
    Face {
        /// Heading to turn to, rad.
        heading: f64,
        /// The viewpoint, m.
        at: [f64; 2],
        /// Steps spent turning.
        steps: u32,
    },
    /// Driving to a believed victim.
    Rescue {
        /// The estimate's index.
        victim: usize,
        /// Its position when the path was planned, m.
        goal: [f64; 2],
    },
    /// Nothing reachable left to see or visit.
    Done,
}

impl State {
    /// The state's name in frames and events.
    pub fn name(&self) -> &'static str {
        match self {
            State::Spin { .. } => "spin",
            State::Explore { .. } => "explore",
            State::Face { .. } => "look",
            State::Rescue { .. } => "rescue",
            State::Done => "done",
        }
    }
}

/// A sighting fused into a believed estimate: the estimate's position, and the victim the
/// sighting showed (renderer ground truth, for the record: the owner records a detection
/// of that victim if it has none yet).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Confirmed {
    /// The estimate, m.
    pub position: [f64; 2],
    /// The victim the confirming sighting showed.
    pub owner: usize,
}

/// A snapshot of the explorer's belief, for frames and tests.
#[derive(Debug, Clone, PartialEq)]
pub struct ExplorerSnapshot {
    /// The occupancy grid (−1 no evidence, else P(occupied)).
    pub grid: GridFrame,
    /// `seen[i * n + j]`: the camera has seen that cell's floor.
    pub seen: Vec<bool>,
    /// Centres of the frontier cells, m.
    pub frontiers: Vec<[f64; 2]>,
    /// The fused victim estimates.
    pub estimates: Vec<EstimateView>,
}

/// One fused estimate as shown.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimateView {
    /// Position, m.
    pub position: [f64; 2],
    /// Largest standard deviation, m.
    pub sigma_m: f64,
    /// Sightings fused.
    pub sightings: u32,
    /// Believed (enough sightings).
    pub confirmed: bool,
    /// Visited by the controller.
    pub visited: bool,
}

/// The explorer controller.
#[derive(Debug, Clone)]
pub struct ExplorerController {
    opts: ExplorerOptions,
    map: ExplorerMap,
    wave: Wavefront,
    fusion: VictimFusion,
    state: State,
    /// The path being followed (cell centres, then the goal) and the next point's index.
    path: Vec<[f64; 2]>,
    cursor: usize,
    /// The front camera in the body frame (origin on the floor under the body's centre).
    body_cam: CameraPose,
    view: FrontView,
    law: DriveLaw,
    steps: u64,
    /// Step of the last plan.
    planned_at: u64,
    /// Shortest distance left to the goal so far, and the step it was reached.
    best_left: (f64, u64),
    /// A look happened since the last step.
    looked: bool,
    /// A look updated the map since the last step.
    mapped: bool,
    /// No reachable frontier was left at a plan.
    search_done: bool,
    /// Newly believed estimates, for the owner to record.
    confirmed: Vec<Confirmed>,
    /// The after-search tour (estimate indices), reused.
    tour: Vec<usize>,
    steps_per_s: f64,
    /// Plans made.
    plans: u64,
    /// Looks so far (the first is 1).
    looks: u64,
    /// Looks that updated the map so far.
    map_updates: u64,
    /// Believed estimates at the last plan.
    believed_at_plan: usize,
    /// Teammates' exploration goals by robot index.
    teammate_goals: [Option<[f64; 2]>; crate::scenario::MAX_UGVS as usize],
    /// An exploration goal not yet radioed.
    new_goal: Option<[f64; 2]>,
    /// Most frontier cells one look can see: the seen footprint's width at its far end,
    /// in cells.
    gain_cap: u32,
    /// A drone's report arrived: a robot that is done decides again.
    woken: bool,
}

impl ExplorerController {
    /// A controller for the floor `[x_min, x_max, y_min, y_max]` starting at `heading`.
    pub fn new(floor: [f64; 4], heading: f64, opts: &ExplorerOptions) -> Self {
        let map = ExplorerMap::new(floor, opts.cell_m, opts.inflation_m);
        let n = map.size();
        let mut wave = Wavefront::new(n);
        wave.claim_radius = 0.5 * opts.seen_range_m;
        Self {
            opts: opts.clone(),
            wave,
            map,
            fusion: VictimFusion::new(
                MAX_ESTIMATES,
                opts.gate_chi2,
                opts.bearing_prior_m,
                opts.bearing_prior_sigma_m,
            ),
            state: State::Spin {
                turned: 0.0,
                last: heading,
            },
            path: Vec::with_capacity(n * n),
            cursor: 0,
            body_cam: FrontCamera::new().pose([0.0, 0.0], 0.0),
            view: FrontView::new(),
            law: DriveLaw::default(),
            steps: 0,
            planned_at: 0,
            best_left: (f64::INFINITY, 0),
            looked: false,
            mapped: false,
            search_done: false,
            confirmed: Vec::with_capacity(MAX_ESTIMATES),
            tour: Vec::with_capacity(MAX_ESTIMATES),
            steps_per_s: 1.0 / crate::STEP_S,
            plans: 0,
            looks: 0,
            map_updates: 0,
            believed_at_plan: 0,
            teammate_goals: [None; crate::scenario::MAX_UGVS as usize],
            new_goal: None,
            gain_cap: (2.0
                * opts.seen_range_m
                * (crate::camera::FRONT_HFOV / 2.0 - opts.fov_margin_rad).tan()
                / opts.cell_m)
                .ceil()
                .max(1.0) as u32,
            woken: false,
        }
    }

    /// The current state.
    pub fn state(&self) -> State {
        self.state
    }

    /// The state's name.
    pub fn state_name(&self) -> &'static str {
        self.state.name()
    }

    /// Nothing reachable is left to see or visit.
    pub fn done(&self) -> bool {
        self.state == State::Done
    }

    /// No reachable frontier was left (the search is over).
    pub fn search_finished(&self) -> bool {
        self.search_done
    }

    /// The map.
    pub fn map(&self) -> &ExplorerMap {
        &self.map
    }

    /// The fused estimates.
    pub fn estimates(&self) -> &[VictimEstimate] {
        &self.fusion.estimates
    }

    /// Where the robot is driving (the end of its path), if anywhere.
    pub fn target(&self) -> Option<[f64; 2]> {
        match self.state {
            State::Explore { .. } | State::Rescue { .. } => self.path.last().copied(),
            State::Spin { .. } | State::Face { .. } | State::Done => None,
        }
    }

    /// A teammate has found (and will visit) a victim at `position` (radioed to two
    /// decimals: σ 0.05 m).
    pub fn add_visited_by_teammate(&mut self, position: [f64; 2]) {
        self.fusion
            .add_teammates(position, RADIOED_SIGMA_M, self.opts.min_sightings);
    }

    /// A drone reports a victim at `position` (radioed to two decimals: σ 0.05 m): a
    /// believed estimate to drive to, by the same rescue rule as the robot's own finds
    /// (`visit`: the nearest by path cost first, or on the tour after the search). A
    /// robot that was done is woken to go there.
    pub fn add_report(&mut self, position: [f64; 2]) {
        self.fusion
            .add_report(position, RADIOED_SIGMA_M, self.opts.min_sightings);
        self.woken = true;
    }

    /// Leave the victim at `position` to a teammate: the unvisited estimate nearest it
    /// within `radius` m, if any, is held as visited.
    pub fn leave_to_teammate(&mut self, position: [f64; 2], radius: f64) {
        let nearest = self
            .fusion
            .estimates
            .iter()
            .enumerate()
            .filter(|(_, e)| !e.visited && dist(e.position, position) < radius)
            .min_by(|a, b| dist(a.1.position, position).total_cmp(&dist(b.1.position, position)));
        if let Some((k, _)) = nearest {
            self.fusion.estimates[k].visit();
        }
    }

    /// The robot has visited an estimate within `radius` m of `position`.
    pub fn visited_near(&self, position: [f64; 2], radius: f64) -> bool {
        self.fusion
            .estimates
            .iter()
            .any(|e| e.visited && dist(e.position, position) < radius)
    }

    /// Teammate `robot` is exploring towards `goal` (teams of several): frontiers within
    /// half the seen range of it are left to that teammate while others remain (each
    /// look from there covers most of them).
    pub fn teammate_goal(&mut self, robot: u8, goal: [f64; 2]) {
        let k = usize::from(robot);
        if k >= self.teammate_goals.len() {
            return;
        }
        self.teammate_goals[k] = Some(goal);
        self.wave.claims.clear();
        self.wave
            .claims
            .extend(self.teammate_goals.iter().flatten().copied());
    }

    /// The exploration goal chosen since the last call, to radio to teammates.
    pub fn take_new_goal(&mut self) -> Option<[f64; 2]> {
        self.new_goal.take()
    }

    /// Looks so far, and those of them that updated the map.
    pub fn look_counts(&self) -> (u64, u64) {
        (self.looks, self.map_updates)
    }

    /// Newly believed estimates since the last call (drained).
    pub fn take_confirmed(&mut self) -> std::vec::Drain<'_, Confirmed> {
        self.confirmed.drain(..)
    }

    /// The lens position for a believed pose.
    fn lens(position: [f64; 2], heading: f64) -> [f64; 2] {
        let (s, c) = heading.sin_cos();
        [
            position[0] + c * FRONT_OFFSET[0] - s * FRONT_OFFSET[1],
            position[1] + s * FRONT_OFFSET[0] + c * FRONT_OFFSET[1],
        ]
    }

    /// One look of the camera at the believed pose in `s`: the floor ranges of its
    /// columns (m from the lens, [`ExplorerOptions::seen_range_m`] where the floor goes
    /// on) and its green blobs.
    pub fn look(&mut self, s: &UgvSensors, floor: &[f64; VIEW_COLUMNS], blobs: &[ImageBlob]) {
        self.look_with(s, Some(floor), blobs, None);
    }

    /// [`ExplorerController::look`], given the camera's column directions
    /// ([`FrontView::column_dirs`]): reused when taken at the believed heading. Without
    /// floor ranges the look is for detection alone (between two map updates,
    /// [`ExplorerOptions::map_period_s`]).
    pub fn look_with(
        &mut self,
        s: &UgvSensors,
        floor: Option<&[f64; VIEW_COLUMNS]>,
        blobs: &[ImageBlob],
        trig: Option<(f64, &[[f64; 2]; VIEW_COLUMNS])>,
    ) {
        self.looks += 1;
        let o = &self.opts;
        let lens = Self::lens(s.position, s.heading);
        if let Some(floor) = floor {
            self.map.integrate_view(
                lens,
                s.heading,
                floor,
                o.seen_range_m,
                o.seen_min_m,
                o.seen_range_m,
                o.fov_margin_rad,
                trig,
            );
            self.mapped = true;
            self.map_updates += 1;
        }
        let (sh, ch) = s.heading.sin_cos();
        let to_world = |v: [f64; 2]| [ch * v[0] - sh * v[1], sh * v[0] + ch * v[1]];
        for b in blobs {
            let d = self.view.pixel_ray(&self.body_cam, b.u, b.v);
            let h = d.x.hypot(d.y);
            let dir = to_world([d.x / h, d.y / h]);
            // How far the victim can be along the bearing: no farther than a shirt of the
            // largest size makes a blob this large, nor — when the lowest green row looks
            // down — than where that row meets the floor (the shirt's lowest point is on or
            // above the floor, so nearer than that; its centre half a torso beyond).
            let px = b.px.max(1.0);
            let near = self.view.focal * (fusion::SHIRT_AREA_MIN_M2 / px).sqrt();
            let mut bound = self.view.focal * (fusion::SHIRT_AREA_MAX_M2 / px).sqrt();
            let low = self.view.pixel_ray(&self.body_cam, b.u, b.v_low);
            if low.z < -1e-3 {
                let t = -self.body_cam.origin.z / low.z;
                let p = self.body_cam.origin + low * t;
                let ground = dist([p.x, p.y], [FRONT_OFFSET[0], FRONT_OFFSET[1]]);
                bound = bound.min(ground + o.near_edge_offset_m);
            }
            let sighting = Sighting {
                origin: lens,
                dir,
                ground: None,
                sigma_perp: o.extent_sigma_m,
                sigma_along: o.range_sigma_frac * (bound - near.min(bound)),
                range: Some([near.min(bound), bound]),
                bearing_sigma: o.bearing_sigma_rad,
                owner: b.owner,
            };
            let Some(k) = self.fusion.add(&sighting, self.looks) else {
                continue;
            };
            let e = &mut self.fusion.estimates[k];
            if e.believed(o.min_sightings) {
                e.reported = true;
                if self.confirmed.len() < self.confirmed.capacity() {
                    self.confirmed.push(Confirmed {
                        position: e.position,
                        owner: b.owner,
                    });
                }
            }
        }
        self.looked = true;
    }

    /// One control step: the IR cones update the map (every step while a cone sees
    /// something, else with each map update: clearing can wait, a hit cannot), then the
    /// state machine runs.
    pub fn step(&mut self, s: &UgvSensors) -> TrackCommand {
        self.steps += 1;
        if self.mapped || s.ir_raw.iter().any(|&r| r > grid::IR_HIT_RAW) {
            self.map.integrate_ir(s.position, s.heading, &s.ir_raw);
        }
        let cmd = self.transition(s);
        self.looked = false;
        self.mapped = false;
        cmd
    }

    fn secs(&self, s: f64) -> u64 {
        (s * self.steps_per_s).round() as u64
    }

    /// The transition function: every state named.
    fn transition(&mut self, s: &UgvSensors) -> TrackCommand {
        match self.state {
            State::Spin { turned, last } => {
                let turned = turned + normalize_angle(s.heading - last).abs();
                if turned >= std::f64::consts::TAU {
                    self.decide(s);
                    return TrackCommand::STOP;
                }
                self.state = State::Spin {
                    turned,
                    last: s.heading,
                };
                TrackCommand::pivot(LOOK_PIVOT, true)
            }
            State::Explore { goal, look } => {
                // The goal is stale once no frontier is left near it (the frontier recedes as
                // the robot nears it; it keeps going while some is left there).
                let at = self.map.centre(goal);
                if self.should_replan(s, |m| !m.frontier_near(at, VIEWPOINT_RADIUS)) {
                    self.decide(s);
                    return TrackCommand::STOP;
                }
                if self.stuck(s) {
                    let at = self.map.centre(goal);
                    self.map.kill_frontier_near(at, VIEWPOINT_RADIUS);
                    self.decide(s);
                    return TrackCommand::STOP;
                }
                match self.follow(s) {
                    Some(cmd) => cmd,
                    None => {
                        self.state = State::Face {
                            heading: look,
                            at: self.map.centre(goal),
                            steps: 0,
                        };
                        TrackCommand::STOP
                    }
                }
            }
            State::Face { heading, at, steps } => {
                let err = normalize_angle(heading - s.heading);
                if err.abs() < 0.1 || f64::from(steps) > FACE_TIMEOUT_S * self.steps_per_s {
                    self.map.kill_frontier_near(at, VIEWPOINT_RADIUS);
                    self.decide(s);
                    return TrackCommand::STOP;
                }
                self.state = State::Face {
                    heading,
                    at,
                    steps: steps + 1,
                };
                TrackCommand::pivot(LOOK_PIVOT, err > 0.0)
            }
            State::Rescue { victim, goal } => {
                let Some(e) = self.fusion.estimates.get(victim).copied() else {
                    self.decide(s);
                    return TrackCommand::STOP;
                };
                if e.visited || dist(e.position, goal) > 0.1 {
                    self.decide(s);
                    return TrackCommand::STOP;
                }
                if dist(s.position, e.position) < self.opts.visit_tolerance_m {
                    self.fusion.estimates[victim].visit();
                    self.decide(s);
                    return TrackCommand::STOP;
                }
                if self.should_replan(s, |_| false) {
                    self.decide(s);
                    return TrackCommand::STOP;
                }
                if self.stuck(s) {
                    self.fusion.estimates[victim].failed = true;
                    self.decide(s);
                    return TrackCommand::STOP;
                }
                match self.follow(s) {
                    Some(cmd) => cmd,
                    None => {
                        // At the end of the path (the reachable cell nearest the estimate).
                        self.fusion.estimates[victim].visit();
                        self.decide(s);
                        TrackCommand::STOP
                    }
                }
            }
            State::Done => {
                if std::mem::take(&mut self.woken) {
                    self.decide(s);
                }
                TrackCommand::STOP
            }
        }
    }

    /// Replan: the path is blocked by a new obstacle, `stale` holds after a look (the goal
    /// is no longer worth it) or a new victim is believed (`immediate`), at most every
    /// `replan_min_s`; or `replan_s` has passed.
    fn should_replan(&mut self, _s: &UgvSensors, stale: impl Fn(&ExplorerMap) -> bool) -> bool {
        let since = self.steps - self.planned_at;
        if since >= self.secs(self.opts.replan_s) {
            return true;
        }
        if since < self.secs(self.opts.replan_min_s) {
            return false;
        }
        if self.map.take_changed()
            && self.path[self.cursor..]
                .iter()
                .any(|&p| self.map.cell_of(p).is_some_and(|c| self.map.is_occupied(c)))
        {
            return true;
        }
        if !self.looked {
            return false;
        }
        // A victim believed since the last plan (one already known and unreachable then
        // waits for the periodic replan).
        let new_victim = self.opts.visit == ExplorerVisit::Immediate
            && matches!(self.state, State::Explore { .. })
            && self.believed() > self.believed_at_plan;
        new_victim || stale(&self.map)
    }

    /// No progress towards the goal for `stuck_s`.
    fn stuck(&mut self, s: &UgvSensors) -> bool {
        let Some(&end) = self.path.last() else {
            return false;
        };
        let left = dist(s.position, end);
        if left < self.best_left.0 - PROGRESS_M {
            self.best_left = (left, self.steps);
        }
        self.steps - self.best_left.1 > self.secs(self.opts.stuck_s)
    }

    /// Believed estimates.
    fn believed(&self) -> usize {
        self.fusion
            .estimates
            .iter()
            .filter(|e| e.believed(self.opts.min_sightings))
            .count()
    }

    /// A believed, unvisited estimate on the floor, not given up.
    fn wanted(&self, e: &VictimEstimate) -> bool {
        wanted(&self.opts, &self.map, e)
    }

    /// A wavefront from `start` for reading the costs near the wanted estimates.
    fn run_for_victims(&mut self, start: usize) {
        let (opts, map) = (&self.opts, &self.map);
        let goals = self
            .fusion
            .estimates
            .iter()
            .filter(|e| wanted(opts, map, e))
            .map(|e| e.position);
        self.wave.run_near(map, start, goals, GOAL_RADIUS);
    }

    /// What the robot is after, for the stuck timer: a replan towards the same target
    /// does not restart it.
    fn target_key(&self) -> Option<(u8, usize)> {
        match self.state {
            State::Explore { goal, .. } => Some((0, goal)),
            State::Rescue { victim, .. } => Some((1, victim)),
            State::Spin { .. } | State::Face { .. } | State::Done => None,
        }
    }

    /// Choose what to do next from a fresh wavefront, and set the path; the stuck timer
    /// restarts when the target changes.
    fn decide(&mut self, s: &UgvSensors) {
        let before = self.target_key();
        self.choose(s);
        if self.target_key() != before || before.is_none() {
            self.best_left = (f64::INFINITY, self.steps);
        }
    }

    fn choose(&mut self, s: &UgvSensors) {
        self.plans += 1;
        self.believed_at_plan = self.believed();
        self.planned_at = self.steps;
        let Some(start) = self.map.cell_of(s.position) else {
            self.state = State::Done;
            return;
        };
        let immediate = self.opts.visit == ExplorerVisit::Immediate;
        if immediate && self.fusion.estimates.iter().any(|e| self.wanted(e)) {
            // Only the costs near the wanted estimates are read.
            self.run_for_victims(start);
            if let Some((k, cell)) = self.nearest_victim() {
                self.set_rescue(k, cell);
                return;
            }
        }
        if let Some(f) = self.wave.best_frontier(
            &self.map,
            start,
            self.opts.min_frontier_cells,
            self.gain_cap,
            self.opts.cost_offset_m,
        ) {
            self.wave.path_to(&self.map, f.cell, &mut self.path);
            self.cursor = 0;
            if !matches!(self.state, State::Explore { goal, .. } if goal == f.cell) {
                self.new_goal = Some(self.map.centre(f.cell));
            }
            self.state = State::Explore {
                goal: f.cell,
                look: f.look,
            };
            return;
        }
        // Only the costs near the wanted estimates are read (by either rule).
        self.run_for_victims(start);
        self.search_done = true;
        let next = if immediate {
            self.nearest_victim()
        } else {
            self.tour_first(s.position)
        };
        match next {
            Some((k, cell)) => self.set_rescue(k, cell),
            None => {
                self.path.clear();
                self.state = State::Done;
            }
        }
    }

    fn set_rescue(&mut self, k: usize, cell: usize) {
        self.wave.path_to(&self.map, cell, &mut self.path);
        let goal = self.fusion.estimates[k].position;
        // Onto the estimate itself when its cell is reachable, else to the reachable
        // cell nearest it.
        if self.map.cell_of(goal) == Some(cell) {
            self.path.push(goal);
        }
        self.cursor = 0;
        self.state = State::Rescue { victim: k, goal };
    }

    /// The wanted, reachable estimate with the lowest path cost, and its goal cell.
    fn nearest_victim(&self) -> Option<(usize, usize)> {
        let mut best: Option<(u32, usize, usize)> = None;
        for (k, e) in self.fusion.estimates.iter().enumerate() {
            if !self.wanted(e) {
                continue;
            }
            let Some(cell) = self.wave.cheapest_near(&self.map, e.position, GOAL_RADIUS) else {
                continue;
            };
            let c = self.wave.cost[cell];
            if best.is_none_or(|(b, _, _)| c < b) {
                best = Some((c, k, cell));
            }
        }
        best.map(|(_, k, cell)| (k, cell))
    }

    /// The first stop of a tour over the wanted, reachable estimates from `from`:
    /// nearest-first, then 2-opt (straight-line distances; an open path from the robot).
    fn tour_first(&mut self, from: [f64; 2]) -> Option<(usize, usize)> {
        self.tour.clear();
        for (k, e) in self.fusion.estimates.iter().enumerate() {
            if self.wanted(e)
                && self
                    .wave
                    .cheapest_near(&self.map, e.position, GOAL_RADIUS)
                    .is_some()
            {
                self.tour.push(k);
            }
        }
        let est = &self.fusion.estimates;
        let p = |k: usize| est[k].position;
        // Nearest-first.
        let mut at = from;
        for i in 0..self.tour.len() {
            let j = (i..self.tour.len())
                .min_by(|&a, &b| {
                    dist(at, p(self.tour[a]))
                        .total_cmp(&dist(at, p(self.tour[b])))
                        .then(a.cmp(&b))
                })
                .expect("non-empty range");
            self.tour.swap(i, j);
            at = p(self.tour[i]);
        }
        two_opt(from, &mut self.tour, p);
        let &k = self.tour.first()?;
        let cell = self.wave.cheapest_near(&self.map, p(k), GOAL_RADIUS)?;
        Some((k, cell))
    }

    /// Pure pursuit along the path; `None` on arrival at its end.
    fn follow(&mut self, s: &UgvSensors) -> Option<TrackCommand> {
        let &end = self.path.last()?;
        let remaining = dist(s.position, end);
        if remaining < self.law.arrival_tolerance {
            return None;
        }
        while self.cursor + 1 < self.path.len()
            && dist(s.position, self.path[self.cursor]) < LOOKAHEAD
        {
            self.cursor += 1;
        }
        let aim = self.path[self.cursor];
        let law = &self.law;
        let alpha =
            normalize_angle((aim[1] - s.position[1]).atan2(aim[0] - s.position[0]) - s.heading);
        let mut v = law.max_speed;
        if remaining < law.slow_radius {
            v *= law.min_scale + (1.0 - law.min_scale) * remaining / law.slow_radius;
        }
        Some(if alpha.abs() > law.pivot_threshold {
            TrackCommand::pivot(0.5 * v, alpha > 0.0)
        } else {
            TrackCommand {
                left: v * (1.0 - law.steer_gain * alpha),
                right: v * (1.0 + law.steer_gain * alpha),
            }
        })
    }

    /// The centres of the frontier cells, in cell order (allocates; for frames).
    fn frontier_centres(&self) -> Vec<[f64; 2]> {
        let mut cells = Vec::new();
        self.map.frontier_cells(&mut cells);
        cells
            .into_iter()
            .map(|c| self.map.centre(c as usize))
            .collect()
    }

    /// The grid as a recorded frame, with the seen layer, frontiers and fused estimates
    /// beside it ([`GridFrame::explorer`]).
    pub fn grid_frame(&self) -> GridFrame {
        // What `snapshot` holds, built straight into the frame's layers.
        let mut grid = self.map.to_frame();
        grid.explorer = Some(ExplorerLayers {
            seen: self.map.seen.iter().map(|&b| u8::from(b)).collect(),
            frontiers: self.frontier_centres(),
            estimates: self
                .fusion
                .estimates
                .iter()
                .map(|e| EstimateFrame {
                    position: e.position,
                    sigma_m: e.sigma_max(),
                    sightings: e.sightings,
                    confirmed: e.believed(self.opts.min_sightings),
                    visited: e.visited,
                })
                .collect(),
        });
        grid
    }

    /// The belief as a snapshot (allocates; for frames and tests).
    pub fn snapshot(&self) -> ExplorerSnapshot {
        let n = self.map.size();
        ExplorerSnapshot {
            grid: self.map.to_frame(),
            seen: (0..n * n).map(|c| self.map.is_seen(c)).collect(),
            frontiers: self.frontier_centres(),
            estimates: self
                .fusion
                .estimates
                .iter()
                .map(|e| EstimateView {
                    position: e.position,
                    sigma_m: e.sigma_max(),
                    sightings: e.sightings,
                    confirmed: e.believed(self.opts.min_sightings),
                    visited: e.visited,
                })
                .collect(),
        }
    }
}

/// A believed, unvisited estimate on the floor, not given up.
fn wanted(opts: &ExplorerOptions, map: &ExplorerMap, e: &VictimEstimate) -> bool {
    e.sightings >= opts.min_sightings
        && !e.visited
        && !e.failed
        // Off the floor (a poor triangulation) it cannot be a victim to drive to.
        && map.cell_of(e.position).is_some_and(|c| map.is_on_floor(c))
}

/// 2-opt on an open path from `from` through `tour` (reversing segments while that
/// shortens it; Croes 1958).
fn two_opt(from: [f64; 2], tour: &mut [usize], p: impl Fn(usize) -> [f64; 2]) {
    let n = tour.len();
    if n < 3 {
        return;
    }
    let mut improved = true;
    let mut rounds = 0;
    while improved && rounds < 50 {
        improved = false;
        rounds += 1;
        // Reverse tour[i − 1 .. j]: edges (prev → tour[i − 1]) and (tour[j − 1] → tour[j])
        // become (prev → tour[j − 1]) and (tour[i − 1] → tour[j]).
        for i in 1..n {
            for j in i + 1..=n {
                let prev = if i == 1 { from } else { p(tour[i - 2]) };
                let (first, last) = (p(tour[i - 1]), p(tour[j - 1]));
                let next = (j < n).then(|| p(tour[j]));
                let before = dist(prev, first) + next.map_or(0.0, |q| dist(last, q));
                let after = dist(prev, last) + next.map_or(0.0, |q| dist(first, q));
                if after + 1e-9 < before {
                    tour[i - 1..j].reverse();
                    improved = true;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_opt_untangles_a_crossed_tour() {
        // From (0, 0): visiting (2, 0), (1, 1), (1, −1)... the crossed order
        // (0,0) → (1, 1) → (1, −1) → (2, 0) is 1.414 + 2 + 1.414; uncrossed
        // (0,0) → (1, 1) → (2, 0) → (1, −1) is 1.414 · 3 = 4.243 < 4.828.
        let pts = [[1.0, 1.0], [1.0, -1.0], [2.0, 0.0]];
        let mut tour = vec![0, 1, 2];
        two_opt([0.0, 0.0], &mut tour, |k| pts[k]);
        let len = |t: &[usize]| {
            let mut at = [0.0, 0.0];
            let mut l = 0.0;
            for &k in t {
                l += dist(at, pts[k]);
                at = pts[k];
            }
            l
        };
        assert!((len(&tour) - 3.0 * 2f64.sqrt()).abs() < 1e-9, "{tour:?}");
    }

    #[test]
    fn steady_state_steps_do_not_allocate() {
        use crate::ugv::alloc_count::allocations;
        use crate::ugv::testkit::KinematicWorld;
        // A kinematic robot exploring a 4 × 4 m floor: every look sees the floor end 1.5 m
        // ahead and one blob ahead-left, so it maps, explores, fuses and rescues.
        let floor = [0.0, 4.0, 0.0, 4.0];
        let mut w = KinematicWorld::new([1.0, 1.0], 0.0);
        w.circles.push(([2.5, 2.5], 0.2));
        let mut ctl = ExplorerController::new(floor, 0.0, &ExplorerOptions::default());
        let ranges = [1.5; VIEW_COLUMNS];
        let blob = [ImageBlob {
            px: 400.0,
            u: 400.0,
            v: 300.0,
            v_low: 320.0,
            owner: 0,
        }];
        let run = |ctl: &mut ExplorerController, w: &mut KinematicWorld, steps: u64| {
            for k in 0..steps {
                let s = w.sense();
                if k % 12 == 0 {
                    ctl.look(&s, &ranges, if k % 48 == 0 { &blob } else { &[] });
                }
                let cmd = ctl.step(&s);
                ctl.take_confirmed().for_each(drop);
                w.apply(cmd, crate::STEP_S);
            }
        };
        run(&mut ctl, &mut w, 3000); // buffers grow to their working size
        let before = allocations();
        run(&mut ctl, &mut w, 3000);
        assert_eq!(allocations() - before, 0, "state {:?}", ctl.state());
        assert!(ctl.plans > 2, "it planned");
    }

    #[test]
    fn states_have_names() {
        let names = [
            State::Spin {
                turned: 0.0,
                last: 0.0,
            },
            State::Explore { goal: 0, look: 0.0 },
            State::Face {
                heading: 0.0,
                at: [0.0; 2],
                steps: 0,
            },
            State::Rescue {
                victim: 0,
                goal: [0.0; 2],
            },
            State::Done,
        ]
        .map(|s| s.name());
        assert_eq!(names, ["spin", "explore", "look", "rescue", "done"]);
    }
}
