//! The Sites page in real Chromium against the real server: a ROS map uploaded with its
//! image is imported and drawn (walls, floor, victims, start poses, the drone's coverage
//! path), a bad file is refused with the API's message naming the field, and the page
//! launches a comparison of the three teams on the site.

use crate::chromium::Browser;
use crate::dashboard::{ONE_BROWSER, SHORT, no_errors, service, shot, type_into};
use fantoccini::Locator;

/// The file's canonical path (chromedriver uploads only canonical paths).
fn data(rel: &str) -> String {
    let p = format!("{}/../tests/data/sites/{rel}", env!("CARGO_MANIFEST_DIR"));
    std::fs::canonicalize(p).unwrap().display().to_string()
}

#[tokio::test]
async fn a_site_is_uploaded_drawn_and_compared() -> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    b.goto(&format!("{}/#/sites", s.base)).await?;
    // A bad file first: the API's message, naming the field, is shown.
    let dir = tempfile::tempdir()?;
    let bad = dir.path().join("bad.map");
    std::fs::write(&bad, "type octile\nheight 1\nwidth 2\nmap\n.?\n")?;
    b.wait_css("#site-import input[type=file]", SHORT)
        .await?
        .send_keys(bad.to_str().unwrap())
        .await?;
    type_into(&b, "#site-import input[name=victims]", "1").await?;
    b.client
        .find(Locator::Css("#site-import button[type=submit]"))
        .await?
        .click()
        .await?;
    let msg = b
        .wait_js("the refusal", "const m = document.querySelector('#site-import .message'); return m.dataset.field ? m.textContent : '';", SHORT)
        .await?;
    assert!(msg.as_str().unwrap().contains("bad.map:5"), "{msg}");
    // The ROS map and its image together.
    let files = format!(
        "{}\n{}",
        data("turtlebot3_world/map.yaml"),
        data("turtlebot3_world/map.pgm")
    );
    let input = b.wait_css("#site-import input[type=file]", SHORT).await?;
    b.js("document.querySelector('#site-import input[type=file]').value = ''; return true;")
        .await?;
    input.send_keys(&files).await?;
    type_into(&b, "#site-import input[name=victims]", "3").await?;
    type_into(&b, "#site-import input[name=name]", "tb3-browser").await?;
    b.client
        .find(Locator::Css("#site-import button[type=submit]"))
        .await?
        .click()
        .await?;
    let drawn = b
        .wait_js(
            "the site drawn",
            "const s = window.sarSite; return s && s.scenario.name === 'tb3-browser' && location.hash === '#/sites/tb3-browser' ? s.drawn : null;",
            std::time::Duration::from_secs(60),
        )
        .await?;
    assert!(drawn["wall"].as_u64().unwrap() > 10, "{drawn}");
    assert_eq!(drawn["victims"], 3);
    assert!(drawn["path"].as_u64().unwrap() > 4, "{drawn}");
    let canvas = b
        .js("return document.getElementById('site-canvas').dataset.walls;")
        .await?;
    assert_eq!(canvas.as_str().unwrap(), drawn["wall"].to_string());
    let listed = b
        .js("return [...document.querySelectorAll('.site-list a')].map(a => a.textContent);")
        .await?;
    assert!(
        listed
            .as_array()
            .unwrap()
            .iter()
            .any(|n| n == "tb3-browser"),
        "{listed}"
    );
    shot(&b, "sites").await?;
    // Launch the comparison: the Compare page follows the new batch.
    type_into(&b, "#site-view input[name=count]", "1").await?;
    b.client
        .find(Locator::Css("#site-compare"))
        .await?
        .click()
        .await?;
    let hash = match b
        .wait_js(
            "the compare page",
            "return location.hash.startsWith('#/compare?batch=') ? location.hash : '';",
            SHORT,
        )
        .await
    {
        Ok(h) => h,
        Err(e) => {
            let shown = b
                .js("return document.querySelector('#site-import .message').textContent;")
                .await?;
            panic!("{e}; the page says: {shown}");
        }
    };
    let id = hash
        .as_str()
        .unwrap()
        .trim_start_matches("#/compare?batch=")
        .to_string();
    let (status, batch) = s._app.get_json(&format!("/api/batches/{id}")).await;
    assert_eq!(status, 200, "{batch}");
    // The refused upload is logged by Chromium as a failed resource (422); nothing else.
    no_errors(
        &b.console_errors(|e| e.source == "network" && e.message.contains("422"))
            .await?,
    );
    b.close().await;
    Ok(())
}

