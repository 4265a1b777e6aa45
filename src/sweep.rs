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
//!   [`MAX_START_DRAWS`] draws.
//! - With random targets, p_d2 is then drawn uniformly by area on the surface g (rejection on the area
//!   element of the ellipsoid's parametrisation by the unit sphere), lifted to g′ = g − ε⊥N, at least
//!   [`TARGET_CLEARANCE`] from every bad region; R_d2 puts the tool axis (the end effector's z) along −N,
//!   as the paper's p_d2 does, turned about it by a uniform angle. [`Scenario::with_surface_target`] checks
//!   it (belt, bad regions, inverse kinematics and, with tracking, the path from it) and a refused one is
//!   redrawn, at most [`MAX_TARGET_DRAWS`] times. The approach target p_d1 stays the scenario's: it is
//!   inside the surface, and mode Φ only has to reach the belt. The targets' generator is a separate
//!   stream, so start k is the same with and without random targets.
//!
//! # Outcomes
//! A start that does not complete its task is a failure of the claim, not an error of the sweep
//! ([`Outcome`]); collisions are counted apart, since the claim is that there are none.

use std::collections::BTreeMap;
use std::fmt;
use std::str::FromStr;
use std::time::Instant;

use nalgebra::{Matrix3, SVector, Vector3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use rayon::prelude::*;
use serde::Serialize;

use crate::arm::SerialArm;
use crate::ik::Pose;
use crate::model::NQ;
use crate::scenario::{Scenario, rpy_of};
use crate::simulation::{self, Run};

/// Draws of q(0) per start before the sweep gives up on the scenario.
pub const MAX_START_DRAWS: u32 = 10_000;

/// Draws of p_d2 per start (with random targets) before the sweep gives up on the scenario. Each refused
/// draw that gets as far as the inverse kinematics costs some milliseconds, hence fewer than for q(0).
pub const MAX_TARGET_DRAWS: u32 = 1_000;

/// The smallest distance of a random p_d2 from a bad region's ball, m. At 2 cm from a ball of the paper's
/// radius (5 cm) the bad region's factor tanh(‖p − b‖²/ρ² − 1) is 0.74: the target is not pressed against a
/// region the navigation function pushes away from.
pub const TARGET_CLEARANCE: f64 = 0.02;

/// The joint speed (rad/s) below which a run counts as ended at rest ([`SweepStats::failures_at_rest`]):
/// a joint at 10⁻³ rad/s moves less than 0.06° in a second.
pub const AT_REST: f64 = 1e-3;

/// One start of a sweep: the sweep's seed S and the start's index K, written `S:K`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct StartId {
    /// The sweep's seed S.
    pub seed: u64,
    /// The start's index K, 0-based.
    pub index: u64,
}

impl fmt::Display for StartId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.seed, self.index)
    }
}

/// `S:K` that is not two non-negative integers separated by a colon.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("expected SEED:INDEX, two non-negative integers such as 1:17, got `{0}`")]
pub struct StartIdError(pub String);

impl FromStr for StartId {
    type Err = StartIdError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let error = || StartIdError(s.to_owned());
        let (seed, index) = s.split_once(':').ok_or_else(error)?;
        let number = |t: &str| {
            // `u64::from_str` takes a leading `+`; an id is digits only.
            if !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit()) {
                t.parse::<u64>().map_err(|_| error())
            } else {
                Err(error())
            }
        };
        Ok(StartId {
            seed: number(seed)?,
            index: number(index)?,
        })
    }
}

/// The random number generator streams of a start.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stream {
    /// q(0).
    Start,
    /// p_d2 and R_d2 (random targets).
    Target,
}

/// SplitMix64's finaliser (Steele, Lea and Flood, "Fast splittable pseudorandom number generators",
/// 2014): a bijection of u64 that mixes every input bit into every output bit.
fn splitmix64(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    x ^ (x >> 31)
}

/// The generator of `stream` for start `id`: PCG-64 seeded from splitmix64(splitmix64(splitmix64(S) ⊕ K)
/// ⊕ stream). Each step is a bijection of its input, so within one sweep (and one stream) distinct
/// indices always get distinct seeds, and nothing but (S, K, stream) enters.
pub fn start_rng(id: StartId, stream: Stream) -> Pcg64 {
    let stream = match stream {
        Stream::Start => 1,
        Stream::Target => 2,
    };
    let key = splitmix64(splitmix64(splitmix64(id.seed) ^ id.index) ^ stream);
    Pcg64::seed_from_u64(key)
}

/// A start drawn for a sweep: the scenario from it, and how many draws it took.
#[derive(Debug, Clone)]
pub struct DrawnStart {
    /// The start.
    pub id: StartId,
    /// The scenario with q(0) (and, with random targets, p_d2) of this start.
    pub scenario: Scenario,
    /// Draws of q(0) until one was accepted (≥ 1).
    pub start_draws: u32,
    /// Draws of p_d2 until one was accepted (0 without random targets).
    pub target_draws: u32,
}

