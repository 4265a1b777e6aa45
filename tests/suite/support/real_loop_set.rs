//! The real loop of issue 26's acceptance, one definition for `tests/suite/real_loop.rs` and DELAY.md's
//! last section (`examples/delay_margin/real_loop.rs` includes this file): the plant's loop — a
//! measurement delay, joint damping 0.1 N·m·s/rad, Coulomb friction of 2 % of each joint's tau_max, the
//! motor armature 20 % above the model's, the noise of `tests/scenarios/noise/noise.toml` — and the
//! controller's keys for it.

use std::path::Path;

use surfnav::scenario::Scenario;

/// The plant's real loop without noise, with the measurement delay `delay_s` (s) and `extra` (more
/// `[disturbances]` sections, or nothing).
pub(crate) fn real_loop(delay_s: f64, extra: &str) -> String {
    format!(
        "\n[disturbances]\nmeasurement_delay_s = {delay_s}\n\
         [disturbances.friction]\nviscous_nm_s_rad = [0.1, 0.1, 0.1, 0.1, 0.1, 0.1]\n\
         coulomb_tau_max_fraction = 0.02\n\
         [disturbances.model_error]\narmature_fraction = [0.2, 0.2, 0.2, 0.2, 0.2, 0.2]\n{extra}\n"
    )
}

/// The wrench noise of `tests/scenarios/noise/noise.toml` (0.2 N on each force component), with its
/// convergence filter.
pub(crate) const WRENCH_NOISE: &str = "[disturbances.noise]\nseed = 1\nq_rad = 0.0\nqd_rad_s = 0.0\n\
                                force_n = 0.2\nmoment_nm = 0.0\n[sensors]\nconvergence_filter_s = 0.05\n";

/// The whole noise of `tests/scenarios/noise/noise.toml`: the wrench's and 1 mrad, 10 mrad/s on the joints.
#[allow(dead_code)] // the tests' alone
pub(crate) const FULL_NOISE: &str = "[disturbances.noise]\nseed = 1\nq_rad = 1e-3\nqd_rad_s = 1e-2\n\
                              force_n = 0.2\nmoment_nm = 0.0\n[sensors]\nconvergence_filter_s = 0.05\n";

/// K_O of the momentum observer, 1/s. It must undo Coulomb friction of 2 % of tau_max in mode Φ, where
/// the field's torque near the belt is of that size and reverses (docs/navigation.md, "Momentum
/// observer", has the sweeps that chose it).
pub(crate) const OBSERVER_GAIN: f64 = 100.0;

/// The controller's keys for the real loop: told `told_s` of delay, libfranka's torque-rate limit of
/// 1000 N·m/s, the momentum observer ([`OBSERVER_GAIN`]: joint friction and the armature's error), F^d
/// fed forward for the measured normal force (the sensor's noise kept out of the torque), and `extra`.
pub(crate) fn told(told_s: f64, extra: &str) -> String {
    format!(
        "delay_s = {told_s}\nobserver_gain = {OBSERVER_GAIN:.1}\ntorque_rate_limit_nm_s = 1000.0\n\
         desired_force_feedforward = true\n{extra}"
    )
}

/// `scenarios/<name>` with the `[control]` keys `control` and the sections `disturbances`; the first
/// problem as the error (a file with disturbances of its own, no `[control]`, a value refused).
pub(crate) fn variant(name: &str, control: &str, disturbances: &str) -> Result<Scenario, String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let text = std::fs::read_to_string(dir.join(name)).map_err(|e| format!("{name}: {e}"))?;
    let marker = "[control]\n";
    if !text.contains(marker) || text.lines().any(|l| l.starts_with("[disturbances")) {
        return Err(format!(
            "{name}: expected a [control] section and no [disturbances]"
        ));
    }
    let mut text = text.replacen(marker, &format!("{marker}{control}\n"), 1);
    text.push_str(disturbances);
    Scenario::from_toml_str(&text, Some(&dir)).map_err(|e| format!("{name}: {e}"))
}
