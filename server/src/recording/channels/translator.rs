//! The [`Translator`]: a mission's frames and events turned into the messages of each
//! topic, for a file or for the live view (see the parent module for the channels and
//! the choices behind them).

use sim_core::mission::{ExplorerLayers, GridFrame};
use sim_core::{Event, Frame, Scenario, Team};

use super::events::describe;
use super::messages::*;
use super::scene::{label, push_scene, static_world};
use super::{
    GRID_PERIOD_S, LARGE_GRID_CELLS_PER_S, Mode, Outbox, PATH_PERIOD_S, PATH_POSES_PER_S,
    PATH_STEP_M, PATH_TURN_RAD, STATE_PERIOD_S, TF_WINDOW_S, Topic, event_time, log_time_ns,
};

/// A victim's position report, drawn with its error.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Estimate {
    pub(super) by: String,
    pub(super) victim_id: Option<String>,
    pub(super) position: [f64; 2],
}

/// What a `/scene` message depends on besides the static world: a new message is written
/// when it changes.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct SceneState {
    pub(super) victims: Vec<(bool, bool)>,
    pub(super) estimates: usize,
}

/// The UGV's target and detour point, either absent.
pub(super) type TargetPoints = (Option<[f64; 2]>, Option<[f64; 2]>);

/// A path being recorded: its kept poses and the pose last kept.
#[derive(Default)]
pub(super) struct Trail {
    pub(super) poses: Vec<Pose>,
    pub(super) last: Option<([f64; 3], f64)>,
    pub(super) distance_m: f64,
    pub(super) previous: Option<([f64; 3], f64)>,
    pub(super) dirty: bool,
}

impl Trail {
    /// Record the pose `p`, heading `yaw`; returns the speed since the previous frame.
    fn record(&mut self, p: [f64; 3], yaw: f64, t: f64) -> f64 {
        let mut speed = 0.0;
        if let Some((q, tq)) = self.previous {
            let d = dist3(p, q);
            self.distance_m += d;
            if t > tq {
                speed = d / (t - tq);
            }
        }
        self.previous = Some((p, t));
        let keep = match self.last {
            None => true,
            Some((q, yq)) => {
                dist3(p, q) >= PATH_STEP_M || angle_diff(yaw, yq).abs() >= PATH_TURN_RAD
            }
        };
        if keep {
            self.poses.push(pose(v3(p[0], p[1], p[2]), yaw_quat(yaw)));
            self.last = Some((p, yaw));
        }
        if speed > 0.0 || keep {
            self.dirty = true;
        }
        speed
    }
}

/// Fewest simulated seconds between two messages of a grid of `n` × `n` cells (and of
/// its explorer layers): [`GRID_PERIOD_S`], or for a grid over
/// [`GRID_PERIOD_S`] × [`LARGE_GRID_CELLS_PER_S`] cells its cells over
/// [`LARGE_GRID_CELLS_PER_S`] (a 64 × 64 m explorer's 1,280² cells: 50 s), so that a
/// recording's and a live stream's whole grids cost a bounded number of cells per
/// simulated second whatever the site's area.
pub fn grid_period_s(n: usize) -> f64 {
    let cells = n.saturating_mul(n) as f64;
    GRID_PERIOD_S.max(cells / LARGE_GRID_CELLS_PER_S)
}

/// Fewest simulated seconds between two path messages of a path of `poses` poses:
/// [`PATH_PERIOD_S`], or for a path over [`PATH_PERIOD_S`] × [`PATH_POSES_PER_S`] poses its
/// poses over [`PATH_POSES_PER_S`]: each message is the whole path, so a long mission's
/// path bytes per simulated second stay bounded instead of growing with its length.
pub fn path_period_s(poses: usize) -> f64 {
    PATH_PERIOD_S.max(poses as f64 / PATH_POSES_PER_S)
}

pub(super) fn dist3(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

pub(super) fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    if d > std::f64::consts::PI {
        d - std::f64::consts::TAU
    } else {
        d
    }
}

