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
use crate::log::{FaultSet, LogRecord, WorldGeometry};
use crate::model::NQ;
use crate::scenario::{Scenario, ScenarioError, rpy_of};
use crate::simulation::{self, Run};

/// Draws of q(0) per start before the sweep gives up on the scenario.
pub const MAX_START_DRAWS: u32 = 10_000;

/// Draws of p_d2 per start (with random targets) before the sweep gives up on the scenario. Each refused
/// draw that gets as far as the inverse kinematics costs some milliseconds, hence fewer than for q(0).
pub const MAX_TARGET_DRAWS: u32 = 1_000;

/// Random targets out of reach of q(0)'s singularity cell ([`ScenarioError::Unreachable`]) after which a
/// start is recorded as [`Outcome::TargetRefused`]: in a cell that no point of the surface can be reached
/// from, each of [`MAX_TARGET_DRAWS`] draws would cost an inverse-kinematics solve.
pub const MAX_OUT_OF_CELL: u32 = 50;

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

/// A start the sweep records without running it ([`Outcome::StartRefused`], [`Outcome::TargetRefused`] or
/// [`Outcome::Refused`]): one start's bad luck or a refused cell, not the end of the sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct UnrunStart {
    /// The start.
    pub id: StartId,
    /// Why it did not run (one of the three outcomes above).
    pub outcome: Outcome,
    /// Draws of q(0) made.
    pub start_draws: u32,
    /// Draws of p_d2 made (0 without random targets).
    pub target_draws: u32,
    /// The q(0) that was refused ([`Outcome::Refused`]) or accepted before every p_d2 draw failed
    /// ([`Outcome::TargetRefused`]); `None` when no q(0) was acceptable.
    pub q0: Option<SVector<f64, NQ>>,
    /// What was wrong, one line: the last refusal, or the reason a refused start's cell has no solution.
    pub message: String,
}

/// A start of a sweep: one to run, or one recorded without running.
#[derive(Debug, Clone)]
pub enum Drawn {
    /// A start to run.
    Run(Box<DrawnStart>),
    /// A start recorded without running.
    Unrun(UnrunStart),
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
    /// A start that cannot run ([`draw_start`]; the sweep records such a start instead, [`draw`]).
    #[error("start {}: {}", .0.id, unrun_message(.0))]
    NotRun(Box<UnrunStart>),
}

/// The line that says why `start` did not run.
fn unrun_message(start: &UnrunStart) -> String {
    match start.outcome {
        Outcome::Refused => format!(
            "refused before it moves, q(0) is in a singularity cell where p_d2 has no usable solution: {}",
            start.message
        ),
        _ => start.message.clone(),
    }
}

/// What the sweep does with a q(0) or p_d2 that the scenario refused.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Refusal {
    /// Draw again: the draw is not a start (in collision, outside W_ext, p_d2 off the belt, ...). The
    /// refusal, one line, for the message should every draw fail.
    Redraw(String),
    /// Record the start as refused ([`Outcome::Refused`]) without drawing again: q(0) is a start, but p_d2
    /// has no usable solution in its singularity cell ([`ScenarioError::Unreachable`]), so no run from it
    /// can reach p_d2. The reason, one line.
    Refuse(String),
}

/// How the sweep treats `error`, a refusal of a drawn q(0) ([`Scenario::with_start`]) or p_d2
/// ([`Scenario::with_surface_target`]): [`ScenarioError::Unreachable`] refuses the start, unless the sweep
/// draws only in p_d2's cell (`in_target_cell`), where it draws again as for any other refusal.
pub fn refusal(error: &ScenarioError, in_target_cell: bool) -> Refusal {
    match error {
        ScenarioError::Unreachable { reason, .. } if !in_target_cell => {
            Refusal::Refuse(reason.clone())
        }
        _ => Refusal::Redraw(error.to_string()),
    }
}

/// Start `id` of the sweep of `scenario` (module documentation), with a random p_d2 if `random_targets`;
/// with `in_target_cell`, only starts (and targets) whose q(0) is in the singularity cell of the branch at
/// p_d2 ([`SingularityCell`]): the part of the free space where the navigation function can converge, and
/// where the paper's "almost every initial condition" is to be checked. A start that cannot run is an
/// error here (`surfnav run --start-from-sweep`); [`draw`] returns it as a start to record.
pub fn draw_start(
    scenario: &Scenario,
    id: StartId,
    random_targets: bool,
    in_target_cell: bool,
) -> Result<DrawnStart, SweepError> {
    match draw(scenario, id, random_targets, in_target_cell) {
        Drawn::Run(start) => Ok(*start),
        Drawn::Unrun(start) => Err(SweepError::NotRun(Box::new(start))),
    }
}

