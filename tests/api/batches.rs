//! Batches and comparisons: a batch expands into scenarios × teams × seeds, runs to the
//! end, and its comparison numbers (and `/api/comparisons`, and the CSV) agree with the
//! stored results recomputed here; batch validation names the field; custom scenarios are
//! stored, listed, used and protected against name clashes; `/metrics` counts the runs.
use crate::support::spawn_app;
use sar_server::domain::stats::{ratio_of_means, summarize};
use serde_json::{Value, json};

fn close(a: &Value, b: Option<f64>) {
    match (a.as_f64(), b) {
        (Some(x), Some(y)) => assert!((x - y).abs() <= 1e-9 * y.abs().max(1.0), "{x} vs {y}"),
        (None, None) => assert!(a.is_null(), "{a}"),
        other => panic!("mismatch {other:?}"),
    }
}

#[tokio::test]
async fn a_batch_runs_and_its_comparison_matches_the_stored_results() {
    let app = spawn_app().await;
    let resp = app
        .client
        .post(app.url("/api/batches"))
        .json(&json!({"scenario": "scenario-1", "count": 3, "seed_start": 10, "time_limit_s": 2.0}))
        .send()
        .await
        .unwrap();
    assert_eq!(resp.status(), 202);
    let location = resp.headers()["location"].to_str().unwrap().to_string();
    let accepted: Value = resp.json().await.unwrap();
    let id = accepted["id"].as_str().unwrap().to_string();
    assert_eq!(location, format!("/api/batches/{id}"));
    assert_eq!(accepted["mission_count"], 6);
    assert_eq!(accepted["request"]["seeds"], json!([10, 11, 12]));
    assert_eq!(accepted["request"]["teams"], json!(["uav_ugv", "slam_ugv"]));
    let missions = accepted["missions"].as_array().unwrap();
    assert_eq!(missions.len(), 6);
    assert!(missions.iter().all(|m| m["status"] == "queued"));

    let batch = app.wait_batch(&id).await;
    assert_eq!(batch["counts"]["finished"], 6);
    assert_eq!(batch["progress"], 1.0);

    // Recompute from the stored missions of the batch.
    let (_, list) = app
        .get_json(&format!("/api/missions?batch={id}&limit=100"))
        .await;
    let list = list["missions"].as_array().unwrap().clone();
    assert_eq!(list.len(), 6);
    assert!(list.iter().all(|m| m["batch_id"] == id.as_str()));
    let times = |team: &str| -> Vec<f64> {
        list.iter()
            .filter(|m| m["team"] == team && m["result"]["outcome"] == "success")
            .filter_map(|m| m["result"]["mission_time_s"].as_f64())
            .collect()
    };
    let groups = batch["comparison"].as_array().unwrap();
    assert_eq!(groups.len(), 1);
    let g = &groups[0];
    assert_eq!(g["scenario"], "scenario-1");
    assert_eq!(g["detector"], "frame");
    for team in ["uav_ugv", "slam_ugv"] {
        let t = &g["teams"][team];
        let ours = summarize(&times(team));
        assert_eq!(t["n"], 3);
        let successes = list
            .iter()
            .filter(|m| m["team"] == team && m["result"]["outcome"] == "success")
            .count();
        assert_eq!(t["succeeded"], successes);
        close(&t["success_rate"], Some(successes as f64 / 3.0));
        close(&t["mean_s"], ours.mean);
        close(&t["median_s"], ours.median);
        close(&t["std_s"], ours.std);
        match ours.ci95 {
            Some([lo, hi]) => {
                close(&t["ci95"][0], Some(lo));
                close(&t["ci95"][1], Some(hi));
            }
            None => assert!(t["ci95"].is_null()),
        }
    }
    match ratio_of_means(&times("uav_ugv"), &times("slam_ugv")) {
        Some(r) => close(&g["uav_slam_ratio"]["ratio"], Some(r.ratio)),
        None => assert!(g["uav_slam_ratio"].is_null()),
    }

    // The same figures from /api/comparisons filtered by batch, and in the CSV.
    let (status, cmp) = app.get_json(&format!("/api/comparisons?batch={id}")).await;
    assert_eq!(status, 200);
    assert_eq!(cmp["groups"][0], *g);
    let csv = app
        .get_text(&format!("/api/comparisons.csv?batch={id}"))
        .await;
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 3, "{csv}");
    assert!(lines[0].starts_with("scenario,detector,team,n,succeeded"));
    assert!(lines[1].starts_with("scenario-1,frame,uav_ugv,3,"));
    assert!(lines[2].starts_with("scenario-1,frame,slam_ugv,3,"));

    let (_, cmp) = app.get_json("/api/comparisons?scenario=scenario-2").await;
    assert_eq!(cmp["groups"], json!([]));

    let metrics = app.get_text("/metrics").await;
    assert!(metrics.contains("sar_queue_depth 0"), "{metrics}");
    assert!(
        metrics.contains("sar_mission_wall_seconds_count 6"),
        "{metrics}"
    );
    assert!(
        metrics.contains("sar_missions_accepted_total 6"),
        "{metrics}"
    );
}

