//! A planner's walk through the dashboard (issue 38), in a real browser against the real
//! server: the Sweep page of a drone-vs-explorer sweep draws its verdicts, charts and grid
//! with no script error and no "SLAM" anywhere; the Compare page's Scenario filter offers
//! the history's scenarios (no "[object" in any select) and finds a layout batch's group,
//! whose cards agree with their own counts, whose paired table says when nothing was
//! restricted, and whose explorer has no "search phase" drawn; a sweep's id on Compare is a
//! link to its page and its missions' replays say "sweep"; the heat map says which values
//! the other axes are held at, a layout seed is drawn as categories and the default axis
//! varies; and a three-team sweep on a 12 m floor launched from the form reads one verdict
//! per team over its layouts. The Launch form offers every team kind, and answers a
//! recording over the budget with the rate that fits.

use std::time::Duration;

use crate::chromium::Browser;
use crate::dashboard::{ONE_BROWSER, SHORT, Service, no_errors, service, shot, type_into};
use fantoccini::Locator;
use serde_json::{Value, json};

const LONG: Duration = Duration::from_secs(400);

/// No select of the page shows a JavaScript placeholder, and no visible text calls a team
/// "SLAM" (when `explorer_only`).
const NO_PLACEHOLDERS: &str = r"return [...document.querySelectorAll('select')].map(s => s.innerText).filter(t => t.includes('[object'));";

async fn submit(s: &Service, path: &str, body: Value) -> String {
    let (status, b) = s._app.post_json(path, &body).await;
    assert!(status < 300, "{path}: {status} {b}");
    let id = b["id"].as_str().expect("an id").to_owned();
    s._app.wait_done(&format!("{path}/{id}")).await;
    id
}

#[tokio::test]
async fn the_sweep_page_of_an_explorer_sweep_draws_everything_and_never_says_slam()
-> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    let id = submit(
        &s,
        "/api/sweeps",
        json!({"base": {"scenario": "scenario-1", "time_limit_s": 20.0},
               "axes": {"detector": ["frame"], "radio.loss": [0.0, 0.5]},
               "teams": ["uav_ugv", "explorer_ugv"], "count": 2}),
    )
    .await;
    b.goto(&format!("{}/#/sweeps/{id}", s.base)).await?;
    b.wait_js(
        "the grid of both points",
        "return document.querySelectorAll('#sweep-grid tbody tr').length === 2;",
        SHORT,
    )
    .await?;
    // One line per team, the explorer's under its own name; the default axis is the one
    // that varies (radio.loss, not detector's single value).
    let lines = b
        .js("return [...document.querySelectorAll('#sweep-charts svg.sweep-line path.line')].map(p => p.dataset.team).sort();")
        .await?;
    assert_eq!(lines, json!(["explorer_ugv", "uav_ugv"]));
    assert_eq!(
        b.js("return document.querySelector('#sw-axis').value;")
            .await?,
        "radio.loss"
    );
    // The verdicts the service sent, one per point.
    let verdicts = b
        .js("return [...document.querySelectorAll('#sweep-verdicts [data-verdict]')].map(v => v.textContent);")
        .await?;
    assert_eq!(verdicts.as_array().map(Vec::len), Some(2), "{verdicts}");
    for v in verdicts.as_array().unwrap() {
        assert!(v.as_str().unwrap().contains("explorer_ugv"), "{v}");
    }
    let slam = b
        .js("return (document.body.innerText.match(/.{0,40}SLAM.{0,40}/) || [''])[0];")
        .await?;
    assert_eq!(slam, "", "the explorer is not SLAM");
    assert_eq!(b.js(NO_PLACEHOLDERS).await?, json!([]));
    shot(&b, "sweep-explorer").await?;
    no_errors(&b.console_errors(|_| false).await?);
    b.close().await;
    Ok(())
}

