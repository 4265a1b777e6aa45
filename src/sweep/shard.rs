//! Sharded sweeps (`surfnav sweep --shard K/M`) and their merge (`surfnav sweep merge`).
//!
//! Shard K of M of a sweep of N starts runs the contiguous block of starts
//! `⌊K·N/M⌋ … ⌊(K+1)·N/M⌋ − 1` ([`Shard::range`]): the blocks of the M shards tile 0 … N−1 in order, so
//! merging is concatenating, and since start k depends on (S, k) alone ([`start_rng`]) each row is the
//! row the unsharded sweep writes. A shard writes its rows as `sweep.csv` (the unsharded sweep's header
//! and rows, for its starts only) and then, last, `shard.json` ([`ShardManifest`]): a shard killed before
//! the end leaves no manifest, and [`merge`] refuses it as incomplete.
//!
//! `sweep.csv` is enough to rebuild every [`StartResult`] ([`results_from_csv`]): its numbers are Rust's
//! shortest round-trip form, and everything [`SweepStats`] and the figures read is in it. (The start's
//! own wall time is not; the merge leaves it 0, and nothing written reads it.) The merge checks this
//! too: it writes each shard's rows again and refuses a shard whose `sweep.csv` does not come out byte
//! for byte.

use super::*;
use crate::robot::model::NQ;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// The manifest's file name.
pub const MANIFEST: &str = "shard.json";

/// The rows' file name (the unsharded sweep's name).
pub const ROWS: &str = "sweep.csv";

/// The format of [`ShardManifest`]; a merge refuses any other.
pub const MANIFEST_FORMAT: u32 = 1;

/// Shard `index` of `count` (written `K/M`, 0 ≤ K < M).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Shard {
    /// K, 0-based.
    pub index: u64,
    /// M ≥ 1.
    pub count: u64,
}

/// A shard that is not `K/M` with 0 ≤ K < M.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ShardError {
    /// Not two non-negative integers separated by `/`.
    #[error("expected K/M, two non-negative integers such as 3/8, got `{0}`")]
    Syntax(String),
    /// M = 0.
    #[error("the number of shards M must be at least 1, got `{0}`")]
    NoShards(String),
    /// K ≥ M.
    #[error("the shard K must be below the number of shards M (K = 0 … M−1), got `{0}`")]
    OutOfRange(String),
}

impl Shard {
    /// Shard `index` of `count`, checked.
    pub fn new(index: u64, count: u64) -> Result<Shard, ShardError> {
        let text = || format!("{index}/{count}");
        if count == 0 {
            Err(ShardError::NoShards(text()))
        } else if index >= count {
            Err(ShardError::OutOfRange(text()))
        } else {
            Ok(Shard { index, count })
        }
    }

    /// The starts of this shard of a sweep of `n`: `⌊K·n/M⌋ … ⌊(K+1)·n/M⌋` (half open). Consecutive
    /// shards' ranges meet, the first starts at 0 and the last ends at n; a shard may be empty when M > n.
    pub fn range(&self, n: u64) -> Range<u64> {
        let at = |k: u64| (u128::from(k) * u128::from(n) / u128::from(self.count)) as u64;
        at(self.index)..at(self.index + 1)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = ShardError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let error = || ShardError::Syntax(s.to_owned());
        let (k, m) = s.split_once('/').ok_or_else(error)?;
        let number = |t: &str| {
            if !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit()) {
                t.parse::<u64>().map_err(|_| error())
            } else {
                Err(error())
            }
        };
        let (k, m) = (number(k)?, number(m)?);
        Shard::new(k, m).map_err(|e| match e {
            ShardError::NoShards(_) => ShardError::NoShards(s.to_owned()),
            ShardError::OutOfRange(_) => ShardError::OutOfRange(s.to_owned()),
            other => other,
        })
    }
}

/// 64-bit FNV-1a of `bytes` ([`crate::robot::fnv1a64`], the robot files' hash), as 16 hexadecimal digits:
/// a stable fingerprint (not a cryptographic hash) to tell apart scenario texts and builds.
pub fn fingerprint(bytes: &[u8]) -> String {
    format!("{:016x}", crate::robot::fnv1a64(bytes))
}

