//! The sweep's figures: [`SweepReport`] and the [`SweepStats`] over its starts.

use super::*;
use crate::simulation::log::WorldGeometry;
use serde::Serialize;
use std::collections::BTreeMap;

/// Every start's result and what the sweep ran.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepReport {
    /// The scenario's name.
    pub scenario: String,
    /// The scenario file as given on the command line (`None`: the embedded paper scenario), for the
    /// commands that rerun a start.
    pub scenario_file: Option<String>,
    /// The options, with the number of threads the pool had.
    pub options: SweepOptions,
    /// The tracking tolerance ε, m, if the scenario tracks.
    pub tolerance: Option<f64>,
    /// The scene in the world frame (the figure of the starts draws the surface, obstacles and bad regions).
    pub world: WorldGeometry,
    /// The scenario's p_d2, m (world frame); `None` with random targets.
    pub surface_target: Option<[f64; 3]>,
    /// One result per start, in index order.
    pub results: Vec<StartResult>,
    /// Wall time of the whole sweep, s.
    pub wall_time_s: f64,
}

/// A count out of the sweep's runnable starts (those not refused: [`Outcome::ran`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Rate {
    /// How many starts.
    pub count: usize,
    /// count / the runnable starts (NaN, `null` in JSON, when none ran).
    pub fraction: f64,
}

/// Nearest-rank percentiles of a sample (the smallest value with at least p·n values at or below it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Percentiles {
    /// Sample size.
    pub count: usize,
    /// Median.
    pub p50: f64,
    /// 90th percentile.
    pub p90: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Largest value.
    pub max: f64,
}

impl Percentiles {
    /// The percentiles of `values` (finite values only); `None` when there are none.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Option<Percentiles> {
        let mut v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let rank = |p: f64| v[((p * n as f64).ceil() as usize).clamp(1, n) - 1];
        Some(Percentiles {
            count: n,
            p50: rank(0.5),
            p90: rank(0.9),
            p99: rank(0.99),
            max: v[n - 1],
        })
    }
}

/// The smallest clearance of the sweep and where it was.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SmallestClearance {
    /// Clearance, m.
    pub clearance_m: f64,
    /// The start (`S:K`).
    pub start: String,
    /// The pair.
    pub pair: String,
}

/// How many starts had one [`Cause`], and the first of them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CauseCount {
    /// How many starts.
    pub count: usize,
    /// The one of lowest index (`S:K`), to rerun with `surfnav run --start-from-sweep`.
    pub example: String,
}

/// The starts whose q(0) is in one singularity cell.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CellCount {
    /// The cell (`+-+`: shoulder, elbow, wrist signs).
    pub cell: String,
    /// Starts with q(0) in it.
    pub starts: usize,
    /// Of those, refused before they moved ([`Outcome::Refused`]) or without a p_d2
    /// ([`Outcome::TargetRefused`]).
    pub refused: usize,
    /// Of those, the runnable ones.
    pub runnable: usize,
    /// Of the runnable, those that completed the task.
    pub completed: usize,
    /// completed / runnable (NaN, `null` in JSON, when none ran).
    pub completed_fraction: f64,
}

/// The sweep's figures (`summary.json`). The rates count the runnable starts only: a start not run
/// ([`Outcome::ran`]) is reported apart, not as a failure of the controller.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepStats {
    /// The scenario's name.
    pub scenario: String,
    /// The scenario file given to the sweep (`null`: the embedded paper scenario).
    pub scenario_file: Option<String>,
    /// What ran.
    pub options: SweepOptions,
    /// Starts that ran: N minus those not run.
    pub runnable: usize,
    /// Starts not run (refused, start-refused, target-refused; by outcome in `outcomes`).
    pub not_run: usize,
    /// Starts that reached the belt (a switch Φ → B).
    pub reached_surface: Rate,
    /// Starts whose mode B converged to p_d2.
    pub converged: Rate,
    /// Starts that completed the task (tracking included): completed of runnable.
    pub completed: Rate,
    /// Starts whose q(0) is in the singularity cell of the branch at p_d2 ([`SingularityCell`]): the only
    /// ones that can converge.
    pub in_target_cell: Rate,
    /// Of those, the fraction that completed the task (count: how many).
    pub completed_in_target_cell: Rate,
    /// Completed starts whose tracking error outside the bad regions stayed within ε (if the scenario
    /// tracks).
    pub tracked_within_tolerance: Option<Rate>,
    /// How many starts ended each way.
    pub outcomes: BTreeMap<Outcome, usize>,
    /// Why the starts that did not complete did not ([`Cause::of`]), with the first start of each.
    pub causes: BTreeMap<Cause, CauseCount>,
    /// The singularity cell of the scenario's p_d2 (`null` with random targets).
    pub surface_target_cell: Option<String>,
    /// The starts per singularity cell of q(0), all eight cells from `+++` to `---`.
    pub cells: Vec<CellCount>,
    /// Time to reach the belt (the first switch), s, over the starts that did.
    pub time_to_surface_s: Option<Percentiles>,
    /// Time to converge (mode B converged), s, over the starts that did.
    pub time_to_converge_s: Option<Percentiles>,
    /// The smallest clearance of any start.
    pub min_clearance: Option<SmallestClearance>,
    /// Physics steps with a negative clearance, over all starts (the claim: 0).
    pub collisions: u64,
    /// The starts that had any (`S:K`).
    pub collided: Vec<String>,
    /// Periods of modes Φ and B where V rose beyond the simulation's tolerance, over all starts.
    pub lyapunov_increases: u64,
    /// Control periods with saturated torque ([`saturated`]), over all starts.
    pub torque_saturation_periods: u64,
    /// The starts that had any.
    pub saturated_starts: usize,
    /// The runnable starts that did not complete (`S:K`), in index order.
    pub failures: Vec<String>,
    /// Failures that ended at rest (every |q̇ᵢ| below [`AT_REST`]): held at an equilibrium short of the
    /// task, rather than still on their way when the phase limit stopped them.
    pub failures_at_rest: usize,
    /// Accepted q(0) per draw: the fraction of the joint box the start checks leave.
    pub start_acceptance: f64,
    /// Simulated time over all starts, s.
    pub sim_time_s: f64,
    /// Wall time of the sweep, s.
    pub wall_time_s: f64,
}

