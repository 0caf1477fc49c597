//! A large grid recorded as the tiles that changed (docs/recordings.md#grids): a grid of
//! at least [`PATCH_MIN_CELLS`] cells goes with every [`LARGE_GRID_EVERY`]-th frame
//! (small grids: every 10th, as always), whole on its first grid frame and on every
//! [`keyframe_every`]-th after it, and in between as the [`TILE`] × [`TILE`] squares of
//! cells (values and the explorer's seen layer) that differ from what was recorded
//! before, at most [`PATCH_MAX_TILES`] of them a frame (the others wait for the next
//! ones, oldest first), so a recording's and a live stream's grid bytes are bounded per
//! simulated second whatever the floor. Smaller grids (the study's floors: 20 × 20 and
//! 80 × 80) are recorded whole, as before. Reading a recording back
//! ([`GridFrame::apply`] in order) gives every key frame's grid exactly, and every other
//! grid frame's exactly whenever no more than [`PATCH_MAX_TILES`] tiles changed since
//! the previous one.

use crate::mapping::{GridFrame, GridTile};

/// Grids of at least this many cells (128 × 128: an explorer's map of a floor over
/// 6.4 m a side at its default 0.05 m cells) are recorded as changes.
pub const PATCH_MIN_CELLS: usize = 128 * 128;
/// Side of a tile, cells.
pub const TILE: usize = 32;
/// Every this-many-th grid frame of a large grid is whole, at least (a viewer who joined
/// late, or fell behind and skipped frames, has the whole grid again within this many;
/// at the default 10 Hz, one simulated minute): see [`keyframe_every`].
pub const KEYFRAME_EVERY: u64 = 12;
/// Key frames of larger grids are rarer, so that they average at most this many cells
/// per grid frame.
pub const KEYFRAME_CELLS_PER_GRID: u64 = 16_384;
/// A large grid goes with every this-many-th frame (5 s at the default 10 Hz).
pub const LARGE_GRID_EVERY: u64 = 50;
/// Most tiles one patch carries (16,384 cells).
pub const PATCH_MAX_TILES: usize = 16;

/// Every how-many-th grid frame of a grid of `cells` cells is whole: [`KEYFRAME_EVERY`],
/// or more for grids over [`KEYFRAME_EVERY`] × [`KEYFRAME_CELLS_PER_GRID`] cells (a
/// 64 × 64 m explorer's 1,280² cells: every 100th, 500 s at 10 Hz).
///
/// ```
/// assert_eq!(sim_core::mission::keyframe_every(256 * 256), 12);
/// assert_eq!(sim_core::mission::keyframe_every(1280 * 1280), 100);
/// ```
pub fn keyframe_every(cells: u64) -> u64 {
    KEYFRAME_EVERY.max(cells.div_ceil(KEYFRAME_CELLS_PER_GRID))
}

/// The previous grid frame of a large grid, to find what changed.
#[derive(Debug, Default)]
pub(super) struct GridRecorder {
    /// Cells per side of `last`.
    n: usize,
    /// Its cells and seen layer (empty for a grid without one).
    last: Vec<f32>,
    last_seen: Vec<u8>,
    /// Its frontier cells as flags, cell by cell (empty for a grid without the explorer's
    /// layers), and the current grid's (scratch).
    last_frontier: Vec<bool>,
    frontier: Vec<bool>,
    /// Grid frames recorded so far.
    grids: u64,
    /// The grid is large (known from the first grid frame).
    large: bool,
    /// Where the next patch's search for changed tiles starts (tiles in row-major
    /// order), so that tiles left out of a full patch go first next time.
    next_tile: usize,
}

impl GridRecorder {
    /// Does frame `recorded` (its index from 0) carry the grid?
    pub(super) fn due(&self, recorded: u64) -> bool {
        recorded.is_multiple_of(if self.large { LARGE_GRID_EVERY } else { 10 })
    }