#[tokio::test]
async fn batch_requests_are_validated_field_by_field() {
    let app = spawn_app().await;
    for (body, field) in [
        (json!({"count": 2}), "scenarios"),
        (json!({"scenario": "scenario-1"}), "count"),
        (json!({"scenario": "scenario-1", "count": 0}), "count"),
        (json!({"scenario": "scenario-1", "count": 1000000}), "count"),
        (json!({"scenario": "nowhere", "count": 2}), "scenario"),
        (
            json!({"scenarios": ["scenario-1", "nowhere"], "count": 2}),
            "scenarios[1]",
        ),
        (json!({"scenarios": [], "count": 2}), "scenarios"),
        (
            json!({"scenario": "scenario-1", "teams": [], "count": 2}),
            "teams",
        ),
        (
            json!({"scenario": "scenario-1", "teams": ["uav_ugv", "uav_ugv"], "count": 2}),
            "teams[1]",
        ),
        (
            json!({"scenario": "scenario-1", "teams": ["walkers"], "count": 2}),
            "teams[0]",
        ),
        (
            json!({"scenario": "scenario-1", "seeds": [1, 1]}),
            "seeds[1]",
        ),
        (
            json!({"scenario": "scenario-1", "seeds": [1], "count": 1}),
            "count",
        ),
        (
            json!({"scenario": "scenario-1", "count": 2, "pace": 1}),
            "pace",
        ),
        (
            json!({"scenario": "scenario-1", "count": 2, "seed_start": 18446744073709551615u64}),
            "seed_start",
        ),
    ] {
        let (status, answer) = app.post_json("/api/batches", &body).await;
        assert_eq!(status, 422, "{body} → {answer}");
        assert_eq!(answer["error"]["field"], field, "{body} → {answer}");
    }
    let (status, _) = app
        .get_json("/api/batches/0190b8a0-0000-7000-8000-000000000000")
        .await;
    assert_eq!(status, 404);
}

#[tokio::test]
async fn a_thousand_mission_batch_is_accepted_at_once() {
    let app = spawn_app_with_no_workers().await;
    let (status, b) = app
        .post_json(
            "/api/batches",
            &json!({"scenarios": ["scenario-1", "scenario-2"], "count": 250}),
        )
        .await;
    assert_eq!(status, 202, "{b}");
    assert_eq!(b["mission_count"], 1000);
    let (_, batch) = app
        .get_json(&format!("/api/batches/{}", b["id"].as_str().unwrap()))
        .await;
    assert_eq!(batch["counts"]["queued"], 1000);
    assert_eq!(batch["done"], false);
}

async fn spawn_app_with_no_workers() -> crate::support::TestApp {
    crate::support::spawn_app_with(|c| c.workers = 0).await
}

