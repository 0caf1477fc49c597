//! Scenes: the static world of a scenario (floor, rocks, obstacles, start markers) drawn
//! once, and the scene updates that carry it with the changing entities.

use sim_core::scenario::{Obstacle, Rock, RockMesh, rock_mesh};
use sim_core::{Scenario, Team};

use super::messages::*;
use super::{Outbox, Topic};

/// A whole-scene `foxglove.SceneUpdate` on `topic`: delete every entity of the topic, then
/// set `fixed` (already serialised, comma-separated) and `entities`.
pub(super) fn push_scene(
    out: &mut Outbox,
    topic: Topic,
    ns: u64,
    fixed: &[u8],
    entities: &[Entity],
) {
    let ts = Time::of(ns);
    out.push_raw(topic, ns, |buf| {
        buf.extend_from_slice(b"{\"deletions\":[");
        serde_json::to_writer(
            &mut *buf,
            &serde_json::json!({ "timestamp": ts, "type": 1, "id": "" }),
        )
        .expect("serialising a deletion");
        buf.extend_from_slice(b"],\"entities\":[");
        buf.extend_from_slice(fixed);
        for (k, e) in entities.iter().enumerate() {
            if k > 0 || !fixed.is_empty() {
                buf.push(b',');
            }
            serde_json::to_writer(&mut *buf, e).expect("serialising an entity");
        }
        buf.extend_from_slice(b"]}");
    });
}

pub(super) fn label(at: V3, text: String) -> Text {
    Text {
        pose: pose(at, IDENTITY),
        billboard: true,
        font_size: 12.0,
        scale_invariant: true,
        color: rgba([1.0, 1.0, 1.0], 1.0),
        text,
    }
}

