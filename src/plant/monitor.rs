//! The collision monitor: at every physics step, the clearance of every (robot part, obstacle) pair, of every
//! link sphere to the surface, and of the end effector to every bad region, with each pair's smallest value
//! and when it occurred, the smallest of all, and how many physics steps had any negative clearance.
//!
//! The robot's volume is the robot file's spheres, fixed to DH frames (paper §III-A), and the end effector, a
//! point (radius 0). Clearances (m; negative means overlap):
//! - part – obstacle: exact signed distance from the sphere's centre to the obstacle ellipsoid, minus the
//!   radius;
//! - sphere – surface: signed distance of the centre to g, minus the radius (negative when the sphere reaches
//!   into g). The end effector is exempt: it must touch the surface;
//! - end effector – bad region: ‖p − c‖ − r.
//!
//! The exact ellipsoid distance is [`exact_distance`] of `crate::surface` (Newton's method on the foot-point
//! equation to convergence, with Eberly's bisection as the fallback; about 60 ns near an ellipsoid, exact to
//! rounding). Since the monitor runs every physics step for every pair, it first takes a cheap lower bound of
//! the distance, L = max(a_min·(k − 1), ‖x‖ − a_max) with x the centre in the ellipsoid's frame and k = ‖x/a‖
//! ≥ 1 (outside): ‖y/a‖ is a norm no larger than ‖y‖/a_min, and the ellipsoid lies in the ball of radius
//! a_max. The exact distance is computed only if L − r is below both the pair's running minimum and
//! [`DEFAULT_EXACT_BELOW`] (0.05 m, [`CollisionMonitor::with_exact_below`]), or below 0 (to count collisions
//! exactly). Otherwise the step cannot lower the exact minimum below that threshold, and the bound itself is
//! recorded if it is a new minimum, marked inexact. Hence: a pair minimum below the threshold is exact (to
//! rounding), one at or above it may be a lower bound ([`Minimum::exact`]), and every recorded minimum is ≤
//! the true one. The collision count is exact.
//!
//! Numbering is 0-based, as in the robot file's `spheres[i]` and the scenario's obstacle and bad-region
//! lists; links are DH frame numbers 1 … n.

use std::fmt;

use nalgebra::{IsometryMatrix3, Point3, Vector3};

use crate::robot::Sphere;
use crate::surface::{Ellipsoid, exact_distance};

/// Clearance (m) under which the monitor computes exact ellipsoid distances.
pub const DEFAULT_EXACT_BELOW: f64 = 0.05;

pub use crate::control::BadRegion;
// The monitored pairs are the navigation's: the same pairs as the proximity factors of β.
pub use crate::navigation::{Pair, Part, Target};

/// The smallest clearance a pair has had.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Minimum {
    /// Clearance, m (negative: overlap).
    pub clearance: f64,
    /// Time it occurred, s.
    pub time: f64,
    /// Whether it is the exact distance; `false` only for a lower bound at or above the exact threshold.
    pub exact: bool,
}

/// One pair and its smallest clearance so far (`None` before the first step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairRecord {
    /// The pair.
    pub pair: Pair,
    /// Its minimum.
    pub minimum: Option<Minimum>,
}

/// A monitor that could not be built; one line naming the field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MonitorError {
    /// A sphere is fixed to a frame the arm does not have.
    #[error("spheres[{index}].link must be a DH frame 1 … {dof}, got {link}")]
    SphereLink {
        /// Sphere index.
        index: usize,
        /// Its link.
        link: usize,
        /// The arm's number of joints.
        dof: usize,
    },
    /// A sphere's centre is not finite or its radius not finite and ≥ 0.
    #[error("spheres[{index}] must have a finite centre and a finite radius >= 0")]
    Sphere {
        /// Sphere index.
        index: usize,
    },
    /// A bad region's centre is not finite or its radius not finite and ≥ 0.
    #[error("bad_regions[{index}] must have a finite centre and a finite radius >= 0")]
    BadRegion {
        /// Bad region index.
        index: usize,
    },
    /// The exact-distance threshold is NaN.
    #[error("exact_below must not be NaN")]
    ExactBelow,
}

