//! Where to go next: one wavefront (Dijkstra with Dial's bucket queue, integer costs) from
//! the robot over the inflated grid gives the path cost to every cell; frontier cells of
//! the seen layer (Yamauchi 1997) are grouped into 8-connected clusters, and the next
//! viewpoint is the cheapest cell of the cluster with the best utility — cells of the
//! cluster (the floor it borders that a look will add) over path cost plus an offset
//! (González-Baños & Latombe 2002's gain-over-cost rule, in its simplest form).
//!
//! All buffers are allocated in [`Wavefront::new`]; a plan allocates nothing.

use super::grid::ExplorerMap;

/// Cost of a straight move, per cell.
const STRAIGHT: u32 = 10;
/// Cost of a diagonal move, per cell (10·√2).
const DIAGONAL: u32 = 14;
/// Cost factor of entering an inflated (blocked, not occupied) cell.
const BLOCKED_FACTOR: u32 = 6;
/// Unreached.
pub const UNREACHED: u32 = u32::MAX;

/// 8-connected moves and their costs.
const MOVES: [(i32, i32, u32); 8] = [
    (1, 0, STRAIGHT),
    (-1, 0, STRAIGHT),
    (0, 1, STRAIGHT),
    (0, -1, STRAIGHT),
    (1, 1, DIAGONAL),
    (1, -1, DIAGONAL),
    (-1, 1, DIAGONAL),
    (-1, -1, DIAGONAL),
];

/// Is cell `c` on the edge ring of an `n`-wide grid?
#[inline]
fn on_edge(c: usize, n: usize) -> bool {
    c < n || c >= n * (n - 1) || c.is_multiple_of(n) || c % n == n - 1
}

/// The chosen frontier.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrontierChoice {
    /// The cheapest reachable cell of the cluster (the goal).
    pub cell: usize,
    /// Cells in the cluster.
    pub size: u32,
    /// Heading from the goal towards the unseen floor it borders, rad.
    pub look: f64,
}

/// A frontier search's clusters (of at least the minimum size) not reached yet.
#[derive(Debug, Clone, Copy)]
struct Left {
    /// How many.
    clusters: usize,
    /// How many of them may be unclaimed.
    free: usize,
    /// The largest capped size among them (0 if none).
    top: u32,
    /// The largest bound on the utility of those that may be unclaimed, and of all, from
    /// their cheapest possible cost (`-∞` if none), with where their lists by bound
    /// (`by_free`, `by_all`) are at.
    free_ub: f64,
    all_ub: f64,
    at_free: usize,
    at_all: usize,
}

impl Left {
    /// No cluster left.
    const NONE: Left = Left {
        clusters: 0,
        free: 0,
        top: 0,
        free_ub: f64::NEG_INFINITY,
        all_ub: f64::NEG_INFINITY,
        at_free: 0,
        at_all: 0,
    };

    /// At cost `d` (per cost `per_cost` m, offset `offset` m) with the best unclaimed and
    /// best claimed candidates so far: can no cluster left change the choice? None is
    /// left; or none unclaimed is left beside an unclaimed best; or none can beat the best
    /// (unclaimed, or claimed when no unclaimed one is left): a later cluster's utility is
    /// at most its capped size over this cost, so at most `top`'s, and a tie at that goes
    /// to the better only below it: strictly.
    fn settled(
        &self,
        cell: f64,
        d: u32,
        per_cost: f64,
        offset: f64,
        best: Option<(f64, FrontierChoice)>,
        any: Option<(f64, FrontierChoice)>,
    ) -> bool {
        if self.clusters == 0 || (best.is_some() && self.free == 0) {
            return true;
        }
        let bound = f64::from(self.top) * cell / (f64::from(d) * per_cost + offset);
        let beaten = |b: Option<(f64, FrontierChoice)>, ub: f64| b.is_some_and(|(u, _)| ub < u);
        beaten(best, bound)
            || beaten(best, self.free_ub)
            || (self.free == 0 && (beaten(any, bound) || beaten(any, self.all_ub)))
    }
}

