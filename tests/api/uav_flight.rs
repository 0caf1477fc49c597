//! The UAVs' flight law over the API (docs/model.md §3.3): `uav_flight` defaults to the
//! study's `reference` law and is stored so in the request; `lane` is run, stored, and
//! named in the result's options and in the comparison's drone protocol; a bad value is
//! refused with a 422 naming the field, for a mission and for a batch.
use serde_json::json;

use crate::support::spawn_app;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_lane_law_is_run_and_stored_and_the_study_s_is_the_default() {
    let app = spawn_app().await;
    let mut done = Vec::new();
    for flight in [None, Some("lane")] {
        let mut body = json!({"scenario": "scenario-1", "team": "uav_ugv", "seed": 2,
                              "time_limit_s": 300, "frame_rate_hz": 0});
        if let Some(f) = flight {
            body["uav_flight"] = json!(f);
        }
        let (status, m) = app.post_json("/api/missions", &body).await;
        assert_eq!(status, 202, "{m}");
        let want = flight.unwrap_or("reference");
        assert_eq!(m["request"]["uav_flight"], want, "{m}");
        let id = m["id"].as_str().unwrap().to_string();
        let d = app.wait_finished(&id).await;
        assert_eq!(d["status"], "finished", "{d}");
        assert_eq!(d["result"]["options"]["uav_flight"], want, "{d}");
        done.push(d["result"].clone());
    }
    // The two laws fly different paths over the same floor with the same seed.
    assert_ne!(
        done[0]["uav_path_m"], done[1]["uav_path_m"],
        "the lane law changed nothing"
    );
    // Comparisons key the drone protocol by the law: batches of either are not pooled.
    let mut ids = Vec::new();
    for flight in ["reference", "lane"] {
        let (status, b) = app
            .post_json(
                "/api/batches",
                &json!({"scenarios": ["scenario-1"], "teams": ["uav_ugv", "slam_ugv"],
                        "seeds": [0], "time_limit_s": 120, "frame_rate_hz": 0,
                        "uav_flight": flight}),
            )
            .await;
        assert_eq!(status, 202, "{b}");
        let id = b["id"].as_str().unwrap().to_string();
        assert_eq!(app.wait_batch(&id).await["counts"]["finished"], 2);
        ids.push(id);
    }
    for (id, flight) in ids.iter().zip(["reference", "lane"]) {
        let (status, cmp) = app.get_json(&format!("/api/comparisons?batch={id}")).await;
        assert_eq!(status, 200, "{cmp}");
        let groups = cmp["groups"].as_array().unwrap();
        assert_eq!(groups.len(), 1, "{cmp}");
        assert_eq!(
            groups[0]["protocol"]["drone"]["uav_flight"], flight,
            "{cmp}"
        );
    }
    let (_, all) = app.get_json("/api/comparisons?scenario=scenario-1").await;
    let flights: Vec<_> = all["groups"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|g| g["protocol"]["time_limit_s"] == 120.0)
        .map(|g| g["protocol"]["drone"]["uav_flight"].clone())
        .collect();
    assert_eq!(flights.len(), 2, "pooled across the laws: {all}");
    assert_ne!(flights[0], flights[1], "{all}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_bad_uav_flight_is_refused_naming_the_field() {
    let app = spawn_app().await;
    for (path, body) in [
        (
            "/api/missions",
            json!({"scenario": "scenario-1", "team": "uav_ugv", "uav_flight": "straight"}),
        ),
        (
            "/api/missions",
            json!({"scenario": "scenario-1", "team": "uav_ugv", "uav_flight": 1}),
        ),
        (
            "/api/batches",
            json!({"scenarios": ["scenario-1"], "teams": ["uav_ugv"], "seeds": [0],
                   "uav_flight": "Lane"}),
        ),
    ] {
        let (status, err) = app.post_json(path, &body).await;
        assert_eq!(status, 422, "{body}: {err}");
        assert_eq!(err["error"]["field"], "uav_flight", "{body}: {err}");
    }
}
