"""The own plant's run and MuJoCo's of one scenario side by side: the summary's figures as table rows."""

from __future__ import annotations

#: The rows of the side-by-side table: label, the summary's keys, the unit's scale and format.
COMPARED = [
    ("switch Φ → B", ("approach", "t_switch_s"), 1.0, "{:.3f} s"),
    ("B converged", ("surface", "t_converged_s"), 1.0, "{:.3f} s"),
    ("final position error", ("surface", "final_position_error_m"), 1e3, "{:.3f} mm"),
    ("final orientation error", ("surface", "final_orientation_error_rad"), 1.0, "{:.5f} rad"),
    ("final normal force", ("surface", "final_normal_force_n"), 1.0, "{:.3f} N"),
    ("tracking max error outside bad regions", ("tracking", "max_error_outside_bad_regions_m"), 1e3, "{:.2f} mm"),
    ("tracking RMS error", ("tracking", "rms_error_m"), 1e3, "{:.2f} mm"),
    ("normal force RMS error", ("tracking", "normal_force_rms_error_n"), 1.0, "{:.3f} N"),
    ("min clearance (spheres)", ("min_clearance_m",), 1e3, "{:.2f} mm"),
    ("collisions (physics steps)", ("collisions",), 1, "{:d}"),
    ("Lyapunov increases", ("lyapunov_increases",), 1, "{:d}"),
    ("simulated time", ("sim_time_s",), 1.0, "{:.2f} s"),
]


def value(summary: dict, keys: tuple, scale, fmt: str) -> str:
    """The figure at ``keys`` of ``summary`` in the row's unit, ``—`` where it has none."""
    v = summary
    for k in keys:
        v = v.get(k) if isinstance(v, dict) else None
        if v is None:
            return "—"
    return fmt.format(int(v) if fmt == "{:d}" else v * scale)


def comparison_rows(own: dict, mj: dict) -> list[tuple[str, str, str]]:
    """(figure, own plant, MuJoCo) of two summaries."""
    return [(label, value(own, keys, scale, fmt), value(mj, keys, scale, fmt)) for label, keys, scale, fmt in COMPARED]


def table(own: dict, mj: dict) -> str:
    """The two summaries side by side as plain text."""
    width = max(len(r[0]) for r in COMPARED)
    lines = [f"{'':{width}}  {'own plant':>14}  {'MuJoCo':>14}"]
    lines += [f"{label:{width}}  {a:>14}  {b:>14}" for label, a, b in comparison_rows(own, mj)]
    return "\n".join(lines) + "\n"
