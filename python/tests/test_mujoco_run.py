"""The closed loop in MuJoCo (surfnav.mujoco.run and `python -m surfnav.mujoco run`): the paper's scenario
ends as the acceptance asks and as on the own plant; the scenario's disturbances act on it as on the own
plant; a refused scenario and a failed run get `surfnav run`'s line and exit status."""

import csv
import json
import subprocess
import sys

import numpy as np
import pytest

import surfnav
from surfnav.mujoco import MujocoRunError, real_loop, run
from surfnav.mujoco.export import Options

from conftest import PAPER, ROOT


def mujoco_cli(*args):
    return subprocess.run(
        [sys.executable, "-m", "surfnav.mujoco", *map(str, args)], capture_output=True, text=True, cwd=ROOT
    )


def test_paper_in_mujoco_meets_the_acceptance_and_ends_as_on_the_own_plant(tmp_path, paper_run):
    """All modes to the end, final position error ≤ 1 mm, force within ±0.1 N of F^d, tracking error
    outside bad regions ≤ 1 cm, no collision in MuJoCo, nothing non-finite; and, MuJoCo's dynamics being
    the generated model's and its tuned contact the own plant's spring, the own plant's figures (switch in
    the same period, final position within 1 µm, force within 1 mN)."""
    result = run(PAPER)
    s = result.summary
    own = paper_run.summary
    print(f"MuJoCo: switch {s['approach']['t_switch_s']:.3f} s, final error "
          f"{s['surface']['final_position_error_m'] * 1e3:.4f} mm, force {s['surface']['final_normal_force_n']:.4f} N; "
          f"real-time factor {result.mujoco['real_time_factor']:.1f}")
    assert result.failure is None
    assert s["tracking"]["t_start_s"] is not None
    assert s["surface"]["final_position_error_m"] <= 1e-3
    assert abs(s["surface"]["final_normal_force_n"] - 5.0) <= 0.1
    assert s["tracking"]["max_error_outside_bad_regions_m"] <= 0.01
    assert s["collisions"] == 0 and result.mujoco["collision_steps"] == 0
    assert s["robot"]["plant"].startswith("MuJoCo ")
    for name, values in result.run.log.items():
        if np.asarray(values).dtype.kind == "f" and name != "lyapunov":
            assert np.isfinite(values).all(), name
    assert s["approach"]["t_switch_s"] == pytest.approx(own["approach"]["t_switch_s"], abs=5e-4)
    assert s["surface"]["final_position_error_m"] == pytest.approx(own["surface"]["final_position_error_m"], abs=1e-6)
    assert s["surface"]["final_normal_force_n"] == pytest.approx(own["surface"]["final_normal_force_n"], abs=1e-3)
    assert len(result.run) == len(paper_run)
    written = result.write(tmp_path)
    assert set(json.loads((tmp_path / "summary.json").read_text())) == set(own)
    with open(tmp_path / "log.csv", encoding="utf-8") as f:
        header = next(csv.reader(f))
    own_dir = tmp_path / "own"
    paper_run.write_report(own_dir)
    with open(own_dir / "log.csv", encoding="utf-8") as f:
        assert header == next(csv.reader(f))
    assert (tmp_path / "mjcf.xml").read_text().startswith("<mujoco")
    assert str(tmp_path / "mujoco.json") in written


# Every disturbance the library's loop applies, and a wrench dropout still in force at the end (the run
# fails): noise, 2 ms of measurement and 1 ms of actuation delay, lost readings, joint friction and ripple.
DISTURBED = """
[disturbances]
measurement_delay_s = 0.002
actuation_delay_s = 0.001
[disturbances.noise]
seed = 3
q_rad = 1e-4
qd_rad_s = 1e-3
force_n = 0.05
moment_nm = 0.0
[disturbances.lost_measurements]
seed = 9
probability = 0.002
burst = 2
[disturbances.friction]
viscous_nm_s_rad = [0.1, 0.1, 0.1, 0.1, 0.1, 0.1]
coulomb_nm = [0.2, 0.2, 0.2, 0.1, 0.1, 0.1]
[disturbances.torque_ripple]
fraction = [0.01, 0.01, 0.01, 0.01, 0.01, 0.01]
cycles_per_rad = 6.0
[[disturbances.faults]]
kind = "wrench-dropout"
start_s = 20.0
duration_s = 1000.0
"""


