"""The racer's gains on the Reid courses: the random search that found a course's shipped set,
and the shipped set's robustness to its gains.

``--course 13`` (the default) or ``10``: ``examples/course_reid_13m.toml`` or
``examples/course_reid_10m.toml``. ``search``: ``--sets`` random sets (``--seed``) of the
controller gains of :data:`SPACES` (twelve on the 13 m course, thirteen on the 10 m one), each
drawn uniformly, each run as ``skisim course FILE --json`` with the set and with the example's
own ``[racer]`` gains put back at the controller's defaults first (the search ran before the
example had them). ``robust``: ``--sets`` sets of the example's own gains (or of ``--center``,
a JSON object of gains in SI units, taken unrounded), each gain multiplied by 1 + u, u uniform
in +- ``--rel``. One line per run: the outcome, the gates passed, the outcome's time, the means
over the turns after the first of the per-turn minimum ski radius and maximum edge angle, and
the set. Two runs at a time (``--workers``).

    python docs/validation/course_gain_search.py search --sets 160 --seed 11   # 160 runs
    python docs/validation/course_gain_search.py robust --rel 0.03 --sets 16 --seed 21
    python docs/validation/course_gain_search.py robust --course 10 --rel 0.03 --sets 16 --seed 21
"""

from __future__ import annotations

import argparse
import json
import random
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from skisim.papers.reid2020_slalom import RACER_10M, RACER_13M
from skisim.specs.course import RacerControl

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

#: Gate distance [m] -> the example and its shipped gains.
COURSES = {10: (EXAMPLES / "course_reid_10m.toml", RACER_10M),
           13: (EXAMPLES / "course_reid_13m.toml", RACER_13M)}

#: ``racer.<gain>`` -> (low, high), the 13 m search's uniform ranges (max_lean in deg).
SPACE = {"preview_time": (0.08, 0.3), "reference_frequency": (6.0, 20.0),
         "balance_frequency": (3.0, 8.0), "balance_damping": (0.8, 2.0),
         "lateral_gain": (0.005, 0.1), "heading_gain": (0.05, 0.5),
         "plan_speed": (10.0, 14.0), "speed_gain": (0.02, 0.3), "max_lean": (60.0, 74.0),
         "pole_clearance": (0.25, 0.6), "max_roll_acceleration": (15.0, 45.0),
         "max_roll_rate_fraction": (0.7, 1.0)}

#: The 10 m search's ranges: a slower plan, more speed control and room to skid (``max_slip``,
#: rad), the rest as on the 13 m course.
SPACE_10 = {**SPACE, "preview_time": (0.08, 0.2), "reference_frequency": (6.0, 14.0),
            "plan_speed": (8.5, 11.0), "speed_gain": (0.1, 0.5), "max_lean": (58.0, 72.0),
            "max_roll_acceleration": (20.0, 50.0), "max_slip": (0.2, 0.45)}

#: Gate distance [m] -> the search's ranges.
SPACES = {10: SPACE_10, 13: SPACE}


def _defaults(shipped: dict) -> list[str]:
    """``--set`` of the example's own gains back at the controller's defaults."""
    c = RacerControl()
    return [f"racer.{k}={getattr(c, k)!r}" for k in shipped]


def _search_sets(n: int, seed: int, space: dict) -> list[dict]:
    rng = random.Random(seed)
    sets = []
    for _ in range(n):
        s = {}
        for k, (a, b) in space.items():
            v = rng.uniform(a, b)
            s[k] = f"{v:.1f} deg" if k == "max_lean" else round(v, 3)
        sets.append(s)
    return sets


def _robust_sets(n: int, seed: int, rel: float, center: dict, digits: int | None) -> list[dict]:
    rng = random.Random(seed)

    def moved(v):
        v = v * (1.0 + rng.uniform(-rel, rel))
        return v if digits is None else round(v, digits)

    return [{k: moved(v) for k, v in center.items()} for _ in range(n)]


def _run(gains: dict, base: list[str], example: Path) -> str:
    args = [sys.executable, "-m", "skisim", "course", str(example), "--json"]
    for s in base + [f"racer.{k}={v}" for k, v in gains.items()]:
        args += ["--set", s]
    p = subprocess.run(args, capture_output=True, text=True)
    if p.returncode:
        return f"error (exit {p.returncode}): {p.stderr.strip().splitlines()[-1]} {gains}"
    d = json.loads(p.stdout)
    later = d["turns"][1:]

    def mean(key):
        return sum(t[key] for t in later) / len(later) if later else float("nan")

    return (f"{d['status']} {d['gates_passed']} {d['status_time_s']:.2f} s "
            f"r={mean('min_radius_m'):.2f} m edge={mean('max_edge_angle_deg'):.1f} deg "
            f"{json.dumps(gains)}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("mode", choices=("search", "robust"))
    ap.add_argument("--course", type=int, choices=sorted(COURSES), default=13,
                    help="the gate distance of the Reid course [m]")
    ap.add_argument("--center", help="robust: a JSON object of gains (SI) instead of the "
                                     "example's own")
    ap.add_argument("--sets", type=int, default=16)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--rel", type=float, default=0.02, help="robust: the relative spread")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    example, shipped = COURSES[args.course]
    if args.mode == "search":
        sets, base = _search_sets(args.sets, args.seed, SPACES[args.course]), _defaults(shipped)
    elif args.center:
        sets, base = _robust_sets(args.sets, args.seed, args.rel, json.loads(args.center),
                                  None), []
    else:
        sets, base = _robust_sets(args.sets, args.seed, args.rel, shipped, 4), []
    with ThreadPoolExecutor(args.workers) as pool:
        for line in pool.map(lambda g: _run(g, base, example), sets):
            print(line, flush=True)


if __name__ == "__main__":
    main()
