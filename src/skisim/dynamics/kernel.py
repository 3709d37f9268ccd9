"""The per-step snow-contact kernel: MuJoCo state in, ``xfrc_applied`` out.

Two implementations of the same law (``docs/theory/snow_contact.md``):

* :func:`contact_forces_reference` — plain numpy, vectorised over sub-segments, built from the
  force laws of :mod:`skisim.snow`. Readable; the reference the fast kernel is tested against.
* :func:`contact_forces_numba` — one ``numba.njit`` call per time step, reading ``xpos``,
  ``xmat``, ``xipos``, ``cvel``, ``subtree_com`` and writing the body wrenches in place. Its
  geometry and force passes run as short loops over a structure-of-arrays work array
  (``scratch``, the ``S_*`` rows) that LLVM vectorises (22 -> 13 us for the sledge's 608
  sub-segments; only the tip-to-tail frontal-maximum scan, the gathers and the sums into
  the bodies stay scalar).

Layout of the static data (built once by :mod:`skisim.dynamics.model`):

``sub_int`` (K, 3) int64
    MuJoCo body id of the sub-segment's segment; body id of the previous and next segment along
    the ski (towards the tail / tip), -1 at the ends.
``sub_float`` (K, 6) float64
    Offset ``s`` of the sub-segment centre from the segment origin along the segment's x axis;
    segment length; sub-segment length L; half width w; dw/dxi; xi of the sub-segment centre.
``ski_start`` (n_ski + 1,) int64
    Sub-segments of ski i are ``ski_start[i]:ski_start[i+1]``, ordered from tail to tip.
``params`` (N_PARAMS,) float64
    See the ``P_*`` indices below.

Per sub-segment diagnostics are written to ``out`` (K, N_OUT), see the ``O_*`` indices.
"""

from __future__ import annotations

import math

import numpy as np

from .._numba import njit_cached
from ..snow import laws

# ------------------------------------------------------------------ parameter vector indices
P_HARDNESS, P_SHEAR, P_MU0, P_MU1, P_F1, P_F2, P_RULE, P_V_SHEAR, P_V_FRICTION, \
    P_DAMPING, P_SMOOTH, P_DRAG_BODY, P_DRAG_AREA, P_AIR_DENSITY, P_SHEAR_UNLOAD, \
    P_SKIP_DIAGNOSTICS = range(16)
N_PARAMS = 16

# ------------------------------------------------------------------ output column indices
O_DEPTH, O_NORMAL, O_LATERAL, O_SHEAR_USE, O_UNLOAD, O_LAT_VEL, O_FRICTION, O_EDGE_SINE = range(8)
N_OUT = 8


def edge_angle_of_sine(edge_sine):
    """Edge angle in the toolkit's sign (+ = right edge down, ``docs/theory/dynamics.md``) of
    the kernel's ``O_EDGE_SINE`` output, which is the sine of the roll the other way round
    (minus the transverse axis' z component: the sign the kernel's compiled code was written
    in; flipping it there would change the fastmath code and the trajectories' last bits). [rad]
    """
    return -np.arcsin(np.clip(edge_sine, -1.0, 1.0))

# work array ``scratch`` (N_SCRATCH, K), rows (structure of arrays, so that the geometry loops
# vectorise): force point (3), displaced area, edge depths d_L, d_R, unnormalised edge tangent
# (x, y), edge depth, edge sine, eta_c; the gathered segment frames; the smoothed transverse
# axis and its derivative; the static per-sub-segment data, filled on the first call
S_PX, S_PY, S_PZ, S_AREA, S_DL, S_DR, S_TX, S_TY, S_DEPTH, S_SINE, S_ETA = range(11)
S_FRAME = 11            # 12 rows: e_x (3), y (3), y of the blending neighbour (3), origin (3)
S_AXIS = 23             # 5 rows: smoothed y (3), dy/dxi (x, y)
S_STATIC = 28           # 5 rows: s, blend weight, +-1/seg_len, half width, dw/dxi
S_OTHER = 33            # blending neighbour's body id (the segment's own when none)
S_READY = 34            # [S_READY, 0] = 1 once the static rows are filled
S_LENGTH = 35           # sub-segment length L (static)
# pass 2: unloading factor, velocity of the force point (3), unit edge tangent (2), normal
# force, lateral force, friction force, shear utilisation, lateral velocity, force (x, y)
S_FACTOR, S_VX, S_VY, S_VZ, S_UX, S_UY, S_FP, S_FLAT, S_FF, S_USE, S_VLAT, S_FX, S_FY = \
    range(36, 49)
S_FRONTAL = 49          # deepest edge penetration among the sub-segments ahead
N_SCRATCH = 50
OUTPUT_NAMES = ("penetration", "normal_force", "lateral_force", "shear_utilisation",
                "unloading_factor", "lateral_velocity", "friction_force", "local_edge_sine")


def _axes(xmat, body):
    m = xmat[body].reshape(3, 3)
    return m[:, 0], m[:, 1], m[:, 2]


