//! What a planner decides from, in a real browser against the real server: the missions of
//! one batch have distinct short ids; a negative seed is refused in plain words next to the
//! field on the mission form and on the sweep form (and the API's own message about it
//! reads the same once translated), zero repeats are refused, and both forms start from the
//! service's defaults; the replay's timeline markers seek to their event; a finished
//! mission shows every victim reached (100 %) and words that match its end; a batch whose
//! ground team never rescued everyone shows the UAV/SLAM ratio as a bound ("at most",
//! "≥"), above the fold at 1400 × 1000, with the service's verdict and warnings when it
//! sends them; the helpers behind these (short ids, line and column of bad JSON, the
//! plain-word checks, bound readings, axis ranges, timeline lanes) give hand-computed values.

use std::time::Duration;

use crate::chromium::Browser;
use crate::dashboard::{
    ONE_BROWSER, SHORT, Service, no_errors, open_launch, service, shot, type_into,
};
use fantoccini::Locator;
use serde_json::{Value, json};

/// The page's handling of any `verdict`, `warnings` and `paired` (beyond the ones a given
/// run produces) is checked by replacing them in the service's real answers in the page's
/// `fetch` (the comparison groups of `/api/comparisons` and the first point of
/// `/api/sweeps/{id}`).
const WITH_VERDICTS: &str = r#"
const real = window.fetch;
window.fetch = async (input, init) => {
  const res = await real(input, init);
  const path = new URL(String(input), location.href).pathname;
  const groups = path === '/api/comparisons';
  const sweep = /^\/api\/sweeps\/[0-9a-f-]{36}$/.test(path);
  if (!res.ok || !(groups || sweep)) return res;
  const j = await res.json();
  const add = (g) => Object.assign(g, {
    verdict: 'The drone-assisted team rescues everyone sooner in every pair of runs.',
    warnings: [{code: 'censored_at_limit', message: 'The ground team stopped at the limit in every run.'},
               {code: 'few_pairs', message: 'Only a few pairs of runs.'}],
    paired: {pairs: 2, difference_s: -80.5},
  });
  if (groups) j.groups.forEach(add); else if (j.points.length) { add(j.points[0]); (j.points[0].comparisons || []).forEach(add); }
  return new Response(JSON.stringify(j), {status: res.status, headers: {'content-type': 'application/json'}});
};
return true;
"#;

/// Submit a batch through the API and wait until it is done; returns its id.
async fn finished_batch(s: &Service, body: Value) -> anyhow::Result<String> {
    let (status, b) = s._app.post_json("/api/batches", &body).await;
    assert!(status < 300, "batch: {status} {b}");
    let id = b["id"].as_str().expect("a batch id").to_owned();
    s._app.wait_batch(&id).await;
    Ok(id)
}

/// Submit one mission through the API and wait until it has finished; returns it.
async fn finished_mission(s: &Service, body: Value) -> anyhow::Result<Value> {
    let (status, m) = s._app.post_json("/api/missions", &body).await;
    assert!(status < 300, "mission: {status} {m}");
    let id = m["id"].as_str().expect("a mission id").to_owned();
    Ok(s._app.wait_finished(&id).await)
}

#[tokio::test]
async fn the_missions_of_one_batch_have_distinct_short_ids() -> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    let batch = finished_batch(
        &s,
        json!({"scenario": "scenario-1", "teams": ["uav_ugv", "slam_ugv"], "count": 3, "time_limit_s": 20.0}),
    )
    .await?;
    b.goto(&format!("{}/#/missions?batch={batch}", s.base))
        .await?;
    let shown = b
        .wait_js(
            "six rows of the batch",
            "const r = [...document.querySelectorAll('#missions-body tr[data-id]')]; \
             return r.length === 6 && r.map(tr => [tr.dataset.id, tr.querySelector('.mission-id').textContent, tr.dataset.batch]);",
            SHORT,
        )
        .await?;
    let rows = shown.as_array().expect("rows");
    let mut names: Vec<&str> = rows.iter().map(|r| r[1].as_str().unwrap()).collect();
    for r in rows {
        let (id, short) = (r[0].as_str().unwrap(), r[1].as_str().unwrap());
        assert_eq!(short.len(), 8, "{short}");
        assert!(
            id.replace('-', "").ends_with(short),
            "{short} is the tail of {id}"
        );
        assert_eq!(r[2], batch.as_str(), "each row names its batch");
    }
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), 6, "short ids repeat within the batch: {shown}");
    // The time-ordered prefix is what they share: the old short id could not tell them apart.
    let prefixes: std::collections::BTreeSet<String> = rows
        .iter()
        .map(|r| r[0].as_str().unwrap()[..6].to_owned())
        .collect();
    assert!(
        prefixes.len() < 6,
        "UUIDv7 ids of one batch share their time prefix"
    );
    // The batch, noise and victims columns are filled in.
    let cells = b
        .js(
            "const tr = document.querySelector('#missions-body tr[data-id]'); \
             return [...tr.children].map(td => td.dataset.label + '=' + td.textContent.trim());",
        )
        .await?;
    let text = cells.to_string();
    assert!(
        text.contains(&format!("batch={}", &batch.replace('-', "")[24..])),
        "{text}"
    );
    assert!(text.contains("noise=on"), "the service's default: {text}");
    // The batch's progress counts missions, not time.
    let progress = b
        .wait_js(
            "the batch's progress line",
            "const p = document.getElementById('batch-progress'); return p && p.textContent;",
            SHORT,
        )
        .await?;
    assert_eq!(progress, "6 of 6 missions ended. ");
    shot(&b, "missions-batch").await?;
    no_errors(&b.console_errors(|_| false).await?);
    b.close().await;
    Ok(())
}