/// Start `id` of the sweep, as [`draw_start`] draws it, or the start the sweep records without running:
/// [`Outcome::StartRefused`] when no q(0) was accepted in [`MAX_START_DRAWS`] draws,
/// [`Outcome::TargetRefused`] when no p_d2 was in [`MAX_TARGET_DRAWS`], [`Outcome::Refused`] when
/// [`refusal`] refuses q(0) or p_d2.
pub fn draw(scenario: &Scenario, id: StartId, random_targets: bool, in_target_cell: bool) -> Drawn {
    let same_cell = |s: &Scenario| {
        !in_target_cell
            || SingularityCell::of(&s.arm, &s.q0.q)
                == SingularityCell::of(&s.arm, &s.q_surface_target.q)
    };
    let unrun = |outcome, start_draws, target_draws, q0, message| {
        Drawn::Unrun(UnrunStart {
            id,
            outcome,
            start_draws,
            target_draws,
            q0,
            message,
        })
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
        let checked = if random_targets {
            scenario.with_start_before_target(q)
        } else {
            scenario.with_start(q)
        };
        match checked {
            // With random targets the cell is checked against the target drawn below.
            Ok(s) if random_targets || same_cell(&s) => {
                started = Some((s, draw));
                break;
            }
            Ok(_) => last = String::from("q(0) is outside the singularity cell of p_d2's branch"),
            Err(error) => match refusal(&error, in_target_cell) {
                Refusal::Redraw(why) => last = why,
                Refusal::Refuse(reason) => {
                    return unrun(Outcome::Refused, draw, 0, Some(q), reason);
                }
            },
        }
    }
    let Some((started, start_draws)) = started else {
        return unrun(
            Outcome::StartRefused,
            MAX_START_DRAWS,
            0,
            None,
            format!(
                "no acceptable q(0) in {MAX_START_DRAWS} draws; the last was refused with: {last}"
            ),
        );
    };
    if !random_targets {
        return Drawn::Run(Box::new(DrawnStart {
            id,
            scenario: started,
            start_draws,
            target_draws: 0,
        }));
    }
    let q0 = started.q0.q;
    let mut rng = start_rng(id, Stream::Target);
    let mut out_of_cell = 0;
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
                return Drawn::Run(Box::new(DrawnStart {
                    id,
                    scenario,
                    start_draws,
                    target_draws: draw,
                }));
            }
            // One target out of reach of q(0)'s cell says little of the next: draw again, up to
            // MAX_OUT_OF_CELL such targets (each costs an inverse-kinematics solve).
            Err(error @ ScenarioError::Unreachable { .. }) => {
                out_of_cell += 1;
                if out_of_cell >= MAX_OUT_OF_CELL {
                    return unrun(
                        Outcome::TargetRefused,
                        start_draws,
                        draw,
                        Some(q0),
                        format!(
                            "no acceptable p_d2 in {draw} draws: {MAX_OUT_OF_CELL} had no usable \
                             solution in q(0)'s cell; the last: {error}"
                        ),
                    );
                }
                last = error.to_string();
            }
            Err(error) => last = error.to_string(),
        }
    }
    unrun(
        Outcome::TargetRefused,
        start_draws,
        MAX_TARGET_DRAWS,
        Some(q0),
        format!(
            "no acceptable p_d2 in {MAX_TARGET_DRAWS} draws; the last was refused with: {last}"
        ),
    )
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

/// How a start ended: first the three ways a start is recorded without running (not failures of the
/// controller, and not counted in the completion rates), then the runs' in the order a run gets through its
/// task.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Outcome {
    /// No q(0) was accepted within [`MAX_START_DRAWS`] draws.
    StartRefused,
    /// No p_d2 was accepted within [`MAX_TARGET_DRAWS`] draws (random targets).
    TargetRefused,
    /// q(0) was drawn, but p_d2 has no usable solution in its singularity cell ([`refusal`]): refused
    /// before it moves.
    Refused,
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
    /// Every outcome: the starts not run, then the runs worst first.
    pub const ALL: [Outcome; 9] = [
        Outcome::StartRefused,
        Outcome::TargetRefused,
        Outcome::Refused,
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
            Outcome::StartRefused => "start-refused",
            Outcome::TargetRefused => "target-refused",
            Outcome::Refused => "refused",
            Outcome::Error => "error",
            Outcome::Collision => "collision",
            Outcome::NoContact => "no-contact",
            Outcome::NotConverged => "not-converged",
            Outcome::Incomplete => "incomplete",
            Outcome::Completed => "completed",
        }
    }

    /// Whether the start ran (every outcome but the three refusals): the runnable starts, the
    /// denominator of the completion rates.
    pub fn ran(self) -> bool {
        !matches!(
            self,
            Outcome::StartRefused | Outcome::TargetRefused | Outcome::Refused
        )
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

/// The share of the periods of a run's last [`SATURATION_WINDOW_S`] with saturated torque from which a
/// failure counts as [`Cause::TorqueSaturation`]: a fifth of the time, far more than the isolated periods
/// of a hard start, and the law's guarantees assume unbounded torque.
pub const SATURATION_SHARE: f64 = 0.2;

/// The end of a run over which [`SATURATION_SHARE`] is judged, s.
pub const SATURATION_WINDOW_S: f64 = 1.0;

/// How close to a joint limit (rad) a run that ended at rest must be for [`Cause::JointLimitEquilibrium`]:
/// about 6°, where the limit factor of φ (scale 0.5 in the paper's scenario) is well below 1.
pub const LIMIT_MARGIN: f64 = 0.1;

/// Why a start did not complete, from what its run recorded ([`Cause::of`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Cause {
    /// Not run: no acceptable q(0) ([`Outcome::StartRefused`]).
    StartRefused,
    /// Not run: no acceptable p_d2 ([`Outcome::TargetRefused`]).
    TargetRefused,
    /// Not run: p_d2 unreachable in q(0)'s cell ([`Outcome::Refused`]).
    Refused,
    /// The simulation stopped with an error.
    Error,
    /// A physics step had a negative clearance.
    Collision,
    /// Mode B converged but tracking never started: the state stayed in the saddle test's P₁.
    Saddle,
    /// The torque was saturated for at least [`SATURATION_SHARE`] of the last [`SATURATION_WINDOW_S`].
    TorqueSaturation,
    /// Ended at rest with a joint within [`LIMIT_MARGIN`] of its limit: held by the limit factor.
    JointLimitEquilibrium,
    /// Ended at rest away from every joint limit: a spurious equilibrium of φ.
    NoProgress,
    /// The phase limit stopped the run while the joints still moved.
    StillMoving,
}