#[tokio::test]
async fn custom_scenarios_are_stored_listed_and_used() {
    let app = spawn_app().await;
    let (_, mut spec) = app.get_json("/api/scenarios/scenario-1").await;
    spec["name"] = json!("my-arena");
    spec["description"] = json!("scenario-1 with its UGV starting further left");
    spec["ugv_start"]["position"][0] = json!(1.0);
    let resp = app
        .client
        .post(app.url("/api/scenarios"))
        .json(&spec)
        .send()
        .await
        .unwrap();
    assert_eq!(resp.status(), 201);
    assert_eq!(resp.headers()["location"], "/api/scenarios/my-arena");
    let (status, again) = app.post_json("/api/scenarios", &spec).await;
    assert_eq!(status, 409, "{again}");
    assert_eq!(again["error"]["code"], "name_taken");
    let mut builtin_clash = spec.clone();
    builtin_clash["name"] = json!("scenario-2");
    let (status, _) = app.post_json("/api/scenarios", &builtin_clash).await;
    assert_eq!(status, 409);

    let (_, list) = app.get_json("/api/scenarios").await;
    let names: Vec<&str> = list["scenarios"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["scenario-1", "scenario-2", "my-arena"]);
    let (status, got) = app.get_json("/api/scenarios/my-arena").await;
    assert_eq!(status, 200);
    assert_eq!(got, spec);
    let (status, _) = app.get_json("/api/scenarios/nope").await;
    assert_eq!(status, 404);

    let (status, m) = app
        .post_json(
            "/api/missions",
            &json!({"scenario": "my-arena", "team": "uav_ugv", "time_limit_s": 1.0}),
        )
        .await;
    assert_eq!(status, 202, "{m}");
    let done = app.wait_finished(m["id"].as_str().unwrap()).await;
    assert_eq!(done["result"]["scenario"], "my-arena");

    // Invalid scenarios are rejected naming the field.
    let mut bad = spec.clone();
    bad["name"] = json!("bad-one");
    bad["arena"]["size"][0] = json!(-4.0);
    let (status, e) = app.post_json("/api/scenarios", &bad).await;
    assert_eq!(status, 422);
    assert_eq!(e["error"]["field"], "arena.size");
    let mut unknown = spec.clone();
    unknown["name"] = json!("unknown-field");
    unknown["obstacles"][0]["scael"] = json!(3);
    let (status, e) = app.post_json("/api/scenarios", &unknown).await;
    assert_eq!(status, 422);
    assert_eq!(e["error"]["field"], "obstacles[0].scael");
}

