//! The functions one control period evaluates, behind one trait of the generated crate
//! ([`ControlFunctions`]), so that the same switched controller runs on any generated robot (its unit
//! type in `surfnav-generated`, what a user links), on the hand-written nalgebra version
//! (`HandWritten`, with `std`, the reference the generated code is checked and benchmarked against), and on
//! CasADi's own C code (the bench-only crate `surfnav-casadi-c`, feature `casadi-c`).
//!
//! The trait takes the robot's dimensions as const generics, `ControlFunctions<NQ, NP>` (joints, length
//! of the parameter vector), and names through `ControlFunctions::Robot` the generated robot whose
//! parameter layout ([`ParamLayout`]) the functions read. The outputs are arrays, matrices as arrays of
//! columns; the helpers below turn them into nalgebra's static matrices without a copy of their layout.

use nalgebra::{ArrayStorage, Matrix3, SMatrix, Vector3};

pub use surfnav_generated::traits::{
    BeltDistance, DynamicsSet, DynamicsView, Frames, NavFactors, NavField, Slots, TrackingField,
};
pub use surfnav_generated::{ControlFunctions, GeneratedDynamics, GeneratedRobot, ParamLayout};

/// A matrix of the generated functions' outputs (an array of columns) as a nalgebra matrix.
#[inline]
pub fn matrix<const R: usize, const C: usize>(columns: [[f64; R]; C]) -> SMatrix<f64, R, C> {
    SMatrix::from_data(ArrayStorage(columns))
}

/// A nalgebra matrix as the generated functions' outputs hold it (an array of columns).
#[inline]
pub fn matrix_columns<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> [[f64; R]; C] {
    m.data.0
}

/// The position and the rotation of a homogeneous 4×4 pose of the generated functions, column-major
/// (16 numbers: `DynamicsView::t_ee`, or `as_flattened` of an array of columns).
#[inline]
pub fn pose_parts(t: &[f64]) -> (Vector3<f64>, Matrix3<f64>) {
    #[rustfmt::skip]
    let rotation = Matrix3::new(
        t[0], t[4], t[8],
        t[1], t[5], t[9],
        t[2], t[6], t[10],
    );
    (Vector3::new(t[12], t[13], t[14]), rotation)
}
