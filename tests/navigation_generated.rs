//! The generated navigation functions against the hand-written ones and against CasADi's own evaluation
//! (the golden vectors in the tapes): three independent computations of docs/navigation.md's formulas.
//! Then the generated derivatives against central finite differences of the generated values.

mod common;

use common::{a3, a6, fd_close, golden};

use nalgebra::{SMatrix, SVector, Vector3};
use surfnav::navigation::params::{NP, NavParams};
use surfnav::navigation::{Mode, Navigator};
use surfnav_generated as generated;

type Vec6 = SVector<f64, 6>;
type Mat6 = SMatrix<f64, 6, 6>;

/// Hand-written (dual numbers through 5 Newton steps) vs generated (CasADi reverse mode with h's
/// derivatives in closed form): the same functions, differentiated two ways.
const TOL: f64 = 1e-10;

fn params(v: &[f64]) -> NavParams {
    NavParams(v.try_into().expect("a parameter vector"))
}

fn navigator(p: &NavParams) -> Navigator {
    Navigator::new(&common::puma_robot(), &p.to_scene()).expect("a valid scene")
}

thread_local! {
    /// The largest relative difference `close` has seen in this test, printed at its end.
    static WORST: std::cell::Cell<f64> = const { std::cell::Cell::new(0.0) };
}

/// |a − b| ≤ TOL·max(1, ‖b‖∞), elementwise, with a message naming what differs.
fn close(what: &str, a: &[f64], b: &[f64]) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    let scale = b.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= TOL * scale,
            "{what}[{i}]: {x} vs {y} (scale {scale})"
        );
        WORST.with(|w| w.set(w.get().max((x - y).abs() / scale)));
    }
}

fn report(test: &str) {
    println!(
        "{test}: largest relative difference {:e}",
        WORST.with(std::cell::Cell::get)
    );
}

#[test]
fn field_modes_equal_hand_written_and_casadi() {
    for (name, mode) in [
        ("puma560_nav_approach", Mode::Approach),
        ("puma560_nav_surface", Mode::Surface),
    ] {
        for (k, g) in golden(name).iter().enumerate() {
            let (q, qd, f_t, p) = (
                a6(&g.inputs[0]),
                a6(&g.inputs[1]),
                a6(&g.inputs[2]),
                params(&g.inputs[3]),
            );
            let ours = match mode {
                Mode::Approach => {
                    let o = generated::puma560_nav_approach(&q, &qd, &f_t, &p.0);
                    [
                        o.phi.to_vec(),
                        o.grad.to_vec(),
                        o.f.to_vec(),
                        o.df_dq_qd.to_vec(),
                        o.h.to_vec(),
                    ]
                }
                _ => {
                    let o = generated::puma560_nav_surface(&q, &qd, &f_t, &p.0);
                    [
                        o.phi.to_vec(),
                        o.grad.to_vec(),
                        o.f.to_vec(),
                        o.df_dq_qd.to_vec(),
                        o.h.to_vec(),
                    ]
                }
            };
            let nav = navigator(&p);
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
                    &format!("{name} #{k} {out}: generated vs CasADi"),
                    &ours[j],
                    &g.outputs[j],
                );
                close(
                    &format!("{name} #{k} {out}: hand-written vs CasADi"),
                    &hand[j],
                    &g.outputs[j],
                );
            }
        }
    }
    report("modes Φ and B");
}

#[test]
fn tracking_equals_hand_written_and_casadi() {
    for (k, g) in golden("puma560_nav_tracking").iter().enumerate() {
        let i = &g.inputs;
        let (q, qd, f_t, p) = (a6(&i[0]), a6(&i[1]), a6(&i[2]), params(&i[3]));
        let (p_d, v_d, a_d) = (a3(&i[4]), a3(&i[5]), a3(&i[6]));
        let o = generated::puma560_nav_tracking(&q, &qd, &f_t, &p.0, &p_d, &v_d, &a_d);
        let ours = [
            o.phi.to_vec(),
            o.grad.to_vec(),
            o.phi_t.to_vec(),
            o.f.to_vec(),
            o.df_dq_qd.to_vec(),
            o.df_dt.to_vec(),
            o.h.to_vec(),
        ];
        let hand = navigator(&p).tracking(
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
                &format!("nav_tracking #{k} {out}: generated vs CasADi"),
                &ours[j],
                &g.outputs[j],
            );
            close(
                &format!("nav_tracking #{k} {out}: hand-written vs CasADi"),
                &hand[j],
                &g.outputs[j],
            );
        }
    }
    report("tracking");
}

