//! Ray-cast cameras (SPEC §2, §4, §5): the victims' visual geometry, fixed lighting, the
//! UAV's downward gimbal camera and the UGV's front camera window.
//!
//! # Rendering model
//! One ray per pixel through the pixel centre of a pinhole camera; the nearest hit among
//! the victims' boxes and spheres, the static solids (rocks, boxes, walls) and the floor
//! plane z = 0 gives the colour, shaded with a fixed ambient + directional light
//! ([`AMBIENT`], [`DIFFUSE`], [`LIGHT_DIR`]) and converted to 0–255 per channel (rounded).
//! Nothing is hit → black. The robots themselves are not rendered (neither is green; the
//! only effect ignored is a robot hiding a victim it stands on).
//!
//! # Why the fast path is exact
//! Only an *untagged shirt* can pass either green test (skin has G < R, pants, rocks, walls,
//! floor are grey, a tagged shirt is red). So a pixel whose ray cannot reach an untagged
//! victim's bounding sphere is never green. Per camera update we therefore project every
//! untagged victim's bounding sphere conservatively into the image and trace only the
//! pixels of those rectangles, against the victims and the static solids whose bounding
//! spheres can be in view (culling that cannot change the nearest hit). The result is the
//! same green mask, bit for bit, as tracing every pixel against everything
//! ([`DownCamera::green_mask_brute`]); tests in `tests/camera_fast_path.rs` check this on
//! many poses.

use nalgebra::{Matrix3, Vector3};

use crate::scenario::{Posture, Victim};
use crate::world::{StaticScene, axis_angle};

/// Ambient light intensity.
pub const AMBIENT: f64 = 0.45;
/// Directional light intensity.
pub const DIFFUSE: f64 = 0.55;
/// Direction the light travels (from above, slightly from +x/+y), normalised on use.
pub const LIGHT_DIR: [f64; 3] = [-0.2, -0.1, -1.0];

/// Shirt colour after tagging (red).
pub const TAGGED_SHIRT: [f64; 3] = [1.0, 0.0, 0.0];
/// Skin colour.
pub const SKIN: [f64; 3] = [1.0, 0.8, 0.6];
/// Pants colour.
pub const PANTS: [f64; 3] = [0.2, 0.2, 0.2];

/// What a victim part is made of (decides its colour).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Material {
    /// Shirt colour (torso, arms): the scenario's, or red once tagged.
    Shirt,
    /// Skin (head, hands).
    Skin,
    /// Pants (legs).
    Pants,
}

/// A primitive of a victim in world coordinates.
#[derive(Debug, Clone, Copy)]
pub enum Shape {
    /// Oriented box: centre, rotation (columns = local axes in the world), half extents.
    Box {
        /// Centre.
        c: Vector3<f64>,
        /// Rotation local → world.
        r: Matrix3<f64>,
        /// Half extents.
        half: Vector3<f64>,
    },
    /// Sphere.
    Sphere {
        /// Centre.
        c: Vector3<f64>,
        /// Radius.
        r: f64,
    },
}

/// One part of a victim mannequin.
#[derive(Debug, Clone, Copy)]
pub struct Part {
    /// Geometry.
    pub shape: Shape,
    /// Material.
    pub material: Material,
    /// Bounding-sphere centre.
    pub bc: Vector3<f64>,
    /// Bounding-sphere radius.
    pub br: f64,
}

/// A victim's visual geometry in the world.
#[derive(Debug, Clone)]
pub struct VictimModel {
    /// The parts.
    pub parts: Vec<Part>,
    /// Bounding-sphere centre of all parts.
    pub center: Vector3<f64>,
    /// Bounding-sphere radius.
    pub radius: f64,
    /// Shirt colour before tagging.
    pub shirt: [f64; 3],
    /// Bounding-sphere centre of the shirt parts (torso, arms): where green can appear.
    pub shirt_center: Vector3<f64>,
    /// Bounding-sphere radius of the shirt parts.
    pub shirt_radius: f64,
}

/// Bounding sphere (centre of the box around the parts' spheres, radius) of some parts.
fn parts_sphere<'a>(parts: impl Iterator<Item = &'a Part> + Clone) -> (Vector3<f64>, f64) {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for p in parts.clone() {
        lo = lo.inf(&(p.bc - Vector3::repeat(p.br)));
        hi = hi.sup(&(p.bc + Vector3::repeat(p.br)));
    }
    let center = (lo + hi) / 2.0;
    let radius = parts
        .map(|p| (p.bc - center).norm() + p.br)
        .fold(0.0, f64::max);
    (center, radius)
}

/// What [`DownCamera::green_mask_fast_unless_on_border`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MaskOutcome {
    /// No untagged victim can be in view: nothing green, nothing rendered.
    Empty,
    /// The only victim in view shows green on the image border: the frame detector would
    /// wait, so nothing was rendered.
    Deferred,
    /// The mask was rendered (read it with [`DownCamera::blobs`]).
    Rendered,
}

fn rot_x(a: f64) -> Matrix3<f64> {
    axis_angle([1.0, 0.0, 0.0], a)
}

