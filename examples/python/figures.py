# %% [markdown]
# # The paper's scenario from Python
#
# The README's figures (docs/figures/: the scene, the path on the surface, the tracking error, the normal
# force, the position and the joint angles, the paper's Figs. 5–9) drawn with matplotlib from
# `surfnav.run()`: the same run `surfnav run` makes, its log as NumPy arrays in the world frame.
#
# Run it as a script (`make python-example`, or `python examples/python/figures.py [OUT_DIR]` with the
# package installed and examples/python/requirements.txt), or cell by cell (`# %%`) in an editor that
# reads them. It writes each figure as OUT_DIR/NAME.png (default out/python-figures/).

# %%
import sys
from pathlib import Path

import matplotlib

if __name__ == "__main__" and "ipykernel" not in sys.modules:
    matplotlib.use("Agg")  # a script writes files; a notebook shows the figures inline
import matplotlib.pyplot as plt
import numpy as np

import surfnav

OUT = Path(sys.argv[1]) if len(sys.argv) > 1 and not sys.argv[1].startswith("-") else Path("out/python-figures")
OUT.mkdir(parents=True, exist_ok=True)

# The paper's colours for x, y, z (and q1…q6), as the Rust report draws them.
COLOURS = ["tab:blue", "tab:red", "tab:green", "tab:purple", "tab:orange", "tab:brown"]
MODE_COLOURS = {"approach": "tab:blue", "surface": "tab:orange", "tracking": "tab:green", "fault": "tab:red"}


def save(fig, name):
    fig.tight_layout()
    fig.savefig(OUT / f"{name}.png", dpi=120)
    print(f"wrote {OUT / name}.png")


# %% [markdown]
# ## The run
# `surfnav.run()` runs the embedded paper scenario (a path or TOML text runs another); `run.summary` is the
# dict of `summary.json`, `run.table()` the table `surfnav run` prints.

# %%
run = surfnav.run()
print(run.table())
t, mode = run.t, run.mode
switches = [t[i] for i in range(1, len(t)) if mode[i] != mode[i - 1]]


def mark_switches(ax):
    for s in switches:
        ax.axvline(s, color="0.6", lw=0.8, ls=":")


# %% [markdown]
# ## The scene (Fig. 5): surface, obstacles, bad regions and the end-effector path, by mode

# %%
def ellipsoid_mesh(e, n_u=24, n_v=12):
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, n_u), np.linspace(0, np.pi, n_v))
    local = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)], axis=-1) * e["axes"]
    world = local @ e["rotation"].T + e["center"]
    return world[..., 0], world[..., 1], world[..., 2]


