//! The front camera's whole image for the `explorer` controller (issue #25): green blobs
//! anywhere in the 960 × 540 image (the SLAM detector's colour rule, not its centre
//! window), and per image column where the floor ends (appearance-based floor
//! segmentation: the floor's colour differs from every obstacle's).
//!
//! What a controller gets is image geometry only — a blob's size in reference pixels, its
//! mean column and row and its lowest row; a column's floor range — which it turns into
//! bearings and ground points with the camera's calibration ([`FrontView::pixel_ray`]).
//! The victim a blob belongs to is renderer ground truth, for the record only (docs/model.md §6.2).
//!
//! # Choices
//! - A blob is the green pixels of one victim's shirt (pixels are sampled inside the
//!   shirt's projected bounding sphere, as `spotting: ranged` does; two victims' blobs
//!   overlapping in the image are kept apart, which a connected-component pass would
//!   merge — rare with victims ≥ 0.6 m apart). The sampling step is at least
//!   [`RANGED_DECIMATION`] pixels and grows so that a blob is sampled on at most
//!   [`BLOB_SAMPLES`]² rays: each green sample stands for step² reference pixels.
//! - The floor range of a column is where a horizontal ray 2 cm above the floor, along the
//!   column's bearing from the lens, meets a rock, box or wall: an obstacle standing on the
//!   floor hides the floor behind it from a lens 3.7 cm up, and the lowest obstacle pixel
//!   of that column is where it stands. The take-off pad floats above that ray, as it does
//!   above the floor the robot drives under.

use nalgebra::Vector3;

use super::*;

/// Image columns whose floor range is measured, evenly spaced over the horizontal field of
/// view (0.025 rad apart: one 5 cm cell at 2 m).
pub const VIEW_COLUMNS: usize = 41;
/// Most samples along a blob's longer side.
pub const BLOB_SAMPLES: usize = 12;
/// Height of the floor-range rays above the floor, m.
pub const FLOOR_RAY_HEIGHT: f64 = 0.02;

/// One green blob of the whole front image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImageBlob {
    /// Green area, reference pixels.
    pub px: f64,
    /// Mean column of its green pixels, px (0 = left edge).
    pub u: f64,
    /// Mean row, px (0 = top).
    pub v: f64,
    /// Lowest row (largest v) of its green samples' centres, px.
    pub v_low: f64,
    /// The victim it shows (renderer ground truth; never for a controller).
    pub owner: usize,
}

/// The whole front image, reduced to what the explorer reads, with reusable buffers.
#[derive(Debug, Clone)]
pub struct FrontView {
    /// Focal length, px.
    pub focal: f64,
    solids: Vec<usize>,
    noise: Option<FrameNoise>,
    /// The solids a look's floor-range rays can meet (reused).
    near: Vec<usize>,
    /// The scene index's candidates for a cull (reused).
    candidates: Vec<u32>,
    /// The heading of the last [`FrontView::floor_ranges`] and its columns' directions
    /// `[cos, sin]` of heading + bearing, for a map update at the same heading.
    dirs_heading: f64,
    dirs: [[f64; 2]; VIEW_COLUMNS],
}

impl Default for FrontView {
    fn default() -> Self {
        Self::new()
    }
}

impl FrontView {
    /// The camera (the reference's intrinsics: 960 × 540 over 0.9948 rad).
    pub fn new() -> Self {
        Self {
            focal: (FRONT_WIDTH as f64 / 2.0) / (FRONT_HFOV / 2.0).tan(),
            solids: Vec::with_capacity(64),
            noise: None,
            near: Vec::with_capacity(64),
            candidates: Vec::with_capacity(256),
            dirs_heading: f64::NAN,
            dirs: [[0.0; 2]; VIEW_COLUMNS],
        }
    }

    /// The pixel noise of the frames looked at from now on (`None`: noise-free).
    pub fn set_noise(&mut self, noise: Option<FrameNoise>) {
        self.noise = noise;
    }

    /// Bearing of column `k` of [`VIEW_COLUMNS`] relative to the heading, rad (positive:
    /// left).
    pub fn column_bearing(k: usize) -> f64 {
        let half = FRONT_HFOV / 2.0;
        half - 2.0 * half * k as f64 / (VIEW_COLUMNS - 1) as f64
    }

    /// The unit direction through pixel (`u`, `v`) of a camera at `pose`.
    pub fn pixel_ray(&self, pose: &CameraPose, u: f64, v: f64) -> Vector3<f64> {
        let (w, h) = (FRONT_WIDTH as f64, FRONT_HEIGHT as f64);
        (pose.forward
            + pose.right * ((u - w / 2.0) / self.focal)
            + pose.down * ((v - h / 2.0) / self.focal))
            .normalize()
    }

    /// The heading of the last floor ranges and each column's `[cos, sin]` of heading plus
    /// bearing there (NaN before any).
    pub fn column_dirs(&self) -> (f64, &[[f64; 2]; VIEW_COLUMNS]) {
        (self.dirs_heading, &self.dirs)
    }

