"""The racer's control laws: steering to the line, edging, balance, the steering servo, and the
driving targets of the angulating skier (``docs/theory/skier.md``, "The racer").

Pure functions of the measured state (no MuJoCo); :mod:`skisim.dynamics.racer` calls
:func:`racer_command` once per control interval and writes :func:`angulated_targets` into the
driving constraints.

Sign conventions as :mod:`skisim.control.program`: slope frame x down the fall line, y across
(+ left), heading phi = atan2(v_y, v_x); curvature + turning left; signed edge angles + = right
edge down, so a left turn has negative edge angles; the roll (inclination) hinge uses the same
sign (a lean to the left is a negative roll).
"""

from __future__ import annotations

import math

import numpy as np

from ..specs import GRAVITY
from ..specs.course import RacerControl
from ..specs.skier import Skier
from .planner import RacingLine

__all__ = ["balance_lean", "howe_edge_angle", "steering_curvature",
           "angulated_targets", "lean_acceleration_edge", "leg_length", "mean_leg_length",
           "servo_torque", "racer_command", "reference_step", "edge_change_time",
           "fastest_edge_change_time", "rhythm_demand", "movement",
           "leg_offset", "N_COMMAND", "CMD_NAMES"]

#: Outputs of :func:`racer_command` (indices into its array).
(CMD_CURVATURE, CMD_EDGE, CMD_LEAN, CMD_TORQUE, CMD_LINE_Y, CMD_LATERAL_ERROR,
 CMD_HEADING_ERROR, CMD_EDGE_RATE, CMD_LEAN_RATE, CMD_REF, CMD_REF_RATE,
 CMD_SUPPORT) = range(12)
N_COMMAND = 12
CMD_NAMES = ("curvature", "edge", "lean", "servo_torque", "line_y", "lateral_error",
             "heading_error", "edge_rate", "lean_rate", "lean_reference",
             "lean_reference_rate", "support_torque")


def balance_lean(speed: float, curvature: float, heading: float, inclination: float) -> float:
    """Signed roll (inclination) that puts the resultant of gravity and the centrifugal force
    through the edges: tan(lean) = (v^2 kappa + g sin(alpha) sin(phi)) / (g cos(alpha)).

    On a level steady circle this is tan(lean) = v^2 / (g r). The slope term is the component
    of gravity across the direction of travel (+ to the left of it): going across the slope to
    the left (phi > 0) gravity pulls to the right, and the skier leans less into a left turn.
    Returned with the edge-angle sign (a lean to the left, kappa > 0, is negative). [rad]
    """
    g = GRAVITY
    lateral = speed * speed * curvature + g * math.sin(inclination) * math.sin(heading)
    return -math.atan2(lateral, g * math.cos(inclination))


def howe_edge_angle(curvature: float, sidecut_radius: float, max_edge: float) -> float:
    """Signed edge angle whose Howe radius R = R_sc cos(theta) is 1 / |kappa| (0 where the
    curve is wider than the sidecut radius, capped at ``max_edge``). [rad]"""
    k = abs(curvature) * sidecut_radius
    theta = math.acos(1.0 / k) if k > 1.0 else 0.0
    return -math.copysign(min(theta, max_edge), curvature)


def steering_curvature(x: float, y: float, heading: float, speed: float, line: RacingLine,
                       control: RacerControl) -> tuple[float, float, float, float]:
    """The commanded path curvature: the line's curvature a preview v T ahead, corrected by
    the lateral and heading errors, kappa = kappa_line(x + v T cos phi) - k_y e_y - k_psi e_psi.

    Returns ``(kappa, line_y, e_y, e_psi)`` [1/m, m, m, rad].
    """
    x_ahead = x + speed * control.preview_time * math.cos(heading)
    line_y = float(line.y_at(x))
    e_y = y - line_y
    e_psi = heading - float(line.heading_at(x))
    kappa = (float(line.curvature_at(x_ahead)) - control.lateral_gain * e_y
             - control.heading_gain * e_psi)
    return kappa, line_y, e_y, e_psi