#[tokio::test]
async fn compare_filters_by_scenario_finds_layouts_and_says_what_each_time_is() -> anyhow::Result<()>
{
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    let batch = submit(
        &s,
        "/api/batches",
        json!({"scenario": "scenario-1", "layouts": {"count": 2}, "teams": ["uav_ugv", "explorer_ugv"],
               "count": 2, "time_limit_s": 300.0}),
    )
    .await;
    b.goto(&format!("{}/#/compare", s.base)).await?;
    // The filter offers the scenario the history's groups are on, as options.
    b.wait_js(
        "scenario-1 offered",
        "return [...document.querySelectorAll('#cmp-scenario option')].some(o => o.value === 'scenario-1') && document.querySelector('.cmp-group');",
        SHORT,
    )
    .await?;
    assert_eq!(b.js(NO_PLACEHOLDERS).await?, json!([]));
    b.wait_css("#cmp-scenario", SHORT)
        .await?
        .select_by_value("scenario-1")
        .await?;
    b.client
        .find(Locator::Css("form.filters button[type=submit]"))
        .await?
        .click()
        .await?;
    b.wait_js(
        "the layout group under the filter",
        "return location.hash.includes('scenario=scenario-1') && document.querySelectorAll('.cmp-group[data-scenario=\"scenario-1\"]').length === 1;",
        SHORT,
    )
    .await?;
    // Each card's outcomes are its own runs (the layouts' runs belong to the group).
    let cards = b
        .wait_js(
            "cards with their outcomes",
            "const c = [...document.querySelectorAll('.cmp-team')].map(e => [e.dataset.composition, e.querySelector('.success').textContent, e.querySelector('.outcomes').textContent]); return c.length === 2 && c.every(x => x[2] !== '–') && c;",
            SHORT,
        )
        .await?;
    let (_, api) = s
        ._app
        .get_json("/api/comparisons?scenario=scenario-1")
        .await;
    let g = &api["groups"][0];
    for card in cards.as_array().unwrap() {
        let side = if card[0] == "uav_ugv" {
            "drone"
        } else {
            "ground"
        };
        let t = &g["teams"][side];
        assert!(
            card[1]
                .as_str()
                .unwrap()
                .starts_with(&format!("{}/{}", t["succeeded"], t["n"])),
            "{card}"
        );
        let total: u64 = card[2]
            .as_str()
            .unwrap()
            .split(", ")
            .map(|p| p.split(' ').next().unwrap().parse::<u64>().unwrap())
            .sum();
        assert_eq!(Some(total), t["n"].as_u64(), "{card}");
    }
    // The explorer has no search phase to stack: a note says what its time is.
    assert!(
        b.js("return !!document.querySelector('[data-note=no_phases][data-team=slam_ugv]');")
            .await?
            .as_bool()
            .unwrap_or(false)
    );
    // The paired table's restriction: the limit itself, or "nothing cut" below it.
    let means = b
        .js("const r = document.querySelector('[data-paired] [data-row=means] th'); return r ? r.textContent : '';")
        .await?;
    let tau = g["paired"]["tau_s"].as_f64().unwrap();
    let means = means.as_str().unwrap_or_default();
    if tau < 300.0 {
        assert!(means.contains("no time cut at the 300 s limit"), "{means}");
    } else {
        assert!(
            means.contains("restricted to the time limit, 300 s"),
            "{means}"
        );
    }
    let slam = b
        .js("return (document.body.innerText.match(/.{0,40}SLAM.{0,40}/) || [''])[0];")
        .await?;
    assert_eq!(slam, "", "an explorer comparison never says SLAM");
    shot(&b, "compare-layouts-explorer").await?;
    let _ = batch;

    // A sweep's id on Compare: a link to its page; its replay says "sweep".
    let sweep = submit(
        &s,
        "/api/sweeps",
        json!({"base": {"scenario": "scenario-1", "time_limit_s": 5.0}, "count": 1, "teams": ["uav_ugv"]}),
    )
    .await;
    b.goto(&format!("{}/#/compare?batch={sweep}", s.base))
        .await?;
    let href = b
        .wait_js(
            "the link to the sweep",
            "const a = document.querySelector('#sweep-link'); return a && a.getAttribute('href');",
            SHORT,
        )
        .await?;
    assert_eq!(href, json!(format!("#/sweeps/{sweep}")));
    let (_, ms) = s
        ._app
        .get_json(&format!("/api/missions?batch={sweep}"))
        .await;
    let mid = ms["missions"][0]["id"].as_str().unwrap().to_owned();
    b.goto(&format!("{}/#/replay/{mid}", s.base)).await?;
    b.wait_js(
        "the replay titled for its sweep",
        "const h = document.querySelector('h1'); return h && h.textContent.startsWith('Replay of sweep ');",
        SHORT,
    )
    .await?;
    no_errors(&b.console_errors(|e| e.source == "network").await?);
    b.close().await;
    Ok(())
}