def contact_forces_reference(xpos, xmat, xipos, cvel, subtree_com, body_rootid,
                             sub_int, sub_float, ski_start, params, geometry=None):
    """Snow contact forces on all sub-segments: the numpy reference.

    Parameters
    ----------
    xpos, xmat, xipos, cvel, subtree_com : arrays
        MuJoCo's ``MjData`` fields of the same names (world frame = slope frame, z normal to
        the snow surface, snow surface at z = 0). [m], [-], [m], [rad/s, m/s], [m]
    body_rootid : array of int
        ``MjModel.body_rootid``.
    sub_int, sub_float, ski_start, params : arrays
        Static layout and parameters (module docstring).
    geometry : dict, optional
        Filled with the per sub-segment edge depths ``depth_left``, ``depth_right`` [m], the
        lateral velocity ``v_lat`` [m/s], the rightward in-plane normal ``n_right`` (K, 3)
        [-] and the force point ``point`` (K, 3) [m] (what :func:`groove_shear_reference`
        needs).

    Returns
    -------
    xfrc : array (nbody, 6)
        Force [N] and torque about each body's centre of mass [N m], only rows of bodies that
        carry sub-segments (and the drag body) are non-zero.
    out : array (K, N_OUT)
        Per sub-segment diagnostics (module docstring).
    """
    body = sub_int[:, 0]
    prev_body = sub_int[:, 1]
    next_body = sub_int[:, 2]
    s = sub_float[:, 0]
    seg_len = sub_float[:, 1]
    L = sub_float[:, 2]
    hw = sub_float[:, 3]
    dhw = sub_float[:, 4]
    K = body.size
    R = xmat[body].reshape(K, 3, 3)
    ex, ey, ez = R[:, :, 0], R[:, :, 1], R[:, :, 2]
    centre = xpos[body] + ex * s[:, None]

    smooth = params[P_SMOOTH] > 0.5
    a = s / seg_len
    y = ey.copy()
    z = ez.copy()
    dy = np.zeros_like(ey)
    if smooth:
        Rn = xmat[np.maximum(next_body, 0)].reshape(K, 3, 3)
        Rp = xmat[np.maximum(prev_body, 0)].reshape(K, 3, 3)
        fwd = (a > 0) & (next_body >= 0)
        back = (a < 0) & (prev_body >= 0)
        wgt = np.abs(a)[:, None]
        y = np.where(fwd[:, None], (1 - wgt) * ey + wgt * Rn[:, :, 1], y)
        z = np.where(fwd[:, None], (1 - wgt) * ez + wgt * Rn[:, :, 2], z)
        dy = np.where(fwd[:, None], (Rn[:, :, 1] - ey) / seg_len[:, None], dy)
        y = np.where(back[:, None], (1 - wgt) * ey + wgt * Rp[:, :, 1], y)
        z = np.where(back[:, None], (1 - wgt) * ez + wgt * Rp[:, :, 2], z)
        dy = np.where(back[:, None], (ey - Rp[:, :, 1]) / seg_len[:, None], dy)
        ny = np.linalg.norm(y, axis=1, keepdims=True)
        y = y / ny
        dy = dy / ny
    depth_left = -(centre[:, 2] + hw * y[:, 2])
    depth_right = -(centre[:, 2] - hw * y[:, 2])
    cos_theta = np.sqrt(np.maximum(0.0, 1.0 - y[:, 2] ** 2))
    area, eta_c = laws.penetrated_cross_section(depth_right, depth_left, hw, cos_theta)
    depth = np.maximum(np.maximum(depth_left, depth_right), 0.0)

    # frontal maximum of the edge penetration (seed 002 eq 2), per ski, tail -> tip ordering
    frontal = np.zeros(K)
    for i in range(ski_start.size - 1):
        lo, hi = ski_start[i], ski_start[i + 1]
        d = depth[lo:hi]
        fm = np.maximum.accumulate(d[::-1])[::-1]          # max over j >= k
        frontal[lo:hi - 1] = fm[1:]                         # max over j > k
        frontal[hi - 1] = 0.0
    factor = laws.unloading_factor(depth, frontal, params[P_F1], params[P_F2],
                                   int(params[P_RULE]))

    point = centre + eta_c[:, None] * y
    root = body_rootid[body]
    omega = cvel[body, 0:3]
    vel = cvel[body, 3:6] + np.cross(omega, point - subtree_com[root])
    rate = -vel[:, 2]
    Fp = laws.penetration_force(area, L, params[P_HARDNESS], factor, rate, params[P_DAMPING])
    Fp = np.where(area > 0, Fp, 0.0)

    # direction of the line of centroids of the displaced snow, c(xi) + eta_c(xi) y(xi), with
    # d eta_c / d xi ~ (eta_c / w) dw/dxi: the cutting edge's sidecut direction for an edged ski,
    # the centre line for a flat one
    frac = (eta_c / hw)[:, None]
    tangent = ex + frac * dhw[:, None] * y + eta_c[:, None] * dy
    th = tangent.copy()
    th[:, 2] = 0.0
    th /= np.linalg.norm(th, axis=1, keepdims=True)
    n_right = np.stack([th[:, 1], -th[:, 0], np.zeros(K)], axis=1)
    v_lat = np.einsum("ij,ij->i", vel, n_right)
    v_tan = np.einsum("ij,ij->i", vel, th)
    ramp_right = laws.shear_ramp(v_lat, params[P_V_SHEAR])
    ramp_left = laws.shear_ramp(-v_lat, params[P_V_SHEAR])
    cap_right = laws.shear_force_magnitude(np.maximum(depth_left, 0.0), L, params[P_SHEAR])
    cap_left = laws.shear_force_magnitude(np.maximum(depth_right, 0.0), L, params[P_SHEAR])
    if params[P_SHEAR_UNLOAD] > 0.5:          # the shear follows the unloading factor too
        cap_right = cap_right * factor
        cap_left = cap_left * factor
    F_lat = -cap_right * ramp_right + cap_left * ramp_left     # along n_right
    use = np.where(v_lat > 0, np.where(cap_right > 0, ramp_right, 0.0),
                   np.where(cap_left > 0, ramp_left, 0.0))
    speed = np.hypot(vel[:, 0], vel[:, 1])
    mu = laws.friction_coefficient(speed, params[P_MU0], params[P_MU1])
    F_fric = -mu * Fp * v_tan / np.sqrt(v_tan**2 + params[P_V_FRICTION] ** 2)

    if geometry is not None:
        geometry.update(depth_left=depth_left, depth_right=depth_right, v_lat=v_lat,
                        n_right=n_right, point=point)
    force = F_lat[:, None] * n_right + F_fric[:, None] * th
    force[:, 2] += Fp
    torque = np.cross(point - xipos[body], force)
    nbody = xpos.shape[0]
    xfrc = np.zeros((nbody, 6))
    np.add.at(xfrc[:, 0:3], body, force)
    np.add.at(xfrc[:, 3:6], body, torque)

    drag_body = int(params[P_DRAG_BODY])
    if drag_body >= 0:
        r = xipos[drag_body] - subtree_com[body_rootid[drag_body]]
        v = cvel[drag_body, 3:6] + np.cross(cvel[drag_body, 0:3], r)
        xfrc[drag_body, 0:3] += laws.air_drag(v, params[P_DRAG_AREA], params[P_AIR_DENSITY])

    out = np.zeros((K, N_OUT))
    out[:, O_DEPTH] = depth
    out[:, O_NORMAL] = Fp
    out[:, O_LATERAL] = F_lat
    out[:, O_SHEAR_USE] = use
    out[:, O_UNLOAD] = factor
    in_snow = (depth_left > 0) | (depth_right > 0)
    out[:, O_LAT_VEL] = np.where(in_snow, v_lat, 0.0)
    out[:, O_FRICTION] = F_fric
    out[:, O_EDGE_SINE] = -y[:, 2]
    return xfrc, out


