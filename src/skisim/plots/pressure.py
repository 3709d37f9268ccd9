"""Figures of the static solution (seed 000): the pressure over the running surface and the
deflection / twist / line load along the ski."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from . import figure_module


def _finish(fig, path, plt):
    if path is None:
        return fig
    path = Path(path)
    fig.savefig(path, dpi=150)
    plt.close(fig)
    return path


def plot_pressure_map(ds, path=None, levels: int = 12):
    """Filled contours of the pressure over the running surface, as in seed 000's figure.

    Thin lines are levels of constant pressure; the no-contact region is left blank, both edges
    are drawn as thick lines, the axes are scaled
    differently (xi along, eta across), the colour bar is in kPa and the peak is marked.

    Parameters
    ----------
    ds : xarray.Dataset
        Result of :func:`skisim.statics.solve_pressure` (``pressure`` (xi, eta) [Pa],
        ``half_width`` (xi) [m]).
    path : str or os.PathLike, optional
        Write the figure there and close it.
    levels : int
        Number of contour levels.
    """
    plt = figure_module()
    xi = ds["xi"].values
    eta = ds["eta"].values
    p_kpa = ds["pressure"].values / 1e3
    shown = np.where(p_kpa > 0, p_kpa, np.nan)  # blank where no contact (and outside the ski)
    fig, ax = plt.subplots(figsize=(10.0, 3.8), constrained_layout=True)
    peak = np.nanmax(shown) if np.any(np.isfinite(shown)) else 0.0
    if peak > 0:
        bounds = np.linspace(0.0, peak, levels + 1)
        filled = ax.contourf(xi, eta, shown.T, levels=bounds, cmap="viridis")
        ax.contour(xi, eta, shown.T, levels=bounds[1:], colors="k", linewidths=0.4)
        bar = fig.colorbar(filled, ax=ax, pad=0.01)
        bar.set_label("pressure [kPa]")
        i, j = np.unravel_index(np.nanargmax(shown), shown.shape)
        ax.plot(xi[i], eta[j], marker="x", color="red", ms=8, mew=2,
                label=f"peak {peak:.0f} kPa")
    half = ds["half_width"].values
    ax.plot(xi, -half, color="k", lw=2.5, label="right edge (eta = -w)")
    ax.plot(xi, half, color="0.35", lw=2.5, label="left edge (eta = +w)")
    ax.set_xlim(xi[0], xi[-1])
    ax.set_ylim(eta[0] * 1.08, eta[-1] * 1.08)
    ax.set_aspect("auto")  # xi and eta scaled differently, as in seed 000's figure
    ax.set_xlabel("xi, distance from the tail end [m]")
    ax.set_ylabel("eta, across the base [m]")
    angle = ds.attrs.get("edge_angle_deg")
    title = "Pressure on the running surface (blank: no contact)"
    if angle is not None:
        title += f", edge angle {float(angle):.1f} deg"
    ax.set_title(title)
    ax.legend(loc="upper right", fontsize=8, framealpha=0.8)
    return _finish(fig, path, plt)


def plot_pressure_profiles(ds, path=None):
    """Deflection, twist, and line load along the ski (three stacked panels).

    Parameters
    ----------
    ds : xarray.Dataset
        Result of :func:`skisim.statics.solve_pressure` (``deflection`` [m], ``twist`` [rad],
        ``line_load`` [N/m] along ``xi``).
    path : str or os.PathLike, optional
        Write the figure there and close it.
    """
    plt = figure_module()
    xi = ds["xi"].values
    panels = [
        ("deflection", 1e3, "deflection [mm]"),
        ("twist", 180.0 / np.pi, "twist [deg]"),
        ("line_load", 1e-3, "line load [kN/m]"),
    ]
    if "torque" in ds:
        panels.append(("torque", 1.0, "torque load [N m/m]"))
    fig, axes = plt.subplots(len(panels), 1, figsize=(7.5, 2.2 * len(panels)), sharex=True,
                             constrained_layout=True)
    for ax, (name, scale, label) in zip(axes, panels, strict=True):
        ax.plot(xi, ds[name].values * scale, color="C0", lw=1.5)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.axhline(0.0, color="0.5", lw=0.6)
    axes[-1].set_xlabel("xi, distance from the tail end [m]")
    axes[0].set_title("Along the ski", fontsize=10)
    return _finish(fig, path, plt)