impl VictimModel {
    /// Build a victim of SPEC §2: posture parts, scaled, rotated by the axis-angle,
    /// translated to the position.
    pub fn new(v: &Victim) -> Self {
        use Material::*;
        let id = Matrix3::identity();
        // (local centre, local rotation, full size or radius, material)
        enum L {
            B([f64; 3], Matrix3<f64>, [f64; 3], Material),
            S([f64; 3], f64, Material),
        }
        let local: Vec<L> = match v.posture {
            Posture::FaceUp => vec![
                L::B([0.0, 0.0, 0.0], id, [0.3, 0.5, 0.15], Shirt),
                L::S([0.0, 0.45, 0.0], 0.12, Skin),
                L::B([0.1, -0.4, 0.0], id, [0.1, 0.5, 0.1], Pants),
                L::B([-0.1, -0.4, 0.0], id, [0.1, 0.5, 0.1], Pants),
                L::B([0.25, 0.0, 0.0], id, [0.08, 0.3, 0.08], Shirt),
                L::B([-0.25, 0.0, 0.0], id, [0.08, 0.3, 0.08], Shirt),
                L::S([0.25, -0.15, 0.0], 0.06, Skin),
                L::S([-0.25, -0.15, 0.0], 0.06, Skin),
            ],
            Posture::Sitting => vec![
                L::B([0.0, 0.5, 0.0], rot_x(-0.5), [0.3, 0.5, 0.15], Shirt),
                L::S([0.0, 0.95, 0.0], 0.12, Skin),
                L::B([0.1, 0.1, 0.2], rot_x(0.5), [0.1, 0.5, 0.1], Pants),
                L::B([-0.1, 0.1, 0.2], rot_x(0.5), [0.1, 0.5, 0.1], Pants),
                L::B([0.25, 0.5, 0.0], id, [0.08, 0.3, 0.08], Shirt),
                L::B([-0.25, 0.5, 0.0], id, [0.08, 0.3, 0.08], Shirt),
                L::S([0.25, 0.35, 0.0], 0.06, Skin),
                L::S([-0.25, 0.35, 0.0], 0.06, Skin),
            ],
        };
        let rot = axis_angle(v.rotation.axis, v.rotation.angle);
        let pos = Vector3::from(v.position);
        let s = v.scale;
        let parts: Vec<Part> = local
            .into_iter()
            .map(|l| match l {
                L::B(c, r, size, m) => {
                    let half = Vector3::from(size) * (s / 2.0);
                    let c = pos + rot * (Vector3::from(c) * s);
                    Part {
                        shape: Shape::Box {
                            c,
                            r: rot * r,
                            half,
                        },
                        material: m,
                        bc: c,
                        br: half.norm(),
                    }
                }
                L::S(c, r, m) => {
                    let c = pos + rot * (Vector3::from(c) * s);
                    Part {
                        shape: Shape::Sphere { c, r: r * s },
                        material: m,
                        bc: c,
                        br: r * s,
                    }
                }
            })
            .collect();
        let (center, radius) = parts_sphere(parts.iter());
        let (shirt_center, shirt_radius) =
            parts_sphere(parts.iter().filter(|p| p.material == Material::Shirt));
        Self {
            parts,
            center,
            radius,
            shirt: v.shirt_color,
            shirt_center,
            shirt_radius,
        }
    }
}

/// Does the ray (unit `d`) pass within `r` of `c` at some `t ∈ [0, t_max]`?
#[inline]
fn ray_near_sphere(
    o: &Vector3<f64>,
    d: &Vector3<f64>,
    c: &Vector3<f64>,
    r: f64,
    t_max: f64,
) -> bool {
    let oc = c - o;
    let t = oc.dot(d).clamp(0.0, t_max);
    (oc - d * t).norm_squared() <= r * r
}

#[inline]
fn ray_sphere(
    o: &Vector3<f64>,
    d: &Vector3<f64>,
    c: &Vector3<f64>,
    r: f64,
    t_max: f64,
) -> Option<(f64, Vector3<f64>)> {
    let oc = o - c;
    let b = oc.dot(d);
    let cc = oc.norm_squared() - r * r;
    let disc = b * b - cc;
    if disc < 0.0 {
        return None;
    }
    let t = -b - disc.sqrt();
    if t < 0.0 || t > t_max {
        return None;
    }
    let p = o + d * t;
    Some((t, (p - c) / r))
}

#[inline]
fn ray_box(
    o: &Vector3<f64>,
    d: &Vector3<f64>,
    c: &Vector3<f64>,
    r: &Matrix3<f64>,
    half: &Vector3<f64>,
    t_max: f64,
) -> Option<(f64, Vector3<f64>)> {
    let lo = r.tr_mul(&(o - c));
    let ld = r.tr_mul(d);
    let mut t0 = 0.0;
    let mut t1 = t_max;
    let mut axis = 0usize;
    let mut sign = 1.0;
    for k in 0..3 {
        if ld[k].abs() < 1e-15 {
            if lo[k].abs() > half[k] {
                return None;
            }
            continue;
        }
        let inv = 1.0 / ld[k];
        let mut ta = (-half[k] - lo[k]) * inv;
        let mut tb = (half[k] - lo[k]) * inv;
        let mut s = -1.0;
        if ta > tb {
            std::mem::swap(&mut ta, &mut tb);
            s = 1.0;
        }
        if ta > t0 {
            t0 = ta;
            axis = k;
            sign = s;
        }
        if tb < t1 {
            t1 = tb;
        }
        if t0 > t1 {
            return None;
        }
    }
    let mut n_local = Vector3::zeros();
    n_local[axis] = sign;
    Some((t0, r * n_local))
}

/// What a camera ray hit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// Distance along the ray.
    pub t: f64,
    /// Shaded colour, 0–255 per channel.
    pub rgb: [u8; 3],
    /// Index of the victim hit, if any.
    pub victim: Option<usize>,
}

/// Everything a camera can see: the static scene and the victims with their tag state.
#[derive(Debug, Clone, Copy)]
pub struct RenderScene<'a> {
    /// Rocks, boxes, walls and the floor.
    pub statics: &'a StaticScene,
    /// Victims.
    pub victims: &'a [VictimModel],
    /// `tagged[i]`: victim i's shirt is red.
    pub tagged: &'a [bool],
}

/// Shade a base colour with normal `n` and convert to 0–255.
#[inline]
pub fn shade(color: [f64; 3], n: &Vector3<f64>) -> [u8; 3] {
    let l = Vector3::from(LIGHT_DIR).normalize();
    let k = AMBIENT + DIFFUSE * (-n.dot(&l)).max(0.0);
    color.map(|c| (c * k * 255.0).round().clamp(0.0, 255.0) as u8)
}

/// The UAV victim test on a pixel (SPEC §4): G > R + 30, G > B + 30, G > 100.
#[inline]
pub fn uav_green(rgb: [u8; 3]) -> bool {
    let [r, g, b] = rgb.map(i32::from);
    g > r + 30 && g > b + 30 && g > 100
}

