//! The cameras' fast path (render only where an untagged victim can appear, against the
//! culled scene) gives exactly the brute-force render's green pixels, blobs and SLAM
//! window counts, on many poses over both study scenarios, with and without tags — and
//! with camera pixel noise, on shirts dimmed until their pixels sit at the green tests'
//! thresholds, where the noise decides.
use nalgebra::Vector3;
use sim_core::camera::{
    Blob, DownCamera, FrameNoise, FrontCamera, PixelNoise, RenderScene, VictimModel,
    down_camera_pose,
};
use sim_core::world::World;

/// Both study scenarios, their victims' shirts `shirt` when given.
fn scenes_with(shirt: Option<[f64; 3]>) -> Vec<(sim_core::Scenario, World, Vec<VictimModel>)> {
    ["scenario-1", "scenario-2"]
        .iter()
        .map(|n| {
            let mut s = sim_core::scenario::builtin(n).unwrap();
            if let Some(c) = shirt {
                s.victims.iter_mut().for_each(|v| v.shirt_color = c);
            }
            let w = World::new(&s, false);
            let v = s.victims.iter().map(VictimModel::new).collect();
            (s, w, v)
        })
        .collect()
}

/// A green shirt whose lit top faces render at G ≈ 101 (the UAV test needs G > 100).
const DIM_FOR_UAV: [f64; 3] = [0.0, 0.4, 0.0];
/// A green shirt whose lit top faces render at G ≈ 81 (the SLAM test needs G > 80).
const DIM_FOR_SLAM: [f64; 3] = [0.0, 0.32, 0.0];

fn frame_noise(k: u64) -> FrameNoise {
    PixelNoise::new(5, 1).frame(k)
}

#[test]
fn down_camera_fast_mask_equals_brute_force() {
    down_camera_case(None, None);
}

#[test]
fn down_camera_fast_mask_equals_brute_force_with_pixel_noise() {
    let flipped = down_camera_case(Some(DIM_FOR_UAV), Some(frame_noise));
    assert!(flipped > 100, "the noise flipped only {flipped} pixels");
}

/// Fast against brute force over many poses; with `noise`, also the noise-free brute
/// force, returning how many pixels the noise changed.
fn down_camera_case(shirt: Option<[f64; 3]>, noise: Option<fn(u64) -> FrameNoise>) -> usize {
    let mut fast = DownCamera::new(2);
    let mut brute = DownCamera::new(2);
    let mut clean = DownCamera::new(2);
    let mut flipped = 0;
    let mut poses_with_green = 0;
    let mut poses = 0;
    for (_, w, victims) in scenes_with(shirt) {
        for tag_mask in 0..2u32 {
            let tagged: Vec<bool> = (0..victims.len())
                .map(|i| tag_mask == 1 && i == 0)
                .collect();
            let scene = RenderScene {
                statics: &w.scene,
                victims: &victims,
                tagged: &tagged,
            };
            for (vi, v) in victims.iter().enumerate() {
                for k in 0..9 {
                    let dx = (k % 3) as f64 * 0.45 - 0.45;
                    let dy = (k / 3) as f64 * 0.7 - 0.7;
                    let alt = 1.6 + 0.1 * (k as f64) + 0.05 * vi as f64;
                    let yaw = -0.3 + 0.08 * k as f64;
                    let p = Vector3::new(v.center.x + dx, v.center.y + dy, alt);
                    let pose = down_camera_pose(&p, yaw);
                    poses += 1;
                    let frame = noise.map(|f| f(poses as u64));
                    fast.set_noise(frame);
                    brute.set_noise(frame);
                    let any = fast.green_mask_fast(&pose, &scene);
                    brute.green_mask_brute(&pose, &scene);
                    if noise.is_some() {
                        clean.green_mask_brute(&pose, &scene);
                    }
                    let mut n_brute = 0;
                    for y in 0..brute.height {
                        for x in 0..brute.width {
                            let b = brute.is_green(x, y);
                            let f = any && fast.is_green(x, y);
                            assert_eq!(f, b, "pixel ({x},{y}) at pose {p:?} yaw {yaw}");
                            n_brute += b as usize;
                            flipped += (noise.is_some() && clean.is_green(x, y) != b) as usize;
                        }
                    }
                    if n_brute > 0 {
                        poses_with_green += 1;
                        let (mut bf, mut bb): (Vec<Blob>, Vec<Blob>) = (vec![], vec![]);
                        fast.blobs(&mut bf);
                        brute.blobs(&mut bb);
                        let key = |b: &Blob| (b.centroid[0].to_bits(), b.centroid[1].to_bits());
                        bf.sort_by_key(key);
                        bb.sort_by_key(key);
                        assert_eq!(bf, bb);
                    }
                }
            }
        }
    }
    assert!(poses >= 100);
    assert!(
        poses_with_green > poses / 3,
        "only {poses_with_green} of {poses} poses saw green"
    );
    flipped
}

#[test]
fn front_camera_fast_window_equals_brute_force() {
    front_camera_case(None, None);
}

#[test]
fn front_camera_fast_window_equals_brute_force_with_pixel_noise() {
    let changed = front_camera_case(Some(DIM_FOR_SLAM), Some(frame_noise));
    assert!(
        changed > 10,
        "the noise changed only {changed} window counts"
    );
}

