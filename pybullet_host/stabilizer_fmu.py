"""The stabilizer FMU as the co-simulation master drives it: fmpy's low-level FMU2Slave with
value references looked up once from modelDescription.xml, and preallocated ctypes buffers so
that setting ~150 inputs and reading ~100 outputs every 5 ms costs one C call per FMI type.
The hot path (set_inputs, step, outputs) calls the FMU's ctypes functions as fmpy loaded them
(argument types set), past fmpy's per-call Python wrapper (its call logger is never set
here), with the status checked as fmpy checks it; the master writes its inputs straight into
the input buffer (`real_input_buffer`)."""
from __future__ import annotations

import ctypes
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE,
                       fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2Warning)

JOINT_INPUT_PREFIXES = ("sensor.q.", "ref.q.")


class FmuError(RuntimeError):
    """An FMI call did not return fmi2OK or fmi2Warning; the message holds the FMU's log."""


@dataclass
class VariableGroup:
    """Variables of one FMI type read or written together, with their buffers."""
    names: list[str]
    vrs: ctypes.Array
    values: ctypes.Array
    array: np.ndarray = field(repr=False)

    @classmethod
    def of(cls, names, vr_of, ctype):
        n = len(names)
        vrs = (ctypes.c_uint * n)(*[vr_of[name] for name in names])
        values = (ctype * n)()
        array = np.ctypeslib.as_array(values) if n else np.zeros(0)
        return cls(list(names), vrs, values, array)


