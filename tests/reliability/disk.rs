//! A full disk, for real: the real `sar` binary serves a database (and its recordings'
//! folder, `sar.db.recordings/`) on a small `tmpfs` that the test mounts, fills while a
//! batch runs, and then grows (`mount -o remount,size=…`). Every submission answered 202
//! is stored, and nothing else is; a submission that cannot be stored gets 507 with
//! `Retry-After` and a sentence naming the disk; reads keep being answered; `/healthz`
//! says `degraded: …` and `sar_storage_failures_total` counts; the MCAP route answers 507
//! while its file cannot be written; once space is back, every accepted mission
//! finishes with its result and recording, new missions are accepted, `/healthz` is
//! `ok` again — no restart — and `PRAGMA integrity_check` is `ok`.
//!
//! Mounting needs root (CAP_SYS_ADMIN): without it the test says so and passes, unless
//! `SAR_REQUIRE_TMPFS=1` (CI, `.ci/run`), when it fails. Bounded: at most 40
//! submissions while full, every wait by [`crate::support::WAIT`].

use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use serde_json::{Value, json};
use sqlx::Connection;

use crate::support::process::{self, ServerProcess};

/// A `tmpfs` mounted for one test, unmounted when dropped.
struct Tmpfs {
    dir: PathBuf,
    _parent: tempfile::TempDir,
}

impl Tmpfs {
    /// Mount one of `size` (as `mount -o size=`, e.g. `6m`), or `None` with a message
    /// when this process may not mount (and `SAR_REQUIRE_TMPFS` is not `1`).
    fn mount(size: &str) -> Option<Self> {
        let parent = tempfile::tempdir().expect("temp dir");
        let dir = parent.path().join("disk");
        std::fs::create_dir(&dir).expect("mount point");
        let out = Command::new("mount")
            .args([
                "-t",
                "tmpfs",
                "-o",
                &format!("size={size},mode=0755"),
                "tmpfs",
            ])
            .arg(&dir)
            .output();
        match out {
            Ok(o) if o.status.success() => Some(Self {
                dir,
                _parent: parent,
            }),
            other => {
                let why = match other {
                    Ok(o) => String::from_utf8_lossy(&o.stderr).trim().to_owned(),
                    Err(e) => e.to_string(),
                };
                if std::env::var("SAR_REQUIRE_TMPFS").as_deref() == Ok("1") {
                    panic!("SAR_REQUIRE_TMPFS=1 but a tmpfs cannot be mounted: {why}");
                }
                eprintln!(
                    "skipped: cannot mount a tmpfs here ({why}); run as root to test a full disk"
                );
                None
            }
        }
    }

    /// Grow (or shrink) it in place; its files stay.
    fn resize(&self, size: &str) {
        let status = Command::new("mount")
            .args(["-o", &format!("remount,size={size}")])
            .arg(&self.dir)
            .status()
            .expect("run mount");
        assert!(status.success(), "remount to {size}");
    }

    /// Write a file until the disk is full; its size.
    fn fill(&self) -> u64 {
        let mut f = std::fs::File::create(self.dir.join("filler")).expect("filler");
        let chunk = vec![0xa5u8; 64 << 10];
        let mut written = 0u64;
        // Bounded by the mount's size (at most 1 GiB here).
        for _ in 0..16_384 {
            match f.write(&chunk) {
                Ok(0) | Err(_) => break,
                Ok(n) => written += n as u64,
            }
        }
        let _ = f.sync_all();
        written
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg("-l").arg(&self.dir).status();
    }
}

/// Missions of a minute of simulated time, each a second or more of work recording 20
/// frames a simulated second, so that some end (and must store their recording) while
/// the disk is full.
fn batch(seeds: u64) -> Value {
    json!({"scenario": "scenario-2", "teams": ["uav_ugv"], "count": seeds,
           "time_limit_s": 60.0, "frame_rate_hz": 20.0})
}

