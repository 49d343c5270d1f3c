"""The campaign's closing sentence tells the engine's share of the executed runs' worker time
(validation/campaign_cli.py campaign_text), and a run's summary carries its engine time."""
from types import SimpleNamespace

from validation.campaign_cli import campaign_text


def _campaign(**kw):
    c = dict(runs=3, reused=0, cache_dir=None, batches=[3], workers=2, run_seconds=300.0,
             engine_seconds=120.0, where=lambda: "a Dask LocalCluster of 2 worker process(es)")
    c.update(kw)
    return SimpleNamespace(**c)


def test_the_engine_floor_is_the_engine_time_over_the_workers():
    text = campaign_text(_campaign(), 240.0)
    assert "5.0 min of worker time, 2.0 min / 2 workers = 1.0 min of it in the physics " \
           "engine's own step" in text
    # on an existing cluster the worker count is not known here: the engine time alone
    text = campaign_text(_campaign(workers=None), 240.0)
    assert "2.0 min of it in the physics engine's own step" in text and "workers =" not in text
    assert "physics engine" not in campaign_text(_campaign(runs=0, engine_seconds=0.0), 1.0)


def test_a_run_summary_carries_its_engine_seconds(fmu_path):
    from pybullet_host.master import RunSettings, run
    s = run(RunSettings(scenario="stand", stand_start=0.1, stand_end=0.1, progress=False),
            fmu_path).summary
    # placement and settling step the engine too, so the whole run's engine time is at least
    # the loop's (time_per_period_us["physics_engine"] per 5 ms tick) and below its wall time
    loop_engine = s["time_per_period_us"]["physics_engine"] * 1e-6 * round(s["sim_time"] / 0.005)
    assert loop_engine <= s["engine_seconds"] < s["wall_time"]
