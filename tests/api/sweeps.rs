//! Sweeps and batch control on the real app: a 2-axis sweep runs to the end and its grid
//! statistics equal those recomputed here from its missions; the CSV carries the same
//! numbers; cancel, retry and extend change exactly what they say; a batch run
//! `until_ci_half_width` grows until its target or its maximum; tags filter; provenance
//! keeps two scenario contents under one name apart; bad sweep bodies get 422 naming the
//! field.

use std::collections::BTreeMap;
use std::time::Duration;

use crate::support::{TestApp, spawn_app, spawn_app_with};
use sar_server::domain::stats::{compare_teams, wilson};
use serde_json::{Value, json};
use sim_core::MissionResult;

fn close(a: &Value, b: Option<f64>, what: &str) {
    match (a.as_f64(), b) {
        (Some(x), Some(y)) => assert!(
            (x - y).abs() <= 1e-9 * y.abs().max(1.0),
            "{what}: {x} vs {y}"
        ),
        (None, None) => assert!(a.is_null(), "{what}: {a}"),
        other => panic!("{what}: mismatch {other:?}"),
    }
}

/// Every mission of batch/sweep `id` (all pages).
async fn missions_of(app: &TestApp, id: &str) -> Vec<Value> {
    let (s, list) = app
        .get_json(&format!("/api/missions?batch={id}&limit=500"))
        .await;
    assert_eq!(s, 200, "{list}");
    assert!(list["next"].is_null(), "one page holds them");
    list["missions"].as_array().unwrap().clone()
}

