"""The figures of a trial (matplotlib, PNG, written next to the bag)."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from quadruped_analysis.gait_metrics import roll_extrema  # noqa: E402
from quadruped_description.model import LEGS  # noqa: E402

from quadruped_analysis.series import Series  # noqa: E402

COLOURS = {"HL": "tab:orange", "FL": "tab:red", "HR": "tab:blue", "FR": "tab:cyan"}


def save(fig, path, dpi: int = 120) -> None:
    """Lay out, write and close a figure (every figure of the project ends here)."""
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def _title(summary: dict) -> str:
    b = summary["beta"]
    return ((f"{summary['label']}: " if summary.get("label") else "")
            + (f"{summary['gait']}, " if summary.get("gait") else "")
            + f"T_tot = {summary['T_tot_s']:.3f} s, gamma = {summary['gamma']:.3f}, beta = "
            + ", ".join(f"{leg} {b[leg]:.3f}" for leg in LEGS))


def gait_diagram(series: Series, summary: dict, path):
    """Stance bars per leg over time (like thesis Fig 4.9)."""
    a = series.arrays()
    t = a["t"]
    t0, t1 = max(t[0], t[-1] - 2.0), t[-1]
    m = (t >= t0) & (t <= t1)
    fig, ax = plt.subplots(figsize=(10, 3.2))
    for row, leg in enumerate(LEGS):
        st = a["stance"][m, LEGS.index(leg)]
        tt = t[m]
        edges = np.flatnonzero(np.diff(np.r_[0, st.astype(int), 0]))
        for s, e in zip(edges[::2], edges[1::2]):
            ax.broken_barh([(tt[s], tt[min(e, len(tt) - 1)] - tt[s])], (row - 0.35, 0.7), color=COLOURS[leg])
    ax.set_yticks(range(4), LEGS)
    ax.set_ylim(-0.6, 3.6)
    ax.invert_yaxis()
    ax.set_xlabel("sim time (s)")
    ax.set_ylabel("leg (bar = stance)")
    ax.set_title("Gait diagram: " + _title(summary), fontsize=9)
    ax.grid(axis="x", alpha=0.3)
    save(fig, path)


def roll(series: Series, summary: dict, path):
    a = series.arrays()
    t, r = a["t"], a["base"][:, 3]
    m = t >= summary.get("steady_start_s", 0)
    tn, theta = roll_extrema(t[m], r[m])
    fig, ax = plt.subplots(figsize=(10, 3.2))
    ax.plot(t, r, lw=0.8, label="roll angle")
    idx = np.searchsorted(t, tn)
    ax.plot(tn, r[idx], "k.", ms=4, label="extrema Theta_n")
    ax.set_xlabel("sim time (s)")
    ax.set_ylabel("body roll (rad)")
    ax.set_title(f"Body roll: amplitude Theta = {summary['roll_amplitude_rad']:.4f} rad, "
                 f"sigma = {summary['roll_sigma']:.3f}, I_r = {summary['regularity_index']:.2f}", fontsize=9)
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.3)
    save(fig, path)


def foot_forces(series: Series, summary: dict, path, last=2.0):
    a = series.arrays()
    t = a["t"]
    m = t >= t[-1] - last
    fig, axes = plt.subplots(4, 1, figsize=(10, 6.5), sharex=True)
    for ax, leg in zip(axes, LEGS):
        i = LEGS.index(leg)
        ax.plot(t[m], a["f_n"][m, i], color=COLOURS[leg], lw=0.9, label="f_n")
        ax.plot(t[m], a["chi"][m, i], "k--", lw=0.8, label="chi in use")
        ax.set_ylabel(f"{leg} (N)")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8, ncol=2)
    axes[0].set_title("Foot normal force and the stance-exit threshold chi", fontsize=9)
    axes[-1].set_xlabel("sim time (s)")
    save(fig, path)


def phases(series: Series, summary: dict, path, last=2.0):
    a = series.arrays()
    t = a["t"]
    m = t >= t[-1] - last
    fig, ax = plt.subplots(figsize=(10, 3.2))
    for leg in LEGS:
        ax.plot(t[m], a["phi"][m, LEGS.index(leg)], color=COLOURS[leg], lw=0.9, label=leg)
    ax.set_xlabel("sim time (s)")
    ax.set_ylabel("oscillator phase phi (rad)")
    ax.set_title("Leg controller phases: swing 0 -> phi_AEP, stance phi_AEP -> 2 pi; a phase that reaches its end "
                 "holds there until the transition (Eq 4.3, 4.7)", fontsize=9)
    ax.legend(loc="upper right", fontsize=8, ncol=4)
    ax.grid(alpha=0.3)
    save(fig, path)


def trunk(series: Series, summary: dict, path):
    a = series.arrays()
    t = a["t"]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(10, 5), sharex=True)
    ax1.plot(t, a["base"][:, 2], lw=0.8)
    ax1.set_ylabel("trunk COM height (m)")
    ax1.grid(alpha=0.3)
    ax2.plot(t, a["base"][:, 6], lw=0.6, alpha=0.6, label="instantaneous")
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 1.0      # the series' sample period
    k = max(1, int(round(summary["T_tot_s"] / dt))) if np.isfinite(summary["T_tot_s"]) else 1
    if len(t) > k:
        ax2.plot(t[k - 1:], np.convolve(a["base"][:, 6], np.ones(k) / k, mode="valid"), lw=1.2,
                 label="mean over one cycle")
    ax2.set_ylabel("forward speed (m/s)")
    ax2.set_xlabel("sim time (s)")
    ax2.legend(loc="upper right", fontsize=8)
    ax2.grid(alpha=0.3)
    ax1.set_title(f"Trunk: steady speed {summary['speed_mps']:.3f} m/s", fontsize=9)
    save(fig, path)


def all_figures(series: Series, summary: dict, out_dir) -> list[str]:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    made = []
    for name, fn in (("gait_diagram", gait_diagram), ("roll", roll), ("foot_forces", foot_forces),
                     ("phases", phases), ("trunk", trunk)):
        p = out / f"{name}.png"
        fn(series, summary, p)
        made.append(str(p))
    return made
