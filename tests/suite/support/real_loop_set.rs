//! The real loop of issue 26's acceptance, one definition for `tests/suite/real_loop.rs` and DELAY.md's
//! last section (`examples/delay_margin/real_loop.rs` includes this file): the plant's loop — a
//! measurement delay, joint damping 0.1 N·m·s/rad, Coulomb friction of 2 % of each joint's tau_max, the
//! motor armature 20 % above the model's, the noise of `tests/scenarios/noise/noise.toml` — and the
//! controller's keys for it. The values are `scenarios/real_loop/`'s, which the MuJoCo report reads too.

use std::path::Path;

use surfnav::scenario::Scenario;

/// The plant's side of the real loop, with its 1 ms delay (`scenarios/real_loop/plant.toml`).
const PLANT: &str = include_str!("../../../scenarios/real_loop/plant.toml");
/// The controller's keys, told 1 ms (`scenarios/real_loop/control.toml`).
const CONTROL: &str = include_str!("../../../scenarios/real_loop/control.toml");

/// `text` with its one line `line` replaced by `by` (a fragment's own value, changed for one test).
fn with_line(text: &str, line: &str, by: &str) -> String {
    assert_eq!(
        text.lines().filter(|l| *l == line).count(),
        1,
        "the fragment has no single line {line:?}"
    );
    text.lines()
        .map(|l| if l == line { by } else { l })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

/// The plant's real loop without noise, with the measurement delay `delay_s` (s) and `extra` (more
/// `[disturbances]` sections, or nothing).
pub(crate) fn real_loop(delay_s: f64, extra: &str) -> String {
    let plant = with_line(
        PLANT,
        "measurement_delay_s = 0.001",
        &format!("measurement_delay_s = {delay_s}"),
    );
    format!("\n{plant}{extra}\n")
}

/// The wrench noise of `scenarios/real_loop/wrench_noise.toml` (0.2 N on each force component), with its
/// convergence filter.
pub(crate) const WRENCH_NOISE: &str =
    include_str!("../../../scenarios/real_loop/wrench_noise.toml");

/// The whole noise of `tests/scenarios/noise/noise.toml`: [`WRENCH_NOISE`] and 1 mrad, 10 mrad/s on the
/// joints.
#[allow(dead_code)] // the tests' alone
pub(crate) fn full_noise() -> String {
    let joints = with_line(WRENCH_NOISE, "q_rad = 0.0", "q_rad = 1e-3");
    with_line(&joints, "qd_rad_s = 0.0", "qd_rad_s = 1e-2")
}

/// K_O of the momentum observer, 1/s, as `scenarios/real_loop/control.toml` sets it.
#[allow(dead_code)] // DELAY.md's alone
pub(crate) fn observer_gain() -> f64 {
    let keys: toml::Table = toml::from_str(CONTROL).expect("control.toml is TOML");
    keys["observer_gain"]
        .as_float()
        .expect("observer_gain is a number")
}

/// The controller's keys for the real loop (`scenarios/real_loop/control.toml`: the momentum observer,
/// libfranka's torque-rate limit of 1000 N·m/s, F^d fed forward), told `told_s` of delay, and `extra`.
pub(crate) fn told(told_s: f64, extra: &str) -> String {
    let control = with_line(CONTROL, "delay_s = 0.001", &format!("delay_s = {told_s}"));
    format!("{control}{extra}")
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
