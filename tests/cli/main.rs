//! The `sar` CLI end to end: the real binary, its stdout (reports and JSON), its exit codes
//! and its one-line errors. No mission times are asserted (the simulation evolves); the
//! structure and internal consistency of what is printed are.

#[path = "../support/mod.rs"]
mod support;

mod reports;
mod sites;

use std::process::{Command, Output};

use serde_json::Value;

/// The `sar` binary with none of the service's `SAR_*` variables from the caller's shell.
fn sar_cmd() -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_sar"));
    for v in support::process::serve_env_vars() {
        cmd.env_remove(v);
    }
    cmd
}

fn sar(args: &[&str]) -> Output {
    sar_cmd()
        .args(args)
        .env_remove("RUST_LOG")
        .output()
        .expect("run the sar binary")
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).expect("utf-8 stdout")
}

fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).expect("utf-8 stderr")
}

/// Succeeds, or panics showing stderr.
fn ok(args: &[&str]) -> String {
    let o = sar(args);
    assert!(o.status.success(), "sar {args:?} failed: {}", stderr(&o));
    stdout(&o)
}

fn json(args: &[&str]) -> Value {
    let out = ok(args);
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("sar {args:?}: not JSON ({e}): {out}"))
}

/// Fails with a non-zero exit, nothing on stdout and exactly one line on stderr, which
/// is returned.
fn one_line_error(args: &[&str]) -> String {
    let o = sar(args);
    assert!(!o.status.success(), "sar {args:?} should fail");
    assert_eq!(stdout(&o), "", "sar {args:?} printed on stdout");
    let err = stderr(&o);
    assert_eq!(
        err.lines().count(),
        1,
        "sar {args:?}: not one line: {err:?}"
    );
    assert!(err.starts_with("error: "), "{err}");
    err
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

fn opt_f64(v: &Value) -> Option<f64> {
    assert!(
        v.is_null() || v.is_f64() || v.is_u64(),
        "not a number or null: {v}"
    );
    v.as_f64()
}

fn scenario_victims(name: &str) -> usize {
    sim_core::scenario::builtin(name).unwrap().victims.len()
}

/// Every field of issue #3 item 7 is present, and the figures agree with each other.
fn check_result(r: &Value, scenario: &str, team: &str, detector: &str, seed: u64) {
    for key in [
        "outcome",
        "mission_time_s",
        "search_time_s",
        "rescue_time_s",
        "sim_time_s",
        "wall_time_s",
        "real_time_factor",
        "steps",
        "victims",
        "uav_path_m",
        "ugv_path_m",
        "ugv_collisions",
        "radio",
        "scenario",
        "team",
        "detector",
        "seed",
        "version",
    ] {
        assert!(r.get(key).is_some(), "missing field {key}: {r}");
    }
    for key in ["sent", "received", "rejected", "dropped"] {
        assert!(r["radio"][key].is_u64(), "radio.{key}: {r}");
    }
    assert_eq!(r["scenario"], scenario);
    assert_eq!(r["team"], team);
    assert_eq!(r["detector"], detector);
    assert_eq!(r["seed"], seed);
    assert_eq!(r["version"], sim_core::VERSION);

    let outcome = r["outcome"].as_str().unwrap();
    assert!(
        ["success", "incomplete", "timeout", "cancelled"].contains(&outcome),
        "{outcome}"
    );
    let steps = r["steps"].as_u64().unwrap();
    let sim = r["sim_time_s"].as_f64().unwrap();
    assert!(
        close(sim, steps as f64 * sim_core::STEP_S),
        "{sim} vs {steps} steps"
    );
    let wall = r["wall_time_s"].as_f64().unwrap();
    assert!(wall > 0.0, "the CLI measures wall time");
    assert!(close(r["real_time_factor"].as_f64().unwrap(), sim / wall));
    // Both runs checked here last long enough for every robot of the team to move.
    assert!(
        r["ugv_path_m"].as_f64().unwrap() > 0.0,
        "the ground robot drove: {r}"
    );
    if team == "slam_ugv" {
        assert_eq!(r["uav_path_m"].as_f64().unwrap(), 0.0);
    } else {
        assert!(r["uav_path_m"].as_f64().unwrap() > 0.0, "the UAV flew: {r}");
    }

    let mission = opt_f64(&r["mission_time_s"]);
    let search = opt_f64(&r["search_time_s"]);
    let rescue = opt_f64(&r["rescue_time_s"]);
    assert_eq!(mission.is_some(), outcome == "success", "{r}");
    if let (Some(m), Some(s)) = (mission, search) {
        // A rescue phase exists when it followed the search (with `on_report` every
        // victim can be reached before the UAV has finished its path).
        match rescue {
            Some(rescue) => assert!((rescue - (m - s)).abs() < 1e-9, "rescue = mission − search"),
            None => assert!(m < s, "no rescue time although mission {m} ≥ search {s}"),
        }
    }
    if let Some(m) = mission {
        assert!(m <= sim + 1e-9);
    }

    let victims = r["victims"].as_array().unwrap();
    assert_eq!(
        victims.len(),
        scenario_victims(scenario),
        "one entry per victim"
    );
    let mut reached = 0;
    for v in victims {
        for key in [
            "id",
            "position",
            "detected_by",
            "detected_at_s",
            "reported_position",
            "report_error_m",
            "reached_at_s",
        ] {
            assert!(v.get(key).is_some(), "victim field {key} missing: {v}");
        }
        assert!(v["id"].is_string());
        assert_eq!(v["position"].as_array().unwrap().len(), 2);
        let detected = opt_f64(&v["detected_at_s"]);
        assert_eq!(detected.is_some(), !v["detected_by"].is_null(), "{v}");
        assert_eq!(
            v["reported_position"].is_null(),
            v["report_error_m"].is_null(),
            "{v}"
        );
        if let (Some(p), Some(err)) = (
            v["reported_position"].as_array(),
            v["report_error_m"].as_f64(),
        ) {
            let (px, py) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
            let (tx, ty) = (
                v["position"][0].as_f64().unwrap(),
                v["position"][1].as_f64().unwrap(),
            );
            assert!(
                ((px - tx).hypot(py - ty) - err).abs() < 1e-6,
                "report error is the distance reported → true: {v}"
            );
        }
        if let Some(t) = opt_f64(&v["reached_at_s"]) {
            reached += 1;
            assert!(t <= sim + 1e-9);
            if let Some(m) = mission {
                assert!(t <= m + 1e-9, "reached before the mission ended");
            }
        }
    }
    if outcome == "success" {
        assert_eq!(reached, victims.len(), "success = every victim reached");
        let latest = victims
            .iter()
            .filter_map(|v| v["reached_at_s"].as_f64())
            .fold(0.0, f64::max);
        assert!(close(latest, mission.unwrap()), "mission time = last reach");
    }
}

#[test]
fn run_json_has_every_field_and_consistent_figures() {
    let r = json(&[
        "run",
        "--scenario",
        "scenario-1",
        "--team",
        "uav_ugv",
        "--json",
    ]);
    check_result(&r, "scenario-1", "uav_ugv", "frame", 0);
    // Issue #3 "done when": this exact command reaches all three victims.
    assert_eq!(r["outcome"], "success", "{r}");
    assert!(
        r["victims"]
            .as_array()
            .unwrap()
            .iter()
            .all(|v| v["reached_at_s"].is_f64() && v["detected_by"] == "uav"),
        "{r}"
    );
    let r = json(&[
        "run",
        "--scenario",
        "scenario-2",
        "--team",
        "slam_ugv",
        "--seed",
        "5",
        "--detector",
        "center_pixel",
        "--time-limit",
        "60",
        "--json",
    ]);
    check_result(&r, "scenario-2", "slam_ugv", "center_pixel", 5);
    assert_eq!(r["options"]["time_limit_s"], 60.0);
    assert!(r["sim_time_s"].as_f64().unwrap() <= 60.0 + 1e-9);
}

#[test]
fn run_is_deterministic_but_for_wall_time() {
    let args = [
        "run",
        "--scenario",
        "scenario-1",
        "--team",
        "uav_ugv",
        "--seed",
        "3",
        "--noise",
        "--time-limit",
        "120",
        "--json",
    ];
    let mut a = json(&args);
    let mut b = json(&args);
    for r in [&mut a, &mut b] {
        let o = r.as_object_mut().unwrap();
        o.remove("wall_time_s");
        o.remove("real_time_factor");
    }
    assert_eq!(a, b);
    assert_eq!(a["options"]["noise"], true);
}

#[test]
fn run_report_is_readable_and_labels_the_oracle() {
    let out = ok(&[
        "run",
        "--scenario",
        "scenario-1",
        "--team",
        "uav_ugv",
        "--detector",
        "supervisor",
    ]);
    for needle in [
        "SAR mission report",
        "Outcome",
        "Mission time",
        "Search time",
        "Rescue time",
        "Victims",
        "Radio",
        "real time",
    ] {
        assert!(out.contains(needle), "report lacks {needle}: {out}");
    }
    assert!(
        out.contains("ORACLE"),
        "supervisor must be labelled an oracle: {out}"
    );
    for v in &sim_core::scenario::builtin("scenario-1").unwrap().victims {
        assert!(out.contains(&v.id), "report lacks victim {}", v.id);
    }
}

#[test]
fn bad_team_is_one_line_naming_team() {
    let err = one_line_error(&["run", "--scenario", "scenario-1", "--team", "x"]);
    assert!(
        err.starts_with(
            "error: --team: unknown team 'x', expected uav_ugv, slam_ugv, a composition"
        ),
        "{err}"
    );
    let err = one_line_error(&["run", "--scenario", "scenario-1", "--uavs", "9"]);
    assert_eq!(err.trim_end(), "error: --uavs: must be 0–4");
    let err = one_line_error(&["run", "--scenario", "scenario-1", "--team", "2uav_9ugv"]);
    assert!(err.starts_with("error: --team: "), "{err}");
}

#[test]
fn a_team_of_several_runs_headless_and_teams_compares_compositions() {
    let r = json(&[
        "run",
        "--scenario",
        "scenario-2",
        "--uavs",
        "2",
        "--ugvs",
        "2",
        "--json",
    ]);
    assert_eq!(r["team"], "2uav_2ugv");
    assert_eq!(r["outcome"], "success", "{r}");
    assert_eq!(r["fleet"]["robots"].as_array().map(Vec::len), Some(4));
    // --ugvs alone keeps --team's kind: two SLAM robots.
    let r = json(&[
        "run",
        "--scenario",
        "scenario-1",
        "--team",
        "slam_ugv",
        "--ugvs",
        "2",
        "--time-limit",
        "5",
        "--json",
    ]);
    assert_eq!(r["team"], "slam_2ugv");
    let figures = json(&[
        "teams",
        "--seeds",
        "0..2",
        "--scenarios",
        "scenario-1",
        "--teams",
        "uav_ugv,2+1,1uav_2ugv",
        "--time-limit",
        "120",
        "--json",
    ]);
    let s = &figures[0];
    assert_eq!(s["scenario"], "scenario-1");
    let names: Vec<&str> = s["teams"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["stats"]["team"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["uav_ugv", "2uav_1ugv", "1uav_2ugv"]);
    for t in s["teams"].as_array().unwrap() {
        assert_eq!(t["stats"]["n"], 2, "{t}");
    }
    assert!(s["second_drone_vs_second_ugv"]["ratio"].as_f64().unwrap() > 0.0);
    let md = ok(&[
        "teams",
        "--seeds",
        "0",
        "--scenarios",
        "scenario-2",
        "--teams",
        "slam_ugv,uav_ugv",
        "--time-limit",
        "60",
    ]);
    assert!(
        md.contains("### scenario-2") && md.contains("| uav_ugv | 1 |"),
        "{md}"
    );
    assert!(
        md.starts_with("sar teams, protocol: service defaults (sensor + field noise on"),
        "{md}"
    );
    let err = one_line_error(&["teams", "--seeds", "0", "--teams", "uav_ugv,1+1"]);
    assert!(err.contains("listed twice"), "{err}");
}

#[test]
fn bad_inputs_are_one_line_naming_what_was_wrong() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["run", "--scenario", "scenario-9", "--team", "uav_ugv"],
            "--scenario",
        ),
        (
            &[
                "run",
                "--scenario",
                "scenario-1",
                "--team",
                "uav_ugv",
                "--detector",
                "eyes",
            ],
            "--detector",
        ),
        (
            &[
                "run",
                "--scenario",
                "scenario-1",
                "--team",
                "uav_ugv",
                "--ugv-start",
                "now",
            ],
            "--ugv-start",
        ),
        (
            &[
                "run",
                "--scenario",
                "scenario-1",
                "--team",
                "uav_ugv",
                "--time-limit",
                "-5",
            ],
            "--time-limit",
        ),
        (
            &[
                "run",
                "--scenario",
                "scenario-1",
                "--team",
                "uav_ugv",
                "--time-limit",
                "nan",
            ],
            "--time-limit",
        ),
        (
            &[
                "run",
                "--scenario",
                "scenario-1",
                "--team",
                "uav_ugv",
                "--seed",
                "-1",
            ],
            "--seed",
        ),
        (
            &[
                "run",
                "--scenario",
                "scenario-1",
                "--team",
                "uav_ugv",
                "--radio-loss",
                "2",
            ],
            "--radio-loss",
        ),
        (&["run", "--team", "uav_ugv"], "--scenario"),
        (&["run", "--scenario", "scenario-1"], "--team"),
        (
            &[
                "run",
                "--scenario-file",
                "/nonexistent/s.json",
                "--team",
                "uav_ugv",
            ],
            "/nonexistent/s.json",
        ),
        (
            &["compare", "--scenario", "scenario-1", "--seeds", "4..2"],
            "--seeds",
        ),
        (
            &["compare", "--scenario", "scenario-1", "--seeds", "x"],
            "--seeds",
        ),
        (&["bench", "--seconds-per-case", "0"], "--seconds-per-case"),
        (&["frobnicate"], "frobnicate"),
    ];
    for (args, named) in cases {
        let err = one_line_error(args);
        assert!(
            err.contains(named),
            "sar {args:?}: {err:?} does not name {named}"
        );
    }
}

