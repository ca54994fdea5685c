"""The time series a trial produces, and the summary computed from them (no rclpy)."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from leg_controller import gait_metrics


@dataclass
class Series:
    """One row per control period (sim time t)."""
    t: list = field(default_factory=list)
    stance: list = field(default_factory=list)     # 4 booleans HL, FL, HR, FR
    phi: list = field(default_factory=list)        # 4 oscillator phases
    f_n: list = field(default_factory=list)        # 4 foot forces (N)
    chi: list = field(default_factory=list)        # 4 thresholds in use (N)
    base: list = field(default_factory=list)       # x, y, z, roll, pitch, yaw, vx
    joints: list = field(default_factory=list)     # 12 joint angles

    def arrays(self) -> dict:
        return {k: np.asarray(v) for k, v in self.__dict__.items()}

    def summary(self, t_start: float = 3.0) -> dict:
        a = self.arrays()
        if len(a["t"]) == 0:
            raise ValueError("no samples recorded")
        return gait_metrics.summarize(a["t"], a["stance"], a["base"][:, 3], a["base"][:, 0], a["base"][:, 2],
                                      pitch=a["base"][:, 4], t_start=t_start)