/// Why a sweep could not run. Each message is one line.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// N = 0.
    #[error("--n: the number of starts must be at least 1, got 0")]
    NoStarts,
    /// The thread pool could not be made.
    #[error("--threads: {0}")]
    Threads(String),
    /// No acceptable q(0) or p_d2 within the draws allowed: the scenario leaves (almost) no room.
    #[error("start {id}: no acceptable {what} in {draws} draws; the last was refused with: {last}")]
    Draw {
        /// The start.
        id: StartId,
        /// "q(0)" or "p_d2".
        what: &'static str,
        /// Draws made.
        draws: u32,
        /// The last refusal.
        last: String,
    },
}

/// Start `id` of the sweep of `scenario` (module documentation), with a random p_d2 if `random_targets`;
/// with `in_target_cell`, only starts (and targets) whose q(0) is in the singularity cell of the branch at
/// p_d2 ([`SingularityCell`]): the part of the free space where the navigation function can converge, and
/// where the paper's "almost every initial condition" is to be checked.
pub fn draw_start(
    scenario: &Scenario,
    id: StartId,
    random_targets: bool,
    in_target_cell: bool,
) -> Result<DrawnStart, SweepError> {
    let same_cell = |s: &Scenario| {
        !in_target_cell
            || SingularityCell::of(&s.arm, &s.q0.q)
                == SingularityCell::of(&s.arm, &s.q_surface_target.q)
    };
    let limits = scenario.arm.limits();
    let mut rng = start_rng(id, Stream::Start);
    let mut last = String::new();
    let mut started = None;
    for draw in 1..=MAX_START_DRAWS {
        let q = SVector::<f64, NQ>::from_fn(|i, _| {
            let u: f64 = rng.random();
            limits.q_min[i] + u * (limits.q_max[i] - limits.q_min[i])
        });
        match scenario.with_start(q) {
            // With random targets the cell is checked against the target drawn below.
            Ok(s) if random_targets || same_cell(&s) => {
                started = Some((s, draw));
                break;
            }
            Ok(_) => last = String::from("q(0) is outside the singularity cell of p_d2's branch"),
            Err(error) => last = error.to_string(),
        }
    }
    let Some((started, start_draws)) = started else {
        return Err(SweepError::Draw {
            id,
            what: "q(0)",
            draws: MAX_START_DRAWS,
            last,
        });
    };
    if !random_targets {
        return Ok(DrawnStart {
            id,
            scenario: started,
            start_draws,
            target_draws: 0,
        });
    }
    let mut rng = start_rng(id, Stream::Target);
    for draw in 1..=MAX_TARGET_DRAWS {
        let target = random_surface_target(&started, &mut rng);
        let clear = started
            .bad_regions
            .iter()
            .all(|b| (target.position - b.centre).norm() - b.radius >= TARGET_CLEARANCE);
        if !clear {
            last = format!("p_d2 closer than {TARGET_CLEARANCE} m to a bad region");
            continue;
        }
        match started.with_surface_target(target) {
            Ok(scenario) if !same_cell(&scenario) => {
                last = String::from("q(0) is outside the singularity cell of p_d2's branch");
            }
            Ok(scenario) => {
                return Ok(DrawnStart {
                    id,
                    scenario,
                    start_draws,
                    target_draws: draw,
                });
            }
            Err(error) => last = error.to_string(),
        }
    }
    Err(SweepError::Draw {
        id,
        what: "p_d2",
        draws: MAX_TARGET_DRAWS,
        last,
    })
}

/// A pose on g′ drawn uniformly by the area of g, with the tool axis along −N (module documentation).
fn random_surface_target(scenario: &Scenario, rng: &mut Pcg64) -> Pose {
    let surface = &scenario.surface;
    let a = surface.semi_axes();
    // x = a∘u with u uniform on the unit sphere has density proportional to 1/(a₁a₂a₃‖u/a‖) per unit
    // area of the ellipsoid; accepting with probability a_min·‖u/a‖ ≤ 1 makes it uniform by area.
    let local = loop {
        let u = loop {
            let v = Vector3::from_fn(|_, _| 2.0 * rng.random::<f64>() - 1.0);
            let n = v.norm();
            if n > 1e-6 && n <= 1.0 {
                break v / n;
            }
        };
        if rng.random::<f64>() < a.min() * u.component_div(&a).norm() {
            break a.component_mul(&u);
        }
    };
    let on_g = surface.centre() + surface.rotation() * local;
    let normal = (surface.rotation() * local.component_div(&a.component_mul(&a))).normalize();
    let position = on_g - scenario.belt.eps_perp() * normal;
    let z = -normal;
    // Any unit vector orthogonal to z, then turned about z by a uniform angle.
    let helper = if z.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let e1 = z.cross(&helper).normalize();
    let e2 = z.cross(&e1);
    let angle = std::f64::consts::TAU * rng.random::<f64>();
    let x = angle.cos() * e1 + angle.sin() * e2;
    let y = z.cross(&x);
    Pose {
        position,
        rotation: Matrix3::from_columns(&[x, y, z]),
    }
}

