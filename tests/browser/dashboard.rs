//! The dashboard works in a real browser against the real server: a `uav_ugv` mission
//! launched from the form streams live frames (the drawn UAV moves) and shows its result,
//! and its replay draws the UAV's battery;
//! a small two-team batch fills the Compare page with both teams' numbers; a bad seed gets
//! the API's message next to the seed field (submitted with the keyboard only); no page
//! logs a console error.
//! Headless Chromium via chromedriver; skipped with a message when they are missing, unless
//! `SAR_REQUIRE_BROWSER=1`. Screenshots of every page go to `target/screenshots/`.

use std::time::Duration;

use crate::chromium::{Browser, ConsoleEntry};
use crate::support::spawn_app;
use fantoccini::Locator;
use fantoccini::key::Key;

/// One Chromium at a time (2 cores are shared by everyone): tests take this lock.
pub(crate) static ONE_BROWSER: tokio::sync::Mutex<()> = tokio::sync::Mutex::const_new(());

pub(crate) const SHORT: Duration = Duration::from_secs(15);

/// Base URL of the service under test: the real app on 127.0.0.1:0.
pub(crate) struct Service {
    pub(crate) _app: crate::support::TestApp,
    pub(crate) base: String,
}

pub(crate) async fn service() -> Service {
    let app = spawn_app().await;
    let base = app.url("");
    Service { _app: app, base }
}

pub(crate) fn no_errors(errors: &[ConsoleEntry]) {
    assert!(errors.is_empty(), "browser console errors: {:#?}", errors);
}

/// Screenshot the page as `name`, after checking that no JavaScript placeholder value
/// (`null`, `undefined`, `NaN`, `[object Object]`) leaked into the visible text.
pub(crate) async fn shot(b: &Browser, name: &str) -> anyhow::Result<()> {
    let leaked = b
        .js(r"return (document.body.innerText.match(/\b(null|undefined|NaN)\b|\[object Object\]/) || [''])[0];")
        .await?;
    assert_eq!(leaked, "", "page {name} shows a placeholder value");
    b.screenshot(name).await?;
    Ok(())
}

/// Set an input's value as a user would (clear, then type).
pub(crate) async fn type_into(b: &Browser, css: &str, text: &str) -> anyhow::Result<()> {
    let e = b.wait_css(css, SHORT).await?;
    e.clear().await?;
    e.send_keys(text).await?;
    Ok(())
}

/// On the open Launch form: both teams, `fields` typed (`(css, text)`), the submit
/// button's label checked against `label`, launched, and the batch's Compare page open.
pub(crate) async fn launch_both_teams(
    b: &Browser,
    fields: &[(&str, &str)],
    label: &str,
) -> anyhow::Result<()> {
    b.client
        .find(Locator::Css("input[name=team][value=both]"))
        .await?
        .click()
        .await?;
    for (css, text) in fields {
        type_into(b, css, text).await?;
    }
    let shown = b
        .client
        .find(Locator::Css("form button[type=submit]"))
        .await?
        .text()
        .await?;
    assert_eq!(shown, label);
    b.client
        .find(Locator::Css("form button[type=submit]"))
        .await?
        .click()
        .await?;
    b.wait_js(
        "the compare page of the batch",
        "return location.hash.startsWith('#/compare?batch=');",
        SHORT,
    )
    .await?;
    Ok(())
}

pub(crate) async fn open_launch(b: &Browser, s: &Service) -> anyhow::Result<()> {
    b.goto(&format!("{}/#/launch", s.base)).await?;
    b.wait_js(
        "scenarios listed in the launch form",
        "return [...document.querySelectorAll('select[name=scenario] option')].some(o => o.value === 'scenario-1');",
        SHORT,
    )
    .await?;
    b.wait_css("select[name=scenario]", SHORT)
        .await?
        .select_by_value("scenario-1")
        .await?;
    Ok(())
}

