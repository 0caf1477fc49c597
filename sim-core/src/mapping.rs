//! The SLAM robot's occupancy grid (docs/model.md §5.6): IR ray integration, the path check and
//! the detour candidates.
//!
//! ```
//! use sim_core::mapping::OccupancyGrid;
//! use sim_core::scenario::Arena;
//! let mut g = OccupancyGrid::for_arena(&Arena::builtin());
//! assert_eq!(g.n(), 20);
//! // a ray from (1.0, 1.0) along +x that hits something 0.2 m away
//! g.integrate_ray([1.0, 1.0], 0.0, 0.2);
//! assert_eq!(g.value([1.2, 1.0]), 1.0);
//! assert!(g.value([1.0, 1.0]) < 0.5);
//! ```

use crate::scenario::Arena;
use serde::{Deserialize, Serialize};

/// Cell size, m: the study's 3.9 m / 20.
pub const CELL_SIZE: f64 = 0.195;

/// Cells per side for the built-in arena.
pub const BUILTIN_N: usize = 20;

/// The study's grid bounds for the built-in arena: x ∈ [0.1, 4.0], y ∈ [0.0, 3.9].
pub const BUILTIN_BOUNDS: [f64; 4] = [0.1, 4.0, 0.0, 3.9];

/// Value of a cell never observed.
pub const UNKNOWN: f32 = -1.0;

/// Cells above this are occupied (path check, detour clearance).
pub const OCCUPIED_THRESHOLD: f32 = 0.6;

/// Ray integration step, m.
pub const RAY_STEP: f64 = 0.05;

/// Longest distance integrated along a ray, m (the IR range).
pub const RAY_MAX: f64 = 0.4;

/// How much a cell a ray passes through is lowered, per sample.
pub const FREE_DECREMENT: f32 = 0.05;

/// Value an unknown cell counts as before it is first lowered.
pub const UNKNOWN_PRIOR: f32 = 0.5;

/// Path check: first sample, step and farthest sample along the path, m.
pub const PATH_CHECK: (f64, f64, f64) = (0.1, 0.05, 0.5);

/// Detour candidates' lateral offset from the blocking point, m.
pub const DETOUR_OFFSET: f64 = 0.3;

/// Tolerance for float loop bounds.
const EPS: f64 = 1e-9;

/// An N × N occupancy grid: −1 unknown, 0 free … 1 occupied.
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyGrid {
    /// Cells per side.
    n: usize,
    /// x_min, x_max, y_min, y_max.
    bounds: [f64; 4],
    /// `cells[i * n + j]`, i along x, j along y.
    cells: Vec<f32>,
    /// N / (x_max − x_min) and N / (y_max − y_min): index scale factors, so indexing
    /// multiplies instead of divides (it runs ~130 times per SLAM step).
    scale: [f64; 2],
}

impl OccupancyGrid {
    /// An all-unknown grid of `n` × `n` cells over `bounds` (`[x_min, x_max, y_min, y_max]`).
    ///
    /// # Panics
    /// If `n == 0` or the bounds are empty or not finite.
    pub fn new(n: usize, bounds: [f64; 4]) -> Self {
        assert!(n > 0, "grid needs at least one cell");
        assert!(
            bounds.iter().all(|b| b.is_finite()) && bounds[1] > bounds[0] && bounds[3] > bounds[2],
            "bad grid bounds {bounds:?}"
        );
        Self {
            n,
            bounds,
            cells: vec![UNKNOWN; n * n],
            scale: [
                n as f64 / (bounds[1] - bounds[0]),
                n as f64 / (bounds[3] - bounds[2]),
            ],
        }
    }

    /// The grid the SLAM robot uses in `arena`: the study's 20 × 20 over
    /// x ∈ [0.1, 4.0], y ∈ [0.0, 3.9] in the built-in arena; elsewhere a square grid of
    /// 0.195 m cells from the floor's south-west corner, N = ⌈longer side / 0.195⌉, so it
    /// covers the whole floor (a non-square floor leaves the cells beyond its shorter
    /// side unknown, and the IR marks the wall there as occupied).
    pub fn for_arena(arena: &Arena) -> Self {
        if arena.is_builtin() {
            return Self::new(BUILTIN_N, BUILTIN_BOUNDS);
        }
        let [x0, x1, y0, y1] = arena.bounds();
        let side = (x1 - x0).max(y1 - y0);
        let n = ((side / CELL_SIZE) - EPS).ceil().max(1.0) as usize;
        let len = n as f64 * CELL_SIZE;
        Self::new(n, [x0, x0 + len, y0, y0 + len])
    }

