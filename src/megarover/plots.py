"""Figures for the command line (matplotlib, no display needed)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from megarover.plant import OpenLoopResult


def plot_open_loop(result: OpenLoopResult, path: str | Path, title: str = "") -> Path:
    """Write the 2x2 open-loop figure (speeds, heading, path, yaw rate) as PNG/SVG/PDF by suffix."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    fig, ax = plt.subplots(2, 2, figsize=(10, 7))
    t = result.time_s
    ax[0, 0].plot(t, 100 * result.v_left_m_s, label="left tread")
    ax[0, 0].plot(t, 100 * result.v_right_m_s, label="right tread")
    ax[0, 0].plot(t, 100 * result.speed_m_s, "k--", label="body speed v")
    ax[0, 0].set(xlabel="time (s)", ylabel="speed (cm/s)", title="Speeds")
    ax[0, 1].plot(t, np.degrees(result.yaw_rad))
    ax[0, 1].set(xlabel="time (s)", ylabel="yaw (deg, CCW from East)", title="Heading")
    ax[1, 0].plot(result.x_m, result.y_m)
    ax[1, 0].plot(result.x_m[:1], result.y_m[:1], "go", label="start")
    ax[1, 0].plot(result.x_m[-1:], result.y_m[-1:], "rs", label="end")
    ax[1, 0].set(xlabel="x East (m)", ylabel="y North (m)", title="Path")
    ax[1, 0].set_aspect("equal", adjustable="datalim")
    ax[1, 1].plot(t, np.degrees(result.yaw_rate_rad_s))
    ax[1, 1].set(xlabel="time (s)", ylabel="yaw rate (deg/s)", title="Yaw rate")
    for a in ax.flat:
        a.grid(True, alpha=0.3)
    ax[0, 0].legend()
    ax[1, 0].legend()
    fig.suptitle(title or f"megarover open-loop response (friction: {result.friction})")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