/// The SLAM front-camera green test (SPEC §5): G > 80, G > R + 15, G > B + 15.
#[inline]
pub fn slam_green(rgb: [u8; 3]) -> bool {
    let [r, g, b] = rgb.map(i32::from);
    g > 80 && g > r + 15 && g > b + 15
}

impl Part {
    /// This part's hit by the ray (unit `d`) nearer than `t_max`: distance and normal.
    #[inline]
    fn ray_hit(
        &self,
        o: &Vector3<f64>,
        d: &Vector3<f64>,
        t_max: f64,
    ) -> Option<(f64, Vector3<f64>)> {
        if !ray_near_sphere(o, d, &self.bc, self.br, t_max) {
            return None;
        }
        match &self.shape {
            Shape::Box { c, r, half } => ray_box(o, d, c, r, half, t_max),
            Shape::Sphere { c, r } => ray_sphere(o, d, c, *r, t_max),
        }
    }
}

impl RenderScene<'_> {
    /// The nearest part of the victims listed in `victims` hit by the ray nearer than
    /// `t_max`: distance, normal, victim index and the part.
    #[inline]
    fn nearest_victim_part(
        &self,
        o: &Vector3<f64>,
        d: &Vector3<f64>,
        victims: &[usize],
        t_max: f64,
    ) -> Option<(f64, Vector3<f64>, usize, &Part)> {
        let mut t_best = t_max;
        let mut best = None;
        for &vi in victims {
            let v = &self.victims[vi];
            if !ray_near_sphere(o, d, &v.center, v.radius, t_best) {
                continue;
            }
            for p in &v.parts {
                if let Some((t, n)) = p.ray_hit(o, d, t_best) {
                    t_best = t;
                    best = Some((t, n, vi, p));
                }
            }
        }
        best
    }

    /// Trace one ray (unit `d`) against the victims listed in `victims` and the solids
    /// listed in `solids` (indices; pass all for a brute-force render) and the floor.
    pub fn trace(
        &self,
        o: &Vector3<f64>,
        d: &Vector3<f64>,
        victims: &[usize],
        solids: &[usize],
    ) -> Option<Hit> {
        let mut t_best = f64::INFINITY;
        let mut best: Option<([f64; 3], Vector3<f64>, Option<usize>)> = None;
        if d.z < 0.0 && o.z > 0.0 {
            t_best = -o.z / d.z;
            best = Some((self.statics.floor_color, Vector3::z(), None));
        }
        for &i in solids {
            let s = &self.statics.solids[i];
            if !s.sphere_hit(o, d, t_best) {
                continue;
            }
            if let Some((t, n)) = s.cast_ray(o, d, t_best) {
                t_best = t;
                best = Some((s.color, n, None));
            }
        }
        if let Some((t, n, vi, p)) = self.nearest_victim_part(o, d, victims, t_best) {
            t_best = t;
            let color = match p.material {
                Material::Shirt if self.tagged[vi] => TAGGED_SHIRT,
                Material::Shirt => self.victims[vi].shirt,
                Material::Skin => SKIN,
                Material::Pants => PANTS,
            };
            best = Some((color, n, Some(vi)));
        }
        best.map(|(c, n, victim)| Hit {
            t: t_best,
            rgb: shade(c, &n),
            victim,
        })
    }
}

impl RenderScene<'_> {
    /// The second half of [`RenderScene::green_at`] and [`RenderScene::green_at_parts`]:
    /// the nearest victim hit (at `t_best`, on `material` with normal `n`, of victim `vi`)
    /// counts only if it is an untagged shirt whose shaded colour passes `test` and
    /// nothing (floor, solids) is strictly nearer along the ray.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn visible_green_shirt(
        &self,
        o: &Vector3<f64>,
        d: &Vector3<f64>,
        t_best: f64,
        material: Material,
        n: &Vector3<f64>,
        vi: usize,
        solids: &[usize],
        test: fn([u8; 3]) -> bool,
    ) -> Option<usize> {
        if material != Material::Shirt || self.tagged[vi] || !test(shade(self.victims[vi].shirt, n))
        {
            return None;
        }
        if d.z < 0.0 && o.z > 0.0 && -o.z / d.z < t_best {
            return None;
        }
        for &i in solids {
            let s = &self.statics.solids[i];
            if s.sphere_hit(o, d, t_best)
                && let Some((t, _)) = s.cast_ray(o, d, t_best)
                && t < t_best
            {
                return None;
            }
        }
        Some(vi)
    }
}

impl RenderScene<'_> {
    /// Is the pixel along this ray green by `test`, and whose shirt is it? Exactly
    /// equivalent to `trace` followed by `test` on a victim hit, but cheaper: only an
    /// untagged shirt can pass either green test, so we first find the nearest victim part;
    /// only if it is an untagged shirt whose shaded colour passes do we look for anything
    /// (floor, solids) strictly nearer that would hide it (ties go to the victim, as in
    /// `trace`).
    #[inline]
    pub fn green_at(
        &self,
        o: &Vector3<f64>,
        d: &Vector3<f64>,
        victims: &[usize],
        solids: &[usize],
        test: fn([u8; 3]) -> bool,
    ) -> Option<usize> {
        let (t, n, vi, p) = self.nearest_victim_part(o, d, victims, f64::INFINITY)?;
        self.visible_green_shirt(o, d, t, p.material, &n, vi, solids, test)
    }
}

impl RenderScene<'_> {
    /// [`RenderScene::green_at`] over an explicit list of candidate victim parts
    /// `(victim, part)` — those that can be hit at all by the rays being traced (culled per
    /// camera update); same answer as `green_at` for such rays.
    #[inline]
    pub fn green_at_parts(
        &self,
        o: &Vector3<f64>,
        d: &Vector3<f64>,
        parts: &[(usize, Part)],
        solids: &[usize],
        test: fn([u8; 3]) -> bool,
    ) -> Option<usize> {
        let mut t_best = f64::INFINITY;
        let mut best: Option<(Material, Vector3<f64>, usize)> = None;
        for (vi, p) in parts {
            if let Some((t, n)) = p.ray_hit(o, d, t_best) {
                t_best = t;
                best = Some((p.material, n, *vi));
            }
        }
        let (material, n, vi) = best?;
        self.visible_green_shirt(o, d, t_best, material, &n, vi, solids, test)
    }
}