#[tokio::test]
async fn launch_form_starts_a_live_mission_that_ends_with_a_result() -> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    open_launch(&b, &s).await?;
    b.wait_js(
        "the map preview drawn",
        "return document.querySelector('canvas.arena').width > 0;",
        SHORT,
    )
    .await?;
    shot(&b, "launch").await?;

    b.client
        .find(Locator::Css("input[name=team][value=uav_ugv]"))
        .await?
        .click()
        .await?;
    b.client
        .find(Locator::Css("input[name=pace][value='10']"))
        .await?
        .click()
        .await?;
    // 60 s at 10×: six seconds of live stream, ample time for the page to join it.
    type_into(&b, "input[name=time_limit_s]", "60").await?;
    type_into(&b, "input[name=seed]", "7").await?;
    b.client
        .find(Locator::Css("form button[type=submit]"))
        .await?
        .click()
        .await?;

    // The live view follows the WebSocket: frames arrive and the drawn UAV moves.
    b.wait_js(
        "the live view",
        "return location.hash.startsWith('#/live/');",
        SHORT,
    )
    .await?;
    let moved = b
        .wait_js(
            "two different drawn UAV positions",
            "const s = window.sarLive; return s && s.frames >= 2 && s.uavPositions.length >= 2 && s.uavPositions;",
            Duration::from_secs(60),
        )
        .await?;
    let pts = moved.as_array().expect("an array of positions");
    assert_ne!(
        pts[0],
        pts[pts.len() - 1],
        "the UAV was drawn at one place only"
    );
    // The canvas mirrors what it drew.
    let drawn_x = b
        .js("return Number(document.getElementById('live-canvas').dataset.uavX);")
        .await?;
    assert!(
        drawn_x.as_f64().is_some_and(f64::is_finite),
        "data-uav-x: {drawn_x}"
    );
    // A more telling picture once the run is under way (or over).
    b.wait_js(
        "20 simulated seconds",
        "const s = window.sarLive; return s.result || (s.lastFrame && s.lastFrame.t >= 20);",
        Duration::from_secs(60),
    )
    .await?;
    shot(&b, "live").await?;

    // The result summary replaces nothing and appears when the mission ends.
    let outcome = b
        .wait_js(
            "the result summary",
            "const r = document.getElementById('result-summary'); return r && r.dataset.outcome;",
            Duration::from_secs(120),
        )
        .await?;
    let outcome = outcome.as_str().unwrap_or_default().to_owned();
    assert!(
        ["success", "incomplete", "timeout"].contains(&outcome.as_str()),
        "outcome {outcome}"
    );
    let frames = b.js("return window.sarLive.frames;").await?;
    assert!(frames.as_u64().unwrap_or(0) >= 2, "frames {frames}");
    b.js("document.getElementById('result-summary').scrollIntoView();")
        .await?;
    shot(&b, "live-result").await?;
    b.resize(390, 844).await?;
    b.js("window.scrollTo(0, 0);").await?;
    shot(&b, "live-390").await?;
    b.resize(1280, 800).await?;

    // Replay of the same mission from its frames.
    let id = b.js("return window.sarLive.id;").await?;
    let id = id.as_str().unwrap_or_default().to_owned();
    b.goto(&format!("{}/#/replay/{id}", s.base)).await?;
    b.wait_js(
        "replay frames loaded",
        "return window.sarReplay && window.sarReplay.frames > 1;",
        SHORT,
    )
    .await?;
    b.client
        .find(Locator::Css("#replay-play"))
        .await?
        .click()
        .await?;
    b.wait_js(
        "the replay advancing",
        "return window.sarReplay.index > 0;",
        SHORT,
    )
    .await?;
    // The UAV's battery is drawn with it (the default Mavic battery, nearly full).
    let soc = b
        .js("const c = document.querySelector('canvas[data-uav-battery]'); return c ? c.dataset.uavBattery : '';")
        .await?;
    let soc: f64 = soc
        .as_str()
        .unwrap_or_default()
        .parse()
        .expect("the replay shows the UAV's battery");
    assert!(soc > 0.9 && soc <= 1.0, "battery {soc}");
    // Its timeline is the mission's recorded events, every one of them.
    let recorded: serde_json::Value = reqwest::get(format!("{}/api/missions/{id}/events", s.base))
        .await?
        .json()
        .await?;
    let n = recorded["events"].as_array().expect("events").len();
    assert!(n > 0);
    let shown = b
        .js("return [window.sarReplay.events, window.sarReplay.recordedEvents];")
        .await?;
    assert_eq!(
        shown,
        serde_json::json!([n, n]),
        "replay timeline vs the API's events"
    );
    shot(&b, "replay").await?;

    // The history table lists it, linked.
    b.goto(&format!("{}/#/missions", s.base)).await?;
    b.wait_css(&format!("#missions-body tr[data-id='{id}']"), SHORT)
        .await?;
    shot(&b, "missions").await?;
    b.resize(390, 844).await?;
    shot(&b, "missions-390").await?;

    no_errors(&b.console_errors(|_| false).await?);
    b.close().await;
    Ok(())
}

