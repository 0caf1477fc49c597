//! The `reliability` area: what the service guarantees under crashes, signals, overload,
//! bad input, fuzzing, slow viewers, SQLite trouble, a full disk, hostile clients and
//! bounded resources, its logs and its online backup, each against the
//! real server (the real `sar` binary where a process must be killed, signalled or
//! restarted), and the binary's glibc string-function re-exec. One test binary; each
//! module is a suite.

#[path = "../support/mod.rs"]
mod support;

mod access;
mod backup;
mod bad_input;
mod bounds;
mod crash;
mod disk;
mod fuzz;
mod logs;
mod overload;
mod shutdown;
mod sqlite;
mod string_functions;
mod viewers;
