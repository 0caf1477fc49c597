//! `sar scenario import`: the public sites of tests/data/sites become scenario JSON that
//! `sar scenario validate` accepts and `sar run --scenario-file` runs; bad files are one
//! line naming the file, line or field.

use serde_json::Value;

use super::{json, ok, one_line_error, sar};

fn data(rel: &str) -> String {
    format!("{}/../tests/data/sites/{rel}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn the_studys_world_imports_with_its_rocks_victims_and_skipped_nodes() {
    let s = json(&["scenario", "import", &data("agsrr/Scenario1.wbt")]);
    assert_eq!(s["name"], "Scenario1");
    let rocks = s["obstacles"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|o| o["kind"] == "rock")
        .count();
    assert_eq!(rocks, 12);
    assert_eq!(s["victims"].as_array().unwrap().len(), 3);
    let o = sar(&["scenario", "import", &data("agsrr/Scenario1.wbt")]);
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(
        err.contains("skipped: ") && err.contains("Viewpoint"),
        "{err}"
    );
}

#[test]
fn a_ros_map_imports_validates_and_runs() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("tb3.json");
    let map = data("turtlebot3_world/map.yaml");
    let import = [
        "scenario",
        "import",
        &map,
        "--victims",
        "2",
        "--seed",
        "5",
        "--name",
        "tb3-world",
        "--wall-height",
        "0.5",
    ];
    let out = ok(&import);
    std::fs::write(&file, &out).unwrap();
    let file = file.to_str().unwrap();
    assert!(ok(&["scenario", "validate", file]).contains("valid scenario 'tb3-world'"));
    let s: serde_json::Value = serde_json::from_str(&out).unwrap();
    let walls: Vec<&serde_json::Value> = s["obstacles"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|o| o["name"] == "wall")
        .collect();
    assert!(walls.len() > 10, "{}", walls.len());
    assert!(walls.iter().all(|o| o["size"][2] == 0.5));
    let r = json(&[
        "run",
        "--scenario-file",
        file,
        "--team",
        "uav_ugv",
        "--time-limit",
        "5",
        "--json",
    ]);
    assert_eq!(r["scenario"], "tb3-world");
    // The same import twice is the same scenario (the placement is seeded).
    assert_eq!(ok(&import), out);
}

#[test]
fn a_movingai_map_takes_its_cell_size() {
    let s = json(&[
        "scenario",
        "import",
        &data("movingai/maze-32-32-4.map"),
        "--victims",
        "2",
        "--cell-m",
        "0.5",
    ]);
    assert_eq!(s["arena"]["size"][0], 16.0);
}

#[test]
fn bad_files_are_one_line_naming_file_line_or_field() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &[u8]| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let e = one_line_error(&["scenario", "import", &data("movingai/room-64-64-8.map")]);
    assert!(e.contains("victims") && e.contains("--victims"), "{e}");
    let bad = write("bad.map", b"type octile\nheight 1\nwidth 2\nmap\n.?\n");
    let e = one_line_error(&["scenario", "import", &bad, "--victims", "1"]);
    assert!(e.contains("bad.map:5: map:"), "{e}");
    let y = write("m.yaml", b"image: ../../etc/passwd\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n");
    let e = one_line_error(&["scenario", "import", &y, "--victims", "1"]);
    assert!(e.contains("m.yaml: image:") && e.contains("outside"), "{e}");
    let y = write("r.yaml", b"image: r.pgm\nresolution: -1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n");
    let e = one_line_error(&["scenario", "import", &y, "--victims", "1"]);
    assert!(e.contains("r.yaml:2: resolution:"), "{e}");
    let w = write(
        "w.wbt",
        b"#VRML_SIM R2025a utf8\nRectangleArena {\n  floorSize 4 4\n",
    );
    let e = one_line_error(&["scenario", "import", &w, "--victims", "1"]);
    assert!(e.contains("w.wbt:2:") && e.contains("unbalanced"), "{e}");
    let e = one_line_error(&["scenario", "import", &write("notes.txt", b"hello")]);
    assert!(e.contains("not a site"), "{e}");
}