    /// `g` as recorded: whole (small grids, key frames) or the tiles that changed.
    pub(super) fn encode(&mut self, mut g: GridFrame) -> GridFrame {
        let n = g.n;
        if n.saturating_mul(n) < PATCH_MIN_CELLS || g.cells.len() != n * n {
            return g;
        }
        self.large = true;
        let seen_len = g.explorer.as_ref().map_or(0, |e| e.seen.len());
        let key = self.n != n
            || self.grids.is_multiple_of(keyframe_every((n * n) as u64))
            || (seen_len != 0 && seen_len != n * n)
            || self.last_seen.len() != seen_len;
        self.grids += 1;
        // The frontier cells as flags (their centres are in row-major cell order).
        self.frontier.clear();
        if let Some(e) = &g.explorer {
            self.frontier.resize(n * n, false);
            for p in &e.frontiers {
                let (i, j) = g.cell_of(*p);
                self.frontier[i * n + j] = true;
            }
        }
        if key {
            self.n = n;
            self.last.clone_from(&g.cells);
            self.last_seen = g
                .explorer
                .as_ref()
                .map(|e| e.seen.clone())
                .unwrap_or_default();
            std::mem::swap(&mut self.last_frontier, &mut self.frontier);
            return g;
        }
        let seen: &[u8] = g.explorer.as_ref().map_or(&[], |e| &e.seen);
        let frontiers: &[[f64; 2]] = g.explorer.as_ref().map_or(&[], |e| &e.frontiers);
        let layered = self.frontier.len() == n * n && self.last_frontier.len() == n * n;
        let per_side = n.div_ceil(TILE);
        let count = per_side * per_side;
        let mut tiles = Vec::new();
        for k in 0..count {
            if tiles.len() == PATCH_MAX_TILES {
                break;
            }
            let t = (self.next_tile + k) % count;
            let (i0, j0) = ((t / per_side) * TILE, (t % per_side) * TILE);
            let (ni, nj) = (TILE.min(n - i0), TILE.min(n - j0));
            let rows = || (i0..i0 + ni).map(|i| i * n + j0..i * n + j0 + nj);
            let changed = rows().any(|r| {
                g.cells[r.clone()]
                    .iter()
                    .zip(&self.last[r.clone()])
                    .any(|(a, b)| a.to_bits() != b.to_bits())
                    || (!seen.is_empty() && seen[r.clone()] != self.last_seen[r.clone()])
                    || (layered && self.frontier[r.clone()] != self.last_frontier[r])
            });
            if !changed {
                continue;
            }
            let mut tile = GridTile {
                i0: i0 as u32,
                j0: j0 as u32,
                ni: ni as u32,
                nj: nj as u32,
                cells: Vec::with_capacity(ni * nj),
                seen: Vec::with_capacity(if seen.is_empty() { 0 } else { ni * nj }),
                frontiers: Vec::new(),
            };
            for r in rows() {
                tile.cells.extend_from_slice(&g.cells[r.clone()]);
                self.last[r.clone()].copy_from_slice(&g.cells[r.clone()]);
                if !seen.is_empty() {
                    tile.seen.extend_from_slice(&seen[r.clone()]);
                    self.last_seen[r.clone()].copy_from_slice(&seen[r.clone()]);
                }
                if layered {
                    self.last_frontier[r.clone()].copy_from_slice(&self.frontier[r]);
                }
            }
            if layered {
                tile.frontiers.extend(frontiers.iter().filter(|p| {
                    let (i, j) = g.cell_of(**p);
                    (i0..i0 + ni).contains(&i) && (j0..j0 + nj).contains(&j)
                }));
            }
            tiles.push(tile);
            if tiles.len() == PATCH_MAX_TILES {
                self.next_tile = (t + 1) % count;
            }
        }
        g.cells = Vec::new();
        if let Some(e) = g.explorer.as_mut() {
            e.seen = Vec::new();
            e.frontiers = Vec::new();
        }
        g.patch = true;
        g.tiles = tiles;
        g
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mapping::ExplorerLayers;

    fn grid(n: usize, f: impl Fn(usize) -> f32) -> GridFrame {
        GridFrame {
            n,
            bounds: [0.0, 1.0, 0.0, 1.0],
            cells: (0..n * n).map(&f).collect(),
            explorer: Some(ExplorerLayers {
                seen: (0..n * n).map(|c| u8::from(f(c) >= 0.0)).collect(),
                frontiers: vec![[0.5, 0.5]],
                estimates: Vec::new(),
            }),
            patch: false,
            tiles: Vec::new(),
        }
    }

    /// Recorded frames applied in order give back every whole grid, and only the tiles
    /// that changed are recorded.
    #[test]
    fn patches_rebuild_every_grid_exactly() {
        let n = 150; // 5 × 5 tiles, the last ones 22 cells wide
        let mut rec = GridRecorder::default();
        let mut read: Option<GridFrame> = None;
        for step in 0..130usize {
            // each step changes a few cells around a moving point, and one far corner
            let g = grid(n, |c| {
                let (i, j) = (c / n, c % n);
                if (i as isize - step as isize).abs() < 3 && j < 40 {
                    (step % 7) as f32 / 7.0
                } else if i == n - 1 && j == n - 1 && step > 64 {
                    1.0
                } else {
                    -1.0
                }
            });
            let out = rec.encode(g.clone());
            assert_eq!(
                out.patch,
                !(step as u64).is_multiple_of(KEYFRAME_EVERY),
                "{step}"
            );
            if out.patch {
                assert!(
                    out.cells.is_empty() && out.tiles.len() <= 6,
                    "{}",
                    out.tiles.len()
                );
            }
            assert!(rec.large && rec.due(LARGE_GRID_EVERY) && !rec.due(10));
            let r = read.get_or_insert_with(|| GridFrame::unknown_like(&out));
            r.apply(&out);
            assert_eq!(r, &g, "step {step}");
        }
    }

    /// A patch carries at most PATCH_MAX_TILES tiles; the rest follow in the next
    /// patches, so the read grid catches up, and key frames are exact.
    #[test]
    fn a_full_patch_leaves_the_rest_for_the_next() {
        let n = 320; // 10 × 10 tiles
        let mut rec = GridRecorder::default();
        let first = rec.encode(grid(n, |_| -1.0));
        let mut read = first.clone();
        let all_free = grid(n, |_| 0.0);
        let mut frames = 0;
        while read != all_free {
            let out = rec.encode(all_free.clone());
            assert!(out.patch && out.tiles.len() <= PATCH_MAX_TILES);
            read.apply(&out);
            frames += 1;
            assert!(frames <= 7, "100 tiles in 16-tile patches: 7 frames");
        }
        assert_eq!(frames, 7);
        assert!(rec.encode(all_free.clone()).tiles.is_empty());
    }

    /// The explorer's frontiers go in the tiles of a patch (the patch's own list is
    /// empty), and read back as the whole list, in row-major cell order, at every grid
    /// frame: also when a frontier cell changes alone, in a tile whose cells did not.
    #[test]
    fn frontiers_travel_in_their_tiles() {
        let n = 150;
        let centre =
            |i: usize, j: usize| [(i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64];
        let mut rec = GridRecorder::default();
        let mut read: Option<GridFrame> = None;
        for step in 0..40usize {
            let mut g = grid(n, |c| if c / n < step { 0.0 } else { -1.0 });
            // the front row, and a far cell that is a frontier on odd steps only
            let mut frontiers: Vec<[f64; 2]> = (0..n).map(|j| centre(step, j)).collect();
            if step % 2 == 1 {
                frontiers.push(centre(140, 140));
            }
            frontiers.sort_by(|a, b| a.partial_cmp(b).unwrap());
            g.explorer.as_mut().unwrap().frontiers = frontiers;
            let out = rec.encode(g.clone());
            if out.patch {
                let e = out.explorer.as_ref().unwrap();
                assert!(e.frontiers.is_empty() && e.seen.is_empty(), "step {step}");
                assert!(out.tiles.iter().any(|t| !t.frontiers.is_empty()));
            }
            let r = read.get_or_insert_with(|| GridFrame::unknown_like(&out));
            r.apply(&out);
            assert_eq!(r, &g, "step {step}");
        }
    }

    #[test]
    fn small_grids_stay_whole() {
        let mut rec = GridRecorder::default();
        for _ in 0..3 {
            let g = grid(80, |c| c as f32 / 6400.0);
            assert_eq!(rec.encode(g.clone()), g);
        }
    }
}