/// The entities that never change (floor, walls, rocks, boxes, the planned coverage path,
/// the robots' bodies), serialised once: a comma-separated list of entities.
pub(super) fn static_world(scenario: &Scenario, team: Team, ns: u64) -> Vec<u8> {
    use sim_core::world::{BOX_COLOR, FLOOR_COLOR, ROCK_COLOR, UGV_SIZE, WALL_COLOR};
    let a = &scenario.arena;
    let (cx, cy, sx, sy) = (a.center[0], a.center[1], a.size[0], a.size[1]);
    let (h, t) = (a.wall_height, a.wall_thickness);
    let mut entities = Vec::new();

    let mut floor = Entity::new(ns, "world", "floor");
    floor.cubes.push(Shape {
        pose: pose(v3(cx, cy, -0.005), IDENTITY),
        size: v3(sx, sy, 0.01),
        color: rgba(FLOOR_COLOR, 1.0),
    });
    entities.push(floor);

    // As sim-core builds them: inner faces on the floor's edges.
    let mut walls = Entity::new(ns, "world", "walls");
    for (c, size) in [
        ([cx - sx / 2.0 - t / 2.0, cy], [t, sy + 2.0 * t]),
        ([cx + sx / 2.0 + t / 2.0, cy], [t, sy + 2.0 * t]),
        ([cx, cy - sy / 2.0 - t / 2.0], [sx + 2.0 * t, t]),
        ([cx, cy + sy / 2.0 + t / 2.0], [sx + 2.0 * t, t]),
    ] {
        walls.cubes.push(Shape {
            pose: pose(v3(c[0], c[1], h / 2.0), IDENTITY),
            size: v3(size[0], size[1], h),
            color: rgba(WALL_COLOR, 0.5),
        });
    }
    entities.push(walls);

    let mesh = rock_mesh();
    let mut rocks = Entity::new(ns, "world", "rocks");
    let mut boxes = Entity::new(ns, "world", "boxes");
    // An imported site's walls and unknown space (docs/sites.md), as entities of their own.
    let mut site_walls = Entity::new(ns, "world", "site_walls");
    let mut unknown = Entity::new(ns, "world", "site_unknown");
    use sim_core::scenario::import::{UNKNOWN_BOX, WALL_BOX};
    for o in &scenario.obstacles {
        match o {
            Obstacle::Rock(r) => rocks.triangles.push(rock_triangles(mesh, r, ROCK_COLOR)),
            Obstacle::Box(b) => {
                let (into, color) = match b.name.as_deref() {
                    Some(WALL_BOX) => (&mut site_walls, rgba(WALL_COLOR, 1.0)),
                    Some(UNKNOWN_BOX) => (&mut unknown, rgba(BOX_COLOR, 0.35)),
                    _ => (&mut boxes, rgba(BOX_COLOR, 1.0)),
                };
                into.cubes.push(Shape {
                    pose: pose(
                        v3(b.position[0], b.position[1], b.position[2]),
                        yaw_quat(b.yaw),
                    ),
                    size: v3(b.size[0], b.size[1], b.size[2]),
                    color,
                });
            }
        }
    }
    entities.push(rocks);
    entities.push(boxes);
    for e in [site_walls, unknown] {
        if !e.cubes.is_empty() {
            entities.push(e);
        }
    }

    let mut coverage = Entity::new(ns, "world", "coverage_path");
    // A team of several robots: each robot's own strip (as sim-core splits the lanes).
    let starts = (!team.is_single())
        .then(|| {
            sim_core::scenario::fleet::start_poses(
                scenario,
                usize::from(team.uavs),
                usize::from(team.ugvs),
            )
        })
        .flatten();
    // The UAVs' coverage paths (either drone kind) or the SLAM robots' scan lanes; the
    // explorer follows no fixed path.
    let paths: Vec<Vec<V3>> = match (team.ugv_controller, starts) {
        (_, Some((uavs, _))) if team.has_uavs() => {
            sim_core::scenario::fleet::uav_paths(scenario, &uavs)
                .iter()
                .map(|p| p.iter().map(|q| v3(q[0], q[1], q[2])).collect())
                .collect()
        }
        (_, None) if team.has_uavs() => vec![
            scenario
                .uav_path()
                .iter()
                .map(|p| v3(p[0], p[1], p[2]))
                .collect(),
        ],
        (sim_core::UgvController::Slam, Some((_, ugvs))) => {
            sim_core::scenario::fleet::ugv_scan_paths(scenario, &ugvs)
                .iter()
                .map(|p| p.iter().map(|q| v3(q[0], q[1], 0.01)).collect())
                .collect()
        }
        (sim_core::UgvController::Slam, None) => vec![
            scenario
                .ugv_scan_path()
                .iter()
                .map(|p| v3(p[0], p[1], 0.01))
                .collect(),
        ],
        (sim_core::UgvController::DroneGuided | sim_core::UgvController::Explorer, _) => Vec::new(),
    };
    for points in paths {
        coverage.lines.push(Line {
            kind: 0,
            pose: pose(v3(0.0, 0.0, 0.0), IDENTITY),
            thickness: 0.015,
            scale_invariant: false,
            points,
            color: rgba(COVERAGE, 0.8),
        });
    }
    entities.push(coverage);

    let mut ugv = Entity::new(ns, "ugv", "ugv/body");
    ugv.frame_locked = true;
    ugv.cubes.push(Shape {
        pose: pose(v3(0.0, 0.0, UGV_SIZE[2] / 2.0), IDENTITY),
        size: v3(UGV_SIZE[0], UGV_SIZE[1], UGV_SIZE[2]),
        color: rgba(UGV_BODY, 1.0),
    });
    entities.push(ugv);
    if team.has_uavs() {
        let mut uav = Entity::new(ns, "uav", "uav/body");
        uav.frame_locked = true;
        uav.cubes.push(Shape {
            pose: pose(v3(0.0, 0.0, 0.0), IDENTITY),
            size: v3(UAV_DRAWN[0], UAV_DRAWN[1], UAV_DRAWN[2]),
            color: rgba(UAV_BODY, 0.9),
        });
        entities.push(uav);
    }

    let mut out = Vec::new();
    for (k, e) in entities.iter().enumerate() {
        if k > 0 {
            out.push(b',');
        }
        serde_json::to_writer(&mut out, e).expect("serialising an entity");
    }
    out
}

pub(super) fn rock_triangles(mesh: &RockMesh, r: &Rock, color: [f64; 3]) -> Triangles {
    Triangles {
        pose: pose(
            v3(r.position[0], r.position[1], r.position[2]),
            yaw_quat(r.yaw),
        ),
        points: mesh
            .vertices
            .iter()
            .map(|p| v3(p[0] * r.scale, p[1] * r.scale, p[2] * r.scale))
            .collect(),
        color: rgba(color, 1.0),
        indices: mesh.triangles.iter().flatten().copied().collect(),
    }
}
