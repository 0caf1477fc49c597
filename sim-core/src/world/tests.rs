use super::*;

fn scenario1() -> Scenario {
    crate::scenario::builtin("scenario-1").expect("built-in scenario-1")
}

/// `cast_rays_from` is `cast_ray` bit for bit, ray by ray: on random hulls (the rocks'
/// kind of solid) and boxes, from origins around and inside them, for random rays and
/// the degenerate ones where its shortcuts could differ — rays through vertices and
/// edges (an entry on a second plane: the exit test's close calls), rays parallel to
/// faces (axis-aligned rays on an axis-aligned box), origins exactly on a face, zero
/// and short ranges, and lanes not cast.
#[test]
fn four_ray_casts_equal_single_casts_bit_for_bit() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
    let unit = |rng: &mut rand_chacha::ChaCha8Rng| loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        if v.norm() > 0.1 && v.norm() <= 1.0 {
            break v.normalize();
        }
    };
    /// A solid, its vertices and points on its edges.
    type Aimed = (ConvexSolid, Vec<Vector3<f64>>, Vec<Vector3<f64>>);
    let mut solids: Vec<Aimed> = Vec::new();
    for i in 0..20 {
        let c = Vector3::new(rng.random_range(0.0..4.0), rng.random_range(0.0..4.0), 0.1);
        // The first with more planes than the fast path holds (it casts one by one).
        let points = if i == 0 { 150 } else { rng.random_range(8..30) };
        let pts: Vec<Vec3> = (0..points)
            .map(|_| v3(c + unit(&mut rng) * rng.random_range(0.05..0.3)))
            .collect();
        let (hv, hi) = rapier3d::parry::transformation::try_convex_hull(&pts).unwrap();
        let verts: Vec<Vector3<f64>> = hv.iter().map(|p| n3(*p)).collect();
        let edges = hi
            .iter()
            .map(|t| (verts[t[0] as usize] + verts[t[1] as usize]) / 2.0)
            .collect();
        let solid = ConvexSolid::from_hull(&verts, &hi, ROCK_COLOR, SolidKind::Rock);
        assert_eq!(
            i == 0,
            solid.planes.len() > 64,
            "{} planes",
            solid.planes.len()
        );
        solids.push((solid, verts, edges));
    }
    for k in 0..6 {
        let yaw = if k == 0 {
            0.0
        } else {
            rng.random_range(-3.0..3.0)
        };
        let c = Vector3::new(1.0 + k as f64 * 0.4, 2.0, 0.15);
        let size = [0.3, 0.2 + 0.05 * k as f64, 0.3];
        let solid = ConvexSolid::from_box(c, yaw, size, BOX_COLOR, SolidKind::Box);
        let r = Rotation3::from_axis_angle(&Vector3::z_axis(), yaw);
        let h = Vector3::new(size[0], size[1], size[2]) / 2.0;
        let corner = |sx: f64, sy: f64, sz: f64| c + r * Vector3::new(sx * h.x, sy * h.y, sz * h.z);
        let signs = [-1.0, 1.0];
        let mut verts = Vec::new();
        let mut edges = Vec::new();
        for sx in signs {
            for sy in signs {
                for sz in signs {
                    verts.push(corner(sx, sy, sz));
                    edges.push(corner(sx, sy, 0.0));
                    edges.push(corner(sx, 0.0, sz));
                    edges.push(corner(0.0, sy, sz));
                }
            }
        }
        solids.push((solid, verts, edges));
    }
    let axes = [
        Vector3::x(),
        -Vector3::x(),
        Vector3::y(),
        -Vector3::y(),
        Vector3::z(),
        -Vector3::z(),
    ];
    let (mut hits, mut cases) = (0, 0);
    for (solid, verts, edges) in &solids {
        for case in 0..3000 {
            let mut o = solid.center + unit(&mut rng) * rng.random_range(0.0..0.8);
            if case % 10 == 0 {
                // Exactly on a face's plane (exact for an axis-aligned box's ±x faces).
                let (n, d) = solid.planes[case / 10 % solid.planes.len()];
                if n == Vector3::x() {
                    o.x = d;
                }
            }
            let dirs: [Vector3<f64>; 4] = std::array::from_fn(|_| {
                let aim = match rng.random_range(0..6) {
                    0 => verts[rng.random_range(0..verts.len())],
                    1 => edges[rng.random_range(0..edges.len())],
                    2 => solid.center,
                    3 => return axes[rng.random_range(0..axes.len())],
                    _ => return unit(&mut rng),
                };
                (aim - o).try_normalize(1e-12).unwrap_or_else(Vector3::x)
            });
            let live: [bool; 4] = std::array::from_fn(|_| rng.random_range(0..8) > 0);
            let t_max: [f64; 4] = std::array::from_fn(|_| match rng.random_range(0..4) {
                0 => 0.0,
                1 => crate::ir::MAX_RANGE,
                _ => rng.random_range(0.0..1.2),
            });
            let four = solid.cast_rays_from(&o, &dirs, live, t_max);
            for j in 0..4 {
                let one = live[j]
                    .then(|| solid.cast_ray(&o, &dirs[j], t_max[j]).map(|(t, _)| t))
                    .flatten();
                assert_eq!(
                    four[j].map(f64::to_bits),
                    one.map(f64::to_bits),
                    "origin {o:?} dir {:?} t_max {}: {:?} vs {:?}",
                    dirs[j],
                    t_max[j],
                    four[j],
                    one
                );
                cases += 1;
                hits += usize::from(one.is_some());
            }
        }
    }
    // Both outcomes are well represented.
    assert!(
        hits > cases / 5 && hits < cases * 4 / 5,
        "{hits} hits of {cases}"
    );
}