/// Which of the arm's eight singularity cells a configuration is in: the signs (shoulder, elbow, wrist) of
/// the three factors of det J (docs/navigation.md, "Proximity factors"), s_s = (z₀ × z₁)·(o₄ − o₀),
/// s_e = ((o₂ − o₁) × (o₄ − o₂))·z₁ and s̃_w = (z₃ × z₅)·z₄, `true` for positive.
///
/// The singularity factors of β vanish wherever one of them does, so no run leaves its cell: a start can
/// converge only if it is in the cell of the branch at p_d2 (the left or right arm, elbow up or down, wrist
/// flipped or not). A sweep reports which starts were.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SingularityCell(pub [bool; 3]);

impl SingularityCell {
    /// The cell of `q` (rad) for `arm`, an anthropomorphic arm with a spherical wrist (the PUMA).
    pub fn of(arm: &SerialArm<NQ>, q: &SVector<f64, NQ>) -> SingularityCell {
        let frames = arm.frames(q);
        let o = |i: usize| frames[i - 1].translation.vector;
        let z = |i: usize| {
            if i == 0 {
                Vector3::z()
            } else {
                frames[i - 1].rotation.matrix().column(2).into_owned()
            }
        };
        let shoulder = z(0).cross(&z(1)).dot(&o(4));
        let elbow = (o(2) - o(1)).cross(&(o(4) - o(2))).dot(&z(1));
        let wrist = z(3).cross(&z(5)).dot(&z(4));
        SingularityCell([shoulder > 0.0, elbow > 0.0, wrist > 0.0])
    }
}

impl fmt::Display for SingularityCell {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for positive in self.0 {
            f.write_str(if positive { "+" } else { "-" })?;
        }
        Ok(())
    }
}

/// How a start ended, in the order a run gets through its task.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Outcome {
    /// The simulation stopped with an error (the plant diverged): no figures beyond that point.
    Error,
    /// Some physics step had a negative clearance (whatever the task did).
    Collision,
    /// Mode Φ never reached the belt within its phase limit.
    NoContact,
    /// Mode B started but did not converge within its phase limit.
    NotConverged,
    /// Mode B converged, but the task did not run to its end (tracking not started or not finished).
    Incomplete,
    /// The task ran to its end: tracking over and settled, or (without tracking) mode B converged for its
    /// hold time.
    Completed,
}

impl Outcome {
    /// Every outcome, worst first.
    pub const ALL: [Outcome; 6] = [
        Outcome::Error,
        Outcome::Collision,
        Outcome::NoContact,
        Outcome::NotConverged,
        Outcome::Incomplete,
        Outcome::Completed,
    ];

    /// The name in tables and in `sweep.csv`.
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Error => "error",
            Outcome::Collision => "collision",
            Outcome::NoContact => "no-contact",
            Outcome::NotConverged => "not-converged",
            Outcome::Incomplete => "incomplete",
            Outcome::Completed => "completed",
        }
    }

    /// The outcome of `run` of `scenario`. "Completed" is the test the simulation's loop ends on
    /// ([`crate::controller::Controller::done`]) applied to the run's events and end time.
    pub fn of(scenario: &Scenario, run: &Run) -> Outcome {
        let events = &run.events;
        let completed = match (&scenario.tracking, events.tracking_start) {
            (Some(tr), Some(start)) => {
                run.summary.sim_time_s - start >= tr.trajectory.duration() + tr.settle
            }
            (None, _) => events.surface_done.is_some(),
            (Some(_), None) => false,
        };
        if run.summary.collisions > 0 {
            Outcome::Collision
        } else if completed {
            Outcome::Completed
        } else if events.surface_converged.is_some() {
            Outcome::Incomplete
        } else if events.first_switch.is_some() {
            Outcome::NotConverged
        } else {
            Outcome::NoContact
        }
    }
}

