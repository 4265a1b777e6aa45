//! `cluster/slurm/sweep.sbatch` and `cluster/slurm/merge.sbatch` run by `bash` as Slurm would run them,
//! without Slurm (the `#SBATCH` lines are comments to bash): the 4 tasks of an array 0-3 on the short
//! scenario (`tests/scenarios/sweep_short.toml`), 20 starts, then the merge step. The merged sweep.csv is
//! byte for byte the unsharded sweep's and the merged summary.json equals its (rates included) but for the
//! wall time.

use crate::support::cli;

use cli::{succeeded, summary_without_wall_time as summary};
use std::path::Path;
use std::process::{Command, Output};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const SURFNAV: &str = env!("CARGO_BIN_EXE_surfnav");
const SCENARIO: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/scenarios/sweep_short.toml"
);
const N: &str = "20";
const SEED: &str = "3";
const TASKS: usize = 4;

/// `bash SCRIPT` (a file of `cluster/slurm/`) with only PATH and `env`: nothing of the test's own
/// environment (a Slurm variable, N, OUT, ...) reaches the script.
fn bash(script: &str, env: &[(&str, &str)]) -> Output {
    let mut command = Command::new("bash");
    command
        .arg(Path::new(ROOT).join("cluster/slurm").join(script))
        .env_clear()
        .current_dir(ROOT);
    if let Some(path) = std::env::var_os("PATH") {
        command.env("PATH", path);
    }
    command.envs(env.iter().copied());
    command.output().expect("run bash")
}

#[test]
fn the_slurm_scripts_shard_and_merge_into_the_unsharded_sweep() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("shards");
    let out_str = out.to_str().unwrap();

    // The unsharded sweep.
    let whole = tmp.path().join("whole");
    let output = Command::new(SURFNAV)
        .args(["sweep", SCENARIO, "--n", N, "--seed", SEED, "--out"])
        .arg(&whole)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_MIN")
        .env_remove("SLURM_ARRAY_TASK_COUNT")
        .env_remove("JOB_COMPLETION_INDEX")
        .env_remove("AWS_BATCH_JOB_ARRAY_INDEX")
        .env_remove("AWS_BATCH_JOB_ARRAY_SIZE")
        .output()
        .expect("run surfnav");
    succeeded(&output, "the unsharded sweep");

    // The array's tasks, as sbatch --array=0-3 would start them.
    let count = TASKS.to_string();
    for k in 0..TASKS {
        let id = k.to_string();
        let env = [
            ("SURFNAV", SURFNAV),
            ("SCENARIO", SCENARIO),
            ("N", N),
            ("SEED", SEED),
            ("OUT", out_str),
            ("SLURM_ARRAY_TASK_ID", id.as_str()),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_COUNT", count.as_str()),
        ];
        let output = bash("sweep.sbatch", &env);
        succeeded(&output, &format!("task {k}"));
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(
            stderr.contains(&format!("shard {k}/{TASKS}")),
            "task {k} did not run shard {k}/{TASKS}: {stderr}"
        );
        let shard = out.join(format!("shard-{k}"));
        assert!(shard.join("shard.json").is_file(), "no {}", shard.display());
    }

    // The merge step (what `sbatch --dependency=afterok:$JOBID merge.sbatch` runs).
    let output = bash("merge.sbatch", &[("SURFNAV", SURFNAV), ("OUT", out_str)]);
    succeeded(&output, "the merge");
    let merged = out.join("merged");
    let (a, b) = (
        std::fs::read(whole.join("sweep.csv")).unwrap(),
        std::fs::read(merged.join("sweep.csv")).unwrap(),
    );
    assert!(
        a == b,
        "the merged sweep.csv differs from the unsharded one"
    );
    let (whole, merged) = (summary(&whole), summary(&merged));
    for rate in [
        "reached_surface",
        "converged",
        "completed",
        "in_target_cell",
        "completed_in_target_cell",
        "tracked_within_tolerance",
    ] {
        assert!(whole[rate]["fraction"].is_number(), "no rate {rate}");
        assert_eq!(merged[rate], whole[rate], "{rate}");
    }
    assert_eq!(merged, whole);

    // Outside a job array, the script refuses rather than run the whole sweep.
    let output = bash("sweep.sbatch", &[("SURFNAV", SURFNAV), ("OUT", out_str)]);
    assert!(!output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains("SLURM_ARRAY_TASK_ID"));
}
