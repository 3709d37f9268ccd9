"""Print the construction tables of docs/validation/construction.md from the current code.

    python docs/validation/construction_tables.py

1. The xt165 sections along the ski (width, height, neutral axis, EI, GJ by the series and with
   the insert factor F, the thin-strip GJ for comparison, mass per length).
2. The convergence of the layered-rectangle GJ series at the xt165 waist (relative error against
   4000 terms, with and without the tail correction).
3. The presets' summaries (what ``skisim ski --json --set ski.preset=NAME`` prints) and their
   inertia about the centre of gravity.
"""

from __future__ import annotations

import numpy as np

from skisim.construction import ski_inertia, ski_summary
from skisim.construction.build import section_tables
from skisim.construction.section import central_column_levels, section_grid
from skisim.construction.torsion import layered_rectangle_gj, thin_strip_gj
from skisim.construction import ski_preset, ski_preset_construction

STATIONS_M = (0.0, 0.020, 0.300, 0.681, 0.950, 1.200, 1.495, 1.650)


def sections_table() -> None:
    construction = ski_preset_construction("xt165")
    xi = np.array(STATIONS_M)
    tables = section_tables(construction, xi)
    grid = section_grid(construction, tables["width"], tables["core_thickness"])
    t_levels, g_levels = central_column_levels(grid)
    strip = thin_strip_gj(tables["width"], t_levels, g_levels)
    print("| xi [m] | w [mm] | height [mm] | zeta_n [mm] | EI [N m^2] | GJ series | F | GJ | "
          "thin strip | m' [kg/m] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for i, x in enumerate(xi):
        gj, series = tables["GJ"][i], tables["GJ_series"][i]
        print(f"| {x:.3f} | {tables['width'][i] * 1e3:.1f} | {t_levels[i].sum() * 1e3:.2f} | "
              f"{tables['neutral_axis_height'][i] * 1e3:.2f} | {tables['EI'][i]:.1f} | "
              f"{series:.1f} | {gj / series:.4f} | {gj:.1f} | {strip[i]:.1f} "
              f"({100 * (strip[i] / series - 1):+.0f} %) | "
              f"{tables['mass_per_length'][i]:.3f} |")


def series_convergence_table() -> None:
    construction = ski_preset_construction("xt165")
    xi = np.array([0.681])
    tables = section_tables(construction, xi, torsion="series")
    grid = section_grid(construction, tables["width"], tables["core_thickness"])
    t_levels, g_levels = central_column_levels(grid)
    reference = layered_rectangle_gj(tables["width"], t_levels, g_levels, n_terms=4000)[0]
    terms = (4, 8, 16, 32, 64)
    print("| terms N | " + " | ".join(str(n) for n in terms) + " |")
    print("|---|" + "---|" * len(terms))
    for label, tail in (("with tail (where valid)", True), ("without tail", False)):
        errors = [abs(layered_rectangle_gj(tables["width"], t_levels, g_levels, n_terms=n,
                                           tail_correction=tail)[0] / reference - 1)
                  for n in terms]
        print(f"| {label} | " + " | ".join(f"{e:.1e}" for e in errors) + " |")


def presets_table() -> None:
    names = ("xt165", "carver170", "xt165_1ti")
    summaries = {n: ski_summary(ski_preset(n)) for n in names}
    inertia = {n: ski_inertia(ski_preset(n)) for n in names}
    rows = (("sidecut radius [m]", "sidecut_radius_m", 1.0, "{:.3f}"),
            ("contact length [m]", "contact_length_m", 1.0, "{:.3f}"),
            ("sidecut depth [mm]", "sidecut_depth_m", 1e3, "{:.2f}"),
            ("sidecut sagitta [mm]", "sidecut_sagitta_m", 1e3, "{:.2f}"),
            ("mass [kg]", "mass_kg", 1.0, "{:.3f}"),
            ("CoG from tail [m]", "cog_xi_m", 1.0, "{:.3f}"),
            ("EI waist [N m^2]", "EI_waist_Nm2", 1.0, "{:.1f}"),
            ("GJ waist [N m^2]", "GJ_waist_Nm2", 1.0, "{:.1f}"))
    print("| | " + " | ".join(names) + " |")
    print("|---|" + "---|" * len(names))
    for label, key, factor, template in rows:
        print(f"| {label} | " + " | ".join(template.format(summaries[n][key] * factor)
                                          for n in names) + " |")
    diagonal = [np.diag(inertia[n][2]) if np.ndim(inertia[n][2]) == 2 else inertia[n][2]
                for n in names]
    print("| I_xx, I_yy, I_zz about CoG [kg m^2] | " + " | ".join(
        ", ".join(f"{v:.3g}" for v in d) for d in diagonal) + " |")


if __name__ == "__main__":
    print("## xt165 sections\n")
    sections_table()
    print("\n## GJ series convergence at the xt165 waist\n")
    series_convergence_table()
    print("\n## Presets\n")
    presets_table()
