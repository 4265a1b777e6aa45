//! [`PlantDynamics`]: what the plant needs from a robot model at one state, with two implementations, the
//! generated robot ([`GeneratedModel`], the fast nominal plant) and the hand-written [`SerialArm`] (any
//! robot file, so a plant whose masses differ from the controller's model is a `SerialArm` built from a
//! perturbed [`Robot`]).

use nalgebra::{IsometryMatrix3, Rotation3, SMatrix, SVector, Translation3, Vector3};
use surfnav_generated::GeneratedRobot;

use crate::control::{DynamicsView, pose_parts};
use crate::robot::Robot;
use crate::robot::arm::SerialArm;
use crate::robot::registry::is_generated;

/// The terms of the paper's eq. (1), B(q)q̈ + C(q, q̇) + g(q) + Jᵀ(q)F = τ, at one state, and the end
/// effector's position, which the contact spring needs: everything the plant's right-hand side uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicsTerms<const N: usize> {
    /// Inertia matrix B(q), kg·m², symmetric positive definite (with the armature when the model has it).
    pub inertia: SMatrix<f64, N, N>,
    /// C(q, q̇) + g(q): Coriolis, centrifugal and gravity torques, N·m.
    pub bias: SVector<f64, N>,
    /// End-effector (tool centre point) position in the base frame, m.
    pub ee_position: Vector3<f64>,
    /// Geometric Jacobian of the end effector in the base frame, rows [v; ω].
    pub jacobian: SMatrix<f64, 6, N>,
}

impl<const N: usize> DynamicsTerms<N> {
    /// Forward dynamics, eq. (1) solved for q̈ = B(q)⁻¹·(τ − C(q, q̇) − g(q) − Jᵀ(q)·F), by Cholesky
    /// factorisation of B(q) (as L·D·Lᵀ; the test `cholesky_solve_equals_nalgebra` checks it against
    /// nalgebra's).
    ///
    /// `tau`: joint torques, N·m. `wrench`: F = [force; moment] that the end effector exerts on the
    /// environment (N, N·m), base frame; the environment's reaction on the robot is −F. Returns q̈ (rad/s²),
    /// or `None` when B(q) is not numerically positive definite (a non-finite state).
    pub fn acceleration(
        &self,
        tau: &SVector<f64, N>,
        wrench: &SVector<f64, 6>,
    ) -> Option<SVector<f64, N>> {
        let generalised = tau - self.bias - self.jacobian.tr_mul(wrench);
        cholesky_solve(&self.inertia, &generalised)
    }

    /// The same q̈ for a pure force F = [force; 0] (the contact spring's): Jᵀ(q)·F needs only the linear
    /// rows of the Jacobian.
    pub(crate) fn acceleration_under_force(
        &self,
        tau: &SVector<f64, N>,
        force: &Vector3<f64>,
    ) -> Option<SVector<f64, N>> {
        let generalised = tau - self.bias - self.jacobian.fixed_rows::<3>(0).tr_mul(force);
        cholesky_solve(&self.inertia, &generalised)
    }
}

/// Solves B·x = r for a symmetric positive definite B by the square-root-free Cholesky factorisation
/// B = L·D·Lᵀ (L unit lower triangular, reading B's lower triangle), then forward substitution, scaling and
/// back substitution; `None` unless every pivot of D is positive (so a NaN in B is refused too). Written out
/// for a fixed N so that LLVM unrolls it, and without square roots, whose latency would sit on the critical
/// path. The plant calls it four times per physics step: for the PUMA's 6×6 it takes 63 ns, against 87–204 ns
/// (depending on the build profile's inlining) for nalgebra's general `Cholesky::new` + `solve`.
fn cholesky_solve<const N: usize>(
    b: &SMatrix<f64, N, N>,
    r: &SVector<f64, N>,
) -> Option<SVector<f64, N>> {
    // l[i][j] for j < i; ld[i][j] = l[i][j]·d[j]; inverse[j] = 1/d[j].
    let mut l = [[0.0; N]; N];
    let mut ld = [[0.0; N]; N];
    let mut inverse = [0.0; N];
    for j in 0..N {
        let mut pivot = b[(j, j)];
        for k in 0..j {
            pivot -= l[j][k] * ld[j][k];
        }
        if pivot <= 0.0 || pivot.is_nan() {
            return None;
        }
        inverse[j] = 1.0 / pivot;
        for i in j + 1..N {
            let mut s = b[(i, j)];
            for k in 0..j {
                s -= ld[i][k] * l[j][k];
            }
            ld[i][j] = s;
            l[i][j] = s * inverse[j];
        }
    }
    // L·y = r, z = D⁻¹·y, Lᵀ·x = z.
    let mut x = *r;
    for i in 0..N {
        for k in 0..i {
            x[i] -= l[i][k] * x[k];
        }
    }
    for i in 0..N {
        x[i] *= inverse[i];
    }
    for i in (0..N).rev() {
        for k in i + 1..N {
            x[i] -= l[k][i] * x[k];
        }
    }
    Some(x)
}

/// Poses of every DH frame and of the end effector in the base frame, for the collision monitor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frames<const N: usize> {
    /// Element i is DH frame i+1 (frame 0, the base, is the identity).
    pub links: [IsometryMatrix3<f64>; N],
    /// The last DH frame times the tool transform.
    pub end_effector: IsometryMatrix3<f64>,
}

