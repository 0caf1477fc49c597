//! The UAV's three victim detectors (docs/model.md §3.4), de-duplication within 0.3 m, and tagging.
//!
//! Each camera update (every physics step, 8 ms) a detector looks at the downward
//! camera and returns [`Sighting`]s: a new report (position to radio) and the victim to tag,
//! or a tag alone for a detection that de-duplicates onto an earlier report.
//!
//! # Choices where the spec is silent
//! - `frame` renders at 200 × 120 (half of 400 × 240 each way, one ray through the centre of
//!   each 2 × 2 block: the same pixel test on a coarser grid). A blob that touches the image
//!   border is not reported yet (its centroid would be biased towards the border); with
//!   0.5 m lanes and a ~1.0 × 1.66 m footprint every victim is later fully in view.
//! - Blobs whose projected centroids lie within the de-duplication radius of a larger
//!   blob in the same image are one victim (at 200 × 120 the torso and the two arms are
//!   often separate blobs); the report is the projected pixel-weighted centroid of the
//!   group, and a group with any blob on the border waits.
//! - The tagged victim is the one most of the largest blob's pixels belong to (the renderer knows);
//!   a detection that de-duplicates onto an earlier report still tags the victim it saw:
//!   the UAV believes it has reported it, so the shirt no longer looks like a new victim.
//! - `center_pixel` uses the ray along the optical axis; the reported position is the
//!   ground point under it (the UAV's GPS x, y when level).
//! - `supervisor` is the reference code's **oracle**: on a centre hit it reports the true
//!   positions of all victims not yet tagged.

use crate::camera::{
    CameraPose, DownCamera, FrameNoise, MaskOutcome, PixelNoise, RenderScene, noisy, uav_green,
};
use serde::{Deserialize, Serialize};

/// De-duplication radius, m.
pub const DEDUP_RADIUS: f64 = 0.3;
/// Render decimation of the `frame` detector (2 → 200 × 120).
pub const FRAME_DECIMATION: usize = 2;

/// What one camera update produced for one victim.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sighting {
    /// Position to report (and radio), or `None` when it de-duplicated onto a report.
    pub report: Option<[f64; 2]>,
    /// Victim to tag (shirt → red).
    pub victim: usize,
}

/// A UAV detector with its memory of reported positions.
#[derive(Debug, Clone)]
pub struct UavDetector {
    kind: Detector,
    camera: DownCamera,
    reported: Vec<[f64; 2]>,
    blobs: Vec<crate::camera::Blob>,
    all: Vec<usize>,
    truth: Vec<[f64; 2]>,
    ground: Vec<Option<[f64; 2]>>,
    taken: Vec<bool>,
    brute_force: bool,
    noise: Option<PixelNoise>,
    frames: u64,
}

impl UavDetector {
    /// A detector of the given kind; `truth` holds the victims' true ground positions
    /// (used only by the `supervisor` oracle).
    pub fn new(kind: Detector, truth: Vec<[f64; 2]>) -> Self {
        let dec = match kind {
            Detector::Frame => FRAME_DECIMATION,
            Detector::CenterPixel | Detector::Supervisor => 1,
        };
        Self {
            kind,
            camera: DownCamera::new(dec),
            reported: Vec::new(),
            blobs: Vec::new(),
            all: Vec::new(),
            truth,
            ground: Vec::new(),
            taken: Vec::new(),
            brute_force: false,
            noise: None,
            frames: 0,
        }
    }

    /// The same detector with camera pixel noise from `noise` (`field_noise.camera`;
    /// `None`: noise-free), a new frame every update.
    pub fn with_pixel_noise(self, noise: Option<PixelNoise>) -> Self {
        Self { noise, ..self }
    }

    /// Number the next update's frame `frame` (its pixel noise); each update counts on
    /// from there. Missions never need it; tests comparing two detectors that did not
    /// see the same updates do.
    pub fn set_frame(&mut self, frame: u64) {
        self.frames = frame;
    }

    /// The same detector rendering every pixel against everything each update (the
    /// reference the fast path is tested against; far too slow for missions).
    pub fn new_brute_force(kind: Detector, truth: Vec<[f64; 2]>) -> Self {
        Self {
            brute_force: true,
            ..Self::new(kind, truth)
        }
    }

    /// The camera (for footprints).
    pub fn camera(&self) -> &DownCamera {
        &self.camera
    }

    /// Positions reported so far.
    pub fn reported(&self) -> &[[f64; 2]] {
        &self.reported
    }

    fn is_duplicate(&self, p: [f64; 2]) -> bool {
        self.reported
            .iter()
            .any(|q| (q[0] - p[0]).hypot(q[1] - p[1]) < DEDUP_RADIUS)
    }