/// The collision monitor of an `N`-joint arm (see the module documentation).
#[derive(Debug, Clone)]
pub struct CollisionMonitor<const N: usize> {
    spheres: Vec<Sphere>,
    obstacles: Vec<Shape>,
    surface: Shape,
    bad_regions: Vec<BadRegion>,
    /// Scratch: the spheres' centres in the base frame at the step being recorded (allocated once).
    centres: Vec<Vector3<f64>>,
    /// In order: every part (spheres, then the end effector) × every obstacle; every sphere × the surface;
    /// the end effector × every bad region.
    records: Vec<PairRecord>,
    exact_below: f64,
    /// The smallest clearance of the last recorded step (exact, or a lower bound where the exact distance
    /// was skipped).
    last_step_minimum: f64,
    steps: u64,
    collisions: u64,
    first_collision: Option<(f64, Pair)>,
    exact_evaluations: u64,
}

impl<const N: usize> CollisionMonitor<N> {
    /// A monitor for the robot volume `spheres` (the robot file's), `obstacles`, the `surface` and
    /// `bad_regions`, all in the robot's base frame.
    pub fn new(
        spheres: &[Sphere],
        obstacles: &[Ellipsoid],
        surface: &Ellipsoid,
        bad_regions: &[BadRegion],
    ) -> Result<Self, MonitorError> {
        for (index, s) in spheres.iter().enumerate() {
            if s.link == 0 || s.link > N {
                return Err(MonitorError::SphereLink {
                    index,
                    link: s.link,
                    dof: N,
                });
            }
            if !(s.center.iter().all(|c| c.is_finite()) && s.radius.is_finite() && s.radius >= 0.0)
            {
                return Err(MonitorError::Sphere { index });
            }
        }
        for (index, b) in bad_regions.iter().enumerate() {
            if !(b.centre.iter().all(|c| c.is_finite()) && b.radius.is_finite() && b.radius >= 0.0)
            {
                return Err(MonitorError::BadRegion { index });
            }
        }
        let parts = spheres
            .iter()
            .enumerate()
            .map(|(index, s)| Part::Sphere {
                index,
                link: s.link,
            })
            .chain(std::iter::once(Part::EndEffector));
        let record = |part, target| PairRecord {
            pair: Pair { part, target },
            minimum: None,
        };
        let mut records: Vec<PairRecord> = parts
            .flat_map(|part| (0..obstacles.len()).map(move |i| record(part, Target::Obstacle(i))))
            .collect();
        records.extend(spheres.iter().enumerate().map(|(index, s)| {
            record(
                Part::Sphere {
                    index,
                    link: s.link,
                },
                Target::Surface,
            )
        }));
        records.extend(
            (0..bad_regions.len()).map(|i| record(Part::EndEffector, Target::BadRegion(i))),
        );
        Ok(CollisionMonitor {
            spheres: spheres.to_vec(),
            obstacles: obstacles.iter().map(Shape::new).collect(),
            surface: Shape::new(surface),
            bad_regions: bad_regions.to_vec(),
            centres: vec![Vector3::zeros(); spheres.len()],
            records,
            exact_below: DEFAULT_EXACT_BELOW,
            last_step_minimum: f64::INFINITY,
            steps: 0,
            collisions: 0,
            first_collision: None,
            exact_evaluations: 0,
        })
    }

    /// The same monitor with exact ellipsoid distances below `exact_below` (m) instead of
    /// [`DEFAULT_EXACT_BELOW`]; `f64::INFINITY` makes every recorded minimum exact.
    pub fn with_exact_below(mut self, exact_below: f64) -> Result<Self, MonitorError> {
        if exact_below.is_nan() {
            return Err(MonitorError::ExactBelow);
        }
        self.exact_below = exact_below;
        Ok(self)
    }