/// Fast against brute force around every victim; with `noise`, returns at how many poses
/// the noise changed the window's green count.
fn front_camera_case(shirt: Option<[f64; 3]>, noise: Option<fn(u64) -> FrameNoise>) -> usize {
    let mut cam = FrontCamera::new();
    let mut seen = 0;
    let mut n = 0;
    let mut changed = 0;
    for (_, w, victims) in scenes_with(shirt) {
        let tagged = vec![false; victims.len()];
        let scene = RenderScene {
            statics: &w.scene,
            victims: &victims,
            tagged: &tagged,
        };
        for v in &victims {
            for k in 0..24 {
                // Around the victim at 0.15–0.6 m, looking at it with a small offset.
                let ang = k as f64 * 0.2618;
                let r = 0.15 + 0.02 * k as f64;
                let pos = [v.center.x - r * ang.cos(), v.center.y - r * ang.sin()];
                let heading = ang + (k % 5) as f64 * 0.03 - 0.06;
                let pose = cam.pose(pos, heading);
                let frame = noise.map(|f| f(n as u64));
                if frame.is_some() {
                    cam.set_noise(None);
                    let clean = cam.green_count_brute(&pose, &scene);
                    cam.set_noise(frame);
                    changed += (clean != cam.green_count_brute(&pose, &scene)) as usize;
                }
                let a = cam.green_count_fast(&pose, &scene);
                let b = cam.green_count_brute(&pose, &scene);
                assert_eq!(a, b, "pose {pos:?} heading {heading}");
                assert_eq!(
                    cam.sees_victim_fast(&pose, &scene),
                    FrontCamera::sees_victim(b)
                );
                n += 1;
                seen += FrontCamera::sees_victim(b) as usize;
            }
        }
        // Far from everything: nothing.
        let pose = cam.pose([0.3, 3.7], 0.0);
        assert_eq!(
            cam.green_count_fast(&pose, &scene),
            cam.green_count_brute(&pose, &scene)
        );
    }
    if shirt.is_none() {
        assert!(seen > 5 && seen < n, "seen {seen} of {n}");
    }
    changed
}

/// Idealised UAV poses along the built-in coverage path at 2 m, every 1 cm, yaw wobbling.
fn path_poses(s: &sim_core::Scenario) -> Vec<(Vector3<f64>, f64)> {
    let wps = s.uav_path();
    let mut out = Vec::new();
    for w in wps.windows(2).skip(1) {
        let (a, b) = (Vector3::from(w[0]), Vector3::from(w[1]));
        let n = ((b - a).norm() / 0.01).ceil() as usize;
        for k in 0..n {
            let p = a + (b - a) * (k as f64 / n as f64);
            out.push((p, 0.02 * ((out.len() as f64) * 0.01).sin()));
        }
    }
    out
}

#[test]
fn frame_detector_fast_equals_brute_force_along_the_coverage_path() {
    frame_detector_case(None, None);
}

#[test]
fn frame_detector_fast_equals_brute_force_with_pixel_noise() {
    frame_detector_case(None, Some(PixelNoise::new(9, 0x100)));
}

fn frame_detector_case(shirt: Option<[f64; 3]>, noise: Option<PixelNoise>) {
    use sim_core::detection::UavDetector;
    let mut compared = 0;
    let mut reports = 0;
    for (s, w, victims) in scenes_with(shirt) {
        let truth: Vec<[f64; 2]> = s
            .victims
            .iter()
            .map(|v| [v.position[0], v.position[1]])
            .collect();
        let mut fast =
            UavDetector::new(sim_core::Detector::Frame, truth.clone()).with_pixel_noise(noise);
        let mut brute =
            UavDetector::new_brute_force(sim_core::Detector::Frame, truth).with_pixel_noise(noise);
        let mut tagged = vec![false; victims.len()];
        let probe = DownCamera::new(2);
        for (k, (p, yaw)) in path_poses(&s).into_iter().enumerate() {
            let pose = down_camera_pose(&p, yaw);
            // The brute-force detector skips updates: both render frame k.
            fast.set_frame(k as u64);
            brute.set_frame(k as u64);
            let (mut a, mut b) = (Vec::new(), Vec::new());
            {
                let scene = RenderScene {
                    statics: &w.scene,
                    victims: &victims,
                    tagged: &tagged,
                };
                fast.update(&pose, &scene, &mut a);
                // The brute-force render only where the culling says a victim may be (the
                // mask test above covers the rest).
                if probe.any_untagged_in_view(&pose, &scene) {
                    brute.update(&pose, &scene, &mut b);
                    compared += 1;
                } else {
                    assert!(a.is_empty());
                    continue;
                }
            }
            assert_eq!(a, b, "at {p:?}");
            for sg in &a {
                tagged[sg.victim] = true;
                reports += sg.report.is_some() as usize;
            }
        }
        assert!(
            tagged.iter().all(|t| *t),
            "not every victim seen in {}",
            s.name
        );
    }
    assert!(compared > 100, "compared {compared}");
    assert_eq!(reports, 6);
}
