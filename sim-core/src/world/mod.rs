//! The physical world (docs/model.md §1–2): a rapier3d world with the floor, walls, rocks and
//! boxes, the UAV and UGV rigid bodies, plus an analytic copy of the static scene used for
//! cheap ray casts (IR sensors, camera occlusion). This file holds the rapier world and the
//! robots' bodies; `solids.rs` the static convex solids and the scene rays are cast against.
//!
//! # Choices where the spec is silent
//! - rapier3d is single precision (`f32`); our own maths is `f64` (nalgebra) and we
//!   convert at the boundary.
//! - Walls stand just outside the floor rectangle (their inner faces are the floor edges).
//! - The floor is a thin fixed cuboid below z = 0 for physics and the plane z = 0 for rays.
//! - Rocks: the convex hull of the reference rock mesh ([`crate::scenario::rock_points`],
//!   about 0.133 × 0.111 × 0.105 m at scale 1), scaled, yawed and placed at the scenario's
//!   translation without re-centring; the same hull serves collisions, IR and cameras.
//! - UGV: a dynamic box (0.114 × 0.0535 × 0.045 m, 0.324 kg) whose translation along z and
//!   rotations about x and y are **locked** (it drives on a flat floor; roll/pitch are not
//!   modelled). Its velocity is set each step from the two track speeds, so contact with
//!   rocks and walls still stops or deflects it. It has no damping (the commanded track speed
//!   is what it drives at) and it does not touch the floor (collision groups), which saves
//!   solver work without changing anything in the plane.
//! - UAV: the rigid body's origin is the centre of mass, which docs/model.md §3.1 puts at
//!   the centroid of the four thrust centres; GPS reads that point. Collider: a 0.30 × 0.24
//!   × 0.06 m box whose bottom is 0.065 m below the centre of mass (so the start pose rests
//!   on the pad).
//! - UGV collisions are rapier `CollisionEvent::Started` events between the UGV's collider
//!   and a static collider (rock, box, wall); a contact that breaks and re-forms counts
//!   again. The floor is not in the UGV's collision groups.
//! - Ray casts against the static scene are done analytically on our own copy of each
//!   static convex solid (planes), culled by bounding spheres; a test checks them against
//!   rapier's own `QueryPipeline` with `QueryFilter::only_fixed()`.
//! - The UGV frame has its origin on the floor under the body's centre (docs/model.md §5.1); the
//!   rapier body's centre sits half the body height (plus 1 mm) above it. IR sensors and
//!   the front camera are placed from that floor origin.

use std::sync::atomic::{AtomicU32, Ordering};

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;

use crate::scenario::{Obstacle, Scenario};

/// Physics step, s (docs/model.md §1.2).
pub const STEP_S: f64 = 0.008;
/// Gravity, m/s².
pub const GRAVITY: f64 = 9.81;
/// Linear and angular damping of free bodies (docs/model.md §1.2).
pub const DAMPING: f64 = 0.5;

/// rapier solver iterations used by missions (rapier's default is 4). Our contacts are
/// simple (the UAV on its pad at take-off, the UGV against static rocks and walls).
pub const SOLVER_ITERATIONS: usize = 4;

/// UAV mass, kg (docs/model.md §3.1).
pub const UAV_MASS: f64 = 0.5066;
/// UAV diagonal body inertia, kg·m² (docs/model.md §3.1). The flight controller stays
/// stable in a plain rigid-body model anywhere between 0.001 and 0.01 per axis; this is a
/// plausible ratio for a 0.32 × 0.24 m airframe.
pub const UAV_INERTIA: [f64; 3] = [0.004, 0.006, 0.009];

/// UGV body size, m (docs/model.md §5.1).
pub const UGV_SIZE: [f64; 3] = [0.114, 0.0535, 0.045];
/// UGV mass, kg.
pub const UGV_MASS: f64 = 0.324;
/// Distance between the two tracks, m.
pub const TRACK_GAUGE: f64 = 0.0792;
/// Maximum track speed, m/s.
pub const MAX_TRACK_SPEED: f64 = 0.25;
/// Height of the IR sensors above the floor, m (docs/model.md §5.2 mounts).
pub const IR_HEIGHT: f64 = crate::ir::MOUNTS[0].position[2];

/// How far from a UGV's centre [`World::ir_rays`] culls solids, m: the rays' length and
/// more than the sensors' offsets.
const IR_REACH: f64 = crate::ir::MAX_RANGE + 0.04;
/// Largest track speed the motors allow, m/s (the reference's 10 m/s: the tracks are not
/// clipped at the drive law's 0.25 m/s, docs/model.md §5.1).
pub const MOTOR_MAX_SPEED: f64 = 10.0;

