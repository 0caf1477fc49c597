//! The exploring ground robot in the dashboard: an `explorer_ugv` mission launched from
//! the Launch form (its own team choice, with its rescue rule) and watched live shows the explorer's map
//! overlay — the occupancy grid with known cells and the seen floor (the canvas's
//! `data-grid-known`, `data-seen-cells`, `data-frontier-cells`, `data-estimates`), under
//! the explorer's overlay label — and its replay draws the same layers at the last frame,
//! matching what the last recorded grid holds; unticking the overlay hides them.

use std::time::Duration;

use crate::chromium::Browser;
use crate::dashboard::{ONE_BROWSER, SHORT, no_errors, open_launch, service, shot, type_into};
use fantoccini::Locator;
use fantoccini::key::Key;
use serde_json::{Value, json};

/// What `canvas` mirrors of the map overlay, once it shows seen floor: [known cells, seen
/// cells, frontier cells, estimates] (numbers), or false.
fn overlay_js(canvas: &str) -> String {
    format!(
        "const d = document.getElementById('{canvas}').dataset; \
         return d.seenCells !== undefined && Number(d.seenCells) > 0 && \
         [Number(d.gridKnown), Number(d.seenCells), Number(d.frontierCells), Number(d.estimates)];"
    )
}

/// The replay of mission `id` at its last frame (End on the scrubber): its overlay's
/// mirror, as [`overlay_js`] reads it.
async fn overlay_at_last_frame(b: &Browser, base: &str, id: &str) -> anyhow::Result<Value> {
    b.goto(&format!("{base}/#/replay/{id}")).await?;
    let n = b
        .wait_js(
            "the replay loaded",
            "const r = window.sarReplay; return r && r.frames > 1 && r.frames;",
            SHORT,
        )
        .await?;
    b.wait_css("#replay-scrub", SHORT)
        .await?
        .send_keys(&Key::End)
        .await?;
    b.wait_js(
        "the last frame after End",
        &format!("return window.sarReplay.index === {n} - 1;"),
        SHORT,
    )
    .await?;
    b.wait_js(
        "the explorer's map overlay in the replay",
        &overlay_js("replay-canvas"),
        SHORT,
    )
    .await
}

#[tokio::test]
async fn an_explorer_launched_from_the_form_shows_its_grid_and_seen_floor_live_and_in_replay()
-> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    open_launch(&b, &s).await?;
    let click = |css: &'static str| {
        let b = &b;
        async move { b.client.find(Locator::Css(css)).await?.click().await }
    };
    click("input[name=team][value=explorer_ugv]").await?;
    b.wait_css("select[name=explorer_visit]", SHORT)
        .await?
        .select_by_value("after_search")
        .await?;
    click("input[name=pace][value='10']").await?;
    type_into(&b, "input[name=time_limit_s]", "20").await?;
    click("form button[type=submit]").await?;
    let id = b
        .wait_js(
            "the live view of the launched explorer",
            "const m = /^#\\/live\\/(.+)$/.exec(location.hash); return m && m[1];",
            SHORT,
        )
        .await?;
    let id = id.as_str().unwrap_or_default().to_owned();

    // Live: the overlay appears with the explorer's label, known cells and seen floor.
    let live = b
        .wait_js(
            "the explorer's map overlay live",
            &overlay_js("live-canvas"),
            Duration::from_secs(30),
        )
        .await?;
    assert!(
        live[0].as_u64().unwrap_or(0) > 0,
        "known grid cells: {live}"
    );
    let label = b
        .js("const l = document.getElementById('grid-label'); return !l.closest('.toolbar').hidden && l.textContent;")
        .await?;
    assert!(
        label
            .as_str()
            .unwrap_or_default()
            .starts_with("Explorer map overlay"),
        "{label}"
    );
    shot(&b, "live-explorer_ugv").await?;
    let m = s._app.wait_finished(&id).await;
    assert_eq!(m["request"]["team"], "explorer_ugv", "{m}");
    assert_eq!(m["request"]["explorer"]["visit"], "after_search", "{m}");

    // Replay, at the last frame: what the last recorded grid holds.
    let (_, replay) = s._app.get_json(&format!("/api/missions/{id}/frames")).await;
    let last_grid = replay["frames"]
        .as_array()
        .unwrap()
        .iter()
        .rev()
        .find_map(|f| f.get("grid"))
        .expect("a recorded grid")
        .clone();
    let count = |v: &Value, pred: fn(&Value) -> bool| {
        v.as_array().unwrap().iter().filter(|x| pred(x)).count()
    };
    let layers = &last_grid["explorer"];
    let want = json!([
        count(&last_grid["cells"], |c| c.as_f64().unwrap() >= 0.0),
        count(&layers["seen"], |c| c.as_u64() == Some(1)),
        layers["frontiers"].as_array().unwrap().len(),
        layers["estimates"].as_array().unwrap().len(),
    ]);
    let drawn = overlay_at_last_frame(&b, &s.base, &id).await?;
    assert_eq!(drawn, want, "replay overlay vs the last recorded grid");
    shot(&b, "replay-explorer_ugv").await?;

    // Unticked, the overlay and its mirror go.
    click("#grid-toggle").await?;
    b.wait_js(
        "no overlay once unticked",
        "return document.getElementById('replay-canvas').dataset.seenCells === undefined;",
        SHORT,
    )
    .await?;

    no_errors(&b.console_errors(|_| false).await?);
    b.close().await;
    Ok(())
}

