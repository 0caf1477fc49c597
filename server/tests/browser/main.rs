//! The `browser` area: the dashboard in real headless Chromium (driven through
//! `chromedriver`) against the real server. Skips with a message when Chromium is missing,
//! unless `SAR_REQUIRE_BROWSER=1` (CI).

#[path = "../support/mod.rs"]
mod support;

mod chromium;
mod dashboard;
