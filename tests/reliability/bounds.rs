//! Bounded resources (issue #18), against the real `sar` binary: a request beyond the
//! recording budget gets 422 naming `frame_rate_hz` and a batch beyond its budget is
//! refused whole; heavy routes answer 429 + `Retry-After` beyond their in-flight limit
//! while `GET /api/missions/{id}` keeps answering; the retention policy prunes the oldest
//! recordings so that recordings and the database stay under the bound (plus a stated
//! slack), results stay queryable and a pruned recording answers 410; resident memory
//! stays under a stated bound while the largest mission the budget allows simulates and
//! while 20 clients download its frames at once, every download complete and correct.

use std::io::{Read, Write};
use std::path::Path;
use std::time::Duration;

use serde_json::{Value, json};

use crate::support::WAIT;
use crate::support::process::{ServerProcess, start};

/// A scenario-1 copy whose UAV search path (2,000 legs across the arena) outlasts the
/// longest time limit: with `ugv_start: after_search` nothing is rescued and the mission
/// records frames for all of its `time_limit_s`.
fn endless_search() -> Value {
    let mut s = serde_json::to_value(sim_core::scenario::builtin("scenario-1").unwrap()).unwrap();
    s["name"] = json!("endless-search");
    let legs: Vec<Value> = (0..2000)
        .map(|i| {
            if i % 2 == 0 {
                json!([0.5, 0.5, 2.0])
            } else {
                json!([3.5, 3.5, 2.0])
            }
        })
        .collect();
    s["uav_waypoints"] = json!(legs);
    s
}

/// A large mission the default budget allows: 3,600 s at 19 Hz of `uav_ugv` (no grid),
/// 68,401 frames, running to its time limit (the largest under the 72,000 frame units
/// the default was until issue #37).
fn largest_mission() -> Value {
    json!({
        "scenario_spec": endless_search(),
        "team": "uav_ugv",
        "ugv_start": "after_search",
        "time_limit_s": 3600.0,
        "frame_rate_hz": 19.0,
    })
}

/// Frames the largest mission records (t = 0 then every 1/19 s up to 3,600 s; the last
/// is due on the very step the limit ends the mission).
const LARGEST_FRAMES: usize = 68_400;

async fn wait_finished(server: &ServerProcess, id: &str) -> Value {
    server.wait_ended(id).await
}

