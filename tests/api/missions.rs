//! The mission API end to end on the real app with a temporary SQLite file: submit → poll →
//! result for both teams, list filters and cursor pagination, cancel, restart resuming
//! queued missions, and invalid requests answered with the documented 4xx naming the field.
use std::collections::HashSet;

use crate::support::{spawn_app, spawn_app_in, spawn_app_with};
use serde_json::{Value, json};

fn mission(team: &str, seed: u64) -> Value {
    json!({"scenario": "scenario-1", "team": team, "seed": seed, "time_limit_s": 2.0})
}

#[tokio::test]
async fn submit_poll_result_for_both_teams() {
    let app = spawn_app().await;
    for team in ["uav_ugv", "slam_ugv"] {
        let resp = app
            .client
            .post(app.url("/api/missions"))
            .json(&mission(team, 7))
            .send()
            .await
            .unwrap();
        assert_eq!(resp.status(), 202);
        let location = resp.headers()["location"].to_str().unwrap().to_string();
        let body: Value = resp.json().await.unwrap();
        assert_eq!(body["status"], "queued");
        assert_eq!(body["team"], team);
        assert_eq!(body["seed"], 7);
        assert_eq!(body["request"]["time_limit_s"], 2.0);
        assert_eq!(body["request"]["detector"], "frame");
        assert!(body["result"].is_null());
        let id = body["id"].as_str().unwrap();
        assert_eq!(location, format!("/api/missions/{id}"));

        let done = app.wait_finished(id).await;
        assert_eq!(done["status"], "finished", "{done}");
        let r = &done["result"];
        assert_eq!(r["team"], team);
        assert_eq!(r["seed"], 7);
        assert_eq!(r["scenario"], "scenario-1");
        assert!(r["sim_time_s"].as_f64().unwrap() <= 2.0 + 0.008 + 1e-9);
        assert_eq!(r["options"]["time_limit_s"], 2.0);
        assert!(r["wall_time_s"].as_f64().unwrap() > 0.0);
        assert_eq!(done["progress"]["fraction"], 1.0);
        assert!(done["finished_at"].is_string() && done["started_at"].is_string());
        assert_eq!(done["attempts"], 1);

        // The replay of a finished mission: frames in time order at the requested rate.
        let replay: Value = app
            .client
            .get(app.url(&format!("/api/missions/{id}/frames")))
            .send()
            .await
            .unwrap()
            .json()
            .await
            .unwrap();
        assert_eq!(replay["mission_id"], id);
        let ts: Vec<f64> = replay["frames"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| f["t"].as_f64().unwrap())
            .collect();
        assert!(!ts.is_empty());
        assert!(ts.windows(2).all(|w| w[0] < w[1]), "frames out of order");
        // A part of it: a window of simulated time, one frame in every two.
        let (status, part) = app
            .get_json(&format!(
                "/api/missions/{id}/frames?from_s=0.5&to_s=1.5&every=2"
            ))
            .await;
        assert_eq!(status, 200, "{part}");
        let kept: Vec<f64> = ts
            .iter()
            .copied()
            .filter(|t| (0.5..=1.5).contains(t))
            .step_by(2)
            .collect();
        let got: Vec<f64> = part["frames"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| f["t"].as_f64().unwrap())
            .collect();
        assert!(kept.len() >= 2, "{kept:?}");
        assert_eq!(got, kept);
        assert_eq!(
            part["frame_rate_hz"].as_f64().unwrap(),
            replay["frame_rate_hz"].as_f64().unwrap() / 2.0
        );
        assert!(part["events"].as_array().unwrap().iter().all(|e| {
            let t = e["t"].as_f64().unwrap();
            (0.5..=1.5).contains(&t)
        }));
        let (_, empty) = app
            .get_json(&format!("/api/missions/{id}/frames?from_s=1.5&to_s=0.5"))
            .await;
        assert_eq!(empty["frames"].as_array().unwrap().len(), 0);
        for (query, field) in [
            ("every=0", "every"),
            ("every=x", "every"),
            ("from_s=-1", "from_s"),
            ("to_s=NaN", "to_s"),
            ("step=2", "step"),
        ] {
            let (status, err) = app
                .get_json(&format!("/api/missions/{id}/frames?{query}"))
                .await;
            assert_eq!(status, 400, "{query}: {err}");
            assert_eq!(err["error"]["field"], field, "{query}: {err}");
        }
        // Its events alone: the replay's events, nothing else.
        let (status, events) = app.get_json(&format!("/api/missions/{id}/events")).await;
        assert_eq!(status, 200, "{events}");
        assert_eq!(events["mission_id"], id);
        assert_eq!(events["events"], replay["events"]);
        assert!(
            !events["events"].as_array().unwrap().is_empty(),
            "a mission records its phase changes"
        );
    }
}

