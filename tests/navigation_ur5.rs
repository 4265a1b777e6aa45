//! The UR5's generated navigation functions (codegen/robots/ur5.toml: general joints, its `[singularities]`
//! table, 13 spheres, a tool) against the hand-written ones of the same file and against CasADi's own
//! evaluation (the tapes' golden vectors, drawn in the paper's scene in the UR5's base frame); then ∇φ,
//! (∂f/∂q)q̇ and ∇²φ of the generated code against central finite differences of its values.

mod common;

use common::{a3, a6, fd_close, golden};

use nalgebra::{SMatrix, SVector, Vector3};
use surfnav::navigation::params::NavParams;
use surfnav::navigation::{Mode, Navigator};
use surfnav::robot::Robot;
use surfnav_generated::{self as generated, ParamLayout, Puma560, Ur5};

type Vec6 = SVector<f64, 6>;
type Mat6 = SMatrix<f64, 6, 6>;
const NP: usize = generated::UR5_NP;

/// The hand-written side differentiates with dual numbers through h's Newton steps, the generated side
/// in reverse mode with h's derivatives in closed form (tests/navigation_generated.rs allows 1e-10); measured
/// here: 8e-14 (modes Φ, B), 7e-13 (tracking), 4e-14 (Hessians, factors, h).
const TOL: f64 = 1e-12;

fn params(v: &[f64]) -> [f64; NP] {
    v.try_into().unwrap()
}

fn ur5() -> Robot {
    let robot = Robot::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/codegen/robots/ur5.toml"
    ))
    .unwrap();
    assert_eq!(
        robot.file_fnv1a64,
        generated::UR5_ROBOT_FILE_FNV1A64,
        "run `make codegen`"
    );
    robot
}

/// The hand-written navigator of the UR5 in the scene of `p`. `NavParams` is the PUMA's layout, which the
/// UR5 shares (checked in `the_ur5_shares_the_pumas_parameter_layout`).
fn navigator(robot: &Robot, p: &[f64; NP]) -> Navigator {
    Navigator::new(robot, &NavParams(*p).to_scene()).expect("a valid scene")
}

thread_local! {
    static WORST: std::cell::Cell<f64> = const { std::cell::Cell::new(0.0) };
}

/// |a − b| ≤ TOL·max(1, ‖b‖∞), elementwise.
fn close(what: &str, a: &[f64], b: &[f64]) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    let scale = b.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() <= TOL * scale, "{what}[{i}]: {x} vs {y}");
        WORST.with(|w| w.set(w.get().max((x - y).abs() / scale)));
    }
}

fn report(test: &str) {
    let worst = WORST.with(std::cell::Cell::get);
    eprintln!("{test}: largest relative difference {worst:e}");
}

#[test]
fn the_ur5_shares_the_pumas_parameter_layout() {
    assert_eq!(Ur5::LEN, Puma560::LEN);
    assert_eq!(Ur5::OBSTACLE, Puma560::OBSTACLE);
    assert_eq!(Ur5::BAD_REGION, Puma560::BAD_REGION);
    assert_eq!(Ur5::JOINT_TARGET, Puma560::JOINT_TARGET);
    assert_eq!(Ur5::SCALE_SHOULDER, Puma560::SCALE_SHOULDER);
    assert_eq!(Ur5::TRACKING_ROTATION, Puma560::TRACKING_ROTATION);
}

#[test]
fn field_modes_equal_hand_written_and_casadi() {
    let robot = ur5();
    for (name, mode) in [
        ("ur5_nav_approach", Mode::Approach),
        ("ur5_nav_surface", Mode::Surface),
    ] {
        for (k, g) in golden(name).iter().enumerate() {
            let (q, qd, f_t, p) = (
                a6(&g.inputs[0]),
                a6(&g.inputs[1]),
                a6(&g.inputs[2]),
                params(&g.inputs[3]),
            );
            let o = match mode {
                Mode::Approach => generated::ur5_nav_approach(&q, &qd, &f_t, &p),
                _ => {
                    let o = generated::ur5_nav_surface(&q, &qd, &f_t, &p);
                    generated::Ur5NavApproachOutput {
                        phi: o.phi,
                        grad: o.grad,
                        f: o.f,
                        df_dq_qd: o.df_dq_qd,
                        h: o.h,
                    }
                }
            };
            let ours = [
                o.phi.to_vec(),
                o.grad.to_vec(),
                o.f.to_vec(),
                o.df_dq_qd.to_vec(),
                o.h.to_vec(),
            ];
            let nav = navigator(&robot, &p);
            let (q, qd, f_t) = (Vec6::from(q), Vec6::from(qd), Vec6::from(f_t));
            let hand = match mode {
                Mode::Approach => nav.approach(&q, &qd, &f_t),
                _ => nav.surface(&q, &qd, &f_t),
            };
            let hand = [
                vec![hand.phi],
                hand.grad.as_slice().to_vec(),
                hand.f.as_slice().to_vec(),
                hand.df_dq_qd.as_slice().to_vec(),
                vec![hand.h],
            ];
            for (j, out) in ["phi", "grad", "f", "df_dq_qd", "h"].iter().enumerate() {
                close(
                    &format!("{name} #{k} {out}: generated"),
                    &ours[j],
                    &g.outputs[j],
                );
                close(
                    &format!("{name} #{k} {out}: hand-written"),
                    &hand[j],
                    &ours[j],
                );
            }
        }
    }
    report("UR5 modes Φ and B");
}