async fn wait_batch(server: &ServerProcess, id: &str) -> Value {
    let deadline = tokio::time::Instant::now() + WAIT;
    loop {
        let (status, b) = server.get_json(&format!("/api/batches/{id}")).await;
        assert_eq!(status, 200, "{b}");
        if b["done"] == true {
            return b;
        }
        assert!(tokio::time::Instant::now() < deadline, "batch {id}: {b}");
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

/// The value of an unlabelled metric in `/metrics`.
async fn metric(server: &ServerProcess, name: &str) -> f64 {
    let text = server.get_text("/metrics").await;
    text.lines()
        .find_map(|l| l.strip_prefix(&format!("{name} ")))
        .unwrap_or_else(|| panic!("{name} missing in\n{text}"))
        .trim()
        .parse()
        .unwrap()
}

fn db_in(dir: &Path) -> std::path::PathBuf {
    dir.join("sar.db")
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn requests_beyond_the_recording_budget_are_refused_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    // Nothing runs: only planning is under test.
    let server = start(
        &db_in(dir.path()),
        &["--workers", "0", "--max-frames-per-batch", "100000"],
    )
    .await;
    let refused = |body: &Value, what: &str| {
        assert_eq!(body["error"]["field"], "frame_rate_hz", "{what}: {body}");
        assert_eq!(body["error"]["code"], "invalid_field", "{what}: {body}");
    };

    // The request: 3,600 s at 125 Hz = 450,001 frames.
    let (status, body) = server
        .post_json(
            "/api/missions",
            &json!({"scenario": "scenario-1", "team": "slam_ugv", "time_limit_s": 3600, "frame_rate_hz": 125}),
        )
        .await;
    assert_eq!(status, 422, "{body}");
    refused(&body, "3600 s at 125 Hz");
    assert!(
        body["error"]["message"]
            .as_str()
            .unwrap()
            .contains("--max-frames-per-mission"),
        "{body}"
    );
    // The longest mission at the default rate, and the largest the budget allows, fit.
    for ok in [
        json!({"scenario": "scenario-1", "team": "slam_ugv", "time_limit_s": 3600}),
        largest_mission(),
    ] {
        let (status, body) = server.post_json("/api/missions", &ok).await;
        assert_eq!(status, 202, "{body}");
    }
    // A large arena's occupancy grid counts: 200 m × 200 m at the default 10 Hz for 6 h
    // (its key frames alone are 67 whole grids of 10,527 units).
    let mut big = endless_search();
    big["name"] = json!("big-arena");
    big["arena"]["size"] = json!([200.0, 200.0]);
    let (status, body) = server
        .post_json(
            "/api/missions",
            &json!({"scenario_spec": big, "team": "slam_ugv", "time_limit_s": 21600}),
        )
        .await;
    assert_eq!(status, 422, "{body}");
    refused(&body, "a 200 m arena's grid");

    // A batch whose missions each fit but together exceed 100,000 units: refused whole.
    let (_, before) = server.get_json("/api/missions?limit=500").await;
    let queued = before["missions"].as_array().unwrap().len();
    for over in [
        json!({"scenario": "scenario-1", "count": 10}),
        json!({"scenario": "scenario-1", "count": 1, "time_limit_s": 3600, "frame_rate_hz": 125}),
    ] {
        let (status, body) = server.post_json("/api/batches", &over).await;
        assert_eq!(status, 422, "{over}: {body}");
        refused(&body, "batch");
    }
    let (_, after) = server.get_json("/api/missions?limit=500").await;
    assert_eq!(
        after["missions"].as_array().unwrap().len(),
        queued,
        "nothing of a refused batch is queued"
    );
    // 5 seeds × both teams at 600 s, 10 Hz: 5 × (6,001 + 8,405) = 72,030 units, accepted.
    let (status, body) = server
        .post_json(
            "/api/batches",
            &json!({"scenario": "scenario-1", "count": 5}),
        )
        .await;
    assert_eq!(status, 202, "{body}");
}

/// Send `GET path` on a raw connection and read only the status line: the server is left
/// writing a body nobody reads (so it stays in flight) until the stream is dropped.
fn stalled_get(server: &ServerProcess, path: &str) -> std::net::TcpStream {
    let mut stream = std::net::TcpStream::connect(server.addr).unwrap();
    stream
        .set_read_timeout(Some(Duration::from_secs(60)))
        .unwrap();
    // A small receive buffer, so the server's writes block soon.
    write!(
        stream,
        "GET {path} HTTP/1.1\r\nHost: {}\r\nConnection: close\r\n\r\n",
        server.addr
    )
    .unwrap();
    let mut first = [0u8; 12];
    stream.read_exact(&mut first).unwrap();
    assert_eq!(&first, b"HTTP/1.1 200", "the stalled request is answered");
    stream
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn heavy_routes_answer_429_beyond_their_limit_while_light_routes_answer() {
    let dir = tempfile::tempdir().unwrap();
    let server = start(&db_in(dir.path()), &["--max-heavy-requests", "1"]).await;
    let (status, m) = server.post_json("/api/missions", &largest_mission()).await;
    assert_eq!(status, 202, "{m}");
    let id = m["id"].as_str().unwrap().to_string();
    let m = wait_finished(&server, &id).await;
    assert_eq!(m["status"], "finished", "{m}");

    let frames = format!("/api/missions/{id}/frames");
    let stalled = stalled_get(&server, &frames);
    for path in [
        frames.clone(),
        format!("/api/missions/{id}/events"),
        format!("/api/missions/{id}/recording.mcap"),
        "/api/missions.csv".to_string(),
        "/api/comparisons.csv".to_string(),
    ] {
        let resp = server.client.get(server.url(&path)).send().await.unwrap();
        assert_eq!(resp.status().as_u16(), 429, "{path}");
        let retry = resp.headers()["retry-after"].to_str().unwrap().to_string();
        assert!(retry.parse::<u64>().unwrap() >= 1, "{path}: {retry}");
        let body: Value = resp.json().await.unwrap();
        assert_eq!(body["error"]["code"], "too_many_requests", "{path}: {body}");
        assert!(body["error"]["field"].is_null());
    }
    // Light routes are not limited.
    for _ in 0..20 {
        let (status, m) = server.get_json(&format!("/api/missions/{id}")).await;
        assert_eq!(status, 200, "{m}");
        let (status, _) = server.get_json("/api/missions?limit=5").await;
        assert_eq!(status, 200);
    }
    assert!(metric(&server, "sar_heavy_requests_rejected_total").await >= 5.0);
    // Once the stalled download goes away its permit comes back.
    drop(stalled);
    let deadline = tokio::time::Instant::now() + WAIT;
    loop {
        let resp = server
            .client
            .get(server.url(&format!("/api/missions/{id}/events")))
            .send()
            .await
            .unwrap();
        if resp.status() == 200 {
            break;
        }
        assert_eq!(resp.status().as_u16(), 429);
        assert!(tokio::time::Instant::now() < deadline, "permit never freed");
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

/// Slack of the database over `--max-recordings-bytes`: everything but recordings (the
/// schema, missions, results and victims of a small batch) and free pages a deleted
/// recording left for the next: two of the largest recordings and 512 KiB.
fn database_slack(largest_recording: u64) -> u64 {
    2 * largest_recording + 512 * 1024
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn retention_prunes_the_oldest_recordings_keeps_results_and_answers_410() {
    // One mission of the batch's kind first, on a server without a bound: its size sets
    // the bound of the real run (about three and a half recordings).
    let mission =
        json!({"scenario": "scenario-1", "team": "uav_ugv", "seed": 0, "frame_rate_hz": 50});
    let probe_dir = tempfile::tempdir().unwrap();
    let probe = start(&db_in(probe_dir.path()), &["--max-recordings-bytes", "0"]).await;
    let (status, m) = probe.post_json("/api/missions", &mission).await;
    assert_eq!(status, 202, "{m}");
    wait_finished(&probe, m["id"].as_str().unwrap()).await;
    let one = metric(&probe, "sar_recordings_bytes").await as u64;
    assert!(
        one > 50_000,
        "a recording of {one} B is too small to test with"
    );
    drop(probe);

    let bound = one * 7 / 2;
    let dir = tempfile::tempdir().unwrap();
    let server = start(
        &db_in(dir.path()),
        &["--max-recordings-bytes", &bound.to_string()],
    )
    .await;
    let (status, b) = server
        .post_json(
            "/api/batches",
            &json!({"scenario": "scenario-1", "teams": ["uav_ugv"], "count": 12, "frame_rate_hz": 50}),
        )
        .await;
    assert_eq!(status, 202, "{b}");
    let batch = wait_batch(&server, b["id"].as_str().unwrap()).await;
    assert_eq!(batch["counts"]["finished"], 12, "{}", batch["counts"]);

    // The last missions' pruning follows their storing: wait for it (bounded).
    let deadline = tokio::time::Instant::now() + WAIT;
    let recordings = loop {
        let bytes = metric(&server, "sar_recordings_bytes").await as u64;
        if bytes <= bound || tokio::time::Instant::now() > deadline {
            break bytes;
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    };
    let database = metric(&server, "sar_database_bytes").await as u64;
    assert!(
        recordings <= bound,
        "{recordings} B of recordings > {bound}"
    );
    let slack = database_slack(one * 3 / 2);
    assert!(
        database <= bound + slack,
        "database {database} B > bound {bound} + slack {slack}"
    );
    let file = std::fs::metadata(db_in(dir.path())).unwrap().len();
    assert!(file <= bound + slack, "file {file} B");
    eprintln!(
        "retention: one recording {one} B, bound {bound} B; after 12: recordings {recordings} B, database {database} B, file {file} B"
    );

    // The oldest went, the newest stayed; every result is still there.
    let ids: Vec<String> = batch["missions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["id"].as_str().unwrap().to_string())
        .collect();
    let (mut pruned, mut kept) = (Vec::new(), Vec::new());
    for id in &ids {
        let (status, m) = server.get_json(&format!("/api/missions/{id}")).await;
        assert_eq!(status, 200);
        assert!(m["result"].is_object(), "result kept: {m}");
        if m["recording_pruned"] == true {
            pruned.push(id.clone());
        } else {
            assert_eq!(m["recording_pruned"], false, "{m}");
            kept.push(id.clone());
        }
    }
    assert!(pruned.len() >= 8, "{} pruned", pruned.len());
    assert!((2..=4).contains(&kept.len()), "{} kept", kept.len());
    // (That the oldest go first is checked on both backends by the store suite.)
    assert_eq!(
        metric(&server, "sar_recordings_pruned_total").await as usize,
        pruned.len()
    );
    let (_, cmp) = server
        .get_json(&format!("/api/batches/{}", b["id"].as_str().unwrap()))
        .await;
    assert_eq!(cmp["counts"]["finished"], 12, "{cmp}");

    let gone = &pruned[0];
    for path in ["frames", "events", "recording.mcap"] {
        let (status, body) = server
            .get_json(&format!("/api/missions/{gone}/{path}"))
            .await;
        assert_eq!(status, 410, "{path}: {body}");
        assert_eq!(body["error"]["code"], "recording_pruned", "{body}");
        assert!(
            body["error"]["message"]
                .as_str()
                .unwrap()
                .contains("retention"),
            "{body}"
        );
    }
    let (status, frames) = server
        .get_json(&format!("/api/missions/{}/frames", kept[0]))
        .await;
    assert_eq!(status, 200);
    assert!(!frames["frames"].as_array().unwrap().is_empty());
    // The CSV still lists every mission.
    let csv = server.get_text("/api/missions.csv").await;
    assert_eq!(csv.lines().count(), 13, "{csv}");
}

/// Resident memory of process `pid`, bytes (`VmRSS` of `/proc/<pid>/status`).
fn rss_bytes(pid: u32) -> u64 {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap();
    let kib: u64 = status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.split_whitespace().next())
        .and_then(|v| v.parse().ok())
        .expect("VmRSS in /proc/<pid>/status");
    kib * 1024
}

/// Samples a process's resident memory every 10 ms on its own thread; `peak` since the
/// last `reset`.
struct RssSampler {
    peak: std::sync::Arc<std::sync::atomic::AtomicU64>,
    stop: std::sync::Arc<std::sync::atomic::AtomicBool>,
}

impl RssSampler {
    fn start(pid: u32) -> Self {
        use std::sync::atomic::Ordering;
        let peak = std::sync::Arc::new(std::sync::atomic::AtomicU64::new(0));
        let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let (p, s) = (peak.clone(), stop.clone());
        std::thread::spawn(move || {
            while !s.load(Ordering::Relaxed) {
                p.fetch_max(rss_bytes(pid), Ordering::Relaxed);
                std::thread::sleep(Duration::from_millis(10));
            }
        });
        Self { peak, stop }
    }

    /// The highest sample since the last call, then start over.
    fn take_peak(&self) -> u64 {
        self.peak.swap(0, std::sync::atomic::Ordering::Relaxed)
    }
}

impl Drop for RssSampler {
    fn drop(&mut self) {
        self.stop.store(true, std::sync::atomic::Ordering::Relaxed);
    }
}

/// How far above its idle resident memory the server may go while the largest mission
/// the default budget allows simulates, and while 20 clients download its frames at once.
const RSS_ABOVE_IDLE: u64 = 256 << 20;

/// Download `path` to the end, retrying after a 429 (bounded), and return the body's
/// length and an FNV-1a hash of it (the body itself is not kept: 20 of them at once
/// would be the test's memory, not the server's).
async fn download_hashed(server: &ServerProcess, path: &str) -> (usize, u64) {
    let deadline = tokio::time::Instant::now() + WAIT;
    loop {
        let mut resp = server
            .client
            .get(server.url(path))
            .timeout(WAIT)
            .send()
            .await
            .unwrap();
        if resp.status() == 429 {
            assert!(
                tokio::time::Instant::now() < deadline,
                "{path}: 429 until the deadline"
            );
            tokio::time::sleep(Duration::from_millis(50)).await;
            continue;
        }
        assert_eq!(resp.status(), 200, "{path}");
        let (mut len, mut hash) = (0usize, 0xcbf2_9ce4_8422_2325u64);
        while let Some(chunk) = resp.chunk().await.expect("the whole body") {
            len += chunk.len();
            for b in chunk.iter() {
                hash = (hash ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3);
            }
        }
        return (len, hash);
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn memory_stays_bounded_while_the_largest_mission_runs_and_20_clients_download_it() {
    let dir = tempfile::tempdir().unwrap();
    let server = start(&db_in(dir.path()), &[]).await;
    // Idle: after a first request has warmed the runtime up.
    let _ = server.get_json("/api/missions").await;
    let idle = rss_bytes(server.pid());
    let sampler = RssSampler::start(server.pid());

    let (status, m) = server.post_json("/api/missions", &largest_mission()).await;
    assert_eq!(status, 202, "{m}");
    let id = m["id"].as_str().unwrap().to_string();
    let m = wait_finished(&server, &id).await;
    assert_eq!(m["status"], "finished", "{m}");
    assert_eq!(
        m["result"]["outcome"], "timeout",
        "it ran to its time limit"
    );
    let simulating = sampler.take_peak().max(idle);

    let path = format!("/api/missions/{id}/frames");
    let downloads =
        futures::future::join_all((0..20).map(|_| download_hashed(&server, &path))).await;
    let downloading = sampler.take_peak().max(idle);

    // One more, read whole and checked: every one of the 20 got exactly these bytes.
    let body = server
        .client
        .get(server.url(&path))
        .timeout(WAIT)
        .send()
        .await
        .unwrap()
        .bytes()
        .await
        .unwrap();
    #[derive(serde::Deserialize)]
    struct Replay {
        mission_id: String,
        frame_rate_hz: f64,
        frames: Vec<sim_core::Frame>,
        events: Vec<serde::de::IgnoredAny>,
    }
    let replay: Replay = serde_json::from_slice(&body).unwrap();
    assert_eq!(replay.mission_id, id);
    assert_eq!(replay.frame_rate_hz, 19.0);
    assert_eq!(replay.frames.len(), LARGEST_FRAMES);
    assert!(replay.frames.windows(2).all(|w| w[0].t < w[1].t));
    assert!(!replay.events.is_empty());
    let mut hash = 0xcbf2_9ce4_8422_2325u64;
    for b in body.iter() {
        hash = (hash ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3);
    }
    for (i, d) in downloads.iter().enumerate() {
        assert_eq!(
            *d,
            (body.len(), hash),
            "download {i} incomplete or different"
        );
    }
    eprintln!(
        "resident memory: idle {} MiB; simulating the largest mission +{} MiB; 20 downloads \
         of its {} MiB of frames +{} MiB",
        idle >> 20,
        (simulating - idle) >> 20,
        body.len() >> 20,
        (downloading - idle) >> 20
    );
    assert!(
        simulating - idle <= RSS_ABOVE_IDLE,
        "simulating: {} MiB above idle",
        (simulating - idle) >> 20
    );
    assert!(
        downloading - idle <= RSS_ABOVE_IDLE,
        "downloading: {} MiB above idle",
        (downloading - idle) >> 20
    );
}

/// A streamed replay asked for gzip'd (as browsers do) comes whole: the compression
/// layer reads the stream to its end (regression: it polled the ended stream again,
/// which panicked and cut the answer).
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_streamed_replay_comes_whole_gzipped_too() {
    let dir = tempfile::tempdir().unwrap();
    let server = start(&db_in(dir.path()), &[]).await;
    let (status, m) = server
        .post_json(
            "/api/missions",
            &json!({"scenario": "scenario-1", "team": "slam_ugv", "time_limit_s": 60}),
        )
        .await;
    assert_eq!(status, 202, "{m}");
    let id = m["id"].as_str().unwrap().to_string();
    wait_finished(&server, &id).await;
    let plain = server
        .client
        .get(server.url(&format!("/api/missions/{id}/frames")))
        .send()
        .await
        .unwrap()
        .bytes()
        .await
        .unwrap();
    let replay: Value = serde_json::from_slice(&plain).unwrap();
    assert!(replay["frames"].as_array().unwrap().len() > 500);
    for _ in 0..3 {
        let resp = server
            .client
            .get(server.url(&format!("/api/missions/{id}/frames?every=2")))
            .header("accept-encoding", "gzip")
            .send()
            .await
            .unwrap();
        assert_eq!(resp.status(), 200);
        assert_eq!(resp.headers()["content-encoding"], "gzip");
        let gz = resp.bytes().await.expect("the whole gzip'd answer");
        assert!(
            gz.len() > 1_000 && gz.len() < plain.len() / 3,
            "{} B",
            gz.len()
        );
        // gzip's trailer: the last 4 bytes are the uncompressed length (mod 2^32).
        let n = u32::from_le_bytes(gz[gz.len() - 4..].try_into().unwrap());
        assert!(n > 0 && (n as usize) < plain.len(), "{n}");
    }
}

/// `missions.csv` streams a page of missions at a time: across page boundaries every
/// mission is listed once, oldest first, with its filter applied.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn missions_csv_streams_every_mission_once_oldest_first() {
    let dir = tempfile::tempdir().unwrap();
    let server = start(&db_in(dir.path()), &["--workers", "0"]).await;
    // 1,200 missions: more than one page of 1,000.
    let (status, batch) = server
        .post_json(
            "/api/batches",
            &json!({"scenario": "scenario-1", "count": 600, "time_limit_s": 10}),
        )
        .await;
    assert_eq!(status, 202, "{batch}");
    let (status, single) = server
        .post_json(
            "/api/missions",
            &json!({"scenario": "scenario-2", "team": "uav_ugv"}),
        )
        .await;
    assert_eq!(status, 202, "{single}");
    let mut expected: Vec<String> = batch["missions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["id"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(expected.len(), 1_200);
    let ids = |csv: &str| -> Vec<String> {
        csv.lines()
            .skip(1)
            .map(|l| l.split(',').next().unwrap().to_string())
            .collect()
    };
    let get = |path: String| {
        let client = server.client.clone();
        let url = server.url(&path);
        async move {
            let resp = client.get(url).send().await.unwrap();
            assert_eq!(resp.status(), 200);
            resp.text().await.expect("the whole CSV")
        }
    };
    let in_batch = get(format!(
        "/api/missions.csv?batch={}",
        batch["id"].as_str().unwrap()
    ))
    .await;
    assert!(in_batch.starts_with("id,batch_id,status,"));
    assert_eq!(ids(&in_batch), expected);
    expected.push(single["id"].as_str().unwrap().to_string());
    let all = get("/api/missions.csv".into()).await;
    assert_eq!(ids(&all), expected, "every mission once, oldest first");
    assert_eq!(all.lines().filter(|l| l.starts_with("id,")).count(), 1);
    let slam = get("/api/missions.csv?team=slam_ugv".into()).await;
    assert_eq!(ids(&slam).len(), 600);
}
