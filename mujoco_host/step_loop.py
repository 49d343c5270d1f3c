"""The C loop of the MuJoCo plant's physics steps (step_loop.c), bound to one plant.

`native.load()` gives the library; where it is missing or built for another MuJoCo the plant
runs its Python loop, which does the same steps (`Plant.native` tells which runs).
"""
from __future__ import annotations

import ctypes

import numpy as np

_dp = ctypes.POINTER(ctypes.c_double)
_ip = ctypes.POINTER(ctypes.c_int)


class Servos(ctypes.Structure):
    _fields_ = [("n_joints", ctypes.c_int), ("qadr", _ip), ("dadr", _ip), ("madr", _ip),
                ("kp", ctypes.c_double), ("kd", ctypes.c_double), ("dt", ctypes.c_double),
                ("has_effort", ctypes.c_int), ("kv", _dp), ("effort_kv", _dp),
                ("effort_dt", _dp), ("limit", _dp), ("band_factor", ctypes.c_double)]


class Period(ctypes.Structure):
    _fields_ = [("n", ctypes.c_int), ("ff", ctypes.c_int), ("q0", _dp), ("dq", _dp),
                ("q_cmd", _dp), ("vel", _dp)]


def declare(lib) -> None:
    lib.step_loop_run.restype = ctypes.c_int
    lib.step_loop_run.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.POINTER(Servos),
                                  ctypes.POINTER(Period), ctypes.c_int, _dp, _dp, _dp]


def _ptr(a: np.ndarray, kind):
    return a.ctypes.data_as(kind)


class StepLoop:
    """The C loop bound to one plant's model, data and servos (with their gains `kv` and
    inertia addresses `madr`). The arrays it points into are kept here (`_keep`), so they live
    as long as the loop."""

    def __init__(self, lib, model, data, servos, band_factor: float):
        self.lib, self.model, self.data = lib, model, data
        self._m, self._d = model._address, data._address
        i32 = lambda a: np.ascontiguousarray(a, dtype=np.intc)  # noqa: E731
        f64 = lambda a: np.ascontiguousarray(a, dtype=np.float64)  # noqa: E731
        has_effort = servos.effort is not None
        n = len(servos.qadr)
        zeros = np.zeros(n)
        keep = {"qadr": i32(servos.qadr), "dadr": i32(servos.dadr), "madr": i32(servos.madr),
                "kv": f64(servos.kv),
                "effort_kv": f64(servos._effort_kv) if has_effort else zeros,
                "effort_dt": f64(servos._effort_dt) if has_effort else zeros,
                "limit": f64(servos._limit) if has_effort else zeros}
        self._keep = keep
        self.servos_c = Servos(n, _ptr(keep["qadr"], _ip), _ptr(keep["dadr"], _ip),
                               _ptr(keep["madr"], _ip), servos.kp, servos.kd,
                               servos.physics_dt, int(has_effort), _ptr(keep["kv"], _dp),
                               _ptr(keep["effort_kv"], _dp), _ptr(keep["effort_dt"], _dp),
                               _ptr(keep["limit"], _dp), band_factor)
        self._servos_ref = ctypes.byref(self.servos_c)
        self.target = np.zeros(n)
        # The period's line, in buffers of fixed address (one struct for every call).
        self._line = {k: np.zeros(n) for k in ("q0", "dq", "q_cmd", "vel")}
        self.period_c = Period(0, 0, *(_ptr(self._line[k], _dp)
                                       for k in ("q0", "dq", "q_cmd", "vel")))
        self._period_ref = ctypes.byref(self.period_c)
        self._target_p = _ptr(self.target, _dp)
        self._engine = ctypes.c_double(0.0)
        self._engine_ref = ctypes.byref(self._engine)
        self._state_p = None

    def begin(self, q0, dq, q_cmd, vel, n: int, ff: int, state: np.ndarray) -> None:
        """The period to run: its line (servos.plan) and the buffer of the saved state."""
        line = self._line
        np.copyto(line["q0"], q0)
        np.copyto(line["dq"], dq)
        np.copyto(line["q_cmd"], q_cmd)
        np.copyto(line["vel"], vel)
        self.period_c.n, self.period_c.ff = n, ff
        if self._state_p is None or self._state_p[0] is not state:
            self._state_p = (state, _ptr(state, _dp))

    def run(self, first: int) -> tuple:
        """Steps `first`..n of the period of `begin` (see step_loop.c); returns (0 or the
        step whose torque passed the limit, seconds spent in mj_step)."""
        self._engine.value = 0.0
        k = self.lib.step_loop_run(self._m, self._d, self._servos_ref, self._period_ref, first,
                                   self._target_p, self._state_p[1], self._engine_ref)
        return k, self._engine.value
