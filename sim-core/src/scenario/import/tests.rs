//! The importer against public files (tests/data/sites/README.md names each source): the
//! study's own worlds import to the built-in scenarios, the ROS and MovingAI maps become
//! valid scenarios with few wall boxes, every bad input is refused by name, and no parser
//! panics on any bytes.

use super::*;
use crate::scenario::{FloorMap, Obstacle, builtin, unreachable_victims};
use proptest::prelude::*;

const S1: &[u8] = include_bytes!("../../../../tests/data/sites/agsrr/Scenario1.wbt");
const S2: &[u8] = include_bytes!("../../../../tests/data/sites/agsrr/Scenario2.wbt");
const TB3_YAML: &[u8] = include_bytes!("../../../../tests/data/sites/turtlebot3_world/map.yaml");
const TB3_PGM: &[u8] = include_bytes!("../../../../tests/data/sites/turtlebot3_world/map.pgm");
const HOUSE_YAML: &[u8] = include_bytes!("../../../../tests/data/sites/aws_small_house/map.yaml");
const HOUSE_PGM: &[u8] = include_bytes!("../../../../tests/data/sites/aws_small_house/map.pgm");
const OFFICE_WBT: &[u8] = include_bytes!("../../../../tests/data/sites/hunav_office/office.wbt");
const TEST_PNG: &[u8] = include_bytes!("../../../../tests/data/sites/nav2_testmap/testmap.png");
const TEST_PNG_YAML: &[u8] =
    include_bytes!("../../../../tests/data/sites/nav2_testmap/testmap.yaml");
const TEST_PNG_YAML0: &[u8] =
    include_bytes!("../../../../tests/data/sites/nav2_testmap/testmap_unrotated.yaml");
const ROOM: &[u8] = include_bytes!("../../../../tests/data/sites/movingai/room-64-64-8.map");
const MAZE: &[u8] = include_bytes!("../../../../tests/data/sites/movingai/maze-32-32-4.map");

fn up(name: &str, bytes: &[u8]) -> Upload {
    Upload {
        name: name.into(),
        bytes: bytes.to_vec(),
    }
}

fn import_files(files: &[Upload], opts: &ImportOptions) -> Result<Imported, ParseError> {
    import(files, opts, &Limits::default())
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
}

/// The study's Scenario1.wbt and Scenario2.wbt are the built-in scenarios: the same arena,
/// rocks, boxes, victims and start poses to 1 mm (and rotations to 1e-6).
#[test]
fn the_studys_worlds_import_to_the_built_in_scenarios() {
    for (file, bytes, name) in [
        ("Scenario1.wbt", S1, "scenario-1"),
        ("Scenario2.wbt", S2, "scenario-2"),
    ] {
        let got = import_files(&[up(file, bytes)], &ImportOptions::default()).unwrap();
        let s = got.scenario;
        let b = builtin(name).unwrap();
        assert_eq!(s.name, file.trim_end_matches(".wbt"));
        assert!(
            close(&s.arena.center, &b.arena.center, 1e-3)
                && close(&s.arena.size, &b.arena.size, 1e-3)
        );
        assert!((s.arena.wall_height - b.arena.wall_height).abs() < 1e-3);
        assert!((s.arena.wall_thickness - b.arena.wall_thickness).abs() < 1e-3);
        assert!(
            close(&s.uav_start.position, &b.uav_start.position, 1e-3),
            "{:?}",
            s.uav_start
        );
        assert!((s.uav_start.yaw - b.uav_start.yaw).abs() < 1e-6);
        assert!(close(&s.ugv_start.position, &b.ugv_start.position, 1e-3));
        assert!((s.ugv_start.yaw - b.ugv_start.yaw).abs() < 1e-6);
        assert_eq!(s.obstacles.len(), b.obstacles.len(), "{file}");
        for (o, p) in s.obstacles.iter().zip(&b.obstacles) {
            match (o, p) {
                (Obstacle::Rock(r), Obstacle::Rock(q)) => {
                    assert!(close(&r.position, &q.position, 1e-3), "{r:?} {q:?}");
                    assert!(
                        (r.scale - q.scale).abs() < 1e-9 && (r.yaw - q.yaw).abs() < 1e-6,
                        "{r:?} {q:?}"
                    );
                }
                (Obstacle::Box(r), Obstacle::Box(q)) => {
                    assert!(close(&r.position, &q.position, 1e-3) && close(&r.size, &q.size, 1e-3));
                    assert!((r.yaw - q.yaw).abs() < 1e-6);
                }
                other => panic!("{file}: {other:?}"),
            }
        }
        assert_eq!(s.victims.len(), b.victims.len());
        for v in &b.victims {
            let w = s
                .victims
                .iter()
                .find(|w| w.id == v.id)
                .unwrap_or_else(|| panic!("{}", v.id));
            assert_eq!(w.posture, v.posture, "{}", v.id);
            assert!(close(&w.position, &v.position, 1e-3), "{w:?} {v:?}");
            assert!(
                close(&w.rotation.axis, &v.rotation.axis, 1e-6)
                    && (w.rotation.angle - v.rotation.angle).abs() < 1e-6
            );
            assert!((w.scale - v.scale).abs() < 1e-9);
            assert!(close(&w.shirt_color, &v.shirt_color, 1e-9), "{w:?}");
        }
        // No walls to clear: the study's own coverage path is generated from the arena.
        assert_eq!(s.uav_waypoints, None);
        assert_eq!(s.uav_path(), b.uav_path());
        for k in ["Viewpoint", "TexturedBackground", "TexturedBackgroundLight"] {
            assert!(
                got.skipped.iter().any(|x| x == k),
                "{k} named in {:?}",
                got.skipped
            );
        }
    }
}

