//! Site scale (issue #37) through the API: the generator's floor side and densities, the
//! same in layouts and as sweep axes, each bad value refused naming its field; a time
//! limit of six hours accepted (and not more); a mission over the server's memory bound
//! refused in words naming the field, before anything is queued.

use crate::support::{spawn_app, spawn_app_with};
use serde_json::{Value, json};

/// The scenario names of a sweep preview's examples (the preview must be answered 200).
async fn preview_scenarios(app: &crate::support::TestApp, body: &Value) -> Vec<String> {
    let (s, p) = app.post_json("/api/sweeps/preview", body).await;
    assert_eq!(s, 200, "{p}");
    p["examples"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["scenario"].as_str().unwrap().to_owned())
        .collect()
}

fn rocks_of(s: &Value) -> usize {
    s["obstacles"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|o| o["kind"] == "rock")
        .count()
}

#[tokio::test]
async fn site_floors_and_densities_in_the_generator_layouts_and_axes() {
    let app = spawn_app().await;
    // The generator: a 64 × 64 m site with 2,000 rocks.
    let (s, site) = app
        .post_json(
            "/api/generator",
            &json!({"seed": 1, "arena_size_m": 64, "rocks": 2000, "victims": 4}),
        )
        .await;
    assert_eq!(s, 200, "{site}");
    assert_eq!(site["arena"]["size"], json!([64.0, 64.0]));
    assert_eq!(rocks_of(&site), 2000);
    // Densities count on the floor's area: 0.3 × 256 = 76.8 rocks, 1.5 × 2.56 = 3.84 victims.
    let (s, d) = app
        .post_json(
            "/api/generator",
            &json!({"arena_size_m": 16, "rocks_per_m2": 0.3, "victims_per_100m2": 1.5}),
        )
        .await;
    assert_eq!(s, 200, "{d}");
    assert_eq!(
        (rocks_of(&d), d["victims"].as_array().unwrap().len()),
        (77, 4)
    );
    for (body, field) in [
        (json!({"arena_size_m": 500}), "arena_size_m"),
        (json!({"rocks_per_m2": -1}), "rocks_per_m2"),
        (json!({"rocks": 3, "rocks_per_m2": 0.1}), "rocks_per_m2"),
        (json!({"rocks": 6000}), "rocks"),
        (
            json!({"arena_size_m": 128, "victims_per_100m2": 100}),
            "victims_per_100m2",
        ),
    ] {
        let (s, e) = app.post_json("/api/generator", &body).await;
        assert_eq!(s, 422, "{body}: {e}");
        assert_eq!(e["error"]["field"], field, "{body}: {e}");
    }

    // Sweep axes: the floor's side and the density.
    let body = json!({
        "base": {"generator": {"rocks_per_m2": 0.3, "victims": 2}, "time_limit_s": 1.0},
        "axes": {"generator.arena_size_m": [8, 16]},
        "teams": ["uav_ugv"], "seeds": [0]
    });
    assert_eq!(
        preview_scenarios(&app, &body).await,
        ["generated-s0-r19-v2-a8", "generated-s0-r77-v2-a16"]
    );
    let body = json!({
        "base": {"generator": {"arena_size_m": 16, "victims": 2}, "time_limit_s": 1.0},
        "axes": {"generator.rocks_per_m2": [0.1, 0.3]},
        "teams": ["uav_ugv"], "seeds": [0]
    });
    assert_eq!(
        preview_scenarios(&app, &body).await[..2],
        ["generated-s0-r26-v2-a16", "generated-s0-r77-v2-a16"]
    );
    let body = json!({
        "base": {"scenario": "scenario-1", "layouts": {"count": 1, "rocks_per_m2": 0.3},
                 "time_limit_s": 1.0},
        "axes": {"layouts.arena_size_m": [8, 16]},
        "teams": ["uav_ugv"], "seeds": [0]
    });
    let (s, p) = app.post_json("/api/sweeps/preview", &body).await;
    assert_eq!(s, 200, "{p}");
    assert_eq!(p["point_count"], 2, "{p}");
    let (s, e) = app
        .post_json(
            "/api/sweeps/preview",
            &json!({"base": {"scenario": "scenario-1", "layouts": {"count": 1}},
                    "axes": {"layouts.arena_size_m": [8, 500]}, "count": 1}),
        )
        .await;
    assert_eq!(s, 422, "{e}");
    assert!(
        e["error"]["field"]
            .as_str()
            .unwrap()
            .contains("arena_size_m"),
        "{e}"
    );

    // Layouts on a square floor from the scenario's north-west corner, at a density.
    let (s, a) = app
        .post_json(
            "/api/batches",
            &json!({"scenario": "scenario-1", "count": 1, "time_limit_s": 1.0,
                    "layouts": {"count": 1, "arena_size_m": 16, "rocks_per_m2": 0.3,
                                "victims_per_100m2": 1.5}}),
        )
        .await;
    assert_eq!(s, 202, "{a}");
    let id = a["id"].as_str().unwrap();
    let (s, l) = app.get_json(&format!("/api/batches/{id}/layouts/0")).await;
    assert_eq!(s, 200, "{l}");
    assert_eq!(l["scenario"]["arena"]["size"], json!([16.0, 16.0]));
    assert_eq!(rocks_of(&l["scenario"]), 77);
    assert_eq!(l["scenario"]["victims"].as_array().unwrap().len(), 4);
    app.wait_batch(id).await;
    for (layouts, field) in [
        (
            json!({"count": 1, "arena_size_m": 500}),
            "layouts.arena_size_m",
        ),
        (
            json!({"count": 1, "rocks": [1, 2], "rocks_per_m2": 0.3}),
            "layouts.rocks_per_m2",
        ),
        (
            json!({"count": 1, "rocks_per_m2": -0.5}),
            "layouts.rocks_per_m2",
        ),
        (
            json!({"count": 1, "arena_size_m": 64, "rocks_per_m2": 5}),
            "layouts.rocks_per_m2",
        ),
    ] {
        let (s, e) = app
            .post_json(
                "/api/batches",
                &json!({"scenario": "scenario-1", "count": 1, "layouts": layouts}),
            )
            .await;
        assert_eq!(s, 422, "{layouts}: {e}");
        assert_eq!(e["error"]["field"], field, "{layouts}: {e}");
    }
}