#[tokio::test]
async fn compare_page_shows_both_teams_after_a_small_batch() -> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;

    // Before any mission the Compare page says what to do.
    b.goto(&format!("{}/#/compare", s.base)).await?;
    let empty = b.wait_css("#compare-empty", SHORT).await?.text().await?;
    assert!(empty.contains("Launch"), "empty state: {empty}");
    shot(&b, "compare-empty").await?;

    open_launch(&b, &s).await?;
    // 120 s: long enough for the drone team to succeed on scenario-1 (about 60 s), short
    // enough that the SLAM runs end quickly whatever they achieve.
    launch_both_teams(
        &b,
        &[
            ("input[name=repeats]", "2"),
            ("input[name=time_limit_s]", "120"),
        ],
        "Launch batch of 4 missions",
    )
    .await?;
    let counts = b
        .wait_js(
            "both teams' numbers",
            "const n = t => Number((document.querySelector(`.cmp-team[data-team=${t}]`) || {dataset: {}}).dataset.n);\
             const a = n('uav_ugv'), c = n('slam_ugv'); return a >= 2 && c >= 2 && [a, c];",
            Duration::from_secs(120),
        )
        .await?;
    assert_eq!(counts, serde_json::json!([2, 2]));
    // What the page shows is what the API computed, team by team.
    let batch = b
        .js("return new URLSearchParams(location.hash.split('?')[1]).get('batch');")
        .await?;
    let batch = batch.as_str().unwrap_or_default().to_owned();
    let api: serde_json::Value = reqwest::get(format!("{}/api/comparisons?batch={batch}", s.base))
        .await?
        .json()
        .await?;
    let group = &api["groups"][0];
    for team in ["uav_ugv", "slam_ugv"] {
        let t = &group["teams"][team];
        let succeeded = t["succeeded"].as_u64().expect("succeeded");
        let text = b
            .client
            .find(Locator::Css(&format!(
                ".cmp-team[data-team={team}] .success"
            )))
            .await?
            .text()
            .await?;
        assert!(
            text.starts_with(&format!("{succeeded}/2 (")),
            "{team}: {text} vs {t}"
        );
        let points = b
            .js(&format!(
                "return document.querySelectorAll('circle.pt[data-team={team}]').length;"
            ))
            .await?;
        assert_eq!(
            points.as_u64(),
            Some(succeeded),
            "{team}: one strip-plot point per success"
        );
        let mean = b
            .js(&format!(
                "return document.querySelector('.cmp-team[data-team={team}]').dataset.mean;"
            ))
            .await?;
        match t["mean_s"].as_f64() {
            Some(m) => {
                let shown: f64 = mean.as_str().unwrap_or_default().parse()?;
                assert!((shown - m).abs() < 1e-9, "{team}: mean {shown} vs API {m}");
            }
            None => assert_eq!(mean, "", "{team}: no mean without a success"),
        }
        // Failures counted: the restricted mean time and the rescue curves, as computed.
        let rmst = b
            .js(&format!(
                "return document.querySelector('.cmp-team[data-team={team}]').dataset.rmst;"
            ))
            .await?;
        let shown: f64 = rmst.as_str().unwrap_or_default().parse()?;
        let want = t["rmst_s"].as_f64().expect("rmst_s with runs");
        assert!(
            (shown - want).abs() < 1e-9,
            "{team}: RMST {shown} vs API {want}"
        );
        for kind in ["victims", "runs"] {
            let drawn = b
                .js(&format!(
                    "const c = document.querySelector('path.curve[data-team={team}][data-kind={kind}]');\
                     return c && [Number(c.dataset.points), Number(c.dataset.last)];"
                ))
                .await?;
            let curve = t[format!("{kind}_curve")].as_array().expect("curve");
            let last = curve
                .last()
                .map_or(0.0, |p| p["fraction"].as_f64().unwrap());
            assert_eq!(
                drawn[0].as_u64(),
                Some(curve.len() as u64),
                "{team} {kind}: {drawn}"
            );
            assert!(
                (drawn[1].as_f64().unwrap() - last).abs() < 1e-12,
                "{team} {kind}"
            );
        }
    }
    let protocol = b
        .js("return document.querySelector('.cmp-group').dataset.protocol;")
        .await?;
    assert_eq!(protocol, group["protocol"]["name"]);
    shot(&b, "compare").await?;
    b.resize(390, 844).await?;
    shot(&b, "compare-390").await?;
    b.resize(1280, 800).await?;

    // The SLAM run of the batch replays with its occupancy grid; the scrubber answers the
    // keyboard (End jumps to the last frame).
    let list: serde_json::Value = reqwest::get(format!(
        "{}/api/missions?batch={batch}&team=slam_ugv&limit=1",
        s.base
    ))
    .await?
    .json()
    .await?;
    let slam = list["missions"][0]["id"]
        .as_str()
        .expect("a slam_ugv mission in the batch")
        .to_owned();
    b.goto(&format!("{}/#/replay/{slam}", s.base)).await?;
    let n = b
        .wait_js(
            "the SLAM replay loaded",
            "const r = window.sarReplay; return r && r.frames > 1 && r.frames;",
            SHORT,
        )
        .await?;
    let visible = b
        .js("return !document.getElementById('grid-toggle').closest('[hidden]');")
        .await?;
    assert_eq!(visible, true, "a slam_ugv replay offers the grid overlay");
    let scrub = b.wait_css("#replay-scrub", SHORT).await?;
    scrub.send_keys(&Key::End).await?;
    let last = b
        .wait_js(
            "the last frame after End",
            &format!("return window.sarReplay.index === {} - 1;", n),
            SHORT,
        )
        .await?;
    assert_eq!(last, true);
    shot(&b, "replay-slam").await?;

    no_errors(&b.console_errors(|_| false).await?);
    b.close().await;
    Ok(())
}