impl Cause {
    /// Every cause: those of the starts not run, then those of the runs.
    pub const ALL: [Cause; 10] = [
        Cause::StartRefused,
        Cause::TargetRefused,
        Cause::Refused,
        Cause::Error,
        Cause::Collision,
        Cause::Saddle,
        Cause::TorqueSaturation,
        Cause::JointLimitEquilibrium,
        Cause::NoProgress,
        Cause::StillMoving,
    ];

    /// The name in tables, `sweep.csv` and `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            Cause::StartRefused => "start-refused",
            Cause::TargetRefused => "target-refused",
            Cause::Refused => "refused",
            Cause::Error => "error",
            Cause::Collision => "collision",
            Cause::Saddle => "saddle",
            Cause::TorqueSaturation => "torque-saturation",
            Cause::JointLimitEquilibrium => "joint-limit-equilibrium",
            Cause::NoProgress => "no-progress",
            Cause::StillMoving => "still-moving",
        }
    }

    /// Why `start` did not complete; `None` if it did. The first rule that holds:
    /// 1. a start not run: its outcome (`start-refused`, `target-refused`, `refused`);
    /// 2. a simulation error: `error`; a collision: `collision` (whatever else happened);
    /// 3. mode B converged, tracking never started and the controller waited in P₁
    ///    ([`StartResult::p1_waits`] > 0): `saddle`;
    /// 4. saturated torque in at least [`SATURATION_SHARE`] of the periods of the last
    ///    [`SATURATION_WINDOW_S`] ([`StartResult::end_saturated_share`]): `torque-saturation`;
    /// 5. at rest at the end (every |q̇ᵢ| < [`AT_REST`]): `joint-limit-equilibrium` if a joint is within
    ///    [`LIMIT_MARGIN`] of a limit, else `no-progress`;
    /// 6. otherwise `still-moving`.
    pub fn of(start: &StartResult) -> Option<Cause> {
        Some(match start.outcome {
            Outcome::Completed => return None,
            Outcome::StartRefused => Cause::StartRefused,
            Outcome::TargetRefused => Cause::TargetRefused,
            Outcome::Refused => Cause::Refused,
            Outcome::Error => Cause::Error,
            Outcome::Collision => Cause::Collision,
            Outcome::Incomplete if start.t_tracking_start_s.is_none() && start.p1_waits > 0 => {
                Cause::Saddle
            }
            _ if start.end_saturated_share >= SATURATION_SHARE => Cause::TorqueSaturation,
            _ if start.end_joint_speed_rad_s < AT_REST => {
                if start.end_limit_margin_rad < LIMIT_MARGIN {
                    Cause::JointLimitEquilibrium
                } else {
                    Cause::NoProgress
                }
            }
            _ => Cause::StillMoving,
        })
    }
}

impl fmt::Display for Cause {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Whether the torque of `record` was saturated: some joint at its `tau_max` (the controller clips there,
/// so the logged torque is exactly ±tau_max), or clipped below it by an actuator's torque-limit fault.
pub fn saturated(record: &LogRecord, tau_max: &[f64; NQ]) -> bool {
    record.faults.contains(FaultSet::TORQUE_LIMIT)
        || record.tau.iter().zip(tau_max).any(|(t, m)| t.abs() >= *m)
}

/// The periods of `records` with saturated torque ([`saturated`]), and their share of the periods in the
/// last `window` s of the run (NaN without records).
pub fn saturation(records: &[LogRecord], tau_max: &[f64; NQ], window: f64) -> (u64, f64) {
    let total = records.iter().filter(|r| saturated(r, tau_max)).count() as u64;
    let Some(last) = records.last() else {
        return (0, f64::NAN);
    };
    let end: Vec<&LogRecord> = records.iter().filter(|r| r.t >= last.t - window).collect();
    let share =
        end.iter().filter(|r| saturated(r, tau_max)).count() as f64 / end.len().max(1) as f64;
    (total, share)
}

/// What one start of a sweep gave. Values a start did not get (one not run, a phase that never happened)
/// are NaN here and empty in `sweep.csv`.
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
    /// The singularity cell of q(0) (`None` without a q(0)).
    pub cell: Option<SingularityCell>,
    /// The singularity cell of the branch at p_d2 the scenario chose (`None` without a p_d2).
    pub target_cell: Option<SingularityCell>,
    /// How it ended.
    pub outcome: Outcome,
    /// Why it did not complete ([`Cause::of`]); `None` if it did.
    pub cause: Option<Cause>,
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
    /// The joint closest to one of its limits at the end of the run (1-based; 0 without a run) and its
    /// distance to it, rad: a run held at rest with a margin near 0 is held by that joint's limit factor.
    pub end_limit_joint: usize,
    /// See [`end_limit_joint`](Self::end_limit_joint).
    pub end_limit_margin_rad: f64,
    /// Physics steps with a negative clearance.
    pub collisions: u64,
    /// Control periods of modes Φ and B where V rose beyond the simulation's tolerance.
    pub lyapunov_increases: u64,
    /// Control periods with saturated torque ([`saturated`]).
    pub saturated_periods: u64,
    /// The share of the periods of the last [`SATURATION_WINDOW_S`] with saturated torque.
    pub end_saturated_share: f64,
    /// Control periods mode B waited after converging because the state was in the saddle test's P₁.
    pub p1_waits: u64,
    /// The simulation's error ([`Outcome::Error`]), or why a start was not run.
    pub error: Option<String>,
    /// Wall time of the run, s (not in `sweep.csv`, which is the same on every machine).
    pub wall_time_s: f64,
}

impl StartResult {
    /// Whether the start ran and failed the task (every outcome but [`Outcome::Completed`] and the
    /// three refusals, which are no failure of the controller).
    pub fn failed(&self) -> bool {
        self.outcome.ran() && self.outcome != Outcome::Completed
    }

