"""`quadruped sweep`: a grid of trials over any parameters, on a local process pool or on Dask.

Axes (``--set``, repeatable):

* ``KEY=V1,V2,...`` or ``KEY=START:STOP:STEP`` (STOP included when the steps land on it);
* ``KEY`` is any key of the trial grammar (quadruped_runners.spec, as ``quadruped trial --set``): a
  leg-controller parameter for every leg (``c``) or one (``FL.dy_aep``), ``controller``, ``coordination``,
  a simulator parameter the in-process runner honours (``sim.friction``, ``sim.torque_limit``, ...), a model
  constant (``model.hip_x``), a push setting (``push.leg``, ``push.force``) or a terrain setting
  (``terrain.type``, ``terrain.height``, ...);
* axes are crossed (every combination) or, with ``--zip``, taken side by side.

Every trial runs in the in-process runner (the lock-step graph's trajectory, bit for bit) and gives
one row of gait metrics. Rows are cached by the trial's full configuration (a JSON file per trial,
named by its SHA-256), so a sweep that was stopped resumes where it stopped, and running it again
costs nothing. Each row also records the version of the code that ran it (``code_version``: a hash of
the source that makes a trial's outcome); a row from other code is run again, not reused. The backends: a local process pool (default), or Dask distributed (``--dask
[ADDRESS]``: a running scheduler, or with no address a LocalCluster on 127.0.0.1), one trial per
task, rows streamed back as they finish; both give the same rows.
"""
from __future__ import annotations

import csv
import functools
import hashlib
import importlib.util
import itertools
import json
import math
import multiprocessing
import os
from concurrent.futures import as_completed
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import yaml

from quadruped_description.model import LEGS

METRICS = ("fell", "walk", "T_tot_s", "gamma", "beta_hind", "beta_fore", "roll_amplitude_rad", "regularity_index",
           "speed_mps") + tuple(f"beta_{leg}" for leg in LEGS) + ("pushed_at", "gait", "cost_of_transport",
                                                                "fall_direction") + tuple(
    f"phase_{leg}" for leg in LEGS[1:])


def inclusive_range(start: float, stop: float, step: float) -> list[float]:
    """start, start + step, ... up to stop inclusive (a float's rounding never drops the last value)."""
    n = int(math.floor((stop - start) / step + 1e-9)) + 1
    return [round(start + k * step, 12) for k in range(n)]


def parse_axis(item: str):
    """``KEY=V1,V2`` or ``KEY=START:STOP:STEP`` -> (KEY, [values])."""
    if "=" not in item:
        raise ValueError(f"--set {item!r}: expected KEY=V1,V2,... or KEY=START:STOP:STEP")
    key, raw = item.split("=", 1)
    if raw.count(":") == 2 and "," not in raw:
        try:
            start, stop, step = (float(x) for x in raw.split(":"))
        except ValueError:
            raise ValueError(f"--set {item!r}: START:STOP:STEP must be numbers") from None
        if step <= 0 or stop < start:
            raise ValueError(f"--set {item!r}: STEP must be > 0 and STOP >= START")
        return key, inclusive_range(start, stop, step)
    values = [yaml.safe_load(v) for v in raw.split(",")]
    if not values or any(v is None for v in values):
        raise ValueError(f"--set {item!r}: empty value")
    return key, values


def grid(axes, zipped: bool = False) -> list[dict]:
    """Every combination of the axes' values (or, zipped, the i-th value of each)."""
    keys = [k for k, _ in axes]
    lists = [v for _, v in axes]
    if zipped:
        if len({len(v) for v in lists}) > 1:
            raise ValueError("--zip: every axis needs as many values: " + ", ".join(
                f"{k} {len(v)}" for k, v in axes))
        combos = zip(*lists)
    else:
        combos = itertools.product(*lists)
    return [dict(zip(keys, c)) for c in combos]


def trial_spec(point: dict, pattern: str = "ref", duration: float = 10.0, coordination: bool = False,
               controllers=()):
    """The validated specification of one trial of the grid (quadruped_runners.spec: the same --set grammar as
    `quadruped trial`; an axis ``controller`` adds to ``controllers``)."""
    from quadruped_runners.spec import build

    spec = build(pattern, point, controllers, duration=float(duration), coordination=coordination)
    spec.refuse_for("inprocess")
    return spec


def cache_record(spec) -> dict:
    """What a trial's row is made of (its cache key): the specification without where its values came from."""
    return {k: v for k, v in spec.record().items() if k not in ("files", "set", "layout")}


