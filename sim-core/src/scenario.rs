//! Scenarios as data (SPEC §2, §6): the serde model of `shared/scenarios/*.json`.
//!
//! OWNED BY THE sim-core WORK: validation, built-ins, generator and waypoint generation
//! are filled in there. The field names below are the file format and must keep loading.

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