    /// A start with nothing recorded yet: no q(0), no run (outcome `outcome`).
    fn blank(id: StartId, outcome: Outcome) -> StartResult {
        StartResult {
            id,
            start_draws: 0,
            target_draws: 0,
            q0: [f64::NAN; NQ],
            start_position: [f64::NAN; 3],
            surface_target: [f64::NAN; 3],
            surface_target_rpy: [f64::NAN; 3],
            cell: None,
            target_cell: None,
            outcome,
            cause: None,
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
            saturated_periods: 0,
            end_saturated_share: f64::NAN,
            p1_waits: 0,
            error: None,
            wall_time_s: 0.0,
        }
    }

    /// The row of a start not run, of the sweep of `scenario` (module documentation): q(0), p(0) and its
    /// cell if it had one, the scenario's p_d2 unless the targets were random (none was accepted then).
    pub fn unrun(scenario: &Scenario, start: &UnrunStart, random_targets: bool) -> StartResult {
        let mut result = StartResult::blank(start.id, start.outcome);
        result.start_draws = start.start_draws;
        result.target_draws = start.target_draws;
        if let Some(q) = &start.q0 {
            result.q0 = (*q).into();
            let p = scenario.arm.end_effector(q).translation.vector;
            result.start_position = scenario.point_to_world(&p).into();
            result.cell = Some(SingularityCell::of(&scenario.arm, q));
        }
        if !random_targets {
            let s = scenario;
            result.surface_target = s.point_to_world(&s.surface_target.position).into();
            result.surface_target_rpy = rpy_of(&s.rotation_to_world(&s.surface_target.rotation));
            result.target_cell = Some(SingularityCell::of(&s.arm, &s.q_surface_target.q));
        }
        result.cause = Cause::of(&result);
        result.error = Some(start.message.clone());
        result
    }