#[test]
fn a_ros_map_becomes_walls_floor_and_reachable_victims() {
    let opts = ImportOptions {
        victims: Some(4),
        seed: 3,
        ..Default::default()
    };
    let got = import_files(&[up("map.yaml", TB3_YAML), up("map.pgm", TB3_PGM)], &opts).unwrap();
    let s = &got.scenario;
    s.validate().unwrap();
    assert_eq!(s.victims.len(), 4);
    let walls = s
        .obstacles
        .iter()
        .filter(|o| matches!(o, Obstacle::Box(b) if b.name.as_deref() == Some(WALL_BOX)))
        .count();
    // The known region only: the map is 19.2 m a side, the world inside it about 5 m.
    assert!(
        s.arena.size[0] < 8.0 && s.arena.size[1] < 8.0,
        "{:?}",
        s.arena
    );
    assert!(walls > 10, "{walls}");
    let occupied = {
        let Floor::Grid(g) = ros_map::parse(
            "map.yaml",
            &ros_map::parse_yaml("map.yaml", TB3_YAML).unwrap(),
            "map.pgm",
            TB3_PGM,
            &Limits::default(),
        )
        .unwrap()
        .floor
        else {
            panic!()
        };
        g.cells.iter().filter(|&&c| c == Cell::Occupied).count()
    };
    // Curved and diagonal walls (the pillars, the hexagon) merge less than straight ones.
    assert!(
        walls * 3 < occupied,
        "merged: {walls} boxes for {occupied} cells"
    );
    assert!(unreachable_victims(s).is_empty());
    let map = FloorMap::of(&s.arena, &s.obstacles, 0.0);
    let reach = map.reachable(s.ugv_start.position);
    for v in &s.victims {
        assert!(
            reach[map.cell_of([v.position[0], v.position[1]]).unwrap()],
            "{v:?}"
        );
    }
    assert!(map.clearance_at(s.ugv_start.position) >= PAD_CLEARANCE - map.cell);
    // Same seed, same scenario; another seed, other victims.
    assert_eq!(
        import_files(&[up("map.yaml", TB3_YAML), up("map.pgm", TB3_PGM)], &opts)
            .unwrap()
            .scenario,
        *s
    );
    let other = import_files(
        &[up("map.yaml", TB3_YAML), up("map.pgm", TB3_PGM)],
        &ImportOptions {
            seed: 4,
            ..opts.clone()
        },
    )
    .unwrap();
    assert_ne!(other.scenario.victims, s.victims);
    // The drone's path stays over the floor's strips and above the walls.
    let wps = s.uav_waypoints.as_ref().unwrap();
    assert!(wps[1..].iter().all(|w| w[2] >= 2.0));
    // A house at 0.05 m: thousands of cells, a few hundred boxes, a valid scenario.
    let house = import_files(
        &[up("map.yaml", HOUSE_YAML), up("map.pgm", HOUSE_PGM)],
        &opts,
    )
    .unwrap();
    house.scenario.validate().unwrap();
    assert!(house.scenario.arena.size[0] > 10.0);
}