/// An image rectangle of pixels, half-open: `x0..x1`, `y0..y1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rect {
    /// First column.
    pub x0: usize,
    /// One past the last column.
    pub x1: usize,
    /// First row.
    pub y0: usize,
    /// One past the last row.
    pub y1: usize,
}

/// A pinhole camera pose: origin and the world directions of image right, image down and
/// the optical axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraPose {
    /// Optical centre.
    pub origin: Vector3<f64>,
    /// Image +u (right).
    pub right: Vector3<f64>,
    /// Image +v (down).
    pub down: Vector3<f64>,
    /// Optical axis.
    pub forward: Vector3<f64>,
}

/// The UAV's downward camera pose for a UAV at `p` with yaw `yaw`: looking straight down
/// (stabilised gimbal), image up = body forward, image right = body right. The optical
/// centre is 0.06 m below the centre of mass (the gimbal hangs under the body).
pub fn down_camera_pose(p: &Vector3<f64>, yaw: f64) -> CameraPose {
    let (s, c) = yaw.sin_cos();
    CameraPose {
        origin: p - Vector3::new(0.0, 0.0, 0.06),
        right: Vector3::new(s, -c, 0.0),
        down: Vector3::new(-c, -s, 0.0),
        forward: Vector3::new(0.0, 0.0, -1.0),
    }
}

/// Reusable per-pixel buffers (no allocation in the hot loop).
#[derive(Debug, Clone, Default)]
pub struct PixelBuffers {
    stamp: u32,
    green: Vec<u32>,
    visited: Vec<u32>,
    victim: Vec<u32>,
    ids: Vec<u32>,
    stack: Vec<u32>,
    rects: Vec<Rect>,
    victims: Vec<usize>,
    solids: Vec<usize>,
}

/// A connected blob of green pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Blob {
    /// Number of pixels.
    pub pixels: u32,
    /// Centroid in pixel coordinates (pixel centres at +0.5).
    pub centroid: [f64; 2],
    /// Touches the image border (centroid biased; the frame detector waits).
    pub on_border: bool,
    /// The victim most of its pixels belong to (renderer ground truth, used for tagging).
    pub victim: usize,
}

/// The most frequent value (the smallest among equals); 0 for an empty list.
fn majority(ids: &mut [u32]) -> usize {
    ids.sort_unstable();
    let (mut best, mut best_n) = (0u32, 0usize);
    let mut k = 0;
    while k < ids.len() {
        let mut e = k;
        while e < ids.len() && ids[e] == ids[k] {
            e += 1;
        }
        if e - k > best_n {
            best = ids[k];
            best_n = e - k;
        }
        k = e;
    }
    best as usize
}

/// The UAV's downward camera (SPEC §4): 400 × 240, hfov 0.7854 rad, rendered at
/// `1/decimation` of that resolution with one ray through the centre of each
/// `decimation × decimation` block (the same angular pixel test on a coarser grid).
#[derive(Debug, Clone)]
pub struct DownCamera {
    /// Rendered width, px.
    pub width: usize,
    /// Rendered height, px.
    pub height: usize,
    /// Focal length at the rendered resolution, px.
    pub focal: f64,
    buf: PixelBuffers,
}

/// Full camera width, px.
pub const DOWN_WIDTH: usize = 400;
/// Full camera height, px.
pub const DOWN_HEIGHT: usize = 240;
/// Horizontal field of view, rad (the spec's 0.7854, kept as written rather than π/4).
#[allow(clippy::approx_constant)]
pub const DOWN_HFOV: f64 = 0.7854;

impl DownCamera {
    /// The camera rendered at `400/decimation × 240/decimation`.
    pub fn new(decimation: usize) -> Self {
        let k = decimation.max(1);
        let width = DOWN_WIDTH / k;
        let height = DOWN_HEIGHT / k;
        let focal = (width as f64 / 2.0) / (DOWN_HFOV / 2.0).tan();
        let n = width * height;
        Self {
            width,
            height,
            focal,
            buf: PixelBuffers {
                green: vec![0; n],
                visited: vec![0; n],
                victim: vec![0; n],
                ..Default::default()
            },
        }
    }

    /// Half extents (along body x, along body y) of the ground footprint at height `h`.
    pub fn footprint_half(&self, h: f64) -> [f64; 2] {
        [
            h * (self.height as f64 / 2.0) / self.focal,
            h * (self.width as f64 / 2.0) / self.focal,
        ]
    }

    /// The unit ray through image point (u, v) (pixel coordinates, centres at +0.5).
    #[inline]
    pub fn ray(&self, pose: &CameraPose, u: f64, v: f64) -> Vector3<f64> {
        let x = (u - self.width as f64 / 2.0) / self.focal;
        let y = (v - self.height as f64 / 2.0) / self.focal;
        (pose.forward + pose.right * x + pose.down * y).normalize()
    }

    /// Conservative pixel rectangle covering a sphere, or `None` if it is out of view.
    fn sphere_rect(&self, pose: &CameraPose, c: &Vector3<f64>, r: f64) -> Option<Rect> {
        let rel = c - pose.origin;
        let s = rel.dot(&pose.forward);
        if s - r <= 1e-6 {
            // Touching or behind the optical centre: a downward camera never has a victim
            // there at flight height; treat conservatively as the whole image.
            if s + r <= 0.0 {
                return None;
            }
            return Some(Rect {
                x0: 0,
                x1: self.width,
                y0: 0,
                y1: self.height,
            });
        }
        let x = rel.dot(&pose.right);
        let y = rel.dot(&pose.down);
        let bound = |a: f64| {
            let lo = ((a - r) / (s - r)).min((a - r) / (s + r));
            let hi = ((a + r) / (s - r)).max((a + r) / (s + r));
            (lo, hi)
        };
        let (xl, xh) = bound(x);
        let (yl, yh) = bound(y);
        let (w, h) = (self.width as f64, self.height as f64);
        let u0 = (xl * self.focal + w / 2.0 - 0.5).floor().max(0.0);
        let u1 = (xh * self.focal + w / 2.0 - 0.5).ceil() + 1.0;
        let v0 = (yl * self.focal + h / 2.0 - 0.5).floor().max(0.0);
        let v1 = (yh * self.focal + h / 2.0 - 0.5).ceil() + 1.0;
        if u1 <= 0.0 || v1 <= 0.0 || u0 >= w || v0 >= h {
            return None;
        }
        Some(Rect {
            x0: u0 as usize,
            x1: (u1.min(w)) as usize,
            y0: v0 as usize,
            y1: (v1.min(h)) as usize,
        })
    }

