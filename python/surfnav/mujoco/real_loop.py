"""The real loop of the acceptance set (docs/navigation.md, "The real loop"), as the Rust tests define it in
tests/suite/support/real_loop_set.rs: 1 ms measurement delay, joint damping 0.1 N·m·s/rad, Coulomb friction of
2 % of each joint's tau_max, the plant's armature 20 % above the model's, 0.2 N of wrench noise; the controller
told the delay, with the momentum observer, libfranka's torque-rate limit and F^d fed forward."""

from __future__ import annotations

from pathlib import Path

#: The controller's keys, added to the scenario's ``[control]``.
CONTROL = ("delay_s = 0.001\nobserver_gain = 100.0\ntorque_rate_limit_nm_s = 1000.0\n"
           "desired_force_feedforward = true\n")
#: The plant's loop, appended to the scenario.
DISTURBANCES = """
[disturbances]
measurement_delay_s = 0.001
[disturbances.friction]
viscous_nm_s_rad = [0.1, 0.1, 0.1, 0.1, 0.1, 0.1]
coulomb_tau_max_fraction = 0.02
[disturbances.model_error]
armature_fraction = [0.2, 0.2, 0.2, 0.2, 0.2, 0.2]
[disturbances.noise]
seed = 1
q_rad = 0.0
qd_rad_s = 0.0
force_n = 0.2
moment_nm = 0.0
[sensors]
convergence_filter_s = 0.05
"""


def variant(scenario: Path, out: Path) -> Path:
    """``scenario`` on the real loop, written to ``out`` (its robot file made absolute); ``out``."""
    text = scenario.read_text()
    if "[control]\n" not in text or any(line.startswith("[disturbances") for line in text.splitlines()):
        raise ValueError(f"{scenario}: expected a [control] section and no [disturbances]")
    text = text.replace("[control]\n", "[control]\n" + CONTROL, 1)
    text = text.replace('file = "../', f'file = "{scenario.parent.parent.resolve()}/')
    out.write_text(text + DISTURBANCES)
    return out
