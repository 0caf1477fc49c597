//! The service's domain: pure types and rules, with no HTTP, no storage and no clock
//! beyond timestamps. It depends on sim-core (and the build identity of [`crate::provenance`]);
//! the use cases that read or write the
//! store are one layer up ([`crate::app`]), and its refusals ([`error::DomainError`]) are
//! turned into HTTP answers by [`crate::http::error`].
//!
//! # Layout
//! - [`model`]: what clients send, what is stored and what is answered (missions,
//!   batches, results with their build, mission options declared once).
//! - [`error`]: why the domain refuses a request (a field and why, not found, conflict).
//! - [`json`]: JSON typed into the request types, every error naming the field.
//! - [`catalog`]: the built-in scenarios, scenario names, a client's scenario validated.
//! - [`plan`]: the checks by which requests become the missions the queue stores (teams,
//!   seeds, growth rules, tags and notes, the recording budget).
//! - [`budget`]: the recording budget a mission or a batch must fit.
//! - [`sweeps`]: sweep requests, their grid of points, and the answered grid of figures.
//! - [`reports`]: site reports — compositions on a site's layouts, ranked, with a verdict.
//! - [`control`]: batch control's requests and rules (retry, extend, annotate, growth
//!   until a precision is reached).
//! - [`comparisons`]: results grouped like with like and the teams compared in each.
//! - [`csv`]: the CSV exports of comparisons and missions.
//! - [`stats`]: the statistics (success rates, times, RMST, rescue curves, A₁₂).

pub mod budget;
pub mod catalog;
pub mod comparisons;
pub mod control;
pub mod csv;
pub mod error;
pub mod json;
pub mod model;
pub mod plan;
pub mod reports;
pub mod stats;
pub mod sweeps;