    /// Is any untagged victim possibly in view? (the cheap per-update test)
    pub fn any_untagged_in_view(&self, pose: &CameraPose, scene: &RenderScene) -> bool {
        scene
            .victims
            .iter()
            .enumerate()
            .any(|(i, v)| !scene.tagged[i] && self.sphere_rect(pose, &v.center, v.radius).is_some())
    }

    fn new_stamp(&mut self) -> u32 {
        self.buf.stamp = self.buf.stamp.wrapping_add(1);
        if self.buf.stamp == 0 {
            self.buf.green.fill(0);
            self.buf.visited.fill(0);
            self.buf.stamp = 1;
        }
        self.buf.stamp
    }

    fn trace_rects(&mut self, pose: &CameraPose, scene: &RenderScene, stamp: u32, brute: bool) {
        let buf = std::mem::take(&mut self.buf);
        let mut buf = buf;
        for r in &buf.rects {
            for y in r.y0..r.y1 {
                for x in r.x0..r.x1 {
                    let i = y * self.width + x;
                    if buf.visited[i] == stamp {
                        continue;
                    }
                    buf.visited[i] = stamp;
                    let d = self.ray(pose, x as f64 + 0.5, y as f64 + 0.5);
                    let green = if brute {
                        scene
                            .trace(&pose.origin, &d, &buf.victims, &buf.solids)
                            .and_then(|h| h.victim.filter(|_| uav_green(h.rgb)))
                    } else {
                        scene.green_at(&pose.origin, &d, &buf.victims, &buf.solids, uav_green)
                    };
                    if let Some(v) = green {
                        buf.green[i] = stamp;
                        buf.victim[i] = v as u32;
                    }
                }
            }
        }
        self.buf = buf;
    }

    /// Render the green mask with the fast path; returns `false` (and touches nothing) when
    /// no untagged victim can be in view. The mask is read with [`DownCamera::blobs`].
    pub fn green_mask_fast(&mut self, pose: &CameraPose, scene: &RenderScene) -> bool {
        self.buf.rects.clear();
        for (i, v) in scene.victims.iter().enumerate() {
            if scene.tagged[i] {
                continue;
            }
            if let Some(r) = self.sphere_rect(pose, &v.center, v.radius) {
                self.buf.rects.push(r);
            }
        }
        if self.buf.rects.is_empty() {
            return false;
        }
        self.fill_lists(pose, scene);
        let stamp = self.new_stamp();
        self.trace_rects(pose, scene, stamp, false);
        true
    }

    /// Like [`DownCamera::green_mask_fast`], with one more exact shortcut for the `frame`
    /// detector, which waits while a victim's blobs touch the image border: when exactly one
    /// untagged victim can be in view, its pixel rectangle reaches the image border, and the
    /// ground projection of its shirt is smaller than `max_spread` (so all its blobs form one
    /// group for the detector), only the rectangle's pixels on the image border are traced
    /// first; if any is green the detector would report nothing this update, so the rest is
    /// not rendered ([`MaskOutcome::Deferred`]).
    pub fn green_mask_fast_unless_on_border(
        &mut self,
        pose: &CameraPose,
        scene: &RenderScene,
        max_spread: f64,
    ) -> MaskOutcome {
        let mut only = None;
        let mut count = 0;
        for (i, v) in scene.victims.iter().enumerate() {
            if !scene.tagged[i] && self.sphere_rect(pose, &v.center, v.radius).is_some() {
                only = Some(i);
                count += 1;
            }
        }
        if count == 1
            && let Some(vi) = only
            && let Some(r) =
                self.sphere_rect(pose, &scene.victims[vi].center, scene.victims[vi].radius)
            && (r.x0 == 0 || r.y0 == 0 || r.x1 == self.width || r.y1 == self.height)
            && self.shirt_spread(pose, &scene.victims[vi]) < max_spread
        {
            self.fill_lists(pose, scene);
            let (w, h) = (self.width, self.height);
            let mut border = false;
            let mut check = |x: usize, y: usize, cam: &Self| {
                if !border {
                    let d = cam.ray(pose, x as f64 + 0.5, y as f64 + 0.5);
                    border = scene
                        .green_at(
                            &pose.origin,
                            &d,
                            &cam.buf.victims,
                            &cam.buf.solids,
                            uav_green,
                        )
                        .is_some();
                }
            };
            for y in r.y0..r.y1 {
                if r.x0 == 0 {
                    check(0, y, self);
                }
                if r.x1 == w {
                    check(w - 1, y, self);
                }
            }
            for x in r.x0..r.x1 {
                if r.y0 == 0 {
                    check(x, 0, self);
                }
                if r.y1 == h {
                    check(x, h - 1, self);
                }
            }
            if border {
                return MaskOutcome::Deferred;
            }
        }
        if self.green_mask_fast(pose, scene) {
            MaskOutcome::Rendered
        } else {
            MaskOutcome::Empty
        }
    }

