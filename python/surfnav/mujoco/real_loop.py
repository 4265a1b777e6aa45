"""The real loop of the acceptance set (docs/navigation.md, "The real loop"), from the fragments in
scenarios/real_loop/ that the Rust tests read too (tests/suite/support/real_loop_set.rs): 1 ms measurement
delay, joint damping 0.1 N·m·s/rad, Coulomb friction of 2 % of each joint's tau_max, the plant's armature 20 %
above the model's, 0.2 N of wrench noise; the controller told the delay, with the momentum observer,
libfranka's torque-rate limit and F^d fed forward."""

from __future__ import annotations

from pathlib import Path

#: The acceptance set's fragments (one definition, which the Rust tests read too).
FRAGMENTS = "scenarios/real_loop"


def _fragment(root: Path, name: str) -> str:
    return (root / FRAGMENTS / name).read_text()


def variant(scenario: Path, out: Path) -> Path:
    """``scenario`` on the real loop, written to ``out`` (its robot file made absolute); ``out``."""
    text = scenario.read_text()
    if "[control]\n" not in text or any(line.startswith("[disturbances") for line in text.splitlines()):
        raise ValueError(f"{scenario}: expected a [control] section and no [disturbances]")
    root = scenario.parent.parent.resolve()
    control = _fragment(root, "control.toml")
    disturbances = _fragment(root, "plant.toml") + _fragment(root, "wrench_noise.toml")
    text = text.replace("[control]\n", "[control]\n" + control, 1)
    text = text.replace('file = "../', f'file = "{root}/')
    out.write_text(text + "\n" + disturbances)
    return out
