//! Ray-cast cameras (docs/model.md §2.4–2.5, §3.4, §5.3): the victims' visual geometry, fixed
//! lighting, the UAV's downward gimbal camera and the UGV's front camera window.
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
//!
//! # Layout
//! - this file: lighting, the victims' visual geometry, ray–primitive hits, the shared
//!   [`RenderScene`] tracer and the green tests;
//! - `down.rs`: the UAV's downward gimbal camera [`DownCamera`] and its blobs;
//! - `front.rs`: the SLAM UGV's front camera window [`FrontCamera`];
//! - `front_view.rs`: the same camera's whole image for the `explorer` controller
//!   [`FrontView`] (green blobs anywhere, and where the floor ends per column).

use nalgebra::{Matrix3, Vector3};

use crate::scenario::{Posture, Victim};
use crate::world::{StaticScene, axis_angle};

mod down;
mod front;
mod front_view;
mod noise;

pub use down::*;
pub use front::*;
pub use front_view::*;
pub use noise::*;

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
    /// Build a victim of docs/model.md §2.4: posture parts, scaled, rotated by the axis-angle,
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

/// The UAV victim test on a pixel (docs/model.md §3.4): G > R + 30, G > B + 30, G > 100.
#[inline]
pub fn uav_green(rgb: [u8; 3]) -> bool {
    let [r, g, b] = rgb.map(i32::from);
    g > r + 30 && g > b + 30 && g > 100
}

/// The SLAM front-camera green test (docs/model.md §5.3): G > 80, G > R + 15, G > B + 15.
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
        test: impl Fn([u8; 3]) -> bool,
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
        test: impl Fn([u8; 3]) -> bool,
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
        test: impl Fn([u8; 3]) -> bool,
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

/// The most frequent value (the smallest among equals); 0 for an empty list.
pub(crate) fn majority(ids: &mut [u32]) -> usize {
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