#[tokio::test]
async fn a_negative_seed_is_refused_in_plain_words_on_the_mission_and_sweep_forms()
-> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    b.resize(1400, 1000).await?;
    open_launch(&b, &s).await?;
    // The Launch button is above the fold at 1400 × 1000, and no option label is cut.
    let layout = b
        .wait_js(
            "the launch form laid out",
            "const r = document.querySelector('form button[type=submit]').getBoundingClientRect();              const ctx = document.createElement('canvas').getContext('2d');              const cut = [...document.querySelectorAll('form select')].filter(s => s.offsetParent).filter(s => {                ctx.font = getComputedStyle(s).font;                return [...s.options].some(o => ctx.measureText(o.text).width > s.clientWidth - 28); }).map(s => s.name);              return r.height > 0 && [r.bottom <= 1000, cut];",
            SHORT,
        )
        .await?;
    assert_eq!(
        layout,
        json!([true, []]),
        "launch button below the fold or labels cut"
    );
    // Custom JSON: the preview no longer shows the last named scenario.
    b.wait_css("select[name=scenario]", SHORT)
        .await?
        .select_by_value("__custom__")
        .await?;
    let preview = b
        .js("const p = document.getElementById('map-preview'); return [p.dataset.shows, p.querySelector('canvas').hidden];")
        .await?;
    assert_eq!(
        preview,
        json!(["", true]),
        "custom mode still draws scenario-1"
    );
    b.wait_css("select[name=scenario]", SHORT)
        .await?
        .select_by_value("scenario-1")
        .await?;
    // One set of defaults: the service's (600 s, noise on).
    let mission_defaults = b
        .js("return [document.querySelector('input[name=time_limit_s]').value, document.getElementById('f-noise').checked];")
        .await?;
    assert_eq!(mission_defaults, json!(["600", true]));

    type_into(&b, "input[name=seed]", "-5").await?;
    b.client
        .find(Locator::Css("form button[type=submit]"))
        .await?
        .click()
        .await?;
    let msg = b
        .wait_js(
            "the seed field's error",
            "return document.getElementById('err-seed').textContent;",
            SHORT,
        )
        .await?;
    assert_eq!(msg, "Seed must be a whole number, 0 or more.");
    let next_to = b
        .js("const e = document.getElementById('err-seed'); return e.closest('[data-field]').dataset.field === 'seed' && document.querySelector('input[name=seed]').getAttribute('aria-invalid');")
        .await?;
    assert_eq!(next_to, "true", "the error sits at the seed field");
    assert_eq!(b.js("return location.hash;").await?, "#/launch");

    // Zero repeats are refused, not silently one mission.
    type_into(&b, "input[name=seed]", "3").await?;
    type_into(&b, "input[name=repeats]", "0").await?;
    b.client
        .find(Locator::Css("form button[type=submit]"))
        .await?
        .click()
        .await?;
    let msg = b
        .wait_js(
            "the repeats field's error",
            "return document.getElementById('err-repeats').textContent;",
            SHORT,
        )
        .await?;
    assert_eq!(msg, "Repeats must be a whole number, from 1 to 1000.");
    assert_eq!(
        b.js("return document.getElementById('err-seed').textContent;")
            .await?,
        ""
    );
    assert_eq!(b.js("return location.hash;").await?, "#/launch");
    shot(&b, "launch-plain-errors").await?;

    // The API's own words for a negative seed read the same once translated.
    let (status, err) = s
        ._app
        .post_json(
            "/api/missions",
            &json!({"scenario": "scenario-1", "seed": -5}),
        )
        .await;
    assert_eq!(status, 422, "{err}");
    assert_eq!(err["error"]["field"], "seed");
    let api_message = err["error"]["message"]
        .as_str()
        .expect("a message")
        .to_owned();
    let translated = b
        .client
        .execute_async(
            "const done = arguments[arguments.length - 1]; \
             import('/js/words.js').then(w => done(w.plainMessage(arguments[0], 'Seed'))).catch(e => done(String(e)));",
            vec![json!(api_message)],
        )
        .await?;
    let translated = translated.as_str().unwrap_or_default().to_owned();
    assert!(
        translated.starts_with("Seed must be a whole number, 0 or more"),
        "{api_message} → {translated}"
    );

    // The sweep form: the same defaults, and its seed field speaks the same way.
    b.wait_css("#mode-sweep", SHORT).await?.click().await?;
    b.wait_js(
        "scenarios listed in the sweep form",
        "return [...document.querySelectorAll('#sw-scenario option')].some(o => o.value === 'scenario-1');",
        SHORT,
    )
    .await?;
    let sweep_defaults = b
        .js("return [document.getElementById('sw-limit').value, document.getElementById('sw-noise').checked];")
        .await?;
    assert_eq!(
        sweep_defaults, mission_defaults,
        "the two forms' defaults differ"
    );
    type_into(&b, "#sw-seed-start", "-5").await?;
    b.wait_css("#sweep-launch", SHORT).await?.click().await?;
    let msg = b
        .wait_js(
            "the sweep seed field's error",
            "return document.getElementById('sw-err-seed_start').textContent;",
            SHORT,
        )
        .await?;
    assert_eq!(msg, "First seed must be a whole number, 0 or more.");
    let invalid = b
        .js("return document.getElementById('sw-seed-start').getAttribute('aria-invalid');")
        .await?;
    assert_eq!(invalid, "true");
    // Zero seeds, next to the Seeds field (not under the buttons).
    type_into(&b, "#sw-seed-start", "0").await?;
    type_into(&b, "#sw-count", "0").await?;
    b.wait_css("#sweep-launch", SHORT).await?.click().await?;
    let msg = b
        .wait_js(
            "the seeds field's error",
            "return document.getElementById('sw-err-count').textContent;",
            SHORT,
        )
        .await?;
    assert_eq!(msg, "Seeds must be a whole number, from 1 to 100000.");
    assert_eq!(
        b.js("return document.getElementById('sweep-error').textContent;")
            .await?,
        ""
    );
    assert!(
        b.js("return location.hash;")
            .await?
            .as_str()
            .unwrap_or_default()
            .starts_with("#/launch"),
        "a refused sweep stays on the form"
    );
    // The API's 422 about an axis value, in plain words next to that axis.
    type_into(&b, "#sw-count", "1").await?;
    b.js("const a = document.querySelector('#sw-axis-0'); a.value = 'radio.loss'; return true;")
        .await?;
    type_into(&b, "#sw-values-0", "0, 1.5").await?;
    b.wait_css("#sweep-launch", SHORT).await?.click().await?;
    let msg = b
        .wait_js(
            "the axis field's error",
            "return document.getElementById('sw-err-axis-0').textContent;",
            SHORT,
        )
        .await?;
    let msg = msg.as_str().unwrap_or_default();
    assert!(
        msg.starts_with("The values of axis 1 (radio.loss): “1.5” must be"),
        "{msg}"
    );
    assert_eq!(
        b.js("return document.getElementById('sw-err-count').textContent;")
            .await?,
        ""
    );
    shot(&b, "sweep-plain-errors").await?;

    // The Sweeps list says what each sweep varied, and over which values.
    let (status, sweep) = s
        ._app
        .post_json(
            "/api/sweeps",
            &json!({"base": {"scenario": "scenario-1", "time_limit_s": 10.0}, "axes": {"radio.loss": [0, 0.5], "ugv_start": ["on_report", "after_search"]}, "teams": ["uav_ugv"], "count": 1}),
        )
        .await;
    assert!(status < 300, "{status} {sweep}");
    b.goto(&format!("{}/#/sweeps", s.base)).await?;
    let swept = b
        .wait_js(
            "the sweep's axes in the list",
            "const td = document.querySelector('#sweep-list td.sweep-axes'); return td && td.querySelector('[data-axis]') && td.textContent;",
            SHORT,
        )
        .await?;
    assert_eq!(
        swept,
        "radio.loss 0–0.5 (2 values) × ugv_start ∈ {on_report, after_search}"
    );
    // A sweep point's verdict and warnings lead its page.
    let sweep_id = sweep["id"].as_str().expect("a sweep id");
    b.js(WITH_VERDICTS).await?;
    b.js(&format!(
        "location.hash = '#/sweeps/{sweep_id}'; return true;"
    ))
    .await?;
    let verdict = b
        .wait_js(
            "the sweep point's verdict",
            "const v = document.querySelector('#sweep-verdicts [data-verdict]'); return v && !v.closest('[hidden]') && [v.closest('[data-point]').dataset.point, v.textContent,              [...v.closest('[data-point]').querySelectorAll('[data-warning]')].map(w => w.dataset.warning),              document.getElementById('sweep-verdicts').compareDocumentPosition(document.getElementById('sweep-charts')) === Node.DOCUMENT_POSITION_FOLLOWING];",
            SHORT,
        )
        .await?;
    assert_eq!(
        verdict,
        json!([
            "0",
            "The drone-assisted team rescues everyone sooner in every pair of runs.",
            ["censored_at_limit", "few_pairs"],
            true
        ])
    );
    // The only console error allowed is the browser's note of the sweep's 422.
    no_errors(
        &b.console_errors(|e| {
            e.source == "network"
                && e.message.contains("/api/sweeps")
                && e.message.contains("status of 422")
        })
        .await?,
    );
    b.close().await;
    Ok(())
}