/// The service counts a run that stopped without rescuing everyone as not done by its time
/// limit: the batch of the lifelines fixture's `sar compare` (same scenario, seeds and
/// options) answers the fixture's RMSTs, curves, ratio and A₁₂ to 1e-9, in the batch
/// view and in `/api/comparisons`.
#[tokio::test]
async fn a_batch_with_incomplete_runs_agrees_with_lifelines() {
    let (group, args) = crate::support::censoring::real_group();
    let flag = |name: &str| -> String {
        let i = args.iter().position(|a| a == name).expect(name);
        args[i + 1].clone()
    };
    let (start, end) = flag("--seeds")
        .split_once("..")
        .map(|(a, b)| (a.parse::<u64>().unwrap(), b.parse::<u64>().unwrap()))
        .unwrap();
    assert!(args.iter().any(|a| a == "--noise"));
    assert_eq!(flag("--field-noise"), "none");
    let app = spawn_app().await;
    let resp = app
        .client
        .post(app.url("/api/batches"))
        .json(&json!({
            "scenario": flag("--scenario"),
            "seeds": (start..end).collect::<Vec<_>>(),
            "noise": true,
            "field_noise": {"tracks": false, "gusts": false, "camera": false},
            "time_limit_s": flag("--time-limit").parse::<f64>().unwrap(),
            "ugv_planner": flag("--ugv-planner"),
            "spotting": flag("--spotting"),
            "visit_order": flag("--visit-order"),
        }))
        .send()
        .await
        .unwrap();
    assert_eq!(resp.status(), 202);
    let id = resp.json::<Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_string();
    let batch = app.wait_batch(&id).await;
    let groups = batch["comparison"].as_array().unwrap();
    assert_eq!(groups.len(), 1, "{groups:?}");
    let (_, cmp) = app.get_json(&format!("/api/comparisons?batch={id}")).await;
    assert_eq!(cmp["groups"][0], groups[0]);
    let g = &groups[0];
    let want = &group["expected"];
    for (team, side) in [("uav_ugv", "drone"), ("slam_ugv", "ground")] {
        let t = &g["teams"][team];
        assert_eq!(t["n"], want[side]["n"]);
        assert_eq!(t["succeeded"], want[side]["successes"]);
        crate::support::censoring::assert_team(
            &t["rmst_s"],
            &t["runs_curve"],
            &t["victims_curve"],
            &want[side],
            &format!("service, {team}"),
        );
    }
    crate::support::censoring::assert_between(
        &g["uav_slam_rmst"]["ratio"],
        &g["uav_sooner_a12"]["a12"],
        want,
        "service",
    );

    // Both teams ran every seed on the one layout: 20 pairs, counted here from the
    // fixture's runs (a run that rescued everyone beats one that did not, else sooner).
    let p = &g["paired"];
    let seeds = (end - start) as usize;
    assert_eq!(
        (p["pairs"].as_u64(), p["layouts"].as_u64()),
        (Some(seeds as u64), Some(1))
    );
    let run_of = |side: &str, seed: u64| -> (bool, f64) {
        let r = group[side]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["seed"] == seed)
            .unwrap();
        (
            r["outcome"] == "success",
            r["mission_time_s"].as_f64().unwrap_or(f64::INFINITY),
        )
    };
    let drone_first = (start..end)
        .filter(|&s| {
            let ((de, dt), (ge, gt)) = (run_of("drone", s), run_of("ground", s));
            de && (!ge || dt < gt)
        })
        .count();
    assert_eq!(p["drone_first"], drone_first);
    assert_eq!(p["tau_s"], 300.0);
    // With every censoring at the limit, the paired mean restricted times are the RMSTs.
    close(&p["drone_mean_s"], want["drone"]["rmst"].as_f64());
    close(&p["ground_mean_s"], want["ground"]["rmst"].as_f64());
    assert!(p["ratio_ci95"].is_null(), "one layout: nothing to resample");
    let codes: Vec<&str> = g["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["code"].as_str().unwrap())
        .collect();
    assert!(!codes.contains(&"censored_at_limit"), "{codes:?}");
    let verdict = g["verdict"].as_str().unwrap();
    assert!(
        verdict.starts_with(&format!(
            "On scenario-1 over {seeds} paired seeds the drone team (uav_ugv) rescued everyone first in {drone_first} ("
        )),
        "{verdict}"
    );
    assert!(verdict.contains("One layout only"), "{verdict}");
}

