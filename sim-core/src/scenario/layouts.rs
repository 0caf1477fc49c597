//! Layouts varied on one scenario's floor, as the study varied them ("the quantity and
//! location of obstacles as well as the positions of the victims"): the base scenario's
//! arena, walls, boxes and start poses are kept; its rocks and victims are drawn anew per
//! layout, their counts uniform in the requested ranges, with the generator's clearances
//! and postures. Only layouts in which every victim is reachable by the ground robot's
//! footprint count ([`unreachable_victims`]); a rejected draw is redrawn from the next
//! stream of the same seed, so layout `i` is a function of (base, parameters, `i`) alone.
//! An imported site (walls named by the importer) draws its layouts on its floor map
//! instead, walls kept (`site_layout`).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::generate::{KeepOut, place};
use super::{Obstacle, Scenario, rock_mesh};

/// How layouts are drawn.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LayoutParams {
    /// Layouts wanted (`1..=`[`MAX_LAYOUTS`]).
    pub count: u32,
    /// Rocks per layout, inclusive range `[low, high]`.
    pub rocks: [u32; 2],
    /// Victims per layout, inclusive range `[low, high]` (at least 1).
    pub victims: [u32; 2],
    /// Seed of every draw.
    pub seed: u64,
}

/// Most rocks of one layout (a 64 × 64 m site at the study's clutter holds about 1,200;
/// the cost table of docs/benchmarks.md goes to 5,000). Victims: at most
/// [`super::MAX_VICTIMS`].
pub const MAX_LAYOUT_OBJECTS: u32 = 5000;
/// Most layouts of one request.
pub const MAX_LAYOUTS: u32 = 1000;
/// Draws of one layout before it is given up (each redrawn after an unreachable victim).
pub const MAX_REDRAWS: u32 = 64;
/// Cell of the reachability grid, m (coarser on floors over 64 m a side, at most
/// [`REACH_GRID_MAX`] cells a side, so that a large arena's check stays bounded).
pub const REACH_CELL: f64 = 0.025;
/// Most cells of the reachability grid along a side: a 64 × 64 m site keeps the 2.5 cm
/// cells that resolve the 0.23 m gaps between the generator's rocks (400 until issue
/// #37, which made floors over 10 m coarser than those gaps allow).
pub const REACH_GRID_MAX: f64 = 2560.0;
/// The ground robot's footprint radius for reachability, m: half its plan diagonal
/// (0.114 × 0.0535 m body).
pub const FOOTPRINT_RADIUS: f64 = 0.0634;
/// Boxes whose underside is at least this high are driven under (the take-off pad), m:
/// the robot's 0.045 m body plus a margin.
pub const CLEARANCE_HEIGHT: f64 = 0.06;

/// Why a layout could not be made.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LayoutError {
    /// A parameter out of range: the field (`layouts.count`, …) and why.
    #[error("{field}: {message}")]
    Invalid {
        /// The offending field.
        field: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// No draw of this layout had every victim reachable.
    #[error("layout {index}: no draw in {MAX_REDRAWS} had every victim reachable")]
    Unreachable {
        /// The layout.
        index: u32,
    },
}

impl LayoutParams {
    /// Check the ranges (the field names are the request's, under `layouts`).
    pub fn validate(&self) -> Result<(), LayoutError> {
        let bad = |field, message: String| Err(LayoutError::Invalid { field, message });
        if !(1..=MAX_LAYOUTS).contains(&self.count) {
            return bad("layouts.count", format!("must be 1 to {MAX_LAYOUTS}"));
        }
        let victims_max = u32::try_from(super::MAX_VICTIMS).unwrap_or(u32::MAX);
        for (field, [lo, hi], least, max) in [
            ("layouts.rocks", self.rocks, 0, MAX_LAYOUT_OBJECTS),
            ("layouts.victims", self.victims, 1, victims_max),
        ] {
            if lo > hi {
                return bad(
                    field,
                    format!("[{lo}, {hi}]: the low end is above the high end"),
                );
            }
            if lo < least || hi > max {
                return bad(field, format!("must lie within [{least}, {max}]"));
            }
        }
        Ok(())
    }
}