# the kernel's loops, compiled by _make_kernel_loops() into these module globals: the kernel
# refers to them as globals, not closure variables, which is what lets numba cache it on disk
_fill_statics = None
_gather_frames = None
_smoothed_axis = None
_cross_section = None
_force_point = None
_edge_tangent = None
_frontal_maximum = None
_unloading = None
_body_point_velocity = None
_point_velocity = None
_normal_force = None
_unit_tangent = None
_shear = None
_friction = None
_accumulate = None
_diagnostics = None


def _make_kernel_loops(numba) -> dict:
    fm = dict(cache=True, fastmath=True, boundscheck=False, error_model="numpy")

    @numba.njit(**fm)
    def _fill_statics(sub_int, sub_float, smooth, scratch):
        for k in range(sub_int.shape[0]):
            b = sub_int[k, 0]
            s = sub_float[k, 0]
            seg_len = sub_float[k, 1]
            a = s / seg_len
            other = -1
            sign = 1.0
            if smooth:
                if a > 0 and sub_int[k, 2] >= 0:
                    other = sub_int[k, 2]
                elif a < 0 and sub_int[k, 1] >= 0:
                    other = sub_int[k, 1]
                    sign = -1.0                  # dy = (y - y_prev) / seg_len
            scratch[S_STATIC, k] = s
            scratch[S_STATIC + 1, k] = abs(a) if other >= 0 else 0.0
            scratch[S_STATIC + 2, k] = sign / seg_len if other >= 0 else 0.0
            scratch[S_STATIC + 3, k] = sub_float[k, 3]
            scratch[S_STATIC + 4, k] = sub_float[k, 4]
            scratch[S_OTHER, k] = other if other >= 0 else b
            scratch[S_LENGTH, k] = sub_float[k, 2]
        scratch[S_READY, 0] = 1.0

    @numba.njit(**fm)
    def _gather_frames(xpos, xmat, sub_int, scratch):
        for k in range(sub_int.shape[0]):
            b = sub_int[k, 0]
            o = int(scratch[S_OTHER, k])
            scratch[S_FRAME, k] = xmat[b, 0]
            scratch[S_FRAME + 1, k] = xmat[b, 3]
            scratch[S_FRAME + 2, k] = xmat[b, 6]
            scratch[S_FRAME + 3, k] = xmat[b, 1]
            scratch[S_FRAME + 4, k] = xmat[b, 4]
            scratch[S_FRAME + 5, k] = xmat[b, 7]
            scratch[S_FRAME + 6, k] = xmat[o, 1]
            scratch[S_FRAME + 7, k] = xmat[o, 4]
            scratch[S_FRAME + 8, k] = xmat[o, 7]
            scratch[S_FRAME + 9, k] = xpos[b, 0]
            scratch[S_FRAME + 10, k] = xpos[b, 1]
            scratch[S_FRAME + 11, k] = xpos[b, 2]

    # the loops below each write few rows: with more output streams LLVM gives up on the
    # runtime alias checks and leaves the loop scalar (twice as slow)
    @numba.njit(**fm)
    def _smoothed_axis(w):
        # y blended linearly towards the neighbour's, normalised; dy/dxi of the blend
        for k in range(w.shape[1]):
            yx = w[S_FRAME + 3, k]
            yy = w[S_FRAME + 4, k]
            yz = w[S_FRAME + 5, k]
            ox = w[S_FRAME + 6, k] - yx
            oy = w[S_FRAME + 7, k] - yy
            oz = w[S_FRAME + 8, k] - yz
            blend = w[S_STATIC + 1, k]
            yx += blend * ox
            yy += blend * oy
            yz += blend * oz
            inv = 1.0 / np.sqrt(yx * yx + yy * yy + yz * yz)
            w[S_AXIS, k] = yx * inv
            w[S_AXIS + 1, k] = yy * inv
            w[S_AXIS + 2, k] = yz * inv
            w[S_AXIS + 3, k] = ox * w[S_STATIC + 2, k] * inv
            w[S_AXIS + 4, k] = oy * w[S_STATIC + 2, k] * inv

    @numba.njit(**fm)
    def _cross_section(w):
        # edge depths and the displaced cross-section (laws.penetrated_cross_section)
        for k in range(w.shape[1]):
            hw = w[S_STATIC + 3, k]
            yz = w[S_AXIS + 2, k]
            cz = w[S_FRAME + 11, k] + w[S_FRAME + 2, k] * w[S_STATIC, k]
            dL = -(cz + hw * yz)
            dR = -(cz - hw * yz)
            cos_t = np.sqrt(max(0.0, 1.0 - yz * yz))
            pR = max(dR, 0.0)
            pL = max(dL, 0.0)
            both = hw * (pR + pL)
            m_both = hw * hw * (pL - pR) / 3.0
            diff = dL - dR
            inv = 1.0 / (diff if diff != 0.0 else 1.0)
            lw = 2.0 * hw * pL * inv          # wetted width, left edge down
            i_l = 0.5 * pL * lw
            m_l = i_l * (hw - lw / 3.0)
            lr = -2.0 * hw * pR * inv         # wetted width, right edge down
            i_r = 0.5 * pR * lr
            m_r = i_r * (-hw + lr / 3.0)
            wet_both = (dR >= 0.0) & (dL >= 0.0)
            wet_l = (dL > 0.0) & (dR < 0.0)
            wet_r = (dR > 0.0) & (dL < 0.0)
            integral = both if wet_both else (i_l if wet_l else (i_r if wet_r else 0.0))
            moment = m_both if wet_both else (m_l if wet_l else (m_r if wet_r else 0.0))
            w[S_AREA, k] = cos_t * integral
            w[S_DL, k] = dL
            w[S_DR, k] = dR
            w[S_ETA, k] = moment / (integral if integral > 0 else 1.0)

    @numba.njit(**fm)
    def _force_point(w):
        # centroid of the displaced snow: c + eta_c y
        for k in range(w.shape[1]):
            eta = w[S_ETA, k]
            s = w[S_STATIC, k]
            w[S_PX, k] = w[S_FRAME + 9, k] + w[S_FRAME, k] * s + eta * w[S_AXIS, k]
            w[S_PY, k] = w[S_FRAME + 10, k] + w[S_FRAME + 1, k] * s + eta * w[S_AXIS + 1, k]
            w[S_PZ, k] = w[S_FRAME + 11, k] + w[S_FRAME + 2, k] * s + eta * w[S_AXIS + 2, k]

    @numba.njit(**fm)
    def _edge_tangent(w):
        # t = e_x + (eta_c / w) dw/dxi y + eta_c dy/dxi (in-plane part); depth; edge sine
        for k in range(w.shape[1]):
            eta = w[S_ETA, k]
            frac = eta / w[S_STATIC + 3, k] * w[S_STATIC + 4, k]
            w[S_TX, k] = w[S_FRAME, k] + frac * w[S_AXIS, k] + eta * w[S_AXIS + 3, k]
            w[S_TY, k] = w[S_FRAME + 1, k] + frac * w[S_AXIS + 1, k] + eta * w[S_AXIS + 4, k]
            w[S_SINE, k] = -w[S_AXIS + 2, k]
            w[S_DEPTH, k] = max(max(w[S_DL, k], w[S_DR, k]), 0.0)

    @numba.njit(**fm)
    def _frontal_maximum(ski_start, w):
        # e_max of seed 002 eq 2: the running maximum from the tip, over j ahead of k
        for i in range(ski_start.shape[0] - 1):
            frontal = 0.0
            for k in range(ski_start[i + 1] - 1, ski_start[i] - 1, -1):
                w[S_FRONTAL, k] = frontal
                frontal = max(frontal, w[S_DEPTH, k])

    @numba.njit(**fm)
    def _unloading(rule, f1, f2, w):
        # seed 002 eqs 3-4 (rule 1), seed 001 (rule 2: no force behind a deeper front), none
        inv = 1.0 / (f2 - f1)
        for k in range(w.shape[1]):
            depth = w[S_DEPTH, k]
            frontal = w[S_FRONTAL, k]
            ratio = depth / (frontal if frontal > 0.0 else 1.0)
            scaled = min(1.0, max(0.0, (ratio - f1) * inv))
            unloaded = 0.0 if rule == 2 else scaled
            w[S_FACTOR, k] = 1.0 if (rule == 0) | (depth >= frontal) else unloaded

    @numba.njit(**fm)
    def body_point_velocity(cvel, subtree_com, body_rootid, b, px, py, pz):
        # velocity of point p on body b: v + omega x (p - c), c the tree's mass centre
        root = body_rootid[b]
        rx = px - subtree_com[root, 0]
        ry = py - subtree_com[root, 1]
        rz = pz - subtree_com[root, 2]
        wx = cvel[b, 0]
        wy = cvel[b, 1]
        wz = cvel[b, 2]
        return (cvel[b, 3] + wy * rz - wz * ry, cvel[b, 4] + wz * rx - wx * rz,
                cvel[b, 5] + wx * ry - wy * rx)

    # a module global before the loops that call it are compiled (not a closure variable)
    globals()["_body_point_velocity"] = body_point_velocity

    @numba.njit(**fm)
    def _point_velocity(cvel, subtree_com, body_rootid, sub_int, w):
        # velocity of each sub-segment's force point
        for k in range(sub_int.shape[0]):
            vx, vy, vz = _body_point_velocity(cvel, subtree_com, body_rootid, sub_int[k, 0],
                                              w[S_PX, k], w[S_PY, k], w[S_PZ, k])
            w[S_VX, k] = vx
            w[S_VY, k] = vy
            w[S_VZ, k] = vz

    @numba.njit(**fm)
    def _normal_force(H, c_damp, w):
        # F_p = H L A f max(0, 1 + c de/dt) where the sub-segment is in the snow
        for k in range(w.shape[1]):
            wet = (w[S_DL, k] > 0.0) | (w[S_DR, k] > 0.0)
            area = w[S_AREA, k]
            fp = H * w[S_LENGTH, k] * area * w[S_FACTOR, k] * max(0.0, 1.0 - c_damp * w[S_VZ, k])
            w[S_FP, k] = fp if (wet & (area > 0.0)) else 0.0

    @numba.njit(**fm)
    def _unit_tangent(w):
        for k in range(w.shape[1]):
            tx = w[S_TX, k]
            ty = w[S_TY, k]
            inv = 1.0 / np.sqrt(tx * tx + ty * ty)
            w[S_UX, k] = tx * inv
            w[S_UY, k] = ty * inv

    @numba.njit(**fm)
    def _shear(pstar, inv_v_shear, shear_unload, w):
        # seed 002 eq 5 with the ramp: -p* d_L L r(v_l) + p* d_R L r(-v_l) along n = (t_y, -t_x)
        scale = 1.0 if not shear_unload else 0.0
        for k in range(w.shape[1]):
            dL = w[S_DL, k]
            dR = w[S_DR, k]
            wet = (dL > 0.0) | (dR > 0.0)
            v_lat = w[S_VX, k] * w[S_UY, k] - w[S_VY, k] * w[S_UX, k]
            ramp_r = min(1.0, max(0.0, v_lat * inv_v_shear))
            ramp_l = min(1.0, max(0.0, -v_lat * inv_v_shear))
            f = scale + (1.0 - scale) * w[S_FACTOR, k]
            cap_r = pstar * max(dL, 0.0) * w[S_LENGTH, k] * f
            cap_l = pstar * max(dR, 0.0) * w[S_LENGTH, k] * f
            use_r = ramp_r if cap_r > 0.0 else 0.0
            use_l = ramp_l if cap_l > 0.0 else 0.0
            use = use_r if v_lat > 0.0 else use_l
            w[S_FLAT, k] = (-cap_r * ramp_r + cap_l * ramp_l) if wet else 0.0
            w[S_USE, k] = use if wet else 0.0
            w[S_VLAT, k] = v_lat if wet else 0.0

    @numba.njit(**fm)
    def _friction(mu0, mu1, v_fric2, w):
        # F_f = -mu(v) F_p v_t / sqrt(v_t^2 + v_f^2) along t; the in-plane force
        for k in range(w.shape[1]):
            vx = w[S_VX, k]
            vy = w[S_VY, k]
            ux = w[S_UX, k]
            uy = w[S_UY, k]
            v_tan = vx * ux + vy * uy
            mu = mu0 + mu1 * np.sqrt(vx * vx + vy * vy)
            ff = -mu * w[S_FP, k] * v_tan / np.sqrt(v_tan * v_tan + v_fric2)
            w[S_FF, k] = ff
            w[S_FX, k] = w[S_FLAT, k] * uy + ff * ux
            w[S_FY, k] = -w[S_FLAT, k] * ux + ff * uy

    @numba.njit(**fm)
    def _accumulate(xipos, sub_int, w, xfrc):
        # forces and their moments about each body's mass centre, summed over the run of
        # consecutive sub-segments of each body in registers
        K = sub_int.shape[0]
        k = 0
        while k < K:
            b = sub_int[k, 0]
            cx = xipos[b, 0]
            cy = xipos[b, 1]
            cz = xipos[b, 2]
            sx = 0.0
            sy = 0.0
            sz = 0.0
            mx = 0.0
            my = 0.0
            mz = 0.0
            while k < K and sub_int[k, 0] == b:
                if w[S_DL, k] > 0.0 or w[S_DR, k] > 0.0:
                    fx = w[S_FX, k]
                    fy = w[S_FY, k]
                    fz = w[S_FP, k]
                    ax = w[S_PX, k] - cx
                    ay = w[S_PY, k] - cy
                    az = w[S_PZ, k] - cz
                    sx += fx
                    sy += fy
                    sz += fz
                    mx += ay * fz - az * fy
                    my += az * fx - ax * fz
                    mz += ax * fy - ay * fx
                k += 1
            xfrc[b, 0] += sx
            xfrc[b, 1] += sy
            xfrc[b, 2] += sz
            xfrc[b, 3] += mx
            xfrc[b, 4] += my
            xfrc[b, 5] += mz

    @numba.njit(**fm)
    def _diagnostics(w, out):
        for k in range(w.shape[1]):
            out[k, O_DEPTH] = w[S_DEPTH, k]
            out[k, O_NORMAL] = w[S_FP, k]
            out[k, O_LATERAL] = w[S_FLAT, k]
            out[k, O_SHEAR_USE] = w[S_USE, k]
            out[k, O_UNLOAD] = w[S_FACTOR, k]
            out[k, O_LAT_VEL] = w[S_VLAT, k]
            out[k, O_FRICTION] = w[S_FF, k]
            out[k, O_EDGE_SINE] = w[S_SINE, k]

    return {
        "_fill_statics": _fill_statics,
        "_gather_frames": _gather_frames,
        "_smoothed_axis": _smoothed_axis,
        "_cross_section": _cross_section,
        "_force_point": _force_point,
        "_edge_tangent": _edge_tangent,
        "_frontal_maximum": _frontal_maximum,
        "_unloading": _unloading,
        "_body_point_velocity": body_point_velocity,
        "_point_velocity": _point_velocity,
        "_normal_force": _normal_force,
        "_unit_tangent": _unit_tangent,
        "_shear": _shear,
        "_friction": _friction,
        "_accumulate": _accumulate,
        "_diagnostics": _diagnostics,
    }