#[tokio::test]
async fn a_random_seed_is_chosen_and_stored() {
    let app = spawn_app().await;
    let (status, body) = app
        .post_json(
            "/api/missions",
            &json!({"scenario": "scenario-2", "team": "slam_ugv", "time_limit_s": 1.0}),
        )
        .await;
    assert_eq!(status, 202, "{body}");
    let seed = body["seed"].as_u64().expect("seed filled in");
    let done = app.wait_finished(body["id"].as_str().unwrap()).await;
    assert_eq!(done["result"]["seed"].as_u64(), Some(seed));
}

#[tokio::test]
async fn list_filters_and_cursor_pagination() {
    // No workers: everything stays queued, so the listing is stable.
    let app = spawn_app_with(|c| c.workers = 0).await;
    let mut ids = Vec::new();
    for i in 0..7u64 {
        let team = if i % 2 == 0 { "uav_ugv" } else { "slam_ugv" };
        let (status, body) = app.post_json("/api/missions", &mission(team, i)).await;
        assert_eq!(status, 202);
        ids.push(body["id"].as_str().unwrap().to_string());
    }
    // Pages of 3, newest first, no overlap, all seen.
    let mut seen = Vec::new();
    let mut next: Option<String> = None;
    for _ in 0..10 {
        let path = match &next {
            Some(c) => format!("/api/missions?limit=3&next={c}"),
            None => "/api/missions?limit=3".to_string(),
        };
        let (status, page) = app.get_json(&path).await;
        assert_eq!(status, 200, "{page}");
        let items = page["missions"].as_array().unwrap();
        assert!(items.len() <= 3);
        seen.extend(items.iter().map(|m| m["id"].as_str().unwrap().to_string()));
        match page["next"].as_str() {
            Some(c) => next = Some(c.to_string()),
            None => break,
        }
    }
    let mut expected = ids.clone();
    expected.reverse();
    assert_eq!(seen, expected);

    let (_, slam) = app.get_json("/api/missions?team=slam_ugv&limit=100").await;
    let slam = slam["missions"].as_array().unwrap();
    assert_eq!(slam.len(), 3);
    assert!(slam.iter().all(|m| m["team"] == "slam_ugv"));
    let (_, none) = app.get_json("/api/missions?status=finished").await;
    assert_eq!(none["missions"].as_array().unwrap().len(), 0);
    // the former name of `finished` is still accepted as a filter value
    let (code, old) = app.get_json("/api/missions?status=succeeded").await;
    assert_eq!(code, 200, "{old}");
    assert_eq!(old["missions"].as_array().unwrap().len(), 0);
    let (_, queued) = app
        .get_json("/api/missions?status=queued&scenario=scenario-1&detector=frame")
        .await;
    assert_eq!(queued["missions"].as_array().unwrap().len(), 7);

    for (path, field) in [
        ("/api/missions?limit=0", "limit"),
        ("/api/missions?limit=abc", "limit"),
        ("/api/missions?team=robots", "team"),
        ("/api/missions?status=done", "status"),
        ("/api/missions?batch=nope", "batch"),
        ("/api/missions?next=garbage", "next"),
        ("/api/missions?colour=red", "colour"),
    ] {
        let (status, body) = app.get_json(path).await;
        assert_eq!(status, 400, "{path}: {body}");
        assert_eq!(body["error"]["field"], field, "{path}");
    }

    // CSV: header + one line per mission.
    let csv = app
        .client
        .get(app.url("/api/missions.csv"))
        .send()
        .await
        .unwrap();
    assert!(
        csv.headers()["content-type"]
            .to_str()
            .unwrap()
            .starts_with("text/csv")
    );
    let text = csv.text().await.unwrap();
    assert_eq!(text.lines().count(), 1 + 7);
    assert!(text.starts_with("id,batch_id,status,scenario,team"));
}

