//! What a planner's walk through the API found (issue 38), each checked on the real app:
//! a sweep of several teams names every team by its own name (the view, `points.csv`),
//! compares each with the reference, and pools its layout seeds into one verdict; the
//! comparison groups name both sides for what they are (the deprecated names kept beside);
//! the Scenario filter finds a scenario's layouts; two floors of different sizes get two
//! names, the same as the generator's own; a recording over the budget is answered with
//! the rate that fits.

use crate::support::spawn_app;
use serde_json::{Value, json};

async fn finished_sweep(app: &crate::support::TestApp, body: Value) -> Value {
    let (s, accepted) = app.post_json("/api/sweeps", &body).await;
    assert_eq!(s, 202, "{accepted}");
    app.wait_sweep(accepted["id"].as_str().unwrap()).await
}

/// The drone team against two explorer teams in one sweep: the view keys each team by its
/// own name (never `slam_ugv`), compares both ground teams with the drone team, and the
/// CSV's `team` column says what each row's team is.
#[tokio::test]
async fn a_sweep_of_three_teams_names_each_and_compares_each_with_the_drone_team() {
    let app = spawn_app().await;
    let sweep = finished_sweep(
        &app,
        json!({"base": {"scenario": "scenario-1", "time_limit_s": 15.0},
               "axes": {"radio.loss": [0.0, 0.5]},
               "teams": ["uav_ugv", "explorer_ugv", "explorer_2ugv"], "count": 2}),
    )
    .await;
    for p in sweep["points"].as_array().unwrap() {
        let teams = p["teams"].as_object().unwrap();
        assert_eq!(
            teams.keys().collect::<Vec<_>>(),
            ["explorer_2ugv", "explorer_ugv", "uav_ugv"],
            "{p}"
        );
        for (name, t) in teams {
            assert_eq!(t["team"], *name, "{p}");
            assert_eq!(t["n"], 2, "{p}");
        }
        let cmp = p["comparisons"].as_array().unwrap();
        assert_eq!(cmp.len(), 2, "{p}");
        for (c, ground) in cmp.iter().zip(["explorer_ugv", "explorer_2ugv"]) {
            assert_eq!(
                (&c["team"], &c["reference"], &c["first"], &c["second"]),
                (
                    &json!(ground),
                    &json!("uav_ugv"),
                    &json!("uav_ugv"),
                    &json!(ground)
                ),
                "{c}"
            );
            let want = p["teams"]["uav_ugv"]["rmst_s"].as_f64().unwrap()
                - p["teams"][ground]["rmst_s"].as_f64().unwrap();
            assert!(
                (c["rmst"]["difference"].as_f64().unwrap() - want).abs() < 1e-9,
                "{c}"
            );
            let v = c["verdict"].as_str().unwrap();
            assert!(v.contains(ground) && !v.contains("SLAM"), "{v}");
        }
        // The deprecated fields are the first comparison's.
        assert_eq!(p["uav_slam_rmst"], cmp[0]["rmst"]);
        assert_eq!(p["verdict"], cmp[0]["verdict"]);
    }
    let csv = app
        .get_text(&format!(
            "/api/sweeps/{}/points.csv",
            sweep["id"].as_str().unwrap()
        ))
        .await;
    let mut rows = csv::Reader::from_reader(csv.as_bytes());
    let header: Vec<String> = rows.headers().unwrap().iter().map(str::to_owned).collect();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let records: Vec<csv::StringRecord> = rows.records().map(Result::unwrap).collect();
    assert_eq!(records.len(), 6);
    let teams: Vec<&str> = records.iter().map(|r| &r[col("team")]).collect();
    assert_eq!(
        teams,
        ["uav_ugv", "explorer_ugv", "explorer_2ugv"].repeat(2),
        "{csv}"
    );
    for r in &records {
        let want = match &r[col("team")] {
            "explorer_2ugv" => "uav_ugv/explorer_2ugv",
            _ => "uav_ugv/explorer_ugv",
        };
        assert_eq!(&r[col("ratio_of")], want, "{csv}");
    }
    assert!(!csv.contains("slam_ugv"), "{csv}");
}