/// What a shard ran, and that it finished (`shard.json`, written after its rows).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardManifest {
    /// [`MANIFEST_FORMAT`].
    pub format: u32,
    /// The program's version (`CARGO_PKG_VERSION`).
    pub version: String,
    /// The build: [`fingerprint`] of the running executable's bytes (`unknown` if it cannot be read),
    /// which tells apart two builds of one version whatever git says.
    pub build: String,
    /// The scenario's name.
    pub scenario: String,
    /// The scenario file as given on the command line (`None`: the embedded paper scenario).
    pub scenario_file: Option<String>,
    /// The folder relative robot files of the scenario are read from (the file's own, absolute).
    pub scenario_dir: Option<String>,
    /// [`fingerprint`] of the scenario's text.
    pub scenario_hash: String,
    /// The scenario's text, for the merge to rebuild what the figures draw.
    pub scenario_text: String,
    /// The sweep's seed S.
    pub seed: u64,
    /// The sweep's number of starts N (all shards').
    pub n: u64,
    /// `--random-targets`.
    pub random_targets: bool,
    /// `--in-target-cell`.
    pub in_target_cell: bool,
    /// The threads of this shard's pool.
    pub threads: Option<usize>,
    /// K/M.
    pub shard: Shard,
    /// The starts held (in `sweep.csv`, in order): `first … end − 1`.
    pub first: u64,
    /// See [`first`](Self::first).
    pub end: u64,
    /// Wall time of this shard's starts, s.
    pub wall_time_s: f64,
}

impl ShardManifest {
    /// The manifest of `report`, shard `shard` of a sweep of `text` (the scenario's text).
    pub fn of(
        report: &SweepReport,
        shard: Shard,
        text: &str,
        scenario_dir: Option<String>,
    ) -> ShardManifest {
        let range = shard.range(report.options.n);
        ShardManifest {
            format: MANIFEST_FORMAT,
            version: env!("CARGO_PKG_VERSION").to_owned(),
            build: build_identity(),
            scenario: report.scenario.clone(),
            scenario_file: report.scenario_file.clone(),
            scenario_dir,
            scenario_hash: fingerprint(text.as_bytes()),
            scenario_text: text.to_owned(),
            seed: report.options.seed,
            n: report.options.n,
            random_targets: report.options.random_targets,
            in_target_cell: report.options.in_target_cell,
            threads: report.options.threads,
            shard,
            first: range.start,
            end: range.end,
            wall_time_s: report.wall_time_s,
        }
    }
}

/// [`fingerprint`] of the running executable, `unknown` if it cannot be read.
pub fn build_identity() -> String {
    std::env::current_exe()
        .and_then(std::fs::read)
        .map_or_else(|_| String::from("unknown"), |bytes| fingerprint(&bytes))
}

/// Runs shard `shard` of the sweep (module documentation): the same rows, for its starts, as [`sweep`]
/// gives.
pub fn sweep_shard(
    scenario: &Scenario,
    options: &SweepOptions,
    shard: Shard,
    progress: &(dyn Fn(&StartResult) + Sync),
) -> Result<SweepReport, SweepError> {
    if options.n == 0 {
        return Err(SweepError::NoStarts);
    }
    sweep_range(scenario, options, shard.range(options.n), progress)
}

/// Why a merge refused its shards: one line, naming the shard's folder.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// No folder given.
    #[error("no shard folders given")]
    NoShards,
    /// A folder without `shard.json`.
    #[error("{0}: no {MANIFEST}: the shard is incomplete (killed or still running) or not a shard")]
    NoManifest(PathBuf),
    /// A file that cannot be read.
    #[error("{path}: {error}")]
    Read {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        error: std::io::Error,
    },
    /// A file that is not what a shard writes.
    #[error("{path}: {message}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A shard of another sweep than the first's.
    #[error(
        "{dir}: a shard of another sweep than {first}: {what} differs ({theirs} there, {ours} here)"
    )]
    Mismatch {
        /// The shard.
        dir: PathBuf,
        /// The first shard.
        first: PathBuf,
        /// What differs.
        what: &'static str,
        /// The first shard's.
        theirs: String,
        /// This one's.
        ours: String,
    },
    /// Two folders of the same shard.
    #[error("{dir}: shard {shard} given twice (also {other})")]
    Doubled {
        /// The second.
        dir: PathBuf,
        /// The first.
        other: PathBuf,
        /// The shard.
        shard: Shard,
    },
    /// A shard of the M not given.
    #[error("shard {shard} is missing (no folder given holds it; given: {given})")]
    Missing {
        /// The shard.
        shard: Shard,
        /// The folders given.
        given: String,
    },
    /// The scenario in the manifests cannot be rebuilt.
    #[error("{dir}: the scenario of the shard: {message}")]
    Scenario {
        /// The shard.
        dir: PathBuf,
        /// What went wrong.
        message: String,
    },
}