def _make_numba_kernel():
    import numba

    if globals()["_accumulate"] is None:
        globals().update(_make_kernel_loops(numba))

    @numba.njit(cache=True, fastmath=True, boundscheck=False)
    def kernel(xpos, xmat, xipos, cvel, subtree_com, body_rootid, sub_int, sub_float,
               ski_start, params, xfrc, out, scratch):
        H = params[P_HARDNESS]
        pstar = params[P_SHEAR]
        mu0 = params[P_MU0]
        mu1 = params[P_MU1]
        f1 = params[P_F1]
        f2 = params[P_F2]
        rule = int(params[P_RULE])
        inv_v_shear = 1.0 / params[P_V_SHEAR]
        v_fric2 = params[P_V_FRICTION] ** 2
        c_damp = params[P_DAMPING]
        smooth = params[P_SMOOTH] > 0.5
        shear_unload = params[P_SHEAR_UNLOAD] > 0.5
        K = sub_int.shape[0]
        # zero the rows this kernel owns
        last = -1
        for k in range(K):             # the rows of one segment are consecutive
            b = sub_int[k, 0]
            if b != last:
                for j in range(6):
                    xfrc[b, j] = 0.0
                last = b
        drag_body = int(params[P_DRAG_BODY])
        if drag_body >= 0:
            for j in range(6):
                xfrc[drag_body, j] = 0.0
        if scratch[S_READY, 0] != 1.0:
            _fill_statics(sub_int, sub_float, smooth, scratch)
        # ---- pass 1: geometry and penetration, in loops over arrays that LLVM vectorises
        _gather_frames(xpos, xmat, sub_int, scratch)
        _smoothed_axis(scratch)
        _cross_section(scratch)
        _force_point(scratch)
        _edge_tangent(scratch)
        # ---- pass 2: unloading (frontal max, tip -> tail), then the forces
        _frontal_maximum(ski_start, scratch)
        _unloading(rule, f1, f2, scratch)
        _point_velocity(cvel, subtree_com, body_rootid, sub_int, scratch)
        _normal_force(H, c_damp, scratch)
        _unit_tangent(scratch)
        _shear(pstar, inv_v_shear, shear_unload, scratch)
        _friction(mu0, mu1, v_fric2, scratch)
        _accumulate(xipos, sub_int, scratch, xfrc)
        # the per-sub-segment diagnostics in `out` (the stepping loops skip them on the steps
        # after which nothing reads them)
        if params[P_SKIP_DIAGNOSTICS] < 0.5:
            _diagnostics(scratch, out)
        if drag_body >= 0:
            vx, vy, vz = _body_point_velocity(cvel, subtree_com, body_rootid, drag_body,
                                              xipos[drag_body, 0], xipos[drag_body, 1],
                                              xipos[drag_body, 2])
            v = np.sqrt(vx * vx + vy * vy + vz * vz)
            c = -0.5 * params[P_AIR_DENSITY] * params[P_DRAG_AREA] * v
            xfrc[drag_body, 0] += c * vx
            xfrc[drag_body, 1] += c * vy
            xfrc[drag_body, 2] += c * vz

    return kernel


