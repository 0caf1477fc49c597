//! `POST /api/scenarios/import`: a ROS map (YAML and image together), a Webots world or a
//! MovingAI map is stored as a scenario usable by name in missions and in batches on
//! layouts (paired); every bad upload of the list is refused by name, nothing is
//! stored and the server keeps answering.

use serde_json::{Value, json};

use crate::support::{TestApp, spawn_app};

/// A public test site's bytes (`tests/data/sites/`).
pub(crate) fn data(rel: &str) -> Vec<u8> {
    std::fs::read(format!(
        "{}/../tests/data/sites/{rel}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// `POST /api/scenarios/import` of `files` with the form's `fields`: status and body.
pub(crate) async fn upload(
    app: &TestApp,
    files: &[(&str, Vec<u8>)],
    fields: &[(&str, &str)],
) -> (u16, Value) {
    let mut form = reqwest::multipart::Form::new();
    for (name, bytes) in files {
        form = form.part(
            "file",
            reqwest::multipart::Part::bytes(bytes.clone()).file_name(name.to_string()),
        );
    }
    for (k, v) in fields {
        form = form.text(k.to_string(), v.to_string());
    }
    let resp = app
        .client
        .post(app.url("/api/scenarios/import"))
        .multipart(form)
        .send()
        .await
        .unwrap();
    let status = resp.status().as_u16();
    (status, resp.json().await.unwrap_or(Value::Null))
}

async fn stored(app: &TestApp) -> Vec<String> {
    let (_, list) = app.get_json("/api/scenarios").await;
    list["scenarios"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| s["builtin"] == false)
        .map(|s| s["name"].as_str().unwrap().to_string())
        .collect()
}

#[tokio::test]
async fn a_ros_map_is_stored_and_runs_in_missions_and_paired_layouts() {
    let app = spawn_app().await;
    let (s, site) = upload(
        &app,
        &[
            ("map.yaml", data("turtlebot3_world/map.yaml")),
            ("map.pgm", data("turtlebot3_world/map.pgm")),
        ],
        &[("victims", "2"), ("seed", "1"), ("name", "tb3")],
    )
    .await;
    assert_eq!(s, 201, "{site}");
    assert_eq!(site["name"], "tb3");
    assert_eq!(site["format"], "ros_map");
    let (s, spec) = app.get_json("/api/scenarios/tb3").await;
    assert_eq!(s, 200);
    assert!(
        spec["obstacles"]
            .as_array()
            .unwrap()
            .iter()
            .any(|o| o["name"] == "wall")
    );
    // A mission on it by name.
    let (s, m) = app
        .post_json(
            "/api/missions",
            &json!({"scenario": "tb3", "team": "explorer_ugv", "seed": 0, "time_limit_s": 2}),
        )
        .await;
    assert_eq!(s, 202, "{m}");
    let m = app.wait_finished(m["id"].as_str().unwrap()).await;
    assert_eq!(m["status"], "finished", "{m}");
    // A batch on two layouts of it, every team on each (victims drawn anew, walls kept).
    let (s, b) = app
        .post_json(
            "/api/batches",
            &json!({"scenario": "tb3", "teams": ["uav_ugv", "slam_ugv"], "seeds": [0], "time_limit_s": 2, "layouts": {"count": 2, "rocks": [0, 2], "victims": [2, 2]}}),
        )
        .await;
    assert_eq!(s, 202, "{b}");
    let id = b["id"].as_str().unwrap().to_string();
    app.wait_batch(&id).await;
    for i in 0..2 {
        let (s, l) = app
            .get_json(&format!("/api/batches/{id}/layouts/{i}"))
            .await;
        assert_eq!(s, 200, "{l}");
        let walls = |v: &Value| {
            v["obstacles"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|o| o["name"] == "wall")
                .cloned()
                .collect::<Vec<_>>()
        };
        assert_eq!(walls(&l["scenario"]), walls(&spec), "walls kept");
        assert_eq!(l["scenario"]["victims"].as_array().unwrap().len(), 2);
        assert_ne!(l["scenario"]["victims"], spec["victims"]);
    }
    // A world and a grid map import too.
    let (s, w) = upload(&app, &[("Scenario2.wbt", data("agsrr/Scenario2.wbt"))], &[]).await;
    assert_eq!((s, w["format"].as_str()), (201, Some("webots")), "{w}");
    assert!(
        w["skipped"]
            .as_array()
            .unwrap()
            .iter()
            .any(|k| k == "Viewpoint")
    );
    let (s, g) = upload(
        &app,
        &[("maze.map", data("movingai/maze-32-32-4.map"))],
        &[("victims", "1")],
    )
    .await;
    assert_eq!((s, g["format"].as_str()), (201, Some("movingai")), "{g}");
}

#[tokio::test]
async fn every_bad_upload_is_refused_by_name_and_nothing_is_stored() {
    let app = spawn_app().await;
    let yaml = "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    let y = |t: &str| ("m.yaml", t.as_bytes().to_vec());
    let pgm = |b: &[u8]| ("m.pgm", b.to_vec());
    let w = |body: &str| {
        (
            "w.wbt",
            format!("#VRML_SIM R2025a utf8\n{body}").into_bytes(),
        )
    };
    // (the upload's parts, the field named, a word of the message)
    type Case<'a> = (Vec<(&'a str, Vec<u8>)>, &'a str, &'a str);
    let cases: Vec<Case> = vec![
        (
            vec![y(yaml), pgm(b"P5 100 100 255\n\xfe")],
            "pixels",
            "truncated",
        ),
        (vec![y(yaml), pgm(b"P5 60000 60000 255\n")], "size", "limit"),
        (vec![y(yaml), pgm(b"P5 1 1 0\n\x00")], "maxval", "65535"),
        (vec![y(yaml), pgm(b"P5 1 1 70000\n\x00")], "maxval", "65535"),
        (vec![y(yaml)], "image", "missing"),
        (
            vec![
                y(&yaml.replace("m.pgm", "/etc/passwd")),
                pgm(b"P5 1 1 255\n\xfe"),
            ],
            "image",
            "outside the upload",
        ),
        (
            vec![
                y(&yaml.replace("m.pgm", "../../data/sar.db")),
                pgm(b"P5 1 1 255\n\xfe"),
            ],
            "image",
            "outside the upload",
        ),
        (
            vec![y(&yaml.replace("0.65", "1.5")), pgm(b"P5 1 1 255\n\xfe")],
            "occupied_thresh",
            "[0, 1]",
        ),
        (
            vec![y(&yaml.replace("0.196", "0.9")), pgm(b"P5 1 1 255\n\xfe")],
            "free_thresh",
            "above",
        ),
        (
            vec![y(&yaml.replace("0.05", ".nan")), pgm(b"P5 1 1 255\n\xfe")],
            "resolution",
            "finite",
        ),
        (
            vec![y(&yaml.replace("0.05", "-0.05")), pgm(b"P5 1 1 255\n\xfe")],
            "resolution",
            "> 0",
        ),
        (vec![w("Rock { }")], "RectangleArena", "no floor"),
        (
            vec![y(yaml), pgm(b"P5 2 1 255\n\x00\x00")],
            "map",
            "no free cell",
        ),
        (
            vec![y(yaml), pgm(b"P5 3 1 255\n\xfe\xfe\xfe")],
            "start",
            "clearance",
        ),
        (
            vec![w("RectangleArena { floorSize 4 4 ")],
            "file",
            "unbalanced",
        ),
        (
            vec![w("RectangleArena { } Group { children [ USE ghost ] }")],
            "USE",
            "unknown DEF",
        ),
        (
            vec![w(
                "RectangleArena { floorSize 4 4 } SolidBox { translation 1 1 0.5 size 1 1 1 } RescueVictimFaceUp { translation 1 1 0.2 } Mavic2Pro { translation -1 -1 0.1 } SurveyorSrv1 { translation -1.5 -1.5 0 }",
            )],
            "victims[0].position",
            "inside",
        ),
        (
            vec![("r.map", data("movingai/room-64-64-8.map"))],
            "victims",
            "--victims",
        ),
        (vec![("notes.txt", b"hello".to_vec())], "file", "not a site"),
        (vec![], "file", "no file"),
    ];
    for (files, field, words) in cases {
        let fields: &[(&str, &str)] = if field == "victims" || field == "victims[0].position" {
            &[]
        } else {
            &[("victims", "1")]
        };
        let (s, e) = upload(&app, &files, fields).await;
        assert_eq!(s, 422, "{field}: {e}");
        assert_eq!(e["error"]["field"], field, "{e}");
        let msg = e["error"]["message"].as_str().unwrap();
        assert!(msg.contains(words), "{field}: {msg}");
    }
    // Bad options are named too.
    let map = (
        "m.map",
        b"type octile\nheight 4\nwidth 6\nmap\n@@@@@@\n@....@\n@....@\n@@@@@@\n".to_vec(),
    );
    for (k, v) in [
        ("victims", "many"),
        ("wall_height", "NaN"),
        ("cell_m", "x"),
        ("start", "1"),
        ("colour", "red"),
    ] {
        let (s, e) = upload(&app, std::slice::from_ref(&map), &[(k, v)]).await;
        assert_eq!((s, e["error"]["field"].as_str()), (422, Some(k)), "{e}");
    }
    assert!(stored(&app).await.is_empty(), "nothing stored");
    let (s, _) = app.get_json("/healthz").await;
    assert_eq!(s, 200, "the server is unharmed");
}

/// A sweep over the layouts of a stored imported site runs every team on each layout with
/// the same seeds (paired), every layout keeping the site's walls and unknown space while
/// its victims are drawn anew, and different layout seeds draw different layouts.
#[tokio::test]
async fn a_sweep_over_layouts_of_an_imported_site_is_paired_and_keeps_the_walls() {
    let app = spawn_app().await;
    let (s, site) = upload(
        &app,
        &[("room.map", data("movingai/room-64-64-8.map"))],
        &[("victims", "2"), ("seed", "3"), ("name", "room")],
    )
    .await;
    assert_eq!(s, 201, "{site}");
    let (_, spec) = app.get_json("/api/scenarios/room").await;
    let body = json!({
        "base": {"scenario": "room", "time_limit_s": 2.0,
                 "layouts": {"count": 2, "rocks": [0, 1], "victims": [2, 3]}},
        "axes": {"layouts.seed": [1, 2]},
        "teams": ["uav_ugv", "slam_ugv"],
        "count": 1,
    });
    let (s, accepted) = app.post_json("/api/sweeps", &body).await;
    assert_eq!(s, 202, "{accepted}");
    assert_eq!(
        accepted["mission_count"], 8,
        "points × layouts × teams × seeds"
    );
    let id = accepted["id"].as_str().unwrap().to_string();
    let sweep = app.wait_sweep(&id).await;
    let points = sweep["points"].as_array().unwrap();
    assert_eq!(points.len(), 2, "{sweep}");
    for p in points {
        assert_eq!(p["scenario"], "room", "a point on layouts names its site");
        assert_eq!(p["paired"]["layouts"], 2, "{p}");
        assert_eq!(p["paired"]["pairs"], 2, "2 layouts × 1 seed");
    }
    let (s, list) = app
        .get_json(&format!("/api/missions?batch={id}&limit=100"))
        .await;
    assert_eq!(s, 200, "{list}");
    let missions = list["missions"].as_array().unwrap();
    assert_eq!(missions.len(), 8);
    assert!(
        missions.iter().all(|m| m["status"] == "finished"),
        "{missions:?}"
    );
    let mut runs: std::collections::BTreeMap<String, Vec<String>> = Default::default();
    for m in missions {
        let name = m["scenario"].as_str().unwrap().to_owned();
        let (base, _) = sim_core::scenario::layout_family(&name).expect("a layout's name");
        assert_eq!(base, "room");
        runs.entry(name).or_default().push(m["team"].to_string());
    }
    assert_eq!(runs.len(), 4, "four distinct layouts: {runs:?}");
    for teams in runs.values() {
        let mut t = teams.clone();
        t.sort();
        t.dedup();
        assert_eq!(t.len(), 2, "each layout run by both teams: {runs:?}");
    }
    // The layouts run are the library's layouts of the site (a sweep's layouts are
    // regenerated, not stored): each keeps the site's walls and unknown space and draws
    // its own victims.
    let fixed = |s: &sim_core::Scenario| {
        s.obstacles
            .iter()
            .filter(|o| {
                matches!(o, sim_core::scenario::Obstacle::Box(b)
                    if matches!(b.name.as_deref(), Some("wall" | "unknown")))
            })
            .cloned()
            .collect::<Vec<_>>()
    };
    let site: sim_core::Scenario = serde_json::from_value(spec.clone()).unwrap();
    assert!(!fixed(&site).is_empty());
    let mut victims = std::collections::BTreeSet::new();
    let mut hashes = std::collections::BTreeSet::new();
    for seed in [1, 2] {
        let params = sim_core::scenario::LayoutParams {
            count: 2,
            rocks: [0, 1],
            victims: [2, 3],
            seed,
        };
        for i in 0..2 {
            let l = sim_core::scenario::layout(&site, &params, i).unwrap();
            assert_eq!(fixed(&l), fixed(&site), "walls kept");
            assert!((2..=3).contains(&l.victims.len()));
            victims.insert(format!("{:?}", l.victims));
            hashes.insert(l.content_hash());
        }
    }
    let ran: std::collections::BTreeSet<String> = missions
        .iter()
        .map(|m| m["result"]["scenario_hash"].as_str().unwrap().to_owned())
        .collect();
    assert_eq!(ran, hashes, "the missions ran on the site's layouts");
    assert_eq!(victims.len(), 4, "victims drawn anew per layout");
    // The room's walls cut the SLAM robot's fixed lanes: the comparisons say so in words,
    // for the sweep's points and for the site's group.
    let blocked = |groups: &Value| {
        groups
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|g| g["warnings"].as_array().unwrap().clone())
            .filter(|w| w["code"] == "scan_path_blocked")
            .map(|w| w["message"].as_str().unwrap().to_owned())
            .collect::<Vec<_>>()
    };
    let (s, point) = app.get_json(&format!("/api/sweeps/{id}/points/0")).await;
    assert_eq!(s, 200, "{point}");
    let said = blocked(&point["groups"]);
    assert_eq!(said.len(), 1, "{point}");
    assert!(
        said[0].starts_with("slam_ugv's fixed scan path"),
        "{}",
        said[0]
    );
    let (s, cmp) = app.get_json("/api/comparisons?scenario=room").await;
    assert_eq!(s, 200, "{cmp}");
    assert!(!blocked(&cmp["groups"]).is_empty(), "{cmp}");
    // Not on the study's floor.
    let (s, b) = app
        .post_json(
            "/api/batches",
            &json!({"scenario": "scenario-1", "teams": ["uav_ugv", "slam_ugv"], "seeds": [0], "time_limit_s": 2}),
        )
        .await;
    assert_eq!(s, 202, "{b}");
    let view = app.wait_batch(b["id"].as_str().unwrap()).await;
    assert!(!view["comparison"].as_array().unwrap().is_empty(), "{view}");
    assert!(blocked(&view["comparison"]).is_empty(), "{view}");
}