#[test]
fn invalid_scenario_file_names_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let mut s: Value = json(&["scenario", "show", "scenario-1"]);
    s["victims"][1]["position"][0] = Value::from(99.0);
    let bad = dir.path().join("bad.json");
    std::fs::write(&bad, serde_json::to_string(&s).unwrap()).unwrap();
    let bad = bad.to_str().unwrap();

    let err = one_line_error(&["scenario", "validate", bad]);
    assert!(err.contains("victims[1].position"), "{err}");
    let o = sar(&["scenario", "validate", bad]);
    assert_eq!(o.status.code(), Some(1));

    let err = one_line_error(&["run", "--scenario-file", bad, "--team", "uav_ugv"]);
    assert!(
        err.contains("--scenario-file") && err.contains("victims[1].position"),
        "{err}"
    );

    let unknown = dir.path().join("unknown.json");
    s["victims"][1]["position"][0] = Value::from(1.0);
    s["arena"]["colour"] = Value::from("red");
    std::fs::write(&unknown, serde_json::to_string(&s).unwrap()).unwrap();
    let err = one_line_error(&["scenario", "validate", unknown.to_str().unwrap()]);
    assert!(err.contains("colour"), "{err}");
}

#[test]
fn scenario_file_runs_like_the_builtin() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("s1.json");
    std::fs::write(&file, ok(&["scenario", "show", "scenario-1"])).unwrap();
    let file = file.to_str().unwrap();
    assert!(ok(&["scenario", "validate", file]).contains("valid scenario 'scenario-1'"));
    let args = |src: &[&str]| {
        let mut a = vec!["run", "--team", "uav_ugv", "--time-limit", "30", "--json"];
        a.extend_from_slice(src);
        let mut r = json(&a);
        r.as_object_mut().unwrap().remove("wall_time_s");
        r.as_object_mut().unwrap().remove("real_time_factor");
        r
    };
    assert_eq!(
        args(&["--scenario-file", file]),
        args(&["--scenario", "scenario-1"])
    );
}

