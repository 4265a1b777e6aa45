//! Starts and targets of a sweep, drawn from generators seeded from (S, K) alone (module `sweep`, "Starts").

use super::*;
use crate::robot::ik::Pose;
use crate::robot::model::NQ;
use crate::scenario::{Scenario, ScenarioError};
use nalgebra::{Matrix3, SVector, Vector3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::fmt;
use std::str::FromStr;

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
    let (started, start_draws) = match draw_q0(scenario, id, random_targets, in_target_cell) {
        Ok(started) => started,
        Err(unrun) => return Drawn::Unrun(unrun),
    };
    if !random_targets {
        return Drawn::Run(Box::new(DrawnStart {
            id,
            scenario: started,
            start_draws,
            target_draws: 0,
        }));
    }
    draw_target(&started, id, start_draws, in_target_cell)
}

/// Whether `s` may be a start: always, unless the sweep draws only in p_d2's cell (`in_target_cell`),
/// where q(0) must be in the singularity cell of the branch at p_d2.
fn in_cell(s: &Scenario, in_target_cell: bool) -> bool {
    !in_target_cell
        || SingularityCell::of(&s.arm, &s.q0.q)
            == SingularityCell::of(&s.arm, &s.q_surface_target.q)
}

/// The q(0) of start `id` (its [`Stream::Start`]) and the draws it took, checked by [`Scenario::with_start`]
/// (by [`Scenario::with_start_before_target`] with `random_targets`: its cell is checked with the target);
/// or the start recorded without running, when q(0) is refused or none is accepted.
fn draw_q0(
    scenario: &Scenario,
    id: StartId,
    random_targets: bool,
    in_target_cell: bool,
) -> Result<(Scenario, u32), UnrunStart> {
    let unrun = |outcome, start_draws, q0, message| UnrunStart {
        id,
        outcome,
        start_draws,
        target_draws: 0,
        q0,
        message,
    };
    let limits = scenario.arm.limits();
    let mut rng = start_rng(id, Stream::Start);
    let mut last = String::new();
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
            // With random targets the cell is checked against the target drawn later.
            Ok(s) if random_targets || in_cell(&s, in_target_cell) => return Ok((s, draw)),
            Ok(_) => last = String::from("q(0) is outside the singularity cell of p_d2's branch"),
            Err(error) => match refusal(&error, in_target_cell) {
                Refusal::Redraw(why) => last = why,
                Refusal::Refuse(reason) => {
                    return Err(unrun(Outcome::Refused, draw, Some(q), reason));
                }
            },
        }
    }
    Err(unrun(
        Outcome::StartRefused,
        MAX_START_DRAWS,
        None,
        format!("no acceptable q(0) in {MAX_START_DRAWS} draws; the last was refused with: {last}"),
    ))
}

/// The random p_d2 of start `id` (from its [`Stream::Target`]) for `started`, the scenario of its q(0)
/// after `start_draws` draws: the start to run, or the start recorded as target-refused.
fn draw_target(started: &Scenario, id: StartId, start_draws: u32, in_target_cell: bool) -> Drawn {
    let unrun = |target_draws, message| {
        Drawn::Unrun(UnrunStart {
            id,
            outcome: Outcome::TargetRefused,
            start_draws,
            target_draws,
            q0: Some(started.q0.q),
            message,
        })
    };
    let mut rng = start_rng(id, Stream::Target);
    let mut out_of_cell = 0;
    let mut last = String::new();
    for draw in 1..=MAX_TARGET_DRAWS {
        let target = random_surface_target(started, &mut rng);
        let clear = started
            .bad_regions
            .iter()
            .all(|b| b.distance(&target.position) >= TARGET_CLEARANCE);
        if !clear {
            last = format!("p_d2 closer than {TARGET_CLEARANCE} m to a bad region");
            continue;
        }
        match started.with_surface_target(target) {
            Ok(scenario) if !in_cell(&scenario, in_target_cell) => {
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
                        draw,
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
        MAX_TARGET_DRAWS,
        format!(
            "no acceptable p_d2 in {MAX_TARGET_DRAWS} draws; the last was refused with: {last}"
        ),
    )
}

/// A pose on g′ drawn uniformly by the area of g, with the tool axis along −N (module documentation).
pub(super) fn random_surface_target(scenario: &Scenario, rng: &mut Pcg64) -> Pose {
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
