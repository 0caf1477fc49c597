//! A scenario's floor as a grid, for sites (docs/sites.md): which cells a ground robot
//! may stand on, each cell's clearance to the nearest wall, obstacle or edge (an exact
//! Euclidean distance transform, Felzenszwalb and Huttenlocher 2012), the cells
//! reachable from a start, and the drone's coverage path over the floor.
//!
//! A cell is blocked when a low box (underside below
//! [`super::layouts::CLEARANCE_HEIGHT`]: walls and unknown space, not the take-off pad) or
//! a rock's plan rectangle overlaps it (rasterised conservatively: a wall thinner than a
//! cell still blocks the cells it crosses).

use super::layouts::{CLEARANCE_HEIGHT, FOOTPRINT_RADIUS};
use super::paths::UAV_CLIMB_ALTITUDE;
use super::{Arena, DEFAULT_LANE_SPACING, DEFAULT_UAV_ALTITUDE, MAX_ALTITUDE, Obstacle, rock_mesh};

/// Finest cell of a floor map, m.
pub const FLOOR_CELL: f64 = 0.05;
/// Most cells of a floor map along a side (cells grow on larger floors).
pub const FLOOR_GRID_MAX: f64 = 2000.0;

/// A floor on a grid of square cells.
#[derive(Debug, Clone, PartialEq)]
pub struct FloorMap {
    /// Lower-left corner of the grid (the arena's), m.
    pub x0: f64,
    /// Lower-left corner of the grid, m.
    pub y0: f64,
    /// Side of a cell, m.
    pub cell: f64,
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Per cell (row-major from the lowest y): metres from its centre to the nearest
    /// blocked cell or the arena's edge; 0 when blocked.
    pub clearance: Vec<f32>,
}

/// Squared distance transform of one line (Felzenszwalb–Huttenlocher): `f` holds 0 at
/// blocked samples and a large value elsewhere; on return, each sample's squared
/// distance (in samples) to the nearest blocked one.
fn edt_1d(f: &mut [f64], v: &mut [usize], z: &mut [f64], out: &mut [f64]) {
    let n = f.len();
    if n == 0 {
        return;
    }
    let cross = |q: usize, p: usize, f: &[f64]| {
        ((f[q] + (q * q) as f64) - (f[p] + (p * p) as f64)) / (2.0 * (q as f64 - p as f64))
    };
    let mut k = 0;
    v[0] = 0;
    z[0] = f64::NEG_INFINITY;
    z[1] = f64::INFINITY;
    for q in 1..n {
        let mut s = cross(q, v[k], f);
        // z[0] is −∞, so k never goes below 0.
        while s <= z[k] {
            k -= 1;
            s = cross(q, v[k], f);
        }
        k += 1;
        v[k] = q;
        z[k] = s;
        z[k + 1] = f64::INFINITY;
    }
    k = 0;
    for (q, o) in out.iter_mut().enumerate() {
        while z[k + 1] < q as f64 {
            k += 1;
        }
        let d = q as f64 - v[k] as f64;
        *o = d * d + f[v[k]];
    }
    f.copy_from_slice(out);
}