    /// Records one physics step at time `t` (s): `links[i]` is DH frame i+1 in the base frame, `ee` the end
    /// effector's position (m). Returns whether any clearance is negative at this step. Does not allocate.
    pub fn record(&mut self, t: f64, links: &[IsometryMatrix3<f64>; N], ee: &Vector3<f64>) -> bool {
        let CollisionMonitor {
            spheres,
            obstacles,
            surface,
            bad_regions,
            records,
            centres,
            exact_below,
            exact_evaluations,
            ..
        } = self;
        for (slot, s) in centres.iter_mut().zip(spheres.iter()) {
            *slot = (links[s.link - 1] * Point3::from(s.center)).coords;
        }
        let radii = spheres.iter().map(|s| s.radius);
        let parts = centres
            .iter()
            .zip(radii.clone())
            .chain(std::iter::once((ee, 0.0)));
        // Walk the records in the order `new` laid them out.
        let mut records = records.iter_mut();
        let mut first_hit = None;
        let mut step_minimum = f64::INFINITY;
        let mut check = |record: &mut PairRecord, shape: &Shape, centre, radius| {
            let clearance = EllipsoidPair {
                shape,
                centre,
                radius,
            }
            .step(record, t, *exact_below, exact_evaluations);
            step_minimum = step_minimum.min(clearance);
            if clearance < 0.0 {
                first_hit.get_or_insert(record.pair);
            }
        };
        for (centre, radius) in parts {
            for (obstacle, record) in obstacles.iter().zip(records.by_ref()) {
                check(record, obstacle, centre, radius);
            }
        }
        for ((centre, radius), record) in centres.iter().zip(radii).zip(records.by_ref()) {
            check(record, surface, centre, radius);
        }
        for (region, record) in bad_regions.iter().zip(records) {
            let clearance = region.distance(ee);
            step_minimum = step_minimum.min(clearance);
            update(record, clearance, t, true);
            if clearance < 0.0 {
                first_hit.get_or_insert(record.pair);
            }
        }
        self.steps += 1;
        self.last_step_minimum = step_minimum;
        if let Some(pair) = first_hit {
            self.collisions += 1;
            self.first_collision.get_or_insert((t, pair));
        }
        first_hit.is_some()
    }

    /// Every pair with its minimum, in a fixed order: every part (spheres, then the end effector) × every
    /// obstacle; every sphere × the surface; the end effector × every bad region.
    pub fn pairs(&self) -> &[PairRecord] {
        &self.records
    }

    /// The record of `pair`, if the monitor has it.
    pub fn pair(&self, pair: Pair) -> Option<&PairRecord> {
        self.records.iter().find(|r| r.pair == pair)
    }

    /// The smallest clearance of all pairs, with its pair (the first such pair on a tie); `None` before the
    /// first step or without pairs.
    pub fn global_minimum(&self) -> Option<(Pair, Minimum)> {
        self.records
            .iter()
            .filter_map(|r| r.minimum.map(|m| (r.pair, m)))
            .fold(
                None,
                |best: Option<(Pair, Minimum)>, (pair, m)| match best {
                    Some((_, b)) if b.clearance <= m.clearance => best,
                    _ => Some((pair, m)),
                },
            )
    }

    /// The smallest clearance of any pair at the last recorded step, m (∞ before the first): exact, or the
    /// cheap lower bound where the step skipped the exact distance (module documentation).
    pub fn last_step_minimum(&self) -> f64 {
        self.last_step_minimum
    }

    /// Number of physics steps recorded.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Number of physics steps with at least one negative clearance.
    pub fn collisions(&self) -> u64 {
        self.collisions
    }

    /// Time and pair of the first negative clearance (the first pair in [`pairs`](Self::pairs) order at that
    /// step).
    pub fn first_collision(&self) -> Option<(f64, Pair)> {
        self.first_collision
    }

