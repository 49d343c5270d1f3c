"""The damping controller of eq. 14 (docs/controller.md §2.8-2.9): one forward-Euler step of
delta' = (ref - measured)/D - delta/T, saturated; inactive: the error term is dropped."""
from .rotation import saturate


def damping_step(delta, ref, measured, D, T, dt, limit, active):
    rate = ((ref - measured) / D if active else 0.0) - delta / T
    return saturate(delta + dt * rate, limit)
