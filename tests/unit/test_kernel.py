"""The per-step contact kernel: numba vs numpy reference, closed forms, contact switching."""

import numpy as np
import pytest

from skisim.dynamics import kernel as kn
from skisim.snow import laws


def _params(rule=laws.UNLOADING_SEED002, smooth=1.0, damping=0.0, drag_body=-1):
    p = np.zeros(kn.N_PARAMS)
    p[kn.P_HARDNESS] = 1.0e7
    p[kn.P_SHEAR] = 3.0e4
    p[kn.P_MU0] = 0.08
    p[kn.P_MU1] = 0.004
    p[kn.P_F1] = 0.8
    p[kn.P_F2] = 0.9
    p[kn.P_RULE] = rule
    p[kn.P_V_SHEAR] = 0.02
    p[kn.P_V_FRICTION] = 0.01
    p[kn.P_DAMPING] = damping
    p[kn.P_SMOOTH] = smooth
    p[kn.P_DRAG_BODY] = drag_body
    p[kn.P_DRAG_AREA] = 0.5
    p[kn.P_AIR_DENSITY] = 1.2
    return p


def _layout(n_seg=5, n_sub=4, seg_len=0.1, n_ski=2):
    """Bodies 1..n_ski*n_seg are segments (body 0 = world); chains along each ski."""
    rows_i, rows_f, start = [], [], [0]
    for ski in range(n_ski):
        for j in range(n_seg):
            b = 1 + ski * n_seg + j
            prev_b = b - 1 if j > 0 else -1
            next_b = b + 1 if j < n_seg - 1 else -1
            for m in range(n_sub):
                s = (m + 0.5) / n_sub * seg_len - seg_len / 2
                xi = j * seg_len + s + seg_len / 2
                rows_i.append((b, prev_b, next_b))
                rows_f.append((s, seg_len, seg_len / n_sub, 0.05 + 0.01 * np.cos(6 * xi),
                               -0.06 * np.sin(6 * xi), xi))
        start.append(len(rows_i))
    return (np.array(rows_i, dtype=np.int64), np.array(rows_f), np.array(start, dtype=np.int64),
            1 + n_ski * n_seg)


def _random_rotation(rng, roll_scale=0.6):
    from scipy.spatial.transform import Rotation
    angles = rng.normal(size=3) * np.array([0.1, 0.05, roll_scale])
    return Rotation.from_euler("zyx", angles).as_matrix()


def _random_state(rng, nbody, depth_scale=0.01):
    xpos = np.zeros((nbody, 3))
    xpos[:, 0] = np.arange(nbody) * 0.1
    xpos[:, 2] = rng.normal(scale=depth_scale, size=nbody)
    xmat = np.stack([_random_rotation(rng).ravel() for _ in range(nbody)])
    xipos = xpos + rng.normal(scale=0.005, size=(nbody, 3))
    cvel = rng.normal(size=(nbody, 6)) * np.array([0.5, 0.5, 0.5, 2.0, 0.05, 0.05])
    subtree_com = rng.normal(scale=0.3, size=(nbody, 3))
    rootid = np.ones(nbody, dtype=np.int32)
    rootid[0] = 0
    return xpos, xmat, xipos, cvel, subtree_com, rootid


@pytest.mark.parametrize("rule", [laws.UNLOADING_NONE, laws.UNLOADING_SEED002,
                                  laws.UNLOADING_SEED001])
