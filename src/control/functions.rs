//! The functions one control period evaluates, behind one trait of the generated crate
//! ([`ControlFunctions`]), so that the same switched controller runs on any generated robot (its unit
//! type, e.g. `surfnav_generated::Puma560`, what a user links), on the hand-written nalgebra version
//! (`HandWritten`, with `std`, the reference the generated code is checked and benchmarked against), and on
//! CasADi's own C code (the bench-only crate `surfnav-casadi-c`, feature `casadi-c`).
//!
//! The trait takes the robot's dimensions as const generics, `ControlFunctions<NQ, NP>` (joints, length
//! of the parameter vector), and names through `ControlFunctions::Robot` the generated robot whose
//! parameter layout ([`ParamLayout`]) the functions read. The outputs are arrays, matrices as arrays of
//! columns; the helpers below turn them into nalgebra's static matrices without a copy of their layout.

use nalgebra::{ArrayStorage, Matrix3, SMatrix, SVector, Vector3};

pub use surfnav_generated::traits::{
    BeltDistance, DynamicsSet, Frames, NavFactors, NavField, Slots, TrackingField,
};
pub use surfnav_generated::{ControlFunctions, GeneratedRobot, ParamLayout};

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

/// The position and the rotation of a homogeneous 4×4 pose of the generated functions.
#[inline]
pub fn pose_parts(t: &[[f64; 4]; 4]) -> (Vector3<f64>, Matrix3<f64>) {
    let rotation = Matrix3::from_fn(|r, c| t[c][r]);
    (Vector3::new(t[3][0], t[3][1], t[3][2]), rotation)
}

/// A joint-space vector of the generated functions' outputs as a nalgebra vector.
#[inline]
pub fn vector<const N: usize>(v: [f64; N]) -> SVector<f64, N> {
    SVector::from(v)
}