#[tokio::test]
async fn timeline_markers_seek_the_replay_to_their_event() -> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    let m = finished_mission(
        &s,
        json!({"scenario": "scenario-1", "team": "uav_ugv", "seed": 7}),
    )
    .await?;
    let id = m["id"].as_str().unwrap().to_owned();
    let (_, recorded) = s._app.get_json(&format!("/api/missions/{id}/events")).await;
    let events = recorded["events"].as_array().expect("events");
    let arrivals: Vec<f64> = events
        .iter()
        .filter(|e| e["kind"] == "victim_reached")
        .map(|e| e["t"].as_f64().unwrap())
        .collect();
    assert!(!arrivals.is_empty(), "the mission reached a victim");
    let detections = events
        .iter()
        .filter(|e| e["kind"] == "victim_detected")
        .count();

    b.resize(1400, 1000).await?;
    b.goto(&format!("{}/#/replay/{id}", s.base)).await?;
    let n = b
        .wait_js(
            "the timeline's arrival markers",
            "return window.sarReplay && window.sarReplay.frames > 1 && document.querySelectorAll('#timeline [data-marker=arrival]').length;",
            SHORT,
        )
        .await?;
    assert_eq!(
        n.as_u64(),
        Some(arrivals.len() as u64),
        "one marker per arrival"
    );
    let d = b
        .js("return document.querySelectorAll('#timeline [data-marker=detection]').length;")
        .await?;
    assert_eq!(
        d.as_u64(),
        Some(detections as u64),
        "one marker per detection"
    );
    assert_eq!(
        b.js("return document.getElementById('log-title').textContent;")
            .await?,
        "Events (recorded)"
    );
    assert_eq!(b.js("return window.sarReplay.index;").await?, 0);

    // Click the last arrival: the replay shows the last frame at or before it.
    let markers = b
        .client
        .find_all(Locator::Css("#timeline [data-marker=arrival]"))
        .await?;
    let last = markers.last().expect("an arrival marker");
    let t: f64 = last.attr("data-t").await?.unwrap_or_default().parse()?;
    last.click().await?;
    let shown = b
        .wait_js(
            "the replay at the marker",
            "const r = window.sarReplay; return r.index > 0 && [r.t, r.index];",
            SHORT,
        )
        .await?;
    let at = shown[0].as_f64().unwrap();
    assert!(
        at <= t + 1e-6 && at > t - 0.5,
        "seeked to {at} s for a marker at {t} s"
    );
    let cursor: f64 = b
        .js("return document.getElementById('timeline-cursor').dataset.t;")
        .await?
        .as_str()
        .unwrap_or_default()
        .parse()?;
    assert!(
        (cursor - at).abs() < 1e-3,
        "the cursor follows ({cursor} vs {at})"
    );

    // An earlier marker seeks back.
    let first = b
        .client
        .find(Locator::Css("#timeline [data-marker=detection]"))
        .await?;
    let t0: f64 = first.attr("data-t").await?.unwrap_or_default().parse()?;
    first.click().await?;
    let back = b
        .wait_js(
            "the replay back at the first detection",
            &format!(
                "const r = window.sarReplay; return r.t <= {t0} + 1e-6 && r.t > {t0} - 0.5 && r.t;"
            ),
            SHORT,
        )
        .await?;
    assert!(back.as_f64().unwrap() < at, "seeked back");
    // The time-series plots are drawn with data.
    let plots = b
        .js("return [...document.querySelectorAll('#timeline .timeline-plot')].map(p => p.dataset.plot + ':' + p.querySelectorAll('path[data-series]').length);")
        .await?;
    assert_eq!(plots, json!(["dist:1", "speed:1", "victims:2"]));
    // The arena zooms in and back out to the whole arena.
    let zoom = "return Number(document.getElementById('replay-canvas').dataset.zoom);";
    assert_eq!(b.js(zoom).await?, 1);
    b.client
        .find(Locator::Css(".zoom-controls button[aria-label='Zoom in']"))
        .await?
        .click()
        .await?;
    assert_eq!(b.js(zoom).await?, 1.5);
    b.client
        .find(Locator::Css(
            ".zoom-controls button[aria-label='Show the whole arena']",
        ))
        .await?
        .click()
        .await?;
    assert_eq!(b.js(zoom).await?, 1);
    shot(&b, "replay-timeline").await?;
    no_errors(&b.console_errors(|_| false).await?);
    b.close().await;
    Ok(())
}