#[tokio::test]
async fn the_heat_map_names_its_held_axes_and_a_layout_seed_is_a_category() -> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    let id = submit(
        &s,
        "/api/sweeps",
        json!({"base": {"generator": {"rocks": 4, "victims": 2}, "time_limit_s": 20.0},
               "axes": {"generator.seed": [0, 1], "radio.loss": [0.0, 0.5], "time_limit_s": [20.0, 25.0]},
               "teams": ["uav_ugv", "slam_ugv"], "count": 1}),
    )
    .await;
    b.goto(&format!("{}/#/sweeps/{id}", s.base)).await?;
    b.wait_js(
        "the heat map",
        "return document.querySelectorAll('svg.heatmap rect.cell').length === 4;",
        SHORT,
    )
    .await?;
    // The heat map's third axis is held at a value the page says, and can change.
    let held = b
        .js("return [...document.querySelectorAll('.held')].map(p => [p.dataset.held, p.textContent]);")
        .await?;
    let held = held.as_array().cloned().unwrap_or_default();
    assert_eq!(held.len(), 2, "line and heat map each say it: {held:?}");
    let heat_held = &held[1];
    assert_eq!(heat_held[0], "generator.seed", "{heat_held}");
    assert!(
        heat_held[1]
            .as_str()
            .unwrap()
            .contains("generator.seed = 0"),
        "{heat_held}"
    );
    assert!(
        b.js("return !!document.querySelector('#sw-fix-generator\\\\.seed');")
            .await?
            .as_bool()
            .unwrap_or(false)
    );
    // Against the layout seed: dots per category, no lines joining unrelated layouts.
    b.wait_css("#sw-axis", SHORT)
        .await?
        .select_by_value("generator.seed")
        .await?;
    let drawn = b
        .wait_js(
            "the chart against the layout seed",
            "const s = document.querySelector('#sweep-charts svg.sweep-line'); return s && s.dataset.categorical === 'true' && [s.querySelectorAll('path.line').length, s.querySelectorAll('g.dots circle').length];",
            SHORT,
        )
        .await?;
    assert_eq!(drawn, json!([0, 4]), "two teams × two layouts, as dots");
    assert!(
        b.js("return !!document.querySelector('[data-note=categorical]');")
            .await?
            .as_bool()
            .unwrap_or(false)
    );
    // The layout seed pooled: one verdict per team over both layouts for each held value.
    let pooled = b
        .js("return document.querySelectorAll('#sweep-pooled tr.sweep-pooled').length;")
        .await?;
    assert_eq!(pooled, json!(4), "radio.loss × time_limit_s combinations");
    shot(&b, "sweep-held-categorical").await?;
    no_errors(&b.console_errors(|_| false).await?);
    b.close().await;
    Ok(())
}