#[tokio::test]
async fn a_two_axis_sweep_runs_and_its_grid_matches_its_missions() {
    let app = spawn_app().await;
    let body = json!({
        "base": {"scenario": "scenario-1", "time_limit_s": 3.0, "noise": true},
        "axes": {"radio.loss": [0.0, 0.5], "ugv_start": ["on_report", "after_search"]},
        "teams": ["uav_ugv", "slam_ugv"],
        "count": 2, "seed_start": 3, "tags": ["grid test"]
    });
    let (s, preview) = app.post_json("/api/sweeps/preview", &body).await;
    assert_eq!(s, 200, "{preview}");
    assert_eq!(
        (
            preview["point_count"].as_u64(),
            preview["mission_count"].as_u64()
        ),
        (Some(4), Some(16))
    );
    // Name order, the last axis fastest: radio.loss, then ugv_start.
    assert_eq!(preview["request"]["axes"][0]["name"], "radio.loss");
    let second = &preview["examples"][1]["values"];
    assert_eq!(
        (second["radio.loss"].as_f64(), second["ugv_start"].as_str()),
        (Some(0.0), Some("after_search"))
    );
    let (_, none) = app.get_json("/api/sweeps").await;
    assert_eq!(none["items"], json!([]), "a preview queues nothing");

    let (s, accepted) = app.post_json("/api/sweeps", &body).await;
    assert_eq!(s, 202, "{accepted}");
    let id = accepted["id"].as_str().unwrap().to_string();
    let sweep = app.wait_sweep(&id).await;
    assert_eq!(sweep["counts"]["finished"], 16, "{}", sweep["counts"]);
    let missions = missions_of(&app, &id).await;
    assert_eq!(missions.len(), 16);

    // Recompute every point from its missions' stored results.
    let points = sweep["points"].as_array().unwrap();
    assert_eq!(points.len(), 4);
    for p in points {
        let values = &p["values"];
        let runs: Vec<MissionResult> = missions
            .iter()
            .filter(|m| {
                m["request"]["radio"]["loss"].as_f64() == values["radio.loss"].as_f64()
                    && m["request"]["ugv_start"] == values["ugv_start"]
            })
            .map(|m| serde_json::from_value(m["result"].clone()).unwrap())
            .collect();
        assert_eq!(runs.len(), 4, "2 seeds × 2 teams at {values}");
        let ours = compare_teams(&runs);
        for (team, t) in [("uav_ugv", &ours.uav_ugv), ("slam_ugv", &ours.slam_ugv)] {
            let got = &p["teams"][team];
            assert_eq!(got["n"], t.n);
            assert_eq!(got["succeeded"], t.successes);
            close(&got["success_rate"], t.success_rate, "success_rate");
            close(&got["mean_s"], t.mission_time_s.mean, "mean_s");
            close(
                &got["rmst_s"],
                t.full_rescue_rmst.map(|r| r.value),
                "rmst_s",
            );
            let w = wilson(t.successes, t.n).unwrap();
            close(&got["success_ci95"][0], Some(w[0]), "wilson low");
            close(&got["success_ci95"][1], Some(w[1]), "wilson high");
        }
        match ours.uav_slam_rmst {
            Some(r) => close(&p["uav_slam_rmst"]["ratio"], Some(r.ratio), "rmst ratio"),
            None => assert!(p["uav_slam_rmst"].is_null()),
        }
        // Each point says what it means, as a comparison of the same runs would.
        let meant = sar_server::domain::stats::assess(&runs[0].scenario, &runs, &ours);
        assert_eq!(p["verdict"], json!(meant.verdict), "{values}");
        assert_eq!(p["warnings"], json!(meant.warnings), "{values}");
        assert_eq!(p["paired"]["pairs"], 2, "both teams on 2 seeds at {values}");
    }
    // The same numbers in the CSV: one row per point × team, one column per axis.
    let csv = app.get_text(&format!("/api/sweeps/{id}/points.csv")).await;
    let mut rows = csv::Reader::from_reader(csv.as_bytes());
    let header: Vec<String> = rows.headers().unwrap().iter().map(str::to_owned).collect();
    assert_eq!(
        &header[..5],
        &["point", "scenario", "radio.loss", "ugv_start", "team"]
    );
    let records: Vec<csv::StringRecord> = rows.records().map(Result::unwrap).collect();
    assert_eq!(records.len(), 8);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    for r in &records {
        let p = &points[r[0].parse::<usize>().unwrap()];
        let t = &p["teams"][&r[col("team")]];
        assert_eq!(r[col("n")], t["n"].to_string());
        match t["rmst_s"].as_f64() {
            Some(v) => assert!((r[col("rmst_s")].parse::<f64>().unwrap() - v).abs() < 1e-9),
            None => assert_eq!(&r[col("rmst_s")], ""),
        }
    }
    // A point's detail has the full comparison with its rescue curves.
    let (s, detail) = app.get_json(&format!("/api/sweeps/{id}/points/3")).await;
    assert_eq!(s, 200);
    assert_eq!(
        (
            detail["values"]["radio.loss"].as_f64(),
            detail["values"]["ugv_start"].as_str()
        ),
        (Some(0.5), Some("after_search"))
    );
    let g = &detail["groups"][0];
    assert!(g["teams"]["uav_ugv"]["victims_curve"].is_array());
    assert_eq!(g["teams"]["uav_ugv"]["n"], 2);
    assert_eq!(g["protocol"]["uav_ugv"]["radio"]["loss"], 0.5);
    // Listed under its tag, not under another.
    let (_, tagged) = app.get_json("/api/sweeps?tag=grid%20test").await;
    assert_eq!(tagged["items"][0]["id"], id.as_str());
    let (_, other) = app.get_json("/api/sweeps?tag=other").await;
    assert_eq!(other["items"], json!([]));
    let precision = sweep["precision"].as_array().unwrap();
    assert_eq!(precision.last().unwrap()["seeds"], 2);
}

