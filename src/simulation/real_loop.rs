//! The real arm's loop between the controller and the plant ([`crate::simulation`], "The real loop"): the
//! reading the controller gets is the plant's state `measurement_delay` periods ago, the torque the plant
//! gets is the one commanded `actuation_delay` periods ago, and a lost period's reading does not arrive.

use std::collections::VecDeque;

use nalgebra::SVector;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

use crate::robot::generated::NQ;
use crate::scenario::{LostMeasurements, RealLoop};

/// What the sensors read at one period's start: q, q̇ and the wrench.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Reading {
    pub(super) q: SVector<f64, NQ>,
    pub(super) qd: SVector<f64, NQ>,
    pub(super) wrench: SVector<f64, 6>,
}

/// The delay lines and the loss generator of one run.
#[derive(Debug)]
pub(super) struct LoopLine {
    /// The readings of the last `measurement_delay` periods, oldest first.
    readings: VecDeque<Reading>,
    /// The torques commanded over the last `actuation_delay` periods, oldest first (empty before the first
    /// command).
    torques: VecDeque<SVector<f64, NQ>>,
    actuation_delay: usize,
    lost: Option<(LostMeasurements, Pcg64)>,
    /// Periods still to lose in the current burst.
    burst_left: usize,
}

impl LoopLine {
    /// The lines of `real_loop`, the arm at rest in `initial` before t = 0 (so the first delayed readings
    /// are the initial state, which it was in).
    pub(super) fn new(real_loop: &RealLoop, initial: Reading) -> Self {
        LoopLine {
            readings: VecDeque::from(vec![initial; real_loop.measurement_delay]),
            torques: VecDeque::with_capacity(real_loop.actuation_delay + 1),
            actuation_delay: real_loop.actuation_delay,
            lost: real_loop.lost.map(|l| (l, Pcg64::seed_from_u64(l.seed))),
            burst_left: 0,
        }
    }

    /// Takes the plant's reading `now` at a period's start; returns what reaches the controller: the
    /// reading of `measurement_delay` periods ago, or `None` if this period's reading is lost.
    pub(super) fn measure(&mut self, now: Reading) -> Option<Reading> {
        self.readings.push_back(now);
        let delayed = self
            .readings
            .pop_front()
            .expect("the line holds delay + 1 readings");
        let lost = match &mut self.lost {
            None => false,
            Some((l, rng)) => {
                // One draw per period, lost or not, so that a burst does not shift the later ones.
                let starts = rng.random::<f64>() < l.probability;
                if self.burst_left == 0 && starts {
                    self.burst_left = l.burst;
                }
                if self.burst_left > 0 {
                    self.burst_left -= 1;
                    true
                } else {
                    false
                }
            }
        };
        (!lost).then_some(delayed)
    }

    /// Takes the torque `commanded` this period; returns the one the drives apply: the command of
    /// `actuation_delay` periods ago (before the first commands reach them, the first command: the drives
    /// hold what they were first told).
    pub(super) fn actuate(&mut self, commanded: SVector<f64, NQ>) -> SVector<f64, NQ> {
        if self.actuation_delay == 0 {
            return commanded;
        }
        if self.torques.is_empty() {
            self.torques
                .extend(std::iter::repeat_n(commanded, self.actuation_delay));
        }
        self.torques.push_back(commanded);
        self.torques
            .pop_front()
            .expect("the line holds delay + 1 torques")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::JointLosses;

    fn reading(k: usize) -> Reading {
        Reading {
            q: SVector::repeat(k as f64),
            qd: SVector::repeat(-(k as f64)),
            wrench: SVector::repeat(0.5 * k as f64),
        }
    }

    fn real_loop(measurement: usize, actuation: usize, lost: Option<LostMeasurements>) -> RealLoop {
        RealLoop {
            measurement_delay: measurement,
            actuation_delay: actuation,
            joints: JointLosses::NONE,
            lost,
        }
    }

    #[test]
    fn a_delayed_reading_is_the_one_of_that_many_periods_ago() {
        for d in [0, 1, 2, 4] {
            let mut line = LoopLine::new(&real_loop(d, 0, None), reading(0));
            for k in 0..20 {
                let got = line.measure(reading(k)).unwrap();
                assert_eq!(got, reading(k.saturating_sub(d)), "delay {d}, period {k}");
            }
        }
    }

    #[test]
    fn a_delayed_torque_is_the_command_of_that_many_periods_ago() {
        for d in [0, 1, 3] {
            let mut line = LoopLine::new(&real_loop(0, d, None), reading(0));
            for k in 0..10_usize {
                let applied = line.actuate(SVector::repeat(k as f64));
                assert_eq!(
                    applied,
                    SVector::<f64, NQ>::repeat(k.saturating_sub(d) as f64)
                );
            }
        }
    }

    #[test]
    fn losses_come_in_bursts_at_the_given_rate() {
        let lost = LostMeasurements {
            seed: 5,
            probability: 0.01,
            burst: 3,
        };
        let mut line = LoopLine::new(&real_loop(0, 0, Some(lost)), reading(0));
        let arrived: Vec<bool> = (0..100_000)
            .map(|k| line.measure(reading(k)).is_some())
            .collect();
        let mut runs = Vec::new();
        let mut run = 0;
        for &a in &arrived {
            if a {
                if run > 0 {
                    runs.push(run);
                }
                run = 0;
            } else {
                run += 1;
            }
        }
        // Every run of lost periods is whole bursts (bursts may follow one another).
        assert!(runs.iter().all(|r| r % 3 == 0), "{runs:?}");
        // A burst starts in a period not lost with probability p: about p/(1 + 3p)·10⁵ ≈ 971 bursts.
        let bursts: usize = runs.iter().map(|r| r / 3).sum();
        assert!((850..1100).contains(&bursts), "{bursts} bursts");
    }
}
