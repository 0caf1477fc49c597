//! MCAP recordings and the live Foxglove view: every exported file is read back by an
//! independent reader (Python's `mcap` package, `support/read_mcap.py`) and checked against
//! the mission's frames and events (channel and schema list, counts per channel, time
//! order, first and last poses, a grid cell, metadata); `recording.mcap` answers Range
//! requests (206 + `Content-Range`, 200, 416); `sar export` and `sar run --mcap` write the
//! same kind of file; a Foxglove WebSocket client subscribed to `/tf` receives poses in
//! time order until the mission ends.
//!
//! The reader is found at `$SAR_MCAP_PYTHON`, else `.ci/venv/bin/python`, else `python3`;
//! without the package the file checks are skipped with a message, unless
//! `SAR_REQUIRE_MCAP_READER=1` (set by `.ci/run`, which installs it).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use crate::support::process::run_to_exit;
use crate::support::{TestApp, spawn_app, spawn_app_with};
use futures::{SinkExt, StreamExt};
use sar_server::recording::channels::{GRID_PERIOD_S, STATE_PERIOD_S, TF_WINDOW_S};
use serde_json::{Value, json};
use tokio_tungstenite::tungstenite::Message;
use tokio_tungstenite::tungstenite::client::IntoClientRequest;

fn python() -> PathBuf {
    if let Ok(p) = std::env::var("SAR_MCAP_PYTHON") {
        return PathBuf::from(p);
    }
    let venv = Path::new(env!("CARGO_MANIFEST_DIR")).join("../.ci/venv/bin/python");
    if venv.exists() {
        return venv;
    }
    PathBuf::from("python3")
}

/// The independent reader's view of `file`; `None` (after saying why) when the reader
/// is not installed and not required.
pub(crate) fn read_mcap(file: &Path) -> Option<Value> {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/support/read_mcap.py");
    let out = Command::new(python())
        .arg(&script)
        .arg(file)
        .output()
        .expect("running the Python MCAP reader");
    let required = std::env::var("SAR_REQUIRE_MCAP_READER").is_ok_and(|v| v == "1");
    if out.status.code() == Some(3) {
        assert!(
            !required,
            "SAR_REQUIRE_MCAP_READER=1 but Python's mcap package is missing ({})",
            python().display()
        );
        eprintln!(
            "SKIPPED the MCAP file checks: Python's `mcap` package is not installed for {} \
             (pip install mcap zstandard, or run .ci/run)",
            python().display()
        );
        return None;
    }
    assert!(
        out.status.success(),
        "read_mcap.py failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    Some(serde_json::from_slice(&out.stdout).expect("reader output is JSON"))
}

/// The team flies a UAV (either drone kind).
fn has_uav(team: &str) -> bool {
    team.starts_with("uav_")
}

fn topics_of(team: &str) -> Vec<&'static str> {
    if team == "uav_explorer_ugv" {
        // The explorer's channels and the UAV's path.
        let mut t = topics_of("explorer_ugv");
        t.push("/uav/path");
        t.sort();
        return t;
    }
    let mut t = match team {
        "uav_ugv" => vec![
            "/tf",
            "/scene",
            "/uav/path",
            "/ugv/path",
            "/ugv/target",
            "/events",
            "/state",
        ],
        "explorer_ugv" => vec![
            "/tf",
            "/scene",
            "/ugv/path",
            "/ugv/target",
            "/slam/grid",
            "/explorer/seen",
            "/explorer/frontiers",
            "/explorer/estimates",
            "/events",
            "/state",
        ],
        _ => vec![
            "/tf",
            "/scene",
            "/ugv/path",
            "/ugv/target",
            "/slam/grid",
            "/events",
            "/state",
        ],
    };
    t.sort();
    t
}

fn schema_of(topic: &str) -> &'static str {
    match topic {
        "/tf" => "foxglove.FrameTransforms",
        "/scene" | "/ugv/target" | "/explorer/frontiers" | "/explorer/estimates" => {
            "foxglove.SceneUpdate"
        }
        "/uav/path" | "/ugv/path" => "foxglove.PosesInFrame",
        "/slam/grid" | "/explorer/seen" => "foxglove.Grid",
        "/events" => "foxglove.Log",
        "/state" => "sar.MissionState",
        other => panic!("unexpected topic {other}"),
    }
}

fn close(a: f64, b: f64, what: &str) {
    assert!((a - b).abs() <= 1e-4, "{what}: {a} vs {b}");
}

fn ns_of(started_at_ms: i64, t: f64) -> u64 {
    started_at_ms as u64 * 1_000_000 + (t * 1e9).round() as u64
}

/// How many `/scene` messages the recording should hold: one at the first frame, then
/// one per frame at which the victims' states, the UGV's target or detour, or the number
/// of detections so far changed.
fn scene_changes(frames: &[Value], events: &[Value]) -> usize {
    let mut last: Option<String> = None;
    let mut n = 0;
    for f in frames {
        let t = f["t"].as_f64().unwrap();
        let detections = events
            .iter()
            .filter(|e| e["kind"] == "victim_detected" && e["t"].as_f64().unwrap() <= t)
            .count();
        let victims: Vec<(bool, bool)> = f["victims"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| (v["tagged"] == true, v["reached"] == true))
            .collect();
        let key = format!("{victims:?}|{detections}");
        if last.as_ref() != Some(&key) {
            n += 1;
            last = Some(key);
        }
    }
    n
}