    /// Upper bound of the distance between the ground points of any two image points on
    /// the victim's shirt: the shirt sphere's diameter, magnified by the perspective of its
    /// highest point and by the obliquity at the image corner (1 / cos²).
    fn shirt_spread(&self, pose: &CameraPose, v: &VictimModel) -> f64 {
        let h = pose.origin.z;
        let top = v.shirt_center.z + v.shirt_radius;
        if h - top <= 1e-6 {
            return f64::INFINITY;
        }
        let half_diag = ((self.width as f64).powi(2) + (self.height as f64).powi(2)).sqrt() / 2.0;
        let tan2 = (half_diag / self.focal).powi(2);
        2.0 * v.shirt_radius * h / (h - top) * (1.0 + tan2)
    }

    fn fill_lists(&mut self, pose: &CameraPose, scene: &RenderScene) {
        self.buf.victims.clear();
        for (i, v) in scene.victims.iter().enumerate() {
            if self.sphere_rect(pose, &v.center, v.radius).is_some() {
                self.buf.victims.push(i);
            }
        }
        self.buf.solids.clear();
        for (i, s) in scene.statics.solids.iter().enumerate() {
            if self.sphere_rect(pose, &s.center, s.radius).is_some() {
                self.buf.solids.push(i);
            }
        }
    }

    /// Render the green mask by brute force: every pixel against everything.
    pub fn green_mask_brute(&mut self, pose: &CameraPose, scene: &RenderScene) {
        self.buf.rects.clear();
        self.buf.rects.push(Rect {
            x0: 0,
            x1: self.width,
            y0: 0,
            y1: self.height,
        });
        self.buf.victims.clear();
        self.buf.victims.extend(0..scene.victims.len());
        self.buf.solids.clear();
        self.buf.solids.extend(0..scene.statics.solids.len());
        let stamp = self.new_stamp();
        self.trace_rects(pose, scene, stamp, true);
    }

    /// Is pixel (x, y) green in the last rendered mask?
    pub fn is_green(&self, x: usize, y: usize) -> bool {
        self.buf.green[y * self.width + x] == self.buf.stamp
    }

    /// Connected (4-neighbour) blobs of the last rendered mask, appended to `out`.
    pub fn blobs(&mut self, out: &mut Vec<Blob>) {
        let stamp = self.buf.stamp;
        // `visited` is reused: mark labelled pixels with !stamp.
        let mark = !stamp;
        let (w, h) = (self.width, self.height);
        let mut stack = std::mem::take(&mut self.buf.stack);
        for ri in 0..self.buf.rects.len() {
            let r = self.buf.rects[ri];
            for y in r.y0..r.y1 {
                for x in r.x0..r.x1 {
                    let i = y * w + x;
                    if self.buf.green[i] != stamp || self.buf.visited[i] == mark {
                        continue;
                    }
                    let mut ids = std::mem::take(&mut self.buf.ids);
                    ids.clear();
                    let (mut n, mut sx, mut sy, mut border) = (0u32, 0.0, 0.0, false);
                    self.buf.visited[i] = mark;
                    stack.clear();
                    stack.push(i as u32);
                    while let Some(j) = stack.pop() {
                        let j = j as usize;
                        let (px, py) = (j % w, j / w);
                        n += 1;
                        sx += px as f64 + 0.5;
                        sy += py as f64 + 0.5;
                        ids.push(self.buf.victim[j]);
                        border |= px == 0 || py == 0 || px + 1 == w || py + 1 == h;
                        let mut push = |k: usize, stack: &mut Vec<u32>| {
                            if self.buf.green[k] == stamp && self.buf.visited[k] != mark {
                                self.buf.visited[k] = mark;
                                stack.push(k as u32);
                            }
                        };
                        if px > 0 {
                            push(j - 1, &mut stack);
                        }
                        if px + 1 < w {
                            push(j + 1, &mut stack);
                        }
                        if py > 0 {
                            push(j - w, &mut stack);
                        }
                        if py + 1 < h {
                            push(j + w, &mut stack);
                        }
                    }
                    let victim = majority(&mut ids);
                    self.buf.ids = ids;
                    out.push(Blob {
                        pixels: n,
                        centroid: [sx / n as f64, sy / n as f64],
                        on_border: border,
                        victim,
                    });
                }
            }
        }
        self.buf.stack = stack;
    }

    /// Ground point (z = 0) seen at image point (u, v), if the ray goes down.
    pub fn ground_point(&self, pose: &CameraPose, u: f64, v: f64) -> Option<[f64; 2]> {
        let d = self.ray(pose, u, v);
        if d.z >= 0.0 {
            return None;
        }
        let t = -pose.origin.z / d.z;
        let p = pose.origin + d * t;
        Some([p.x, p.y])
    }
}

/// SLAM front camera (SPEC §5): body offset, field of view, reference resolution.
pub const FRONT_OFFSET: [f64; 3] = [0.058, 0.0, 0.037];
/// Horizontal field of view, rad.
pub const FRONT_HFOV: f64 = 0.9948;
/// Reference width, px.
pub const FRONT_WIDTH: usize = 960;
/// Fewest green samples that are more than 10 % of the window.
pub const SEEN_MIN: usize = FRONT_SAMPLES * FRONT_SAMPLES / 10 + 1;
/// Window side at the reference resolution, px.
pub const FRONT_WINDOW: usize = 31;
/// Rays per side we sample the window with: the same angular window (31 reference pixels
/// wide) sampled on an 11 × 11 grid of cell centres, i.e. rendering at 11/31 of the
/// reference resolution (≈ 340 px wide instead of 960), as SPEC §5 allows.
pub const FRONT_SAMPLES: usize = 11;
/// Roll of the reference camera about its optical axis, rad.
pub const FRONT_ROLL: f64 = 0.15;

/// The UGV's front camera, reduced to the SLAM detector's centred window (31 × 31
/// reference pixels of 960 over 0.9948 rad), sampled with [`FRONT_SAMPLES`]² rays, with
/// the reference's 0.15 rad roll about the optical axis.
#[derive(Debug, Clone)]
pub struct FrontCamera {
    /// Focal length, px.
    pub focal: f64,
    /// Half-angle of a cone that contains the whole window, rad.
    cone: f64,
    victims: Vec<usize>,
    solids: Vec<usize>,
    parts: Vec<(usize, Part)>,
}