#[tokio::test]
async fn a_finished_mission_shows_every_victim_reached_and_words_that_match() -> anyhow::Result<()>
{
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    let m = finished_mission(
        &s,
        json!({"scenario": "scenario-1", "team": "uav_ugv", "seed": 7}),
    )
    .await?;
    let id = m["id"].as_str().unwrap().to_owned();
    assert_eq!(m["result"]["outcome"], "success", "{}", m["result"]);
    let total = m["result"]["victims"].as_array().expect("victims").len() as u64;

    b.resize(1400, 1000).await?;
    b.goto(&format!("{}/#/live/{id}", s.base)).await?;
    let progress = b
        .wait_js(
            "the finished mission's progress",
            "const p = document.getElementById('sim-progress'); return document.getElementById('result-summary') && document.querySelectorAll('#timeline path[data-series]').length > 0 \
             && [Number(p.dataset.reached), Number(p.dataset.total), p.value / p.max, document.getElementById('sim-progress-text').textContent, document.getElementById('mission-phase').textContent];",
            Duration::from_secs(30),
        )
        .await?;
    assert_eq!(
        progress,
        json!([
            total,
            total,
            1,
            format!("{total} of {total} victims reached"),
            "done"
        ]),
        "progress of a finished mission"
    );
    // The panel's words match the picture: detected (not "tagged") and reached.
    let victims = b
        .js("return [...document.querySelectorAll('.panel dl.kv dt')].find(d => d.textContent === 'Victims').nextElementSibling.textContent;")
        .await?;
    assert_eq!(
        victims,
        json!(format!("{total}/{total} detected, {total}/{total} reached"))
    );
    // The UAV's last recorded phase wins over the last frame's state.
    let (_, recorded) = s._app.get_json(&format!("/api/missions/{id}/events")).await;
    let last_uav_phase = recorded["events"]
        .as_array()
        .unwrap()
        .iter()
        .rfind(|e| e["kind"] == "phase_changed" && e["agent"] == "uav")
        .map(|e| e["phase"].as_str().unwrap().to_owned())
        .expect("a UAV phase event");
    let uav = b
        .js("return document.getElementById('uav-state').textContent;")
        .await?;
    let uav = uav.as_str().unwrap_or_default();
    assert!(
        uav.starts_with(&last_uav_phase),
        "UAV panel {uav:?} vs the log's {last_uav_phase}"
    );
    assert_eq!(
        uav.contains("waypoint"),
        last_uav_phase == "flying",
        "{uav}"
    );
    // A successful run never shows a bare dash for its rescue time.
    let rescue = b
        .js("return [...document.querySelectorAll('#result-summary dt')].find(d => d.textContent === 'rescue time').nextElementSibling.textContent;")
        .await?;
    assert_ne!(rescue, "–");
    shot(&b, "live-finished").await?;

    // The Missions page: the same 100 % in its victims column.
    b.goto(&format!("{}/#/missions", s.base)).await?;
    let cell = b
        .wait_js(
            "the mission's victims cell",
            &format!("const td = document.querySelector(\"#missions-body tr[data-id='{id}'] td[data-reached]\"); return td && [Number(td.dataset.reached), Number(td.dataset.total)];"),
            SHORT,
        )
        .await?;
    assert_eq!(cell, json!([total, total]));
    no_errors(&b.console_errors(|_| false).await?);
    b.close().await;
    Ok(())
}

