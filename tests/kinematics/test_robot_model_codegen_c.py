"""The generated C against the CasADi evaluation of the same Functions, and the model header.

The C is generated into a temporary directory by the test itself (no dependency on make),
compiled with the project's warning flags, loaded with ctypes. C and the CasADi virtual
machine run the same operation sequence through the same libm, so they agree to rounding:
1e-12 relative (absolute below 1) leaves room for a different but IEEE-exact instruction
choice and catches any layout error (a transposed matrix, a swapped argument) by orders of
magnitude.
"""
import ctypes
import os
import subprocess

import numpy as np
import pytest

from robot_model.codegen import generate, kinematics_functions, work_sizes
from robot_model.leg_ik import leg_joint_names

CC = os.environ.get("CC", "gcc")
CFLAGS = ["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-fPIC"]
TOL = 1e-12
N_SAMPLES = 300

DoublePtr = ctypes.POINTER(ctypes.c_double)


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    out = tmp_path_factory.mktemp("generated")
    paths = generate(out)
    library = out / "libhrp4c_kinematics.so"
    subprocess.run([CC, *CFLAGS, "-shared", "-o", str(library), str(paths[0]), "-lm"],
                   check=True, capture_output=True, text=True)
    return out, ctypes.CDLL(str(library))


def call_c(library, function, inputs):
    """Evaluate the generated C function `name` on column-major flattened inputs."""
    c_function = getattr(library, function.name())
    args = [np.ascontiguousarray(np.asarray(v, dtype=float).reshape(function.size_in(i),
                                                                       order="C").ravel(order="F"))
            for i, v in enumerate(inputs)]
    outs = [np.full(function.nnz_out(i), np.nan) for i in range(function.n_out())]
    arg = (DoublePtr * len(args))(*[a.ctypes.data_as(DoublePtr) for a in args])
    res = (DoublePtr * len(outs))(*[o.ctypes.data_as(DoublePtr) for o in outs])
    status = c_function(arg, res, None, None, 0)
    assert status == 0
    return [o.reshape(function.size_out(i), order="F") for i, o in enumerate(outs)]


def call_casadi(function, inputs):
    result = function.call([np.asarray(v, dtype=float) for v in inputs])
    return [np.array(r) for r in result]