def key_of(config: dict) -> str:
    return hashlib.sha256(json.dumps(config, sort_keys=True, default=str).encode()).hexdigest()


# What a trial's outcome is made of besides its configuration: the packages and modules that run it and
# compute its row (not the CLI, the figures or the experiments' tables), and every registered controller's.
TRIAL_CODE = ("quadruped_description", "quadruped_runtime", "quadruped_sim", "quadruped_analysis", "coordination",
              "perturbation", "quadruped_runners.spec", "quadruped_runners.inprocess", "quadruped_runners.trial",
              "quadruped_runners.sweep")


def trial_code() -> tuple:
    """TRIAL_CODE and the top-level package of every registered controller's core, table and node."""
    from quadruped_runtime.controllers import registry
    packages = {path.split(":")[0].split(".")[0] for c in registry().values() for path in (c.core, c.params, c.node)}
    return TRIAL_CODE + tuple(sorted(packages - set(TRIAL_CODE)))


@functools.cache
def code_version() -> str:
    """SHA-256 (16 hex digits) over the source files of trial_code(): a cached row made by other code is stale."""
    h = hashlib.sha256()
    for name in trial_code():
        spec = importlib.util.find_spec(name)
        if spec is None or spec.origin is None:
            raise RuntimeError(f"code_version: cannot find {name}")
        roots = spec.submodule_search_locations
        files = sorted(f for d in roots for f in Path(d).rglob("*.py")) if roots else [Path(spec.origin)]
        for f in files:
            h.update(f"{name}/{f.name}\0".encode())
            h.update(f.read_bytes())
    return h.hexdigest()[:16]


def run_one(spec) -> dict:
    """One trial (picklable, for a process pool or a Dask worker): its gait metrics."""
    from .trial import trial_row

    r = trial_row(spec)
    beta = r.get("beta") or {}
    out = {k: r.get(k) for k in ("fell", "walk", "T_tot_s", "gamma", "roll_amplitude_rad", "regularity_index",
                                  "speed_mps", "pushed_at", "gait", "cost_of_transport", "fall_direction")}
    out.update({f"beta_{leg}": beta.get(leg) for leg in LEGS})
    out.update({f"phase_{leg}": (r.get("relative_phases") or {}).get(leg) for leg in LEGS[1:]})
    out["beta_hind"] = _mean([beta.get(leg) for leg in LEGS if leg[0] == "H"])
    out["beta_fore"] = _mean([beta.get(leg) for leg in LEGS if leg[0] == "F"])
    return {k: _plain(v) for k, v in out.items()}


def _plain(v):
    """A JSON-safe Python value (numpy scalars as Python's, NaN as None): the cache holds what the run gave."""
    if hasattr(v, "item"):
        v = v.item()
    return None if isinstance(v, float) and not math.isfinite(v) else v


def _mean(xs):
    xs = [x for x in xs if x is not None and math.isfinite(x)]
    return sum(xs) / len(xs) if xs else None


class Cache:
    """One JSON file per trial in ``folder``, named by its configuration's SHA-256, holding the row and the
    ``code_version`` that made it. A row from other code, with older columns or torn by a kill is a miss."""

    def __init__(self, folder: Path, code: str | None = None):
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.code = code or code_version()
        self.stale = 0           # misses because the row was made by other code

    def get(self, key: str):
        f = self.folder / f"{key}.json"
        try:
            entry = json.loads(f.read_text()) if f.exists() else None
            metrics = entry["metrics"] if entry else None
        except (ValueError, KeyError, TypeError):
            return None          # a file torn by a kill: run that trial again
        if metrics is None or not set(METRICS) <= set(metrics):
            return None          # older columns: again
        if entry.get("code") != self.code:
            self.stale += 1
            return None
        return metrics

    def put(self, key: str, config: dict, metrics: dict):
        tmp = self.folder / f"{key}.json.tmp"
        tmp.write_text(json.dumps({"config": config, "code": self.code, "metrics": metrics}, default=str))
        tmp.replace(self.folder / f"{key}.json")


def process_pool(workers: int):
    """A local process pool whose workers start from a fresh interpreter (forkserver), not a fork of this
    process: a fork of a process that has run rclpy / Fast DDS threads can crash in the child (seen: a
    segfault in the garbage collector of a forked pytest worker)."""
    return ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("forkserver"))


def _result(future, keep_errors: bool):
    """A finished trial's row, or (keep_errors) the exception it raised, for the caller to record."""
    try:
        return future.result()
    except Exception as e:            # noqa: BLE001 - a crashed trial is the caller's to record, never lost
        if not keep_errors:
            raise
        return e


