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


def fig9_step_response(responses: dict, path, window: float = 3.0,
                       title="Step response of the controlled robot (as the paper's Fig. 9)"):
    """Fig. 9: per axis (columns), the CoM and ZMP responses to the p_aux step, the plant
    (the simulator's ground truth, bold CoM, red ZMP) against the model of eq. 22-23 with the
    identified T_p (thin CoM, broken red ZMP); below, the CoM speed, plant (bold) and model
    (thin). `responses` is validation.step_response.analyse's result: {axis: {"truth": Response,
    "fit": Fit, ...}}, responses in m and m/s."""
    axes_names = [a for a in ("x", "y") if a in responses]
    fig, grid = plt.subplots(2, len(axes_names), figsize=(6 * len(axes_names), 7),
                             squeeze=False, sharex=True)
    fig.suptitle(title)
    for j, axis in enumerate(axes_names):
        r, f = responses[axis]["truth"], responses[axis]["fit"]
        keep = r.tau <= window + 1e-9
        tau, out = r.tau[keep], f.output[keep]
        top, low = grid[0, j], grid[1, j]
        top.plot(tau, 1000 * r.com[keep], lw=2.0, label="CoM, plant", **COM_STYLE)
        top.plot(tau, 1000 * r.zmp[keep], lw=1.5, label="ZMP, plant", **ZMP_STYLE)
        top.plot(tau, 1000 * out[:, 0], lw=0.8, color="0.4", label="CoM, model")
        top.plot(tau, 1000 * out[:, 2], lw=1.0, ls="--", color="tab:red", label="ZMP, model")
        fd = responses[axis].get("fit_damp")
        if fd is not None:
            od = fd.output[keep]
            top.plot(tau, 1000 * od[:, 0], lw=0.8, ls=":", color="tab:blue",
                     label="CoM, damping-law model")
            top.plot(tau, 1000 * od[:, 2], lw=0.8, ls=":", color="tab:purple",
                     label="ZMP, damping-law model")
        top.axhline(0.0, color="0.8", lw=0.5)
        top.set(ylabel=f"{axis} [mm]",
                title=f"{'sagittal' if axis == 'x' else 'lateral'} {axis}: model T_p = "
                      f"{1000 * f.params['T_p']:.1f} ms, z_c = {f.params['z_c']:.2f} m")
        top.legend(loc="best", fontsize=8)
        low.plot(tau, 1000 * r.com_vel[keep], lw=2.0, label="CoM speed, plant", **COM_STYLE)
        low.plot(tau, 1000 * out[:, 1], lw=0.8, color="0.4", label="CoM speed, model")
        if fd is not None:
            low.plot(tau, 1000 * od[:, 1], lw=0.8, ls=":", color="tab:blue",
                     label="CoM speed, damping-law model")
        low.axhline(0.0, color="0.8", lw=0.5)
        low.set(xlabel="time after the step [s]", ylabel=f"d{axis}/dt [mm/s]")
        low.legend(loc="best", fontsize=8)
    fig.tight_layout()
    return _save(fig, path)


# --- outdoor walk (Fig. 18), written for validation/outdoor.py --------------------------------

def fig18_outdoor(traces: dict, path, slope_start: float | None = None,
                  slope_deg: float | None = None,
                  title="Outdoor walk (as the paper's Fig. 18)"):
    """Fig. 18 for each terrain of the outdoor section: (a) the sagittal CoM and ZMP (ground
    truth) against time with the stabilizer on (bold) and off (thin), the pattern (grey);
    (b) the foot pitch control angle of eq. 17 (ctrl.foot.{R,L}.pitch) with the stabilizer on.
    `traces` maps (terrain name, stabilizer on) -> (trace dict, pattern)."""
    names = list(dict.fromkeys(k[0] for k in traces))
    fig, axes = plt.subplots(len(names), 2, figsize=(13, 4.2 * len(names)), squeeze=False)
    fig.suptitle(title)
    for row, name in zip(axes, names):
        a, b = row
        for on, lw, alpha in ((True, 1.6, 1.0), (False, 0.8, 0.7)):
            if (name, on) not in traces:
                continue
            tr, pattern = traces[(name, on)]
            t = tr["time"]
            tag = "on" if on else "off"
            if on:
                pc, pz = _pattern_columns(pattern, t)
                a.plot(t, pc[:, 0], lw=0.6, color="0.6", label="CoM pattern")
                a.plot(t, pz[:, 0], lw=0.6, color="tab:pink", label="ZMP pattern")
            a.plot(t, tr["truth.com.x"], lw=lw, alpha=alpha, color="black",
                   ls="-" if on else "--", label=f"CoM ({tag})")
            a.plot(t, tr["truth.zmp.x"], lw=lw * 0.7, alpha=alpha, color="tab:red",
                   ls="-" if on else "--", label=f"ZMP ({tag})")
            if on:
                for side, color in (("R", "tab:blue"), ("L", "tab:green")):
                    b.plot(t, np.degrees(tr[f"ctrl.foot.{side}.pitch"]), lw=1.0, color=color,
                           label=f"{side} foot pitch control")
                if name == "slope" and slope_start is not None:
                    cross = np.nonzero(tr["truth.com.x"] >= slope_start)[0]
                    if len(cross):
                        for ax in (a, b):
                            ax.axvline(t[cross[0]], color="0.3", lw=0.8, ls=":")
                        a.text(t[cross[0]], a.get_ylim()[0], " CoM over slope start",
                               fontsize=7, va="bottom")
                    if slope_deg is not None:
                        b.axhline(-slope_deg, color="0.5", lw=0.6, ls="--")
                        b.axhline(slope_deg, color="0.5", lw=0.6, ls="--")
        a.set(xlabel="time [s]", ylabel="x [m]",
              title=f"(a) {name}: CoM and ZMP in the walking direction")
        a.legend(loc="upper left", fontsize=7, ncol=2)
        b.set(xlabel="time [s]", ylabel="angle [deg]",
              title=f"(b) {name}: foot pitch control (eq. 17), stabilizer on")
        b.legend(loc="upper left", fontsize=7)
    fig.tight_layout()
    return _save(fig, path)