#[tokio::test]
async fn a_bad_seed_gets_the_api_message_next_to_the_seed_field() -> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    open_launch(&b, &s).await?;
    type_into(&b, "input[name=seed]", "-5").await?;
    // Keyboard only: Tab from the seed field to the launch button, then Enter.
    let mut on_submit = false;
    for _ in 0..30 {
        b.client
            .active_element()
            .await?
            .send_keys(&Key::Tab)
            .await?;
        let here = b
            .js("return document.activeElement.matches('form button[type=submit]');")
            .await?;
        if here == true {
            on_submit = true;
            break;
        }
    }
    assert!(on_submit, "the launch button is not reachable with Tab");
    b.client
        .active_element()
        .await?
        .send_keys(&Key::Enter)
        .await?;
    let msg = b
        .wait_js(
            "the seed field error",
            "return document.getElementById('err-seed').textContent;",
            SHORT,
        )
        .await?;
    assert!(!msg.as_str().unwrap_or_default().is_empty());
    let invalid = b
        .js("return document.querySelector('input[name=seed]').getAttribute('aria-invalid');")
        .await?;
    assert_eq!(invalid, "true");
    let hash = b.js("return location.hash;").await?;
    assert_eq!(hash, "#/launch", "a rejected launch stays on the form");
    shot(&b, "launch-seed-error").await?;
    b.resize(390, 844).await?;
    shot(&b, "launch-390").await?;

    // The only console error allowed is the browser's own note of the 4xx answer.
    let errors = b
        .console_errors(|e| {
            e.source == "network"
                && e.message.contains("/api/missions")
                && e.message.contains("status of 4")
        })
        .await?;
    no_errors(&errors);

    // The console check is not vacuous: an uncaught error in the page is seen.
    b.js("setTimeout(() => { throw new Error('sar-console-probe'); }, 0); return true;")
        .await?;
    tokio::time::sleep(Duration::from_millis(300)).await;
    let probe = b.console_errors(|_| false).await?;
    assert!(
        probe
            .iter()
            .any(|e| e.message.contains("sar-console-probe")),
        "the console capture missed an uncaught error: {probe:#?}"
    );
    b.close().await;
    Ok(())
}