/// A world of two UAVs and two UGVs: every robot is its own body, UAVs hold their
/// pose under gravity only with their own wrench, two UGVs driven head-on meet and do
/// not pass through each other (the contact is counted), and robot 0 is the one the
/// index-free methods speak of.
#[test]
fn a_fleet_world_has_a_body_per_robot_and_robots_collide() {
    let s = scenario1();
    let (uavs, _) = crate::scenario::fleet::start_poses(&s, 2, 1).unwrap();
    // Two UGVs 0.3 m apart on a free line, facing each other.
    let y = 1.2;
    let ugvs = vec![
        crate::scenario::Pose2 {
            position: [2.5, y],
            yaw: 0.0,
        },
        crate::scenario::Pose2 {
            position: [2.8, y],
            yaw: std::f64::consts::PI,
        },
    ];
    let mut w = World::with_fleet(&s, &uavs, &ugvs);
    assert_eq!(w.robot_counts(), (2, 2));
    assert_eq!(w.ugv_pose().position, w.ugv_pose_of(0).position);
    assert!(w.uav_state_of(1).is_some() && w.uav_state_of(2).is_none());
    for _ in 0..400 {
        w.drive_ugv_of(0, 0.1, 0.1);
        w.drive_ugv_of(1, 0.1, 0.1);
        w.step();
    }
    let (a, b) = (w.ugv_pose_of(0).position, w.ugv_pose_of(1).position);
    assert!(w.robot_contacts() >= 1, "the UGVs met");
    assert!(
        a[0] < b[0],
        "they did not pass through each other: {a:?} {b:?}"
    );
    assert!((b[0] - a[0]) >= 0.9 * UGV_SIZE[0], "{a:?} {b:?}");
    assert_eq!(
        (w.ugv_collisions_of(0), w.ugv_collisions_of(1)),
        (0, 0),
        "no rock or wall"
    );
}

/// A rock whose hull has no volume in f32 (a vanishing scale) is left out of the
/// world instead of panicking inside parry; the others stay.
#[test]
fn a_degenerate_rock_is_left_out_not_a_panic() {
    let mut s = scenario1();
    let rocks = |s: &Scenario| {
        s.obstacles
            .iter()
            .filter(|o| matches!(o, Obstacle::Rock(_)))
            .count()
    };
    let n = rocks(&s);
    assert!(n >= 2);
    let first = s
        .obstacles
        .iter_mut()
        .find_map(|o| match o {
            Obstacle::Rock(r) => Some(r),
            _ => None,
        })
        .unwrap();
    first.scale = 1e-12;
    let w = World::new(&s, false);
    let kept = w
        .scene
        .solids
        .iter()
        .filter(|x| x.kind == SolidKind::Rock)
        .count();
    assert_eq!(kept, n - 1);
}

