"""Time: tick 0 at initialisation, the ticks of a doStep, any communication step size."""
import math

import pytest

from fmu_harness import ERROR, OK, initialize, standing_inputs

DT = 0.005
T_END = 0.4
CHANGE = 0.02     # inputs change every 20 ms: every run holds the same values for the same ticks


def held_inputs(fmu, t):
    return standing_inputs(fmu.joints, int(math.floor(t / CHANGE + 1e-9)), wobble=2.0)


def drive(instances, fmu, name, steps, start=0.0):
    """Run with the communication step sizes `steps`; the outputs at every multiple of CHANGE."""
    inst = instances(name)
    initialize(inst, held_inputs(fmu, 0.0), start=start)
    at = {0: inst.outputs()}
    t, local = start, 0.0       # the FMU's time; the time since the start
    for h in steps:
        # the premise of the comparison: no step crosses a change of the inputs, so every run
        # gives each tick of ((k-1)*CHANGE, k*CHANGE] the inputs of interval k-1
        first = math.floor(local / CHANGE + 1e-9)
        assert local + h <= (first + 1) * CHANGE + 1e-9
        assert inst.set_values(held_inputs(fmu, local)) == OK
        assert inst.do_step(t, h) == OK, inst.log[-2:]
        t += h
        local += h
        k = round(local / CHANGE)
        if abs(local - k * CHANGE) < 1e-9:
            at[k] = inst.outputs()
    st, tick = inst.get_integer(["diag.tick"])
    assert tick == [int(math.floor(local / DT + 1e-6))]
    return at


def steps_of(h):
    return [h] * int(round(T_END / h))


def irregular():
    pattern = [0.003, 0.017, 0.0125, 0.0075, 0.02, 0.001, 0.019, 0.0, 0.02]
    steps, total = [], 0.0
    while total < T_END - 1e-9:
        for h in pattern:
            steps.append(h)
            total += h
    return steps


def test_outputs_are_valid_after_initialization(instances, fmu):
    inputs = standing_inputs(fmu.joints)
    inst = instances("after_init")
    assert inst.setup() == OK
    assert inst.enter_init() == OK
    assert inst.set_values(inputs) == OK
    in_init = inst.outputs()          # initial unknowns computed in initialisation mode
    assert inst.exit_init() == OK
    assert inst.outputs() == in_init
    assert inst.get_integer(["diag.tick"]) == (OK, [0])
    legs_and_chest = {f"{s}_{j}" for s in "RL" for j in
                      ("HIP_Y", "HIP_R", "HIP_P", "KNEE_P", "ANKLE_P", "ANKLE_R")}
    legs_and_chest |= {"CHEST_P", "CHEST_R", "CHEST_Y"}
    for j in fmu.joints:
        st, (cmd,) = inst.get_real([f"cmd.q.{j}"])
        assert math.isfinite(cmd)
        if j not in legs_and_chest:
            assert cmd == inputs[f"ref.q.{j}"], j
    st, values = inst.get_real(["lipm.K1", "lipm.K2", "lipm.K3"])
    assert all(math.isfinite(v) and v != 0.0 for v in values)
    assert inst.last_successful_time() == (OK, 0.0)


def test_initial_outputs_follow_inputs_set_in_initialization_mode(instances, fmu):
    inst = instances("init_preview")
    assert inst.setup() == OK and inst.enter_init() == OK
    inputs = standing_inputs(fmu.joints)
    assert inst.set_values(inputs) == OK
    assert inst.get_real(["cmd.q.R_ELBOW_P"]) == (OK, [inputs["ref.q.R_ELBOW_P"]])
    assert inst.set_real({"ref.q.R_ELBOW_P": -0.7}) == OK
    assert inst.get_real(["cmd.q.R_ELBOW_P"]) == (OK, [-0.7])
    assert inst.exit_init() == OK
    assert inst.get_real(["cmd.q.R_ELBOW_P"]) == (OK, [-0.7])


@pytest.mark.parametrize("name,steps", [("h1ms", steps_of(0.001)), ("h20ms", steps_of(0.02)),
                                        ("irregular", irregular())])
def test_any_step_size_gives_the_outputs_of_5ms_steps(instances, fmu, name, steps):
    reference = drive(instances, fmu, "h5ms_" + name, steps_of(0.005))
    got = drive(instances, fmu, name, steps)
    common = sorted(set(reference) & set(got))
    assert len(common) >= 10
    for k in common:
        assert got[k] == reference[k], f"t = {k * CHANGE}"


def test_a_nonzero_start_time(instances, fmu):
    reference = drive(instances, fmu, "start0", steps_of(0.005))
    got = drive(instances, fmu, "start100", steps_of(0.005), start=100.0)
    assert got == reference


def test_ticks_of_small_steps(instances, fmu):
    inst = instances("ticks")
    initialize(inst, standing_inputs(fmu.joints))
    t, ticks = 0.0, []
    for _ in range(12):
        assert inst.do_step(t, 0.001) == OK
        t += 0.001
        ticks.append(inst.get_integer(["diag.tick"])[1][0])
    assert ticks == [0, 0, 0, 0, 1, 1, 1, 1, 1, 2, 2, 2]
    assert inst.do_step(t, 0.0) == OK                     # h = 0: no tick
    assert inst.get_integer(["diag.tick"])[1] == [2]


def test_bad_step_arguments_are_rejected_and_change_nothing(instances, fmu):
    inputs = standing_inputs(fmu.joints)
    inst, ref = instances("bad_steps"), instances("good_steps")
    for i in (inst, ref):
        initialize(i, inputs)
        assert i.do_step(0.0, 0.005) == OK
    cases = [
        ((0.0, 0.005), "is not the FMU's time"),             # the step that was already done
        ((0.0051, 0.005), "is not the FMU's time"),
        ((0.005, -0.001), "negative"),
        ((0.005, float("nan")), "finite"),
        ((float("inf"), 0.005), "finite"),
        ((0.005, 50.1), "at most 10000"),
    ]
    for (t, h), words in cases:
        inst.clear_log()
        assert inst.do_step(t, h) == ERROR, (t, h)
        assert words in inst.last_error(), inst.log
    assert inst.last_successful_time() == (OK, 0.005)
    for i in (inst, ref):
        assert i.do_step(0.005, 0.005) == OK
    assert inst.outputs() == ref.outputs()


def test_the_tick_limit_of_one_step(instances, fmu):
    inst = instances("long_step")
    initialize(inst, standing_inputs(fmu.joints))
    assert inst.do_step(0.0, 10000 * DT) == OK
    assert inst.get_integer(["diag.tick"]) == (OK, [10000])
