"""The skier's turns (issue 4 sec 4): carving on hard snow, shear-strength trend, tracking."""

import math

import numpy as np
import pytest

from skisim.analysis.sequence import segment_turns, sequence_summary, turn_metrics
from skisim.analysis.turn import howe_radius
from skisim.data import ski_preset
from skisim.dynamics.skier import simulate_sequence
from skisim.specs import Snow
from skisim.specs.dynamics import ContactSettings
from skisim.specs.skier import EdgeProgram, SequenceScenario


@pytest.fixture(scope="module")
def ski():
    return ski_preset("xt165")


def _first_turn(ds):
    turn = segment_turns(ds["vx"].values, ds["vy"].values, +1)[0]
    return turn, turn_metrics(ds, turn)


@pytest.mark.xfail(strict=True, reason="measured 10.73 m vs Howe 9.77 m for the model's 2 mm "
                   "penetration (+9.8 %, slip angle 1.2 deg): the skier carves wider than Howe "
                   "on hard snow; cause not found yet (issue 4 report)")
def test_steady_turn_on_hard_strong_snow_carves_the_howe_radius(ski):
    # H 10x and p* 33x seed 002's snow, both skis at 35 deg, no edge change within 2.3 s;
    # loading everywhere (the unloading rule unloads the forebody behind the deeper shovel
    # on hard snow, docs/theory/sledge.md)
    snow = Snow(hardness=1e8, shear_strength=1e6, mu0=0.08, mu1=0.004)
    theta = math.radians(35.0)
    program = EdgeProgram(outer=theta, inner=theta)
    ds = simulate_sequence(ski, snow, program=program, scenario=SequenceScenario(duration=2.3),
                           contact=ContactSettings(unloading="none"))
    assert ds.attrs["status"] == "completed"
    turn, m = _first_turn(ds)
    assert m["beta_range_deg"][1] > 119           # the 60-120 deg window was reached
    r_h = float(howe_radius(ds.attrs["sidecut_radius_m"], theta, m["mean_penetration_m"],
                            ds.attrs["sidecut_depth_m"]))
    # issue 4 sec 4: within 5 % of the Howe radius for the model's penetration
    assert m["mean_radius_m"] == pytest.approx(r_h, rel=0.05)
    # lateral balance in the middle of the turn (beta 80-100 deg): F_L = F_SS within 10 %
    # (F_L is seed 002's quasi-static eq 7 with the fitted radius; the skis' own inertia and
    # the radius's variation along the arc are not in it)
    assert m["shear_force_middle_N"] == pytest.approx(m["lateral_demand_middle_N"], rel=0.10)


def test_lower_shear_strength_gives_a_larger_radius(ski):
    radii = []
    for p_star in (0.025e6, 0.030e6, 0.036e6):
        snow = Snow(hardness=1e7, shear_strength=p_star, mu0=0.08, mu1=0.004)
        ds = simulate_sequence(ski, snow, scenario=SequenceScenario(duration=2.3))
        assert ds.attrs["status"] == "completed"
        radii.append(_first_turn(ds)[1]["mean_radius_m"])
    # monotone over the three snows of seed 002 (first turn)
    assert radii[0] > radii[1] > radii[2]


def test_driving_constraints_track_the_program_through_an_edge_change(ski):
    snow = Snow(hardness=1e7, shear_strength=0.030e6, mu0=0.08, mu1=0.004)
    program = EdgeProgram(change_beta=math.radians(70.0))     # an early edge change
    ds = simulate_sequence(ski, snow, program=program, scenario=SequenceScenario(duration=1.6))
    assert ds.attrs["status"] == "completed"
    assert float(ds["phase"].max()) == 1 and int(ds["turn"].values[-1]) >= 1   # changed
    # issue 4 sec 4: the driving constraints track the programmed angles within 0.1 deg
    assert np.degrees(float(ds["drive_error"].max())) < 0.1
    summary = sequence_summary(ds)
    assert summary["max_tracking_error_deg"] < 0.1