#[tokio::test]
async fn a_pasted_scenario_is_validated_by_the_api_then_stored_and_launchable() -> anyhow::Result<()>
{
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    let mut spec: serde_json::Value = reqwest::get(format!("{}/api/scenarios/scenario-1", s.base))
        .await?
        .json()
        .await?;
    spec["name"] = "h5-pasted".into();
    let mut bad = spec.clone();
    bad["victims"][0]["position"] = serde_json::json!([40.0, 1.0, 0.0]);

    open_launch(&b, &s).await?;
    b.wait_css("select[name=scenario]", SHORT)
        .await?
        .select_by_value("__custom__")
        .await?;
    // Paste (set the value and fire `input`, as a paste does).
    let paste = |v: &serde_json::Value| {
        format!(
            "const t = document.querySelector('textarea[name=scenario_spec]'); t.value = {}; \
             t.dispatchEvent(new Event('input')); return true;",
            serde_json::to_string(&v.to_string()).expect("a JSON string literal")
        )
    };
    b.js(&paste(&bad)).await?;
    b.client
        .find(Locator::Css("#store-scenario"))
        .await?
        .click()
        .await?;
    let msg = b
        .wait_js(
            "the scenario error under the JSON box",
            "return document.getElementById('err-scenario_spec').textContent;",
            SHORT,
        )
        .await?;
    let msg = msg.as_str().unwrap_or_default().to_owned();
    assert!(
        msg.contains("victims[0]"),
        "the message names the victim: {msg}"
    );
    shot(&b, "launch-scenario-error").await?;

    b.js(&paste(&spec)).await?;
    b.client
        .find(Locator::Css("#store-scenario"))
        .await?
        .click()
        .await?;
    b.wait_js(
        "the stored scenario selected",
        "return document.querySelector('select[name=scenario]').value === 'h5-pasted' \
         && [...document.querySelectorAll('select[name=scenario] option')].some(o => o.textContent === 'h5-pasted (stored)');",
        SHORT,
    )
    .await?;
    let listed = reqwest::get(format!("{}/api/scenarios/h5-pasted", s.base)).await?;
    assert_eq!(listed.status(), 200, "the scenario is stored on the server");

    // And it runs: a short mission on it reaches its result in the live view.
    type_into(&b, "input[name=time_limit_s]", "5").await?;
    b.client
        .find(Locator::Css("input[name=pace][value='']"))
        .await?
        .click()
        .await?;
    b.client
        .find(Locator::Css("form button[type=submit]"))
        .await?
        .click()
        .await?;
    b.wait_js(
        "the stored scenario's mission result",
        "const r = document.getElementById('result-summary'); return r && r.dataset.outcome;",
        Duration::from_secs(60),
    )
    .await?;
    let subtitle = b
        .js("return document.querySelector('main .muted.small').textContent;")
        .await?;
    assert!(
        subtitle.as_str().unwrap_or_default().contains("h5-pasted"),
        "the live view names the scenario: {subtitle}"
    );

    // The only console errors allowed are the browser's notes of the 4xx answer.
    let errors = b
        .console_errors(|e| {
            e.source == "network"
                && e.message.contains("/api/scenarios")
                && e.message.contains("status of 4")
        })
        .await?;
    no_errors(&errors);
    b.close().await;
    Ok(())
}