/// Path costs from the robot to every cell, and the frontier clusters.
#[derive(Debug, Clone)]
pub struct Wavefront {
    /// Path cost per cell (tenths of a cell), [`UNREACHED`] if unreachable.
    pub cost: Vec<u32>,
    parent: Vec<u32>,
    buckets: Vec<Vec<u32>>,
    /// Cluster label per cell (0: none; labels are per plan).
    label: Vec<u32>,
    stack: Vec<u32>,
    /// Cells per cluster label, and whether the search has reached the cluster.
    sizes: Vec<u32>,
    reached: Vec<bool>,
    /// Per cluster label: some cell of it lies outside every teammate's claim (the
    /// cluster's candidate, its cheapest cell, may be unclaimed).
    maybe_free: Vec<bool>,
    /// Per capped size, the clusters of at least the minimum size not reached yet (of
    /// the frontier search under way).
    left_sizes: Vec<u32>,
    /// Per cluster label, the least cost any path from the start can reach it at (the
    /// octile distance to its nearest cell: every move costs at least its straight or
    /// diagonal cost).
    least: Vec<u32>,
    /// The clusters of the search under way by the bound on their utility from `least`,
    /// largest first: those that may be unclaimed, and all.
    by_free: Vec<(f64, u32)>,
    by_all: Vec<(f64, u32)>,
    /// Frontier cells of the last [`Wavefront::best_frontier`] call, in cell order (the
    /// only cells whose `label` is not 0).
    pub frontier_cells: Vec<u32>,
    /// Teammates' exploration goals (teams of several), m, and the radius within which a
    /// frontier counts as theirs.
    pub claims: Vec<[f64; 2]>,
    /// That radius, m.
    pub claim_radius: f64,
    /// The cells a complete search settled, in the order it settled them, while
    /// `complete` names that search: the map's [`ExplorerMap::occupancy_version`] and the
    /// start. `cost` and `parent` then hold its result.
    order: Vec<u32>,
    complete: Option<((usize, u64), usize)>,
    /// The cells whose cost the last search set (each once): the next search resets
    /// only these, so a search's cost follows the cells it reached, not the map's area.
    touched: Vec<u32>,
    /// Cells whose cost a targeted search ([`Wavefront::run_near`]) must settle, and how
    /// many of them are not settled yet (0: an untargeted search).
    target: Vec<bool>,
    target_cells: Vec<u32>,
    targets_left: usize,
}

impl Wavefront {
    /// Buffers for a map of `n` × `n` cells.
    pub fn new(n: usize) -> Self {
        let span = ((DIAGONAL * BLOCKED_FACTOR + 1) as usize).next_power_of_two();
        Self {
            cost: vec![UNREACHED; n * n],
            parent: vec![0; n * n],
            buckets: (0..span).map(|_| Vec::with_capacity(4 * n)).collect(),
            label: vec![0; n * n],
            stack: Vec::with_capacity(n * n),
            sizes: Vec::with_capacity(n * n + 1),
            reached: Vec::with_capacity(n * n + 1),
            maybe_free: Vec::with_capacity(n * n + 1),
            left_sizes: Vec::with_capacity(n * n + 1),
            least: Vec::with_capacity(n * n + 1),
            by_free: Vec::with_capacity(n * n + 1),
            by_all: Vec::with_capacity(n * n + 1),
            frontier_cells: Vec::with_capacity(n * n),
            claims: Vec::with_capacity(8),
            claim_radius: 0.0,
            order: Vec::with_capacity(n * n),
            complete: None,
            touched: Vec::with_capacity(n * n),
            target: vec![false; n * n],
            target_cells: Vec::with_capacity(n * n),
            targets_left: 0,
        }
    }

    /// Dijkstra from cell `start` over `map`: occupied cells are never entered (the start
    /// may be one), inflated cells cost [`BLOCKED_FACTOR`] times as much. Every cell's
    /// cost is final.
    pub fn run(&mut self, map: &ExplorerMap, start: usize) {
        // The same occupancy from the same cell: the same costs and parents (the search
        // reads nothing else), already there.
        if self.complete == Some((map.occupancy_version(), start)) {
            return;
        }
        self.search(map, start, None);
        self.complete = Some((map.occupancy_version(), start));
    }

