"""Speed of the static solver (issue 2, section 6).

Prints the median wall time of one `solve_pressure` on the seed 000 case (xt165, "hard" snow,
edge angle 58 deg, Fz = 2 kN, My = 20 N m) at the default mesh, the accuracy of that mesh
against a 4x finer one, and the time of a 100-case sweep over Fz. The baseline printed beside it
is the same solve at the 4x finer mesh, measured in the same run.

    python benchmarks/bench_statics.py
"""

from __future__ import annotations

import math
import statistics
import time

import numpy as np

import skisim
from skisim.specs import StaticLoad
from skisim.statics import PressureSolver, solve_pressure


def median_time(func, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        func()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    ski = skisim.ski_preset("xt165")
    snow = skisim.snow_preset("hard")
    load = StaticLoad(Fz=2000.0, My=20.0, edge_angle=math.radians(58.0))
    default = PressureSolver()
    fine = PressureSolver(n_elements=4 * default.n_elements)
    solve_pressure(ski, snow, load, default)  # warm the mesh cache
    solve_pressure(ski, snow, load, fine)
    t_default = median_time(lambda: solve_pressure(ski, snow, load, default), 50)
    t_fine = median_time(lambda: solve_pressure(ski, snow, load, fine), 10)
    a = solve_pressure(ski, snow, load, default).attrs
    b = solve_pressure(ski, snow, load, fine).attrs
    print(f"seed 000 case on xt165 / hard, default mesh ({default.n_elements} elements x "
          f"{default.n_contact_points} points)")
    print(f"  median solve time           : {t_default * 1e3:8.2f} ms  (goal < 20 ms)")
    print(f"  4x finer mesh (baseline)    : {t_fine * 1e3:8.2f} ms")
    print(f"  peak pressure default / fine: {a['peak_pressure_Pa'] / 1e3:.2f} / "
          f"{b['peak_pressure_Pa'] / 1e3:.2f} kPa  "
          f"(difference {abs(a['peak_pressure_Pa'] / b['peak_pressure_Pa'] - 1) * 100:.4f} %)")
    print(f"  Newton iterations           : {a['iterations']}")
    loads = np.linspace(500.0, 3000.0, 100)
    t0 = time.perf_counter()
    for fz in loads:
        solve_pressure(ski, snow, StaticLoad(Fz=float(fz), My=20.0, edge_angle=load.edge_angle),
                       default)
    sweep = time.perf_counter() - t0
    print(f"  100-case sweep over Fz      : {sweep:8.3f} s  ({sweep / 100 * 1e3:.2f} ms/case)")
    for lever in (0.025, 0.035):  # Mx / Fz; 35 mm is near the roll-over capacity (slow path)
        t0 = time.perf_counter()
        for fz in loads:
            solve_pressure(ski, snow, StaticLoad(Fz=float(fz), My=20.0, Mx=lever * fz), default)
        sweep = time.perf_counter() - t0
        print(f"  100-case sweep, Mx = {lever * 1e3:.0f} mm x Fz: {sweep:8.3f} s  "
              f"({sweep / 100 * 1e3:.1f} ms/case)")


if __name__ == "__main__":
    main()
