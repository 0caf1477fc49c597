//! A site becomes a scenario (docs/sites.md, "Conversion"):
//!
//! - **Arena**: a raster map is cropped to the bounding box of its known cells (free or
//!   occupied; a ROS map's unknown margin is not kept) and the arena is that rectangle;
//!   a Webots world keeps its arena.
//! - **Walls**: occupied cells become boxes of the wall height (default
//!   [`DEFAULT_WALL_HEIGHT`], the study arena's walls), merged into maximal rectangles and
//!   named [`WALL_BOX`]; unknown cells become boxes of the same height named
//!   [`UNKNOWN_BOX`], so that no robot drives and no victim lies there.
//! - **Start poses**: the file's (Webots `Mavic2Pro` and ground robot) when it has both;
//!   else the rule: the floor point nearest the origin point (the map frame's (0, 0) for a
//!   ROS map, the lower-left corner for a MovingAI map, the arena's centre for a world, or
//!   the point given) with [`PAD_CLEARANCE`] to every wall, unknown cell and edge. The
//!   take-off pad (as the generator's, 0.6 × 0.6 m at 0.29–0.39 m) is put there, the drone
//!   on it and the ground robot beneath it (it drives under the pad, as in the study).
//! - **Victims**: the file's; or, with `victims`, that many placed by seed on floor
//!   reachable from the ground robot's start, lying or sitting as the layouts place them;
//!   a file without victims needs `victims`.
//! - **The drone's coverage path**: [`super::super::site_coverage_path`] over the floor
//!   at the survey altitude above the highest obstacle plus [`SITE_ALTITUDE_MARGIN`]; a
//!   world whose obstacles the study's 2.0 m survey clears keeps the study's path.

use super::super::floor::{FloorMap, site_coverage_path};
use super::super::{
    Arena, AxisAngle, BoxObstacle, DEFAULT_UAV_ALTITUDE, MAX_NAME_LEN, Obstacle, Pose2, Pose3,
    Posture, Scenario, Victim,
};
use super::{Cell, Floor, ImportOptions, OccupancyGrid, ParseError, Site, merge_rectangles, stem};

/// Height of walls made from occupied cells when none is given, m: the study arena's.
pub const DEFAULT_WALL_HEIGHT: f64 = 0.6;
/// Name of a box made from occupied cells.
pub const WALL_BOX: &str = "wall";
/// Name of a box made from unknown cells.
pub const UNKNOWN_BOX: &str = "unknown";
/// Clearance of the start point to every wall, unknown cell and edge, m: the take-off
/// pad's half diagonal (0.42 m) and a margin.
pub const PAD_CLEARANCE: f64 = 0.45;
/// The drone's survey altitude is at least this far above the highest obstacle, m.
pub const SITE_ALTITUDE_MARGIN: f64 = 0.5;
/// Least clearance of a placed victim to walls and obstacles, m (the generator's from
/// the arena walls).
const VICTIM_CLEARANCE: f64 = 0.3;
/// Least distance of a placed victim from the ground robot's start, m.
const VICTIM_START: f64 = 0.5;
/// Least distance between placed victims, m (twice the detection dedup radius).
const VICTIM_VICTIM: f64 = 0.6;
/// Most victims one import may place.
pub const MAX_PLACED_VICTIMS: u32 = 100;

/// Is `s` a site (an imported scenario, with walls named [`WALL_BOX`] or [`UNKNOWN_BOX`])?
/// Layouts of a site place victims on its floor map.
pub fn is_site(s: &Scenario) -> bool {
    s.obstacles.iter().any(|o| {
        matches!(o, Obstacle::Box(b) if matches!(b.name.as_deref(), Some(WALL_BOX) | Some(UNKNOWN_BOX)))
    })
}