/// `sar scenario generate` makes site-scale floors: a 64 × 64 m floor with 2,000 rocks,
/// and clutter per m² (the count follows the floor's area); bad values name their flag.
#[test]
fn the_generator_makes_site_scale_floors_and_densities() {
    let out = ok(&[
        "scenario",
        "generate",
        "--seed",
        "3",
        "--arena-size",
        "64",
        "--rocks",
        "2000",
    ]);
    let s = sim_core::scenario::from_json(&out).expect("a valid 64 m site");
    assert_eq!(s.arena.size, [64.0, 64.0]);
    assert_eq!(s.rocks().count(), 2000);
    assert!(sim_core::scenario::unreachable_victims(&s).is_empty());
    // 0.3 rocks per m² and 1.5 victims per 100 m² on 16 × 16 m: 77 rocks, 4 victims.
    let d = sim_core::scenario::from_json(&ok(&[
        "scenario",
        "generate",
        "--seed",
        "3",
        "--arena-size",
        "16",
        "--rocks-per-m2",
        "0.3",
        "--victims-per-100m2",
        "1.5",
    ]))
    .unwrap();
    assert_eq!((d.rocks().count(), d.victims.len()), (77, 4));
    for (bad, flag) in [
        (&["--arena-size", "500"][..], "--arena-size"),
        (&["--rocks-per-m2", "-1"][..], "--rocks-per-m2"),
        (&["--rocks", "6000"][..], "--rocks"),
    ] {
        let o = sar(&[&["scenario", "generate", "--seed", "1"][..], bad].concat());
        assert!(!o.status.success(), "{bad:?}");
        assert!(stderr(&o).contains(flag), "{bad:?}: {}", stderr(&o));
    }
}

