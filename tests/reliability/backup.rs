//! An online backup under load: `sar backup` (the real binary) copies the database of a
//! running `sar serve` while its workers store a batch; the copy passes
//! `PRAGMA integrity_check`, holds every mission that had finished before the backup
//! began with its result and recording, and, served by `sar serve --db COPY`, answers
//! the same history for the missions it holds (their JSON and their replay, byte for
//! byte). A backup never overwrites a file, and a PostgreSQL `--db` is pointed to
//! `pg_dump`.

use std::collections::BTreeSet;
use std::time::Duration;

use serde_json::{Value, json};
use sqlx::Connection;

use crate::support::process::{self, ServerProcess};

async fn finished_ids(server: &ServerProcess, batch: &str) -> BTreeSet<String> {
    server
        .mission_ids(&format!("batch={batch}&status=finished"))
        .await
}

async fn body(server: &ServerProcess, path: &str) -> Vec<u8> {
    let resp = server.client.get(server.url(path)).send().await.unwrap();
    assert_eq!(resp.status(), 200, "{path}");
    resp.bytes().await.unwrap().to_vec()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_backup_taken_while_a_batch_runs_is_whole_and_serves_the_same_history() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("sar.db");
    let server = process::start(&db, &["--workers", "2"]).await;
    let (status, b) = server
        .post_json(
            "/api/batches",
            &json!({"scenario": "scenario-2", "teams": ["uav_ugv", "slam_ugv"], "count": 8,
                    "time_limit_s": 3.0}),
        )
        .await;
    assert_eq!(status, 202, "{b}");
    let batch = b["id"].as_str().unwrap().to_owned();

    // Some finished, the rest queued or running: the backup is taken under load.
    let deadline = tokio::time::Instant::now() + crate::support::WAIT;
    let before = loop {
        let done = finished_ids(&server, &batch).await;
        if done.len() >= 3 {
            break done;
        }
        assert!(tokio::time::Instant::now() < deadline, "nothing finished");
        tokio::time::sleep(Duration::from_millis(50)).await;
    };
    let copy = dir.path().join("backup.db");
    let args: Vec<String> = [
        "backup",
        "--db",
        db.to_str().unwrap(),
        "--to",
        copy.to_str().unwrap(),
    ]
    .map(str::to_owned)
    .to_vec();
    let (status, out, err) = tokio::task::spawn_blocking(move || {
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        process::run_to_exit(&refs)
    })
    .await
    .unwrap();
    assert!(status.success(), "sar backup: {err}");
    assert!(out.contains("integrity ok"), "{out}");
    // The copy, checked on its own.
    let mut c = sqlx::SqliteConnection::connect(&format!("sqlite://{}", copy.display()))
        .await
        .unwrap();
    let check: String = sqlx::query_scalar("PRAGMA integrity_check")
        .fetch_one(&mut c)
        .await
        .unwrap();
    assert_eq!(check, "ok");
    let held: Vec<(String, Option<String>, i64)> = sqlx::query_as(
        "SELECT m.id, m.result, (SELECT COUNT(*) FROM mission_frames f WHERE f.mission_id = m.id) \
         FROM missions m WHERE m.status = 'succeeded'",
    )
    .fetch_all(&mut c)
    .await
    .unwrap();
    c.close().await.unwrap();
    let held_ids: BTreeSet<String> = held.iter().map(|(id, _, _)| id.clone()).collect();
    assert!(
        before.is_subset(&held_ids),
        "finished before the backup: {before:?}, held {held_ids:?}"
    );
    for (id, result, frames) in &held {
        assert!(
            result.is_some() && *frames == 1,
            "{id}: result and recording"
        );
    }

    // Served, the copy answers the same history for what it holds.
    let restored = process::start(&copy, &["--workers", "0"]).await;
    for id in &held_ids {
        let original = body(&server, &format!("/api/missions/{id}")).await;
        let again = body(&restored, &format!("/api/missions/{id}")).await;
        let (a, b): (Value, Value) = (
            serde_json::from_slice(&original).unwrap(),
            serde_json::from_slice(&again).unwrap(),
        );
        assert_eq!(a, b, "mission {id}");
    }
    let one = held_ids.iter().next().unwrap();
    assert_eq!(
        body(&server, &format!("/api/missions/{one}/frames")).await,
        body(&restored, &format!("/api/missions/{one}/frames")).await,
        "the same replay"
    );
    let (status, listed) = restored.get_json(&format!("/api/batches/{batch}")).await;
    assert_eq!(status, 200, "{listed}");

    // Never over an existing file; PostgreSQL is pg_dump's.
    let (status, _, err) = process::run_to_exit(&[
        "backup",
        "--db",
        db.to_str().unwrap(),
        "--to",
        copy.to_str().unwrap(),
    ]);
    assert!(!status.success() && err.contains("exists"), "{err}");
    let (status, _, err) = process::run_to_exit(&[
        "backup",
        "--db",
        "postgres://sar@localhost/sar",
        "--to",
        "x.db",
    ]);
    assert!(!status.success() && err.contains("pg_dump"), "{err}");
}