#[tokio::test]
async fn generator_axes_make_distinct_named_scenarios() {
    let app = spawn_app().await;
    let body = json!({
        "base": {"generator": {"victims": 2}, "time_limit_s": 1.0},
        "axes": {"generator.rocks": {"from": 0, "to": 4, "step": 2}},
        "teams": ["uav_ugv"], "seeds": [0]
    });
    let (s, p) = app.post_json("/api/sweeps/preview", &body).await;
    assert_eq!(s, 200, "{p}");
    let names: Vec<&str> = p["examples"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["scenario"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "generated-s0-r0-v2-a4",
            "generated-s0-r2-v2-a4",
            "generated-s0-r4-v2-a4"
        ]
    );
    let (s, a) = app.post_json("/api/sweeps", &body).await;
    assert_eq!(s, 202, "{a}");
    let sweep = app.wait_sweep(a["id"].as_str().unwrap()).await;
    assert_eq!(sweep["counts"]["finished"], 3, "{}", sweep["counts"]);
    let missions = missions_of(&app, a["id"].as_str().unwrap()).await;
    assert!(missions.iter().all(|m| m["inline_scenario"] == true));
    let mut rocks: Vec<usize> = missions
        .iter()
        .map(|m| m["result"]["scenario"].as_str().unwrap().to_owned())
        .map(|n| {
            n.split("-r")
                .nth(1)
                .unwrap()
                .split('-')
                .next()
                .unwrap()
                .parse()
                .unwrap()
        })
        .collect();
    rocks.sort_unstable();
    assert_eq!(rocks, [0, 2, 4]);

    // On a named scenario's floor, with its number of victims: the issue's own example.
    let body = json!({"base": {"scenario": "scenario-1", "time_limit_s": 300},
        "axes": {"radio.loss": [0.0, 0.2, 0.5], "generator.rocks": {"from": 5, "to": 20, "step": 5}},
        "teams": ["uav_ugv", "slam_ugv"], "seeds": [0, 1, 2]});
    let (s, p) = app.post_json("/api/sweeps/preview", &body).await;
    assert_eq!(s, 200, "{p}");
    assert_eq!(
        (p["point_count"].as_u64(), p["mission_count"].as_u64()),
        (Some(12), Some(72))
    );
    assert_eq!(p["examples"][0]["scenario"], "scenario-1-gen-s0-r5-v3");
}

#[tokio::test]
async fn bad_sweep_bodies_name_the_field() {
    let app = spawn_app().await;
    let base = json!({"scenario": "scenario-1"});
    for (body, field) in [
        (
            json!({"base": base, "axes": {"radio.los": [0.1]}, "count": 1}),
            "axes.radio.los",
        ),
        (
            json!({"base": base, "axes": {"noise": []}, "count": 1}),
            "axes.noise",
        ),
        (
            json!({"base": base, "axes": {"time_limit_s": {"from": 1, "to": 3, "step": 0}}, "count": 1}),
            "axes.time_limit_s.step",
        ),
        (
            json!({"base": base, "axes": {"generator.seed": {"from": 0, "to": 200, "step": 1},
            "generator.rocks": {"from": 0, "to": 100, "step": 1}}, "count": 1}),
            "axes",
        ),
        (
            json!({"base": base, "axes": {"radio.loss": [0.0, 1.5]}, "count": 1}),
            "axes.radio.loss",
        ),
        (
            json!({"base": base, "axes": {"detector": ["frame", "eyes"]}, "count": 1}),
            "axes.detector",
        ),
        (
            json!({"base": {"scenario": "scenario-1", "time_limit_s": -1}, "count": 1}),
            "base.time_limit_s",
        ),
        (
            json!({"base": {"scenario": "nowhere"}, "count": 1}),
            "base.scenario",
        ),
        (
            json!({"base": {"scenario": "scenario-1", "team": "uav_ugv"}, "count": 1}),
            "base.team",
        ),
        (json!({"base": {}, "count": 1}), "base.scenario"),
        (
            json!({"base": base, "axes": {"radio.loss": [0.0, 0.5]}, "count": 30000}),
            "count",
        ),
        (
            json!({"base": base, "count": 2, "until_ci_half_width": 0.1}),
            "max_count",
        ),
        (
            json!({"base": base, "count": 1, "tags": [" padded"]}),
            "tags[0]",
        ),
    ] {
        let (s, e) = app.post_json("/api/sweeps", &body).await;
        assert_eq!(s, 422, "{body}: {e}");
        assert_eq!(e["error"]["field"], field, "{body}: {e}");
    }
    let (_, listed) = app.get_json("/api/sweeps").await;
    assert_eq!(listed["items"], json!([]), "nothing refused was stored");
}

