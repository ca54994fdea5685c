"""`quadruped experiment NAME`: the thesis's Chapter 4-5 experiments, ours beside the thesis's, and studies
beyond it.

Every experiment is a `quadruped sweep` (common._trials; cached in OUT/.cache) of in-process trials (the
same cores as the nodes, no DDS; bit-identical to the lock-step graph, test_graph.py), in parallel on the
available cores. Each writes NAME.csv, NAME.png and NAME.md into --out.
"""
from __future__ import annotations

import os
from pathlib import Path

from quadruped_experiments.adjustments import fig4_10_adjusted, fig4_15_adjusted
from quadruped_experiments.chapter4 import fig4_7, fig4_8, fig4_10, fig4_15, patterns
from quadruped_studies.joint_models import joint_models
from quadruped_experiments.chapter5 import eq5_4, fig5_4, fig5_11, push_survival, sec5_2_3, table5_2, terrain_survival
from quadruped_studies.model_choices import ablation, freeze
from quadruped_studies.stiffness import leg_stiffness
from quadruped_experiments.traces import fig4_13, fig5_10, transient, unloading, unloading_candidates
from quadruped_studies.optimize import optimize_front
from quadruped_studies.tegotae import tegotae_gaits, tegotae_push

EXPERIMENTS = {"patterns": patterns, "fig4_7": fig4_7, "fig4_8": fig4_8, "fig4_10": fig4_10, "fig4_10_adjusted": fig4_10_adjusted,
               "fig4_15": fig4_15, "fig4_15_adjusted": fig4_15_adjusted, "fig5_4": fig5_4, "push_survival": push_survival,
               "fig5_11": fig5_11, "sec5_2_3": sec5_2_3,
               "table5_2": table5_2, "terrain_survival": terrain_survival, "ablation": ablation, "freeze": freeze,
               "tegotae_gaits": tegotae_gaits, "tegotae_push": tegotae_push, "leg_stiffness": leg_stiffness,
               "unloading": unloading, "transient": transient, "fig4_13": fig4_13,
               "fig5_10": fig5_10, "eq5_4": eq5_4, "unloading_candidates": unloading_candidates, "joint_models": joint_models,
               "optimize_front": optimize_front}


def run_experiment(name: str, out: Path, quick: bool = False, workers: int | None = None) -> list[str]:
    """Run one experiment (or "all": every one, in EXPERIMENTS' order); the names of those run."""
    names = list(EXPERIMENTS) if name == "all" else [name]
    for n in names:
        if n not in EXPERIMENTS:
            raise ValueError(f"unknown experiment {n!r}: choose from {', '.join(EXPERIMENTS)} or all")
    for n in names:
        EXPERIMENTS[n](Path(out), quick, workers or os.cpu_count() or 1)
    return names