#[test]
fn tracking_equals_hand_written_and_casadi() {
    let robot = ur5();
    for (k, g) in golden("ur5_nav_tracking").iter().enumerate() {
        let i = &g.inputs;
        let (q, qd, f_t, p) = (a6(&i[0]), a6(&i[1]), a6(&i[2]), params(&i[3]));
        let (p_d, v_d, a_d) = (a3(&i[4]), a3(&i[5]), a3(&i[6]));
        let o = generated::ur5_nav_tracking(&q, &qd, &f_t, &p, &p_d, &v_d, &a_d);
        let ours = [
            o.phi.to_vec(),
            o.grad.to_vec(),
            o.phi_t.to_vec(),
            o.f.to_vec(),
            o.df_dq_qd.to_vec(),
            o.df_dt.to_vec(),
            o.h.to_vec(),
        ];
        let hand = navigator(&robot, &p).tracking(
            &Vec6::from(q),
            &Vec6::from(qd),
            &Vec6::from(f_t),
            &Vector3::from(p_d),
            &Vector3::from(v_d),
            &Vector3::from(a_d),
        );
        let hand = [
            vec![hand.phi],
            hand.grad.as_slice().to_vec(),
            vec![hand.phi_t],
            hand.f.as_slice().to_vec(),
            hand.df_dq_qd.as_slice().to_vec(),
            hand.df_dt.as_slice().to_vec(),
            vec![hand.h],
        ];
        for (j, out) in ["phi", "grad", "phi_t", "f", "df_dq_qd", "df_dt", "h"]
            .iter()
            .enumerate()
        {
            close(
                &format!("tracking #{k} {out}: generated"),
                &ours[j],
                &g.outputs[j],
            );
            close(
                &format!("tracking #{k} {out}: hand-written"),
                &hand[j],
                &ours[j],
            );
        }
    }
    report("UR5 tracking");
}

#[test]
fn hessians_factors_and_belt_distance_equal_hand_written_and_casadi() {
    let robot = ur5();
    for (name, mode) in [
        ("ur5_nav_approach_hessian", Mode::Approach),
        ("ur5_nav_surface_hessian", Mode::Surface),
        ("ur5_nav_tracking_hessian", Mode::Tracking),
    ] {
        for (k, g) in golden(name).iter().enumerate() {
            let (q, p) = (a6(&g.inputs[0]), params(&g.inputs[1]));
            let p_d = g.inputs.get(2).map_or([0.0; 3], |v| a3(v));
            let ours = match mode {
                Mode::Approach => generated::ur5_nav_approach_hessian(&q, &p),
                Mode::Surface => generated::ur5_nav_surface_hessian(&q, &p),
                Mode::Tracking => generated::ur5_nav_tracking_hessian(&q, &p, &p_d),
            };
            let hand = navigator(&robot, &p).hessian(mode, &Vec6::from(q), &Vector3::from(p_d));
            close(&format!("{name} #{k}: generated"), &ours, &g.outputs[0]);
            close(
                &format!("{name} #{k}: hand-written"),
                hand.as_slice(),
                &ours,
            );
        }
    }
    for (k, g) in golden("ur5_nav_factors").iter().enumerate() {
        let (q, p) = (a6(&g.inputs[0]), params(&g.inputs[1]));
        let o = generated::ur5_nav_factors(&q, &p);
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
        close(&format!("nav_factors #{k}: generated"), &ours, &casadi);
        close(&format!("nav_factors #{k}: hand-written"), &hand, &ours);
    }
    for (k, g) in golden("ur5_belt_distance").iter().enumerate() {
        let (q, p) = (a6(&g.inputs[0]), params(&g.inputs[1]));
        let o = generated::ur5_belt_distance(&q, &p);
        let hand = navigator(&robot, &p).belt_distance(&Vec6::from(q));
        close(
            &format!("belt #{k} h"),
            &[o.h[0], hand.h],
            &[g.outputs[0][0]; 2],
        );
        close(&format!("belt #{k} p"), &o.p, &g.outputs[1]);
        close(
            &format!("belt #{k} p hand-written"),
            hand.p.as_slice(),
            &o.p,
        );
    }
    report("UR5 Hessians, factors, belt distance");
}