mod solids;
pub use solids::*;

/// Counts collision starts of each UGV with the static scene, and between robots
/// (rapier events).
struct CollisionCounter {
    /// The UGVs' colliders, by UGV index.
    ugvs: Vec<ColliderHandle>,
    /// Collision starts with rocks, boxes and walls, by UGV index.
    starts: Vec<AtomicU32>,
    /// Collision starts of a UGV with another UGV.
    robot_contacts: AtomicU32,
}

impl EventHandler for CollisionCounter {
    fn handle_collision_event(
        &self,
        _bodies: &RigidBodySet,
        colliders: &ColliderSet,
        event: CollisionEvent,
        _contact_pair: Option<&ContactPair>,
    ) {
        if let CollisionEvent::Started(a, b, _) = event {
            let index = |h| self.ugvs.iter().position(|u| *u == h);
            match (index(a), index(b)) {
                (Some(_), Some(_)) => {
                    self.robot_contacts.fetch_add(1, Ordering::Relaxed);
                }
                (Some(i), None) if is_static(colliders, b) => {
                    self.starts[i].fetch_add(1, Ordering::Relaxed);
                }
                (None, Some(i)) if is_static(colliders, a) => {
                    self.starts[i].fetch_add(1, Ordering::Relaxed);
                }
                _ => {}
            }
        }
    }

    fn handle_contact_force_event(
        &self,
        _dt: Real,
        _bodies: &RigidBodySet,
        _colliders: &ColliderSet,
        _contact_pair: &ContactPair,
        _total_force_magnitude: Real,
    ) {
    }

    fn handle_soft_body_tear_event(&self, _soft_bodies: &SoftBodySet, _event: &SoftBodyTearEvent) {}
}

fn is_static(colliders: &ColliderSet, h: ColliderHandle) -> bool {
    colliders
        .get(h)
        .is_some_and(|c| c.collision_groups().memberships.contains(GROUP_STATIC))
}

const GROUP_STATIC: Group = Group::GROUP_1;
const GROUP_FLOOR: Group = Group::GROUP_2;
const GROUP_UAV: Group = Group::GROUP_3;
const GROUP_UGV: Group = Group::GROUP_4;

/// A 2-D pose of the UGV.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundPose {
    /// Position (x, y), m.
    pub position: [f64; 2],
    /// Heading, rad.
    pub heading: f64,
}

/// Kinematic state of the UAV read from the physics body (ground truth).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UavState {
    /// Centre-of-mass position, m.
    pub position: Vector3<f64>,
    /// Orientation.
    pub rotation: UnitQuaternion<f64>,
    /// Angular velocity in the body frame, rad/s.
    pub body_rates: Vector3<f64>,
    /// Linear velocity of the centre of mass, world frame, m/s.
    pub velocity: Vector3<f64>,
}

/// The rapier world plus our analytic static scene.
///
/// It holds any number of UAVs and UGVs (a team of several robots), each
/// addressed by its index; the methods without an index speak of robot 0. Bodies are
/// inserted statics first, then the UGVs, then the UAVs, in order, so a one-UAV,
/// one-UGV world is the one it has always been. Robots collide with each other (UGV
/// with UGV counted in [`World::robot_contacts`]); the IR rays see the static scene only.
pub struct World {
    physics: PhysicsWorld,
    uavs: Vec<RigidBodyHandle>,
    ugvs: Vec<RigidBodyHandle>,
    /// Each UGV's pose as of the last step (read from its body once per step, not by
    /// every reader: an `atan2` each).
    ugv_poses: Vec<GroundPose>,
    counter: CollisionCounter,
    /// Per UGV, the factors its track commands are multiplied by (left, right): 1 unless
    /// track noise is on (`mission/disturbance.rs`).
    track_factors: Vec<[f64; 2]>,
    /// Per UAV, a horizontal world-frame force (gust) added to its wrench, N; `None`
    /// unless gusts are on.
    uav_gusts: Vec<Option<Vector3<f64>>>,
    /// The IR cone's ray directions in a sensor's own frame ([`crate::ir::cone_directions`]).
    cone: [[f64; 3]; crate::ir::RAYS_PER_SENSOR],
    /// Analytic copy of the static scene for ray casts.
    pub scene: StaticScene,
    /// The solids each square of the floor may have within IR reach (built with the
    /// scene; [`World::ir_rays`] culls only those).
    ir_cull: IrCull,
}

