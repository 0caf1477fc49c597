//! The build identity of the simulation code this server runs: a content hash of
//! sim-core's sources, manifest and data (`SAR_SIM_BUILD`), and the git commit of the
//! checkout when there is one (`SAR_GIT_COMMIT`, empty otherwise; a build never fails
//! for want of git). Results record the hash, so comparisons never pool results of
//! different simulation code.

#[path = "src/provenance/source_hash.rs"]
#[allow(dead_code)]
mod source_hash;

use std::path::Path;

/// What of sim-core makes its behaviour: tests and benches do not.
const SIM_ROOTS: &[&str] = &["src", "Cargo.toml", "data"];

fn main() {
    let sim_core = Path::new(env!("CARGO_MANIFEST_DIR")).join("../sim-core");
    let files =
        source_hash::source_files(&sim_core, SIM_ROOTS).expect("listing sim-core's sources");
    let hash = source_hash::hash_files(&sim_core, &files).expect("hashing sim-core's sources");
    for root in SIM_ROOTS {
        // A directory is watched for added and removed files too.
        println!("cargo:rerun-if-changed={}", sim_core.join(root).display());
    }
    for f in &files {
        println!("cargo:rerun-if-changed={}", f.display());
    }
    println!("cargo:rerun-if-changed=src/provenance/source_hash.rs");
    // `sqlx::migrate!` embeds the migrations: a new one rebuilds the store.
    println!("cargo:rerun-if-changed=../migrations");
    let (sim_build, commit) = (&hash[..16], git_commit().unwrap_or_default());
    println!("cargo:rustc-env=SAR_SIM_BUILD={sim_build}");
    println!("cargo:rustc-env=SAR_GIT_COMMIT={commit}");
    let version = std::env::var("CARGO_PKG_VERSION").unwrap_or_default();
    let line = if commit.is_empty() {
        format!("{version} (sim build {sim_build})")
    } else {
        format!("{version} (sim build {sim_build}, commit {commit})")
    };
    println!("cargo:rustc-env=SAR_VERSION_LINE={line}");
}

/// The commit checked out, if git and a repository are there.
fn git_commit() -> Option<String> {
    let out = std::process::Command::new("git")
        .args(["rev-parse", "--short=12", "HEAD"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()?;
    let commit = String::from_utf8(out.stdout).ok()?.trim().to_string();
    (out.status.success() && !commit.is_empty()).then_some(commit)
}