#[test]
fn generated_scenario_validates_with_sim_core() {
    let out = ok(&[
        "scenario",
        "generate",
        "--seed",
        "11",
        "--rocks",
        "6",
        "--victims",
        "4",
    ]);
    let s = sim_core::scenario::from_json(&out).expect("generated JSON loads and validates");
    s.validate().unwrap();
    assert_eq!(s.victims.len(), 4);
    assert_eq!(s.rocks().count(), 6);
    assert_eq!(
        out,
        ok(&[
            "scenario",
            "generate",
            "--seed",
            "11",
            "--rocks",
            "6",
            "--victims",
            "4"
        ])
    );
    assert_ne!(
        out,
        ok(&[
            "scenario",
            "generate",
            "--seed",
            "12",
            "--rocks",
            "6",
            "--victims",
            "4"
        ])
    );

    // A crowded request gives fewer objects, still valid, with a warning on stderr.
    let o = sar(&["scenario", "generate", "--seed", "1", "--rocks", "5000"]);
    assert!(o.status.success());
    let crowded = sim_core::scenario::from_json(&stdout(&o)).expect("still valid");
    assert!(crowded.rocks().count() < 5000);
    assert!(
        stderr(&o).starts_with("warning: the floor is full"),
        "{}",
        stderr(&o)
    );

    // And the CLI accepts what it generated.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("g.json");
    std::fs::write(&file, &out).unwrap();
    let r = json(&[
        "run",
        "--scenario-file",
        file.to_str().unwrap(),
        "--team",
        "slam_ugv",
        "--time-limit",
        "20",
        "--json",
    ]);
    assert_eq!(r["scenario"], s.name.as_str());
    assert_eq!(r["victims"].as_array().unwrap().len(), 4);
}

#[test]
fn scenarios_lists_both_builtins() {
    let out = ok(&["scenarios"]);
    assert!(
        out.contains("scenario-1") && out.contains("scenario-2"),
        "{out}"
    );
    let list = json(&["scenarios", "--json"]);
    let names: Vec<&str> = list
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["scenario-1", "scenario-2"]);
    for s in list.as_array().unwrap() {
        let name = s["name"].as_str().unwrap();
        assert_eq!(
            s["victims"].as_u64().unwrap() as usize,
            scenario_victims(name)
        );
    }
}

#[test]
fn compare_on_two_seeds_prints_both_teams() {
    let out = ok(&[
        "compare",
        "--scenario",
        "scenario-1",
        "--seeds",
        "0..2",
        "--time-limit",
        "60",
    ]);
    assert!(out.contains("uav_ugv") && out.contains("slam_ugv"), "{out}");
    assert!(out.contains("Drone team / ground team ratio"), "{out}");
    // The table's title says its protocol: the service's defaults but for the time limit.
    assert!(
        out.lines().next().is_some_and(|l| l
            .starts_with("sar compare, protocol: service defaults (sensor + field noise on")
            && l.ends_with("except time_limit_s 60.0")),
        "{out}"
    );
    for metric in ["mission", "search", "rescue"] {
        assert!(out.matches(metric).count() >= 2, "{metric} per team: {out}");
    }
}

/// Issue #36: the drone team whose ground robot explores runs from `sar run --team` (and
/// as `--team explorer_ugv --uavs 1`), and `sar compare` takes it as the drone team.
#[test]
fn the_drone_explorer_team_runs_and_compares() {
    for args in [
        &[
            "run",
            "--scenario",
            "scenario-1",
            "--team",
            "uav_explorer_ugv",
            "--time-limit",
            "20",
            "--json",
        ][..],
        &[
            "run",
            "--scenario",
            "scenario-1",
            "--team",
            "explorer_ugv",
            "--uavs",
            "1",
            "--time-limit",
            "20",
            "--json",
        ],
    ] {
        let r = json(args);
        assert_eq!(r["team"], "uav_explorer_ugv", "{r}");
        assert!(r["uav_path_m"].as_f64().unwrap() > 1.0, "{r}");
    }
    let out = ok(&[
        "compare",
        "--scenario",
        "scenario-1",
        "--seeds",
        "0..1",
        "--teams",
        "uav_explorer_ugv,explorer_ugv",
        "--time-limit",
        "60",
    ]);
    assert!(
        out.contains("Drone team / ground team ratio (uav_explorer_ugv / explorer_ugv)"),
        "{out}"
    );
}

/// The text report names the teams compared: against the exploring robot every line that
/// speaks of the ground team says `explorer_ugv`, none `slam_ugv`, and no line calls the
/// explorer "SLAM" (the sides are the drone team and the ground team).
#[test]
fn compare_text_names_the_ground_team_it_compared() {
    let out = ok(&[
        "compare",
        "--scenario",
        "scenario-1",
        "--seeds",
        "0..2",
        "--layouts",
        "2",
        "--teams",
        "uav_ugv,explorer_ugv",
        "--time-limit",
        "120",
    ]);
    assert!(!out.contains("slam_ugv"), "{out}");
    assert!(!out.contains("SLAM"), "the explorer is not SLAM: {out}");
    for line in [
        "Drone team / ground team ratio (uav_ugv / explorer_ugv) of mean",
        "time limit): uav_ugv ",
        "; explorer_ugv ",
        "a run of uav_ugv rescues everyone sooner than a run of explorer_ugv",
        "uav_ugv rescued everyone first in ",
    ] {
        assert!(out.contains(line), "{line:?} in {out}");
    }
    assert!(
        out.lines().any(|l| l.starts_with("Paired restricted times")
            && l.contains(" uav_ugv ")
            && l.contains(" explorer_ugv ")),
        "{out}"
    );
}