/// Turns one mission's frames and events, in time order, into the messages of its
/// channels. Stateful: it keeps the paths so far, the estimates, the scene last written
/// and the distances travelled.
pub struct Translator {
    mode: Mode,
    team: Team,
    start_ns: u64,
    victims: Vec<([f64; 3], String)>,
    static_entities: Vec<u8>,
    scene: Option<SceneState>,
    /// The target and detour last written to `/ugv/target`.
    target: Option<TargetPoints>,
    estimates: Vec<Estimate>,
    ugv: Trail,
    uav: Trail,
    path_bucket: Option<i64>,
    /// When the paths were last written.
    path_t: Option<f64>,
    last: Option<LastFrame>,
    base64: String,
    grid_bytes: Vec<u8>,
    /// The cells of the grid last written, and when (a file writes a grid that changed, at
    /// most every [`GRID_PERIOD_S`]).
    grid_cells: Vec<f32>,
    grid_t: Option<f64>,
    /// An explorer's seen layer, frontiers and estimates last written, and when (as the
    /// grid: a file writes them when they changed, at most every [`GRID_PERIOD_S`]).
    layers: Option<ExplorerLayers>,
    layers_t: Option<f64>,
    /// The whole grid as of the latest grid frame (a large grid's frames carry only the
    /// tiles that changed: [`GridFrame::apply`]).
    whole_grid: Option<GridFrame>,
    tf_batch: Option<TfBatch>,
    state_bucket: Option<i64>,
    /// The frame names of robots 1, 2, … (`uav1`, …; `ugv1`, …), made once each.
    other_frames: OtherFrames,
}

/// Frame names of a team's further robots, made as they first appear.
#[derive(Default)]
pub(super) struct OtherFrames {
    pub(super) uavs: Vec<String>,
    pub(super) ugvs: Vec<String>,
}

impl OtherFrames {
    /// Names for `uavs` further UAVs and `ugvs` further UGVs.
    fn cover(&mut self, uavs: usize, ugvs: usize) {
        for (names, kind, n) in [(&mut self.uavs, "uav", uavs), (&mut self.ugvs, "ugv", ugvs)] {
            while names.len() < n {
                names.push(format!("{kind}{}", names.len() + 1));
            }
        }
    }
}

/// The `/tf` message being filled (recording mode): the transforms of one window.
pub(super) struct TfBatch {
    pub(super) window: i64,
    pub(super) log_time: u64,
    pub(super) json: Vec<u8>,
}

/// Write the pending `/tf` batch (recording mode), logged at its first frame's time.
pub(super) fn flush_tf(pending: &mut Option<TfBatch>, out: &mut Outbox) {
    if let Some(batch) = pending.take() {
        out.push_raw(Topic::Tf, batch.log_time, |buf| {
            buf.extend_from_slice(b"{\"transforms\":[");
            buf.extend_from_slice(&batch.json);
            buf.extend_from_slice(b"]}");
        });
    }
}

/// What [`Translator::finish`] needs of the last frame.
pub(super) struct LastFrame {
    pub(super) t: f64,
    pub(super) ugv: ([f64; 3], f64),
    pub(super) uav: Option<([f64; 3], f64)>,
}

impl Translator {
    /// A translator for a mission of `team` on `scenario` that started at `start_ns`
    /// (nanoseconds since the Unix epoch), for a file or a live stream.
    pub fn new(mode: Mode, scenario: &Scenario, team: Team, start_ns: u64) -> Self {
        let static_entities = static_world(scenario, team, start_ns);
        Self {
            mode,
            team,
            start_ns,
            victims: scenario
                .victims
                .iter()
                .map(|v| (v.position, v.id.clone()))
                .collect(),
            static_entities,
            scene: None,
            target: None,
            estimates: Vec::new(),
            ugv: Trail::default(),
            uav: Trail::default(),
            path_bucket: None,
            path_t: None,
            last: None,
            base64: String::new(),
            grid_bytes: Vec::new(),
            grid_cells: Vec::new(),
            whole_grid: None,
            grid_t: None,
            layers: None,
            layers_t: None,
            tf_batch: None,
            state_bucket: None,
            other_frames: OtherFrames::default(),
        }
    }