/// Messages `key` of the frames changes (the first frame counts): the `/ugv/target` and,
/// for a file, the `/slam/grid` messages expected.
fn changes(frames: &[Value], key: impl Fn(&Value) -> Option<String>) -> u64 {
    let mut last: Option<String> = None;
    let mut n = 0;
    for f in frames {
        let Some(k) = key(f) else { continue };
        if last.as_ref() != Some(&k) {
            n += 1;
            last = Some(k);
        }
    }
    n
}

/// Check a read-back file against the frames, events and result it was written from.
fn check_file(
    r: &Value,
    team: &str,
    frames: &[Value],
    events: &[Value],
    result: &Value,
    started_at_ms: i64,
) {
    // Summary: channels and schemas.
    let mut topics: Vec<&str> = r["channels"]
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    topics.sort();
    assert_eq!(topics, topics_of(team));
    for (topic, c) in r["channels"].as_object().unwrap() {
        assert_eq!(c["schema"], schema_of(topic), "{topic}");
        assert_eq!(c["message_encoding"], "json", "{topic}");
    }
    for s in r["schemas"].as_object().unwrap().values() {
        assert_eq!(s["encoding"], "jsonschema");
        assert_eq!(s["schema"]["title"], s["name"]);
    }
    assert!(r["chunk_indexes"].as_u64().unwrap() >= 1, "no chunk index");
    assert_eq!(r["chunk_compression"], json!(["zstd"]));

    // Counts per channel, against the frames and events, and against the statistics.
    let counts = &r["counts"];
    let n = frames.len() as u64;
    let distinct = |period: f64| -> u64 {
        let mut buckets: Vec<i64> = frames
            .iter()
            .map(|f| (f["t"].as_f64().unwrap() / period).floor() as i64)
            .collect();
        buckets.dedup();
        buckets.len() as u64
    };
    // A file's `/tf` message holds the transforms of one window, `/state` comes at a
    // lower rate (see `recording::channels`).
    assert_eq!(counts["/tf"], distinct(TF_WINDOW_S));
    assert_eq!(counts["/state"], distinct(STATE_PERIOD_S));
    assert_eq!(counts["/events"], events.len() as u64);
    assert_eq!(counts["/scene"], scene_changes(frames, events) as u64);
    let targets = changes(frames, |f| {
        Some(format!("{}|{}", f["ugv"]["target"], f["ugv"]["detour"]))
    });
    assert_eq!(counts["/ugv/target"], targets);
    if team != "uav_ugv" {
        // A file writes a grid that changed, at most every GRID_PERIOD_S.
        let (mut grids, mut last, mut at) = (0, String::new(), f64::NEG_INFINITY);
        for f in frames {
            let Some(g) = f.get("grid") else { continue };
            let (cells, t) = (g["cells"].to_string(), f["t"].as_f64().unwrap());
            if cells != last && t - at >= GRID_PERIOD_S - 1e-9 {
                grids += 1;
                (last, at) = (cells, t);
            }
        }
        assert!(grids > 0);
        assert_eq!(counts["/slam/grid"], grids);
    }
    assert!(counts["/ugv/path"].as_u64().unwrap() >= 1);
    assert_eq!(
        &r["statistics"]["per_topic"], counts,
        "statistics vs messages"
    );
    assert!(r["time_ordered"] == true, "messages out of time order");
    // Every frame's transforms, each stamped with its frame's time, none before the
    // message that carries it is logged.
    let mut children = vec!["ugv"];
    if has_uav(team) {
        children.push("uav");
    }
    for child in &children {
        let c = &r["tf"][child];
        assert_eq!(c["count"], n, "world → {child}");
        assert!(
            c["ordered"] == true && c["not_before_log"] == true,
            "world → {child}: {c}"
        );
    }
    assert_eq!(r["tf"]["map"]["count"], counts["/tf"]);

    // Log times: start + simulated time; first and last poses.
    let (first, last) = (&frames[0], frames.last().unwrap());
    // The first message is the first frame's, or an event before it.
    let first_t = events
        .first()
        .map_or(f64::INFINITY, |e| e["t"].as_f64().unwrap())
        .min(first["t"].as_f64().unwrap());
    assert_eq!(
        r["statistics"]["message_start_time"].as_u64().unwrap(),
        ns_of(started_at_ms, first_t)
    );
    for (end, f) in [("first", first), ("last", last)] {
        let stamp = |tf: &Value| {
            tf["timestamp"]["sec"].as_u64().unwrap() * 1_000_000_000
                + tf["timestamp"]["nsec"].as_u64().unwrap()
        };
        let ugv = &r["tf"]["ugv"][end];
        assert_eq!(stamp(ugv), ns_of(started_at_ms, f["t"].as_f64().unwrap()));
        assert_eq!(ugv["parent_frame_id"], "world");
        close(
            ugv["translation"]["x"].as_f64().unwrap(),
            f["ugv"]["position"][0].as_f64().unwrap(),
            "ugv x",
        );
        close(
            ugv["translation"]["y"].as_f64().unwrap(),
            f["ugv"]["position"][1].as_f64().unwrap(),
            "ugv y",
        );
        let yaw = f["ugv"]["yaw"].as_f64().unwrap();
        close(
            ugv["rotation"]["z"].as_f64().unwrap(),
            (0.5 * yaw).sin(),
            "ugv yaw",
        );
        close(
            r["tf"]["map"][end]["rotation"]["w"].as_f64().unwrap(),
            1.0,
            "world → map",
        );
        if has_uav(team) {
            let uav = &r["tf"]["uav"][end];
            assert_eq!(stamp(uav), stamp(ugv));
            for (k, axis) in ["x", "y", "z"].into_iter().enumerate() {
                close(
                    uav["translation"][axis].as_f64().unwrap(),
                    f["uav"]["position"][k].as_f64().unwrap(),
                    "uav position",
                );
            }
        }
    }
    // The last state: its frame's victims, the distance the poses up to it add up to.
    let state = &r["last"]["/state"]["message"];
    let k = frames
        .iter()
        .position(|f| f["t"] == state["t"])
        .expect("the last state's frame");
    let reached = frames[k]["victims"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|v| v["reached"] == true)
        .count();
    assert_eq!(state["victims_reached"], reached as u64, "{state}");
    assert_eq!(state["ugv"]["state"], frames[k]["ugv"]["state"]);
    let travelled: f64 = frames[..=k]
        .windows(2)
        .map(|w| {
            let (a, b) = (&w[0]["ugv"]["position"], &w[1]["ugv"]["position"]);
            (a[0].as_f64().unwrap() - b[0].as_f64().unwrap())
                .hypot(a[1].as_f64().unwrap() - b[1].as_f64().unwrap())
        })
        .sum();
    assert!(
        (state["ugv"]["distance_m"].as_f64().unwrap() - travelled).abs() <= 5e-4 + 1e-12,
        "UGV distance {} vs {travelled} from the frames",
        state["ugv"]["distance_m"]
    );
    assert!(travelled <= result["ugv_path_m"].as_f64().unwrap() + 1e-6);
    // The last path ends at the last pose.
    let path = &r["last"]["/ugv/path"]["message"]["poses"];
    let end = path.as_array().unwrap().last().unwrap();
    close(
        end["position"]["x"].as_f64().unwrap(),
        last["ugv"]["position"][0].as_f64().unwrap(),
        "path end x",
    );

    // Grid: size and one known cell against the frame it came from.
    if team != "uav_ugv" {
        use base64::Engine;
        let g = &r["last"]["/slam/grid"];
        let t_ns = g["log_time"].as_u64().unwrap();
        let frame = frames
            .iter()
            .find(|f| ns_of(started_at_ms, f["t"].as_f64().unwrap()) == t_ns)
            .expect("the grid's frame");
        let grid = &frame["grid"];
        let n = grid["n"].as_u64().unwrap() as usize;
        let msg = &g["message"];
        assert_eq!(msg["column_count"], n as u64);
        assert_eq!(msg["cell_stride"], 4);
        assert_eq!(msg["row_stride"], 4 * n as u64);
        assert_eq!(msg["fields"][0]["type"], 7);
        let data = base64::engine::general_purpose::STANDARD
            .decode(msg["data"].as_str().unwrap())
            .unwrap();
        assert_eq!(data.len(), n * n * 4);
        let cells = grid["cells"].as_array().unwrap();
        // A cell that is known (not −1) and off the diagonal, so that a transposition
        // would show.
        let (i, j) = (0..n * n)
            .map(|k| (k / n, k % n))
            .find(|&(i, j)| {
                i != j
                    && cells[i * n + j].as_f64().unwrap() >= 0.0
                    && cells[j * n + i] != cells[i * n + j]
            })
            .expect("an asymmetric known cell");
        // Foxglove: row j (along y), column i (along x).
        let off = (j * n + i) * 4;
        let v = f32::from_le_bytes(data[off..off + 4].try_into().unwrap());
        // The frame's JSON has the f32 in its shortest form: compare as f32.
        assert_eq!(
            v,
            cells[i * n + j].as_f64().unwrap() as f32,
            "cell ({i}, {j})"
        );
        close(
            msg["pose"]["position"]["x"].as_f64().unwrap(),
            grid["bounds"][0].as_f64().unwrap(),
            "grid origin x",
        );
        close(
            msg["pose"]["position"]["y"].as_f64().unwrap(),
            grid["bounds"][2].as_f64().unwrap(),
            "grid origin y",
        );
    }

    // Metadata records.
    let meta = &r["metadata"];
    for name in ["scenario", "options", "mission", "result"] {
        assert!(meta.get(name).is_some(), "no metadata '{name}': {meta}");
    }
    assert_eq!(meta["options"]["team"], team);
    assert_eq!(meta["options"]["seed"], result["seed"].to_string());
    assert_eq!(meta["mission"]["sim_core_version"], result["version"]);
    // The server records which simulation code produced the result.
    assert_eq!(result["sim_build"], sar_server::provenance::SIM_BUILD);
    let stored: Value = serde_json::from_str(meta["result"]["json"].as_str().unwrap()).unwrap();
    assert_eq!(stored["outcome"], result["outcome"]);
    assert_eq!(stored["sim_time_s"], result["sim_time_s"]);
    let scenario: Value = serde_json::from_str(meta["scenario"]["json"].as_str().unwrap()).unwrap();
    assert_eq!(scenario["name"], result["scenario"]);
}