    /// Cells per side.
    pub fn n(&self) -> usize {
        self.n
    }

    /// `[x_min, x_max, y_min, y_max]`.
    pub fn bounds(&self) -> [f64; 4] {
        self.bounds
    }

    /// All cells, `cells()[i * n + j]`, i along x, j along y.
    pub fn cells(&self) -> &[f32] {
        &self.cells
    }

    /// A snapshot for a recorded frame.
    pub fn to_frame(&self) -> GridFrame {
        GridFrame {
            n: self.n,
            bounds: self.bounds,
            cells: self.cells.clone(),
            explorer: None,
            patch: false,
            tiles: Vec::new(),
        }
    }

    /// Is `p` inside the grid's bounds (edges included)?
    pub fn contains(&self, p: [f64; 2]) -> bool {
        let [x0, x1, y0, y1] = self.bounds;
        (x0..=x1).contains(&p[0]) && (y0..=y1).contains(&p[1])
    }

    /// Cell index of `p`: i = ⌊(x − X_min)/(X_max − X_min) · N⌋ clamped to [0, N − 1],
    /// the same for j (NaN clamps to 0).
    ///
    /// Hot: 16 rays × up to 8 samples every step. Truncation then clamping equals floor
    /// then clamping for every input — x ≥ 0 truncates to ⌊x⌋; x < 0 truncates to a value
    /// ≤ 0 and floors to one < 0, both clamping to 0; NaN casts to 0; ±∞ saturate — so the
    /// cast replaces `floor` (a libm call on the baseline x86-64 target) exactly.
    #[inline]
    pub fn index(&self, p: [f64; 2]) -> (usize, usize) {
        let [x0, x1, y0, y1] = self.bounds;
        let n = self.n as f64;
        let last = self.n as i64 - 1;
        let f =
            |v: f64, lo: f64, hi: f64| (((v - lo) / (hi - lo) * n) as i64).clamp(0, last) as usize;
        (f(p[0], x0, x1), f(p[1], y0, y1))
    }

    /// The cell at index (i, j).
    pub fn get(&self, i: usize, j: usize) -> f32 {
        self.cells[i * self.n + j]
    }

    /// The value of the (clamped) cell under `p`.
    pub fn value(&self, p: [f64; 2]) -> f32 {
        let (i, j) = self.index(p);
        self.get(i, j)
    }

    #[inline]
    fn cell_mut(&mut self, p: [f64; 2]) -> &mut f32 {
        let (i, j) = self.index(p);
        &mut self.cells[i * self.n + j]
    }

    /// Integrate one IR ray from `origin` along `angle` that measured `d` m (∞ or NaN:
    /// nothing): samples at 0, 0.05, … strictly below min(d, 0.4) lower their cell to
    /// max(0, v − 0.05), an unknown cell counting as 0.5 first (so a cell is lowered once
    /// per sample that falls in it); if d < 0.4 the cell at distance d is set to 1.0.
    /// Points off the grid fall in the clamped border cell, as in the reference.
    pub fn integrate_ray(&mut self, origin: [f64; 2], angle: f64, d: f64) {
        let (s, c) = angle.sin_cos();
        self.integrate_ray_dir(origin, [c, s], d);
    }

    /// [`OccupancyGrid::integrate_ray`] with the ray's unit direction (cos, sin) given,
    /// for callers that rotate precomputed directions instead of calling `sin_cos`.
    pub fn integrate_ray_dir(&mut self, origin: [f64; 2], dir: [f64; 2], d: f64) {
        let d = if d.is_nan() { RAY_MAX } else { d.max(0.0) };
        let lim = d.min(RAY_MAX);
        let [c, s] = dir;
        let samples = (lim / RAY_STEP - EPS).ceil().max(0.0) as usize;
        for k in 0..samples {
            let t = k as f64 * RAY_STEP;
            let cell = self.cell_mut([origin[0] + t * c, origin[1] + t * s]);
            let v = if *cell < 0.0 { UNKNOWN_PRIOR } else { *cell };
            *cell = (v - FREE_DECREMENT).max(0.0);
        }
        if d < RAY_MAX {
            *self.cell_mut([origin[0] + d * c, origin[1] + d * s]) = 1.0;
        }
    }