impl fmt::Display for Outcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What one start of a sweep gave.
#[derive(Debug, Clone, PartialEq)]
pub struct StartResult {
    /// The start.
    pub id: StartId,
    /// Draws of q(0) until one was accepted.
    pub start_draws: u32,
    /// Draws of p_d2 until one was accepted (0 without random targets).
    pub target_draws: u32,
    /// q(0), rad.
    pub q0: [f64; NQ],
    /// p(0), m (world frame).
    pub start_position: [f64; 3],
    /// p_d2, m (world frame).
    pub surface_target: [f64; 3],
    /// R_d2 as roll, pitch, yaw, rad (world frame).
    pub surface_target_rpy: [f64; 3],
    /// The singularity cell of q(0).
    pub cell: SingularityCell,
    /// The singularity cell of the branch at p_d2 the scenario chose.
    pub target_cell: SingularityCell,
    /// How it ended.
    pub outcome: Outcome,
    /// The first switch Φ → B, s.
    pub t_switch_s: Option<f64>,
    /// When mode B converged, s: the time to converge.
    pub t_converged_s: Option<f64>,
    /// When tracking started, s.
    pub t_tracking_start_s: Option<f64>,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Switches Φ → B.
    pub switches: u32,
    /// ‖p − p_d2‖ at the end of mode B, m.
    pub final_position_error_m: f64,
    /// Rotation angle to R_d2 at the end of mode B, rad.
    pub final_orientation_error_rad: f64,
    /// Normal force at the end of mode B, N.
    pub final_normal_force_n: f64,
    /// The largest tracking error outside the bad regions' margins, m (NaN without tracking periods).
    pub tracking_max_error_m: f64,
    /// The smallest clearance of any monitored pair over the run, m.
    pub min_clearance_m: f64,
    /// The pair that had it.
    pub min_clearance_pair: String,
    /// Signed distance of the end effector to the surface g at the end of the run, m (negative: pressed
    /// in): how far a start that never reached the belt got.
    pub end_surface_distance_m: f64,
    /// The largest joint speed |q̇ᵢ| at the end of the run, rad/s: about 0 for a run that ended at rest (an
    /// equilibrium, or a joint held at its limit), larger for one that was still on its way.
    pub end_joint_speed_rad_s: f64,
    /// The joint closest to one of its limits at the end of the run (1-based) and its distance to it, rad:
    /// a run held at rest with a margin near 0 is held by that joint's limit factor.
    pub end_limit_joint: usize,
    /// See [`end_limit_joint`](Self::end_limit_joint).
    pub end_limit_margin_rad: f64,
    /// Physics steps with a negative clearance.
    pub collisions: u64,
    /// Control periods of modes Φ and B where V rose beyond the simulation's tolerance.
    pub lyapunov_increases: u64,
    /// The simulation's error, for [`Outcome::Error`].
    pub error: Option<String>,
    /// Wall time of the run, s (not in `sweep.csv`, which is the same on every machine).
    pub wall_time_s: f64,
}

impl StartResult {
    /// Whether the start failed the task (every outcome but [`Outcome::Completed`]).
    pub fn failed(&self) -> bool {
        self.outcome != Outcome::Completed
    }

