//! `surfnav.model`: the terms of eq. (1) at joint states, as `surfnav model` prints them, for one state
//! or a batch.

use std::path::PathBuf;

use nalgebra::SVector;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use surfnav::robot::Robot;
use surfnav::robot::arm::SerialArm;
use surfnav::robot::model::{Implementation, JointState, ModelTerms, NQ};
use surfnav::robot::registry::Which;

use crate::arrays::{Input, Output, batch, type_name};
use crate::{error, library_error, message_of};

/// The robot `value` names: `None` for the embedded PUMA-560 ([`surfnav::robot::generated::NAME`]), a
/// generated robot's name (`"ur10"`: its robot file as embedded, [`Which`]) or a robot file's path (an
/// existing file wins over a name).
fn robot_of(value: Option<&Bound<'_, PyAny>>) -> PyResult<Robot> {
    let names = || {
        Which::ALL
            .iter()
            .map(|w| format!("\"{}\"", w.name()))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let Some(v) = value.filter(|v| !v.is_none()) else {
        return Robot::embedded().map_err(|e| library_error(&e));
    };
    let path = v.extract::<PathBuf>().map_err(|_| {
        error(format!(
            "robot: expected None, a robot's name ({}) or a robot file's path, got {}",
            names(),
            type_name(v)
        ))
    })?;
    if !path.exists()
        && let Some(which) = path.to_str().and_then(Which::named)
    {
        return which.robot().map_err(|e| library_error(&e));
    }
    match path {
        path if !path.is_file() => Err(error(format!(
            "robot: `{}` is not a known robot ({}) nor a robot file: {}",
            path.display(),
            names(),
            Robot::load(&path)
                .err()
                .map_or_else(|| "not a file".to_owned(), |e| message_of(&e))
        ))),
        path => Robot::load(&path).map_err(|e| library_error(&e)),
    }
}

/// The terms of the robot model, eq. (1) ``B(q)q̈ + C(q, q̇)q̇ + g(q) = τ``, at ``(q, q̇, q̈)`` (rad, rad/s,
/// rad/s²; ``qd`` and ``qdd`` default to zeros), in the robot's own base frame, as ``surfnav model
/// --json`` prints them.
///
/// Each of ``q``, ``qd``, ``qdd`` is one state ``(6,)`` or a batch ``(N, 6)`` (one-row inputs are
/// broadcast). ``robot``: ``None`` (the PUMA-560), a generated robot's name (``"puma560"``, ``"ur3"``,
/// ``"ur5"``, ``"ur10"``: every robot ``make codegen`` built, its file as embedded) or a robot file's path
/// (evaluated by the generated code if it is one of those files, else by the hand-written version). ``rigid``: leave the motor armature G²Jm out of B and τ.
///
/// Returns a ``dict``: ``robot`` (name), ``implementation`` (``"generated"`` or ``"hand-written"``),
/// ``armature`` (bool), ``q``, ``qd``, ``qdd`` as given, ``pose`` (end-effector pose, homogeneous, m,
/// ``(4, 4)``), ``jacobian`` (geometric, rows [v; ω], ``(6, 6)``), ``inertia`` (B(q), kg·m², ``(6, 6)``),
/// ``coriolis`` (C(q, q̇)q̇, N·m, ``(6,)``), ``gravity`` (g(q), N·m, ``(6,)``), ``tau`` (B q̈ + C q̇ + g,
/// N·m, ``(6,)``); each with a leading axis N for a batch.
#[pyfunction]
#[pyo3(signature = (q, qd = None, qdd = None, *, robot = None, rigid = false))]
pub(crate) fn model<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    qd: Option<&Bound<'py, PyAny>>,
    qdd: Option<&Bound<'py, PyAny>>,
    robot: Option<&Bound<'py, PyAny>>,
    rigid: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let optional = |name, value: Option<&Bound<'py, PyAny>>| match value.filter(|v| !v.is_none()) {
        Some(v) => Input::<NQ>::new(py, name, v),
        None => Ok(Input::zeros(name)),
    };
    let q = Input::<NQ>::new(py, "q", q)?;
    let qd = optional("qd", qd)?;
    let qdd = optional("qdd", qdd)?;
    let rows = batch(&[&q, &qd, &qdd])?;
    let robot = robot_of(robot)?;
    let arm = SerialArm::<NQ>::new(&robot).map_err(|e| library_error(&e))?;
    let n = rows.unwrap_or(1);
    let mut pose = Output::<16>::new(n);
    let mut jacobian = Output::<36>::new(n);
    let mut inertia = Output::<36>::new(n);
    let mut coriolis = Output::<NQ>::new(n);
    let mut gravity = Output::<NQ>::new(n);
    let mut tau = Output::<NQ>::new(n);
    let mut implementation = Implementation::Generated;
    for i in 0..n {
        let state = JointState {
            q: SVector::from(*q.row(i)),
            qd: SVector::from(*qd.row(i)),
            qdd: SVector::from(*qdd.row(i)),
        };
        let terms = ModelTerms::evaluate(&robot, &arm, &state, rigid);
        implementation = terms.implementation;
        pose.push(terms.pose.as_slice().try_into().expect("4×4"));
        jacobian.push(terms.jacobian.as_slice().try_into().expect("6×6"));
        inertia.push(terms.inertia.as_slice().try_into().expect("6×6"));
        coriolis.push(&terms.coriolis.into());
        gravity.push(&terms.gravity.into());
        tau.push(&terms.tau.into());
    }
    if n == 0 {
        // No state to evaluate: the implementation `evaluate` would choose (any robot with generated
        // kinematics and dynamics, not only the scenario files' robot).
        let zero = JointState {
            q: SVector::zeros(),
            qd: SVector::zeros(),
            qdd: SVector::zeros(),
        };
        implementation = if surfnav::robot::model::generated_model_terms(&robot, &zero).is_some() {
            Implementation::Generated
        } else {
            Implementation::HandWritten
        };
    }
    let out = PyDict::new(py);
    out.set_item("robot", &robot.name)?;
    out.set_item(
        "implementation",
        match implementation {
            Implementation::Generated => "generated",
            Implementation::HandWritten => "hand-written",
        },
    )?;
    out.set_item("armature", robot.armature && !rigid)?;
    out.set_item("q", q.to_py(py)?)?;
    out.set_item("qd", qd.to_py(py)?)?;
    out.set_item("qdd", qdd.to_py(py)?)?;
    out.set_item("pose", pose.into_py(py, rows)?)?;
    out.set_item("jacobian", jacobian.into_py(py, rows)?)?;
    out.set_item("inertia", inertia.into_py(py, rows)?)?;
    out.set_item("coriolis", coriolis.into_py(py, rows)?)?;
    out.set_item("gravity", gravity.into_py(py, rows)?)?;
    out.set_item("tau", tau.into_py(py, rows)?)?;
    Ok(out)
}
