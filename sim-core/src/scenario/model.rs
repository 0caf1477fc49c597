//! The scenario file format: the serde model of a scenario (arena, obstacles, victims,
//! start poses, waypoint lists), its error type and the limits validation enforces
//! (docs/model.md §2, §7).

use serde::{Deserialize, Serialize};

/// A whole scenario: arena, obstacles, victims, start poses and optional waypoint lists.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Unique name (built-ins: `scenario-1`, `scenario-2`).
    pub name: String,
    /// Free text shown to users.
    #[serde(default)]
    pub description: String,
    /// The floor and its walls.
    pub arena: Arena,
    /// UAV start pose.
    pub uav_start: Pose3,
    /// UGV start pose.
    pub ugv_start: Pose2,
    /// Start poses of UAVs 1, 2, … of a team of several (UAV 0 starts at `uav_start`);
    /// robots beyond the list are placed by `fleet::start_poses`' rule.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub uav_starts: Vec<Pose3>,
    /// Start poses of UGVs 1, 2, … (UGV 0 starts at `ugv_start`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub ugv_starts: Vec<Pose2>,
    /// UAV coverage path (x, y, altitude); generated when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uav_waypoints: Option<Vec<[f64; 3]>>,
    /// SLAM scan waypoints (x, y); generated when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ugv_scan_waypoints: Option<Vec<[f64; 2]>>,
    /// Static obstacles.
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
    /// Victims to find and reach.
    pub victims: Vec<Victim>,
}

/// A rectangular floor with walls.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Arena {
    /// Floor centre (x, y).
    pub center: [f64; 2],
    /// Floor size (x, y).
    pub size: [f64; 2],
    /// Wall height, m.
    pub wall_height: f64,
    /// Wall thickness, m.
    pub wall_thickness: f64,
}

/// A 3-D start position with a yaw.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pose3 {
    /// Position (x, y, z).
    pub position: [f64; 3],
    /// Yaw, rad from +x counter-clockwise.
    #[serde(default)]
    pub yaw: f64,
}

/// A ground-plane start position with a yaw.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pose2 {
    /// Position (x, y).
    pub position: [f64; 2],
    /// Yaw, rad from +x counter-clockwise.
    #[serde(default)]
    pub yaw: f64,
}

/// A static obstacle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Obstacle {
    /// A rough convex rock, about 0.133 × 0.111 × 0.105 m at scale 1.
    Rock(Rock),
    /// A solid box.
    Box(BoxObstacle),
}

/// A rock.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rock {
    /// Centre.
    pub position: [f64; 3],
    /// Uniform scale.
    pub scale: f64,
    /// Yaw about z, rad.
    #[serde(default)]
    pub yaw: f64,
}

/// A box obstacle (e.g. the take-off pad).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxObstacle {
    /// Centre.
    pub position: [f64; 3],
    /// Full size (x, y, z).
    pub size: [f64; 3],
    /// Optional name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Yaw about z, rad.
    #[serde(default)]
    pub yaw: f64,
}

/// A victim mannequin (visual only).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Victim {
    /// Identifier, unique in the scenario.
    pub id: String,
    /// Lying or sitting.
    pub posture: Posture,
    /// Position of the mannequin's origin.
    pub position: [f64; 3],
    /// Axis-angle rotation.
    pub rotation: AxisAngle,
    /// Uniform scale (0.25 in the built-ins).
    pub scale: f64,
    /// Shirt colour, RGB in [0, 1].
    pub shirt_color: [f64; 3],
}

/// Victim posture.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Posture {
    /// Lying face up, body along local y.
    FaceUp,
    /// Sitting, body rising along local y.
    Sitting,
}

/// An axis-angle rotation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisAngle {
    /// Rotation axis (normalised on use).
    pub axis: [f64; 3],
    /// Angle, rad.
    pub angle: f64,
}

/// Why a scenario was rejected; `field` names the offending field (a JSON path such as
/// `victims[1].position`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct ScenarioError {
    /// JSON path of the field that is wrong.
    pub field: String,
    /// What is wrong with it.
    pub message: String,
}

impl ScenarioError {
    /// An error about `field` (a JSON path).
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            message: message.into(),
        }
    }
}

/// Most objects (obstacles + victims) a scenario may hold: room for an imported site's
/// walls (a 100 × 100 m site at 0.05 m merges into thousands of boxes, docs/sites.md).
pub const MAX_OBJECTS: usize = 50_000;

/// Most victims a scenario may hold (within [`MAX_OBJECTS`]): a site's walls need the
/// room, its casualties do not; a placer asked for more is refused, not truncated.
pub const MAX_VICTIMS: usize = 1_000;

/// Height of the UGV body's centre above the floor, m (half its 0.045 m height plus
/// clearance): a UGV start inside a box at this height is rejected.
pub const UGV_BODY_CENTRE_Z: f64 = 0.03;

/// Most waypoints in either list.
pub const MAX_WAYPOINTS: usize = 10_000;

/// Longest scenario name, characters.
pub const MAX_NAME_LEN: usize = 100;

/// Longest description, characters.
pub const MAX_DESCRIPTION_LEN: usize = 10_000;

/// Largest arena side, m. Keeps the occupancy grid (cells of 0.195 m) bounded.
pub const MAX_ARENA_SIDE: f64 = 200.0;

/// Largest rock scale, box side or victim scale accepted.
pub const MAX_OBJECT_SIZE: f64 = 100.0;

/// Smallest rock scale (a rock about 1.3 mm across): below it the rock's hull has no
/// volume in the physics engine's single precision.
pub const MIN_ROCK_SCALE: f64 = 0.01;

/// Highest start altitude or waypoint altitude, m.
pub const MAX_ALTITUDE: f64 = 100.0;

impl Arena {
    /// The floor's extent: `[x_min, x_max, y_min, y_max]`.
    pub fn bounds(&self) -> [f64; 4] {
        [
            self.center[0] - 0.5 * self.size[0],
            self.center[0] + 0.5 * self.size[0],
            self.center[1] - 0.5 * self.size[1],
            self.center[1] + 0.5 * self.size[1],
        ]
    }

    /// Is the ground point `p` on the floor (edges included)?
    pub fn contains(&self, p: [f64; 2]) -> bool {
        let [x0, x1, y0, y1] = self.bounds();
        (x0..=x1).contains(&p[0]) && (y0..=y1).contains(&p[1])
    }

    /// The 4 × 4 m floor centred at (2.03, 1.97) with 0.6 m walls of both study scenarios.
    pub fn builtin() -> Self {
        Self {
            center: [2.03, 1.97],
            size: [4.0, 4.0],
            wall_height: 0.6,
            wall_thickness: 0.01,
        }
    }

    /// Is this (to 1 mm) the built-in study arena? The occupancy grid uses the study's
    /// exact bounds there.
    pub fn is_builtin(&self) -> bool {
        let b = Self::builtin();
        (0..2).all(|k| {
            (self.center[k] - b.center[k]).abs() < 1e-3 && (self.size[k] - b.size[k]).abs() < 1e-3
        })
    }
}

/// Most UAVs in a team.
pub const MAX_UAVS: u8 = 4;
/// Most UGVs in a team.
pub const MAX_UGVS: u8 = 4;

/// A victim counts as reached within this distance of a ground robot's centre, m
/// (docs/model.md §6.2); the layouts' reachability check uses it too.
pub const REACH_RADIUS: f64 = 0.25;