    /// [`Wavefront::run`] for reading only the costs and paths of the cells within
    /// `radius` m of each of `goals` ([`Wavefront::cheapest_near`]'s cells): the search
    /// stops once every one of them is settled (their costs and parents are then final,
    /// and so are those of the cells on their paths); with no such cell it does not
    /// search at all. Other cells' costs are then not final.
    pub fn run_near(
        &mut self,
        map: &ExplorerMap,
        start: usize,
        goals: impl Iterator<Item = [f64; 2]>,
        radius: f64,
    ) {
        if self.complete == Some((map.occupancy_version(), start)) {
            return;
        }
        self.target.resize(self.cost.len(), false);
        self.target_cells.clear();
        for p in goals {
            near_cells(map, p, radius, |c| {
                if !self.target[c] {
                    self.target[c] = true;
                    self.target_cells.push(c as u32);
                }
            });
        }
        if self.target_cells.is_empty() {
            return;
        }
        // An occupied cell is never entered (nor settled) but at the start: its cost stays
        // unreached whether or not the search goes on, so it is not waited for.
        let occupied = map.occupied_cells();
        self.targets_left = self
            .target_cells
            .iter()
            .filter(|&&c| !occupied[c as usize] || c as usize == start)
            .count();
        let waited = self.targets_left > 0;
        self.search(map, start, None);
        if self.targets_left > 0 || !waited {
            // Some never settled (or none was waited for): the search went on to the end.
            self.complete = Some((map.occupancy_version(), start));
        }
        self.targets_left = 0;
        for &c in &self.target_cells {
            self.target[c as usize] = false;
        }
    }