/// The family of layouts `params` draws on `base`: `L` and 8 hex digits of a hash of the
/// base's content and the parameters (not the count: a family grows with more layouts).
pub fn family(base: &Scenario, params: &LayoutParams) -> String {
    use sha2::{Digest, Sha256};
    let key = format!(
        "{}|{:?}|{:?}|{}",
        base.content_hash(),
        params.rocks,
        params.victims,
        params.seed
    );
    let h = Sha256::digest(key.as_bytes());
    format!("L{:02x}{:02x}{:02x}{:02x}", h[0], h[1], h[2], h[3])
}

/// The base name and the family of a layout's name (`scenario-1.L3f2a9c1e.7`), `None` for
/// any other name.
pub fn layout_family(name: &str) -> Option<(&str, &str)> {
    let (rest, index) = name.rsplit_once('.')?;
    let (base, family) = rest.rsplit_once('.')?;
    let hex = family.strip_prefix('L')?;
    (!base.is_empty()
        && hex.len() == 8
        && hex.bytes().all(|b| b.is_ascii_hexdigit())
        && !index.is_empty()
        && index.bytes().all(|b| b.is_ascii_digit()))
    .then_some((base, family))
}

/// Layout `index` (from 0) of `base`'s floor: the base with its rocks and victims drawn
/// anew (module docs). Its name is `{base}.{family}.{index}` ([`family`]); its content
/// hash is that of any scenario.
///
/// ```
/// use sim_core::scenario::{self, LayoutParams, layout, unreachable_victims};
/// let base = scenario::builtin("scenario-1").unwrap();
/// let p = LayoutParams { count: 3, rocks: [4, 12], victims: [3, 3], seed: 0 };
/// let a = layout(&base, &p, 2).unwrap();
/// assert_eq!(a, layout(&base, &p, 2).unwrap());
/// assert_eq!(a.victims.len(), 3);
/// assert_eq!((a.arena.clone(), a.ugv_start.clone()), (base.arena.clone(), base.ugv_start.clone()));
/// assert!(unreachable_victims(&a).is_empty());
/// a.validate().unwrap();
/// ```
pub fn layout(base: &Scenario, params: &LayoutParams, index: u32) -> Result<Scenario, LayoutError> {
    params.validate()?;
    if index >= params.count {
        return Err(LayoutError::Invalid {
            field: "index",
            message: format!(
                "layout {index} of {}: there are {} (0 to {})",
                params.count,
                params.count,
                params.count - 1
            ),
        });
    }
    let boxes: Vec<Obstacle> = base
        .obstacles
        .iter()
        .filter(|o| matches!(o, Obstacle::Box(_)))
        .cloned()
        .collect();
    if super::import::is_site(base) {
        return site_layout(base, params, index, boxes);
    }
    let keep = keep_out(base, &boxes);
    for redraw in 0..MAX_REDRAWS {
        let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
        rng.set_stream((u64::from(index) << 16) | u64::from(redraw));
        let n_rocks = rng.random_range(params.rocks[0]..=params.rocks[1]) as usize;
        let n_victims = rng.random_range(params.victims[0]..=params.victims[1]) as usize;
        let (mut obstacles, victims) =
            place(&mut rng, base.arena.bounds(), &keep, n_rocks, n_victims);
        obstacles.extend(boxes.iter().cloned());
        let s = Scenario {
            name: format!("{}.{}.{index}", base.name, family(base, params)),
            description: format!(
                "Layout {index} of {}'s floor (seed {}, rocks {}–{}, victims {}–{}): {} rocks, {} victims.",
                base.name,
                params.seed,
                params.rocks[0],
                params.rocks[1],
                params.victims[0],
                params.victims[1],
                obstacles.len() - boxes.len(),
                victims.len()
            ),
            obstacles,
            victims,
            // Waypoint lists are the floor's: kept when the base lists its own.
            ..base.clone()
        };
        if !s.victims.is_empty() && unreachable_victims(&s).is_empty() && s.validate().is_ok() {
            return Ok(s);
        }
    }
    Err(LayoutError::Unreachable { index })
}

