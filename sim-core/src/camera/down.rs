//! The UAV's downward camera on a stabilised gimbal (docs/model.md §3.4): pose, rendering of
//! the green mask (fast exact path and brute force), connected blobs and their ground projection.

use nalgebra::Vector3;

use super::*;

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

/// The UAV's downward camera (docs/model.md §3.4): 400 × 240, hfov 0.7854 rad, rendered at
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
    noise: Option<FrameNoise>,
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
            noise: None,
        }
    }

    /// The pixel noise of the frames rendered from now on (`None`: noise-free).
    pub fn set_noise(&mut self, noise: Option<FrameNoise>) {
        self.noise = noise;
    }

    /// Is this colour of pixel `i` green to the UAV's test, with the frame's noise?
    #[inline]
    fn green(&self, rgb: [u8; 3], i: usize) -> bool {
        uav_green(noisy(self.noise, rgb, i as u64))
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
            // Touching or behind the optical centre: a downward camera has no victim there
            // at flight height, but a UAV standing on the floor does. Entirely behind, or
            // entirely outside one side plane of the view frustum: nothing of it is in
            // view; otherwise, conservatively, the whole image.
            if s + r <= 0.0 {
                return None;
            }
            let (tx, ty) = (
                self.width as f64 / (2.0 * self.focal),
                self.height as f64 / (2.0 * self.focal),
            );
            let (x, y) = (rel.dot(&pose.right), rel.dot(&pose.down));
            let outside = |a: f64, t: f64| (a.abs() - t * s) / (1.0 + t * t).sqrt() > r;
            if outside(x, tx) || outside(y, ty) {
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
                            .and_then(|h| h.victim.filter(|_| self.green(h.rgb, i)))
                    } else {
                        scene.green_at(&pose.origin, &d, &buf.victims, &buf.solids, |rgb| {
                            self.green(rgb, i)
                        })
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
                        .green_at(&pose.origin, &d, &cam.buf.victims, &cam.buf.solids, |rgb| {
                            cam.green(rgb, y * w + x)
                        })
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

#[cfg(test)]
mod tests {
    use super::*;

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
