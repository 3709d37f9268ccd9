"""Speed of ``skisim course``: a 20-gate slalom, whole command and run phase, against a straight
no-gate course of the same length, in one run.

The slalom: a rhythmic course of 20 gates 10 m apart pole to pole with 4 m offset (the
``course_reid_10m`` example's rhythm, 20 gates instead of 10), the finish 10 m below the last
pole, race snow, 19 deg, ``dynamics.timestep`` 1e-4 s, ``course.duration`` 40 s (an outcome ends
the run earlier). The baseline: the same config without gates (the racer runs straight down the
fall line to the same finish). Each runs as ``python -m skisim course FILE --json`` in a fresh
process (the code on ``PYTHONPATH``); printed per run: the process's wall time and CPU time (user
+ system of the child; on a shared machine the wall time includes waiting for a core, the CPU
time does not), the summary's ``run_s`` (the simulated run alone) and ``simulated_s``, the wall
time of the run phase per simulated second, and the outcome (status, gates passed, course time
or the outcome's time). The load average is printed before and after. The goal: a 20-gate
slalom in under 20 s wall on one core. If the slalom ends early (a fall, a missed gate), its
wall time says nothing about the goal: the straight course of the slalom's length is the
stand-in, and the run phase's wall time per simulated second of both is what compares (the
only figure left if the straight course ends early too).

``--python-steps`` also times both courses with the racer's steps driven from Python, one at a
time (``RacerPhysics.compiled_steps`` False: the reference the compiled steps are tested
against), the baseline of the compiled loop in the same run. ``--skier`` also times seed 002's
13 s skier reference run (``skisim turn
examples/seed002_sequence.toml --json``) as a second baseline. ``--gs`` also times the
giant-slalom example the racer finishes (``examples/course_gs_25m.toml``, 10 gates, about
17.5 s simulated): a finished course's whole command and run phase. ``--slalom13`` also times
the 20-gate slalom the racer finishes: ``examples/course_reid_13m.toml`` (13 m pole to pole,
5 m offset, its own controller gains) with 20 gates, the finish 10 m below the last pole and
``course.duration`` 40 s, about 23 s simulated; its whole command is the goal's figure when it
finishes. ``--slalom10`` likewise times ``examples/course_reid_10m.toml`` (its own gains) with
20 gates, the finish 10 m below the last pole (about 21 s simulated). The first process of a
worktree compiles the numba kernels (minutes): ``--warm-up`` runs a short course first, not
counted.
Run from the repository root:

    python benchmarks/bench_course.py [--runs 1] [--warm-up] [--skier] [--python-steps] [--gs]
        [--slalom13] [--slalom10]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

#: The 20-gate slalom's rhythm [m] and count, its time step [s] and duration [s].
GATE_DISTANCE, OFFSET, COUNT = 10.0, 4.0, 20
TIMESTEP, DURATION = 1e-4, 40.0


def slalom_length() -> float:
    """The finish line's distance down the fall line [m]: 10 m below the last pole (the
    rhythm's first pole one fall-line step below the start, :func:`rhythmic_gates`)."""
    step = math.sqrt(GATE_DISTANCE ** 2 - OFFSET ** 2)
    return COUNT * step + 10.0


def course_toml(gates: bool, duration: float = DURATION) -> str:
    """The benchmark's config: the slalom, or (``gates`` False) the straight course."""
    rhythm = (f"rhythm = {{gate_distance = {GATE_DISTANCE}, offset = {OFFSET}, "
              f"count = {COUNT}}}\n" if gates else "")
    return ('title = "benchmark: 20-gate slalom"\n[ski]\npreset = "xt165"\n[snow]\n'
            'preset = "race"\n[slope]\ninclination = "19 deg"\n[dynamics]\n'
            f'timestep = {TIMESTEP}\n[course]\nv0 = 10.0\nfinish_x = {slalom_length():.3f}\n'
            f"duration = {duration}\n" + rhythm)


#: ``python -c`` code: the command line with the racer's Python reference steps.
PYTHON_STEPS = ("import sys; from skisim.dynamics.racer.physics import RacerPhysics; "
                "RacerPhysics.compiled_steps = False; from skisim.cli import main; "
                "sys.exit(main(sys.argv[1:]))")


def timed(argv: list[str]) -> tuple[float, float, dict]:
    """Run ``argv``; (wall [s], child CPU [s], its JSON on stdout)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    done = subprocess.run(argv, capture_output=True, text=True, cwd=REPO)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(argv)} failed ({done.returncode}): {done.stderr[-2000:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, json.loads(done.stdout)


def outcome(summary: dict) -> str:
    """The outcome as a phrase: status, gates passed, the course time or the outcome's time."""
    gates = f"{summary.get('gates_passed', 0)} of {summary.get('gate_count', 0)} gates"
    if summary.get("status") == "finished":
        return f"finished in {summary['course_time_s']:.2f} s, {gates}"
    at = summary.get("status_time_s")
    return (f"{summary.get('status')} at {at:.2f} s, {gates}: {summary.get('message', '')}"
            if at is not None else str(summary.get("status")))


def report(label: str, wall: float, cpu: float, summary: dict) -> None:
    simulated = summary.get("simulated_s") or math.nan
    run_s = summary.get("run_s", math.nan)
    print(f"{label}: {wall:.2f} s wall, {cpu:.2f} s CPU (whole process); run phase "
          f"{run_s:.2f} s for {simulated:.2f} s simulated = {run_s / simulated:.2f} s wall per "
          f"simulated s; {outcome(summary)}")