    /// One camera update; appends sightings to `out` (the caller tags and radios them).
    pub fn update(&mut self, pose: &CameraPose, scene: &RenderScene, out: &mut Vec<Sighting>) {
        let noise = self.noise.map(|n| n.frame(self.frames));
        self.frames += 1;
        self.camera.set_noise(noise);
        match self.kind {
            Detector::Frame => self.update_frame(pose, scene, out),
            Detector::CenterPixel => self.update_center(pose, scene, noise, false, out),
            Detector::Supervisor => self.update_center(pose, scene, noise, true, out),
        }
    }

    fn update_frame(&mut self, pose: &CameraPose, scene: &RenderScene, out: &mut Vec<Sighting>) {
        if self.brute_force {
            self.camera.green_mask_brute(pose, scene);
        } else {
            match self
                .camera
                .green_mask_fast_unless_on_border(pose, scene, DEDUP_RADIUS)
            {
                MaskOutcome::Empty | MaskOutcome::Deferred => return,
                MaskOutcome::Rendered => {}
            }
        }
        let mut blobs = std::mem::take(&mut self.blobs);
        blobs.clear();
        self.camera.blobs(&mut blobs);
        // Largest first (ties by position, so the order is deterministic).
        blobs.sort_by(|a, b| {
            b.pixels
                .cmp(&a.pixels)
                .then(a.centroid[0].total_cmp(&b.centroid[0]))
                .then(a.centroid[1].total_cmp(&b.centroid[1]))
        });
        let mut ground = std::mem::take(&mut self.ground);
        ground.clear();
        ground.extend(
            blobs
                .iter()
                .map(|b| self.camera.ground_point(pose, b.centroid[0], b.centroid[1])),
        );
        let mut taken = std::mem::take(&mut self.taken);
        taken.clear();
        taken.resize(blobs.len(), false);
        for i in 0..blobs.len() {
            let (true, Some(gi)) = (!taken[i], ground[i]) else {
                continue;
            };
            // One victim per cluster of blobs within the de-duplication radius of the
            // largest (torso and arms are separate blobs at this resolution).
            let (mut n, mut su, mut sv, mut border) = (0.0, 0.0, 0.0, false);
            for j in i..blobs.len() {
                if taken[j] {
                    continue;
                }
                let Some(gj) = ground[j] else { continue };
                if (gj[0] - gi[0]).hypot(gj[1] - gi[1]) < DEDUP_RADIUS {
                    taken[j] = true;
                    let w = blobs[j].pixels as f64;
                    n += w;
                    su += w * blobs[j].centroid[0];
                    sv += w * blobs[j].centroid[1];
                    border |= blobs[j].on_border;
                }
            }
            if border {
                // Partly out of the image: the centroid would be biased. Wait.
                continue;
            }
            let Some(p) = self.camera.ground_point(pose, su / n, sv / n) else {
                continue;
            };
            let report = if self.is_duplicate(p) {
                None
            } else {
                self.reported.push(p);
                Some(p)
            };
            out.push(Sighting {
                report,
                victim: blobs[i].victim,
            });
        }
        self.taken = taken;
        self.ground = ground;
        self.blobs = blobs;
    }

    fn update_center(
        &mut self,
        pose: &CameraPose,
        scene: &RenderScene,
        noise: Option<FrameNoise>,
        oracle: bool,
        out: &mut Vec<Sighting>,
    ) {
        let d = pose.forward;
        // Cheap reject: no untagged victim's bounding sphere on the axis ray.
        let near = scene.victims.iter().enumerate().any(|(i, v)| {
            if scene.tagged[i] {
                return false;
            }
            let oc = v.center - pose.origin;
            let t = oc.dot(&d).max(0.0);
            (oc - d * t).norm_squared() <= v.radius * v.radius
        });
        if !near {
            return;
        }
        if self.all.len() != scene.statics.solids.len().max(scene.victims.len()) {
            self.all = (0..scene.statics.solids.len().max(scene.victims.len())).collect();
        }
        let victims = &self.all[..scene.victims.len()];
        let solids = &self.all[..scene.statics.solids.len()];
        let Some(hit) = scene.trace(&pose.origin, &d, victims, solids) else {
            return;
        };
        let Some(v) = hit.victim else { return };
        // The centre pixel of the full-resolution image, with this frame's noise.
        let centre = (self.camera.height / 2 * self.camera.width + self.camera.width / 2) as u64;
        if !uav_green(noisy(noise, hit.rgb, centre)) {
            return;
        }
        if oracle {
            for i in 0..scene.victims.len() {
                if scene.tagged[i] {
                    continue;
                }
                let p = self.truth[i];
                let report = if self.is_duplicate(p) {
                    None
                } else {
                    self.reported.push(p);
                    Some(p)
                };
                out.push(Sighting { report, victim: i });
            }
        } else {
            let p = [pose.origin.x, pose.origin.y];
            let report = if self.is_duplicate(p) {
                None
            } else {
                self.reported.push(p);
                Some(p)
            };
            out.push(Sighting { report, victim: v });
        }
    }
}