#[tokio::test]
async fn cancel_queued_and_running_missions() {
    let app = spawn_app_with(|c| c.workers = 1).await;
    // A slow, paced mission occupies the only worker; the second stays queued.
    let (_, running) = app
        .post_json(
            "/api/missions",
            &json!({"scenario": "scenario-1", "team": "uav_ugv", "seed": 1, "time_limit_s": 600.0, "pace": 1.0}),
        )
        .await;
    let (_, queued) = app
        .post_json("/api/missions", &mission("slam_ugv", 2))
        .await;
    let running_id = running["id"].as_str().unwrap();
    let queued_id = queued["id"].as_str().unwrap();
    // Wait (bounded) until the first one runs.
    for _ in 0..400 {
        let (_, m) = app.get_json(&format!("/api/missions/{running_id}")).await;
        if m["status"] == "running" {
            break;
        }
        tokio::time::sleep(std::time::Duration::from_millis(25)).await;
    }

    // Progress is reported while it runs (simulated seconds and fraction of the limit).
    let mut progressed = false;
    for _ in 0..400 {
        let (_, m) = app.get_json(&format!("/api/missions/{running_id}")).await;
        let p = &m["progress"];
        if m["status"] == "running" && p["sim_time_s"].as_f64().unwrap() > 0.0 {
            let f = p["fraction"].as_f64().unwrap();
            assert!(f > 0.0 && f < 1.0, "{p}");
            assert!((f - p["sim_time_s"].as_f64().unwrap() / 600.0).abs() < 1e-9);
            progressed = true;
            break;
        }
        tokio::time::sleep(std::time::Duration::from_millis(25)).await;
    }
    assert!(progressed, "no progress reported while running");

    let (status, body) = app
        .post_json(&format!("/api/missions/{queued_id}/cancel"), &json!({}))
        .await;
    assert_eq!(status, 200, "{body}");
    assert_eq!(body["status"], "cancelled");
    assert!(body["result"].is_null());
    // A mission cancelled before it ran recorded no events: an empty list, not 404.
    let (status, events) = app
        .get_json(&format!("/api/missions/{queued_id}/events"))
        .await;
    assert_eq!(status, 200, "{events}");
    assert_eq!(events["events"], json!([]));

    let (status, body) = app
        .post_json(&format!("/api/missions/{running_id}/cancel"), &json!({}))
        .await;
    assert!(status == 200 || status == 202, "{status} {body}");
    let done = app.wait_finished(running_id).await;
    assert_eq!(done["status"], "cancelled");
    assert_eq!(done["result"]["outcome"], "cancelled");
    assert!(done["result"]["sim_time_s"].as_f64().unwrap() < 600.0);

    // Finished missions cannot be cancelled again; unknown ones are 404.
    let (status, body) = app
        .post_json(&format!("/api/missions/{running_id}/cancel"), &json!({}))
        .await;
    assert_eq!(status, 409, "{body}");
    assert_eq!(body["error"]["code"], "already_finished");
    let (status, _) = app
        .post_json(
            "/api/missions/0190b8a0-0000-7000-8000-000000000000/cancel",
            &json!({}),
        )
        .await;
    assert_eq!(status, 404);
}

