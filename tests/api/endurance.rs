//! The UAV's battery over the API (docs/model.md §3.5): a mission on a short battery
//! records its swaps as events, its batteries in the result, each frame's state of
//! charge and phase, and the state of charge in its MCAP file's `/state` (read by the
//! independent Python reader); a bad `endurance` is refused with a 422 naming the field,
//! a battery too short for the scenario's path included.
use serde_json::{Value, json};

use crate::support::spawn_app;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_short_battery_records_its_swaps_in_events_frames_result_and_recording() {
    let app = spawn_app().await;
    let (status, m) = app
        .post_json(
            "/api/missions",
            &json!({"scenario": "scenario-1", "team": "uav_ugv", "seed": 3,
                    "ugv_start": "after_search", "time_limit_s": 600,
                    "endurance": {"flight_s": 90, "swap_s": 10}}),
        )
        .await;
    assert_eq!(status, 202, "{m}");
    assert_eq!(
        m["request"]["endurance"],
        json!({"flight_s": 90.0, "reserve_fraction": 0.2, "swap_s": 10.0}),
        "the stored request has every member"
    );
    let id = m["id"].as_str().unwrap().to_string();
    let done = app.wait_finished(&id).await;
    assert_eq!(done["status"], "finished", "{done}");
    let result = &done["result"];
    assert_eq!(result["outcome"], "success", "{result}");
    let battery = &result["fleet"]["robots"][0]["battery"];
    let swaps = battery["swaps"].as_u64().expect("the UAV's swaps");
    assert!(swaps >= 1, "{battery}");
    assert_eq!(battery["batteries"].as_u64(), Some(swaps + 1));
    assert!(battery["min_soc"].as_f64().unwrap() >= 0.2, "{battery}");
    assert!(
        result["fleet"]["robots"][1].get("battery").is_none(),
        "a UGV has none"
    );

    let (status, replay) = app.get_json(&format!("/api/missions/{id}/frames")).await;
    assert_eq!(status, 200);
    let events = replay["events"].as_array().unwrap();
    let count = |kind: &str| events.iter().filter(|e| e["kind"] == kind).count() as u64;
    assert_eq!(count("landed_for_swap"), swaps);
    assert_eq!(count("swap_done"), swaps);
    assert!(count("battery_low_return") >= swaps);
    let frames = replay["frames"].as_array().unwrap();
    let socs: Vec<f64> = frames
        .iter()
        .map(|f| f["uav"]["battery"].as_f64().expect("every frame's battery"))
        .collect();
    assert!(socs.iter().all(|s| (0.0..=1.0).contains(s)));
    assert!(frames.iter().any(|f| f["uav"]["state"] == "swapping"));
    assert!(frames.iter().any(|f| f["uav"]["state"] == "returning"));

    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("run.mcap");
    std::fs::write(&file, super::recordings::download(&app, &id).await).unwrap();
    if let Some(read) = super::recordings::read_mcap(&file) {
        let state = |end: &str| read[end]["/state"]["message"].clone();
        let (first, last): (Value, Value) = (state("first"), state("last"));
        assert!(first["uav"]["battery"].as_f64().unwrap() > 0.99, "{first}");
        let soc = last["uav"]["battery"]
            .as_f64()
            .expect("/state carries the battery");
        assert!((0.0..1.0).contains(&soc), "{last}");
        assert_eq!(last["uav_batteries"], json!([soc]));
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_bad_endurance_is_refused_naming_the_field() {
    let app = spawn_app().await;
    for (endurance, field) in [
        (json!({"flight_s": 0}), "endurance.flight_s"),
        (json!({"flight_s": 1e9}), "endurance.flight_s"),
        (json!({"swap_s": -1}), "endurance.swap_s"),
        (
            json!({"reserve_fraction": 1.5}),
            "endurance.reserve_fraction",
        ),
        // Too short to reach scenario-1's farthest waypoint and come back.
        (json!({"flight_s": 30}), "endurance.flight_s"),
        // Not the option's form: the error names the option (or a member of it).
        (json!("off"), "endurance"),
        (json!({"flight": 60}), "endurance"),
    ] {
        let (status, body) = app
            .post_json(
                "/api/missions",
                &json!({"scenario": "scenario-1", "team": "uav_ugv", "endurance": endurance}),
            )
            .await;
        assert_eq!(status, 422, "{endurance}: {body}");
        let f = body["error"]["field"].as_str().unwrap_or_default();
        if field == "endurance" {
            assert!(f.starts_with("endurance"), "{endurance}: {body}");
        } else {
            assert_eq!(f, field, "{endurance}: {body}");
        }
    }
    // "none" and a ground team with any battery are accepted.
    for (team, endurance) in [
        ("uav_ugv", json!("none")),
        ("slam_ugv", json!({"flight_s": 30})),
    ] {
        let (status, body) = app
            .post_json(
                "/api/missions",
                &json!({"scenario": "scenario-1", "team": team, "endurance": endurance,
                        "time_limit_s": 1}),
            )
            .await;
        assert_eq!(status, 202, "{team} {endurance}: {body}");
    }
}