#[tokio::test]
async fn a_ground_team_that_never_finished_makes_the_ratio_a_bound() -> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    // 150 s: the drone-assisted team rescues everyone, the SLAM robot alone never does.
    let batch = finished_batch(
        &s,
        json!({"scenario": "scenario-1", "teams": ["uav_ugv", "slam_ugv"], "count": 2, "time_limit_s": 150.0}),
    )
    .await?;
    let (_, api) = s
        ._app
        .get_json(&format!("/api/comparisons?batch={batch}"))
        .await;
    let group = &api["groups"][0];
    let (uav, slam) = (&group["teams"]["uav_ugv"], &group["teams"]["slam_ugv"]);
    assert_eq!(
        slam["succeeded"], 0,
        "the ground team must never finish here: {slam}"
    );
    assert!(
        uav["succeeded"].as_u64().unwrap_or(0) > 0,
        "the drone team finishes: {uav}"
    );
    let ratio = group["uav_slam_rmst"]["ratio"]
        .as_f64()
        .expect("an RMST ratio");

    b.resize(1400, 1000).await?;
    b.goto(&format!("{}/#/compare?batch={batch}", s.base))
        .await?;
    let bound = b
        .wait_js(
            "the bound label",
            "const e = document.querySelector('.cmp-group .ratio-bound'); return e && [e.dataset.bound, Number(e.dataset.ratio), e.textContent, e.getBoundingClientRect().bottom];",
            SHORT,
        )
        .await?;
    assert_eq!(bound[0], "upper");
    assert!((bound[1].as_f64().unwrap() - ratio).abs() < 1e-9);
    let text = bound[2].as_str().unwrap();
    assert!(text.contains(&format!("at most {ratio:.2}")), "{text}");
    assert!(text.contains(&format!("≥ {:.1}×", 1.0 / ratio)), "{text}");
    assert!(
        bound[3].as_f64().unwrap() <= 1000.0,
        "the bound is above the fold: {bound}"
    );
    // The ground team's time is labelled as at least the limit; the chart draws a bound.
    let slam_rmst = b
        .js("const c = document.querySelector('.cmp-team[data-team=slam_ugv]'); return [c.dataset.bound, c.querySelector('.rmst').textContent];")
        .await?;
    assert_eq!(slam_rmst[0], "lower");
    assert!(
        slam_rmst[1].as_str().unwrap().starts_with("≥ 150.0 s"),
        "{slam_rmst}"
    );
    let chart = b
        .js("const c = document.querySelector('svg.ratio-chart[data-bound=upper]'); return c && c.querySelector('.bound-label').textContent;")
        .await?;
    assert!(
        chart.as_str().unwrap_or_default().starts_with("≤ "),
        "{chart}"
    );
    // No "sooner" claim beyond the bound.
    let line = b
        .js("return document.querySelector('.rmst-ratio').textContent;")
        .await?;
    assert!(
        !line.as_str().unwrap_or_default().contains("sooner"),
        "{line}"
    );
    // The rescue curves end near the action, the limit marked.
    let limit = b
        .js("return document.querySelectorAll('svg.curves .limit').length;")
        .await?;
    assert_eq!(limit, 1, "the time limit is marked once");
    // The service's verdict and warnings come first: a bound, since the ground team
    // never finished, and the warning that says so.
    let v = group["verdict"].as_str().expect("the service's verdict");
    assert!(
        v.starts_with("The ground team (slam_ugv) never rescued everyone within 150 s"),
        "{v}"
    );
    let shown = b
        .js("return document.querySelector('.cmp-group [data-verdict]').textContent;")
        .await?;
    assert_eq!(shown, v);
    let top = b.js("return document.querySelector('.cmp-group [data-verdict]').getBoundingClientRect().bottom;").await?;
    assert!(
        top.as_f64().unwrap() <= 1000.0,
        "the verdict is above the fold"
    );
    let ws = group["warnings"]
        .as_array()
        .expect("the service's warnings");
    let codes = b
        .js("return [...document.querySelectorAll('.cmp-group [data-warning]')].map(w => w.dataset.warning);")
        .await?;
    let want: Vec<&str> = ws.iter().map(|w| w["code"].as_str().unwrap()).collect();
    assert!(want.contains(&"censored_at_limit"), "{want:?}");
    assert_eq!(codes, json!(want));
    shot(&b, "compare-bound").await?;

    // The service's verdict, warnings and paired figures, once it sends them, lead the
    // group: before the team cards and the charts, above the fold.
    b.js(WITH_VERDICTS).await?;
    b.js(&format!(
        "location.hash = '#/compare?batch={batch}&along='; return true;"
    ))
    .await?;
    let shown = b
        .wait_js(
            "the verdict, warnings and paired figures",
            "const g = document.querySelector('.cmp-group'); const v = g && g.querySelector('[data-verdict]');              return v && [v.textContent, [...g.querySelectorAll('[data-warning]')].map(w => w.dataset.warning),              !!g.querySelector('[data-paired]'), v.getBoundingClientRect().bottom <= 1000,              v.compareDocumentPosition(g.querySelector('.cmp-teams')) === Node.DOCUMENT_POSITION_FOLLOWING];",
            SHORT,
        )
        .await?;
    assert_eq!(
        shown,
        json!([
            "The drone-assisted team rescues everyone sooner in every pair of runs.",
            ["censored_at_limit", "few_pairs"],
            true,
            true,
            true
        ])
    );
    shot(&b, "compare-verdict").await?;
    no_errors(&b.console_errors(|_| false).await?);
    b.close().await;
    Ok(())
}

