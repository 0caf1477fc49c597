//! Real processes on one PostgreSQL database: an API-only node (`sar serve --workers 0`)
//! and two `sar worker` nodes run a 200-mission batch; one worker is killed with
//! `kill -9` mid-batch. Its missions are re-run by the other once their lease expires,
//! every mission is stored exactly once (in the API's answers and in the tables), and
//! the results equal those of an SQLite run of the same seeds, except wall time.

use std::collections::HashMap;
use std::path::Path;
use std::time::{Duration, Instant};

use serde_json::{Value, json};
use sqlx::Row;

use crate::support::{self, postgres, process};

/// Short missions, so the batch stays quick: 100 seeds × both teams.
fn batch_request() -> Value {
    json!({"scenario": "scenario-1", "count": 100, "seed_start": 7, "time_limit_s": 15.0})
}

/// Poll a batch (through `get`) until `done(counts)` holds; bounded by [`support::WAIT`].
async fn wait_for<F, Fut>(what: &str, mut get: F, done: impl Fn(&Value) -> bool) -> Value
where
    F: FnMut() -> Fut,
    Fut: std::future::Future<Output = (u16, Value)>,
{
    let deadline = Instant::now() + support::WAIT;
    loop {
        let (status, batch) = get().await;
        assert_eq!(status, 200, "{batch}");
        if done(&batch) {
            return batch;
        }
        assert!(Instant::now() < deadline, "{what}: {}", batch["counts"]);
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
}

/// (team, seed) → the result without its wall-clock fields.
async fn results_by_seed<F, Fut>(batch: &Value, mut get: F) -> HashMap<(String, u64), Value>
where
    F: FnMut(String) -> Fut,
    Fut: std::future::Future<Output = (u16, Value)>,
{
    let mut out = HashMap::new();
    for m in batch["missions"].as_array().expect("missions") {
        let (status, mission) = get(format!("/api/missions/{}", m["id"].as_str().unwrap())).await;
        assert_eq!(status, 200, "{mission}");
        assert_eq!(mission["status"], "finished", "{mission}");
        let mut result = mission["result"].clone();
        let fields = result.as_object_mut().expect("a result");
        fields.remove("wall_time_s");
        fields.remove("real_time_factor");
        let key = (
            m["team"].as_str().unwrap().to_owned(),
            m["seed"].as_u64().unwrap(),
        );
        assert!(out.insert(key, result).is_none(), "a (team, seed) twice");
    }
    out
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn two_worker_nodes_share_a_batch_and_a_killed_one_loses_nothing() {
    let Some(cluster) = postgres::cluster("store::multinode") else {
        return;
    };
    let url = cluster.database().await;
    let leases = ["--lease-s", "2", "--max-attempts", "5"];
    let api = process::start(
        Path::new(&url),
        &[&["--workers", "0"][..], &leases].concat(),
    )
    .await;
    let mut doomed =
        process::start_worker(&url, &[&["--workers", "1"][..], &leases].concat()).await;
    let survivor = process::start_worker(&url, &[&["--workers", "1"][..], &leases].concat()).await;

    let (status, accepted) = api.post_json("/api/batches", &batch_request()).await;
    assert_eq!(status, 202, "{accepted}");
    let id = accepted["id"].as_str().expect("batch id").to_owned();
    let path = format!("/api/batches/{id}");
    wait_for(
        "some missions finish",
        || api.get_json(&path),
        |b| b["counts"]["finished"].as_u64().unwrap_or(0) >= 40,
    )
    .await;
    doomed.kill9();
    let batch = wait_for(
        "the batch finishes",
        || api.get_json(&path),
        |b| b["done"] == true,
    )
    .await;
    assert_eq!(batch["mission_count"], 200);
    assert_eq!(batch["counts"]["finished"], 200, "{}", batch["counts"]);
    assert!(
        survivor.logs().contains("mission finished"),
        "the survivor ran missions"
    );

    // Exactly once, in the tables too: one result, one frames row, victims once each.
    let pool = sqlx::PgPool::connect(&url).await.expect("connect");
    let row = sqlx::query(
        "SELECT COUNT(*) FILTER (WHERE status = 'succeeded') AS done, \
                COUNT(*) FILTER (WHERE result IS NULL) AS missing, \
                COALESCE(SUM(lost_leases), 0)::BIGINT AS lost, \
                (SELECT COUNT(*) FROM mission_frames) AS frames, \
                (SELECT COUNT(DISTINCT mission_id) FROM mission_victims) AS with_victims \
         FROM missions",
    )
    .fetch_one(&pool)
    .await
    .expect("count");
    let get = |c: &str| row.try_get::<i64, _>(c).expect(c);
    assert_eq!((get("done"), get("missing")), (200, 0));
    assert_eq!((get("frames"), get("with_victims")), (200, 200));
    assert!(
        get("lost") >= 1,
        "the killed worker's claim was taken back by lease expiry"
    );
    pool.close().await;

    // The same seeds on SQLite in one process give the same results.
    let api_ref = &api;
    let pg_results = results_by_seed(&batch, |p| async move { api_ref.get_json(&p).await }).await;
    let sqlite = support::spawn_app().await;
    let (status, accepted) = sqlite.post_json("/api/batches", &batch_request()).await;
    assert_eq!(status, 202, "{accepted}");
    let path = format!("/api/batches/{}", accepted["id"].as_str().unwrap());
    let batch = wait_for(
        "the SQLite batch finishes",
        || sqlite.get_json(&path),
        |b| b["done"] == true,
    )
    .await;
    let sqlite_ref = &sqlite;
    let sqlite_results =
        results_by_seed(&batch, |p| async move { sqlite_ref.get_json(&p).await }).await;
    assert_eq!(pg_results.len(), 200);
    for (key, result) in &pg_results {
        assert_eq!(Some(result), sqlite_results.get(key), "{key:?}");
    }
}