/// The planner's question from the form alone: a 12 × 12 m floor, 3–5 casualties, three
/// layouts; the drone team (1 + 1), one explorer and two explorers; one verdict per team
/// over the layouts, read from the sweep's page as the service computed it.
#[tokio::test]
async fn a_three_team_sweep_on_a_12_m_floor_launched_from_the_form_reads_its_pooled_verdict()
-> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    b.goto(&format!("{}/#/launch?mode=sweep", s.base)).await?;
    b.wait_css("select[name=sw-floor]", SHORT)
        .await?
        .select_by_value("generate")
        .await?;
    type_into(&b, "#sw-arena", "12").await?;
    type_into(&b, "#sw-victims-lo", "3").await?;
    type_into(&b, "#sw-victims-hi", "5").await?;
    type_into(&b, "#sw-rocks", "20").await?;
    type_into(&b, "#sw-layouts", "3").await?;
    // Rows: 1 + 1 (as it is), then one explorer, then two explorers.
    for (css, value) in [
        ("select[name=sw-controller-1]", "explorer"),
        ("select[name=sw-ugvs-2]", "2"),
        ("select[name=sw-controller-2]", "explorer"),
    ] {
        b.wait_css(css, SHORT).await?.select_by_value(value).await?;
    }
    let names = b
        .js("return [...document.querySelectorAll('[data-team-name]')].map(o => o.dataset.teamName);")
        .await?;
    assert_eq!(names, json!(["uav_ugv", "explorer_ugv", "explorer_2ugv"]));
    assert_eq!(
        b.js("return document.querySelector('#sw-reference').value;")
            .await?,
        "uav_ugv"
    );
    type_into(&b, "#sw-limit", "300").await?;
    type_into(&b, "#sw-count", "1").await?;
    // 3 layouts × 3 teams × 1 seed. The explorers' 12 m grids are recorded as changed
    // tiles (#37): the server's rate fits the budget, so nothing is refused.
    let id =
        crate::dashboard::preview_launch_and_wait(&b, 9, "sweep-form-three-teams", LONG).await?;
    let sweep = s._app.wait_sweep(&id).await;
    assert_eq!(
        sweep["request"]["teams"],
        json!(["uav_ugv", "explorer_ugv", "explorer_2ugv"])
    );
    assert_eq!(sweep["request"]["base"]["generator"]["arena_size_m"], 12.0);
    assert_eq!(
        sweep["request"]["base"]["layouts"],
        json!({"count": 3, "victims": [3, 5], "rocks": [20, 20]})
    );
    let p = &sweep["points"][0];
    assert_eq!(p["scenario"], "generated-s0-r20-v3-a12");
    // One verdict per team over the three layouts, as the service said it.
    for c in p["comparisons"].as_array().unwrap() {
        assert_eq!(c["paired"]["layouts"], 3, "{c}");
        let team = c["team"].as_str().unwrap();
        let shown = b
            .wait_js(
                "the team's verdict",
                &format!("const v = document.querySelector('#sweep-verdicts [data-verdict][data-team={team}]'); return v && v.textContent;"),
                SHORT,
            )
            .await?;
        assert_eq!(shown, c["verdict"], "{team}");
    }
    assert_eq!(
        b.js("return document.querySelectorAll('#sweep-grid thead th').length;")
            .await?,
        json!(2 + 3 * 2 + 2 * 2),
        "#, scenario, two columns per team, two per comparison"
    );
    shot(&b, "sweep-three-teams").await?;
    no_errors(&b.console_errors(|_| false).await?);
    b.close().await;
    Ok(())
}