def movement(value: float, rate: float, target: float, movement_time: float, max_rate: float,
             dt: float) -> tuple[float, float]:
    """One step ``dt`` of a critically damped follower of ``target``: acceleration
    omega^2 (target - value) - 2 omega rate, omega = 1 / movement_time, the rate limited to
    +- ``max_rate``; an infinite ``dt`` jumps to the target at rest. Returns (value, rate)."""
    if not math.isfinite(dt):
        return target, 0.0
    w = 1.0 / movement_time
    h = min(dt, 0.5 * movement_time)
    t = 0.0
    while t < dt - 1e-12:
        step = min(h, dt - t)
        rate += step * (w * w * (target - value) - 2.0 * w * rate)
        rate = max(-max_rate, min(max_rate, rate))
        value += step * rate
        t += step
    return value, rate


def leg_length(lean: float, standing: float, transition_height: float) -> float:
    """Mean leg length (CoM to the feet along the body) at the inclination ``lean``: the
    smooth minimum (p = 6) of the legs' full length l (``standing``) and the length that
    holds the CoM at ``transition_height`` h_t above the snow, h_t / cos(lean). Up to the
    lean where h_t / cos(lean) reaches l the CoM stays at h_t: a body that rolls with its
    CoM at a fixed height does not unload the skis (a rigid inverted pendulum of length l
    rolling at lambda' would, by m l lambda'^2); beyond it the legs are at full length and
    the CoM sinks to l cos(lean). ``lean`` a float or an array (numpy's cos and maximum:
    the same bits as ``math``'s on floats, and numba compiles them). [m]"""
    c = np.maximum(np.cos(lean), 1e-3)
    p = 6.0
    return ((standing ** -p) + (transition_height / c) ** -p) ** (-1.0 / p)


def mean_leg_length(roll: float, com_height: float, max_leg_factor: float,
                    transition_height: float | None, max_leg_length: float) -> float:
    """Mean leg length (CoM to the feet along the body) that :func:`angulated_targets` gives
    at the inclination ``roll``: :func:`leg_length` of the flexed legs, or, with
    ``transition_height`` None, the seed 002 skier's h / cos(lean) with 1 / cos capped at
    ``max_leg_factor``. [m]"""
    if transition_height is None:
        c = math.cos(roll)
        return com_height * (1.0 / c if c > 1.0 / max_leg_factor else max_leg_factor)
    return leg_length(roll, max_leg_length, transition_height)


def angulated_targets(roll: float, edge: float, com_height: float, stance_width: float,
                      max_leg_factor: float, out: np.ndarray,
                      transition_height: float | None = None,
                      max_leg_length: float = 1.2) -> np.ndarray:
    """Driving targets of the angulating skier: the upper body's roll hinge at the inclination
    ``roll``, each shank hinge at the angulation ``edge - roll`` (both skis at the edge angle
    ``edge``), and the leg lengths that keep both skis on the snow, L_i = L(lean) -+ (w/2)
    tan(lean) (lean = -roll, the inner leg shorter; L from :func:`leg_length` with the
    legs' full length ``max_leg_length``), tan(lean) capped at sqrt(f^2 - 1) with f =
    ``max_leg_factor``; the slides' zero is the standing length ``com_height``.
    ``transition_height`` None: the seed 002 skier's legs, the CoM held at ``com_height``.

    ``out`` (5,): roll [rad], shank left, right [rad], leg left, right (extension from the
    standing length) [m]; returned.
    """
    out[0] = roll
    out[1] = edge - roll
    out[2] = edge - roll
    half = 0.5 * stance_width
    legs = mean_leg_length(roll, com_height, max_leg_factor, transition_height, max_leg_length)
    if transition_height is None:
        # the seed 002 skier's legs: the CoM held at its height h above the snow,
        # L_i = h / cos(lean) -+ (w/2) tan(lean), 1 / cos capped at max_leg_factor
        t = math.tan(-roll)
        out[3] = legs - half * t - com_height
        out[4] = legs + half * t - com_height
        return out
    cap = math.sqrt(max_leg_factor * max_leg_factor - 1.0)
    t = max(-cap, min(cap, math.tan(-roll)))
    mean = legs - com_height
    out[3] = mean - half * t
    out[4] = mean + half * t
    return out