/// A ground team as the chosen reference; two teams that an axis makes one are refused by
/// name, as is a reference that is not a team.
#[tokio::test]
async fn a_sweep_may_choose_its_reference_and_refuses_one_team_twice() {
    let app = spawn_app().await;
    let sweep = finished_sweep(
        &app,
        json!({"base": {"scenario": "scenario-1", "time_limit_s": 10.0},
               "teams": ["uav_ugv", "slam_ugv", "explorer_ugv"], "reference": "explorer_ugv",
               "count": 1}),
    )
    .await;
    assert_eq!(sweep["request"]["reference"], "explorer_ugv");
    let cmp = sweep["points"][0]["comparisons"].as_array().unwrap();
    // The drone team is still divided by the ground team; two ground teams: the team by
    // the reference.
    assert_eq!(
        cmp.iter()
            .map(|c| (c["team"].as_str().unwrap(), c["first"].as_str().unwrap()))
            .collect::<Vec<_>>(),
        [("uav_ugv", "uav_ugv"), ("slam_ugv", "slam_ugv")]
    );
    // Two ground teams are not "the drone team" and "the ground team".
    let v = cmp[1]["verdict"].as_str().unwrap();
    assert!(
        v.contains("explorer_ugv") && !v.contains("drone team"),
        "{v}"
    );
    for (body, field) in [
        (
            json!({"base": {"scenario": "scenario-1"}, "teams": ["uav_ugv"], "reference": "slam_ugv", "count": 1}),
            "reference",
        ),
        (
            json!({"base": {"scenario": "scenario-1"}, "axes": {"ugv_controller": ["explorer"]},
                   "teams": ["uav_ugv", "slam_ugv", "explorer_ugv"], "count": 1}),
            "teams[2]",
        ),
    ] {
        let (s, e) = app.post_json("/api/sweeps", &body).await;
        assert_eq!((s, e["error"]["field"].as_str()), (422, Some(field)), "{e}");
    }
}