#[test]
fn hessians_factors_and_belt_distance_equal_hand_written_and_casadi() {
    for (name, mode) in [
        ("puma560_nav_approach_hessian", Mode::Approach),
        ("puma560_nav_surface_hessian", Mode::Surface),
        ("puma560_nav_tracking_hessian", Mode::Tracking),
    ] {
        for (k, g) in golden(name).iter().enumerate() {
            let (q, p) = (a6(&g.inputs[0]), params(&g.inputs[1]));
            let p_d = g.inputs.get(2).map_or([0.0; 3], |v| a3(v));
            let ours = match mode {
                Mode::Approach => generated::puma560_nav_approach_hessian(&q, &p.0),
                Mode::Surface => generated::puma560_nav_surface_hessian(&q, &p.0),
                Mode::Tracking => generated::puma560_nav_tracking_hessian(&q, &p.0, &p_d),
            };
            let hand = navigator(&p).hessian(mode, &Vec6::from(q), &Vector3::from(p_d));
            close(
                &format!("{name} #{k}: generated vs CasADi"),
                &ours,
                &g.outputs[0],
            );
            close(
                &format!("{name} #{k}: hand-written vs CasADi"),
                hand.as_slice(),
                &g.outputs[0],
            );
        }
    }
    for (k, g) in golden("puma560_nav_factors").iter().enumerate() {
        let (q, p) = (a6(&g.inputs[0]), params(&g.inputs[1]));
        let o = generated::puma560_nav_factors(&q, &p.0);
        let h = navigator(&p).factors(&Vec6::from(q));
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
        close(
            &format!("nav_factors #{k}: generated vs CasADi"),
            &ours,
            &casadi,
        );
        close(
            &format!("nav_factors #{k}: hand-written vs CasADi"),
            &hand,
            &casadi,
        );
    }
    for (k, g) in golden("puma560_belt_distance").iter().enumerate() {
        let (q, p) = (a6(&g.inputs[0]), params(&g.inputs[1]));
        let o = generated::puma560_belt_distance(&q, &p.0);
        let hand = navigator(&p).belt_distance(&Vec6::from(q));
        close(
            &format!("belt_distance #{k} h"),
            &[o.h[0], hand.h],
            &[g.outputs[0][0]; 2],
        );
        close(
            &format!("belt_distance #{k} p (generated)"),
            &o.p,
            &g.outputs[1],
        );
        close(
            &format!("belt_distance #{k} p (hand-written)"),
            hand.p.as_slice(),
            &g.outputs[1],
        );
    }
    report("Hessians, factors, belt distance");
}

/// A golden state of mode `name`, its parameter vector, and a seeded stream of nearby states.
fn golden_states(name: &str) -> Vec<([f64; 6], [f64; 6], NavParams)> {
    golden(name)
        .iter()
        .map(|g| (a6(&g.inputs[0]), a6(&g.inputs[1]), params(&g.inputs[3])))
        .collect()
}

#[test]
fn generated_derivatives_equal_finite_differences() {
    let alpha = 1e-6;
    let zero = [0.0; 6];
    for (name, mode) in [
        ("puma560_nav_approach", Mode::Approach),
        ("puma560_nav_surface", Mode::Surface),
    ] {
        let eval = |q: &[f64; 6], qd: &[f64; 6], p: &[f64; NP]| match mode {
            Mode::Approach => {
                let o = generated::puma560_nav_approach(q, qd, &zero, p);
                (
                    o.phi[0],
                    Vec6::from(o.grad),
                    Vec6::from(o.f),
                    Vec6::from(o.df_dq_qd),
                )
            }
            _ => {
                let o = generated::puma560_nav_surface(q, qd, &zero, p);
                (
                    o.phi[0],
                    Vec6::from(o.grad),
                    Vec6::from(o.f),
                    Vec6::from(o.df_dq_qd),
                )
            }
        };
        let hess = |q: &[f64; 6], p: &[f64; NP]| match mode {
            Mode::Approach => {
                Mat6::from_column_slice(&generated::puma560_nav_approach_hessian(q, p))
            }
            _ => Mat6::from_column_slice(&generated::puma560_nav_surface_hessian(q, p)),
        };
        for (k, (q, qd, p)) in golden_states(name).into_iter().enumerate() {
            let (_, grad, _, df) = eval(&q, &qd, &p.0);
            let shift = |dq: &Vec6, s: f64| -> [f64; 6] { (Vec6::from(q) + dq * s).into() };
            let fd_grad = Vec6::from_fn(|i, _| {
                let e = Vec6::from_fn(|j, _| f64::from(u8::from(i == j)));
                (eval(&shift(&e, alpha), &qd, &p.0).0 - eval(&shift(&e, -alpha), &qd, &p.0).0)
                    / (2.0 * alpha)
            });
            fd_close(
                &format!("{name} #{k} ∇φ"),
                grad.as_slice(),
                fd_grad.as_slice(),
            );
            let qd_v = Vec6::from(qd);
            let fd_df = (eval(&shift(&qd_v, alpha), &qd, &p.0).2
                - eval(&shift(&qd_v, -alpha), &qd, &p.0).2)
                / (2.0 * alpha);
            fd_close(
                &format!("{name} #{k} (∂f/∂q)q̇"),
                df.as_slice(),
                fd_df.as_slice(),
            );
            let h = hess(&q, &p.0);
            let fd_h = Mat6::from_fn(|r, c| {
                let e = Vec6::from_fn(|j, _| f64::from(u8::from(c == j)));
                (eval(&shift(&e, alpha), &qd, &p.0).1[r] - eval(&shift(&e, -alpha), &qd, &p.0).1[r])
                    / (2.0 * alpha)
            });
            fd_close(&format!("{name} #{k} ∇²φ"), h.as_slice(), fd_h.as_slice());
        }
    }
}