def project_wrenches_reference(wrench, xipos, subtree_com, body_rootid, body_parentid,
                               dof_bodyid, cdof):
    """Generalised forces of body wrenches: Q = sum_b J_b^T (f_b, tau_b), the numpy reference.

    Parameters
    ----------
    wrench : array (nbody, 6)
        Force [N] at each body's mass centre ``xipos`` and torque [N m] (``xfrc_applied``'s
        convention).
    xipos, subtree_com, cdof : arrays
        ``MjData`` fields (after ``mj_step1``): mass centres [m], subtree mass centres [m] and
        the dofs' motion axes in the com-based frame of their tree ([rad], [m]).
    body_rootid, body_parentid, dof_bodyid : arrays of int
        ``MjModel`` fields.

    Returns
    -------
    array (nv,)
        Generalised force [N or N m].

    Notes
    -----
    For dof i of body B, with the axis cdof_i = (w_i, v_i) about the tree's point c,
    Q_i = sum over the bodies b in B's subtree of v_i . f_b + w_i . (tau_b + (xipos_b - c) x f_b):
    the transpose of MuJoCo's point Jacobian J = v_i + w_i x (p - c), as in ``mj_applyFT``.
    """
    nbody = wrench.shape[0]
    spatial = np.zeros((nbody, 6))
    c = subtree_com[body_rootid]
    spatial[:, 0:3] = wrench[:, 3:6] + np.cross(xipos - c, wrench[:, 0:3])
    spatial[:, 3:6] = wrench[:, 0:3]
    for b in range(nbody - 1, 0, -1):           # parents come before children
        parent = body_parentid[b]
        if parent > 0:
            spatial[parent] += spatial[b]
    return np.einsum("ij,ij->i", cdof, spatial[dof_bodyid])