    /// The search of [`Wavefront::run`]; with `frontier = Some((offset_m, min_cells))`
    /// after [`Wavefront::label_clusters`], it stops as soon as no cluster left can beat the
    /// best utility found (cells are settled in cost order, so the first cell of a cluster
    /// settled is its cheapest) and returns the best: costs are then final only up to
    /// there.
    fn search(
        &mut self,
        map: &ExplorerMap,
        start: usize,
        frontier: Option<(f64, u32, u32)>,
    ) -> Option<FrontierChoice> {
        let n = map.size() as i32;
        let (occupied, blocked) = (map.occupied_cells(), map.blocked_cells());
        self.complete = None;
        self.order.clear();
        for &c in &self.touched {
            self.cost[c as usize] = UNREACHED;
        }
        self.touched.clear();
        for b in &mut self.buckets {
            b.clear();
        }
        // A power of two above the largest move cost: a circular bucket queue.
        let mask = self.buckets.len() as u32 - 1;
        self.cost[start] = 0;
        self.touched.push(start as u32);
        self.parent[start] = start as u32;
        self.buckets[0].push(start as u32);
        let mut pending = 1usize;
        let mut d = 0u32;
        let max_size = frontier.map_or(0, |(_, min, cap)| self.largest_cluster(min, cap));
        // The best cluster no teammate is headed for, and the best of those they are (used
        // only when every cluster is claimed).
        let mut best: Option<(f64, FrontierChoice)> = None;
        let mut any: Option<(f64, FrontierChoice)> = None;
        let per_cost = map.cell / f64::from(STRAIGHT);
        // The clusters of at least the minimum size not reached yet, and those of them
        // that may be unclaimed: once none is left, nothing later can change the choice.
        let mut left = match frontier {
            Some((offset, min, cap)) => self.unreached(map, offset, min, cap),
            None => Left::NONE,
        };
        'search: while pending > 0 {
            if let Some((offset, _, _)) = frontier {
                if let Some((u, _)) = best
                    && f64::from(max_size) * map.cell / (f64::from(d) * per_cost + offset) <= u
                {
                    break;
                }
                // No cluster left that could change what is returned.
                if left.settled(map.cell, d, per_cost, offset, best, any) {
                    break;
                }
            }
            let slot = (d & mask) as usize;
            while let Some(c) = self.buckets[slot].pop() {
                pending -= 1;
                let c = c as usize;
                if self.cost[c] != d {
                    continue; // a stale entry
                }
                match frontier {
                    Some(f) => {
                        self.leave(c, f.1, f.2, &mut left);
                        self.settle_frontier(map, c, d, f, &mut best, &mut any);
                    }
                    None => {
                        self.order.push(c as u32);
                        if self.targets_left > 0 && self.target[c] {
                            self.targets_left -= 1;
                            if self.targets_left == 0 {
                                break 'search;
                            }
                        }
                    }
                }
                // The map's edge ring is occupied for good, so a cell that was entered has
                // all eight neighbours on the grid; only the start can be on the ring.
                if d == 0 && on_edge(c, n as usize) {
                    continue;
                }
                // The eight moves in `MOVES` order, the four straight neighbours' occupancy
                // read once: a diagonal move may not cut the corner past an occupied one.
                let nu = n as usize;
                let (east, west, north, south) = (
                    occupied[c + nu],
                    occupied[c - nu],
                    occupied[c + 1],
                    occupied[c - 1],
                );
                let moves = [
                    (c + nu, STRAIGHT, !east),
                    (c - nu, STRAIGHT, !west),
                    (c + 1, STRAIGHT, !north),
                    (c - 1, STRAIGHT, !south),
                    (c + nu + 1, DIAGONAL, !occupied[c + nu + 1] & !east & !north),
                    (c + nu - 1, DIAGONAL, !occupied[c + nu - 1] & !east & !south),
                    (c - nu + 1, DIAGONAL, !occupied[c - nu + 1] & !west & !north),
                    (c - nu - 1, DIAGONAL, !occupied[c - nu - 1] & !west & !south),
                ];
                for (k, w, free) in moves {
                    if !free {
                        continue;
                    }
                    let w = if blocked[k] > 0 {
                        w * BLOCKED_FACTOR
                    } else {
                        w
                    };
                    let nd = d + w;
                    if nd < self.cost[k] {
                        if self.cost[k] == UNREACHED {
                            self.touched.push(k as u32);
                        }
                        self.cost[k] = nd;
                        self.parent[k] = c as u32;
                        self.buckets[(nd & mask) as usize].push(k as u32);
                        pending += 1;
                    }
                }
            }
            d += 1;
        }
        best.or(any).map(|(_, f)| f)
    }

    /// The size of the largest cluster of at least `min` cells, capped at `cap` (0: none):
    /// the most any cluster can gain.
    fn largest_cluster(&self, min: u32, cap: u32) -> u32 {
        self.sizes
            .iter()
            .copied()
            .filter(|&s| s >= min)
            .max()
            .unwrap_or(0)
            .min(cap)
    }

    /// [`Wavefront::search`] with a frontier, over the order a complete search from the
    /// same start over the same occupancy settled its cells in: the same cells at the
    /// same costs in the same order, so the same choice (its stop tested at each new
    /// cost instead of each cost: the bound only falls as the cost grows, and no cell
    /// lies between).
    fn replay(&mut self, map: &ExplorerMap, frontier: (f64, u32, u32)) -> Option<FrontierChoice> {
        let (offset, min, cap) = frontier;
        let max_size = self.largest_cluster(min, cap);
        let mut best: Option<(f64, FrontierChoice)> = None;
        let mut any: Option<(f64, FrontierChoice)> = None;
        let per_cost = map.cell / f64::from(STRAIGHT);
        let order = std::mem::take(&mut self.order);
        let mut left = self.unreached(map, offset, min, cap);
        let mut last_d = None;
        for &c in &order {
            let c = c as usize;
            let d = self.cost[c];
            if last_d != Some(d) {
                last_d = Some(d);
                if let Some((u, _)) = best
                    && f64::from(max_size) * map.cell / (f64::from(d) * per_cost + offset) <= u
                {
                    break;
                }
                // As in `search`.
                if left.settled(map.cell, d, per_cost, offset, best, any) {
                    break;
                }
            }
            self.leave(c, min, cap, &mut left);
            self.settle_frontier(map, c, d, frontier, &mut best, &mut any);
        }
        self.order = order;
        best.or(any).map(|(_, f)| f)
    }

    /// A settled cell `c` at cost `d` of a search for a frontier: the first of its
    /// cluster settled (its cheapest) is the cluster's candidate.
    fn settle_frontier(
        &mut self,
        map: &ExplorerMap,
        c: usize,
        d: u32,
        (offset, min, cap): (f64, u32, u32),
        best: &mut Option<(f64, FrontierChoice)>,
        any: &mut Option<(f64, FrontierChoice)>,
    ) {
        let l = self.label[c] as usize;
        if l == 0 || self.reached[l] {
            return;
        }
        self.reached[l] = true;
        let size = self.sizes[l];
        let per_cost = map.cell / f64::from(STRAIGHT);
        let gain = f64::from(size.min(cap)) * map.cell;
        let u = gain / (f64::from(d) * per_cost + offset);
        let better = |b: &Option<(f64, FrontierChoice)>| {
            b.is_none_or(|(b, f)| u > b || (u == b && c < f.cell))
        };
        let p = map.centre(c);
        let claimed = self
            .claims
            .iter()
            .any(|q| (q[0] - p[0]).hypot(q[1] - p[1]) < self.claim_radius);
        if size >= min && claimed && better(any) {
            *any = Some((
                u,
                FrontierChoice {
                    cell: c,
                    size,
                    look: look_heading(map, c),
                },
            ));
        }
        if size >= min && !claimed && better(best) {
            *best = Some((
                u,
                FrontierChoice {
                    cell: c,
                    size,
                    look: look_heading(map, c),
                },
            ));
        }
    }

    /// Path cost of cell `c` in metres (∞ if unreachable).
    pub fn cost_m(&self, c: usize, cell: f64) -> f64 {
        match self.cost[c] {
            UNREACHED => f64::INFINITY,
            k => f64::from(k) / f64::from(STRAIGHT) * cell,
        }
    }

    /// The path to `goal` (after [`Wavefront::run`]) as cell centres from the robot's
    /// next cell to `goal`, into `out` (cleared first). `false` if unreachable.
    pub fn path_to(&self, map: &ExplorerMap, goal: usize, out: &mut Vec<[f64; 2]>) -> bool {
        out.clear();
        if self.cost[goal] == UNREACHED {
            return false;
        }
        let mut c = goal;
        while self.parent[c] as usize != c {
            out.push(map.centre(c));
            c = self.parent[c] as usize;
        }
        out.reverse();
        true
    }

    /// The reachable cell within `radius` m of `p` with the lowest path cost (a victim
    /// estimate may sit in an inflated or occupied cell beside a rock).
    pub fn cheapest_near(&self, map: &ExplorerMap, p: [f64; 2], radius: f64) -> Option<usize> {
        let n = map.size() as i64;
        let c0 = map.cell_of(p)?;
        let k = (radius / map.cell).ceil() as i64;
        let (i0, j0) = ((c0 / map.n) as i64, (c0 % map.n) as i64);
        let mut best: Option<(u32, usize)> = None;
        for i in (i0 - k).max(0)..=(i0 + k).min(n - 1) {
            for j in (j0 - k).max(0)..=(j0 + k).min(n - 1) {
                let c = (i * n + j) as usize;
                let q = map.centre(c);
                if (q[0] - p[0]).hypot(q[1] - p[1]) > radius || self.cost[c] == UNREACHED {
                    continue;
                }
                // Prefer the estimate's own cell, then the cheapest.
                let key = if c == c0 { 0 } else { self.cost[c] };
                if best.is_none_or(|(b, _)| key < b) {
                    best = Some((key, c));
                }
            }
        }
        best.map(|(_, c)| c)
    }

    /// What is left of a frontier search's clusters of at least `min` cells before it
    /// settles any (`left_sizes` filled; `least` from [`Wavefront::label_clusters`]'s
    /// start, the search's).
    fn unreached(&mut self, map: &ExplorerMap, offset: f64, min: u32, cap: u32) -> Left {
        let mut left = Left::NONE;
        self.left_sizes.clear();
        self.left_sizes.resize(cap as usize + 1, 0);
        self.by_free.clear();
        self.by_all.clear();
        let per_cost = map.cell / f64::from(STRAIGHT);
        for l in 1..self.sizes.len() {
            if !self.reached[l] && self.sizes[l] >= min {
                let v = self.sizes[l].min(cap);
                left.clusters += 1;
                left.free += usize::from(self.maybe_free[l]);
                left.top = left.top.max(v);
                self.left_sizes[v as usize] += 1;
                // `settle_frontier`'s utility at the least cost: its bound (the same
                // arithmetic, monotonic in the cost).
                let gain = f64::from(v) * map.cell;
                let ub = gain / (f64::from(self.least[l]) * per_cost + offset);
                self.by_all.push((ub, l as u32));
                if self.maybe_free[l] {
                    self.by_free.push((ub, l as u32));
                }
            }
        }
        self.by_free.sort_unstable_by(|a, b| b.0.total_cmp(&a.0));
        self.by_all.sort_unstable_by(|a, b| b.0.total_cmp(&a.0));
        left.free_ub = self.by_free.first().map_or(f64::NEG_INFINITY, |e| e.0);
        left.all_ub = self.by_all.first().map_or(f64::NEG_INFINITY, |e| e.0);
        left
    }

    /// Cell `c` is about to be settled by a frontier search: its cluster, if one of at
    /// least `min` cells not reached yet, leaves `left`.
    #[inline]
    fn leave(&mut self, c: usize, min: u32, cap: u32, left: &mut Left) {
        let l = self.label[c] as usize;
        if l == 0 || self.reached[l] || self.sizes[l] < min {
            return;
        }
        left.clusters -= 1;
        left.free -= usize::from(self.maybe_free[l]);
        let v = self.sizes[l].min(cap) as usize;
        self.left_sizes[v] -= 1;
        while left.top > 0 && self.left_sizes[left.top as usize] == 0 {
            left.top -= 1;
        }
        // The largest bounds among the clusters left (`l` is reached next).
        let gone = |e: &(f64, u32)| e.1 as usize == l || self.reached[e.1 as usize];
        while self.by_free.get(left.at_free).is_some_and(gone) {
            left.at_free += 1;
        }
        while self.by_all.get(left.at_all).is_some_and(gone) {
            left.at_all += 1;
        }
        left.free_ub = self
            .by_free
            .get(left.at_free)
            .map_or(f64::NEG_INFINITY, |e| e.0);
        left.all_ub = self
            .by_all
            .get(left.at_all)
            .map_or(f64::NEG_INFINITY, |e| e.0);
    }

    /// Label the frontier cells' 8-connected clusters (`label`, `sizes`, `maybe_free`),
    /// with each cluster's least cost from `start` (`least`).
    fn label_clusters(&mut self, map: &ExplorerMap, start: usize) {
        let n = map.size();
        // Only the last call's frontier cells carry labels.
        for &c in &self.frontier_cells {
            self.label[c as usize] = 0;
        }
        self.sizes.clear();
        self.sizes.push(0); // label 0: no cluster
        self.reached.clear();
        self.reached.push(false);
        self.maybe_free.clear();
        self.maybe_free.push(false);
        self.least.clear();
        self.least.push(u32::MAX);
        map.frontier_cells(&mut self.frontier_cells);
        let (i0, j0) = (start / n, start % n);
        // The eight neighbours' offsets: a frontier cell is never on the edge ring (its
        // cells are off the floor, occupied for good), so all eight are on the grid.
        let offsets = MOVES.map(|(dx, dy, _)| dx as isize * n as isize + dy as isize);
        for idx in 0..self.frontier_cells.len() {
            let seed = self.frontier_cells[idx] as usize;
            if self.label[seed] != 0 {
                continue;
            }
            let l = self.sizes.len() as u32;
            self.label[seed] = l;
            self.stack.clear();
            self.stack.push(seed as u32);
            let mut size = 0u32;
            let mut free = false;
            let mut least = u32::MAX;
            while let Some(c) = self.stack.pop() {
                let c = c as usize;
                debug_assert!(!on_edge(c, n), "a frontier cell on the edge ring");
                size += 1;
                // As `settle_frontier` tests its candidate.
                if !free {
                    let p = map.centre(c);
                    free = !self
                        .claims
                        .iter()
                        .any(|q| (q[0] - p[0]).hypot(q[1] - p[1]) < self.claim_radius);
                }
                // The octile distance from the start: every move costs at least its
                // straight or diagonal cost.
                let (di, dj) = ((c / n).abs_diff(i0) as u32, (c % n).abs_diff(j0) as u32);
                least = least.min(DIAGONAL * di.min(dj) + STRAIGHT * (di.max(dj) - di.min(dj)));
                for o in offsets {
                    let k = c.wrapping_add_signed(o);
                    if self.label[k] == 0 && map.is_frontier(k) {
                        self.label[k] = l;
                        self.stack.push(k as u32);
                    }
                }
            }
            self.sizes.push(size);
            self.reached.push(false);
            self.maybe_free.push(free);
            self.least.push(least);
        }
    }

    /// The frontier cluster with the best utility `gain / (cost + offset)`, the gain its
    /// length `size·cell` up to `cap` cells (what one look can see of it: the width of
    /// the camera's footprint at its range), among clusters of at least `min_cells` cells
    /// with a reachable cell, its goal the
    /// cluster's cheapest cell, from a wavefront from `start` that stops once no other
    /// cluster can do better (ties go to the lower cell index). Costs are final only up
    /// to the stop: call [`Wavefront::run`] before reading other cells' costs.
    pub fn best_frontier(
        &mut self,
        map: &ExplorerMap,
        start: usize,
        min_cells: u32,
        cap: u32,
        offset_m: f64,
    ) -> Option<FrontierChoice> {
        self.label_clusters(map, start);
        if !self.sizes.iter().any(|&s| s >= min_cells) {
            return None;
        }
        let frontier = (offset_m, min_cells, cap);
        if self.complete == Some((map.occupancy_version(), start)) {
            return self.replay(map, frontier);
        }
        self.search(map, start, Some(frontier))
    }
}