    /// Floor range of every column, m from the lens (at most `max_range`), for a camera
    /// whose lens is at `pose` with the robot's `heading`.
    pub fn floor_ranges(
        &mut self,
        scene: &StaticScene,
        pose: &CameraPose,
        heading: f64,
        max_range: f64,
        out: &mut [f64; VIEW_COLUMNS],
    ) {
        let o = Vector3::new(pose.origin.x, pose.origin.y, FLOOR_RAY_HEIGHT);
        // Cull once per look the solids no column's ray can come near: a bounding sphere
        // farther than the rays' reach, or wholly behind the lens (every column looks
        // ahead, within the field of view), fails each ray's sphere test, so casting
        // against the rest in the same order gives the same hits. A micrometre of margin
        // covers rounding.
        for (k, d) in self.dirs.iter_mut().enumerate() {
            let (s, c) = (heading + Self::column_bearing(k)).sin_cos();
            *d = [c, s];
        }
        self.dirs_heading = heading;
        // The middle column's direction: every column's is within half the field of view
        // of it.
        let [ax, ay] = self.dirs[VIEW_COLUMNS / 2];
        let ahead = Vector3::new(ax, ay, 0.0);
        self.near.clear();
        // Only the index's candidates within the rays' reach can pass (the same ones, in
        // order).
        scene.index.near(
            scene.solids.len(),
            [o.x, o.y],
            max_range,
            &mut self.candidates,
        );
        for &i in &self.candidates {
            let (i, s) = (i as usize, &scene.solids[i as usize]);
            let oc = s.center - o;
            let reach = max_range + s.radius + 1e-6;
            if oc.norm_squared() > reach * reach || oc.dot(&ahead) < -(s.radius + 1e-6) {
                continue;
            }
            self.near.push(i);
        }
        // Four columns at a time (the IR cones' four-lane cast, bit for bit each ray's
        // `cast_ray`): each ray's nearest hit so far, solid by solid in order, is
        // `cast_solids`' answer; its range is where its last hit left the limit.
        let dirs = self.dirs.map(|[c, s]| Vector3::new(c, s, 0.0));
        for k0 in (0..VIEW_COLUMNS).step_by(4) {
            let lanes = (VIEW_COLUMNS - k0).min(4);
            let quad: [Vector3<f64>; 4] = std::array::from_fn(|j| dirs[k0 + j.min(lanes - 1)]);
            let mut limit = [max_range; 4];
            for &i in &self.near {
                let s = &scene.solids[i];
                let live: [bool; 4] =
                    std::array::from_fn(|j| j < lanes && s.sphere_hit(&o, &quad[j], limit[j]));
                if !live.iter().any(|&l| l) {
                    continue;
                }
                for (j, hit) in s
                    .cast_rays_from(&o, &quad, live, limit)
                    .into_iter()
                    .enumerate()
                {
                    if let Some(t) = hit {
                        limit[j] = t;
                    }
                }
            }
            out[k0..k0 + lanes].copy_from_slice(&limit[..lanes]);
        }
    }