#[tokio::test]
async fn six_hour_limits_and_the_memory_bound_are_checked_before_acceptance() {
    let app = spawn_app_with(|c| c.max_mission_memory_mb = 64).await;
    // Six simulated hours of a drone team fit the default frame budget.
    let (s, m) = app
        .post_json(
            "/api/missions",
            &json!({"scenario": "scenario-1", "team": "uav_ugv", "time_limit_s": 21600}),
        )
        .await;
    assert_eq!(s, 202, "{m}");
    let (s, e) = app
        .post_json(
            "/api/missions",
            &json!({"scenario": "scenario-1", "team": "uav_ugv", "time_limit_s": 21601}),
        )
        .await;
    assert_eq!(s, 422, "{e}");
    assert_eq!(e["error"]["field"], "time_limit_s", "{e}");

    // A 64 m site: the drone team's bound fits 64 MB, the explorer's 1,280² map does not.
    let (_, site) = app
        .post_json(
            "/api/generator",
            &json!({"seed": 1, "arena_size_m": 64, "rocks": 2000, "victims": 4}),
        )
        .await;
    let (s, e) = app
        .post_json(
            "/api/missions",
            &json!({"scenario_spec": site, "team": "explorer_ugv", "time_limit_s": 600,
                    "frame_rate_hz": 1}),
        )
        .await;
    assert_eq!(s, 422, "{e}");
    assert_eq!(e["error"]["field"], "explorer.cell_m", "{e}");
    let message = e["error"]["message"].as_str().unwrap();
    assert!(
        message.contains("MB of memory") && message.contains("--max-mission-memory-mb"),
        "{message}"
    );
    // The same refused in a sweep, before anything is queued.
    let (s, e) = app
        .post_json(
            "/api/sweeps",
            &json!({"base": {"generator": {"seed": 1, "arena_size_m": 64, "rocks": 2000,
                                           "victims": 4},
                             "time_limit_s": 600, "frame_rate_hz": 1},
                    "axes": {"radio.loss": [0.0, 0.1]},
                    "teams": ["uav_ugv", "explorer_ugv"], "seeds": [0]}),
        )
        .await;
    assert_eq!(s, 422, "{e}");
    assert!(
        e["error"]["field"]
            .as_str()
            .unwrap()
            .ends_with("explorer.cell_m"),
        "{e}"
    );
    let (_, list) = app.get_json("/api/missions?limit=10").await;
    assert_eq!(list["missions"].as_array().unwrap().len(), 1, "{list}");
    let (s, ok) = app
        .post_json(
            "/api/missions",
            &json!({"scenario_spec": site, "team": "uav_ugv", "time_limit_s": 2}),
        )
        .await;
    assert_eq!(s, 202, "{ok}");
    let done = app.wait_finished(ok["id"].as_str().unwrap()).await;
    assert_eq!(done["status"], "finished", "{done}");
    app.wait_finished(m["id"].as_str().unwrap()).await;
}
