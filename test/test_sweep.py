"""quadruped sweep: axes, grids, the cache (resume, re-run for free), and Dask against the local pool."""
import csv
from pathlib import Path

import pytest

from quadruped_runners import sweep


def test_axes_from_lists_and_ranges():
    assert sweep.parse_axis("c=0.5:1.5:0.25") == ("c", [0.5, 0.75, 1.0, 1.25, 1.5])
    assert sweep.parse_axis("FL.dy_aep=0.01,0.02") == ("FL.dy_aep", [0.01, 0.02])
    assert sweep.parse_axis("push.leg=HL,FR") == ("push.leg", ["HL", "FR"])
    with pytest.raises(ValueError, match="START:STOP:STEP"):
        sweep.parse_axis("c=a:b:c")
    with pytest.raises(ValueError, match="expected KEY"):
        sweep.parse_axis("c")


def test_grids_cross_or_zip():
    axes = [("c", [1, 2]), ("sim.friction", [0.8, 1.0])]
    assert len(sweep.grid(axes)) == 4
    assert sweep.grid(axes, zipped=True) == [{"c": 1, "sim.friction": 0.8}, {"c": 2, "sim.friction": 1.0}]
    with pytest.raises(ValueError, match="as many values"):
        sweep.grid([("c", [1, 2]), ("beta", [0.7])], zipped=True)


def test_the_cache_key_is_the_whole_configuration():
    def record(point, **kw):
        return sweep.cache_record(sweep.trial_spec(point, **kw))
    a = record({"c": 1.0}, duration=2.0)
    assert a["legs"]["FL"]["c"] == 1.0 and a["legs"]["FL"]["dy_aep"] == 0.01
    assert sweep.key_of(a) == sweep.key_of(record({"c": 1.0}, duration=2.0))
    assert sweep.key_of(a) != sweep.key_of(record({"c": 1.0}, duration=3.0))
    assert sweep.key_of(a) != sweep.key_of(record({"c": 1.0, "sim.friction": 0.9}, duration=2.0))
    assert sweep.key_of(a) != sweep.key_of(record({"c": 1.0, "model.hip_x": 0.1}, duration=2.0))
    with pytest.raises(ValueError, match="sim.gui"):        # the in-process runner cannot honour it: refused
        sweep.trial_spec({"sim.gui": True})


def test_a_stopped_sweep_resumes_and_a_repeated_one_runs_nothing(tmp_path):
    axes = [sweep.parse_axis("c=0.8,1.0,1.2")]
    out = tmp_path / "s"
    # "killed" after the first trial: only its row reached the cache
    spec = sweep.trial_spec({"c": 0.8}, duration=5.0)
    first = sweep.cache_record(spec)
    cache = sweep.Cache(tmp_path / "s.cache")
    cache.put(sweep.key_of(first), first, sweep.run_one(spec))
    stamp = (tmp_path / "s.cache" / f"{sweep.key_of(first)}.json").stat().st_mtime_ns
    rows = sweep.run_sweep(axes, out, duration=5.0, workers=1, progress=False)
    assert (tmp_path / "s.cache" / f"{sweep.key_of(first)}.json").stat().st_mtime_ns == stamp   # not re-run
    assert len(list((tmp_path / "s.cache").glob("*.json"))) == 3 and len(rows) == 3
    before = {f.name: f.stat().st_mtime_ns for f in (tmp_path / "s.cache").glob("*.json")}
    again = sweep.run_sweep(axes, out, duration=5.0, workers=1, progress=False)
    assert again == rows and {f.name: f.stat().st_mtime_ns for f in (tmp_path / "s.cache").glob("*.json")} == before
    with open(out.with_suffix(".csv")) as f:
        table = list(csv.DictReader(f))
    assert [float(r["c"]) for r in table] == [0.8, 1.0, 1.2] and all(r["gamma"] for r in table)
    assert out.with_suffix(".png").stat().st_size > 1000


def test_a_row_made_by_other_code_is_run_again(tmp_path):
    config = sweep.cache_record(sweep.trial_spec({"c": 1.0}, duration=1.0))
    key = sweep.key_of(config)
    old = sweep.Cache(tmp_path, code="0" * 16)
    old.put(key, config, {**{m: None for m in sweep.METRICS}, "gamma": 99.0})
    assert old.get(key)["gamma"] == 99.0                      # the code that made it reads it back
    now = sweep.Cache(tmp_path)
    assert now.code == sweep.code_version() != "0" * 16
    assert now.get(key) is None and now.stale == 1
    rows = sweep.run_sweep([("c", [1.0])], tmp_path / "s", duration=1.0, workers=1, cache_dir=tmp_path,
                           progress=False, plot=False)
    assert rows[0]["gamma"] != 99.0 and sweep.Cache(tmp_path).get(key) == {k: rows[0][k] for k in sweep.METRICS}


