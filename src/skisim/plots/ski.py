"""The ski along its length: width, thickness, EI, GJ and mass per length."""

from __future__ import annotations

from . import figure_module, finish


def plot_ski(ski, path=None):
    """Five stacked panels of the ski's tables against xi.

    Parameters
    ----------
    ski : skisim.specs.Ski
        The ski to draw.
    path : str or os.PathLike, optional
        Write the figure there (PNG, 150 dpi) and close it.

    Returns
    -------
    matplotlib.figure.Figure or pathlib.Path
        The figure, or the written path when ``path`` is given.
    """
    plt = figure_module()
    panels = [
        ("width", 1e3, "width [mm]"),
        ("thickness", 1e3, "thickness [mm]"),
        ("EI", 1.0, "EI [N m$^2$]"),
        ("GJ", 1.0, "GJ [N m$^2$]"),
        ("mass_per_length", 1.0, "mass per length [kg/m]"),
    ]
    fig, axes = plt.subplots(len(panels), 1, figsize=(7.0, 9.0), sharex=True,
                             constrained_layout=True)
    for ax, (name, scale, label) in zip(axes, panels, strict=True):
        ax.plot(ski.xi, getattr(ski, name) * scale, color="C0", lw=1.5)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        for x in (ski.tail_contact_xi, ski.shovel_contact_xi):
            ax.axvline(x, color="0.6", lw=0.8, ls="--")
        ax.axvline(ski.waist_xi, color="0.6", lw=0.8, ls=":")
    axes[-1].set_xlabel("xi, distance from the tail end [m]")
    axes[0].set_title(f"{ski.name}: length {ski.length:.3f} m, mass {ski.mass:.3f} kg "
                      "(dashed: contact points, dotted: waist)", fontsize=9)
    return finish(fig, path)