    /// The channels this mission records.
    pub fn topics(&self) -> &'static [Topic] {
        Topic::for_team(self.team)
    }

    /// The messages of one event (`/events`; a detection also changes the scene at the
    /// next frame).
    pub fn event(&mut self, e: &Event, out: &mut Outbox) {
        let ns = log_time_ns(self.start_ns, event_time(e));
        let (level, name, text) = describe(e);
        out.push(
            Topic::Events,
            ns,
            LogMessage {
                timestamp: Time::of(ns),
                level,
                message: &text,
                name,
                file: "",
                line: 0,
            },
        );
        if let Event::VictimDetected {
            by,
            victim_id,
            position,
            ..
        } = e
        {
            self.estimates.push(Estimate {
                by: by.clone(),
                victim_id: victim_id.clone(),
                position: *position,
            });
        }
    }

    /// The messages of one frame: `/tf`, `/state`, the grid if the frame has one, the
    /// scene if it changed, the paths when due.
    pub fn frame(&mut self, f: &Frame, out: &mut Outbox) {
        let ns = log_time_ns(self.start_ns, f.t);
        let ugv_p = [f.ugv.position[0], f.ugv.position[1], 0.0];
        let ugv_speed = self.ugv.record(ugv_p, f.ugv.yaw, f.t);
        let uav = f.uav.as_ref().map(|u| {
            let speed = self.uav.record(u.position, u.rpy[2], f.t);
            (u, speed)
        });

        // /tf
        let stamp = Time::of(ns);
        let mut tf = [
            Transform::in_world(stamp, "map", v3(0.0, 0.0, 0.0), IDENTITY),
            Transform::in_world(
                stamp,
                "ugv",
                v3(ugv_p[0], ugv_p[1], 0.0),
                yaw_quat(f.ugv.yaw),
            ),
            Transform::in_world(stamp, "uav", v3(0.0, 0.0, 0.0), IDENTITY),
        ];
        let n = match uav {
            Some((u, _)) => {
                tf[2].translation = v3(u.position[0], u.position[1], u.position[2]);
                tf[2].rotation = rpy_quat(u.rpy);
                3
            }
            None => 2,
        };
        // Robots 1, 2, … of a team of several, each in a frame of its own (empty, and
        // allocation-free, for the study's teams).
        self.other_frames
            .cover(f.other_uavs.len(), f.other_ugvs.len());
        let frames = &self.other_frames;
        let uavs = f.other_uavs.iter().zip(&frames.uavs).map(|(u, name)| {
            let [x, y, z] = u.position;
            Transform::in_world(stamp, name, v3(x, y, z), rpy_quat(u.rpy))
        });
        let ugvs = f.other_ugvs.iter().zip(&frames.ugvs).map(|(g, name)| {
            let [x, y] = g.position;
            Transform::in_world(stamp, name, v3(x, y, 0.0), yaw_quat(g.yaw))
        });
        let others: Vec<Transform> = uavs.chain(ugvs).collect();
        match self.mode {
            Mode::Live if others.is_empty() => out.push(
                Topic::Tf,
                ns,
                Transforms {
                    transforms: &tf[..n],
                },
            ),
            Mode::Live => {
                let all: Vec<Transform> = tf[..n].iter().cloned().chain(others).collect();
                out.push(Topic::Tf, ns, Transforms { transforms: &all });
            }
            Mode::Recording => {
                let window = (f.t / TF_WINDOW_S).floor() as i64;
                if self.tf_batch.as_ref().is_some_and(|b| b.window != window) {
                    flush_tf(&mut self.tf_batch, out);
                }
                let batch = self.tf_batch.get_or_insert_with(|| TfBatch {
                    window,
                    log_time: ns,
                    json: Vec::new(),
                });
                // `world → map` once per message; the robots' transforms of every frame.
                let first = usize::from(!batch.json.is_empty());
                for t in tf[first..n].iter().chain(&others) {
                    if !batch.json.is_empty() {
                        batch.json.push(b',');
                    }
                    serde_json::to_writer(&mut batch.json, t).expect("serialising a transform");
                }
            }
        }

        // /state
        let state_due = match self.mode {
            Mode::Live => true,
            Mode::Recording => {
                let bucket = (f.t / STATE_PERIOD_S).floor() as i64;
                let due = self.state_bucket != Some(bucket);
                self.state_bucket = Some(bucket);
                due
            }
        };
        let tagged = f.victims.iter().filter(|v| v.tagged).count();
        let reached = f.victims.iter().filter(|v| v.reached).count();
        if state_due {
            out.push(
                Topic::State,
                ns,
                MissionState {
                    t: f.t,
                    ugv: AgentState {
                        state: &f.ugv.state,
                        x: milli(f.ugv.position[0]),
                        y: milli(f.ugv.position[1]),
                        z: 0.0,
                        yaw: milli(f.ugv.yaw),
                        speed_mps: milli(ugv_speed),
                        distance_m: milli(self.ugv.distance_m),
                        battery: None,
                    },
                    uav: uav.map(|(u, speed)| AgentState {
                        state: &u.state,
                        x: milli(u.position[0]),
                        y: milli(u.position[1]),
                        z: milli(u.position[2]),
                        yaw: milli(u.rpy[2]),
                        speed_mps: milli(speed),
                        distance_m: milli(self.uav.distance_m),
                        battery: u.battery.map(milli),
                    }),
                    uav_batteries: f
                        .uav
                        .iter()
                        .chain(&f.other_uavs)
                        .filter_map(|u| u.battery.map(milli))
                        .collect(),
                    victims_total: f.victims.len(),
                    victims_tagged: tagged,
                    victims_reached: reached,
                    detections: self.estimates.len(),
                },
            );
        }

        // /slam/grid: live, every grid; a file, a grid that changed, at most every
        // GRID_PERIOD_S (a robot stuck at a rock maps nothing new, and after a seek the
        // latest grid is still the map). A large grid, in either, at most every
        // `grid_period_s` (its cells' share of LARGE_GRID_CELLS_PER_S).
        let whole = f.grid.as_ref().map(|g| {
            let mut w = self
                .whole_grid
                .take()
                .unwrap_or_else(|| GridFrame::unknown_like(g));
            w.apply(g);
            w
        });
        if let Some(g) = &whole {
            let period = grid_period_s(g.n);
            let spaced = |at: Option<f64>| at.is_none_or(|at| f.t - at >= period - 1e-9);
            let live_every = self.mode == Mode::Live && period <= GRID_PERIOD_S;
            if (live_every || spaced(self.grid_t))
                && (self.mode == Mode::Live || g.cells != self.grid_cells)
            {
                self.grid_cells.clone_from(&g.cells);
                self.grid_t = Some(f.t);
                self.grid(g, ns, out);
            }
            // /explorer/seen, /explorer/frontiers, /explorer/estimates: as the grid.
            if let Some(layers) = &g.explorer
                && (live_every || spaced(self.layers_t))
                && (self.mode == Mode::Live || self.layers.as_ref() != Some(layers))
            {
                self.write_layers(g, layers, ns, out);
                self.layers = Some(layers.clone());
                self.layers_t = Some(f.t);
            }
        }
        if whole.is_some() {
            self.whole_grid = whole;
        }

        // /scene
        let scene = SceneState {
            victims: f.victims.iter().map(|v| (v.tagged, v.reached)).collect(),
            estimates: self.estimates.len(),
        };
        if self.scene.as_ref() != Some(&scene) {
            self.write_scene(f, ns, out);
            self.scene = Some(scene);
        }
        // /ugv/target
        let target = (f.ugv.target, f.ugv.detour);
        if self.target != Some(target) {
            self.write_target(target, ns, out);
            self.target = Some(target);
        }

        // paths: every PATH_PERIOD_S, a long one at most every `path_period_s`
        let bucket = (f.t / PATH_PERIOD_S).floor() as i64;
        let period = path_period_s(self.ugv.poses.len().max(self.uav.poses.len()));
        if self.path_bucket != Some(bucket)
            && (period <= PATH_PERIOD_S || self.path_t.is_none_or(|at| f.t - at >= period - 1e-9))
        {
            self.path_bucket = Some(bucket);
            self.path_t = Some(f.t);
            self.write_paths(
                ns,
                ugv_p,
                f.ugv.yaw,
                uav.map(|(u, _)| (u.position, u.rpy[2])),
                out,
            );
        }
        self.last = Some(LastFrame {
            t: f.t,
            ugv: (ugv_p, f.ugv.yaw),
            uav: f.uav.as_ref().map(|u| (u.position, u.rpy[2])),
        });
    }

    /// The paths up to the last frame, if they changed since last written: call once
    /// after the last frame.
    pub fn finish(&mut self, out: &mut Outbox) {
        flush_tf(&mut self.tf_batch, out);
        if let Some(last) = self.last.take() {
            let ns = log_time_ns(self.start_ns, last.t);
            self.write_paths(ns, last.ugv.0, last.ugv.1, last.uav, out);
            // A file's large grid (written at most every `grid_period_s`) as it ended,
            // if it changed since: logged at the last frame, so the file stays in order.
            if let Some(g) = self.whole_grid.take()
                && self.mode == Mode::Recording
                && grid_period_s(g.n) > GRID_PERIOD_S
            {
                if g.cells != self.grid_cells {
                    self.grid(&g, ns, out);
                }
                if let Some(layers) = &g.explorer
                    && self.layers.as_ref() != Some(layers)
                {
                    self.write_layers(&g, layers, ns, out);
                }
            }
        }
    }

    fn write_paths(
        &mut self,
        ns: u64,
        ugv: [f64; 3],
        ugv_yaw: f64,
        uav: Option<([f64; 3], f64)>,
        out: &mut Outbox,
    ) {
        let mut write = |trail: &mut Trail, topic, p: [f64; 3], yaw| {
            if !trail.dirty {
                return;
            }
            trail.dirty = false;
            // The kept poses and the current one, so that the path reaches the robot.
            trail.poses.push(pose(v3(p[0], p[1], p[2]), yaw_quat(yaw)));
            out.push(
                topic,
                ns,
                PathPoses {
                    timestamp: Time::of(ns),
                    frame_id: "world",
                    poses: &trail.poses,
                },
            );
            trail.poses.pop();
        };
        write(&mut self.ugv, Topic::UgvPath, ugv, ugv_yaw);
        if let Some((p, yaw)) = uav {
            write(&mut self.uav, Topic::UavPath, p, yaw);
        }
    }

    fn grid(&mut self, g: &GridFrame, ns: u64, out: &mut Outbox) {
        self.grid_message(Topic::Grid, g, "occupancy", ns, out, |c| {
            g.cells.get(c).copied().unwrap_or(-1.0)
        });
    }

    /// A `foxglove.Grid` on `topic` over `g`'s cells, one float32 field `field`, cell `c`
    /// (`i * n + j`) holding `value(c)`.
    fn grid_message(
        &mut self,
        topic: Topic,
        g: &GridFrame,
        field: &'static str,
        ns: u64,
        out: &mut Outbox,
        value: impl Fn(usize) -> f32,
    ) {
        use base64::Engine;
        let n = g.n;
        let [x0, x1, y0, y1] = g.bounds;
        // Foxglove's rows run along y and columns along x; ours are `cells[i * n + j]`
        // with i along x: row j, column i is cell (i, j).
        self.grid_bytes.clear();
        self.grid_bytes.reserve(n * n * 4);
        for j in 0..n {
            for i in 0..n {
                self.grid_bytes
                    .extend_from_slice(&value(i * n + j).to_le_bytes());
            }
        }
        self.base64.clear();
        base64::engine::general_purpose::STANDARD.encode_string(&self.grid_bytes, &mut self.base64);
        let size = if n > 0 {
            Vector2 {
                x: (x1 - x0) / n as f64,
                y: (y1 - y0) / n as f64,
            }
        } else {
            Vector2 { x: 0.0, y: 0.0 }
        };
        out.push(
            topic,
            ns,
            GridMessage {
                timestamp: Time::of(ns),
                frame_id: "map",
                pose: pose(v3(x0, y0, 0.002), IDENTITY),
                column_count: n,
                cell_size: size,
                row_stride: n * 4,
                cell_stride: 4,
                fields: [GridField {
                    name: field,
                    offset: 0,
                    kind: 7,
                }],
                data: &self.base64,
            },
        );
    }

    /// An explorer's seen layer (a grid: 1 seen, 0 not), frontier cells (a scene of
    /// cubes) and fused estimates (a scene of discs sized by 2σ, coloured by whether the
    /// estimate is believed and visited).
    fn write_layers(&mut self, g: &GridFrame, layers: &ExplorerLayers, ns: u64, out: &mut Outbox) {
        self.grid_message(Topic::ExplorerSeen, g, "seen", ns, out, |c| {
            f32::from(layers.seen.get(c).copied().unwrap_or(0))
        });
        let cell = if g.n > 0 {
            (g.bounds[1] - g.bounds[0]) / g.n as f64
        } else {
            0.0
        };
        let mut frontiers = Entity::new(ns, "world", "explorer/frontiers");
        frontiers.cubes = layers
            .frontiers
            .iter()
            .map(|p| Shape {
                pose: pose(v3(mm(p[0]), mm(p[1]), 0.004), IDENTITY),
                size: V3 {
                    x: mm(cell),
                    y: mm(cell),
                    z: 0.004,
                },
                color: rgba(FRONTIER, 0.8),
            })
            .collect();
        push_scene(out, Topic::ExplorerFrontiers, ns, b"", &[frontiers]);
        let estimates: Vec<Entity> = layers
            .estimates
            .iter()
            .enumerate()
            .map(|(k, e)| {
                let mut entity = Entity::new(ns, "world", format!("explorer/estimate/{k}"));
                let color = if e.visited {
                    REACHED
                } else if e.confirmed {
                    ESTIMATE
                } else {
                    CANDIDATE
                };
                let d = mm((2.0 * e.sigma_m).max(0.02));
                entity.spheres.push(Shape {
                    pose: pose(v3(mm(e.position[0]), mm(e.position[1]), 0.01), IDENTITY),
                    size: V3 {
                        x: d,
                        y: d,
                        z: 0.01,
                    },
                    color: rgba(color, 0.6),
                });
                entity.texts.push(label(
                    v3(mm(e.position[0]), mm(e.position[1]), 0.08),
                    format!(
                        "{} sighting{}",
                        e.sightings,
                        if e.sightings == 1 { "" } else { "s" }
                    ),
                ));
                entity
            })
            .collect();
        push_scene(out, Topic::ExplorerEstimates, ns, b"", &estimates);
    }

    /// The UGV's target and detour point as a small scene of their own (a sphere each;
    /// the robot's position is in `/tf`).
    fn write_target(&self, (target, detour): TargetPoints, ns: u64, out: &mut Outbox) {
        let mut entities = Vec::new();
        for (point, id, color) in [
            (target, "ugv/target", TARGET),
            (detour, "ugv/detour", DETOUR),
        ] {
            if let Some(p) = point {
                let mut e = Entity::new(ns, "world", id);
                e.spheres.push(Shape {
                    pose: pose(v3(p[0], p[1], 0.03), IDENTITY),
                    size: V3 {
                        x: 0.08,
                        y: 0.08,
                        z: 0.08,
                    },
                    color: rgba(color, 0.9),
                });
                entities.push(e);
            }
        }
        push_scene(out, Topic::UgvTarget, ns, b"", &entities);
    }

    fn write_scene(&self, f: &Frame, ns: u64, out: &mut Outbox) {
        let mut dynamic = Vec::new();
        for (k, v) in f.victims.iter().enumerate() {
            let Some((p, _)) = self
                .victims
                .iter()
                .find(|(_, id)| *id == v.id)
                .or(self.victims.get(k))
            else {
                continue;
            };
            let (color, state) = if v.reached {
                (REACHED, "reached")
            } else if v.tagged {
                (TAGGED, "tagged")
            } else {
                (UNTAGGED, "untagged")
            };
            let mut e = Entity::new(ns, "world", format!("victim/{}", v.id));
            let at = v3(p[0], p[1], p[2] + VICTIM_MARK_Z);
            e.spheres.push(Shape {
                pose: pose(at, IDENTITY),
                size: V3 {
                    x: 0.15,
                    y: 0.15,
                    z: 0.15,
                },
                color: rgba(color, 0.9),
            });
            e.texts.push(label(
                v3(p[0], p[1], p[2] + VICTIM_MARK_Z + 0.2),
                format!("{} · {state}", v.id),
            ));
            dynamic.push(e);
        }
        for (k, est) in self.estimates.iter().enumerate() {
            let mut e = Entity::new(ns, "world", format!("estimate/{k}"));
            let at = v3(est.position[0], est.position[1], 0.05);
            e.spheres.push(Shape {
                pose: pose(at, IDENTITY),
                size: V3 {
                    x: 0.07,
                    y: 0.07,
                    z: 0.07,
                },
                color: rgba(ESTIMATE, 0.9),
            });
            let truth = est
                .victim_id
                .as_ref()
                .and_then(|id| self.victims.iter().find(|(_, v)| v == id))
                .map(|(p, _)| *p);
            let text = match (&est.victim_id, truth) {
                (Some(id), Some(p)) => {
                    let err = (est.position[0] - p[0]).hypot(est.position[1] - p[1]);
                    e.lines.push(Line {
                        kind: 0,
                        pose: pose(v3(0.0, 0.0, 0.0), IDENTITY),
                        thickness: 0.008,
                        scale_invariant: false,
                        points: vec![at, v3(p[0], p[1], 0.05)],
                        color: rgba(ESTIMATE, 0.8),
                    });
                    format!("{} estimate of {id}: error {err:.3} m", est.by)
                }
                _ => format!("{} estimate (no victim near)", est.by),
            };
            e.texts.push(label(v3(at.x, at.y, 0.15), text));
            dynamic.push(e);
        }
        // Robots 1, 2, … of a team of several, in the world frame (robot 0 of each kind
        // has its own frame and paths).
        for (i, u) in f.other_uavs.iter().enumerate() {
            let mut e = Entity::new(ns, "world", format!("uav{}/body", i + 1));
            let [x, y, z] = u.position;
            e.cubes.push(Shape {
                pose: pose(v3(x, y, z), rpy_quat(u.rpy)),
                size: v3(UAV_DRAWN[0], UAV_DRAWN[1], UAV_DRAWN[2]),
                color: rgba(UAV_BODY, 0.9),
            });
            e.texts.push(label(
                v3(x, y, z + 0.2),
                format!("uav{} · {}", i + 1, u.state),
            ));
            dynamic.push(e);
        }
        for (i, g) in f.other_ugvs.iter().enumerate() {
            let mut e = Entity::new(ns, "world", format!("ugv{}/body", i + 1));
            let [x, y] = g.position;
            let at = v3(x, y, sim_core::world::UGV_SIZE[2] / 2.0);
            e.cubes.push(Shape {
                pose: pose(at, yaw_quat(g.yaw)),
                size: v3(
                    sim_core::world::UGV_SIZE[0],
                    sim_core::world::UGV_SIZE[1],
                    sim_core::world::UGV_SIZE[2],
                ),
                color: rgba(UGV_BODY, 1.0),
            });
            e.texts
                .push(label(v3(x, y, 0.25), format!("ugv{} · {}", i + 1, g.state)));
            if let Some([tx, ty]) = g.target {
                e.lines.push(Line {
                    kind: 0,
                    pose: pose(v3(0.0, 0.0, 0.0), IDENTITY),
                    thickness: 0.008,
                    scale_invariant: false,
                    points: vec![at, v3(tx, ty, 0.05)],
                    color: rgba(UGV_BODY, 0.7),
                });
            }
            dynamic.push(e);
        }
        push_scene(out, Topic::Scene, ns, &self.static_entities, &dynamic);
    }
}