/// `base` on a square floor of `side` m that keeps its north-west corner (where the
/// study's start poses and take-off pad are): the arena's centre moves, its walls keep
/// their height and thickness, the boxes whose centres fall off the new floor are
/// dropped, and the waypoint lists are left out (generated from the new arena on use).
/// Rocks and victims are kept as they are: [`layout`] draws them anew. Errors name
/// `layouts.arena_size_m` when a start pose falls off the floor.
///
/// ```
/// use sim_core::scenario::{builtin, on_square_floor};
/// let base = builtin("scenario-1").unwrap();
/// let big = on_square_floor(&base, 16.0).unwrap();
/// let ([x0, _, _, y1], [a0, _, _, b1]) = (base.arena.bounds(), big.arena.bounds());
/// assert!((x0 - a0).abs() < 1e-12 && (y1 - b1).abs() < 1e-12);
/// assert_eq!(big.arena.size, [16.0, 16.0]);
/// assert_eq!(big.ugv_start, base.ugv_start);
/// ```
pub fn on_square_floor(base: &Scenario, side: f64) -> Result<Scenario, LayoutError> {
    let [x0, _, _, y1] = base.arena.bounds();
    let mut s = base.clone();
    s.arena.size = [side, side];
    s.arena.center = [x0 + 0.5 * side, y1 - 0.5 * side];
    s.uav_waypoints = None;
    s.ugv_scan_waypoints = None;
    let arena = s.arena.clone();
    s.obstacles.retain(|o| match o {
        Obstacle::Box(b) => arena.contains([b.position[0], b.position[1]]),
        Obstacle::Rock(r) => arena.contains([r.position[0], r.position[1]]),
    });
    s.victims
        .retain(|v| arena.contains([v.position[0], v.position[1]]));
    let starts_on_floor = std::iter::once(&s.ugv_start)
        .chain(&s.ugv_starts)
        .all(|p| arena.contains(p.position))
        && std::iter::once(&s.uav_start)
            .chain(&s.uav_starts)
            .all(|p| arena.contains([p.position[0], p.position[1]]));
    if !(side.is_finite() && side > 0.0 && starts_on_floor) {
        return Err(LayoutError::Invalid {
            field: "layouts.arena_size_m",
            message: format!(
                "{side} m: the scenario's start poses must lie on the square floor from its north-west corner"
            ),
        });
    }
    Ok(s)
}

/// How many objects a density asks for on `area_m2` m²: `density × area / per_m2`,
/// rounded to the nearest whole object (`rocks_per_m2` with `per_m2` 1,
/// `victims_per_100m2` with 100).
///
/// ```
/// assert_eq!(sim_core::scenario::count_for_density(0.3, 64.0 * 64.0, 1.0), 1229);
/// assert_eq!(sim_core::scenario::count_for_density(1.0, 16.0 * 16.0, 100.0), 3);
/// ```
pub fn count_for_density(density: f64, area_m2: f64, per_m2: f64) -> usize {
    let n = (density * area_m2 / per_m2).round();
    if n.is_finite() && n > 0.0 {
        n as usize
    } else {
        0
    }
}

