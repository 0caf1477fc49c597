//! `sar report` end to end: a small site report from flags runs every composition on the
//! same layouts and prints the verdict first, then the ranked table; `--json` is the API's
//! view, the same from a JSON request as from the flags; bad flags fail on one line
//! naming the flag.

use serde_json::Value;

use super::{json, ok, one_line_error};

const FLAGS: &[&str] = &[
    "report",
    "--scenario",
    "scenario-1",
    "--compositions",
    "explorer_ugv,uav_ugv",
    "--layouts",
    "2",
    "--victims",
    "2",
    "--time-limit",
    "40",
    "--deadline",
    "30",
    "--level",
    "0.5",
];

#[test]
fn a_small_report_from_flags_leads_with_its_verdict_and_ranks_its_table() {
    let mut args = FLAGS.to_vec();
    args.push("--json");
    let view = json(&args);
    assert_eq!(view["done"], true);
    assert_eq!(view["mission_count"], 4);
    assert_eq!(view["site"]["layouts"], 2);
    assert_eq!(view["site"]["victims"], serde_json::json!([2, 2]));
    let table = view["table"].as_array().unwrap();
    assert_eq!(table.len(), 2);
    assert!(table.iter().all(|r| r["n"] == 2), "{table:?}");
    let p = |r: &Value| r["within_deadline"]["probability"].as_f64().unwrap();
    assert!(p(&table[0]) >= p(&table[1]), "{table:?}");
    let verdict = view["verdict"].as_str().unwrap();
    assert!(
        verdict.starts_with("On scenario-1 (4 × 4 m), "),
        "{verdict}"
    );

    // The same report as the API's body: the same table.
    let body = r#"{"scenario": "scenario-1", "compositions": ["explorer_ugv", "uav_ugv"],
        "layouts": {"count": 2, "victims": [2, 2]}, "time_limit_s": 40, "deadline_s": 30,
        "level": 0.5}"#;
    let from_body = json(&["report", body, "--json"]);
    assert_eq!(from_body["table"], view["table"]);
    assert_eq!(from_body["verdict"], view["verdict"]);

    // Text: the verdict first, then the ranked table.
    let text = ok(FLAGS);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(verdict));
    assert!(text.contains("rank  team"), "{text}");
    let first_row = text
        .lines()
        .find(|l| l.trim_start().starts_with("1  "))
        .unwrap_or_else(|| panic!("a first row: {text}"));
    assert!(
        first_row.contains(table[0]["team"].as_str().unwrap()),
        "{text}"
    );
}

#[test]
fn bad_report_flags_fail_on_one_line_naming_the_flag() {
    let with = |extra: &[&'static str]| {
        let mut a = FLAGS.to_vec();
        a.extend_from_slice(extra);
        a
    };
    for (args, flag) in [
        (with(&["--level", "1.5"]), "--level"),
        (with(&["--deadline", "0"]), "--deadline"),
        (with(&["--deadline", "100"]), "--deadline"),
        (with(&["--cost-uav", "-1"]), "--cost-uav"),
        (with(&["--compositions", "9uav_1ugv"]), "--compositions"),
    ] {
        // A flag given twice: clap keeps the last for these, so the bad value is read.
        let err = one_line_error(&args);
        assert!(err.contains(flag), "{args:?}: {err}");
    }
    let err = one_line_error(&["report", "--layouts", "2"]);
    assert!(err.contains("--scenario"), "{err}");
}
