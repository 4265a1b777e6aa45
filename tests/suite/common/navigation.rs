//! The navigation checks every robot with generated navigation functions runs, expanded per robot by
//! [`navigation_tests!`]: three independent computations of docs/navigation.md's formulas, compared
//! pairwise — the generated functions, the hand-written ones (src/navigation/, dual numbers through h's
//! Newton steps) and CasADi's own evaluation (the tapes' golden vectors) — then the generated derivatives
//! against central finite differences of the generated values.

use std::cell::Cell;

use surfnav::navigation::params::{NP, NavParams};
use surfnav::navigation::{NavOutput, Navigator, TrackingOutput};
use surfnav::robot::Robot;

thread_local! {
    /// The largest relative difference `agree` has seen in this test, printed by `report`.
    static WORST: Cell<f64> = const { Cell::new(0.0) };
}

/// A parameter vector of the tapes. Every robot uses the PUMA's layout (the UR5's test checks that it
/// shares it), so the generated functions of any robot take it.
pub fn params(v: &[f64]) -> [f64; NP] {
    v.try_into().expect("a parameter vector")
}

/// The hand-written navigator of `robot` in the scene of `p`.
pub fn navigator(robot: &Robot, p: &[f64; NP]) -> Navigator {
    Navigator::new(robot, &NavParams(*p).to_scene()).expect("a valid scene")
}

/// |a − b| ≤ tol·max(1, ‖b‖∞), elementwise, with a message naming what differs.
fn close(tol: f64, what: &str, a: &[f64], b: &[f64]) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    let scale = b.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= tol * scale,
            "{what}[{i}]: {x} vs {y} (scale {scale})"
        );
        WORST.with(|w| w.set(w.get().max((x - y).abs() / scale)));
    }
}

/// Each pair of the three computations within `tol`: generated and hand-written against CasADi, and
/// hand-written against generated.
pub fn agree(tol: f64, what: &str, generated: &[f64], hand: &[f64], casadi: &[f64]) {
    close(
        tol,
        &format!("{what}: generated vs CasADi"),
        generated,
        casadi,
    );
    close(
        tol,
        &format!("{what}: hand-written vs CasADi"),
        hand,
        casadi,
    );
    close(
        tol,
        &format!("{what}: hand-written vs generated"),
        hand,
        generated,
    );
}

/// Prints (and resets) the largest relative difference of this test.
pub fn report(test: &str) {
    println!(
        "{test}: largest relative difference {:e}",
        WORST.with(|w| w.replace(0.0))
    );
}

/// A hand-written field in the order of the tapes' outputs: φ, ∇φ, f, (∂f/∂q)q̇, h.
pub fn hand_field(o: &NavOutput) -> [Vec<f64>; 5] {
    [
        vec![o.phi],
        o.grad.as_slice().to_vec(),
        o.f.as_slice().to_vec(),
        o.df_dq_qd.as_slice().to_vec(),
        vec![o.h],
    ]
}

/// The hand-written tracking field in the order of the tape: φ, ∇φ, φ_t, f, (∂f/∂q)q̇, ∂f/∂t, h.
pub fn hand_tracking(o: &TrackingOutput) -> [Vec<f64>; 7] {
    [
        vec![o.phi],
        o.grad.as_slice().to_vec(),
        vec![o.phi_t],
        o.f.as_slice().to_vec(),
        o.df_dq_qd.as_slice().to_vec(),
        o.df_dt.as_slice().to_vec(),
        vec![o.h],
    ]
}

/// The named array fields of a generated output struct (each robot has its own struct types).
#[macro_export]
macro_rules! flat_outputs {
    ($o:expr; $($field:ident),+) => {{
        let o = $o;
        [$(o.$field.to_vec()),+]
    }};
}