async fn run_mission(app: &TestApp, team: &str, time_limit: f64) -> (String, Value) {
    let (status, m) = app
        .post_json(
            "/api/missions",
            &json!({"scenario": "scenario-2", "team": team, "seed": 3, "time_limit_s": time_limit}),
        )
        .await;
    assert_eq!(status, 202, "{m}");
    let id = m["id"].as_str().unwrap().to_string();
    let done = app.wait_finished(&id).await;
    assert_eq!(done["status"], "finished", "{done}");
    (id, done)
}

fn started_ms(mission: &Value) -> i64 {
    let s = mission["started_at"].as_str().expect("started_at");
    let t = time::OffsetDateTime::parse(s, &time::format_description::well_known::Rfc3339).unwrap();
    (t.unix_timestamp_nanos() / 1_000_000) as i64
}

pub(crate) async fn download(app: &TestApp, id: &str) -> Vec<u8> {
    let resp = app
        .client
        .get(app.url(&format!("/api/missions/{id}/recording.mcap")))
        .send()
        .await
        .unwrap();
    assert_eq!(resp.status(), 200);
    assert_eq!(resp.headers()["content-type"], "application/octet-stream");
    assert!(
        resp.headers()["content-disposition"]
            .to_str()
            .unwrap()
            .contains(".mcap")
    );
    resp.bytes().await.unwrap().to_vec()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn exported_recordings_read_back_with_an_independent_reader() {
    let app = spawn_app().await;
    let dir = tempfile::tempdir().unwrap();
    for (team, limit) in [
        ("uav_ugv", 60.0),
        ("slam_ugv", 60.0),
        ("explorer_ugv", 30.0),
        ("uav_explorer_ugv", 30.0),
    ] {
        let (id, mission) = run_mission(&app, team, limit).await;
        let bytes = download(&app, &id).await;
        assert_eq!(&bytes[..8], b"\x89MCAP0\r\n", "MCAP magic");
        let (_, replay) = app.get_json(&format!("/api/missions/{id}/frames")).await;
        let frames = replay["frames"].as_array().unwrap();
        let events = replay["events"].as_array().unwrap();
        let file = dir.path().join(format!("{team}.mcap"));
        std::fs::write(&file, &bytes).unwrap();

        // `sar export` against the service's database (running) writes the same bytes.
        let exported = dir.path().join(format!("{team}-export.mcap"));
        let (status, out, err) = run_to_exit(&[
            "export",
            "--mission",
            &id,
            "--mcap",
            exported.to_str().unwrap(),
            "--db",
            app.db.to_str().unwrap(),
        ]);
        assert!(status.success(), "sar export: {err}");
        assert!(out.contains("wrote"), "{out}");
        assert_eq!(
            std::fs::read(&exported).unwrap(),
            bytes,
            "sar export vs the API"
        );

        if let Some(r) = read_mcap(&file) {
            check_file(
                &r,
                team,
                frames,
                events,
                &mission["result"],
                started_ms(&mission),
            );
            assert_eq!(r["metadata"]["mission"]["id"], id);
        }
    }
}

/// The messages of an MCAP file read with the Rust `mcap` crate (not our writer's code):
/// per topic, its schema name and its (log time, JSON) messages in file order.
fn rust_read(bytes: &[u8]) -> std::collections::BTreeMap<String, (String, Vec<(u64, Value)>)> {
    let mut topics = std::collections::BTreeMap::new();
    for m in mcap::MessageStream::new(bytes).expect("an MCAP file") {
        let m = m.expect("a readable message");
        let schema = m
            .channel
            .schema
            .as_ref()
            .map_or(String::new(), |s| s.name.clone());
        let entry = topics
            .entry(m.channel.topic.clone())
            .or_insert_with(|| (schema, Vec::new()));
        let body: Value = serde_json::from_slice(&m.data).expect("a JSON message");
        entry.1.push((m.log_time, body));
    }
    topics
}

/// An explorer's file has its seen layer, frontiers and fused estimates on channels of
/// their own, each message matching the frame it was written from: the seen grid cell
/// for cell, a cube per frontier cell, a disc per estimate; written when they changed, at
/// most every `GRID_PERIOD_S` (read by the `mcap` crate; the Python reader's checks of
/// the same file are in `exported_recordings_read_back_with_an_independent_reader`).
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_explorer_file_has_its_seen_layer_frontiers_and_estimates() {
    use base64::Engine;
    let app = spawn_app().await;
    let (id, mission) = run_mission(&app, "explorer_ugv", 30.0).await;
    let bytes = download(&app, &id).await;
    let (_, replay) = app.get_json(&format!("/api/missions/{id}/frames")).await;
    let frames = replay["frames"].as_array().unwrap();
    let started = started_ms(&mission);
    let topics = rust_read(&bytes);
    let names: Vec<&str> = topics.keys().map(String::as_str).collect();
    assert_eq!(names, topics_of("explorer_ugv"));
    for (topic, (schema, _)) in &topics {
        assert_eq!(schema, schema_of(topic), "{topic}");
    }

    // When: the frames whose layers changed, at most every GRID_PERIOD_S.
    let (mut due, mut last, mut at) = (Vec::new(), String::new(), f64::NEG_INFINITY);
    for f in frames {
        let Some(layers) = f.get("grid").and_then(|g| g.get("explorer")) else {
            continue;
        };
        let (key, t) = (layers.to_string(), f["t"].as_f64().unwrap());
        if key != last && t - at >= GRID_PERIOD_S - 1e-9 {
            due.push(f);
            (last, at) = (key, t);
        }
    }
    assert!(due.len() >= 2, "the layers changed {} times", due.len());
    for topic in [
        "/explorer/seen",
        "/explorer/frontiers",
        "/explorer/estimates",
    ] {
        let times: Vec<u64> = topics[topic].1.iter().map(|(t, _)| *t).collect();
        let want: Vec<u64> = due
            .iter()
            .map(|f| ns_of(started, f["t"].as_f64().unwrap()))
            .collect();
        assert_eq!(times, want, "{topic}");
    }

    // What: the last of each against its frame.
    let frame = due.last().unwrap();
    let (grid, layers) = (&frame["grid"], &frame["grid"]["explorer"]);
    let n = grid["n"].as_u64().unwrap() as usize;
    let seen_msg = &topics["/explorer/seen"].1.last().unwrap().1;
    assert_eq!(seen_msg["fields"][0]["name"], "seen");
    assert_eq!(seen_msg["column_count"], n as u64);
    let data = base64::engine::general_purpose::STANDARD
        .decode(seen_msg["data"].as_str().unwrap())
        .unwrap();
    assert_eq!(data.len(), n * n * 4);
    let seen = layers["seen"].as_array().unwrap();
    let mut seen_cells = 0;
    for i in 0..n {
        for j in 0..n {
            // Foxglove: row j (along y), column i (along x).
            let off = (j * n + i) * 4;
            let v = f32::from_le_bytes(data[off..off + 4].try_into().unwrap());
            assert_eq!(
                v,
                seen[i * n + j].as_u64().unwrap() as f32,
                "cell ({i}, {j})"
            );
            seen_cells += usize::from(v == 1.0);
        }
    }
    assert!(seen_cells > 0, "nothing seen after {} s", frame["t"]);

    let frontiers = &topics["/explorer/frontiers"].1.last().unwrap().1;
    let cubes = frontiers["entities"][0]["cubes"].as_array().unwrap();
    let want = layers["frontiers"].as_array().unwrap();
    assert_eq!(cubes.len(), want.len());
    if let (Some(c), Some(w)) = (cubes.first(), want.first()) {
        close(
            c["pose"]["position"]["x"].as_f64().unwrap(),
            w[0].as_f64().unwrap(),
            "frontier x",
        );
        close(
            c["pose"]["position"]["y"].as_f64().unwrap(),
            w[1].as_f64().unwrap(),
            "frontier y",
        );
    }

    let estimates = &topics["/explorer/estimates"].1.last().unwrap().1;
    let discs = estimates["entities"].as_array().unwrap();
    let want = layers["estimates"].as_array().unwrap();
    assert_eq!(discs.len(), want.len());
    for (d, e) in discs.iter().zip(want) {
        let p = &d["spheres"][0]["pose"]["position"];
        close(
            p["x"].as_f64().unwrap(),
            e["position"][0].as_f64().unwrap(),
            "estimate x",
        );
        close(
            p["y"].as_f64().unwrap(),
            e["position"][1].as_f64().unwrap(),
            "estimate y",
        );
    }
    // Some estimate was made over the whole mission (scenario-2's victims are in view).
    assert!(
        topics["/explorer/estimates"]
            .1
            .iter()
            .any(|(_, m)| !m["entities"].as_array().unwrap().is_empty()),
        "no estimate in the file"
    );
}

/// A team of several: every robot has a frame of its own in the file's `/tf` (`uav1`,
/// `ugv1` beside `uav`, `ugv`), a transform per frame, in order, at the frame's pose — read
/// by the independent reader.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn every_robot_of_a_team_has_its_own_frame_in_the_file() {
    let app = spawn_app().await;
    let (id, _) = run_mission(&app, "2uav_2ugv", 20.0).await;
    let bytes = download(&app, &id).await;
    let (_, replay) = app.get_json(&format!("/api/missions/{id}/frames")).await;
    let frames = replay["frames"].as_array().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("team.mcap");
    std::fs::write(&file, &bytes).unwrap();
    let Some(r) = read_mcap(&file) else { return };
    let mut children: Vec<&str> = r["tf"]
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    children.sort();
    assert_eq!(children, ["map", "uav", "uav1", "ugv", "ugv1"]);
    for child in ["uav", "uav1", "ugv", "ugv1"] {
        let c = &r["tf"][child];
        assert_eq!(c["count"], frames.len(), "world → {child}");
        assert!(
            c["ordered"] == true && c["not_before_log"] == true,
            "world → {child}: {c}"
        );
    }
    let last = frames.last().unwrap();
    for (child, at) in [
        ("uav1", &last["other_uavs"][0]),
        ("ugv1", &last["other_ugvs"][0]),
    ] {
        let tf = &r["tf"][child]["last"];
        for (axis, k) in [("x", 0), ("y", 1)] {
            close(
                tf["translation"][axis].as_f64().unwrap(),
                at["position"][k].as_f64().unwrap(),
                child,
            );
        }
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn recordings_are_served_in_ranges_and_only_when_finished() {
    let app = spawn_app().await;
    let (id, _) = run_mission(&app, "slam_ugv", 20.0).await;
    let url = app.url(&format!("/api/missions/{id}/recording.mcap"));
    let whole = download(&app, &id).await;
    let len = whole.len();

    let resp = app
        .client
        .get(&url)
        .header("range", "bytes=0-99")
        .send()
        .await
        .unwrap();
    assert_eq!(resp.status(), 206);
    assert_eq!(
        resp.headers()["content-range"],
        format!("bytes 0-99/{len}").as_str()
    );
    assert_eq!(resp.bytes().await.unwrap().as_ref(), &whole[..100]);

    // The end of the file, as a player reading the footer asks for it.
    let resp = app
        .client
        .get(&url)
        .header("range", "bytes=-37")
        .send()
        .await
        .unwrap();
    assert_eq!(resp.status(), 206);
    assert_eq!(resp.bytes().await.unwrap().as_ref(), &whole[len - 37..]);

    // A whole GET: 200 with the length and Accept-Ranges, not recompressed.
    let resp = app
        .client
        .get(&url)
        .header("accept-encoding", "gzip")
        .send()
        .await
        .unwrap();
    assert_eq!(resp.status(), 200);
    assert_eq!(resp.headers()["accept-ranges"], "bytes");
    assert_eq!(resp.headers()["content-length"], len.to_string().as_str());
    assert!(resp.headers().get("content-encoding").is_none());

    let resp = app
        .client
        .get(&url)
        .header("range", format!("bytes={}-{}", len + 10, len + 20))
        .send()
        .await
        .unwrap();
    assert_eq!(resp.status(), 416);
    assert_eq!(
        resp.headers()["content-range"],
        format!("bytes */{len}").as_str()
    );

    // Unknown mission: 404; a queued one (no workers free to run it): 409.
    let (status, body) = app
        .get_json("/api/missions/0190a000-0000-7000-8000-000000000000/recording.mcap")
        .await;
    assert_eq!(status, 404, "{body}");
    let stopped = spawn_app_with(|c| c.workers = 0).await;
    let (_, m) = stopped
        .post_json(
            "/api/missions",
            &json!({"scenario": "scenario-1", "team": "slam_ugv"}),
        )
        .await;
    let (status, body) = stopped
        .get_json(&format!(
            "/api/missions/{}/recording.mcap",
            m["id"].as_str().unwrap()
        ))
        .await;
    assert_eq!(status, 409, "{body}");
    assert_eq!(body["error"]["code"], "not_finished");
}

#[test]
fn sar_run_writes_an_mcap_of_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let mcap = dir.path().join("run.mcap");
    let trace = dir.path().join("run.json");
    let (status, out, err) = run_to_exit(&[
        "run",
        "--scenario",
        "scenario-1",
        "--team",
        "uav_ugv",
        "--time-limit",
        "30",
        "--json",
        "--trace",
        trace.to_str().unwrap(),
        "--mcap",
        mcap.to_str().unwrap(),
    ]);
    assert!(status.success(), "{err}");
    let result: Value = serde_json::from_str(&out).unwrap();
    let trace: Value = serde_json::from_slice(&std::fs::read(&trace).unwrap()).unwrap();
    let Some(r) = read_mcap(&mcap) else { return };
    let frames = trace["frames"].as_array().unwrap();
    let events = trace["events"].as_array().unwrap();
    let started = r["metadata"]["mission"]["started_at_ms"]
        .as_str()
        .unwrap()
        .parse()
        .unwrap();
    check_file(&r, "uav_ugv", frames, events, &result, started);
    assert_eq!(r["metadata"]["mission"]["id"], "");

    let (status, _, err) = run_to_exit(&[
        "run",
        "--scenario",
        "scenario-1",
        "--team",
        "slam_ugv",
        "--mcap",
        "/nonexistent-dir/x.mcap",
    ]);
    assert_eq!(status.code(), Some(1));
    assert!(err.contains("--mcap"), "{err}");
}

/// An imported site's recording carries its walls and unknown space as scene entities of
/// their own (`site_walls`, `site_unknown`), one cube per box of the scenario with its
/// centre and size, read back by the independent reader.
#[test]
fn an_imported_sites_recording_carries_its_walls_as_scene_entities() {
    let dir = tempfile::tempdir().unwrap();
    let map =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/sites/movingai/room-64-64-8.map");
    let (status, out, err) = run_to_exit(&[
        "scenario",
        "import",
        map.to_str().unwrap(),
        "--victims",
        "2",
    ]);
    assert!(status.success(), "{err}");
    let site = dir.path().join("room.json");
    std::fs::write(&site, &out).unwrap();
    let spec: Value = serde_json::from_str(&out).unwrap();
    let boxes_named = |name: &str| -> Vec<(Vec<f64>, Vec<f64>)> {
        let mut v: Vec<(Vec<f64>, Vec<f64>)> = spec["obstacles"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|o| o["name"] == name)
            .map(|o| {
                let f = |k: &str| -> Vec<f64> {
                    o[k].as_array()
                        .unwrap()
                        .iter()
                        .map(|x| x.as_f64().unwrap())
                        .collect()
                };
                (f("position"), f("size"))
            })
            .collect();
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v
    };
    let walls = boxes_named("wall");
    assert!(walls.len() > 10, "{}", walls.len());
    let mcap = dir.path().join("room.mcap");
    let (status, _, err) = run_to_exit(&[
        "run",
        "--scenario-file",
        site.to_str().unwrap(),
        "--team",
        "uav_ugv",
        "--time-limit",
        "2",
        "--json",
        "--mcap",
        mcap.to_str().unwrap(),
    ]);
    assert!(status.success(), "{err}");
    let Some(r) = read_mcap(&mcap) else { return };
    let scene = &r["first"]["/scene"]["message"];
    let entity = |id: &str| {
        scene["entities"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["id"] == id)
            .cloned()
    };
    for (id, name) in [("site_walls", "wall"), ("site_unknown", "unknown")] {
        let want = boxes_named(name);
        let Some(e) = entity(id) else {
            assert!(want.is_empty(), "no {id} entity: {scene}");
            continue;
        };
        assert_eq!(e["frame_id"], "world");
        let mut got: Vec<(Vec<f64>, Vec<f64>)> = e["cubes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| {
                let p = &c["pose"]["position"];
                let z = &c["size"];
                (
                    vec![
                        p["x"].as_f64().unwrap(),
                        p["y"].as_f64().unwrap(),
                        p["z"].as_f64().unwrap(),
                    ],
                    vec![
                        z["x"].as_f64().unwrap(),
                        z["y"].as_f64().unwrap(),
                        z["z"].as_f64().unwrap(),
                    ],
                )
            })
            .collect();
        got.sort_by(|a, b| a.partial_cmp(b).unwrap());
        assert_eq!(got.len(), want.len(), "{id}: one cube per box");
        for (g, w) in got.iter().zip(&want) {
            for (a, b) in g.0.iter().chain(&g.1).zip(w.0.iter().chain(&w.1)) {
                close(*a, *b, id);
            }
        }
    }
    assert!(entity("site_walls").is_some(), "the walls are in the scene");
}