def loadavg() -> str:
    return ", ".join(f"{v:.2f}" for v in os.getloadavg())


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=1, help="runs of each course (default 1)")
    parser.add_argument("--warm-up", action="store_true",
                        help="run a 0.2 s course first (compiles the kernels), not counted")
    parser.add_argument("--skier", action="store_true",
                        help="also time seed 002's 13 s skier reference run")
    parser.add_argument("--python-steps", action="store_true",
                        help="also time both courses with the racer's Python reference steps")
    parser.add_argument("--gs", action="store_true",
                        help="also time the giant-slalom example, a course the racer finishes")
    parser.add_argument("--slalom13", action="store_true",
                        help="also time the 13 m example with 20 gates, a slalom it finishes")
    parser.add_argument("--slalom10", action="store_true",
                        help="also time the 10 m example (its own gains) with 20 gates")
    args = parser.parse_args(argv)
    cli = [sys.executable, "-m", "skisim"]
    variants = [("", cli)]
    if args.python_steps:
        variants.append((", Python steps", [sys.executable, "-c", PYTHON_STEPS]))
    print(f"load average before: {loadavg()}")
    with tempfile.TemporaryDirectory() as tmp:
        files = {}
        for name, gates, duration in (("slalom", True, DURATION), ("straight", False, DURATION),
                                      ("warm-up", True, 0.2)):
            files[name] = Path(tmp) / f"{name}.toml"
            files[name].write_text(course_toml(gates, duration))
        skier = [*cli, "turn", str(REPO / "examples" / "seed002_sequence.toml"), "--json"]
        if args.warm_up:
            timed([*cli, "course", str(files["warm-up"]), "--json"])
            if args.skier:
                timed([*skier, "--set", "scenario.duration=0.2"])
        print(f"20-gate slalom: {COUNT} gates {GATE_DISTANCE:g} m apart, offset {OFFSET:g} m, "
              f"finish at {slalom_length():.1f} m, race snow, 19 deg, dt {TIMESTEP:g} s")
        slalom, straight = [], []
        for _ in range(args.runs):
            for suffix, command in variants:
                for name, label in (("slalom", "slalom (20 gates)"),
                                    ("straight", "straight, no gates, same length")):
                    wall, cpu, summary = timed([*command, "course", str(files[name]), "--json"])
                    report(label + suffix, wall, cpu, summary)
                    if not suffix:
                        (slalom if name == "slalom" else straight).append((wall, summary))
        if args.gs:
            for _ in range(args.runs):
                wall, cpu, summary = timed([*cli, "course",
                                            str(REPO / "examples" / "course_gs_25m.toml"),
                                            "--json"])
                report("giant slalom (10 gates, examples/course_gs_25m.toml)", wall, cpu,
                       summary)
        examples = []                       # (label, wall, summary) of the Reid examples
        for chosen, distance, offset in ((args.slalom10, 10.0, 4.0),
                                         (args.slalom13, 13.0, 5.0)):
            if not chosen:
                continue
            step = math.sqrt(distance ** 2 - offset ** 2)
            example = f"course_reid_{distance:.0f}m.toml"
            for _ in range(args.runs):
                wall, cpu, summary = timed([
                    *cli, "course", str(REPO / "examples" / example), "--json",
                    "--set", f"course.rhythm.count={COUNT}",
                    "--set", f"course.finish_x={COUNT * step + 10.0:g}",
                    "--set", f"course.duration={DURATION:g}"])
                label = f"{distance:.0f} m slalom"
                report(f"{label} ({COUNT} gates, examples/{example})", wall, cpu, summary)
                examples.append((label, wall, summary))
        if args.skier:
            wall, cpu, summary = timed(skier)
            print(f"seed 002 skier, 13 s reference run: {wall:.2f} s wall, {cpu:.2f} s CPU; run "
                  f"phase {summary['run_s']:.2f} s for {summary['simulated_s']:.2f} s simulated "
                  f"= {summary['run_s'] / summary['simulated_s']:.2f} s wall per simulated s")
    for wall, summary in slalom:
        if summary.get("status") == "finished":
            verdict = "met" if wall < 20.0 else "not met"
            print(f"goal (20-gate slalom < 20 s wall): {verdict} ({wall:.2f} s)")
        else:
            ends = {s.get("status") for _, s in straight}
            stand_in = ("the straight course of its length is the stand-in"
                        if ends == {"finished"} else "the straight course ended "
                        f"{', '.join(sorted(ends))} too: compare wall s per simulated s")
            print("goal (20-gate slalom < 20 s wall): not measurable, the slalom ended "
                  f"{summary.get('status')}; {stand_in}")
    for label, wall, summary in examples:
        if summary.get("status") == "finished":
            verdict = "met" if wall < 20.0 else "not met"
            print(f"goal (20-gate slalom < 20 s wall), the {label}: {verdict} "
                  f"({wall:.2f} s wall, {summary['course_time_s']:.2f} s simulated)")
        else:
            print(f"goal, the {label}: not measurable, it ended {summary.get('status')}")
    for wall, summary in straight:
        if summary.get("status") == "finished":
            verdict = "under" if wall < 20.0 else "over"
            print(f"stand-in (straight, {summary['course_time_s']:.2f} s simulated): "
                  f"{wall:.2f} s wall, {verdict} 20 s")
    print(f"load average after: {loadavg()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