/// A shard read back: its manifest and its rows.
#[derive(Debug, Clone)]
pub struct ShardResult {
    /// Its folder.
    pub dir: PathBuf,
    /// Its manifest.
    pub manifest: ShardManifest,
    /// Its rows, in start order.
    pub results: Vec<StartResult>,
}

/// Reads the manifest of the shard in `dir` (refused if absent: the shard did not finish).
pub fn read_manifest(dir: &Path) -> Result<ShardManifest, MergeError> {
    let path = dir.join(MANIFEST);
    let bytes = match std::fs::read(&path) {
        Ok(bytes) => bytes,
        Err(error) if error.kind() == std::io::ErrorKind::NotFound => {
            return Err(MergeError::NoManifest(dir.to_path_buf()));
        }
        Err(error) => return Err(MergeError::Read { path, error }),
    };
    let manifest: ShardManifest =
        serde_json::from_slice(&bytes).map_err(|e| MergeError::Invalid {
            path: path.clone(),
            message: e.to_string(),
        })?;
    if manifest.format != MANIFEST_FORMAT {
        return Err(MergeError::Invalid {
            path,
            message: format!(
                "manifest format {} (this program reads {MANIFEST_FORMAT})",
                manifest.format
            ),
        });
    }
    Ok(manifest)
}

/// Reads the shard in `dir`: its manifest, then its rows, which must be the starts the manifest holds
/// and write back byte for byte.
pub fn read_shard(dir: &Path) -> Result<ShardResult, MergeError> {
    let manifest = read_manifest(dir)?;
    let path = dir.join(ROWS);
    let text = std::fs::read_to_string(&path).map_err(|error| MergeError::Read {
        path: path.clone(),
        error,
    })?;
    let invalid = |message: String| MergeError::Invalid {
        path: path.clone(),
        message,
    };
    let expected = manifest.shard.range(manifest.n);
    if (manifest.first, manifest.end) != (expected.start, expected.end) {
        return Err(MergeError::Invalid {
            path: dir.join(MANIFEST),
            message: format!(
                "shard {} of {} starts holds {} … {}, not {} … {}",
                manifest.shard,
                manifest.n,
                manifest.first,
                manifest.end,
                expected.start,
                expected.end
            ),
        });
    }
    let results = results_from_csv(&text).map_err(&invalid)?;
    let ids: Vec<StartId> = results.iter().map(|r| r.id).collect();
    let want: Vec<StartId> = expected
        .map(|index| StartId {
            seed: manifest.seed,
            index,
        })
        .collect();
    if ids != want {
        return Err(invalid(format!(
            "the rows are not starts {}:{} … {}:{} in order",
            manifest.seed,
            manifest.first,
            manifest.seed,
            manifest.end.saturating_sub(1)
        )));
    }
    let again = rows_csv(&results)?;
    if again != text {
        return Err(invalid(String::from(
            "the rows do not read back to the same bytes (written by another version?)",
        )));
    }
    Ok(ShardResult {
        dir: dir.to_path_buf(),
        manifest,
        results,
    })
}

/// `results` as `sweep.csv` ([`SweepReport::csv`]).
fn rows_csv(results: &[StartResult]) -> Result<String, MergeError> {
    table::csv_of(results).map_err(|message| MergeError::Invalid {
        path: PathBuf::from(ROWS),
        message,
    })
}

/// The starts of `sweep.csv` ([`SweepReport::csv`]) rebuilt, in its order.
pub fn results_from_csv(text: &str) -> Result<Vec<StartResult>, String> {
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers().map_err(|e| e.to_string())?;
    if header.iter().ne(CSV_HEADER.iter().copied()) {
        return Err(String::from("not the columns of sweep.csv"));
    }
    let mut results = Vec::new();
    for (line, record) in reader.records().enumerate() {
        let record = record.map_err(|e| e.to_string())?;
        let row = line + 1;
        results.push(result_of_row(&record).map_err(|e| format!("row {row}: {e}"))?);
    }
    Ok(results)
}

