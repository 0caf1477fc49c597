//! Site reports on the real app: a small report (scenario-1, three compositions, three
//! layouts, one seed) runs to its end, every composition on the same layouts; its table
//! is ranked, each row's probability within the deadline equals the one recomputed here
//! from its missions' stored results, the cheapest row is the one the rule picks, the
//! verdict leads with the site; a report runs on an imported (stored) site, a generated
//! floor and an inline scenario alike, and an extension adds a seed for every composition
//! on every layout; bad report bodies are refused 422 naming their field.

use std::collections::{BTreeMap, BTreeSet};

use crate::support::spawn_app;

use crate::sites::{data, upload};
use sar_server::domain::stats::deadline::within;
use sar_server::domain::stats::full_rescue;
use serde_json::{Value, json};
use sim_core::MissionResult;

#[tokio::test]
async fn a_small_report_runs_paired_and_its_table_is_ranked_with_a_verdict() {
    let app = spawn_app().await;
    let body = json!({
        "scenario": "scenario-1", "time_limit_s": 40.0, "deadline_s": 30.0, "level": 0.5,
        "compositions": ["explorer_ugv", "uav_ugv", "slam_ugv"],
        "layouts": {"count": 3, "victims": [2, 2], "seed": 1},
        "costs": {"uav": 2, "ugv": 1}, "tags": ["report test"]
    });
    let (s, preview) = app.post_json("/api/reports/preview", &body).await;
    assert_eq!(s, 200, "{preview}");
    assert_eq!(preview["mission_count"], 9);
    assert_eq!(preview["site"]["victims"], json!([2, 2]));
    let (s, accepted) = app.post_json("/api/reports", &body).await;
    assert_eq!(s, 202, "{accepted}");
    let id = accepted["id"].as_str().unwrap().to_string();
    let report = app.wait_done(&format!("/api/reports/{id}")).await;
    assert_eq!(report["counts"]["finished"], 9, "{}", report["counts"]);
    assert_eq!(report["site"]["name"], "scenario-1");
    assert_eq!(report["site"]["layouts"], 3);
    assert_eq!(report["deadline_s"], 30.0);

    // Paired: every composition ran the same three layouts.
    let (_, list) = app
        .get_json(&format!("/api/missions?batch={id}&limit=100"))
        .await;
    let missions = list["missions"].as_array().unwrap();
    let mut floors: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut runs: BTreeMap<String, Vec<MissionResult>> = BTreeMap::new();
    for m in missions {
        let team = m["request"]["team"].as_str().unwrap().to_owned();
        floors
            .entry(team.clone())
            .or_default()
            .insert(m["request"]["scenario"].as_str().unwrap().to_owned());
        runs.entry(team)
            .or_default()
            .push(serde_json::from_value(m["result"].clone()).unwrap());
    }
    assert_eq!(floors.len(), 3);
    let first = floors.values().next().unwrap().clone();
    assert_eq!(first.len(), 3, "{first:?}");
    assert!(floors.values().all(|f| *f == first), "{floors:?}");

    // Each row's probability within the deadline, recomputed from the stored results.
    let table = report["table"].as_array().unwrap();
    assert_eq!(table.len(), 3);
    for row in table {
        let team = row["team"].as_str().unwrap();
        let obs: Vec<_> = runs[team].iter().map(full_rescue).collect();
        let w = within(&obs, 30.0).unwrap();
        assert_eq!(row["n"], 3, "{row}");
        assert_eq!(row["within_deadline"]["done"], w.done, "{team}");
        assert!(
            (row["within_deadline"]["probability"].as_f64().unwrap() - w.probability).abs() < 1e-12
        );
        assert_eq!(row["meets_level"], w.probability >= 0.5, "{row}");
        let cost = row["uavs"].as_f64().unwrap() * 2.0 + row["ugvs"].as_f64().unwrap();
        assert_eq!(row["cost"].as_f64(), Some(cost), "{row}");
    }
    // Ranked: probability descending, then RMST ascending.
    let key = |r: &Value| {
        (
            -r["within_deadline"]["probability"].as_f64().unwrap(),
            r["rmst_s"].as_f64().unwrap(),
        )
    };
    for pair in table.windows(2) {
        assert!(key(&pair[0]) <= key(&pair[1]), "{pair:?}");
    }
    // The cheapest meeting the level, ties by rank.
    let pick = table
        .iter()
        .filter(|r| r["meets_level"] == true)
        .min_by(|a, b| {
            a["cost"]
                .as_f64()
                .unwrap()
                .total_cmp(&b["cost"].as_f64().unwrap())
        })
        .map(|r| r["team"].clone())
        .unwrap_or(Value::Null);
    assert_eq!(report["cheapest"], pick, "{report}");
    let verdict = report["verdict"].as_str().unwrap();
    assert!(
        verdict.starts_with("On scenario-1 (4 × 4 m), "),
        "{verdict}"
    );
    assert!(verdict.contains("within 30 s"), "{verdict}");
    assert_eq!(report["curves"].as_array().unwrap().len(), 3);
    let codes: Vec<&str> = report["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["code"].as_str().unwrap())
        .collect();
    assert!(codes.contains(&"few_layouts"), "{codes:?}");

    // Listed newest first, and known only under its own kind.
    let (_, reports) = app.get_json("/api/reports?tag=report%20test").await;
    assert_eq!(reports["items"][0]["id"], id.as_str());
    assert_eq!(reports["items"][0]["kind"], "report");
    let (s, e) = app.get_json(&format!("/api/batches/{id}")).await;
    assert_eq!(s, 404, "{e}");
    // The site picture is a layout the missions ran.
    let (s, site) = app.get_json(&format!("/api/reports/{id}/site")).await;
    assert_eq!(s, 200, "{site}");
    assert!(
        first.contains(site["scenario"]["name"].as_str().unwrap()),
        "{site}"
    );
}

#[tokio::test]
async fn bad_report_bodies_are_refused_naming_the_field() {
    let app = spawn_app().await;
    let with = |extra: Value| {
        let mut b = json!({"scenario": "scenario-1", "time_limit_s": 60.0,
            "compositions": ["uav_ugv", "explorer_ugv"], "layouts": {"count": 2}});
        for (k, v) in extra.as_object().unwrap() {
            b[k] = v.clone();
        }
        b
    };
    for (body, field) in [
        (with(json!({"compositions": []})), "compositions"),
        (
            with(json!({"compositions": ["uav_ugv", {"uavs": 5, "ugvs": 1}]})),
            "compositions[1]",
        ),
        (
            with(json!({"compositions": ["uav_ugv", "uav_ugv"]})),
            "compositions[1]",
        ),
        (with(json!({"deadline_s": 0})), "deadline_s"),
        (with(json!({"deadline_s": -1})), "deadline_s"),
        (with(json!({"deadline_s": 61})), "deadline_s"),
        (with(json!({"level": 0})), "level"),
        (with(json!({"level": 1})), "level"),
        (with(json!({"costs": {"uav": -1}})), "costs.uav"),
        (with(json!({"costs": {"ugv": -0.5}})), "costs.ugv"),
        (with(json!({"seeds": []})), "seeds"),
        (with(json!({"layouts": {"count": 0}})), "layouts.count"),
        (with(json!({"time_limit_s": -1})), "time_limit_s"),
        (with(json!({"scenario": "nowhere"})), "scenario"),
        (with(json!({"team": "uav_ugv"})), "team"),
        (with(json!({"bogus": 1})), "bogus"),
        (json!({"layouts": {"count": 2}}), "scenario"),
    ] {
        let (s, e) = app.post_json("/api/reports", &body).await;
        assert_eq!(s, 422, "{body}: {e}");
        let got = e["error"]["field"].as_str().unwrap_or_default();
        assert!(got.starts_with(field), "{body}: {field} expected, got {e}");
    }
    let (_, none) = app.get_json("/api/reports").await;
    assert_eq!(none["items"], json!([]), "nothing refused was queued");
}

#[tokio::test]
async fn a_report_runs_on_an_imported_site_a_generated_floor_and_an_inline_scenario() {
    let app = spawn_app().await;
    let (s, site) = upload(
        &app,
        &[("room.map", data("movingai/room-64-64-8.map"))],
        &[("victims", "2"), ("seed", "3"), ("name", "room")],
    )
    .await;
    assert_eq!(s, 201, "{site}");
    let (_, room) = app.get_json("/api/scenarios/room").await;
    let inline = {
        let (_, s1) = app.get_json("/api/scenarios/scenario-1").await;
        let mut s = s1.get("scenario").cloned().unwrap_or(s1);
        s["name"] = json!("inline-site");
        s
    };
    for (site, name, arena) in [
        (
            json!({"scenario": "room"}),
            "room",
            room["arena"]["size"].clone(),
        ),
        (
            json!({"generator": {"seed": 2, "rocks": 3, "victims": 2, "arena_size_m": 6}}),
            "generated-s2-r3-v2-a6",
            json!([6.0, 6.0]),
        ),
        (
            json!({"scenario_spec": inline}),
            "inline-site",
            json!([4.0, 4.0]),
        ),
    ] {
        let mut body = json!({"time_limit_s": 5.0, "compositions": ["uav_ugv", "explorer_ugv"],
            "layouts": {"count": 2, "rocks": [0, 1], "victims": [2, 2]}});
        for (k, v) in site.as_object().unwrap() {
            body[k] = v.clone();
        }
        let (s, accepted) = app.post_json("/api/reports", &body).await;
        assert_eq!(s, 202, "{name}: {accepted}");
        assert_eq!(accepted["mission_count"], 4, "{name}");
        let id = accepted["id"].as_str().unwrap().to_string();
        let report = app.wait_done(&format!("/api/reports/{id}")).await;
        assert_eq!(
            report["counts"]["finished"], 4,
            "{name}: {}",
            report["counts"]
        );
        assert_eq!(report["site"]["name"], name, "{report}");
        assert_eq!(report["site"]["arena_m"], arena, "{name}");
        assert!(
            report["verdict"]
                .as_str()
                .unwrap()
                .starts_with(&format!("On {name} (")),
            "{}",
            report["verdict"]
        );
        let (s, pic) = app.get_json(&format!("/api/reports/{id}/site")).await;
        assert_eq!(s, 200, "{pic}");
        let (base, _) =
            sim_core::scenario::layout_family(pic["scenario"]["name"].as_str().unwrap())
                .expect("a layout's name");
        assert_eq!(base, name);
    }
    // An extension: one more seed for every composition on every layout, the table
    // then counting both seeds.
    let (_, list) = app.get_json("/api/reports").await;
    let id = list["items"][0]["id"].as_str().unwrap().to_string();
    let (s, q) = app
        .post_json(&format!("/api/reports/{id}/extend"), &json!({"count": 1}))
        .await;
    assert_eq!(s, 202, "{q}");
    assert_eq!(
        (q["queued"].as_u64(), q["seeds"].clone()),
        (Some(4), json!([1]))
    );
    let report = app.wait_done(&format!("/api/reports/{id}")).await;
    assert_eq!(report["request"]["seeds"], json!([0, 1]));
    assert!(
        report["table"]
            .as_array()
            .unwrap()
            .iter()
            .all(|r| r["n"] == 4),
        "{report}"
    );
}
