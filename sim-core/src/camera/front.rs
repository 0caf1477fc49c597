//! The SLAM UGV's front camera (docs/model.md §5.3), reduced to the detector's centred window: the
//! pose from the UGV frame, the >10 % green test with its exact fast path, and which victim
//! fills the window.

use nalgebra::Vector3;

use super::*;

/// SLAM front camera (docs/model.md §5.3): mount in the UGV frame (origin on the floor under
/// the body's centre), so 0.037 m above the floor.
pub const FRONT_OFFSET: [f64; 3] = [0.058, 0.0, 0.037];
/// Horizontal field of view, rad.
pub const FRONT_HFOV: f64 = 0.9948;
/// Reference width, px.
pub const FRONT_WIDTH: usize = 960;
/// Reference height, px.
pub const FRONT_HEIGHT: usize = 540;
/// The `spotting: ranged` estimate samples the reference image every this many pixels.
pub const RANGED_DECIMATION: usize = 4;
/// Fewest green samples that are more than 10 % of the window.
pub const SEEN_MIN: usize = FRONT_SAMPLES * FRONT_SAMPLES / 10 + 1;
/// Window side at the reference resolution, px.
pub const FRONT_WINDOW: usize = 31;
/// Rays per side we sample the window with: the same angular window (31 reference pixels
/// wide) sampled on an 11 × 11 grid of cell centres, i.e. rendering at 11/31 of the
/// reference resolution (≈ 340 px wide instead of 960; docs/model.md §5.3).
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
    /// Owners of the green samples of the last tallied look (reused, no allocation).
    ids: Vec<u32>,
    noise: Option<FrameNoise>,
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
            ids: Vec::with_capacity(FRONT_SAMPLES * FRONT_SAMPLES),
            noise: None,
        }
    }

    /// The pixel noise of the frames looked at from now on (`None`: noise-free).
    pub fn set_noise(&mut self, noise: Option<FrameNoise>) {
        self.noise = noise;
    }

    /// Is this colour of the reference image's pixel at (`u`, `v`) (pixel coordinates,
    /// centres at +0.5) green to the SLAM test, with the frame's noise?
    #[inline]
    fn green(&self, rgb: [u8; 3], u: f64, v: f64) -> bool {
        let pixel = v.floor() as u64 * FRONT_WIDTH as u64 + u.floor() as u64;
        slam_green(noisy(self.noise, rgb, pixel))
    }

    /// The camera pose for a UGV at `position` with `heading`: [`FRONT_OFFSET`] in the UGV
    /// frame, whose origin is on the floor, so the lens is 0.037 m above the floor
    /// (docs/model.md §5.3).
    pub fn pose(&self, position: [f64; 2], heading: f64) -> CameraPose {
        let (s, c) = heading.sin_cos();
        let fwd = Vector3::new(c, s, 0.0);
        let left = Vector3::new(-s, c, 0.0);
        let up = Vector3::z();
        let z = FRONT_OFFSET[2];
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
        mut tally: Option<&mut Vec<u32>>,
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
                // The reference pixel this sample falls in (for its noise).
                let (u, v) = (
                    FRONT_WIDTH as f64 / 2.0 + x * self.focal,
                    FRONT_HEIGHT as f64 / 2.0 + y * self.focal,
                );
                let green = match parts {
                    None => scene
                        .trace(&pose.origin, &d, victims, solids)
                        .filter(|h| self.green(h.rgb, u, v))
                        .and_then(|h| h.victim),
                    Some(parts) => scene.green_at_parts(&pose.origin, &d, parts, solids, |rgb| {
                        self.green(rgb, u, v)
                    }),
                };
                if let Some(vi) = green {
                    n += 1;
                    if let Some(t) = tally.as_deref_mut() {
                        t.push(vi as u32);
                    }
                }
            }
        }
        n
    }

    /// Number of green pixels in the window, fast path (0 without tracing when no victim
    /// can be in the window).
    pub fn green_count_fast(&mut self, pose: &CameraPose, scene: &RenderScene) -> usize {
        self.fast(pose, scene, None, false)
    }

    /// The SLAM detector's answer (more than 10 % green), fast path with early exits;
    /// equal to `sees_victim(green_count_brute(..))`.
    pub fn sees_victim_fast(&mut self, pose: &CameraPose, scene: &RenderScene) -> bool {
        self.fast(pose, scene, Some(SEEN_MIN), false) >= SEEN_MIN
    }

    /// The detector's answer with its ground truth: `Some(victim)` when more than 10 % of
    /// the window is green, the victim whose pixels fill most of it (the smallest index
    /// among equals); `None` when not seen. The owner is for the record only, never for a
    /// controller (docs/model.md §6.2).
    pub fn look(&mut self, pose: &CameraPose, scene: &RenderScene) -> Option<usize> {
        if !self.sees_victim_fast(pose, scene) {
            return None;
        }
        // `fast` left the victims whose bounding spheres meet the window's cone in
        // `self.victims`: with one of them (the common case) it is the owner.
        if let [only] = self.victims[..] {
            return Some(only);
        }
        self.fast(pose, scene, None, true);
        let mut ids = std::mem::take(&mut self.ids);
        let owner = super::majority(&mut ids);
        ids.clear();
        self.ids = ids;
        Some(owner)
    }

    /// The `spotting: ranged` estimate of where victim `owner` lies on the floor: over the
    /// whole front image (960 × 540 at the reference's 0.9948 rad, sampled every
    /// [`RANGED_DECIMATION`] pixels within the shirt's projected bounding sphere), the
    /// ray through the green pixels' mean column and their lowest row, intersected with
    /// the floor plane z = 0. `None` when no green pixel is visible or that ray does not
    /// point down.
    pub fn ranged_estimate(
        &mut self,
        pose: &CameraPose,
        scene: &RenderScene,
        owner: usize,
    ) -> Option<[f64; 2]> {
        let v = &scene.victims[owner];
        let (w, h) = (FRONT_WIDTH as f64, FRONT_HEIGHT as f64);
        // Green pixels can only lie within the shirt's projected bounding sphere.
        let rel = v.shirt_center - pose.origin;
        let s = rel.dot(&pose.forward);
        let r = v.shirt_radius;
        let full = |len: f64| (0.0, len);
        let range = |a: f64, len: f64| {
            if s - r <= 1e-6 {
                return full(len);
            }
            let lo = ((a - r) / (s - r)).min((a - r) / (s + r));
            let hi = ((a + r) / (s - r)).max((a + r) / (s + r));
            (
                (lo * self.focal + len / 2.0).clamp(0.0, len),
                (hi * self.focal + len / 2.0).clamp(0.0, len),
            )
        };
        let (u0, u1) = range(rel.dot(&pose.right), w);
        let (v0, v1) = range(rel.dot(&pose.down), h);
        let step = RANGED_DECIMATION as f64;
        let victims = [owner];
        let mut solids = std::mem::take(&mut self.solids);
        solids.clear();
        solids.extend(0..scene.statics.solids.len());
        let (mut sum_u, mut count, mut lowest) = (0.0, 0usize, f64::NEG_INFINITY);
        let mut v = (v0 / step).floor() * step + step / 2.0;
        while v < v1 {
            let mut u = (u0 / step).floor() * step + step / 2.0;
            while u < u1 {
                let d = (pose.forward
                    + pose.right * ((u - w / 2.0) / self.focal)
                    + pose.down * ((v - h / 2.0) / self.focal))
                    .normalize();
                if scene
                    .green_at(&pose.origin, &d, &victims, &solids, |rgb| {
                        self.green(rgb, u, v)
                    })
                    .is_some()
                {
                    sum_u += u;
                    count += 1;
                    lowest = lowest.max(v);
                }
                u += step;
            }
            v += step;
        }
        self.solids = solids;
        if count == 0 {
            return None;
        }
        let u = sum_u / count as f64;
        let d = (pose.forward
            + pose.right * ((u - w / 2.0) / self.focal)
            + pose.down * ((lowest - h / 2.0) / self.focal))
            .normalize();
        if d.z >= -1e-9 {
            return None;
        }
        let t = -pose.origin.z / d.z;
        Some([pose.origin.x + t * d.x, pose.origin.y + t * d.y])
    }

    fn fast(
        &mut self,
        pose: &CameraPose,
        scene: &RenderScene,
        stop: Option<usize>,
        tally: bool,
    ) -> usize {
        let mut victims = std::mem::take(&mut self.victims);
        victims.clear();
        // Only an untagged victim's shirt can be green: samples outside every such shirt's
        // projected bounding sphere cannot be (exact, and far tighter than the whole body).
        for (i, v) in scene.victims.iter().enumerate() {
            if !scene.tagged[i] && self.sphere_in_cone(pose, &v.shirt_center, v.shirt_radius) {
                victims.push(i);
            }
        }
        let mut n = 0;
        let mut rect = [FRONT_SAMPLES, 0, FRONT_SAMPLES, 0];
        for &i in &victims {
            let v = &scene.victims[i];
            let r = self.sample_rect(pose, &v.shirt_center, v.shirt_radius);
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
            let mut ids = std::mem::take(&mut self.ids);
            let tally = tally.then_some(&mut ids);
            n = self.window_count(
                pose,
                scene,
                &victims,
                &solids,
                Some(&parts),
                rect,
                stop,
                tally,
            );
            self.ids = ids;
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
        self.window_count(pose, scene, &victims, &solids, None, all, None, None)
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

    /// A lying victim (scale 0.25, body along y) straight ahead of a UGV at (1, 2) facing
    /// +x, at `range` m from the camera to the torso's near face, its origin at height `z`.
    fn lying_ahead(range: f64, z: f64) -> (CameraPose, crate::world::World, Vec<VictimModel>) {
        let mut s = crate::scenario::builtin("scenario-1").unwrap();
        s.obstacles.clear();
        s.victims.truncate(1);
        let v = &mut s.victims[0];
        v.posture = crate::scenario::Posture::FaceUp;
        v.rotation = crate::scenario::AxisAngle {
            axis: [0.0, 0.0, 1.0],
            angle: 0.0,
        };
        v.scale = 0.25;
        v.shirt_color = [0.0, 0.8, 0.0];
        // the near face of the near arm (local x −0.25 ± 0.04, scaled) faces the camera
        let near = 0.25 * (0.25 + 0.04);
        let cam = FrontCamera::new().pose([1.0, 2.0], 0.0);
        v.position = [cam.origin.x + range + near, 2.0, z];
        let victims = vec![VictimModel::new(v)];
        (cam, crate::world::World::new(&s, false), victims)
    }

    #[test]
    fn window_fraction_of_a_lying_victim_at_known_ranges() {
        // f = 480 / tan(0.4974) = 883.0 px, so the 31-px window spans ±0.01755 rad.
        let mut cam = FrontCamera::new();
        let tagged = [false];
        // Origin at z = 0.03 (scenario-1's victim3): the torso spans z 0.01125–0.04875
        // and the near arm 0.02–0.04; 0.6 m away the window covers z 0.037 ± 0.0105 (±0.015
        // at its rolled corners) and y ± 0.015, all on shirt: 121 of 121 samples green.
        let (pose, world, victims) = lying_ahead(0.6, 0.03);
        let scene = RenderScene {
            statics: &world.scene,
            victims: &victims,
            tagged: &tagged,
        };
        assert_eq!(cam.green_count_brute(&pose, &scene), 121);
        assert_eq!(cam.look(&pose, &scene), Some(0));
        // Origin at z = 0.01 (victim2): the shirt's top is at 0.02875, below the lens
        // (0.037 m). 0.3 m away the lowest sample row (0.01596 rad down, 0.0183 at a rolled
        // corner) has sunk only to 0.037 − 0.0183·0.41 = 0.0295 m by the far edge of the
        // far arm (0.41 m): above every shirt surface, so no sample is green.
        let (pose, world, victims) = lying_ahead(0.3, 0.01);
        let scene = RenderScene {
            statics: &world.scene,
            victims: &victims,
            tagged: &tagged,
        };
        assert_eq!(cam.green_count_brute(&pose, &scene), 0, "at 0.3 m");
        assert_eq!(cam.look(&pose, &scene), None);
        // 1.0 m away the three lowest rows (z 0.0210, 0.0242, 0.0274) are on the shirt:
        // about 33 samples, more than 10 % — seen.
        let (pose, world, victims) = lying_ahead(1.0, 0.01);
        let scene = RenderScene {
            statics: &world.scene,
            victims: &victims,
            tagged: &tagged,
        };
        let n = cam.green_count_brute(&pose, &scene);
        assert!((25..=41).contains(&n), "{n} green at 1.0 m");
        assert_eq!(cam.look(&pose, &scene), Some(0));
    }

    #[test]
    fn ranged_estimate_finds_the_victim_on_the_floor() {
        let mut cam = FrontCamera::new();
        let tagged = [false];
        let (pose, world, victims) = lying_ahead(0.6, 0.03);
        let scene = RenderScene {
            statics: &world.scene,
            victims: &victims,
            tagged: &tagged,
        };
        let p = cam.ranged_estimate(&pose, &scene, 0).expect("estimate");
        let truth = [victims[0].center.x, victims[0].center.y];
        // the lowest green row is the shirt's bottom edge near the floor: the estimate
        // lands within a few centimetres of the torso, far closer than 0.15 m ahead of the
        // robot (0.6 m short of the victim)
        let err = (p[0] - truth[0]).hypot(p[1] - truth[1]);
        assert!(err < 0.15, "estimate {p:?} truth {truth:?}");
    }
}
