//! `surfnav.generated`: the functions of `surfnav-generated` on NumPy arrays, each over one configuration
//! or vectorised over a batch.
//!
//! Every input is one row `(K,)` or a batch `(N, K)` of finite float64 values; the one-row inputs are
//! broadcast over the batch. An output is a float (a 1×1 output of one row), `(L,)` or a matrix `(R, C)`,
//! with a leading axis N for a batch; matrices are row-major (NumPy's default), transposed from the
//! column-major arrays of the Rust functions. A function with several outputs returns a `dict` by the
//! Rust output struct's field names. Every length and unit is the generated function's (its doc, in
//! generated/src/); `params` is a scenario's parameter vector (`surfnav.Scenario(...).params`, layout
//! `PARAMS`), and everything is in the robot's base frame.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PySlice};
use surfnav_generated as g;
use surfnav_generated::puma560_params as layout;

use crate::arrays::{Input, Output, Rows, batch};

/// One generated function with one array output, returned as it is.
macro_rules! single_output {
    ($(#[doc = $doc:literal])* $name:ident ($($arg:ident: $len:literal),+) -> $out:literal) => {
        $(#[doc = $doc])*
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

/// One generated function with an output struct, returned as a dict of its fields.
macro_rules! struct_output {
    (
        $(#[doc = $doc:literal])*
        $name:ident ($($arg:ident: $len:literal),+) -> { $($field:ident: $flen:literal),+ }
    ) => {
        $(#[doc = $doc])*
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
}

single_output! {
    /// End-effector pose T(q): homogeneous ``(4, 4)``, rotation and translation (m) in the base frame.
    /// ``q``: joint angles, rad, ``(6,)`` or ``(N, 6)``.
    puma560_fk(q: 6) -> 16
}

single_output! {
    /// Geometric Jacobian J(q) of the end effector in the base frame, rows [v; ω], ``(6, 6)`` (rows 1–3
    /// m/rad, rows 4–6 dimensionless). ``q``: rad.
    puma560_jacobian(q: 6) -> 36
}

single_output! {
    /// Inertia matrix B(q), kg·m², with the motor armature on its diagonal, ``(6, 6)``. ``q``: rad.
    puma560_inertia(q: 6) -> 36
}

single_output! {
    /// Coriolis and centrifugal torques C(q, q̇)q̇, N·m, ``(6,)``. ``q``: rad, ``qd``: rad/s.
    puma560_coriolis(q: 6, qd: 6) -> 6
}

single_output! {
    /// Gravity torques g(q), N·m, ``(6,)``. ``q``: rad.
    puma560_gravity(q: 6) -> 6
}

single_output! {
    /// Inverse dynamics τ = B(q)q̈ + C(q, q̇)q̇ + g(q), N·m, ``(6,)``. ``q``: rad, ``qd``: rad/s,
    /// ``qdd``: rad/s².
    puma560_inverse_dynamics(q: 6, qd: 6, qdd: 6) -> 6
}

struct_output! {
    /// Everything one step of the control law needs, with shared subexpressions: ``b`` (B(q), kg·m²,
    /// ``(6, 6)``), ``c`` (C(q, q̇)q̇, N·m, ``(6,)``), ``g`` (g(q), N·m, ``(6,)``), ``t_ee`` (end-effector
    /// pose, ``(4, 4)``, m, base frame), ``j`` (Jacobian, rows [v; ω], ``(6, 6)``). ``q``: rad, ``qd``:
    /// rad/s.
    puma560_dynamics_set(q: 6, qd: 6) -> { b: 36, c: 6, g: 6, t_ee: 16, j: 36 }
}

struct_output! {
    /// The poses of DH frames 1–6, ``t1`` … ``t6``, and of the end effector, ``t_ee``: each homogeneous
    /// ``(4, 4)``, m, base frame. ``q``: rad.
    puma560_frames(q: 6) -> { t1: 16, t2: 16, t3: 16, t4: 16, t5: 16, t6: 16, t_ee: 16 }
}

struct_output! {
    /// The belt distance ``h`` at the end effector (m: 0 on β, δ on g′, 2δ on γ) and the end-effector
    /// position ``p`` (m, base frame, ``(3,)``). ``q``: rad, ``params``: ``(172,)``.
    puma560_belt_distance(q: 6, params: 172) -> { h: 1, p: 3 }
}

struct_output! {
    /// Each family's product of β factors (``beta_obstacles``, ``beta_surface``, ``beta_bad_regions``,
    /// ``beta_singular``, ``beta_joint_limits``; 1 far away, 0 on contact), ``beta_0`` (the workspace of
    /// mode Φ), ``beta_perp`` (the belt of modes B and tracking) and ``h`` (m). ``q``: rad, ``params``:
    /// ``(172,)``.
    puma560_nav_factors(q: 6, params: 172) -> {
        beta_obstacles: 1, beta_surface: 1, beta_bad_regions: 1, beta_singular: 1,
        beta_joint_limits: 1, beta_0: 1, beta_perp: 1, h: 1
    }
}

struct_output! {
    /// Mode Φ: the navigation function ``phi`` ∈ [0, 1) (0 at the target), its gradient ``grad`` (1/rad,
    /// ``(6,)``), the field ``f`` (rad/s), ``df_dq_qd`` = (∂f/∂q)q̇ (rad/s²) and ``h`` (m). ``q``: rad,
    /// ``qd``: rad/s, ``f_t``: the dissipative term F_T (``(6,)``; zeros outside I′), ``params``:
    /// ``(172,)``.
    puma560_nav_approach(q: 6, qd: 6, f_t: 6, params: 172) -> {
        phi: 1, grad: 6, f: 6, df_dq_qd: 6, h: 1
    }
}

struct_output! {
    /// Mode B: ``phi``, ``grad`` (1/rad), ``f`` (rad/s), ``df_dq_qd`` (rad/s²) and ``h`` (m) of φ_B, as
    /// ``puma560_nav_approach``.
    puma560_nav_surface(q: 6, qd: 6, f_t: 6, params: 172) -> {
        phi: 1, grad: 6, f: 6, df_dq_qd: 6, h: 1
    }
}

struct_output! {
    /// Tracking: ``phi``, ``grad`` (1/rad), ``phi_t`` (∂φ_tr/∂t, 1/s), ``f`` (rad/s), ``df_dq_qd`` and
    /// ``df_dt`` (rad/s²) and ``h`` (m) of φ_tr along the reference ``p_d`` (m, base frame), its velocity
    /// ``v_d`` (m/s) and acceleration ``a_d`` (m/s²), each ``(3,)``.
    puma560_nav_tracking(q: 6, qd: 6, f_t: 6, params: 172, p_d: 3, v_d: 3, a_d: 3) -> {
        phi: 1, grad: 6, phi_t: 1, f: 6, df_dq_qd: 6, df_dt: 6, h: 1
    }
}

single_output! {
    /// The Hessian ∇²φ_Φ of mode Φ's navigation function, 1/rad², ``(6, 6)``, symmetric.
    puma560_nav_approach_hessian(q: 6, params: 172) -> 36
}

single_output! {
    /// The Hessian ∇²φ_B of mode B's navigation function, 1/rad², ``(6, 6)``, symmetric.
    puma560_nav_surface_hessian(q: 6, params: 172) -> 36
}

single_output! {
    /// The Hessian ∇²φ_tr of the tracking navigation function at the reference ``p_d`` (m, base frame),
    /// 1/rad², ``(6, 6)``, symmetric.
    puma560_nav_tracking_hessian(q: 6, params: 172, p_d: 3) -> 36
}

/// `PARAMS`: where each block of the parameter vector sits, a `slice` by name; the slotted blocks
/// (`obstacle`, `bad_region`) as a dict of `offset`, `slots`, `stride` and their fields' slices within a
/// record (record k's field F is at `offset + k * stride + F`).
fn params_layout(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let slice = |r: std::ops::Range<usize>| PySlice::new(py, r.start as isize, r.end as isize, 1);
    let d = PyDict::new(py);
    let plain = [
        ("surface_center", layout::SURFACE_CENTER),
        ("surface_axes", layout::SURFACE_AXES),
        ("surface_rotation", layout::SURFACE_ROTATION),
        ("delta", layout::DELTA),
        ("eps_perp", layout::EPS_PERP),
        ("workspace_center", layout::WORKSPACE_CENTER),
        ("workspace_radius", layout::WORKSPACE_RADIUS),
        ("scale_obstacle", layout::SCALE_OBSTACLE),
        ("scale_surface", layout::SCALE_SURFACE),
        ("scale_bad_region", layout::SCALE_BAD_REGION),
        ("scale_joint_limit", layout::SCALE_JOINT_LIMIT),
        ("scale_wrist", layout::SCALE_WRIST),
        ("scale_elbow", layout::SCALE_ELBOW),
        ("scale_shoulder", layout::SCALE_SHOULDER),
        ("target_approach_position", layout::TARGET_APPROACH_POSITION),
        ("target_approach_rotation", layout::TARGET_APPROACH_ROTATION),
        ("target_surface_position", layout::TARGET_SURFACE_POSITION),
        ("target_surface_rotation", layout::TARGET_SURFACE_ROTATION),
        ("tracking_rotation", layout::TRACKING_ROTATION),
        ("weight_orientation", layout::WEIGHT_ORIENTATION),
        ("weight_normal", layout::WEIGHT_NORMAL),
        ("joint_target", layout::JOINT_TARGET),
        ("weight_joint_approach", layout::WEIGHT_JOINT_APPROACH),
        ("weight_joint_surface", layout::WEIGHT_JOINT_SURFACE),
        ("kappa_approach", layout::KAPPA_APPROACH),
        ("kappa_surface", layout::KAPPA_SURFACE),
        ("kappa_tracking", layout::KAPPA_TRACKING),
        ("gain_approach", layout::GAIN_APPROACH),
        ("gain_surface", layout::GAIN_SURFACE),
        ("gain_tracking", layout::GAIN_TRACKING),
        ("epsilon_tracking", layout::EPSILON_TRACKING),
    ];
    for (name, range) in plain {
        d.set_item(name, slice(range))?;
    }
    let obstacle = PyDict::new(py);
    obstacle.set_item("offset", layout::obstacle::OFFSET)?;
    obstacle.set_item("slots", layout::obstacle::SLOTS)?;
    obstacle.set_item("stride", layout::obstacle::STRIDE)?;
    obstacle.set_item("center", slice(layout::obstacle::CENTER))?;
    obstacle.set_item("axes", slice(layout::obstacle::AXES))?;
    obstacle.set_item("rotation", slice(layout::obstacle::ROTATION))?;
    obstacle.set_item("active", slice(layout::obstacle::ACTIVE))?;
    d.set_item("obstacle", obstacle)?;
    let region = PyDict::new(py);
    region.set_item("offset", layout::bad_region::OFFSET)?;
    region.set_item("slots", layout::bad_region::SLOTS)?;
    region.set_item("stride", layout::bad_region::STRIDE)?;
    region.set_item("center", slice(layout::bad_region::CENTER))?;
    region.set_item("radius", slice(layout::bad_region::RADIUS))?;
    region.set_item("active", slice(layout::bad_region::ACTIVE))?;
    d.set_item("bad_region", region)?;
    Ok(d)
}

/// Fills the submodule `surfnav.generated`.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("NQ", g::PUMA560_NQ)?;
    m.add("NP", g::PUMA560_NP)?;
    m.add("PARAMS", params_layout(m.py())?)?;
    m.add_function(wrap_pyfunction!(puma560_fk, m)?)?;
    m.add_function(wrap_pyfunction!(puma560_jacobian, m)?)?;
    m.add_function(wrap_pyfunction!(puma560_inertia, m)?)?;
    m.add_function(wrap_pyfunction!(puma560_coriolis, m)?)?;
    m.add_function(wrap_pyfunction!(puma560_gravity, m)?)?;
    m.add_function(wrap_pyfunction!(puma560_inverse_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(puma560_dynamics_set, m)?)?;
    m.add_function(wrap_pyfunction!(puma560_frames, m)?)?;
    m.add_function(wrap_pyfunction!(puma560_belt_distance, m)?)?;
    m.add_function(wrap_pyfunction!(puma560_nav_factors, m)?)?;
    m.add_function(wrap_pyfunction!(puma560_nav_approach, m)?)?;
    m.add_function(wrap_pyfunction!(puma560_nav_surface, m)?)?;
    m.add_function(wrap_pyfunction!(puma560_nav_tracking, m)?)?;
    m.add_function(wrap_pyfunction!(puma560_nav_approach_hessian, m)?)?;
    m.add_function(wrap_pyfunction!(puma560_nav_surface_hessian, m)?)?;
    m.add_function(wrap_pyfunction!(puma560_nav_tracking_hessian, m)?)?;
    Ok(())
}
