"""Every FMI 2.0 function in every reachable state of the co-simulation state machine
(FMI 2.0 section 4.2.4): the status it returns and the state it leaves.

States: Instantiated, InitializationMode, StepComplete, StepFailed, Terminated, Error.
StepInProgress and StepCanceled are unreachable (fmi2DoStep is synchronous and never returns
fmi2Pending) and so is Fatal. StepFailed is reached only when the controller stops a step
(model_tick returning MODEL_DISCARD), which the controller never does: that row is entered
white-box, by de-serializing a state whose state-machine field says StepFailed (the payload of a
serialized state starts with that field; fmi2Functions.c, Snapshot). Error is reached the real
way: an initialisation that the controller rejects (an empty sole polygon).
"""
import ctypes as C
import struct

import pytest

from fmu_harness import (DISCARD, DO_STEP_STATUS, ERROR, LAST_SUCCESSFUL_TIME, OK,
                         PENDING_STATUS, STATUS_NAMES, TERMINATED, initialize, standing_inputs,
                         vrs)

I, N, S, F, T, E = "Instantiated", "InitializationMode", "StepComplete", "StepFailed", \
    "Terminated", "Error"
STATES = [I, N, S, F, T, E]
MACHINE = {I: 1, N: 2, S: 4, F: 16, T: 64, E: 128}
HEADER = 88          # serialized state: header size (fmi2Functions.c SER_HEADER_SIZE)
CHECKSUM_AT = 32     # offset of the FNV-1a checksum of the payload


def fnv1a(data: bytes) -> int:
    h = 1469598103934665603
    for b in data:
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


def machine_state(inst) -> int:
    """The state-machine field of the instance, read from a serialized FMU state."""
    st, s = inst.get_state()
    assert st == OK
    st, data = inst.serialize(s)
    assert st == OK
    assert inst.free_state(s)[0] == OK
    return struct.unpack_from("<i", data, HEADER)[0]


def with_machine_state(data: bytes, machine: int) -> bytes:
    b = bytearray(data)
    struct.pack_into("<i", b, HEADER, machine)
    struct.pack_into("<Q", b, CHECKSUM_AT, fnv1a(bytes(b[HEADER:])))
    return bytes(b)


def bring(instances, fmu, state, name):
    inst = instances(name)
    if state == I:
        return inst
    if state == E:
        assert inst.setup() == OK
        assert inst.enter_init() == OK
        # Each value is within its own limits; together the sole polygon is empty.
        assert inst.set_real({"robot.sole.x_min": 0.2, "robot.sole.x_max": 0.1}) == OK
        assert inst.exit_init() == ERROR
        return inst
    if state == N:
        assert inst.setup() == OK
        assert inst.enter_init() == OK
        return inst
    initialize(inst, standing_inputs(fmu.joints))
    assert inst.do_step(0.0, 0.005) == OK
    if state == T:
        assert inst.terminate() == OK
    if state == F:
        st, s = inst.get_state()
        st, data = inst.serialize(s)
        assert inst.free_state(s)[0] == OK
        st, s = inst.deserialize(with_machine_state(data, MACHINE[F]))
        assert st == OK, inst.log
        assert inst.set_state(s) == OK
        assert inst.free_state(s)[0] == OK
    return inst


# --- the calls ---------------------------------------------------------------------------------

def _vr(fmu, name):
    return fmu.vr(name)


def call_get_real(inst, fmu):
    return inst.get_real(["cmd.q.R_HIP_Y"])[0]


def call_get_integer(inst, fmu):
    return inst.get_integer(["diag.tick"])[0]


def call_get_boolean(inst, fmu):
    return inst.get_boolean(["diag.fallen"])[0]


def call_get_string(inst, fmu):
    return inst.f["fmi2GetString"](inst.c, None, 0, None)


def call_set_real(inst, fmu):
    return inst.set_real({"sensor.imu.acc.z": 9.8})


def call_set_integer(inst, fmu):
    return inst.set_integer({"lipm.mode": 0})