def lean_acceleration_edge(roll: float, roll_accel: float, speed: float, heading: float,
                           inclination: float, pendulum: float) -> float:
    """The path curvature whose lateral snow force gives the body the roll acceleration
    ``roll_accel`` at the roll ``roll``: the inverted pendulum about the edges,
    lambda'' = omega_0^2 sin(lambda - lambda_b) / cos(lambda_b) with lambda_b the lean of
    the force's resultant (``pendulum`` = omega_0^2), solved for it,
    tan(lambda_b) = (sin(lambda) - lambda'' / omega_0^2) / cos(lambda); the curvature is
    kappa = -(g cos(alpha) tan(lambda_b) + g sin(alpha) sin(psi)) / v^2. [1/m]"""
    g = GRAVITY
    q = roll_accel / pendulum
    tan_b = (math.sin(roll) - q) / max(math.cos(roll), 0.05)
    return -(g * math.cos(inclination) * tan_b
             + g * math.sin(inclination) * math.sin(heading)) / max(speed * speed, 1.0)


def leg_offset(offset: float, edge: float, share_outer: float, control: RacerControl,
               dt: float) -> float:
    """The legs' length difference (+ lengthens the outer leg) after ``dt``: in a turn
    (|edge| > ``share_edge_angle``) it grows at ``load_gain`` per share error towards
    ``outer_share``, else it relaxes to zero at the same rate per unit offset; within
    +- ``max_leg_offset``. [m]"""
    if abs(edge) > control.share_edge_angle and math.isfinite(share_outer):
        offset += control.load_gain * (control.outer_share - share_outer) * dt
    else:
        offset -= min(abs(offset), control.load_gain * dt) * math.copysign(1.0, offset)
    return max(-control.max_leg_offset, min(control.max_leg_offset, offset))


def servo_torque(yaw_rate: float, target_rate: float, slip: float, control: RacerControl) -> float:
    """Steering torque about the snow normal (the legs turning the skis):
    tau = -k (omega - omega_target) - k_a slip, saturated. [N m]"""
    tau = -control.servo_gain * (yaw_rate - target_rate) - control.servo_angle_gain * slip
    return max(-control.servo_max_torque, min(control.servo_max_torque, tau))