#[test]
fn rock_spans_the_spec_size_at_scale_three() {
    let w = World::new(&scenario1(), false);
    let rock = w
        .scene
        .solids
        .iter()
        .find(|s| s.kind == SolidKind::Rock)
        .unwrap();
    // Extent along x: cast rays from both sides through the centre.
    let c = rock.center;
    let far = 1.0;
    let (t1, _) = rock
        .cast_ray(&(c - Vector3::x() * far), &Vector3::x(), 2.0)
        .unwrap();
    let (t2, _) = rock
        .cast_ray(&(c + Vector3::x() * far), &-Vector3::x(), 2.0)
        .unwrap();
    let span = 2.0 * far - t1 - t2;
    assert!(span > 0.25 && span <= 0.40 + 1e-9, "x span {span}");
    assert!(rock.radius < 0.35);
}

#[test]
fn analytic_ir_matches_rapier_query_pipeline() {
    let s = scenario1();
    let mut w = World::new(&s, false);
    // rapier's query BVH is built by the first step.
    w.step();
    let mut compared = 0;
    let mut poses: Vec<GroundPose> = (0..60)
        .map(|i| GroundPose {
            position: [0.2 + (i % 10) as f64 * 0.38, 0.1 + (i / 10) as f64 * 0.63],
            heading: i as f64 * 0.7,
        })
        .collect();
    // Around every rock, facing it and sideways, 0.3–0.5 m from its centre.
    for r in w.scene.solids.iter().filter(|s| s.kind == SolidKind::Rock) {
        for k in 0..12 {
            let a = k as f64 * std::f64::consts::FRAC_PI_6;
            let d = 0.3 + 0.02 * k as f64;
            poses.push(GroundPose {
                position: [r.center.x - d * a.cos(), r.center.y - d * a.sin()],
                heading: a + (k % 3) as f64 * 0.6,
            });
        }
    }
    for pose in poses {
        let a = w.ir_rays(&pose);
        let b = w.ir_ray_distances_rapier(&pose);
        for k in 0..4 {
            for j in 0..4 {
                let hit = a[k][j] != crate::ir::IrRay::MISS;
                if hit || b[k][j].is_finite() {
                    compared += 1;
                    assert!(
                        (a[k][j].distance - b[k][j]).abs() < 1e-3,
                        "pose {pose:?} ray {k},{j}: {:?} vs {}",
                        a[k][j],
                        b[k][j]
                    );
                }
            }
        }
    }
    assert!(compared > 300, "only {compared} rays hit anything");
}

/// scenario-1 with every obstacle and victim removed (walls and floor only), plus
/// `rocks`.
fn empty_arena(rocks: &[crate::scenario::Rock]) -> Scenario {
    let mut s = scenario1();
    s.obstacles = rocks.iter().cloned().map(Obstacle::Rock).collect();
    s.victims.clear();
    s
}

#[test]
fn front_sensor_raw_at_a_known_distance_from_a_wall() {
    // Facing west (θ = π) with the front sensor 0.2 m from the west wall's inner face
    // (x = 0.03): the sensor sits at x − 0.0356, so the robot is at x = 0.2656. The
    // axial ray travels 0.2 m, the three outer rays 0.2 / cos 15° = 0.20706 m, all on
    // the wall (f = 0.6):
    //   D = (0.299724·0.2 + 3·0.233425·0.20706) / 0.6 = 0.341567 m
    //   raw = 16 · (0.4 − 0.341567) / 0.1 = 9.349
    let w = World::new(&empty_arena(&[]), false);
    let pose = GroundPose {
        position: [0.2656, 2.0],
        heading: std::f64::consts::PI,
    };
    let rays = w.ir_rays(&pose);
    assert!((rays[0][0].distance - 0.2).abs() < 1e-9, "{:?}", rays[0]);
    for r in &rays[0][1..] {
        assert!((r.distance - 0.2 / 0.2618f64.cos()).abs() < 1e-5, "{r:?}");
        assert_eq!(r.reflectance, 0.6);
    }
    let d = crate::ir::effective_distance(&rays[0]);
    assert!((d - 0.341567).abs() < 1e-5, "D {d}");
    let raw = crate::ir::raw_from_distance(d);
    assert!((raw - 9.349).abs() < 2e-3, "raw {raw}");
    // the other three sensors see nothing within 0.4 m
    for (k, sensor) in rays.iter().enumerate().skip(1) {
        assert_eq!(*sensor, [crate::ir::IrRay::MISS; 4], "sensor {k}");
    }
}

