//! The explorer's map: a log-odds occupancy grid (Moravec & Elfes 1985; Thrun, Burgard &
//! Fox 2005, ch. 9) over a square of `cell_m` cells covering the floor, fed by the four IR
//! cones and by the camera's floor ranges, with the obstacles inflated for planning, and a
//! second layer of floor the camera has *seen* — floor where a lying victim would have
//! been detected.
//!
//! Cells are indexed `i * n + j`, `i` along x and `j` along y, as [`GridFrame`] is. Cells
//! off the floor are occupied for good (the robot knows its arena, as the SLAM robot's
//! grid does). All buffers are allocated once, in [`ExplorerMap::new`].

use crate::camera::{FRONT_HFOV, FrontView, VIEW_COLUMNS};
use crate::ir;
use crate::mapping::GridFrame;

/// Log-odds added by a hit.
pub const L_OCC: f32 = 0.85;
/// Log-odds added by a pass (free along a beam).
pub const L_FREE: f32 = -0.4;
/// Clamp of the log-odds, so the map can change its mind.
pub const L_MIN: f32 = -2.0;
/// Clamp of the log-odds from above.
pub const L_MAX: f32 = 3.5;
/// A cell is occupied above this log-odds (one hit, not yet cleared).
pub const L_OCCUPIED: f32 = 0.5;
/// IR raw value above which a cone has hit something (the reactive check's threshold).
pub const IR_HIT_RAW: f64 = 1.0;

/// Samples of a beam gathered before their cells are updated (a beam of the default
/// 2 m range has 58).
const BEAM_CHUNK: usize = 128;

/// The explorer's occupancy grid, inflation and seen layer.
#[derive(Debug, Clone)]
pub struct ExplorerMap {
    /// Cells per side.
    pub(super) n: usize,
    /// Side of a cell, m.
    pub(super) cell: f64,
    /// Its inverse, 1/m.
    inv_cell: f64,
    /// Corner (x_min, y_min) of cell (0, 0).
    origin: [f64; 2],
    /// Log-odds of occupancy per cell (0: no evidence).
    logodds: Vec<f32>,
    /// Occupied now (log-odds above [`L_OCCUPIED`], or off the floor).
    pub(super) occupied: Vec<bool>,
    /// Off the floor.
    outside: Vec<bool>,
    /// Occupied cells within the inflation radius: > 0 is too close to drive through.
    blocked: Vec<u16>,
    /// Cell offsets within the inflation radius.
    stencil: Vec<(i32, i32)>,
    /// The camera has seen the floor of this cell.
    pub(super) seen: Vec<bool>,
    /// A beam's pass cannot change this cell: off the floor, or seen and at the free
    /// clamp [`L_MIN`] (a free update leaves it there, a seen mark is one already). Kept
    /// with every change of the log-odds and the seen layer; a beam's first pass leaves
    /// these cells out (95 % of a look's cells, most of the floor having been seen
    /// before).
    inert: Vec<bool>,
    /// Frontier cells given up (looked at from nearby and still not seen).
    pub(super) dead: Vec<bool>,
    /// [`ExplorerMap::is_frontier`] of every cell as bits (cell `c` is bit `c % 64` of
    /// word `c / 64`), kept with every change of the seen layer, the occupancy and the
    /// given-up cells (a cell's test reads only itself and its four neighbours): a plan
    /// reads the frontier without testing the whole map.
    frontier: Vec<u64>,
    /// Occupancy changed since [`ExplorerMap::take_changed`].
    changed: bool,
    /// Counts occupancy changes (so inflation's too): a wavefront over the same version
    /// from the same cell is the same.
    version: u64,
    /// A beam's cells in order, each once, with the distance of its first sample along
    /// the beam (a reused buffer: [`ExplorerMap::beam_seen`] fills it in chunks).
    beam_cells: Vec<(u32, f64)>,
    /// The distances of a beam's samples, 0, 0.7 cell, ... as the sum of steps, one
    /// after the other, gives them (the same for every beam), out to twice the grid's
    /// side.
    beam_ts: Vec<f64>,
}

