//! Parameter sweeps: a base mission request, axes to vary over it, teams and seeds,
//! expanded into a grid of points and then into missions.
//!
//! # Expansion (deterministic)
//! Axes are taken in the order of their names (a JSON object's keys have no order of
//! their own); the grid is their Cartesian product with the **last axis varying
//! fastest**, and point `i` is the `i`-th combination. A range `{"from", "to", "step"}`
//! expands to `from, from + step, …` up to `to` (inclusive within a millionth of a
//! step), each value rounded to 12 significant digits so that `0.1 × 3` reads `0.3`;
//! integral bounds and steps give integers. Missions run **seed-major**: for each seed,
//! every point, every team (a half-done sweep has every point on the same seeds).
//!
//! Each point is the base with its axis values set (`radio.loss` sets `loss` in the
//! base's `radio` object), parsed and checked exactly as a mission request is (one
//! validator); an error names `axes.<axis>` when an axis value is at fault and
//! `base.<field>` otherwise. A point's scenario is the base's (or the `scenario` axis's)
//! stored or built-in scenario, or one made by sim-core's generator from `generator`
//! (seed, rocks, victims, square arena side), sent inline with its missions under a name
//! that spells its parameters (`generated-s3-r10-v3-a4`), so that two different contents
//! never share a name. With both a scenario and generator parameters, the generator fills
//! that scenario's floor (with as many victims unless told): `scenario-1-gen-s0-r10-v3`;
//! given an arena size too, the floor is the generator's own of that size and takes only
//! the scenario's victim count, so it is named as without a scenario
//! (`generated-s0-r10-v3-a12`): one content, one name.
//!
//! Team sizes are axes too: `uavs` (1–4) sets the drone team's UAV count at a point and
//! `ugvs` (1–4) every team's UGV count, so `teams: ["uav_ugv", "slam_ugv"]` with
//! `ugvs: [1, 2]` compares 1 + 1 with 0 + 1 and 1 + 2 with 0 + 2. `teams` lists any
//! compositions of either kind (`uav_ugv`, `explorer_ugv`, `explorer_2ugv`), and every
//! team is compared with the `reference` (default: the first drone team): at each point
//! `comparisons` holds one [`TeamVsReference`] per other team, its ratios dividing the
//! drone team's times by the ground team's when the two are of different kinds. No two
//! teams may be one composition at a point; every point's teams must have room to start
//! on its scenario.
//!
//! # Statistics
//! Per point and team, the figures of [`crate::domain::stats`] (success rate with its
//! Wilson interval, RMST with its CI, the mean over successful runs labelled so), and
//! between the teams the RMST difference and ratio and A₁₂: the grid the sweep page plots.
//! With a layout-seed axis (`generator.seed`, `layouts.seed`), the points that agree on
//! every other axis are also pooled (`pooled`): their runs form one paired comparison over
//! as many layouts, whose intervals resample layouts (the cluster bootstrap of
//! [`crate::domain::stats::paired`]), instead of one verdict per layout.
//!
//! # Layout
//! - `request`: the request as sent: the base, the axes a sweep may vary, the generator.
//! - `grid`: axes expanded into the grid of points, a point's request and its errors,
//!   the recording budget, the missions of a plan.
//! - `view`: the answers: a preview before launch, the grid of figures per point and
//!   team, and its CSV.
//!
//! Resolving a point's scenario reads the store: that half is `app::sweeps`.

mod grid;
mod request;
mod view;

pub use grid::*;
pub use request::*;
pub use view::*;

/// Most missions one sweep expands into.
pub const MAX_SWEEP_MISSIONS: usize = 100_000;
/// Most grid points of one sweep.
pub const MAX_SWEEP_POINTS: usize = 10_000;
