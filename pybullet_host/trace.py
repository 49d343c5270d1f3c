"""Trace files of co-simulation runs: one CSV per run, a row per controller period, the first
column `time`, then every FMU input and output by its FMU name and the simulator ground truth
as `truth.*`; a JSON sidecar (`<trace>.json`) holds the run's settings and summary.

CSV because every FMI tool reads it (`fmpy simulate --input-file`, fmpy.util.read_csv, the
cross-check tooling); values are written with 17 significant digits so a replay of the
recorded inputs feeds the FMU bit for bit what it got in the run."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np


class TraceRecorder:
    """Rows of a fixed set of columns, preallocated (the 5 ms loop only copies into it)."""

    def __init__(self, columns: list[str], capacity: int):
        if len(set(columns)) != len(columns):
            dup = sorted({c for c in columns if columns.count(c) > 1})
            raise ValueError(f"duplicate trace columns: {dup}")
        self.columns = list(columns)
        self._data = np.full((max(int(capacity), 1), len(columns)), np.nan)
        self.n = 0

    def column_index(self, names) -> np.ndarray:
        position = {c: i for i, c in enumerate(self.columns)}
        return np.array([position[c] for c in names], dtype=int)

    def blocks(self, sizes) -> list[slice]:
        """The columns cut into consecutive blocks of these sizes, as slices of a row (a
        master writes each group of values into its block in one copy)."""
        if sum(sizes) != len(self.columns):
            raise ValueError(f"blocks of {sum(sizes)} columns for {len(self.columns)}")
        ends = np.cumsum([0] + list(sizes))
        return [slice(int(a), int(b)) for a, b in zip(ends[:-1], ends[1:])]

    def row(self) -> np.ndarray:
        """The next row to fill (a view); rows beyond the capacity grow the buffer."""
        if self.n == len(self._data):
            self._data = np.vstack([self._data, np.full_like(self._data, np.nan)])
        r = self._data[self.n]
        self.n += 1
        return r

    @property
    def data(self) -> np.ndarray:
        return self._data[: self.n]

    def as_dict(self) -> dict[str, np.ndarray]:
        return {c: self.data[:, i] for i, c in enumerate(self.columns)}

    def write(self, path: str | Path, metadata: dict | None = None) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        write_csv(path, self.columns, self.data)
        if metadata is not None:
            write_metadata(path, metadata)
        return path


def write_csv(path: str | Path, columns: list[str], data: np.ndarray) -> None:
    header = ",".join(f'"{c}"' if "," in c else c for c in columns)
    np.savetxt(path, data, delimiter=",", header=header, comments="", fmt="%.17g")


def metadata_path(trace_path: str | Path) -> Path:
    p = Path(trace_path)
    return p.with_suffix(p.suffix + ".json")


def write_metadata(trace_path: str | Path, metadata: dict) -> Path:
    path = metadata_path(trace_path)
    path.write_text(json.dumps(metadata, indent=2, sort_keys=True, default=jsonable) + "\n")
    return path


def jsonable(x):
    """json.dumps' default= for NumPy scalars and arrays and paths (traces, reports, bench)."""
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, Path):
        return str(x)
    raise TypeError(f"not JSON serialisable: {type(x).__name__}")


def read_trace(path: str | Path) -> dict[str, np.ndarray]:
    """{column: values} of a trace CSV."""
    path = Path(path)
    with path.open() as f:
        header = f.readline().strip()
    columns = [c.strip('"') for c in header.split(",")]
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.shape[1] != len(columns):
        raise ValueError(f"{path}: {data.shape[1]} values per row but {len(columns)} column names")
    return {c: data[:, i] for i, c in enumerate(columns)}


def read_metadata(trace_path: str | Path) -> dict:
    return json.loads(metadata_path(trace_path).read_text())
