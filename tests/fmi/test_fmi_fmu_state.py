"""FMU state: get/set/free, serialize/de-serialize, bit-identical continuation, pool limits,
malformed data."""
import struct

import pytest

from fmu_harness import ERROR, OK, initialize, run, standing_inputs

HEADER = 88
POOL = 16


def started(instances, fmu, name, steps=20):
    inst = instances(name)
    initialize(inst, standing_inputs(fmu.joints))
    _, t = run(inst, fmu, steps)
    return inst, t


def test_set_state_continues_bit_identically(instances, fmu):
    inst, t = started(instances, fmu, "save_restore")
    st, state = inst.get_state()
    assert st == OK and state
    first, t_end = run(inst, fmu, 30, t0=t, k0=20)
    assert inst.set_state(state) == OK
    assert inst.last_successful_time() == (OK, t)
    again, _ = run(inst, fmu, 30, t0=t, k0=20)
    assert again == first
    # and differently driven after the restore, the outputs differ (the test can see a change)
    assert inst.set_state(state) == OK
    other, _ = run(inst, fmu, 30, t0=t, k0=20,
                   inputs=lambda k: standing_inputs(fmu.joints, k, wobble=3.0))
    assert other != first
    assert inst.free_state(state) == (OK, None)


def test_serialized_state_restores_in_a_second_instance(instances, fmu):
    a, t = started(instances, fmu, "serialize_a")
    st, state = a.get_state()
    st, data = a.serialize(state)
    assert st == OK and len(data) > HEADER
    expected, _ = run(a, fmu, 40, t0=t, k0=20)

    b = instances("serialize_b")                     # fresh: still Instantiated
    st, restored = b.deserialize(data)
    assert st == OK, b.log
    assert b.set_state(restored) == OK
    assert b.last_successful_time() == (OK, t)
    got, _ = run(b, fmu, 40, t0=t, k0=20)
    assert got == expected

    # de-serializing into the same instance, reusing a state slot
    st, again = a.deserialize(data, state)
    assert (st, again) == (OK, state)
    assert a.set_state(again) == OK
    assert run(a, fmu, 40, t0=t, k0=20)[0] == expected


def test_get_state_into_an_existing_state_reuses_it(instances, fmu):
    inst, t = started(instances, fmu, "reuse")
    st, s = inst.get_state()
    _, t2 = run(inst, fmu, 5, t0=t, k0=20)
    st, s2 = inst.get_state(s)
    assert (st, s2) == (OK, s)
    after, _ = run(inst, fmu, 5, t0=t2, k0=25)
    assert inst.set_state(s) == OK
    assert run(inst, fmu, 5, t0=t2, k0=25)[0] == after


def test_pool_of_states_is_bounded_and_reusable(instances, fmu):
    inst, _ = started(instances, fmu, "pool", steps=1)
    states = []
    for _ in range(POOL):
        st, s = inst.get_state()
        assert st == OK
        states.append(s)
    assert len(set(states)) == POOL
    inst.clear_log()
    assert inst.get_state()[0] == ERROR
    assert "FMU-state slots" in inst.last_error()
    assert inst.deserialize(inst.serialize(states[0])[1])[0] == ERROR
    assert inst.free_state(states[3]) == (OK, None)
    st, s = inst.get_state()
    assert (st, s) == (OK, states[3])


def test_freed_and_foreign_states_are_errors(instances, fmu):
    a, _ = started(instances, fmu, "owner", steps=1)
    b, _ = started(instances, fmu, "stranger", steps=1)
    st, s = a.get_state()
    assert b.set_state(s) == ERROR
    assert "not made by this instance" in b.last_error()
    assert b.free_state(s)[0] == ERROR
    assert a.free_state(s) == (OK, None)
    assert a.free_state(None) == (OK, None)           # NULL is ignored (FMI 2.0)
    assert a.set_state(s) == ERROR
    assert "freed" in a.last_error()
    assert a.free_state(s)[0] == ERROR
    assert a.serialize(s)[0] == ERROR
    assert a.set_state(12345) == ERROR


def _malformed(data):
    flipped = bytearray(data)
    flipped[-1] ^= 0x40
    wrong_guid = bytearray(data)
    wrong_guid[41] ^= 0x01
    bad_version = bytearray(data)
    struct.pack_into("<I", bad_version, 8, 99)
    big = bytearray(data)
    struct.pack_into("<Q", big, 16, len(data) + 8)
    return {
        "empty": (b"", "no header"),
        "truncated header": (data[:40], "no header"),
        "truncated payload": (data[:-8], "bytes given"),
        "too long": (data + b"\0" * 8, "bytes given"),
        "bad magic": (b"X" + data[1:], "no header"),
        "flipped payload bit": (bytes(flipped), "checksum"),
        "other GUID": (bytes(wrong_guid), "GUID"),
        "other version": (bytes(bad_version), "format"),
        "wrong sizes": (bytes(big), "bytes of data"),
    }


@pytest.mark.parametrize("case", list(_malformed(b"\0" * 200)))
def test_malformed_serialized_state_is_an_error(instances, fmu, case):
    inst, t = started(instances, fmu, f"malformed_{case.replace(' ', '_')}", steps=5)
    st, s = inst.get_state()
    st, data = inst.serialize(s)
    inst.free_state(s)
    before = inst.outputs()
    bad, words = _malformed(data)[case]
    inst.clear_log()
    st, restored = inst.deserialize(bad)
    assert st == ERROR and restored is None
    assert words in inst.last_error(), inst.log
    assert inst.outputs() == before
    assert inst.do_step(t, 0.005) == OK                  # the instance is unharmed


def test_serialize_checks_the_buffer_size(instances, fmu):
    import ctypes as C
    inst, _ = started(instances, fmu, "small_buffer", steps=1)
    st, s = inst.get_state()
    n = C.c_size_t()
    assert inst.f["fmi2SerializedFMUstateSize"](inst.c, s, C.byref(n)) == OK
    buf = C.create_string_buffer(n.value - 1)
    assert inst.f["fmi2SerializeFMUstate"](inst.c, s, buf, n.value - 1) == ERROR
    assert "needs" in inst.last_error()


def test_state_restores_the_state_machine_state(instances, fmu):
    """A state taken in StepComplete brings a terminated instance back to stepping."""
    inst, t = started(instances, fmu, "machine", steps=3)
    st, s = inst.get_state()
    expected, _ = run(inst, fmu, 3, t0=t, k0=3)
    assert inst.terminate() == OK
    assert inst.do_step(t, 0.005) == ERROR
    assert inst.set_state(s) == OK
    assert run(inst, fmu, 3, t0=t, k0=3)[0] == expected
