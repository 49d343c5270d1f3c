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


def walk_figure(trace: dict, pattern, path, title: str = "", t_end: float | None = None):
    """Figs. 12-13: top view of CoM and ZMP with the footprints, and their sagittal and lateral
    time series; left the walking pattern (Fig. 12), right the realized walk (Fig. 13), the
    simulator's ground truth (bold) with the stabilizer's own estimate (thin)."""
    t = trace["time"]
    keep = np.ones_like(t, bool) if t_end is None else t <= t_end
    t = t[keep]
    col = {k: v[keep] for k, v in trace.items()}
    k = np.clip(np.rint(t / pattern.dt).astype(int), 0, len(pattern.time) - 1)
    pc, pz = pattern.com[k], pattern.zmp[k]

    fig, axes = plt.subplots(3, 2, figsize=(12, 10), gridspec_kw=dict(height_ratios=[1.3, 1, 1]))
    for j, label in enumerate(("walking pattern", "realized")):
        ax = axes[0, j]
        draw_footprints(ax, pattern.footsteps)
        if j == 0:
            ax.plot(pc[:, 0], pc[:, 1], lw=1.5, label="CoM", **COM_STYLE)
            ax.plot(pz[:, 0], pz[:, 1], lw=1.0, label="ZMP", **ZMP_STYLE)
        else:
            ax.plot(col["truth.com.x"], col["truth.com.y"], lw=1.5, label="CoM", **COM_STYLE)
            ax.plot(col["truth.zmp.x"], col["truth.zmp.y"], lw=1.0, label="ZMP", **ZMP_STYLE)
            ax.plot(col["est.com.x"], col["est.com.y"], lw=0.6, ls=":", color="0.3",
                    label="CoM (stabilizer's estimate)")
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_title(f"{label}: top view")
        ax.legend(loc="upper left", fontsize=8)
        for i, (axis, name) in enumerate((("x", "sagittal"), ("y", "lateral"))):
            ax = axes[1 + i, j]
            if j == 0:
                ax.plot(t, pc[:, i], lw=1.5, label="CoM", **COM_STYLE)
                ax.plot(t, pz[:, i], lw=1.0, label="ZMP", **ZMP_STYLE)
            else:
                ax.plot(t, pc[:, i], lw=0.6, color="0.6", label="CoM pattern")
                ax.plot(t, col[f"truth.com.{axis}"], lw=1.5, label="CoM", **COM_STYLE)
                ax.plot(t, col[f"truth.zmp.{axis}"], lw=1.0, label="ZMP", **ZMP_STYLE)
                ax.plot(t, col[f"ctrl.zmp.{axis}"], lw=0.6, ls="--", color="tab:orange",
                        label="modified ZMP ref. p^{d*}")
            ax.set_xlabel("time [s]")
            ax.set_ylabel(f"{axis} [m]")
            ax.set_title(f"{label}: {name}")
            ax.legend(loc="upper left", fontsize=8)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