def call_set_boolean(inst, fmu):
    return inst.set_boolean({"ref.contact.R": True})


def call_set_string(inst, fmu):
    return inst.f["fmi2SetString"](inst.c, None, 0, None)


def call_get_state(inst, fmu):
    st, s = inst.get_state()
    if st == OK:
        inst.free_state(s)
    return st


def call_set_state(inst, fmu):
    st, s = inst.get_state()
    assert st == OK
    result = inst.set_state(s)
    inst.free_state(s)
    return result


def call_free_state(inst, fmu):
    st, s = inst.get_state()
    assert st == OK
    return inst.free_state(s)[0]


def call_serialize(inst, fmu):
    st, s = inst.get_state()
    assert st == OK
    result, _ = inst.serialize(s)
    inst.free_state(s)
    return result


def call_deserialize(inst, fmu):
    st, s = inst.get_state()
    assert st == OK
    st, data = inst.serialize(s)
    inst.free_state(s)
    result, s2 = inst.deserialize(data)
    if result == OK:
        inst.free_state(s2)
    return result


def call_directional_derivative(inst, fmu):
    unknown = vrs([_vr(fmu, "cmd.q.R_HIP_Y")])
    known = vrs([_vr(fmu, "ref.q.R_HIP_Y")])
    dv = (C.c_double * 1)(1.0)
    out = (C.c_double * 1)()
    return inst.f["fmi2GetDirectionalDerivative"](inst.c, unknown, 1, known, 1, dv, out)


def call_set_input_derivatives(inst, fmu):
    return inst.f["fmi2SetRealInputDerivatives"](inst.c, vrs([_vr(fmu, "sensor.imu.acc.z")]), 1,
                                                 (C.c_int * 1)(1), (C.c_double * 1)(0.0))


def call_get_output_derivatives(inst, fmu):
    return inst.f["fmi2GetRealOutputDerivatives"](inst.c, vrs([_vr(fmu, "cmd.q.R_HIP_Y")]), 1,
                                                  (C.c_int * 1)(1), (C.c_double * 1)())


def call_do_step(inst, fmu):
    st, t = inst.last_successful_time()
    return inst.do_step(t if st == OK else 0.0, 0.005)


def call_status(kind, ctype, fn):
    def call(inst, fmu):
        v = ctype()
        return inst.f[fn](inst.c, kind, C.byref(v))
    return call


CALLS = {
    "fmi2SetDebugLogging": lambda inst, fmu: inst.set_debug_logging(True),
    "fmi2SetupExperiment": lambda inst, fmu: inst.setup(0.0),
    "fmi2EnterInitializationMode": lambda inst, fmu: inst.enter_init(),
    "fmi2ExitInitializationMode": lambda inst, fmu: inst.exit_init(),
    "fmi2Terminate": lambda inst, fmu: inst.terminate(),
    "fmi2Reset": lambda inst, fmu: inst.reset(),
    "fmi2GetReal": call_get_real,
    "fmi2GetInteger": call_get_integer,
    "fmi2GetBoolean": call_get_boolean,
    "fmi2GetString": call_get_string,
    "fmi2SetReal": call_set_real,
    "fmi2SetInteger": call_set_integer,
    "fmi2SetBoolean": call_set_boolean,
    "fmi2SetString": call_set_string,
    "fmi2GetFMUstate": call_get_state,
    "fmi2SetFMUstate": call_set_state,
    "fmi2FreeFMUstate": call_free_state,
    "fmi2SerializeFMUstate": call_serialize,
    "fmi2DeSerializeFMUstate": call_deserialize,
    "fmi2GetDirectionalDerivative": call_directional_derivative,
    "fmi2SetRealInputDerivatives": call_set_input_derivatives,
    "fmi2GetRealOutputDerivatives": call_get_output_derivatives,
    "fmi2DoStep": call_do_step,
    "fmi2CancelStep": lambda inst, fmu: inst.f["fmi2CancelStep"](inst.c),
    "fmi2GetStatus(fmi2DoStepStatus)": call_status(DO_STEP_STATUS, C.c_int, "fmi2GetStatus"),
    "fmi2GetRealStatus(fmi2LastSuccessfulTime)": call_status(LAST_SUCCESSFUL_TIME, C.c_double,
                                                             "fmi2GetRealStatus"),
    "fmi2GetIntegerStatus(fmi2LastSuccessfulTime)": call_status(LAST_SUCCESSFUL_TIME, C.c_int,
                                                                "fmi2GetIntegerStatus"),
    "fmi2GetBooleanStatus(fmi2Terminated)": call_status(TERMINATED, C.c_int,
                                                        "fmi2GetBooleanStatus"),
    "fmi2GetStringStatus(fmi2PendingStatus)": call_status(PENDING_STATUS, C.c_char_p,
                                                          "fmi2GetStringStatus"),
}