impl ExplorerMap {
    /// A map of `cell` m cells over `floor` = `[x_min, x_max, y_min, y_max]`, obstacles
    /// inflated by `inflation` m.
    pub fn new(floor: [f64; 4], cell: f64, inflation: f64) -> Self {
        let side = (floor[1] - floor[0]).max(floor[3] - floor[2]);
        let n = (side / cell).ceil().max(1.0) as usize;
        let r = inflation / cell + 0.5;
        let k = r.ceil() as i32;
        let stencil: Vec<(i32, i32)> = (-k..=k)
            .flat_map(|dx| (-k..=k).map(move |dy| (dx, dy)))
            .filter(|&(dx, dy)| f64::from(dx * dx + dy * dy) <= r * r)
            .collect();
        let mut m = Self {
            n,
            cell,
            inv_cell: 1.0 / cell,
            origin: [floor[0], floor[2]],
            logodds: vec![0.0; n * n],
            occupied: vec![false; n * n],
            outside: vec![false; n * n],
            blocked: vec![0; n * n],
            stencil,
            seen: vec![false; n * n],
            inert: vec![false; n * n],
            dead: vec![false; n * n],
            // Nothing is seen yet, so no cell is a frontier.
            frontier: vec![0; (n * n).div_ceil(64)],
            changed: false,
            version: 0,
            // A chunk of samples; a longer beam is done in several.
            beam_cells: vec![(0, 0.0); BEAM_CHUNK],
            beam_ts: Vec::new(),
        };
        let (step, limit) = (cell * 0.7, 2.0 * n as f64 * cell);
        let mut t = 0.0;
        while t < limit {
            m.beam_ts.push(t);
            t += step;
        }
        for c in 0..n * n {
            let p = m.centre(c);
            if p[0] > floor[1] || p[1] > floor[3] {
                m.outside[c] = true;
                m.set_occupied(c, true);
            }
        }
        // The floor's edge: the walls stand there.
        for c in 0..n * n {
            let (i, j) = (c / n, c % n);
            let p = m.centre(c);
            let edge = i == 0 || j == 0 || p[0] + cell > floor[1] || p[1] + cell > floor[3];
            if edge && !m.outside[c] {
                m.outside[c] = true;
                m.set_occupied(c, true);
            }
        }
        for c in 0..n * n {
            m.refresh_inert(c);
        }
        m.changed = false;
        m
    }

    /// Recompute [`ExplorerMap::inert`] of cell `c` after a change of it.
    #[inline]
    fn refresh_inert(&mut self, c: usize) {
        self.inert[c] = self.outside[c] || (self.seen[c] && self.logodds[c] == L_MIN);
    }

    /// Mark cell `c`'s floor seen.
    #[inline]
    pub(super) fn mark_seen(&mut self, c: usize) {
        if !self.seen[c] {
            self.seen[c] = true;
            self.refresh_frontier_around(c);
        }
        self.refresh_inert(c);
    }

    /// Recompute the frontier bit of cell `c`.
    #[inline]
    fn refresh_frontier(&mut self, c: usize) {
        let (w, b) = (c / 64, c % 64);
        if self.frontier_test(c) {
            self.frontier[w] |= 1 << b;
        } else {
            self.frontier[w] &= !(1 << b);
        }
    }

    /// Recompute the frontier bits of cell `c` and its four neighbours, after a change of
    /// `c`'s seen or occupied state (the only cells whose test reads them).
    fn refresh_frontier_around(&mut self, c: usize) {
        let n = self.n;
        let (i, j) = (c / n, c % n);
        self.refresh_frontier(c);
        if i > 0 {
            self.refresh_frontier(c - n);
        }
        if i + 1 < n {
            self.refresh_frontier(c + n);
        }
        if j > 0 {
            self.refresh_frontier(c - 1);
        }
        if j + 1 < n {
            self.refresh_frontier(c + 1);
        }
    }

