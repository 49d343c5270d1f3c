"""Many closed-loop runs on Dask distributed: batches, bisections, a memo and a cache.

A campaign runs on a Dask LocalCluster of one worker process per core, or on an existing Dask
cluster by its scheduler's address (`cluster.py`). Each run is one `pybullet_host.master.run`
on some worker (`run_task.py`); a run is deterministic (its sensor noise, tiles and pushes are
seeded by its own settings), so its result does not depend on the worker, the number of
workers or the order. Results are kept twice: in this campaign's memo by settings (identical
settings run once per campaign) and, with a cache folder, on disk by the run's full settings and
the identity of the FMU, the model file, the plant description and the plant's code
(`run_identity.py`, `run_cache.py`), so a campaign run again reuses what is still valid and an
interrupted one resumes. Every result is stored by this process as it arrives: a worker that
dies mid-run has that run redone elsewhere by Dask, and the run is stored and counted once.
Traces are written only for the runs that ask for it.

Experiments (the sections of `make validate`, the Monte Carlo campaign) say what to run
(`Job`, `Bisection`) and read `Outcome`s; how and where the runs execute is this module's.
"""
from __future__ import annotations

import contextlib
import dataclasses
import json
import math
import shlex
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from pybullet_host.master import BLOCKS, RunSettings


@dataclass
class Job:
    """One run: its name (unique in a campaign), its settings, and whether to keep its trace
    (written to <out_dir>/<name>.csv)."""
    name: str
    settings: RunSettings
    keep_trace: bool = False


@dataclass
class Outcome:
    """A run's result: the summary, the trace file (if the job kept it), the command that
    repeats the run; the worker that ran it, and whether it came from the on-disk cache."""
    name: str
    summary: dict
    trace_path: Path | None
    command: str
    worker: str = ""
    from_cache: bool = False


def _sensor_items(val, cast=repr) -> list[str]:
    """GROUP=VALUE / GROUP.AXIS=VALUE items of one sensor-model option (cli.parse_group_values
    reads them back)."""
    from pybullet_host.sensors import AXES
    items = val.items() if isinstance(val, dict) else [("q", val), ("gyro", val), ("acc", val),
                                                       ("ft", val)]
    out = []
    for g, v in items:
        if isinstance(v, (list, tuple)):
            names = AXES["ft_R" if g == "ft" else g]
            out += [f"{g}.{a}={cast(float(x))}" for a, x in zip(names, v) if x != 0]
        else:
            out.append(f"{g}={v}")
    return out


