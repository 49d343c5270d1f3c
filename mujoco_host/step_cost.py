"""Per-physics-step cost of the two engines on the standing robot:
`python -m mujoco_host.step_cost [--steps N]`.

For each engine: the plant standing (bent knees, flat ground, settled 0.5 s), then N physics
steps held, timed two ways: the engine's own step alone (`p.stepSimulation`, `mj_step`), and
the plant's step (`Plant.hold`: the servo and bush updates of each step and the sensors' work
per 5 ms period included). PyBullet's plant locks the joints a run would lock
(`plant_description.Physics.lockable_joints`). Median of 5 repeats; figures only (a loaded
machine moves them)."""
from __future__ import annotations

import argparse
import statistics
import time


def _time(f, n: int, repeats: int = 5) -> float:
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f(n)
        out.append((time.perf_counter() - t0) / n)
    return statistics.median(out)


def measure(engine: str, steps: int) -> dict:
    from pybullet_host.plant_interface import plant_class
    kw = {}
    if engine == "pybullet":
        # As a run builds it: the lockable joints, which the bent-knee stand holds at 0, locked.
        from pybullet_host.plant_description import plant_description
        kw["locked_joints"] = dict.fromkeys(plant_description().physics.lockable_joints, 0.0)
    pl = plant_class(engine)(**kw)
    try:
        pl.stand(settle=0.5)
        if engine == "mujoco":
            import mujoco
            m, d = pl.model, pl.data

            def raw(n):
                for _ in range(n):
                    mujoco.mj_step(m, d)
        else:
            import pybullet as p
            cid = pl.cid

            def raw(n):
                for _ in range(n):
                    p.stepSimulation(physicsClientId=cid)
        plant_step = _time(lambda n: pl.hold(n * pl.physics_dt), steps)
        pl.stand(settle=0.5)
        engine_step = _time(raw, steps)
        return {"engine": engine, "engine_step_us": 1e6 * engine_step,
                "plant_step_us": 1e6 * plant_step}
    finally:
        pl.close()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m mujoco_host.step_cost", description=__doc__)
    ap.add_argument("--steps", type=int, default=1000)
    args = ap.parse_args(argv)
    rows = [measure(e, args.steps) for e in ("pybullet", "mujoco")]
    for r in rows:
        print(f"{r['engine']:9s} engine step {r['engine_step_us']:7.1f} us   "
              f"plant step {r['plant_step_us']:7.1f} us")
    print(f"mujoco / pybullet plant step: {rows[1]['plant_step_us'] / rows[0]['plant_step_us']:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
