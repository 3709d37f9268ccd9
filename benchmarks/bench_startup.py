"""Start-up: whole-process wall times of short commands (issue 9, section 6).

Runs each command as a fresh process several times and prints the median and the minimum wall
time and the median CPU time (user + system of the child) [s]:

- ``skisim --help`` (goal: < 0.2 s);
- ``skisim pressure examples/seed000_pressure.toml --json`` (goal: < 0.5 s);
- ``skisim ski --json --no-plot``;
- ``python -c "import skisim.api"``.

The first run of each command is a warm-up (it also fills the disk cache of built skis, see
``skisim.cases.common.ski_cache_dir``) and is not counted. On a shared machine the wall time
includes waiting for a core; the CPU time does not. Run from the repository root:

    python benchmarks/bench_startup.py [--runs 7]
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def commands() -> list[tuple[str, list[str]]]:
    """(label, argv) of the measured processes."""
    skisim = shutil.which("skisim")
    cli = [skisim] if skisim else [sys.executable, "-m", "skisim"]
    example = str(REPO / "examples" / "seed000_pressure.toml")
    return [
        ("skisim --help", [*cli, "--help"]),
        ("skisim pressure seed000 --json", [*cli, "pressure", example, "--json"]),
        ("skisim ski --json --no-plot", [*cli, "ski", "--json", "--no-plot"]),
        ("python -c 'import skisim.api'", [sys.executable, "-c", "import skisim.api"]),
        ("python -c 'pass' (interpreter)", [sys.executable, "-c", "pass"]),
    ]


def time_process(argv: list[str]) -> tuple[float, float]:
    """(wall, CPU) seconds of one run of ``argv`` (its output discarded)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(argv, cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   check=True, env=dict(os.environ))
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7, help="counted runs per command")
    args = parser.parse_args()
    print(f"{'command':36s} {'median':>8s} {'min':>8s} {'CPU med':>8s}   [s wall, "
          f"{args.runs} runs after a warm-up]")
    for label, argv in commands():
        time_process(argv)                               # warm-up (page cache, ski cache)
        runs = [time_process(argv) for _ in range(args.runs)]
        walls = [w for w, _ in runs]
        cpus = [c for _, c in runs]
        print(f"{label:36s} {statistics.median(walls):8.3f} {min(walls):8.3f} "
              f"{statistics.median(cpus):8.3f}")
    print(f"load average: {' '.join(f'{x:.2f}' for x in os.getloadavg())} on "
          f"{os.cpu_count()} cores (a shared machine inflates the wall times)")


if __name__ == "__main__":
    main()
