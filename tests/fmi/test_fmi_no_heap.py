"""No heap allocation after fmi2Instantiate: a C master (no_heap_driver.c) runs a co-simulation
loop under the LD_PRELOAD malloc counter (bench/malloc_counter.c) and counts every
malloc/calloc/realloc/free/memalign of its thread between fmi2Instantiate and fmi2FreeInstance
(its own code allocates nothing there). Logging is on, so message formatting is covered too."""
import os
import shutil
import subprocess
from pathlib import Path

import pytest

from fmu_harness import standing_inputs

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]


def c_array(kind, name, values):
    return f"static const {kind} {name}[] = {{{', '.join(values)}}};"


def write_config(path: Path, fmu):
    inputs = standing_inputs(fmu.joints)
    wobble = standing_inputs(fmu.joints, 20, wobble=2.0)
    reals = [n for n, v in inputs.items() if isinstance(v, float)]
    lines = [
        f"#define FMU_GUID_TEXT \"{fmu.guid}\"",
        f"#define N_IN_REAL {len(reals)}",
        f"#define N_OUT_REAL {len(fmu.out_real)}",
        f"#define N_OUT_INT {len(fmu.out_int)}",
        f"#define N_OUT_BOOL {len(fmu.out_bool)}",
        f"#define VR_CONTACT_R {fmu.vr('ref.contact.R')}u",
        f"#define VR_CONTACT_L {fmu.vr('ref.contact.L')}u",
        f"#define VR_NAN_INPUT {fmu.vr('sensor.imu.gyro.y')}u",
        f"#define VR_BAD_PARAMETER {fmu.vr('lipm.z_c')}u",
        "#define BAD_PARAMETER_VALUE 100.0",
        c_array("fmi2ValueReference", "in_vr", [f"{fmu.vr(n)}u" for n in reals]),
        c_array("double", "in_start", [repr(inputs[n]) for n in reals]),
        c_array("double", "in_wobble", [repr(wobble[n] - inputs[n]) for n in reals]),
        c_array("fmi2ValueReference", "out_real_vr", [f"{v}u" for v in fmu.out_real]),
        c_array("fmi2ValueReference", "out_int_vr", [f"{v}u" for v in fmu.out_int]),
        c_array("fmi2ValueReference", "out_bool_vr", [f"{v}u" for v in fmu.out_bool]),
    ]
    path.write_text("\n".join(lines) + "\n")


@pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc")
def test_no_heap_allocation_between_instantiate_and_free(fmu, tmp_path):
    import fmpy
    headers = Path(fmpy.__file__).parent / "c-code"
    write_config(tmp_path / "driver_config.h", fmu)
    counter = tmp_path / "libmalloc_counter.so"
    driver = tmp_path / "no_heap_driver"
    subprocess.run(["gcc", "-O2", "-Wall", "-shared", "-fPIC", "-o", str(counter),
                    str(ROOT / "bench" / "malloc_counter.c")], check=True)
    subprocess.run(["gcc", "-std=c99", "-O2", "-Wall", f"-I{headers}", f"-I{tmp_path}",
                    "-D_GNU_SOURCE", "-o", str(driver), str(HERE / "no_heap_driver.c"),
                    "-ldl", "-lm"], check=True)
    env = dict(os.environ, LD_PRELOAD=str(counter))
    result = subprocess.run([str(driver), str(fmu.library_path)], env=env, capture_output=True,
                            text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    report = dict(line.split() for line in result.stdout.splitlines()[1:])
    assert int(report["failures"]) == 0, result.stdout
    assert int(report["log_messages"]) > 0            # logging was exercised
    assert int(report["calibration"]) > 0             # the counter sees the FMU's allocations
    assert int(report["window"]) == 0, f"{report['window']} heap calls after fmi2Instantiate"
