//! `sar scenario import`: the public sites of tests/data/sites become scenario JSON that
//! `sar scenario validate` accepts and `sar run --scenario-file` runs; bad files are one
//! line naming the file, line or field.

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
    let out = ok(&[
        "scenario",
        "import",
        &data("turtlebot3_world/map.yaml"),
        "--victims",
        "2",
        "--seed",
        "5",
        "--name",
        "tb3-world",
        "--wall-height",
        "0.5",
    ]);
    std::fs::write(&file, &out).unwrap();
    let file = file.to_str().unwrap();
    assert!(ok(&["scenario", "validate", file]).contains("valid scenario 'tb3-world'"));
    let s: serde_json::Value = serde_json::from_str(&out).unwrap();
    let walls = s["obstacles"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|o| o["name"] == "wall")
        .count();
    assert!(walls > 10, "{walls}");
    assert!(
        s["obstacles"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|o| o["name"] == "wall")
            .all(|o| o["size"][2] == 0.5)
    );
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
    assert_eq!(
        ok(&[
            "scenario",
            "import",
            &data("turtlebot3_world/map.yaml"),
            "--victims",
            "2",
            "--seed",
            "5",
            "--name",
            "tb3-world",
            "--wall-height",
            "0.5"
        ]),
        out
    );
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
