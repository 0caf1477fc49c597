//! Static convex solids (rocks, boxes, walls) as half-space intersections, and the
//! analytic static scene the IR sensors and cameras cast rays against (docs/model.md §2).

use nalgebra::{Rotation3, Vector3};

/// What a static solid is, for colours and reporting.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolidKind {
    /// A rock.
    Rock,
    /// A box obstacle (e.g. the take-off pad).
    Box,
    /// An arena wall.
    Wall,
}

/// A static convex solid as the intersection of half-spaces `n·x ≤ d`, with a bounding
/// sphere for culling. Used for IR and camera ray casts.
#[derive(Debug, Clone)]
pub struct ConvexSolid {
    /// Outward unit normals and offsets: inside when `n·x ≤ d` for every plane.
    pub planes: Vec<(Vector3<f64>, f64)>,
    /// Bounding-sphere centre.
    pub center: Vector3<f64>,
    /// Bounding-sphere radius.
    pub radius: f64,
    /// Surface colour, RGB in [0, 1].
    pub color: [f64; 3],
    /// Rock, box or wall.
    pub kind: SolidKind,
    /// Infra-red reflectance of its material (docs/model.md §5.2).
    pub reflectance: f64,
}

impl SolidKind {
    /// The material's infra-red reflectance (docs/model.md §5.2): rocks 0.4, walls and boxes 0.6.
    pub fn reflectance(self) -> f64 {
        match self {
            SolidKind::Rock => crate::ir::ROCK_REFLECTANCE,
            SolidKind::Box => crate::ir::BOX_REFLECTANCE,
            SolidKind::Wall => crate::ir::WALL_REFLECTANCE,
        }
    }
}

/// A ray whose direction's component along a plane's normal is below this runs parallel
/// to the plane (it neither enters nor leaves it).
const PARALLEL: f64 = 1e-15;

impl ConvexSolid {
    /// A solid from its vertices and triangles (a convex hull); planes of coplanar
    /// triangles are merged.
    pub(super) fn from_hull(
        vertices: &[Vector3<f64>],
        triangles: &[[u32; 3]],
        color: [f64; 3],
        kind: SolidKind,
    ) -> Self {
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for v in vertices {
            lo = lo.inf(v);
            hi = hi.sup(v);
        }
        let center = (lo + hi) / 2.0;
        let radius = vertices
            .iter()
            .map(|v| (v - center).norm())
            .fold(0.0, f64::max);
        let mut planes: Vec<(Vector3<f64>, f64)> = Vec::new();
        for t in triangles {
            let (a, b, c) = (
                vertices[t[0] as usize],
                vertices[t[1] as usize],
                vertices[t[2] as usize],
            );
            let n = (b - a).cross(&(c - a));
            let len = n.norm();
            if len < 1e-12 {
                continue;
            }
            let mut n = n / len;
            let mut d = n.dot(&a);
            // Make the normal point away from the centre.
            if n.dot(&center) > d {
                n = -n;
                d = -d;
            }
            if !planes
                .iter()
                .any(|(m, e)| m.dot(&n) > 1.0 - 1e-9 && (e - d).abs() < 1e-9)
            {
                planes.push((n, d));
            }
        }
        Self {
            planes,
            center,
            radius,
            color,
            kind,
            reflectance: kind.reflectance(),
        }
    }

    /// An oriented box: centre, yaw about z, full size.
    pub(super) fn from_box(
        center: Vector3<f64>,
        yaw: f64,
        size: [f64; 3],
        color: [f64; 3],
        kind: SolidKind,
    ) -> Self {
        let r = Rotation3::from_axis_angle(&Vector3::z_axis(), yaw);
        let h = Vector3::new(size[0], size[1], size[2]) / 2.0;
        let mut planes = Vec::with_capacity(6);
        for k in 0..3 {
            let axis = r * Vector3::ith(k, 1.0);
            planes.push((axis, axis.dot(&center) + h[k]));
            planes.push((-axis, -axis.dot(&center) + h[k]));
        }
        Self {
            planes,
            center,
            radius: h.norm(),
            color,
            kind,
            reflectance: kind.reflectance(),
        }
    }