class StabilizerFMU:
    """Load, parameterise and step HRP4CStabilizer.fmu.

    Usage:
        fmu = StabilizerFMU(path)
        fmu.instantiate(parameters={...})
        fmu.set_inputs(real_values_in_input_order, contact_R, contact_L)
        fmu.initialize()                     # tick 0
        fmu.step(t, h)                       # one doStep
        fmu.outputs()                        # real outputs, in output_names order
    """

    def __init__(self, fmu_path: str | Path, instance_name: str = "stabilizer"):
        self.path = Path(fmu_path)
        self.model_description = read_model_description(str(self.path))
        self._unzipdir = extract(str(self.path), unzipdir=tempfile.mkdtemp(prefix="hrp4c_fmu_"))
        self.instance_name = instance_name
        self.log: list[str] = []
        variables = self.model_description.modelVariables
        self.variables = {v.name: v for v in variables}
        self.real_inputs = [v.name for v in variables if v.causality == "input" and v.type == "Real"]
        self.boolean_inputs = [v.name for v in variables if v.causality == "input" and v.type == "Boolean"]
        self.real_outputs = [v.name for v in variables if v.causality == "output" and v.type == "Real"]
        self.integer_outputs = [v.name for v in variables if v.causality == "output" and v.type == "Integer"]
        self.boolean_outputs = [v.name for v in variables if v.causality == "output" and v.type == "Boolean"]
        vr_of = {v.name: v.valueReference for v in variables}
        self._vr_of = vr_of
        self._in_real = VariableGroup.of(self.real_inputs, vr_of, ctypes.c_double)
        self._in_bool = VariableGroup.of(self.boolean_inputs, vr_of, ctypes.c_int)
        self._out_real = VariableGroup.of(self.real_outputs, vr_of, ctypes.c_double)
        self._out_int = VariableGroup.of(self.integer_outputs, vr_of, ctypes.c_int)
        self._out_bool = VariableGroup.of(self.boolean_outputs, vr_of, ctypes.c_int)
        self.slave: FMU2Slave | None = None

    # -- lifecycle ---------------------------------------------------------
    def instantiate(self, start_time: float = 0.0, parameters: dict | None = None):
        md = self.model_description
        self.slave = FMU2Slave(guid=md.guid, unzipDirectory=self._unzipdir,
                               modelIdentifier=md.coSimulation.modelIdentifier,
                               instanceName=self.instance_name)
        self._callbacks = self._make_callbacks()
        self.slave.instantiate(loggingOn=False, callbacks=self._callbacks)
        self.slave.setupExperiment(startTime=start_time)
        self.slave.enterInitializationMode()
        if parameters:
            self.set_parameters(parameters)
        f, c = self.slave._functions, self.slave.component
        # (function, its fixed arguments) of each hot-path call.
        self._hot_set = [(f["fmi2SetReal"], (c, self._in_real.vrs, len(self.real_inputs),
                                             self._in_real.values)),
                         (f["fmi2SetBoolean"], (c, self._in_bool.vrs, len(self.boolean_inputs),
                                                self._in_bool.values))]
        self._hot_get = [(f["fmi2GetReal"], (c, self._out_real.vrs, len(self.real_outputs),
                                             self._out_real.values)),
                         (f["fmi2GetInteger"], (c, self._out_int.vrs, len(self.integer_outputs),
                                                self._out_int.values)),
                         (f["fmi2GetBoolean"], (c, self._out_bool.vrs,
                                                len(self.boolean_outputs), self._out_bool.values))]
        self._do_step = f["fmi2DoStep"]
        self._component = c

    def _make_callbacks(self):
        """Keep this instance's log messages. The FMU formats its messages itself and passes
        them with '%' doubled and no arguments, so no varargs proxy is needed (fmpy's proxy
        is process-global: it would mix the messages of several instances)."""
        def logger(env, instance, status, category, message):
            text = message.decode(errors="replace").replace("%%", "%")
            self.log.append(f"[{category.decode(errors='replace')}] {text}")
            del self.log[:-200]   # the recent past is what explains a failure
        callbacks = fmi2CallbackFunctions()
        callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        libc = ctypes.CDLL(None)
        libc.calloc.restype = ctypes.c_void_p
        libc.free.argtypes = [ctypes.c_void_p]
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(libc.calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(libc.free)
        return callbacks

    def initialize(self):
        """Leave initialisation mode: the FMU runs tick 0 on the inputs set so far."""
        self.slave.exitInitializationMode()

    def set_parameters(self, parameters: dict):
        for name, value in parameters.items():
            v = self.variables.get(name)
            if v is None:
                raise KeyError(f"the FMU has no variable {name!r}")
            if v.type == "Real":
                self.slave.setReal([v.valueReference], [float(value)])
            elif v.type == "Integer":
                self.slave.setInteger([v.valueReference], [int(value)])
            elif v.type == "Boolean":
                self.slave.setBoolean([v.valueReference], [bool(value)])
            else:
                raise TypeError(f"{name}: unsupported type {v.type}")

    def get(self, name: str):
        v = self.variables[name]
        getter = {"Real": self.slave.getReal, "Integer": self.slave.getInteger,
                  "Boolean": self.slave.getBoolean}[v.type]
        return getter([v.valueReference])[0]

    def terminate(self):
        if self.slave is not None:
            self.slave.terminate()
            self.slave.freeInstance()
            self.slave = None

    def close(self):
        if self.slave is not None:
            try:
                self.slave.freeInstance()
            finally:
                self.slave = None
        shutil.rmtree(self._unzipdir, ignore_errors=True)

    # -- the 5 ms hot path ------------------------------------------------------
    def input_index(self, names):
        """Positions of the given Real input names in the input vector."""
        position = {n: i for i, n in enumerate(self.real_inputs)}
        return np.array([position[n] for n in names], dtype=int)

    def output_index(self, names):
        position = {n: i for i, n in enumerate(self.real_outputs)}
        return np.array([position[n] for n in names], dtype=int)

    @property
    def real_input_buffer(self) -> np.ndarray:
        """The Real inputs' buffer (`real_inputs` order), a NumPy view that `set_inputs`
        sends: a master that writes its inputs here passes it back to skip the copy."""
        return self._in_real.array

    def set_inputs(self, real_values: np.ndarray, booleans: np.ndarray):
        """All Real inputs (in `real_inputs` order) and Boolean inputs (in `boolean_inputs`)."""
        if real_values is not self._in_real.array:
            self._in_real.array[:] = real_values
        self._in_bool.array[:] = booleans
        for function, args in self._hot_set:
            self._check(function(*args))

    def step(self, t: float, h: float):
        self._check(self._do_step(self._component, t, h, 1))

    def outputs(self):
        """(real outputs, integer outputs, boolean outputs) as NumPy views of the buffers:
        copy them if you keep them past the next call."""
        for function, args in self._hot_get:
            self._check(function(*args))
        return self._out_real.array, self._out_int.array, self._out_bool.array

    def _check(self, status):
        """A status worse than fmi2Warning raises FmuError with the FMU's last log messages
        (fmpy's own wrapper would raise FMICallException without them)."""
        if status > fmi2Warning:
            raise FmuError(f"status {status}: " + " | ".join(self.log[-5:]))