def command_line(s: RunSettings, name: str = "trace", out: str = "build/runs") -> str:
    """The `python -m pybullet_host run` command that repeats a run (its settings as options)."""
    from pybullet_host.disturbances import GaitPush
    from pybullet_host.terrain import Board, Flat, Slope, Tiles
    args = ["python", "-m", "pybullet_host", "run"]
    if s.pattern_file is not None:
        args += ["--pattern", s.pattern_file]
    else:
        args += ["--scenario", s.scenario]
    for opt, v in (("--steps", s.steps), ("--step-length", s.step_length),
                   ("--period", s.period), ("--ds-ratio", s.ds_ratio),
                   ("--stand-start", s.stand_start), ("--stand-end", s.stand_end), ("--zc", s.z_c),
                   ("--turn", None if s.turn_angle is None else math.degrees(s.turn_angle))):
        if v is not None:
            args += [opt, f"{v:g}"]
    args += ["--stabilizer", "on" if s.stabilizer else "off"]
    if s.disable:
        args += ["--disable", *s.disable]
    for k, v in s.fmu_parameters.items():
        args += ["--param", f"{k}={str(v).lower() if isinstance(v, bool) else v}"]
    for t, changes in s.parameter_schedule:
        for k, v in changes.items():
            args += ["--param-at", f"{t:g}:{k}={str(v).lower() if isinstance(v, bool) else v}"]
    if s.engine != "pybullet":
        args += ["--engine", s.engine]
    if s.plant != "compliant":
        args += ["--plant", s.plant]
    if s.bush_scale != 1.0:
        args += ["--bush-scale", f"{s.bush_scale:g}"]
    for pl in s.payloads:
        spec = f"{pl.link}:{pl.mass:g}"
        if any(pl.offset):
            spec += ":" + ":".join(f"{v:g}" for v in pl.offset)
        args += ["--payload", spec]
    t = s.terrain
    if isinstance(t, Slope):
        spec = f"slope:{math.degrees(t.angle):g}:{math.degrees(t.direction):g}"
        if t.start is not None:
            spec += f":{t.start:g}"
        args += ["--terrain", spec]
    elif isinstance(t, Tiles):
        spec = (f"tiles:{t.amplitude:g}:{math.degrees(t.max_inclination):g}:{t.tile:g}:"
                f"{t.seed}")
        if t.start is not None:
            spec += f":{t.start:g}"
        args += ["--terrain", spec]
    elif isinstance(t, Board):
        args += ["--terrain", f"board:{t.thickness:g}:{t.center[0]:g}:{t.center[1]:g}:"
                              f"{t.size[0]:g}:{t.size[1]:g}"]
    elif t is not None and not isinstance(t, Flat):
        args += ["--terrain", repr(t)]
    for p in s.pushes:
        az = math.degrees(math.atan2(p.direction[1], p.direction[0]))
        when = f"s{p.step}@{p.phase:g}" if isinstance(p, GaitPush) else f"{p.start:g}"
        args += ["--push", f"{p.force:g}:{az:g}:{when}:{p.duration:g}"
                           + ("" if p.link == "BODY" else f":{p.link}")]
    m = s.sensor_model
    if m is not None:
        for opt, val in (("--noise", m.noise), ("--bias", m.bias), ("--delay", m.delay),
                         ("--dropout", m.dropout)):
            if val:
                args += [opt, *_sensor_items(val)]
        args += ["--seed", str(m.seed)]
    if s.mass_scale != 1.0:
        args += ["--mass-scale", f"{s.mass_scale:g}"]
    if s.solver_iterations is not None:
        args += ["--solver-iterations", str(s.solver_iterations)]
    if s.physics_dt != 1e-3:
        args += ["--physics-dt", f"{s.physics_dt:g}"]
    if not s.lock_still_joints:
        args += ["--servo-every-joint"]
    args += ["--out", out, "--name", name]
    return shlex.join(args)


@dataclass
class Bisection:
    """Find the largest value in [lo, hi] for which `survives(summary)` holds, to `resolution`,
    assuming survival is monotone in the value (it holds below some threshold). `make_job`
    builds the run of a value. `lo` is assumed survivable and checked first.

    With `starts` > 1 a value is tried from that many start positions or gait phases
    (`make_job(value, k)` for k = 0 .. starts - 1, run side by side) and survives when at least
    `needed` of them do (default: all): outcomes that flip between neighbouring settings are
    then bracketed on a success fraction, not on one lucky run. A trial's summary is then the
    first failed start's (or the first start's when enough survived); `fractions` holds every
    value's per-start outcomes."""
    name: str
    make_job: Callable[..., Job]
    lo: float
    hi: float
    resolution: float
    survives: Callable[[dict], bool] = field(default=lambda s: not s["fell"])
    starts: int = 1
    needed: int | None = None
    trials: list = field(default_factory=list)   # (value, survived, summary)
    commands: dict = field(default_factory=dict)  # value -> the command that repeats its trial
    fractions: dict = field(default_factory=dict)  # value -> [(survived, summary) per start]

    def __post_init__(self):
        if self.starts < 1:
            raise ValueError(f"{self.name}: starts must be at least 1, not {self.starts}")
        if self.needed is not None and not 1 <= self.needed <= self.starts:
            raise ValueError(f"{self.name}: needed must lie in 1 .. starts = {self.starts}, "
                             f"not {self.needed}")

    def jobs(self, value: float) -> list[Job]:
        """The runs of one trial, named <search>_<value> (_<start> with several starts)."""
        if self.starts == 1:
            return [dataclasses.replace(self.make_job(value), name=f"{self.name}_{value:g}")]
        return [dataclasses.replace(self.make_job(value, k), name=f"{self.name}_{value:g}_{k}")
                for k in range(self.starts)]

    def judge(self, value: float, summaries: list[dict]) -> tuple[bool, dict]:
        """Whether the trial of `value` survived, and the summary that stands for it."""
        each = [bool(self.survives(s)) for s in summaries]
        self.fractions[value] = list(zip(each, summaries))
        ok = sum(each) >= (self.starts if self.needed is None else self.needed)
        failed = [s for e, s in zip(each, summaries) if not e]
        return ok, (summaries[0] if ok or not failed else failed[0])

    def result(self) -> float | None:
        ok = [v for v, s, _ in self.trials if s]
        return max(ok) if ok else None