#[tokio::test]
async fn restart_resumes_queued_missions() {
    let app = spawn_app_with(|c| c.workers = 0).await;
    let mut ids = HashSet::new();
    for seed in 0..4 {
        let (status, body) = app
            .post_json("/api/missions", &mission("uav_ugv", seed))
            .await;
        assert_eq!(status, 202);
        ids.insert(body["id"].as_str().unwrap().to_string());
    }
    let dir = app.stop().await;

    let app = spawn_app_in(dir, |c| c.workers = 2).await;
    for id in &ids {
        let done = app.wait_finished(id).await;
        assert_eq!(done["status"], "finished", "{done}");
        assert_eq!(done["attempts"], 1);
    }
    let (_, all) = app.get_json("/api/missions?limit=100").await;
    assert_eq!(all["missions"].as_array().unwrap().len(), 4);
}

#[tokio::test]
async fn invalid_bodies_get_the_documented_4xx_naming_the_field() {
    let app = spawn_app_with(|c| c.workers = 0).await;
    let mut cases: Vec<(Value, u16, &str)> = vec![
        (json!({"team": "uav_ugv"}), 422, "scenario"),
        (json!({"scenario": "scenario-1"}), 422, "team"),
        (
            json!({"scenario": "scenario-1", "team": "robots"}),
            422,
            "team",
        ),
        (
            json!({"scenario": "nowhere", "team": "uav_ugv"}),
            422,
            "scenario",
        ),
        (
            json!({"scenario": "scenario-1", "team": "uav_ugv", "detector": "eyes"}),
            422,
            "detector",
        ),
        (
            json!({"scenario": "scenario-1", "team": "uav_ugv", "seed": -3}),
            422,
            "seed",
        ),
        (
            json!({"scenario": "scenario-1", "team": "uav_ugv", "seed": "x"}),
            422,
            "seed",
        ),
        (
            json!({"scenario": "scenario-1", "team": "uav_ugv", "time_limit_s": -1}),
            422,
            "time_limit_s",
        ),
        (
            json!({"scenario": "scenario-1", "team": "uav_ugv", "time_limit_s": 1e9}),
            422,
            "time_limit_s",
        ),
        (
            json!({"scenario": "scenario-1", "team": "uav_ugv", "pace": 0}),
            422,
            "pace",
        ),
        (
            json!({"scenario": "scenario-1", "team": "uav_ugv", "colour": "red"}),
            422,
            "colour",
        ),
        (
            json!({"scenario": "scenario-1", "team": "uav_ugv", "radio": {"loss": 2}}),
            422,
            "radio.loss",
        ),
        (
            json!({"scenario": "scenario-1", "team": "uav_ugv", "radio": {"lag": 2}}),
            422,
            "radio.lag",
        ),
        (
            json!({"scenario": "scenario-1", "team": "uav_ugv", "sensor_noise": {"sonar": true}}),
            422,
            "sensor_noise.sonar",
        ),
        (
            json!({"scenario": "scenario-1", "team": "uav_ugv", "sensor_noise": {"gps": 1}}),
            422,
            "sensor_noise.gps",
        ),
        (
            json!({"scenario": "scenario-1", "team": "uav_ugv", "field_noise": {"camera": "on"}}),
            422,
            "field_noise.camera",
        ),
        (
            json!({"scenario_spec": {"name": "x"}, "team": "uav_ugv"}),
            422,
            "scenario_spec.arena",
        ),
        (json!([1, 2, 3]), 422, "body"),
    ];
    let (_, spec) = app.get_json("/api/scenarios/scenario-1").await;
    cases.push((
        json!({"scenario": "scenario-1", "scenario_spec": spec, "team": "uav_ugv"}),
        422,
        "scenario_spec",
    ));
    let mut renamed = spec.clone();
    renamed["name"] = json!("bad name!");
    cases.push((
        json!({"scenario_spec": renamed, "team": "uav_ugv"}),
        422,
        "scenario_spec.name",
    ));
    let mut clash = spec.clone();
    clash["description"] = json!("not the built-in any more");
    cases.push((
        json!({"scenario_spec": clash, "team": "uav_ugv"}),
        422,
        "scenario_spec.name",
    ));
    let mut outside = spec.clone();
    outside["name"] = json!("outside");
    outside["victims"][0]["position"][0] = json!(99.0);
    cases.push((
        json!({"scenario_spec": outside, "team": "uav_ugv"}),
        422,
        "scenario_spec.victims[0].position",
    ));
    for (body, status, field) in cases {
        let (got, answer) = app.post_json("/api/missions", &body).await;
        assert_eq!(got, status, "{body} → {answer}");
        assert_eq!(answer["error"]["field"], field, "{body} → {answer}");
        assert!(
            answer["error"]["message"]
                .as_str()
                .is_some_and(|m| !m.is_empty())
        );
    }
    // Malformed JSON: 400; wrong content type: 415; too large: 413.
    let resp = app
        .client
        .post(app.url("/api/missions"))
        .header("content-type", "application/json")
        .body("{\"team\": ")
        .send()
        .await
        .unwrap();
    assert_eq!(resp.status(), 400);
    let v: Value = resp.json().await.unwrap();
    assert_eq!(v["error"]["code"], "invalid_json");
    let resp = app
        .client
        .post(app.url("/api/missions"))
        .body("team=uav_ugv")
        .send()
        .await
        .unwrap();
    assert_eq!(resp.status(), 415);
    let huge = format!(
        "{{\"scenario\": \"{}\", \"team\": \"uav_ugv\"}}",
        "x".repeat(2 << 20)
    );
    let resp = app
        .client
        .post(app.url("/api/missions"))
        .header("content-type", "application/json")
        .body(huge)
        .send()
        .await
        .unwrap();
    assert_eq!(resp.status(), 413);
    let v: Value = resp.json().await.unwrap();
    assert_eq!(v["error"]["code"], "payload_too_large");
    // Bad ids, unknown routes and wrong methods keep the one error shape.
    for (path, status) in [
        ("/api/missions/not-a-uuid", 400),
        ("/api/missions/0190b8a0-0000-7000-8000-000000000000", 404),
        ("/api/nothing-here", 404),
    ] {
        let (got, body) = app.get_json(path).await;
        assert_eq!(got, status, "{path}");
        assert!(body["error"]["code"].is_string(), "{path}: {body}");
    }
    let resp = app
        .client
        .delete(app.url("/api/missions"))
        .send()
        .await
        .unwrap();
    assert_eq!(resp.status(), 405);
    let v: Value = resp.json().await.unwrap();
    assert_eq!(v["error"]["code"], "method_not_allowed");
}

#[tokio::test]
async fn full_queue_answers_429_with_retry_after() {
    let app = spawn_app_with(|c| {
        c.workers = 0;
        c.queue_capacity = 2;
    })
    .await;
    for seed in 0..2 {
        let (status, _) = app
            .post_json("/api/missions", &mission("uav_ugv", seed))
            .await;
        assert_eq!(status, 202);
    }
    let resp = app
        .client
        .post(app.url("/api/missions"))
        .json(&mission("uav_ugv", 9))
        .send()
        .await
        .unwrap();
    assert_eq!(resp.status(), 429);
    assert!(
        resp.headers()["retry-after"]
            .to_str()
            .unwrap()
            .parse::<u64>()
            .unwrap()
            > 0
    );
    let v: Value = resp.json().await.unwrap();
    assert_eq!(v["error"]["code"], "queue_full");
    // Reads still work.
    let (status, list) = app.get_json("/api/missions").await;
    assert_eq!(status, 200);
    assert_eq!(list["missions"].as_array().unwrap().len(), 2);
}