/// Squares of the floor, each with the solids (ascending indices) that may pass
/// [`World::ir_rays`]'s cull from a point in it: a superset of those that do, so that cull
/// run on them alone keeps the same ones in the same order.
#[derive(Debug, Clone)]
struct IrCull {
    /// Corner (x, y) of square (0, 0), m.
    origin: [f64; 2],
    /// Side of a square, m.
    side: f64,
    /// Squares along x and y.
    nx: usize,
    ny: usize,
    /// Square `i * ny + j`'s solids: `solids[start[k]..start[k + 1]]`.
    start: Vec<u32>,
    solids: Vec<u32>,
    /// Solids in the scene the squares were built for.
    of: usize,
}

impl IrCull {
    /// Side of a square, m.
    const SIDE: f64 = 0.25;

    /// Squares over the solids' bounding box (beyond it the cull runs over every solid).
    fn new(scene: &StaticScene, reach: f64) -> Self {
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for s in &scene.solids {
            x0 = x0.min(s.center.x - s.radius);
            x1 = x1.max(s.center.x + s.radius);
            y0 = y0.min(s.center.y - s.radius);
            y1 = y1.max(s.center.y + s.radius);
        }
        let side = Self::SIDE;
        let (nx, ny) = if x0 < x1 && y0 < y1 && (x1 - x0).max(y1 - y0) < 1e3 {
            (
                ((x1 - x0) / side).ceil() as usize + 1,
                ((y1 - y0) / side).ceil() as usize + 1,
            )
        } else {
            (0, 0)
        };
        // A margin far above the rounding of the cull's arithmetic.
        const SLACK: f64 = 1e-6;
        let h = 0.5 * side;
        // Each solid is tested only against the squares near enough to pass the first
        // (bounding-sphere) test, one square of margin each way; visited in ascending
        // order, each square's list is ascending, as a scan of every solid gives.
        let mut per_square: Vec<Vec<u32>> = vec![Vec::new(); nx * ny];
        for (k, s) in scene.solids.iter().enumerate() {
            let r = reach + s.radius + SLACK;
            let span = |c: f64, o: f64, n: usize| {
                let lo = ((c - r - h - o) / side - 0.5).floor() - 1.0;
                let hi = ((c + r + h - o) / side - 0.5).ceil() + 1.0;
                let lo = if lo.is_finite() {
                    lo.max(0.0) as usize
                } else {
                    0
                };
                let hi = if hi.is_finite() {
                    (hi.max(-1.0) + 1.0).min(n as f64) as usize
                } else {
                    n
                };
                lo..hi.max(lo)
            };
            for i in span(s.center.x, x0, nx) {
                for j in span(s.center.y, y0, ny) {
                    let (cx, cy) = (x0 + (i as f64 + 0.5) * side, y0 + (j as f64 + 0.5) * side);
                    // The floor distance from the square to the bounding sphere's centre
                    // is at most the 3-D one from any point of it at the sensors' height.
                    let dx = ((s.center.x - cx).abs() - h).max(0.0);
                    let dy = ((s.center.y - cy).abs() - h).max(0.0);
                    if dx * dx + dy * dy > r * r {
                        continue;
                    }
                    // Each plane's signed distance over the square is at least this.
                    let lower = s
                        .planes
                        .iter()
                        .map(|(n, d)| {
                            n.x * cx + n.y * cy + n.z * IR_HEIGHT
                                - d
                                - n.x.abs() * h
                                - n.y.abs() * h
                        })
                        .fold(f64::NEG_INFINITY, f64::max);
                    if lower <= reach + SLACK {
                        per_square[i * ny + j].push(k as u32);
                    }
                }
            }
        }
        let mut start = Vec::with_capacity(nx * ny + 1);
        start.push(0u32);
        let mut solids = Vec::with_capacity(per_square.iter().map(Vec::len).sum());
        for list in &per_square {
            solids.extend_from_slice(list);
            start.push(solids.len() as u32);
        }
        Self {
            origin: [x0, y0],
            side,
            nx,
            ny,
            start,
            solids,
            of: scene.solids.len(),
        }
    }

