//! How a team of several robots shares one arena: the coverage strips of k
//! UAVs, their altitudes, and the start poses of robots beyond the ones a scenario lists.
//! Pure geometry over a scenario; the mission runner places and drives the robots.
//!
//! # Coverage split
//! The lanes of the single-UAV path ([`coverage_lanes`]: its long legs, in order) are cut
//! into k contiguous strips that balance their flight length (lanes plus the short legs
//! between them; [`split_strips`], an exact linear partition), and each UAV flies a
//! boustrophedon over its strip ([`strip_path`]): it climbs above the end of its strip
//! nearest its start, flies every lane of the strip in turn, each entered at the end
//! nearest where the previous one left, and returns above where it began. With k = 1 this
//! is the single-UAV path itself, waypoint for waypoint (tested on both built-ins). A UAV
//! beyond the number of lanes gets no strip and stays on the ground.
//!
//! # Altitudes
//! UAV i flies at the survey altitude + i × [`ALTITUDE_STEP`], and climbs to its strip at
//! the climb altitude + i × the same step (so two paths can never cross at one height);
//! higher only, because the lane spacing was chosen for the coverage of the survey
//! altitude and a higher camera sees a larger footprint.
//!
//! # Start poses
//! The scenario's own start pose comes first, then the further ones it lists
//! (`uav_starts`, `ugv_starts`, used as given); each further robot of a kind is placed
//! beside the first ([`start_poses`]): the first free spot, searching rings of
//! [`UAV_SPACING`] / [`UGV_SPACING`] around the first robot at 45° steps (starting to its
//! left), that lies on the floor a body's reach from the walls, outside every rock's and
//! box's footprint by that reach, at least [`VICTIM_CLEARANCE`] from every victim, and at
//! least the spacing from every robot already placed. A UAV placed on the take-off pad starts at the first UAV's height; one placed
//! beside it starts on the floor.

use super::{Obstacle, Pose2, Pose3, Scenario, in_rock_footprint};

/// Altitude added per UAV after the first, m.
pub const ALTITUDE_STEP: f64 = 0.25;
/// Distance between UAV start positions, m: two 0.30 × 0.24 m frames and a gap.
pub const UAV_SPACING: f64 = 0.45;
/// Distance between UGV start positions, m: two 0.114 × 0.054 m bodies and a gap.
pub const UGV_SPACING: f64 = 0.25;
/// Height of a UAV resting on the floor, m (its body's underside at the floor).
pub const UAV_FLOOR_Z: f64 = 0.066;
/// Least plan distance from a further robot's start to any victim, m: nobody sets a
/// robot down on a victim (a UGV there would pass it undetected at once, a UAV's camera
/// would look at it from a hand's breadth all through its climb).
pub const VICTIM_CLEARANCE: f64 = 1.0;
/// Rings searched for a free start spot.
const RINGS: usize = 12;

/// One lane of a coverage path: from `a` to `b` as the single UAV flies it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lane {
    /// Where the single UAV enters it.
    pub a: [f64; 3],
    /// Where it leaves it.
    pub b: [f64; 3],
}

impl Lane {
    fn length(&self) -> f64 {
        (self.b[0] - self.a[0]).hypot(self.b[1] - self.a[1])
    }
}

fn dist(p: [f64; 3], q: [f64; 3]) -> f64 {
    (p[0] - q[0]).hypot(p[1] - q[1])
}

/// The lanes of a boustrophedon `path`: its legs at least half as long (in plan) as its
/// longest, in flight order, leaving out a last leg that returns to where the path began.
pub fn coverage_lanes(path: &[[f64; 3]]) -> Vec<Lane> {
    if path.len() < 2 {
        return Vec::new();
    }
    let mut legs: Vec<Lane> = path.windows(2).map(|w| Lane { a: w[0], b: w[1] }).collect();
    if let (Some(last), Some(first)) = (legs.last(), path.first())
        && legs.len() > 1
        && dist(last.b, *first) < 1e-9
    {
        legs.pop();
    }
    let longest = legs.iter().map(Lane::length).fold(0.0, f64::max);
    legs.into_iter()
        .filter(|l| l.length() >= 0.5 * longest - 1e-9)
        .collect()
}

/// Flight length of lanes `lanes` flown in order: the lanes and the legs between them.
fn strip_cost(lanes: &[Lane]) -> f64 {
    let mut cost: f64 = lanes.iter().map(Lane::length).sum();
    for w in lanes.windows(2) {
        cost += dist(w[0].b, w[1].a).min(dist(w[0].b, w[1].b));
    }
    cost
}

