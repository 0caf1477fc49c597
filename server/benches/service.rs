//! Service benchmarks (not tests): `cargo bench -p sar-server --bench service`.
//!
//! Starts the real service in-process on `127.0.0.1:0` with a temporary SQLite file and
//! measures, printing one line per figure:
//! 1. mission throughput: plain `sim_core::run` on 1 and on all cores (the single-run
//!    speed and what the machine itself scales to), then the service with 1 worker and
//!    with one worker per core, and the pool's ratio to cores × the single-run speed
//!    (the four in turn, over several rounds; medians);
//! 2. `GET /api/missions/{id}` while the workers run a batch: the most requests/s and
//!    their latency with `wrk` (closed loop, saturating; Debian package `wrk`, skipped
//!    when absent), then the latency at the target rate of 10,000 requests/s with the
//!    open-loop generator `tools::open_loop` (`SAR_BENCH_OPEN_LOOP_RATE`);
//! 3. the time to accept a 1,000-mission batch (`POST /api/batches`) and a 10,000-mission
//!    sweep (`POST /api/sweeps`);
//! 4. how much 100 WebSocket viewers slow the simulation: at 10 Hz (viewers of a mission
//!    paced at real time, while unpaced probe missions run on the other worker: the
//!    probes' wall time with and without the viewers), and in the worst case (viewers of
//!    an unpaced mission, receiving every frame as fast as it is recorded);
//! 5. the stored frame blob of one full mission per team (stored and uncompressed bytes,
//!    and the size of the replay's JSON answer).
//!
//! Environment: `SAR_BENCH_TIME_LIMIT_S` (simulated seconds per throughput mission,
//! default 600), `SAR_BENCH_MISSIONS` (missions per worker for the throughput run, default
//! 40), `SAR_BENCH_THROUGHPUT_ROUNDS` (default 5), `SAR_BENCH_THROUGHPUT_POLICIES` (e.g.
//! `idle,nice`: measure the service with each), `SAR_BENCH_VIEWERS` (default 100), `SAR_BENCH_PROBES` (default 10), `SAR_BENCH_VIEWER_ROUNDS` (default 7), `SAR_BENCH_WORKER_POLICY`
//! (`--worker-policy` of the throughput, load and 10 Hz viewer cases: `nice`, the
//! default, or `idle`), `SAR_BENCH_WORKER_NICE` (its `--worker-nice`, default 10),
//! `SAR_BENCH_WRK_SECONDS` (default 10), `SAR_BENCH_ONLY` (comma-separated sections:
//! `throughput`, `load`, `batch`, `viewers`, `frames`; default all), `SAR_BENCH_DB` (the
//! `load` section on this database instead of a temporary SQLite file, e.g. a
//! `postgres://` URL).
#[path = "../../tests/support/mod.rs"]
mod support;
// The tools' unit tests and the parts only other benches use are compiled out here (their
// tests run in the `api` test area).
#[allow(dead_code, unused_imports)]
mod tools;

use std::time::{Duration, Instant};

use futures::StreamExt;
use sar_server::config::WorkerPolicy;
use serde_json::{Value, json};
use support::{TestApp, spawn_app_with};

fn median(v: &[f64]) -> f64 {
    sar_server::domain::stats::summarize(v)
        .median
        .unwrap_or(f64::NAN)
}

/// `SAR_BENCH_WORKER_POLICY`: `nice` (the service's default) or `idle`.
fn bench_worker_policy() -> WorkerPolicy {
    match std::env::var("SAR_BENCH_WORKER_POLICY").as_deref() {
        Ok("idle") => WorkerPolicy::Idle,
        _ => WorkerPolicy::Nice,
    }
}