def sphere_mesh(center, radius, n=12):
    return ellipsoid_mesh({"center": center, "axes": np.full(3, radius), "rotation": np.eye(3)}, n, n // 2)


def clipped(mesh, lo, hi):
    """The mesh with its points outside the box [lo, hi] left out (NaN: matplotlib does not clip 3-D plots)."""
    x, y, z = (np.array(c, dtype=float) for c in mesh)
    outside = np.zeros(x.shape, dtype=bool)
    for c, l, h in zip((x, y, z), lo, hi):
        outside |= (c < l) | (c > h)
    for c in (x, y, z):
        c[outside] = np.nan
    return x, y, z


def draw_scene(ax, zoom=False):
    world = run.world
    tracking = mode == "tracking"
    # The box seen, with equal scales on the three axes: the piece of the surface the end effector moves on
    # (modes B and tracking) when zoomed, else the whole scene.
    surface = np.stack(ellipsoid_mesh(world["surface"]), axis=-1).reshape(-1, 3)
    if zoom:
        seen, margin = np.concatenate([run.p[(mode == "surface") | tracking], run.reference[tracking]]), 0.06
    else:
        centres = [np.reshape(o["center"], (1, 3)) for o in world["obstacles"]]
        seen, margin = np.concatenate([run.p, surface] + centres), 0.05
    lo, hi = seen.min(axis=0) - margin, seen.max(axis=0) + margin

    ax.plot_wireframe(*clipped(ellipsoid_mesh(world["surface"], 64 if zoom else 24, 32 if zoom else 12), lo, hi),
                      color="tab:cyan", lw=0.4, alpha=0.8, label="surface")
    for o in world["obstacles"]:
        ax.plot_wireframe(*clipped(ellipsoid_mesh(o, 16, 8), lo, hi), color="tab:gray", lw=0.6)
    for i, b in enumerate(world["bad_regions"]):
        if np.all(b["center"] + b["radius"] > lo) and np.all(b["center"] - b["radius"] < hi):
            ax.plot_surface(*sphere_mesh(b["center"], b["radius"], 24), color="tab:red", alpha=0.45, lw=0,
                            label="bad regions" if i == 0 else None)
    for name, colour in MODE_COLOURS.items():
        sel = mode == name
        if sel.any():
            ax.plot(*clipped(run.p[sel].T, lo, hi), color=colour, lw=1.5, label=f"path ({name})")
    ax.plot(*run.reference[tracking].T, color="k", lw=0.8, ls="--", label="tracking reference")
    if not zoom:
        ax.scatter(*run.p[0], color="k", s=15)
        ax.text(*run.p[0], " p(0)")
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(hi - lo)
    ax.view_init(elev=20, azim=-80)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.legend(loc="upper left", fontsize=7)


fig = plt.figure(figsize=(8, 6))
ax = fig.add_subplot(projection="3d")
draw_scene(ax)
ax.set_title("Scene: surface, obstacles and end-effector path")
save(fig, "scene_3d")

fig = plt.figure(figsize=(8, 6))
ax = fig.add_subplot(projection="3d")
draw_scene(ax, zoom=True)
ax.set_title("On the surface (zoomed): path, reference and bad regions")
save(fig, "scene_3d_surface")

# %% [markdown]
# ## Tracking error (Fig. 9): p − p_d(t) with the ±ε band; red where the reference is in a bad region

# %%
tracking = mode == "tracking"
tt = t[tracking]
e = run.p[tracking] - run.reference[tracking]
eps = run.world["epsilon"]
fig, ax = plt.subplots(figsize=(9, 4.5))
ax.axhspan(-eps, eps, color="tab:green", alpha=0.12, label=f"±ε = ±{eps} m")
inside = run.reference_in_bad_region[tracking]
ax.fill_between(tt, 0, 1, where=inside, color="tab:red", alpha=0.15,
                transform=ax.get_xaxis_transform(), label="reference in a bad region")
for k, axis in enumerate("xyz"):
    ax.plot(tt, e[:, k], color=COLOURS[k], lw=1, label=f"e_{axis}")
ax.plot(tt, np.linalg.norm(e, axis=1), color="k", lw=1.2, label="‖e‖")
ax.set(title="Tracking error p − p_d(t)", xlabel="t (s)", ylabel="error (m)")
ax.legend(fontsize=8, ncol=3)
save(fig, "tracking_error")

# %% [markdown]
# ## Normal force against F^d

# %%
fig, ax = plt.subplots(figsize=(9, 4.5))
ax.plot(t, run.force, color=COLOURS[0], lw=1, label="normal force F")
ax.plot(t, run.desired_force, color=COLOURS[1], lw=1, ls="--", label="desired force Fᵈ")
mark_switches(ax)
ax.set(title="Normal contact force", xlabel="t (s)", ylabel="force (N)")
ax.legend(fontsize=8)
save(fig, "normal_force")

# %% [markdown]
# ## End-effector position (Fig. 7), with the reference the controller steers to, dashed

# %%
fig, ax = plt.subplots(figsize=(9, 4.5))
for k, axis in enumerate("xyz"):
    ax.plot(t, run.p[:, k], color=COLOURS[k], lw=1.2, label=axis)
    ax.plot(t, run.reference[:, k], color=COLOURS[k], lw=0.8, ls="--", label=f"{axis} reference")
mark_switches(ax)
ax.set(title="End-effector position (world frame)", xlabel="t (s)", ylabel="position (m)")
ax.legend(fontsize=8, ncol=2)
save(fig, "position")

# %% [markdown]
# ## Joint angles (Fig. 8)

# %%
fig, ax = plt.subplots(figsize=(9, 4.5))
for k in range(6):
    ax.plot(t, run.q[:, k], color=COLOURS[k], lw=1.2, label=f"q{k + 1}")
mark_switches(ax)
ax.set(title="Joint angles", xlabel="t (s)", ylabel="angle (rad)")
ax.legend(fontsize=8, ncol=3)
save(fig, "joints")

# %% [markdown]
# ## The figures of merit
# The same numbers as the README's table, from the summary dict.

# %%
s = run.summary
print(f"switch Φ → B at {s['approach']['t_switch_s']:.3f} s, "
      f"final normal force {s['surface']['final_normal_force_n']:.3f} N, "
      f"tracking RMS error {1e3 * s['tracking']['rms_error_m']:.2f} mm, "
      f"min clearance {1e3 * s['min_clearance_m']:.2f} mm")