    /// Number of exact ellipsoid distances computed so far: the monitor's cost.
    pub fn exact_evaluations(&self) -> u64 {
        self.exact_evaluations
    }

    /// The exact-distance threshold, m.
    pub fn exact_below(&self) -> f64 {
        self.exact_below
    }
}

/// A summary, one line per pair: `sphere 2 (link 3) – obstacle 1: 0.1234 m at t = 5.678 s`.
impl<const N: usize> fmt::Display for CollisionMonitor<N> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{} physics steps, {} with a negative clearance",
            self.steps, self.collisions
        )?;
        if let Some((t, pair)) = self.first_collision {
            writeln!(f, "first collision: {pair} at t = {t:.4} s")?;
        }
        if let Some((pair, m)) = self.global_minimum() {
            writeln!(f, "smallest clearance: {pair}: {}", Shown(&m))?;
        }
        for record in &self.records {
            match &record.minimum {
                Some(m) => writeln!(f, "  {}: {}", record.pair, Shown(m))?,
                None => writeln!(f, "  {}: not recorded", record.pair)?,
            }
        }
        Ok(())
    }
}

/// A minimum as the summary shows it.
struct Shown<'a>(&'a Minimum);

impl fmt::Display for Shown<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let m = self.0;
        let bound = if m.exact { "" } else { ">= " };
        write!(f, "{bound}{:.4} m at t = {:.4} s", m.clearance, m.time)
    }
}

/// An ellipsoid with what the lower bound needs precomputed.
#[derive(Debug, Clone, Copy)]
struct Shape {
    ellipsoid: Ellipsoid,
    inverse_axes: Vector3<f64>,
    a_min: f64,
    a_max: f64,
}

impl Shape {
    fn new(ellipsoid: &Ellipsoid) -> Self {
        let a = ellipsoid.semi_axes();
        Shape {
            ellipsoid: *ellipsoid,
            inverse_axes: a.map(|a_i| 1.0 / a_i),
            a_min: a.min(),
            a_max: a.max(),
        }
    }
}

/// A sphere (centre, radius) against an ellipsoid.
struct EllipsoidPair<'a> {
    shape: &'a Shape,
    centre: &'a Vector3<f64>,
    radius: f64,
}

impl EllipsoidPair<'_> {
    /// The cheap lower bound L − r of the clearance (module documentation); −∞ when the centre is inside.
    fn lower_bound(&self) -> f64 {
        let shape = self.shape;
        let x = shape.ellipsoid.to_local(self.centre);
        let k2 = x.component_mul(&shape.inverse_axes).norm_squared();
        if k2 >= 1.0 {
            (shape.a_min * (k2.sqrt() - 1.0)).max(x.norm() - shape.a_max) - self.radius
        } else {
            f64::NEG_INFINITY
        }
    }

    /// One step of the pair: updates `record` and returns the clearance, exact, or the lower bound when that
    /// is ≥ 0 and cannot set an exact minimum below `exact_below`.
    fn step(
        &self,
        record: &mut PairRecord,
        t: f64,
        exact_below: f64,
        exact_evaluations: &mut u64,
    ) -> f64 {
        let bound = self.lower_bound();
        let running = record.minimum.map_or(f64::INFINITY, |m| m.clearance);
        if bound >= 0.0 && bound >= running.min(exact_below) {
            update(record, bound, t, false);
            return bound;
        }
        *exact_evaluations += 1;
        let clearance =
            exact_distance(&self.shape.ellipsoid, self.centre).signed_distance - self.radius;
        update(record, clearance, t, true);
        clearance
    }
}

/// Lowers `record`'s minimum to `clearance` if it is smaller.
fn update(record: &mut PairRecord, clearance: f64, time: f64, exact: bool) {
    if record.minimum.is_none_or(|m| clearance < m.clearance) {
        record.minimum = Some(Minimum {
            clearance,
            time,
            exact,
        });
    }
}