impl FloorMap {
    /// The floor map of `arena` with `obstacles`, with cells of `cell` m (0: the finest
    /// of [`FLOOR_CELL`] and side / [`FLOOR_GRID_MAX`]).
    pub fn of(arena: &Arena, obstacles: &[Obstacle], cell: f64) -> Self {
        let [x0, x1, y0, y1] = arena.bounds();
        let side = (x1 - x0).max(y1 - y0);
        let cell = if cell > 0.0 {
            cell
        } else {
            FLOOR_CELL.max(side / FLOOR_GRID_MAX)
        };
        let nx = ((x1 - x0) / cell).ceil().max(1.0) as usize;
        let ny = ((y1 - y0) / cell).ceil().max(1.0) as usize;
        let mut blocked = vec![false; nx * ny];
        let [mx0, mx1, my0, my1] = rock_mesh().plan_bounds();
        let mut mark = |c: [f64; 2], h: [f64; 2], yaw: f64| {
            let (s, co) = yaw.sin_cos();
            // Inflated by half a cell (its diagonal when turned) so thin walls block.
            let grow = if yaw.abs() < 1e-12 {
                0.5 * cell - 1e-9
            } else {
                0.5 * cell * std::f64::consts::SQRT_2
            };
            let (hx, hy) = (h[0] + grow, h[1] + grow);
            let ex = (co * hx).abs() + (s * hy).abs();
            let ey = (s * hx).abs() + (co * hy).abs();
            let i_lo = (((c[0] - ex - x0) / cell).floor().max(0.0)) as usize;
            let i_hi = (((c[0] + ex - x0) / cell).ceil().max(0.0) as usize).min(nx);
            let j_lo = (((c[1] - ey - y0) / cell).floor().max(0.0)) as usize;
            let j_hi = (((c[1] + ey - y0) / cell).ceil().max(0.0) as usize).min(ny);
            for j in j_lo..j_hi {
                for i in i_lo..i_hi {
                    let p = [x0 + (i as f64 + 0.5) * cell, y0 + (j as f64 + 0.5) * cell];
                    let (dx, dy) = (p[0] - c[0], p[1] - c[1]);
                    let (lx, ly) = (co * dx + s * dy, -s * dx + co * dy);
                    if lx.abs() <= hx && ly.abs() <= hy {
                        blocked[j * nx + i] = true;
                    }
                }
            }
        };
        for o in obstacles {
            match o {
                Obstacle::Box(b) => {
                    if b.position[2] - 0.5 * b.size[2] < CLEARANCE_HEIGHT {
                        mark(
                            [b.position[0], b.position[1]],
                            [0.5 * b.size[0], 0.5 * b.size[1]],
                            b.yaw,
                        );
                    }
                }
                Obstacle::Rock(r) => {
                    let (s, c) = r.yaw.sin_cos();
                    let (ox, oy) = (0.5 * (mx0 + mx1) * r.scale, 0.5 * (my0 + my1) * r.scale);
                    mark(
                        [
                            r.position[0] + c * ox - s * oy,
                            r.position[1] + s * ox + c * oy,
                        ],
                        [0.5 * (mx1 - mx0) * r.scale, 0.5 * (my1 - my0) * r.scale],
                        r.yaw,
                    );
                }
            }
        }
        // Squared distances in cells to the nearest blocked cell: columns, then rows.
        let big = ((nx + ny) * (nx + ny)) as f64 + 1.0;
        let mut d: Vec<f64> = blocked.iter().map(|&b| if b { 0.0 } else { big }).collect();
        let n = nx.max(ny);
        let (mut f, mut v, mut z, mut out) = (
            vec![0.0; n],
            vec![0usize; n],
            vec![0.0; n + 1],
            vec![0.0; n],
        );
        for i in 0..nx {
            for j in 0..ny {
                f[j] = d[j * nx + i];
            }
            edt_1d(&mut f[..ny], &mut v[..ny], &mut z[..=ny], &mut out[..ny]);
            for j in 0..ny {
                d[j * nx + i] = f[j];
            }
        }
        for j in 0..ny {
            let row = &mut d[j * nx..(j + 1) * nx];
            f[..nx].copy_from_slice(row);
            edt_1d(&mut f[..nx], &mut v[..nx], &mut z[..=nx], &mut out[..nx]);
            row.copy_from_slice(&f[..nx]);
        }
        let clearance = (0..nx * ny)
            .map(|k| {
                if blocked[k] {
                    return 0.0;
                }
                let (i, j) = (k % nx, k / nx);
                let p = [x0 + (i as f64 + 0.5) * cell, y0 + (j as f64 + 0.5) * cell];
                let edge = (p[0] - x0).min(x1 - p[0]).min(p[1] - y0).min(y1 - p[1]);
                let wall = if d[k] >= big {
                    f64::INFINITY
                } else {
                    d[k].sqrt() * cell - 0.5 * cell
                };
                edge.min(wall).max(0.0) as f32
            })
            .collect();
        Self {
            x0,
            y0,
            cell,
            nx,
            ny,
            clearance,
        }
    }

    /// The centre of cell `k`.
    pub fn centre(&self, k: usize) -> [f64; 2] {
        [
            self.x0 + ((k % self.nx) as f64 + 0.5) * self.cell,
            self.y0 + ((k / self.nx) as f64 + 0.5) * self.cell,
        ]
    }

    /// The cell holding `p`, if on the grid.
    pub fn cell_of(&self, p: [f64; 2]) -> Option<usize> {
        let i = ((p[0] - self.x0) / self.cell).floor();
        let j = ((p[1] - self.y0) / self.cell).floor();
        (i >= 0.0 && j >= 0.0 && (i as usize) < self.nx && (j as usize) < self.ny)
            .then(|| j as usize * self.nx + i as usize)
    }

    /// The clearance of the cell holding `p`, m (0 off the grid).
    pub fn clearance_at(&self, p: [f64; 2]) -> f64 {
        self.cell_of(p)
            .map_or(0.0, |k| f64::from(self.clearance[k]))
    }

    /// Is cell `k` floor (not blocked)?
    pub fn is_floor(&self, k: usize) -> bool {
        self.clearance[k] > 0.0
    }

