"""Figures of seed 002: trajectories with 1-s markers (Fig. 5), the edge-angle program (Fig. 3)
and the stiffness variants of the parameter study (Fig. 4). They draw; they compute no physics."""

from __future__ import annotations

import numpy as np

from . import figure_module, finish

__all__ = ["plot_trajectories", "plot_edge_program", "plot_stiffness_variants"]


def plot_trajectories(runs, path=None, marker_interval=1.0):
    """Trajectories of the right ski's 10th segment on the snow (seed 002 Fig. 5).

    Parameters
    ----------
    runs : dict of label -> xarray.Dataset
        Sequence Datasets (:func:`skisim.dynamics.skier.simulate_sequence`); the first one gets
        markers every ``marker_interval`` seconds.
    path : str or os.PathLike, optional
        Write the figure there (PNG, 150 dpi) and close it.
    marker_interval : float
        Time between markers. [s]

    Returns
    -------
    matplotlib.figure.Figure or pathlib.Path
    """
    plt = figure_module()
    fig, ax = plt.subplots(figsize=(5.0, 8.0), constrained_layout=True)
    greys = ["0.35", "0.0", "0.7", "C0", "C1"]
    for k, (label, ds) in enumerate(runs.items()):
        right = list(ds["ski"].values).index("right")
        x = ds["track_x"].values[:, right]
        y = ds["track_y"].values[:, right]
        ax.plot(y, -x, color=greys[k % len(greys)], lw=1.4, label=label)
        if k == 0:
            t = ds["time"].values
            marks = np.searchsorted(t, np.arange(0.0, t[-1] + 1e-9, marker_interval))
            marks = marks[marks < t.size]
            ax.plot(y[marks], -x[marks], "o", color=greys[0], ms=4)
    ax.set_aspect("equal")
    ax.set_xlabel("across the slope y [m]")
    ax.set_ylabel("down the fall line -x [m]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"trajectories (markers every {marker_interval:g} s)", fontsize=9)
    return finish(fig, path)


def plot_edge_program(ds, path=None):
    """Programmed edge angles of the right (solid) and left (dashed) ski against time, with
    the measured ones (thin), seed 002 Fig. 3."""
    plt = figure_module()
    fig, ax = plt.subplots(figsize=(7.0, 3.5), constrained_layout=True)
    t = ds["time"].values
    names = list(ds["ski"].values)
    for name, style in (("right", "-"), ("left", "--")):
        i = names.index(name)
        ax.plot(t, np.degrees(ds["edge_target"].values[:, i]), style, color="k", lw=1.5,
                label=f"theta_{name[0]} programmed")
        ax.plot(t, np.degrees(ds["edge_angle"].values[:, i]), style, color="C3", lw=0.6,
                label=f"theta_{name[0]} at the mounting segment")
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("edge angle [deg] (+ = left edge down)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    return finish(fig, path)


def plot_stiffness_variants(ski, path=None, factors=(0.8, 1.2)):
    """EI and GJ of the ski and its stiffness variants (seed 002 Fig. 4)."""
    plt = figure_module()
    fig, axes = plt.subplots(2, 1, figsize=(7.0, 5.5), sharex=True, constrained_layout=True)
    for ax, name, label in ((axes[0], "EI", "EI [N m$^2$]"), (axes[1], "GJ", "GJ [N m$^2$]")):
        values = getattr(ski, name)
        ax.plot(ski.xi, values, color="k", lw=2.0, label="measured (preset)")
        for f in factors:
            ax.plot(ski.xi, values * f, color="0.5", lw=1.0, ls="--", label=f"x{f:g}")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1].set_xlabel("xi, distance from the tail end [m]")
    return finish(fig, path)
