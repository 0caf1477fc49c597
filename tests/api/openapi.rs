//! `openapi.yaml` is exact: every documented route exists and is exercised here, every
//! answer's status is documented for its operation, and every JSON body (including each
//! WebSocket message) validates against the documented schema with `jsonschema`.
use std::collections::BTreeSet;
use std::sync::Mutex;
use std::time::Duration;

use crate::support::{TestApp, spawn_app};
use futures::StreamExt;
use serde_json::{Value, json};
use tokio_tungstenite::tungstenite::Message;

struct Contract {
    doc: Value,
    seen: Mutex<BTreeSet<(String, String)>>,
}

impl Contract {
    fn load() -> Self {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../openapi.yaml");
        let text = std::fs::read_to_string(path).expect("openapi.yaml");
        let doc: Value = yaml_serde::from_str(&text).expect("openapi.yaml is YAML");
        assert_eq!(doc["openapi"], "3.1.0");
        Self {
            doc,
            seen: Mutex::new(BTreeSet::new()),
        }
    }

    fn operations(&self) -> BTreeSet<(String, String)> {
        let mut ops = BTreeSet::new();
        for (path, item) in self.doc["paths"].as_object().unwrap() {
            for method in item.as_object().unwrap().keys() {
                ops.insert((path.clone(), method.clone()));
            }
        }
        ops
    }

    fn validate_against(&self, schema: &Value, body: &Value, what: &str) {
        let root = json!({
            "$schema": "https://json-schema.org/draft/2020-12/schema",
            "components": self.doc["components"],
            "allOf": [schema],
        });
        let validator = jsonschema::validator_for(&root).expect("schema compiles");
        let errors: Vec<String> = validator
            .iter_errors(body)
            .map(|e| format!("{} at {}", e, e.instance_path()))
            .collect();
        assert!(
            errors.is_empty(),
            "{what}: body does not match the contract:\n{}\n{body:#}",
            errors.join("\n")
        );
    }

    /// Check one answer: documented status, content type, and JSON body schema.
    fn check(&self, path: &str, method: &str, status: u16, content_type: &str, body: &[u8]) {
        self.seen
            .lock()
            .unwrap()
            .insert((path.to_string(), method.to_string()));
        let op = &self.doc["paths"][path][method];
        assert!(op.is_object(), "{method} {path} is not in openapi.yaml");
        let resp = &op["responses"][status.to_string()];
        assert!(
            resp.is_object(),
            "{method} {path} answered {status}, which is not documented"
        );
        let resp = match resp["$ref"].as_str() {
            Some(r) => &self.doc["components"]["responses"][r.rsplit('/').next().unwrap()],
            None => resp,
        };
        let mime = content_type.split(';').next().unwrap().trim();
        let media = &resp["content"][mime];
        assert!(
            media.is_object(),
            "{method} {path} {status}: content type {mime} not documented"
        );
        if mime == "application/json" {
            let v: Value = serde_json::from_slice(body).expect("JSON body");
            self.validate_against(&media["schema"], &v, &format!("{method} {path} {status}"));
        }
    }

    /// Send a request, check the answer, return (status, JSON or Null, headers).
    async fn call(
        &self,
        app: &TestApp,
        method: &str,
        template: &str,
        path: &str,
        body: Option<&Value>,
    ) -> (u16, Value) {
        let url = app.url(path);
        let req = match method {
            "get" => app.client.get(url),
            "post" => app.client.post(url),
            "patch" => app.client.patch(url),
            _ => unreachable!(),
        };
        let req = match body {
            Some(b) => req.json(b),
            None => req,
        };
        let resp = req.send().await.expect("request");
        let status = resp.status().as_u16();
        let ct = resp
            .headers()
            .get("content-type")
            .map(|v| v.to_str().unwrap().to_string())
            .unwrap_or_default();
        let bytes = resp.bytes().await.unwrap();
        self.check(template, method, status, &ct, &bytes);
        (
            status,
            serde_json::from_slice(&bytes).unwrap_or(Value::Null),
        )
    }
}

