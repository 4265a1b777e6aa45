"""The overlay of the own plant's run and MuJoCo's: normal force, position error, tracking error, modes."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def overlay(own, mujoco_run, path, title: str = "") -> Path:
    """Draws the two runs (``surfnav.Run`` each) one over the other into ``path`` (PNG) and returns it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs = (("own plant", own, "C0", "-"), ("MuJoCo", mujoco_run, "C3", "--"))
    fig, axes = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    for label, r, colour, style in runs:
        t = np.asarray(r.t)
        error = np.linalg.norm(np.asarray(r.p) - np.asarray(r.reference), axis=1)
        tracking = np.where(np.asarray(r.mode) == "tracking", error, np.nan)
        axes[0].plot(t, r.force, style, color=colour, lw=1, label=label)
        axes[1].semilogy(t, np.maximum(error, 1e-7), style, color=colour, lw=1, label=label)
        axes[2].plot(t, tracking * 1e3, style, color=colour, lw=1, label=label)
        axes[3].step(t, r.mode_code, style, color=colour, lw=1, where="post", label=label)
    axes[0].plot(own.t, own.desired_force, ":", color="k", lw=1, label="F^d")
    axes[0].set_ylabel("normal force (N)")
    axes[1].set_ylabel("‖p − p_ref‖ (m)")
    axes[2].set_ylabel("tracking error (mm)")
    axes[3].set_yticks([0, 1, 2, 3], ["Φ", "B", "tracking", "fault"])
    axes[3].set_ylabel("mode")
    axes[3].set_xlabel("t (s)")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    if title:
        axes[0].set_title(title)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