def fig15_turn_topview(trace: dict, pattern, path,
                       title="CoM and ZMP while turning 90 degrees (as the paper's Fig. 15)"):
    """Fig. 15: top view of the turn with the footprints; left the pattern's CoM (bold black)
    and ZMP (red), right the realized ones (the simulator's ground truth); arrows along the
    CoM show the direction of motion."""
    t = trace["time"]
    pc, pz = _pattern_columns(pattern, t)
    fig, (ax_p, ax_r) = plt.subplots(1, 2, figsize=(12, 6))
    fig.suptitle(title)
    for ax, com, zmp, name in ((ax_p, pc[:, :2], pz, "pattern"),
                               (ax_r, np.stack([trace["truth.com.x"], trace["truth.com.y"]], 1),
                                np.stack([trace["truth.zmp.x"], trace["truth.zmp.y"]], 1),
                                "realized (stabilizer on)")):
        draw_footprints(ax, pattern.footsteps)
        ax.plot(com[:, 0], com[:, 1], lw=2.0, label="CoM", **COM_STYLE)
        ax.plot(zmp[:, 0], zmp[:, 1], lw=0.8, label="ZMP", **ZMP_STYLE)
        n = len(com)
        for i in np.linspace(0, n - 2, 8).astype(int)[1:-1]:
            j = min(i + 20, n - 1)
            if np.hypot(*(com[j] - com[i])) > 1e-3:
                ax.annotate("", xy=com[j], xytext=com[i],
                            arrowprops=dict(arrowstyle="->", color="black", lw=1.2))
        ax.set_aspect("equal", adjustable="datalim")
        ax.set(xlabel="x [m]", ylabel="y [m]", title=name)
        ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    return _save(fig, path)


def fig16_posture(trace: dict, path, title="Posture while turning 90 degrees "
                                           "(as the paper's Fig. 16)"):
    """Fig. 16: roll, pitch and yaw (deg) of the chest (realized bold, pattern thin) and of
    the pelvis (realized dashed bold, pattern dashed thin). The pattern's chest has the
    pelvis's attitude (the pattern's chest joints are 0), so both pattern lines are the
    pattern's pelvis attitude ref.base.*; realized: truth.chest.* and truth.body.*."""
    t = trace["time"]
    fig, axes = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    fig.suptitle(title)
    for ax, a in zip(axes, ("roll", "pitch", "yaw")):
        ref = trace[f"ref.base.{a}"]
        chest, pelvis = trace[f"truth.chest.{a}"], trace[f"truth.body.{a}"]
        if a == "yaw":
            ref, chest, pelvis = np.unwrap(ref), np.unwrap(chest), np.unwrap(pelvis)
        ax.plot(t, np.degrees(chest), lw=2.0, color="black", label="chest, realized")
        ax.plot(t, np.degrees(ref), lw=0.8, color="black", label="chest, pattern")
        ax.plot(t, np.degrees(pelvis), lw=2.0, ls="--", color="tab:blue", label="pelvis, realized")
        ax.plot(t, np.degrees(ref), lw=0.8, ls="--", color="tab:blue", label="pelvis, pattern")
        ax.set(ylabel=f"{a} [deg]")
        ax.legend(loc="best", fontsize=8, ncol=2)
    axes[-1].set(xlabel="time [s]")
    fig.tight_layout()
    return _save(fig, path)
