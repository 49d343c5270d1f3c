"""``python -m robot_model.codegen --out DIR``: the C code of the FMU's kinematics and gain design.

Writes, from the model file alone:

- ``DIR/hrp4c_kinematics.c``, ``DIR/hrp4c_kinematics.h``: CasADi-generated C99 (``casadi_int``
  = ``int``, no mex, no main) of ``hrp4c_fk``, ``hrp4c_fk_tick`` (the lean forward kinematics of
  ``robot_model.tick_kinematics``: one posture, and both postures of a tick),
  ``hrp4c_leg_ik_right``, ``hrp4c_leg_ik_left``, ``hrp4c_chest_ik``, ``hrp4c_lipm_gains``, each
  with the CasADi calling convention
  ``int f(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem)``
  and ``f_work(&sz_arg, &sz_res, &sz_iw, &sz_w)`` (also ``f_SZ_ARG`` ... ``f_SZ_W`` macros).
  Matrices are 9 doubles, column-major.
- ``DIR/hrp4c_model.h``: the robot figures (``robot_model.model_header``).

Python API: ``kinematics_functions() -> list[casadi.Function]`` (the six, in that order) and
``generate(out_dir) -> list[Path]``. The output is a pure function of the model file and the
CasADi version (no dates, no paths), so regenerating gives identical files.
"""
import argparse
from pathlib import Path

import casadi as ca

from .chest_ik import chest_ik_function
from .leg_ik import leg_ik_function
from .lipm_gains import lipm_gains_function
from .model_header import model_header
from .tick_kinematics import fk_tick_function, lean_fk_function
from .urdf_model import load_model

KINEMATICS_NAME = "hrp4c_kinematics"
MODEL_HEADER_NAME = "hrp4c_model.h"
CODEGEN_OPTIONS = {
    "with_header": True,
    "casadi_int": "int",
    "mex": False,
    "main": False,
    "verbose": False,
    # Plain symbols: the FMU is built with -fvisibility=hidden and exports only the FMI API.
    "with_export": False,
}
# CasADi gives every function the full signature (iw, w, mem) even where it does not use it;
# the Makefile builds with -Wall -Wextra.
UNUSED_PARAMETER_PRAGMA = (
    "\n/* Added by robot_model.codegen: the CasADi signature has parameters an SX function does\n"
    " * not use. */\n"
    "#if defined(__GNUC__)\n"
    "#pragma GCC diagnostic ignored \"-Wunused-parameter\"\n"
    "#endif\n"
)


def kinematics_functions() -> list:
    return [lean_fk_function(), fk_tick_function(), leg_ik_function("right"),
            leg_ik_function("left"), chest_ik_function(), lipm_gains_function()]


def _after_banner(text: str, insert: str) -> str:
    """Insert `insert` after CasADi's leading comment block."""
    end = text.index("*/") + 2
    return text[:end] + "\n" + insert + text[end:]


def generate(out_dir) -> list:
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    generator = ca.CodeGenerator(f"{KINEMATICS_NAME}.c", CODEGEN_OPTIONS)
    for function in kinematics_functions():
        generator.add(function)
    generator.generate(str(out_dir) + "/")

    source = out_dir / f"{KINEMATICS_NAME}.c"
    source.write_text(_after_banner(source.read_text(), UNUSED_PARAMETER_PRAGMA))
    header = out_dir / f"{KINEMATICS_NAME}.h"
    guard = f"{KINEMATICS_NAME.upper()}_H"
    header.write_text(_after_banner(header.read_text(), f"#ifndef {guard}\n#define {guard}\n")
                      + f"#endif /* {guard} */\n")
    model = out_dir / MODEL_HEADER_NAME
    model.write_text(model_header(load_model()))
    return [source, header, model]


def work_sizes(header: Path) -> dict:
    """{function: {"SZ_ARG": n, ...}} from the ``*_SZ_*`` macros of the generated header (the C
    functions keep their intermediates in locals, so their SZ_W differs from the CasADi VM's)."""
    sizes = {}
    for line in header.read_text().splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[0] == "#define" and "_SZ_" in parts[1]:
            function, size = parts[1].rsplit("_SZ_", 1)
            sizes.setdefault(function, {})["SZ_" + size] = int(parts[2])
    return sizes


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, type=Path, help="output directory")
    args = parser.parse_args(argv)
    paths = generate(args.out)
    for path in paths:
        print(f"wrote {path}")
    for function, sizes in work_sizes(paths[1]).items():
        print(f"  {function}: " + ", ".join(f"{k} {v}" for k, v in sizes.items()))


if __name__ == "__main__":
    main()