    /// The map update of one step from the four sensor readings (docs/model.md §5.6): each raw
    /// value (front, left, back, right) becomes a distance by [`crate::ir::distance_from_raw`]
    /// and is integrated by [`OccupancyGrid::integrate_ray_dir`] from the robot's GPS point
    /// along its sensor's axis (θ + 0, +π/2, +π, −π/2).
    pub fn integrate_readings(&mut self, position: [f64; 2], heading: f64, raw: &[f64; 4]) {
        let (s, c) = heading.sin_cos();
        // The axes are the heading turned by multiples of 90°: no further sin/cos.
        let axes = [[c, s], [-s, c], [-c, -s], [s, -c]];
        for (axis, &r) in axes.iter().zip(raw) {
            self.integrate_ray_dir(position, *axis, crate::ir::distance_from_raw(r));
        }
    }

    /// The path check: sample from 0.1 m to min(0.5 m, |to − from|) in 0.05 m steps along
    /// the unit vector from `from` to `to`; the first sample on a cell > 0.6 blocks, and is
    /// returned. Indices are clamped (docs/model.md §5.6), so a sample off the grid reads its
    /// border cell: nothing is "outside". `None`: the path ahead is clear (also when the target is
    /// closer than 0.1 m).
    pub fn path_check(&self, from: [f64; 2], to: [f64; 2]) -> Option<[f64; 2]> {
        let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
        let dist = dx.hypot(dy);
        if dist.is_nan() || dist <= 0.0 {
            return None;
        }
        let u = [dx / dist, dy / dist];
        let (first, step, far) = PATH_CHECK;
        let end = far.min(dist);
        let mut k = 0;
        loop {
            let t = first + k as f64 * step;
            if t > end + EPS {
                return None;
            }
            let p = [from[0] + t * u[0], from[1] + t * u[1]];
            if self.value(p) > OCCUPIED_THRESHOLD {
                return Some(p);
            }
            k += 1;
        }
    }

    /// The two detour candidates from blocking point `p0` for a path along unit vector
    /// `u`: (D_L, D_R) = (p₀ + 0.3·(−u_y, u_x), p₀ + 0.3·(u_y, −u_x)).
    pub fn detour_candidates(p0: [f64; 2], u: [f64; 2]) -> ([f64; 2], [f64; 2]) {
        (
            [p0[0] - DETOUR_OFFSET * u[1], p0[1] + DETOUR_OFFSET * u[0]],
            [p0[0] + DETOUR_OFFSET * u[1], p0[1] - DETOUR_OFFSET * u[0]],
        )
    }

    /// A detour candidate is clear when no cell of the 3 × 3 neighbourhood of its
    /// (clamped) cell is occupied (> 0.6), where a neighbour off the grid counts as
    /// occupied (docs/model.md §5.6): so a candidate on, or clamped to, a border cell is never
    /// clear. Unknown cells do not block.
    pub fn is_clear(&self, p: [f64; 2]) -> bool {
        let (i, j) = self.index(p);
        if i == 0 || j == 0 || i + 1 >= self.n || j + 1 >= self.n {
            return false;
        }
        (i - 1..=i + 1).all(|a| (j - 1..=j + 1).all(|b| self.get(a, b) <= OCCUPIED_THRESHOLD))
    }

    /// Set a cell directly (tests and replays).
    pub fn set(&mut self, i: usize, j: usize, v: f32) {
        self.cells[i * self.n + j] = v;
    }
}