def test_the_disturbances_act_in_mujoco_as_on_the_own_plant_and_a_failed_run_exits_1(tmp_path, cli):
    """With the drives' friction and ripple applied at each RK4 stage from the library's own formula, and
    the delays, losses, noise and faults by the library's loop, MuJoCo's run is the own plant's: the same
    failure line (a fault in force at the end, at the same period) and exit status 1, files written."""
    text = PAPER.read_text().replace("[control]\n", "[control]\ndelay_s = 0.003\nobserver_gain = 30.0\n", 1)
    path = tmp_path / "disturbed.toml"
    path.write_text(text + DISTURBED)
    own = cli("run", path, "--out", tmp_path / "own", "--no-replay", check=False)
    assert own.returncode == 1, own.stderr
    done = mujoco_cli("run", path, "--out", tmp_path / "mujoco", "--no-compare")
    assert done.returncode == 1, done.stderr
    assert done.stderr.strip() == own.stderr.strip()
    assert "Traceback" not in done.stderr
    # The library's run says the same as the command line's exit line.
    assert "error: the run failed: " + surfnav.run(path).failure == own.stderr.strip()
    assert surfnav.run(PAPER).failure is None
    a = json.loads((tmp_path / "own" / "summary.json").read_text())
    b = json.loads((tmp_path / "mujoco" / "summary.json").read_text())
    assert b["sim_time_s"] == a["sim_time_s"]
    assert b["approach"]["t_switch_s"] == a["approach"]["t_switch_s"]
    assert b["faults"] == a["faults"]
    assert b["surface"]["final_position_error_m"] == pytest.approx(a["surface"]["final_position_error_m"], abs=1e-5)


def test_a_refused_scenario_gets_the_line_of_surfnav_run(cli):
    path = ROOT / "tests" / "scenarios" / "invalid" / "eps_e_out_of_range.toml"
    expected = cli("run", path, check=False)
    assert expected.returncode == 2
    line = expected.stderr.strip().splitlines()[-1].removeprefix("error: ")
    with pytest.raises(MujocoRunError) as refused:
        run(path)
    assert str(refused.value) == line
    done = mujoco_cli("run", path, "--out", "/nonexistent/never")
    assert done.returncode == 2
    assert done.stderr.strip() == f"error: {line}"
    missing = mujoco_cli("run", ROOT / "no-such.toml")
    assert missing.returncode == 2 and len(missing.stderr.strip().splitlines()) == 1
    assert "Traceback" not in missing.stderr
    usage = mujoco_cli("run", PAPER, "--contact", "rubber")
    assert usage.returncode == 2 and usage.stderr.startswith("error: ") and len(usage.stderr.strip().splitlines()) == 1


def test_the_stiff_surface_on_a_real_arms_loop_in_mujoco(tmp_path):
    """The real loop's acceptance set (1 ms delay, joint friction, the armature 20 % off, 0.2 N of wrench
    noise; the controller told the delay, with the observer, libfranka's rate limit and F^d fed forward) on
    scenarios/stiff_surface.toml, in MuJoCo: completes, tracking force RMS ≤ 0.1 N, no saturated period,
    the torque rate within 1000 N·m/s, never inside a bad region, nothing touched."""
    path = real_loop.variant(ROOT / "scenarios" / "stiff_surface.toml", tmp_path / "stiff_real_loop.toml")
    result = run(path)
    s = result.summary
    loop = s["real_loop"]
    print(f"MuJoCo, stiff, 1 ms: force RMS {s['tracking']['normal_force_rms_error_n']:.4f} N, clearance "
          f"{s['min_clearance_m'] * 1e3:.3f} mm, saturated {loop['saturated_periods']}")
    assert result.failure is None
    assert s["tracking"]["normal_force_rms_error_n"] <= 0.1
    assert loop["saturated_periods"] == 0 and loop["bad_region_periods"] == 0
    assert loop["max_torque_rate_nm_s"] <= 1000.0 * (1 + 1e-9)
    assert s["collisions"] == 0 and result.mujoco["collision_steps"] == 0


@pytest.mark.parametrize(
    "options, force_rms",
    [(Options(contact="default"), 0.5), (Options(friction=0.3), 0.05)],
    ids=["default-contact", "friction-0.3"],
)
def test_the_force_loop_holds_on_mujocos_own_contact_and_with_friction(options, force_rms):
    """scenarios/paper_force_loop.toml on MuJoCo's default contact (about 2·10⁵ N/m under the believed
    10³ N/m: the loop's fit must find it, or mode B touches down past the sensor's range) and with Coulomb
    friction μ = 0.3 on the tuned contact: completes, the final force within ±0.2 N of F^d, no fault, never
    inside a bad region, nothing touched; the tracking force RMS within a bound that the old loop (integral
    only, fit within 8× K_e, fit while sliding) missed by two decades."""
    result = run(ROOT / "scenarios" / "paper_force_loop.toml", options)
    s = result.summary
    print(f"MuJoCo {options}: final force {s['surface']['final_normal_force_n']:.4f} N, tracking force RMS "
          f"{s['tracking']['normal_force_rms_error_n']:.4f} N, bad-region clearance "
          f"{s['tracking']['min_bad_region_clearance_m'] * 1e3:.3f} mm")
    assert result.failure is None
    assert abs(s["surface"]["final_normal_force_n"] - 5.0) <= 0.2
    assert s["tracking"]["normal_force_rms_error_n"] <= force_rms
    assert s["faults"]["periods"] == 0
    assert s["collisions"] == 0 and result.mujoco["collision_steps"] == 0
