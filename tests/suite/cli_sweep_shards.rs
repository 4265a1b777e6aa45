//! `surfnav sweep --shard K/M` and `surfnav sweep merge` end to end on the short scenario
//! (`tests/scenarios/sweep_short.toml`): 4 shards of a 40-start sweep, merged, write what the unsharded
//! sweep writes (sweep.csv and the figures byte for byte, summary.json apart from its wall time); the merge
//! refuses a missing shard, a doubled one, one of another seed and one without its manifest, each in one
//! line naming it; the Slurm array variables select the shard; a bad `--shard` is an error of exit code 2.

use crate::support::cli;

use cli::{succeeded, summary_without_wall_time as summary};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SCENARIO: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/scenarios/sweep_short.toml"
);
const N: &str = "40";
const SEED: &str = "3";
/// The variables a shard is read from: cleared, so that the test's own environment cannot shard a sweep.
const SHARD_VARS: [&str; 6] = [
    "SLURM_ARRAY_TASK_ID",
    "SLURM_ARRAY_TASK_MIN",
    "SLURM_ARRAY_TASK_COUNT",
    "JOB_COMPLETION_INDEX",
    "AWS_BATCH_JOB_ARRAY_INDEX",
    "AWS_BATCH_JOB_ARRAY_SIZE",
];

fn surfnav(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_surfnav"));
    for var in SHARD_VARS {
        command.env_remove(var);
    }
    command.args(args).envs(env.iter().copied());
    command.output().expect("run surfnav")
}

/// The sweep of the short scenario with seed `seed` into `out`, with `extra` flags and `env`.
fn sweep(out: &Path, seed: &str, extra: &[&str], env: &[(&str, &str)]) -> Output {
    let mut args = vec![
        "sweep",
        SCENARIO,
        "--n",
        N,
        "--seed",
        seed,
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    surfnav(&args, env)
}

fn merge(dirs: &[&Path], out: &Path) -> Output {
    let mut args = vec!["sweep", "merge"];
    args.extend(dirs.iter().map(|d| d.to_str().unwrap()));
    args.extend(["--out", out.to_str().unwrap()]);
    surfnav(&args, &[])
}

/// The one line of a refusal: exit code 2, one line on stderr containing each of `names`.
fn refused(output: &Output, names: &[&str]) -> String {
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert_eq!(output.status.code(), Some(2), "not refused: {stderr}");
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "not one line: {stderr}"
    );
    for name in names {
        assert!(stderr.contains(name), "`{name}` not named: {stderr}");
    }
    stderr
}

