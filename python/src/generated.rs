//! `surfnav.generated`: the functions of `surfnav-generated` on NumPy arrays, each over one configuration
//! or vectorised over a batch: `<robot>_<function>` for every robot of the generated crate (`ROBOTS`),
//! bound from the crate's own list (`with_flat_functions!`), so a robot added by `make codegen` is here too.
//!
//! Every input is one row `(K,)` or a batch `(N, K)` of finite float64 values; the one-row inputs are
//! broadcast over the batch. An output is a float (a 1×1 output of one row), `(L,)` or a matrix `(R, C)`,
//! with a leading axis N for a batch; matrices are row-major (NumPy's default), transposed from the
//! column-major arrays of the Rust functions. A function with several outputs returns a `dict` by the
//! Rust output struct's field names. Every length and unit is the generated function's (its doc, in
//! generated/src/); `params` is a scenario's parameter vector (`surfnav.Scenario(...).params`, layout
//! `PARAMS` for the PUMA-560, `ROBOTS[name]["params"]` for each robot), and everything is in the robot's base
//! frame.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PySlice};
use surfnav::robot::generated::NQ;
use surfnav_generated as g;
use surfnav_generated::{GeneratedDynamics, ParamLayout};

use crate::arrays::{Input, Output, Rows, batch};