#[tokio::test]
async fn every_route_exists_and_every_answer_matches_the_contract() {
    let c = Contract::load();
    let app = spawn_app().await;

    // Scenarios.
    let (s, list) = c
        .call(&app, "get", "/api/scenarios", "/api/scenarios", None)
        .await;
    assert_eq!(s, 200);
    assert!(list["scenarios"].as_array().unwrap().len() >= 2);
    let (s, mut spec) = c
        .call(
            &app,
            "get",
            "/api/scenarios/{name}",
            "/api/scenarios/scenario-1",
            None,
        )
        .await;
    assert_eq!(s, 200);
    spec["name"] = json!("contract-arena");
    let (s, _) = c
        .call(
            &app,
            "post",
            "/api/scenarios",
            "/api/scenarios",
            Some(&spec),
        )
        .await;
    assert_eq!(s, 201);
    let (s, _) = c
        .call(
            &app,
            "post",
            "/api/scenarios",
            "/api/scenarios",
            Some(&spec),
        )
        .await;
    assert_eq!(s, 409);
    let (s, _) = c
        .call(
            &app,
            "get",
            "/api/scenarios/{name}",
            "/api/scenarios/none-such",
            None,
        )
        .await;
    assert_eq!(s, 404);
    // A generated floor as a scenario, and its bounds named.
    let (s, g) = c
        .call(
            &app,
            "post",
            "/api/generator",
            "/api/generator",
            Some(&json!({"arena_size_m": 12.0, "rocks": 20, "victims": 3})),
        )
        .await;
    assert_eq!(
        (s, g["name"].as_str()),
        (200, Some("generated-s0-r20-v3-a12")),
        "{g}"
    );
    let (s, e) = c
        .call(
            &app,
            "post",
            "/api/generator",
            "/api/generator",
            Some(&json!({"arena_size_m": 500.0})),
        )
        .await;
    assert_eq!(
        (s, e["error"]["field"].as_str()),
        (422, Some("arena_size_m")),
        "{e}"
    );

    // Missions: both teams, one inline scenario.
    let mut ids = Vec::new();
    for body in [
        json!({"scenario": "scenario-1", "team": "uav_ugv", "seed": 1, "time_limit_s": 1.5}),
        json!({"scenario": "scenario-2", "team": "slam_ugv", "seed": 2, "time_limit_s": 1.5, "detector": "supervisor", "radio": {"loss": 0.1}}),
        json!({"scenario_spec": spec, "team": "uav_ugv", "time_limit_s": 1.0, "pace": 100.0}),
    ] {
        let (s, m) = c
            .call(&app, "post", "/api/missions", "/api/missions", Some(&body))
            .await;
        assert_eq!(s, 202, "{m}");
        ids.push(m["id"].as_str().unwrap().to_string());
    }
    for id in &ids {
        app.wait_finished(id).await;
        let (s, m) = c
            .call(
                &app,
                "get",
                "/api/missions/{id}",
                &format!("/api/missions/{id}"),
                None,
            )
            .await;
        assert_eq!(s, 200);
        assert_eq!(m["status"], "finished");
        // The routes under a finished mission, each against the contract.
        for (method, suffix, want) in [
            ("get", "frames", 200),
            ("get", "events", 200),
            ("get", "recording.mcap", 200),
            ("post", "cancel", 409),
        ] {
            let (s, _) = c
                .call(
                    &app,
                    method,
                    &format!("/api/missions/{{id}}/{suffix}"),
                    &format!("/api/missions/{id}/{suffix}"),
                    None,
                )
                .await;
            assert_eq!(s, want, "{method} …/{suffix}");
        }
    }
    let (s, page) = c
        .call(&app, "get", "/api/missions", "/api/missions?limit=2", None)
        .await;
    assert_eq!(s, 200);
    let next = page["next"].as_str().unwrap().to_string();
    let (s, _) = c
        .call(
            &app,
            "get",
            "/api/missions",
            &format!("/api/missions?limit=2&next={next}"),
            None,
        )
        .await;
    assert_eq!(s, 200);
    let (s, _) = c
        .call(
            &app,
            "get",
            "/api/missions.csv",
            "/api/missions.csv?team=uav_ugv",
            None,
        )
        .await;
    assert_eq!(s, 200);

    // A mission watched live: every WebSocket message matches the documented union.
    let (s, m) = c
        .call(
            &app,
            "post",
            "/api/missions",
            "/api/missions",
            Some(&json!({"scenario": "scenario-1", "team": "slam_ugv", "seed": 4, "time_limit_s": 2.0, "pace": 10.0})),
        )
        .await;
    assert_eq!(s, 202);
    let live_id = m["id"].as_str().unwrap().to_string();
    let (mut ws, resp) =
        tokio_tungstenite::connect_async(app.ws_url(&format!("/api/missions/{live_id}/live")))
            .await
            .unwrap();
    assert_eq!(resp.status().as_u16(), 101);
    assert!(c.doc["paths"]["/api/missions/{id}/live"]["get"]["responses"]["101"].is_object());
    let live_schema = c.doc["paths"]["/api/missions/{id}/live"]["get"]["responses"]["101"]["content"]
        ["application/json"]["schema"]
        .clone();
    let mut kinds = Vec::new();
    loop {
        let msg = tokio::time::timeout(Duration::from_secs(60), ws.next())
            .await
            .expect("live message in time");
        match msg {
            Some(Ok(Message::Text(t))) => {
                let v: Value = serde_json::from_str(t.as_str()).unwrap();
                c.validate_against(&live_schema, &v, "live message");
                kinds.push(v["type"].as_str().unwrap().to_string());
            }
            Some(Ok(Message::Close(_))) | None | Some(Err(_)) => break,
            Some(Ok(_)) => {}
        }
    }
    assert_eq!(kinds.first().map(String::as_str), Some("snapshot"));
    assert_eq!(kinds.last().map(String::as_str), Some("result"));
    let (s, _) = c
        .call(
            &app,
            "get",
            "/api/missions/{id}/live",
            &format!("/api/missions/{live_id}/live"),
            None,
        )
        .await;
    assert_eq!(s, 400);

    // Batches and comparisons.
    let (s, b) = c
        .call(
            &app,
            "post",
            "/api/batches",
            "/api/batches",
            Some(&json!({"scenarios": ["scenario-1", "contract-arena"], "seeds": [5, 6], "time_limit_s": 1.0,
                "teams": ["uav_ugv", "slam_ugv", {"uavs": 2, "ugvs": 2}]})),
        )
        .await;
    assert_eq!(s, 202, "{b}");
    let bid = b["id"].as_str().unwrap().to_string();
    app.wait_batch(&bid).await;
    let (s, view) = c
        .call(
            &app,
            "get",
            "/api/batches/{id}",
            &format!("/api/batches/{bid}"),
            None,
        )
        .await;
    assert_eq!(s, 200);
    // A batch over compositions: its team sizes, and a team of several's missions, in the
    // contract too.
    assert_eq!(
        view["team_sizes"].as_array().map(Vec::len),
        Some(2),
        "{view}"
    );
    let several = view["missions"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["team"] == "2uav_2ugv")
        .expect("a 2uav_2ugv mission");
    let sid = several["id"].as_str().unwrap();
    for (op, path) in [
        ("/api/missions/{id}", format!("/api/missions/{sid}")),
        (
            "/api/missions/{id}/frames",
            format!("/api/missions/{sid}/frames"),
        ),
        (
            "/api/missions/{id}/events",
            format!("/api/missions/{sid}/events"),
        ),
    ] {
        let (s, _) = c.call(&app, "get", op, &path, None).await;
        assert_eq!(s, 200, "{path}");
    }
    let (s, cmp) = c
        .call(&app, "get", "/api/comparisons", "/api/comparisons", None)
        .await;
    assert_eq!(s, 200);
    assert!(!cmp["groups"].as_array().unwrap().is_empty());
    let (s, _) = c
        .call(
            &app,
            "get",
            "/api/comparisons.csv",
            &format!("/api/comparisons.csv?batch={bid}"),
            None,
        )
        .await;
    assert_eq!(s, 200);

    // Batch control and listing.
    let bpath = format!("/api/batches/{bid}");
    for (method, template, path, body, want) in [
        (
            "get",
            "/api/batches",
            "/api/batches?tag=contract".to_string(),
            None,
            200,
        ),
        (
            "patch",
            "/api/batches/{id}",
            bpath.clone(),
            Some(json!({"tags": ["contract"], "note": "n"})),
            200,
        ),
        (
            "patch",
            "/api/batches/{id}",
            bpath.clone(),
            Some(json!({})),
            422,
        ),
        (
            "get",
            "/api/batches/{id}/layouts/{index}",
            format!("{bpath}/layouts/0"),
            None,
            404,
        ),
        (
            "post",
            "/api/batches/{id}/retry",
            format!("{bpath}/retry"),
            None,
            409,
        ),
        (
            "post",
            "/api/batches/{id}/extend",
            format!("{bpath}/extend"),
            Some(json!({"count": 1})),
            202,
        ),
        (
            "post",
            "/api/batches/{id}/extend",
            format!("{bpath}/extend"),
            Some(json!({"seeds": [5]})),
            409,
        ),
        (
            "post",
            "/api/batches/{id}/cancel",
            format!("{bpath}/cancel"),
            None,
            200,
        ),
    ] {
        let (s, e) = c.call(&app, method, template, &path, body.as_ref()).await;
        assert_eq!(s, want, "{method} {path}: {e}");
    }
    let (_, listed) = app.get_json("/api/batches?tag=contract").await;
    assert_eq!(listed["items"].as_array().unwrap().len(), 1, "{listed}");

    // Sweeps.
    let sweep = json!({"base": {"scenario": "scenario-1", "time_limit_s": 1.0},
        "axes": {"radio.loss": [0.0, 0.5]}, "seeds": [1], "tags": ["s"]});
    let (s, p) = c
        .call(
            &app,
            "post",
            "/api/sweeps/preview",
            "/api/sweeps/preview",
            Some(&sweep),
        )
        .await;
    assert_eq!((s, p["mission_count"].as_u64()), (200, Some(4)), "{p}");
    let (s, sw) = c
        .call(&app, "post", "/api/sweeps", "/api/sweeps", Some(&sweep))
        .await;
    assert_eq!(s, 202, "{sw}");
    let sid = sw["id"].as_str().unwrap().to_string();
    app.wait_sweep(&sid).await;
    let spath = format!("/api/sweeps/{sid}");
    for (method, template, path, body, want) in [
        (
            "get",
            "/api/sweeps",
            "/api/sweeps?tag=s".to_string(),
            None,
            200,
        ),
        ("get", "/api/sweeps/{id}", spath.clone(), None, 200),
        (
            "get",
            "/api/sweeps/{id}/points.csv",
            format!("{spath}/points.csv"),
            None,
            200,
        ),
        (
            "get",
            "/api/sweeps/{id}/points/{index}",
            format!("{spath}/points/1"),
            None,
            200,
        ),
        (
            "get",
            "/api/sweeps/{id}/points/{index}",
            format!("{spath}/points/2"),
            None,
            404,
        ),
        (
            "patch",
            "/api/sweeps/{id}",
            spath.clone(),
            Some(json!({"note": "looked at"})),
            200,
        ),
        (
            "post",
            "/api/sweeps/{id}/retry",
            format!("{spath}/retry"),
            None,
            409,
        ),
        (
            "post",
            "/api/sweeps/{id}/extend",
            format!("{spath}/extend"),
            Some(json!({"count": 1})),
            202,
        ),
        (
            "post",
            "/api/sweeps/{id}/cancel",
            format!("{spath}/cancel"),
            None,
            200,
        ),
        (
            "get",
            "/api/batches/{id}",
            format!("/api/batches/{sid}"),
            None,
            404,
        ),
        (
            "get",
            "/api/sweeps/{id}",
            format!("/api/sweeps/{bid}"),
            None,
            404,
        ),
        (
            "post",
            "/api/sweeps",
            "/api/sweeps".to_string(),
            Some(json!({"base": {"scenario": "scenario-1"}, "axes": {"bogus": [1]}, "count": 1})),
            422,
        ),
    ] {
        let (s, e) = c.call(&app, method, template, &path, body.as_ref()).await;
        assert_eq!(s, want, "{method} {path}: {e}");
    }

    // Site reports.
    let report = json!({"scenario": "scenario-1", "time_limit_s": 1.0,
        "compositions": ["uav_ugv", "explorer_ugv"], "layouts": {"count": 2, "seed": 1},
        "tags": ["r"]});
    let (s, p) = c
        .call(
            &app,
            "post",
            "/api/reports/preview",
            "/api/reports/preview",
            Some(&report),
        )
        .await;
    assert_eq!((s, p["mission_count"].as_u64()), (200, Some(4)), "{p}");
    let (s, rep) = c
        .call(&app, "post", "/api/reports", "/api/reports", Some(&report))
        .await;
    assert_eq!(s, 202, "{rep}");
    let rid = rep["id"].as_str().unwrap().to_string();
    app.wait_done(&format!("/api/reports/{rid}")).await;
    let rpath = format!("/api/reports/{rid}");
    for (method, template, path, body, want) in [
        (
            "get",
            "/api/reports",
            "/api/reports?tag=r".to_string(),
            None,
            200,
        ),
        ("get", "/api/reports/{id}", rpath.clone(), None, 200),
        (
            "get",
            "/api/reports/{id}/site",
            format!("{rpath}/site"),
            None,
            200,
        ),
        (
            "patch",
            "/api/reports/{id}",
            rpath.clone(),
            Some(json!({"note": "read"})),
            200,
        ),
        (
            "post",
            "/api/reports/{id}/retry",
            format!("{rpath}/retry"),
            None,
            409,
        ),
        (
            "post",
            "/api/reports/{id}/extend",
            format!("{rpath}/extend"),
            Some(json!({"count": 1})),
            202,
        ),
        (
            "post",
            "/api/reports/{id}/cancel",
            format!("{rpath}/cancel"),
            None,
            200,
        ),
        (
            "get",
            "/api/reports/{id}",
            format!("/api/reports/{sid}"),
            None,
            404,
        ),
        (
            "post",
            "/api/reports",
            "/api/reports".to_string(),
            Some(json!({"scenario": "scenario-1", "level": 1.5})),
            422,
        ),
    ] {
        let (s, e) = c.call(&app, method, template, &path, body.as_ref()).await;
        assert_eq!(s, want, "{method} {path}: {e}");
    }

    // Operations.
    for path in ["/healthz", "/metrics", "/openapi.yaml"] {
        let (s, _) = c.call(&app, "get", path, path, None).await;
        assert_eq!(s, 200);
    }

    // Documented errors keep the Error schema.
    let zero = "/api/missions/00000000-0000-0000-0000-000000000000";
    for (method, template, path, body, status) in [
        (
            "get",
            "/api/missions",
            "/api/missions?limit=0".to_string(),
            None,
            400,
        ),
        ("get", "/api/missions/{id}", zero.to_string(), None, 404),
        (
            "get",
            "/api/missions/{id}",
            "/api/missions/nope".to_string(),
            None,
            400,
        ),
        (
            "get",
            "/api/missions/{id}/frames",
            format!("{zero}/frames"),
            None,
            404,
        ),
        (
            "get",
            "/api/missions/{id}/events",
            format!("{zero}/events"),
            None,
            404,
        ),
        (
            "get",
            "/api/missions/{id}/recording.mcap",
            format!("{zero}/recording.mcap"),
            None,
            404,
        ),
        (
            "post",
            "/api/missions/{id}/cancel",
            format!("{zero}/cancel"),
            None,
            404,
        ),
        (
            "get",
            "/api/missions/{id}/live",
            format!("{zero}/live"),
            None,
            404,
        ),
        (
            "post",
            "/api/missions",
            "/api/missions".to_string(),
            Some(json!({"team": "uav_ugv"})),
            422,
        ),
        (
            "post",
            "/api/batches",
            "/api/batches".to_string(),
            Some(json!({"scenario": "scenario-1"})),
            422,
        ),
        (
            "get",
            "/api/batches/{id}",
            "/api/batches/00000000-0000-0000-0000-000000000000".to_string(),
            None,
            404,
        ),
        (
            "get",
            "/api/comparisons",
            "/api/comparisons?detector=eyes".to_string(),
            None,
            400,
        ),
        (
            "get",
            "/api/comparisons.csv",
            "/api/comparisons.csv?bogus=1".to_string(),
            None,
            400,
        ),
        (
            "get",
            "/api/missions.csv",
            "/api/missions.csv?status=x".to_string(),
            None,
            400,
        ),
        (
            "post",
            "/api/scenarios",
            "/api/scenarios".to_string(),
            Some(json!({"name": "x"})),
            422,
        ),
    ] {
        let (s, e) = c.call(&app, method, template, &path, body.as_ref()).await;
        assert_eq!(s, status, "{method} {path}: {e}");
    }
    let resp = app
        .client
        .post(app.url("/api/missions"))
        .body("not json")
        .send()
        .await
        .unwrap();
    let ct = resp.headers()["content-type"].to_str().unwrap().to_string();
    let status = resp.status().as_u16();
    assert_eq!(status, 415);
    c.check(
        "/api/missions",
        "post",
        status,
        &ct,
        &resp.bytes().await.unwrap(),
    );

    // A site imported from an uploaded file, then refused under its taken name.
    for status in [201, 409, 422] {
        let map: &[u8] = if status == 422 {
            b"type octile\nheight 1\n"
        } else {
            b"type octile\nheight 4\nwidth 6\nmap\n@@@@@@\n@....@\n@....@\n@@@@@@\n"
        };
        let form = reqwest::multipart::Form::new()
            .part(
                "file",
                reqwest::multipart::Part::bytes(map.to_vec()).file_name("contract-site.map"),
            )
            .text("victims", "1")
            .text("cell_m", "1");
        let resp = app
            .client
            .post(app.url("/api/scenarios/import"))
            .multipart(form)
            .send()
            .await
            .unwrap();
        let ct = resp.headers()["content-type"].to_str().unwrap().to_string();
        assert_eq!(resp.status().as_u16(), status);
        c.check(
            "/api/scenarios/import",
            "post",
            status,
            &ct,
            &resp.bytes().await.unwrap(),
        );
    }

    // Every documented operation was exercised (so each route exists).
    let seen = c.seen.lock().unwrap().clone();
    let missing: Vec<_> = c.operations().difference(&seen).cloned().collect();
    assert!(missing.is_empty(), "not exercised: {missing:?}");
}