    /// Cells per side.
    pub fn size(&self) -> usize {
        self.n
    }

    /// The cell under `p`, if on the grid.
    #[inline]
    pub fn cell_of(&self, p: [f64; 2]) -> Option<usize> {
        let x = (p[0] - self.origin[0]) * self.inv_cell;
        let y = (p[1] - self.origin[1]) * self.inv_cell;
        // Truncation is the floor for the non-negative values that pass.
        (x >= 0.0 && y >= 0.0 && (x as usize) < self.n && (y as usize) < self.n)
            .then(|| x as usize * self.n + y as usize)
    }

    /// Centre of cell `c`, m.
    pub fn centre(&self, c: usize) -> [f64; 2] {
        let (i, j) = (c / self.n, c % self.n);
        [
            self.origin[0] + (i as f64 + 0.5) * self.cell,
            self.origin[1] + (j as f64 + 0.5) * self.cell,
        ]
    }

    /// Is cell `c` occupied?
    pub fn is_occupied(&self, c: usize) -> bool {
        self.occupied[c]
    }

    /// Is cell `c` on the floor (not off it, nor its edge)?
    pub fn is_on_floor(&self, c: usize) -> bool {
        !self.outside[c]
    }

    /// Occupied per cell.
    pub fn occupied_cells(&self) -> &[bool] {
        &self.occupied
    }

    /// Occupied cells within the inflation radius, per cell (> 0: too close).
    pub fn blocked_cells(&self) -> &[u16] {
        &self.blocked
    }

    /// Is cell `c` within the inflation radius of an occupied cell?
    pub fn is_blocked(&self, c: usize) -> bool {
        self.blocked[c] > 0
    }

    /// Has the camera seen the floor of cell `c`?
    pub fn is_seen(&self, c: usize) -> bool {
        self.seen[c]
    }

    /// The occupancy's identity: this map's buffer and its count of changes (a wavefront
    /// over the same identity is the same).
    pub fn occupancy_version(&self) -> (usize, u64) {
        (self.occupied.as_ptr() as usize, self.version)
    }

    /// Did the occupancy change since the last call?
    pub fn take_changed(&mut self) -> bool {
        std::mem::take(&mut self.changed)
    }

    fn set_occupied(&mut self, c: usize, occ: bool) {
        if self.occupied[c] == occ {
            return;
        }
        self.occupied[c] = occ;
        self.changed = true;
        self.version += 1;
        self.refresh_frontier_around(c);
        let n = self.n as i32;
        let (i, j) = ((c / self.n) as i32, (c % self.n) as i32);
        for &(dx, dy) in &self.stencil {
            let (a, b) = (i + dx, j + dy);
            if a >= 0 && b >= 0 && a < n && b < n {
                let k = (a * n + b) as usize;
                if occ {
                    self.blocked[k] += 1;
                } else {
                    self.blocked[k] -= 1;
                }
            }
        }
    }

    /// Add `delta` to cell `c`'s log-odds (off-floor cells stay occupied).
    fn update(&mut self, c: usize, delta: f32) {
        if self.outside[c] {
            return;
        }
        let l = (self.logodds[c] + delta).clamp(L_MIN, L_MAX);
        self.logodds[c] = l;
        self.refresh_inert(c);
        self.set_occupied(c, l > L_OCCUPIED);
    }

    /// A beam from `o` along unit `d`: free up to `free_to` m, a hit at `hit` m if any.
    pub fn beam(&mut self, o: [f64; 2], d: [f64; 2], free_to: f64, hit: Option<f64>) {
        self.beam_seen(o, d, free_to, hit, (0.0, 0.0));
    }