/// The worker's line when a result could not be stored and is kept for another try.
const KEPT: &str = "storing the result failed; kept, and written again until it is stored";

async fn metric(server: &ServerProcess, line_start: &str) -> f64 {
    let text = server.get_text("/metrics").await;
    text.lines()
        .find(|l| l.starts_with(line_start))
        .and_then(|l| l.rsplit(' ').next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no {line_start} in\n{text}"))
}

/// The ids of batch `id`'s missions, as stored.
async fn missions_of(server: &ServerProcess, batch: &str) -> BTreeSet<String> {
    server.mission_ids(&format!("batch={batch}")).await
}

/// `GET …/recording.mcap` of mission `id`: its status, and whether it said when to retry.
async fn mcap_status(server: &ServerProcess, id: &str) -> (u16, bool) {
    let resp = server
        .client
        .get(server.url(&format!("/api/missions/{id}/recording.mcap")))
        .send()
        .await
        .unwrap();
    (
        resp.status().as_u16(),
        resp.headers().contains_key("retry-after"),
    )
}

async fn post_batch(server: &ServerProcess, seeds: u64) -> reqwest::Response {
    server
        .client
        .post(server.url("/api/batches"))
        .json(&batch(seeds))
        .send()
        .await
        .expect("POST /api/batches")
}

async fn integrity(db: &Path) -> (String, i64, i64, i64) {
    let mut c = sqlx::SqliteConnection::connect(&format!("sqlite://{}", db.display()))
        .await
        .expect("open the database");
    let check: String = sqlx::query_scalar("PRAGMA integrity_check")
        .fetch_one(&mut c)
        .await
        .unwrap();
    let (all, finished): (i64, i64) =
        sqlx::query_as("SELECT COUNT(*), COALESCE(SUM(status = 'succeeded'), 0) FROM missions")
            .fetch_one(&mut c)
            .await
            .unwrap();
    let frames: i64 = sqlx::query_scalar("SELECT COUNT(*) FROM mission_frames")
        .fetch_one(&mut c)
        .await
        .unwrap();
    (check, all, finished, frames)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_full_disk_refuses_with_507_loses_nothing_and_resumes_when_space_is_freed() {
    let Some(disk) = Tmpfs::mount("24m") else {
        return;
    };
    let db = disk.dir.join("sar.db");
    let mut server = process::start(&db, &["--workers", "1"]).await;

    // A batch runs; its first mission is stored before the disk fills.
    let resp = post_batch(&server, 6).await;
    assert_eq!(resp.status(), 202);
    let first: Value = resp.json().await.unwrap();
    let first_id = first["id"].as_str().unwrap().to_owned();
    let mut accepted: BTreeSet<String> = missions_of(&server, &first_id).await;
    assert_eq!(accepted.len(), 6);
    let done = {
        let deadline = tokio::time::Instant::now() + crate::support::WAIT;
        loop {
            let (_, list) = server
                .get_json(&format!("/api/missions?batch={first_id}&status=finished"))
                .await;
            if let Some(m) = list["missions"].as_array().and_then(|a| a.first()) {
                break m["id"].as_str().unwrap().to_owned();
            }
            assert!(tokio::time::Instant::now() < deadline, "nothing finished");
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
    };

    // Fill the disk under the running batch, then keep submitting until one is refused.
    let filled = disk.fill();
    assert!(filled > 0);
    let mut refused = None;
    for _ in 0..40 {
        let resp = post_batch(&server, 2).await;
        match resp.status().as_u16() {
            202 => {
                let b: Value = resp.json().await.unwrap();
                accepted.extend(missions_of(&server, b["id"].as_str().unwrap()).await);
            }
            507 => {
                let retry = resp.headers()["retry-after"].to_str().unwrap().to_owned();
                let body: Value = resp.json().await.unwrap();
                refused = Some((retry, body));
                break;
            }
            other => panic!(
                "a submission on a full disk got {other}: {}",
                resp.text().await.unwrap()
            ),
        }
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    let (retry_after, body) = refused.expect("a submission was refused while the disk is full");
    assert!(retry_after.parse::<u64>().unwrap() > 0);
    assert_eq!(body["error"]["code"], "insufficient_storage", "{body}");
    assert!(
        body["error"]["message"]
            .as_str()
            .unwrap()
            .contains("disk holding the database is full"),
        "{body}"
    );

    // Reads are answered; the health and the metrics say what is wrong.
    let stored = server.mission_ids("").await;
    assert_eq!(stored, accepted, "every 202 is stored, and nothing else");
    for path in [
        format!("/api/batches/{first_id}"),
        format!("/api/missions/{done}"),
        format!("/api/missions/{done}/frames"),
        "/api/comparisons?scenario=scenario-2".to_owned(),
        "/".to_owned(),
    ] {
        let resp = server.client.get(server.url(&path)).send().await.unwrap();
        assert_eq!(resp.status(), 200, "{path} while the disk is full");
    }
    let health = server.get_text("/healthz").await;
    assert!(
        health.starts_with("degraded: the disk holding the database is full"),
        "{health}"
    );
    assert!(metric(&server, "sar_storage_failures_total{kind=\"disk_full\"}").await >= 1.0);
    assert_eq!(metric(&server, "sar_storage_degraded").await, 1.0);
    // The recordings' folder is on the same disk: its MCAP file cannot be written.
    assert_eq!(
        mcap_status(&server, &done).await,
        (507, true),
        "MCAP on a full disk"
    );

    // A mission of the batch ends while the disk is full: its worker keeps the result.
    let deadline = tokio::time::Instant::now() + crate::support::WAIT;
    while !server.logs().contains(KEPT) {
        assert!(
            tokio::time::Instant::now() < deadline,
            "no result waited for space"
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    let (_, waiting) = server
        .get_json(&format!("/api/missions?batch={first_id}&status=running"))
        .await;
    assert_eq!(
        waiting["missions"].as_array().unwrap().len(),
        1,
        "held under its claim"
    );

    // Space is freed: everything accepted completes, with no restart.
    disk.resize("256m");
    let deadline = tokio::time::Instant::now() + crate::support::WAIT;
    for id in &accepted {
        let m = server.wait_ended(id).await;
        assert_eq!(m["status"], "finished", "{m}");
        assert!(m["result"].is_object(), "{m}");
        assert!(tokio::time::Instant::now() < deadline);
    }
    let resp = post_batch(&server, 1).await;
    assert_eq!(resp.status(), 202, "accepted again once space is back");
    let b: Value = resp.json().await.unwrap();
    let last = missions_of(&server, b["id"].as_str().unwrap()).await;
    for id in &last {
        assert_eq!(server.wait_ended(id).await["status"], "finished");
    }
    accepted.extend(last);
    assert_eq!(
        mcap_status(&server, &done).await.0,
        200,
        "MCAP once space is back"
    );
    let deadline = tokio::time::Instant::now() + crate::support::WAIT;
    loop {
        let health = server.get_text("/healthz").await;
        if health == "ok" {
            break;
        }
        assert!(tokio::time::Instant::now() < deadline, "still {health}");
        tokio::time::sleep(Duration::from_millis(200)).await;
    }
    let logs = server.logs();
    assert!(logs.contains("storage writable again"), "{logs}");
    eprintln!(
        "disk: {} accepted; results kept and written again later: {}",
        accepted.len(),
        logs.matches(KEPT).count()
    );

    server.sigterm();
    assert!(
        server
            .wait_exit(process::PROCESS_WAIT)
            .is_some_and(|s| s.success()),
        "a clean exit"
    );
    let (check, all, finished, frames) = integrity(&db).await;
    assert_eq!(check, "ok");
    let n = accepted.len() as i64;
    assert_eq!(
        (all, finished, frames),
        (n, n, n),
        "each mission stored once, whole"
    );
}