    /// Nearest entry of the ray `o + t·dir` with `0 ≤ t ≤ t_max`: `(t, outward normal)`.
    /// A ray starting inside hits at `t = 0` with the normal `−dir`.
    #[inline]
    pub fn cast_ray(
        &self,
        o: &Vector3<f64>,
        dir: &Vector3<f64>,
        t_max: f64,
    ) -> Option<(f64, Vector3<f64>)> {
        let mut t0 = 0.0;
        let mut t1 = t_max;
        let mut normal = -dir;
        for (n, d) in &self.planes {
            let denom = n.dot(dir);
            let dist = d - n.dot(o);
            if denom.abs() < PARALLEL {
                if dist < 0.0 {
                    return None;
                }
                continue;
            }
            let t = dist / denom;
            if denom < 0.0 {
                if t > t0 {
                    t0 = t;
                    normal = *n;
                }
            } else if t < t1 {
                t1 = t;
            }
            if t0 > t1 {
                return None;
            }
        }
        Some((t0, normal))
    }

    /// [`cast_ray`](Self::cast_ray)'s hit distance for each of four rays from one origin
    /// `o` (one IR sensor's cone), ray `j` cast only if `live[j]`, within `t_max[j]`:
    /// bit for bit what `cast_ray` gives each alone, in four SIMD lanes and with almost no
    /// divisions.
    ///
    /// `cast_ray` clips the interval `[0, t_max]` by each plane in turn; its answer is
    /// `t0 = max(0, entries)` if no exit comes before it and no plane the ray runs
    /// parallel to has the origin outside — a maximum and a test against each exit, which
    /// do not depend on the planes' order. So: first the planes the origin is outside of
    /// (one to three of a rock's 34): each must be entered (a ray running parallel to one,
    /// or leaving it, misses), and the latest entry, divided exactly as there, is `t0`.
    /// Then the planes it is inside of: a ray leaving one at `fl(dist / denom) < t0`
    /// misses. That comparison is decided without dividing when `dist` and `t0·denom`
    /// differ by more than 1e-12 relative (far beyond the rounding of either side, whose
    /// order rounding cannot swap), and by the exact division otherwise. A property test
    /// holds it to `cast_ray` on random and degenerate rays.
    #[inline]
    pub fn cast_rays_from(
        &self,
        o: &Vector3<f64>,
        dirs: &[Vector3<f64>; 4],
        live: [bool; 4],
        t_max: [f64; 4],
    ) -> [Option<f64>; 4] {
        use wide::f64x4;
        const MAX_PLANES: usize = 64;
        if self.planes.len() > MAX_PLANES {
            return std::array::from_fn(|j| {
                live[j]
                    .then(|| self.cast_ray(o, &dirs[j], t_max[j]).map(|(t, _)| t))
                    .flatten()
            });
        }
        let dx = f64x4::new(dirs.map(|d| d.x));
        let dy = f64x4::new(dirs.map(|d| d.y));
        let dz = f64x4::new(dirs.map(|d| d.z));
        // `n.dot(dir)` as nalgebra sums it: (x + y) + z.
        let denom_of = |n: &Vector3<f64>| {
            f64x4::splat(n.x) * dx + f64x4::splat(n.y) * dy + f64x4::splat(n.z) * dz
        };
        let zero = f64x4::ZERO;
        let (tiny, minus_tiny) = (f64x4::splat(PARALLEL), f64x4::splat(-PARALLEL));
        let mut t0 = zero;
        let mut dead = f64x4::new(live.map(|l| if l { 0.0 } else { 1.0 })).simd_gt(zero);
        // The origin's distance inside each plane, once for the four rays; the planes it
        // is outside of clip the entry.
        let mut dist = [0.0f64; MAX_PLANES];
        let t_max_v = f64x4::new(t_max);
        for (k, (n, d)) in self.planes.iter().enumerate() {
            let dk = d - n.dot(o);
            dist[k] = dk;
            if dk < 0.0 {
                let denom = denom_of(n);
                let t = f64x4::splat(dk) / denom;
                let enters = denom.simd_le(minus_tiny);
                t0 = (enters & t.simd_gt(t0)).bitselect(t, t0);
                // Parallel to it, or leaving it (an exit at t < 0 ≤ t0): a miss.
                dead |= denom.simd_gt(minus_tiny);
                // Every ray missed already: the entry only grows, and a ray past its
                // limit stays a miss.
                if (dead | t0.simd_gt(t_max_v)).all() {
                    return [None; 4];
                }
            }
        }
        dead |= t0.simd_gt(t_max_v);
        if !dead.all() {
            let (hi, lo) = (f64x4::splat(1.0 + 1e-12), f64x4::splat(1.0 - 1e-12));
            let normal = f64x4::splat(1e-280);
            for (k, (n, _)) in self.planes.iter().enumerate() {
                let dk = dist[k];
                // (A NaN distance clips nothing there either.)
                if dk.is_nan() || dk < 0.0 {
                    continue;
                }
                let denom = denom_of(n);
                let leaves = denom.simd_ge(tiny);
                if !leaves.any() {
                    continue;
                }
                let dkv = f64x4::splat(dk);
                let p = t0 * denom;
                // Exact for t0 = 0 (every exit is at t ≥ 0), else only where p is normal.
                let sure = p.simd_ge(normal) | t0.simd_le(zero);
                let after = sure & dkv.simd_ge(p * hi);
                let before = sure & dkv.simd_lt(p * lo) & t0.simd_gt(zero);
                let early = if (leaves & !(after | before)).any() {
                    t0.simd_gt(dkv / denom)
                } else {
                    before
                };
                dead |= leaves & early;
                if dead.all() {
                    break;
                }
            }
        }
        let (t0, dead) = (t0.to_array(), dead.to_bitmask());
        std::array::from_fn(|j| (dead & (1 << j) == 0).then_some(t0[j]))
    }