def racer_command(state: dict, line: RacingLine, control: RacerControl, sidecut_radius: float,
                  inclination: float, previous: np.ndarray, dt: float) -> np.ndarray:
    """One controller update.

    Parameters
    ----------
    state : dict
        ``x``, ``y`` (CoM [m]), ``vx``, ``vy`` [m/s], ``yaw`` [rad], ``yaw_rate`` [rad/s],
        ``fx``, ``fy``, ``fz`` (the filtered snow force on both skis, slope frame [N]),
        ``roll_torque`` (the inclination hinge's mean torque over the last interval [N m]),
        ``moment_arm`` (the snow's normal load times the CoM height [N m]); optionally
        ``lean_target``, a lean asked for in place of the line's (the free racer's lambda_t,
        before the ``max_lean`` limit; a lean program, :attr:`RacerPhysics.lean_program`)
        [rad].
    previous : array (N_COMMAND,)
        The last command (rate limits start from it).
    dt : float
        Time since the last update. [s]

    Returns
    -------
    array (N_COMMAND,)
        The ``CMD_*`` entries: commanded curvature, edge angle, roll (inclination), steering
        torque, the line's y, the lateral and heading errors.
    """
    vx, vy = state["vx"], state["vy"]
    speed = math.hypot(vx, vy)
    heading = math.atan2(vy, vx)
    kappa, line_y, e_y, e_psi = steering_curvature(state["x"], state["y"], heading, speed,
                                                   line, control)
    out = np.zeros(N_COMMAND)
    if control.free_roll and math.isfinite(dt):
        kappa = _balance_edging(state, speed, heading, kappa, inclination, sidecut_radius,
                                control, previous, dt, out, line)
    else:
        if control.free_roll:
            # the start of a free inclination: in balance for the line's curvature, on the
            # edge that carves it
            k0 = float(line.curvature_at(state["x"]))
            lean_target = balance_lean(speed, k0, heading, inclination)
            edge_target = -math.atan(k0 * sidecut_radius)
        else:
            lean_target, edge_target = _kinematic_targets(state, speed, heading, kappa,
                                                          inclination, sidecut_radius,
                                                          control, previous)
        lean_target = max(-control.max_edge_angle, min(control.max_edge_angle, lean_target))
        # the angulation range: the edge follows the lean within +- max_angulation (balance
        # first)
        edge_target = max(lean_target - control.max_angulation,
                          min(lean_target + control.max_angulation, edge_target))
        # the skier's movements follow their targets as a critically damped second-order
        # system (omega = 1 / movement_time) with the rate limited: the roll acceleration, and
        # with it the torque the snow's resultant must supply about the CoM, stays bounded
        for value, rate, target in ((CMD_LEAN, CMD_LEAN_RATE, lean_target),
                                    (CMD_EDGE, CMD_EDGE_RATE, edge_target)):
            out[value], out[rate] = movement(previous[value], previous[rate], target,
                                             control.movement_time, control.edge_rate, dt)
        out[CMD_REF], out[CMD_REF_RATE] = out[CMD_LEAN], out[CMD_LEAN_RATE]
    # the legs steer the skis towards the yaw rate of the arc they carve at the commanded
    # edge angle and their slip angle towards zero: the turn comes from the edging, the
    # steering keeps the skis on their track (the snow decides whether they carve or skid)
    slip = _wrap(state["yaw"] - heading)
    carve = -math.tan(out[CMD_EDGE]) / sidecut_radius
    # speed control: above the planning speed the skis are turned into the turn by a slip
    # angle that grows with the excess (they skid and the snow takes the energy)
    excess = max(0.0, speed - control.plan_speed) if control.free_roll else 0.0
    brake = min(control.max_slip, control.speed_gain * excess)
    slip_target = -math.copysign(brake, out[CMD_EDGE]) if out[CMD_EDGE] != 0.0 else 0.0
    out[CMD_TORQUE] = servo_torque(state["yaw_rate"], speed * carve, slip - slip_target,
                                   control)
    out[CMD_CURVATURE] = kappa
    out[CMD_LINE_Y] = line_y
    out[CMD_LATERAL_ERROR] = e_y
    out[CMD_HEADING_ERROR] = e_psi
    return out


def _kinematic_targets(state: dict, speed: float, heading: float, kappa: float,
                       inclination: float, sidecut_radius: float, control: RacerControl,
                       previous: np.ndarray) -> tuple[float, float]:
    """The driven inclination's lean and edge targets (before their limits) [rad]: the edge
    whose Howe radius is the steering curvature's, and the lean along the measured resultant
    of the snow forces, fed forward for the turn the skis carve at the commanded edge and
    corrected by the balance error."""
    edge_target = howe_edge_angle(kappa, sidecut_radius, control.max_edge_angle)
    # balance: lean along the measured (filtered) resultant of the snow forces on the skis,
    # its component across the direction of travel against the one normal to the snow (the
    # resultant of gravity and the inertial force then passes over the edges), and, fed
    # forward, for the turn the skis carve at the commanded edge angle,
    # kappa = tan(theta) / R_sc (Howe's 1 / (R_sc cos theta) at large edge angles, 0 on a flat
    # ski, which has no lateral grip): the lean stays in phase with the edging
    f_lat = -math.sin(heading) * state["fx"] + math.cos(heading) * state["fy"]
    lean_measured = -math.atan2(f_lat, max(state["fz"], 1e-9))
    k_ff = -math.tan(previous[CMD_EDGE]) / sidecut_radius
    w = control.lean_feedforward
    lean_target = (w * balance_lean(speed, k_ff, heading, inclination)
                   + (1.0 - w) * lean_measured)
    # feedback on the balance error itself: the torque the inclination hinge held over the
    # last interval, over load x CoM height, is the angle by which the resultant missed the
    # edges; the lean moves towards it
    lean_target -= control.balance_gain * math.atan(state["roll_torque"] / state["moment_arm"])
    return lean_target, edge_target


