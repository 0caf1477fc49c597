//! The Report page in real Chromium against the real server: a small site report is
//! launched from its form (site, compositions, layouts, victims, deadline, level), and its
//! page leads with the verdict sentence the API computed, ranks the table as the API does
//! and marks the cheapest composition's row, draws each composition's rescue curve with the
//! deadline line, and pictures the site.

use std::time::Duration;

use crate::chromium::Browser;
use crate::dashboard::{ONE_BROWSER, SHORT, no_errors, service, shot, type_into};
use fantoccini::Locator;

#[tokio::test]
async fn a_report_launched_from_the_form_leads_with_its_verdict_and_marks_the_cheapest()
-> anyhow::Result<()> {
    let _one = ONE_BROWSER.lock().await;
    let Some(b) = Browser::start().await? else {
        return Ok(());
    };
    let s = service().await;
    b.goto(&format!("{}/#/report", s.base)).await?;
    // The nav link is there and current; the map preview draws the chosen site.
    let current = b
        .wait_js(
            "the Report page",
            "const a = document.querySelector('header nav a[aria-current=page]'); return a && a.dataset.page;",
            SHORT,
        )
        .await?;
    assert_eq!(current, "report");
    b.wait_js(
        "the map preview",
        "return document.getElementById('map-preview').dataset.shows === 'scenario-1';",
        SHORT,
    )
    .await?;
    // Three compositions: uncheck the defaults but two, add slam_ugv.
    b.js("for (const c of document.querySelectorAll('input[name=compositions]')) c.checked = ['explorer_ugv', 'uav_ugv', 'slam_ugv'].includes(c.value); return true;")
        .await?;
    type_into(&b, "#r-layouts", "2").await?;
    type_into(&b, "#r-victims", "2").await?;
    type_into(&b, "#r-limit", "40").await?;
    type_into(&b, "#r-deadline", "30").await?;
    type_into(&b, "#r-level", "50").await?;
    b.client
        .find(Locator::Css("#r-submit"))
        .await?
        .click()
        .await?;
    let id = b
        .wait_js(
            "the report's page",
            "const m = location.hash.match(/^#\\/reports\\/(.+)$/); return m && document.getElementById('main').dataset.done === 'true' ? m[1] : null;",
            Duration::from_secs(120),
        )
        .await?;
    let id = id.as_str().unwrap().to_owned();
    let (status, view) = s._app.get_json(&format!("/api/reports/{id}")).await;
    assert_eq!(status, 200, "{view}");
    assert_eq!(view["request"]["compositions"].as_array().unwrap().len(), 3);

    // The page leads with the sentence.
    let first = b
        .js("const p = document.querySelector('#main [data-verdict]'); const all = [...document.querySelectorAll('#main p, #main table, #main svg, #main canvas')]; return [p.textContent, all.indexOf(p)];")
        .await?;
    assert_eq!(first[0], view["verdict"], "{first}");
    assert_eq!(first[1], 0, "the verdict comes first");
    // The table in the API's order, the cheapest row marked (and only it).
    let rows = b
        .js("return [...document.querySelectorAll('#report-table tbody tr')].map(r => [r.dataset.team, r.hasAttribute('data-cheapest')]);")
        .await?;
    let rows = rows.as_array().unwrap();
    let table = view["table"].as_array().unwrap();
    assert_eq!(rows.len(), table.len());
    for (r, t) in rows.iter().zip(table) {
        assert_eq!(r[0], t["team"], "{rows:?}");
        assert_eq!(
            r[1],
            view["cheapest"] == t["team"],
            "{rows:?} {}",
            view["cheapest"]
        );
    }
    assert!(
        !view["cheapest"].is_null(),
        "a level of 50 % is met here: {view}"
    );
    // One curve per composition, and the deadline line.
    let chart = b
        .js("const g = document.querySelector('#report-chart svg'); return [g.querySelectorAll('path.curve').length, g.querySelector('line.deadline').dataset.deadline];")
        .await?;
    assert_eq!(chart[0], 3);
    assert_eq!(chart[1], "30");
    // The site's picture: a layout the missions ran.
    b.wait_js(
        "the site picture",
        "const s = document.getElementById('report-site').dataset.shows; return s && s.startsWith('scenario-1.');",
        SHORT,
    )
    .await?;
    shot(&b, "report").await?;
    no_errors(&b.console_errors(|_| false).await?);
    b.close().await;
    Ok(())
}