/// `sar compare --scenario-file` on an imported site with `--layouts`: every team runs on
/// each layout with the same seeds (paired), and the layouts are the library's layouts of
/// the site, which keep its walls and draw their victims anew.
#[test]
fn compare_runs_paired_layouts_of_an_imported_site() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("room.json");
    let out = ok(&[
        "scenario",
        "import",
        &data("movingai/room-64-64-8.map"),
        "--victims",
        "2",
        "--seed",
        "1",
    ]);
    std::fs::write(&file, &out).unwrap();
    let site: sim_core::Scenario = serde_json::from_str(&out).unwrap();
    let r = json(&[
        "compare",
        "--scenario-file",
        file.to_str().unwrap(),
        "--layouts",
        "2",
        "--rocks",
        "0..1",
        "--victims",
        "2..3",
        "--layout-seed",
        "4",
        "--seeds",
        "0..2",
        "--time-limit",
        "2",
        "--json",
    ]);
    assert_eq!(r["layouts"]["count"], 2, "{r}");
    assert_eq!(r["paired"]["layouts"], 2, "{}", r["paired"]);
    assert_eq!(r["paired"]["pairs"], 4, "2 layouts × 2 seeds");
    let runs = r["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2 * 2 * 2, "layouts × teams × seeds");
    for layout in 0..2 {
        for team in ["uav_ugv", "slam_ugv"] {
            let seeds: Vec<u64> = runs
                .iter()
                .filter(|x| x["layout"] == layout && x["team"] == team)
                .map(|x| x["seed"].as_u64().unwrap())
                .collect();
            assert_eq!(seeds, [0, 1], "layout {layout}, {team}");
        }
    }
    let params = sim_core::scenario::LayoutParams {
        count: 2,
        rocks: [0, 1],
        victims: [2, 3],
        seed: 4,
    };
    let walls = |s: &sim_core::Scenario| {
        s.obstacles
            .iter()
            .filter(|o| {
                matches!(o, sim_core::scenario::Obstacle::Box(b)
                    if matches!(b.name.as_deref(), Some("wall" | "unknown")))
            })
            .cloned()
            .collect::<Vec<_>>()
    };
    let hashes = r["layouts"]["hashes"].as_array().unwrap();
    for (i, h) in hashes.iter().enumerate() {
        let l = sim_core::scenario::layout(&site, &params, i as u32).unwrap();
        assert_eq!(h.as_str(), Some(l.content_hash().as_str()), "layout {i}");
        assert!(!walls(&l).is_empty());
        assert_eq!(walls(&l), walls(&site), "layout {i} keeps the walls");
        assert_ne!(l.victims, site.victims, "layout {i} draws its victims");
    }
    assert_ne!(hashes[0], hashes[1]);
    // The room's walls cut the SLAM robot's fixed lanes: the comparison says so.
    let blocked: Vec<&Value> = r["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|w| w["code"] == "scan_path_blocked")
        .collect();
    assert_eq!(blocked.len(), 1, "{}", r["warnings"]);
    let msg = blocked[0]["message"].as_str().unwrap();
    assert!(
        msg.starts_with("slam_ugv's fixed scan path") && msg.contains("walls"),
        "{msg}"
    );
    let text = ok(&[
        "compare",
        "--scenario-file",
        file.to_str().unwrap(),
        "--seeds",
        "0..1",
        "--time-limit",
        "2",
    ]);
    assert!(
        text.contains("Warning (scan_path_blocked): slam_ugv's fixed scan path"),
        "{text}"
    );
    // Against the explorer, and on the study's floor, there is no such warning.
    for args in [
        &[
            "--scenario-file",
            file.to_str().unwrap(),
            "--teams",
            "uav_ugv,explorer_ugv",
        ][..],
        &["--scenario", "scenario-1"][..],
    ] {
        let mut all = vec!["compare"];
        all.extend_from_slice(args);
        all.extend_from_slice(&["--seeds", "0..1", "--time-limit", "2", "--json"]);
        let r = json(&all);
        assert!(
            r["warnings"]
                .as_array()
                .unwrap()
                .iter()
                .all(|w| w["code"] != "scan_path_blocked"),
            "{args:?}: {}",
            r["warnings"]
        );
    }
}