impl Default for FrontCamera {
    fn default() -> Self {
        Self::new()
    }
}

impl FrontCamera {
    /// The camera.
    pub fn new() -> Self {
        let focal = (FRONT_WIDTH as f64 / 2.0) / (FRONT_HFOV / 2.0).tan();
        let h = FRONT_WINDOW as f64 / 2.0;
        let cone = (h * std::f64::consts::SQRT_2 / focal).atan() * 1.01;
        debug_assert!(cone < 0.1);
        Self {
            focal,
            cone,
            victims: Vec::new(),
            solids: Vec::new(),
            parts: Vec::new(),
        }
    }

    /// The camera pose for a UGV at `position` with `heading` (body centre at half its
    /// height above the floor).
    pub fn pose(&self, position: [f64; 2], heading: f64) -> CameraPose {
        let (s, c) = heading.sin_cos();
        let fwd = Vector3::new(c, s, 0.0);
        let left = Vector3::new(-s, c, 0.0);
        let up = Vector3::z();
        let z = crate::world::UGV_SIZE[2] / 2.0 + FRONT_OFFSET[2];
        let origin = Vector3::new(
            position[0] + c * FRONT_OFFSET[0] - s * FRONT_OFFSET[1],
            position[1] + s * FRONT_OFFSET[0] + c * FRONT_OFFSET[1],
            z,
        );
        // Image right = −left, image down = −up, then rolled about the optical axis.
        let (sr, cr) = FRONT_ROLL.sin_cos();
        let right0 = -left;
        let down0 = -up;
        CameraPose {
            origin,
            right: right0 * cr + down0 * sr,
            down: -right0 * sr + down0 * cr,
            forward: fwd,
        }
    }

    fn sphere_in_cone(&self, pose: &CameraPose, c: &Vector3<f64>, r: f64) -> bool {
        let d = c - pose.origin;
        let s = d.dot(&pose.forward);
        if s < -r {
            return false;
        }
        let q = (d - pose.forward * s).norm();
        // Conservative sphere–cone test.
        q <= s.max(0.0) * self.cone.tan() + r / self.cone.cos()
    }

    // Private helper shared by the fast, threshold and brute-force paths.
    #[allow(clippy::too_many_arguments)]
    fn window_count(
        &self,
        pose: &CameraPose,
        scene: &RenderScene,
        victims: &[usize],
        solids: &[usize],
        parts: Option<&[(usize, Part)]>,
        rect: [usize; 4],
        stop: Option<usize>,
    ) -> usize {
        let w = FRONT_WINDOW as f64;
        let cell = w / FRONT_SAMPLES as f64;
        let mut n = 0;
        let mut left = (rect[1] - rect[0]) * (rect[3] - rect[2]);
        for j in rect[2]..rect[3] {
            for i in rect[0]..rect[1] {
                // Early exits when only the threshold matters: reached, or out of reach.
                if let Some(k) = stop
                    && (n >= k || n + left < k)
                {
                    return n;
                }
                left -= 1;
                let x = ((i as f64 + 0.5) * cell - w / 2.0) / self.focal;
                let y = ((j as f64 + 0.5) * cell - w / 2.0) / self.focal;
                let d = (pose.forward + pose.right * x + pose.down * y).normalize();
                let green = match parts {
                    None => scene
                        .trace(&pose.origin, &d, victims, solids)
                        .is_some_and(|h| h.victim.is_some() && slam_green(h.rgb)),
                    Some(parts) => scene
                        .green_at_parts(&pose.origin, &d, parts, solids, slam_green)
                        .is_some(),
                };
                n += green as usize;
            }
        }
        n
    }

    /// Number of green pixels in the window, fast path (0 without tracing when no victim
    /// can be in the window).
    pub fn green_count_fast(&mut self, pose: &CameraPose, scene: &RenderScene) -> usize {
        self.fast(pose, scene, None)
    }

    /// The SLAM detector's answer (more than 10 % green), fast path with early exits;
    /// equal to `sees_victim(green_count_brute(..))`.
    pub fn sees_victim_fast(&mut self, pose: &CameraPose, scene: &RenderScene) -> bool {
        self.fast(pose, scene, Some(SEEN_MIN)) >= SEEN_MIN
    }

    fn fast(&mut self, pose: &CameraPose, scene: &RenderScene, stop: Option<usize>) -> usize {
        let mut victims = std::mem::take(&mut self.victims);
        victims.clear();
        for (i, v) in scene.victims.iter().enumerate() {
            if !scene.tagged[i] && self.sphere_in_cone(pose, &v.center, v.radius) {
                victims.push(i);
            }
        }
        let mut n = 0;
        // Samples outside every untagged victim's projected bounding sphere cannot be green.
        let mut rect = [FRONT_SAMPLES, 0, FRONT_SAMPLES, 0];
        for &i in &victims {
            let v = &scene.victims[i];
            let r = self.sample_rect(pose, &v.center, v.radius);
            rect = [
                rect[0].min(r[0]),
                rect[1].max(r[1]),
                rect[2].min(r[2]),
                rect[3].max(r[3]),
            ];
        }
        if !victims.is_empty() && rect[0] < rect[1] && rect[2] < rect[3] {
            // Tagged victims can still occlude.
            victims.clear();
            for (i, v) in scene.victims.iter().enumerate() {
                if self.sphere_in_cone(pose, &v.center, v.radius) {
                    victims.push(i);
                }
            }
            let mut solids = std::mem::take(&mut self.solids);
            solids.clear();
            for (i, s) in scene.statics.solids.iter().enumerate() {
                if self.sphere_in_cone(pose, &s.center, s.radius) {
                    solids.push(i);
                }
            }
            // Only parts whose bounding sphere meets the window cone can be hit.
            let mut parts = std::mem::take(&mut self.parts);
            parts.clear();
            for &vi in &victims {
                for p in &scene.victims[vi].parts {
                    if self.sphere_in_cone(pose, &p.bc, p.br) {
                        parts.push((vi, *p));
                    }
                }
            }
            n = self.window_count(pose, scene, &victims, &solids, Some(&parts), rect, stop);
            self.parts = parts;
            self.solids = solids;
        }
        self.victims = victims;
        n
    }