def _balance_edging(state: dict, speed: float, heading: float, kappa: float,
                    inclination: float, sidecut_radius: float, control: RacerControl,
                    previous: np.ndarray, dt: float, out: np.ndarray, line: RacingLine
                    ) -> float:
    """The free inclination's edging (``docs/theory/skier.md``, "Balance by edging").

    The lean the line asks for, lambda_t = :func:`balance_lean` of the steering curvature
    within +- ``max_lean`` (a margin below the largest lean the edges can hold); a
    reference lean lambda_r that follows it as a critically damped second-order system of
    ``reference_frequency`` with its acceleration limited to ``max_roll_acceleration``; the
    roll acceleration that makes the error from the reference a second-order system of
    ``balance_frequency`` omega_n and ``balance_damping`` zeta, lambda''_d = lambda_r'' -
    2 zeta omega_n (lambda' - lambda_r') - omega_n^2 (lambda - lambda_r); the curvature whose
    snow force gives it
    (:func:`lean_acceleration_edge`), and the edge that carves it, kappa = tan(theta) / R_sc,
    within the edge and angulation limits, moved as the kinematic racer's edge. Writes the
    edge, the measured roll and their rates into ``out``; returns that curvature. [1/m]"""
    roll, roll_rate = state["roll"], state["roll_rate"]
    lean_t = state.get("lean_target")
    if lean_t is None:
        lean_t = balance_lean(speed, kappa, heading, inclination)
    lean_t = max(-control.max_lean, min(control.max_lean, lean_t))
    # the reference lean: a second-order follower of the line's lean (omega_r, critically
    # damped) whose acceleration is limited to what the snow can give the body; the body's
    # lean follows the reference, whose rate and acceleration are fed forward
    g_n = GRAVITY * math.cos(inclination)
    ref, ref_rate, ref_accel = reference_step(previous[CMD_REF], previous[CMD_REF_RATE],
                                              lean_t, dt, control, state["leg_length"], g_n)
    out[CMD_REF], out[CMD_REF_RATE] = ref, ref_rate
    w, z = control.balance_frequency, control.balance_damping
    accel = ref_accel - 2.0 * z * w * (roll_rate - ref_rate) - w * w * (roll - ref)
    k_cmd = lean_acceleration_edge(roll, accel, speed, heading, inclination,
                                   state["pendulum"])
    limit = control.max_edge_angle
    edge = max(-limit, min(limit, -math.atan(k_cmd * sidecut_radius)))
    edge = max(roll - control.max_angulation, min(roll + control.max_angulation, edge))
    out[CMD_LEAN], out[CMD_LEAN_RATE] = roll, roll_rate
    out[CMD_EDGE], out[CMD_EDGE_RATE] = movement(previous[CMD_EDGE], previous[CMD_EDGE_RATE],
                                                 edge, control.movement_time,
                                                 control.edge_rate, dt)
    # the base of support: the load shifted across the skis puts the resultant up to
    # support_half_width beside the CoM's line, a roll torque up to N s; a PD of the error
    # from the reference lean at support_frequency (critically damped) within it
    ws = control.support_frequency
    inertia = state["roll_inertia"]
    tau = -inertia * (ws * ws * (roll - ref) + 2.0 * ws * (roll_rate - ref_rate))
    limit = state["normal"] * control.support_half_width
    out[CMD_SUPPORT] = max(-limit, min(limit, tau))
    return k_cmd