def test_the_code_version_covers_every_module_a_trial_runs():
    """A fresh interpreter runs one trial (a push, a Tegotae leg): every module of ours it loaded is hashed."""
    import subprocess
    import sys
    version = sweep.code_version()
    assert len(version) == 16 and version == sweep.code_version()
    src = str(Path(__file__).resolve().parent.parent / "src")
    probe = (
        "import sys, os\n"
        "from quadruped_runners import sweep\n"
        "sweep.run_one(sweep.trial_spec({'c': 1.0, 'push.force': 5.0, 'terrain.type': 'fore_step', 'terrain.height': 0.01},"
        " duration=0.2, coordination=True, controllers=['HL=tegotae']))\n"
        "for name, m in list(sys.modules.items()):\n"
        "    f = getattr(m, '__file__', None)\n"
        f"    if f and os.path.realpath(f).startswith({src!r}): print(name)\n")
    loaded = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout.split()
    assert "quadruped_sim.world" in loaded and "tegotae_controller.controller" in loaded
    covered = lambda m: any(m == c or m.startswith(c + ".") for c in sweep.trial_code())  # noqa: E731
    assert [m for m in loaded if not covered(m) and m != "quadruped_runners"] == []


@pytest.mark.graph
def test_dask_gives_the_local_pools_rows(tmp_path):
    axes = [sweep.parse_axis("c=0.9,1.1"), sweep.parse_axis("sim.friction=0.8,1.0")]
    local = sweep.run_sweep(axes, tmp_path / "local", duration=1.5, workers=2, progress=False, plot=False)
    on_dask = sweep.run_sweep(axes, tmp_path / "dask", duration=1.5, workers=2, progress=False, plot=False,
                              dask="")
    assert on_dask == local and len(local) == 4
    assert sweep.loopback_addresses and all(a.startswith("tcp://127.0.0.1:") for a in sweep.loopback_addresses)


@pytest.mark.graph
def test_a_cluster_of_separate_processes_runs_a_sweep_a_study_and_the_league(tmp_path, monkeypatch):
    """A user's own cluster: `dask scheduler` and two `dask worker` processes on 127.0.0.1, as the README's two
    commands start them; `quadruped sweep --dask ADDRESS` gives the local pool's rows through it, `quadruped optimize
    --dask ADDRESS` the local pool's study, and `quadruped league --quick --dask ADDRESS` its table (shortened
    trials: the driver builds them)."""
    from quadruped_studies import optimize
    import json
    import os
    import signal
    import subprocess
    import time

    from distributed import Client

    info = tmp_path / "scheduler.json"
    procs = [subprocess.Popen(["dask", "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                               "--scheduler-file", str(info)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)]
    try:
        end = time.monotonic() + 120
        while not info.exists():
            assert time.monotonic() < end and procs[0].poll() is None, "the scheduler did not start"
            time.sleep(0.2)
        address = json.loads(info.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        for _ in range(2):
            procs.append(subprocess.Popen(["dask", "worker", address, "--host", "127.0.0.1", "--nthreads", "1",
                                           "--no-dashboard", "--no-nanny"], stdout=subprocess.DEVNULL,
                                          stderr=subprocess.DEVNULL, start_new_session=True))
        with Client(address, timeout=120) as client:
            client.wait_for_workers(2, timeout=240)
            assert all(w.startswith("tcp://127.0.0.1:") for w in client.scheduler_info()["workers"])
        axes = [sweep.parse_axis("c=0.9,1.1")]
        local = sweep.run_sweep(axes, tmp_path / "local", duration=1.0, workers=2, progress=False, plot=False)
        remote = sweep.run_sweep(axes, tmp_path / "remote", duration=1.0, progress=False, plot=False, dask=address)
        assert remote == local and len(local) == 2
        monkeypatch.setattr(optimize, "QUICK", {"flat_s": 3.0, "push_legs": ("HL",)})
        monkeypatch.setattr(optimize, "PUSH_S", 3.0)
        here = optimize.run_study(optimize.Study(tmp_path / "s_local", trials=2, popsize=4, quick=True, workers=2),
                                  progress=False)
        there = optimize.run_study(optimize.Study(tmp_path / "s_remote", trials=2, popsize=4, quick=True, dask=address),
                                   progress=False)
        assert there["complete"] == 2 and (there["best"], there["value"]) == (here["best"], here["value"])
        # and the quick league (shortened trials: the entrant's rows come from the same run_sweep)
        from quadruped_studies import league
        for name, value in (("FLAT_S", 5.0), ("PUSH_S", 2.0), ("FREEZE_S", 2.0), ("FORCES", {True: [2.0]}),
                            ("TERRAIN_N", {True: 1})):
            monkeypatch.setattr(league, name, value)
        mine = league.league(tmp_path / "l_local", quick=True, workers=2, names=("thesis",))
        theirs = league.league(tmp_path / "l_remote", quick=True, workers=2, names=("thesis",), dask=address)
        assert theirs == mine and [r["entrant"] for r in mine] == ["thesis"] and mine[0]["speed_mps"] > 0
    finally:
        for p in reversed(procs):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
                try:
                    p.wait(20)
                except subprocess.TimeoutExpired:
                    os.killpg(p.pid, signal.SIGKILL)
                    p.wait(5)
