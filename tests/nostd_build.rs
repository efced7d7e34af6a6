//! The code `robot!` generates builds without std: `articulate-nostd` (f32
//! robots and a controller on the runtime without its `std` feature) is built
//! on its own, so that no other package's features unify into it (resolver 2),
//! with `--cfg articulate_nostd_check`, which gives it a `#[panic_handler]`:
//! that collides with std's (E0152) if any crate in its graph links std.
//!
//! It uses a target directory of its own, kept under `target/tmp`, so that
//! its feature set never invalidates the workspace's artifacts; warm, it is a
//! no-op build (about 0.2 s; cold, about 50 s on two cores).

use std::path::Path;
use std::process::Command;
use std::time::Instant;

#[test]
fn nostd_crate_builds_without_std() {
    let target_dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("nostd");
    let start = Instant::now();
    let out = Command::new(env!("CARGO"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["rustc", "-p", "articulate-nostd", "--lib", "--offline", "--target-dir"])
        .arg(&target_dir)
        .args(["--", "--cfg", "articulate_nostd_check"])
        // A one-off check: no debug info, no incremental state (half the cold time).
        .env("CARGO_PROFILE_DEV_DEBUG", "0")
        .env("CARGO_INCREMENTAL", "0")
        .output()
        .expect("cargo runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "the no_std build of articulate-nostd failed ({}):\n{stderr}", out.status);
    println!("no_std build of articulate-nostd: {:.1} s in {}", start.elapsed().as_secs_f64(), target_dir.display());
}