def settings_key(s: RunSettings) -> str:
    """Runs with equal keys are the same run (runs are deterministic): every setting but the
    display ones."""
    d = s.describe()
    for k in ("progress", "gui"):
        d.pop(k, None)
    return json.dumps(d, sort_keys=True, default=str)


class RunFailed(RuntimeError):
    """A run of the campaign raised, or killed its workers: names the job and its command."""


class Campaign:
    """The runs of one campaign (`make validate`, a Monte Carlo campaign). Settings already run
    in this campaign are not run again (e.g. the flat walk at the lower end of several
    bisections, or the all-on / all-off rows of the ablation that are the outdoor section's
    runs), and with `cache_dir` neither are runs stored there by an earlier campaign with the
    same FMU, model file, plant description and plant code.

    fmu_path, out_dir: the FMU under test, where traces are written. workers: the size of the
    local cluster (default: one per core). scheduler: the address of an existing Dask
    scheduler instead (e.g. tcp://host:8786). cache_dir: the on-disk cache (None: none).
    engine: the physics engine of every run (pybullet_host.plant_interface.ENGINES), whatever
    the sections' settings say; None keeps theirs (PyBullet by default).
    Use as a context manager: entering starts or connects the cluster, leaving closes it."""

    def __init__(self, fmu_path, out_dir, workers: int | None = None, progress: bool = True,
                 scheduler: str | None = None, cache_dir=None, engine: str | None = None):
        if workers is not None and scheduler is not None:
            raise ValueError("workers sets the size of the local cluster; with a scheduler "
                             "address the cluster's own workers run the campaign")
        if workers is not None and workers < 1:
            raise ValueError(f"workers must be at least 1, not {workers}")
        from pybullet_host.plant_interface import ENGINES
        if engine is not None and engine not in ENGINES:
            raise ValueError(f"unknown engine {engine!r}; one of {', '.join(ENGINES)}")
        from .cluster import default_workers
        self.engine = engine
        self.fmu_path = Path(fmu_path)
        self.out_dir = Path(out_dir)
        self.out_dir.mkdir(parents=True, exist_ok=True)
        self.scheduler = scheduler
        self.workers = workers or (None if scheduler else default_workers())
        self.progress = progress
        self.cache_dir = None if cache_dir is None else Path(cache_dir)
        self.runs = 0          # runs executed by this campaign (submitted functions included)
        self.reused = 0        # runs answered by the on-disk cache
        self.batches: list[int] = []   # runs executed per batch: at most that many workers help
        # Worker seconds of the executed runs (master.run's wall time) and, of them, the
        # physics engine's own steps (the summaries' engine_seconds).
        self.run_seconds = 0.0
        self.engine_seconds = 0.0
        self.client = None
        self._cluster = None
        self._cache = None
        self._fmu = None
        self._identity = None
        self._memo: dict[str, Outcome] = {}

    # --- the cluster -------------------------------------------------------------------------

    def __enter__(self):
        from .cluster import connect
        from .run_cache import RunCache
        from .run_identity import code_identity, fmu_identity
        from .run_task import FmuRef, FmuShipment
        fmu = fmu_identity(self.fmu_path)
        self._identity = {"fmu": fmu, "code": code_identity()}
        self._fmu = FmuRef(str(self.fmu_path.resolve()), fmu["sha256"])
        self._cache = None if self.cache_dir is None else RunCache(self.cache_dir)
        self.client, self._cluster = connect(self.scheduler, self.workers)
        try:
            self.client.register_plugin(FmuShipment(self._fmu, self.fmu_path.read_bytes()))
        except BaseException:
            self.__exit__(None, None, None)
            raise
        return self

    def __exit__(self, *exc):
        if self.client is not None:
            self.client.close()
            self.client = None
        if self._cluster is not None:
            self._cluster.close()
            self._cluster = None

    def where(self) -> str:
        """Where the runs execute, for reports."""
        on = f" with the {self.engine} plant" if self.engine else ""
        if self.scheduler:
            return f"the Dask cluster at {self.scheduler}{on}"
        return f"a Dask LocalCluster of {self.workers} worker process(es){on}"

    @contextlib.contextmanager
    def on_engine(self, engine: str):
        """Inside the block every run is on `engine`, as if the campaign had been opened with
        it, and the traces go to out_dir/<engine>/, so one job name run on two engines keeps
        both traces. The memo and the cache tell the engines apart by the runs' settings."""
        from pybullet_host.plant_interface import ENGINES
        if engine not in ENGINES:
            raise ValueError(f"unknown engine {engine!r}; one of {', '.join(ENGINES)}")
        saved = self.engine, self.out_dir
        self.engine, self.out_dir = engine, saved[1] / engine
        self.out_dir.mkdir(parents=True, exist_ok=True)
        try:
            yield self
        finally:
            self.engine, self.out_dir = saved

    def _on_engine(self, value):
        """Run settings moved to the campaign's engine (other values unchanged)."""
        if self.engine is not None and isinstance(value, RunSettings) \
                and value.engine != self.engine:
            return dataclasses.replace(value, engine=self.engine)
        return value

    def _bar(self, total, desc):
        if not self.progress or total == 0:
            return None
        from tqdm import tqdm
        return tqdm(total=total, desc=desc, unit="run", leave=False)

    def _require_client(self):
        if self.client is None:
            raise RuntimeError("the campaign runs inside `with Campaign(...) as campaign:`")

    # --- runs ----------------------------------------------------------------------------------

    def submit(self, fn, *args):
        """Run fn(*args) on a worker of the campaign's cluster (for runs that need more of the
        run than an Outcome holds, such as the columns of the step response); counts as one
        run, is not cached. An argument naming the campaign's FMU reaches the worker as its
        copy of the FMU. Files fn writes stay on the worker's machine. Returns the future
        (`.result()`)."""
        from .run_task import call_with_fmu, mark_fmu_arguments
        self._require_client()
        self.runs += 1
        args = tuple(self._on_engine(a) for a in args)
        return self.client.submit(call_with_fmu, fn, self._fmu,
                                  mark_fmu_arguments(args, self.fmu_path), pure=False)

    def run_key(self, settings: RunSettings) -> str:
        """The on-disk key of a run (`run_identity.run_key`) under this campaign's FMU."""
        from .run_identity import run_key
        if self._identity is None:
            raise RuntimeError("the campaign runs inside `with Campaign(...) as campaign:`")
        return run_key(settings_key(settings), settings, self._identity["fmu"],
                       self._identity["code"])

    def run(self, jobs: list[Job], desc: str = "runs") -> dict[str, Outcome]:
        """{job name: outcome}; a job whose settings this campaign has run already (with a
        trace, if it asks for one), or whose run is in the cache, gets that run's outcome."""
        names = [j.name for j in jobs]
        if len(set(names)) != len(names):
            raise ValueError(f"duplicate job names in {names}")
        jobs = [dataclasses.replace(j, settings=self._on_engine(j.settings)) for j in jobs]
        self._require_client()
        out, todo, waiting = {}, [], {}
        for j in jobs:
            k = settings_key(j.settings)
            o = self._memo.get(k)
            if o is not None and (not j.keep_trace or o.trace_path is not None):
                out[j.name] = o
            elif k in waiting:
                waiting[k].append(j.name)
            elif (o := self._from_cache(j)) is not None:
                self._memo[k] = out[j.name] = o
                self.reused += 1
            else:
                waiting[k] = [j.name]
                todo.append(j)
        if todo:
            self.batches.append(len(todo))
            self._execute(todo, waiting, out, desc)
        return out

    def _execute(self, todo: list[Job], waiting: dict, out: dict, desc: str) -> None:
        """Submit the jobs, store each result as it arrives (first done, first stored)."""
        from distributed import as_completed
        from .run_task import execute_run
        futures = {}
        for j in todo:
            key = self.run_key(j.settings)
            # The Dask key names the job and its run: readable on a dashboard, and the same
            # run submitted twice while the first is pending is computed once.
            dask_key = f"run-{j.name}-{'trace' if j.keep_trace else 'summary'}-{key[:16]}"
            f = self.client.submit(execute_run, j.settings, j.name, j.keep_trace, self._fmu,
                                   key=dask_key, retries=0)
            futures[f] = (j, key)
        bar = self._bar(len(todo), desc)
        try:
            for f in as_completed(list(futures)):
                j, key = futures[f]
                try:
                    record = f.result()
                except Exception as e:
                    raise RunFailed(self._failure_text(j, e)) from e
                o = self._store(j, key, record)
                self.run_seconds += float(o.summary.get("wall_time") or 0.0)
                self.engine_seconds += float(o.summary.get("engine_seconds") or 0.0)
                k = settings_key(j.settings)
                self._memo[k] = o
                for name in waiting[k]:
                    out[name] = o
                self.runs += 1
                if bar is not None:
                    bar.update(1)
        finally:
            if bar is not None:
                bar.close()
            pending = [f for f in futures if not f.done()]
            if pending:          # an error or an interruption: stop what has not finished
                self.client.cancel(pending)

    def _failure_text(self, job: Job, e: Exception) -> str:
        from distributed import KilledWorker
        command = command_line(job.settings, job.name, str(self.out_dir))
        if isinstance(e, KilledWorker):
            return (f"run {job.name} killed every worker that tried it (a crash in the plant "
                    f"or the FMU?): {e}\nrepeat it with: {command}")
        return f"run {job.name} failed: {type(e).__name__}: {e}\nrepeat it with: {command}"

    def _store(self, job: Job, key: str, record) -> Outcome:
        """Check who ran it, write its files into out_dir and the cache, make the outcome."""
        from .run_identity import differences
        mine = self._identity["code"]
        if record.code != mine:
            raise RunFailed(f"worker {record.worker} runs other code than this campaign "
                            f"({', '.join(differences(mine, record.code))} differ): install "
                            f"the same commit there (`make venv`) and restart it")
        summary, files = _relocated(record.summary, record.files, job.name, job.name,
                                    self.out_dir)
        trace_path = self._write_files(files) if job.keep_trace else None
        if self._cache is not None:
            self._cache.put(key, {"name": job.name, "summary": summary,
                                  "settings": json.loads(settings_key(job.settings)),
                                  "identity": dict(self._identity, fmu_path=record.fmu_path),
                                  "worker": record.worker}, files)
        return Outcome(job.name, summary, trace_path,
                       command_line(job.settings, job.name, str(self.out_dir)), record.worker)

    def _write_files(self, files: dict[str, bytes]) -> Path | None:
        trace = None
        for name, data in files.items():
            (self.out_dir / name).write_bytes(data)
            if name.endswith(".csv"):
                trace = self.out_dir / name
        return trace

    def _from_cache(self, job: Job) -> Outcome | None:
        """The cached run of the job, its files copied into out_dir under the job's name; None
        without a cache, for a run not in it, or when the job wants a trace the entry lacks."""
        if self._cache is None:
            return None
        key = self.run_key(job.settings)
        entry = self._cache.get(key)
        if entry is None or (job.keep_trace and not any(n.endswith(".csv") for n in entry.files)):
            return None
        trace_path = None
        summary = entry.summary
        if job.keep_trace:
            data = {name: path.read_bytes() for name, path in entry.files.items()}
            summary, data = _relocated(summary, data, entry.name, job.name, self.out_dir)
            trace_path = self._write_files(data)
        return Outcome(job.name, summary, trace_path,
                       command_line(job.settings, job.name, str(self.out_dir)),
                       entry.record.get("worker", ""), from_cache=True)

    def bisect(self, searches: list[Bisection], desc: str = "bisections") -> list[Bisection]:
        """Run all searches side by side (check lo; if it survives check hi; then halve
        [lo, hi] until hi - lo <= resolution): each round runs the next trial of every
        unfinished search, all its start positions, in one batch, so the workers stay busy.
        Trials are named as `Bisection.jobs` names them; the command of each trial's first
        run goes to Bisection.commands."""
        state = {b.name: [b.lo, b.hi, "check_lo"] for b in searches}
        while True:
            pending = []
            for b in searches:
                lo, hi, phase = state[b.name]
                if phase == "done":
                    continue
                value = lo if phase == "check_lo" else hi if phase == "check_hi" else 0.5 * (lo + hi)
                pending.append((b, value, b.jobs(value)))
            if not pending:
                break
            outs = self.run([j for _, _, jobs in pending for j in jobs], desc)
            for b, value, jobs in pending:
                ok, summary = b.judge(value, [outs[j.name].summary for j in jobs])
                b.trials.append((value, ok, summary))
                # the command of the run as executed: on the campaign's engine
                b.commands[value] = command_line(self._on_engine(jobs[0].settings),
                                                 jobs[0].name, str(self.out_dir))
                lo, hi, phase = state[b.name]
                if phase == "check_lo":
                    state[b.name] = [lo, hi, "check_hi" if ok else "done"]
                elif phase == "check_hi":
                    state[b.name] = [lo, hi, "done" if ok else "bisect"]
                else:
                    lo, hi = (value, hi) if ok else (lo, value)
                    state[b.name] = [lo, hi, "done" if hi - lo <= b.resolution + 1e-12 else "bisect"]
        return searches