@pytest.mark.parametrize("smooth", [0.0, 1.0])
@pytest.mark.parametrize("shear_unload", [0.0, 1.0])
def test_numba_matches_numpy_reference_on_random_states(rule, smooth, shear_unload):
    rng = np.random.default_rng(1234 + rule + int(10 * smooth))
    sub_int, sub_float, start, nbody = _layout()
    params = _params(rule, smooth, damping=5.0, drag_body=3)
    params[kn.P_SHEAR_UNLOAD] = shear_unload
    for _ in range(20):
        state = _random_state(rng, nbody)
        ref_xfrc, ref_out = kn.contact_forces_reference(*state, sub_int, sub_float, start, params)
        xfrc = np.full((nbody, 6), 7.0)   # rows not owned by the kernel keep their value
        out = np.zeros((sub_int.shape[0], kn.N_OUT))
        kn.contact_forces_numba(*state, sub_int, sub_float, start, params, xfrc, out)
        owned = np.unique(np.r_[sub_int[:, 0], 3])
        assert np.all(xfrc[0] == 7.0)
        # 1e-10 relative (issue 3 sec 5), scaled by the largest entry so that cancelling
        # sums near zero are not judged relative to themselves
        scale = np.abs(ref_xfrc[owned]).max()
        assert scale > 0
        np.testing.assert_allclose(xfrc[owned], ref_xfrc[owned], rtol=1e-10, atol=1e-10 * scale)
        for col in range(kn.N_OUT):
            sc = max(np.abs(ref_out[:, col]).max(), 1e-30)
            np.testing.assert_allclose(out[:, col], ref_out[:, col], rtol=1e-10,
                                       atol=1e-10 * sc)
        assert np.any(ref_out[:, kn.O_NORMAL] > 0)


def _straight_edged_ski(edge_angle, edge_depth, half_width=0.04, n_seg=6, n_sub=8,
                        seg_len=0.2):
    """One straight rigid-flat ski lying along x, rolled onto its left edge."""
    sub_int, sub_float, start, nbody = _layout(n_seg, n_sub, seg_len, n_ski=1)
    sub_float[:, 3] = half_width
    sub_float[:, 4] = 0.0
    c, s = np.cos(edge_angle), np.sin(edge_angle)
    rot = np.array([[1, 0, 0], [0, c, s], [0, -s, c]])       # y axis tilted down by theta
    xpos = np.zeros((nbody, 3))
    xpos[1:, 0] = (np.arange(n_seg) + 0.5) * seg_len
    xpos[1:, 2] = half_width * s - edge_depth                  # left edge at z = -e
    xmat = np.tile(rot.ravel(), (nbody, 1))
    xipos = xpos.copy()
    cvel = np.zeros((nbody, 6))
    rootid = np.ones(nbody, dtype=np.int32)
    return (xpos, xmat, xipos, cvel, xpos.copy(), rootid), (sub_int, sub_float, start)


@pytest.mark.parametrize("theta_deg", [15.0, 35.0, 55.0])
def test_uniformly_loaded_edged_ski_penetrates_as_closed_form(theta_deg):
    theta = np.radians(theta_deg)
    q = 600.0          # N/m: 750 N on 1.2 m of edge, a sledge ski's share
    H = 1.0e7
    e = laws.wedge_penetration(q, theta, H)
    state, layout = _straight_edged_ski(theta, e)
    params = _params(laws.UNLOADING_SEED002)
    _, out = kn.contact_forces_reference(*state, *layout, params)
    line_load = out[:, kn.O_NORMAL] / layout[1][:, 2]
    # exact geometry of the wedge: only rounding error
    np.testing.assert_allclose(line_load, q, rtol=1e-12)
    np.testing.assert_allclose(out[:, kn.O_DEPTH], e, rtol=1e-12)


def test_forces_vanish_out_of_contact():
    state, layout = _straight_edged_ski(np.radians(35), -0.001)   # edge 1 mm above the snow
    state[3][:] = np.random.default_rng(0).normal(size=state[3].shape)   # moving
    xfrc, out = kn.contact_forces_reference(*state, *layout, _params())
    assert np.all(xfrc == 0.0)
    assert np.all(out[:, kn.O_NORMAL] == 0.0) and np.all(out[:, kn.O_LATERAL] == 0.0)


