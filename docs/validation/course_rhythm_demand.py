"""What a rhythmic slalom asks of the racer's body against what the body allows.

For each course and steady speed: the lean at the apex of a sinusoidal CoM path whose feet
pass each pole (``skisim.control.course.rhythm_demand``, clearance 0.2 m), the time from pole
to pole (the half period), the body's fastest roll-over from that lean at that speed
(``fastest_edge_change_time``, the xt165's sidecut radius 12.5 m), the difference (the time
the rhythm leaves beyond the roll-over), and the default reference lean's own roll-over from
that lean (``edge_change_time``). 19 deg slope, the default racer.

    python docs/validation/course_rhythm_demand.py       # the table in course.md, 2 s
"""

from __future__ import annotations

import math

from skisim.control.course import edge_change_time, fastest_edge_change_time, rhythm_demand
from skisim.specs.course import RacerControl

COURSES = ((10.0, 4.0), (10.0, 3.0), (13.0, 5.0))
SPEEDS = (10.0, 11.0, 12.0, 13.0)


def main() -> None:
    control, alpha, clearance, sidecut = RacerControl(), math.radians(19.0), 0.2, 12.5
    print("| course (pole to pole / offset) | speed | lean at the apex | half period | "
          "fastest roll-over | left beyond it | the default reference's roll-over |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for d, w in COURSES:
        for v in SPEEDS:
            r = rhythm_demand(d, w, v, control, alpha, clearance)
            fastest = fastest_edge_change_time(r["lean"], v, control, alpha, sidecut)
            ref = edge_change_time(r["lean"], control, alpha)
            print(f"| {d:g} m / {w:g} m | {v:g} m/s | {math.degrees(r['lean']):.1f} deg | "
                  f"{r['half_period']:.2f} s | {fastest:.2f} s | "
                  f"{r['half_period'] - fastest:.2f} s | {ref:.2f} s |")


if __name__ == "__main__":
    main()