    /// Runs the drawn start and records what it gave.
    pub fn of(drawn: &DrawnStart) -> StartResult {
        let s = &drawn.scenario;
        let world = |p: &Vector3<f64>| -> [f64; 3] { s.point_to_world(p).into() };
        let mut result = StartResult {
            id: drawn.id,
            start_draws: drawn.start_draws,
            target_draws: drawn.target_draws,
            q0: s.q0.q.into(),
            start_position: world(&s.start.position),
            surface_target: world(&s.surface_target.position),
            surface_target_rpy: rpy_of(&s.rotation_to_world(&s.surface_target.rotation)),
            cell: SingularityCell::of(&s.arm, &s.q0.q),
            target_cell: SingularityCell::of(&s.arm, &s.q_surface_target.q),
            outcome: Outcome::Error,
            t_switch_s: None,
            t_converged_s: None,
            t_tracking_start_s: None,
            sim_time_s: 0.0,
            switches: 0,
            final_position_error_m: f64::NAN,
            final_orientation_error_rad: f64::NAN,
            final_normal_force_n: f64::NAN,
            tracking_max_error_m: f64::NAN,
            min_clearance_m: f64::NAN,
            min_clearance_pair: String::new(),
            end_surface_distance_m: f64::NAN,
            end_joint_speed_rad_s: f64::NAN,
            end_limit_joint: 0,
            end_limit_margin_rad: f64::NAN,
            collisions: 0,
            lyapunov_increases: 0,
            error: None,
            wall_time_s: 0.0,
        };
        let started = Instant::now();
        match simulation::run(s) {
            Ok(run) => {
                let m = &run.summary;
                result.outcome = Outcome::of(s, &run);
                result.t_switch_s = run.events.first_switch;
                result.t_converged_s = run.events.surface_converged;
                result.t_tracking_start_s = run.events.tracking_start;
                result.sim_time_s = m.sim_time_s;
                result.switches = m.approach.switches;
                result.final_position_error_m = m.surface.final_position_error_m;
                result.final_orientation_error_rad = m.surface.final_orientation_error_rad;
                result.final_normal_force_n = m.surface.final_normal_force_n;
                result.tracking_max_error_m = m.tracking.max_error_outside_bad_regions_m;
                result.min_clearance_m = m.min_clearance_m;
                result.min_clearance_pair.clone_from(&m.min_clearance_pair);
                result.collisions = m.collisions;
                result.lyapunov_increases = m.lyapunov_increases;
                if let Some(last) = run.records.last() {
                    let p = s.point_to_base(&Vector3::from(last.position));
                    result.end_surface_distance_m = s.surface.foot_point(&p).signed_distance;
                    result.end_joint_speed_rad_s = last.qd.iter().fold(0.0, |m, v| m.max(v.abs()));
                    let limits = s.arm.limits();
                    let margin =
                        |i: usize| (last.q[i] - limits.q_min[i]).min(limits.q_max[i] - last.q[i]);
                    if let Some(i) = (0..NQ).min_by(|&a, &b| margin(a).total_cmp(&margin(b))) {
                        result.end_limit_joint = i + 1;
                        result.end_limit_margin_rad = margin(i);
                    }
                }
            }
            Err(error) => result.error = Some(error.to_string()),
        }
        result.wall_time_s = started.elapsed().as_secs_f64();
        result
    }
}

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
/// start (from the worker threads, in no particular order). The results are in index order.
pub fn sweep(
    scenario: &Scenario,
    options: &SweepOptions,
    progress: &(dyn Fn(&StartResult) + Sync),
) -> Result<SweepReport, SweepError> {
    if options.n == 0 {
        return Err(SweepError::NoStarts);
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads.unwrap_or(0))
        .build()
        .map_err(|error| SweepError::Threads(error.to_string()))?;
    let started = Instant::now();
    let results = pool.install(|| {
        (0..options.n)
            .into_par_iter()
            .map(|index| {
                let id = StartId {
                    seed: options.seed,
                    index,
                };
                let drawn =
                    draw_start(scenario, id, options.random_targets, options.in_target_cell)?;
                let result = StartResult::of(&drawn);
                progress(&result);
                Ok(result)
            })
            .collect::<Result<Vec<_>, SweepError>>()
    })?;
    Ok(SweepReport {
        scenario: scenario.name.clone(),
        options: SweepOptions {
            threads: Some(pool.current_num_threads()),
            ..*options
        },
        tolerance: scenario.tracking.as_ref().map(|t| t.tolerance),
        results,
        wall_time_s: started.elapsed().as_secs_f64(),
    })
}

/// Every start's result and what the sweep ran.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepReport {
    /// The scenario's name.
    pub scenario: String,
    /// The options, with the number of threads the pool had.
    pub options: SweepOptions,
    /// The tracking tolerance ε, m, if the scenario tracks.
    pub tolerance: Option<f64>,
    /// One result per start, in index order.
    pub results: Vec<StartResult>,
    /// Wall time of the whole sweep, s.
    pub wall_time_s: f64,
}

/// A count out of the sweep's starts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Rate {
    /// How many starts.
    pub count: usize,
    /// count / N.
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

/// The sweep's figures (`summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepStats {
    /// The scenario's name.
    pub scenario: String,
    /// What ran.
    pub options: SweepOptions,
    /// Starts that reached the belt (a switch Φ → B).
    pub reached_surface: Rate,
    /// Starts whose mode B converged to p_d2.
    pub converged: Rate,
    /// Starts that completed the task (tracking included).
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
    /// The starts that did not complete (`S:K`), in index order.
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
pub const CSV_HEADER: [&str; 41] = [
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
    "error",
];

impl SweepReport {
    /// The starts that did not complete, in index order.
    pub fn failures(&self) -> impl Iterator<Item = &StartResult> {
        self.results.iter().filter(|r| r.failed())
    }

