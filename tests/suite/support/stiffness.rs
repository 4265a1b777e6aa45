//! The paper's scenario on a surface of another stiffness, with the force loop's gains and contact
//! disturbances: shared by `tests/suite/force_feedback.rs` and `examples/force_stiffness.rs` (each includes it
//! with `#[path]`).

#![allow(dead_code)]

use nalgebra::Vector3;
use surfnav::scenario::{PAPER_TOML, Scenario};

/// The paper's file with surface stiffness `k_e`, p_d2 moved along the normal onto g′ = g − (F^d/K_e)N, the
/// force loop's gains `gain` (mode B, tracking; 0: the paper's control), the reference slowed near bad
/// regions to `speed` (1: the paper's time law) and `contact` as the body of `[disturbances.contact]`
/// (empty: none).
pub(crate) fn variant(k_e: f64, gain: (f64, f64), speed: f64, contact: &str) -> Scenario {
    let text = variant_text(k_e, gain, speed, contact);
    Scenario::from_toml_str(&text, None).unwrap_or_else(|e| panic!("K_e {k_e}, {contact}: {e}"))
}

/// The text of [`variant`]'s scenario, for a caller that adds keys of its own.
pub(crate) fn variant_text(k_e: f64, gain: (f64, f64), speed: f64, contact: &str) -> String {
    // p_d2 of the file is on g′ at ε⊥ = 5 N / 10³ N/m; N is the ellipsoid's normal there (world frame,
    // axes 0.5, 0.3, 0.2 about the origin).
    let p = Vector3::new(0.2475, -0.1475, -0.1375);
    let n = p.component_div(&Vector3::new(0.25, 0.09, 0.04)).normalize();
    let moved = p + n * (5.0 / 1e3 - 5.0 / k_e);
    let mut text = replaced(
        PAPER_TOML,
        "stiffness = 1000.0              # paper: K_e = 10³ N/m",
        &format!("stiffness = {k_e:.1}"),
    );
    text = replaced(
        &text,
        "surface = { position = [0.2475, -0.1475, -0.1375]",
        &format!(
            "surface = {{ position = [{:.12}, {:.12}, {:.12}]",
            moved.x, moved.y, moved.z
        ),
    );
    text = with_gain(&text, gain);
    text = with_slowdown(&text, speed);
    if !contact.is_empty() {
        text.push_str(&format!("\n[disturbances.contact]\n{contact}\n"));
    }
    text
}

/// `text` (a copy of the paper's file) with `force.feedback_gain = { surface = gain.0, tracking = gain.1 }`.
pub(crate) fn with_gain(text: &str, gain: (f64, f64)) -> String {
    replaced(
        text,
        "desired = 5.0                   # paper",
        &format!(
            "feedback_gain = {{ surface = {:.1}, tracking = {:.1} }}\ndesired = 5.0                   # paper",
            gain.0, gain.1
        ),
    )
}

/// `text` (a copy of the paper's file) with `tracking.slow_near_bad_regions = { speed, within_m = 0.05 }`
/// (`scenarios/stiff_surface.toml`'s d₀); unchanged for `speed` = 1.
pub(crate) fn with_slowdown(text: &str, speed: f64) -> String {
    if speed == 1.0 {
        return text.to_string();
    }
    replaced(
        text,
        "settle_s = 1.0                  # ours",
        &format!(
            "slow_near_bad_regions = {{ speed = {speed:.3}, within_m = 0.05 }}\nsettle_s = 1.0 # ours"
        ),
    )
}

/// `text` with `from` replaced by `to`; `from` must be there (a changed paper.toml fails loudly here).
fn replaced(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "the scenario no longer holds {from:?}");
    text.replace(from, to)
}
