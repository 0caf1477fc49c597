//! Site reports: for one site, the team compositions a planner can field, run on the
//! same victim layouts with the same seeds, answered as a ranked table and one verdict
//! sentence ("which team do I send?").
//!
//! # What a report is
//! A report is a batch of kind `report` planned by the sweep's code with no axes: the
//! request's site (`scenario`, `scenario_spec` or `generator`), its `layouts` and mission
//! options are the sweep's base, its `compositions` the sweep's teams, and its `seeds`
//! (default `[0]`) run for every composition on every layout — paired, so that each
//! composition meets the same victims under the same noise. Batch control (cancel,
//! retry, extend), progress, the recording budget and durability are the batches'.
//!
//! # The table
//! Per composition: its robots and their cost (per kind, `costs`, default one a robot),
//! the restricted mean time to full rescue with its CI (failures counted,
//! [`crate::domain::stats::TeamStats::full_rescue_rmst`]), and the probability of
//! reaching everyone within `deadline_s` (default the time limit) with its interval
//! ([`crate::domain::stats::deadline::within`] over
//! [`crate::domain::stats::full_rescue`]). Rows are ranked by that probability
//! (descending), then RMST (ascending), then cost, then name. A composition *meets the
//! level* when its point estimate is at least `level` (default 0.9); the **cheapest**
//! such composition is recommended (ties by probability, then RMST), and the verdict
//! names it beside the best ground-only composition.
//!
//! # Layout
//! - `request`: the request as sent, split into the sweep it plans and the report's
//!   own fields; the stored spec and the site it describes.
//! - `view`: the ranked table, the recommendation, the verdict, curves and warnings.
//!
//! Resolving the site reads the store: that half is `app::reports`.

mod request;
mod view;

pub use request::*;
pub use view::*;