def stabilizer_settings(on: bool, **kw) -> RunSettings:
    return RunSettings(stabilizer=on, progress=False, **kw)


def _renamed(file_name: str, old: str, new: str) -> str:
    """A file the run named `old` wrote (<old>.csv, <old>.csv.json, <old>_t1.00.png), as the
    run named `new` would have named it."""
    return new + file_name[len(old):] if file_name.startswith(old) else file_name


def _relocated(summary: dict, files: dict[str, bytes], old: str, new: str, out_dir: Path):
    """The summary and files of the run named `old`, written elsewhere (a worker's temporary
    folder, the cache), as if the run named `new` had written them into out_dir: files renamed,
    the snapshot paths of the summary and of the trace's JSON sidecar pointing into out_dir."""
    files = {_renamed(n, old, new): data for n, data in files.items()}
    shots = summary.get("snapshots") or []
    if not shots:
        return summary, files
    from pybullet_host.trace import jsonable
    moved = [str(out_dir / _renamed(Path(p).name, old, new)) for p in shots]
    summary = dict(summary, snapshots=moved)
    sidecar = f"{new}.csv.json"
    if sidecar in files:     # as pybullet_host.trace.write_metadata writes it
        meta = json.loads(files[sidecar])
        meta["summary"]["snapshots"] = moved
        files[sidecar] = (json.dumps(meta, indent=2, sort_keys=True, default=jsonable)
                          + "\n").encode()
    return summary, files


__all__ = ["BLOCKS", "Bisection", "Campaign", "Job", "Outcome", "RunFailed", "command_line",
           "settings_key", "stabilizer_settings"]
