//! The log of the real `sar` binary: plain text without ANSI colour codes when its output
//! is not a terminal (a file, a pipe), also without `NO_COLOR`; and with
//! `--log-format json` (here through its variable, `SAR_LOG_FORMAT`) one JSON object per
//! line, each with timestamp, level, target and message, carrying the request id of the
//! request it belongs to and the mission and batch ids of the mission it is about, so
//! that each mission's life reads by its id: accepted, claimed (by which worker, on which
//! node), finished with its outcome, or cancelled (queued, or while running).

use std::time::Duration;

use serde_json::{Value, json};

use crate::support::process::{self, ServerProcess};

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn text_logs_to_a_pipe_have_no_colour_codes() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("sar.db");
    let mut cmd = process::sar_command();
    // As a user runs `sar serve > server.log 2>&1`: no NO_COLOR, output not a terminal.
    cmd.env_remove("NO_COLOR")
        .args(["serve", "--bind", "127.0.0.1:0", "--workers", "1", "--db"])
        .arg(&db);
    let server = process::start_command(cmd, &db).await;
    let (status, m) = server
        .post_json(
            "/api/missions",
            &json!({"scenario": "scenario-2", "team": "uav_ugv", "seed": 1, "time_limit_s": 1.0}),
        )
        .await;
    assert_eq!(status, 202, "{m}");
    server.wait_ended(m["id"].as_str().unwrap()).await;
    let logs = server.logs();
    assert!(logs.contains("mission finished"), "{logs}");
    assert!(
        !logs.contains('\u{1b}'),
        "ANSI escape codes in a piped log:\n{logs:?}"
    );
}

/// Every line of the log as JSON (each must be one object).
fn lines(server: &ServerProcess) -> Vec<Value> {
    server
        .logs()
        .lines()
        .map(|l| {
            let v: Value =
                serde_json::from_str(l).unwrap_or_else(|e| panic!("not JSON ({e}): {l}"));
            assert!(v.is_object(), "{l}");
            for key in ["timestamp", "level", "target", "message"] {
                assert!(v[key].is_string(), "no {key}: {l}");
            }
            v
        })
        .collect()
}

/// The lines whose message is `message` about mission `id`.
fn about<'a>(lines: &'a [Value], message: &str, id: &str) -> Vec<&'a Value> {
    lines
        .iter()
        .filter(|l| l["message"] == message && l["mission_id"] == id)
        .collect()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn json_logs_trace_each_mission_by_its_id() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("sar.db");
    let server =
        process::start_with_env(&db, &["--workers", "1"], &[("SAR_LOG_FORMAT", "json")]).await;

    // A single mission, with the client's own request id.
    let resp = server
        .client
        .post(server.url("/api/missions"))
        .header("x-request-id", "req-logs-1")
        .json(&json!({"scenario": "scenario-2", "team": "uav_ugv", "seed": 3, "time_limit_s": 2.0}))
        .send()
        .await
        .unwrap();
    assert_eq!(resp.status(), 202);
    let single: Value = resp.json().await.unwrap();
    let single = single["id"].as_str().unwrap().to_owned();
    server.wait_ended(&single).await;

    // A batch of two.
    let (status, b) = server
        .post_json(
            "/api/batches",
            &json!({"scenario": "scenario-2", "teams": ["uav_ugv"], "count": 2, "time_limit_s": 1.0}),
        )
        .await;
    assert_eq!(status, 202, "{b}");
    let batch = b["id"].as_str().unwrap().to_owned();
    let in_batch = server.mission_ids(&format!("batch={batch}")).await;
    assert_eq!(in_batch.len(), 2);
    for id in &in_batch {
        server.wait_ended(id).await;
    }

    // One mission cancelled while it runs (paced, so it runs long enough), one while
    // queued behind it (one worker).
    let (_, running) = server
        .post_json(
            "/api/missions",
            &json!({"scenario": "scenario-2", "team": "uav_ugv", "seed": 4, "time_limit_s": 300.0, "pace": 1.0}),
        )
        .await;
    let running = running["id"].as_str().unwrap().to_owned();
    let (_, queued) = server
        .post_json(
            "/api/missions",
            &json!({"scenario": "scenario-2", "team": "uav_ugv", "seed": 5, "time_limit_s": 1.0}),
        )
        .await;
    let queued = queued["id"].as_str().unwrap().to_owned();
    let deadline = tokio::time::Instant::now() + crate::support::WAIT;
    loop {
        let (_, m) = server.get_json(&format!("/api/missions/{running}")).await;
        if m["status"] == "running" {
            break;
        }
        assert!(tokio::time::Instant::now() < deadline, "{m}");
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    for id in [&queued, &running] {
        let (status, body) = server
            .post_json(&format!("/api/missions/{id}/cancel"), &json!({}))
            .await;
        assert!(status == 200 || status == 202, "{status} {body}");
    }
    assert_eq!(server.wait_ended(&running).await["status"], "cancelled");
    assert_eq!(server.wait_ended(&queued).await["status"], "cancelled");
    // The worker's last line about a mission comes right after its row is stored.
    tokio::time::sleep(Duration::from_millis(300)).await;

    let lines = lines(&server);
    let accepted = about(&lines, "mission accepted", &single);
    assert_eq!(accepted.len(), 1, "{accepted:?}");
    assert_eq!(accepted[0]["request_id"], "req-logs-1", "{}", accepted[0]);
    assert_eq!(accepted[0]["level"], "INFO");
    let claimed = about(&lines, "mission claimed", &single);
    assert_eq!(claimed.len(), 1);
    assert!(
        claimed[0]["worker"].as_str().is_some_and(|w| !w.is_empty()),
        "{}",
        claimed[0]
    );
    assert!(
        claimed[0]["node"].as_str().is_some_and(|n| !n.is_empty()),
        "{}",
        claimed[0]
    );
    let finished = about(&lines, "mission finished", &single);
    assert_eq!(finished.len(), 1);
    assert!(finished[0]["outcome"].is_string(), "{}", finished[0]);
    // The access log line of that request carries its id too.
    assert!(
        lines
            .iter()
            .any(|l| l["request_id"] == "req-logs-1" && l["status"] == 202),
        "no access-log line with the request id"
    );

    for id in &in_batch {
        for message in ["mission accepted", "mission claimed", "mission finished"] {
            let found = about(&lines, message, id);
            assert_eq!(found.len(), 1, "{message} {id}");
            assert_eq!(found[0]["batch_id"], batch.as_str(), "{}", found[0]);
        }
    }
    assert!(
        lines
            .iter()
            .any(|l| l["message"] == "batch accepted" && l["batch_id"] == batch.as_str())
    );

    assert_eq!(
        about(&lines, "mission cancelled (queued)", &queued).len(),
        1
    );
    assert!(about(&lines, "mission claimed", &queued).is_empty());
    assert_eq!(
        about(&lines, "mission cancel requested (running)", &running).len(),
        1
    );
    assert_eq!(about(&lines, "mission cancelled", &running).len(), 1);
}