fn files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn shards_merge_into_the_unsharded_sweep_and_bad_sets_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = |name: &str| -> PathBuf { tmp.path().join(name) };

    let whole = dir("whole");
    succeeded(&sweep(&whole, SEED, &[], &[]), "the unsharded sweep");
    let shards: Vec<PathBuf> = (0..4).map(|k| dir(&format!("shard-{k}"))).collect();
    for (k, shard) in shards.iter().enumerate() {
        let flag = format!("{k}/4");
        succeeded(&sweep(shard, SEED, &["--shard", &flag], &[]), "a shard");
        assert_eq!(files(shard), ["shard.json", "sweep.csv"]);
        let manifest: serde_json::Value =
            serde_json::from_slice(&std::fs::read(shard.join("shard.json")).unwrap()).unwrap();
        assert_eq!(manifest["shard"]["index"], k);
        assert_eq!(manifest["first"], 10 * k);
        assert_eq!(manifest["end"], 10 * (k + 1));
        assert_eq!(manifest["version"], env!("CARGO_PKG_VERSION"));
    }

    // Merged in any order: the same files, byte for byte but for summary.json's wall time.
    let merged = dir("merged");
    let given = [&shards[2], &shards[0], &shards[3], &shards[1]].map(PathBuf::as_path);
    succeeded(&merge(&given, &merged), "the merge");
    assert_eq!(files(&merged), files(&whole));
    for name in files(&whole) {
        if name != "summary.json" {
            let (a, b) = (
                std::fs::read(whole.join(&name)).unwrap(),
                std::fs::read(merged.join(&name)).unwrap(),
            );
            assert!(a == b, "{name} differs between the merge and the sweep");
        }
    }
    assert_eq!(summary(&merged), summary(&whole));

    let all: Vec<&Path> = shards.iter().map(PathBuf::as_path).collect();
    let out = dir("refused");
    // A missing shard.
    refused(&merge(&all[..3], &out), &["shard 3/4", "missing"]);
    // A doubled shard.
    let doubled = [all[0], all[1], all[2], all[2], all[3]];
    refused(&merge(&doubled, &out), &["shard-2", "2/4", "twice"]);
    // A shard of another seed.
    let other = dir("other-seed");
    succeeded(
        &sweep(&other, "4", &["--shard", "3/4"], &[]),
        "a shard of seed 4",
    );
    let mixed = [all[0], all[1], all[2], other.as_path()];
    refused(&merge(&mixed, &out), &["other-seed", "seed"]);
    // A shard without its manifest (killed before the end).
    let killed = dir("killed");
    std::fs::create_dir(&killed).unwrap();
    std::fs::copy(shards[1].join("sweep.csv"), killed.join("sweep.csv")).unwrap();
    let incomplete = [all[0], killed.as_path(), all[2], all[3]];
    refused(
        &merge(&incomplete, &out),
        &["killed", "shard.json", "incomplete"],
    );
    assert!(!out.exists(), "a refused merge wrote {}", out.display());

    // Slurm's array variables select the shard: task 12 of an array 10-13 is shard 2/4.
    let slurm = dir("slurm");
    let env = [
        ("SLURM_ARRAY_TASK_ID", "12"),
        ("SLURM_ARRAY_TASK_MIN", "10"),
        ("SLURM_ARRAY_TASK_COUNT", "4"),
    ];
    let output = sweep(&slurm, SEED, &[], &env);
    succeeded(&output, "the Slurm shard");
    assert!(String::from_utf8_lossy(&output.stderr).contains("shard 2/4"));
    assert_eq!(
        std::fs::read(slurm.join("sweep.csv")).unwrap(),
        std::fs::read(shards[2].join("sweep.csv")).unwrap()
    );
    // And AWS Batch's; Kubernetes' index needs --shards.
    let aws = dir("aws");
    let env = [
        ("AWS_BATCH_JOB_ARRAY_INDEX", "0"),
        ("AWS_BATCH_JOB_ARRAY_SIZE", "4"),
    ];
    succeeded(&sweep(&aws, SEED, &[], &env), "the AWS Batch shard");
    assert_eq!(
        std::fs::read(aws.join("sweep.csv")).unwrap(),
        std::fs::read(shards[0].join("sweep.csv")).unwrap()
    );
    let env = [("JOB_COMPLETION_INDEX", "1")];
    refused(&sweep(&dir("k8s"), SEED, &[], &env), &["--shards"]);
    let k8s = dir("k8s");
    succeeded(
        &sweep(&k8s, SEED, &["--shards", "4"], &env),
        "the Kubernetes shard",
    );
    assert_eq!(
        std::fs::read(k8s.join("sweep.csv")).unwrap(),
        std::fs::read(shards[1].join("sweep.csv")).unwrap()
    );
}

#[test]
fn a_bad_sweep_shard_is_an_error_naming_the_flag() {
    let tmp = tempfile::tempdir().unwrap();
    for bad in ["4/4", "0/0", "3", "1/2/3", "a/4", "-1/4"] {
        let output = sweep(&tmp.path().join("x"), SEED, &["--shard", bad], &[]);
        refused(&output, &["--shard", bad]);
    }
    assert!(!tmp.path().join("x").exists());
}