    /// The candidate solids from floor point `p`, or `None` off the squares.
    #[inline]
    fn at(&self, p: [f64; 2], scene: &StaticScene) -> Option<&[u32]> {
        if self.of != scene.solids.len() {
            return None;
        }
        let x = (p[0] - self.origin[0]) / self.side;
        let y = (p[1] - self.origin[1]) / self.side;
        if !(x >= 0.0 && y >= 0.0) {
            return None;
        }
        let (i, j) = (x as usize, y as usize);
        if i >= self.nx || j >= self.ny {
            return None;
        }
        let k = i * self.ny + j;
        Some(&self.solids[self.start[k] as usize..self.start[k + 1] as usize])
    }
}

fn v3(v: Vector3<f64>) -> Vec3 {
    Vec3::new(v.x as f32, v.y as f32, v.z as f32)
}

fn n3(v: Vec3) -> Vector3<f64> {
    Vector3::new(v.x as f64, v.y as f64, v.z as f64)
}

fn quat_n(q: Rotation) -> UnitQuaternion<f64> {
    UnitQuaternion::new_normalize(nalgebra::Quaternion::new(
        q.w as f64, q.x as f64, q.y as f64, q.z as f64,
    ))
}

impl World {
    /// Build the world of a scenario. `with_uav` adds the quadrotor (team `uav_ugv`).
    pub fn new(scenario: &Scenario, with_uav: bool) -> Self {
        let uavs = if with_uav {
            std::slice::from_ref(&scenario.uav_start)
        } else {
            &[]
        };
        Self::with_fleet(scenario, uavs, std::slice::from_ref(&scenario.ugv_start))
    }