/// Cut `lanes` into `k` contiguous strips (index ranges, in order) whose largest flight
/// length is as small as it can be; ties go to the earlier cut. Fewer strips than `k`
/// when there are fewer lanes; none without lanes.
pub fn split_strips(lanes: &[Lane], k: usize) -> Vec<std::ops::Range<usize>> {
    let n = lanes.len();
    let k = k.min(n);
    if k == 0 {
        return Vec::new();
    }
    // best[j][i]: the smallest largest cost of cutting lanes[..i] into j strips.
    let inf = f64::INFINITY;
    let mut best = vec![vec![inf; n + 1]; k + 1];
    let mut cut = vec![vec![0usize; n + 1]; k + 1];
    best[0][0] = 0.0;
    for j in 1..=k {
        for i in j..=n {
            for c in (j - 1)..i {
                let v = best[j - 1][c].max(strip_cost(&lanes[c..i]));
                if v < best[j][i] - 1e-12 {
                    best[j][i] = v;
                    cut[j][i] = c;
                }
            }
        }
    }
    let mut ranges = Vec::with_capacity(k);
    let mut i = n;
    for j in (1..=k).rev() {
        let c = cut[j][i];
        ranges.push(c..i);
        i = c;
    }
    ranges.reverse();
    ranges
}

/// The boustrophedon over `lanes` for a UAV starting at `start` (plan) flying at
/// `altitude` with its climb waypoint at `climb` (see the module docs).
pub fn strip_path(lanes: &[Lane], start: [f64; 2], altitude: f64, climb: f64) -> Vec<[f64; 3]> {
    if lanes.is_empty() {
        return Vec::new();
    }
    let at = |p: [f64; 3], z: f64| [p[0], p[1], z];
    let s = [start[0], start[1], 0.0];
    // Enter at the strip end nearest the start: the first lane's entry or the last lane's
    // exit (then the lanes are flown backwards).
    let (first, last) = (lanes[0], lanes[lanes.len() - 1]);
    let forward = dist(first.a, s) <= dist(last.b, s);
    let order: Vec<Lane> = if forward {
        lanes.to_vec()
    } else {
        lanes
            .iter()
            .rev()
            .map(|l| Lane { a: l.b, b: l.a })
            .collect()
    };
    let entry = order[0].a;
    let mut path = Vec::with_capacity(2 * order.len() + 2);
    path.push(at(entry, climb.min(altitude)));
    let mut here = entry;
    for (i, l) in order.iter().enumerate() {
        let (enter, leave) = if i == 0 || dist(here, l.a) <= dist(here, l.b) {
            (l.a, l.b)
        } else {
            (l.b, l.a)
        };
        if i > 0 {
            path.push(at(enter, altitude));
        }
        path.push(at(leave, altitude));
        here = leave;
    }
    path.push(at(entry, altitude));
    path
}

/// The survey altitude of UAV `i` when the first flies at `base`.
pub fn uav_altitude(base: f64, i: usize) -> f64 {
    base + i as f64 * ALTITUDE_STEP
}

/// The coverage paths of `k` UAVs starting at `starts` over `scenario` (see the module
/// docs): one per UAV, empty for a UAV without a strip.
pub fn uav_paths(scenario: &Scenario, starts: &[Pose3]) -> Vec<Vec<[f64; 3]>> {
    let single = scenario.uav_path();
    let lanes = coverage_lanes(&single);
    let base = lanes
        .iter()
        .map(|l| l.b[2])
        .fold(f64::NEG_INFINITY, f64::max)
        .max(0.0);
    let climb = single.first().map_or(base, |p| p[2]);
    let strips = split_strips(&lanes, starts.len());
    (0..starts.len())
        .map(|i| match strips.get(i) {
            Some(r) => {
                let p = starts[i].position;
                // The climb waypoint is raised with the survey height, so that the legs
                // to the strips cannot cross at one height either.
                let (alt, up) = (uav_altitude(base, i), uav_altitude(climb, i));
                strip_path(&lanes[r.clone()], [p[0], p[1]], alt, up)
            }
            None => Vec::new(),
        })
        .collect()
}

