"""The campaign on Dask distributed, with tiny closed-loop runs (the robot standing for a
fraction of a second; each run costs a few seconds of wall time, mostly the plant's set-down):

- a 2-worker LocalCluster gives bit-identical traces and summaries to the same runs made one
  after the other in this process;
- the run cache: a second campaign runs nothing new; a changed parameter reruns only its run;
  an interrupted campaign resumes with the runs it had not stored;
- a worker killed mid-run: the run is redone elsewhere, the campaign completes, every run is
  stored and counted once;
- the FMU reaches a worker that cannot see the campaign's file; errors name the run.

The campaigns connect by address to one LocalCluster (conftest.py: the --scheduler path);
`Campaign` starting its own LocalCluster is what the other validation tests use."""
from __future__ import annotations

import dataclasses
import json
import os
import signal
import socket
import threading
import time

import dask
import pytest

from pybullet_host.master import TIMING_KEYS, RunSettings, run
from pybullet_host.sensors import SensorModel
from validation.campaign import Campaign, Job, RunFailed
from validation.cluster import ClusterError
from validation.run_cache import RunCache
from validation.run_identity import sha256_file
from validation.run_task import FmuRef, local_fmu

# Wall-clock measurements of the machine, not results of the run.
TIMING = TIMING_KEYS       # the summary's wall-clock figures (pybullet_host.master)


def stand(**kw) -> RunSettings:
    return RunSettings(scenario="stand", stand_start=0.1, stand_end=kw.pop("stand_end", 0.2),
                       progress=False, **kw)


JOBS = [Job("nominal", stand(), keep_trace=True),
        Job("noisy_heavy", stand(sensor_model=SensorModel(noise={"gyro": 0.005, "ft": 1.0},
                                                          bias={"acc": 0.05}, seed=3),
                                 mass_scale=1.03), keep_trace=True),
        Job("light", stand(mass_scale=0.97), keep_trace=True)]


def results(summary: dict) -> str:
    """The summary without its timings, as text: equal text is equal bits (json writes the
    shortest repr that reads back to the same double; NaN as NaN)."""
    return json.dumps({k: v for k, v in summary.items() if k not in TIMING}, sort_keys=True)


@pytest.fixture(scope="module")
def serial(fmu_path, tmp_path_factory):
    """The jobs run one after the other in this process: {name: (summary, trace bytes)}."""
    out = tmp_path_factory.mktemp("serial")
    ref = {}
    for j in JOBS:
        r = run(j.settings, fmu_path, out_dir=out, name=j.name)
        ref[j.name] = (r.summary, r.trace_path.read_bytes())
    return ref


def campaign(fmu_path, out, cluster, cache=None) -> Campaign:
    return Campaign(fmu_path, out, progress=False, scheduler=cluster.scheduler_address,
                    cache_dir=cache)


def test_two_workers_give_the_serial_results_bit_for_bit(fmu_path, tmp_path, cluster, serial):
    with campaign(fmu_path, tmp_path / "runs", cluster) as c:
        outs = c.run(JOBS)
        assert c.runs == len(JOBS) and c.reused == 0
    assert len({o.worker for o in outs.values()}) == 2          # both workers ran runs
    for j in JOBS:
        o = outs[j.name]
        summary, trace = serial[j.name]
        assert o.trace_path == tmp_path / "runs" / f"{j.name}.csv"
        assert o.trace_path.read_bytes() == trace, j.name
        assert results(o.summary) == results(summary), j.name
        assert o.command.startswith("python -m pybullet_host run --scenario stand")


def test_second_campaign_runs_nothing_new_and_a_change_reruns_only_its_run(
        fmu_path, tmp_path, cluster, serial):
    cache = tmp_path / "cache"
    jobs = [JOBS[0], dataclasses.replace(JOBS[2], keep_trace=False)]
    with campaign(fmu_path, tmp_path / "a", cluster, cache) as c:
        first = c.run(jobs)
        assert (c.runs, c.reused) == (2, 0)
    assert len(RunCache(cache)) == 2
    with campaign(fmu_path, tmp_path / "b", cluster, cache) as c:
        again = c.run(jobs)
        assert (c.runs, c.reused) == (0, 2)
    for j in jobs:
        assert again[j.name].from_cache and not first[j.name].from_cache
        assert again[j.name].summary == first[j.name].summary
    # The kept trace comes back from the cache into the new campaign's folder, as run.
    assert again["nominal"].trace_path == tmp_path / "b" / "nominal.csv"
    assert again["nominal"].trace_path.read_bytes() == serial["nominal"][1]
    changed = [jobs[0], Job("light", stand(mass_scale=0.96))]
    with campaign(fmu_path, tmp_path / "c", cluster, cache) as c:
        third = c.run(changed)
        assert (c.runs, c.reused) == (1, 1)
    assert third["nominal"].from_cache and not third["light"].from_cache
    assert third["light"].summary["sim_time"] == pytest.approx(0.3)
    assert len(RunCache(cache)) == 3