    /// [`ExplorerMap::beam`], also marking the floor cells between `seen.0` and `seen.1` m
    /// along it as seen (one pass: each cell once).
    fn beam_seen(
        &mut self,
        o: [f64; 2],
        d: [f64; 2],
        free_to: f64,
        hit: Option<f64>,
        seen: (f64, f64),
    ) {
        let hit_cell = hit.and_then(|h| self.cell_of([o[0] + h * d[0], o[1] + h * d[1]]));
        let step = self.cell * 0.7;
        let end = free_to.max(seen.1);
        // The samples at `beam_ts` (those below `end`), in chunks of two passes: first
        // the cells the samples fall in, each once (without a branch on whether a sample
        // entered a new cell, which no predictor guesses), then each cell's update in
        // order, at its first sample's distance.
        let mut cells = std::mem::take(&mut self.beam_cells);
        let (n, ox, oy, inv) = (self.n, self.origin[0], self.origin[1], self.inv_cell);
        let n_f = n as f64;
        let ts = &self.beam_ts;
        // The samples below `end`: the table's first at or past it (each t is within a
        // rounding of k steps, so k = end / step is a step or so off at most).
        let mut m = if end > 0.0 {
            ((end / step) as usize).min(ts.len())
        } else {
            0
        };
        while m < ts.len() && ts[m] < end {
            m += 1;
        }
        while m > 0 && ts[m - 1] >= end {
            m -= 1;
        }
        // `cell_of` of the sample at `t`, spelled out (x < n: its floor is below n).
        let at = |t: f64| {
            let x = (o[0] + t * d[0] - ox) * inv;
            let y = (o[1] + t * d[1] - oy) * inv;
            (x, y, x >= 0.0 && y >= 0.0 && x < n_f && y < n_f)
        };
        // Each coordinate of the samples is monotonic in `t` (so is every rounded step of
        // it), so the samples on the grid are one run of them: from the first, when it is
        // on the grid (the origin is), to the first one off it after that.
        let on = if m > 0 && at(0.0).2 {
            // From where the beam's line leaves the grid's square, walked to the first
            // sample off it.
            let side = n_f * self.cell;
            let exit = |p: f64, lo: f64, d: f64| {
                if d > 0.0 {
                    (lo + side - p) / d
                } else if d < 0.0 {
                    (lo - p) / d
                } else {
                    f64::INFINITY
                }
            };
            let t_exit = exit(o[0], ox, d[0]).min(exit(o[1], oy, d[1]));
            let mut k = if t_exit > 0.0 {
                ((t_exit / step) as usize).clamp(1, m)
            } else {
                1
            };
            while k < m && at(ts[k]).2 {
                k += 1;
            }
            while k > 1 && !at(ts[k - 1]).2 {
                k -= 1;
            }
            k
        } else {
            0
        };
        let mut last = usize::MAX;
        let mut from = 0;
        while from < on {
            let to = (from + BEAM_CHUNK).min(on);
            let mut k = 0;
            let inert = &self.inert;
            for &t in &self.beam_ts[from..to] {
                let (x, y, _) = at(t);
                let c = x as u32 as usize * n + y as u32 as usize;
                cells[k] = (c as u32, t);
                // Each cell once, at its first sample; an inert one not at all (its pass
                // would change nothing, and only its own pass could make it otherwise:
                // the hit comes after the beam).
                k += usize::from((c != last) & !inert[c]);
                last = c;
            }
            for &(c, tc) in &cells[..k] {
                self.beam_cell(c as usize, tc, free_to, hit_cell, seen);
            }
            from = to;
        }
        if on == 0 && m > 0 {
            // Off the grid at the start (a beam from outside it): a sample at a time.
            for k in 0..m {
                let t = self.beam_ts[k];
                if let Some(c) = self.cell_of([o[0] + t * d[0], o[1] + t * d[1]])
                    && c != last
                {
                    last = c;
                    self.beam_cell(c, t, free_to, hit_cell, seen);
                }
            }
        }
        self.beam_cells = cells;
        if m == self.beam_ts.len() {
            // A beam longer than the table: on with the sum, a sample at a time.
            let mut t = self.beam_ts[m - 1] + step;
            while t < end {
                if let Some(c) = self.cell_of([o[0] + t * d[0], o[1] + t * d[1]])
                    && c != last
                {
                    last = c;
                    self.beam_cell(c, t, free_to, hit_cell, seen);
                }
                t += step;
            }
        }
        if let Some(c) = hit_cell {
            self.update(c, L_OCC);
        }
    }