#[cfg(test)]
mod tests {
    use super::super::*;
    use super::*;

    #[test]
    fn quaternions_of_known_rotations() {
        let q = yaw_quat(std::f64::consts::FRAC_PI_2);
        assert!((q.z - 0.5f64.sqrt()).abs() < 1e-5 && (q.w - 0.5f64.sqrt()).abs() < 1e-5);
        let r = rpy_quat([0.0, 0.0, std::f64::consts::FRAC_PI_2]);
        assert_eq!((r.x, r.y, r.z, r.w), (q.x, q.y, q.z, q.w));
        // Roll of π about x: (1, 0, 0, 0).
        let r = rpy_quat([std::f64::consts::PI, 0.0, 0.0]);
        assert!((r.x - 1.0).abs() < 1e-5 && r.w.abs() < 1e-5);
    }

    #[test]
    fn log_times_are_start_plus_simulated_time() {
        assert_eq!(log_time_ns(1_000_000_000, 0.104), 1_104_000_000);
        assert_eq!(log_time_ns(5, -1.0), 5);
        let t = Time::of(1_700_000_000_123_456_789);
        assert_eq!((t.sec, t.nsec), (1_700_000_000, 123_456_789));
    }

    /// Every robot of a team of several has its own frame in `/tf`, live (one message per
    /// frame, every robot in it) and in a file (each window's message holds each robot's
    /// transform of each frame), at the frame's pose; the study's teams keep theirs alone.
    #[test]
    fn each_robot_of_a_team_has_its_own_frame() {
        let scenario = sim_core::scenario::builtin("scenario-1").unwrap();
        for (team, want) in [
            (Team::new(2, 2), vec!["map", "ugv", "uav", "uav1", "ugv1"]),
            (Team::UAV_UGV, vec!["map", "ugv", "uav"]),
            (Team::new(0, 3), vec!["map", "ugv", "ugv1", "ugv2"]),
        ] {
            let options = sim_core::MissionOptions {
                team,
                time_limit_s: 3.0,
                ..Default::default()
            };
            let mut m = sim_core::Mission::new(&scenario, &options).unwrap();
            while m.step() {}
            let frames = m.frames();
            for mode in [Mode::Live, Mode::Recording] {
                let mut tr = Translator::new(mode, &scenario, team, 0);
                let mut out = Outbox::default();
                for f in frames {
                    tr.frame(f, &mut out);
                }
                tr.finish(&mut out);
                let mut per_frame: std::collections::BTreeMap<String, usize> = Default::default();
                let (mut tf_messages, mut placed) = (0, 0);
                let last = frames.last().unwrap();
                let end = Time::of(log_time_ns(0, last.t));
                for (topic, _, json) in out.iter() {
                    if topic != Topic::Tf {
                        continue;
                    }
                    tf_messages += 1;
                    let msg: serde_json::Value = serde_json::from_slice(json).unwrap();
                    for t in msg["transforms"].as_array().unwrap() {
                        let child = t["child_frame_id"].as_str().unwrap().to_string();
                        // The last frame's further UGV is where the frame says.
                        if child == "ugv1"
                            && t["timestamp"]["sec"] == end.sec
                            && t["timestamp"]["nsec"] == end.nsec
                        {
                            let x = t["translation"]["x"].as_f64().unwrap();
                            let y = t["translation"]["y"].as_f64().unwrap();
                            let [fx, fy] = last.other_ugvs[0].position;
                            assert!((x - fx).abs() < 1e-4 && (y - fy).abs() < 1e-4);
                            placed += 1;
                        }
                        *per_frame.entry(child).or_default() += 1;
                    }
                }
                let mut names: Vec<&str> = per_frame.keys().map(String::as_str).collect();
                let mut sorted_want = want.clone();
                names.sort();
                sorted_want.sort();
                assert_eq!(names, sorted_want, "{team} {mode:?}");
                for robot in want.iter().filter(|n| **n != "map") {
                    assert_eq!(per_frame[*robot], frames.len(), "{team} {mode:?} {robot}");
                }
                if mode == Mode::Live {
                    assert_eq!(tf_messages, frames.len());
                }
                assert_eq!(
                    placed,
                    usize::from(want.contains(&"ugv1")),
                    "{team} {mode:?}"
                );
            }
        }
    }