    /// The centre of the cell nearest `p` with at least `clearance` m (the lowest index
    /// among equals), if any.
    pub fn nearest_with_clearance(&self, p: [f64; 2], clearance: f64) -> Option<[f64; 2]> {
        (0..self.clearance.len())
            .filter(|&k| f64::from(self.clearance[k]) >= clearance)
            .map(|k| {
                let c = self.centre(k);
                ((c[0] - p[0]).hypot(c[1] - p[1]), k)
            })
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
            .map(|(_, k)| self.centre(k))
    }

    /// The cells a ground robot reaches from `start` (8-neighbour moves over cells with
    /// its footprint's clearance, [`FOOTPRINT_RADIUS`]) that have at least `clearance`.
    pub fn reachable_with_clearance(&self, start: [f64; 2], clearance: f64) -> Vec<usize> {
        let seen = self.reachable(start);
        (0..seen.len())
            .filter(|&k| seen[k] && f64::from(self.clearance[k]) >= clearance)
            .collect()
    }

    /// Per cell: does a ground robot reach it from `start`?
    pub fn reachable(&self, start: [f64; 2]) -> Vec<bool> {
        let (nx, ny) = (self.nx, self.ny);
        let ok = |k: usize| f64::from(self.clearance[k]) >= FOOTPRINT_RADIUS;
        flood_fill(nx, ny, self.cell_of(start), ok)
    }
}

/// The cells of an `nx` × `ny` grid (row-major) reached from `start` through the
/// 8-connected cells where `ok` holds; `start` itself must be `ok` (else nothing is).
/// Shared by a site's floor map and the layouts' reachability check.
pub(crate) fn flood_fill(
    nx: usize,
    ny: usize,
    start: Option<usize>,
    ok: impl Fn(usize) -> bool,
) -> Vec<bool> {
    let mut seen = vec![false; nx * ny];
    let mut queue = std::collections::VecDeque::new();
    if let Some(k) = start
        && ok(k)
    {
        seen[k] = true;
        queue.push_back(k);
    }
    while let Some(k) = queue.pop_front() {
        let (i, j) = ((k % nx) as i64, (k / nx) as i64);
        for (di, dj) in [
            (-1, -1),
            (-1, 0),
            (-1, 1),
            (0, -1),
            (0, 1),
            (1, -1),
            (1, 0),
            (1, 1),
        ] {
            let (a, b) = (i + di, j + dj);
            if a < 0 || b < 0 || a >= nx as i64 || b >= ny as i64 {
                continue;
            }
            let n = b as usize * nx + a as usize;
            if !seen[n] && ok(n) {
                seen[n] = true;
                queue.push_back(n);
            }
        }
    }
    seen
}

