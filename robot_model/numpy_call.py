"""Evaluate a CasADi Function on NumPy arrays, one point or a batch of points.

``evaluate(function, *inputs) -> tuple of np.ndarray``

Each input has the Function's input shape (``(n,)`` for an n x 1 vector, ``(r, c)`` for a matrix,
``()`` or a float for a scalar) or that shape with one leading batch dimension ``N``; inputs
without the batch dimension are repeated over the batch. Outputs come back in the same
convention: ``(n,)``, ``(r, c)``, or a float; with a leading ``N`` for a batch. A batch is
evaluated by one ``Function.map(N)`` call, so the loop runs in CasADi, not in Python.
"""
import functools

import casadi as ca
import numpy as np


def _numpy_shape(rows: int, cols: int) -> tuple:
    if rows == 1 and cols == 1:
        return ()
    if cols == 1:
        return (rows,)
    return (rows, cols)


@functools.lru_cache(maxsize=64)
def _mapped(function: ca.Function, n: int) -> ca.Function:
    return function.map(n, "serial")


def _to_columns(value: np.ndarray, rows: int, cols: int, n: int) -> np.ndarray:
    """(N, r, c) -> r x (c N), the horizontal stacking Function.map expects."""
    return value.reshape(n, rows, cols).transpose(1, 0, 2).reshape(rows, n * cols)


def _from_columns(value: np.ndarray, rows: int, cols: int, n: int) -> np.ndarray:
    out = value.reshape(rows, n, cols).transpose(1, 0, 2)
    return out.reshape((n,) + _numpy_shape(rows, cols))


def evaluate(function: ca.Function, *inputs):
    if len(inputs) != function.n_in():
        raise TypeError(f"{function.name()} takes {function.n_in()} inputs, got {len(inputs)}")
    arrays, batch = [], None
    for i, value in enumerate(inputs):
        value = np.asarray(value, dtype=float)
        shape = _numpy_shape(*function.size_in(i))
        if value.shape == shape:
            arrays.append((value, False))
        elif value.shape[1:] == shape and value.ndim == len(shape) + 1:
            if batch is not None and value.shape[0] != batch:
                raise ValueError(f"{function.name()}: inconsistent batch sizes")
            batch = value.shape[0]
            arrays.append((value, True))
        else:
            raise ValueError(f"{function.name()} input {function.name_in(i)}: expected shape "
                             f"{shape} or (N,) + {shape}, got {value.shape}")

    if batch is None:
        results = function(*[ca.DM(v.reshape(function.size_in(i)))
                             for i, (v, _) in enumerate(arrays)])
        results = results if isinstance(results, (list, tuple)) else [results]
        outputs = []
        for i, result in enumerate(results):
            out = np.array(result.full()).reshape(_numpy_shape(*function.size_out(i)))
            outputs.append(float(out) if out.shape == () else out)
        return tuple(outputs)

    mapped = _mapped(function, batch)
    args = []
    for i, (value, batched) in enumerate(arrays):
        rows, cols = function.size_in(i)
        if not batched:
            value = np.broadcast_to(value, (batch,) + value.shape)
        args.append(ca.DM(_to_columns(np.ascontiguousarray(value), rows, cols, batch)))
    results = mapped(*args)
    results = results if isinstance(results, (list, tuple)) else [results]
    return tuple(_from_columns(np.array(result.full()), *function.size_out(i), batch)
                 for i, result in enumerate(results))