/// Layout `index` of an imported site ([`super::import::is_site`]): its walls, unknown
/// space, pad and start poses kept, rocks (extra debris) and then victims drawn on the
/// floor map ([`super::FloorMap`]) reachable from the ground robot's start, so that every
/// victim is reachable by construction: rocks at least 0.4 m clear of walls, 0.6 m from
/// the ground robot's start, 0.8 m from the drone's and 0.75 m from each other; victims as
/// an import places them, on the floor the rocks leave.
fn site_layout(
    base: &Scenario,
    params: &LayoutParams,
    index: u32,
    boxes: Vec<Obstacle>,
) -> Result<Scenario, LayoutError> {
    use super::{FloorMap, Rock};
    let start = base.ugv_start.position;
    let uav = [base.uav_start.position[0], base.uav_start.position[1]];
    let floor = FloorMap::of(&base.arena, &boxes, 0.0);
    let candidates = floor.reachable_with_clearance(start, 0.4);
    let far = |p: [f64; 2], q: [f64; 2], d: f64| (p[0] - q[0]).hypot(p[1] - q[1]) >= d;
    let r6 = |v: f64| (v * 1e6).round() / 1e6;
    for redraw in 0..MAX_REDRAWS {
        let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
        rng.set_stream((u64::from(index) << 16) | u64::from(redraw));
        let n_rocks = rng.random_range(params.rocks[0]..=params.rocks[1]) as usize;
        let n_victims = rng.random_range(params.victims[0]..=params.victims[1]) as usize;
        let mut rocks: Vec<[f64; 2]> = Vec::new();
        let mut obstacles = Vec::with_capacity(n_rocks + boxes.len());
        for _ in 0..n_rocks {
            if candidates.is_empty() {
                break;
            }
            let placed = (0..2000).find_map(|_| {
                let c = floor.centre(candidates[rng.random_range(0..candidates.len())]);
                let p = [r6(c[0]), r6(c[1])];
                (far(p, start, 0.6) && far(p, uav, 0.8) && rocks.iter().all(|&q| far(p, q, 0.75)))
                    .then_some(p)
            });
            let Some(p) = placed else { break };
            rocks.push(p);
            obstacles.push(Obstacle::Rock(Rock {
                position: [p[0], p[1], 0.1],
                scale: super::generate::ROCK_SCALE,
                yaw: r6(rng.random_range(-std::f64::consts::PI..std::f64::consts::PI)),
            }));
        }
        let n_placed_rocks = obstacles.len();
        obstacles.extend(boxes.iter().cloned());
        let map = FloorMap::of(&base.arena, &obstacles, 0.0);
        let victims = super::import::place_victims(&map, start, &[], n_victims, rng.random());
        if victims.len() < n_victims {
            continue;
        }
        let s = Scenario {
            name: format!("{}.{}.{index}", base.name, family(base, params)),
            description: format!(
                "Layout {index} of site {} (seed {}, rocks {}–{}, victims {}–{}): {} rocks, {} victims.",
                base.name,
                params.seed,
                params.rocks[0],
                params.rocks[1],
                params.victims[0],
                params.victims[1],
                n_placed_rocks,
                victims.len()
            ),
            obstacles,
            victims,
            ..base.clone()
        };
        if s.validate().is_ok() {
            return Ok(s);
        }
    }
    Err(LayoutError::Unreachable { index })
}

/// What placed objects keep clear of on the base floor: every start pose, and every box
/// (half its plan diagonal plus a rock's, or plus a victim's reach, as the generator
/// keeps from the take-off pad).
fn keep_out(base: &Scenario, boxes: &[Obstacle]) -> KeepOut {
    const ROCK_UGV: f64 = 0.6;
    const VICTIM_UGV: f64 = 0.5;
    const ROCK_HALF_DIAGONAL_AND_GAP: f64 = 0.38;
    const VICTIM_REACH_AND_GAP: f64 = 0.23;
    let mut keep = KeepOut {
        rocks: Vec::new(),
        victims: Vec::new(),
    };
    for p in std::iter::once(&base.ugv_start).chain(&base.ugv_starts) {
        keep.rocks.push((p.position, ROCK_UGV));
        keep.victims.push((p.position, VICTIM_UGV));
    }
    for p in std::iter::once(&base.uav_start).chain(&base.uav_starts) {
        let xy = [p.position[0], p.position[1]];
        keep.rocks.push((xy, ROCK_HALF_DIAGONAL_AND_GAP + 0.42));
    }
    for o in boxes {
        if let Obstacle::Box(b) = o {
            let h = 0.5 * b.size[0].hypot(b.size[1]);
            let xy = [b.position[0], b.position[1]];
            keep.rocks.push((xy, h + ROCK_HALF_DIAGONAL_AND_GAP));
            keep.victims.push((xy, h + VICTIM_REACH_AND_GAP));
        }
    }
    keep
}