#[tokio::test]
async fn planner_helpers_match_hand_computed_values() -> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    b.goto(&format!("{}/#/launch", s.base)).await?;
    let r = b
        .client
        .execute_async(
            r#"const done = arguments[arguments.length - 1];
            Promise.all([import('/js/util.js'), import('/js/words.js'), import('/js/verdict.js'), import('/js/pages/sweeps.js'), import('/js/timeline.js')])
              .then(([util, words, verdict, sweeps, timeline]) => {
                const team = (n, succeeded) => ({n, succeeded});
                const g = (uav, slam, ratio) => ({teams: {uav_ugv: uav, slam_ugv: slam}, rmst: {ratio, ratio_ci95: [ratio, ratio]}});
                let parseError = null;
                try { JSON.parse('{\n  "a": 1,\n}'); } catch (e) { parseError = words.badJsonSentence(e, '{\n  "a": 1,\n}'); }
                done({
                  short: util.shortId('01a2a523-0000-7000-8000-00000000abcd'),
                  name: util.missionName({id: 'x', batch_id: '01a2a523-0000-7000-8000-0000feedbeef', request: {team: 'uav_ugv', seed: 3}}, (t) => t.toUpperCase()),
                  lc: [words.lineColumn('ab\ncd', 4), words.lineColumn('abc', 0)],
                  parseError,
                  api: words.plainMessage('malformed JSON: expected value at line 2 column 8', 'Body'),
                  seeds: [words.wholeNumberError('-1', 'Seed', {optional: true}), words.wholeNumberError('', 'Seed', {optional: true}), words.wholeNumberError('1.5', 'Repeats', {min: 1, max: 10})],
                  limit: [words.numberError('0', 'Time limit', {min: 0, max: 3600, unit: 's'}), words.numberError('60', 'Time limit', {min: 0, max: 3600, unit: 's'})],
                  readings: [
                    verdict.ratioReading(g(team(2, 2), team(2, 0), 0.25)).kind,
                    verdict.ratioReading(g(team(2, 0), team(2, 2), 4)).kind,
                    verdict.ratioReading(g(team(2, 0), team(2, 0), 1)).kind,
                    verdict.ratioReading(g(team(2, 1), team(2, 1), 0.5)).kind,
                    verdict.ratioReading(g(team(2, 2), team(2, 0), 0.25)).short,
                  ],
                  ranges: [sweeps.axisRange([0, 0.2, 0.5]), sweeps.axisRange(['a', 'b']), sweeps.axisRange([1, 2, 3, 4, 5].map(String))],
                  lanes: ['victim_detected', 'message_sent', 'victim_reached', 'target_abandoned', 'collision', 'message_received'].map((kind) => timeline.laneOf({kind})),
                  detour: timeline.laneOf({kind: 'phase_changed', phase: 'avoid_obstacle'}),
                });
              })
              .catch((e) => done({error: String(e)}));"#,
            vec![],
        )
        .await?;
    assert_eq!(r["error"], Value::Null, "{r}");
    assert_eq!(
        r["short"], "0000abcd",
        "the random tail, not the time prefix"
    );
    assert_eq!(r["name"], "batch feedbeef · UAV_UGV · seed 3");
    assert_eq!(
        r["lc"],
        json!([{"line": 2, "column": 2}, {"line": 1, "column": 1}])
    );
    let parse = r["parseError"].as_str().unwrap_or_default();
    assert!(
        parse.starts_with("The JSON is not valid at line 3, column 1"),
        "{parse}"
    );
    assert_eq!(
        r["api"],
        "The JSON is not valid at line 2, column 8 (expected value)."
    );
    assert_eq!(
        r["seeds"],
        json!([
            "Seed must be a whole number, 0 or more.",
            null,
            "Repeats must be a whole number, from 1 to 10."
        ])
    );
    assert_eq!(
        r["limit"],
        json!([
            "Time limit must be a number more than 0 s and at most 3600 s.",
            null
        ])
    );
    assert_eq!(
        r["readings"],
        json!(["upper", "lower", "both", "value", "≤ 0.25"])
    );
    assert_eq!(
        r["ranges"],
        json!(["0–0.5 (3 values)", "∈ {a, b}", "∈ {1, 2, … 5 values}"])
    );
    assert_eq!(
        r["lanes"],
        json!([
            "detection",
            "report",
            "arrival",
            "detour",
            "collision",
            null
        ])
    );
    assert_eq!(r["detour"], "detour");
    no_errors(&b.console_errors(|_| false).await?);
    b.close().await;
    Ok(())
}