/// UAV victim detector (docs/model.md §3.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Detector {
    /// Every pixel, connected blobs, centroid projected to the ground (default).
    #[default]
    Frame,
    /// The study's description: only the centre pixel.
    CenterPixel,
    /// The reference code's oracle: true positions of all unreported victims on any hit.
    Supervisor,
}

snake_enum!(Detector { Frame => "frame", CenterPixel => "center_pixel", Supervisor => "supervisor" });

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::{VictimModel, down_camera_pose};
    use crate::scenario::{AxisAngle, Posture, Victim};
    use crate::world::StaticScene;
    use nalgebra::Vector3;

    fn victim(x: f64, y: f64) -> Victim {
        Victim {
            id: format!("v{x}"),
            posture: Posture::FaceUp,
            position: [x, y, 0.01],
            rotation: AxisAngle {
                axis: [0.0, 0.0, 1.0],
                angle: 0.0,
            },
            scale: 0.25,
            shirt_color: [0.0, 0.8, 0.0],
        }
    }

    fn empty_scene() -> StaticScene {
        StaticScene::indexed(Vec::new(), crate::world::FLOOR_COLOR)
    }

    fn look(
        det: &mut UavDetector,
        models: &[VictimModel],
        tagged: &[bool],
        p: [f64; 3],
    ) -> Vec<Sighting> {
        let statics = empty_scene();
        let scene = RenderScene {
            statics: &statics,
            victims: models,
            tagged,
        };
        let mut out = Vec::new();
        det.update(&down_camera_pose(&Vector3::from(p), 0.0), &scene, &mut out);
        out
    }

    #[test]
    fn frame_reports_the_blob_centroid_once_and_dedups() {
        let models = [VictimModel::new(&victim(1.0, 1.0))];
        let mut det = UavDetector::new(Detector::Frame, vec![[1.0, 1.0]]);
        // Straight above, 0.3 m off-centre: the whole shirt is in view.
        let out = look(&mut det, &models, &[false], [1.3, 1.1, 2.06]);
        assert_eq!(out.len(), 1);
        let p = out[0].report.unwrap();
        // Torso centre is at the victim origin; arms are symmetric: centroid ≈ (1, 1).
        assert!((p[0] - 1.0).hypot(p[1] - 1.0) < 0.03, "{p:?}");
        assert_eq!(out[0].victim, 0);
        // Not yet tagged (the mission tags): a second look de-duplicates, tag only.
        let out = look(&mut det, &models, &[false], [1.25, 1.05, 2.06]);
        assert_eq!(
            out,
            vec![Sighting {
                report: None,
                victim: 0
            }]
        );
        // Tagged: nothing green any more.
        assert!(look(&mut det, &models, &[true], [1.25, 1.05, 2.06]).is_empty());
    }

    #[test]
    fn frame_waits_while_the_blob_touches_the_border() {
        let models = [VictimModel::new(&victim(1.0, 1.0))];
        let mut det = UavDetector::new(Detector::Frame, vec![[1.0, 1.0]]);
        // Footprint half-height along x is ≈ 0.48 m at 1.94 m: the victim straddles the
        // image's bottom edge (behind the UAV).
        assert!(look(&mut det, &models, &[false], [1.5, 1.0, 2.0]).is_empty());
        assert!(det.reported().is_empty());
    }

    #[test]
    fn center_pixel_reports_the_point_under_the_camera() {
        let models = [VictimModel::new(&victim(1.0, 1.0))];
        let mut det = UavDetector::new(Detector::CenterPixel, vec![[1.0, 1.0]]);
        // Off the shirt: nothing.
        assert!(look(&mut det, &models, &[false], [1.2, 1.0, 2.0]).is_empty());
        // Over the torso (0.075 × 0.125 m), 2 cm off its centre.
        let out = look(&mut det, &models, &[false], [1.02, 0.99, 2.0]);
        assert_eq!(out.len(), 1);
        assert_eq!(out[0].report, Some([1.02, 0.99]));
    }

    #[test]
    fn supervisor_reports_every_untagged_victim_at_its_true_position() {
        let models = [
            VictimModel::new(&victim(1.0, 1.0)),
            VictimModel::new(&victim(3.0, 2.0)),
            VictimModel::new(&victim(2.0, 3.0)),
        ];
        let truth = vec![[1.0, 1.0], [3.0, 2.0], [2.0, 3.0]];
        let mut det = UavDetector::new(Detector::Supervisor, truth);
        let out = look(&mut det, &models, &[false, true, false], [1.0, 1.0, 2.0]);
        let reports: Vec<_> = out.iter().map(|s| (s.victim, s.report)).collect();
        assert_eq!(reports, vec![(0, Some([1.0, 1.0])), (2, Some([2.0, 3.0]))]);
    }

    #[test]
    fn dedup_radius_is_point_three_metres() {
        let mut det = UavDetector::new(Detector::CenterPixel, vec![]);
        det.reported.push([1.0, 1.0]);
        assert!(det.is_duplicate([1.29, 1.0]));
        assert!(!det.is_duplicate([1.0, 1.31]));
    }
}