def _local(configs, workers, keep_errors=False):
    with process_pool(workers) as ex:
        futures = {ex.submit(run_one, c): i for i, c in enumerate(configs)}
        for f in as_completed(futures):
            yield futures[f], _result(f, keep_errors)


loopback_addresses: list[str] = []     # where the last local clusters listened (the tests look)


def _dask(configs, address, workers, keep_errors=False):
    from dask.distributed import Client, LocalCluster, as_completed
    cluster = None
    if address:
        client = Client(address)
    else:      # on this machine only: scheduler and workers bound to loopback, no dashboard
        cluster = LocalCluster(host="127.0.0.1", n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
        addresses = [cluster.scheduler_address] + list(client.scheduler_info()["workers"])
        if not all(a.startswith("tcp://127.0.0.1:") for a in addresses):
            client.close()
            cluster.close()
            raise RuntimeError(f"the local Dask cluster is not on loopback only: {addresses}")
        loopback_addresses.extend(addresses)
    try:
        futures = {client.submit(run_one, c, pure=False): i for i, c in enumerate(configs)}
        for f in as_completed(futures):
            yield futures[f], _result(f, keep_errors)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def run_specs(specs, cache: Cache, workers=None, dask=None, progress=True, label="sweep", keep_errors=False,
              desc="sweep") -> list:
    """Every spec's row, from the cache or run (Dask or the local pool) and cached as each finishes (a kill
    loses only what runs); with keep_errors, a trial that raised gives its exception (never cached)."""

    from tqdm import tqdm

    configs = [cache_record(s) for s in specs]
    keys = [key_of(c) for c in configs]
    rows = [cache.get(k) for k in keys]
    todo = [i for i, r in enumerate(rows) if r is None]
    workers = workers or os.cpu_count() or 1
    if cache.stale and progress:
        tqdm.write(f"{label}: {cache.stale} cached rows were made by other code (code_version "
                   f"{cache.code} now): running them again")
    if todo:
        backend = _dask([specs[i] for i in todo], dask, workers, keep_errors) if dask is not None else \
            _local([specs[i] for i in todo], workers, keep_errors)
        with tqdm(total=len(specs), initial=len(specs) - len(todo), desc=desc, unit="trial",
                  disable=not progress) as bar:
            for j, metrics_row in backend:
                i = todo[j]
                if not isinstance(metrics_row, Exception):
                    cache.put(keys[i], configs[i], metrics_row)
                rows[i] = metrics_row
                bar.update(1)
    return rows


def run_sweep(axes, out: Path, pattern="ref", duration=10.0, coordination=False, zipped=False, workers=None,
              dask=None, cache_dir=None, metrics=("gamma", "beta_hind", "roll_amplitude_rad"), progress=True,
              plot=True, controllers=()) -> list[dict]:
    """Run (or take from the cache) every trial of the grid; write OUT.csv (and OUT.png); the rows."""
    out = Path(out)
    points = grid(axes, zipped)
    specs = [trial_spec(p, pattern, duration, coordination, controllers) for p in points]
    rows = run_specs(specs, Cache(cache_dir or out.parent / f"{out.name}.cache"), workers, dask, progress,
                     label=out.name)
    table = [{**p, **r} for p, r in zip(points, rows)]
    out.parent.mkdir(parents=True, exist_ok=True)
    with open(out.with_suffix(".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(points[0]) + list(METRICS))
        w.writeheader()
        w.writerows(table)
    if plot:
        _plot(table, [k for k, _ in axes], metrics, out.with_suffix(".png"))
    return table


def _plot(table, keys, metrics, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x = keys[0]
    others = keys[1:]
    fig, axs = plt.subplots(len(metrics), 1, figsize=(7, 2.4 * len(metrics)), sharex=True, squeeze=False)
    groups = {}
    for row in table:
        groups.setdefault(tuple(row[k] for k in others), []).append(row)
    for ax, m in zip(axs[:, 0], metrics):
        for label, rows in groups.items():
            pts = [(r[x], r[m]) for r in rows if isinstance(r[x], (int, float)) and r[m] is not None]
            if pts:
                xs, ys = zip(*sorted(pts))
                ax.plot(xs, ys, "o-", ms=4, label=", ".join(f"{k}={v}" for k, v in zip(others, label)) or None)
        ax.set_ylabel(m)
        ax.grid(alpha=0.3)
        if others:
            ax.legend(fontsize=7)
    axs[-1, 0].set_xlabel(x)
    from quadruped_analysis.figures import save
    save(fig, path, dpi=110)
