"""The pattern trace file: a CSV of the FMU's ref.* inputs, with a JSON sidecar, and its reader.

CSV (``write_trace``), one row per sample:

- ``time`` first (s), then the FMU input names exactly as in modelDescription/variables.csv:
  ``ref.q.<JOINT>`` (42, model order), ``ref.base.{x,y,z,roll,pitch,yaw}``, ``ref.zmp.{x,y}``,
  ``ref.contact.{R,L}``;
- then columns for plots and checks, named ``plan.*`` so they cannot collide with an FMU
  variable: ``plan.com.{x,y,z}``, ``plan.com_vel.{x,y}``, ``plan.com_acc.{x,y}`` (the planned
  CoM), ``plan.sole.{R,L}.{x,y,z,yaw}`` (planned sole poses), ``plan.phase`` (0 double support,
  1 right foot only, 2 left foot only), ``plan.com_residual`` (m).

This is the format ``fmpy simulate --input-file`` reads (``fmpy.util.read_csv``): a header line of
comma-separated names, then comma-separated numbers, every value parsed with ``float()``. Hence the
Boolean inputs are written 0 and 1 (``true``/``false`` would not parse; fmpy's ``Input`` casts the
column to fmi2Boolean by the variable's type). fmpy interpolates the continuous Real inputs
linearly between rows and holds the discrete ones (the contacts); its co-simulation loop applies
the inputs with ``after_event=True`` before each doStep, so at a row's time the FMU gets exactly
that row's values. Values are written with 17 significant digits, so they
read back bit for bit. Columns fmpy does not know as inputs (``plan.*``) it ignores.

Sidecar ``<same name>.json``: format version, the columns, the joint names, and the pattern's
metadata (scenario, parameters, z_c, pelvis height, dt, residuals) and its footstep plan.
"""
from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from .footsteps import FootstepPlan
from .generator import Pattern

FORMAT = "hrp4c-walking-pattern"
FORMAT_VERSION = 1
BASE_FIELDS = ("x", "y", "z", "roll", "pitch", "yaw")
SOLE_FIELDS = ("x", "y", "z", "yaw")


def input_columns(joint_names) -> list:
    """The FMU's pattern inputs, in the order of the CSV."""
    return ([f"ref.q.{name}" for name in joint_names]
            + [f"ref.base.{f}" for f in BASE_FIELDS]
            + ["ref.zmp.x", "ref.zmp.y", "ref.contact.R", "ref.contact.L"])


def plan_columns() -> list:
    return (["plan.com.x", "plan.com.y", "plan.com.z",
             "plan.com_vel.x", "plan.com_vel.y", "plan.com_acc.x", "plan.com_acc.y"]
            + [f"plan.sole.{side}.{f}" for side in ("R", "L") for f in SOLE_FIELDS]
            + ["plan.phase", "plan.com_residual"])


def input_table(pattern: Pattern) -> tuple:
    """(names, (N, len(names)) array): the FMU input values of every sample, contacts as 0/1."""
    values = np.hstack([pattern.q, pattern.base, pattern.zmp, pattern.contact.astype(float)])
    return input_columns(pattern.joint_names), values


def sidecar_path(csv_path) -> Path:
    return Path(csv_path).with_suffix(".json")


def write_trace(pattern: Pattern, path) -> tuple:
    """Write `path` (CSV) and its JSON sidecar; returns both paths."""
    path = Path(path)
    names, inputs = input_table(pattern)
    extra = np.hstack([pattern.com, pattern.com_vel, pattern.com_acc,
                       pattern.soles.reshape(len(pattern), 8),
                       pattern.phase[:, None].astype(float), pattern.com_residual[:, None]])
    columns = ["time"] + names + plan_columns()
    table = np.hstack([pattern.time[:, None], inputs, extra])
    # Integers (contacts, phase) as integers, everything else with 17 significant digits.
    integer = {"ref.contact.R", "ref.contact.L", "plan.phase"}
    formats = ["%d" if name in integer else "%.17g" for name in columns]
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savetxt(path, table, fmt=formats, delimiter=",", header=",".join(columns), comments="")
    sidecar = {
        "format": FORMAT,
        "version": FORMAT_VERSION,
        "columns": columns,
        "joint_names": list(pattern.joint_names),
        "metadata": pattern.metadata,
        "plan": pattern.plan.to_dict(),
    }
    json_path = sidecar_path(path)
    json_path.write_text(json.dumps(sidecar, indent=1))
    return path, json_path


def read_trace(path) -> Pattern:
    """The Pattern of a trace file written by ``write_trace`` (CSV and sidecar)."""
    path = Path(path)
    sidecar = json.loads(sidecar_path(path).read_text())
    if sidecar.get("format") != FORMAT or sidecar.get("version") != FORMAT_VERSION:
        raise ValueError(f"{sidecar_path(path)}: not a {FORMAT} v{FORMAT_VERSION} sidecar")
    with open(path, newline="") as f:
        header = next(csv.reader(f))
    header = [name.strip().strip('"') for name in header]
    joint_names = tuple(sidecar["joint_names"])
    expected = ["time"] + input_columns(joint_names) + plan_columns()
    if header != expected:
        raise ValueError(f"{path}: unexpected columns (first difference at "
                         f"{next(i for i, (a, b) in enumerate(zip(header + [''], expected)) if a != b)})")
    table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    column = {name: i for i, name in enumerate(header)}

    def block(names):
        return table[:, [column[n] for n in names]]

    n = len(table)
    return Pattern(
        time=table[:, 0],
        q=block([f"ref.q.{j}" for j in joint_names]),
        base=block([f"ref.base.{f}" for f in BASE_FIELDS]),
        zmp=block(["ref.zmp.x", "ref.zmp.y"]),
        contact=block(["ref.contact.R", "ref.contact.L"]) != 0.0,
        com=block(["plan.com.x", "plan.com.y", "plan.com.z"]),
        com_vel=block(["plan.com_vel.x", "plan.com_vel.y"]),
        com_acc=block(["plan.com_acc.x", "plan.com_acc.y"]),
        soles=block([f"plan.sole.{s}.{f}" for s in ("R", "L") for f in SOLE_FIELDS]).reshape(n, 2, 4),
        com_residual=table[:, column["plan.com_residual"]],
        plan=FootstepPlan.from_dict(sidecar["plan"]),
        joint_names=joint_names,
        metadata=sidecar["metadata"],
    )