/// `SAR_BENCH_THROUGHPUT_POLICIES`: comma-separated worker policies to measure the
/// throughput with (default: `SAR_BENCH_WORKER_POLICY`'s).
fn throughput_policies() -> Vec<WorkerPolicy> {
    match std::env::var("SAR_BENCH_THROUGHPUT_POLICIES") {
        Ok(list) => list
            .split(',')
            .map(|p| match p.trim() {
                "nice" => WorkerPolicy::Nice,
                "idle" => WorkerPolicy::Idle,
                other => panic!("SAR_BENCH_THROUGHPUT_POLICIES: unknown policy '{other}'"),
            })
            .collect(),
        Err(_) => vec![bench_worker_policy()],
    }
}

/// `a[i] / (k × b[i])` for each round.
fn ratio(a: &[f64], b: &[f64], k: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(a, b)| a / (k * b)).collect()
}

fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// One throughput measurement.
#[derive(Debug, Clone, Copy)]
struct Run {
    /// Missions per second over the span.
    rate: f64,
    /// Mean wall time of one simulation, s.
    mean_sim_s: f64,
    /// Σ simulation wall / (threads × span): the share of the span the threads spent
    /// simulating. What the service adds shows here, apart from the machine's speed.
    busy: f64,
}

/// One measurement of a throughput round: bare sim-core on N threads, or the service
/// (with the worker policy at this index) with N workers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Case {
    Bare(usize),
    Service(usize, usize),
}

/// The sim-core options the service runs a request `{scenario, team, seed, time_limit_s}`
/// with: its defaults (noise and field noise on, the server's frame rate), which are not
/// sim-core's (noise-free), so the bare runs simulate what the workers do.
fn service_options(team: sim_core::Team, seed: u64, time_limit_s: f64) -> sim_core::MissionOptions {
    use sar_server::domain::model::{CommonOptions, MissionSpec, OptionsRequest};
    let frame_rate = sar_server::config::ServeConfig::default().frame_rate;
    let common = CommonOptions::parse(
        OptionsRequest {
            time_limit_s: Some(time_limit_s),
            ..OptionsRequest::default()
        },
        frame_rate,
    )
    .expect("valid options");
    MissionSpec::new("scenario-1".into(), team, seed, &common, None).options()
}

/// Plain `sim_core::run` on `threads` threads taking
/// `threads × per_thread` missions from one shared counter, in the order the service's
/// batch queues them (seeds 0.., each with `uav_ugv` then `slam_ugv`), no service
/// involved, with the service's options.
fn bare_rate(threads: usize, per_thread: u64, time_limit_s: f64) -> Run {
    let scenario = sim_core::scenario::builtin("scenario-1").expect("built-in");
    let total = threads as u64 * per_thread;
    let next = std::sync::atomic::AtomicU64::new(0);
    let t0 = Instant::now();
    let sim_s: f64 = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                let (scenario, next) = (&scenario, &next);
                s.spawn(move || {
                    let mut sim_s = 0.0;
                    loop {
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        if i >= total {
                            break;
                        }
                        let team = if i % 2 == 0 {
                            sim_core::Team::UAV_UGV
                        } else {
                            sim_core::Team::SLAM_UGV
                        };
                        let options = service_options(team, i / 2, time_limit_s);
                        let t = Instant::now();
                        let r = sim_core::run(scenario, &options).expect("runs");
                        sim_s += t.elapsed().as_secs_f64();
                        assert!(r.sim_time_s > 0.0);
                    }
                    sim_s
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("bare thread"))
            .sum()
    });
    let span = t0.elapsed().as_secs_f64();
    Run {
        rate: total as f64 / span,
        mean_sim_s: sim_s / total as f64,
        busy: sim_s / (threads as f64 * span),
    }
}

