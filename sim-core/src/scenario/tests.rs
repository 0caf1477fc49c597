use super::*;

fn s1() -> Scenario {
    builtin("scenario-1").unwrap()
}

fn field_of(s: &Scenario) -> String {
    s.validate().unwrap_err().field
}

#[test]
fn builtins_load_and_validate() {
    for name in builtin_names() {
        let s = builtin(name).unwrap_or_else(|| panic!("{name}"));
        assert_eq!(s.name, *name);
        s.validate().unwrap();
        assert_eq!(s.victims.len(), 3);
    }
    assert_eq!(builtin("scenario-1").unwrap().rocks().count(), 12);
    assert_eq!(builtin("scenario-2").unwrap().rocks().count(), 9);
    assert!(builtin("scenario-3").is_none());
    // the embedded copies are the shared files
    let shared: Scenario =
        serde_json::from_str(include_str!("../../data/scenario-2.json")).unwrap();
    assert_eq!(shared, builtin("scenario-2").unwrap());
}

#[test]
fn listed_paths_are_used() {
    let s = s1();
    assert_eq!(s.uav_path().len(), 15);
    assert_eq!(s.ugv_scan_path()[0], [3.36, 2.86]);
    let mut g = s.clone();
    g.uav_waypoints = None;
    g.ugv_scan_waypoints = None;
    assert_eq!(g.uav_path(), s.uav_path());
    assert_eq!(g.ugv_scan_path().len(), 14);
}

#[test]
fn non_finite_values_are_named() {
    let mut s = s1();
    s.victims[2].position[1] = f64::NAN;
    assert_eq!(field_of(&s), "victims[2].position");
    let mut s = s1();
    s.arena.center[0] = f64::INFINITY;
    assert_eq!(field_of(&s), "arena.center");
    let mut s = s1();
    s.ugv_start.yaw = f64::NAN;
    assert_eq!(field_of(&s), "ugv_start.yaw");
    let mut s = s1();
    s.uav_waypoints.as_mut().unwrap()[4][2] = f64::NAN;
    assert_eq!(field_of(&s), "uav_waypoints[4]");
    let mut s = s1();
    s.victims[0].rotation.angle = f64::NEG_INFINITY;
    assert_eq!(field_of(&s), "victims[0].rotation.angle");
}

#[test]
fn sizes_must_be_positive() {
    let mut s = s1();
    s.arena.size[1] = 0.0;
    assert_eq!(field_of(&s), "arena.size");
    let mut s = s1();
    s.arena.size[0] = 1e6;
    assert_eq!(field_of(&s), "arena.size");
    let mut s = s1();
    let Obstacle::Rock(r) = &mut s.obstacles[0] else {
        panic!()
    };
    r.scale = -3.0;
    assert_eq!(field_of(&s), "obstacles[0].scale");
    // A vanishing rock (no volume in f32) is refused, not left for the physics.
    let mut s = s1();
    let Obstacle::Rock(r) = &mut s.obstacles[0] else {
        panic!()
    };
    r.scale = 1e-30;
    assert_eq!(field_of(&s), "obstacles[0].scale");
    let mut s = s1();
    let Obstacle::Box(b) = &mut s.obstacles[12] else {
        panic!()
    };
    b.size[2] = 0.0;
    assert_eq!(field_of(&s), "obstacles[12].size");
    let mut s = s1();
    s.victims[1].scale = 0.0;
    assert_eq!(field_of(&s), "victims[1].scale");
    let mut s = s1();
    s.arena.wall_height = -0.6;
    assert_eq!(field_of(&s), "arena.wall_height");
}

#[test]
fn absurd_counts_are_rejected() {
    let mut s = s1();
    let rock = s.obstacles[0].clone();
    s.obstacles = vec![rock; MAX_OBJECTS - 3]; // + 3 victims: the limit
    s.validate().unwrap();
    s.obstacles.push(s.obstacles[0].clone());
    let e = s.validate().unwrap_err();
    assert_eq!(e.field, "obstacles");
    assert!(e.message.contains("50000"));
    let mut s = s1();
    s.uav_waypoints = Some(Vec::new());
    assert_eq!(field_of(&s), "uav_waypoints");
}

#[test]
fn victim_ids_and_colours() {
    let mut s = s1();
    s.victims[1].id = "victim1".into();
    let e = s.validate().unwrap_err();
    assert_eq!(e.field, "victims[1].id");
    assert!(e.message.contains("duplicate"));
    let mut s = s1();
    s.victims[2].id = "  ".into();
    assert_eq!(field_of(&s), "victims[2].id");
    let mut s = s1();
    s.victims[0].shirt_color = [0.0, 1.2, 0.0];
    assert_eq!(field_of(&s), "victims[0].shirt_color");
    let mut s = s1();
    s.victims[0].rotation.axis = [0.0; 3];
    assert_eq!(field_of(&s), "victims[0].rotation.axis");
    let mut s = s1();
    s.name = String::new();
    assert_eq!(field_of(&s), "name");
    s.name = "x".repeat(101);
    assert_eq!(field_of(&s), "name");
}