/// A large grid recorded as patches (issue #37): an explorer's mission on a generated
/// 10 × 10 m floor (a 200 × 200-cell map, key frames and patches of changed tiles) replays
/// at its last frame with the overlay of the grid rebuilt from all its grid frames in
/// order — a replay that drew the last patch as the grid would show a few tiles at most.
#[tokio::test]
async fn a_replay_draws_a_large_grid_rebuilt_from_its_patches() -> anyhow::Result<()> {
    use sim_core::mission::GridFrame;
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    let (status, site) = s
        ._app
        .post_json(
            "/api/generator",
            &json!({"seed": 2, "arena_size_m": 10, "rocks": 30, "victims": 3}),
        )
        .await;
    assert_eq!(status, 200, "{site}");
    let (status, m) = s
        ._app
        .post_json(
            "/api/missions",
            &json!({"scenario_spec": site, "team": "explorer_ugv", "seed": 1,
                    "time_limit_s": 130}),
        )
        .await;
    assert_eq!(status, 202, "{m}");
    let id = m["id"].as_str().unwrap().to_owned();
    s._app.wait_finished(&id).await;
    let (_, replay) = s._app.get_json(&format!("/api/missions/{id}/frames")).await;
    let (mut whole, mut patches) = (None::<GridFrame>, 0);
    for f in replay["frames"].as_array().unwrap() {
        let Some(g) = f.get("grid") else { continue };
        let g: GridFrame = serde_json::from_value(g.clone())?;
        patches += usize::from(g.patch);
        whole
            .get_or_insert_with(|| GridFrame::unknown_like(&g))
            .apply(&g);
    }
    assert!(patches > 0, "the grid is recorded as patches");
    let g = whole.expect("a recorded grid");
    let layers = g.explorer.as_ref().unwrap();
    let want = json!([
        g.cells.iter().filter(|&&c| c >= 0.0).count(),
        layers.seen.iter().filter(|&&v| v == 1).count(),
        layers.frontiers.len(),
        layers.estimates.len(),
    ]);
    let drawn = overlay_at_last_frame(&b, &s.base, &id).await?;
    assert_eq!(
        drawn, want,
        "replay overlay vs the grid rebuilt from its patches"
    );
    no_errors(&b.console_errors(|_| false).await?);
    b.close().await;
    Ok(())
}