/// Distance from `p` to a rectangle of half sizes `h` centred at `c`, turned by `yaw`
/// (0 inside).
fn to_rectangle(p: [f64; 2], c: [f64; 2], h: [f64; 2], yaw: f64) -> f64 {
    let (dx, dy) = (p[0] - c[0], p[1] - c[1]);
    let (s, co) = yaw.sin_cos();
    let (lx, ly) = (co * dx + s * dy, -s * dx + co * dy);
    let ex = (lx.abs() - h[0]).max(0.0);
    let ey = (ly.abs() - h[1]).max(0.0);
    ex.hypot(ey)
}

/// The victims (indices) the ground robot cannot reach from its start: on a grid of
/// [`REACH_CELL`] over the floor, a cell is blocked when its centre is within
/// [`FOOTPRINT_RADIUS`] of a rock's plan rectangle, of a box low enough to block
/// ([`CLEARANCE_HEIGHT`]) or of the walls; a victim is reachable when a cell connected
/// (8-neighbours) to the start's is within the reach radius (0.25 m) of it, less half a
/// cell's diagonal.
pub fn unreachable_victims(s: &Scenario) -> Vec<usize> {
    let ReachGrid {
        x0,
        y0,
        cell,
        nx,
        ny,
        seen,
    } = reach_grid(s);
    let centre = |i: usize, j: usize| [x0 + (i as f64 + 0.5) * cell, y0 + (j as f64 + 0.5) * cell];
    let reach = super::REACH_RADIUS - 0.5 * cell * std::f64::consts::SQRT_2;
    let span = (reach / cell).ceil() as i64 + 1;
    s.victims
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            let p = [v.position[0], v.position[1]];
            let (ci, cj) = (
                ((p[0] - x0) / cell).floor() as i64,
                ((p[1] - y0) / cell).floor() as i64,
            );
            // The cells within `span` of the victim's, on the floor.
            let near = (cj - span..=cj + span)
                .filter(|j| (0..ny as i64).contains(j))
                .flat_map(|j| {
                    (ci - span..=ci + span)
                        .filter(|i| (0..nx as i64).contains(i))
                        .map(move |i| (i as usize, j as usize))
                });
            !near.into_iter().any(|(i, j)| {
                seen[j * nx + i] && {
                    let c = centre(i, j);
                    (c[0] - p[0]).hypot(c[1] - p[1]) <= reach
                }
            })
        })
        .map(|(i, _)| i)
        .collect()
}

/// The floor's cells the ground robot can reach from its start (module docs of
/// [`unreachable_victims`] for the grid).
struct ReachGrid {
    x0: f64,
    y0: f64,
    cell: f64,
    nx: usize,
    ny: usize,
    /// Per cell (row-major from the south-west corner): reachable.
    seen: Vec<bool>,
}