/// The columns of `sweep.csv`, in order.
pub const CSV_HEADER: [&str; 45] = [
    "k",
    "seed",
    "start",
    "start_draws",
    "target_draws",
    "q0_1_rad",
    "q0_2_rad",
    "q0_3_rad",
    "q0_4_rad",
    "q0_5_rad",
    "q0_6_rad",
    "p0_x_m",
    "p0_y_m",
    "p0_z_m",
    "pd2_x_m",
    "pd2_y_m",
    "pd2_z_m",
    "pd2_roll_rad",
    "pd2_pitch_rad",
    "pd2_yaw_rad",
    "cell",
    "target_cell",
    "outcome",
    "cause",
    "t_switch_s",
    "t_converged_s",
    "t_tracking_start_s",
    "sim_time_s",
    "switches",
    "final_position_error_m",
    "final_orientation_error_rad",
    "final_normal_force_n",
    "tracking_max_error_m",
    "min_clearance_m",
    "min_clearance_pair",
    "end_surface_distance_m",
    "end_joint_speed_rad_s",
    "end_limit_joint",
    "end_limit_margin_rad",
    "collisions",
    "lyapunov_increases",
    "saturated_periods",
    "end_saturated_share",
    "p1_waits",
    "error",
];

/// The eight singularity cells, `+++` first and `---` last.
pub fn all_cells() -> [SingularityCell; 8] {
    std::array::from_fn(|i| SingularityCell([i & 4 == 0, i & 2 == 0, i & 1 == 0]))
}

/// The `--random-targets` and `--in-target-cell` flags of a sweep's options, each with a leading space,
/// as a command that reruns one of its starts needs them.
pub fn rerun_flags(options: &SweepOptions) -> &'static str {
    match (options.random_targets, options.in_target_cell) {
        (false, false) => "",
        (true, false) => " --random-targets",
        (false, true) => " --in-target-cell",
        (true, true) => " --random-targets --in-target-cell",
    }
}

/// `value` with `decimals` decimals, or `–` when it is not finite (a value a start did not get).
pub fn fixed(value: f64, decimals: usize) -> String {
    if value.is_finite() {
        // + 0.0 turns −0.0 (the sum of no values) into 0.0.
        format!("{:.decimals$}", value + 0.0)
    } else {
        String::from("–")
    }
}

/// A fraction as a percentage with one decimal, or `–` when it is not finite (a rate of no starts).
pub fn percent(fraction: f64) -> String {
    if fraction.is_finite() {
        format!("{:.1} %", 100.0 * fraction)
    } else {
        String::from("–")
    }
}

impl SweepReport {
    /// The starts that ran and did not complete, in index order.
    pub fn failures(&self) -> impl Iterator<Item = &StartResult> {
        self.results.iter().filter(|r| r.failed())
    }