def test_a_job_that_wants_a_trace_the_cache_lacks_is_run(fmu_path, tmp_path, cluster):
    cache = tmp_path / "cache"
    light = JOBS[2]
    with campaign(fmu_path, tmp_path / "a", cluster, cache) as c:
        c.run([dataclasses.replace(light, keep_trace=False)])
    with campaign(fmu_path, tmp_path / "b", cluster, cache) as c:
        o = c.run([light])["light"]
        assert (c.runs, c.reused) == (1, 0)
    assert o.trace_path.is_file()
    with campaign(fmu_path, tmp_path / "c", cluster, cache) as c:  # now the entry has it
        assert c.run([light])["light"].from_cache and c.reused == 1


def test_an_interrupted_campaign_resumes(fmu_path, tmp_path, cluster, monkeypatch):
    """Ctrl-C (KeyboardInterrupt) right after the first run is stored: the finished run stays
    in the cache, the pending ones are cancelled, and the next campaign runs only the others.
    The interrupt is raised in the campaign's own loop, where the main thread stores results
    (a signal sent from a thread lands wherever the main thread happens to be, which made the
    test depend on the machine's load)."""
    cache = tmp_path / "cache"
    jobs = [Job(f"r{i}", stand(mass_scale=1.0 + 0.01 * i)) for i in range(4)]
    put = RunCache.put

    def put_then_interrupt(self, *args, **kwargs):
        put(self, *args, **kwargs)
        raise KeyboardInterrupt

    monkeypatch.setattr(RunCache, "put", put_then_interrupt)
    with pytest.raises(KeyboardInterrupt):
        with campaign(fmu_path, tmp_path / "a", cluster, cache) as c:
            c.run(jobs)
    monkeypatch.setattr(RunCache, "put", put)
    assert len(RunCache(cache)) == 1
    with campaign(fmu_path, tmp_path / "b", cluster, cache) as c:
        outs = c.run(jobs)
        assert (c.runs, c.reused) == (len(jobs) - 1, 1)
    assert set(outs) == {j.name for j in jobs}
    assert len(RunCache(cache)) == len(jobs)


def test_a_worker_killed_mid_run_has_its_run_redone(fmu_path, tmp_path, cluster, serial):
    """SIGKILL to the worker process while it runs a job: the nanny restarts the worker, the
    scheduler gives the run to a live worker, the campaign completes with every result equal
    to the serial run's, each stored and counted once."""
    cache = tmp_path / "cache"
    jobs = JOBS      # several seconds each: the kill lands inside master.run
    killed = {}

    def kill_a_busy_worker(client, pids):
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            busy = {w: keys for w, keys in client.processing().items() if keys}
            if busy:
                time.sleep(1.0)          # into the run, before its end (several seconds)
                busy = {w: keys for w, keys in client.processing().items() if keys}
                address, keys = next(iter(busy.items()))
                killed.update(address=address, key=str(keys[0]), pid=pids[address])
                os.kill(pids[address], signal.SIGKILL)
                return
            time.sleep(0.05)

    with campaign(fmu_path, tmp_path / "runs", cluster, cache) as c:
        pids = c.client.run(os.getpid)
        killer = threading.Thread(target=kill_a_busy_worker, args=(c.client, pids), daemon=True)
        killer.start()
        outs = c.run(jobs)
        killer.join()
        assert c.runs == len(jobs) and c.reused == 0
        c.client.wait_for_workers(2, timeout=60)   # the nanny's replacement, for later tests
    assert killed, "no worker was busy: nothing was killed"
    with pytest.raises(ProcessLookupError):
        os.kill(killed["pid"], 0)                  # that process is gone
    name = next(j.name for j in jobs if f"-{j.name}-" in killed["key"])
    assert outs[name].worker != killed["address"]  # redone by another worker process
    assert set(outs) == {j.name for j in jobs}
    assert len(RunCache(cache)) == len(jobs)       # one entry per run: none lost, none twice
    for j in jobs:           # the redone run too: the serial run's results, bit for bit
        assert outs[j.name].trace_path.read_bytes() == serial[j.name][1], j.name
        assert results(outs[j.name].summary) == results(serial[j.name][0]), j.name
    with campaign(fmu_path, tmp_path / "again", cluster, cache) as c:
        assert c.run(jobs) and (c.runs, c.reused) == (0, len(jobs))


