"""Independent instances in one process, fmi2Reset, and fmpy's own master."""
import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave

from fmu_harness import ERROR, OK, initialize, run, standing_inputs


def gentle(fmu):
    return lambda k: standing_inputs(fmu.joints, k, wobble=1.0)


def strong(fmu):
    return lambda k: standing_inputs(fmu.joints, k + 100, wobble=4.0)


def alone(instances, fmu, name, inputs, parameters=None, steps=60):
    inst = instances(name)
    initialize(inst, inputs(0), parameters)
    return run(inst, fmu, steps, inputs=inputs)[0]


def test_two_interleaved_instances_do_not_influence_each_other(instances, fmu):
    ref_a = alone(instances, fmu, "alone_a", gentle(fmu))
    ref_b = alone(instances, fmu, "alone_b", strong(fmu), {"chest.k_C": 20.0, "lipm.mode": 1})
    assert ref_a != ref_b
    a, b = instances("both_a"), instances("both_b")
    initialize(a, gentle(fmu)(0))
    initialize(b, strong(fmu)(0), {"chest.k_C": 20.0, "lipm.mode": 1})
    got_a, got_b = [], []
    t = 0.0
    for k in range(60):
        # interleave every call of the two instances
        assert a.set_values(gentle(fmu)(k)) == OK
        assert b.set_values(strong(fmu)(k)) == OK
        assert b.do_step(t, 0.005) == OK
        assert a.do_step(t, 0.005) == OK
        got_b.append(b.outputs())
        got_a.append(a.outputs())
        t += 0.005
    assert got_a == ref_a
    assert got_b == ref_b


def test_reset_gives_the_results_of_a_fresh_instance(instances, fmu):
    fresh = alone(instances, fmu, "fresh", gentle(fmu))
    inst = instances("reused")
    initialize(inst, strong(fmu)(0), {"lipm.z_c": 0.9, "dt": 0.004, "enable.chest": False})
    run(inst, fmu, 25, h=0.004, inputs=strong(fmu))
    st, s = inst.get_state()
    assert inst.reset() == OK
    assert inst.get_real(["lipm.z_c"])[0] == ERROR        # Instantiated: no fmi2GetReal
    initialize(inst, gentle(fmu)(0))
    assert run(inst, fmu, 60, inputs=gentle(fmu))[0] == fresh
    # reset from the terminated state, twice
    assert inst.terminate() == OK
    assert inst.reset() == OK and inst.reset() == OK
    initialize(inst, gentle(fmu)(0))
    assert run(inst, fmu, 60, inputs=gentle(fmu))[0] == fresh
    assert inst.free_state(s) == (OK, None)              # states survive a reset



def test_fmpy_slaves_in_one_process(fmu, fmu_dir):
    """Through fmpy's FMU2Slave, as an integrator writes the loop: two instances of one
    library with different parameters give their own results."""
    md = fmu.md
    vr = {v.name: v.valueReference for v in md.modelVariables}
    results = []
    slaves = [FMU2Slave(guid=md.guid, unzipDirectory=str(fmu_dir),
                        modelIdentifier="HRP4CStabilizer", instanceName=f"slave{i}")
              for i in range(2)]
    try:
        for i, s in enumerate(slaves):
            s.instantiate()
            s.setupExperiment(startTime=0.0)
            s.enterInitializationMode()
            s.setBoolean([vr["enable.force_diff"]], [i == 0])
            s.exitInitializationMode()
        names = ["ctrl.z_ctrl", "cmd.q.R_KNEE_P", "cmd.q.L_SHOULDER_P"]
        t = 0.0
        for k in range(40):
            inputs = standing_inputs(fmu.joints, k, wobble=3.0)
            reals = {n: v for n, v in inputs.items() if isinstance(v, float)}
            for s in slaves:
                s.setReal([vr[n] for n in reals], list(reals.values()))
                s.doStep(currentCommunicationPoint=t, communicationStepSize=0.005)
            t += 0.005
        for s in slaves:
            results.append(s.getReal([vr[n] for n in names]))
            assert s.getInteger([vr["diag.tick"]]) == [40]
            s.terminate()
    finally:
        for s in slaves:
            s.freeInstance()
    assert results[1][0] == 0.0          # force difference control disabled: z_ctrl = 0
    assert results[0][0] != 0.0
    assert results[0][2] == results[1][2] == 0.0   # arm joints pass ref.q through


def test_fmpy_simulate_with_an_input_file(fmu_file, tmp_path, fmu):
    """The high-level path: fmpy.simulate_fmu with a CSV input file of the pattern."""
    md = read_model_description(str(fmu_file))
    inputs = standing_inputs(fmu.joints)
    names = [n for n, v in inputs.items() if isinstance(v, float)]
    times = np.arange(0.0, 0.1 + 1e-9, 0.005)
    csv = tmp_path / "pattern.csv"
    with open(csv, "w") as f:
        f.write(",".join(["time"] + [f'"{n}"' for n in names]) + "\n")
        for t in times:
            f.write(",".join([repr(float(t))] + [repr(inputs[n]) for n in names]) + "\n")
    from fmpy.util import read_csv
    signals = read_csv(str(csv))
    result = simulate_fmu(str(fmu_file), input=signals, stop_time=0.1, output_interval=0.005,
                          output=["diag.tick", "cmd.q.R_ELBOW_P", "cmd.q.R_KNEE_P"])
    assert result["diag.tick"][-1] == 20
    assert np.all(result["cmd.q.R_ELBOW_P"] == inputs["ref.q.R_ELBOW_P"])
    assert np.all(np.isfinite(result["cmd.q.R_KNEE_P"]))
    assert md.guid == fmu.guid
    # the command line of the documentation
    import subprocess
    import sys
    out = tmp_path / "result.csv"
    subprocess.run([sys.executable, "-m", "fmpy.cli", "simulate", str(fmu_file),
                    "--input-file", str(csv), "--output-interval", "0.005", "--stop-time", "0.1",
                    "--output-variables", "cmd.q.R_KNEE_P", "--output-file", str(out)], check=True, capture_output=True)
    cli = read_csv(str(out))
    assert np.array_equal(cli["cmd.q.R_KNEE_P"], result["cmd.q.R_KNEE_P"])
