//! The hand-written navigator on the paper's scene against the num-dual evaluation of the same formulas
//! (`crate::navigation::reference`): the navigation layer holds the reference, this layer the scene.

use nalgebra::{SVector, Vector3};

use crate::navigation::reference::{assert_close, field, hessian, tracking};
use crate::navigation::{Mode, NQ, Navigator};

#[test]
fn every_output_equals_the_num_dual_evaluation() {
    // The paper's scene (two obstacles, three bad regions): around its start for mode Φ, around its surface
    // target (in the belt, where β⊥ > 0) for mode B and tracking; rates, F_T and the reference's
    // derivatives of every sign. A mode is checked where its β is positive, its domain.
    let scenario = super::Scenario::paper().unwrap();
    let navigator = Navigator::new(&scenario.robot, &scenario.scene).unwrap();
    let spread = |k: usize, scale: f64| {
        SVector::<f64, NQ>::from_fn(|i, _| scale * ((k * 7 + i * 3) as f64 * 1.37).sin())
    };
    let (start, on_surface) = (scenario.q0.q, scenario.q_surface_target.q);
    let mut configurations = vec![start, on_surface];
    for k in 0..6 {
        configurations.push(start + spread(k, 0.25));
        configurations.push(on_surface + spread(k, 0.01));
    }
    let target = Vector3::from(navigator.target_position(Mode::Surface, &Vector3::zeros()));
    let mut checked = [0; 3];
    for (k, q) in configurations.iter().enumerate() {
        let (qd, f_t) = (spread(k + 11, 1.5), spread(k + 23, 0.4));
        let p_d = target + Vector3::from_fn(|i, _| 0.003 * spread(k, 1.0)[i]);
        let factors = navigator.factors(q);
        let common = factors.obstacles
            * factors.surface
            * factors.bad_regions
            * factors.singularities
            * factors.joint_limits;
        let in_domain = [
            factors.beta_0 * common > 0.0,
            factors.beta_perp * common > 0.0,
        ];
        let reference = [
            p_d,
            Vector3::new(0.05, -0.02, 0.01),
            Vector3::new(0.1, 0.2, -0.05),
        ];
        for (m, mode) in [Mode::Approach, Mode::Surface, Mode::Tracking]
            .into_iter()
            .enumerate()
        {
            if !in_domain[m.min(1)] {
                continue;
            }
            checked[m] += 1;
            let what = |part: &str| format!("{part} of {mode:?} at q #{k}");
            let (got, want) = match mode {
                Mode::Tracking => {
                    let out = navigator.tracking(q, &qd, &f_t, &p_d, &reference[1], &reference[2]);
                    let mut got = vec![out.phi, out.h, out.phi_t];
                    got.extend(
                        out.grad
                            .iter()
                            .chain(&out.f)
                            .chain(&out.df_dq_qd)
                            .chain(&out.df_dt),
                    );
                    (got, tracking(&navigator, q, &qd, &f_t, reference))
                }
                _ => {
                    let out = if mode == Mode::Approach {
                        navigator.approach(q, &qd, &f_t)
                    } else {
                        navigator.surface(q, &qd, &f_t)
                    };
                    let mut got = vec![out.phi, out.h];
                    got.extend(out.grad.iter().chain(&out.f).chain(&out.df_dq_qd));
                    (got, field(&navigator, mode, q, &qd, &f_t))
                }
            };
            assert_close(&what("the outputs"), &got, &want);
            let h = navigator.hessian(mode, q, &p_d);
            let got: Vec<f64> = (0..NQ * NQ).map(|k| h[(k / NQ, k % NQ)]).collect();
            assert_close(&what("∇²φ"), &got, &hessian(&navigator, mode, q, &p_d));
        }
    }
    assert!(
        checked.iter().all(|&n| n >= 6),
        "configurations in each mode's domain: {checked:?}"
    );
}
