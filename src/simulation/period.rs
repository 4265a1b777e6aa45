//! One control period of a run as the plant lived it: what the loop records and the run's figures add up.

use nalgebra::{Matrix3, SVector, Vector3};

use crate::control::Status;
use crate::robot::generated::NQ;
use crate::simulation::log::FaultSet;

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
