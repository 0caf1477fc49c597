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