    /// Does the ray's line pass within the bounding sphere before `t_max`? (cheap cull)
    #[inline]
    pub fn sphere_hit(&self, o: &Vector3<f64>, dir_unit: &Vector3<f64>, t_max: f64) -> bool {
        let oc = self.center - o;
        let t = oc.dot(dir_unit).clamp(0.0, t_max);
        (oc - dir_unit * t).norm_squared() <= self.radius * self.radius
    }
}

/// The static scene as analytic solids plus the floor plane z = 0.
#[derive(Debug, Clone)]
pub struct StaticScene {
    /// Rocks, boxes and walls.
    pub solids: Vec<ConvexSolid>,
    /// Floor colour (dark asphalt grey).
    pub floor_color: [f64; 3],
    /// The solids by where they stand, for the sensors' culls ([`StaticScene::indexed`];
    /// empty: every query answers with every solid).
    pub index: SolidIndex,
}

/// The solids of a scene in squares of the floor by their bounding spheres' centres, with
/// the large ones apart (a wall's sphere spans the arena): a query for the solids whose
/// bounding sphere may come within a distance of a floor point reads only the squares
/// about it, so a sensor's cull costs what it can reach, not the scene's size.
#[derive(Debug, Clone, Default)]
pub struct SolidIndex {
    /// Corner (x, y) of square (0, 0), m.
    origin: [f64; 2],
    /// Side of a square, m (0: no squares).
    side: f64,
    /// Squares along x and y.
    nx: usize,
    ny: usize,
    /// Square `i * ny + j`'s small solids (ascending): `small[start[k]..start[k + 1]]`.
    start: Vec<u32>,
    small: Vec<u32>,
    /// The largest bounding radius among the small solids, m.
    small_radius: f64,
    /// The solids with a bounding radius above the square's side (ascending): candidates
    /// of every query.
    large: Vec<u32>,
    /// Solids in the scene the index was built for.
    of: usize,
}

impl SolidIndex {
    /// Side of a square, m.
    pub const SIDE: f64 = 1.0;