/// One row of `sweep.csv` as the [`StartResult`] that wrote it.
fn result_of_row(r: &csv::StringRecord) -> Result<StartResult, String> {
    let mut at = 0usize;
    let mut next = || -> Result<&str, String> {
        let field = r
            .get(at)
            .ok_or_else(|| format!("column {} missing", CSV_HEADER.get(at).unwrap_or(&"?")))?;
        at += 1;
        Ok(field)
    };
    fn int<T: FromStr>(t: &str) -> Result<T, String> {
        t.parse().map_err(|_| format!("`{t}` is not an integer"))
    }
    fn num(t: &str) -> Result<f64, String> {
        if t.is_empty() {
            Ok(f64::NAN)
        } else {
            t.parse().map_err(|_| format!("`{t}` is not a number"))
        }
    }
    fn opt(t: &str) -> Result<Option<f64>, String> {
        if t.is_empty() {
            Ok(None)
        } else {
            num(t).map(Some)
        }
    }
    fn cell(t: &str) -> Result<Option<SingularityCell>, String> {
        if t.is_empty() {
            return Ok(None);
        }
        let signs: Vec<bool> = t.chars().map(|c| c == '+').collect();
        if signs.len() != 3 || !t.chars().all(|c| c == '+' || c == '-') {
            return Err(format!("`{t}` is not a singularity cell"));
        }
        Ok(Some(SingularityCell([signs[0], signs[1], signs[2]])))
    }
    let index: u64 = int(next()?)?;
    let seed: u64 = int(next()?)?;
    let id = StartId { seed, index };
    let start = next()?;
    if start != id.to_string() {
        return Err(format!("start `{start}` is not {id}"));
    }
    let mut x = StartResult::blank(id, Outcome::Error);
    x.start_draws = int(next()?)?;
    x.target_draws = int(next()?)?;
    for v in x.q0.iter_mut().take(NQ) {
        *v = num(next()?)?;
    }
    for v in x
        .start_position
        .iter_mut()
        .chain(x.surface_target.iter_mut())
        .chain(x.surface_target_rpy.iter_mut())
    {
        *v = num(next()?)?;
    }
    x.cell = cell(next()?)?;
    x.target_cell = cell(next()?)?;
    let outcome = next()?;
    x.outcome = Outcome::ALL
        .into_iter()
        .find(|o| o.name() == outcome)
        .ok_or_else(|| format!("`{outcome}` is not an outcome"))?;
    let cause = next()?;
    x.cause = if cause.is_empty() {
        None
    } else {
        Some(
            Cause::ALL
                .into_iter()
                .find(|c| c.name() == cause)
                .ok_or_else(|| format!("`{cause}` is not a cause"))?,
        )
    };
    x.t_switch_s = opt(next()?)?;
    x.t_converged_s = opt(next()?)?;
    x.t_tracking_start_s = opt(next()?)?;
    x.sim_time_s = num(next()?)?;
    x.switches = int(next()?)?;
    x.final_position_error_m = num(next()?)?;
    x.final_orientation_error_rad = num(next()?)?;
    x.final_normal_force_n = num(next()?)?;
    x.tracking_max_error_m = num(next()?)?;
    x.min_clearance_m = num(next()?)?;
    x.min_clearance_pair = next()?.to_owned();
    x.end_surface_distance_m = num(next()?)?;
    x.end_joint_speed_rad_s = num(next()?)?;
    let joint = next()?;
    x.end_limit_joint = if joint.is_empty() { 0 } else { int(joint)? };
    x.end_limit_margin_rad = num(next()?)?;
    x.collisions = int(next()?)?;
    x.lyapunov_increases = int(next()?)?;
    x.saturated_periods = int(next()?)?;
    x.end_saturated_share = num(next()?)?;
    x.p1_waits = int(next()?)?;
    let error = next()?;
    x.error = (!error.is_empty()).then(|| error.to_owned());
    if r.len() != CSV_HEADER.len() {
        return Err(format!("{} columns, not {}", r.len(), CSV_HEADER.len()));
    }
    Ok(x)
}

