"""Order statistics of timing samples: what a real-time engineer reads off a distribution."""
from __future__ import annotations

import numpy as np


def describe(samples, subtract: float = 0.0, scale: float = 1.0, chunks: int = 0) -> dict:
    """median, p90, p99, p99.9, max, mean, min of `samples` (minus `subtract`, times
    `scale`); with chunks > 1 also the spread of the medians of that many consecutive chunks
    (how stable the median is over the run on a shared machine)."""
    x = (np.asarray(samples, dtype=np.float64) - subtract) * scale
    if x.size == 0:
        return {"n": 0}
    q = np.percentile(x, [50, 90, 99, 99.9])
    out = {"n": int(x.size), "median": float(q[0]), "p90": float(q[1]), "p99": float(q[2]),
           "p999": float(q[3]), "max": float(x.max()), "mean": float(x.mean()),
           "min": float(x.min())}
    if chunks > 1 and x.size >= chunks * 10:
        meds = [float(np.median(c)) for c in np.array_split(x, chunks)]
        out["chunk_medians"] = {"n": chunks, "min": min(meds), "max": max(meds)}
    return out
