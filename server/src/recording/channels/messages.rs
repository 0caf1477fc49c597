//! The message shapes a recording writes (the Foxglove well-known types and our own
//! `sar.MissionState`), numbers rounded for the players, and the colours things are drawn in.

use serde::Serialize;

// ---- message bodies (Foxglove field names) ----

#[derive(Serialize, Clone, Copy)]
pub(super) struct Time {
    pub(super) sec: u64,
    pub(super) nsec: u32,
}

impl Time {
    pub(super) fn of(ns: u64) -> Self {
        Self {
            sec: ns / 1_000_000_000,
            nsec: (ns % 1_000_000_000) as u32,
        }
    }
}

#[derive(Serialize, Clone, Copy)]
pub(super) struct V3 {
    pub(super) x: f64,
    pub(super) y: f64,
    pub(super) z: f64,
}

#[derive(Serialize, Clone, Copy)]
pub(super) struct Quat {
    pub(super) x: f64,
    pub(super) y: f64,
    pub(super) z: f64,
    pub(super) w: f64,
}

#[derive(Serialize, Clone, Copy)]
pub(super) struct Pose {
    pub(super) position: V3,
    pub(super) orientation: Quat,
}

#[derive(Serialize, Clone, Copy)]
pub(super) struct Rgba {
    pub(super) r: f64,
    pub(super) g: f64,
    pub(super) b: f64,
    pub(super) a: f64,
}

pub(super) fn mm(v: f64) -> f64 {
    (v * 1e4).round() / 1e4
}

pub(super) fn unit(v: f64) -> f64 {
    (v * 1e5).round() / 1e5
}

/// A plotted value to 3 decimals (mm, mm/s, mrad): finer than any plot shows.
pub(super) fn milli(v: f64) -> f64 {
    (v * 1e3).round() / 1e3
}

pub(super) fn v3(x: f64, y: f64, z: f64) -> V3 {
    V3 {
        x: mm(x),
        y: mm(y),
        z: mm(z),
    }
}

pub(super) const IDENTITY: Quat = Quat {
    x: 0.0,
    y: 0.0,
    z: 0.0,
    w: 1.0,
};

pub(super) fn yaw_quat(yaw: f64) -> Quat {
    let (s, c) = (0.5 * yaw).sin_cos();
    Quat {
        x: 0.0,
        y: 0.0,
        z: unit(s),
        w: unit(c),
    }
}

/// Roll, pitch, yaw (rad, applied as Rz·Ry·Rx) as a quaternion.
pub(super) fn rpy_quat([roll, pitch, yaw]: [f64; 3]) -> Quat {
    let (sr, cr) = (0.5 * roll).sin_cos();
    let (sp, cp) = (0.5 * pitch).sin_cos();
    let (sy, cy) = (0.5 * yaw).sin_cos();
    Quat {
        x: unit(sr * cp * cy - cr * sp * sy),
        y: unit(cr * sp * cy + sr * cp * sy),
        z: unit(cr * cp * sy - sr * sp * cy),
        w: unit(cr * cp * cy + sr * sp * sy),
    }
}

pub(super) fn pose(p: V3, q: Quat) -> Pose {
    Pose {
        position: p,
        orientation: q,
    }
}

pub(super) fn rgba([r, g, b]: [f64; 3], a: f64) -> Rgba {
    Rgba { r, g, b, a }
}

#[derive(Serialize, Clone)]
pub(super) struct Transform<'a> {
    pub(super) timestamp: Time,
    pub(super) parent_frame_id: &'static str,
    pub(super) child_frame_id: &'a str,
    pub(super) translation: V3,
    pub(super) rotation: Quat,
}

impl<'a> Transform<'a> {
    /// `world → child` at `timestamp`.
    pub(super) fn in_world(
        timestamp: Time,
        child: &'a str,
        translation: V3,
        rotation: Quat,
    ) -> Self {
        Self {
            timestamp,
            parent_frame_id: "world",
            child_frame_id: child,
            translation,
            rotation,
        }
    }
}

#[derive(Serialize)]
pub(super) struct Transforms<'a> {
    pub(super) transforms: &'a [Transform<'a>],
}

#[derive(Serialize)]
pub(super) struct Shape {
    pub(super) pose: Pose,
    pub(super) size: V3,
    pub(super) color: Rgba,
}

#[derive(Serialize)]
pub(super) struct Line {
    #[serde(rename = "type")]
    pub(super) kind: u8,
    pub(super) pose: Pose,
    pub(super) thickness: f64,
    pub(super) scale_invariant: bool,
    pub(super) points: Vec<V3>,
    pub(super) color: Rgba,
}

#[derive(Serialize)]
pub(super) struct Triangles {
    pub(super) pose: Pose,
    pub(super) points: Vec<V3>,
    pub(super) color: Rgba,
    pub(super) indices: Vec<u32>,
}