/// The shards of one sweep, checked and in order.
#[derive(Debug, Clone)]
pub struct MergedShards {
    /// Shard 0's manifest (every shard agrees on the sweep).
    pub manifest: ShardManifest,
    /// Every start, in index order.
    pub results: Vec<StartResult>,
    /// The sum of the shards' wall times, s.
    pub wall_time_s: f64,
}

/// Reads the shards in `dirs` and checks they are the M shards of one sweep, each once (module
/// documentation); refuses, naming the folder, a shard without its manifest, one of another sweep
/// (scenario, seed, N, options, M, version or build), a doubled shard and a missing one.
pub fn merge_shards(dirs: &[PathBuf]) -> Result<MergedShards, MergeError> {
    if dirs.is_empty() {
        return Err(MergeError::NoShards);
    }
    // Every manifest first: a shard without one is refused before any rows are read.
    let manifests = dirs
        .iter()
        .map(|dir| read_manifest(dir))
        .collect::<Result<Vec<_>, _>>()?;
    let first = &manifests[0];
    for (dir, m) in dirs.iter().zip(&manifests).skip(1) {
        let differs = |what: &'static str, theirs: String, ours: String| {
            (theirs != ours).then(|| MergeError::Mismatch {
                dir: dir.clone(),
                first: dirs[0].clone(),
                what,
                theirs,
                ours,
            })
        };
        let checks = [
            differs("the scenario", first.scenario.clone(), m.scenario.clone()),
            differs(
                "the scenario's text",
                first.scenario_hash.clone(),
                m.scenario_hash.clone(),
            ),
            differs("the seed", first.seed.to_string(), m.seed.to_string()),
            differs("N", first.n.to_string(), m.n.to_string()),
            differs(
                "--random-targets",
                first.random_targets.to_string(),
                m.random_targets.to_string(),
            ),
            differs(
                "--in-target-cell",
                first.in_target_cell.to_string(),
                m.in_target_cell.to_string(),
            ),
            differs(
                "the number of shards",
                first.shard.count.to_string(),
                m.shard.count.to_string(),
            ),
            differs(
                "the program's version",
                first.version.clone(),
                m.version.clone(),
            ),
            differs("the build", first.build.clone(), m.build.clone()),
        ];
        if let Some(error) = checks.into_iter().flatten().next() {
            return Err(error);
        }
    }
    let mut by_shard: Vec<Option<usize>> = vec![None; first.shard.count as usize];
    for (i, m) in manifests.iter().enumerate() {
        let slot = &mut by_shard[m.shard.index as usize];
        if let Some(j) = *slot {
            return Err(MergeError::Doubled {
                dir: dirs[i].clone(),
                other: dirs[j].clone(),
                shard: m.shard,
            });
        }
        *slot = Some(i);
    }
    if let Some(k) = by_shard.iter().position(Option::is_none) {
        return Err(MergeError::Missing {
            shard: Shard {
                index: k as u64,
                count: first.shard.count,
            },
            given: dirs
                .iter()
                .map(|d| d.display().to_string())
                .collect::<Vec<_>>()
                .join(" "),
        });
    }
    let mut results = Vec::with_capacity(first.n as usize);
    let mut wall_time_s = 0.0;
    for i in by_shard.into_iter().flatten() {
        let shard = read_shard(&dirs[i])?;
        wall_time_s += shard.manifest.wall_time_s;
        results.extend(shard.results);
    }
    let zero = manifests.iter().find(|m| m.shard.index == 0);
    Ok(MergedShards {
        manifest: zero.unwrap_or(first).clone(),
        results,
        wall_time_s,
    })
}

/// The report the unsharded sweep gives, from the merged shards: the scenario rebuilt from shard 0's
/// manifest, its options (the threads of shard 0's pool), every start, and the sum of the shards' wall
/// times.
pub fn merged_report(merged: MergedShards, dirs: &[PathBuf]) -> Result<SweepReport, MergeError> {
    let m = &merged.manifest;
    let dir = dirs.first().cloned().unwrap_or_default();
    let scenario_error = |message: String| MergeError::Scenario {
        dir: dir.clone(),
        message,
    };
    if fingerprint(m.scenario_text.as_bytes()) != m.scenario_hash {
        return Err(scenario_error(String::from(
            "the text does not match its hash",
        )));
    }
    let scenario =
        Scenario::from_toml_str(&m.scenario_text, m.scenario_dir.as_deref().map(Path::new))
            .map_err(|e| scenario_error(format!("{e:#}")))?;
    let options = SweepOptions {
        n: m.n,
        seed: m.seed,
        random_targets: m.random_targets,
        in_target_cell: m.in_target_cell,
        threads: m.threads,
    };
    let mut report = report_of(&scenario, &options, merged.results, merged.wall_time_s);
    report.scenario_file.clone_from(&m.scenario_file);
    Ok(report)
}

