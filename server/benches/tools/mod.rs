//! The benchmarks' measuring tools, apart from the test support: an open-loop load
//! generator and a sampler of the host's CPU steal. Their own tests run in the `api` test
//! area (`tests/api/bench_tools.rs`), which includes these files.

pub mod open_loop;
pub mod steal;
