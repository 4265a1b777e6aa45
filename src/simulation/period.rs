//! One control period of a run as the plant lived it: what the loop records and the run's figures add up.

use nalgebra::{Matrix3, SVector, Vector3};

use crate::control::Status;
use crate::robot::generated::NQ;
use crate::scenario::rpy_of;
use crate::simulation::log::{FaultSet, LogRecord};

/// What one control period was, in the plant's truth (the log's, [`crate::simulation`], "Disturbances").
#[derive(Debug)]
pub(super) struct Period {
    /// The period's start, s.
    pub(super) t: f64,
    /// The plant's q and q̇ at its start.
    pub(super) q: SVector<f64, NQ>,
    pub(super) qd: SVector<f64, NQ>,
    /// The controller's status after its step.
    pub(super) status: Status,
    /// The contact's normal force at its start, N.
    pub(super) normal_force: f64,
    /// The plant's end-effector position, base frame, m.
    pub(super) position_base: Vector3<f64>,
    /// The plant's end-effector position (m), orientation and the controller's reference (m), world frame.
    pub(super) position: Vector3<f64>,
    pub(super) rotation: Matrix3<f64>,
    pub(super) reference: Vector3<f64>,
    /// The torque the plant applied, N·m.
    pub(super) applied: SVector<f64, NQ>,
    /// The measurement's and the law's faults, and the actuators' torque limit.
    pub(super) faults: FaultSet,
    /// The smallest clearance over the period's physics steps, m.
    pub(super) min_clearance: f64,
}

impl Period {
    /// The period's record of the log.
    pub(super) fn record(&self) -> LogRecord {
        LogRecord {
            t: self.t,
            mode: self.status.mode,
            q: self.q.into(),
            qd: self.qd.into(),
            tau: self.applied.into(),
            faults: self.faults,
            position: self.position.into(),
            rpy: rpy_of(&self.rotation),
            reference: self.reference.into(),
            reference_in_bad_region: self.status.reference_in_bad_region,
            normal_force: self.normal_force,
            desired_force: self.status.desired_force,
            lyapunov: self.status.lyapunov,
            min_clearance: self.min_clearance,
        }
    }
}
