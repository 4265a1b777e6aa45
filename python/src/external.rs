//! What a plant outside the library needs from it (`surfnav.mujoco`): the scene and the plant's robot of a
//! scenario as plain data (`plant_description`), by the library's own code (the scenario's frames, its
//! `[disturbances.model_error]`'s plant robot, its `[disturbances.contact]`).

use nalgebra::Matrix3;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use surfnav::robot::Robot;
use surfnav::surface::Ellipsoid;

use crate::arrays::matrix_array;
use crate::scenario::Scenario;

fn ellipsoid<'py>(py: Python<'py>, e: &Ellipsoid) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("centre", PyArray1::from_slice(py, e.centre().as_slice()))?;
    d.set_item(
        "semi_axes",
        PyArray1::from_slice(py, e.semi_axes().as_slice()),
    )?;
    d.set_item("rotation", matrix_array(py, &e.rotation())?)?;
    Ok(d)
}

/// A robot file's values as a `dict` of its keys (links' DH or general-joint fields, inertias, the
/// armature G²·Jm per joint, limits, spheres, tool, gravity).
fn robot_dict<'py>(py: Python<'py>, robot: &Robot) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", &robot.name)?;
    d.set_item("gravity", robot.gravity.to_vec())?;
    d.set_item("armature", robot.armature)?;
    let tool = PyDict::new(py);
    tool.set_item("translation", robot.tool.translation.to_vec())?;
    tool.set_item("rpy", robot.tool.rpy.to_vec())?;
    d.set_item("tool", tool)?;
    let links = PyList::empty(py);
    for link in &robot.links {
        let l = PyDict::new(py);
        l.set_item("dh", link.is_dh())?;
        l.set_item("a", link.a)?;
        l.set_item("d", link.d)?;
        l.set_item("alpha", link.alpha)?;
        l.set_item("offset", link.offset)?;
        l.set_item("origin_xyz", link.origin_xyz.map(|v| v.to_vec()))?;
        l.set_item("origin_rpy", link.origin_rpy.map(|v| v.to_vec()))?;
        l.set_item("axis", link.axis.map(|v| v.to_vec()))?;
        l.set_item("mass", link.mass)?;
        l.set_item("com", link.com.to_vec())?;
        let inertia: Matrix3<f64> = link.inertia_matrix();
        l.set_item("inertia", matrix_array(py, &inertia)?)?;
        l.set_item(
            "armature",
            if robot.armature {
                link.armature_inertia()
            } else {
                0.0
            },
        )?;
        l.set_item("q_limits", link.q_limits.to_vec())?;
        l.set_item("qd_max", link.qd_max)?;
        l.set_item("tau_max", link.tau_max)?;
        links.append(l)?;
    }
    d.set_item("links", links)?;
    let spheres = PyList::empty(py);
    for s in &robot.spheres {
        let sd = PyDict::new(py);
        sd.set_item("link", s.link)?;
        sd.set_item("center", s.center.to_vec())?;
        sd.set_item("radius", s.radius)?;
        spheres.append(sd)?;
    }
    d.set_item("spheres", spheres)?;
    Ok(d)
}

/// What a plant of the scenario needs, as plain data in the robot's base frame (``dict``): ``robot``, the
/// plant's robot (the robot file's values, with ``[disturbances.model_error]``'s masses and inertias if
/// the scenario has one; ``links[i]["inertia"]`` the 3×3 tensor about the centre of mass in link frame i,
/// ``armature`` G²·Jm or 0); ``controller_robot``, the robot file as the controller has it; ``surface``
/// (``centre``, ``semi_axes``, ``rotation`` local → base, ``stiffness`` K_e the controller believes,
/// ``plant_stiffness`` with ``stiffness_scale``, ``damping`` N·s/m and ``friction`` μ of
/// ``[disturbances.contact]``, 0 without it); ``obstacles`` (ellipsoids as the surface); ``bad_regions``
/// (``centre``, ``radius``); ``q0`` (rad); ``rate_hz``; ``substeps``; ``base`` (world ← base, ``(4, 4)``);
/// ``name``.
#[pyfunction]
#[pyo3(signature = (scenario = None, *, dir = None))]
pub(crate) fn plant_description<'py>(
    py: Python<'py>,
    scenario: Option<&Bound<'py, PyAny>>,
    dir: Option<std::path::PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let resolved = Scenario::resolve(scenario, dir)?;
    let s = &resolved.scenario;
    let d = PyDict::new(py);
    d.set_item("name", &s.name)?;
    let plant = match &s.disturbances.model_error {
        Some(e) => e.plant_robot(&s.robot),
        None => s.robot.clone(),
    };
    d.set_item("robot", robot_dict(py, &plant)?)?;
    d.set_item("controller_robot", robot_dict(py, &s.robot)?)?;
    let surface = ellipsoid(py, &s.surface)?;
    let contact = s.disturbances.contact;
    surface.set_item("stiffness", s.surface.stiffness())?;
    surface.set_item(
        "plant_stiffness",
        contact.map_or(1.0, |c| c.stiffness_scale) * s.surface.stiffness(),
    )?;
    surface.set_item("damping", contact.map_or(0.0, |c| c.damping))?;
    surface.set_item("friction", contact.map_or(0.0, |c| c.friction))?;
    d.set_item("surface", surface)?;
    let obstacles = PyList::empty(py);
    for o in &s.obstacles {
        obstacles.append(ellipsoid(py, o)?)?;
    }
    d.set_item("obstacles", obstacles)?;
    let regions = PyList::empty(py);
    for b in &s.bad_regions {
        let r = PyDict::new(py);
        r.set_item("centre", PyArray1::from_slice(py, b.centre.as_slice()))?;
        r.set_item("radius", b.radius)?;
        regions.append(r)?;
    }
    d.set_item("bad_regions", regions)?;
    d.set_item("q0", PyArray1::from_slice(py, s.q0.q.as_slice()))?;
    d.set_item("rate_hz", s.control.rate_hz)?;
    d.set_item("substeps", s.control.substeps)?;
    d.set_item("base", matrix_array(py, &s.base.to_homogeneous())?)?;
    Ok(d)
}
