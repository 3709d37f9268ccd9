"""What a rhythmic slalom asks of the racer's body (skisim.control.course.rhythm_demand),
checked against the balance it solves, an independent arc length and its limits."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from skisim.control.course import fastest_edge_change_time, leg_length, rhythm_demand
from skisim.specs import GRAVITY
from skisim.specs.course import RacerControl

ALPHA = math.radians(19.0)
G_N = GRAVITY * math.cos(ALPHA)
C = RacerControl()


def _legs(lean):
    return float(leg_length(lean, C.max_leg_length, C.transition_height))


@settings(max_examples=40, deadline=None)
@given(d=st.floats(8.0, 30.0), w_frac=st.floats(0.05, 0.6), v=st.floats(6.0, 20.0),
       clearance=st.floats(0.0, 0.6))
def test_the_apex_balances_and_the_feet_pass_the_pole(d, w_frac, v, clearance):
    w = w_frac * d
    r = rhythm_demand(d, w, v, C, ALPHA, clearance)
    lean, Y, D = r["lean"], r["com_amplitude"], r["step"]
    assert D == pytest.approx(math.sqrt(d * d - w * w), rel=1e-12)
    # the feet, L sin(lean) outside the CoM, run at the pole plus the clearance
    assert Y + _legs(lean) * math.sin(lean) == pytest.approx(0.5 * w + clearance, abs=1e-9)
    # the lean balances the sinusoid's apex curvature Y pi^2 / D^2 at v
    assert math.tan(lean) == pytest.approx(v * v * Y * math.pi ** 2 / (D * D * G_N),
                                           rel=1e-7, abs=1e-9)
    # the half period: the half wave's length by quadrature (not the elliptic integral)
    x = np.linspace(0.0, D, 20001)
    slope = Y * math.pi / D * np.sin(math.pi * x / D)
    length = np.trapezoid(np.sqrt(1.0 + slope ** 2), x)
    assert r["half_period"] == pytest.approx(length / v, rel=1e-7)


def test_a_straight_run_asks_for_no_lean():
    # no offset and no clearance: the fall line, the half period the step over the speed
    r = rhythm_demand(10.0, 0.0, 12.0, C, ALPHA)
    assert r["lean"] == 0.0 and r["com_amplitude"] == 0.0
    assert r["half_period"] == pytest.approx(10.0 / 12.0, rel=1e-12)


def test_small_offsets_give_the_linear_lean():
    # tan(lean) ~ lean and L sin(lean) ~ L lean: lean = v^2 pi^2 (w / 2) / (D^2 g_n + v^2
    # pi^2 L), L the legs' length upright
    d, w, v = 12.0, 0.02, 10.0
    r = rhythm_demand(d, w, v, C, ALPHA)
    D2 = d * d - w * w
    k = v * v * math.pi ** 2
    assert r["lean"] == pytest.approx(k * 0.5 * w / (D2 * G_N + k * _legs(0.0)), rel=1e-3)


def test_faster_asks_for_more_lean_in_less_time():
    rows = [rhythm_demand(13.0, 5.0, v, C, ALPHA, 0.2) for v in (9.0, 11.0, 13.0, 15.0)]
    leans = [r["lean"] for r in rows]
    halves = [r["half_period"] for r in rows]
    assert leans == sorted(leans) and len(set(leans)) == 4
    assert halves == sorted(halves, reverse=True)


def test_the_10_m_course_leaves_less_time_than_the_13_m_course():
    # the figures docs/validation/course.md sets against each other: at 11 m/s the 10 m / 4 m
    # course's half period exceeds the body's fastest roll-over from its lean by less than
    # the 13 m / 5 m course's does
    def margin(d, w, v):
        r = rhythm_demand(d, w, v, C, ALPHA, 0.2)
        return r["half_period"] - fastest_edge_change_time(r["lean"], v, C, ALPHA, 12.5)
    assert 0.0 < margin(10.0, 4.0, 11.0) < margin(13.0, 5.0, 11.0)


@pytest.mark.parametrize("args", [(5.0, 5.0, 10.0), (5.0, 6.0, 10.0), (10.0, 4.0, 0.0),
                                  (10.0, -1.0, 10.0)])
def test_impossible_courses_are_refused(args):
    with pytest.raises(ValueError, match="gate_distance > offset"):
        rhythm_demand(*args, C, ALPHA)