    /// The index of `solids`.
    pub fn new(solids: &[ConvexSolid]) -> Self {
        let side = Self::SIDE;
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        let (mut large, mut small_radius) = (Vec::new(), 0.0f64);
        for (k, s) in solids.iter().enumerate() {
            if s.radius > side {
                large.push(k as u32);
            } else {
                x0 = x0.min(s.center.x);
                x1 = x1.max(s.center.x);
                y0 = y0.min(s.center.y);
                y1 = y1.max(s.center.y);
                small_radius = small_radius.max(s.radius);
            }
        }
        let finite = x0 <= x1 && y0 <= y1 && (x1 - x0).max(y1 - y0) < 1e4;
        let (nx, ny) = if finite {
            (
                ((x1 - x0) / side).floor() as usize + 1,
                ((y1 - y0) / side).floor() as usize + 1,
            )
        } else {
            (0, 0)
        };
        if !finite {
            // Small solids nowhere (or too far apart for squares): all are large.
            large = (0..solids.len() as u32).collect();
        }
        let mut counts = vec![0u32; nx * ny + 1];
        let square = |c: &Vector3<f64>| {
            let i = (((c.x - x0) / side).floor() as usize).min(nx - 1);
            let j = (((c.y - y0) / side).floor() as usize).min(ny - 1);
            i * ny + j
        };
        if finite {
            for s in solids.iter().filter(|s| s.radius <= side) {
                counts[square(&s.center) + 1] += 1;
            }
        }
        for k in 1..counts.len() {
            counts[k] += counts[k - 1];
        }
        let start = counts.clone();
        let mut small = vec![0u32; start.last().map_or(0, |&n| n as usize)];
        if finite {
            // In ascending order, so each square's list is ascending.
            for (k, s) in solids.iter().enumerate().filter(|(_, s)| s.radius <= side) {
                let q = square(&s.center);
                small[counts[q] as usize] = k as u32;
                counts[q] += 1;
            }
        }
        Self {
            origin: [x0, y0],
            side: if finite { side } else { 0.0 },
            nx,
            ny,
            start,
            small,
            small_radius,
            large,
            of: solids.len(),
        }
    }

    /// Into `out` (cleared first), in ascending order, the solids of a scene of `count`
    /// solids whose bounding sphere may come within `reach` m of the floor point `p` (its
    /// centre's floor distance at most `reach` + its radius): a superset of them, so a
    /// cull run over these alone keeps the same solids in the same order as over all.
    /// Every solid when the index is not the scene's.
    pub fn near(&self, count: usize, p: [f64; 2], reach: f64, out: &mut Vec<u32>) {
        out.clear();
        if self.of != count || !reach.is_finite() || !(p[0].is_finite() && p[1].is_finite()) {
            out.extend(0..count as u32);
            return;
        }
        out.extend_from_slice(&self.large);
        if self.nx > 0 {
            // A micrometre of margin covers rounding.
            let r = reach + self.small_radius + 1e-6;
            let span = |c: f64, o: f64, n: usize| {
                let lo = ((c - r - o) / self.side).floor().max(0.0);
                let hi = ((c + r - o) / self.side).floor();
                if hi < 0.0 || lo > (n - 1) as f64 {
                    return 0..0;
                }
                lo as usize..(hi as usize).min(n - 1) + 1
            };
            let cols = span(p[1], self.origin[1], self.ny);
            for i in span(p[0], self.origin[0], self.nx) {
                let row = i * self.ny;
                let (a, b) = (
                    self.start[row + cols.start] as usize,
                    self.start[row + cols.end] as usize,
                );
                out.extend_from_slice(&self.small[a..b]);
            }
        }
        // The squares' lists and the large ones, merged in ascending order.
        out.sort_unstable();
    }
}

/// Rock colour (grey).
pub const ROCK_COLOR: [f64; 3] = [0.5, 0.5, 0.48];
/// Box colour (light grey).
pub const BOX_COLOR: [f64; 3] = [0.6, 0.6, 0.6];
/// Wall colour.
pub const WALL_COLOR: [f64; 3] = [0.75, 0.75, 0.75];
/// Floor colour: dark asphalt grey.
pub const FLOOR_COLOR: [f64; 3] = [0.22, 0.22, 0.23];

impl StaticScene {
    /// The scene of `solids` with its index.
    pub fn indexed(solids: Vec<ConvexSolid>, floor_color: [f64; 3]) -> Self {
        let index = SolidIndex::new(&solids);
        Self {
            solids,
            floor_color,
            index,
        }
    }

    /// Nearest hit of a ray against the solids (not the floor) within `t_max`, with the
    /// solid's index and outward normal. `dir` must be a unit vector.
    #[inline]
    pub fn cast_solids(
        &self,
        o: &Vector3<f64>,
        dir: &Vector3<f64>,
        t_max: f64,
    ) -> Option<(f64, usize, Vector3<f64>)> {
        let mut best: Option<(f64, usize, Vector3<f64>)> = None;
        let mut limit = t_max;
        for (i, s) in self.solids.iter().enumerate() {
            if !s.sphere_hit(o, dir, limit) {
                continue;
            }
            if let Some((t, n)) = s.cast_ray(o, dir, limit) {
                limit = t;
                best = Some((t, i, n));
            }
        }
        best
    }
}
