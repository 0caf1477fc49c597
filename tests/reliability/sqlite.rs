//! SQLite robustness: a database locked by another connection is waited for (the request
//! succeeds once the lock goes, it does not fail), and a lock held beyond the busy
//! timeout gives a temporary 503 with `Retry-After`, storing nothing; a database file from
//! an older schema is migrated on start with its contents kept; a corrupt, unopenable or
//! newer-schema file stops start-up of the real binary with a clear one-line message and
//! exit code 1 — no panic, no "serving on" line, and the bad file left exactly as it was.
use std::path::{Path, PathBuf};
use std::time::Duration;

use crate::support::{process, spawn_app, spawn_app_with};
use serde_json::json;
use sqlx::Connection;

fn mission() -> serde_json::Value {
    json!({"scenario": "scenario-2", "team": "uav_ugv", "seed": 5, "time_limit_s": 1.0})
}

async fn connect(db: &Path) -> sqlx::SqliteConnection {
    sqlx::SqliteConnection::connect(&format!("sqlite://{}", db.display()))
        .await
        .expect("connect to the test database")
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_locked_database_is_waited_for_not_failed() {
    let app = spawn_app_with(|c| c.workers = 0).await;
    let mut other = connect(&app.db).await;
    sqlx::query("BEGIN EXCLUSIVE")
        .execute(&mut other)
        .await
        .unwrap();
    let submit = {
        let (client, url) = (app.client.clone(), app.url("/api/missions"));
        tokio::spawn(async move {
            let resp = client.post(url).json(&mission()).send().await.unwrap();
            (resp.status().as_u16(), resp.text().await.unwrap())
        })
    };
    // Readers are not blocked by a writer (WAL) ...
    let (status, _) = app.get_json("/api/missions").await;
    assert_eq!(status, 200);
    // ... while the writer waits for the lock rather than failing.
    tokio::time::sleep(Duration::from_millis(700)).await;
    assert!(
        !submit.is_finished(),
        "the submission could not have been stored yet"
    );
    sqlx::query("COMMIT").execute(&mut other).await.unwrap();
    let (status, body) = tokio::time::timeout(Duration::from_secs(30), submit)
        .await
        .expect("answered once the lock is released")
        .unwrap();
    assert_eq!(status, 202, "{body}");
    let (_, list) = app.get_json("/api/missions").await;
    assert_eq!(list["missions"].as_array().unwrap().len(), 1);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_lock_held_beyond_the_busy_timeout_answers_503_with_retry_after_and_stores_nothing() {
    let app = spawn_app_with(|c| c.workers = 0).await;
    let mut other = connect(&app.db).await;
    sqlx::query("BEGIN EXCLUSIVE")
        .execute(&mut other)
        .await
        .unwrap();
    // The busy timeout (sar_server::store::sqlite::BUSY_TIMEOUT, 10 s) runs out: a temporary 503.
    let resp = app
        .client
        .post(app.url("/api/missions"))
        .json(&mission())
        .send()
        .await
        .unwrap();
    assert_eq!(resp.status(), 503);
    assert_eq!(resp.headers()["retry-after"], "2");
    let body: serde_json::Value = resp.json().await.unwrap();
    assert_eq!(body["error"]["code"], "unavailable", "{body}");
    sqlx::query("COMMIT").execute(&mut other).await.unwrap();
    let (_, list) = app.get_json("/api/missions").await;
    assert_eq!(list["missions"], json!([]), "nothing half-stored");
    let (status, body) = app.post_json("/api/missions", &mission()).await;
    assert_eq!(status, 202, "{body}");
}

/// The repository's migrations, in order.
fn migrations() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../migrations/sqlite");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "sql"))
        .collect();
    files.sort();
    assert!(!files.is_empty());
    files
}

fn version_of(file: &Path) -> i64 {
    let name = file.file_name().unwrap().to_str().unwrap();
    name.split('_').next().unwrap().parse().unwrap()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_older_schema_is_migrated_on_start_and_its_contents_kept() {
    // The database as the releases before the newest two migrations left it, plus a table
    // of the user's own that must survive.
    let all = migrations();
    // Missions as those releases stored them: made by today's binary, their requests and
    // results stripped of what the two migrations fill in (`field_noise.camera`, #26, in
    // requests; `explorer.map_period_s`, #25, in requests and results): an explorer
    // mission finished, and a drone-team and an explorer mission queued.
    let current = tempfile::tempdir().unwrap();
    let current_db = current.path().join("sar.db");
    let explorer = |seed: u64| json!({"scenario": "scenario-1", "team": "explorer_ugv", "seed": seed, "time_limit_s": 2.0});
    let finished_id = {
        let server = process::start(&current_db, &["--workers", "1"]).await;
        let (status, m) = server.post_json("/api/missions", &explorer(1)).await;
        assert_eq!(status, 202, "{m}");
        let id = m["id"].as_str().unwrap().to_string();
        let m = server.wait_ended(&id).await;
        assert_eq!(m["status"], "finished", "{m}");
        id
    };
    let (old_id, old_explorer_id) = {
        let server = process::start(&current_db, &["--workers", "0"]).await;
        let (status, m) = server.post_json("/api/missions", &mission()).await;
        assert_eq!(status, 202, "{m}");
        assert_eq!(m["request"]["field_noise"]["camera"], true, "{m}");
        let (status, e) = server.post_json("/api/missions", &explorer(2)).await;
        assert_eq!(status, 202, "{e}");
        assert_eq!(e["request"]["explorer"]["map_period_s"], 0.2, "{e}");
        (
            m["id"].as_str().unwrap().to_string(),
            e["id"].as_str().unwrap().to_string(),
        )
    };
    let older = tempfile::tempdir().unwrap();
    for m in &all[..all.len() - 2] {
        std::fs::copy(m, older.path().join(m.file_name().unwrap())).unwrap();
    }
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("sar.db");
    {
        let opts = sqlx::sqlite::SqliteConnectOptions::new()
            .filename(&db)
            .create_if_missing(true);
        let mut conn = sqlx::SqliteConnection::connect_with(&opts).await.unwrap();
        let migrator = sqlx::migrate::Migrator::new(older.path()).await.unwrap();
        migrator.run(&mut conn).await.unwrap();
        sqlx::query("CREATE TABLE lab_notes (note TEXT NOT NULL)")
            .execute(&mut conn)
            .await
            .unwrap();
        sqlx::query("INSERT INTO lab_notes (note) VALUES (?1)")
            .bind("calibrated 14 Dec")
            .execute(&mut conn)
            .await
            .unwrap();
        sqlx::query("ATTACH DATABASE ?1 AS cur")
            .bind(current_db.to_str().unwrap())
            .execute(&mut conn)
            .await
            .unwrap();
        for q in [
            "INSERT INTO missions SELECT * FROM cur.missions",
            r#"UPDATE missions SET request = REPLACE(request, ',"camera":true', '')"#,
            r#"UPDATE missions SET request = REPLACE(request, '"map_period_s":0.2,', '')"#,
            r#"UPDATE missions SET result = REPLACE(result, '"map_period_s":0.2,', '')"#,
            // A batch request as stored then, with numbers that JSON rewriting would change.
            r#"INSERT INTO batches (id, request, mission_count, created_at) VALUES ('b-old',
               '{"seeds":[-0.0],"time_limit_s":1e-7,"field_noise":{"tracks":true,"gusts":false}}', 0, 0)"#,
        ] {
            sqlx::query(q).execute(&mut conn).await.unwrap();
        }
        let old: Vec<(String, Option<String>)> =
            sqlx::query_as("SELECT request, result FROM missions")
                .fetch_all(&mut conn)
                .await
                .unwrap();
        assert_eq!(old.len(), 3);
        for (request, result) in &old {
            assert!(
                !request.contains("camera") && request.contains(r#""gusts":true}"#),
                "{request}"
            );
            assert!(!request.contains("map_period_s"), "{request}");
            assert!(
                result.as_ref().is_none_or(|r| !r.contains("map_period_s")),
                "{result:?}"
            );
        }
        assert_eq!(old.iter().filter(|(_, r)| r.is_some()).count(), 1);
        conn.close().await.unwrap();
    }

    let server = process::start(&db, &["--workers", "1"]).await;
    let (status, m) = server.post_json("/api/missions", &mission()).await;
    assert_eq!(status, 202, "{m}");
    let id = m["id"].as_str().unwrap().to_string();
    assert_eq!(server.wait_ended(&id).await["status"], "finished");
    // The missions queued before the upgrade ran as they were asked: without camera noise
    // (it did not exist), the explorer mapping every look; today's ask for the defaults.
    let (_, m) = server.get_json(&format!("/api/missions/{id}")).await;
    assert_eq!(m["request"]["field_noise"]["camera"], true, "{m}");
    assert_eq!(m["request"]["explorer"]["map_period_s"], 0.2, "{m}");
    for explorer_id in [&old_explorer_id, &finished_id] {
        let m = server.wait_ended(explorer_id).await;
        assert_eq!(m["status"], "finished", "{m}");
        assert_eq!(m["request"]["explorer"]["map_period_s"], 0.1, "{m}");
        assert_eq!(
            m["result"]["options"]["explorer"]["map_period_s"], 0.1,
            "{m}"
        );
    }
    let m = server.wait_ended(&old_id).await;
    assert_eq!(m["status"], "finished", "{m}");
    assert_eq!(
        m["request"]["field_noise"],
        json!({"tracks": true, "gusts": true, "camera": false}),
        "{m}"
    );
    drop(server);

    let mut conn = connect(&db).await;
    let applied: Vec<i64> =
        sqlx::query_scalar("SELECT version FROM _sqlx_migrations WHERE success ORDER BY version")
            .fetch_all(&mut conn)
            .await
            .unwrap();
    assert_eq!(
        applied,
        all.iter().map(|m| version_of(m)).collect::<Vec<_>>()
    );
    let note: String = sqlx::query_scalar("SELECT note FROM lab_notes")
        .fetch_one(&mut conn)
        .await
        .unwrap();
    assert_eq!(note, "calibrated 14 Dec");
    let batch: String = sqlx::query_scalar("SELECT request FROM batches WHERE id = 'b-old'")
        .fetch_one(&mut conn)
        .await
        .unwrap();
    assert_eq!(
        batch,
        r#"{"seeds":[-0.0],"time_limit_s":1e-7,"field_noise":{"tracks":true,"gusts":false,"camera":false}}"#
    );
}

/// Start the real binary on `db`; it must refuse with a message containing `expect`.
fn refuses(db: &Path, expect: &str) {
    let (status, out, err) = process::run_to_exit(&[
        "serve",
        "--bind",
        "127.0.0.1:0",
        "--workers",
        "0",
        "--db",
        db.to_str().unwrap(),
    ]);
    assert_eq!(status.code(), Some(1), "{}: {out}\n{err}", db.display());
    let last = err.lines().last().unwrap_or_default();
    assert!(last.starts_with("error: "), "{err}");
    assert!(
        last.contains(expect),
        "{}: expected {expect:?} in {last}",
        db.display()
    );
    assert!(
        !err.contains("panicked") && !out.contains("panicked"),
        "{err}"
    );
    assert!(!out.contains("serving on"), "{out}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_corrupt_or_unusable_database_stops_start_up_with_a_clear_message() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();

    // Random bytes.
    let noise: Vec<u8> = (0..9000u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    std::fs::write(p.join("noise.db"), &noise).unwrap();
    refuses(
        &p.join("noise.db"),
        "is not a SQLite database or is damaged",
    );
    assert_eq!(
        std::fs::read(p.join("noise.db")).unwrap(),
        noise,
        "left as it was"
    );

    // A SQLite header followed by garbage.
    let mut fake = b"SQLite format 3\0".to_vec();
    fake.extend(std::iter::repeat_n(0xA5u8, 4096));
    std::fs::write(p.join("header.db"), &fake).unwrap();
    refuses(
        &p.join("header.db"),
        "is not a SQLite database or is damaged",
    );

    // A real database cut short (as a full disk or a bad copy leaves it).
    let app = spawn_app().await;
    for seed in 0..20 {
        let mut m = mission();
        m["seed"] = json!(seed);
        assert_eq!(app.post_json("/api/missions", &m).await.0, 202);
    }
    let real = app.db.clone();
    let app_dir = app.stop().await;
    let bytes = std::fs::read(&real).unwrap();
    assert!(bytes.len() > 8192, "{} bytes", bytes.len());
    std::fs::write(p.join("cut.db"), &bytes[..bytes.len() / 2]).unwrap();
    refuses(&p.join("cut.db"), "is not a SQLite database or is damaged");
    drop(app_dir);

    // A directory where the file should be; a regular file where its directory should be.
    std::fs::create_dir(p.join("dir.db")).unwrap();
    refuses(
        &p.join("dir.db"),
        "check that it is a file (not a directory)",
    );
    std::fs::write(p.join("plain"), "x").unwrap();
    refuses(&p.join("plain").join("sar.db"), "cannot create");

    // A database written by a newer sar (a migration this binary does not know).
    let app = spawn_app().await;
    let newer = app.db.clone();
    let newer_dir = app.stop().await;
    let mut conn = connect(&newer).await;
    sqlx::query(
        "INSERT INTO _sqlx_migrations (version, description, success, checksum, execution_time) \
         VALUES (?1, ?2, 1, ?3, 0)",
    )
    .bind(9_999_i64)
    .bind("from the future")
    .bind(vec![0u8; 48])
    .execute(&mut conn)
    .await
    .unwrap();
    conn.close().await.unwrap();
    refuses(&newer, "has schema version 9999, written by a newer sar");
    drop(newer_dir);
}