#[test]
fn compare_json_agrees_with_its_runs() {
    let c = json(&[
        "compare",
        "--scenario",
        "scenario-1",
        "--seeds",
        "0..=2",
        "--time-limit",
        "150",
        "--json",
    ]);
    assert_eq!(c["seeds"], serde_json::json!([0, 3]));
    let runs = c["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 6);
    for team in ["uav_ugv", "slam_ugv"] {
        let mine: Vec<&Value> = runs.iter().filter(|r| r["team"] == team).collect();
        let mut seeds: Vec<u64> = mine.iter().map(|r| r["seed"].as_u64().unwrap()).collect();
        seeds.sort_unstable();
        assert_eq!(seeds, [0, 1, 2]);
        let t = &c["comparison"][team];
        assert_eq!(t["n"], 3);
        let times: Vec<f64> = mine
            .iter()
            .filter(|r| r["outcome"] == "success")
            .map(|r| r["mission_time_s"].as_f64().unwrap())
            .collect();
        assert_eq!(t["successes"].as_u64().unwrap() as usize, times.len());
        let m = &t["mission_time_s"];
        assert_eq!(m["n"].as_u64().unwrap() as usize, times.len());
        if times.is_empty() {
            assert!(m["mean"].is_null() && m["ci95"].is_null());
        } else {
            let mean = times.iter().sum::<f64>() / times.len() as f64;
            assert!(close(m["mean"].as_f64().unwrap(), mean), "{m}");
        }
        if times.len() >= 2 {
            let [lo, hi] = [
                m["ci95"][0].as_f64().unwrap(),
                m["ci95"][1].as_f64().unwrap(),
            ];
            let mean = m["mean"].as_f64().unwrap();
            assert!(lo <= mean && mean <= hi);
        }
    }
    let ratio = &c["comparison"]["uav_slam_ratio"];
    let means =
        ["uav_ugv", "slam_ugv"].map(|t| c["comparison"][t]["mission_time_s"]["mean"].as_f64());
    match means {
        [Some(a), Some(b)] => assert!(close(ratio["ratio"].as_f64().unwrap(), a / b)),
        _ => assert!(ratio.is_null()),
    }
}

#[test]
fn bench_has_a_row_per_team_and_detector() {
    let rows = json(&["bench", "--seconds-per-case", "0.001", "--json"]);
    let rows = rows.as_array().unwrap();
    // Per built-in scenario: uav_ugv × 3 detectors + slam_ugv once (no UAV, no detector),
    // then each team with the strong-baseline options: uav_ugv grid_astar, nearest, both;
    // slam_ugv grid_astar, ranged, nearest, all three.
    // Then the teams of several robots: 2 + 2, 4 + 4, 2 and 4 SLAM robots; then the
    // explorer: one with each visit rule, and four.
    assert_eq!(rows.len(), 2 * (4 + 3 + 4 + 4 + 3));
    for team in [
        "2uav_2ugv",
        "4uav_4ugv",
        "slam_2ugv",
        "slam_4ugv",
        "explorer_ugv",
        "explorer_4ugv",
    ] {
        assert!(rows.iter().any(|r| r["team"] == team), "no {team} row");
    }
    for protocol in [
        "reference",
        "grid_astar",
        "ranged",
        "nearest",
        "grid_astar+ranged+nearest",
    ] {
        assert!(
            rows.iter().any(|r| r["protocol"] == protocol),
            "no {protocol} row"
        );
    }
    for r in rows {
        assert!(r["missions"].as_u64().unwrap() >= 1);
        assert!(r["real_time_factor"].as_f64().unwrap() > 0.0);
        assert!(r["steps_per_s"].as_f64().unwrap() > 0.0);
        // Every case steps rapier and our code: both take time.
        assert!(r["rapier_us_per_step"].as_f64().unwrap() > 0.0, "{r}");
        assert!(r["ours_us_per_step"].as_f64().unwrap() > 0.0, "{r}");
        // Ground-only teams have no UAV, so no detector.
        let team = r["team"].as_str().unwrap();
        assert_eq!(
            r["detector"].is_null(),
            team.starts_with("slam_") || team.starts_with("explorer_"),
            "{r}"
        );
        if let (Some(share), Some(cpu), Some(wall)) = (
            r["cpu_share"].as_f64(),
            r["cpu_time_s"].as_f64(),
            r["wall_time_s"].as_f64(),
        ) {
            // A thread cannot run longer than the wall clock; schedstat is only brought up
            // to date at scheduler ticks (up to ~4 ms late), so allow 5 % plus 10 ms.
            assert!(share > 0.0, "{r}");
            assert!(cpu <= wall * 1.05 + 0.010, "{r}");
        }
    }
}

#[test]
fn help_and_version_exit_zero() {
    assert!(ok(&["--help"]).contains("compare"));
    assert!(ok(&["serve", "--help"]).contains("--bind"));
    assert!(ok(&["run", "--help"]).contains("--scenario-file"));
    assert!(ok(&["--version"]).contains(env!("CARGO_PKG_VERSION")));
}

#[test]
fn bad_strong_baseline_flags_exit_2_naming_the_flag() {
    for (args, flag) in [
        (vec!["--ugv-planner", "rrt"], "--ugv-planner"),
        (vec!["--spotting", "lidar"], "--spotting"),
        (vec!["--visit-order", "random"], "--visit-order"),
        (vec!["--approach-limit", "-1"], "--approach-limit"),
        (vec!["--avoid-timeout", "zero"], "--avoid-timeout"),
        (vec!["--uav-flight", "straight"], "--uav-flight"),
    ] {
        let mut all = vec!["run", "--scenario", "scenario-1", "--team", "slam_ugv"];
        all.extend(args);
        let o = sar(&all);
        assert_eq!(o.status.code(), Some(2), "{all:?}");
        let err = one_line_error(&all);
        assert!(err.contains(flag), "{all:?}: {err}");
    }
    // `none` is the reference's no-limit and runs.
    let o = sar(&[
        "run",
        "--scenario",
        "scenario-1",
        "--team",
        "slam_ugv",
        "--time-limit",
        "2",
        "--approach-limit",
        "none",
        "--avoid-timeout",
        "none",
        "--ugv-planner",
        "grid_astar",
        "--spotting",
        "ranged",
        "--visit-order",
        "nearest",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(r["options"]["approach_limit_m"], serde_json::Value::Null);
    assert_eq!(r["options"]["ugv_planner"], "grid_astar");
    assert!(r.get("controller_done_s").is_some());
    // The UAVs' lane law runs and is recorded in the options (the study's law by default).
    for (flag, want) in [(None, "reference"), (Some("lane"), "lane")] {
        let mut all = vec![
            "run",
            "--scenario",
            "scenario-1",
            "--team",
            "uav_ugv",
            "--time-limit",
            "5",
            "--json",
        ];
        if let Some(f) = flag {
            all.extend(["--uav-flight", f]);
        }
        let o = sar(&all);
        assert!(o.status.success(), "{}", stderr(&o));
        let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(r["options"]["uav_flight"], want, "{r}");
    }
}

#[test]
fn bad_service_flag_or_environment_is_one_line() {
    let err = one_line_error(&["--bind", "nowhere"]);
    assert!(err.contains("--bind"), "{err}");
    let o = sar_cmd().env("SAR_BIND", "nowhere").output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("--bind"), "{err}");
    // Service flags do not mix with a subcommand.
    one_line_error(&["--bind", "127.0.0.1:0", "scenarios"]);
}

/// `--db` takes a SQLite path, `sqlite://PATH` or `postgres://…`; any other scheme is
/// refused by `serve`, `worker` and `export` alike, flag or environment, with one line
/// naming the flag and exit code 2 (not a SQLite file inside a folder named `mysql:`).
#[test]
fn an_unknown_database_scheme_is_refused_naming_db() {
    let dir = tempfile::tempdir().unwrap();
    for args in [
        vec!["serve", "--bind", "127.0.0.1:0", "--db", "mysql://h/sar"],
        vec!["worker", "--db", "mysql://h/sar"],
        vec![
            "export",
            "--mission",
            "x",
            "--mcap",
            "x.mcap",
            "--db",
            "redis://h",
        ],
    ] {
        let o = sar_cmd()
            .current_dir(dir.path())
            .args(&args)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = stderr(&o);
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.contains("--db") && err.contains("unsupported database scheme"),
            "{err}"
        );
    }
    let o = sar_cmd()
        .current_dir(dir.path())
        .env("SAR_DB", "mongodb://h/sar")
        .args(["serve", "--bind", "127.0.0.1:0"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--db"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "nothing created"
    );
    // A worker node needs the shared database: a SQLite file is refused (exit 1).
    let o = sar_cmd()
        .current_dir(dir.path())
        .args(["worker", "--db", "sar.db"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("--db: sar worker needs a shared postgres://"),
        "{}",
        stderr(&o)
    );
}

/// `sar` alone serves, configured from the environment (here: port 0, a temp database).
#[test]
fn bare_sar_serves_with_environment_config() {
    use std::io::{BufRead, BufReader, Read, Write};
    use std::process::Stdio;
    use std::time::Duration;

    let dir = tempfile::tempdir().unwrap();
    let mut child = sar_cmd()
        .env("SAR_BIND", "127.0.0.1:0")
        .env("SAR_DB", dir.path().join("sar.db"))
        .env("RUST_LOG", "info")
        .env("NO_COLOR", "1")
        .current_dir(dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    for pipe in [
        Box::new(child.stdout.take().unwrap()) as Box<dyn Read + Send>,
        Box::new(child.stderr.take().unwrap()),
    ] {
        let tx = tx.clone();
        std::thread::spawn(move || {
            for line in BufReader::new(pipe).lines().map_while(Result::ok) {
                let _ = tx.send(line);
            }
        });
    }
    let mut addr = None;
    let mut seen = Vec::new();
    while let Ok(line) = rx.recv_timeout(Duration::from_secs(60)) {
        if let Some(rest) = line.split("serving on http://").nth(1) {
            addr = Some(
                rest.chars()
                    .take_while(|c| c.is_ascii_digit() || *c == '.' || *c == ':')
                    .collect::<String>(),
            );
            break;
        }
        seen.push(line);
        if seen.len() > 1000 {
            break;
        }
    }
    let answer = addr.map(|addr| {
        let mut s = std::net::TcpStream::connect(&addr).unwrap();
        s.set_read_timeout(Some(Duration::from_secs(30))).unwrap();
        s.write_all(b"GET /healthz HTTP/1.0\r\nHost: localhost\r\n\r\n")
            .unwrap();
        let mut body = String::new();
        let _ = s.read_to_string(&mut body);
        (addr, body)
    });
    let _ = child.kill();
    let _ = child.wait();
    let (addr, body) = answer.unwrap_or_else(|| panic!("no 'serving on' line: {seen:?}"));
    assert!(addr.starts_with("127.0.0.1:"), "{addr}");
    assert!(
        body.starts_with("HTTP/1.0 200") || body.starts_with("HTTP/1.1 200"),
        "{body}"
    );
}

#[test]
fn trace_file_holds_result_events_and_frames_in_time_order() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("trace.json");
    let path = file.to_str().unwrap();
    let mut printed = json(&[
        "run",
        "--scenario",
        "scenario-1",
        "--team",
        "uav_ugv",
        "--time-limit",
        "40",
        "--frame-rate",
        "5",
        "--trace",
        path,
        "--json",
    ]);
    let mut trace: Value = serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    for r in [&mut printed, &mut trace["result"]] {
        let o = r.as_object_mut().unwrap();
        assert!(o.remove("wall_time_s").is_some());
        o.remove("real_time_factor");
    }
    assert_eq!(
        trace["result"], printed,
        "the trace's result is the printed one"
    );
    assert_eq!(printed["options"]["frame_rate_hz"], 5.0);
    let times = |key: &str| -> Vec<f64> {
        trace[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x["t"].as_f64().unwrap())
            .collect()
    };
    let frames = times("frames");
    assert!(!frames.is_empty());
    assert!(
        frames.windows(2).all(|w| (w[1] - w[0] - 0.2).abs() < 1e-6),
        "5 Hz"
    );
    assert!(*frames.last().unwrap() <= printed["sim_time_s"].as_f64().unwrap() + 1e-9);
    let events = times("events");
    assert!(
        events.windows(2).all(|w| w[0] <= w[1]),
        "events in time order"
    );

    let err = one_line_error(&[
        "run",
        "--scenario",
        "scenario-1",
        "--team",
        "uav_ugv",
        "--trace",
        "/nonexistent/t.json",
    ]);
    assert!(err.contains("--trace"), "{err}");
    let err = one_line_error(&[
        "run",
        "--scenario",
        "scenario-1",
        "--team",
        "uav_ugv",
        "--frame-rate",
        "1000",
    ]);
    assert!(err.contains("--frame-rate"), "{err}");
}

#[test]
fn sweep_runs_the_api_body_headless_and_agrees_with_itself() {
    let body = r#"{"base": {"scenario": "scenario-1", "time_limit_s": 5.0},
        "axes": {"radio.loss": [0.0, 0.5]}, "teams": ["uav_ugv"], "seeds": [1, 2]}"#;
    let preview = json(&["sweep", body, "--dry-run"]);
    assert_eq!(preview["mission_count"], 4);
    assert_eq!(preview["point_count"], 2);
    let view = json(&["sweep", body, "--json"]);
    let points = view["points"].as_array().unwrap();
    assert_eq!(points.len(), 2);
    assert!(points.iter().all(|p| p["teams"]["uav_ugv"]["n"] == 2));
    let csv = ok(&["sweep", body, "--csv"]);
    let mut lines = csv.lines();
    assert!(
        lines
            .next()
            .unwrap()
            .starts_with("point,scenario,radio.loss,team,n,")
    );
    let rows: Vec<&str> = lines.collect();
    // One row per point and team of the sweep: no row for a team it did not run.
    assert_eq!(rows.len(), 2, "two points × the one team: {csv}");
    assert!(
        rows.iter().all(|r| r.split(',').nth(3) == Some("uav_ugv")),
        "{csv}"
    );
    // Deterministic: the same body gives the same grid.
    let again = json(&["sweep", body, "--json"]);
    assert_eq!(again["points"], view["points"]);
    let table = ok(&["sweep", body]);
    assert!(table.contains("radio.loss=0.5"), "{table}");
    let err = one_line_error(&[
        "sweep",
        r#"{"base": {"scenario": "scenario-1"}, "axes": {"radio.los": [0]}, "count": 1}"#,
    ]);
    assert!(
        err.contains("axes.radio.los") && err.contains("unknown axis"),
        "{err}"
    );
    let err = one_line_error(&["sweep", "/no/such/file.json"]);
    assert!(err.contains("/no/such/file.json"), "{err}");
}

/// `sar sweep` with layouts in its base runs each mission on its own layout (it ran the
/// base scenario for all of them before: every "layout" alike), and prints the crossover
/// along its numeric axis after the grid, the same as the API's view; `sar compare
/// --deadline` gives each team's probability of reaching everyone within it.
#[test]
fn sweep_runs_each_layout_and_prints_the_crossover_and_compare_the_deadline() {
    let body = r#"{"base": {"scenario": "scenario-1", "time_limit_s": 300.0, "frame_rate_hz": 0,
        "layouts": {"count": 3, "rocks": [4, 8], "victims": [2, 2], "seed": 3}},
        "axes": {"layouts.arena_size_m": [4.0, 6.0]}, "teams": ["uav_ugv", "explorer_ugv"],
        "seeds": [0], "deadline_s": 200.0}"#;
    let view = json(&["sweep", body, "--json"]);
    for p in view["points"].as_array().unwrap() {
        assert_eq!(p["paired"]["layouts"], 3, "{p}");
        assert_eq!(
            p["teams"]["uav_ugv"]["within_deadline"]["deadline_s"],
            200.0
        );
    }
    let c = &view["crossovers"][0];
    assert_eq!(c["axis"], "layouts.arena_size_m");
    assert_eq!(c["points"].as_array().map(Vec::len), Some(2));
    let table = ok(&["sweep", body]);
    assert!(
        table.contains("crossover of uav_ugv ÷ explorer_ugv along layouts.arena_size_m:"),
        "{table}"
    );
    assert!(table.contains(c["sentence"].as_str().unwrap()), "{table}");
    assert!(table.contains("P(all by deadline)"), "{table}");

    // Three seeds of both teams with a 120 s limit, the deadline last (`extra` after it).
    let compare = |deadline: &str, extra: &[&str]| -> Vec<String> {
        [
            "compare",
            "--scenario",
            "scenario-1",
            "--seeds",
            "0..3",
            "--time-limit",
            "120",
            "--deadline",
            deadline,
        ]
        .iter()
        .chain(extra)
        .map(|s| s.to_string())
        .collect()
    };
    fn args(v: &[String]) -> Vec<&str> {
        v.iter().map(String::as_str).collect()
    }
    let out = json(&args(&compare("60", &["--json"])));
    let w = out["within_deadline"].as_array().unwrap();
    assert_eq!(w.len(), 2, "{out}");
    for (w, team) in w.iter().zip(["uav_ugv", "slam_ugv"]) {
        assert_eq!(
            (w["team"].as_str(), w["deadline_s"].as_f64()),
            (Some(team), Some(60.0))
        );
        assert_eq!(w["n"], 3);
    }
    let text = ok(&args(&compare("60", &[])));
    assert!(
        text.contains("Everyone reached within 60 s (uav_ugv, Kaplan–Meier)"),
        "{text}"
    );
    let err = one_line_error(&args(&compare("121", &[])));
    assert!(
        err.contains("--deadline") && err.contains("time limit"),
        "{err}"
    );
}