#[test]
fn a_png_map_and_a_rotated_one() {
    let e = import_files(
        &[
            up("testmap.yaml", TEST_PNG_YAML),
            up("testmap.png", TEST_PNG),
        ],
        &ImportOptions {
            victims: Some(1),
            ..Default::default()
        },
    )
    .unwrap_err();
    assert_eq!(e.field.as_deref(), Some("origin"), "{e}");
    let meta = ros_map::parse_yaml("testmap_unrotated.yaml", TEST_PNG_YAML0).unwrap();
    let site = ros_map::parse(
        "testmap_unrotated.yaml",
        &meta,
        "testmap.png",
        TEST_PNG,
        &Limits::default(),
    )
    .unwrap();
    let Floor::Grid(g) = site.floor else { panic!() };
    assert_eq!((g.width, g.height), (10, 10));
    assert!(g.cells.contains(&Cell::Free) && g.cells.contains(&Cell::Occupied));
}

#[test]
fn movingai_maps_and_their_cell_size() {
    let opts = ImportOptions {
        victims: Some(3),
        ..Default::default()
    };
    let room = import_files(&[up("room-64-64-8.map", ROOM)], &opts)
        .unwrap()
        .scenario;
    room.validate().unwrap();
    assert!((room.arena.size[0] - 64.0 * movingai::DEFAULT_CELL_M).abs() < 1e-9);
    let blocked = ROOM.iter().filter(|&&c| c == b'@').count();
    let boxes = room.obstacles.len();
    assert!(boxes * 4 < blocked, "{boxes} boxes for {blocked} cells");
    let wide = import_files(
        &[up("maze.map", MAZE)],
        &ImportOptions {
            cell_m: Some(0.5),
            ..opts
        },
    )
    .unwrap()
    .scenario;
    assert!((wide.arena.size[0] - 16.0).abs() < 1e-9);
}

#[test]
fn a_third_party_webots_office_names_what_it_skips() {
    let got = import_files(
        &[up("office.wbt", OFFICE_WBT)],
        &ImportOptions {
            victims: Some(3),
            ..Default::default()
        },
    )
    .unwrap();
    let s = &got.scenario;
    s.validate().unwrap();
    assert!(
        s.obstacles
            .iter()
            .filter(|o| matches!(o, Obstacle::Box(_)))
            .count()
            >= 20
    );
    assert!(
        got.skipped.iter().any(|x| x.contains("outside the floor")),
        "{:?}",
        got.skipped
    );
    for k in ["Cabinet (×7)", "Table (×6)", "Door", "CeilingLight (×4)"] {
        assert!(
            got.skipped.iter().any(|x| x == k),
            "{k} in {:?}",
            got.skipped
        );
    }
    // 2.5 m walls: the drone surveys above them.
    assert!(
        s.uav_waypoints.as_ref().unwrap()[1..]
            .iter()
            .all(|w| w[2] >= 3.0 - 1e-9)
    );
}

