//! A Monte-Carlo check of the paper's claims on one scenario (`surfnav sweep`): convergence from almost
//! every initial condition, collision avoidance always.
//!
//! [`sweep`] runs N random starts of a scenario through [`simulation::run`], in parallel on a rayon pool,
//! and gathers one [`StartResult`] per start; [`SweepReport`] turns them into the figures the command
//! prints and writes ([`SweepStats`], `sweep.csv`).
//!
//! # Starts
//! Start k of the sweep with seed S ([`StartId`], written `S:K`) is drawn from random number generators
//! seeded from (S, K) alone ([`start_rng`]): the same start comes out whatever the number of threads or
//! the order the starts run in, so `surfnav run --start-from-sweep S:K` reruns any one of them alone
//! ([`draw_start`]).
//! - q(0) is uniform in the joint limits, redrawn until [`Scenario::with_start`] accepts it: p(0) in W_ext
//!   (outside the surface and beyond the belt's handover) and inside the workspace sphere of β₀, every
//!   factor family of mode Φ positive and every proximity factor on its own too (two negative factors
//!   make a positive product: before that check, starts with two link spheres just inside the surface's
//!   conservative bound were accepted and the flow pushed the forearm 74 mm into the surface), and every
//!   link sphere clear of the obstacles and the surface by the collision monitor. At most
//!   [`MAX_START_DRAWS`] draws. A q(0) that with_start refuses because p_d2 has no usable solution in its
//!   singularity cell ([`ScenarioError::Unreachable`]) is not redrawn but recorded as refused, a start
//!   that cannot finish before it moves ([`refusal`]), unless the sweep draws only in p_d2's cell.
//! - With random targets, p_d2 is then drawn uniformly by area on the surface g (rejection on the area
//!   element of the ellipsoid's parametrisation by the unit sphere), lifted to g′ = g − ε⊥N, at least
//!   [`TARGET_CLEARANCE`] from every bad region; R_d2 puts the tool axis (the end effector's z) along −N,
//!   as the paper's p_d2 does, turned about it by a uniform angle. [`Scenario::with_surface_target`] checks
//!   it (belt, bad regions, inverse kinematics in q(0)'s cell and, with tracking, the path from it) and a
//!   refused one is redrawn, at most [`MAX_TARGET_DRAWS`] times, and at most [`MAX_OUT_OF_CELL`] times out
//!   of reach of q(0)'s cell: then the start is recorded as target-refused. (q(0) is checked then with
//!   [`Scenario::with_start_before_target`], not against the file's p_d2.) The targets' generator is a
//!   separate stream, so start k is the same with and without random targets.
//!
//! # Outcomes
//! A start that does not complete its task is a failure of the claim, not an error of the sweep
//! ([`Outcome`]), and [`Cause::of`] says why from what the run recorded; collisions are counted apart,
//! since the claim is that there are none. A start that cannot run (no acceptable q(0) or p_d2 within the
//! draws allowed, or refused) is neither: it is a row of `sweep.csv` with its own outcome and message, and
//! the rates leave it out (they are of the runnable starts).

use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;

use crate::robot::cell::SingularityCell;
use crate::scenario::Scenario;

mod draw;
mod outcome;
mod report;
mod result;
mod shard;
mod table;
#[cfg(test)]
mod tests;

pub use draw::*;
pub use outcome::*;
pub use report::*;
pub use result::*;
pub use shard::*;

/// What a sweep runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct SweepOptions {
    /// Number of starts N (≥ 1).
    pub n: u64,
    /// The seed S.
    pub seed: u64,
    /// Whether every start has its own random p_d2.
    pub random_targets: bool,
    /// Whether starts are drawn only in the singularity cell of p_d2's branch ([`draw_start`]).
    pub in_target_cell: bool,
    /// Threads of the pool; `None`: one per core.
    pub threads: Option<usize>,
}

/// Runs the sweep (module documentation): starts 0 … N−1 in parallel, `progress` called once per finished
/// start (from the worker threads, in no particular order). The results are in index order. A start that
/// cannot run is a row of its own ([`draw`]), never the end of the sweep.
pub fn sweep(
    scenario: &Scenario,
    options: &SweepOptions,
    progress: &(dyn Fn(&StartResult) + Sync),
) -> Result<SweepReport, SweepError> {
    if options.n == 0 {
        return Err(SweepError::NoStarts);
    }
    sweep_range(scenario, options, 0..options.n, progress)
}

/// Runs starts `range` of the sweep (of N = `options.n` starts), as [`sweep`] runs them all: the results
/// are the same rows, in index order.
pub fn sweep_range(
    scenario: &Scenario,
    options: &SweepOptions,
    range: std::ops::Range<u64>,
    progress: &(dyn Fn(&StartResult) + Sync),
) -> Result<SweepReport, SweepError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads.unwrap_or(0))
        .build()
        .map_err(|error| SweepError::Threads(error.to_string()))?;
    let started = Instant::now();
    let results = pool.install(|| {
        range
            .into_par_iter()
            .map(|index| {
                let id = StartId {
                    seed: options.seed,
                    index,
                };
                let result =
                    match draw(scenario, id, options.random_targets, options.in_target_cell) {
                        Drawn::Run(drawn) => StartResult::of(&drawn),
                        Drawn::Unrun(start) => {
                            StartResult::unrun(scenario, &start, options.random_targets)
                        }
                    };
                progress(&result);
                result
            })
            .collect::<Vec<_>>()
    });
    let options = SweepOptions {
        threads: Some(pool.current_num_threads()),
        ..*options
    };
    Ok(report_of(
        scenario,
        &options,
        results,
        started.elapsed().as_secs_f64(),
    ))
}

/// The report of the sweep of `scenario` with `options` (as they are written) whose starts gave `results`
/// in `wall_time_s`.
pub fn report_of(
    scenario: &Scenario,
    options: &SweepOptions,
    results: Vec<StartResult>,
    wall_time_s: f64,
) -> SweepReport {
    SweepReport {
        scenario: scenario.name.clone(),
        scenario_file: None,
        options: *options,
        tolerance: scenario.tracking.as_ref().map(|t| t.tolerance),
        world: scenario.world.clone(),
        surface_target: (!options.random_targets).then(|| {
            scenario
                .point_to_world(&scenario.surface_target.position)
                .into()
        }),
        results,
        wall_time_s,
    }
}