/// Occupancy grid snapshot (`slam_ugv`), row-major by i then j... see `cells`.
#[derive(Clone, PartialEq, Serialize, Deserialize)]
pub struct GridFrame {
    /// Cells per side.
    pub n: usize,
    /// Grid bounds: x_min, x_max, y_min, y_max.
    pub bounds: [f64; 4],
    /// `cells[i * n + j]`, i along x, j along y; −1 unknown, 0 free … 1 occupied.
    pub cells: Vec<f32>,
    /// The rest of an explorer's belief, on the same frames as its grid (`explorer`
    /// teams only; absent in older recordings).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub explorer: Option<ExplorerLayers>,
    /// A large grid's recorded frames carry only what changed (docs/recordings.md#grids):
    /// `true` here means `cells` (and the explorer's `seen`) are empty and `tiles` holds
    /// the squares of cells that changed since the previous grid frame, to be written
    /// over it ([`GridFrame::apply`]). Absent (false): a whole grid.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub patch: bool,
    /// With `patch`: the changed squares of cells (empty: nothing changed).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub tiles: Vec<GridTile>,
}

/// A square (or, at the grid's far edges, a rectangle) of a grid's cells: cells
/// `[i0, i0 + ni) × [j0, j0 + nj)`, with `cells[a * nj + b]` the cell `(i0 + a, j0 + b)`,
/// as in [`GridFrame::cells`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GridTile {
    /// First cell along x.
    pub i0: u32,
    /// First cell along y.
    pub j0: u32,
    /// Cells along x.
    pub ni: u32,
    /// Cells along y.
    pub nj: u32,
    /// The cells' values (−1 unknown, 0 free … 1 occupied).
    pub cells: Vec<f32>,
    /// The explorer's seen layer over the same cells (empty for other grids).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub seen: Vec<u8>,
    /// The explorer's frontier cells within the tile, their centres in row-major cell
    /// order, m (empty: none there, or not an explorer's grid). In a patch they replace
    /// the frontiers the tile's squares had ([`ExplorerLayers::frontiers`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub frontiers: Vec<[f64; 2]>,
}

/// As derived, but a whole grid's (`patch` false, no tiles) leaves those two fields out,
/// so that a whole grid reads as it did before patches existed (the behaviour checkers
/// hash the explorers' belief through this).
impl std::fmt::Debug for GridFrame {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut d = f.debug_struct("GridFrame");
        d.field("n", &self.n)
            .field("bounds", &self.bounds)
            .field("cells", &self.cells)
            .field("explorer", &self.explorer);
        if self.patch || !self.tiles.is_empty() {
            d.field("patch", &self.patch).field("tiles", &self.tiles);
        }
        d.finish()
    }
}

impl GridFrame {
    /// Write a recorded grid frame over this one (the grid as of the previous grid
    /// frame): a whole grid replaces it; a patch of the same grid (`n`) writes its tiles
    /// (cells, seen layer, and the frontiers within each tile in place of those it had)
    /// and takes its estimates. A patch of another shape, or a tile off the
    /// grid, is ignored whole, so a reader never panics on a recording.
    ///
    /// ```
    /// use sim_core::mapping::{GridFrame, GridTile};
    /// let mut g = GridFrame { n: 2, bounds: [0.0, 1.0, 0.0, 1.0], cells: vec![-1.0; 4],
    ///     explorer: None, patch: false, tiles: Vec::new() };
    /// let p = GridFrame { cells: Vec::new(), patch: true, tiles: vec![GridTile {
    ///     i0: 1, j0: 0, ni: 1, nj: 2, cells: vec![0.0, 1.0], seen: Vec::new(),
    ///     frontiers: Vec::new() }], ..g.clone() };
    /// g.apply(&p);
    /// assert_eq!(g.cells, [-1.0, -1.0, 0.0, 1.0]);
    /// assert!(!g.patch);
    /// ```
    pub fn apply(&mut self, next: &GridFrame) {
        if !next.patch {
            self.clone_from(next);
            return;
        }
        let n = self.n;
        let fits = |t: &GridTile| {
            let (i1, j1) = (t.i0 as usize + t.ni as usize, t.j0 as usize + t.nj as usize);
            i1 <= n
                && j1 <= n
                && t.cells.len() == t.ni as usize * t.nj as usize
                && (t.seen.is_empty() || t.seen.len() == t.cells.len())
        };
        if next.n != n || self.cells.len() != n * n || !next.tiles.iter().all(fits) {
            return;
        }
        for t in &next.tiles {
            let nj = t.nj as usize;
            for a in 0..t.ni as usize {
                let row = (t.i0 as usize + a) * n + t.j0 as usize;
                self.cells[row..row + nj].copy_from_slice(&t.cells[a * nj..(a + 1) * nj]);
                if let Some(layers) = self.explorer.as_mut()
                    && !t.seen.is_empty()
                    && layers.seen.len() == n * n
                {
                    layers.seen[row..row + nj].copy_from_slice(&t.seen[a * nj..(a + 1) * nj]);
                }
            }
        }
        let bounds = self.bounds;
        if let (Some(mine), Some(theirs)) = (self.explorer.as_mut(), next.explorer.as_ref()) {
            // The frontiers: a patch's tiles carry those within them (a patch of an older
            // recording carried the whole list instead, which replaces them all).
            if !theirs.frontiers.is_empty() {
                mine.frontiers.clone_from(&theirs.frontiers);
            } else if !next.tiles.is_empty() {
                let cell = |p: &[f64; 2]| cell_of_point(n, bounds, *p);
                let inside = |t: &GridTile, (i, j): (usize, usize)| {
                    (t.i0 as usize..(t.i0 + t.ni) as usize).contains(&i)
                        && (t.j0 as usize..(t.j0 + t.nj) as usize).contains(&j)
                };
                mine.frontiers
                    .retain(|p| !next.tiles.iter().any(|t| inside(t, cell(p))));
                for t in &next.tiles {
                    mine.frontiers.extend_from_slice(&t.frontiers);
                }
                mine.frontiers.sort_by_key(|p| {
                    let (i, j) = cell(p);
                    i * n + j
                });
            }
            mine.estimates.clone_from(&theirs.estimates);
        }
    }