    /// A beam's cell `c`, first sampled `t` m along it: freed before `free_to` unless it
    /// is the hit's, seen between `seen.0` and `seen.1` if on the floor.
    #[inline]
    fn beam_cell(
        &mut self,
        c: usize,
        t: f64,
        free_to: f64,
        hit_cell: Option<usize>,
        seen: (f64, f64),
    ) {
        if t < free_to && Some(c) != hit_cell {
            self.update(c, L_FREE);
        }
        if t >= seen.0 && t < seen.1 && !self.outside[c] {
            self.mark_seen(c);
        }
    }

    /// The four IR cones of one step, placed at the believed pose: a cone whose raw value
    /// is above [`IR_HIT_RAW`] hit something at D·0.4 along its axis (D the table's
    /// inverse, 0.4 the rocks' reflectance: the nearest the obstacle can be), free before
    /// it; a cone without a hit clears its axis to what it could have seen of a rock.
    pub fn integrate_ir(&mut self, position: [f64; 2], heading: f64, raw: &[f64; 4]) {
        let (sh, ch) = heading.sin_cos();
        let axes = [[ch, sh], [-sh, ch], [-ch, -sh], [sh, -ch]];
        for (k, m) in ir::MOUNTS.iter().enumerate() {
            let o = [
                position[0] + ch * m.position[0] - sh * m.position[1],
                position[1] + sh * m.position[0] + ch * m.position[1],
            ];
            if raw[k] > IR_HIT_RAW {
                let d = crate::ugv::planner::distance_from_table(raw[k]) * ir::ROCK_REFLECTANCE;
                self.beam(o, axes[k], d, Some(d));
            } else {
                let reach = ir::MAX_RANGE * ir::ROCK_REFLECTANCE - self.cell;
                self.beam(o, axes[k], reach, None);
            }
        }
    }

    /// One look of the camera from a lens at `lens` with the robot's `heading`: each
    /// column's floor range (m from the lens, `max_range` when the floor goes on) frees
    /// the floor before it and marks a hit where it ends; floor between `seen_min` and
    /// `seen_range` before the floor ends, and more than `margin` inside the field of
    /// view, is seen. `trig`: the columns' `[cos, sin]` of heading plus bearing computed at
    /// heading `trig.0` (the camera's, [`FrontView::column_dirs`]), used when that is
    /// `heading` to the bit — the same numbers without the trigonometry.
    #[allow(clippy::too_many_arguments)]
    pub fn integrate_view(
        &mut self,
        lens: [f64; 2],
        heading: f64,
        ranges: &[f64; VIEW_COLUMNS],
        max_range: f64,
        seen_min: f64,
        seen_range: f64,
        margin: f64,
        trig: Option<(f64, &[[f64; 2]; VIEW_COLUMNS])>,
    ) {
        let trig = trig.and_then(|(h, t)| (h.to_bits() == heading.to_bits()).then_some(t));
        let spacing = FRONT_HFOV / (VIEW_COLUMNS - 1) as f64;
        for (k, &r) in ranges.iter().enumerate() {
            let b = FrontView::column_bearing(k);
            let d = match trig {
                Some(t) => t[k],
                None => {
                    let (s, c) = (heading + b).sin_cos();
                    [c, s]
                }
            };
            let hit = (r < max_range - 1e-9).then_some(r + 0.5 * self.cell);
            let in_view = b.abs() <= FRONT_HFOV / 2.0 - margin;
            let end = r.min(seen_range);
            // Columns are close enough that one sample per cell along each leaves no
            // unseen cells between them while half their spacing is under half a cell.
            let narrow = 0.5 * end * spacing < 0.5 * self.cell;
            let seen = if in_view && narrow {
                (seen_min, end)
            } else {
                (0.0, 0.0)
            };
            self.beam_seen(lens, d, r.min(max_range), hit, seen);
            if !in_view || narrow {
                continue;
            }
            let mut t = seen_min;
            while t < end {
                let p = [lens[0] + t * d[0], lens[1] + t * d[1]];
                // Half a column's spacing to each side, so neighbouring columns leave no
                // unseen cells between them.
                let w = 0.5 * t * spacing;
                for off in [-w, 0.0, w] {
                    if off != 0.0 && w < 0.5 * self.cell {
                        continue;
                    }
                    if let Some(c) = self.cell_of([p[0] - off * d[1], p[1] + off * d[0]])
                        && !self.outside[c]
                    {
                        self.mark_seen(c);
                    }
                }
                t += 0.7 * self.cell;
            }
        }
    }