type Socket =
    tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>>;

/// The next message, which must be JSON text.
async fn next_text(ws: &mut Socket, deadline: tokio::time::Instant) -> Value {
    match tokio::time::timeout_at(deadline, ws.next())
        .await
        .expect("in time")
    {
        Some(Ok(Message::Text(t))) => serde_json::from_str(t.as_str()).unwrap(),
        other => panic!("expected text, got {other:?}"),
    }
}

/// A port free right now (the service binds it a moment later).
fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_foxglove_client_receives_tf_in_time_order_until_the_mission_ends() {
    let port = free_port();
    let app = spawn_app_with(|c| c.foxglove_port = Some(port)).await;
    // Paced, so that the client is connected well before the end.
    let (status, m) = app
        .post_json(
            "/api/missions",
            &json!({"scenario": "scenario-1", "team": "uav_ugv", "time_limit_s": 40, "pace": 10}),
        )
        .await;
    assert_eq!(status, 202, "{m}");
    let id = m["id"].as_str().unwrap().to_string();

    let mut req = format!("ws://127.0.0.1:{port}/missions/{id}")
        .into_client_request()
        .unwrap();
    req.headers_mut().insert(
        "sec-websocket-protocol",
        "foxglove.websocket.v1".parse().unwrap(),
    );
    let (mut ws, resp) = tokio_tungstenite::connect_async(req)
        .await
        .expect("connect");
    assert_eq!(
        resp.headers()["sec-websocket-protocol"],
        "foxglove.websocket.v1"
    );

    let deadline = tokio::time::Instant::now() + Duration::from_secs(90);
    let info = next_text(&mut ws, deadline).await;
    assert_eq!(info["op"], "serverInfo", "{info}");
    let adv = next_text(&mut ws, deadline).await;
    assert_eq!(adv["op"], "advertise");
    let tf = adv["channels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["topic"] == "/tf")
        .expect("/tf advertised")
        .clone();
    assert_eq!(tf["schemaName"], "foxglove.FrameTransforms");
    assert_eq!(tf["encoding"], "json");
    ws.send(Message::Text(
        json!({"op": "subscribe", "subscriptions": [{"id": 42, "channelId": tf["id"]}]})
            .to_string()
            .into(),
    ))
    .await
    .unwrap();

    let mut times = Vec::new();
    let mut ended = false;
    let mut close_code = None;
    loop {
        let msg = tokio::time::timeout_at(deadline, ws.next())
            .await
            .expect("in time");
        match msg {
            Some(Ok(Message::Binary(b))) => {
                assert_eq!(b[0], 0x01, "messageData opcode");
                assert_eq!(u32::from_le_bytes(b[1..5].try_into().unwrap()), 42);
                let t = u64::from_le_bytes(b[5..13].try_into().unwrap());
                let body: Value = serde_json::from_slice(&b[13..]).unwrap();
                let transforms = body["transforms"].as_array().unwrap();
                assert!(transforms.iter().any(|t| t["child_frame_id"] == "uav"));
                assert!(!ended, "a message after the end");
                times.push(t);
            }
            Some(Ok(Message::Text(t))) => {
                let v: Value = serde_json::from_str(t.as_str()).unwrap();
                assert_eq!(v["op"], "status", "{v}");
                if v["message"].as_str().unwrap().contains("ended") {
                    ended = true;
                }
            }
            Some(Ok(Message::Close(f))) => {
                close_code = f.map(|f| u16::from(f.code));
                break;
            }
            Some(Ok(_)) => {}
            Some(Err(_)) | None => break,
        }
    }
    assert!(ended, "no end-of-mission status");
    assert_eq!(close_code, Some(1000));
    assert!(times.len() > 50, "only {} /tf messages", times.len());
    assert!(times.windows(2).all(|w| w[0] <= w[1]), "out of time order");
    let mission = app.wait_finished(&id).await;
    let start = started_ms(&mission) as u64 * 1_000_000;
    let sim_end = mission["result"]["sim_time_s"].as_f64().unwrap();
    assert!(times[0] >= start);
    assert!(*times.last().unwrap() <= start + (sim_end * 1e9) as u64 + 1);
}

/// A large grid (issue #37) read back whole: an explorer on a generated 10 × 10 m floor
/// (a 200 × 200-cell map) records key frames and patches of changed tiles; applied in
/// order they give whole grids, the frames window writes each kept frame's grid whole and
/// equal to them, and the MCAP file's `/slam/grid` and `/explorer/seen` messages are the
/// rebuilt grid at their time, cell for cell (a reader that took a patch for the grid
/// would fail all three).
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_large_grid_recorded_as_patches_reads_back_whole() {
    use base64::Engine;
    use sim_core::mission::GridFrame;
    let app = spawn_app().await;
    let (s, site) = app
        .post_json(
            "/api/generator",
            &json!({"seed": 2, "arena_size_m": 10, "rocks": 30, "victims": 3}),
        )
        .await;
    assert_eq!(s, 200, "{site}");
    let (s, m) = app
        .post_json(
            "/api/missions",
            &json!({"scenario_spec": site, "team": "explorer_ugv", "seed": 1,
                    "time_limit_s": 130}),
        )
        .await;
    assert_eq!(s, 202, "{m}");
    let id = m["id"].as_str().unwrap().to_owned();
    let mission = app.wait_finished(&id).await;
    assert_eq!(mission["status"], "finished", "{mission}");
    let (_, replay) = app.get_json(&format!("/api/missions/{id}/frames")).await;
    let frames = replay["frames"].as_array().unwrap();

    // Rebuilt in order: (t, whole grid) at each grid frame.
    let (mut rebuilt, mut whole, mut patches) = (Vec::new(), None::<GridFrame>, 0);
    for f in frames {
        let Some(g) = f.get("grid") else { continue };
        let g: GridFrame = serde_json::from_value(g.clone()).unwrap();
        patches += usize::from(g.patch);
        let w = whole.get_or_insert_with(|| GridFrame::unknown_like(&g));
        w.apply(&g);
        rebuilt.push((f["t"].as_f64().unwrap(), w.clone()));
    }
    let n = rebuilt[0].1.n;
    assert_eq!(n, 200);
    assert!(patches >= 20, "{patches} patches of {}", rebuilt.len());
    assert!(rebuilt.len() - patches >= 2, "a key frame after the first");
    let at = |t: f64| {
        &rebuilt
            .iter()
            .rev()
            .find(|(u, _)| *u <= t + 1e-9)
            .expect("a grid by then")
            .1
    };

    // The window (leaving out the first key frame) writes every kept grid whole.
    let (_, window) = app
        .get_json(&format!("/api/missions/{id}/frames?from_s=0.5"))
        .await;
    let mut kept = 0;
    for f in window["frames"].as_array().unwrap() {
        let Some(g) = f.get("grid") else { continue };
        let g: GridFrame = serde_json::from_value(g.clone()).unwrap();
        assert!(!g.patch && g.tiles.is_empty(), "t {}", f["t"]);
        let want = at(f["t"].as_f64().unwrap());
        assert!(g == *want, "the window's grid at t {} differs", f["t"]);
        kept += 1;
    }
    assert_eq!(kept, rebuilt.len() - 1);

    // The MCAP file: the last grid and seen layer, cell for cell.
    let topics = rust_read(&download(&app, &id).await);
    let started = started_ms(&mission);
    let t_of = |ns: u64| (ns - started as u64 * 1_000_000) as f64 / 1e9;
    for (topic, layer) in [("/slam/grid", false), ("/explorer/seen", true)] {
        let (ns, msg) = topics[topic].1.last().unwrap();
        let want = at(t_of(*ns));
        assert_eq!(msg["column_count"], n as u64, "{topic}");
        let data = base64::engine::general_purpose::STANDARD
            .decode(msg["data"].as_str().unwrap())
            .unwrap();
        assert_eq!(data.len(), n * n * 4, "{topic}");
        let mut known = 0;
        for i in 0..n {
            for j in 0..n {
                // Foxglove: row j (along y), column i (along x).
                let off = (j * n + i) * 4;
                let v = f32::from_le_bytes(data[off..off + 4].try_into().unwrap());
                let w = if layer {
                    f32::from(want.explorer.as_ref().unwrap().seen[i * n + j])
                } else {
                    want.cells[i * n + j]
                };
                assert_eq!(v.to_bits(), w.to_bits(), "{topic} cell ({i}, {j})");
                known += usize::from(w > 0.0);
            }
        }
        assert!(known > 100, "{topic}: {known} cells known");
    }
}