def reference_step(ref: float, ref_rate: float, target: float, dt: float,
                   control: RacerControl, legs: float, g_n: float
                   ) -> tuple[float, float, float]:
    """The free racer's reference lean after ``dt``: a critically damped second-order
    follower of ``target`` (``reference_frequency``), its acceleration within
    ``max_roll_acceleration`` and its rate within ``max_roll_rate_fraction``
    sqrt(g_n cos(lean) / L) (L = ``legs``, g_n the snow-normal gravity), in steps of at most
    2 ms. Returns (lean, rate, acceleration) [rad, rad/s, rad/s^2]; the acceleration is the
    reference's own over the last step (zero while its rate is held at the limit)."""
    wr = control.reference_frequency
    a_lim = control.max_roll_acceleration
    h = min(dt, 0.002)
    t = 0.0
    ref_accel = 0.0
    while t < dt - 1e-12:
        step = min(h, dt - t)
        accel = wr * wr * (target - ref) - 2.0 * wr * ref_rate
        accel = max(-a_lim, min(a_lim, accel))
        # the feet stay on the snow while the body, an inverted pendulum of the legs' length
        # L, rolls slower than sqrt(g cos(lean) / L) (faster, the normal force
        # m (g cos(lean) - L lambda'^2) would vanish)
        r_lim = control.max_roll_rate_fraction * math.sqrt(
            g_n * max(math.cos(ref), 0.05) / legs)
        rate = max(-r_lim, min(r_lim, ref_rate + step * accel))
        ref_accel = (rate - ref_rate) / step
        ref_rate = rate
        ref += step * ref_rate
        t += step
    return ref, ref_rate, ref_accel


def edge_change_time(lean: float, control: RacerControl, inclination: float,
                     tolerance: float = math.radians(2.0), skier: Skier | None = None) -> float:
    """Shortest time in which the free racer's reference lean rolls over from ``lean`` at
    rest to within ``tolerance`` of ``-lean`` (:func:`reference_step` aimed at ``-lean``, the
    legs at :func:`mean_leg_length` of the reference, as the racer's; ``skier`` default
    :class:`Skier`): the edge change between two turns at that inclination, which a course's
    rhythm must leave room for. inf if it takes over 10 s. [s]"""
    skier = Skier() if skier is None else skier
    g_n = GRAVITY * math.cos(inclination)
    ref, rate, t, dt = abs(lean), 0.0, 0.0, 0.001
    while ref > -abs(lean) + tolerance:
        if t > 10.0:
            return math.inf
        legs = mean_leg_length(ref, skier.com_height, skier.max_leg_factor,
                               control.transition_height, control.max_leg_length)
        ref, rate, _ = reference_step(ref, rate, -abs(lean), dt, control, legs, g_n)
        t += dt
    return t


def fastest_edge_change_time(lean: float, speed: float, control: RacerControl,
                             inclination: float, sidecut_radius: float,
                             skier: Skier | None = None) -> float:
    """The body's own bound on the edge change: the least time in which the free racer's body
    can roll from ``lean`` at rest to ``-lean`` at rest at ``speed``, whatever the controller
    does (``docs/theory/skier.md``, "The fastest edge change").

    The body is the controller's inverted pendulum about the edges (I_roll + m L^2, L the
    racer's legs, :func:`mean_leg_length`, changing with the lean), in the frame of the feet:
    d/dt((I + m L^2) lambda') = m g_n L sin(lambda - lambda_b) / cos(lambda_b), with
    lambda_b the lean of the snow force's resultant, tan(lambda_b) = v^2 tan(theta) /
    (g_n R_sc) for the edge theta that carves kappa = tan(theta) / R_sc (heading down the fall
    line). The largest roll acceleration takes theta at its limit (``max_edge_angle``, and
    within ``max_angulation`` of the lean) on the side that rolls the body up; by the
    symmetry of the equation under lambda -> -lambda and time reversal the fastest roll-over
    accelerates to the upright and brakes in the mirror image: twice the time to the upright.
    No limit on the legs' load, rates or the movement times enters: a lower bound. [s]"""
    from scipy.integrate import solve_ivp

    skier = Skier() if skier is None else skier
    g_n = GRAVITY * math.cos(inclination)
    m, inertia = skier.mass, skier.inertia[0]
    ratio = speed * speed / (g_n * sidecut_radius)

    def legs(a):
        return mean_leg_length(a, skier.com_height, skier.max_leg_factor,
                               control.transition_height, control.max_leg_length)

    def rhs(_t, y):
        a, rate = y
        edge = max(-control.max_edge_angle, a - control.max_angulation)
        lean_b = math.atan(ratio * math.tan(edge))
        L = legs(a)
        dL = (legs(a + 1e-6) - legs(a - 1e-6)) / 2e-6
        torque = m * g_n * L * math.sin(a - lean_b) / math.cos(lean_b)
        accel = (torque - 2.0 * m * L * dL * rate * rate) / (inertia + m * L * L)
        return [rate, accel]

    def upright(_t, y):
        return y[0]
    upright.terminal = True
    upright.direction = 1.0
    sol = solve_ivp(rhs, (0.0, 10.0), [-abs(lean), 0.0], events=upright, rtol=1e-10,
                    atol=1e-12, max_step=1e-3)
    if not sol.t_events[0].size:
        return math.inf
    return 2.0 * float(sol.t_events[0][0])