#[tokio::test]
async fn cancel_retry_and_extend_change_exactly_what_they_say() {
    // One worker and real-time pacing is not available to batches: a long time limit
    // keeps the first mission running while the rest wait.
    let app = spawn_app_with(|c| c.workers = 1).await;
    let (s, b) = app
        .post_json(
            "/api/batches",
            &json!({"scenario": "scenario-1", "teams": ["slam_ugv"], "count": 4, "time_limit_s": 1200.0, "tags": ["ctl"]}),
        )
        .await;
    assert_eq!(s, 202, "{b}");
    let id = b["id"].as_str().unwrap().to_string();
    let (s, done) = app
        .post_json(&format!("/api/batches/{id}/cancel"), &json!({}))
        .await;
    assert_eq!(s, 200, "{done}");
    let (cancelled, stopping) = (
        done["cancelled"].as_u64().unwrap(),
        done["stopping"].as_u64().unwrap(),
    );
    assert_eq!(cancelled + stopping, 4, "{done}");
    assert!(stopping <= 1, "one worker runs at most one: {done}");
    let batch = app.wait_batch(&id).await;
    assert_eq!(batch["counts"]["cancelled"], 4, "{}", batch["counts"]);

    // Retry: four new missions, each naming the attempt it replaces; the old stay.
    let (s, r) = app
        .post_json(&format!("/api/batches/{id}/retry"), &json!({}))
        .await;
    assert_eq!((s, r["queued"].as_u64()), (202, Some(4)), "{r}");
    let (_, batch) = app.get_json(&format!("/api/batches/{id}")).await;
    let missions = batch["missions"].as_array().unwrap();
    assert_eq!(missions.len(), 8);
    assert_eq!(
        batch["mission_count"], 4,
        "retried attempts are not counted"
    );
    let old: Vec<&Value> = missions
        .iter()
        .filter(|m| m["retry_of"].is_null())
        .collect();
    let new: Vec<&Value> = missions
        .iter()
        .filter(|m| !m["retry_of"].is_null())
        .collect();
    assert!(old.iter().all(|m| m["status"] == "cancelled"));
    let mut replaced: Vec<&str> = new
        .iter()
        .map(|m| m["retry_of"].as_str().unwrap())
        .collect();
    let mut ids: Vec<&str> = old.iter().map(|m| m["id"].as_str().unwrap()).collect();
    replaced.sort();
    ids.sort();
    assert_eq!(replaced, ids, "each cancelled attempt retried once");
    let (s, again) = app
        .post_json(&format!("/api/batches/{id}/retry"), &json!({}))
        .await;
    assert_eq!(
        (s, again["error"]["code"].as_str()),
        (409, Some("nothing_to_retry")),
        "{again}"
    );
    // Stop the retries too, then extend by two seeds after the largest (3): 4 and 5.
    let (s, _) = app
        .post_json(&format!("/api/batches/{id}/cancel"), &json!({}))
        .await;
    assert_eq!(s, 200);
    app.wait_batch(&id).await;
    let (s, e) = app
        .post_json(&format!("/api/batches/{id}/extend"), &json!({"count": 2}))
        .await;
    assert_eq!(s, 202, "{e}");
    assert_eq!(e["seeds"], json!([4, 5]));
    let (s, e) = app
        .post_json(&format!("/api/batches/{id}/extend"), &json!({"seeds": [1]}))
        .await;
    assert_eq!(
        (s, e["error"]["code"].as_str()),
        (409, Some("seed_taken")),
        "{e}"
    );
    let (_, batch) = app.get_json(&format!("/api/batches/{id}")).await;
    assert_eq!(batch["request"]["seeds"], json!([0, 1, 2, 3, 4, 5]));
    assert_eq!(batch["mission_count"], 6);
    assert_eq!(batch["missions"].as_array().unwrap().len(), 10);
    let (s, _) = app
        .post_json(&format!("/api/batches/{id}/cancel"), &json!({}))
        .await;
    assert_eq!(s, 200);

    // Tags and note replaced, filterable.
    let resp = app
        .client
        .patch(app.url(&format!("/api/batches/{id}")))
        .json(&json!({"tags": ["ctl", "after"], "note": "stopped by hand"}))
        .send()
        .await
        .unwrap();
    assert_eq!(resp.status(), 200);
    let (_, listed) = app.get_json("/api/batches?tag=after").await;
    assert_eq!(listed["items"][0]["note"], "stopped by hand");
    let (_, bad) = app.get_json("/api/batches?tag=").await;
    assert_eq!(bad["error"]["field"], "tag");
}