/// A batch on layouts, launched from the form (Layouts 2, Repeats 2, both teams), runs every
/// team on each layout; its Compare page leads with the service's own verdict, warnings and
/// paired section for the layouts, above the fold.
#[tokio::test]
async fn a_batch_on_layouts_is_launched_and_leads_with_its_verdict() -> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    b.resize(1400, 1000).await?;
    open_launch(&b, &s).await?;
    crate::dashboard::launch_both_teams(
        &b,
        &[
            ("input[name=repeats]", "2"),
            ("input[name=layouts]", "2"),
            ("input[name=time_limit_s]", "90"),
        ],
        "Launch batch of 8 missions",
    )
    .await?;
    let batch = b
        .js("return new URLSearchParams(location.hash.split('?')[1]).get('batch');")
        .await?;
    let batch = batch.as_str().unwrap_or_default().to_owned();
    let done = s._app.wait_batch(&batch).await;
    assert_eq!(
        done["request"]["layouts"]["count"], 2,
        "{}",
        done["request"]
    );
    assert_eq!(done["counts"]["finished"], 8);
    let (_, api) = s
        ._app
        .get_json(&format!("/api/comparisons?batch={batch}"))
        .await;
    let group = &api["groups"][0];
    assert_eq!(group["layouts"], 2);
    assert_eq!(group["paired"]["layouts"], 2);
    let verdict = group["verdict"].as_str().expect("a verdict").to_owned();
    // The page shows the service's words, first, above the fold, with the paired figures.
    b.goto(&format!("{}/#/compare?batch={batch}", s.base))
        .await?;
    let shown = b
        .wait_js(
            "the verdict of the layouts",
            "const g = document.querySelector('.cmp-group'); const v = g && g.querySelector('[data-verdict]'); return v && [v.textContent, !!g.querySelector('[data-paired]'), v.getBoundingClientRect().bottom <= 1000, [...g.querySelectorAll('[data-warning]')].map(w => w.dataset.warning)];",
            Duration::from_secs(60),
        )
        .await?;
    let want: Vec<&str> = group["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["code"].as_str().unwrap())
        .collect();
    assert_eq!(shown, json!([verdict, true, true, want]));
    // The paired figures are the service's, each in its labelled row.
    let rows = b
        .js("return [...document.querySelectorAll('.cmp-group [data-paired] [data-row]')].map(r => [r.dataset.row, r.dataset.value, r.textContent]);")
        .await?;
    let rows = rows.as_array().expect("paired rows");
    let row = |name: &str| rows.iter().find(|r| r[0] == name).cloned();
    let paired = &group["paired"];
    for (name, field) in [
        ("pairs", "pairs"),
        ("first", "drone_win_rate"),
        ("difference", "difference_s"),
        ("ratio", "ratio"),
    ] {
        let Some(want) = paired[field].as_f64() else {
            assert!(row(name).is_none(), "{name}: no value, no row");
            continue;
        };
        let r = row(name).unwrap_or_else(|| panic!("a {name} row in {rows:?}"));
        let got: f64 = r[1].as_str().unwrap().parse().unwrap();
        assert!((got - want).abs() < 1e-9, "{name}: {got} vs {want}");
    }
    let pairs_text = row("pairs").unwrap()[2].as_str().unwrap().to_owned();
    assert!(pairs_text.contains("on 2 layouts"), "{pairs_text}");
    shot(&b, "compare-layouts").await?;
    no_errors(&b.console_errors(|_| false).await?);
    b.close().await;
    Ok(())
}