def _make_numba_projection():
    import numba

    @numba.njit(cache=True, fastmath=True, boundscheck=False)
    def project(wrench, xipos, subtree_com, body_rootid, body_parentid, dof_bodyid, cdof,
                spatial, qfrc):
        nbody = wrench.shape[0]
        for b in range(nbody):
            r = body_rootid[b]
            rx = xipos[b, 0] - subtree_com[r, 0]
            ry = xipos[b, 1] - subtree_com[r, 1]
            rz = xipos[b, 2] - subtree_com[r, 2]
            fx = wrench[b, 0]
            fy = wrench[b, 1]
            fz = wrench[b, 2]
            spatial[b, 0] = wrench[b, 3] + ry * fz - rz * fy
            spatial[b, 1] = wrench[b, 4] + rz * fx - rx * fz
            spatial[b, 2] = wrench[b, 5] + rx * fy - ry * fx
            spatial[b, 3] = fx
            spatial[b, 4] = fy
            spatial[b, 5] = fz
        for b in range(nbody - 1, 0, -1):
            parent = body_parentid[b]
            if parent > 0:
                for j in range(6):
                    spatial[parent, j] += spatial[b, j]
        for i in range(qfrc.shape[0]):
            b = dof_bodyid[i]
            q = 0.0
            for j in range(6):
                q += cdof[i, j] * spatial[b, j]
            qfrc[i] = q

    return project


