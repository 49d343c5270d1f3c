"""``python -m robot_model.gain_design``: the LIPM tracking gains K of the FMU's default parameters.

The defaults come from the variable table ``modelDescription/variables.csv`` (the one source of
parameter defaults): ``gravity``, ``lipm.z_c``, ``lipm.T_p``, ``lipm.pole1``, ``lipm.pole2`` and,
if ``lipm.pole3_is_minus_omega`` is true, ``pole3 = -omega_c = -sqrt(g / z_c)`` (IV-C: the stable
pole of the pendulum), else ``lipm.pole3``. Prints the poles, K (eq. 26) and, as a check, the
eigenvalues of ``A - B K`` (eq. 27).

Python API: ``default_gain_parameters(path=VARIABLES_CSV) -> dict`` with keys
``z_c, T_p, p1, p2, p3, g`` (the argument names of ``lipm_gains``), and ``main(argv)``.
"""
import argparse
import csv
import math
from pathlib import Path

import numpy as np

from .lipm_gains import lipm_gains, lipm_matrices

VARIABLES_CSV = Path(__file__).resolve().parents[1] / "modelDescription" / "variables.csv"


def _starts(path: Path) -> dict:
    with open(path, newline="") as stream:
        return {row["name"]: row["start"] for row in csv.DictReader(stream)}


def default_gain_parameters(path=VARIABLES_CSV) -> dict:
    start = _starts(Path(path))
    g, z_c = float(start["gravity"]), float(start["lipm.z_c"])
    if start["lipm.pole3_is_minus_omega"].strip().lower() == "true":
        p3 = -math.sqrt(g / z_c)
    else:
        p3 = float(start["lipm.pole3"])
    return dict(z_c=z_c, T_p=float(start["lipm.T_p"]), p1=float(start["lipm.pole1"]),
                p2=float(start["lipm.pole2"]), p3=p3, g=g)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--variables", type=Path, default=VARIABLES_CSV,
                        help="variable table with the parameter defaults")
    args = parser.parse_args(argv)
    p = default_gain_parameters(args.variables)
    K = lipm_gains(**p)
    A, B = lipm_matrices(p["z_c"], p["T_p"], p["g"])
    eig = np.sort(np.linalg.eigvals(A - np.outer(B, K)).real)
    poles = np.sort([p["p1"], p["p2"], p["p3"]])
    print(f"g = {p['g']!r} m/s^2, z_c = {p['z_c']!r} m, T_p = {p['T_p']!r} s "
          f"(omega_c = {math.sqrt(p['g'] / p['z_c'])!r} 1/s)")
    print(f"poles        = {p['p1']!r}, {p['p2']!r}, {p['p3']!r}")
    print(f"K            = [{', '.join(repr(float(k)) for k in K)}]   (u = p^d* = K (x^d - x) + p^d, eq. 26)")
    print(f"eig(A - B K) = {', '.join(repr(float(e)) for e in eig)}   "
          f"(max |error| {np.max(np.abs(eig - poles)):.1e})")


if __name__ == "__main__":
    main()