/// Every team kind where a team is chosen on the Launch form, "both" saying what it
/// compares, and a recording over the budget answered with the rate that fits, applied
/// with one click.
#[tokio::test]
async fn the_launch_form_offers_every_team_kind_and_the_rate_that_fits() -> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    crate::dashboard::open_launch(&b, &s).await?;
    let click = |css: &'static str| {
        let b = &b;
        async move { b.client.find(Locator::Css(css)).await?.click().await }
    };
    let both = b
        .js("return document.querySelector('input[name=team][value=both]').parentElement.textContent;")
        .await?;
    assert!(
        both.as_str().unwrap().contains("uav_ugv vs slam_ugv"),
        "{both}"
    );
    click("input[name=team][value=several]").await?;
    for (css, v) in [
        ("select[name=uavs]", "0"),
        ("select[name=ugvs]", "2"),
        ("select[name=ugv_controller]", "explorer"),
    ] {
        b.wait_css(css, SHORT).await?.select_by_value(v).await?;
    }
    assert_eq!(
        b.js("return document.querySelector('#team-name code').textContent;")
            .await?,
        "explorer_2ugv"
    );
    // With drones the explorer stays chosen: the drone team whose ground robot explores.
    for (css, v) in [("select[name=uavs]", "1"), ("select[name=ugvs]", "1")] {
        b.wait_css(css, SHORT).await?.select_by_value(v).await?;
    }
    assert_eq!(
        b.js("return [document.querySelector('#team-name code').textContent, [...document.querySelectorAll('select[name=ugv_controller] option')].map(o => o.value)];")
            .await?,
        json!(["uav_explorer_ugv", ["drone_guided", "explorer"]])
    );
    b.wait_css("select[name=ugv_controller]", SHORT)
        .await?
        .select_by_value("drone_guided")
        .await?;
    assert_eq!(
        b.js("return document.querySelector('#team-name code').textContent;")
            .await?,
        "uav_ugv"
    );
    click("input[name=team][value=mix]").await?;
    let offered = b
        .js("return [...document.querySelectorAll('input[name=composition]')].map(c => c.value);")
        .await?;
    for t in [
        "explorer_ugv",
        "explorer_2ugv",
        "slam_ugv",
        "uav_ugv",
        "uav_explorer_ugv",
    ] {
        assert!(offered.as_array().unwrap().contains(&json!(t)), "{offered}");
    }
    // The recording budget: 1,800 s at 60 Hz is refused with the rate that fits.
    click("input[name=team][value=explorer_ugv]").await?;
    type_into(&b, "input[name=time_limit_s]", "1800").await?;
    type_into(&b, "#f-frame-rate", "60").await?;
    click("form button[type=submit]").await?;
    let rate = b
        .wait_js(
            "the rate that fits, offered",
            "const a = document.querySelector('#f-apply-rate'); return a && Number(a.dataset.rate);",
            SHORT,
        )
        .await?;
    let rate = rate.as_f64().unwrap();
    assert!(rate > 0.0 && rate < 60.0, "{rate}");
    assert!(
        b.js("return !!document.querySelector('#f-record-none-btn');")
            .await?
            .as_bool()
            .unwrap_or(false),
        "recording none is offered beside the rate"
    );
    click("#f-apply-rate").await?;
    assert_eq!(
        b.js("return Number(document.querySelector('#f-frame-rate').value);")
            .await?
            .as_f64(),
        Some(rate)
    );
    click("input[name=pace][value='10']").await?;
    click("form button[type=submit]").await?;
    let id = b
        .wait_js(
            "the live view of the launched mission",
            "const m = /^#\\/live\\/(.+)$/.exec(location.hash); return m && m[1];",
            SHORT,
        )
        .await?;
    let (_, m) = s
        ._app
        .get_json(&format!("/api/missions/{}", id.as_str().unwrap()))
        .await;
    assert_eq!(m["request"]["frame_rate_hz"].as_f64(), Some(rate), "{m}");
    let _ = s
        ._app
        .post_json(
            &format!("/api/missions/{}/cancel", id.as_str().unwrap()),
            &json!({}),
        )
        .await;
    // Or no replay at all: "record none" sends frame_rate_hz 0, which any budget fits.
    crate::dashboard::open_launch(&b, &s).await?;
    click("input[name=team][value=explorer_ugv]").await?;
    type_into(&b, "input[name=time_limit_s]", "3600").await?;
    click("#f-record-none").await?;
    assert_eq!(
        b.js("return document.querySelector('#f-frame-rate').disabled;")
            .await?,
        json!(true)
    );
    click("form button[type=submit]").await?;
    let id = b
        .wait_js(
            "the live view of the mission recording none",
            "const m = /^#\\/live\\/(.+)$/.exec(location.hash); return m && m[1];",
            SHORT,
        )
        .await?;
    let (_, m) = s
        ._app
        .get_json(&format!("/api/missions/{}", id.as_str().unwrap()))
        .await;
    assert_eq!(m["request"]["frame_rate_hz"].as_f64(), Some(0.0), "{m}");
    let _ = s
        ._app
        .post_json(
            &format!("/api/missions/{}/cancel", id.as_str().unwrap()),
            &json!({}),
        )
        .await;
    no_errors(&b.console_errors(|e| e.source == "network").await?);
    b.close().await;
    Ok(())
}