    /// The sweep's figures.
    pub fn stats(&self) -> SweepStats {
        let r = &self.results;
        let rate = |count: usize| Rate {
            count,
            fraction: count as f64 / r.len() as f64,
        };
        let count = |f: &dyn Fn(&StartResult) -> bool| r.iter().filter(|x| f(x)).count();
        let mut outcomes = BTreeMap::new();
        for x in r {
            *outcomes.entry(x.outcome).or_insert(0) += 1;
        }
        let min_clearance = r
            .iter()
            .filter(|x| !x.min_clearance_m.is_nan())
            .min_by(|a, b| a.min_clearance_m.total_cmp(&b.min_clearance_m))
            .map(|x| SmallestClearance {
                clearance_m: x.min_clearance_m,
                start: x.id.to_string(),
                pair: x.min_clearance_pair.clone(),
            });
        let draws: u64 = r.iter().map(|x| u64::from(x.start_draws)).sum();
        let in_cell = count(&|x| x.cell == x.target_cell);
        let completed_in_cell =
            count(&|x| x.cell == x.target_cell && x.outcome == Outcome::Completed);
        SweepStats {
            scenario: self.scenario.clone(),
            options: self.options,
            reached_surface: rate(count(&|x| x.t_switch_s.is_some())),
            converged: rate(count(&|x| x.t_converged_s.is_some())),
            completed: rate(count(&|x| x.outcome == Outcome::Completed)),
            in_target_cell: rate(in_cell),
            completed_in_target_cell: Rate {
                count: completed_in_cell,
                fraction: completed_in_cell as f64 / in_cell as f64,
            },
            tracked_within_tolerance: self.tolerance.map(|eps| {
                rate(count(&|x| {
                    x.outcome == Outcome::Completed && x.tracking_max_error_m <= eps
                }))
            }),
            outcomes,
            time_to_surface_s: Percentiles::of(r.iter().filter_map(|x| x.t_switch_s)),
            time_to_converge_s: Percentiles::of(r.iter().filter_map(|x| x.t_converged_s)),
            min_clearance,
            collisions: r.iter().map(|x| x.collisions).sum(),
            collided: r
                .iter()
                .filter(|x| x.collisions > 0)
                .map(|x| x.id.to_string())
                .collect(),
            lyapunov_increases: r.iter().map(|x| x.lyapunov_increases).sum(),
            failures: self.failures().map(|x| x.id.to_string()).collect(),
            failures_at_rest: self
                .failures()
                .filter(|x| x.end_joint_speed_rad_s < AT_REST)
                .count(),
            start_acceptance: r.len() as f64 / draws as f64,
            sim_time_s: r.iter().map(|x| x.sim_time_s).sum(),
            wall_time_s: self.wall_time_s,
        }
    }

    /// `sweep.csv`: [`CSV_HEADER`], then one row per start in index order. Numbers are written in Rust's
    /// shortest form that reads back to the same f64; an absent time is empty. Nothing in it depends on
    /// the machine's speed or the number of threads.
    pub fn csv(&self) -> Result<String, String> {
        let mut writer = csv::Writer::from_writer(Vec::new());
        writer.write_record(CSV_HEADER).map_err(|e| e.to_string())?;
        let opt = |v: Option<f64>| v.map_or_else(String::new, |x| x.to_string());
        for x in &self.results {
            let mut row: Vec<String> = vec![
                x.id.index.to_string(),
                x.id.seed.to_string(),
                x.id.to_string(),
                x.start_draws.to_string(),
                x.target_draws.to_string(),
            ];
            row.extend(x.q0.iter().map(f64::to_string));
            row.extend(x.start_position.iter().map(f64::to_string));
            row.extend(x.surface_target.iter().map(f64::to_string));
            row.extend(x.surface_target_rpy.iter().map(f64::to_string));
            row.extend([
                x.cell.to_string(),
                x.target_cell.to_string(),
                x.outcome.name().to_owned(),
                opt(x.t_switch_s),
                opt(x.t_converged_s),
                opt(x.t_tracking_start_s),
                x.sim_time_s.to_string(),
                x.switches.to_string(),
                x.final_position_error_m.to_string(),
                x.final_orientation_error_rad.to_string(),
                x.final_normal_force_n.to_string(),
                x.tracking_max_error_m.to_string(),
                x.min_clearance_m.to_string(),
                x.min_clearance_pair.clone(),
                x.end_surface_distance_m.to_string(),
                x.end_joint_speed_rad_s.to_string(),
                x.end_limit_joint.to_string(),
                x.end_limit_margin_rad.to_string(),
                x.collisions.to_string(),
                x.lyapunov_increases.to_string(),
                x.error.clone().unwrap_or_default(),
            ]);
            writer.write_record(&row).map_err(|e| e.to_string())?;
        }
        let bytes = writer.into_inner().map_err(|e| e.to_string())?;
        String::from_utf8(bytes).map_err(|e| e.to_string())
    }