    /// Build the world of a scenario with UAVs and UGVs at these start poses (e.g. from
    /// [`crate::scenario::fleet::start_poses`]).
    pub fn with_fleet(
        scenario: &Scenario,
        uav_starts: &[crate::scenario::Pose3],
        ugv_starts: &[crate::scenario::Pose2],
    ) -> Self {
        let mut physics = PhysicsWorld::new();
        physics.gravity = Vec3::new(0.0, 0.0, -GRAVITY as f32);
        physics.integration_parameters.dt = STEP_S as f32;
        let mut solids = Vec::new();

        // Floor.
        let a = &scenario.arena;
        let (cx, cy) = (a.center[0], a.center[1]);
        let (sx, sy) = (a.size[0], a.size[1]);
        physics.insert_collider(
            ColliderBuilder::cuboid((sx / 2.0 + 0.5) as f32, (sy / 2.0 + 0.5) as f32, 0.05)
                .translation(Vec3::new(cx as f32, cy as f32, -0.05))
                .collision_groups(InteractionGroups::new(
                    GROUP_FLOOR,
                    Group::ALL,
                    InteractionTestMode::And,
                )),
            None,
        );

        // Walls, inner faces on the floor edges.
        let (h, t) = (a.wall_height, a.wall_thickness);
        let walls = [
            (
                Vector3::new(cx - sx / 2.0 - t / 2.0, cy, h / 2.0),
                [t, sy + 2.0 * t, h],
            ),
            (
                Vector3::new(cx + sx / 2.0 + t / 2.0, cy, h / 2.0),
                [t, sy + 2.0 * t, h],
            ),
            (
                Vector3::new(cx, cy - sy / 2.0 - t / 2.0, h / 2.0),
                [sx + 2.0 * t, t, h],
            ),
            (
                Vector3::new(cx, cy + sy / 2.0 + t / 2.0, h / 2.0),
                [sx + 2.0 * t, t, h],
            ),
        ];
        for (c, size) in walls {
            solids.push(ConvexSolid::from_box(
                c,
                0.0,
                size,
                WALL_COLOR,
                SolidKind::Wall,
            ));
        }

        let static_groups =
            InteractionGroups::new(GROUP_STATIC, Group::ALL, InteractionTestMode::And);
        for o in &scenario.obstacles {
            match o {
                Obstacle::Rock(r) => {
                    let rot = Rotation3::from_axis_angle(&Vector3::z_axis(), r.yaw);
                    let c = Vector3::from(r.position);
                    let pts: Vec<Vector3<f64>> = crate::scenario::rock_points(r.scale)
                        .into_iter()
                        .map(|p| c + rot * Vector3::from(p))
                        .collect();
                    let pts32: Vec<Vec3> = pts.iter().map(|p| v3(*p)).collect();
                    // A rock too small (or too far out) for f32 to give its hull a volume
                    // has no solid to collide with or to see: it is left out rather than
                    // panic (parry's `convex_hull` unwraps; the fuzz suite found one).
                    let Ok((hv, hi)) = rapier3d::parry::transformation::try_convex_hull(&pts32)
                    else {
                        continue;
                    };
                    let hv64: Vec<Vector3<f64>> = hv.iter().map(|p| n3(*p)).collect();
                    solids.push(ConvexSolid::from_hull(
                        &hv64,
                        &hi,
                        ROCK_COLOR,
                        SolidKind::Rock,
                    ));
                    if let Some(cb) = ColliderBuilder::convex_hull(&pts32) {
                        physics.insert_collider(cb.collision_groups(static_groups), None);
                    }
                }
                Obstacle::Box(b) => {
                    solids.push(ConvexSolid::from_box(
                        Vector3::from(b.position),
                        b.yaw,
                        b.size,
                        BOX_COLOR,
                        SolidKind::Box,
                    ));
                }
            }
        }
        // Boxes and walls as rapier cuboids (rocks were inserted above).
        for s in &solids {
            if s.kind == SolidKind::Rock {
                continue;
            }
            let (c, yaw, half) = box_params(s);
            physics.insert_collider(
                ColliderBuilder::cuboid(half.x as f32, half.y as f32, half.z as f32)
                    .translation(v3(c))
                    .rotation(Vec3::new(0.0, 0.0, yaw as f32))
                    .collision_groups(static_groups),
                None,
            );
        }

        // UGVs.
        let mut ugvs = Vec::with_capacity(ugv_starts.len());
        let mut ugv_colliders = Vec::with_capacity(ugv_starts.len());
        for us in ugv_starts {
            let ugv = physics.insert_body(
                RigidBodyBuilder::dynamic()
                    .translation(Vec3::new(
                        us.position[0] as f32,
                        us.position[1] as f32,
                        (UGV_SIZE[2] / 2.0 + 0.001) as f32,
                    ))
                    .rotation(Vec3::new(0.0, 0.0, us.yaw as f32))
                    .locked_axes(
                        LockedAxes::TRANSLATION_LOCKED_Z
                            | LockedAxes::ROTATION_LOCKED_X
                            | LockedAxes::ROTATION_LOCKED_Y,
                    )
                    .linear_damping(0.0)
                    .angular_damping(0.0)
                    .gravity_scale(0.0),
            );
            let ugv_vol = UGV_SIZE[0] * UGV_SIZE[1] * UGV_SIZE[2];
            let ugv_col = physics.insert_collider(
                ColliderBuilder::cuboid(
                    (UGV_SIZE[0] / 2.0) as f32,
                    (UGV_SIZE[1] / 2.0) as f32,
                    (UGV_SIZE[2] / 2.0) as f32,
                )
                .density((UGV_MASS / ugv_vol) as f32)
                .friction(0.3)
                .active_events(ActiveEvents::COLLISION_EVENTS)
                .collision_groups(InteractionGroups::new(
                    GROUP_UGV,
                    GROUP_STATIC | GROUP_UAV | GROUP_UGV,
                    InteractionTestMode::And,
                )),
                Some(ugv),
            );
            ugvs.push(ugv);
            ugv_colliders.push(ugv_col);
        }

        // UAVs.
        let uavs: Vec<RigidBodyHandle> = uav_starts
            .iter()
            .map(|s| {
                let h = physics.insert_body(
                    RigidBodyBuilder::dynamic()
                        .translation(Vec3::new(
                            s.position[0] as f32,
                            s.position[1] as f32,
                            s.position[2] as f32,
                        ))
                        .rotation(Vec3::new(0.0, 0.0, s.yaw as f32))
                        .linear_damping(DAMPING as f32)
                        .angular_damping(DAMPING as f32)
                        .additional_mass_properties(MassProperties::new(
                            Vec3::ZERO,
                            UAV_MASS as f32,
                            Vec3::new(
                                UAV_INERTIA[0] as f32,
                                UAV_INERTIA[1] as f32,
                                UAV_INERTIA[2] as f32,
                            ),
                        ))
                        .can_sleep(false),
                );
                physics.insert_collider(
                    ColliderBuilder::cuboid(0.15, 0.12, 0.03)
                        .translation(Vec3::new(0.0, 0.0, -0.035))
                        .density(0.0)
                        .collision_groups(InteractionGroups::new(
                            GROUP_UAV,
                            Group::ALL,
                            InteractionTestMode::And,
                        )),
                    Some(h),
                );
                h
            })
            .collect();

        let mut world = Self {
            physics,
            track_factors: vec![[1.0, 1.0]; ugvs.len()],
            uav_gusts: vec![None; uavs.len()],
            uavs,
            ugv_poses: Vec::with_capacity(ugvs.len()),
            cone: crate::ir::cone_directions(),
            counter: CollisionCounter {
                starts: ugv_colliders.iter().map(|_| AtomicU32::new(0)).collect(),
                ugvs: ugv_colliders,
                robot_contacts: AtomicU32::new(0),
            },
            ugvs,
            scene: StaticScene::indexed(solids, FLOOR_COLOR),
            ir_cull: IrCull {
                origin: [0.0; 2],
                side: IrCull::SIDE,
                nx: 0,
                ny: 0,
                start: vec![0],
                solids: Vec::new(),
                of: usize::MAX,
            },
        };
        world.ir_cull = IrCull::new(&world.scene, IR_REACH);
        world.read_ugv_poses();
        world
    }