/// The SLAM scan paths of `starts.len()` ground robots over `scenario`: one robot scans
/// the scenario's own path; several split its lanes into strips as the UAVs do
/// ([`split_strips`]) and each drives from its start to the nearer end of its strip and
/// scans every lane of it (no return leg: a ground robot's scan ends where it ends). A
/// robot beyond the number of lanes gets an empty path (it is done at once).
pub fn ugv_scan_paths(scenario: &Scenario, starts: &[Pose2]) -> Vec<Vec<[f64; 2]>> {
    let single = scenario.ugv_scan_path();
    if starts.len() <= 1 {
        return vec![single; starts.len()];
    }
    let flat: Vec<[f64; 3]> = single.iter().map(|p| [p[0], p[1], 0.0]).collect();
    let lanes = coverage_lanes(&flat);
    let strips = split_strips(&lanes, starts.len());
    (0..starts.len())
        .map(|i| match strips.get(i) {
            Some(r) => {
                let mut path = strip_path(&lanes[r.clone()], starts[i].position, 0.0, 0.0);
                path.pop();
                path.into_iter().map(|p| [p[0], p[1]]).collect()
            }
            None => Vec::new(),
        })
        .collect()
}

/// Is `p` a free spot for a body of plan reach `reach`: on the floor `reach` from the
/// walls and `reach` outside every obstacle's footprint?
fn free_spot(scenario: &Scenario, p: [f64; 2], reach: f64) -> bool {
    let [x0, x1, y0, y1] = scenario.arena.bounds();
    if p[0] < x0 + reach || p[0] > x1 - reach || p[1] < y0 + reach || p[1] > y1 - reach {
        return false;
    }
    if !clear_of_victims(scenario, p) {
        return false;
    }
    // The spot and eight points on its reach circle.
    let probes = (0..=8).map(|k| {
        if k == 8 {
            p
        } else {
            let a = k as f64 * std::f64::consts::FRAC_PI_4;
            [p[0] + reach * a.cos(), p[1] + reach * a.sin()]
        }
    });
    for q in probes {
        for o in &scenario.obstacles {
            let hit = match o {
                Obstacle::Rock(r) => in_rock_footprint(r, q),
                Obstacle::Box(b) => on_box(b, q),
            };
            if hit {
                return false;
            }
        }
    }
    true
}

/// Is the plan point `p` over box `b`'s footprint?
pub(crate) fn on_box(b: &super::BoxObstacle, p: [f64; 2]) -> bool {
    let (dx, dy) = (p[0] - b.position[0], p[1] - b.position[1]);
    let (s, c) = b.yaw.sin_cos();
    let (lx, ly) = (c * dx + s * dy, -s * dx + c * dy);
    lx.abs() <= 0.5 * b.size[0] && ly.abs() <= 0.5 * b.size[1]
}

/// Candidate spots around `first` (plan, heading `yaw`): rings of `spacing`, 45° steps
/// from its left, nearest first.
fn candidates(first: [f64; 2], yaw: f64, spacing: f64) -> impl Iterator<Item = [f64; 2]> {
    (1..=RINGS).flat_map(move |ring| {
        let r = ring as f64 * spacing;
        (0..8).map(move |k| {
            let a = yaw + std::f64::consts::FRAC_PI_2 + k as f64 * std::f64::consts::FRAC_PI_4;
            [first[0] + r * a.cos(), first[1] + r * a.sin()]
        })
    })
}

/// Start poses of `uavs` UAVs and `ugvs` UGVs on `scenario` (see the module docs): the
/// scenario's own first, then the free spots beside them. `None` when the floor has no
/// room for one of them.
pub fn start_poses(
    scenario: &Scenario,
    uavs: usize,
    ugvs: usize,
) -> Option<(Vec<Pose3>, Vec<Pose2>)> {
    let first_uav = scenario.uav_start.clone();
    let first_ugv = scenario.ugv_start.clone();
    // Plan positions taken so far, with the spacing each keeps.
    let mut taken: Vec<([f64; 2], f64)> = Vec::new();
    let mut uav_poses = Vec::with_capacity(uavs);
    for u in std::iter::once(&first_uav)
        .chain(&scenario.uav_starts)
        .take(uavs)
    {
        let p = u.position;
        taken.push(([p[0], p[1]], UAV_SPACING));
        uav_poses.push(u.clone());
    }
    let mut ugv_poses = Vec::with_capacity(ugvs);
    for g in std::iter::once(&first_ugv)
        .chain(&scenario.ugv_starts)
        .take(ugvs)
    {
        taken.push((g.position, UGV_SPACING));
        ugv_poses.push(g.clone());
    }
    let clear = |taken: &[([f64; 2], f64)], p: [f64; 2], spacing: f64| {
        taken
            .iter()
            .all(|(q, s)| (p[0] - q[0]).hypot(p[1] - q[1]) >= spacing.max(*s) - 1e-9)
    };
    let uav_xy = [first_uav.position[0], first_uav.position[1]];
    while uav_poses.len() < uavs {
        let spot = candidates(uav_xy, first_uav.yaw, UAV_SPACING).find(|&p| {
            let reach = 0.5 * UAV_SPACING;
            clear(&taken, p, UAV_SPACING)
                && (free_spot(scenario, p, reach)
                    || (on_pad(scenario, p)
                        && in_floor(scenario, p, reach)
                        && clear_of_victims(scenario, p)))
        })?;
        taken.push((spot, UAV_SPACING));
        let z = if on_pad(scenario, spot) {
            first_uav.position[2]
        } else {
            UAV_FLOOR_Z
        };
        uav_poses.push(Pose3 {
            position: [spot[0], spot[1], z],
            yaw: first_uav.yaw,
        });
    }
    while ugv_poses.len() < ugvs {
        let spot = candidates(first_ugv.position, first_ugv.yaw, UGV_SPACING).find(|&p| {
            clear(&taken, p, UGV_SPACING) && free_spot(scenario, p, 0.5 * UGV_SPACING)
        })?;
        taken.push((spot, UGV_SPACING));
        ugv_poses.push(Pose2 {
            position: spot,
            yaw: first_ugv.yaw,
        });
    }
    Some((uav_poses, ugv_poses))
}