/// The scenario of a site (module docs), validated.
pub fn to_scenario(site: &Site, opts: &ImportOptions) -> Result<Scenario, ParseError> {
    let file = site.file.as_str();
    let wall_height = opts.wall_height.unwrap_or(DEFAULT_WALL_HEIGHT);
    if !(wall_height.is_finite() && wall_height > 0.0 && wall_height <= 50.0) {
        return Err(
            ParseError::new(file, format!("{wall_height} m: must be > 0 and at most 50"))
                .field("wall_height"),
        );
    }
    let (arena, mut obstacles, origin_point, walls) = match &site.floor {
        Floor::Grid(g) => {
            let (arena, obstacles, walls) = grid_walls(file, g, wall_height)?;
            (arena, obstacles, [0.0, 0.0], walls)
        }
        Floor::Solids { arena, obstacles } => (arena.clone(), obstacles.clone(), arena.center, 0),
    };
    // A stored scenario's name is 1–64 of [A-Za-z0-9._-]: others become '-'.
    let name = opts
        .name
        .clone()
        .unwrap_or_else(|| stem(file).to_string())
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._-".contains(c) {
                c
            } else {
                '-'
            }
        })
        .take(MAX_NAME_LEN.min(64))
        .collect::<String>();
    if name.trim().is_empty() {
        return Err(ParseError::new(file, "the scenario's name must not be empty").field("name"));
    }

    // Start poses: the file's, or the rule's with the take-off pad.
    let (uav_start, ugv_start) = match (&site.uav_start, &site.ugv_start, opts.start) {
        (Some(u), Some(g), None) => (u.clone(), g.clone()),
        (_, _, start) => {
            let map = FloorMap::of(&arena, &obstacles, 0.0);
            let want = start.unwrap_or(origin_point);
            let p = match start {
                Some(p) => {
                    if map.clearance_at(p) < PAD_CLEARANCE {
                        return Err(ParseError::new(
                            file,
                            format!(
                                "({}, {}) is not floor with {PAD_CLEARANCE} m clearance to every wall and edge",
                                p[0], p[1]
                            ),
                        )
                        .field("start"));
                    }
                    p
                }
                None => map.nearest_with_clearance(want, PAD_CLEARANCE).ok_or_else(|| {
                    ParseError::new(
                        file,
                        format!("no free cell with {PAD_CLEARANCE} m clearance to every wall and edge for the start (no reachable free floor)"),
                    )
                    .field("start")
                })?,
            };
            let p = p.map(r6);
            obstacles.push(Obstacle::Box(BoxObstacle {
                position: [p[0], p[1], 0.34],
                size: [0.6, 0.6, 0.1],
                name: Some("takeoff_pad".into()),
                yaw: 0.0,
            }));
            (
                Pose3 {
                    position: [p[0], p[1], 0.455],
                    yaw: 0.0,
                },
                Pose2 {
                    position: p,
                    yaw: 0.0,
                },
            )
        }
    };

    let victims = match opts.victims {
        Some(n) => {
            if !(1..=MAX_PLACED_VICTIMS).contains(&n) {
                return Err(ParseError::new(
                    file,
                    format!("{n}: must be 1 to {MAX_PLACED_VICTIMS}"),
                )
                .field("victims"));
            }
            let map = FloorMap::of(&arena, &obstacles, 0.0);
            let placed = place_victims(&map, ugv_start.position, &[], n as usize, opts.seed);
            if placed.len() < n as usize {
                return Err(ParseError::new(
                    file,
                    format!(
                        "only {} of {n} victims fit on the floor reachable from the start",
                        placed.len()
                    ),
                )
                .field("victims"));
            }
            placed
        }
        None if site.victims.is_empty() => {
            return Err(ParseError::new(
                file,
                "the file has no victims: give a number to place by seed (--victims N, or the API's victims)",
            )
            .field("victims"));
        }
        None => site.victims.clone(),
    };

    let top = obstacles
        .iter()
        .map(|o| match o {
            Obstacle::Box(b) => b.position[2] + 0.5 * b.size[2],
            Obstacle::Rock(r) => r.position[2] + 0.15 * r.scale,
        })
        .fold(arena.wall_height, f64::max);
    // A world of solids that the study's survey height clears keeps the study's path
    // (generated from the arena on use); a raster site, or higher walls, get the floor's.
    let uav_waypoints = match site.floor {
        Floor::Solids { .. } if top + SITE_ALTITUDE_MARGIN <= DEFAULT_UAV_ALTITUDE => None,
        _ => {
            let map = FloorMap::of(&arena, &obstacles, 0.0);
            let start = [uav_start.position[0], uav_start.position[1]];
            Some(site_coverage_path(
                &map,
                &arena,
                start,
                top + SITE_ALTITUDE_MARGIN,
            ))
        }
    };

    let mut description = format!(
        "Imported from {file} ({}): {} wall boxes, {} obstacles in all, {} victims.",
        site.format.as_str(),
        walls,
        obstacles.len(),
        victims.len()
    );
    if !site.skipped.is_empty() {
        description.push_str(" Skipped: ");
        description.push_str(&site.skipped.join(", "));
        description.push('.');
    }
    let description: String = description
        .chars()
        .take(super::super::MAX_DESCRIPTION_LEN)
        .collect();
    let scenario = Scenario {
        name,
        description,
        arena,
        uav_start,
        ugv_start,
        uav_starts: Vec::new(),
        ugv_starts: Vec::new(),
        uav_waypoints,
        ugv_scan_waypoints: None,
        obstacles,
        victims,
    };
    scenario.validate().map_err(|e| {
        ParseError::new(
            file,
            format!("the imported scenario is invalid: {}", e.message),
        )
        .field(e.field)
    })?;
    Ok(scenario)
}