_NUMBA_KERNEL = None
_NUMBA_PROJECTION = None


def get_numba_projection():
    """The compiled :func:`project_wrenches_reference`: ``project(wrench, xipos, subtree_com,
    body_rootid, body_parentid, dof_bodyid, cdof, spatial, qfrc)`` writes Q into ``qfrc``
    (``spatial`` is an (nbody, 6) work array). Cheaper than MuJoCo's ``xfrc_applied`` path,
    which builds a full Jacobian per body (5.5 of the sledge's 26 us per step)."""
    global _NUMBA_PROJECTION
    if _NUMBA_PROJECTION is None:
        _NUMBA_PROJECTION = _make_numba_projection()
    return _NUMBA_PROJECTION


def contact_forces_numba(xpos, xmat, xipos, cvel, subtree_com, body_rootid, sub_int, sub_float,
                         ski_start, params, xfrc, out, scratch=None):
    """Snow contact forces, compiled: same law as :func:`contact_forces_reference`.

    Writes the forces into ``xfrc`` (``MjData.xfrc_applied``, rows of the contact bodies are
    overwritten) and the diagnostics into ``out`` (K, N_OUT), both in place. ``scratch`` is a
    work array from :func:`new_scratch` (allocated when None; pass one to avoid the
    allocation; it caches the layout's static rows, so use one per layout).
    """
    if scratch is None:
        scratch = new_scratch(sub_int.shape[0])
    get_numba_kernel()(xpos, xmat, xipos, cvel, subtree_com, body_rootid, sub_int, sub_float,
                       ski_start, params, xfrc, out, scratch)


# ------------------------------------------------------------------ groove shear (skier option)
def groove_shear_force(depth_left, depth_right, v_lat, length, shear_strength, v_shear):
    """Extra shear force of an edge held in its groove (``Skier.groove_shear``), numpy.

    The seed's one-sided law resists a sub-segment's lateral motion only by the depth of the
    edge it moves towards (``contact_forces_reference``); in its groove the edge also resists
    the other way. The extra force tops the resisting depth up to the deeper edge's,
    F = -sign(v_l) p* max(e_l, e_r) L min(1, |v_l| / v_r) in total
    (``docs/theory/skier.md``).

    Parameters
    ----------
    depth_left, depth_right : array
        Edge depths below the snow surface (negative: above). [m]
    v_lat : array
        Lateral velocity along the rightward in-plane normal. [m/s]
    length : array
        Sub-segment lengths L. [m]
    shear_strength : float
        p*. [Pa]
    v_shear : float
        Regularisation velocity v_r of the shear ramp. [m/s]

    Returns
    -------
    array
        The extra force along the rightward in-plane normal, 0 out of the snow. [N]
    """
    d_l = np.maximum(depth_left, 0.0)
    d_r = np.maximum(depth_right, 0.0)
    deep = np.maximum(d_l, d_r)
    ramp_r = np.clip(v_lat / v_shear, 0.0, 1.0)
    ramp_l = np.clip(-v_lat / v_shear, 0.0, 1.0)
    extra = -shear_strength * length * ((deep - d_l) * ramp_r - (deep - d_r) * ramp_l)
    return np.where(deep > 0.0, extra, 0.0)


def groove_shear_reference(geometry, sub_int, sub_float, params, xipos, xfrc, out):
    """Add the groove shear (:func:`groove_shear_force`) to the reference kernel's body
    wrenches ``xfrc`` (nbody, 6) and lateral forces ``out[:, O_LATERAL]`` in place, from the
    ``geometry`` that :func:`contact_forces_reference` filled. [N], [N m]"""
    extra = groove_shear_force(geometry["depth_left"], geometry["depth_right"],
                               geometry["v_lat"], sub_float[:, 2], params[P_SHEAR],
                               params[P_V_SHEAR])
    body = sub_int[:, 0]
    force = extra[:, None] * geometry["n_right"]
    np.add.at(xfrc[:, 0:3], body, force)
    np.add.at(xfrc[:, 3:6], body, np.cross(geometry["point"] - xipos[body], force))
    out[:, O_LATERAL] += extra
    return extra