    /// The cell `(i, j)` whose square holds `p` (clamped to the grid).
    pub fn cell_of(&self, p: [f64; 2]) -> (usize, usize) {
        cell_of_point(self.n, self.bounds, p)
    }

    /// An empty grid (every cell unknown, nothing seen) of `patch`'s shape, for a reader
    /// whose first grid frame is a patch (a live viewer who joined late).
    pub fn unknown_like(patch: &GridFrame) -> GridFrame {
        let cells = patch.n.saturating_mul(patch.n).min(1 << 26);
        GridFrame {
            n: patch.n,
            bounds: patch.bounds,
            cells: vec![UNKNOWN; cells],
            explorer: patch.explorer.as_ref().map(|e| ExplorerLayers {
                seen: vec![0; cells],
                frontiers: e.frontiers.clone(),
                estimates: e.estimates.clone(),
            }),
            patch: false,
            tiles: Vec::new(),
        }
    }
}

/// The cell `(i, j)` of an `n` × `n` grid over `bounds` whose square holds `p` (clamped).
fn cell_of_point(n: usize, [x0, x1, y0, y1]: [f64; 4], p: [f64; 2]) -> (usize, usize) {
    let n = n.max(1);
    let at = |v: f64, lo: f64, hi: f64| {
        let k = ((v - lo) / (hi - lo) * n as f64).floor();
        if k.is_finite() {
            (k.max(0.0) as usize).min(n - 1)
        } else {
            0
        }
    };
    (at(p[0], x0, x1), at(p[1], y0, y1))
}

/// An explorer's belief beside its occupancy grid: what the dashboard and the recordings
/// draw of it (see `Mission::explorer_snapshot` for any robot's, on demand).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExplorerLayers {
    /// `seen[i * n + j]` (the grid's cells): 1 where the camera has seen that cell's floor
    /// well enough that a lying victim there would have been detected, else 0.
    pub seen: Vec<u8>,
    /// Centres of the frontier cells (seen floor next to unseen floor), m.
    pub frontiers: Vec<[f64; 2]>,
    /// The fused victim estimates.
    pub estimates: Vec<EstimateFrame>,
}