#[test]
fn generated_derivatives_equal_finite_differences() {
    let alpha = 1e-6;
    let zero = [0.0; 6];
    for (name, mode) in [
        ("ur5_nav_approach", Mode::Approach),
        ("ur5_nav_surface", Mode::Surface),
    ] {
        let eval = |q: &[f64; 6], qd: &[f64; 6], p: &[f64; NP]| match mode {
            Mode::Approach => {
                let o = generated::ur5_nav_approach(q, qd, &zero, p);
                (o.phi[0], Vec6::from(o.grad), Vec6::from(o.f))
            }
            _ => {
                let o = generated::ur5_nav_surface(q, qd, &zero, p);
                (o.phi[0], Vec6::from(o.grad), Vec6::from(o.f))
            }
        };
        let analytic = |q: &[f64; 6], qd: &[f64; 6], p: &[f64; NP]| match mode {
            Mode::Approach => (
                Vec6::from(generated::ur5_nav_approach(q, qd, &zero, p).df_dq_qd),
                Mat6::from_column_slice(&generated::ur5_nav_approach_hessian(q, p)),
            ),
            _ => (
                Vec6::from(generated::ur5_nav_surface(q, qd, &zero, p).df_dq_qd),
                Mat6::from_column_slice(&generated::ur5_nav_surface_hessian(q, p)),
            ),
        };
        let mut worst = 0.0_f64;
        for (k, g) in golden(name).iter().enumerate() {
            let (q, qd, p) = (a6(&g.inputs[0]), a6(&g.inputs[1]), params(&g.inputs[3]));
            let (_, grad, _) = eval(&q, &qd, &p);
            let (df, hess) = analytic(&q, &qd, &p);
            let shift = |dq: &Vec6, s: f64| -> [f64; 6] { (Vec6::from(q) + dq * s).into() };
            let unit = |i: usize| Vec6::from_fn(|j, _| f64::from(u8::from(i == j)));
            let fd_grad = Vec6::from_fn(|i, _| {
                (eval(&shift(&unit(i), alpha), &qd, &p).0
                    - eval(&shift(&unit(i), -alpha), &qd, &p).0)
                    / (2.0 * alpha)
            });
            fd_close(
                &format!("{name} #{k} ∇φ"),
                grad.as_slice(),
                fd_grad.as_slice(),
            );
            let qd_v = Vec6::from(qd);
            let fd_df = (eval(&shift(&qd_v, alpha), &qd, &p).2
                - eval(&shift(&qd_v, -alpha), &qd, &p).2)
                / (2.0 * alpha);
            fd_close(
                &format!("{name} #{k} (∂f/∂q)q̇"),
                df.as_slice(),
                fd_df.as_slice(),
            );
            let fd_h = Mat6::from_fn(|r, c| {
                (eval(&shift(&unit(c), alpha), &qd, &p).1[r]
                    - eval(&shift(&unit(c), -alpha), &qd, &p).1[r])
                    / (2.0 * alpha)
            });
            fd_close(
                &format!("{name} #{k} ∇²φ"),
                hess.as_slice(),
                fd_h.as_slice(),
            );
            let scale = grad.amax().max(1e-3);
            worst = worst.max((grad - fd_grad).amax() / scale);
        }
        eprintln!("{name}: ∇φ vs central differences (h = 1e-6) within {worst:.1e} relative");
    }
}

#[test]
fn the_ur5_traits_give_its_flat_functions() {
    // `Ur5` now implements the navigation traits (a parameter layout and every navigation function): a
    // controller generic over `GeneratedRobot` runs it as it runs the PUMA.
    use generated::{ControlFunctions, GeneratedRobot};
    let mut robot = Ur5;
    for g in golden("ur5_nav_tracking").iter().take(20) {
        let i = &g.inputs;
        let (q, qd, f_t, p) = (a6(&i[0]), a6(&i[1]), a6(&i[2]), params(&i[3]));
        let (p_d, v_d, a_d) = (a3(&i[4]), a3(&i[5]), a3(&i[6]));
        let nav = robot.nav_surface(&q, &qd, &f_t, &p);
        let flat = generated::ur5_nav_surface(&q, &qd, &f_t, &p);
        assert_eq!((nav.phi, nav.grad, nav.f), (flat.phi[0], flat.grad, flat.f));
        let nav = robot.nav_approach(&q, &qd, &f_t, &p);
        let flat = generated::ur5_nav_approach(&q, &qd, &f_t, &p);
        assert_eq!((nav.phi, nav.df_dq_qd), (flat.phi[0], flat.df_dq_qd));
        let nav = robot.nav_tracking(&q, &qd, &f_t, &p, &p_d, &v_d, &a_d);
        let flat = generated::ur5_nav_tracking(&q, &qd, &f_t, &p, &p_d, &v_d, &a_d);
        assert_eq!((nav.phi_t, nav.df_dt), (flat.phi_t[0], flat.df_dt));
        assert_eq!(
            robot.nav_tracking_hessian(&q, &p, &p_d).as_flattened(),
            &generated::ur5_nav_tracking_hessian(&q, &p, &p_d)[..]
        );
        assert_eq!(
            robot.belt_distance(&q, &p).p,
            generated::ur5_belt_distance(&q, &p).p
        );
        assert_eq!(
            Ur5::nav_factors(&q, &p).beta_singular,
            generated::ur5_nav_factors(&q, &p).beta_singular[0]
        );
    }
}