fn reach_grid(s: &Scenario) -> ReachGrid {
    let [x0, x1, y0, y1] = s.arena.bounds();
    let cell = REACH_CELL.max((x1 - x0).max(y1 - y0) / REACH_GRID_MAX);
    let nx = ((x1 - x0) / cell).ceil().max(1.0) as usize;
    let ny = ((y1 - y0) / cell).ceil().max(1.0) as usize;
    let centre = |i: usize, j: usize| [x0 + (i as f64 + 0.5) * cell, y0 + (j as f64 + 0.5) * cell];
    let [mx0, mx1, my0, my1] = rock_mesh().plan_bounds();
    // (centre, half sizes, yaw) of every blocking footprint.
    let mut rects: Vec<([f64; 2], [f64; 2], f64)> = Vec::new();
    for o in &s.obstacles {
        match o {
            Obstacle::Rock(r) => {
                // The mesh's plan rectangle, around the rock's origin (not re-centred).
                let (s_, c) = r.yaw.sin_cos();
                let (ox, oy) = (0.5 * (mx0 + mx1) * r.scale, 0.5 * (my0 + my1) * r.scale);
                rects.push((
                    [
                        r.position[0] + c * ox - s_ * oy,
                        r.position[1] + s_ * ox + c * oy,
                    ],
                    [0.5 * (mx1 - mx0) * r.scale, 0.5 * (my1 - my0) * r.scale],
                    r.yaw,
                ));
            }
            Obstacle::Box(b) => {
                if b.position[2] - 0.5 * b.size[2] < CLEARANCE_HEIGHT {
                    rects.push((
                        [b.position[0], b.position[1]],
                        [0.5 * b.size[0], 0.5 * b.size[1]],
                        b.yaw,
                    ));
                }
            }
        }
    }
    let mut blocked: Vec<bool> = (0..nx * ny)
        .map(|k| {
            let p = centre(k % nx, k / nx);
            p[0] - x0 < FOOTPRINT_RADIUS
                || x1 - p[0] < FOOTPRINT_RADIUS
                || p[1] - y0 < FOOTPRINT_RADIUS
                || y1 - p[1] < FOOTPRINT_RADIUS
        })
        .collect();
    // Each footprint tests only the cells within its circumscribed circle plus the
    // radius (a cell farther away is farther than the radius from it), so the check
    // costs the floor's cells plus the obstacles' own, not their product.
    for &(c, h, yaw) in &rects {
        let reach = h[0].hypot(h[1]) + FOOTPRINT_RADIUS + cell;
        let lo = |v: f64, o: f64| (((v - reach - o) / cell).floor().max(0.0)) as usize;
        let hi =
            |v: f64, o: f64, n: usize| ((((v + reach - o) / cell).ceil().max(0.0)) as usize).min(n);
        for j in lo(c[1], y0)..hi(c[1], y0, ny) {
            for i in lo(c[0], x0)..hi(c[0], x0, nx) {
                let k = j * nx + i;
                if !blocked[k] && to_rectangle(centre(i, j), c, h, yaw) < FOOTPRINT_RADIUS {
                    blocked[k] = true;
                }
            }
        }
    }
    let cell_of = |p: [f64; 2]| -> Option<usize> {
        let i = ((p[0] - x0) / cell).floor();
        let j = ((p[1] - y0) / cell).floor();
        (i >= 0.0 && j >= 0.0 && (i as usize) < nx && (j as usize) < ny)
            .then(|| j as usize * nx + i as usize)
    };
    let seen = super::floor::flood_fill(nx, ny, cell_of(s.ugv_start.position), |k| !blocked[k]);
    ReachGrid {
        x0,
        y0,
        cell,
        nx,
        ny,
        seen,
    }
}