fn r6(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

/// The drone's coverage path over a site's floor (x, y, altitude): a boustrophedon whose
/// lanes run along y, skipping every lane whose strip holds no floor and trimming each
/// lane to its strip's floor (the sweep of Choset's boustrophedon decomposition with one
/// cell per strip: a lane crosses walls between rooms rather than splitting into cells,
/// which the drone may, flying above them).
///
/// The altitude is the higher of the study's 2.0 m and `least_altitude` (the highest
/// obstacle plus a margin), at most 100 m; the camera is unchanged, so its footprint grows
/// with the altitude and the lanes are spaced in proportion (0.5 m at 2.0 m). The path
/// starts with a climb waypoint (at 1.0 m) at the lane end nearest `start`, flies the
/// lanes alternately from there, and ends back above the climb point.
pub fn site_coverage_path(
    map: &FloorMap,
    arena: &Arena,
    start: [f64; 2],
    least_altitude: f64,
) -> Vec<[f64; 3]> {
    let alt = DEFAULT_UAV_ALTITUDE.max(least_altitude).min(MAX_ALTITUDE);
    let s = DEFAULT_LANE_SPACING * alt / DEFAULT_UAV_ALTITUDE;
    let [x0, x1, y0, y1] = arena.bounds();
    let mut xs = Vec::new();
    let mut x = x0 + 0.5 * s;
    while x <= x1 - 0.5 * s + 1e-9 {
        xs.push(x);
        x += s;
    }
    if xs.is_empty() {
        xs.push(0.5 * (x0 + x1));
    }
    // Each lane's floor extent in y, or none.
    let mut lanes: Vec<(f64, f64, f64)> = Vec::new();
    for &x in &xs {
        let (lo_x, hi_x) = (x - 0.5 * s, x + 0.5 * s);
        let i_lo = (((lo_x - map.x0) / map.cell).floor().max(0.0)) as usize;
        let i_hi = ((((hi_x - map.x0) / map.cell).ceil()).max(0.0) as usize).min(map.nx);
        let (mut y_lo, mut y_hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for j in 0..map.ny {
            if (i_lo..i_hi).any(|i| map.is_floor(j * map.nx + i)) {
                let y = map.y0 + (j as f64 + 0.5) * map.cell;
                y_lo = y_lo.min(y);
                y_hi = y_hi.max(y);
            }
        }
        if y_lo > y_hi {
            continue;
        }
        let (a, b) = ((y_lo).max(y0 + 0.5 * s), (y_hi).min(y1 - 0.5 * s));
        let (a, b) = if a <= b {
            (a, b)
        } else {
            (0.5 * (y_lo + y_hi), 0.5 * (y_lo + y_hi))
        };
        lanes.push((r6(x), r6(a), r6(b)));
    }
    if lanes.is_empty() {
        let c = arena.center;
        return vec![[c[0], c[1], alt]];
    }
    let (first, last) = (lanes[0].0, lanes[lanes.len() - 1].0);
    if (start[0] - last).abs() < (start[0] - first).abs() {
        lanes.reverse();
    }
    let (x, a, b) = lanes[0];
    let mut at_high = (start[1] - b).abs() <= (start[1] - a).abs();
    let corner = [x, if at_high { b } else { a }];
    let mut path = Vec::with_capacity(2 * lanes.len() + 2);
    path.push([corner[0], corner[1], UAV_CLIMB_ALTITUDE.min(alt)]);
    for (k, &(x, a, b)) in lanes.iter().enumerate() {
        let (enter, leave) = if at_high { (b, a) } else { (a, b) };
        if k > 0 {
            path.push([x, enter, alt]);
        }
        path.push([x, leave, alt]);
        at_high = !at_high;
    }
    path.push([corner[0], corner[1], alt]);
    path
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::BoxObstacle;

    fn wall(x: f64, y: f64, w: f64, h: f64) -> Obstacle {
        Obstacle::Box(BoxObstacle {
            position: [x, y, 0.3],
            size: [w, h, 0.6],
            name: Some("wall".into()),
            yaw: 0.0,
        })
    }

    #[test]
    fn clearance_is_the_distance_to_walls_and_edges() {
        let arena = Arena {
            center: [5.0, 5.0],
            size: [10.0, 10.0],
            wall_height: 0.6,
            wall_thickness: 0.01,
        };
        // a thin wall (thinner than a cell) across x = 5 for y in [0, 8]
        let m = FloorMap::of(&arena, &[wall(5.0, 4.0, 0.02, 8.0)], 0.1);
        assert_eq!((m.nx, m.ny), (100, 100));
        assert!(m.clearance_at([5.0, 3.0]) == 0.0, "the thin wall blocks");
        let c = m.clearance_at([3.05, 3.05]);
        assert!((c - 1.9).abs() < 0.11, "{c}");
        assert!((m.clearance_at([0.05, 9.0]) - 0.05).abs() < 1e-6);
        // reachable around the wall's end, not through it
        let seen = m.reachable([2.0, 2.0]);
        assert!(seen[m.cell_of([8.0, 2.0]).unwrap()]);
        let m2 = FloorMap::of(&arena, &[wall(5.0, 5.0, 0.02, 10.0)], 0.1);
        assert!(!m2.reachable([2.0, 2.0])[m2.cell_of([8.0, 2.0]).unwrap()]);
        assert_eq!(
            m.nearest_with_clearance([0.0, 0.0], 0.44)
                .map(|p| p.map(|v| (v * 100.0).round())),
            Some([45.0, 45.0])
        );
    }

    #[test]
    fn the_coverage_path_skips_strips_without_floor() {
        let arena = Arena {
            center: [5.0, 5.0],
            size: [10.0, 10.0],
            wall_height: 0.6,
            wall_thickness: 0.01,
        };
        // the right half is solid, the top 4 m of the left half too
        let obstacles = [wall(7.5, 5.0, 5.0, 10.0), wall(2.5, 8.0, 5.0, 4.0)];
        let m = FloorMap::of(&arena, &obstacles, 0.05);
        let p = site_coverage_path(&m, &arena, [0.5, 0.5], 1.1);
        assert!(p.iter().all(|w| w[0] < 5.0), "no lane over the solid half");
        assert!(p[1..].iter().all(|w| w[1] <= 6.0 + 1e-9 && w[2] == 2.0));
        assert_eq!(p.len(), 2 * 10 + 1, "10 lanes of 0.5 m, climb and return");
        // above the walls: higher and wider lanes
        let p = site_coverage_path(&m, &arena, [0.5, 0.5], 4.0);
        assert!(p[1..].iter().all(|w| w[2] == 4.0));
        assert_eq!(p.len(), 2 * 5 + 1);
    }
}