#[test]
fn generated_tracking_time_derivatives_equal_finite_differences() {
    // Along a reference p_d(t) = p_d + v_d t + a_d t²/2, with q and q̇ frozen: dφ/dt = φ_t and
    // df_tr/dt = ∂f_tr/∂t (the field reads ṗ_d too, which moves as v_d + a_d t).
    let alpha = 1e-6;
    for (k, g) in golden("puma560_nav_tracking").iter().enumerate() {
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
            generated::puma560_nav_tracking(&q, &qd, &f_t, &p.0, &pt, &vt, &a_d.into())
        };
        let (o, plus, minus) = (at(0.0), at(alpha), at(-alpha));
        let fd_phi = (plus.phi[0] - minus.phi[0]) / (2.0 * alpha);
        fd_close(&format!("nav_tracking #{k} φ_t"), &o.phi_t, &[fd_phi]);
        let fd_f = (Vec6::from(plus.f) - Vec6::from(minus.f)) / (2.0 * alpha);
        fd_close(
            &format!("nav_tracking #{k} ∂f_tr/∂t"),
            &o.df_dt,
            fd_f.as_slice(),
        );
    }
}

#[test]
fn parameter_vector_round_trips_through_the_scene() {
    for g in golden("puma560_nav_surface") {
        let p = params(&g.inputs[3]);
        let again = NavParams::from_scene(&p.to_scene()).expect("fits");
        assert_eq!(
            again.to_scene(),
            p.to_scene(),
            "scene → vector → scene must be the identity"
        );
        // Masked slots may hold anything; every output must be the same with the canonical filling.
        let q = a6(&g.inputs[0]);
        let (a, b) = (
            generated::puma560_nav_surface(&q, &[0.0; 6], &[0.0; 6], &p.0),
            generated::puma560_nav_surface(&q, &[0.0; 6], &[0.0; 6], &again.0),
        );
        assert_eq!(a, b);
    }
}

#[test]
fn a_scene_over_capacity_is_refused_with_a_clear_error() {
    let mut scene = params(&golden("puma560_nav_surface")[0].inputs[3]).to_scene();
    let extra = scene.obstacles[0];
    while scene.obstacles.len() <= generated::PUMA560_OBSTACLE_CAPACITY {
        scene.obstacles.push(extra);
    }
    let message = NavParams::from_scene(&scene)
        .expect_err("over capacity")
        .to_string();
    assert!(
        message.contains("5 obstacles")
            && message.contains("4 slots")
            && message.contains("obstacle_capacity")
            && message.contains("make codegen"),
        "{message}"
    );
    let mut scene = params(&golden("puma560_nav_surface")[0].inputs[3]).to_scene();
    let ball = scene.bad_regions[0];
    scene
        .bad_regions
        .resize(generated::PUMA560_BAD_REGION_CAPACITY + 1, ball);
    let message = NavParams::from_scene(&scene)
        .expect_err("over capacity")
        .to_string();
    assert!(
        message.contains("bad regions") && message.contains("bad_region_capacity"),
        "{message}"
    );
}
