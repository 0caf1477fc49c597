//! The Sweep page of a sweep along a numeric axis (issue 36), in a real browser against the
//! real server: it leads with the crossover's sentence, says its warnings, draws the RMST
//! ratio on a log scale with the line at 1 and marks the crossing (and its interval) where
//! the service found one, and draws the deadline probabilities beside it.

use std::time::Duration;

use crate::chromium::Browser;
use crate::dashboard::{ONE_BROWSER, SHORT, no_errors, service, shot, type_into};
use serde_json::json;

const LONG: Duration = Duration::from_secs(400);

#[tokio::test]
async fn the_sweep_page_leads_with_the_crossover_and_marks_it() -> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    let body = json!({"base": {"scenario": "scenario-1", "time_limit_s": 900.0, "frame_rate_hz": 0.0,
                               "layouts": {"count": 3, "rocks_per_m2": 0.3, "victims": [2, 2], "seed": 7}},
                      "axes": {"layouts.arena_size_m": [4.0, 8.0, 12.0]},
                      "teams": ["uav_ugv", "explorer_ugv"], "seeds": [0], "deadline_s": 600.0});
    let (status, accepted) = s._app.post_json("/api/sweeps", &body).await;
    assert_eq!(status, 202, "{accepted}");
    let id = accepted["id"].as_str().unwrap().to_owned();
    let view = s._app.wait_sweep(&id).await;
    let c = &view["crossovers"][0];
    b.goto(&format!("{}/#/sweeps/{id}", s.base)).await?;
    b.wait_js(
        "the crossover panel",
        "return !!document.querySelector('#sweep-crossovers:not([hidden]) svg.chart.crossover');",
        LONG,
    )
    .await?;
    // The sentence first: the panel comes before the verdicts and the charts, and its
    // first paragraph is the service's sentence, carrying the crossing.
    let order = b
        .js("const ids = [...document.querySelectorAll('.panel[id]')].map(p => p.id); return ids.indexOf('sweep-crossovers') < ids.indexOf('sweep-verdicts') && ids.indexOf('sweep-crossovers') < ids.indexOf('sweep-charts');")
        .await?;
    assert_eq!(order, json!(true));
    let first = b
        .js("const p = document.querySelector('#sweep-crossovers p'); return [p.className, p.textContent, p.dataset.crossover];")
        .await?;
    assert!(
        first[0].as_str().unwrap().contains("crossover-sentence"),
        "{first}"
    );
    assert_eq!(first[1], c["sentence"]);
    let value = c["rmst_ratio"]["value"].as_f64();
    assert_eq!(
        first[2],
        json!(value.map_or(String::new(), |v| v.to_string()))
    );
    // Its warnings, by code.
    let codes = b
        .js("return [...document.querySelectorAll('#sweep-crossovers [data-warning]')].map(w => w.dataset.warning);")
        .await?;
    let want: Vec<&str> = c["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["code"].as_str().unwrap())
        .collect();
    assert_eq!(codes, json!(want));
    // The chart: the line at 1, one mark per crossing of the estimate, the interval when
    // the service has one, and the ratios it drew are the service's.
    let chart = b
        .js("const g = document.querySelector('#sweep-crossovers svg.crossover'); return { one: g.querySelectorAll('line.one').length, crossings: [...g.querySelectorAll('line.crossing')].map(l => Number(l.dataset.x)), ci: g.querySelector('rect.crossover-ci') ? JSON.parse(g.querySelector('rect.crossover-ci').dataset.ci95) : null, values: JSON.parse(g.querySelector('path.line').dataset.values), marked: g.dataset.crossover };")
        .await?;
    assert_eq!(chart["one"], 1);
    assert_eq!(chart["crossings"], c["rmst_ratio"]["crossings"]);
    assert_eq!(chart["ci"], c["rmst_ratio"]["ci95"]);
    let ratios: Vec<_> = c["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["ratio"].clone())
        .collect();
    assert_eq!(chart["values"], json!(ratios));
    assert_eq!(chart["marked"], first[2]);
    // The deadline view beside it: one line per side.
    let within = b
        .js("return [...document.querySelectorAll('#sweep-crossovers svg.sweep-line path.line')].map(p => p.dataset.team);")
        .await?;
    assert_eq!(within, json!(["within:uav_ugv", "within:explorer_ugv"]));
    shot(&b, "sweep-crossover").await?;
    no_errors(&b.console_errors(|_| false).await?);
    b.close().await;
    Ok(())
}

/// The sweep form asks for the deadline (checked against the time limit before the API
/// is asked) and takes a time limit beyond an hour (the service's limit is 6 h).
#[tokio::test]
async fn the_sweep_form_takes_a_deadline_and_a_two_hour_limit() -> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    b.goto(&format!("{}/#/launch?mode=sweep", s.base)).await?;
    b.wait_css("#sw-deadline", SHORT).await?;
    type_into(&b, "#sw-limit", "7200").await?;
    type_into(&b, "#sw-count", "1").await?;
    type_into(&b, "#sw-deadline", "8000").await?;
    b.wait_css("#sweep-preview-btn", SHORT)
        .await?
        .click()
        .await?;
    b.wait_js(
        "the deadline's error",
        "return document.querySelector('#sw-err-deadline_s').textContent.includes('at most 7200 s');",
        SHORT,
    )
    .await?;
    type_into(&b, "#sw-deadline", "3600").await?;
    // Two hours at the default rate are beyond the recording budget: record none.
    b.wait_css("#sweep-preview-btn", SHORT)
        .await?
        .click()
        .await?;
    b.wait_css("#sw-record-none-btn", SHORT)
        .await?
        .click()
        .await?;
    b.wait_css("#sweep-preview-btn", SHORT)
        .await?
        .click()
        .await?;
    b.wait_js(
        "the preview or an error",
        "return !!document.querySelector('#preview-count') || [...document.querySelectorAll('.field-error, #sweep-error')].some(e => e.textContent);",
        SHORT,
    )
    .await?;
    let errors = b
        .js("return [...document.querySelectorAll('.field-error, #sweep-error')].map(e => e.textContent).filter(Boolean);")
        .await?;
    assert_eq!(errors, json!([]));
    // The budget's refusal is a 422 the form answered; nothing else went wrong.
    no_errors(
        &b.console_errors(|e| {
            e.message.contains("/api/sweeps/preview") && e.message.contains("422")
        })
        .await?,
    );
    b.close().await;
    Ok(())
}