/// One generated function, bound by the shape of its output: one array returned as it is, an output struct
/// as a dict of its fields.
macro_rules! bind_one {
    ($name:ident $doc:literal ($($arg:ident: $len:literal),+) -> { $($field:ident: $flen:literal),+ }) => {
        #[doc = $doc]
        #[pyfunction]
        #[allow(clippy::too_many_arguments)]
        fn $name<'py>(py: Python<'py>, $($arg: &Bound<'py, PyAny>),+) -> PyResult<Bound<'py, PyDict>> {
            $(let $arg = Input::<$len>::new(py, stringify!($arg), $arg)?;)+
            let rows = batch(&[$(&$arg as &dyn Rows),+])?;
            let n = rows.unwrap_or(1);
            $(let mut $field = Output::<$flen>::new(n);)+
            for i in 0..n {
                let out = g::$name($($arg.row(i)),+);
                $($field.push(&out.$field);)+
            }
            let dict = PyDict::new(py);
            $(dict.set_item(stringify!($field), $field.into_py(py, rows)?)?;)+
            Ok(dict)
        }
    };
    ($name:ident $doc:literal ($($arg:ident: $len:literal),+) -> $out:literal) => {
        #[doc = $doc]
        #[pyfunction]
        fn $name<'py>(py: Python<'py>, $($arg: &Bound<'py, PyAny>),+) -> PyResult<Bound<'py, PyAny>> {
            $(let $arg = Input::<$len>::new(py, stringify!($arg), $arg)?;)+
            let rows = batch(&[$(&$arg as &dyn Rows),+])?;
            let n = rows.unwrap_or(1);
            let mut out = Output::<$out>::new(n);
            for i in 0..n {
                out.push(&g::$name($($arg.row(i)),+));
            }
            out.into_py(py, rows)
        }
    };
}

/// Every function `surfnav_generated::with_flat_functions!` lists, bound, and `add_functions` registering
/// them all.
macro_rules! bind_all {
    ($($name:ident $doc:literal $args:tt -> $out:tt;)+) => {
        $(bind_one!($name $doc $args -> $out);)+

        /// Adds every bound function to `m`.
        fn add_functions(m: &Bound<'_, PyModule>) -> PyResult<()> {
            $(m.add_function(wrap_pyfunction!($name, m)?)?;)+
            Ok(())
        }
    };
}

g::with_flat_functions!(bind_all);

/// `PARAMS`: where each block of the parameter vector sits, a `slice` by name; the slotted blocks
/// (`obstacle`, `bad_region`) as a dict of `offset`, `slots`, `stride` and their fields' slices within a
/// record (record k's field F is at `offset + k * stride + F`).
fn params_layout<L: ParamLayout>(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let slice = |r: std::ops::Range<usize>| PySlice::new(py, r.start as isize, r.end as isize, 1);
    let d = PyDict::new(py);
    let plain = [
        ("surface_center", L::SURFACE_CENTER),
        ("surface_axes", L::SURFACE_AXES),
        ("surface_rotation", L::SURFACE_ROTATION),
        ("delta", L::DELTA),
        ("eps_perp", L::EPS_PERP),
        ("workspace_center", L::WORKSPACE_CENTER),
        ("workspace_radius", L::WORKSPACE_RADIUS),
        ("scale_obstacle", L::SCALE_OBSTACLE),
        ("scale_surface", L::SCALE_SURFACE),
        ("scale_bad_region", L::SCALE_BAD_REGION),
        ("scale_joint_limit", L::SCALE_JOINT_LIMIT),
        ("scale_wrist", L::SCALE_WRIST),
        ("scale_elbow", L::SCALE_ELBOW),
        ("scale_shoulder", L::SCALE_SHOULDER),
        ("target_approach_position", L::TARGET_APPROACH_POSITION),
        ("target_approach_rotation", L::TARGET_APPROACH_ROTATION),
        ("target_surface_position", L::TARGET_SURFACE_POSITION),
        ("target_surface_rotation", L::TARGET_SURFACE_ROTATION),
        ("tracking_rotation", L::TRACKING_ROTATION),
        ("weight_orientation", L::WEIGHT_ORIENTATION),
        ("weight_normal", L::WEIGHT_NORMAL),
        ("joint_target", L::JOINT_TARGET),
        ("weight_joint_approach", L::WEIGHT_JOINT_APPROACH),
        ("weight_joint_surface", L::WEIGHT_JOINT_SURFACE),
        ("kappa_approach", L::KAPPA_APPROACH),
        ("kappa_surface", L::KAPPA_SURFACE),
        ("kappa_tracking", L::KAPPA_TRACKING),
        ("gain_approach", L::GAIN_APPROACH),
        ("gain_surface", L::GAIN_SURFACE),
        ("gain_tracking", L::GAIN_TRACKING),
        ("epsilon_tracking", L::EPSILON_TRACKING),
    ];
    for (name, range) in plain {
        d.set_item(name, slice(range))?;
    }
    let obstacle = PyDict::new(py);
    obstacle.set_item("offset", L::OBSTACLE.offset)?;
    obstacle.set_item("slots", L::OBSTACLE.slots)?;
    obstacle.set_item("stride", L::OBSTACLE.stride)?;
    obstacle.set_item("center", slice(L::OBSTACLE_CENTER))?;
    obstacle.set_item("axes", slice(L::OBSTACLE_AXES))?;
    obstacle.set_item("rotation", slice(L::OBSTACLE_ROTATION))?;
    obstacle.set_item("active", slice(L::OBSTACLE_ACTIVE))?;
    d.set_item("obstacle", obstacle)?;
    let region = PyDict::new(py);
    region.set_item("offset", L::BAD_REGION.offset)?;
    region.set_item("slots", L::BAD_REGION.slots)?;
    region.set_item("stride", L::BAD_REGION.stride)?;
    region.set_item("center", slice(L::BAD_REGION_CENTER))?;
    region.set_item("radius", slice(L::BAD_REGION_RADIUS))?;
    region.set_item("active", slice(L::BAD_REGION_ACTIVE))?;
    d.set_item("bad_region", region)?;
    Ok(d)
}

/// `ROBOTS`: every robot with navigation functions (`surfnav_generated::with_navigating_robots!`), by name:
/// its robot `file`, `nq`, `np`, its `params` layout (as `PARAMS`) and the names of its `functions`.
macro_rules! robots {
    ($($robot:ident = $file:literal),+) => {
        fn robots<'py>(m: &Bound<'py, PyModule>) -> PyResult<Bound<'py, PyDict>> {
            let py = m.py();
            let names: Vec<String> = m
                .dict()
                .keys()
                .iter()
                .filter_map(|k| k.extract::<String>().ok())
                .collect();
            let all = PyDict::new(py);
            $(
                let name = <g::$robot as GeneratedDynamics<NQ>>::NAME;
                let prefix = format!("{name}_");
                let mut functions: Vec<&String> =
                    names.iter().filter(|n| n.starts_with(&prefix)).collect();
                functions.sort();
                let robot = PyDict::new(py);
                robot.set_item("file", $file)?;
                robot.set_item("nq", NQ)?;
                robot.set_item("np", <g::$robot as ParamLayout>::LEN)?;
                robot.set_item("params", params_layout::<g::$robot>(py)?)?;
                robot.set_item("functions", functions)?;
                all.set_item(name, robot)?;
            )+
            Ok(all)
        }
    };
}

g::with_navigating_robots!(robots);

/// Fills the submodule `surfnav.generated`: every robot's functions, `ROBOTS`, and the paper's PUMA-560's
/// `NQ`, `NP` and `PARAMS` (the layout of `surfnav.Scenario().params`).
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("NQ", g::PUMA560_NQ)?;
    m.add("NP", g::PUMA560_NP)?;
    m.add("PARAMS", params_layout::<g::Puma560>(m.py())?)?;
    add_functions(m)?;
    m.add("ROBOTS", robots(m)?)?;
    Ok(())
}