/// Is `p` at least [`VICTIM_CLEARANCE`] from every victim?
fn clear_of_victims(scenario: &Scenario, p: [f64; 2]) -> bool {
    scenario
        .victims
        .iter()
        .all(|v| (v.position[0] - p[0]).hypot(v.position[1] - p[1]) >= VICTIM_CLEARANCE)
}

/// Is `p` over the take-off pad (a box named `takeoff_pad`)?
fn on_pad(scenario: &Scenario, p: [f64; 2]) -> bool {
    scenario.obstacles.iter().any(|o| match o {
        Obstacle::Box(b) => b.name.as_deref() == Some("takeoff_pad") && on_box(b, p),
        Obstacle::Rock(_) => false,
    })
}

/// Is `p` on the floor `reach` from the walls?
fn in_floor(scenario: &Scenario, p: [f64; 2], reach: f64) -> bool {
    let [x0, x1, y0, y1] = scenario.arena.bounds();
    p[0] >= x0 + reach && p[0] <= x1 - reach && p[1] >= y0 + reach && p[1] <= y1 - reach
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{GeneratorParams, builtin, generate};

    fn scenarios() -> Vec<Scenario> {
        let mut v = vec![
            builtin("scenario-1").unwrap(),
            builtin("scenario-2").unwrap(),
        ];
        for (seed, side) in [(1, 6.0), (2, 9.0)] {
            let mut p = GeneratorParams {
                seed,
                ..GeneratorParams::default()
            };
            p.arena.size = [side, side];
            p.arena.center = [side / 2.0, side / 2.0];
            v.push(generate(&p));
        }
        v
    }

    #[test]
    fn one_uav_flies_the_single_path_exactly() {
        for s in scenarios() {
            let single = s.uav_path();
            let paths = uav_paths(&s, std::slice::from_ref(&s.uav_start));
            assert_eq!(paths, vec![single], "{}", s.name);
        }
    }

    #[test]
    fn the_strips_of_k_uavs_cover_every_lane_exactly_once() {
        for s in scenarios() {
            let lanes = coverage_lanes(&s.uav_path());
            assert!(lanes.len() >= 4, "{}: {} lanes", s.name, lanes.len());
            for k in 1..=4 {
                let strips = split_strips(&lanes, k);
                assert_eq!(strips.len(), k.min(lanes.len()));
                // Contiguous, in order, every lane once.
                let covered: Vec<usize> = strips.iter().flat_map(|r| r.clone()).collect();
                assert_eq!(
                    covered,
                    (0..lanes.len()).collect::<Vec<_>>(),
                    "{} k={k}",
                    s.name
                );
                assert!(strips.iter().all(|r| !r.is_empty()));
                // Each UAV's path flies each of its lanes (either way round), once.
                let (uavs, _) = start_poses(&s, k, 1).expect("room for the UAVs");
                let paths = uav_paths(&s, &uavs);
                for (i, r) in strips.iter().enumerate() {
                    let legs = coverage_lanes(&paths[i]);
                    assert_eq!(legs.len(), r.len(), "{} k={k} uav {i}", s.name);
                    for l in &lanes[r.clone()] {
                        let flown = legs
                            .iter()
                            .filter(|g| {
                                (dist(g.a, l.a) < 1e-9 && dist(g.b, l.b) < 1e-9)
                                    || (dist(g.a, l.b) < 1e-9 && dist(g.b, l.a) < 1e-9)
                            })
                            .count();
                        assert_eq!(flown, 1, "{} k={k} uav {i}: lane {l:?}", s.name);
                    }
                    assert!(
                        paths[i][1..]
                            .iter()
                            .all(|w| (w[2] - uav_altitude(2.0, i)).abs() < 1e-9)
                    );
                }
                // Balanced: no strip longer than an even share plus its longest lane and
                // the legs to it.
                let total = strip_cost(&lanes);
                let longest = lanes.iter().map(Lane::length).fold(0.0, f64::max);
                for r in &strips {
                    assert!(
                        strip_cost(&lanes[r.clone()]) <= total / k as f64 + 2.0 * longest,
                        "{} k={k}",
                        s.name
                    );
                }
            }
        }
    }

    #[test]
    fn the_scan_strips_of_m_ugvs_cover_every_lane_exactly_once() {
        for s in scenarios() {
            let flat: Vec<[f64; 3]> = s
                .ugv_scan_path()
                .iter()
                .map(|p| [p[0], p[1], 0.0])
                .collect();
            let lanes = coverage_lanes(&flat);
            for m in 1..=4 {
                let (_, ugvs) = start_poses(&s, 0, m).expect("room");
                let paths = ugv_scan_paths(&s, &ugvs);
                assert_eq!(paths.len(), m);
                if m == 1 {
                    assert_eq!(paths[0], s.ugv_scan_path());
                    continue;
                }
                let mut flown = 0;
                for l in &lanes {
                    let hits: usize = paths
                        .iter()
                        .map(|p| {
                            p.windows(2)
                                .filter(|w| {
                                    let (a, b) = ([w[0][0], w[0][1], 0.0], [w[1][0], w[1][1], 0.0]);
                                    (dist(a, l.a) < 1e-9 && dist(b, l.b) < 1e-9)
                                        || (dist(a, l.b) < 1e-9 && dist(b, l.a) < 1e-9)
                                })
                                .count()
                        })
                        .sum();
                    assert_eq!(hits, 1, "{} m={m}: lane {l:?}", s.name);
                    flown += 1;
                }
                assert_eq!(flown, lanes.len());
            }
        }
    }

    #[test]
    fn listed_start_poses_come_first() {
        let mut s = builtin("scenario-1").unwrap();
        s.ugv_starts = vec![Pose2 {
            position: [3.0, 3.0],
            yaw: 1.0,
        }];
        s.validate().unwrap();
        let (_, ugvs) = start_poses(&s, 0, 3).unwrap();
        assert_eq!(ugvs[0], s.ugv_start);
        assert_eq!(ugvs[1], s.ugv_starts[0]);
        assert!(
            dist(
                [ugvs[2].position[0], ugvs[2].position[1], 0.0],
                [3.0, 3.0, 0.0]
            ) >= UGV_SPACING
        );
        // A listed pose inside a rock is refused by validation, naming it.
        s.ugv_starts[0].position = [1.77, 3.29];
        assert_eq!(s.validate().unwrap_err().field, "ugv_starts[0].position");
    }

    #[test]
    fn start_poses_are_free_distinct_and_deterministic() {
        for s in scenarios() {
            let (uavs, ugvs) = start_poses(&s, 4, 4).expect("room for 4 + 4");
            assert_eq!((uavs.len(), ugvs.len()), (4, 4));
            assert_eq!(uavs[0], s.uav_start);
            assert_eq!(ugvs[0], s.ugv_start);
            for (i, p) in uavs.iter().enumerate() {
                for q in &uavs[..i] {
                    assert!(dist(p.position, q.position) >= UAV_SPACING - 1e-9);
                }
                if i > 0 {
                    let xy = [p.position[0], p.position[1]];
                    assert!(on_pad(&s, xy) || free_spot(&s, xy, 0.5 * UAV_SPACING));
                }
            }
            for (i, p) in ugvs.iter().enumerate() {
                let pz = [p.position[0], p.position[1], 0.0];
                for q in &ugvs[..i] {
                    assert!(dist(pz, [q.position[0], q.position[1], 0.0]) >= UGV_SPACING - 1e-9);
                }
                for u in &uavs {
                    assert!(dist(pz, u.position) >= UGV_SPACING - 1e-9, "{}", s.name);
                }
                if i > 0 {
                    assert!(free_spot(&s, p.position, 0.5 * UGV_SPACING), "{}", s.name);
                }
            }
            assert_eq!(start_poses(&s, 4, 4), Some((uavs, ugvs)));
        }
    }
}