/// The replay of a mission on an imported site zooms about the cursor with the real mouse
/// wheel (WebDriver wheel actions), pans with a real drag and fits again with the button:
/// the scale, the world point at the centre and the drawn pixels change as they should,
/// and the world point under the cursor stays under it while zooming.
#[tokio::test]
async fn a_site_replay_zooms_about_the_cursor_pans_and_fits() -> anyhow::Result<()> {
    use fantoccini::actions::{
        InputSource, MOUSE_BUTTON_LEFT, MouseActions, PointerAction, WheelAction, WheelActions,
    };
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    let form = reqwest::multipart::Form::new()
        .part(
            "file",
            reqwest::multipart::Part::bytes(std::fs::read(data("movingai/room-64-64-8.map"))?)
                .file_name("room.map"),
        )
        .text("victims", "2")
        .text("name", "room-replay");
    let resp = s
        ._app
        .client
        .post(s._app.url("/api/scenarios/import"))
        .multipart(form)
        .send()
        .await?;
    assert_eq!(resp.status().as_u16(), 201);
    let (status, m) = s
        ._app
        .post_json(
            "/api/missions",
            &serde_json::json!({"scenario": "room-replay", "team": "uav_ugv", "seed": 0, "time_limit_s": 3}),
        )
        .await;
    assert_eq!(status, 202, "{m}");
    let id = m["id"].as_str().unwrap().to_string();
    let m = s._app.wait_finished(&id).await;
    assert_eq!(m["status"], "finished", "{m}");
    b.goto(&format!("{}/#/replay/{id}", s.base)).await?;
    b.wait_js(
        "the site replay loaded",
        "return window.sarReplay && window.sarReplay.frames > 1 && document.getElementById('replay-canvas').dataset.pxPerM !== undefined;",
        SHORT,
    )
    .await?;
    // The view as the canvas mirrors it, the world point under viewport point (X, Y), and
    // the canvas's pixels.
    const VIEW: &str = "const c = document.getElementById('replay-canvas'); const r = c.getBoundingClientRect();
        const [cx, cy] = c.dataset.viewCenter.split(',').map(Number); const k = Number(c.dataset.pxPerM);
        const world = (X, Y) => { const px = (X - r.left) / r.width * c.width, py = (Y - r.top) / r.height * c.height;
                                  return [cx + (px - c.width / 2) / k, cy - (py - c.height / 2) / k]; };";
    let view = |extra: &str| format!("{VIEW} return {extra};");
    let before = b
        .js(&view("{zoom: Number(c.dataset.zoom), k, cx, cy, left: r.left, top: r.top, w: r.width, h: r.height, png: c.toDataURL()}"))
        .await?;
    assert_eq!(before["zoom"], 1.0, "{}", before["zoom"]);
    let f = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap();
    // A point in the canvas's upper left quarter (off the centre, so the zoom's fixed
    // point is tested).
    let (x, y) = (
        (f(&before, "left") + 0.3 * f(&before, "w")).round(),
        (f(&before, "top") + 0.35 * f(&before, "h")).round(),
    );
    let under = b.js(&view(&format!("world({x}, {y})"))).await?;
    let mut wheel = WheelActions::new("wheel".into());
    wheel.push(WheelAction::Scroll {
        duration: None,
        x: x as i64,
        y: y as i64,
        delta_x: 0,
        delta_y: -120,
    });
    b.client.perform_actions(wheel).await?;
    let zoomed = b
        .wait_js(
            "the wheel zoom",
            &view("Number(c.dataset.zoom) > 1 && {zoom: Number(c.dataset.zoom), k, cx, cy, png: c.toDataURL()}"),
            SHORT,
        )
        .await?;
    assert_eq!(zoomed["zoom"], 1.25, "one wheel notch");
    assert!((f(&zoomed, "k") / f(&before, "k") - 1.25).abs() < 1e-4);
    assert_ne!(zoomed["png"], before["png"], "the picture changed");
    let still = b.js(&view(&format!("world({x}, {y})"))).await?;
    for i in 0..2 {
        let (a, w) = (still[i].as_f64().unwrap(), under[i].as_f64().unwrap());
        assert!(
            (a - w).abs() < 0.02,
            "the point under the cursor stays: {still} vs {under}"
        );
    }
    assert!(
        (f(&zoomed, "cx") - f(&before, "cx")).abs() > 0.1,
        "zoomed about the cursor, not the centre"
    );
    // A drag 80 px left and 40 px up moves the view's centre 80 px right and 40 px down.
    let mouse = MouseActions::new("mouse".into())
        .then(PointerAction::MoveTo {
            duration: None,
            x,
            y,
        })
        .then(PointerAction::Down {
            button: MOUSE_BUTTON_LEFT,
        })
        .then(PointerAction::MoveBy {
            duration: Some(std::time::Duration::from_millis(100)),
            x: -80.0,
            y: -40.0,
        })
        .then(PointerAction::Up {
            button: MOUSE_BUTTON_LEFT,
        });
    b.client.perform_actions(mouse).await?;
    let panned = b
        .wait_js(
            "the drag's pan",
            &view(&format!(
                "cx !== {} && {{k, cx, cy, png: c.toDataURL(), css_k: k * r.width / c.width}}",
                f(&zoomed, "cx")
            )),
            SHORT,
        )
        .await?;
    let css_k = f(&panned, "css_k");
    assert!(
        (f(&panned, "cx") - (f(&zoomed, "cx") + 80.0 / css_k)).abs() < 0.05,
        "{panned}"
    );
    assert!(
        (f(&panned, "cy") - (f(&zoomed, "cy") - 40.0 / css_k)).abs() < 0.05,
        "{panned}"
    );
    assert_eq!(f(&panned, "k"), f(&zoomed, "k"), "a pan keeps the scale");
    assert_ne!(panned["png"], zoomed["png"]);
    // Fit: the whole site again.
    b.client
        .find(Locator::Css(
            ".zoom-controls button[aria-label='Show the whole arena']",
        ))
        .await?
        .click()
        .await?;
    let fit = b
        .js(&view("{zoom: Number(c.dataset.zoom), k, cx, cy}"))
        .await?;
    assert_eq!(fit["zoom"], 1.0);
    for key in ["k", "cx", "cy"] {
        assert!(
            (f(&fit, key) - f(&before, key)).abs() < 1e-6,
            "{key}: {fit} vs {before}"
        );
    }
    shot(&b, "site-replay").await?;
    no_errors(&b.console_errors(|_| false).await?);
    b.close().await;
    Ok(())
}
