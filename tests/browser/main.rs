//! The `browser` area: the dashboard in real headless Chromium (driven through
//! `chromedriver`) against the real server. Skips with a message when Chromium is missing,
//! unless `SAR_REQUIRE_BROWSER=1` (CI). `dashboard`: the pages and their flows; `teams`:
//! teams of several robots drawn robot by robot, with their per-robot figures; `explorer`:
//! the exploring ground robot launched and its map layers drawn live and in replay; `planner`:
//! what a planner decides from (distinct ids, plain-word errors, timelines, progress, bounds);
//! `reports`: the Report page leading with its verdict; `walk`: a planner's whole question asked from the dashboard (every team kind, the floor
//! from the form, verdicts over layouts, the recording budget).

#[path = "../support/mod.rs"]
mod support;

mod chromium;
mod crossover;
mod dashboard;
mod explorer;
mod planner;
mod reports;
mod sites;
mod teams;
mod walk;
