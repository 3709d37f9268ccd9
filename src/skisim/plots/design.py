"""The before/after figure of ``skisim design``: core thickness, EI and GJ, the edge line load,
the carving curve, the bench numbers and the convergence history (draws results, computes no
physics)."""

from __future__ import annotations

import numpy as np

from . import empty_panel, figure_module, finish

__all__ = ["plot_design", "plot_front"]


def plot_design(before: dict, after: dict, history, path=None):
    """Six panels comparing the start design with the best design.

    Parameters
    ----------
    before, after : dict
        :func:`skisim.design.design_lines` of the start and the best design: ``xi`` [m],
        ``core_thickness`` [m], ``EI``, ``GJ`` [N m^2], ``bench`` (numbers), ``edge``
        ({name: (xi [m], q [N/m])}), ``carve`` ({name: radii [m]}).
    history : list of dict
        Rows with ``evaluations`` and ``objective`` (best so far) [-].
    path : str or os.PathLike, optional
        Write the PNG there and close the figure.
    """
    plt = figure_module()
    fig, axes = plt.subplots(3, 2, figsize=(10, 10.5), constrained_layout=True)
    styles = (("start", before, dict(color="0.5", ls="--")), ("design", after, dict(color="C0")))
    ax = axes[0, 0]
    for label, lines, style in styles:
        ax.plot(lines["xi"], np.asarray(lines["core_thickness"]) * 1e3, label=label, **style)
    ax.set_ylabel("core thickness [mm]")
    ax = axes[0, 1]
    for label, lines, style in styles:
        ax.semilogy(lines["xi"], lines["EI"], label=f"EI {label}", **style)
        ax.semilogy(lines["xi"], lines["GJ"], label=f"GJ {label}", **{**style, "color": (
            "0.7" if label == "start" else "C1")})
    ax.set_ylabel("EI, GJ [N m^2]")
    ax = axes[1, 0]
    for label, lines, style in styles:
        for name, (xi, q) in lines["edge"].items():
            ax.plot(xi, np.asarray(q) / 1e3, label=f"{name} {label}", **style)
    ax.set_ylabel("line load on the snow [kN/m]")
    if not after["edge"]:
        empty_panel(ax, "no edge-load objective")
    ax = axes[1, 1]
    for label, lines, style in styles:
        for name, radii in lines["carve"].items():
            ax.plot(np.arange(len(radii)), radii, marker="o", label=f"{name} {label}", **style)
    ax.set_xlabel("edge angle of the objective (index)")
    ax.set_ylabel("carved radius [m]")
    if not after["carve"]:
        empty_panel(ax, "no carving-curve objective")
    ax = axes[2, 0]
    keys = list(after["bench"])
    ratio = [after["bench"][k] / before["bench"][k] for k in keys]
    ax.barh(range(len(keys)), ratio, color="C0")
    ax.axvline(1.0, color="0.3", lw=0.8)
    ax.set_yticks(range(len(keys)), [k.replace("_", " ") for k in keys], fontsize=8)
    ax.set_xlabel("bench number, design / start [-]")
    ax = axes[2, 1]
    evals = [row["evaluations"] for row in history]
    best = [row["objective"] for row in history]
    ax.semilogy(evals, best, marker=".", color="C0")
    ax.set_xlabel("evaluations")
    ax.set_ylabel("best objective [-]")
    for ax in axes.ravel():
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    for ax in axes[:2, 0]:
        ax.set_xlabel("xi, distance from the tail end [m]")
    axes[0, 1].set_xlabel("xi, distance from the tail end [m]")
    fig.suptitle("skisim design: start (dashed) and best design", fontsize=11)
    return finish(fig, path)


def plot_front(objectives, names, best: int, path=None):
    """The Pareto front: the first two objectives of every design on it, the reported one
    (smallest weighted sum) marked.

    Parameters
    ----------
    objectives : array (n, m)
        Objective terms of the front's designs (m >= 2). [-]
    names : list of str
        The objectives' names.
    best : int
        Row of the reported design.
    path : str or os.PathLike, optional
        Write the PNG there and close the figure.
    """
    plt = figure_module()
    f = np.asarray(objectives, dtype=float)
    order = np.argsort(f[:, 0])
    fig, ax = plt.subplots(figsize=(6, 4.5), constrained_layout=True)
    ax.plot(f[order, 0], f[order, 1], marker="o", color="C0", label="Pareto front")
    ax.plot(f[best, 0], f[best, 1], marker="*", ms=14, color="C3", ls="none",
            label="reported design (smallest weighted sum)")
    ax.set_xlabel(f"{names[0]} [-]")
    ax.set_ylabel(f"{names[1]} [-]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("skisim design: Pareto front (NSGA-II)", fontsize=10)
    return finish(fig, path)