#[test]
fn positions_outside_the_arena() {
    let mut s = s1();
    s.victims[1].position = [4.1, 1.0, 0.0];
    assert_eq!(field_of(&s), "victims[1].position");
    let mut s = s1();
    s.ugv_start.position = [-1.0, 1.0];
    assert_eq!(field_of(&s), "ugv_start.position");
    let mut s = s1();
    s.uav_start.position = [0.5, 4.5, 0.4];
    assert_eq!(field_of(&s), "uav_start.position");
    let mut s = s1();
    s.ugv_scan_waypoints.as_mut().unwrap()[3] = [0.0, 0.0];
    assert_eq!(field_of(&s), "ugv_scan_waypoints[3]");
    let mut s = s1();
    s.uav_waypoints.as_mut().unwrap()[2][2] = 0.0;
    assert_eq!(field_of(&s), "uav_waypoints[2]");
}

#[test]
fn victim_inside_rock_footprint_with_yaw() {
    let mut s = s1();
    // rock 5 at (0.97, 1.79), scale 3: half extents 0.1995 × 0.1665
    s.victims[0].position = [0.97 + 0.19, 1.79 + 0.16, 0.0];
    let e = s.validate().unwrap_err();
    assert_eq!(e.field, "victims[0].position");
    assert!(e.message.contains("obstacles[5]"), "{}", e.message);
    s.victims[0].position = [0.97 + 0.21, 1.79, 0.0];
    s.validate().unwrap();
    // turned by 90°: x extent is now 0.1665, y 0.1995
    let Obstacle::Rock(r) = &mut s.obstacles[5] else {
        panic!()
    };
    r.yaw = std::f64::consts::FRAC_PI_2;
    s.victims[0].position = [0.97 + 0.18, 1.79, 0.0];
    s.validate().unwrap();
    s.victims[0].position = [0.97, 1.79 + 0.19, 0.0];
    assert_eq!(field_of(&s), "victims[0].position");
}

#[test]
fn ugv_start_inside_a_rock_or_box() {
    let mut s = s1();
    s.ugv_start.position = [1.77, 3.29]; // rock 0's centre
    let e = s.validate().unwrap_err();
    assert_eq!(e.field, "ugv_start.position");
    assert!(e.message.contains("obstacles[0]"));
    // under the floating pad is fine; inside a floor-standing box is not
    s.ugv_start.position = [0.55, 3.48];
    s.validate().unwrap();
    s.obstacles.push(Obstacle::Box(BoxObstacle {
        position: [2.0, 2.0, 0.05],
        size: [0.2, 0.2, 0.1],
        name: None,
        yaw: 0.0,
    }));
    s.ugv_start.position = [2.05, 1.95];
    assert_eq!(field_of(&s), "ugv_start.position");
}

#[test]
fn victim_inside_box_but_not_under_the_pad() {
    let mut s = s1();
    // under the floating pad (z 0.29..0.39): allowed
    s.victims[0].position = [0.55, 3.48, 0.0];
    s.validate().unwrap();
    s.victims[0].position = [0.55, 3.48, 0.35];
    let e = s.validate().unwrap_err();
    assert_eq!(e.field, "victims[0].position");
    assert!(e.message.contains("obstacles[12]"));
}

#[test]
fn unknown_fields_rejected_everywhere() {
    let text = include_str!("../../data/scenario-1.json");
    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    v["obstacles"][0]["colour"] = "red".into();
    let e = from_json(&v.to_string()).unwrap_err();
    assert!(e.message.contains("colour"), "{e}");
    assert_eq!(e.field, "obstacles[0]");

    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    v["obstacles"][12]["mass"] = 2.0.into();
    let e = from_json(&v.to_string()).unwrap_err();
    assert!(e.message.contains("mass"), "{e}");
    assert!(e.field.starts_with("obstacles[12]"), "{e}");

    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    v["victims"][1]["age"] = 30.into();
    let e = from_json(&v.to_string()).unwrap_err();
    assert!(e.message.contains("age"));
    assert_eq!(e.field, "victims[1].age");

    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    v["arena"]["floor"] = "grey".into();
    assert_eq!(from_json(&v.to_string()).unwrap_err().field, "arena.floor");

    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    v["extra"] = 1.into();
    assert_eq!(from_json(&v.to_string()).unwrap_err().field, "extra");

    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    v["obstacles"][1]["kind"] = "tree".into();
    let e = from_json(&v.to_string()).unwrap_err();
    assert!(e.message.contains("tree"), "{e}");
    assert!(e.field.starts_with("obstacles[1]"), "{e}");
}