/// Wait for a batch with cheap polls (is any of its missions still queued or running?),
/// so that waiting takes next to no CPU from the workers being measured.
async fn wait_batch_quietly(app: &TestApp, batch: &str) {
    let deadline = Instant::now() + Duration::from_secs(1800);
    for status in ["queued", "running"] {
        loop {
            let (code, page) = app
                .get_json(&format!(
                    "/api/missions?batch={batch}&status={status}&limit=1"
                ))
                .await;
            assert_eq!(code, 200, "{page}");
            if page["missions"].as_array().is_some_and(|a| a.is_empty()) {
                break;
            }
            assert!(Instant::now() < deadline, "batch {batch} not done");
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
    }
}

fn unix_s(rfc3339: &Value) -> Option<f64> {
    let t = time::OffsetDateTime::parse(
        rfc3339.as_str()?,
        &time::format_description::well_known::Rfc3339,
    )
    .ok()?;
    Some(t.unix_timestamp_nanos() as f64 * 1e-9)
}

/// Missions per second of the service with `workers` workers: from the first mission's
/// start to the last one's end as stored (so the time to accept the batch and to notice
/// its end are not counted).
async fn throughput(workers: usize, missions: u64, time_limit_s: f64, policy: WorkerPolicy) -> Run {
    let app = spawn_app_with(|c| {
        c.workers = workers;
        c.worker_policy = policy;
    })
    .await;
    // `count` seeds × 2 teams.
    let seeds = (missions / 2).max(1);
    let t0 = Instant::now();
    let (status, b) = app
        .post_json(
            "/api/batches",
            &json!({"scenario": "scenario-1", "count": seeds, "time_limit_s": time_limit_s}),
        )
        .await;
    assert_eq!(status, 202, "{b}");
    let batch = b["id"].as_str().unwrap().to_string();
    wait_batch_quietly(&app, &batch).await;
    let wall = t0.elapsed().as_secs_f64();
    let (_, list) = app
        .get_json(&format!("/api/missions?batch={batch}&limit=500"))
        .await;
    let list = list["missions"].as_array().unwrap();
    assert!(list.iter().all(|m| m["status"] == "finished"));
    let n = list.len() as f64;
    let first = list.iter().filter_map(|m| unix_s(&m["started_at"]));
    let last = list.iter().filter_map(|m| unix_s(&m["finished_at"]));
    let busy = last.fold(f64::MIN, f64::max) - first.fold(f64::MAX, f64::min);
    let rate = n / busy;
    let sims: Vec<f64> = list
        .iter()
        .filter_map(|m| m["result"]["wall_time_s"].as_f64())
        .collect();
    let sim_total: f64 = sims.iter().sum();
    let mean_sim = sim_total / sims.len().max(1) as f64;
    println!(
        "throughput: {workers} worker(s) ({policy:?}): {n} missions of {time_limit_s} s simulated in {busy:.2} s from first start to last end ({wall:.2} s from the POST to noticing the end) = {rate:.3} missions/s (each simulation {mean_sim:.3} s wall on average)"
    );
    app.stop().await;
    Run {
        rate,
        mean_sim_s: mean_sim,
        busy: sim_total / (workers as f64 * busy),
    }
}

fn wrk(url: &str, seconds: u64) -> Option<String> {
    let out = std::process::Command::new("wrk")
        .args(["-t2", "-c32", &format!("-d{seconds}s"), "--latency", url])
        .output()
        .ok()?;
    Some(String::from_utf8_lossy(&out.stdout).into_owned())
}

fn spawn_viewers(app: &TestApp, id: &str, n: usize) -> Vec<tokio::task::JoinHandle<usize>> {
    (0..n)
        .map(|_| {
            let url = app.ws_url(&format!("/api/missions/{id}/live"));
            tokio::spawn(async move {
                let (mut ws, _) = tokio_tungstenite::connect_async(url)
                    .await
                    .expect("connect");
                let mut n = 0usize;
                while let Ok(Some(Ok(_))) =
                    tokio::time::timeout(Duration::from_secs(300), ws.next()).await
                {
                    n += 1;
                }
                n
            })
        })
        .collect()
}

/// Worst case: `viewers` watch one unpaced mission, so frames arrive as fast as the
/// simulation records them (thousands per second). Returns its wall time and the
/// messages delivered.
async fn unpaced_mission_with_viewers(viewers: usize) -> (f64, usize) {
    let app = spawn_app_with(|c| c.workers = 1).await;
    // A short paced mission holds the only worker for ~1 s, so the viewers are all
    // connected before the measured mission starts; its own wall time (measured by the
    // worker around the simulation) is what is compared.
    let (status, _) = app
        .post_json(
            "/api/missions",
            &json!({"scenario": "scenario-1", "team": "slam_ugv", "seed": 9, "time_limit_s": 10.0, "pace": 10.0}),
        )
        .await;
    assert_eq!(status, 202);
    let (status, m) = app
        .post_json(
            "/api/missions",
            &json!({"scenario": "scenario-1", "team": "uav_ugv", "seed": 1, "time_limit_s": 120.0}),
        )
        .await;
    assert_eq!(status, 202);
    let id = m["id"].as_str().unwrap().to_string();
    let mut received = 0;
    for w in spawn_viewers(&app, &id, viewers) {
        received += w.await.unwrap_or(0);
    }
    let done = app.wait_finished(&id).await;
    let wall = done["result"]["wall_time_s"].as_f64().unwrap();
    app.stop().await;
    (wall, received)
}

/// The 10 Hz case: `viewers` watch a mission paced at real time with frames at 10 Hz,
/// while the other worker runs `probes` unpaced 600 s missions one after the other.
/// Returns the probes' mean wall time and the viewers' mean message rate (per second).
async fn probes_beside_watched_mission(viewers: usize, probes: u64) -> (f64, f64) {
    let nice: i32 = env_or("SAR_BENCH_WORKER_NICE", 10);
    let policy = bench_worker_policy();
    let app = spawn_app_with(|c| {
        c.workers = 2;
        c.worker_nice = nice;
        c.worker_policy = policy;
    })
    .await;
    let (status, m) = app
        .post_json(
            "/api/missions",
            &json!({"scenario": "scenario-1", "team": "uav_ugv", "seed": 1, "time_limit_s": 600.0, "pace": 1.0}),
        )
        .await;
    assert_eq!(status, 202);
    let id = m["id"].as_str().unwrap().to_string();
    let t0 = Instant::now();
    let watchers = spawn_viewers(&app, &id, viewers);
    tokio::time::sleep(Duration::from_millis(500)).await;
    let (status, b) = app
        .post_json(
            "/api/batches",
            &json!({"scenario": "scenario-1", "teams": ["slam_ugv"], "count": probes, "time_limit_s": 600.0}),
        )
        .await;
    assert_eq!(status, 202, "{b}");
    let bid = b["id"].as_str().unwrap().to_string();
    app.wait_batch(&bid).await;
    let (_, list) = app
        .get_json(&format!("/api/missions?batch={bid}&limit=500"))
        .await;
    let walls: Vec<f64> = list["missions"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|m| m["result"]["wall_time_s"].as_f64())
        .collect();
    let (status, _) = app
        .post_json(&format!("/api/missions/{id}/cancel"), &json!({}))
        .await;
    assert!(status == 200 || status == 202);
    let watched_s = t0.elapsed().as_secs_f64();
    let mut received = 0;
    for w in watchers {
        received += w.await.unwrap_or(0);
    }
    app.stop().await;
    let rate = if viewers > 0 {
        received as f64 / viewers as f64 / watched_s
    } else {
        0.0
    };
    (walls.iter().sum::<f64>() / walls.len() as f64, rate)
}

fn main() {
    // Bare sim-core and the service run in this process: both get the same string
    // functions as the `sar` binary (it may execute this bench again).
    sar_server::string_functions::reexec_if_helpful();
    tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .expect("tokio runtime")
        .block_on(bench());
}

async fn bench() {
    let time_limit_s: f64 = env_or("SAR_BENCH_TIME_LIMIT_S", 600.0);
    // Per worker (and per bare thread). A finite batch ends with some workers idle while
    // the last missions finish (up to one 600 s `slam_ugv` mission, ~0.4 s here), so
    // batches must be long for that tail not to weigh on the rate: 40 each.
    let per_worker: u64 = env_or("SAR_BENCH_MISSIONS", 40);
    let viewers: usize = env_or("SAR_BENCH_VIEWERS", 100);
    let wrk_seconds: u64 = env_or("SAR_BENCH_WRK_SECONDS", 10);
    let only = std::env::var("SAR_BENCH_ONLY").unwrap_or_default();
    let want = |section: &str| only.is_empty() || only.split(',').any(|s| s.trim() == section);
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    println!(
        "machine: {cores} cores; {}",
        sar_server::string_functions::describe()
    );

    if want("throughput") {
        // 1. Throughput: bare sim-core (no service) on 1 and on `cores` threads, and the
        // service with 1 and `cores` workers (for each worker policy asked for), on the
        // same missions, in turn in each of several rounds (after a warm-up), in an order
        // reversed every other round, so that drift in the machine's speed does not
        // favour any; medians over rounds.
        let rounds: usize = env_or("SAR_BENCH_THROUGHPUT_ROUNDS", 5);
        let policies = throughput_policies();
        let _warm_up = bare_rate(1, 2, time_limit_s);
        // Per round: bare on (1, cores) threads, and per policy the service with (1, cores)
        // workers.
        let mut bare_runs: Vec<(Run, Run)> = Vec::new();
        let mut service_runs: Vec<Vec<(Run, Run)>> = vec![Vec::new(); policies.len()];
        for round in 1..=rounds {
            let steal = tools::steal::StealMonitor::start();
            // Odd rounds run bare 1, bare N, then per policy the service with 1 and N
            // workers; even rounds the same in reverse order. The machine's speed drifts by
            // ±10 % over tens of seconds; with a fixed order, a drift would always favour
            // the runs that come first.
            let mut cases = vec![Case::Bare(1), Case::Bare(cores)];
            for k in 0..policies.len() {
                cases.extend([Case::Service(k, 1), Case::Service(k, cores)]);
            }
            if round % 2 == 0 {
                cases.reverse();
            }
            let mut measured = std::collections::HashMap::new();
            for case in cases {
                let run = match case {
                    Case::Bare(threads) => bare_rate(threads, per_worker, time_limit_s),
                    Case::Service(k, workers) => {
                        let missions = per_worker * workers as u64;
                        throughput(workers, missions, time_limit_s, policies[k]).await
                    }
                };
                measured.insert(case, run);
            }
            let (b1, bn) = (measured[&Case::Bare(1)], measured[&Case::Bare(cores)]);
            bare_runs.push((b1, bn));
            for (k, &policy) in policies.iter().enumerate() {
                let (one, all) = (
                    measured[&Case::Service(k, 1)],
                    measured[&Case::Service(k, cores)],
                );
                service_runs[k].push((one, all));
                println!(
                    "throughput: round {round} ({policy:?}): bare 1 thread {:.3}, bare {cores} threads {:.3}, 1 worker {:.3}, {cores} workers {:.3} missions/s: pool / (cores × single-run speed) = {:.3}; pool / (cores × 1 worker) = {:.3}; busy: bare {:.3} / {:.3}, service {:.3} / {:.3}",
                    b1.rate,
                    bn.rate,
                    one.rate,
                    all.rate,
                    all.rate / (cores as f64 * b1.rate),
                    all.rate / (cores as f64 * one.rate),
                    b1.busy,
                    bn.busy,
                    one.busy,
                    all.busy,
                );
            }
            println!(
                "throughput: round {round}{}",
                tools::steal::describe(steal.stop())
            );
        }
        let n = cores as f64;
        // The median over the rounds of a figure of round i.
        let over = |f: &dyn Fn(usize) -> f64| median(&(0..rounds).map(f).collect::<Vec<_>>());
        let b = &bare_runs;
        println!(
            "throughput: medians over {rounds} rounds: bare sim-core 1 thread {:.3} missions/s, {cores} threads {:.3} missions/s (machine scaling {:.3} of ideal, median of the rounds)",
            over(&|i| b[i].0.rate),
            over(&|i| b[i].1.rate),
            over(&|i| b[i].1.rate / (n * b[i].0.rate)),
        );
        println!(
            "throughput: bare sim-core, medians: busy {:.3} on 1 thread, {:.3} on {cores}; simulation wall {:.4} s alone, {:.4} s {cores} at once ({:.3}×)",
            over(&|i| b[i].0.busy),
            over(&|i| b[i].1.busy),
            over(&|i| b[i].0.mean_sim_s),
            over(&|i| b[i].1.mean_sim_s),
            over(&|i| b[i].1.mean_sim_s / b[i].0.mean_sim_s),
        );
        for (policy, s) in policies.iter().zip(&service_runs) {
            println!(
                "throughput ({policy:?}): service, medians: busy {:.3} with 1 worker, {:.3} with {cores}; simulation wall {:.4} s alone, {:.4} s {cores} at once ({:.3}×); {cores}-worker simulation wall / bare {cores}-thread one {:.3}",
                over(&|i| s[i].0.busy),
                over(&|i| s[i].1.busy),
                over(&|i| s[i].0.mean_sim_s),
                over(&|i| s[i].1.mean_sim_s),
                over(&|i| s[i].1.mean_sim_s / s[i].0.mean_sim_s),
                over(&|i| s[i].1.mean_sim_s / b[i].1.mean_sim_s),
            );
            println!(
                "throughput ({policy:?}): service 1 worker {:.3}, {cores} workers {:.3} missions/s; medians of the rounds' ratios: pool / (cores × single-run speed) = {:.3}; pool / bare {cores} threads = {:.3}; 1 worker / bare 1 thread = {:.3}; pool / (cores × 1 worker) = {:.3}",
                over(&|i| s[i].0.rate),
                over(&|i| s[i].1.rate),
                over(&|i| s[i].1.rate / (n * b[i].0.rate)),
                over(&|i| s[i].1.rate / b[i].1.rate),
                over(&|i| s[i].0.rate / b[i].0.rate),
                over(&|i| s[i].1.rate / (n * s[i].0.rate)),
            );
        }
    }

    if want("load") {
        // 2. GET /api/missions/{id} under load while missions run; on the database of
        // `SAR_BENCH_DB` when set (e.g. a `postgres://` URL: an API node of a shared
        // database, issue #13), else a temporary SQLite file.
        let bench_db = std::env::var("SAR_BENCH_DB").ok().map(|d| {
            d.parse::<sar_server::store::DbLocation>()
                .expect("SAR_BENCH_DB")
        });
        let app = spawn_app_with(|c| {
            c.workers = cores;
            c.worker_policy = bench_worker_policy();
            if let Some(db) = bench_db {
                c.db = db;
            }
        })
        .await;
        let (_, m) = app
            .post_json(
                "/api/missions",
                &json!({"scenario": "scenario-1", "team": "uav_ugv", "seed": 1, "time_limit_s": 5.0}),
            )
            .await;
        let id = m["id"].as_str().unwrap().to_string();
        app.wait_finished(&id).await;
        let (_, b) = app
            .post_json(
                "/api/batches",
                &json!({"scenario": "scenario-1", "count": 500, "time_limit_s": 600.0}),
            )
            .await;
        tokio::time::sleep(Duration::from_millis(500)).await;
        let (_, running) = app.get_json("/api/missions?status=running").await;
        println!(
            "load: {} missions running during the wrk run",
            running["missions"].as_array().map_or(0, |a| a.len())
        );
        let url = app.url(&format!("/api/missions/{id}"));
        match wrk(&url, wrk_seconds) {
            Some(out) => {
                println!("load: wrk -t2 -c32 -d{wrk_seconds}s --latency GET /api/missions/{{id}}:");
                for line in out.lines() {
                    println!("  {line}");
                }
            }
            None => println!("load: wrk not installed (apt-get install wrk); skipped"),
        }
        // The same route at the target rate, open loop (see `tools::open_loop`):
        // latency counted from each request's scheduled time, for a finished mission
        // (served from the read cache) and for a queued one (read from SQLite).
        let (_, queued) = app
            .get_json(&format!(
                "/api/missions?batch={}&status=queued&limit=1",
                b["id"].as_str().unwrap()
            ))
            .await;
        let queued_id = queued["missions"][0]["id"].as_str().unwrap().to_string();
        let rate: f64 = env_or("SAR_BENCH_OPEN_LOOP_RATE", 10_000.0);
        for (what, mid) in [("finished", &id), ("queued", &queued_id)] {
            let (addr, path) = (app.addr, format!("/api/missions/{mid}"));
            let secs = wrk_seconds;
            let steal = tools::steal::StealMonitor::start();
            let r = tokio::task::spawn_blocking(move || {
                tools::open_loop::run(addr, &path, rate, Duration::from_secs(secs), 32)
            })
            .await
            .unwrap()
            .expect("open-loop run");
            let steal = tools::steal::describe(steal.stop());
            let (_, running) = app.get_json("/api/missions?status=running").await;
            println!(
                "load: open loop, GET /api/missions/{{id}} of a {what} mission at {rate:.0} req/s for {secs} s over 32 connections ({} missions running at the end): {} answers ({} not 200) = {:.0} req/s; latency from the scheduled time p50 {:.2} ms, p90 {:.2} ms, p99 {:.2} ms, p99.9 {:.2} ms, max {:.2} ms; from the send p50 {:.2} ms, p99 {:.2} ms, max {:.2} ms{steal}",
                running["missions"].as_array().map_or(0, |a| a.len()),
                r.ok + r.not_ok,
                r.not_ok,
                r.achieved_rate(),
                r.scheduled_ms(0.5),
                r.scheduled_ms(0.9),
                r.scheduled_ms(0.99),
                r.scheduled_ms(0.999),
                r.scheduled_ms(1.0),
                r.sent_ms(0.5),
                r.sent_ms(0.99),
                r.sent_ms(1.0),
            );
        }
        app.stop().await;
    }

    if want("batch") {
        // 3. 1,000-mission batch accept time (no workers, so only the API and SQLite count).
        let app = spawn_app_with(|c| {
            c.workers = 0;
            c.queue_capacity = 1_000_000;
        })
        .await;
        // 3b. and a 10,000-mission sweep (#14's target: < 1 s): 2 axes × 5 values = 25
        // points × 2 teams × 200 seeds, each point expanded and checked, one transaction.
        for (what, path, body, missions) in [
            (
                "batch accept: 1000 missions",
                "/api/batches",
                json!({"scenarios": ["scenario-1", "scenario-2"], "count": 250}),
                1000,
            ),
            (
                "sweep accept: 10000 missions (25 points)",
                "/api/sweeps",
                json!({"base": {"scenario": "scenario-1"},
                       "axes": {"radio.loss": {"from": 0.0, "to": 0.4, "step": 0.1},
                                "time_limit_s": [100, 200, 300, 400, 500]},
                       "count": 200}),
                10_000,
            ),
        ] {
            let mut times = Vec::new();
            for _ in 0..5 {
                let t0 = Instant::now();
                let (status, b) = app.post_json(path, &body).await;
                times.push(t0.elapsed().as_secs_f64());
                assert_eq!(status, 202, "{b}");
                assert_eq!(b["mission_count"], missions);
            }
            times.sort_by(f64::total_cmp);
            println!(
                "{what}: median {:.1} ms, max {:.1} ms (5 runs)",
                times[2] * 1e3,
                times[4] * 1e3
            );
        }
        app.stop().await;
    }

    if want("viewers") {
        // 4. Viewers.
        let probes: u64 = env_or("SAR_BENCH_PROBES", 10);
        // Alternate the two cases so warm-up and drift do not favour either; the machine's
        // drift moves single rounds by ±10 %, as much as the target, so 7 rounds and the
        // median of their ratios.
        let (mut alone, mut watched, mut rate) = (Vec::new(), Vec::new(), 0.0);
        let rounds: usize = env_or("SAR_BENCH_VIEWER_ROUNDS", 7);
        for _ in 0..rounds {
            alone.push(probes_beside_watched_mission(0, probes).await.0);
            let (w, r) = probes_beside_watched_mission(viewers, probes).await;
            watched.push(w);
            rate = r;
        }
        let slowdown: Vec<f64> = ratio(&watched, &alone, 1.0)
            .iter()
            .map(|r| (r - 1.0) * 100.0)
            .collect();
        let (lo, hi) = slowdown
            .iter()
            .fold((f64::MAX, f64::MIN), |(lo, hi), &x| (lo.min(x), hi.max(x)));
        println!(
            "viewers at 10 Hz (worker policy {:?}, nice {}): probe missions (600 s slam_ugv, unpaced) beside a real-time mission: {:.3} s wall each with 0 viewers {alone:.3?}, {:.3} s with {viewers} viewers {watched:.3?} receiving {rate:.1} msg/s each; slowdown median of the rounds {:+.1} % (rounds {lo:+.1} to {hi:+.1} %)",
            bench_worker_policy(),
            env_or::<i32>("SAR_BENCH_WORKER_NICE", 10),
            median(&alone),
            median(&watched),
            median(&slowdown),
        );
        let (alone, _) = unpaced_mission_with_viewers(0).await;
        let (watched, msgs) = unpaced_mission_with_viewers(viewers).await;
        println!(
            "viewers, worst case: one unpaced 120 s mission: {alone:.3} s wall alone, {watched:.3} s with {viewers} viewers ({msgs} messages delivered) = {:+.1} %",
            (watched / alone - 1.0) * 100.0
        );
    }

    if want("frames") {
        // 5. Frame storage per full mission.
        let app = spawn_app_with(|c| c.workers = cores).await;
        for team in ["uav_ugv", "slam_ugv"] {
            let (_, m) = app
                .post_json(
                    "/api/missions",
                    &json!({"scenario": "scenario-1", "team": team, "seed": 1}),
                )
                .await;
            let id = m["id"].as_str().unwrap().to_string();
            let done = app.wait_finished(&id).await;
            let gz = app
                .client
                .get(app.url(&format!("/api/missions/{id}/frames")))
                .header("accept-encoding", "gzip")
                .send()
                .await
                .unwrap()
                .bytes()
                .await
                .unwrap()
                .len();
            let raw = app
                .client
                .get(app.url(&format!("/api/missions/{id}/frames")))
                .send()
                .await
                .unwrap()
                .bytes()
                .await
                .unwrap();
            let frames = serde_json::from_slice::<Value>(&raw).unwrap()["frames"]
                .as_array()
                .map_or(0, |a| a.len());
            let pool = sqlx::SqlitePool::connect(&format!("sqlite://{}?mode=ro", app.db.display()))
                .await
                .unwrap();
            let (encoding, stored, packed): (String, i64, i64) = sqlx::query_as(
                "SELECT encoding, length(data), raw_bytes FROM mission_frames WHERE mission_id = ?1",
            )
            .bind(&id)
            .fetch_one(&pool)
            .await
            .unwrap();
            pool.close().await;
            println!(
                "frames: {team}: {:.1} s simulated ({}), {frames} frames: {stored} bytes stored ({encoding}, {packed} bytes before compression); GET /frames answers {} bytes of JSON, {gz} with gzip",
                done["result"]["sim_time_s"].as_f64().unwrap_or(0.0),
                done["result"]["outcome"].as_str().unwrap_or("?"),
                raw.len()
            );
        }
        app.stop().await;
    }
}