/// A batch with `layouts` runs every team on every layout with the same seeds: its missions
/// are layouts × teams × seeds, each layout stored with its missions and answered by
/// `…/layouts/{i}` (the content its results record), and its comparison pools the layouts
/// in one group with a paired section over them; bad layout fields are refused by name.
#[tokio::test]
async fn a_batch_on_layouts_runs_every_team_on_each() {
    let app = spawn_app().await;
    let body = json!({
        "scenario": "scenario-1",
        "count": 2,
        "time_limit_s": 40.0,
        "layouts": {"count": 3, "rocks": [4, 8], "seed": 7},
    });
    let (status, accepted) = app.post_json("/api/batches", &body).await;
    assert_eq!(status, 202, "{accepted}");
    assert_eq!(accepted["mission_count"], 3 * 2 * 2);
    let id = accepted["id"].as_str().unwrap().to_string();
    assert_eq!(
        accepted["request"]["layouts"],
        json!({"count": 3, "rocks": [4, 8], "victims": null, "seed": 7})
    );
    let batch = app.wait_batch(&id).await;
    assert_eq!(batch["counts"]["finished"], 12);

    // Each layout: its missions ran in the content that /layouts/{i} answers.
    let (_, list) = app
        .get_json(&format!("/api/missions?batch={id}&limit=100"))
        .await;
    let missions = list["missions"].as_array().unwrap();
    let mut hashes = std::collections::BTreeSet::new();
    for i in 0..3 {
        let (status, layout) = app
            .get_json(&format!("/api/batches/{id}/layouts/{i}"))
            .await;
        assert_eq!(status, 200, "{layout}");
        assert_eq!(layout["base"], "scenario-1");
        let name = layout["scenario"]["name"].as_str().unwrap().to_owned();
        assert!(
            name.starts_with("scenario-1.L") && name.ends_with(&format!(".{i}")),
            "{name}"
        );
        let runs: Vec<&Value> = missions.iter().filter(|m| m["scenario"] == name).collect();
        assert_eq!(runs.len(), 4, "two teams × two seeds on layout {i}");
        for m in &runs {
            assert_eq!(m["result"]["scenario_hash"], layout["scenario_hash"]);
        }
        let rocks = layout["scenario"]["obstacles"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|o| o["kind"] == "rock")
            .count();
        assert!((4..=8).contains(&rocks), "{rocks}");
        hashes.insert(layout["scenario_hash"].as_str().unwrap().to_owned());
    }
    assert_eq!(hashes.len(), 3, "three different layouts");
    let (status, _) = app.get_json(&format!("/api/batches/{id}/layouts/3")).await;
    assert_eq!(status, 404);

    // One group over the three layouts, paired over them.
    let groups = batch["comparison"].as_array().unwrap();
    assert_eq!(groups.len(), 1, "{groups:?}");
    let g = &groups[0];
    assert_eq!(
        (g["scenario"].as_str(), g["layouts"].as_u64()),
        (Some("scenario-1"), Some(3))
    );
    assert!(g["scenario_hash"].as_str().unwrap().starts_with('L'));
    assert_eq!(g["teams"]["uav_ugv"]["n"], 6);
    assert_eq!(
        (
            g["paired"]["pairs"].as_u64(),
            g["paired"]["layouts"].as_u64()
        ),
        (Some(6), Some(3))
    );
    assert!(g["verdict"].is_string());
    let (_, cmp) = app.get_json(&format!("/api/comparisons?batch={id}")).await;
    assert_eq!(cmp["groups"][0], *g);
    // The CSV carries the paired section, the warnings and the verdict.
    let csv = app
        .get_text(&format!("/api/comparisons.csv?batch={id}"))
        .await;
    let mut rows = csv::Reader::from_reader(csv.as_bytes());
    let header: Vec<String> = rows.headers().unwrap().iter().map(str::to_owned).collect();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let records: Vec<csv::StringRecord> = rows.records().map(Result::unwrap).collect();
    assert_eq!(records.len(), 2);
    for r in &records {
        assert_eq!(
            (
                &r[col("layouts")],
                &r[col("pairs")],
                &r[col("pair_layouts")]
            ),
            ("3", "6", "3")
        );
        assert_eq!(
            &r[col("drone_first")],
            g["paired"]["drone_first"].to_string()
        );
        assert_eq!(&r[col("verdict")], g["verdict"].as_str().unwrap());
    }

    // A plain batch has no layouts to answer.
    let (_, plain) = app
        .post_json(
            "/api/batches",
            &json!({"scenario": "scenario-1", "count": 1, "time_limit_s": 1.0}),
        )
        .await;
    let (status, _) = app
        .get_json(&format!(
            "/api/batches/{}/layouts/0",
            plain["id"].as_str().unwrap()
        ))
        .await;
    assert_eq!(status, 404);

    // Bad layout fields, by name.
    for (layouts, field) in [
        (json!({"count": 0}), "layouts.count"),
        (json!({"count": 2, "rocks": [9, 3]}), "layouts.rocks"),
        (json!({"count": 2, "victims": [0, 2]}), "layouts.victims"),
        (json!({"count": 2, "colour": 1}), "layouts"),
    ] {
        let (status, err) = app
            .post_json(
                "/api/batches",
                &json!({"scenario": "scenario-1", "count": 1, "layouts": layouts}),
            )
            .await;
        assert_eq!(status, 422, "{layouts}: {err}");
        assert!(
            err["error"]["field"].as_str().unwrap().starts_with(field),
            "{layouts}: {err}"
        );
    }
}