    /// Is cell `c` a frontier: seen, free, not given up, with a 4-neighbour on the floor
    /// that is neither seen nor occupied (Yamauchi 1997, on the seen layer)? Read from
    /// the kept bits.
    #[inline]
    pub fn is_frontier(&self, c: usize) -> bool {
        self.frontier[c / 64] & (1 << (c % 64)) != 0
    }

    /// [`ExplorerMap::is_frontier`] computed from the layers.
    fn frontier_test(&self, c: usize) -> bool {
        if !self.seen[c] || self.occupied[c] || self.dead[c] {
            return false;
        }
        let n = self.n;
        let (i, j) = (c / n, c % n);
        let unseen = |k: usize| !self.seen[k] && !self.occupied[k];
        (i > 0 && unseen(c - n))
            || (i + 1 < n && unseen(c + n))
            || (j > 0 && unseen(c - 1))
            || (j + 1 < n && unseen(c + 1))
    }

    /// The frontier cells in cell order, into `out` (cleared first): the set bits, word by
    /// word, so the cost follows the map's size / 64 and the frontier's length.
    pub fn frontier_cells(&self, out: &mut Vec<u32>) {
        out.clear();
        for (w, &bits) in self.frontier.iter().enumerate() {
            let mut bits = bits;
            while bits != 0 {
                let b = bits.trailing_zeros() as usize;
                out.push((w * 64 + b) as u32);
                bits &= bits - 1;
            }
        }
    }