def random_rotation(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def random_inputs(name, model, rng):
    if name == "hrp4c_fk":
        q = rng.uniform(model.lower - 0.5, model.upper + 0.5)
        return [rng.normal(size=3), rng.uniform(-3, 3, 3), q]
    if name == "hrp4c_fk_tick":
        q_pat, q_meas = (rng.uniform(model.lower - 0.5, model.upper + 0.5) for _ in range(2))
        return [rng.normal(size=3), rng.uniform(-3, 3, 3), q_pat, rng.uniform(-3, 3, 2), q_meas]
    if name.startswith("hrp4c_leg_ik"):
        # Reachable and unreachable alike: the clamped branches must agree too.
        return [rng.uniform(-0.9, 0.9, 3), random_rotation(rng)]
    if name == "hrp4c_chest_ik":
        return [random_rotation(rng)]
    if name == "hrp4c_lipm_gains":
        return [rng.uniform(0.2, 2), 10 ** rng.uniform(-3, 0), *rng.uniform(-100, 10, 3),
                rng.uniform(9, 10.5)]
    raise KeyError(name)


def test_generated_c_agrees_with_casadi(generated, model, rng):
    _, library = generated
    for function in kinematics_functions():
        getattr(library, function.name()).restype = ctypes.c_int
        worst, statuses = 0.0, set()
        for _ in range(N_SAMPLES):
            inputs = random_inputs(function.name(), model, rng)
            c_outs = call_c(library, function, inputs)
            for c_out, py_out in zip(c_outs, call_casadi(function, inputs)):
                assert np.all(np.isfinite(c_out))
                worst = max(worst, np.max(np.abs(c_out - py_out) / np.maximum(1.0, np.abs(py_out))))
            if function.name().startswith("hrp4c_leg_ik"):
                statuses.add(float(c_outs[1][0, 0]))
        print(f"{function.name()}: max relative |C - CasADi| {worst:.1e}")
        assert worst <= TOL
        if function.name().startswith("hrp4c_leg_ik"):
            assert statuses == {0.0, 1.0}  # both the exact and the clamped branches were run


def test_work_sizes_and_signature(generated):
    out, library = generated
    sizes = work_sizes(out / "hrp4c_kinematics.h")
    for function in kinematics_functions():
        name = function.name()
        n = [ctypes.c_int(-1) for _ in range(4)]
        assert getattr(library, name + "_work")(*[ctypes.byref(v) for v in n]) == 0
        sz_arg, sz_res, sz_iw, sz_w = (v.value for v in n)
        assert (sz_arg, sz_res) == (function.n_in(), function.n_out())
        # The SX functions keep their intermediates in C locals: no work arrays to allocate.
        assert (sz_iw, sz_w) == (0, 0)
        assert sizes[name] == dict(SZ_ARG=sz_arg, SZ_RES=sz_res, SZ_IW=sz_iw, SZ_W=sz_w)
        getattr(library, name + "_n_in").restype = ctypes.c_int
        assert getattr(library, name + "_n_in")() == function.n_in()


def test_generation_is_deterministic(generated, tmp_path):
    out, _ = generated
    generate(tmp_path)
    for name in ("hrp4c_kinematics.c", "hrp4c_kinematics.h", "hrp4c_model.h"):
        assert (tmp_path / name).read_bytes() == (out / name).read_bytes()


def test_model_header_compiles_quietly_and_holds_the_model(generated, model, tmp_path):
    out, _ = generated
    probe = tmp_path / "probe.c"
    probe.write_text("\n".join([
        '#include <stdio.h>',
        '#include "hrp4c_model.h"',
        '#include "hrp4c_model.h"',        # include guards
        '#include "hrp4c_kinematics.h"',
        '#include "hrp4c_kinematics.h"',
        'int main(void) {',
        '    int j;',
        '    printf("%d %d %d %d\\n", HRP4C_NJ, HRP4C_RLEG_FIRST, HRP4C_LLEG_FIRST, HRP4C_CHEST_FIRST);',
        '    printf("%.17g %.17g %.17g %.17g %.17g %.17g %.17g\\n", HRP4C_MASS, HRP4C_HIP_DISTANCE,',
        '           HRP4C_SOLE_X_MIN, HRP4C_SOLE_X_MAX, HRP4C_SOLE_Y_INNER, HRP4C_SOLE_Y_OUTER,',
        '           HRP4C_PELVIS_HEIGHT);',
        '    printf("%d %d\\n", HRP4C_J_R_HIP_Y, HRP4C_J_L_HAND_J1);',
        '    for (j = 0; j < HRP4C_NJ; ++j)',
        '        printf("%s %.17g %.17g\\n", HRP4C_JOINT_NAMES[j], HRP4C_JOINT_LOWER[j],',
        '               HRP4C_JOINT_UPPER[j]);',
        '    return 0;',
        '}',
        '',
    ]))
    # A second translation unit that includes the header but uses none of its tables.
    unused = tmp_path / "unused.c"
    unused.write_text('#include "hrp4c_model.h"\nint hrp4c_probe_unused(void) { return HRP4C_NJ; }\n')
    exe = tmp_path / "probe"
    subprocess.run([CC, "-std=c99", "-Wall", "-Wextra", "-Werror", "-I", str(out), "-o", str(exe),
                    str(probe), str(unused)], check=True, capture_output=True, text=True)
    lines = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout.splitlines()

    rleg = model.joint_index(leg_joint_names("right")[0])
    lleg = model.joint_index(leg_joint_names("left")[0])
    assert lines[0].split() == [str(model.nj), str(rleg), str(lleg), str(model.joint_index("CHEST_P"))]
    figures = [float(v) for v in lines[1].split()]
    assert figures == [model.mass, model.hip_distance, model.sole.x_min, model.sole.x_max,
                       model.sole.y_inner, model.sole.y_outer, model.pelvis_height]  # bit for bit
    assert lines[2].split() == ["0", str(model.joint_index("L_HAND_J1"))]
    for line, joint in zip(lines[3:], model.revolute):
        name, lower, upper = line.split()
        assert (name, float(lower), float(upper)) == (joint.name, joint.lower, joint.upper)
    assert len(lines) == 3 + model.nj
