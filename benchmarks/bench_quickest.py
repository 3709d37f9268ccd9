"""The quickest line (``racer.line = "quickest"``) on the Reid et al. 2020 slalom courses and a
20-gate slalom: planning time, the point mass's course time against the smooth line's on the
same model, the line's smallest radius and its speeds.

Each course comes from its example config (``examples/course_reid_10m.toml``,
``examples/course_reid_13m.toml``; the 20-gate slalom is the 10 m one with 20 gates and the
finish 10 m below the last pole, ``benchmarks/bench_course.py``'s) with the racer's default
controller, through :func:`skisim.control.quickest.racer_quickest_line`, as ``skisim course``
plans it. Printed per course: wall and CPU time of the planning (the second of two calls: the
first loads the compiled sweep), the point-mass time of the quickest and of the smooth line,
the smallest radius of the CoM line and the mean over the turns after the first of each turn's
smallest radius (a turn: from midway between two poles to midway between the next two), the
speed range and the speed at each gate, and the largest lean. The load average is printed
before and after. Run from the repository root:

    python benchmarks/bench_quickest.py
"""

from __future__ import annotations

import math
import os
import time
import tomllib

import numpy as np

from skisim.cases.course import course_specs
from skisim.control.planner import plan_smooth_line
from skisim.control.quickest import line_time, racer_quickest_line
from skisim.io.config import load_config
from skisim.specs import GRAVITY
from skisim.specs.course import rhythmic_gates

COURSES = (("Reid 10 m", "examples/course_reid_10m.toml", None),
           ("Reid 13 m", "examples/course_reid_13m.toml", None),
           ("20-gate slalom", "examples/course_reid_10m.toml", 20))


def loadavg() -> str:
    return ", ".join(f"{v:.2f}" for v in os.getloadavg())


def plan(label: str, path: str, count: int | None) -> None:
    overrides = []
    if count:
        with open(path, "rb") as f:
            r = tomllib.load(f)["course"]["rhythm"]
        last = rhythmic_gates(r["gate_distance"], r["offset"], count)[-1].x
        overrides = [f"course.rhythm.count={count}", f"course.finish_x={last + 10.0}"]
    cfg = load_config(path, overrides, command="course")
    cfg.pop("racer", None)      # the default controller (the 13 m example sets its own gains)
    specs = course_specs(cfg)
    course, control, slope = specs["course"], specs["control"], specs["slope"]
    args = (course, control, slope, specs["skier"], specs["ski"], specs["snow"],
            specs["contact"])
    racer_quickest_line(*args)
    w0, c0 = time.perf_counter(), time.process_time()
    line = racer_quickest_line(*args)
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    snow, skier = specs["snow"], specs["skier"]
    model = dict(mu0=snow.mu0, mu1=snow.mu1, drag_area=skier.drag_area, mass=skier.mass,
                 air_density=specs["contact"].air_density, max_lean=control.max_lean)
    smooth = plan_smooth_line(course, control.pole_clearance, control.max_leg_length,
                              control.plan_speed, slope.inclination,
                              transition_height=control.transition_height)
    a = slope.inclination
    r_min = specs["ski"].sidecut_radius * math.cos(control.max_edge_angle)
    t_quick = line_time(line, a, course.v0, **model)
    t_smooth = line_time(smooth, a, course.v0, **model)
    v = line.speeds
    lateral = v * v * line.curvatures + GRAVITY * math.sin(a) * np.sin(line.headings)
    lean = np.degrees(np.abs(np.arctan2(lateral, GRAVITY * math.cos(a))).max())
    gx = np.array([g.x for g in course.gates])
    bounds = np.r_[0.0, 0.5 * (gx[1:] + gx[:-1]), course.finish_x]
    radii = [1.0 / np.abs(line.curvatures[(line.xs >= lo) & (line.xs < hi)]).max()
             for lo, hi in zip(bounds[:-1], bounds[1:], strict=True)]
    print(f"{label}: {len(gx)} gates, finish {course.finish_x:.1f} m; planned in {wall:.2f} s "
          f"wall / {cpu:.2f} s CPU; point-mass time {t_quick:.3f} s (smooth line "
          f"{t_smooth:.3f} s); CoM radius >= {line.radius:.2f} m, per turn after the first "
          f"{np.mean(radii[1:-1]):.2f} m (R_min {r_min:.2f} m); "
          f"speed {v.min():.1f}-{v.max():.1f} m/s, at the gates "
          f"{', '.join(f'{s:.1f}' for s in np.interp(gx, line.xs, v))} m/s; lean <= "
          f"{lean:.1f} deg")


def main() -> int:
    print(f"load average before: {loadavg()}")
    for label, path, count in COURSES:
        plan(label, path, count)
    print(f"load average after: {loadavg()}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