    /// The table `surfnav sweep` prints.
    pub fn table(&self) -> String {
        let s = self.stats();
        let n = self.results.len();
        let rate = |r: &Rate| format!("{:.1} % ({} of {n})", 100.0 * r.fraction, r.count);
        let percentiles = |p: &Option<Percentiles>| {
            p.map_or_else(
                || "none".to_owned(),
                |p| {
                    format!(
                        "p50 {:.3} s, p90 {:.3} s, p99 {:.3} s, max {:.3} s",
                        p.p50, p.p90, p.p99, p.max
                    )
                },
            )
        };
        let mut rows: Vec<(&str, String)> = vec![
            ("scenario", self.scenario.clone()),
            (
                "starts",
                format!(
                    "{n}, seed {}{}",
                    self.options.seed,
                    match (self.options.random_targets, self.options.in_target_cell) {
                        (false, false) => "",
                        (true, false) => ", random targets",
                        (false, true) => ", in p_d2's singularity cell",
                        (true, true) => ", random targets, in p_d2's singularity cell",
                    }
                ),
            ),
            ("reached the surface (Φ → B)", rate(&s.reached_surface)),
            ("converged to p_d2 (mode B)", rate(&s.converged)),
            ("completed the task", rate(&s.completed)),
            (
                "in p_d2's singularity cell",
                format!(
                    "{}, of which {:.1} % completed",
                    rate(&s.in_target_cell),
                    100.0 * s.completed_in_target_cell.fraction
                ),
            ),
        ];
        if let (Some(t), Some(eps)) = (&s.tracked_within_tolerance, self.tolerance) {
            rows.push((
                "tracked within ε",
                format!("{} (ε = {} mm)", rate(t), eps * 1e3),
            ));
        }
        let outcomes = Outcome::ALL
            .iter()
            .rev()
            .filter_map(|o| s.outcomes.get(o).map(|c| format!("{o} {c}")))
            .collect::<Vec<_>>()
            .join(", ");
        rows.extend([
            ("outcomes", outcomes),
            (
                "time to reach the surface",
                percentiles(&s.time_to_surface_s),
            ),
            ("time to converge", percentiles(&s.time_to_converge_s)),
            (
                "min clearance",
                s.min_clearance.as_ref().map_or_else(
                    || "none".to_owned(),
                    |c| {
                        format!(
                            "{:.2} mm ({}, start {})",
                            c.clearance_m * 1e3,
                            c.pair,
                            c.start
                        )
                    },
                ),
            ),
            (
                "collisions (physics steps)",
                format!("{} in {} starts", s.collisions, s.collided.len()),
            ),
            ("Lyapunov increases", s.lyapunov_increases.to_string()),
            (
                "start acceptance",
                format!("{:.1} % of the joint box", 100.0 * s.start_acceptance),
            ),
            (
                "time",
                format!(
                    "{:.1} s simulated in {:.1} s wall on {} threads",
                    s.sim_time_s,
                    s.wall_time_s,
                    self.options.threads.unwrap_or(0)
                ),
            ),
        ]);
        let width = rows.iter().map(|r| r.0.chars().count()).max().unwrap_or(0);
        let mut out = String::new();
        for (label, value) in rows {
            let pad = width - label.chars().count();
            out.push_str(&format!("{label}{}  {value}\n", " ".repeat(pad)));
        }
        if !s.failures.is_empty() {
            out.push_str(&format!(
                "failures ({}; rerun one with `surfnav run --start-from-sweep S:K{}`):\n",
                s.failures.len(),
                match (self.options.random_targets, self.options.in_target_cell) {
                    (false, false) => "",
                    (true, false) => " --random-targets",
                    (false, true) => " --in-target-cell",
                    (true, true) => " --random-targets --in-target-cell",
                }
            ));
            out.push_str(&format!(
                "  {} of them ended at rest (|q̇| < {AT_REST} rad/s). Start, outcome, q(0) in p_d2's \
                 singularity cell or not, and at the end: distance to g, largest joint speed, the joint \
                 nearest its limit, ‖p − p_d2‖ (mode B)\n",
                s.failures_at_rest
            ));
            for x in self.failures() {
                let from_target = if x.final_position_error_m.is_finite() {
                    format!("{:8.1} mm", x.final_position_error_m * 1e3)
                } else {
                    String::from("       –")
                };
                out.push_str(&format!(
                    "  {:<10} {:<14} cell {} {:>8.1} mm {:>7.3} rad/s  q{} {:.3} rad from its limit {from_target}\n",
                    x.id.to_string(),
                    x.outcome.name(),
                    if x.cell == x.target_cell { "same " } else { "other" },
                    x.end_surface_distance_m * 1e3,
                    x.end_joint_speed_rad_s,
                    x.end_limit_joint,
                    x.end_limit_margin_rad,
                ));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn start_ids_read_back_and_refuse_garbage() {
        let id = StartId {
            seed: 7,
            index: 123,
        };
        assert_eq!(id.to_string().parse::<StartId>(), Ok(id));
        for bad in [
            "",
            "7",
            "7:",
            ":3",
            "7:3:1",
            "a:1",
            "1:-2",
            "+1:2",
            "1: 2",
            "99999999999999999999:1",
        ] {
            assert!(bad.parse::<StartId>().is_err(), "{bad:?} accepted");
        }
    }

    #[test]
    fn start_streams_depend_on_seed_index_and_stream_only() {
        let draw = |seed, index, stream| {
            let mut rng = start_rng(StartId { seed, index }, stream);
            (0..4).map(|_| rng.random::<u64>()).collect::<Vec<_>>()
        };
        assert_eq!(draw(1, 5, Stream::Start), draw(1, 5, Stream::Start));
        assert_ne!(draw(1, 5, Stream::Start), draw(1, 6, Stream::Start));
        assert_ne!(draw(1, 5, Stream::Start), draw(2, 5, Stream::Start));
        assert_ne!(draw(1, 5, Stream::Start), draw(1, 5, Stream::Target));
        // S and K do not just add up.
        assert_ne!(draw(1, 2, Stream::Start), draw(2, 1, Stream::Start));
    }

    #[test]
    fn nearest_rank_percentiles() {
        let p = Percentiles::of((1..=100).map(f64::from).chain([f64::NAN])).unwrap();
        assert_eq!(
            (p.count, p.p50, p.p90, p.p99, p.max),
            (100, 50.0, 90.0, 99.0, 100.0)
        );
        let one = Percentiles::of([3.5]).unwrap();
        assert_eq!((one.p50, one.p99, one.max), (3.5, 3.5, 3.5));
        assert!(Percentiles::of([f64::INFINITY]).is_none());
    }

    #[test]
    fn random_targets_are_on_g_prime_with_the_tool_along_the_inward_normal() {
        let scenario = Scenario::paper().unwrap();
        // The paper's R_d2 has its z axis along −N at p_d2 (within 0.5°): the convention the random targets
        // follow.
        let p = scenario.surface_target.position;
        let n = scenario.surface.normal_at(&p).unwrap();
        let z = scenario.surface_target.rotation.column(2).into_owned();
        assert!(
            z.dot(&-n) > 0.9999,
            "paper's tool axis · (−N) = {}",
            z.dot(&-n)
        );

        let mut rng = start_rng(StartId { seed: 3, index: 0 }, Stream::Target);
        let eps_perp = scenario.belt.eps_perp();
        for _ in 0..200 {
            let t = random_surface_target(&scenario, &mut rng);
            // On g′: exactly ε⊥ inside g by the exact (Eberly) distance, which the sampler does not use.
            let foot = scenario.surface.foot_point(&t.position);
            let d = foot.signed_distance;
            assert!((d + eps_perp).abs() < 1e-12, "signed distance {d}");
            let r = t.rotation;
            assert!((r.transpose() * r - Matrix3::identity()).amax() < 1e-12);
            assert!((r.determinant() - 1.0).abs() < 1e-12);
            // g′ lies ε⊥ inside g: the tool axis points from the foot point on g through p_d2, inwards.
            let inward = (t.position - foot.point).normalize();
            assert!(r.column(2).dot(&inward) > 1.0 - 1e-9);
        }
    }

    #[test]
    fn singularity_cells_are_the_signs_of_the_navigators_measures() {
        let scenario = Scenario::paper().unwrap();
        let navigator =
            crate::navigation::Navigator::new(&scenario.robot, &scenario.scene).unwrap();
        let limits = scenario.arm.limits();
        let mut rng = start_rng(StartId { seed: 9, index: 9 }, Stream::Start);
        let mut seen = std::collections::BTreeSet::new();
        for _ in 0..400 {
            let q = SVector::<f64, NQ>::from_fn(|i, _| {
                limits.q_min[i] + rng.random::<f64>() * (limits.q_max[i] - limits.q_min[i])
            });
            let cell = SingularityCell::of(&scenario.arm, &q);
            let m = navigator.singularity_measures(&q);
            assert_eq!(cell.0[0], m.shoulder > 0.0, "shoulder at {q}");
            assert_eq!(cell.0[1], m.elbow > 0.0, "elbow at {q}");
            // For the PUMA s̃_w = ±sin q₅, with the sign of sin q₅ (q₅ within ±100°).
            assert_eq!(cell.0[2], q[4].sin() > 0.0, "wrist at {q}");
            seen.insert(cell);
        }
        assert_eq!(seen.len(), 8, "uniform starts should visit every cell");
    }

    #[test]
    fn an_accepted_start_passes_the_scenarios_checks_and_reaches_its_pose() {
        let scenario = Scenario::paper().unwrap();
        let drawn = draw_start(&scenario, StartId { seed: 11, index: 4 }, false, false).unwrap();
        let s = &drawn.scenario;
        let p = s.arm.end_effector(&s.q0.q).translation.vector;
        assert!((p - s.start.position).norm() < 1e-12);
        assert!(s.belt.in_w_ext(s.belt.h_exact(&s.surface, &p)));
        // The same start again, from nothing but its id.
        let again = draw_start(&scenario, drawn.id, false, false).unwrap();
        assert_eq!(again.scenario.q0.q, s.q0.q);
        assert_eq!(again.start_draws, drawn.start_draws);
    }
}