    /// Read every UGV's pose from its body (after each change of the bodies: a step).
    fn read_ugv_poses(&mut self) {
        self.ugv_poses.clear();
        for &h in &self.ugvs {
            let rb = &self.physics.bodies[h];
            let t = rb.translation();
            // Roll and pitch are locked, so the rotation is about z alone: q = (cos ψ/2, 0,
            // 0, sin ψ/2).
            let q = rb.rotation();
            let mut yaw = 2.0 * (q.z as f64).atan2(q.w as f64);
            if yaw > std::f64::consts::PI {
                yaw -= std::f64::consts::TAU;
            } else if yaw <= -std::f64::consts::PI {
                yaw += std::f64::consts::TAU;
            }
            self.ugv_poses.push(GroundPose {
                position: [t.x as f64, t.y as f64],
                heading: yaw,
            });
        }
    }

    /// Number of solver iterations rapier uses (default 4); fewer is cheaper.
    pub fn set_solver_iterations(&mut self, n: usize) {
        self.physics.integration_parameters.num_solver_iterations = n.max(1);
    }

    /// Advance rapier by one 8 ms step.
    pub fn step(&mut self) {
        let PhysicsWorld {
            gravity,
            integration_parameters,
            physics_pipeline,
            islands,
            broad_phase,
            narrow_phase,
            bodies,
            colliders,
            impulse_joints,
            multibody_joints,
            soft_bodies,
            ccd_solver,
            ..
        } = &mut self.physics;
        physics_pipeline.step(
            *gravity,
            integration_parameters,
            islands,
            broad_phase,
            narrow_phase,
            bodies,
            colliders,
            impulse_joints,
            multibody_joints,
            soft_bodies,
            ccd_solver,
            &(),
            &self.counter,
        );
        self.read_ugv_poses();
    }

    /// Collision starts of the UGV with rocks, boxes and walls so far.
    pub fn ugv_collisions(&self) -> u32 {
        self.ugv_collisions_of(0)
    }

    /// Collision starts of UGV `i` with rocks, boxes and walls so far (0 for no such UGV).
    pub fn ugv_collisions_of(&self, i: usize) -> u32 {
        self.counter
            .starts
            .get(i)
            .map_or(0, |c| c.load(Ordering::Relaxed))
    }

    /// Collision starts between two UGVs so far.
    pub fn robot_contacts(&self) -> u32 {
        self.counter.robot_contacts.load(Ordering::Relaxed)
    }

    /// UAVs and UGVs in the world.
    pub fn robot_counts(&self) -> (usize, usize) {
        (self.uavs.len(), self.ugvs.len())
    }

    /// The UAV's ground-truth state, if there is a UAV.
    pub fn uav_state(&self) -> Option<UavState> {
        self.uav_state_of(0)
    }

    /// UAV `i`'s ground-truth state, if there is one.
    pub fn uav_state_of(&self, i: usize) -> Option<UavState> {
        let rb = &self.physics.bodies[*self.uavs.get(i)?];
        let rotation = quat_n(*rb.rotation());
        let w = n3(rb.angvel());
        Some(UavState {
            position: n3(rb.translation()),
            rotation,
            body_rates: rotation.inverse() * w,
            velocity: n3(rb.linvel()),
        })
    }

    /// Apply a body-frame force and torque (about the centre of mass) to the UAV for the
    /// next step (replacing the previous step's).
    pub fn apply_uav_wrench(&mut self, force_body: Vector3<f64>, torque_body: Vector3<f64>) {
        self.apply_uav_wrench_of(0, force_body, torque_body);
    }