def rhythm_demand(gate_distance: float, offset: float, speed: float, control: RacerControl,
                  inclination: float, clearance: float = 0.0,
                  skier: Skier | None = None) -> dict:
    """What a rhythmic slalom asks of the racer's body at a steady ``speed``
    (``docs/theory/skier.md``, "What a rhythmic course asks of the body").

    The CoM runs the sinusoid y = Y cos(pi x / D) through the gates, D = sqrt(d^2 - w^2) the
    fall-line step between poles ``gate_distance`` d apart with the lateral ``offset`` w. At
    each apex (heading down the fall line, so no gravity across the path) the body leans by
    the balance of the path's curvature Y pi^2 / D^2, tan(lambda) = v^2 Y pi^2 / (D^2 g_n),
    and its feet run L(lambda) sin(lambda) outside the CoM (the racer's legs,
    :func:`mean_leg_length`), just past the pole: Y = w / 2 + ``clearance`` - L sin(lambda),
    solved for lambda by bisection. The half period is the half wave's length over v, the
    arc length (2 D / pi) sqrt(1 + k^2) E(k^2 / (1 + k^2)), k = pi Y / D.

    Returns ``lean`` [rad] at the apex, ``com_amplitude`` Y [m], ``step`` D [m] and
    ``half_period`` [s], pole to pole; set it against the body's fastest roll-over from that
    lean at that speed, :func:`fastest_edge_change_time`. A sinusoid is a choice, not the
    only path: arcs joined at the inflexion need 8 / pi^2 of its apex curvature but an
    instant edge change."""
    from scipy.special import ellipe

    skier = Skier() if skier is None else skier
    d, w, v = float(gate_distance), float(offset), float(speed)
    if not (d > w >= 0.0 and v > 0.0):
        raise ValueError("rhythm_demand needs gate_distance > offset >= 0 and speed > 0")
    D = math.sqrt(d * d - w * w)
    g_n = GRAVITY * math.cos(inclination)

    def amplitude(lean):
        legs = mean_leg_length(lean, skier.com_height, skier.max_leg_factor,
                               control.transition_height, control.max_leg_length)
        return 0.5 * w + clearance - legs * math.sin(lean)

    def residual(lean):
        return math.tan(lean) - v * v * amplitude(lean) * math.pi ** 2 / (D * D * g_n)

    lo, hi = 0.0, math.radians(89.0)
    if residual(lo) >= 0.0:         # the feet pass the pole on a straight run
        lean = 0.0
    else:
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if residual(mid) < 0.0 else (lo, mid)
        lean = 0.5 * (lo + hi)
    Y = max(amplitude(lean), 0.0)
    k2 = (math.pi * Y / D) ** 2
    length = 2.0 * D / math.pi * math.sqrt(1.0 + k2) * float(ellipe(k2 / (1.0 + k2)))
    return {"lean": lean, "com_amplitude": Y, "step": D, "half_period": length / v}


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi
