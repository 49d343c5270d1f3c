"""Figures in the style of the paper's: the walking pattern and the realized walk (Figs. 12-13),
the posture while turning (Fig. 16), the step response (Fig. 9), the outdoor walk (Fig. 18).
Every function takes a trace (dict of columns, as pybullet_host.trace.read_trace gives) and
writes one PNG."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402

from robot_model import load_model  # noqa: E402

COM_STYLE = dict(color="black")
ZMP_STYLE = dict(color="tab:red")


def _sole_outline(side, x, y, yaw, sole):
    if side == "L":
        ys = (-sole.y_inner, sole.y_outer)
    else:
        ys = (-sole.y_outer, sole.y_inner)
    corners = np.array([[sole.x_min, ys[0]], [sole.x_max, ys[0]], [sole.x_max, ys[1]],
                        [sole.x_min, ys[1]]])
    c, s = np.cos(yaw), np.sin(yaw)
    return corners @ np.array([[c, s], [-s, c]]) + np.array([x, y])


def draw_footprints(ax, footsteps, color="0.6"):
    sole = load_model().sole
    for f in footsteps:
        ax.add_patch(Polygon(_sole_outline(f.side, f.x, f.y, f.yaw, sole), closed=True,
                             fill=False, edgecolor=color, linewidth=0.8))


def _pattern_columns(pattern, t):
    k = np.clip(np.rint(t / pattern.dt).astype(int), 0, len(pattern.time) - 1)
    return pattern.com[k], pattern.zmp[k]


def _save(fig, path):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _walk_axes(title):
    fig = plt.figure(figsize=(11, 10))
    grid = fig.add_gridspec(3, 1, height_ratios=[1.2, 1, 1])
    axes = [fig.add_subplot(grid[i]) for i in range(3)]
    fig.suptitle(title)
    return fig, axes


def pattern_figure(pattern, path, title="Walking pattern (as the paper's Fig. 12)"):
    """Fig. 12: the pattern's CoM and ZMP, top view with the footprints, then x and y in time."""
    fig, (top, sag, lat) = _walk_axes(title)
    draw_footprints(top, pattern.footsteps)
    top.plot(pattern.com[:, 0], pattern.com[:, 1], lw=1.5, label="CoM", **COM_STYLE)
    top.plot(pattern.zmp[:, 0], pattern.zmp[:, 1], lw=1.0, label="ZMP", **ZMP_STYLE)
    top.set_aspect("equal", adjustable="datalim")
    top.set(xlabel="x [m]", ylabel="y [m]", title="top view")
    top.legend(loc="upper left", fontsize=8)
    for ax, i, name in ((sag, 0, "sagittal x"), (lat, 1, "lateral y")):
        ax.plot(pattern.time, pattern.com[:, i], lw=1.5, label="CoM", **COM_STYLE)
        ax.plot(pattern.time, pattern.zmp[:, i], lw=1.0, label="ZMP", **ZMP_STYLE)
        ax.set(xlabel="time [s]", ylabel=f"{name[-1]} [m]", title=name)
        ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    return _save(fig, path)


def realized_figure(trace: dict, pattern, path, title="Realized walk (as the paper's Fig. 13)",
                    t_end: float | None = None):
    """Fig. 13: the realized CoM and ZMP (the simulator's ground truth, bold), the pattern
    (thin grey) and the modified ZMP reference p^{d*} of the stabilizer (dashed)."""
    t = trace["time"]
    keep = np.ones_like(t, bool) if t_end is None else t <= t_end
    t = t[keep]
    col = {k: v[keep] for k, v in trace.items()}
    pc, pz = _pattern_columns(pattern, t)
    fig, (top, sag, lat) = _walk_axes(title)
    draw_footprints(top, pattern.footsteps)
    top.plot(pc[:, 0], pc[:, 1], lw=0.6, color="0.6", label="CoM pattern")
    top.plot(col["truth.com.x"], col["truth.com.y"], lw=1.5, label="CoM", **COM_STYLE)
    top.plot(col["truth.zmp.x"], col["truth.zmp.y"], lw=1.0, label="ZMP", **ZMP_STYLE)
    top.set_aspect("equal", adjustable="datalim")
    top.set(xlabel="x [m]", ylabel="y [m]", title="top view")
    top.legend(loc="upper left", fontsize=8)
    for ax, i, axis, name in ((sag, 0, "x", "sagittal x"), (lat, 1, "y", "lateral y")):
        ax.plot(t, pc[:, i], lw=0.6, color="0.6", label="CoM pattern")
        ax.plot(t, pz[:, i], lw=0.6, color="tab:pink", label="ZMP pattern")
        ax.plot(t, col[f"truth.com.{axis}"], lw=1.5, label="CoM", **COM_STYLE)
        ax.plot(t, col[f"truth.zmp.{axis}"], lw=1.0, label="ZMP", **ZMP_STYLE)
        ax.plot(t, col[f"ctrl.zmp.{axis}"], lw=0.7, ls="--", color="tab:orange",
                label="modified ZMP reference p^{d*}")
        ax.set(xlabel="time [s]", ylabel=f"{axis} [m]", title=name)
        ax.legend(loc="upper left", fontsize=8, ncol=2)
    fig.tight_layout()
    return _save(fig, path)