    /// [`World::apply_uav_wrench`] for UAV `i` (nothing without it).
    pub fn apply_uav_wrench_of(
        &mut self,
        i: usize,
        force_body: Vector3<f64>,
        torque_body: Vector3<f64>,
    ) {
        let Some(&h) = self.uavs.get(i) else { return };
        let rb = &mut self.physics.bodies[h];
        let r = quat_n(*rb.rotation());
        rb.reset_forces(false);
        rb.reset_torques(false);
        rb.add_force(v3(r * force_body), true);
        rb.add_torque(v3(r * torque_body), true);
        if let Some(gust) = self.uav_gusts[i] {
            rb.add_force(v3(gust), true);
        }
    }

    /// Set UAV `i`'s gust: a world-frame force added to every wrench it is given until
    /// changed (`None`: no gust).
    pub fn set_uav_gust(&mut self, i: usize, gust: Option<Vector3<f64>>) {
        if let Some(g) = self.uav_gusts.get_mut(i) {
            *g = gust;
        }
    }

    /// Set the factors UGV `i`'s left and right track commands are multiplied by (motor
    /// and track-slip variation; `[1, 1]`: the commands as given).
    pub fn set_track_factors(&mut self, i: usize, factors: [f64; 2]) {
        if let Some(f) = self.track_factors.get_mut(i) {
            *f = factors;
        }
    }

    /// The UGV's ground-truth pose.
    pub fn ugv_pose(&self) -> GroundPose {
        self.ugv_pose_of(0)
    }

    /// UGV `i`'s ground-truth pose (panics without it: every team has its UGVs).
    pub fn ugv_pose_of(&self, i: usize) -> GroundPose {
        self.ugv_poses[i]
    }

    /// Set the UGV's velocity from its two track speeds (m/s, clamped to the motors'
    /// ±[`MOTOR_MAX_SPEED`]: the drive law's own speeds pass unclipped, docs/model.md §5.1).
    pub fn drive_ugv(&mut self, left: f64, right: f64) {
        self.drive_ugv_of(0, left, right);
    }

    /// [`World::drive_ugv`] for UGV `i`.
    pub fn drive_ugv_of(&mut self, i: usize, left: f64, right: f64) {
        // × 1.0 exactly unless track noise is on: the commands unchanged, bit for bit.
        let [fl, fr] = self.track_factors[i];
        let l = (left * fl).clamp(-MOTOR_MAX_SPEED, MOTOR_MAX_SPEED);
        let r = (right * fr).clamp(-MOTOR_MAX_SPEED, MOTOR_MAX_SPEED);
        let v = (l + r) / 2.0;
        let w = (r - l) / TRACK_GAUGE;
        let heading = self.ugv_pose_of(i).heading;
        let rb = &mut self.physics.bodies[self.ugvs[i]];
        let moving = v != 0.0 || w != 0.0;
        rb.set_linvel(
            Vec3::new((v * heading.cos()) as f32, (v * heading.sin()) as f32, 0.0),
            moving,
        );
        rb.set_angvel(Vec3::new(0.0, 0.0, w as f32), moving);
    }

    /// The world-frame origins and ray directions of the 16 IR rays, `[sensor][ray]`, of a
    /// UGV at `pose`: sensors at their [`crate::ir::MOUNTS`] in the UGV frame, each
    /// casting the cone of [`crate::ir::cone_directions`] about its axis.
    fn ir_geometry(&self, pose: &GroundPose) -> [([f64; 3], [[f64; 3]; 4]); 4] {
        let (sh, ch) = pose.heading.sin_cos();
        // Sensor axes are the heading turned by multiples of 90°: no further sin/cos.
        let axes = [[ch, sh], [-sh, ch], [-ch, -sh], [sh, -ch]];
        std::array::from_fn(|k| {
            let m = crate::ir::MOUNTS[k].position;
            let origin = [
                pose.position[0] + ch * m[0] - sh * m[1],
                pose.position[1] + sh * m[0] + ch * m[1],
                m[2],
            ];
            let [ax, ay] = axes[k];
            let dirs = self
                .cone
                .map(|[a, b, z]| [a * ax - b * ay, a * ay + b * ax, z]);
            (origin, dirs)
        })
    }