#[derive(Serialize)]
pub(super) struct Text {
    pub(super) pose: Pose,
    pub(super) billboard: bool,
    pub(super) font_size: f64,
    pub(super) scale_invariant: bool,
    pub(super) color: Rgba,
    pub(super) text: String,
}

#[derive(Serialize)]
pub(super) struct Duration {
    pub(super) sec: i64,
    pub(super) nsec: u32,
}

#[derive(Serialize, Default)]
pub(super) struct Entity {
    pub(super) timestamp: Option<Time>,
    pub(super) frame_id: &'static str,
    pub(super) id: String,
    pub(super) lifetime: Option<Duration>,
    pub(super) frame_locked: bool,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub(super) cubes: Vec<Shape>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub(super) spheres: Vec<Shape>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub(super) lines: Vec<Line>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub(super) triangles: Vec<Triangles>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub(super) texts: Vec<Text>,
}

impl Entity {
    pub(super) fn new(ns: u64, frame_id: &'static str, id: impl Into<String>) -> Self {
        Self {
            timestamp: Some(Time::of(ns)),
            frame_id,
            id: id.into(),
            // Zero: until replaced or deleted.
            lifetime: Some(Duration { sec: 0, nsec: 0 }),
            ..Self::default()
        }
    }
}

#[derive(Serialize)]
pub(super) struct PathPoses<'a> {
    pub(super) timestamp: Time,
    pub(super) frame_id: &'static str,
    pub(super) poses: &'a [Pose],
}

#[derive(Serialize)]
pub(super) struct GridField {
    pub(super) name: &'static str,
    pub(super) offset: u32,
    #[serde(rename = "type")]
    pub(super) kind: u8,
}

#[derive(Serialize)]
pub(super) struct Vector2 {
    pub(super) x: f64,
    pub(super) y: f64,
}

#[derive(Serialize)]
pub(super) struct GridMessage<'a> {
    pub(super) timestamp: Time,
    pub(super) frame_id: &'static str,
    pub(super) pose: Pose,
    pub(super) column_count: usize,
    pub(super) cell_size: Vector2,
    pub(super) row_stride: usize,
    pub(super) cell_stride: usize,
    pub(super) fields: [GridField; 1],
    pub(super) data: &'a str,
}

#[derive(Serialize)]
pub(super) struct LogMessage<'a> {
    pub(super) timestamp: Time,
    pub(super) level: u8,
    pub(super) message: &'a str,
    pub(super) name: &'a str,
    pub(super) file: &'static str,
    pub(super) line: u32,
}

#[derive(Serialize)]
pub(super) struct AgentState<'a> {
    pub(super) state: &'a str,
    pub(super) x: f64,
    pub(super) y: f64,
    pub(super) z: f64,
    pub(super) yaw: f64,
    pub(super) speed_mps: f64,
    pub(super) distance_m: f64,
    /// A UAV's state of charge, 0–1 (absent for the UGV and an unlimited battery).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) battery: Option<f64>,
}

#[derive(Serialize)]
pub(super) struct MissionState<'a> {
    pub(super) t: f64,
    pub(super) ugv: AgentState<'a>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) uav: Option<AgentState<'a>>,
    /// Every UAV's state of charge in id order (`uav`, `uav1`, …; absent with an
    /// unlimited battery).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub(super) uav_batteries: Vec<f64>,
    pub(super) victims_total: usize,
    pub(super) victims_tagged: usize,
    pub(super) victims_reached: usize,
    pub(super) detections: usize,
}

// ---- colours of the scene ----

pub(super) const UNTAGGED: [f64; 3] = [1.0, 0.75, 0.1];
pub(super) const TAGGED: [f64; 3] = sim_core::camera::TAGGED_SHIRT;
pub(super) const REACHED: [f64; 3] = [0.1, 0.8, 0.25];
pub(super) const COVERAGE: [f64; 3] = [0.2, 0.75, 0.95];
pub(super) const TARGET: [f64; 3] = [1.0, 0.9, 0.0];
pub(super) const DETOUR: [f64; 3] = [1.0, 0.45, 0.0];
pub(super) const ESTIMATE: [f64; 3] = [0.85, 0.2, 0.85];
/// An explorer's frontier cell.
pub(super) const FRONTIER: [f64; 3] = [0.0, 0.8, 0.8];
/// An explorer's estimate not yet believed (too few sightings).
pub(super) const CANDIDATE: [f64; 3] = [0.6, 0.6, 0.6];
pub(super) const UGV_BODY: [f64; 3] = [0.15, 0.35, 0.9];
pub(super) const UAV_BODY: [f64; 3] = [0.95, 0.95, 0.95];

/// UAV body drawn in the `uav` frame (frame size and arm span of the quadrotor), m.
pub(super) const UAV_DRAWN: [f64; 3] = [0.3, 0.3, 0.05];
/// Height of the sphere drawn for a victim above its origin, m.
pub(super) const VICTIM_MARK_Z: f64 = 0.1;
