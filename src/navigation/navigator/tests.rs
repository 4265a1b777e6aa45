//! The navigator's internals checked directly: the closed-form derivatives of h, and the factor families.

use nalgebra::{Const, Matrix3, Rotation3, SVector, U1, Vector3};
use num_dual::{Derivative, Dual2Vec};

use super::{NQ, Navigator};
use crate::autodiff::scalar::{mat_vec_const, sub_const};
use crate::navigation::scene::{Ball, EllipsoidShape, FactorScales, JointTerm, NavScene, PerMode};
use crate::robot::Robot;
use crate::surface::{Ellipsoid, newton_foot};

type X = Dual2Vec<f64, Const<3>>;

fn robot() -> Robot {
    Robot::from_toml_str(crate::robot::generated::ROBOT_TOML).unwrap()
}

fn scene(surface: EllipsoidShape) -> NavScene {
    NavScene {
        surface,
        delta: 0.02,
        eps_perp: 0.005,
        workspace_center: Vector3::zeros(),
        workspace_radius: 1.0,
        obstacles: vec![],
        bad_regions: vec![Ball {
            center: Vector3::new(0.3, 0.1, 0.2),
            radius: 0.05,
        }],
        scales: FactorScales {
            obstacle: 1.0,
            surface: 1.0,
            bad_region: 1.0,
            joint_limit: 0.5,
            wrist: 0.1,
            elbow: 0.01,
            shoulder: 0.01,
        },
        target_approach_position: Vector3::zeros(),
        target_approach_rotation: Matrix3::identity(),
        target_surface_position: Vector3::zeros(),
        target_surface_rotation: Matrix3::identity(),
        tracking_rotation: Matrix3::identity(),
        weight_orientation: 0.3,
        weight_normal: 1.0,
        kappa: PerMode::all(4.0),
        gain: PerMode::all(10.0),
        epsilon_tracking: 0.01,
        joint: JointTerm::default(),
    }
}

/// p as second-order duals over its own three coordinates.
fn seeded(p: &Vector3<f64>) -> [X; 3] {
    std::array::from_fn(|i| {
        X::new(
            p[i],
            Derivative::derivative_generic(U1, Const::<3>, i),
            Derivative::none(),
        )
    })
}

/// (value, gradient, Hessian) of a second-order dual.
fn parts(h: &X) -> (f64, Vector3<f64>, Matrix3<f64>) {
    (
        h.re,
        h.v1.unwrap_generic(U1, Const::<3>).transpose(),
        h.v2.unwrap_generic(Const::<3>, Const::<3>),
    )
}

#[test]
fn closed_form_h_derivatives_equal_the_unrolled_newton_ones_in_the_belt() {
    // A rotated, shifted ellipsoid; points g(s) + λN(s) across the belt, the extreme curvatures included.
    let rpy = Vector3::new(0.3, -0.5, 1.2);
    let surface = Ellipsoid::new(
        Vector3::new(0.1, -0.2, 0.3),
        Vector3::new(0.5, 0.3, 0.2),
        rpy,
        1e3,
    )
    .unwrap();
    let shape = EllipsoidShape {
        center: surface.centre(),
        axes: surface.semi_axes(),
        rotation: surface.rotation(),
    };
    let navigator = Navigator::new(&robot(), &scene(shape)).unwrap();
    let (mut worst_grad, mut worst_hessian) = (0.0_f64, 0.0_f64);
    for k in 0..16 {
        for j in 0..=8 {
            let (s1, s2) = (
                f64::from(k) * std::f64::consts::PI / 8.0,
                f64::from(j) * std::f64::consts::PI / 8.0 - std::f64::consts::FRAC_PI_2,
            );
            for lambda in [-0.025, -0.01, 0.0, 0.015] {
                let p = surface.offset_point(s1, s2, lambda);
                let (h, grad, hessian) = parts(&navigator.belt_h(&seeded(&p)));
                // The same h with the derivatives of the five Newton steps.
                let local = mat_vec_const(
                    &navigator.surface_to_local,
                    &sub_const(&seeded(&p), &navigator.surface_center),
                );
                let newton = newton_foot(&navigator.surface_axes, local).distance + 0.02 + 0.005;
                let (h_newton, grad_newton, hessian_newton) = parts(&newton);
                // num-dual divides as a·(1/b): the real parts round differently from f64's a/b.
                assert!((h - h_newton).abs() < 1e-16);
                assert!((h - (lambda + 0.025)).abs() < 1e-15);
                // ∇h is the unit normal at the foot point.
                assert!((grad - surface.normal(s1, s2)).amax() < 1e-12);
                worst_grad = worst_grad.max((grad - grad_newton).amax());
                worst_hessian = worst_hessian
                    .max((hessian - hessian_newton).amax() / hessian_newton.amax().max(1.0));
                assert!((hessian - hessian.transpose()).amax() < 1e-12);
            }
        }
    }
    eprintln!(
        "closed form vs unrolled Newton: ∇h within {worst_grad:.1e}, ∇²h within {worst_hessian:.1e}"
    );
    assert!(worst_grad < 1e-14, "{worst_grad:e}");
    assert!(worst_hessian < 1e-11, "{worst_hessian:e}");
}

#[test]
fn the_surface_factor_ignores_the_end_effector_and_bad_regions_only_see_it() {
    // A surface far from every robot sphere: its factor is 1 to rounding wherever the end effector is.
    let far = EllipsoidShape {
        center: Vector3::new(5.0, 5.0, 5.0),
        axes: Vector3::new(0.5, 0.3, 0.2),
        rotation: *Rotation3::from_euler_angles(0.1, 0.2, 0.3).matrix(),
    };
    let navigator = Navigator::new(&robot(), &scene(far)).unwrap();
    let q = SVector::<f64, NQ>::from([0.3, 1.0, -2.0, 0.5, 0.8, 0.1]);
    let factors = navigator.factors(&q);
    assert_eq!(factors.surface, 1.0);
    let p = navigator.belt_distance(&q).p;
    let u = ((p - Vector3::new(0.3, 0.1, 0.2)).norm_squared() / 0.05_f64.powi(2)) - 1.0;
    assert!((factors.bad_regions - u.tanh()).abs() < 1e-15);
}

#[test]
fn a_robot_with_general_joints_needs_a_singularity_table() {
    // The PUMA written as general joints navigates with its `[singularities]` table, and is refused
    // without it: no DH table to read the closed forms from (docs/singularities.md).
    let text = include_str!("../../../tests/data/puma560_joints.toml");
    let shape = EllipsoidShape {
        center: Vector3::new(0.5, 0.0, 0.2),
        axes: Vector3::new(0.3, 0.2, 0.1),
        rotation: Matrix3::identity(),
    };
    let with_table = Robot::from_toml_str(text).unwrap();
    assert!(with_table.singularities.is_some());
    assert!(Navigator::new(&with_table, &scene(shape)).is_ok());
    let start = text.find("\n[singularities]").expect("the table");
    let without = Robot::from_toml_str(&text[..start]).unwrap();
    let message = Navigator::new(&without, &scene(shape))
        .err()
        .unwrap()
        .to_string();
    assert!(
        message.contains("needs a [singularities] table"),
        "{message}"
    );
    assert!(Navigator::new(&robot(), &scene(shape)).is_ok());
}