/// Möller–Trumbore against every triangle of the reference mesh placed as `rock`: the
/// nearest hit within 0.4 m (an implementation independent of the plane casts).
fn mesh_ray(rock: &crate::scenario::Rock, o: [f64; 3], d: [f64; 3]) -> Option<f64> {
    let m = crate::scenario::rock_mesh();
    let (s, c) = rock.yaw.sin_cos();
    let place = |v: [f64; 3]| {
        let v = v.map(|x| x * rock.scale);
        Vector3::new(
            rock.position[0] + c * v[0] - s * v[1],
            rock.position[1] + s * v[0] + c * v[1],
            rock.position[2] + v[2],
        )
    };
    let (o, d) = (Vector3::from(o), Vector3::from(d));
    let mut best: Option<f64> = None;
    for t in &m.triangles {
        let [a, b, cc] = t.map(|k| place(m.vertices[k as usize]));
        let (e1, e2) = (b - a, cc - a);
        let p = d.cross(&e2);
        let det = e1.dot(&p);
        if det.abs() < 1e-15 {
            continue;
        }
        let tv = o - a;
        let u = tv.dot(&p) / det;
        let q = tv.cross(&e1);
        let v = d.dot(&q) / det;
        let dist = e2.dot(&q) / det;
        if (0.0..=1.0).contains(&u) && v >= 0.0 && u + v <= 1.0 && (0.0..=0.4).contains(&dist) {
            best = Some(best.map_or(dist, |b: f64| b.min(dist)));
        }
    }
    best
}

#[test]
fn front_sensor_raw_at_a_known_distance_from_a_rock_face() {
    // One reference rock (scale 3) at (2, 2, 0.05); the robot west of it facing east,
    // its front sensor 0.1 m short of the rock's west face along the axial ray.
    let rock = crate::scenario::Rock {
        position: [2.0, 2.0, 0.05],
        scale: 3.0,
        yaw: 0.0,
    };
    let w = World::new(&empty_arena(std::slice::from_ref(&rock)), false);
    let sensor_y = 2.0 + 0.0168;
    let far = [1.6, sensor_y, 0.0585];
    let face = mesh_ray(&rock, far, [1.0, 0.0, 0.0])
        .map(|t| 1.6 + t)
        .expect("hits");
    let x = face - 0.1 - 0.0356;
    let pose = GroundPose {
        position: [x, 2.0],
        heading: 0.0,
    };
    let rays = w.ir_rays(&pose);
    // Every ray against the same hull by rapier's own query pipeline (an independent
    // cast), then D and raw by the formula. The hull stands for the mesh's triangles
    // (docs/model.md §2.2: the mesh is convex enough).
    let mut wq = World::new(&empty_arena(std::slice::from_ref(&rock)), false);
    wq.step(); // builds rapier's query structures
    let reference = wq.ir_ray_distances_rapier(&pose);
    let weights = crate::ir::ray_weights();
    let (mut num, mut den) = (0.0, 0.0);
    for k in 0..4 {
        let (d, f) = if reference[0][k].is_finite() {
            (reference[0][k], 0.4)
        } else {
            (0.4, 1.0)
        };
        assert!(
            (rays[0][k].distance - d).abs() < 1e-3,
            "ray {k}: {:?} vs {d}",
            rays[0][k]
        );
        num += weights[k] * d;
        den += weights[k] * f;
    }
    assert!((rays[0][0].distance - 0.1).abs() < 6e-3);
    let want = crate::ir::raw_from_distance(num / den);
    let got = crate::ir::raw_from_distance(crate::ir::effective_distance(&rays[0]));
    assert!((got - want).abs() < 0.2, "{got} vs {want}");
    // A rock face 0.1 m ahead reads D ≈ 0.1·1.02/0.4 ≈ 0.26 m: well above the 1.0
    // obstacle threshold, and a rock 0.3 m away is not seen at all.
    assert!(got > 20.0 && got < 40.0, "raw {got}");
    let farther = GroundPose {
        position: [x - 0.2, 2.0],
        heading: 0.0,
    };
    let far_d = crate::ir::effective_distance(&w.ir_rays(&farther)[0]);
    assert_eq!(crate::ir::raw_from_distance(far_d), 0.0, "D {far_d}");
}