#[cfg(test)]
mod shard_tests {
    use super::*;

    #[test]
    fn shards_parse_and_refuse() {
        assert_eq!("3/8".parse(), Ok(Shard { index: 3, count: 8 }));
        assert_eq!("0/1".parse(), Ok(Shard { index: 0, count: 1 }));
        for bad in ["", "3", "3/", "/8", "+1/2", "1/2/3", " 1/2", "a/b", "-1/2"] {
            assert!(
                matches!(bad.parse::<Shard>(), Err(ShardError::Syntax(_))),
                "{bad}"
            );
        }
        assert!(matches!(
            "0/0".parse::<Shard>(),
            Err(ShardError::NoShards(_))
        ));
        assert!(matches!(
            "8/8".parse::<Shard>(),
            Err(ShardError::OutOfRange(_))
        ));
    }

    #[test]
    fn shard_ranges_tile_the_starts_in_order() {
        for n in [1u64, 7, 40, 1000, 1_000_003] {
            for m in [1u64, 2, 3, 4, 7, 64, 1001] {
                let mut next = 0;
                for k in 0..m {
                    let range = Shard { index: k, count: m }.range(n);
                    assert_eq!(range.start, next, "n {n} m {m} k {k}");
                    assert!(range.end >= range.start);
                    assert!(range.end - range.start <= n.div_ceil(m));
                    next = range.end;
                }
                assert_eq!(next, n);
            }
        }
        // No overflow near u64::MAX.
        let range = Shard { index: 1, count: 2 }.range(u64::MAX);
        assert_eq!(range.end, u64::MAX);
    }

    #[test]
    fn fingerprint_is_fnv1a() {
        assert_eq!(fingerprint(b""), "cbf29ce484222325");
        assert_eq!(fingerprint(b"a"), "af63dc4c8601ec8c");
    }

    #[test]
    fn rows_read_back_to_the_same_results_and_bytes() {
        let mut a = StartResult::blank(StartId { seed: 5, index: 2 }, Outcome::NotConverged);
        a.start_draws = 3;
        a.q0 = [0.1, -0.0, 1e-300, 2.5, -3.75, f64::NAN];
        a.start_position = [1.0 / 3.0, 0.2, -0.3];
        a.cell = Some(SingularityCell([true, false, true]));
        a.target_cell = Some(SingularityCell([false, false, false]));
        a.t_switch_s = Some(1.25);
        a.sim_time_s = 12.0;
        a.min_clearance_m = 0.0123;
        a.min_clearance_pair = String::from("link 3, \"obstacle\" 1");
        a.end_joint_speed_rad_s = 1e-4;
        a.end_limit_joint = 4;
        a.end_limit_margin_rad = 0.05;
        a.cause = Cause::of(&a);
        let mut b = StartResult::blank(StartId { seed: 5, index: 3 }, Outcome::TargetRefused);
        b.error = Some(String::from("no p_d2, with\na newline"));
        b.cause = Cause::of(&b);
        let text = table::csv_of(&[a.clone(), b.clone()]).unwrap();
        let back = results_from_csv(&text).unwrap();
        assert_eq!(back.len(), 2);
        assert_eq!(table::csv_of(&back).unwrap(), text);
        // NaN ≠ NaN: compare what the rows print instead, and the fields that are not NaN.
        assert_eq!(back[0].q0[..5], a.q0[..5]);
        assert!(back[0].q0[1].is_sign_negative());
        assert!(back[0].q0[5].is_nan());
        assert_eq!(back[0].cell, a.cell);
        assert_eq!(back[0].cause, a.cause);
        assert_eq!(back[0].min_clearance_pair, a.min_clearance_pair);
        assert_eq!(back[1].error, b.error);
        assert_eq!(back[1].outcome, Outcome::TargetRefused);
    }
}
