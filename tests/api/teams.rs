//! Teams of several robots through the API (issue #17): a composition given as an object
//! or a name runs, is recorded by name with per-robot figures, and its frames carry every
//! robot; bad compositions get 422 naming the part; a batch over compositions compares
//! each drone composition with each SLAM one in its own group; a sweep's `ugvs` axis sets
//! every team's ground robots.
use crate::support::spawn_app;
use serde_json::{Value, json};

#[tokio::test]
async fn a_composition_runs_and_records_every_robot() {
    let app = spawn_app().await;
    let body = json!({
        "scenario": "scenario-1", "team": {"uavs": 2, "ugvs": 2}, "seed": 3,
        "time_limit_s": 20.0, "noise": true
    });
    let (s, m) = app.post_json("/api/missions", &body).await;
    assert_eq!(s, 202, "{m}");
    assert_eq!(m["team"], "2uav_2ugv");
    assert_eq!(m["request"]["team"], "2uav_2ugv");
    let id = m["id"].as_str().unwrap();
    let done = app.wait_finished(id).await;
    assert_eq!(done["status"], "finished", "{done}");
    let r = &done["result"];
    assert_eq!(r["team"], "2uav_2ugv");
    let robots: Vec<&str> = r["fleet"]["robots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["robot"].as_str().unwrap())
        .collect();
    assert_eq!(robots, ["uav", "uav1", "ugv", "ugv1"]);
    assert!(r["fleet"]["robot_seconds"].as_f64().unwrap() > 0.0);
    let (s, replay) = app.get_json(&format!("/api/missions/{id}/frames")).await;
    assert_eq!(s, 200);
    let last = replay["frames"].as_array().unwrap().last().unwrap().clone();
    assert_eq!(last["other_uavs"].as_array().map(Vec::len), Some(1));
    assert_eq!(last["other_ugvs"].as_array().map(Vec::len), Some(1));

    // The same team by name, and the study's teams unchanged (no other robots).
    let (s, m) = app
        .post_json(
            "/api/missions",
            &json!({"scenario": "scenario-2", "team": "slam_2ugv", "time_limit_s": 2.0}),
        )
        .await;
    assert_eq!((s, m["team"].as_str()), (202, Some("slam_2ugv")), "{m}");
    let (s, m) = app
        .post_json(
            "/api/missions",
            &json!({"scenario": "scenario-1", "team": "uav_ugv", "time_limit_s": 2.0}),
        )
        .await;
    assert_eq!(s, 202);
    let done = app.wait_finished(m["id"].as_str().unwrap()).await;
    let (_, replay) = app
        .get_json(&format!(
            "/api/missions/{}/frames",
            m["id"].as_str().unwrap()
        ))
        .await;
    let f = &replay["frames"][0];
    assert!(
        f.get("other_uavs").is_none() && f.get("other_ugvs").is_none(),
        "{f}"
    );
    assert_eq!(
        done["result"]["fleet"]["robots"].as_array().map(Vec::len),
        Some(2)
    );
}

#[tokio::test]
async fn bad_compositions_are_refused_naming_the_part() {
    let app = spawn_app().await;
    // One team under two spellings is one team listed twice (the contract says so).
    let body = json!({
        "scenario": "scenario-1",
        "teams": ["slam_4ugv", {"uavs": 0, "ugvs": 4}],
        "count": 1,
    });
    let (s, e) = app.post_json("/api/batches", &body).await;
    assert_eq!(s, 422, "{e}");
    assert_eq!(e["error"]["field"], "teams[1]", "{e}");
    for (team, field) in [
        (json!({"uavs": 7, "ugvs": 1}), "team.uavs"),
        (json!({"uavs": 1, "ugvs": 0}), "team.ugvs"),
        (
            json!({"uavs": 0, "ugvs": 2, "ugv_controller": "drone_guided"}),
            "team.ugv_controller",
        ),
        (
            json!({"uavs": 2, "ugvs": 1, "ugv_controller": "slam"}),
            "team.ugv_controller",
        ),
    ] {
        let body = json!({"scenario": "scenario-1", "team": team});
        let (s, e) = app.post_json("/api/missions", &body).await;
        assert_eq!(s, 422, "{team}: {e}");
        assert_eq!(e["error"]["field"], field, "{team}: {e}");
    }
    for team in [
        json!("5uav_1ugv"),
        json!({"uavs": 1}),
        json!({"uavs": 1, "ugvs": 1, "x": 1}),
    ] {
        let body = json!({"scenario": "scenario-1", "team": team});
        let (s, e) = app.post_json("/api/missions", &body).await;
        // Well-formed JSON with a wrong `team`: a wrong field, 422 (400 is for bad JSON).
        assert_eq!(s, 422, "{team}: {e}");
        assert!(
            e["error"]["field"]
                .as_str()
                .unwrap_or("")
                .starts_with("team"),
            "{team}: {e}"
        );
    }
    let body =
        json!({"scenario": "scenario-1", "teams": ["uav_ugv", {"uavs": 9, "ugvs": 1}], "count": 1});
    let (s, e) = app.post_json("/api/batches", &body).await;
    assert_eq!(
        (s, e["error"]["field"].as_str()),
        (422, Some("teams[1].uavs")),
        "{e}"
    );
}

fn group_teams(g: &Value) -> (String, String) {
    (
        g["protocol"]["uav_ugv"]["team"]
            .as_str()
            .unwrap_or("-")
            .to_string(),
        g["protocol"]["slam_ugv"]["team"]
            .as_str()
            .unwrap_or("-")
            .to_string(),
    )
}

#[tokio::test]
async fn a_batch_over_compositions_compares_each_drone_team_with_each_ground_team() {
    let app = spawn_app().await;
    let body = json!({
        "scenario": "scenario-1", "teams": ["uav_ugv", "2uav_1ugv", "slam_ugv", "slam_2ugv"],
        "count": 2, "time_limit_s": 15.0
    });
    let (s, b) = app.post_json("/api/batches", &body).await;
    assert_eq!(s, 202, "{b}");
    let done = app.wait_batch(b["id"].as_str().unwrap()).await;
    let mut pairs: Vec<(String, String)> = done["comparison"]
        .as_array()
        .unwrap()
        .iter()
        .map(group_teams)
        .collect();
    pairs.sort();
    let want: Vec<(String, String)> = [
        ("2uav_1ugv", "slam_2ugv"),
        ("2uav_1ugv", "slam_ugv"),
        ("uav_ugv", "slam_2ugv"),
        ("uav_ugv", "slam_ugv"),
    ]
    .iter()
    .map(|(a, b)| (a.to_string(), b.to_string()))
    .collect();
    assert_eq!(pairs, want, "{}", done["comparison"]);
    for g in done["comparison"].as_array().unwrap() {
        assert_eq!(g["teams"]["uav_ugv"]["n"], 2, "{g}");
        assert_eq!(g["teams"]["slam_ugv"]["n"], 2, "{g}");
    }
    // Every team side by side, each against the first listed, as recomputed here.
    let sizes = done["team_sizes"].as_array().unwrap();
    assert_eq!(sizes.len(), 1, "{sizes:?}");
    assert_eq!(sizes[0]["reference"], "uav_ugv");
    let rows = sizes[0]["teams"].as_array().unwrap();
    let names: Vec<&str> = rows.iter().map(|r| r["team"].as_str().unwrap()).collect();
    assert_eq!(names, ["uav_ugv", "2uav_1ugv", "slam_ugv", "slam_2ugv"]);
    assert!(rows[0]["rmst_vs_reference"].is_null());
    let (_, list) = app
        .get_json(&format!(
            "/api/missions?batch={}&limit=100",
            b["id"].as_str().unwrap()
        ))
        .await;
    let mut results = Vec::new();
    for m in list["missions"].as_array().unwrap() {
        let (_, full) = app
            .get_json(&format!("/api/missions/{}", m["id"].as_str().unwrap()))
            .await;
        results.push(
            serde_json::from_value::<sim_core::MissionResult>(full["result"].clone()).unwrap(),
        );
    }
    let rmst = |t: &str| {
        sar_server::domain::stats::team_stats(t.parse().unwrap(), &results)
            .full_rescue_rmst
            .unwrap()
    };
    for r in rows {
        assert_eq!(r["n"], 2, "{r}");
        let own = rmst(r["team"].as_str().unwrap());
        assert!(
            (r["rmst_s"].as_f64().unwrap() - own.value).abs() < 1e-9,
            "{r}"
        );
        if r["team"] != "uav_ugv" {
            let want = own.value / rmst("uav_ugv").value;
            let got = r["rmst_vs_reference"]["ratio"].as_f64().unwrap();
            assert!((got - want).abs() < 1e-9, "{r}: {got} vs {want}");
        }
    }
    // A batch of the study's two teams alone has none.
    let (_, b2) = app
        .post_json(
            "/api/batches",
            &json!({"scenario": "scenario-1", "count": 1, "time_limit_s": 2.0}),
        )
        .await;
    let done2 = app.wait_batch(b2["id"].as_str().unwrap()).await;
    assert_eq!(done2["team_sizes"], json!([]));
}

#[tokio::test]
async fn a_sweep_over_ugvs_sets_every_teams_ground_robots() {
    let app = spawn_app().await;
    let body = json!({
        "base": {"scenario": "scenario-1", "time_limit_s": 3.0},
        "axes": {"ugvs": [1, 2], "uavs": [1, 2]},
        "count": 1
    });
    let (s, sw) = app.post_json("/api/sweeps", &body).await;
    assert_eq!(s, 202, "{sw}");
    let id = sw["id"].as_str().unwrap();
    app.wait_sweep(id).await;
    let (_, list) = app
        .get_json(&format!("/api/missions?batch={id}&limit=100"))
        .await;
    let mut teams: Vec<String> = list["missions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["team"].as_str().unwrap().to_string())
        .collect();
    teams.sort();
    // uavs × ugvs points; the SLAM team follows ugvs only.
    assert_eq!(
        teams,
        [
            "1uav_2ugv",
            "2uav_1ugv",
            "2uav_2ugv",
            "slam_2ugv",
            "slam_2ugv",
            "slam_ugv",
            "slam_ugv",
            "uav_ugv"
        ]
    );
    // Two drone compositions in one sweep: each compared with the first (the reference);
    // but two teams an axis makes one are refused, naming the second.
    let two =
        json!({"base": {"scenario": "scenario-1"}, "teams": ["uav_ugv", "2uav_1ugv"], "count": 1});
    let (s, p) = app.post_json("/api/sweeps/preview", &two).await;
    assert_eq!((s, p["mission_count"].as_u64()), (200, Some(2)), "{p}");
    let bad = json!({"base": {"scenario": "scenario-1"}, "axes": {"uavs": [2]},
                     "teams": ["uav_ugv", "2uav_1ugv"], "count": 1});
    let (s, e) = app.post_json("/api/sweeps", &bad).await;
    assert_eq!(
        (s, e["error"]["field"].as_str()),
        (422, Some("teams[1]")),
        "{e}"
    );
    let bad = json!({"base": {"scenario": "scenario-1"}, "axes": {"uavs": [0, 1]}, "count": 1});
    let (s, e) = app.post_json("/api/sweeps", &bad).await;
    assert_eq!(
        (s, e["error"]["field"].as_str()),
        (422, Some("axes.uavs")),
        "{e}"
    );
}

#[tokio::test]
async fn a_scenario_may_list_further_start_poses() {
    let app = spawn_app().await;
    let mut spec =
        serde_json::to_value(sim_core::scenario::builtin("scenario-1").unwrap()).unwrap();
    spec["name"] = json!("s1-with-starts");
    spec["ugv_starts"] = json!([{"position": [3.0, 3.0], "yaw": 1.0}]);
    let body = json!({"scenario_spec": spec, "team": "1uav_3ugv", "time_limit_s": 1.0});
    let (s, m) = app.post_json("/api/missions", &body).await;
    assert_eq!(s, 202, "{m}");
    let id = m["id"].as_str().unwrap();
    let done = app.wait_finished(id).await;
    assert_eq!(done["status"], "finished", "{done}");
    let (_, replay) = app.get_json(&format!("/api/missions/{id}/frames")).await;
    let f = &replay["frames"][0];
    let p = &f["other_ugvs"][0]["position"];
    let (x, y) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
    assert!((x - 3.0).abs() < 0.01 && (y - 3.0).abs() < 0.01, "{f}");
    assert_eq!(f["other_ugvs"].as_array().map(Vec::len), Some(2));
    // A listed pose inside a rock is refused naming it.
    let mut bad = body.clone();
    bad["scenario_spec"]["name"] = json!("s1-bad-starts");
    bad["scenario_spec"]["ugv_starts"] = json!([{"position": [1.77, 3.29]}]);
    let (s, e) = app.post_json("/api/missions", &bad).await;
    assert_eq!(
        (s, e["error"]["field"].as_str()),
        (422, Some("scenario_spec.ugv_starts[0].position")),
        "{e}"
    );
}

/// Issue #25: the explorer team by name and as a composition, and a batch over the drone
/// team and both ground-only kinds compares the drone team with each.
#[tokio::test]
async fn explorer_teams_run_and_are_the_other_side_of_the_drone_team() {
    let app = spawn_app().await;
    let body = json!({
        "scenario": "scenario-1", "team": {"uavs": 0, "ugvs": 2, "ugv_controller": "explorer"},
        "time_limit_s": 5.0
    });
    let (s, m) = app.post_json("/api/missions", &body).await;
    assert_eq!((s, m["team"].as_str()), (202, Some("explorer_2ugv")), "{m}");

    let body = json!({
        "scenario": "scenario-1", "teams": ["uav_ugv", "slam_ugv", "explorer_ugv"],
        "count": 1, "time_limit_s": 10.0
    });
    let (s, b) = app.post_json("/api/batches", &body).await;
    assert_eq!(s, 202, "{b}");
    let done = app.wait_batch(b["id"].as_str().unwrap()).await;
    let mut pairs: Vec<(String, String)> = done["comparison"]
        .as_array()
        .unwrap()
        .iter()
        .map(group_teams)
        .collect();
    pairs.sort();
    assert_eq!(
        pairs,
        [
            ("uav_ugv".to_string(), "explorer_ugv".to_string()),
            ("uav_ugv".to_string(), "slam_ugv".to_string())
        ],
        "{}",
        done["comparison"]
    );
}

/// Issue #36: the drone team whose ground robot is the explorer, as a composition and by
/// name, runs to a finished result, is refused with too many UAVs naming the field, and
/// comparisons put it on the drone side against a ground-only team.
#[tokio::test]
async fn the_drone_explorer_team_runs_and_is_the_drone_side() {
    let app = spawn_app().await;
    for team in [
        json!({"uavs": 1, "ugvs": 1, "ugv_controller": "explorer"}),
        json!("uav_explorer_ugv"),
    ] {
        let body = json!({"scenario": "scenario-1", "team": team, "time_limit_s": 30.0});
        let (s, m) = app.post_json("/api/missions", &body).await;
        assert_eq!(
            (s, m["team"].as_str()),
            (202, Some("uav_explorer_ugv")),
            "{m}"
        );
        let done = app.wait_finished(m["id"].as_str().unwrap()).await;
        assert_eq!(done["status"], "finished", "{done}");
        assert_eq!(done["result"]["team"], "uav_explorer_ugv", "{done}");
        assert!(
            done["result"]["uav_path_m"].as_f64().unwrap_or(0.0) > 1.0,
            "the UAV flew: {done}"
        );
        let reached = done["result"]["victims"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|v| v["reached_at_s"].is_number())
            .count();
        assert!(reached > 0, "someone reached in 30 s: {done}");
    }
    let body = json!({
        "scenario": "scenario-1", "team": {"uavs": 5, "ugvs": 1, "ugv_controller": "explorer"}
    });
    let (s, e) = app.post_json("/api/missions", &body).await;
    assert_eq!(
        (s, e["error"]["field"].as_str()),
        (422, Some("team.uavs")),
        "{e}"
    );

    let body = json!({
        "scenario": "scenario-1", "teams": ["uav_explorer_ugv", "explorer_ugv"],
        "count": 1, "time_limit_s": 10.0
    });
    let (s, b) = app.post_json("/api/batches", &body).await;
    assert_eq!(s, 202, "{b}");
    let done = app.wait_batch(b["id"].as_str().unwrap()).await;
    let pairs: Vec<(String, String)> = done["comparison"]
        .as_array()
        .unwrap()
        .iter()
        .map(group_teams)
        .collect();
    assert_eq!(
        pairs,
        [("uav_explorer_ugv".to_string(), "explorer_ugv".to_string())],
        "{}",
        done["comparison"]
    );
}

/// Issue #25: a request's `explorer` options reach the simulation (each member optional,
/// the rest sim-core's defaults, stored in the spec and the result), a bad member is
/// refused naming `explorer.<member>`, and explorers run with different options are not
/// pooled in one comparison group.
#[tokio::test]
async fn explorer_options_are_taken_checked_and_keep_comparisons_apart() {
    let app = spawn_app().await;
    let body = json!({
        "scenario": "scenario-1", "team": "explorer_ugv", "time_limit_s": 5.0,
        "explorer": {"visit": "after_search", "cell_m": 0.1}
    });
    let (s, m) = app.post_json("/api/missions", &body).await;
    assert_eq!(s, 202, "{m}");
    let done = app.wait_finished(m["id"].as_str().unwrap()).await;
    assert_eq!(done["status"], "finished", "{done}");
    for options in [
        &done["request"]["explorer"],
        &done["result"]["options"]["explorer"],
    ] {
        assert_eq!(options["visit"], "after_search", "{done}");
        assert_eq!(options["cell_m"], 0.1, "{done}");
        assert_eq!(options["seen_range_m"], 2.0, "a default filled in: {done}");
    }

    for (bad, field) in [
        (json!({"cell_m": 5.0}), "explorer.cell_m"),
        (
            json!({"seen_min_m": 0.9, "seen_range_m": 0.5}),
            "explorer.seen_min_m",
        ),
        (json!({"min_sightings": 0}), "explorer.min_sightings"),
    ] {
        let body = json!({"scenario": "scenario-1", "team": "explorer_ugv", "explorer": bad});
        let (s, e) = app.post_json("/api/missions", &body).await;
        assert_eq!(
            (s, e["error"]["field"].as_str()),
            (422, Some(field)),
            "{bad}: {e}"
        );
        let body = json!({"scenario": "scenario-1", "teams": ["explorer_ugv"], "count": 1, "explorer": bad});
        let (s, e) = app.post_json("/api/batches", &body).await;
        assert_eq!(
            (s, e["error"]["field"].as_str()),
            (422, Some(field)),
            "batch {bad}: {e}"
        );
    }
    let body = json!({"scenario": "scenario-1", "team": "explorer_ugv", "explorer": {"zz": 1}});
    let (s, e) = app.post_json("/api/missions", &body).await;
    assert!(s == 400 || s == 422, "{s} {e}");
    assert!(
        e["error"]["field"]
            .as_str()
            .unwrap_or_default()
            .starts_with("explorer"),
        "an unknown member names explorer: {e}"
    );

    // Two batches of the drone team and the explorer, the explorer's cell differing: a
    // group each, and one for the single `after_search` mission above (the drone runs
    // serve every explorer protocol).
    for cell in [0.05, 0.1] {
        let body = json!({
            "scenario": "scenario-1", "teams": ["uav_ugv", "explorer_ugv"], "count": 1,
            "time_limit_s": 5.0, "explorer": {"cell_m": cell}
        });
        let (s, b) = app.post_json("/api/batches", &body).await;
        assert_eq!(s, 202, "{b}");
        app.wait_batch(b["id"].as_str().unwrap()).await;
    }
    let (_, cmp) = app.get_json("/api/comparisons?scenario=scenario-1").await;
    let mut groups: Vec<String> = cmp["groups"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|g| g["protocol"]["slam_ugv"]["team"] == "explorer_ugv")
        .map(|g| {
            let e = &g["protocol"]["slam_ugv"]["explorer"];
            format!(
                "{} {} n={}",
                e["visit"], e["cell_m"], g["teams"]["slam_ugv"]["n"]
            )
        })
        .collect();
    groups.sort();
    assert_eq!(
        groups,
        [
            "\"after_search\" 0.1 n=1",
            "\"immediate\" 0.05 n=1",
            "\"immediate\" 0.1 n=1"
        ],
        "{cmp}"
    );
}