    /// What the 16 IR rays of a UGV at `pose` return, `[sensor][ray]` (sensors front,
    /// left, back, right; rays axial first): hit distance from the sensor and the hit
    /// solid's reflectance, or [`crate::ir::IrRay::MISS`] when no static solid is within
    /// the 0.4 m ray length. Victims are invisible to IR (see `ir.rs`).
    pub fn ir_rays(&self, pose: &GroundPose) -> [[crate::ir::IrRay; 4]; 4] {
        use crate::ir::{IrRay, MAX_RANGE};
        let mut out = [[IrRay::MISS; 4]; 4];
        let centre = Vector3::new(pose.position[0], pose.position[1], IR_HEIGHT);
        // Cull once per step: only solids that can be within reach of a sensor. The largest
        // signed plane distance of a convex solid is a lower bound of the distance to it.
        let reach = IR_REACH;
        let mut near = [0usize; 16];
        let mut n_near = 0;
        let mut cull = |i: usize| {
            let s = &self.scene.solids[i];
            if (s.center - centre).norm_squared() > (reach + s.radius).powi(2) {
                return;
            }
            let lower = s
                .planes
                .iter()
                .map(|(n, d)| n.dot(&centre) - d)
                .fold(f64::NEG_INFINITY, f64::max);
            if lower <= reach && n_near < near.len() {
                near[n_near] = i;
                n_near += 1;
            }
        };
        // Only the solids of the robot's square can pass (the same ones, in order).
        match self.ir_cull.at(pose.position, &self.scene) {
            Some(cands) => cands.iter().for_each(|&i| cull(i as usize)),
            None => (0..self.scene.solids.len()).for_each(&mut cull),
        }
        if n_near == 0 {
            return out;
        }
        for (sensor, (origin, dirs)) in out.iter_mut().zip(self.ir_geometry(pose)) {
            let o = Vector3::from(origin);
            let dirs = dirs.map(Vector3::from);
            // Each ray's nearest hit so far, solid by solid (a later solid at the same
            // distance wins, as cast one by one).
            let mut limit = [MAX_RANGE; 4];
            for &i in &near[..n_near] {
                let s = &self.scene.solids[i];
                let live: [bool; 4] = std::array::from_fn(|j| s.sphere_hit(&o, &dirs[j], limit[j]));
                if !live.iter().any(|&l| l) {
                    continue;
                }
                for (j, hit) in s
                    .cast_rays_from(&o, &dirs, live, limit)
                    .into_iter()
                    .enumerate()
                {
                    if let Some(t) = hit {
                        limit[j] = t;
                        sensor[j] = IrRay {
                            distance: t,
                            reflectance: s.reflectance,
                        };
                    }
                }
            }
        }
        out
    }

    /// The 16 ray distances of [`World::ir_rays`] computed by rapier's `QueryPipeline`
    /// against fixed colliders only (the reference for the analytic casts in tests;
    /// slower); `f64::INFINITY` where nothing is hit within 0.4 m.
    pub fn ir_ray_distances_rapier(&self, pose: &GroundPose) -> [[f64; 4]; 4] {
        let mut out = [[f64::INFINITY; 4]; 4];
        let qp =
            self.physics
                .query_pipeline_with_filter(QueryFilter::only_fixed().groups(
                    InteractionGroups::new(Group::ALL, GROUP_STATIC, InteractionTestMode::And),
                ));
        for (sensor, (origin, dirs)) in out.iter_mut().zip(self.ir_geometry(pose)) {
            for (ray, dir) in sensor.iter_mut().zip(dirs) {
                let r = Ray::new(v3(Vector3::from(origin)), v3(Vector3::from(dir)));
                if let Some((_, t)) = qp.cast_ray(&r, crate::ir::MAX_RANGE as f32, true) {
                    *ray = t as f64;
                }
            }
        }
        out
    }
}

/// Centre, yaw and half extents of a box solid built by `from_box`.
fn box_params(s: &ConvexSolid) -> (Vector3<f64>, f64, Vector3<f64>) {
    let ax = s.planes[0].0;
    let yaw = ax.y.atan2(ax.x);
    let mut half = Vector3::zeros();
    for k in 0..3 {
        let (n, d) = s.planes[2 * k];
        let (_, d2) = s.planes[2 * k + 1];
        half[k] = (d + d2) / 2.0;
        let _ = n;
    }
    (s.center, yaw, half)
}

/// A rotation matrix from an axis-angle (axis normalised; zero axis → identity).
pub fn axis_angle(axis: [f64; 3], angle: f64) -> Matrix3<f64> {
    let a = Vector3::from(axis);
    let n = a.norm();
    if n < 1e-12 || !n.is_finite() {
        return Matrix3::identity();
    }
    *Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(a / n), angle).matrix()
}

#[cfg(test)]
mod tests;