fn r6(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

/// The arena (the known cells' bounding box), the wall and unknown boxes of a grid, and
/// the number of boxes made.
fn grid_walls(
    file: &str,
    g: &OccupancyGrid,
    height: f64,
) -> Result<(Arena, Vec<Obstacle>, usize), ParseError> {
    let (mut i0, mut i1, mut j0, mut j1) = (usize::MAX, 0, usize::MAX, 0);
    let mut free = false;
    for j in 0..g.height {
        for i in 0..g.width {
            let c = g.at(i, j);
            if c != Cell::Unknown {
                i0 = i0.min(i);
                i1 = i1.max(i);
                j0 = j0.min(j);
                j1 = j1.max(j);
            }
            free |= c == Cell::Free;
        }
    }
    if !free {
        return Err(
            ParseError::new(file, "the map has no free cell: nothing is floor").field("map"),
        );
    }
    let (w, h) = (i1 - i0 + 1, j1 - j0 + 1);
    let c = g.cell_m;
    let (x0, y0) = (g.origin[0] + i0 as f64 * c, g.origin[1] + j0 as f64 * c);
    let arena = Arena {
        center: [r6(x0 + 0.5 * w as f64 * c), r6(y0 + 0.5 * h as f64 * c)],
        size: [r6(w as f64 * c), r6(h as f64 * c)],
        wall_height: height,
        wall_thickness: c.min(0.05),
    };
    let mut obstacles = Vec::new();
    for (kind, name) in [(Cell::Occupied, WALL_BOX), (Cell::Unknown, UNKNOWN_BOX)] {
        let mask: Vec<bool> = (0..w * h)
            .map(|k| g.at(i0 + k % w, j0 + k / w) == kind)
            .collect();
        for (i, j, rw, rh) in merge_rectangles(&mask, w, h) {
            obstacles.push(Obstacle::Box(BoxObstacle {
                position: [
                    r6(x0 + (i as f64 + 0.5 * rw as f64) * c),
                    r6(y0 + (j as f64 + 0.5 * rh as f64) * c),
                    r6(0.5 * height),
                ],
                size: [r6(rw as f64 * c), r6(rh as f64 * c), height],
                name: Some(name.to_string()),
                yaw: 0.0,
            }));
        }
    }
    let n = obstacles.len();
    Ok((arena, obstacles, n))
}

/// Up to `n` victims placed by `seed` on `map`'s floor reachable from `start`, clear of
/// walls and obstacles by 0.3 m, of the start by 0.5 m and of each other (and of `keep`,
/// points already taken) by 0.6 m; lying or sitting with equal odds and a uniform yaw,
/// scale 0.25 and green shirts, as the generator makes them. The same arguments give the
/// same victims.
pub(crate) fn place_victims(
    map: &FloorMap,
    start: [f64; 2],
    keep: &[[f64; 2]],
    n: usize,
    seed: u64,
) -> Vec<Victim> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let candidates = map.reachable_with_clearance(start, VICTIM_CLEARANCE);
    let far = |p: [f64; 2], q: [f64; 2], d: f64| (p[0] - q[0]).hypot(p[1] - q[1]) >= d;
    let mut taken: Vec<[f64; 2]> = keep.to_vec();
    let mut out = Vec::with_capacity(n);
    if candidates.is_empty() {
        return out;
    }
    for _ in 0..n {
        let mut placed = false;
        for _ in 0..2000 {
            let k = candidates[rng.random_range(0..candidates.len())];
            let c = map.centre(k);
            let half = 0.5 * map.cell;
            let p = [
                r6(c[0] + rng.random_range(-half..half)),
                r6(c[1] + rng.random_range(-half..half)),
            ];
            if map.clearance_at(p) < VICTIM_CLEARANCE
                || !far(p, start, VICTIM_START)
                || !taken.iter().all(|&q| far(p, q, VICTIM_VICTIM))
            {
                continue;
            }
            let sitting = rng.random_bool(0.5);
            let yaw = r6(rng.random_range(-std::f64::consts::PI..std::f64::consts::PI));
            let rotation = if sitting {
                upright(yaw)
            } else {
                AxisAngle {
                    axis: [0.0, 0.0, 1.0],
                    angle: yaw,
                }
            };
            taken.push(p);
            out.push(Victim {
                id: format!("victim{}", out.len() + 1),
                posture: if sitting {
                    Posture::Sitting
                } else {
                    Posture::FaceUp
                },
                position: [p[0], p[1], 0.02],
                rotation,
                scale: 0.25,
                shirt_color: [0.0, 0.8, 0.0],
            });
            placed = true;
            break;
        }
        if !placed {
            break;
        }
    }
    out
}

/// A sitting mannequin (body rising along local y) sat upright and turned by `yaw`:
/// Rz(yaw) · Rx(π/2), as an axis-angle.
fn upright(yaw: f64) -> AxisAngle {
    use nalgebra::{UnitQuaternion, Vector3};
    let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
    let (axis, angle) = q
        .axis_angle()
        .map_or(([1.0, 0.0, 0.0], 0.0), |(a, t)| (a.into_inner().into(), t));
    AxisAngle { axis, angle }
}