/// The Launch form's field-noise switches: all on by default (the service's default, so
/// nothing is sent), and a mission launched with two switched off is stored with exactly
/// those off.
#[tokio::test]
async fn field_noise_sources_are_switched_from_the_launch_form() -> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    open_launch(&b, &s).await?;
    let defaults = b
        .js("return ['tracks', 'gusts', 'camera'].map(k => document.getElementById('f-field-' + k).checked);")
        .await?;
    assert_eq!(defaults, json!([true, true, true]));
    b.client
        .find(Locator::Css("input[name=team][value=uav_ugv]"))
        .await?
        .click()
        .await?;
    for k in ["gusts", "camera"] {
        b.client
            .find(Locator::Css(&format!("#f-field-{k}")))
            .await?
            .click()
            .await?;
    }
    type_into(&b, "input[name=time_limit_s]", "5").await?;
    type_into(&b, "input[name=seed]", "4").await?;
    b.client
        .find(Locator::Css("form button[type=submit]"))
        .await?
        .click()
        .await?;
    let hash = b
        .wait_js(
            "the live view",
            "return location.hash.startsWith('#/live/') && location.hash;",
            SHORT,
        )
        .await?;
    let id = hash
        .as_str()
        .and_then(|h| h.strip_prefix("#/live/"))
        .expect("a mission id")
        .split(['?', '/'])
        .next()
        .unwrap()
        .to_owned();
    let m = s._app.wait_finished(&id).await;
    assert_eq!(
        m["request"]["field_noise"],
        json!({"tracks": true, "gusts": false, "camera": false}),
        "{}",
        m["request"]
    );
    assert_eq!(m["request"]["noise"], true);
    no_errors(&b.console_errors(|_| false).await?);
    b.close().await;
    Ok(())
}