#[tokio::test]
async fn an_until_sweep_grows_to_its_target_or_its_maximum() {
    let app = spawn_app().await;
    // A small generated floor with one victim and noise on, so that run times vary by
    // seed and the RMST ratio has a real interval.
    let run = |half_width: f64| {
        json!({"base": {"generator": {"arena_size_m": 2.0, "rocks": 0, "victims": 1},
               "time_limit_s": 60.0, "noise": true},
               "count": 2, "until_ci_half_width": half_width, "max_count": 6})
    };
    // An unreachable target: grows by 2 seeds at a time until 6 seeds, then stops.
    let (s, b) = app.post_json("/api/sweeps", &run(1e-12)).await;
    assert_eq!(s, 202, "{b}");
    let id = b["id"].as_str().unwrap().to_string();
    let deadline = tokio::time::Instant::now() + Duration::from_secs(120);
    let batch = loop {
        let (_, batch) = app.get_json(&format!("/api/sweeps/{id}")).await;
        if batch["done"] == true && batch["request"]["seeds"].as_array().unwrap().len() == 6 {
            break batch;
        }
        assert!(
            tokio::time::Instant::now() < deadline,
            "not grown: {}",
            batch["request"]["seeds"]
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    };
    assert_eq!(batch["request"]["seeds"], json!([0, 1, 2, 3, 4, 5]));
    assert_eq!(batch["counts"]["finished"], 12);
    tokio::time::sleep(Duration::from_millis(500)).await;
    let (_, later) = app.get_json(&format!("/api/sweeps/{id}")).await;
    assert_eq!(later["mission_count"], 12, "never past max_count");
    // The precision curve is reported at every step of seeds.
    let seeds: Vec<u64> = later["precision"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["seeds"].as_u64().unwrap())
        .collect();
    assert_eq!(seeds, [2, 3, 4, 5, 6]);

    // A target the first seeds already meet (any finite width): no growth.
    let (s, b) = app.post_json("/api/sweeps", &run(1e9)).await;
    assert_eq!(s, 202, "{b}");
    let id = b["id"].as_str().unwrap().to_string();
    let batch = app.wait_sweep(&id).await;
    tokio::time::sleep(Duration::from_millis(500)).await;
    let (_, later) = app.get_json(&format!("/api/sweeps/{id}")).await;
    let widest = batch["precision"].as_array().unwrap().last().unwrap()["half_width"].clone();
    if widest.is_null() {
        // No RMST ratio yet (a team without a rescue): the batch grows as it must.
        assert!(later["mission_count"].as_u64().unwrap() >= 4);
    } else {
        assert_eq!(later["mission_count"], 4, "target met at once: {widest}");
    }
}

#[tokio::test]
async fn two_scenario_contents_under_one_name_are_never_pooled() {
    let app = spawn_app().await;
    let mut groups_of = BTreeMap::new();
    for source in ["scenario-1", "scenario-2"] {
        let (_, mut spec) = app.get_json(&format!("/api/scenarios/{source}")).await;
        spec["name"] = json!("twin");
        for team in ["uav_ugv", "slam_ugv"] {
            let (s, m) = app
                .post_json(
                    "/api/missions",
                    &json!({"scenario_spec": spec, "team": team, "seed": 1, "time_limit_s": 2.0}),
                )
                .await;
            assert_eq!(s, 202, "{m}");
            app.wait_finished(m["id"].as_str().unwrap()).await;
        }
        groups_of.insert(source, spec);
    }
    let (_, cmp) = app.get_json("/api/comparisons?scenario=twin").await;
    let groups = cmp["groups"].as_array().unwrap();
    assert_eq!(groups.len(), 2, "one group per content: {cmp}");
    assert_ne!(groups[0]["scenario_hash"], groups[1]["scenario_hash"]);
    for g in groups {
        assert_eq!(
            (
                g["teams"]["uav_ugv"]["n"].as_u64(),
                g["teams"]["slam_ugv"]["n"].as_u64()
            ),
            (Some(1), Some(1))
        );
    }
}

/// A sweep may run on layouts and vary their parameters as axes: each point runs every
/// team on each of its layouts with the same seeds, its view is paired over them and names
/// the base scenario, and points with different layout seeds draw different layouts.
#[tokio::test]
async fn a_sweep_varies_the_layouts() {
    let app = spawn_app().await;
    let body = json!({
        "base": {"scenario": "scenario-1", "time_limit_s": 30.0, "layouts": {"count": 2, "rocks": [4, 6]}},
        "axes": {"layouts.seed": [1, 2]},
        "count": 2,
    });
    let (s, accepted) = app.post_json("/api/sweeps", &body).await;
    assert_eq!(s, 202, "{accepted}");
    let id = accepted["id"].as_str().unwrap().to_string();
    assert_eq!(
        accepted["mission_count"],
        2 * 2 * 2 * 2,
        "points × layouts × teams × seeds"
    );
    let sweep = app.wait_sweep(&id).await;
    let missions = missions_of(&app, &id).await;
    assert_eq!(missions.len(), 16);
    let points = sweep["points"].as_array().unwrap();
    assert_eq!(points.len(), 2);
    for p in points {
        assert_eq!(
            p["scenario"], "scenario-1",
            "a point on layouts names their base"
        );
        assert_eq!(p["paired"]["layouts"], 2, "{p}");
        assert_eq!(p["paired"]["pairs"], 4, "2 layouts × 2 seeds");
    }
    // Four distinct layouts (two per layout seed), each run by both teams on both seeds.
    let mut runs: std::collections::BTreeMap<String, usize> = std::collections::BTreeMap::new();
    for m in &missions {
        *runs
            .entry(m["scenario"].as_str().unwrap().to_owned())
            .or_default() += 1;
    }
    assert_eq!(runs.len(), 4, "{runs:?}");
    assert!(runs.values().all(|&n| n == 4), "{runs:?}");
    assert!(
        runs.keys()
            .all(|n| sim_core::scenario::layout_family(n).is_some()),
        "{runs:?}"
    );
    let families: std::collections::BTreeSet<&str> = runs
        .keys()
        .map(|n| sim_core::scenario::layout_family(n).unwrap().1)
        .collect();
    assert_eq!(families.len(), 2, "one family per layout seed");
    // points.csv carries each point's paired section, warnings and verdict.
    let csv = app.get_text(&format!("/api/sweeps/{id}/points.csv")).await;
    let mut rows = csv::Reader::from_reader(csv.as_bytes());
    let header: Vec<String> = rows.headers().unwrap().iter().map(str::to_owned).collect();
    assert!(
        header.join(",").contains(&format!(
            ",{},deadline_s,",
            sar_server::domain::csv::PAIRED_CSV_COLUMNS
        )),
        "{header:?}"
    );
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    for r in rows.records().map(Result::unwrap) {
        assert_eq!((&r[col("pairs")], &r[col("pair_layouts")]), ("4", "2"));
        let point = &points[r[col("point")].parse::<usize>().unwrap()];
        assert_eq!(&r[col("verdict")], point["verdict"].as_str().unwrap_or(""));
    }
    // A bad layouts axis value is refused naming the point's field.
    let (s, err) = app
        .post_json(
            "/api/sweeps",
            &json!({"base": {"scenario": "scenario-1", "layouts": {"count": 2}}, "axes": {"layouts.count": [1, 0]}, "count": 1}),
        )
        .await;
    assert_eq!(s, 422, "{err}");
    assert!(
        err["error"]["field"]
            .as_str()
            .unwrap()
            .contains("layouts.count"),
        "{err}"
    );
}

/// Issue #25: each member of the explorer's options is a sweep axis, set inside the
/// base's `explorer` object (its other members kept) and reaching every point's missions.
#[tokio::test]
async fn an_explorer_option_is_a_sweep_axis() {
    let app = spawn_app().await;
    let body = json!({
        "base": {"scenario": "scenario-1", "time_limit_s": 3.0, "explorer": {"visit": "after_search"}},
        "axes": {"explorer.cell_m": [0.05, 0.1]},
        "teams": ["explorer_ugv"],
        "count": 1
    });
    let (s, a) = app.post_json("/api/sweeps", &body).await;
    assert_eq!(s, 202, "{a}");
    let id = a["id"].as_str().unwrap().to_string();
    let sweep = app.wait_sweep(&id).await;
    assert_eq!(sweep["counts"]["finished"], 2, "{}", sweep["counts"]);
    let mut cells: Vec<(f64, String)> = missions_of(&app, &id)
        .await
        .iter()
        .map(|m| {
            let e = &m["request"]["explorer"];
            (
                e["cell_m"].as_f64().unwrap(),
                e["visit"].as_str().unwrap().to_owned(),
            )
        })
        .collect();
    cells.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert_eq!(
        cells,
        [
            (0.05, "after_search".to_owned()),
            (0.1, "after_search".to_owned())
        ]
    );
}

/// `ugv_controller` is an axis: at each point the ground-only team's robots run the
/// axis's controller (the study's SLAM robot, the explorer), the drone team unchanged, so
/// one sweep compares the drone team with both ground baselines; the drone-guided
/// controller is refused there by name.
#[tokio::test]
async fn the_ground_controller_is_a_sweep_axis() {
    let app = spawn_app().await;
    let body = json!({
        "base": {"scenario": "scenario-1", "time_limit_s": 20.0},
        "axes": {"ugv_controller": ["slam", "explorer"]},
        "teams": ["uav_ugv", "slam_ugv"],
        "count": 1,
    });
    let (s, accepted) = app.post_json("/api/sweeps", &body).await;
    assert_eq!(s, 202, "{accepted}");
    let id = accepted["id"].as_str().unwrap().to_string();
    let sweep = app.wait_sweep(&id).await;
    let points = sweep["points"].as_array().unwrap();
    assert_eq!(points.len(), 2);
    for (p, ground) in points.iter().zip(["slam_ugv", "explorer_ugv"]) {
        assert_eq!(
            p["values"]["ugv_controller"],
            ground.trim_end_matches("_ugv")
        );
        assert_eq!(p["teams"]["slam_ugv"]["n"], 1, "{p}");
    }
    let missions = missions_of(&app, &id).await;
    let teams: std::collections::BTreeSet<&str> = missions
        .iter()
        .map(|m| m["team"].as_str().unwrap())
        .collect();
    assert_eq!(
        teams,
        ["explorer_ugv", "slam_ugv", "uav_ugv"]
            .into_iter()
            .collect(),
        "the drone team at both points, each ground robot at its own"
    );
    let (s, err) = app
        .post_json(
            "/api/sweeps",
            &json!({"base": {"scenario": "scenario-1"}, "axes": {"ugv_controller": ["drone_guided"]}, "count": 1}),
        )
        .await;
    assert_eq!(s, 422, "{err}");
    assert!(
        err["error"]["field"]
            .as_str()
            .unwrap()
            .contains("ugv_controller"),
        "{err}"
    );
    let (s, err) = app
        .post_json(
            "/api/sweeps",
            &json!({"base": {"scenario": "scenario-1", "ugv_controller": "slam"}, "count": 1}),
        )
        .await;
    assert_eq!(
        (s, err["error"]["field"].as_str()),
        (422, Some("base.ugv_controller")),
        "{err}"
    );
}