#[test]
fn the_contract_rejects_bodies_that_do_not_match() {
    let c = Contract::load();
    let mission = json!({"$ref": "#/components/schemas/Mission"});
    let root = |schema: &Value| {
        json!({
            "$schema": "https://json-schema.org/draft/2020-12/schema",
            "components": c.doc["components"],
            "allOf": [schema],
        })
    };
    let v = jsonschema::validator_for(&root(&mission)).unwrap();
    assert!(!v.is_valid(&json!({"id": "x"})), "missing fields must fail");
    let err =
        jsonschema::validator_for(&root(&json!({"$ref": "#/components/schemas/Error"}))).unwrap();
    assert!(err.is_valid(&json!({"error": {"code": "not_found", "message": "m", "field": null}})));
    assert!(!err.is_valid(&json!({"error": {"code": 1, "message": "m", "field": null}})));
    assert!(
        !err.is_valid(&json!({"error": {"code": "x", "message": "m", "field": null, "extra": 1}}))
    );
}

/// Every declared mission option is a property of each schema that carries options, and
/// the sweep axes of the contract are the server's (derived from the same declaration).
#[test]
fn the_contract_carries_every_declared_option() {
    use sar_server::domain::model::MISSION_OPTIONS;
    let contract = Contract::load();
    let schemas = &contract.doc["components"]["schemas"];
    for schema in [
        "MissionRequest",
        "BatchRequest",
        "SweepBase",
        "ReportRequest",
        "MissionSpec",
        "BatchSpec",
    ] {
        let properties = schemas[schema]["properties"]
            .as_object()
            .unwrap_or_else(|| panic!("{schema} has properties"));
        for o in MISSION_OPTIONS {
            assert!(
                properties.contains_key(o.name),
                "openapi.yaml: {schema} lacks the option {}",
                o.name
            );
        }
    }
    let axes: Vec<&str> = schemas["SweepAxisName"]["enum"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(axes, *sar_server::domain::sweeps::AXES);
}

/// The CSV exports' headers are the contract's, and every column of `missions.csv` is
/// described there.
#[test]
fn the_contract_states_every_csv_column() {
    use sar_server::domain::csv::{COMPARISON_CSV_HEADER, MISSIONS_CSV_HEADER};
    let contract = Contract::load();
    let described = |path: &str| -> String {
        contract.doc["paths"][path]["get"]["responses"]["200"]["description"]
            .as_str()
            .unwrap_or_else(|| panic!("{path}: a 200 description"))
            .to_string()
    };
    let missions = described("/api/missions.csv");
    assert!(
        missions.contains(&format!("Header `{MISSIONS_CSV_HEADER}`")),
        "missions.csv header: {missions}"
    );
    // Each column's own line (`- `name`: …`), or a line naming it with its kin.
    for column in MISSIONS_CSV_HEADER.split(',') {
        assert!(
            missions.contains(&format!("`{column}`")),
            "missions.csv column {column} is not described"
        );
    }
    let comparisons = described("/api/comparisons.csv");
    assert!(
        comparisons.contains(&format!("Header `{COMPARISON_CSV_HEADER}`")),
        "comparisons.csv header: {comparisons}"
    );
}