#[test]
fn bad_input_is_refused_by_name() {
    let yaml = |text: &str| up("m.yaml", text.as_bytes());
    let good = "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    let pgm = |bytes: &[u8]| up("m.pgm", bytes);
    let v = ImportOptions {
        victims: Some(1),
        ..Default::default()
    };
    let field = |files: &[Upload], opts: &ImportOptions| import_files(files, opts).unwrap_err();
    // truncated and oversized images
    let e = field(&[yaml(good), pgm(b"P5 100 100 255\n\xfe\xfe")], &v);
    assert!(e.message.contains("truncated") && e.file == "m.pgm", "{e}");
    let e = field(&[yaml(good), pgm(b"P5 100000 100000 255\n")], &v);
    assert_eq!(e.field.as_deref(), Some("size"), "{e}");
    for maxval in ["0", "65536"] {
        let e = field(
            &[yaml(good), pgm(format!("P5 1 1 {maxval}\n\x00").as_bytes())],
            &v,
        );
        assert_eq!(e.field.as_deref(), Some("maxval"), "{e}");
    }
    // the image missing, or outside the upload
    let e = field(&[yaml(good)], &v);
    assert!(
        e.field.as_deref() == Some("image") && e.message.contains("missing"),
        "{e}"
    );
    let e = field(
        &[
            yaml(&good.replace("m.pgm", "../secret.pgm")),
            pgm(b"P5 1 1 255\n\xfe"),
        ],
        &v,
    );
    assert!(e.message.contains("outside the upload"), "{e}");
    // thresholds and resolution
    for (text, key) in [
        (good.replace("0.65", "1.2"), "occupied_thresh"),
        (good.replace("0.196", "-0.1"), "free_thresh"),
        (good.replace("0.196", "0.8"), "free_thresh"),
        (good.replace("0.05", ".nan"), "resolution"),
        (good.replace("0.05", "-1"), "resolution"),
    ] {
        let e = field(&[yaml(&text), pgm(b"P5 1 1 255\n\xfe")], &v);
        assert_eq!(e.field.as_deref(), Some(key), "{e}");
    }
    // a map with no free cell, or none with room for the start
    let e = field(&[yaml(good), pgm(b"P5 2 1 255\n\x00\x00")], &v);
    assert!(e.message.contains("no free cell"), "{e}");
    let e = field(&[yaml(good), pgm(b"P5 2 1 255\n\xfe\xfe")], &v);
    assert_eq!(e.field.as_deref(), Some("start"), "{e}");
    // a file without victims needs a number
    let e = field(&[up("r.map", ROOM)], &ImportOptions::default());
    assert!(
        e.field.as_deref() == Some("victims") && e.message.contains("--victims"),
        "{e}"
    );
    // worlds: no floor, unbalanced braces, unknown DEF, a victim inside a box
    let w = |body: &str| up("w.wbt", format!("#VRML_SIM R2025a utf8\n{body}").as_bytes());
    assert!(field(&[w("Rock { }")], &v).message.contains("no floor"));
    assert!(
        field(&[w("RectangleArena { floorSize 4 4")], &v)
            .message
            .contains("unbalanced")
    );
    assert!(
        field(&[w("RectangleArena { } Group { children [ USE x ] }")], &v)
            .message
            .contains("unknown DEF")
    );
    let e = field(
        &[w(
            "RectangleArena { floorSize 4 4 } SolidBox { translation 1 1 0.5 size 1 1 1 } RescueVictimFaceUp { translation 1 1 0.2 } Mavic2Pro { translation -1 -1 0.1 } SurveyorSrv1 { translation -1.5 -1.5 0 }",
        )],
        &ImportOptions::default(),
    );
    assert!(
        e.field.as_deref() == Some("victims[0].position") && e.message.contains("inside"),
        "{e}"
    );
    // not a site at all
    assert!(
        field(&[up("notes.txt", b"hello")], &v)
            .message
            .contains("not a site")
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    /// No parser panics on any bytes, nor on damaged copies of real files.
    #[test]
    fn no_parser_panics(bytes in proptest::collection::vec(any::<u8>(), 0..400), cut in 0usize..4000, flip in 0usize..4000, to in any::<u8>()) {
        let l = Limits { max_cells: 100_000, ..Limits::default() };
        let _ = webots::parse("w.wbt", &bytes, &l);
        let _ = movingai::parse("m.map", &bytes, 0.25, &l);
        let _ = ros_map::parse_yaml("m.yaml", &bytes);
        let _ = image::decode("m.pgm", &bytes, &l);
        let damaged = |src: &[u8]| {
            let mut b = src[..cut.min(src.len())].to_vec();
            if !b.is_empty() {
                let k = flip % b.len();
                b[k] = to;
            }
            b
        };
        let _ = webots::parse("w.wbt", &damaged(S1), &l);
        let _ = movingai::parse("m.map", &damaged(MAZE), 0.25, &l);
        let _ = ros_map::parse_yaml("m.yaml", &damaged(TB3_YAML));
        let _ = image::decode("m.pgm", &damaged(TB3_PGM), &l);
        let _ = image::decode("m.png", &damaged(TEST_PNG), &l);
        let mut pgm = b"P5 8 8 255\n".to_vec();
        pgm.extend_from_slice(&bytes);
        let _ = import(&[up("m.yaml", TEST_PNG_YAML0.to_vec().as_slice()), up("testmap.png", &pgm)], &ImportOptions { victims: Some(1), ..Default::default() }, &l);
    }
}
