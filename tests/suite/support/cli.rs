//! Helpers of the tests that run the `surfnav` binary: shared by `tests/suite/cli_sweep.rs`,
//! `tests/suite/cli_sweep_shards.rs` and `tests/suite/cluster_slurm.rs` (each includes it with `#[path]`).

#![allow(dead_code)]

use std::path::Path;
use std::process::Output;

/// Asserts that `output`'s process succeeded, showing its stderr if not.
pub(crate) fn succeeded(output: &Output, what: &str) {
    assert!(
        output.status.success(),
        "{what} failed ({:?}): {}",
        output.status.code(),
        String::from_utf8_lossy(&output.stderr)
    );
}

/// `dir`'s summary.json without its wall time (a merge's is the sum of its shards'), which must be there
/// and ≥ 0.
pub(crate) fn summary_without_wall_time(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    let mut value: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let wall = value
        .as_object_mut()
        .unwrap()
        .remove("wall_time_s")
        .expect("wall_time_s");
    assert!(wall.as_f64().is_some_and(|w| w >= 0.0));
    value
}