    /// The sweep's figures.
    pub fn stats(&self) -> SweepStats {
        let all = &self.results;
        let ran = Ran(all.iter().filter(|x| x.outcome.ran()).collect());
        let (outcomes, causes) = outcome_counts(all);
        let r = &ran.0;
        SweepStats {
            scenario: self.scenario.clone(),
            scenario_file: self.scenario_file.clone(),
            options: self.options,
            runnable: r.len(),
            not_run: all.len() - r.len(),
            reached_surface: ran.rate(|x| x.t_switch_s.is_some()),
            converged: ran.rate(|x| x.t_converged_s.is_some()),
            completed: ran.rate(|x| x.outcome == Outcome::Completed),
            in_target_cell: ran.rate(in_target_cell),
            completed_in_target_cell: ran.completed_in_target_cell(),
            tracked_within_tolerance: self.tolerance.map(|eps| {
                ran.rate(|x| x.outcome == Outcome::Completed && x.tracking_max_error_m <= eps)
            }),
            outcomes,
            causes,
            surface_target_cell: if self.options.random_targets {
                None
            } else {
                all.iter()
                    .find_map(|x| x.target_cell)
                    .map(|c| c.to_string())
            },
            cells: cell_counts(all),
            time_to_surface_s: Percentiles::of(r.iter().filter_map(|x| x.t_switch_s)),
            time_to_converge_s: Percentiles::of(r.iter().filter_map(|x| x.t_converged_s)),
            min_clearance: smallest_clearance(r),
            collisions: r.iter().map(|x| x.collisions).sum(),
            collided: r
                .iter()
                .filter(|x| x.collisions > 0)
                .map(|x| x.id.to_string())
                .collect(),
            lyapunov_increases: r.iter().map(|x| x.lyapunov_increases).sum(),
            torque_saturation_periods: r.iter().map(|x| x.saturated_periods).sum(),
            saturated_starts: ran.count(|x| x.saturated_periods > 0),
            failures: self.failures().map(|x| x.id.to_string()).collect(),
            failures_at_rest: self
                .failures()
                .filter(|x| x.end_joint_speed_rad_s < AT_REST)
                .count(),
            start_acceptance: start_acceptance(all),
            // + 0.0: the sum of no values is −0.0.
            sim_time_s: r.iter().map(|x| x.sim_time_s).sum::<f64>() + 0.0,
            wall_time_s: self.wall_time_s,
        }
    }
}

/// `count / of`, NaN when `of` is 0.
fn ratio(count: usize, of: usize) -> f64 {
    count as f64 / of as f64
}

/// The runnable starts of a sweep ([`Outcome::ran`]), which the rates are of.
struct Ran<'a>(Vec<&'a StartResult>);

impl Ran<'_> {
    /// How many runnable starts `f` holds for.
    fn count(&self, f: impl Fn(&StartResult) -> bool) -> usize {
        self.0.iter().filter(|x| f(x)).count()
    }

    /// The runnable starts `f` holds for, as a rate of the runnable starts.
    fn rate(&self, f: impl Fn(&StartResult) -> bool) -> Rate {
        let count = self.count(f);
        Rate {
            count,
            fraction: ratio(count, self.0.len()),
        }
    }

    /// The runnable starts in p_d2's singularity cell that completed, as a rate of those in the cell.
    fn completed_in_target_cell(&self) -> Rate {
        let count = self.count(|x| in_target_cell(x) && x.outcome == Outcome::Completed);
        Rate {
            count,
            fraction: ratio(count, self.count(in_target_cell)),
        }
    }
}

/// Whether the start's q(0) is in the singularity cell of the branch at its p_d2.
fn in_target_cell(x: &StartResult) -> bool {
    x.cell.is_some() && x.cell == x.target_cell
}

/// How many starts ended each way, and how many had each cause with the first of them.
fn outcome_counts(all: &[StartResult]) -> (BTreeMap<Outcome, usize>, BTreeMap<Cause, CauseCount>) {
    let mut outcomes = BTreeMap::new();
    let mut causes: BTreeMap<Cause, CauseCount> = BTreeMap::new();
    for x in all {
        *outcomes.entry(x.outcome).or_insert(0) += 1;
        if let Some(cause) = x.cause {
            causes
                .entry(cause)
                .or_insert_with(|| CauseCount {
                    count: 0,
                    example: x.id.to_string(),
                })
                .count += 1;
        }
    }
    (outcomes, causes)
}

/// The starts per singularity cell of q(0), all eight cells from `+++` to `---`.
fn cell_counts(all: &[StartResult]) -> Vec<CellCount> {
    all_cells()
        .into_iter()
        .map(|cell| {
            let of_cell = || all.iter().filter(move |x| x.cell == Some(cell));
            let runnable = of_cell().filter(|x| x.outcome.ran()).count();
            let completed = of_cell()
                .filter(|x| x.outcome == Outcome::Completed)
                .count();
            CellCount {
                cell: cell.to_string(),
                starts: of_cell().count(),
                refused: of_cell().filter(|x| !x.outcome.ran()).count(),
                runnable,
                completed,
                completed_fraction: ratio(completed, runnable),
            }
        })
        .collect()
}

/// The smallest clearance of the runnable starts `r`, and where it was.
fn smallest_clearance(r: &[&StartResult]) -> Option<SmallestClearance> {
    r.iter()
        .filter(|x| !x.min_clearance_m.is_nan())
        .min_by(|a, b| a.min_clearance_m.total_cmp(&b.min_clearance_m))
        .map(|x| SmallestClearance {
            clearance_m: x.min_clearance_m,
            start: x.id.to_string(),
            pair: x.min_clearance_pair.clone(),
        })
}

/// Accepted q(0) per draw of q(0), over all starts.
fn start_acceptance(all: &[StartResult]) -> f64 {
    // Every draw of q(0) counts, the fruitless ones of a start-refused start too.
    let draws: u64 = all.iter().map(|x| u64::from(x.start_draws)).sum();
    let with_start = all
        .iter()
        .filter(|x| x.outcome != Outcome::StartRefused)
        .count();
    ratio(with_start, draws as usize)
}