    /// The frontier cells within `radius` m of `p`, row by row.
    fn frontier_cells_near(&self, p: [f64; 2], radius: f64) -> impl Iterator<Item = usize> + '_ {
        let n = self.n as i64;
        let k = (radius / self.cell).ceil() as i64;
        let window = self.cell_of(p).map(|c0| {
            let (i0, j0) = ((c0 / self.n) as i64, (c0 % self.n) as i64);
            (
                (i0 - k).max(0)..=(i0 + k).min(n - 1),
                (j0 - k).max(0)..=(j0 + k).min(n - 1),
            )
        });
        window
            .into_iter()
            .flat_map(move |(rows, cols)| {
                rows.flat_map(move |i| cols.clone().map(move |j| (i * n + j) as usize))
            })
            // The cheap test first (both are pure: the same answer).
            .filter(move |&c| {
                self.is_frontier(c) && {
                    let q = self.centre(c);
                    (q[0] - p[0]).hypot(q[1] - p[1]) <= radius
                }
            })
    }

    /// Is any frontier cell within `radius` m of `p`?
    pub fn frontier_near(&self, p: [f64; 2], radius: f64) -> bool {
        self.frontier_cells_near(p, radius).next().is_some()
    }

    /// Give up the frontier cells within `radius` m of `p` (giving one up changes no other
    /// cell's test, so each search finds the next).
    pub fn kill_frontier_near(&mut self, p: [f64; 2], radius: f64) {
        loop {
            let Some(c) = self.frontier_cells_near(p, radius).next() else {
                return;
            };
            self.dead[c] = true;
            self.refresh_frontier(c);
        }
    }

    /// The grid as a frame: −1 no evidence, else the occupancy probability 0 … 1.
    pub fn to_frame(&self) -> GridFrame {
        let side = self.n as f64 * self.cell;
        GridFrame {
            n: self.n,
            bounds: [
                self.origin[0],
                self.origin[0] + side,
                self.origin[1],
                self.origin[1] + side,
            ],
            cells: {
                // Runs of cells share a log-odds (most of the free floor sits at the
                // clamp): the last one's probability is reused.
                let mut memo = (f32::NAN, 0.0);
                (0..self.n * self.n)
                    .map(|c| {
                        let l = self.logodds[c];
                        if self.outside[c] {
                            1.0
                        } else if l == 0.0 {
                            -1.0
                        } else if l.to_bits() == memo.0.to_bits() {
                            memo.1
                        } else {
                            let p = 1.0 / (1.0 + (-l).exp());
                            memo = (l, p);
                            p
                        }
                    })
                    .collect()
            },
            explorer: None,
            patch: false,
            tiles: Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map() -> ExplorerMap {
        ExplorerMap::new([0.0, 2.0, 0.0, 2.0], 0.05, 0.08)
    }

    #[test]
    fn a_beam_frees_its_cells_and_marks_its_hit_with_inflation() {
        let mut m = map();
        m.beam([0.5, 1.025], [1.0, 0.0], 0.5, Some(0.5));
        let hit = m.cell_of([1.0, 1.025]).unwrap();
        assert!(m.is_occupied(hit));
        assert!((m.logodds[hit] - L_OCC).abs() < 1e-6);
        let free = m.cell_of([0.75, 1.025]).unwrap();
        assert!(!m.is_occupied(free) && (m.logodds[free] - L_FREE).abs() < 1e-6);
        // inflation 0.08 m + half a cell = 2.1 cells: the cell two over is blocked, three not
        assert!(m.is_blocked(m.cell_of([1.0, 1.125]).unwrap()));
        assert!(!m.is_blocked(m.cell_of([1.0, 1.175]).unwrap()));
        // three passes clear one hit: 0.85 − 0.4 = 0.45 ≤ 0.5 after one
        m.beam([0.5, 1.025], [1.0, 0.0], 0.6, None);
        assert!(!m.is_occupied(hit) && !m.is_blocked(m.cell_of([1.0, 1.125]).unwrap()));
    }

    #[test]
    fn the_floor_edge_is_occupied() {
        let m = map();
        assert!(m.is_occupied(m.cell_of([0.01, 1.0]).unwrap()));
        assert!(m.is_occupied(m.cell_of([1.99, 1.0]).unwrap()));
        assert!(!m.is_occupied(m.cell_of([1.0, 1.0]).unwrap()));
    }

    #[test]
    fn seen_layer_of_one_camera_pose() {
        // A lens at (0.2, 1.0) facing +x, the floor ending 1.0 m ahead in every column
        // (a wall across x = 1.2): seen from 0.2 m to 1.0 m within ±(0.4974 − 0.1) rad.
        let mut m = map();
        let ranges = [1.0; VIEW_COLUMNS];
        m.integrate_view([0.2, 1.0], 0.0, &ranges, 2.0, 0.2, 2.0, 0.1, None);
        let seen = |x: f64, y: f64| m.is_seen(m.cell_of([x, y]).unwrap());
        assert!(seen(0.5, 1.0) && seen(1.15, 1.0));
        assert!(!seen(0.3, 1.0), "nearer than 0.2 m from the lens");
        assert!(!seen(1.25, 1.0), "behind the end of the floor");
        // at 0.9 m ahead the seen half-width is 0.9·tan(0.397) = 0.378 m
        assert!(seen(1.1, 1.0 + 0.33) && seen(1.1, 1.0 - 0.33));
        assert!(!seen(1.1, 1.0 + 0.45) && !seen(1.1, 1.0 - 0.45));
        // the wall is mapped where the floor ends
        assert!(m.is_occupied(m.cell_of([1.21, 1.0]).unwrap()));
        // frontiers: the seen wedge's side edges, not its far edge (the wall)
        assert!(m.is_frontier(m.cell_of([1.1, 1.0 + 0.35]).unwrap()));
        assert!(!m.is_frontier(m.cell_of([0.7, 1.0]).unwrap()));
    }

    /// Leaving inert cells out of a beam's pass changes nothing: random looks and IR
    /// beams on one map give, cell for cell, what the same on a map that never leaves a
    /// cell out gives (its inert flags cleared before each), and the flags always say
    /// what they mean.
    #[test]
    fn leaving_inert_cells_out_changes_nothing() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let floor = [0.0, 3.0, 0.0, 2.5];
        let (mut fast, mut slow) = (
            ExplorerMap::new(floor, 0.05, 0.08),
            ExplorerMap::new(floor, 0.05, 0.08),
        );
        let (mut left_out, mut frontiers_met) = (0, 0);
        for round in 0..400 {
            // Short moves about a few places, so the floor is seen again and again.
            let lens = [
                1.5 + (round % 7) as f64 * 0.2 + rng.random_range(-0.05..0.05),
                1.2 + rng.random_range(-0.4..0.4),
            ];
            // Now and then along the grid, so a column runs exactly along an axis.
            let heading = match round % 10 {
                0 => 0.0,
                5 => std::f64::consts::PI,
                _ => rng.random_range(-3.2..3.2),
            };
            slow.inert.fill(false);
            if rng.random_bool(0.8) {
                let ranges: [f64; VIEW_COLUMNS] = std::array::from_fn(|_| {
                    if rng.random_bool(0.2) {
                        rng.random_range(0.1..2.0)
                    } else {
                        2.0
                    }
                });
                left_out += (0..fast.n * fast.n).filter(|&c| fast.inert[c]).count();
                for m in [&mut fast, &mut slow] {
                    m.integrate_view(lens, heading, &ranges, 2.0, 0.2, 2.0, 0.1, None);
                }
            } else {
                let raw: [f64; 4] = std::array::from_fn(|_| rng.random_range(0.0..150.0));
                for m in [&mut fast, &mut slow] {
                    m.integrate_ir(lens, heading, &raw);
                }
            }
            assert_eq!(fast.logodds, slow.logodds, "round {round}");
            assert_eq!(fast.seen, slow.seen, "round {round}");
            assert_eq!(fast.occupied, slow.occupied, "round {round}");
            assert_eq!(fast.blocked, slow.blocked, "round {round}");
            assert_eq!(fast.version, slow.version, "round {round}");
            for c in 0..fast.n * fast.n {
                let inert = fast.outside[c] || (fast.seen[c] && fast.logodds[c] == L_MIN);
                assert_eq!(fast.inert[c], inert, "cell {c} round {round}");
            }
            // Now and then give up the frontier about a random place.
            if round % 13 == 0 {
                let p = [rng.random_range(0.0..3.0), rng.random_range(0.0..2.5)];
                fast.kill_frontier_near(p, 0.3);
            }
            // The kept frontier bits are the test's, cell for cell, and its list their
            // cells in order.
            let mut listed = Vec::new();
            fast.frontier_cells(&mut listed);
            let tested: Vec<u32> = (0..fast.n * fast.n)
                .filter(|&c| fast.frontier_test(c))
                .map(|c| c as u32)
                .collect();
            assert_eq!(listed, tested, "round {round}");
            frontiers_met += tested.len();
        }
        assert!(left_out > 100_000, "only {left_out} inert cells met");
        assert!(
            frontiers_met > 2_000,
            "only {frontiers_met} frontier cells met"
        );
    }
}
