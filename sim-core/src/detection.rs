//! The UAV's three victim detectors (SPEC §4), de-duplication within 0.3 m, and tagging.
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
//! - The tagged victim is the one most of the blob's pixels belong to (the renderer knows);
//!   a detection that de-duplicates onto an earlier report still tags the victim it saw:
//!   the UAV believes it has reported it, so the shirt no longer looks like a new victim.
//! - `center_pixel` uses the ray along the optical axis; the reported position is the
//!   ground point under it (the UAV's GPS x, y when level).
//! - `supervisor` is the reference code's **oracle**: on a centre hit it reports the true
//!   positions of all victims not yet tagged.

use crate::camera::{CameraPose, DownCamera, RenderScene, uav_green};
use crate::mission::Detector;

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
        match self.kind {
            Detector::Frame => self.update_frame(pose, scene, out),
            Detector::CenterPixel => self.update_center(pose, scene, false, out),
            Detector::Supervisor => self.update_center(pose, scene, true, out),
        }
    }

    fn update_frame(&mut self, pose: &CameraPose, scene: &RenderScene, out: &mut Vec<Sighting>) {
        if !self.camera.green_mask_fast(pose, scene) {
            return;
        }
        let mut blobs = std::mem::take(&mut self.blobs);
        blobs.clear();
        self.camera.blobs(&mut blobs);
        for b in &blobs {
            if b.on_border {
                continue;
            }
            let Some(p) = self.camera.ground_point(pose, b.centroid[0], b.centroid[1]) else {
                continue;
            };
            if self.is_duplicate(p) {
                out.push(Sighting {
                    report: None,
                    victim: b.victim,
                });
            } else {
                self.reported.push(p);
                out.push(Sighting {
                    report: Some(p),
                    victim: b.victim,
                });
            }
        }
        self.blobs = blobs;
    }

    fn update_center(
        &mut self,
        pose: &CameraPose,
        scene: &RenderScene,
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
        if !uav_green(hit.rgb) {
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