def _groove_shear_loop(scratch, sub_int, sub_float, params, xipos, xfrc, out):
    # compiled twin of groove_shear_reference on the numba kernel's scratch rows, after it
    pstar = params[P_SHEAR]
    v_r = params[P_V_SHEAR]
    for k in range(sub_int.shape[0]):
        dL = max(scratch[S_DL, k], 0.0)
        dR = max(scratch[S_DR, k], 0.0)
        deep = max(dL, dR)
        if deep <= 0.0:
            continue
        v_lat = scratch[S_VLAT, k]
        ramp_r = min(1.0, max(0.0, v_lat / v_r))
        ramp_l = min(1.0, max(0.0, -v_lat / v_r))
        L = sub_float[k, 2]
        extra = -pstar * L * ((deep - dL) * ramp_r - (deep - dR) * ramp_l)
        if extra == 0.0:
            continue
        tx = scratch[S_TX, k]
        ty = scratch[S_TY, k]
        tn = math.sqrt(tx * tx + ty * ty)
        fx = extra * ty / tn
        fy = -extra * tx / tn
        b = sub_int[k, 0]
        ax = scratch[S_PX, k] - xipos[b, 0]
        ay = scratch[S_PY, k] - xipos[b, 1]
        az = scratch[S_PZ, k] - xipos[b, 2]
        xfrc[b, 0] += fx
        xfrc[b, 1] += fy
        xfrc[b, 3] += -az * fy
        xfrc[b, 4] += az * fx
        xfrc[b, 5] += ax * fy - ay * fx
        scratch[S_FLAT, k] += extra
        if params[P_SKIP_DIAGNOSTICS] < 0.5:
            out[k, O_LATERAL] += extra


def get_groove_shear():
    """``groove_shear(scratch, sub_int, sub_float, params, xipos, xfrc, out)``, compiled: the
    groove shear (:func:`groove_shear_reference`) on the numba kernel's scratch, added to the
    body wrenches ``xfrc``, the scratch's lateral forces and (unless skipped) ``out``."""
    return njit_cached(_groove_shear_loop)


def new_scratch(n_sub: int) -> np.ndarray:
    """A zeroed (N_SCRATCH, K) work array for the numba kernel (see the ``S_*`` rows)."""
    return np.zeros((N_SCRATCH, n_sub))


def get_numba_kernel():
    """The compiled kernel function itself (to call it without the Python wrapper)."""
    global _NUMBA_KERNEL
    if _NUMBA_KERNEL is None:
        _NUMBA_KERNEL = _make_numba_kernel()
    return _NUMBA_KERNEL


def get_contact_and_project():
    """``contact_and_project(*SkiPhysics.kernel_args())``, compiled: the kernel's body wrenches
    and their projection into ``qfrc_applied``, one step's snow forces (called by the stepping
    loop below and by the Python-driven steps)."""
    import numba

    global _LOOP_KERNEL, _LOOP_PROJECT, _CONTACT_AND_PROJECT
    if _CONTACT_AND_PROJECT is None:
        _LOOP_KERNEL = get_numba_kernel()
        _LOOP_PROJECT = get_numba_projection()

        @numba.njit(cache=True)
        def contact_and_project(xpos, xmat, xipos, cvel, subtree_com, body_rootid, sub_int,
                                sub_float, ski_start, params, wrench, out, scratch,
                                body_parentid, dof_bodyid, cdof, spatial, qfrc):
            _LOOP_KERNEL(xpos, xmat, xipos, cvel, subtree_com, body_rootid, sub_int, sub_float,
                         ski_start, params, wrench, out, scratch)
            _LOOP_PROJECT(wrench, xipos, subtree_com, body_rootid, body_parentid, dof_bodyid,
                          cdof, spatial, qfrc)

        _CONTACT_AND_PROJECT = contact_and_project
    return _CONTACT_AND_PROJECT


def build_sledge_loop():
    """``run(step1, step2, n, model_ptr, data_ptr, *SkiPhysics.kernel_args())``: n steps of
    ``mj_step1`` -> :func:`get_contact_and_project` -> ``mj_step2`` in one compiled call
    (:mod:`skisim.dynamics.engine` passes the C step functions).

    Cached on disk: it lives in this module with everything it calls, because numba keys a
    cached function on its own source file only (a change to a callee elsewhere would leave a
    stale loop). It refers to its callees as module globals, not closure variables, which
    numba cannot cache."""
    import numba

    get_contact_and_project()

    @numba.njit(cache=True)
    def run(step1, step2, n, mptr, dptr, xpos, xmat, xipos, cvel, subtree_com, body_rootid,
            sub_int, sub_float, ski_start, params, wrench, out, scratch, body_parentid,
            dof_bodyid, cdof, spatial, qfrc):
        for i in range(n):
            # the diagnostics in `out` only after the last step (what the recorder reads)
            params[P_SKIP_DIAGNOSTICS] = 1.0 if i < n - 1 else 0.0
            step1(mptr, dptr)
            _CONTACT_AND_PROJECT(xpos, xmat, xipos, cvel, subtree_com, body_rootid, sub_int,
                                 sub_float, ski_start, params, wrench, out, scratch,
                                 body_parentid, dof_bodyid, cdof, spatial, qfrc)
            step2(mptr, dptr)

    return run


_LOOP_KERNEL = None
_LOOP_PROJECT = None
_CONTACT_AND_PROJECT = None
