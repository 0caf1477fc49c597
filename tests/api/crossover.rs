//! The crossover and the deadline view of a sweep (issue 36), on the real app: a small real
//! sweep along arena side reports where the drone team's paired RMST ratio crosses 1 (or
//! says in words and codes why no single crossing exists), each team's probability of
//! reaching everyone within the deadline, the same in `points.csv`; bad requests are
//! refused naming their field.

use crate::support::spawn_app;
use serde_json::{Value, json};

/// Layouts at the study's clutter on square floors of 4, 8 and 12 m, the drone team
/// against the exploring ground robot, one seed per layout, no frames recorded.
fn along_arena_side() -> Value {
    json!({"base": {"scenario": "scenario-1", "time_limit_s": 900.0, "frame_rate_hz": 0.0,
                    "layouts": {"count": 3, "rocks_per_m2": 0.3, "victims": [2, 2], "seed": 7}},
           "axes": {"layouts.arena_size_m": [4.0, 8.0, 12.0]},
           "teams": ["uav_ugv", "explorer_ugv"], "seeds": [0], "deadline_s": 600.0})
}

#[tokio::test]
async fn a_sweep_along_arena_side_reports_its_crossover_and_the_deadline_view() {
    let app = spawn_app().await;
    let (s, accepted) = app.post_json("/api/sweeps", &along_arena_side()).await;
    assert_eq!(s, 202, "{accepted}");
    assert_eq!(accepted["request"]["deadline_s"], 600.0);
    let id = accepted["id"].as_str().unwrap().to_owned();
    let sweep = app.wait_sweep(&id).await;
    let all = sweep["crossovers"].as_array().unwrap();
    assert_eq!(all.len(), 1, "{all:?}");
    let c = &all[0];
    assert_eq!(
        (
            &c["axis"],
            &c["team"],
            &c["reference"],
            &c["first"],
            &c["second"]
        ),
        (
            &json!("layouts.arena_size_m"),
            &json!("explorer_ugv"),
            &json!("uav_ugv"),
            &json!("uav_ugv"),
            &json!("explorer_ugv")
        )
    );
    assert_eq!(c["deadline_s"], 600.0);
    let pts = c["points"].as_array().unwrap();
    assert_eq!(
        pts.iter()
            .map(|p| p["x"].as_f64().unwrap())
            .collect::<Vec<_>>(),
        [4.0, 8.0, 12.0]
    );
    // Each axis value's ratio is the point's own paired ratio (one point per value here).
    for (p, point) in pts.iter().zip(sweep["points"].as_array().unwrap()) {
        assert_eq!(
            (p["pairs"].as_u64(), p["layouts"].as_u64()),
            (Some(3), Some(3)),
            "{p}"
        );
        let paired = &point["comparisons"][0]["paired"];
        assert_eq!(p["ratio"], paired["ratio"], "{p} vs {paired}");
        for (side, team) in [
            ("first_within", "uav_ugv"),
            ("second_within", "explorer_ugv"),
        ] {
            let w = &p[side];
            assert_eq!(w["deadline_s"], 600.0, "{w}");
            assert_eq!(w, &point["teams"][team]["within_deadline"], "{team}");
            let (n, done) = (w["n"].as_u64().unwrap(), w["done"].as_u64().unwrap());
            assert_eq!(n, 3);
            // Every run's limit (900 s) is after the deadline: the estimate is the count's.
            assert_eq!(w["beyond_limits"], false);
            assert!((w["probability"].as_f64().unwrap() - done as f64 / n as f64).abs() < 1e-12);
            let ci = w["ci95"].as_array().unwrap();
            assert!(ci[0].as_f64().unwrap() <= w["probability"].as_f64().unwrap());
        }
    }
    // One crossing is located with its interval and direction; otherwise the words say why.
    let r = &c["rmst_ratio"];
    let sentence = c["sentence"].as_str().unwrap();
    let codes: Vec<&str> = c["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["code"].as_str().unwrap())
        .collect();
    let share = r["no_crossing_share"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&share), "{r}");
    match r["value"].as_f64() {
        Some(v) => {
            assert!((4.0..=12.0).contains(&v), "{r}");
            assert!(r["direction"].is_string(), "{r}");
            assert!(
                sentence.contains("faster than the ground team (explorer_ugv)"),
                "{sentence}"
            );
            assert!(sentence.contains("arena side"), "{sentence}");
        }
        None => assert!(
            codes.contains(&"no_crossover") || codes.contains(&"several_crossovers"),
            "{codes:?}: {sentence}"
        ),
    }
    // points.csv: the deadline view per row, the crossover of the row's comparison.
    let csv = app.get_text(&format!("/api/sweeps/{id}/points.csv")).await;
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("{name} in {header:?}"))
    };
    let rows: Vec<Vec<String>> = lines
        .map(|l| {
            csv::ReaderBuilder::new()
                .has_headers(false)
                .from_reader(l.as_bytes())
                .records()
                .next()
                .unwrap()
                .unwrap()
                .iter()
                .map(str::to_owned)
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 6);
    for row in &rows {
        assert_eq!(row[col("deadline_s")], "600");
        assert_eq!(row[col("crossover_axis")], "layouts.arena_size_m");
        assert_eq!(
            row[col("crossover_value")],
            r["value"].as_f64().map_or(String::new(), |v| v.to_string())
        );
        let p: f64 = row[col("p_within_deadline")].parse().unwrap();
        assert!((0.0..=1.0).contains(&p));
    }
}

#[tokio::test]
async fn bad_deadline_and_crossover_axis_are_refused_naming_the_field() {
    let app = spawn_app().await;
    let with = |k: &str, v: Value| {
        let mut b = along_arena_side();
        b[k] = v;
        b
    };
    let scenario_axis = json!({"base": {"time_limit_s": 60.0},
        "axes": {"scenario": ["scenario-1", "scenario-2"]}, "seeds": [0],
        "crossover_axis": "scenario"});
    let one_point = {
        let mut b = with("crossover_axis", json!("layouts.arena_size_m"));
        b["axes"] = json!({"layouts.arena_size_m": [4.0]});
        b
    };
    let seed_axis = {
        let mut b = with("crossover_axis", json!("layouts.seed"));
        b["axes"] = json!({"layouts.arena_size_m": [4.0, 8.0], "layouts.seed": [1, 2]});
        b
    };
    for (body, field, words) in [
        (with("deadline_s", json!(0.0)), "deadline_s", "> 0"),
        (with("deadline_s", json!(-5.0)), "deadline_s", "> 0"),
        (
            with("deadline_s", json!(901.0)),
            "deadline_s",
            "time limit (900 s)",
        ),
        (
            with("crossover_axis", json!("radio.loss")),
            "crossover_axis",
            "not an axis",
        ),
        (scenario_axis, "crossover_axis", "not a numeric axis"),
        (one_point, "crossover_axis", "one value"),
        (seed_axis, "crossover_axis", "layout seed"),
    ] {
        for path in ["/api/sweeps/preview", "/api/sweeps"] {
            let (s, b) = app.post_json(path, &body).await;
            assert_eq!(s, 422, "{path} {body}: {b}");
            assert_eq!(b["error"]["field"], field, "{b}");
            let m = b["error"]["message"].as_str().unwrap();
            assert!(m.contains(words), "{m}");
        }
    }
    // Nothing was queued.
    let (_, list) = app.get_json("/api/sweeps").await;
    assert_eq!(list["items"].as_array().map(Vec::len), Some(0), "{list}");
}