/// The floor area a clutter density is counted on (`layouts.rocks_per_m2`,
/// `victims_per_100m2`), m²: on a floor with walls or boxes that block the ground robot
/// (an imported site, the study's boxes), the floor it can reach from its start with no
/// rocks on it (the cells of [`unreachable_victims`]' grid connected to the start, each a
/// cell's area); on an open floor (rocks alone, as the generator's square floors), the
/// whole arena, so a density means the same on every open floor of any size.
pub fn density_area_m2(s: &Scenario) -> f64 {
    let walled = s.obstacles.iter().any(|o| match o {
        Obstacle::Box(b) => {
            b.position[2] - 0.5 * b.size[2] < CLEARANCE_HEIGHT
                && b.name.as_deref() != Some("takeoff_pad")
        }
        Obstacle::Rock(_) => false,
    });
    if !walled {
        return s.arena.size[0] * s.arena.size[1];
    }
    let bare = Scenario {
        obstacles: s
            .obstacles
            .iter()
            .filter(|o| matches!(o, Obstacle::Box(_)))
            .cloned()
            .collect(),
        victims: Vec::new(),
        ..s.clone()
    };
    let g = reach_grid(&bare);
    g.seen.iter().filter(|&&r| r).count() as f64 * g.cell * g.cell
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{BoxObstacle, builtin};

    fn params(count: u32, rocks: [u32; 2], victims: [u32; 2]) -> LayoutParams {
        LayoutParams {
            count,
            rocks,
            victims,
            seed: 3,
        }
    }

    #[test]
    fn layouts_keep_the_floor_and_vary_rocks_and_victims() {
        for name in ["scenario-1", "scenario-2"] {
            let base = builtin(name).unwrap();
            let p = params(20, [4, 12], [2, 4]);
            let all: Vec<Scenario> = (0..20).map(|i| layout(&base, &p, i).unwrap()).collect();
            let boxes = |s: &Scenario| {
                s.obstacles
                    .iter()
                    .filter(|o| matches!(o, Obstacle::Box(_)))
                    .cloned()
                    .collect::<Vec<_>>()
            };
            for (i, s) in all.iter().enumerate() {
                assert_eq!(s.name, format!("{name}.{}.{i}", family(&base, &p)));
                assert_eq!(
                    layout_family(&s.name),
                    Some((name, family(&base, &p).as_str()))
                );
                assert_eq!(
                    (&s.arena, &s.ugv_start, &s.uav_start),
                    (&base.arena, &base.ugv_start, &base.uav_start)
                );
                assert_eq!(boxes(s), boxes(&base));
                let rocks = s.rocks().count() as u32;
                assert!((4..=12).contains(&rocks), "{rocks}");
                assert!((2..=4).contains(&(s.victims.len() as u32)));
                assert!(unreachable_victims(s).is_empty());
                s.validate().unwrap();
            }
            let hashes: std::collections::BTreeSet<String> =
                all.iter().map(|s| s.content_hash()).collect();
            assert_eq!(hashes.len(), 20, "every layout differs");
            // Reproducible from (base, parameters, i); another seed draws others.
            assert_eq!(layout(&base, &p, 7).unwrap(), all[7]);
            let other = layout(
                &base,
                &LayoutParams {
                    seed: 4,
                    ..p.clone()
                },
                7,
            )
            .unwrap();
            assert_ne!(other.content_hash(), all[7].content_hash());
        }
    }

    #[test]
    fn the_built_in_victims_are_reachable_and_a_walled_off_one_is_not() {
        for name in ["scenario-1", "scenario-2"] {
            assert!(
                unreachable_victims(&builtin(name).unwrap()).is_empty(),
                "{name}"
            );
        }
        // A low box wall across the floor at x = 3.0 cuts off every victim beyond it.
        let mut s = builtin("scenario-1").unwrap();
        s.obstacles.push(Obstacle::Box(BoxObstacle {
            position: [3.0, 1.97, 0.05],
            size: [0.05, 4.0, 0.1],
            name: None,
            yaw: 0.0,
        }));
        let beyond: Vec<usize> = s
            .victims
            .iter()
            .enumerate()
            .filter(|(_, v)| v.position[0] > 3.0)
            .map(|(i, _)| i)
            .collect();
        assert!(!beyond.is_empty(), "scenario-1 has a victim beyond x = 3");
        assert_eq!(unreachable_victims(&s), beyond);
        // Raised as high as the take-off pad, it is driven under.
        if let Some(Obstacle::Box(b)) = s.obstacles.last_mut() {
            b.position[2] = 0.34;
        }
        assert!(unreachable_victims(&s).is_empty());
    }

    #[test]
    fn bad_parameters_name_their_field() {
        let base = builtin("scenario-1").unwrap();
        let field = |p: LayoutParams| match layout(&base, &p, 0) {
            Err(LayoutError::Invalid { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        assert_eq!(field(params(0, [4, 12], [3, 3])), "layouts.count");
        assert_eq!(
            field(params(MAX_LAYOUTS + 1, [4, 12], [3, 3])),
            "layouts.count"
        );
        assert_eq!(field(params(5, [12, 4], [3, 3])), "layouts.rocks");
        assert_eq!(field(params(5, [4, 12], [0, 3])), "layouts.victims");
        assert_eq!(field(params(5, [4, 100_000], [3, 3])), "layouts.rocks");
        assert!(matches!(
            layout(&base, &params(5, [4, 12], [3, 3]), 5),
            Err(LayoutError::Invalid { field: "index", .. })
        ));
    }
}