ALIVE = set(STATES)
GET = {N, S, F, T, E}
STATUS_STATES = {S, F, T}
# function: (states where the call is allowed, status there, "unsupported" if that status is an
# error about the capability rather than the state, state afterwards (None: unchanged))
RULES = {
    "fmi2SetDebugLogging": (ALIVE, OK, None),
    "fmi2SetupExperiment": ({I}, OK, None),
    "fmi2EnterInitializationMode": ({I}, OK, N),
    "fmi2ExitInitializationMode": ({N}, OK, S),
    "fmi2Terminate": ({S, F}, OK, T),
    "fmi2Reset": (ALIVE, OK, I),
    "fmi2GetReal": (GET, OK, None),
    "fmi2GetInteger": (GET, OK, None),
    "fmi2GetBoolean": (GET, OK, None),
    "fmi2GetString": (GET, OK, None),
    "fmi2SetReal": ({I, N, S}, OK, None),
    "fmi2SetInteger": ({I, N, S}, OK, None),
    "fmi2SetBoolean": ({I, N, S}, OK, None),
    "fmi2SetString": ({I, N, S}, OK, None),
    "fmi2GetFMUstate": (ALIVE, OK, None),
    "fmi2SetFMUstate": (ALIVE, OK, None),
    "fmi2FreeFMUstate": (ALIVE, OK, None),
    "fmi2SerializeFMUstate": (ALIVE, OK, None),
    "fmi2DeSerializeFMUstate": (ALIVE, OK, None),
    "fmi2GetDirectionalDerivative": (GET, "unsupported", None),
    "fmi2SetRealInputDerivatives": ({I, N, S}, "unsupported", None),
    "fmi2GetRealOutputDerivatives": ({S, F, T, E}, "unsupported", None),
    "fmi2DoStep": ({S}, OK, None),
    "fmi2CancelStep": (set(), None, None),
    "fmi2GetStatus(fmi2DoStepStatus)": (STATUS_STATES, DISCARD, None),
    "fmi2GetRealStatus(fmi2LastSuccessfulTime)": (STATUS_STATES, OK, None),
    "fmi2GetIntegerStatus(fmi2LastSuccessfulTime)": (STATUS_STATES, DISCARD, None),
    "fmi2GetBooleanStatus(fmi2Terminated)": (STATUS_STATES, OK, None),
    "fmi2GetStringStatus(fmi2PendingStatus)": (STATUS_STATES, DISCARD, None),
}
assert set(RULES) == set(CALLS)

CASES = [(fn, state) for fn in CALLS for state in STATES]


@pytest.mark.parametrize("function,state", CASES, ids=[f"{f}-{s}" for f, s in CASES])
def test_function_in_state(instances, fmu, function, state):
    inst = bring(instances, fmu, state, f"sm_{function}_{state}")
    assert machine_state(inst) == MACHINE[state]
    allowed, result, after = RULES[function]
    inst.clear_log()
    status = CALLS[function](inst, fmu)
    if state in allowed and result != "unsupported":
        assert status == result, (STATUS_NAMES[status], inst.log)
        assert not inst.messages(status=ERROR), inst.log
        expected_after = after or state
    else:
        assert status == ERROR, f"{function} in {state} returned {STATUS_NAMES[status]}"
        message = inst.last_error()
        assert message.startswith(function.split("(")[0]), inst.log
        if state in allowed:
            assert "not allowed in state" not in message, message
        else:
            assert f"not allowed in state {state}" in message, message
        expected_after = state  # a rejected call changes nothing
    assert machine_state(inst) == MACHINE[expected_after]


