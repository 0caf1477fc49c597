//! The `api` area: the REST API on the real app (in-process, `127.0.0.1:0`, a temporary
//! SQLite file) — health, missions, batches and comparisons, and the `openapi.yaml`
//! contract checked against every answer and by schemathesis, the MCAP recordings read back
//! by an independent reader. One test binary; each module is a suite.

#[path = "../support/mod.rs"]
mod support;

mod batches;
mod bench_tools;
mod crossover;
mod endurance;
mod health;
mod missions;
mod openapi;
mod planner;
mod recordings;
mod reports;
mod scale;
mod schemathesis;
mod sites;
mod sweeps;
mod teams;
mod uav_flight;