/// `sar compare` counts a run that stopped without rescuing everyone as not done by its
/// time limit: run again with the arguments recorded in the lifelines fixture, it
/// reproduces the fixture's runs and agrees with lifelines' RMSTs, curves and A₁₂ to 1e-9.
#[test]
fn compare_agrees_with_lifelines_on_incomplete_runs() {
    let (group, args) = support::censoring::real_group();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = json(&args);
    let runs = out["runs"].as_array().unwrap();
    let fixture_runs: Vec<&Value> = ["drone", "ground"]
        .iter()
        .flat_map(|side| group[side].as_array().unwrap())
        .collect();
    assert_eq!(runs.len(), fixture_runs.len());
    for want in &fixture_runs {
        let got = runs
            .iter()
            .find(|r| r["team"] == want["team"] && r["seed"] == want["seed"])
            .expect("the same run");
        for k in [
            "outcome",
            "mission_time_s",
            "sim_time_s",
            "victims_reached_s",
        ] {
            assert_eq!(
                got[k], want[k],
                "{k} of {} seed {}",
                want["team"], want["seed"]
            );
        }
    }
    // The fixture holds runs that stopped early: the case this guards.
    assert!(
        fixture_runs.iter().any(|r| r["outcome"] == "incomplete"),
        "the fixture's compare has incomplete runs"
    );
    let c = &out["comparison"];
    let want = &group["expected"];
    for (team, side) in [("uav_ugv", "drone"), ("slam_ugv", "ground")] {
        let t = &c[team];
        support::censoring::assert_team(
            &t["full_rescue_rmst"]["value"],
            &t["runs_curve"],
            &t["victims_curve"],
            &want[side],
            &format!("sar compare, {team}"),
        );
    }
    support::censoring::assert_between(
        &c["uav_slam_rmst"]["ratio"],
        &c["uav_sooner_a12"]["a12"],
        want,
        "sar compare",
    );
    // Every seed ran for both teams: the runs pair up, and the answer says so in words.
    let n = fixture_runs.len() / 2;
    assert_eq!(out["paired"]["pairs"], n);
    assert_eq!(out["paired"]["layouts"], 1);
    let verdict = out["verdict"].as_str().unwrap();
    assert!(
        verdict.starts_with(&format!(
            "On scenario-1 over {n} paired seeds the drone team"
        )),
        "{verdict}"
    );
    let text_args: Vec<&str> = args.iter().copied().filter(|a| *a != "--json").collect();
    let text = ok(&text_args);
    assert!(text.contains(&format!("Verdict: {verdict}")), "{text}");
    assert!(
        text.contains(&format!("Paired ({n} pairs, 1 layout, same seeds)")),
        "{text}"
    );
}

