"""Figures of the static solution (seed 000): the pressure over the running surface and the
deflection / twist / line load along the ski."""

from __future__ import annotations

import numpy as np

from . import case_title, figure_module, finish


def _resample_from_edge(p_kpa, from_edge_mm, depth_mm, n=160):
    """Each station's pressure resampled (linear interpolation, no physics) onto a regular grid
    of distance from the loaded edge, so the zoomed strip has no jagged cells at the edge."""
    across = np.linspace(0.0, depth_mm, n)
    out = np.full((p_kpa.shape[0], n), np.nan)
    for i in range(p_kpa.shape[0]):
        inside = np.isfinite(p_kpa[i])
        if inside.sum() < 2:
            continue
        order = np.argsort(from_edge_mm[i][inside])
        d = from_edge_mm[i][inside][order]
        p = p_kpa[i][inside][order]
        out[i] = np.interp(across, d, p, left=p[0], right=0.0)
    return across, np.where(out > 0, out, np.nan)


#: What the title of a static figure names: (attrs key, template, factor).
CASE_FIELDS = (("k_N_m3", "snow k = {:.3g} N/m^3", 1.0), ("Fz_N", "Fz = {:.4g} N", 1.0),
               ("edge_angle_deg", "edge angle {:.1f} deg", 1.0), ("Mx_Nm", "Mx = {:.3g} N m", 1.0),
               ("My_Nm", "My = {:.3g} N m", 1.0))


def plot_pressure_map(ds, path=None, levels: int = 12):
    """Filled contours of the pressure over the running surface, as in seed 000's figure.

    Top panel: the whole running surface; thin lines are levels of constant pressure, the
    no-contact region is left blank, both edges are drawn as thick lines, the axes are scaled
    differently (xi along, eta across), the colour bar is in kPa and the peak is marked. Bottom
    panel: the same field against the distance from the loaded edge, zoomed on the contact
    strip (on hard snow it is a few millimetres wide). The output grid across the base
    (``[solver] n_eta``) must be fine enough to resolve the strip.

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
    half = ds["half_width"].values
    p_kpa = ds["pressure"].values / 1e3
    shown = np.where(p_kpa > 0, p_kpa, np.nan)  # blank where no contact (and outside the ski)
    in_contact = np.isfinite(shown)
    fig, (ax, zoom) = plt.subplots(2, 1, figsize=(10.0, 6.8), constrained_layout=True,
                                   height_ratios=(1.25, 1.0))
    peak = float(ds.attrs.get("peak_pressure_Pa", np.nan)) / 1e3
    if not np.isfinite(peak):
        peak = float(np.nanmax(shown)) if in_contact.any() else 0.0
    fig.suptitle(case_title(ds.attrs, CASE_FIELDS), fontsize=11)
    if in_contact.any() and peak > 0:
        bounds = np.linspace(0.0, max(peak, float(np.nanmax(shown))), levels + 1)
        xi2, eta2 = np.meshgrid(xi, eta, indexing="ij")
        # loaded edge: the side where the pressure sits (eta = -w for a positive edge angle)
        sign = -1.0 if np.nanmean(np.where(in_contact, eta2, np.nan)) < 0 else 1.0
        from_edge_mm = (eta2 * (-sign) + half[:, None]) * 1e3
        strip = float(np.nanmax(np.where(in_contact, from_edge_mm, np.nan)))
        across, resampled = _resample_from_edge(p_kpa, from_edge_mm, max(1.3 * strip, 1.0))
        for axis, x, y, z in ((ax, xi2, eta2, shown), (zoom, xi, across, resampled.T)):
            filled = axis.contourf(x, y, z, levels=bounds, cmap="viridis")
            axis.contour(x, y, z, levels=bounds[1:-1], colors="k", linewidths=0.4)
        bar = fig.colorbar(filled, ax=[ax, zoom], pad=0.01)
        bar.set_label("pressure [kPa]")
        xp = float(ds.attrs.get("peak_xi_m", np.nan))
        ep = float(ds.attrs.get("peak_eta_m", np.nan))
        if np.isfinite(xp) and np.isfinite(ep):
            ax.plot(xp, ep, marker="x", color="red", ms=8, mew=2, ls="none",
                    label=f"peak {peak:.0f} kPa")
            hp = float(np.interp(xp, xi, half))
            zoom.plot(xp, (ep * (-sign) + hp) * 1e3, marker="x", color="red", ms=8, mew=2)
        zoom.set_ylim(0.0, max(1.3 * strip, 1.0))
        loaded = "right edge (eta = -w)" if sign < 0 else "left edge (eta = +w)"
        zoom.set_ylabel(f"from the {loaded.split(' (')[0]} [mm]")
        zoom.set_title(f"Contact strip along the loaded {loaded}, zoomed across", fontsize=10)
    else:
        zoom.set_title("no contact", fontsize=10)
    ax.plot(xi, -half, color="k", lw=2.5, label="right edge (eta = -w)")
    ax.plot(xi, half, color="0.35", lw=2.5, label="left edge (eta = +w)")
    zoom.axhline(0.0, color="k", lw=2.5)
    for axis in (ax, zoom):
        axis.set_xlim(xi[0], xi[-1])
        axis.set_aspect("auto")  # xi and eta scaled differently, as in seed 000's figure
    ax.set_ylim(eta[0] * 1.08, eta[-1] * 1.08)
    ax.set_ylabel("eta, across the base [m]")
    zoom.set_xlabel("xi, distance from the tail end [m]")
    # above the axes, so that it hides neither edge nor the contact strip
    ax.legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=3, fontsize=8, frameon=False)
    ax.set_title("Pressure on the running surface (blank: no contact)", fontsize=10, pad=20)
    return finish(fig, path)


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
    axes[0].set_title(f"Along the ski: {case_title(ds.attrs, CASE_FIELDS)}", fontsize=9)
    return finish(fig, path)
