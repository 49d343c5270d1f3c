"""The command-line options of a campaign, shared by `python -m validation` (the report) and
`python -m validation montecarlo`: which FMU, where the runs execute (a local cluster of
--workers processes, or the Dask scheduler at --scheduler), and the run cache."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from pybullet_host.plant_interface import ENGINES

from .campaign import Campaign

DEFAULT_CACHE = Path("build/campaign_cache")


def add_campaign_arguments(parser: argparse.ArgumentParser, default_out: Path) -> None:
    g = parser.add_argument_group("campaign")
    g.add_argument("--fmu", type=Path, default=Path("build/HRP4CStabilizer.fmu"))
    g.add_argument("--out", type=Path, default=default_out, help=f"default {default_out}")
    where = g.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=None,
                       help="worker processes of the local Dask cluster (default: one per core)")
    where.add_argument("--scheduler", metavar="ADDRESS", default=None,
                       help="run on the existing Dask cluster of this scheduler (e.g. "
                            "tcp://scheduler-host:8786, as `dask scheduler` prints it) instead "
                            "of a local cluster; its workers must run this commit (make venv)")
    g.add_argument("--engine", choices=ENGINES, default=None,
                   help="physics engine of every run (default: pybullet, the reference)")
    cache = g.add_mutually_exclusive_group()
    cache.add_argument("--cache", type=Path, default=DEFAULT_CACHE, metavar="DIR",
                       help=f"the run cache: finished runs, keyed by their full settings and the "
                            f"FMU's, model file's and plant's identity, reused by later "
                            f"campaigns (default {DEFAULT_CACHE})")
    cache.add_argument("--no-cache", action="store_true",
                       help="neither read nor write the run cache: run everything")


def check_campaign_arguments(parser: argparse.ArgumentParser, args) -> None:
    """parser.error (exit 2, with the usage) for arguments no campaign can run with."""
    if not args.fmu.exists():
        parser.error(f"{args.fmu} does not exist: build it with `make fmu`")
    if args.workers is not None and args.workers < 1:
        parser.error(f"--workers must be at least 1, not {args.workers}")


def open_campaign(args, runs_dir: Path) -> Campaign:
    return Campaign(args.fmu, runs_dir, workers=args.workers, progress=sys.stderr.isatty(),
                    scheduler=args.scheduler, cache_dir=None if args.no_cache else args.cache,
                    engine=args.engine)


def campaign_text(campaign: Campaign, wall_s: float) -> str:
    """One sentence on how many runs a campaign executed, reused, where and how long."""
    cache = (f", {campaign.reused} reused from the run cache `{campaign.cache_dir}`"
             if campaign.cache_dir is not None else " (no run cache)")
    widest = (f"; its widest batch had {max(campaign.batches)} runs (more workers than that "
              f"would not have shortened it)" if campaign.batches else "")
    floor = ""
    if campaign.runs and campaign.engine_seconds > 0:
        # The engine's steps cannot be shared out finer than over the workers: a floor of
        # this campaign that no change to the host, the FMU or the scheduling lowers.
        n = ""
        if campaign.workers:
            per_worker = campaign.engine_seconds / campaign.workers / 60
            n = f" / {campaign.workers} workers = {per_worker:.1f} min"
        floor = (f". The executed runs took {campaign.run_seconds / 60:.1f} min of worker time, "
                 f"{campaign.engine_seconds / 60:.1f} min{n} of it in the physics engine's own "
                 f"step (the part no faster host removes)")
    return (f"{campaign.runs} closed-loop runs executed{cache}, in {wall_s / 60:.1f} min on "
            f"{campaign.where()}{widest}{floor}")