/// `sar compare --layouts` runs every team on each layout of the floor with the same seeds:
/// runs per (layout, team, seed), distinct layouts, the paired section over layouts, and a
/// verdict that speaks of layouts (or of the bound when the ground team never finished).
#[test]
fn compare_runs_every_team_on_every_layout() {
    let out = json(&[
        "compare",
        "--scenario",
        "scenario-1",
        "--seeds",
        "0..2",
        "--layouts",
        "3",
        "--rocks",
        "4..8",
        "--victims",
        "2..3",
        "--layout-seed",
        "5",
        "--time-limit",
        "200",
        "--json",
    ]);
    let runs = out["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 3 * 2 * 2);
    for layout in 0..3u64 {
        for team in ["uav_ugv", "slam_ugv"] {
            let seeds: Vec<u64> = runs
                .iter()
                .filter(|r| r["layout"] == layout && r["team"] == team)
                .map(|r| r["seed"].as_u64().unwrap())
                .collect();
            assert_eq!(seeds, [0, 1], "layout {layout} {team}");
        }
    }
    let l = &out["layouts"];
    assert_eq!(
        (l["count"].as_u64(), l["seed"].as_u64()),
        (Some(3), Some(5))
    );
    assert_eq!(l["rocks"], serde_json::json!([4, 8]));
    let hashes: std::collections::BTreeSet<&str> = l["hashes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|h| h.as_str().unwrap())
        .collect();
    assert_eq!(hashes.len(), 3);
    let p = &out["paired"];
    assert_eq!(
        (p["pairs"].as_u64(), p["layouts"].as_u64()),
        (Some(6), Some(3))
    );
    let verdict = out["verdict"].as_str().unwrap();
    if p["ground_never_done"] == true {
        assert!(
            verdict.starts_with("The ground team (slam_ugv) never rescued everyone within 200 s"),
            "{verdict}"
        );
    } else {
        assert!(
            verdict.starts_with("On 3 layouts of scenario-1's floor (6 pairs)"),
            "{verdict}"
        );
    }
    // The same arguments give the same layouts and results.
    let again = json(&[
        "compare",
        "--scenario",
        "scenario-1",
        "--seeds",
        "0..2",
        "--layouts",
        "3",
        "--rocks",
        "4..8",
        "--victims",
        "2..3",
        "--layout-seed",
        "5",
        "--time-limit",
        "200",
        "--json",
    ]);
    assert_eq!(again["layouts"], out["layouts"]);
    assert_eq!(again["comparison"], out["comparison"]);
    // Bad layout flags are one-line errors naming the flag.
    assert!(
        one_line_error(&[
            "compare",
            "--scenario",
            "scenario-1",
            "--seeds",
            "0..2",
            "--layouts",
            "0"
        ])
        .contains("--layouts")
    );
    assert!(
        one_line_error(&[
            "compare",
            "--scenario",
            "scenario-1",
            "--seeds",
            "0..2",
            "--layouts",
            "2",
            "--rocks",
            "9..3"
        ])
        .contains("--rocks")
    );
    assert!(
        one_line_error(&[
            "compare",
            "--scenario",
            "scenario-1",
            "--seeds",
            "0..2",
            "--teams",
            "slam_ugv,uav_ugv"
        ])
        .contains("--teams")
    );
}