def test_the_fmu_reaches_a_worker_that_cannot_see_the_campaigns_file(fmu_path, tmp_path,
                                                                      cluster):
    sha = sha256_file(fmu_path)
    with campaign(fmu_path, tmp_path, cluster) as c:
        # As on a machine without the campaign's files: the path does not exist there.
        shipped = c.client.submit(local_fmu, FmuRef("/nonexistent/HRP4CStabilizer.fmu", sha),
                                  pure=False).result()
        assert str(shipped) != str(fmu_path)
        assert c.client.submit(sha256_file, shipped, pure=False).result() == sha
        # A submitted function gets the worker's copy wherever it names the FMU.
        assert c.submit(sha256_file, fmu_path).result() == sha
        assert c.submit(sha256_file, str(fmu_path)).result() == sha
        assert c.runs == 2


def test_a_failing_run_is_named_with_its_command(fmu_path, tmp_path, cluster):
    with campaign(fmu_path, tmp_path, cluster) as c:
        with pytest.raises(RunFailed, match=r"run bad failed: ValueError: unknown scenario"
                                            r"(.|\n)*repeat it with: python -m pybullet_host"):
            c.run([Job("bad", RunSettings(scenario="no_such", progress=False))])
        with pytest.raises(ValueError, match="unknown plant profile"):
            c.run([Job("soft", stand(plant="soft"))])


def test_an_unreachable_scheduler_is_a_clear_error(fmu_path, tmp_path):
    with socket.socket() as s:             # a loopback port nothing listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    with dask.config.set({"distributed.comm.timeouts.connect": "2s"}):
        with pytest.raises(ClusterError, match=f"cannot reach the Dask scheduler at "
                                               f"'tcp://127.0.0.1:{port}'"):
            with Campaign(fmu_path, tmp_path, scheduler=f"tcp://127.0.0.1:{port}"):
                pass


def test_workers_and_a_scheduler_exclude_each_other(tmp_path):
    with pytest.raises(ValueError, match="local cluster"):
        Campaign("x.fmu", tmp_path, workers=2, scheduler="tcp://127.0.0.1:1")
    with pytest.raises(ValueError, match="at least 1"):
        Campaign("x.fmu", tmp_path, workers=0)


def test_a_missing_fmu_is_named(tmp_path):
    with pytest.raises(FileNotFoundError, match="make fmu"):
        with Campaign(tmp_path / "none.fmu", tmp_path):
            pass


def test_a_campaign_on_another_engine_runs_every_job_there(fmu_path, tmp_path, cluster, serial):
    """engine="mujoco": the jobs' settings (PyBullet by default) run on the MuJoCo plant; the
    command that repeats a run says so, its results are MuJoCo's own (the same run made
    directly), and PyBullet's differ (another simulator)."""
    job = JOBS[0]
    direct = run(dataclasses.replace(job.settings, engine="mujoco"), fmu_path,
                 out_dir=tmp_path / "direct", name=job.name)
    with Campaign(fmu_path, tmp_path / "c", progress=False, engine="mujoco",
                  scheduler=cluster.scheduler_address) as c:
        o = c.run([job])[job.name]
        assert "with the mujoco plant" in c.where()
    assert "--engine mujoco" in o.command
    assert results(o.summary) == results(direct.summary)
    assert results(o.summary) != results(serial[job.name][0])
    with pytest.raises(ValueError, match="unknown engine"):
        Campaign(fmu_path, tmp_path, engine="ode")


def test_one_job_on_both_engines_keeps_both_runs(fmu_path, tmp_path, cluster, serial):
    """`on_engine`: inside the block the same job (same name, same settings) runs on MuJoCo,
    with its trace in out_dir/mujoco/, while the PyBullet run of the same name keeps its own
    trace and result; after the block the campaign is on its own engine again (the memo
    answers the PyBullet job without a new run)."""
    job = JOBS[0]
    with campaign(fmu_path, tmp_path / "c", cluster) as c:
        ref = c.run([job])[job.name]
        with c.on_engine("mujoco"):
            other = c.run([job])[job.name]
            assert "with the mujoco plant" in c.where()
        again = c.run([job])[job.name]
        assert c.runs == 2
        with pytest.raises(ValueError, match="unknown engine"):
            with c.on_engine("ode"):
                pass
    assert ref.trace_path == tmp_path / "c" / f"{job.name}.csv"
    assert other.trace_path == tmp_path / "c" / "mujoco" / f"{job.name}.csv"
    assert ref.trace_path.read_bytes() == serial[job.name][1]
    assert other.trace_path.read_bytes() != serial[job.name][1]
    assert results(ref.summary) == results(serial[job.name][0]) == results(again.summary)
    assert "--engine mujoco" in other.command and "--engine" not in ref.command