    /// A large grid goes out at most every `grid_period_s` (its cells over
    /// LARGE_GRID_CELLS_PER_S) in a file and live alike, and a file ends with the grid as
    /// it was last, so its bytes per simulated second are bounded whatever its area.
    #[test]
    fn a_large_grid_goes_out_at_a_bounded_rate() {
        let scenario = sim_core::scenario::builtin("scenario-1").unwrap();
        let n = 600; // 360,000 cells: at most every 11 s
        let period = grid_period_s(n);
        assert!((period - 360_000.0 / LARGE_GRID_CELLS_PER_S).abs() < 1e-12);
        assert_eq!(grid_period_s(80), GRID_PERIOD_S);
        let frames: Vec<Frame> = (0..=550)
            .map(|k| Frame {
                t: k as f64 / 10.0,
                uav: None,
                ugv: sim_core::UgvFrame {
                    position: [1.0, 1.0],
                    yaw: 0.0,
                    state: "idle".into(),
                    target: None,
                    detour: None,
                },
                victims: Vec::new(),
                // a grid every 5 s, one more cell known each time
                grid: (k % 50 == 0).then(|| GridFrame {
                    n,
                    bounds: [0.0, 6.0, 0.0, 6.0],
                    cells: (0..n * n)
                        .map(|c| if c <= k { 0.0 } else { -1.0 })
                        .collect(),
                    explorer: None,
                    patch: false,
                    tiles: Vec::new(),
                }),
                other_uavs: Vec::new(),
                other_ugvs: Vec::new(),
            })
            .collect();
        for mode in [Mode::Recording, Mode::Live] {
            let mut tr = Translator::new(mode, &scenario, Team::SLAM_UGV, 0);
            let mut out = Outbox::default();
            for f in &frames {
                tr.frame(f, &mut out);
            }
            tr.finish(&mut out);
            let times: Vec<f64> = out
                .iter()
                .filter(|(topic, _, _)| *topic == Topic::Grid)
                .map(|(_, ns, _)| ns as f64 / 1e9)
                .collect();
            // grids every 5 s up to 55 s: out at 0, 15, 30, 45 s (5 and 10 s are too soon
            // after 0, …); a file also ends with the 55 s grid, the last.
            let want: &[f64] = match mode {
                Mode::Recording => &[0.0, 15.0, 30.0, 45.0, 55.0],
                Mode::Live => &[0.0, 15.0, 30.0, 45.0],
            };
            assert_eq!(times, want, "{mode:?}");
        }
    }