/// One fused victim estimate of an explorer, as recorded.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EstimateFrame {
    /// Estimated position, m.
    pub position: [f64; 2],
    /// Largest standard deviation of the position, m.
    pub sigma_m: f64,
    /// Sightings fused into it.
    pub sightings: u32,
    /// Believed: seen at least `explorer.min_sightings` times.
    pub confirmed: bool,
    /// Visited by the controller.
    pub visited: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn builtin() -> OccupancyGrid {
        OccupancyGrid::for_arena(&Arena::builtin())
    }

    #[test]
    fn builtin_grid_shape() {
        let g = builtin();
        assert_eq!(g.n(), 20);
        assert_eq!(g.bounds(), [0.1, 4.0, 0.0, 3.9]);
        assert!(g.cells().iter().all(|&c| c == -1.0));
        assert_eq!(g.cells().len(), 400);
    }

    #[test]
    fn other_arena_grid_covers_floor() {
        let a = Arena {
            center: [0.0, 0.0],
            size: [3.0, 2.0],
            wall_height: 0.6,
            wall_thickness: 0.01,
        };
        let g = OccupancyGrid::for_arena(&a);
        // ⌈3.0 / 0.195⌉ = 16 cells of 0.195 m from (−1.5, −1.0)
        assert_eq!(g.n(), 16);
        let b = g.bounds();
        assert_eq!(b[0], -1.5);
        assert!((b[1] - (-1.5 + 16.0 * 0.195)).abs() < 1e-12);
        assert!(g.contains([1.5, 1.0]));
    }

    #[test]
    fn index_formula_and_clamp() {
        let g = builtin();
        // i = ⌊(1.0 − 0.1)/3.9 · 20⌋ = ⌊4.615⌋ = 4; j = ⌊2.0/3.9 · 20⌋ = ⌊10.26⌋ = 10
        assert_eq!(g.index([1.0, 2.0]), (4, 10));
        assert_eq!(g.index([0.0, -0.03]), (0, 0));
        assert_eq!(g.index([4.03, 3.97]), (19, 19));
        assert_eq!(g.index([f64::NAN, 1.0]), (0, 5));
    }

    #[test]
    fn ray_frees_passed_cells_and_marks_end() {
        let mut g = builtin();
        // origin (1.0, 1.0) is in cell i = ⌊0.9/3.9·20⌋ = 4 (x ∈ [0.88, 1.075)),
        // j = ⌊1/3.9·20⌋ = 5. Ray along +x, d = 0.3: samples at 0, 0.05 in cell 4 (x 1.0,
        // 1.05), at 0.10, 0.15, 0.20, 0.25 in cell 5 (x 1.10 … 1.25; [1.075, 1.27)).
        g.integrate_ray([1.0, 1.0], 0.0, 0.3);
        assert!((g.get(4, 5) - (0.5 - 0.05 - 0.05)).abs() < 1e-6);
        // cell 6 ([1.27, 1.465)) holds the end point x = 1.3 → 1.0
        assert_eq!(g.get(6, 5), 1.0);
        assert!((g.get(5, 5) - (0.5 - 4.0 * 0.05)).abs() < 1e-6);
        // a second ray lowers a known cell without the prior
        g.integrate_ray([1.0, 1.0], 0.0, 0.05);
        // samples: only t = 0 (strictly below 0.05); end at x 1.05, same cell 4 → 1.0
        assert_eq!(g.get(4, 5), 1.0);
    }

    #[test]
    fn ray_without_hit_marks_nothing_occupied() {
        let mut g = builtin();
        g.integrate_ray([2.0, 2.0], 1.0, f64::INFINITY);
        assert!(g.cells().iter().all(|&c| c <= 0.5));
        assert!(g.cells().iter().any(|&c| c >= 0.0));
        let mut h = builtin();
        h.integrate_ray([2.0, 2.0], 1.0, 0.4);
        assert_eq!(g, h, "d = 0.4 is 'nothing seen'");
        // free lowering saturates at 0
        for _ in 0..100 {
            g.integrate_ray([2.0, 2.0], 0.0, f64::INFINITY);
        }
        assert_eq!(g.value([2.0, 2.0]), 0.0);
    }

    #[test]
    fn path_check_blocks_on_occupied_or_outside() {
        let mut g = builtin();
        assert_eq!(g.path_check([1.0, 1.0], [3.0, 1.0]), None);
        // occupy cell (6, 5): x ∈ [1.27, 1.465)
        g.set(6, 5, 0.61);
        let p = g.path_check([1.0, 1.0], [3.0, 1.0]).unwrap();
        // samples at 1.1, 1.15, 1.2, 1.25, 1.3 → blocks at 1.3
        assert!((p[0] - 1.3).abs() < 1e-9 && (p[1] - 1.0).abs() < 1e-12);
        // 0.6 exactly does not block
        g.set(6, 5, 0.6);
        assert_eq!(g.path_check([1.0, 1.0], [3.0, 1.0]), None);
        // target within 0.25 m: only samples up to 0.25 are checked
        g.set(6, 5, 1.0);
        assert_eq!(g.path_check([1.0, 1.0], [1.25, 1.0]), None);
        // indices are clamped: from (0.2, 2) westwards the samples off the grid read the
        // border cell i = 0, which is unknown (−1): nothing blocks
        assert_eq!(g.path_check([0.2, 2.0], [-1.0, 2.0]), None);
        // … and an occupied border cell blocks at the first sample that clamps to it
        let (_, j) = g.index([0.0, 2.0]);
        g.set(0, j, 1.0);
        let p = g.path_check([0.4, 2.0], [-1.0, 2.0]).unwrap();
        // samples x = 0.3, 0.25, 0.2, 0.15: i = ⌊(x − 0.1)/0.195⌋ = 1, 0 at x < 0.295
        assert!((p[0] - 0.25).abs() < 1e-9, "{p:?}");
    }

    #[test]
    fn detour_candidates_left_and_right() {
        let (l, r) = OccupancyGrid::detour_candidates([1.0, 1.0], [1.0, 0.0]);
        assert_eq!(l, [1.0, 1.3]);
        assert_eq!(r, [1.0, 0.7]);
        let (l, r) = OccupancyGrid::detour_candidates([0.0, 0.0], [0.0, 1.0]);
        assert!((l[0] + 0.3).abs() < 1e-12 && (r[0] - 0.3).abs() < 1e-12);
    }

    #[test]
    fn clearance_uses_three_by_three() {
        let mut g = builtin();
        let p = [2.0, 2.0];
        let (i, j) = g.index(p);
        assert!(g.is_clear(p));
        g.set(i + 1, j + 1, 0.9);
        assert!(!g.is_clear(p));
        g.set(i + 1, j + 1, 0.2);
        g.set(i + 2, j, 0.9);
        assert!(g.is_clear(p));
        // off the grid clamps to a border cell, whose off-grid neighbours count as occupied
        assert!(
            !g.is_clear([5.0, 2.0]),
            "clamped to the border: never clear"
        );
        assert!(!g.is_clear([3.99, 0.01]), "border cell");
        assert!(!g.is_clear([0.11, 2.0]), "border column i = 0");
        // one cell in from the corner the whole 3 × 3 is on the grid
        assert!(g.is_clear([0.11 + 0.195, 0.01 + 0.195]));
    }

    #[test]
    fn four_readings_update_along_the_sensor_axes() {
        // robot at (1.0, 1.0), heading 0; front raw 77 → d = 0.4·(1 − 77/154) = 0.2 m:
        // samples 0, 0.05, 0.10, 0.15 along +x, end cell at x = 1.2 set to 1.0. Left raw 0
        // → d = 0.4: samples 0 … 0.35 along +y, no end cell. Back and right: raw 154 →
        // d = 0: no sample, end cell at the robot's own position set to 1.0.
        let mut g = builtin();
        g.integrate_readings([1.0, 1.0], 0.0, &[77.0, 0.0, 154.0, 154.0]);
        assert_eq!(g.value([1.2, 1.0]), 1.0, "front hit");
        // cell (4, 5) holds x 1.0 and 1.05 (two front samples) and y 1.0, 1.05, 1.1,
        // 1.15 of the left ray would lower j = 5 … but the d = 0 readings set it to 1.0
        assert_eq!(
            g.value([1.0, 1.0]),
            1.0,
            "a zero-distance reading marks the robot's cell"
        );
        // left: y samples 1.0 … 1.35; j = ⌊y/0.195⌋: 5 (y < 1.17), 6 (1.17 ≤ y < 1.365)
        // cell (4, 6) gets samples y = 1.2, 1.25, 1.3, 1.35: 0.5 − 4·0.05 = 0.3
        assert!((g.get(4, 6) - 0.3).abs() < 1e-6, "{}", g.get(4, 6));
        assert_eq!(g.get(4, 7), -1.0, "nothing beyond 0.4 m");
        // cells behind and to the right were not sampled
        assert_eq!(g.value([0.8, 1.0]), -1.0);
        assert_eq!(g.value([1.0, 0.7]), -1.0);
    }
}