#[test]
fn ugv_drives_straight_at_track_speed() {
    let s = scenario1();
    let mut w = World::new(&s, false);
    let p0 = w.ugv_pose();
    for _ in 0..125 {
        w.drive_ugv(0.2, 0.2);
        w.step();
    }
    let p1 = w.ugv_pose();
    let dx = p1.position[0] - p0.position[0];
    // 1 s at 0.2 m/s, heading 0.
    assert!((dx - 0.2).abs() < 0.005, "dx {dx}");
    assert!((p1.position[1] - p0.position[1]).abs() < 1e-3);
}

#[test]
fn ugv_pivots_at_track_difference_over_gauge() {
    let s = scenario1();
    let mut w = World::new(&s, false);
    for _ in 0..25 {
        w.drive_ugv(-0.1, 0.1);
        w.step();
    }
    // 0.2 s at 0.2/0.0792 rad/s.
    let expect = 0.2 * 0.2 / TRACK_GAUGE;
    let got = w.ugv_pose().heading;
    assert!((got - expect).abs() < 0.01, "{got} vs {expect}");
}

#[test]
fn ugv_is_stopped_by_a_rock_and_counts_one_collision() {
    let s = scenario1();
    let mut w = World::new(&s, false);
    // Start (1.11, 3.32) heading 0; rock at (1.77, 3.29): drive into it.
    for _ in 0..1000 {
        w.drive_ugv(0.25, 0.25);
        w.step();
    }
    let p = w.ugv_pose();
    assert!(p.position[0] < 1.77 - 0.1, "drove through the rock: {p:?}");
    assert_eq!(w.ugv_collisions(), 1);
}

/// The IR rays' cull by floor square gives what culling every solid gives, bit for bit:
/// on both built-in scenarios, from a dense grid of poses over the floor and beyond it
/// (off the squares the cull runs over every solid), at several headings.
#[test]
fn ir_rays_culled_by_square_equal_the_full_cull() {
    for name in ["scenario-1", "scenario-2"] {
        let s = crate::scenario::builtin(name).unwrap();
        let w = World::new(&s, false);
        let mut full = World::new(&s, false);
        full.ir_cull.of = usize::MAX; // never matches: every solid is culled
        let [x0, x1, y0, y1] = s.arena.bounds();
        let (mut hits, mut squares) = (0, 0);
        let mut x = x0 - 0.3;
        while x < x1 + 0.3 {
            let mut y = y0 - 0.3;
            while y < y1 + 0.3 {
                squares += usize::from(w.ir_cull.at([x, y], &w.scene).is_some());
                for k in 0..5 {
                    let pose = GroundPose {
                        position: [x, y],
                        heading: -3.0 + 1.37 * k as f64,
                    };
                    let (a, b) = (w.ir_rays(&pose), full.ir_rays(&pose));
                    for (ra, rb) in a.iter().flatten().zip(b.iter().flatten()) {
                        assert_eq!(ra.distance.to_bits(), rb.distance.to_bits(), "{pose:?}");
                        assert_eq!(ra.reflectance.to_bits(), rb.reflectance.to_bits());
                        hits += usize::from(*ra != crate::ir::IrRay::MISS);
                    }
                }
                y += 0.0337;
            }
            x += 0.0337;
        }
        assert!(hits > 1000, "{name}: {hits} hits");
        assert!(squares > 1000, "{name}: {squares} poses on the squares");
    }
}

