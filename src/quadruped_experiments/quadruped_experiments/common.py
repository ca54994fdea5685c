"""What every experiment shares: its trials as a quadruped sweep (cached), the "largest value below the
first failure" rule, tables and plots."""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from quadruped_description.model import LEGS
from quadruped_analysis.figures import save


def _trials(out: Path, name: str, axes, duration: float, workers: int, pattern: str = "ref",
            coordination: bool = False, zipped: bool = False) -> list[dict]:
    """The experiments' one code path: a `quadruped sweep` of the axes, cached in OUT/.cache/NAME.cache
    (an experiment stopped half-way resumes; re-running one costs nothing)."""
    from quadruped_runners.sweep import run_sweep
    return run_sweep(axes, out / ".cache" / name, pattern=pattern, duration=duration, coordination=coordination,
                     zipped=zipped, workers=workers, plot=False)


def largest_below_first_failure(pairs) -> float:
    """The thesis's "maximum supported": the largest value every value up to which succeeded (0 if the
    smallest failed). Survival is not always monotonic in the perturbation, so the whole grid is run
    rather than bisected, and push_survival / terrain_survival give the fuller picture."""
    last = 0.0
    for v, good in sorted(pairs):
        if not good:
            break
        last = v
    return last


def _fmt(x, spec=".3f"):
    return "-" if x is None else format(x, spec)


def _write(out: Path, name: str, header, rows, md: str):
    out.mkdir(parents=True, exist_ok=True)
    with open(out / f"{name}.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    (out / f"{name}.md").write_text(md)
    print(md)


def _slug(name: str) -> str:
    return name.replace(" + ", "_").replace(" ", "_")


def _bar_plot(path, rows, cats, ylabel, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 4))
    w = 0.8 / len(rows)
    for i, r in enumerate(rows):
        ax.bar(np.arange(len(cats)) + i * w - 0.4 + w / 2, r[1:], w, label=r[0])
    ax.set_xticks(range(len(cats)), cats)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    save(fig, path, dpi=120)


def _push_panels(path, plot_leg, ylabel, title):
    """One panel per timing leg (plot_leg(ax, leg) draws its curves), force on x."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axs = plt.subplots(1, 4, figsize=(14, 3.4), sharey=True)
    for ax, leg in zip(axs, LEGS):
        plot_leg(ax, leg)
        ax.set_title(f"push at {leg} swing onset", fontsize=9)
        ax.set_xlabel("force toward the left (N), 0.1 s")
        ax.grid(alpha=0.3)
    axs[0].set_ylabel(ylabel)
    axs[0].legend(fontsize=6)
    fig.suptitle(title, fontsize=10)
    save(fig, path, dpi=110)


def _mean_of(r, keys):
    xs = [r[k] for k in keys if r.get(k) is not None]
    return sum(xs) / len(xs) if xs else None