/// Each cell within `radius` m of `p` (centre to `p`), as [`Wavefront::cheapest_near`]
/// scans them.
fn near_cells(map: &ExplorerMap, p: [f64; 2], radius: f64, mut f: impl FnMut(usize)) {
    let n = map.size() as i64;
    let Some(c0) = map.cell_of(p) else { return };
    let k = (radius / map.cell).ceil() as i64;
    let (i0, j0) = ((c0 / map.n) as i64, (c0 % map.n) as i64);
    for i in (i0 - k).max(0)..=(i0 + k).min(n - 1) {
        for j in (j0 - k).max(0)..=(j0 + k).min(n - 1) {
            let c = (i * n + j) as usize;
            let q = map.centre(c);
            if (q[0] - p[0]).hypot(q[1] - p[1]) > radius {
                continue;
            }
            f(c);
        }
    }
}

/// Heading from cell `c` towards the mean of the unseen, free cells within two cells of it.
fn look_heading(map: &ExplorerMap, c: usize) -> f64 {
    let n = map.size() as i64;
    let (i0, j0) = ((c / map.n) as i64, (c % map.n) as i64);
    let (mut sx, mut sy) = (0.0, 0.0);
    for i in (i0 - 2).max(0)..=(i0 + 2).min(n - 1) {
        for j in (j0 - 2).max(0)..=(j0 + 2).min(n - 1) {
            let k = (i * n + j) as usize;
            if !map.is_seen(k) && !map.is_occupied(k) {
                sx += (i - i0) as f64;
                sy += (j - j0) as f64;
            }
        }
    }
    sy.atan2(sx)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 1 × 1 m map of 0.1 m cells (10 × 10; its edge ring is the wall) whose left half
    /// (x < 0.5) is seen.
    fn half_seen() -> ExplorerMap {
        let mut m = ExplorerMap::new([0.0, 1.0, 0.0, 1.0], 0.1, 0.0);
        for c in 0..100 {
            if m.centre(c)[0] < 0.5 {
                m.mark_seen(c);
            }
        }
        m
    }

    #[test]
    fn a_frontier_found_on_a_small_grid() {
        let m = half_seen();
        // the seen column i = 4 (x 0.4–0.5) borders the unseen i = 5, for j = 1…8 (j = 0
        // and 9 are the wall)
        let frontier: Vec<usize> = (0..100).filter(|&c| m.is_frontier(c)).collect();
        assert_eq!(frontier, (41..=48).collect::<Vec<_>>());
        let mut w = Wavefront::new(10);
        let start = m.cell_of([0.15, 0.15]).unwrap(); // cell (1, 1)
        w.run(&m, start);
        // (1,1) → (4,1): three straight moves, 0.3 m
        assert!((w.cost_m(41, 0.1) - 0.3).abs() < 1e-9);
        let f = w.best_frontier(&m, start, 3, 100, 0.5).unwrap();
        assert_eq!((f.cell, f.size), (41, 8));
        assert!(f.look.abs() < 0.8, "looks towards +x: {}", f.look);
        let mut path = Vec::new();
        assert!(w.path_to(&m, 41, &mut path));
        assert_eq!(path.len(), 3);
        assert!((path[2][0] - 0.45).abs() < 1e-9 && (path[2][1] - 0.15).abs() < 1e-9);
        // a cluster smaller than the minimum is ignored
        assert_eq!(w.best_frontier(&m, start, 9, 100, 0.5), None);
    }

    #[test]
    fn the_best_utility_wins_and_occupied_cells_are_not_entered() {
        let mut m = half_seen();
        // wall off column i = 3 except j = 8: the frontier is reached round its end
        for j in 1..8 {
            m.beam([0.35, j as f64 * 0.1 + 0.05], [1.0, 0.0], 0.0, Some(0.0));
        }
        let mut w = Wavefront::new(10);
        let start = m.cell_of([0.15, 0.15]).unwrap();
        w.run(&m, start);
        assert_eq!(w.cost[31], UNREACHED);
        let f = w.best_frontier(&m, start, 3, 100, 0.5).unwrap();
        assert_eq!(f.cell, 48, "the cell nearest the gap");
    }

    /// The choice without this round's stops: a complete search's order, settled cluster
    /// by cluster with only the stop on every cluster's largest size.
    fn choice_without_stops(
        w: &mut Wavefront,
        m: &ExplorerMap,
        start: usize,
        (offset, min, cap): (f64, u32, u32),
    ) -> Option<FrontierChoice> {
        w.run(m, start);
        w.label_clusters(m, start);
        let max_size = w.largest_cluster(min, cap);
        let (mut best, mut any) = (None, None);
        let per_cost = m.cell / f64::from(STRAIGHT);
        let order = w.order.clone();
        let mut last_d = None;
        for &c in &order {
            let d = w.cost[c as usize];
            if last_d != Some(d) {
                last_d = Some(d);
                if let Some((u, _)) = best
                    && f64::from(max_size) * m.cell / (f64::from(d) * per_cost + offset) <= u
                {
                    break;
                }
            }
            w.settle_frontier(m, c as usize, d, (offset, min, cap), &mut best, &mut any);
        }
        best.or(any).map(|(_, f)| f)
    }

    /// The searches' stops (no cluster left that could change the choice; the victims'
    /// wavefront not waiting for occupied cells) choose what the search without them
    /// does: on random maps with random seen patches, rocks and teammates' claims, from a
    /// fresh search and from the replay of a complete one.
    #[test]
    fn the_stops_do_not_change_the_choice() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let (mut chosen, mut claimed_only) = (0, 0);
        for _ in 0..300 {
            let mut m = ExplorerMap::new([0.0, 4.0, 0.0, 4.0], 0.05, 0.1);
            let n = m.size();
            for _ in 0..rng.random_range(1..6) {
                let (cx, cy, r) = (
                    rng.random_range(0.3..3.7),
                    rng.random_range(0.3..3.7),
                    rng.random_range(0.2..1.2),
                );
                for c in 0..n * n {
                    let p = m.centre(c);
                    if (p[0] - cx).hypot(p[1] - cy) < r {
                        m.mark_seen(c);
                    }
                }
            }
            for _ in 0..rng.random_range(0..40) {
                let o = [rng.random_range(0.1..3.9), rng.random_range(0.1..3.9)];
                m.beam(o, [1.0, 0.0], 0.0, Some(0.0));
            }
            let claims: Vec<[f64; 2]> = (0..rng.random_range(0..4))
                .map(|_| [rng.random_range(0.0..4.0), rng.random_range(0.0..4.0)])
                .collect();
            let start = loop {
                let c = rng.random_range(0..n * n);
                if !m.is_occupied(c) {
                    break c;
                }
            };
            let frontier = (
                rng.random_range(0.0..1.0),
                rng.random_range(1..6),
                rng.random_range(1..40),
            );
            let radius = rng.random_range(0.2..1.5);
            let mut fresh = Wavefront::new(n);
            let mut reference = Wavefront::new(n);
            for w in [&mut fresh, &mut reference] {
                w.claims.clone_from(&claims);
                w.claim_radius = radius;
            }
            let want = choice_without_stops(&mut reference, &m, start, frontier);
            let (offset, min, cap) = frontier;
            let got = fresh.best_frontier(&m, start, min, cap, offset);
            assert_eq!(got, want);
            // The replay of a complete search.
            fresh.run(&m, start);
            assert_eq!(fresh.best_frontier(&m, start, min, cap, offset), want);
            chosen += usize::from(want.is_some());
            claimed_only += usize::from(want.is_some_and(|f| {
                let p = m.centre(f.cell);
                claims
                    .iter()
                    .any(|q| (q[0] - p[0]).hypot(q[1] - p[1]) < radius)
            }));
            // A victims' wavefront: the costs near random goals are the complete one's.
            let goals: Vec<[f64; 2]> = (0..rng.random_range(1..4))
                .map(|_| [rng.random_range(0.0..4.0), rng.random_range(0.0..4.0)])
                .collect();
            let mut near = Wavefront::new(n);
            near.run_near(&m, start, goals.iter().copied(), 0.15);
            for &g in &goals {
                near_cells(&m, g, 0.15, |c| assert_eq!(near.cost[c], reference.cost[c]));
                assert_eq!(
                    near.cheapest_near(&m, g, 0.15),
                    reference.cheapest_near(&m, g, 0.15)
                );
            }
        }
        assert!(chosen > 200, "{chosen} chosen");
        assert!(claimed_only > 10, "{claimed_only} claimed");
    }
}