    /// Green blobs of at least `min_px` reference pixels in the image of a camera at
    /// `pose`, appended to `out` (cleared first).
    pub fn blobs(
        &mut self,
        pose: &CameraPose,
        scene: &RenderScene,
        min_px: f64,
        out: &mut Vec<ImageBlob>,
    ) {
        out.clear();
        let (w, h) = (FRONT_WIDTH as f64, FRONT_HEIGHT as f64);
        let mut solids = std::mem::take(&mut self.solids);
        for (vi, v) in scene.victims.iter().enumerate() {
            if scene.tagged[vi] {
                continue;
            }
            let rel = v.shirt_center - pose.origin;
            let s = rel.dot(&pose.forward);
            let r = v.shirt_radius;
            if s <= r + 1e-6 {
                continue; // behind or touching the lens: not imaged whole
            }
            // Even fully green, the projected sphere is too small.
            let disc = std::f64::consts::PI * (self.focal * r / (s - r)).powi(2);
            if disc < min_px {
                continue;
            }
            let range = |a: f64, len: f64| {
                let lo = ((a - r) / (s - r)).min((a - r) / (s + r));
                let hi = ((a + r) / (s - r)).max((a + r) / (s + r));
                (
                    (lo * self.focal + len / 2.0).clamp(0.0, len),
                    (hi * self.focal + len / 2.0).clamp(0.0, len),
                )
            };
            let (u0, u1) = range(rel.dot(&pose.right), w);
            let (v0, v1) = range(rel.dot(&pose.down), h);
            if u1 - u0 < 1.0 || v1 - v0 < 1.0 {
                continue;
            }
            let step = ((u1 - u0).max(v1 - v0) / BLOB_SAMPLES as f64).max(RANGED_DECIMATION as f64);
            // Solids that can stand between the lens and this shirt.
            solids.clear();
            let len = rel.norm();
            let axis = rel / len;
            // A solid within `radius + r` of the segment is within `len / 2 + radius + r`
            // of its middle: only the index's candidates about it can pass, in order.
            let mid = pose.origin + rel * 0.5;
            let statics = &scene.statics;
            statics.index.near(
                statics.solids.len(),
                [mid.x, mid.y],
                0.5 * len + r,
                &mut self.candidates,
            );
            for &i in &self.candidates {
                let (i, so) = (i as usize, &statics.solids[i as usize]);
                let q = so.center - pose.origin;
                let along = q.dot(&axis).clamp(0.0, len);
                if (q - axis * along).norm() <= so.radius + r {
                    solids.push(i);
                }
            }
            let victims = [vi];
            let (mut n, mut su, mut sv, mut low) = (0usize, 0.0, 0.0, f64::NEG_INFINITY);
            let mut pv = v0 + step / 2.0;
            while pv < v1 {
                let mut pu = u0 + step / 2.0;
                while pu < u1 {
                    let d = self.pixel_ray(pose, pu, pv);
                    let pixel = pv.floor() as u64 * FRONT_WIDTH as u64 + pu.floor() as u64;
                    let noise = self.noise;
                    if scene
                        .green_at(&pose.origin, &d, &victims, &solids, |rgb| {
                            slam_green(noisy(noise, rgb, pixel))
                        })
                        .is_some()
                    {
                        n += 1;
                        su += pu;
                        sv += pv;
                        low = low.max(pv);
                    }
                    pu += step;
                }
                pv += step;
            }
            let px = n as f64 * step * step;
            if n > 0 && px >= min_px {
                out.push(ImageBlob {
                    px,
                    u: su / n as f64,
                    v: sv / n as f64,
                    v_low: low,
                    owner: vi,
                });
            }
        }
        self.solids = solids;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A world with one lying victim (scale 0.25) whose torso centre is `range` m straight
    /// ahead of the lens of a robot at (1, 2) facing +x, body along `yaw`.
    fn lying(range: f64, yaw: f64) -> (CameraPose, crate::world::World, Vec<VictimModel>) {
        let mut s = crate::scenario::builtin("scenario-1").unwrap();
        s.obstacles.clear();
        s.victims.truncate(1);
        let v = &mut s.victims[0];
        v.posture = crate::scenario::Posture::FaceUp;
        v.rotation = crate::scenario::AxisAngle {
            axis: [0.0, 0.0, 1.0],
            angle: yaw,
        };
        v.scale = 0.25;
        v.shirt_color = [0.0, 0.8, 0.0];
        let cam = FrontCamera::new().pose([1.0, 2.0], 0.0);
        v.position = [cam.origin.x + range, 2.0, 0.01];
        let victims = vec![VictimModel::new(v)];
        (cam, crate::world::World::new(&s, false), victims)
    }

    #[test]
    fn column_bearings_span_the_field_of_view() {
        assert!((FrontView::column_bearing(0) - FRONT_HFOV / 2.0).abs() < 1e-12);
        assert!(FrontView::column_bearing(VIEW_COLUMNS / 2).abs() < 1e-12);
        assert!((FrontView::column_bearing(VIEW_COLUMNS - 1) + FRONT_HFOV / 2.0).abs() < 1e-12);
    }

    #[test]
    fn a_lying_victim_is_a_blob_out_to_two_metres_and_is_located_on_the_floor() {
        let mut view = FrontView::new();
        let tagged = [false];
        let mut out = Vec::new();
        for yaw in [0.0, std::f64::consts::FRAC_PI_2] {
            for range in [0.4, 1.0, 2.0] {
                let (pose, world, victims) = lying(range, yaw);
                let scene = RenderScene {
                    statics: &world.scene,
                    victims: &victims,
                    tagged: &tagged,
                };
                view.blobs(&pose, &scene, 100.0, &mut out);
                assert_eq!(out.len(), 1, "range {range} yaw {yaw}");
                let b = out[0];
                assert!(b.px >= 100.0);
                // Centred on the victim's column (the image is rolled 0.15 rad, so the
                // column of a point below the optical axis shifts a little).
                let d = view.pixel_ray(&pose, b.u, b.v);
                assert!(d.y.atan2(d.x).abs() < 0.05, "bearing at {range}");
                // The lowest row's ground point lies near the victim, within the explorer's
                // default range deviation (0.05 m + 25 % of the range: at 2 m one pixel
                // row is 0.12 m of floor).
                let d = view.pixel_ray(&pose, b.u, b.v_low);
                assert!(d.z < 0.0);
                let t = -pose.origin.z / d.z;
                let x = pose.origin.x + t * d.x;
                let err = x - victims[0].center.x;
                assert!(err.abs() < 0.05 + 0.25 * range, "range {range}: err {err}");
            }
        }
    }

    #[test]
    fn floor_range_stops_at_a_wall() {
        let s = crate::scenario::builtin("scenario-1").unwrap();
        let world = crate::world::World::new(&s, false);
        let cam = FrontCamera::new().pose([3.0, 2.0], 0.0);
        let mut out = [0.0; VIEW_COLUMNS];
        FrontView::new().floor_ranges(&world.scene, &cam, 0.0, 3.0, &mut out);
        // the east wall's inner face is at x = 4.03 (docs/model.md §2.1): 4.03 − 3.058 ahead
        let mid = out[VIEW_COLUMNS / 2];
        assert!((mid - (4.03 - cam.origin.x)).abs() < 0.02, "{mid}");
    }
}