#[test]
fn unknown_field_in_pretty_file_text() {
    // the shipped files are pretty-printed with `kind` first: edit the text itself
    let text = include_str!("../../data/scenario-1.json");
    let first = text.find("\"kind\": \"rock\",").unwrap();
    let bad = format!("{}\"colour\": 1, {}", &text[..first], &text[first..]);
    let e = from_json(&bad).unwrap_err();
    assert_eq!(e.field, "obstacles[0]", "{e}");
    assert!(e.message.contains("colour"));
    // the last obstacle (the pad box), right before the array's `]`
    let pad = text.find("\"name\": \"takeoff_pad\"").unwrap();
    let bad = format!("{}\"mass\": 1, {}", &text[..pad], &text[pad..]);
    let e = from_json(&bad).unwrap_err();
    assert_eq!(e.field, "obstacles[12]", "{e}");
    // a victim field (not an enum): named exactly
    let v = text.find("\"posture\": \"face_up\"").unwrap();
    let bad = format!("{}\"age\": 3, {}", &text[..v], &text[v..]);
    assert_eq!(from_json(&bad).unwrap_err().field, "victims[1].age");
}

#[test]
fn type_errors_and_syntax_are_named() {
    let text = include_str!("../../data/scenario-1.json");
    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    v["victims"][2]["scale"] = "big".into();
    let e = from_json(&serde_json::to_string_pretty(&v).unwrap()).unwrap_err();
    assert_eq!(e.field, "victims[2].scale", "{e}");
    let e = from_json("{\"name\": \"x\",").unwrap_err();
    assert!(e.message.contains("line 1"), "{e}");
    let e = from_json("[]").unwrap_err();
    assert!(!e.field.is_empty());
    // NaN cannot be written in JSON; but huge numbers overflow to errors, not panics
    assert!(from_json("{\"name\": 1e999}").is_err());
}

#[test]
fn rock_mesh_is_the_reference_one() {
    let m = rock_mesh();
    assert_eq!((m.vertices.len(), m.triangles.len()), (21, 38));
    assert!(m.triangles.iter().flatten().all(|&k| (k as usize) < 21));
    // the file's first vertex, unscaled and not re-centred
    assert_eq!(m.vertices[0], [0.0282555, -0.0123062, 0.0493622]);
    let [x0, x1, y0, y1] = m.plan_bounds();
    assert!((x1 - x0 - 0.1327515).abs() < 1e-9 && (y1 - y0 - 0.1113739).abs() < 1e-9);
    let three = rock_points(3.0);
    assert!((three[5][1] - 3.0 * m.vertices[5][1]).abs() < 1e-15);
    // footprint: off-centre like the mesh (x reaches −0.0668·3 but only +0.0659·3)
    let r = Rock {
        position: [1.0, 1.0, 0.05],
        scale: 3.0,
        yaw: 0.0,
    };
    assert!(in_rock_footprint(&r, [1.0 - 0.2, 1.0]));
    assert!(!in_rock_footprint(&r, [1.0 + 0.199, 1.0]));
}

/// A density counts on the floor the ground robot can reach: an open floor (rocks and the
/// floating pad alone) is its whole arena; a wall across the floor leaves the start's side,
/// about half of it, and a wall-enclosed room beyond the start's reach does not count.
#[test]
fn the_density_area_is_the_reachable_floor_on_a_walled_site() {
    let s = s1();
    assert_eq!(density_area_m2(&s), s.arena.size[0] * s.arena.size[1]);
    let [x0, x1, y0, y1] = s.arena.bounds();
    let mut walled = s.clone();
    // A wall along y = the middle, from edge to edge: the start (north-west) keeps the north half.
    walled.obstacles.push(Obstacle::Box(BoxObstacle {
        position: [0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.25],
        size: [x1 - x0, 0.1, 0.5],
        name: Some("wall".into()),
        yaw: 0.0,
    }));
    let half = 0.5 * s.arena.size[0] * s.arena.size[1];
    let a = density_area_m2(&walled);
    assert!(a < 0.95 * half && a > 0.6 * half, "{a} of a half of {half}");
    // Rocks do not count against it: the layouts draw their own.
    let mut rocky = walled.clone();
    rocky.obstacles.retain(|o| !matches!(o, Obstacle::Rock(_)));
    assert_eq!(density_area_m2(&rocky), a);
}