#[tokio::test]
async fn page_helpers_match_hand_computed_values() -> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    b.goto(&format!("{}/#/launch", s.base)).await?;
    // The page's own modules, imported in the page.
    let r = b
        .client
        .execute_async(
            r#"const done = arguments[arguments.length - 1];
            Promise.all([import('/js/charts.js'), import('/js/util.js'), import('/js/pages/compare.js'),
                         import('/js/pages/common.js'), import('/js/arena.js')])
              .then(([charts, util, compare, common, arena]) => {
                const flat = compare.normTeam({n: 4, succeeded: 3, success_rate: 0.75, mean_s: 10, median_s: 9,
                  std_s: 1, ci95: [8, 12], mean_search_s: 6, mean_rescue_s: 4});
                const nested = compare.normTeam({n: 4, successes: 3, mission_time_s: {mean: 10, ci95: [8, 12]},
                  search_time_s: {mean: 6}, rescue_time_s: {mean: 4}});
                const group = compare.normGroup({scenario: 's', detector: 'frame',
                  teams: {uav_ugv: {n: 1}, slam_ugv: {n: 2}}, uav_slam_ratio: {ratio: 0.5, ci95: [0.4, 0.6]}});
                const frames = [
                  {t: 0, uav: {state: 'flying'}, ugv: {state: 'idle'}, victims: [{id: 'v', tagged: false, reached: false}]},
                  {t: 1, uav: {state: 'flying'}, ugv: {state: 'navigate'}, victims: [{id: 'v', tagged: true, reached: false}]},
                ];
                const c = document.createElement('canvas');
                const holder = document.createElement('div');
                holder.style.width = '500px';
                holder.append(c);
                document.body.append(holder);
                const view = new arena.ArenaView(c);
                view.setScenario({arena: {center: [2, 2], size: [4, 2], wall_height: 0.6, wall_thickness: 0.01},
                  obstacles: [], victims: [], uav_start: {position: [0, 0, 0]}, ugv_start: {position: [1, 1]}});
                const [x0, y0] = view.px(0, 0), [x1] = view.px(1, 0), [, y1] = view.px(0, 1);
                done({
                  ticks: charts.niceTicks(0, 275),
                  ticksCover: (() => { const t = charts.niceTicks(55.3, 70.2); return t[0] <= 55.3 && t[t.length - 1] >= 70.2; })(),
                  q: [util.quantile([1, 2, 3, 4], 0.5), util.quantile([1, 2, 3, 4], 0.25)],
                  flat, nested,
                  halfWidth: compare.interval(2, 10),
                  ratio: group.ratio, slamN: group.teams.slam_ugv.n,
                  events: common.deriveEvents(frames).map((e) => `${e.index} ${e.text}`),
                  scale: [x1 - x0, y0 - y1],
                });
              })
              .catch((e) => done({error: String(e)}));"#,
            vec![],
        )
        .await?;
    assert_eq!(r["error"], serde_json::Value::Null, "{r}");
    assert_eq!(r["ticks"], serde_json::json!([0, 100, 200, 300]));
    assert_eq!(r["ticksCover"], true);
    assert_eq!(r["q"], serde_json::json!([2.5, 1.75]));
    for form in ["flat", "nested"] {
        let t = &r[form];
        assert_eq!(
            (&t["n"], &t["succeeded"], &t["success_rate"], &t["mean"]),
            (
                &serde_json::json!(4),
                &serde_json::json!(3),
                &serde_json::json!(0.75),
                &serde_json::json!(10)
            ),
            "{form}: {t}"
        );
        assert_eq!(t["ci95"], serde_json::json!([8, 12]), "{form}");
        assert_eq!(
            (&t["search"], &t["rescue"]),
            (&serde_json::json!(6), &serde_json::json!(4))
        );
    }
    assert_eq!(
        r["halfWidth"],
        serde_json::json!([8, 12]),
        "a half-width CI around the mean"
    );
    assert_eq!(
        r["ratio"],
        serde_json::json!({"value": 0.5, "ci95": [0.4, 0.6]})
    );
    assert_eq!(r["slamN"], 2);
    assert_eq!(
        r["events"],
        serde_json::json!([
            "0 UAV → flying",
            "0 UGV → idle",
            "1 v tagged (reported by the UAV)",
            "1 UGV → navigate"
        ])
    );
    // True scale: one metre is as many pixels along x as along y.
    let scale = r["scale"].as_array().expect("two lengths");
    let (sx, sy) = (scale[0].as_f64().unwrap(), scale[1].as_f64().unwrap());
    assert!(
        sx > 0.0 && (sx - sy).abs() < 1e-9,
        "px per metre x {sx}, y {sy}"
    );
    no_errors(&b.console_errors(|_| false).await?);
    b.close().await;
    Ok(())
}

#[tokio::test]
async fn a_server_with_an_api_token_asks_for_it_and_then_launches() -> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let app =
        crate::support::spawn_app_with(|c| c.api_token = Some("h5-secret-token".into())).await;
    let s = Service {
        base: app.url(""),
        _app: app,
    };
    open_launch(&b, &s).await?;
    let hidden = b
        .js("return document.querySelector('input[name=api_token]').closest('[hidden]') !== null;")
        .await?;
    assert_eq!(hidden, true, "no token field until the server asks for one");
    type_into(&b, "input[name=time_limit_s]", "5").await?;
    let submit = || async {
        b.client
            .find(Locator::Css("form button[type=submit]"))
            .await?
            .click()
            .await
    };
    submit().await?;
    let msg = b
        .wait_js(
            "the token field with the API's 401 message",
            "const f = document.querySelector('input[name=api_token]'); \
             return !f.closest('[hidden]') && document.getElementById('err-api_token').textContent;",
            SHORT,
        )
        .await?;
    assert!(
        msg.as_str()
            .unwrap_or_default()
            .starts_with("This server needs an API token to launch missions"),
        "in the user's words: {msg}"
    );
    shot(&b, "launch-token").await?;

    type_into(&b, "input[name=api_token]", "h5-secret-token").await?;
    submit().await?;
    b.wait_js(
        "the live view of the launched mission",
        "return location.hash.startsWith('#/live/');",
        SHORT,
    )
    .await?;
    b.wait_js(
        "its result",
        "const r = document.getElementById('result-summary'); return r && r.dataset.outcome;",
        Duration::from_secs(60),
    )
    .await?;
    let errors = b
        .console_errors(|e| {
            e.source == "network"
                && e.message.contains("/api/missions")
                && e.message.contains("401")
        })
        .await?;
    no_errors(&errors);
    b.close().await;
    Ok(())
}