    /// Runs the drawn start and records what it gave.
    pub fn of(drawn: &DrawnStart) -> StartResult {
        let s = &drawn.scenario;
        let world = |p: &Vector3<f64>| -> [f64; 3] { s.point_to_world(p).into() };
        let mut result = StartResult::blank(drawn.id, Outcome::Error);
        result.start_draws = drawn.start_draws;
        result.target_draws = drawn.target_draws;
        result.q0 = s.q0.q.into();
        result.start_position = world(&s.start.position);
        result.surface_target = world(&s.surface_target.position);
        result.surface_target_rpy = rpy_of(&s.rotation_to_world(&s.surface_target.rotation));
        result.cell = Some(SingularityCell::of(&s.arm, &s.q0.q));
        result.target_cell = Some(SingularityCell::of(&s.arm, &s.q_surface_target.q));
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
                result.p1_waits = run.events.p1_waits;
                let limits = s.arm.limits();
                (result.saturated_periods, result.end_saturated_share) =
                    saturation(&run.records, &limits.tau_max, SATURATION_WINDOW_S);
                if let Some(last) = run.records.last() {
                    let p = s.point_to_base(&Vector3::from(last.position));
                    result.end_surface_distance_m = s.surface.foot_point(&p).signed_distance;
                    result.end_joint_speed_rad_s = last.qd.iter().fold(0.0, |m, v| m.max(v.abs()));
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
        result.cause = Cause::of(&result);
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
    Ok(SweepReport {
        scenario: scenario.name.clone(),
        scenario_file: None,
        options: SweepOptions {
            threads: Some(pool.current_num_threads()),
            ..*options
        },
        tolerance: scenario.tracking.as_ref().map(|t| t.tolerance),
        world: scenario.world.clone(),
        surface_target: (!options.random_targets).then(|| {
            scenario
                .point_to_world(&scenario.surface_target.position)
                .into()
        }),
        results,
        wall_time_s: started.elapsed().as_secs_f64(),
    })
}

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
        let r: Vec<&StartResult> = all.iter().filter(|x| x.outcome.ran()).collect();
        let ratio = |count: usize, of: usize| count as f64 / of as f64;
        let rate = |count: usize| Rate {
            count,
            fraction: ratio(count, r.len()),
        };
        let count = |f: &dyn Fn(&StartResult) -> bool| r.iter().filter(|x| f(x)).count();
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
        let cells = all_cells()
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
            .collect();
        let min_clearance = r
            .iter()
            .filter(|x| !x.min_clearance_m.is_nan())
            .min_by(|a, b| a.min_clearance_m.total_cmp(&b.min_clearance_m))
            .map(|x| SmallestClearance {
                clearance_m: x.min_clearance_m,
                start: x.id.to_string(),
                pair: x.min_clearance_pair.clone(),
            });
        // Every draw of q(0) counts, the fruitless ones of a start-refused start too.
        let draws: u64 = all.iter().map(|x| u64::from(x.start_draws)).sum();
        let with_start = all
            .iter()
            .filter(|x| x.outcome != Outcome::StartRefused)
            .count();
        let in_cell = |x: &StartResult| x.cell.is_some() && x.cell == x.target_cell;
        let in_cell_count = count(&in_cell);
        let completed_in_cell = count(&|x| in_cell(x) && x.outcome == Outcome::Completed);
        SweepStats {
            scenario: self.scenario.clone(),
            scenario_file: self.scenario_file.clone(),
            options: self.options,
            runnable: r.len(),
            not_run: all.len() - r.len(),
            reached_surface: rate(count(&|x| x.t_switch_s.is_some())),
            converged: rate(count(&|x| x.t_converged_s.is_some())),
            completed: rate(count(&|x| x.outcome == Outcome::Completed)),
            in_target_cell: rate(in_cell_count),
            completed_in_target_cell: Rate {
                count: completed_in_cell,
                fraction: ratio(completed_in_cell, in_cell_count),
            },
            tracked_within_tolerance: self.tolerance.map(|eps| {
                rate(count(&|x| {
                    x.outcome == Outcome::Completed && x.tracking_max_error_m <= eps
                }))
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
            cells,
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
            torque_saturation_periods: r.iter().map(|x| x.saturated_periods).sum(),
            saturated_starts: count(&|x| x.saturated_periods > 0),
            failures: self.failures().map(|x| x.id.to_string()).collect(),
            failures_at_rest: self
                .failures()
                .filter(|x| x.end_joint_speed_rad_s < AT_REST)
                .count(),
            start_acceptance: ratio(with_start, draws as usize),
            // + 0.0: the sum of no values is −0.0.
            sim_time_s: r.iter().map(|x| x.sim_time_s).sum::<f64>() + 0.0,
            wall_time_s: self.wall_time_s,
        }
    }

    /// `sweep.csv`: [`CSV_HEADER`], then one row per start in index order. Numbers are written in Rust's
    /// shortest form that reads back to the same f64; a value the start did not get (NaN, an absent time,
    /// cell or cause) is empty. Nothing in it depends on the machine's speed or the number of threads.
    pub fn csv(&self) -> Result<String, String> {
        let mut writer = csv::Writer::from_writer(Vec::new());
        writer.write_record(CSV_HEADER).map_err(|e| e.to_string())?;
        let num = |v: f64| {
            if v.is_nan() {
                String::new()
            } else {
                v.to_string()
            }
        };
        let opt = |v: Option<f64>| v.map_or_else(String::new, num);
        let text = |v: Option<String>| v.unwrap_or_default();
        for x in &self.results {
            let mut row: Vec<String> = vec![
                x.id.index.to_string(),
                x.id.seed.to_string(),
                x.id.to_string(),
                x.start_draws.to_string(),
                x.target_draws.to_string(),
            ];
            row.extend(x.q0.iter().copied().map(num));
            row.extend(x.start_position.iter().copied().map(num));
            row.extend(x.surface_target.iter().copied().map(num));
            row.extend(x.surface_target_rpy.iter().copied().map(num));
            row.extend([
                text(x.cell.map(|c| c.to_string())),
                text(x.target_cell.map(|c| c.to_string())),
                x.outcome.name().to_owned(),
                text(x.cause.map(|c| c.name().to_owned())),
                opt(x.t_switch_s),
                opt(x.t_converged_s),
                opt(x.t_tracking_start_s),
                x.sim_time_s.to_string(),
                x.switches.to_string(),
                num(x.final_position_error_m),
                num(x.final_orientation_error_rad),
                num(x.final_normal_force_n),
                num(x.tracking_max_error_m),
                num(x.min_clearance_m),
                x.min_clearance_pair.clone(),
                num(x.end_surface_distance_m),
                num(x.end_joint_speed_rad_s),
                text((x.end_limit_joint > 0).then(|| x.end_limit_joint.to_string())),
                num(x.end_limit_margin_rad),
                x.collisions.to_string(),
                x.lyapunov_increases.to_string(),
                x.saturated_periods.to_string(),
                num(x.end_saturated_share),
                x.p1_waits.to_string(),
                x.error.clone().unwrap_or_default(),
            ]);
            writer.write_record(&row).map_err(|e| e.to_string())?;
        }
        let bytes = writer.into_inner().map_err(|e| e.to_string())?;
        String::from_utf8(bytes).map_err(|e| e.to_string())
    }

    /// The table `surfnav sweep` prints. A value no start had reads `–`, never NaN.
    pub fn table(&self) -> String {
        let s = self.stats();
        let n = self.results.len();
        let runnable = s.runnable;
        let rate = |r: &Rate| {
            format!(
                "{} ({} of {runnable} runnable)",
                percent(r.fraction),
                r.count
            )
        };
        let percentiles = |p: &Option<Percentiles>| {
            p.map_or_else(
                || "none".to_owned(),
                |p| {
                    format!(
                        "p50 {} s, p90 {} s, p99 {} s, max {} s",
                        fixed(p.p50, 3),
                        fixed(p.p90, 3),
                        fixed(p.p99, 3),
                        fixed(p.max, 3)
                    )
                },
            )
        };
        let not_run = Outcome::ALL
            .iter()
            .filter(|o| !o.ran())
            .filter_map(|o| s.outcomes.get(o).map(|c| format!("{c} {o}")))
            .collect::<Vec<_>>();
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
            (
                "runnable starts",
                if not_run.is_empty() {
                    format!("{runnable} of {n}")
                } else {
                    format!(
                        "{runnable} of {n}; not run: {} (not failures of the controller, left out of \
                         every rate below)",
                        not_run.join(", ")
                    )
                },
            ),
            ("reached the surface (Φ → B)", rate(&s.reached_surface)),
            ("converged to p_d2 (mode B)", rate(&s.converged)),
            ("completed the task", rate(&s.completed)),
            (
                "in p_d2's singularity cell",
                format!(
                    "{}, of which {} completed",
                    rate(&s.in_target_cell),
                    percent(s.completed_in_target_cell.fraction)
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
        let causes = Cause::ALL
            .iter()
            .filter_map(|c| {
                s.causes
                    .get(c)
                    .map(|k| format!("{c} {} (e.g. {})", k.count, k.example))
            })
            .collect::<Vec<_>>();
        rows.extend([
            ("outcomes", outcomes),
            (
                "causes",
                if causes.is_empty() {
                    "none".to_owned()
                } else {
                    causes.join(", ")
                },
            ),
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
                            "{} mm ({}, start {})",
                            fixed(c.clearance_m * 1e3, 2),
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
            (
                "torque-saturation periods",
                format!(
                    "{} in {} starts",
                    s.torque_saturation_periods, s.saturated_starts
                ),
            ),
            ("Lyapunov increases", s.lyapunov_increases.to_string()),
            (
                "start acceptance",
                format!("{} of the joint box", percent(s.start_acceptance)),
            ),
            (
                "time",
                format!(
                    "{} s simulated in {} s wall on {} threads",
                    fixed(s.sim_time_s, 1),
                    fixed(s.wall_time_s, 1),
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
        if !self.options.in_target_cell {
            out.push_str(&format!(
                "by q(0)'s singularity cell (shoulder, elbow, wrist signs; p_d2's: {}); refused: not run, \
                 left out of the completion rate:\n  cell    starts  refused  completed of runnable\n",
                s.surface_target_cell.as_deref().unwrap_or("random")
            ));
            for c in &s.cells {
                out.push_str(&format!(
                    "  {}  {:>8}  {:>7}  {} ({} of {})\n",
                    c.cell,
                    c.starts,
                    c.refused,
                    percent(c.completed_fraction),
                    c.completed,
                    c.runnable
                ));
            }
        }
        if !s.failures.is_empty() {
            out.push_str(&format!(
                "failures ({}; rerun one with `surfnav run --start-from-sweep S:K{}`):\n",
                s.failures.len(),
                rerun_flags(&self.options)
            ));
            out.push_str(&format!(
                "  {} of them ended at rest (|q̇| < {AT_REST} rad/s). Start, outcome, cause, q(0) in p_d2's \
                 singularity cell or not, and at the end: distance to g, largest joint speed, the joint \
                 nearest its limit, ‖p − p_d2‖ (mode B)\n",
                s.failures_at_rest
            ));
            for x in self.failures() {
                out.push_str(&format!(
                    "  {:<10} {:<14} {:<23} cell {} {:>8} mm {:>7} rad/s  q{} {} rad from its limit {:>8} mm\n",
                    x.id.to_string(),
                    x.outcome.name(),
                    x.cause.map_or("", Cause::name),
                    if x.cell.is_some() && x.cell == x.target_cell {
                        "same "
                    } else {
                        "other"
                    },
                    fixed(x.end_surface_distance_m * 1e3, 1),
                    fixed(x.end_joint_speed_rad_s, 3),
                    x.end_limit_joint,
                    fixed(x.end_limit_margin_rad, 3),
                    fixed(x.final_position_error_m * 1e3, 1),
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
        // In the target's cell: from elsewhere a start may be refused, and this one is about acceptance.
        let drawn = draw_start(&scenario, StartId { seed: 11, index: 4 }, false, true).unwrap();
        let s = &drawn.scenario;
        let p = s.arm.end_effector(&s.q0.q).translation.vector;
        assert!((p - s.start.position).norm() < 1e-12);
        assert!(s.belt.in_w_ext(s.belt.h_exact(&s.surface, &p)));
        // The same start again, from nothing but its id.
        let again = draw_start(&scenario, drawn.id, false, true).unwrap();
        assert_eq!(again.scenario.q0.q, s.q0.q);
        assert_eq!(again.start_draws, drawn.start_draws);
    }

    #[test]
    fn an_unreachable_start_is_refused_unless_drawn_in_the_target_cell() {
        let unreachable = ScenarioError::Unreachable {
            cell: String::from("+-+"),
            reason: String::from("every solution in the cell is beyond q5's limit"),
        };
        assert_eq!(
            refusal(&unreachable, false),
            Refusal::Refuse(String::from(
                "every solution in the cell is beyond q5's limit"
            ))
        );
        assert!(matches!(refusal(&unreachable, true), Refusal::Redraw(_)));
        // Any other refusal (a collision at q(0), p(0) outside W_ext, ...) is redrawn, with its message.
        let collision = ScenarioError::Invalid {
            field: String::from("targets.start"),
            message: String::from("sphere 2 (link 3) is in collision with obstacle 1"),
        };
        for in_target_cell in [false, true] {
            assert_eq!(
                refusal(&collision, in_target_cell),
                Refusal::Redraw(collision.to_string())
            );
        }
    }

    #[test]
    fn a_start_not_run_is_an_error_of_one_line_for_a_rerun() {
        let start = UnrunStart {
            id: StartId { seed: 4, index: 2 },
            outcome: Outcome::Refused,
            start_draws: 3,
            target_draws: 0,
            q0: Some(SVector::zeros()),
            message: String::from("no solution in the cell"),
        };
        let message = SweepError::NotRun(Box::new(start)).to_string();
        assert!(
            message.starts_with("start 4:2: refused before it moves"),
            "{message}"
        );
        assert!(message.ends_with(": no solution in the cell") && !message.contains('\n'));
    }

    /// A run that ended with `outcome`, at rest at 0.5 rad from every limit, without saturation.
    fn ran(index: u64, outcome: Outcome) -> StartResult {
        let mut r = StartResult::blank(StartId { seed: 1, index }, outcome);
        r.start_draws = 2;
        r.q0 = [0.1; NQ];
        r.start_position = [0.3, -0.4, 0.1];
        r.cell = Some(SingularityCell([true, false, true]));
        r.target_cell = r.cell;
        r.sim_time_s = 5.0;
        r.min_clearance_m = 0.01 + index as f64 * 1e-3;
        r.min_clearance_pair = String::from("end effector – surface");
        r.end_joint_speed_rad_s = 1e-5;
        r.end_limit_joint = 3;
        r.end_limit_margin_rad = 0.5;
        r.end_saturated_share = 0.0;
        r
    }

    #[test]
    fn failure_causes_follow_the_documented_rules_in_order() {
        let cause = |r: &StartResult| Cause::of(r);
        assert_eq!(cause(&ran(0, Outcome::Completed)), None);
        for (outcome, expected) in [
            (Outcome::StartRefused, Cause::StartRefused),
            (Outcome::TargetRefused, Cause::TargetRefused),
            (Outcome::Refused, Cause::Refused),
            (Outcome::Error, Cause::Error),
            (Outcome::Collision, Cause::Collision),
        ] {
            let mut r = ran(0, outcome);
            // Whatever else the run did: these come first.
            r.end_saturated_share = 1.0;
            r.p1_waits = 10;
            assert_eq!(cause(&r), Some(expected), "{outcome}");
        }
        // Converged, never tracked, waited in P₁: a saddle, even if saturated.
        let mut saddle = ran(0, Outcome::Incomplete);
        saddle.t_converged_s = Some(4.0);
        saddle.p1_waits = 300;
        saddle.end_saturated_share = 1.0;
        assert_eq!(cause(&saddle), Some(Cause::Saddle));
        // Tracking started: no saddle, whatever P₁ did before.
        saddle.t_tracking_start_s = Some(4.5);
        saddle.end_saturated_share = 0.0;
        assert_eq!(cause(&saddle), Some(Cause::NoProgress));

        let mut r = ran(0, Outcome::NotConverged);
        r.end_joint_speed_rad_s = 0.5;
        assert_eq!(cause(&r), Some(Cause::StillMoving));
        r.end_saturated_share = SATURATION_SHARE;
        assert_eq!(cause(&r), Some(Cause::TorqueSaturation));
        r.end_saturated_share = SATURATION_SHARE * 0.99;
        r.end_joint_speed_rad_s = AT_REST * 0.5;
        assert_eq!(cause(&r), Some(Cause::NoProgress));
        r.end_limit_margin_rad = LIMIT_MARGIN * 0.5;
        assert_eq!(cause(&r), Some(Cause::JointLimitEquilibrium));
        // Moving near a limit is still moving.
        r.end_joint_speed_rad_s = AT_REST * 2.0;
        assert_eq!(cause(&r), Some(Cause::StillMoving));
        // A run of no record (NaN speed) cannot be at rest.
        let mut r = ran(0, Outcome::NoContact);
        r.end_joint_speed_rad_s = f64::NAN;
        assert_eq!(cause(&r), Some(Cause::StillMoving));
    }

    fn record(t: f64, tau: [f64; NQ], faults: FaultSet) -> LogRecord {
        LogRecord {
            t,
            mode: crate::log::LoggedMode::Approach,
            q: [0.0; 6],
            qd: [0.0; 6],
            tau,
            faults,
            position: [0.0; 3],
            rpy: [0.0; 3],
            reference: [0.0; 3],
            reference_in_bad_region: false,
            normal_force: 0.0,
            desired_force: 0.0,
            lyapunov: 0.0,
            min_clearance: 1.0,
        }
    }

    #[test]
    fn saturation_counts_torques_at_the_limit_and_the_share_of_the_last_window() {
        let tau_max = [10.0; NQ];
        let at_limit = {
            let mut tau = [1.0; NQ];
            tau[4] = -10.0;
            tau
        };
        assert!(saturated(&record(0.0, at_limit, FaultSet::NONE), &tau_max));
        assert!(!saturated(
            &record(0.0, [9.99; NQ], FaultSet::NONE),
            &tau_max
        ));
        // An actuator's limit clips below tau_max: saturated too.
        assert!(saturated(
            &record(0.0, [3.0; NQ], FaultSet::TORQUE_LIMIT),
            &tau_max
        ));
        // 3 s at 100 Hz: saturated in the first second and in the last 0.25 s.
        let records: Vec<LogRecord> = (0..300)
            .map(|k| {
                let t = f64::from(k) * 0.01;
                let tau = if !(100..275).contains(&k) {
                    at_limit
                } else {
                    [0.0; NQ]
                };
                record(t, tau, FaultSet::NONE)
            })
            .collect();
        let (periods, share) = saturation(&records, &tau_max, 1.0);
        assert_eq!(periods, 100 + 25);
        // The last second is t ≥ 1.99: 100 periods, 25 saturated.
        assert!((share - 25.0 / 100.0).abs() < 1e-12, "{share}");
        let (periods, share) = saturation(&[], &tau_max, 1.0);
        assert_eq!(periods, 0);
        assert!(share.is_nan());
    }

    fn report(results: Vec<StartResult>, in_target_cell: bool) -> SweepReport {
        let scenario = Scenario::paper().unwrap();
        SweepReport {
            scenario: String::from("test"),
            scenario_file: Some(String::from("scenarios/test.toml")),
            options: SweepOptions {
                n: results.len() as u64,
                seed: 1,
                random_targets: false,
                in_target_cell,
                threads: Some(1),
            },
            tolerance: Some(0.01),
            world: scenario.world.clone(),
            surface_target: Some([0.25, -0.15, -0.14]),
            results,
            wall_time_s: 1.0,
        }
    }

    #[test]
    fn starts_not_run_are_counted_apart_and_out_of_the_rates() {
        let mut results = Vec::new();
        let mut completed = ran(0, Outcome::Completed);
        completed.t_switch_s = Some(1.0);
        completed.t_converged_s = Some(3.0);
        completed.final_position_error_m = 5e-4;
        completed.tracking_max_error_m = 0.002;
        results.push(completed);
        let mut moving = ran(1, Outcome::NoContact);
        moving.end_joint_speed_rad_s = 0.3;
        moving.saturated_periods = 40;
        moving.cause = Cause::of(&moving);
        results.push(moving);
        let mut at_rest = ran(2, Outcome::NotConverged);
        at_rest.t_switch_s = Some(2.0);
        at_rest.cause = Cause::of(&at_rest);
        results.push(at_rest);
        // Refused in another cell, and one with no acceptable q(0) at all.
        let mut refused = StartResult::blank(StartId { seed: 1, index: 3 }, Outcome::Refused);
        refused.cell = Some(SingularityCell([false, true, true]));
        refused.start_draws = 3;
        refused.cause = Cause::of(&refused);
        refused.error = Some(String::from("no solution in the cell"));
        results.push(refused);
        let mut none = StartResult::blank(StartId { seed: 1, index: 4 }, Outcome::StartRefused);
        none.start_draws = MAX_START_DRAWS;
        none.cause = Cause::of(&none);
        results.push(none);
        let sweep = report(results, false);
        let s = sweep.stats();

        assert_eq!((s.runnable, s.not_run), (3, 2));
        assert_eq!(s.completed.count, 1);
        assert!((s.completed.fraction - 1.0 / 3.0).abs() < 1e-12);
        assert!((s.reached_surface.fraction - 2.0 / 3.0).abs() < 1e-12);
        assert_eq!(s.failures, ["1:1", "1:2"]);
        assert_eq!(s.failures_at_rest, 1);
        assert_eq!((s.torque_saturation_periods, s.saturated_starts), (40, 1));
        let causes: Vec<(Cause, usize, &str)> = s
            .causes
            .iter()
            .map(|(c, k)| (*c, k.count, k.example.as_str()))
            .collect();
        assert_eq!(
            causes,
            [
                (Cause::StartRefused, 1, "1:4"),
                (Cause::Refused, 1, "1:3"),
                (Cause::NoProgress, 1, "1:2"),
                (Cause::StillMoving, 1, "1:1"),
            ]
        );
        // All eight cells, in order; the refused start in its own, the start-refused one in none.
        let cells: Vec<(&str, usize, usize, usize)> = s
            .cells
            .iter()
            .map(|c| (c.cell.as_str(), c.starts, c.refused, c.completed))
            .collect();
        assert_eq!(cells.len(), 8);
        assert_eq!((cells[0].0, cells[7].0), ("+++", "---"));
        assert!(cells.contains(&("+-+", 3, 0, 1)));
        assert!(cells.contains(&("-++", 1, 1, 0)));
        let empty = s.cells.iter().find(|c| c.cell == "+++").unwrap();
        assert!(empty.completed_fraction.is_nan());
        // 4 of the 5 starts had a q(0), in 2 + 2 + 2 + 3 + 10 000 draws.
        assert!((s.start_acceptance - 4.0 / f64::from(6 + 3 + MAX_START_DRAWS)).abs() < 1e-15);

        // The CSV: a cause column, empty cells rather than NaN.
        let csv = sweep.csv().unwrap();
        assert!(!csv.contains("NaN"), "{csv}");
        let mut reader = csv::Reader::from_reader(csv.as_bytes());
        let header = reader.headers().unwrap().clone();
        let column = |name: &str| header.iter().position(|h| h == name).unwrap();
        let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
        assert_eq!(&rows[0][column("cause")], "");
        assert_eq!(&rows[1][column("cause")], "still-moving");
        assert_eq!(&rows[1][column("saturated_periods")], "40");
        assert_eq!(&rows[3][column("outcome")], "refused");
        assert_eq!(&rows[3][column("cell")], "-++");
        assert_eq!(&rows[3][column("error")], "no solution in the cell");
        assert_eq!(&rows[4][column("cell")], "");
        assert_eq!(&rows[4][column("q0_1_rad")], "");

        // The table: no NaN, the starts not run said apart, the per-cell table.
        let table = sweep.table();
        assert!(!table.contains("NaN"), "{table}");
        assert!(
            table.contains("3 of 5; not run: 1 start-refused, 1 refused"),
            "{table}"
        );
        assert!(table.contains("33.3 % (1 of 3 runnable)"), "{table}");
        assert!(
            table.contains("  -++         1        1  – (0 of 0)"),
            "{table}"
        );
        assert!(table.contains("still-moving 1 (e.g. 1:1)"), "{table}");
        // Without a run at all, every rate reads –.
        let nothing = report(
            vec![StartResult::blank(
                StartId { seed: 1, index: 0 },
                Outcome::TargetRefused,
            )],
            true,
        );
        let table = nothing.table();
        assert!(
            !table.contains("NaN") && table.contains("– (0 of 0 runnable)"),
            "{table}"
        );
    }
}
