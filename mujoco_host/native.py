"""The MuJoCo plant's C parts (step_loop.c, truth_row.c) as one library, built against the
installed `mujoco` wheel's headers and libmujoco: `make` runs `python -m mujoco_host.native`,
which builds `build/mujoco_native.so` (the compiler line: `build_command()`).

`load()` returns the library, or None with the reason when it is missing or was built for
another MuJoCo than the one running (the layouts of mjModel and mjData are the headers').
The plant then runs the Python code that does the same (`Plant.native` tells which runs, and
a run's summary says it as `plant_native`).
"""
from __future__ import annotations

import ctypes
import functools
import os
from pathlib import Path

import mujoco

from . import ground_truth, step_loop

SOURCES = tuple(Path(__file__).with_name(n) for n in ("step_loop.c", "truth_row.c"))
LIBRARY = Path(__file__).resolve().parents[1] / "build" / "mujoco_native.so"


def mujoco_dir() -> Path:
    return Path(mujoco.__file__).parent


def build_command(out: Path = LIBRARY, cc: str = "gcc") -> list[str]:
    """The compiler line of the library."""
    mj = mujoco_dir()
    lib = sorted(mj.glob("libmujoco.so*"))
    if not lib:
        raise FileNotFoundError(f"no libmujoco.so in {mj}")
    # -ffp-contract=off: no fused multiply-add, so each operation rounds as NumPy's does
    # (the step loop is bit for bit the Python one's).
    return [cc, "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-ffp-contract=off", "-fPIC",
            "-shared", f"-I{mj / 'include'}", "-o", str(out), *map(str, SOURCES), str(lib[-1]),
            f"-Wl,-rpath,{mj}", "-lm"]


def load():
    """(library, None) or (None, why it cannot be used). The environment variable
    HRP4C_MUJOCO_NATIVE names another library file, or is `off` for the Python twins (the
    reference: make bench runs the walk both ways)."""
    where = os.environ.get("HRP4C_MUJOCO_NATIVE", "")
    if where == "off":
        return None, "switched off (HRP4C_MUJOCO_NATIVE=off)"
    return _load(where or str(LIBRARY))


@functools.lru_cache(maxsize=4)
def _load(path: str):
    p = Path(path)
    if not p.exists():
        return None, f"{p} is not built (make builds it)"
    lib = ctypes.CDLL(str(p))
    built_for = lib.native_header_version()
    if built_for != mujoco.mj_version():
        return None, (f"{p} was built for MuJoCo {built_for}, this is {mujoco.mj_version()}: "
                      "rebuild it (make)")
    step_loop.declare(lib)
    ground_truth.declare(lib)
    return lib, None


def main(argv=None) -> int:
    import argparse
    import subprocess
    ap = argparse.ArgumentParser(prog="python -m mujoco_host.native", description=__doc__)
    ap.add_argument("--out", default=str(LIBRARY))
    ap.add_argument("--cc", default=os.environ.get("CC", "gcc"))
    args = ap.parse_args(argv)
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    cmd = build_command(Path(args.out), args.cc)
    print(" ".join(cmd))
    return subprocess.call(cmd)


if __name__ == "__main__":
    raise SystemExit(main())