/// Module `navigation` of the shared tests for one robot: its golden-vector prefix (`"ur5"` reads
/// `codegen/tapes/ur5_nav_*.json`), its `Robot`, the tolerance between the three computations and its
/// generated functions. The paths resolve in the invoking module.
#[macro_export]
macro_rules! navigation_tests {
    (
        golden: $golden:literal,
        robot: $robot:expr,
        tol: $tol:expr,
        approach: $approach:path,
        surface: $surface:path,
        tracking: $tracking:path,
        approach_hessian: $approach_hessian:path,
        surface_hessian: $surface_hessian:path,
        tracking_hessian: $tracking_hessian:path,
        factors: $factors:path,
        belt_distance: $belt_distance:path $(,)?
    ) => {
        mod navigation {
            #[allow(unused_imports)]
            use super::*;
            use $crate::common::navigation::{
                agree, hand_field, hand_tracking, navigator, params, report,
            };
            use $crate::common::{a3, a6, fd_close, golden};
            use nalgebra::{SMatrix, SVector, Vector3};
            use surfnav::navigation::Mode;
            use surfnav::navigation::params::NP;

            type Vec6 = SVector<f64, 6>;
            type Mat6 = SMatrix<f64, 6, 6>;

            /// The tapes' name of `mode`.
            fn mode_name(mode: Mode) -> &'static str {
                match mode {
                    Mode::Approach => "approach",
                    Mode::Surface => "surface",
                    Mode::Tracking => "tracking",
                }
            }

            /// Mode Φ or B of the generated code: φ, ∇φ, f, (∂f/∂q)q̇, h.
            fn field(
                mode: Mode,
                q: &[f64; 6],
                qd: &[f64; 6],
                f_t: &[f64; 6],
                p: &[f64; NP],
            ) -> [Vec<f64>; 5] {
                match mode {
                    Mode::Approach => {
                        $crate::flat_outputs!($approach(q, qd, f_t, p); phi, grad, f, df_dq_qd, h)
                    }
                    _ => $crate::flat_outputs!($surface(q, qd, f_t, p); phi, grad, f, df_dq_qd, h),
                }
            }

            #[test]
            fn field_modes_equal_hand_written_and_casadi() {
                let robot = $robot;
                for mode in [Mode::Approach, Mode::Surface] {
                    let name = format!("{}_nav_{}", $golden, mode_name(mode));
                    for (k, g) in golden(&name).iter().enumerate() {
                        let i = &g.inputs;
                        let (q, qd, f_t, p) = (a6(&i[0]), a6(&i[1]), a6(&i[2]), params(&i[3]));
                        let ours = field(mode, &q, &qd, &f_t, &p);
                        let nav = navigator(&robot, &p);
                        let (q, qd, f_t) = (Vec6::from(q), Vec6::from(qd), Vec6::from(f_t));
                        let hand = hand_field(&match mode {
                            Mode::Approach => nav.approach(&q, &qd, &f_t),
                            _ => nav.surface(&q, &qd, &f_t),
                        });
                        for (j, out) in ["phi", "grad", "f", "df_dq_qd", "h"].iter().enumerate() {
                            agree(
                                $tol,
                                &format!("{name} #{k} {out}"),
                                &ours[j],
                                &hand[j],
                                &g.outputs[j],
                            );
                        }
                    }
                }
                report(concat!($golden, " modes Φ and B"));
            }

            #[test]
            fn tracking_equals_hand_written_and_casadi() {
                let robot = $robot;
                for (k, g) in golden(concat!($golden, "_nav_tracking")).iter().enumerate() {
                    let i = &g.inputs;
                    let (q, qd, f_t, p) = (a6(&i[0]), a6(&i[1]), a6(&i[2]), params(&i[3]));
                    let (p_d, v_d, a_d) = (a3(&i[4]), a3(&i[5]), a3(&i[6]));
                    let ours = $crate::flat_outputs!(
                        $tracking(&q, &qd, &f_t, &p, &p_d, &v_d, &a_d);
                        phi, grad, phi_t, f, df_dq_qd, df_dt, h
                    );
                    let hand = hand_tracking(&navigator(&robot, &p).tracking(
                        &Vec6::from(q),
                        &Vec6::from(qd),
                        &Vec6::from(f_t),
                        &Vector3::from(p_d),
                        &Vector3::from(v_d),
                        &Vector3::from(a_d),
                    ));
                    for (j, out) in ["phi", "grad", "phi_t", "f", "df_dq_qd", "df_dt", "h"]
                        .iter()
                        .enumerate()
                    {
                        agree(
                            $tol,
                            &format!("nav_tracking #{k} {out}"),
                            &ours[j],
                            &hand[j],
                            &g.outputs[j],
                        );
                    }
                }
                report(concat!($golden, " tracking"));
            }

            #[test]
            fn hessians_factors_and_belt_distance_equal_hand_written_and_casadi() {
                let robot = $robot;
                for mode in [Mode::Approach, Mode::Surface, Mode::Tracking] {
                    let name = format!("{}_nav_{}_hessian", $golden, mode_name(mode));
                    for (k, g) in golden(&name).iter().enumerate() {
                        let (q, p) = (a6(&g.inputs[0]), params(&g.inputs[1]));
                        let p_d = g.inputs.get(2).map_or([0.0; 3], |v| a3(v));
                        let ours = match mode {
                            Mode::Approach => $approach_hessian(&q, &p),
                            Mode::Surface => $surface_hessian(&q, &p),
                            Mode::Tracking => $tracking_hessian(&q, &p, &p_d),
                        };
                        let (q_v, p_d_v) = (Vec6::from(q), Vector3::from(p_d));
                        let hand = navigator(&robot, &p).hessian(mode, &q_v, &p_d_v);
                        agree($tol, &format!("{name} #{k}"), &ours, hand.as_slice(), &g.outputs[0]);
                    }
                }
                for (k, g) in golden(concat!($golden, "_nav_factors")).iter().enumerate() {
                    let (q, p) = (a6(&g.inputs[0]), params(&g.inputs[1]));
                    let o = $factors(&q, &p);
                    let h = navigator(&robot, &p).factors(&Vec6::from(q));
                    let ours = [
                        o.beta_obstacles[0],
                        o.beta_surface[0],
                        o.beta_bad_regions[0],
                        o.beta_singular[0],
                        o.beta_joint_limits[0],
                        o.beta_0[0],
                        o.beta_perp[0],
                        o.h[0],
                    ];
                    let hand = [
                        h.obstacles,
                        h.surface,
                        h.bad_regions,
                        h.singularities,
                        h.joint_limits,
                        h.beta_0,
                        h.beta_perp,
                        h.h,
                    ];
                    let casadi: Vec<f64> = g.outputs.iter().map(|o| o[0]).collect();
                    agree($tol, &format!("nav_factors #{k}"), &ours, &hand, &casadi);
                }
                for (k, g) in golden(concat!($golden, "_belt_distance")).iter().enumerate() {
                    let (q, p) = (a6(&g.inputs[0]), params(&g.inputs[1]));
                    let o = $belt_distance(&q, &p);
                    let hand = navigator(&robot, &p).belt_distance(&Vec6::from(q));
                    agree($tol, &format!("belt_distance #{k} h"), &o.h, &[hand.h], &g.outputs[0]);
                    agree(
                        $tol,
                        &format!("belt_distance #{k} p"),
                        &o.p,
                        hand.p.as_slice(),
                        &g.outputs[1],
                    );
                }
                report(concat!($golden, " Hessians, factors, belt distance"));
            }

            #[test]
            fn generated_derivatives_equal_finite_differences() {
                let alpha = 1e-6;
                let zero = [0.0; 6];
                for mode in [Mode::Approach, Mode::Surface] {
                    let name = format!("{}_nav_{}", $golden, mode_name(mode));
                    // φ, ∇φ and f at (q, q̇), with no dissipative input.
                    let eval = |q: &[f64; 6], qd: &[f64; 6], p: &[f64; NP]| {
                        let o = field(mode, q, qd, &zero, p);
                        (o[0][0], Vec6::from_column_slice(&o[1]), Vec6::from_column_slice(&o[2]))
                    };
                    let mut worst = 0.0_f64;
                    for (k, g) in golden(&name).iter().enumerate() {
                        let (q, qd, p) = (a6(&g.inputs[0]), a6(&g.inputs[1]), params(&g.inputs[3]));
                        let (_, grad, _) = eval(&q, &qd, &p);
                        let df = Vec6::from_column_slice(&field(mode, &q, &qd, &zero, &p)[3]);
                        let hess = Mat6::from_column_slice(&match mode {
                            Mode::Approach => $approach_hessian(&q, &p),
                            _ => $surface_hessian(&q, &p),
                        });
                        let shift =
                            |dq: &Vec6, s: f64| -> [f64; 6] { (Vec6::from(q) + dq * s).into() };
                        let unit = |i: usize| Vec6::from_fn(|j, _| f64::from(u8::from(i == j)));
                        let fd_grad = Vec6::from_fn(|i, _| {
                            (eval(&shift(&unit(i), alpha), &qd, &p).0
                                - eval(&shift(&unit(i), -alpha), &qd, &p).0)
                                / (2.0 * alpha)
                        });
                        fd_close(&format!("{name} #{k} ∇φ"), grad.as_slice(), fd_grad.as_slice());
                        // (∂f/∂q)q̇ is the derivative of f along q̇.
                        let qd_v = Vec6::from(qd);
                        let fd_df = (eval(&shift(&qd_v, alpha), &qd, &p).2
                            - eval(&shift(&qd_v, -alpha), &qd, &p).2)
                            / (2.0 * alpha);
                        let what = format!("{name} #{k} (∂f/∂q)q̇");
                        fd_close(&what, df.as_slice(), fd_df.as_slice());
                        let fd_h = Mat6::from_fn(|r, c| {
                            (eval(&shift(&unit(c), alpha), &qd, &p).1[r]
                                - eval(&shift(&unit(c), -alpha), &qd, &p).1[r])
                                / (2.0 * alpha)
                        });
                        fd_close(&format!("{name} #{k} ∇²φ"), hess.as_slice(), fd_h.as_slice());
                        worst = worst.max((grad - fd_grad).amax() / grad.amax().max(1e-3));
                    }
                    println!("{name}: ∇φ vs central differences (h = 1e-6) within {worst:.1e}");
                }
            }

            #[test]
            fn generated_tracking_time_derivatives_equal_finite_differences() {
                // Along a reference p_d(t) = p_d + v_d t + a_d t²/2, with q and q̇ frozen: dφ/dt = φ_t and
                // df_tr/dt = ∂f_tr/∂t (the field reads ṗ_d too, which moves as v_d + a_d t).
                let alpha = 1e-6;
                for (k, g) in golden(concat!($golden, "_nav_tracking")).iter().enumerate() {
                    let i = &g.inputs;
                    let (q, qd, f_t, p) = (a6(&i[0]), a6(&i[1]), a6(&i[2]), params(&i[3]));
                    let (p_d, v_d, a_d) = (
                        Vector3::from(a3(&i[4])),
                        Vector3::from(a3(&i[5])),
                        Vector3::from(a3(&i[6])),
                    );
                    let at = |t: f64| {
                        let pt: [f64; 3] = (p_d + v_d * t + a_d * (t * t / 2.0)).into();
                        let vt: [f64; 3] = (v_d + a_d * t).into();
                        $tracking(&q, &qd, &f_t, &p, &pt, &vt, &a_d.into())
                    };
                    let (o, plus, minus) = (at(0.0), at(alpha), at(-alpha));
                    let fd_phi = (plus.phi[0] - minus.phi[0]) / (2.0 * alpha);
                    fd_close(&format!("nav_tracking #{k} φ_t"), &o.phi_t, &[fd_phi]);
                    let fd_f = (Vec6::from(plus.f) - Vec6::from(minus.f)) / (2.0 * alpha);
                    fd_close(&format!("nav_tracking #{k} ∂f_tr/∂t"), &o.df_dt, fd_f.as_slice());
                }
            }
        }
    };
}