/// A sweep whose axis is a layout seed pools its points into one paired comparison over as
/// many layouts (the bootstrap resampling layouts), beside the per-layout points.
#[tokio::test]
async fn a_layout_seed_axis_is_pooled_into_one_verdict() {
    let app = spawn_app().await;
    let sweep = finished_sweep(
        &app,
        json!({"base": {"generator": {"arena_size_m": 4.0, "rocks": 4, "victims": 2}, "time_limit_s": 300.0},
               "axes": {"generator.seed": [0, 1, 2]},
               "teams": ["uav_ugv", "explorer_ugv"], "count": 2}),
    )
    .await;
    let pooled = sweep["pooled"].as_array().unwrap();
    assert_eq!(pooled.len(), 1, "{sweep}");
    let q = &pooled[0];
    assert_eq!(q["over"], "generator.seed");
    assert_eq!(q["points"], json!([0, 1, 2]));
    assert_eq!(q["scenario"], "generated-s*-r4-v2-a4");
    assert_eq!(q["teams"]["uav_ugv"]["n"], 6);
    let c = &q["comparisons"][0];
    assert_eq!(
        (
            c["paired"]["pairs"].as_u64(),
            c["paired"]["layouts"].as_u64()
        ),
        (Some(6), Some(3)),
        "{c}"
    );
    // Three layouts: intervals from resampling them, and a verdict over them.
    assert!(c["paired"]["difference_ci95"].is_array(), "{c}");
    let v = c["verdict"].as_str().unwrap();
    let done = |t: &str| q["teams"][t]["succeeded"].as_u64().unwrap() > 0;
    if done("uav_ugv") && done("explorer_ugv") {
        assert!(
            v.starts_with("On 3 layouts of generated-s*-r4-v2-a4's floor"),
            "{v}"
        );
    }
    // The pooled figures are those of every point's runs together.
    let n: u64 = sweep["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["teams"]["explorer_ugv"]["n"].as_u64().unwrap())
        .sum();
    assert_eq!(q["teams"]["explorer_ugv"]["n"].as_u64(), Some(n));
    // No layout-seed axis: nothing pooled.
    let other = finished_sweep(
        &app,
        json!({"base": {"scenario": "scenario-1", "time_limit_s": 5.0}, "axes": {"radio.loss": [0.0]}, "count": 1}),
    )
    .await;
    assert_eq!(other["pooled"], json!([]));
}

/// The groups name both sides for what they are — `teams.drone`, `teams.ground` with the
/// team's own name, `protocol.ground`, `drone_vs_ground_rmst` — beside the deprecated
/// names; the CSV's `team` column says `explorer_ugv`.
#[tokio::test]
async fn comparison_groups_name_the_ground_team_for_what_it_is() {
    let app = spawn_app().await;
    let (s, b) = app
        .post_json(
            "/api/batches",
            &json!({"scenario": "scenario-1", "teams": ["uav_ugv", "explorer_ugv"], "count": 2, "time_limit_s": 15.0}),
        )
        .await;
    assert_eq!(s, 202, "{b}");
    let id = b["id"].as_str().unwrap();
    app.wait_batch(id).await;
    let (_, c) = app.get_json(&format!("/api/comparisons?batch={id}")).await;
    let g = &c["groups"][0];
    assert_eq!(g["teams"]["ground"]["team"], "explorer_ugv", "{g}");
    assert_eq!(g["teams"]["drone"]["team"], "uav_ugv");
    assert_eq!(g["protocol"]["ground"]["team"], "explorer_ugv");
    assert_eq!(g["drone_vs_ground_rmst"], g["uav_slam_rmst"]);
    assert_eq!(g["drone_sooner_a12"], g["uav_sooner_a12"]);
    assert_eq!(g["drone_vs_ground_ratio"], g["uav_slam_ratio"]);
    assert_eq!(g["teams"]["ground"]["n"], g["teams"]["slam_ugv"]["n"]);
    let csv = app
        .get_text(&format!("/api/comparisons.csv?batch={id}"))
        .await;
    let teams: Vec<String> = csv::Reader::from_reader(csv.as_bytes())
        .records()
        .map(|r| r.unwrap()[2].to_owned())
        .collect();
    assert_eq!(teams, ["uav_ugv", "explorer_ugv"], "{csv}");
}

/// `?scenario=` finds the groups of that scenario's layouts (their runs carry the layouts'
/// own names), as the unfiltered list shows them.
#[tokio::test]
async fn the_scenario_filter_finds_the_layouts_of_its_floor() {
    let app = spawn_app().await;
    let (s, b) = app
        .post_json(
            "/api/batches",
            &json!({"scenario": "scenario-1", "layouts": {"count": 2}, "count": 1, "time_limit_s": 10.0}),
        )
        .await;
    assert_eq!(s, 202, "{b}");
    app.wait_batch(b["id"].as_str().unwrap()).await;
    let (_, all) = app.get_json("/api/comparisons").await;
    let (_, one) = app.get_json("/api/comparisons?scenario=scenario-1").await;
    let (_, none) = app.get_json("/api/comparisons?scenario=scenario-2").await;
    let layouts = |v: &Value| {
        v["groups"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|g| g["scenario"] == "scenario-1" && g["layouts"] == 2)
            .count()
    };
    assert_eq!(layouts(&all), 1, "{all}");
    assert_eq!(layouts(&one), 1, "{one}");
    assert_eq!(one["groups"], all["groups"], "every group is scenario-1's");
    assert_eq!(none["groups"], json!([]));
}

/// A floor generated on a scenario at another size is the generator's own floor of that
/// size: two sizes, two names, and the name `POST /api/generator` gives it.
#[tokio::test]
async fn floors_of_two_sizes_get_two_names_and_the_generators_own() {
    let app = spawn_app().await;
    let mut names = Vec::new();
    for side in [6.0, 12.0] {
        let (s, p) = app
            .post_json(
                "/api/sweeps/preview",
                &json!({"base": {"scenario": "scenario-1", "generator": {"arena_size_m": side}}, "count": 1}),
            )
            .await;
        assert_eq!(s, 200, "{p}");
        names.push(p["examples"][0]["scenario"].as_str().unwrap().to_owned());
    }
    assert_eq!(names, ["generated-s0-r10-v3-a6", "generated-s0-r10-v3-a12"]);
    let (s, g) = app
        .post_json("/api/generator", &json!({"arena_size_m": 12.0}))
        .await;
    assert_eq!(
        (s, g["name"].as_str()),
        (200, Some(names[1].as_str())),
        "{g}"
    );
    assert_eq!(g["arena"]["size"], json!([12.0, 12.0]));
    // On the scenario's own floor the name is as before.
    let (_, p) = app
        .post_json(
            "/api/sweeps/preview",
            &json!({"base": {"scenario": "scenario-1", "generator": {"rocks": 4}}, "count": 1}),
        )
        .await;
    assert_eq!(p["examples"][0]["scenario"], "scenario-1-gen-s0-r4-v3");
}

/// Over the recording budget, the answer says the frame rate that fits; at that rate the
/// request is accepted.
#[tokio::test]
async fn a_recording_over_the_budget_is_answered_with_the_rate_that_fits() {
    let app = spawn_app().await;
    let rate_in = |e: &Value| -> f64 {
        let m = e["error"]["message"].as_str().unwrap();
        let tail = m.rsplit_once("frame_rate_hz ≤ ").expect(m).1;
        tail.trim_end_matches(" fits").parse().expect(m)
    };
    let (s, e) = app
        .post_json(
            "/api/missions",
            &json!({"scenario": "scenario-1", "team": "explorer_ugv", "time_limit_s": 1800.0, "frame_rate_hz": 60.0}),
        )
        .await;
    assert_eq!(
        (s, e["error"]["field"].as_str()),
        (422, Some("frame_rate_hz")),
        "{e}"
    );
    let r = rate_in(&e);
    assert!(r > 0.0 && r < 60.0, "{r}");
    let (s, m) = app
        .post_json(
            "/api/missions",
            &json!({"scenario": "scenario-1", "team": "explorer_ugv", "time_limit_s": 1800.0, "frame_rate_hz": r, "pace": 1.0}),
        )
        .await;
    assert_eq!(s, 202, "{m}");
    let (_, _) = app
        .post_json(
            &format!("/api/missions/{}/cancel", m["id"].as_str().unwrap()),
            &json!({}),
        )
        .await;
    // A sweep names the base's rate, and says the one that fits.
    let (s, e) = app
        .post_json(
            "/api/sweeps/preview",
            &json!({"base": {"scenario": "scenario-1", "time_limit_s": 1800.0, "frame_rate_hz": 60.0},
                   "teams": ["uav_ugv", "explorer_ugv"], "count": 1}),
        )
        .await;
    assert_eq!(
        (s, e["error"]["field"].as_str()),
        (422, Some("base.frame_rate_hz")),
        "{e}"
    );
    let r = rate_in(&e);
    let (s, p) = app
        .post_json(
            "/api/sweeps/preview",
            &json!({"base": {"scenario": "scenario-1", "time_limit_s": 1800.0, "frame_rate_hz": r},
                   "teams": ["uav_ugv", "explorer_ugv"], "count": 1}),
        )
        .await;
    assert_eq!(s, 200, "{p}");
}