/// A generated square floor of `side` m with `rocks` rocks and one victim.
fn random_scene(seed: u64, rocks: usize, side: f64) -> crate::scenario::Scenario {
    crate::scenario::generate(&crate::scenario::GeneratorParams {
        seed,
        rocks,
        victims: 1,
        arena: crate::scenario::Arena {
            center: [side / 2.0, side / 2.0],
            size: [side, side],
            wall_height: 0.6,
            wall_thickness: 0.01,
        },
    })
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(12))]
    /// The IR rays' spatial index (solids per floor square) gives the same hits as the
    /// brute-force cast over every solid, bit for bit, on random generated scenes of up to
    /// a few hundred rocks, from random poses on and off the floor.
    #[test]
    fn ir_spatial_index_equals_brute_force_on_random_scenes(
        seed in 0u64..1_000_000,
        rocks in 20usize..300,
        side in 4.0f64..14.0,
        poses in proptest::collection::vec((0.0f64..1.0, 0.0f64..1.0, -3.2f64..3.2), 200),
    ) {
        let s = random_scene(seed, rocks, side);
        let w = World::new(&s, false);
        let mut full = World::new(&s, false);
        full.ir_cull.of = usize::MAX; // never matches: every solid is culled
        let mut hits = 0;
        for (u, v, heading) in poses {
            let pose = GroundPose {
                position: [-0.2 + u * (side + 0.4), -0.2 + v * (side + 0.4)],
                heading,
            };
            let (a, b) = (w.ir_rays(&pose), full.ir_rays(&pose));
            for (ra, rb) in a.iter().flatten().zip(b.iter().flatten()) {
                proptest::prop_assert_eq!(ra.distance.to_bits(), rb.distance.to_bits());
                proptest::prop_assert_eq!(ra.reflectance.to_bits(), rb.reflectance.to_bits());
                hits += usize::from(*ra != crate::ir::IrRay::MISS);
            }
        }
        proptest::prop_assert!(hits > 0);
    }

    /// The scene index's candidates about a floor point are ascending, each once, and
    /// include every solid whose bounding sphere's centre lies within the reach plus its
    /// radius on the floor; and the explorer camera's floor ranges through the index
    /// equal those over every solid, bit for bit, on random generated scenes of up to
    /// 1,500 rocks on floors up to 30 m, from random poses on and off the floor.
    #[test]
    fn the_solid_index_gives_what_every_solid_gives_on_random_scenes(
        seed in 0u64..1_000_000,
        rocks in 20usize..1500,
        side in 4.0f64..30.0,
        poses in proptest::collection::vec(
            (0.0f64..1.0, 0.0f64..1.0, -3.2f64..3.2, 0.0f64..6.0),
            100,
        ),
    ) {
        use crate::camera::{FrontCamera, FrontView, VIEW_COLUMNS};
        let s = random_scene(seed, rocks, side);
        let w = World::new(&s, false);
        let scene = &w.scene;
        let mut brute = scene.clone();
        brute.index = SolidIndex::default(); // not the scene's: every solid
        let (camera, mut view, mut full_view) =
            (FrontCamera::new(), FrontView::new(), FrontView::new());
        let mut near = Vec::new();
        let mut met = 0;
        for (u, v, heading, reach) in poses {
            let p = [-0.5 + u * (side + 1.0), -0.5 + v * (side + 1.0)];
            scene.index.near(scene.solids.len(), p, reach, &mut near);
            proptest::prop_assert!(near.windows(2).all(|w| w[0] < w[1]), "not ascending");
            for (k, so) in scene.solids.iter().enumerate() {
                let d = (so.center.x - p[0]).hypot(so.center.y - p[1]);
                if d <= reach + so.radius {
                    met += 1;
                    proptest::prop_assert!(near.binary_search(&(k as u32)).is_ok(), "{k} left out");
                }
            }
            let pose = camera.pose(p, heading);
            let (mut a, mut b) = ([0.0; VIEW_COLUMNS], [0.0; VIEW_COLUMNS]);
            view.floor_ranges(scene, &pose, heading, reach.max(0.5), &mut a);
            full_view.floor_ranges(&brute, &pose, heading, reach.max(0.5), &mut b);
            for (x, y) in a.iter().zip(&b) {
                proptest::prop_assert_eq!(x.to_bits(), y.to_bits());
            }
        }
        proptest::prop_assert!(met > 0);
    }
}