/// A robot model that the plant integrates: the terms of eq. (1) and the kinematics the contact spring and
/// the collision monitor need. Implementations must not allocate: the plant calls [`terms`](Self::terms) four
/// times per physics step.
pub trait PlantDynamics<const N: usize> {
    /// B(q), C(q, q̇) + g(q), the end-effector position and the Jacobian at (q, q̇) (rad, rad/s).
    fn terms(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> DynamicsTerms<N>;

    /// Poses of the DH frames and of the end effector at q (rad).
    fn frames(&self, q: &SVector<f64, N>) -> Frames<N>;

    /// Forward dynamics of eq. (1) at (q, q̇) under torques τ (N·m) and end-effector wrench F (see
    /// [`DynamicsTerms::acceleration`]); `None` when B(q) is not positive definite.
    fn forward_dynamics(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
        wrench: &SVector<f64, 6>,
    ) -> Option<SVector<f64, N>> {
        self.terms(q, qd).acceleration(tau, wrench)
    }
}

/// A generated robot `R` (its `dynamics_set` and `frames`): one flat, allocation-free call gives B, C, g,
/// the end-effector pose and the Jacobian with shared subexpressions. It bakes in the robot file it was
/// generated from (armature on); [`GeneratedModel::for_robot`] checks that a robot is that file.
#[derive(Debug, Clone, Copy, Default)]
pub struct GeneratedModel<R, const NQ: usize, const NP: usize>(pub R);

impl<R: GeneratedRobot<NQ, NP>, const NQ: usize, const NP: usize> GeneratedModel<R, NQ, NP> {
    /// The generated model of `R`.
    pub fn new() -> Self {
        GeneratedModel(R::default())
    }

    /// The generated model if `robot` is the very file it was generated from (same name and FNV-1a hash), so
    /// that the plant never silently integrates a model other than the one the caller loaded.
    pub fn for_robot(robot: &Robot) -> Option<Self> {
        is_generated::<R, NQ>(robot).then(Self::new)
    }
}

/// A rigid transform from a homogeneous 4×4 of the generated code.
fn isometry(t: &[[f64; 4]; 4]) -> IsometryMatrix3<f64> {
    let (position, rotation) = pose_parts(t.as_flattened());
    IsometryMatrix3::from_parts(
        Translation3::from(position),
        Rotation3::from_matrix_unchecked(rotation),
    )
}

impl<R: GeneratedRobot<NQ, NP>, const NQ: usize, const NP: usize> PlantDynamics<NQ>
    for GeneratedModel<R, NQ, NP>
{
    fn terms(&self, q: &SVector<f64, NQ>, qd: &SVector<f64, NQ>) -> DynamicsTerms<NQ> {
        let mut robot = self.0;
        let out = robot.dynamics_set(&(*q).into(), &(*qd).into());
        DynamicsTerms {
            inertia: SMatrix::from_column_slice(out.b()),
            bias: SVector::from(*out.c()) + SVector::from(*out.g()),
            ee_position: pose_parts(out.t_ee()).0,
            jacobian: SMatrix::from_column_slice(out.j()),
        }
    }

    fn frames(&self, q: &SVector<f64, NQ>) -> Frames<NQ> {
        let out = R::frames(&(*q).into());
        Frames {
            links: out.links.map(|t| isometry(&t)),
            end_effector: isometry(&out.t_ee),
        }
    }
}

/// The hand-written model: CRBA for B, one Newton–Euler pass for C + g, one pass of the chain for the pose
/// and the Jacobian ([`crate::robot::dynamics`], [`crate::robot::kinematics`]).
impl<const N: usize> PlantDynamics<N> for SerialArm<N> {
    fn terms(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> DynamicsTerms<N> {
        let (pose, jacobian) = self.fk_jacobian(q);
        DynamicsTerms {
            inertia: self.crba(q),
            bias: self.nonlinear_effects(q, qd),
            ee_position: pose.translation.vector,
            jacobian,
        }
    }

    fn frames(&self, q: &SVector<f64, N>) -> Frames<N> {
        let links = SerialArm::frames(self, q);
        // Every SerialArm has at least one link (a robot file needs one), so `last` is always Some.
        let last = links
            .last()
            .copied()
            .unwrap_or_else(IsometryMatrix3::identity);
        Frames {
            links,
            end_effector: last * self.tool(),
        }
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Cholesky, SMatrix, SVector};

    use super::cholesky_solve;
    use crate::robot::arm::test_support::{puma, random_q, random_vector, rng};

    #[test]
    fn cholesky_solve_equals_nalgebra() {
        // The PUMA's B(q) (condition number up to ~10⁴ with the armature) and B(q) without it (~10⁵).
        let mut rng = rng();
        for arm in [puma(), puma().with_armature(false)] {
            for _ in 0..200 {
                let b = arm.crba(&random_q(&arm, &mut rng));
                let r = random_vector(10.0, &mut rng);
                let expected = Cholesky::new(b).unwrap().solve(&r);
                let x = cholesky_solve(&b, &r).unwrap();
                assert!(
                    (x - expected).norm() <= 1e-10 * expected.norm(),
                    "{x} vs {expected}"
                );
                assert!((b * x - r).norm() <= 1e-12 * r.norm());
            }
        }
        let r = SVector::<f64, 2>::new(1.0, 2.0);
        let indefinite = SMatrix::<f64, 2, 2>::new(1.0, 2.0, 2.0, 1.0);
        assert_eq!(cholesky_solve(&indefinite, &r), None);
        let nan = SMatrix::<f64, 2, 2>::new(f64::NAN, 0.0, 0.0, 1.0);
        assert_eq!(cholesky_solve(&nan, &r), None);
    }
}