    /// Number of green pixels in the window, brute force (every ray against everything).
    pub fn green_count_brute(&self, pose: &CameraPose, scene: &RenderScene) -> usize {
        let victims: Vec<usize> = (0..scene.victims.len()).collect();
        let solids: Vec<usize> = (0..scene.statics.solids.len()).collect();
        let all = [0, FRONT_SAMPLES, 0, FRONT_SAMPLES];
        self.window_count(pose, scene, &victims, &solids, None, all, None)
    }

    /// Conservative range of window samples `[i0, i1, j0, j1]` (half-open) whose rays can
    /// pass through the sphere; empty when none can.
    fn sample_rect(&self, pose: &CameraPose, c: &Vector3<f64>, r: f64) -> [usize; 4] {
        let n = FRONT_SAMPLES;
        let rel = c - pose.origin;
        let s = rel.dot(&pose.forward);
        if s - r <= 1e-6 {
            return if s + r <= 0.0 {
                [n, 0, n, 0]
            } else {
                [0, n, 0, n]
            };
        }
        let w = FRONT_WINDOW as f64;
        let cell = w / n as f64;
        let range = |a: f64| {
            let lo = ((a - r) / (s - r)).min((a - r) / (s + r));
            let hi = ((a + r) / (s - r)).max((a + r) / (s + r));
            let i0 = ((lo * self.focal + w / 2.0) / cell - 0.5).floor();
            let i1 = ((hi * self.focal + w / 2.0) / cell - 0.5).ceil() + 1.0;
            (
                i0.clamp(0.0, n as f64) as usize,
                i1.clamp(0.0, n as f64) as usize,
            )
        };
        let (i0, i1) = range(rel.dot(&pose.right));
        let (j0, j1) = range(rel.dot(&pose.down));
        [i0, i1, j0, j1]
    }

    /// The SLAM detector: more than 10 % of the window's samples green.
    pub fn sees_victim(count: usize) -> bool {
        count >= SEEN_MIN
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seen_threshold_is_more_than_ten_percent() {
        assert_eq!(SEEN_MIN, 13); // 13 of 121 = 10.7 %, 12 = 9.9 %
        assert!(FrontCamera::sees_victim(13) && !FrontCamera::sees_victim(12));
    }

    #[test]
    fn blob_owner_is_the_majority_victim() {
        assert_eq!(majority(&mut [3, 1, 3, 2, 3, 1]), 3);
        assert_eq!(majority(&mut [300, 2, 300]), 300);
        assert_eq!(majority(&mut [5, 4]), 4);
        assert_eq!(majority(&mut []), 0);
    }

    #[test]
    fn green_tests_follow_the_spec_thresholds() {
        assert!(uav_green([0, 131, 0]));
        assert!(!uav_green([0, 100, 0])); // G must exceed 100
        assert!(!uav_green([71, 101, 0])); // G − R = 30 is not enough
        assert!(uav_green([70, 101, 70]));
        assert!(slam_green([0, 81, 65]));
        assert!(!slam_green([0, 80, 0]));
        assert!(!slam_green([66, 81, 0]));
    }

    #[test]
    fn shading_is_ambient_plus_lambert() {
        let l = Vector3::from(LIGHT_DIR).normalize();
        // Facing the light: full intensity 1.0 → 0.8·255 = 204.
        assert_eq!(shade([0.0, 0.8, 0.0], &(-l)), [0, 204, 0]);
        // Facing away: ambient only, 0.45·0.8·255 = 91.8 → 92.
        assert_eq!(shade([0.0, 0.8, 0.0], &l), [0, 92, 0]);
        // Skin is never green.
        assert!(!uav_green(shade(SKIN, &(-l))));
    }

    #[test]
    fn ray_box_and_sphere_hit_where_expected() {
        let o = Vector3::new(0.0, 0.0, 2.0);
        let d = Vector3::new(0.0, 0.0, -1.0);
        let (t, n) = ray_box(
            &o,
            &d,
            &Vector3::zeros(),
            &Matrix3::identity(),
            &Vector3::new(0.1, 0.1, 0.5),
            10.0,
        )
        .unwrap();
        assert!((t - 1.5).abs() < 1e-12 && (n - Vector3::z()).norm() < 1e-12);
        let (t, n) = ray_sphere(&o, &d, &Vector3::new(0.0, 0.0, 0.5), 0.25, 10.0).unwrap();
        assert!((t - 1.25).abs() < 1e-12 && (n - Vector3::z()).norm() < 1e-12);
        assert!(ray_sphere(&o, &d, &Vector3::new(0.3, 0.0, 0.5), 0.25, 10.0).is_none());
    }

    #[test]
    fn down_camera_footprint_at_two_metres() {
        let cam = DownCamera::new(1);
        // f = 200 / tan(0.3927) = 482.84 px; half extents h·120/f, h·200/f.
        let [hx, hy] = cam.footprint_half(2.0);
        assert!((hy - 2.0 * (DOWN_HFOV / 2.0).tan()).abs() < 1e-4, "{hy}");
        assert!((hx - 2.0 * 120.0 / cam.focal).abs() < 1e-12);
        // The image centre looks straight down.
        let pose = down_camera_pose(&Vector3::new(1.0, 2.0, 2.0), 0.3);
        let g = cam.ground_point(&pose, 200.0, 120.0).unwrap();
        assert!((g[0] - 1.0).abs() < 1e-12 && (g[1] - 2.0).abs() < 1e-12);
        // Image up is body forward: a point above the centre lies ahead along the yaw.
        let g = cam.ground_point(&pose, 200.0, 0.0).unwrap();
        let ahead = (g[0] - 1.0) * 0.3f64.cos() + (g[1] - 2.0) * 0.3f64.sin();
        assert!((ahead - 1.94 * 120.0 / cam.focal).abs() < 1e-9, "{ahead}");
    }
}