def test_every_status_kind_answers_as_documented(instances, fmu):
    inst = bring(instances, fmu, S, "status_kinds")
    v = C.c_double()
    assert inst.f["fmi2GetRealStatus"](inst.c, LAST_SUCCESSFUL_TIME, C.byref(v)) == OK
    assert v.value == 0.005
    b = C.c_int(7)
    assert inst.f["fmi2GetBooleanStatus"](inst.c, TERMINATED, C.byref(b)) == OK
    assert b.value == 0
    for kind in (DO_STEP_STATUS, PENDING_STATUS, TERMINATED):
        assert inst.f["fmi2GetRealStatus"](inst.c, kind, C.byref(v)) == DISCARD
    assert inst.f["fmi2GetRealStatus"](inst.c, 99, C.byref(v)) == ERROR
    assert "unknown status kind 99" in inst.last_error()
    assert inst.f["fmi2GetRealStatus"](inst.c, LAST_SUCCESSFUL_TIME, None) == ERROR
    assert "NULL" in inst.last_error()


def test_free_instance_in_every_state_and_null_instance(instances, fmu):
    for state in STATES:
        inst = bring(instances, fmu, state, f"free_{state}")
        inst.free()  # must not crash; the factory's own free is then a no-op
    f = fmu.library.f
    for name in ("fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate",
                 "fmi2Reset", "fmi2CancelStep"):
        assert f[name](None) == ERROR
    assert f["fmi2DoStep"](None, 0.0, 0.005, 1) == ERROR
    assert f["fmi2GetReal"](None, None, 0, None) == ERROR
    f["fmi2FreeInstance"](None)


def test_null_arrays_are_errors_not_crashes(instances, fmu):
    inst = bring(instances, fmu, S, "nulls")
    for fn in ("fmi2GetReal", "fmi2SetReal", "fmi2GetInteger", "fmi2SetInteger",
               "fmi2GetBoolean", "fmi2SetBoolean", "fmi2GetString", "fmi2SetString"):
        inst.clear_log()
        assert inst.f[fn](inst.c, None, 3, None) == ERROR, fn
        assert "NULL" in inst.last_error()
    assert inst.f["fmi2GetFMUstate"](inst.c, None) == ERROR
    assert inst.f["fmi2FreeFMUstate"](inst.c, None) == ERROR
    assert inst.f["fmi2SerializedFMUstateSize"](inst.c, None, None) == ERROR
    assert inst.f["fmi2DeSerializeFMUstate"](inst.c, None, 10, None) == ERROR
    # the instance is still fine
    assert inst.do_step(0.005, 0.005) == OK


def test_instantiate_rejects_wrong_type_and_guid(fmu):
    from fmu_harness import Instance, MODEL_EXCHANGE
    wrong_type = Instance(fmu, "wrong_type", fmu_type=MODEL_EXCHANGE)
    assert not wrong_type.c
    assert "co-simulation only" in wrong_type.log[0].message
    assert wrong_type.log[0].status == ERROR
    bad = "{00000000-0000-0000-0000-000000000000}"
    wrong_guid = Instance(fmu, "wrong_guid", guid=bad)
    assert not wrong_guid.c
    assert bad in wrong_guid.log[0].message and fmu.guid in wrong_guid.log[0].message
    nameless = Instance(fmu, "")
    assert not nameless.c
    assert "instanceName" in nameless.log[0].message
    no_callbacks = fmu.library.f["fmi2Instantiate"](b"x", 1, fmu.guid.encode(), None, None, 0, 0)
    assert not no_callbacks