/// On the Launch page's Sweep mode, filled in: preview (its count must be `missions`),
/// screenshot `shot_name`, launch, and wait (up to `wait`) until the sweep's page says
/// every mission finished; returns the sweep's id.
pub(crate) async fn preview_launch_and_wait(
    b: &Browser,
    missions: usize,
    shot_name: &str,
    wait: Duration,
) -> anyhow::Result<String> {
    b.wait_css("#sweep-preview-btn", SHORT)
        .await?
        .click()
        .await?;
    let count = b.wait_css("#preview-count", SHORT).await?.text().await?;
    assert_eq!(count, format!("{missions} missions"));
    shot(b, shot_name).await?;
    b.wait_css("#sweep-launch", SHORT).await?.click().await?;
    let id = b
        .wait_js(
            "the sweep's page",
            "const m = location.hash.match(/^#\\/sweeps\\/([0-9a-f-]{36})$/); return m && m[1];",
            SHORT,
        )
        .await?;
    let id = id.as_str().unwrap_or_default().to_owned();
    b.wait_js(
        "the sweep done",
        &format!("const c = document.querySelector('#sweep-counts'); return c && c.textContent.startsWith('{missions} finished');"),
        wait,
    )
    .await?;
    Ok(id)
}

/// A sweep launched from the Launch page's Sweep mode: the preview counts its missions,
/// and its page draws one line per team with its band (checked against the API's numbers
/// for the axis and the other axis's held value) and a heat map whose cells hold the
/// API's UAV/SLAM RMST ratios.
#[tokio::test]
async fn a_sweep_launched_from_the_form_draws_lines_bands_and_a_heat_map() -> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    b.goto(&format!("{}/#/launch", s.base)).await?;
    b.wait_css("#mode-sweep", SHORT).await?.click().await?;
    b.wait_js(
        "scenarios listed in the sweep form",
        "return [...document.querySelectorAll('#sw-scenario option')].some(o => o.value === 'scenario-1');",
        SHORT,
    )
    .await?;
    b.js("const s = document.querySelector('#sw-scenario'); s.value = 'scenario-1'; return true;")
        .await?;
    type_into(&b, "#sw-limit", "120").await?;
    b.js("const a = document.querySelector('#sw-axis-0'); a.value = 'radio.loss'; const c = document.querySelector('#sw-axis-1'); c.value = 'ugv_start'; return true;")
        .await?;
    type_into(&b, "#sw-values-0", "0, 0.5").await?;
    type_into(&b, "#sw-values-1", "on_report, after_search").await?;
    type_into(&b, "#sw-count", "2").await?;
    // The form offers the drone team and both ground teams: this sweep keeps two.
    let teams = b
        .js("const rows = document.querySelectorAll('#sw-teams .team-row'); rows[rows.length - 1].querySelector('button[aria-label=\"remove this team\"]').click(); return [...document.querySelectorAll('[data-team-name]')].map(o => o.dataset.teamName);")
        .await?;
    assert_eq!(teams, serde_json::json!(["uav_ugv", "slam_ugv"]));
    let id = preview_launch_and_wait(&b, 16, "sweep-form", Duration::from_secs(120)).await?;
    let api: serde_json::Value = reqwest::get(format!("{}/api/sweeps/{id}", s.base))
        .await?
        .json()
        .await?;
    // One line and one band per team; the line's values are the API's RMSTs along
    // radio.loss at ugv_start = on_report (the first value given).
    let lines = b
        .js("return [...document.querySelectorAll('#sweep-charts svg.sweep-line path.line')].map(p => [p.dataset.team, JSON.parse(p.dataset.values)]);")
        .await?;
    let lines = lines.as_array().cloned().unwrap_or_default();
    assert_eq!(lines.len(), 2, "{lines:?}");
    let bands = b
        .js("return [...document.querySelectorAll('#sweep-charts svg.sweep-line path.band')].map(p => p.dataset.team).sort();")
        .await?;
    assert_eq!(bands, serde_json::json!(["slam_ugv", "uav_ugv"]));
    for line in &lines {
        let team = line[0].as_str().unwrap_or_default();
        let drawn: Vec<f64> = line[1]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let want: Vec<f64> = [0.0, 0.5]
            .iter()
            .map(|loss| {
                let p = api["points"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .find(|p| {
                        p["values"]["radio.loss"].as_f64() == Some(*loss)
                            && p["values"]["ugv_start"] == "on_report"
                    })
                    .expect("point");
                p["teams"][team]["rmst_s"].as_f64().unwrap()
            })
            .collect();
        assert_eq!(drawn.len(), 2);
        for (d, w) in drawn.iter().zip(&want) {
            assert!((d - w).abs() < 1e-9, "{team}: drawn {d} vs API {w}");
        }
    }
    // The heat map: ugv_start across, radio.loss down, one cell per point.
    let cells = b
        .js("return [...document.querySelectorAll('svg.heatmap rect.cell')].map(c => [JSON.parse(c.dataset.x), JSON.parse(c.dataset.y), c.dataset.value === '' ? null : Number(c.dataset.value)]);")
        .await?;
    let cells = cells.as_array().cloned().unwrap_or_default();
    assert_eq!(cells.len(), 4, "{cells:?}");
    for c in &cells {
        let p = api["points"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| {
                p["values"]["ugv_start"] == c[0]
                    && p["values"]["radio.loss"].as_f64()
                        == c[1].as_str().and_then(|s| s.parse().ok()).or(c[1].as_f64())
            })
            .expect("cell's point");
        let want = p["uav_slam_rmst"]["ratio"].as_f64();
        match (c[2].as_f64(), want) {
            (Some(d), Some(w)) => assert!((d - w).abs() < 1e-9, "cell {c:?}: {d} vs {w}"),
            (None, None) => {}
            other => panic!("cell {c:?}: {other:?}"),
        }
    }
    assert_eq!(
        b.js("return document.querySelectorAll('#sweep-grid tbody tr').length;")
            .await?,
        serde_json::json!(4)
    );
    shot(&b, "sweep-page").await?;
    no_errors(&b.console_errors(|_| false).await?);
    b.close().await;
    Ok(())
}