    /// A long path goes out at most every `path_period_s`, so the poses a recording
    /// writes over a long mission grow with its time, not with its time squared.
    #[test]
    fn a_long_path_goes_out_at_a_bounded_rate() {
        let scenario = sim_core::scenario::builtin("scenario-1").unwrap();
        // a UGV 0.3 m further every frame: a pose a frame, 20,000 in 2,000 s
        let frames = (0..20_000).map(|k| Frame {
            t: k as f64 / 10.0,
            uav: None,
            ugv: sim_core::UgvFrame {
                position: [0.3 * k as f64, 1.0],
                yaw: 0.0,
                state: "navigate".into(),
                target: None,
                detour: None,
            },
            victims: Vec::new(),
            grid: None,
            other_uavs: Vec::new(),
            other_ugvs: Vec::new(),
        });
        let mut tr = Translator::new(Mode::Recording, &scenario, Team::UAV_UGV, 0);
        let mut out = Outbox::default();
        let (mut messages, mut poses) = (0usize, 0usize);
        for f in frames {
            tr.frame(&f, &mut out);
            for (topic, _, json) in out.iter() {
                if topic == Topic::UgvPath {
                    let msg: serde_json::Value = serde_json::from_slice(json).unwrap();
                    messages += 1;
                    poses += msg["poses"].as_array().unwrap().len();
                }
            }
            out.clear();
        }
        let short = (PATH_PERIOD_S * PATH_POSES_PER_S) as usize; // 2,000 poses
        assert_eq!(path_period_s(short), PATH_PERIOD_S);
        // every 10 s while short (20 messages to 200 s), then each after poses ÷ 200 s
        assert!((40..80).contains(&messages), "{messages} messages");
        let bound = 2_000.0 * PATH_POSES_PER_S + 21.0 * short as f64 + 20_001.0;
        assert!(
            (poses as f64) <= bound,
            "{poses} poses written, bound {bound}"
        );
    }

    #[test]
    fn angle_differences_wrap() {
        assert!((angle_diff(3.1, -3.1) + (std::f64::consts::TAU - 6.2)).abs() < 1e-12);
        assert!((angle_diff(0.2, 0.1) - 0.1).abs() < 1e-12);
    }
}