def test_flat_ski_uses_whole_width_trapezoid_without_division_by_zero():
    depth = 0.002
    state, layout = _straight_edged_ski(0.0, depth)
    with np.errstate(all="raise"):
        xfrc, out = kn.contact_forces_reference(*state, *layout, _params())
    width = 2 * 0.04
    np.testing.assert_allclose(out[:, kn.O_NORMAL] / layout[1][:, 2], 1.0e7 * width * depth,
                               rtol=1e-12)
    assert np.all(np.isfinite(xfrc))
    # tiny roll: continuous with the flat value (trapezoid, both edges still in)
    state2, _ = _straight_edged_ski(1e-9, depth)
    _, out2 = kn.contact_forces_reference(*state2, *layout, _params())
    np.testing.assert_allclose(out2[:, kn.O_NORMAL], out[:, kn.O_NORMAL], rtol=1e-6)


def test_unloading_engages_behind_a_deeper_front():
    state, layout = _straight_edged_ski(np.radians(35), 0.004)
    sub_int, sub_float, start = layout
    xpos = state[0]
    # pitch the ski nose-down: the front is deeper than the rear
    nseg = xpos.shape[0] - 1
    xpos[1:, 2] -= np.linspace(0.0, 0.002, nseg)
    for rule, expect_rear in [(laws.UNLOADING_NONE, 1.0), (laws.UNLOADING_SEED001, 0.0),
                              (laws.UNLOADING_SEED002, 0.0)]:
        _, out = kn.contact_forces_reference(*state, *layout, _params(rule))
        factor = out[:, kn.O_UNLOAD]
        # the frontmost sub-segment is always loading
        assert factor[-1] == 1.0
        # far behind (depth ratio well below f1 = 0.8) the force is switched off
        assert factor[0] == expect_rear
        if rule == laws.UNLOADING_NONE:
            continue
        assert np.all(out[:-1, kn.O_NORMAL][factor[:-1] == 0] == 0.0)
    # nose-up: every part is at least as deep as its front -> loading everywhere
    xpos[1:, 2] += 2 * np.linspace(0.0, 0.002, nseg)
    _, out = kn.contact_forces_reference(*state, *layout, _params())
    assert np.all(out[:, kn.O_UNLOAD] == 1.0)


def test_shear_resists_only_motion_into_the_snow():
    theta = np.radians(35)
    state, layout = _straight_edged_ski(theta, 0.004)
    cvel = state[3]
    params = _params()
    cvel[:, 4] = -0.5      # sliding to the right (outward, away from the low left edge)
    xfrc, out = kn.contact_forces_reference(*state, *layout, params)
    L = layout[1][:, 2]
    np.testing.assert_allclose(out[:, kn.O_LATERAL], -3.0e4 * 0.004 * L, rtol=1e-12)
    assert np.all(xfrc[1:, 1] > 0)       # reaction pushes to the left (+y)
    cvel[:, 4] = +0.5      # sliding to the left: nothing resists (right edge out of the snow)
    _, out = kn.contact_forces_reference(*state, *layout, params)
    assert np.all(out[:, kn.O_LATERAL] == 0.0)


def test_shear_follows_the_unloading_factor_only_when_asked():
    # a deep front and a shallower rear: the rear is unloaded (factor 0 below f1 = 0.8)
    rng = np.random.default_rng(7)
    sub_int, sub_float, start, nbody = _layout(n_ski=1)
    params = _params(laws.UNLOADING_SEED002, 1.0)
    lateral = {}
    for flag in (0.0, 1.0):
        params[kn.P_SHEAR_UNLOAD] = flag
        _, out = kn.contact_forces_reference(*_random_state(rng, nbody), sub_int, sub_float,
                                             start, params)
        rng = np.random.default_rng(7)
        lateral[flag] = out
    unloaded = (lateral[0.0][:, kn.O_UNLOAD] == 0.0) & (lateral[0.0][:, kn.O_DEPTH] > 0)
    assert unloaded.any()
    assert np.any(lateral[0.0][unloaded, kn.O_LATERAL] != 0.0)      # seed 002 as written
    assert np.all(lateral[1.0][unloaded, kn.O_LATERAL] == 0.0)      # follows the groove
    loaded = lateral[0.0][:, kn.O_UNLOAD] == 1.0
    np.testing.assert_array_equal(lateral[1.0][loaded, kn.O_LATERAL],
                                  lateral[0.0][loaded, kn.O_LATERAL])