/// "Compare along one option": two batches that differ only in `ugv_planner` appear on the
/// Compare page as one family with a row per planner, each row holding the API's numbers.
#[tokio::test]
async fn the_compare_page_lays_groups_out_along_one_option() -> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    let client = reqwest::Client::new();
    let mut batches = Vec::new();
    for planner in ["reference", "grid_astar"] {
        let r: serde_json::Value = client
            .post(format!("{}/api/batches", s.base))
            .json(&serde_json::json!({"scenario": "scenario-1", "count": 2, "time_limit_s": 120.0, "ugv_planner": planner}))
            .send()
            .await?
            .json()
            .await?;
        batches.push(r["id"].as_str().unwrap_or_default().to_owned());
    }
    for id in &batches {
        s._app.wait_batch(id).await;
    }
    b.goto(&format!(
        "{}/#/compare?scenario=scenario-1&along=ugv_planner",
        s.base
    ))
    .await?;
    let rows = b
        .wait_js(
            "the family along ugv_planner",
            "const f = document.querySelector('.cmp-family[data-along=ugv_planner]');\
             return f && [...f.querySelectorAll('tbody tr')].map(r => [JSON.parse(r.dataset.value), r.querySelector('.rmst-uav_ugv').textContent]);",
            Duration::from_secs(30),
        )
        .await?;
    let api: serde_json::Value =
        reqwest::get(format!("{}/api/comparisons?scenario=scenario-1", s.base))
            .await?
            .json()
            .await?;
    let rows = rows.as_array().cloned().unwrap_or_default();
    assert_eq!(rows.len(), 2, "{rows:?}");
    assert_eq!(
        (rows[0][0].as_str(), rows[1][0].as_str()),
        (Some("grid_astar"), Some("reference"))
    );
    for row in &rows {
        let g = api["groups"]
            .as_array()
            .unwrap()
            .iter()
            .find(|g| g["protocol"]["ugv_planner"] == row[0])
            .expect("group of the planner");
        let rmst = g["teams"]["uav_ugv"]["rmst_s"].as_f64().expect("rmst");
        assert_eq!(
            row[1].as_str(),
            Some(format!("{rmst:.1} s").as_str()),
            "{row:?}"
        );
    }
    shot(&b, "compare-along").await?;
    no_errors(&b.console_errors(|_| false).await?);
    b.close().await;
    Ok(())
}
